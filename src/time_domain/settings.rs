//! What a run is asked to do, and the rules that choose and check its time
//! step and duration (docs/model.md §5).
//!
//! The rules follow the excitation ([`Excitation`]): the time step resolves
//! its shortest wavelength at the running speed and the contact resonance;
//! a periodic excitation is marched over enough whole periods for the
//! steady state, a transient one over its extent plus the decay of the
//! slowest wheelset mode.

use serde::Serialize;

use super::names;
use super::{Engine, ParametricState};
use crate::error::{fmt_value, positive, Error, ParameterError};
use crate::excitation::{Excitation, HarmonicCorrugation};
use crate::system::System;

/// At least this many time steps per shortest excitation wavelength (per
/// corrugation cycle) are demanded (the refusal bound of the time step).
pub const MIN_STEPS_PER_CYCLE: f64 = 20.0;
/// At least this many time steps per period of the contact resonance (the
/// peak of the force transfer) are demanded.
pub const MIN_STEPS_PER_RESONANCE: f64 = 10.0;
/// Default steps per corrugation cycle (the discretisation error of the
/// force amplitude is `(2 pi / n)^2 / 12` times the resonant amplification:
/// 2e-4 for n = 128).
pub const DEFAULT_STEPS_PER_CYCLE: usize = 128;
/// Default steps per period of the contact resonance.
pub const DEFAULT_STEPS_PER_RESONANCE: f64 = 32.0;
/// A run with the automatic duration stops at the end of the first cycle
/// whose steady window (the cycles within the steady-state tolerance of it,
/// as the analysis finds them) holds this many whole cycles: the fewest the
/// analysis accepts ([`crate::analysis::MIN_STEADY_CYCLES`]), so the window
/// is bounded below by it and above by how far it can grow in one cycle (a
/// new last cycle nearer the earlier ones of a beating transient can take
/// in several at once; with 12 it grew from 8 to 24 at 84 m/s, with 8 it
/// holds 8 there and 11 at 30 m/s). The duration is then an upper limit; a
/// duration set by the user is marched in full.
pub const STEADY_STOP_CYCLES: usize = crate::analysis::MIN_STEADY_CYCLES;
/// Largest number of steps of one run.
pub const MAX_STEPS: usize = 1 << 22;
/// The default duration lets the slowest wheelset mode decay by this factor
/// before the steady window.
const TRANSIENT_DECAY: f64 = 1e-7;
/// Steady cycles the default duration adds after the transient.
const DEFAULT_STEADY_CYCLES: f64 = 40.0;
/// The slowest decay rate assumed for the default duration, 1/s (when the
/// wheelset is rigid the track alone decays much faster).
const MIN_DECAY_RATE: f64 = 1.0;

/// What one run is asked to do; unset values are chosen by [`RunSettings::resolve`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunSettings {
    /// Velocity, m/s.
    pub velocity: f64,
    /// Corrugation amplitude, m.
    pub amplitude: f64,
    /// Corrugation wavelength, m.
    pub wavelength: f64,
    /// Time step, s (None: automatic).
    pub time_step: Option<f64>,
    /// Duration, s (None: automatic).
    pub duration: Option<f64>,
    /// Convolution engine.
    pub engine: Engine,
    /// Steady-state tolerance relative to the dynamic force amplitude.
    pub steady_state_tolerance: f64,
    /// Receptance harmonics `M` kept on a periodic track (None: the
    /// smallest that meets `track_harmonics_tolerance`); unused on a
    /// continuous track.
    pub track_harmonics: Option<usize>,
    /// The accuracy the harmonics must reach: the left-out harmonics sum to
    /// at most this fraction of `|alpha_0|` (see
    /// [`crate::green::periodic::truncation_tails`]).
    pub track_harmonics_tolerance: f64,
    /// How the parametric steady state of a periodic track is obtained;
    /// unused on a continuous track.
    pub parametric_state: ParametricState,
}

impl RunSettings {
    /// The harmonic corrugation the settings describe.
    ///
    /// # Errors
    /// As [`HarmonicCorrugation::new`].
    pub fn corrugation(&self) -> Result<HarmonicCorrugation, ParameterError> {
        HarmonicCorrugation::new(self.amplitude, self.wavelength)
    }

    /// Checks the settings and chooses the time step and duration for the
    /// harmonic corrugation they describe (see [`Self::resolve_for`]).
    ///
    /// # Errors
    /// [`ParameterError`] naming the broken rule.
    pub fn resolve(&self, system: &System) -> Result<ResolvedRun, Error> {
        let corrugation = self.corrugation()?;
        self.resolve_for(system, &corrugation)
    }

