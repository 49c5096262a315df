//! What several integration tests share (tests/all.rs compiles it once for all of them).
#![allow(dead_code)]

use fmu_plant::ode::dopri5::{self, Tolerances};
use fmu_plant::physics;
use syncfmu::design::gain_file::GainFile;

/// SplitMix64, as uniform numbers in [0, 1): seeded, so a failing case can be run again.
pub struct Uniform(pub u64);

impl Uniform {
    pub fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        (z ^ (z >> 31)) as f64 / 2f64.powi(64)
    }
}

/// A shipped gain file of tools/gains/ by name (default, paper, sampled).
pub fn shipped_gain(name: &str) -> GainFile {
    let path = syncfmu::models::workspace_root().join(format!("tools/gains/{name}.json"));
    GainFile::read(&path).unwrap_or_else(|e| panic!("{}: {e:#}", path.display()))
}

/// The shipped default gain's K.
pub fn default_k() -> [f64; 3] {
    shipped_gain("default").k
}

/// The tolerances of the tests' own trajectories: far below anything they compare.
pub const TIGHT: Tolerances = Tolerances { rel_tol: 1e-12, abs_tol: 1e-14 };

/// One plant step with u held (Dormand-Prince at [`TIGHT`]).
pub fn advance(alpha: f64, x: [f64; 3], u: [f64; 3], t: f64, h: f64) -> [f64; 3] {
    dopri5::integrate(|_, x| physics::derivatives(alpha, x, &u), t, x, t + h, TIGHT).expect("a finite step").0
}

/// Visits (state, alpha) along the trajectories that measured the master's region (MASTER_BOX, MASTER_RATES,
/// MASTER_DERIVATIVES): alpha fixed at 0, 0.2, ..., 1, and alpha drawn anew every 0.1 s (seeds 7 and 8),
/// 100 s each after a 20-s transient, every 1 ms.
pub fn visit_region(mut visit: impl FnMut(&[f64; 3], f64)) {
    let mut laws: Vec<Box<dyn FnMut() -> f64>> = (0..=5).map(|i| Box::new(move || i as f64 / 5.0) as _).collect();
    for seed in [7, 8] {
        let mut rng = Uniform(seed);
        laws.push(Box::new(move || rng.next()));
    }
    for mut law in laws {
        let mut m = [15.0, 20.0, 10.0];
        let mut alpha = law();
        for step in 0..120_000 {
            if step % 100 == 0 {
                alpha = law();
            }
            m = advance(alpha, m, [0.0; 3], 0.0, 1e-3);
            if step >= 20_000 {
                visit(&m, alpha);
            }
        }
    }
}

/// What a run of the `syncfmu` binary left: its exit code and both streams.
pub struct Ran {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

/// Runs the `syncfmu` binary under test with `args`. Unless it exits with `expect`, the test fails with the
/// command line, the exit code and the command's stderr (and stdout), so that the failure says why.
pub fn run_syncfmu(expect: i32, args: &[&str]) -> Ran {
    run_syncfmu_with(expect, args, &[])
}

/// As [`run_syncfmu`], with these environment variables set for the command.
pub fn run_syncfmu_with(expect: i32, args: &[&str], env: &[(&str, &str)]) -> Ran {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_syncfmu"))
        .args(args)
        .envs(env.iter().copied())
        .output()
        .unwrap_or_else(|e| panic!("starting syncfmu {}: {e}", args.join(" ")));
    let ran = Ran {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    };
    assert!(
        ran.code == expect,
        "$ {}syncfmu {}\nexit code {} ({}), expected {expect}\n--- stderr ---\n{}\n--- stdout ---\n{}",
        env.iter().map(|(k, v)| format!("{k}={v} ")).collect::<String>(),
        args.join(" "),
        ran.code,
        out.status,
        ran.stderr.trim_end(),
        ran.stdout.trim_end()
    );
    ran
}
