//! `wheelrail spectrum` (1/3-octave band spectra of a random profile: the
//! time domain against the linear frequency-domain prediction) and the
//! `run` of any excitation kind other than the harmonic one.

use std::path::{Path, PathBuf};

use serde_json::json;

use wheelrail::analysis::bands::{
    fd_bands_of, fd_bands_periodic, level_db, td_bands, FdBand, ROUGHNESS_REF_M,
    VELOCITY_REF_M_PER_S,
};
use wheelrail::config::{Config, ContactFilterKind, ExcitationKind};
use wheelrail::excitation::{ContactFilter, Excitation, RandomProfile, Smooth};
use wheelrail::math::bands::third_octave_centres_hz;
use wheelrail::output::{ensure_dir, time_history_csv, write_atomic};
use wheelrail::report::excitation::{bar_chart_svg, BarSeries};
use wheelrail::system::System;
use wheelrail::time_domain::excited::{run_transient_excitation, ExcitedRun};
use wheelrail::time_domain::{RunSettings, Solver};
use wheelrail::track::PeriodicTrack;

use super::parse_as_key;
use super::run::{name_flag, summary_json};

/// Lowest band centre reported, Hz.
pub const LOWEST_BAND_HZ: f64 = 20.0;
/// Highest band centre reported, Hz (the wheelset model holds to about
/// 1.5 kHz, its Green's function is converged to 5 kHz: MODEL §2).
pub const HIGHEST_BAND_HZ: f64 = 5000.0;

/// Flags of `run` and `spectrum` for the common excitation keys.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct ExcitationFlags {
    /// Excitation kind (overrides excitation.kind): harmonic, harmonics, profile, spectrum, wheel_flat, dipped_joint, bump.
    #[arg(long, value_name = "KIND")]
    pub kind: Option<String>,
    /// Band spectrum: iso3095_2013, cnossos_rail_average or a CSV file (overrides excitation.spectrum).
    #[arg(long, value_name = "S")]
    pub spectrum: Option<String>,
    /// Added to every band, dB (overrides excitation.level_offset_db).
    #[arg(long = "level-offset", value_name = "DB", allow_hyphen_values = true)]
    pub level_offset: Option<String>,
    /// Seed of the random phases (overrides excitation.seed).
    #[arg(long, value_name = "N")]
    pub seed: Option<String>,
    /// Realisation length, m (overrides excitation.length_m).
    #[arg(long, value_name = "L", allow_hyphen_values = true)]
    pub length: Option<String>,
    /// Contact filter: none, hertz_1d, cnossos (overrides excitation.contact_filter).
    #[arg(long = "contact-filter", value_name = "F")]
    pub contact_filter: Option<String>,
}

fn choice<T: serde::de::DeserializeOwned>(
    flag: &str,
    text: &str,
    valid: &str,
) -> anyhow::Result<T> {
    serde_json::from_value(json!(text))
        .map_err(|_| super::UsageError(format!("{flag} {text}: expected one of {valid}")).into())
}

impl ExcitationFlags {
    /// Applies the flags to `cfg` and checks the section again.
    pub fn apply(&self, cfg: &mut Config) -> anyhow::Result<()> {
        let e = &mut cfg.excitation;
        if let Some(k) = &self.kind {
            e.kind = choice(
                "--kind",
                k,
                "harmonic, harmonics, profile, spectrum, wheel_flat, dipped_joint, bump",
            )?;
        }
        if let Some(s) = &self.spectrum {
            e.spectrum = s.clone();
        }
        if let Some(d) = &self.level_offset {
            e.level_offset_db = parse_as_key("--level-offset", d, "excitation.level_offset_db")?;
        }
        if let Some(s) = &self.seed {
            e.seed = parse_as_key("--seed", s, "excitation.seed")?;
        }
        if let Some(l) = &self.length {
            e.length_m = parse_as_key("--length", l, "excitation.length_m")?;
        }
        if let Some(f) = &self.contact_filter {
            e.contact_filter =
                choice::<ContactFilterKind>("--contact-filter", f, "none, hertz_1d, cnossos")?;
        }
        e.validate()?;
        Ok(())
    }
}

