//! The plan of a run ([`Solver`]), the march on it, the displacement
//! recovery and the analysis (steady state for a periodic excitation,
//! transient statistics otherwise), and the summary of `run --json`.

use std::sync::{Arc, Mutex, OnceLock};
use std::time::Instant;

use num_complex::Complex64;

use super::march::{march, march_steps, ContactResponse, KernelResponse, MarchContact, MarchStats};
use super::periodic::{
    balance_extrema, harmonic_plan, multi_plan, periodic_consistency, periodic_response,
};
pub use super::periodic::{ParametricRun, SmoothRail};
pub use super::results::{RunResult, RunSummary, TimeHistory, TransientResult};
use super::settings::ResolvedRun;
use super::{Engine, ParametricState, RunSettings};
use crate::analysis::{
    steady_state_fitted, steady_state_periodic, transient_stats, Record, SteadyMonitor,
};
use crate::convolution::{
    DirectConvolution, FastConvolution, FastConvolutionPlan, MultiConvolution,
    MultiConvolutionPlan, SeparateConvolutions,
};
use crate::error::{Error, NumericalError};
use crate::excitation::{Excitation, HarmonicCorrugation};
use crate::frequency::sidebands::{
    balance_compliance_with, compliance_coefficients, sideband_harmonics_kept,
    sideband_response_with_harmonics,
};
use crate::green::{
    wheel_response, wheel_weights, GreenDiagnostics, GreenOptions, Kernels, PeriodicGreen,
};
use crate::system::System;

/// The plan of the time-domain solution at one velocity and time step:
/// kernels and the FFT plan of the fast convolution, reusable for several
/// amplitudes and for both engines.
pub struct Solver<'s> {
    system: &'s System,
    run: ResolvedRun,
    rail: Arc<Vec<f64>>,
    /// The kernels of every harmonic on a periodic track (`rail` is then
    /// the real part of `g_0`'s weights).
    periodic: Option<Arc<PeriodicGreen>>,
    rail_diagnostics: GreenDiagnostics,
    /// Step counts of the stages: a run stopped at its steady state marches
    /// with the smallest stage that holds it (kernels and plan sized to it).
    capacities: Vec<usize>,
    stages: Mutex<Vec<Arc<Stage>>>,
    /// The wheel kernel of the first stage if built with the track kernel
    /// (taken when the first stage is built).
    first_wheel: Mutex<Option<Vec<f64>>>,
    full: OnceLock<Kernels>,
    setup_time: f64,
}

/// The combined kernel and the fast plan for one capacity.
struct Stage {
    capacity: usize,
    combined: Vec<f64>,
    /// The fast plan of the combined kernel (continuous track).
    plan: Option<FastConvolutionPlan>,
    /// Periodic track: the real and imaginary parts of `w^p`, `p = 1..M`
    /// (direct engine).
    harmonics: Vec<(Vec<f64>, Vec<f64>)>,
    /// Periodic track, fast engine: the plan of the combined kernel and
    /// the parts of `w^p`, `p = 1..M` (one multi-kernel engine).
    multi: Option<MultiConvolutionPlan>,
    build_time: f64,
}

/// A fast plan, its error mapped.
fn fast_plan(kernel: &[f64], capacity: usize) -> Result<FastConvolutionPlan, Error> {
    FastConvolutionPlan::new(kernel, capacity).map_err(|e| {
        NumericalError::CheckFailed {
            what: "fast convolution plan",
            detail: e.to_string(),
        }
        .into()
    })
}

/// A direct engine, its error mapped.
fn direct(kernel: &[f64], capacity: usize) -> Result<DirectConvolution<'_>, Error> {
    DirectConvolution::new(kernel, capacity).map_err(|e| {
        NumericalError::CheckFailed {
            what: "direct convolution",
            detail: e.to_string(),
        }
        .into()
    })
}

/// The first stage of a run stopped at its steady state holds this fraction
/// of the decay time of the slowest wheelset mode (the steady state of the
/// reference case begins after 0.23 of it, at 30 m/s after 0.35) plus
/// [`FIRST_STAGE_CYCLES`] cycles; each further stage doubles it.
const FIRST_STAGE_DECAY_FRACTION: f64 = 0.25;
/// The corrugation frequency counts as a harmonic of the support passing
/// when their ratio is within this (relative) of a whole number: a
/// wavelength typed as `L / k` to 12 digits.
const COMMENSURATE_REL: f64 = 1e-9;
/// Cycles the first stage adds for the steady window.
const FIRST_STAGE_CYCLES: f64 = 24.0;

