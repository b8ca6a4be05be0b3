//! One list of each variant, and every consumer covers it.
//!
//! * Steppers: clap's `--stepper` values, the names, the JSON `kind`, the kinds of the
//!   choices and the precision report's steppers are `StepperKind::ALL`, in order, and every
//!   kind builds a chain.
//! * Drives: one `Drive` of each kind (`Drive::KINDS`, in order) reaches the kernel whole: the
//!   harness's chain steps the bits of a kernel chain driven by the kernel's own schedule of
//!   that kind (zero tolerance: the same operations), `--json` names its kind and parameters,
//!   the figure titles describe it, the exact reference integrates it, and the oracle's
//!   constant-compression predictions appear for the constant drive only.

use rollchain::{
    Angles, Chain, Compression, Constant, Fluctuating, Oscillating, Params, Runtime, WallFriction,
};
use rollchain::{CosineDrive, Friction, RandomDrive};
use rollchain_host::reference::event_driven;
use rollchain_host::reference::predictions::predictions;
use rollchain_host::run::{build, Drive, LawChoice, Scene, StepperKind};

#[test]
fn every_consumer_covers_every_stepper() {
    use clap::ValueEnum;
    assert_eq!(StepperKind::value_variants(), &StepperKind::ALL);
    for k in StepperKind::ALL {
        let choice = k.with(LawChoice::Tanh, 0.5);
        assert_eq!(k.to_possible_value().unwrap().get_name(), k.name());
        assert_eq!(choice.kind(), k);
        assert_eq!(serde_json::to_value(choice).unwrap()["kind"], k.name());
        let scene = Scene::new(
            2,
            Friction {
                mu: 0.4,
                mu_plane: 0.3,
            },
            Drive::Constant { mean: 4.0 },
            0.01,
            1,
        )
        .with_stepper(choice);
        assert!(build(&scene).is_ok(), "{}", k.name());
    }
    let report: Vec<StepperKind> = rollchain_host::studies::precision::steppers(1e-3)
        .iter()
        .map(|s| s.kind())
        .collect();
    assert_eq!(report, StepperKind::ALL);
}

/// One drive of each kind about the mean 1.58 (m g), in the order of `Drive::KINDS`.
fn one_of_each() -> [Drive; 3] {
    [
        Drive::Constant { mean: 1.58 },
        Drive::cosine(1.58, 0.2, 0.2),
        Drive::Random {
            mean: 1.58,
            sigma: 0.05,
            correlation_time: 5.0,
            seed: 7,
        },
    ]
}

/// 300 steps of Fig. 7's chain under `schedule`, straight from the kernel (the harness's
/// storage: capacity 256, run-time length 4, wall friction by value, angles kept).
fn kernel_omega<S: Compression<f64>>(schedule: S) -> Vec<f64> {
    let p = Params::with_wall_friction(
        Friction {
            mu: 0.4,
            mu_plane: 0.3,
        },
        0.0,
    )
    .unwrap();
    let chain: Chain<f64, 256, S, WallFriction<f64>> =
        Chain::new(p, rollchain::Control::Total, schedule, 0.01).unwrap();
    let mut chain: Chain<f64, 256, S, WallFriction<f64>, Angles<f64, 256>, _, Runtime> =
        chain.with_length(4).unwrap().with_angles();
    chain.run(300).unwrap();
    chain.omega()[..4].to_vec()
}

#[test]
fn every_consumer_covers_every_drive() {
    let drives = one_of_each();
    let kinds: Vec<&str> = drives.iter().map(|d| d.kind()).collect();
    assert_eq!(kinds, Drive::KINDS);
    let direct = [
        kernel_omega(Constant::new(1.58).unwrap()),
        kernel_omega(
            Oscillating::new(CosineDrive {
                mean: 1.58,
                amplitude: 0.2,
                angular_frequency: 0.2,
            })
            .unwrap(),
        ),
        kernel_omega(
            Fluctuating::new(RandomDrive {
                mean: 1.58,
                sigma: 0.05,
                correlation_time: 5.0,
                seed: 7,
            })
            .unwrap(),
        ),
    ];
    for (drive, direct) in drives.into_iter().zip(direct) {
        let mut scene = Scene::new(
            4,
            Friction {
                mu: 0.4,
                mu_plane: 0.3,
            },
            Drive::Constant { mean: 0.0 },
            0.01,
            300,
        );
        scene.drive = drive;
        let mut chain = build(&scene).unwrap();
        for _ in 0..300 {
            chain.step(None).unwrap();
        }
        let bits = |w: &[f64]| w.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(chain.omega()), bits(&direct), "{}", drive.kind());
        let json = scene.drive_json();
        assert_eq!(json["kind"], drive.kind());
        assert_eq!(json["mean"], 1.58, "{}", drive.kind());
        assert!(scene.parameters().ends_with(&drive.describe()));
        let reference = event_driven::integrate(&scene, 3.0);
        assert!(reference.outcome.is_ok(), "{}", drive.kind());
        let constant_only = predictions(&scene).get("steady_pattern").is_some();
        assert_eq!(constant_only, drive.is_constant(), "{}", drive.kind());
    }
}

/// The cosine with no amplitude is the constant drive (the command line's `--amplitude 0`,
/// the kernel's exact constant schedule), and a drive keeps its kind about another mean.
#[test]
fn a_cosine_without_amplitude_is_constant() {
    assert_eq!(Drive::cosine(1.2, 0.0, 0.3), Drive::Constant { mean: 1.2 });
    for d in one_of_each() {
        let moved = d.with_mean(2.5);
        assert_eq!((moved.kind(), moved.mean()), (d.kind(), 2.5));
        assert_eq!(moved.with_mean(1.58), d);
    }
}
