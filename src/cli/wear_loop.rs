//! `wheelrail wear-loop`: the non-linear wear loop (docs/model.md §13): a
//! periodic rail section with the configured excitation as its initial
//! profile, passed repeatedly at one velocity; each step one time-domain run
//! on the current profile (through the contact filter of
//! `excitation.contact_filter`), the wear of its force history and the
//! profile update for the passes the step stands for. Every step the
//! roughness 1/3-octave band spectrum of the section is saved; the growth
//! per band is fitted over the passes (least squares of `ln` of the band
//! amplitude) and set beside the linear prediction. Runs on the continuous
//! and the discrete track; resumable from the last saved profile in `--out`.
//!
//! **The section** (the rule): `harmonic`: [`SECTION_WAVES`] wavelengths
//! (on a discrete track the common period of the wavelength and the support
//! spacing), [`SAMPLES_PER_WAVE`] samples per wavelength; `spectrum`: one
//! period of the random realisation, `excitation.length_m` (the lead-in
//! left out); any other kind: its spatial period, else its extent (a
//! transient defect repeated with the section). These are sampled at
//! [`SAMPLES_PER_SHORTEST_WAVE`] samples per shortest wavelength of the
//! excitation (an even count). On a discrete track the section must hold a
//! whole number of support spacings. The initial profile is the rail's
//! roughness without the contact filter; the filter acts on what the
//! contact sees in every run.

use std::io::Write;
use std::path::{Path, PathBuf};

use serde_json::json;

use wheelrail::analysis::bands::{level_db, ROUGHNESS_REF_M};
use wheelrail::config::{Config, ExcitationKind};
use wheelrail::excitation::{ContactFilter, HarmonicCorrugation};
use wheelrail::output::{ensure_dir, write_atomic};
use wheelrail::report::plot::{render_heat_map, HeatMap};
use wheelrail::system::System;
use wheelrail::time_domain::{ParametricState, RunSettings, Solver};
use wheelrail::wear::section::{band_growth_linear, log_growth_fit, PASSES_PER_STEP};
use wheelrail::wear::{wear_pass_filtered, GrowthModel, RailSection};

use super::{parse_as_key, parse_number, UsageError};

/// Wavelengths of a harmonic corrugation in the section (continuous track).
pub const SECTION_WAVES: usize = 4;
/// Samples per wavelength of a harmonic section.
pub const SAMPLES_PER_WAVE: usize = 88;
/// Samples per shortest wavelength of a section of another kind (the band
/// levels need 2; 16 keep the linear interpolation of the run's input
/// within 2 % of the shortest wave's amplitude).
pub const SAMPLES_PER_SHORTEST_WAVE: usize = 16;
/// Largest number of samples of a section.
pub const MAX_SECTION_SAMPLES: usize = 1 << 16;
/// Simulated steps the passes are spread over (fewer if a step would
/// change the profile by more than the bound: the step is then halved).
pub const STEPS: usize = 20;
/// Largest number of simulated steps of one invocation (each is a
/// time-domain run): a loop whose bound needs more stops with a message.
pub const MAX_RUNS: usize = 1000;
/// A band whose initial mean square is below this fraction of the largest
/// band's (60 dB down) holds only what the interpolation and the wear of the
/// other bands put into it, not a roughness that grows by itself: its
/// growth is not fitted (null) and the spectrogram leaves it grey.
pub const EMPTY_BAND_RATIO: f64 = 1e-6;
/// Relative tolerance of "a whole number of support spacings".
const WHOLE_BAYS_TOL: f64 = 1e-9;

/// The band spectrum of one saved step.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
struct BandRow {
    /// Passes done, at the saved profile.
    passes: f64,
    /// Mean square of the roughness per band, m^2.
    mean_squares_m2: Vec<f64>,
}

