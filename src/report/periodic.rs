//! The report on a discretely supported track (docs/model.md §11): the
//! corrugation response with its sidebands (frequency domain along the
//! sweep, time-domain points at 0.1 um), the contact force over a few bays
//! (the support passing), and the paper's question asked again: the
//! critical velocity and the force range on the continuous slab against
//! this track, and where the corrugation meets the pinned-pinned frequency.

use crate::config::{Config, StudyParams};
use crate::error::Error;
use crate::study::{headline, run_sweep, SweepPoint};
use crate::system::System;
use crate::time_domain::{RunResult, RunSettings};
use crate::validation::{configured_periodic_checks, Context, SMALL_AMPLITUDE_M};

use super::plot::{render_svg, Chart, Series, Style};
use super::Figure;

/// Factor above the largest value of the sideband figure's log axis: the
/// room for its legend.
const LEGEND_ROOM: f64 = 30.0;
/// Bays of the support-passing figure.
const BAYS_SHOWN: f64 = 4.0;
/// Half-width of the velocity window around the frequency-domain critical
/// velocity in which the continuous slab's non-linear maximum is sought,
/// m/s (its non-linear critical velocity lies within 2 m/s of the linear
/// one in the paper's study).
const REFERENCE_WINDOW_M_PER_S: f64 = 5.0;
/// The preset of the paper's continuous slab track.
const CONTINUOUS_PRESET: &str = "slab";
/// Sideband orders whose meeting with the pinned-pinned frequency is listed.
const SIDEBAND_ORDERS: [i64; 5] = [-2, -1, 0, 1, 2];

/// `|D_p| / a` along the sweep (frequency domain with sidebands, from the
/// runs' summaries) with the time-domain points of the configured-case
/// cross-validation at 0.1 um.
///
/// # Errors
/// A plotting error.
pub fn fd_force_transfer(ctx: &Context) -> Result<Figure, Error> {
    let lambda = ctx.config.excitation.wavelength_m;
    let per_a = |p: &SweepPoint, x: Option<f64>| {
        let f = p.summary.excitation_frequency_hz;
        x.map(|d| (f, d / p.summary.amplitude_m))
    };
    let pts = &ctx.sweep;
    let d0: Vec<(f64, f64)> = pts
        .iter()
        .filter_map(|p| per_a(p, Some(p.summary.fd_force_amplitude_n)))
        .collect();
    let lower: Vec<(f64, f64)> = pts
        .iter()
        .filter_map(|p| per_a(p, p.summary.fd_lower_sideband_force_n))
        .collect();
    let upper: Vec<(f64, f64)> = pts
        .iter()
        .filter_map(|p| per_a(p, p.summary.fd_upper_sideband_force_n))
        .collect();
    let plain: Vec<(f64, f64)> = pts
        .iter()
        .map(|p| {
            (
                p.summary.excitation_frequency_hz,
                p.linear.force_per_roughness_n_per_m,
            )
        })
        .collect();
    // room above the curves for the legend (a decade on the log axis)
    let (lo, hi) = d0
        .iter()
        .chain(&lower)
        .chain(&upper)
        .chain(&plain)
        .fold((f64::INFINITY, 0.0f64), |(a, b), p| {
            (a.min(p.1), b.max(p.1))
        });
    let checks = configured_periodic_checks(ctx);
    let td_at = |i: usize| -> Vec<(f64, f64)> {
        checks
            .iter()
            .map(|(v, c)| (v / lambda, c.td[i].norm() / SMALL_AMPLITUDE_M))
            .collect()
    };
    let c = Chart::new(
        "Corrugation response on the discrete track with sidebands (V = f lambda)",
        "corrugation frequency f [Hz]",
        "|D_p| / a [N/m]",
    )
    .log(false, true)
    .legend_left()
    .with(Series::new(
        "FD with sidebands: fundamental D_0",
        d0,
        Style::Line,
        0,
    ))
    .with(Series::new(
        "FD: lower sideband D_-1 (f - V/L)",
        lower,
        Style::Dashed,
        1,
    ))
    .with(Series::new(
        "FD: upper sideband D_+1 (f + V/L)",
        upper,
        Style::Dashed,
        2,
    ))
    .with(Series::new(
        "FD without sidebands, alpha_0 about Q0",
        plain,
        Style::Dashed,
        5,
    ))
    .with(Series::new("TD 0.1 um: D_0", td_at(2), Style::Points, 0))
    .with(Series::new("TD 0.1 um: D_-1", td_at(1), Style::Points, 1))
    .with(Series::new("TD 0.1 um: D_+1", td_at(3), Style::Points, 2));
    let mut c = c;
    if lo > 0.0 && hi.is_finite() {
        c.y_range = Some((lo / 2.0, hi * LEGEND_ROOM));
    }
    Ok(Figure {
        stem: "fd_force_transfer".into(),
        caption: format!(
            "Force per roughness on the discrete track for {} mm corrugation, the velocity moving with it: the fundamental D_0 and the first sidebands D_-1, D_+1 at f -+ V/L of the linear model with sidebands about the parametric state (per sweep velocity), the model without sidebands (alpha_0 about the static load, dashed grey), and the time-domain corrugation response at 0.1 um (the run at a less the smooth run; dots, the cases configured_periodic_fd_*).",
            lambda * 1e3
        ),
        svg: render_svg(&c)?,
    })
}

