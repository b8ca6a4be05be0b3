//! Text in figures: `_X` and `_{XY}` set as SVG subscripts, centred banners and headings, and
//! the rendering of a figure to its file.

use super::style::{err, font, px, Area, Heading, PlotError, SCALE};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// Sets `_X` and `_{XY}` in the text of `svg` (the content of its `<text>` elements) as
/// subscripts.
pub(super) fn subscripts(svg: &str) -> String {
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

pub(super) fn subscript_text(text: &str) -> String {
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
    Ok(crate::run::files::write_atomic(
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
pub(super) const TITLE: f64 = 17.0;
pub(super) const SUBTITLE: f64 = 12.5;
pub(super) const ABOVE: f64 = 6.0;
pub(super) const BELOW: f64 = 4.0;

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
