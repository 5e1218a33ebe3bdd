//! Discrete defects (docs/model.md §12): the rounded wheel flat recurring
//! each wheel revolution and the dipped joint. The single cosine bump or
//! dip is [`super::CosineBump`].

use super::{Excitation, SpectralLine};
use crate::error::{fmt_value, positive, ParameterError};

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

/// Name of the flat depth in errors.
pub const FLAT_DEPTH: &str = "excitation.flat_depth_m";
/// Name of the flat length in errors.
pub const FLAT_LENGTH: &str = "excitation.flat_length_m";
/// Name of the wheel radius of a flat in errors.
pub const WHEEL_RADIUS: &str = "excitation.wheel_radius_m";
/// Name of the number of revolutions in errors.
pub const REVOLUTIONS: &str = "excitation.revolutions";
/// Name of the defect start in errors.
pub const START: &str = "excitation.start_m";
/// The rounded-flat shape `l_r = 4 sqrt(R d)` is a shallow-flat
/// idealisation: depths up to `R / 50` (`l_r` up to 0.57 R) are accepted.
pub const MAX_FLAT_DEPTH_OVER_RADIUS: f64 = 0.02;

/// A rounded wheel flat of depth `d` and length `l_r = 4 sqrt(R d)`:
/// `r(x) = -(d/2)(1 - cos(2 pi s / l_r))` for `s = x - x_0 - j 2 pi R` in
/// `[0, l_r]`, `j = 0 .. revolutions - 1`; 0 elsewhere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelFlat {
    depth: f64,
    length: f64,
    radius: f64,
    start: f64,
    revolutions: usize,
}

impl WheelFlat {
    /// A flat of depth `depth` (m) on a wheel of radius `radius` (m),
    /// first under the contact at `start` (m), over `revolutions` wheel
    /// revolutions (>= 1).
    ///
    /// # Errors
    /// [`ParameterError`] for non-positive values, a depth above
    /// [`MAX_FLAT_DEPTH_OVER_RADIUS`] `R`, a negative start or zero revolutions.
    pub fn from_depth(
        depth: f64,
        radius: f64,
        start: f64,
        revolutions: usize,
    ) -> Result<Self, ParameterError> {
        positive(FLAT_DEPTH, depth, "m")?;
        positive(WHEEL_RADIUS, radius, "m")?;
        if depth > MAX_FLAT_DEPTH_OVER_RADIUS * radius {
            return Err(ParameterError::Inconsistent {
                parameter: FLAT_DEPTH.into(),
                reason: format!(
                    "{} m is deeper than the wheel allows: the rounded flat l = 4 sqrt(R d) is valid up to d = R/50 = {} m for R = {} m",
                    fmt_value(depth),
                    fmt_value(MAX_FLAT_DEPTH_OVER_RADIUS * radius),
                    fmt_value(radius)
                ),
            });
        }
        if !(start >= 0.0 && start.is_finite()) {
            return Err(ParameterError::Inconsistent {
                parameter: START.into(),
                reason: format!("{} m must be finite and >= 0", fmt_value(start)),
            });
        }
        if revolutions == 0 {
            return Err(ParameterError::Inconsistent {
                parameter: REVOLUTIONS.into(),
                reason: "at least one wheel revolution".into(),
            });
        }
        Ok(WheelFlat {
            depth,
            length: 4.0 * (radius * depth).sqrt(),
            radius,
            start,
            revolutions,
        })
    }

    /// A flat of length `length` (m): depth `l^2 / (16 R)`.
    ///
    /// # Errors
    /// As [`Self::from_depth`], naming [`FLAT_LENGTH`] for a bad length.
    pub fn from_length(
        length: f64,
        radius: f64,
        start: f64,
        revolutions: usize,
    ) -> Result<Self, ParameterError> {
        positive(FLAT_LENGTH, length, "m")?;
        positive(WHEEL_RADIUS, radius, "m")?;
        Self::from_depth(
            length * length / (16.0 * radius),
            radius,
            start,
            revolutions,
        )
        .map_err(|e| match e {
            ParameterError::Inconsistent { reason, .. } => ParameterError::Inconsistent {
                parameter: FLAT_LENGTH.into(),
                reason: format!("{} m: {reason}", fmt_value(length)),
            },
            other => other,
        })
    }

    /// Depth `d`, m.
    pub fn depth(&self) -> f64 {
        self.depth
    }
    /// Length `l_r`, m.
    pub fn length(&self) -> f64 {
        self.length
    }
    /// Wheel circumference `2 pi R`, m.
    pub fn circumference(&self) -> f64 {
        TWO_PI * self.radius
    }
}

impl Excitation for WheelFlat {
    fn roughness(&self, x: f64) -> f64 {
        let s = x - self.start;
        if s < 0.0 {
            return 0.0;
        }
        let c = self.circumference();
        let j = (s / c).floor();
        if j >= self.revolutions as f64 {
            return 0.0;
        }
        let u = s - j * c;
        if u <= self.length {
            -0.5 * self.depth * (1.0 - (TWO_PI * u / self.length).cos())
        } else {
            0.0
        }
    }

    fn shortest_wavelength(&self) -> f64 {
        self.length
    }

    fn spatial_period(&self) -> Option<f64> {
        None
    }

    fn extent(&self) -> Option<f64> {
        Some(self.start + self.revolutions as f64 * self.circumference())
    }

    fn lines(&self) -> Vec<SpectralLine> {
        Vec::new()
    }
}

