//! Figures as SVG (plotters' SVG backend), written atomically.
//!
//! Units: a figure is laid out in output pixels (px). It is drawn `SCALE` times larger and
//! declared at its output size (the `viewBox` keeps the drawing), so coordinates, which
//! plotters rounds to whole drawing units, keep `1 / SCALE` px. Every curve is decimated to
//! that resolution before it is drawn ([`decimate`], tolerance `TOLERANCE` px). In any text,
//! `_X` and `_{XY}` are set as subscripts (`N_L`, `t′_{end}`), and `\_` is an underscore.

mod lines;
mod log;
mod polar;
mod style;
mod text;

pub use lines::{decimate, lines, padded_y_range};
pub use log::work_precision;
pub use polar::polar;
pub(crate) use style::{err, font, px, tick, Area};
pub use style::{
    stroke, Column, Heading, Marker, Panel, PlotError, Series, PALETTE, SCALE, TOLERANCE,
};
pub(crate) use text::{banner, headed, render};

#[cfg(test)]
mod tests {
    use super::lines::legend_width;
    use super::style::decade;
    use super::text::subscripts;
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