/// The bands (centres, Hz) a random profile covers at `v` (m/s): both edges
/// inside `[V / lambda_max, V / lambda_min]`, centres in
/// [`LOWEST_BAND_HZ`] .. [`HIGHEST_BAND_HZ`].
pub fn covered_bands(v: f64, lambda_min: f64, lambda_max: f64) -> Vec<f64> {
    let e = 10f64.powf(0.05);
    third_octave_centres_hz(LOWEST_BAND_HZ, HIGHEST_BAND_HZ)
        .into_iter()
        .filter(|fc| fc / e >= v / lambda_max && fc * e <= v / lambda_min)
        .collect()
}

/// The analysis of a random profile at one velocity: the time-domain run
/// and the frequency-domain band prediction.
pub struct SpectrumOutcome {
    /// The run.
    pub run: ExcitedRun,
    /// Band centres, Hz.
    pub centres: Vec<f64>,
    /// The filtered roughness, dB re 1 um (from the spectrum).
    pub roughness_db: Vec<f64>,
    /// FD force, dB re 1 N.
    pub force_fd_db: Vec<f64>,
    /// FD wheel velocity, dB re 1e-9 m/s.
    pub wheel_velocity_fd_db: Vec<f64>,
    /// FD rail velocity, dB re 1e-9 m/s.
    pub rail_velocity_fd_db: Vec<f64>,
    /// On a discretely supported track: the parametric force and the
    /// roughness response apart.
    pub periodic: Option<PeriodicBands>,
}

/// The bands of a random profile on a discretely supported track. Even a
/// smooth rail gives a force at `V / L` and its harmonics there (lines in
/// the TD force spectrum): the TD roughness response is the run less the
/// run on a smooth rail (same time step, duration and window), the FD
/// one is the linear model with sidebands about the parametric steady
/// state of the harmonic balance; the parametric force is given apart
/// (TD: the smooth run's bands; FD: the balance's lines `n V / L`).
pub struct PeriodicBands {
    /// TD force less the smooth run's, dB re 1 N.
    pub force_td_roughness_db: Vec<f64>,
    /// TD wheel velocity less the smooth run's, dB re 1e-9 m/s.
    pub wheel_velocity_roughness_db: Vec<f64>,
    /// TD rail velocity less the smooth run's, dB re 1e-9 m/s.
    pub rail_velocity_roughness_db: Vec<f64>,
    /// TD force on a smooth rail, dB re 1 N.
    pub force_td_parametric_db: Vec<f64>,
    /// FD (harmonic balance) force on a smooth rail, dB re 1 N.
    pub force_fd_parametric_db: Vec<f64>,
    /// Sidebands `P` each side of the FD model.
    pub sidebands: usize,
    /// Rail receptance harmonics `M` of the FD model and the run.
    pub track_harmonics: usize,
}

