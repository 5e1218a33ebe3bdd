//! The tables of the periodic track's harmonics ([`HarmonicsEvaluation::Table`]):
//! the exact band's table, the table above it in `ln W` and the geometric
//! grid sampled from it, and the parallel evaluation of the harmonics.

use num_complex::Complex64;
use rayon::prelude::*;

use super::{
    cubic_ln, cubic_ln_basis, HarmonicsEvaluation, MAX_POINTS_PER_OCTAVE,
    PERIODIC_INTERPOLATION_TOLERANCE,
};
use crate::error::{Error, NumericalError};
#[cfg(doc)]
use crate::track::discrete::table::DEFAULT_TABLE_TOLERANCE;
use crate::track::discrete::table::{HarmonicsTable, TableOptions, QUADRATURE_TOLERANCE};
use crate::track::{PeriodicTrack, ShortTimeStart};
/// Relative tolerance of the exact band's [`HarmonicsTable`]
/// ([`HarmonicsEvaluation::Table`]), of `max_p |alpha_p|` at its test
/// points: the quadrature's stated tolerance ([`QUADRATURE_TOLERANCE`],
/// on its conservative `|K15 - G7|` estimate), ten times the table's
/// default ([`DEFAULT_TABLE_TOLERANCE`], the quadrature's actual error).
/// The kernels' weights average the table's errors over the band, so
/// its effect on the run stays below that of the quadrature's own error.
/// Measured on `slab-discrete` at 84 m/s, 30 um / 80 mm, M = 8, dt =
/// 7.44 us, 0.80 s: 434 quadratures in the exact band instead of 698 at
/// 1e-6; `Q_max` moved by 3.9e-8 relative (134712.81288 -> 134712.80758 N),
/// `Q_min` by 1.2e-8 of `Q_max`, while the quadrature at `rel_tol = 1e-6`
/// instead of its default 1e-5 moves `Q_max` by 9.3e-8 (to 134712.80033
/// N), all far below the 1e-6 of the harmonic-count criterion. (Earlier,
/// at 1e-6: the tables instead of one quadrature per frequency moved the
/// kernels' weights by 2.3e-8 of the largest and `Q_max` by 1.5e-9
/// relative, with 1100 quadratures instead of 2284; warm-starting the
/// tables' batches ([`PeriodicTrack::receptance_harmonics_grid`]) made
/// each quadrature cheaper, 14 % fewer instructions in the whole run.)
pub const PERIODIC_TABLE_TOLERANCE: f64 = QUADRATURE_TOLERANCE;

/// Relative tolerance of the table of the harmonics above the exact band
/// ([`HarmonicsEvaluation::Table`], in `ln W`), of `max_p |alpha_p|` at its
/// test points: a tenth of [`PERIODIC_INTERPOLATION_TOLERANCE`], so that
/// the table and the cubic on the finest geometric grid
/// ([`MAX_POINTS_PER_OCTAVE`], sampled from the table) together meet the
/// check of the geometric grid against fresh quadratures.
pub const PERIODIC_HIGH_TABLE_TOLERANCE: f64 = 1e-6;

/// Polynomial degree per panel of the table above the exact band (in
/// `ln W` the harmonics are smooth over octaves; measured on
/// `slab-discrete` at 84 m/s, M = 8, 3..202 kHz: 297 quadratures at degree
/// 17 against 321 at the default 11).
pub const PERIODIC_HIGH_TABLE_DEGREE: usize = 17;

/// The harmonics at each frequency of `omegas` (rad/s, >= 0, ascending), in
/// parallel.
pub(super) fn evaluate_all(
    pt: &dyn PeriodicTrack,
    omegas: &[f64],
    v: f64,
    m: usize,
    how: HarmonicsEvaluation,
) -> Result<Vec<Vec<Complex64>>, Error> {
    match how {
        HarmonicsEvaluation::Grid => pt.receptance_harmonics_grid(omegas, v, m),
        HarmonicsEvaluation::PerFrequency | HarmonicsEvaluation::Table => omegas
            .par_iter()
            .map(|&w| pt.receptance_harmonics(w, v, m))
            .collect(),
    }
}

/// The cubic Lagrange interpolant of every `y[.][p]`, `p` in `ps`, on the
/// nodes `ln W_j = ln0 + j h` at `w` (rad/s), into `out[.]` (one Lagrange
/// basis for all of them).
pub(super) fn cubic_ln_row(
    y: &[Vec<Complex64>],
    ln0: f64,
    h: f64,
    w: f64,
    ps: impl Iterator<Item = usize>,
    out: &mut [Complex64],
) {
    let (i0, [l0, l1, l2, l3]) = cubic_ln_basis(y.len(), ln0, h, w);
    let (y0, y1, y2, y3) = (&y[i0], &y[i0 + 1], &y[i0 + 2], &y[i0 + 3]);
    for (o, p) in out.iter_mut().zip(ps) {
        *o = y0[p] * l0 + y1[p] * l1 + y2[p] * l2 + y3[p] * l3;
    }
}

/// The geometric grid's first node `ln W_0` (below `ln w_u` by two steps
/// `h`), its step `h = ln 2 / MAX_POINTS_PER_OCTAVE` and its node count up
/// to two steps above `ln w_top` (`w_u`, `w_top` rad/s).
pub(super) fn finest_geometric_grid(w_u: f64, w_top: f64) -> (f64, f64, usize) {
    let h = std::f64::consts::LN_2 / MAX_POINTS_PER_OCTAVE as f64;
    let ln0 = w_u.ln() - 2.0 * h;
    let npts = ((w_top.ln() + 2.0 * h - ln0) / h).ceil() as usize + 1;
    (ln0, h, npts)
}