/// The saved state of a loop.
#[derive(Debug, serde::Serialize, serde::Deserialize)]
struct State {
    velocity_m_per_s: f64,
    spacing_m: f64,
    shortest_wavelength_m: f64,
    passes_done: f64,
    heights_m: Vec<f64>,
    config: serde_json::Value,
    /// The initial profile (the band prediction starts from it).
    #[serde(default)]
    initial_heights_m: Vec<f64>,
    /// The band spectra of the saved steps so far.
    #[serde(default)]
    bands: Vec<BandRow>,
}

fn load_state(dir: &Path) -> Option<State> {
    let text = std::fs::read_to_string(dir.join("wear_loop_state.json")).ok()?;
    serde_json::from_str(&text).ok()
}

/// The initial section of the configured excitation (the rule of the module
/// documentation) and, for a harmonic corrugation, the index of its
/// harmonic in the section.
fn initial_section(cfg: &Config, system: &System) -> anyhow::Result<(RailSection, Option<usize>)> {
    let e = &cfg.excitation;
    let spacing = system.track().periodic().map(|p| p.spacing_m());
    if e.kind == ExcitationKind::Harmonic {
        let lambda = e.wavelength_m;
        let c = HarmonicCorrugation::new(e.amplitude_m, lambda)?;
        let waves = match spacing {
            None => SECTION_WAVES,
            Some(s) => {
                let len = wheelrail::time_domain::settings::common_period(lambda, s)?;
                ((len / lambda).round() as usize).max(1)
            }
        };
        let section =
            RailSection::from_excitation(&c, waves as f64 * lambda, waves * SAMPLES_PER_WAVE)?;
        return Ok((section, Some(waves)));
    }
    // the rail's own roughness: the contact filter acts in the runs
    let mut raw = e.clone();
    raw.contact_filter = Default::default();
    let model = raw.model(&cfg.contact)?;
    let (length, x0) = if e.kind == ExcitationKind::Spectrum {
        (e.length_m, e.lead_in_m)
    } else if let Some(p) = model.spatial_period() {
        (p, 0.0)
    } else if let Some(x) = model.extent() {
        (x, 0.0)
    } else {
        return Err(UsageError(format!(
            "wear-loop: excitation.kind = \"{}\" has neither a period nor an extent to make a rail section of",
            e.kind.as_str()
        ))
        .into());
    };
    if let Some(s) = spacing {
        let bays = (length / s).round();
        if bays < 1.0 || (length - bays * s).abs() > WHOLE_BAYS_TOL * length {
            return Err(UsageError(format!(
                "wear-loop on a discrete track: the section of {length} m (excitation.kind = \"{}\") is not a whole number of support spacings of {s} m; make it n x {s} m (e.g. excitation.length_m for a spectrum)",
                e.kind.as_str()
            ))
            .into());
        }
    }
    let shortest = model.shortest_wavelength();
    let mut n = (length / shortest * SAMPLES_PER_SHORTEST_WAVE as f64).ceil() as usize;
    n += n % 2;
    if n > MAX_SECTION_SAMPLES {
        return Err(UsageError(format!(
            "wear-loop: a section of {length} m at {SAMPLES_PER_SHORTEST_WAVE} samples per shortest wavelength of {shortest} m needs {n} samples, more than {MAX_SECTION_SAMPLES}: shorten the section or raise the shortest wavelength"
        ))
        .into());
    }
    let h = length / n as f64;
    let heights = (0..n).map(|j| model.roughness(x0 + j as f64 * h)).collect();
    Ok((RailSection::new(h, heights, shortest)?, None))
}

/// A band of initial mean square `ms` below [`EMPTY_BAND_RATIO`] of the
/// largest `largest` (or not a number).
fn empty_band(ms: f64, largest: f64) -> bool {
    ms.partial_cmp(&(EMPTY_BAND_RATIO * largest)) != Some(std::cmp::Ordering::Greater)
}

