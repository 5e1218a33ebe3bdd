//! The wheel/rail contact: a non-linear Hertz spring with loss of contact
//! (docs/model.md §4),
//!
//! `Q = C_H delta^(3/2)` for `delta > 0`, `Q = 0` otherwise,
//!
//! with `C_H` given or computed from the wheel rolling radius and the rail
//! crown radius by elliptic Hertz theory (docs/verification.md §4).

use crate::error::{NumericalError, ParameterError};

/// Complete elliptic integrals of the first and second kind, `K(k)` and
/// `E(k)` of modulus `k` (`0 <= k < 1`), by the arithmetic-geometric mean
/// (quadratic convergence, machine precision).
///
/// ```
/// let (k, e) = wheelrail::contact::elliptic_ke(0.0);
/// assert_eq!((k, e), (std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2));
/// ```
pub fn elliptic_ke(k: f64) -> (f64, f64) {
    let (kk, s) = elliptic_k_and_sum(k);
    (kk, kk * (1.0 - s))
}

/// `K(k)` and `S = 1 - E/K = sum_n 2^(n-1) c_n^2` from the AGM, so that
/// `K - E = K S` is free of cancellation for small `k` (`S ~ k^2 / 2`).
fn elliptic_k_and_sum(k: f64) -> (f64, f64) {
    let mut a = 1.0;
    let mut b = (1.0 - k * k).sqrt();
    let mut c = k;
    let mut sum = 0.5 * c * c;
    let mut pow = 0.5;
    for _ in 0..64 {
        let an = 0.5 * (a + b);
        let bn = (a * b).sqrt();
        // c_{n+1} = (a_n - b_n) / 2 = c_n^2 / (4 a_{n+1}), free of cancellation
        c = c * c / (4.0 * an);
        pow *= 2.0;
        sum += pow * c * c;
        a = an;
        b = bn;
        if c.abs() < 1e-17 * a {
            break;
        }
    }
    (std::f64::consts::PI / (2.0 * a), sum)
}

/// The elliptic Hertz contact of a wheel of rolling radius `r_wheel` (m,
/// flat transversally: conical tread) on a rail of crown radius `r_rail`
/// (m, straight longitudinally) at one normal load ([`hertz_ellipse`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzEllipse {
    /// Semi-axis along the rail, m.
    pub along_m: f64,
    /// Semi-axis across the rail, m.
    pub across_m: f64,
    /// Approach (compression) `delta` of the bodies, m.
    pub approach_m: f64,
    /// The Hertz constant `C_H = Q / delta^(3/2)`, N/m^1.5 (independent of
    /// the load; the sphere value `(4/3) E* sqrt(R)` for a circle).
    pub hertz_constant_n_per_m1_5: f64,
}

