//! The declaration machinery of the configuration: every key is declared
//! once, in a `section!` block, and everything else is derived from that
//! declaration (see the module documentation of [`crate::config`]).
//!
//! A declaration gives, per key: its name (the Rust field and the TOML key),
//! its Rust type, its default, and a [`KeyDoc`] built with [`number`],
//! [`comment`] or [`table`] (unit, accepted range, meaning, source of the
//! default; optionally what a commented-out unset key shows, and the model of
//! a tagged choice it belongs to). From it come: the struct, its `Default`,
//! the serde (de)serialisation with `#[serde(default)]` (a file names only
//! the keys it changes), the per-key range checks ([`Section::check_values`]),
//! the commented TOML writer ([`Section::write_values`]), the set of valid
//! keys for the unknown-key check ([`Section::SPEC`], read by
//! [`crate::config::schema`]) and the numeric parameter list
//! ([`crate::config::parameters`]).
//!
//! The Rust type decides how a key is checked and written ([`KeyValue`]):
//! `f64` (range-checked, always written), `Option<f64>` (range-checked when
//! given, written commented out when unset), a `choice!` enum (written as
//! its string), another section (a TOML table `[name]`) or a `Vec` of a
//! section (an array of tables `[[name]]`).

use crate::error::{fmt_value, ParameterError};

/// Description of one numeric configuration key.
#[derive(Debug, Clone, Copy)]
pub struct ParameterSpec {
    /// TOML path, `section.key`; for the bodies `wheelset.bodies.key`
    /// (one per body, messages name `wheelset.bodies[i].key`).
    pub path: &'static str,
    /// SI unit as written in the key (empty for dimensionless).
    pub unit: &'static str,
    /// Smallest accepted value: > 0 (zero and negative values refused), or
    /// exactly 0 for a key where zero means "absent" (e.g. no rail damping);
    /// negative values are refused unless `min` is negative (a level offset, a dip).
    pub min: f64,
    /// Largest accepted value.
    pub max: f64,
    /// What the key means.
    pub meaning: &'static str,
    /// Where the default comes from.
    pub source: &'static str,
}

/// What the documentation of a key says, by kind.
#[derive(Debug, Clone, Copy)]
pub enum Doc {
    /// A number: SI unit (empty for dimensionless), accepted range
    /// `[min, max]` (`min > 0`, or `min = 0`: zero accepted), meaning and
    /// source of the default.
    Number {
        /// SI unit as written in the key.
        unit: &'static str,
        /// Smallest accepted value.
        min: f64,
        /// Largest accepted value.
        max: f64,
        /// What the key means.
        meaning: &'static str,
        /// Where the default comes from.
        source: &'static str,
    },
    /// A choice or a list of tables: the comment written above it (lines
    /// separated by `\n`).
    Comment(&'static str),
    /// A table: its section's `about` line says what it is.
    Table,
}

/// What a commented-out unset optional key shows as its value.
#[derive(Debug, Clone, Copy)]
pub enum Unset {
    /// An example value, `# key = 0.46`.
    Example(f64),
    /// The solver chooses it: `# key = (automatic)`.
    Automatic,
}

/// The declared documentation of one key (everything but its name and type).
#[derive(Debug, Clone, Copy)]
pub struct KeyDoc {
    /// Unit, range, meaning, source.
    pub doc: Doc,
    /// For optional keys: what the commented-out line shows when unset.
    pub unset: Option<Unset>,
    /// `(tag key, model)`: the key belongs to one model of a tagged choice
    /// of its section and is an error when the tag selects another model.
    pub when: Option<(&'static str, &'static str)>,
}

/// A numeric key: SI unit (empty for dimensionless), accepted range
/// `[min, max]`, meaning, source of the default.
pub const fn number(
    unit: &'static str,
    min: f64,
    max: f64,
    meaning: &'static str,
    source: &'static str,
) -> KeyDoc {
    KeyDoc {
        doc: Doc::Number {
            unit,
            min,
            max,
            meaning,
            source,
        },
        unset: None,
        when: None,
    }
}

/// A choice or a list of tables, with the comment written above it.
pub const fn comment(text: &'static str) -> KeyDoc {
    KeyDoc {
        doc: Doc::Comment(text),
        unset: None,
        when: None,
    }
}

/// A table (its section says what it is).
pub const fn table() -> KeyDoc {
    KeyDoc {
        doc: Doc::Table,
        unset: None,
        when: None,
    }
}

impl KeyDoc {
    /// An optional key shown as `# key = {x}` when unset.
    pub const fn example(mut self, x: f64) -> Self {
        self.unset = Some(Unset::Example(x));
        self
    }

