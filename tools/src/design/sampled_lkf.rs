//! The sampled-data certificate of the held loop: an input-delay Lyapunov-Krasovskii functional (Fridman,
//! "A refined input delay approach to sampled-data control", Automatica 2010) with the descriptor method
//! and a free-matrix bound of the integral term, posed as LMIs at the vertices of the uncertainty and
//! checked again with nalgebra eigenvalues. docs/held-loop.md has the derivation.
//!
//! The model (u held from the communication point t_k, alpha held too, tau = t - t_k in [0, h_k), h_k <= h):
//!
//! ```text
//! e'(t) = (A(alpha) + dG(t)) e(t) + B K e(t_k) + G(t_k) (e(t) - e(t_k)),   dG(t) = G(t) - G(t_k),
//! G e = [0, -(z_m e1 + x_s e3), y_m e1 + x_s e2]   (the terms the controller cancels at t_k),
//! ```
//!
//! with the master in its attractor box ([`MASTER_BOX`]), dG = tau D with D in a box of the rates of z_m, x_s,
//! y_m per end of the family ([`MASTER_RATES`], plus the error's own rate in x_s), and the slave within
//! error level c of the master. The functional, on [t_k, t_k+1),
//!
//! ```text
//! V(t) = e^T P e + (h - tau) int_{t_k}^t exp(2 lambda (s - t)) e'(s)^T U e'(s) ds,   P >= I,
//! ```
//!
//! satisfies V' + 2 lambda V <= 0 when the LMIs hold; its integral term is >= 0 and vanishes at every
//! communication point, so for every start e(t_k) in the level set {e^T P e <= c^2}, every alpha switching
//! at communication points and every step h_k <= h:
//!
//! - e(t)^T P e(t) <= exp(-2 lambda tau) e(t_k)^T P e(t_k) between the points (the level set is invariant,
//!   and ||e(t)|| <= c because P >= I: this is what keeps x_s = x_m + e1 within the region assumed), and
//! - V(e(t_{k+1})) <= exp(-2 lambda h_k) V(e(t_k)): the decay per step.
//!
//! Why this functional and this bound: the free-matrix bound -int e'^T U e' <= tau eta^T N U^-1 N^T eta +
//! 2 eta^T N (e - e_k) is Jensen's inequality made affine in tau (minimised over N it is Jensen's
//! (e - e_k)^T U (e - e_k) / tau), so the conditions are affine in tau and hold for every tau in [0, h] when
//! they hold at tau = 0 and tau = h. dG = tau D enters affinely, so at tau = 0 dG vanishes exactly and at
//! tau = h it spans h times the speed box: the sharp intersample bound, not h times it everywhere.
//! G(t_k) enters only the intersample drift, as the model has it, so the cancellation at t_k is kept.

use super::error_dynamics::{self, held_term, M3};
use super::lmi::{Affine, Sdp, Solution};
use nalgebra::{DMatrix, SymmetricEigen};

/// The box the master's state stays in over the whole family, alpha switching anywhere in [0, 1]: measured
/// on long trajectories (alpha fixed at 0, 0.2, ..., 1, and alpha drawn uniformly every 0.1 s, which pushes
/// the trajectory furthest: x in [-26.24, 25.35], y in [-31.13, 29.95], z in [2.52, 50.85]) with a margin
/// of about 2 on each side; tools/tests/sampled_certificate.rs checks it.
pub const MASTER_BOX: [(f64, f64); 3] = [(-28.0, 28.0), (-33.0, 33.0), (0.5, 53.0)];

/// Bounds on |x_m'|, |y_m'|, |z_m'| on those trajectories (measured 620.4, 873.0, 669.8), with margin: what
/// the certificate assumed before the per-alpha rate boxes ([`MASTER_RATES`]), kept for the comparison.
pub const MASTER_SPEED: [f64; 3] = [700.0, 950.0, 730.0];