    /// Checks the settings and chooses the time step and duration for the
    /// excitation `excitation` (the settings' own amplitude and wavelength
    /// are not used).
    ///
    /// Rules: `V` positive and below the track critical speed; with
    /// `T = lambda_min / V` (`lambda_min` the shortest wavelength of the
    /// excitation: the corrugation period for a sine) and `f_res` the
    /// frequency of the peak of `|dQ/r|` below 5 kHz (the contact
    /// resonance), the time step is at most `min(T / 20, 1 / (10 f_res))`;
    /// by default `P / n` with the integer `n = max(128, ceil(32 f_res T))`
    /// steps per `T` and a whole number of steps per period `P` of a
    /// periodic excitation. The duration of a periodic excitation must hold
    /// at least [`crate::analysis::MIN_STEADY_CYCLES`] + 1 periods, by
    /// default it lets the slowest wheelset mode decay by 1e-7
    /// (`16 / (zeta w_1)`) and adds 40 periods; a transient excitation is
    /// marched over its extent plus that decay. At most [`MAX_STEPS`] steps.
    ///
    /// # Errors
    /// [`ParameterError`] naming the broken rule (names of
    /// [`super::names`]).
    pub fn resolve_for(
        &self,
        system: &System,
        excitation: &dyn Excitation,
    ) -> Result<ResolvedRun, Error> {
        let v = positive(names::VELOCITY, self.velocity, "m/s")?;
        system.track().check_velocity(v)?;
        let tol = positive(
            names::STEADY_STATE_TOLERANCE,
            self.steady_state_tolerance,
            "",
        )?;
        let lambda = excitation.shortest_wavelength();
        let period = lambda / v;
        let f_exc = 1.0 / period;
        let periodic = system.track().periodic();
        // on a periodic track the steady state repeats over the common
        // period of the excitation and the support passing
        let spatial = match (excitation.spatial_period(), periodic) {
            (Some(p), Some(pt)) => Some(common_period(p, pt.spacing_m())?),
            (p, _) => p,
        };
        let repeat = spatial.map(|p| p / v);
        let harmonics = match periodic {
            None => None,
            Some(pt) => Some(resolve_harmonics(
                pt,
                v,
                self.track_harmonics,
                self.track_harmonics_tolerance,
            )?),
        };
        // the same for every wavelength at this velocity: computed once
        let f_res = system
            .memoized_contact_resonance(v, || crate::frequency::contact_resonance_hz(system, v))?;
        let dt_max = (period / MIN_STEPS_PER_CYCLE).min(1.0 / (MIN_STEPS_PER_RESONANCE * f_res));
        // the highest support-passing harmonic kept, M V / L, needs as many
        // steps per period as the corrugation
        let dt_max = match (periodic, harmonics) {
            (Some(pt), Some((m, _))) => {
                dt_max.min(pt.spacing_m() / (m as f64 * v * MIN_STEPS_PER_CYCLE))
            }
            _ => dt_max,
        };
        let dt = match self.time_step {
            Some(dt) => {
                positive(names::TIME_STEP, dt, "s")?;
                if dt > dt_max * (1.0 + 1e-12) {
                    return Err(ParameterError::TimeStepTooCoarse {
                        parameter: names::TIME_STEP.into(),
                        time_step: dt,
                        max_time_step: dt_max,
                        rule: match (periodic, harmonics) {
                            (Some(pt), Some((m, _))) => format!(
                                "at least {MIN_STEPS_PER_CYCLE} steps per corrugation cycle of {} s and per period of the highest kept support-passing harmonic M V / L = {} Hz (M = {m}), and {MIN_STEPS_PER_RESONANCE} per period of the {:.0} Hz contact resonance",
                                fmt_value(period),
                                fmt_value(m as f64 * v / pt.spacing_m()),
                                f_res
                            ),
                            _ => format!(
                                "at least {MIN_STEPS_PER_CYCLE} steps per corrugation cycle of {} s and {MIN_STEPS_PER_RESONANCE} per period of the {:.0} Hz contact resonance",
                                fmt_value(period),
                                f_res
                            ),
                        },
                    }
                    .into());
                }
                dt
            }
            None => {
                let n = (DEFAULT_STEPS_PER_CYCLE as f64)
                    .max((DEFAULT_STEPS_PER_RESONANCE * f_res * period).ceil())
                    .max((period / dt_max).ceil());
                match repeat {
                    // a whole number of steps per repeat period, at least n per T
                    Some(p) if p != period => p / (n * p / period).ceil(),
                    _ => period / n,
                }
            }
        };
        let decay = || decay_time(system);
        let duration = match (self.duration, repeat) {
            (Some(t), _) => positive(names::DURATION, t, "s")?,
            (None, Some(p)) => decay() + DEFAULT_STEADY_CYCLES * p,
            (None, None) => excitation.extent().unwrap_or(0.0) / v + decay(),
        };
        let steps = (duration / dt).round() as usize + 1;
        match repeat {
            Some(p) => {
                let min_cycles = crate::analysis::MIN_STEADY_CYCLES as f64 + 1.0;
                if duration < min_cycles * p {
                    return Err(ParameterError::DurationTooShort {
                        parameter: names::DURATION.into(),
                        duration,
                        reason: format!(
                            "it must hold at least {min_cycles} corrugation cycles of {} s, i.e. {} s",
                            fmt_value(p),
                            fmt_value(min_cycles * p)
                        ),
                    }
                    .into());
                }
            }
            None => {
                let pass = excitation.extent().unwrap_or(0.0) / v;
                if duration < pass {
                    return Err(ParameterError::DurationTooShort {
                        parameter: names::DURATION.into(),
                        duration,
                        reason: format!(
                            "the contact needs {} s to pass the excitation at {} m/s",
                            fmt_value(pass),
                            fmt_value(v)
                        ),
                    }
                    .into());
                }
            }
        }
        if steps > MAX_STEPS {
            return Err(ParameterError::Inconsistent {
                parameter: names::DURATION.into(),
                reason: format!(
                    "{} s at a time step of {} s is {steps} steps; at most {MAX_STEPS} are allowed",
                    fmt_value(duration),
                    fmt_value(dt)
                ),
            }
            .into());
        }
        Ok(ResolvedRun {
            velocity: v,
            amplitude: self.amplitude,
            wavelength: lambda,
            dt,
            steps,
            excitation_hz: f_exc,
            repeat_hz: repeat.map(|p| 1.0 / p),
            resonance_hz: f_res,
            engine: self.engine,
            steady_state_tolerance: tol,
            stop_after_cycles: match (self.duration, repeat) {
                (None, Some(_)) => Some(STEADY_STOP_CYCLES),
                _ => None,
            },
            track_harmonics: harmonics.map(|h| h.0),
            harmonics_truncation: harmonics.map(|h| h.1),
            parametric_state: self.parametric_state,
        })
    }
}

