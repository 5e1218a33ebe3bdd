//! The frictional-work wear law of docs/model.md §13 on an elliptic Hertz
//! patch: the depth a wheel passage removes from the rail centre line as a
//! function of the contact force, its slope `c_F = dw/dQ` at `Q0`, and the
//! wear filter `H_w(k)` of the patch.

use std::f64::consts::PI;

#[cfg(test)]
use crate::contact::elliptic_ke;
use crate::error::{positive, ParameterError};

/// Names of the wear-law quantities in errors (the configuration layer maps
/// them to its keys with [`ParameterError::with_parameter`]).
pub mod names {
    /// Wear coefficient `k_w`.
    pub const WEAR_COEFFICIENT: &str = "wear coefficient k_w";
    /// Friction coefficient `mu`.
    pub const FRICTION: &str = "friction coefficient mu";
    /// Longitudinal creepage `gamma`.
    pub const CREEPAGE: &str = "longitudinal creepage gamma";
    /// Kalker's creep coefficient `C_11`.
    pub const C11: &str = "Kalker creep coefficient C_11";
    /// Shear modulus of wheel and rail.
    pub const SHEAR_MODULUS: &str = "shear modulus G";
    /// Wheel rolling radius.
    pub const WHEEL_RADIUS: &str = "wheel rolling radius";
    /// Rail crown radius.
    pub const RAIL_RADIUS: &str = "rail crown radius";
    /// Young's modulus.
    pub const YOUNG: &str = "Young's modulus E";
    /// Poisson's ratio.
    pub const POISSON: &str = "Poisson's ratio nu";
    /// Static load.
    pub const STATIC_LOAD: &str = "static load Q0";
}

/// Largest accepted wear coefficient, m^3/J (a hundred times the severe
/// regime of rail steel; a larger value is a unit mistake).
pub const MAX_WEAR_COEFFICIENT_M3_PER_J: f64 = 1e-9;
/// Largest accepted friction coefficient (dry steel on steel is below 0.6).
pub const MAX_FRICTION: f64 = 1.0;
/// Largest accepted creepage (a wheel sliding at 20 % of its speed).
pub const MAX_CREEPAGE: f64 = 0.2;

/// `x` finite and in `[min, max]`.
fn in_range(
    name: &str,
    x: f64,
    unit: &'static str,
    min: f64,
    max: f64,
) -> Result<f64, ParameterError> {
    if !x.is_finite() {
        return Err(ParameterError::NotFinite {
            parameter: name.into(),
            value: x,
            unit,
        });
    }
    if x < min || x > max {
        return Err(ParameterError::OutOfRange {
            parameter: name.into(),
            value: x,
            unit,
            min,
            max,
        });
    }
    Ok(x)
}

/// The elliptic Hertz contact patch: semi-axes `a` along and `b` across the
/// rail at the static load `Q0`; both grow as `(Q / Q0)^(1/3)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzPatch {
    /// Semi-axis along the rail at `Q0`, m.
    a0: f64,
    /// Semi-axis across the rail at `Q0`, m.
    b0: f64,
    /// Static load, N.
    q0: f64,
}

