//! A checked frequency table of the moving-load receptance harmonics
//! `alpha_p(Omega, V)`, `p = -M..M`, at one velocity (docs/model.md §11.3).
//!
//! Every harmonic costs one adaptive wavenumber quadrature per frequency
//! ([`super::harmonics`]); a caller that needs them at thousands of
//! frequencies of one velocity (the sideband rows of the growth map,
//! `Omega + n Omega_L` for every wavelength and sideband) can instead
//! evaluate them exactly at a few adaptively chosen frequencies and
//! interpolate.
//!
//! # The interpolant
//!
//! `[omega_lo, omega_hi]` is cut into panels; on a panel `[a, b]` every
//! harmonic is the polynomial of degree `d` ([`TableOptions::degree`]) through
//! its exact values at the Chebyshev-Lobatto points
//! `x_j = (a + b)/2 - (b - a)/2 cos(j pi / d)`, `j = 0..d` (both ends
//! included, shared with the neighbours), evaluated in the barycentric form
//! (weights `(-1)^j`, halved at the ends: stable, `O(d)` per value).
//!
//! # The check
//!
//! A panel is accepted only when the interpolant agrees with exact
//! evaluations at three test points that are not nodes, the midpoint and
//! the quarter points (`d` odd: for Lobatto points the node polynomial is
//! close to its largest there), to the relative tolerance
//! [`TableOptions::rel_tol`] of `max_p |alpha_p|` at the test point (the
//! quadrature's own error measure). A panel that fails is bisected; its
//! test points are reused (the midpoint as the halves' common end, the
//! quarter points as their midpoints); a panel whose error says that the
//! halves would fail too is quartered at once (its test points the
//! quarters' ends, the level of the halves skipped); a panel at the depth limit
//! [`MAX_DEPTH`] is accepted within the quadrature's own tolerance
//! [`QUADRATURE_TOLERANCE`] (noise of the exact values) or ends the
//! construction with an error. The harmonics are smooth in `Omega`
//! on a damped track except near the pinned-pinned resonance and the band
//! edges, where the rail and support damping leave sharp but finite peaks:
//! the bisection puts the panels there. The largest checked error is kept
//! ([`HarmonicsTable::max_checked_error`]).
//!
//! The exact values come from a caller's batch evaluator (in the growth
//! map [`crate::track::PeriodicTrack::receptance_harmonics_grid`], which
//! computes a sorted batch in parallel); each round of the bisection is one
//! batch. The table is deterministic: the batches depend only on the
//! range, the options and the values.

use num_complex::Complex64;

use crate::error::{positive, Error, NumericalError, ParameterError};

/// Default relative tolerance of the table, of `max_p |alpha_p|` at the
/// test points: 1e-6, the actual error of the quadrature that gives the
/// exact values (at most ~1e-6 of `|alpha_0|`, see
/// [`super::HarmonicsOptions`]; its stated tolerance is 1e-5). A tighter
/// table chases the quadrature's own noise: the exact values jump by up to
/// ~3e-7 where the adaptive partition changes (measured on slab-discrete at
/// 60 and 100 m/s: 1e-7 did not converge, 1e-6 took 441..681 evaluations at
/// 30..100 m/s for `M = 4`).
pub const DEFAULT_TABLE_TOLERANCE: f64 = 1e-6;

/// The quadrature's stated tolerance ([`super::HarmonicsOptions`]'s
/// default `rel_tol`): a panel of the deepest bisection level
/// ([`MAX_DEPTH`]) that misses [`TableOptions::rel_tol`] but meets this is
/// accepted as noise-limited (a jump of the exact values where the
/// quadrature's partition changes, not a feature of the harmonics) and
/// counted ([`HarmonicsTable::noise_limited_panels`]); its error is in
/// [`HarmonicsTable::max_checked_error`].
pub const QUADRATURE_TOLERANCE: f64 = 1e-5;

/// Default polynomial degree per panel (odd: the midpoint is not a node;
/// not a multiple of 3: nor are the quarter points).
pub const DEFAULT_TABLE_DEGREE: usize = 11;

/// Default number of equal panels the range starts with, before the
/// bisection.
pub const DEFAULT_INITIAL_PANELS: usize = 4;

