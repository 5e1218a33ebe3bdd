//! The evaluators of the excitations (docs/model.md §12): random-phase
//! realisations against their spectrum, the contact filters against their
//! tables, the time-domain band spectra against the linear frequency-domain
//! prediction, the dipped joint against the Jenkins formula, the wheel-flat
//! trend and a single bump against a direct one-degree-of-freedom
//! integration.

use std::sync::Arc;

use super::super::{CaseSpec, Context};
use super::{arg, m_detail, m_exp, Measured, TWO_PI};
use crate::analysis::bands::{
    fd_bands_of, fd_bands_periodic, level_db, periodogram, td_bands, ROUGHNESS_REF_M,
};
use crate::analysis::impact::{impact_peaks, jenkins_p2};
use crate::config::{Config, ExcitationKind};
use crate::contact::Contact;
use crate::error::Error;
use crate::excitation::contact_filter::{
    table_wavelength_m, CnossosFilter, CNOSSOS_100KN_920MM_DB, CNOSSOS_50KN_680MM_DB,
    CNOSSOS_50KN_920MM_DB,
};
use crate::excitation::spectrum::line_band_mean_square;
use crate::excitation::{
    BandSpectrum, ContactFilter, CosineBump, DippedJoint, Excitation, RandomProfile, Smooth,
    WheelFlat,
};
use crate::math::bands::third_octave_centres_hz;
use crate::system::System;
use crate::time_domain::excited::{run_transient_excitation, ExcitedRun};
use crate::time_domain::RunSettings;
use crate::track::WinklerBeam;
use crate::wheelset::WheelsetModes;

/// The level of the cross-validation: the ISO 3095 limit lowered by 40 dB
/// (the dynamic force stays within 1 % of Q0: the Hertz law is linear).
const SMALL_LEVEL_OFFSET_DB: f64 = -40.0;
/// Bands of the TD/FD comparison, Hz (the 100 Hz .. 2.5 kHz).
const FD_TD_BANDS_HZ: (f64, f64) = (100.0, 2500.0);

/// The highest frequency a realisation holds, Hz (above the 2.5 kHz band's
/// upper edge, 2.82 kHz).
const TOP_FREQUENCY_HZ: f64 = 2900.0;
/// Lead-in of the spectrum runs, s: the slowest wheelset mode (damping
/// ratio 0.016, about 80 Hz) decays by e^-4 in 0.5 s, so the start-up
/// transient adds below 0.1 dB to the lowest band of the window.
const LEAD_IN_S: f64 = 0.5;

/// Length of the realisation, m: at 90 m/s the 125 Hz band holds 12 lines
/// of `dk = 2 pi / L`; with 20 m (6 lines) the line sum differs from the
/// band integral of `S |dQ/r|^2` by up to 0.45 dB where `|dQ/r|` has a
/// resonance inside the band (a sampling error of the realisation, the same
/// at any level, not a time-domain error).
const REALISATION_LENGTH_M: f64 = 40.0;

/// The configuration of the small-roughness spectrum runs.
fn spectrum_config(base: &Config, v: f64, offset_db: f64) -> Config {
    let mut c = base.clone();
    let e = &mut c.excitation;
    e.kind = ExcitationKind::Spectrum;
    e.spectrum = "iso3095_2013".into();
    e.level_offset_db = offset_db;
    e.seed = 1.0;
    e.length_m = REALISATION_LENGTH_M;
    // the bands up to 2.5 kHz (upper edge 2.8 kHz) and from 100 Hz (lower
    // edge 89 Hz, 1.01 m at 90 m/s)
    e.min_wavelength_m = v / TOP_FREQUENCY_HZ;
    e.max_wavelength_m = 1.5;
    e.lead_in_m = LEAD_IN_S * v;
    e.velocity_m_per_s = v;
    c
}

/// The discretely supported preset of the band cross-validation.
const DISCRETE_PRESET: &str = "slab-discrete";

