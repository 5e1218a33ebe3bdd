//! The configuration of the whole system: one TOML file, SI units, the unit
//! in every key.
//!
//! [`Config::default`] is the parameter table of docs/model.md §9 (the built-in
//! reference case); [`Config::from_toml_str`] reads a file that may name only
//! the keys it changes (everything else keeps its default); [`default_toml`]
//! prints the defaults as a commented file that loads back unchanged.
//!
//! # One declaration per key
//!
//! Every key is declared once, in the `section!` block of its section below
//! (the `[track]` section in `track.rs`):
//! its name, Rust type, default, and (for numbers) unit, accepted range
//! (wide, physical: a value outside it is almost always a unit mistake),
//! meaning and the source of its default. From that one declaration come the
//! struct field, `Default`, the serde form (`#[serde(default)]`: a missing
//! key keeps its default), the range check with its typed
//! [`ParameterError`], the commented line of `wheelrail params`, the set of
//! valid keys (an unknown key is an error naming the nearest valid one, see
//! [`schema`]) and the entry in [`parameters`] that the tests and the README
//! check enumerate. Adding a key is one line in its section:
//!
//! ```text
//! /// Rail pad loss factor (dimensionless).
//! pad_loss_factor: f64 = 0.1 => number("", 1e-4, 10.0,
//!     "rail pad loss factor", "typical"),
//! ```
//!
//! (`Option<f64>` keys are unset by default and show `.example(x)` or
//! `.automatic()` commented out; a `choice!` enum is a string key.) Rules that
//! tie several keys together are hand-written after the per-key checks:
//! [`ContactParams::validate`] (the Hertz constant or the radii),
//! [`WheelsetParams::validate`] (body layout), [`StudyParams::validate`]
//! (sweep range).
//!
//! # Tagged choices
//!
//! A section can select one of several models by a tag key, a `choice!` enum
//! declared in the section; a key that belongs to one model only says so with
//! `.when(tag, model)`. Giving it while the tag (given in the file, or its
//! default) selects another model is an error ("`track.x` belongs to the `y`
//! model, not to `z`"), never silently ignored, and `wheelrail params` shows
//! it commented out. For a discrete support of the track, for example:
//!
//! ```text
//! choice! {
//!     /// How the rail is supported.
//!     #[derive(Default)]
//!     pub enum Support {
//!         /// Continuous slab (two Euler-Bernoulli beams).
//!         #[default]
//!         Continuous = "continuous",
//!         /// Discrete sleepers.
//!         Discrete = "discrete",
//!     }
//! }
//! // in the track section:
//! support: Support = Support::Continuous => comment(
//!     "rail support: \"continuous\" (slab) or \"discrete\" (sleepers); default: continuous"),
//! slab_mass_kg_per_m: f64 = 900.0 => number("kg/m", 1.0, 1e6, "...", "...")
//!     .when("support", "continuous"),
//! sleeper_spacing_m: f64 = 0.6 => number("m", 0.1, 2.0, "...", "...")
//!     .when("support", "discrete"),
//! ```
//!
//! The physics then matches on `cfg.track.support`; nothing else in the
//! configuration layer changes (the unit tests of `schema` run exactly this
//! example).

mod build;
pub mod declare;
mod excitation;
pub mod presets;
pub mod schema;
mod track;
mod wear;
mod wheelset;

pub use crate::time_domain::{Engine, ParametricState};
pub use build::{keyed, keyed_parameter, PHYSICS_KEYS};
pub use excitation::*;
pub use track::*;
pub use wear::*;

use std::sync::LazyLock;

use crate::error::{fmt_value, Error, ParameterError};
use declare::{choice, comment, number, section, Section};
pub use declare::{KeySpec, ParameterSpec};

/// Every numeric configuration key, in file order (from the declarations).
pub fn parameters() -> &'static [ParameterSpec] {
    static PARAMETERS: LazyLock<Vec<ParameterSpec>> = LazyLock::new(|| {
        keys()
            .iter()
            .filter_map(|k| k.parameter())
            .collect::<Vec<_>>()
    });
    &PARAMETERS
}

/// Every declared key (tables, lists and their keys included), in file
/// order.
pub fn keys() -> &'static [&'static KeySpec] {
    static KEYS: LazyLock<Vec<&'static KeySpec>> = LazyLock::new(|| {
        let mut out = Vec::new();
        declare::walk(Config::SPEC, &mut |k| out.push(k));
        out
    });
    &KEYS
}

