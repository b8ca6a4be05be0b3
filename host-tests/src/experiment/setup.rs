//! What an experiment is (SI units): the chain, the plane, the confinement and its push model,
//! the camera, the stepping. [`crate::experiment::setup_file`] reads one from a file (and the
//! paper's three, [`Name`]); [`crate::experiment::setups`] simulates it.

use crate::experiment::push::{Push, PushModel};
use rollchain::SiScales;

/// One of the paper's set-ups.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Name {
    /// Fig. 2 (and 3): L = 10, 7.5 g block, 6870 s, angles to 1 deg.
    Fig2,
    /// Figs. 12-15: L = 9, 23.8 g block, cylinder 7, angles to 0.4 deg.
    Fig12,
    /// Figs. 16-17: L = 14, v_p = 125 um/s, 7.5 g block.
    Fig16,
}

impl Name {
    /// The set-up file that ships for it (`host-tests/setups/`).
    pub fn file(self) -> (&'static str, &'static str) {
        match self {
            Name::Fig2 => ("fig2", include_str!("../../setups/fig2.toml")),
            Name::Fig12 => ("fig12", include_str!("../../setups/fig12.toml")),
            Name::Fig16 => ("fig16", include_str!("../../setups/fig16.toml")),
        }
    }
}

/// What pushes cylinder 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Confinement {
    /// A block of `mass` (kg) dragged by the plane with friction `friction`: `N = mu_b M_b g`.
    Block {
        /// `M_b` (kg).
        mass: f64,
        /// `mu_b`.
        friction: f64,
    },
    /// A given mean push `mean` (m g).
    Push {
        /// `N` (m g).
        mean: f64,
    },
}

/// Everything that defines an experiment (SI units; [`crate::experiment::setup_file`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Setup {
    /// A label.
    pub name: String,
    /// Cylinders `L`, 1..=256.
    pub cylinders: usize,
    /// `R`, `m`, `g`, `v_p`.
    pub scales: SiScales<f64>,
    /// Run length (s).
    pub duration: f64,
    /// Time between snapshots `delta t` (s).
    pub snapshot: f64,
    /// Angle resolution of the camera (deg).
    pub resolution: f64,
    /// The left end.
    pub confinement: Confinement,
    /// Cylinder-cylinder friction `mu`.
    pub mu: f64,
    /// Cylinder-plane friction `mu'`.
    pub mu_plane: f64,
    /// End-contact friction `mu''` (both ends; the right end is a fixed wall).
    pub mu_wall: f64,
    /// How the push fluctuates about its mean.
    pub push_model: PushModel,
    /// Steps per snapshot.
    pub substeps: usize,
    /// The cylinder of the one-cylinder figures (1-based).
    pub cylinder: usize,
}

impl Setup {
    /// The mean push `N` (units of m g): `mu_b M_b / m` for a block, else as given.
    pub fn push(&self) -> f64 {
        match self.confinement {
            Confinement::Block { mass, friction } => friction * mass / self.scales.mass(),
            Confinement::Push { mean } => mean,
        }
    }

    /// Snapshots after the first: `duration / snapshot`, rounded.
    pub fn snapshots(&self) -> usize {
        (self.duration / self.snapshot).round() as usize
    }

    /// Rolling angular velocity `omega_p = v_p / R` (deg/s).
    pub fn omega_p(&self) -> f64 {
        self.scales.rad_per_second(1.0).to_degrees()
    }

    /// The push of a run: the model about the mean, over the whole duration.
    pub fn drive(&self) -> Result<Push, rollchain::ParamError> {
        let sc = &self.scales;
        Push::new(
            &self.push_model,
            self.push(),
            sc.reduced_time(1.0),
            sc.reduced_time(self.duration + self.snapshot),
        )
    }
}
