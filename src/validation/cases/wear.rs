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
use crate::wear::{apply_wear, DiscreteTransfer, GrowthModel};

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
///
/// With `transfer` [`DiscreteTransfer::Sidebands`] the linear rate is the
/// one with sidebands; the detail then gives the bay-averaged rate's gap too.
fn loop_band_growth(
    cfg: &mut Config,
    spec: &CaseSpec,
    what: &str,
    transfer: DiscreteTransfer,
) -> Result<Measured, Error> {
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
    let model = GrowthModel::new(&system, law).with_discrete_transfer(transfer);
    let mut bins = Vec::new();
    for &fc in &centres {
        bins.extend(initial.band_harmonics(fc));
    }
    let ls: Vec<f64> = bins.iter().map(|&m| length / m as f64).collect();
    let rates = model.velocity_row(v, &ls)?;
    let rate_with = |bay_averaged: bool| {
        let rates = &rates;
        let bins = &bins;
        move |m: usize| {
            bins.iter()
                .position(|&b| b == m)
                .map(|i| {
                    if bay_averaged {
                        rates[i].growth_rate_bay_averaged
                    } else {
                        rates[i].growth_rate_per_passage
                    }
                })
                .unwrap_or(f64::NAN)
        }
    };
    let linear = band_growth_linear(&initial, &centres, &rate_with(false), &xs);
    let linear_ba = band_growth_linear(&initial, &centres, &rate_with(true), &xs);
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
    let also = match (transfer, linear_ba[b]) {
        (DiscreteTransfer::Sidebands { .. }, Some(g_ba)) => {
            let coupled = coupled_band_growth(&model, &initial, &centres, v, per, steps)?;
            let g_c = coupled[b];
            format!(
                " (with sidebands); bay-averaged without sidebands {g_ba:.4e}, a gap of {:.2} %; the linear model of the whole section (every line, its sidebands onto the others, the same {steps} steps of {per} passages) {}",
                100.0 * (fit - g_ba).abs() / g_ba,
                if g_c.is_finite() {
                    format!("{g_c:.4e}, a gap of {:.2} %", 100.0 * (fit - g_c).abs() / g_max)
                } else {
                    "not finite".into()
                }
            )
        }
        _ => String::new(),
    };
    m_detail(
        (fit - g_max).abs() / g_max,
        format!(
            "{what} at {v} m/s, {passes} passages in {steps} steps on a 0.65 m section ({n} samples): fastest-growing band {:.1} mm, loop {fit:.4e}, linear {g_max:.4e} per passage{also}",
            1e3 / centres[b]
        ),
    )
}