/// Looks up the spec of a numeric key by its path.
pub fn spec(path: &str) -> Option<&'static ParameterSpec> {
    parameters().iter().find(|s| s.path == path)
}

/// Checks a value against an explicit range `[min, max]` (`min > 0`, or
/// `min = 0`: zero accepted).
///
/// # Errors
/// [`ParameterError::NotFinite`] for NaN/inf, [`ParameterError::NotPositive`]
/// for `<= 0` (when `min > 0`), [`ParameterError::OutOfRange`] outside
/// `[min, max]`.
pub fn check_range(
    parameter: &str,
    value: f64,
    unit: &'static str,
    min: f64,
    max: f64,
) -> Result<f64, ParameterError> {
    if !value.is_finite() {
        return Err(ParameterError::NotFinite {
            parameter: parameter.to_string(),
            value,
            unit,
        });
    }
    // min = 0: zero accepted, a negative value is out of range
    if value <= 0.0 && min > 0.0 {
        return Err(ParameterError::NotPositive {
            parameter: parameter.to_string(),
            value,
            unit,
        });
    }
    if value < min || value > max {
        return Err(ParameterError::OutOfRange {
            parameter: parameter.to_string(),
            value,
            unit,
            min,
            max,
        });
    }
    Ok(value)
}

/// Checks a value against the spec of `spec_path`; the error names
/// `parameter` (normally the same path, or e.g. `wheelset.bodies[2].mass_kg`).
///
/// # Errors
/// As [`check_range`].
pub fn check(parameter: &str, spec_path: &str, value: f64) -> Result<f64, ParameterError> {
    match spec(spec_path) {
        Some(s) => check_range(parameter, value, s.unit, s.min, s.max),
        // every caller passes a path of the table; an unknown path is a bug,
        // reported as an error rather than a panic
        None => Err(ParameterError::Inconsistent {
            parameter: parameter.to_string(),
            reason: format!("internal: no parameter spec for {spec_path}"),
        }),
    }
}

/// Default Young's modulus of wheel and rail steel for the Hertz constant, Pa.
pub const STEEL_YOUNG_MODULUS_PA: f64 = 210e9;
/// Default Poisson's ratio of wheel and rail steel.
pub const STEEL_POISSON_RATIO: f64 = 0.3;
/// The paper's Hertz constant, N/m^1.5 (the default).
const PAPER_HERTZ_CONSTANT_N_PER_M1_5: f64 = 9.41e10;

section! {
    /// `[contact]`: the Hertz spring (docs/model.md §4). Give either
    /// `hertz_constant_n_per_m1_5`, or `wheel_radius_m` and
    /// `rail_crown_radius_m` (with optional elastic constants, steel by
    /// default) to compute it by elliptic Hertz theory.
    pub struct ContactParams in "contact",
        about "non-linear Hertz spring Q = C_H delta^1.5 with loss of contact" {
        /// Static wheel load `Q0`, N.
        static_load_n: f64 = 70e3 => number("N", 1e2, 1e7,
            "static wheel load Q0 (one wheel)",
            "paper: 70 kN"),
        /// Hertz constant `C_H`, N/m^1.5.
        hertz_constant_n_per_m1_5: Option<f64> = Some(PAPER_HERTZ_CONSTANT_N_PER_M1_5) => number("N/m^1.5", 1e8, 1e13,
            "Hertz constant C_H in Q = C_H delta^1.5 (give this or the radii below)",
            "paper: 9.41e10 N/m^1.5 (elliptic Hertz, wheel 0.46 m on rail crown 0.30 m, gives 9.4125e10)")
            .example(PAPER_HERTZ_CONSTANT_N_PER_M1_5),
        /// Wheel rolling radius, m.
        wheel_radius_m: Option<f64> = None => number("m", 0.05, 5.0,
            "wheel rolling radius, to compute C_H by elliptic Hertz theory",
            "paper: 0.46 m")
            .example(0.46),
        /// Transverse radius of the rail crown, m.
        rail_crown_radius_m: Option<f64> = None => number("m", 0.01, 100.0,
            "transverse radius of the rail head crown, to compute C_H",
            "0.30 m (UIC60 crown)")
            .example(0.30),
        /// Young's modulus of wheel and rail, Pa (default 210 GPa).
        young_modulus_pa: Option<f64> = None => number("Pa", 1e9, 1e13,
            "Young's modulus of wheel and rail steel, to compute C_H",
            "steel, 210 GPa")
            .example(STEEL_YOUNG_MODULUS_PA),
        /// Poisson's ratio of wheel and rail (default 0.3).
        poisson_ratio: Option<f64> = None => number("", 1e-3, 0.4999,
            "Poisson's ratio of wheel and rail steel, to compute C_H",
            "steel, 0.3")
            .example(STEEL_POISSON_RATIO),
    }
}

