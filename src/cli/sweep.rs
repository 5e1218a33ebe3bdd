//! `wheelrail sweep` and the resumable, parallel computation of points
//! shared with `study` and `map`.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use serde_json::json;

use wheelrail::config::{sweep_velocities, Config};
use wheelrail::output::{ensure_dir, write_atomic};
use wheelrail::report::fig3_figures;
use wheelrail::study::{
    headline, run_points_with, sweep_csv, Companions, PointKey, PointStore, Shard, SweepPoint,
};
use wheelrail::system::System;
use wheelrail::time_domain::RunSettings;

use super::merge::{write_job, Job};
use super::run::{name_flag, summary_json, CaseFlags};
use super::{parse_as_key, parse_shard};

/// The outcome of a stored, parallel computation of points.
pub struct PointsOutcome {
    /// Finished points, in the order of the keys asked for.
    pub points: Vec<SweepPoint>,
    /// Failed points with their errors.
    pub failures: Vec<(PointKey, String)>,
    /// Points taken from an earlier, interrupted run.
    pub resumed: usize,
    /// Points computed now (finished, not resumed).
    pub computed: usize,
    /// Wall time of the computation, s.
    pub wall_time_s: f64,
}

/// The outcome of a sweep.
pub struct SweepOutcome {
    /// Finished points, sorted by velocity.
    pub points: Vec<SweepPoint>,
    /// Failed velocities with their errors.
    pub failures: Vec<(f64, String)>,
    /// Points taken from an earlier, interrupted run.
    pub resumed: usize,
    /// Wall time of the computation, s.
    pub wall_time_s: f64,
}

impl From<PointsOutcome> for SweepOutcome {
    fn from(o: PointsOutcome) -> Self {
        SweepOutcome {
            points: o.points,
            failures: o
                .failures
                .into_iter()
                .map(|(k, e)| (k.velocity_m_per_s, e))
                .collect(),
            resumed: o.resumed,
            wall_time_s: o.wall_time_s,
        }
    }
}

/// Runs the points `keys` in parallel; with `store_dir` every finished point
/// is written there at once and points already stored for the same inputs
/// are skipped. Progress goes to stderr: a bar on a terminal, plain lines
/// otherwise; `noun` names the points in it ("velocities", "points").
pub fn stored_points(
    system: &System,
    cfg: &Config,
    base: &RunSettings,
    keys: &[PointKey],
    store_dir: Option<&Path>,
    given: &[&str],
    noun: &str,
) -> anyhow::Result<PointsOutcome> {
    stored_points_with(system, cfg, base, keys, store_dir, given, noun, None)
}

