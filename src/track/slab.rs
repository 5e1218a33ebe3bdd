//! The continuous two-layer track of docs/model.md §3 and §10: a rail beam
//! (Euler-Bernoulli or Timoshenko, optional Kelvin-Voigt damping, see
//! [`RailBeam`]) on a Winkler pad over a second layer (the half slab, a beam
//! of bending stiffness `EI_2`; or, with `EI_2 = 0`, the sleepers of a
//! ballasted track smeared into a mass without bending stiffness) on a
//! Winkler ground, one rail.
//!
//! In the wavenumber-frequency domain (`e^{i(omega t - k x)}`) the dynamic
//! stiffness matrix is
//! `D = [[D_rail + s1, -s1], [-s1, EI2 k^4 - m2 w^2 + s1 + s2]]`,
//! `s_j = k_j + i w c_j`, with the rail's `D_rail = A / B`
//! (Euler-Bernoulli: `A = EI1 k^4 - m1 w^2`, `B = 1`); the rail flexibility
//! is `H11 = D22 / det D = D22 B / ((A + s1 B) D22 - s1^2 B)`, a ratio of
//! polynomials in `k` once `w = Omega + k V`.
//!
//! **Degrees and the upper half plane.** The polynomials are built from
//! inputs whose vanishing parts are left out (`V = 0`: `w` is the constant
//! `Omega`; `tau = 0`: no damping factor; `EI_2 = 0`: no `k^4` in `D22`), so
//! no structurally zero leading coefficient is ever formed. A leading
//! coefficient that cancels to rounding (`|c_n| <= TRIM_REL sum |terms|`,
//! the same products in absolute values) is trimmed, and since the count of
//! roots in the upper half plane then is unknown (a root went through
//! infinity: `V` at a wave speed of the bare rail), that is an error. The
//! degree of the denominator is `deg A + deg D22` with
//! `deg A = 4 (+1 for Kelvin-Voigt Euler-Bernoulli, +2 for Kelvin-Voigt
//! Timoshenko, at V > 0)` and `deg D22 = 4 (EI_2 > 0), 2 (EI_2 = 0, V > 0),
//! 0 (EI_2 = 0, V = 0)`. At `V = 0` the polynomial is even and half of its
//! `d_0` roots lie in the upper half plane. No root is ever real (the
//! damping dissipates power at every real `k` and `w != 0`, and the static
//! stiffness at `w = 0` is positive definite), so as `V` grows from 0 the
//! roots do not cross the real axis: the `d - d_0` roots that the degree
//! gains at `V > 0` come in from infinity, at `k ~ (w* - Omega) / V` with
//! `w*` a natural frequency of the large-wavenumber limit (the sleeper mass
//! on its springs, `1 + i w tau = 0` of Kelvin-Voigt), damped, `Im w* > 0`:
//! all in the upper half plane. Hence `d_0 / 2 + (d - d_0)` upper roots, for
//! every frequency; the residue evaluator checks the count and that no root
//! is on the real axis.
//!
//! The default track (Euler-Bernoulli rail, `tau = 0`, `EI_2 > 0`, Part I)
//! keeps its original code path, so its numbers are bit-identical.

use std::sync::Arc;

use num_complex::Complex64;

use super::asymptote::{EulerBernoulliKelvinVoigtStart, TimoshenkoStart};
use super::residues::{RationalTrack, ResidueReceptance};
use super::{min_phase_velocity, EulerBernoulliStart, MovingResponse, ShortTimeStart, Track};
use super::{RailBeam, TimoshenkoShear};
use crate::error::positive;
use crate::error::{Error, NumericalError, ParameterError};
use crate::math::numerics::golden_max;
use crate::math::poly;

const I: Complex64 = Complex64::new(0.0, 1.0);

#[inline]
fn c(re: f64) -> Complex64 {
    Complex64::new(re, 0.0)
}

