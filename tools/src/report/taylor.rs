//! The report's section on the hold of u (docs/taylor-hold.md): per hold, S1's step limit and the far starts
//! that synchronize at a fixed step, as the Rust master measured them through the FMUs
//! (tools/src/cosim/survey.rs).

use crate::cosim::scenario::ms_label;
use fmu_runtime::description::escape as esc;

/// One hold: what it is, S1's limit, and the far starts that synchronized at each radius.
pub struct HoldRow {
    pub label: String,
    /// The largest step of the grid up to which S1 synchronizes at every step (None: not at the first).
    pub s1_limit: Option<f64>,
    /// (R, synchronized) for each radius, out of `TaylorHold::starts`.
    pub far: Vec<(f64, usize)>,
}

pub struct TaylorHold {
    pub gain: String,
    /// The far starts' fixed step, and how many per radius.
    pub comm_step: f64,
    pub starts: usize,
    /// S1's step grid, described ("10 to 80 ms in steps of 2.5 ms").
    pub grid: String,
    pub rows: Vec<HoldRow>,
}

pub fn section(t: &TaylorHold) -> String {
    let radii: Vec<String> = t.rows.first().map_or(vec![], |r| r.far.iter().map(|(r, _)| format!("{r:e}")).collect());
    let mut s = format!(
        "<p>How u reaches the slave over a communication step (docs/taylor-hold.md), gain \
         {gain}, through the FMUs and the Rust master (<code>--hold-order</code>): held (order 0, the default), or \
         the Taylor polynomial of the controller's output derivatives of orders 1..p \
         (<code>fmi2GetRealOutputDerivatives</code> to the slave's <code>fmi2SetRealInputDerivatives</code>); and \
         as OMSimulator's <code>--inputExtrapolation</code> passes them, the declared \
         <code>maxOutputDerivativeOrder</code>-th derivative alone (<code>--hold-order omsimulator</code>), with the \
         FMUs as shipped and with the controller packaged for OMSimulator \
         (<code>package --max-output-derivative-order 1</code>, in fmus-omsimulator/). S1 from its own start over \
         {grid}; far starts at a fixed {h} ms: the slave at distance R from S1's master start in {n} directions \
         spread over the sphere, alpha random (held 0.25 s, seeded per start), synchronized when |e(30 s)| &lt; \
         1e-6.</p>\n<table><tr><th>hold</th><th>S1 synchronizes up to</th><th>far starts synchronized, R = {radii}</th></tr>\n",
        gain = esc(&t.gain),
        grid = esc(&t.grid),
        h = ms_label(t.comm_step),
        n = t.starts,
        radii = radii.join(" / "),
    );
    for r in &t.rows {
        let far: Vec<String> = r.far.iter().map(|(_, k)| format!("{k}/{}", t.starts)).collect();
        s.push_str(&format!(
            "<tr><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            esc(&r.label),
            r.s1_limit.map_or("not at the shortest step".into(), |h| format!("{} ms", ms_label(h))),
            far.join(" / ")
        ));
    }
    s + "</table>\n"
}