/// The rates of the master's (z, x, y) (in that order, the order of [`held_term`]'s arguments) under the field
/// at alpha = 0 (first) and at alpha = 1 (second), at every state the master visits under any switching:
/// ranges measured on the same trajectories as [`MASTER_BOX`] (alpha 0: z' in [-218.9, 678.6], x' in
/// [-190.4, 198.1], y' in [-477.9, 504.2]; alpha 1: z' in [-234.3, 667.7], x' in [-666.3, 693.2], y' in
/// [-939.5, 978.2]) with a margin of 10% of the largest magnitude, rounded out; tools/tests/sampled_certificate.rs
/// checks them.
///
/// Why per alpha: the field is affine in alpha, f(m, alpha) = (1 - alpha) f(m, 0) + alpha f(m, 1), so over a
/// step with alpha held, the mean rate D = (G(t) - G(t_k)) / tau is (1 - alpha) D0 + alpha D1 with D0, D1 in
/// these boxes, and (alpha, D) lies in the convex hull of {0} x box 0 and {1} x box 1: the vertices pair
/// alpha = 0 with box 0's corners only. Lorenz moves much slower than Chen (x' 198 against 693). Both fields
/// are evaluated at every state visited, whatever alpha brought the master there, because alpha may switch
/// to any value at the next communication point: that makes the alpha = 1 box wider than the speeds seen
/// along the trajectories ([`MASTER_SPEED`], which measured each state's rate under its own alpha only).
pub const MASTER_RATES: [[(f64, f64); 3]; 2] =
    [[(-290.0, 750.0), (-210.0, 220.0), (-530.0, 555.0)], [(-305.0, 735.0), (-735.0, 765.0), (-1040.0, 1080.0)]];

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

/// Margin of the strict LMIs.
pub(crate) const MARGIN: f64 = 1e-7;

/// One alpha vertex of the uncertainty and the corners of D = dG / tau that go with it.
#[derive(Clone, Debug)]
pub struct AlphaVertex {
    pub alpha: f64,
    pub drift_rate: Vec<M3>,
}

/// The uncertainty the certificate covers: the corners of G(t_k), and the alpha vertices each with its corners
/// of D = dG / tau. The LMIs are affine in (alpha, G(t_k), D) jointly, so these vertices suffice.
#[derive(Clone, Debug)]
pub struct Region {
    pub held: Vec<M3>,
    pub alphas: Vec<AlphaVertex>,
}

fn corners(ranges: [(f64, f64); 3]) -> Vec<M3> {
    let mut out = vec![];
    for z in [ranges[0].0, ranges[0].1] {
        for x in [ranges[1].0, ranges[1].1] {
            for y in [ranges[2].0, ranges[2].1] {
                out.push(held_term(z, x, y));
            }
        }
    }
    out.dedup();
    out
}

impl Region {
    /// The held loop at error level c: the master in [`MASTER_BOX`] with its rates in [`MASTER_RATES`],
    /// ||e|| <= c. Then x_s = x_m + e1 lies in the x range widened by c, and its rate is x_m' + e1' with
    /// |e1'| = |(25 alpha + 10)(e2 - e1) + K e_k| <= (35 sqrt 2 + ||K||) c: the x rate range widened by that.
    pub fn held_loop(k: &[f64; 3], c: f64) -> Self {
        let [bx, by, bz] = MASTER_BOX;
        let k_norm = k.iter().map(|x| x * x).sum::<f64>().sqrt();
        let widen = (35.0 * 2f64.sqrt() + k_norm) * c;
        Region {
            held: corners([bz, (bx.0 - c, bx.1 + c), by]),
            alphas: [0.0, 1.0]
                .into_iter()
                .zip(MASTER_RATES)
                .map(|(alpha, [z, x, y])| AlphaVertex {
                    alpha,
                    drift_rate: corners([z, (x.0 - widen, x.1 + widen), y]),
                })
                .collect(),
        }
    }

    /// The region with one box of speeds for every alpha ([`MASTER_SPEED`]): what the certificate assumed
    /// before [`MASTER_RATES`], for the comparison of what each buys.
    pub fn held_loop_single_speed_box(k: &[f64; 3], c: f64) -> Self {
        let mut r = Self::held_loop(k, c);
        let k_norm = k.iter().map(|x| x * x).sum::<f64>().sqrt();
        let xs_speed = MASTER_SPEED[0] + (35.0 * 2f64.sqrt() + k_norm) * c;
        let drift =
            corners([(-MASTER_SPEED[2], MASTER_SPEED[2]), (-xs_speed, xs_speed), (-MASTER_SPEED[1], MASTER_SPEED[1])]);
        for v in &mut r.alphas {
            v.drift_rate = drift.clone();
        }
        r
    }

