//! The discretely supported (periodic) track of docs/model.md §11: an
//! infinite rail ([`RailBeam`], Euler-Bernoulli or Timoshenko) on identical
//! supports at `x_n = n L` (`x = 0` is a support), each a pad over an
//! optional support mass on a foundation.
//!
//! Convention `e^{i(omega t - k x)}`, displacements positive downwards.
//!
//! # Stationary receptance (§11.2), exact closed form
//!
//! The free rail's Green's function is `G0(x) = sum_j a_j e^{-i k_j |x|}`
//! (two waves, `Im k_j < 0`), so with `lambda_j = e^{-i k_j L}` every lattice
//! sum over supports is a geometric series. The support displacements solve
//! the bi-infinite Toeplitz system `(I + K_s T) u = g`, `T_mn = G0((m - n) L)`,
//! whose symbol in `c = (z + 1/z) / 2` is
//! `1 + K_s sum_j a_j (1 - lambda_j^2) / (1 - 2 lambda_j c + lambda_j^2) = N(c) / (d_1 d_2)`,
//! `N` quadratic in `c` (its roots `c_r = cosh mu_r` are the Floquet waves,
//! `zeta_r = e^{-mu_r}`, `|zeta_r| < 1`). Partial fractions give the inverse
//! kernel exactly, `c_n = delta_n0 + sum_r b_r zeta_r^{|n|}`,
//! `b_r = -rho_r / sinh mu_r`, `rho_r = d_1 d_2 (c_r) / N'(c_r)`; the support
//! displacements `u_n` and the response
//! `alpha(x, x_F) = G0(x - x_F) - K_s sum_n G0(x - n L) u_n`
//! are sums of one-sided geometric sequences, summed in closed form. No
//! quadrature, no truncation: the result is exact to rounding.
//!
//! - `w < 0`: the complex conjugate of the value at `-w` (real response).
//! - A lossless track (no rail, pad or foundation damping) is evaluated at
//!   `w (1 - i 1e-9)`, the limit of vanishing damping (outgoing waves in the
//!   pass bands); relative effect about 1e-9 away from resonances.
//! - Low frequency: a free rail has no static stiffness, so `G0` and the
//!   support sum grow like `w^(-3/2)` and cancel; below
//!   [`LOW_FREQUENCY_RAD_S`] (20 Hz) the transfer-matrix form of the same
//!   periodic structure ([`transfer`]) is used, exact down to the static
//!   receptance at `w = 0`.
//!
//! # Moving-load harmonics (§11.3)
//!
//! See [`harmonics`]: one wavenumber integral per frequency, all harmonics
//! from the same integrand evaluations.

// Index loops over small fixed-size matrices read as the formulas they code.
#![allow(clippy::needless_range_loop)]

use std::f64::consts::PI;
use std::sync::Arc;

use num_complex::Complex64;

use super::{
    EulerBernoulliKelvinVoigtStart, EulerBernoulliStart, MovingResponse, ShortTimeStart,
    TimoshenkoStart, Track,
};
use crate::error::{positive, Error, ParameterError};
use crate::track::rail::RailBeam;

mod bands;
pub mod harmonics;
mod integrand;
mod lattice;
mod quadrature;
pub mod table;
mod tail;
mod transfer;

pub use harmonics::{receptance_harmonics, receptance_harmonics_grid, HarmonicsOptions};

const I: Complex64 = Complex64::new(0.0, 1.0);
const ONE: Complex64 = Complex64::new(1.0, 0.0);
const ZERO: Complex64 = Complex64::new(0.0, 0.0);

/// Relative imaginary shift of the frequency on a lossless track: the
/// limit of vanishing damping (outgoing waves), a relative effect of about
/// this size away from resonances.
pub const LOSSLESS_SHIFT: f64 = 1e-9;

/// Below this angular frequency (rad/s; 20 Hz) the free-rail closed form
/// loses digits to the cancellation between the free rail and the supports
/// (measured against the finite-element track: 2e-6 relative at 0.5 Hz,
/// 2e-8 at 2 Hz, 2e-10 at 10 Hz, 4e-12 at 30 Hz); the transfer-matrix form
/// ([`transfer`]), exact down to `w = 0`, takes over.
pub const LOW_FREQUENCY_RAD_S: f64 = 2.0 * PI * 20.0;

