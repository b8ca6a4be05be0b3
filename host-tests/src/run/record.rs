//! Running a [`Scene`] with sampling, summary statistics and atomic CSV output.

use crate::run::files::{follow_links, partial_files, partial_of};
use crate::run::{build, BuildError, DynForces, Scene};
use rollchain::StepError;
use serde::Serialize;
use std::io::Write;
use std::path::{Path, PathBuf};

/// One recorded instant.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// `t'`.
    pub t: f64,
    /// `omega'_i`.
    pub omega: Vec<f64>,
    /// `theta'_i`.
    pub theta: Vec<f64>,
    /// Forces of the solve at `t'` (when requested).
    pub forces: Option<DynForces>,
}

/// What a run produced.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Final `t'`.
    pub t_end: f64,
    /// Steps taken.
    pub steps: u64,
    /// Final `omega'`.
    pub omega: Vec<f64>,
    /// Mean of `omega'` over the last 10 % of the steps (at least one step).
    pub omega_mean: Vec<f64>,
    /// Final `theta'`.
    pub theta: Vec<f64>,
    /// `+` (mean above [`ROLLING`]), `-` (below `-ROLLING`), `?` otherwise, per cylinder.
    pub pattern: String,
    /// Leading `+` of the pattern: how many cylinders, counted from the left wall, roll with
    /// the plane in the last 10 % of the run. Not the paper's phase-I length `L_1` (the
    /// oracle's `transient_phase1_length`): a counter-rotating array next to phase I may
    /// end with its first cylinder rolling too (Fig. 7 at 1.4: `L_1 = 1`, `++-+`, 2).
    pub leading_rolling: usize,
    /// Mean `N_0` over the last 10 % of the steps.
    pub n_left_mean: f64,
    /// Forces at the final state (with `--forces`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub forces: Option<DynForces>,
}

/// A run failed: building, stepping or writing.
#[derive(Debug)]
#[non_exhaustive]
pub enum RunError {
    /// Interrupted (the progress callback asked to stop).
    Interrupted,
    /// A reported summary quantity (named) is not finite.
    NotFinite(&'static str),
    /// Bad scene.
    Build(BuildError),
    /// Inadmissible step.
    Step(StepError),
    /// I/O.
    Io(std::io::Error),
}

impl core::fmt::Display for RunError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            RunError::Interrupted => write!(f, "interrupted"),
            RunError::NotFinite(q) => write!(f, "the run's {q} is not finite"),
            RunError::Build(e) => write!(f, "{e}"),
            RunError::Step(e) => write!(f, "{e}"),
            RunError::Io(e) => write!(f, "{e}"),
        }
    }
}
impl std::error::Error for RunError {}
impl From<BuildError> for RunError {
    fn from(e: BuildError) -> Self {
        RunError::Build(e)
    }
}
impl From<StepError> for RunError {
    fn from(e: StepError) -> Self {
        RunError::Step(e)
    }
}
impl From<std::io::Error> for RunError {
    fn from(e: std::io::Error) -> Self {
        RunError::Io(e)
    }
}

/// `|omega'|` (units of `v_p / R`) beyond which a cylinder rolls in a rotation pattern: with
/// the plane (`+`, `omega' > ROLLING`) or against it (`-`, `omega' < -ROLLING`). Rolling is
/// `omega' = +-1`; the margin holds the sign stepper's chatter and a slow drive's lag.
pub const ROLLING: f64 = 0.9;

/// Classifies mean angular velocities into the pattern string ([`ROLLING`]).
pub fn pattern_of(omega_mean: &[f64]) -> String {
    omega_mean
        .iter()
        .map(|&w| {
            if w > ROLLING {
                '+'
            } else if w < -ROLLING {
                '-'
            } else {
                '?'
            }
        })
        .collect()
}

/// Runs `scene`, calling `record` at `t' = 0` and every `every` steps (and at the end), with
/// forces when `forces` is set. Stops at the first inadmissible step.
pub fn run(
    scene: &Scene,
    every: u64,
    forces: bool,
    record: impl FnMut(&Sample),
) -> Result<Summary, RunError> {
    run_with_progress(scene, every, forces, record, |_| true)
}