impl ContactParams {
    /// Whether any of the keys that compute the Hertz constant is set.
    fn geometry_given(&self) -> bool {
        self.wheel_radius_m.is_some()
            || self.rail_crown_radius_m.is_some()
            || self.young_modulus_pa.is_some()
            || self.poisson_ratio.is_some()
    }

    /// The rule of a file: giving the radii (or the elastic constants)
    /// without the Hertz constant replaces the default constant. `given` is
    /// the file's `[contact]` table. (The geometry keys are unset by default,
    /// so set ones were given.)
    fn apply_file_rule(&mut self, given: Option<&toml::Table>) {
        let constant_given = given.is_some_and(|t| t.contains_key(HERTZ_CONSTANT_KEY));
        if self.geometry_given() && !constant_given {
            self.hertz_constant_n_per_m1_5 = None;
        }
    }

    /// Checks every given key and the either/or rule.
    ///
    /// # Errors
    /// The first [`ParameterError`] found.
    pub fn validate(&self) -> Result<(), ParameterError> {
        self.check_values(Self::SPEC.name)?;
        self.check_either_or()
    }

    fn check_either_or(&self) -> Result<(), ParameterError> {
        match (self.hertz_constant_n_per_m1_5.is_some(), self.geometry_given()) {
            (true, true) => Err(ParameterError::Inconsistent {
                parameter: "contact.hertz_constant_n_per_m1_5".into(),
                reason: "give either the Hertz constant or the radii (wheel_radius_m, rail_crown_radius_m, and optionally young_modulus_pa, poisson_ratio), not both".into(),
            }),
            (false, false) => Err(ParameterError::Missing {
                parameter: "contact.hertz_constant_n_per_m1_5".into(),
                reason: "give the Hertz constant, or wheel_radius_m and rail_crown_radius_m".into(),
            }),
            (false, true) => {
                if self.wheel_radius_m.is_none() {
                    return Err(ParameterError::Missing {
                        parameter: "contact.wheel_radius_m".into(),
                        reason: "needed with rail_crown_radius_m to compute the Hertz constant".into(),
                    });
                }
                if self.rail_crown_radius_m.is_none() {
                    return Err(ParameterError::Missing {
                        parameter: "contact.rail_crown_radius_m".into(),
                        reason: "needed with wheel_radius_m to compute the Hertz constant".into(),
                    });
                }
                Ok(())
            }
            (true, false) => Ok(()),
        }
    }
}

/// The key of the Hertz constant in `[contact]` (the file rule reads it).
const HERTZ_CONSTANT_KEY: &str = "hertz_constant_n_per_m1_5";

choice! {
    /// The part a rigid body plays on the wheelset.
    pub enum BodyRole {
        /// Axle box (journal bearing); the static load acts here.
        AxleBox = "axle_box",
        /// Wheel; the contact force acts here.
        Wheel = "wheel",
        /// Brake disc.
        BrakeDisc = "brake_disc",
    }
}

section! {
    /// `[[wheelset.bodies]]`: a rigid body attached to the axle.
    pub struct BodyParams in "wheelset.bodies", every key required {
        /// What the body is.
        role: BodyRole => comment("what the body is"),
        /// Distance of its centre from the left axle end, m.
        position_m: f64 => number("m", 1e-6, 10.0,
            "distance of the body centre from the left axle end",
            "typical, calibrated (docs/model.md §9)"),
        /// Mass, kg.
        mass_kg: f64 => number("kg", 1e-3, 1e5,
            "body mass (acts on the axle deflection)",
            "typical, calibrated (docs/model.md §9)"),
        /// Mass-moment of inertia about the bending axis, kg m^2.
        inertia_kg_m2: f64 => number("kg m^2", 1e-6, 1e4,
            "body mass-moment of inertia about the horizontal axis normal to the axle (acts on the rotation)",
            "typical, calibrated (docs/model.md §9)"),
    }
}

