//! Every figure of `scene all` and of `precision` is well-formed SVG that carries its labels:
//! a title with every parameter of its scene, reduced-unit axis labels, a legend or label for
//! every curve, the drive under every driven figure, the polar plots' scale notes, no ASCII
//! Greek, no negative-zero tick, and curves decimated to the output resolution.

use rollchain_host::figures::{self, fig10_scene, fig5_scene, fig6_scene, fig7_scene, fig8_scene};
use rollchain_host::run::Scene;
use rollchain_host::studies::precision;
use std::path::Path;

/// The text of every `<text>` element (subscript `tspan`s joined in), in document order.
fn texts(svg: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(svg).expect("the SVG parses");
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| {
            let t: String = n
                .descendants()
                .filter(|d| d.is_text())
                .filter_map(|d| d.text())
                .collect();
            t.trim().to_string()
        })
        .collect()
}

/// A caption of [`Scene::parameters`] as it reads once its `_X` subscripts are set.
fn plain(s: &str) -> String {
    s.replace(['_', '{', '}'], "")
}

/// Reads `name` from `dir`, checks its frame and the text shared by all figures, and returns
/// its texts.
fn figure(dir: &Path, name: &str) -> (String, Vec<String>) {
    let svg = std::fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
    let t = texts(&svg);
    // declared at 1 / SCALE of the drawing: sub-pixel coordinates
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let root = doc.root_element();
    let view: Vec<f64> = root
        .attribute("viewBox")
        .unwrap()
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    let width: f64 = root.attribute("width").unwrap().parse().unwrap();
    assert_eq!(
        view[2],
        width * rollchain_host::plot::SCALE as f64,
        "{name}"
    );
    for s in &t {
        assert!(
            !s.contains("omega") && !s.contains("mu'"),
            "{name}: ASCII Greek in {s:?}"
        );
        // the one literal underscore: the scene names fig7_1.4, fig7_1.6
        let bare = s.replace("fig7_1.", "");
        assert!(!bare.contains('_'), "{name}: unset subscript in {s:?}");
        assert!(
            s != "-0" && !s.starts_with("-0 "),
            "{name}: negative zero tick"
        );
    }
    (svg, t)
}

fn has(t: &[String], name: &str, want: &str) {
    assert!(
        t.iter().any(|s| s == want),
        "{name}: no text {want:?} in {t:#?}"
    );
}

/// Samples of a recorded run: the rows of its CSV file in `dir`.
fn samples(dir: &Path, csv: &str) -> usize {
    let text = std::fs::read_to_string(dir.join(csv)).unwrap_or_else(|e| panic!("{csv}: {e}"));
    text.lines().count() - 1
}

fn title(fig: &str, s: &Scene) -> String {
    plain(&format!("{fig}: {}", s.parameters()))
}

/// Number of points of the longest `<polyline>` in `svg`.
fn longest_polyline(svg: &str) -> usize {
    let doc = roxmltree::Document::parse(svg).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .filter_map(|n| n.attribute("points"))
        .map(|p| p.split_whitespace().count())
        .max()
        .unwrap_or(0)
}

