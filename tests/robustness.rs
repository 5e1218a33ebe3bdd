//! Robustness: every numeric parameter refuses 0, negative, NaN, +-inf and
//! absurd magnitudes with its typed error; the cross-parameter rules; the
//! TOML loader survives >= 100 000 generated malformed files with a one-line
//! error; the march never produces NaN or inf.

mod common;

use std::collections::BTreeSet;

use proptest::prelude::*;

use wheelrail::config::{parameters, Config};
use wheelrail::system::System;
use wheelrail::time_domain::{run, RunSettings};
use wheelrail::{Error, ParameterError};

/// SplitMix64: a small deterministic generator.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn pick<'a>(&mut self, xs: &[&'a str]) -> &'a str {
        xs[self.below(xs.len())]
    }
}

/// Numeric leaves of a TOML table, as `section.key` (bodies as
/// `wheelset.bodies.key`).
fn numeric_leaves(t: &toml::Table, prefix: &str, out: &mut BTreeSet<String>) {
    for (k, v) in t {
        let path = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            toml::Value::Float(_) | toml::Value::Integer(_) => {
                out.insert(path);
            }
            toml::Value::Table(inner) => numeric_leaves(inner, &path, out),
            toml::Value::Array(a) => {
                for item in a {
                    if let Some(inner) = item.as_table() {
                        numeric_leaves(inner, &path, out);
                    }
                }
            }
            _ => {}
        }
    }
}

/// Every numeric key a configuration can hold: the defaults, plus the
/// optional keys set (the solver's automatic values, the contact radii).
fn all_numeric_keys() -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let mut cfg = Config::default();
    cfg.solver.time_step_s = Some(1e-6);
    cfg.solver.duration_s = Some(1.0);
    cfg.solver.track_harmonics = Some(8.0);
    cfg.wear.traffic = vec![wheelrail::config::TrafficParams {
        velocity_m_per_s: 50.0,
        weight: 1.0,
    }];
    numeric_leaves(
        &toml::from_str(&toml::to_string(&cfg).unwrap()).unwrap(),
        "",
        &mut out,
    );
    cfg.contact.hertz_constant_n_per_m1_5 = None;
    cfg.contact.wheel_radius_m = Some(0.46);
    cfg.contact.rail_crown_radius_m = Some(0.3);
    cfg.contact.young_modulus_pa = Some(2.1e11);
    cfg.contact.poisson_ratio = Some(0.3);
    // the discrete track's optional support keys
    cfg.track.support_mass_kg = Some(150.0);
    cfg.track.support_foundation_stiffness_n_per_m = Some(1e8);
    cfg.track.support_foundation_damping_n_s_per_m = Some(8e4);
    // the excitation's optional keys and one harmonic of a sum
    cfg.excitation.contact_semi_axis_m = Some(6e-3);
    cfg.excitation.wheel_radius_m = Some(0.46);
    cfg.excitation.flat_depth_m = Some(1e-3);
    cfg.excitation.flat_length_m = Some(0.08);
    cfg.excitation.dip_angle_rad = Some(0.01);
    cfg.excitation.dip_depth_m = Some(2.5e-3);
    cfg.excitation.harmonics = vec![wheelrail::config::HarmonicParams {
        amplitude_m: 1e-6,
        wavelength_m: 0.08,
        phase_rad: 0.0,
    }];
    numeric_leaves(
        &toml::from_str(&toml::to_string(&cfg).unwrap()).unwrap(),
        "",
        &mut out,
    );
    out
}

