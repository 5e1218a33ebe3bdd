//! The registry of cases: its embedded text, the reference data and the
//! regression baselines, the case specification, and the checks that read
//! and expand it.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::cases::Evaluator;
use super::EVALUATORS;
use crate::error::Error;
use crate::system::System;

/// The registry text (validation/registry.toml).
pub const REGISTRY: &str = include_str!("../../validation/registry.toml");
/// The regression baselines (validation/baselines/regression.json).
pub const BASELINES: &str = include_str!("../../validation/baselines/regression.json");
/// Reference data files, by name.
pub const REFERENCE_FILES: &[(&str, &str)] = &[
    (
        "closed_forms.toml",
        include_str!("../../reference-data/closed_forms.toml"),
    ),
    (
        "paper_mazilu_2014.toml",
        include_str!("../../reference-data/paper_mazilu_2014.toml"),
    ),
];

/// The four kinds of case.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Category {
    /// Against a closed form or an identity.
    Verification,
    /// Against a published result.
    Validation,
    /// Frequency domain against time domain.
    CrossValidation,
    /// Against our own earlier output.
    Regression,
}

impl Category {
    /// The registry spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Category::Verification => "verification",
            Category::Validation => "validation",
            Category::CrossValidation => "cross-validation",
            Category::Regression => "regression",
        }
    }
}

/// How `got` is compared with `expected`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Comparison {
    /// `|got - expected| <= tol`.
    #[default]
    Equal,
    /// `got >= expected - tol`.
    AtLeast,
    /// `got <= expected + tol`.
    AtMost,
}

/// A case as written in the registry.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseSpec {
    /// Unique name.
    pub name: String,
    /// Category.
    pub category: Category,
    /// Labels.
    #[serde(default)]
    pub labels: Vec<String>,
    /// What is compared.
    pub quantity: String,
    /// Unit of the quantity.
    pub unit: String,
    /// Evaluator function.
    pub evaluator: String,
    /// Numeric arguments of the evaluator.
    #[serde(default)]
    pub args: BTreeMap<String, f64>,
    /// Expected value.
    #[serde(default)]
    pub expected: Option<f64>,
    /// Expected value from reference-data: `file:key.path[index]`.
    #[serde(default)]
    pub expected_ref: Option<String>,
    /// Expected value from the regression baselines.
    #[serde(default)]
    pub expected_baseline: bool,
    /// Comparison.
    #[serde(default)]
    pub comparison: Comparison,
    /// Relative tolerance.
    #[serde(default)]
    pub rel_tol: Option<f64>,
    /// Absolute tolerance.
    #[serde(default)]
    pub abs_tol: Option<f64>,
    /// Why the tolerance is what it is.
    pub reason: String,
    /// Source of the expected value.
    pub source: String,
    /// Part of the quick subset.
    #[serde(default)]
    pub quick: bool,
    /// Expand into one case per velocity (m/s).
    #[serde(default)]
    pub velocities: Vec<f64>,
    /// The velocities of the quick subset (default: all).
    #[serde(default)]
    pub quick_velocities: Option<Vec<f64>>,
    /// The track support the case applies to (default: any); on another
    /// support the case is skipped with the reason.
    #[serde(default)]
    pub applies_to: Option<Support>,
}

/// The track support a case applies to (`applies_to` of the registry).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Support {
    /// A continuously supported rail (the paper's model, MODEL.md §1-§9).
    Continuous,
    /// A rail on discrete supports (MODEL.md §11).
    Discrete,
}

impl Support {
    /// The support of a system's track.
    pub fn of(system: &System) -> Self {
        if system.track().periodic().is_some() {
            Support::Discrete
        } else {
            Support::Continuous
        }
    }

