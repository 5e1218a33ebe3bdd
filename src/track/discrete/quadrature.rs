//! Adaptive Gauss-Kronrod (7/15) quadrature of a vector of complex
//! functions sharing their evaluations (the moving-load harmonics), with
//! breakpoints and mapped infinite tails; the vector form of
//! [`crate::math::quad::integrate`]. The error of a piece is the largest
//! component error `|K15 - G7|` (on the open end of a tail, the one
//! reaching to infinity, at least its absolute content); the total must
//! fall below
//! `max(abs_tol, rel_tol max_p |I_p|)`. The integration starts from a
//! [`Partition`] (the break points' one, or the converged partition of a
//! neighbouring integrand: a warm start) and returns the converged one.

// Index loops over small fixed-size matrices read as the formulas they code.
#![allow(clippy::needless_range_loop)]

use num_complex::Complex64;

use crate::error::NumericalError;
use crate::math::numerics::cabs;

/// A Gauss-Kronrod pair on `[-1, 1]`: the non-negative Kronrod nodes
/// `xgk` (descending, the last 0), their weights `wgk`, and the Gauss
/// weights `wg` of the nodes `xgk[1], xgk[3], ...` (the centre included).
struct Rule {
    xgk: &'static [f64],
    wgk: &'static [f64],
    wg: &'static [f64],
}

impl Rule {
    /// Integrand evaluations of one application.
    fn points(&self) -> usize {
        2 * self.xgk.len() - 1
    }
}

/// Gauss-Kronrod 7/15 ([`crate::math::quad`]).
const GK15: Rule = Rule {
    xgk: &crate::math::quad::XGK,
    wgk: &crate::math::quad::WGK,
    wg: &crate::math::quad::WG,
};

/// Kind of a piece: plain interval, right tail, left tail (mapped).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Kind {
    Plain,
    Right,
    Left,
}

impl Kind {
    /// The abscissa and the Jacobian at the piece variable `s`.
    #[inline(always)]
    fn map(self, s: f64, (lo, hi): (f64, f64)) -> (f64, f64) {
        match self {
            Kind::Plain => (s, 1.0),
            Kind::Right => (hi + s / (1.0 - s), 1.0 / ((1.0 - s) * (1.0 - s))),
            Kind::Left => (lo - s / (1.0 - s), 1.0 / ((1.0 - s) * (1.0 - s))),
        }
    }
}

struct Piece {
    a: f64,
    b: f64,
    kind: Kind,
    value: Vec<Complex64>,
    error: f64,
}

/// The result: integrals, error estimate, evaluations.
pub(crate) struct VecIntegral {
    pub value: Vec<Complex64>,
    pub error: f64,
    pub evaluations: usize,
}

/// The pieces `(a, b, kind)` of a partition of the real line.
pub(crate) type Partition = Vec<(f64, f64, Kind)>;

/// The starting partition of the real line for the sorted break points
/// `breaks`: the intervals between them and the two mapped tails.
pub(crate) fn partition(breaks: &[f64]) -> Partition {
    let mut out: Partition = breaks
        .windows(2)
        .map(|w| (w[0], w[1], Kind::Plain))
        .collect();
    out.push((0.0, 1.0, Kind::Right));
    out.push((0.0, 1.0, Kind::Left));
    out
}

/// Splits the plain piece of `part` that has `x` strictly inside at `x`
/// (no change if `x` is a piece end or outside the plain pieces).
pub(crate) fn split_at(part: &mut Partition, x: f64) {
    if let Some(i) = part
        .iter()
        .position(|&(a, b, kind)| kind == Kind::Plain && a < x && x < b)
    {
        let (a, b, kind) = part[i];
        part[i] = (a, x, kind);
        part.insert(i + 1, (x, b, kind));
    }
}

/// A vector integrand: `eval(x, out)` writes the `n` components at `x`.
/// A trait rather than a closure so that its body is inlined into the
/// rule (with [`crate::math::simd::dispatch`], compiled for the wider
/// instruction set: a closure's body stays a function of its own).
pub(crate) trait VecIntegrand {
    /// The components at `x` into `out`.
    fn eval(&mut self, x: f64, out: &mut [Complex64]);

