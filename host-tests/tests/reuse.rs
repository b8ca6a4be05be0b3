//! The stick-capturing step reuses its sweep while the contact states hold (the forms keyed by
//! the states, the coefficients and the stick targets; a solution's forces at the same
//! compression; the last end of a linear piece as the next start): against the same chain
//! whose work space is discarded before every step (`Chain::reset_work`), so that every solve
//! is computed anew. The tolerance is zero: reuse must give the same bits, step by step, forces
//! and angles included; and the reuse path must be taken (else the test proves nothing).

use proptest::prelude::*;
use rollchain::{
    Angles, Chain, Compression, Constant, Control, Fluctuating, Forces, Implicit, Params, Runtime,
    StepError, WallFriction,
};
use rollchain::{Friction, RandomDrive};

/// The capacity of the chains.
const CAP: usize = 24;

type Held<S> = Chain<f64, CAP, S, WallFriction<f64>, Angles<f64, CAP>, Implicit<CAP>, Runtime>;

/// The bits of a step's outcome: the result, `omega'`, the angles and every force.
fn bits<S: Compression<f64>>(
    r: &Result<(), StepError>,
    c: &Held<S>,
    f: &Forces<f64, CAP>,
) -> Vec<u64> {
    let n = c.cylinders();
    let mut v: Vec<u64> = vec![r.is_ok() as u64];
    let mut put = |x: &[f64]| v.extend(x.iter().map(|x| x.to_bits()));
    put(&c.omega()[..n]);
    put(&c.angles()[..n]);
    put(&[f.compression, f.n_left, f.t_left]);
    for a in [&f.normal, &f.tangential, &f.reaction, &f.plane, &f.accel] {
        put(&a[..n]);
    }
    v
}

/// Steps `a` (reusing) and `b` (its work discarded before every step) side by side; returns
/// the steps taken and the fraction of `a`'s solves that reused the forms.
fn pair<S: Compression<f64> + Clone>(
    mut a: Held<S>,
    steps: u32,
) -> Result<(u32, f64), TestCaseError> {
    let mut b = a.clone();
    let (mut fa, mut fb) = (Forces::default(), Forces::default());
    let mut taken = 0;
    for k in 0..steps {
        b.reset_work();
        let (ra, rb) = (a.step_observed(&mut fa), b.step_observed(&mut fb));
        prop_assert_eq!(&ra, &rb, "step {}", k);
        prop_assert_eq!(bits(&ra, &a, &fa), bits(&rb, &b, &fb), "step {}", k);
        if ra.is_err() {
            break;
        }
        taken += 1;
    }
    let (solves, reused) = a.work().solves();
    Ok((taken, reused as f64 / solves.max(1) as f64))
}

/// A chain of `n` cylinders with the coefficients, walls and control given, from `omega0`
/// (scaled, so that some cylinders start at rest), under `drive`.
fn chain<S: Compression<f64>>(
    (n, mu, mu_plane, mu_wall): (usize, f64, f64, f64),
    left: bool,
    drive: S,
    dt: f64,
    omega0: &[f64],
) -> Held<S> {
    let p = Params::with_wall_friction(Friction { mu, mu_plane }, mu_wall).unwrap();
    let control = if left { Control::Left } else { Control::Total };
    let mut c = Chain::<f64, CAP, S, WallFriction<f64>>::new(p, control, drive, dt)
        .and_then(|c| c.with_length(n))
        .unwrap()
        .with_stepper(Implicit::new(8 + 4 * n as u16))
        .with_angles();
    let mut w = [0.0; CAP];
    w[..n].copy_from_slice(&omega0[..n]);
    c.set_omega(w).unwrap();
    c
}

/// The start: `0` from rest; `1` random within +-1.2, a third of the cylinders at rest; `2`
/// the alternating rolling pattern `+-1` off by a few ulps (`r` scaled to +-20 EPSILON), so
/// that contacts are at rest within round-off, not exactly: their stick targets are not zero,
/// and change from the first step to the next with the same states.
fn start(kind: u8, r: &[f64]) -> Vec<f64> {
    r.iter()
        .enumerate()
        .map(|(j, x)| match kind {
            0 => 0.0,
            1 if j % 3 == 0 => 0.0,
            1 => *x,
            _ => {
                let sign = if j % 2 == 0 { 1.0 } else { -1.0 };
                sign * (1.0 + (x * 16.0).round() * f64::EPSILON)
            }
        })
        .collect()
}

