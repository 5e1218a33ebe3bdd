//! The evaluators of the registry: each computes the quantity of a case
//! (and, for cross-validation, its expected value). [`EVALUATORS`] is the
//! table of them, keyed by the name the registry's `evaluator` key gives;
//! [`super::registry`] checks the registry against it (every case names a
//! known evaluator, every evaluator serves a case).

use num_complex::Complex64;
use rayon::prelude::*;

use super::closed_forms::{
    slab_stationary_receptance, two_layer_static_receptance, winkler_stationary_receptance,
};
use super::{
    reference_value, CaseSpec, Context, SCALING_AMPLITUDE_M, SCALING_VELOCITY, SMALL_AMPLITUDE_M,
};
use crate::config::Engine;
use crate::contact::Contact;
use crate::convolution::{DirectConvolution, FastConvolution, FastConvolutionPlan};
use crate::error::{Error, NumericalError};
use crate::green::{sinc2, GreenOptions, TrackGreen};
use crate::time_domain::KernelResponse;
use crate::time_domain::{
    march, moving_load_from_rest, MarchContact, RunSettings, RunSummary, Solver,
};
use crate::track::{min_phase_velocity, residues, Track, WinklerBeam};
use crate::wheelset::Wheelset;

mod excitation;
mod finite_track;
mod pattern;
mod periodic;
mod track;
mod wear;

pub(super) use periodic::compute as periodic_compute;
pub(super) use periodic::configured_checks;
pub use periodic::PeriodicCheck;

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

/// What an evaluator measured.
pub struct Measured {
    /// The computed quantity.
    pub got: f64,
    /// The expected value when the evaluator computes it.
    pub expected: Option<f64>,
    /// Extra information for the report.
    pub detail: String,
}

fn m(got: f64) -> Result<Measured, Error> {
    Ok(Measured {
        got,
        expected: None,
        detail: String::new(),
    })
}

fn m_detail(got: f64, detail: String) -> Result<Measured, Error> {
    Ok(Measured {
        got,
        expected: None,
        detail,
    })
}

fn m_exp(got: f64, expected: f64, detail: String) -> Result<Measured, Error> {
    Ok(Measured {
        got,
        expected: Some(expected),
        detail,
    })
}

/// An evaluator of the registry.
pub struct Evaluator {
    /// The name the registry's `evaluator` key gives.
    pub name: &'static str,
    /// The small-amplitude runs `(amplitude m, velocity m/s)` the evaluator
    /// reads from the prepared context ([`Context::small_run`]); an
    /// evaluator with none runs while those runs are being computed.
    pub runs: fn(&CaseSpec) -> Vec<(f64, f64)>,
    /// Computes the case.
    pub eval: fn(&Context, &CaseSpec) -> Result<Measured, Error>,
}

/// An evaluator that reads no small-amplitude run.
const fn ev(
    name: &'static str,
    eval: fn(&Context, &CaseSpec) -> Result<Measured, Error>,
) -> Evaluator {
    Evaluator {
        name,
        runs: no_runs,
        eval,
    }
}

fn no_runs(_spec: &CaseSpec) -> Vec<(f64, f64)> {
    Vec::new()
}

/// The small-amplitude run at the case's `velocity` argument.
fn small_run_at_velocity(spec: &CaseSpec) -> Vec<(f64, f64)> {
    spec.args
        .get("velocity")
        .map(|v| vec![(SMALL_AMPLITUDE_M, *v)])
        .unwrap_or_default()
}

/// The two runs of the non-linear scaling check.
fn scaling_runs(_spec: &CaseSpec) -> Vec<(f64, f64)> {
    vec![
        (SMALL_AMPLITUDE_M, SCALING_VELOCITY),
        (SCALING_AMPLITUDE_M, SCALING_VELOCITY),
    ]
}

