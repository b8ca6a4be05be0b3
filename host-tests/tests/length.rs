//! A chain of `n` cylinders in the storage of `L` (`Runtime` length) against the chain of
//! length `n` (`Chain<F, n>`): bit for bit, step by step. The tolerance is zero: both run the
//! same operations in the same order on the first `n` slots (the slots past `n` stay zero),
//! so any difference is a step that read a slot past `n`, or the capacity `L` where it should
//! have read `n` (a bound, the right wall's index, the middle of the two-ended solve).

use proptest::prelude::*;
use rollchain::{
    Angles, Chain, Compression, Constant, Control, Float, Forces, Implicit, Oscillating, Params,
    PiecewiseLinear, Regularized, Runtime, Sign, StepError, Stepper, Tanh, WallFriction, Walls,
};
use rollchain::{CosineDrive, Friction};

mod common;

/// The capacity of the run-time chains.
const CAP: usize = 8;

type Fixed<F, const N: usize, S, W, M> = Chain<F, N, S, W, Angles<F, N>, M>;
type Held<F, S, W, M> = Chain<F, CAP, S, W, Angles<F, CAP>, M, Runtime>;

/// Every state of a step: the result, then (on success) `omega'`, the angles and the forces.
fn same_step<F: Float, const N: usize>(
    (ra, rb): (Result<(), StepError>, Result<(), StepError>),
    (fa, fb): (&Forces<F, N>, &Forces<F, CAP>),
    (wa, wb): (&[F; N], &[F; CAP]),
    (ta, tb): ([F; N], [F; CAP]),
) -> Result<bool, TestCaseError> {
    prop_assert_eq!(ra, rb);
    if ra.is_err() {
        return Ok(false);
    }
    let bits = |v: &[F]| v.iter().map(|x| x.to_f64().to_bits()).collect::<Vec<_>>();
    prop_assert_eq!(bits(wa), bits(&wb[..N]), "omega'");
    prop_assert!(
        wb[N..].iter().all(|w| *w == F::ZERO),
        "omega' past n: {:?}",
        &wb[N..]
    );
    prop_assert_eq!(bits(&ta), bits(&tb[..N]), "theta'");
    let ends = |f: (F, F, F)| bits(&[f.0, f.1, f.2]);
    prop_assert_eq!(
        ends((fa.compression, fa.n_left, fa.t_left)),
        ends((fb.compression, fb.n_left, fb.t_left))
    );
    for (x, y) in [
        (&fa.normal[..], &fb.normal[..N]),
        (&fa.tangential, &fb.tangential[..N]),
        (&fa.reaction, &fb.reaction[..N]),
        (&fa.plane, &fb.plane[..N]),
        (&fa.accel, &fb.accel[..N]),
    ] {
        prop_assert_eq!(bits(x), bits(y), "forces");
    }
    Ok(true)
}

/// Steps both chains `steps` times (or to the first error, which must be the same).
fn pair<F: Float, const N: usize, S, W, M1, M2>(
    mut a: Fixed<F, N, S, W, M1>,
    mut b: Held<F, S, W, M2>,
    steps: u64,
) -> Result<(), TestCaseError>
where
    S: Compression<F>,
    W: Walls<F>,
    M1: Stepper<F, N>,
    M2: Stepper<F, CAP>,
{
    prop_assert_eq!(b.cylinders(), N);
    let (mut fa, mut fb) = (Forces::default(), Forces::default());
    for _ in 0..steps {
        let results = (a.step_observed(&mut fa), b.step_observed(&mut fb));
        let states = (a.omega(), b.omega());
        if !same_step(results, (&fa, &fb), states, (a.angles(), b.angles()))? {
            break;
        }
    }
    prop_assert_eq!(a.steps(), b.steps());
    prop_assert_eq!(a.time().to_f64().to_bits(), b.time().to_f64().to_bits());
    Ok(())
}

/// The stepper of both chains.
#[derive(Clone, Copy, Debug)]
enum Which {
    Sign,
    Implicit,
    Regularized,
    RegularizedImplicit,
}

/// One scene: coefficients, control, time step, initial spins.
#[derive(Clone, Debug)]
struct Setup<F: Float, W: Walls<F>> {
    params: Params<F, W>,
    control: Control,
    dt: F,
    omega0: [F; CAP],
    steps: u64,
}

