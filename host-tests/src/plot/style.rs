//! What a figure is made of and how it looks: series, panels, columns and headings (sizes in
//! output px, drawn `SCALE` times larger), the palette and strokes, tick labels, and why a
//! figure failed.

use plotters::coord::Shift;
use plotters::prelude::*;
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
    /// The shape of its point markers, where a figure draws them.
    pub marker: Marker,
}

/// The shape of a series' point markers (a work-precision figure gives each engine its own).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Marker {
    /// A filled circle (the default).
    #[default]
    Circle,
    /// A filled square.
    Square,
    /// A filled triangle, apex up.
    Triangle,
    /// A filled diamond.
    Diamond,
}

impl Series {
    /// A curve without point labels.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>, style: usize) -> Self {
        Self {
            label: label.into(),
            points,
            style,
            notes: Vec::new(),
            marker: Marker::Circle,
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
#[non_exhaustive]
pub enum PlotError {
    /// The drawing library refused (its message).
    #[error("drawing: {0}")]
    Draw(String),
    /// The SVG file could not be written.
    #[error(transparent)]
    File(#[from] crate::run::files::FileError),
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
pub(super) fn decade(v: f64) -> String {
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