/// Largest number of bays in the common period of a periodic excitation and
/// the support passing (a longer common period makes the steady-state
/// analysis impractically long: choose a wavelength commensurate with the
/// spacing).
pub const MAX_COMMON_BAYS: u64 = 64;

/// Relative tolerance of the commensurability test of [`common_period`].
const COMMENSURATE_TOLERANCE: f64 = 1e-9;

/// The common period (m) of an excitation of spatial period `p` (m) and
/// supports at spacing `l` (m): the smallest `b l` (`b <= MAX_COMMON_BAYS`
/// bays) that is a whole number of periods to 1e-9 relative.
///
/// # Errors
/// [`ParameterError::Inconsistent`] naming the wavelength if there is none.
pub fn common_period(p: f64, l: f64) -> Result<f64, ParameterError> {
    for b in 1..=MAX_COMMON_BAYS {
        let len = b as f64 * l;
        let cycles = (len / p).round();
        if cycles >= 1.0 && (len - cycles * p).abs() <= COMMENSURATE_TOLERANCE * len {
            return Ok(len);
        }
    }
    Err(ParameterError::Inconsistent {
        parameter: names::WAVELENGTH.into(),
        reason: format!(
            "the excitation period of {} m and the support spacing of {} m have no common period within {MAX_COMMON_BAYS} bays: the steady state on the periodic track repeats only over a common period; choose a wavelength with a whole number of periods in a few bays (e.g. L / n or 2 L / n)",
            fmt_value(p),
            fmt_value(l)
        ),
    })
}