impl HertzPatch {
    /// The patch of a wheel of rolling radius `r_wheel` (m, the curvature
    /// along the rail) on a rail crown of transverse radius `r_rail` (m),
    /// both of Young's modulus `young` (Pa) and Poisson's ratio `nu`, at the
    /// load `q0` (N): elliptic Hertz theory with the curvature sums
    /// `A = 1/(2 R_wheel)` (along), `B = 1/(2 R_rail)` (across),
    /// `E* = E / (2 (1 - nu^2))`; the eccentricity `e` solves
    /// `B/A = [E(e)/(1 - e^2) - K(e)] / [K(e) - E(e)]` (the major axis lies
    /// in the direction of the smaller curvature sum), the semi-major axis
    /// `c^3 = 3 Q (K - E) / (2 pi E* A_min e^2)` and the semi-minor axis
    /// `c sqrt(1 - e^2)` (Johnson, Contact Mechanics, 1985, §4.2): the
    /// solve of [`crate::contact::hertz_ellipse`], shared with the Hertz
    /// constant and the contact filter.
    ///
    /// ```
    /// let p = wheelrail::wear::HertzPatch::from_geometry(0.46, 0.30, 210e9, 0.3, 70e3).unwrap();
    /// // the wheel radius is the larger one: the patch is longer along the rail
    /// assert!(p.along_m() > p.across_m());
    /// assert!((p.along_m() - 6.36e-3).abs() < 0.05e-3, "{}", p.along_m());
    /// ```
    ///
    /// # Errors
    /// [`ParameterError`] for a value not finite and positive or a Poisson
    /// ratio outside `(0, 0.5)`; [`crate::NumericalError`] if the eccentricity
    /// equation cannot be solved.
    pub fn from_geometry(
        r_wheel: f64,
        r_rail: f64,
        young: f64,
        nu: f64,
        q0: f64,
    ) -> Result<Self, crate::Error> {
        positive(names::WHEEL_RADIUS, r_wheel, "m")?;
        positive(names::RAIL_RADIUS, r_rail, "m")?;
        positive(names::YOUNG, young, "Pa")?;
        in_range(names::POISSON, nu, "", 1e-6, 0.4999)?;
        positive(names::STATIC_LOAD, q0, "N")?;
        let h = crate::contact::hertz_ellipse(r_wheel, r_rail, young, nu, q0)?;
        let (a0, b0) = (h.along_m, h.across_m);
        Ok(HertzPatch { a0, b0, q0 })
    }

    /// A patch of given semi-axes `a` (along) and `b` (across), m, at `q0` N.
    ///
    /// # Errors
    /// [`ParameterError`] if one is not finite and positive.
    pub fn from_semi_axes(a: f64, b: f64, q0: f64) -> Result<Self, ParameterError> {
        positive("patch semi-axis a (along the rail)", a, "m")?;
        positive("patch semi-axis b (across the rail)", b, "m")?;
        positive(names::STATIC_LOAD, q0, "N")?;
        Ok(HertzPatch { a0: a, b0: b, q0 })
    }

    /// Semi-axis along the rail at `Q0`, m.
    pub fn along_m(&self) -> f64 {
        self.a0
    }

    /// Semi-axis across the rail at `Q0`, m.
    pub fn across_m(&self) -> f64 {
        self.b0
    }

    /// Static load, N.
    pub fn static_load_n(&self) -> f64 {
        self.q0
    }

    /// Semi-axes `(a, b)` at the load `q` (N, >= 0), m: `(Q/Q0)^(1/3)` times
    /// those at `Q0`.
    pub fn semi_axes(&self, q: f64) -> (f64, f64) {
        let s = (q.max(0.0) / self.q0).cbrt();
        (self.a0 * s, self.b0 * s)
    }
}

/// How the tangential force depends on the creepage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SlipLaw {
    /// Full slip: the tangential force is `mu Q` at any creepage > 0.
    FullSlip,
    /// Partial slip after Vermeulen & Johnson (J. Appl. Mech. 31 (1964)
    /// 338-340), the cubic law for an elliptic patch:
    /// `T = mu Q [1 - (1 - gamma / gamma_s)^3]` for `gamma < gamma_s`, else
    /// `mu Q`, with the saturation creepage `gamma_s = 3 mu Q / (G a b C_11)`
    /// fixed by Kalker's linear theory (initial slope `G a b C_11`).
    VermeulenJohnson {
        /// Kalker's creep coefficient `C_11` (dimensionless).
        c11: f64,
        /// Shear modulus of wheel and rail `G`, Pa.
        shear_modulus_pa: f64,
    },
}