/// The support mass on its foundation (MODEL §11.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportMass {
    /// Support mass `M_s` (a half sleeper, or the slab of one bay), kg.
    pub mass_kg: f64,
    /// Foundation stiffness `k_f`, N/m.
    pub foundation_stiffness_n_per_m: f64,
    /// Foundation viscous damping `c_f`, N s/m (>= 0).
    pub foundation_damping_n_s_per_m: f64,
}

/// The physical parameters of the discretely supported track (one rail).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscreteTrackParams {
    /// The rail (beam model, section values, Kelvin-Voigt damping time).
    pub rail: RailBeam,
    /// Support spacing `L`, m.
    pub spacing_m: f64,
    /// Pad stiffness `k_p` of one support, N/m.
    pub pad_stiffness_n_per_m: f64,
    /// Pad viscous damping `c_p` of one support, N s/m (>= 0).
    pub pad_damping_n_s_per_m: f64,
    /// The support mass on its foundation; `None`: the pads sit on a rigid
    /// base.
    pub support_mass: Option<SupportMass>,
}

/// `x` finite and `>= 0`.
fn non_negative(name: &str, x: f64, unit: &'static str) -> Result<f64, ParameterError> {
    if !x.is_finite() {
        return Err(ParameterError::NotFinite {
            parameter: name.into(),
            value: x,
            unit,
        });
    }
    if x < 0.0 {
        return Err(ParameterError::Inconsistent {
            parameter: name.into(),
            reason: format!("{x:e} {unit} is negative (must be >= 0)"),
        });
    }
    Ok(x)
}

/// Names of the physical quantities in errors (the configuration layer maps
/// them to its keys with [`ParameterError::with_parameter`]).
pub mod names {
    /// Support spacing.
    pub const SPACING: &str = "support spacing L";
    /// Pad stiffness.
    pub const PAD_STIFFNESS: &str = "support pad stiffness k_p";
    /// Pad damping.
    pub const PAD_DAMPING: &str = "support pad damping c_p";
    /// Support mass.
    pub const MASS: &str = "support mass M_s";
    /// Foundation stiffness.
    pub const FOUNDATION_STIFFNESS: &str = "support foundation stiffness k_f";
    /// Foundation damping.
    pub const FOUNDATION_DAMPING: &str = "support foundation damping c_f";
    /// Harmonic count.
    pub const HARMONICS: &str = "receptance harmonics M";
    /// Response position.
    pub const POSITION: &str = "response position x";
    /// Load position.
    pub const LOAD_POSITION: &str = "load position x_F";
}

impl DiscreteTrackParams {
    /// Checks every value: rail mass, bending stiffness (and shear
    /// stiffness, rotary inertia) finite and positive, damping time
    /// `>= 0`; spacing, pad stiffness, support mass and foundation
    /// stiffness finite and positive; dampings finite and `>= 0`.
    ///
    /// # Errors
    /// The first [`ParameterError`], naming the physical quantity.
    pub fn validate(&self) -> Result<(), ParameterError> {
        let r = &self.rail;
        positive("rail mass m_1", r.mass_kg_per_m, "kg/m")?;
        positive(
            "rail bending stiffness EI_1",
            r.bending_stiffness_n_m2,
            "N m^2",
        )?;
        if let Some(s) = r.shear {
            positive("rail shear stiffness kGA", s.shear_stiffness_n, "N")?;
            positive("rail rotary inertia rhoI", s.rotary_inertia_kg_m, "kg m")?;
        }
        non_negative("rail damping time tau", r.damping_time_s, "s")?;
        positive(names::SPACING, self.spacing_m, "m")?;
        positive(names::PAD_STIFFNESS, self.pad_stiffness_n_per_m, "N/m")?;
        non_negative(names::PAD_DAMPING, self.pad_damping_n_s_per_m, "N s/m")?;
        if let Some(s) = &self.support_mass {
            positive(names::MASS, s.mass_kg, "kg")?;
            positive(
                names::FOUNDATION_STIFFNESS,
                s.foundation_stiffness_n_per_m,
                "N/m",
            )?;
            non_negative(
                names::FOUNDATION_DAMPING,
                s.foundation_damping_n_s_per_m,
                "N s/m",
            )?;
        }
        Ok(())
    }

