//! The oracle's boundaries between steady patterns over a sweep's grid: the curves where its
//! `L_1` from rest (`oracle::steady_pattern`, the leading `+` of the predicted pattern)
//! changes, drawn only where it predicts a pattern on both sides.
//!
//! The oracle is evaluated on a fine grid of `F x F` points spanning the sweep's axes
//! (`F` up to 241, fewer for long chains), the level `L_1 = k - 1/2` is traced through it by
//! marching squares, and each crossing is placed by bisection along its cell edge to
//! `2^-24` of the edge, so a boundary is exact to the drawing's resolution, not to the fine
//! grid's. With one axis a boundary is a vertical line at the crossing.

use super::{Param, Spec};
use crate::run::Drive;
use rayon::prelude::*;
use std::collections::BTreeMap;

/// A boundary segment in data coordinates `(x, y)` (`y` in `-1/2 ..= 1/2` with one axis).
pub type Segment = [(f64, f64); 2];

/// The oracle's `L_1` from rest at the point `at` (constant compression; the mean of a
/// random drive), or `None` where it predicts no pattern or the chain at rest is not
/// admissible (it opens: no start from rest).
pub fn oracle_l1(spec: &Spec, at: &BTreeMap<Param, f64>) -> Option<usize> {
    let mut at_rest = spec.scene(at, 0);
    at_rest.drive = Drive::Constant {
        mean: at_rest.drive.mean(),
    };
    crate::run::build(&at_rest).ok()?.forces().ok()?;
    let c = crate::reference::oracle::Coefficients {
        mu: at[&Param::Mu],
        mu_plane: at[&Param::MuPlane],
        mu_wall: at.get(&Param::MuWall).copied().unwrap_or(0.0),
    };
    let (control, flag) = spec.control();
    crate::reference::oracle::steady_pattern(spec.cylinders, &c, control, at[&flag])
        .ok()
        .flatten()
        .map(|p| p.leading_plus)
}

/// Bisections along an edge.
const BISECTIONS: u32 = 24;

/// The oracle over the unit square of the sweep's axes: `(u, v)` in `0..=1` each.
struct Field<'a> {
    spec: &'a Spec,
    axes: Vec<(Param, super::Values)>,
    base: BTreeMap<Param, f64>,
}

impl Field<'_> {
    fn at(&self, (u, v): (f64, f64)) -> Option<usize> {
        let mut at = self.base.clone();
        for (&(p, values), w) in self.axes.iter().zip([u, v]) {
            at.insert(p, values.lerp(w));
        }
        oracle_l1(self.spec, &at)
    }

    /// Data coordinates of `(u, v)`.
    fn data(&self, (u, v): (f64, f64)) -> (f64, f64) {
        let x = self.axes[0].1.lerp(u);
        let y = self.axes.get(1).map_or(v - 0.5, |a| a.1.lerp(v));
        (x, y)
    }

    /// Where `inside` begins between `outside` (where it does not hold) and `inside`.
    fn crossing(
        &self,
        mut outside: (f64, f64),
        mut inside: (f64, f64),
        holds: impl Fn(Option<usize>) -> bool,
    ) -> (f64, f64) {
        for _ in 0..BISECTIONS {
            let mid = ((outside.0 + inside.0) / 2.0, (outside.1 + inside.1) / 2.0);
            if holds(self.at(mid)) {
                inside = mid;
            } else {
                outside = mid;
            }
        }
        self.data(((outside.0 + inside.0) / 2.0, (outside.1 + inside.1) / 2.0))
    }
}

/// Fine-grid points per axis for a chain of `l` cylinders (the oracle costs `O(L^2)`).
fn fine_points(l: usize, axes: usize) -> usize {
    let budget = if axes == 1 { 4e9 } else { 2e8 };
    let f = (budget / (l * l) as f64).powf(1.0 / axes as f64) as usize;
    f.clamp(17, 241)
}