/// [`run`], calling `progress(n)` after every `PROGRESS_EVERY` steps `n`; a `false` from it
/// stops the run with [`RunError::Interrupted`].
pub fn run_with_progress(
    scene: &Scene,
    every: u64,
    forces: bool,
    mut record: impl FnMut(&Sample),
    mut progress: impl FnMut(u64) -> bool,
) -> Result<Summary, RunError> {
    let mut chain = build(scene)?;
    let l = scene.cylinders;
    let every = every.max(1);
    let tail = (scene.steps / 10).max(1);
    let mut sum = vec![0.0; l];
    let mut n_left_sum = 0.0;
    let mut f = DynForces::default();
    let sample = |chain: &dyn crate::run::DynChain, f: Option<DynForces>| Sample {
        t: chain.time(),
        omega: chain.omega().to_vec(),
        theta: chain.theta(),
        forces: f,
    };
    // The initial solve is needed for the samples and, with no steps, for the means.
    let initial = if forces || scene.steps == 0 {
        Some(chain.forces()?)
    } else {
        None
    };
    record(&sample(chain.as_ref(), initial.clone().filter(|_| forces)));
    // The sign ansatz's forces at t' are a function of the state (its solve at t'); the other
    // steppers report the forces they imposed over the step that ended at t' (a stuck
    // contact's force is theirs, not the sign ansatz's `sgn(0) = 0`).
    let own = forces && !matches!(scene.stepper, crate::run::StepperChoice::Sign);
    for n in 1..=scene.steps {
        let in_tail = n > scene.steps - tail.min(scene.steps);
        // the tail's N_0 comes from the step's own solve
        chain.step(if in_tail || own { Some(&mut f) } else { None })?;
        if in_tail {
            for (s, w) in sum.iter_mut().zip(chain.omega()) {
                *s += w;
            }
            n_left_sum += f.normal[0];
        }
        if n % every == 0 || n == scene.steps {
            let fs = match (forces, own) {
                (false, _) => None,
                (true, true) => Some(f.clone()),
                (true, false) => Some(chain.forces()?),
            };
            record(&sample(chain.as_ref(), fs));
        }
        if n % PROGRESS_EVERY == 0 && !progress(n) {
            return Err(RunError::Interrupted);
        }
    }
    let count = tail.min(scene.steps).max(1) as f64;
    // With no steps, the "last 10 %" is the initial state itself.
    let (omega_mean, n_left_mean) = match &initial {
        Some(f0) if scene.steps == 0 => (chain.omega().to_vec(), f0.normal[0]),
        _ => (sum.iter().map(|s| s / count).collect(), n_left_sum / count),
    };
    let pattern = pattern_of(&omega_mean);
    let leading_rolling = pattern.chars().take_while(|&c| c == '+').count();
    let final_forces = match (forces, own && scene.steps > 0) {
        (false, _) => None,
        (true, true) => Some(f.clone()),
        (true, false) => Some(chain.forces()?),
    };
    let summary = Summary {
        t_end: chain.time(),
        steps: scene.steps,
        omega: chain.omega().to_vec(),
        omega_mean,
        theta: chain.theta(),
        pattern,
        leading_rolling,
        n_left_mean,
        forces: final_forces,
    };
    summary.check_finite()?;
    Ok(summary)
}

/// Steps between two calls of the progress callback of [`run_with_progress`].
pub const PROGRESS_EVERY: u64 = 4096;

impl Summary {
    /// Every reported number must be finite (the kernel refuses non-finite states, so this
    /// only catches a mean that overflows).
    fn check_finite(&self) -> Result<(), RunError> {
        let bad = RunError::NotFinite;
        if !self.t_end.is_finite() {
            return Err(bad("final time"));
        }
        if !self.n_left_mean.is_finite() {
            return Err(bad("mean N_0"));
        }
        if self.omega_mean.iter().any(|x| !x.is_finite()) {
            return Err(bad("mean omega'"));
        }
        Ok(())
    }
}

