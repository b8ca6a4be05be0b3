//! The paper's analysis of rotation-angle series (Secs. II and IV), for measured or simulated
//! angles `Theta_i(t_j)` sampled at equal intervals `delta t` (any units: the results are in
//! the input's units of time and angle).
//!
//! * Cross-correlation of neighbours, Eq. (1) with raw second moments (no mean subtracted):
//!   `C(i, i+1) = sum f_i f_{i+1} / sqrt(sum f_i^2 sum f_{i+1}^2)` of the short-time angles
//!   `f(t) = Theta(t + Delta t) - Theta(t)`, `Delta t = lag delta t` (Fig. 3).
//! * Autocorrelation, Eq. (21): `A(k) = c_k / c_0`, `c_k = 1/(N-k) sum_{i<N-k} (f_{i+k} - f_bar)
//!   (f_i - f_bar)` of `Delta Theta` over one interval, with Bartlett's standard error of `A(k)`
//!   for a process whose autocorrelation vanishes from lag `k` on,
//!   `sqrt((1 + 2 sum_{0<j<k} A(j)^2) / N)` (Fig. 13).
//! * Power spectrum `S(f) = |Theta~(f)|^2`, `Theta~(f_m) = (1/N) sum_j exp(2 pi i m j / N)
//!   Theta_j` at `f_m = m / (N delta t)`, and the least-squares slope of `log S` against `log f`
//!   over `1 <= m <= N / 16` (up to an eighth of the Nyquist frequency, where the sampled random
//!   walk's spectrum `1 / sin^2(pi m / N)` is within 1 % of `f^-2`) (Fig. 14).
//! * Variance of `Delta Theta(Delta t)` (the `c_0` of Eq. (21)) for `Delta t = k delta t`,
//!   `k = 1 .. K`, `K = clamp(N / 10, 2, 200)`, and `2 D`, the least-squares slope (with
//!   intercept) over the first half of those points (Fig. 15); `tau_bar >= D / omega_p^2`
//!   from Eq. (22), `D = (mean omega^2 - mean^2 omega) tau_bar` with `var omega <= omega_p^2`.
//! * Phase fractions from the total angles `Theta(n)` over the series, Eqs. (24)-(26):
//!   `t_III^-(n) = (1 - Theta(n) / Theta_max) / 2`, `t_III^+(n) = t_III^-(n - 1)` (`t_III^+(1) =
//!   0`), `t_I(n) = 1 - t_III^+(n) - t_III^-(n)`, with `Theta_max = omega_p T` for the series'
//!   duration `T`; and Eq. (27), `p(L_1) = t_I(L_1) - t_I(L_1 + 1)` for `L_1 = 0 .. L`
//!   (`t_I(0) = 1`, `t_I(L + 1) = 0`) (Fig. 17).

use rustfft::{num_complex::Complex, FftPlanner};
use serde::Serialize;

/// Highest frequency index of the spectrum fit: `m <= N / SPECTRUM_BAND`.
pub const SPECTRUM_BAND: usize = 16;

/// Equidistant angle series: `theta[i][j]` is cylinder `i + 1` at `t_0 + j interval`.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Sampling interval `delta t` (input units of time).
    pub interval: f64,
    /// One angle series per cylinder (input units of angle).
    pub theta: Vec<Vec<f64>>,
}

/// What the analysis takes besides the series.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Lag of the short-time angles of the cross-correlation, in samples (>= 1).
    pub lag: usize,
    /// Largest lag of the autocorrelation, in samples.
    pub max_lag: usize,
    /// Rolling angular velocity `omega_p` (input units of angle per unit of time, > 0).
    pub omega_p: f64,
}

/// A refused series or option: names it and its value.
#[derive(Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AnalysisError {
    /// Too few samples for the estimators.
    #[error("samples: {samples}, need at least {min}")]
    TooShort {
        /// Samples in the series.
        samples: usize,
        /// The fewest the analysis takes.
        min: usize,
    },
    /// No cylinder columns.
    #[error("no angle columns theta1, theta2, ...")]
    NoCylinders,
    /// An option out of its range.
    #[error("{name} = {value}: {expected}")]
    Option {
        /// The option's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: String,
    },
}

/// One cylinder's temporal analysis (Figs. 13-15).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Cylinder {
    /// `A(k)`, `k = 0 .. max_lag`.
    pub autocorrelation: Vec<f64>,
    /// Bartlett's standard error of `A(k)`, `k = 0 .. max_lag`.
    pub bartlett: Vec<f64>,
    /// Slope of `log S` against `log f` over `1 <= m <= N / 16`.
    pub spectrum_slope: f64,
    /// `[Delta t, var Delta Theta(Delta t)]`.
    pub variance: Vec<[f64; 2]>,
    /// `2 D`: slope of the variance over the first half of its points.
    pub two_d: f64,
    /// `D / omega_p^2`.
    pub tau_bar_lower_bound: f64,
}

