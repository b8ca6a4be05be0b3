//! `DIR/points.csv`: one row per point, streamed as points finish, resumed, sorted, merged.
//!
//! Columns: the axes' values (named after their flags: `mu`, `total`, ...), then `pattern`,
//! `l1`, `t_trans`, `n_left`, `t_end`, `oracle_l1` (the oracle's `L_1` from rest at the
//! constant compression, the mean of a random drive), for a random drive `p_l1_0 ..
//! p_l1_L`, and `error` (why the point failed; empty when it ran). A quantity without a
//! value is an empty field. Numbers are written in shortest round-trip form, so a row read
//! back names its point exactly.
//!
//! * Streaming: each finished row is appended with one `write` to the file, opened for
//!   appending, so a stopped run leaves whole rows (at most a last row cut by a kill, which
//!   the next run drops and reruns).
//! * Resume: a run in a directory that holds the same sweep (`sweep.json`) reruns only the
//!   points missing from `points.csv`; a directory that holds another sweep is refused.
//! * When a directory holds every point of its shard, `points.csv` is rewritten in point
//!   order; [`merge`] joins the shards of a sweep into the same bytes an unsharded run writes.

use super::point::Outcome;
use super::{Shard, Spec, SpecError};
use crate::run::files::{write_atomic, FileError};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

/// A sweep could not run or its files could not be read or written (exit status 1).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SweepError {
    /// A figure could not be drawn or written.
    #[error(transparent)]
    Plot(#[from] crate::plot::PlotError),
    /// A file could not be read or written.
    #[error(transparent)]
    File(#[from] FileError),
    /// The directory holds something else than this sweep, or a file is malformed.
    #[error("{0}")]
    Mismatch(String),
    /// `sweep.json` could not be read.
    #[error("{}: {source}", path.display())]
    Json {
        /// The file.
        path: PathBuf,
        /// Why.
        source: serde_json::Error,
    },
}

/// The table file of a directory.
pub fn points_file(dir: &Path) -> PathBuf {
    dir.join("points.csv")
}

/// The sweep file of a directory.
pub fn spec_file(dir: &Path) -> PathBuf {
    dir.join("sweep.json")
}

/// Column names of `spec`'s table.
pub fn header(spec: &Spec) -> Vec<String> {
    let mut h: Vec<String> = spec.axes().iter().map(|(p, _)| p.flag().into()).collect();
    for c in ["pattern", "l1", "t_trans", "n_left", "t_end", "oracle_l1"] {
        h.push(c.into());
    }
    if spec.random() {
        h.extend((0..=spec.cylinders).map(|k| format!("p_l1_{k}")));
    }
    h.push("error".into());
    h
}

/// One row as CSV (with its line end).
fn csv_line(fields: &[String]) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    // writing to memory cannot fail
    let _ = w.write_record(fields);
    let bytes = w.into_inner().unwrap_or_default();
    String::from_utf8_lossy(&bytes).into_owned()
}

/// The row of point `p`: its outcome or the error that stopped it.
pub fn row(
    spec: &Spec,
    p: usize,
    outcome: &Result<Outcome, String>,
    oracle_l1: Option<usize>,
) -> String {
    let at = spec.values_at(p);
    let mut f: Vec<String> = spec.axes().iter().map(|(q, _)| at[q].to_string()).collect();
    let opt = |x: Option<String>| x.unwrap_or_default();
    let width = header(spec).len();
    match outcome {
        Ok(o) => {
            f.push(o.pattern.clone());
            f.push(opt(o.l1.map(|x| x.to_string())));
            f.push(opt(o.t_trans.map(|x| x.to_string())));
            f.push(o.n_left.to_string());
            f.push(o.t_end.to_string());
            f.push(opt(oracle_l1.map(|x| x.to_string())));
            if let Some(p) = &o.fractions {
                f.extend(p.iter().map(|x| x.to_string()));
            }
            f.resize(width - 1, String::new());
            f.push(String::new());
        }
        Err(e) => {
            f.resize(width - 1, String::new());
            f.push(e.clone());
        }
    }
    csv_line(&f)
}

