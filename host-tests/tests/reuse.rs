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
    let p = Params::with_wall_friction(mu, mu_plane, mu_wall).unwrap();
    let control = if left { Control::Left } else { Control::Total };
    let mut c = Chain::<f64, CAP, S, WallFriction<f64>>::new(p, control, drive, dt)
        .and_then(|c| c.with_length(n))
        .unwrap()
        .with_stepper(Implicit::new(8 + 4 * n as u16))
        .with_angles();
    let mut w = [0.0; CAP];
    for (j, x) in omega0.iter().take(n).enumerate() {
        // a third of the cylinders at rest, the others within +-1.2
        w[j] = if j % 3 == 0 { 0.0 } else { *x };
    }
    c.set_omega(w).unwrap();
    c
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
        at_rest in any::<bool>(),
        omega0 in prop::collection::vec(-1.2f64..1.2, CAP),
    ) {
        let c = Constant::new(confinement(n, mu_plane, extra)).unwrap();
        let omega0 = if at_rest { vec![0.0; CAP] } else { omega0 };
        let (taken, fraction) = pair(chain((n, mu, mu_plane, mu_wall), left, c, dt, &omega0), 300)?;
        // a run that goes on keeps its states most of the time (measured: 0.92-0.997 of the
        // solves reuse the forms), so the reuse path is what was compared
        prop_assert!(taken < 300 || fraction > 0.5, "reused {}", fraction);
    }

    #[test]
    fn reuse_gives_the_bits_of_solving_anew_under_the_random_drive(
        n in 1usize..=CAP,
        mu in 0.0f64..0.5, mu_plane in 0.05f64..0.4, mu_wall in prop_oneof![Just(0.0), 0.0f64..0.4],
        left in any::<bool>(), extra in 0.2f64..2.0,
        sigma in 0.0f64..0.2, t in prop_oneof![Just(0.5), Just(5.0), Just(50.0)],
        seed in any::<u64>(),
        dt in prop_oneof![Just(0.01), Just(0.1), Just(0.3)],
        at_rest in any::<bool>(),
        omega0 in prop::collection::vec(-1.2f64..1.2, CAP),
    ) {
        let omega0 = if at_rest { vec![0.0; CAP] } else { omega0 };
        let mean = confinement(n, mu_plane, extra);
        let drive = Fluctuating::new(mean, sigma * mean, t, seed).unwrap();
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
    let drive = Fluctuating::new(0.02 * n as f64 + 0.5, 0.05, 50.0, 0).unwrap();
    let (_, random) = pair(chain(base, false, drive, 0.01, &omega0), 3000).unwrap();
    assert!(
        constant > 0.99 && random > 0.99,
        "reused {constant}, {random}"
    );
}
