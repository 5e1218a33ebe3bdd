//! Velocity sweeps (the paper's Fig. 3), velocity-wavelength maps, their
//! headline numbers and their stored points.
//!
//! Every point (a velocity, or a velocity and a wavelength) is an
//! independent run (its own track Green's function and convolution plan),
//! computed in parallel with rayon; the results do not depend on the number
//! of threads. A callback sees each result as soon as it is finished, so a
//! caller can write it out at once ([`PointStore`]).

pub mod map;
mod store;
mod tables;

pub use store::PointStore;
pub use tables::{fig2_csv, sweep_csv, Fig2Row, SweepRow};

use std::collections::HashSet;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{fmt_value, Error, ParameterError};
use crate::frequency::{linear_response, LinearResponse};
use crate::system::System;
use crate::time_domain::{ResolvedRun, RunResult, RunSettings, RunSummary, Solver};

/// One point of a sweep or a map: the non-linear run and the linear
/// prediction.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct SweepPoint {
    /// The time-domain summary (keys of `run --json`).
    pub summary: RunSummary,
    /// The frequency-domain prediction at the same velocity.
    pub linear: LinearResponse,
}

/// Where a point lies: a velocity of a sweep (the wavelength of the
/// settings), or a velocity and a wavelength of a map.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PointKey {
    /// Velocity, m/s.
    pub velocity_m_per_s: f64,
    /// Corrugation wavelength, m (`None`: the one of the run settings).
    pub wavelength_m: Option<f64>,
}

/// Two velocities closer than this, m/s, are the same point (the grids
/// round their velocities to 1e-9 m/s).
const SAME_VELOCITY_M_PER_S: f64 = 1e-9;
/// Two wavelengths closer than this, m, are the same point (the grids round
/// their wavelengths to 1e-9 m).
const SAME_WAVELENGTH_M: f64 = 1e-12;

impl PointKey {
    /// The point of a sweep at velocity `v` (m/s).
    pub fn velocity(v: f64) -> Self {
        PointKey {
            velocity_m_per_s: v,
            wavelength_m: None,
        }
    }

    /// The point of a map at velocity `v` (m/s) and wavelength `lambda` (m).
    pub fn cell(v: f64, lambda: f64) -> Self {
        PointKey {
            velocity_m_per_s: v,
            wavelength_m: Some(lambda),
        }
    }

    /// The settings of this point: `base` at its velocity (and wavelength).
    pub fn settings(&self, base: &RunSettings) -> RunSettings {
        let mut s = base.clone();
        s.velocity = self.velocity_m_per_s;
        if let Some(l) = self.wavelength_m {
            s.wavelength = l;
        }
        s
    }

    /// The name of its file in a [`PointStore`]: `v0084.0000.json` for a
    /// sweep, `v0084.0000-l0.0800000.json` for a map (velocities to 1e-4 m/s,
    /// wavelengths to 1e-7 m).
    pub fn file_name(&self) -> String {
        match self.wavelength_m {
            None => format!("v{:010.4}.json", self.velocity_m_per_s),
            Some(l) => format!("v{:010.4}-l{:09.7}.json", self.velocity_m_per_s, l),
        }
    }

    /// True if `p` was computed at this point.
    pub fn holds(&self, p: &SweepPoint) -> bool {
        (p.summary.velocity_m_per_s - self.velocity_m_per_s).abs() <= SAME_VELOCITY_M_PER_S
            && self
                .wavelength_m
                .is_none_or(|l| (p.summary.wavelength_m - l).abs() <= SAME_WAVELENGTH_M)
    }

    /// The key of a computed point, of the same kind as `self`.
    pub fn of(&self, p: &SweepPoint) -> Self {
        PointKey {
            velocity_m_per_s: p.summary.velocity_m_per_s,
            wavelength_m: self.wavelength_m.map(|_| p.summary.wavelength_m),
        }
    }
}

impl std::fmt::Display for PointKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "V = {} m/s", self.velocity_m_per_s)?;
        if let Some(l) = self.wavelength_m {
            write!(f, ", lambda = {} mm", (l * 1e12).round() / 1e9)?;
        }
        Ok(())
    }
}

