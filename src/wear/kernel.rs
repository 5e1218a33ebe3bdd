//! The wear law along the bay of a discrete track (docs/model.md §13):
//! its Fourier coefficients `K_j(k)` at the parametric force, exactly or
//! from a checked interpolant in the force, and the growth rate with
//! sidebands they give ([`sideband_growth_rate`]). Used by
//! [`super::GrowthModel`] and [`super::PatternModel`].

use num_complex::Complex64;

use super::law::WearLaw;
use crate::frequency::sidebands::Sidebands;

/// Bay samples per harmonic of the parametric force for the Fourier
/// coefficients of the wear law along the bay (the law is a smooth function
/// of the band-limited force, its coefficients converge geometrically: on
/// slab-discrete at 20..100 m/s 2 samples per harmonic already agree with
/// 16 to 1e-12 of `K_0`, the rounding of the sums).
pub const WEAR_BAY_SAMPLES_PER_HARMONIC: usize = 4;

/// The growth rate per passage with sidebands (docs/model.md §13):
/// `G = -H_c Re{ sum_{p=-P..P} K_{-p} D_p / r^ }`, with `h_c` the contact
/// filter at `k`, `kernel[j + P]` the Fourier coefficient `K_j(k)` (m/N,
/// `j = -P..P`) along the bay of the linearised wear law at the parametric
/// force ([`wear_kernel_coefficients`]) and `D_p / r^` (N/m) the force
/// harmonics of the sideband model at `k + 2 pi p / L`. With a bay-constant
/// law (`K_j = c_F H_w delta_j0`) it is [`growth_rate`] of `D_0`.
///
/// ```
/// use num_complex::Complex64;
/// use wheelrail::frequency::sidebands::Sidebands;
/// let z = Complex64::new(0.0, 0.0);
/// let d0 = Complex64::from_polar(1e9, -2.0);
/// let sb = Sidebands { omega: 1e3, omega_l: 1e2, force_per_roughness: vec![z, d0, z] };
/// let k = [z, Complex64::new(2e-14, 0.0), z];
/// let g = wheelrail::wear::growth::sideband_growth_rate(0.9, &k, &sb);
/// assert_eq!(g, wheelrail::wear::growth_rate(2e-14, 1.0, 0.9, d0));
/// ```
pub fn sideband_growth_rate(h_c: f64, kernel: &[Complex64], sidebands: &Sidebands) -> f64 {
    let p = sidebands.sidebands() as i64;
    let pk = (kernel.len() / 2) as i64;
    let mut s = Complex64::new(0.0, 0.0);
    for q in -p..=p {
        if q.abs() <= pk {
            s += kernel[(pk - q) as usize] * sidebands.at(q);
        }
    }
    -h_c * s.re
}

/// The Fourier coefficients `K_j(k) = mean_i K(k, Q_p(theta_i)) e^{-i j
/// theta_i}`, `j = -P..P` (index `j + P`), m/N, of the linearised wear law
/// [`WearLaw::linear_response`] at the wavenumber `k` (rad/m) along the bay,
/// from the parametric force `q_p` (N) at the phases `theta_i = 2 pi i / n`
/// of one bay ([`parametric_force_samples`]).
pub fn wear_kernel_coefficients(law: &WearLaw, k: f64, q_p: &[f64], p: usize) -> Vec<Complex64> {
    wear_kernel_with(law, k, q_p, &KernelPhases::new(q_p.len(), p))
}

/// The unit phasors `(cos, sin)` of `-j 2 pi i / n`, `j = -P..P`, `i =
/// 0..n`, of [`wear_kernel_coefficients`]: the same for every wavenumber of
/// a velocity, computed once (`Complex64::from_polar(x, t)` is `(x cos t, x
/// sin t)`, so the coefficients are bit-identical).
pub(super) struct KernelPhases {
    n: usize,
    p: usize,
    cs: Vec<(f64, f64)>,
}