/// [`stored_points`] with the companion runs at the points computed now
/// (not at the stored ones).
#[allow(clippy::too_many_arguments)]
pub fn stored_points_with(
    system: &System,
    cfg: &Config,
    base: &RunSettings,
    keys: &[PointKey],
    store_dir: Option<&Path>,
    given: &[&str],
    noun: &str,
    companions: Option<&Companions>,
) -> anyhow::Result<PointsOutcome> {
    let start = Instant::now();
    let store = match store_dir {
        Some(d) => Some(PointStore::new(d, cfg, base)?),
        None => None,
    };
    if let Some(s) = &store {
        s.remove_temporaries(keys);
    }
    let mut slots: Vec<Option<SweepPoint>> = vec![None; keys.len()];
    let mut todo: Vec<usize> = Vec::new();
    for (i, k) in keys.iter().enumerate() {
        match store.as_ref().and_then(|s| s.load_key(k)) {
            Some(p) => slots[i] = Some(p),
            None => todo.push(i),
        }
    }
    let todo_keys: Vec<PointKey> = todo.iter().map(|&i| keys[i]).collect();
    let total = keys.len();
    let resumed = total - todo.len();
    let terminal = std::io::stderr().is_terminal();
    let bar = if terminal {
        let b = indicatif::ProgressBar::new(total as u64);
        if let Ok(style) = indicatif::ProgressStyle::with_template(&format!(
            "{{bar:40}} {{pos}}/{{len}} {noun}, {{elapsed}} elapsed, eta {{eta}} {{msg}}"
        )) {
            b.set_style(style);
        }
        b.set_position(resumed as u64);
        Some(b)
    } else {
        None
    };
    if resumed > 0 {
        eprintln!("resuming: {resumed} of {total} {noun} already done");
    }
    let count = AtomicUsize::new(resumed);
    let save_error: Mutex<Option<String>> = Mutex::new(None);
    let results = run_points_with(system, base, &todo_keys, companions, |i, r| {
        let n = count.fetch_add(1, Ordering::SeqCst) + 1;
        let key = &todo_keys[i];
        match r {
            Ok(p) => {
                if let Some(s) = &store {
                    if let Err(e) = s.save_key(&key.of(p), p) {
                        if let Ok(mut g) = save_error.lock() {
                            g.get_or_insert(e.to_string());
                        }
                    }
                }
                match &bar {
                    Some(b) => {
                        b.set_message(format!("{key}: Q_max {:.1} kN", p.summary.q_max_n / 1e3));
                        b.inc(1);
                    }
                    None => eprintln!(
                        "[{n}/{total}] {key}: Q_max {:.1} kN, Q_min {:.1} kN, asymmetry {:.4} ({:.2} s)",
                        p.summary.q_max_n / 1e3,
                        p.summary.q_min_n / 1e3,
                        p.summary.asymmetry,
                        p.summary.wall_time_s
                    ),
                }
            }
            Err(e) => {
                let msg = format!("[{n}/{total}] {key} failed: {e}");
                match &bar {
                    Some(b) => {
                        b.println(msg);
                        b.inc(1);
                    }
                    None => eprintln!("{msg}"),
                }
            }
        }
    });
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    if let Ok(g) = save_error.lock() {
        if let Some(e) = g.as_ref() {
            anyhow::bail!("writing a point failed: {e}");
        }
    }
    let mut failures = Vec::new();
    let mut computed = 0;
    for (&i, r) in todo.iter().zip(results) {
        match r {
            Ok(p) => {
                slots[i] = Some(p);
                computed += 1;
            }
            Err(e) => failures.push((keys[i], name_flag(e, given).to_string())),
        }
    }
    Ok(PointsOutcome {
        points: slots.into_iter().flatten().collect(),
        failures,
        resumed,
        computed,
        wall_time_s: start.elapsed().as_secs_f64(),
    })
}

/// What a shard prints and returns: its points are its result (merge the
/// shards with `wheelrail merge`).
pub fn report_shard(
    shard: Shard,
    what: &str,
    out: &Path,
    share: usize,
    total: usize,
    o: &PointsOutcome,
    as_json: bool,
) -> anyhow::Result<bool> {
    if as_json {
        let doc = json!({
            "version": env!("CARGO_PKG_VERSION"),
            "shard": shard.to_string(),
            "points": share,
            "grid_points": total,
            "rows": o.points.iter().map(|p| summary_json(&p.summary)).collect::<Vec<_>>(),
            "failures": failures_json(&o.failures),
            "resumed_points": o.resumed,
            "wall_time_s": o.wall_time_s,
        });
        println!("{}", serde_json::to_string_pretty(&doc)?);
    } else {
        println!(
            "{what} shard {shard}: {} of its {share} points finished ({} resumed, {} failed) in {:.2} s; {} points in the whole grid",
            o.points.len(),
            o.resumed,
            o.failures.len(),
            o.wall_time_s,
            total
        );
        println!(
            "wrote {}/points/; when every shard is done: wheelrail merge DIR... --out DIR",
            out.display()
        );
    }
    for (k, e) in &o.failures {
        eprintln!("error: {k}: {e}");
    }
    Ok(o.failures.is_empty())
}

/// The failures as JSON objects: the key's fields and the error.
pub fn failures_json(failures: &[(PointKey, String)]) -> Vec<serde_json::Value> {
    failures
        .iter()
        .map(|(k, e)| match k.wavelength_m {
            None => json!({"velocity_m_per_s": k.velocity_m_per_s, "error": e}),
            Some(l) => {
                json!({"velocity_m_per_s": k.velocity_m_per_s, "wavelength_m": l, "error": e})
            }
        })
        .collect()
}

