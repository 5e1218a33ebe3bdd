//! `wheelrail impact`: a discrete defect (wheel flat, dipped joint, bump)
//! swept over speed: the peak force, P1 and P2, loss of contact, and the
//! contact-force history at one speed.

use std::path::PathBuf;

use serde::Serialize;
use serde_json::json;

use wheelrail::analysis::impact::{impact_peaks, ImpactPeaks, P1_WINDOW_S, P2_WINDOW_S};
use wheelrail::config::{Config, ExcitationKind};
use wheelrail::math::bands::third_octave_centres_hz;
use wheelrail::output::{ensure_dir, time_history_csv, write_atomic};
use wheelrail::report::plot::{render_svg, Chart, Series, Style};
use wheelrail::system::System;
use wheelrail::time_domain::excited::{run_transient_excitation, ExcitedRun};
use wheelrail::time_domain::RunSettings;

use super::parse_as_key;
use super::spectrum::{ExcitationFlags, HIGHEST_BAND_HZ, LOWEST_BAND_HZ};

/// The dip angle used when the configuration names no defect (kind
/// `harmonic`, the default): a dipped joint of 10 mrad total angle, a
/// common design value.
pub const DEFAULT_DIP_ANGLE_RAD: f64 = 0.01;

/// One speed of the sweep.
#[derive(Debug, Clone, Serialize)]
pub struct ImpactPoint {
    /// Velocity, m/s.
    pub velocity_m_per_s: f64,
    /// Largest contact force of the run, N.
    pub q_max_n: f64,
    /// Smallest contact force, N.
    pub q_min_n: f64,
    /// P1 and P2 (docs/model.md §12).
    #[serde(flatten)]
    pub peaks: ImpactPeaks,
    /// Fraction of the run without contact.
    pub loss_of_contact_fraction: f64,
    /// Longest interval without contact, s.
    pub longest_loss_of_contact_s: f64,
    /// The intervals without contact, s.
    pub loss_of_contact_intervals_s: Vec<[f64; 2]>,
}

/// Where the contact reaches the deepest point of the configured defect, m.
fn defect_position(cfg: &Config, contact: &wheelrail::config::ContactParams) -> f64 {
    let e = &cfg.excitation;
    match e.kind {
        ExcitationKind::DippedJoint => e.start_m + e.ramp_length_m,
        ExcitationKind::WheelFlat => {
            let r = e.wheel_radius(contact);
            let d = e
                .flat_depth_m
                .unwrap_or_else(|| e.flat_length_m.map_or(0.0, |l| l * l / (16.0 * r)));
            e.start_m + 2.0 * (r * d).sqrt()
        }
        _ => e.start_m + 0.5 * e.bump_length_m,
    }
}

fn one_speed(cfg: &Config, system: &System, v: f64) -> anyhow::Result<(ImpactPoint, ExcitedRun)> {
    let mut c = cfg.clone();
    c.excitation.velocity_m_per_s = v;
    let excitation = c.excitation.model(&c.contact)?;
    let settings = RunSettings::from_config(&c);
    let centres = third_octave_centres_hz(LOWEST_BAND_HZ, HIGHEST_BAND_HZ);
    let run = run_transient_excitation(
        system,
        &settings,
        excitation.as_ref(),
        c.excitation.kind.as_str(),
        None,
        &centres,
    )
    .map_err(wheelrail::config::keyed)?;
    let t_d = defect_position(&c, &c.contact) / v;
    let s = &run.summary;
    let point = ImpactPoint {
        velocity_m_per_s: v,
        q_max_n: s.q_max_n,
        q_min_n: s.q_min_n,
        peaks: impact_peaks(&run.history.q, run.history.dt, t_d),
        loss_of_contact_fraction: s.loss_of_contact_fraction,
        longest_loss_of_contact_s: s.longest_loss_of_contact_s,
        loss_of_contact_intervals_s: s.loss_of_contact_intervals_s.clone(),
    };
    Ok((point, run))
}