/// A row read back: its point, `L_1` and `T'_trans`, and its text.
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    /// Point index.
    pub point: usize,
    /// `L_1`.
    pub l1: Option<usize>,
    /// `T'_trans`.
    pub t_trans: Option<f64>,
    /// Its `error` field is not empty.
    pub failed: bool,
    /// The row as written (with its line end).
    pub line: String,
}

/// Point indices by their axis values' bits.
fn index_of_values(spec: &Spec) -> BTreeMap<Vec<u64>, usize> {
    let axes = spec.axes();
    (0..spec.points())
        .map(|p| {
            let at = spec.values_at(p);
            (axes.iter().map(|(q, _)| at[q].to_bits()).collect(), p)
        })
        .collect()
}

/// Reads `points.csv` of `spec` (a cut last row is dropped); rows by point.
pub fn read(dir: &Path, spec: &Spec) -> Result<BTreeMap<usize, Record>, SweepError> {
    let path = points_file(dir);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(BTreeMap::new()),
        Err(e) => return Err(FileError::new(&path, e).into()),
    };
    let whole = &text[..text.rfind('\n').map_or(0, |k| k + 1)];
    let mut lines = whole.split_inclusive('\n');
    let expected = csv_line(&header(spec));
    match lines.next() {
        None => return Ok(BTreeMap::new()),
        Some(h) if h == expected => {}
        Some(h) => {
            return Err(SweepError::Mismatch(format!(
                "{}: its columns {} are not this sweep's {}",
                path.display(),
                h.trim_end(),
                expected.trim_end()
            )))
        }
    }
    let index = index_of_values(spec);
    let axes = spec.axes().len();
    let mut rows = BTreeMap::new();
    for (n, line) in lines.enumerate() {
        let bad =
            |why: &str| SweepError::Mismatch(format!("{} line {}: {why}", path.display(), n + 2));
        let mut r = csv::ReaderBuilder::new()
            .has_headers(false)
            .from_reader(line.as_bytes());
        let rec = r
            .records()
            .next()
            .and_then(Result::ok)
            .ok_or_else(|| bad("not a CSV row"))?;
        let key: Option<Vec<u64>> = (0..axes)
            .map(|k| rec.get(k)?.parse::<f64>().ok().map(f64::to_bits))
            .collect();
        let point = key
            .and_then(|k| index.get(&k).copied())
            .ok_or_else(|| bad("not a point of this sweep's grid"))?;
        let field = |k: usize| rec.get(axes + k).filter(|s| !s.is_empty());
        rows.insert(
            point,
            Record {
                point,
                l1: field(1).and_then(|s| s.parse().ok()),
                t_trans: field(2).and_then(|s| s.parse().ok()),
                failed: rec.iter().next_back().is_some_and(|e| !e.is_empty()),
                line: line.to_string(),
            },
        );
    }
    Ok(rows)
}

/// Reads `DIR/sweep.json`.
pub fn read_spec(dir: &Path) -> Result<Option<Spec>, SweepError> {
    let path = spec_file(dir);
    match std::fs::read_to_string(&path) {
        Ok(t) => serde_json::from_str(&t)
            .map(Some)
            .map_err(|source| SweepError::Json { path, source }),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(FileError::new(&path, e).into()),
    }
}

/// An open table: rows are appended as points finish.
pub struct Table {
    file: std::fs::File,
    path: PathBuf,
}

impl Table {
    /// Opens `DIR` for `spec`: creates it, or checks that it holds the same sweep; returns the
    /// table and the rows already there.
    pub fn open(dir: &Path, spec: &Spec) -> Result<(Self, BTreeMap<usize, Record>), SweepError> {
        std::fs::create_dir_all(dir).map_err(|e| FileError::new(dir, e))?;
        match read_spec(dir)? {
            Some(old) if &old == spec => {}
            Some(_) => {
                return Err(SweepError::Mismatch(format!(
                "{} holds another sweep ({}): give another --out, or the same flags to resume it",
                dir.display(),
                spec_file(dir).display()
            )))
            }
            None => {
                let text = serde_json::to_string_pretty(spec).unwrap_or_default() + "\n";
                write_atomic(&spec_file(dir), text.as_bytes())?;
            }
        }
        let rows = read(dir, spec)?;
        // the rows read, in point order, without a cut last row
        write_atomic(&points_file(dir), sorted(spec, rows.values()).as_bytes())?;
        let path = points_file(dir);
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(&path)
            .map_err(|e| FileError::new(&path, e))?;
        Ok((Self { file, path }, rows))
    }