impl<'s> Solver<'s> {
    /// Builds the track kernel for the whole (largest) run; the wheel
    /// kernel and the fast plan are built per stage as the march needs them.
    ///
    /// # Errors
    /// As [`crate::green::TrackGreen::new`].
    pub fn new(system: &'s System, run: ResolvedRun) -> Result<Self, Error> {
        let start = Instant::now();
        let mut capacities = Vec::new();
        if let (Some(_), Some(f)) = (run.stop_after_cycles, run.repeat_hz) {
            let t0 = FIRST_STAGE_DECAY_FRACTION * super::settings::decay_time(system)
                + FIRST_STAGE_CYCLES / f;
            let mut c = ((t0 / run.dt).ceil() as usize).max(1);
            while c < run.steps {
                capacities.push(c);
                c *= 2;
            }
        }
        capacities.push(run.steps);
        let mut first_wheel = None;
        let (rail, periodic, rail_diagnostics) = match run.track_harmonics {
            Some(m) => {
                let pg = PeriodicGreen::new(
                    system.track(),
                    run.velocity,
                    run.dt,
                    run.steps,
                    m,
                    &GreenOptions::default(),
                )?;
                let d = pg.diagnostics();
                let diag = GreenDiagnostics {
                    window_s: d.window_s,
                    tail_ratio: d.tail_ratio,
                    aliases: d.aliases,
                    receptance_evaluations: d.harmonic_evaluations,
                    gamma_per_s: system.track().short_time_start().decay_rate(),
                    interpolation_error: d.interpolation_error,
                };
                let rail: Vec<f64> = pg.weights(0).iter().map(|w| w.re).collect();
                (Arc::new(rail), Some(Arc::new(pg)), diag)
            }
            None => {
                // the first stage's wheel kernel (it does not depend on the
                // track) beside the track kernel, on a thread of its own (not
                // the rayon pool: the track kernel stays on this thread)
                let first = capacities[0];
                let (tg, wheel) = std::thread::scope(|s| {
                    // and the FFTs of the first stage's fast plan
                    let wheel = s.spawn(|| {
                        let wheel = wheel_weights(system.modes(), run.dt, first);
                        if run.engine == Engine::Fast {
                            FastConvolutionPlan::prepare_fft_plans(first);
                        }
                        wheel
                    });
                    let tg = crate::green::TrackGreen::new(
                        system.track(),
                        run.velocity,
                        run.dt,
                        run.steps,
                        &GreenOptions::default(),
                    );
                    let wheel = wheel
                        .join()
                        .unwrap_or_else(|p| std::panic::resume_unwind(p));
                    (tg, wheel)
                });
                let tg = tg?;
                first_wheel = Some(wheel);
                let diagnostics = tg.diagnostics();
                (Arc::new(tg.into_weights()), None, diagnostics)
            }
        };
        Ok(Solver {
            system,
            run,
            rail,
            periodic,
            rail_diagnostics,
            capacities,
            stages: Mutex::new(Vec::new()),
            first_wheel: Mutex::new(first_wheel),
            full: OnceLock::new(),
            setup_time: start.elapsed().as_secs_f64(),
        })
    }

    /// The resolved settings.
    pub fn settings(&self) -> &ResolvedRun {
        &self.run
    }

    /// The kernels over the whole run (wheel, rail, combined).
    pub fn kernels(&self) -> &Kernels {
        self.full.get_or_init(|| {
            let wheel = wheel_weights(self.system.modes(), self.run.dt, self.run.steps);
            let combined: Vec<f64> = wheel
                .iter()
                .zip(self.rail.iter())
                .map(|(a, b)| a + b)
                .collect();
            Kernels {
                dt: self.run.dt,
                wheel: Arc::new(wheel),
                rail: self.rail.clone(),
                combined: Arc::new(combined),
                rail_diagnostics: self.rail_diagnostics,
            }
        })
    }