    /// An optional key the solver chooses: `# key = (automatic)` when unset.
    pub const fn automatic(mut self) -> Self {
        self.unset = Some(Unset::Automatic);
        self
    }

    /// The key belongs to model `model` of the tagged choice `tag` (a
    /// `choice!` key of the same section): giving it while `tag` selects
    /// another model is an error.
    pub const fn when(mut self, tag: &'static str, model: &'static str) -> Self {
        self.when = Some((tag, model));
        self
    }
}

/// How a key's Rust type appears in TOML.
#[derive(Debug, Clone, Copy)]
pub enum Shape {
    /// `f64`: always present.
    Number,
    /// `Option<f64>`: may be unset.
    Optional,
    /// A `choice!` enum: a string.
    Choice,
    /// A section: a table `[path]`.
    Table(&'static SectionSpec),
    /// A list of sections: an array of tables `[[path]]`.
    List(&'static SectionSpec),
    /// `String`: a text (a file name or a built-in name), always present.
    Text,
}

/// One declared key.
#[derive(Debug, Clone, Copy)]
pub struct KeySpec {
    /// Key in its section (the Rust field name).
    pub name: &'static str,
    /// TOML path: `section.key` (`wheelset.bodies.key` for list items).
    pub path: &'static str,
    /// From the Rust type.
    pub shape: Shape,
    /// From the Rust type: the valid strings of a choice (else empty).
    pub choices: &'static [&'static str],
    /// Unit, range, meaning, source.
    pub doc: Doc,
    /// What an unset optional key shows.
    pub unset: Option<Unset>,
    /// `(tag key, model)` of a tagged choice.
    pub when: Option<(&'static str, &'static str)>,
}

impl KeySpec {
    /// Assembles a key from its declaration (used by `section!`).
    pub const fn new(
        name: &'static str,
        path: &'static str,
        shape: Shape,
        choices: &'static [&'static str],
        d: KeyDoc,
    ) -> Self {
        KeySpec {
            name,
            path,
            shape,
            choices,
            doc: d.doc,
            unset: d.unset,
            when: d.when,
        }
    }

    /// The numeric spec of a number key.
    pub fn parameter(&self) -> Option<ParameterSpec> {
        match self.doc {
            Doc::Number {
                unit,
                min,
                max,
                meaning,
                source,
            } => Some(ParameterSpec {
                path: self.path,
                unit,
                min,
                max,
                meaning,
                source,
            }),
            _ => None,
        }
    }

    /// The comment line(s) above the key in the commented file, without
    /// the final newline.
    fn comment_lines(&self) -> String {
        match self.doc {
            Doc::Number {
                unit,
                min,
                max,
                meaning,
                source,
            } => {
                let unit = if unit.is_empty() { "-" } else { unit };
                format!(
                    "# {meaning} [{unit}]; accepted {}..{}; default: {source}",
                    fmt_value(min),
                    fmt_value(max)
                )
            }
            Doc::Comment(text) => text
                .lines()
                .map(|l| format!("# {l}"))
                .collect::<Vec<_>>()
                .join("\n"),
            Doc::Table => String::new(),
        }
    }

