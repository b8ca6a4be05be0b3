//! The chain in rapier2d-f64 (Dimforge's engine: impulse-based, soft contacts solved by
//! substepped projected Gauss-Seidel), run on the cases of `cases.json`:
//! `rapier-chain CASES.json OUT.json` writes the results in the format of `peers/common.py`.
//!
//! The model (reduced units m = R = g = v_p = 1, I = 0.5; x along the chain, y up, omega'
//! anticlockwise, as rapier's own 2D frame):
//! * cylinder i: a dynamic body at ((2 i - 1) R, R) with a ball collider of radius R, mass 1
//!   and angular inertia 0.5 (a solid cylinder), never asleep;
//! * the moving plane: a long cuboid on a velocity-based kinematic body moving at v_p = 1
//!   (rapier uses a kinematic body's velocity in its contacts);
//! * left control (N_0 = C): the left wall a dynamic cuboid of mass 1 that moves only along x,
//!   pushed by a constant force C; the right wall fixed. Total control (N_0 + N_L = C) needs a
//!   lever between the walls, which rapier has no joint for (no gear or linear coupling of
//!   two bodies' coordinates): those cases are left out;
//! * the coefficients per pair from the colliders' coefficients with the `Multiply` rule:
//!   cylinders sqrt(mu), plane mu' / sqrt(mu), walls mu'' / sqrt(mu); restitution 0.
//!
//! Settings: `default` is rapier's `IntegrationParameters::default()` with the case's `dt`
//! (4 substeps, contacts at 30 Hz (60 Hz against a fixed body) and damping ratio 10, contact
//! recycling on); `accurate` takes one substep of 10 projected Gauss-Seidel iterations, makes
//! every contact stiff (a natural frequency of a quarter of the substep rate, `0.25 / dt`) and
//! turns contact recycling off: the best of a scan on Fig. 7's chain under left control at
//! `dt = 0.01` (1, 2, 4 or 8 substeps; 1 to 50 iterations; a quarter to half the substep rate;
//! damping ratios 0.3 to 10), where more substeps make the locks creep more, not less.

use rapier2d_f64::prelude::*;
use serde::{Deserialize, Serialize};
use std::time::Instant;

const R: f64 = 1.0;

#[derive(Deserialize, Clone)]
struct Case {
    #[serde(default)]
    name: String,
    cylinders: usize,
    mu: f64,
    mu_plane: f64,
    mu_wall: f64,
    control: String,
    compression: f64,
    omega0: Vec<f64>,
    #[serde(default)]
    sample_every: f64,
    #[serde(default)]
    samples: Vec<f64>,
    #[serde(default)]
    time_steps: Vec<f64>,
}

#[derive(Deserialize)]
struct SpeedScene {
    cylinders: Vec<usize>,
    compressions: Vec<f64>,
    dt: f64,
    steps: u64,
    warmup: u64,
    scene: Case,
}

#[derive(Deserialize)]
struct CaseFile {
    cases: Vec<Case>,
    speed: SpeedScene,
}

#[derive(Serialize)]
struct Run {
    case: String,
    setting: String,
    dt: f64,
    steps: u64,
    status: String,
    omega: Vec<Vec<f64>>,
    n0: Option<f64>,
    nl: Option<f64>,
    seconds_per_step: Option<f64>,
    forces: Vec<PaperForces>,
}

/// The paper's forces of one step (m g; host-tests/src/studies/peers/balance.rs): `N_k`,
/// `T_k` of the contacts `k = 0..=L`, `R_i`, `S_i` of the plane contacts and the step's
/// `(omega'(t + dt) - omega'(t)) / dt`, as `peers/common.py` writes them.
#[derive(Serialize)]
struct PaperForces {
    compression: f64,
    /// Each cylinder's `[dv'_x/dt', dv'_y/dt']` of the step.
    translation: Vec<[f64; 2]>,
    normal: Vec<f64>,
    tangential: Vec<f64>,
    reaction: Vec<f64>,
    plane: Vec<f64>,
    accel: Vec<f64>,
}

