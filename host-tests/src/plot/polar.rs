//! Polar angle-time figures (Figs. 2 and 9): the angle `theta` as the polar angle and time as
//! the radius.

use super::lines::decimate;
use super::style::{err, px, Area, Heading, PlotError, PALETTE, SCALE, TOLERANCE};
use super::text::{banner, headed, heading_height, render};
use plotters::prelude::*;
use std::path::Path;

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

pub(super) fn polar_panel(
    area: &Area,
    curve: &[(f64, f64)],
    colour: RGBColor,
) -> Result<(), PlotError> {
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
