//! The cases every peer runs (`cases.json`): each a chain at constant compression `C` (m g)
//! from a given `omega'(0)` (units of `v_p / R`) to `t'_end` (units of `v_p / g`), sampled
//! every `sample_every`, with the exact `omega'` of the event-driven reference at every
//! sample; and the speed scene. (The wall forces are checked against the control, `N_0 + N_L
//! = C` or `N_0 = C`, not against one value: where stuck contacts make the chain hyperstatic,
//! as in Fig. 7's `++-+`, the forces are not unique.)
//!
//! The events of each case are classified from the reference's segments, on which the
//! contacts' relative velocities `v` are affine in `t'` (constant drive): a *capture* (a
//! sliding contact sticks: `v -> 0`, then `v = dv = 0`), a *release* (a stuck contact starts
//! to slip: `v = dv = 0`, then `dv != 0`) and a *reversal* (a sliding contact passes through
//! `v = 0` with the same sign of `dv` on both sides). Off the time-step grids they are the
//! events that a time stepper meets inside a step.

use crate::figures::{fig5_scene, fig6_scene, fig7_scene};
use crate::reference::event_driven::{self, ContactId, Trajectory};
use crate::run::{Drive, Scene};
use rollchain::{Control, Friction};

/// One case of the comparison.
#[derive(Clone, Debug)]
pub struct PeerCase {
    /// Short name.
    pub name: &'static str,
    /// What it shows.
    pub note: &'static str,
    /// The chain (constant drive; its `dt`, `steps` and stepper are set per run).
    pub scene: Scene,
    /// Length of the run `t'_end`, a whole number of `sample_every`.
    pub t_end: f64,
    /// Interval of the samples of `omega'`, a whole number of every time step.
    pub sample_every: f64,
    /// The time steps `dt'` every engine runs.
    pub time_steps: Vec<f64>,
}

/// The time steps of the comparison: 0.1, 0.01, 0.001 (quick: 0.1, 0.01).
pub fn time_steps(quick: bool) -> Vec<f64> {
    if quick {
        vec![0.1, 0.01]
    } else {
        vec![0.1, 0.01, 0.001]
    }
}

/// A constant-compression scene of `l` cylinders.
fn chain(l: usize, (mu, mu_plane, mu_wall): (f64, f64, f64), control: Control, c: f64) -> Scene {
    let mut s = Scene::new(
        l,
        Friction { mu, mu_plane },
        Drive::Constant { mean: c },
        0.1,
        1,
    );
    s.mu_wall = mu_wall;
    s.control = control;
    s
}

/// The cases (quick: the short ones, to `t'_end <= 15`, at two time steps).
pub fn cases(quick: bool) -> Vec<PeerCase> {
    let steps = time_steps(quick);
    let case = |name, note, scene, t_end: f64| PeerCase {
        name,
        note,
        scene,
        t_end,
        sample_every: 0.1,
        time_steps: steps.clone(),
    };
    let mut fig7_left = fig7_scene(1.4);
    fig7_left.control = Control::Left;
    // scenes found by a scan of the exact reference (random L <= 5, coefficients, C and
    // omega'(0), 20 t'): each holds a release and a reversal off every time-step grid
    let start = |l, mu, control, c, omega0: &[f64]| {
        let mut s = chain(l, mu, control, c);
        s.omega0 = omega0.to_vec();
        s
    };
    let events_l2 = start(2, (0.45, 0.3, 0.1), Control::Total, 1.8, &[0.0, 0.8]);
    let events_l3 = start(3, (0.2, 0.35, 0.0), Control::Left, 0.6, &[-0.8, -0.6, -0.3]);
    let events_l4 = start(
        4,
        (0.4, 0.3, 0.05),
        Control::Total,
        1.5,
        &[-0.1, -0.7, -0.3, -0.9],
    );
    let events_l4_left = start(
        4,
        (0.2, 0.3, 0.1),
        Control::Left,
        0.7,
        &[0.0, -0.2, 0.4, 0.2],
    );
    let all = vec![
        case("fig5", "spin-up from ω′ = −1", fig5_scene(), 6.0),
        case("fig6", "counter-rotation", fig6_scene(), 15.0),
        case("fig7_1.4", "steady ++-+", fig7_scene(1.4), 60.0),
        case("fig7_1.6", "steady +-+-", fig7_scene(1.6), 60.0),
        case("fig7_left", "left control", fig7_left, 60.0),
        case(
            "L8_wall",
            "wall friction, to +-+-+-+-",
            chain(8, (0.3, 0.3, 0.1), Control::Left, 1.0),
            60.0,
        ),
        case("events_L2", "release, reversal at 1.04", events_l2, 15.0),
        case(
            "events_L3",
            "reversals 0.32, 0.68; release 3.37",
            events_l3,
            15.0,
        ),
        case(
            "events_L4",
            "reversals 0.12, 0.31; release 0.46",
            events_l4,
            15.0,
        ),
        case(
            "events_L4_left",
            "reversal 0.37, release 0.43",
            events_l4_left,
            15.0,
        ),
        case(
            "L16",
            "to the steady pattern",
            chain(16, (0.05, 0.1, 0.0), Control::Left, 10.0),
            50.0,
        ),
        case(
            "L64",
            "to the steady pattern",
            chain(64, (0.05, 0.1, 0.0), Control::Left, 10.0),
            50.0,
        ),
    ];
    if quick {
        return all.into_iter().filter(|c| c.t_end <= 15.0).collect();
    }
    // the long chains at 0.1 and 0.01 only: Siconos' 0.5 million steps of L = 16 and 64 at
    // 0.001 would take hours
    all.into_iter()
        .map(|mut c| {
            if c.scene.cylinders >= 16 {
                c.time_steps.truncate(2);
            }
            c
        })
        .collect()
}

