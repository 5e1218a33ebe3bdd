//! `wheelrail growth`: the linear corrugation growth rate per wheel passage
//! over a grid of velocities and wavelengths (docs/model.md §13), with the
//! heat map of `map` and its resonance lines.

use std::path::PathBuf;
use std::time::Instant;

use rayon::prelude::*;
use serde_json::json;

use wheelrail::config::Config;
use wheelrail::excitation::ContactFilter;
use wheelrail::frequency::contact_resonance_hz;
use wheelrail::output::{csv_table, ensure_dir, write_atomic};
use wheelrail::report::plot::{render_heat_map, HeatMap, Series, Style};
use wheelrail::system::System;
use wheelrail::track::discrete::table::TableOptions;
use wheelrail::wear::growth::DEFAULT_SIDEBAND_TOLERANCE;
use wheelrail::wear::{DiscreteTransfer, GrowthMap, GrowthModel, GrowthPoint};

use super::map::{map_grid, parse_velocity_range, parse_wavelength_range};

/// One row of `growth_traffic.csv`.
#[derive(Debug, Clone, Copy, serde::Serialize, serde::Deserialize)]
struct TrafficRow {
    /// Wavelength, m.
    wavelength_m: f64,
    /// Combined growth rate per passage of the traffic mix.
    growth_rate_per_passage: f64,
}

/// The contact resonance `f_res(V)` (Hz) at every velocity: on a continuous
/// track the peak of `|dQ/r|` (as `map` draws it); on a discrete track the
/// wavelength of the largest `|D_0 / r|` of the grid row (the fundamental
/// of the sideband model; `f = V / lambda`, to the grid's resolution).
fn resonances(system: &System, map: &GrowthMap) -> Vec<(f64, f64)> {
    let nl = map.wavelengths_m.len();
    if system.track().periodic().is_some() {
        return map
            .points
            .chunks(nl.max(1))
            .filter_map(|row| {
                row.iter()
                    .max_by(|a, b| {
                        a.force_per_roughness_n_per_m
                            .total_cmp(&b.force_per_roughness_n_per_m)
                    })
                    .map(|p| (p.velocity_m_per_s, p.f_hz))
            })
            .collect();
    }
    map.velocities_m_per_s
        .par_iter()
        .filter_map(|&v| contact_resonance_hz(system, v).ok().map(|f| (v, f)))
        .collect()
}

