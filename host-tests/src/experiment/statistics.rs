//! The statistics of a rotation-angle record that a fit of the push will match, each what
//! Secs. II and IV compute ([`crate::experiment::analysis`]), in one named vector:
//!
//! ```text
//! C(i, i+1)          i = 1..L-1    cross-correlation of neighbours' Delta Theta (Fig. 3)
//! 2D_i               i = 1..L      slope of var Delta Theta(Delta t), deg^2/s (Fig. 15)
//! A(delta t)         cylinder c    autocorrelation of Delta Theta at one snapshot (Fig. 13)
//! spectrum slope     cylinder c    d log S / d log f of Theta (Fig. 14)
//! p(L_1)             L_1 = 0..L    phase fractions of Eqs. (24)-(27) (Fig. 17)
//! ```
//!
//! `c` the set-up's filmed cylinder. A replica is the set-up simulated again with another seed
//! of its push ([`replica`]): the spread of the replicas at a parameter is what a simulated
//! likelihood weighs the measured statistics against.

use crate::experiment::analysis::Report;
use crate::experiment::setups::{analyse, simulate, ExperimentError, Setup};

/// A named vector of statistics.
#[derive(Clone, Debug, PartialEq)]
pub struct Statistics {
    /// What each entry is (`C(1,2)`, `2D_3`, `A(dt)`, `slope`, `p(L1=4)`).
    pub names: Vec<String>,
    /// The values, in the units of the module docs.
    pub values: Vec<f64>,
}

impl Statistics {
    /// The statistics of an analysis, with `cylinder` (1-based) the filmed one.
    pub fn of(report: &Report, cylinder: usize) -> Self {
        let mut s = Statistics {
            names: Vec::new(),
            values: Vec::new(),
        };
        let mut push = |name: String, value: f64| {
            s.names.push(name);
            s.values.push(value);
        };
        for (i, c) in report.cross_correlation.iter().enumerate() {
            push(format!("C({},{})", i + 1, i + 2), *c);
        }
        for (i, c) in report.cylinder.iter().enumerate() {
            push(format!("2D_{}", i + 1), c.two_d);
        }
        let c = &report.cylinder[cylinder.clamp(1, report.cylinder.len()) - 1];
        push(
            "A(dt)".into(),
            c.autocorrelation.get(1).copied().unwrap_or(f64::NAN),
        );
        push("slope".into(), c.spectrum_slope);
        for (l1, p) in report.phase.p_l1.iter().enumerate() {
            push(format!("p(L1={l1})"), *p);
        }
        s
    }

    /// The value named `name`.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.values[i])
    }
}

/// The statistics of `setup` simulated with its push seeded by `seed`, filmed and analysed.
pub fn replica(setup: &Setup, seed: u64) -> Result<Statistics, ExperimentError> {
    let mut s = setup.clone();
    s.push_model = s.push_model.with_seed(seed);
    let outcome = simulate(&s)?;
    let report = analyse(&s, &outcome)?;
    Ok(Statistics::of(&report, s.cylinder))
}
