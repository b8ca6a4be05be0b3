//! Closed-form results of Sec. III B and III C of the paper, each derived again before being
//! encoded (see `docs/errata.md` for where the printed text differs).
//!
//! Units: forces in m g, time `t' = t g / v_p`, angular velocity `omega' = omega R / v_p`.
//! Sign conventions as in the kernel: `T_k = -mu_k sgn(omega'_k + omega'_{k+1}) N_k`,
//! `S_i = N_i - N_{i-1}` (positive along the plane's motion), `R_i = 1 - T_i + T_{i-1}`.
//!
//! Powers `alpha^L` and `((1 + mu) / (1 - mu))^i` are evaluated through logarithms, and the
//! counter-rotating weights through `alpha^(l - L3)` (never above 1), so long chains do not
//! overflow; a result that is still not representable is an [`OracleError`], never inf/NaN.

use rollchain::Control;
use serde::Serialize;

/// Friction coefficients (dimensionless).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Coefficients {
    /// Cylinder-cylinder `mu`.
    pub mu: f64,
    /// Cylinder-plane `mu'`.
    pub mu_plane: f64,
    /// Cylinder-wall `mu''`.
    pub mu_wall: f64,
}

/// A closed form that has no finite value for these parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct OracleError {
    /// Which quantity.
    pub quantity: &'static str,
    /// Why.
    pub reason: &'static str,
}

impl core::fmt::Display for OracleError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "oracle: {} is undefined: {}", self.quantity, self.reason)
    }
}
impl std::error::Error for OracleError {}

fn finite(quantity: &'static str, x: f64) -> Result<f64, OracleError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(OracleError {
            quantity,
            reason: "not representable as a finite f64",
        })
    }
}

/// `T* = -mu' (1 - mu) / (2 (1 - mu mu'))`, Eq. (14): a cylinder sliding on the plane with both
/// interparticle contacts sliding accelerates at `4 (T_{i-1} - T*)`.
pub fn t_star(mu: f64, mu_plane: f64) -> f64 {
    -mu_plane * (1.0 - mu) / (2.0 * (1.0 - mu * mu_plane))
}

/// Eq. (14)'s residual on a chain whose contacts all slide forward: the largest
/// `|a_i - 4 (T_{i-1} - T*)|` over the interior cylinders `i = 2..=L-1`, with `tangential`
/// `T_0..T_L` and `accel` `a_1..a_L` (0 for a chain without interior cylinders).
pub fn eq14_residual(mu: f64, mu_plane: f64, tangential: &[f64], accel: &[f64]) -> f64 {
    let ts = t_star(mu, mu_plane);
    let interior = 2..accel.len();
    interior
        .map(|i| (accel[i - 1] - 4.0 * (tangential[i - 1] - ts)).abs())
        .fold(0.0, f64::max)
}

/// `N* = -T* / mu`: the largest normal force on the left of a cylinder that still allows it
/// to roll (phase I). Infinite for `mu = 0` is an error.
pub fn n_star(mu: f64, mu_plane: f64) -> Result<f64, OracleError> {
    finite("N*", -t_star(mu, mu_plane) / mu)
}

/// `T** = T* + mu mu'^2 / (2 (1 - mu mu'))`, Eq. (20): upper bound of the left boundary force
/// of a long counter-rotating array.
pub fn t_star_star(mu: f64, mu_plane: f64) -> f64 {
    t_star(mu, mu_plane) + mu * mu_plane * mu_plane / (2.0 * (1.0 - mu * mu_plane))
}

/// `alpha = (1 + mu') / (1 - mu')` (Sec. III B 2); infinite at `mu' = 1` is an error.
pub fn alpha(mu_plane: f64) -> Result<f64, OracleError> {
    if mu_plane >= 1.0 {
        return Err(OracleError {
            quantity: "alpha",
            reason: "mu' >= 1",
        });
    }
    Ok((1.0 + mu_plane) / (1.0 - mu_plane))
}

/// `ln alpha`, computed as `ln(1 + mu') - ln(1 - mu')` (accurate for small `mu'`).
fn ln_alpha(mu_plane: f64) -> Result<f64, OracleError> {
    alpha(mu_plane)?;
    Ok(mu_plane.ln_1p() - (-mu_plane).ln_1p())
}

