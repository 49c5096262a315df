//! A co-simulation's result: one row per communication point, its CSV, and its summary.

use crate::design::error_dynamics::M3;
use crate::design::sampled;
use anyhow::{Context, Result};
use std::io::Write;
use std::path::Path;

/// The columns, as the fmpy master names them.
pub const FIELDS: [&str; 16] =
    ["time", "alpha", "enable", "xm", "ym", "zm", "xs", "ys", "zs", "u1", "u2", "u3", "e1", "e2", "e3", "e_norm"];

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Row {
    pub time: f64,
    pub alpha: f64,
    pub enable: bool,
    pub master: [f64; 3],
    pub slave: [f64; 3],
    pub u: [f64; 3],
    pub e: [f64; 3],
    pub e_norm: f64,
}

impl Row {
    pub fn values(&self) -> [f64; 16] {
        let [xm, ym, zm] = self.master;
        let [xs, ys, zs] = self.slave;
        let [u1, u2, u3] = self.u;
        let [e1, e2, e3] = self.e;
        [self.time, self.alpha, self.enable as u8 as f64, xm, ym, zm, xs, ys, zs, u1, u2, u3, e1, e2, e3, self.e_norm]
    }
}

#[derive(Clone, Debug)]
pub struct Trajectory {
    pub rows: Vec<Row>,
    /// Why the run ended before its duration, if it did (a step failed: the loop diverged).
    pub stopped: Option<String>,
    pub comm_step: f64,
}

/// The figures a person looks at first.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Summary {
    pub first_below_1e3: Option<f64>,
    pub first_below_1e6: Option<f64>,
    pub final_e_norm: f64,
    pub completed: bool,
    pub envelope: Envelope,
}

/// The certified envelope ||e(t)||_P <= exp(-rate t) ||e(0)||_P checked at every communication point while
/// the bound is above 1e-8 (the integrators' floor), rate = the certificate's decay rate, or the
/// sampled-data rate of the linear loop where smaller (the zero-order-hold slack).
#[derive(Clone, Debug, serde::Serialize)]
pub enum Envelope {
    Checked { rate: f64, largest_ratio: f64, held: bool },
    NotApplicable(String),
}

impl Envelope {
    pub fn describe(&self) -> String {
        match self {
            Envelope::Checked { rate, largest_ratio, held: true } => {
                format!("held at every communication point (rate {rate:.4} /s, largest ratio {largest_ratio:.4})")
            }
            Envelope::Checked { rate, largest_ratio, held: false } => {
                format!("exceeded {largest_ratio:.3}x (rate {rate:.4} /s)")
            }
            Envelope::NotApplicable(why) => format!("not applicable: {why}"),
        }
    }
}

/// The rate of the certified envelope at communication step h: the certificate's decay rate, or the
/// sampled-data rate of the linear loop where smaller (the zero-order-hold slack).
pub fn envelope_rate(k: &[f64; 3], p: &M3, decay_rate: f64, h: f64) -> f64 {
    decay_rate.min(sampled::sampled_decay_rate(k, p, h))
}

impl Trajectory {
    pub fn first_below(&self, level: f64) -> Option<f64> {
        self.rows.iter().find(|r| r.e_norm < level).map(|r| r.time)
    }

    /// The summary; `controller_switches` when the scenario turns the controller off (no envelope then).
    pub fn summary(&self, k: &[f64; 3], p: &M3, decay_rate: f64, controller_switches: bool) -> Summary {
        self.summary_at_rate(p, envelope_rate(k, p, decay_rate, self.comm_step), controller_switches)
    }

    /// As [`Trajectory::summary`], with the envelope's rate given ([`envelope_rate`]: a function of the
    /// gain and the step alone, which a batch computes once for all its cases).
    pub fn summary_at_rate(&self, p: &M3, rate: f64, controller_switches: bool) -> Summary {
        let envelope = if controller_switches {
            Envelope::NotApplicable("the controller switches off".into())
        } else {
            self.envelope(p, rate)
        };
        Summary {
            first_below_1e3: self.first_below(1e-3),
            first_below_1e6: self.first_below(1e-6),
            final_e_norm: self.rows.last().map_or(f64::NAN, |r| r.e_norm),
            completed: self.stopped.is_none(),
            envelope,
        }
    }