/// Phase fractions from the total angles (Figs. 16-17).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Phase {
    /// `omega_p T`.
    pub theta_max: f64,
    /// `t_I(n)`, `n = 1 .. L`.
    #[serde(rename = "t_I")]
    pub t_i: Vec<f64>,
    /// `t_III^+(n)`.
    #[serde(rename = "t_III_plus")]
    pub t_iii_plus: Vec<f64>,
    /// `t_III^-(n)`.
    #[serde(rename = "t_III_minus")]
    pub t_iii_minus: Vec<f64>,
    /// `p(L_1)`, `L_1 = 0 .. L`.
    #[serde(rename = "p_L1")]
    pub p_l1: Vec<f64>,
}

/// The whole analysis: `rollchain analyze --json` prints it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    /// Samples per cylinder `N`.
    pub samples: usize,
    /// Sampling interval `delta t`.
    pub interval: f64,
    /// Number of cylinders `L`.
    pub cylinders: usize,
    /// `C(i, i+1)`, `i = 1 .. L-1` (`null` where a cylinder does not move).
    pub cross_correlation: Vec<f64>,
    /// Per cylinder.
    pub cylinder: Vec<Cylinder>,
    /// Phase fractions.
    pub phase: Phase,
    /// `(f_m, S(f_m))`, `m = 0 .. N/2`, per cylinder (for the figures; not in the JSON).
    #[serde(skip)]
    pub spectra: Vec<Vec<(f64, f64)>>,
}

/// The fewest samples the analysis takes: the spectrum fit needs two frequencies.
pub const MIN_SAMPLES: usize = 2 * SPECTRUM_BAND;

/// Analyses `series` (module docs).
pub fn analyze(series: &Series, opt: &Options) -> Result<Report, AnalysisError> {
    let l = series.theta.len();
    if l == 0 {
        return Err(AnalysisError::NoCylinders);
    }
    let n = series.theta[0].len();
    if n < MIN_SAMPLES {
        return Err(AnalysisError::TooShort {
            samples: n,
            min: MIN_SAMPLES,
        });
    }
    check_options(opt, n)?;
    let dt = series.interval;
    let short: Vec<Vec<f64>> = series
        .theta
        .iter()
        .map(|th| increments(th, opt.lag))
        .collect();
    let cross_correlation = short
        .windows(2)
        .map(|p| cross_correlation(&p[0], &p[1]))
        .collect();
    let k_var = (n / 10).clamp(2, 200);
    let mut spectra = Vec::with_capacity(l);
    let cylinder = series
        .theta
        .iter()
        .map(|th| {
            let d1 = increments(th, 1);
            let a = autocorrelation(&d1, opt.max_lag);
            let bartlett = bartlett(&a, d1.len());
            let (f, s) = spectrum(th, dt);
            let m_max = (n / SPECTRUM_BAND).max(2);
            let spectrum_slope = slope(
                &f[1..=m_max].iter().map(|x| x.ln()).collect::<Vec<_>>(),
                &s[1..=m_max].iter().map(|x| x.ln()).collect::<Vec<_>>(),
            );
            spectra.push(f.iter().copied().zip(s.iter().copied()).collect());
            let variance = variance_curve(th, dt, k_var);
            let half = (variance.len() / 2).max(2);
            let (x, y): (Vec<f64>, Vec<f64>) =
                variance[..half].iter().map(|p| (p[0], p[1])).unzip();
            let two_d = slope(&x, &y);
            Cylinder {
                autocorrelation: a,
                bartlett,
                spectrum_slope,
                variance,
                two_d,
                tau_bar_lower_bound: 0.5 * two_d / (opt.omega_p * opt.omega_p),
            }
        })
        .collect();
    let totals: Vec<f64> = series.theta.iter().map(|th| th[n - 1] - th[0]).collect();
    let theta_max = opt.omega_p * dt * (n - 1) as f64;
    Ok(Report {
        samples: n,
        interval: dt,
        cylinders: l,
        cross_correlation,
        cylinder,
        phase: phase(&totals, theta_max),
        spectra,
    })
}

fn check_options(opt: &Options, n: usize) -> Result<(), AnalysisError> {
    let bad = |name, value: f64, expected: String| AnalysisError::Option {
        name,
        value,
        expected,
    };
    if opt.lag < 1 || opt.lag > n - 2 {
        return Err(bad(
            "lag",
            opt.lag as f64,
            format!("between 1 and {} (samples - 2)", n - 2),
        ));
    }
    if opt.max_lag > n - 2 {
        return Err(bad(
            "max_lag",
            opt.max_lag as f64,
            format!("at most {} (samples - 2)", n - 2),
        ));
    }
    if !(opt.omega_p > 0.0 && opt.omega_p.is_finite()) {
        return Err(bad("omega_p", opt.omega_p, "positive and finite".into()));
    }
    Ok(())
}