/// The default bodies (docs/model.md §9): axle boxes, wheels, brake discs.
fn default_bodies() -> Vec<BodyParams> {
    let body = |role, position_m, mass_kg, inertia_kg_m2| BodyParams {
        role,
        position_m,
        mass_kg,
        inertia_kg_m2,
    };
    vec![
        body(BodyRole::AxleBox, 0.143, 140.0, 3.0),
        body(BodyRole::Wheel, 0.36, 310.0, 15.5),
        body(BodyRole::BrakeDisc, 0.73, 87.0, 2.4),
        body(BodyRole::BrakeDisc, 1.49, 87.0, 2.4),
        body(BodyRole::Wheel, 1.86, 310.0, 15.5),
        body(BodyRole::AxleBox, 2.077, 140.0, 3.0),
    ]
}

section! {
    /// `[wheelset]`: uniform free-free Timoshenko axle with rigid bodies
    /// (docs/model.md §2).
    pub struct WheelsetParams in "wheelset",
        about "uniform free-free Timoshenko axle with rigid bodies; symmetric modes only" {
        /// Axle length `l`, m.
        axle_length_m: f64 = 2.22 => number("m", 0.1, 10.0,
            "axle length l (uniform free-free Timoshenko beam)",
            "typical, calibrated (docs/model.md §9)"),
        /// Axle diameter, m.
        axle_diameter_m: f64 = 0.168 => number("m", 1e-3, 2.0,
            "axle diameter (solid circular section)",
            "typical, calibrated (docs/model.md §9)"),
        /// Young's modulus `E`, Pa.
        young_modulus_pa: f64 = 210e9 => number("Pa", 1e9, 1e13,
            "axle Young's modulus E",
            "steel, 210 GPa"),
        /// Shear modulus `G`, Pa.
        shear_modulus_pa: f64 = 80.769e9 => number("Pa", 1e8, 1e13,
            "axle shear modulus G",
            "steel, E / (2 (1 + nu)) with nu = 0.3"),
        /// Density `rho`, kg/m^3.
        density_kg_per_m3: f64 = 7850.0 => number("kg/m^3", 100.0, 1e5,
            "axle density rho",
            "steel, 7850 kg/m^3"),
        /// Shear coefficient `kappa_a`.
        shear_coefficient: f64 = 0.88636 => number("", 0.1, 2.0,
            "Timoshenko shear coefficient kappa of the axle section",
            "Cowper, solid circle: 6 (1 + nu) / (7 + 6 nu) = 0.88636"),
        /// Modal damping ratio `zeta_w`.
        modal_damping_ratio: f64 = 0.016 => number("", 1e-5, 0.5,
            "modal damping ratio zeta_w of every flexible mode",
            "typical, calibrated (not given in the paper)"),
        /// Highest natural frequency kept, Hz.
        max_mode_frequency_hz: f64 = 5000.0 => number("Hz", 1.0, 1e5,
            "highest natural frequency kept in the modal sums (below the first flexible mode: rigid wheelset)",
            "docs/model.md §2: all symmetric modes up to 5 kHz"),
        /// Distance between the two contacts, m.
        contact_spacing_m: f64 = 1.5 => number("m", 0.1, 10.0,
            "distance between the two wheel/rail contacts (checked against the wheel bodies)",
            "1.50 m (wheels 0.36 m from the axle ends)"),
        /// The rigid bodies, mirror-symmetric about the axle centre; a list
        /// in a file replaces the whole default list.
        bodies: Vec<BodyParams> = default_bodies() => comment(
            "rigid bodies, mirror-symmetric about the axle centre: role = \"axle_box\" | \"wheel\" | \"brake_disc\";\n\
             exactly two wheels (the contact forces act there); a list given in a file replaces this one"),
    }
}

/// Positions closer than this are taken as equal in the mirror-symmetry and
/// contact-position checks, m (hand-typed positions are given to 1 um at best).
pub const POSITION_TOLERANCE_M: f64 = 1e-6;
/// Relative tolerance for equal masses and inertias of mirrored bodies
/// (values typed with up to 9 significant digits).
pub const MIRROR_VALUE_TOLERANCE: f64 = 1e-9;
/// The contact spacing must match the wheel bodies to this, m.
pub const CONTACT_SPACING_TOLERANCE_M: f64 = 1e-3;
/// Largest number of bodies of a wheelset.
const MAX_BODIES: usize = 64;

// the convolution engine is the time-domain solver's; its spellings as a key
choice! {
    impl for Engine {
        Fast = "fast",
        Direct = "direct",
    }
}