    fn envelope(&self, p: &M3, rate: f64) -> Envelope {
        if rate <= 0.0 {
            return Envelope::NotApplicable(format!(
                "P does not contract the sampled loop at h = {} s (rate {rate:.3} /s)",
                self.comm_step
            ));
        }
        let norm_p = |e: &[f64; 3]| {
            let v = nalgebra::Vector3::from_column_slice(e);
            (v.transpose() * p * v)[0].max(0.0).sqrt()
        };
        let first = self.rows.first().map(|r| norm_p(&r.e)).unwrap_or(0.0);
        let mut ratio: f64 = 0.0;
        for r in &self.rows {
            let bound = (-rate * r.time).exp() * first;
            if bound > 1e-8 {
                ratio = ratio.max(norm_p(&r.e) / bound);
            }
        }
        Envelope::Checked { rate, largest_ratio: ratio, held: ratio <= 1.0 + 1e-9 }
    }

    /// Writes the rows as CSV with a header of variable names; floats in shortest round-trip form, as
    /// Rust's `{:?}` writes them. Formatting the numbers is most of the cost (S1: 480 000 of them, about
    /// 10 ms on one core), so the rows are cut into one block per core, formatted side by side, and the
    /// blocks written in order: the same bytes as one thread would write.
    pub fn write_csv(&self, path: &Path) -> Result<()> {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        // Blocks of at least 4096 rows: a short run is not worth a thread.
        let block = self.rows.len().div_ceil(cores).max(4096);
        let blocks: Vec<Vec<u8>> = std::thread::scope(|scope| {
            let workers: Vec<_> = self.rows.chunks(block).map(|rows| scope.spawn(move || csv_rows(rows))).collect();
            workers.into_iter().map(|w| w.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic))).collect()
        });
        write_blocks(path, &blocks)
    }
}

/// A CSV written while the run goes on: rows are handed over in blocks to a second thread that formats
/// them as they come, so that on two cores the formatting (most of a CSV's cost) overlaps the stepping;
/// [`CsvStream::finish`] writes the file. The same bytes as [`Trajectory::write_csv`].
pub struct CsvStream {
    block: Vec<Row>,
    to_formatter: std::sync::mpsc::Sender<Vec<Row>>,
    formatter: std::thread::JoinHandle<Vec<Vec<u8>>>,
}

/// Rows handed to the formatter at a time: large enough that handing over costs nothing, small enough
/// that the formatter keeps pace with the run.
const STREAM_BLOCK: usize = 2048;

impl Default for CsvStream {
    fn default() -> Self {
        let (to_formatter, blocks) = std::sync::mpsc::channel::<Vec<Row>>();
        let formatter = std::thread::spawn(move || blocks.iter().map(|rows| csv_rows(&rows)).collect());
        CsvStream { block: Vec::with_capacity(STREAM_BLOCK), to_formatter, formatter }
    }
}

impl CsvStream {
    pub fn push(&mut self, row: &Row) {
        self.block.push(*row);
        if self.block.len() == STREAM_BLOCK {
            self.hand_over();
        }
    }

    fn hand_over(&mut self) {
        let block = std::mem::replace(&mut self.block, Vec::with_capacity(STREAM_BLOCK));
        // The formatter ends only when this stream is dropped or finished, so the send cannot fail.
        let _ = self.to_formatter.send(block);
    }

    /// Formats what is left, waits for the formatter and writes the file: header, then the blocks in order.
    pub fn finish(mut self, path: &Path) -> Result<()> {
        self.hand_over();
        let CsvStream { to_formatter, formatter, .. } = self;
        drop(to_formatter);
        let blocks = formatter.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        write_blocks(path, &blocks)
    }
}

fn write_blocks(path: &Path, blocks: &[Vec<u8>]) -> Result<()> {
    let write = || -> std::io::Result<()> {
        let mut f = std::fs::File::create(path)?;
        writeln!(f, "{}", FIELDS.join(","))?;
        blocks.iter().try_for_each(|b| f.write_all(b))
    };
    write().with_context(|| format!("writing {}", path.display()))
}

