//! The gain designed for the held loop (`design --objective max-sampled-step`): the K whose sampled-data
//! certificate ([`super::sampled_lkf`]) proves the largest communication step h* at a small error level,
//! with ||K|| bounded. docs/held-loop.md has the derivation and the figures.
//!
//! The certificate's LMIs are bilinear in K and (P, U): Gamma = [A + G_k + dG, B K - G_k] meets P in
//! sym(J^T P Gamma) and U in the Schur block h U Gamma. For a fixed K they are LMIs in (P, U, N), for fixed
//! (P, U) LMIs in (K, N) (N never multiplies K). So the design alternates:
//!
//! 1. a start: the K that makes A(alpha) + B K + h D decay with a common P at the largest h (the necessary
//!    condition of [`super::sampled_lkf::necessary_step`], an LMI in (Y = P^-1, Ka = K Y) like the paper's
//!    design, bisected in h): every certificate of the functional implies it, so it bounds what the search can
//!    reach (for gains with ||K Y|| under the bound), and its K is a good start;
//! 2. from the certificate at the step h certified, the K-step: P and U kept, (K, N) chosen to minimise the
//!    largest eigenvalue t over every vertex LMI at a trial step h' = h * growth; t < 0 makes K a candidate,
//!    and the P-step, a certificate of the new K at h' ([`super::sampled_lkf::certify`], checked by nalgebra),
//!    decides. Accepted: h = h', and the next K-step starts from the new certificate's P and U (so P and K
//!    alternate). Refused: the growth is square-rooted, down to [`FINEST_GROWTH`]. The certified h never falls.
//!
//! A P-step that also minimises t (rather than the certificate's feasibility solve) was tried first: clarabel
//! stops on numerical errors there (minimising t drives U and N large), and the K-step from its unconverged
//! point went the wrong way. The certificate's interior point is a better place to start a K-step from.

use super::error_dynamics::{self, M3};
use super::lmi::{Affine, Sdp};
use super::sampled_lkf::{self, certify, dm, rate, selectors, Certificate, Region, MARGIN};
use super::synthesis;
use nalgebra::{DMatrix, RowVector3, Vector3};

/// The first growth of the trial step.
pub const GROWTH: f64 = 1.08;
/// The growth below which the search stops (the last certified step is within this factor of the next).
pub const FINEST_GROWTH: f64 = 1.01;
/// At most this many K-steps in all.
pub const MAX_STEPS: usize = 60;
/// Y <= this times I in the start's design and P_d <= this times I for the held models (with Y, P_d >= I):
/// bounds the conditioning, and the margins maximised.
pub const P_CONDITION: f64 = 1e4;

/// The design's result.
#[derive(Clone, Debug)]
pub struct SampledGain {
    pub k: [f64; 3],
    /// The step the start (the necessary condition's design) reached: the search's cap. No gain with
    /// ||K Y|| <= max_gain (Y = P^-1 <= P_CONDITION I) passes the necessary condition beyond it; a gain of
    /// norm max_gain with a larger K Y might, so it is the design's measure of the room left, not a proof.
    pub necessary_step_s: f64,
    /// The certificate at the largest step certified, and that step.
    pub h_star_s: f64,
    pub certificate: Certificate,
    /// K-steps taken.
    pub steps: usize,
}

/// The region the design works on: the held loop at error level c for a gain of norm `k_norm`.
fn region_for(k_norm: f64, c: f64) -> Region {
    Region::held_loop(&[k_norm, 0.0, 0.0], c)
}

/// The necessary condition's design at step h: Y >= I, Y <= P_CONDITION I, ||Ka|| <= max_gain and
/// sym((A(alpha) + h D) Y + B Ka) + 2 lambda Y < 0 at every (alpha, D) vertex; K = Ka Y^-1 (||K|| <= ||Ka||).
fn necessary_design(region: &Region, h: f64, decay: f64, max_gain: f64, held: &[Model]) -> Option<[f64; 3]> {
    let mut sdp = Sdp::new();
    let y = sdp.symmetric(3);
    let ka = sdp.matrix(1, 3);
    sdp.psd(y.minus(&Affine::identity(3)));
    sdp.psd(Affine::identity(3).scale(P_CONDITION).minus(&y));
    let bka = ka.left(&DMatrix::from_element(3, 1, 1.0));
    for vertex in &region.alphas {
        for drift in &vertex.drift_rate {
            let a = error_dynamics::a(vertex.alpha) + drift * h;
            let lyap = y.left(&dm(&a)).plus_transpose().plus(&bka.plus_transpose()).plus(&y.scale(2.0 * decay));
            sdp.psd_margin(lyap.scale(-1.0), MARGIN);
        }
    }
    for (ad, bd) in held {
        // [[Y, (A_d Y + B_d Ka)^T], [A_d Y + B_d Ka, Y]] > 0: (A_d + B_d K)^T P (A_d + B_d K) < P.
        let m = y.left(&dm(ad)).plus(&ka.left(&DMatrix::from_column_slice(3, 1, bd.as_slice())));
        sdp.psd_margin(Affine::blocks(&[&[&y, &m.transpose()], &[&m, &y]]), MARGIN);
    }
    sdp.psd(gain_bound(&ka, max_gain));
    let s = sdp.solve();
    if !s.is_solved() {
        return None;
    }
    let k = ka.eval(&s.x) * y.eval(&s.x).try_inverse()?;
    Some([k[0], k[1], k[2]])
}