/// The TD bands of `run` less those of the smooth-rail run `smooth`
/// (same window) and the FD prediction with sidebands on the periodic
/// track `pt`.
#[allow(clippy::too_many_arguments)]
fn periodic_bands(
    system: &System,
    pt: &dyn PeriodicTrack,
    settings: &RunSettings,
    profile: &RandomProfile,
    run: &ExcitedRun,
    centres: &[f64],
    source: &[f64],
    psd: impl Fn(f64) -> f64 + Sync,
) -> anyhow::Result<(PeriodicBands, Vec<FdBand>)> {
    let smooth = run_transient_excitation(
        system,
        settings,
        &Smooth(profile),
        "spectrum",
        Some(profile.analysis_window_m()),
        centres,
    )
    .map_err(wheelrail::config::keyed)?;
    let w = run.window.clone();
    let (a, b) = (&run.history, &smooth.history);
    let diff = |x: &[f64], y: &[f64]| -> Vec<f64> {
        x[w.clone()]
            .iter()
            .zip(&y[w.clone()])
            .map(|(p, q)| p - q)
            .collect()
    };
    let td = td_bands(
        centres,
        a.dt,
        &a.roughness[w.clone()],
        &diff(&a.q, &b.q),
        &diff(&a.z_wheel, &b.z_wheel),
        &diff(&a.z_rail, &b.z_rail),
    );
    let m = settings
        .resolve_for(system, profile)
        .map_err(wheelrail::config::keyed)?
        .track_harmonics
        .unwrap_or(0);
    let v = settings.velocity;
    let fd = fd_bands_periodic(system, pt, centres, source, v, m, m, psd)?;
    Ok((
        PeriodicBands {
            force_td_roughness_db: td.force_db,
            wheel_velocity_roughness_db: td.wheel_velocity_db,
            rail_velocity_roughness_db: td.rail_velocity_db,
            force_td_parametric_db: smooth.summary.bands.force_db,
            force_fd_parametric_db: fd
                .parametric_force_ms
                .iter()
                .map(|ms| level_db(*ms, 1.0))
                .collect(),
            sidebands: fd.sidebands,
            track_harmonics: m,
        },
        fd.bands,
    ))
}

/// Runs the random profile of `cfg` (kind `spectrum`) at its velocity and
/// predicts its bands.
pub fn spectrum_outcome(cfg: &Config, system: &System) -> anyhow::Result<SpectrumOutcome> {
    let e = &cfg.excitation;
    let profile: RandomProfile = e.random_profile(&cfg.contact)?;
    let spectrum = e.band_spectrum()?;
    let filter: ContactFilter = e.filter(&cfg.contact)?;
    let v = e.velocity_m_per_s;
    let centres = covered_bands(v, e.min_wavelength_m, e.max_wavelength_m);
    let settings = RunSettings::from_config(cfg);
    let run = run_transient_excitation(
        system,
        &settings,
        &profile,
        "spectrum",
        Some(profile.analysis_window_m()),
        &centres,
    )
    .map_err(wheelrail::config::keyed)?;
    let (lmin, lmax) = (e.min_wavelength_m, e.max_wavelength_m);
    let psd = |k: f64| {
        let l = 2.0 * std::f64::consts::PI / k;
        if l < lmin || l > lmax {
            0.0
        } else {
            spectrum.psd(k) * filter.amplitude(k).powi(2)
        }
    };
    let (fd, periodic) = match system.track().periodic() {
        None => (fd_bands_of(system, &centres, v, psd)?, None),
        Some(pt) => {
            let source = third_octave_centres_hz(v / lmax, v / lmin);
            let (p, fd) = periodic_bands(
                system, pt, &settings, &profile, &run, &centres, &source, psd,
            )?;
            (fd, Some(p))
        }
    };
    Ok(SpectrumOutcome {
        periodic,
        run,
        roughness_db: fd
            .iter()
            .map(|b| level_db(b.roughness_ms, ROUGHNESS_REF_M))
            .collect(),
        force_fd_db: fd.iter().map(|b| level_db(b.force_ms, 1.0)).collect(),
        wheel_velocity_fd_db: fd
            .iter()
            .map(|b| level_db(b.wheel_velocity_ms, VELOCITY_REF_M_PER_S))
            .collect(),
        rail_velocity_fd_db: fd
            .iter()
            .map(|b| level_db(b.rail_velocity_ms, VELOCITY_REF_M_PER_S))
            .collect(),
        centres,
    })
}

