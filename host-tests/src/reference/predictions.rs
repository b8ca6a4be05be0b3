//! The oracle's closed forms (module `oracle`) that apply to one set of coefficients, control and
//! compression, as JSON: what `rollchain oracle` prints and `rollchain simulate` reports beside
//! its run (times of `v_p / g`, forces of `m g`, accelerations of `g / R`).

use super::oracle::{self, Coefficients};
use crate::run::Scene;
use rollchain::Control;
use serde_json::{json, Map, Value};

fn put<T: serde::Serialize, E>(m: &mut Map<String, Value>, key: &str, r: Result<T, E>) {
    if let Ok(v) = r {
        m.insert(key.to_string(), json!(v));
    }
}

/// The oracle's predictions that apply to these coefficients, for the control and constant
/// compression `confinement` when there is one, and for `cylinders` when given. Quantities
/// without a finite value for these parameters are left out.
pub fn oracle_report(
    c: &Coefficients,
    confinement: Option<(Control, f64)>,
    cylinders: Option<usize>,
) -> Value {
    let mut m = Map::new();
    m.insert("t_star".into(), json!(oracle::t_star(c.mu, c.mu_plane)));
    put(&mut m, "n_star", oracle::n_star(c.mu, c.mu_plane));
    m.insert(
        "t_star_star".into(),
        json!(oracle::t_star_star(c.mu, c.mu_plane)),
    );
    put(&mut m, "alpha", oracle::alpha(c.mu_plane));
    if c.mu_wall == 0.0 && matches!(cylinders, None | Some(2)) {
        m.insert(
            "two_cylinder_accel".into(),
            json!(oracle::two_cylinder_accel(c.mu_plane)),
        );
    }
    if let Some((control, value)) = confinement {
        if control == Control::Left {
            put(&mut m, "phase1_bound", oracle::phase1_bound(c, value));
            if let Some(l) = cylinders {
                put(&mut m, "phase1_length", oracle::phase1_length(c, value, l));
            }
        }
        if let Some(l) = cylinders {
            if l == 1 && control == Control::Total {
                m.insert(
                    "one_cylinder_accel_negative".into(),
                    json!(oracle::one_cylinder_accel(
                        c.mu_plane, c.mu_wall, value, -1.0
                    )),
                );
                m.insert(
                    "one_cylinder_accel_positive".into(),
                    json!(oracle::one_cylinder_accel(
                        c.mu_plane, c.mu_wall, value, 1.0
                    )),
                );
            }
            m.insert(
                "start_accel".into(),
                json!(oracle::all_sliding_accel(l, c, control, value)),
            );
            if let Ok(Some(p)) = oracle::rolling_pattern(l, c, control, value) {
                m.insert("rolling_pattern".into(), json!(p.pattern));
            }
            if let Ok(Some(p)) = oracle::steady_pattern(l, c, control, value) {
                m.insert("steady_pattern".into(), json!(p.pattern));
                m.insert("transient_phase1_length".into(), json!(p.transient.l1));
                // Eq. (17) needs an array beside phase I (none when phase I is the chain)
                if p.transient.l1 < l {
                    m.insert("counter_rotating_accel".into(), json!(p.transient.accel));
                }
                m.insert("transient_n_left".into(), json!(p.transient.normal[0]));
                put(
                    &mut m,
                    "phase1_bound",
                    oracle::phase1_bound(c, p.transient.normal[0]),
                );
            }
        }
    }
    Value::Object(m)
}

/// The oracle's predictions for a simulated scene (constant-compression predictions only when
/// the compression is constant).
pub fn predictions(scene: &Scene) -> Value {
    let constant = scene
        .constant_compression()
        .then_some((scene.control, scene.drive.mean()));
    oracle_report(&scene.coefficients(), constant, Some(scene.cylinders))
}