/// Every evaluator, by the name the registry uses.
pub const EVALUATORS: &[Evaluator] = &[
    ev("winkler_static_deflection", winkler_static_deflection),
    ev(
        "winkler_receptance_closed_form",
        winkler_receptance_closed_form,
    ),
    ev("winkler_critical_speed", winkler_critical_speed),
    ev("winkler_moving_load", winkler_moving_load),
    ev("moving_load_time_domain", moving_load_time_domain),
    ev("free_rail_green_function", free_rail_green_function),
    ev("slab_cut_on", slab_cut_on),
    ev("slab_stationary_closed_form", slab_stationary_closed_form),
    ev("residues_vs_quadrature", residues_vs_quadrature),
    ev("track_passivity", track_passivity),
    ev("track_conjugate_symmetry", track_conjugate_symmetry),
    ev(
        "family_residues_vs_quadrature",
        track::family_residues_vs_quadrature,
    ),
    ev("family_passivity", track::family_passivity),
    ev("timoshenko_convergence", track::timoshenko_convergence),
    ev("ballasted_continuity", track::ballasted_continuity),
    ev(
        "discrete_pinned_pinned_timoshenko",
        track::discrete_pinned_pinned_timoshenko,
    ),
    ev(
        "discrete_pinned_pinned_euler_bernoulli",
        track::discrete_pinned_pinned_euler_bernoulli,
    ),
    ev(
        "discrete_vs_finite_element",
        track::discrete_vs_finite_element,
    ),
    ev("discrete_reciprocity", track::discrete_reciprocity),
    ev(
        "discrete_harmonics_v0_limit",
        track::discrete_harmonics_v0_limit,
    ),
    ev(
        "periodic_fundamental_slab",
        periodic::periodic_fundamental_slab,
    ),
    ev("periodic_sidebands_slab", periodic::periodic_sidebands_slab),
    ev(
        "periodic_fundamental_ballasted",
        periodic::periodic_fundamental_ballasted,
    ),
    ev(
        "periodic_sidebands_ballasted",
        periodic::periodic_sidebands_ballasted,
    ),
    ev("periodic_balance_slab", periodic::periodic_balance_slab),
    ev(
        "periodic_harmonics_doubling",
        periodic::periodic_harmonics_doubling,
    ),
    ev(
        "periodic_balance_ballasted",
        periodic::periodic_balance_ballasted,
    ),
    ev(
        "periodic_fundamental_configured",
        periodic::periodic_fundamental_configured,
    ),
    ev(
        "periodic_sidebands_configured",
        periodic::periodic_sidebands_configured,
    ),
    ev(
        "periodic_balance_configured",
        periodic::periodic_balance_configured,
    ),
    ev(
        "finite_element_moving_load",
        finite_track::finite_element_moving_load,
    ),
    ev(
        "finite_element_nonlinear",
        finite_track::finite_element_nonlinear,
    ),
    ev("wear_no_growth_limits", wear::wear_no_growth_limits),
    ev("wear_uniform_lowering", wear::wear_uniform_lowering),
    ev(
        "wear_linear_vs_time_domain",
        wear::wear_linear_vs_time_domain,
    ),
    ev(
        "wear_amplitude_independence",
        wear::wear_amplitude_independence,
    ),
    ev("wear_phase_rule", wear::wear_phase_rule),
    ev(
        "wear_slab_constant_frequency",
        wear::wear_slab_constant_frequency,
    ),
    ev(
        "wear_discrete_pinned_pinned",
        wear::wear_discrete_pinned_pinned,
    ),
    ev(
        "wear_pinned_pinned_wavelength",
        wear::wear_pinned_pinned_wavelength,
    ),
    ev(
        "wear_pattern_pinned_pinned",
        pattern::wear_pattern_pinned_pinned,
    ),
    ev("wear_pattern_wavelength", pattern::wear_pattern_wavelength),
    ev("wear_loop_bands_slab", wear::wear_loop_bands_slab),
    ev("wear_loop_bands_discrete", wear::wear_loop_bands_discrete),
    ev(
        "wear_loop_bands_discrete_sidebands",
        wear::wear_loop_bands_discrete_sidebands,
    ),
    ev("wear_sidebands_limits", wear::wear_sidebands_limits),
    ev("spectrum_fd_td_bands", excitation::spectrum_fd_td_bands),
    ev(
        "spectrum_fd_td_bands_discrete",
        excitation::spectrum_fd_td_bands_discrete,
    ),
    ev(
        "spectrum_full_level_distance",
        excitation::spectrum_full_level_distance,
    ),
    ev(
        "realisation_band_levels",
        excitation::realisation_band_levels,
    ),
    ev(
        "realisation_mean_square",
        excitation::realisation_mean_square,
    ),
    ev("cnossos_filter_tables", excitation::cnossos_filter_tables),
    ev(
        "filters_long_wavelength",
        excitation::filters_long_wavelength,
    ),
    ev(
        "dipped_joint_p2_jenkins",
        excitation::dipped_joint_p2_jenkins,
    ),
    ev("wheel_flat_peak_speed", excitation::wheel_flat_peak_speed),
    ev(
        "wheel_flat_loss_of_contact_speed",
        excitation::wheel_flat_loss_of_contact_speed,
    ),
    ev("bump_one_dof", excitation::bump_one_dof),
    ev("wheelset_fe_vs_tmm", wheelset_fe_vs_tmm),
    ev("wheelset_mass", wheelset_mass),
    ev("hertz_constant", hertz_constant_elliptic),
    ev("contact_stiffness", contact_stiffness),
    ev("green_transform", green_transform),
    ev("green_static_limit", green_static_limit),
    ev("zero_roughness", zero_roughness),
    ev("mean_force", mean_force),
    ev("fast_vs_direct", fast_vs_direct),
    ev("time_step_order", time_step_order),
    Evaluator {
        name: "fd_td_amplitude",
        runs: small_run_at_velocity,
        eval: fd_td_amplitude,
    },
    Evaluator {
        name: "fd_td_phase",
        runs: small_run_at_velocity,
        eval: fd_td_phase,
    },
    Evaluator {
        name: "fd_td_nonlinear_scaling",
        runs: scaling_runs,
        eval: fd_td_nonlinear_scaling,
    },
    ev("paper_fd_peak_frequency", paper_fd_peak_frequency),
    ev("paper_critical_velocity", paper_critical_velocity),
    ev("paper_q_max", paper_q_max),
    ev("paper_q_min", paper_q_min),
    ev("paper_asymmetry", paper_asymmetry),
    ev("paper_antiphase", paper_antiphase),
    ev("paper_rail_above_wheel", paper_rail_above_wheel),
    ev("paper_asymmetry_above_one", paper_asymmetry_above_one),
    ev(
        "paper_asymmetry_largest_at_critical",
        paper_asymmetry_largest_at_critical,
    ),
    ev("reference_q_max", reference_q_max),
    ev("reference_q_min", reference_q_min),
    ev("wheelset_mode", wheelset_mode),
];