/// `Theta(t_{j + lag}) - Theta(t_j)`, `j = 0 .. N - lag`.
pub fn increments(theta: &[f64], lag: usize) -> Vec<f64> {
    theta
        .iter()
        .zip(&theta[lag..])
        .map(|(a, b)| b - a)
        .collect()
}

/// Eq. (1) with raw second moments; NaN if either series is identically zero.
pub fn cross_correlation(a: &[f64], b: &[f64]) -> f64 {
    let ab: f64 = a.iter().zip(b).map(|(x, y)| x * y).sum();
    let aa: f64 = a.iter().map(|x| x * x).sum();
    let bb: f64 = b.iter().map(|x| x * x).sum();
    if aa == 0.0 || bb == 0.0 {
        return f64::NAN;
    }
    ab / (aa.sqrt() * bb.sqrt())
}

/// Eq. (21): `A(k) = c_k / c_0`, `k = 0 ..= max_lag` (NaN for a constant series).
pub fn autocorrelation(f: &[f64], max_lag: usize) -> Vec<f64> {
    let n = f.len();
    let mean = f.iter().sum::<f64>() / n as f64;
    let c = |k: usize| {
        let s: f64 = f[k..]
            .iter()
            .zip(f)
            .map(|(a, b)| (a - mean) * (b - mean))
            .sum();
        s / (n - k) as f64
    };
    let c0 = c(0);
    (0..=max_lag.min(n - 1)).map(|k| c(k) / c0).collect()
}

/// Bartlett's standard error of `A(k)` for a series of `n` values whose autocorrelation
/// vanishes from lag `k` on: `sqrt((1 + 2 sum_{0<j<k} A(j)^2) / n)`.
pub fn bartlett(a: &[f64], n: usize) -> Vec<f64> {
    let mut sum = 0.0;
    (0..a.len())
        .map(|k| {
            if k >= 2 {
                sum += a[k - 1] * a[k - 1];
            }
            ((1.0 + 2.0 * sum) / n as f64).sqrt()
        })
        .collect()
}

/// `(f_m, S(f_m))` for `m = 0 .. N / 2`: `S = |Theta~|^2`, `Theta~(f_m) = (1/N) sum_j
/// exp(2 pi i m j / N) Theta_j`, `f_m = m / (N dt)`.
pub fn spectrum(theta: &[f64], dt: f64) -> (Vec<f64>, Vec<f64>) {
    let n = theta.len();
    let mut buf: Vec<Complex<f64>> = theta.iter().map(|&x| Complex::new(x, 0.0)).collect();
    // exp(+2 pi i m j / N) is the inverse transform (unnormalised).
    FftPlanner::new().plan_fft_inverse(n).process(&mut buf);
    let scale = 1.0 / n as f64;
    (0..=n / 2)
        .map(|m| (m as f64 / (n as f64 * dt), (buf[m] * scale).norm_sqr()))
        .unzip()
}

/// `[k dt, var(Theta(t + k dt) - Theta(t))]` (the `c_0` of Eq. (21)), `k = 1 ..= k_max`.
pub fn variance_curve(theta: &[f64], dt: f64, k_max: usize) -> Vec<[f64; 2]> {
    (1..=k_max)
        .map(|k| {
            let d = increments(theta, k);
            let mean = d.iter().sum::<f64>() / d.len() as f64;
            let var = d.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / d.len() as f64;
            [k as f64 * dt, var]
        })
        .collect()
}

/// Least-squares slope of `y` against `x` (with intercept).
pub fn slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

/// Eqs. (24)-(27) from the total angles `totals[n - 1] = Theta(n)` and `theta_max`.
pub fn phase(totals: &[f64], theta_max: f64) -> Phase {
    let l = totals.len();
    let t_iii_minus: Vec<f64> = totals
        .iter()
        .map(|th| 0.5 * (1.0 - th / theta_max))
        .collect();
    let t_iii_plus: Vec<f64> = (0..l)
        .map(|n| if n == 0 { 0.0 } else { t_iii_minus[n - 1] })
        .collect();
    let t_i: Vec<f64> = (0..l)
        .map(|n| 1.0 - t_iii_plus[n] - t_iii_minus[n])
        .collect();
    let t_at = |n: usize| match n {
        0 => 1.0,
        n if n > l => 0.0,
        n => t_i[n - 1],
    };
    let p_l1 = (0..=l).map(|l1| t_at(l1) - t_at(l1 + 1)).collect();
    Phase {
        theta_max,
        t_i,
        t_iii_plus,
        t_iii_minus,
        p_l1,
    }
}