/// The CSV lines of these rows.
fn csv_rows(rows: &[Row]) -> Vec<u8> {
    let mut out = Vec::with_capacity(rows.len() * 16 * 20);
    let mut text = FloatText::default();
    for r in rows {
        for (i, x) in r.values().into_iter().enumerate() {
            if i > 0 {
                out.push(b',');
            }
            out.extend_from_slice(text.format(x).as_bytes());
        }
        out.push(b'\n');
    }
    out
}

/// Shortest round-trip text of an f64 in the notation of Rust's `{:?}` (exponent below 1e-4 and from 1e16
/// on, "1e-5", "1e16"), by zmij: the same number, written several times faster than `format!`. zmij's own
/// notation differs in two places, which are rewritten: it writes 1e-5 <= |x| < 1e-4 as "0.0000ddd" and a
/// positive exponent with a "+". (Where two shortest texts are equally near, zmij and std may pick different
/// last digits; both read back as the same f64.)
#[derive(Default)]
pub struct FloatText {
    digits: zmij::Buffer,
    rewritten: String,
}

impl FloatText {
    pub fn format(&mut self, x: f64) -> &str {
        let magnitude = x.abs();
        let text = self.digits.format(x);
        if (1e-5..1e-4).contains(&magnitude) {
            // "0.0000ddd" (after an optional sign) -> "d.dde-5".
            let (sign, rest) = text.split_at(usize::from(x < 0.0));
            let digits = &rest["0.0000".len()..];
            self.rewritten.clear();
            self.rewritten.push_str(sign);
            self.rewritten.push_str(&digits[..1]);
            if digits.len() > 1 {
                self.rewritten.push('.');
                self.rewritten.push_str(&digits[1..]);
            }
            self.rewritten.push_str("e-5");
            &self.rewritten
        } else if magnitude >= 1e16 && magnitude.is_finite() {
            self.rewritten.clear();
            self.rewritten.push_str(&text.replacen("e+", "e", 1));
            &self.rewritten
        } else {
            text
        }
    }
}

#[cfg(test)]
mod tests {
    use super::FloatText;

    /// Pseudo-random bits (xorshift64), so the test needs no crate.
    fn xorshift(state: &mut u64) -> u64 {
        *state ^= *state << 13;
        *state ^= *state >> 7;
        *state ^= *state << 17;
        *state
    }

    #[test]
    fn float_text_reads_back_and_matches_std_notation() {
        let mut text = FloatText::default();
        let mut check = |x: f64| {
            let ours = text.format(x).to_string();
            let std = format!("{x:?}");
            if x.is_nan() {
                assert_eq!(ours, "NaN");
                return;
            }
            // The same f64 back, the same length and notation as std's (a tie may change the last digit).
            assert_eq!(ours.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{x:?} written as {ours}");
            assert_eq!(ours.len(), std.len(), "{x:?} written as {ours}");
            assert_eq!(ours.find('e'), std.find('e'), "{x:?} written as {ours}");
            assert_eq!(ours[..ours.len() - 1], std[..std.len() - 1], "{x:?} written as {ours}");
        };
        let edges = [0.0, -0.0, 1.0, -1.0, 0.1, 1e-4, 9.99e-5, -9.99e-5, 1e-5, -1.5e-5, 9.999999999999999e-6, 1e-7];
        let large = [9.9e15, 1e16, -1e16, 1.2345678901234568e17, 1e21, f64::MAX, f64::MIN_POSITIVE, 5e-324];
        for x in edges.into_iter().chain(large).chain([f64::NAN, f64::INFINITY, f64::NEG_INFINITY]) {
            check(x);
        }
        let mut state = 0x2545_f491_4f6c_dd1d;
        for _ in 0..200_000 {
            let bits = xorshift(&mut state);
            let unit = (bits >> 11) as f64 / (1u64 << 53) as f64;
            check(f64::from_bits(bits));
            check((unit - 0.5) * 100.0);
            check(1e-5 + unit * 9e-5);
            check(10f64.powf(unit * 40.0 - 20.0));
        }
    }
}
