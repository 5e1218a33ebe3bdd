//! The `[excitation]` section: the roughness under the contact and the
//! running speed of a single run, a tagged choice `kind` (docs/model.md §7,
//! §12). Today's keys (`amplitude_m`, `wavelength_m`) are the `harmonic`
//! kind, the default; the other kinds add their keys, tagged with `.when`.
//!
//! File paths (`profile_file`, a spectrum file) are read relative to the
//! working directory.

use super::declare::{choice, comment, number, section, Section};
use super::ContactParams;
use crate::error::{fmt_value, Error, ParameterError};
use crate::excitation::{
    BandSpectrum, ContactFilter, CosineBump, DippedJoint, Excitation, Harmonic,
    HarmonicCorrugation, Harmonics, Profile, ProfileMode, RandomProfile, WheelFlat,
};

choice! {
    /// The kind of excitation (docs/model.md §12).
    #[derive(Default)]
    pub enum ExcitationKind {
        /// `r = a sin(2 pi x / lambda)` (amplitude_m, wavelength_m).
        #[default]
        Harmonic = "harmonic",
        /// A sum of sines (`[[excitation.harmonics]]`).
        Harmonics = "harmonics",
        /// A measured profile (profile_file).
        Profile = "profile",
        /// A random-phase realisation of a band spectrum.
        Spectrum = "spectrum",
        /// A rounded wheel flat recurring each revolution.
        WheelFlat = "wheel_flat",
        /// A dipped joint.
        DippedJoint = "dipped_joint",
        /// A single cosine bump (or dip, negative height).
        Bump = "bump",
    }
}

choice! {
    /// The contact filter (docs/model.md §12).
    #[derive(Default)]
    pub enum ContactFilterKind {
        /// No filter.
        #[default]
        None = "none",
        /// `2 J_1(ka)/(ka)`, `a` the Hertz semi-axis along the rail.
        Hertz1d = "hertz_1d",
        /// The tabulated CNOSSOS-EU filters.
        Cnossos = "cnossos",
    }
}

choice! {
    /// How a measured profile is run.
    #[derive(Default)]
    pub enum ProfileRepeat {
        /// Repeated with the period of its samples.
        #[default]
        Periodic = "periodic",
        /// Once, after the lead-in.
        SinglePass = "single_pass",
    }
}

/// The built-in spectrum names.
pub const BUILT_IN_SPECTRA: [&str; 2] = ["iso3095_2013", "cnossos_rail_average"];
/// The default wheel radius of the contact filters and the flat, m (the
/// paper's wheel, docs/model.md §9).
pub const DEFAULT_WHEEL_RADIUS_M: f64 = 0.46;
/// The default transverse rail-crown radius of the Hertz filter, m.
pub const DEFAULT_RAIL_CROWN_RADIUS_M: f64 = 0.30;

section! {
    /// `[[excitation.harmonics]]`: one sine of a sum of harmonics.
    pub struct HarmonicParams in "excitation.harmonics", every key required {
        /// Amplitude, m.
        amplitude_m: f64 => number("m", 0.0, 1e-2,
            "amplitude of one harmonic", "none (required)"),
        /// Wavelength, m.
        wavelength_m: f64 => number("m", 1e-3, 10.0,
            "wavelength of one harmonic", "none (required)"),
        /// Phase, rad.
        phase_rad: f64 => number("rad", 0.0, std::f64::consts::TAU,
            "phase of one harmonic, r = a sin(2 pi x / lambda + phase)", "none (required)"),
    }
}

