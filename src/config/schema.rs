//! The set of valid configuration keys (from the declarations), the check
//! that names an unknown key with its position and the nearest valid key,
//! and the check of tagged choices: a key that belongs to a model its
//! section's tag does not select is an error.

use std::cell::OnceCell;

use serde::de::DeserializeOwned;
use serde::Serialize;
use toml::de::DeTable;

use crate::config::declare::{key_path, Section, SectionSpec, Shape};
use crate::config::{line_col, toml_error_line};
use crate::error::Error;

/// The candidate nearest to `key` by edit distance (Levenshtein); ties:
/// the first in order.
pub fn nearest<'a>(key: &str, candidates: &[&'a str]) -> Option<&'a str> {
    candidates
        .iter()
        .min_by_key(|c| strsim::levenshtein(key, c))
        .copied()
}

/// Reads a declared top-level section `T` from TOML text: a syntax check,
/// the key check ([`check_keys`]) and the typed read, in which missing keys
/// keep their defaults. Returns the value (not yet range-checked: see
/// [`Section::check_values`]) and the parsed table, for rules that depend on
/// which keys the file gives.
///
/// # Errors
/// [`Error::Config`], one line with `origin:line:column` where known.
pub fn load<T>(text: &str, origin: &str) -> Result<(T, toml::Table), Error>
where
    T: Section + Default + Serialize + DeserializeOwned,
{
    let bad = |e: toml::de::Error| Error::Config(toml_error_line(origin, text, &e));
    let table: toml::Table = toml::from_str(text).map_err(bad)?;
    check_keys(
        T::SPEC,
        &|| toml::Value::try_from(T::default()).ok(),
        text,
        origin,
    )?;
    let value: T = toml::from_str(text).map_err(bad)?;
    Ok((value, table))
}

/// Checks that every key of `text` is declared in `spec` (recursively), and
/// that no key belongs to a model its section's tag does not select (the tag
/// given in the file, else its default from `defaults`, the serialised
/// defaults of `spec`, computed only if needed).
///
/// # Errors
/// [`Error::Config`] for the first problem in the file: an unknown key (with
/// its `origin:line:column` and the nearest valid key), a section that is
/// not a table, a key of another model.
pub fn check_keys(
    spec: &'static SectionSpec,
    defaults: &dyn Fn() -> Option<toml::Value>,
    text: &str,
    origin: &str,
) -> Result<(), Error> {
    let doc = DeTable::parse(text).map_err(|e| Error::Config(toml_error_line(origin, text, &e)))?;
    let mut walk = Walk {
        text,
        origin,
        defaults,
        cache: OnceCell::new(),
        found: Vec::new(),
    };
    walk.table(spec, doc.get_ref(), "", Some(&[]));
    match walk.found.into_iter().min_by_key(|f| f.0) {
        Some((_, message)) => Err(Error::Config(message)),
        None => Ok(()),
    }
}

/// The state of one key check.
struct Walk<'a> {
    text: &'a str,
    origin: &'a str,
    defaults: &'a dyn Fn() -> Option<toml::Value>,
    cache: OnceCell<Option<toml::Value>>,
    /// `(byte offset, message)` of every problem.
    found: Vec<(usize, String)>,
}