/// Runs one velocity of a sweep.
///
/// # Errors
/// As [`RunSettings::resolve`], [`Solver::new`], [`Solver::run`].
pub fn run_point(
    system: &System,
    base: &RunSettings,
    v: f64,
) -> Result<(SweepPoint, RunResult), Error> {
    run_point_at(system, base, &PointKey::velocity(v))
}

/// Runs one point of a sweep or a map.
///
/// # Errors
/// As [`RunSettings::resolve`], [`Solver::new`], [`Solver::run`].
pub fn run_point_at(
    system: &System,
    base: &RunSettings,
    key: &PointKey,
) -> Result<(SweepPoint, RunResult), Error> {
    run_point_and_companions(system, base, key, None)
}

/// [`run_point_at`] with the companion runs at the point, on its solver.
fn run_point_and_companions(
    system: &System,
    base: &RunSettings,
    key: &PointKey,
    companions: Option<&Companions>,
) -> Result<(SweepPoint, RunResult), Error> {
    let s = key.settings(base);
    let point = || -> Result<_, Error> {
        let resolved = s.resolve(system)?;
        let solver = Solver::new(system, resolved)?;
        let result = solver.run(s.amplitude)?;
        let linear = linear_response(system, s.velocity, s.amplitude, s.wavelength)?;
        if let Some(c) = companions {
            c.at_point(system, &s, &resolved, &solver, &result);
        }
        Ok((result, linear))
    };
    let (result, linear) = point().map_err(crate::config::keyed)?;
    Ok((
        SweepPoint {
            summary: result.summary.clone(),
            linear,
        },
        result,
    ))
}

/// Further runs a caller wants at some points of a sweep, computed by the
/// point's own job with its solver (the track kernel and plan do not depend
/// on the amplitude), so that they cost no second setup: runs at other
/// corrugation amplitudes at given velocities, and the run with the largest
/// `Q_max` kept with its history (the sweep's critical velocity, Fig. 2).
/// Each run is what [`run_point`] computes for its velocity and amplitude.
#[derive(Debug, Default)]
pub struct Companions {
    /// `(amplitude m, velocity m/s)` of the extra runs; a velocity matches a
    /// point of the sweep only if it is the same number.
    pub runs: Vec<(f64, f64)>,
    /// Keep the run with the largest `Q_max` (ties: the larger velocity,
    /// as [`headline`] picks) with its history.
    pub keep_largest: bool,
    found: std::sync::Mutex<CompanionRuns>,
}

/// What [`Companions`] collected.
#[derive(Debug, Default)]
pub struct CompanionRuns {
    /// `(amplitude m, velocity m/s, point)` of the extra runs that finished.
    pub small: Vec<(f64, f64, SweepPoint)>,
    /// The run with the largest `Q_max` of the points computed.
    pub largest: Option<RunResult>,
}

impl Companions {
    /// Extra runs `runs` (`(amplitude m, velocity m/s)`), and the largest
    /// run kept if `keep_largest`.
    pub fn new(runs: Vec<(f64, f64)>, keep_largest: bool) -> Self {
        Companions {
            runs,
            keep_largest,
            found: std::sync::Mutex::new(CompanionRuns::default()),
        }
    }

    /// The runs collected so far.
    pub fn take(&self) -> CompanionRuns {
        let mut g = self.found.lock().unwrap_or_else(|p| p.into_inner());
        std::mem::take(&mut *g)
    }

