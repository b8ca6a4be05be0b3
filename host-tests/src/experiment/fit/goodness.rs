//! The fit's goodness and the models' comparison, from `R` replicas at a model's estimate
//! (Wood, Nature 466, 1102 (2010), synthetic likelihood):
//!
//! ```text
//! per statistic   z = (S_obs - mean) / sd',   sd' = max(sd, floor)       band: 5 %..95 % of the replicas
//! synthetic       l = -1/2 z^T K^-1 z - 1/2 ln det K - sum ln sd' - d/2 ln(2 pi)
//! likelihood      K = (C + I) / 2,  C the replicas' correlation matrix   (shrunk: d statistics from R replicas)
//! criterion       AIC_SL = -2 l + 2 k                                    k the model's parameters; lower is better
//! ```
//!
//! `floor` is a hundredth of the statistic's spread over the prior draws of every model: a
//! model that reproduces a statistic without any spread (a constant push) is then judged at
//! that scale instead of at zero.

use crate::experiment::fit::abc::quantile;
use nalgebra::DMatrix;
use serde::Serialize;

/// One statistic measured against the replicas at an estimate.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Check {
    /// The statistic ([`crate::experiment::statistics::Statistics`]).
    pub name: String,
    /// Its measured value.
    pub measured: f64,
    /// The replicas' mean.
    pub mean: f64,
    /// The replicas' 5 % quantile.
    pub lo: f64,
    /// The replicas' 95 % quantile.
    pub hi: f64,
    /// `(measured - mean) / sd'`.
    pub z: f64,
}

impl Check {
    /// Whether the measured value lies in the replicas' 90 % band.
    pub fn inside(&self) -> bool {
        self.lo <= self.measured && self.measured <= self.hi
    }
}

/// The checks of every statistic and the synthetic log-likelihood (module docs).
pub fn compare(
    names: &[String],
    measured: &[f64],
    replicas: &[Vec<f64>],
    floor: &[f64],
) -> (Vec<Check>, f64) {
    let d = measured.len();
    let r = replicas.len().max(1) as f64;
    let even = vec![1.0 / r; replicas.len()];
    let col = |k: usize| -> Vec<f64> { replicas.iter().map(|x| x[k]).collect() };
    let mut checks = Vec::with_capacity(d);
    let mut sd = Vec::with_capacity(d);
    let mut mean = Vec::with_capacity(d);
    for k in 0..d {
        let c = col(k);
        let m = c.iter().sum::<f64>() / r;
        let s = (c.iter().map(|x| (x - m).powi(2)).sum::<f64>() / r).sqrt();
        let s = s.max(floor[k]);
        checks.push(Check {
            name: names[k].clone(),
            measured: measured[k],
            mean: m,
            lo: quantile(&c, &even, 0.05),
            hi: quantile(&c, &even, 0.95),
            z: (measured[k] - m) / s,
        });
        sd.push(s);
        mean.push(m);
    }
    let corr = DMatrix::from_fn(d, d, |a, b| {
        let cov = replicas
            .iter()
            .map(|x| (x[a] - mean[a]) * (x[b] - mean[b]))
            .sum::<f64>()
            / r;
        let c = cov / (sd[a] * sd[b]);
        0.5 * c + if a == b { 0.5 } else { 0.0 }
    });
    let z = DMatrix::from_fn(d, 1, |a, _| checks[a].z);
    let l = match corr.cholesky() {
        Some(ch) => {
            let solved = ch.solve(&z);
            let quad = (z.transpose() * solved)[(0, 0)];
            let log_det: f64 = 2.0 * ch.l().diagonal().iter().map(|x| x.ln()).sum::<f64>();
            let log_sd: f64 = sd.iter().map(|x| x.ln()).sum();
            -0.5 * quad
                - 0.5 * log_det
                - log_sd
                - 0.5 * d as f64 * (2.0 * std::f64::consts::PI).ln()
        }
        None => f64::NEG_INFINITY,
    };
    (checks, l)
}
