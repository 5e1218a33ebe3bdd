//! The integrand of the moving-load harmonics ([`super::harmonics`]):
//!
//! `F_p(k) = [delta_p0 H0(k) - K_s H0(k) H0(k - 2 pi p / L) / (L (1 + K_s S0))] / (2 pi)`
//! at `w = Omega + k V`, `p = -M..M`.
//!
//! Everything that depends on `w` alone (the rail flexibility's
//! polynomials, the two free waves, their `e^{-i k_j L}`, the support
//! stiffness: [`AtFrequency`]) is computed once per evaluation point at
//! `V > 0`, for the rule's 15 points side by side
//! ([`AtFrequency::lanes`]), and once per quadrature at `V = 0`; the lattice
//! sum then needs one cosine and the harmonics one quotient each (in one
//! vectorised loop; sines and cosines inline).

// Index loops over small fixed-size matrices read as the formulas they code.
#![allow(clippy::needless_range_loop)]

use std::f64::consts::PI;

use num_complex::Complex64;

use super::harmonics::W_MIN;
use super::lattice::{cdiv, csqrt, lattice_regular, Flexibility, SERIES_RADIUS};
use super::quadrature::VecIntegrand;
use super::tail::Tail;
use super::DiscreteTrack;
use crate::math::trig::sin_cos;

const I: Complex64 = Complex64::new(0.0, 1.0);
const ONE: Complex64 = Complex64::new(1.0, 0.0);

/// The quantities of the integrand that depend on the frequency
/// `w = Omega + k V` alone: the flexibility, the two free waves (as in
/// [`crate::track::rail::RailBeam::free_waves_complex`], `Im k_j < 0`) in
/// the form the lattice sum needs, and the support stiffness.
pub(super) struct AtFrequency {
    flex: Flexibility,
    /// `u_j = k_j L`.
    u: [Complex64; 2],
    /// `i a_j`, m/N.
    ia: [Complex64; 2],
    /// `lambda_j = e^{-i u'_j}` on the decaying branch `u'_j` (see
    /// [`lattice_regular`]), and whether `u_j` was flipped to reach it.
    lam: [Complex64; 2],
    flip: [bool; 2],
    /// `K_s(w)`, N/m.
    ks: Complex64,
}

impl AtFrequency {
    /// Placeholder values (overwritten by [`Self::lanes`]).
    const EMPTY: AtFrequency = AtFrequency {
        flex: Flexibility {
            a: [Complex64::new(0.0, 0.0); 3],
            b: [Complex64::new(0.0, 0.0); 2],
        },
        u: [Complex64::new(0.0, 0.0); 2],
        ia: [Complex64::new(0.0, 0.0); 2],
        lam: [Complex64::new(0.0, 0.0); 2],
        flip: [false; 2],
        ks: Complex64::new(0.0, 0.0),
    };

    /// The quantities at the frequency `w` (rad/s): [`Self::lanes`] of one.
    #[inline(always)]
    pub(super) fn new(track: &DiscreteTrack, w: f64) -> Self {
        let mut out = [Self::EMPTY];
        Self::lanes(track, &[w], &mut out);
        let [at] = out;
        at
    }