/// The harmonic count of a run on the periodic track `pt` at `v` (m/s):
/// the requested `m` (refused if its left-out tail exceeds `tol`) or the
/// smallest meeting `tol`; with the tail it leaves.
///
/// # Errors
/// [`ParameterError`] naming the harmonic count; errors of the probe.
pub fn resolve_harmonics(
    pt: &dyn crate::track::PeriodicTrack,
    v: f64,
    m: Option<usize>,
    tol: f64,
) -> Result<(usize, f64), Error> {
    use crate::green::periodic::{truncation_tails, MAX_AUTO_HARMONICS, TRUNCATION_PROBE};
    let tol = positive(names::TRACK_HARMONICS_TOLERANCE, tol, "")?;
    let max = crate::track::discrete::harmonics::MAX_HARMONICS;
    if let Some(m) = m {
        if m == 0 || m > max {
            return Err(ParameterError::OutOfRange {
                parameter: names::TRACK_HARMONICS.into(),
                value: m as f64,
                unit: "",
                min: 1.0,
                max: max as f64,
            }
            .into());
        }
    }
    let tails = truncation_tails(pt, v)?;
    let tail_of = |m: usize| if m >= TRUNCATION_PROBE { 0.0 } else { tails[m] };
    match m {
        Some(m) => {
            let t = tail_of(m);
            if t > tol {
                let enough = (m..=TRUNCATION_PROBE).find(|&k| tail_of(k) <= tol);
                return Err(ParameterError::Inconsistent {
                    parameter: names::TRACK_HARMONICS.into(),
                    reason: format!(
                        "M = {m} leaves out harmonics summing to {} of |alpha_0| at {} m/s, more than the stated accuracy {} ({}): {}",
                        fmt_value(t),
                        fmt_value(v),
                        fmt_value(tol),
                        names::TRACK_HARMONICS_TOLERANCE,
                        match enough {
                            Some(k) => format!("use M >= {k} or a looser accuracy"),
                            None => format!("no M up to {TRUNCATION_PROBE} reaches it; loosen the accuracy"),
                        }
                    ),
                }
                .into());
            }
            Ok((m, t))
        }
        None => match (1..=MAX_AUTO_HARMONICS).find(|&k| tail_of(k) <= tol) {
            Some(k) => Ok((k, tail_of(k))),
            None => Err(ParameterError::Inconsistent {
                parameter: names::TRACK_HARMONICS_TOLERANCE.into(),
                reason: format!(
                    "no M up to {MAX_AUTO_HARMONICS} meets the accuracy {} at {} m/s (M = {MAX_AUTO_HARMONICS} leaves {}): loosen it or set the harmonic count",
                    fmt_value(tol),
                    fmt_value(v),
                    fmt_value(tail_of(MAX_AUTO_HARMONICS))
                ),
            }
            .into()),
        },
    }
}

/// The time in which the slowest wheelset mode decays by 1e-7,
/// `16 / (zeta w_1)` s (for a rigid wheelset the floor rate of 1 1/s
/// applies): the transient a run must let pass when it is not stopped at
/// its steady state, and what a run needs for identities that hold only in
/// the limit (the mean force equal to `Q0` to 1e-9).
pub fn decay_time(system: &System) -> f64 {
    let modes = system.modes();
    let sigma = modes
        .modes()
        .iter()
        .skip(1)
        .map(|m| modes.damping_ratio() * m.omega())
        .fold(f64::INFINITY, f64::min)
        .max(MIN_DECAY_RATE);
    let sigma = if sigma.is_finite() { sigma } else { 100.0 };
    (-TRANSIENT_DECAY.ln()) / sigma
}

/// Settings after the defaults were chosen and every rule checked.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ResolvedRun {
    /// Velocity, m/s.
    pub velocity: f64,
    /// Corrugation amplitude of the settings, m.
    pub amplitude: f64,
    /// Shortest wavelength of the excitation (the corrugation wavelength), m.
    pub wavelength: f64,
    /// Time step, s.
    pub dt: f64,
    /// Number of steps (including `t = 0`); an upper limit when
    /// `stop_after_cycles` is set.
    pub steps: usize,
    /// `V / wavelength` (the corrugation frequency), Hz.
    pub excitation_hz: f64,
    /// Repeat frequency of a periodic excitation (1 / its period), Hz
    /// (`None`: transient).
    pub repeat_hz: Option<f64>,
    /// Contact resonance (peak of `|dQ/r|`), Hz.
    pub resonance_hz: f64,
    /// Convolution engine.
    #[serde(skip)]
    pub engine: Engine,
    /// Steady-state tolerance relative to the dynamic force amplitude.
    pub steady_state_tolerance: f64,
    /// Stop this many whole cycles into the steady state (`None`: march all
    /// `steps`).
    pub stop_after_cycles: Option<usize>,
    /// Receptance harmonics `M` on a periodic track (`None`: continuous).
    pub track_harmonics: Option<usize>,
    /// The left-out harmonics relative to `|alpha_0|` (`None`: continuous).
    pub harmonics_truncation: Option<f64>,
    /// How the parametric steady state of a periodic track is obtained.
    #[serde(skip)]
    pub parametric_state: ParametricState,
}

impl ResolvedRun {
    /// The roughness under the contact at the steps, `a sin(2 pi f t_n)`, m,
    /// for the corrugation of amplitude `amplitude` (m) and the run's
    /// wavelength.
    ///
    /// # Errors
    /// As [`HarmonicCorrugation::new`] (a negative or non-finite amplitude).
    pub fn roughness(&self, amplitude: f64) -> Result<Vec<f64>, ParameterError> {
        let c = HarmonicCorrugation::new(amplitude, self.wavelength)?;
        let mut out = vec![0.0; self.steps];
        c.sample(self.velocity, self.dt, &mut out);
        Ok(out)
    }
}
