//! One Euler-Bernoulli beam on a viscoelastic Winkler foundation
//! (docs/verification.md §1): `EI w'''' + m w_tt + c w_t + k w = P delta(x) e^{i w t}`,
//! the verification case with closed forms.

use std::sync::Arc;

use num_complex::Complex64;

use super::residues::{RationalTrack, ResidueReceptance};
use super::{EulerBernoulliStart, MovingResponse, ShortTimeStart, Track};
use crate::error::positive;
use crate::error::{Error, ParameterError};

const I: Complex64 = Complex64::new(0.0, 1.0);

/// A single beam on a Winkler foundation.
#[derive(Debug, Clone)]
pub struct WinklerBeam {
    ei: f64,
    m: f64,
    k: f64,
    c: f64,
}

impl WinklerBeam {
    /// A beam of bending stiffness `ei` (N m^2), mass `m` (kg/m) on a
    /// foundation of stiffness `k` (N/m^2) and damping `c` (N s/m^2).
    ///
    /// # Errors
    /// [`ParameterError`] if a value is not finite and positive.
    pub fn new(ei: f64, m: f64, k: f64, c: f64) -> Result<Self, ParameterError> {
        positive("beam bending stiffness EI", ei, "N m^2")?;
        positive("beam mass m", m, "kg/m")?;
        positive("foundation stiffness k", k, "N/m^2")?;
        positive("foundation damping c", c, "N s/m^2")?;
        Ok(WinklerBeam { ei, m, k, c })
    }

    /// `(EI, m, k, c)` in N m^2, kg/m, N/m^2, N s/m^2.
    pub fn params(&self) -> (f64, f64, f64, f64) {
        (self.ei, self.m, self.k, self.c)
    }

    /// Static deflection under a point load `P` (N) at distance `x` (m),
    /// `w(x) = (P beta / 2k) e^{-beta|x|} (cos beta|x| + sin beta|x|)`.
    ///
    /// ```
    /// // docs/verification.md §1: EI = 6.4e6 N m^2, k = 1e8 N/m^2, P = 70 kN
    /// let b = wheelrail::track::WinklerBeam::new(6.4e6, 60.0, 1e8, 1.0).unwrap();
    /// assert!((b.static_deflection(70e3, 0.0) - 4.920487e-4).abs() < 1e-10);
    /// ```
    pub fn static_deflection(&self, p: f64, x: f64) -> f64 {
        let beta = (self.k / (4.0 * self.ei)).powf(0.25);
        let bx = beta * x.abs();
        p * beta / (2.0 * self.k) * (-bx).exp() * (bx.cos() + bx.sin())
    }

    /// Deflection under a constant load `P` moving at `v` on the undamped
    /// beam, `(P beta / 2k) / sqrt(1 - (v / v_cr)^2)`, m.
    pub fn moving_static_deflection_undamped(&self, p: f64, v: f64) -> f64 {
        let beta = (self.k / (4.0 * self.ei)).powf(0.25);
        let a = v / self.critical_speed();
        p * beta / (2.0 * self.k) / (1.0 - a * a).sqrt()
    }

    /// The residue evaluator of `alpha_r(Omega, V)` (with access to the roots).
    ///
    /// # Errors
    /// As [`Track::check_velocity`].
    pub fn residues(&self, v: f64) -> Result<ResidueReceptance<'_, Self>, ParameterError> {
        ResidueReceptance::new(self, v)
    }
}

impl Track for WinklerBeam {
    fn critical_speed(&self) -> f64 {
        (4.0 * self.k * self.ei / (self.m * self.m)).powf(0.25)
    }

    fn dispersion(&self, k: f64) -> Vec<f64> {
        vec![((self.ei * k.powi(4) + self.k) / self.m).sqrt()]
    }

    fn highest_cut_on_hz(&self) -> f64 {
        (self.k / self.m).sqrt() / (2.0 * std::f64::consts::PI)
    }