/// The linear model of a whole one-bay (or whole-bays) periodic section on
/// the discrete track, stepped as the loop steps: every harmonic `m` of the
/// section (wavenumber `k_m`) drives the force harmonics `D_p(k_m)` at
/// `k_m + 2 pi p / L`, each a harmonic of the section again, and the wear law
/// along the bay (`K_j`, [`crate::wear::wear_kernel_coefficients`]) puts
/// their wear on every harmonic `n`:
/// `w_n = sum_{m, p} H_c(k_m) [D_p r_m K_{n-m-p}(k_n) + conj(D_p r_m) K_{n+m+p}(k_n)]`
/// (the second term the family of `-k_m`); the profile is stepped
/// `r <- r - N w` `steps` times with `N = per` passages and the band
/// amplitudes fitted as the loop's. The diagonal of this model is the rate
/// with sidebands; the rest couples the lines of the section.
fn coupled_band_growth(
    model: &GrowthModel,
    initial: &crate::wear::RailSection,
    centres: &[f64],
    v: f64,
    per: f64,
    steps: usize,
) -> Result<Vec<f64>, Error> {
    use crate::wear::{log_growth_fit, wear_kernel_coefficients};
    let system_pt = model.system().track().periodic();
    let Some(pt) = system_pt else {
        return Err(NumericalError::CheckFailed {
            what: "coupled section model",
            detail: "not a discrete track".into(),
        }
        .into());
    };
    let length = initial.length_m();
    let bays = (length / pt.spacing_m()).round() as i64;
    // the lines down to half the shortest wavelength of the realisation
    // (the wear of these reaches no further than P bay harmonics)
    let shortest = crate::excitation::Excitation::shortest_wavelength(initial);
    let nh = ((2.0 * length / shortest).floor() as usize).min(initial.heights().len() / 2);
    let (m_h, _) = crate::time_domain::settings::resolve_harmonics(
        pt,
        v,
        None,
        crate::green::periodic::DEFAULT_TRACK_HARMONICS_ACCURACY,
    )?;
    let ls: Vec<f64> = (1..=nh).map(|m| length / m as f64).collect();
    let (resp, q_p) = model.sideband_responses(pt, v, &ls, m_h, m_h)?;
    let jmax = 4 * m_h + 2;
    let kern: Vec<Vec<Complex64>> = (1..=nh)
        .map(|n| wear_kernel_coefficients(model.law(), TWO_PI * n as f64 / length, &q_p, jmax))
        .collect();
    let kj = |n: usize, j: i64| -> Complex64 {
        if j.abs() > jmax as i64 {
            Complex64::new(0.0, 0.0)
        } else {
            kern[n - 1][(j + jmax as i64) as usize]
        }
    };
    let mut r: Vec<Complex64> = (1..=nh).map(|m| initial.harmonic(m)).collect();
    let band_ms = |r: &[Complex64]| -> Vec<f64> {
        centres
            .iter()
            .map(|&fc| {
                initial
                    .band_harmonics(fc)
                    .iter()
                    .map(|&m| 0.5 * r[m - 1].norm_sqr())
                    .sum()
            })
            .collect()
    };
    let mut ms = vec![band_ms(&r)];
    let pi = m_h as i64;
    for _ in 0..steps {
        let mut w = vec![Complex64::new(0.0, 0.0); nh];
        for (mi, s) in resp.iter().enumerate() {
            let m = mi as i64 + 1;
            let hc = model.contact_filter(TWO_PI * m as f64 / length);
            for p in -pi..=pi {
                // sideband p of line m is the line m + p bays' harmonics on
                let f = hc * s.at(p) * r[mi];
                let shift = m + p * bays;
                for (ni, wn) in w.iter_mut().enumerate() {
                    let n = ni as i64 + 1;
                    // the fold j counts bay harmonics: n - shift must be a multiple of `bays`
                    let d1 = n - shift;
                    if d1 % bays == 0 {
                        *wn += f * kj(ni + 1, d1 / bays);
                    }
                    let d2 = n + shift;
                    if d2 % bays == 0 {
                        *wn += f.conj() * kj(ni + 1, d2 / bays);
                    }
                }
            }
        }
        for (x, wn) in r.iter_mut().zip(&w) {
            *x -= per * wn;
        }
        ms.push(band_ms(&r));
    }
    let xs: Vec<f64> = (0..=steps).map(|i| per * i as f64).collect();
    Ok((0..centres.len())
        .map(|b| {
            let amps: Vec<f64> = ms.iter().map(|m| m[b].sqrt()).collect();
            log_growth_fit(&xs, &amps).unwrap_or(f64::NAN)
        })
        .collect())
}

/// The longest wavelength of the realisation, m.
fn e_max(cfg: &Config) -> f64 {
    cfg.excitation.max_wavelength_m
}

/// [`loop_band_growth`] on the slab track.
pub(super) fn wear_loop_bands_slab(ctx: &Context, spec: &CaseSpec) -> Result<Measured, Error> {
    let mut cfg = continuous_config(ctx);
    loop_band_growth(&mut cfg, spec, "slab", DiscreteTransfer::BayAveraged)
}

/// [`loop_band_growth`] on the `slab-discrete` preset against the
/// bay-averaged rate (no sidebands).
pub(super) fn wear_loop_bands_discrete(ctx: &Context, spec: &CaseSpec) -> Result<Measured, Error> {
    let mut cfg = discrete_config(ctx, "slab-discrete")?;
    loop_band_growth(
        &mut cfg,
        spec,
        "slab-discrete",
        DiscreteTransfer::BayAveraged,
    )
}

