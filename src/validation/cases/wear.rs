//! The evaluators of corrugation growth (docs/model.md §13): the limits of
//! the wear law, the linear growth rate against the wear of a time-domain
//! run on a harmonic corrugation (the independent check), the phase rule,
//! and where the fastest growth lies on the slab and the discrete tracks.

use num_complex::Complex64;

use super::super::{CaseSpec, Context};
use super::{arg, m_detail, m_exp, Measured, TWO_PI};
use crate::config::Config;
use crate::error::{Error, NumericalError};
use crate::system::System;
use crate::time_domain::{ParametricState, RunSettings, Solver};
use crate::wear::{apply_wear, GrowthModel};

/// The configuration of the slab-track cases: the one under test if its
/// track is continuous, else the defaults with its `[wear]` section.
fn continuous_config(ctx: &Context) -> Config {
    if ctx.system.track().periodic().is_none() {
        ctx.config.clone()
    } else {
        Config {
            wear: ctx.config.wear.clone(),
            ..Config::default()
        }
    }
}

/// A discrete preset with the `[wear]` section under test.
fn discrete_config(ctx: &Context, preset: &str) -> Result<Config, Error> {
    let mut cfg = Config::preset(preset)?;
    cfg.wear = ctx.config.wear.clone();
    Ok(cfg)
}

/// Wavelengths `from..=to` in steps of `step`, m.
fn wavelengths(from: f64, to: f64, step: f64) -> Vec<f64> {
    let n = ((to - from) / step + 1e-9).floor() as usize;
    (0..=n).map(|i| from + step * i as f64).collect()
}

/// Largest `|G|` over a grid with zero creepage and with zero wear
/// coefficient (each alone).
pub(super) fn wear_no_growth_limits(ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let mut worst: f64 = 0.0;
    let ls = wavelengths(0.02, 0.2, 0.01);
    let vs = [20.0, 50.0, 90.0];
    for which in 0..2 {
        let mut cfg = continuous_config(ctx);
        if which == 0 {
            cfg.wear.creepage = 0.0;
        } else {
            cfg.wear.wear_coefficient_m3_per_j = 0.0;
        }
        let system = System::from_config(&cfg)?;
        let law = cfg.wear.law(&cfg.contact)?;
        let map = GrowthModel::new(&system, law).map(&vs, &ls)?;
        for p in &map.points {
            worst = worst.max(p.growth_rate_per_passage.abs());
        }
        if map.fastest_growing().iter().any(Option::is_some) {
            worst = worst.max(1.0);
        }
    }
    m_detail(
        worst,
        "creepage 0 and k_w = 0, 3 speeds x 19 wavelengths".into(),
    )
}

/// A uniform wear applied to a harmonic profile: the largest change of the
/// roughness (m) relative to its amplitude, and the rail comes down by the
/// wear.
pub(super) fn wear_uniform_lowering(ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let cfg = continuous_config(ctx);
    let law = cfg.wear.law(&cfg.contact)?;
    let a = 30e-6;
    let n = 2000;
    let h = 0.08 / 200.0;
    let r0: Vec<f64> = (0..n)
        .map(|i| a * (TWO_PI * i as f64 * h / 0.08).sin())
        .collect();
    let w = law.wear_profile(&vec![cfg.contact.static_load_n; n], h, true);
    let mut r = r0.clone();
    let lowered = apply_wear(&mut r, &w);
    let change = r
        .iter()
        .zip(&r0)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / a;
    if !((lowered / law.static_depth() - 1.0).abs() < 1e-12) {
        return Err(NumericalError::CheckFailed {
            what: "uniform wear",
            detail: format!(
                "the rail came down by {lowered:e} m, the wear is {:e} m",
                law.static_depth()
            ),
        }
        .into());
    }
    m_detail(
        change,
        format!("rail lowered by {lowered:.4e} m per passage"),
    )
}