/// The physical parameters of the slab track (per rail, half track).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlabTrackParams {
    /// Rail mass per length `m_1`, kg/m.
    pub rail_mass_kg_per_m: f64,
    /// Rail bending stiffness `EI_1`, N m^2.
    pub rail_bending_stiffness_n_m2: f64,
    /// Pad stiffness per length `k_1`, N/m^2.
    pub pad_stiffness_n_per_m2: f64,
    /// Pad damping per length `c_1`, N s/m^2.
    pub pad_damping_n_s_per_m2: f64,
    /// Slab mass per length `m_2`, kg/m.
    pub slab_mass_kg_per_m: f64,
    /// Slab bending stiffness `EI_2`, N m^2 (0: sleepers smeared into a
    /// mass without bending stiffness, the ballasted track of
    /// docs/model.md §10.2).
    pub slab_bending_stiffness_n_m2: f64,
    /// Ground stiffness per length `k_2`, N/m^2.
    pub ground_stiffness_n_per_m2: f64,
    /// Ground damping per length `c_2`, N s/m^2.
    pub ground_damping_n_s_per_m2: f64,
}

impl SlabTrackParams {
    /// Checks that every value is finite and positive, except the slab
    /// bending stiffness, which may be 0 (the ballasted track); the model's
    /// own condition (the configuration layer checks the accepted ranges).
    ///
    /// # Errors
    /// The first [`ParameterError`], naming the physical quantity.
    pub fn validate(&self) -> Result<(), ParameterError> {
        positive("rail mass m_1", self.rail_mass_kg_per_m, "kg/m")?;
        positive(
            "rail bending stiffness EI_1",
            self.rail_bending_stiffness_n_m2,
            "N m^2",
        )?;
        positive("pad stiffness k_1", self.pad_stiffness_n_per_m2, "N/m^2")?;
        positive("pad damping c_1", self.pad_damping_n_s_per_m2, "N s/m^2")?;
        positive("slab mass m_2", self.slab_mass_kg_per_m, "kg/m")?;
        // EI_2 = 0 is the ballasted track (sleepers without bending stiffness)
        if !self.slab_bending_stiffness_n_m2.is_finite() {
            return Err(ParameterError::NotFinite {
                parameter: "slab bending stiffness EI_2".into(),
                value: self.slab_bending_stiffness_n_m2,
                unit: "N m^2",
            });
        }
        if self.slab_bending_stiffness_n_m2 < 0.0 {
            return Err(ParameterError::Inconsistent {
                parameter: "slab bending stiffness EI_2".into(),
                reason: format!(
                    "EI_2 = {} N m^2 is negative (0 is the ballasted track)",
                    crate::error::fmt_value(self.slab_bending_stiffness_n_m2)
                ),
            });
        }
        positive(
            "ground stiffness k_2",
            self.ground_stiffness_n_per_m2,
            "N/m^2",
        )?;
        positive(
            "ground damping c_2",
            self.ground_damping_n_s_per_m2,
            "N s/m^2",
        )?;
        Ok(())
    }
}

/// A leading coefficient of the moving-load polynomials whose modulus is at
/// most this fraction of the sum of the moduli of the terms that formed it
/// has cancelled to rounding (a few hundred ulps of the terms).
pub const TRIM_REL: f64 = 1e-13;

/// The continuous two-layer track (one rail): the slab track of Part I, and
/// with another rail beam or `EI_2 = 0` the rest of the continuous family.
#[derive(Debug, Clone)]
pub struct SlabTrack {
    p: SlabTrackParams,
    rail: RailBeam,
    v_cr: f64,
    k_cr: f64,
}

impl SlabTrack {
    /// Builds the track with Part I's lossless Euler-Bernoulli rail and its
    /// critical speed.
    ///
    /// # Errors
    /// [`ParameterError`] for a value that is not finite and positive
    /// (`EI_2` may be 0); [`crate::NumericalError`] if the minimum phase
    /// velocity cannot be located.
    pub fn new(p: &SlabTrackParams) -> Result<Self, Error> {
        Self::with_rail(p, None, 0.0)
    }

