//! Run-time sized access to the const-generic kernel: every chain of `n = 1..=256` cylinders
//! in the storage of one capacity, 256 (a run-time length, [`rollchain::Runtime`]: its steps
//! are sized by `n`), one monomorphisation per stepper (f64, wall friction by value, angles
//! kept), behind a trait object.

use rollchain::{
    Angles, Backward, Chain, Compression, Constant, Control, Fluctuating, Forces, Forward,
    Implicit, Oscillating, Params, Ramp, Regularized, Runtime, Sign, StepError, Stepper, Tanh,
    WallFriction,
};

/// Largest chain length the host programs accept.
pub const MAX_CYLINDERS: usize = 256;

/// The capacity that every chain of the host programs is stored in.
const CAPACITY: usize = MAX_CYLINDERS;

/// A compression drive chosen at run time: constant, `mean + A cos(w t')`, or fluctuating.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Drive {
    /// `C(t') = C`.
    Constant(Constant<f64>),
    /// `C(t') = mean + A cos(w t')`.
    Oscillating(Oscillating<f64>),
    /// A stationary random compression ([`Fluctuating`]).
    Fluctuating(Fluctuating<f64>),
}

/// The fluctuation of a scene's compression about its mean ([`Fluctuating`]).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Noise {
    /// Standard deviation `sigma` (m g).
    pub sigma: f64,
    /// Correlation time `T = integral_0^inf rho` (reduced time).
    pub correlation_time: f64,
    /// Seed of the drive.
    pub seed: u64,
}

impl Compression<f64> for Drive {
    #[inline]
    fn at(&self, t: f64) -> f64 {
        match self {
            Drive::Constant(c) => c.at(t),
            Drive::Oscillating(o) => o.at(t),
            Drive::Fluctuating(r) => r.at(t),
        }
    }
    #[inline]
    fn mean_over(&self, t0: f64, t1: f64) -> f64 {
        match self {
            Drive::Constant(c) => c.mean_over(t0, t1),
            Drive::Oscillating(o) => o.mean_over(t0, t1),
            Drive::Fluctuating(r) => r.mean_over(t0, t1),
        }
    }
    #[inline]
    fn linear_until(&self, t: f64) -> Option<f64> {
        match self {
            Drive::Constant(c) => c.linear_until(t),
            Drive::Oscillating(o) => o.linear_until(t),
            Drive::Fluctuating(r) => r.linear_until(t),
        }
    }
}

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
    /// Mean compression `C` (m g).
    pub compression: f64,
    /// Drive amplitude `A` (m g).
    pub amplitude: f64,
    /// Drive angular frequency `w = 2 pi nu` (g / v_p).
    pub angular_frequency: f64,
    /// A random fluctuation of the compression about its mean (instead of the cosine).
    pub noise: Option<Noise>,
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
    /// A scene with frictionless walls, total control, constant compression, from rest.
    pub fn new(
        cylinders: usize,
        mu: f64,
        mu_plane: f64,
        compression: f64,
        dt: f64,
        steps: u64,
    ) -> Self {
        Self {
            cylinders,
            mu,
            mu_plane,
            mu_wall: 0.0,
            control: Control::Total,
            compression,
            amplitude: 0.0,
            angular_frequency: 0.0,
            noise: None,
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
        let drive = if let Some(n) = self.noise {
            format!(
                "{} ± {} random, T′ = {}",
                self.compression, n.sigma, n.correlation_time
            )
        } else if self.amplitude == 0.0 {
            format!("{}", self.compression)
        } else {
            format!(
                "{} + {} cos({} t′)",
                self.compression, self.amplitude, self.angular_frequency
            )
        };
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
        self.amplitude == 0.0 && self.noise.is_none()
    }

    /// The drive as `--json` reports it: `kind` (`constant`, `cosine`, `random`), `mean`,
    /// and the kind's parameters.
    pub fn drive_json(&self) -> serde_json::Value {
        match self.noise {
            Some(n) => serde_json::json!({
                "kind": "random",
                "mean": self.compression,
                "sigma": n.sigma,
                "correlation_time": n.correlation_time,
                "seed": n.seed,
            }),
            None if self.amplitude == 0.0 => {
                serde_json::json!({ "kind": "constant", "mean": self.compression })
            }
            None => serde_json::json!({
                "kind": "cosine",
                "mean": self.compression,
                "amplitude": self.amplitude,
                "angular_frequency": self.angular_frequency,
            }),
        }
    }

    /// The compression drive of this scene.
    pub fn drive(&self) -> Result<Drive, rollchain::ParamError> {
        if let Some(n) = self.noise {
            let r = Fluctuating::new(self.compression, n.sigma, n.correlation_time, n.seed)?;
            Ok(Drive::Fluctuating(r))
        } else if self.amplitude == 0.0 {
            Ok(Drive::Constant(Constant::new(self.compression)?))
        } else {
            Ok(Drive::Oscillating(Oscillating::new(
                self.compression,
                self.amplitude,
                self.angular_frequency,
            )?))
        }
    }
}

