//! What a hold of u buys, measured through the FMUs by the Rust master (docs/taylor-hold.md): the longest
//! communication step at which a scenario still synchronizes, and how many far starts synchronize at a fixed
//! step, the slave at distance R from the master in directions spread over the sphere, alpha drawn at random.

use super::case::{diverged_above, Outcome, Overrides};
use super::hold::Hold;
use super::master::{self, Fmus};
use super::scenario::Scenario;
use super::step_policy::{StepPolicy, StepRule};
use crate::design::gain_file::GainFile;
use anyhow::Result;

/// How a far start's alpha moves: the SwitchingLaw's seeded random law (law 4), alpha uniform in [0, 1]
/// held 0.25 s, seed = the start's number (docs/taylor-hold.md's tables).
pub const RANDOM_ALPHA_PERIOD: f64 = 0.25;

/// The largest step of `grid` (ascending) up to which `scenario` synchronizes at every step of the grid
/// (the first failure ends the search); None if it fails at the first.
pub fn step_limit(fmus: &Fmus, scenario: &Scenario, gain: &GainFile, hold: Hold, grid: &[f64]) -> Result<Option<f64>> {
    let mut limit = None;
    for &h in grid {
        if !synchronizes(fmus, scenario, gain, hold, h)? {
            break;
        }
        limit = Some(h);
    }
    Ok(limit)
}

/// `n` directions spread evenly over the unit sphere (the Fibonacci lattice): deterministic, no seed.
pub fn directions(n: usize) -> Vec<[f64; 3]> {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|i| {
            let z = 1.0 - (2 * i + 1) as f64 / n as f64;
            let r = (1.0 - z * z).sqrt();
            let phi = golden * i as f64;
            [r * phi.cos(), r * phi.sin(), z]
        })
        .collect()
}

/// The far start `i` of `n` at distance `radius`: the scenario with the slave moved there and alpha random.
pub fn far_start(scenario: &Scenario, radius: f64, i: usize, n: usize) -> Result<Scenario> {
    let d = directions(n)[i];
    let slave: Vec<f64> = (0..3).map(|k| scenario.master_ic[k] + radius * d[k]).collect();
    let law = vec![
        ("law".to_string(), toml::Value::Integer(4)),
        ("seed".to_string(), toml::Value::Integer(i as i64 + 1)),
        ("sample_period".to_string(), toml::Value::Float(RANDOM_ALPHA_PERIOD)),
        ("random_low".to_string(), toml::Value::Float(0.0)),
        ("random_high".to_string(), toml::Value::Float(1.0)),
    ];
    Overrides { slave_ic: Some(slave), law, ..Overrides::default() }.apply(scenario, "far start")
}

/// How many of `n` far starts at distance `radius` synchronize at the fixed step h.
pub fn far_starts(
    fmus: &Fmus,
    scenario: &Scenario,
    gain: &GainFile,
    hold: Hold,
    h: f64,
    radius: f64,
    n: usize,
) -> Result<usize> {
    let mut synchronized = 0;
    for i in 0..n {
        synchronized += synchronizes(fmus, &far_start(scenario, radius, i, n)?, gain, hold, h)? as usize;
    }
    Ok(synchronized)
}

/// One run at the fixed step h, stopped once it diverges (as a batch case is); synchronized as a batch row.
fn synchronizes(fmus: &Fmus, scenario: &Scenario, gain: &GainFile, hold: Hold, h: f64) -> Result<bool> {
    let rule = StepRule::new(StepPolicy::Fixed, h, None)?;
    let stop = diverged_above(&scenario.master_ic, &scenario.slave_ic);
    let trajectory = master::run_with(fmus, scenario, &gain.k, &rule, hold, Some(stop))?;
    Ok(Outcome::of(&trajectory, gain, 0.0, scenario.switches_controller()).synchronized)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn directions_are_unit_vectors_spread_over_the_sphere() {
        let d = directions(50);
        assert!(d.iter().all(|v| (v.iter().map(|x| x * x).sum::<f64>() - 1.0).abs() < 1e-12));
        // Evenly spread: their mean is near the centre, and no two are closer than a fraction of the spacing.
        let mean: Vec<f64> = (0..3).map(|k| d.iter().map(|v| v[k]).sum::<f64>() / 50.0).collect();
        assert!(mean.iter().all(|m| m.abs() < 0.05), "{mean:?}");
        let spacing = (4.0 * std::f64::consts::PI / 50.0).sqrt();
        for (i, a) in d.iter().enumerate() {
            for b in &d[..i] {
                let dist = (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt();
                assert!(dist > 0.5 * spacing, "{a:?} {b:?}");
            }
        }
    }
}