fn rms(y: &[f64]) -> f64 {
    (y.iter().map(|x| x * x).sum::<f64>() / y.len().max(1) as f64).sqrt()
}

/// The nominal band wavelength of a centre `fc` (1/m), mm, to 3 digits.
fn band_mm(fc: f64) -> f64 {
    let l = 1e3 / fc;
    let d = 10f64.powi(2 - l.log10().floor() as i32);
    (l * d).round() / d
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
    system
        .track()
        .check_velocity(v)
        .map_err(|e| e.with_parameter("--velocity"))?;
    let law = cfg.wear.law(&cfg.contact)?;
    let filter = cfg.excitation.filter(&cfg.contact)?;
    let filter_name = filter.name();
    let filter_fn: Option<Box<dyn Fn(f64) -> f64>> = if filter == ContactFilter::None {
        None
    } else {
        let f = filter.clone();
        Some(Box::new(move |k| f.amplitude(k)))
    };
    let config_json = serde_json::to_value(&cfg)?;
    let (fresh, harmonic_index) = initial_section(&cfg, &system)?;
    let resumed = out
        .as_deref()
        .and_then(load_state)
        .filter(|s| s.velocity_m_per_s == v && s.config == config_json);
    let is_resumed = resumed.is_some();
    let (mut section, mut done, initial, mut band_rows) = match resumed {
        Some(s) => {
            let initial = if s.initial_heights_m.len() == s.heights_m.len() {
                RailSection::new(s.spacing_m, s.initial_heights_m, s.shortest_wavelength_m)?
            } else {
                fresh.clone()
            };
            (
                RailSection::new(s.spacing_m, s.heights_m, s.shortest_wavelength_m)?,
                s.passes_done,
                initial,
                s.bands,
            )
        }
        None => (fresh.clone(), 0.0, fresh, Vec::new()),
    };
    let lambda = wheelrail::excitation::Excitation::shortest_wavelength(&section);
    let centres = initial.band_centres_per_m();
    if band_rows.is_empty() {
        band_rows.push(BandRow {
            passes: done,
            mean_squares_m2: section.band_mean_squares(&centres),
        });
    }
    let mut s = RunSettings::from_config(&cfg);
    s.velocity = v;
    // on a discrete track the smooth rail's wear is taken out sample by
    // sample: the loop needs the smooth-rail march of the same plan
    s.parametric_state = ParametricState::SmoothMarch;
    let solver = Solver::new(&system, s.resolve_for(&system, &section)?)?;
    let model = super::growth::with_filter(
        GrowthModel::new(&system, law)
            .with_discrete_transfer(super::growth::discrete_transfer(&cfg)),
        filter,
    );
    let amplitude = |sec: &RailSection| match harmonic_index {
        Some(m) => sec.harmonic(m).norm(),
        None => rms(sec.heights()),
    };
    let g_linear = match harmonic_index {
        Some(_) => model
            .velocity_row(v, &[lambda])?
            .first()
            .map(|p| p.growth_rate_per_passage)
            .unwrap_or(f64::NAN),
        None => f64::NAN,
    };
    let a0 = amplitude(&section);
    let done_before = done;
    let mut rows = vec![json!({"passes": done, "amplitude_m": a0})];
    let mut step = (total / STEPS as f64).max(1.0);
    let start = std::time::Instant::now();
    let mut runs = 0usize;
    let mut parametric_rms: Option<f64> = None;
    if let Some(dir) = &out {
        ensure_dir(dir)?;
        if !is_resumed {
            write_atomic(&dir.join("profiles.csv"), b"passes,x_m,height_m\n")?;
            append_profile(dir, &section, done)?;
        }
    }
    while done < total {
        if runs >= MAX_RUNS {
            return Err(UsageError(format!(
                "wear-loop stopped after {done} of {total} passes in {runs} steps of at most {step} passes (the bound: a step changes the profile by at most {} of its rms); run again with --out to resume, or take fewer passes",
                wheelrail::wear::section::MAX_STEP_CHANGE
            ))
            .into());
        }
        let n = step.min(total - done);
        let mut trial = section.clone();
        match wear_pass_filtered(&solver, &law, &mut trial, v, n, filter_fn.as_deref()) {
            Ok(outcome) => {
                runs += 1;
                section = trial;
                done += n;
                parametric_rms = outcome.parametric_wear_m.as_deref().map(|w| {
                    let m = w.iter().sum::<f64>() / w.len().max(1) as f64;
                    rms(&w.iter().map(|x| x - m).collect::<Vec<_>>())
                });
                rows.push(json!({"passes": done, "amplitude_m": amplitude(&section)}));
                band_rows.push(BandRow {
                    passes: done,
                    mean_squares_m2: section.band_mean_squares(&centres),
                });
                if let Some(dir) = &out {
                    let st = State {
                        velocity_m_per_s: v,
                        spacing_m: section.spacing_m(),
                        shortest_wavelength_m: lambda,
                        passes_done: done,
                        heights_m: section.heights().to_vec(),
                        config: config_json.clone(),
                        initial_heights_m: initial.heights().to_vec(),
                        bands: band_rows.clone(),
                    };
                    write_atomic(
                        &dir.join("wear_loop_state.json"),
                        serde_json::to_string(&st)?.as_bytes(),
                    )?;
                    append_profile(dir, &section, done)?;
                }
                let left = ((total - done) / step).ceil() as usize;
                if runs + left > MAX_RUNS {
                    return Err(UsageError(format!(
                        "wear-loop stopped after {done} of {total} passes: the bound on the change per step (at most {} of the rms roughness) allows {step} passes per step, so the rest needs {left} more steps, beyond the {MAX_RUNS} of one invocation; run again with --out to resume, or take fewer passes",
                        wheelrail::wear::section::MAX_STEP_CHANGE
                    ))
                    .into());
                }
            }
            Err(wheelrail::Error::Parameter(p)) if p.parameter() == PASSES_PER_STEP => {
                step *= 0.5;
                if step < 1.0 {
                    return Err(UsageError(format!(
                        "wear-loop stopped after {done} passes: a single passage exceeds the bound on the change per step ({p})"
                    ))
                    .into());
                }
            }
            Err(e) => return Err(e.into()),
        }
    }
    let a1 = amplitude(&section);
    // the amplitude's growth per passage over this run (the phase of the
    // harmonic drifts with Im of the wear response: the modulus is fitted)
    let fitted = if done > done_before && a0 > 0.0 {
        (a1 / a0).ln() / (done - done_before)
    } else {
        f64::NAN
    };
    // the growth per band over every saved step
    let passes_saved: Vec<f64> = band_rows.iter().map(|r| r.passes).collect();
    let first = &band_rows[0].mean_squares_m2;
    let largest = first.iter().copied().fold(0.0, f64::max);
    let mut bin_wavelengths = Vec::new();
    for &fc in &centres {
        for m in initial.band_harmonics(fc) {
            bin_wavelengths.push((m, initial.length_m() / m as f64));
        }
    }
    let ls: Vec<f64> = bin_wavelengths.iter().map(|b| b.1).collect();
    let rates = model.velocity_row(v, &ls)?;
    let rate_of = |m: usize| {
        bin_wavelengths
            .iter()
            .position(|b| b.0 == m)
            .map(|i| rates[i].growth_rate_per_passage)
            .unwrap_or(f64::NAN)
    };
    let linear = band_growth_linear(&initial, &centres, &rate_of, &passes_saved);
    let band_growth: Vec<serde_json::Value> = centres
        .iter()
        .enumerate()
        .map(|(b, &fc)| {
            let empty = empty_band(first[b], largest);
            let amps: Vec<f64> = band_rows
                .iter()
                .map(|r| r.mean_squares_m2[b].sqrt())
                .collect();
            let fit = if empty {
                None
            } else {
                log_growth_fit(&passes_saved, &amps)
            };
            json!({
                "band_wavelength_mm": band_mm(fc),
                "band_centre_wavelength_m": 1.0 / fc,
                "harmonics": initial.band_harmonics(fc).len(),
                "level_initial_db": level_db(first[b], ROUGHNESS_REF_M),
                "level_final_db": level_db(band_rows[band_rows.len() - 1].mean_squares_m2[b], ROUGHNESS_REF_M),
                "growth_rate_per_passage_fitted": fit,
                "growth_rate_per_passage_linear": if empty { None } else { linear[b] },
            })
        })
        .collect();
    let wall = start.elapsed().as_secs_f64();
    let doc = json!({
        "velocity_m_per_s": v,
        "wavelength_m": lambda,
        "passes": done,
        "simulated_steps": runs,
        "wall_s": wall,
        "wall_s_per_step": wall / runs.max(1) as f64,
        "amplitude_initial_m": a0,
        "amplitude_final_m": a1,
        "growth_rate_per_passage_fitted": fitted,
        "growth_rate_per_passage_linear": g_linear,
        "history": rows,
        "excitation_kind": cfg.excitation.kind.as_str(),
        "contact_filter": filter_name,
        "section": {
            "length_m": section.length_m(),
            "samples": section.heights().len(),
            "sample_spacing_m": section.spacing_m(),
            "shortest_wavelength_m": lambda,
        },
        "track": if system.track().periodic().is_some() { "discrete (the smooth-rail wear of the support passing taken out of the roughness change)" } else { "continuous" },
        "parametric_wear_rms_m_per_passage": parametric_rms,
        "band_growth": band_growth,
        "bands_passes": passes_saved,
    });
    if let Some(dir) = &out {
        ensure_dir(dir)?;
        let mut csv = String::from("x_m,height_m\n");
        for (j, h) in section.heights().iter().enumerate() {
            csv.push_str(&format!("{:e},{:e}\n", j as f64 * section.spacing_m(), h));
        }
        write_atomic(&dir.join("profile.csv"), csv.as_bytes())?;
        write_atomic(
            &dir.join("bands.csv"),
            bands_csv(&centres, &band_rows).as_bytes(),
        )?;
        write_atomic(
            &dir.join("band_growth.csv"),
            band_growth_csv(&band_growth).as_bytes(),
        )?;
        write_atomic(
            &dir.join("bands.svg"),
            spectrogram(&centres, &band_rows)?.as_bytes(),
        )?;
        write_atomic(
            &dir.join("wear_loop.json"),
            serde_json::to_string_pretty(&doc)?.as_bytes(),
        )?;
    }
    match harmonic_index {
        Some(_) => println!(
            "wear-loop: {done} passes at {v} m/s in {runs} steps ({:.3} s per step): the {} mm corrugation from {:.4e} m to {:.4e} m, growth {fitted:.4e} per passage (linear G {g_linear:.4e})",
            wall / runs.max(1) as f64,
            lambda * 1e3,
            a0,
            a1
        ),
        None => println!(
            "wear-loop: {done} passes at {v} m/s in {runs} steps ({:.3} s per step): a {} m section of {} ({} samples), rms roughness from {a0:.4e} m to {a1:.4e} m",
            wall / runs.max(1) as f64,
            section.length_m(),
            cfg.excitation.kind.as_str(),
            section.heights().len()
        ),
    }
    let best = band_growth
        .iter()
        .filter_map(|b| Some((b["growth_rate_per_passage_fitted"].as_f64()?, b)))
        .max_by(|a, b| a.0.total_cmp(&b.0));
    if let Some((g, b)) = best {
        println!(
            "fastest-growing band {} mm: fitted {g:.4e} per passage over {} saved steps (linear {})",
            b["band_wavelength_mm"],
            passes_saved.len(),
            b["growth_rate_per_passage_linear"]
                .as_f64()
                .map(|x| format!("{x:.4e}"))
                .unwrap_or_else(|| "-".into())
        );
    }
    if let Some(dir) = &out {
        println!(
            "wrote {}/profile.csv, profiles.csv, bands.csv, band_growth.csv, bands.svg, wear_loop.json",
            dir.display()
        );
    }
    Ok(())
}