    /// Stage `k` (built on first use).
    fn stage(&self, k: usize) -> Result<Arc<Stage>, Error> {
        let mut stages = self.stages.lock().unwrap_or_else(|p| p.into_inner());
        while stages.len() <= k {
            let start = Instant::now();
            let capacity = self.capacities[stages.len()];
            let prebuilt = if stages.is_empty() {
                self.first_wheel
                    .lock()
                    .unwrap_or_else(|p| p.into_inner())
                    .take()
            } else {
                None
            };
            let wheel = prebuilt
                .unwrap_or_else(|| wheel_weights(self.system.modes(), self.run.dt, capacity));
            let combined: Vec<f64> = wheel
                .iter()
                .zip(self.rail.iter())
                .map(|(a, b)| a + b)
                .collect();
            let fast = self.run.engine == Engine::Fast;
            let mut plan = None;
            let mut harmonics = Vec::new();
            let mut multi = None;
            match &self.periodic {
                None if fast => plan = Some(fast_plan(&combined, capacity)?),
                None => {}
                Some(pg) => {
                    // the kernel parts over the capacity (zero beyond the
                    // support, which is all that is stored)
                    let part = |p: i64, imag: bool| {
                        let w = pg.weights(p);
                        let len = w.len().min(capacity);
                        let mut x = vec![0.0; capacity];
                        for (x, z) in x.iter_mut().zip(&w[..len]) {
                            *x = if imag { z.im } else { z.re };
                        }
                        x
                    };
                    let m = pg.harmonics() as i64;
                    if fast {
                        // the plans of the combined kernel (kernel 0) and
                        // of Re w^p, Im w^p (kernels 2p - 1, 2p) in
                        // parallel (each is deterministic); a plan keeps
                        // what it needs, the parts are dropped
                        use rayon::prelude::*;
                        let plans = (0..=2 * m)
                            .into_par_iter()
                            .map(|k| match k {
                                0 => fast_plan(&combined, capacity),
                                k => harmonic_plan(&part((k + 1) / 2, k % 2 == 0), capacity),
                            })
                            .collect::<Result<Vec<_>, Error>>()?;
                        multi = Some(multi_plan(plans)?);
                    } else {
                        harmonics = (1..=m).map(|p| (part(p, false), part(p, true))).collect();
                    }
                }
            }
            stages.push(Arc::new(Stage {
                capacity,
                combined,
                plan,
                harmonics,
                multi,
                build_time: start.elapsed().as_secs_f64(),
            }));
        }
        Ok(stages[k].clone())
    }

