//! How the master passes u over a communication step: held (the zero-order hold, order 0), as the Taylor
//! polynomial of the controller's output derivatives of orders 1..p (docs/taylor-hold.md), or as
//! OMSimulator's `--inputExtrapolation` passes it: the declared `maxOutputDerivativeOrder`-th derivative
//! alone, one variable per call (its SignalDerivative), which the plant takes as u0 + u^(P) tau^P / P!.

use super::slave::CoSimulation;
use anyhow::{bail, Result};

/// The hold of u over a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Hold {
    /// u and its derivatives of orders 1..p at the step's start; 0: u held (the default).
    Order(usize),
    /// OMSimulator's: the controller's declared maxOutputDerivativeOrder-th derivative of each u, alone.
    DeclaredOrderAlone,
}

impl Default for Hold {
    fn default() -> Self {
        Hold::Order(0)
    }
}

impl Hold {
    /// The name of the OMSimulator hold in case files and on the command line.
    pub const OMSIMULATOR: &'static str = "omsimulator";

    /// The hold's name: "0".."6" or "omsimulator".
    pub fn name(self) -> String {
        match self {
            Hold::Order(p) => p.to_string(),
            Hold::DeclaredOrderAlone => Self::OMSIMULATOR.into(),
        }
    }

    /// The suffix of a run's CSV name: "" for the zero-order hold, "-p3", "-omsimulator".
    pub fn suffix(self) -> String {
        match self {
            Hold::Order(0) => String::new(),
            Hold::Order(p) => format!("-p{p}"),
            Hold::DeclaredOrderAlone => format!("-{}", Self::OMSIMULATOR),
        }
    }

    /// The order as the case's row records it: p, or for OMSimulator's hold the declared order it passes.
    pub fn order(self, declared: usize) -> usize {
        match self {
            Hold::Order(p) => p,
            Hold::DeclaredOrderAlone => declared,
        }
    }

    /// A hold from its name ("0".."6", "omsimulator"); an order above the controller's maximum is refused
    /// when the run starts, against the FMU's declaration.
    pub fn parse(text: &str) -> std::result::Result<Hold, String> {
        if text == Self::OMSIMULATOR {
            return Ok(Hold::DeclaredOrderAlone);
        }
        text.parse::<usize>()
            .map(Hold::Order)
            .map_err(|_| format!("{text:?} is neither an order (0, 1, 2, ...) nor {:?}", Self::OMSIMULATOR))
    }
}

impl<'de> serde::Deserialize<'de> for Hold {
    /// An integer (the order) or "omsimulator".
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        #[derive(serde::Deserialize)]
        #[serde(untagged)]
        enum Raw {
            Order(usize),
            Name(String),
        }
        match Raw::deserialize(d)? {
            Raw::Order(p) => Ok(Hold::Order(p)),
            Raw::Name(name) => Hold::parse(&name).map_err(serde::de::Error::custom),
        }
    }
}

impl serde::Serialize for Hold {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        match self {
            Hold::Order(p) => s.serialize_u64(*p as u64),
            Hold::DeclaredOrderAlone => s.serialize_str(Self::OMSIMULATOR),
        }
    }
}

/// The calls of one hold in a run: which derivatives go from the controller's u to the slave's u.
pub(super) struct Passing {
    from: Vec<u32>,
    to: Vec<u32>,
    orders: Vec<i32>,
    /// OMSimulator's hold: one (variable, order) pair per call.
    one_per_call: bool,
    values: Vec<f64>,
}

