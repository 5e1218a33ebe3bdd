//! The verification gates of `cargo test`: the registry is well formed and
//! its quick subset — every verification case but two long convergence studies, five velocities of the
//! frequency-domain / time-domain cross-validation, the paper and regression
//! cases — passes on the built-in defaults. The full registry runs in
//! `wheelrail validate`.

use std::collections::BTreeSet;

use wheelrail::config::Config;
use wheelrail::report::write_report;
use wheelrail::validation::{expand, registry, validate, Category, Support, EVALUATORS};

#[test]
fn registry_is_well_formed() {
    // registry() itself refuses an unknown evaluator or one no case uses
    let specs = registry().unwrap();
    let used: BTreeSet<&str> = specs.iter().map(|s| s.evaluator.as_str()).collect();
    let table: BTreeSet<&str> = EVALUATORS.iter().map(|e| e.name).collect();
    assert_eq!(used, table, "the registry and the evaluator table");
    assert_eq!(table.len(), EVALUATORS.len(), "evaluator names are unique");
    for cat in [
        Category::Verification,
        Category::Validation,
        Category::CrossValidation,
        Category::Regression,
    ] {
        assert!(specs.iter().any(|s| s.category == cat), "no {cat:?} case");
    }
    // the cross-validation covers 10, 15, ..., 100 m/s in full, five in the gates
    let full = expand(&specs, false);
    let quick = expand(&specs, true);
    let amp = |cs: &[wheelrail::validation::Case]| {
        cs.iter()
            .filter(|c| c.spec.evaluator == "fd_td_amplitude")
            .count()
    };
    assert_eq!(amp(&full), 19);
    assert_eq!(amp(&quick), 5);
    // every verification case is in the gates, but for the two convergence
    // studies (the time step's order; doubling M to 32 support-passing
    // harmonics, about 30 s and 420 MB): they run in `wheelrail validate`
    let studies = ["time_step_order", "periodic_harmonics_doubling"];
    let nq: BTreeSet<String> = quick.iter().map(|c| c.name.clone()).collect();
    for c in full.iter().filter(|c| {
        c.spec.category == Category::Verification && !studies.contains(&c.spec.evaluator.as_str())
    }) {
        assert!(
            nq.contains(&c.name),
            "{} is not in the quick subset",
            c.name
        );
    }
}

#[test]
fn quick_registry_passes_on_the_defaults() {
    let (v, ctx) = validate(&Config::default(), true, None).unwrap();
    let failed: Vec<String> = v
        .cases
        .iter()
        .filter(|c| !c.pass)
        .map(|c| {
            format!(
                "{}: expected {:e}, got {:e} ({})",
                c.name, c.expected, c.got, c.detail
            )
        })
        .collect();
    assert!(failed.is_empty(), "failed cases:\n{}", failed.join("\n"));
    // the defaults run every case but those of a discrete track, which
    // say why they are skipped
    let discrete_only: BTreeSet<String> = expand(&registry().unwrap(), true)
        .into_iter()
        .filter(|c| c.spec.applies_to == Some(Support::Discrete))
        .map(|c| c.name)
        .collect();
    assert!(!discrete_only.is_empty());
    for c in &v.cases {
        assert_eq!(c.skipped, discrete_only.contains(&c.name), "{}", c.name);
        if c.skipped {
            assert!(
                c.detail.contains("applies to a discrete track"),
                "{}",
                c.detail
            );
        }
    }
    // the report is written and names every case
    let dir = std::env::temp_dir().join(format!("wheelrail-gates-{}", std::process::id()));
    write_report(&dir, &v, &ctx).unwrap();
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    let js: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    for c in &v.cases {
        assert!(md.contains(&c.name) && html.contains(&c.name), "{}", c.name);
    }
    // every row of a case table has its eight cells (a bar inside a
    // quantity is escaped)
    for line in md
        .lines()
        .filter(|l| l.starts_with("| ") && l.ends_with(" |"))
    {
        let bars = line
            .char_indices()
            .filter(|&(i, ch)| ch == '|' && (i == 0 || line.as_bytes()[i - 1] != b'\\'))
            .count();
        if line.contains(" | pass |") || line.contains(" | skipped |") {
            assert_eq!(bars, 9, "{line}");
        }
    }
    assert_eq!(js["cases"].as_array().unwrap().len(), v.cases.len());
    assert!(html.matches("<svg").count() >= 7, "inline plots");
    std::fs::remove_dir_all(&dir).unwrap();
}