    /// The extra runs at the point `key` with the solver of its run
    /// (`resolved`), and the point's run kept if it is the largest so far.
    fn at_point(
        &self,
        system: &System,
        settings: &RunSettings,
        resolved: &ResolvedRun,
        solver: &Solver,
        result: &RunResult,
    ) {
        let mut small = Vec::new();
        for &(a, v) in &self.runs {
            if v != settings.velocity {
                continue;
            }
            let run = || -> Result<SweepPoint, Error> {
                let mut s = settings.clone();
                s.amplitude = a;
                let r = s.resolve(system)?;
                let summary = if (ResolvedRun {
                    amplitude: a,
                    ..*resolved
                }) == r
                {
                    solver.run(a)?.summary
                } else {
                    Solver::new(system, r)?.run(a)?.summary
                };
                Ok(SweepPoint {
                    linear: linear_response(system, v, a, s.wavelength)?,
                    summary,
                })
            };
            // a failed extra run is left out: its consumer runs it again
            if let Ok(p) = run() {
                small.push((a, v, p));
            }
        }
        let mut g = self.found.lock().unwrap_or_else(|p| p.into_inner());
        g.small.extend(small);
        if self.keep_largest {
            let key = |r: &RunResult| (r.summary.q_max_n, r.summary.velocity_m_per_s);
            let larger = g.largest.as_ref().is_none_or(|b| {
                let (q, v) = (key(result), key(b));
                q.0.total_cmp(&v.0).then(q.1.total_cmp(&v.1)).is_gt()
            });
            if larger {
                g.largest = Some(result.clone());
            }
        }
    }
}

/// Runs one point of a sweep or a map, and the companion runs at it.
///
/// # Errors
/// As [`run_point_at`].
pub fn run_point_with(
    system: &System,
    base: &RunSettings,
    key: &PointKey,
    companions: Option<&Companions>,
) -> Result<SweepPoint, Error> {
    run_point_and_companions(system, base, key, companions).map(|(p, _)| p)
}

/// Runs every velocity (in parallel); `on_done(index, result)` is called as
/// each finishes (from worker threads). Results are returned in the order of
/// `velocities`; a failed velocity is an `Err` in its slot and does not stop
/// the others.
pub fn run_sweep<F>(
    system: &System,
    base: &RunSettings,
    velocities: &[f64],
    on_done: F,
) -> Vec<Result<SweepPoint, Error>>
where
    F: Fn(usize, &Result<SweepPoint, Error>) + Sync,
{
    let keys: Vec<PointKey> = velocities.iter().map(|&v| PointKey::velocity(v)).collect();
    run_points(system, base, &keys, on_done)
}

/// Runs every point (in parallel), as [`run_sweep`] does for velocities.
pub fn run_points<F>(
    system: &System,
    base: &RunSettings,
    keys: &[PointKey],
    on_done: F,
) -> Vec<Result<SweepPoint, Error>>
where
    F: Fn(usize, &Result<SweepPoint, Error>) + Sync,
{
    run_points_with(system, base, keys, None, on_done)
}

/// [`run_points`] with the companion runs at each point.
pub fn run_points_with<F>(
    system: &System,
    base: &RunSettings,
    keys: &[PointKey],
    companions: Option<&Companions>,
    on_done: F,
) -> Vec<Result<SweepPoint, Error>>
where
    F: Fn(usize, &Result<SweepPoint, Error>) + Sync,
{
    keys.par_iter()
        .enumerate()
        .map(|(i, k)| {
            let r = run_point_with(system, base, k, companions);
            on_done(i, &r);
            r
        })
        .collect()
}

/// The values `from, from + step, ...` up to `to` (included when it is on
/// the grid to within 1e-9 of a step), each rounded to 1e-9 of its unit: the
/// arithmetic of [`crate::config::sweep_velocities`] for any axis.
///
/// ```
/// let l = wheelrail::study::grid_axis("--wavelength", "m", 0.02, 0.2, 0.005, 1000).unwrap();
/// assert_eq!((l.len(), l[1], l[36]), (37, 0.025, 0.2));
/// ```
///
/// # Errors
/// [`ParameterError`] naming `parameter`: a bound or the step not finite,
/// a step not positive, `to < from`, more than `max_points` values.
pub fn grid_axis(
    parameter: &str,
    unit: &'static str,
    from: f64,
    to: f64,
    step: f64,
    max_points: usize,
) -> Result<Vec<f64>, ParameterError> {
    for v in [from, to, step] {
        if !v.is_finite() {
            return Err(ParameterError::NotFinite {
                parameter: parameter.into(),
                value: v,
                unit,
            });
        }
    }
    if step <= 0.0 {
        return Err(ParameterError::Inconsistent {
            parameter: parameter.into(),
            reason: format!("the step {} {unit} must be > 0", fmt_value(step)),
        });
    }
    if to < from {
        return Err(ParameterError::Inconsistent {
            parameter: parameter.into(),
            reason: format!(
                "the grid ends at {} {unit}, below its start {} {unit}",
                fmt_value(to),
                fmt_value(from)
            ),
        });
    }
    let n = ((to - from) / step + 1e-9).floor();
    if !(n < max_points as f64) {
        return Err(ParameterError::Inconsistent {
            parameter: parameter.into(),
            reason: format!(
                "{} {unit} to {} {unit} in steps of {} {unit} gives more than {max_points} values",
                fmt_value(from),
                fmt_value(to),
                fmt_value(step)
            ),
        });
    }
    Ok((0..=n as usize)
        .map(|i| ((from + step * i as f64) * 1e9).round() / 1e9)
        .collect())
}