/// The evaluator of that name.
///
/// # Errors
/// [`Error::Config`] if the table has none.
pub fn evaluator(name: &str) -> Result<&'static Evaluator, Error> {
    EVALUATORS
        .iter()
        .find(|e| e.name == name)
        .ok_or_else(|| Error::Config(format!("unknown evaluator {name}")))
}

pub(super) fn arg(spec: &CaseSpec, name: &str) -> Result<f64, Error> {
    spec.args
        .get(name)
        .copied()
        .ok_or_else(|| Error::Config(format!("case {}: missing argument {name}", spec.name)))
}

fn winkler(c: f64) -> Result<(WinklerBeam, f64), Error> {
    let r = |k: &str| reference_value(&format!("closed_forms.toml:winkler_beam.{k}"));
    let beam = WinklerBeam::new(
        r("bending_stiffness_n_m2")?,
        r("mass_kg_per_m")?,
        r("foundation_stiffness_n_per_m2")?,
        c,
    )?;
    Ok((beam, r("load_n")?))
}

pub(super) fn log_band(f1: f64, f2: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |i| f1 * (f2 / f1).powf(i as f64 / (n - 1) as f64))
}

/// The values of results computed in parallel, or the first error in their
/// order (so the message does not depend on the thread count).
fn in_order<T>(results: Vec<Result<T, Error>>) -> Result<Vec<T>, Error> {
    results.into_iter().collect()
}