    /// Builds the track with the rail of mass `p.rail_mass_kg_per_m` and
    /// bending stiffness `p.rail_bending_stiffness_n_m2`, a Timoshenko beam
    /// if `shear` is given (else Euler-Bernoulli), with the Kelvin-Voigt
    /// damping time `damping_time_s` (s, >= 0; 0 for a lossless rail).
    ///
    /// # Errors
    /// As [`Self::new`]; [`ParameterError`] for a shear value that is not
    /// finite and positive or a damping time that is negative.
    pub fn with_rail(
        p: &SlabTrackParams,
        shear: Option<TimoshenkoShear>,
        damping_time_s: f64,
    ) -> Result<Self, Error> {
        p.validate()?;
        let (m, ei) = (p.rail_mass_kg_per_m, p.rail_bending_stiffness_n_m2);
        let rail = match shear {
            None => RailBeam::euler_bernoulli(m, ei)?,
            Some(s) => RailBeam::timoshenko(m, ei, s.shear_stiffness_n, s.rotary_inertia_kg_m)?,
        }
        .with_damping_time(damping_time_s)?;
        let mut t = SlabTrack {
            p: *p,
            rail,
            v_cr: f64::INFINITY,
            k_cr: 0.0,
        };
        let (k, v) = if t.is_part_one() {
            min_phase_velocity(|k| t.dispersion_pair(k)[0])?
        } else {
            lowest_stationary_phase_velocity(|k| t.dispersion(k))?
        };
        t.k_cr = k;
        t.v_cr = v;
        Ok(t)
    }

    /// The parameters.
    pub fn params(&self) -> &SlabTrackParams {
        &self.p
    }

    /// The rail beam.
    pub fn rail(&self) -> &RailBeam {
        &self.rail
    }

    /// Whether this is Part I's track (lossless Euler-Bernoulli rail,
    /// `EI_2 > 0`), computed by its original code path.
    pub fn is_part_one(&self) -> bool {
        !self.rail.is_timoshenko()
            && self.rail.damping_time_s == 0.0
            && self.p.slab_bending_stiffness_n_m2 > 0.0
    }

    /// Whether the second layer has no bending stiffness (`EI_2 = 0`, the
    /// ballasted track of docs/model.md §10.2).
    pub fn is_ballasted(&self) -> bool {
        self.p.slab_bending_stiffness_n_m2 == 0.0
    }

    /// Undamped dispersion: the two lowest angular frequencies (rad/s,
    /// ascending) of free waves of wavenumber `k` (1/m); for an
    /// Euler-Bernoulli rail the roots of
    /// `(EI1 k^4 + k1 - m1 w^2)(EI2 k^4 + k1 + k2 - m2 w^2) = k1^2`.
    pub fn dispersion_pair(&self, k: f64) -> [f64; 2] {
        if self.rail.is_timoshenko() {
            let w = self.timoshenko_dispersion(k);
            return [w[0], w[1]];
        }
        let p = &self.p;
        let k4 = k.powi(4);
        let a1 = p.rail_bending_stiffness_n_m2 * k4 + p.pad_stiffness_n_per_m2;
        let a2 = p.slab_bending_stiffness_n_m2 * k4
            + p.pad_stiffness_n_per_m2
            + p.ground_stiffness_n_per_m2;
        let (m1, m2) = (p.rail_mass_kg_per_m, p.slab_mass_kg_per_m);
        let qa = m1 * m2;
        let qb = m1 * a2 + m2 * a1;
        let qc = a1 * a2 - p.pad_stiffness_n_per_m2.powi(2);
        let disc = (qb * qb - 4.0 * qa * qc).max(0.0).sqrt();
        let x_hi = (qb + disc) / (2.0 * qa);
        let x_lo = qc / (qa * x_hi);
        [x_lo.max(0.0).sqrt(), x_hi.sqrt()]
    }