/// The TD band levels of force and the FD prediction, dB re 1 N, at the
/// bands of `FD_TD_BANDS_HZ`. On a discretely supported track the TD is
/// the roughness response (the run less the same run on a smooth rail:
/// the parametric force's lines at `n V / L` cancel) and the FD the
/// linear model with sidebands about the parametric steady state of the
/// harmonic balance ([`fd_bands_periodic`]).
fn td_fd_force_bands(cfg: &Config, system: &System) -> Result<Vec<(f64, f64, f64)>, Error> {
    let e = &cfg.excitation;
    let profile = e.random_profile(&cfg.contact)?;
    let spectrum = e.band_spectrum()?;
    let filter = e.filter(&cfg.contact)?;
    let v = e.velocity_m_per_s;
    let centres = third_octave_centres_hz(FD_TD_BANDS_HZ.0, FD_TD_BANDS_HZ.1);
    let settings = RunSettings::from_config(cfg);
    let window = Some(profile.analysis_window_m());
    let run = run_transient_excitation(system, &settings, &profile, "spectrum", window, &centres)?;
    let (lmin, lmax) = (e.min_wavelength_m, e.max_wavelength_m);
    let psd = |k: f64| {
        let l = TWO_PI / k;
        if l < lmin || l > lmax {
            0.0
        } else {
            spectrum.psd(k) * filter.amplitude(k).powi(2)
        }
    };
    let (td, fd) = match system.track().periodic() {
        None => (
            run.summary.bands.force_db.clone(),
            fd_bands_of(system, &centres, v, psd)?,
        ),
        Some(pt) => {
            let smooth = run_transient_excitation(
                system,
                &settings,
                &Smooth(&profile),
                "spectrum",
                window,
                &centres,
            )?;
            let w = run.window.clone();
            let dq: Vec<f64> = run.history.q[w.clone()]
                .iter()
                .zip(&smooth.history.q[w.clone()])
                .map(|(a, b)| a - b)
                .collect();
            let zero = vec![0.0; dq.len()];
            let td = td_bands(&centres, run.history.dt, &zero, &dq, &zero, &zero).force_db;
            let m = settings
                .resolve_for(system, &profile)?
                .track_harmonics
                .unwrap_or(0);
            let source = third_octave_centres_hz(v / lmax, v / lmin);
            let fd = fd_bands_periodic(system, pt, &centres, &source, v, m, m, psd)?;
            (td, fd.bands)
        }
    };
    Ok(centres
        .iter()
        .zip(&td)
        .zip(&fd)
        .map(|((f, td), b)| (*f, *td, level_db(b.force_ms, 1.0)))
        .collect())
}

/// The largest |TD - FD| force band level (dB) at the ISO 3095 limit minus
/// 40 dB, 100 Hz .. 2.5 kHz, on the configured track.
pub(super) fn spectrum_fd_td_bands(ctx: &Context, spec: &CaseSpec) -> Result<Measured, Error> {
    let v = arg(spec, "velocity")?;
    let cfg = spectrum_config(&ctx.config, v, SMALL_LEVEL_OFFSET_DB);
    let bands = td_fd_force_bands(&cfg, &ctx.system)?;
    let worst = bands
        .iter()
        .map(|(f, td, fd)| ((td - fd).abs(), *f, *td, *fd))
        .fold((0.0, 0.0, 0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a });
    m_detail(
        worst.0,
        format!(
            "worst band {:.0} Hz: TD {:.2} dB, FD {:.2} dB re 1 N ({} bands)",
            worst.1,
            worst.2,
            worst.3,
            bands.len()
        ),
    )
}

/// The largest `|TD - FD|` (dB) of `bands` `(f Hz, TD dB, FD dB)` with its
/// band (Hz), and the list `f Hz +d.dd` of every band's `TD - FD`.
fn band_distances(bands: &[(f64, f64, f64)]) -> ((f64, f64), String) {
    let worst = bands
        .iter()
        .map(|(f, td, fd)| ((td - fd).abs(), *f))
        .fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a });
    let list: Vec<String> = bands
        .iter()
        .map(|(f, td, fd)| format!("{f:.0} Hz {:+.2}", td - fd))
        .collect();
    (worst, list.join(", "))
}