fn not_prepared(what: &str) -> Error {
    Error::Numerical(NumericalError::CheckFailed {
        what: "validation context",
        detail: format!("{what} did not finish (see the sweep failures)"),
    })
}

fn critical(ctx: &Context) -> Result<crate::study::SweepHeadline, Error> {
    ctx.headline().ok_or_else(|| not_prepared("the sweep"))
}

fn point_at(ctx: &Context, v: f64) -> Result<&crate::study::SweepPoint, Error> {
    ctx.sweep
        .iter()
        .find(|p| (p.summary.velocity_m_per_s - v).abs() < 1e-9)
        .ok_or_else(|| not_prepared(&format!("the sweep point at {v} m/s")))
}

fn winkler_static_deflection(_ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let (beam, p) = winkler(1.0)?;
    m(beam.receptance(0.0, 0.0)?.re * p)
}

fn winkler_receptance_closed_form(_ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let mut worst: f64 = 0.0;
    for c in [1.0, 2e4] {
        let (beam, _) = winkler(c)?;
        for f in log_band(1.0, 5000.0, 50) {
            let w = TWO_PI * f;
            let a = beam.receptance(w, 0.0)?;
            let cf = winkler_stationary_receptance(&beam, w);
            worst = worst.max((a - cf).norm() / cf.norm());
        }
    }
    m(worst)
}

fn winkler_critical_speed(_ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let r = |k: &str| reference_value(&format!("closed_forms.toml:winkler_beam.{k}"));
    let (ei, mm, k) = (
        r("bending_stiffness_n_m2")?,
        r("mass_kg_per_m")?,
        r("foundation_stiffness_n_per_m2")?,
    );
    let (_, v) = min_phase_velocity(|q| ((ei * q.powi(4) + k) / mm).sqrt())?;
    m(v)
}

fn winkler_moving_load(_ctx: &Context, spec: &CaseSpec) -> Result<Measured, Error> {
    let (beam, p) = winkler(1.0)?;
    let v = arg(spec, "alpha_v")? * beam.critical_speed();
    m(beam.receptance(0.0, v)?.re * p)
}

fn moving_load_time_domain(_ctx: &Context, spec: &CaseSpec) -> Result<Measured, Error> {
    // as tests/time_domain.rs: smooth load, light wheel, Richardson in c;
    // the three dampings run in parallel
    let a = arg(spec, "alpha_v")?;
    let c = 500.0;
    let settled = |cc: f64| -> Result<f64, Error> {
        let (beam, p) = winkler(cc)?;
        let contact = Contact::from_constant(9.41e10, p)?;
        let (_, zr) = moving_load_from_rest(
            &beam,
            50.0,
            p,
            1.0,
            &contact,
            a * beam.critical_speed(),
            5e-5,
            50_000,
            Engine::Fast,
        )?;
        let tail = &zr[48_000..];
        Ok(tail.iter().sum::<f64>() / tail.len() as f64)
    };
    let w = in_order(
        [c, 2.0 * c, 4.0 * c]
            .par_iter()
            .map(|cc| settled(*cc))
            .collect(),
    )?;
    m_detail(
        (64.0 * w[0] - 20.0 * w[1] + w[2]) / 45.0,
        format!(
            "settled at c = 500, 1000, 2000 N s/m^2: {:.7e}, {:.7e}, {:.7e} m",
            w[0], w[1], w[2]
        ),
    )
}

