//! Parameter sweeps: a grid over at most two of the chain's parameters, every point run from
//! rest with the stick-capturing stepper to its steady state (or to `t'_end`).
//!
//! Units as everywhere in the host: forces in m g, time `t' = t g / v_p`, friction
//! coefficients dimensionless. An axis `A:B:N` is the `N >= 2` points
//! `A + (B - A) k / (N - 1)`, `k = 0 .. N - 1` (both ends exact). Point `p` of a grid with axes
//! `x` (`n_x` points) and `y` (`n_y`) is `(x_{p / n_y}, y_{p mod n_y})`: the first axis
//! varies slowest. Shard `I/N` (`I = 1 .. N`) holds the points `p` with `p mod N = I - 1`.
//!
//! * [`point`]: what one point records (steady pattern, `L_1`, `T'_trans`, `N_0`, `p(L_1)`).
//! * [`table`]: `DIR/points.csv`, streamed, resumed, sorted, merged.
//! * [`boundaries`]: the oracle's boundaries between predicted patterns.
//! * [`phase_map`]: the heat maps of `L_1` and `T'_trans` with the oracle's boundaries.

use rollchain::Friction;
pub mod boundaries;
pub mod phase_map;
pub mod point;
pub mod table;

use crate::run::{Drive, Scene, StepperChoice};
use rollchain::Control;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Largest number of grid points a sweep accepts.
pub const MAX_POINTS: usize = 1_000_000;

/// A parameter a sweep can vary, named after its flag (`--mu`, `--mu-plane`, ...).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Param {
    /// Cylinder-cylinder friction `mu`.
    Mu,
    /// Cylinder-plane friction `mu'`.
    MuPlane,
    /// Cylinder-wall friction `mu''`.
    MuWall,
    /// Total confinement `N_0 + N_L` (m g).
    Total,
    /// Left confinement `N_0` (m g).
    Left,
    /// Standard deviation `sigma` of the random drive (m g).
    Noise,
    /// Correlation time `T` of the random drive (`v_p / g`).
    CorrelationTime,
}

impl Param {
    /// The flag without its dashes, which is also the column of `points.csv`.
    pub fn flag(self) -> &'static str {
        match self {
            Param::Mu => "mu",
            Param::MuPlane => "mu-plane",
            Param::MuWall => "mu-wall",
            Param::Total => "total",
            Param::Left => "left",
            Param::Noise => "noise",
            Param::CorrelationTime => "correlation-time",
        }
    }

    /// The symbol in a figure.
    pub fn symbol(self) -> &'static str {
        match self {
            Param::Mu => "μ",
            Param::MuPlane => "μ′",
            Param::MuWall => "μ″",
            Param::Total => "N_0 + N_L",
            Param::Left => "N_0",
            Param::Noise => "σ",
            Param::CorrelationTime => "T",
        }
    }

    /// The axis label of a figure: the symbol and its unit.
    pub fn label(self) -> String {
        match self {
            Param::Mu | Param::MuPlane | Param::MuWall => self.symbol().into(),
            Param::Total | Param::Left | Param::Noise => format!("{}  (m g)", self.symbol()),
            Param::CorrelationTime => format!("{}  (v_p / g)", self.symbol()),
        }
    }

    /// Whether `x` is in this parameter's range (friction and `sigma` `>= 0`, `T > 0`, the
    /// confinement any finite number); the reason when it is not.
    fn check(self, x: f64) -> Result<(), &'static str> {
        match self {
            _ if !x.is_finite() => Err("is not finite"),
            Param::Mu | Param::MuPlane | Param::MuWall | Param::Noise if x < 0.0 => {
                Err("is negative")
            }
            Param::CorrelationTime if x <= 0.0 => Err("must be positive"),
            _ => Ok(()),
        }
    }
}

