//! Command-line interface: argument parsing, dispatch, exit codes.
//!
//! Exit status: 0 success; 2 bad input (configuration, flag value, usage),
//! with a one-line message on stderr and nothing on stdout; 1 any other
//! failure (numerical, I/O, a failed validation case).

mod growth;
mod impact;
mod map;
mod merge;
mod models;
mod run;
mod spectrum;
mod study;
mod sweep;
mod track;
mod validate;
mod wear_loop;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use wheelrail::config::Config;
use wheelrail::{Error, ParameterError};

/// An error the user caused (exit status 2).
#[derive(Debug)]
pub struct UsageError(pub String);

impl std::fmt::Display for UsageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for UsageError {}

/// Vertical wheelset / slab track interaction due to rail corrugation
/// (T. Mazilu, 2014): modal Timoshenko wheelset, moving-load track
/// receptance, non-linear Hertz contact, time- and frequency-domain solvers.
#[derive(Debug, Parser)]
#[command(name = "wheelrail", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// The paper's study: Fig. 2 at the critical velocity, the Fig. 3 sweep, the
    /// frequency-domain prediction, plots and the validation report.
    Study {
        /// Configuration file (may name only the keys it changes).
        #[arg(long, value_name = "FILE")]
        config: Option<PathBuf>,
        /// Output directory (an interrupted study resumes from it).
        #[arg(long, value_name = "DIR", default_value = "out")]
        out: PathBuf,
        /// Compute only shard K of N of the sweep's points (1-based) into DIR/points/; assemble with `merge`.
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
    },
    /// A non-linear velocity sweep (Fig. 3) for any case; resumable with --out.
    Sweep {
        /// Configuration file (may name only the keys it changes).
        #[arg(long, value_name = "FILE")]
        config: Option<PathBuf>,
        /// First velocity, m/s.
        #[arg(long, value_name = "V1", allow_hyphen_values = true)]
        from: String,
        /// Last velocity, m/s.
        #[arg(long, value_name = "V2", allow_hyphen_values = true)]
        to: String,
        /// Velocity step, m/s.
        #[arg(long, value_name = "DV", allow_hyphen_values = true)]
        step: String,
        #[command(flatten)]
        case: run::CaseFlags,
        /// Write sweep.csv, summary.json, plots and points/ (for resuming) here.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Print the rows and the critical velocity as JSON on stdout.
        #[arg(long)]
        json: bool,
        /// Compute only shard K of N of the points (1-based) into DIR/points/; assemble with `merge`.
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
    },
    /// Non-linear runs over a grid of velocities and corrugation wavelengths,
    /// with heat maps; resumable with --out.
    Map {
        /// Configuration file (may name only the keys it changes).
        #[arg(long, value_name = "FILE")]
        config: Option<PathBuf>,
        /// Velocities FROM:TO:STEP, m/s.
        #[arg(long, value_name = "FROM:TO:STEP", allow_hyphen_values = true)]
        velocity: String,
        /// Corrugation wavelengths FROM:TO:STEP, m.
        #[arg(long, value_name = "FROM:TO:STEP", allow_hyphen_values = true)]
        wavelength: String,
        #[command(flatten)]
        flags: map::MapFlags,
        /// Write map.csv, summary.json, heat maps and points/ (for resuming) here.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Print the rows and the grid as JSON on stdout.
        #[arg(long)]
        json: bool,
        /// Compute only shard K of N of the points (1-based) into DIR/points/; assemble with `merge`.
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
    },
    /// Linear corrugation growth rate per wheel passage over velocities and
    /// wavelengths (docs/model.md §13), with a heat map.
    Growth {
        /// Configuration file (may name only the keys it changes).
        #[arg(long, value_name = "FILE")]
        config: Option<PathBuf>,
        /// Velocities FROM:TO:STEP, m/s.
        #[arg(long, value_name = "FROM:TO:STEP", allow_hyphen_values = true)]
        velocity: String,
        /// Corrugation wavelengths FROM:TO:STEP, m.
        #[arg(long, value_name = "FROM:TO:STEP", allow_hyphen_values = true)]
        wavelength: String,
        /// Write growth.csv, growth.svg and summary.json here.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Print the rows and the fastest-growing wavelengths as JSON on stdout.
        #[arg(long)]
        json: bool,
    },
    /// The non-linear wear loop on a periodic rail section (continuous or
    /// discrete track, docs/model.md §13); resumable with --out.
    WearLoop {
        /// Configuration file (may name only the keys it changes).
        #[arg(long, value_name = "FILE")]
        config: Option<PathBuf>,
        /// Number of wheel passages.
        #[arg(long, value_name = "N", allow_hyphen_values = true)]
        passes: String,
        /// Velocity, m/s.
        #[arg(long, value_name = "V", allow_hyphen_values = true)]
        velocity: String,
        /// Write profile.csv, profiles.csv, bands.csv, bands.svg, band_growth.csv, wear_loop.json and the resumable state here.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
    },
    /// Assemble the outputs of a sharded sweep, map or study from the points of its directories.
    Merge {
        /// Output directories of the shards (each with points/job.json).
        #[arg(value_name = "DIR", required = true)]
        dirs: Vec<PathBuf>,
        /// Write the merged outputs here (default: the first DIR).
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
    },
    /// Print the default configuration (or a preset) as a commented TOML file.
    Params {
        /// A built-in preset: slab (the defaults), and the others listed by an unknown name.
        #[arg(long, value_name = "NAME")]
        preset: Option<String>,
    },
    /// Symmetric natural frequencies of the wheelset (transfer-matrix and FE).
    Modes {
        /// Configuration file (may name only the keys it changes).
        #[arg(long, value_name = "FILE")]
        config: Option<PathBuf>,
        /// Print JSON on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Wheel, rail and contact receptances and the force per roughness.
    Receptance {
        /// Configuration file (may name only the keys it changes).
        #[arg(long, value_name = "FILE")]
        config: Option<PathBuf>,
        /// Velocity of the wheelset, m/s.
        #[arg(long, value_name = "V", allow_hyphen_values = true)]
        velocity: String,
        /// Frequencies seen by the moving wheel, Hz, comma-separated.
        #[arg(long, value_name = "F1,F2,...")]
        freq: String,
        /// Response position on a discrete track, m from a support (V = 0; default 0, above a support).
        #[arg(long = "position-m", value_name = "X", allow_hyphen_values = true)]
        position: Option<String>,
        /// Load position on a discrete track, m from a support (V = 0; default: the response position).
        #[arg(
            long = "load-position-m",
            value_name = "XF",
            allow_hyphen_values = true
        )]
        load_position: Option<String>,
        /// Also the moving-load receptance harmonics alpha_p, p = -M..M (points[].rail_harmonics).
        #[arg(long, value_name = "M", allow_hyphen_values = true)]
        harmonics: Option<String>,
        /// Print JSON on stdout.
        #[arg(long)]
        json: bool,
    },
    /// One non-linear time-domain run (defaults: the reference case 84 m/s, 30 um / 80 mm).
    Run {
        /// Configuration file (may name only the keys it changes).
        #[arg(long, value_name = "FILE")]
        config: Option<PathBuf>,
        /// Velocity, m/s (overrides excitation.velocity_m_per_s).
        #[arg(long, value_name = "V", allow_hyphen_values = true)]
        velocity: Option<String>,
        #[command(flatten)]
        case: run::CaseFlags,
        #[command(flatten)]
        excitation: spectrum::ExcitationFlags,
        /// Write time_history.csv and summary.json into this directory.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Print the summary as JSON on stdout.
        #[arg(long)]
        json: bool,
    },
    /// A discrete defect (wheel flat, dipped joint, bump) swept over speed: peak force, P1 and P2, loss of contact, and the force history at one speed.
    Impact {
        /// Configuration file (may name only the keys it changes).
        #[arg(long, value_name = "FILE")]
        config: Option<PathBuf>,
        /// Velocities FROM:TO:STEP, m/s.
        #[arg(long, value_name = "V1:V2:DV", allow_hyphen_values = true)]
        velocity: String,
        /// Velocity of the force history, m/s (default: the middle of the sweep).
        #[arg(
            long = "history-velocity",
            value_name = "V",
            allow_hyphen_values = true
        )]
        history_velocity: Option<String>,
        #[command(flatten)]
        excitation: spectrum::ExcitationFlags,
        /// Write summary.json, force_history.csv and the charts into this directory.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Print JSON on stdout.
        #[arg(long)]
        json: bool,
    },
    /// 1/3-octave band spectra of a random roughness profile: contact force and wheel and rail velocity, time domain against the linear frequency domain.
    Spectrum {
        /// Configuration file (may name only the keys it changes).
        #[arg(long, value_name = "FILE")]
        config: Option<PathBuf>,
        /// Velocity, m/s.
        #[arg(long, value_name = "V", allow_hyphen_values = true)]
        velocity: String,
        #[command(flatten)]
        excitation: spectrum::ExcitationFlags,
        /// Write summary.json, time_history.csv and the bar charts into this directory.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Print JSON on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Run the validation registry and write report.md, report.html, summary.json.
    Validate {
        /// Configuration file (may name only the keys it changes).
        #[arg(long, value_name = "FILE")]
        config: Option<PathBuf>,
        /// Output directory.
        #[arg(long, value_name = "DIR", default_value = "out/validation")]
        out: PathBuf,
        /// Only the quick subset (the cargo test gates).
        #[arg(long)]
        quick: bool,
        /// Rewrite the regression baselines in DIR (default validation/baselines) from this run.
        #[arg(long, value_name = "DIR", num_args = 0..=1, default_missing_value = "validation/baselines")]
        rebaseline: Option<PathBuf>,
    },
    /// The track's properties: critical speed, cut-on and pinned-pinned frequencies, decay rate, dispersion, receptance.
    Track {
        /// Configuration file (may name only the keys it changes).
        #[arg(long, value_name = "FILE")]
        config: Option<PathBuf>,
        /// Print JSON on stdout.
        #[arg(long)]
        json: bool,
        /// Write track.json and the plots (track_receptance.svg, track_decay_rate.svg) here.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
    },
    /// Track critical speed, cut-on frequencies and dispersion curves.
    CriticalSpeed {
        /// Configuration file (may name only the keys it changes).
        #[arg(long, value_name = "FILE")]
        config: Option<PathBuf>,
        /// Print JSON on stdout.
        #[arg(long)]
        json: bool,
    },
}