    /// The components at every `xs[i]` into `out[i n..(i + 1) n]` (`n =
    /// out.len() / xs.len()`): by default one [`Self::eval`] each; an
    /// integrand may share work between the points (the same values).
    #[inline(always)]
    fn eval_batch(&mut self, xs: &[f64], out: &mut [Complex64]) {
        let n = out.len() / xs.len().max(1);
        for (&x, o) in xs.iter().zip(out.chunks_exact_mut(n)) {
            self.eval(x, o);
        }
    }
}

/// Most points of one rule application (Gauss-Kronrod 7/15: 15).
pub(crate) const RULE_POINTS: usize = 15;

/// One Gauss-Kronrod rule on a piece; `bufs` is scratch of length
/// `RULE_POINTS n` (the integrand at every point), `g` of length `n`.
#[inline(always)]
fn rule<F: VecIntegrand>(
    table: &Rule,
    f: &mut F,
    ends: (f64, f64),
    (a, b, kind): (f64, f64, Kind),
    bufs: &mut [Complex64],
    g: &mut [Complex64],
) -> Result<Piece, NumericalError> {
    let n = g.len();
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let mut k = vec![Complex64::new(0.0, 0.0); n];
    g.fill(Complex64::new(0.0, 0.0));
    // the open end of a tail holds all of it beyond `a`: there
    // |K15 - G7| can miss a structure that repeats out to infinity (the
    // Floquet zones), so its error is at least its absolute content
    // `int |f|` (by the Kronrod rule), largest over the components
    let open_end = kind != Kind::Plain && b == 1.0;
    let mut content = if open_end { vec![0.0; n] } else { Vec::new() };
    let last = table.xgk.len() - 1;
    // the points in the order of the sums below: -x_i, +x_i, ..., the centre
    let mut xs = [0.0; RULE_POINTS];
    let mut jacs = [0.0; RULE_POINTS];
    let np = table.points();
    for i in 0..=last {
        let pts: &[f64] = if i == last {
            &[c]
        } else {
            &[c - h * table.xgk[i], c + h * table.xgk[i]]
        };
        for (e, &s) in pts.iter().enumerate() {
            let (x, jac) = kind.map(s, ends);
            xs[2 * i + e] = x;
            jacs[2 * i + e] = jac;
        }
    }
    f.eval_batch(&xs[..np], &mut bufs[..np * n]);
    for i in 0..=last {
        let count = if i == last { 1 } else { 2 };
        for e in 0..count {
            let j = 2 * i + e;
            let (buf, jac) = (&bufs[j * n..(j + 1) * n], jacs[j]);
            let wk = table.wgk[i] * jac;
            for p in 0..n {
                k[p] += wk * buf[p];
            }
            for (p, c) in content.iter_mut().enumerate() {
                // |f| without hypot's overflow guard (the values here are
                // far from the range's ends; hypot was 3 % of the cost)
                *c += wk * cabs(buf[p]);
            }
            if i % 2 == 1 {
                let wg = table.wg[i / 2] * jac;
                for p in 0..n {
                    g[p] += wg * buf[p];
                }
            }
        }
    }
    let mut err2: f64 = 0.0;
    let mut finite = true;
    for p in 0..n {
        // a non-finite value anywhere makes its sum non-finite
        finite &= k[p].re.is_finite()
            && k[p].im.is_finite()
            && g[p].re.is_finite()
            && g[p].im.is_finite();
        err2 = err2.max((k[p] - g[p]).norm_sqr());
        k[p] *= h;
    }
    if !finite {
        let map = |s: f64| kind.map(s, ends).0;
        return Err(NumericalError::NonFinite {
            what: "Gauss-Kronrod quadrature (harmonics)",
            detail: format!("integrand between k = {:e} and {:e} 1/m", map(a), map(b)),
        });
    }
    Ok(Piece {
        a,
        b,
        kind,
        value: k,
        error: err2.sqrt().max(content.iter().copied().fold(0.0, f64::max)) * h.abs(),
    })
}