/// Name of the joint dip angle in errors.
pub const DIP_ANGLE: &str = "excitation.dip_angle_rad";
/// Name of the joint depth in errors.
pub const DIP_DEPTH: &str = "excitation.dip_depth_m";
/// Name of the ramp length in errors.
pub const RAMP_LENGTH: &str = "excitation.ramp_length_m";
/// Largest total dip angle accepted, rad (the small-angle geometry).
pub const MAX_DIP_ANGLE: f64 = 0.1;

/// A dipped joint at `x_j` of depth `h` and ramp length `l`:
/// `r(x) = -h (1 - |x - x_j| / l)` for `|x - x_j| < l`, 0 elsewhere; the
/// total dip angle `2 alpha = 2 h / l`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DippedJoint {
    depth: f64,
    ramp: f64,
    centre: f64,
}

impl DippedJoint {
    /// A joint of depth `depth` (m) and ramp length `ramp` (m) whose first
    /// ramp starts at `start` (m; the joint is at `start + ramp`).
    ///
    /// # Errors
    /// [`ParameterError`] for non-positive values, a total angle above
    /// [`MAX_DIP_ANGLE`] or a negative start.
    pub fn from_depth(depth: f64, ramp: f64, start: f64) -> Result<Self, ParameterError> {
        positive(DIP_DEPTH, depth, "m")?;
        positive(RAMP_LENGTH, ramp, "m")?;
        if 2.0 * depth / ramp > MAX_DIP_ANGLE {
            return Err(ParameterError::Inconsistent {
                parameter: DIP_DEPTH.into(),
                reason: format!(
                    "a depth of {} m over {} m is a total angle of {} rad; at most {MAX_DIP_ANGLE} rad",
                    fmt_value(depth),
                    fmt_value(ramp),
                    fmt_value(2.0 * depth / ramp)
                ),
            });
        }
        if !(start >= 0.0 && start.is_finite()) {
            return Err(ParameterError::Inconsistent {
                parameter: START.into(),
                reason: format!("{} m must be finite and >= 0", fmt_value(start)),
            });
        }
        Ok(DippedJoint {
            depth,
            ramp,
            centre: start + ramp,
        })
    }

    /// A joint of total dip angle `angle` (rad, `2 alpha`) and ramp
    /// length `ramp` (m): depth `alpha l`.
    ///
    /// # Errors
    /// As [`Self::from_depth`], naming [`DIP_ANGLE`].
    pub fn from_angle(angle: f64, ramp: f64, start: f64) -> Result<Self, ParameterError> {
        positive(DIP_ANGLE, angle, "rad")?;
        if angle > MAX_DIP_ANGLE {
            return Err(ParameterError::OutOfRange {
                parameter: DIP_ANGLE.into(),
                value: angle,
                unit: "rad",
                min: 0.0,
                max: MAX_DIP_ANGLE,
            });
        }
        positive(RAMP_LENGTH, ramp, "m")?;
        Self::from_depth(0.5 * angle * ramp, ramp, start)
    }

    /// Total dip angle `2 alpha`, rad.
    pub fn total_angle(&self) -> f64 {
        2.0 * self.depth / self.ramp
    }
    /// Depth `h`, m.
    pub fn depth(&self) -> f64 {
        self.depth
    }
    /// Position of the joint, m.
    pub fn centre(&self) -> f64 {
        self.centre
    }
}

impl Excitation for DippedJoint {
    fn roughness(&self, x: f64) -> f64 {
        let u = (x - self.centre).abs();
        if u < self.ramp {
            -self.depth * (1.0 - u / self.ramp)
        } else {
            0.0
        }
    }

    fn shortest_wavelength(&self) -> f64 {
        self.ramp
    }

    fn spatial_period(&self) -> Option<f64> {
        None
    }

    fn extent(&self) -> Option<f64> {
        Some(self.centre + self.ramp)
    }

    fn lines(&self) -> Vec<SpectralLine> {
        Vec::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_shape_recurs_each_revolution() {
        let f = WheelFlat::from_depth(1e-3, 0.46, 0.5, 3).unwrap();
        assert!((f.length() - 4.0 * (0.46e-3f64).sqrt()).abs() < 1e-15);
        let c = f.circumference();
        assert!((f.roughness(0.5 + f.length() / 2.0) + 1e-3).abs() < 1e-15);
        assert!((f.roughness(0.5 + c + f.length() / 2.0) + 1e-3).abs() < 1e-12);
        assert_eq!(f.roughness(0.5 + 3.0 * c + f.length() / 2.0), 0.0);
        assert_eq!(f.extent(), Some(0.5 + 3.0 * c));
        let g = WheelFlat::from_length(f.length(), 0.46, 0.5, 3).unwrap();
        assert!((g.depth() - 1e-3).abs() < 1e-15);
        let e = WheelFlat::from_depth(0.02, 0.46, 0.0, 1).unwrap_err();
        assert!(
            e.to_string().contains("deeper than the wheel allows"),
            "{e}"
        );
        assert_eq!(e.parameter(), FLAT_DEPTH);
        assert!(WheelFlat::from_depth(1e-3, 0.46, 0.0, 0).is_err());
    }

    #[test]
    fn joint_shape_and_angle() {
        let j = DippedJoint::from_angle(0.01, 0.5, 1.0).unwrap();
        assert!((j.depth() - 2.5e-3).abs() < 1e-15);
        assert!((j.roughness(1.5) + 2.5e-3).abs() < 1e-15);
        assert!((j.roughness(1.25) + 1.25e-3).abs() < 1e-15);
        assert_eq!(j.roughness(0.99), 0.0);
        assert!((j.total_angle() - 0.01).abs() < 1e-15);
        assert!(DippedJoint::from_angle(0.5, 0.5, 0.0).is_err());
        assert!(DippedJoint::from_depth(0.1, 0.5, 0.0).is_err());
    }
}