    /// Support dynamic stiffness seen by the rail at the complex frequency
    /// `w` (rad/s), N/m (MODEL §11.1):
    /// `K_s = k~_p (k~_f - M_s w^2) / (k~_p + k~_f - M_s w^2)`, `k~ = k + i w c`;
    /// pads on a rigid base: `K_s = k~_p`.
    pub fn support_stiffness(&self, w: Complex64) -> Complex64 {
        let kp = self.pad_stiffness_n_per_m + I * w * self.pad_damping_n_s_per_m;
        match &self.support_mass {
            None => kp,
            Some(s) => {
                let kf = s.foundation_stiffness_n_per_m + I * w * s.foundation_damping_n_s_per_m
                    - s.mass_kg * w * w;
                kp * kf / (kp + kf)
            }
        }
    }

    /// Whether the track has no damping at all (rail, pads, foundation).
    pub fn is_lossless(&self) -> bool {
        self.rail.damping_time_s == 0.0
            && self.pad_damping_n_s_per_m == 0.0
            && self
                .support_mass
                .is_none_or(|s| s.foundation_damping_n_s_per_m == 0.0)
    }

    /// The same track without any damping (for the undamped dispersion).
    pub fn lossless(&self) -> Self {
        let mut p = *self;
        p.rail.damping_time_s = 0.0;
        p.pad_damping_n_s_per_m = 0.0;
        if let Some(s) = &mut p.support_mass {
            s.foundation_damping_n_s_per_m = 0.0;
        }
        p
    }
}

/// The two Floquet waves at one frequency: `u(x + L) = e^{-mu_r} u(x)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloquetWaves {
    /// Propagation constants `mu_r` (`Re mu_r >= 0`, `Im mu_r` in
    /// `(-pi, pi]`), the least attenuated first.
    pub mu: [Complex64; 2],
}

/// The frequency-dependent quantities of the closed form at one (complex)
/// frequency.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Lattice {
    /// Free-rail wavenumbers `k_j`, 1/m.
    pub k: [Complex64; 2],
    /// Free-rail amplitudes `a_j`, m/N.
    pub a: [Complex64; 2],
    /// `lambda_j = e^{-i k_j L}`.
    pub lambda: [Complex64; 2],
    /// Support dynamic stiffness `K_s`, N/m.
    pub ks: Complex64,
    /// Floquet ratios `zeta_r = e^{-mu_r}`, `|zeta_r| < 1`.
    pub zeta: [Complex64; 2],
    /// Inverse-kernel weights `b_r`.
    pub b: [Complex64; 2],
}

/// A one-sided geometric sequence `coef ratio^{dir (n - start)}` for
/// `dir (n - start) >= 0`, zero otherwise.
#[derive(Debug, Clone, Copy)]
struct Piece {
    coef: Complex64,
    ratio: Complex64,
    start: i64,
    dir: i8,
}

/// `sum_n P_n Q_n` of two one-sided geometric sequences, in closed form.
fn pair_sum(p: &Piece, q: &Piece) -> Complex64 {
    if p.dir == q.dir {
        // common range: n >= max(start) (dir +) or n <= min(start) (dir -)
        let n0 = if p.dir > 0 {
            p.start.max(q.start)
        } else {
            p.start.min(q.start)
        };
        let ep = (i64::from(p.dir) * (n0 - p.start)) as i32;
        let eq = (i64::from(q.dir) * (n0 - q.start)) as i32;
        p.coef * p.ratio.powi(ep) * q.coef * q.ratio.powi(eq) / (ONE - p.ratio * q.ratio)
    } else {
        // the + sequence from its start up to the - sequence's start
        let (plus, minus) = if p.dir > 0 { (p, q) } else { (q, p) };
        if plus.start > minus.start {
            return ZERO;
        }
        let n = (minus.start - plus.start) as usize;
        // sum_{t=0}^{n} rp^t rm^{n-t}
        let mut s = ZERO;
        let mut pw = ONE;
        for _ in 0..=n {
            s = s * minus.ratio + pw;
            pw *= plus.ratio;
        }
        // Horner above gives sum_t rp^t rm^{n-t} only if built the right way:
        // s_{i+1} = s_i rm + rp^i, after n+1 steps s = sum_i rp^i rm^{n-i}.
        plus.coef * minus.coef * s
    }
}