/// A frozen-term model of the linear sampled loop at the communication step asked for:
/// e_{k+1} = (A_d + B_d K) e_k ([`synthesis::sampled_models`], as the default gain's design has them).
type Model = (M3, Vector3<f64>);

/// The held models' own Lyapunov matrix for a fixed K: P_d >= I with (A_d + B_d K)^T P_d (A_d + B_d K) < P_d
/// at every model, the margin maximised (P_d <= P_CONDITION I). None if no P_d does (K fails the step).
fn held_lyapunov(k: &[f64; 3], held: &[Model]) -> Option<DMatrix<f64>> {
    let mut sdp = Sdp::new();
    let p = sdp.symmetric(3);
    let (s_idx, _) = sdp.scalar();
    sdp.psd(p.minus(&Affine::identity(3)));
    sdp.psd(Affine::identity(3).scale(P_CONDITION).minus(&p));
    let kr = RowVector3::from_row_slice(k);
    for (ad, bd) in held {
        let m = dm(&(ad + bd * kr));
        let pm = p.left(&DMatrix::identity(3, 3)).right(&m);
        let block = Affine::blocks(&[&[&p, &pm.transpose()], &[&pm, &p]]);
        sdp.psd(block.minus(&slack(s_idx, 6)));
    }
    sdp.minimize(s_idx, -1.0);
    sdp.set_tolerance(1e-7);
    let s = sdp.solve();
    (s.is_solved() && s.x[s_idx] > MARGIN).then(|| p.eval(&s.x))
}

/// [[mu I, K^T], [K, mu]] >= 0, i.e. ||K|| <= mu, for a 1 x 3 expression K.
fn gain_bound(k: &Affine, mu: f64) -> Affine {
    let muc = Affine::constant(DMatrix::identity(3, 3) * mu);
    let m1 = Affine::constant(DMatrix::from_element(1, 1, mu));
    Affine::blocks(&[&[&muc, &k.transpose()], &[k, &m1]])
}

/// A P-step's or K-step's point is only a trial for the next step (whatever it gives is certified again by
/// [`certify`] before it counts), so an iterate at which clarabel stopped on a numerical error or the
/// iteration limit serves too, if it is finite: minimising t drives U and N large, where clarabel's
/// progress stalls before its tolerances are met.
fn usable(s: &super::lmi::Solution) -> bool {
    !s.is_infeasible() && s.x.iter().all(|x| x.is_finite())
}

/// t I as an expression (t the variable at index `t`).
fn slack(t: usize, n: usize) -> Affine {
    Affine { constant: DMatrix::zeros(n, n), terms: vec![(t, DMatrix::identity(n, n))] }
}

/// The K-step: P and U fixed, min t over (K, N) with every vertex LMI <= t I and ||K|| <= max_gain.
/// The same conditions as [`sampled_lkf::conditions`], with Gamma = Gamma(0) + [0, B K] affine in K.
fn k_step(
    p: &DMatrix<f64>,
    u: &DMatrix<f64>,
    region: &Region,
    h: f64,
    decay: f64,
    max_gain: f64,
    held: Option<(&[Model], &DMatrix<f64>)>,
) -> Option<(f64, [f64; 3])> {
    let mut sdp = Sdp::new();
    let kv = sdp.matrix(1, 3);
    let n = sdp.matrix(6, 3);
    let (t, _) = sdp.scalar();
    sdp.psd(gain_bound(&kv, max_gain));
    if let Some((held, pd)) = held {
        let pd_c = Affine::constant(pd.clone());
        for (ad, bd) in held {
            // P_d (A_d + B_d K), affine in K; the block as in held_lyapunov, with P_d fixed.
            let m =
                Affine::constant(pd * dm(ad)).plus(&kv.left(&(pd * DMatrix::from_column_slice(3, 1, bd.as_slice()))));
            sdp.psd_margin(Affine::blocks(&[&[&pd_c, &m.transpose()], &[&m, &pd_c]]), MARGIN);
        }
    }
    let eps = (-2.0 * decay * h).exp();
    let (j, e) = selectors();
    let jt_p = j.transpose() * p;
    let bk = Affine::blocks(&[&[&Affine::zeros(3, 3), &kv.left(&DMatrix::from_element(3, 1, 1.0))]]);
    let common = Affine::constant(&jt_p * &j * (2.0 * decay)).plus(&n.right(&e).plus_transpose());
    // Gamma(K) = rate(0, ...) + [0, B K].
    let gamma = |alpha: f64, held: &M3, drift: &M3| Affine::constant(rate(&[0.0; 3], alpha, held, drift)).plus(&bk);
    let psi = |g: &Affine| common.plus(&g.left(&jt_p).plus_transpose());
    let hn = n.scale(h);
    let mut lmis = vec![];
    for vertex in &region.alphas {
        for held in &region.held {
            let g0 = gamma(vertex.alpha, held, &M3::zeros());
            let ug = g0.left(u).scale(h);
            let minus_hu = Affine::constant(u * -h);
            lmis.push(Affine::blocks(&[&[&psi(&g0), &ug.transpose()], &[&ug, &minus_hu]]));
            for drift in &vertex.drift_rate {
                let corner = psi(&gamma(vertex.alpha, held, &(drift * h)));
                let minus_heu = Affine::constant(u * (-h * eps));
                lmis.push(Affine::blocks(&[&[&corner, &hn], &[&hn.transpose(), &minus_heu]]));
            }
        }
    }
    for m in lmis {
        sdp.psd(slack(t, 9).minus(&m));
    }
    sdp.minimize(t, 1.0);
    sdp.set_tolerance(1e-7);
    let s = sdp.solve();
    if !usable(&s) {
        return None;
    }
    let k = kv.eval(&s.x);
    Some((s.x[t], [k[0], k[1], k[2]]))
}