/// Phase-I tangential force `T_i = ((1 + mu) / (1 - mu))^(i - 1) T_1` with
/// `T_1 = -mu (1 + mu'') N_0 / (1 - mu)`, for `i >= 1` (Sec. III B 1). Needs `mu < 1`.
pub fn phase1_tangential(mu: f64, mu_wall: f64, n0: f64, i: usize) -> Result<f64, OracleError> {
    if mu >= 1.0 {
        return Err(OracleError {
            quantity: "phase-I force",
            reason: "mu >= 1: no rolling phase exists",
        });
    }
    if i == 0 {
        return Ok(-mu_wall * n0);
    }
    let t1 = -mu * (1.0 + mu_wall) * n0 / (1.0 - mu);
    let ln_q = mu.ln_1p() - (-mu).ln_1p();
    finite("phase-I force", t1 * ((i - 1) as f64 * ln_q).exp())
}

/// The printed right-hand side of the paper's bound on the phase-I length,
/// `X = 1 - [ln(N_0 / N*) + ln(1 + mu'') - ln(1 - mu)] / ln((1 + mu) / (1 - mu))`.
/// `X` is where `N_i` of the phase-I recurrence reaches `N*` (`N_X = N*`).
pub fn phase1_bound(c: &Coefficients, n0: f64) -> Result<f64, OracleError> {
    let ns = n_star(c.mu, c.mu_plane)?;
    if n0.is_nan() || n0 <= 0.0 || c.mu >= 1.0 || c.mu <= 0.0 {
        return Err(OracleError {
            quantity: "phase-I bound",
            reason: "needs N_0 > 0 and 0 < mu < 1",
        });
    }
    let ln_q = c.mu.ln_1p() - (-c.mu).ln_1p();
    finite(
        "phase-I bound",
        1.0 - ((n0 / ns).ln() + c.mu_wall.ln_1p() - (-c.mu).ln_1p()) / ln_q,
    )
}

/// Length `L_1` of phase I built from the left at left force `N_0` (for `mu'' = mu`, or when
/// cylinder 1 rolls): cylinder `i + 1` joins while `T_i >= T*`, so `X < L_1 <= X + 1`, i.e.
/// `L_1 = floor(X) + 1`, clamped to `0..=cylinders`. (The paper prints `L_1 <= X`; see
/// `docs/errata.md`.)
pub fn phase1_length(c: &Coefficients, n0: f64, cylinders: usize) -> Result<usize, OracleError> {
    let x = phase1_bound(c, n0)?;
    Ok(((x.floor() + 1.0).max(0.0) as usize).min(cylinders))
}

/// `1 / (1 - alpha^(-L3))` times `mu'`, with its limit `1 / (2 L3)` at `mu' = 0`.
fn mu_over_one_minus(mu_plane: f64, l3: usize, ln_a: f64) -> f64 {
    if mu_plane == 0.0 {
        1.0 / (2.0 * l3 as f64)
    } else {
        mu_plane / -(-(l3 as f64) * ln_a).exp_m1()
    }
}

/// Eq. (17): acceleration `d omega'_{i0+1} / d t'` of a counter-rotating array of `l3`
/// cylinders whose internal contacts stick and whose plane contacts slide (`omega' < 1`),
/// from its boundary forces `T_{i0}` (`t_left`) and `T_{i0+L3}` (`t_right`):
/// `omega_dot / (4 mu') = [(-1)^(L3+1) T+_{i0+L3} + alpha^L3 T+_{i0}] / (alpha^L3 - 1)`,
/// `T+ = T + mu'/2`. Cylinder `i0 + 1 + l` accelerates at `(-1)^l` times this.
pub fn counter_rotating_accel(
    mu_plane: f64,
    l3: usize,
    t_left: f64,
    t_right: f64,
) -> Result<f64, OracleError> {
    if l3 == 0 {
        return Err(OracleError {
            quantity: "counter-rotating acceleration",
            reason: "empty array (L3 = 0)",
        });
    }
    let ln_a = ln_alpha(mu_plane)?;
    let e = (-(l3 as f64) * ln_a).exp(); // alpha^-L3 <= 1
    let sign = if l3.is_multiple_of(2) { -1.0 } else { 1.0 }; // (-1)^(L3+1)
    let tl = t_left + mu_plane / 2.0;
    let tr = t_right + mu_plane / 2.0;
    finite(
        "counter-rotating acceleration",
        4.0 * mu_over_one_minus(mu_plane, l3, ln_a) * (tl + sign * e * tr),
    )
}