    /// The three undamped branches (rad/s, ascending) of a Timoshenko rail
    /// on the two layers: eigenvalues `w^2` of `K - w^2 M` in the real
    /// amplitudes `(w1, phi, w2)` (`psi = i phi`), `M = diag(m1, rhoI, m2)`,
    /// `K = [[kGA k^2 + k1, kGA k, -k1], [kGA k, kGA + EI1 k^2, 0],
    /// [-k1, 0, EI2 k^4 + k1 + k2]]` (eliminating `phi` gives `D_rail + k1`
    /// of the deflection).
    fn timoshenko_dispersion(&self, k: f64) -> [f64; 3] {
        let p = &self.p;
        let Some(s) = self.rail.shear else {
            return [0.0; 3];
        };
        let (kga, ri) = (s.shear_stiffness_n, s.rotary_inertia_kg_m);
        let (ei, m1) = (p.rail_bending_stiffness_n_m2, p.rail_mass_kg_per_m);
        let (k1, k2, m2) = (
            p.pad_stiffness_n_per_m2,
            p.ground_stiffness_n_per_m2,
            p.slab_mass_kg_per_m,
        );
        let sm = [m1.sqrt(), ri.sqrt(), m2.sqrt()];
        let kk = [
            [kga * k * k + k1, kga * k, -k1],
            [kga * k, kga + ei * k * k, 0.0],
            [
                -k1,
                0.0,
                p.slab_bending_stiffness_n_m2 * k.powi(4) + k1 + k2,
            ],
        ];
        let a = nalgebra::Matrix3::from_fn(|i, j| kk[i][j] / (sm[i] * sm[j]));
        let mut ev: Vec<f64> = a.symmetric_eigenvalues().iter().copied().collect();
        ev.sort_by(f64::total_cmp);
        [ev[0].max(0.0).sqrt(), ev[1].max(0.0).sqrt(), ev[2].sqrt()]
    }

    /// Wavenumber at which the phase velocity of the lower branch is
    /// smallest, 1/m.
    pub fn critical_wavenumber(&self) -> f64 {
        self.k_cr
    }

    /// The residue evaluator of `alpha_r(Omega, V)` (with access to the roots).
    ///
    /// # Errors
    /// As [`Track::check_velocity`].
    pub fn residues(&self, v: f64) -> Result<ResidueReceptance<'_, Self>, ParameterError> {
        ResidueReceptance::new(self, v)
    }

    /// Degree of the moving-load denominator in `k` at velocity `v` (m/s),
    /// from the structure (module documentation).
    pub fn denominator_degree(&self, v: f64) -> usize {
        let moving = v != 0.0;
        let kv = moving && self.rail.damping_time_s > 0.0;
        let deg_a = 4 + match (kv, self.rail.is_timoshenko()) {
            (false, _) => 0,
            (true, false) => 1,
            (true, true) => 2,
        };
        let deg_d22 = if !self.is_ballasted() {
            4
        } else if moving {
            2
        } else {
            0
        };
        deg_a + deg_d22
    }

    /// Numerator and denominator of `H11(k, Omega + k V)` for every variant
    /// (module documentation): values, or (`abs`) the same products with the
    /// moduli of the inputs and sums for differences, the size of the terms
    /// behind each coefficient.
    fn general_polynomials(&self, om: f64, v: f64, abs: bool) -> (Vec<Complex64>, Vec<Complex64>) {
        let b = Build { abs };
        let p = &self.p;
        let tau = self.rail.damping_time_s;
        let (m1, m2) = (p.rail_mass_kg_per_m, p.slab_mass_kg_per_m);
        let (k1, c1) = (p.pad_stiffness_n_per_m2, p.pad_damping_n_s_per_m2);
        let (k2, c2) = (p.ground_stiffness_n_per_m2, p.ground_damping_n_s_per_m2);
        let ei = p.rail_bending_stiffness_n_m2;
        // w = Om + k V, the Kelvin-Voigt factor d = 1 + i w tau, s_j = k_j + i w c_j
        let w = b.lin(c(om), c(v));
        let w2 = pmul(&w, &w);
        let d = b.lin(Complex64::new(1.0, om * tau), Complex64::new(0.0, tau * v));
        let s1 = b.lin(Complex64::new(k1, om * c1), Complex64::new(0.0, c1 * v));
        let s2 = b.lin(Complex64::new(k2, om * c2), Complex64::new(0.0, c2 * v));
        let (a, bb) = match self.rail.shear {
            None => (
                b.sub(&pshift(&pscale(&d, ei), 4), &pscale(&w2, m1)),
                vec![c(1.0)],
            ),
            Some(s) => {
                let (kga, ri) = (s.shear_stiffness_n, s.rotary_inertia_kg_m);
                let d2 = pmul(&d, &d);
                // A = kGA EI d^2 k^4 - (kGA rhoI + m EI) d w^2 k^2 - m w^2 (kGA d - rhoI w^2)
                let t1 = pshift(&pscale(&d2, kga * ei), 4);
                let t2 = pshift(&pmul(&pscale(&d, kga * ri + m1 * ei), &w2), 2);
                let t3 = pmul(&pscale(&w2, m1), &b.sub(&pscale(&d, kga), &pscale(&w2, ri)));
                let a = b.sub(&b.sub(&t1, &t2), &t3);
                // B = EI d k^2 + kGA d - rhoI w^2
                let bb = b.sub(
                    &padd(&pshift(&pscale(&d, ei), 2), &pscale(&d, kga)),
                    &pscale(&w2, ri),
                );
                (a, bb)
            }
        };
        let mut d22 = b.sub(&padd(&s1, &s2), &pscale(&w2, m2));
        if p.slab_bending_stiffness_n_m2 > 0.0 {
            d22 = padd(&d22, &pshift(&[c(p.slab_bending_stiffness_n_m2)], 4));
        }
        let num = pmul(&d22, &bb);
        let a_s1b = padd(&a, &pmul(&s1, &bb));
        let den = b.sub(&pmul(&a_s1b, &d22), &pmul(&pmul(&s1, &s1), &bb));
        (num, den)
    }
}

