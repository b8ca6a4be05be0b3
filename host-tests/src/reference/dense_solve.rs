//! The dense solve, an independent implementation of the same scheme for tests: the full
//! linear system of the paper's Eqs. (8)-(10) with the sign-ansatz contact laws, `5 L + 2`
//! unknowns, assembled as a dense matrix and solved by Gaussian elimination with partial
//! pivoting (O(L^3)). It shares no code with the kernel's O(L) recurrence.

use rollchain::Control;

/// Forces and accelerations from the dense solve.
#[derive(Clone, Debug, PartialEq)]
pub struct DenseSolution {
    /// `N_0..N_L`.
    pub normal: Vec<f64>,
    /// `T_0..T_L`.
    pub tangential: Vec<f64>,
    /// `R_1..R_L`.
    pub reaction: Vec<f64>,
    /// `S_1..S_L`.
    pub plane: Vec<f64>,
    /// `d omega'_i / d t'`.
    pub accel: Vec<f64>,
}

fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Solves `A x = b` for `K` right-hand sides at once (Gaussian elimination with partial
/// pivoting); `None` when a pivot is `singular`.
pub fn gauss<const K: usize>(
    mut a: Vec<Vec<f64>>,
    mut b: Vec<[f64; K]>,
    singular: impl Fn(f64) -> bool,
) -> Option<Vec<[f64; K]>> {
    let n = b.len();
    for col in 0..n {
        let p = (col..n).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        if singular(a[p][col]) {
            return None;
        }
        a.swap(col, p);
        b.swap(col, p);
        let pivot_row = a[col].clone();
        let pb = b[col];
        for r in col + 1..n {
            let f = a[r][col] / pivot_row[col];
            if f != 0.0 {
                for (x, p) in a[r][col..].iter_mut().zip(&pivot_row[col..]) {
                    *x -= f * p;
                }
                for (x, p) in b[r].iter_mut().zip(pb) {
                    *x -= f * p;
                }
            }
        }
    }
    let mut x = vec![[0.0; K]; n];
    for r in (0..n).rev() {
        let mut s = [0.0; K];
        for c in r + 1..n {
            for (sk, xk) in s.iter_mut().zip(x[c]) {
                *sk += a[r][c] * xk;
            }
        }
        for k in 0..K {
            x[r][k] = (b[r][k] - s[k]) / a[r][r];
        }
    }
    Some(x)
}

/// The dense solve at angular velocities `omega` and compression `c`.
pub fn solve(
    mu: f64,
    mu_plane: f64,
    mu_wall: f64,
    control: Control,
    c: f64,
    omega: &[f64],
) -> Option<DenseSolution> {
    let l = omega.len();
    let w = |i: usize| {
        if i == 0 || i == l + 1 {
            0.0
        } else {
            omega[i - 1]
        }
    };
    // unknown indices
    let n_ = |k: usize| k;
    let t_ = |k: usize| l + 1 + k;
    let r_ = |i: usize| 2 * (l + 1) + (i - 1);
    let s_ = |i: usize| 2 * (l + 1) + l + (i - 1);
    let a_ = |i: usize| 2 * (l + 1) + 2 * l + (i - 1);
    let size = 5 * l + 2;
    let mut m = vec![vec![0.0; size]; size];
    let mut rhs = vec![0.0; size];
    let mut row = 0;
    for i in 1..=l {
        // (8) N_i - N_{i-1} - S_i = 0
        m[row][n_(i)] = 1.0;
        m[row][n_(i - 1)] = -1.0;
        m[row][s_(i)] = -1.0;
        row += 1;
        // (9) R_i + T_i - T_{i-1} = 1
        m[row][r_(i)] = 1.0;
        m[row][t_(i)] = 1.0;
        m[row][t_(i - 1)] = -1.0;
        rhs[row] = 1.0;
        row += 1;
        // (10) a_i / 2 - T_{i-1} - T_i - S_i = 0
        m[row][a_(i)] = 0.5;
        m[row][t_(i - 1)] = -1.0;
        m[row][t_(i)] = -1.0;
        m[row][s_(i)] = -1.0;
        row += 1;
        // plane: S_i - mu' sgn(1 - omega_i) R_i = 0
        m[row][s_(i)] = 1.0;
        m[row][r_(i)] = -mu_plane * sgn(1.0 - w(i));
        row += 1;
    }
    for k in 0..=l {
        let mu_k = if k == 0 || k == l { mu_wall } else { mu };
        // T_k + mu_k sgn(omega_k + omega_{k+1}) N_k = 0
        m[row][t_(k)] = 1.0;
        m[row][n_(k)] = mu_k * sgn(w(k) + w(k + 1));
        row += 1;
    }
    match control {
        Control::Total => {
            m[row][n_(0)] = 1.0;
            m[row][n_(l)] = 1.0;
        }
        Control::Left => m[row][n_(0)] = 1.0,
    }
    rhs[row] = c;
    let x: Vec<f64> = gauss(m, rhs.into_iter().map(|r| [r]).collect(), |p| p == 0.0)?
        .into_iter()
        .map(|[v]| v)
        .collect();
    Some(DenseSolution {
        normal: (0..=l).map(|k| x[n_(k)]).collect(),
        tangential: (0..=l).map(|k| x[t_(k)]).collect(),
        reaction: (1..=l).map(|i| x[r_(i)]).collect(),
        plane: (1..=l).map(|i| x[s_(i)]).collect(),
        accel: (1..=l).map(|i| x[a_(i)]).collect(),
    })
}

/// One explicit step of the same scheme from the dense solve; `None` when singular.
pub fn step(
    mu: f64,
    mu_plane: f64,
    mu_wall: f64,
    control: Control,
    c: f64,
    omega: &[f64],
    dt: f64,
) -> Option<Vec<f64>> {
    let s = solve(mu, mu_plane, mu_wall, control, c, omega)?;
    Some(
        omega
            .iter()
            .zip(&s.accel)
            .map(|(w, a)| w + dt * a)
            .collect(),
    )
}