/// Forces of one solve with run-time length (index `k` of `normal`/`tangential` is contact
/// `k = 0..=L`; index `i - 1` of the others is cylinder `i`).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct DynForces {
    /// `C(t')`.
    pub compression: f64,
    /// `N_0..N_L`.
    pub normal: Vec<f64>,
    /// `T_0..T_L`.
    pub tangential: Vec<f64>,
    /// `R_1..R_L`.
    pub reaction: Vec<f64>,
    /// `S_1..S_L`.
    pub plane: Vec<f64>,
    /// `d omega'_i / d t'`.
    pub accel: Vec<f64>,
}

impl DynForces {
    /// The first `n` cylinders' entries of `f`.
    fn fill<const L: usize>(&mut self, f: &Forces<f64, L>, n: usize) {
        let n = n.min(L);
        self.compression = f.compression;
        self.normal.clear();
        self.normal.push(f.n_left);
        self.normal.extend_from_slice(&f.normal[..n]);
        self.tangential.clear();
        self.tangential.push(f.t_left);
        self.tangential.extend_from_slice(&f.tangential[..n]);
        self.reaction.clear();
        self.reaction.extend_from_slice(&f.reaction[..n]);
        self.plane.clear();
        self.plane.extend_from_slice(&f.plane[..n]);
        self.accel.clear();
        self.accel.extend_from_slice(&f.accel[..n]);
    }
}

/// A chain of run-time length.
pub trait DynChain {
    /// One step; with `forces`, also the forces of the solve at the start of the step.
    fn step(&mut self, forces: Option<&mut DynForces>) -> Result<(), StepError>;
    /// Current forces without stepping.
    fn forces(&self) -> Result<DynForces, StepError>;
    /// `omega'_1..omega'_L`.
    fn omega(&self) -> &[f64];
    /// `theta'_1..theta'_L`.
    fn theta(&self) -> Vec<f64>;
    /// `t'`.
    fn time(&self) -> f64;
}

type HostChain<M> =
    Chain<f64, CAPACITY, Drive, WallFriction<f64>, Angles<f64, CAPACITY>, M, Runtime>;

/// A chain of the host programs, with the record its observed steps write (its first `n`
/// entries; kept, so that a step clears nothing of the capacity).
struct Host<M: Stepper<f64, CAPACITY>> {
    chain: HostChain<M>,
    forces: Forces<f64, CAPACITY>,
}

impl<M: Stepper<f64, CAPACITY>> DynChain for Host<M> {
    fn step(&mut self, forces: Option<&mut DynForces>) -> Result<(), StepError> {
        match forces {
            None => self.chain.step(),
            Some(out) => {
                self.chain.step_observed(&mut self.forces)?;
                out.fill(&self.forces, self.chain.cylinders());
                Ok(())
            }
        }
    }
    fn forces(&self) -> Result<DynForces, StepError> {
        let f = self.chain.forces()?;
        let mut out = DynForces::default();
        out.fill(&f, self.chain.cylinders());
        Ok(out)
    }
    fn omega(&self) -> &[f64] {
        &self.chain.omega()[..self.chain.cylinders()]
    }
    fn theta(&self) -> Vec<f64> {
        self.chain.angles()[..self.chain.cylinders()].to_vec()
    }
    fn time(&self) -> f64 {
        self.chain.time()
    }
}

/// Why a scene could not be built.
#[derive(Debug, Clone, PartialEq)]
pub enum BuildError {
    /// A cylinder count `L` outside 1..=256 (as given, so a negative count is named too).
    Cylinders(i64),
    /// `omega0` has the wrong length.
    Omega0Length {
        /// Given length.
        given: usize,
        /// Expected `L`.
        expected: usize,
    },
    /// A kernel parameter was rejected.
    Param(rollchain::ParamError),
}

