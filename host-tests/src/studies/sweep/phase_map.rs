//! The phase diagram of a sweep: heat maps of `L_1` (`l1.svg`, one colour per length, the
//! oracle's boundaries drawn over it) and of `T'_trans` (`t_trans.svg`, logarithmic colour
//! scale where it spans more than a decade), with one cell per grid point. A point without a
//! value (no steady state by `t'_end`, or a failed run) is grey. With one axis the map is one
//! row of cells.

use super::boundaries::{boundaries, Segment};
use super::table::Record;
use super::{Spec, Values};
use crate::plot::{banner, err, font, headed, px, render, tick, Area, Heading, PlotError};
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Colour of a point without a value.
const MISSING: RGBColor = RGBColor(200, 200, 200);
/// Colour of a failed point.
const FAILED: RGBColor = RGBColor(110, 110, 110);

/// Writes `l1.svg` and, for a constant drive, `t_trans.svg` into `dir` (nothing without
/// axes); returns their paths.
pub fn write(
    dir: &Path,
    spec: &Spec,
    rows: &BTreeMap<usize, Record>,
) -> Result<Vec<PathBuf>, PlotError> {
    let axes = spec.axes();
    if axes.is_empty() {
        return Ok(Vec::new());
    }
    let lines = boundaries(spec);
    let failed: Vec<bool> = (0..spec.points())
        .map(|p| rows.get(&p).is_some_and(|r| r.failed))
        .collect();
    let l = spec.cylinders;
    let l1: Vec<Option<f64>> = (0..spec.points())
        .map(|p| rows.get(&p).and_then(|r| r.l1).map(|x| x as f64))
        .collect();
    let what = if spec.random() {
        "most frequent phase-I length L_1 under the random drive"
    } else {
        "steady patterns: phase-I length L_1 (leading cylinders rolling, ω′ = +1)"
    };
    let key = Key::Discrete { max: l };
    let mut written = vec![dir.join("l1.svg")];
    let map = Map {
        spec,
        values: &l1,
        failed: &failed,
        key,
        lines: &lines,
    };
    map.draw(&written[0], &heading(spec, what))?;
    if !spec.random() {
        let t: Vec<Option<f64>> = (0..spec.points())
            .map(|p| rows.get(&p).and_then(|r| r.t_trans))
            .collect();
        let key = Key::continuous(&t);
        let path = dir.join("t_trans.svg");
        let map = Map {
            spec,
            values: &t,
            failed: &failed,
            key,
            lines: &lines,
        };
        map.draw(
            &path,
            &heading(
                spec,
                "transition time T′_{trans} from rest to the steady state",
            ),
        )?;
        written.push(path);
    }
    Ok(written)
}

/// The title (the quantity, `L` and the fixed parameters) and the numerics.
fn heading(spec: &Spec, what: &str) -> Heading {
    let fixed: Vec<String> = spec
        .values
        .iter()
        .filter_map(|(p, v)| match v {
            Values::Fixed(x) => Some(format!("{} = {x}", p.symbol())),
            Values::Axis { .. } => None,
        })
        .collect();
    let mut sub = vec![format!("L = {}, {}", spec.cylinders, fixed.join(", "))];
    let mut numerics = format!(
        "from rest, stick-capturing stepper, dt′ = {}, t′ ≤ {}",
        spec.dt, spec.t_end
    );
    if spec.random() {
        numerics.push_str(&format!(", {} realisations", spec.realisations));
    }
    sub.push(numerics);
    if !spec.random() {
        sub.push("lines: the oracle's boundaries between the patterns it predicts from rest (Sec. III B), drawn where it predicts them".into());
    }
    Heading {
        title: what.into(),
        subtitle: sub,
    }
}

/// How values map to colours.
#[derive(Clone, Copy, Debug)]
enum Key {
    /// Whole numbers `0 ..= max`, one colour each.
    Discrete { max: usize },
    /// `lo ..= hi`, on a log scale when `log`.
    Continuous { lo: f64, hi: f64, log: bool },
}

impl Key {
    fn continuous(values: &[Option<f64>]) -> Key {
        let present = values.iter().flatten().copied().filter(|x| x.is_finite());
        let (lo, hi) = present.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
        if !lo.is_finite() {
            return Key::Continuous {
                lo: 0.0,
                hi: 1.0,
                log: false,
            };
        }
        let log = lo > 0.0 && hi / lo > 10.0;
        let (lo, hi) = if hi > lo {
            (lo, hi)
        } else {
            (lo - 0.5, hi + 0.5)
        };
        Key::Continuous { lo, hi, log }
    }

