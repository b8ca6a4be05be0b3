//! `Ensemble<F, L, K>` against `K` chains (`Chain<F, L>`, sign stepper) with each lane's
//! inputs: bit for bit, step by step, with zero tolerance. Both run the same element functions
//! in the same order, so any difference is a lane that read another lane's coefficients,
//! schedule or state, or a pass that ran the cylinders in another order. A failing step must
//! name the first failing lane with its chain's error and leave every lane where it was.

use proptest::prelude::*;
use rollchain::{
    Chain, Control, Ensemble, Float, Oscillating, Params, StepError, WallFriction, Walls,
};
use rollchain::{CosineDrive, Friction};

/// Lanes per ensemble in the test.
const K: usize = 4;

/// One lane's inputs: coefficients, mean compression (above `1.1 L mu'`) and its relative
/// swing, initial spins.
#[derive(Clone, Debug)]
struct Lane {
    mu: f64,
    mu_plane: f64,
    mu_wall: f64,
    mean: f64,
    swing: f64,
    spin: Vec<f64>,
}

fn lane_strategy() -> impl Strategy<Value = Lane> {
    (
        0.0..0.25f64,
        0.0..0.12f64,
        0.0..0.4f64,
        0.2..1.2f64,
        0.0..0.3f64,
        prop::collection::vec(-0.5..1.5f64, 16),
    )
        .prop_map(|(mu, mu_plane, mu_wall, mean, swing, spin)| Lane {
            mu,
            mu_plane,
            mu_wall,
            mean,
            swing,
            spin,
        })
}

/// Steps the ensemble and the lanes' chains side by side for `steps` steps or to the first
/// failure, comparing every state's bits.
fn compare<F: Float, const L: usize, W: Walls<F>>(
    params: [Params<F, W>; K],
    lanes: &[Lane],
    control: Control,
    dt: F,
    steps: u64,
) -> Result<(), TestCaseError> {
    let f = F::from_f64;
    // the mean above L mu', what the plane's friction takes along the chain (so that most
    // scenes stay admissible for the whole run and some do not)
    let drive = |l: &Lane| {
        let mean = l.mean + 1.1 * L as f64 * l.mu_plane;
        Oscillating::new(CosineDrive {
            mean: f(mean),
            amplitude: f(l.swing * mean),
            angular_frequency: f(0.9),
        })
        .unwrap()
    };
    let schedules: [Oscillating<F>; K] = core::array::from_fn(|k| drive(&lanes[k]));
    let spins: [[F; L]; K] =
        core::array::from_fn(|k| core::array::from_fn(|j| f(lanes[k].spin[j])));
    let mut e = Ensemble::<F, L, K, _, W>::new(params, control, schedules, dt).unwrap();
    e.set_omega(spins).unwrap();
    let mut chains: Vec<_> = (0..K)
        .map(|k| {
            Chain::<F, L, _, W>::new(params[k], control, schedules[k], dt)
                .and_then(|c| c.with_omega(spins[k]))
                .unwrap()
        })
        .collect();
    let bits = |v: &[F; L]| v.map(|x| x.to_f64().to_bits());
    for _ in 0..steps {
        let before: Vec<[F; L]> = (0..K).map(|k| e.lane(k)).collect();
        let results: Vec<Result<(), StepError>> = chains.iter_mut().map(|c| c.step()).collect();
        match e.step() {
            Ok(()) => {
                for (k, c) in chains.iter().enumerate() {
                    prop_assert_eq!(&results[k], &Ok(()), "lane {} failed alone", k);
                    prop_assert_eq!(bits(&e.lane(k)), bits(c.omega()), "lane {}", k);
                }
            }
            Err(err) => {
                let first = results.iter().position(|r| r.is_err());
                prop_assert_eq!(Some(err.lane), first, "the first failing lane");
                prop_assert_eq!(Err(err.error), results[err.lane]);
                for (k, w) in before.iter().enumerate() {
                    prop_assert_eq!(bits(&e.lane(k)), bits(w), "lane {} moved", k);
                }
                prop_assert_eq!(e.steps(), chains[err.lane].steps());
                return Ok(());
            }
        }
    }
    prop_assert_eq!(
        e.time().to_f64().to_bits(),
        chains[0].time().to_f64().to_bits()
    );
    Ok(())
}