    /// The linear sampled loop alone at fixed alpha (G = dG = 0): for the comparison with the exact
    /// zero-order-hold limit.
    pub fn linear(alpha: f64) -> Self {
        Region { held: vec![M3::zeros()], alphas: vec![AlphaVertex { alpha, drift_rate: vec![M3::zeros()] }] }
    }
}

/// A certificate: the functional's matrices, and what the nalgebra check found.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Certificate {
    pub h: f64,
    pub decay: f64,
    pub p: [[f64; 3]; 3],
    pub u: [[f64; 3]; 3],
    /// The free matrix N (6 x 3), row by row.
    pub n: Vec<[f64; 3]>,
    /// The number of LMIs (vertices at tau = 0 and tau = h).
    pub lmis: usize,
    /// The largest eigenvalue over every vertex LMI, recomputed with nalgebra: negative for a proof.
    pub worst_eigenvalue: f64,
    /// eig(P), ascending: the smallest is 1 (P >= I, the normalisation that makes ||e|| <= c in the level set).
    pub eig_p: [f64; 3],
}

pub(crate) fn dm(m: &M3) -> DMatrix<f64> {
    DMatrix::from_iterator(3, 3, m.iter().copied())
}

fn rows3(m: &DMatrix<f64>) -> [[f64; 3]; 3] {
    [0, 1, 2].map(|r| [m[(r, 0)], m[(r, 1)], m[(r, 2)]])
}

fn from_rows(r: &[[f64; 3]; 3]) -> DMatrix<f64> {
    DMatrix::from_fn(3, 3, |i, j| r[i][j])
}

/// Gamma with e'(t) = Gamma eta on a vertex, eta = (e, e_k): Gamma = [A + G_k + dG, B K - G_k].
pub(crate) fn rate(k: &[f64; 3], alpha: f64, held: &M3, drift: &M3) -> DMatrix<f64> {
    let f = error_dynamics::a(alpha) + held + drift;
    let h = error_dynamics::b() * nalgebra::RowVector3::from_row_slice(k) - held;
    let mut r = DMatrix::zeros(3, 6);
    r.view_mut((0, 0), (3, 3)).copy_from(&dm(&f));
    r.view_mut((0, 3), (3, 3)).copy_from(&dm(&h));
    r
}

/// (J, E) with e = J eta and e - e_k = E eta.
pub(crate) fn selectors() -> (DMatrix<f64>, DMatrix<f64>) {
    let mut j = DMatrix::zeros(3, 6);
    j.view_mut((0, 0), (3, 3)).fill_with_identity();
    let mut e = j.clone();
    e.view_mut((0, 3), (3, 3)).copy_from(&-DMatrix::<f64>::identity(3, 3));
    (j, e)
}

/// The decision variables of the functional: P, U and the free matrix N (6 x 3).
pub(crate) struct Variables {
    pub p: Affine,
    pub u: Affine,
    pub n: Affine,
}