fn run<F: Float, const N: usize, S: Compression<F> + Clone, W: Walls<F>>(
    which: Which,
    s: &Setup<F, W>,
    schedule: S,
) -> Result<(), TestCaseError> {
    let mut w = [F::ZERO; N];
    w.copy_from_slice(&s.omega0[..N]);
    let mut held = s.omega0;
    held[N..].fill(F::ZERO);
    let a = Chain::<F, N, S, W>::new(s.params, s.control, schedule.clone(), s.dt)
        .and_then(|c| c.with_omega(w))
        .map(|c| c.with_angles());
    let b = Chain::<F, CAP, S, W>::new(s.params, s.control, schedule, s.dt)
        .and_then(|c| c.with_length(N))
        .and_then(|c| c.with_omega(held))
        .map(|c| c.with_angles());
    let (a, b) = (a.expect("valid scene"), b.expect("valid scene"));
    let eps = F::from_f64(0.05);
    match which {
        Which::Sign => pair(a.with_stepper(Sign), b.with_stepper(Sign), s.steps),
        // the default budget of length N, 8 + 4 N, for both
        Which::Implicit => pair(
            a.with_stepper(Implicit::<N>::default()),
            b.with_stepper(Implicit::<CAP>::new(8 + 4 * N as u16)),
            s.steps,
        ),
        Which::Regularized => {
            let m = Regularized::<F, Tanh>::explicit(eps).expect("eps > 0");
            pair(a.with_stepper(m), b.with_stepper(m), s.steps)
        }
        Which::RegularizedImplicit => {
            let m = Regularized::<F>::implicit(eps).expect("eps > 0");
            pair(a.with_stepper(m), b.with_stepper(m), s.steps)
        }
    }
}

/// [`run`] at the length `n` (a const generic, so one arm per length).
fn at_length<F: Float, S: Compression<F> + Clone, W: Walls<F>>(
    n: usize,
    which: Which,
    s: &Setup<F, W>,
    schedule: S,
) -> Result<(), TestCaseError> {
    match n {
        1 => run::<F, 1, S, W>(which, s, schedule),
        2 => run::<F, 2, S, W>(which, s, schedule),
        3 => run::<F, 3, S, W>(which, s, schedule),
        4 => run::<F, 4, S, W>(which, s, schedule),
        5 => run::<F, 5, S, W>(which, s, schedule),
        6 => run::<F, 6, S, W>(which, s, schedule),
        7 => run::<F, 7, S, W>(which, s, schedule),
        _ => run::<F, CAP, S, W>(which, s, schedule),
    }
}

