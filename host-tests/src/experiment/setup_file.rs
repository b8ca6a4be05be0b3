//! A set-up file: everything that defines an experiment of the paper's kind, in TOML, SI
//! units (m, kg, s, m/s, m/s^2; angles in degrees; forces in units of `m g`), every field
//! required but `walls`, `stepping` and `name` (module [`crate::experiment::setups`] for the
//! model). The paper's three set-ups ship as such files (`host-tests/setups/*.toml`), which
//! `rollchain experiment fig2|fig12|fig16` reads; any other is `--setup FILE`.
//!
//! ```toml
//! name = "fig12"            # a label for headings and table.md (default: the file's stem)
//!
//! [chain]
//! cylinders = 9             # L, 1..=256
//! radius = 0.0125           # R (m), > 0
//! mass = 0.0561             # m (kg) of one cylinder, > 0
//! mu = 0.4                  # cylinder-cylinder friction, >= 0
//! mu_plane = 0.3            # cylinder-plane friction, >= 0
//!
//! [plane]
//! speed = 75e-6             # v_p (m/s), > 0
//! gravity = 9.81            # g (m/s^2), > 0
//!
//! [confinement]             # the left end: a block dragged by the plane ...
//! block_mass = 0.0238       # M_b (kg), > 0
//! block_friction = 0.3      # mu_b, > 0: the block pushes with mu_b M_b g
//! # push = 0.13             # ... or a given mean push N (m g), > 0, instead of a block
//!
//! [walls]                   # optional; the right end is a fixed wall
//! friction = 0.0            # mu'' of the end contacts, >= 0 (default 0)
//!
//! [push]                    # how the push fluctuates about its mean (see `push.rs`)
//! model = "log-normal"      # "constant" | "log-normal" | "gaussian" | "telegraph"
//! log_deviation = 0.8       # log-normal: s, >= 0
//! correlation_time = 1.0    # log-normal, gaussian: T (s), > 0
//! seed = 2000               # log-normal, gaussian, telegraph
//! # relative_deviation = 0.2  gaussian: r, >= 0
//! # contrast = 0.5            telegraph: a, in [0, 1]
//! # switching_rate = 0.1      telegraph: lambda (1/s), > 0
//!
//! [camera]
//! duration = 6870.0         # s, > 0
//! snapshot = 9.0            # s between snapshots, > 0 and <= duration
//! resolution = 0.4          # angles rounded to this (deg), > 0
//! cylinder = 7              # the filmed cylinder of the one-cylinder figures, 1..=L
//!
//! [stepping]                # optional
//! substeps = 9              # steps per snapshot, 1..=10000 (default 9)
//! ```
//!
//! An unknown field, a missing one or a value out of its range is refused, naming the field
//! and the value, before anything runs.

use crate::experiment::push::PushModel;
use crate::experiment::setup::{Confinement, Name, Setup};
use rollchain::{Rig, SiScales};
use std::path::Path;

impl Setup {
    /// The paper's set-up `name` (its file in `host-tests/setups/`).
    pub fn of(name: Name) -> Self {
        let (stem, text) = name.file();
        parse(text, stem, stem).expect("the shipped set-up files are checked by tests")
    }

    /// The set-up file at `path`.
    pub fn read(path: &Path) -> Result<Self, SetupError> {
        read(path)
    }
}

/// The file as written.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    name: Option<String>,
    chain: ChainSection,
    plane: PlaneSection,
    confinement: ConfinementSection,
    #[serde(default)]
    walls: WallsSection,
    push: PushModel,
    camera: CameraSection,
    #[serde(default)]
    stepping: SteppingSection,
}

#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct ChainSection {
    cylinders: i64,
    radius: f64,
    mass: f64,
    mu: f64,
    mu_plane: f64,
}

#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct PlaneSection {
    speed: f64,
    gravity: f64,
}

#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct ConfinementSection {
    block_mass: Option<f64>,
    block_friction: Option<f64>,
    push: Option<f64>,
}

#[derive(Clone, Debug, Default, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct WallsSection {
    #[serde(default)]
    friction: f64,
}

#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraSection {
    duration: f64,
    snapshot: f64,
    resolution: f64,
    cylinder: i64,
}

#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct SteppingSection {
    substeps: i64,
}

impl Default for SteppingSection {
    fn default() -> Self {
        Self { substeps: 9 }
    }
}

/// A set-up file that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SetupError {
    /// Not TOML of the set-up's form (an unknown or missing field, a value of the wrong type).
    #[error("{source_name}: {message}")]
    Form {
        /// The file (or the built-in set-up's name).
        source_name: String,
        /// The parser's message, which names the field and its line.
        message: String,
    },
    /// A value out of its range.
    #[error("{source_name}: {field} = {value}: {why}")]
    Value {
        /// The file.
        source_name: String,
        /// The field, as `section.name`.
        field: &'static str,
        /// Its value as written.
        value: String,
        /// What it must be.
        why: &'static str,
    },
    /// The file could not be read.
    #[error("{path}: {message}")]
    Read {
        /// The file.
        path: String,
        /// Why.
        message: String,
    },
}

