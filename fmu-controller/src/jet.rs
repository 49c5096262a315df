//! The controller's jet: the time derivatives of u along the *continuous* closed loop, for a Taylor hold
//! of u over a communication step (docs/taylor-hold.md).
//!
//! With alpha held over the step, master and slave under the continuous law form an autonomous ODE:
//!
//! ```text
//! m' = f(alpha, m),   e' = (A(alpha) + B K) e   (exactly: the law cancels the rest),   s = m + e,
//! u  = [L, z_m e1 + x_s e3 + L, -y_m e1 - x_s e2 + L],   L = K e,   x_s = x_m + e1,
//! ```
//!
//! f quadratic and u quadratic in (m, e). So the Taylor coefficients about t_k (c_j = x^(j)(t_k) / j!)
//! follow by the recursion c_{j+1} = F_j / (j + 1), F_j the j-th coefficient of the right-hand side, where
//! each product a b has the Cauchy coefficient (a b)_j = sum_{i <= j} a_i b_{j-i}: O(order^2) work.
//! u^(j)(t_k) = j! (u)_j, which FMI's fmi2GetRealOutputDerivatives passes.
//!
//! Why the error and not the slave: the slave's own quadratic terms and those of u cancel
//! (-x_s z_s + z_m e1 + x_s e3 = -x_m z_m), which recursing on the slave would compute as a difference of
//! large numbers for a far start (|e| of 1e4 gives terms of 1e8 that cancel to the master's).

use crate::law::{self, State};

/// The highest derivative order of u the controller gives (its maxOutputDerivativeOrder). Why 6:
/// docs/taylor-hold.md, "Which order".
pub const MAX_ORDER: usize = 6;

/// Taylor coefficients about t_k of the closed loop with alpha held: index j holds x^(j)(t_k) / j!.
#[derive(Clone, Debug, PartialEq)]
pub struct Jet<const N: usize> {
    pub master: [State; N],
    pub error: [State; N],
    pub control: [State; N],
}

/// The Cauchy coefficient of order j of a b, a and b given by their coefficients. The sum starts from its
/// first term (not from 0.0), so that order 0 is the plain product, as the law computes it.
#[inline(always)]
fn product(a: &[f64], b: &[f64], j: usize) -> f64 {
    let mut sum = a[0] * b[j];
    for i in 1..=j {
        sum += a[i] * b[j - i];
    }
    sum
}

/// The coefficients of orders 0..N of master, error and u for gain k, alpha held, from master m and slave s.
/// u's order 0 is [`law::control`] bit for bit (x_s taken from the slave itself there).
pub fn taylor<const N: usize>(k: &[f64; 3], alpha: f64, m: &State, s: &State) -> Jet<N> {
    let mut jet = Jet { master: [[0.0; 3]; N], error: [[0.0; 3]; N], control: [[0.0; 3]; N] };
    if N == 0 {
        return jet;
    }
    // Component series, so that products read a contiguous slice: x[j] is x_m's coefficient j, and so on.
    let (mut x, mut y, mut z) = ([0.0; N], [0.0; N], [0.0; N]);
    let (mut e1, mut e2, mut e3) = ([0.0; N], [0.0; N], [0.0; N]);
    let mut xs = [0.0; N];
    (x[0], y[0], z[0]) = (m[0], m[1], m[2]);
    [e1[0], e2[0], e3[0]] = law::error(m, s);
    xs[0] = s[0];
    let sigma = 25.0 * alpha + 10.0;
    let (rho, nu, beta) = (28.0 - 35.0 * alpha, 29.0 * alpha - 1.0, (alpha + 8.0) / 3.0);
    for j in 0..N {
        let linear = k[0] * e1[j] + k[1] * e2[j] + k[2] * e3[j];
        jet.control[j] = [
            linear,
            product(&z, &e1, j) + product(&xs, &e3, j) + linear,
            -product(&y, &e1, j) - product(&xs, &e2, j) + linear,
        ];
        jet.master[j] = [x[j], y[j], z[j]];
        jet.error[j] = [e1[j], e2[j], e3[j]];
        if j + 1 == N {
            break;
        }
        let next = (j + 1) as f64;
        x[j + 1] = sigma * (y[j] - x[j]) / next;
        y[j + 1] = (rho * x[j] + nu * y[j] - product(&x, &z, j)) / next;
        z[j + 1] = (product(&x, &y, j) - beta * z[j]) / next;
        // e' = (A + B K) e: the three equations of A, each plus K e.
        e1[j + 1] = (sigma * (e2[j] - e1[j]) + linear) / next;
        e2[j + 1] = (rho * e1[j] + nu * e2[j] + linear) / next;
        e3[j + 1] = (-beta * e3[j] + linear) / next;
        xs[j + 1] = x[j + 1] + e1[j + 1];
    }
    jet
}

/// u^(j)(t_k) for j = 1..=[`MAX_ORDER`] (row j - 1): the derivatives of the continuous closed loop's u at
/// master m and slave s, alpha held. A disabled controller's are zero (the caller's business: u is 0).
pub fn control_derivatives(k: &[f64; 3], alpha: f64, m: &State, s: &State) -> [State; MAX_ORDER] {
    derivatives_of(&taylor::<{ MAX_ORDER + 1 }>(k, alpha, m, s))
}

