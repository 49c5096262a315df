//! What several integration tests share (each test file is its own crate and uses part of it).
#![allow(dead_code)]

use syncfmu::design::gain_file::GainFile;

/// SplitMix64, as uniform numbers in [0, 1): seeded, so a failing case can be run again.
pub struct Uniform(pub u64);

impl Uniform {
    pub fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        (z ^ (z >> 31)) as f64 / 2f64.powi(64)
    }
}

/// A shipped gain file of tools/gains/ by name (default, paper, sampled).
pub fn shipped_gain(name: &str) -> GainFile {
    let path = syncfmu::models::workspace_root().join(format!("tools/gains/{name}.json"));
    GainFile::read(&path).unwrap_or_else(|e| panic!("{}: {e:#}", path.display()))
}

/// The shipped default gain's K.
pub fn default_k() -> [f64; 3] {
    shipped_gain("default").k
}