/// Default largest number of exact evaluations of one table (a table that
/// needs more fails with [`NumericalError::NoConvergence`]; the caller can
/// fall back to exact evaluations).
pub const DEFAULT_MAX_EVALUATIONS: usize = 20_000;

/// Bisection depth limit: a panel of `(hi - lo) / initial_panels 2^-MAX_DEPTH`
/// (on the growth map's ranges below 0.2 rad/s, far below the width of
/// any damped peak) that still fails its check is accepted if it meets
/// [`QUADRATURE_TOLERANCE`], else it ends the construction with
/// [`NumericalError::NoConvergence`] (the values are then not smooth on
/// the scale of the table).
pub const MAX_DEPTH: u32 = 16;

/// Test points of a panel, in units of the half width from the midpoint
/// (the quarter points and the midpoint; [`test_points`]).
const TEST_POINTS: [f64; 3] = [-0.5, 0.0, 0.5];

/// The accuracy controls of a [`HarmonicsTable`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableOptions {
    /// Relative tolerance of the checked error, of `max_p |alpha_p|` at the
    /// test point (dimensionless, in `(0, 1)`).
    pub rel_tol: f64,
    /// Polynomial degree per panel (odd, 3..=31, not a multiple of 3).
    pub degree: usize,
    /// Equal panels to start with (>= 1).
    pub initial_panels: usize,
    /// Largest number of exact evaluations (>= the first round's).
    pub max_evaluations: usize,
}

impl Default for TableOptions {
    /// [`DEFAULT_TABLE_TOLERANCE`], [`DEFAULT_TABLE_DEGREE`],
    /// [`DEFAULT_INITIAL_PANELS`], [`DEFAULT_MAX_EVALUATIONS`].
    fn default() -> Self {
        TableOptions {
            rel_tol: DEFAULT_TABLE_TOLERANCE,
            degree: DEFAULT_TABLE_DEGREE,
            initial_panels: DEFAULT_INITIAL_PANELS,
            max_evaluations: DEFAULT_MAX_EVALUATIONS,
        }
    }
}

impl TableOptions {
    /// The default options with the relative tolerance `rel_tol`.
    pub fn with_tolerance(rel_tol: f64) -> Self {
        TableOptions {
            rel_tol,
            ..TableOptions::default()
        }
    }

    /// Checks every value.
    ///
    /// # Errors
    /// [`ParameterError`] naming the option and its bound.
    pub fn validate(&self) -> Result<(), ParameterError> {
        let tol = positive(names::TOLERANCE, self.rel_tol, "")?;
        if tol >= 1.0 {
            return Err(ParameterError::OutOfRange {
                parameter: names::TOLERANCE.into(),
                value: tol,
                unit: "",
                min: 0.0,
                max: 1.0,
            });
        }
        let d = self.degree;
        if !(3..=31).contains(&d) || d.is_multiple_of(2) || d.is_multiple_of(3) {
            return Err(ParameterError::Inconsistent {
                parameter: names::DEGREE.into(),
                reason: format!(
                    "{d} is not an odd degree in 3..=31 that is not a multiple of 3 \
                     (the test points must not be nodes)"
                ),
            });
        }
        if self.initial_panels == 0 {
            return Err(ParameterError::OutOfRange {
                parameter: names::INITIAL_PANELS.into(),
                value: 0.0,
                unit: "",
                min: 1.0,
                max: f64::INFINITY,
            });
        }
        let first = self.initial_panels * (d + TEST_POINTS.len()) + 1;
        if self.max_evaluations < first {
            return Err(ParameterError::OutOfRange {
                parameter: names::MAX_EVALUATIONS.into(),
                value: self.max_evaluations as f64,
                unit: "",
                min: first as f64,
                max: f64::INFINITY,
            });
        }
        Ok(())
    }
}

/// Names of the table's parameters in errors.
pub mod names {
    /// Lower end of the range.
    pub const LOWER: &str = "harmonics table lower frequency omega_lo";
    /// Upper end of the range.
    pub const UPPER: &str = "harmonics table upper frequency omega_hi";
    /// Values per frequency.
    pub const LEN: &str = "harmonics table values per frequency";
    /// Relative tolerance.
    pub const TOLERANCE: &str = "harmonics table relative tolerance";
    /// Degree.
    pub const DEGREE: &str = "harmonics table polynomial degree";
    /// Initial panels.
    pub const INITIAL_PANELS: &str = "harmonics table initial panels";
    /// Evaluation budget.
    pub const MAX_EVALUATIONS: &str = "harmonics table largest number of evaluations";
    /// Frequency asked of the table.
    pub const FREQUENCY: &str = "harmonics table frequency Omega";
}