/// As [`spectrum_fd_td_bands`] on the discretely supported preset
/// [`DISCRETE_PRESET`] (its own wheelset, track and contact): the TD
/// roughness response against the FD with sidebands, with a realisation
/// of a whole number of bays (the sidebands `f + p V / L` of the lines
/// `f = n V / length` then fall on the FFT bins as well).
pub(super) fn spectrum_fd_td_bands_discrete(
    _ctx: &Context,
    spec: &CaseSpec,
) -> Result<Measured, Error> {
    let v = arg(spec, "velocity")?;
    let base = Config::preset(DISCRETE_PRESET)?;
    let mut cfg = spectrum_config(&base, v, SMALL_LEVEL_OFFSET_DB);
    let bay = cfg.track.support_spacing_m;
    cfg.excitation.length_m = (REALISATION_LENGTH_M / bay).round() * bay;
    let system = System::from_config(&cfg)?;
    let bands = td_fd_force_bands(&cfg, &system)?;
    let (worst, list) = band_distances(&bands);
    m_detail(
        worst.0,
        format!(
            "{DISCRETE_PRESET}, {:.2} m realisation; worst band {:.0} Hz; TD - FD per band (dB): {}",
            cfg.excitation.length_m,
            worst.1,
            list
        ),
    )
}

/// At the full ISO 3095 level: the largest |TD - FD| band distance (dB),
/// where the Hertz law is non-linear (reported, bounded loosely).
pub(super) fn spectrum_full_level_distance(
    ctx: &Context,
    spec: &CaseSpec,
) -> Result<Measured, Error> {
    let v = arg(spec, "velocity")?;
    let cfg = spectrum_config(&ctx.config, v, 0.0);
    let bands = td_fd_force_bands(&cfg, &ctx.system)?;
    let (worst, list) = band_distances(&bands);
    m_detail(
        worst.0,
        format!(
            "worst band {:.0} Hz; TD - FD per band (dB): {}",
            worst.1, list
        ),
    )
}

/// The realisation of the ISO 3095 spectrum on 50 m (3 mm .. 0.5 m).
fn iso_realisation() -> Result<(BandSpectrum, RandomProfile), Error> {
    let s = BandSpectrum::iso3095_2013();
    let p = RandomProfile::new(&s, &ContactFilter::None, 50.0, 0.003, 0.5, 1.0, 7)?;
    Ok((s, p))
}

/// Band mean squares of the realisation from its own samples, with the
/// target band mean squares of the inner bands (4 mm .. 0.4 m).
fn realised_and_target() -> Result<Vec<(f64, f64, f64)>, Error> {
    let (s, p) = iso_realisation()?;
    let g = p.grid();
    let dx = p.length() / g.len() as f64;
    // the periodogram of the samples in space: 'frequency' = 1 / wavelength
    let lines: Vec<(f64, f64, f64)> = periodogram(g, dx)
        .into_iter()
        .map(|(f, ms)| (TWO_PI * f, (2.0 * ms).sqrt(), 0.0))
        .collect();
    let got = line_band_mean_square(&s, &lines);
    Ok(s.wavelengths_m()
        .iter()
        .enumerate()
        .filter(|(_, l)| **l < 0.4 && **l > 0.004)
        .map(|(j, l)| {
            (
                *l,
                got[j],
                ROUGHNESS_REF_M.powi(2) * 10f64.powf(s.levels_db()[j] / 10.0),
            )
        })
        .collect())
}

/// The largest |realised - target| band level (dB) of a 50 m realisation.
pub(super) fn realisation_band_levels(_ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let b = realised_and_target()?;
    let worst = b
        .iter()
        .map(|(l, g, t)| ((10.0 * (g / t).log10()).abs(), *l))
        .fold((0.0, 0.0), |a, x| if x.0 > a.0 { x } else { a });
    m_detail(
        worst.0,
        format!("{} bands, worst at {:.4} m", b.len(), worst.1),
    )
}