/// The contact force over the last [`BAYS_SHOWN`] bays of a run on the
/// discrete track, with the parametric force of the smooth rail and the
/// support positions; `None` without the parametric state.
///
/// # Errors
/// A plotting error.
pub fn support_passing(r: &RunResult, spacing_m: f64) -> Result<Option<Figure>, Error> {
    let Some(par) = &r.parametric else {
        return Ok(None);
    };
    let h = &r.history;
    let v = h.velocity;
    let bay = spacing_m / v;
    let t_end = (h.len() - 1) as f64 * h.dt;
    // start at a support (the contact is above support n at t = n L / V)
    // at least BAYS_SHOWN bays before the end
    let t_start = ((t_end - BAYS_SHOWN * bay) / bay).floor().max(0.0) * bay;
    let i0 = (t_start / h.dt).ceil().max(0.0) as usize;
    let series_of = |q: &[f64]| -> Vec<(f64, f64)> {
        (i0..q.len().min(h.len()))
            .map(|i| ((h.t(i) - t_start) * 1e3, q[i] / 1e3))
            .collect()
    };
    let q = series_of(&h.q);
    // the parametric force of the smooth rail at the same instants
    let q0 = r.summary.q0_n;
    let qp: Vec<(f64, f64)> = (i0..h.len())
        .map(|i| ((h.t(i) - t_start) * 1e3, par.force_at(h.t(i), q0) / 1e3))
        .collect();
    let (lo, hi) = q
        .iter()
        .chain(&qp)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.1), b.max(p.1))
        });
    let mut c = Chart::new(
        &format!(
            "Contact force over {BAYS_SHOWN} bays, V = {v} m/s (support passing {:.1} Hz)",
            v / spacing_m
        ),
        "time [ms] from a support",
        "contact force Q [kN]",
    )
    .with(Series::new("Q, corrugated rail", q, Style::Line, 1))
    .with(Series::new(
        "Q_p, smooth rail (parametric)",
        qp,
        Style::Line,
        0,
    ));
    let bays = ((t_end - t_start) / bay).floor() as usize;
    for n in 0..=bays {
        let t = n as f64 * bay * 1e3;
        c = c.with(Series::new(
            if n == 0 { "support" } else { "" },
            vec![(t, lo), (t, hi)],
            Style::Dashed,
            5,
        ));
    }
    Ok(Some(Figure {
        stem: "fig2_support_passing".into(),
        caption: format!(
            "Contact force over {BAYS_SHOWN} bays of {spacing_m} m at the critical velocity: the corrugated rail and the same case on a smooth rail (the parametric excitation at V/L and its harmonics); dashed: the contact above a support."
        ),
        svg: render_svg(&c)?,
    }))
}

/// The velocities (m/s) in `[v1, v2]` where the corrugation frequency or a
/// sideband `V / lambda + p V / L` meets `f_pp`, by sideband order `p`.
pub fn pinned_pinned_meetings(
    f_pp: f64,
    lambda: f64,
    spacing: f64,
    v1: f64,
    v2: f64,
) -> Vec<(i64, f64)> {
    SIDEBAND_ORDERS
        .iter()
        .filter_map(|&p| {
            let s = 1.0 / lambda + p as f64 / spacing;
            (s > 0.0).then(|| (p, f_pp / s))
        })
        .filter(|(_, v)| (v1..=v2).contains(v))
        .collect()
}

