//! The error dynamics under a zero-order hold: in co-simulation u is computed at t_k and held over the
//! communication step h. For the linear part,
//!
//! ```text
//! e_{k+1} = (Phi + Gamma B K) e_k,  Phi = expm(A h),  Gamma = integral_0^h expm(A s) ds,
//! ```
//!
//! stable for a frozen alpha iff the spectral radius is below 1. h_max is the first h at which some alpha
//! of the grid reaches radius 1.

use super::error_dynamics::{a, alpha_grid, b, M3};
use nalgebra::{Matrix6, RowVector3};

/// (Phi, Gamma) from one matrix exponential: expm([[A, I], [0, 0]] h) = [[Phi, Gamma], [0, I]].
pub fn zero_order_hold(a: &M3, h: f64) -> (M3, M3) {
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&(a * h));
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(M3::identity() * h));
    let e = m.exp();
    (e.fixed_view::<3, 3>(0, 0).into_owned(), e.fixed_view::<3, 3>(0, 3).into_owned())
}

pub fn spectral_radius(m: &M3) -> f64 {
    m.complex_eigenvalues().iter().map(|z| z.norm()).fold(0.0, f64::max)
}

/// The one-step error map of the linear sampled loop at alpha.
pub fn step_matrix(k: &[f64; 3], alpha: f64, h: f64) -> M3 {
    let (phi, gamma) = zero_order_hold(&a(alpha), h);
    phi + gamma * b() * RowVector3::from_row_slice(k)
}

/// The largest spectral radius over the grid, and the alpha where it occurs.
pub fn worst_radius(k: &[f64; 3], h: f64, grid: &[f64]) -> (f64, f64) {
    grid.iter()
        .map(|&alpha| (spectral_radius(&step_matrix(k, alpha, h)), alpha))
        .fold((0.0, f64::NAN), |best, x| if x.0 > best.0 { x } else { best })
}

pub const GRID_POINTS: usize = 1001;
/// The range searched for h_max.
pub const H_MIN: f64 = 1e-5;
pub const H_MAX: f64 = 1.0;

/// The communication-step limit: the largest h such that every step below it keeps the spectral radius
/// below 1 on the 1001-point alpha grid. None if even H_MIN is unstable; H_MAX if nothing up to it is.
pub fn h_max(k: &[f64; 3]) -> Option<f64> {
    let fine = alpha_grid(GRID_POINTS);
    let coarse = alpha_grid(101);
    let stable = |h: f64, grid: &[f64]| worst_radius(k, h, grid).0 < 1.0;
    if !stable(H_MIN, &fine) {
        return None;
    }
    // Scan up geometrically on a coarse grid for the first unstable h ...
    let mut lo = H_MIN;
    let mut hi = loop {
        let next = lo * 1.05;
        if next > H_MAX {
            return Some(H_MAX);
        }
        if !stable(next, &coarse) {
            break next;
        }
        lo = next;
    };
    // ... make sure the bracket's lower end holds on the fine grid ...
    while !stable(lo, &fine) {
        hi = lo;
        lo /= 1.05;
        if lo < H_MIN {
            return None;
        }
    }
    // ... and bisect on the fine grid.
    while hi - lo > 1e-7 * hi {
        let mid = 0.5 * (lo + hi);
        if stable(mid, &fine) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(lo)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_order_hold_of_a_scalar_decay() {
        // a = diag(-2, ...): Phi = e^{-2h}, Gamma = (1 - e^{-2h}) / 2.
        let a = M3::from_diagonal(&nalgebra::Vector3::new(-2.0, -1.0, 0.0));
        let h = 0.3;
        let (phi, gamma) = zero_order_hold(&a, h);
        assert!((phi[(0, 0)] - (-2.0f64 * h).exp()).abs() < 1e-14);
        assert!((gamma[(0, 0)] - (1.0 - (-2.0f64 * h).exp()) / 2.0).abs() < 1e-14);
        assert!((gamma[(2, 2)] - h).abs() < 1e-14, "a zero eigenvalue integrates to h");
    }

    #[test]
    fn papers_gain_has_the_known_communication_step_limit() {
        // DESIGN.md §1: spectral radius above 1 from h = 3.507 ms (1001-point grid).
        let h = h_max(&[-28.3433, -543.0217, 1.0950]).unwrap();
        assert!((h - 3.507e-3).abs() < 0.01 * 3.507e-3, "h_max = {h}");
    }
}
