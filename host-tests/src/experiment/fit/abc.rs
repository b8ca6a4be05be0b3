//! Approximate Bayesian computation with semi-automatic summaries and regression adjustment
//! (Fearnhead and Prangle, J. R. Stat. Soc. B 74, 419 (2012); Beaumont, Zhang and Balding,
//! Genetics 162, 2025 (2002)), on draws `(u_j, S_j)` from the prior, `u` the working
//! coordinates of the parameters and `S` the statistics:
//!
//! ```text
//! pilot half    z = clamp((S - mean) / sd, +-10)            standardised statistics (0 if sd <= 1e-12)
//!               u_p ~ ubar_p + z . beta_p                   ridge, lambda = 1e-3 n
//!               s_p(S) = ubar_p + z(S) . beta_p             a summary per parameter, ~ E[u_p | S]
//! ABC half      d_j = |(s(S_j) - s(S_obs)) / sd(s)|         accept the nearest k
//!               w_j = 1 - (d_j / h)^2                       Epanechnikov, h just above the k-th d
//!               u_j - (s(S_j) - s(S_obs)) . b               b: weighted local-linear fit of u on s
//! ```
//!
//! The adjusted `u_j` with weights `w_j` are the posterior sample (clamped to the prior's
//! box). `R^2_p = 1 - sum (u_p - s_p)^2 / sum (u_p - ubar_p)^2` over the ABC half is how much
//! of a parameter's prior variance the statistics explain.

use nalgebra::DMatrix;

/// A standardised statistic is clamped to `+-Z_MAX`: beyond, the pilot's linear summary has no
/// support (and a statistic that barely varies over the pilot would blow it up).
pub const Z_MAX: f64 = 10.0;

/// Draws from the prior: the working coordinates and the statistics of each.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Draws {
    /// `u_j`, one vector per draw.
    pub u: Vec<Vec<f64>>,
    /// `S_j`, one vector per draw.
    pub stats: Vec<Vec<f64>>,
}

/// The weighted posterior sample and what the summaries explain.
#[derive(Clone, Debug, PartialEq)]
pub struct Posterior {
    /// Adjusted `u` of the accepted draws.
    pub samples: Vec<Vec<f64>>,
    /// Their weights (sum 1).
    pub weights: Vec<f64>,
    /// `R^2` of each parameter's summary on the ABC half.
    pub r_squared: Vec<f64>,
}

/// The linear summaries fitted on the pilot half.
struct Summaries {
    mean: Vec<f64>,
    sd: Vec<f64>,
    ubar: Vec<f64>,
    beta: DMatrix<f64>,
}

impl Summaries {
    fn fit(pilot: &Draws) -> Option<Self> {
        let n = pilot.stats.len();
        let d = pilot.stats.first()?.len();
        let p = pilot.u.first()?.len();
        let col = |k: usize| pilot.stats.iter().map(move |s| s[k]);
        let mean: Vec<f64> = (0..d).map(|k| col(k).sum::<f64>() / n as f64).collect();
        let sd: Vec<f64> = (0..d)
            .map(|k| (col(k).map(|x| (x - mean[k]).powi(2)).sum::<f64>() / n as f64).sqrt())
            .collect();
        let ubar: Vec<f64> = (0..p)
            .map(|q| pilot.u.iter().map(|u| u[q]).sum::<f64>() / n as f64)
            .collect();
        let mut s = Summaries {
            mean,
            sd,
            ubar,
            beta: DMatrix::zeros(d, p),
        };
        let z = DMatrix::from_fn(n, d, |j, k| s.z(&pilot.stats[j], k));
        let y = DMatrix::from_fn(n, p, |j, q| pilot.u[j][q] - s.ubar[q]);
        let gram = z.transpose() * &z + DMatrix::identity(d, d) * (1e-3 * n as f64);
        s.beta = gram.cholesky()?.solve(&(z.transpose() * y));
        Some(s)
    }

    /// The standardised statistic `k` of `stats`, within `+-Z_MAX` (0 for one whose spread is
    /// round-off).
    fn z(&self, stats: &[f64], k: usize) -> f64 {
        if self.sd[k] > 1e-12 {
            ((stats[k] - self.mean[k]) / self.sd[k]).clamp(-Z_MAX, Z_MAX)
        } else {
            0.0
        }
    }