    /// Appends one row (one `write`).
    pub fn append(&mut self, line: &str) -> Result<(), SweepError> {
        self.file
            .write_all(line.as_bytes())
            .map_err(|e| FileError::new(&self.path, e).into())
    }
}

/// The header and `rows` in point order.
fn sorted<'a>(spec: &Spec, rows: impl Iterator<Item = &'a Record>) -> String {
    let mut rows: Vec<&Record> = rows.collect();
    rows.sort_by_key(|r| r.point);
    let mut text = csv_line(&header(spec));
    for r in rows {
        text.push_str(&r.line);
    }
    text
}

/// Rewrites `DIR/points.csv` in point order.
pub fn write_sorted(
    dir: &Path,
    spec: &Spec,
    rows: &BTreeMap<usize, Record>,
) -> Result<(), SweepError> {
    Ok(write_atomic(
        &points_file(dir),
        sorted(spec, rows.values()).as_bytes(),
    )?)
}

/// Joins the shard directories `dirs` of one sweep into `out` (its `sweep.json` and
/// `points.csv`, as an unsharded run writes them); returns the whole sweep and its rows.
/// Refuses directories of different sweeps, a missing or repeated shard, and a shard that
/// does not hold all its points.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<(Spec, BTreeMap<usize, Record>), SweepError> {
    let mismatch = |s: String| Err(SweepError::Mismatch(s));
    let mut whole: Option<Spec> = None;
    let mut seen: BTreeMap<usize, &Path> = BTreeMap::new();
    let mut rows = BTreeMap::new();
    for dir in dirs {
        let Some(spec) = read_spec(dir)? else {
            return mismatch(format!(
                "{}: no sweep.json (not a sweep's directory)",
                dir.display()
            ));
        };
        let (i, n) = (spec.shard.index, spec.shard.count);
        if n != dirs.len() {
            return mismatch(format!(
                "{}: shard {i}/{n} of a sweep in {n} shards, but {} directories were given",
                dir.display(),
                dirs.len()
            ));
        }
        let this = Spec {
            shard: Shard::WHOLE,
            ..spec.clone()
        };
        if whole.as_ref().is_some_and(|w| w != &this) {
            return mismatch(format!(
                "{}: another sweep than {}",
                dir.display(),
                dirs[0].display()
            ));
        }
        whole = Some(this);
        if let Some(first) = seen.insert(i, dir) {
            return mismatch(format!(
                "{} and {} both hold shard {i}/{n}",
                first.display(),
                dir.display()
            ));
        }
        let part = read(dir, &spec)?;
        let expected = (0..spec.points()).filter(|&p| spec.shard.holds(p)).count();
        if part.len() != expected || part.keys().any(|&p| !spec.shard.holds(p)) {
            return mismatch(format!(
                "{}: shard {i}/{n} holds {} of its {expected} points: resume it first",
                dir.display(),
                part.len()
            ));
        }
        rows.extend(part);
    }
    let Some(spec) = whole else {
        return mismatch("no directory to merge".into());
    };
    std::fs::create_dir_all(out).map_err(|e| FileError::new(out, e))?;
    let text = serde_json::to_string_pretty(&spec).unwrap_or_default() + "\n";
    write_atomic(&spec_file(out), text.as_bytes())?;
    write_sorted(out, &spec, &rows)?;
    Ok((spec, rows))
}

impl From<SpecError> for SweepError {
    fn from(e: SpecError) -> Self {
        SweepError::Mismatch(e.0)
    }
}