#[test]
fn the_parameter_table_covers_every_numeric_key() {
    let keys = all_numeric_keys();
    let specs: BTreeSet<String> = parameters().iter().map(|s| s.path.to_string()).collect();
    assert_eq!(
        keys, specs,
        "a numeric key without a spec (or a spec without a key)"
    );
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Want {
    NotPositive,
    NotFinite,
    OutOfRange,
}

#[test]
fn every_parameter_refuses_every_bad_value_with_its_typed_error() {
    let bad: [(f64, Want); 7] = [
        (0.0, Want::NotPositive),
        (-1.0, Want::NotPositive),
        (f64::NAN, Want::NotFinite),
        (f64::INFINITY, Want::NotFinite),
        (f64::NEG_INFINITY, Want::NotFinite),
        (1e30, Want::OutOfRange),
        (1e-30, Want::OutOfRange),
    ];
    let mut tried = 0;
    for spec in parameters() {
        let bodies: Vec<Option<usize>> = if spec.path.starts_with("wheelset.bodies.") {
            (0..6).map(Some).collect()
        } else {
            vec![None]
        };
        for body in bodies {
            for (value, want) in bad {
                // a key whose range reaches below 0 (a level offset, a dip
                // height) accepts every finite value of its range
                if spec.min < 0.0 && value.is_finite() && value >= spec.min && value <= spec.max {
                    let text = common::config_text_with(spec.path, body, value);
                    Config::from_toml_str(&text, "case.toml")
                        .unwrap_or_else(|e| panic!("{} = {value} refused: {e}", spec.path));
                    tried += 1;
                    continue;
                }
                // a key whose range starts at 0 (zero means "absent": no
                // rail damping, no slab bending stiffness) accepts 0 and tiny
                // values and calls a negative one out of range
                // below a negative lower bound a finite value is out of range
                let want = if spec.min < 0.0 && value.is_finite() {
                    Want::OutOfRange
                } else {
                    want
                };
                let want = match (spec.min == 0.0, value) {
                    (true, v) if v == 0.0 || v == 1e-30 => {
                        let text = common::config_text_with(spec.path, body, value);
                        Config::from_toml_str(&text, "case.toml")
                            .unwrap_or_else(|e| panic!("{} = {value} refused: {e}", spec.path));
                        tried += 1;
                        continue;
                    }
                    (true, v) if v < 0.0 && v.is_finite() => Want::OutOfRange,
                    _ => want,
                };
                let text = common::config_text_with(spec.path, body, value);
                let err = Config::from_toml_str(&text, "case.toml")
                    .expect_err(&format!("{} = {value} accepted", spec.path));
                let named = match body {
                    Some(i) => spec.path.replace("bodies.", &format!("bodies[{i}].")),
                    // the one harmonic of a sum (traffic group) the test writes
                    None => spec
                        .path
                        .replace("harmonics.", "harmonics[0].")
                        .replace("traffic.", "traffic[0]."),
                };
                let msg = err.to_string();
                let got = match &err {
                    Error::Parameter(ParameterError::NotPositive {
                        parameter, unit, ..
                    }) => {
                        assert_eq!(parameter, &named);
                        assert_eq!(*unit, spec.unit);
                        Want::NotPositive
                    }
                    Error::Parameter(ParameterError::NotFinite {
                        parameter, unit, ..
                    }) => {
                        assert_eq!(parameter, &named);
                        assert_eq!(*unit, spec.unit);
                        Want::NotFinite
                    }
                    Error::Parameter(ParameterError::OutOfRange {
                        parameter,
                        unit,
                        min,
                        max,
                        ..
                    }) => {
                        assert_eq!(parameter, &named);
                        assert_eq!(*unit, spec.unit);
                        assert_eq!((*min, *max), (spec.min, spec.max));
                        Want::OutOfRange
                    }
                    other => panic!("{} = {value}: unexpected error {other:?}", spec.path),
                };
                assert_eq!(got, want, "{} = {value}: {msg}", spec.path);
                assert!(msg.starts_with(&named) && !msg.contains('\n'), "{msg}");
                if !spec.unit.is_empty() {
                    assert!(msg.contains(spec.unit), "{msg}");
                }
                tried += 1;
            }
        }
    }
    eprintln!(
        "{} parameters, {tried} bad values tried",
        parameters().len()
    );
    assert!(tried >= 7 * parameters().len());
}

fn err_of(text: &str) -> String {
    Config::from_toml_str(text, "case.toml")
        .unwrap_err()
        .to_string()
}

#[test]
fn cross_parameter_rules() {
    // a body outside the axle
    let t = common::config_text_with("wheelset.bodies.position_m", Some(5), 2.5);
    assert!(err_of(&t).contains("outside the axle"), "{}", err_of(&t));
    // asymmetric layout
    let t = common::config_text_with("wheelset.bodies.position_m", Some(2), 0.74);
    assert!(err_of(&t).contains("asymmetric"));
    let t = common::config_text_with("wheelset.bodies.mass_kg", Some(3), 88.0);
    assert!(err_of(&t).contains("asymmetric"));
    // wheels at the contact positions
    let t = common::config_text_with("wheelset.contact_spacing_m", None, 1.435);
    assert!(err_of(&t).contains("wheels must sit at the contact positions"));
    // two ways of giving the Hertz constant
    let e = err_of("[contact]\nhertz_constant_n_per_m1_5 = 9e10\nwheel_radius_m = 0.46\nrail_crown_radius_m = 0.3\n");
    assert!(e.contains("either"), "{e}");
    let e = err_of("[contact]\nwheel_radius_m = 0.46\n");
    assert!(e.contains("rail_crown_radius_m"), "{e}");
    // sweep bounds
    let e = err_of("[study]\nvelocity_min_m_per_s = 100.0\nvelocity_max_m_per_s = 10.0\n");
    assert!(e.contains("below its start"), "{e}");
    // only one wheel
    let e = err_of("[[wheelset.bodies]]\nrole = \"wheel\"\nposition_m = 1.11\nmass_kg = 10.0\ninertia_kg_m2 = 1.0\n");
    assert!(e.contains("exactly two"), "{e}");
    // the velocity below the track critical speed, with the critical speed in the message
    let cfg = Config::default();
    let sys = System::from_config(&cfg).unwrap();
    let mut s = RunSettings::from_config(&cfg);
    s.velocity = 500.0;
    // the physics names the quantity; the configuration layer maps it to its key
    let e = run(&sys, &s).unwrap_err();
    assert!(e.to_string().starts_with("velocity V = 500 m/s"), "{e}");
    let e = wheelrail::config::keyed(e).to_string();
    assert!(
        e.contains("455.87") && e.starts_with("excitation.velocity_m_per_s = 500 m/s"),
        "{e}"
    );
    // time step and duration
    let mut s = RunSettings::from_config(&cfg);
    s.time_step = Some(5e-5);
    assert!(run(&sys, &s)
        .unwrap_err()
        .to_string()
        .contains("too coarse"));
    let mut s = RunSettings::from_config(&cfg);
    s.duration = Some(0.002);
    assert!(run(&sys, &s).unwrap_err().to_string().contains("too short"));
}

/// Fragments that break TOML in different ways.
const SNIPPETS: &[&str] = &[
    "=",
    "[",
    "]",
    "[[",
    "]]",
    "\"",
    "'",
    "#",
    "\n",
    "{",
    "}",
    ",",
    ".",
    "-",
    "+",
    "e",
    "1e999",
    "-1e999",
    "nan",
    "inf",
    "-inf",
    "1e308",
    "1e-320",
    "0x1F",
    "1_000",
    "true",
    "\"abc\"",
    "[1, 2]",
    "{ a = 1 }",
    "1979-05-27",
    "\u{0}",
    "é",
    "\u{FEFF}",
    "[track]",
    "[[wheelset.bodies]]",
    "[contact]",
    "rail_mass_kg_per_m = 60.0",
    "rail_mass_kg_per_m = 61.0",
    "role = \"wheel\"",
    "role = \"hub\"",
    "engine = \"slow\"",
    "unknown_key = 1.0",
    "[nonsense]",
    "99999999999999999999",
    "position_m = 1.11",
    "mass_kg = \"heavy\"",
    "static_load_n = -70000.0",
];

fn mutate(base: &str, rng: &mut Rng) -> String {
    let mut s = base.to_string();
    for _ in 0..(1 + rng.below(3)) {
        let len = s.len();
        let mut at = rng.below(len + 1);
        while !s.is_char_boundary(at) {
            at -= 1;
        }
        match rng.below(7) {
            0 => s.truncate(at),
            1 => s.insert_str(at, rng.pick(SNIPPETS)),
            2 => {
                // replace the value of a random line
                let lines: Vec<&str> = s.lines().collect();
                let i = rng.below(lines.len());
                let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
                if let Some((k, _)) = lines.get(i).and_then(|l| l.split_once('=')) {
                    out[i] = format!("{k}= {}", rng.pick(SNIPPETS));
                }
                s = out.join("\n");
            }
            3 => {
                // duplicate a line
                let lines: Vec<&str> = s.lines().collect();
                let i = rng.below(lines.len());
                let mut out: Vec<&str> = lines.clone();
                if let Some(l) = lines.get(i) {
                    out.insert(i, l);
                }
                s = out.join("\n");
            }
            4 => {
                // delete a line
                let mut lines: Vec<&str> = s.lines().collect();
                if !lines.is_empty() {
                    lines.remove(rng.below(lines.len()));
                }
                s = lines.join("\n");
            }
            5 => {
                // a random ASCII byte
                let c = (32 + rng.below(95)) as u8 as char;
                s.insert(at, c);
            }
            _ => {
                // a small partial file
                let mut t = String::new();
                for _ in 0..(1 + rng.below(4)) {
                    t.push_str(rng.pick(SNIPPETS));
                    t.push(if rng.below(2) == 0 { ' ' } else { '\n' });
                }
                s = t;
            }
        }
    }
    s
}

#[test]
fn the_loader_survives_malformed_files() {
    let base = wheelrail::config::default_toml();
    let mut rng = Rng(20261213);
    let n = 100_000;
    let (mut ok, mut with_position) = (0usize, 0usize);
    let start = std::time::Instant::now();
    for i in 0..n {
        let text = if i % 10 == 0 {
            // partial files of the kind users write
            let mut t = String::from("[track]\n");
            t.push_str(&mutate("pad_stiffness_n_per_m2 = 1.2e8\n", &mut rng));
            t
        } else {
            mutate(&base, &mut rng)
        };
        match Config::from_toml_str(&text, "f.toml") {
            Ok(cfg) => {
                cfg.validate()
                    .expect("an accepted file is a valid configuration");
                ok += 1;
            }
            Err(e) => {
                let m = e.to_string();
                assert!(
                    !m.is_empty() && !m.contains('\n'),
                    "multi-line error for input {i}: {m:?}"
                );
                if m.starts_with("f.toml:")
                    && m.split(':')
                        .nth(1)
                        .is_some_and(|l| l.parse::<usize>().is_ok())
                {
                    with_position += 1;
                }
            }
        }
    }
    eprintln!(
        "{n} generated files in {:.1} s: {ok} accepted, {} refused ({with_position} with a line:column)",
        start.elapsed().as_secs_f64(),
        n - ok
    );
    assert!(ok > 0 && ok < n, "the generator must produce both kinds");
}

#[test]
fn non_utf8_and_binary_files_are_refused_with_their_position() {
    let dir = std::env::temp_dir().join(format!("wheelrail-bytes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut rng = Rng(7);
    let base = wheelrail::config::default_toml().into_bytes();
    for i in 0..2000 {
        let mut bytes = base.clone();
        let at = rng.below(bytes.len());
        bytes.insert(at, 0x80 + rng.below(0x7f) as u8);
        if i % 3 == 0 {
            bytes.truncate(rng.below(bytes.len()));
        }
        let p = dir.join("bad.toml");
        std::fs::write(&p, &bytes).unwrap();
        if let Err(e) = Config::from_file(&p) {
            let m = e.to_string();
            assert!(!m.contains('\n'), "{m}");
        }
    }
    // a lone invalid byte on line 3
    let p = dir.join("latin1.toml");
    std::fs::write(
        &p,
        b"[track]\n# comment\nrail_mass_kg_per_m = 60.0 # \xe9\n",
    )
    .unwrap();
    let m = Config::from_file(&p).unwrap_err().to_string();
    assert!(m.contains("latin1.toml:3:") && m.contains("UTF-8"), "{m}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_march_never_produces_nan_or_inf() {
    let cfg = Config::default();
    let sys = System::from_config(&cfg).unwrap();
    // the wheel leaves the rail for most of each cycle (1 mm at 84 m/s); high-speed
    // re-contact near the critical speed; a short wavelength at high speed
    for (v, a, l) in [
        (84.0, 1e-3, 0.08),
        (84.0, 200e-6, 0.08),
        (400.0, 30e-6, 1.0),
        (440.0, 30e-6, 2.0),
        (100.0, 50e-6, 0.03),
    ] {
        let mut s = RunSettings::from_config(&cfg);
        s.velocity = v;
        s.amplitude = a;
        s.wavelength = l;
        match run(&sys, &s) {
            Ok(r) => {
                assert!(
                    r.history
                        .q
                        .iter()
                        .chain(&r.history.z_wheel)
                        .chain(&r.history.z_rail)
                        .all(|x| x.is_finite()),
                    "V = {v}"
                );
                // the keys of the periodic track are null on a continuous one
                let mut sv = serde_json::to_value(&r.summary).unwrap();
                for k in [
                    "q_parametric_max_n",
                    "q_parametric_min_n",
                    "support_passing_frequency_hz",
                    "track_harmonics",
                    "track_harmonics_truncation",
                    "fd_lower_sideband_force_n",
                    "fd_upper_sideband_force_n",
                ] {
                    assert!(sv[k].is_null(), "{k}");
                    sv.as_object_mut().unwrap().remove(k);
                }
                let js = sv.to_string();
                assert!(
                    !js.contains("null"),
                    "non-finite summary value at V = {v}: {js}"
                );
                eprintln!(
                    "V = {v}, a = {a}, lambda = {l}: Q {:.0}..{:.0} N, off the rail {:.1} %, Newton <= {} iterations",
                    r.summary.q_min_n,
                    r.summary.q_max_n,
                    100.0 * r.summary.loss_of_contact_fraction,
                    r.summary.max_newton_iterations
                );
                if a >= 1e-3 {
                    assert!(
                        r.summary.loss_of_contact_fraction > 0.5,
                        "the 1 mm case must fly most of the cycle"
                    );
                }
            }
            // each of these cases runs to a steady state (measured); an error
            // here would be a regression, not an acceptable outcome
            Err(e) => panic!("V = {v}, a = {a}, lambda = {l}: {e}"),
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, failure_persistence: None, ..ProptestConfig::default() })]

    /// Random bad values of random keys (negative of any magnitude, below
    /// the range, above it, non-finite), through the TOML loader: the typed
    /// error names the key.
    #[test]
    fn random_bad_values_give_their_typed_error(idx in 0..parameters().len(), class in 0u8..4, e in -300.0f64..300.0, u in 1e-9f64..0.999) {
        let spec = &parameters()[idx];
        let value = match class {
            0 => -(10f64.powf(e)),
            // below the range (a range from 0: any negative value)
            1 if spec.min == 0.0 => -u,
            1 => spec.min * (1.0 - u),
            2 => spec.max * (1.0 + u) * 10f64.powf(e.abs() / 10.0),
            _ => [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][(u * 3.0) as usize % 3],
        };
        // a key whose range reaches below 0 accepts the values of its range
        prop_assume!(!(spec.min < 0.0 && value >= spec.min && value <= spec.max));
        let body = spec.path.starts_with("wheelset.bodies.").then_some(((u * 6.0) as usize).min(5));
        let text = common::config_text_with(spec.path, body, value);
        let err = Config::from_toml_str(&text, "p.toml").unwrap_err();
        let ok = match err {
            Error::Parameter(ParameterError::NotFinite { .. }) => !value.is_finite(),
            Error::Parameter(ParameterError::NotPositive { .. }) => value <= 0.0 && spec.min > 0.0,
            Error::Parameter(ParameterError::OutOfRange { .. }) => (value > 0.0 || spec.min <= 0.0) && (value < spec.min || value > spec.max),
            _ => false,
        };
        prop_assert!(ok, "{} = {value:e}", spec.path);
    }
}
