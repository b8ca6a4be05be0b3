//! Line figures: columns of stacked panels over one x axis, curves decimated to `1 / SCALE` px
//! (tolerance `TOLERANCE` px), and legends that do not hide a curve.

use super::style::{
    err, font, px, stroke, tick, Area, Column, Heading, Marker, Panel, PlotError, Series, SCALE,
    TOLERANCE,
};
use super::text::{banner, headed, render};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// Ramer-Douglas-Peucker: the fewest of `pts` (first and last always) whose polyline stays
/// within `tol` of every sample, distances measured after scaling x by `sx` and y by `sy`
/// (px per data unit).
pub fn decimate(pts: &[(f64, f64)], sx: f64, sy: f64, tol: f64) -> Vec<(f64, f64)> {
    if pts.len() < 3 {
        return pts.to_vec();
    }
    let p = |i: usize| (pts[i].0 * sx, pts[i].1 * sy);
    let mut keep = vec![false; pts.len()];
    keep[0] = true;
    keep[pts.len() - 1] = true;
    let mut stack = vec![(0, pts.len() - 1)];
    while let Some((a, b)) = stack.pop() {
        let ((ax, ay), (bx, by)) = (p(a), p(b));
        let (dx, dy) = (bx - ax, by - ay);
        let len = dx.hypot(dy);
        let (mut worst, mut at) = (0.0, a);
        for i in a + 1..b {
            let (x, y) = p(i);
            let d = if len > 0.0 {
                ((x - ax) * dy - (y - ay) * dx).abs() / len
            } else {
                (x - ax).hypot(y - ay)
            };
            if d > worst {
                (worst, at) = (d, i);
            }
        }
        if worst > tol {
            keep[at] = true;
            stack.push((a, at));
            stack.push((at, b));
        }
    }
    pts.iter()
        .zip(keep)
        .filter_map(|(q, k)| k.then_some(*q))
        .collect()
}

/// Smallest and largest `x` and `y` over `series` (a unit range where they coincide).
pub(super) fn bounds<'a>(series: impl Iterator<Item = &'a Series>) -> ((f64, f64), (f64, f64)) {
    let mut b = (
        (f64::INFINITY, f64::NEG_INFINITY),
        (f64::INFINITY, f64::NEG_INFINITY),
    );
    for &(x, y) in series.flat_map(|s| &s.points) {
        b.0 = (b.0 .0.min(x), b.0 .1.max(x));
        b.1 = (b.1 .0.min(y), b.1 .1.max(y));
    }
    for r in [&mut b.0, &mut b.1] {
        if !r.0.is_finite() {
            *r = (0.0, 1.0);
        } else if r.0.partial_cmp(&r.1) != Some(core::cmp::Ordering::Less) {
            *r = (r.0 - 0.5, r.0 + 0.5);
        }
    }
    b
}

/// The y range of `series` with a margin of 6 % at each end (the default of a [`Panel`]).
pub fn padded_y_range(series: &[Series]) -> (f64, f64) {
    let (_, (y0, y1)) = bounds(series.iter());
    let pad = 0.06 * (y1 - y0);
    (y0 - pad, y1 + pad)
}

/// Line figure: `columns` side by side under `heading`, each a stack of panels over one x
/// axis (`x_label`), `size` px.
pub fn lines(
    path: &Path,
    heading: &Heading,
    x_label: &str,
    columns: &[Column],
    size: (u32, u32),
) -> Result<(), PlotError> {
    render(path, size, |root| {
        let body = headed(root, heading)?;
        let areas = body.split_evenly((1, columns.len().max(1)));
        for (area, col) in areas.iter().zip(columns) {
            column(area, col, x_label)?;
        }
        Ok(())
    })
}

