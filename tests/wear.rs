//! Corrugation growth as a user meets it (docs/model.md §13): the keys of
//! `wheelrail growth --json` and its files, the limits of the wear law
//! through the command, a traffic mix, bad input, and the cost of the map.

mod common;

use std::path::PathBuf;
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wheelrail"))
        .args(args)
        .output()
        .expect("run wheelrail")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("wheelrail-wear-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).expect("JSON on stdout")
}

fn config(name: &str, text: &str) -> PathBuf {
    let d = tmp(name);
    std::fs::create_dir_all(&d).unwrap();
    let p = d.join("wear.toml");
    std::fs::write(&p, text).unwrap();
    p
}

/// The map of 91 speeds x 181 wavelengths on the continuous track takes
/// about 0.13 s on 2 cores (measured); the bound leaves room for a loaded
/// machine and a debug-free but cold run.
const MAP_SECONDS: f64 = 5.0;

#[test]
fn growth_json_keys_and_files() {
    let out = tmp("files");
    let o = run(&[
        "growth",
        "--velocity",
        "10:100:1",
        "--wavelength",
        "0.02:0.2:0.001",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    let d = json(&o);
    let rows = d["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 91 * 181);
    for key in [
        "velocity_m_per_s",
        "wavelength_m",
        "growth_rate_per_passage",
    ] {
        assert!(rows[0][key].is_f64(), "{key}");
    }
    let fastest = d["fastest_growing_wavelength_m"].as_array().unwrap();
    assert_eq!(fastest.len(), 91);
    // in the order of the velocities: the fastest-growing wavelength at
    // 40..100 m/s is the 570 Hz of the validation case (constant frequency)
    let v40 = fastest[30].as_f64().unwrap();
    let v100 = fastest[90].as_f64().unwrap();
    assert!(
        (40.0 / v40 / (100.0 / v100) - 1.0).abs() < 0.03,
        "{v40} {v100}"
    );
    assert!(d["timings"]["map_s"].as_f64().unwrap() < MAP_SECONDS);
    for f in ["growth.csv", "growth.svg", "summary.json"] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let csv = std::fs::read_to_string(out.join("growth.csv")).unwrap();
    assert!(csv.starts_with("velocity_m_per_s,wavelength_m,f_hz,growth_rate_per_passage"));
    assert_eq!(csv.lines().count(), 1 + 91 * 181);
}

#[test]
fn no_creepage_nothing_grows() {
    let cfg = config("nocreep", "[wear]\ncreepage = 0.0\n");
    let d = json(&run(&[
        "growth",
        "--config",
        cfg.to_str().unwrap(),
        "--velocity",
        "20:80:30",
        "--wavelength",
        "0.02:0.2:0.01",
        "--json",
    ]));
    assert!(d["fastest_growing_wavelength_m"]
        .as_array()
        .unwrap()
        .iter()
        .all(|x| x.is_null()));
    assert!(d["rows"]
        .as_array()
        .unwrap()
        .iter()
        .all(|r| r["growth_rate_per_passage"].as_f64() == Some(0.0)));
}

#[test]
fn a_traffic_mix_is_the_weighted_rate() {
    let cfg = config(
        "traffic",
        "[[wear.traffic]]\nvelocity_m_per_s = 40.0\nweight = 3.0\n\
         [[wear.traffic]]\nvelocity_m_per_s = 80.0\nweight = 1.0\n",
    );
    let d = json(&run(&[
        "growth",
        "--config",
        cfg.to_str().unwrap(),
        "--velocity",
        "40:80:40",
        "--wavelength",
        "0.05:0.1:0.01",
        "--json",
    ]));
    let rows = d["rows"].as_array().unwrap();
    let mix = d["traffic"]["rows"].as_array().unwrap();
    assert_eq!(mix.len(), 6);
    for (j, m) in mix.iter().enumerate() {
        let g = |i: usize| rows[i * 6 + j]["growth_rate_per_passage"].as_f64().unwrap();
        let expect = (3.0 * g(0) + g(1)) / 4.0;
        let got = m["growth_rate_per_passage"].as_f64().unwrap();
        // the same numbers summed in another order
        assert!(
            (got - expect).abs() <= 1e-12 * expect.abs(),
            "{got} {expect}"
        );
    }
}

#[test]
fn bad_input_is_refused() {
    for (args, needle) in [
        (
            vec![
                "growth",
                "--velocity",
                "10:500:10",
                "--wavelength",
                "0.02:0.1:0.01",
            ],
            "--velocity",
        ),
        (
            vec![
                "growth",
                "--velocity",
                "10:50:10",
                "--wavelength",
                "0.02:0.1",
            ],
            "--wavelength",
        ),
    ] {
        let o = run(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(o.stdout.is_empty());
        assert!(err.contains(needle), "{err}");
    }
    let cfg = config("bad", "[wear]\nwear_coefficient_m3_per_j = 1e-3\n");
    let o = run(&[
        "growth",
        "--config",
        cfg.to_str().unwrap(),
        "--velocity",
        "10:50:10",
        "--wavelength",
        "0.02:0.1:0.01",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("wear.wear_coefficient_m3_per_j"));
}

/// One step of the wear loop against the linear rate: the time
/// discretisation of the force (128 steps per cycle), the linear
/// interpolation of the section profile ((k h)^2 / 12 = 4e-4 at 88 samples
/// per wavelength) and of the force onto the samples (3e-4).
const LOOP_TOL: f64 = 3e-3;

#[test]
fn one_loop_step_grows_like_the_linear_rate() {
    use wheelrail::config::Config;
    use wheelrail::excitation::HarmonicCorrugation;
    use wheelrail::system::System;
    use wheelrail::time_domain::{RunSettings, Solver};
    use wheelrail::wear::{wear_pass, GrowthModel, RailSection};

    let cfg = Config::default();
    let system = System::from_config(&cfg).unwrap();
    let law = cfg.wear.law(&cfg.contact).unwrap();
    let (v, lambda, a, waves) = (50.0, 0.088, 1e-7, 4usize);
    let corrugation = HarmonicCorrugation::new(a, lambda).unwrap();
    let mut section =
        RailSection::from_excitation(&corrugation, waves as f64 * lambda, waves * 88).unwrap();
    let mut s = RunSettings::from_config(&cfg);
    s.velocity = v;
    let solver = Solver::new(&system, s.resolve_for(&system, &section).unwrap()).unwrap();
    let before = section.harmonic(waves);
    let passes = 1000.0;
    // too many passes per step: refused, the profile unchanged
    let e = wear_pass(&solver, &law, &mut section, v, 1e7).unwrap_err();
    assert!(e.to_string().contains("passes per step"), "{e}");
    assert_eq!(section.harmonic(waves), before);
    let out = wear_pass(&solver, &law, &mut section, v, passes).unwrap();
    assert!(out.lowered_m > 0.0);
    let g_loop = ((section.harmonic(waves) / before).re - 1.0) / passes;
    let g = GrowthModel::new(&system, law)
        .velocity_row(v, &[lambda])
        .unwrap()[0]
        .growth_rate_per_passage;
    assert!(g > 0.0);
    assert!(
        (g_loop / g - 1.0).abs() < LOOP_TOL,
        "loop {g_loop:e}, linear {g:e}"
    );
}

/// The filter enters the rate once (docs/model.md §13, `G ~ H_w H_c`):
/// the ratio of the filtered to the unfiltered rate is `|H_c|` to the
/// rounding of the products.
const FILTER_TOL: f64 = 1e-12;
/// `2 J_1(ka)/(ka) = 1 - (ka)^2 / 8 + ...`: at 1 m and a = 6 mm the filter
/// is 1 within 2e-4.
const LONG_WAVE_TOL: f64 = 2e-4;

#[test]
fn the_contact_filter_scales_the_rate() {
    use wheelrail::excitation::contact_filter::hertz_1d_transfer;
    let a = 0.006;
    let cfg = config(
        "filter",
        &format!("[excitation]\ncontact_filter = \"hertz_1d\"\ncontact_semi_axis_m = {a}\n"),
    );
    let args = |c: Option<&str>| {
        let mut v = vec![
            "growth",
            "--velocity",
            "50:60:10",
            "--wavelength",
            "0.03:1.0:0.97",
            "--json",
        ];
        if let Some(c) = c {
            v.extend(["--config", c]);
        }
        json(&run(&v))
    };
    let plain = args(None);
    let filtered = args(Some(cfg.to_str().unwrap()));
    assert_eq!(plain["wear_law"]["contact_filter"], "none");
    assert_eq!(filtered["wear_law"]["contact_filter"], "hertz_1d");
    let (p, f) = (
        plain["rows"].as_array().unwrap(),
        filtered["rows"].as_array().unwrap(),
    );
    assert_eq!(p.len(), 4);
    for (rp, rf) in p.iter().zip(f) {
        let l = rp["wavelength_m"].as_f64().unwrap();
        let ka = 2.0 * std::f64::consts::PI / l * a;
        let h = hertz_1d_transfer(ka).abs();
        let ratio = rf["growth_rate_per_passage"].as_f64().unwrap()
            / rp["growth_rate_per_passage"].as_f64().unwrap();
        assert!((ratio - h).abs() < FILTER_TOL, "{l}: {ratio} vs {h}");
        if l > 0.5 {
            assert!((ratio - 1.0).abs() < LONG_WAVE_TOL, "{l}: {ratio}");
        } else {
            // a short wavelength is filtered noticeably (ka = 1.26: 0.81)
            assert!(ratio < 0.85, "{l}: {ratio}");
        }
    }
}

/// Issue 14: the loop's growth per band within 5 % of the largest rate.
const BAND_TOL: f64 = 0.05;

#[test]
fn wear_loop_on_a_spectrum_writes_its_bands_and_resumes() {
    let out = tmp("loop-spectrum");
    let cfg = config(
        "loop-spectrum-cfg",
        "[excitation]\nkind = \"spectrum\"\nlevel_offset_db = -20.0\nlength_m = 0.3\nmin_wavelength_m = 0.04\nmax_wavelength_m = 0.2\n",
    );
    let args = |passes: &str| {
        run(&[
            "wear-loop",
            "--config",
            cfg.to_str().unwrap(),
            "--passes",
            passes,
            "--velocity",
            "50",
            "--out",
            out.to_str().unwrap(),
        ])
    };
    let o = args("20000");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "profile.csv",
        "profiles.csv",
        "bands.csv",
        "band_growth.csv",
        "bands.svg",
        "wear_loop.json",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let bands = std::fs::read_to_string(out.join("bands.csv")).unwrap();
    assert!(bands.starts_with("passes,band_"), "{bands}");
    assert_eq!(bands.lines().count(), 1 + 21);
    let d: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("wear_loop.json")).unwrap())
            .unwrap();
    assert_eq!(d["excitation_kind"], "spectrum");
    assert_eq!(d["section"]["length_m"].as_f64(), Some(0.3));
    let bg = d["band_growth"].as_array().unwrap();
    let best = bg
        .iter()
        .filter_map(|b| Some((b["growth_rate_per_passage_linear"].as_f64()?, b)))
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .unwrap();
    assert!(best.0 > 0.0, "nothing grows: {bg:?}");
    let fit = best.1["growth_rate_per_passage_fitted"].as_f64().unwrap();
    assert!(
        (fit - best.0).abs() < BAND_TOL * best.0,
        "band {}: loop {fit:e}, linear {:e}",
        best.1["band_wavelength_mm"],
        best.0
    );
    let csv = std::fs::read_to_string(out.join("band_growth.csv")).unwrap();
    assert!(csv.starts_with("band_wavelength_mm,"));
    // resumed: 20000 done, 10 more steps of 2000
    let o = args("40000");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let bands = std::fs::read_to_string(out.join("bands.csv")).unwrap();
    assert_eq!(bands.lines().count(), 1 + 31);
    let profiles = std::fs::read_to_string(out.join("profiles.csv")).unwrap();
    assert_eq!(
        profiles.lines().count(),
        1 + 31 * d["section"]["samples"].as_u64().unwrap() as usize
    );
}

#[test]
fn a_loop_beyond_its_bound_stops_with_one_line() {
    // 1e12 passes: at most 0.1 of the rms per step allows ~1e5 passes per
    // step, far more steps than one invocation runs
    let o = run(&["wear-loop", "--passes", "1e12", "--velocity", "50"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(
        err.contains("stopped") && err.contains("bound on the change per step"),
        "{err}"
    );
}

#[test]
fn a_loop_on_the_discrete_track_needs_whole_bays() {
    let cfg = config(
        "loop-bays",
        "[track]\nsupport = \"discrete\"\nsupport_spacing_m = 0.65\n[excitation]\nkind = \"spectrum\"\nlength_m = 0.5\nmin_wavelength_m = 0.04\nmax_wavelength_m = 0.2\n",
    );
    let o = run(&[
        "wear-loop",
        "--config",
        cfg.to_str().unwrap(),
        "--passes",
        "100",
        "--velocity",
        "50",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("whole number of support spacings"), "{err}");
}

/// The registry's wear-loop cases (labelled `wear-loop`): the quick ones
/// (about 10 s), all behind `--ignored`.
fn wear_loop_cases(quick: bool) {
    common::registry_cases_pass("wear-loop", quick);
}

#[test]
fn quick_wear_loop_cases_pass() {
    wear_loop_cases(true);
}

#[test]
#[ignore]
fn all_wear_loop_cases_pass() {
    wear_loop_cases(false);
}

/// The registry's cases of the growth rate with sidebands (labelled
/// `growth-sidebands`: its limits, the loop against it on slab-discrete),
/// quick ones; all behind `--ignored`.
#[test]
fn quick_sideband_growth_cases_pass() {
    common::registry_cases_pass("growth-sidebands", true);
}

#[test]
#[ignore]
fn all_sideband_growth_cases_pass() {
    common::registry_cases_pass("growth-sidebands", false);
}

/// The growth map's sideband rows from the checked table of the harmonics
/// against the exact harmonics, relative to the largest `|G|` of the row:
/// the table interpolates `alpha_p` to 1e-7 of `max_p |alpha_p|`, and the
/// exact grid carries the quadrature's own error (up to ~1e-6 of
/// `|alpha_0|`, partition-dependent, so the two differ by about that); the
/// rate is a smooth function of the harmonics (a few times the input
/// error at the largest rate), hence 1e-5.
const TABLE_ROW_TOL: f64 = 1e-5;

#[test]
fn table_rows_match_the_exact_rows_on_the_discrete_presets() {
    use wheelrail::config::Config;
    use wheelrail::system::System;
    use wheelrail::track::discrete::table::TableOptions;
    use wheelrail::wear::{DiscreteTransfer, GrowthModel};
    // slab-discrete: M = 2, 5 x 181 frequencies (the table); ballasted-discrete:
    // M = 12, above wheelrail::wear::growth::TABLE_MAX_SIDEBANDS (the exact
    // harmonics, the wear law's interpolant in the force)
    for (preset, v, n) in [
        ("slab-discrete", 30.0, 181),
        ("ballasted-discrete", 70.0, 13),
    ] {
        let step = 0.18 / (n - 1) as f64;
        let ls: Vec<f64> = (0..n).map(|i| 0.02 + step * i as f64).collect();
        let cfg = Config::preset(preset).unwrap();
        let system = System::from_config(&cfg).unwrap();
        let law = cfg.wear.law(&cfg.contact).unwrap();
        let exact =
            GrowthModel::new(&system, law).with_discrete_transfer(DiscreteTransfer::sidebands());
        let tabled = GrowthModel::new(&system, law)
            .with_discrete_transfer(DiscreteTransfer::sidebands())
            .with_harmonics_table(Some(TableOptions::default()));
        let t0 = std::time::Instant::now();
        let a = exact.velocity_row(v, &ls).unwrap();
        let t1 = std::time::Instant::now();
        let b = tabled.velocity_row(v, &ls).unwrap();
        let t2 = std::time::Instant::now();
        let scale = a
            .iter()
            .map(|p| p.growth_rate_per_passage.abs())
            .fold(0.0, f64::max);
        let scale_ba = a
            .iter()
            .map(|p| p.growth_rate_bay_averaged.abs())
            .fold(0.0, f64::max);
        let mut worst = 0.0f64;
        let mut worst_ba = 0.0f64;
        for (x, y) in a.iter().zip(&b) {
            assert_eq!(x.wavelength_m, y.wavelength_m);
            // the exact sideband model gives NaN at some wavelengths of
            // ballasted-discrete (e.g. 70 m/s, 150 mm; not of the table):
            // the table must give NaN at the same points
            assert_eq!(
                x.growth_rate_per_passage.is_nan(),
                y.growth_rate_per_passage.is_nan(),
                "{preset} {}",
                x.wavelength_m
            );
            if x.growth_rate_per_passage.is_nan() {
                continue;
            }
            worst =
                worst.max((x.growth_rate_per_passage - y.growth_rate_per_passage).abs() / scale);
            worst_ba = worst_ba
                .max((x.growth_rate_bay_averaged - y.growth_rate_bay_averaged).abs() / scale_ba);
            assert!(
                (x.force_per_roughness_n_per_m / y.force_per_roughness_n_per_m - 1.0).abs()
                    < TABLE_ROW_TOL,
                "{preset} {}: |D_0| {} vs {}",
                x.wavelength_m,
                x.force_per_roughness_n_per_m,
                y.force_per_roughness_n_per_m
            );
        }
        eprintln!(
            "{preset} {v} m/s: rate {worst:e}, bay-averaged {worst_ba:e} of the largest; exact {:.2} s, table {:.2} s",
            (t1 - t0).as_secs_f64(),
            (t2 - t1).as_secs_f64()
        );
        assert!(worst < TABLE_ROW_TOL, "{preset}: rate {worst:e}");
        assert!(
            worst_ba < TABLE_ROW_TOL,
            "{preset}: bay-averaged {worst_ba:e}"
        );
        // the same fastest-growing wavelength
        let best = |r: &[wheelrail::wear::GrowthPoint]| {
            r.iter()
                .max_by(|p, q| {
                    p.growth_rate_per_passage
                        .total_cmp(&q.growth_rate_per_passage)
                })
                .map(|p| p.wavelength_m)
        };
        assert_eq!(best(&a), best(&b), "{preset}");
    }
}

/// The rows of the sideband rule (`wheelrail growth`) against `P = M` on
/// the discrete presets, two speeds each: the rule's own claim, within
/// `DEFAULT_SIDEBAND_TOLERANCE` of the row's largest `|G|` (the
/// left-out sidebands change `G` by less than the last one kept), both with
/// the exact harmonics (the table is checked above). slab-discrete has
/// `M = 2` by its accuracy: with `M = 5` given the rule has room to choose.
#[test]
fn sideband_rule_rows_match_p_equal_m_on_ballasted_discrete() {
    sideband_rule_rows(&[
        ("ballasted-discrete", None, 25.0),
        ("ballasted-discrete", None, 70.0),
    ]);
}

#[test]
fn sideband_rule_rows_match_p_equal_m_on_slab_discrete() {
    sideband_rule_rows(&[
        ("slab-discrete", Some(5), 30.0),
        ("slab-discrete", Some(5), 90.0),
    ]);
}

/// The check of [`sideband_rule_rows_match_p_equal_m_on_ballasted_discrete`]
/// for `(preset, M given, V)`.
fn sideband_rule_rows(cases: &[(&str, Option<usize>, f64)]) {
    use wheelrail::config::Config;
    use wheelrail::system::System;
    use wheelrail::wear::growth::DEFAULT_SIDEBAND_TOLERANCE;
    use wheelrail::wear::{DiscreteTransfer, GrowthModel};
    let ls: Vec<f64> = (0..31).map(|i| 0.02 + 0.006 * i as f64).collect();
    for &(preset, m, v) in cases {
        let cfg = Config::preset(preset).unwrap();
        let system = System::from_config(&cfg).unwrap();
        let law = cfg.wear.law(&cfg.contact).unwrap();
        let pt = system.track().periodic().unwrap();
        let transfer = |tol| DiscreteTransfer::Sidebands {
            harmonics: m,
            harmonics_tolerance: cfg.solver.track_harmonics_tolerance,
            sideband_tolerance: tol,
        };
        let full = GrowthModel::new(&system, law).with_discrete_transfer(transfer(None));
        let rule = GrowthModel::new(&system, law)
            .with_discrete_transfer(transfer(Some(DEFAULT_SIDEBAND_TOLERANCE)));
        let a = full.velocity_row(v, &ls).unwrap();
        let b = rule.velocity_row(v, &ls).unwrap();
        let (mm, _) = wheelrail::time_domain::settings::resolve_harmonics(
            pt,
            v,
            m,
            cfg.solver.track_harmonics_tolerance,
        )
        .unwrap();
        let chosen = rule
            .rows_within(pt, v, &ls, mm, DEFAULT_SIDEBAND_TOLERANCE)
            .unwrap();
        // the rule left sidebands out (else the comparison is void) and
        // met its own check
        assert!(
            chosen.sidebands < mm,
            "{preset} {v}: P = {}",
            chosen.sidebands
        );
        assert!(chosen.change.unwrap() <= DEFAULT_SIDEBAND_TOLERANCE);
        let g = |r: &[wheelrail::wear::GrowthPoint]| -> Vec<f64> {
            r.iter().map(|p| p.growth_rate_per_passage).collect()
        };
        let (ga, gb) = (g(&a), g(&b));
        let scale = ga
            .iter()
            .filter(|x| x.is_finite())
            .fold(0.0f64, |s, x| s.max(x.abs()));
        let mut worst = 0.0f64;
        for (x, y) in ga.iter().zip(&gb) {
            assert_eq!(x.is_finite(), y.is_finite(), "{preset} {v}");
            if x.is_finite() {
                worst = worst.max((x - y).abs() / scale);
            }
        }
        eprintln!(
            "{preset} {v} m/s: P = {} of M = {mm}, change {:e}, against P = M {worst:e}",
            chosen.sidebands,
            chosen.change.unwrap()
        );
        assert!(
            worst <= DEFAULT_SIDEBAND_TOLERANCE,
            "{preset} {v}: {worst:e}"
        );
        // the bay-averaged column does not depend on P
        for (x, y) in a.iter().zip(&b) {
            assert_eq!(x.growth_rate_bay_averaged, y.growth_rate_bay_averaged);
        }
        let best = |r: &[f64]| {
            (0..r.len())
                .filter(|&i| r[i] > 0.0)
                .max_by(|&i, &j| r[i].total_cmp(&r[j]))
        };
        assert_eq!(best(&ga), best(&gb), "{preset} {v}");
    }
}

#[test]
fn a_bad_sideband_tolerance_is_a_typed_error() {
    use wheelrail::config::Config;
    use wheelrail::system::System;
    use wheelrail::wear::growth::SIDEBAND_TOLERANCE;
    use wheelrail::wear::GrowthModel;
    let cfg = Config::preset("slab-discrete").unwrap();
    let system = System::from_config(&cfg).unwrap();
    let law = cfg.wear.law(&cfg.contact).unwrap();
    let pt = system.track().periodic().unwrap();
    let model = GrowthModel::new(&system, law);
    for tol in [0.0, -1e-4, 1.0, f64::NAN] {
        let e = model.rows_within(pt, 30.0, &[0.05], 2, tol).unwrap_err();
        assert!(e.to_string().contains(SIDEBAND_TOLERANCE), "{tol}: {e}");
    }
}
