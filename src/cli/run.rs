//! `wheelrail run`: one non-linear time-domain run.

use std::path::PathBuf;

use serde_json::json;

use wheelrail::config::{Config, Engine};
use wheelrail::output::{ensure_dir, time_history_csv, write_atomic};
use wheelrail::system::System;
use wheelrail::time_domain::{run, RunSettings, RunSummary};
use wheelrail::Error;

use super::parse_as_key;

/// Flags of `run` (and `sweep`) that override configuration keys.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct CaseFlags {
    /// Corrugation amplitude, m (overrides excitation.amplitude_m).
    #[arg(long, value_name = "A", allow_hyphen_values = true)]
    pub amplitude: Option<String>,
    /// Corrugation wavelength, m (overrides excitation.wavelength_m).
    #[arg(long, value_name = "L", allow_hyphen_values = true)]
    pub wavelength: Option<String>,
    /// Time step, s (overrides solver.time_step_s; default automatic).
    #[arg(long = "time-step", value_name = "DT", allow_hyphen_values = true)]
    pub time_step: Option<String>,
    /// Simulated time, s (overrides solver.duration_s; default automatic).
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub duration: Option<String>,
    /// Convolution engine: fast (exact blocked FFT) or direct (reference O(N^2) sum).
    #[arg(long, value_enum)]
    pub engine: Option<EngineFlag>,
}

/// `--engine` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum EngineFlag {
    /// Exact blocked FFT convolution.
    Fast,
    /// The direct O(N^2) sum.
    Direct,
}

/// (flag, configuration key) pairs, to name the flag in errors about a
/// value the user gave on the command line.
pub const FLAG_KEYS: &[(&str, &str)] = &[
    ("--velocity", "excitation.velocity_m_per_s"),
    ("--amplitude", "excitation.amplitude_m"),
    ("--wavelength", "excitation.wavelength_m"),
    ("--time-step", "solver.time_step_s"),
    ("--duration", "solver.duration_s"),
];

impl CaseFlags {
    /// Applies the flags to the configuration (values range-checked under
    /// the flag's name); returns the flags that were given.
    pub fn apply(&self, cfg: &mut Config) -> anyhow::Result<Vec<&'static str>> {
        let mut given = Vec::new();
        if let Some(a) = &self.amplitude {
            cfg.excitation.amplitude_m = parse_as_key("--amplitude", a, "excitation.amplitude_m")?;
            given.push("--amplitude");
        }
        if let Some(l) = &self.wavelength {
            cfg.excitation.wavelength_m =
                parse_as_key("--wavelength", l, "excitation.wavelength_m")?;
            given.push("--wavelength");
        }
        if let Some(d) = &self.time_step {
            cfg.solver.time_step_s = Some(parse_as_key("--time-step", d, "solver.time_step_s")?);
            given.push("--time-step");
        }
        if let Some(t) = &self.duration {
            cfg.solver.duration_s = Some(parse_as_key("--duration", t, "solver.duration_s")?);
            given.push("--duration");
        }
        if let Some(e) = self.engine {
            cfg.solver.engine = match e {
                EngineFlag::Fast => Engine::Fast,
                EngineFlag::Direct => Engine::Direct,
            };
        }
        Ok(given)
    }
}

/// Renames the parameter of an error to the flag that supplied it.
pub fn name_flag(e: Error, given: &[&str]) -> Error {
    match wheelrail::config::keyed(e) {
        Error::Parameter(p) => {
            let flag = FLAG_KEYS
                .iter()
                .find(|(f, k)| given.contains(f) && p.parameter() == *k)
                .map(|(f, _)| *f);
            Error::Parameter(match flag {
                Some(f) => p.with_parameter(f),
                None => p,
            })
        }
        other => other,
    }
}

/// The summary as JSON (the public keys of `run --json`).
pub fn summary_json(s: &RunSummary) -> serde_json::Value {
    serde_json::to_value(s).unwrap_or_else(|_| json!({}))
}

/// `wheelrail run`.
pub fn run_command(
    mut cfg: Config,
    velocity: Option<String>,
    flags: &CaseFlags,
    out: Option<PathBuf>,
    as_json: bool,
) -> anyhow::Result<()> {
    let mut given = flags.apply(&mut cfg)?;
    if let Some(v) = &velocity {
        cfg.excitation.velocity_m_per_s =
            parse_as_key("--velocity", v, "excitation.velocity_m_per_s")?;
        given.push("--velocity");
    }
    if cfg.excitation.kind != wheelrail::config::ExcitationKind::Harmonic {
        return super::spectrum::run_other_kind(cfg, out, as_json, &given);
    }
    let system = System::from_config(&cfg)?;
    let settings = RunSettings::from_config(&cfg);
    let result = run(&system, &settings).map_err(|e| name_flag(e, &given))?;
    let s = &result.summary;
    if let Some(dir) = &out {
        ensure_dir(dir)?;
        write_atomic(
            &dir.join("time_history.csv"),
            time_history_csv(&result.history)?.as_bytes(),
        )?;
        let doc = json!({
            "summary": summary_json(s),
            "version": env!("CARGO_PKG_VERSION"),
            "config": cfg,
        });
        write_atomic(
            &dir.join("summary.json"),
            serde_json::to_string_pretty(&doc)?.as_bytes(),
        )?;
    }
    if as_json {
        println!("{}", serde_json::to_string_pretty(&summary_json(s))?);
    } else {
        println!(
            "V = {} m/s, corrugation {} um / {} mm ({:.1} Hz), Q0 = {:.1} kN",
            s.velocity_m_per_s,
            s.amplitude_m * 1e6,
            s.wavelength_m * 1e3,
            s.excitation_frequency_hz,
            s.q0_n / 1e3
        );
        println!(
            "Q_max = {:.3} kN, Q_min = {:.3} kN, asymmetry = {:.4}, dynamic force amplitude = {:.3} kN",
            s.q_max_n / 1e3,
            s.q_min_n / 1e3,
            s.asymmetry,
            s.dynamic_force_amplitude_n / 1e3
        );
        println!(
            "loss of contact: {:.2} % of the time; wheel {:+.3} +- {:.3} um, rail {:+.3} +- {:.3} um (mean +- amplitude)",
            100.0 * s.loss_of_contact_fraction,
            s.z_wheel_mean_m * 1e6,
            s.z_wheel_amplitude_m * 1e6,
            s.z_rail_mean_m * 1e6,
            s.z_rail_amplitude_m * 1e6
        );
        println!(
            "fundamental: {:.3} kN at {:.2} deg (FD {:.3} kN, gap {:.2e}); steady from {:.3} s ({} cycles)",
            s.force_fundamental_amplitude_n / 1e3,
            s.force_fundamental_phase_deg,
            s.fd_force_amplitude_n / 1e3,
            s.fd_gap_relative,
            s.steady_state_start_s,
            s.steady_cycles
        );
        println!(
            "{} steps of {:.4e} s ({} engine): setup {:.3} s, march {:.3} s, total {:.3} s",
            s.steps, s.time_step_s, s.engine, s.setup_time_s, s.march_time_s, s.wall_time_s
        );
        if let Some(dir) = &out {
            println!(
                "wrote {}/time_history.csv and {}/summary.json",
                dir.display(),
                dir.display()
            );
        }
    }
    Ok(())
}
