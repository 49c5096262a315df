//! One plant doStep at h = 1 ms through the runtime's C functions (the code the exported fmi2DoStep
//! forwards to), in both solver modes, against the bare arithmetic; and get/set of three reals.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use fmu_plant::ode::{dopri5, rk4};
use fmu_plant::{physics, UnifiedChaoticSystem as Plant, Var};
use fmu_testing::Harness;

const STATE: [u32; 3] = [Var::X as u32, Var::Y as u32, Var::Z as u32];
const CONTROL: [u32; 3] = [Var::U1 as u32, Var::U2 as u32, Var::U3 as u32];
const H: f64 = 1e-3;

fn plant(solver: i32, alpha: f64) -> Harness<Plant> {
    let p = Harness::<Plant>::new("bench");
    p.setup(0.0, None);
    p.enter_initialization();
    p.set_integer(&[Var::Solver as u32], &[solver]);
    p.set_real(&[Var::Alpha as u32], &[alpha]);
    p.exit_initialization();
    p
}

/// Steps one plant for as long as criterion asks, restarting from the start state every 10 000 steps
/// so the orbit stays on the attractor and time stays small.
fn bench_do_step(c: &mut Criterion, name: &str, solver: i32, alpha: f64) {
    let p = plant(solver, alpha);
    let (_, start) = p.get_state();
    let mut i = 0u64;
    c.bench_function(name, |b| {
        b.iter(|| {
            if i % 10_000 == 0 {
                p.set_state(start);
            }
            let t = (i % 10_000) as f64 * H;
            i += 1;
            black_box(p.step(t, H))
        })
    });
}

fn do_step(c: &mut Criterion) {
    bench_do_step(c, "doStep rk4 alpha=1", 1, 1.0);
    bench_do_step(c, "doStep adaptive alpha=0", 0, 0.0);
    bench_do_step(c, "doStep adaptive alpha=1", 0, 1.0);
}

fn arithmetic(c: &mut Criterion) {
    let f = |_: f64, s: &[f64; 3]| physics::derivatives(1.0, s, &[0.0; 3]);
    c.bench_function("bare rk4 step (no FMI)", |b| {
        b.iter(|| rk4::integrate(f, 0.0, black_box([15.0, 20.0, 10.0]), H, 1e-3))
    });
    let tol = dopri5::Tolerances { rel_tol: 1e-11, abs_tol: 1e-12 };
    c.bench_function("bare adaptive step alpha=1 (no FMI)", |b| {
        b.iter(|| dopri5::integrate(f, 0.0, black_box([15.0, 20.0, 10.0]), H, tol))
    });
}

fn get_set(c: &mut Criterion) {
    let p = plant(0, 0.0);
    c.bench_function("fmi2GetReal x,y,z", |b| b.iter(|| black_box(p.get_real(&STATE))));
    c.bench_function("fmi2SetReal u1,u2,u3", |b| b.iter(|| black_box(p.set_real(&CONTROL, &[0.1, 0.2, 0.3]))));
}

criterion_group!(benches, do_step, arithmetic, get_set);
criterion_main!(benches);
