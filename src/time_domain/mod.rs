//! The non-linear time-domain solver (docs/model.md §5).
//!
//! With the contact force piecewise linear between steps and the exact
//! convolution weights of [`crate::green`], the compression at step `n` is
//!
//! `delta_n = delta_0 + r_n - h_n - G_0 (Q_n - Q0)`,
//! `h_n = sum_{j<n} G_{n-j} (Q_j - Q0)`,
//!
//! with the combined kernel `G = w_wheel + w_rail` (the signs of
//! `z_w = -g_w * dQ` and `z_r = +g_r * dQ` folded in). The Hertz law
//! `Q_n = C_H max(delta_n, 0)^(3/2)` then leaves one scalar equation per step,
//! `delta + G_0 C_H delta^(3/2) = b`, solved by Newton's method from a point
//! where the residual is non-negative: the function is increasing and convex,
//! so the iterates decrease monotonically to the root; `b <= 0` is loss of
//! contact (`Q = 0`).
//!
//! The pieces:
//! - [`settings`]: what a run is asked to do and the rules that choose and
//!   check the time step and duration from the excitation and the contact
//!   resonance;
//! - [`march`]: the march itself, which sees the wheel/track system only
//!   through [`ContactResponse`] (instantaneous compliance, history, push,
//!   reset) and the excitation only through the roughness at the steps;
//! - [`run`]: the plan of a run ([`Solver`]: kernels and the fast
//!   convolution plan), the displacement recovery after the march (the rail
//!   displacement is one FFT convolution of the known force and
//!   `z_w = z_r + delta - delta_0 - r`), the analysis and the summary.

pub mod excited;
pub mod finite_track;
pub mod march;
pub mod moving_load;
pub mod periodic;
mod results;
pub mod run;
pub mod settings;

use serde::{Deserialize, Serialize};

pub use march::{
    march, ContactResponse, KernelResponse, MarchContact, MarchStats, MAX_NEWTON_ITERATIONS,
};
pub use moving_load::moving_load_from_rest;
pub use periodic::{balance_extrema, SmoothRail};
pub use run::{run, RunResult, RunSummary, Solver, TimeHistory, TransientResult};
pub use settings::{
    ResolvedRun, RunSettings, DEFAULT_STEPS_PER_CYCLE, DEFAULT_STEPS_PER_RESONANCE, MAX_STEPS,
    MIN_STEPS_PER_CYCLE, MIN_STEPS_PER_RESONANCE, STEADY_STOP_CYCLES,
};

/// Convolution engine of the time-domain march.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Engine {
    /// Exact blocked FFT convolution, O(N log^2 N).
    #[default]
    Fast,
    /// The direct O(N^2) sum (the reference).
    Direct,
}

impl Engine {
    /// The spelling in configuration files and on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            Engine::Fast => "fast",
            Engine::Direct => "direct",
        }
    }
}

/// How a run on the discretely supported track obtains its parametric
/// steady state (the same case on a smooth rail): the force extrema
/// `q_parametric_*`, the linearisation point of the frequency domain with
/// sidebands, and the part of the run's force at the corrugation frequency
/// that is not the corrugation response.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ParametricState {
    /// Harmonic balance of the Hertz law over the bay
    /// ([`crate::frequency::sidebands::balance_compliance`]): no second
    /// march. It agrees with the smooth-rail march within the registry's
    /// `*_parametric_balance_*` cases.
    #[default]
    HarmonicBalance,
    /// A second march of the same plan on a smooth rail: its time history
    /// is kept (the support-passing plot and the wear loop use it), and the
    /// corrugation response is the run less that march.
    SmoothMarch,
}

impl ParametricState {
    /// The spelling in configuration files.
    pub fn as_str(self) -> &'static str {
        match self {
            ParametricState::HarmonicBalance => "harmonic_balance",
            ParametricState::SmoothMarch => "smooth_march",
        }
    }
}

/// Names of the run's quantities in errors of the physics layer (the
/// configuration layer maps them to its keys).
pub mod names {
    /// Running speed.
    pub const VELOCITY: &str = crate::track::VELOCITY;
    /// Corrugation amplitude.
    pub const AMPLITUDE: &str = crate::excitation::AMPLITUDE;
    /// Corrugation wavelength.
    pub const WAVELENGTH: &str = crate::excitation::WAVELENGTH;
    /// Time step.
    pub const TIME_STEP: &str = "time step dt";
    /// Simulated time.
    pub const DURATION: &str = "duration";
    /// Steady-state tolerance.
    pub const STEADY_STATE_TOLERANCE: &str = "steady-state tolerance";
    /// Receptance harmonics kept on a periodic track.
    pub const TRACK_HARMONICS: &str = "track harmonics M";
    /// Accuracy of the harmonic truncation.
    pub const TRACK_HARMONICS_TOLERANCE: &str = "track harmonics tolerance";
}