/// The wear-law parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WearParams {
    /// Wear coefficient `k_w`, m^3/J (0: no wear).
    pub wear_coefficient_m3_per_j: f64,
    /// Friction coefficient `mu`.
    pub friction_coefficient: f64,
    /// Steady longitudinal creepage `gamma` (0: no wear).
    pub creepage: f64,
    /// The slip law.
    pub slip_law: SlipLaw,
}

/// The frictional-work wear law on a Hertz patch (docs/model.md §13): per
/// wheel passage the rail centre line loses the depth
/// `w(Q) = k_w T(Q) gamma 3 / (4 b(Q))`, m: the frictional energy per unit
/// area at the centre line, the tangential traction times the slip
/// integrated while the patch passes. In full slip (`T = mu Q`) the
/// traction is `mu p(x, 0)` and the slip per rolled distance `gamma`, and
/// `integral mu p(x, 0) gamma dx = mu gamma 3 Q / (4 b)`. In partial slip the
/// energy is `T gamma` per rolled distance (the power balance of steady
/// rolling) and the stated simplification spreads it across the patch as
/// in full slip (the `T gamma / A` wear number of Pearce & Sherratt, Wear
/// 144 (1991) 343-351).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WearLaw {
    p: WearParams,
    patch: HertzPatch,
}

/// Relative step of the central difference for `c_F` (truncation error
/// about `1e-8` relative, rounding about `1e-12`).
const SLOPE_STEP: f64 = 1e-4;

impl WearLaw {
    /// Builds the law on a patch.
    ///
    /// # Errors
    /// [`ParameterError`] naming the parameter ([`names`]) for `k_w` outside
    /// `[0, MAX_WEAR_COEFFICIENT_M3_PER_J]`, `mu` outside
    /// `(0, MAX_FRICTION]`, `gamma` outside `[0, MAX_CREEPAGE]`, `C_11` or
    /// `G` not finite and positive.
    pub fn new(p: WearParams, patch: HertzPatch) -> Result<Self, ParameterError> {
        in_range(
            names::WEAR_COEFFICIENT,
            p.wear_coefficient_m3_per_j,
            "m^3/J",
            0.0,
            MAX_WEAR_COEFFICIENT_M3_PER_J,
        )?;
        positive(names::FRICTION, p.friction_coefficient, "")?;
        in_range(
            names::FRICTION,
            p.friction_coefficient,
            "",
            0.0,
            MAX_FRICTION,
        )?;
        in_range(names::CREEPAGE, p.creepage, "", 0.0, MAX_CREEPAGE)?;
        if let SlipLaw::VermeulenJohnson {
            c11,
            shear_modulus_pa,
        } = p.slip_law
        {
            positive(names::C11, c11, "")?;
            positive(names::SHEAR_MODULUS, shear_modulus_pa, "Pa")?;
        }
        Ok(WearLaw { p, patch })
    }

    /// The parameters.
    pub fn params(&self) -> &WearParams {
        &self.p
    }

    /// The patch.
    pub fn patch(&self) -> &HertzPatch {
        &self.patch
    }

    /// Saturation creepage `gamma_s = 3 mu Q / (G a b C_11)` at the load `q`
    /// (N); infinite-free: `0` in full slip (every creepage saturates).
    pub fn saturation_creepage(&self, q: f64) -> f64 {
        match self.p.slip_law {
            SlipLaw::FullSlip => 0.0,
            SlipLaw::VermeulenJohnson {
                c11,
                shear_modulus_pa,
            } => {
                let (a, b) = self.patch.semi_axes(q);
                if a * b > 0.0 {
                    3.0 * self.p.friction_coefficient * q / (shear_modulus_pa * a * b * c11)
                } else {
                    0.0
                }
            }
        }
    }

    /// Tangential (creep) force `T(Q)`, N, at the load `q` (N).
    pub fn creep_force(&self, q: f64) -> f64 {
        let q = q.max(0.0);
        let mu_q = self.p.friction_coefficient * q;
        let g = self.p.creepage;
        if g == 0.0 {
            return 0.0;
        }
        let gs = self.saturation_creepage(q);
        if g >= gs {
            mu_q
        } else {
            let u = 1.0 - g / gs;
            mu_q * (1.0 - u * u * u)
        }
    }