/// One accepted panel: the values at its `degree + 1` Lobatto nodes,
/// node-major (`values[j * len + i]`, harmonic `i` at node `j`).
#[derive(Debug, Clone)]
struct Panel {
    a: f64,
    b: f64,
    values: Vec<Complex64>,
}

/// The harmonics `alpha_p(Omega, V)` at one velocity as a checked
/// piecewise-polynomial function of `Omega` (rad/s) on `[lo, hi]` (see the
/// module documentation). A plan object: built once per velocity, then
/// evaluated at any number of frequencies (`Send + Sync`).
#[derive(Debug, Clone)]
pub struct HarmonicsTable {
    lo: f64,
    hi: f64,
    len: usize,
    degree: usize,
    /// `-cos(j pi / d)`, `j = 0..=d` (ascending nodes on `[-1, 1]`).
    nodes: Vec<f64>,
    panels: Vec<Panel>,
    evaluations: usize,
    max_checked_error: f64,
    noise_limited: usize,
    rel_tol: f64,
}

/// A panel waiting for its check.
struct Pending {
    a: f64,
    b: f64,
    depth: u32,
}

impl HarmonicsTable {
    /// Builds the table on `[lo, hi]` (rad/s, finite, `lo < hi`) of `len`
    /// values per frequency (m/N; e.g. `2M + 1` harmonics) from the batch
    /// evaluator `eval`, which returns the exact values at every frequency
    /// of its argument (element `i` for frequency `i`, each of `len`
    /// values; the frequencies come sorted ascending).
    ///
    /// # Errors
    /// [`ParameterError`] for a bad range, `len == 0` or bad options
    /// ([`TableOptions::validate`]) or an evaluator returning the wrong
    /// number of values; [`NumericalError::NonFinite`] for a non-finite
    /// exact value; [`NumericalError::NoConvergence`] if the check needs
    /// more than [`TableOptions::max_evaluations`] evaluations or panels
    /// narrower than `(hi - lo) 2^-`[`MAX_DEPTH`]; the evaluator's errors.
    pub fn new<F>(
        lo: f64,
        hi: f64,
        len: usize,
        opts: &TableOptions,
        mut eval: F,
    ) -> Result<Self, Error>
    where
        F: FnMut(&[f64]) -> Result<Vec<Vec<Complex64>>, Error>,
    {
        opts.validate()?;
        for (name, x) in [(names::LOWER, lo), (names::UPPER, hi)] {
            if !x.is_finite() {
                return Err(ParameterError::NotFinite {
                    parameter: name.into(),
                    value: x,
                    unit: "rad/s",
                }
                .into());
            }
        }
        if !(hi > lo) {
            return Err(ParameterError::Inconsistent {
                parameter: names::UPPER.into(),
                reason: format!("{hi:e} rad/s is not above the lower end {lo:e} rad/s"),
            }
            .into());
        }
        if len == 0 {
            return Err(ParameterError::OutOfRange {
                parameter: names::LEN.into(),
                value: 0.0,
                unit: "",
                min: 1.0,
                max: f64::INFINITY,
            }
            .into());
        }
        let d = opts.degree;
        let nodes: Vec<f64> = (0..=d)
            .map(|j| -(std::f64::consts::PI * j as f64 / d as f64).cos())
            .collect();
        let mut table = HarmonicsTable {
            lo,
            hi,
            len,
            degree: d,
            nodes,
            panels: Vec::new(),
            evaluations: 0,
            max_checked_error: 0.0,
            noise_limited: 0,
            rel_tol: opts.rel_tol,
        };
        let mut cache: std::collections::HashMap<u64, Vec<Complex64>> =
            std::collections::HashMap::new();
        let n0 = opts.initial_panels;
        let ends: Vec<f64> = (0..=n0)
            .map(|i| match i {
                0 => lo,
                i if i == n0 => hi,
                i => lo + (hi - lo) * i as f64 / n0 as f64,
            })
            .collect();
        let mut pending: Vec<Pending> = ends
            .windows(2)
            .map(|w| Pending {
                a: w[0],
                b: w[1],
                depth: 0,
            })
            .collect();
        while !pending.is_empty() {
            // every node and test point of the round not yet evaluated
            let mut need: Vec<f64> = pending
                .iter()
                .flat_map(|p| {
                    table
                        .node_points(p.a, p.b)
                        .chain(test_points(p.a, p.b))
                        .collect::<Vec<_>>()
                })
                .filter(|x| !cache.contains_key(&x.to_bits()))
                .collect();
            need.sort_by(f64::total_cmp);
            need.dedup_by(|x, y| x.to_bits() == y.to_bits());
            if table.evaluations + need.len() > opts.max_evaluations {
                return Err(NumericalError::NoConvergence {
                    what: "harmonics table",
                    detail: format!(
                        "{} exact evaluations would exceed the budget {} on [{lo:e}, {hi:e}] \
                         rad/s at the relative tolerance {:e}",
                        table.evaluations + need.len(),
                        opts.max_evaluations,
                        opts.rel_tol
                    ),
                }
                .into());
            }
            let values = eval(&need)?;
            if values.len() != need.len() {
                return Err(ParameterError::Inconsistent {
                    parameter: names::LEN.into(),
                    reason: format!(
                        "the evaluator returned {} lists for {} frequencies",
                        values.len(),
                        need.len()
                    ),
                }
                .into());
            }
            table.evaluations += need.len();
            for (x, v) in need.iter().zip(values) {
                if v.len() != len {
                    return Err(ParameterError::Inconsistent {
                        parameter: names::LEN.into(),
                        reason: format!("the evaluator returned {} values, {len} wanted", v.len()),
                    }
                    .into());
                }
                if v.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
                    return Err(NumericalError::NonFinite {
                        what: "harmonics table",
                        detail: format!("an exact value at {x:e} rad/s"),
                    }
                    .into());
                }
                cache.insert(x.to_bits(), v);
            }
            let mut next = Vec::new();
            for p in pending {
                let panel = Panel {
                    a: p.a,
                    b: p.b,
                    values: table
                        .node_points(p.a, p.b)
                        .flat_map(|x| cache[&x.to_bits()].iter().copied())
                        .collect(),
                };
                let err = test_points(p.a, p.b)
                    .map(|x| {
                        let exact = &cache[&x.to_bits()];
                        let mut out = vec![Complex64::new(0.0, 0.0); len];
                        table.interpolate(&panel, x, &mut out);
                        relative_error(&out, exact)
                    })
                    .fold(0.0, f64::max);
                let noise_limited = p.depth >= MAX_DEPTH && err <= QUADRATURE_TOLERANCE;
                if err <= opts.rel_tol || noise_limited {
                    table.max_checked_error = table.max_checked_error.max(err);
                    table.noise_limited += usize::from(err > opts.rel_tol);
                    table.panels.push(panel);
                } else if p.depth >= MAX_DEPTH {
                    return Err(NumericalError::NoConvergence {
                        what: "harmonics table",
                        detail: format!(
                            "the panel [{:e}, {:e}] rad/s still misses the relative tolerance \
                             {:e} (checked error {err:e}, above the quadrature's {QUADRATURE_TOLERANCE:e}) \
                             after {MAX_DEPTH} bisections",
                            p.a, p.b, opts.rel_tol
                        ),
                    }
                    .into());
                } else {
                    // halves, or quarters when the halves would fail too
                    // (their ends are this panel's test points either way)
                    let levels = split_levels(err, d, opts.rel_tol).min(MAX_DEPTH - p.depth);
                    let mut ends = vec![p.a, p.b];
                    for _ in 0..levels {
                        ends = ends
                            .windows(2)
                            .flat_map(|w| [w[0], 0.5 * (w[0] + w[1])])
                            .chain([p.b])
                            .collect();
                    }
                    let depth = p.depth + levels;
                    next.extend(ends.windows(2).map(|w| Pending {
                        a: w[0],
                        b: w[1],
                        depth,
                    }));
                }
            }
            pending = next;
        }
        table.panels.sort_by(|x, y| x.a.total_cmp(&y.a));
        Ok(table)
    }

    /// The nodes of the panel `[a, b]`, ascending, the ends exact.
    fn node_points(&self, a: f64, b: f64) -> impl Iterator<Item = f64> + '_ {
        let (m, h) = (0.5 * (a + b), 0.5 * (b - a));
        let d = self.degree;
        self.nodes.iter().enumerate().map(move |(j, &t)| match j {
            0 => a,
            j if j == d => b,
            _ => m + h * t,
        })
    }

    /// The barycentric interpolant of `panel` at `x` into `out`.
    fn interpolate(&self, panel: &Panel, x: f64, out: &mut [Complex64]) {
        let len = self.len;
        let (m, h) = (0.5 * (panel.a + panel.b), 0.5 * (panel.b - panel.a));
        let t = (x - m) / h;
        for v in out.iter_mut() {
            *v = Complex64::new(0.0, 0.0);
        }
        let d = self.degree;
        let mut den = 0.0;
        for (j, &tj) in self.nodes.iter().enumerate() {
            let diff = t - tj;
            let node = &panel.values[j * len..(j + 1) * len];
            if diff == 0.0 || (j == 0 && x == panel.a) || (j == d && x == panel.b) {
                out.copy_from_slice(node);
                return;
            }
            let sign = if j % 2 == 0 { 1.0 } else { -1.0 };
            let w = if j == 0 || j == d { 0.5 * sign } else { sign } / diff;
            den += w;
            for (o, v) in out.iter_mut().zip(node) {
                *o += w * v;
            }
        }
        let r = 1.0 / den;
        for o in out.iter_mut() {
            *o *= r;
        }
    }

    /// The interpolated values at `omega` (rad/s, in `[lo, hi]`) into
    /// `out` (`len` values, m/N): the hot-path form of [`Self::evaluate`].
    ///
    /// # Errors
    /// [`ParameterError::OutOfRange`] for `omega` outside the range (or not
    /// finite); [`ParameterError::Inconsistent`] if `out.len() != len`.
    pub fn evaluate_into(&self, omega: f64, out: &mut [Complex64]) -> Result<(), Error> {
        if !(omega >= self.lo && omega <= self.hi) {
            return Err(ParameterError::OutOfRange {
                parameter: names::FREQUENCY.into(),
                value: omega,
                unit: "rad/s",
                min: self.lo,
                max: self.hi,
            }
            .into());
        }
        if out.len() != self.len {
            return Err(ParameterError::Inconsistent {
                parameter: names::LEN.into(),
                reason: format!("{} values asked of a table of {}", out.len(), self.len),
            }
            .into());
        }
        // the last panel whose lower end is <= omega
        let i = self
            .panels
            .partition_point(|p| p.a <= omega)
            .saturating_sub(1);
        self.interpolate(&self.panels[i], omega, out);
        Ok(())
    }

    /// The interpolated values at `omega` (rad/s, in `[lo, hi]`), m/N.
    ///
    /// # Errors
    /// As [`Self::evaluate_into`].
    pub fn evaluate(&self, omega: f64) -> Result<Vec<Complex64>, Error> {
        let mut out = vec![Complex64::new(0.0, 0.0); self.len];
        self.evaluate_into(omega, &mut out)?;
        Ok(out)
    }

    /// The range `(lo, hi)`, rad/s.
    pub fn range(&self) -> (f64, f64) {
        (self.lo, self.hi)
    }

    /// Values per frequency.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the table holds no values per frequency (never: the
    /// constructor refuses `len == 0`).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Accepted panels.
    pub fn panels(&self) -> usize {
        self.panels.len()
    }

    /// Exact evaluations the construction used (nodes and test points).
    pub fn evaluations(&self) -> usize {
        self.evaluations
    }

    /// The largest checked relative error of the accepted panels (of
    /// `max_p |alpha_p|` at the test points): at most the tolerance, or at
    /// most [`QUADRATURE_TOLERANCE`] if [`Self::noise_limited_panels`] is
    /// not 0.
    pub fn max_checked_error(&self) -> f64 {
        self.max_checked_error
    }

    /// Panels of the deepest level accepted above the tolerance but within
    /// [`QUADRATURE_TOLERANCE`] (quadrature noise, see [`MAX_DEPTH`]).
    pub fn noise_limited_panels(&self) -> usize {
        self.noise_limited
    }

    /// The relative tolerance the table was built to.
    pub fn tolerance(&self) -> f64 {
        self.rel_tol
    }
}