/// The vertex LMIs, each as an expression that must be negative definite. With e' = Gamma eta substituted
/// (no descriptor multipliers: for a fixed K that is exact at each vertex, where a common multiplier is not),
///
/// ```text
/// V' + 2 lambda V <= eta^T [Psi + (h - tau) Gamma^T U Gamma + tau N (eps U)^-1 N^T] eta,
/// Psi = sym(J^T P Gamma) + 2 lambda J^T P J + sym(N E),  eps = exp(-2 lambda h),
/// ```
///
/// affine in tau, and in (alpha, G_k, dG) apart from Gamma^T U Gamma, which is matrix-convex in them: the
/// vertices suffice. Each end by its Schur complement: tau = 0 (dG = 0) [[Psi, h Gamma^T U], [h U Gamma,
/// -h U]], tau = h (dG = h D) [[Psi, h N], [h N^T, -h eps U]].
pub(crate) fn conditions(
    k: &[f64; 3],
    region: &Region,
    h: f64,
    decay: f64,
    v: &Variables,
) -> (Vec<Affine>, Vec<usize>) {
    let eps = (-2.0 * decay * h).exp();
    let (j, e) = selectors();
    let common = v.p.left(&j.transpose()).right(&j).scale(2.0 * decay).plus(&v.n.right(&e).plus_transpose());
    let psi = |g: &DMatrix<f64>| common.plus(&v.p.left(&j.transpose()).right(g).plus_transpose());
    let hn = v.n.scale(h);
    let (mut out, mut at_start) = (vec![], vec![]);
    for vertex in &region.alphas {
        let alpha = vertex.alpha;
        for held in &region.held {
            let g0 = rate(k, alpha, held, &M3::zeros());
            let ug = v.u.right(&g0).scale(h);
            at_start.push(out.len());
            at_start.push(out.len() + 1);
            out.push(Affine::blocks(&[&[&psi(&g0), &ug.transpose()], &[&ug, &v.u.scale(-h)]]));
            for drift in &vertex.drift_rate {
                let corner = psi(&rate(k, alpha, held, &(drift * h)));
                out.push(Affine::blocks(&[&[&corner, &hn], &[&hn.transpose(), &v.u.scale(-h * eps)]]));
            }
        }
    }
    (out, at_start)
}

/// The same conditions rebuilt from numbers with nalgebra (not from the solver's expressions), and their
/// largest eigenvalue.
fn recheck(k: &[f64; 3], region: &Region, h: f64, decay: f64, c: &Certificate) -> f64 {
    let eps = (-2.0 * decay * h).exp();
    let (p, u) = (from_rows(&c.p), from_rows(&c.u));
    let n = DMatrix::from_fn(6, 3, |i, j| c.n[i][j]);
    let (j, e) = selectors();
    let sym = |m: DMatrix<f64>| &m + m.transpose();
    let common = j.transpose() * &p * &j * (2.0 * decay) + sym(&n * &e);
    let psi = |g: &DMatrix<f64>| &common + sym(j.transpose() * &p * g);
    let block = |a: &DMatrix<f64>, b: &DMatrix<f64>, d: &DMatrix<f64>| {
        let mut m = DMatrix::zeros(9, 9);
        m.view_mut((0, 0), (6, 6)).copy_from(a);
        m.view_mut((0, 6), (6, 3)).copy_from(b);
        m.view_mut((6, 0), (3, 6)).copy_from(&b.transpose());
        m.view_mut((6, 6), (3, 3)).copy_from(d);
        m
    };
    let largest = |m: &DMatrix<f64>| SymmetricEigen::new((m + m.transpose()) * 0.5).eigenvalues.max();
    let mut worst = f64::NEG_INFINITY;
    for vertex in &region.alphas {
        let alpha = vertex.alpha;
        for held in &region.held {
            let g0 = rate(k, alpha, held, &M3::zeros());
            worst = worst.max(largest(&block(&psi(&g0), &(g0.transpose() * &u * h), &(&u * -h))));
            for drift in &vertex.drift_rate {
                let g = rate(k, alpha, held, &(drift * h));
                worst = worst.max(largest(&block(&psi(&g), &(&n * h), &(&u * (-h * eps)))));
            }
        }
    }
    worst
}

/// At most this many violated vertex LMIs join the active set per round of [`solve_by_cuts`].
const CUTS_PER_ROUND: usize = 24;