/// The oracle's boundaries over `spec`'s grid (none for a random drive or without axes).
pub fn boundaries(spec: &Spec) -> Vec<Segment> {
    let axes = spec.axes();
    if spec.random() || axes.is_empty() {
        return Vec::new();
    }
    let field = Field {
        spec,
        base: spec.values_at(0),
        axes,
    };
    let n = fine_points(spec.cylinders, field.axes.len());
    let step = 1.0 / (n - 1) as f64;
    let ny = if field.axes.len() == 2 { n } else { 1 };
    let pos = |i: usize, j: usize| (i as f64 * step, if ny == 1 { 0.5 } else { j as f64 * step });
    let grid: Vec<Option<usize>> = (0..n * ny)
        .into_par_iter()
        .map(|k| field.at(pos(k / ny, k % ny)))
        .collect();
    let g = |i: usize, j: usize| grid[i * ny + j];
    let segments: Vec<Vec<Segment>> = (0..n - 1)
        .into_par_iter()
        .map(|i| {
            if ny == 1 {
                crossings_1d(&field, pos(i, 0), pos(i + 1, 0), g(i, 0), g(i + 1, 0))
            } else {
                let mut lines = Vec::new();
                for j in 0..ny - 1 {
                    let corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
                    let at = corners.map(|(a, b)| pos(a, b));
                    let l1 = corners.map(|(a, b)| g(a, b));
                    cell(&field, at, l1, &mut lines);
                }
                lines
            }
        })
        .collect();
    segments.into_iter().flatten().collect()
}

/// Vertical lines where `L_1` changes between two neighbours of a one-axis grid.
fn crossings_1d(
    field: &Field,
    a: (f64, f64),
    b: (f64, f64),
    la: Option<usize>,
    lb: Option<usize>,
) -> Vec<Segment> {
    let (Some(la), Some(lb)) = (la, lb) else {
        return Vec::new();
    };
    let (low, high, lo_at, hi_at) = if la < lb {
        (la, lb, a, b)
    } else {
        (lb, la, b, a)
    };
    (low + 1..=high)
        .map(|level| {
            let (x, _) = field.crossing(lo_at, hi_at, |x| x.is_some_and(|x| x >= level));
            [(x, -0.5), (x, 0.5)]
        })
        .collect()
}

/// The segments in a cell where `inside` changes across its corners (`inside[c]` for corner
/// `c`): marching squares, corners in the order `(i, j)`, `(i+1, j)`, `(i+1, j+1)`,
/// `(i, j+1)`, edge `e` joining corners `e` and `e + 1 mod 4`.
fn march(
    field: &Field,
    at: [(f64, f64); 4],
    inside: [bool; 4],
    holds: &dyn Fn(Option<usize>) -> bool,
    out: &mut Vec<Segment>,
) {
    let cut = |e: usize| {
        let (p, q) = (e, (e + 1) % 4);
        let (o, i) = if inside[p] {
            (at[q], at[p])
        } else {
            (at[p], at[q])
        };
        field.crossing(o, i, holds)
    };
    let edges: Vec<usize> = (0..4)
        .filter(|&e| inside[e] != inside[(e + 1) % 4])
        .collect();
    match edges[..] {
        [e, f] => out.push([cut(e), cut(f)]),
        [_, _, _, _] => {
            // a saddle: the centre decides which corners connect
            let centre = ((at[0].0 + at[2].0) / 2.0, (at[0].1 + at[2].1) / 2.0);
            let joins_0_2 = holds(field.at(centre)) == inside[0];
            let pairs = if joins_0_2 {
                [(0, 1), (2, 3)]
            } else {
                [(3, 0), (1, 2)]
            };
            out.extend(pairs.map(|(e, f)| [cut(e), cut(f)]));
        }
        _ => {}
    }
}

/// One fine cell: the boundaries of every level `L_1 = k - 1/2` between its corners, when
/// the oracle predicts all four.
fn cell(field: &Field, at: [(f64, f64); 4], l1: [Option<usize>; 4], lines: &mut Vec<Segment>) {
    let Some(values) = l1.iter().copied().collect::<Option<Vec<usize>>>() else {
        return;
    };
    let (Some(&low), Some(&high)) = (values.iter().min(), values.iter().max()) else {
        return;
    };
    for level in low + 1..=high {
        let inside = l1.map(|x| x.is_some_and(|x| x >= level));
        let holds = move |x: Option<usize>| x.is_some_and(|x| x >= level);
        march(field, at, inside, &holds, lines);
    }
}