/// A parameter's value in a sweep: fixed, or an axis `A:B:N`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Values {
    /// One value for every point.
    Fixed(f64),
    /// `count >= 2` points from `from` to `to`, both included.
    Axis {
        /// First value `A`.
        from: f64,
        /// Last value `B`.
        to: f64,
        /// Number of points `N`.
        count: usize,
    },
}

impl Values {
    /// Parses `X` or `A:B:N` for `param`, checking every value against its range.
    pub fn parse(param: Param, s: &str) -> Result<Self, String> {
        let number = |t: &str| -> Result<f64, String> {
            let x: f64 = t.parse().map_err(|_| format!("{t:?} is not a number"))?;
            param.check(x).map_err(|why| format!("{x} {why}"))?;
            Ok(x)
        };
        let parts: Vec<&str> = s.split(':').collect();
        match parts[..] {
            [x] => Ok(Values::Fixed(number(x)?)),
            [a, b, n] => {
                let count: usize = n
                    .parse()
                    .map_err(|_| format!("the point count {n:?} is not a whole number"))?;
                if count < 2 {
                    return Err(format!(
                        "an axis A:B:N has N >= 2 points (got {count}); give one number for a fixed value"
                    ));
                }
                Ok(Values::Axis {
                    from: number(a)?,
                    to: number(b)?,
                    count,
                })
            }
            _ => Err(format!("{s:?} is neither a number nor an axis A:B:N")),
        }
    }

    /// Number of values (1 when fixed).
    pub fn count(&self) -> usize {
        match *self {
            Values::Fixed(_) => 1,
            Values::Axis { count, .. } => count,
        }
    }

    /// Value `k` (`k < count`); the last is `to` exactly.
    pub fn at(&self, k: usize) -> f64 {
        match *self {
            Values::Fixed(x) => x,
            Values::Axis { to, count, .. } if k + 1 >= count => to,
            Values::Axis { from, to, count } => {
                from + (to - from) * (k as f64 / (count - 1) as f64)
            }
        }
    }

    /// `(A, B)`: the range of the values.
    pub fn range(&self) -> (f64, f64) {
        (self.at(0), self.at(self.count() - 1))
    }

    /// The value at the continuous position `u` in `0..=1` along the axis (the oracle's fine
    /// grid between the sweep's points).
    pub fn lerp(&self, u: f64) -> f64 {
        let (a, b) = self.range();
        a + (b - a) * u
    }
}

/// Which part of a sweep this run covers: `index` of `count` (`1 <= index <= count`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// `I`, 1-based.
    pub index: usize,
    /// `N`.
    pub count: usize,
}

impl Shard {
    /// The whole sweep.
    pub const WHOLE: Shard = Shard { index: 1, count: 1 };

    /// Parses `I/N` with `1 <= I <= N`.
    pub fn parse(s: &str) -> Result<Self, String> {
        let (i, n) = s
            .split_once('/')
            .ok_or_else(|| format!("{s:?} is not I/N"))?;
        let index: usize = i
            .parse()
            .map_err(|_| format!("{i:?} is not a whole number"))?;
        let count: usize = n
            .parse()
            .map_err(|_| format!("{n:?} is not a whole number"))?;
        if count == 0 || index == 0 || index > count {
            return Err(format!("shard {index}/{count}: needs 1 <= I <= N"));
        }
        Ok(Shard { index, count })
    }

    /// Whether point `p` belongs to this shard.
    pub fn holds(&self, p: usize) -> bool {
        p % self.count == self.index - 1
    }
}

/// Everything that defines a sweep (stored as `DIR/sweep.json`; a resumed run must match it).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Spec {
    /// Number of cylinders `L`.
    pub cylinders: usize,
    /// Every parameter given: the friction coefficients, one of `total`/`left`, and for a
    /// random drive `noise` and `correlation-time`.
    pub values: BTreeMap<Param, Values>,
    /// Realisations of a random drive per point (seeds `0 .. R - 1`, the same at every point).
    pub realisations: u32,
    /// Reduced time step `dt'`.
    pub dt: f64,
    /// Largest reduced time `t'_end` of a run.
    pub t_end: f64,
    /// The part of the grid this directory holds.
    pub shard: Shard,
}