/// The drive: constant, the cosine, or piecewise linear (the implicit stepper's exact ramps).
fn with_drive<F: Float, W: Walls<F>>(
    n: usize,
    which: Which,
    s: &Setup<F, W>,
    drive: u8,
    c: f64,
) -> Result<(), TestCaseError> {
    let f = F::from_f64;
    match drive {
        0 => at_length(n, which, s, Constant::new(f(c)).expect("finite")),
        1 => at_length(
            n,
            which,
            s,
            Oscillating::new(CosineDrive {
                mean: f(c),
                amplitude: f(0.3 * c),
                angular_frequency: f(0.7),
            })
            .expect("ok"),
        ),
        _ => {
            let times = [f(0.0), f(3.0), f(7.0), f(12.0)];
            let values = [f(c), f(1.6 * c), f(0.7 * c), f(c)];
            let ramp = PiecewiseLinear::new(times, values).expect("increasing");
            at_length(n, which, s, ramp)
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn scene<F: Float>(
    n: usize,
    which: Which,
    (mu, mu_plane, mu_wall): (f64, f64, f64),
    left: bool,
    drive: u8,
    extra: f64,
    dt: f64,
    spin: &[f64],
) -> Result<(), TestCaseError> {
    let f = F::from_f64;
    let mut omega0 = [F::ZERO; CAP];
    for (w, s) in omega0.iter_mut().zip(spin) {
        *w = f(*s);
    }
    let (control, c) = if left {
        (Control::Left, extra)
    } else {
        (Control::Total, n as f64 * mu_plane + extra)
    };
    let at = (n, which, drive);
    if mu_wall == 0.0 {
        let params = Params::new(Friction {
            mu: f(mu),
            mu_plane: f(mu_plane),
        })
        .expect("valid");
        with_walls(params, (control, c), dt, omega0, at)
    } else {
        let walls = WallFriction::new(f(mu_wall)).expect("valid");
        let params = Params::with_walls(
            Friction {
                mu: f(mu),
                mu_plane: f(mu_plane),
            },
            walls,
        )
        .expect("valid");
        with_walls(params, (control, c), dt, omega0, at)
    }
}

/// [`with_drive`] for 20 time units of the scene with the walls `W`.
fn with_walls<F: Float, W: Walls<F>>(
    params: Params<F, W>,
    (control, c): (Control, f64),
    dt: f64,
    omega0: [F; CAP],
    (n, which, drive): (usize, Which, u8),
) -> Result<(), TestCaseError> {
    let steps = (20.0 / dt) as u64;
    let s = Setup {
        params,
        control,
        dt: F::from_f64(dt),
        omega0,
        steps,
    };
    with_drive(n, which, &s, drive, c)
}

proptest! {
    #![proptest_config(common::config(192))]

    /// Random scenes (every stepper, f64 and f32, wall friction, both controls, three drives,
    /// spins or rest): the run-time chain of `n` in the storage of 8 computes the bits of
    /// `Chain<F, n>` at every step, its forces included, and fails where it fails.
    #[test]
    fn a_runtime_length_steps_like_the_fixed_one(
        n in 1usize..=CAP,
        which in prop::sample::select(vec![
            Which::Sign, Which::Implicit, Which::Regularized, Which::RegularizedImplicit,
        ]),
        mu in 0.0f64..0.6,
        mu_plane in 0.05f64..0.45,
        mu_wall in prop::sample::select(vec![0.0, 0.0, 0.2, 0.4]),
        left in any::<bool>(),
        drive in 0u8..3,
        extra in 0.1f64..2.0,
        dt in prop::sample::select(vec![0.1, 0.02]),
        spin in prop_oneof![
            Just(vec![0.0; CAP]),
            prop::collection::vec(-1.5f64..1.5, CAP),
        ],
        single in any::<bool>(),
    ) {
        let coefficients = (mu, mu_plane, mu_wall);
        if single {
            scene::<f32>(n, which, coefficients, left, drive, extra, dt, &spin)?;
        } else {
            scene::<f64>(n, which, coefficients, left, drive, extra, dt, &spin)?;
        }
    }
}

/// Out of the capacity: a typed error that names the parameter and the value.
#[test]
fn lengths_outside_the_capacity_are_refused() {
    let p = Params::new(Friction {
        mu: 0.4,
        mu_plane: 0.3,
    })
    .expect("valid");
    let make = || Chain::<f64, 4>::new(p, Control::Total, Constant::new(2.0).unwrap(), 0.01);
    for n in [0, 5, usize::MAX] {
        let e = make().unwrap().with_length(n).unwrap_err();
        assert_eq!((e.name, e.value), ("cylinders", n as f64));
    }
    for n in [0, 5] {
        let e = make().unwrap().with_length(n).unwrap_err();
        assert_eq!(
            e.to_string(),
            format!(
                "parameter `cylinders` = {} must be between 1 and the capacity 4",
                n as f64
            )
        );
    }
    let mut c = make().unwrap().with_length(2).unwrap();
    let e = c.set_omega([1.0, 0.5, 0.25, 0.0]).unwrap_err();
    assert_eq!((e.name, e.index, e.value), ("omega", Some(3), 0.25));
    assert_eq!(
        c.omega(),
        &[0.0; 4],
        "a refused omega' leaves the chain unchanged"
    );
}

proptest! {
    #![proptest_config(common::config(400))]

    /// The implicit stepper from rest with wall friction (the scenes of
    /// `steppers::implicit_finds_the_states_of_random_scenes_from_rest`, where the state
    /// iteration cycles in a few cases and the complete search takes over): the same bits.
    #[test]
    fn a_runtime_length_searches_like_the_fixed_one(
        n in 2usize..=7,
        mu in 0.0f64..0.6,
        mu_plane in 0.05f64..0.45,
        mu_wall in 0.0f64..0.45,
        extra in 0.1f64..3.0,
        left in any::<bool>(),
    ) {
        let rest = [0.0; CAP];
        scene::<f64>(n, Which::Implicit, (mu, mu_plane, mu_wall), left, 0, extra, 0.1, &rest)?;
    }
}