pub(super) fn column(area: &Area, col: &Column, x_label: &str) -> Result<(), PlotError> {
    let area = if col.heading.is_empty() {
        area.clone()
    } else {
        banner(area, &col.heading, 14.0, false)?
    };
    let total: u32 = col.panels.iter().map(|p| p.weight.max(1)).sum();
    let (_, h) = area.dim_in_pixel();
    let mut cuts = Vec::new();
    let mut acc = 0;
    for p in col.panels.iter().take(col.panels.len().saturating_sub(1)) {
        acc += p.weight.max(1);
        cuts.push((h as u64 * acc as u64 / total as u64) as i32);
    }
    let parts = area.split_by_breakpoints([] as [i32; 0], cuts);
    let (x, _) = bounds(col.panels.iter().flat_map(|p| &p.series));
    // one legend width for the column, so that its panels' x axes line up
    let key = col
        .panels
        .iter()
        .flat_map(|p| &p.series)
        .map(|s| legend_width(&s.label))
        .fold(LEGEND_WIDTH, f64::max);
    for (k, (part, panel)) in parts.iter().zip(&col.panels).enumerate() {
        let label = (k + 1 == col.panels.len()).then_some(x_label);
        draw_panel(part, panel, x, label, key)?;
    }
    Ok(())
}

pub(super) fn draw_panel(
    area: &Area,
    panel: &Panel,
    (x0, x1): (f64, f64),
    x_label: Option<&str>,
    key_width: f64,
) -> Result<(), PlotError> {
    // the legend, where there is one, goes right of the axes: it hides no curve
    let (w, _) = area.dim_in_pixel();
    let (area, key) = area.split_horizontally(w - px(key_width));
    if panel.series.len() > 1 {
        let entries: Vec<Entry> = panel.series.iter().map(|s| entry(s, true)).collect();
        legend(&key, &entries, false)?;
    }
    let (y0, y1) = panel
        .y_range
        .unwrap_or_else(|| padded_y_range(&panel.series));
    let mut chart = ChartBuilder::on(&area)
        .margin(px(8.0))
        .margin_right(px(10.0))
        .x_label_area_size(px(if x_label.is_some() { 42.0 } else { 4.0 }))
        .y_label_area_size(px(64.0))
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    let (_, ph) = chart.plotting_area().dim_in_pixel();
    let mut mesh = chart.configure_mesh();
    mesh.y_desc(panel.y_label.as_str())
        .set_all_tick_mark_size(px(4.0))
        .label_style(font(12.0))
        .axis_desc_style(font(14.0))
        .axis_style(BLACK.stroke_width(px(1.0)))
        .bold_line_style(BLACK.mix(0.12).stroke_width(px(1.0)))
        .light_line_style(BLACK.mix(0.04).stroke_width(px(1.0)))
        .y_labels((ph / px(45.0)).max(3) as usize)
        .y_label_formatter(&|v| tick(*v, 3));
    // time ticks are printed under the last panel of a column only
    let ticks = |v: &f64| tick(*v, 3);
    let none = |_: &f64| String::new();
    if let Some(l) = x_label {
        mesh.x_desc(l).x_label_formatter(&ticks);
    } else {
        mesh.x_label_formatter(&none);
    }
    mesh.draw().map_err(err)?;
    curves(&mut chart, &panel.series)
}

/// Draws `series` on a linear chart, decimated to its resolution, with a legend when there
/// are several.
pub(super) fn curves<'a>(
    chart: &mut ChartContext<'a, SVGBackend<'a>, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    series: &[Series],
) -> Result<(), PlotError> {
    let (pw, ph) = chart.plotting_area().dim_in_pixel();
    let (xr, yr) = (chart.x_range(), chart.y_range());
    let sx = pw as f64 / SCALE as f64 / (xr.end - xr.start);
    let sy = ph as f64 / SCALE as f64 / (yr.end - yr.start);
    for s in series {
        let e = entry(s, series.len() > 1);
        let pts = decimate(&s.points, sx, sy, TOLERANCE);
        if e.dashed {
            chart.draw_series(DashedLineSeries::new(pts, px(9.0), px(5.0), e.style))
        } else {
            chart.draw_series(LineSeries::new(pts, e.style))
        }
        .map_err(err)?;
    }
    Ok(())
}

/// Width of the legend column right of a panel, px (at least; wider for longer labels).
pub(super) const LEGEND_WIDTH: f64 = 70.0;

