//! The h*(c) table a gain file carries: the largest certified step per decade of the error level.

use super::conditions::{check, Certificate};
use super::region::{Region, MASTER_BOX, MASTER_RATES};
use super::search::largest_step_from;

/// Error levels of the h*(c) table: one per decade from 1e-6 to 1e4 (a Euclidean bound on e, the level
/// set being {e^T P e <= c^2} with P >= I).
pub fn table_levels() -> Vec<f64> {
    (-6..=4).map(|d| 10f64.powi(d)).collect()
}

/// Errors above this (the attractor's size: half the diagonal of [`MASTER_BOX`] is 45) are "large": the
/// adaptive step policy follows the certificate above it and the scenario's step below.
pub const ATTRACTOR_SCALE: f64 = 50.0;

/// The decay rate (1/s) the table certifies: small, so that h* is as large as possible, and positive, so
/// that V falls by a factor exp(-2 lambda h_k) at every step.
pub const TABLE_DECAY: f64 = 0.1;

/// One row of the h*(c) table.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Level {
    /// The error level: the certificate covers every e(t_k) with e^T P e <= c^2 (so ||e|| <= c).
    pub c: f64,
    /// The largest certified step (s); None if no step from 1e-9 s up is.
    pub h_star_s: Option<f64>,
    pub certificate: Option<Certificate>,
}

/// The h*(c) table for a gain: at each level of [`table_levels`], the largest certified step.
/// h* does not grow with c (the region grows with c), so each level's search starts at the previous
/// level's h*: one certificate where the table is flat. The cutting rounds start from the vertices the
/// previous level needed (the same vertices are active from level to level, mostly).
pub fn table(k: &[f64; 3], decay: f64) -> Vec<Level> {
    let mut upper = crate::design::sampled::h_max(k).unwrap_or(1e-3).min(0.2);
    let mut active = vec![];
    table_levels()
        .into_iter()
        .map(|c| {
            let found = largest_step_from(k, &Region::held_loop(k, c), decay, upper, &mut active);
            if let Some((h, _)) = &found {
                upper = *h;
            }
            Level { c, h_star_s: found.as_ref().map(|(h, _)| *h), certificate: found.map(|(_, c)| c) }
        })
        .collect()
}

/// The h*(c) table as a gain file carries it.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct SampledCertificate {
    pub method: String,
    pub decay_rate: f64,
    pub master_box: [(f64, f64); 3],
    /// The rate boxes of (z, x, y) at alpha = 0 and alpha = 1 ([`MASTER_RATES`]).
    pub master_rates: [[(f64, f64); 3]; 2],
    /// Where the adaptive step policy hands over to the scenario's step (||e||).
    pub attractor_scale: f64,
    pub levels: Vec<Level>,
    pub solve_time_s: f64,
    /// SDPs solved for the table (the cutting rounds and the necessary-bound bisections included).
    #[serde(default)]
    pub solves: u64,
}

impl SampledCertificate {
    pub fn of(k: &[f64; 3], decay: f64) -> Self {
        let start = std::time::Instant::now();
        let solves = crate::design::lmi::solves_on_this_thread();
        let levels = table(k, decay);
        SampledCertificate {
            method: "input-delay Lyapunov-Krasovskii functional (Fridman 2010), e' substituted, free-matrix (affine Jensen) bound; vertices: alpha in {0, 1} x 8 corners of G(t_k) x (tau = 0, and tau = h x the 8 corners of that alpha's box of dG / tau)".into(),
            decay_rate: decay,
            master_box: MASTER_BOX,
            master_rates: MASTER_RATES,
            attractor_scale: ATTRACTOR_SCALE,
            levels,
            solve_time_s: start.elapsed().as_secs_f64(),
            solves: crate::design::lmi::solves_on_this_thread() - solves,
        }
    }

    /// The table for the terminal.
    pub fn summary(&self) -> String {
        let mut s = format!(
            "  {:<26} decay {} /s per step, {} solves in {:.1} s; level set {{e^T P e <= c^2}}, P >= I\n",
            "h*(c) (held loop, proof)", self.decay_rate, self.solves, self.solve_time_s
        );
        for l in &self.levels {
            let (h, detail) = match (&l.h_star_s, &l.certificate) {
                (Some(h), Some(c)) => (
                    format!("{:.4} ms", h * 1e3),
                    format!(
                        "eig(P) {:.3} .. {:.3}, worst vertex eigenvalue {:+.3e} ({} LMIs)",
                        c.eig_p[0], c.eig_p[2], c.worst_eigenvalue, c.lmis
                    ),
                ),
                _ => ("none".into(), "no step from 1 ns up is certified".into()),
            };
            s.push_str(&format!("  {:<26} h* = {h:<12} {detail}\n", format!("  c = {:e}", l.c)));
        }
        s
    }

    /// Whether every certificate of the table proves its step for the gain `k` too (the nalgebra [`check`] on
    /// the held loop of `k` at each level): a table found for a gain equal to `k` up to the design's rounding
    /// (the solver's tolerances) holds for `k` itself, or this says it does not.
    pub fn holds_for(&self, k: &[f64; 3]) -> bool {
        self.levels.iter().all(|l| match (&l.h_star_s, &l.certificate) {
            (Some(h), Some(cert)) => cert.h == *h && check(k, &Region::held_loop(k, l.c), cert) < 0.0,
            (None, None) => true,
            _ => false,
        })
    }

    /// h*(c) at the error level c: the smallest tabulated level at or above c that is certified.
    pub fn step_at(&self, c: f64) -> Option<f64> {
        self.levels.iter().find(|l| l.c >= c).and_then(|l| l.h_star_s)
    }
}
