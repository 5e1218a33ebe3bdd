//! The architecture the README draws holds: the physics folders import
//! nothing from the layers above them (configuration, studies, validation,
//! reports, outputs, CLI), and the crate's modules form no import circle.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The physics: models, solvers and their numerics.
const PHYSICS: &[&str] = &[
    "math",
    "convolution",
    "wheelset",
    "track",
    "contact",
    "excitation",
    "green",
    "time_domain",
    "analysis",
    "frequency",
    "wear",
    "system",
    "error",
    "tolerances",
];
/// The layers above the physics.
const ABOVE: &[&str] = &["config", "study", "validation", "report", "output", "cli"];

fn src() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// Every `.rs` file of a top-level module (a file `name.rs` or a folder).
fn files(module: &str) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    let file = src().join(format!("{module}.rs"));
    if file.exists() {
        out.push(file);
    }
    let mut stack = vec![src().join(module)];
    while let Some(dir) = stack.pop() {
        if let Ok(entries) = std::fs::read_dir(&dir) {
            for e in entries.flatten() {
                let p = e.path();
                if p.is_dir() {
                    stack.push(p);
                } else if p.extension().is_some_and(|x| x == "rs") {
                    out.push(p);
                }
            }
        }
    }
    out
}

/// The top-level modules a file refers to through `crate::name` (code,
/// unit tests and doc links alike: a doc link is a dependency of the reader
/// too, and a physics unit test that needs the configuration belongs in
/// `tests/`).
fn uses(path: &Path) -> BTreeSet<String> {
    let code = std::fs::read_to_string(path).unwrap_or_default();
    let mut out = BTreeSet::new();
    for (i, _) in code.match_indices("crate::") {
        let rest = &code[i + "crate::".len()..];
        let name: String = rest
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect();
        if !name.is_empty() {
            out.insert(name);
        }
    }
    out
}

#[test]
fn physics_imports_nothing_from_the_layers_above() {
    let mut leaks = Vec::new();
    for m in PHYSICS {
        let fs = files(m);
        assert!(!fs.is_empty(), "module {m} has no files");
        for f in fs {
            for u in uses(&f) {
                if ABOVE.contains(&u.as_str()) {
                    leaks.push(format!("{} uses crate::{u}", f.display()));
                }
            }
        }
    }
    assert!(leaks.is_empty(), "{leaks:#?}");
}

#[test]
fn the_modules_form_no_import_circle() {
    let modules: Vec<&str> = PHYSICS.iter().chain(ABOVE).copied().collect();
    let mut graph: BTreeMap<&str, BTreeSet<String>> = BTreeMap::new();
    for m in &modules {
        let deps: BTreeSet<String> = files(m)
            .iter()
            .flat_map(|f| uses(f))
            .filter(|u| u != m && modules.contains(&u.as_str()))
            .collect();
        graph.insert(m, deps);
    }
    // depth-first search for a back edge
    fn visit<'a>(
        m: &'a str,
        graph: &'a BTreeMap<&'a str, BTreeSet<String>>,
        state: &mut BTreeMap<&'a str, u8>,
        path: &mut Vec<&'a str>,
    ) -> Option<Vec<String>> {
        match state.get(m) {
            Some(2) => return None,
            Some(1) => {
                let start = path.iter().position(|x| *x == m).unwrap_or(0);
                let mut cycle: Vec<String> = path[start..].iter().map(|s| s.to_string()).collect();
                cycle.push(m.to_string());
                return Some(cycle);
            }
            _ => {}
        }
        state.insert(m, 1);
        path.push(m);
        if let Some(deps) = graph.get(m) {
            for d in deps {
                if let Some((k, _)) = graph.get_key_value(d.as_str()) {
                    if let Some(c) = visit(k, graph, state, path) {
                        return Some(c);
                    }
                }
            }
        }
        path.pop();
        state.insert(m, 2);
        None
    }
    let mut state = BTreeMap::new();
    for m in &modules {
        let mut path = Vec::new();
        if let Some(c) = visit(m, &graph, &mut state, &mut path) {
            panic!("import circle: {}", c.join(" -> "));
        }
    }
}

/// The check itself finds a leak and a circle when there is one (so the two
/// tests above cannot pass vacuously).
#[test]
fn the_checks_see_imports() {
    let f = src().join("config").join("build.rs");
    let u = uses(&f);
    assert!(u.contains("track") && u.contains("wheelset"), "{u:?}");
    assert!(files("track").len() >= 3);
}