fn free_rail_green_function(_ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let t = 1e-3;
    // the analytic part of g_r without its decay factor is the free-rail
    // Green's function of the rail (the beam of CASES.md §1)
    let (beam, _) = winkler(1.0)?;
    let g = TrackGreen::new(&beam, 0.0, 1e-5, 16, &GreenOptions::default())?;
    m(g.analytic_part(t) * (g.diagnostics().gamma_per_s * t).exp())
}

fn slab_cut_on(ctx: &Context, spec: &CaseSpec) -> Result<Measured, Error> {
    let track = ctx.system.track();
    let p = ctx.config.track.physics();
    let (m1, m2, k1, k2) = (
        p.rail_mass_kg_per_m,
        p.slab_mass_kg_per_m,
        p.pad_stiffness_n_per_m2,
        p.ground_stiffness_n_per_m2,
    );
    let b = m1 * (k1 + k2) + m2 * k1;
    let d = (b * b - 4.0 * m1 * m2 * k1 * k2).sqrt();
    let hi = ((b + d) / (2.0 * m1 * m2)).sqrt() / TWO_PI;
    let lo = (k1 * k2 / (m1 * m2)).sqrt() / (hi * TWO_PI) / TWO_PI;
    let branch = arg(spec, "branch")? as usize;
    let f = track.cut_on_frequencies_hz();
    m_exp(
        f[branch.min(1)],
        if branch == 0 { lo } else { hi },
        String::new(),
    )
}

fn slab_stationary_closed_form(ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let track = ctx.system.track();
    let mut worst: f64 = 0.0;
    for f in log_band(1.0, 5000.0, 60) {
        let w = TWO_PI * f;
        let a = track.receptance(w, 0.0)?;
        let cf = slab_stationary_receptance(&ctx.config.track.physics(), w);
        worst = worst.max((a - cf).norm() / cf.norm());
    }
    m(worst)
}

fn residues_vs_quadrature(ctx: &Context, spec: &CaseSpec) -> Result<Measured, Error> {
    let track = ctx.system.track();
    let v = arg(spec, "velocity")?;
    let slab = ctx.config.track.model()?;
    let n = if ctx.quick { 12 } else { 40 };
    let mut worst: f64 = 0.0;
    for f in log_band(1.0, 5000.0, n) {
        let w = TWO_PI * f;
        let a = track.receptance(w, v)?;
        let q = residues::quadrature(&slab, w, v, 1e-10)?;
        worst = worst.max((a - q.value).norm() / a.norm());
    }
    m(worst)
}

fn track_passivity(ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let track = ctx.system.track();
    let mut worst = f64::NEG_INFINITY;
    for f in log_band(1.0, 5000.0, 200) {
        worst = worst.max(track.receptance(TWO_PI * f, 0.0)?.im);
    }
    m(worst)
}

fn track_conjugate_symmetry(ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let track = ctx.system.track();
    let mut worst: f64 = 0.0;
    for f in log_band(1.0, 5000.0, 60) {
        let w = TWO_PI * f;
        let a = track.receptance(w, 84.0)?;
        let b = track.receptance(-w, 84.0)?;
        worst = worst.max((b - a.conj()).norm() / a.norm());
    }
    m(worst)
}

/// Threads of the pool the FE eigen-solve of `wheelset_fe_vs_tmm` runs in:
/// faer splits the solve by the number of threads of the pool it runs in,
/// and the rounding of the eigenvalues follows; a fixed count keeps the
/// case's result the same whatever `RAYON_NUM_THREADS` (2: the count its
/// recorded results were made with).
const FE_SOLVE_THREADS: usize = 2;

