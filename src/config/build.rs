//! From the configuration to the models: the one place where the
//! configuration's vocabulary (TOML keys) meets the physics' (plain
//! physical names). Data flows one way: config -> models -> solvers.

use std::sync::Arc;

use super::{
    BodyRole, Config, ContactParams, RailBeamKind, TrackParams, TrackSupport, WheelsetParams,
};
use super::{STEEL_POISSON_RATIO, STEEL_YOUNG_MODULUS_PA};
use crate::contact::{hertz_constant, Contact, HERTZ_CONSTANT, STATIC_LOAD};
use crate::error::{Error, ParameterError};
use crate::system::System;
use crate::time_domain::{names, RunSettings};
use crate::track::discrete::names as discrete_names;
use crate::track::{
    DiscreteTrack, DiscreteTrackParams, RailBeam, SlabTrack, SlabTrackParams, SupportMass,
    TimoshenkoShear, Track,
};
use crate::wheelset::{self, AxleBody, BodyKind, Wheelset};

/// The physics layer's names of the quantities a user sets, and the
/// configuration keys that set them.
pub const PHYSICS_KEYS: &[(&str, &str)] = &[
    (names::VELOCITY, "excitation.velocity_m_per_s"),
    (names::AMPLITUDE, "excitation.amplitude_m"),
    (names::WAVELENGTH, "excitation.wavelength_m"),
    (names::TIME_STEP, "solver.time_step_s"),
    (names::DURATION, "solver.duration_s"),
    (
        names::STEADY_STATE_TOLERANCE,
        "solver.steady_state_tolerance",
    ),
    (HERTZ_CONSTANT, "contact.hertz_constant_n_per_m1_5"),
    (STATIC_LOAD, "contact.static_load_n"),
    ("rail mass m_1", "track.rail_mass_kg_per_m"),
    (
        "rail bending stiffness EI_1",
        "track.rail_bending_stiffness_n_m2",
    ),
    ("rail shear stiffness kGA", "track.rail_shear_stiffness_n"),
    ("rail rotary inertia rhoI", "track.rail_rotary_inertia_kg_m"),
    ("rail damping time tau", "track.rail_damping_time_s"),
    ("pad stiffness k_1", "track.pad_stiffness_n_per_m2"),
    ("pad damping c_1", "track.pad_damping_n_s_per_m2"),
    ("slab mass m_2", "track.slab_mass_kg_per_m"),
    (
        "slab bending stiffness EI_2",
        "track.slab_bending_stiffness_n_m2",
    ),
    ("ground stiffness k_2", "track.ground_stiffness_n_per_m2"),
    ("ground damping c_2", "track.ground_damping_n_s_per_m2"),
    (discrete_names::SPACING, "track.support_spacing_m"),
    (
        discrete_names::PAD_STIFFNESS,
        "track.support_pad_stiffness_n_per_m",
    ),
    (
        discrete_names::PAD_DAMPING,
        "track.support_pad_damping_n_s_per_m",
    ),
    (discrete_names::MASS, "track.support_mass_kg"),
    (
        discrete_names::FOUNDATION_STIFFNESS,
        "track.support_foundation_stiffness_n_per_m",
    ),
    (
        discrete_names::FOUNDATION_DAMPING,
        "track.support_foundation_damping_n_s_per_m",
    ),
];

/// The same error with a physics name replaced by its configuration key
/// (other errors unchanged).
pub fn keyed(e: Error) -> Error {
    match e {
        Error::Parameter(p) => Error::Parameter(keyed_parameter(p)),
        other => other,
    }
}

/// [`keyed`] for a [`ParameterError`].
pub fn keyed_parameter(p: ParameterError) -> ParameterError {
    match PHYSICS_KEYS.iter().find(|(n, _)| p.parameter() == *n) {
        Some((_, key)) => p.with_parameter(key),
        None => p,
    }
}

impl TrackParams {
    /// The slab track's physical parameters.
    pub fn physics(&self) -> SlabTrackParams {
        SlabTrackParams {
            rail_mass_kg_per_m: self.rail_mass_kg_per_m,
            rail_bending_stiffness_n_m2: self.rail_bending_stiffness_n_m2,
            pad_stiffness_n_per_m2: self.pad_stiffness_n_per_m2,
            pad_damping_n_s_per_m2: self.pad_damping_n_s_per_m2,
            slab_mass_kg_per_m: self.slab_mass_kg_per_m,
            slab_bending_stiffness_n_m2: self.slab_bending_stiffness_n_m2,
            ground_stiffness_n_per_m2: self.ground_stiffness_n_per_m2,
            ground_damping_n_s_per_m2: self.ground_damping_n_s_per_m2,
        }
    }

