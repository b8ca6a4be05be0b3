//! The paper's numerical figures (Sec. III C, Figs. 5-11) as runnable scenes, each with CSV,
//! SVG and a table of measured against analytic values.
//!
//! Where the scan does not give a value, the choice is stated here: Fig. 5 starts from
//! `omega' = -1`; Figs. 5-6 use `dt' = 0.005`; Fig. 8's three frequencies are
//! `2 pi nu = 0.02` (given, Fig. 9), `0.2` (period near the transition time of Fig. 7) and
//! `2.0`; `mu = 0.4` where the paper leaves it unstated (Fig. 5, where it plays no role).

mod checks;
mod driven;
mod record;
mod relaxation;
mod setups;
mod table;

pub use driven::{pattern_fractions, switch_time};
pub use record::{record, record_every, slope, Recorded};
pub use setups::{fig10_scene, fig5_scene, fig6_scene, fig7_scene, fig8_scene, quasi_static_mean};
pub use table::{markdown, FigureError, Row};

use crate::run::files::{write_atomic, FileError};
use driven::{fig10_11, fig8};
use relaxation::{fig5, fig6, fig7};
use std::path::Path;

/// A figure of the paper (or the `checks` rows, or everything) as `rollchain figure` names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Figure {
    /// Fig. 5: one cylinder spinning up from -1.
    Fig5,
    /// Fig. 6: two cylinders, the counter-rotating pair.
    Fig6,
    /// Fig. 7: four cylinders at total 1.4 and 1.6.
    Fig7,
    /// Fig. 8: four cylinders under a cosine drive, three frequencies (with Fig. 9's polar plot).
    Fig8,
    /// Fig. 9: the polar angle-time plot of Fig. 8's slow drive (runs fig8).
    Fig9,
    /// Fig. 10: eight cylinders, 1.8 + 0.1 cos(0.005 t').
    Fig10,
    /// Fig. 11: eight cylinders, 1.8 + 0.1 cos(0.001 t').
    Fig11,
    /// The closed forms off the paper's figures (table rows only, no CSV or SVG).
    Checks,
    /// Everything above.
    All,
}

type Draw = fn(&Path, &mut Vec<Row>) -> Result<(), FigureError>;

/// The figures, by name: what each of `rollchain figure NAME` runs.
const FIGURES: [(Figure, Draw); 7] = [
    (Figure::Fig5, fig5),
    (Figure::Fig6, fig6),
    (Figure::Fig7, fig7),
    (Figure::Fig8, fig8),
    (Figure::Fig10, |out, rows| {
        fig10_11(out, rows, 5e-3, "fig10")
    }),
    (Figure::Fig11, |out, rows| {
        fig10_11(out, rows, 1e-3, "fig11")
    }),
    (Figure::Checks, |_, rows| checks::all(rows)),
];

impl Figure {
    /// The name on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            Figure::Fig5 => "fig5",
            Figure::Fig6 => "fig6",
            Figure::Fig7 => "fig7",
            Figure::Fig8 => "fig8",
            Figure::Fig9 => "fig9",
            Figure::Fig10 => "fig10",
            Figure::Fig11 => "fig11",
            Figure::Checks => "checks",
            Figure::All => "all",
        }
    }
    fn runs(self, figure: Figure) -> bool {
        self == Figure::All || self == figure || (self == Figure::Fig9 && figure == Figure::Fig8)
    }
}

/// Runs one figure (or `all`) into `out`, prints the table on standard output, writes it as
/// `table_NAME.md`, and reports on standard error what it wrote. `progress(name)` is called
/// before each figure.
pub fn run_named(
    name: Figure,
    out: &Path,
    mut progress: impl FnMut(&str),
) -> Result<(), FigureError> {
    std::fs::create_dir_all(out).map_err(|e| FileError::new(out, e))?;
    let mut rows = Vec::new();
    for (figure, f) in FIGURES.iter().filter(|(fig, _)| name.runs(*fig)) {
        progress(figure.as_str());
        f(out, &mut rows)?;
    }
    let table = markdown(&rows);
    print!("{table}");
    let path = out.join(format!("table_{}.md", name.as_str()));
    write_atomic(&path, table.as_bytes())?;
    let files = if name == Figure::Checks {
        String::new()
    } else {
        "CSV and SVG files and ".into()
    };
    eprintln!(
        "wrote {files}{} to {}",
        path.file_name().unwrap_or_default().to_string_lossy(),
        out.display()
    );
    Ok(())
}