/// The legend width that `label` needs, px: its stroke sample and gaps (36 px), then 8 px per
/// character of the 13 px font and 5.5 px per subscript character (`_X`, `_{XY}`).
pub(super) fn legend_width(label: &str) -> f64 {
    let (mut width, mut chars) = (36.0, label.chars().peekable());
    while let Some(c) = chars.next() {
        match c {
            '_' if chars.peek() == Some(&'{') => {
                chars.next();
                for d in chars.by_ref() {
                    if d == '}' {
                        break;
                    }
                    width += 5.5;
                }
            }
            '_' => width += if chars.next().is_some() { 5.5 } else { 0.0 },
            _ => width += 8.0,
        }
    }
    width
}

/// A legend entry: label, stroke, dash, and the point marker it shows (if any).
pub(super) struct Entry {
    pub(super) label: String,
    pub(super) style: ShapeStyle,
    pub(super) dashed: bool,
    pub(super) marker: Option<Marker>,
}

/// The stroke of `s` ([`stroke`]); dashed only where `several` curves share the panel.
pub(super) fn entry(s: &Series, several: bool) -> Entry {
    let (colour, width, dashed) = stroke(s.style);
    Entry {
        label: s.label.clone(),
        style: colour.stroke_width(px(width)),
        dashed: dashed && several,
        marker: None,
    }
}

/// A marker of shape `m` centred at `(x, y)` (drawing units), some 8 px across.
pub(super) fn draw_marker(
    area: &Area,
    (x, y): (i32, i32),
    m: Marker,
    style: ShapeStyle,
) -> Result<(), PlotError> {
    let r = px(4.0) as i32;
    match m {
        Marker::Circle => area.draw(&Circle::new((x, y), r as u32, style)),
        Marker::Square => {
            let q = r * 7 / 8;
            area.draw(&Rectangle::new([(x - q, y - q), (x + q, y + q)], style))
        }
        Marker::Triangle => area.draw(&Polygon::new(
            vec![
                (x, y - r * 5 / 4),
                (x + r * 9 / 8, y + r * 3 / 4),
                (x - r * 9 / 8, y + r * 3 / 4),
            ],
            style,
        )),
        Marker::Diamond => area.draw(&Polygon::new(
            vec![
                (x, y - r * 5 / 4),
                (x + r, y),
                (x, y + r * 5 / 4),
                (x - r, y),
            ],
            style,
        )),
    }
    .map_err(err)
}

/// Legend entries in a row (`horizontal`) or a column, each a stroke sample then its label.
pub(super) fn legend(area: &Area, entries: &[Entry], horizontal: bool) -> Result<(), PlotError> {
    let (w, h) = area.dim_in_pixel();
    let n = entries.len().max(1) as i32;
    let line = px(24.0) as i32;
    for (k, e) in entries.iter().enumerate() {
        let k = k as i32;
        let (x, y) = if horizontal {
            (k * w as i32 / n + w as i32 / (4 * n), h as i32 / 2)
        } else {
            (px(6.0) as i32, px(24.0) as i32 + k * px(20.0) as i32)
        };
        if e.dashed {
            let half = line / 2 - px(1.5) as i32;
            area.draw(&PathElement::new(vec![(x, y), (x + half, y)], e.style))
                .map_err(err)?;
            area.draw(&PathElement::new(
                vec![(x + line - half, y), (x + line, y)],
                e.style,
            ))
            .map_err(err)?;
        } else {
            area.draw(&PathElement::new(vec![(x, y), (x + line, y)], e.style))
                .map_err(err)?;
        }
        if let Some(m) = e.marker {
            let dot = ShapeStyle {
                filled: true,
                ..e.style
            };
            draw_marker(area, (x + line / 2, y), m, dot)?;
        }
        let style = font(13.0).pos(Pos::new(HPos::Left, VPos::Center));
        area.draw_text(&e.label, &style, (x + line + px(6.0) as i32, y))
            .map_err(err)?;
    }
    Ok(())
}
