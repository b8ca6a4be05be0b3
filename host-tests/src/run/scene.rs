//! One run's parameters, in reduced units (forces of `m g`, time of `v_p / g`, `omega'` of
//! `v_p / R`): the chain, its coefficients, its control and drive, the time step and the
//! stepper; and their one-line descriptions in figure titles.

use super::drive::Drive;
use super::stepper::StepperChoice;
use rollchain::{Control, Friction};

/// Everything that defines a run, in reduced units.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Number of cylinders `L`, 1..=256.
    pub cylinders: usize,
    /// Cylinder-cylinder friction `mu`.
    pub mu: f64,
    /// Cylinder-plane friction `mu'`.
    pub mu_plane: f64,
    /// Cylinder-wall friction `mu''`.
    pub mu_wall: f64,
    /// Which force the compression imposes.
    pub control: Control,
    /// The compression drive `C(t')` of the controlled force.
    pub drive: Drive,
    /// Reduced time step.
    pub dt: f64,
    /// Number of steps.
    pub steps: u64,
    /// Initial reduced angular velocities (empty: at rest).
    pub omega0: Vec<f64>,
    /// The stepper.
    pub stepper: StepperChoice,
}

impl Scene {
    /// A scene of `cylinders` with frictionless walls and total control, from rest, under
    /// `drive`, `steps` steps of `dt`, with the sign stepper.
    pub fn new(
        cylinders: usize,
        friction: Friction<f64>,
        drive: Drive,
        dt: f64,
        steps: u64,
    ) -> Self {
        Self {
            cylinders,
            mu: friction.mu,
            mu_plane: friction.mu_plane,
            mu_wall: 0.0,
            control: Control::Total,
            drive,
            dt,
            steps,
            omega0: Vec::new(),
            stepper: StepperChoice::Sign,
        }
    }
    /// The same scene with another stepper.
    pub fn with_stepper(mut self, stepper: StepperChoice) -> Self {
        self.stepper = stepper;
        self
    }
    /// The friction coefficients, for the oracle.
    pub fn coefficients(&self) -> crate::reference::oracle::Coefficients {
        crate::reference::oracle::Coefficients {
            mu: self.mu,
            mu_plane: self.mu_plane,
            mu_wall: self.mu_wall,
        }
    }

    /// The physical parameters in one line, as figure titles give them:
    /// `L = 4, μ = 0.4, μ′ = 0.3, μ″ = 0, N_0 + N_L = 1.58 + 0.2 cos(0.02 t′)` (forces in
    /// units of m g; `_X` is a subscript in [`crate::plot`]).
    pub fn parameters(&self) -> String {
        let force = self.controlled_force();
        let drive = self.drive.describe();
        format!(
            "L = {}, μ = {}, μ′ = {}, μ″ = {}, {force} = {drive}",
            self.cylinders, self.mu, self.mu_plane, self.mu_wall
        )
    }

    /// The force the compression sets: `N_0 + N_L` or `N_0`.
    pub fn controlled_force(&self) -> &'static str {
        match self.control {
            Control::Total => "N_0 + N_L",
            Control::Left => "N_0",
        }
    }

    /// The numerics in one line: stepper, time step and start (`sign stepper, Δt′ = 0.01,
    /// from rest`).
    pub fn numerics(&self) -> String {
        let start = if self.omega0.iter().all(|&w| w == 0.0) {
            "from rest".to_string()
        } else {
            let w: Vec<String> = self.omega0.iter().map(|w| format!("{w}")).collect();
            match w.as_slice() {
                [one] => format!("from ω′ = {one}"),
                _ => format!("from ω′ = ({})", w.join(", ")),
            }
        };
        let stepper = match self.stepper {
            StepperChoice::Regularized { epsilon, .. }
            | StepperChoice::RegularizedImplicit { epsilon, .. } => {
                format!("{} stepper (ε = {epsilon})", self.stepper.name())
            }
            _ => format!("{} stepper", self.stepper.name()),
        };
        format!("{stepper}, Δt′ = {}, {start}", self.dt)
    }

    /// Whether the compression is constant (no cosine, no fluctuation).
    pub fn constant_compression(&self) -> bool {
        self.drive.is_constant()
    }

    /// The drive as `--json` reports it: `kind` (`constant`, `cosine`, `random`), `mean`,
    /// and the kind's parameters.
    pub fn drive_json(&self) -> serde_json::Value {
        serde_json::to_value(self.drive).unwrap_or_default()
    }
}