choice! {
    impl for ParametricState {
        HarmonicBalance = "harmonic_balance",
        SmoothMarch = "smooth_march",
    }
}

/// Default steady-state tolerance: change of the force extrema between any
/// later cycle and the last one, relative to the dynamic force amplitude.
pub const DEFAULT_STEADY_STATE_TOLERANCE: f64 = 1e-6;

section! {
    /// `[solver]`: the time-domain march (docs/model.md §5). Unset values are chosen
    /// by the solver from the case.
    pub struct SolverParams in "solver",
        about "time-domain march: Green's functions, exact fast convolution, one scalar Newton solve per step" {
        /// Time step, s (default: automatic).
        time_step_s: Option<f64> = None => number("s", 1e-8, 1e-2,
            "time step of the non-linear march; at most min(T/20, 1/(10 f_res)) with T the corrugation period and f_res the contact resonance",
            "automatic: T/n, n = max(128, ceil(32 f_res T))")
            .automatic(),
        /// Simulated time, s (default: automatic).
        duration_s: Option<f64> = None => number("s", 1e-3, 1e3,
            "simulated time of the march; the results are taken over its steady tail",
            "automatic: 16/(zeta_w omega_1) + 40 corrugation periods (the slowest wheelset mode decays by 1e-7)")
            .automatic(),
        /// Convolution engine.
        engine: Engine = Engine::Fast => comment(
            "convolution engine: \"fast\" (exact blocked FFT) or \"direct\" (the O(N^2) reference sum); default: fast"),
        /// Steady-state tolerance (relative to the dynamic force amplitude).
        steady_state_tolerance: f64 = DEFAULT_STEADY_STATE_TOLERANCE => number("", 1e-12, 0.1,
            "steady state: largest change of the force extrema between any later cycle and the last, relative to the dynamic force amplitude",
            "1e-6"),
        /// Receptance harmonics `M` on a discretely supported track (default: automatic).
        track_harmonics: Option<f64> = None => number("", 1.0, 64.0,
            "discretely supported track: support-passing harmonics p = -M..M of the moving-contact kernels (a whole number)",
            "automatic: the smallest M whose left-out harmonics meet track_harmonics_tolerance")
            .automatic(),
        /// Accuracy of the harmonic truncation.
        track_harmonics_tolerance: f64 = crate::green::periodic::DEFAULT_TRACK_HARMONICS_ACCURACY => number("", 1e-8, 0.5,
            "discretely supported track: the left-out harmonics may sum to at most this fraction of |alpha_0| (at 0 Hz, f_pp and 2 f_pp)",
            "1e-2"),
        /// How the parametric steady state of a discrete track is obtained.
        parametric_state: ParametricState = ParametricState::HarmonicBalance => comment(
            "discretely supported track: the parametric steady state (smooth rail) from \"harmonic_balance\" (Newton on the Hertz law over the bay) or \"smooth_march\" (a second march of the same plan, its history kept); default: harmonic_balance"),
    }
}

impl SolverParams {
    /// Checks every given key against its range.
    ///
    /// # Errors
    /// The first [`ParameterError`] found.
    pub fn validate(&self) -> Result<(), ParameterError> {
        self.check_values(Self::SPEC.name)?;
        self.check_whole_harmonics()
    }

    /// `track_harmonics` is a whole number.
    fn check_whole_harmonics(&self) -> Result<(), ParameterError> {
        if let Some(m) = self.track_harmonics {
            if m.fract() != 0.0 {
                return Err(ParameterError::Inconsistent {
                    parameter: "solver.track_harmonics".into(),
                    reason: format!("{m} is not a whole number"),
                });
            }
        }
        Ok(())
    }
}

section! {
    /// `[study]`: the velocity sweep of the paper's Fig. 3.
    pub struct StudyParams in "study", about "the velocity sweep of the paper's Fig. 3" {
        /// Lowest velocity, m/s.
        velocity_min_m_per_s: f64 = 10.0 => number("m/s", 0.1, 1e3,
            "lowest velocity of the sweep",
            "paper: 10 m/s"),
        /// Highest velocity, m/s.
        velocity_max_m_per_s: f64 = 100.0 => number("m/s", 0.1, 1e3,
            "highest velocity of the sweep",
            "paper: 100 m/s"),
        /// Step, m/s.
        velocity_step_m_per_s: f64 = 1.0 => number("m/s", 1e-3, 1e3,
            "velocity step of the sweep",
            "1 m/s"),
    }
}