/// The growth rate from the wear of one time-domain run: the steady window
/// of a run at `amplitude` (m), the wear of its force history along the
/// rail ([`crate::wear::WearLaw::wear_profile`], periodic over whole
/// cycles), the change of the corrugation's harmonic `-Re(w^ / r^)`; and
/// the phase of the force's fundamental relative to the roughness (deg).
fn time_domain_rate(
    cfg: &Config,
    system: &System,
    v: f64,
    lambda: f64,
    amplitude: f64,
) -> Result<(f64, f64), Error> {
    let law = cfg.wear.law(&cfg.contact)?;
    let mut s = RunSettings::from_config(cfg);
    s.velocity = v;
    s.wavelength = lambda;
    s.amplitude = amplitude;
    let run = s.resolve(system)?;
    let solver = Solver::new(system, run)?;
    let r = solver.run(amplitude)?;
    let hist = &r.history;
    let dt = hist.dt;
    let per_cycle = (lambda / (v * dt)).round() as usize;
    let start = (r.steady.start_s / dt).round() as usize;
    let n = r.steady.cycles * per_cycle;
    if per_cycle < 8 || start + n > hist.q.len() || n == 0 {
        return Err(NumericalError::CheckFailed {
            what: "time-domain wear",
            detail: format!(
                "no whole steady cycles in the record ({} steps, start {start}, {n} wanted)",
                hist.q.len()
            ),
        }
        .into());
    }
    let q = &hist.q[start..start + n];
    let rough = &hist.roughness[start..start + n];
    let w = law.wear_profile(q, v * dt, true);
    let k = TWO_PI / lambda;
    let proj = |y: &[f64]| -> Complex64 {
        y.iter()
            .enumerate()
            .map(|(i, &x)| x * Complex64::from_polar(1.0, -k * v * dt * i as f64))
            .sum::<Complex64>()
            * (2.0 / n as f64)
    };
    let (w_hat, r_hat) = (proj(&w), proj(rough));
    let q_hat = proj(q);
    Ok((-(w_hat / r_hat).re, (q_hat / r_hat).arg().to_degrees()))
}

/// The independent check of the linear rate: `|G_td - G| / |G|` at the
/// case's velocity and wavelength, `G_td` from the wear of a time-domain
/// run at a small amplitude (expected: the linear `G`).
pub(super) fn wear_linear_vs_time_domain(
    ctx: &Context,
    spec: &CaseSpec,
) -> Result<Measured, Error> {
    let (v, lambda, a) = (
        arg(spec, "velocity")?,
        arg(spec, "wavelength")?,
        arg(spec, "amplitude")?,
    );
    let cfg = continuous_config(ctx);
    let system = System::from_config(&cfg)?;
    let model = GrowthModel::new(&system, cfg.wear.law(&cfg.contact)?);
    let g = model.velocity_row(v, &[lambda])?[0].growth_rate_per_passage;
    let (g_td, phase) = time_domain_rate(&cfg, &system, v, lambda, a)?;
    m_exp(
        g_td,
        g,
        format!(
            "V = {v} m/s, lambda = {:.1} mm, a = {:.3} um: time domain {g_td:.6e}, linear {g:.6e} per passage, force phase {phase:.1} deg",
            lambda * 1e3,
            a * 1e6
        ),
    )
}

/// The map is independent of the amplitude in the linear range:
/// `|G_td(a2) / G_td(a1) - 1|` from two time-domain runs.
pub(super) fn wear_amplitude_independence(
    ctx: &Context,
    spec: &CaseSpec,
) -> Result<Measured, Error> {
    let (v, lambda) = (arg(spec, "velocity")?, arg(spec, "wavelength")?);
    let (a1, a2) = (arg(spec, "amplitude")?, arg(spec, "amplitude2")?);
    let cfg = continuous_config(ctx);
    let system = System::from_config(&cfg)?;
    let (g1, _) = time_domain_rate(&cfg, &system, v, lambda, a1)?;
    let (g2, _) = time_domain_rate(&cfg, &system, v, lambda, a2)?;
    m_detail(
        (g2 / g1 - 1.0).abs(),
        format!(
            "{:.3} um: {g1:.6e}, {:.3} um: {g2:.6e} per passage",
            a1 * 1e6,
            a2 * 1e6
        ),
    )
}

