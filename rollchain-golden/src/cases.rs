//! The golden cases' runs: parameters, drive, stepper and number of steps of each case. Forces in
//! units of `m g`, time in reduced units `t' = t g / v_p`.

use crate::case::Case;
use rollchain::{
    Angles, Chain, Compression, Constant, Control, Ensemble, Float, Fluctuating, Implicit,
    Micromath, Oscillating, Params, Ramp, Regularized, Stepper, Tanh, WallFriction, Walls,
};
use rollchain::{CosineDrive, Friction, RandomDrive};

/// The chain type of every scene: wall friction by value (zero where a scene has none) and
/// angles kept.
pub type SceneChain<F, const L: usize, S, M> = Chain<F, L, S, WallFriction<F>, Angles<F, L>, M>;

/// What a host does with a scene's chain, fresh from its initial state, and the number of
/// steps the scene runs.
pub trait Visit {
    /// What the visit gives (a digest, an instruction count).
    type Out;
    /// Visit one scene.
    fn visit<F: Float, const L: usize, S: Compression<F>, M: Stepper<F, L>>(
        &mut self,
        chain: SceneChain<F, L, S, M>,
        steps: u64,
    ) -> Self::Out;
}

/// What a host does with an ensemble scene's [`Ensemble`], fresh from rest, and the number of
/// steps the scene runs. By reference: an ensemble of `f64` lanes is tens of kilobytes (each
/// lane's [`Params`] holds its recurrence tables), which a move would copy on a host's stack.
pub trait VisitEnsemble {
    /// What the visit gives (a digest, an instruction count).
    type Out;
    /// Visit one ensemble scene.
    fn visit_ensemble<F, const L: usize, const K: usize, S, W>(
        &mut self,
        ensemble: &mut Ensemble<F, L, K, S, W>,
        steps: u64,
    ) -> Self::Out
    where
        F: Float,
        S: Compression<F>,
        W: Walls<F>;
}

fn chain<F: Float, const L: usize, S: Compression<F>>(
    mu: f64,
    mu_plane: f64,
    mu_wall: f64,
    control: Control,
    drive: Result<S, rollchain::ParamError>,
    dt: f64,
) -> Option<SceneChain<F, L, S, rollchain::Sign>> {
    let p = Params::with_wall_friction(
        Friction {
            mu: F::from_f64(mu),
            mu_plane: F::from_f64(mu_plane),
        },
        F::from_f64(mu_wall),
    )
    .ok()?;
    Chain::new(p, control, drive.ok()?, F::from_f64(dt))
        .ok()
        .map(|c| c.with_angles())
}

fn cosine<F: Float>() -> Result<Oscillating<F>, rollchain::ParamError> {
    Oscillating::new(CosineDrive {
        mean: F::from_f64(1.58),
        amplitude: F::from_f64(0.2),
        angular_frequency: F::from_f64(0.2),
    })
}

/// Visit case `case` ([`crate::Kind::Chain`], see [`Case`]): `None` for the live case, the
/// ensembles, or parameters the kernel refuses.
pub fn scene<V: Visit>(case: Case, v: &mut V) -> Option<V::Out> {
    // one function per case, none inlined: a host's stack holds one scene's chain, not all
    match case {
        Case::Fig7F64Sign => fig7(v),
        Case::Fig8CosineF64Sign => cosine_sign::<f64, V>(v),
        Case::Fig8CosineF32Sign => cosine_sign::<f32, V>(v),
        Case::L16WallLeftF64Sign => wall_left(v),
        Case::Fig8CosineF64Implicit => cosine_implicit::<f64, V>(v),
        Case::Fig8CosineF32Implicit => cosine_implicit::<f32, V>(v),
        Case::Fig6F64RegularizedImplicitTanh => regularized_implicit(v),
        Case::Fig7RandomF64Sign => random_sign(v),
        Case::Fig7RandomLeftF32Implicit => random_left_implicit(v),
        Case::Fig6F32RegularizedExplicitRamp => regularized_explicit(v),
        Case::Fig8CosineF32SignMicromath => cosine_micromath(v),
        Case::LiveQueueF32Sign
        | Case::Ensemble4L16F64SignWallsLeft
        | Case::Ensemble8L32F32SignCosine => None,
    }
}