/// The discretely supported track.
#[derive(Debug, Clone)]
pub struct DiscreteTrack {
    p: DiscreteTrackParams,
    lossless: bool,
    v_cr: f64,
}

impl DiscreteTrack {
    /// Builds the track and its critical speed (see
    /// [`DiscreteTrack::critical_speed_m_per_s`]).
    ///
    /// # Errors
    /// [`ParameterError`] from [`DiscreteTrackParams::validate`];
    /// [`crate::NumericalError`] if the critical speed cannot be located.
    pub fn new(p: &DiscreteTrackParams) -> Result<Self, Error> {
        p.validate()?;
        let mut t = DiscreteTrack {
            p: *p,
            lossless: p.is_lossless(),
            v_cr: f64::INFINITY,
        };
        t.v_cr = bands::critical_speed(&t)?;
        Ok(t)
    }

    /// The parameters.
    pub fn params(&self) -> &DiscreteTrackParams {
        &self.p
    }

    /// Support spacing `L`, m.
    pub fn spacing_m(&self) -> f64 {
        self.p.spacing_m
    }

    /// Support dynamic stiffness `K_s(w)`, N/m, at the real frequency `w`
    /// (rad/s).
    pub fn support_stiffness(&self, w: f64) -> Complex64 {
        self.p.support_stiffness(Complex64::new(w, 0.0))
    }

    /// The complex frequency at which a real `w > 0` is evaluated.
    fn eval_frequency(&self, w: f64) -> Complex64 {
        if self.lossless {
            Complex64::new(w, -LOSSLESS_SHIFT * w)
        } else {
            Complex64::new(w, 0.0)
        }
    }

    /// The closed-form quantities at the complex frequency `w`.
    pub(crate) fn lattice(&self, w: Complex64) -> Lattice {
        let l = self.p.spacing_m;
        let waves = self.p.rail.free_waves_complex(w);
        let k = [waves[0].wavenumber, waves[1].wavenumber];
        let a = [waves[0].amplitude, waves[1].amplitude];
        let lambda = k.map(|kj| (-I * kj * l).exp());
        let ks = self.p.support_stiffness(w);
        // d_j(c) = p_j - q_j c, e_j = K_s a_j (1 - lambda_j^2)
        let pj = lambda.map(|x| ONE + x * x);
        let qj = lambda.map(|x| 2.0 * x);
        let ej = [
            ks * a[0] * (ONE - lambda[0] * lambda[0]),
            ks * a[1] * (ONE - lambda[1] * lambda[1]),
        ];
        // N(c) = n2 c^2 + n1 c + n0
        let n2 = qj[0] * qj[1];
        let n1 = -(pj[0] * qj[1] + pj[1] * qj[0] + ej[0] * qj[1] + ej[1] * qj[0]);
        let n0 = pj[0] * pj[1] + ej[0] * pj[1] + ej[1] * pj[0];
        let disc = (n1 * n1 - 4.0 * n2 * n0).sqrt();
        let qq = if (n1.conj() * disc).re >= 0.0 {
            -0.5 * (n1 + disc)
        } else {
            -0.5 * (n1 - disc)
        };
        let cr = [qq / n2, n0 / qq];
        let mut zeta = [ZERO; 2];
        let mut b = [ZERO; 2];
        for r in 0..2 {
            let c = cr[r];
            let s = (c * c - ONE).sqrt();
            let (z1, z2) = (c - s, c + s);
            let z = if z1.norm() <= z2.norm() { z1 } else { z2 };
            let d1 = pj[0] - qj[0] * c;
            let d2 = pj[1] - qj[1] * c;
            let rho = d1 * d2 / (2.0 * n2 * c + n1);
            zeta[r] = z;
            b[r] = -rho * 2.0 * z / (ONE - z * z);
        }
        Lattice {
            k,
            a,
            lambda,
            ks,
            zeta,
            b,
        }
    }