    /// Whether the key is in force for the models the section's tags select
    /// (`tags`: `(tag key, selected model)`).
    pub fn selected_by(&self, tags: &[(&str, Option<&str>)]) -> bool {
        match self.when {
            None => true,
            Some((tag, model)) => tags.iter().any(|(t, v)| *t == tag && *v == Some(model)),
        }
    }
}

/// A declared section: a TOML table (or the item of an array of tables).
#[derive(Debug)]
pub struct SectionSpec {
    /// TOML path of the table (`""` for the whole file).
    pub name: &'static str,
    /// One line said about it in the commented file (the whole file: its
    /// header, lines separated by `\n`).
    pub about: &'static str,
    /// Its keys in file order.
    pub keys: &'static [KeySpec],
}

impl SectionSpec {
    /// The key called `name`.
    pub fn key(&self, name: &str) -> Option<&'static KeySpec> {
        self.keys.iter().find(|k| k.name == name)
    }
}

/// Calls `f` on every key of `spec` and of its tables and lists, in file
/// order (a table key before its keys).
pub fn walk(spec: &'static SectionSpec, f: &mut dyn FnMut(&'static KeySpec)) {
    for k in spec.keys {
        f(k);
        if let Shape::Table(s) | Shape::List(s) = k.shape {
            walk(s, f);
        }
    }
}

/// `prefix.name` (just `name` at the top).
pub fn key_path(prefix: &str, name: &str) -> String {
    if prefix.is_empty() {
        name.to_string()
    } else {
        format!("{prefix}.{name}")
    }
}

/// Formats a number so that TOML reads it back as the same `f64`
/// (shortest round-trip representation, always with a decimal point or
/// exponent).
pub(crate) fn toml_number(x: f64) -> String {
    let a = x.abs();
    let s = if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x:?}")
    };
    if s.contains('.') || s.contains('e') || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

/// The commented TOML file being written.
#[derive(Debug, Default)]
pub struct TomlWriter {
    out: String,
    /// Whether key comments are written (off for all but the first item of
    /// a list of tables).
    comments: bool,
}

impl TomlWriter {
    fn line(&mut self, s: &str) {
        self.out.push_str(s);
        self.out.push('\n');
    }

    /// The key's comment (if comments are on) and `name = value`.
    fn key_value(&mut self, key: &KeySpec, value: &str) {
        self.comment(key);
        self.line(&format!("{} = {value}", key.name));
    }

    fn comment(&mut self, key: &KeySpec) {
        if self.comments {
            let c = key.comment_lines();
            if !c.is_empty() {
                self.line(&c);
            }
        }
    }

    /// Runs `f`; if `disabled`, its output is commented out (`# ` before
    /// every line that is not already a comment).
    pub fn disabled_if(&mut self, disabled: bool, f: impl FnOnce(&mut TomlWriter)) {
        if !disabled {
            f(self);
            return;
        }
        let mut inner = TomlWriter {
            out: String::new(),
            comments: self.comments,
        };
        f(&mut inner);
        for l in inner.out.lines() {
            if l.starts_with('#') || l.is_empty() {
                self.line(l);
            } else {
                self.line(&format!("# {l}"));
            }
        }
    }
}

/// The commented TOML file of a top-level section (`about` as its header).
pub fn document<T: Section>(value: &T) -> String {
    let mut w = TomlWriter {
        out: String::new(),
        comments: true,
    };
    for l in T::SPEC.about.lines() {
        w.line(&format!("# {l}"));
    }
    value.write_values("", &mut w);
    w.out
}

/// A declared section (generated by `section!`).
pub trait Section {
    /// Its declaration.
    const SPEC: &'static SectionSpec;

    /// Checks every key against its declared range (tables and lists
    /// included); error paths start with `prefix`.
    ///
    /// # Errors
    /// The first [`ParameterError`] found, in file order.
    fn check_values(&self, prefix: &str) -> Result<(), ParameterError>;

    /// Writes every key (with its comment) to `w`; `prefix` is the TOML path
    /// of this table.
    fn write_values(&self, prefix: &str, w: &mut TomlWriter);
}