/// Smallest stationary phase velocity `w(k)/k` over the undamped branches
/// (rad/s of 1/m): `(k, v)` in 1/m and m/s. Like [`min_phase_velocity`]
/// (a scan of `log k` over `1e-4 .. 1e4` 1/m refined by golden section), but
/// each branch's interior local minima are the candidates: on the ballasted
/// track the lower branch tends to the sleeper frequency, so its phase
/// velocity falls towards 0 as `k -> infinity` without a stationary point
/// (these waves are excited at every speed, damped, and are no resonance of
/// the moving load); the critical speed is where phase and group velocity
/// meet.
///
/// # Errors
/// [`NumericalError::CheckFailed`] if no branch has an interior minimum.
fn lowest_stationary_phase_velocity<F: Fn(f64) -> Vec<f64>>(
    branches: F,
) -> Result<(f64, f64), NumericalError> {
    let (lo, hi) = ((1e-4f64).ln(), (1e4f64).ln());
    let n = 4000;
    let h = (hi - lo) / n as f64;
    let samples: Vec<Vec<f64>> = (0..=n)
        .map(|i| {
            let k = (lo + h * i as f64).exp();
            branches(k).iter().map(|w| w / k).collect()
        })
        .collect();
    let nb = samples[0].len();
    let mut best: Option<(f64, f64)> = None;
    for j in 0..nb {
        let col: Vec<f64> = samples.iter().map(|s| s[j]).collect();
        for (i0, win) in col.windows(3).enumerate() {
            let i = i0 + 1;
            let (a, b, cc) = (win[0], win[1], win[2]);
            if b < a && b <= cc {
                let phase = |lk: f64| {
                    let k = lk.exp();
                    -branches(k)[j] / k
                };
                let (lk, negv) = golden_max(
                    phase,
                    lo + h * (i - 1) as f64,
                    lo + h * (i + 1) as f64,
                    1e-13,
                    "track critical speed",
                )?;
                if best.is_none_or(|(_, v)| -negv < v) {
                    best = Some((lk.exp(), -negv));
                }
            }
        }
    }
    best.ok_or_else(|| NumericalError::CheckFailed {
        what: "track critical speed",
        detail: "no branch has a minimum phase velocity inside k = 1e-4 .. 1e4 1/m".into(),
    })
}

/// Builder of the moving-load polynomials: values, or moduli (`abs`).
struct Build {
    abs: bool,
}

impl Build {
    fn val(&self, z: Complex64) -> Complex64 {
        if self.abs {
            c(z.norm())
        } else {
            z
        }
    }

    /// `a + b k`, without the `k` term when `b = 0` (`V = 0`, `tau = 0`).
    fn lin(&self, a: Complex64, b: Complex64) -> Vec<Complex64> {
        if b == Complex64::new(0.0, 0.0) {
            vec![self.val(a)]
        } else {
            vec![self.val(a), self.val(b)]
        }
    }

