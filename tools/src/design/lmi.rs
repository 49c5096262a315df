//! Linear matrix inequalities over clarabel: affine matrix expressions F(x) = F0 + sum_i x_i F_i in the
//! decision variables x, constraints F(x) >= 0, and a linear objective.
//!
//! clarabel's PSD cone takes the upper triangle column by column, (0,0), (0,1), (1,1), (0,2), ...,
//! with off-diagonal entries scaled by sqrt(2) ([`svec`]), as `mat_to_svec` in its source.

/// The solver behind every SDP here, as the gain files record it (the version from Cargo.lock, tools/build.rs).
pub const SOLVER: &str = concat!("clarabel ", env!("SYNCFMU_CLARABEL_VERSION"));
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::DMatrix;

/// F0 + sum over terms of `x[var] * F_var`.
#[derive(Clone, Debug)]
pub struct Affine {
    pub constant: DMatrix<f64>,
    pub terms: Vec<(usize, DMatrix<f64>)>,
}

impl Affine {
    pub fn constant(m: DMatrix<f64>) -> Self {
        Affine { constant: m, terms: vec![] }
    }
    pub fn zeros(rows: usize, cols: usize) -> Self {
        Self::constant(DMatrix::zeros(rows, cols))
    }
    pub fn identity(n: usize) -> Self {
        Self::constant(DMatrix::identity(n, n))
    }
    pub fn shape(&self) -> (usize, usize) {
        self.constant.shape()
    }
    fn map(&self, f: impl Fn(&DMatrix<f64>) -> DMatrix<f64>) -> Self {
        Affine { constant: f(&self.constant), terms: self.terms.iter().map(|(i, m)| (*i, f(m))).collect() }
    }
    pub fn transpose(&self) -> Self {
        self.map(|m| m.transpose())
    }
    pub fn scale(&self, s: f64) -> Self {
        self.map(|m| m * s)
    }
    /// M * self
    pub fn left(&self, m: &DMatrix<f64>) -> Self {
        self.map(|x| m * x)
    }
    /// self * M
    pub fn right(&self, m: &DMatrix<f64>) -> Self {
        self.map(|x| x * m)
    }
    pub fn plus(&self, other: &Affine) -> Self {
        assert_eq!(self.shape(), other.shape(), "adding expressions of different shapes");
        let mut terms = self.terms.clone();
        terms.extend(other.terms.iter().cloned());
        Affine { constant: &self.constant + &other.constant, terms }
    }
    pub fn minus(&self, other: &Affine) -> Self {
        self.plus(&other.scale(-1.0))
    }
    /// self + self^T, the symmetric part twice (A Y + Y A^T from A Y).
    pub fn plus_transpose(&self) -> Self {
        self.plus(&self.transpose())
    }
    /// The block matrix [[a, b], [c, d], ...] of expressions whose shapes fit.
    pub fn blocks(rows: &[&[&Affine]]) -> Self {
        let heights: Vec<usize> = rows.iter().map(|r| r[0].shape().0).collect();
        let widths: Vec<usize> = rows[0].iter().map(|b| b.shape().1).collect();
        let (h, w) = (heights.iter().sum(), widths.iter().sum());
        let mut out = Affine::zeros(h, w);
        let mut r0 = 0;
        for (row, &bh) in rows.iter().zip(&heights) {
            let mut c0 = 0;
            for (block, &bw) in row.iter().zip(&widths) {
                assert_eq!(block.shape(), (bh, bw), "block shapes do not fit");
                let place = |m: &DMatrix<f64>| {
                    let mut big = DMatrix::zeros(h, w);
                    big.view_mut((r0, c0), (bh, bw)).copy_from(m);
                    big
                };
                out.constant += place(&block.constant);
                out.terms.extend(block.terms.iter().map(|(i, m)| (*i, place(m))));
                c0 += bw;
            }
            r0 += bh;
        }
        out
    }
    /// The same expression with one term per variable.
    pub fn collected(&self) -> Self {
        let mut merged: std::collections::BTreeMap<usize, DMatrix<f64>> = Default::default();
        let shape = self.shape();
        for (i, m) in &self.terms {
            *merged.entry(*i).or_insert_with(|| DMatrix::zeros(shape.0, shape.1)) += m;
        }
        Affine { constant: self.constant.clone(), terms: merged.into_iter().collect() }
    }

    pub fn eval(&self, x: &[f64]) -> DMatrix<f64> {
        let mut m = self.constant.clone();
        for (i, f) in &self.terms {
            m += f * x[*i];
        }
        m
    }
}

