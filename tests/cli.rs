//! The command line as a user meets it: the JSON keys scripts rely on,
//! bad input (exit status 2, one line on stderr, nothing on stdout, no file
//! created or changed), atomic outputs, determinism across thread counts, a
//! resumed sweep.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_wheelrail"))
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("run wheelrail")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("wheelrail-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).expect("JSON on stdout")
}

/// Asserts the behaviour on bad input.
fn refused(args: &[&str], needle: &str) {
    let o = run(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(
        o.stdout.is_empty(),
        "{args:?}: stdout {:?}",
        String::from_utf8_lossy(&o.stdout)
    );
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: {err} (wanted {needle:?})");
}

#[test]
fn params_prints_a_file_that_loads_back() {
    let o = run(&["params"]);
    assert!(o.status.success());
    let d = tmp("params");
    std::fs::create_dir_all(&d).unwrap();
    let f = d.join("p.toml");
    std::fs::write(&f, &o.stdout).unwrap();
    let cfg = wheelrail::config::Config::from_file(&f).unwrap();
    assert_eq!(cfg, wheelrail::config::Config::default());
    // and the binary reads it
    let m = json(&run(&["modes", "--config", f.to_str().unwrap(), "--json"]));
    assert!(m["frequencies_hz"].is_array());
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn model_commands_print_their_keys() {
    let m = json(&run(&["modes", "--json"]));
    let f: Vec<f64> = m["frequencies_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(f[0], 0.0);
    assert!(
        f.windows(2).all(|w| w[1] > w[0]) && f.len() >= 8 && *f.last().unwrap() <= 5000.0,
        "{f:?}"
    );
    assert_eq!(m["fe_frequencies_hz"].as_array().unwrap().len(), f.len());

    let r = json(&run(&[
        "receptance",
        "--velocity",
        "84",
        "--freq",
        "100,1050",
        "--json",
    ]));
    let p = &r["points"][1];
    assert_eq!(p["f_hz"].as_f64(), Some(1050.0));
    let c =
        |k: &str| num_complex::Complex64::new(p[k][0].as_f64().unwrap(), p[k][1].as_f64().unwrap());
    let k_h_inv = p["contact"].as_f64().unwrap();
    let expect = 1.0 / (c("wheel") + c("rail") + k_h_inv);
    assert!((c("force_per_roughness") - expect).norm() < 1e-12 * expect.norm());
    assert!(c("rail").im < 0.0);
    // the stationary receptance is allowed
    assert!(run(&["receptance", "--velocity", "0", "--freq", "100"])
        .status
        .success());

    let v = json(&run(&["critical-speed", "--json"]));
    assert!((v["critical_speed_m_per_s"].as_f64().unwrap() - 455.87).abs() < 0.01);
}

#[test]
fn track_reports_its_properties_and_writes_its_plots() {
    let t = json(&run(&["track", "--json"]));
    let c = json(&run(&["critical-speed", "--json"]));
    assert_eq!(t["critical_speed_m_per_s"], c["critical_speed_m_per_s"]);
    assert_eq!(t["cut_on_frequencies_hz"], c["cut_on_frequencies_hz"]);
    assert!(t["pinned_pinned_frequency_hz"].is_null());
    let f = t["decay_rate"]["f_hz"].as_array().unwrap();
    let d = t["decay_rate"]["db_per_m"].as_array().unwrap();
    // the 21 bands 50 .. 5000 Hz, every decay rate positive
    assert_eq!((f.len(), d.len()), (21, 21));
    assert!(d.iter().all(|x| x.as_f64().unwrap() > 0.0));
    // the stationary point receptance equals `receptance --velocity 0`
    let curve = &t["receptance"]["curves"][0]["values"][0];
    let f0 = t["receptance"]["f_hz"][0].as_f64().unwrap();
    let r = json(&run(&[
        "receptance",
        "--velocity",
        "0",
        "--freq",
        &f0.to_string(),
        "--json",
    ]));
    assert_eq!(curve, &r["points"][0]["rail"]);
    let dir = tmp("track_out");
    assert!(run(&["track", "--out", dir.to_str().unwrap()])
        .status
        .success());
    for f in ["track.json", "track_receptance.svg", "track_decay_rate.svg"] {
        assert!(dir.join(f).is_file(), "{f}");
    }
}

#[test]
fn presets_print_load_back_and_give_their_track() {
    for name in ["slab", "slab-discrete", "ballasted", "ballasted-discrete"] {
        let text = run(&["params", "--preset", name]);
        assert!(text.status.success(), "{name}");
        let dir = tmp(&format!("preset_{name}"));
        let f = write(&dir, "p.toml", &text.stdout);
        let t = json(&run(&["track", "--config", &f, "--json"]));
        let pp = &t["pinned_pinned_frequency_hz"];
        assert_eq!(pp.is_null(), !name.ends_with("-discrete"), "{name}");
        let curves = t["receptance"]["curves"].as_array().unwrap().len();
        // discrete: mid-span, above a support, the continuous equivalent
        assert_eq!(
            curves,
            if name.ends_with("-discrete") { 3 } else { 1 },
            "{name}"
        );
    }
    refused(&["params", "--preset", "slap"], "presets: slab");
}

#[test]
fn receptance_positions_and_harmonics() {
    let dir = tmp("receptance_discrete");
    let f = write(
        &dir,
        "d.toml",
        &run(&["params", "--preset", "ballasted-discrete"]).stdout,
    );
    let at = |x: &str, xf: &str| {
        let r = json(&run(&[
            "receptance",
            "--config",
            &f,
            "--velocity",
            "0",
            "--freq",
            "1000",
            "--position-m",
            x,
            "--load-position-m",
            xf,
            "--json",
        ]));
        let p = &r["points"][0]["rail"];
        num_complex::Complex64::new(p[0].as_f64().unwrap(), p[1].as_f64().unwrap())
    };
    // reciprocity alpha(x, x_F) = alpha(x_F, x) through the CLI (the physics
    // tests check it to round-off; here the flags reach the model)
    let (a, b) = (at("0.1", "0.25"), at("0.25", "0.1"));
    assert!((a - b).norm() <= 1e-9 * a.norm(), "{a} {b}");
    // periodicity in x: one bay further is the same point
    let (c, d) = (at("0.1", "0.1"), at("0.7", "0.7"));
    assert!((c - d).norm() <= 1e-9 * c.norm(), "{c} {d}");
    // harmonics: 2M+1 pairs; a continuous track has the p = 0 term alone,
    // equal to the rail receptance
    let r = json(&run(&[
        "receptance",
        "--velocity",
        "84",
        "--freq",
        "100",
        "--harmonics",
        "2",
        "--json",
    ]));
    let h = r["points"][0]["rail_harmonics"].as_array().unwrap();
    assert_eq!(h.len(), 5);
    assert_eq!(h[2], r["points"][0]["rail"]);
    assert!(h
        .iter()
        .enumerate()
        .all(|(j, z)| j == 2 || z == &serde_json::json!([0.0, 0.0])));
    let r = json(&run(&[
        "receptance",
        "--config",
        &f,
        "--velocity",
        "30",
        "--freq",
        "500",
        "--harmonics",
        "1",
        "--json",
    ]));
    let p = &r["points"][0];
    assert_eq!(p["rail_harmonics"].as_array().unwrap().len(), 3);
    assert_eq!(p["rail_harmonics"][1], p["rail"]);
    assert!(p["force_per_roughness"].is_null());
    refused(
        &[
            "receptance",
            "--config",
            &f,
            "--velocity",
            "30",
            "--freq",
            "500",
            "--position-m",
            "0.1",
        ],
        "apply to V = 0",
    );
    refused(
        &[
            "receptance",
            "--velocity",
            "0",
            "--freq",
            "500",
            "--harmonics",
            "-1",
        ],
        "--harmonics",
    );
    refused(
        &[
            "run",
            "--config",
            &f,
            "--velocity",
            "60",
            "--time-step",
            "2e-4",
        ],
        "highest kept support-passing harmonic",
    );
}

/// A run on a discretely supported track: the parametric force band and
/// the track harmonics are reported (null on the continuous track).
#[test]
fn run_on_a_discrete_track_reports_the_parametric_force() {
    let dir = tmp("run_discrete");
    let f = write(
        &dir,
        "d.toml",
        &run(&["params", "--preset", "slab-discrete"]).stdout,
    );
    let r = json(&run(&[
        "run",
        "--config",
        &f,
        "--velocity",
        "60",
        "--amplitude",
        "1e-7",
        "--json",
    ]));
    let q0 = r["q0_n"].as_f64().unwrap();
    let (hi, lo) = (
        r["q_parametric_max_n"].as_f64().unwrap(),
        r["q_parametric_min_n"].as_f64().unwrap(),
    );
    assert!(hi > q0 && lo < q0, "{hi} {lo}");
    assert!(r["track_harmonics"].as_u64().unwrap() >= 1);
    assert!((r["support_passing_frequency_hz"].as_f64().unwrap() - 60.0 / 0.65).abs() < 1e-9);
    // the first sidebands are a small fraction of the fundamental at 0.1 um
    let d0 = r["fd_force_amplitude_n"].as_f64().unwrap();
    for k in ["fd_lower_sideband_force_n", "fd_upper_sideband_force_n"] {
        let d = r[k].as_f64().unwrap();
        assert!(d > 0.0 && d < d0, "{k}: {d} vs {d0}");
    }
    let c = json(&run(&["run", "--json"]));
    for k in [
        "q_parametric_max_n",
        "q_parametric_min_n",
        "support_passing_frequency_hz",
        "track_harmonics",
        "fd_lower_sideband_force_n",
        "fd_upper_sideband_force_n",
    ] {
        assert!(c[k].is_null(), "{k}");
    }
}

#[test]
fn run_json_and_out_files() {
    let d = tmp("run");
    let o = run(&[
        "run",
        "--velocity",
        "60",
        "--amplitude",
        "10e-6",
        "--duration",
        "1",
        "--json",
        "--out",
        d.to_str().unwrap(),
    ]);
    let s = json(&o);
    for k in [
        "velocity_m_per_s",
        "q0_n",
        "q_max_n",
        "q_min_n",
        "asymmetry",
        "dynamic_force_amplitude_n",
        "loss_of_contact_fraction",
        "time_step_s",
        "steps",
        "wall_time_s",
        "setup_time_s",
        "march_time_s",
        "max_newton_iterations",
        "fd_gap_relative",
    ] {
        assert!(s.get(k).is_some_and(|v| !v.is_null()), "missing {k}");
    }
    let csv = std::fs::read_to_string(d.join("time_history.csv")).unwrap();
    assert!(csv.starts_with("t_s,x_m,roughness_m,z_wheel_m,z_rail_m,q_n\n"));
    assert_eq!(csv.lines().count() as u64, s["steps"].as_u64().unwrap() + 1);
    let sum: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("summary.json")).unwrap()).unwrap();
    assert_eq!(sum["summary"]["q_max_n"], s["q_max_n"]);
    // no temporary files left
    assert!(std::fs::read_dir(&d).unwrap().all(|e| !e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .contains(".tmp")));
    std::fs::remove_dir_all(&d).unwrap();
}

fn write(dir: &Path, name: &str, text: &[u8]) -> String {
    std::fs::create_dir_all(dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn bad_input_is_refused_with_one_line_and_status_2() {
    let d = tmp("bad");
    refused(
        &["receptance", "--velocity", "500", "--freq", "100"],
        "critical speed 455.87",
    );
    refused(&["receptance", "--velocity", "84", "--freq", "0"], "--freq");
    refused(
        &["receptance", "--velocity", "84", "--freq", "abc"],
        "--freq",
    );
    refused(
        &["receptance", "--velocity", "nan", "--freq", "100"],
        "--velocity",
    );
    refused(
        &["run", "--amplitude", "-1"],
        "--amplitude = -1 m must be > 0",
    );
    refused(&["run", "--amplitude", "nan"], "--amplitude");
    refused(&["run", "--wavelength", "1e30"], "--wavelength");
    refused(&["run", "--time-step", "1e-4"], "--time-step");
    refused(&["run", "--duration", "0.005"], "--duration");
    refused(&["run", "--velocity", "460"], "critical speed");
    refused(&["run", "--engine", "slow"], "--engine");
    refused(&["run", "--bogus"], "--bogus");
    refused(
        &["sweep", "--from", "10", "--to", "500", "--step", "10"],
        "critical speed",
    );
    refused(
        &["sweep", "--from", "10", "--to", "5", "--step", "1"],
        "below its start",
    );
    // the map's grid: every refusal names its flag, and nothing is written
    let map_out = d.join("map");
    let out = map_out.to_str().unwrap();
    for (v, l, needle) in [
        (
            "10:100",
            "0.02:0.2:0.01",
            "--velocity = \"10:100\" is not FROM:TO:STEP",
        ),
        ("10:100:1:2", "0.02:0.2:0.01", "--velocity"),
        (
            "a:100:1",
            "0.02:0.2:0.01",
            "--velocity FROM = \"a\" is not a number",
        ),
        (
            "100:10:1",
            "0.02:0.2:0.01",
            "--velocity: the grid ends at 10 m/s, below its start 100 m/s",
        ),
        (
            "10:100:0",
            "0.02:0.2:0.01",
            "--velocity STEP = 0 m/s must be > 0",
        ),
        ("10:100:-1", "0.02:0.2:0.01", "--velocity STEP"),
        ("10:500:10", "0.02:0.2:0.01", "critical speed"),
        ("0:100:1", "0.02:0.2:0.01", "--velocity FROM"),
        (
            "10:100:1",
            "0.2:0.02:0.01",
            "--wavelength: the grid ends at 0.02 m",
        ),
        (
            "10:100:1",
            "0.02:0.2:0",
            "--wavelength STEP = 0 m must be > 0",
        ),
        ("10:100:1", "0.02:0.2:nan", "--wavelength STEP"),
        (
            "10:100:1",
            "0.02:20:0.01",
            "--wavelength TO = 20 m is outside",
        ),
        ("10:100:1", "0.02:0.2:1e-9", "--wavelength STEP"),
        ("10:100:0.01", "0.02:0.2:0.0001", "points, more than 100000"),
        ("10:100:1", "0.02:0.2", "--wavelength"),
    ] {
        refused(
            &["map", "--velocity", v, "--wavelength", l, "--out", out],
            needle,
        );
        assert!(!map_out.exists(), "{v} {l}");
    }
    refused(
        &[
            "map",
            "--velocity",
            "80:90:10",
            "--wavelength",
            "0.08:0.08:1",
            "--amplitude",
            "-1",
        ],
        "--amplitude",
    );
    refused(
        &["modes", "--config", "/nonexistent/c.toml"],
        "/nonexistent/c.toml",
    );
    let typo = write(&d, "typo.toml", b"[track]\npad_stifness_n_per_m2 = 1e8\n");
    refused(
        &["modes", "--config", &typo],
        "did you mean `pad_stiffness_n_per_m2`",
    );
    let nan = write(&d, "nan.toml", b"[contact]\nstatic_load_n = nan\n");
    refused(
        &["critical-speed", "--config", &nan],
        "contact.static_load_n = NaN N is not a finite number",
    );
    let trunc = write(&d, "trunc.toml", b"[track]\nrail_mass_kg_per_m = ");
    refused(&["modes", "--config", &trunc], "trunc.toml:2:");
    let dup = write(
        &d,
        "dup.toml",
        b"[track]\nrail_mass_kg_per_m = 60.0\nrail_mass_kg_per_m = 61.0\n",
    );
    refused(&["modes", "--config", &dup], "dup.toml:3:");
    let ty = write(
        &d,
        "type.toml",
        b"[track]\nrail_mass_kg_per_m = \"sixty\"\n",
    );
    refused(&["modes", "--config", &ty], "type.toml:2:");
    let bytes = write(&d, "bytes.toml", b"[track]\n\xff\xfe\n");
    refused(&["modes", "--config", &bytes], "not valid UTF-8");
    let body = write(&d, "body.toml", b"[[wheelset.bodies]]\nrole = \"wheel\"\nposition_m = 0.36\nmass_kg = 310.0\ninertia_kg_m2 = 15.5\n");
    refused(&["modes", "--config", &body], "asymmetric body layout");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_failing_run_creates_and_changes_no_file() {
    let d = tmp("keep");
    // bad input: the directory is not even created
    let o = run(&["run", "--amplitude", "-1", "--out", d.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!d.exists());
    // an earlier result survives a run that fails late (no steady state)
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("summary.json"), b"earlier").unwrap();
    std::fs::write(d.join("time_history.csv"), b"earlier").unwrap();
    let o = run(&["run", "--duration", "0.02", "--out", d.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("no steady state"));
    assert_eq!(std::fs::read(d.join("summary.json")).unwrap(), b"earlier");
    assert_eq!(
        std::fs::read(d.join("time_history.csv")).unwrap(),
        b"earlier"
    );
    assert_eq!(std::fs::read_dir(&d).unwrap().count(), 2);
    std::fs::remove_dir_all(&d).unwrap();
}

fn without_timings(mut v: serde_json::Value) -> serde_json::Value {
    fn strip(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Object(m) => {
                m.retain(|k, _| !k.ends_with("time_s") && k != "wall_time_s");
                m.values_mut().for_each(strip);
            }
            serde_json::Value::Array(a) => a.iter_mut().for_each(strip),
            _ => {}
        }
    }
    strip(&mut v);
    v
}

#[test]
fn results_are_bit_identical_across_runs_and_thread_counts() {
    let (d1, d2) = (tmp("det1"), tmp("det2"));
    let args = |d: &Path| -> Vec<String> {
        [
            "sweep",
            "--from",
            "60",
            "--to",
            "90",
            "--step",
            "10",
            "--duration",
            "1",
            "--json",
            "--out",
            d.to_str().unwrap(),
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    };
    let o1 = bin()
        .args(args(&d1))
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .unwrap();
    let o2 = bin()
        .args(args(&d2))
        .env("RAYON_NUM_THREADS", "2")
        .output()
        .unwrap();
    let (j1, j2) = (json(&o1), json(&o2));
    assert_eq!(j1["rows"].as_array().unwrap().len(), 4);
    assert!(j1["critical_velocity_m_per_s"].as_f64().is_some());
    assert_eq!(
        without_timings(j1["rows"].clone()),
        without_timings(j2["rows"].clone())
    );
    assert_eq!(
        std::fs::read(d1.join("sweep.csv")).unwrap(),
        std::fs::read(d2.join("sweep.csv")).unwrap()
    );
    // and a second run of run --json gives the same numbers
    let a = json(&run(&[
        "run",
        "--velocity",
        "70",
        "--duration",
        "1",
        "--json",
    ]));
    let b = json(&run(&[
        "run",
        "--velocity",
        "70",
        "--duration",
        "1",
        "--json",
    ]));
    assert_eq!(without_timings(a), without_timings(b));
    let _ = std::fs::remove_dir_all(&d1);
    let _ = std::fs::remove_dir_all(&d2);
}

#[test]
fn map_json_rows_grid_and_a_recorded_failure() {
    let d = tmp("map");
    // --time-step 25 us is too coarse for 20 mm at 60 and 80 m/s (at most
    // T / 20 = 17 and 12.5 us) and divides the periods of 60 mm (1 ms and
    // 0.75 ms, which a steady state needs): two points fail
    let o = run(&[
        "map",
        "--velocity",
        "60:80:20",
        "--wavelength",
        "0.02:0.06:0.04",
        "--time-step",
        "2.5e-5",
        "--duration",
        "1",
        "--json",
        "--out",
        d.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(
        j["grid"]["velocities_m_per_s"],
        serde_json::json!([60.0, 80.0])
    );
    assert_eq!(j["grid"]["wavelengths_m"], serde_json::json!([0.02, 0.06]));
    assert_eq!(j["grid"]["points"], 4);
    assert_eq!(j["failed_points"], 2);
    let fails = j["failures"].as_array().unwrap();
    assert!(
        fails
            .iter()
            .all(|f| f["wavelength_m"] == 0.02
                && f["error"].as_str().unwrap().contains("--time-step"))
    );
    let rows = j["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    // the rows carry the keys of run --json
    let single = json(&run(&[
        "run",
        "--velocity",
        "60",
        "--wavelength",
        "0.06",
        "--time-step",
        "2.5e-5",
        "--duration",
        "1",
        "--json",
    ]));
    let keys =
        |v: &serde_json::Value| -> Vec<String> { v.as_object().unwrap().keys().cloned().collect() };
    assert_eq!(keys(&rows[0]), keys(&single));
    assert_eq!(
        without_timings(rows[0].clone()),
        without_timings(single.clone())
    );
    assert!(j["timings"]["throughput_points_per_s"].as_f64().unwrap() > 0.0);
    // map.csv: the same keys but the timings, one row per finished point
    let csv = std::fs::read_to_string(d.join("map.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let mut want: Vec<String> = keys(&single)
        .into_iter()
        .filter(|k| !k.ends_with("time_s"))
        .collect();
    want.sort();
    let mut got: Vec<String> = header.iter().map(|s| s.to_string()).collect();
    got.sort();
    assert_eq!(got, want);
    assert_eq!(csv.lines().count(), 3);
    let q_max = header.iter().position(|c| *c == "q_max_n").unwrap();
    let first: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
    assert_eq!(
        first[q_max],
        format!("{:e}", single["q_max_n"].as_f64().unwrap())
    );
    let sum: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("summary.json")).unwrap()).unwrap();
    assert_eq!(sum["failed_points"], 2);
    assert!(sum.get("rows").is_none());
    for f in [
        "map_q_max",
        "map_q_min",
        "map_asymmetry",
        "map_loss_of_contact",
    ] {
        let svg = std::fs::read_to_string(d.join(format!("{f}.svg"))).unwrap();
        assert!(
            svg.contains("wavelength lambda [mm]") && svg.contains("f_res(V) lambda"),
            "{f}"
        );
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn an_interrupted_sweep_resumes_and_gives_the_same_csv() {
    let d = tmp("resume");
    let args = [
        "sweep",
        "--from",
        "70",
        "--to",
        "90",
        "--step",
        "5",
        "--duration",
        "1",
        "--out",
        d.to_str().unwrap(),
    ];
    let first = run(&args);
    assert!(first.status.success());
    let full = std::fs::read(d.join("sweep.csv")).unwrap();
    // as if killed after three velocities: two results missing, a stray temporary file
    let points = d.join("points");
    let mut files: Vec<_> = std::fs::read_dir(&points)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.file_name().unwrap().to_string_lossy().starts_with('v'))
        .collect();
    assert_eq!(files.len(), 5);
    files.sort();
    std::fs::remove_file(&files[1]).unwrap();
    std::fs::remove_file(&files[4]).unwrap();
    // (the temporary file of a point of this sweep is removed; one of a point
    // outside it, which another shard may be writing now, is left alone)
    std::fs::write(points.join(".v00085.0000.json.tmp-1"), b"{\"trunc").unwrap();
    std::fs::write(points.join(".v00095.0000.json.tmp-1"), b"{\"trunc").unwrap();
    std::fs::remove_file(d.join("sweep.csv")).unwrap();
    let again = run(&args);
    assert!(again.status.success());
    let err = String::from_utf8_lossy(&again.stderr);
    assert!(err.contains("resuming: 3 of 5"), "{err}");
    assert_eq!(std::fs::read(d.join("sweep.csv")).unwrap(), full);
    assert!(!points.join(".v00085.0000.json.tmp-1").exists());
    assert!(points.join(".v00095.0000.json.tmp-1").exists());
    // other inputs do not reuse the stored points
    let other = run(&[
        "sweep",
        "--from",
        "70",
        "--to",
        "90",
        "--step",
        "5",
        "--duration",
        "1",
        "--amplitude",
        "20e-6",
        "--out",
        d.to_str().unwrap(),
    ]);
    assert!(!String::from_utf8_lossy(&other.stderr).contains("resuming"));
    std::fs::remove_dir_all(&d).unwrap();
}