/// What a key's Rust type contributes: its shape, how it is checked, how it
/// is written.
pub trait KeyValue {
    /// How the type appears in TOML.
    const SHAPE: Shape;
    /// The valid strings of a choice.
    const CHOICES: &'static [&'static str] = &[];

    /// Checks the value against the declaration `key`; error paths are
    /// `prefix.key`.
    ///
    /// # Errors
    /// [`ParameterError`] naming the key.
    fn check(&self, key: &KeySpec, prefix: &str) -> Result<(), ParameterError>;

    /// Writes the key (`path` = its TOML path).
    fn write(&self, key: &KeySpec, path: &str, w: &mut TomlWriter);

    /// True for an unset optional key (not serialised).
    fn is_unset(&self) -> bool {
        false
    }

    /// The selected model, for a choice key (a tag).
    fn tag(&self) -> Option<&'static str> {
        None
    }
}

fn check_number(x: f64, key: &KeySpec, prefix: &str) -> Result<(), ParameterError> {
    if let Doc::Number { unit, min, max, .. } = key.doc {
        if !(x.is_finite() && (x > 0.0 || min <= 0.0) && x >= min && x <= max) {
            crate::config::check_range(&key_path(prefix, key.name), x, unit, min, max)?;
        }
    }
    Ok(())
}

impl KeyValue for f64 {
    const SHAPE: Shape = Shape::Number;

    fn check(&self, key: &KeySpec, prefix: &str) -> Result<(), ParameterError> {
        check_number(*self, key, prefix)
    }

    fn write(&self, key: &KeySpec, _path: &str, w: &mut TomlWriter) {
        w.key_value(key, &toml_number(*self));
    }
}

impl KeyValue for Option<f64> {
    const SHAPE: Shape = Shape::Optional;

    fn check(&self, key: &KeySpec, prefix: &str) -> Result<(), ParameterError> {
        match self {
            Some(x) => check_number(*x, key, prefix),
            None => Ok(()),
        }
    }

    fn write(&self, key: &KeySpec, _path: &str, w: &mut TomlWriter) {
        match (self, key.unset) {
            (Some(x), _) => w.key_value(key, &toml_number(*x)),
            (None, unset) => {
                w.comment(key);
                let shown = match unset {
                    Some(Unset::Example(x)) => toml_number(x),
                    Some(Unset::Automatic) | None => "(automatic)".to_string(),
                };
                w.line(&format!("# {} = {shown}", key.name));
            }
        }
    }

    fn is_unset(&self) -> bool {
        self.is_none()
    }
}

impl KeyValue for String {
    const SHAPE: Shape = Shape::Text;

    fn check(&self, key: &KeySpec, prefix: &str) -> Result<(), ParameterError> {
        if self.is_empty() {
            return Err(ParameterError::Missing {
                parameter: key_path(prefix, key.name),
                reason: "an empty text".into(),
            });
        }
        Ok(())
    }

    fn write(&self, key: &KeySpec, _path: &str, w: &mut TomlWriter) {
        w.key_value(key, &toml::Value::String(self.clone()).to_string());
    }
}

impl<T: Section> KeyValue for Vec<T> {
    const SHAPE: Shape = Shape::List(T::SPEC);

    fn check(&self, key: &KeySpec, prefix: &str) -> Result<(), ParameterError> {
        let path = key_path(prefix, key.name);
        for (i, item) in self.iter().enumerate() {
            item.check_values(&format!("{path}[{i}]"))?;
        }
        Ok(())
    }

    fn write(&self, key: &KeySpec, path: &str, w: &mut TomlWriter) {
        w.comment(key);
        let comments = w.comments;
        for (i, item) in self.iter().enumerate() {
            w.line(&format!("[[{path}]]"));
            w.comments = comments && i == 0;
            item.write_values(path, w);
        }
        w.comments = comments;
    }
}

/// Writes the header of table `path` (used by `section!`).
pub fn write_table<T: Section>(value: &T, path: &str, w: &mut TomlWriter) {
    w.line("");
    w.line(&format!("[{path}]"));
    if !T::SPEC.about.is_empty() {
        w.line(&format!("# {}", T::SPEC.about));
    }
    value.write_values(path, w);
}

/// Writes a choice key (used by `choice!`).
pub fn write_choice(text: &str, key: &KeySpec, w: &mut TomlWriter) {
    w.key_value(key, &format!("\"{text}\""));
}

