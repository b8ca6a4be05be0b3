//! Log-log work-precision figures: error against run time, one marker per stepper and time
//! step, with the round-off floor drawn.

use super::lines::{bounds, legend, Entry};
use super::style::{
    decade, err, font, px, Area, Heading, Marker, PlotError, Series, PALETTE, SCALE,
};
use super::text::{banner, headed, render};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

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
                    marker: Some(s.marker),
                });
            }
        }
        // one row of legend entries, or rows of four where more than six would crowd it
        let per_row = if entries.len() > 6 {
            4
        } else {
            entries.len().max(1)
        };
        let rows_of_legend = entries.len().div_ceil(per_row).max(1);
        let (strip, body) = body.split_vertically(px(28.0 * rows_of_legend as f64));
        let strips = strip.split_evenly((rows_of_legend, 1));
        for (strip, chunk) in strips.iter().zip(entries.chunks(per_row)) {
            legend(strip, chunk, true)?;
        }
        for (area, (title, series)) in body.split_evenly((rows, cols)).iter().zip(panels) {
            log_panel(area, title, series, floor)?;
        }
        Ok(())
    })
}

pub(super) fn log_panel(
    area: &Area,
    title: &str,
    series: &[Series],
    floor: f64,
) -> Result<(), PlotError> {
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
        let fill = colour.filled();
        let r = px(4.0) as i32;
        match s.marker {
            Marker::Circle => chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, px(4.0), fill)))
                .map(|_| ()),
            Marker::Square => {
                let q = r * 7 / 8;
                chart
                    .draw_series(
                        pts.iter().map(|&p| {
                            EmptyElement::at(p) + Rectangle::new([(-q, -q), (q, q)], fill)
                        }),
                    )
                    .map(|_| ())
            }
            Marker::Triangle => chart
                .draw_series(pts.iter().map(|&p| {
                    let (a, b) = (r * 9 / 8, r * 3 / 4);
                    EmptyElement::at(p) + Polygon::new(vec![(0, -r * 5 / 4), (a, b), (-a, b)], fill)
                }))
                .map(|_| ()),
            Marker::Diamond => chart
                .draw_series(pts.iter().map(|&p| {
                    let h = r * 5 / 4;
                    EmptyElement::at(p) + Polygon::new(vec![(0, -h), (r, 0), (0, h), (-r, 0)], fill)
                }))
                .map(|_| ()),
        }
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
pub(super) fn overlap(a: &(i32, i32, i32, i32), b: &(i32, i32, i32, i32)) -> bool {
    a.0 < b.0 + b.2 && b.0 < a.0 + a.2 && a.1 < b.1 + b.3 && b.1 < a.1 + a.3
}