/// The quadratures of the tables of [`HarmonicsEvaluation::Table`] at the
/// frequencies `ws` (`W`, or `ln W` if `log`), counted into `evals`.
fn table_samples(
    pt: &dyn PeriodicTrack,
    v: f64,
    m: usize,
    ws: &[f64],
    log: bool,
    evals: &mut usize,
) -> Result<Vec<Vec<Complex64>>, Error> {
    *evals += ws.len();
    let w: Vec<f64> = if log {
        ws.iter().map(|u| u.exp()).collect()
    } else {
        ws.to_vec()
    };
    evaluate_all(pt, &w, v, m, HarmonicsEvaluation::Grid)
}

/// The table of the exact band `[0, w_u]` of [`HarmonicsEvaluation::Table`]
/// (linear in `W`, [`PERIODIC_TABLE_TOLERANCE`]; it does not depend on the
/// aliases folded) and the quadratures it took (also when it failed);
/// `None` if it does not converge within its budget (the caller evaluates
/// one quadrature per frequency instead).
pub(super) fn exact_band_table(
    pt: &dyn PeriodicTrack,
    v: f64,
    m: usize,
    w_u: f64,
) -> (Option<HarmonicsTable>, usize) {
    let mut evals = 0usize;
    let lo = HarmonicsTable::new(
        0.0,
        w_u,
        2 * m + 1,
        &TableOptions::with_tolerance(PERIODIC_TABLE_TOLERANCE),
        |ws| table_samples(pt, v, m, ws, false, &mut evals),
    );
    (lo.ok(), evals)
}

/// The table of the band above the exact band, `[w_u, w_top]` over the
/// finest geometric grid (in `ln W`, [`PERIODIC_HIGH_TABLE_TOLERANCE`],
/// [`PERIODIC_HIGH_TABLE_DEGREE`]), and the quadratures it took; `None`
/// as [`exact_band_table`].
pub(super) fn high_band_table(
    pt: &dyn PeriodicTrack,
    v: f64,
    m: usize,
    w_u: f64,
    w_top: f64,
) -> (Option<HarmonicsTable>, usize) {
    let mut evals = 0usize;
    let (ln0, h, npts) = finest_geometric_grid(w_u, w_top);
    let hi = HarmonicsTable::new(
        ln0,
        ln0 + (npts - 1) as f64 * h,
        2 * m + 1,
        &TableOptions {
            degree: PERIODIC_HIGH_TABLE_DEGREE,
            ..TableOptions::with_tolerance(PERIODIC_HIGH_TABLE_TOLERANCE)
        },
        |us| table_samples(pt, v, m, us, true, &mut evals),
    );
    (hi.ok(), evals)
}

/// Check points of the geometric grid's interpolant: this many, spread
/// over its nodes, each half way between two nodes.
const GEOMETRIC_CHECK_POINTS: usize = 24;

/// The scaled remainders on the finest geometric grid from the table `hi`
/// (in `ln W`), checked as the grid of quadratures is: the cubic on it
/// against fresh quadratures half way between nodes, to
/// [`PERIODIC_INTERPOLATION_TOLERANCE`] of `|alpha_0|`. Returns the node
/// values, `ln W_0`, the step, the worst checked error and the
/// quadratures of the check.
///
/// # Errors
/// A failed quadrature; [`NumericalError::CheckFailed`] if the check is
/// missed.
#[allow(clippy::type_complexity)]
pub(super) fn geo_from_table(
    pt: &dyn PeriodicTrack,
    hi: &HarmonicsTable,
    start: &dyn ShortTimeStart,
    w_u: f64,
    w_top: f64,
    v: f64,
    m: usize,
) -> Result<(Vec<Vec<Complex64>>, f64, f64, f64, usize), Error> {
    let (ln0, h, npts) = finest_geometric_grid(w_u, w_top);
    let (u_lo, u_hi) = hi.range();
    let scaled = |u: f64| -> Result<Vec<Complex64>, Error> {
        let w = u.exp();
        let mut a = hi.evaluate(u.clamp(u_lo, u_hi))?;
        a[m] -= start.receptance(w);
        Ok(a.into_iter().map(|b| start.scale_remainder(b, w)).collect())
    };
    let geo_y: Vec<Vec<Complex64>> = (0..npts)
        .into_par_iter()
        .map(|j| scaled(ln0 + j as f64 * h))
        .collect::<Result<_, _>>()?;
    let check_w: Vec<f64> = (2..npts.saturating_sub(3))
        .step_by((npts / GEOMETRIC_CHECK_POINTS).max(1))
        .map(|j| (ln0 + (j as f64 + 0.5) * h).exp())
        .collect();
    let exact = evaluate_all(pt, &check_w, v, m, HarmonicsEvaluation::PerFrequency)?;
    let mut worst: f64 = 0.0;
    for (&w, a) in check_w.iter().zip(&exact) {
        let scale = a[m].norm();
        for (p, &ap) in a.iter().enumerate() {
            let bp = if p == m { ap - start.receptance(w) } else { ap };
            let y = cubic_ln(&geo_y, ln0, h, w, p);
            worst = worst.max((start.unscale_remainder(y, w) - bp).norm() / scale);
        }
    }
    if !(worst <= PERIODIC_INTERPOLATION_TOLERANCE) {
        return Err(NumericalError::CheckFailed {
            what: "periodic-track kernels (high-frequency table)",
            detail: format!(
                "relative error {worst:e} > {PERIODIC_INTERPOLATION_TOLERANCE:e} of |alpha_0|"
            ),
        }
        .into());
    }
    Ok((geo_y, ln0, h, worst, check_w.len()))
}