    /// The rail's shear properties: `Some` for a Timoshenko rail.
    pub fn rail_shear(&self) -> Option<TimoshenkoShear> {
        match self.rail_beam {
            RailBeamKind::EulerBernoulli => None,
            RailBeamKind::Timoshenko => Some(TimoshenkoShear {
                shear_stiffness_n: self.rail_shear_stiffness_n,
                rotary_inertia_kg_m: self.rail_rotary_inertia_kg_m,
            }),
        }
    }

    /// Validates the section and builds the track (its rail beam, damping
    /// time and second layer as configured).
    ///
    /// # Errors
    /// [`Error::Parameter`] naming the key, [`Error::Numerical`] from the
    /// model.
    pub fn model(&self) -> Result<SlabTrack, Error> {
        self.validate()?;
        if self.support == TrackSupport::Discrete {
            return Err(ParameterError::Inconsistent {
                parameter: "track.support".into(),
                reason: "this needs the continuously supported track (support = \"continuous\")"
                    .into(),
            }
            .into());
        }
        SlabTrack::with_rail(&self.physics(), self.rail_shear(), self.rail_damping_time_s)
            .map_err(keyed)
    }

    /// The rail beam as configured (beam theory, section, damping time).
    ///
    /// # Errors
    /// [`ParameterError`] naming the key of a value the beam refuses.
    pub fn rail(&self) -> Result<RailBeam, ParameterError> {
        let r = match self.rail_shear() {
            None => {
                RailBeam::euler_bernoulli(self.rail_mass_kg_per_m, self.rail_bending_stiffness_n_m2)
            }
            Some(s) => RailBeam::timoshenko(
                self.rail_mass_kg_per_m,
                self.rail_bending_stiffness_n_m2,
                s.shear_stiffness_n,
                s.rotary_inertia_kg_m,
            ),
        };
        r.and_then(|r| r.with_damping_time(self.rail_damping_time_s))
            .map_err(keyed_parameter)
    }

    /// The discrete track's physical parameters (the `support_*` keys).
    ///
    /// # Errors
    /// As [`Self::rail`].
    pub fn discrete_physics(&self) -> Result<DiscreteTrackParams, ParameterError> {
        Ok(DiscreteTrackParams {
            rail: self.rail()?,
            spacing_m: self.support_spacing_m,
            pad_stiffness_n_per_m: self.support_pad_stiffness_n_per_m,
            pad_damping_n_s_per_m: self.support_pad_damping_n_s_per_m,
            support_mass: match (
                self.support_mass_kg,
                self.support_foundation_stiffness_n_per_m,
            ) {
                (Some(m), Some(k)) => Some(SupportMass {
                    mass_kg: m,
                    foundation_stiffness_n_per_m: k,
                    foundation_damping_n_s_per_m: self
                        .support_foundation_damping_n_s_per_m
                        .unwrap_or(0.0),
                }),
                _ => None,
            },
        })
    }

    /// On a discrete track with a support mass, the continuous two-layer
    /// track with the same values per unit length (`k_1 = k_p / L`,
    /// `c_1 = c_p / L`, `m_2 = M_s / L`, `EI_2 = 0`, `k_2 = k_f / L`,
    /// `c_2 = c_f / L`, the same rail): what the discrete track tends to as
    /// `L -> 0`. `None` on a continuous track, with pads on a rigid base, or
    /// when the smeared values are outside the continuous model's range
    /// (zero damping).
    pub fn continuous_equivalent(&self) -> Option<Arc<dyn Track>> {
        if self.support != TrackSupport::Discrete {
            return None;
        }
        let (m, kf) = (
            self.support_mass_kg?,
            self.support_foundation_stiffness_n_per_m?,
        );
        let l = self.support_spacing_m;
        let p = SlabTrackParams {
            rail_mass_kg_per_m: self.rail_mass_kg_per_m,
            rail_bending_stiffness_n_m2: self.rail_bending_stiffness_n_m2,
            pad_stiffness_n_per_m2: self.support_pad_stiffness_n_per_m / l,
            pad_damping_n_s_per_m2: self.support_pad_damping_n_s_per_m / l,
            slab_mass_kg_per_m: m / l,
            slab_bending_stiffness_n_m2: 0.0,
            ground_stiffness_n_per_m2: kf / l,
            ground_damping_n_s_per_m2: self.support_foundation_damping_n_s_per_m.unwrap_or(0.0) / l,
        };
        SlabTrack::with_rail(&p, self.rail_shear(), self.rail_damping_time_s)
            .ok()
            .map(|t| Arc::new(t) as Arc<dyn Track>)
    }