    /// Floquet propagation constants `mu_r(w)` at the real frequency `w`
    /// (rad/s, `w != 0`): `u(x + L) = e^{-mu} u(x)` for a free wave,
    /// `Re mu >= 0`, the least attenuated first.
    pub fn floquet_waves(&self, w: f64) -> FloquetWaves {
        let wa = w.abs();
        let zeta = if wa >= LOW_FREQUENCY_RAD_S {
            self.lattice(self.eval_frequency(wa)).zeta
        } else {
            transfer::TransferModel::new(self, self.eval_frequency_low(wa)).zeta()
        };
        let mut mu = zeta.map(|z| {
            let mut m = -z.ln();
            if w < 0.0 {
                m = m.conj();
            }
            m
        });
        if mu[1].re < mu[0].re {
            mu.swap(0, 1);
        }
        FloquetWaves { mu }
    }

    /// The least attenuated Floquet propagation constant `mu(w)`.
    pub fn propagation_constant(&self, w: f64) -> Complex64 {
        self.floquet_waves(w).mu[0]
    }

    /// Track decay rate `Delta = 20 log10(e) Re(mu) / L`, dB/m, of the least
    /// attenuated Floquet wave at the real frequency `w` (rad/s).
    pub fn decay_rate_db_per_m(&self, w: f64) -> f64 {
        20.0 * std::f64::consts::LOG10_E * self.propagation_constant(w).re / self.p.spacing_m
    }

    /// The pinned-pinned frequency, Hz: the exact condition `mu = i pi` with
    /// nodes at the supports. A free-rail wave of wavenumber `pi / L` has its
    /// nodes at every support and so exists for any support stiffness: the
    /// frequency is the first bending mode of one simply supported span
    /// ([`RailBeam::pinned_pinned_frequency_hz`]). The peak of the mid-span
    /// receptance lies near it ([`Self::midspan_peak_hz`]).
    pub fn pinned_pinned_frequency_hz(&self) -> f64 {
        self.p.rail.pinned_pinned_frequency_hz(self.p.spacing_m)
    }

    /// The frequency (Hz) of the largest mid-span point receptance
    /// `|alpha(L/2, L/2)|` in `[f_lo, f_hi]` Hz (a scan of 400 points refined
    /// by golden-section search to 1e-6 relative).
    pub fn midspan_peak_hz(&self, f_lo: f64, f_hi: f64) -> f64 {
        let l = self.p.spacing_m;
        let g = |f: f64| self.receptance(0.5 * l, 0.5 * l, 2.0 * PI * f).norm();
        crate::math::numerics::golden_max(g, f_lo, f_hi, 1e-6 * f_hi, "mid-span receptance peak")
            .map(|(f, _)| f)
            .unwrap_or_else(|_| {
                // scan fallback
                let n = 400;
                (0..=n)
                    .map(|i| f_lo + (f_hi - f_lo) * i as f64 / n as f64)
                    .fold((f_lo, 0.0), |best, f| {
                        let v = g(f);
                        if v > best.1 {
                            (f, v)
                        } else {
                            best
                        }
                    })
                    .0
            })
    }

    /// Stationary receptance `alpha(x, x_F, w)`, m/N: rail displacement at
    /// `x` (m, `x = 0` a support) under a unit harmonic force at `x_F` (m),
    /// angular frequency `w` (rad/s, any sign; `alpha(-w) = conj alpha(w)`).
    /// Exact closed form (module docs). Below [`LOW_FREQUENCY_RAD_S`]
    /// (including `w = 0`, the static receptance) the equally exact
    /// transfer-matrix form (bay transfer matrix by a matrix exponential,
    /// Floquet waves from its eigenvalues), which has no cancellation there.
    pub fn receptance(&self, x: f64, x_f: f64, w: f64) -> Complex64 {
        let wa = w.abs();
        let r = if wa >= LOW_FREQUENCY_RAD_S {
            let lat = self.lattice(self.eval_frequency(wa));
            self.receptance_with(&lat, x, x_f)
        } else {
            self.low_frequency_receptance(x, x_f, wa)
        };
        if w < 0.0 {
            r.conj()
        } else {
            r
        }
    }

    /// Point receptance `alpha(x, x, w)`, m/N.
    pub fn point_receptance(&self, x: f64, w: f64) -> Complex64 {
        self.receptance(x, x, w)
    }

    /// The transfer-matrix form at low frequency (exact at `w = 0`).
    fn low_frequency_receptance(&self, x: f64, x_f: f64, w: f64) -> Complex64 {
        let l = self.p.spacing_m;
        let s = (x_f / l).floor();
        let xi = x_f - s * l;
        let xr = x - s * l;
        let tm = transfer::TransferModel::new(self, self.eval_frequency_low(w));
        tm.receptance(xr, xi, l * l * l / self.p.rail.bending_stiffness_n_m2)
    }