/// The `bands` object of `spectrum --json`.
pub fn bands_json(o: &SpectrumOutcome) -> serde_json::Value {
    let b = &o.run.summary.bands;
    json!({
        "band_centre_hz": o.centres,
        "roughness_db": o.roughness_db,
        "force_td_db": b.force_db,
        "force_fd_db": o.force_fd_db,
        "rail_velocity_db": b.rail_velocity_db,
        "wheel_velocity_db": b.wheel_velocity_db,
        "rail_velocity_fd_db": o.rail_velocity_fd_db,
        "wheel_velocity_fd_db": o.wheel_velocity_fd_db,
        "roughness_td_db": b.roughness_db,
        "force_td_roughness_db": o.periodic.as_ref().map(|p| &p.force_td_roughness_db),
        "rail_velocity_roughness_db": o.periodic.as_ref().map(|p| &p.rail_velocity_roughness_db),
        "wheel_velocity_roughness_db": o.periodic.as_ref().map(|p| &p.wheel_velocity_roughness_db),
        "force_td_parametric_db": o.periodic.as_ref().map(|p| &p.force_td_parametric_db),
        "force_fd_parametric_db": o.periodic.as_ref().map(|p| &p.force_fd_parametric_db),
    })
}

fn write_run(
    dir: &Path,
    history: &wheelrail::time_domain::TimeHistory,
    doc: &serde_json::Value,
) -> anyhow::Result<()> {
    ensure_dir(dir)?;
    write_atomic(
        &dir.join("time_history.csv"),
        time_history_csv(history)?.as_bytes(),
    )?;
    write_atomic(
        &dir.join("summary.json"),
        serde_json::to_string_pretty(doc)?.as_bytes(),
    )?;
    Ok(())
}

/// `wheelrail spectrum`.
pub fn spectrum_command(
    mut cfg: Config,
    velocity: &str,
    flags: &ExcitationFlags,
    out: Option<PathBuf>,
    as_json: bool,
) -> anyhow::Result<()> {
    cfg.excitation.kind = ExcitationKind::Spectrum;
    flags.apply(&mut cfg)?;
    cfg.excitation.kind = ExcitationKind::Spectrum;
    cfg.excitation.velocity_m_per_s =
        parse_as_key("--velocity", velocity, "excitation.velocity_m_per_s")?;
    let system = System::from_config(&cfg)?;
    let o =
        spectrum_outcome(&cfg, &system).map_err(|e| match e.downcast::<wheelrail::Error>() {
            Ok(w) => name_flag(w, &["--velocity"]).into(),
            Err(e) => e,
        })?;
    let doc = json!({
        "velocity_m_per_s": cfg.excitation.velocity_m_per_s,
        "spectrum": cfg.excitation.spectrum,
        "level_offset_db": cfg.excitation.level_offset_db,
        "seed": cfg.excitation.seed,
        "length_m": cfg.excitation.length_m,
        "contact_filter": cfg.excitation.contact_filter.as_str(),
        "bands": bands_json(&o),
        "summary": o.run.summary,
    });
    if let Some(dir) = &out {
        let full = json!({"spectrum": doc, "version": env!("CARGO_PKG_VERSION"), "config": cfg});
        write_run(dir, &o.run.history, &full)?;
        for (stem, svg) in spectrum_charts(&o)? {
            write_atomic(&dir.join(format!("{stem}.svg")), svg.as_bytes())?;
        }
    }
    if as_json {
        println!("{}", serde_json::to_string_pretty(&doc)?);
    } else {
        let s = &o.run.summary;
        println!(
            "V = {} m/s, spectrum {} {:+} dB, seed {}, {} m after a {} m lead-in, filter {}",
            cfg.excitation.velocity_m_per_s,
            cfg.excitation.spectrum,
            cfg.excitation.level_offset_db,
            cfg.excitation.seed,
            cfg.excitation.length_m,
            cfg.excitation.lead_in_m,
            cfg.excitation.contact_filter.as_str()
        );
        println!(
            "Q_max = {:.3} kN, Q_min = {:.3} kN, loss of contact {:.2} % (longest {:.3e} s); {} steps of {:.3e} s",
            s.q_max_n / 1e3,
            s.q_min_n / 1e3,
            100.0 * s.loss_of_contact_fraction,
            s.longest_loss_of_contact_s,
            s.steps,
            s.time_step_s
        );
        if let Some(p) = &o.periodic {
            println!(
                "discrete supports: TD roughness response = run less the smooth-rail run; FD with {} sidebands about the parametric state (harmonic balance), M = {}",
                p.sidebands, p.track_harmonics
            );
            print_table(
                "force TD total / TD roughness / FD [dB re 1 N]  parametric TD / FD [dB re 1 N]",
                &o,
                &[
                    &[&s.bands.force_db, &p.force_td_roughness_db, &o.force_fd_db],
                    &[&p.force_td_parametric_db, &p.force_fd_parametric_db],
                ],
            );
        }
        print_table(
            "force TD / FD [dB re 1 N]  wheel / rail velocity TD [dB re 1e-9 m/s]",
            &o,
            &[
                &[&s.bands.force_db, &o.force_fd_db],
                &[&s.bands.wheel_velocity_db, &s.bands.rail_velocity_db],
            ],
        );
        if let Some(dir) = &out {
            println!(
                "wrote {}/summary.json, time_history.csv, spectrum_*.svg",
                dir.display()
            );
        }
    }
    Ok(())
}