/// The realised mean square over the inner bands relative to the target's.
pub(super) fn realisation_mean_square(_ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let b = realised_and_target()?;
    let (g, t) = b.iter().fold((0.0, 0.0), |a, x| (a.0 + x.1, a.1 + x.2));
    m_exp(
        g / t,
        1.0,
        format!("realised {g:.4e} m^2, target {t:.4e} m^2"),
    )
}

/// The largest |filter - table| (dB) of the CNOSSOS-EU filter at its three
/// tabulated wheel loads and diameters.
pub(super) fn cnossos_filter_tables(_ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let mut worst: f64 = 0.0;
    for (q, d, t) in [
        (50e3, 0.92, &CNOSSOS_50KN_920MM_DB),
        (100e3, 0.92, &CNOSSOS_100KN_920MM_DB),
        (50e3, 0.68, &CNOSSOS_50KN_680MM_DB),
    ] {
        let f = ContactFilter::Cnossos(Box::new(CnossosFilter::new(q, d)?));
        for (i, l) in t.iter().enumerate() {
            worst = worst.max((f.level_db(table_wavelength_m(i)) - l).abs());
        }
    }
    m_detail(worst, "3 tables x 35 bands".into())
}

/// `|H - 1|` of the Hertz and CNOSSOS filters at 5 m wavelength (the
/// Hertz filter at the default patch: `k a` = 8e-3).
pub(super) fn filters_long_wavelength(ctx: &Context, _spec: &CaseSpec) -> Result<Measured, Error> {
    let mut c = ctx.config.clone();
    let k = TWO_PI / 5.0;
    let mut worst: f64 = 0.0;
    for kind in [
        crate::config::ContactFilterKind::Hertz1d,
        crate::config::ContactFilterKind::Cnossos,
    ] {
        c.excitation.contact_filter = kind;
        let f = c.excitation.filter(&c.contact)?;
        worst = worst.max((f.amplitude(k) - 1.0).abs());
    }
    m_detail(worst, "hertz_1d and cnossos at lambda = 5 m".into())
}

/// The system of `ctx` with a rigid wheelset of the same mass.
fn rigid_system(ctx: &Context) -> Result<System, Error> {
    let s = &ctx.system;
    Ok(System::new(
        s.wheelset().clone(),
        WheelsetModes::rigid(s.modes().total_mass()),
        ctx.config.track.track()?,
        *s.contact(),
    ))
}

/// A transient run of `e` on `system` at `v` over the whole record.
fn defect_run(system: &System, e: &dyn Excitation, v: f64) -> Result<ExcitedRun, Error> {
    let mut s = RunSettings::from_config(&Config::default());
    s.velocity = v;
    s.time_step = None;
    s.duration = None;
    run_transient_excitation(system, &s, e, "defect", None, &[])
}

/// The equivalent track of the Jenkins formula per wheel: `K_t` the
/// static stiffness `1 / alpha_r(0)`; `M_t` and `C_t` such that the
/// one-degree-of-freedom dynamic stiffness `K_t - M_t w^2 + i w C_t` equals
/// `1 / alpha_r(w, V = 0)` at the P2 frequency `w_2 = sqrt(K_t / (M_u + M_t))`
/// (fixed point, 20 iterations).
fn equivalent_track(system: &System, m_u: f64) -> Result<(f64, f64, f64, f64), Error> {
    let k_t = (1.0 / system.rail_receptance(1e-3, 0.0)?).re;
    let (mut m_t, mut c_t, mut w2) = (0.0, 0.0, (k_t / m_u).sqrt());
    for _ in 0..20 {
        let d = 1.0 / system.rail_receptance(w2, 0.0)?;
        m_t = ((k_t - d.re) / (w2 * w2)).max(0.0);
        c_t = d.im / w2;
        w2 = (k_t / (m_u + m_t)).sqrt();
    }
    Ok((k_t, m_t, c_t, w2 / TWO_PI))
}