    /// The complex frequency of the transfer-matrix form (`w >= 0`; a
    /// lossless track gets the same relative shift as the closed form, and
    /// an absolute one of `LOSSLESS_SHIFT` rad/s at `w = 0`, where it is
    /// immaterial).
    fn eval_frequency_low(&self, w: f64) -> Complex64 {
        if self.lossless {
            Complex64::new(w, -LOSSLESS_SHIFT * w.max(1.0))
        } else {
            Complex64::new(w, 0.0)
        }
    }

    /// `alpha(x, x_F)` from the closed-form quantities at one frequency.
    pub(crate) fn receptance_with(&self, lat: &Lattice, x: f64, x_f: f64) -> Complex64 {
        let l = self.p.spacing_m;
        // periodicity: load in bay 0, xi in [0, L)
        let s = (x_f / l).floor();
        let xi = x_f - s * l;
        let xr = x - s * l;
        let q = (xr / l).floor();
        let chi = xr - q * l;
        let q = q as i64;
        let Lattice {
            k,
            a,
            lambda,
            ks,
            zeta,
            b,
        } = *lat;
        // free rail
        let g0: Complex64 = (0..2)
            .map(|j| a[j] * (-I * k[j] * (xr - xi).abs()).exp())
            .sum();
        // f_n = G0(nL - xi): left (n <= 0) alpha_j nu^{-n}, right beta_j nu^{n-1}
        let al = [0, 1].map(|j| a[j] * (-I * k[j] * xi).exp());
        let be = [0, 1].map(|j| a[j] * (-I * k[j] * (l - xi)).exp());
        // u_n = f_n + sum_r b_r W^r_n, in slots [lambda_0, lambda_1, zeta_0, zeta_1]
        let mut right = [ZERO; 4]; // coefficient of ratio^{n-1}, n >= 1
        let mut left = [ZERO; 4]; // coefficient of ratio^{-n}, n <= 0
        for j in 0..2 {
            right[j] += be[j];
            left[j] += al[j];
        }
        for r in 0..2 {
            let z = zeta[r];
            for j in 0..2 {
                let nu = lambda[j];
                let inv1 = ONE / (ONE - z * nu);
                let inv2 = ONE / (z - nu);
                // n >= 1: z^n [al/(1-z nu) + be/(z-nu)] + nu^n [be z/(1-z nu) - be/(z-nu)]
                right[2 + r] += b[r] * (al[j] * inv1 + be[j] * inv2) * z;
                right[j] += b[r] * be[j] * (z * inv1 - inv2) * nu;
                // n <= 0: z^{n'} [be z/(1-z nu) + al z/(z-nu)] + nu^{n'} [al z nu/(1-z nu) - al nu/(z-nu)]
                left[2 + r] += b[r] * (be[j] * z * inv1 + al[j] * z * inv2);
                left[j] += b[r] * al[j] * nu * (z * inv1 - inv2);
            }
        }
        let ratios = [lambda[0], lambda[1], zeta[0], zeta[1]];
        // e_m = G0(x - mL): m <= q: a_j e^{-ik chi} lambda^{q-m}; m >= q+1: a_j e^{-ik (L-chi)} lambda^{m-q-1}
        let mut sum = ZERO;
        for j in 0..2 {
            let el = Piece {
                coef: a[j] * (-I * k[j] * chi).exp(),
                ratio: lambda[j],
                start: q,
                dir: -1,
            };
            let er = Piece {
                coef: a[j] * (-I * k[j] * (l - chi)).exp(),
                ratio: lambda[j],
                start: q + 1,
                dir: 1,
            };
            for slot in 0..4 {
                let ur = Piece {
                    coef: right[slot],
                    ratio: ratios[slot],
                    start: 1,
                    dir: 1,
                };
                let ul = Piece {
                    coef: left[slot],
                    ratio: ratios[slot],
                    start: 0,
                    dir: -1,
                };
                sum += pair_sum(&el, &ur)
                    + pair_sum(&el, &ul)
                    + pair_sum(&er, &ur)
                    + pair_sum(&er, &ul);
            }
        }
        g0 - ks * sum
    }

