//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

/// The crate root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A reference-data TOML file, parsed.
pub fn reference(name: &str) -> toml::Table {
    let path = root().join("reference-data").join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    toml::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// `table[a][b]...` as f64.
pub fn num(t: &toml::Table, path: &[&str]) -> f64 {
    let mut v = t
        .get(path[0])
        .unwrap_or_else(|| panic!("missing {}", path[0]));
    for k in &path[1..] {
        v = v
            .get(k)
            .unwrap_or_else(|| panic!("missing {k} in {path:?}"));
    }
    v.as_float()
        .or_else(|| v.as_integer().map(|i| i as f64))
        .unwrap_or_else(|| panic!("{path:?} is not a number"))
}

/// `table[a][b]...` as a list of f64.
pub fn nums(t: &toml::Table, path: &[&str]) -> Vec<f64> {
    let mut v = t
        .get(path[0])
        .unwrap_or_else(|| panic!("missing {}", path[0]));
    for k in &path[1..] {
        v = v
            .get(k)
            .unwrap_or_else(|| panic!("missing {k} in {path:?}"));
    }
    v.as_array()
        .unwrap_or_else(|| panic!("{path:?} is not a list"))
        .iter()
        .map(|x| {
            x.as_float()
                .or_else(|| x.as_integer().map(|i| i as f64))
                .unwrap()
        })
        .collect()
}

/// Relative difference `|a - b| / |b|`.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The default configuration with one numeric key replaced, through the TOML
/// form (so any key of the table can be set by its path). `body` selects the
/// body for `wheelset.bodies.*` keys. Returns the TOML text.
///
/// It starts from the commented default file (the keys of models a tag does
/// not select are commented out there, as a user's file would have them); a
/// key that belongs to one model of a tagged choice (`.when`) gets its tag
/// set to that model.
pub fn config_text_with(path: &str, body: Option<usize>, value: f64) -> String {
    let mut table: toml::Table = toml::from_str(&wheelrail::config::default_toml()).unwrap();
    let parts: Vec<&str> = path.split('.').collect();
    if let Some(k) = wheelrail::config::keys().iter().find(|k| k.path == path) {
        if let Some((tag, model)) = k.when {
            let sec = table
                .entry(parts[0].to_string())
                .or_insert(toml::Value::Table(Default::default()))
                .as_table_mut()
                .unwrap();
            sec.insert(tag.into(), toml::Value::String(model.into()));
            // the keys of the other models of this tag leave the file
            for other in wheelrail::config::keys() {
                if let Some((t, m)) = other.when {
                    if t == tag && m != model && other.path.starts_with(&format!("{}.", parts[0])) {
                        sec.remove(other.name);
                    }
                }
            }
            // a support mass comes with its foundation
            if path.starts_with("track.support_mass")
                || path.starts_with("track.support_foundation")
            {
                sec.insert("support_mass_kg".into(), toml::Value::Float(150.0));
                sec.insert(
                    "support_foundation_stiffness_n_per_m".into(),
                    toml::Value::Float(1e8),
                );
            }
        }
    }
    let v = toml::Value::Float(value);
    if parts.len() == 3 && parts[0] == "excitation" {
        // a key of a list item of the excitation (one harmonic of a sum)
        let sec = table["excitation"].as_table_mut().unwrap();
        sec.insert("kind".into(), toml::Value::String(parts[1].into()));
        let mut item: toml::Table =
            toml::from_str("amplitude_m = 1e-6\nwavelength_m = 0.08\nphase_rad = 0.0\n").unwrap();
        item.insert(parts[2].into(), v);
        sec.insert(
            parts[1].into(),
            toml::Value::Array(vec![toml::Value::Table(item)]),
        );
    } else if parts.len() == 3 && parts[0] == "wear" {
        // a key of a traffic group
        let sec = table
            .entry("wear".to_string())
            .or_insert(toml::Value::Table(Default::default()))
            .as_table_mut()
            .unwrap();
        let mut item: toml::Table =
            toml::from_str("velocity_m_per_s = 50.0\nweight = 1.0\n").unwrap();
        item.insert(parts[2].into(), v);
        sec.insert(
            parts[1].into(),
            toml::Value::Array(vec![toml::Value::Table(item)]),
        );
    } else if parts.len() == 3 {
        let bodies = table["wheelset"]["bodies"].as_array().unwrap().clone();
        let mut bodies = bodies;
        let i = body.unwrap_or(0);
        bodies[i].as_table_mut().unwrap().insert(parts[2].into(), v);
        table
            .get_mut("wheelset")
            .unwrap()
            .as_table_mut()
            .unwrap()
            .insert("bodies".into(), toml::Value::Array(bodies));
    } else {
        let sec = table
            .entry(parts[0].to_string())
            .or_insert(toml::Value::Table(Default::default()));
        let sec = sec.as_table_mut().unwrap();
        if parts[0] == "contact"
            && parts[1] != "static_load_n"
            && parts[1] != "hertz_constant_n_per_m1_5"
        {
            // geometry keys replace the constant
            sec.remove("hertz_constant_n_per_m1_5");
            sec.insert("wheel_radius_m".into(), toml::Value::Float(0.46));
            sec.insert("rail_crown_radius_m".into(), toml::Value::Float(0.30));
        }
        sec.insert(parts[1].into(), v);
    }
    toml::to_string(&table).unwrap()
}

/// Runs every registry case carrying `label` (the quick subset or all) on
/// the defaults, prints each result and fails naming the failed cases.
pub fn registry_cases_pass(label: &str, quick: bool) {
    use wheelrail::config::Config;
    use wheelrail::validation::{expand, registry, run_cases, Context};
    let specs: Vec<_> = registry()
        .unwrap()
        .into_iter()
        .filter(|s| s.labels.iter().any(|l| l == label))
        .collect();
    let cases = expand(&specs, quick);
    assert!(!cases.is_empty(), "no case labelled {label}");
    let mut ctx = Context::new(&Config::default(), quick).unwrap();
    let results = run_cases(&mut ctx, &cases).unwrap();
    let mut failed = Vec::new();
    for r in &results {
        println!(
            "{}: got {:e} expected {:e} pass {} ({})",
            r.name, r.got, r.expected, r.pass, r.detail
        );
        if !r.pass {
            failed.push(r.name.clone());
        }
    }
    assert!(failed.is_empty(), "failed: {failed:?}");
}