/// Elliptic Hertz theory (Johnson, Contact Mechanics, 1985, §4.2) for a
/// wheel of rolling radius `r_wheel` (m) on a rail crown of radius
/// `r_rail` (m), both of Young's modulus `young` (Pa) and Poisson's ratio
/// `nu`, at the normal load `load` (N): curvature sums `A = 1/(2 R_wheel)`
/// (along the rail), `B = 1/(2 R_rail)` (across),
/// `E* = E / (2 (1 - nu^2))`; the eccentricity `e` of the contact ellipse
/// solves `B/A = [E(e)/(1 - e^2) - K(e)] / [K(e) - E(e)]` (with `B >= A`,
/// else the roles swap; solved in `m = e^2` in the form
/// `(m - S) / ((1 - m) S)`, `S = 1 - E/K`, free of cancellation as
/// `m -> 0`); the semi-major axis (in the direction of the smaller
/// curvature sum) `c^3 = 3 Q (K - E) / (2 pi E* A_min e^2)`, the semi-minor
/// `c sqrt(1 - e^2)`, the approach `delta = 3 Q K / (2 pi c E*)` and
/// `C_H = Q / delta^(3/2)`. For `A = B` (within 1e-12) the circle:
/// `c = (3 Q R / (4 E*))^(1/3)`, `delta = c^2 / R`, `C_H = (4/3) E* sqrt(R)`.
/// The one solve of the crate: the Hertz constant ([`hertz_constant`]),
/// the wear law's patch and the contact filter's semi-axis use it.
///
/// ```
/// // the paper's wheel 0.46 m on a 0.30 m crown at 70 kN: longer along the rail
/// let h = wheelrail::contact::hertz_ellipse(0.46, 0.30, 210e9, 0.3, 70e3).unwrap();
/// assert!((h.along_m - 6.36e-3).abs() < 0.05e-3 && h.across_m < h.along_m);
/// ```
///
/// # Errors
/// [`NumericalError`] if the eccentricity equation cannot be solved (only
/// for curvature ratios beyond 1e12).
pub fn hertz_ellipse(
    r_wheel: f64,
    r_rail: f64,
    young: f64,
    nu: f64,
    load: f64,
) -> Result<HertzEllipse, NumericalError> {
    let e_star = young / (2.0 * (1.0 - nu * nu));
    let (along, across) = (1.0 / (2.0 * r_wheel), 1.0 / (2.0 * r_rail));
    let (a, b) = (along.min(across), along.max(across));
    let ratio = b / a;
    if (ratio - 1.0).abs() < 1e-12 {
        // circular contact: Q = (4/3) E* sqrt(R) delta^(3/2), c = sqrt(R delta)
        let r = 1.0 / (2.0 * a);
        let c = (3.0 * load * r / (4.0 * e_star)).cbrt();
        return Ok(HertzEllipse {
            along_m: c,
            across_m: c,
            approach_m: c * c / r,
            hertz_constant_n_per_m1_5: 4.0 / 3.0 * e_star * r.sqrt(),
        });
    }
    // solve in m = e^2 on (0, 1); the right side rises from 1 to infinity
    // [E/(1-m) - K] / [K - E] = (m - S) / ((1 - m) S) with E = K (1 - S):
    // no cancellation as m -> 0 (the ratio -> 1 + 3m/4)
    let f = |m: f64| {
        let (_, s) = elliptic_k_and_sum(m.sqrt());
        (m - s) / ((1.0 - m) * s) - ratio
    };
    // bracket: f(m) < 0 near 0, > 0 near 1
    let mut hi = 0.5;
    let mut tries = 0;
    while f(hi) < 0.0 {
        hi = 1.0 - 0.5 * (1.0 - hi);
        tries += 1;
        if tries > 60 {
            return Err(NumericalError::NoConvergence {
                what: "Hertz contact-ellipse eccentricity",
                detail: format!("curvature ratio {ratio:e} too large"),
            });
        }
    }
    let m = crate::math::numerics::brent_root(
        f,
        1e-300,
        hi,
        1e-17,
        "Hertz contact-ellipse eccentricity",
    )?;
    let (k, s) = elliptic_k_and_sum(m.sqrt());
    // K - E = K S
    let q = load;
    let semi = (3.0 * q * k * s / (2.0 * std::f64::consts::PI * e_star * a * m)).cbrt();
    let delta = 3.0 * q * k / (2.0 * std::f64::consts::PI * semi * e_star);
    let minor = semi * (1.0 - m).sqrt();
    let (along_m, across_m) = if along <= across {
        (semi, minor)
    } else {
        (minor, semi)
    };
    Ok(HertzEllipse {
        along_m,
        across_m,
        approach_m: delta,
        hertz_constant_n_per_m1_5: q / delta.powf(1.5),
    })
}

/// Hertz constant `C_H`, N/m^1.5, of a wheel of rolling radius `r_wheel`
/// (m) on a rail of crown radius `r_rail` (m), both of Young's modulus
/// `young` (Pa) and Poisson's ratio `nu`: [`hertz_ellipse`] at 1 N
/// (`C_H` is independent of the load). For `A = B` it is the sphere value
/// `(4/3) E* sqrt(R)`.
///
/// ```
/// // docs/verification.md §4: 0.46 m wheel on a 0.30 m rail crown, steel
/// let c = wheelrail::contact::hertz_constant(0.46, 0.30, 210e9, 0.3).unwrap();
/// assert!((c / 9.4125e10 - 1.0).abs() < 1e-5);
/// ```
///
/// # Errors
/// As [`hertz_ellipse`].
pub fn hertz_constant(
    r_wheel: f64,
    r_rail: f64,
    young: f64,
    nu: f64,
) -> Result<f64, NumericalError> {
    hertz_ellipse(r_wheel, r_rail, young, nu, 1.0).map(|h| h.hertz_constant_n_per_m1_5)
}

/// Name of the Hertz constant in errors of the physics layer.
pub const HERTZ_CONSTANT: &str = "Hertz constant C_H";
/// Name of the static load in errors of the physics layer.
pub const STATIC_LOAD: &str = "static load Q0";

/// The Hertz spring at a static load: the plan object of the contact law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Hertz constant `C_H`, N/m^1.5.
    c_h: f64,
    /// Static load `Q0`, N.
    q0: f64,
}

impl Contact {
    /// Builds the contact from `C_H` (N/m^1.5) and `Q0` (N).
    ///
    /// # Errors
    /// [`ParameterError`] if either is not finite and positive (named
    /// [`HERTZ_CONSTANT`], [`STATIC_LOAD`]).
    pub fn from_constant(c_h: f64, q0: f64) -> Result<Self, ParameterError> {
        crate::error::positive(HERTZ_CONSTANT, c_h, "N/m^1.5")?;
        crate::error::positive(STATIC_LOAD, q0, "N")?;
        Ok(Contact { c_h, q0 })
    }

