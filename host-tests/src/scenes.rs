//! The paper's numerical figures (Sec. III C, Figs. 5-11) as runnable scenes, each with CSV,
//! SVG and a table of measured against analytic values.
//!
//! Where the scan does not give a value, the choice is stated here: Fig. 5 starts from
//! `omega' = -1`; Figs. 5-6 use `dt' = 0.005`; Fig. 8's three frequencies are
//! `2 pi nu = 0.02` (given, Fig. 9), `0.2` (period near the transition time of Fig. 7) and
//! `2.0`; `mu = 0.4` where the paper leaves it unstated (Fig. 5, where it plays no role).

use crate::files::{write_atomic, FileError};
use crate::oracle;
use crate::plot;
use crate::run::{csv_header, csv_row, run, write_csv_atomic, RunError, Sample, Summary};
use crate::sim::Scene;
use rollchain::{Compression, Control};
use std::fmt::Write as _;
use std::path::Path;

/// Why a scene could not be reproduced.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// A run failed.
    #[error(transparent)]
    Run(#[from] crate::run::RunError),
    /// A scene could not be built.
    #[error(transparent)]
    Build(#[from] crate::sim::BuildError),
    /// A step was refused.
    #[error(transparent)]
    Step(#[from] rollchain::StepError),
    /// A closed form is undefined for the scene.
    #[error(transparent)]
    Oracle(#[from] oracle::OracleError),
    /// A figure could not be drawn or written.
    #[error(transparent)]
    Plot(#[from] plot::PlotError),
    /// A file could not be written.
    #[error(transparent)]
    File(#[from] FileError),
    /// A kernel parameter was rejected.
    #[error(transparent)]
    Param(#[from] rollchain::ParamError),
    /// The run did not give what the scene needs (no samples, no prediction).
    #[error("{scene}: {what}")]
    Unexpected {
        /// The scene.
        scene: &'static str,
        /// What is missing.
        what: &'static str,
    },
}

/// One line of a scene's table.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Figure and case.
    pub scene: String,
    /// What is compared.
    pub quantity: String,
    /// Simulation.
    pub measured: String,
    /// Closed form or the paper's statement.
    pub analytic: String,
    /// `|measured - analytic|` where both are numbers.
    pub error: Option<f64>,
}

fn num_row(scene: &str, quantity: &str, measured: f64, analytic: f64) -> Row {
    Row {
        scene: scene.into(),
        quantity: quantity.into(),
        measured: format!("{measured:.6}"),
        analytic: format!("{analytic:.6}"),
        error: Some((measured - analytic).abs()),
    }
}

fn text_row(scene: &str, quantity: &str, measured: &str, analytic: &str) -> Row {
    Row {
        scene: scene.into(),
        quantity: quantity.into(),
        measured: measured.into(),
        analytic: analytic.into(),
        error: None,
    }
}

/// Least-squares slope of `y` against `x`.
pub fn slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
    let (mx, my) = (sx / n, sy / n);
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for &(x, y) in points {
        sxy += (x - mx) * (y - my);
        sxx += (x - mx) * (x - mx);
    }
    sxy / sxx
}

/// A recorded run.
pub struct Recorded {
    /// The scene.
    pub scene: Scene,
    /// Samples every `every` steps.
    pub samples: Vec<Sample>,
    /// Summary.
    pub summary: Summary,
}

/// Runs a scene, keeping about `points` samples.
pub fn record(scene: Scene, points: u64) -> Result<Recorded, SceneError> {
    let every = (scene.steps / points.max(1)).max(1);
    Ok(record_every(scene, every, false)?)
}

/// Runs a scene, keeping a sample every `every` steps, with its forces when `forces`.
pub fn record_every(scene: Scene, every: u64, forces: bool) -> Result<Recorded, RunError> {
    let mut samples = Vec::new();
    let summary = run(&scene, every, forces, |s| samples.push(s.clone()))?;
    Ok(Recorded {
        scene,
        samples,
        summary,
    })
}

impl Recorded {
    /// `(t', omega'_i)` of cylinder `i` (0-based).
    pub fn omega_series(&self, i: usize) -> Vec<(f64, f64)> {
        self.samples.iter().map(|s| (s.t, s.omega[i])).collect()
    }
    /// The largest normal force of the recorded forces (m g; 0 without forces).
    pub fn n_max(&self) -> f64 {
        self.samples
            .iter()
            .filter_map(|s| s.forces.as_ref())
            .flat_map(|f| f.normal.iter().copied())
            .fold(0.0, f64::max)
    }
    /// Panel of `ω′_i` for the 0-based `cylinders` (style `i`: one colour per cylinder in
    /// every figure).
    fn omega_panel(&self, cylinders: impl Iterator<Item = usize>) -> plot::Panel {
        let series: Vec<plot::Series> = cylinders
            .map(|i| plot::Series::new(format!("ω′{}", subscript(i + 1)), self.omega_series(i), i))
            .collect();
        let y_label = match series.as_slice() {
            [one] => format!("{} = ω{} R / v_p", one.label, &one.label["ω′".len()..]),
            _ => "ω′ = ω R / v_p".into(),
        };
        plot::Panel {
            y_label,
            series,
            weight: 3,
            y_range: None,
        }
    }
    /// The drive `C(t′)` as a panel (none for a constant compression).
    fn drive_panel(&self) -> Result<Option<plot::Panel>, SceneError> {
        if self.scene.amplitude == 0.0 {
            return Ok(None);
        }
        let drive = self.scene.drive()?;
        let points = self.samples.iter().map(|s| (s.t, drive.at(s.t))).collect();
        Ok(Some(plot::Panel {
            y_label: format!("{} (m g)", self.scene.controlled_force()),
            series: vec![plot::Series::new("drive", points, 6)],
            weight: 1,
            y_range: None,
        }))
    }
    /// A column of `ω′_i` for `cylinders` over the drive.
    fn column(
        &self,
        heading: String,
        cylinders: impl Iterator<Item = usize>,
    ) -> Result<plot::Column, SceneError> {
        let mut panels = vec![self.omega_panel(cylinders)];
        panels.extend(self.drive_panel()?);
        Ok(plot::Column { heading, panels })
    }
    fn write(&self, out: &Path, name: &str, figure: &str) -> Result<(), SceneError> {
        let rows: Vec<Vec<f64>> = self.samples.iter().map(csv_row).collect();
        write_csv_atomic(
            &out.join(format!("{name}.csv")),
            &csv_header(self.scene.cylinders, false),
            &rows,
        )?;
        let l = self.scene.cylinders;
        let column = if l <= SHARED_PANEL {
            self.column(String::new(), 0..l)?
        } else {
            // one panel per cylinder: identical curves (cylinders 4, 6, 8 of Fig. 10) hide
            // nothing, and on one scale
            let all = self.omega_panel(0..l);
            let range = plot::padded_y_range(&all.series);
            let mut panels: Vec<plot::Panel> = all
                .series
                .into_iter()
                .map(|s| plot::Panel {
                    y_label: s.label.clone(),
                    series: vec![s],
                    weight: 2,
                    y_range: Some(range),
                })
                .collect();
            // the last panel also holds the time axis
            panels.extend(self.drive_panel()?.map(|p| plot::Panel { weight: 3, ..p }));
            plot::Column {
                heading: String::new(),
                panels,
            }
        };
        let height = match column.panels.len() {
            1 => 560,
            2 => 700,
            n => 160 + 90 * n as u32,
        };
        let path = out.join(format!("{name}.svg"));
        let heading = heading(figure, &self.scene, Vec::new());
        Ok(plot::lines(
            &path,
            &heading,
            T_LABEL,
            &[column],
            (960, height),
        )?)
    }
    fn write_polar(&self, out: &Path, name: &str, figure: &str) -> Result<(), SceneError> {
        let angles: Vec<Vec<(f64, f64)>> = (0..self.scene.cylinders)
            .map(|i| self.samples.iter().map(|s| (s.t, s.theta[i])).collect())
            .collect();
        let t_end = self.summary.t_end;
        let turns = 4.0;
        let note = vec![
            format!(
                "radius t′ / t′_{{end}} (t′_{{end}} = {t_end:.0}); polar angle 2π·{turns} θ′ / t′_{{end}} anticlockwise, θ′ = ∫ω′ dt′: \
                 {turns} turns when rolling with the plane (ω′ = 1)"
            ),
            "grey circles: t′ = t′_{end} (solid), t′_{end} / 2 (dashed); grey ray: θ′ = 0".into(),
        ];
        let path = out.join(format!("{name}_polar.svg"));
        let heading = heading(figure, &self.scene, note);
        Ok(plot::polar(&path, &heading, t_end, turns, &angles)?)
    }
}

/// Largest chain whose `ω′_i` share one panel; longer chains get one panel per cylinder.
const SHARED_PANEL: usize = 4;

/// The time axis of every line figure.
const T_LABEL: &str = "t′ = t g / v_p";

/// Figure heading: `figure: parameters`, then the numerics and reduced units, then `extra`.
fn heading(figure: &str, s: &Scene, extra: Vec<String>) -> plot::Heading {
    let mut subtitle = vec![format!(
        "{}; reduced units: t′ = t g / v_p, ω′ = ω R / v_p, forces in m g",
        s.numerics()
    )];
    subtitle.extend(extra);
    plot::Heading {
        title: format!("{figure}: {}", s.parameters()),
        subtitle,
    }
}

/// Fig. 5: one cylinder, `N_0 + N_1 = 4`, `mu' = 0.3`, from `omega' = -1`.
pub fn fig5_scene() -> Scene {
    let mut s = Scene::new(1, 0.4, 0.3, 4.0, 0.005, 2000);
    s.omega0 = vec![-1.0];
    s
}

/// Fig. 6: two cylinders, `N_0 + N_L = 4`, `mu = 0.4`, `mu' = 0.3`, from rest.
pub fn fig6_scene() -> Scene {
    Scene::new(2, 0.4, 0.3, 4.0, 0.005, 3000)
}

/// Fig. 7: four cylinders at total compression `c` (1.4 or 1.6), `dt' = 0.01`, from rest.
pub fn fig7_scene(c: f64) -> Scene {
    Scene::new(4, 0.4, 0.3, c, 0.01, 6000)
}

/// Fig. 8: four cylinders, `mean + 0.2 cos(w t')`, `dt' = 0.015`, five periods (at least
/// 300 time units).
pub fn fig8_scene(mean: f64, w: f64) -> Scene {
    let t_end = (5.0 * std::f64::consts::TAU / w).max(300.0);
    let mut s = Scene::new(4, 0.4, 0.3, mean, 0.015, (t_end / 0.015).round() as u64);
    s.amplitude = 0.2;
    s.angular_frequency = w;
    s
}

/// Figs. 10 and 11: eight cylinders, `mu = mu' = 0.2`, `1.8 + 0.1 cos(w t')`, `dt' = 0.033`,
/// `5e5` steps.
pub fn fig10_scene(w: f64) -> Scene {
    let mut s = Scene::new(8, 0.2, 0.2, 1.8, 0.033, 500_000);
    s.amplitude = 0.1;
    s.angular_frequency = w;
    s
}

/// Predicted pattern from rest at constant compression `c`.
fn pattern_at(s: &Scene, c: f64) -> Option<String> {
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
        let c = s.compression + s.amplitude * (s.angular_frequency * t).cos();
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

fn fig5(out: &Path, rows: &mut Vec<Row>) -> Result<(), SceneError> {
    let r = record(fig5_scene(), 2000)?;
    r.write(out, "fig5", "Fig. 5")?;
    let s = &r.scene;
    let before: Vec<(f64, f64)> = r
        .omega_series(0)
        .into_iter()
        .take_while(|p| p.1 < 1.0)
        .collect();
    let &(t1, w1) = before.last().ok_or(SceneError::Unexpected {
        scene: "fig5",
        what: "no spin-up samples",
    })?;
    rows.push(num_row(
        "fig5",
        "spin-up slope d omega'/dt'",
        (w1 + 1.0) / t1,
        oracle::one_cylinder_accel(s.mu_plane, 0.0, 4.0, -1.0),
    ));
    rows.push(num_row(
        "fig5",
        "locked omega' (mean of last 10 %)",
        r.summary.omega_mean[0],
        1.0,
    ));
    Ok(())
}

fn fig6(out: &Path, rows: &mut Vec<Row>) -> Result<(), SceneError> {
    let r = record(fig6_scene(), 3000)?;
    r.write(out, "fig6", "Fig. 6")?;
    let window: Vec<(f64, f64)> = r
        .omega_series(0)
        .into_iter()
        .filter(|p| p.1 > 0.3 && p.1 < 0.8)
        .collect();
    rows.push(num_row(
        "fig6",
        "collective slope d omega'_1/dt'",
        slope(&window),
        oracle::two_cylinder_accel(0.3),
    ));
    rows.push(text_row(
        "fig6",
        "steady pattern",
        &r.summary.pattern,
        &pattern_at(&r.scene, 4.0).unwrap_or_default(),
    ));
    Ok(())
}

fn fig7(out: &Path, rows: &mut Vec<Row>) -> Result<(), SceneError> {
    for (c, paper) in [(1.4, "++-+"), (1.6, "+-+-")] {
        let r = record(fig7_scene(c), 3000)?;
        let name = format!("fig7_{}", if c < 1.5 { "1.4" } else { "1.6" });
        r.write(out, &name, "Fig. 7")?;
        let pred = oracle::steady_pattern(4, &r.scene.coefficients(), Control::Total, c)?.ok_or(
            SceneError::Unexpected {
                scene: "fig7",
                what: "no prediction",
            },
        )?;
        let window: Vec<(f64, f64)> = r
            .omega_series(1)
            .into_iter()
            .filter(|p| p.1.abs() > 0.2 && p.1.abs() < 0.8)
            .collect();
        rows.push(text_row(
            &name,
            "steady pattern (paper / oracle)",
            &r.summary.pattern,
            &format!("{paper} / {}", pred.pattern),
        ));
        rows.push(num_row(
            &name,
            "array acceleration d omega'_2/dt', Eq. (17)",
            slope(&window),
            pred.transient.accel,
        ));
    }
    Ok(())
}

fn fig8(out: &Path, rows: &mut Vec<Row>) -> Result<(), SceneError> {
    for mean in [1.5, 1.58] {
        let mut columns = Vec::new();
        let mut title = None;
        for w in [0.02, 0.2, 2.0] {
            let r = record(fig8_scene(mean, w), 4000)?;
            let name = format!("fig8_{mean}_w{w}");
            let t_from = std::f64::consts::TAU / w;
            let tail: Vec<&Sample> = r.samples.iter().filter(|s| s.t >= t_from).collect();
            let frac = tail.iter().filter(|s| s.omega[1] > 0.0).count() as f64 / tail.len() as f64;
            let qs = (quasi_static_mean(&r.scene, t_from)[1] + 1.0) / 2.0;
            let dominant = pattern_at(&r.scene, mean).unwrap_or_default();
            rows.push(Row {
                scene: name.clone(),
                quantity: "time fraction omega'_2 > 0 (quasi-static / dominant at mean)".into(),
                measured: format!("{frac:.3}"),
                analytic: format!(
                    "{qs:.3} / {}",
                    if dominant.chars().nth(1) == Some('+') {
                        "1"
                    } else {
                        "0"
                    }
                ),
                error: None,
            });
            let rows_csv: Vec<Vec<f64>> = r.samples.iter().map(csv_row).collect();
            write_csv_atomic(
                &out.join(format!("{name}.csv")),
                &csv_header(4, false),
                &rows_csv,
            )?;
            columns.push(r.column(format!("2πν = {w}"), 1..2)?);
            if mean == 1.58 && w == 0.02 {
                r.write_polar(out, "fig9", "Fig. 9")?;
            }
            // one title for the three frequencies
            let mut h = heading("Fig. 8", &r.scene, Vec::new());
            h.title = h.title.replace(&format!("cos({w} t′)"), "cos(2πν t′)");
            title = Some(h);
        }
        plot::lines(
            &out.join(format!("fig8_{mean}.svg")),
            &title.unwrap_or_default(),
            T_LABEL,
            &columns,
            (1380, 640),
        )?;
    }
    Ok(())
}

/// `n` in Unicode subscript digits (cylinder numbers in labels: `ω′₁₂`).
fn subscript(n: usize) -> String {
    n.to_string()
        .chars()
        .map(|c| char::from_u32(0x2080 + c.to_digit(10).unwrap_or(0)).unwrap_or(c))
        .collect()
}

/// Rotation pattern of `omega'`: the sign of each cylinder's rotation (`+`, `-`, `0`).
fn sign_pattern(omega: &[f64]) -> String {
    omega
        .iter()
        .map(|&w| match w.partial_cmp(&0.0) {
            Some(core::cmp::Ordering::Greater) => '+',
            Some(core::cmp::Ordering::Less) => '-',
            _ => '0',
        })
        .collect()
}

/// Per rotation pattern: the fraction of the run's samples in it, and the fraction of the
/// same instants at which the oracle's quasi-static pattern ([`oracle::rolling_pattern`] at
/// `C(t')`) is it. Sorted by quasi-static fraction, then measured.
pub fn pattern_fractions(r: &Recorded) -> Vec<(String, f64, f64)> {
    let s = &r.scene;
    let n = r.samples.len() as f64;
    let mut table: Vec<(String, f64, f64)> = Vec::new();
    let mut add = |p: String, measured: f64, qs: f64| match table.iter_mut().find(|e| e.0 == p) {
        Some(e) => {
            e.1 += measured;
            e.2 += qs;
        }
        None => table.push((p, measured, qs)),
    };
    for smp in &r.samples {
        add(sign_pattern(&smp.omega), 1.0 / n, 0.0);
        let c = s.compression + s.amplitude * (s.angular_frequency * smp.t).cos();
        if let Ok(Some(p)) = oracle::rolling_pattern(s.cylinders, &s.coefficients(), s.control, c) {
            add(p.pattern, 0.0, 1.0 / n);
        }
    }
    table.sort_by(|a, b| b.2.total_cmp(&a.2).then(b.1.total_cmp(&a.1)));
    table
}

/// Time the chain takes, at constant compression `c` (stick-capturing stepper, dt' = 0.1),
/// to go from the rotation pattern `from` (as `+-1`) to `to`; `None` if not within `t_max`.
pub fn switch_time(
    s: &Scene,
    from: &str,
    to: &str,
    c: f64,
    t_max: f64,
) -> Result<Option<f64>, SceneError> {
    let mut q = s.clone();
    q.amplitude = 0.0;
    q.angular_frequency = 0.0;
    q.compression = c;
    q.dt = 0.1;
    q.steps = 0;
    q.omega0 = from
        .chars()
        .map(|ch| if ch == '+' { 1.0 } else { -1.0 })
        .collect();
    q.stepper = crate::sim::StepperChoice::Implicit;
    let mut chain = crate::sim::build(&q)?;
    while chain.time() < t_max {
        chain.step(None)?;
        if sign_pattern(chain.omega()) == to {
            return Ok(Some(chain.time()));
        }
    }
    Ok(None)
}

/// Figs. 10 and 11. Rows: the mean `omega'_i` against the quasi-static expectation (an error
/// only where the chain follows it, Fig. 11); per rotation pattern, the fraction of time the
/// chain spends in it against the quasi-static fraction; and, for each quasi-static pattern the
/// chain never reaches, why: the time the switch takes at the drive's extreme compression
/// against the time per period the drive spends where that pattern is predicted.
fn fig10_11(out: &Path, rows: &mut Vec<Row>, w: f64, name: &str) -> Result<(), SceneError> {
    let r = record(fig10_scene(w), 5000)?;
    let figure = format!("Fig. {}", &name[3..]);
    r.write_polar(out, name, &figure)?;
    r.write(out, name, &figure)?;
    let t_end = r.summary.t_end;
    let measured: Vec<f64> = r.summary.theta.iter().map(|th| th / t_end).collect();
    let qs = quasi_static_mean(&r.scene, 0.0);
    let fractions = pattern_fractions(&r);
    // The chain follows the quasi-static sequence when it spends, in every pattern, the
    // predicted fraction of the time to within FOLLOWS (5 % of a period); only then is the
    // quasi-static mean the expectation, and its distance an error.
    const FOLLOWS: f64 = 0.05;
    let follows = fractions.iter().all(|(_, m, q)| (m - q).abs() <= FOLLOWS);
    for i in 0..8 {
        let quantity = format!("mean omega'_{} (quasi-static)", i + 1);
        let mut row = num_row(name, &quantity, measured[i], qs[i]);
        if !follows {
            row.error = None;
        }
        rows.push(row);
    }
    for (p, m, q) in &fractions {
        if *m >= 0.01 || *q > 0.0 {
            rows.push(text_row(
                name,
                &format!("time fraction in rotation pattern {p} (measured / quasi-static)"),
                &format!("{m:.3}"),
                &format!("{q:.3}"),
            ));
        }
    }
    let dominant = fractions
        .iter()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|e| e.0.clone())
        .unwrap_or_default();
    let period = std::f64::consts::TAU / w;
    let s = &r.scene;
    for (p, _, q) in fractions.iter().filter(|e| e.2 > 0.0 && e.0 != dominant) {
        // the extreme of the drive at which `p` is predicted
        let extreme = [s.compression + s.amplitude, s.compression - s.amplitude]
            .into_iter()
            .find(|&c| {
                oracle::rolling_pattern(s.cylinders, &s.coefficients(), s.control, c)
                    .ok()
                    .flatten()
                    .is_some_and(|x| &x.pattern == p)
            });
        if let Some(c) = extreme {
            let t = switch_time(s, &dominant, p, c, 10.0 * period)?;
            rows.push(text_row(
                name,
                &format!("switch {dominant} -> {p} at constant C = {c:.3} (drive extreme): time taken / time per period with {p} predicted"),
                &t.map_or("never".into(), |t| format!("t' = {t:.0}")),
                &format!("{:.0}", q * period),
            ));
        }
    }
    Ok(())
}

/// Mean of each force over the samples (every sample must carry forces).
fn mean_forces(samples: &[Sample], pick: impl Fn(&crate::sim::DynForces) -> &Vec<f64>) -> Vec<f64> {
    let n = samples.len() as f64;
    let mut acc: Vec<f64> = Vec::new();
    for f in samples.iter().filter_map(|s| s.forces.as_ref()) {
        let v = pick(f);
        acc.resize(v.len(), 0.0);
        for (a, x) in acc.iter_mut().zip(v) {
            *a += x / n;
        }
    }
    acc
}

/// Largest `|measured - exact|` over pairs.
fn max_error(
    mut pairs: impl Iterator<Item = Result<(f64, f64), oracle::OracleError>>,
) -> Result<f64, SceneError> {
    let max = pairs.try_fold(0.0, |m, p| p.map(|(a, b)| f64::max(m, (a - b).abs())))?;
    Ok(max)
}

/// The oracle's closed forms against the kernel, off the paper's figures: Eq. (14), the
/// one-cylinder rate with wall friction, Eqs. (17)-(18) on a counter-rotating array, the
/// phase-I force growth and the phase-I length.
fn checks(rows: &mut Vec<Row>) -> Result<(), SceneError> {
    check_eq14(rows)?;
    check_one_cylinder(rows)?;
    check_counter_rotating(rows)?;
    check_phase1_growth(rows)?;
    check_phase1_length(rows)
}

/// Eq. (14): all contacts sliding forward, every interior cylinder at `4 (T_{i-1} - T*)`.
fn check_eq14(rows: &mut Vec<Row>) -> Result<(), SceneError> {
    let mut s = Scene::new(8, 0.2, 0.3, 2.6, 0.01, 0);
    s.omega0 = vec![0.5; 8];
    let f = crate::sim::build(&s)?.forces()?;
    rows.push(num_row(
        "checks",
        "Eq. (14): max abs(a_i - 4 (T_{i-1} - T*)), L = 8, mu = 0.2, mu' = 0.3, all sliding",
        oracle::eq14_residual(s.mu, s.mu_plane, &f.tangential, &f.accel),
        0.0,
    ));
    Ok(())
}

/// One cylinder between rough walls, rotating backwards.
fn check_one_cylinder(rows: &mut Vec<Row>) -> Result<(), SceneError> {
    let mut s = Scene::new(1, 0.4, 0.3, 1.0, 0.001, 400);
    s.mu_wall = 0.2;
    s.omega0 = vec![-0.5];
    let r = record(s, 400)?;
    let no_samples = SceneError::Unexpected {
        scene: "checks",
        what: "no samples",
    };
    let &(t1, w1) = r.omega_series(0).last().ok_or(no_samples)?;
    rows.push(num_row(
        "checks",
        "one cylinder, mu'' = 0.2, C = 1: d omega'/dt' for omega' < 0",
        (w1 + 0.5) / t1,
        oracle::one_cylinder_accel(0.3, 0.2, 1.0, -1.0),
    ));
    Ok(())
}

/// A counter-rotating array from the left wall to the right wall: Eqs. (17), (18).
fn check_counter_rotating(rows: &mut Vec<Row>) -> Result<(), SceneError> {
    let l = 5;
    let mut s = Scene::new(l, 0.4, 0.2, 1.5, 0.002, 0);
    let tr = oracle::two_phase(l, &s.coefficients(), s.control, 1.5, 0)?;
    if !(tr.array_sticks && tr.admissible) {
        return Err(SceneError::Unexpected {
            scene: "checks",
            what: "the array scene does not stick",
        });
    }
    let accel = oracle::counter_rotating_accel(s.mu_plane, l, 0.0, 0.0)?;
    s.steps = (0.4 / accel.abs() / s.dt) as u64;
    s.omega0 = (0..l)
        .map(|i| if i % 2 == 0 { 0.3 } else { -0.3 })
        .collect();
    let mut samples = Vec::new();
    crate::run::run(&s, 1, true, |x| samples.push(x.clone()))?;
    let (ta, wa) = (samples[0].t, samples[0].omega[0]);
    let last = samples.last().ok_or(SceneError::Unexpected {
        scene: "checks",
        what: "no samples",
    })?;
    rows.push(num_row(
        "checks",
        "Eq. (17): array of 5, mu = 0.4, mu' = 0.2, C = 1.5, d omega'_1/dt'",
        (last.omega[0] - wa) / (last.t - ta),
        accel,
    ));
    let mean_t = mean_forces(&samples, |f| &f.tangential);
    let err = max_error((1..l).map(|k| {
        oracle::counter_rotating_tangential(s.mu_plane, l, 0.0, 0.0, k)
            .map(|exact| (mean_t[k], exact))
    }))?;
    rows.push(num_row(
        "checks",
        "Eq. (18): same array, max abs(<T_k> - T_k), time-averaged",
        err,
        0.0,
    ));
    Ok(())
}

/// Phase-I growth in a steady state: L = 8, mu = mu' = 0.2, C = 1.7 (pattern ++++-+-+).
fn check_phase1_growth(rows: &mut Vec<Row>) -> Result<(), SceneError> {
    let s = Scene::new(8, 0.2, 0.2, 1.7, 0.005, 200_000);
    let mut samples = Vec::new();
    let summary = crate::run::run(&s, s.steps, false, |_| {})?;
    let mut tail = s.clone();
    tail.omega0 = summary.omega.clone();
    tail.steps = 40_000;
    crate::run::run(&tail, 1, true, |x| samples.push(x.clone()))?;
    let mean_t = mean_forces(&samples, |f| &f.tangential);
    let mean_n = mean_forces(&samples, |f| &f.normal);
    let err = max_error((1..=3).map(|i| {
        oracle::phase1_tangential(s.mu, 0.0, mean_n[0], i).map(|exact| (mean_t[i], exact))
    }))?;
    rows.push(num_row(
        "checks",
        "phase-I growth: L = 8, C = 1.7, max over i <= 3 of abs(<T_i> - q^(i-1) T_1)",
        err,
        0.0,
    ));
    let predicted = oracle::rolling_pattern(8, &s.coefficients(), s.control, 1.7)?;
    rows.push(text_row(
        "checks",
        "phase-I growth: steady pattern (longest self-consistent phase I)",
        &summary.pattern,
        &predicted.map(|p| p.pattern).unwrap_or_default(),
    ));
    Ok(())
}

/// Phase-I length: Fig. 7 at 1.4, the transient phase I measured at t' = 15 (stick-capturing
/// stepper: a cylinder in phase I rolls with the plane exactly, omega' = 1).
fn check_phase1_length(rows: &mut Vec<Row>) -> Result<(), SceneError> {
    let transient =
        Scene::new(4, 0.4, 0.3, 1.4, 0.01, 1500).with_stepper(crate::sim::StepperChoice::Implicit);
    let mut chain = crate::sim::build(&transient)?;
    for _ in 0..transient.steps {
        chain.step(None)?;
    }
    let l1 = chain.omega().iter().take_while(|&&w| w == 1.0).count();
    let c = transient.coefficients();
    let tr = oracle::two_phase(4, &c, rollchain::Control::Total, 1.4, 1)?;
    let x = oracle::phase1_bound(&c, tr.normal[0])?;
    let predicted = oracle::phase1_length(&c, tr.normal[0], 4)?;
    rows.push(text_row(
        "checks",
        "phase-I length, Fig. 7 at 1.4: X < L1 <= X + 1 (printed: L1 <= X)",
        &format!("L1 = {l1} (at t' = 15)"),
        &format!("X = {x:.4}, floor(X) + 1 = {predicted}"),
    ));
    Ok(())
}

/// A figure of the paper (or the `checks` rows, or everything) as `rollchain scene` names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum SceneName {
    /// Fig. 5: one cylinder spinning up from -1.
    Fig5,
    /// Fig. 6: two cylinders, the counter-rotating pair.
    Fig6,
    /// Fig. 7: four cylinders at total 1.4 and 1.6.
    Fig7,
    /// Fig. 8: four cylinders under a cosine drive, three frequencies (with Fig. 9's polar plot).
    Fig8,
    /// Fig. 9: the polar angle-time plot of Fig. 8's slow drive (runs fig8).
    Fig9,
    /// Fig. 10: eight cylinders, 1.8 + 0.1 cos(0.005 t').
    Fig10,
    /// Fig. 11: eight cylinders, 1.8 + 0.1 cos(0.001 t').
    Fig11,
    /// The closed forms off the paper's figures (table rows only, no CSV or SVG).
    Checks,
    /// Everything above.
    All,
}

type Figure = fn(&Path, &mut Vec<Row>) -> Result<(), SceneError>;

/// The figures, by name: what each of `rollchain scene NAME` runs.
const FIGURES: [(SceneName, Figure); 7] = [
    (SceneName::Fig5, fig5),
    (SceneName::Fig6, fig6),
    (SceneName::Fig7, fig7),
    (SceneName::Fig8, fig8),
    (SceneName::Fig10, |out, rows| {
        fig10_11(out, rows, 5e-3, "fig10")
    }),
    (SceneName::Fig11, |out, rows| {
        fig10_11(out, rows, 1e-3, "fig11")
    }),
    (SceneName::Checks, |_, rows| checks(rows)),
];

impl SceneName {
    /// The name on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            SceneName::Fig5 => "fig5",
            SceneName::Fig6 => "fig6",
            SceneName::Fig7 => "fig7",
            SceneName::Fig8 => "fig8",
            SceneName::Fig9 => "fig9",
            SceneName::Fig10 => "fig10",
            SceneName::Fig11 => "fig11",
            SceneName::Checks => "checks",
            SceneName::All => "all",
        }
    }
    fn runs(self, figure: SceneName) -> bool {
        self == SceneName::All
            || self == figure
            || (self == SceneName::Fig9 && figure == SceneName::Fig8)
    }
}

/// Runs one figure (or `all`) into `out`, prints the table on standard output, writes it as
/// `table_NAME.md`, and reports on standard error what it wrote. `progress(name)` is called
/// before each figure.
pub fn run_named(
    name: SceneName,
    out: &Path,
    mut progress: impl FnMut(&str),
) -> Result<(), SceneError> {
    std::fs::create_dir_all(out).map_err(|e| FileError::new(out, e))?;
    let mut rows = Vec::new();
    for (figure, f) in FIGURES.iter().filter(|(fig, _)| name.runs(*fig)) {
        progress(figure.as_str());
        f(out, &mut rows)?;
    }
    let table = markdown(&rows);
    print!("{table}");
    let path = out.join(format!("table_{}.md", name.as_str()));
    write_atomic(&path, table.as_bytes())?;
    let files = if name == SceneName::Checks {
        String::new()
    } else {
        "CSV and SVG files and ".into()
    };
    eprintln!(
        "wrote {files}{} to {}",
        path.file_name().unwrap_or_default().to_string_lossy(),
        out.display()
    );
    Ok(())
}

/// The rows as a markdown table.
pub fn markdown(rows: &[Row]) -> String {
    let mut s =
        String::from("| scene | quantity | measured | analytic | error |\n|---|---|---|---|---|\n");
    for r in rows {
        let e = r.error.map(|e| format!("{e:.2e}")).unwrap_or_default();
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} |",
            r.scene, r.quantity, r.measured, r.analytic, e
        );
    }
    s
}