    /// Critical speed, m/s: the minimum phase velocity `omega / k` over the
    /// unfolded undamped Floquet bands (band `n` at `k` in
    /// `((n-1) pi / L, n pi / L]`), searched over the first
    /// [`bands::CRITICAL_BANDS`] bands.
    pub fn critical_speed_m_per_s(&self) -> f64 {
        self.v_cr
    }

    /// Pass bands of the undamped track below `f_max` Hz: intervals (Hz) in
    /// which a Floquet wave propagates (`|cosh mu| <= 1` real), edges to
    /// 1e-9 relative.
    pub fn pass_bands_hz(&self, f_max: f64) -> Vec<(f64, f64)> {
        bands::pass_bands_hz(self, f_max)
    }

    /// The moving-load receptance harmonics `alpha_p(Omega, V)`,
    /// `p = -M..M` (index `p + M`), m/N, with the default options.
    ///
    /// # Errors
    /// As [`harmonics::receptance_harmonics`].
    pub fn receptance_harmonics(
        &self,
        omega: f64,
        v: f64,
        m: usize,
    ) -> Result<Vec<Complex64>, Error> {
        harmonics::receptance_harmonics(self, omega, v, m, &HarmonicsOptions::default())
    }
}

/// A periodic track: what the configuration and CLI layers read of a
/// discretely supported track through [`Track::periodic`].
pub trait PeriodicTrack: Send + Sync + std::fmt::Debug {
    /// Support spacing `L`, m.
    fn spacing_m(&self) -> f64;
    /// Stationary receptance `alpha(x, x_F, w)`, m/N (`x`, `x_F` in m from a
    /// support, `w` rad/s).
    fn stationary_receptance(&self, x: f64, x_f: f64, w: f64) -> Complex64;
    /// Moving-load receptance harmonics `alpha_p(Omega, V)`, `p = -M..M`
    /// (index `p + M`), m/N; `Omega` rad/s, `V` m/s.
    ///
    /// # Errors
    /// [`ParameterError`] for a bad velocity or harmonic count;
    /// [`crate::NumericalError`] if the quadrature does not converge.
    fn receptance_harmonics(&self, omega: f64, v: f64, m: usize) -> Result<Vec<Complex64>, Error>;
    /// The harmonics of [`Self::receptance_harmonics`] at every frequency of
    /// `omegas` (rad/s; element `i` of the result belongs to `omegas[i]`),
    /// m/N, for one velocity `v` (m/s). Each result meets the same
    /// quadrature tolerance as [`Self::receptance_harmonics`] but may differ
    /// from it within that tolerance (a sorted grid lets the quadrature
    /// start from a neighbour's converged partition); independent of the
    /// number of threads.
    ///
    /// # Errors
    /// As [`Self::receptance_harmonics`], for the first failing frequency.
    fn receptance_harmonics_grid(
        &self,
        omegas: &[f64],
        v: f64,
        m: usize,
    ) -> Result<Vec<Vec<Complex64>>, Error>;
    /// The least attenuated Floquet propagation constant `mu(w)`.
    fn propagation_constant(&self, w: f64) -> Complex64;
    /// Decay rate, dB/m, at `w` rad/s.
    fn decay_rate_db_per_m(&self, w: f64) -> f64;
    /// Pinned-pinned frequency, Hz.
    fn pinned_pinned_frequency_hz(&self) -> f64;
    /// Pass bands of the undamped track below `f_max` Hz.
    fn pass_bands_hz(&self, f_max: f64) -> Vec<(f64, f64)>;
}

impl PeriodicTrack for DiscreteTrack {
    fn spacing_m(&self) -> f64 {
        self.p.spacing_m
    }
    fn stationary_receptance(&self, x: f64, x_f: f64, w: f64) -> Complex64 {
        self.receptance(x, x_f, w)
    }
    fn receptance_harmonics(&self, omega: f64, v: f64, m: usize) -> Result<Vec<Complex64>, Error> {
        DiscreteTrack::receptance_harmonics(self, omega, v, m)
    }
    fn receptance_harmonics_grid(
        &self,
        omegas: &[f64],
        v: f64,
        m: usize,
    ) -> Result<Vec<Vec<Complex64>>, Error> {
        harmonics::receptance_harmonics_grid(self, omegas, v, m, &HarmonicsOptions::default())
    }
    fn propagation_constant(&self, w: f64) -> Complex64 {
        DiscreteTrack::propagation_constant(self, w)
    }
    fn decay_rate_db_per_m(&self, w: f64) -> f64 {
        DiscreteTrack::decay_rate_db_per_m(self, w)
    }
    fn pinned_pinned_frequency_hz(&self) -> f64 {
        DiscreteTrack::pinned_pinned_frequency_hz(self)
    }
    fn pass_bands_hz(&self, f_max: f64) -> Vec<(f64, f64)> {
        DiscreteTrack::pass_bands_hz(self, f_max)
    }
}