fn wheelset_fe_vs_tmm(ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let ws = Wheelset::new(&ctx.config.wheelset.physics())?;
    let f_max = ctx.config.wheelset.max_mode_frequency_hz.min(5000.0);
    let tmm = ws.tmm_modes(f_max)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(FE_SOLVE_THREADS)
        .build()
        .map_err(|e| {
            Error::Numerical(NumericalError::CheckFailed {
                what: "thread pool of the FE eigen-solve",
                detail: e.to_string(),
            })
        })?;
    let fe: Vec<_> = pool
        .install(|| ws.fe_modes(0.0025))?
        .into_iter()
        .filter(|x| x.frequency_hz <= f_max)
        .collect();
    if fe.len() != tmm.len() {
        return m_detail(
            f64::INFINITY,
            format!(
                "{} FE modes vs {} transfer-matrix modes",
                fe.len(),
                tmm.len()
            ),
        );
    }
    let worst = fe
        .iter()
        .zip(&tmm)
        .skip(1)
        .map(|(a, b)| (a.frequency_hz - b.frequency_hz).abs() / b.frequency_hz)
        .fold(0.0, f64::max);
    m_detail(worst, format!("{} symmetric modes", tmm.len()))
}

fn wheelset_mass(ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let sys = &ctx.system;
    m(sys.modes().total_mass())
}

fn hertz_constant_elliptic(_ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let r = |k: &str| reference_value(&format!("closed_forms.toml:hertz.{k}"));
    m(crate::contact::hertz_constant(
        r("wheel_radius_m")?,
        r("rail_crown_radius_m")?,
        r("young_modulus_pa")?,
        r("poisson_ratio")?,
    )?)
}

fn contact_stiffness(_ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let r = |k: &str| reference_value(&format!("closed_forms.toml:hertz.{k}"));
    m(
        Contact::from_constant(r("paper_hertz_constant_n_per_m1_5")?, r("static_load_n")?)?
            .linear_stiffness(),
    )
}

fn green_transform(ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let track = ctx.system.track();
    let dt = 1e-5;
    let g = TrackGreen::new(track, 84.0, dt, 1 << 17, &GreenOptions::default())?;
    let w = g.weights();
    let mut worst: f64 = 0.0;
    for f in log_band(10.0, 3000.0, 30) {
        let om = TWO_PI * f;
        let rot = Complex64::from_polar(1.0, -om * dt);
        let mut z = Complex64::new(1.0, 0.0);
        let mut s = Complex64::new(0.0, 0.0);
        for (k, wk) in w.iter().enumerate() {
            if k % 256 == 0 {
                z = Complex64::from_polar(1.0, -om * dt * k as f64);
            }
            s += wk * z;
            z *= rot;
        }
        let a = track.receptance(om, 84.0)?;
        worst = worst.max((s / sinc2(0.5 * om * dt) - a).norm() / a.norm());
    }
    m(worst)
}

fn green_static_limit(ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let track = ctx.system.track();
    let g = TrackGreen::new(track, 0.0, 1e-5, 1 << 17, &GreenOptions::default())?;
    let sum: f64 = g.weights().iter().sum();
    let kga = ctx.config.track.rail_shear().map(|s| s.shear_stiffness_n);
    m_exp(
        sum,
        two_layer_static_receptance(&ctx.config.track.physics(), kga)?,
        format!("FFT window {} s", g.diagnostics().window_s),
    )
}

fn zero_roughness(ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let sys = &ctx.system;
    let mut s = RunSettings::from_config(&ctx.config);
    s.duration = Some(0.1);
    let solver = Solver::new(sys, s.resolve(sys)?)?;
    let r = solver.run(0.0)?;
    let q0 = sys.contact().static_load();
    m(r.history
        .q
        .iter()
        .map(|q| (q - q0).abs() / q0)
        .fold(0.0, f64::max))
}

fn mean_force(ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let sys = &ctx.system;
    // the identity holds once the transient has decayed: march the
    // reference case over the decay time of the slowest wheelset
    // mode plus 40 cycles (not stopped at the steady state)
    let v = ctx.config.excitation.velocity_m_per_s;
    let mut s = RunSettings::from_config(&ctx.config);
    s.duration =
        Some(crate::time_domain::settings::decay_time(sys) + 40.0 * s.wavelength / s.velocity);
    let r = crate::time_domain::run(sys, &s)?;
    m_detail(r.summary.q_mean_n, format!("at {v} m/s"))
}

