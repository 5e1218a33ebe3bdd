//! The verification case of a moving constant load (docs/verification.md
//! §1): a rigid wheel rolling onto the rail from the unloaded state.

use super::march::{march, KernelResponse, MarchContact};
use super::Engine;
use crate::contact::Contact;
use crate::convolution::{
    causal_convolution_full, DirectConvolution, FastConvolution, FastConvolutionPlan,
};
use crate::error::{Error, NumericalError};
use crate::green::{GreenOptions, Kernels};
use crate::track::Track;
use crate::wheelset::WheelsetModes;

/// A rigid wheel of mass `M` (kg) rolling at `v` (m/s) on a track `T`,
/// starting unloaded on the rail (`delta = 0`), under a load on the wheel
/// that rises from 0 to `P` (N) along a smooth step of degree 7 over `ramp`
/// s (0: a step at `t = 0`) and stays constant: the contact force and rail displacement
/// histories. The verification case of a moving constant load (docs/verification.md §1):
/// the rail deflection settles on `P alpha_r(0, V)`.
///
/// # Errors
/// As [`Kernels::new`] and [`march`].
#[allow(clippy::too_many_arguments)]
pub fn moving_load_from_rest(
    track: &dyn Track,
    wheel_mass: f64,
    load: f64,
    ramp: f64,
    contact: &Contact,
    v: f64,
    dt: f64,
    steps: usize,
    engine: Engine,
) -> Result<(Vec<f64>, Vec<f64>), Error> {
    // one wheel of mass M on one rail: the rigid "wheelset" of mass 2M
    // (the receptance convention is per pair of wheel forces)
    let modes = WheelsetModes::rigid(2.0 * wheel_mass);
    let kernels = Kernels::new(&modes, track, v, dt, steps, &GreenOptions::default())?;
    // the load P(t) = P s(t / ramp) on the wheel, s(x) = 35x^4 - 84x^5 + 70x^6 - 20x^7
    // (smooth step, continuous to the third derivative: it hardly excites the
    // wheel's bounce); z_w gains int_0^t g_w(t - u) P(u) du with g_w = t / M
    // for one wheel of mass M, in closed form:
    // t <= ramp: P ramp^2 [x S1(x) - S2(x)] / M, x = t / ramp, S1 = int s, S2 = int x s;
    // t > ramp: [P ramp (t S1(1) - ramp S2(1)) + P (t - ramp)^2 / 2] / M
    let s1 = |x: f64| x.powi(5) * (7.0 + x * (-14.0 + x * (10.0 - 2.5 * x)));
    let s2 = |x: f64| x.powi(6) * (35.0 / 6.0 + x * (-12.0 + x * (8.75 - 20.0 / 9.0 * x)));
    let drive: Vec<f64> = (0..steps)
        .map(|i| {
            let t = i as f64 * dt;
            if ramp <= 0.0 {
                load * t * t / (2.0 * wheel_mass)
            } else if t <= ramp {
                let x = t / ramp;
                load * ramp * ramp * (x * s1(x) - s2(x)) / wheel_mass
            } else {
                (load * ramp * (t * s1(1.0) - ramp * s2(1.0)) + 0.5 * load * (t - ramp).powi(2))
                    / wheel_mass
            }
        })
        .collect();
    let mc = MarchContact {
        c_h: contact.hertz_constant(),
        q_ref: 0.0,
        delta_ref: 0.0,
    };
    let mut q = vec![0.0; steps];
    let mut delta = vec![0.0; steps];
    let g = &kernels.combined;
    match engine {
        Engine::Fast => {
            let plan =
                FastConvolutionPlan::new(g, steps).map_err(|e| NumericalError::CheckFailed {
                    what: "fast convolution plan",
                    detail: e.to_string(),
                })?;
            let mut resp = KernelResponse::new(FastConvolution::new(&plan), g[0]);
            march(&mut resp, mc, &drive, dt, &mut q, &mut delta)?;
        }
        Engine::Direct => {
            let e = DirectConvolution::new(g, steps).map_err(|e| NumericalError::CheckFailed {
                what: "direct convolution",
                detail: e.to_string(),
            })?;
            let mut resp = KernelResponse::new(e, g[0]);
            march(&mut resp, mc, &drive, dt, &mut q, &mut delta)?;
        }
    }
    let z_rail = causal_convolution_full(&kernels.rail, &q);
    Ok((q, z_rail))
}