/// Reads and checks the set-up file at `path`.
pub fn read(path: &Path) -> Result<Setup, SetupError> {
    let text = std::fs::read_to_string(path).map_err(|e| SetupError::Read {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    let stem = path
        .file_stem()
        .map_or_else(|| "setup".into(), |s| s.to_string_lossy().into_owned());
    parse(&text, &path.display().to_string(), &stem)
}

/// Parses and checks a set-up `text` (`source_name` for the errors, `default_name` if it has
/// no `name`).
pub fn parse(text: &str, source_name: &str, default_name: &str) -> Result<Setup, SetupError> {
    let file: File = toml::from_str(text).map_err(|e| SetupError::Form {
        source_name: source_name.into(),
        message: one_line(text, &e),
    })?;
    Check { source_name }.setup(file, default_name)
}

/// The parser's message in one line, with the line it points at and that line's text (which
/// names the field): ``line 7 (`cylinders = "ten"`): invalid type: string "ten", expected
/// i64``.
fn one_line(text: &str, e: &toml::de::Error) -> String {
    let message = e.message().split_whitespace().collect::<Vec<_>>().join(" ");
    match e.span() {
        Some(span) => {
            let line = 1 + text[..span.start.min(text.len())].matches('\n').count();
            let written = text.lines().nth(line - 1).unwrap_or("").trim();
            format!("line {line} (`{written}`): {message}")
        }
        None => message,
    }
}

/// The checks of one file.
struct Check<'a> {
    source_name: &'a str,
}

impl Check<'_> {
    fn bad(&self, field: &'static str, value: impl ToString, why: &'static str) -> SetupError {
        SetupError::Value {
            source_name: self.source_name.into(),
            field,
            value: value.to_string(),
            why,
        }
    }
    fn positive(&self, field: &'static str, v: f64) -> Result<f64, SetupError> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(self.bad(field, v, "must be positive and finite"))
        }
    }
    fn non_negative(&self, field: &'static str, v: f64) -> Result<f64, SetupError> {
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(self.bad(field, v, "must be non-negative and finite"))
        }
    }
    fn count(
        &self,
        field: &'static str,
        v: i64,
        max: i64,
        why: &'static str,
    ) -> Result<usize, SetupError> {
        if (1..=max).contains(&v) {
            Ok(v as usize)
        } else {
            Err(self.bad(field, v, why))
        }
    }

    fn setup(&self, f: File, default_name: &str) -> Result<Setup, SetupError> {
        let c = &f.chain;
        let cylinders = self.count("chain.cylinders", c.cylinders, 256, "must be 1..=256")?;
        let scales = SiScales::new(Rig {
            radius: self.positive("chain.radius", c.radius)?,
            mass: self.positive("chain.mass", c.mass)?,
            gravity: self.positive("plane.gravity", f.plane.gravity)?,
            plane_speed: self.positive("plane.speed", f.plane.speed)?,
        })
        .map_err(|_| self.bad("chain.radius", c.radius, "scales out of range"))?;
        let cam = &f.camera;
        let duration = self.positive("camera.duration", cam.duration)?;
        let snapshot = self.positive("camera.snapshot", cam.snapshot)?;
        if snapshot > duration {
            return Err(self.bad(
                "camera.snapshot",
                snapshot,
                "must not exceed camera.duration",
            ));
        }
        if duration / snapshot > 1e7 {
            return Err(self.bad("camera.snapshot", snapshot, "more than 1e7 snapshots"));
        }
        Ok(Setup {
            name: f.name.clone().unwrap_or_else(|| default_name.into()),
            cylinders,
            scales,
            duration,
            snapshot,
            resolution: self.positive("camera.resolution", cam.resolution)?,
            confinement: self.confinement(&f.confinement)?,
            mu: self.non_negative("chain.mu", c.mu)?,
            mu_plane: self.non_negative("chain.mu_plane", c.mu_plane)?,
            mu_wall: self.non_negative("walls.friction", f.walls.friction)?,
            push_model: self.push(f.push)?,
            substeps: self.count(
                "stepping.substeps",
                f.stepping.substeps,
                10_000,
                "must be 1..=10000",
            )?,
            cylinder: self.count(
                "camera.cylinder",
                cam.cylinder,
                cylinders as i64,
                "must be 1..=chain.cylinders",
            )?,
        })
    }

    fn confinement(&self, c: &ConfinementSection) -> Result<Confinement, SetupError> {
        match (c.block_mass, c.block_friction, c.push) {
            (Some(m), Some(mu), None) => Ok(Confinement::Block {
                mass: self.positive("confinement.block_mass", m)?,
                friction: self.positive("confinement.block_friction", mu)?,
            }),
            (None, None, Some(p)) => Ok(Confinement::Push {
                mean: self.positive("confinement.push", p)?,
            }),
            (_, _, Some(p)) => Err(self.bad(
                "confinement.push",
                p,
                "either a block (block_mass, block_friction) or a push, not both",
            )),
            (Some(m), None, None) => {
                Err(self.bad("confinement.block_mass", m, "needs block_friction"))
            }
            (None, Some(mu), None) => {
                Err(self.bad("confinement.block_friction", mu, "needs block_mass"))
            }
            (None, None, None) => Err(self.bad(
                "confinement",
                "{}",
                "needs block_mass and block_friction, or push",
            )),
        }
    }

    fn push(&self, p: PushModel) -> Result<PushModel, SetupError> {
        match p {
            PushModel::Constant => {}
            PushModel::LogNormal {
                log_deviation,
                correlation_time,
                ..
            } => {
                self.non_negative("push.log_deviation", log_deviation)?;
                self.positive("push.correlation_time", correlation_time)?;
            }
            PushModel::Gaussian {
                relative_deviation,
                correlation_time,
                ..
            } => {
                self.non_negative("push.relative_deviation", relative_deviation)?;
                self.positive("push.correlation_time", correlation_time)?;
            }
            PushModel::Telegraph {
                contrast,
                switching_rate,
                ..
            } => {
                if !(0.0..=1.0).contains(&contrast) {
                    return Err(self.bad("push.contrast", contrast, "must be in [0, 1]"));
                }
                self.positive("push.switching_rate", switching_rate)?;
            }
        }
        Ok(p)
    }
}
