//! Angle series in and analysis out for `rollchain analyze`: reads the columns `t` and
//! `theta1 .. thetaL` of a CSV file (others ignored: the CSV of `simulate` and a table of
//! measured angles both work), checks that the samples are equidistant, and writes the
//! analysis ([`crate::experiment::analysis`]) as CSV files and SVG figures in the style of the paper's
//! Figs. 3, 13, 14, 15 and 17, every file atomically.

use crate::experiment::analysis::{Report, Series, SPECTRUM_BAND};
use crate::plot::{self, Column, Heading, Panel, PlotError};
use crate::run::files::{write_atomic, FileError};
use std::fmt::Write as _;
use std::path::Path;

/// Why an angle file was refused: names the row, the column and the value.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReadError {
    /// The file could not be read or parsed as CSV.
    #[error("{path}: {message}")]
    Csv {
        /// The file.
        path: String,
        /// The CSV reader's message.
        message: String,
    },
    /// A column the analysis needs is missing.
    #[error("{path}: no column `{column}` in the header")]
    Missing {
        /// The file.
        path: String,
        /// `t` or `theta1`.
        column: &'static str,
    },
    /// A cell is not a finite number.
    #[error("{path}, row {row}, column `{column}`: `{value}` is not a finite number")]
    NotANumber {
        /// The file.
        path: String,
        /// Data row (1-based, the header not counted).
        row: usize,
        /// Column name.
        column: String,
        /// The cell.
        value: String,
    },
    /// The samples are not equidistant in `t`.
    #[error(
        "{path}, row {row}: t steps by {step} where the mean interval is {interval} \
         (samples must be equidistant to 1e-6 of the interval)"
    )]
    NotEquidistant {
        /// The file.
        path: String,
        /// Data row (1-based) of the step's end.
        row: usize,
        /// The step.
        step: f64,
        /// The mean interval.
        interval: f64,
    },
}

/// Reads the series of `path` (module docs).
pub fn read_series(path: &Path) -> Result<Series, ReadError> {
    let name = path.display().to_string();
    let csv_err = |e: csv::Error| ReadError::Csv {
        path: name.clone(),
        message: e.to_string(),
    };
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(csv_err)?;
    let header = reader.headers().map_err(csv_err)?.clone();
    let find = |c: &str| header.iter().position(|h| h == c);
    let missing = |column| ReadError::Missing {
        path: name.clone(),
        column,
    };
    let t_col = find("t").ok_or_else(|| missing("t"))?;
    let cols: Vec<usize> = (1..).map_while(|i| find(&format!("theta{i}"))).collect();
    if cols.is_empty() {
        return Err(missing("theta1"));
    }
    let (mut t, mut theta) = (Vec::new(), vec![Vec::new(); cols.len()]);
    for (row, record) in reader.records().enumerate() {
        let record = record.map_err(csv_err)?;
        let cell = |c: usize| {
            let v = record.get(c).unwrap_or("");
            v.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| ReadError::NotANumber {
                    path: name.clone(),
                    row: row + 1,
                    column: header.get(c).unwrap_or("").to_string(),
                    value: v.to_string(),
                })
        };
        t.push(cell(t_col)?);
        for (th, &c) in theta.iter_mut().zip(&cols) {
            th.push(cell(c)?);
        }
    }
    let interval = equidistant(&t, &name)?;
    Ok(Series { interval, theta })
}

/// The mean interval of `t`, if every step is within `1e-6` of it.
fn equidistant(t: &[f64], name: &str) -> Result<f64, ReadError> {
    if t.len() < 2 {
        return Ok(f64::NAN);
    }
    let interval = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    for (row, w) in t.windows(2).enumerate() {
        let step = w[1] - w[0];
        if (step - interval).abs() > 1e-6 * interval.abs() {
            return Err(ReadError::NotEquidistant {
                path: name.to_string(),
                row: row + 2,
                step,
                interval,
            });
        }
    }
    Ok(interval)
}

/// Units of the input, for the figures' labels only (the numbers stay in the input's units).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum TimeUnit {
    /// Reduced time `t' = t g / v_p`.
    Reduced,
    /// Seconds.
    S,
}

/// Units of the input angles, for labels.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum AngleUnit {
    /// Reduced angle `theta' = integral omega' dt'`.
    Reduced,
    /// Degrees.
    Deg,
    /// Radians.
    Rad,
}

/// Labels of the figures: time and angle symbols with their units.
#[derive(Clone, Copy, Debug)]
pub struct Units {
    /// Time unit.
    pub time: TimeUnit,
    /// Angle unit.
    pub angle: AngleUnit,
}

impl Units {
    fn t(&self) -> &'static str {
        match self.time {
            TimeUnit::Reduced => "",
            TimeUnit::S => " (s)",
        }
    }
    fn theta_squared(&self) -> &'static str {
        match self.angle {
            AngleUnit::Reduced => "′",
            AngleUnit::Deg => " (°²)",
            AngleUnit::Rad => " (rad²)",
        }
    }
    fn prime(&self) -> &'static str {
        match self.time {
            TimeUnit::Reduced => "′",
            TimeUnit::S => "",
        }
    }
}