/// Solves `base` with the vertex conditions `lmis` (each to be negative definite, with [`MARGIN`]), posing
/// only those that the solution needs: a round solves with the active set, evaluates every other condition at
/// the solution, and adds the most violated ones, until none is. Most vertices are never active, and a
/// solve with a few dozen LMIs of size 9 is several times faster than with all of them. Exact: the answer
/// satisfies every condition (to the solver's tolerance; the nalgebra recheck decides), and an infeasible
/// subset proves the whole set infeasible. `active` starts the first round (empty: `first`, the tau = 0
/// vertices and one tau = h vertex of each) and returns the set the solution needed, to start the next
/// related problem from. Should a round stop on anything but a solution or infeasibility, the next poses
/// every condition.
pub(crate) fn solve_by_cuts(base: &Sdp, lmis: &[Affine], first: &[usize], active: &mut Vec<usize>) -> Option<Solution> {
    if active.is_empty() {
        active.extend_from_slice(first);
    }
    let pose = |set: &[usize]| {
        let mut sdp = base.clone();
        for &i in set {
            sdp.psd_margin(lmis[i].scale(-1.0), MARGIN);
        }
        sdp.solve()
    };
    loop {
        let s = pose(active);
        if s.is_infeasible() {
            return None;
        }
        if !s.is_solved() {
            // A subset leaves the free variables loosely bounded, and clarabel can stop on a numerical
            // error there: then this problem with every condition, as without cuts (the active set kept
            // for the next problem).
            let all: Vec<usize> = (0..lmis.len()).collect();
            let s = pose(&all);
            return s.is_solved().then_some(s);
        }
        let mut violated: Vec<(f64, usize)> = (0..lmis.len())
            .filter(|i| !active.contains(i))
            .map(|i| {
                let m = lmis[i].eval(&s.x);
                (SymmetricEigen::new((&m + m.transpose()) * 0.5).eigenvalues.max(), i)
            })
            .filter(|(largest, _)| *largest > -0.5 * MARGIN)
            .collect();
        if violated.is_empty() {
            return Some(s);
        }
        violated.sort_by(|a, b| b.0.total_cmp(&a.0));
        active.extend(violated.iter().take(CUTS_PER_ROUND).map(|(_, i)| *i));
    }
}

/// The nalgebra check of a certificate (its h and decay) on a region, from its numbers alone: the largest
/// eigenvalue over every vertex LMI, negative for a proof.
pub fn check(k: &[f64; 3], region: &Region, cert: &Certificate) -> f64 {
    recheck(k, region, cert.h, cert.decay, cert)
}

/// Solves the LMIs for (K, region, h, decay); Some only if clarabel finds a point and the nalgebra check
/// confirms every vertex (largest eigenvalue < 0, P >= I).
pub fn certify(k: &[f64; 3], region: &Region, h: f64, decay: f64) -> Option<Certificate> {
    certify_from(k, region, h, decay, &mut vec![])
}

/// As [`certify`], the cutting rounds of `solve_by_cuts` started from `active` (and it updated).
pub fn certify_from(k: &[f64; 3], region: &Region, h: f64, decay: f64, active: &mut Vec<usize>) -> Option<Certificate> {
    let mut sdp = Sdp::new();
    let v = Variables { p: sdp.symmetric(3), u: sdp.symmetric(3), n: sdp.matrix(6, 3) };
    // P >= I fixes the scale (the conditions are homogeneous in P, U, N) and makes ||e|| <= c on the
    // level set. A pure feasibility problem: minimising the level set's elongation as well (P <= t I,
    // t minimised) took twice the iterations and ended AlmostSolved without a rounder P.
    sdp.psd(v.p.minus(&Affine::identity(3)));
    sdp.set_tolerance(1e-6);
    let (lmis, first) = conditions(k, region, h, decay, &v);
    let count = lmis.len();
    let s = solve_by_cuts(&sdp, &lmis, &first, active)?;
    // The conditions are homogeneous in (P, U, N): scaled so that lambda_min(P) = 1 exactly, the level set
    // {e^T P e <= c^2} is as large as the normalisation P >= I allows (the solver's centre has more).
    let p = v.p.eval(&s.x);
    let p = (&p + p.transpose()) * 0.5;
    let scale = 1.0 / SymmetricEigen::new(p.clone()).eigenvalues.min();
    if !(scale.is_finite() && scale > 0.0) {
        return None;
    }
    let p = p * scale;
    let n = v.n.eval(&s.x) * scale;
    let mut cert = Certificate {
        h,
        decay,
        p: rows3(&p),
        u: rows3(&(v.u.eval(&s.x) * scale)),
        n: (0..6).map(|i| [n[(i, 0)], n[(i, 1)], n[(i, 2)]]).collect(),
        lmis: count,
        worst_eigenvalue: 0.0,
        eig_p: [0.0; 3],
    };
    let mut eig = SymmetricEigen::new(p).eigenvalues.as_slice().to_vec();
    eig.sort_by(f64::total_cmp);
    cert.eig_p = [eig[0], eig[1], eig[2]];
    cert.worst_eigenvalue = recheck(k, region, h, decay, &cert);
    (cert.worst_eigenvalue < 0.0 && cert.eig_p[0] >= 1.0 - 1e-12).then_some(cert)
}