/// The growth model with the contact filter `H_c(k) = |H(k)|` of
/// `excitation.contact_filter` (none: the model as built, `H_c = 1`).
pub(super) fn with_filter(model: GrowthModel<'_>, filter: ContactFilter) -> GrowthModel<'_> {
    if filter == ContactFilter::None {
        model
    } else {
        model.with_contact_filter(Box::new(move |k| filter.amplitude(k)))
    }
}

/// The force transfer of `wear-loop` on a discrete track (and of `growth`,
/// with its sideband rule, [`growth_transfer`]): the
/// sidebands of docs/model.md §11.5 with `P = M`, `M` as the time domain
/// chooses it (`solver.track_harmonics`, else the smallest meeting
/// `solver.track_harmonics_tolerance`).
pub(super) fn discrete_transfer(cfg: &Config) -> DiscreteTransfer {
    DiscreteTransfer::Sidebands {
        harmonics: cfg.solver.track_harmonics.map(|m| m as usize),
        harmonics_tolerance: cfg.solver.track_harmonics_tolerance,
        sideband_tolerance: None,
    }
}

/// The force transfer of `growth` on a discrete track: as
/// [`discrete_transfer`], with per velocity the stated-accuracy number of
/// sidebands `P <= M` of [`DEFAULT_SIDEBAND_TOLERANCE`] (the last sideband
/// kept changes the row by at most 1e-4 of its largest `|G|`,
/// [`GrowthModel::velocity_row`]).
fn growth_transfer(cfg: &Config) -> DiscreteTransfer {
    match discrete_transfer(cfg) {
        DiscreteTransfer::Sidebands {
            harmonics,
            harmonics_tolerance,
            ..
        } => DiscreteTransfer::Sidebands {
            harmonics,
            harmonics_tolerance,
            sideband_tolerance: Some(DEFAULT_SIDEBAND_TOLERANCE),
        },
        other => other,
    }
}

/// Columns of `growth.csv` only a discrete track has.
const DISCRETE_ONLY: &[&str] = &["growth_rate_bay_averaged"];

/// `wheelrail growth`.
pub fn growth_command(
    cfg: Config,
    velocity: &str,
    wavelength: &str,
    out: Option<PathBuf>,
    as_json: bool,
) -> anyhow::Result<()> {
    let v = parse_velocity_range(velocity)?;
    let l = parse_wavelength_range(wavelength)?;
    let grid = map_grid(v, l)?;
    let law = cfg.wear.law(&cfg.contact)?;
    let system = System::from_config(&cfg)?;
    for &vi in &grid.velocities_m_per_s {
        system
            .track()
            .check_velocity(vi)
            .map_err(|e| e.with_parameter("--velocity"))?;
    }
    let filter = cfg.excitation.filter(&cfg.contact)?;
    let filter_name = filter.name();
    // the sideband rows from one checked table of the harmonics per
    // velocity (a discrete track; continuous: no effect)
    let model = with_filter(
        GrowthModel::new(&system, law)
            .with_discrete_transfer(growth_transfer(&cfg))
            .with_harmonics_table(Some(TableOptions::default())),
        filter,
    );
    let start = Instant::now();
    let map = model.map(&grid.velocities_m_per_s, &grid.wavelengths_m)?;
    let map_time = start.elapsed().as_secs_f64();
    let fastest = map.fastest_growing();
    let resonance = resonances(&system, &map);
    let f_pp = system
        .track()
        .periodic()
        .map(|p| p.pinned_pinned_frequency_hz());
    let traffic = cfg.wear.traffic_groups();
    let traffic_rates = if traffic.is_empty() {
        None
    } else {
        Some(model.traffic_rates(&traffic, &grid.wavelengths_m)?)
    };
    let wall = start.elapsed().as_secs_f64();
    let law = model.law();
    let patch = law.patch();
    let (largest, _) =
        map.points
            .iter()
            .fold((None::<&GrowthPoint>, f64::NEG_INFINITY), |(b, g), p| {
                if p.growth_rate_per_passage > g {
                    (Some(p), p.growth_rate_per_passage)
                } else {
                    (b, g)
                }
            });
    let traffic_json = traffic_rates.as_ref().map(|rates| {
        let best = rates
            .iter()
            .zip(&grid.wavelengths_m)
            .filter(|(g, _)| **g > 0.0)
            .max_by(|a, b| a.0.total_cmp(b.0))
            .map(|(_, l)| *l);
        json!({
            "groups": traffic,
            "rows": rates.iter().zip(&grid.wavelengths_m).map(|(g, l)| json!({"wavelength_m": l, "growth_rate_per_passage": g})).collect::<Vec<_>>(),
            "fastest_growing_wavelength_m": best,
        })
    });
    let mut doc = json!({
        "version": env!("CARGO_PKG_VERSION"),
        "inputs": {
            "velocity": {"from_m_per_s": v[0], "to_m_per_s": v[1], "step_m_per_s": v[2]},
            "wavelength": {"from_m": l[0], "to_m": l[1], "step_m": l[2]},
            "config": cfg,
        },
        "wear_law": {
            "static_depth_m_per_passage": law.static_depth(),
            "depth_slope_m_per_n": model.depth_slope(),
            "patch_semi_axis_along_m": patch.along_m(),
            "patch_semi_axis_across_m": patch.across_m(),
            "saturation_creepage": law.saturation_creepage(patch.static_load_n()),
            "creep_force_n": law.creep_force(patch.static_load_n()),
            "contact_filter": filter_name,
        },
        "track": if f_pp.is_some() { "discrete (rate with the sidebands about the parametric state and the wear law along the bay; bay-averaged rate without sidebands and the range along the bay in growth.csv)" } else { "continuous" },
        "grid": {
            "velocities_m_per_s": &grid.velocities_m_per_s,
            "wavelengths_m": &grid.wavelengths_m,
            "points": grid.len(),
        },
        "fastest_growing_wavelength_m": fastest,
        "largest_growth": largest.map(|p| json!({
            "velocity_m_per_s": p.velocity_m_per_s,
            "wavelength_m": p.wavelength_m,
            "growth_rate_per_passage": p.growth_rate_per_passage,
        })),
        "contact_resonance": resonance.iter().map(|(v, f)| json!({"velocity_m_per_s": v, "contact_resonance_hz": f})).collect::<Vec<_>>(),
        "pinned_pinned_hz": f_pp,
        "traffic": traffic_json,
        "timings": {
            "map_s": map_time,
            "wall_s": wall,
            "points_per_s": grid.len() as f64 / map_time.max(1e-9),
            "threads": rayon::current_num_threads(),
        },
    });
    if let Some(dir) = &out {
        ensure_dir(dir)?;
        write_atomic(
            &dir.join("growth.csv"),
            csv_table::<GrowthPoint, _, _>(
                &map.points,
                if f_pp.is_some() { &[] } else { DISCRETE_ONLY },
            )?
            .as_bytes(),
        )?;
        if let Some(rates) = &traffic_rates {
            let rows: Vec<TrafficRow> = rates
                .iter()
                .zip(&grid.wavelengths_m)
                .map(|(g, l)| TrafficRow {
                    wavelength_m: *l,
                    growth_rate_per_passage: *g,
                })
                .collect();
            write_atomic(
                &dir.join("growth_traffic.csv"),
                csv_table::<TrafficRow, _, _>(&rows, &[])?.as_bytes(),
            )?;
        }
        let svg = growth_heat_map(&map, &resonance, f_pp, &fastest)?;
        write_atomic(&dir.join("growth.svg"), svg.as_bytes())?;
        write_atomic(
            &dir.join("summary.json"),
            serde_json::to_string_pretty(&doc)?.as_bytes(),
        )?;
    }
    if as_json {
        if let Some(m) = doc.as_object_mut() {
            let rows: Vec<serde_json::Value> = map
                .points
                .iter()
                .map(|p| {
                    let mut row = json!({
                        "velocity_m_per_s": p.velocity_m_per_s,
                        "wavelength_m": p.wavelength_m,
                        "growth_rate_per_passage": p.growth_rate_per_passage,
                        "f_hz": p.f_hz,
                        "force_phase_deg": p.force_phase_deg,
                        "growth_rate_bay_min": p.growth_rate_bay_min,
                        "growth_rate_bay_max": p.growth_rate_bay_max,
                    });
                    if f_pp.is_some() {
                        row["growth_rate_bay_averaged"] = p.growth_rate_bay_averaged.into();
                    }
                    row
                })
                .collect();
            m.insert("rows".into(), rows.into());
        }
        println!("{}", serde_json::to_string_pretty(&doc)?);
    } else {
        println!(
            "growth: {} velocities x {} wavelengths = {} points in {:.3} s on {} threads ({})",
            grid.velocities_m_per_s.len(),
            grid.wavelengths_m.len(),
            grid.len(),
            map_time,
            rayon::current_num_threads(),
            if f_pp.is_some() {
                "discrete track, with sidebands"
            } else {
                "continuous track"
            }
        );
        println!(
            "wear: {:.4e} m per passage at Q0, c_F = {:.4e} m/N, patch a = {:.3} mm, b = {:.3} mm",
            law.static_depth(),
            model.depth_slope(),
            patch.along_m() * 1e3,
            patch.across_m() * 1e3
        );
        if let Some(p) = largest.filter(|p| p.growth_rate_per_passage > 0.0) {
            println!(
                "largest growth rate {:.4e} per passage at V = {} m/s, lambda = {} mm ({:.1} Hz)",
                p.growth_rate_per_passage,
                p.velocity_m_per_s,
                (p.wavelength_m * 1e12).round() / 1e9,
                p.f_hz
            );
        } else {
            println!("no wavelength grows at any velocity of the grid");
        }
        if let Some(f) = f_pp {
            println!("pinned-pinned frequency {f:.1} Hz");
        }
        if let Some(t) = &doc["traffic"]["fastest_growing_wavelength_m"].as_f64() {
            println!(
                "traffic mix: fastest growing wavelength {} mm",
                (t * 1e12).round() / 1e9
            );
        }
        if let Some(dir) = &out {
            println!(
                "wrote {}/growth.csv, growth.svg, summary.json{}",
                dir.display(),
                if traffic_rates.is_some() {
                    ", growth_traffic.csv"
                } else {
                    ""
                }
            );
        }
    }
    Ok(())
}

/// The heat map of the growth rate over (V, lambda) with the resonance
/// lines `V = f lambda` (contact resonance, pinned-pinned frequency) and
/// the fastest-growing wavelength at each velocity.
fn growth_heat_map(
    map: &GrowthMap,
    resonance: &[(f64, f64)],
    f_pp: Option<f64>,
    fastest: &[Option<f64>],
) -> anyhow::Result<String> {
    let (nv, nl) = (map.velocities_m_per_s.len(), map.wavelengths_m.len());
    // HeatMap wants values[j * nv + i] (wavelength-major)
    let mut values = vec![f64::NAN; nv * nl];
    for (i, row) in map.points.chunks(nl.max(1)).enumerate() {
        for (j, p) in row.iter().enumerate() {
            values[j * nv + i] = p.growth_rate_per_passage * 1e6;
        }
    }
    let ls: Vec<f64> = map.wavelengths_m.iter().map(|l| l * 1e3).collect();
    let line: Vec<(f64, f64)> = resonance.iter().map(|&(v, f)| (v, 1e3 * v / f)).collect();
    let mut h = HeatMap::new(
        "Corrugation growth rate per wheel passage (linear, docs/model.md §13)",
        "velocity V [m/s]",
        "wavelength lambda [mm]",
        "growth rate [1e-6 per passage]",
        map.velocities_m_per_s.clone(),
        ls,
        values,
    )
    .with(Series::new(
        "contact resonance V = f_res lambda",
        line,
        Style::Dashed,
        1,
    ));
    if let Some(f) = f_pp {
        let pp: Vec<(f64, f64)> = map
            .velocities_m_per_s
            .iter()
            .map(|&v| (v, 1e3 * v / f))
            .collect();
        h = h.with(Series::new(
            &format!("pinned-pinned V = {f:.0} Hz x lambda"),
            pp,
            Style::Dashed,
            3,
        ));
    }
    let best: Vec<(f64, f64)> = map
        .velocities_m_per_s
        .iter()
        .zip(fastest)
        .filter_map(|(&v, l)| l.map(|l| (v, l * 1e3)))
        .collect();
    if !best.is_empty() {
        h = h.with(Series::new(
            "fastest-growing wavelength",
            best,
            Style::Points,
            0,
        ));
    }
    Ok(render_heat_map(&h)?)
}