    /// Depth removed at the centre line by one passage under the constant
    /// load `q` (N), m: `k_w T(Q) gamma 3 / (4 b(Q))` (0 for `q <= 0`).
    ///
    /// ```
    /// use wheelrail::wear::{HertzPatch, SlipLaw, WearLaw, WearParams};
    /// let patch = HertzPatch::from_semi_axes(7e-3, 5e-3, 70e3).unwrap();
    /// let p = WearParams { wear_coefficient_m3_per_j: 1e-13, friction_coefficient: 0.3,
    ///                      creepage: 0.01, slip_law: SlipLaw::FullSlip };
    /// let law = WearLaw::new(p, patch).unwrap();
    /// // 1e-13 * 0.3 * 0.01 * 3 * 70e3 / (4 * 5e-3) = 3.15e-9 m
    /// assert!((law.depth(70e3) / 3.15e-9 - 1.0).abs() < 1e-12);
    /// ```
    pub fn depth(&self, q: f64) -> f64 {
        if q <= 0.0 {
            return 0.0;
        }
        let (_, b) = self.patch.semi_axes(q);
        self.p.wear_coefficient_m3_per_j * self.creep_force(q) * self.p.creepage * 3.0 / (4.0 * b)
    }

    /// Depth per passage at the static load, m.
    pub fn static_depth(&self) -> f64 {
        self.depth(self.patch.q0)
    }

    /// The linearised wear law `c_F = dw/dQ` at `Q0`, m/N (central
    /// difference of [`Self::depth`], relative step 1e-4). In full slip
    /// `w ~ Q^(2/3)` and `c_F = (2/3) w(Q0) / Q0`.
    pub fn depth_slope(&self) -> f64 {
        let q0 = self.patch.q0;
        let h = SLOPE_STEP * q0;
        (self.depth(q0 + h) - self.depth(q0 - h)) / (2.0 * h)
    }

    /// `dw/dQ` at the load `q` (N, > 0), m/N: the central difference of
    /// [`Self::depth`] with the relative step of [`Self::depth_slope`] (at
    /// `q = Q0` the same value).
    pub fn depth_slope_at(&self, q: f64) -> f64 {
        let h = SLOPE_STEP * q;
        (self.depth(q + h) - self.depth(q - h)) / (2.0 * h)
    }

    /// The linearised wear law at the load `q` (N, > 0) and the wavenumber
    /// `k` (rad/m), m/N: the wear harmonic per force harmonic of a contact
    /// whose load is `q`,
    ///
    /// `K(k, q) = w'(q) H(k a(q)) - 2 w(q) J_2(k a(q)) / (3 q)`,
    ///
    /// `H(x) = 2 J_1(x) / x` the transform of the patch shape, `a(q)` the
    /// patch length at `q`; the second term is the patch length moving with
    /// the force (`a' = a / (3 q)`, `d H(k a) / da = k H'(k a)`,
    /// `x H'(x) = -2 J_2(x)`). At `Q0` it is `c_F H_w(k)`
    /// ([`Self::depth_slope`] times [`Self::wear_filter`], to rounding). On
    /// a discretely supported track `q` is the parametric force at a point
    /// of the bay (docs/model.md §13, the growth rate with sidebands).
    pub fn linear_response(&self, k: f64, q: f64) -> f64 {
        if !(q > 0.0) {
            return 0.0;
        }
        let (a, _) = self.patch.semi_axes(q);
        let x = k * a;
        self.depth_slope_at(q) * semi_ellipse_transform(x)
            - 2.0 * self.depth(q) * bessel_j(2, x) / (3.0 * q)
    }