/// P2 of a rigid wheelset over a dipped joint of the case's angle at the
/// case's velocity, with the Jenkins formula as the expected value.
pub(super) fn dipped_joint_p2_jenkins(ctx: &Context, spec: &CaseSpec) -> Result<Measured, Error> {
    let v = arg(spec, "velocity")?;
    let angle = arg(spec, "dip_angle_rad")?;
    let system = rigid_system(ctx)?;
    let m_u = 0.5 * system.modes().total_mass();
    let (k_t, m_t, c_t, f2) = equivalent_track(&system, m_u)?;
    let joint = DippedJoint::from_angle(angle, 0.5, 1.0)?;
    let run = defect_run(&system, &joint, v)?;
    let p = impact_peaks(&run.history.q, run.history.dt, joint.centre() / v);
    let q0 = system.contact().static_load();
    let j = jenkins_p2(q0, m_u, angle, v, m_t, k_t, c_t);
    m_exp(
        p.p2_n,
        j,
        format!(
            "P1 = {:.1} kN, P2 = {:.1} kN, Jenkins P2 = {:.1} kN; track per wheel K_t = {:.3e} N/m, M_t = {:.1} kg, C_t = {:.3e} N s/m (fit at the P2 frequency {:.1} Hz); M_u = {:.1} kg",
            p.p1_n / 1e3,
            p.p2_n / 1e3,
            j / 1e3,
            k_t,
            m_t,
            c_t,
            f2,
            m_u
        ),
    )
}

/// The wheel-flat sweep 10..100 m/s (step 10) of the case's flat length on
/// the configured wheelset: `(v, Q_max, loss-of-contact fraction, longest)`.
fn flat_sweep(ctx: &Context, spec: &CaseSpec) -> Result<Vec<(f64, f64, f64, f64)>, Error> {
    let l = arg(spec, "flat_length_m")?;
    let flat = WheelFlat::from_length(l, 0.46, 1.0, 1)?;
    use rayon::prelude::*;
    (1..=10)
        .into_par_iter()
        .map(|i| {
            let v = 10.0 * i as f64;
            let r = defect_run(&ctx.system, &flat, v)?;
            let s = &r.summary;
            if r.history.q.iter().any(|q| !q.is_finite()) {
                return Err(crate::NumericalError::NonFinite {
                    what: "wheel-flat run",
                    detail: format!("at {v} m/s"),
                }
                .into());
            }
            Ok((
                v,
                s.q_max_n,
                s.loss_of_contact_fraction,
                s.longest_loss_of_contact_s,
            ))
        })
        .collect()
}

/// The speed of the largest wheel-flat impact in 10..100 m/s.
pub(super) fn wheel_flat_peak_speed(ctx: &Context, spec: &CaseSpec) -> Result<Measured, Error> {
    let s = flat_sweep(ctx, spec)?;
    let peak = s
        .iter()
        .fold((0.0, 0.0), |a, x| if x.1 > a.1 { (x.0, x.1) } else { a });
    let list: Vec<String> = s
        .iter()
        .map(|x| {
            format!(
                "{:.0}: {:.0} kN{}",
                x.0,
                x.1 / 1e3,
                if x.2 > 0.0 {
                    format!(" (off {:.2} ms)", x.3 * 1e3)
                } else {
                    String::new()
                }
            )
        })
        .collect();
    m_detail(peak.0, format!("Q_max by speed (m/s): {}", list.join(", ")))
}