    fn of(&self, stats: &[f64]) -> Vec<f64> {
        (0..self.ubar.len())
            .map(|q| {
                self.ubar[q]
                    + (0..self.sd.len())
                        .map(|k| self.z(stats, k) * self.beta[(k, q)])
                        .sum::<f64>()
            })
            .collect()
    }
}

/// The posterior of `observed` (module docs): `accept` the fraction of the ABC half kept,
/// `boxes` the prior's box of each parameter. `None` when the draws are too few to fit.
pub fn posterior(
    pilot: &Draws,
    abc: &Draws,
    observed: &[f64],
    accept: f64,
    boxes: &[(f64, f64)],
) -> Option<Posterior> {
    let p = boxes.len();
    let summaries = Summaries::fit(pilot)?;
    let s_obs = summaries.of(observed);
    let s: Vec<Vec<f64>> = abc.stats.iter().map(|x| summaries.of(x)).collect();
    let n = s.len();
    let r_squared = (0..p)
        .map(|q| {
            let ubar = abc.u.iter().map(|u| u[q]).sum::<f64>() / n as f64;
            let res: f64 = (0..n).map(|j| (abc.u[j][q] - s[j][q]).powi(2)).sum();
            let tot: f64 = abc.u.iter().map(|u| (u[q] - ubar).powi(2)).sum();
            1.0 - res / tot
        })
        .collect();
    let spread: Vec<f64> = (0..p)
        .map(|q| {
            let m = s.iter().map(|x| x[q]).sum::<f64>() / n as f64;
            let v = s.iter().map(|x| (x[q] - m).powi(2)).sum::<f64>() / n as f64;
            if v > 0.0 {
                v.sqrt()
            } else {
                1.0
            }
        })
        .collect();
    let distance = |x: &[f64]| -> f64 {
        (0..p)
            .map(|q| ((x[q] - s_obs[q]) / spread[q]).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let mut order: Vec<(f64, usize)> = s.iter().map(|x| distance(x)).zip(0..).collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0));
    let k = ((accept * n as f64).ceil() as usize).max(p + 10).min(n);
    if k < p + 2 {
        return None;
    }
    let accepted = &order[..k];
    let h = accepted[k - 1].0 * (1.0 + 1e-9) + f64::MIN_POSITIVE;
    let w: Vec<f64> = accepted
        .iter()
        .map(|(d, _)| 1.0 - (d / h).powi(2))
        .collect();
    // weighted local-linear regression of u on s - s_obs
    let x = DMatrix::from_fn(k, p + 1, |r, c| {
        if c == 0 {
            1.0
        } else {
            s[accepted[r].1][c - 1] - s_obs[c - 1]
        }
    });
    let wx = DMatrix::from_fn(k, p + 1, |r, c| w[r] * x[(r, c)]);
    let y = DMatrix::from_fn(k, p, |r, q| abc.u[accepted[r].1][q]);
    let gram = wx.transpose() * &x + DMatrix::identity(p + 1, p + 1) * 1e-12;
    let coef = gram.cholesky()?.solve(&(wx.transpose() * y));
    let samples = (0..k)
        .map(|r| {
            (0..p)
                .map(|q| {
                    let shift: f64 = (0..p).map(|c| x[(r, c + 1)] * coef[(c + 1, q)]).sum();
                    (abc.u[accepted[r].1][q] - shift).clamp(boxes[q].0, boxes[q].1)
                })
                .collect()
        })
        .collect();
    let total: f64 = w.iter().sum();
    Some(Posterior {
        samples,
        weights: w.iter().map(|x| x / total).collect(),
        r_squared,
    })
}

/// The weighted `q`-quantile of `values` (weights summing to 1): the smallest value whose
/// cumulative weight reaches `q`.
pub fn quantile(values: &[f64], weights: &[f64], q: f64) -> f64 {
    let mut v: Vec<(f64, f64)> = values
        .iter()
        .copied()
        .zip(weights.iter().copied())
        .collect();
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut acc = 0.0;
    for &(x, w) in &v {
        acc += w;
        if acc >= q {
            return x;
        }
    }
    v.last().map_or(f64::NAN, |x| x.0)
}