/// The paper's question on this track, as a Markdown section: the
/// critical velocity and the force range on the continuous slab (the paper,
/// and this model's preset computed now) against this track's sweep, and
/// where the pinned-pinned resonance falls in the sweep; `None` on a
/// continuous track or without a sweep.
///
/// # Errors
/// Errors of the continuous slab's runs.
pub fn paper_question(ctx: &Context, f_pp: Option<f64>) -> Result<Option<String>, Error> {
    let (Some(pt), Some(h), Some(f_pp)) = (ctx.system.track().periodic(), ctx.headline(), f_pp)
    else {
        return Ok(None);
    };
    let cfg = &ctx.config;
    let (a, lambda) = (cfg.excitation.amplitude_m, cfg.excitation.wavelength_m);
    let (v1, v2) = (
        cfg.study.velocity_min_m_per_s,
        cfg.study.velocity_max_m_per_s,
    );
    // the continuous slab at this case's corrugation and velocity range
    let mut slab = Config::preset(CONTINUOUS_PRESET)?;
    slab.excitation.amplitude_m = a;
    slab.excitation.wavelength_m = lambda;
    let system = System::from_config(&slab)?;
    let peak = crate::frequency::sweep_peak(&system, lambda, v1, v2)?;
    let vc = peak.critical_velocity_m_per_s.round();
    let vs = crate::config::sweep_velocities(
        (vc - REFERENCE_WINDOW_M_PER_S).max(v1),
        (vc + REFERENCE_WINDOW_M_PER_S).min(v2),
        StudyParams::default().velocity_step_m_per_s,
    )?;
    let settings = RunSettings::from_config(&slab);
    let pts: Vec<SweepPoint> = run_sweep(&system, &settings, &vs, |_, _| {})
        .into_iter()
        .collect::<Result<_, _>>()?;
    let s = headline(&pts.iter().collect::<Vec<_>>()).ok_or_else(|| {
        Error::Config("the continuous slab's reference sweep has no point".into())
    })?;
    let paper =
        |k: &str| crate::validation::reference_value(&format!("paper_mazilu_2014.toml:{k}"));
    let spacing = pt.spacing_m();
    let mut out = String::new();
    out.push_str("## The paper's question on this track\n\n");
    out.push_str(&format!(
        "Corrugation {} um / {} mm, velocities {v1}..{v2} m/s.\n\n",
        a * 1e6,
        lambda * 1e3
    ));
    out.push_str("| track | critical velocity [m/s] | Q_max [kN] | Q_min [kN] | asymmetry |\n|---|---|---|---|---|\n");
    out.push_str(&format!(
        "| continuous slab, Mazilu (2014) | {} | {:.1} | {:.1} | - |\n",
        paper("results.critical_velocity_m_per_s")?,
        paper("results.q_max_at_critical_n")? / 1e3,
        paper("results.q_min_at_critical_n")? / 1e3,
    ));
    out.push_str(&format!(
        "| continuous slab, this model (preset `{CONTINUOUS_PRESET}`, {}..{} m/s by 1 m/s around its linear peak {:.2} m/s) | {} (refined {:.2}) | {:.2} | {:.2} | {:.4} |\n",
        vs.first().copied().unwrap_or(vc),
        vs.last().copied().unwrap_or(vc),
        peak.critical_velocity_m_per_s,
        s.critical_velocity_m_per_s,
        s.critical_velocity_refined_m_per_s,
        s.q_max_n / 1e3,
        s.q_min_n / 1e3,
        s.asymmetry
    ));
    out.push_str(&format!(
        "| this track (discrete supports at {spacing} m; the study's sweep) | {} (refined {:.2}) | {:.2} | {:.2} | {:.4} |\n\n",
        h.critical_velocity_m_per_s,
        h.critical_velocity_refined_m_per_s,
        h.q_max_n / 1e3,
        h.q_min_n / 1e3,
        h.asymmetry
    ));
    let meet = pinned_pinned_meetings(f_pp, lambda, spacing, v1, v2);
    out.push_str(&format!(
        "Pinned-pinned frequency of this track: {f_pp:.1} Hz; support passing V/L. The corrugation frequency V/lambda meets it at V = f_pp lambda = {:.2} m/s{}. ",
        f_pp * lambda,
        if (v1..=v2).contains(&(f_pp * lambda)) {
            " (inside the sweep)"
        } else {
            " (outside the sweep)"
        }
    ));
    let side: Vec<String> = meet
        .iter()
        .filter(|(p, _)| *p != 0)
        .map(|(p, v)| format!("p = {p:+}: {v:.2} m/s"))
        .collect();
    out.push_str(&if side.is_empty() {
        "No sideband V/lambda + p V/L (|p| <= 2) meets it inside the sweep.\n\n".to_string()
    } else {
        format!(
            "The sidebands V/lambda + p V/L meet it at {} inside the sweep.\n\n",
            side.join(", ")
        )
    });
    Ok(Some(out))
}