#[inline(never)]
fn fig7<V: Visit>(v: &mut V) -> Option<V::Out> {
    let c = chain::<f64, 4, _>(0.4, 0.3, 0.0, Control::Total, Constant::new(1.4), 0.01)?;
    Some(v.visit(c, 6000))
}

#[inline(never)]
fn cosine_sign<F: Float, V: Visit>(v: &mut V) -> Option<V::Out> {
    let c = chain::<F, 4, _>(0.4, 0.3, 0.0, Control::Total, cosine(), 0.015)?;
    Some(v.visit(c, 20_000))
}

#[inline(never)]
fn wall_left<V: Visit>(v: &mut V) -> Option<V::Out> {
    let c = chain::<f64, 16, _>(0.1, 0.2, 0.1, Control::Left, Constant::new(0.5), 0.01)?;
    Some(v.visit(c, 3000))
}

#[inline(never)]
fn cosine_implicit<F: Float, V: Visit>(v: &mut V) -> Option<V::Out> {
    let c = chain::<F, 4, _>(0.4, 0.3, 0.0, Control::Total, cosine(), 0.015)?;
    Some(v.visit(c.with_stepper(Implicit::<4>::default()), 20_000))
}

#[inline(never)]
fn regularized_implicit<V: Visit>(v: &mut V) -> Option<V::Out> {
    let c = chain::<f64, 2, _>(0.4, 0.3, 0.0, Control::Total, Constant::new(4.0), 0.01)?;
    let r = Regularized::<f64, Tanh>::implicit(1e-3).ok()?;
    Some(v.visit(c.with_stepper(r), 2000))
}

#[inline(never)]
fn random_sign<V: Visit>(v: &mut V) -> Option<V::Out> {
    let d = Fluctuating::new(RandomDrive {
        mean: 1.58,
        sigma: 0.05,
        correlation_time: 5.0,
        seed: 7,
    });
    let c = chain::<f64, 4, _>(0.4, 0.3, 0.0, Control::Total, d, 0.015)?;
    Some(v.visit(c, 20_000))
}

#[inline(never)]
fn random_left_implicit<V: Visit>(v: &mut V) -> Option<V::Out> {
    let d = Fluctuating::new(RandomDrive {
        mean: 0.79f32,
        sigma: 0.025,
        correlation_time: 5.0,
        seed: 7,
    });
    let c = chain::<f32, 4, _>(0.4, 0.3, 0.0, Control::Left, d, 0.015)?;
    Some(v.visit(c.with_stepper(Implicit::<4>::default()), 20_000))
}

#[inline(never)]
fn regularized_explicit<V: Visit>(v: &mut V) -> Option<V::Out> {
    // explicit stability: dt' < eps / (2 mu C + 2 mu C + mu') ~ 0.05 / 3.5
    let c = chain::<f32, 2, _>(0.4, 0.3, 0.0, Control::Total, Constant::new(4.0), 0.005)?;
    let r = Regularized::<f32, Ramp>::explicit(0.05).ok()?;
    Some(v.visit(c.with_stepper(r), 4000))
}

#[inline(never)]
fn cosine_micromath<V: Visit>(v: &mut V) -> Option<V::Out> {
    let d = cosine::<f32>().map(|d| d.with_trig::<Micromath>());
    let c = chain::<f32, 4, _>(0.4, 0.3, 0.0, Control::Total, d, 0.015)?;
    Some(v.visit(c, 20_000))
}

/// The inputs of an ensemble scene, lane by lane: what its [`Ensemble`] is built from, and what
/// `K` [`Chain`]s with the same inputs are built from (the native test of the digests).
pub struct Lanes<F: Float, S, W: Walls<F>, const K: usize> {
    /// Each lane's coefficients.
    pub params: [Params<F, W>; K],
    /// The control, shared.
    pub control: Control,
    /// Each lane's compression or left force `C(t')` (units of `m g`).
    pub schedules: [S; K],
    /// `dt'`, shared.
    pub dt: F,
    /// Steps the scene runs.
    pub steps: u64,
}