/// A sweep that cannot be set up: the flag and why (exit status 2).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct SpecError(pub String);

impl Spec {
    /// The grid axes, in the order of [`Param`] (the first varies slowest).
    pub fn axes(&self) -> Vec<(Param, Values)> {
        self.values
            .iter()
            .filter(|(_, v)| v.count() > 1)
            .map(|(&p, &v)| (p, v))
            .collect()
    }

    /// Number of grid points.
    pub fn points(&self) -> usize {
        self.axes().iter().map(|(_, v)| v.count()).product()
    }

    /// The control: `total` or `left`.
    pub fn control(&self) -> (Control, Param) {
        if self.values.contains_key(&Param::Left) {
            (Control::Left, Param::Left)
        } else {
            (Control::Total, Param::Total)
        }
    }

    /// Whether the drive is random (`--noise`).
    pub fn random(&self) -> bool {
        self.values.contains_key(&Param::Noise)
    }

    /// The grid indices `(k_x, k_y)` of point `p` along each axis.
    pub fn indices(&self, p: usize) -> Vec<usize> {
        let axes = self.axes();
        let mut rest = p;
        let mut k = vec![0; axes.len()];
        for (slot, (_, v)) in k.iter_mut().zip(&axes).rev() {
            *slot = rest % v.count();
            rest /= v.count();
        }
        k
    }

    /// Every parameter's value at point `p`.
    pub fn values_at(&self, p: usize) -> BTreeMap<Param, f64> {
        let k = self.indices(p);
        let mut axis = 0;
        self.values
            .iter()
            .map(|(&param, v)| {
                let x = if v.count() > 1 {
                    axis += 1;
                    v.at(k[axis - 1])
                } else {
                    v.at(0)
                };
                (param, x)
            })
            .collect()
    }

    /// The scene of one run: the values `at`, realisation `seed` of a random drive.
    pub fn scene(&self, at: &BTreeMap<Param, f64>, seed: u64) -> Scene {
        let get = |p: Param| at.get(&p).copied().unwrap_or(0.0);
        let (control, flag) = self.control();
        let steps = (self.t_end / self.dt).ceil() as u64;
        let mut s = Scene::new(
            self.cylinders,
            Friction {
                mu: get(Param::Mu),
                mu_plane: get(Param::MuPlane),
            },
            Drive::Constant { mean: get(flag) },
            self.dt,
            steps,
        )
        .with_stepper(StepperChoice::Implicit);
        s.mu_wall = get(Param::MuWall);
        s.control = control;
        if self.random() {
            s.drive = Drive::Random {
                mean: get(flag),
                sigma: get(Param::Noise),
                correlation_time: get(Param::CorrelationTime),
                seed,
            };
        }
        s
    }