/// [`control_derivatives`] up to `order` only (rows from `order` on are 0; an order above [`MAX_ORDER`]
/// is taken as MAX_ORDER): the work of the recursion grows as the order squared, and an importer that asks
/// for the first derivative alone should not pay for the sixth. The same values, bit for bit, as the
/// rows of [`control_derivatives`] up to `order`.
pub fn control_derivatives_to(order: usize, k: &[f64; 3], alpha: f64, m: &State, s: &State) -> [State; MAX_ORDER] {
    match order {
        0 => [[0.0; 3]; MAX_ORDER],
        1 => derivatives_of(&taylor::<2>(k, alpha, m, s)),
        2 => derivatives_of(&taylor::<3>(k, alpha, m, s)),
        3 => derivatives_of(&taylor::<4>(k, alpha, m, s)),
        4 => derivatives_of(&taylor::<5>(k, alpha, m, s)),
        5 => derivatives_of(&taylor::<6>(k, alpha, m, s)),
        _ => control_derivatives(k, alpha, m, s),
    }
}

/// u^(j) = j! (u)_j for the orders the jet holds (j = 1..N-1), 0 above them.
fn derivatives_of<const N: usize>(jet: &Jet<N>) -> [State; MAX_ORDER] {
    let mut out = [[0.0; 3]; MAX_ORDER];
    let mut factorial = 1.0;
    for (j, row) in out.iter_mut().enumerate().take(N.saturating_sub(1)) {
        factorial *= (j + 1) as f64;
        *row = jet.control[j + 1].map(|c| c * factorial);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use law::restated_field as f;

    #[test]
    fn order_zero_is_the_law_and_order_one_the_closed_loop_rate() {
        let k = [-8.4, -40.0, -0.28];
        let (m, s) = ([1.5, -2.0, 30.0], [4.0, 5.5, 21.0]);
        let jet = taylor::<2>(&k, 0.3, &m, &s);
        assert_eq!(jet.control[0], law::control(&k, &m, &s));
        // m' and s' - m' from the equations with u applied.
        let u = law::control(&k, &m, &s);
        let (dm, ds) = (f(0.3, &m, &[0.0; 3]), f(0.3, &s, &u));
        for i in 0..3 {
            assert!((jet.master[1][i] - dm[i]).abs() < 1e-12 * (1.0 + dm[i].abs()));
            assert!((jet.error[1][i] - (ds[i] - dm[i])).abs() < 1e-10 * (1.0 + ds[i].abs()));
        }
    }

    #[test]
    fn second_derivative_of_u_matches_differences_of_the_closed_loop() {
        // u along the closed loop, stepped with the equations by a tiny Taylor-free RK4: central second
        // differences of u(t) at t = 0 against 2 (u)_2.
        let k = [3.9, -75.5, 0.78];
        let alpha = 0.8;
        let (m0, s0) = ([-3.0, 4.0, 25.0], [2.0, -1.0, 30.0]);
        let field = |w: &[f64; 6]| {
            let (m, s) = ([w[0], w[1], w[2]], [w[3], w[4], w[5]]);
            let (dm, ds) = (f(alpha, &m, &[0.0; 3]), f(alpha, &s, &law::control(&k, &m, &s)));
            [dm[0], dm[1], dm[2], ds[0], ds[1], ds[2]]
        };
        let advance = |mut w: [f64; 6], t: f64| {
            let n = 1000;
            let dt = t / n as f64;
            let add = |a: &[f64; 6], b: &[f64; 6], c: f64| std::array::from_fn::<f64, 6, _>(|i| a[i] + c * b[i]);
            for _ in 0..n {
                let k1 = field(&w);
                let k2 = field(&add(&w, &k1, dt / 2.0));
                let k3 = field(&add(&w, &k2, dt / 2.0));
                let k4 = field(&add(&w, &k3, dt));
                w = std::array::from_fn(|i| w[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
            }
            law::control(&k, &[w[0], w[1], w[2]], &[w[3], w[4], w[5]])
        };
        let w0 = [m0[0], m0[1], m0[2], s0[0], s0[1], s0[2]];
        // d^2 / 12 u'''' is a relative 1e-5 here; RK4 over d in 1000 substeps is exact to rounding.
        let d = 1e-4;
        let (up, u0, um) = (advance(w0, d), law::control(&k, &m0, &s0), advance(w0, -d));
        let jet = taylor::<3>(&k, alpha, &m0, &s0);
        for i in 0..3 {
            let second = (up[i] - 2.0 * u0[i] + um[i]) / (d * d);
            let expected = 2.0 * jet.control[2][i];
            assert!((second - expected).abs() < 1e-4 * expected.abs().max(1.0), "u{}'': {second} vs {expected}", i + 1);
        }
    }

    #[test]
    fn derivatives_are_factorials_times_coefficients() {
        let k = [-8.4, -40.0, -0.28];
        let (m, s) = ([1.5, -2.0, 30.0], [4.0, 5.5, 21.0]);
        let jet = taylor::<{ MAX_ORDER + 1 }>(&k, 0.6, &m, &s);
        let d = control_derivatives(&k, 0.6, &m, &s);
        let mut factorial = 1.0;
        for j in 1..=MAX_ORDER {
            factorial *= j as f64;
            assert_eq!(d[j - 1], jet.control[j].map(|c| c * factorial));
        }
    }

    #[test]
    fn a_lower_order_gives_the_same_rows_and_zeros_above() {
        let k = [-8.4, -40.0, -0.28];
        let (m, s) = ([1.5, -2.0, 30.0], [4.0, 5.5, 21.0]);
        let all = control_derivatives(&k, 0.6, &m, &s);
        for order in 0..=MAX_ORDER + 1 {
            let some = control_derivatives_to(order, &k, 0.6, &m, &s);
            for j in 0..MAX_ORDER {
                assert_eq!(some[j], if j < order { all[j] } else { [0.0; 3] }, "order {order}, row {j}");
            }
        }
    }

    #[test]
    fn no_error_no_derivatives() {
        let m = [3.0, 4.0, 5.0];
        assert_eq!(control_derivatives(&[1.0, 2.0, 3.0], 0.5, &m, &m), [[0.0; 3]; MAX_ORDER]);
    }
}