/// Writes the Fig. 3 part of a sweep: `sweep.csv`, the two SVG plots.
pub fn write_sweep_outputs(
    dir: &Path,
    cfg: &Config,
    system: &System,
    out: &SweepOutcome,
) -> anyhow::Result<()> {
    ensure_dir(dir)?;
    let pts: Vec<&SweepPoint> = out.points.iter().collect();
    write_atomic(&dir.join("sweep.csv"), sweep_csv(&pts)?.as_bytes())?;
    for f in fig3_figures(
        &pts,
        system.contact().static_load(),
        cfg.excitation.amplitude_m,
        cfg.excitation.wavelength_m,
    )? {
        write_atomic(&dir.join(format!("{}.svg", f.stem)), f.svg.as_bytes())?;
    }
    Ok(())
}

/// `rows` for JSON: one object per velocity with the keys of `run --json`.
pub fn rows_json(out: &SweepOutcome) -> Vec<serde_json::Value> {
    out.points
        .iter()
        .map(|p| serde_json::to_value(&p.summary).unwrap_or_default())
        .collect()
}

/// `wheelrail sweep`.
#[allow(clippy::too_many_arguments)]
pub fn sweep_command(
    mut cfg: Config,
    from: &str,
    to: &str,
    step: &str,
    flags: &CaseFlags,
    out: Option<PathBuf>,
    as_json: bool,
    shard: Option<&str>,
) -> anyhow::Result<bool> {
    let given = flags.apply(&mut cfg)?;
    let v1 = parse_as_key("--from", from, "study.velocity_min_m_per_s")?;
    let v2 = parse_as_key("--to", to, "study.velocity_max_m_per_s")?;
    let dv = parse_as_key("--step", step, "study.velocity_step_m_per_s")?;
    let shard = parse_shard(shard, out.as_deref())?;
    run_sweep_job(&cfg, [v1, v2, dv], &given, out, as_json, shard)
}

/// What a sweep and a map start from: the system, the base settings and
/// the point store of the output directory (if any).
pub struct JobStart {
    /// The system of the configuration.
    pub system: System,
    /// The base settings of every point.
    pub base: RunSettings,
    /// `OUT/points`, with the job recorded in it.
    pub store: Option<PathBuf>,
}

/// The start a sweep and a map share: the system, every velocity checked
/// below the critical speed before any work starts (an error names
/// `velocity_flag`), the base settings, and `job` written into the store of
/// `out`.
///
/// # Errors
/// A bad configuration, a velocity at or above the critical speed, a store
/// that cannot be written.
pub fn start_job(
    cfg: &Config,
    velocities: &[f64],
    velocity_flag: &str,
    out: Option<&Path>,
    job: Job,
) -> anyhow::Result<JobStart> {
    let system = System::from_config(cfg)?;
    for &v in velocities {
        wheelrail::track::Track::check_velocity(system.track(), v)
            .map_err(|e| e.with_parameter(velocity_flag))?;
    }
    let base = RunSettings::from_config(cfg);
    let store = out.map(|d| d.join("points"));
    if let Some(dir) = &store {
        write_job(dir, cfg, &base, job)?;
    }
    Ok(JobStart {
        system,
        base,
        store,
    })
}

/// The arguments of [`stored_points`] but the keys: system, configuration,
/// base settings, store, given flags, the noun of the points.
pub type PointsContext<'a> = (
    &'a System,
    &'a Config,
    &'a RunSettings,
    Option<&'a Path>,
    &'a [&'a str],
    &'a str,
);

/// With a shard and an output directory: computes the shard's share of
/// `keys` into the store and reports it (`Some(success)`); otherwise `None`.
///
/// # Errors
/// As [`stored_points`] and [`report_shard`].
pub fn run_shard(
    shard: Option<Shard>,
    what: &str,
    out: Option<&Path>,
    keys: &[PointKey],
    (system, cfg, base, store, given, noun): PointsContext,
    as_json: bool,
) -> anyhow::Result<Option<bool>> {
    let (Some(shard), Some(dir)) = (shard, out) else {
        return Ok(None);
    };
    let share = shard.share(keys);
    let o = stored_points(system, cfg, base, &share, store, given, noun)?;
    report_shard(shard, what, dir, share.len(), keys.len(), &o, as_json).map(Some)
}