/// Weight `p_l = (alpha^l - 1) / (alpha^L3 - 1)` of Eq. (18) (`l / L3` at `mu' = 0`).
pub fn weight(mu_plane: f64, l3: usize, l: usize) -> Result<f64, OracleError> {
    let ln_a = ln_alpha(mu_plane)?;
    if mu_plane == 0.0 {
        return Ok(l as f64 / l3 as f64);
    }
    let num = -(-(l as f64) * ln_a).exp_m1();
    let den = -(-(l3 as f64) * ln_a).exp_m1();
    finite("p_l", ((l as f64 - l3 as f64) * ln_a).exp() * num / den)
}

/// Eq. (18): `T_{i0+l} = -mu'/2 + (-1)^l [(1 - p_l) T+_{i0} + p_l (-1)^L3 T+_{i0+L3}]`.
pub fn counter_rotating_tangential(
    mu_plane: f64,
    l3: usize,
    t_left: f64,
    t_right: f64,
    l: usize,
) -> Result<f64, OracleError> {
    let p = weight(mu_plane, l3, l)?;
    let h = mu_plane / 2.0;
    let sl = if l.is_multiple_of(2) { 1.0 } else { -1.0 };
    let s3 = if l3.is_multiple_of(2) { 1.0 } else { -1.0 };
    Ok(-h + sl * ((1.0 - p) * (t_left + h) + p * s3 * (t_right + h)))
}

/// One cylinder sliding on the plane (`omega' < 1`) between walls, total compression `C`,
/// rotating with sign `sigma = sgn(omega')`:
/// `d omega'/d t' = 2 mu' / (1 - mu' mu'' sigma) - 2 mu'' sigma C`. With `mu'' = 0`: `2 mu'`
/// (Fig. 5).
pub fn one_cylinder_accel(mu_plane: f64, mu_wall: f64, total: f64, sigma: f64) -> f64 {
    2.0 * mu_plane / (1.0 - mu_plane * mu_wall * sigma) - 2.0 * mu_wall * sigma * total
}

/// Two counter-rotating cylinders between frictionless walls: Eq. (17) with
/// `T_0 = T_2 = 0`, `d omega'_1 / d t' = 2 mu'^2` (Fig. 6).
pub fn two_cylinder_accel(mu_plane: f64) -> f64 {
    2.0 * mu_plane * mu_plane
}

/// The transient structure the chain builds from rest: phase I (cylinders `1..=L1` rolling,
/// `omega' = 1`, interparticle contacts sliding) followed by a counter-rotating array
/// (cylinders `L1+1..=L`, internal contacts sticking, plane contacts sliding) that accelerates
/// collectively by Eq. (17) until its cylinders reach `+-1`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TwoPhase {
    /// Phase-I length `L1`.
    pub l1: usize,
    /// `N_0..N_L`.
    pub normal: Vec<f64>,
    /// `T_0..T_L`.
    pub tangential: Vec<f64>,
    /// `R_1..R_L`.
    pub reaction: Vec<f64>,
    /// `S_1..S_L`.
    pub plane: Vec<f64>,
    /// `d omega'_{L1+1} / d t'` by Eq. (17) (0 when `L1 = L`).
    pub accel: f64,
    /// Every phase-I cylinder can roll: `S_i <= mu' R_i`.
    pub phase1_holds: bool,
    /// Every internal contact of the array sticks: `|T_k| <= mu N_k` (Eq. (19)).
    pub array_sticks: bool,
    /// All `N_k >= 0`, `R_i >= 0`.
    pub admissible: bool,
}

