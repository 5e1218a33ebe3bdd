//! The non-linear run on a long finite-element track (docs/verification.md
//! §11): the independent check of the march on the periodic track. The
//! wheelset is the same modal model (its Green's function by the exact
//! weights); the track is the finite-element rail on its supports marched
//! by Newmark's rule ([`FiniteElementMarch`]) instead of the moving-contact
//! kernels; the Hertz law is solved by the same scalar Newton step, so the
//! two runs differ only in the track's time-domain method.
//!
//! The run starts at rest in the static equilibrium under `Q0` with the
//! contact at `x0`, moves at `V` from the first step, and the roughness is
//! switched on over a ramp (`sin^2`), so that the start hardly excites
//! the wheelset; the comparison reads a window well after the start and
//! far from the rail's ends.

use super::march::{march, ContactResponse, MarchContact, MarchStats};
use crate::convolution::{
    CausalConvolution, ConvolutionError, FastConvolution, FastConvolutionPlan,
};
use crate::error::{Error, NumericalError, ParameterError};
use crate::excitation::Excitation;
use crate::green::wheel_weights;
use crate::system::System;
use crate::track::fe_march::FiniteElementMarch;
use crate::track::finite_element::FiniteElementTrack;

/// Settings of a run on the finite-element track.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FiniteTrackSettings {
    /// Velocity, m/s.
    pub velocity: f64,
    /// Time step, s.
    pub dt: f64,
    /// Contact position at the first step, m (from the middle support).
    pub start_m: f64,
    /// Steps.
    pub steps: usize,
    /// Length over which the roughness is switched on, m.
    pub ramp_m: f64,
}

/// The histories of a run on the finite-element track.
#[derive(Debug, Clone)]
pub struct FiniteTrackRun {
    /// Contact position of each step, m.
    pub x_m: Vec<f64>,
    /// Contact force, N.
    pub q: Vec<f64>,
    /// Rail deflection at the contact from the static state at the start, m.
    pub z_rail: Vec<f64>,
    /// March statistics.
    pub stats: MarchStats,
}

/// The contact response of the wheel (its kernel) on the finite-element
/// track (Newmark): `compliance = w_0 + c_n`, `history = h_w + z_pred +
/// c_n Q0 - z_ref`.
struct FiniteTrackResponse<'a> {
    wheel: FastConvolution<'a>,
    w0: f64,
    fe: FiniteElementMarch,
    /// The static state at the start (for [`ContactResponse::reset`]).
    initial: (FiniteElementMarch, (f64, f64)),
    settings: FiniteTrackSettings,
    q_ref: f64,
    z_ref: f64,
    /// `(z_pred, c)` of the current step.
    next: (f64, f64),
    z_rail: Vec<f64>,
    n: usize,
}

impl FiniteTrackResponse<'_> {
    fn position(&self, n: usize) -> f64 {
        self.settings.start_m + self.settings.velocity * self.settings.dt * n as f64
    }
}

impl ContactResponse for FiniteTrackResponse<'_> {
    fn compliance(&self, _n: usize) -> f64 {
        self.w0 + self.next.1
    }

    fn history(&self) -> f64 {
        self.wheel.history() + self.next.0 + self.next.1 * self.q_ref - self.z_ref
    }

    fn push(&mut self, dq: f64) -> Result<(), ConvolutionError> {
        self.wheel.push(dq)?;
        let q = self.q_ref + dq;
        // step 0 is the static state (its drive is 0, so dq = 0 there)
        if self.n > 0 {
            self.fe.commit(q);
        }
        self.z_rail.push(self.next.0 + self.next.1 * q - self.z_ref);
        self.n += 1;
        // the path was checked against the rail before the march
        self.next = self
            .fe
            .predict(self.position(self.n))
            .unwrap_or((f64::NAN, f64::NAN));
        Ok(())
    }

    fn len(&self) -> usize {
        self.n
    }

    fn reset(&mut self) {
        self.wheel.reset();
        self.fe = self.initial.0.clone();
        self.next = self.initial.1;
        self.n = 0;
        self.z_rail.clear();
    }
}

/// The non-linear run of `system`'s wheelset and contact over `track` under
/// the roughness of `excitation` (at the absolute position `x`).
///
/// # Errors
/// [`ParameterError`] for a path outside the rail, a bad step or ramp;
/// errors of the march.
pub fn finite_track_run(
    system: &System,
    track: &FiniteElementTrack,
    excitation: &dyn Excitation,
    s: &FiniteTrackSettings,
) -> Result<FiniteTrackRun, Error> {
    if !(s.velocity > 0.0 && s.dt > 0.0 && s.ramp_m > 0.0 && s.steps >= 2) {
        return Err(ParameterError::Inconsistent {
            parameter: "finite-element track run".into(),
            reason: "the velocity, time step and ramp must be > 0, the steps >= 2".into(),
        }
        .into());
    }
    let x_end = s.start_m + s.velocity * s.dt * s.steps as f64;
    let half = track.half_length_m();
    if !(s.start_m > -half && x_end < half) {
        return Err(ParameterError::Inconsistent {
            parameter: "finite-element track run".into(),
            reason: format!(
                "the contact path {}..{x_end} m leaves the rail (+-{half} m)",
                s.start_m
            ),
        }
        .into());
    }
    let contact = MarchContact::about_static_load(system.contact());
    let w = wheel_weights(system.modes(), s.dt, s.steps);
    let plan = FastConvolutionPlan::new(&w, s.steps).map_err(|e| NumericalError::CheckFailed {
        what: "fast convolution plan",
        detail: e.to_string(),
    })?;
    let mut fe = FiniteElementMarch::new(track, s.dt)?;
    let z_ref = fe.start_static(s.start_m, contact.q_ref)?;
    // step 0: the static compliance, with the history 0 at Q0
    let c0 = {
        let mut probe = fe.clone();
        probe.start_static(s.start_m, 1.0)?
    };
    let next = (z_ref - c0 * contact.q_ref, c0);
    let mut resp = FiniteTrackResponse {
        wheel: FastConvolution::new(&plan),
        w0: w[0],
        initial: (fe.clone(), next),
        fe,
        settings: *s,
        q_ref: contact.q_ref,
        z_ref,
        next,
        z_rail: Vec::with_capacity(s.steps),
        n: 0,
    };
    let x_m: Vec<f64> = (0..s.steps).map(|n| resp.position(n)).collect();
    let drive: Vec<f64> = x_m
        .iter()
        .map(|&x| {
            let r = ((x - s.start_m) / s.ramp_m).min(1.0);
            let ramp = (0.5 * std::f64::consts::PI * r).sin().powi(2);
            ramp * excitation.roughness(x)
        })
        .collect();
    let mut q = vec![0.0; s.steps];
    let mut delta = vec![0.0; s.steps];
    let stats = march(&mut resp, contact, &drive, s.dt, &mut q, &mut delta)?;
    Ok(FiniteTrackRun {
        x_m,
        q,
        z_rail: resp.z_rail,
        stats,
    })
}