/// The world-frame forces `(F_x, F_y)` of one step on each cylinder at its left, right and
/// plane contact.
struct ContactForces {
    left: Vec<[f64; 2]>,
    right: Vec<[f64; 2]>,
    plane: Vec<[f64; 2]>,
}

impl ContactForces {
    /// The paper's forces (the mapping of `peers/common.py`'s `paper_forces`): `N_{i-1} =
    /// F_x`, `T_{i-1} = -F_y` at the left contact, `N_i = -F_x`, `T_i = F_y` at the right
    /// one, `R_i = F_y`, `S_i = F_x` at the plane.
    fn paper(
        &self,
        (before, after): (&[f64], &[f64]),
        (v_before, v_after): (&[[f64; 2]], &[[f64; 2]]),
        dt: f64,
        compression: f64,
    ) -> PaperForces {
        let mut normal = vec![self.left[0][0]];
        normal.extend(self.right.iter().map(|f| -f[0]));
        let mut tangential = vec![-self.left[0][1]];
        tangential.extend(self.right.iter().map(|f| f[1]));
        PaperForces {
            compression,
            translation: v_after
                .iter()
                .zip(v_before)
                .map(|(b, a)| [(b[0] - a[0]) / dt, (b[1] - a[1]) / dt])
                .collect(),
            normal,
            tangential,
            reaction: self.plane.iter().map(|f| f[1]).collect(),
            plane: self.plane.iter().map(|f| f[0]).collect(),
            accel: after
                .iter()
                .zip(before)
                .map(|(a, b)| (a - b) / dt)
                .collect(),
        }
    }
}

#[derive(Serialize)]
struct SpeedRow {
    cylinders: usize,
    setting: String,
    dt: f64,
    steps: u64,
    seconds_per_step: Option<f64>,
    status: String,
}

#[derive(Serialize)]
struct EngineFile {
    peer: String,
    version: String,
    #[serde(rename = "loop")]
    step_loop: String,
    settings: std::collections::BTreeMap<String, String>,
    runs: Vec<Run>,
    speed: Vec<SpeedRow>,
    unsupported: Vec<String>,
}

const SETTINGS: [(&str, &str); 2] = [
    (
        "default",
        "IntegrationParameters::default(): 4 substeps, contacts 30 Hz (60 Hz on a fixed body), damping ratio 10, contact recycling on",
    ),
    (
        "accurate",
        "1 substep of 10 PGS iterations, every contact at 0.25 / Δt′ Hz (a quarter of the substep rate), damping ratio 10, contact recycling off",
    ),
];

/// The chain of a case in one rapier world.
struct Chain {
    world: PhysicsWorld,
    cylinders: Vec<RigidBodyHandle>,
    balls: Vec<ColliderHandle>,
    plane: ColliderHandle,
    left: ColliderHandle,
    right: ColliderHandle,
}