/// Evaluates [`TwoPhase`] for phase-I length `l1` at compression `value` (total or left force,
/// per `control`). Frictionless walls are assumed at the array's ends when they are walls;
/// with `mu'' > 0` the wall force takes the sign of the array's eventual rotation.
pub fn two_phase(
    cylinders: usize,
    c: &Coefficients,
    control: Control,
    value: f64,
    l1: usize,
) -> Result<TwoPhase, OracleError> {
    let l = cylinders;
    let mu_k = |k: usize| if k == 0 || k == l { c.mu_wall } else { c.mu };
    // Affine functions of N_0: (u, v) means u N_0 + v.
    let mut n = vec![(1.0, 0.0); l + 1];
    let mut t = vec![(0.0, 0.0); l + 1];
    t[0] = (-c.mu_wall, 0.0);
    for i in 1..=l1.min(l) {
        let f = (1.0 + mu_k(i - 1)) / (1.0 - mu_k(i));
        n[i] = (n[i - 1].0 * f, n[i - 1].1 * f);
        t[i] = (-mu_k(i) * n[i].0, -mu_k(i) * n[i].1);
    }
    let l3 = l - l1.min(l);
    let mut accel = 0.0;
    let n0;
    if l3 == 0 {
        n0 = match control {
            Control::Total => (value - n[l].1) / (1.0 + n[l].0),
            Control::Left => value,
        };
    } else {
        let i0 = l1;
        // Left boundary force of the array: sliding with sigma = +1 after phase I; at the wall
        // (L1 = 0) the array's first cylinder ends positive when mu'' is small (sign assumed +).
        let tl = if i0 == 0 { (-c.mu_wall, 0.0) } else { t[i0] };
        let sigma_r = if !l3.is_multiple_of(2) { 1.0 } else { -1.0 };
        // N_L (1 - mu' mu'' sigma_L) = N_i0 + mu' T_i0 + mu' L3   (Eq. (15) at the right end)
        let d = 1.0 - c.mu_plane * c.mu_wall * sigma_r;
        let nl = (
            (n[i0].0 + c.mu_plane * tl.0) / d,
            (n[i0].1 + c.mu_plane * tl.1 + c.mu_plane * l3 as f64) / d,
        );
        n0 = match control {
            Control::Total => (value - nl.1) / (1.0 + nl.0),
            Control::Left => value,
        };
        let ev = |p: (f64, f64)| p.0 * n0 + p.1;
        let t_left = ev(tl);
        let n_l = ev(nl);
        let t_right = -c.mu_wall * sigma_r * n_l;
        accel = counter_rotating_accel(c.mu_plane, l3, t_left, t_right)?;
        let n_i0 = ev(n[i0]);
        for j in 1..=l3 {
            let tk = counter_rotating_tangential(c.mu_plane, l3, t_left, t_right, j)?;
            t[i0 + j] = (0.0, tk);
            // Eq. (15): N_i = N_i0 + mu' (i - i0) - mu' (T_i - T_i0)
            n[i0 + j] = (
                0.0,
                n_i0 + c.mu_plane * j as f64 - c.mu_plane * (tk - t_left),
            );
        }
        t[i0] = (0.0, t_left);
        n[i0] = (0.0, n_i0);
    }
    let normal: Vec<f64> = n.iter().map(|p| p.0 * n0 + p.1).collect();
    let tangential: Vec<f64> = t.iter().map(|p| p.0 * n0 + p.1).collect();
    let reaction: Vec<f64> = (1..=l)
        .map(|i| 1.0 - tangential[i] + tangential[i - 1])
        .collect();
    let plane: Vec<f64> = (1..=l).map(|i| normal[i] - normal[i - 1]).collect();
    let tol = 1e-12;
    let phase1_holds =
        (1..=l1.min(l)).all(|i| plane[i - 1].abs() <= c.mu_plane * reaction[i - 1] + tol);
    let array_sticks = (l1 + 1..l).all(|k| tangential[k].abs() <= c.mu * normal[k] + tol);
    let admissible = normal.iter().all(|&x| x >= -tol) && reaction.iter().all(|&x| x >= -tol);
    for x in normal.iter().chain(&tangential).chain(&reaction) {
        finite("two-phase forces", *x)?;
    }
    Ok(TwoPhase {
        l1: l1.min(l),
        normal,
        tangential,
        reaction,
        plane,
        accel,
        phase1_holds,
        array_sticks,
        admissible,
    })
}

/// The steady pattern reached from rest, predicted from the transient structure: the longest
/// phase I whose cylinders can all roll and all spin up from rest, then the counter-rotating array, whose first cylinder
/// ends at `sgn(accel)` and the others alternate.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PatternPrediction {
    /// `+`/`-` per cylinder.
    pub pattern: String,
    /// The transient structure it comes from.
    pub transient: TwoPhase,
    /// Leading `+` of the pattern: `L1`, plus one when the array's first cylinder ends positive.
    pub leading_plus: usize,
}