/// Integrates the `n`-vector function `f(x, out)` over the real line,
/// starting from the partition `start` (which must cover it: pieces from
/// `ends.0` to `ends.1` and the two tails mapped by
/// `x = ends.1 + s / (1 - s)`, `x = ends.0 - s / (1 - s)`, `0 < s < 1`),
/// bisecting the piece of largest error until the summed error is below
/// `max(abs_tol, rel_tol max_p |I_p|)`; also returns the final partition.
/// Inlined into its caller (the harmonics' dispatch,
/// [`crate::math::simd::dispatch`]).
#[inline(always)]
pub(crate) fn integrate_pieces<F: VecIntegrand>(
    mut f: F,
    n: usize,
    ends: (f64, f64),
    start: &[(f64, f64, Kind)],
    rel_tol: f64,
    abs_tol: f64,
    max_evaluations: usize,
) -> Result<(VecIntegral, Partition), NumericalError> {
    let table = &GK15;
    let mut buf = vec![Complex64::new(0.0, 0.0); RULE_POINTS * n];
    let mut g = vec![Complex64::new(0.0, 0.0); n];
    let mut evals = 0usize;
    let mut pieces = Vec::with_capacity(start.len() + 64);
    for &piece in start {
        pieces.push(rule(table, &mut f, ends, piece, &mut buf, &mut g)?);
        evals += table.points();
    }
    // running sums, updated per split; recomputed in piece order before
    // accepting (no drift in the returned value)
    let exact = |pieces: &[Piece]| {
        let mut total = vec![Complex64::new(0.0, 0.0); n];
        let mut err = 0.0;
        for p in pieces {
            for (t, v) in total.iter_mut().zip(&p.value) {
                *t += v;
            }
            err += p.error;
        }
        (total, err)
    };
    let (mut total, mut err) = exact(&pieces);
    loop {
        let scale = total
            .iter()
            .map(|v| v.norm_sqr())
            .fold(0.0, f64::max)
            .sqrt();
        let tol = abs_tol.max(rel_tol * scale);
        if err <= tol {
            let (t, e) = exact(&pieces);
            let scale = t.iter().map(|v| v.norm_sqr()).fold(0.0, f64::max).sqrt();
            if e <= abs_tol.max(rel_tol * scale) {
                let partition = pieces.iter().map(|p| (p.a, p.b, p.kind)).collect();
                return Ok((
                    VecIntegral {
                        value: t,
                        error: e,
                        evaluations: evals,
                    },
                    partition,
                ));
            }
            (total, err) = (t, e);
            continue;
        }
        if evals + 2 * table.points() > max_evaluations {
            return Err(NumericalError::NoConvergence {
                what: "Gauss-Kronrod quadrature (harmonics)",
                detail: format!(
                    "error estimate {err:e} above the tolerance {tol:e} after {evals} evaluations"
                ),
            });
        }
        let idx = pieces
            .iter()
            .enumerate()
            .max_by(|x, y| x.1.error.total_cmp(&y.1.error))
            .map(|(i, _)| i)
            .unwrap_or(0);
        let p = pieces.swap_remove(idx);
        let m = 0.5 * (p.a + p.b);
        if !(m > p.a && m < p.b) {
            return Err(NumericalError::NoConvergence {
                what: "Gauss-Kronrod quadrature (harmonics)",
                detail: format!("interval [{:e}, {:e}] cannot be split further", p.a, p.b),
            });
        }
        let left = rule(table, &mut f, ends, (p.a, m, p.kind), &mut buf, &mut g)?;
        let right = rule(table, &mut f, ends, (m, p.b, p.kind), &mut buf, &mut g)?;
        evals += 2 * table.points();
        for q in 0..n {
            total[q] += left.value[q] + right.value[q] - p.value[q];
        }
        err += left.error + right.error - p.error;
        pieces.push(left);
        pieces.push(right);
    }
}