    /// The quantities at every frequency of `ws` (rad/s; at most
    /// [`super::quadrature::RULE_POINTS`]) into `out`, in stages over the
    /// frequencies so that the roots, square roots and divisions of
    /// neighbouring points run side by side; the exponentials and the
    /// library's sines (beyond `SIN_COS_MAX_ARG`) stay calls, in a stage of
    /// their own. Each frequency's values are those of the formulas taken
    /// one frequency at a time, bit for bit.
    #[inline(always)]
    fn lanes(track: &DiscreteTrack, ws: &[f64], out: &mut [AtFrequency]) {
        const N: usize = super::quadrature::RULE_POINTS;
        let p = &track.p;
        let l = p.spacing_m;
        debug_assert!(ws.len() <= N && ws.len() <= out.len());
        let n = ws.len().min(N).min(out.len());
        let zero = Complex64::new(0.0, 0.0);
        let mut s = [[zero; 2]; N];
        // stage 1: the flexibility and the roots s_j = k_j^2
        for i in 0..n {
            let flex = Flexibility::new(&p.rail, ws[i]);
            let [c0, c1, c2] = flex.a;
            s[i] = match p.rail.shear {
                None => {
                    let r = csqrt(-c0 / c2);
                    [r, -r]
                }
                Some(_) => {
                    let disc = csqrt(c1 * c1 - 4.0 * c2 * c0);
                    let q = if (c1.conj() * disc).re >= 0.0 {
                        -0.5 * (c1 + disc)
                    } else {
                        -0.5 * (c1 - disc)
                    };
                    [q / c2, c0 / q]
                }
            };
            out[i].flex = flex;
        }
        // stage 2: the wavenumbers, amplitudes and branches
        let mut uu = [[zero; 2]; N];
        for i in 0..n {
            let [_, c1, c2] = out[i].flex.a;
            let [b0, b1] = out[i].flex.b;
            for j in 0..2 {
                let mut k = csqrt(s[i][j]);
                // the test of free_waves_complex, |Im k| against 1e-14 |k|
                let tiny2 = 1e-28 * k.norm_sqr();
                let small = k.im * k.im <= tiny2;
                if (k.im > 0.0 && !small) || (small && k.re < 0.0) {
                    k = -k;
                }
                let k2 = k * k;
                let b = b1 * k2 + b0;
                let da = 4.0 * c2 * k2 * k + 2.0 * c1 * k;
                // i a_j = i (-i b / da) = b / da
                out[i].ia[j] = cdiv(b, da);
                let u = k * l;
                out[i].u[j] = u;
                out[i].flip[j] = u.im > 0.0;
                uu[i][j] = if out[i].flip[j] { -u } else { u };
            }
            out[i].ks = p.support_stiffness(Complex64::new(ws[i], 0.0));
        }
        // stage 3: lambda_j = e^{-i uu} = e^{Im uu} (cos Re uu - i sin Re uu)
        for i in 0..n {
            for j in 0..2 {
                let (sn, cs) = sin_cos(uu[i][j].re);
                out[i].lam[j] = uu[i][j].im.exp() * Complex64::new(cs, -sn);
            }
        }
    }

    /// `S0'(k, w)` at `v = k L`, the regular part of the lattice sum
    /// `S0 = S0' + H0(k, w) / L` (see [`lattice_regular`]).
    #[inline(always)]
    fn lattice_regular_sum(&self, v: f64) -> Complex64 {
        let series = v.abs() < SERIES_RADIUS;
        let cv = sin_cos(v).1;
        let mut s = Complex64::new(0.0, 0.0);
        for j in 0..2 {
            let u = self.u[j];
            let d = if series && u.norm_sqr() < SERIES_RADIUS * SERIES_RADIUS {
                lattice_regular(u, v)
            } else {
                let lam = self.lam[j];
                let l2 = lam * lam;
                // (1 - lam z)(1 - lam conj z) = 1 - 2 lam cos v + lam^2, z = e^{-iv}
                let r = cdiv(-I * (ONE - l2), ONE + l2 - 2.0 * cv * lam);
                let r = if self.flip[j] { -r } else { r };
                r - cdiv(2.0 * u, v * v - u * u)
            };
            s += self.ia[j] * d;
        }
        s
    }
}

/// `(S0', K_s, H0)` at `(k, w)`: the lattice sum
/// `S0 = sum_n G0(n L, w) e^{-i k n L} = S0' + H0(k, w) / L` split into its
/// regular part and the `j = 0` term, the support stiffness and the rail
/// flexibility at `w`.
#[cfg(test)]
fn lattice_sum(track: &DiscreteTrack, k: f64, w: f64) -> (Complex64, Complex64, Flexibility) {
    let p = &track.p;
    let wc = Complex64::new(w, 0.0);
    let l = p.spacing_m;
    let waves = p.rail.free_waves_complex(wc);
    let v = k * l;
    let mut s = Complex64::new(0.0, 0.0);
    for f in &waves {
        s += I * f.amplitude * lattice_regular(f.wavenumber * l, v);
    }
    (s, p.support_stiffness(wc), Flexibility::new(&p.rail, w))
}

/// `w` (rad/s) moved out to `+-W_MIN` if it is closer to 0.
#[inline(always)]
pub(super) fn clamp_frequency(w: f64) -> f64 {
    if w.abs() < W_MIN {
        if w < 0.0 {
            -W_MIN
        } else {
            W_MIN
        }
    } else {
        w
    }
}

/// The integrand of the harmonics at `Omega` (rad/s) and `V` (m/s) over the
/// wavenumber `k` (1/m): `out[p + M]`, `p = -M..M` (m^2/N, with the
/// `1/2pi`), the tails' leading term taken out beyond `kmax`.
pub(super) struct Integrand<'a> {
    pub(super) track: &'a DiscreteTrack,
    pub(super) omega: f64,
    pub(super) v: f64,
    pub(super) m: usize,
    /// `2 pi / L`, 1/m.
    pub(super) g: f64,
    /// The outermost zone edge, 1/m.
    pub(super) kmax: f64,
    /// The frequency-only quantities at `V = 0`.
    pub(super) fixed: Option<AtFrequency>,
    pub(super) tail: &'a Tail,
}

