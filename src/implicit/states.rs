//! The active-set iteration over contact states, with the hyperstatic selection rule (see the
//! parent module's docs).

use super::*;

/// The active-set iteration (see the module docs). On success `m` holds the consistent
/// states.
#[allow(clippy::too_many_arguments)]
pub(super) fn implicit_solve<F: Float, W: Walls<F>, const L: usize>(
    p: &Params<F, W>,
    control: Control,
    c: F,
    dt: F,
    omega: &[F; L],
    m: &mut Implicit<L>,
    t: F,
    first: Solution<F, L>,
    frozen: Option<&Frozen<L>>,
) -> Result<Solution<F, L>, StepError> {
    let z = F::ZERO;
    // `first` is the solve of the states in `m`.
    let mut x = first;
    let mut solved = true;
    let mu = p.mu();
    let mup = p.mu_plane();
    let muw = p.mu_wall();
    let eps = ulps::<F>(SWEEP_ULPS);
    let mut flipped = [false; L];
    let mut flipped_right = false;
    for _ in 0..m.max_iterations {
        if !solved {
            solve_states(p, control, c, dt, omega, m, &mut x).map_err(|d| d.at(t))?;
        }
        solved = false;
        for j in 0..L {
            let fin = x.n[j].is_finite()
                && x.t[j].is_finite()
                && x.s[j].is_finite()
                && x.omega[j].is_finite();
            if !fin {
                return Err(StepError::NotFinite {
                    quantity: "omega",
                    index: j + 1,
                    time: t.to_f64(),
                });
            }
        }
        let mut changed = false;
        let mut sticking = false;
        let mut release = [false; L]; // plane j
        let mut release_c = [false; L]; // contact j (0..L-1)
        let mut release_r = false;
        let mut next = *m;
        // Velocity tolerance: round-off of omega + dt a.
        let tol_u = |k: usize| eps * (F::ONE + omega[k].abs() + (dt * x.a[k]).abs());
        let tol_f = |nk: F, tk: F| eps * (F::ONE + nk.abs() + tk.abs() + c.abs());
        // Plane contacts.
        for j in 0..L {
            if mup == z {
                continue;
            }
            let w = F::ONE - x.omega[j];
            let tu = tol_u(j);
            if m.plane[j] != STUCK {
                let s = F::from_f64(m.plane[j] as f64);
                if s * w < -tu && !frozen.is_some_and(|f| f.plane[j]) {
                    next.plane[j] = STUCK;
                    next.plane_q[j] = m.plane[j];
                    changed = true;
                    sticking = true;
                }
            } else if x.sat_plane[j] {
                if w.abs() > tu {
                    next.plane[j] = w.sgn();
                    changed = true;
                }
            } else if x.s[j].abs() > mup * x.r[j] + tol_f(x.r[j], x.s[j]) {
                release[j] = true;
            }
        }
        // Contacts between cylinders and the walls.
        for k in 0..=L {
            let (mode, muk, nk, tk, u) = if k == 0 {
                (m.contact[0], muw, x.n0, x.t0, x.omega[0])
            } else if k == L {
                (m.right, muw, x.n[L - 1], x.t[L - 1], x.omega[L - 1])
            } else {
                (
                    m.contact[k],
                    mu,
                    x.n[k - 1],
                    x.t[k - 1],
                    x.omega[k - 1] + x.omega[k],
                )
            };
            if muk == z {
                continue;
            }
            let tu = if k == 0 {
                tol_u(0)
            } else if k == L {
                tol_u(L - 1)
            } else {
                tol_u(k - 1) + tol_u(k)
            };
            let is_frozen = frozen.is_some_and(|f| if k == L { f.right } else { f.contact[k] });
            if mode != STUCK {
                let sgn = F::from_f64(mode as f64);
                if sgn * u < -tu && !is_frozen {
                    if k == L {
                        next.right = STUCK;
                        next.right_q = mode;
                    } else {
                        next.contact[k] = STUCK;
                    }
                    changed = true;
                    sticking = true;
                }
            } else if k == L && x.sat_right {
                if u.abs() > tu {
                    next.right = u.sgn();
                    changed = true;
                }
            } else if tk.abs() > muk * nk + tol_f(nk, tk) {
                if k == L {
                    release_r = true;
                } else {
                    release_c[k] = true;
                }
            }
        }
        // Contacts that stick are settled before any contact is released: a release decided on
        // forces computed with a contact still sliding past rest would be spurious.
        if sticking {
            *m = next;
            continue;
        }
        // Violations in a hyperstatic cluster (a stuck force outside its cone, a negative
        // reaction) first flip the saturation sign of the cluster's redundant ground nearest to
        // them, each ground at most once per step; otherwise a violating contact is released.
        let mut chosen = [false; L]; // saturated plane grounds to flip now
        let mut chosen_right = false;
        let try_flip = |j: usize,
                        x: &Solution<F, L>,
                        flipped: &[bool; L],
                        flipped_right: bool,
                        chosen: &mut [bool; L],
                        chosen_right: &mut bool|
         -> bool {
            let a0 = x.cluster[j];
            let mut best: Option<(usize, usize)> = None; // (distance, position)
            for k in (a0..L).take_while(|&k| x.cluster[k] == a0) {
                let plane = x.sat_plane[k] && !flipped[k];
                let right = k == L - 1 && x.sat_right && !flipped_right;
                if plane || right {
                    let d = k.abs_diff(j);
                    if best.map_or(true, |(bd, _)| d < bd) {
                        best = Some((d, k));
                    }
                }
            }
            match best {
                Some((_, k)) => {
                    if x.sat_plane[k] && !flipped[k] {
                        chosen[k] = true;
                    } else {
                        *chosen_right = true;
                    }
                    true
                }
                None => false,
            }
        };
        for j in 0..L {
            if x.r[j] < -tol_f(x.r[j], z) {
                try_flip(
                    j,
                    &x,
                    &flipped,
                    flipped_right,
                    &mut chosen,
                    &mut chosen_right,
                );
            }
        }
        for j in 0..L {
            if release[j]
                && !try_flip(
                    j,
                    &x,
                    &flipped,
                    flipped_right,
                    &mut chosen,
                    &mut chosen_right,
                )
            {
                next.plane[j] = x.s[j].sgn();
                changed = true;
            }
        }
        for k in 0..L {
            let j = if k == 0 { 0 } else { k - 1 };
            if release_c[k]
                && !try_flip(
                    j,
                    &x,
                    &flipped,
                    flipped_right,
                    &mut chosen,
                    &mut chosen_right,
                )
            {
                next.contact[k] = -x.t_at(k).sgn();
                changed = true;
            }
        }
        if release_r
            && !try_flip(
                L - 1,
                &x,
                &flipped,
                flipped_right,
                &mut chosen,
                &mut chosen_right,
            )
        {
            next.right = -x.t[L - 1].sgn();
            changed = true;
        }
        for k in 0..L {
            if chosen[k] {
                flipped[k] = true;
                next.plane_q[k] = -next.plane_q[k];
                changed = true;
            }
        }
        if chosen_right {
            flipped_right = true;
            next.right_q = -next.right_q;
            changed = true;
        }
        if !changed {
            // Consistent (admissibility is checked by the caller on the accepted solve).
            return Ok(x);
        }
        *m = next;
    }
    Err(StepError::NoConvergence {
        iterations: m.max_iterations as u32,
        time: t.to_f64(),
    })
}