/// The phase rule in the time domain: at each of the case's wavelengths
/// (the `wavelength*` arguments) the time-domain rate is positive exactly
/// where the force's fundamental lags the roughness by 90..270 degrees
/// (`cos(phase) < 0`; the wear filter is positive there). Returns the number
/// of wavelengths that break the rule.
pub(super) fn wear_phase_rule(ctx: &Context, spec: &CaseSpec) -> Result<Measured, Error> {
    let v = arg(spec, "velocity")?;
    let a = arg(spec, "amplitude")?;
    let cfg = continuous_config(ctx);
    let system = System::from_config(&cfg)?;
    let law = cfg.wear.law(&cfg.contact)?;
    let mut broken = 0usize;
    let mut detail = Vec::new();
    let mut grew = 0usize;
    for (name, lambda) in spec
        .args
        .iter()
        .filter(|(k, _)| k.starts_with("wavelength"))
    {
        let (g, phase) = time_domain_rate(&cfg, &system, v, *lambda, a)?;
        let hw = law.wear_filter(TWO_PI / lambda);
        let grows = hw * phase.to_radians().cos() < 0.0;
        if grows != (g > 0.0) {
            broken += 1;
        }
        grew += usize::from(g > 0.0);
        detail.push(format!(
            "{name} {} mm ({:.0} Hz): phase {phase:.1} deg, G {g:.3e}",
            lambda * 1e3,
            v / lambda
        ));
    }
    if grew == 0 || grew == detail.len() {
        // the rule must be seen on both sides
        broken += 1;
        detail.push("the wavelengths do not include both growth and decay".into());
    }
    m_detail(broken as f64, detail.join("; "))
}

