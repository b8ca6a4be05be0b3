//! The paper's own numbers as a worked example: which log-normal pushes are consistent with
//! what Secs. II and IV print, when only those summaries are known (rejection ABC on them).
//! The two experiments share the rig, so the draws share the block's friction `mu_b` and the
//! push's `s` and `T`; each block's mean push is `mu_b M_b / m`:
//!
//! ```text
//! prior      mu_b log-uniform [0.05, 1],  s uniform [0, 1.5],  T log-uniform [0.09, 343] s
//! Fig. 12    L = 9, M_b = 23.8 g, cylinder 7:  0.03 <= 2D_7 <= 0.05 deg^2/s   ("2D ~ 0.04")
//! Fig. 3     L = 10, M_b = 7.5 g:   C(i, i+1) >= 0.9, i = 1, 2   ("strong correlations for i <= 3")
//!                                   C(3, 4) >= 0                 (i = 3 is also "intermediate")
//!                                   -0.99 < C(i, i+1) < 0.9, i = 4..7   ("intermediate")
//!                                   C(i, i+1) <= -0.99, i = 8, 9  ("nearly perfect counter-rotation")
//! ```
//!
//! The thresholds are this module's reading of the printed words; each condition's acceptance
//! is reported apart, so a reader can see which summary constrains what. Records by the
//! quasi-static chain, seeds below `2^63`.

use crate::experiment::fit::abc::quantile;
use crate::experiment::fit::prior::{mix, uniform, Model};
use crate::experiment::quasi_static::{self, Patterns};
use crate::experiment::setups::{analyse, ExperimentError, Name, Setup};
use crate::experiment::statistics::Statistics;
use rayon::prelude::*;
use std::fmt::Write as _;

/// One draw: `(mu_b, s, T)`, Fig. 12's `2D_7`, Fig. 3's profile, and which conditions hold.
#[derive(Clone, Debug, PartialEq)]
pub struct Draw {
    /// `mu_b`, `s`, `T` (s).
    pub x: [f64; 3],
    /// The seed of its Fig. 12 record (Fig. 2's is `mix(seed) >> 1`).
    pub seed: u64,
    /// Fig. 12's `2D_7` (deg^2/s).
    pub two_d: f64,
    /// Fig. 2's `C(i, i+1)`, `i = 1..9`.
    pub profile: Vec<f64>,
}

impl Draw {
    /// Fig. 12's condition.
    pub fn fig12(&self) -> bool {
        (0.03..=0.05).contains(&self.two_d)
    }
    /// Fig. 3's conditions (module docs).
    pub fn fig3(&self) -> bool {
        let c = &self.profile;
        c.len() == 9
            && c[0] >= 0.9
            && c[1] >= 0.9
            && c[2] >= 0.0
            && c[3..7].iter().all(|&x| x > -0.99 && x < 0.9)
            && c[7] <= -0.99
            && c[8] <= -0.99
    }
}

/// The set-up `base` with the log-normal push of `x` = `(mu_b, s, T)` seeded by `seed`.
pub fn setup_of(base: &Setup, x: &[f64; 3], seed: u64) -> Setup {
    let n = x[0] * block_mass(base) / base.scales.mass();
    Model::LogNormal.setup_at(base, &[n, x[1], x[2]], seed)
}

fn record(base: &Setup, patterns: &Patterns, x: &[f64; 3], seed: u64) -> Option<Statistics> {
    let s = setup_of(base, x, seed);
    let out = quasi_static::simulate(&s, patterns).ok()?;
    Some(Statistics::of(&analyse(&s, &out).ok()?, s.cylinder))
}

fn block_mass(s: &Setup) -> f64 {
    match s.confinement {
        crate::experiment::setups::Confinement::Block { mass, .. } => mass,
        crate::experiment::setups::Confinement::Push { mean } => mean * s.scales.mass(),
    }
}

/// `draws` draws (module docs), in parallel; a draw whose push meets no steady pattern in
/// either experiment is dropped.
pub fn draws(draws: usize, tick: &(dyn Fn() + Sync)) -> Result<Vec<Draw>, ExperimentError> {
    let (fig12, fig2) = (Setup::of(Name::Fig12), Setup::of(Name::Fig2));
    let (p12, p2) = (Patterns::of(&fig12)?, Patterns::of(&fig2)?);
    let out: Vec<Option<Draw>> = (0..draws as u64)
        .into_par_iter()
        .map(|j| {
            let seed = mix(0x5EED_2000 ^ j) >> 1;
            let v = |i: u64| uniform(seed, i);
            let x = [
                (0.05f64.ln() + (1.0f64 / 0.05).ln() * v(0)).exp(),
                1.5 * v(1),
                (0.09f64.ln() + (343.0f64 / 0.09).ln() * v(2)).exp(),
            ];
            let a = record(&fig12, &p12, &x, seed);
            let b = record(&fig2, &p2, &x, mix(seed) >> 1);
            tick();
            let (a, b) = (a?, b?);
            Some(Draw {
                x,
                seed,
                two_d: a.get("2D_7")?,
                profile: (1..10)
                    .filter_map(|i| b.get(&format!("C({i},{})", i + 1)))
                    .collect(),
            })
        })
        .collect();
    Ok(out.into_iter().flatten().collect())
}

/// Which draws a row of the table keeps.
type Condition = dyn Fn(&Draw) -> bool;

/// The worked example's table (markdown).
pub fn table(draws: &[Draw], total: usize) -> String {
    let mut s = format!(
        "# The paper's numbers: which log-normal pushes are consistent\n\n{} draws from the prior ({} simulated \
         in both experiments). Conditions: `host-tests/src/studies/inference/paper.rs`.\n\n\
         | accepted by | draws | mu_b 5 % / 50 % / 95 % | s | T (s) |\n|---|---|---|---|---|\n",
        total,
        draws.len()
    );
    let rows: [(&str, &Condition); 4] = [
        ("the prior (every draw)", &|_| true),
        ("Fig. 12: 2D_7 in [0.03, 0.05] deg²/s", &Draw::fig12),
        ("Fig. 3: the profile", &Draw::fig3),
        ("both", &|d: &Draw| d.fig12() && d.fig3()),
    ];
    for (name, keep) in rows {
        let kept: Vec<&Draw> = draws.iter().filter(|d| keep(d)).collect();
        let w = vec![1.0 / kept.len().max(1) as f64; kept.len()];
        let q = |k: usize| -> String {
            let v: Vec<f64> = kept.iter().map(|d| d.x[k]).collect();
            if v.is_empty() {
                return "-".into();
            }
            let at = |f| quantile(&v, &w, f);
            format!("{:.3} / {:.3} / {:.3}", at(0.05), at(0.5), at(0.95))
        };
        let _ = writeln!(
            s,
            "| {name} | {} | {} | {} | {} |",
            kept.len(),
            q(0),
            q(1),
            q(2)
        );
    }
    s
}
