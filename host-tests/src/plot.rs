//! Figures as SVG (plotters' SVG backend), written atomically.
//!
//! Units: a figure is laid out in output pixels (px). It is drawn `SCALE` times larger and
//! declared at its output size (the `viewBox` keeps the drawing), so coordinates, which
//! plotters rounds to whole drawing units, keep `1 / SCALE` px. Every curve is decimated to
//! that resolution before it is drawn ([`decimate`], tolerance `TOLERANCE` px). In any text,
//! `_X` and `_{XY}` are set as subscripts (`N_L`, `t′_{end}`), and `\_` is an underscore.

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// Drawing units per output pixel.
pub const SCALE: u32 = 4;
/// Largest distance, in output pixels, between a decimated curve and its samples.
pub const TOLERANCE: f64 = 0.25;

/// One curve: its legend label, its points, its style index ([`PALETTE`], [`stroke`]: a
/// cylinder or a stepper keeps one style in every figure) and optional labels drawn beside its
/// points (empty: none).
#[derive(Clone, Debug, Default)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// `(x, y)` in data units.
    pub points: Vec<(f64, f64)>,
    /// Style index: colour `PALETTE[style % 7]`, width and dash from [`stroke`].
    pub style: usize,
    /// A label per point (empty: no point labels).
    pub notes: Vec<String>,
}

impl Series {
    /// A curve without point labels.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>, style: usize) -> Self {
        Self {
            label: label.into(),
            points,
            style,
            notes: Vec::new(),
        }
    }
}

/// Title line (the figure and every physical parameter) and subtitle lines (numerics, units).
#[derive(Clone, Debug, Default)]
pub struct Heading {
    /// First line, large.
    pub title: String,
    /// Further lines, small and grey.
    pub subtitle: Vec<String>,
}

/// One panel of a column: a y axis and its curves (a legend when there are several).
#[derive(Clone, Debug, Default)]
pub struct Panel {
    /// Axis label.
    pub y_label: String,
    /// Curves.
    pub series: Vec<Series>,
    /// Share of the column's height (relative to the other panels).
    pub weight: u32,
    /// The y range (`None`: the curves' range and a margin).
    pub y_range: Option<(f64, f64)>,
}

/// Panels stacked over one time axis, under an optional heading.
#[derive(Clone, Debug, Default)]
pub struct Column {
    /// Heading above the column (empty: none).
    pub heading: String,
    /// Panels, top to bottom; the last carries the x axis label.
    pub panels: Vec<Panel>,
}

/// Okabe-Ito colours (safe for the common colour-vision deficiencies), without its yellow,
/// which does not show on white: series `k` always gets `PALETTE[k % 7]`, so cylinder `i` has
/// the same colour in every figure.
pub const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermillion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(230, 159, 0),   // orange
    RGBColor(0, 0, 0),       // black
];

/// Stroke of style `k`: its colour, a width in px that falls with `k` (3.5, 2.75, 2, 1.25, 1,
/// ...) and a dash for odd `k` (used where a panel has several curves), so that a curve drawn
/// on top of an earlier one leaves it visible on both sides.
pub fn stroke(k: usize) -> (RGBColor, f64, bool) {
    let width = (3.5 - 0.75 * k as f64).max(1.0);
    (PALETTE[k % PALETTE.len()], width, k % 2 == 1)
}

pub(crate) type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// A figure could not be drawn or written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The drawing library refused (its message).
    #[error("drawing: {0}")]
    Draw(String),
    /// The SVG file could not be written.
    #[error(transparent)]
    File(#[from] crate::files::FileError),
}

pub(crate) fn err(e: impl std::fmt::Display) -> PlotError {
    PlotError::Draw(e.to_string())
}

/// Drawing units for `v` px.
pub(crate) fn px(v: f64) -> u32 {
    (v * SCALE as f64).round() as u32
}

pub(crate) fn font(size: f64) -> TextStyle<'static> {
    ("sans-serif", px(size)).into()
}

/// A tick label with at most `digits` decimals and no negative zero.
pub(crate) fn tick(v: f64, digits: usize) -> String {
    let text = format!("{v:.digits$}");
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    };
    if text == "-0" {
        "0".into()
    } else {
        text
    }
}

/// A log-axis tick: `10⁻⁶`, or `2·10⁻⁶` off the powers of ten.
fn decade(v: f64) -> String {
    let text = format!("{v:.0e}");
    let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
    let sup: String = exponent
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            d => char::from_u32(0x2070 + d.to_digit(10).unwrap_or(0)).unwrap_or(d),
        })
        .collect();
    if mantissa == "1" {
        format!("10{sup}")
    } else {
        format!("{mantissa}·10{sup}")
    }
}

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