section! {
    /// `[excitation]`: the roughness under the contact and the running
    /// speed of a single run (docs/model.md §7, §12).
    pub struct ExcitationParams in "excitation",
        about "roughness r(x) under the contact (height of the rail surface, positive up) and the running speed" {
        /// The kind of excitation.
        kind: ExcitationKind = ExcitationKind::Harmonic => comment(
            "excitation kind: \"harmonic\" (amplitude_m, wavelength_m), \"harmonics\" ([[excitation.harmonics]]),\n\"profile\" (a CSV file x_m, r_m), \"spectrum\" (a random profile of a 1/3-octave band spectrum),\n\"wheel_flat\", \"dipped_joint\" or \"bump\" (docs/model.md §12); default: harmonic"),
        /// Corrugation amplitude `a`, m.
        amplitude_m: f64 = 30e-6 => number("m", 1e-9, 1e-2,
            "corrugation amplitude a in r(x) = a sin(2 pi x / lambda) (half the peak-to-peak height)",
            "paper: 30 um"),
        /// Corrugation wavelength `lambda`, m.
        wavelength_m: f64 = 0.08 => number("m", 1e-3, 10.0,
            "corrugation wavelength lambda",
            "paper: 80 mm"),
        /// Running speed `V` of a single run, m/s.
        velocity_m_per_s: f64 = 84.0 => number("m/s", 0.1, 1e3,
            "running speed V of a single run (`wheelrail run`)",
            "paper: 84 m/s, the critical velocity"),
        /// The harmonics of a sum.
        harmonics: Vec<HarmonicParams> = Vec::new() => comment(
            "the sines of kind = \"harmonics\": [[excitation.harmonics]] with amplitude_m, wavelength_m, phase_rad")
            .when("kind", "harmonics"),
        /// The profile file (CSV `x_m, r_m`).
        profile_file: String = "profile.csv".to_string() => comment(
            "CSV file of the measured profile: one sample `x_m, r_m` a line (m, x strictly increasing),\nlines starting with # and a header line are skipped; interpolated linearly")
            .when("kind", "profile"),
        /// How the profile is run.
        profile_repeat: ProfileRepeat = ProfileRepeat::Periodic => comment(
            "\"periodic\" (repeated with the period x_last - x_first) or \"single_pass\" (once after lead_in_m)")
            .when("kind", "profile"),
        /// Lead-in of a single-pass profile or a spectrum realisation, m.
        lead_in_m: f64 = 2.0 => number("m", 0.0, 1e3,
            "lead-in of a single-pass profile or a spectrum realisation: the roughness rises from 0 along a raised cosine over it",
            "2 m"),
        /// The band spectrum: a built-in name or a CSV file.
        spectrum: String = "iso3095_2013".to_string() => comment(
            "band spectrum: \"iso3095_2013\" (EN ISO 3095:2013 rail roughness limit), \"cnossos_rail_average\"\n(CNOSSOS-EU average-network rail) or a CSV file `wavelength_m, level_db` (1/3-octave band centres\nfrom long to short, dB re 1 um)")
            .when("kind", "spectrum"),
        /// Added to every band level, dB.
        level_offset_db: f64 = 0.0 => number("dB", -100.0, 100.0,
            "added to every band of the spectrum",
            "0 dB")
            .when("kind", "spectrum"),
        /// Seed of the random phases.
        seed: f64 = 1.0 => number("", 1.0, 9.007_199_254_740_992e15,
            "seed of the random phases (an integer; ChaCha20, docs/model.md §12)",
            "1")
            .when("kind", "spectrum"),
        /// Length of the realisation, m.
        length_m: f64 = 20.0 => number("m", 0.1, 1e4,
            "length of the random realisation (analysed after the lead-in)",
            "20 m")
            .when("kind", "spectrum"),
        /// Shortest realised wavelength, m.
        min_wavelength_m: f64 = 0.01 => number("m", 1e-4, 10.0,
            "shortest wavelength of the realisation (sets the time step)",
            "10 mm: 9 kHz at 90 m/s")
            .when("kind", "spectrum"),
        /// Longest realised wavelength, m.
        max_wavelength_m: f64 = 1.0 => number("m", 1e-3, 1e3,
            "longest wavelength of the realisation",
            "1 m")
            .when("kind", "spectrum"),
        /// The contact filter.
        contact_filter: ContactFilterKind = ContactFilterKind::None => comment(
            "contact filter of a profile or spectrum: \"none\", \"hertz_1d\" (2 J1(ka)/(ka), a the Hertz semi-axis\nalong the rail at Q0) or \"cnossos\" (the CNOSSOS-EU tables by wheel load and diameter); default: none"),
        /// Semi-axis of the contact patch along the rail, m.
        contact_semi_axis_m: Option<f64> = None => number("m", 1e-4, 0.1,
            "semi-axis a of the contact patch along the rail for hertz_1d",
            "from contact.wheel_radius_m and rail_crown_radius_m at Q0 (0.46 m and 0.30 m if unset)")
            .automatic(),
        /// Wheel radius of a flat and of the CNOSSOS filter, m.
        wheel_radius_m: Option<f64> = None => number("m", 0.05, 5.0,
            "wheel radius of a flat and of the cnossos filter",
            "contact.wheel_radius_m, else 0.46 m")
            .automatic(),
        /// Depth of a wheel flat, m.
        flat_depth_m: Option<f64> = None => number("m", 1e-6, 0.1,
            "depth d of a rounded wheel flat of length 4 sqrt(R d) (give this or flat_length_m)",
            "1 mm")
            .example(1e-3)
            .when("kind", "wheel_flat"),
        /// Length of a wheel flat, m.
        flat_length_m: Option<f64> = None => number("m", 1e-3, 1.0,
            "length of a rounded wheel flat (give this or flat_depth_m)",
            "unset")
            .example(0.0858)
            .when("kind", "wheel_flat"),
        /// Wheel revolutions run over a flat.
        revolutions: f64 = 3.0 => number("", 1.0, 1e3,
            "wheel revolutions over which a flat recurs (an integer)",
            "3")
            .when("kind", "wheel_flat"),
        /// Total dip angle of a joint, rad.
        dip_angle_rad: Option<f64> = None => number("rad", 1e-5, 0.1,
            "total dip angle 2 alpha of a dipped joint (give this or dip_depth_m)",
            "10 mrad")
            .example(0.01)
            .when("kind", "dipped_joint"),
        /// Depth of a joint, m.
        dip_depth_m: Option<f64> = None => number("m", 1e-6, 0.05,
            "depth h of a dipped joint (give this or dip_angle_rad)",
            "unset")
            .example(2.5e-3)
            .when("kind", "dipped_joint"),
        /// Ramp length of a joint, m.
        ramp_length_m: f64 = 0.5 => number("m", 0.01, 10.0,
            "length l of each ramp of a dipped joint",
            "0.5 m")
            .when("kind", "dipped_joint"),
        /// Height of a bump (negative: a dip), m.
        bump_height_m: f64 = 1e-4 => number("m", -1e-2, 1e-2,
            "height of a single cosine bump (negative: a dip), r = (d/2)(1 - cos(2 pi s / l))",
            "0.1 mm")
            .when("kind", "bump"),
        /// Length of a bump, m.
        bump_length_m: f64 = 0.1 => number("m", 1e-3, 10.0,
            "length l of a single cosine bump or dip",
            "0.1 m")
            .when("kind", "bump"),
        /// Where a discrete defect starts, m.
        start_m: f64 = 1.0 => number("m", 0.0, 1e3,
            "distance run before a wheel flat, dipped joint or bump",
            "1 m"),
    }
}