    /// Validates the section and builds the configured track: the
    /// continuous two-layer track or the discretely supported one.
    ///
    /// # Errors
    /// [`Error::Parameter`] naming the key, [`Error::Numerical`] from the
    /// model.
    pub fn track(&self) -> Result<Arc<dyn Track>, Error> {
        match self.support {
            TrackSupport::Continuous => Ok(Arc::new(self.model()?)),
            TrackSupport::Discrete => {
                self.validate()?;
                let t = DiscreteTrack::new(&self.discrete_physics()?).map_err(keyed)?;
                Ok(Arc::new(t))
            }
        }
    }
}

impl WheelsetParams {
    /// The wheelset's physical parameters.
    pub fn physics(&self) -> wheelset::WheelsetParams {
        wheelset::WheelsetParams {
            axle_length_m: self.axle_length_m,
            axle_diameter_m: self.axle_diameter_m,
            young_modulus_pa: self.young_modulus_pa,
            shear_modulus_pa: self.shear_modulus_pa,
            density_kg_per_m3: self.density_kg_per_m3,
            shear_coefficient: self.shear_coefficient,
            modal_damping_ratio: self.modal_damping_ratio,
            max_mode_frequency_hz: self.max_mode_frequency_hz,
            bodies: self
                .bodies
                .iter()
                .map(|b| AxleBody {
                    kind: match b.role {
                        BodyRole::AxleBox => BodyKind::AxleBox,
                        BodyRole::Wheel => BodyKind::Wheel,
                        BodyRole::BrakeDisc => BodyKind::BrakeDisc,
                    },
                    position_m: b.position_m,
                    mass_kg: b.mass_kg,
                    inertia_kg_m2: b.inertia_kg_m2,
                })
                .collect(),
        }
    }

    /// Validates the section (values and body layout) and builds the
    /// wheelset.
    ///
    /// # Errors
    /// [`ParameterError`] naming the key.
    pub fn model(&self) -> Result<Wheelset, ParameterError> {
        self.validate()?;
        Wheelset::new(&self.physics())
    }
}

impl ContactParams {
    /// Validates the section and builds the contact: `C_H` as given, or by
    /// elliptic Hertz theory from the radii (steel constants by default).
    ///
    /// # Errors
    /// [`ParameterError`] naming the key.
    pub fn model(&self) -> Result<Contact, ParameterError> {
        self.validate()?;
        let c_h = match self.hertz_constant_n_per_m1_5 {
            Some(c) => c,
            None => {
                let (Some(rw), Some(rr)) = (self.wheel_radius_m, self.rail_crown_radius_m) else {
                    return Err(ParameterError::Missing {
                        parameter: "contact.hertz_constant_n_per_m1_5".into(),
                        reason: "give the Hertz constant or both radii".into(),
                    });
                };
                let e = self.young_modulus_pa.unwrap_or(STEEL_YOUNG_MODULUS_PA);
                let nu = self.poisson_ratio.unwrap_or(STEEL_POISSON_RATIO);
                hertz_constant(rw, rr, e, nu).map_err(|err| ParameterError::Inconsistent {
                    parameter: "contact.wheel_radius_m".into(),
                    reason: format!(
                        "the Hertz constant cannot be computed from these radii: {err}"
                    ),
                })?
            }
        };
        Contact::from_constant(c_h, self.static_load_n).map_err(keyed_parameter)
    }
}

impl System {
    /// Validates the configuration and builds every model (wheelset modes by
    /// the transfer-matrix method checked against FE, the track and its
    /// critical speed, the Hertz contact).
    ///
    /// # Errors
    /// [`Error::Parameter`] for invalid input (naming the key),
    /// [`Error::Numerical`] if a model fails its own check.
    pub fn from_config(config: &Config) -> Result<System, Error> {
        config.validate()?;
        let track = config.track.track()?;
        let contact = config.contact.model()?;
        let wheelset = config.wheelset.model()?;
        let modes = wheelset.modal()?;
        Ok(System::new(wheelset, modes, track, contact))
    }
}

impl RunSettings {
    /// The settings of a configuration (its `[excitation]` and `[solver]`).
    pub fn from_config(cfg: &Config) -> Self {
        RunSettings {
            velocity: cfg.excitation.velocity_m_per_s,
            amplitude: cfg.excitation.amplitude_m,
            wavelength: cfg.excitation.wavelength_m,
            time_step: cfg.solver.time_step_s,
            duration: cfg.solver.duration_s,
            engine: cfg.solver.engine,
            steady_state_tolerance: cfg.solver.steady_state_tolerance,
            track_harmonics: cfg.solver.track_harmonics.map(|m| m as usize),
            track_harmonics_tolerance: cfg.solver.track_harmonics_tolerance,
            parametric_state: cfg.solver.parametric_state,
        }
    }
}