impl<F: Float, S: Compression<F>, W: Walls<F>, const K: usize> Lanes<F, S, W, K> {
    /// The ensemble of these lanes, at rest, and the steps the scene runs.
    pub fn ensemble<const L: usize>(self) -> Option<(Ensemble<F, L, K, S, W>, u64)> {
        let e = Ensemble::new(self.params, self.control, self.schedules, self.dt).ok()?;
        Some((e, self.steps))
    }
}

/// [`Case::Ensemble4L16F64SignWallsLeft`]: four lanes of L = 16 with wall friction and left control (f64): [`Case::L16WallLeftF64Sign`]'s chain
/// and three other coefficient sets `(mu, mu', mu'')` and left forces `N_0`.
pub fn walls_lanes() -> Option<Lanes<f64, Constant<f64>, WallFriction<f64>, 4>> {
    let lanes = [
        (0.1, 0.2, 0.1, 0.5),
        (0.15, 0.05, 0.0, 0.6),
        (0.05, 0.02, 0.2, 0.4),
        (0.2, 0.1, 0.05, 0.8),
    ];
    let p = |(mu, mup, muw, _): (f64, f64, f64, f64)| {
        Params::with_wall_friction(Friction { mu, mu_plane: mup }, muw).ok()
    };
    let params = [p(lanes[0])?, p(lanes[1])?, p(lanes[2])?, p(lanes[3])?];
    let c = |(.., n0): (f64, f64, f64, f64)| Constant::new(n0).ok();
    let schedules = [c(lanes[0])?, c(lanes[1])?, c(lanes[2])?, c(lanes[3])?];
    let (control, dt, steps) = (Control::Left, 0.01, 3000);
    Some(Lanes {
        params,
        control,
        schedules,
        dt,
        steps,
    })
}

/// The cylinders of [`Case::Ensemble8L32F32SignCosine`].
pub const COSINE_LANES_L: usize = 32;

/// [`Case::Ensemble8L32F32SignCosine`]: eight lanes of L = 32 (f32) with the bench scene's coefficients, each under its
/// own cosine drive `0.02 L + 0.5 + 0.01 k + 0.05 cos(0.2 t')` on the total (libm cos).
pub fn cosine_lanes() -> Option<Lanes<f32, Oscillating<f32>, rollchain::Frictionless, 8>> {
    let p = Params::new(Friction {
        mu: 0.05f32,
        mu_plane: 0.02,
    })
    .ok()?;
    let mut schedules = [Oscillating::new(CosineDrive {
        mean: 0.0f32,
        amplitude: 0.0,
        angular_frequency: 0.0,
    })
    .ok()?; 8];
    for (k, d) in schedules.iter_mut().enumerate() {
        let mean = 0.02 * COSINE_LANES_L as f64 + 0.5 + 0.01 * k as f64;
        *d = Oscillating::new(CosineDrive {
            mean: mean as f32,
            amplitude: 0.05,
            angular_frequency: 0.2,
        })
        .ok()?;
    }
    let (control, dt, steps) = (Control::Total, 0.01, 4000);
    Some(Lanes {
        params: [p; 8],
        control,
        schedules,
        dt,
        steps,
    })
}

/// Visit ensemble case `case` ([`crate::Kind::Ensemble`]: [`walls_lanes`], [`cosine_lanes`]):
/// `None` for any other case or parameters the kernel refuses.
pub fn ensemble_scene<V: VisitEnsemble>(case: Case, v: &mut V) -> Option<V::Out> {
    match case {
        Case::Ensemble4L16F64SignWallsLeft => ensemble_walls(v),
        Case::Ensemble8L32F32SignCosine => ensemble_cosine(v),
        _ => None,
    }
}

#[inline(never)]
fn ensemble_walls<V: VisitEnsemble>(v: &mut V) -> Option<V::Out> {
    let (mut e, steps) = walls_lanes()?.ensemble::<16>()?;
    Some(v.visit_ensemble(&mut e, steps))
}

#[inline(never)]
fn ensemble_cosine<V: VisitEnsemble>(v: &mut V) -> Option<V::Out> {
    let (mut e, steps) = cosine_lanes()?.ensemble::<COSINE_LANES_L>()?;
    Some(v.visit_ensemble(&mut e, steps))
}