/// Sets `_X` and `_{XY}` in the text of `svg` (the content of its `<text>` elements) as
/// subscripts.
fn subscripts(svg: &str) -> String {
    let mut out = String::with_capacity(svg.len());
    let mut rest = svg;
    while let Some(open) = rest.find("<text") {
        let Some(body) = rest[open..].find('>').map(|k| open + k + 1) else {
            break;
        };
        let close = rest[body..]
            .find("</text>")
            .map_or(rest.len(), |k| body + k);
        out.push_str(&rest[..body]);
        out.push_str(&subscript_text(&rest[body..close]));
        rest = &rest[close..];
    }
    out.push_str(rest);
    out
}

fn subscript_text(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut chars = text.chars();
    while let Some(c) = chars.next() {
        if c == '\\' && chars.clone().next() == Some('_') {
            out.push(chars.next().unwrap_or('_'));
            continue;
        }
        if c != '_' {
            out.push(c);
            continue;
        }
        let mut group = String::new();
        match chars.next() {
            Some('{') => group.extend(chars.by_ref().take_while(|&c| c != '}')),
            Some(c) => group.push(c),
            None => {}
        }
        out.push_str("<tspan baseline-shift=\"sub\" font-size=\"75%\">");
        out.push_str(&group);
        out.push_str("</tspan>");
    }
    out
}

/// Draws a `w x h` px figure with `draw` and writes it to `path`.
pub(crate) fn render(
    path: &Path,
    (w, h): (u32, u32),
    draw: impl FnOnce(&Area) -> Result<(), PlotError>,
) -> Result<(), PlotError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w * SCALE, h * SCALE)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        draw(&root)?;
        root.present().map_err(err)?;
    }
    let svg = svg.replacen(
        &format!("<svg width=\"{}\" height=\"{}\"", w * SCALE, h * SCALE),
        &format!("<svg width=\"{w}\" height=\"{h}\""),
        1,
    );
    Ok(crate::files::write_atomic(
        path,
        subscripts(&svg).as_bytes(),
    )?)
}

/// One centred line of text at the top of `area`; returns the rest.
pub(crate) fn banner<'a>(
    area: &Area<'a>,
    text: &str,
    size: f64,
    grey: bool,
) -> Result<Area<'a>, PlotError> {
    let (top, rest) = area.split_vertically(px(1.6 * size));
    let (w, h) = top.dim_in_pixel();
    let colour = if grey { RGBColor(80, 80, 80) } else { BLACK };
    let style = font(size)
        .color(&colour)
        .pos(Pos::new(HPos::Center, VPos::Center));
    top.draw_text(text, &style, ((w / 2) as i32, (h / 2) as i32))
        .map_err(err)?;
    Ok(rest)
}

/// Title and subtitle font sizes, px; space above and below the heading, px.
const TITLE: f64 = 17.0;
const SUBTITLE: f64 = 12.5;
const ABOVE: f64 = 6.0;
const BELOW: f64 = 4.0;

/// Height of [`headed`]'s lines, px (a [`banner`] is 1.6 font sizes).
pub(crate) fn heading_height(heading: &Heading) -> u32 {
    let lines = 1.6 * (TITLE + SUBTITLE * heading.subtitle.len() as f64);
    (ABOVE + BELOW + lines).ceil() as u32
}

/// The heading's lines at the top of `root`; returns the rest.
pub(crate) fn headed<'a>(root: &Area<'a>, heading: &Heading) -> Result<Area<'a>, PlotError> {
    let root = root.margin(px(ABOVE), 0, 0, 0);
    let mut body = banner(&root, &heading.title, TITLE, false)?;
    for line in &heading.subtitle {
        body = banner(&body, line, SUBTITLE, true)?;
    }
    Ok(body.margin(px(BELOW), 0, 0, 0))
}