/// One length `L`, frictionless walls or wall friction by value, both float types.
fn scene<F: Float, const L: usize>(
    lanes: &[Lane],
    walls: bool,
    left: bool,
    dt: f64,
) -> Result<(), TestCaseError> {
    let f = F::from_f64;
    let control = if left { Control::Left } else { Control::Total };
    let (dt, steps) = (f(dt), 300);
    if walls {
        let p: [Params<F, WallFriction<F>>; K] = core::array::from_fn(|k| {
            let l = &lanes[k];
            Params::with_wall_friction(
                Friction {
                    mu: f(l.mu),
                    mu_plane: f(l.mu_plane),
                },
                f(l.mu_wall),
            )
            .unwrap()
        });
        compare::<F, L, _>(p, lanes, control, dt, steps)
    } else {
        let p: [Params<F>; K] = core::array::from_fn(|k| {
            Params::new(Friction {
                mu: f(lanes[k].mu),
                mu_plane: f(lanes[k].mu_plane),
            })
            .unwrap()
        });
        compare::<F, L, _>(p, lanes, control, dt, steps)
    }
}

fn at_length<F: Float>(
    l: usize,
    lanes: &[Lane],
    walls: bool,
    left: bool,
    dt: f64,
) -> Result<(), TestCaseError> {
    match l {
        1 => scene::<F, 1>(lanes, walls, left, dt),
        2 => scene::<F, 2>(lanes, walls, left, dt),
        3 => scene::<F, 3>(lanes, walls, left, dt),
        5 => scene::<F, 5>(lanes, walls, left, dt),
        8 => scene::<F, 8>(lanes, walls, left, dt),
        _ => scene::<F, 16>(lanes, walls, left, dt),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 160, ..ProptestConfig::default() })]

    /// Every lane equals its chain, bit for bit, in every state; a failed step names the first
    /// failing lane with its chain's error and moves no lane.
    #[test]
    fn lanes_step_bit_for_bit_like_chains(
        lanes in prop::collection::vec(lane_strategy(), K),
        l in prop::sample::select(vec![1usize, 2, 3, 5, 8, 16]),
        walls in any::<bool>(),
        left in any::<bool>(),
        f32_type in any::<bool>(),
        dt in prop::sample::select(vec![1e-3, 1e-2, 5e-2]),
    ) {
        if f32_type {
            at_length::<f32>(l, &lanes, walls, left, dt)?;
        } else {
            at_length::<f64>(l, &lanes, walls, left, dt)?;
        }
    }
}

/// A non-finite initial spin is refused with its lane and cylinder, and nothing changes.
#[test]
fn non_finite_spins_are_refused_by_lane() {
    let p = [Params::new(Friction {
        mu: 0.4,
        mu_plane: 0.3,
    })
    .unwrap(); 2];
    let c = [rollchain::Constant::new(1.6).unwrap(); 2];
    let mut e = Ensemble::<f64, 3, 2>::new(p, Control::Total, c, 0.01).unwrap();
    let err = e
        .set_omega([[0.1, 0.2, 0.3], [0.0, f64::NAN, 0.0]])
        .unwrap_err();
    assert_eq!(
        (err.lane, err.error.name, err.error.index),
        (1, "omega", Some(2))
    );
    assert_eq!((e.lane(0), e.lane(1)), ([0.0; 3], [0.0; 3]));
    let dt = Ensemble::<f64, 3, 2>::new(p, Control::Total, c, 0.0).unwrap_err();
    assert_eq!(dt.name, "dt");
}