/// The sweep `[from, to, step]` (m/s) of `cfg`, after its flags were parsed;
/// also what `wheelrail merge` runs on merged points.
pub fn run_sweep_job(
    cfg: &Config,
    [v1, v2, dv]: [f64; 3],
    given: &[&str],
    out: Option<PathBuf>,
    as_json: bool,
    shard: Option<Shard>,
) -> anyhow::Result<bool> {
    let velocities = sweep_velocities(v1, v2, dv).map_err(|e| e.with_parameter("--to"))?;
    let keys: Vec<PointKey> = velocities.iter().map(|&v| PointKey::velocity(v)).collect();
    let job = Job::Sweep {
        from_m_per_s: v1,
        to_m_per_s: v2,
        step_m_per_s: dv,
    };
    let JobStart {
        system,
        base,
        store,
    } = start_job(cfg, &velocities, "--to", out.as_deref(), job)?;
    let ctx = (&system, cfg, &base, store.as_deref(), given, "velocities");
    if let Some(done) = run_shard(shard, "sweep", out.as_deref(), &keys, ctx, as_json)? {
        return Ok(done);
    }
    let outcome: SweepOutcome = stored_points(
        &system,
        cfg,
        &base,
        &keys,
        store.as_deref(),
        given,
        "velocities",
    )?
    .into();
    let pts: Vec<&SweepPoint> = outcome.points.iter().collect();
    let h = headline(&pts);
    let doc = json!({
        "version": env!("CARGO_PKG_VERSION"),
        "inputs": {
            "from_m_per_s": v1, "to_m_per_s": v2, "step_m_per_s": dv,
            "amplitude_m": cfg.excitation.amplitude_m, "wavelength_m": cfg.excitation.wavelength_m,
            "config": cfg,
        },
        "critical_velocity_m_per_s": h.map(|h| h.critical_velocity_m_per_s),
        "headline": h,
        "rows": rows_json(&outcome),
        "failures": outcome.failures.iter().map(|(v, e)| json!({"velocity_m_per_s": v, "error": e})).collect::<Vec<_>>(),
        "resumed_points": outcome.resumed,
        "wall_time_s": outcome.wall_time_s,
    });
    if let Some(dir) = &out {
        write_sweep_outputs(dir, cfg, &system, &outcome)?;
        write_atomic(
            &dir.join("summary.json"),
            serde_json::to_string_pretty(&doc)?.as_bytes(),
        )?;
    }
    if as_json {
        println!("{}", serde_json::to_string_pretty(&doc)?);
    } else {
        println!(
            "{:>8} {:>10} {:>10} {:>10} {:>9} {:>8}",
            "V [m/s]", "f [Hz]", "Q_max [kN]", "Q_min [kN]", "asym", "loss %"
        );
        for p in &outcome.points {
            let s = &p.summary;
            println!(
                "{:>8.2} {:>10.2} {:>10.3} {:>10.3} {:>9.5} {:>8.2}",
                s.velocity_m_per_s,
                s.excitation_frequency_hz,
                s.q_max_n / 1e3,
                s.q_min_n / 1e3,
                s.asymmetry,
                100.0 * s.loss_of_contact_fraction
            );
        }
        if let Some(h) = h {
            println!(
                "critical velocity (largest Q_max): {} m/s (refined {:.2} m/s)",
                h.critical_velocity_m_per_s, h.critical_velocity_refined_m_per_s
            );
        }
        println!(
            "{} velocities ({} resumed) in {:.2} s",
            outcome.points.len(),
            outcome.resumed,
            outcome.wall_time_s
        );
        if let Some(dir) = &out {
            println!(
                "wrote {}/sweep.csv, summary.json, fig3_force_extrema.svg, fig3_asymmetry.svg",
                dir.display()
            );
        }
    }
    for (v, e) in &outcome.failures {
        eprintln!("error: V = {v} m/s: {e}");
    }
    Ok(outcome.failures.is_empty())
}