    /// Checks the sweep as a whole and every point's parameters (the kernel's checks), so a
    /// bad grid is refused before anything runs; the error names the flag and the point.
    pub fn check(&self) -> Result<(), SpecError> {
        let has = |p: Param| self.values.contains_key(&p);
        let missing = [Param::Mu, Param::MuPlane].into_iter().find(|&p| !has(p));
        if let Some(p) = missing {
            return Err(SpecError(format!("--{} is required", p.flag())));
        }
        if has(Param::Total) == has(Param::Left) {
            return Err(SpecError(
                "exactly one of --total, --left is required".into(),
            ));
        }
        if has(Param::Noise) != has(Param::CorrelationTime) {
            return Err(SpecError(
                "--noise and --correlation-time go together".into(),
            ));
        }
        if self.realisations == 0 {
            return Err(SpecError("--realisations must be at least 1".into()));
        }
        if self
            .values
            .values()
            .any(|v| matches!(v, Values::Axis { count, .. } if *count < 2))
        {
            return Err(SpecError("an axis A:B:N has N >= 2 points".into()));
        }
        let axes = self.axes();
        if axes.len() > 2 {
            let flags: Vec<String> = axes
                .iter()
                .map(|(p, _)| format!("--{}", p.flag()))
                .collect();
            return Err(SpecError(format!(
                "at most two axes A:B:N (got {}: {})",
                axes.len(),
                flags.join(", ")
            )));
        }
        let n = axes
            .iter()
            .try_fold(1usize, |n, (_, v)| n.checked_mul(v.count()));
        if n.is_none_or(|n| n > MAX_POINTS) {
            return Err(SpecError(format!(
                "the grid has more than {MAX_POINTS} points"
            )));
        }
        if !(self.t_end.is_finite() && self.t_end > 0.0 && self.t_end / self.dt <= 1e9) {
            return Err(SpecError(format!(
                "--t-end {}: must be positive and at most 1e9 steps of --dt {}",
                self.t_end, self.dt
            )));
        }
        for p in 0..self.points() {
            let at = self.values_at(p);
            if let Err(e) = crate::run::build(&self.scene(&at, 0)) {
                return Err(SpecError(format!("{} at {}", e, self.describe(&at))));
            }
        }
        Ok(())
    }

    /// `mu = 0.2, total = 1.4`: the axis values of a point.
    pub fn describe(&self, at: &BTreeMap<Param, f64>) -> String {
        let parts: Vec<String> = self
            .axes()
            .iter()
            .map(|(p, _)| format!("{} = {}", p.flag(), at[p]))
            .collect();
        if parts.is_empty() {
            "the point".into()
        } else {
            parts.join(", ")
        }
    }
}

/// What a sweep run did.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// Points of this shard.
    pub points: usize,
    /// Points run now.
    pub ran: usize,
    /// Points found in `points.csv` from an earlier run (not run again).
    pub resumed: usize,
    /// Points whose run failed (their `error` field).
    pub failed: usize,
    /// Wall time of the points run now, seconds.
    pub seconds: f64,
    /// The figures written (when the whole grid is there).
    pub figures: Vec<std::path::PathBuf>,
}

/// Checks `spec` ([`Spec::check`]) and runs the points of its shard that `dir` does not hold yet, in parallel (rayon), each
/// row appended to `points.csv` as it finishes and `tick()` called; then sorts the table
/// and, when `dir` holds the whole grid, draws the phase maps.
pub fn run(
    spec: &Spec,
    dir: &std::path::Path,
    tick: impl Fn() + Sync,
) -> Result<Report, table::SweepError> {
    use rayon::prelude::*;
    spec.check()?;
    let (table, done) = table::Table::open(dir, spec)?;
    let pending: Vec<usize> = (0..spec.points())
        .filter(|&p| spec.shard.holds(p) && !done.contains_key(&p))
        .collect();
    let table = std::sync::Mutex::new(table);
    let start = std::time::Instant::now();
    pending.par_iter().try_for_each(|&p| {
        let at = spec.values_at(p);
        let outcome = point::run(spec, &at).map_err(|e| e.to_string());
        let line = table::row(spec, p, &outcome, boundaries::oracle_l1(spec, &at));
        table
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .append(&line)?;
        tick();
        Ok::<(), table::SweepError>(())
    })?;
    let seconds = start.elapsed().as_secs_f64();
    let rows = table::read(dir, spec)?;
    table::write_sorted(dir, spec, &rows)?;
    let figures = if spec.shard == Shard::WHOLE && rows.len() == spec.points() {
        phase_map::write(dir, spec, &rows)?
    } else {
        Vec::new()
    };
    Ok(Report {
        points: (0..spec.points()).filter(|&p| spec.shard.holds(p)).count(),
        ran: pending.len(),
        resumed: done.len(),
        failed: rows.values().filter(|r| r.failed).count(),
        seconds,
        figures,
    })
}
