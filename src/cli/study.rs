//! `wheelrail study`: the paper's study in one command.

use std::path::Path;
use std::time::Instant;

use serde_json::json;

use wheelrail::config::{sweep_velocities, Config};
use wheelrail::output::{ensure_dir, write_atomic};
use wheelrail::report::write_report;
use wheelrail::study::{fig2_csv, headline, Companions, PointKey, Shard, SweepPoint};
use wheelrail::system::System;
use wheelrail::time_domain::RunSettings;
use wheelrail::validation::{study_small_runs, validate_early, validate_precomputed, Precomputed};

use super::merge::{write_job, Job};
use super::sweep::{
    report_shard, rows_json, stored_points, stored_points_with, write_sweep_outputs, SweepOutcome,
};

/// `wheelrail study`; with a shard only its share of the sweep's points.
pub fn study_command(cfg: &Config, out: &Path, shard: Option<Shard>) -> anyhow::Result<bool> {
    let total = Instant::now();
    let system = System::from_config(cfg)?;
    let setup_s = total.elapsed().as_secs_f64();
    let st = &cfg.study;
    let velocities = sweep_velocities(
        st.velocity_min_m_per_s,
        st.velocity_max_m_per_s,
        st.velocity_step_m_per_s,
    )?;
    for &v in &velocities {
        wheelrail::track::Track::check_velocity(system.track(), v)
            .map_err(|e| e.with_parameter("study.velocity_max_m_per_s"))?;
    }
    ensure_dir(out)?;
    let base = RunSettings::from_config(cfg);
    eprintln!(
        "study: {} velocities {}..{} m/s, corrugation {} um / {} mm, output in {}",
        velocities.len(),
        st.velocity_min_m_per_s,
        st.velocity_max_m_per_s,
        cfg.excitation.amplitude_m * 1e6,
        cfg.excitation.wavelength_m * 1e3,
        out.display()
    );
    // Fig. 3: the non-linear sweep (resumable, shardable)
    let points = out.join("points");
    write_job(&points, cfg, &base, Job::Study)?;
    if let Some(shard) = shard {
        let keys: Vec<PointKey> = velocities.iter().map(|&v| PointKey::velocity(v)).collect();
        let share = shard.share(&keys);
        let o = stored_points(
            &system,
            cfg,
            &base,
            &share,
            Some(&points),
            &[],
            "velocities",
        )?;
        return report_shard(shard, "study", out, share.len(), keys.len(), &o, false);
    }
    // the validation's small-amplitude runs at the sweep's velocities and
    // the Fig. 2 run are computed by the sweep's jobs, on their solvers
    let companions = Companions::new(study_small_runs(&system)?, true);
    let keys: Vec<PointKey> = velocities.iter().map(|&v| PointKey::velocity(v)).collect();
    // the validation cases that read neither the sweep nor its runs run
    // beside it (their jobs fill the cores the sweep's last points leave)
    let (sweep, early) = rayon::join(
        || {
            stored_points_with(
                &system,
                cfg,
                &base,
                &keys,
                Some(&points),
                &[],
                "velocities",
                Some(&companions),
            )
        },
        || validate_early(cfg, system.clone(), false),
    );
    let sweep: SweepOutcome = sweep?.into();
    let early = early?;
    let found = companions.take();
    write_sweep_outputs(out, cfg, &system, &sweep)?;
    let pts: Vec<&SweepPoint> = sweep.points.iter().collect();
    let head = headline(&pts);
    // the frequency-domain prediction along the same sweep
    let fd_peak = wheelrail::frequency::sweep_peak(
        &system,
        cfg.excitation.wavelength_m,
        st.velocity_min_m_per_s,
        st.velocity_max_m_per_s,
    )?;
    // the validation harness, on the same sweep (it adds Fig. 2 at the critical velocity)
    let vstart = Instant::now();
    let (val, ctx) = validate_precomputed(
        cfg,
        false,
        Precomputed {
            sweep: (sweep.points.clone(), sweep.failures.clone()),
            small: found.small,
            largest: found.largest,
            system: None,
            early: Some(early),
        },
    )?;
    let figs = write_report(&out.join("validation"), &val, &ctx)?;
    let validation_s = vstart.elapsed().as_secs_f64();
    // the same figures next to the CSV files
    for f in figs {
        write_atomic(&out.join(format!("{}.svg", f.stem)), f.svg.as_bytes())?;
    }
    let mut fig2 = serde_json::Value::Null;
    if let Some(r) = &ctx.critical_run {
        let delta0 = system.contact().static_compression();
        let rail_static = system.rail_receptance(0.0, r.summary.velocity_m_per_s)?.re
            * system.contact().static_load();
        write_atomic(
            &out.join("fig2_time_history.csv"),
            fig2_csv(r, 10.0, delta0, rail_static)?.as_bytes(),
        )?;
        fig2 = serde_json::to_value(&r.summary)?;
    }
    let critical = head.map(|h| h.critical_velocity_m_per_s);
    let doc = json!({
        "version": env!("CARGO_PKG_VERSION"),
        "inputs": cfg,
        "headline": {
            "critical_velocity_m_per_s": critical,
            "critical_velocity_refined_m_per_s": head.map(|h| h.critical_velocity_refined_m_per_s),
            "q_max_at_critical_n": head.map(|h| h.q_max_n),
            "q_min_at_critical_n": head.map(|h| h.q_min_n),
            "asymmetry_at_critical": head.map(|h| h.asymmetry),
            "max_asymmetry": head.map(|h| h.max_asymmetry),
            "max_asymmetry_velocity_m_per_s": head.map(|h| h.max_asymmetry_velocity_m_per_s),
            "fd_peak_frequency_hz": fd_peak.f_hz,
            "fd_critical_velocity_m_per_s": fd_peak.critical_velocity_m_per_s,
            "fd_peak_force_per_roughness_n_per_m": fd_peak.force_per_roughness_n_per_m,
            "static_load_n": system.contact().static_load(),
            "contact_stiffness_n_per_m": system.contact().linear_stiffness(),
            "static_compression_m": system.contact().static_compression(),
            "track_critical_speed_m_per_s": wheelrail::track::Track::critical_speed(system.track()),
        },
        "fig2_run": fig2,
        "rows": rows_json(&sweep),
        "failures": sweep.failures.iter().map(|(v, e)| json!({"velocity_m_per_s": v, "error": e})).collect::<Vec<_>>(),
        "validation": {"passed": val.passed, "failed": val.failed, "report": "validation/report.html"},
        "timings": {
            "models_s": setup_s,
            "sweep_wall_s": sweep.wall_time_s,
            "sweep_setup_cpu_s": sweep.points.iter().map(|p| p.summary.setup_time_s).sum::<f64>(),
            "sweep_march_cpu_s": sweep.points.iter().map(|p| p.summary.march_time_s).sum::<f64>(),
            "sweep_analysis_cpu_s": sweep.points.iter().map(|p| p.summary.analysis_time_s).sum::<f64>(),
            "resumed_points": sweep.resumed,
            "validation_s": validation_s,
            "total_s": total.elapsed().as_secs_f64(),
            "threads": rayon::current_num_threads(),
        },
    });
    write_atomic(
        &out.join("summary.json"),
        serde_json::to_string_pretty(&doc)?.as_bytes(),
    )?;
    println!(
        "wheelrail study ({} velocities, {} s total on {} threads)",
        sweep.points.len(),
        format_args!("{:.1}", total.elapsed().as_secs_f64()),
        rayon::current_num_threads()
    );
    if let Some(h) = head {
        println!(
            "critical velocity (largest Q_max, non-linear, {} um / {} mm): {} m/s (refined {:.2} m/s)",
            cfg.excitation.amplitude_m * 1e6,
            cfg.excitation.wavelength_m * 1e3,
            h.critical_velocity_m_per_s,
            h.critical_velocity_refined_m_per_s
        );
        println!(
            "at the critical velocity: Q_max = {:.2} kN, Q_min = {:.2} kN, asymmetry = {:.4} (largest asymmetry {:.4} at {} m/s)",
            h.q_max_n / 1e3,
            h.q_min_n / 1e3,
            h.asymmetry,
            h.max_asymmetry,
            h.max_asymmetry_velocity_m_per_s
        );
    }
    println!(
        "frequency domain: peak of |dQ/r| at {:.1} Hz ({:.4e} N/m) -> critical velocity {:.2} m/s",
        fd_peak.f_hz, fd_peak.force_per_roughness_n_per_m, fd_peak.critical_velocity_m_per_s
    );
    println!(
        "timings: sweep {:.1} s wall ({} resumed), validation {:.1} s, total {:.1} s",
        sweep.wall_time_s,
        sweep.resumed,
        validation_s,
        total.elapsed().as_secs_f64()
    );
    println!(
        "validation: {} passed, {} failed ({}/validation/report.html)",
        val.passed,
        val.failed,
        out.display()
    );
    println!(
        "outputs: {}/summary.json, sweep.csv, fig2_time_history.csv, *.svg, validation/",
        out.display()
    );
    for (v, e) in &sweep.failures {
        eprintln!("error: V = {v} m/s: {e}");
    }
    Ok(sweep.failures.is_empty())
}