impl KernelPhases {
    pub(super) fn new(n: usize, p: usize) -> Self {
        let nf = n.max(1) as f64;
        let pi = p as i64;
        let cs = (-pi..=pi)
            .flat_map(|j| {
                (0..n).map(move |i| {
                    let t = -(j as f64) * 2.0 * std::f64::consts::PI * i as f64 / nf;
                    (t.cos(), t.sin())
                })
            })
            .collect();
        KernelPhases { n, p, cs }
    }
}

/// [`wear_kernel_coefficients`] with the phasors computed once.
pub(super) fn wear_kernel_with(
    law: &WearLaw,
    k: f64,
    q_p: &[f64],
    ph: &KernelPhases,
) -> Vec<Complex64> {
    let n = q_p.len().max(1) as f64;
    debug_assert_eq!(ph.n, q_p.len());
    let g: Vec<f64> = q_p.iter().map(|&q| law.linear_response(k, q)).collect();
    (0..2 * ph.p + 1)
        .map(|jj| {
            let row = &ph.cs[jj * ph.n..(jj + 1) * ph.n];
            g.iter()
                .zip(row)
                .map(|(&x, &(c, s))| Complex64::new(x * c, x * s))
                .sum::<Complex64>()
                / n
        })
        .collect()
}

/// Chebyshev-Lobatto degree of the interpolant of the linearised wear law
/// `K(k, Q)` in the force `Q` over the range of the parametric force
/// ([`GrowthModel::with_harmonics_table`]): `K` is a smooth function of `Q`
/// (powers `Q^(1/3)` and Bessel functions of `k a(Q)`, `a ~ Q^(1/3)`) over a
/// range of a few percent about `Q0`, so 13 values stand for the
/// [`WEAR_BAY_SAMPLES_PER_HARMONIC`] `(4 P_b + 1)` samples of the bay.
pub const KERNEL_FORCE_DEGREE: usize = 12;

/// Relative tolerance of that interpolant, of the largest `|K|` at its
/// nodes, checked per wavenumber at the bay sample where the node
/// polynomial is largest (a miss: that wavenumber takes every sample
/// exactly). Far below the table's 1e-6: the kernel adds nothing visible.
pub const KERNEL_FORCE_TOLERANCE: f64 = 1e-11;

/// A parametric force whose range is below this share of its largest value
/// is taken as constant (no interpolant: the nodes would nearly coincide and
/// every sample is as cheap exactly).
const FLAT_FORCE: f64 = 1e-9;

/// The Fourier coefficients of the wear law along the bay through the
/// interpolant in the force: `K_j = sum_n C_jn K(k, Q_n)` at the
/// [`KERNEL_FORCE_DEGREE`] + 1 Lobatto nodes `Q_n` of the force range,
/// `C_jn = mean_i e^{-i j theta_i} W_in`, `W` the barycentric weights of the
/// bay samples (computed once per velocity).
pub(super) struct KernelPlan {
    nodes: Vec<f64>,
    /// `C_jn`, `(2P + 1) x (degree + 1)`, row-major.
    coef: Vec<Complex64>,
    /// The check sample and its weights.
    test: usize,
    test_weights: Vec<f64>,
}

