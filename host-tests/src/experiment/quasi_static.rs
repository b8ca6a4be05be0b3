//! The quasi-static chain, the fit's fast replica: at every instant the chain is in the steady
//! pattern of the instantaneous push, so each cylinder turns at `+-omega_p`,
//!
//! ```text
//! Theta_n(t) = omega_p integral_0^t sigma_n(P(N_0(s))) ds          (deg, s; omega_p = v_p / R)
//! sigma_n(P) = +1 (n <= L_1),  (-1)^(n - L_1) (n > L_1)            (phase I, then counter-rotating)
//! ```
//!
//! `P(N)` the pattern a rolling chain keeps under a slowly moving push
//! ([`oracle::rolling_pattern`]: the longest self-consistent phase I; its length falls by one
//! each time `ln N` grows by `ln((1 + mu) / (1 - mu))`, Eq. (14)). The push is piecewise linear
//! ([`crate::experiment::push`]), so the time spent in each pattern is exact: the push crosses
//! the pattern's edges (`ln N` found to `1e-13` by bisection) at times found by linear
//! interpolation. What it leaves out is the transient after each change of pattern, some
//! `1e-4 s` at the paper's plane speed (`T'_trans` of [`crate::experiment::setups::transitions`]):
//! the full simulation ([`crate::experiment::setups::simulate`]) spends about 1 % of the
//! paper's runs there, at a cost that grows with the number of changes, i.e. as `1 / T`; this
//! chain costs one evaluation of the push per corner. `tests/quasi_static.rs` compares the two.

use crate::experiment::push::Push;
use crate::experiment::setups::{phase1_length, ExperimentError, Outcome, Setup};
use crate::reference::oracle::{self, Coefficients};
use rollchain::{Compression, Control};

/// The range of pushes (m g) over which the patterns are tabulated; beyond it the pattern at
/// its end holds.
pub const PUSH_RANGE: (f64, f64) = (1e-9, 1e4);

/// The rolling patterns of a chain as the push varies: `bands[b]` holds for `edges[b - 1] <=
/// ln N < edges[b]`, `None` where the chain has no steady pattern.
#[derive(Clone, Debug, PartialEq)]
pub struct Patterns {
    edges: Vec<f64>,
    bands: Vec<Option<Vec<f64>>>,
}

impl Patterns {
    /// The patterns of `setup`'s chain (its length and friction, the left end controlled).
    pub fn of(setup: &Setup) -> Result<Self, ExperimentError> {
        let c = Coefficients {
            mu: setup.mu,
            mu_plane: setup.mu_plane,
            mu_wall: setup.mu_wall,
        };
        let l = setup.cylinders;
        let key = |ln_n: f64| -> Result<Option<Vec<f64>>, ExperimentError> {
            let p = oracle::rolling_pattern(l, &c, Control::Left, ln_n.exp())
                .map_err(|e| ExperimentError::Oracle(e.to_string()))?;
            Ok(p.map(|p| {
                p.pattern
                    .chars()
                    .map(|s| if s == '+' { 1.0 } else { -1.0 })
                    .collect()
            }))
        };
        let (lo, hi) = (PUSH_RANGE.0.ln(), PUSH_RANGE.1.ln());
        let scan = 0.02; // in ln N; the narrowest band seen (L = 10, all but the last rolling) is 0.07
        let steps = ((hi - lo) / scan).ceil() as usize;
        let mut out = Patterns {
            edges: Vec::new(),
            bands: vec![key(lo)?],
        };
        let mut a = (lo, key(lo)?);
        for j in 1..=steps {
            let x = lo + (hi - lo) * j as f64 / steps as f64;
            let b = (x, key(x)?);
            out.split(&a, &b, &key)?;
            a = b;
        }
        Ok(out)
    }

    /// Records the edges between `a` and `b` (bisection to `1e-13` in `ln N`).
    fn split<K>(
        &mut self,
        a: &(f64, Option<Vec<f64>>),
        b: &(f64, Option<Vec<f64>>),
        key: &K,
    ) -> Result<(), ExperimentError>
    where
        K: Fn(f64) -> Result<Option<Vec<f64>>, ExperimentError>,
    {
        if a.1 == b.1 {
            return Ok(());
        }
        if b.0 - a.0 <= 1e-13 {
            self.edges.push(b.0);
            self.bands.push(b.1.clone());
            return Ok(());
        }
        let m = 0.5 * (a.0 + b.0);
        let mid = (m, key(m)?);
        self.split(a, &mid, key)?;
        self.split(&mid, b, key)
    }

    /// The band of push `n` (m g; 0 and below in the lowest).
    pub fn band(&self, n: f64) -> usize {
        let x = if n > 0.0 { n.ln() } else { f64::NEG_INFINITY };
        self.edges.partition_point(|&e| e <= x)
    }

    /// The pattern of band `b` (`+1`/`-1` per cylinder), `None` if it has none.
    pub fn pattern(&self, b: usize) -> Option<&[f64]> {
        self.bands.get(b).and_then(|p| p.as_deref())
    }