impl Passing {
    /// The pairs of `hold` for controller outputs `c_u` and slave inputs `s_u` (u1..u3 each), checked
    /// against what the FMUs declare (`declared`: the controller's maxOutputDerivativeOrder, `interpolates`:
    /// the plant's canInterpolateInputs).
    pub(super) fn new(hold: Hold, c_u: &[u32], s_u: &[u32], declared: usize, interpolates: bool) -> Result<Self> {
        let (orders, one_per_call): (Vec<usize>, bool) = match hold {
            Hold::Order(p) => ((1..=p).collect(), false),
            Hold::DeclaredOrderAlone => ((declared..=declared).filter(|&p| p > 0).collect(), true),
        };
        if let Some(&highest) = orders.last() {
            if highest > declared {
                bail!("hold order {highest}: the controller declares maxOutputDerivativeOrder = {declared}");
            }
            if !interpolates {
                bail!("hold order {highest}: the plant takes no input derivatives (canInterpolateInputs = false, as FMI 3.0 has none)");
            }
        }
        let mut passing = Passing { from: vec![], to: vec![], orders: vec![], one_per_call, values: vec![] };
        for &j in &orders {
            for (&c, &s) in c_u.iter().zip(s_u) {
                passing.from.push(c);
                passing.to.push(s);
                passing.orders.push(j as i32);
            }
        }
        passing.values = vec![0.0; passing.from.len()];
        Ok(passing)
    }

    /// Passes the derivatives at the current communication point (after u reached the slave): all in one
    /// call each way, or, OMSimulator's way, one get and one set per variable.
    pub(super) fn pass<C: CoSimulation>(&mut self, controller: &mut C, slave: &mut C) -> Result<()> {
        if self.from.is_empty() {
            return Ok(());
        }
        let chunk = if self.one_per_call { 1 } else { self.from.len() };
        for start in (0..self.from.len()).step_by(chunk) {
            let range = start..start + chunk;
            let (from, to, orders) = (&self.from[range.clone()], &self.to[range.clone()], &self.orders[range.clone()]);
            let values = &mut self.values[range];
            controller.get_output_derivatives(from, orders, values)?;
            slave.set_input_derivatives(to, orders, values)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn holds_by_name_and_refused_names() {
        assert_eq!(Hold::parse("0"), Ok(Hold::Order(0)));
        assert_eq!(Hold::parse("6"), Ok(Hold::Order(6)));
        assert_eq!(Hold::parse("omsimulator"), Ok(Hold::DeclaredOrderAlone));
        assert!(Hold::parse("-1").unwrap_err().contains("neither an order"));
        assert!(Hold::parse("oms").unwrap_err().contains("\"omsimulator\""));
        let from_json: Vec<Hold> = serde_json::from_str(r#"[0, 4, "omsimulator"]"#).unwrap();
        assert_eq!(from_json, [Hold::Order(0), Hold::Order(4), Hold::DeclaredOrderAlone]);
        assert_eq!(serde_json::to_string(&from_json).unwrap(), r#"[0,4,"omsimulator"]"#);
        assert!(serde_json::from_str::<Hold>("\"fast\"").is_err());
        assert_eq!(
            [Hold::Order(0), Hold::Order(2), Hold::DeclaredOrderAlone].map(Hold::suffix),
            ["", "-p2", "-omsimulator"]
        );
    }

    #[test]
    fn the_pairs_of_each_hold() {
        let (c, s) = ([10, 11, 12], [1, 2, 3]);
        let p2 = Passing::new(Hold::Order(2), &c, &s, 6, true).unwrap();
        assert_eq!(
            (p2.from.clone(), p2.to.clone(), p2.orders.clone()),
            (vec![10, 11, 12, 10, 11, 12], vec![1, 2, 3, 1, 2, 3], vec![1, 1, 1, 2, 2, 2])
        );
        let oms = Passing::new(Hold::DeclaredOrderAlone, &c, &s, 6, true).unwrap();
        assert_eq!((oms.orders.clone(), oms.one_per_call), (vec![6, 6, 6], true));
        assert!(Passing::new(Hold::DeclaredOrderAlone, &c, &s, 0, false).unwrap().from.is_empty());
        assert!(Passing::new(Hold::Order(0), &c, &s, 0, false).unwrap().from.is_empty());
        let above = Passing::new(Hold::Order(7), &c, &s, 6, true).err().unwrap().to_string();
        assert!(above.contains("hold order 7") && above.contains("maxOutputDerivativeOrder = 6"), "{above}");
        let held = Passing::new(Hold::Order(1), &c, &s, 6, false).err().unwrap().to_string();
        assert!(held.contains("canInterpolateInputs = false"), "{held}");
    }
}