/// The entries of a symmetric matrix in clarabel's PSD-triangle order.
pub fn svec(m: &DMatrix<f64>) -> Vec<f64> {
    let n = m.nrows();
    let mut out = Vec::with_capacity(n * (n + 1) / 2);
    for col in 0..n {
        for row in 0..=col {
            out.push(if row == col {
                m[(row, col)]
            } else {
                (m[(row, col)] + m[(col, row)]) * std::f64::consts::FRAC_1_SQRT_2
            });
        }
    }
    out
}

/// What the solver returned.
#[derive(Clone, Debug)]
pub struct Solution {
    pub x: Vec<f64>,
    pub status: SolverStatus,
    pub iterations: u32,
    pub solve_time: f64,
    pub objective: f64,
}

impl Solution {
    pub fn is_solved(&self) -> bool {
        matches!(self.status, SolverStatus::Solved | SolverStatus::AlmostSolved)
    }
    pub fn is_infeasible(&self) -> bool {
        matches!(self.status, SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible)
    }
}

extern "C" {
    /// OpenBLAS's thread count for its own calls (Debian's libopenblas, linked by tools/build.rs).
    fn openblas_set_num_threads(threads: std::ffi::c_int);
}

/// clarabel's BLAS and LAPACK calls run on the calling thread alone. Its matrices here are small (the SDPs
/// have a few dozen variables), where OpenBLAS's worker threads only cost: on two cores under load, a design
/// took 0.40 s of wall time (median of 8) against 0.65 s with OpenBLAS's default of one thread per core, and
/// up to 2.4 s when the machine's other work delayed a worker (tools/gains/default.json's command, BENCHMARKS.md).
/// One thread also makes every result independent of the machine's core count.
fn one_blas_thread() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    // SAFETY: a plain setter of OpenBLAS, with no pointer; called before this process's first BLAS call.
    ONCE.call_once(|| unsafe { openblas_set_num_threads(1) });
}

thread_local! {
    static SOLVES: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
}

/// The number of SDPs solved on this thread so far (for the solver figures of a search).
pub fn solves_on_this_thread() -> u64 {
    SOLVES.with(|c| c.get())
}

/// A semidefinite program: minimize c^T x subject to F_j(x) >= 0 for every constraint j.
#[derive(Clone, Default)]
pub struct Sdp {
    variables: usize,
    constraints: Vec<Affine>,
    objective: Vec<(usize, f64)>,
    /// clarabel's gap and feasibility tolerances (None: its defaults, 1e-8).
    tolerance: Option<f64>,
}

impl Sdp {
    pub fn new() -> Self {
        Self::default()
    }
    /// A fresh scalar variable as a 1x1 expression, and its index.
    pub fn scalar(&mut self) -> (usize, Affine) {
        let i = self.variables;
        self.variables += 1;
        (i, Affine { constant: DMatrix::zeros(1, 1), terms: vec![(i, DMatrix::from_element(1, 1, 1.0))] })
    }

    /// A fresh symmetric n x n matrix variable (n(n+1)/2 scalars).
    pub fn symmetric(&mut self, n: usize) -> Affine {
        let mut m = Affine::zeros(n, n);
        for col in 0..n {
            for row in 0..=col {
                let mut e = DMatrix::zeros(n, n);
                e[(row, col)] = 1.0;
                e[(col, row)] = 1.0;
                m.terms.push((self.variables, e));
                self.variables += 1;
            }
        }
        m
    }

    /// A fresh r x c matrix variable.
    pub fn matrix(&mut self, rows: usize, cols: usize) -> Affine {
        let mut m = Affine::zeros(rows, cols);
        for col in 0..cols {
            for row in 0..rows {
                let mut e = DMatrix::zeros(rows, cols);
                e[(row, col)] = 1.0;
                m.terms.push((self.variables, e));
                self.variables += 1;
            }
        }
        m
    }

    /// F(x) >= 0 (positive semidefinite). F must be symmetric (after collecting each variable's terms).
    pub fn psd(&mut self, f: Affine) {
        let (r, c) = f.shape();
        assert_eq!(r, c, "an LMI needs a square expression");
        let f = f.collected();
        let asym = |m: &DMatrix<f64>| (m - m.transpose()).abs().max() / m.abs().max().max(1.0);
        assert!(
            asym(&f.constant) <= 1e-9 && f.terms.iter().all(|(_, m)| asym(m) <= 1e-9),
            "an LMI needs a symmetric expression"
        );
        self.constraints.push(f);
    }

    /// F(x) >= margin I: the strict inequality F > 0 with a margin.
    pub fn psd_margin(&mut self, f: Affine, margin: f64) {
        let n = f.shape().0;
        self.psd(f.minus(&Affine::identity(n).scale(margin)));
    }

    /// Looser stopping tolerances, for feasibility problems whose answer is checked again independently.
    pub fn set_tolerance(&mut self, tol: f64) {
        self.tolerance = Some(tol);
    }