fn norm(k: &[f64; 3]) -> f64 {
    k.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The largest step the necessary condition allows any gain of norm <= max_gain, and that design's K:
/// bisected in log h to 1%.
pub fn necessary_limit(c: f64, decay: f64, max_gain: f64, held: &[Model]) -> Option<(f64, [f64; 3])> {
    let region = region_for(max_gain, c);
    let (mut lo, mut hi) = (1e-5, 0.1);
    let mut best = (lo, necessary_design(&region, lo, decay, max_gain, held)?);
    while hi / lo > 1.01 {
        let mid = (lo * hi).sqrt();
        match necessary_design(&region, mid, decay, max_gain, held) {
            Some(k) => {
                best = (mid, k);
                lo = mid;
            }
            None => hi = mid,
        }
    }
    Some(best)
}

/// `design --objective max-sampled-step`: the gain with ||K|| <= max_gain whose certificate at error level c
/// proves the largest step (see the module's notes). With `comm_step`, every K of the search also keeps the
/// linear sampled loop's frozen-term models at that step decreasing a common quadratic form (the default
/// gain's sampled design, [`synthesis::sampled_models`]), with its own matrix P_d, found for each K.
/// None if not even the start is certified at any step.
pub fn max_sampled_step(c: f64, decay: f64, max_gain: f64, comm_step: Option<f64>) -> Option<SampledGain> {
    let region = region_for(max_gain, c);
    let held: Vec<Model> = comm_step.map(synthesis::sampled_models).unwrap_or_default();
    // The cap: no gain of this norm does better, with or without the held models. The start: the best gain
    // for the necessary condition that the held models accept (one Y for both: conservative, but a start).
    let (necessary, free_start) = necessary_limit(c, decay, max_gain, &[])?;
    let k0 = if held.is_empty() { free_start } else { necessary_limit(c, decay, max_gain, &held)?.1 };
    let (mut h, mut cert) = sampled_lkf::largest_step(&k0, &region, decay, necessary)?;
    let mut k = k0;
    let mut growth = GROWTH;
    let mut steps = 0;
    while growth > FINEST_GROWTH && steps < MAX_STEPS {
        let trial = (h * growth).min(necessary);
        if trial <= h {
            break;
        }
        steps += 1;
        // The K-step at the trial step with the P and U of the certificate at the step certified.
        let p = DMatrix::from_fn(3, 3, |i, j| cert.p[i][j]);
        let u = DMatrix::from_fn(3, 3, |i, j| cert.u[i][j]);
        let p_held = if held.is_empty() {
            None
        } else {
            let Some(pd) = held_lyapunov(&k, &held) else { break };
            Some(pd)
        };
        if let Some((t, next)) =
            k_step(&p, &u, &region, trial, decay, max_gain, p_held.as_ref().map(|pd| (held.as_slice(), pd)))
        {
            if t < 0.0 {
                // The P-step: a certificate of the new K at the trial step, checked by nalgebra.
                if let Some(c) = certify(&next, &region, trial, decay) {
                    (k, h, cert) = (next, trial, c);
                    continue;
                }
            }
        }
        growth = growth.sqrt();
    }
    debug_assert!(norm(&k) <= max_gain * (1.0 + 1e-6));
    Some(SampledGain { k, necessary_step_s: necessary, h_star_s: h, certificate: cert, steps })
}