/// Appends the profile after `passes` passages to `profiles.csv`.
fn append_profile(dir: &Path, section: &RailSection, passes: f64) -> anyhow::Result<()> {
    let mut f = std::fs::OpenOptions::new()
        .append(true)
        .create(true)
        .open(dir.join("profiles.csv"))?;
    let mut text = String::new();
    for (j, h) in section.heights().iter().enumerate() {
        text.push_str(&format!(
            "{passes:e},{:e},{h:e}\n",
            j as f64 * section.spacing_m()
        ));
    }
    f.write_all(text.as_bytes())?;
    Ok(())
}

/// `bands.csv`: one row per saved step, `passes` and the level of each band
/// (dB re 1 um), the columns named `band_<nominal wavelength>mm_db`.
fn bands_csv(centres: &[f64], rows: &[BandRow]) -> String {
    let mut s = String::from("passes");
    for &fc in centres {
        s.push_str(&format!(",band_{}mm_db", band_mm(fc)));
    }
    s.push('\n');
    for r in rows {
        s.push_str(&format!("{:e}", r.passes));
        for ms in &r.mean_squares_m2 {
            s.push_str(&format!(",{:.6}", level_db(*ms, ROUGHNESS_REF_M)));
        }
        s.push('\n');
    }
    s
}