    /// Marches the excitation and recovers the displacements.
    fn march_excitation(&self, excitation: &dyn Excitation) -> Result<Marched, Error> {
        let started = Instant::now();
        let r = &self.run;
        // sampled per stage (each sample depends on its index only); the
        // arrays hold the first stage and grow with the later ones (a run
        // stopped at its steady state never clears the longest run's steps)
        let first = self.capacities[0];
        let mut roughness = vec![0.0; first];
        // what the march sees: the roughness less the quasi-static periodic
        // deflection's variation under Q0 (periodic track)
        let mut drive = vec![0.0; first];
        let mut sampled = 0;
        let mut q = vec![0.0; first];
        let mut delta = vec![0.0; first];
        let mc = MarchContact::about_static_load(self.system.contact());
        let start = Instant::now();
        let mut stage_time = 0.0;
        let mut k = 0;
        let (stats, n) = loop {
            let stage = self.stage(k)?;
            stage_time += stage.build_time;
            let cap = stage.capacity;
            for a in [&mut roughness, &mut drive, &mut q, &mut delta] {
                if a.len() < cap {
                    a.resize(cap, 0.0);
                }
            }
            if cap > sampled {
                excitation.sample(r.velocity, r.dt, &mut roughness[..cap]);
                match &self.periodic {
                    None => drive[..cap].copy_from_slice(&roughness[..cap]),
                    Some(pg) => {
                        for (i, (d, rr)) in drive.iter_mut().zip(&roughness).enumerate().take(cap) {
                            *d = rr - pg.quasi_static_variation(mc.q_ref, i as f64 * r.dt);
                        }
                    }
                }
                sampled = cap;
            }
            let mut monitor = match (r.stop_after_cycles, r.repeat_hz) {
                (Some(c), Some(f)) => Some(SteadyMonitor::new(
                    1.0 / f,
                    r.dt,
                    mc.q_ref,
                    r.steady_state_tolerance,
                    c,
                )),
                _ => None,
            };
            let g = &stage.combined;
            let drive = &drive[..cap];
            let (q_s, d_s) = (&mut q[..cap], &mut delta[..cap]);
            // the march on this stage's contact response (one engine type per arm)
            macro_rules! march_on {
                ($response:expr) => {
                    march_until_steady($response, mc, drive, r.dt, q_s, d_s, &mut monitor)?
                };
            }
            let (stats, done, steady) = match (&self.periodic, &stage.plan, &stage.multi) {
                (None, Some(plan), _) => {
                    march_on!(KernelResponse::new(FastConvolution::new(plan), g[0]))
                }
                (None, _, _) => march_on!(KernelResponse::new(direct(g, cap)?, g[0])),
                (Some(pg), _, Some(multi)) => march_on!(periodic_response(
                    pg,
                    MultiConvolution::new(multi),
                    g[0],
                    r.dt
                )),
                (Some(pg), _, None) => {
                    let mut engines = vec![direct(g, cap)?];
                    for (a, b) in &stage.harmonics {
                        engines.push(direct(a, cap)?);
                        engines.push(direct(b, cap)?);
                    }
                    march_on!(periodic_response(
                        pg,
                        SeparateConvolutions::new(engines),
                        g[0],
                        r.dt
                    ))
                }
            };
            if steady || k + 1 == self.capacities.len() {
                break (stats, done);
            }
            k += 1;
        };
        q.truncate(n);
        delta.truncate(n);
        roughness.truncate(n);
        let march_time = start.elapsed().as_secs_f64() - stage_time;
        let analysis = Instant::now();
        if let Some(i) = q.iter().position(|x| !x.is_finite()) {
            return Err(NumericalError::NonFinite {
                what: "time-domain march",
                detail: format!("contact force at step {i}"),
            }
            .into());
        }
        // z_w = -(g_w * dq) by the modal recursion; z_r - z_w = (g_w + g_r) * dq
        // is what the march solved for: delta_ref + r - delta
        let mut z_wheel = wheel_response(self.system.modes(), r.dt, &q, mc.q_ref);
        z_wheel.iter_mut().for_each(|z| *z = -*z);
        let z_rail: Vec<f64> = (0..n)
            .map(|i| z_wheel[i] - delta[i] + mc.delta_ref + roughness[i])
            .collect();
        let consistency = match &self.periodic {
            None => rail_consistency(&self.rail[..n], &q, mc.q_ref, &z_rail),
            Some(pg) => periodic_consistency(pg, &q, mc.q_ref, &z_rail),
        };
        Ok(Marched {
            stage_time,
            history: TimeHistory {
                dt: r.dt,
                velocity: r.velocity,
                roughness,
                z_wheel,
                z_rail,
                q,
                delta,
            },
            stats,
            consistency,
            q0: mc.q_ref,
            started,
            march_time,
            analysis,
        })
    }

    /// Runs the march for the corrugation amplitude `amplitude` (m, 0: a
    /// smooth rail) at the run's wavelength and analyses its steady state.
    ///
    /// # Errors
    /// [`Error::Parameter`] for a negative amplitude or if no steady state is
    /// reached, [`Error::Numerical`] from the march.
    pub fn run(&self, amplitude: f64) -> Result<RunResult, Error> {
        let c = HarmonicCorrugation::new(amplitude, self.run.wavelength)?;
        self.run_excitation(&c)
    }