/// Largest number of velocities in one sweep.
pub const MAX_SWEEP_POINTS: usize = 100_000;

impl StudyParams {
    /// Checks every key and `min <= max`, and the number of points.
    ///
    /// # Errors
    /// The first [`ParameterError`] found.
    pub fn validate(&self) -> Result<(), ParameterError> {
        self.check_values(Self::SPEC.name)?;
        self.check_sweep()
    }

    fn check_sweep(&self) -> Result<(), ParameterError> {
        sweep_velocities(
            self.velocity_min_m_per_s,
            self.velocity_max_m_per_s,
            self.velocity_step_m_per_s,
        )
        .map(|_| ())
    }
}

/// The velocities `v1, v1 + dv, ...` up to `v2` (included when it is on the
/// grid to within 1e-9 of a step), each rounded to 1e-9 m/s so that
/// `10 + 7 * 0.1` prints as 10.7.
///
/// ```
/// let v = wheelrail::config::sweep_velocities(10.0, 100.0, 1.0).unwrap();
/// assert_eq!((v.len(), v[0], v[90]), (91, 10.0, 100.0));
/// ```
///
/// # Errors
/// [`ParameterError::Inconsistent`] if `v2 < v1` or there would be more than
/// [`MAX_SWEEP_POINTS`] velocities.
pub fn sweep_velocities(v1: f64, v2: f64, dv: f64) -> Result<Vec<f64>, ParameterError> {
    if v2 < v1 {
        return Err(ParameterError::Inconsistent {
            parameter: "study.velocity_max_m_per_s".into(),
            reason: format!(
                "the sweep ends at {} m/s, below its start {} m/s",
                fmt_value(v2),
                fmt_value(v1)
            ),
        });
    }
    let n = ((v2 - v1) / dv + 1e-9).floor();
    if !(n < MAX_SWEEP_POINTS as f64) {
        return Err(ParameterError::Inconsistent {
            parameter: "study.velocity_step_m_per_s".into(),
            reason: format!(
                "{} m/s to {} m/s in steps of {} m/s gives more than {MAX_SWEEP_POINTS} velocities",
                fmt_value(v1),
                fmt_value(v2),
                fmt_value(dv)
            ),
        });
    }
    let n = n as usize;
    Ok((0..=n)
        .map(|i| ((v1 + dv * i as f64) * 1e9).round() / 1e9)
        .collect())
}

section! {
    /// The whole configuration.
    pub struct Config (root),
        about "wheelrail configuration: vertical wheelset / slab track interaction due to\n\
               rail corrugation (T. Mazilu, 2014). SI units; the unit is part of every key.\n\
               A file given with --config may name only the keys it changes.\n\
               Defaults: docs/model.md section 9 (values inside the typical ranges for a passenger\n\
               coach wheelset and a slab track, chosen to reproduce the paper's results)." {
        /// Slab track.
        track: TrackParams,
        /// Hertz contact.
        contact: ContactParams,
        /// Corrugation and running speed.
        excitation: ExcitationParams,
        /// Wheelset.
        wheelset: WheelsetParams,
        /// Time-domain solver settings.
        solver: SolverParams,
        /// Velocity sweep.
        study: StudyParams,
        /// Wear and corrugation growth.
        wear: WearSection,
    }
}

impl Config {
    /// Checks every key against its declared range (in file order), then the
    /// rules that tie keys together.
    ///
    /// # Errors
    /// The first [`ParameterError`] found.
    pub fn validate(&self) -> Result<(), ParameterError> {
        self.check_values("")?;
        self.contact.check_either_or()?;
        self.wheelset.check_layout()?;
        self.study.check_sweep()?;
        self.solver.check_whole_harmonics()?;
        self.excitation.validate()?;
        Ok(())
    }