/// `band_growth.csv`: one row per band.
fn band_growth_csv(bands: &[serde_json::Value]) -> String {
    let keys = [
        "band_wavelength_mm",
        "band_centre_wavelength_m",
        "harmonics",
        "level_initial_db",
        "level_final_db",
        "growth_rate_per_passage_fitted",
        "growth_rate_per_passage_linear",
    ];
    let mut s = keys.join(",");
    s.push('\n');
    for b in bands {
        let cells: Vec<String> = keys
            .iter()
            .map(|k| match &b[*k] {
                serde_json::Value::Null => String::new(),
                x => x.to_string(),
            })
            .collect();
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}

/// The spectrogram: passes x band (lg of the band wavelength), the band
/// level as colour (the heat map of `map` and `growth`).
fn spectrogram(centres: &[f64], rows: &[BandRow]) -> anyhow::Result<String> {
    let first = &rows[0].mean_squares_m2;
    let largest = first.iter().copied().fold(0.0, f64::max);
    // ys increasing: the shortest wavelength (highest centre) first
    let mut order: Vec<usize> = (0..centres.len()).collect();
    order.sort_by(|&a, &b| centres[b].total_cmp(&centres[a]));
    let ys: Vec<f64> = order.iter().map(|&b| (1e3 / centres[b]).log10()).collect();
    let xs: Vec<f64> = rows.iter().map(|r| r.passes).collect();
    let nx = xs.len();
    let mut values = vec![f64::NAN; nx * ys.len()];
    for (j, &b) in order.iter().enumerate() {
        for (i, r) in rows.iter().enumerate() {
            let l = level_db(r.mean_squares_m2[b], ROUGHNESS_REF_M);
            let empty = empty_band(first[b], largest);
            values[j * nx + i] = if l.is_finite() && !empty { l } else { f64::NAN };
        }
    }
    let h = HeatMap::new(
        "Roughness 1/3-octave band levels over the passes (wear loop, docs/model.md §13)",
        "passes",
        "band wavelength lg(lambda / 1 mm)",
        "roughness level [dB re 1 um]",
        xs,
        ys,
        values,
    );
    Ok(render_heat_map(&h)?)
}