    /// Runs the march for a periodic excitation and analyses its steady
    /// state over whole periods; the frequency-domain comparison uses the
    /// excitation's first spectral line (its fundamental).
    ///
    /// # Errors
    /// [`Error::Parameter`] for a non-periodic excitation (use
    /// [`Self::run_transient`]) or if no steady state is reached,
    /// [`Error::Numerical`] from the march or the analysis.
    pub fn run_excitation(&self, excitation: &dyn Excitation) -> Result<RunResult, Error> {
        let r = &self.run;
        let (Some(f_rep), Some(line)) = (r.repeat_hz, excitation.lines().first().copied()) else {
            return Err(crate::ParameterError::Inconsistent {
                parameter: "excitation".into(),
                reason: "the steady-state analysis needs a periodic excitation; a transient one is analysed by Solver::run_transient".into(),
            }
            .into());
        };
        let m = self.march_excitation(excitation)?;
        let h = &m.history;
        let rec = Record {
            dt: r.dt,
            q: &h.q,
            delta: &h.delta,
            z_wheel: &h.z_wheel,
            z_rail: &h.z_rail,
        };
        let q0 = m.q0;
        let fit_period = 1.0 / r.excitation_hz;
        let steady = match self.periodic {
            None => steady_state_fitted,
            Some(_) => steady_state_periodic,
        };
        let ss = steady(
            &rec,
            1.0 / f_rep,
            fit_period,
            q0,
            r.steady_state_tolerance,
            super::names::DURATION,
        )?;
        let amplitude = line.phasor_m.norm();
        let r_phasor = line.phasor_m;
        let (parametric, force_fundamental, fd_force) = match &self.periodic {
            None => {
                let fd = crate::frequency::receptance_point(self.system, f_rep, r.velocity)?;
                (
                    None,
                    ss.force_fundamental,
                    fd.force_per_roughness * r_phasor,
                )
            }
            Some(pg) => {
                let par = self.parametric_state(pg, excitation, &m, f_rep, fit_period)?;
                // the corrugation response: this run less the smooth one
                let f_td = ss.force_fundamental - par.force_fundamental;
                let fd = par.sidebands.at(0) * r_phasor;
                (Some(par), f_td, fd)
            }
        };
        let analysis_time = m.analysis.elapsed().as_secs_f64();
        let n = h.q.len();
        let summary = RunSummary {
            velocity_m_per_s: r.velocity,
            amplitude_m: amplitude,
            wavelength_m: r.wavelength,
            excitation_frequency_hz: r.excitation_hz,
            q0_n: q0,
            q_max_n: ss.q_max,
            q_min_n: ss.q_min,
            asymmetry: ss.asymmetry,
            dynamic_force_amplitude_n: ss.dynamic_force_amplitude,
            q_mean_n: ss.q_mean,
            loss_of_contact_fraction: ss.loss_of_contact_fraction,
            z_wheel_mean_m: ss.z_wheel_mean,
            z_wheel_amplitude_m: ss.z_wheel_amplitude,
            z_rail_mean_m: ss.z_rail_mean,
            z_rail_amplitude_m: ss.z_rail_amplitude,
            force_fundamental_amplitude_n: force_fundamental.norm(),
            force_fundamental_phase_deg: (force_fundamental / r_phasor).arg().to_degrees(),
            wheel_rail_phase_deg: (ss.wheel_fundamental / ss.rail_fundamental)
                .arg()
                .to_degrees(),
            fd_force_amplitude_n: fd_force.norm(),
            fd_gap_relative: (force_fundamental - fd_force).norm() / fd_force.norm(),
            steady_state_start_s: ss.start_s,
            steady_cycles: ss.cycles,
            steady_state_residual_n: ss.residual_change_n,
            steady_state_tolerance: r.steady_state_tolerance,
            time_step_s: r.dt,
            steps: n,
            duration_s: (n - 1) as f64 * r.dt,
            engine: r.engine.as_str().to_string(),
            max_newton_iterations: m.stats.max_newton_iterations,
            contact_resonance_hz: r.resonance_hz,
            consistency_residual_m: m.consistency,
            green_window_s: self.rail_diagnostics.window_s,
            green_receptance_evaluations: self.rail_diagnostics.receptance_evaluations,
            setup_time_s: self.setup_time + m.stage_time,
            march_time_s: m.march_time,
            analysis_time_s: analysis_time,
            wall_time_s: self.setup_time + m.started.elapsed().as_secs_f64(),
            q_parametric_max_n: parametric.as_ref().map(|p| p.q_max),
            q_parametric_min_n: parametric.as_ref().map(|p| p.q_min),
            support_passing_frequency_hz: self
                .periodic
                .as_ref()
                .map(|pg| pg.support_passing_rad_s() / (2.0 * std::f64::consts::PI)),
            track_harmonics: r.track_harmonics,
            track_harmonics_truncation: r.harmonics_truncation,
            fd_lower_sideband_force_n: parametric
                .as_ref()
                .map(|p| (p.sidebands.at(-1) * r_phasor).norm()),
            fd_upper_sideband_force_n: parametric
                .as_ref()
                .map(|p| (p.sidebands.at(1) * r_phasor).norm()),
        };
        Ok(RunResult {
            summary,
            steady: ss,
            history: m.history,
            stats: m.stats,
            green: self.rail_diagnostics,
            parametric,
        })
    }