/// Margin of [`split_levels`]: a level is skipped only if the predicted
/// error of its panels is this many times the tolerance (the prediction is
/// a model bound, and the check's three test points see only part of the
/// error: a panel split further than needed costs twice the nodes).
/// Measured on ballasted-discrete (`P = 4, 5`) and slab-discrete (`P = 2`)
/// at 10..100 m/s (table_stats example): exact evaluations 13734 -> 12454,
/// 12286, 12230 (margin 100, 10, 1; slab 3399 -> 3147, 3131, 3107);
/// skipping up to three levels saved no more on slab-discrete.
const QUARTER_MARGIN: f64 = 10.0;

/// The bisection levels a panel with the checked error `err` (relative)
/// and the degree `d` is split by at once to meet the tolerance `tol`
/// (1: halves): for a harmonic analytic in an ellipse about the panel (a
/// damped peak at the distance `delta` from it) the interpolation error
/// falls like `rho^-d`, `rho = x + sqrt(1 + x^2)`, `x = delta / h`, and
/// halving `h` at most squares `rho` and at most doubles it, so the
/// halves' error is at least `max(err^2, err 2^-d)`; a level is skipped
/// while that is [`QUARTER_MARGIN`] times `tol` (for 1e-6 and `d = 11`:
/// quarters for `err > 3e-3`), at most [`MAX_SKIPPED_LEVELS`].
fn split_levels(err: f64, d: usize, tol: f64) -> u32 {
    let mut levels = 1;
    let mut e = err;
    while levels <= MAX_SKIPPED_LEVELS {
        e = (e * e).max(e * 0.5f64.powi(d as i32));
        if !(e > QUARTER_MARGIN * tol) {
            break;
        }
        levels += 1;
    }
    levels
}