/// The confinement for `n` cylinders: above what the plane's drag needs (`mu' n`).
fn confinement(n: usize, mu_plane: f64, extra: f64) -> f64 {
    mu_plane * n as f64 * (1.0 + extra) + 0.3
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn reuse_gives_the_bits_of_solving_anew_at_constant_compression(
        n in 1usize..=CAP,
        mu in 0.0f64..0.5, mu_plane in 0.05f64..0.4, mu_wall in prop_oneof![Just(0.0), 0.0f64..0.4],
        left in any::<bool>(), extra in 0.0f64..2.0,
        dt in prop_oneof![Just(0.01), Just(0.1), Just(0.3)],
        kind in 0u8..3,
        r in prop::collection::vec(-1.2f64..1.2, CAP),
    ) {
        let c = Constant::new(confinement(n, mu_plane, extra)).unwrap();
        let omega0 = start(kind, &r);
        // (how often a run reuses depends on its events: 0.015 to 0.997 of the solves in these
        // scenes; the planted bugs of docs/testing.md show that the comparison sees the reuse)
        pair(chain((n, mu, mu_plane, mu_wall), left, c, dt, &omega0), 300)?;
    }

    #[test]
    fn reuse_gives_the_bits_of_solving_anew_under_the_random_drive(
        n in 1usize..=CAP,
        mu in 0.0f64..0.5, mu_plane in 0.05f64..0.4, mu_wall in prop_oneof![Just(0.0), 0.0f64..0.4],
        left in any::<bool>(), extra in 0.2f64..2.0,
        sigma in 0.0f64..0.2, t in prop_oneof![Just(0.5), Just(5.0), Just(50.0)],
        seed in any::<u64>(),
        dt in prop_oneof![Just(0.01), Just(0.1), Just(0.3)],
        kind in 0u8..3,
        r in prop::collection::vec(-1.2f64..1.2, CAP),
    ) {
        let omega0 = start(kind, &r);
        let mean = confinement(n, mu_plane, extra);
        let drive = Fluctuating::new(RandomDrive { mean, sigma: sigma * mean, correlation_time: t, seed }).unwrap();
        pair(chain((n, mu, mu_plane, mu_wall), left, drive, dt, &omega0), 300)?;
    }
}

/// The bench scene (a locked cluster beside a sliding cylinder, for thousands of steps): nearly
/// every solve reuses the forms, at constant compression and under the random drive.
#[test]
fn the_common_step_reuses_the_sweep() {
    let n = 16;
    let base = (n, 0.05, 0.02, 0.0);
    let omega0 = [0.0; CAP];
    let c = Constant::new(0.02 * n as f64 + 0.5).unwrap();
    let (_, constant) = pair(chain(base, false, c, 0.01, &omega0), 3000).unwrap();
    let drive = Fluctuating::new(RandomDrive {
        mean: 0.02 * n as f64 + 0.5,
        sigma: 0.05,
        correlation_time: 50.0,
        seed: 0,
    })
    .unwrap();
    let (_, random) = pair(chain(base, false, drive, 0.01, &omega0), 3000).unwrap();
    assert!(
        constant > 0.99 && random > 0.99,
        "reused {constant}, {random}"
    );
}

/// One state stepped by two models in turn (the bench scene of 16 cylinders, whose first
/// contact slides with `T = -mu N` beside a locked cluster; `mu` 0.05 and 0.06): the states
/// and targets are the same from step to step, the forms are not, and no solve may reuse them.
#[test]
fn models_that_share_a_state_do_not_share_forms() {
    let model = |mu| {
        let p = Params::with_wall_friction(Friction { mu, mu_plane: 0.02 }, 0.0).unwrap();
        rollchain::Model::new(p, Control::Total, Constant::new(0.82).unwrap(), 0.01).unwrap()
    };
    let (m1, m2) = (model(0.05), model(0.06));
    let mut a = rollchain::State::<f64, 24>::new()
        .with_length(16)
        .unwrap()
        .with_stepper(Implicit::new(72))
        .with_angles();
    m1.run(&mut a, 2000).unwrap();
    let mut b = a.clone();
    let reused = a.work().solves().1;
    for k in 0..400 {
        let m = if k % 2 == 0 { &m2 } else { &m1 };
        b.reset_work();
        let (ra, rb) = (m.step(&mut a), m.step(&mut b));
        assert_eq!(ra, rb, "step {k}");
        let bits = |s: &rollchain::State<f64, 24, Angles<f64, 24>, Implicit<24>, Runtime>| {
            let theta = s.angles();
            let w = s.omega().iter().chain(theta.iter());
            w.map(|x| x.to_bits()).collect::<Vec<_>>()
        };
        assert_eq!(bits(&a), bits(&b), "step {k}");
    }
    assert_eq!(
        a.work().solves().1,
        reused,
        "a solve reused the other model's forms"
    );
}