/// Declares a configuration section: the struct and everything derived from
/// its keys (see the module documentation).
///
/// ```text
/// section! {
///     /// doc of the struct
///     pub struct TrackParams in "track", about "line written under [track]" {
///         /// doc of the field, unit
///         rail_mass_kg_per_m: f64 = 60.0 => number("kg/m", 1.0, 1e3, "meaning", "source"),
///         ...
///     }
/// }
/// ```
///
/// Forms: `in "path", about "..."` (every key has a default, a file may omit
/// any); `in "path", every key required` (items of an array of tables: no
/// defaults); `(root), about "header"` (the whole file; its fields are the
/// sections, with their `Default`).
macro_rules! section {
    (
        $(#[$meta:meta])*
        pub struct $name:ident in $section:literal, about $about:literal {
            $(
                $(#[$fmeta:meta])*
                $field:ident : $ty:ty = $default:expr => $doc:expr
            ),* $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
        #[serde(default, deny_unknown_fields)]
        pub struct $name {
            $(
                $(#[$fmeta])*
                #[serde(skip_serializing_if = "crate::config::declare::KeyValue::is_unset")]
                pub $field: $ty,
            )*
        }

        impl Default for $name {
            fn default() -> Self {
                $name { $($field: $default,)* }
            }
        }

        $crate::config::declare::section!(@impl $name, $section, $about,
            $($field: $ty => $doc ; concat!($section, ".", stringify!($field))),*);
    };
    (
        $(#[$meta:meta])*
        pub struct $name:ident in $section:literal, every key required {
            $(
                $(#[$fmeta:meta])*
                $field:ident : $ty:ty => $doc:expr
            ),* $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct $name {
            $(
                $(#[$fmeta])*
                #[serde(skip_serializing_if = "crate::config::declare::KeyValue::is_unset")]
                pub $field: $ty,
            )*
        }

        $crate::config::declare::section!(@impl $name, $section, "",
            $($field: $ty => $doc ; concat!($section, ".", stringify!($field))),*);
    };
    (
        $(#[$meta:meta])*
        pub struct $name:ident (root), about $about:literal {
            $(
                $(#[$fmeta:meta])*
                $field:ident : $ty:ty
            ),* $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
        #[serde(default, deny_unknown_fields)]
        pub struct $name {
            $(
                $(#[$fmeta])*
                pub $field: $ty,
            )*
        }

        $crate::config::declare::section!(@impl $name, "", $about,
            $($field: $ty => $crate::config::declare::table() ; stringify!($field)),*);
    };
    (@impl $name:ident, $section:expr, $about:expr,
        $($field:ident : $ty:ty => $doc:expr ; $path:expr),*) => {
        impl $crate::config::declare::Section for $name {
            const SPEC: &'static $crate::config::declare::SectionSpec =
                &$crate::config::declare::SectionSpec {
                    name: $section,
                    about: $about,
                    keys: &[$(
                        $crate::config::declare::KeySpec::new(
                            stringify!($field),
                            $path,
                            <$ty as $crate::config::declare::KeyValue>::SHAPE,
                            <$ty as $crate::config::declare::KeyValue>::CHOICES,
                            $doc,
                        ),
                    )*],
                };

            #[allow(unused_assignments, unused_variables, unused_mut)]
            fn check_values(&self, prefix: &str) -> Result<(), $crate::error::ParameterError> {
                use $crate::config::declare::KeyValue;
                let keys = Self::SPEC.keys;
                let mut i = 0usize;
                $(
                    KeyValue::check(&self.$field, &keys[i], prefix)?;
                    i += 1;
                )*
                Ok(())
            }

            #[allow(unused_assignments, unused_variables, unused_mut)]
            fn write_values(&self, prefix: &str, w: &mut $crate::config::declare::TomlWriter) {
                use $crate::config::declare::KeyValue;
                let keys = Self::SPEC.keys;
                let tags: &[(&str, Option<&'static str>)] =
                    &[$((stringify!($field), KeyValue::tag(&self.$field))),*];
                let mut i = 0usize;
                $(
                    let key = &keys[i];
                    let path = $crate::config::declare::key_path(prefix, key.name);
                    w.disabled_if(!key.selected_by(tags), |w| {
                        KeyValue::write(&self.$field, key, &path, w)
                    });
                    i += 1;
                )*
            }
        }

        impl $crate::config::declare::KeyValue for $name {
            const SHAPE: $crate::config::declare::Shape = $crate::config::declare::Shape::Table(
                <$name as $crate::config::declare::Section>::SPEC,
            );

            fn check(
                &self,
                key: &$crate::config::declare::KeySpec,
                prefix: &str,
            ) -> Result<(), $crate::error::ParameterError> {
                $crate::config::declare::Section::check_values(
                    self,
                    &$crate::config::declare::key_path(prefix, key.name),
                )
            }

            fn write(
                &self,
                _key: &$crate::config::declare::KeySpec,
                path: &str,
                w: &mut $crate::config::declare::TomlWriter,
            ) {
                $crate::config::declare::write_table(self, path, w)
            }
        }
    };
}
pub(crate) use section;

/// Declares a choice: an enum written as one of its strings in TOML. Used
/// as the type of a key; as the tag of a tagged choice, it selects which
/// keys of its section are in force (see [`KeyDoc::when`]).
///
/// ```text
/// choice! {
///     /// doc
///     #[derive(Default)]
///     pub enum Support {
///         /// doc
///         #[default]
///         Continuous = "continuous",
///         Discrete = "discrete",
///     }
/// }
/// ```
///
/// and
///
/// ```text
/// choice! { impl for Engine { Fast = "fast", Direct = "direct" } }
/// ```
///
/// makes an enum declared elsewhere (a physics module) a choice key.
macro_rules! choice {
    // an enum defined in a physics module (which must not know the
    // configuration): its variants and their spellings, listed here once (the
    // match is exhaustive, so a new variant must be added here; a unit test
    // checks the spellings against the enum's serde form)
    (
        impl for $name:ident {
            $($variant:ident = $text:literal),+ $(,)?
        }
    ) => {
        impl $crate::config::declare::KeyValue for $name {
            const SHAPE: $crate::config::declare::Shape = $crate::config::declare::Shape::Choice;
            const CHOICES: &'static [&'static str] = &[$($text),+];

            fn check(
                &self,
                _key: &$crate::config::declare::KeySpec,
                _prefix: &str,
            ) -> Result<(), $crate::error::ParameterError> {
                Ok(())
            }

            fn write(
                &self,
                key: &$crate::config::declare::KeySpec,
                _path: &str,
                w: &mut $crate::config::declare::TomlWriter,
            ) {
                let text = match self {
                    $($name::$variant => $text,)+
                };
                $crate::config::declare::write_choice(text, key, w)
            }

            fn tag(&self) -> Option<&'static str> {
                Some(match self {
                    $($name::$variant => $text,)+
                })
            }
        }
    };
    (
        $(#[$meta:meta])*
        pub enum $name:ident {
            $(
                $(#[$vmeta:meta])*
                $variant:ident = $text:literal
            ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
        pub enum $name {
            $(
                $(#[$vmeta])*
                #[serde(rename = $text)]
                $variant,
            )+
        }

        impl $name {
            /// The TOML spelling.
            pub fn as_str(self) -> &'static str {
                match self {
                    $($name::$variant => $text,)+
                }
            }
        }

        impl $crate::config::declare::KeyValue for $name {
            const SHAPE: $crate::config::declare::Shape = $crate::config::declare::Shape::Choice;
            const CHOICES: &'static [&'static str] = &[$($text),+];

            fn check(
                &self,
                _key: &$crate::config::declare::KeySpec,
                _prefix: &str,
            ) -> Result<(), $crate::error::ParameterError> {
                Ok(())
            }

            fn write(
                &self,
                key: &$crate::config::declare::KeySpec,
                _path: &str,
                w: &mut $crate::config::declare::TomlWriter,
            ) {
                $crate::config::declare::write_choice(self.as_str(), key, w)
            }

            fn tag(&self) -> Option<&'static str> {
                Some(self.as_str())
            }
        }
    };
}
pub(crate) use choice;
