//! The comparison's table and figure: every run's errors against the case's exact samples
//! (module docs of [`super`]), `peers.csv` (one row per run), `peers.md` (accuracy per case,
//! speed per length, each engine's settings) and the work-precision figure `peers.svg`
//! (time-averaged error against the run time to `t'_end`, one panel per case).

use super::cases::CaseFile;
use super::rows::{rows, Row};
use super::runs::EngineFile;
use super::tables::{
    accuracy_table, forces_table, settings_list, speed_table, summary_table, ACCURACY, FORCES,
    SPEED, SUMMARY,
};
use crate::plot::{Heading, Marker, Series};
use crate::run::files::{write_atomic, FileError};
use std::path::Path;

/// The marker of an engine in the figure.
fn marker(engine: &str) -> Marker {
    match engine {
        "rollchain" => Marker::Circle,
        "siconos" => Marker::Square,
        "rapier" => Marker::Triangle,
        _ => Marker::Diamond,
    }
}

/// The work-precision figure (module docs): one panel per case, one series per engine and
/// setting, its points labelled by `dt'`.
pub fn figure(path: &Path, file: &CaseFile, rows: &[Row]) -> Result<(), crate::plot::PlotError> {
    let mut keys: Vec<(String, String)> = Vec::new();
    for r in rows {
        let k = (r.engine.clone(), r.setting.clone());
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    let mut panels = Vec::new();
    for c in &file.cases {
        let mut series = Vec::new();
        for (k, (engine, setting)) in keys.iter().enumerate() {
            // rollchain's steppers in the first four colours; a peer's setting in black
            // (default) or orange (accurate), its engine told by the marker
            let style = match (engine.as_str(), setting.as_str()) {
                ("rollchain", _) => k,
                (_, "default") => 6,
                _ => 5,
            };
            let runs: Vec<&Row> = rows
                .iter()
                .filter(|r| r.case == c.name && &r.engine == engine && &r.setting == setting)
                .filter(|r| r.status == "ok" && r.run_time > 0.0 && r.err_mean.is_finite())
                .collect();
            if runs.is_empty() {
                continue;
            }
            let mut s = Series::new(
                format!("{engine} {setting}"),
                runs.iter().map(|r| (r.run_time, r.err_mean)).collect(),
                style,
            );
            s.marker = marker(engine);
            s.notes = runs.iter().map(|r| format!("{}", r.dt)).collect();
            series.push(s);
        }
        panels.push((
            format!(
                "{} ({}; t′_{{end}} = {:.0}): L = {}, μ = {}, μ′ = {}, μ″ = {}, {} = {}",
                c.name.replace('_', "\\_"),
                c.note,
                c.t_end,
                c.chain.cylinders,
                c.chain.mu,
                c.chain.mu_plane,
                c.chain.mu_wall,
                if c.chain.control == "total" {
                    "N_0 + N_L"
                } else {
                    "N_0"
                },
                c.chain.compression
            ),
            series,
        ));
    }
    let heading = Heading {
        title: "Peers: time-averaged error of ω′ against the run time to t′_{end}".into(),
        subtitle: vec![
            "error against the exact event-driven reference, sampled every 0.1 t′; points \
             labelled by Δt′; run time = wall-clock time per step × steps (one machine, one run); \
             errors below 10⁻¹⁷ drawn at 10⁻¹⁷"
                .into(),
        ],
    };
    crate::plot::work_precision(path, &heading, &panels, 1e-17)
}

/// The report could not be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PeersError {
    /// A file.
    #[error(transparent)]
    File(#[from] FileError),
    /// A JSON file that does not parse.
    #[error("{path}: {source}")]
    Json {
        /// The file.
        path: String,
        /// Why.
        source: serde_json::Error,
    },
    /// The CSV.
    #[error("peers.csv: {0}")]
    Csv(#[from] csv::Error),
    /// The figure.
    #[error(transparent)]
    Plot(#[from] crate::plot::PlotError),
}

/// Reads a JSON file.
pub fn read_json<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, PeersError> {
    let bytes = std::fs::read(path).map_err(|e| FileError::new(path, e))?;
    serde_json::from_slice(&bytes).map_err(|source| PeersError::Json {
        path: path.display().to_string(),
        source,
    })
}

/// Writes `peers.csv`, `peers.md` and `peers.svg` into `out` (each atomically); returns the
/// markdown.
pub fn write(out: &Path, file: &CaseFile, engines: &[EngineFile]) -> Result<String, PeersError> {
    std::fs::create_dir_all(out).map_err(|e| FileError::new(out, e))?;
    let rows = rows(file, engines);
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in &rows {
        w.serialize(r)?;
    }
    let csv = w
        .into_inner()
        .map_err(|e| csv::Error::from(e.into_error()))?;
    write_atomic(&out.join("peers.csv"), &csv)?;
    let md = format!(
        "## Summary\n\n{SUMMARY}\n\n{}\n## Accuracy\n\n{ACCURACY}\n\n{}\n## Forces\n\n\
         {FORCES}\n\n{}\n## Speed\n\nMicroseconds per step of the speed scene (the bench scene \
         of `rollchain bench` under left control: μ = {}, μ′ = {}, N_0 = 0.02 L + 0.5, from \
         rest, Δt′ = {}, {} steps after {}); {SPEED}\n\n{}\n## Settings\n\n{}",
        summary_table(file, &rows, engines),
        accuracy_table(file, &rows),
        forces_table(file, &rows),
        file.speed.scene.mu,
        file.speed.scene.mu_plane,
        file.speed.dt,
        file.speed.steps,
        file.speed.warmup,
        speed_table(file, engines),
        settings_list(engines)
    );
    write_atomic(&out.join("peers.md"), md.as_bytes())?;
    figure(&out.join("peers.svg"), file, &rows)?;
    Ok(md)
}