    pub(super) fn as_str(self) -> &'static str {
        match self {
            Support::Continuous => "continuous",
            Support::Discrete => "discrete",
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RegistryFile {
    case: Vec<CaseSpec>,
}

/// A case ready to run (velocity expansions done).
#[derive(Debug, Clone)]
pub struct Case {
    /// The spec (for expanded cases with `args.velocity` set).
    pub spec: CaseSpec,
    /// The expanded name.
    pub name: String,
}

/// Reads and checks the registry: unique names, a tolerance and a reason on
/// every case, resolvable references, and the registry against the table
/// of evaluators: every case names a known evaluator and every evaluator
/// serves at least one case.
///
/// # Errors
/// [`Error::Config`] naming the first bad case, or the evaluator no case uses.
pub fn registry() -> Result<Vec<CaseSpec>, Error> {
    registry_from(REGISTRY, EVALUATORS)
}

/// [`registry`] for a registry text and an evaluator table.
pub(super) fn registry_from(text: &str, evaluators: &[Evaluator]) -> Result<Vec<CaseSpec>, Error> {
    let file: RegistryFile = toml::from_str(text).map_err(|e| {
        Error::Config(crate::config::toml_error_line(
            "validation/registry.toml",
            text,
            &e,
        ))
    })?;
    let mut table = std::collections::BTreeSet::new();
    for e in evaluators {
        if !table.insert(e.name) {
            return Err(Error::Config(format!(
                "src/validation/cases.rs: evaluator {} is in the table twice",
                e.name
            )));
        }
    }
    let mut names = std::collections::BTreeSet::new();
    for c in &file.case {
        let bad =
            |m: &str| Error::Config(format!("validation/registry.toml: case {}: {m}", c.name));
        if !names.insert(c.name.clone()) {
            return Err(bad("duplicate name"));
        }
        if c.rel_tol.is_none() && c.abs_tol.is_none() {
            return Err(bad("no tolerance"));
        }
        if c.rel_tol.is_some_and(|t| !(t >= 0.0)) || c.abs_tol.is_some_and(|t| !(t >= 0.0)) {
            return Err(bad("negative or NaN tolerance"));
        }
        if c.reason.trim().is_empty() || c.source.trim().is_empty() {
            return Err(bad("every case needs a reason and a source"));
        }
        if !table.contains(c.evaluator.as_str()) {
            return Err(bad(&format!(
                "unknown evaluator {} (not in the table of src/validation/cases.rs)",
                c.evaluator
            )));
        }
        let sources = [
            c.expected.is_some(),
            c.expected_ref.is_some(),
            c.expected_baseline,
        ]
        .iter()
        .filter(|b| **b)
        .count();
        if sources > 1 {
            return Err(bad("more than one expected value"));
        }
        if let Some(r) = &c.expected_ref {
            reference_value(r).map_err(|e| bad(&e.to_string()))?;
        }
        if c.expected_baseline && c.category != Category::Regression {
            return Err(bad("only regression cases compare with baselines"));
        }
        if c.category == Category::Regression && !c.expected_baseline {
            return Err(bad("a regression case compares with its baseline"));
        }
    }
    if let Some(e) = evaluators
        .iter()
        .find(|e| !file.case.iter().any(|c| c.evaluator == e.name))
    {
        return Err(Error::Config(format!(
            "validation/registry.toml: no case uses the evaluator {} of src/validation/cases.rs",
            e.name
        )));
    }
    Ok(file.case)
}

/// Expands the velocity lists; `quick` keeps the quick subset.
pub fn expand(specs: &[CaseSpec], quick: bool) -> Vec<Case> {
    let mut out = Vec::new();
    for s in specs.iter().filter(|s| !quick || s.quick) {
        if s.velocities.is_empty() {
            out.push(Case {
                spec: s.clone(),
                name: s.name.clone(),
            });
        } else {
            let vs = if quick {
                s.quick_velocities
                    .clone()
                    .unwrap_or_else(|| s.velocities.clone())
            } else {
                s.velocities.clone()
            };
            for v in vs {
                let mut sp = s.clone();
                sp.args.insert("velocity".into(), v);
                out.push(Case {
                    name: format!("{}_v{}", s.name, v),
                    spec: sp,
                });
            }
        }
    }
    out
}

/// A value of reference-data: `file:dotted.key[index]`.
///
/// # Errors
/// [`Error::Config`] if the file, key or index does not exist.
pub fn reference_value(r: &str) -> Result<f64, Error> {
    let bad = || Error::Config(format!("reference {r}: not found"));
    let (file, path) = r.split_once(':').ok_or_else(bad)?;
    let text = REFERENCE_FILES
        .iter()
        .find(|(n, _)| *n == file)
        .map(|(_, t)| *t)
        .ok_or_else(bad)?;
    let table: toml::Table = toml::from_str(text).map_err(|_| bad())?;
    let (keys, index) = match path.split_once('[') {
        Some((k, i)) => (
            k,
            Some(
                i.trim_end_matches(']')
                    .parse::<usize>()
                    .map_err(|_| bad())?,
            ),
        ),
        None => (path, None),
    };
    let mut v: &toml::Value = table
        .get(keys.split('.').next().ok_or_else(bad)?)
        .ok_or_else(bad)?;
    for k in keys.split('.').skip(1) {
        v = v.get(k).ok_or_else(bad)?;
    }
    if let Some(i) = index {
        v = v.as_array().and_then(|a| a.get(i)).ok_or_else(bad)?;
    }
    v.as_float()
        .or_else(|| v.as_integer().map(|i| i as f64))
        .ok_or_else(bad)
}

/// The regression baselines.
///
/// # Errors
/// [`Error::Config`] if the embedded file is not valid JSON.
pub fn baselines() -> Result<BTreeMap<String, f64>, Error> {
    serde_json::from_str(BASELINES)
        .map_err(|e| Error::Config(format!("validation/baselines/regression.json: {e}")))
}
