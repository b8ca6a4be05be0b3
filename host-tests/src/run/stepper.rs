//! The steppers a run can use: one list of their kinds ([`StepperKind::ALL`], the command
//! line's `--stepper`), each with its parameters ([`StepperChoice`]: the regularised laws'
//! function and velocity `eps`, units of `v_p`).

use rollchain::{Backward, Forward, Implicit, Ramp, Regularized, Sign, Stepper};

/// The regularisation function of the regularised steppers (`--law`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum LawChoice {
    /// `clamp(x, -1, 1)`.
    Ramp,
    /// `tanh(x)`.
    Tanh,
}

/// Which stepper a scene runs with.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "kebab-case", tag = "kind")]
pub enum StepperChoice {
    /// The paper's explicit sign ansatz.
    Sign,
    /// Stick-capturing implicit step.
    Implicit,
    /// Explicit regularised law.
    Regularized {
        /// The regularisation function.
        law: LawChoice,
        /// Regularisation velocity (units of `v_p`).
        epsilon: f64,
    },
    /// Implicit (backward Euler) regularised law.
    RegularizedImplicit {
        /// The regularisation function.
        law: LawChoice,
        /// Regularisation velocity (units of `v_p`).
        epsilon: f64,
    },
}

/// A stepper by kind, without its parameters: the one list of the four steppers, which the
/// CLI's `--stepper`, the precision report and [`StepperChoice`] enumerate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum StepperKind {
    /// The paper's explicit sign ansatz.
    Sign,
    /// Stick-capturing implicit step.
    Implicit,
    /// Explicit regularised law.
    Regularized,
    /// Implicit (backward Euler) regularised law.
    RegularizedImplicit,
}

impl StepperKind {
    /// Every kind, in the order of the reports.
    pub const ALL: [StepperKind; 4] = [
        StepperKind::Sign,
        StepperKind::Implicit,
        StepperKind::Regularized,
        StepperKind::RegularizedImplicit,
    ];

    /// The CLI name: `sign`, `implicit`, `regularized`, `regularized-implicit`.
    pub fn name(self) -> &'static str {
        match self {
            StepperKind::Sign => <Sign as Stepper<f64, 1>>::NAME,
            StepperKind::Implicit => <Implicit<1> as Stepper<f64, 1>>::NAME,
            StepperKind::Regularized => <Regularized<f64, Ramp, Forward> as Stepper<f64, 1>>::NAME,
            StepperKind::RegularizedImplicit => {
                <Regularized<f64, Ramp, Backward> as Stepper<f64, 1>>::NAME
            }
        }
    }

    /// Whether the stepper takes a law and `eps`.
    pub fn regularized(self) -> bool {
        matches!(
            self,
            StepperKind::Regularized | StepperKind::RegularizedImplicit
        )
    }

    /// The stepper of this kind (a regularised one with `law` and `epsilon`, units of `v_p`).
    pub fn with(self, law: LawChoice, epsilon: f64) -> StepperChoice {
        match self {
            StepperKind::Sign => StepperChoice::Sign,
            StepperKind::Implicit => StepperChoice::Implicit,
            StepperKind::Regularized => StepperChoice::Regularized { law, epsilon },
            StepperKind::RegularizedImplicit => StepperChoice::RegularizedImplicit { law, epsilon },
        }
    }
}

impl StepperChoice {
    /// Its kind.
    pub fn kind(&self) -> StepperKind {
        match self {
            StepperChoice::Sign => StepperKind::Sign,
            StepperChoice::Implicit => StepperKind::Implicit,
            StepperChoice::Regularized { .. } => StepperKind::Regularized,
            StepperChoice::RegularizedImplicit { .. } => StepperKind::RegularizedImplicit,
        }
    }

    /// The CLI name: `sign`, `implicit`, `regularized`, `regularized-implicit`.
    pub fn name(&self) -> &'static str {
        self.kind().name()
    }
}