/// Loads `--config` or the defaults; a file that cannot be read is the
/// user's error (exit status 2) like one that cannot be parsed.
pub fn load_config(path: &Option<PathBuf>) -> anyhow::Result<Config> {
    match path {
        Some(p) => Config::from_file(p).map_err(|e| match e {
            Error::Io { path, source } => UsageError(format!("--config {path}: {source}")).into(),
            other => other.into(),
        }),
        None => Ok(Config::default()),
    }
}

/// Parses a flag value as a number; the error names the flag.
pub fn parse_number(flag: &str, text: &str) -> Result<f64, UsageError> {
    text.trim()
        .parse::<f64>()
        .map_err(|_| UsageError(format!("{flag} = {text:?} is not a number")))
}

/// Parses `--shard K/N` (1-based `K` of `N`); a shard needs an output
/// directory (its points are its result).
pub fn parse_shard(
    text: Option<&str>,
    out: Option<&std::path::Path>,
) -> Result<Option<wheelrail::study::Shard>, UsageError> {
    let Some(t) = text else { return Ok(None) };
    let bad = || {
        UsageError(format!(
            "--shard = {t:?} is not K/N with 1 <= K <= N (e.g. 2/8)"
        ))
    };
    let (k, n) = t.trim().split_once('/').ok_or_else(bad)?;
    let k: usize = k.trim().parse().map_err(|_| bad())?;
    let n: usize = n.trim().parse().map_err(|_| bad())?;
    let shard = wheelrail::study::Shard::new(k, n).map_err(|_| bad())?;
    if out.is_none() {
        return Err(UsageError(
            "--shard needs --out DIR (the points of a shard are its result)".into(),
        ));
    }
    Ok(Some(shard))
}