impl KernelPlan {
    /// `None` for a force range too narrow to interpolate on (then every
    /// sample is exact).
    pub(super) fn new(q_p: &[f64], ph: &KernelPhases) -> Option<Self> {
        let lo = q_p.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = q_p.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if !(hi - lo > FLAT_FORCE * hi.abs()) || q_p.len() <= KERNEL_FORCE_DEGREE + 1 {
            return None;
        }
        let d = KERNEL_FORCE_DEGREE;
        let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
        let ts: Vec<f64> = (0..=d)
            .map(|j| -(std::f64::consts::PI * j as f64 / d as f64).cos())
            .collect();
        let nodes: Vec<f64> = ts
            .iter()
            .enumerate()
            .map(|(j, &t)| match j {
                0 => lo,
                j if j == d => hi,
                _ => mid + half * t,
            })
            .collect();
        let weights = |q: f64| -> Vec<f64> {
            let t = (q - mid) / half;
            let mut w = vec![0.0; d + 1];
            if let Some(j) = nodes.iter().position(|&x| x == q) {
                w[j] = 1.0;
                return w;
            }
            let mut den = 0.0;
            for (j, &tj) in ts.iter().enumerate() {
                if t == tj {
                    w.iter_mut().for_each(|x| *x = 0.0);
                    w[j] = 1.0;
                    return w;
                }
                let sign = if j % 2 == 0 { 1.0 } else { -1.0 };
                let wj = if j == 0 || j == d { 0.5 * sign } else { sign } / (t - tj);
                w[j] = wj;
                den += wj;
            }
            w.iter_mut().for_each(|x| *x /= den);
            w
        };
        let n = q_p.len();
        let rows: Vec<Vec<f64>> = q_p.iter().map(|&q| weights(q)).collect();
        let mut coef = vec![Complex64::new(0.0, 0.0); (2 * ph.p + 1) * (d + 1)];
        for jj in 0..2 * ph.p + 1 {
            for (i, row) in rows.iter().enumerate() {
                let (c, s) = ph.cs[jj * ph.n + i];
                for (nn, &w) in row.iter().enumerate() {
                    coef[jj * (d + 1) + nn] += Complex64::new(c * w, s * w);
                }
            }
        }
        coef.iter_mut().for_each(|c| *c /= n as f64);
        // the sample where the node polynomial prod (t - t_j) is largest
        let test = (0..n)
            .max_by(|&a, &b| {
                let f = |q: f64| {
                    let t = (q - mid) / half;
                    ts.iter().map(|tj| (t - tj).abs()).product::<f64>()
                };
                f(q_p[a]).total_cmp(&f(q_p[b]))
            })
            .unwrap_or(0);
        Some(KernelPlan {
            test_weights: rows[test].clone(),
            nodes,
            coef,
            test,
        })
    }

    /// `K_j(k)`, `j = -P..P`, m/N, through the interpolant, or from every
    /// sample ([`wear_kernel_with`]) if the check misses
    /// [`KERNEL_FORCE_TOLERANCE`].
    pub(super) fn kernel(
        &self,
        law: &WearLaw,
        k: f64,
        q_p: &[f64],
        ph: &KernelPhases,
    ) -> Vec<Complex64> {
        let g: Vec<f64> = self
            .nodes
            .iter()
            .map(|&q| law.linear_response(k, q))
            .collect();
        let scale = g.iter().map(|x| x.abs()).fold(0.0, f64::max);
        let interp: f64 = g.iter().zip(&self.test_weights).map(|(a, w)| a * w).sum();
        let exact = law.linear_response(k, q_p[self.test]);
        if !((interp - exact).abs() <= KERNEL_FORCE_TOLERANCE * scale) {
            return wear_kernel_with(law, k, q_p, ph);
        }
        let nd = self.nodes.len();
        (0..2 * ph.p + 1)
            .map(|jj| {
                self.coef[jj * nd..(jj + 1) * nd]
                    .iter()
                    .zip(&g)
                    .map(|(c, &x)| c * x)
                    .sum()
            })
            .collect()
    }
}

/// The parametric state the wear law is linearised about, at `v` (m/s) on
/// the periodic track `pt`: the compliance coefficients `c_j` (m/N) of the
/// harmonic balance with `m` rail harmonics for `p` sidebands
/// ([`balance_compliance`]) and the parametric force (N) on
/// [`WEAR_BAY_SAMPLES_PER_HARMONIC`] samples per harmonic of the bay
/// ([`parametric_force_samples`]).
///
/// # Errors
/// As [`balance_compliance`].
pub(super) fn bay_state(
    system: &crate::system::System,
    pt: &dyn crate::track::PeriodicTrack,
    v: f64,
    p: usize,
    m: usize,
) -> Result<(Vec<Complex64>, Vec<f64>), crate::error::Error> {
    use crate::frequency::sidebands::{balance_compliance, parametric_force_samples};
    let (c, d) = balance_compliance(system, pt, v, p, m)?;
    let ns = WEAR_BAY_SAMPLES_PER_HARMONIC * (2 * (d.len() / 2).max(2 * p) + 1);
    let q_p = parametric_force_samples(&d, system.contact().static_load(), ns);
    Ok((c, q_p))
}