    /// The pushes (m g) where the pattern changes, ascending.
    pub fn edges(&self) -> impl Iterator<Item = f64> + '_ {
        self.edges.iter().map(|e| e.exp())
    }

    /// The push (m g) at the lower edge of band `b`.
    fn edge(&self, b: usize) -> f64 {
        self.edges[b - 1].exp()
    }
}

/// Simulates `setup` quasi-statically (module docs), with the patterns of its chain.
pub fn simulate(setup: &Setup, patterns: &Patterns) -> Result<Outcome, ExperimentError> {
    run(setup, patterns, false).map(|r| r.0)
}

/// [`simulate`], and the times (s) at which each cylinder's rotation changes sign: the events
/// of the paper's Eqs. (22)-(23), exact for the piecewise-linear push.
pub fn sign_changes(
    setup: &Setup,
    patterns: &Patterns,
) -> Result<(Outcome, Vec<Vec<f64>>), ExperimentError> {
    run(setup, patterns, true)
}

fn run(
    setup: &Setup,
    patterns: &Patterns,
    events: bool,
) -> Result<(Outcome, Vec<Vec<f64>>), ExperimentError> {
    let sc = setup.scales;
    let n = setup.cylinders;
    let push = setup.drive()?;
    let interval = sc.reduced_time(setup.snapshot);
    let snapshots = setup.snapshots();
    let mut out = Outcome::empty(n, snapshots);
    let mut walk = Walk {
        patterns,
        push: &push,
        theta: vec![0.0; n],
        time_in: vec![0.0; n + 2],
        t: 0.0,
        value: push.at(0.0),
        band: patterns.band(push.at(0.0)),
        last_l1: None,
        changes: 0,
        per_second: sc.reduced_time(1.0),
        events: events.then(|| vec![Vec::new(); n]),
        last_band: None,
    };
    walk.check(0.0, walk.value, walk.band)?;
    for k in 0..=snapshots {
        if k > 0 {
            walk.advance(k as f64 * interval)?;
        }
        out.record(setup, &walk.theta, k);
    }
    let total = snapshots as f64 * interval;
    for (f, t) in out.fractions.iter_mut().zip(&walk.time_in) {
        *f = t / total;
    }
    out.changes = walk.changes;
    Ok((out, walk.events.unwrap_or_default()))
}

/// The push walked corner by corner, the time in each pattern integrated.
struct Walk<'a> {
    patterns: &'a Patterns,
    push: &'a Push,
    /// Reduced angles.
    theta: Vec<f64>,
    /// Reduced time spent at each phase-I length `L_1 = 0..=L` (the last entry unused).
    time_in: Vec<f64>,
    t: f64,
    value: f64,
    band: usize,
    last_l1: Option<usize>,
    changes: u64,
    /// Reduced time units per second.
    per_second: f64,
    /// Sign changes of each cylinder (s), when recorded.
    events: Option<Vec<Vec<f64>>>,
    /// The band of the last dwell.
    last_band: Option<usize>,
}

impl Walk<'_> {
    /// Walks to reduced time `until`.
    fn advance(&mut self, until: f64) -> Result<(), ExperimentError> {
        while self.t < until {
            let next = self.push.linear_until(self.t).unwrap_or(until).min(until);
            let next = if next > self.t { next } else { until };
            let v = self.push.at(next);
            let b = self.patterns.band(v);
            // the edges crossed on the way, in order
            let (t0, v0) = (self.t, self.value);
            let mut here = self.band;
            while here != b {
                let (edge, to) = if b > here {
                    (self.patterns.edge(here + 1), here + 1)
                } else {
                    (self.patterns.edge(here), here - 1)
                };
                let tc = (t0 + (next - t0) * ((edge - v0) / (v - v0))).clamp(self.t, next);
                self.check(tc, edge, to)?;
                self.dwell(tc - self.t, here);
                self.t = tc;
                here = to;
            }
            self.dwell(next - self.t, b);
            (self.t, self.value, self.band) = (next, v, b);
        }
        Ok(())
    }

    /// `dt` (reduced) in band `b`.
    fn dwell(&mut self, dt: f64, b: usize) {
        let Some(p) = self.patterns.pattern(b) else {
            return;
        };
        for (th, s) in self.theta.iter_mut().zip(p) {
            *th += s * dt;
        }
        if let (Some(events), Some(last)) = (&mut self.events, self.last_band) {
            if last != b {
                let before = self.patterns.pattern(last).unwrap_or(p);
                for ((e, now), was) in events.iter_mut().zip(p).zip(before) {
                    if now != was {
                        e.push(self.t / self.per_second);
                    }
                }
            }
        }
        self.last_band = Some(b);
        let l1 = phase1_length(p).unwrap_or(p.len() + 1);
        self.time_in[l1] += dt;
        if self.last_l1.is_some_and(|l| l != l1) {
            self.changes += 1;
        }
        self.last_l1 = Some(l1);
    }

    /// Refuses a band without a steady pattern.
    fn check(&self, t: f64, push: f64, b: usize) -> Result<(), ExperimentError> {
        match self.patterns.pattern(b) {
            Some(_) => Ok(()),
            None => Err(ExperimentError::NoPattern {
                push,
                time: t / self.per_second,
            }),
        }
    }
}