/// An output failed: a file or a figure.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum WriteError {
    /// A CSV file.
    #[error(transparent)]
    File(#[from] FileError),
    /// A figure.
    #[error(transparent)]
    Plot(#[from] PlotError),
}

/// Writes the report's CSV files and figures into `out` (created if missing); the figures of
/// one cylinder show cylinder `cylinder` (1-based).
pub fn write(out: &Path, report: &Report, units: Units, cylinder: usize) -> Result<(), WriteError> {
    std::fs::create_dir_all(out).map_err(|e| FileError::new(out, e))?;
    write_csvs(out, report)?;
    Ok(figures(out, report, units, cylinder)?)
}

fn write_csvs(out: &Path, r: &Report) -> Result<(), FileError> {
    let mut s = String::from("i,C_i_i+1\n");
    for (i, c) in r.cross_correlation.iter().enumerate() {
        let _ = writeln!(s, "{},{c}", i + 1);
    }
    write_atomic(&out.join("cross_correlation.csv"), s.as_bytes())?;
    let mut s = String::from("cylinder,k,tau,A,bartlett\n");
    let mut v = String::from("cylinder,dt,variance\n");
    for (i, c) in r.cylinder.iter().enumerate() {
        for (k, (a, b)) in c.autocorrelation.iter().zip(&c.bartlett).enumerate() {
            let _ = writeln!(s, "{},{k},{},{a},{b}", i + 1, k as f64 * r.interval);
        }
        for p in &c.variance {
            let _ = writeln!(v, "{},{},{}", i + 1, p[0], p[1]);
        }
    }
    write_atomic(&out.join("autocorrelation.csv"), s.as_bytes())?;
    write_atomic(&out.join("variance.csv"), v.as_bytes())?;
    let mut s = String::from("n,t_I,t_III_plus,t_III_minus\n");
    let ph = &r.phase;
    for n in 0..ph.t_i.len() {
        let _ = writeln!(
            s,
            "{},{},{},{}",
            n + 1,
            ph.t_i[n],
            ph.t_iii_plus[n],
            ph.t_iii_minus[n]
        );
    }
    write_atomic(&out.join("phase.csv"), s.as_bytes())?;
    let mut s = String::from("L1,p\n");
    for (l1, p) in ph.p_l1.iter().enumerate() {
        let _ = writeln!(s, "{l1},{p}");
    }
    write_atomic(&out.join("p_L1.csv"), s.as_bytes())
}

/// One panel, one column.
fn figure(
    path: &Path,
    title: String,
    subtitle: Vec<String>,
    x_label: &str,
    panel: Panel,
) -> Result<(), PlotError> {
    let heading = Heading { title, subtitle };
    let column = Column {
        heading: String::new(),
        panels: vec![panel],
    };
    plot::lines(path, &heading, x_label, &[column], (900, 560))
}

fn figures(out: &Path, r: &Report, u: Units, cyl: usize) -> Result<(), PlotError> {
    let n = r.samples;
    let dt = r.interval;
    let p = u.prime();
    let info = format!(
        "N = {n} samples, δt{p} = {dt}{}",
        u.t().replace(['(', ')'], "")
    );
    // Fig. 3
    let pts: Vec<(f64, f64)> = r
        .cross_correlation
        .iter()
        .enumerate()
        .filter(|(_, c)| c.is_finite())
        .map(|(i, &c)| ((i + 1) as f64, c))
        .collect();
    figure(
        &out.join("fig3_cross_correlation.svg"),
        "Fig. 3: cross-correlation of neighbours' short-time angles".into(),
        vec![format!(
            "C(i, i+1) of ΔΘ = Θ(t{p} + Δt{p}) − Θ(t{p}), Eq. (1); {info}"
        )],
        "cylinder i",
        Panel {
            y_label: "C(i, i+1)".into(),
            series: vec![plot::Series::new("C(i, i+1)", pts, 0)],
            weight: 1,
            y_range: Some((-1.08, 1.08)),
        },
    )?;
    let c = &r.cylinder[cyl - 1];
    // Fig. 13
    let tau = |k: usize| k as f64 * dt;
    let a: Vec<(f64, f64)> = c
        .autocorrelation
        .iter()
        .enumerate()
        .map(|(k, &a)| (tau(k), a))
        .collect();
    let band = |s: f64| -> Vec<(f64, f64)> {
        c.bartlett
            .iter()
            .enumerate()
            .skip(1)
            .map(|(k, &b)| (tau(k), s * b))
            .collect()
    };
    figure(
        &out.join("fig13_autocorrelation.svg"),
        format!("Fig. 13: autocorrelation of ΔΘ over one interval, cylinder {cyl}"),
        vec![format!(
            "A(τ{p}) = c_k / c_0, Eq. (21), and ±σ_B, Bartlett's standard error; {info}"
        )],
        &format!("τ{p}{}", u.t()),
        Panel {
            y_label: "A(τ)".into(),
            series: vec![
                plot::Series::new("A(τ)", a, 0),
                plot::Series::new("+σ_B", band(1.0), 1),
                plot::Series::new("−σ_B", band(-1.0), 3),
            ],
            weight: 1,
            y_range: None,
        },
    )?;
    spectrum_figure(out, r, u, cyl, &info)?;
    // Fig. 15
    let v: Vec<(f64, f64)> = c.variance.iter().map(|q| (q[0], q[1])).collect();
    let half = (v.len() / 2).max(2);
    let (x0, x1) = (v[0].0, v[half - 1].0);
    let (mx, my) = mean_xy(&v[..half]);
    let fit = |x: f64| my + c.two_d * (x - mx);
    figure(
        &out.join("fig15_variance.svg"),
        format!("Fig. 15: variance of ΔΘ(Δt) against Δt, cylinder {cyl}"),
        vec![format!(
            "c_0 of Eq. (21); fit over Δt{p} ≤ {x1}{}: 2D = {:.4e}, τ̄ ≥ D / ω_p² = {:.4e}{}; {info}",
            u.t().replace(['(', ')'], ""),
            c.two_d,
            c.tau_bar_lower_bound,
            u.t().replace(['(', ')'], "")
        )],
        &format!("Δt{p}{}", u.t()),
        Panel {
            y_label: format!("var ΔΘ{}", u.theta_squared()),
            series: vec![
                plot::Series::new("var ΔΘ", v, 0),
                plot::Series::new("fit: 2D", vec![(x0, fit(x0)), (x1, fit(x1))], 1),
            ],
            weight: 1,
            y_range: None,
        },
    )?;
    // Fig. 17, as a histogram.
    let pl = histogram(&r.phase.p_l1);
    figure(
        &out.join("fig17_p_L1.svg"),
        "Fig. 17: length distribution of phase I from the total angles".into(),
        vec![format!(
            "p(L_1) = t_I(L_1) − t_I(L_1 + 1), Eqs. (24)-(27), one bar per L_1; Θ_{{max}} = ω_p T = {:.4e}; {info}",
            r.phase.theta_max
        )],
        "L_1",
        Panel {
            y_label: "p(L_1)".into(),
            series: vec![plot::Series::new("p(L_1)", pl, 0)],
            weight: 1,
            y_range: None,
        },
    )
}

/// The outline of a histogram with one bar of width one per index: `(x, y)` points.
pub fn histogram(p: &[f64]) -> Vec<(f64, f64)> {
    let mut pts = vec![(-0.5, 0.0)];
    for (l, &q) in p.iter().enumerate() {
        let x = l as f64;
        pts.extend([(x - 0.5, q), (x + 0.5, q)]);
    }
    pts.push((p.len() as f64 - 0.5, 0.0));
    pts
}

fn mean_xy(v: &[(f64, f64)]) -> (f64, f64) {
    let n = v.len() as f64;
    (
        v.iter().map(|p| p.0).sum::<f64>() / n,
        v.iter().map(|p| p.1).sum::<f64>() / n,
    )
}

/// Fig. 14: `log10 S` against `log10 f` with the fitted slope over the band.
fn spectrum_figure(
    out: &Path,
    r: &Report,
    u: Units,
    cyl: usize,
    info: &str,
) -> Result<(), PlotError> {
    let c = &r.cylinder[cyl - 1];
    let theta = &r.spectra[cyl - 1];
    let pts: Vec<(f64, f64)> = theta
        .iter()
        .skip(1)
        .map(|&(f, s)| (f.log10(), s.log10()))
        .collect();
    let m_max = (r.samples / SPECTRUM_BAND).max(2);
    let band = &pts[..m_max];
    let (mx, my) = mean_xy(band);
    let (x0, x1) = (band[0].0, band[m_max - 1].0);
    let fit = |x: f64| my + c.spectrum_slope * (x - mx);
    let freq = match u.time {
        TimeUnit::Reduced => "f′",
        TimeUnit::S => "f (Hz)",
    };
    figure(
        &out.join("fig14_spectrum.svg"),
        format!("Fig. 14: power spectrum of Θ(t), cylinder {cyl}"),
        vec![format!(
            "S = |Θ̃(f)|²; least-squares slope {:.3} over the lowest {m_max} frequencies (f ≤ f_{{Nyquist}} / 8); {info}",
            c.spectrum_slope
        )],
        &format!("log₁₀ {freq}"),
        Panel {
            y_label: "log₁₀ S".into(),
            series: vec![
                plot::Series::new("S(f)", pts, 0),
                plot::Series::new("fit", vec![(x0, fit(x0)), (x1, fit(x1))], 1),
            ],
            weight: 1,
            y_range: None,
        },
    )
}