impl Chain {
    fn new(case: &Case, setting: &str, dt: f64) -> Result<Self, String> {
        if case.control != "left" {
            return Err("total control needs a lever rapier cannot express".into());
        }
        let l = case.cylinders;
        let mut world = PhysicsWorld {
            gravity: Vector::new(0.0, -1.0),
            ..Default::default()
        };
        let p = &mut world.integration_parameters;
        p.dt = dt;
        if setting == "accurate" {
            p.num_solver_iterations = 1;
            p.num_internal_pgs_iterations = 10;
            let stiff = SpringCoefficients::new(0.25 / dt, 10.0);
            p.contact_softness = stiff;
            p.static_contact_softness = stiff;
            p.contact_recycling = false;
        }
        let a = case.mu.sqrt();
        let material = |c: ColliderBuilder, f: f64| {
            c.friction(f)
                .friction_combine_rule(CoefficientCombineRule::Multiply)
                .restitution(0.0)
        };
        let omega0 = if case.omega0.is_empty() {
            vec![0.0; l]
        } else {
            case.omega0.clone()
        };
        let mut cylinders = Vec::new();
        let mut balls = Vec::new();
        for (i, w) in omega0.iter().enumerate() {
            let body = RigidBodyBuilder::dynamic()
                .translation(Vector::new((2 * i + 1) as f64 * R, R))
                .angvel(*w)
                .can_sleep(false);
            let ball = material(ColliderBuilder::ball(R), a).mass_properties(MassProperties::new(
                Vector::new(0.0, 0.0),
                1.0,
                0.5 * R * R,
            ));
            let (b, c) = world.insert(body, ball);
            cylinders.push(b);
            balls.push(c);
        }
        let plane = RigidBodyBuilder::kinematic_velocity_based()
            .translation(Vector::new(0.0, -0.5 * R))
            .linvel(Vector::new(1.0, 0.0));
        let (_, plane) = world.insert(
            plane,
            material(ColliderBuilder::cuboid(1e4, 0.5 * R), case.mu_plane / a),
        );
        let wall = |x| {
            material(ColliderBuilder::cuboid(0.5 * R, 2.0 * R), case.mu_wall / a)
                .translation(Vector::new(x, R))
        };
        let piston = RigidBodyBuilder::dynamic()
            .enabled_translations(true, false)
            .lock_rotations()
            .can_sleep(false);
        let (pb, left) = world.insert(
            piston,
            wall(-0.5 * R).mass_properties(MassProperties::new(Vector::new(0.0, 0.0), 1.0, 1.0)),
        );
        world.bodies[pb].add_force(Vector::new(case.compression, 0.0), true);
        let right = world.colliders.insert(wall((2 * l) as f64 * R + 0.5 * R));
        Ok(Self {
            world,
            cylinders,
            balls,
            plane,
            left,
            right,
        })
    }

    fn step(&mut self) {
        self.world.step();
    }

    fn omega(&self) -> Vec<f64> {
        self.cylinders
            .iter()
            .map(|h| self.world.bodies[*h].angvel())
            .collect()
    }

    fn velocities(&self) -> Vec<[f64; 2]> {
        self.cylinders
            .iter()
            .map(|h| {
                let v = self.world.bodies[*h].linvel();
                [v.x, v.y]
            })
            .collect()
    }

    /// The normal impulse of the last step between two colliders over `dt`.
    fn normal_force(&self, a: ColliderHandle, b: ColliderHandle) -> f64 {
        let dt = self.world.integration_parameters.dt;
        self.world.narrow_phase.contact_pair(a, b).map_or(0.0, |p| {
            p.manifolds()
                .iter()
                .flat_map(|m| m.points.iter())
                .map(|pt| pt.data.impulse)
                .sum::<f64>()
                / dt
        })
    }

    /// The last step's force on each cylinder at each of its contacts (world frame, m g):
    /// rapier applies a manifold's point impulses `lambda_n` along `d = -n` (`n` the
    /// manifold's normal, from collider 1 to collider 2) and `lambda_t` along `(-d_y, d_x)`
    /// to collider 1's body, the opposite to collider 2's (its `writeback_impulses` and
    /// `OrthonormalBasis` for `Vector2`); over `dt`, forces.
    fn contact_forces(&self) -> ContactForces {
        let dt = self.world.integration_parameters.dt;
        let l = self.balls.len();
        let mut out = ContactForces {
            left: vec![[0.0; 2]; l],
            right: vec![[0.0; 2]; l],
            plane: vec![[0.0; 2]; l],
        };
        let index = |c: ColliderHandle| self.balls.iter().position(|b| *b == c);
        for pair in self.world.narrow_phase.contact_pairs() {
            let (c1, c2) = (pair.collider1, pair.collider2);
            for m in pair.manifolds() {
                let n = m.data.normal;
                let d = [-n.x, -n.y];
                let t = [-d[1], d[0]];
                let (mut fx, mut fy) = (0.0, 0.0);
                for pt in &m.points {
                    let (ln, lt) = (pt.data.impulse, pt.data.tangent_impulse[0]);
                    fx += (d[0] * ln + t[0] * lt) / dt;
                    fy += (d[1] * ln + t[1] * lt) / dt;
                }
                for (me, other, sign) in [(c1, c2, 1.0), (c2, c1, -1.0)] {
                    let Some(i) = index(me) else { continue };
                    let which = if other == self.plane {
                        &mut out.plane
                    } else if other == self.left || index(other).is_some_and(|j| j < i) {
                        &mut out.left
                    } else {
                        &mut out.right
                    };
                    which[i][0] += sign * fx;
                    which[i][1] += sign * fy;
                }
            }
        }
        out
    }