/// The lowest speed of the sweep at which the wheel leaves the rail.
pub(super) fn wheel_flat_loss_of_contact_speed(
    ctx: &Context,
    spec: &CaseSpec,
) -> Result<Measured, Error> {
    let s = flat_sweep(ctx, spec)?;
    let first = s.iter().find(|x| x.2 > 0.0).map_or(f64::INFINITY, |x| x.0);
    m_detail(
        first,
        format!(
            "longest loss of contact by speed (ms): {}",
            s.iter()
                .map(|x| format!("{:.0}: {:.3}", x.0, x.3 * 1e3))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    )
}

/// A single cosine bump on a rigid wheel and a Winkler beam at low speed:
/// the largest |Q - Q0| of the time domain against a direct integration of
/// the one-degree-of-freedom idealisation (wheel mass per wheel on the
/// Hertz spring in series with the beam's static stiffness `8 EI beta^3`).
pub(super) fn bump_one_dof(ctx: &Context, spec: &CaseSpec) -> Result<Measured, Error> {
    let v = arg(spec, "velocity")?;
    let (height, length) = (arg(spec, "bump_height_m")?, arg(spec, "bump_length_m")?);
    let (ei, m1, k, c) = (6.4e6, 60.0, 1e8, 1e4);
    let beam = WinklerBeam::new(ei, m1, k, c)?;
    let m_u = 730.0;
    let q0 = 70e3;
    let contact = Contact::from_constant(9.41e10, q0)?;
    let ws = ctx.system.wheelset().clone();
    let system = System::new(ws, WheelsetModes::rigid(2.0 * m_u), Arc::new(beam), contact);
    let bump = CosineBump::new(height, length, 0.5)?;
    let run = defect_run(&system, &bump, v)?;
    let td = run
        .history
        .q
        .iter()
        .map(|q| (q - q0).abs())
        .fold(0.0, f64::max);
    // the 1-DOF: m z'' = -(Q - Q0), Q = C_H (delta0 + z - z_r + r)^1.5,
    // z_r = (Q - Q0) / K_b; RK4 on (z, z'), Q by Newton at each stage
    let beta = (k / (4.0 * ei)).powf(0.25);
    let k_b = 8.0 * ei * beta.powi(3);
    let c_h = contact.hertz_constant();
    let d0 = contact.static_compression();
    let force = |z: f64, r: f64| {
        let mut qv = q0;
        for _ in 0..50 {
            let d = d0 + z + r - (qv - q0) / k_b;
            let (f, df) = if d > 0.0 {
                (c_h * d.powf(1.5), 1.5 * c_h * d.sqrt())
            } else {
                (0.0, 0.0)
            };
            let g = qv - f;
            let dg = 1.0 + df / k_b;
            let step = g / dg;
            qv -= step;
            if step.abs() < 1e-9 * q0 {
                break;
            }
        }
        qv
    };
    let t_end = (0.5 + length) / v + 0.2;
    let dt = 1e-5;
    let n = (t_end / dt) as usize;
    let (mut z, mut u) = (0.0f64, 0.0f64);
    let mut one_dof: f64 = 0.0;
    let acc = |t: f64, z: f64| -(force(z, bump.roughness(v * t)) - q0) / m_u;
    for i in 0..n {
        let t = i as f64 * dt;
        let (k1z, k1u) = (u, acc(t, z));
        let (k2z, k2u) = (u + 0.5 * dt * k1u, acc(t + 0.5 * dt, z + 0.5 * dt * k1z));
        let (k3z, k3u) = (u + 0.5 * dt * k2u, acc(t + 0.5 * dt, z + 0.5 * dt * k2z));
        let (k4z, k4u) = (u + dt * k3u, acc(t + dt, z + dt * k3z));
        z += dt / 6.0 * (k1z + 2.0 * k2z + 2.0 * k3z + k4z);
        u += dt / 6.0 * (k1u + 2.0 * k2u + 2.0 * k3u + k4u);
        one_dof = one_dof.max((force(z, bump.roughness(v * (t + dt))) - q0).abs());
    }
    m_exp(
        td,
        one_dof,
        format!(
            "largest |Q - Q0|: time domain {td:.1} N, 1-DOF {one_dof:.1} N (K_b = {k_b:.3e} N/m, bump {} mm over {} m at {v} m/s)",
            height * 1e3,
            length
        ),
    )
}