/// `scene all`: titles, axes, legends, drive panels, polar notes. Curves are decimated to
/// `TOLERANCE` px (without it a curve keeps every sample): a polar curve of 5000 samples keeps
/// under 200 points (measured: at most 191), a time series keeps what the sign ansatz's
/// chatter shows at this resolution (measured: 45 % to 72 % of the samples; bound 90 %).
#[test]
fn scene_figures_carry_their_labels() {
    let dir = std::env::temp_dir().join(format!("rollchain-figures-{}", std::process::id()));
    figures::run_named(figures::Figure::All, &dir, |_| {}).unwrap();
    let omega_legend = |t: &[String], name: &str, l: usize| {
        for i in 1..=l {
            let sub: String = i
                .to_string()
                .chars()
                .map(|c| char::from_u32(0x2080 + c.to_digit(10).unwrap()).unwrap())
                .collect();
            has(t, name, &format!("ω′{sub}"));
        }
    };
    let units = "t′ = t g / vp";
    for (name, fig, scene) in [
        ("fig5.svg", "Fig. 5", fig5_scene()),
        ("fig6.svg", "Fig. 6", fig6_scene()),
        ("fig7_1.4.svg", "Fig. 7", fig7_scene(1.4)),
        ("fig7_1.6.svg", "Fig. 7", fig7_scene(1.6)),
        ("fig10.svg", "Fig. 10", fig10_scene(5e-3)),
        ("fig11.svg", "Fig. 11", fig10_scene(1e-3)),
    ] {
        let (svg, t) = figure(&dir, name);
        has(&t, name, &title(fig, &scene));
        has(&t, name, units);
        if scene.cylinders == 1 {
            has(&t, name, "ω′₁ = ω₁ R / vp");
        } else {
            omega_legend(&t, name, scene.cylinders);
        }
        if matches!(scene.drive, rollchain_host::run::Drive::Cosine { .. }) {
            has(&t, name, "N0 + NL (m g)");
        }
        let n = samples(&dir, &name.replace(".svg", ".csv"));
        assert!(10 * longest_polyline(&svg) < 9 * n, "{name}");
    }
    for mean in [1.5, 1.58] {
        let name = format!("fig8_{mean}.svg");
        let (svg, t) = figure(&dir, &name);
        let scene = fig8_scene(mean, 0.02);
        has(
            &t,
            &name,
            &title("Fig. 8", &scene).replace("cos(0.02 t′)", "cos(2πν t′)"),
        );
        for w in ["0.02", "0.2", "2"] {
            has(&t, &name, &format!("2πν = {w}"));
        }
        has(&t, &name, "ω′₂ = ω₂ R / vp");
        assert_eq!(
            t.iter().filter(|s| *s == "N0 + NL (m g)").count(),
            3,
            "{name}"
        );
        let n = samples(&dir, &format!("fig8_{mean}_w0.02.csv"));
        assert!(10 * longest_polyline(&svg) < 9 * n, "{name}");
    }
    for (name, fig, scene) in [
        ("fig9_polar.svg", "Fig. 9", fig8_scene(1.58, 0.02)),
        ("fig10_polar.svg", "Fig. 10", fig10_scene(5e-3)),
        ("fig11_polar.svg", "Fig. 11", fig10_scene(1e-3)),
    ] {
        let (svg, t) = figure(&dir, name);
        has(&t, name, &title(fig, &scene));
        for i in 1..=scene.cylinders {
            has(&t, name, &format!("cylinder {i}"));
        }
        assert!(
            t.iter().any(|s| s.starts_with("radius t′ / t′end")),
            "{name}"
        );
        assert!(
            longest_polyline(&svg) < 200,
            "{name}: {}",
            longest_polyline(&svg)
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `precision.svg` from two scenes at two time steps: one legend entry per stepper, every
/// point labelled by its `dt`, and a y range that ends within a decade above the largest
/// error (the old legend headroom stretched it by 10^4).
#[test]
fn precision_figure_carries_its_labels() {
    let eps = 1e-3;
    let mut ms = Vec::new();
    for ps in precision::problems().into_iter().take(2) {
        let exact = rollchain_host::reference::event_driven::integrate(&ps.scene, ps.t_end + 0.1);
        for st in precision::steppers(eps) {
            for dt in [0.1, 0.01] {
                ms.push(precision::measure(&ps, &exact, st, dt, 0.0));
            }
        }
    }
    let dir = std::env::temp_dir().join(format!("rollchain-precision-{}", std::process::id()));
    precision::write(&dir, &ms, eps).unwrap();
    let name = "precision.svg";
    let (_, t) = figure(&dir, name);
    for st in precision::steppers(eps) {
        let shown = ms
            .iter()
            .any(|m| m.stepper == st.name() && m.status == "ok");
        let entries = t.iter().filter(|s| *s == st.name()).count();
        assert_eq!(entries, shown as usize, "{}", st.name());
    }
    let drawn = ms.iter().filter(|m| m.status == "ok" && m.run_time > 0.0);
    let (n01, n001) = drawn.clone().fold((0, 0), |(a, b), m| {
        (a + (m.dt == 0.1) as usize, b + (m.dt == 0.01) as usize)
    });
    // a label is left out only where it would overlap another: every panel shows each dt
    // (the sign stepper's points, labelled first, are a decade apart)
    let shown = |dt: &str| t.iter().filter(|s| *s == dt).count();
    assert!(
        (2..=n01).contains(&shown("0.1")),
        "{} of {n01}",
        shown("0.1")
    );
    assert!(
        (2..=n001).contains(&shown("0.01")),
        "{} of {n001}",
        shown("0.01")
    );
    let worst = drawn.map(|m| m.err_mean).fold(0.0, f64::max);
    // the highest y tick (`10ⁿ` or `m·10ⁿ`; y ticks are the right-aligned texts)
    let svg = std::fs::read_to_string(dir.join(name)).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let sup = |c: char| "⁰¹²³⁴⁵⁶⁷⁸⁹".chars().position(|d| d == c);
    let ticks: Vec<f64> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text") && n.attribute("text-anchor") == Some("end"))
        .filter_map(|n| {
            let s = n.text()?.trim();
            let (m, e) = s.split_once("10")?;
            let m: f64 = if m.is_empty() {
                1.0
            } else {
                m.trim_end_matches('·').parse().ok()?
            };
            let neg = e.starts_with('⁻');
            let digits: Option<Vec<usize>> = e.trim_start_matches('⁻').chars().map(sup).collect();
            let n = digits?.iter().fold(0i32, |a, d| 10 * a + *d as i32);
            Some(m * 10f64.powi(if neg { -n } else { n }))
        })
        .collect();
    let top = ticks.iter().copied().fold(0.0, f64::max);
    assert!(
        top > 0.0 && top <= 10.0 * worst,
        "top tick {top:e}, worst error {worst:e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