/// Smallest and largest `x` and `y` over `series` (a unit range where they coincide).
fn bounds<'a>(series: impl Iterator<Item = &'a Series>) -> ((f64, f64), (f64, f64)) {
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

fn column(area: &Area, col: &Column, x_label: &str) -> Result<(), PlotError> {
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

fn draw_panel(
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
fn curves<'a>(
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
const LEGEND_WIDTH: f64 = 70.0;

/// The legend width that `label` needs, px: its stroke sample and gaps (36 px), then 8 px per
/// character of the 13 px font and 5.5 px per subscript character (`_X`, `_{XY}`).
fn legend_width(label: &str) -> f64 {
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

/// A legend entry: label, stroke, dash, and whether it shows a point marker.
struct Entry {
    label: String,
    style: ShapeStyle,
    dashed: bool,
    marker: bool,
}

/// The stroke of `s` ([`stroke`]); dashed only where `several` curves share the panel.
fn entry(s: &Series, several: bool) -> Entry {
    let (colour, width, dashed) = stroke(s.style);
    Entry {
        label: s.label.clone(),
        style: colour.stroke_width(px(width)),
        dashed: dashed && several,
        marker: false,
    }
}

/// Legend entries in a row (`horizontal`) or a column, each a stroke sample then its label.
fn legend(area: &Area, entries: &[Entry], horizontal: bool) -> Result<(), PlotError> {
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
        if e.marker {
            let dot = ShapeStyle {
                filled: true,
                ..e.style
            };
            area.draw(&Circle::new((x + line / 2, y), px(4.0), dot))
                .map_err(err)?;
        }
        let style = font(13.0).pos(Pos::new(HPos::Left, VPos::Center));
        area.draw_text(&e.label, &style, (x + line + px(6.0) as i32, y))
            .map_err(err)?;
    }
    Ok(())
}

/// The paper's polar angle-time representation (Figs. 2, 9-11): one circle per cylinder,
/// laid out in rows of at most four; the distance from the centre is `t′ / t′_end`, the polar
/// angle (anticlockwise) is the rotation angle scaled so that a cylinder rolling with the
/// plane (`ω′ = 1`) for the whole run makes `turns` turns. `angles[i]` holds `(t′, θ′_i)`.
pub fn polar(
    path: &Path,
    heading: &Heading,
    t_end: f64,
    turns: f64,
    angles: &[Vec<(f64, f64)>],
) -> Result<(), PlotError> {
    let n = angles.len().max(1);
    let cols = n.min(4);
    let rows = n.div_ceil(cols);
    let size = (
        cols as u32 * 250 + 20,
        rows as u32 * 275 + heading_height(heading) + 10,
    );
    let scale = std::f64::consts::TAU * turns / t_end;
    render(path, size, |root| {
        let body = headed(root, heading)?;
        let areas = body
            .margin(0, 0, px(10.0), px(10.0))
            .split_evenly((rows, cols));
        for (i, (area, pts)) in areas.iter().zip(angles).enumerate() {
            let curve: Vec<(f64, f64)> = pts
                .iter()
                .map(|&(t, th)| {
                    let (r, phi) = (t / t_end, th * scale);
                    (r * phi.cos(), r * phi.sin())
                })
                .collect();
            let area = banner(area, &format!("cylinder {}", i + 1), 14.0, false)?;
            polar_panel(&area, &curve, PALETTE[i % PALETTE.len()])?;
        }
        Ok(())
    })
}

fn polar_panel(area: &Area, curve: &[(f64, f64)], colour: RGBColor) -> Result<(), PlotError> {
    let (w, h) = area.dim_in_pixel();
    let m = px(6.0);
    let (pw, ph) = (
        w.saturating_sub(2 * m) as f64,
        h.saturating_sub(2 * m) as f64,
    );
    // equal scales: a unit of radius is `unit` drawing units on both axes
    let unit = pw.min(ph) / 2.2;
    let (hx, hy) = (pw / unit / 2.0, ph / unit / 2.0);
    let mut chart = ChartBuilder::on(area)
        .margin(m)
        .build_cartesian_2d(-hx..hx, -hy..hy)
        .map_err(err)?;
    let ring = |r: f64| -> Vec<(f64, f64)> {
        (0..=180)
            .map(|j| {
                let a = j as f64 * std::f64::consts::TAU / 180.0;
                (r * a.cos(), r * a.sin())
            })
            .collect()
    };
    let grey = BLACK.mix(0.35).stroke_width(px(1.0));
    chart
        .draw_series(LineSeries::new(ring(1.0), grey))
        .map_err(err)?;
    chart
        .draw_series(DashedLineSeries::new(
            ring(0.5),
            px(4.0),
            px(4.0),
            BLACK.mix(0.25).stroke_width(px(1.0)),
        ))
        .map_err(err)?;
    chart
        .draw_series(LineSeries::new(
            [(0.0, 0.0), (1.0, 0.0)],
            BLACK.mix(0.25).stroke_width(px(1.0)),
        ))
        .map_err(err)?;
    let per_px = unit / SCALE as f64;
    chart
        .draw_series(LineSeries::new(
            decimate(curve, per_px, per_px, TOLERANCE),
            colour.stroke_width(px(1.5)),
        ))
        .map_err(err)?;
    Ok(())
}

/// A work-precision diagram: one log-log panel per scene, error against run time, under one
/// legend for all panels. Values at or below `floor` are drawn at `floor` (an exact result);
/// a series' `notes` label its points.
pub fn work_precision(
    path: &Path,
    heading: &Heading,
    panels: &[(String, Vec<Series>)],
    floor: f64,
) -> Result<(), PlotError> {
    let cols = 2usize;
    let rows = panels.len().div_ceil(cols).max(1);
    let size = (1200, 400 * rows as u32 + 90);
    render(path, size, |root| {
        let body = headed(root, heading)?;
        let mut entries: Vec<Entry> = Vec::new();
        for s in panels.iter().flat_map(|(_, s)| s) {
            if !entries.iter().any(|e| e.label == s.label) {
                let colour = PALETTE[s.style % PALETTE.len()];
                entries.push(Entry {
                    label: s.label.clone(),
                    style: colour.stroke_width(px(2.0)),
                    dashed: false,
                    marker: true,
                });
            }
        }
        let (strip, body) = body.split_vertically(px(28.0));
        legend(&strip, &entries, true)?;
        for (area, (title, series)) in body.split_evenly((rows, cols)).iter().zip(panels) {
            log_panel(area, title, series, floor)?;
        }
        Ok(())
    })
}

fn log_panel(area: &Area, title: &str, series: &[Series], floor: f64) -> Result<(), PlotError> {
    let clamped = |s: &Series| -> Vec<(f64, f64)> {
        s.points.iter().map(|&(x, y)| (x, y.max(floor))).collect()
    };
    let all: Vec<Series> = series
        .iter()
        .map(|s| Series::new("", clamped(s), 0))
        .collect();
    let ((x0, x1), (y0, y1)) = bounds(all.iter());
    let (x0, x1) = if x0 > 0.0 {
        (x0 / 2.0, x1 * 2.0)
    } else {
        (1e-6, 1.0)
    };
    let (y0, y1) = if y0 > 0.0 {
        (y0 / 5.0, y1 * 5.0)
    } else {
        (floor, 1.0)
    };
    let area = banner(area, title, 13.0, false)?;
    let mut chart = ChartBuilder::on(&area)
        .margin(px(8.0))
        .margin_right(px(20.0))
        .x_label_area_size(px(40.0))
        .y_label_area_size(px(70.0))
        .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("run time (s)")
        .set_all_tick_mark_size(px(4.0))
        .y_desc("time-averaged |ω′ − ω′_{exact}|")
        .label_style(font(12.0))
        .axis_desc_style(font(13.0))
        .axis_style(BLACK.stroke_width(px(1.0)))
        .bold_line_style(BLACK.mix(0.12).stroke_width(px(1.0)))
        .light_line_style(BLACK.mix(0.04).stroke_width(px(1.0)))
        .x_label_formatter(&|x| decade(*x))
        .y_label_formatter(&|y| decade(*y))
        .draw()
        .map_err(err)?;
    for s in series {
        let colour = PALETTE[s.style % PALETTE.len()];
        chart
            .draw_series(LineSeries::new(clamped(s), colour.stroke_width(px(2.0))))
            .map_err(err)?;
    }
    // points (and their labels) on top of every line
    let mut placed: Vec<(i32, i32, i32, i32)> = Vec::new();
    for s in series {
        let colour = PALETTE[s.style % PALETTE.len()];
        let pts = clamped(s);
        chart
            .draw_series(
                pts.iter()
                    .map(|&p| Circle::new(p, px(4.0), colour.filled())),
            )
            .map_err(err)?;
        let style = font(10.5)
            .color(&colour)
            .pos(Pos::new(HPos::Left, VPos::Bottom));
        // a label that would overlap one already drawn is left out (earlier series first)
        let mut shown = Vec::new();
        for (&p, note) in pts.iter().zip(&s.notes) {
            let (x, y) = chart.backend_coord(&p);
            let w = (0.6 * 10.5 * note.chars().count() as f64 * SCALE as f64) as i32;
            let b = (x + px(4.0) as i32, y - px(16.0) as i32, w, px(13.0) as i32);
            if placed.iter().any(|o| overlap(o, &b)) {
                continue;
            }
            placed.push(b);
            shown.push(
                EmptyElement::at(p)
                    + Text::new(
                        note.clone(),
                        (px(4.0) as i32, -(px(3.0) as i32)),
                        style.clone(),
                    ),
            );
        }
        chart.draw_series(shown).map_err(err)?;
    }
    Ok(())
}

/// Whether boxes `(x, y, width, height)` overlap.
fn overlap(a: &(i32, i32, i32, i32), b: &(i32, i32, i32, i32)) -> bool {
    a.0 < b.0 + b.2 && b.0 < a.0 + a.2 && a.1 < b.1 + b.3 && b.1 < a.1 + a.3
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Ticks print no negative zero and no trailing zeros; log ticks as powers of ten.
    #[test]
    fn ticks_have_no_negative_zero() {
        assert_eq!(tick(-0.0, 3), "0");
        assert_eq!(tick(-1e-4, 3), "0");
        assert_eq!(tick(-0.2, 3), "-0.2");
        assert_eq!(tick(1.0, 3), "1");
        assert_eq!(tick(12.5, 3), "12.5");
        assert_eq!(decade(1e-6), "10⁻⁶");
        assert_eq!(decade(2e-12), "2·10⁻¹²");
        assert_eq!(decade(1e3), "10³");
    }

    /// Every series gets its own stroke: the colour repeats only after 7, and neighbours differ
    /// in dash or width.
    #[test]
    fn strokes_tell_series_apart() {
        for k in 0..14 {
            let (a, b) = (stroke(k), stroke(k + 1));
            assert!(a.0 != b.0 && (a.1 != b.1 || a.2 != b.2), "{k}");
            assert_eq!(stroke(k).0, stroke(k + 7).0);
        }
    }

    /// A legend label's width counts what is drawn: 8 px a glyph, 5.5 px a subscript glyph
    /// (`_x` or `_{...}`, the braces not drawn), after 36 px of line sample and gap.
    #[test]
    fn legend_width_counts_drawn_glyphs() {
        assert_eq!(legend_width("ab"), 36.0 + 2.0 * 8.0);
        assert_eq!(legend_width("Θ_1"), 36.0 + 8.0 + 5.5);
        // "6,8,10" drawn as a subscript: six glyphs
        assert_eq!(legend_width("Θ_{6,8,10}"), 36.0 + 8.0 + 6.0 * 5.5);
        // a trailing '_' draws nothing
        assert_eq!(legend_width("x_"), 36.0 + 8.0);
    }

    /// Decimation keeps every sample within the tolerance of the kept polyline and drops what
    /// a straight run does not need.
    #[test]
    fn decimation_stays_within_tolerance() {
        let pts: Vec<(f64, f64)> = (0..5000)
            .map(|k| {
                let t = k as f64 / 5000.0;
                (t, (40.0 * t).sin())
            })
            .collect();
        let (sx, sy) = (800.0, 200.0);
        let kept = decimate(&pts, sx, sy, TOLERANCE);
        assert!(kept.len() < pts.len() / 5, "{}", kept.len());
        // distance of every sample to the kept polyline, in px
        for &(x, y) in &pts {
            let j = kept.partition_point(|q| q.0 <= x).clamp(1, kept.len() - 1);
            let (a, b) = (kept[j - 1], kept[j]);
            let (dx, dy) = ((b.0 - a.0) * sx, (b.1 - a.1) * sy);
            let d = (((x - a.0) * sx) * dy - ((y - a.1) * sy) * dx).abs() / dx.hypot(dy);
            assert!(d <= TOLERANCE + 1e-9, "{x}: {d}");
        }
        assert_eq!(decimate(&pts[..2], sx, sy, TOLERANCE), pts[..2].to_vec());
    }

    /// `_X` and `_{XY}` in text become subscripts; markup outside text is left alone.
    #[test]
    fn subscripts_only_in_text() {
        let svg = "<svg a_b=\"1\"><text x=\"1\">\nN_L + t′_{end} fig7\\_1.4\n</text><line a_b=\"2\"/></svg>";
        let out = subscripts(svg);
        assert!(out.contains("N<tspan baseline-shift=\"sub\" font-size=\"75%\">L</tspan> + t′<tspan baseline-shift=\"sub\" font-size=\"75%\">end</tspan> fig7_1.4"), "{out}");
        assert!(
            out.contains("<svg a_b=\"1\">") && out.contains("<line a_b=\"2\"/>"),
            "{out}"
        );
    }
}