    /// Position `0..=1` of `x` on the scale.
    fn unit(&self, x: f64) -> f64 {
        let u = match *self {
            Key::Discrete { max } => x / max.max(1) as f64,
            Key::Continuous { lo, hi, log: true } => (x / lo).ln() / (hi / lo).ln(),
            Key::Continuous { lo, hi, .. } => (x - lo) / (hi - lo),
        };
        u.clamp(0.0, 1.0)
    }

    fn colour(&self, x: f64) -> RGBColor {
        ViridisRGB::get_color_normalized(self.unit(x), 0.0, 1.0)
    }
}

/// One heat map: a value per point (`None`: grey), its key, and the oracle's lines.
struct Map<'a> {
    spec: &'a Spec,
    values: &'a [Option<f64>],
    failed: &'a [bool],
    key: Key,
    lines: &'a [Segment],
}

/// Range of an axis with half a cell beyond its end points.
fn cell_range(v: &Values) -> (f64, f64, f64) {
    let (a, b) = v.range();
    let half = (b - a) / (2.0 * (v.count() - 1).max(1) as f64);
    (a - half, b + half, 2.0 * half)
}

impl Map<'_> {
    fn draw(&self, path: &Path, heading: &Heading) -> Result<(), PlotError> {
        let two = self.spec.axes().len() == 2;
        let size = if two { (900, 700) } else { (900, 330) };
        render(path, size, |root| {
            let body = headed(root, heading)?;
            let (w, _) = body.dim_in_pixel();
            let (chart, key) = body.split_horizontally(w - px(190.0));
            self.chart(&chart)?;
            self.legend(&key)
        })
    }

    fn chart(&self, area: &Area) -> Result<(), PlotError> {
        let axes = self.spec.axes();
        let (x0, x1, dx) = cell_range(&axes[0].1);
        let (y0, y1, dy, y_label) = match axes.get(1) {
            Some((p, v)) => {
                let (a, b, d) = cell_range(v);
                (a, b, d, p.label())
            }
            None => (-0.5, 0.5, 1.0, String::new()),
        };
        let mut chart = ChartBuilder::on(area)
            .margin(px(10.0))
            .x_label_area_size(px(46.0))
            .y_label_area_size(px(if axes.len() == 2 { 70.0 } else { 10.0 }))
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(err)?;
        let ticks = |v: &f64| tick(*v, 3);
        let none = |_: &f64| String::new();
        let mut mesh = chart.configure_mesh();
        mesh.disable_mesh()
            .x_desc(axes[0].0.label())
            .y_desc(y_label)
            .label_style(font(13.0))
            .axis_desc_style(font(15.0))
            .set_all_tick_mark_size(px(4.0))
            .axis_style(BLACK.stroke_width(px(1.0)))
            .x_label_formatter(&ticks);
        if axes.len() == 2 {
            mesh.y_label_formatter(&ticks);
        } else {
            mesh.y_labels(0).y_label_formatter(&none);
        }
        mesh.draw().map_err(err)?;
        // two drawing units in data units: each cell reaches that far into its neighbours,
        // so that no seam shows between cells after rounding
        let (pw, ph) = chart.plotting_area().dim_in_pixel();
        let (ux, uy) = (2.0 * (x1 - x0) / pw as f64, 2.0 * (y1 - y0) / ph as f64);
        for (p, v) in self.values.iter().enumerate() {
            let k = self.spec.indices(p);
            let x = axes[0].1.at(k[0]);
            let y = axes.get(1).map_or(0.0, |(_, yv)| yv.at(k[1]));
            let colour = match v {
                Some(v) => self.key.colour(*v),
                None if self.failed[p] => FAILED,
                None => MISSING,
            };
            let (hx, hy) = (dx / 2.0 + ux, dy / 2.0 + uy);
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(x - hx, y - hy), (x + hx, y + hy)],
                    colour.filled(),
                )))
                .map_err(err)?;
        }
        let halo = WHITE.stroke_width(px(3.5));
        let line = BLACK.stroke_width(px(1.6));
        for style in [halo, line] {
            chart
                .draw_series(
                    self.lines
                        .iter()
                        .map(|s| PathElement::new(s.to_vec(), style)),
                )
                .map_err(err)?;
        }
        Ok(())
    }

    /// The colour key right of the map, then the grey swatches and the oracle's line.
    fn legend(&self, area: &Area) -> Result<(), PlotError> {
        let area = area.margin(px(16.0), px(10.0), px(8.0), px(8.0));
        let title = match self.key {
            Key::Discrete { .. } => "L_1",
            Key::Continuous { log: true, .. } => "T′_{trans}  (log scale)",
            Key::Continuous { .. } => "T′_{trans}",
        };
        let area = banner(&area, title, 15.0, false)?;
        let (_, h) = area.dim_in_pixel();
        let text = font(13.0).pos(Pos::new(HPos::Left, VPos::Center));
        let bar_h = (h as f64 * 0.62) as i32;
        let (x, w) = (px(6.0) as i32, px(22.0) as i32);
        let y_of = |u: f64| bar_h - (u * bar_h as f64) as i32;
        match self.key {
            Key::Discrete { max } => {
                let n = max + 1;
                let every = n.div_ceil(12);
                for k in 0..n {
                    let (top, bottom) =
                        (y_of((k + 1) as f64 / n as f64), y_of(k as f64 / n as f64));
                    let colour =
                        ViridisRGB::get_color_normalized(k as f64 / max.max(1) as f64, 0.0, 1.0);
                    area.draw(&Rectangle::new(
                        [(x, top), (x + w, bottom)],
                        colour.filled(),
                    ))
                    .map_err(err)?;
                    if k % every == 0 || k == max {
                        area.draw_text(
                            &k.to_string(),
                            &text,
                            (x + w + px(6.0) as i32, (top + bottom) / 2),
                        )
                        .map_err(err)?;
                    }
                }
            }
            Key::Continuous { lo, hi, log } => {
                let steps = 64;
                for s in 0..steps {
                    let (u0, u1) = (s as f64 / steps as f64, (s + 1) as f64 / steps as f64);
                    let colour = ViridisRGB::get_color_normalized((u0 + u1) / 2.0, 0.0, 1.0);
                    area.draw(&Rectangle::new(
                        [(x, y_of(u1) - px(1.0) as i32), (x + w, y_of(u0))], // 1 px overlap: no seam
                        colour.filled(),
                    ))
                    .map_err(err)?;
                }
                for v in scale_ticks(lo, hi, log) {
                    let y = y_of(self.key.unit(v));
                    area.draw(&PathElement::new(
                        vec![(x + w, y), (x + w + px(4.0) as i32, y)],
                        BLACK.stroke_width(px(1.0)),
                    ))
                    .map_err(err)?;
                    area.draw_text(&tick(v, 3), &text, (x + w + px(8.0) as i32, y))
                        .map_err(err)?;
                }
            }
        }
        let mut y = bar_h + px(26.0) as i32;
        let mut swatch = |colour: RGBColor, label: &str| -> Result<(), PlotError> {
            let half = px(8.0) as i32;
            area.draw(&Rectangle::new(
                [(x, y - half), (x + w, y + half)],
                colour.filled(),
            ))
            .map_err(err)?;
            area.draw_text(label, &text, (x + w + px(6.0) as i32, y))
                .map_err(err)?;
            y += px(22.0) as i32;
            Ok(())
        };
        if self
            .values
            .iter()
            .zip(self.failed)
            .any(|(v, f)| v.is_none() && !f)
        {
            swatch(
                MISSING,
                if self.spec.random() {
                    "no value"
                } else {
                    "not steady by t′_{end}"
                },
            )?;
        }
        if self.failed.iter().any(|&f| f) {
            swatch(FAILED, "run failed")?;
        }
        if !self.lines.is_empty() {
            for style in [WHITE.stroke_width(px(3.5)), BLACK.stroke_width(px(1.6))] {
                area.draw(&PathElement::new(vec![(x, y), (x + w, y)], style))
                    .map_err(err)?;
            }
            area.draw_text("oracle: boundary", &text, (x + w + px(6.0) as i32, y))
                .map_err(err)?;
        }
        Ok(())
    }
}

/// Tick values of a colour scale: 1-2-5 steps on a log scale, about five on a linear one.
fn scale_ticks(lo: f64, hi: f64, log: bool) -> Vec<f64> {
    if log {
        let mut out = Vec::new();
        let mut decade = 10f64.powf(lo.log10().floor());
        while decade <= hi {
            for m in [1.0, 2.0, 5.0] {
                let v = m * decade;
                if v >= lo && v <= hi {
                    out.push(v);
                }
            }
            decade *= 10.0;
        }
        return out;
    }
    let raw = (hi - lo) / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(raw);
    let mut v = (lo / step).ceil() * step;
    let mut out = Vec::new();
    while v <= hi + 1e-9 * step {
        out.push(v);
        v += step;
    }
    out
}