impl Integrand<'_> {
    /// The components at `k` (1/m) with the frequency-only quantities `at`
    /// of `w = Omega + k V`.
    #[inline(always)]
    fn eval_at(&self, k: f64, at: &AtFrequency, out: &mut [Complex64]) {
        let inv2pi = 1.0 / (2.0 * PI);
        let (l, m) = (self.track.p.spacing_m, self.m);
        let s0r = at.lattice_regular_sum(k * l);
        let ks = at.ks;
        let flex = &at.flex;
        let h0 = flex.at(k);
        let num = ONE + ks * s0r;
        let den = num + ks * h0 / l;
        let rden = cdiv(Complex64::new(inv2pi, 0.0), den);
        let common = -ks * h0 / l * rden;
        // p = -M..M: the shifted wavenumbers k - p g (one branch-free,
        // vectorised loop; p = 0 then overwritten)
        flex.shifted(common, k, m as f64, self.g, out);
        out[m] = h0 * num * rden;
        // only the mapped tails reach beyond the outermost zone edges
        if k.abs() > self.kmax {
            out[m] -= inv2pi * self.tail.leading(k);
        }
    }
}

impl VecIntegrand for Integrand<'_> {
    #[inline(always)]
    fn eval(&mut self, k: f64, out: &mut [Complex64]) {
        match &self.fixed {
            Some(f) => self.eval_at(k, f, out),
            None => {
                let at = AtFrequency::new(self.track, clamp_frequency(self.omega + k * self.v));
                self.eval_at(k, &at, out)
            }
        }
    }

    /// At `V > 0` the frequency-only quantities of all the points first,
    /// side by side ([`AtFrequency::lanes`]), then each point.
    #[inline(always)]
    fn eval_batch(&mut self, ks: &[f64], out: &mut [Complex64]) {
        const N: usize = super::quadrature::RULE_POINTS;
        let n = out.len() / ks.len().max(1);
        if let Some(f) = &self.fixed {
            for (&k, o) in ks.iter().zip(out.chunks_exact_mut(n)) {
                self.eval_at(k, f, o);
            }
            return;
        }
        if ks.len() > N {
            for (&k, o) in ks.iter().zip(out.chunks_exact_mut(n)) {
                self.eval(k, o);
            }
            return;
        }
        let mut ws = [0.0; N];
        for (w, &k) in ws.iter_mut().zip(ks) {
            *w = clamp_frequency(self.omega + k * self.v);
        }
        let mut ats = [AtFrequency::EMPTY; N];
        AtFrequency::lanes(self.track, &ws[..ks.len()], &mut ats);
        for ((&k, at), o) in ks.iter().zip(&ats).zip(out.chunks_exact_mut(n)) {
            self.eval_at(k, at, o);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::discrete::harmonics::tests::presets;

    /// The fast per-frequency form of the integrand against the free-wave
    /// form it replaces ([`lattice_sum`]): the same formulas in a different
    /// order of operations; rounding, amplified near the cancelling pole
    /// term `2u / (v^2 - u^2)`.
    const FAST_VS_FREE_WAVES: f64 = 1e-10;

    #[test]
    fn fast_integrand_matches_the_free_wave_form() {
        for (name, t) in presets() {
            let l = t.p.spacing_m;
            for w in [-2500.0, -1.0, 3e-3, 40.0, 900.0, 6283.0, 20000.0, 4e5] {
                let at = AtFrequency::new(&t, w);
                for k in [
                    -230.0, -31.0, -4.9, -0.3, 0.0, 0.2, 2.0, 5.3, 17.0, 150.0, 3e4,
                ] {
                    let (s0r, ks, flex) = lattice_sum(&t, k, w);
                    let fast = at.lattice_regular_sum(k * l);
                    // compare where it matters: in the denominator 1 + K_s S0
                    let scale = 1.0 + (ks * s0r).norm();
                    assert!(
                        (ks * (fast - s0r)).norm() <= FAST_VS_FREE_WAVES * scale,
                        "{name} w = {w} k = {k}: {fast} vs {s0r}"
                    );
                    assert!((at.ks - ks).norm() <= 1e-15 * ks.norm());
                    let (a, b) = (at.flex.at(k + 1.0), flex.at(k + 1.0));
                    assert!((a - b).norm() <= 1e-14 * b.norm(), "{name}: {a} vs {b}");
                }
            }
        }
    }
}