impl core::fmt::Display for BuildError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            BuildError::Cylinders(l) => {
                write!(f, "cylinder count {l} is out of range 1..={MAX_CYLINDERS}")
            }
            BuildError::Omega0Length { given, expected } => {
                write!(
                    f,
                    "the initial omega' has {given} values, expected {expected} (one per cylinder)"
                )
            }
            BuildError::Param(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for BuildError {}

/// A cylinder count within `1..=MAX_CYLINDERS`, or [`BuildError::Cylinders`].
pub fn cylinder_count(l: i64) -> Result<usize, BuildError> {
    match usize::try_from(l) {
        Ok(n) if (1..=MAX_CYLINDERS).contains(&n) => Ok(n),
        _ => Err(BuildError::Cylinders(l)),
    }
}

impl From<rollchain::ParamError> for BuildError {
    fn from(e: rollchain::ParamError) -> Self {
        BuildError::Param(e)
    }
}

/// The chain of `scene` with the stepper `stepper`, in the storage of [`CAPACITY`].
fn build_with<M: Stepper<f64, CAPACITY> + 'static>(
    scene: &Scene,
    stepper: M,
) -> Result<Box<dyn DynChain>, BuildError> {
    let n = cylinder_count(i64::try_from(scene.cylinders).unwrap_or(i64::MAX))?;
    let params = Params::with_wall_friction(scene.mu, scene.mu_plane, scene.mu_wall)?;
    let mut chain = Chain::<f64, CAPACITY, Drive, WallFriction<f64>>::new(
        params,
        scene.control,
        scene.drive()?,
        scene.dt,
    )?
    .with_length(n)?
    .with_stepper(stepper)
    .with_angles();
    if !scene.omega0.is_empty() {
        if scene.omega0.len() != n {
            return Err(BuildError::Omega0Length {
                given: scene.omega0.len(),
                expected: n,
            });
        }
        let mut w = [0.0; CAPACITY];
        w[..n].copy_from_slice(&scene.omega0);
        chain.set_omega(w)?;
    }
    Ok(Box::new(Host {
        chain,
        forces: Forces::default(),
    }))
}

/// Builds the chain of a scene.
pub fn build(scene: &Scene) -> Result<Box<dyn DynChain>, BuildError> {
    let n = cylinder_count(i64::try_from(scene.cylinders).unwrap_or(i64::MAX))?;
    match scene.stepper {
        StepperChoice::Sign => build_with(scene, Sign),
        // the default budget of a chain of n, 8 + 4 n solves (`Implicit::<n>::default()`)
        StepperChoice::Implicit => build_with(scene, Implicit::new(8 + 4 * n as u16)),
        StepperChoice::Regularized { law, epsilon } => match law {
            LawChoice::Ramp => {
                build_with(scene, Regularized::<f64, Ramp, Forward>::explicit(epsilon)?)
            }
            LawChoice::Tanh => {
                build_with(scene, Regularized::<f64, Tanh, Forward>::explicit(epsilon)?)
            }
        },
        StepperChoice::RegularizedImplicit { law, epsilon } => match law {
            LawChoice::Ramp => build_with(scene, Regularized::<f64, Ramp>::implicit(epsilon)?),
            LawChoice::Tanh => build_with(scene, Regularized::<f64, Tanh>::implicit(epsilon)?),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The one list of steppers: clap's `--stepper` values, the names, the JSON `kind`, the
    /// kinds of the choices and the precision report's steppers are `StepperKind::ALL`, in
    /// order, and every kind builds a chain.
    #[test]
    fn every_consumer_covers_every_stepper() {
        use clap::ValueEnum;
        assert_eq!(StepperKind::value_variants(), &StepperKind::ALL);
        for k in StepperKind::ALL {
            let choice = k.with(LawChoice::Tanh, 0.5);
            assert_eq!(k.to_possible_value().unwrap().get_name(), k.name());
            assert_eq!(choice.kind(), k);
            assert_eq!(serde_json::to_value(choice).unwrap()["kind"], k.name());
            let scene = Scene::new(2, 0.4, 0.3, 4.0, 0.01, 1).with_stepper(choice);
            assert!(build(&scene).is_ok(), "{}", k.name());
        }
        let report: Vec<StepperKind> = crate::studies::precision::steppers(1e-3)
            .iter()
            .map(|s| s.kind())
            .collect();
        assert_eq!(report, StepperKind::ALL);
    }
}
