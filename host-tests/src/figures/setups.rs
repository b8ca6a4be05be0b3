//! The figures' scenes: the paper's chains and drives (Figs. 5-11), and the oracle's pattern
//! and quasi-static mean at a given compression.

use crate::reference::oracle;
use crate::run::{Drive, Scene};
use rollchain::Friction;

/// Fig. 5: one cylinder, `N_0 + N_1 = 4`, `mu' = 0.3`, from `omega' = -1`.
pub fn fig5_scene() -> Scene {
    let mut s = Scene::new(
        1,
        Friction {
            mu: 0.4,
            mu_plane: 0.3,
        },
        Drive::Constant { mean: 4.0 },
        0.005,
        2000,
    );
    s.omega0 = vec![-1.0];
    s
}

/// Fig. 6: two cylinders, `N_0 + N_L = 4`, `mu = 0.4`, `mu' = 0.3`, from rest.
pub fn fig6_scene() -> Scene {
    Scene::new(
        2,
        Friction {
            mu: 0.4,
            mu_plane: 0.3,
        },
        Drive::Constant { mean: 4.0 },
        0.005,
        3000,
    )
}

/// Fig. 7: four cylinders at total compression `c` (1.4 or 1.6), `dt' = 0.01`, from rest.
pub fn fig7_scene(c: f64) -> Scene {
    Scene::new(
        4,
        Friction {
            mu: 0.4,
            mu_plane: 0.3,
        },
        Drive::Constant { mean: c },
        0.01,
        6000,
    )
}

/// Fig. 8: four cylinders, `mean + 0.2 cos(w t')`, `dt' = 0.015`, five periods (at least
/// 300 time units).
pub fn fig8_scene(mean: f64, w: f64) -> Scene {
    let t_end = (5.0 * std::f64::consts::TAU / w).max(300.0);
    let mut s = Scene::new(
        4,
        Friction {
            mu: 0.4,
            mu_plane: 0.3,
        },
        Drive::Constant { mean },
        0.015,
        (t_end / 0.015).round() as u64,
    );
    s.drive = Drive::cosine(mean, 0.2, w);
    s
}

/// Figs. 10 and 11: eight cylinders, `mu = mu' = 0.2`, `1.8 + 0.1 cos(w t')`, `dt' = 0.033`,
/// `5e5` steps.
pub fn fig10_scene(w: f64) -> Scene {
    let mut s = Scene::new(
        8,
        Friction {
            mu: 0.2,
            mu_plane: 0.2,
        },
        Drive::Constant { mean: 1.8 },
        0.033,
        500_000,
    );
    s.drive = Drive::cosine(1.8, 0.1, w);
    s
}

/// Predicted pattern from rest at constant compression `c`.
pub(super) fn pattern_at(s: &Scene, c: f64) -> Option<String> {
    oracle::steady_pattern(s.cylinders, &s.coefficients(), s.control, c)
        .ok()
        .flatten()
        .map(|p| p.pattern)
}

/// Quasi-static expectation for a slow drive: the time average, over the run, of the pattern
/// predicted at the instantaneous compression for a chain that already rolls
/// ([`oracle::rolling_pattern`], `+1`/`-1` per cylinder), from `t_from`.
pub fn quasi_static_mean(s: &Scene, t_from: f64) -> Vec<f64> {
    let t_end = s.dt * s.steps as f64;
    let n = 4000;
    let mut acc = vec![0.0; s.cylinders];
    let mut count = 0.0;
    for k in 0..n {
        let t = t_from + (t_end - t_from) * (k as f64 + 0.5) / n as f64;
        let c = s.drive.deterministic_at(t);
        if let Ok(Some(p)) = oracle::rolling_pattern(s.cylinders, &s.coefficients(), s.control, c) {
            let p = p.pattern;
            for (a, ch) in acc.iter_mut().zip(p.chars()) {
                *a += if ch == '+' { 1.0 } else { -1.0 };
            }
            count += 1.0;
        }
    }
    acc.iter().map(|a| a / count).collect()
}