/// Most bisection levels [`split_levels`] skips (quarters; eighths saved
/// 4 % more on ballasted-discrete and cost 10 % on slab-discrete).
const MAX_SKIPPED_LEVELS: u32 = 1;

/// The test points of the panel `[a, b]` (see [`TEST_POINTS`]): the quarter
/// points and the midpoint, computed as the halves' midpoints and common
/// end will be (so a bisection reuses them).
fn test_points(a: f64, b: f64) -> impl Iterator<Item = f64> {
    let m = 0.5 * (a + b);
    [0.5 * (a + m), m, 0.5 * (m + b)].into_iter()
}

/// `max_i |x_i - y_i| / max_i |y_i|` (0 for an all-zero `y` equal to `x`).
fn relative_error(x: &[Complex64], y: &[Complex64]) -> f64 {
    let scale = y.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let diff = x
        .iter()
        .zip(y)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    if diff == 0.0 {
        0.0
    } else {
        diff / scale
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::discrete::{
        receptance_harmonics, receptance_harmonics_grid, HarmonicsOptions,
    };

    /// The quadrature's actual error against its converged value (relative
    /// to `max_p |alpha_p|`; the bound of the harmonics' own tests, 1e-6):
    /// the table is checked against single quadratures, whose partitions
    /// differ from the grid's, so the dense check allows the table's
    /// tolerance plus twice this noise (the table's nodes and the check's
    /// exact value each carry it).
    const QUADRATURE_NOISE: f64 = 1e-6;

    /// Rounding of a degree-11 barycentric interpolant of a polynomial of
    /// degree <= 11 (relative to the largest value).
    const POLY_ROUNDING: f64 = 1e-12;

    use super::super::harmonics::tests::presets;

    #[test]
    fn table_matches_exact_harmonics_on_the_presets() {
        let opts = HarmonicsOptions::default();
        for (name, track) in presets() {
            // 40 m/s, M = 2: the sideband frequencies of 20..200 mm
            // wavelengths with P = 1 (-lo: through Omega = 0)
            let (v, m) = (40.0, 2usize);
            let omega_l = 2.0 * std::f64::consts::PI * v / track.p.spacing_m;
            let lo = 2.0 * std::f64::consts::PI * v / 0.2 - omega_l;
            let hi = 2.0 * std::f64::consts::PI * v / 0.02 + omega_l;
            let table = HarmonicsTable::new(lo, hi, 2 * m + 1, &TableOptions::default(), |w| {
                receptance_harmonics_grid(&track, w, v, m, &opts)
            })
            .unwrap();
            assert!(
                table.max_checked_error() <= DEFAULT_TABLE_TOLERANCE
                    || table.noise_limited_panels() > 0
            );
            assert!(table.max_checked_error() <= QUADRATURE_TOLERANCE);
            // a budget: at most twice the 3 x 181 frequencies of the row
            // (measured 177..681 for M = 4 on slab-discrete)
            assert!(
                table.evaluations() < 2 * 3 * 181,
                "{name}: {} evaluations, {} panels",
                table.evaluations(),
                table.panels()
            );
            // dense check, off the nodes: 397 frequencies
            let n = 397;
            let mut worst = 0.0f64;
            for i in 0..n {
                let w = lo + (hi - lo) * (i as f64 + 0.37) / n as f64;
                let exact = receptance_harmonics(&track, w, v, m, &opts).unwrap();
                let got = table.evaluate(w).unwrap();
                worst = worst.max(relative_error(&got, &exact));
            }
            assert!(
                worst <= DEFAULT_TABLE_TOLERANCE + 2.0 * QUADRATURE_NOISE,
                "{name}: {worst:e} ({} panels, {} evaluations)",
                table.panels(),
                table.evaluations()
            );
            eprintln!(
                "{name}: dense error {worst:e}, {} panels, {} evaluations",
                table.panels(),
                table.evaluations()
            );
        }
    }

    #[test]
    fn table_reproduces_a_polynomial_and_refines_a_peak() {
        // degree 11 in omega: one initial panel is exact, no bisection
        let poly = |w: f64| Complex64::new(w.powi(11) - 3.0 * w.powi(4), 2.0 * w.powi(7));
        let opts = TableOptions {
            initial_panels: 1,
            ..TableOptions::default()
        };
        let t = HarmonicsTable::new(-1.0, 1.5, 1, &opts, |w| {
            Ok(w.iter().map(|&x| vec![poly(x)]).collect())
        })
        .unwrap();
        assert_eq!(t.panels(), 1);
        assert_eq!(
            t.evaluations(),
            DEFAULT_TABLE_DEGREE + 1 + TEST_POINTS.len()
        );
        for i in 0..=50 {
            let x = -1.0 + 2.5 * i as f64 / 50.0;
            let e = (t.evaluate(x).unwrap()[0] - poly(x)).norm();
            assert!(e <= POLY_ROUNDING * 10.0, "{x}: {e:e}");
        }
        // a damped resonance (the shape of the pinned-pinned peak): the
        // panels crowd at the peak, the dense error meets the tolerance
        let peak = |w: f64| vec![1.0 / Complex64::new(1.0 - w * w, 0.02 * w)];
        let t = HarmonicsTable::new(0.0, 3.0, 1, &TableOptions::default(), |w| {
            Ok(w.iter().map(|&x| peak(x)).collect())
        })
        .unwrap();
        let mut worst = 0.0f64;
        for i in 0..3000 {
            let x = 3.0 * (i as f64 + 0.5) / 3000.0;
            worst = worst.max(relative_error(&t.evaluate(x).unwrap(), &peak(x)));
        }
        assert!(worst <= DEFAULT_TABLE_TOLERANCE, "{worst:e}");
        let near = t.panels.iter().filter(|p| p.a < 1.1 && p.b > 0.9).count();
        let far = t.panels.iter().filter(|p| p.a >= 2.0).count();
        assert!(near > far, "{near} panels at the peak, {far} above 2");
    }

    #[test]
    fn bad_arguments_are_typed_errors() {
        let f = |w: &[f64]| Ok(w.iter().map(|_| vec![Complex64::new(1.0, 0.0)]).collect());
        let o = TableOptions::default();
        let param = |r: Result<HarmonicsTable, Error>| match r {
            Err(Error::Parameter(p)) => p.parameter().to_string(),
            other => panic!("{other:?}"),
        };
        assert_eq!(param(HarmonicsTable::new(1.0, 1.0, 1, &o, f)), names::UPPER);
        assert_eq!(
            param(HarmonicsTable::new(f64::NAN, 1.0, 1, &o, f)),
            names::LOWER
        );
        assert_eq!(param(HarmonicsTable::new(0.0, 1.0, 0, &o, f)), names::LEN);
        for (opts, name) in [
            (TableOptions::with_tolerance(0.0), names::TOLERANCE),
            (TableOptions::with_tolerance(1.5), names::TOLERANCE),
            (TableOptions { degree: 9, ..o }, names::DEGREE),
            (
                TableOptions {
                    initial_panels: 0,
                    ..o
                },
                names::INITIAL_PANELS,
            ),
            (
                TableOptions {
                    max_evaluations: 10,
                    ..o
                },
                names::MAX_EVALUATIONS,
            ),
        ] {
            assert_eq!(param(HarmonicsTable::new(0.0, 1.0, 1, &opts, f)), name);
        }
        // a wrong count from the evaluator, a non-finite value
        let short = |w: &[f64]| Ok(w.iter().map(|_| vec![]).collect());
        assert_eq!(
            param(HarmonicsTable::new(0.0, 1.0, 1, &o, short)),
            names::LEN
        );
        let nan = |w: &[f64]| {
            Ok(w.iter()
                .map(|_| vec![Complex64::new(f64::NAN, 0.0)])
                .collect())
        };
        assert!(matches!(
            HarmonicsTable::new(0.0, 1.0, 1, &o, nan),
            Err(Error::Numerical(NumericalError::NonFinite { .. }))
        ));
        // a jump cannot be interpolated: the depth limit or the budget ends it
        let step = |w: &[f64]| {
            Ok(w.iter()
                .map(|&x| vec![Complex64::new(if x < 0.3 { 0.0 } else { 1.0 }, 0.0)])
                .collect())
        };
        assert!(matches!(
            HarmonicsTable::new(0.0, 1.0, 1, &o, step),
            Err(Error::Numerical(NumericalError::NoConvergence { .. }))
        ));
        // outside the range
        let t = HarmonicsTable::new(0.0, 1.0, 1, &o, f).unwrap();
        assert_eq!(
            match t.evaluate(1.5) {
                Err(Error::Parameter(p)) => p.parameter().to_string(),
                other => panic!("{other:?}"),
            },
            names::FREQUENCY
        );
        assert_eq!(t.evaluate(1.0).unwrap()[0], Complex64::new(1.0, 0.0));
    }

    /// The premise of [`split_levels`]: where it skips the level of the
    /// halves, the halves would have failed the check. The damped peak of
    /// the other test (the pinned-pinned shape) on panels of decreasing
    /// width about, beside and away from the peak; each panel's error and
    /// its halves' measured as the table's check does (relative, at 401
    /// points).
    #[test]
    fn a_skipped_level_would_have_failed() {
        let peak = |w: f64| vec![1.0 / Complex64::new(1.0 - w * w, 0.02 * w)];
        let opts = TableOptions::default();
        // a table only for its nodes and interpolant
        let t = HarmonicsTable::new(0.0, 1.0, 1, &opts, |w| {
            Ok(w.iter().map(|&x| peak(x)).collect())
        })
        .unwrap();
        let error = |a: f64, b: f64| {
            let panel = Panel {
                a,
                b,
                values: t.node_points(a, b).flat_map(peak).collect(),
            };
            let mut out = vec![Complex64::new(0.0, 0.0)];
            (0..401)
                .map(|i| {
                    let x = a + (b - a) * (i as f64 + 0.5) / 401.0;
                    t.interpolate(&panel, x, &mut out);
                    relative_error(&out, &peak(x))
                })
                .fold(0.0, f64::max)
        };
        let mut skipped = 0;
        for centre in [1.0, 0.97, 1.04, 1.3, 2.0] {
            for h in [0.8, 0.4, 0.2, 0.1, 0.05, 0.025, 0.0125] {
                let (a, b) = (centre - h, centre + h);
                let e = error(a, b);
                if split_levels(e, opts.degree, opts.rel_tol) > 1 {
                    skipped += 1;
                    let halves = error(a, centre).max(error(centre, b));
                    assert!(
                        halves > opts.rel_tol,
                        "[{a}, {b}]: {e:e} quartered, the halves had {halves:e}"
                    );
                }
            }
        }
        // the rule was exercised
        assert!(skipped >= 5, "{skipped} panels quartered");
    }
}