    /// The wear filter of the patch `H_w(k)`, `k` the wavenumber (rad/m),
    /// defined by `dw(k) = c_F H_w(k) dQ(k)` for a small harmonic force.
    /// A point of the rail receives the frictional energy of every patch
    /// that covers it, with the centre-line pressure shape
    /// `(2 / (pi a)) sqrt(1 - s^2 / a^2)`, whose transform is
    /// `H(k a) = 2 J_1(k a) / (k a)`; the patch length `a ~ Q^(1/3)` moves
    /// with the force too, which adds `beta k a H'(k a)` with
    /// `beta = w(Q0) / (3 Q0 c_F)`:
    ///
    /// `H_w(k) = H(k a) + beta k a H'(k a)`,  `H'(x) = -2 J_2(x) / x`.
    ///
    /// In full slip `beta = 1/2` and `H_w(k) = J_0(k a)` (first zero at
    /// `k a = 2.405`, i.e. `lambda = 2.61 a`); `a` is the semi-axis along the
    /// rail at `Q0`. `H_w(0) = 1`. With no wear (`c_F = 0`) it is `H(k a)`.
    ///
    /// ```
    /// let p = wheelrail::wear::HertzPatch::from_semi_axes(7e-3, 5e-3, 70e3).unwrap();
    /// let law = wheelrail::wear::WearLaw::new(wheelrail::wear::WearParams {
    ///     wear_coefficient_m3_per_j: 1e-13, friction_coefficient: 0.3, creepage: 0.01,
    ///     slip_law: wheelrail::wear::SlipLaw::FullSlip }, p).unwrap();
    /// assert!((law.wear_filter(0.0) - 1.0).abs() < 1e-12);
    /// // full slip: J_0(k a), first zero at k a = 2.404826
    /// assert!(law.wear_filter(2.404826 / 7e-3).abs() < 1e-6);
    /// ```
    pub fn wear_filter(&self, k: f64) -> f64 {
        let x = k * self.patch.a0;
        let c_f = self.depth_slope();
        if c_f == 0.0 {
            return semi_ellipse_transform(x);
        }
        let beta = self.static_depth() / (3.0 * self.patch.q0 * c_f);
        // x H'(x) = -2 J_2(x)
        semi_ellipse_transform(x) - 2.0 * beta * bessel_j(2, x)
    }

    /// The non-linear wear of one passage along a rail sampled every `h` m
    /// (the contact at `x_j = j h` carried the force `q[j]`): the depth
    /// `w(Q_j)` of each sample spread over its patch `|x - x_j| < a(Q_j)`
    /// with the centre-line pressure shape, each cell `[x_i - h/2, x_i + h/2]`
    /// receiving the exact integral of the shape over it (the weights of a
    /// sample sum to one: the wear is conserved). `periodic`: the section
    /// wraps around (its length is `q.len() h`); otherwise wear beyond the
    /// ends is dropped. Returns the depth at every sample, m.
    pub fn wear_profile(&self, q: &[f64], h: f64, periodic: bool) -> Vec<f64> {
        let n = q.len();
        let mut w = vec![0.0; n];
        if n == 0 || !(h > 0.0) {
            return w;
        }
        for (j, &qj) in q.iter().enumerate() {
            let d = self.depth(qj);
            if d == 0.0 {
                continue;
            }
            let (a, _) = self.patch.semi_axes(qj);
            let reach = (a / h + 0.5).ceil() as i64;
            for s in -reach..=reach {
                let lo = ((s as f64 - 0.5) * h / a).clamp(-1.0, 1.0);
                let hi = ((s as f64 + 0.5) * h / a).clamp(-1.0, 1.0);
                let weight = semi_ellipse_cdf(hi) - semi_ellipse_cdf(lo);
                if weight == 0.0 {
                    continue;
                }
                let i = j as i64 + s;
                let i = if periodic {
                    i.rem_euclid(n as i64)
                } else if i < 0 || i >= n as i64 {
                    continue;
                } else {
                    i
                };
                w[i as usize] += d * weight;
            }
        }
        w
    }
}