/// `alpha_0(Omega, V)` of [`DiscreteTrack`] along frequency.
struct MeanMovingResponse<'a> {
    track: &'a DiscreteTrack,
    v: f64,
}

impl MovingResponse for MeanMovingResponse<'_> {
    fn velocity(&self) -> f64 {
        self.v
    }
    fn evaluate(&mut self, omega: f64) -> Result<Complex64, Error> {
        let h = harmonics::receptance_harmonics(
            self.track,
            omega,
            self.v,
            0,
            &HarmonicsOptions::default(),
        )?;
        Ok(h[0])
    }
}

impl Track for DiscreteTrack {
    fn critical_speed(&self) -> f64 {
        self.v_cr
    }

    /// The unfolded undamped Floquet bands: at `k` (1/m) the frequency of
    /// band `n = max(1, ceil(|k| L / pi))` at Floquet phase `k L`
    /// (empty above [`bands::BAND_SEARCH_MAX_HZ`]).
    fn dispersion(&self, k: f64) -> Vec<f64> {
        bands::unfolded(self, k).into_iter().collect()
    }

    /// Frequencies (Hz, ascending, below [`bands::BAND_SEARCH_MAX_HZ`]) at
    /// which a Floquet wave of zero phase (`mu = 0`: all bays in phase)
    /// exists: the lower edges of the pass bands that start at `k = 0`.
    fn cut_on_frequencies_hz(&self) -> Vec<f64> {
        bands::band_frequencies(self, 1.0, bands::BAND_SEARCH_MAX_HZ)
            .iter()
            .map(|w| w / (2.0 * PI))
            .collect()
    }

    /// The harmonic `p = 0` of the moving-load receptance, `alpha_0(Omega, V)`
    /// (MODEL §11.3): the rail displacement at the load at the load's own
    /// frequency, averaged over the bay. It is the whole answer only on a
    /// continuous track; on this one the sidebands `alpha_p`, `p != 0`, come
    /// from [`Track::periodic`] (the time domain and the frequency domain
    /// with sidebands use them). Used for the contact resonance of the
    /// time-step rule and as the frequency-domain model without sidebands.
    fn moving_receptance(&self, v: f64) -> Result<Box<dyn MovingResponse + '_>, ParameterError> {
        self.check_velocity(v)?;
        Ok(Box::new(MeanMovingResponse { track: self, v }))
    }

    /// The free rail's start (the supports act later than the first
    /// instants): Euler-Bernoulli, with Kelvin-Voigt damping, or Timoshenko,
    /// as the rail (no distributed damping acts on it).
    fn short_time_start(&self) -> Arc<dyn ShortTimeStart> {
        let r = &self.p.rail;
        let (m, ei, tau) = (r.mass_kg_per_m, r.bending_stiffness_n_m2, r.damping_time_s);
        match r.shear {
            Some(s) => Arc::new(TimoshenkoStart::new(m, s.shear_stiffness_n, 0.0, tau)),
            None if tau > 0.0 => Arc::new(EulerBernoulliKelvinVoigtStart::new(ei, m, 0.0, tau)),
            None => Arc::new(EulerBernoulliStart::new(ei, m, 0.0)),
        }
    }

    /// The decay rate of the least attenuated Floquet wave
    /// ([`DiscreteTrack::decay_rate_db_per_m`]).
    fn decay_rate_db_per_m(&self, w: f64) -> Result<f64, Error> {
        Ok(DiscreteTrack::decay_rate_db_per_m(self, w))
    }

    fn periodic(&self) -> Option<&dyn PeriodicTrack> {
        Some(self)
    }
}