/// [`loop_band_growth`] on the `slab-discrete` preset against the rate
/// with sidebands (the default of `wheelrail growth`).
pub(super) fn wear_loop_bands_discrete_sidebands(
    ctx: &Context,
    spec: &CaseSpec,
) -> Result<Measured, Error> {
    let mut cfg = discrete_config(ctx, "slab-discrete")?;
    loop_band_growth(
        &mut cfg,
        spec,
        "slab-discrete",
        DiscreteTransfer::sidebands(),
    )
}

/// Share of the critical speed the limit case runs at when its velocity is
/// above it (a finer bay of the same track has a lower critical speed).
const SPEED_SHARE_OF_CRITICAL: f64 = 0.6;

/// The limits of the rate with sidebands: on the continuous (slab) track it
/// is the rate itself, bit for bit (if not, the case errs); on the
/// `slab-discrete` track with the support spacing `L` divided by 1, 2, 4
/// (every per-support value scaled with `L`: the same track per unit
/// length) the largest `|G_sb - G_ba|` over 20..200 mm at the case's
/// velocity, relative to the largest `|G_ba|`, falls towards 0 (the
/// support modulation vanishes with `L`). Measured: that gap at `L / 4`; the
/// detail gives all three (they must fall, else the case errs).
pub(super) fn wear_sidebands_limits(ctx: &Context, spec: &CaseSpec) -> Result<Measured, Error> {
    let v = arg(spec, "velocity")?;
    let ls = wavelengths(0.02, 0.2, 0.005);
    // the continuous track: bit-identical
    let cfg = continuous_config(ctx);
    let system = System::from_config(&cfg)?;
    let law = cfg.wear.law(&cfg.contact)?;
    let plain = GrowthModel::new(&system, law).velocity_row(v, &ls)?;
    let with = GrowthModel::new(&system, law)
        .with_discrete_transfer(DiscreteTransfer::sidebands())
        .velocity_row(v, &ls)?;
    if plain != with {
        return Err(NumericalError::CheckFailed {
            what: "growth rate with sidebands",
            detail: "on the continuous track it differs from the rate without".into(),
        }
        .into());
    }
    let base = discrete_config(ctx, "slab-discrete")?;
    let mut gaps = Vec::new();
    let mut speeds = Vec::new();
    for div in [1.0, 2.0, 4.0] {
        let mut cfg = base.clone();
        let t = &mut cfg.track;
        t.support_spacing_m /= div;
        t.support_pad_stiffness_n_per_m /= div;
        t.support_pad_damping_n_s_per_m /= div;
        t.support_mass_kg = t.support_mass_kg.map(|m| m / div);
        t.support_foundation_stiffness_n_per_m =
            t.support_foundation_stiffness_n_per_m.map(|k| k / div);
        t.support_foundation_damping_n_s_per_m =
            t.support_foundation_damping_n_s_per_m.map(|c| c / div);
        let system = System::from_config(&cfg)?;
        let law = cfg.wear.law(&cfg.contact)?;
        // below the critical speed of the finer tracks
        let v = v.min(SPEED_SHARE_OF_CRITICAL * system.track().critical_speed());
        speeds.push(v);
        let row = GrowthModel::new(&system, law)
            .with_discrete_transfer(DiscreteTransfer::sidebands())
            .velocity_row(v, &ls)?;
        let scale = row
            .iter()
            .map(|p| p.growth_rate_bay_averaged.abs())
            .fold(0.0, f64::max);
        let gap = row
            .iter()
            .map(|p| (p.growth_rate_per_passage - p.growth_rate_bay_averaged).abs())
            .fold(0.0, f64::max);
        gaps.push((cfg.track.support_spacing_m, gap / scale));
    }
    let detail = format!(
        "20..200 mm; continuous track bit-identical at {v} m/s; slab-discrete max |G_sb - G_ba| / max |G_ba| = {}",
        gaps.iter()
            .zip(&speeds)
            .map(|((l, g), v)| format!("{g:.3e} at L = {l:.4} m ({v:.1} m/s)"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    if !gaps.windows(2).all(|w| w[1].1 < w[0].1) {
        return Err(NumericalError::CheckFailed {
            what: "growth rate with sidebands",
            detail: format!("the gap to the bay-averaged rate does not fall with L: {detail}"),
        }
        .into());
    }
    m_detail(gaps[gaps.len() - 1].1, detail)
}