/// `2 J_1(x) / x` (1 at `x = 0`).
pub fn semi_ellipse_transform(x: f64) -> f64 {
    if x.abs() < 1e-8 {
        return 1.0 - x * x / 8.0;
    }
    2.0 * bessel_j1(x) / x
}

/// The cumulative integral of the normalised semi-ellipse
/// `(2 / pi) sqrt(1 - u^2)` from `-1` to `u` (`u` in `[-1, 1]`).
fn semi_ellipse_cdf(u: f64) -> f64 {
    0.5 + (u * (1.0 - u * u).max(0.0).sqrt() + u.asin()) / PI
}

/// Bessel function `J_1(x)` (see [`bessel_j`]).
pub fn bessel_j1(x: f64) -> f64 {
    bessel_j(1, x)
}

/// Bessel function `J_n(x)` of integer order: the `libm` crate's `j0`,
/// `j1` and `jn` (FreeBSD msun's rational approximations and recurrences;
/// the tests check them against Bessel's integral by the trapezoidal rule
/// and tabulated values). Bessel's integral itself, which this replaced,
/// was a tenth of the growth map on slab-discrete.
pub fn bessel_j(order: u32, x: f64) -> f64 {
    match order {
        0 => libm::j0(x),
        1 => libm::j1(x),
        n => libm::jn(n.min(i32::MAX as u32) as i32, x),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `libm`'s Bessel functions and the trapezoidal Bessel integral are
    /// both exact to a few rounding errors of `|J_n| <= 1`.
    const BESSEL_TOL: f64 = 1e-14;
    /// The semi-axes of elliptic Hertz theory reproduce the Hertz constant
    /// of `contact::hertz_constant` to the eccentricity solve's accuracy.
    const HERTZ_TOL: f64 = 1e-9;
    /// Central difference of `Q^(2/3)` with step 1e-4: error ~ 1e-9.
    const SLOPE_TOL: f64 = 1e-7;

    fn law(slip: SlipLaw, creepage: f64) -> WearLaw {
        let patch = HertzPatch::from_geometry(0.46, 0.30, 210e9, 0.3, 70e3).unwrap();
        WearLaw::new(
            WearParams {
                wear_coefficient_m3_per_j: 6.8e-13,
                friction_coefficient: 0.3,
                creepage,
                slip_law: slip,
            },
            patch,
        )
        .unwrap()
    }

    fn vj() -> SlipLaw {
        SlipLaw::VermeulenJohnson {
            c11: 4.3,
            shear_modulus_pa: 210e9 / 2.6,
        }
    }

    /// `J_n(x)` from Bessel's integral `(1/pi) int_0^pi cos(n t - x sin t)
    /// dt` by the trapezoidal rule over the full period (exponentially
    /// convergent for this periodic analytic integrand: `n > |x| + 40`
    /// points reach rounding): the independent check of [`bessel_j`].
    fn bessel_trapezoid(order: u32, x: f64) -> f64 {
        let n = (2.0 * x.abs()).clamp(64.0, 1e6) as usize + 40;
        let h = 2.0 * PI / n as f64;
        let m = f64::from(order);
        let s: f64 = (0..n)
            .map(|i| {
                let t = h * i as f64;
                (m * t - x * t.sin()).cos()
            })
            .sum();
        s / n as f64
    }

    #[test]
    fn bessel_matches_bessels_integral() {
        // x up to 4 covers the wear filters' k a (k <= 2 pi / 10 mm,
        // a <= 6.4 mm); beyond, up to 40
        for order in 0..=3 {
            for i in 0..=400 {
                let x = -40.0 + 0.2 * i as f64;
                let (a, b) = (bessel_j(order, x), bessel_trapezoid(order, x));
                assert!((a - b).abs() < BESSEL_TOL, "J_{order}({x}): {a} vs {b}");
            }
        }
    }

    #[test]
    fn bessel_values() {
        // Abramowitz & Stegun table 9.1
        assert!((bessel_j1(1.0) - 0.440_050_585_744_933_5).abs() < BESSEL_TOL);
        assert!((bessel_j1(5.0) - -0.327_579_137_591_465_2).abs() < BESSEL_TOL);
        assert!((bessel_j1(-2.0) + 0.576_724_807_756_873_4).abs() < BESSEL_TOL);
        assert!((bessel_j(0, 2.0) - 0.223_890_779_141_235_7).abs() < BESSEL_TOL);
        assert!((bessel_j(2, 3.0) - 0.486_091_260_585_891_1).abs() < BESSEL_TOL);
    }

    #[test]
    fn patch_matches_the_hertz_constant() {
        // delta = 3 Q K / (2 pi a_major E*) and C_H = Q / delta^1.5
        let q = 70e3;
        let p = HertzPatch::from_geometry(0.46, 0.30, 210e9, 0.3, q).unwrap();
        let (a, b) = (p.along_m(), p.across_m());
        let m = 1.0 - (b / a).powi(2);
        let (k, _) = elliptic_ke(m.sqrt());
        let e_star = 210e9 / (2.0 * (1.0 - 0.09));
        let delta = 3.0 * q * k / (2.0 * PI * a * e_star);
        let c_h = q / delta.powf(1.5);
        let expect = crate::contact::hertz_constant(0.46, 0.30, 210e9, 0.3).unwrap();
        assert!((c_h / expect - 1.0).abs() < HERTZ_TOL, "{c_h} vs {expect}");
        // b ~ Q^(1/3)
        let (_, b8) = p.semi_axes(8.0 * q);
        assert!((b8 / (2.0 * b) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn full_slip_slope_is_two_thirds() {
        let l = law(SlipLaw::FullSlip, 0.01);
        let expect = 2.0 / 3.0 * l.static_depth() / 70e3;
        assert!((l.depth_slope() / expect - 1.0).abs() < SLOPE_TOL);
    }

    #[test]
    fn partial_slip_is_below_full_slip_and_saturates() {
        let f = law(SlipLaw::FullSlip, 0.001);
        let p = law(vj(), 0.001);
        let gs = p.saturation_creepage(70e3);
        assert!(gs > 0.001 && gs < 0.05, "{gs}");
        assert!(p.static_depth() < f.static_depth());
        assert!(p.static_depth() > 0.0);
        let sat = law(vj(), 1.5 * gs);
        let full = law(SlipLaw::FullSlip, 1.5 * gs);
        assert_eq!(sat.static_depth(), full.static_depth());
        // a smaller load saturates at a smaller creepage: in partial slip
        // T/(mu Q) falls with Q, so the slope is below the full-slip 2/3 w/Q
        assert!(p.depth_slope() < 2.0 / 3.0 * p.static_depth() / 70e3);
    }

    #[test]
    fn no_creepage_or_coefficient_no_wear() {
        assert_eq!(law(SlipLaw::FullSlip, 0.0).static_depth(), 0.0);
        assert_eq!(law(vj(), 0.0).depth_slope(), 0.0);
        let patch = HertzPatch::from_semi_axes(7e-3, 5e-3, 70e3).unwrap();
        let z = WearLaw::new(
            WearParams {
                wear_coefficient_m3_per_j: 0.0,
                friction_coefficient: 0.3,
                creepage: 0.01,
                slip_law: SlipLaw::FullSlip,
            },
            patch,
        )
        .unwrap();
        assert_eq!(z.depth_slope(), 0.0);
    }

    #[test]
    fn bad_parameters_name_themselves() {
        let patch = HertzPatch::from_semi_axes(7e-3, 5e-3, 70e3).unwrap();
        let mk = |k, mu, g| {
            WearLaw::new(
                WearParams {
                    wear_coefficient_m3_per_j: k,
                    friction_coefficient: mu,
                    creepage: g,
                    slip_law: SlipLaw::FullSlip,
                },
                patch,
            )
        };
        let e = mk(-1e-13, 0.3, 0.01).unwrap_err();
        assert_eq!(e.parameter(), names::WEAR_COEFFICIENT);
        assert!(
            e.to_string().contains("1e-9") || e.to_string().contains("1e-09"),
            "{e}"
        );
        assert_eq!(
            mk(1e-13, 0.0, 0.01).unwrap_err().parameter(),
            names::FRICTION
        );
        assert_eq!(
            mk(1e-13, 0.3, 0.5).unwrap_err().parameter(),
            names::CREEPAGE
        );
        assert_eq!(
            mk(1e-13, 0.3, f64::NAN).unwrap_err().parameter(),
            names::CREEPAGE
        );
    }

    /// `linear_response` at `Q0` against `c_F H_w`: the two are the same
    /// formula in another order (rounding, 1e-15 relative, times the
    /// cancellation near a zero of `H_w`).
    const RESPONSE_TOL: f64 = 1e-12;

    #[test]
    fn linear_response_at_q0_is_the_slope_times_the_filter() {
        for slip in [SlipLaw::FullSlip, vj()] {
            let l = law(slip, 0.002);
            for lambda in [0.02, 0.035, 0.08, 0.3] {
                let k = 2.0 * PI / lambda;
                let a = l.linear_response(k, 70e3);
                let b = l.depth_slope() * l.wear_filter(k);
                assert!(
                    (a - b).abs() <= RESPONSE_TOL * l.depth_slope(),
                    "{lambda}: {a} vs {b}"
                );
            }
            // at a larger load the patch is longer: in full slip the
            // response is c_F(q) J_0(k a(q)) with c_F ~ q^(-1/3)
            let q = 1.3 * 70e3;
            let k = 2.0 * PI / 0.035;
            if slip == SlipLaw::FullSlip {
                let (a, _) = l.patch().semi_axes(q);
                let expect = l.depth_slope() * (q / 70e3).powf(-1.0 / 3.0) * bessel_j(0, k * a);
                assert!(
                    (l.linear_response(k, q) / expect - 1.0).abs() < SLOPE_TOL,
                    "{} vs {expect}",
                    l.linear_response(k, q)
                );
            }
        }
        assert_eq!(
            law(SlipLaw::FullSlip, 0.0).linear_response(100.0, 70e3),
            0.0
        );
    }

    #[test]
    fn wear_profile_conserves_and_filters() {
        let l = law(SlipLaw::FullSlip, 0.01);
        let n = 4000;
        let h = 0.1e-3;
        // uniform load: uniform wear equal to the static depth
        let w = l.wear_profile(&vec![70e3; n], h, true);
        for x in &w {
            assert!((x / l.static_depth() - 1.0).abs() < 1e-12);
        }
        // a small harmonic force: the harmonic of the wear is c_F H_w dQ
        let lambda = n as f64 * h / 16.0;
        let k = 2.0 * PI / lambda;
        let dq = 10.0;
        let q: Vec<f64> = (0..n)
            .map(|i| 70e3 + dq * (k * i as f64 * h).cos())
            .collect();
        let w = l.wear_profile(&q, h, true);
        let c: f64 = w
            .iter()
            .enumerate()
            .map(|(i, x)| x * (k * i as f64 * h).cos())
            .sum::<f64>()
            * 2.0
            / n as f64;
        let expect = l.depth_slope() * l.wear_filter(k) * dq;
        // full slip: the filter is J_0(k a)
        let j0 = bessel_j(0, k * l.patch().along_m());
        assert!((l.wear_filter(k) / j0 - 1.0).abs() < SLOPE_TOL);
        // cell assignment error (k h)^2 / 24 and the O(dQ) non-linearity
        assert!((c / expect - 1.0).abs() < 2e-3, "{c} vs {expect}");
    }
}