/// Parses a flag value with the range of a configuration key.
pub fn parse_as_key(flag: &str, text: &str, key: &str) -> anyhow::Result<f64> {
    let v = parse_number(flag, text)?;
    Ok(wheelrail::config::check(key, key, v).map_err(|e| e.with_parameter(flag))?)
}

fn is_usage(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<UsageError>().is_some()
            || c.downcast_ref::<ParameterError>().is_some()
            || matches!(
                c.downcast_ref::<Error>(),
                Some(Error::Parameter(_)) | Some(Error::Config(_))
            )
    })
}

/// Runs the command line; returns the exit status.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind;
            match e.kind() {
                ErrorKind::DisplayHelp
                | ErrorKind::DisplayVersion
                | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
                    let _ = e.print();
                    return if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                        ExitCode::from(2)
                    } else {
                        ExitCode::SUCCESS
                    };
                }
                _ => {
                    let text = e.to_string();
                    let first = text.lines().next().unwrap_or("invalid arguments");
                    eprintln!("{first} (see wheelrail --help)");
                    return ExitCode::from(2);
                }
            }
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let msg = format!("{e:#}").replace('\n', " ");
            eprintln!("error: {msg}");
            if is_usage(&e) {
                ExitCode::from(2)
            } else {
                ExitCode::from(1)
            }
        }
    }
}

fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Study { config, out, shard } => {
            let cfg = load_config(&config)?;
            let shard = parse_shard(shard.as_deref(), Some(&out))?;
            if study::study_command(&cfg, &out, shard)? {
                Ok(())
            } else {
                Err(anyhow::anyhow!(
                    "some velocities of the sweep failed (see above)"
                ))
            }
        }
        Command::Sweep {
            config,
            from,
            to,
            step,
            case,
            out,
            json,
            shard,
        } => {
            let cfg = load_config(&config)?;
            if sweep::sweep_command(cfg, &from, &to, &step, &case, out, json, shard.as_deref())? {
                Ok(())
            } else {
                Err(anyhow::anyhow!(
                    "some velocities of the sweep failed (see above)"
                ))
            }
        }
        Command::Map {
            config,
            velocity,
            wavelength,
            flags,
            out,
            json,
            shard,
        } => {
            let cfg = load_config(&config)?;
            if map::map_command(
                cfg,
                &velocity,
                &wavelength,
                &flags,
                out,
                json,
                shard.as_deref(),
            )? {
                Ok(())
            } else {
                Err(anyhow::anyhow!("some points of the map failed (see above)"))
            }
        }
        Command::Growth {
            config,
            velocity,
            wavelength,
            out,
            json,
        } => {
            let cfg = load_config(&config)?;
            growth::growth_command(cfg, &velocity, &wavelength, out, json)
        }
        Command::WearLoop {
            config,
            passes,
            velocity,
            out,
        } => {
            let cfg = load_config(&config)?;
            wear_loop::wear_loop_command(cfg, &passes, &velocity, out)
        }
        Command::Merge { dirs, out } => {
            if merge::merge_command(&dirs, out)? {
                Ok(())
            } else {
                Err(anyhow::anyhow!("some points failed (see above)"))
            }
        }
        Command::Params { preset } => {
            match preset {
                Some(name) => print!("{}", wheelrail::config::presets::preset_toml(&name)?),
                None => print!("{}", wheelrail::config::default_toml()),
            }
            Ok(())
        }
        Command::Modes { config, json } => models::modes(&load_config(&config)?, json),
        Command::Receptance {
            config,
            velocity,
            freq,
            position,
            load_position,
            harmonics,
            json,
        } => {
            let cfg = load_config(&config)?;
            let where_ = models::ReceptanceFlags {
                position,
                load_position,
                harmonics,
            };
            models::receptance(&cfg, &velocity, &freq, &where_, json)
        }
        Command::Run {
            config,
            velocity,
            case,
            excitation,
            out,
            json,
        } => {
            let mut cfg = load_config(&config)?;
            excitation.apply(&mut cfg)?;
            run::run_command(cfg, velocity, &case, out, json)
        }
        Command::Impact {
            config,
            velocity,
            history_velocity,
            excitation,
            out,
            json,
        } => impact::impact_command(
            load_config(&config)?,
            &velocity,
            history_velocity,
            &excitation,
            out,
            json,
        ),
        Command::Spectrum {
            config,
            velocity,
            excitation,
            out,
            json,
        } => spectrum::spectrum_command(load_config(&config)?, &velocity, &excitation, out, json),
        Command::Validate {
            config,
            out,
            quick,
            rebaseline,
        } => {
            let cfg = load_config(&config)?;
            if validate::validate_command(&cfg, &out, quick, rebaseline)? {
                Ok(())
            } else {
                Err(anyhow::anyhow!("validation cases failed (see the report)"))
            }
        }
        Command::Track { config, json, out } => {
            track::track_command(&load_config(&config)?, json, out)
        }
        Command::CriticalSpeed { config, json } => {
            models::critical_speed(&load_config(&config)?, json)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> u64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        }
        fn pick<'a>(&mut self, xs: &[&'a str]) -> &'a str {
            xs[(self.next() % xs.len() as u64) as usize]
        }
    }

    const COMMANDS: &[&str] = &[
        "study",
        "sweep",
        "run",
        "validate",
        "params",
        "modes",
        "receptance",
        "critical-speed",
        "track",
        "map",
        "merge",
        "bogus",
        "",
    ];
    const FLAGS: &[&str] = &[
        "--config",
        "--velocity",
        "--amplitude",
        "--wavelength",
        "--time-step",
        "--duration",
        "--engine",
        "--out",
        "--json",
        "--freq",
        "--from",
        "--to",
        "--step",
        "--quick",
        "--rebaseline",
        "--shard",
        "--help",
        "-x",
        "--",
    ];
    const VALUES: &[&str] = &[
        "84",
        "0",
        "-1",
        "nan",
        "NaN",
        "inf",
        "-inf",
        "1e30",
        "1e-30",
        "30e-6",
        "0.08",
        "abc",
        "",
        " ",
        "1,2,3",
        "100,,",
        "fast",
        "direct",
        "slow",
        "1e-5",
        "1e309",
        "0x10",
        "--json",
        "10",
        "100",
        "1.5e2",
        "\u{0}",
        "1e-320",
        "-0",
        "1/3",
        "3/3",
        "0/2",
        "4/3",
        "1/0",
        "/",
        "10:100:1",
        "0.02:0.2:0.005",
        "1:2",
        "::",
        "5:1:1",
        "1:2:-1",
        "1:2:nan",
        "0.02:0.2:1e-9",
    ];

    /// At least 100 000 generated command lines: the parser and the flag
    /// checks never panic, and every refusal is one line.
    #[test]
    fn generated_command_lines_never_panic() {
        let mut rng = Rng(42);
        let n = 100_000;
        let mut parsed = 0;
        for _ in 0..n {
            let mut args = vec!["wheelrail".to_string()];
            let c = rng.pick(COMMANDS);
            if !c.is_empty() {
                args.push(c.to_string());
            }
            for _ in 0..(rng.next() % 6) {
                args.push(rng.pick(FLAGS).to_string());
                if !rng.next().is_multiple_of(4) {
                    args.push(rng.pick(VALUES).to_string());
                }
            }
            match Cli::try_parse_from(&args) {
                Ok(cli) => {
                    parsed += 1;
                    // the flag-value checks of the commands that take them
                    let mut cfg = Config::default();
                    let r = match &cli.command {
                        Command::Run { velocity, case, .. } => {
                            case.apply(&mut cfg).and_then(|_| match velocity {
                                Some(v) => {
                                    parse_as_key("--velocity", v, "excitation.velocity_m_per_s")
                                        .map(|_| Vec::new())
                                }
                                None => Ok(Vec::new()),
                            })
                        }
                        Command::Sweep {
                            from,
                            to,
                            step,
                            case,
                            shard,
                            out,
                            ..
                        } => case.apply(&mut cfg).and_then(|g| {
                            parse_as_key("--from", from, "study.velocity_min_m_per_s")?;
                            parse_as_key("--to", to, "study.velocity_max_m_per_s")?;
                            parse_as_key("--step", step, "study.velocity_step_m_per_s")?;
                            parse_shard(shard.as_deref(), out.as_deref())?;
                            Ok(g)
                        }),
                        Command::Map {
                            velocity,
                            wavelength,
                            shard,
                            out,
                            ..
                        } => map::parse_velocity_range(velocity).and_then(|v| {
                            let l = map::parse_wavelength_range(wavelength)?;
                            map::map_grid(v, l)?;
                            parse_shard(shard.as_deref(), out.as_deref())?;
                            Ok(Vec::new())
                        }),
                        _ => Ok(Vec::new()),
                    };
                    if let Err(e) = r {
                        let m = format!("{e:#}");
                        assert!(!m.contains('\n') && is_usage(&e), "{args:?}: {m}");
                    }
                }
                Err(e) => {
                    // help and version are not errors; everything else has a first line
                    let text = e.to_string();
                    assert!(
                        text.lines().next().is_some_and(|l| !l.is_empty()),
                        "{args:?}"
                    );
                }
            }
        }
        assert!(parsed > 1000 && parsed < n, "{parsed}");
    }
}