/// One share of the points of a sweep or a map: shard `k` of `n` (1-based)
/// takes every `n`-th point of the sorted list, starting with the `k`-th, so
/// the shares are disjoint, cover every point and cost about the same.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    k: usize,
    n: usize,
}

impl Shard {
    /// Shard `k` of `n`.
    ///
    /// # Errors
    /// [`ParameterError::Inconsistent`] (parameter `--shard`) unless
    /// `1 <= k <= n`.
    pub fn new(k: usize, n: usize) -> Result<Self, ParameterError> {
        if k == 0 || k > n {
            return Err(ParameterError::Inconsistent {
                parameter: "--shard".into(),
                reason: format!("{k}/{n} must be K/N with 1 <= K <= N"),
            });
        }
        Ok(Shard { k, n })
    }

    /// `K`.
    pub fn index(&self) -> usize {
        self.k
    }

    /// `N`.
    pub fn count(&self) -> usize {
        self.n
    }

    /// This shard's items of the sorted list `items`.
    pub fn share<T: Clone>(&self, items: &[T]) -> Vec<T> {
        items
            .iter()
            .skip(self.k - 1)
            .step_by(self.n)
            .cloned()
            .collect()
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}

/// The headline numbers of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SweepHeadline {
    /// Velocity of the largest `Q_max` on the grid, m/s.
    pub critical_velocity_m_per_s: f64,
    /// The same refined by the parabola through the grid maximum and its
    /// neighbours, m/s.
    pub critical_velocity_refined_m_per_s: f64,
    /// `Q_max` there, N.
    pub q_max_n: f64,
    /// `Q_min` there, N.
    pub q_min_n: f64,
    /// Asymmetry ratio there.
    pub asymmetry: f64,
    /// Velocity of the largest asymmetry ratio, m/s.
    pub max_asymmetry_velocity_m_per_s: f64,
    /// The largest asymmetry ratio.
    pub max_asymmetry: f64,
}

/// Headline numbers from the finished points of a sweep (`None` if no point
/// finished).
pub fn headline(points: &[&SweepPoint]) -> Option<SweepHeadline> {
    let (imax, best) = points
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.summary.q_max_n.total_cmp(&b.1.summary.q_max_n))?;
    let (_, asym) = points
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.summary.asymmetry.total_cmp(&b.1.summary.asymmetry))?;
    let v = |i: usize| points[i].summary.velocity_m_per_s;
    let q = |i: usize| points[i].summary.q_max_n;
    let refined = if imax > 0 && imax + 1 < points.len() {
        let (x0, x1, x2) = (v(imax - 1), v(imax), v(imax + 1));
        let (y0, y1, y2) = (q(imax - 1), q(imax), q(imax + 1));
        let d = (x0 - x1) * (x0 - x2) * (x1 - x2);
        let a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / d;
        let b = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / d;
        if a < 0.0 {
            (-b / (2.0 * a)).clamp(x0, x2)
        } else {
            x1
        }
    } else {
        v(imax)
    };
    Some(SweepHeadline {
        critical_velocity_m_per_s: best.summary.velocity_m_per_s,
        critical_velocity_refined_m_per_s: refined,
        q_max_n: best.summary.q_max_n,
        q_min_n: best.summary.q_min_n,
        asymmetry: best.summary.asymmetry,
        max_asymmetry_velocity_m_per_s: asym.summary.velocity_m_per_s,
        max_asymmetry: asym.summary.asymmetry,
    })
}