/// The speed scene: the bench scene of `rollchain bench` and the kernel's benches
/// (`rollchain::floors::bench`: `mu = 0.05`, `mu' = 0.02`, frictionless walls, compression
/// `0.02 L + 0.5` m g) at `L = 1, 4, 16, 64`, but under left control, which every engine can
/// express; from rest, `steps` timed steps of `dt` after `warmup`.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct SpeedScene {
    /// The lengths.
    pub cylinders: Vec<usize>,
    /// The time step.
    pub dt: f64,
    /// Timed steps.
    pub steps: u64,
    /// Steps before the timing.
    pub warmup: u64,
    /// The compression at each length (m g).
    pub compressions: Vec<f64>,
    /// The chain's coefficients and control (its length and compression are set per row).
    pub scene: ChainRecord,
}

/// The speed scene (module docs).
pub fn speed_scene(quick: bool) -> SpeedScene {
    let cylinders = vec![1, 4, 16, 64];
    use rollchain::floors::bench;
    SpeedScene {
        compressions: cylinders.iter().map(|&l| bench::compression(l)).collect(),
        cylinders,
        dt: bench::DT,
        steps: if quick { 100 } else { 1000 },
        warmup: 100,
        scene: ChainRecord::of(&chain(
            1,
            (bench::MU, bench::MU_PLANE, 0.0),
            Control::Left,
            bench::compression(1),
        )),
    }
}

/// A chain as the peers read it.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct ChainRecord {
    /// `L`.
    pub cylinders: usize,
    /// `mu`.
    pub mu: f64,
    /// `mu'`.
    pub mu_plane: f64,
    /// `mu''`.
    pub mu_wall: f64,
    /// "total" (`N_0 + N_L = C`) or "left" (`N_0 = C`).
    pub control: String,
    /// `C` (m g).
    pub compression: f64,
    /// `omega'(0)` (empty: at rest).
    pub omega0: Vec<f64>,
}

impl ChainRecord {
    /// The record of a constant-drive scene.
    pub fn of(s: &Scene) -> Self {
        let compression = match s.drive {
            Drive::Constant { mean } => mean,
            _ => f64::NAN,
        };
        Self {
            cylinders: s.cylinders,
            mu: s.mu,
            mu_plane: s.mu_plane,
            mu_wall: s.mu_wall,
            control: match s.control {
                Control::Total => "total",
                _ => "left",
            }
            .into(),
            compression,
            omega0: s.omega0.clone(),
        }
    }
}

/// How often each kind of event happens in a case's exact trajectory, and when.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct Events {
    /// Sliding contacts that stick.
    pub captures: Vec<f64>,
    /// Stuck contacts that start to slip.
    pub releases: Vec<f64>,
    /// Sliding contacts whose velocity passes through zero.
    pub reversals: Vec<f64>,
}