/// On the slab track the fastest-growing wavelength follows a constant
/// frequency: `(max f - min f) / mean f` of `f = V / lambda_fastest` over
/// the speeds 40..100 m/s.
pub(super) fn wear_slab_constant_frequency(
    ctx: &Context,
    _spec: &CaseSpec,
) -> Result<Measured, Error> {
    let cfg = continuous_config(ctx);
    let system = System::from_config(&cfg)?;
    let model = GrowthModel::new(&system, cfg.wear.law(&cfg.contact)?);
    let vs = [40.0, 60.0, 80.0, 100.0];
    let ls = wavelengths(0.02, 0.25, 0.0005);
    let map = model.map(&vs, &ls)?;
    let mut fs = Vec::new();
    for (v, l) in vs.iter().zip(map.fastest_growing()) {
        let Some(l) = l else {
            return Err(NumericalError::CheckFailed {
                what: "fastest-growing wavelength",
                detail: format!("nothing grows at {v} m/s"),
            }
            .into());
        };
        fs.push(v / l);
    }
    let (lo, hi) = fs
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &f| (a.min(f), b.max(f)));
    let mean = fs.iter().sum::<f64>() / fs.len() as f64;
    let f_res = crate::frequency::contact_resonance_hz(&system, 80.0)?;
    m_detail(
        (hi - lo) / mean,
        format!(
            "V / lambda_fastest = {} Hz at 40, 60, 80, 100 m/s (peak of |dQ/r| at 80 m/s: {f_res:.0} Hz)",
            fs.iter()
                .map(|f| format!("{f:.0}"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    )
}

/// The frequency (Hz) and wavelength (m) of the largest rate along the bay
/// with the excitation frequency in `[f_lo, f_hi]` Hz, at `v` (m/s).
fn bay_peak(model: &GrowthModel, v: f64, f_lo: f64, f_hi: f64) -> Result<(f64, f64), Error> {
    let ls = wavelengths(v / f_hi, v / f_lo, 0.0005);
    let row = model.velocity_row(v, &ls)?;
    let best = row
        .iter()
        .filter(|p| p.f_hz >= f_lo && p.f_hz <= f_hi)
        .max_by(|a, b| a.growth_rate_bay_max.total_cmp(&b.growth_rate_bay_max))
        .ok_or_else(|| NumericalError::CheckFailed {
            what: "pinned-pinned growth",
            detail: format!("no wavelength in {f_lo:.0}..{f_hi:.0} Hz at {v} m/s"),
        })?;
    Ok((best.f_hz, best.wavelength_m))
}

/// On a discrete preset (`preset` argument index: 0 slab-discrete, 1
/// ballasted-discrete) the largest growth along the bay in
/// `0.7..1.5 f_pp` lies just above the pinned-pinned frequency at every
/// speed: the largest `|f / f_pp - 1|` over 40, 70, 100 m/s.
pub(super) fn wear_discrete_pinned_pinned(
    ctx: &Context,
    spec: &CaseSpec,
) -> Result<Measured, Error> {
    let preset = if arg(spec, "preset")? == 0.0 {
        "slab-discrete"
    } else {
        "ballasted-discrete"
    };
    let cfg = discrete_config(ctx, preset)?;
    let system = System::from_config(&cfg)?;
    let f_pp = system
        .track()
        .periodic()
        .map(|p| p.pinned_pinned_frequency_hz())
        .ok_or_else(|| NumericalError::CheckFailed {
            what: "discrete preset",
            detail: format!("{preset} is not a discrete track"),
        })?;
    let model = GrowthModel::new(&system, cfg.wear.law(&cfg.contact)?);
    let mut worst: f64 = 0.0;
    let mut fs = Vec::new();
    for v in [40.0, 70.0, 100.0] {
        let (f, _) = bay_peak(&model, v, 0.7 * f_pp, 1.5 * f_pp)?;
        worst = worst.max((f / f_pp - 1.0).abs());
        fs.push(format!("{f:.0}"));
    }
    m_detail(
        worst,
        format!(
            "{preset}: f_pp = {f_pp:.0} Hz; largest growth along the bay at {} Hz (40, 70, 100 m/s)",
            fs.join(", ")
        ),
    )
}

/// The fastest-growing wavelength near the pinned-pinned frequency on the
/// ballasted discrete preset at the case's velocity (m), to compare with
/// Nielsen (2003).
pub(super) fn wear_pinned_pinned_wavelength(
    ctx: &Context,
    spec: &CaseSpec,
) -> Result<Measured, Error> {
    let v = arg(spec, "velocity")?;
    let cfg = discrete_config(ctx, "ballasted-discrete")?;
    let system = System::from_config(&cfg)?;
    let f_pp = system
        .track()
        .periodic()
        .map(|p| p.pinned_pinned_frequency_hz())
        .unwrap_or(f64::NAN);
    let model = GrowthModel::new(&system, cfg.wear.law(&cfg.contact)?);
    let (f, l) = bay_peak(&model, v, 0.7 * f_pp, 1.5 * f_pp)?;
    m_detail(
        l,
        format!(
            "ballasted-discrete at {v} m/s: largest growth along the bay at {:.1} mm ({f:.0} Hz; f_pp = {f_pp:.0} Hz)",
            l * 1e3
        ),
    )
}

/// The wear loop against the linear rate per band: a random profile of the
/// ISO 3095 spectrum (20 dB down: the linear range) on a section of one bay
/// (0.65 m) with the case's shortest and longest wavelengths, passed
/// `steps` times at the case's velocity, each step standing for
/// `passes / steps` passages ([`crate::wear::wear_pass`]); the growth per
/// band fitted over the steps ([`crate::wear::log_growth_fit`]) against the
/// linear prediction of the same fit ([`crate::wear::band_growth_linear`]).
/// Measured: `|fit - linear| / G_max` at the fastest-growing band, `G_max`
/// its linear rate (the largest of the bands).
fn loop_band_growth(cfg: &mut Config, spec: &CaseSpec, what: &str) -> Result<Measured, Error> {
    use crate::config::ExcitationKind;
    use crate::wear::{band_growth_linear, log_growth_fit, wear_pass, RailSection};
    let v = arg(spec, "velocity")?;
    let passes = arg(spec, "passes")?;
    let steps = arg(spec, "steps")? as usize;
    let e = &mut cfg.excitation;
    e.kind = ExcitationKind::Spectrum;
    e.spectrum = "iso3095_2013".into();
    e.level_offset_db = -20.0;
    e.length_m = 0.65;
    e.min_wavelength_m = arg(spec, "min_wavelength")?;
    e.max_wavelength_m = arg(spec, "max_wavelength")?;
    let system = System::from_config(cfg)?;
    let law = cfg.wear.law(&cfg.contact)?;
    let profile = cfg.excitation.random_profile(&cfg.contact)?;
    // one period of the realisation, 16 samples per shortest wavelength
    let (length, x0) = (profile.length(), profile.lead_in());
    let shortest = crate::excitation::Excitation::shortest_wavelength(&profile);
    let n = 2 * ((length / shortest * 8.0).ceil() as usize);
    let h = length / n as f64;
    let heights = (0..n)
        .map(|j| crate::excitation::Excitation::roughness(&profile, x0 + j as f64 * h))
        .collect();
    let initial = RailSection::new(h, heights, shortest)?;
    let mut s = RunSettings::from_config(cfg);
    s.velocity = v;
    // as the wear loop: the smooth rail's wear is taken out sample by sample
    s.parametric_state = ParametricState::SmoothMarch;
    let solver = Solver::new(&system, s.resolve_for(&system, &initial)?)?;
    let centres = initial.band_centres_per_m();
    let mut section = initial.clone();
    let mut xs = vec![0.0];
    let mut ms = vec![section.band_mean_squares(&centres)];
    let per = passes / steps as f64;
    for i in 1..=steps {
        wear_pass(&solver, &law, &mut section, v, per)?;
        xs.push(per * i as f64);
        ms.push(section.band_mean_squares(&centres));
    }
    let model = GrowthModel::new(&system, law);
    let mut bins = Vec::new();
    for &fc in &centres {
        bins.extend(initial.band_harmonics(fc));
    }
    let ls: Vec<f64> = bins.iter().map(|&m| length / m as f64).collect();
    let rates = model.velocity_row(v, &ls)?;
    let rate = |m: usize| {
        bins.iter()
            .position(|&b| b == m)
            .map(|i| rates[i].growth_rate_per_passage)
            .unwrap_or(f64::NAN)
    };
    let linear = band_growth_linear(&initial, &centres, &rate, &xs);
    // the bands of the realisation (the others hold only what the wear of
    // these puts into them)
    let (lo, hi) = (1.0 / e_max(cfg), 1.0 / shortest);
    let mut best: Option<(usize, f64)> = None;
    for (b, &fc) in centres.iter().enumerate() {
        if fc < lo || fc > hi {
            continue;
        }
        if let Some(g) = linear[b] {
            if best.is_none_or(|(_, gb)| g > gb) {
                best = Some((b, g));
            }
        }
    }
    let Some((b, g_max)) = best.filter(|(_, g)| *g > 0.0) else {
        return Err(NumericalError::CheckFailed {
            what: "wear loop bands",
            detail: format!("{what}: no band of the realisation grows at {v} m/s"),
        }
        .into());
    };
    let amps: Vec<f64> = ms.iter().map(|m| m[b].sqrt()).collect();
    let fit = log_growth_fit(&xs, &amps).unwrap_or(f64::NAN);
    m_detail(
        (fit - g_max).abs() / g_max,
        format!(
            "{what} at {v} m/s, {passes} passages in {steps} steps on a 0.65 m section ({n} samples): fastest-growing band {:.1} mm, loop {fit:.4e}, linear {g_max:.4e} per passage",
            1e3 / centres[b]
        ),
    )
}

/// The longest wavelength of the realisation, m.
fn e_max(cfg: &Config) -> f64 {
    cfg.excitation.max_wavelength_m
}

/// [`loop_band_growth`] on the slab track.
pub(super) fn wear_loop_bands_slab(ctx: &Context, spec: &CaseSpec) -> Result<Measured, Error> {
    let mut cfg = continuous_config(ctx);
    loop_band_growth(&mut cfg, spec, "slab")
}

/// [`loop_band_growth`] on the `slab-discrete` preset.
pub(super) fn wear_loop_bands_discrete(ctx: &Context, spec: &CaseSpec) -> Result<Measured, Error> {
    let mut cfg = discrete_config(ctx, "slab-discrete")?;
    loop_band_growth(&mut cfg, spec, "slab-discrete")
}