    /// The parametric steady state of the run `marched` on the periodic
    /// track `pg` by the run's [`ParametricState`] method, and the sideband
    /// model at the excitation's fundamental (`1 / fit_period`) about it.
    /// The harmonic balance falls back to the smooth march when the
    /// fundamental is a harmonic of the support passing (the parametric
    /// force then has a part at it, which the march's fit measures).
    fn parametric_state(
        &self,
        pg: &PeriodicGreen,
        excitation: &dyn Excitation,
        marched: &Marched,
        f_rep: f64,
        fit_period: f64,
    ) -> Result<ParametricRun, Error> {
        let r = &self.run;
        let pt =
            self.system
                .track()
                .periodic()
                .ok_or_else(|| crate::ParameterError::Inconsistent {
                    parameter: "track".into(),
                    reason: "periodic kernels on a continuous track".into(),
                })?;
        let omega = 2.0 * std::f64::consts::PI / fit_period;
        let commensurate = is_support_harmonic(omega, pg.support_passing_rad_s());
        if r.parametric_state == ParametricState::HarmonicBalance && !commensurate {
            let m = pg.harmonics();
            // the sidebands' harmonics do not depend on the balance: both
            // sets of quadratures at once
            let (balance, harmonics) = rayon::join(
                || balance_compliance_with(self.system, pt, r.velocity, m, m, pg.harmonics_table()),
                || sideband_harmonics_kept(pt, omega, r.velocity, m, m, pg.harmonics_table()),
            );
            let (c, d) = balance?;
            let (q_max, q_min) = balance_extrema(&d, marched.q0);
            let sidebands = sideband_response_with_harmonics(
                self.system,
                omega,
                pg.support_passing_rad_s(),
                &c,
                &harmonics?,
            )?;
            return Ok(ParametricRun {
                method: ParametricState::HarmonicBalance,
                q_max,
                q_min,
                force_fundamental: Complex64::new(0.0, 0.0),
                balance: d,
                smooth: None,
                sidebands,
            });
        }
        let smooth = excitation.lines().iter().all(|l| l.phasor_m.norm() == 0.0);
        let own;
        let history = if smooth {
            &marched.history
        } else {
            own = self.march_excitation(&HarmonicCorrugation::new(0.0, r.wavelength)?)?;
            &own.history
        };
        let rec = Record {
            dt: r.dt,
            q: &history.q,
            delta: &history.delta,
            z_wheel: &history.z_wheel,
            z_rail: &history.z_rail,
        };
        let steady = steady_state_periodic(
            &rec,
            1.0 / f_rep,
            fit_period,
            marched.q0,
            r.steady_state_tolerance,
            super::names::DURATION,
        )?;
        // the last whole common period of the steady window
        let len = ((1.0 / f_rep) / r.dt).round() as usize;
        let n = history.q.len();
        let a = n.saturating_sub(len + 1);
        let c = compliance_coefficients(
            &history.q[a..a + len],
            a as f64 * r.dt,
            r.dt,
            pg.support_passing_rad_s(),
            self.system.contact().hertz_constant(),
            pg.harmonics(),
        )?;
        let m = pg.harmonics();
        let p = (c.len() - 1) / 4;
        let harmonics = sideband_harmonics_kept(pt, omega, r.velocity, p, m, pg.harmonics_table())?;
        let sidebands = sideband_response_with_harmonics(
            self.system,
            omega,
            pg.support_passing_rad_s(),
            &c,
            &harmonics,
        )?;
        Ok(ParametricRun {
            method: ParametricState::SmoothMarch,
            q_max: steady.q_max,
            q_min: steady.q_min,
            force_fundamental: steady.force_fundamental,
            balance: Vec::new(),
            smooth: Some(SmoothRail {
                steady,
                history: history.clone(),
                window: (a, len),
            }),
            sidebands,
        })
    }

    /// Runs the march for a transient (non-periodic) excitation and takes
    /// the statistics of the whole record.
    ///
    /// # Errors
    /// [`Error::Numerical`] from the march.
    pub fn run_transient(&self, excitation: &dyn Excitation) -> Result<TransientResult, Error> {
        let m = self.march_excitation(excitation)?;
        let stats = transient_stats(&m.history.q, m.history.dt);
        Ok(TransientResult {
            stats,
            march: m.stats,
            consistency_residual_m: m.consistency,
            march_time_s: m.march_time,
            history: m.history,
        })
    }
}