    /// The beam on its foundation at `k = 0`, `m l^2 + c l + k = 0`:
    /// `c / (2 m)` when underdamped, else the slower real root.
    fn free_decay_rate_per_s(&self) -> Option<f64> {
        let disc = self.c * self.c - 4.0 * self.m * self.k;
        Some(if disc <= 0.0 {
            self.c / (2.0 * self.m)
        } else {
            (self.c - disc.sqrt()) / (2.0 * self.m)
        })
    }

    fn moving_receptance(&self, v: f64) -> Result<Box<dyn MovingResponse + '_>, ParameterError> {
        Ok(Box::new(ResidueReceptance::new(self, v)?))
    }

    fn decay_rate_db_per_m(&self, w: f64) -> Result<f64, Error> {
        super::residues::decay_rate_db_per_m(self, w)
    }

    fn short_time_start(&self) -> Arc<dyn ShortTimeStart> {
        Arc::new(EulerBernoulliStart::new(self.ei, self.m, self.c))
    }
}

impl RationalTrack for WinklerBeam {
    fn upper_roots(&self) -> usize {
        2
    }

    fn flexibility(&self, k: Complex64, w: Complex64) -> Complex64 {
        1.0 / (self.ei * k * k * k * k - self.m * w * w + self.k + I * w * self.c)
    }

    fn moving_polynomials(
        &self,
        om: f64,
        v: f64,
        num: &mut Vec<Complex64>,
        den: &mut Vec<Complex64>,
    ) {
        let c = |re: f64| Complex64::new(re, 0.0);
        den.clear();
        den.extend_from_slice(&[
            Complex64::new(self.k - self.m * om * om, om * self.c),
            Complex64::new(-2.0 * self.m * om * v, self.c * v),
            c(-self.m * v * v),
            c(0.0),
            c(self.ei),
        ]);
        num.clear();
        num.push(c(1.0));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The free decay rate's closed forms: `c / (2 m)` exactly when
    /// underdamped, a root of `m l^2 + c l + k` (to rounding of its terms)
    /// when overdamped.
    #[test]
    fn free_decay_rate_is_the_slower_root_of_the_foundation_oscillator() {
        let (ei, m, k) = (6.4e6, 60.0, 1e8);
        let under = WinklerBeam::new(ei, m, k, 5e4).unwrap();
        assert_eq!(under.free_decay_rate_per_s(), Some(5e4 / (2.0 * m)));
        let c = 1e6; // above the critical 2 sqrt(k m) = 1.5e5
        let over = WinklerBeam::new(ei, m, k, c).unwrap();
        let r = over.free_decay_rate_per_s().unwrap();
        assert!((m * r * r - c * r + k).abs() <= 1e-9 * k, "{r}");
        assert!(r < c / (2.0 * m), "{r}: the slower root");
    }

    /// Companion-matrix roots against a closed-form fourth root: a few ulps
    /// of `|kappa|`, relative to the much smaller imaginary part.
    const ROOT_REL: f64 = 1e-9;

    #[test]
    fn decay_rate_is_that_of_the_propagating_closed_form_wave() {
        let (ei, m, k, c) = (6.4e6, 60.0, 1e8, 5e4);
        let b = WinklerBeam::new(ei, m, k, c).unwrap();
        // above the cut-on sqrt(k/m)/2pi = 205 Hz
        for f in [300.0, 1000.0, 4000.0] {
            let w = 2.0 * std::f64::consts::PI * f;
            // CASES.md §7: kappa^4 = (m w^2 - k - i w c) / EI, the propagating
            // wave e^{-i kappa x} with Re kappa > 0, Im kappa <= 0
            let q = Complex64::new(m * w * w - k, -w * c) / ei;
            let mut kappa = q.sqrt().sqrt();
            for _ in 0..4 {
                if kappa.re > 0.0 && kappa.im <= 0.0 {
                    break;
                }
                kappa *= Complex64::i();
            }
            let expect = super::super::residues::DB_PER_NEPER * kappa.im.abs();
            let got = b.decay_rate_db_per_m(w).unwrap();
            assert!(
                (got - expect).abs() <= ROOT_REL * kappa.norm() * expect / kappa.im.abs(),
                "{f} Hz: {got} vs {expect}"
            );
        }
    }
}