    fn sub(&self, a: &[Complex64], b: &[Complex64]) -> Vec<Complex64> {
        if self.abs {
            padd(a, b)
        } else {
            padd(a, &pscale(b, -1.0))
        }
    }
}

fn padd(a: &[Complex64], b: &[Complex64]) -> Vec<Complex64> {
    let mut out = vec![c(0.0); a.len().max(b.len())];
    for (o, x) in out.iter_mut().zip(a) {
        *o += x;
    }
    for (o, x) in out.iter_mut().zip(b) {
        *o += x;
    }
    out
}

fn pscale(a: &[Complex64], s: f64) -> Vec<Complex64> {
    a.iter().map(|x| x * s).collect()
}

fn pshift(a: &[Complex64], n: usize) -> Vec<Complex64> {
    let mut out = vec![c(0.0); n];
    out.extend_from_slice(a);
    out
}

fn pmul(a: &[Complex64], b: &[Complex64]) -> Vec<Complex64> {
    let mut out = Vec::new();
    poly::mul_into(a, b, &mut out);
    out
}

/// Drops leading coefficients that vanish (exactly, or to rounding against
/// the moduli `mag` of the terms behind them, [`TRIM_REL`]).
fn trim(p: &mut Vec<Complex64>, mag: &[Complex64]) {
    while p.len() > 1 {
        let n = p.len() - 1;
        let lead = p[n].norm();
        if lead == 0.0 || lead <= TRIM_REL * mag.get(n).map_or(0.0, |m| m.re) {
            p.pop();
        } else {
            break;
        }
    }
}

impl Track for SlabTrack {
    fn critical_speed(&self) -> f64 {
        self.v_cr
    }

    /// Euler-Bernoulli rail: the two branches of [`SlabTrack::dispersion_pair`];
    /// Timoshenko: three (the third starts at the rail's shear cut-on
    /// `sqrt(kGA / rhoI)`, where the cross-sections rotate).
    fn dispersion(&self, k: f64) -> Vec<f64> {
        if self.rail.is_timoshenko() {
            self.timoshenko_dispersion(k).to_vec()
        } else {
            self.dispersion_pair(k).to_vec()
        }
    }

    /// ```
    /// use wheelrail::track::Track;
    /// let t = wheelrail::config::TrackParams::default().model().unwrap();
    /// let f = t.cut_on_frequencies_hz();
    /// assert!((f[0] - 62.77).abs() < 0.01 && (f[1] - 251.65).abs() < 0.01);
    /// ```
    fn cut_on_frequencies_hz(&self) -> Vec<f64> {
        let tp = 2.0 * std::f64::consts::PI;
        self.dispersion(0.0).iter().map(|w| w / tp).collect()
    }