    fn walls(&self) -> (f64, f64) {
        let last = *self.balls.last().expect("L >= 1");
        (
            self.normal_force(self.balls[0], self.left),
            self.normal_force(last, self.right),
        )
    }
}

fn run_case(case: &Case, setting: &str, dt: f64) -> Run {
    let stride = (case.sample_every / dt).round() as u64;
    let steps = stride * (case.samples.len() as u64 - 1);
    let mut run = Run {
        case: case.name.clone(),
        setting: setting.into(),
        dt,
        steps,
        status: "ok".into(),
        omega: Vec::new(),
        n0: None,
        nl: None,
        seconds_per_step: None,
        forces: Vec::new(),
    };
    let mut chain = match Chain::new(case, setting, dt) {
        Ok(c) => c,
        Err(e) => {
            run.status = format!("error: {e}");
            return run;
        }
    };
    run.omega.push(chain.omega());
    let start = Instant::now();
    for n in 1..=steps {
        let before = (n % stride == 0).then(|| (chain.omega(), chain.velocities()));
        chain.step();
        if let Some((before, v_before)) = before {
            let (after, v_after) = (chain.omega(), chain.velocities());
            let f = chain.contact_forces();
            run.forces.push(f.paper(
                (&before, &after),
                (&v_before, &v_after),
                dt,
                case.compression,
            ));
            run.omega.push(after);
        }
    }
    run.seconds_per_step = Some(start.elapsed().as_secs_f64() / steps.max(1) as f64);
    let (n0, nl) = chain.walls();
    (run.n0, run.nl) = (Some(n0), Some(nl));
    if run.omega.iter().flatten().any(|w| !w.is_finite()) {
        run.status = "diverged: NaN".into();
    }
    run
}

fn speed(sp: &SpeedScene, setting: &str) -> Vec<SpeedRow> {
    sp.cylinders
        .iter()
        .zip(&sp.compressions)
        .map(|(&l, &compression)| {
            let case = Case {
                cylinders: l,
                compression,
                name: format!("speed L={l}"),
                ..sp.scene.clone()
            };
            let mut row = SpeedRow {
                cylinders: l,
                setting: setting.into(),
                dt: sp.dt,
                steps: sp.steps,
                seconds_per_step: None,
                status: "ok".into(),
            };
            match Chain::new(&case, setting, sp.dt) {
                Ok(mut c) => {
                    for _ in 0..sp.warmup {
                        c.step();
                    }
                    let start = Instant::now();
                    for _ in 0..sp.steps {
                        c.step();
                    }
                    row.seconds_per_step = Some(start.elapsed().as_secs_f64() / sp.steps as f64);
                }
                Err(e) => row.status = format!("error: {e}"),
            }
            row
        })
        .collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 3 {
        return Err("usage: rapier-chain CASES.json OUT.json".into());
    }
    let file: CaseFile = serde_json::from_slice(&std::fs::read(&args[1])?)?;
    let mut out = EngineFile {
        peer: "rapier".into(),
        version: "0.36.1".into(),
        step_loop: "native (Rust), PhysicsWorld::step".into(),
        settings: SETTINGS
            .iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect(),
        runs: Vec::new(),
        speed: Vec::new(),
        unsupported: Vec::new(),
    };
    for case in &file.cases {
        if case.control != "left" {
            out.unsupported.push(case.name.clone());
            continue;
        }
        for (setting, _) in SETTINGS {
            for &dt in &case.time_steps {
                let run = run_case(case, setting, dt);
                eprintln!("rapier {} {setting} dt {dt}: {}", case.name, run.status);
                out.runs.push(run);
            }
        }
    }
    for (setting, _) in SETTINGS {
        out.speed.extend(speed(&file.speed, setting));
    }
    let tmp = format!("{}.tmp{}", args[2], std::process::id());
    std::fs::write(&tmp, serde_json::to_vec(&out)?)?;
    std::fs::rename(&tmp, &args[2])?;
    Ok(())
}