/// Prints the band table: centre, roughness and the `groups` of columns
/// (dB; groups two spaces apart, columns one).
fn print_table(header: &str, o: &SpectrumOutcome, groups: &[&[&Vec<f64>]]) {
    println!("band [Hz]  roughness [dB re 1 um]  {header}");
    for i in 0..o.centres.len() {
        let row: Vec<String> = groups
            .iter()
            .map(|g| {
                g.iter()
                    .map(|c| format!("{:8.2}", c[i]))
                    .collect::<Vec<_>>()
                    .join(" ")
            })
            .collect();
        println!(
            "{:9.1}  {:8.2}  {}",
            o.centres[i],
            o.roughness_db[i],
            row.join("  ")
        );
    }
}

/// The bar charts of `spectrum --out`.
fn spectrum_charts(o: &SpectrumOutcome) -> anyhow::Result<Vec<(String, String)>> {
    let b = &o.run.summary.bands;
    let force = match &o.periodic {
        None => bar_chart_svg(
            "Contact force, 1/3-octave bands: time domain and linear frequency domain",
            "dB re 1 N",
            &o.centres,
            &[
                BarSeries {
                    label: "time domain".into(),
                    values: b.force_db.clone(),
                },
                BarSeries {
                    label: "frequency domain".into(),
                    values: o.force_fd_db.clone(),
                },
            ],
        ),
        Some(p) => bar_chart_svg(
            "Contact force, 1/3-octave bands, discrete supports",
            "dB re 1 N",
            &o.centres,
            &[
                BarSeries {
                    label: "TD total".into(),
                    values: b.force_db.clone(),
                },
                BarSeries {
                    label: "TD roughness (run - smooth)".into(),
                    values: p.force_td_roughness_db.clone(),
                },
                BarSeries {
                    label: "FD with sidebands".into(),
                    values: o.force_fd_db.clone(),
                },
                BarSeries {
                    label: "parametric (FD)".into(),
                    values: p.force_fd_parametric_db.clone(),
                },
            ],
        ),
    };
    let rough = bar_chart_svg(
        "Roughness after the contact filter, 1/3-octave bands",
        "dB re 1 um",
        &o.centres,
        &[
            BarSeries {
                label: "spectrum".into(),
                values: o.roughness_db.clone(),
            },
            BarSeries {
                label: "realisation (time domain)".into(),
                values: b.roughness_db.clone(),
            },
        ],
    );
    let vel = bar_chart_svg(
        "Velocity at the contact, 1/3-octave bands (time domain)",
        "dB re 1e-9 m/s",
        &o.centres,
        &[
            BarSeries {
                label: "wheel".into(),
                values: b.wheel_velocity_db.clone(),
            },
            BarSeries {
                label: "rail".into(),
                values: b.rail_velocity_db.clone(),
            },
        ],
    );
    Ok(vec![
        ("spectrum_force".into(), force),
        ("spectrum_roughness".into(), rough),
        ("spectrum_velocity".into(), vel),
    ])
}