/// Whether `omega` is (within [`COMMENSURATE_REL`]) a whole multiple
/// `n >= 1` of the support-passing frequency `omega_l` (both rad/s).
fn is_support_harmonic(omega: f64, omega_l: f64) -> bool {
    let ratio = omega / omega_l;
    ratio.round() >= 1.0 && (ratio - ratio.round()).abs() <= COMMENSURATE_REL * ratio
}

/// Marches all the steps of `drive`, or, with a monitor, cycle by cycle
/// until the monitor reports the steady state; returns the statistics, the
/// number of steps marched and whether the steady state was reached.
fn march_until_steady<R: ContactResponse>(
    mut response: R,
    contact: MarchContact,
    drive: &[f64],
    dt: f64,
    q: &mut [f64],
    delta: &mut [f64],
    monitor: &mut Option<SteadyMonitor>,
) -> Result<(MarchStats, usize, bool), Error> {
    let total = drive.len();
    let Some(m) = monitor else {
        let stats = march(&mut response, contact, drive, dt, q, delta)?;
        return Ok((stats, total, false));
    };
    let mut stats = MarchStats::default();
    let mut done = 0;
    while done < total {
        let next = m.next_check().min(total);
        march_steps(
            &mut response,
            contact,
            drive,
            dt,
            q,
            delta,
            done..next,
            &mut stats,
        )?;
        done = next;
        if m.observe(q, delta, done) {
            return Ok((stats, done, true));
        }
    }
    Ok((stats, done, false))
}

/// Steps at which [`rail_consistency`] checks the rail displacement by the
/// direct sum (evenly spread, the last step included): the check costs
/// `CONSISTENCY_POINTS N / 2` multiply-adds, a few per step of the march.
pub(super) const CONSISTENCY_POINTS: usize = 16;

/// Largest `|z_r[n] - sum_{j<=n} g_r[n-j] (q_j - q_ref)|` (m) over
/// [`CONSISTENCY_POINTS`] steps: `z_r` recovered from the march (the
/// combined kernel's convolution and the wheel's modal recursion) against
/// the rail kernel alone, summed directly.
fn rail_consistency(rail: &[f64], q: &[f64], q_ref: f64, z_rail: &[f64]) -> f64 {
    let n = q.len();
    if n == 0 {
        return 0.0;
    }
    (1..=CONSISTENCY_POINTS)
        .map(|i| (i * (n - 1)) / CONSISTENCY_POINTS)
        .map(|k| {
            let direct: f64 = rail[..=k]
                .iter()
                .rev()
                .zip(&q[..=k])
                .map(|(g, qj)| g * (qj - q_ref))
                .sum();
            (z_rail[k] - direct).abs()
        })
        .fold(0.0, f64::max)
}

/// What the march and the displacement recovery give, before the analysis.
struct Marched {
    /// Time spent building stages (wheel kernel, plan), s.
    stage_time: f64,
    history: TimeHistory,
    stats: MarchStats,
    consistency: f64,
    q0: f64,
    started: Instant,
    march_time: f64,
    analysis: Instant,
}

/// One run with the settings of `settings`: resolve, build the plan, march,
/// analyse.
///
/// # Errors
/// As [`RunSettings::resolve`], [`Solver::new`], [`Solver::run`].
pub fn run(system: &System, settings: &RunSettings) -> Result<RunResult, Error> {
    let resolved = settings.resolve(system)?;
    let solver = Solver::new(system, resolved)?;
    solver.run(settings.amplitude)
}

#[cfg(test)]
mod tests {
    use super::is_support_harmonic;

    #[test]
    fn support_harmonics_are_whole_multiples() {
        let wl = 2.0 * std::f64::consts::PI * 84.0 / 0.65;
        assert!(is_support_harmonic(8.0 * wl, wl));
        // the wavelength L / 8 typed to 12 digits
        assert!(is_support_harmonic(wl * 0.65 / 0.081250000000, wl));
        // the default 80 mm on 0.65 m: 8.125 bays per wavelength
        assert!(!is_support_harmonic(wl * 0.65 / 0.08, wl));
        assert!(!is_support_harmonic(0.5 * wl, wl));
    }
}
