//! Running a [`Scene`] with sampling, summary statistics and atomic CSV output.

use crate::sim::{build, BuildError, DynForces, Scene};
use rollchain::StepError;
use serde::Serialize;
use std::io::Write;
use std::path::Path;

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
    /// `+` (mean above 0.9), `-` (below -0.9), `?` otherwise, per cylinder.
    pub pattern: String,
    /// Leading `+` of the pattern: cylinders rolling with the plane from the left (phase I).
    pub phase1_length: usize,
    /// Mean `N_0` over the last 10 % of the steps.
    pub n_left_mean: f64,
    /// Forces at the final state (with `--forces`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub forces: Option<DynForces>,
}

/// A run failed: building, stepping or writing.
#[derive(Debug)]
pub enum RunError {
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

/// Classifies mean angular velocities into the pattern string.
pub fn pattern_of(omega_mean: &[f64]) -> String {
    omega_mean
        .iter()
        .map(|&w| {
            if w > 0.9 {
                '+'
            } else if w < -0.9 {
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
    mut record: impl FnMut(&Sample),
) -> Result<Summary, RunError> {
    let mut chain = build(scene)?;
    let l = scene.cylinders;
    let every = every.max(1);
    let tail = (scene.steps / 10).max(1);
    let mut sum = vec![0.0; l];
    let mut n_left_sum = 0.0;
    let mut f = DynForces::default();
    let sample = |chain: &dyn crate::sim::DynChain, f: Option<DynForces>| Sample {
        t: chain.time(),
        omega: chain.omega().to_vec(),
        theta: chain.theta(),
        forces: f,
    };
    let initial_forces = if forces { Some(chain.forces()?) } else { None };
    record(&sample(chain.as_ref(), initial_forces));
    for n in 1..=scene.steps {
        let in_tail = n > scene.steps - tail.min(scene.steps);
        // the tail's N_0 comes from the step's own solve; samples re-solve at the new state
        chain.step(if in_tail { Some(&mut f) } else { None })?;
        if in_tail {
            for (s, w) in sum.iter_mut().zip(chain.omega()) {
                *s += w;
            }
            n_left_sum += f.normal[0];
        }
        if n % every == 0 || n == scene.steps {
            let fs = if forces { Some(chain.forces()?) } else { None };
            record(&sample(chain.as_ref(), fs));
        }
    }
    let count = tail.min(scene.steps).max(1) as f64;
    let omega_mean: Vec<f64> = if scene.steps == 0 {
        chain.omega().to_vec()
    } else {
        sum.iter().map(|s| s / count).collect()
    };
    let pattern = pattern_of(&omega_mean);
    let phase1_length = pattern.chars().take_while(|&c| c == '+').count();
    let final_forces = if forces { Some(chain.forces()?) } else { None };
    Ok(Summary {
        t_end: chain.time(),
        steps: scene.steps,
        omega: chain.omega().to_vec(),
        omega_mean,
        theta: chain.theta(),
        pattern,
        phase1_length,
        n_left_mean: if scene.steps == 0 {
            f64::NAN
        } else {
            n_left_sum / count
        },
        forces: final_forces,
    })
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

/// A CSV file written through `<path>.partial`, renamed to `path` by [`AtomicCsv::commit`];
/// dropped uncommitted (a failed run), it removes the partial file, so no partial output is
/// left behind. Values are written in shortest round-trip form.
pub struct AtomicCsv {
    path: std::path::PathBuf,
    tmp: std::path::PathBuf,
    writer: Option<csv::Writer<std::io::BufWriter<std::fs::File>>>,
}

impl AtomicCsv {
    /// Creates the partial file and writes the header.
    pub fn create(path: &Path, header: &[String]) -> Result<Self, RunError> {
        let tmp = path.with_extension("csv.partial");
        let file = std::fs::File::create(&tmp)?;
        let mut out = Self {
            path: path.to_path_buf(),
            tmp,
            writer: Some(csv::Writer::from_writer(std::io::BufWriter::new(file))),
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
        std::fs::rename(&self.tmp, &self.path)?;
        Ok(())
    }
}

impl Drop for AtomicCsv {
    fn drop(&mut self) {
        if self.writer.is_some() {
            self.writer = None;
            let _ = std::fs::remove_file(&self.tmp);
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