/// A CSV file's rows of two numbers: `(line number, a, b)`, skipping
/// empty lines, `#` comments and a non-numeric first data line (a header).
///
/// # Errors
/// [`Error::Config`] naming `path:line` for a row that is not two numbers.
pub fn read_pairs(path: &str) -> Result<Vec<(usize, f64, f64)>, Error> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::Config(format!("{path}: {e}")))?;
    let mut out = Vec::new();
    let mut first = true;
    for (i, line) in text.lines().enumerate() {
        let l = line.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = l.split([',', ';', '\t']).map(str::trim).collect();
        let nums: Vec<Option<f64>> = cells.iter().map(|c| c.parse::<f64>().ok()).collect();
        if first && nums.iter().all(Option::is_none) {
            first = false;
            continue;
        }
        first = false;
        match nums.as_slice() {
            [Some(a), Some(b)] => out.push((i + 1, *a, *b)),
            _ => {
                return Err(Error::Config(format!(
                    "{path}:{}: expected two numbers separated by a comma, got `{l}`",
                    i + 1
                )))
            }
        }
    }
    if out.is_empty() {
        return Err(Error::Config(format!("{path}: no data rows")));
    }
    Ok(out)
}

impl ExcitationParams {
    /// Checks every key against its range and the rules of the kinds.
    ///
    /// # Errors
    /// The first [`ParameterError`] found.
    pub fn validate(&self) -> Result<(), ParameterError> {
        self.check_values(Self::SPEC.name)?;
        let integer = |name: &str, x: f64| {
            if x.fract() != 0.0 {
                return Err(ParameterError::Inconsistent {
                    parameter: format!("excitation.{name}"),
                    reason: format!("{} must be an integer", fmt_value(x)),
                });
            }
            Ok(())
        };
        integer("seed", self.seed)?;
        integer("revolutions", self.revolutions)?;
        match self.kind {
            ExcitationKind::WheelFlat
                if self.flat_depth_m.is_some() == self.flat_length_m.is_some() =>
            {
                return Err(ParameterError::Inconsistent {
                    parameter: "excitation.flat_depth_m".into(),
                    reason: "a wheel flat needs exactly one of flat_depth_m and flat_length_m"
                        .into(),
                });
            }
            ExcitationKind::DippedJoint
                if self.dip_angle_rad.is_some() == self.dip_depth_m.is_some() =>
            {
                return Err(ParameterError::Inconsistent {
                    parameter: "excitation.dip_angle_rad".into(),
                    reason: "a dipped joint needs exactly one of dip_angle_rad and dip_depth_m"
                        .into(),
                });
            }
            ExcitationKind::Harmonics if self.harmonics.is_empty() => {
                return Err(ParameterError::Missing {
                    parameter: "excitation.harmonics".into(),
                    reason: "kind = \"harmonics\" needs at least one [[excitation.harmonics]]"
                        .into(),
                });
            }
            _ => {}
        }
        Ok(())
    }