/// CSV header for `l` cylinders.
pub fn csv_header(l: usize, forces: bool) -> Vec<String> {
    let mut h = vec!["t".to_string()];
    h.extend((1..=l).map(|i| format!("omega{i}")));
    h.extend((1..=l).map(|i| format!("theta{i}")));
    if forces {
        h.push("compression".into());
        h.extend((0..=l).map(|k| format!("N{k}")));
        h.extend((0..=l).map(|k| format!("T{k}")));
        h.extend((1..=l).map(|i| format!("R{i}")));
        h.extend((1..=l).map(|i| format!("S{i}")));
    }
    h
}

/// CSV row of a sample.
pub fn csv_row(s: &Sample) -> Vec<f64> {
    let mut r = vec![s.t];
    r.extend(&s.omega);
    r.extend(&s.theta);
    if let Some(f) = &s.forces {
        r.push(f.compression);
        r.extend(&f.normal);
        r.extend(&f.tangential);
        r.extend(&f.reaction);
        r.extend(&f.plane);
    }
    r
}

/// A CSV output, `-` for standard output. A file is written through `<file>.partial` next to
/// its target (symbolic links are followed, so a link stays a link), renamed onto it by
/// [`AtomicCsv::commit`]; dropped uncommitted (a failed run) or on a signal (see
/// [`crate::run::files::remove_partial_files_on_signal`]) the partial file is removed, so no partial output is
/// left behind. Values are written in shortest round-trip form.
pub struct AtomicCsv {
    /// Target and partial file; `None` for standard output.
    files: Option<(PathBuf, PathBuf)>,
    writer: Option<csv::Writer<Box<dyn Write>>>,
}

impl AtomicCsv {
    /// Creates the partial file (or takes standard output for `-`) and writes the header.
    pub fn create(path: &Path, header: &[String]) -> Result<Self, RunError> {
        let (files, sink): (_, Box<dyn Write>) = if path == Path::new("-") {
            (None, Box::new(std::io::BufWriter::new(std::io::stdout())))
        } else {
            let target = follow_links(path)?;
            let tmp = partial_of(&target);
            let file = std::fs::File::create(&tmp)?;
            partial_files().push(tmp.clone());
            (Some((target, tmp)), Box::new(std::io::BufWriter::new(file)))
        };
        let mut out = Self {
            files,
            writer: Some(csv::Writer::from_writer(sink)),
        };
        out.record(header.iter().cloned())?;
        Ok(out)
    }

    fn record(&mut self, fields: impl IntoIterator<Item = String>) -> Result<(), RunError> {
        match self.writer.as_mut() {
            Some(w) => w.write_record(fields).map_err(|e| RunError::Io(e.into())),
            None => Ok(()),
        }
    }

    /// Appends one row.
    pub fn row(&mut self, values: &[f64]) -> Result<(), RunError> {
        self.record(values.iter().map(|x| format!("{x:e}")))
    }

    /// Flushes and renames the file into place.
    pub fn commit(mut self) -> Result<(), RunError> {
        if let Some(w) = self.writer.take() {
            let mut inner = w
                .into_inner()
                .map_err(|e| std::io::Error::other(e.to_string()))?;
            inner.flush()?;
        }
        if let Some((target, tmp)) = self.files.take() {
            let renamed = std::fs::rename(&tmp, &target);
            partial_files().retain(|p| p != &tmp);
            if renamed.is_err() {
                let _ = std::fs::remove_file(&tmp);
            }
            renamed?;
        }
        Ok(())
    }
}

impl Drop for AtomicCsv {
    fn drop(&mut self) {
        self.writer = None;
        if let Some((_, tmp)) = self.files.take() {
            let _ = std::fs::remove_file(&tmp);
            partial_files().retain(|p| p != &tmp);
        }
    }
}

/// Writes `rows` to `path` atomically (see [`AtomicCsv`]).
pub fn write_csv_atomic(path: &Path, header: &[String], rows: &[Vec<f64>]) -> Result<(), RunError> {
    let mut out = AtomicCsv::create(path, header)?;
    for r in rows {
        out.row(r)?;
    }
    out.commit()
}