    /// Reads a configuration from TOML text that may name only the keys it
    /// changes; the others keep their defaults. An array `[[wheelset.bodies]]`
    /// replaces the whole default body list; giving the contact radii
    /// replaces the default Hertz constant. The result is validated.
    ///
    /// `origin` names the file in messages.
    ///
    /// # Errors
    /// [`Error::Config`] (one line, with `origin:line:column` where the
    /// parser gives a position) for syntax errors, duplicate keys, wrong
    /// types and unknown keys (with the nearest valid key);
    /// [`Error::Parameter`] for invalid values.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Config, Error> {
        let (mut cfg, table) = schema::load::<Config>(text, origin)?;
        cfg.contact
            .apply_file_rule(table.get("contact").and_then(|c| c.as_table()));
        cfg.validate()?;
        Ok(cfg)
    }

    /// Reads a configuration file (see [`Config::from_toml_str`]).
    ///
    /// # Errors
    /// [`Error::Io`] if it cannot be read, [`Error::Config`] if it is not
    /// UTF-8 or not valid TOML, and as [`Config::from_toml_str`].
    pub fn from_file(path: &std::path::Path) -> Result<Config, Error> {
        let bytes = std::fs::read(path).map_err(|source| Error::Io {
            path: path.display().to_string(),
            source,
        })?;
        let origin = path.display().to_string();
        let text = String::from_utf8(bytes).map_err(|e| {
            let at = e.utf8_error().valid_up_to();
            let head = &e.as_bytes()[..at];
            let line = head.iter().filter(|&&c| c == b'\n').count() + 1;
            let col = head.iter().rev().take_while(|&&c| c != b'\n').count() + 1;
            Error::Config(format!(
                "{origin}:{line}:{col}: the file is not valid UTF-8 (byte {at})"
            ))
        })?;
        Config::from_toml_str(&text, &origin)
    }
}

/// One-line form of a TOML parser error: `origin:line:col: message`.
pub(crate) fn toml_error_line(origin: &str, text: &str, e: &toml::de::Error) -> String {
    let msg = e.message().replace('\n', " ").trim().to_string();
    match e.span() {
        Some(span) => {
            let (line, col) = line_col(text, span.start);
            format!("{origin}:{line}:{col}: {msg}")
        }
        None => format!("{origin}: {msg}"),
    }
}

/// 1-based line and column of a byte offset.
pub(crate) fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let head = text.as_bytes().get(..offset).unwrap_or(&[]);
    let line = head.iter().filter(|&&c| c == b'\n').count() + 1;
    let col = head.iter().rev().take_while(|&&c| c != b'\n').count() + 1;
    (line, col)
}

/// The configuration `cfg` as a commented TOML file: every key with its
/// unit, meaning and the source of its default. Optional keys that are
/// unset (the solver's automatic `solver.time_step_s`, `solver.duration_s`,
/// the contact radii) are shown commented out. `toml` reads the text back to
/// exactly `cfg`.
pub fn to_commented_toml(cfg: &Config) -> String {
    declare::document(cfg)
}

