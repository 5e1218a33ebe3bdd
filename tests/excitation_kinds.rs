//! The excitation kinds of docs/model.md §12 end to end (tests/excitation.rs
//! checks the interface with a bump): every registry case
//! labelled `excitation` (the quick ones run in the gates of
//! tests/validation_gates.rs too), the configuration of each kind, and the
//! bad-input messages.

use wheelrail::config::{Config, ExcitationKind};

mod common;

fn excitation_cases(quick: bool) {
    common::registry_cases_pass("excitation", quick);
}

/// The quick excitation cases (a few seconds).
#[test]
fn quick_excitation_cases_pass() {
    excitation_cases(true);
}

/// Every excitation case (all velocities; about a minute).
#[test]
#[ignore]
fn all_excitation_cases_pass() {
    excitation_cases(false);
}

fn cfg(text: &str) -> Result<Config, wheelrail::Error> {
    Config::from_toml_str(text, "case.toml")
}

#[test]
fn every_kind_builds_from_its_keys() {
    let dir = std::env::temp_dir().join(format!("wheelrail-exc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let prof = dir.join("p.csv");
    std::fs::write(&prof, "x_m, r_m\n0.0, 0.0\n0.04, 1e-5\n0.08, 0.0\n").unwrap();
    let texts = [
        "[excitation]\nkind = \"harmonic\"\n".to_string(),
        "[excitation]\nkind = \"harmonics\"\n[[excitation.harmonics]]\namplitude_m = 1e-5\nwavelength_m = 0.08\nphase_rad = 0.0\n[[excitation.harmonics]]\namplitude_m = 5e-6\nwavelength_m = 0.04\nphase_rad = 1.0\n".to_string(),
        format!("[excitation]\nkind = \"profile\"\nprofile_file = \"{}\"\n", prof.display()),
        "[excitation]\nkind = \"spectrum\"\nspectrum = \"cnossos_rail_average\"\nseed = 3\ncontact_filter = \"hertz_1d\"\n".to_string(),
        "[excitation]\nkind = \"wheel_flat\"\nflat_length_m = 0.05\n".to_string(),
        "[excitation]\nkind = \"dipped_joint\"\ndip_angle_rad = 0.01\n".to_string(),
        "[excitation]\nkind = \"bump\"\nbump_height_m = -2e-4\n".to_string(),
    ];
    for t in &texts {
        let c = cfg(t).unwrap_or_else(|e| panic!("{t}: {e}"));
        let e = c
            .excitation
            .model(&c.contact)
            .unwrap_or_else(|e| panic!("{t}: {e}"));
        assert!(e.shortest_wavelength() > 0.0, "{t}");
    }
    // the default section is the harmonic kind
    assert_eq!(Config::default().excitation.kind, ExcitationKind::Harmonic);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_excitation_input_is_one_line_naming_the_key_or_line() {
    let dir = std::env::temp_dir().join(format!("wheelrail-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let nan = dir.join("nan.csv");
    std::fs::write(&nan, "0.0, 0.0\n0.1, NaN\n0.2, 0.0\n").unwrap();
    let unsorted = dir.join("unsorted.csv");
    std::fs::write(&unsorted, "# a comment\n0.0, 0.0\n0.2, 1e-6\n0.1, 0.0\n").unwrap();
    let junk = dir.join("junk.csv");
    std::fs::write(&junk, "0.0, 0.0\n0.1 0.2 x\n").unwrap();
    let missing = dir.join("bands.csv");
    std::fs::write(&missing, "wavelength_m, level_db\n0.1, 1.0\n0.063, 0.0\n").unwrap();
    let cases: Vec<(String, &str)> = vec![
        (
            format!(
                "[excitation]\nkind = \"profile\"\nprofile_file = \"{}\"\n",
                nan.display()
            ),
            "nan.csv:2",
        ),
        (
            format!(
                "[excitation]\nkind = \"profile\"\nprofile_file = \"{}\"\n",
                unsorted.display()
            ),
            "unsorted.csv:4",
        ),
        (
            format!(
                "[excitation]\nkind = \"profile\"\nprofile_file = \"{}\"\n",
                junk.display()
            ),
            "junk.csv:2",
        ),
        (
            format!(
                "[excitation]\nkind = \"spectrum\"\nspectrum = \"{}\"\n",
                missing.display()
            ),
            "bands.csv:3",
        ),
        (
            "[excitation]\nkind = \"wheel_flat\"\nflat_depth_m = 0.05\n".into(),
            "excitation.flat_depth_m",
        ),
        (
            "[excitation]\nkind = \"dipped_joint\"\n".into(),
            "excitation.dip_angle_rad",
        ),
        (
            "[excitation]\nkind = \"harmonic\"\nflat_depth_m = 1e-3\n".into(),
            "wheel_flat",
        ),
        (
            "[excitation]\nkind = \"spectrum\"\nseed = 1.5\n".into(),
            "excitation.seed",
        ),
    ];
    for (t, want) in &cases {
        let msg = match cfg(t) {
            Err(e) => e.to_string(),
            Ok(c) => c
                .excitation
                .model(&c.contact)
                .map(|_| ())
                .unwrap_err()
                .to_string(),
        };
        assert!(msg.contains(want), "{t}\n-> {msg}");
        assert!(!msg.contains('\n'), "one line: {msg}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_time_step_too_coarse_for_the_shortest_wavelength_is_refused() {
    let c = cfg("[excitation]\nkind = \"bump\"\nbump_length_m = 0.01\nvelocity_m_per_s = 50.0\n[solver]\ntime_step_s = 1e-4\n").unwrap();
    let system = wheelrail::system::System::from_config(&c).unwrap();
    let e = c.excitation.model(&c.contact).unwrap();
    let s = wheelrail::time_domain::RunSettings::from_config(&c);
    let err = s.resolve_for(&system, e.as_ref()).unwrap_err().to_string();
    assert!(err.contains("too coarse"), "{err}");
}