/// A step no certificate of this functional can exceed: at eta = (e, e) (e = e_k, so e - e_k = 0) the
/// tau = h condition reads e^T [sym(P (A(alpha) + B K + h D)) + 2 lambda P] e < 0, the G(t_k) terms cancelling
/// (they multiply the drift only). So a certificate at h gives a P >= I for which A(alpha) + B K + h D decays
/// at rate lambda at every (alpha, D) vertex, and then at every step below h too (the rate boxes contain 0).
/// That 3x3 problem (a few ms a solve) is bisected in log h to 1% below `h_hi`: an upper end of the bracket
/// for [`largest_step`]. None if it fails at 1 ns.
pub fn necessary_step(k: &[f64; 3], region: &Region, decay: f64, h_hi: f64) -> Option<f64> {
    let bk = error_dynamics::b() * nalgebra::RowVector3::from_row_slice(k);
    let feasible = |h: f64| {
        let mut sdp = Sdp::new();
        let p = sdp.symmetric(3);
        sdp.psd(p.minus(&Affine::identity(3)));
        for vertex in &region.alphas {
            for drift in &vertex.drift_rate {
                let closed = error_dynamics::a(vertex.alpha) + bk + drift * h;
                let lyap = p.right(&dm(&closed)).plus_transpose().plus(&p.scale(2.0 * decay));
                sdp.psd_margin(lyap.scale(-1.0), MARGIN);
            }
        }
        sdp.solve().is_solved()
    };
    if feasible(h_hi) {
        return Some(h_hi);
    }
    let (mut lo, mut hi) = (1e-9, h_hi);
    if !feasible(lo) {
        return None;
    }
    while hi / lo > 1.01 {
        let mid = (lo * hi).sqrt();
        if feasible(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(hi)
}

/// The largest step certified, to 3% in h, at most `h_hi`. The bracket: above by [`necessary_step`] (or
/// `h_hi`, tried first when the necessary bound does not fall below it), below by 0.85 of that (the
/// certified step has been 85 to 95% of the necessary bound), shrunk by 4 until certified; then bisected in
/// log h. The cutting rounds of each solve start from the previous solve's active vertices. None if not
/// even 1e-9 s is certified.
pub fn largest_step(k: &[f64; 3], region: &Region, decay: f64, h_hi: f64) -> Option<(f64, Certificate)> {
    largest_step_from(k, region, decay, h_hi, &mut vec![])
}

/// As [`largest_step`], the cutting rounds started from `active` (the active vertices of a related search,
/// such as the previous level's) and it updated.
pub fn largest_step_from(
    k: &[f64; 3],
    region: &Region,
    decay: f64,
    h_hi: f64,
    active: &mut Vec<usize>,
) -> Option<(f64, Certificate)> {
    let cap = necessary_step(k, region, decay, h_hi)?;
    let mut ok = |h: f64| certify_from(k, region, h, decay, active);
    if let Some(c) = ok(cap) {
        return Some((cap, c));
    }
    let mut hi = cap;
    let mut next = cap * 0.85;
    let mut best = loop {
        if next < 1e-9 {
            return None;
        }
        if let Some(c) = ok(next) {
            break (next, c);
        }
        hi = next;
        next /= 4.0;
    };
    let mut lo = best.0;
    while hi / lo > 1.03 {
        let mid = (lo * hi).sqrt();
        match ok(mid) {
            Some(c) => {
                best = (mid, c);
                lo = mid;
            }
            None => hi = mid,
        }
    }
    Some(best)
}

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
    let mut upper = super::sampled::h_max(k).unwrap_or(1e-3).min(0.2);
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
        let solves = super::lmi::solves_on_this_thread();
        let levels = table(k, decay);
        SampledCertificate {
            method: "input-delay Lyapunov-Krasovskii functional (Fridman 2010), e' substituted, free-matrix (affine Jensen) bound; vertices: alpha in {0, 1} x 8 corners of G(t_k) x (tau = 0, and tau = h x the 8 corners of that alpha's box of dG / tau)".into(),
            decay_rate: decay,
            master_box: MASTER_BOX,
            master_rates: MASTER_RATES,
            attractor_scale: ATTRACTOR_SCALE,
            levels,
            solve_time_s: start.elapsed().as_secs_f64(),
            solves: super::lmi::solves_on_this_thread() - solves,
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

    /// h*(c) at the error level c: the smallest tabulated level at or above c that is certified.
    pub fn step_at(&self, c: f64) -> Option<f64> {
        self.levels.iter().find(|l| l.c >= c).and_then(|l| l.h_star_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn region_corners_cover_the_box() {
        let r = Region::held_loop(&[0.0; 3], 1.0);
        assert_eq!(r.held.len(), 8);
        // G[1][0] = -z_m takes both ends of the z range; G[1][2] = -x_s the x range widened by c = 1.
        let g10: Vec<f64> = r.held.iter().map(|g| -g[(1, 0)]).collect();
        assert!(g10.contains(&MASTER_BOX[2].0) && g10.contains(&MASTER_BOX[2].1));
        let g12 = r.held.iter().map(|g| -g[(1, 2)]).fold(f64::NEG_INFINITY, f64::max);
        assert_eq!(g12, MASTER_BOX[0].1 + 1.0);
    }

    #[test]
    fn linear_loop_approaches_the_exact_zero_order_hold_limit() {
        // G = dG = 0, alpha fixed: the exact limit is where the spectral radius of Phi + Gamma B K reaches 1
        // (bisected here on the step matrix alone). The functional is conservative, never optimistic:
        // certified <= exact; measured 3.476 / 3.507 ms (paper, 99%) and 30.9 / 41.3 ms (default, 75%).
        let exact = |k: &[f64; 3], alpha: f64| {
            let (mut lo, mut hi) = (1e-5, 0.2);
            while hi - lo > 1e-7 {
                let mid = 0.5 * (lo + hi);
                let r = crate::design::sampled::spectral_radius(&crate::design::sampled::step_matrix(k, alpha, mid));
                if r < 1.0 {
                    lo = mid
                } else {
                    hi = mid
                }
            }
            lo
        };
        for (k, ratio) in [([-28.3433, -543.0217, 1.0950], 0.98), ([-8.3652, -40.0038, -0.2767], 0.70)] {
            let limit = exact(&k, 0.0);
            let (h, cert) = largest_step(&k, &Region::linear(0.0), 0.0, 0.2).expect("certified at some step");
            assert!(cert.worst_eigenvalue < 0.0);
            assert!(h <= limit * 1.0001, "certified {h} beyond the exact limit {limit}: a wrong LMI");
            assert!(h >= ratio * limit / 1.03, "certified {h} vs exact {limit}: more conservative than stated");
        }
    }

    #[test]
    fn the_recheck_refuses_a_spoiled_certificate() {
        let k = [-28.3433, -543.0217, 1.0950];
        let region = Region::linear(1.0);
        let cert = certify(&k, &region, 1e-3, 0.0).expect("1 ms is certified for the linear loop");
        assert!(recheck(&k, &region, 1e-3, 0.0, &cert) < 0.0);
        let mut spoiled = cert.clone();
        spoiled.u = [[0.0; 3]; 3];
        assert!(recheck(&k, &region, 1e-3, 0.0, &spoiled) >= 0.0);
        // The same P does not prove a step far beyond the exact limit (3.507 ms).
        assert!(recheck(&k, &region, 1e-2, 0.0, &cert) >= 0.0);
    }
}