    /// The wheel radius of the flat and the filters, m.
    pub fn wheel_radius(&self, contact: &ContactParams) -> f64 {
        self.wheel_radius_m
            .or(contact.wheel_radius_m)
            .unwrap_or(DEFAULT_WHEEL_RADIUS_M)
    }

    /// The contact filter of the section at the static load of `contact`.
    ///
    /// # Errors
    /// [`ParameterError`] from the filter's constructor.
    pub fn filter(&self, contact: &ContactParams) -> Result<ContactFilter, ParameterError> {
        let q0 = contact.static_load_n;
        match self.contact_filter {
            ContactFilterKind::None => Ok(ContactFilter::None),
            ContactFilterKind::Hertz1d => {
                let a = match self.contact_semi_axis_m {
                    Some(a) => a,
                    None => crate::excitation::contact_filter::hertz_semi_axis_along_rail(
                        contact.wheel_radius_m.unwrap_or(DEFAULT_WHEEL_RADIUS_M),
                        contact
                            .rail_crown_radius_m
                            .unwrap_or(DEFAULT_RAIL_CROWN_RADIUS_M),
                        contact
                            .young_modulus_pa
                            .unwrap_or(super::STEEL_YOUNG_MODULUS_PA),
                        contact.poisson_ratio.unwrap_or(super::STEEL_POISSON_RATIO),
                        q0,
                    )?,
                };
                ContactFilter::hertz_1d(a)
            }
            ContactFilterKind::Cnossos => {
                ContactFilter::cnossos(q0, 2.0 * self.wheel_radius(contact))
            }
        }
    }

    /// The band spectrum of `spectrum` (a built-in name or a file) with
    /// `level_offset_db` added.
    ///
    /// # Errors
    /// [`Error::Config`] for an unreadable file or a bad row (naming its
    /// line), [`Error::Parameter`] for bad bands (naming the line).
    pub fn band_spectrum(&self) -> Result<BandSpectrum, Error> {
        let s = match self.spectrum.as_str() {
            "iso3095_2013" => BandSpectrum::iso3095_2013(),
            "cnossos_rail_average" => BandSpectrum::cnossos_rail_average(),
            path => {
                let rows = read_pairs(path)?;
                let bands: Vec<(f64, f64)> = rows.iter().map(|r| (r.1, r.2)).collect();
                let what = |j: usize| format!("{path}:{}", rows[j.min(rows.len() - 1)].0);
                BandSpectrum::new(&bands, &what)?
            }
        };
        Ok(s.offset(self.level_offset_db))
    }

