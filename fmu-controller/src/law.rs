//! The synchronizing control law (paper eq. 10 with eq. 13): a nonlinear part that cancels the error
//! dynamics' state-dependent terms, plus linear feedback K e distributed to all three states by
//! B = [1, 1, 1]^T. With u applied continuously, e' = (A(alpha) + B K) e exactly.

pub type State = [f64; 3];

/// e = slave - master.
pub fn error(master: &State, slave: &State) -> State {
    [slave[0] - master[0], slave[1] - master[1], slave[2] - master[2]]
}

/// u = [0, z_m e1 + x_s e3, -y_m e1 - x_s e2] + (k . e) [1, 1, 1].
pub fn control(k: &[f64; 3], master: &State, slave: &State) -> State {
    let e = error(master, slave);
    let [_, ym, zm] = *master;
    let xs = slave[0];
    let linear = k[0] * e[0] + k[1] * e[1] + k[2] * e[2];
    [linear, zm * e[0] + xs * e[2] + linear, -ym * e[0] - xs * e[1] + linear]
}

/// The Euclidean norm without overflow or underflow: where squaring is safe (the sum of squares within
/// 1e-300..1e300, or the largest component within 1e-150..1e150, or zero) the plain formula, bit for bit;
/// otherwise scaled by the largest component, so that |e| up to the largest f64 is finite (unscaled,
/// e_norm was inf above 1.3e154). The sum is tested first: it is what the plain formula computes anyway,
/// and finding the largest component (NaN-aware maxima) is a chain of a dozen instructions on the path
/// of every evaluation.
pub fn norm(e: &State) -> f64 {
    let sum = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
    if (SAFE_SUM_SMALLEST..=SAFE_SUM_LARGEST).contains(&sum) {
        return sum.sqrt();
    }
    let largest = e[0].abs().max(e[1].abs()).max(e[2].abs());
    if largest == 0.0 || (SAFE_SMALLEST..=SAFE_LARGEST).contains(&largest) {
        return (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
    }
    if !largest.is_finite() {
        return largest;
    }
    let [a, b, c] = e.map(|x| x / largest);
    largest * (a * a + b * b + c * c).sqrt()
}

/// Where the square of the largest component, and the sum of three such squares, is a normal f64.
const SAFE_LARGEST: f64 = 1e150;
const SAFE_SMALLEST: f64 = 1e-150;
/// Where a sum of three squares is far from overflow and from the subnormals: every component is then
/// below 1e150 and no square that matters to the sum's last bit underflows.
const SAFE_SUM_LARGEST: f64 = 1e300;
const SAFE_SUM_SMALLEST: f64 = 1e-300;

/// The unified system's right-hand side, restated from docs/math.md for the tests, so that they do not lean
/// on the plant.
#[cfg(test)]
pub(crate) fn restated_field(alpha: f64, s: &State, u: &State) -> State {
    let [x, y, z] = *s;
    [
        (25.0 * alpha + 10.0) * (y - x) + u[0],
        (28.0 - 35.0 * alpha) * x + (29.0 * alpha - 1.0) * y - x * z + u[1],
        x * y - (alpha + 8.0) / 3.0 * z + u[2],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use restated_field as f;

    #[test]
    fn closed_loop_error_dynamics_are_exactly_linear() {
        // e' = f(s, u) - f(m, 0) must equal (A(alpha) + B K) e for any states.
        let k = [-3.0, -20.0, 0.5];
        for (alpha, m, s) in [(0.0, [1.0, -2.0, 30.0], [4.0, 5.0, 6.0]), (0.8, [-10.0, 7.0, 20.0], [3.0, -1.0, 40.0])] {
            let e = error(&m, &s);
            let fs = f(alpha, &s, &control(&k, &m, &s));
            let fm = f(alpha, &m, &[0.0; 3]);
            let de = [fs[0] - fm[0], fs[1] - fm[1], fs[2] - fm[2]];
            let a = 25.0 * alpha + 10.0;
            let ke: f64 = k.iter().zip(&e).map(|(k, e)| k * e).sum();
            let linear = [
                -a * e[0] + a * e[1] + ke,
                (28.0 - 35.0 * alpha) * e[0] + (29.0 * alpha - 1.0) * e[1] + ke,
                -(alpha + 8.0) / 3.0 * e[2] + ke,
            ];
            for i in 0..3 {
                assert!((de[i] - linear[i]).abs() < 1e-12 * (1.0 + linear[i].abs()), "{i}: {de:?} vs {linear:?}");
            }
        }
    }

    #[test]
    fn norm_is_finite_and_exact_at_any_scale() {
        assert_eq!(norm(&[3.0, 4.0, 0.0]), 5.0);
        assert_eq!(norm(&[3e300, -4e300, 0.0]), 5e300);
        assert_eq!(norm(&[f64::MAX, 0.0, 0.0]), f64::MAX);
        assert_eq!(norm(&[0.0; 3]), 0.0);
        let tiny = norm(&[3e-200, 4e-200, 0.0]);
        assert!((tiny / 5e-200 - 1.0).abs() < 1e-15, "{tiny}");
        // Where squaring is safe the value is the plain formula's, bit for bit.
        let e = [0.123, -4.5e-3, 17.0];
        assert_eq!(norm(&e).to_bits(), (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt().to_bits());
    }

    #[test]
    fn no_error_no_control() {
        let m = [3.0, 4.0, 5.0];
        assert_eq!(control(&[1.0, 2.0, 3.0], &m, &m), [0.0; 3]);
    }
}

/// d(u1, u2, u3) / d(xm, ym, zm, xs, ys, zs): the Jacobian of [`control`], for directional derivatives.
pub fn control_jacobian(k: &[f64; 3], master: &State, slave: &State) -> [[f64; 6]; 3] {
    let [xm, ym, zm] = *master;
    let [xs, ys, zs] = *slave;
    // d(k.e): -k w.r.t. the master, +k w.r.t. the slave.
    let linear = [-k[0], -k[1], -k[2], k[0], k[1], k[2]];
    // u2 - k.e = zm e1 + xs e3 = zm (xs - xm) + xs (zs - zm), u3 - k.e = -ym e1 - xs e2 = -ym (xs - xm) -
    // xs (ys - ym): each entry simplified by hand (d/dzm = e1 - xs = -xm), never left to cancel in floating
    // point, where zm + e3 is 0 for zm = 1e17 and zs = 3 instead of zs.
    let u2 = [-zm, 0.0, -xm, zs, 0.0, xs];
    let u3 = [ym, xm, 0.0, -ys, -xs, 0.0];
    let mut j = [linear; 3];
    for c in 0..6 {
        j[1][c] += u2[c];
        j[2][c] += u3[c];
    }
    j
}

#[cfg(test)]
mod jacobian_tests {
    use super::*;

    #[test]
    fn jacobian_matches_central_differences() {
        let k = [-8.4, -40.0, -0.28];
        let (m, s) = ([1.5, -2.0, 30.0], [4.0, 5.5, 21.0]);
        let j = control_jacobian(&k, &m, &s);
        for c in 0..6 {
            let d = 1e-6;
            let (mut mp, mut sp, mut mm, mut sm) = (m, s, m, s);
            if c < 3 {
                mp[c] += d;
                mm[c] -= d;
            } else {
                sp[c - 3] += d;
                sm[c - 3] -= d;
            }
            let (up, um) = (control(&k, &mp, &sp), control(&k, &mm, &sm));
            for r in 0..3 {
                let fd = (up[r] - um[r]) / (2.0 * d);
                assert!((fd - j[r][c]).abs() < 1e-6, "du{}/d{c}: {fd} vs {}", r + 1, j[r][c]);
            }
        }
    }
}
