//! SVG plots (plotters, SVG backend), written atomically.

use plotters::prelude::*;
use std::path::Path;

/// One curve: label and points.
pub type Series = (String, Vec<(f64, f64)>);

fn write_atomic(path: &Path, text: &str) -> Result<(), String> {
    let tmp = path.with_extension("svg.partial");
    std::fs::write(&tmp, text).map_err(|e| format!("{}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| format!("{}: {e}", path.display()))
}

fn bounds(series: &[Series]) -> (f64, f64, f64, f64) {
    let mut b = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (_, pts) in series {
        for &(x, y) in pts {
            b.0 = b.0.min(x);
            b.1 = b.1.max(x);
            b.2 = b.2.min(y);
            b.3 = b.3.max(y);
        }
    }
    if b.0.partial_cmp(&b.1) != Some(core::cmp::Ordering::Less) {
        b.1 = b.0 + 1.0;
    }
    if b.2.partial_cmp(&b.3) != Some(core::cmp::Ordering::Less) {
        b.3 = b.2 + 1.0;
    }
    b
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

/// Stroke of series `k`: its colour, and a width that falls with `k` (4, 3, 2, 1, 1, ...)
/// while odd series are dashed, so that a curve drawn on top of an earlier one leaves it
/// visible on both sides.
fn stroke(k: usize) -> (RGBColor, u32, bool) {
    let width = 4u32.saturating_sub(k as u32).max(1);
    (PALETTE[k % PALETTE.len()], width, k % 2 == 1)
}

/// A tick label with at most `digits` decimals and no negative zero.
fn tick(v: f64, digits: usize) -> String {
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

/// A line plot of `series` (e.g. `ω′` against `t′`).
pub fn lines(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<(), String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (x0, x1, y0, y1) = bounds(series);
        let pad = 0.05 * (y1 - y0);
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(55)
            .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .x_label_formatter(&|v| tick(*v, 3))
            .y_label_formatter(&|v| tick(*v, 3))
            .draw()
            .map_err(|e| e.to_string())?;
        for (k, (label, pts)) in series.iter().enumerate() {
            let (color, width, dashed) = stroke(k);
            let style = color.stroke_width(width);
            let drawn = if dashed {
                chart.draw_series(DashedLineSeries::new(pts.iter().copied(), 9, 6, style))
            } else {
                chart.draw_series(LineSeries::new(pts.iter().copied(), style))
            };
            drawn
                .map_err(|e| e.to_string())?
                .label(label.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 22, y)], color.stroke_width(width))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    write_atomic(path, &svg)
}

/// The paper's polar angle-time representation (Figs. 2, 9-11): one circle per cylinder, the
/// distance from its centre is `t' / t_max`, the polar angle is the rotation angle scaled so
/// that a cylinder rolling at `omega' = 1` for the whole run makes `turns` turns.
/// `angles[i]` holds `(t', theta'_i)`.
pub fn polar(
    path: &Path,
    title: &str,
    t_max: f64,
    turns: f64,
    angles: &[Vec<(f64, f64)>],
) -> Result<(), String> {
    let scale = 2.0 * std::f64::consts::PI * turns / t_max;
    let series: Vec<Series> = angles
        .iter()
        .enumerate()
        .map(|(i, pts)| {
            let cx = 2.4 * i as f64;
            let curve = pts
                .iter()
                .map(|&(t, th)| {
                    let r = t / t_max;
                    let phi = th * scale;
                    (cx + r * phi.cos(), r * phi.sin())
                })
                .collect();
            (format!("cylinder {}", i + 1), curve)
        })
        .collect();
    let mut svg = String::new();
    {
        let n = angles.len().max(1) as f64;
        // equal scales on both axes: each cylinder's panel is 2.4 x 2.4 units
        let panel = (1800.0 / n).clamp(60.0, 200.0);
        let width = (panel * n) as u32 + 20;
        let height = panel as u32 + 50;
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 16))
            .margin(10)
            .build_cartesian_2d(-1.2..(2.4 * (n - 1.0) + 1.2), -1.2..1.2)
            .map_err(|e| e.to_string())?;
        for (k, (_, pts)) in series.iter().enumerate() {
            let cx = 2.4 * k as f64;
            let circle: Vec<(f64, f64)> = (0..=90)
                .map(|j| {
                    let a = j as f64 * std::f64::consts::TAU / 90.0;
                    (cx + a.cos(), a.sin())
                })
                .collect();
            chart
                .draw_series(LineSeries::new(circle, BLACK.mix(0.3)))
                .map_err(|e| e.to_string())?;
            chart
                .draw_series(LineSeries::new(
                    pts.iter().copied(),
                    Palette99::pick(k).stroke_width(1),
                ))
                .map_err(|e| e.to_string())?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    write_atomic(path, &svg)
}

/// A work-precision diagram: one log-log panel per scene (title, curves), error against run
/// time. Values at or below `floor` are drawn at `floor` (an exact result).
pub fn work_precision(
    path: &Path,
    panels: &[(String, Vec<Series>)],
    floor: f64,
) -> Result<(), String> {
    let mut svg = String::new();
    {
        let cols = 2usize;
        let rows = panels.len().div_ceil(cols).max(1);
        let root = SVGBackend::with_string(&mut svg, (1100, 380 * rows as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let areas = root.split_evenly((rows, cols));
        let mut names: Vec<&str> = Vec::new();
        for (label, _) in panels.iter().flat_map(|(_, s)| s) {
            if !names.contains(&label.as_str()) {
                names.push(label);
            }
        }
        for (area, (title, series)) in areas.iter().zip(panels) {
            let clamp = |y: f64| y.max(floor);
            let mut b = (f64::INFINITY, 0.0f64, f64::INFINITY, 0.0f64);
            for (_, pts) in series {
                for &(x, y) in pts {
                    b.0 = b.0.min(x);
                    b.1 = b.1.max(x);
                    b.2 = b.2.min(clamp(y));
                    b.3 = b.3.max(clamp(y));
                }
            }
            if !(b.0.is_finite() && b.1 > 0.0) {
                b = (1e-6, 1.0, floor, 1.0);
            }
            let (x0, x1) = (b.0 / 2.0, b.1 * 2.0);
            // headroom above the curves for the legend
            let (y0, y1) = (b.2 / 10.0, b.3 * 1e4);
            let mut chart = ChartBuilder::on(area)
                .caption(title, ("sans-serif", 15))
                .margin(10)
                .x_label_area_size(35)
                .y_label_area_size(60)
                .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
                .map_err(|e| e.to_string())?;
            chart
                .configure_mesh()
                .x_desc("run time (s)")
                .y_desc("time-averaged |ω′ − ω′_exact|")
                .x_label_formatter(&|x| format!("{x:.0e}"))
                .y_label_formatter(&|y| format!("{y:.0e}"))
                .draw()
                .map_err(|e| e.to_string())?;
            // a stepper keeps its colour in every panel; the points go on top of every line
            let colour = |label: &str| {
                let k = names.iter().position(|n| *n == label).unwrap_or(0);
                PALETTE[k % PALETTE.len()]
            };
            let clamped = |pts: &[(f64, f64)]| -> Vec<(f64, f64)> {
                pts.iter().map(|&(x, y)| (x, clamp(y))).collect()
            };
            for (label, pts) in series {
                let color = colour(label);
                chart
                    .draw_series(LineSeries::new(clamped(pts), color.stroke_width(2)))
                    .map_err(|e| e.to_string())?
                    .label(label.clone())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
                    });
            }
            for (label, pts) in series {
                let color = colour(label);
                chart
                    .draw_series(
                        clamped(pts)
                            .into_iter()
                            .map(|p| Circle::new(p, 4, color.filled())),
                    )
                    .map_err(|e| e.to_string())?;
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()
                .map_err(|e| e.to_string())?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    write_atomic(path, &svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Ticks print no negative zero and no trailing zeros.
    #[test]
    fn ticks_have_no_negative_zero() {
        assert_eq!(tick(-0.0, 3), "0");
        assert_eq!(tick(-1e-4, 3), "0");
        assert_eq!(tick(-0.2, 3), "-0.2");
        assert_eq!(tick(1.0, 3), "1");
        assert_eq!(tick(12.5, 3), "12.5");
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
}