/// Accelerations `d omega'_i / d t'` just after the start from rest, when every cylinder
/// slides on the plane (`omega' < 1`) and every contact slides with `sigma = +1` (all
/// cylinders turn the same way). With `m_k = mu_k`: `N_i (1 - mu' mu_i) = N_{i-1} (1 - mu'
/// mu_{i-1}) + mu'`, `T_k = -mu_k N_k`, `a_i = 2 (T_{i-1} + T_i + N_i - N_{i-1})`; for an interior
/// cylinder `a_i = 4 (T_{i-1} - T*)`, Eq. (14).
pub fn all_sliding_accel(
    cylinders: usize,
    c: &Coefficients,
    control: Control,
    value: f64,
) -> Vec<f64> {
    let l = cylinders;
    let mu_k = |k: usize| if k == 0 || k == l { c.mu_wall } else { c.mu };
    let mut n = vec![(1.0, 0.0); l + 1];
    for i in 1..=l {
        let d = 1.0 - c.mu_plane * mu_k(i);
        let f = (1.0 - c.mu_plane * mu_k(i - 1)) / d;
        n[i] = (n[i - 1].0 * f, n[i - 1].1 * f + c.mu_plane / d);
    }
    let n0 = match control {
        Control::Total => (value - n[l].1) / (1.0 + n[l].0),
        Control::Left => value,
    };
    let nv: Vec<f64> = n.iter().map(|p| p.0 * n0 + p.1).collect();
    let t: Vec<f64> = (0..=l).map(|k| -mu_k(k) * nv[k]).collect();
    (1..=l)
        .map(|i| 2.0 * (t[i - 1] + t[i] + nv[i] - nv[i - 1]))
        .collect()
}

/// Predicts the steady pattern from rest (see [`PatternPrediction`]). `None` when the
/// structure is not self-consistent (an array contact that would slip, an inadmissible force,
/// or an array at exactly zero acceleration), or when the start from rest makes it ambiguous.
///
/// The rule, checked against the simulation over random parameters (`docs/errata.md`, E1):
/// a cylinder whose initial acceleration from rest ([`all_sliding_accel`]) is negative may
/// never join phase I, so the prediction is the longest self-consistent phase I within the
/// leading run of positive initial accelerations, followed by the counter-rotating array. When
/// no such structure is self-consistent (the transient has more parts than phase I and one
/// array, and which of them wins is a race), no pattern is predicted.
pub fn steady_pattern(
    cylinders: usize,
    c: &Coefficients,
    control: Control,
    value: f64,
) -> Result<Option<PatternPrediction>, OracleError> {
    let start = all_sliding_accel(cylinders, c, control, value);
    let max_l1 = start.iter().take_while(|&&a| a > 0.0).count();
    pattern_with_phase1_at_most(cylinders, c, control, value, max_l1)
}

/// The pattern a chain whose left part already rolls settles into when the compression moves
/// slowly (quasi-static drive): the longest self-consistent phase I, without the start-up cap
/// of [`steady_pattern`] (phase I persists where a start from rest would not build it).
pub fn rolling_pattern(
    cylinders: usize,
    c: &Coefficients,
    control: Control,
    value: f64,
) -> Result<Option<PatternPrediction>, OracleError> {
    pattern_with_phase1_at_most(cylinders, c, control, value, cylinders)
}

fn pattern_with_phase1_at_most(
    cylinders: usize,
    c: &Coefficients,
    control: Control,
    value: f64,
    max_l1: usize,
) -> Result<Option<PatternPrediction>, OracleError> {
    let mut best = None;
    for l1 in 0..=max_l1 {
        if l1 > 0 && c.mu >= 1.0 {
            break;
        }
        let s = two_phase(cylinders, c, control, value, l1)?;
        if s.phase1_holds {
            best = Some(s);
        } else {
            break;
        }
    }
    let Some(s) = best else { return Ok(None) };
    if !s.admissible || !s.array_sticks || (s.l1 < cylinders && s.accel == 0.0) {
        return Ok(None);
    }
    let mut pattern = "+".repeat(s.l1);
    let mut sign = s.accel > 0.0;
    for _ in s.l1..cylinders {
        pattern.push(if sign { '+' } else { '-' });
        sign = !sign;
    }
    let leading_plus = pattern.chars().take_while(|&ch| ch == '+').count();
    Ok(Some(PatternPrediction {
        pattern,
        transient: s,
        leading_plus,
    }))
}
