//! Run-time sized access to the const-generic kernel: every chain of `n = 1..=256` cylinders
//! in the storage of one capacity, 256 (a run-time length, [`rollchain::Runtime`]: its steps
//! are sized by `n`), one monomorphisation per stepper (f64, wall friction by value, angles
//! kept, the drive as the kernel's run-time [`Schedule`]), behind a trait object.

use super::scene::Scene;
use super::stepper::{LawChoice, StepperChoice};
use rollchain::Friction;
use rollchain::{
    Angles, Chain, Forces, Forward, Implicit, Params, Ramp, Regularized, Runtime, Schedule, Sign,
    StepError, Stepper, Tanh, WallFriction,
};

/// Largest chain length the host programs accept.
pub const MAX_CYLINDERS: usize = 256;

/// The capacity that every chain of the host programs is stored in.
const CAPACITY: usize = MAX_CYLINDERS;

/// Forces of one solve with run-time length (index `k` of `normal`/`tangential` is contact
/// `k = 0..=L`; index `i - 1` of the others is cylinder `i`).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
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

/// A chain of run-time length; `Send`, so that a binding can step it with its lock released.
pub trait DynChain: Send {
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
    Chain<f64, CAPACITY, Schedule<f64>, WallFriction<f64>, Angles<f64, CAPACITY>, M, Runtime>;

/// A chain of the host programs, with the record its observed steps write (its first `n`
/// entries; kept, so that a step clears nothing of the capacity).
struct Host<M: Stepper<f64, CAPACITY>> {
    chain: HostChain<M>,
    forces: Forces<f64, CAPACITY>,
}

impl<M: Stepper<f64, CAPACITY> + Send> DynChain for Host<M>
where
    M::Work: Send,
{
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
#[non_exhaustive]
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
fn build_with<M>(scene: &Scene, stepper: M) -> Result<Box<dyn DynChain>, BuildError>
where
    M: Stepper<f64, CAPACITY> + Send + 'static,
    M::Work: Send,
{
    let n = cylinder_count(i64::try_from(scene.cylinders).unwrap_or(i64::MAX))?;
    let params = Params::with_wall_friction(
        Friction {
            mu: scene.mu,
            mu_plane: scene.mu_plane,
        },
        scene.mu_wall,
    )?;
    let mut chain = Chain::<f64, CAPACITY, Schedule<f64>, WallFriction<f64>>::new(
        params,
        scene.control,
        scene.drive.schedule()?,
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