fn fast_vs_direct(ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let sys = &ctx.system;
    let mut s = RunSettings::from_config(&ctx.config);
    s.amplitude = 100e-6;
    s.duration = Some(0.05);
    let run = s.resolve(sys)?;
    let solver = Solver::new(sys, run)?;
    let g = solver.kernels().combined.clone();
    let n = run.steps;
    let c = sys.contact();
    let mc = MarchContact::about_static_load(c);
    let drive = run.roughness(s.amplitude)?;
    let conv_err = |e: crate::convolution::ConvolutionError| {
        Error::Numerical(NumericalError::CheckFailed {
            what: "convolution engine",
            detail: e.to_string(),
        })
    };
    let plan = FastConvolutionPlan::new(&g, n).map_err(conv_err)?;
    let mut fast = KernelResponse::new(FastConvolution::new(&plan), g[0]);
    let mut direct = KernelResponse::new(DirectConvolution::new(&g, n).map_err(conv_err)?, g[0]);
    let (mut qf, mut df, mut qd, mut dd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let sf = march(&mut fast, mc, &drive, run.dt, &mut qf, &mut df)?;
    march(&mut direct, mc, &drive, run.dt, &mut qd, &mut dd)?;
    let worst = qf
        .iter()
        .zip(&qd)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
        / c.static_load();
    m_detail(
        worst,
        format!("{n} steps, {} without contact", sf.steps_without_contact),
    )
}

fn time_step_order(ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let base = RunSettings::from_config(&ctx.config);
    let period = base.wavelength / base.velocity;
    // the three time steps run in parallel
    let q = in_order(
        [24.0, 48.0, 96.0]
            .par_iter()
            .map(|n| -> Result<f64, Error> {
                let mut s = base.clone();
                s.time_step = Some(period / n);
                s.duration = Some(1.0);
                Ok(crate::time_domain::run(&ctx.system, &s)?.summary.q_max_n)
            })
            .collect(),
    )?;
    let order = ((q[0] - q[1]) / (q[1] - q[2])).abs().log2();
    m_detail(
        order,
        format!("Q_max = {:.3}, {:.3}, {:.3} N", q[0], q[1], q[2]),
    )
}

fn fd_td_amplitude(ctx: &Context, spec: &CaseSpec) -> Result<Measured, Error> {
    let v = arg(spec, "velocity")?;
    let td = &ctx
        .small_run(SMALL_AMPLITUDE_M, v)
        .ok_or_else(|| not_prepared("the small-amplitude run"))?
        .summary;
    m_exp(
        td.dynamic_force_amplitude_n,
        td.fd_force_amplitude_n,
        format!("relative gap of the fundamental {:.2e}", td.fd_gap_relative),
    )
}

fn fd_td_phase(ctx: &Context, spec: &CaseSpec) -> Result<Measured, Error> {
    let v = arg(spec, "velocity")?;
    // the run and the frequency-domain prediction at the same amplitude
    let run = ctx
        .small_run(SMALL_AMPLITUDE_M, v)
        .ok_or_else(|| not_prepared("the small-amplitude run"))?;
    let (td, fd) = (&run.summary, &run.linear);
    // compare modulo 360 degrees
    let mut d = td.force_fundamental_phase_deg - fd.force_phase_deg;
    d -= 360.0 * (d / 360.0).round();
    m_exp(fd.force_phase_deg + d, fd.force_phase_deg, String::new())
}

fn fd_td_nonlinear_scaling(ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let e = |a: f64| -> Result<f64, Error> {
        let s = &ctx
            .small_run(a, SCALING_VELOCITY)
            .ok_or_else(|| not_prepared("the scaling runs"))?
            .summary;
        Ok((s.q_max_n + s.q_min_n - 2.0 * s.q0_n) / (s.q_max_n - s.q_min_n))
    };
    let (e1, e0) = (e(SCALING_AMPLITUDE_M)?, e(SMALL_AMPLITUDE_M)?);
    m_detail(
        e1 / e0,
        format!("asymmetry measure {e0:.3e} at 0.1 um, {e1:.3e} at 1 um"),
    )
}

fn paper_fd_peak_frequency(ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let sys = &ctx.system;
    let st = &ctx.config.study;
    let p = crate::frequency::sweep_peak(
        sys,
        ctx.config.excitation.wavelength_m,
        st.velocity_min_m_per_s,
        st.velocity_max_m_per_s,
    )?;
    m_detail(
        p.f_hz,
        format!(
            "critical velocity {:.2} m/s, |dQ/r| = {:.4e} N/m{}",
            p.critical_velocity_m_per_s,
            p.force_per_roughness_n_per_m,
            if p.at_band_edge { " (band edge)" } else { "" }
        ),
    )
}

fn paper_critical_velocity(ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let h = critical(ctx)?;
    m_detail(
        h.critical_velocity_m_per_s,
        format!("refined {:.2} m/s", h.critical_velocity_refined_m_per_s),
    )
}

fn paper_q_max(ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    m(critical(ctx)?.q_max_n)
}

fn paper_q_min(ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    m(critical(ctx)?.q_min_n)
}

fn paper_asymmetry(ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    m(critical(ctx)?.asymmetry)
}

fn paper_antiphase(ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let h = critical(ctx)?;
    let p = point_at(ctx, h.critical_velocity_m_per_s)?;
    m(p.summary.wheel_rail_phase_deg.abs())
}

fn paper_rail_above_wheel(ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let h = critical(ctx)?;
    let p = point_at(ctx, h.critical_velocity_m_per_s)?;
    m(p.summary.z_rail_amplitude_m / p.summary.z_wheel_amplitude_m)
}

fn paper_asymmetry_above_one(ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let (v, a) = ctx
        .sweep
        .iter()
        .map(|p| (p.summary.velocity_m_per_s, p.summary.asymmetry))
        .fold(
            (f64::NAN, f64::INFINITY),
            |b, x| if x.1 < b.1 { x } else { b },
        );
    m_detail(a, format!("at {v} m/s"))
}

fn paper_asymmetry_largest_at_critical(ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let h = critical(ctx)?;
    m_detail(
        h.max_asymmetry_velocity_m_per_s - h.critical_velocity_m_per_s,
        format!(
            "largest asymmetry {:.4} at {} m/s",
            h.max_asymmetry, h.max_asymmetry_velocity_m_per_s
        ),
    )
}

/// The run at 84 m/s: the sweep's point, or a run of its own.
fn summary_at_84(ctx: &Context) -> Result<RunSummary, Error> {
    Ok(
        match ctx
            .sweep
            .iter()
            .find(|p| (p.summary.velocity_m_per_s - 84.0).abs() < 1e-9)
        {
            Some(p) => p.summary.clone(),
            None => {
                let mut s = RunSettings::from_config(&ctx.config);
                s.velocity = 84.0;
                crate::time_domain::run(&ctx.system, &s)?.summary
            }
        },
    )
}

fn reference_q_max(ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    m(summary_at_84(ctx)?.q_max_n)
}

fn reference_q_min(ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    m(summary_at_84(ctx)?.q_min_n)
}

fn wheelset_mode(ctx: &Context, spec: &CaseSpec) -> Result<Measured, Error> {
    let sys = &ctx.system;
    let i = arg(spec, "index")? as usize;
    let modes = sys.modes().modes();
    match modes.get(i) {
        Some(x) => m(x.frequency_hz),
        None => m_detail(f64::NAN, format!("only {} modes", modes.len())),
    }
}