    /// Hertz constant `C_H`, N/m^1.5.
    pub fn hertz_constant(&self) -> f64 {
        self.c_h
    }

    /// Static load `Q0`, N.
    pub fn static_load(&self) -> f64 {
        self.q0
    }

    /// Static compression `delta_0 = (Q0 / C_H)^(2/3)`, m.
    pub fn static_compression(&self) -> f64 {
        (self.q0 / self.c_h).powf(2.0 / 3.0)
    }

    /// Linearised stiffness at the static load
    /// `k_H = (3/2) C_H^(2/3) Q0^(1/3)`, N/m.
    ///
    /// ```
    /// let c = wheelrail::contact::Contact::from_constant(9.41e10, 70e3).unwrap();
    /// assert!((c.linear_stiffness() / 1.2789e9 - 1.0).abs() < 1e-4);
    /// assert!((c.static_compression() - 82.10e-6).abs() < 0.01e-6);
    /// ```
    pub fn linear_stiffness(&self) -> f64 {
        1.5 * self.c_h.powf(2.0 / 3.0) * self.q0.cbrt()
    }

    /// Contact force for the compression `delta` (m), N; 0 for `delta <= 0`.
    pub fn force(&self, delta: f64) -> f64 {
        if delta > 0.0 {
            self.c_h * delta * delta.sqrt()
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// AGM elliptic integrals agree with tabulated values to 1e-15.
    const ELLIPTIC_TOL: f64 = 1e-14;

    /// Near a circle the ellipse's axes differ from the sphere's by about
    /// the curvature mismatch (here 1e-7) times a factor of order one.
    const NEAR_CIRCLE_TOL: f64 = 1e-6;
    /// `Q / delta^1.5` against the 1 N value of `hertz_constant`: rounding
    /// of the cube root and the power only.
    const CH_TOL: f64 = 1e-12;

    #[test]
    fn the_ellipse_is_continuous_into_the_circle_and_swaps_with_the_radii() {
        let (e, nu, q) = (210e9, 0.3, 70e3);
        let circle = hertz_ellipse(0.46, 0.46, e, nu, q).unwrap();
        assert_eq!(circle.along_m, circle.across_m);
        let near = hertz_ellipse(0.46, 0.46 * (1.0 + 1e-7), e, nu, q).unwrap();
        for x in [near.along_m, near.across_m] {
            assert!((x / circle.along_m - 1.0).abs() < NEAR_CIRCLE_TOL, "{x}");
        }
        assert!(
            (near.hertz_constant_n_per_m1_5 / circle.hertz_constant_n_per_m1_5 - 1.0).abs()
                < NEAR_CIRCLE_TOL
        );
        // the major axis lies along the larger radius; swapping the radii swaps the axes
        let a = hertz_ellipse(0.46, 0.30, e, nu, q).unwrap();
        let b = hertz_ellipse(0.30, 0.46, e, nu, q).unwrap();
        assert!(a.along_m > a.across_m);
        assert_eq!((a.along_m, a.across_m), (b.across_m, b.along_m));
        // C_H = Q / delta^1.5 at any load, the value of hertz_constant
        let c = hertz_constant(0.46, 0.30, e, nu).unwrap();
        assert!((q / a.approach_m.powf(1.5) / c - 1.0).abs() < CH_TOL);
        assert!((a.hertz_constant_n_per_m1_5 / c - 1.0).abs() < CH_TOL);
    }

    #[test]
    fn elliptic_integrals_known_values() {
        // K(0) = E(0) = pi/2; K(1/sqrt2) = Gamma(1/4)^2 / (4 sqrt(pi))
        let (k, e) = elliptic_ke(0.0);
        assert!((k - std::f64::consts::FRAC_PI_2).abs() < ELLIPTIC_TOL);
        assert!((e - std::f64::consts::FRAC_PI_2).abs() < ELLIPTIC_TOL);
        let (k, e) = elliptic_ke(std::f64::consts::FRAC_1_SQRT_2);
        assert!((k - 1.854_074_677_301_372).abs() < ELLIPTIC_TOL, "{k}");
        assert!((e - 1.350_643_881_047_675_5).abs() < ELLIPTIC_TOL, "{e}");
        // near k -> 1 (K ~ ln(4/k')): mpmath ellipk(0.9999), ellipe(0.9999)
        let (k, e) = elliptic_ke(0.9999f64.sqrt());
        assert!(
            (k - 5.991_589_340_507_051).abs() < 10.0 * ELLIPTIC_TOL * k,
            "{k}"
        );
        assert!((e - 1.000_274_582_430_663).abs() < ELLIPTIC_TOL, "{e}");
    }
}
