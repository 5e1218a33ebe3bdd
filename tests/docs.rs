//! The README a new user reads first stays true: its first lines give the
//! two commands, every configuration key and every subcommand is documented,
//! and CI runs the README's test command.

fn readme() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap()
}

#[test]
fn first_lines_give_the_two_commands() {
    let r = readme();
    let head: Vec<&str> = r.lines().take(5).collect();
    assert!(
        head.iter()
            .any(|l| l.contains("cargo run --release -- study")),
        "{head:?}"
    );
    assert!(
        head.iter().any(|l| l.contains("cargo test --release")),
        "{head:?}"
    );
    let ci = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/.ci/run")).unwrap();
    assert!(ci.contains("cargo test --release"));
}

#[test]
fn every_key_and_command_is_documented() {
    let r = readme();
    for s in wheelrail::config::parameters() {
        assert!(
            r.contains(&format!("`{}`", s.path)),
            "README does not document {}",
            s.path
        );
    }
    for c in [
        "study",
        "sweep",
        "run",
        "validate",
        "params",
        "modes",
        "receptance",
        "critical-speed",
        "map",
        "merge",
    ] {
        assert!(
            r.contains(&format!("`wheelrail {c}")),
            "README does not document `wheelrail {c}`"
        );
    }
    // the CSV columns the program writes are the ones the README lists
    for col in ["t_s, x_m, roughness_m", "z_wheel_m, z_rail_m, q_n"] {
        assert!(r.contains(col), "{col}");
    }
}

/// The rows of the README's configuration table: key -> (unit, default,
/// accepted).
fn config_table(r: &str) -> std::collections::BTreeMap<String, (String, String, String)> {
    let mut rows = std::collections::BTreeMap::new();
    for line in r.lines() {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        // | `key` | unit | default | accepted | meaning |
        if cells.len() != 7 || !cells[1].starts_with('`') || cells[1].contains(' ') {
            continue;
        }
        let key = cells[1].trim_matches('`');
        if !key.contains('.') {
            continue;
        }
        rows.insert(
            key.to_string(),
            (cells[2].into(), cells[3].into(), cells[4].into()),
        );
    }
    rows
}

/// `table[a][b]...` of the serialised defaults, if present.
fn default_at(t: &toml::Table, path: &str) -> Option<f64> {
    let mut parts = path.split('.');
    let mut v = t.get(parts.next()?)?;
    for p in parts {
        v = v.get(p)?;
    }
    v.as_float()
}

#[test]
fn the_configuration_table_matches_the_declarations() {
    use wheelrail::config::declare::{Shape, Unset};
    let r = readme();
    let rows = config_table(&r);
    let defaults = toml::Table::try_from(wheelrail::config::Config::default()).unwrap();
    let number = |s: &str| s.parse::<f64>().ok();
    let mut checked = 0;
    for s in wheelrail::config::parameters() {
        let (unit, default, accepted) = rows
            .get(s.path)
            .unwrap_or_else(|| panic!("no README table row for {}", s.path));
        let want_unit = if s.unit.is_empty() { "-" } else { s.unit };
        assert_eq!(unit, want_unit, "unit of {}", s.path);
        let (lo, hi) = accepted
            .split_once("..")
            .unwrap_or_else(|| panic!("{}: accepted {accepted}", s.path));
        assert_eq!(
            (number(lo), number(hi)),
            (Some(s.min), Some(s.max)),
            "accepted range of {}",
            s.path
        );
        let key = wheelrail::config::keys()
            .iter()
            .find(|k| k.path == s.path)
            .unwrap();
        match (key.shape, default_at(&defaults, s.path)) {
            (_, Some(d)) => assert_eq!(number(default), Some(d), "default of {}", s.path),
            (Shape::Optional, None) => match key.unset {
                Some(Unset::Automatic) => assert_eq!(default, "automatic", "{}", s.path),
                Some(Unset::Example(x)) => assert!(
                    default == "(unset)"
                        || number(default.trim_matches(|c| c == '(' || c == ')')) == Some(x),
                    "default of {}: {default}",
                    s.path
                ),
                None => panic!("{}: unset without a display", s.path),
            },
            // the keys of a list: one value per body, traffic group or
            // harmonic of a sum
            (_, None) => assert!(
                default == "per body" || default == "per group" || default == "per item",
                "{}: {default}",
                s.path
            ),
        }
        checked += 1;
    }
    assert_eq!(
        checked,
        rows.len(),
        "README rows that are not declared keys: {rows:?}"
    );
    // the other keys and every spelling of their choices
    for k in wheelrail::config::keys() {
        if let Shape::Choice = k.shape {
            assert!(
                r.contains(&format!("`{} = ", k.path)) || r.contains(&format!("`{} = ", k.name)),
                "{}",
                k.path
            );
            for c in k.choices {
                assert!(r.contains(&format!("\"{c}\"")), "{}: {c}", k.path);
            }
        }
    }
}