/// `wheelrail impact`.
#[allow(clippy::too_many_arguments)]
pub fn impact_command(
    mut cfg: Config,
    velocity: &str,
    history_velocity: Option<String>,
    flags: &ExcitationFlags,
    out: Option<PathBuf>,
    as_json: bool,
) -> anyhow::Result<()> {
    flags.apply(&mut cfg)?;
    if cfg.excitation.kind == ExcitationKind::Harmonic {
        cfg.excitation.kind = ExcitationKind::DippedJoint;
        if cfg.excitation.dip_depth_m.is_none() {
            cfg.excitation.dip_angle_rad = Some(DEFAULT_DIP_ANGLE_RAD);
        }
    }
    if !matches!(
        cfg.excitation.kind,
        ExcitationKind::WheelFlat | ExcitationKind::DippedJoint | ExcitationKind::Bump
    ) {
        return Err(super::UsageError(format!(
            "impact sweeps a discrete defect: excitation.kind must be wheel_flat, dipped_joint or bump, not {}",
            cfg.excitation.kind.as_str()
        ))
        .into());
    }
    cfg.excitation.validate()?;
    let [v1, v2, dv] = super::map::parse_velocity_range(velocity)?;
    let speeds = wheelrail::config::sweep_velocities(v1, v2, dv)
        .map_err(|e| e.with_parameter("--velocity"))?;
    let vh = match &history_velocity {
        Some(t) => parse_as_key("--history-velocity", t, "excitation.velocity_m_per_s")?,
        None => speeds[speeds.len() / 2],
    };
    let system = System::from_config(&cfg)?;
    let mut points = Vec::with_capacity(speeds.len());
    for &v in &speeds {
        points.push(one_speed(&cfg, &system, v)?.0);
    }
    let (hist_point, hist) = one_speed(&cfg, &system, vh)?;
    let kind = cfg.excitation.kind.as_str();
    let lost: Vec<f64> = points
        .iter()
        .filter(|p| p.loss_of_contact_fraction > 0.0)
        .map(|p| p.velocity_m_per_s)
        .collect();
    let doc = json!({
        "kind": kind,
        "q0_n": cfg.contact.static_load_n,
        "p1_window_s": [0.0, P1_WINDOW_S],
        "p2_window_s": [P1_WINDOW_S, P2_WINDOW_S],
        "loss_of_contact_from_m_per_s": lost.first(),
        "points": points,
        "history_velocity_m_per_s": vh,
        "history_point": hist_point,
    });
    if let Some(dir) = &out {
        ensure_dir(dir)?;
        write_atomic(
            &dir.join("force_history.csv"),
            time_history_csv(&hist.history)?.as_bytes(),
        )?;
        let full = json!({"impact": doc, "version": env!("CARGO_PKG_VERSION"), "config": cfg});
        write_atomic(
            &dir.join("summary.json"),
            serde_json::to_string_pretty(&full)?.as_bytes(),
        )?;
        let t_d = defect_position(&cfg, &cfg.contact) / vh;
        for (stem, svg) in impact_charts(kind, &points, &hist, vh, t_d)? {
            write_atomic(&dir.join(format!("{stem}.svg")), svg.as_bytes())?;
        }
    }
    if as_json {
        println!("{}", serde_json::to_string_pretty(&doc)?);
    } else {
        println!(
            "{kind}: Q0 = {:.1} kN; P1 within {} ms of the defect, P2 within {} ms",
            cfg.contact.static_load_n / 1e3,
            P1_WINDOW_S * 1e3,
            P2_WINDOW_S * 1e3
        );
        println!("  V [m/s]  Q_max [kN]  P1 [kN]  P2 [kN]  Q_min [kN]  loss of contact [%]  longest [ms]");
        for p in &points {
            println!(
                "{:9.2} {:10.2} {:8.2} {:8.2} {:10.2} {:12.3} {:14.3}",
                p.velocity_m_per_s,
                p.q_max_n / 1e3,
                p.peaks.p1_n / 1e3,
                p.peaks.p2_n / 1e3,
                p.q_min_n / 1e3,
                100.0 * p.loss_of_contact_fraction,
                1e3 * p.longest_loss_of_contact_s
            );
        }
        if let Some(v) = lost.first() {
            println!("loss of contact from {v} m/s");
        }
        if let Some(dir) = &out {
            println!(
                "wrote {}/summary.json, force_history.csv, impact_*.svg",
                dir.display()
            );
        }
    }
    Ok(())
}

fn impact_charts(
    kind: &str,
    points: &[ImpactPoint],
    hist: &ExcitedRun,
    vh: f64,
    t_d: f64,
) -> anyhow::Result<Vec<(String, String)>> {
    let kn = |f: fn(&ImpactPoint) -> f64| -> Vec<(f64, f64)> {
        points
            .iter()
            .map(|p| (p.velocity_m_per_s, f(p) / 1e3))
            .collect()
    };
    let peak = Chart::new(
        &format!(
            "{kind}: impact force over speed (P1 within 1 ms of the defect, P2 within 1-20 ms)"
        ),
        "velocity [m/s]",
        "contact force [kN]",
    )
    .legend_left()
    .with(Series::new("Q_max", kn(|p| p.q_max_n), Style::Line, 0))
    .with(Series::new("P1", kn(|p| p.peaks.p1_n), Style::Points, 1))
    .with(Series::new("P2", kn(|p| p.peaks.p2_n), Style::Dashed, 2))
    .with(Series::new("Q_min", kn(|p| p.q_min_n), Style::Line, 5));
    let h = &hist.history;
    let (lo, hi) =
        h.q.iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| {
                (a.min(*q), b.max(*q))
            });
    let t0 = (t_d - 0.01).max(0.0);
    let t1 = t_d + 0.04;
    let pts: Vec<(f64, f64)> = (0..h.len())
        .filter(|&i| (t0..=t1).contains(&h.t(i)))
        .map(|i| ((h.t(i) - t_d) * 1e3, h.q[i] / 1e3))
        .collect();
    let mark = |t: f64| vec![(t * 1e3, lo / 1e3), (t * 1e3, hi / 1e3)];
    let history = Chart::new(
        &format!(
            "{kind}: contact force at {vh} m/s (time from the defect; P1 and P2 windows dashed)"
        ),
        "time after the defect [ms]",
        "contact force [kN]",
    )
    .with(Series::new("Q", pts, Style::Line, 0))
    .with(Series::new(
        "end of the P1 window",
        mark(P1_WINDOW_S),
        Style::Dashed,
        1,
    ))
    .with(Series::new(
        "end of the P2 window",
        mark(P2_WINDOW_S),
        Style::Dashed,
        2,
    ));
    Ok(vec![
        ("impact_peak_force".into(), render_svg(&peak)?),
        ("impact_force_history".into(), render_svg(&history)?),
    ])
}