    fn moving_receptance(&self, v: f64) -> Result<Box<dyn MovingResponse + '_>, ParameterError> {
        Ok(Box::new(ResidueReceptance::new(self, v)?))
    }

    fn decay_rate_db_per_m(&self, w: f64) -> Result<f64, Error> {
        super::residues::decay_rate_db_per_m(self, w)
    }

    /// At `k = 0` the rail and the slab (or sleeper) translations, a
    /// two-degree-of-freedom system: `(m_1 l^2 + c_1 l + k_1)(m_2 l^2 +
    /// (c_1 + c_2) l + k_1 + k_2) = (c_1 l + k_1)^2` (the bending stiffness,
    /// the rail's Kelvin-Voigt damping and a Timoshenko rail's rotation,
    /// which does not move the rail, do not enter). `None` if its roots
    /// cannot be found or one of them does not decay.
    fn free_decay_rate_per_s(&self) -> Option<f64> {
        let p = &self.p;
        let (m1, c1, k1) = (
            p.rail_mass_kg_per_m,
            p.pad_damping_n_s_per_m2,
            p.pad_stiffness_n_per_m2,
        );
        let (m2, c2, k2) = (
            p.slab_mass_kg_per_m,
            p.ground_damping_n_s_per_m2,
            p.ground_stiffness_n_per_m2,
        );
        let (a, b) = ([k1, c1, m1], [k1 + k2, c1 + c2, m2]);
        let mut q = [0.0; 5];
        for i in 0..3 {
            for j in 0..3 {
                q[i + j] += a[i] * b[j];
            }
        }
        // less (c_1 l + k_1)^2
        q[0] -= k1 * k1;
        q[1] -= 2.0 * c1 * k1;
        q[2] -= c1 * c1;
        let q: Vec<Complex64> = q.iter().map(|&x| Complex64::new(x, 0.0)).collect();
        let roots = poly::roots(&q).ok()?;
        let rate = roots.iter().map(|l| -l.re).fold(f64::INFINITY, f64::min);
        (rate > 0.0 && rate.is_finite()).then_some(rate)
    }

    /// The start of the rail beam with the pad damping on the rail:
    /// [`EulerBernoulliStart`] (lossless Euler-Bernoulli),
    /// [`EulerBernoulliKelvinVoigtStart`] (Kelvin-Voigt Euler-Bernoulli),
    /// [`TimoshenkoStart`] (Timoshenko, any damping time).
    fn short_time_start(&self) -> Arc<dyn ShortTimeStart> {
        let (m, ei) = (
            self.p.rail_mass_kg_per_m,
            self.p.rail_bending_stiffness_n_m2,
        );
        let c1 = self.p.pad_damping_n_s_per_m2;
        let tau = self.rail.damping_time_s;
        match self.rail.shear {
            Some(s) => Arc::new(TimoshenkoStart::new(m, s.shear_stiffness_n, c1, tau)),
            None if tau > 0.0 => Arc::new(EulerBernoulliKelvinVoigtStart::new(ei, m, c1, tau)),
            None => Arc::new(EulerBernoulliStart::new(ei, m, c1)),
        }
    }
}

impl RationalTrack for SlabTrack {
    fn upper_roots(&self) -> usize {
        4
    }

    /// `d_0 / 2 + (d - d_0)` (module documentation), `d_0` the degree at
    /// `V = 0`; a degree below the structural one (a cancelled leading
    /// coefficient) gives an impossible count, which the evaluator reports.
    fn upper_roots_at(&self, v: f64, degree: usize) -> usize {
        if self.is_part_one() {
            return 4;
        }
        let d0 = self.denominator_degree(0.0);
        if degree != self.denominator_degree(v) {
            return usize::MAX;
        }
        degree - d0 / 2
    }

    fn flexibility(&self, k: Complex64, w: Complex64) -> Complex64 {
        let p = &self.p;
        let k4 = k * k * k * k;
        let s1 = p.pad_stiffness_n_per_m2 + I * w * p.pad_damping_n_s_per_m2;
        let s2 = p.ground_stiffness_n_per_m2 + I * w * p.ground_damping_n_s_per_m2;
        let d22 = p.slab_bending_stiffness_n_m2 * k4 - p.slab_mass_kg_per_m * w * w + s1 + s2;
        if self.is_part_one() {
            let d11 = p.rail_bending_stiffness_n_m2 * k4 - p.rail_mass_kg_per_m * w * w + s1;
            return d22 / (d11 * d22 - s1 * s1);
        }
        let (a, b) = self.rail.stiffness_parts(k, w);
        d22 * b / ((a + s1 * b) * d22 - s1 * s1 * b)
    }