    pub fn minimize(&mut self, var: usize, weight: f64) {
        self.objective.push((var, weight));
    }

    pub fn solve(&self) -> Solution {
        one_blas_thread();
        let n = self.variables;
        let (mut rows, mut cols, mut vals, mut b, mut cones) = (vec![], vec![], vec![], vec![], vec![]);
        let mut row0 = 0;
        for f in &self.constraints {
            let d = f.shape().0;
            // s = b - A x = svec(F0 + sum x_i F_i): b = svec(F0), column i of A = -svec(F_i).
            b.extend(svec(&f.constant));
            for (i, m) in &f.terms {
                for (k, v) in svec(m).into_iter().enumerate() {
                    if v != 0.0 {
                        rows.push(row0 + k);
                        cols.push(*i);
                        vals.push(-v);
                    }
                }
            }
            cones.push(if d == 1 { SupportedConeT::NonnegativeConeT(1) } else { SupportedConeT::PSDTriangleConeT(d) });
            row0 += d * (d + 1) / 2;
        }
        let a = CscMatrix::new_from_triplets(row0, n, rows, cols, vals);
        let p = CscMatrix::zeros((n, n));
        let mut q = vec![0.0; n];
        for &(i, w) in &self.objective {
            q[i] += w;
        }
        let mut builder = DefaultSettingsBuilder::default();
        builder.verbose(false).max_iter(300);
        if let Some(tol) = self.tolerance {
            builder.tol_gap_abs(tol).tol_gap_rel(tol).tol_feas(tol);
        }
        let settings = builder.build().expect("valid settings");
        let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).expect("a well-formed problem");
        solver.solve();
        SOLVES.with(|c| c.set(c.get() + 1));
        let s = &solver.solution;
        Solution {
            x: s.x.clone(),
            status: s.status,
            iterations: s.iterations,
            solve_time: s.solve_time,
            objective: s.obj_val,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn svec_order_and_scaling_by_hand() {
        let m = DMatrix::from_row_slice(3, 3, &[1.0, 2.0, 4.0, 2.0, 3.0, 5.0, 4.0, 5.0, 6.0]);
        let r2 = 2f64.sqrt();
        assert_eq!(svec(&m), vec![1.0, 2.0 * r2, 3.0, 4.0 * r2, 5.0 * r2, 6.0]);
    }

    #[test]
    fn smallest_eigenvalue_bound_by_sdp() {
        // maximize t subject to M - t I >= 0: t = lambda_min(M) = 1 for [[2, 1], [1, 2]].
        let mut sdp = Sdp::new();
        let (t, _) = sdp.scalar();
        let m = DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 1.0, 2.0]);
        let t_i = Affine { constant: DMatrix::zeros(2, 2), terms: vec![(t, DMatrix::identity(2, 2))] };
        sdp.psd(Affine::constant(m).minus(&t_i));
        sdp.minimize(t, -1.0);
        let s = sdp.solve();
        assert!(s.is_solved(), "{:?}", s.status);
        assert!((s.x[t] - 1.0).abs() < 1e-6, "{}", s.x[t]);
    }

    #[test]
    fn off_diagonal_variable_enters_with_the_right_scale() {
        // maximize y subject to [[1, y], [y, 1]] >= 0: y = 1. A wrong sqrt(2) would give 1/sqrt(2) or sqrt(2).
        let mut sdp = Sdp::new();
        let (y, _) = sdp.scalar();
        let mut off = DMatrix::zeros(2, 2);
        off[(0, 1)] = 1.0;
        off[(1, 0)] = 1.0;
        sdp.psd(Affine { constant: DMatrix::identity(2, 2), terms: vec![(y, off)] });
        sdp.minimize(y, -1.0);
        let s = sdp.solve();
        assert!((s.x[y] - 1.0).abs() < 1e-6, "{}", s.x[y]);
    }

    #[test]
    fn infeasible_is_reported() {
        // x >= 1 and -x >= 0 together.
        let mut sdp = Sdp::new();
        let (_, xe) = sdp.scalar();
        sdp.psd(xe.minus(&Affine::identity(1)));
        sdp.psd(xe.scale(-1.0));
        assert!(sdp.solve().is_infeasible());
    }

    #[test]
    fn blocks_place_entries() {
        let a = Affine::constant(DMatrix::from_element(1, 1, 2.0));
        let b = Affine::constant(DMatrix::from_row_slice(1, 2, &[3.0, 4.0]));
        let c = b.transpose();
        let d = Affine::identity(2);
        let m = Affine::blocks(&[&[&a, &b], &[&c, &d]]).eval(&[]);
        assert_eq!(m, DMatrix::from_row_slice(3, 3, &[2.0, 3.0, 4.0, 3.0, 1.0, 0.0, 4.0, 0.0, 1.0]));
    }
}