/// The built-in defaults as a commented TOML file (`wheelrail params`).
pub fn default_toml() -> String {
    to_commented_toml(&Config::default())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_round_trip() {
        let cfg = Config::default();
        cfg.validate().unwrap();
        let text = default_toml();
        let back = Config::from_toml_str(&text, "defaults").unwrap();
        assert_eq!(back, cfg);
        // and a plain serde round trip of the full structure
        let plain = toml::to_string(&cfg).unwrap();
        let back2: Config = toml::from_str(&plain).unwrap();
        assert_eq!(back2, cfg);
    }

    #[test]
    fn default_total_mass_matches_model_md() {
        // docs/model.md §9: wheelset mass 1460.3 kg (rounded to 0.1 kg)
        let m = WheelsetParams::default().total_mass_kg();
        assert!((m - 1460.3).abs() < 0.05, "{m}");
    }

    #[test]
    fn partial_file_overrides_only_what_it_names() {
        let cfg = Config::from_toml_str("[track]\npad_stiffness_n_per_m2 = 2e8\n", "t").unwrap();
        let mut expect = Config::default();
        expect.track.pad_stiffness_n_per_m2 = 2e8;
        assert_eq!(cfg, expect);
        let cfg = Config::from_toml_str("", "t").unwrap();
        assert_eq!(cfg, Config::default());
    }

    #[test]
    fn radii_replace_the_default_hertz_constant() {
        let cfg = Config::from_toml_str(
            "[contact]\nwheel_radius_m = 0.46\nrail_crown_radius_m = 0.3\n",
            "t",
        )
        .unwrap();
        assert_eq!(cfg.contact.hertz_constant_n_per_m1_5, None);
        let err = Config::from_toml_str(
            "[contact]\nwheel_radius_m = 0.46\nrail_crown_radius_m = 0.3\nhertz_constant_n_per_m1_5 = 1e11\n",
            "t",
        )
        .unwrap_err();
        assert!(err.to_string().contains("either"), "{err}");
    }

    #[test]
    fn the_engine_spellings_are_the_solver_enum_ones() {
        use declare::KeyValue;
        for text in Engine::CHOICES {
            let e: Engine = serde_json::from_str(&format!("\"{text}\"")).unwrap();
            assert_eq!(e.as_str(), *text);
            assert_eq!(e.tag(), Some(*text));
            assert_eq!(serde_json::to_string(&e).unwrap(), format!("\"{text}\""));
        }
        for text in ParametricState::CHOICES {
            let e: ParametricState = serde_json::from_str(&format!("\"{text}\"")).unwrap();
            assert_eq!(e.as_str(), *text);
            assert_eq!(e.tag(), Some(*text));
            assert_eq!(serde_json::to_string(&e).unwrap(), format!("\"{text}\""));
        }
    }

    #[test]
    fn bodies_in_a_file_replace_the_whole_default_list() {
        let text = "[wheelset]\ncontact_spacing_m = 1.4\n\
            [[wheelset.bodies]]\nrole = \"wheel\"\nposition_m = 0.41\nmass_kg = 300.0\ninertia_kg_m2 = 15.0\n\
            [[wheelset.bodies]]\nrole = \"wheel\"\nposition_m = 1.81\nmass_kg = 300.0\ninertia_kg_m2 = 15.0\n";
        let cfg = Config::from_toml_str(text, "t").unwrap();
        assert_eq!(cfg.wheelset.bodies.len(), 2);
        assert_eq!(cfg.wheelset.bodies[1].position_m, 1.81);
        let mut expect = Config::default();
        expect.wheelset.contact_spacing_m = 1.4;
        expect.wheelset.bodies = cfg.wheelset.bodies.clone();
        assert_eq!(cfg, expect);
        // a body names every key: there is no default body
        let e = Config::from_toml_str(
            "[[wheelset.bodies]]\nrole = \"wheel\"\nposition_m = 0.41\n",
            "t",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("mass_kg"), "{e}");
    }

    #[test]
    fn the_constant_alone_keeps_no_radii() {
        let cfg =
            Config::from_toml_str("[contact]\nhertz_constant_n_per_m1_5 = 1e11\n", "t").unwrap();
        assert_eq!(cfg.contact.hertz_constant_n_per_m1_5, Some(1e11));
        assert_eq!(cfg.contact.wheel_radius_m, None);
        // an elastic constant alone is geometry: the radii are then missing
        let e = Config::from_toml_str("[contact]\nyoung_modulus_pa = 2e11\n", "t")
            .unwrap_err()
            .to_string();
        assert!(e.contains("contact.wheel_radius_m is missing"), "{e}");
        // a per-key error is named with its path and unit
        let e = Config::from_toml_str("[wheelset]\n[[wheelset.bodies]]\nrole = \"wheel\"\nposition_m = 0.41\nmass_kg = -1.0\ninertia_kg_m2 = 15.0\n", "t")
            .unwrap_err()
            .to_string();
        assert_eq!(e, "wheelset.bodies[0].mass_kg = -1 kg must be > 0");
    }

    #[test]
    fn sweep_velocities_include_the_end() {
        let v = sweep_velocities(10.0, 100.0, 1.0).unwrap();
        assert_eq!(v.len(), 91);
        assert_eq!(v[90], 100.0);
        let v = sweep_velocities(10.0, 11.0, 0.1).unwrap();
        assert_eq!(v.len(), 11);
        assert_eq!(v[7], 10.7);
        assert!(sweep_velocities(10.0, 5.0, 1.0).is_err());
    }

    #[test]
    fn body_layout_rules() {
        let mut w = WheelsetParams::default();
        w.bodies[2].position_m = 0.74;
        let e = w.validate().unwrap_err();
        assert!(matches!(e, ParameterError::Inconsistent { .. }), "{e}");
        assert!(e.to_string().contains("asymmetric"), "{e}");
        let mut w = WheelsetParams::default();
        w.bodies[5].position_m = 2.3;
        let e = w.validate().unwrap_err();
        assert!(e.to_string().contains("outside the axle"), "{e}");
        let w = WheelsetParams {
            contact_spacing_m: 1.435,
            ..WheelsetParams::default()
        };
        let e = w.validate().unwrap_err();
        assert!(e.parameter() == "wheelset.contact_spacing_m", "{e}");
        let mut w = WheelsetParams::default();
        w.bodies[3].mass_kg = 88.0;
        assert!(w.validate().is_err());
    }
}