    /// The excitation the section describes; `contact` gives the static
    /// load and the wheel geometry of the filters and the flat.
    ///
    /// # Errors
    /// As the constructors of the kinds and the file readers.
    pub fn model(&self, contact: &ContactParams) -> Result<Box<dyn Excitation>, Error> {
        Ok(match self.kind {
            ExcitationKind::Harmonic => Box::new(
                HarmonicCorrugation::new(self.amplitude_m, self.wavelength_m)
                    .map_err(super::keyed_parameter)?,
            ),
            ExcitationKind::Harmonics => Box::new(Harmonics::new(
                self.harmonics
                    .iter()
                    .map(|h| Harmonic {
                        amplitude_m: h.amplitude_m,
                        wavelength_m: h.wavelength_m,
                        phase_rad: h.phase_rad,
                    })
                    .collect(),
            )?),
            ExcitationKind::Profile => {
                let path = self.profile_file.as_str();
                let rows = read_pairs(path)?;
                let what = |j: usize| format!("{path}:{}", rows[j.min(rows.len() - 1)].0);
                let mode = match self.profile_repeat {
                    ProfileRepeat::Periodic => ProfileMode::Periodic,
                    ProfileRepeat::SinglePass => ProfileMode::SinglePass {
                        lead_in_m: self.lead_in_m,
                    },
                };
                let filter = self.filter(contact)?;
                let (x, mut r): (Vec<f64>, Vec<f64>) = rows.iter().map(|r| (r.1, r.2)).unzip();
                if filter != ContactFilter::None {
                    r = filter_samples(&x, &r, &filter);
                }
                Box::new(Profile::new(x, r, mode, &what)?)
            }
            ExcitationKind::Spectrum => Box::new(self.random_profile(contact)?),
            ExcitationKind::WheelFlat => {
                let r = self.wheel_radius(contact);
                let n = self.revolutions as usize;
                Box::new(match (self.flat_depth_m, self.flat_length_m) {
                    (Some(d), _) => WheelFlat::from_depth(d, r, self.start_m, n)?,
                    (None, Some(l)) => WheelFlat::from_length(l, r, self.start_m, n)?,
                    (None, None) => {
                        return Err(ParameterError::Missing {
                            parameter: "excitation.flat_depth_m".into(),
                            reason: "give flat_depth_m or flat_length_m".into(),
                        }
                        .into())
                    }
                })
            }
            ExcitationKind::DippedJoint => Box::new(match (self.dip_angle_rad, self.dip_depth_m) {
                (Some(a), _) => DippedJoint::from_angle(a, self.ramp_length_m, self.start_m)?,
                (None, Some(h)) => DippedJoint::from_depth(h, self.ramp_length_m, self.start_m)?,
                (None, None) => {
                    return Err(ParameterError::Missing {
                        parameter: "excitation.dip_angle_rad".into(),
                        reason: "give dip_angle_rad or dip_depth_m".into(),
                    }
                    .into())
                }
            }),
            ExcitationKind::Bump => Box::new(
                CosineBump::new(self.bump_height_m, self.bump_length_m, self.start_m).map_err(
                    |e| {
                        let key = match e.parameter() {
                            crate::excitation::BUMP_DEPTH => "excitation.bump_height_m",
                            crate::excitation::BUMP_LENGTH => "excitation.bump_length_m",
                            _ => "excitation.start_m",
                        };
                        e.with_parameter(key)
                    },
                )?,
            ),
        })
    }

    /// The random profile of kind `spectrum`.
    ///
    /// # Errors
    /// As [`Self::band_spectrum`] and [`RandomProfile::new`].
    pub fn random_profile(&self, contact: &ContactParams) -> Result<RandomProfile, Error> {
        Ok(RandomProfile::new(
            &self.band_spectrum()?,
            &self.filter(contact)?,
            self.length_m,
            self.min_wavelength_m,
            self.max_wavelength_m,
            self.lead_in_m,
            self.seed as u64,
        )?)
    }
}

/// A measured profile filtered by the contact filter: the profile
/// resampled on a uniform grid of its smallest spacing (linearly), filtered
/// by FFT with `|H(k)|` (zero phase, periodic over the span) and sampled back
/// at the original `x`.
fn filter_samples(x: &[f64], r: &[f64], filter: &ContactFilter) -> Vec<f64> {
    let n = x.len();
    let span = x[n - 1] - x[0];
    let dx = x
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min)
        .max(span / (1 << 22) as f64);
    let m = ((span / dx).ceil() as usize).max(2);
    let interp = |s: f64| {
        let j = x.partition_point(|&v| v <= s).clamp(1, n - 1) - 1;
        let t = ((s - x[j]) / (x[j + 1] - x[j])).clamp(0.0, 1.0);
        r[j] + t * (r[j + 1] - r[j])
    };
    let h = span / m as f64;
    let mut planner = realfft::RealFftPlanner::<f64>::new();
    let fwd = planner.plan_fft_forward(m);
    let inv = planner.plan_fft_inverse(m);
    let mut g: Vec<f64> = (0..m).map(|j| interp(x[0] + j as f64 * h)).collect();
    let mut spec = fwd.make_output_vec();
    if fwd.process(&mut g, &mut spec).is_err() {
        return r.to_vec();
    }
    let dk = 2.0 * std::f64::consts::PI / span;
    for (i, c) in spec.iter_mut().enumerate() {
        *c *= filter.amplitude(i as f64 * dk) / m as f64;
    }
    spec[0].im = 0.0;
    if m.is_multiple_of(2) {
        spec[m / 2].im = 0.0;
    }
    let mut out = inv.make_output_vec();
    if inv.process(&mut spec, &mut out).is_err() {
        return r.to_vec();
    }
    x.iter()
        .map(|&s| {
            let u = ((s - x[0]) / h).min((m - 1) as f64);
            let j = u.floor() as usize;
            let t = u - j as f64;
            out[j] + t * (out[(j + 1) % m] - out[j])
        })
        .collect()
}