    fn moving_polynomials(
        &self,
        om: f64,
        v: f64,
        num: &mut Vec<Complex64>,
        den: &mut Vec<Complex64>,
    ) {
        if !self.is_part_one() {
            let (mut n, mut d) = self.general_polynomials(om, v, false);
            let (nm, dm) = self.general_polynomials(om, v, true);
            trim(&mut n, &nm);
            trim(&mut d, &dm);
            *num = n;
            *den = d;
            return;
        }
        let p = &self.p;
        let (m1, m2) = (p.rail_mass_kg_per_m, p.slab_mass_kg_per_m);
        let (k1, c1) = (p.pad_stiffness_n_per_m2, p.pad_damping_n_s_per_m2);
        let (k2, c2) = (p.ground_stiffness_n_per_m2, p.ground_damping_n_s_per_m2);
        // omega = Om + k V: omega^2 = Om^2 + 2 Om V k + V^2 k^2
        let s1 = [Complex64::new(k1, om * c1), Complex64::new(0.0, c1 * v)];
        let d11 = [
            Complex64::new(k1 - m1 * om * om, om * c1),
            Complex64::new(-2.0 * m1 * om * v, c1 * v),
            c(-m1 * v * v),
            c(0.0),
            c(p.rail_bending_stiffness_n_m2),
        ];
        let d22 = [
            Complex64::new(k1 + k2 - m2 * om * om, om * (c1 + c2)),
            Complex64::new(-2.0 * m2 * om * v, (c1 + c2) * v),
            c(-m2 * v * v),
            c(0.0),
            c(p.slab_bending_stiffness_n_m2),
        ];
        crate::math::poly::mul_into(&d11, &d22, den);
        let mut s1s1 = [c(0.0); 3];
        s1s1[0] = s1[0] * s1[0];
        s1s1[1] = 2.0 * s1[0] * s1[1];
        s1s1[2] = s1[1] * s1[1];
        for (j, x) in s1s1.iter().enumerate() {
            den[j] -= x;
        }
        num.clear();
        num.extend_from_slice(&d22);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The decay rate at the damping scale `eps` against `eps` times the
    /// first-order modal rate `phi^T C phi / (2 phi^T M phi)` of the
    /// undamped modes: the first neglected term is `O(eps)` relative.
    const LIGHT_DAMPING_REL: f64 = 1e-5;

    fn part_one() -> SlabTrackParams {
        SlabTrackParams {
            rail_mass_kg_per_m: 60.0,
            rail_bending_stiffness_n_m2: 6.4e6,
            pad_stiffness_n_per_m2: 1.4e8,
            pad_damping_n_s_per_m2: 6.7e4,
            slab_mass_kg_per_m: 900.0,
            slab_bending_stiffness_n_m2: 6e7,
            ground_stiffness_n_per_m2: 1.5e8,
            ground_damping_n_s_per_m2: 1e5,
        }
    }

    /// The slowest free decay of the two layers at `k = 0` tends to the
    /// modal damping of the undamped modes as the damping vanishes (an
    /// independent closed form: the 2 x 2 generalised eigenproblem and
    /// first-order perturbation), on the slab and the sleeper (`EI_2 = 0`)
    /// parameters.
    #[test]
    fn free_decay_rate_meets_the_light_damping_modal_limit() {
        let eps = 1e-6;
        for ei2 in [6e7, 0.0] {
            let p = SlabTrackParams {
                slab_bending_stiffness_n_m2: ei2,
                ..part_one()
            };
            let light = SlabTrackParams {
                pad_damping_n_s_per_m2: eps * p.pad_damping_n_s_per_m2,
                ground_damping_n_s_per_m2: eps * p.ground_damping_n_s_per_m2,
                ..p
            };
            let rate = SlabTrack::new(&light)
                .unwrap()
                .free_decay_rate_per_s()
                .unwrap()
                / eps;
            let (m1, k1, c1) = (
                p.rail_mass_kg_per_m,
                p.pad_stiffness_n_per_m2,
                p.pad_damping_n_s_per_m2,
            );
            let (m2, k2, c2) = (
                p.slab_mass_kg_per_m,
                p.ground_stiffness_n_per_m2,
                p.ground_damping_n_s_per_m2,
            );
            // det(K - x M) = m1 m2 x^2 - (m1 (k1 + k2) + m2 k1) x + k1 k2
            let (a, b, c) = (m1 * m2, -(m1 * (k1 + k2) + m2 * k1), k1 * k2);
            let disc = (b * b - 4.0 * a * c).sqrt();
            let modal = [(-b - disc) / (2.0 * a), (-b + disc) / (2.0 * a)].map(|x| {
                // the first row: (k1 - m1 x) u1 - k1 u2 = 0
                let (u1, u2) = (k1, k1 - m1 * x);
                let ct = c1 * (u1 - u2) * (u1 - u2) + c2 * u2 * u2;
                ct / (2.0 * (m1 * u1 * u1 + m2 * u2 * u2))
            });
            let expected = modal[0].min(modal[1]);
            assert!(
                ((rate - expected) / expected).abs() <= LIGHT_DAMPING_REL,
                "EI_2 = {ei2}: {rate} vs {expected} 1/s"
            );
        }
    }
}