impl Walk<'_> {
    fn push(&mut self, at: usize, what: String) {
        let (line, col) = line_col(self.text, at);
        self.found
            .push((at, format!("{}:{line}:{col}: {what}", self.origin)));
    }

    /// Checks table `t` against `spec`; `prefix` is its path in messages,
    /// `defaults_at` its path in the defaults (`None` inside a list).
    fn table(
        &mut self,
        spec: &'static SectionSpec,
        t: &DeTable<'_>,
        prefix: &str,
        defaults_at: Option<&[String]>,
    ) {
        for (k, v) in t.iter() {
            let name: &str = k.get_ref();
            let at = k.span().start;
            let path = key_path(prefix, name);
            let Some(key) = spec.key(name) else {
                let names: Vec<&str> = spec.keys.iter().map(|k| k.name).collect();
                let hint = nearest(name, &names)
                    .map(|n| format!("; did you mean `{n}`?"))
                    .unwrap_or_default();
                self.push(at, format!("unknown key `{path}`{hint}"));
                continue;
            };
            if let Some((tag, model)) = key.when {
                if let Some(selected) = self.selected(spec, t, tag, defaults_at) {
                    if selected != model {
                        self.push(
                            at,
                            format!(
                                "`{path}` belongs to the `{model}` model, not to `{selected}` (`{}` = \"{selected}\")",
                                key_path(prefix, tag)
                            ),
                        );
                    }
                }
            }
            match key.shape {
                Shape::Table(inner_spec) => match v.get_ref().as_table() {
                    Some(inner) => {
                        let at_defaults = defaults_at.map(|d| {
                            let mut p = d.to_vec();
                            p.push(name.to_string());
                            p
                        });
                        self.table(inner_spec, inner, &path, at_defaults.as_deref());
                    }
                    None => self.push(at, format!("`{path}` must be a table ([{path}])")),
                },
                Shape::List(item_spec) => {
                    // a value that is not an array of tables is left to the
                    // typed read, which names the expected type
                    if let Some(items) = v.get_ref().as_array() {
                        for (i, item) in items.iter().enumerate() {
                            if let Some(inner) = item.get_ref().as_table() {
                                self.table(item_spec, inner, &format!("{path}[{i}]"), None);
                            }
                        }
                    }
                }
                Shape::Number | Shape::Optional | Shape::Choice | Shape::Text => {}
            }
        }
    }

    /// The model the tag key `tag` of table `t` selects: given in the file,
    /// else its default; `None` if neither is a valid choice (the typed read
    /// then reports a bad value).
    fn selected(
        &self,
        spec: &'static SectionSpec,
        t: &DeTable<'_>,
        tag: &str,
        defaults_at: Option<&[String]>,
    ) -> Option<String> {
        let tag_key = spec.key(tag)?;
        let given = t
            .iter()
            .find(|(k, _)| &**k.get_ref() == tag)
            .map(|(_, v)| v.get_ref().as_str().map(str::to_string));
        let value = match given {
            Some(v) => v,
            None => {
                let mut d = self.cache.get_or_init(|| (self.defaults)()).as_ref()?;
                for seg in defaults_at? {
                    d = d.get(seg)?;
                }
                d.get(tag)?.as_str().map(str::to_string)
            }
        };
        value.filter(|v| tag_key.choices.contains(&v.as_str()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::declare::{choice, comment, number, section, Doc, KeySpec};
    use crate::config::{default_toml, Config};

    #[test]
    fn typo_names_the_nearest_key_and_line() {
        let text = "[track]\nrail_mass_kg_per_m = 60.0\npad_stifness_n_per_m2 = 1e8\n";
        let err = Config::from_toml_str(text, "my.toml")
            .unwrap_err()
            .to_string();
        assert!(err.contains("my.toml:3:1"), "{err}");
        assert!(err.contains("`track.pad_stifness_n_per_m2`"), "{err}");
        assert!(
            err.contains("did you mean `pad_stiffness_n_per_m2`"),
            "{err}"
        );
        let err = Config::from_toml_str("[trak]\n", "f")
            .unwrap_err()
            .to_string();
        assert!(err.contains("f:1:") && err.contains("`track`"), "{err}");
        let err =
            Config::from_toml_str("[[wheelset.bodies]]\nrole = \"wheel\"\nmas_kg = 1.0\n", "f")
                .unwrap_err()
                .to_string();
        assert!(err.contains("f:3:1"), "{err}");
        assert!(err.contains("`wheelset.bodies[0].mas_kg`"), "{err}");
        assert!(err.contains("did you mean `mass_kg`"), "{err}");
        // a key of another section: the position is the one in its section
        let err = Config::from_toml_str(
            "[contact]\nyoung_modulus_pa = 2e11\n[wheelset]\nyoung_modulus_pas = 2e11\n",
            "f",
        )
        .unwrap_err()
        .to_string();
        assert!(
            err.starts_with("f:4:1: unknown key `wheelset.young_modulus_pas`"),
            "{err}"
        );
        // the first problem in the file is reported, not the first in key order
        let err = Config::from_toml_str("[track]\nzzz = 1.0\naaa = 1.0\n", "f")
            .unwrap_err()
            .to_string();
        assert!(err.contains("`track.zzz`"), "{err}");
        let err = Config::from_toml_str("track = 1.0\n", "f")
            .unwrap_err()
            .to_string();
        assert!(err.contains("`track` must be a table"), "{err}");
    }

    #[test]
    fn nearest_is_by_edit_distance() {
        let c = ["pad_stiffness_n_per_m2", "pad_damping_n_s_per_m2"];
        assert_eq!(nearest("pad_stifness_n_per_m2", &c), Some(c[0]));
        assert_eq!(nearest("pad_dampin_n_s_per_m2", &c), Some(c[1]));
        assert_eq!(nearest("x", &[]), None);
    }

    /// Checks that every declaration is consistent: the documentation kind
    /// fits the Rust type, optional keys say what they show unset, a
    /// `when` names a choice key of its section and one of its strings,
    /// tables and lists carry their path, names are unique.
    fn check_declarations(spec: &'static SectionSpec) {
        let mut names = std::collections::BTreeSet::new();
        for k in spec.keys {
            assert!(names.insert(k.name), "{} declared twice", k.path);
            let expected_path = key_path(spec.name, k.name);
            assert_eq!(k.path, expected_path);
            match (k.shape, k.doc) {
                (Shape::Number | Shape::Optional, Doc::Number { min, max, .. }) => {
                    assert!(min < max, "{}", k.path);
                }
                (Shape::Choice | Shape::List(_) | Shape::Text, Doc::Comment(c)) => {
                    assert!(!c.is_empty(), "{}", k.path)
                }
                (Shape::Table(_), Doc::Table) => {}
                other => panic!("{}: documentation does not fit the type: {other:?}", k.path),
            }
            assert_eq!(
                matches!(k.shape, Shape::Optional),
                k.unset.is_some(),
                "{}: an optional key (and only one) says what it shows unset",
                k.path
            );
            if let Some((tag, model)) = k.when {
                let t = spec
                    .key(tag)
                    .unwrap_or_else(|| panic!("{}: no tag key {tag}", k.path));
                assert!(matches!(t.shape, Shape::Choice), "{}", k.path);
                assert!(t.choices.contains(&model), "{}: {model}", k.path);
            }
            if let Shape::Table(s) | Shape::List(s) = k.shape {
                assert_eq!(s.name, k.path);
                check_declarations(s);
            }
        }
    }

    #[test]
    fn the_declarations_are_consistent() {
        check_declarations(Config::SPEC);
        let keys: Vec<&KeySpec> = crate::config::keys().to_vec();
        assert!(keys.len() > crate::config::parameters().len());
        for s in Config::SPEC.keys {
            let Shape::Table(t) = s.shape else {
                panic!("{} is not a section", s.path)
            };
            assert!(!t.keys.is_empty() && !t.about.is_empty(), "{}", s.path);
        }
    }

    #[test]
    fn every_choice_is_spelled_out_in_the_commented_file() {
        let text = default_toml();
        let mut n = 0;
        for k in crate::config::keys() {
            for c in k.choices {
                assert!(text.contains(&format!("\"{c}\"")), "{}: {c}", k.path);
                n += 1;
            }
        }
        assert!(n >= 5, "{n}");
    }

    // ---- the tagged-choice mechanism, on the example of the module docs ----

    choice! {
        /// How the rail is supported (example).
        #[derive(Default)]
        pub enum Support {
            /// Continuous slab.
            #[default]
            Continuous = "continuous",
            /// Discrete sleepers.
            Discrete = "discrete",
        }
    }

    section! {
        /// An example track section with a tagged choice.
        pub struct DemoTrack in "track", about "example" {
            /// Rail mass, kg/m.
            rail_mass_kg_per_m: f64 = 60.0 => number("kg/m", 1.0, 1e3, "rail mass", "typical"),
            /// Rail support.
            support: Support = Support::Continuous => comment(
                "rail support: \"continuous\" (slab) or \"discrete\" (sleepers); default: continuous"),
            /// Slab mass, kg/m.
            slab_mass_kg_per_m: f64 = 900.0 => number("kg/m", 1.0, 1e6, "slab mass", "typical")
                .when("support", "continuous"),
            /// Sleeper spacing, m.
            sleeper_spacing_m: f64 = 0.6 => number("m", 0.1, 2.0, "sleeper spacing", "typical")
                .when("support", "discrete"),
        }
    }

    section! {
        /// An example file.
        pub struct DemoConfig (root), about "example" {
            /// Track.
            track: DemoTrack,
        }
    }

    fn demo(text: &str) -> Result<DemoConfig, Error> {
        let (cfg, _) = load::<DemoConfig>(text, "d.toml")?;
        cfg.check_values("")?;
        Ok(cfg)
    }

    #[test]
    fn a_key_of_another_model_is_an_error_that_says_so() {
        check_declarations(DemoConfig::SPEC);
        // the default model is continuous: its keys are fine, the discrete ones not
        let cfg = demo("[track]\nslab_mass_kg_per_m = 800.0\n").unwrap();
        assert_eq!(cfg.track.slab_mass_kg_per_m, 800.0);
        let e = demo("[track]\nrail_mass_kg_per_m = 50.0\nsleeper_spacing_m = 0.65\n")
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "d.toml:3:1: `track.sleeper_spacing_m` belongs to the `discrete` model, not to `continuous` (`track.support` = \"continuous\")"
        );
        // selecting the model in the file
        let cfg = demo("[track]\nsupport = \"discrete\"\nsleeper_spacing_m = 0.65\n").unwrap();
        assert_eq!(cfg.track.support, Support::Discrete);
        assert_eq!(cfg.track.sleeper_spacing_m, 0.65);
        // the tag after the key, the other direction
        let e = demo("[track]\nslab_mass_kg_per_m = 800.0\nsupport = \"discrete\"\n")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(
                "`track.slab_mass_kg_per_m` belongs to the `continuous` model, not to `discrete`"
            ),
            "{e}"
        );
        // an unknown model is the typed read's error, not a confusing `belongs`
        let e = demo("[track]\nsupport = \"floating\"\nsleeper_spacing_m = 0.65\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("floating") && !e.contains("belongs"), "{e}");
        // range checks still apply to the selected model's keys
        let e = demo("[track]\nsupport = \"discrete\"\nsleeper_spacing_m = 5.0\n")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("track.sleeper_spacing_m = 5 m is outside"),
            "{e}"
        );
    }

    #[test]
    fn the_commented_file_shows_the_other_model_commented_out() {
        let text = crate::config::declare::document(&DemoConfig::default());
        assert!(text.contains("\nslab_mass_kg_per_m = 900.0\n"), "{text}");
        assert!(text.contains("\n# sleeper_spacing_m = 0.6\n"), "{text}");
        assert_eq!(demo(&text).unwrap(), DemoConfig::default());
        let mut d = DemoConfig::default();
        d.track.support = Support::Discrete;
        let text = crate::config::declare::document(&d);
        assert!(text.contains("\n# slab_mass_kg_per_m = 900.0\n"), "{text}");
        assert!(text.contains("\nsleeper_spacing_m = 0.6\n"), "{text}");
        assert_eq!(demo(&text).unwrap(), d);
    }
}
