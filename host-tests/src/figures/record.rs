//! A recorded run of a figure: its samples (reduced units: `omega'` of `v_p / R`, forces of
//! `m g`, time of `v_p / g`), its summary, its panels, and the least-squares slope of a
//! window of points.

use super::table::FigureError;
use crate::plot;
use crate::run::record::{csv_header, csv_row, run, write_csv_atomic, RunError, Sample, Summary};
use crate::run::{Drive, Scene};
use rollchain::Compression;
use std::path::Path;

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
pub fn record(scene: Scene, points: u64) -> Result<Recorded, FigureError> {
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
    pub(super) fn omega_panel(&self, cylinders: impl Iterator<Item = usize>) -> plot::Panel {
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
    pub(super) fn drive_panel(&self) -> Result<Option<plot::Panel>, FigureError> {
        if !matches!(self.scene.drive, Drive::Cosine { .. }) {
            return Ok(None);
        }
        let drive = self.scene.drive.schedule()?;
        let points = self.samples.iter().map(|s| (s.t, drive.at(s.t))).collect();
        Ok(Some(plot::Panel {
            y_label: format!("{} (m g)", self.scene.controlled_force()),
            series: vec![plot::Series::new("drive", points, 6)],
            weight: 1,
            y_range: None,
        }))
    }
    /// A column of `ω′_i` for `cylinders` over the drive.
    pub(super) fn column(
        &self,
        heading: String,
        cylinders: impl Iterator<Item = usize>,
    ) -> Result<plot::Column, FigureError> {
        let mut panels = vec![self.omega_panel(cylinders)];
        panels.extend(self.drive_panel()?);
        Ok(plot::Column { heading, panels })
    }
    pub(super) fn write(&self, out: &Path, name: &str, figure: &str) -> Result<(), FigureError> {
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
    pub(super) fn write_polar(
        &self,
        out: &Path,
        name: &str,
        figure: &str,
    ) -> Result<(), FigureError> {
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
pub(super) const SHARED_PANEL: usize = 4;

/// The time axis of every line figure.
pub(super) const T_LABEL: &str = "t′ = t g / v_p";

/// Figure heading: `figure: parameters`, then the numerics and reduced units, then `extra`.
pub(super) fn heading(figure: &str, s: &Scene, extra: Vec<String>) -> plot::Heading {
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

/// `n` in Unicode subscript digits (cylinder numbers in labels: `ω′₁₂`).
pub(super) fn subscript(n: usize) -> String {
    n.to_string()
        .chars()
        .map(|c| char::from_u32(0x2080 + c.to_digit(10).unwrap_or(0)).unwrap_or(c))
        .collect()
}