/// `wheelrail run` for a kind other than `harmonic`: the steady state of a
/// periodic excitation (the keys of `run --json`), else the transient
/// summary.
pub fn run_other_kind(
    cfg: Config,
    out: Option<PathBuf>,
    as_json: bool,
    given: &[&str],
) -> anyhow::Result<()> {
    let system = System::from_config(&cfg)?;
    let kind = cfg.excitation.kind.as_str();
    if cfg.excitation.kind == ExcitationKind::Spectrum {
        let o = spectrum_outcome(&cfg, &system)?;
        let doc = json!({"summary": o.run.summary, "bands": bands_json(&o)});
        return finish(&cfg, &o.run.history, doc, out, as_json, &o.run.summary);
    }
    let excitation: Box<dyn Excitation> = cfg.excitation.model(&cfg.contact)?;
    let settings = RunSettings::from_config(&cfg);
    if excitation.spatial_period().is_some() {
        let resolved = settings
            .resolve_for(&system, excitation.as_ref())
            .map_err(|e| name_flag(e, given))?;
        let solver = Solver::new(&system, resolved)?;
        let r = solver
            .run_excitation(excitation.as_ref())
            .map_err(|e| name_flag(e, given))?;
        let s = summary_json(&r.summary);
        if let Some(dir) = &out {
            write_run(
                dir,
                &r.history,
                &json!({"summary": s, "kind": kind, "version": env!("CARGO_PKG_VERSION"), "config": cfg}),
            )?;
        }
        if as_json {
            println!("{}", serde_json::to_string_pretty(&s)?);
        } else {
            let m = &r.summary;
            println!(
                "{kind}: V = {} m/s, period {:.4} s; Q_max = {:.3} kN, Q_min = {:.3} kN, loss of contact {:.2} %; fundamental {:.3} kN (FD {:.3} kN)",
                m.velocity_m_per_s,
                1.0 / r.summary.excitation_frequency_hz.max(f64::MIN_POSITIVE),
                m.q_max_n / 1e3,
                m.q_min_n / 1e3,
                100.0 * m.loss_of_contact_fraction,
                m.force_fundamental_amplitude_n / 1e3,
                m.fd_force_amplitude_n / 1e3
            );
        }
        return Ok(());
    }
    let centres = third_octave_centres_hz(LOWEST_BAND_HZ, HIGHEST_BAND_HZ);
    let run = run_transient_excitation(
        &system,
        &settings,
        excitation.as_ref(),
        kind,
        None,
        &centres,
    )
    .map_err(|e| name_flag(e, given))?;
    let doc = json!({"summary": run.summary});
    finish(&cfg, &run.history, doc, out, as_json, &run.summary)
}

fn finish(
    cfg: &Config,
    history: &wheelrail::time_domain::TimeHistory,
    doc: serde_json::Value,
    out: Option<PathBuf>,
    as_json: bool,
    s: &wheelrail::time_domain::excited::TransientSummary,
) -> anyhow::Result<()> {
    if let Some(dir) = &out {
        let mut full = doc.clone();
        full["version"] = json!(env!("CARGO_PKG_VERSION"));
        full["config"] = serde_json::to_value(cfg)?;
        write_run(dir, history, &full)?;
    }
    if as_json {
        println!("{}", serde_json::to_string_pretty(&doc)?);
    } else {
        println!(
            "{}: V = {} m/s, Q0 = {:.1} kN; Q_max = {:.3} kN at {:.4} s, Q_min = {:.3} kN",
            s.kind,
            s.velocity_m_per_s,
            s.q0_n / 1e3,
            s.q_max_n / 1e3,
            s.q_max_time_s,
            s.q_min_n / 1e3
        );
        println!(
            "loss of contact: {:.3} % of the window, longest {:.3e} s, {} intervals; window {:.4}..{:.4} s; {} steps of {:.3e} s",
            100.0 * s.loss_of_contact_fraction,
            s.longest_loss_of_contact_s,
            s.loss_of_contact_intervals_s.len(),
            s.analysis_start_s,
            s.analysis_end_s,
            s.steps,
            s.time_step_s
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