/// A case as `cases.json` holds it.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct CaseRecord {
    /// Name.
    pub name: String,
    /// What it shows.
    pub note: String,
    /// The chain.
    #[serde(flatten)]
    pub chain: ChainRecord,
    /// `t'_end`.
    pub t_end: f64,
    /// The sampling interval.
    pub sample_every: f64,
    /// The time steps.
    pub time_steps: Vec<f64>,
    /// The sample times `0, sample_every, ..., t_end`.
    pub samples: Vec<f64>,
    /// The exact `omega'` at every sample.
    pub omega: Vec<Vec<f64>>,
    /// The exact trajectory's events.
    pub events: Events,
    /// "ok" or why the exact motion ends early.
    pub reference: String,
}

/// The sample times of `c`.
pub fn samples(c: &PeerCase) -> Vec<f64> {
    let n = (c.t_end / c.sample_every).round() as usize;
    (0..=n).map(|k| k as f64 * c.sample_every).collect()
}

/// Relative velocity of contact `id` from `omega'` (plane: `1 - omega'`).
fn contact_velocity(w: &[f64], id: ContactId) -> f64 {
    let l = w.len();
    match id {
        ContactId::Plane(i) => 1.0 - w[i - 1],
        ContactId::Contact(0) => w[0],
        ContactId::Contact(k) if k == l => w[l - 1],
        ContactId::Contact(k) => w[k - 1] + w[k],
    }
}

/// The rate of contact `id`'s relative velocity from the accelerations `a`.
fn contact_rate(a: &[f64], id: ContactId) -> f64 {
    match id {
        ContactId::Plane(i) => -a[i - 1],
        _ => contact_velocity(a, id),
    }
}

/// The events of a constant-drive trajectory (module docs), within `STILL` of rest.
pub fn events(traj: &Trajectory, c: f64) -> Events {
    const STILL: f64 = 1e-9;
    let mut ev = Events::default();
    let l = traj.segments.first().map_or(0, |s| s.omega0.len());
    let ids: Vec<ContactId> = (1..=l)
        .map(ContactId::Plane)
        .chain((0..=l).map(ContactId::Contact))
        .collect();
    for pair in traj.segments.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        let rate = |s: &event_driven::Segment| -> Vec<f64> {
            s.a0.iter().zip(&s.a1).map(|(x, y)| x + c * y).collect()
        };
        let (ra, rb) = (rate(a), rate(b));
        let v = |id| contact_velocity(&b.omega0, id);
        for &id in &ids {
            let (da, db, vb) = (contact_rate(&ra, id), contact_rate(&rb, id), v(id));
            if vb.abs() > STILL {
                continue;
            }
            let stuck_a = da.abs() <= STILL && contact_velocity(&a.omega0, id).abs() <= STILL;
            let stuck_b = db.abs() <= STILL;
            match (stuck_a, stuck_b) {
                (true, false) => ev.releases.push(b.t0),
                (false, true) => ev.captures.push(b.t0),
                (false, false) if da * db > 0.0 => ev.reversals.push(b.t0),
                _ => {}
            }
        }
    }
    ev
}

/// The record of `c`: its samples of the exact `omega'`, the end forces and its events.
pub fn record(c: &PeerCase) -> CaseRecord {
    let t = samples(c);
    let traj = event_driven::integrate(&c.scene, c.t_end);
    let omega = t.iter().map(|&t| traj.omega_at(t)).collect::<Vec<_>>();
    let chain = ChainRecord::of(&c.scene);
    CaseRecord {
        name: c.name.into(),
        note: c.note.into(),
        events: events(&traj, chain.compression),
        chain,
        t_end: c.t_end,
        sample_every: c.sample_every,
        time_steps: c.time_steps.clone(),
        samples: t,
        omega,
        reference: match &traj.outcome {
            Ok(()) => "ok".into(),
            Err(e) => e.to_string(),
        },
    }
}

/// `cases.json`: the time steps, the cases and the speed scene.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct CaseFile {
    /// The cases with their exact samples.
    pub cases: Vec<CaseRecord>,
    /// The speed scene.
    pub speed: SpeedScene,
}

/// The case file of the comparison (quick: the short cases, two time steps, 100 timed steps).
pub fn case_file(quick: bool, mut progress: impl FnMut(&str)) -> CaseFile {
    let cases = cases(quick)
        .iter()
        .map(|c| {
            let r = record(c);
            progress(&format!(
                "{}: reference {}, {} captures, {} releases, {} reversals",
                r.name,
                r.reference,
                r.events.captures.len(),
                r.events.releases.len(),
                r.events.reversals.len()
            ));
            r
        })
        .collect();
    CaseFile {
        cases,
        speed: speed_scene(quick),
    }
}