#[cfg(test)]
mod tests {
    use super::store::{fingerprint_of, inputs_json};
    use super::*;
    use crate::config::{Config, Engine};

    /// Every leaf of a JSON value, as a path of object keys and indices.
    fn leaves(v: &serde_json::Value, path: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
        match v {
            serde_json::Value::Object(m) => {
                for (k, x) in m {
                    path.push(k.clone());
                    leaves(x, path, out);
                    path.pop();
                }
            }
            serde_json::Value::Array(a) => {
                for (i, x) in a.iter().enumerate() {
                    path.push(i.to_string());
                    leaves(x, path, out);
                    path.pop();
                }
            }
            _ => out.push(path.clone()),
        }
    }

    fn leaf_mut<'a>(v: &'a mut serde_json::Value, path: &[String]) -> &'a mut serde_json::Value {
        path.iter().fold(v, |v, k| match v {
            serde_json::Value::Array(a) => &mut a[k.parse::<usize>().unwrap()],
            other => &mut other[k.as_str()],
        })
    }

    /// A different value of the same kind.
    fn changed(v: &serde_json::Value) -> serde_json::Value {
        match v {
            serde_json::Value::Number(n) => serde_json::json!(n.as_f64().unwrap() * 1.5 + 1.0),
            serde_json::Value::String(s) => serde_json::json!(format!("{s}x")),
            serde_json::Value::Bool(b) => serde_json::json!(!b),
            _ => serde_json::json!(1.0),
        }
    }

    #[test]
    fn every_input_field_changes_the_fingerprint() {
        let cfg = Config::default();
        let mut base = RunSettings::from_config(&cfg);
        base.time_step = Some(1e-6);
        let inputs = inputs_json(&cfg, &base);
        let reference = fingerprint_of(&inputs);
        let mut paths = Vec::new();
        leaves(&inputs, &mut Vec::new(), &mut paths);
        // every field of the run settings is an input: enumerate them
        // through their serialised form, so that a field added later is
        // covered without touching this test
        let settings: Vec<String> = match serde_json::to_value(&base).unwrap() {
            serde_json::Value::Object(m) => m.keys().cloned().collect(),
            other => panic!("{other}"),
        };
        assert!(settings.len() >= 7, "{settings:?}");
        for f in &settings {
            assert!(
                paths.iter().any(|p| p[0] == "settings" && &p[1] == f),
                "settings.{f} is not an input"
            );
        }
        assert!(paths.iter().any(|p| p[0] == "version"));
        assert!(paths.iter().filter(|p| p[0] == "config").count() >= 40);
        for p in &paths {
            let mut other = inputs.clone();
            let leaf = leaf_mut(&mut other, p);
            *leaf = changed(leaf);
            assert_ne!(fingerprint_of(&other), reference, "{p:?}");
        }
    }

    #[test]
    fn two_settings_differing_in_one_field_have_different_stores() {
        let dir = std::env::temp_dir().join(format!("wheelrail-fp-{}", std::process::id()));
        let cfg = Config::default();
        let base = RunSettings::from_config(&cfg);
        let fp = |c: &Config, s: &RunSettings| {
            PointStore::new(&dir, c, s)
                .unwrap()
                .fingerprint()
                .to_string()
        };
        let reference = fp(&cfg, &base);
        assert_eq!(fp(&cfg, &base.clone()), reference, "deterministic");
        let variants = [
            RunSettings {
                engine: Engine::Direct,
                ..base.clone()
            },
            RunSettings {
                time_step: Some(1e-6),
                ..base.clone()
            },
            RunSettings {
                duration: Some(1.0),
                ..base.clone()
            },
            RunSettings {
                steady_state_tolerance: 1e-7,
                ..base.clone()
            },
            RunSettings {
                amplitude: 1e-7,
                ..base.clone()
            },
            RunSettings {
                wavelength: 0.05,
                ..base.clone()
            },
            RunSettings {
                velocity: 50.0,
                ..base.clone()
            },
        ];
        for s in &variants {
            assert_ne!(fp(&cfg, s), reference, "{s:?}");
        }
        let mut c = cfg.clone();
        c.track.pad_stiffness_n_per_m2 *= 1.0 + f64::EPSILON;
        assert_ne!(fp(&c, &base), reference);
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// The `sweep.csv` writer before serde + csv, kept as the reference of the bytes.
    fn hand_written_sweep_csv(points: &[&SweepPoint]) -> String {
        let mut s = String::from(
            "velocity_m_per_s,excitation_frequency_hz,q_max_n,q_min_n,asymmetry,dynamic_force_amplitude_n,loss_of_contact_fraction,\
z_wheel_mean_m,z_wheel_amplitude_m,z_rail_mean_m,z_rail_amplitude_m,wheel_rail_phase_deg,\
fd_force_per_roughness_n_per_m,fd_force_amplitude_n,fd_q_max_n,fd_q_min_n,fd_wheel_amplitude_m,fd_rail_amplitude_m,fd_wheel_rail_phase_deg\n",
        );
        for p in points {
            let (a, l) = (&p.summary, &p.linear);
            let row = [
                a.velocity_m_per_s,
                a.excitation_frequency_hz,
                a.q_max_n,
                a.q_min_n,
                a.asymmetry,
                a.dynamic_force_amplitude_n,
                a.loss_of_contact_fraction,
                a.z_wheel_mean_m,
                a.z_wheel_amplitude_m,
                a.z_rail_mean_m,
                a.z_rail_amplitude_m,
                a.wheel_rail_phase_deg,
                l.force_per_roughness_n_per_m,
                l.force_amplitude_n,
                l.q_max_n,
                l.q_min_n,
                l.wheel_amplitude_m,
                l.rail_amplitude_m,
                l.wheel_rail_phase_deg,
            ];
            let cells: Vec<String> = row.iter().map(|x| format!("{x:e}")).collect();
            s.push_str(&cells.join(","));
            s.push('\n');
        }
        s
    }

    /// The `fig2_time_history.csv` writer before serde + csv.
    fn hand_written_fig2_csv(r: &RunResult, cycles: f64, delta0: f64, rail_static: f64) -> String {
        let h = &r.history;
        let period = 1.0 / r.summary.excitation_frequency_hz;
        let t_end = (h.len() - 1) as f64 * h.dt;
        let i0 = ((t_end - cycles * period) / h.dt).ceil().max(0.0) as usize;
        let mut s = String::from("t_s,x_m,roughness_m,z_wheel_m,z_rail_m,q_n,z_wheel_from_unloaded_m,z_rail_from_unloaded_m\n");
        for i in i0..h.len() {
            let t = h.t(i);
            let zr_u = h.z_rail[i] + rail_static;
            let zw_u = h.z_wheel[i] + rail_static + delta0;
            let cells = [
                t,
                h.velocity * t,
                h.roughness[i],
                h.z_wheel[i],
                h.z_rail[i],
                h.q[i],
                zw_u,
                zr_u,
            ];
            let cells: Vec<String> = cells.iter().map(|x| format!("{x:e}")).collect();
            s.push_str(&cells.join(","));
            s.push('\n');
        }
        s
    }

    #[test]
    fn sweep_and_fig2_tables_are_the_bytes_of_the_hand_written_writers() {
        let mut cfg = Config::default();
        cfg.solver.duration_s = Some(1.0);
        let system = System::from_config(&cfg).unwrap();
        let base = RunSettings::from_config(&cfg);
        let (p, r) = run_point(&system, &base, 80.0).unwrap();
        let (q, _) = run_point_at(&system, &base, &PointKey::cell(70.0, 0.05)).unwrap();
        assert_eq!(
            (q.summary.velocity_m_per_s, q.summary.wavelength_m),
            (70.0, 0.05)
        );
        let pts = [&p, &q];
        assert_eq!(sweep_csv(&pts).unwrap(), hand_written_sweep_csv(&pts));
        assert_eq!(sweep_csv(&[]).unwrap(), hand_written_sweep_csv(&[]));
        let (d0, rs) = (8.2e-5, 3.1e-4);
        assert_eq!(
            fig2_csv(&r, 10.0, d0, rs).unwrap(),
            hand_written_fig2_csv(&r, 10.0, d0, rs)
        );
    }

    #[test]
    fn grid_axes_shards_and_point_names() {
        let l = grid_axis("--wavelength", "m", 0.02, 0.2, 0.005, 1000).unwrap();
        assert_eq!(l.len(), 37);
        assert_eq!((l[0], l[7], l[36]), (0.02, 0.055, 0.2));
        // the same arithmetic as the sweep's velocities
        let v = grid_axis("--velocity", "m/s", 10.0, 100.0, 0.7, 1000).unwrap();
        assert_eq!(
            v,
            crate::config::sweep_velocities(10.0, 100.0, 0.7).unwrap()
        );
        for (from, to, step, needle) in [
            (1.0, 0.5, 0.1, "below its start"),
            (0.0, 1.0, 0.0, "must be > 0"),
            (0.0, 1.0, -1.0, "must be > 0"),
            (0.0, f64::NAN, 1.0, "not a finite number"),
            (0.0, 1.0, 1e-6, "more than 1000 values"),
        ] {
            let e = grid_axis("--x", "m", from, to, step, 1000).unwrap_err();
            assert!(
                e.to_string().starts_with("--x") && e.to_string().contains(needle),
                "{e}"
            );
        }
        // shards: disjoint, together every point once, in order, balanced
        let items: Vec<usize> = (0..10).collect();
        for n in 1..=12 {
            let mut all: Vec<usize> = Vec::new();
            for k in 1..=n {
                let s = Shard::new(k, n).unwrap().share(&items);
                assert!(s.len() <= items.len().div_ceil(n) && s.len() >= items.len() / n);
                all.extend(s);
            }
            all.sort();
            assert_eq!(all, items, "N = {n}");
        }
        assert_eq!(Shard::new(2, 3).unwrap().share(&items), vec![1, 4, 7]);
        assert!(
            Shard::new(0, 3).is_err() && Shard::new(4, 3).is_err() && Shard::new(1, 0).is_err()
        );
        // a sweep's point files keep their names; a map's add the wavelength
        assert_eq!(PointKey::velocity(84.0).file_name(), "v00084.0000.json");
        assert_eq!(
            PointKey::cell(84.0, 0.08).file_name(),
            "v00084.0000-l0.0800000.json"
        );
        assert_eq!(
            PointKey::cell(84.5, 0.0125).to_string(),
            "V = 84.5 m/s, lambda = 12.5 mm"
        );
    }

    #[test]
    fn a_store_keeps_the_points_of_its_key_and_only_its_own_temporaries() {
        let dir = std::env::temp_dir().join(format!("wheelrail-store-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let mut cfg = Config::default();
        cfg.solver.duration_s = Some(1.0);
        let system = System::from_config(&cfg).unwrap();
        let base = RunSettings::from_config(&cfg);
        let store = PointStore::new(&dir, &cfg, &base).unwrap();
        let key = PointKey::cell(80.0, 0.06);
        let (p, _) = run_point_at(&system, &base, &key).unwrap();
        store.save_key(&key, &p).unwrap();
        assert_eq!(store.load_key(&key), Some(p.clone()));
        assert_eq!(
            store.stored_inputs(&key).as_deref(),
            Some(store.fingerprint())
        );
        // another wavelength is another point; another amplitude other inputs
        assert_eq!(store.load_key(&PointKey::cell(80.0, 0.07)), None);
        let mut other = cfg.clone();
        other.excitation.amplitude_m = 2e-5;
        let foreign = PointStore::new(&dir, &other, &RunSettings::from_config(&other)).unwrap();
        assert_eq!(foreign.load_key(&key), None);
        assert_eq!(
            foreign.stored_inputs(&key).as_deref(),
            Some(store.fingerprint())
        );
        // temporaries: those of the keys named go, the others stay
        let mine = dir.join(format!(".{}.tmp-7", key.file_name()));
        let theirs = dir.join(format!(".{}.tmp-7", PointKey::cell(90.0, 0.06).file_name()));
        std::fs::write(&mine, b"{").unwrap();
        std::fs::write(&theirs, b"{").unwrap();
        store.remove_temporaries(&[key]);
        assert!(!mine.exists() && theirs.exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
