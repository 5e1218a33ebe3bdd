//! The excitation interface serves a non-periodic excitation through the
//! same march: a single cosine bump, analysed as a transient.

use wheelrail::config::Config;
use wheelrail::excitation::{CosineBump, Excitation, HarmonicCorrugation};
use wheelrail::system::System;
use wheelrail::time_domain::{RunSettings, Solver};

/// The response to a bump of 1e-8 m is linear to this (the first
/// non-linear term is quadratic in the height: ~1e-4 of the response at
/// 1e-8 m against the 80 um static compression).
const LINEARITY_TOL: f64 = 2e-3;

fn solver_for<'a>(sys: &'a System, bump: &CosineBump, v: f64) -> Solver<'a> {
    let mut s = RunSettings::from_config(&Config::default());
    s.velocity = v;
    let run = s.resolve_for(sys, bump).expect("settings");
    Solver::new(sys, run).expect("plan")
}

#[test]
fn a_bump_is_a_transient_with_a_linear_small_response() {
    let sys = System::from_config(&Config::default()).unwrap();
    let q0 = sys.contact().static_load();
    let (v, len) = (30.0, 0.05);
    let small = CosineBump::new(1e-8, len, 0.2).unwrap();
    let double = CosineBump::new(2e-8, len, 0.2).unwrap();
    let solver = solver_for(&sys, &small, v);
    let a = solver.run_transient(&small).unwrap();
    let b = solver.run_transient(&double).unwrap();
    // the march reaches the bump and passes it
    assert!(a.history.len() as f64 * a.history.dt > (0.2 + len) / v);
    let (da, db) = (a.stats.q_max - q0, b.stats.q_max - q0);
    assert!(da > 0.0, "a bump raises the force: {da} N");
    assert!((db / da - 2.0).abs() < 2.0 * LINEARITY_TOL, "{db} / {da}");
    // before the bump the force is the static load; long after it, back to it
    let before = (0.2 / v / a.history.dt) as usize - 10;
    let worst = a.history.q[..before]
        .iter()
        .map(|q| (q - q0).abs())
        .fold(0.0, f64::max);
    // the zero-roughness identity holds to rounding (a few ulp of Q0)
    assert!(
        worst <= 16.0 * f64::EPSILON * q0,
        "before the bump: {worst} N"
    );
    let last = *a.history.q.last().unwrap();
    assert!((last - q0).abs() < 1e-3 * da, "{last} vs {q0}");
    assert!(a.stats.q_max_time_s > 0.2 / v);
    assert_eq!(a.stats.loss_of_contact_fraction, 0.0);
    assert!(a.consistency_residual_m < 1e-12);
}

#[test]
fn a_deep_dip_loses_contact_and_stays_finite() {
    let sys = System::from_config(&Config::default()).unwrap();
    let dip = CosineBump::new(-2e-3, 0.1, 0.1).unwrap();
    let solver = solver_for(&sys, &dip, 50.0);
    let r = solver.run_transient(&dip).unwrap();
    assert!(r.history.q.iter().all(|q| q.is_finite()));
    assert!(r.stats.loss_of_contact_fraction > 0.0);
    assert!(r.stats.loss_of_contact_intervals >= 1);
    assert!(r.stats.longest_loss_of_contact_s > 0.0);
    assert_eq!(r.stats.q_min, 0.0);
}

#[test]
fn the_steady_state_analysis_refuses_a_transient() {
    let sys = System::from_config(&Config::default()).unwrap();
    let bump = CosineBump::new(1e-6, 0.05, 0.1).unwrap();
    let solver = solver_for(&sys, &bump, 30.0);
    assert!(solver.run_excitation(&bump).is_err());
    // and a corrugation through the general entry equals the amplitude form
    let mut s = RunSettings::from_config(&Config::default());
    s.duration = Some(0.6);
    let run = s.resolve(&sys).unwrap();
    let solver = Solver::new(&sys, run).unwrap();
    let c = HarmonicCorrugation::new(s.amplitude, s.wavelength).unwrap();
    assert_eq!(c.spatial_period(), Some(s.wavelength));
    let a = solver.run(s.amplitude).unwrap();
    let b = match solver.run_excitation(&c) {
        Ok(b) => b,
        Err(e) => panic!("{e}"),
    };
    assert_eq!(a.history.q, b.history.q);
    assert_eq!(a.summary.q_max_n, b.summary.q_max_n);
}
