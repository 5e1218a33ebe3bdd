//! `wheelrail wear-loop`: the non-linear wear loop on the continuous track
//! (docs/model.md §13): a periodic rail section with the configured
//! corrugation as its initial profile, passed repeatedly at one velocity;
//! each step one time-domain run on the current profile, the wear of its
//! force history and the profile update for the passes the step stands
//! for. Resumable from the last saved profile in `--out`.

use std::path::{Path, PathBuf};

use serde_json::json;

use wheelrail::config::Config;
use wheelrail::excitation::HarmonicCorrugation;
use wheelrail::output::{ensure_dir, write_atomic};
use wheelrail::system::System;
use wheelrail::time_domain::{RunSettings, Solver};
use wheelrail::wear::{wear_pass, GrowthModel, RailSection};

use super::{parse_as_key, parse_number, UsageError};

/// Wavelengths of the configured corrugation in the section.
pub const SECTION_WAVES: usize = 4;
/// Samples per wavelength of the section.
pub const SAMPLES_PER_WAVE: usize = 88;
/// Simulated steps the passes are spread over (fewer if a step would
/// change the profile by more than the bound: the step is then halved).
pub const STEPS: usize = 20;
/// Largest number of simulated steps of one invocation (each is a
/// time-domain run): a loop whose bound needs more stops with a message.
pub const MAX_RUNS: usize = 1000;

/// The saved state of a loop.
#[derive(Debug, serde::Serialize, serde::Deserialize)]
struct State {
    velocity_m_per_s: f64,
    spacing_m: f64,
    shortest_wavelength_m: f64,
    passes_done: f64,
    heights_m: Vec<f64>,
    config: serde_json::Value,
}

fn load_state(dir: &Path) -> Option<State> {
    let text = std::fs::read_to_string(dir.join("wear_loop_state.json")).ok()?;
    serde_json::from_str(&text).ok()
}

/// `wheelrail wear-loop`.
pub fn wear_loop_command(
    cfg: Config,
    passes: &str,
    velocity: &str,
    out: Option<PathBuf>,
) -> anyhow::Result<()> {
    let total = parse_number("--passes", passes)?;
    if !(1.0..=1e12).contains(&total) {
        return Err(UsageError(format!("--passes = {passes} is not in 1..1e12")).into());
    }
    let v = parse_as_key("--velocity", velocity, "excitation.velocity_m_per_s")?;
    let system = System::from_config(&cfg)?;
    if system.track().periodic().is_some() {
        return Err(UsageError(
            "wear-loop runs on the continuous track (the time domain of the discrete track is not available)".into(),
        )
        .into());
    }
    system
        .track()
        .check_velocity(v)
        .map_err(|e| e.with_parameter("--velocity"))?;
    let law = cfg.wear.law(&cfg.contact)?;
    let lambda = cfg.excitation.wavelength_m;
    let config_json = serde_json::to_value(&cfg)?;
    let resumed = out
        .as_deref()
        .and_then(load_state)
        .filter(|s| s.velocity_m_per_s == v && s.config == config_json);
    let (mut section, mut done) = match resumed {
        Some(s) => (
            RailSection::new(s.spacing_m, s.heights_m, s.shortest_wavelength_m)?,
            s.passes_done,
        ),
        None => {
            let c = HarmonicCorrugation::new(cfg.excitation.amplitude_m, lambda)?;
            (
                RailSection::from_excitation(
                    &c,
                    SECTION_WAVES as f64 * lambda,
                    SECTION_WAVES * SAMPLES_PER_WAVE,
                )?,
                0.0,
            )
        }
    };
    let mut s = RunSettings::from_config(&cfg);
    s.velocity = v;
    let solver = Solver::new(&system, s.resolve_for(&system, &section)?)?;
    let g_linear = GrowthModel::new(&system, law)
        .velocity_row(v, &[lambda])?
        .first()
        .map(|p| p.growth_rate_per_passage)
        .unwrap_or(f64::NAN);
    let a0 = section.harmonic(SECTION_WAVES);
    let done_before = done;
    let mut rows = vec![json!({"passes": done, "amplitude_m": a0.norm()})];
    let mut step = (total / STEPS as f64).max(1.0);
    let start = std::time::Instant::now();
    let mut runs = 0usize;
    while done < total {
        if runs >= MAX_RUNS {
            return Err(UsageError(format!(
                "--passes = {passes}: after {runs} steps of at most {step} passes (the bound: a step changes the profile by at most {} of its rms) {done} passes are done; run again with --out to resume, or take fewer passes",
                wheelrail::wear::section::MAX_STEP_CHANGE
            ))
            .into());
        }
        let n = step.min(total - done);
        let mut trial = section.clone();
        match wear_pass(&solver, &law, &mut trial, v, n) {
            Ok(_) => {
                runs += 1;
                section = trial;
                done += n;
                rows.push(
                    json!({"passes": done, "amplitude_m": section.harmonic(SECTION_WAVES).norm()}),
                );
                if let Some(dir) = &out {
                    ensure_dir(dir)?;
                    let st = State {
                        velocity_m_per_s: v,
                        spacing_m: section.spacing_m(),
                        shortest_wavelength_m: lambda,
                        passes_done: done,
                        heights_m: section.heights().to_vec(),
                        config: config_json.clone(),
                    };
                    write_atomic(
                        &dir.join("wear_loop_state.json"),
                        serde_json::to_string(&st)?.as_bytes(),
                    )?;
                }
            }
            Err(wheelrail::Error::Parameter(p))
                if p.parameter() == wheelrail::wear::section::PASSES_PER_STEP =>
            {
                step *= 0.5;
                if step < 1.0 {
                    return Err(wheelrail::Error::Parameter(p).into());
                }
            }
            Err(e) => return Err(e.into()),
        }
    }
    let a1 = section.harmonic(SECTION_WAVES);
    // the amplitude's growth per passage over this run (the phase of the
    // harmonic drifts with Im of the wear response: the modulus is fitted)
    let fitted = if done > done_before && a0.norm() > 0.0 {
        (a1.norm() / a0.norm()).ln() / (done - done_before)
    } else {
        f64::NAN
    };
    let doc = json!({
        "velocity_m_per_s": v,
        "wavelength_m": lambda,
        "passes": done,
        "simulated_steps": runs,
        "wall_s": start.elapsed().as_secs_f64(),
        "wall_s_per_step": start.elapsed().as_secs_f64() / runs.max(1) as f64,
        "amplitude_initial_m": a0.norm(),
        "amplitude_final_m": a1.norm(),
        "growth_rate_per_passage_fitted": fitted,
        "growth_rate_per_passage_linear": g_linear,
        "history": rows,
    });
    if let Some(dir) = &out {
        ensure_dir(dir)?;
        let mut csv = String::from("x_m,height_m\n");
        for (j, h) in section.heights().iter().enumerate() {
            csv.push_str(&format!("{:e},{:e}\n", j as f64 * section.spacing_m(), h));
        }
        write_atomic(&dir.join("profile.csv"), csv.as_bytes())?;
        write_atomic(
            &dir.join("wear_loop.json"),
            serde_json::to_string_pretty(&doc)?.as_bytes(),
        )?;
    }
    println!(
        "wear-loop: {done} passes at {v} m/s in {runs} steps ({:.3} s per step): the {} mm corrugation from {:.4e} m to {:.4e} m, growth {fitted:.4e} per passage (linear G {g_linear:.4e})",
        start.elapsed().as_secs_f64() / runs.max(1) as f64,
        lambda * 1e3,
        a0.norm(),
        a1.norm()
    );
    Ok(())
}
