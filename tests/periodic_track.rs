//! The time domain on the discretely supported track (docs/model.md §11.4,
//! §11.5): kernel identities, the limit of a dense support spacing, the
//! harmonic-count rules. The cross-validation of the march against the
//! frequency domain with sidebands and against the harmonic balance is in
//! the registry (`periodic_*` cases, run by tests/validation.rs).

use std::f64::consts::PI;

use wheelrail::config::Config;
use wheelrail::green::periodic::HarmonicsEvaluation;
use wheelrail::green::{GreenOptions, PeriodicGreen};
use wheelrail::system::System;
use wheelrail::time_domain::RunSettings;
use wheelrail::Error;

/// The kernels' weights sum to their static gain: `sum_k w^p_k =
/// alpha_p(0, V)` once the kernels have decayed within the run (the
/// spectrum at `W = 0`); limited by the tail tolerance (1e-6 of the peak
/// weight, spread over the kernel's ringing) and the harmonics' quadrature.
const STATIC_GAIN_REL: f64 = 1e-6;

#[test]
fn kernel_weights_sum_to_the_quasi_static_harmonics() {
    let sys = System::from_config(&Config::preset("slab-discrete").unwrap()).unwrap();
    let (dt, n, m) = (4e-5, 20_000, 2);
    let g = PeriodicGreen::new(sys.track(), 40.0, dt, n, m, &GreenOptions::default()).unwrap();
    let a0 = g.quasi_static()[m].norm();
    for p in -(m as i64)..=(m as i64) {
        let s: num_complex::Complex64 = g.weights(p).iter().sum();
        let e = (s - g.quasi_static()[(p + m as i64) as usize]).norm() / a0;
        assert!(e <= STATIC_GAIN_REL, "p = {p}: {e:e}");
    }
    // g_0 is real
    assert!(g.weights(0).iter().all(|w| w.im == 0.0));
}

/// The kernels from the grid evaluation of the harmonics (warm-started
/// quadratures) and from one quadrature per frequency (the reference) may
/// differ by the quadrature's error (3.5e-7 of `alpha_0` measured, 1e-5
/// estimated) and by the high-frequency interpolant's
/// (`PERIODIC_INTERPOLATION_TOLERANCE` = 1e-5 of `alpha_0`); as weights, at
/// most this fraction of the largest weight of `g_0` (measured: see the
/// test's message).
const GRID_KERNEL_REL: f64 = 1e-5;

/// The grid and the per-frequency evaluation give the same kernels within
/// [`GRID_KERNEL_REL`], on the run's own time step and length at 84 m/s,
/// `M = 8`, on `slab-discrete`; the grid is faster.
#[test]
fn grid_kernels_agree_with_the_per_frequency_kernels() {
    let mut cfg = Config::preset("slab-discrete").unwrap();
    cfg.solver.track_harmonics = Some(8.0);
    let sys = System::from_config(&cfg).unwrap();
    let run = RunSettings::from_config(&cfg).resolve(&sys).unwrap();
    let m = 8;
    let build = |how| {
        let t = std::time::Instant::now();
        let g = PeriodicGreen::with_evaluation(
            sys.track(),
            run.velocity,
            run.dt,
            run.steps,
            m,
            &GreenOptions::default(),
            how,
        )
        .unwrap();
        (g, t.elapsed().as_secs_f64())
    };
    let (grid, t_grid) = build(HarmonicsEvaluation::Grid);
    let (reference, t_ref) = build(HarmonicsEvaluation::PerFrequency);
    let peak = reference
        .weights(0)
        .iter()
        .map(|w| w.norm())
        .fold(0.0, f64::max);
    let mut worst: f64 = 0.0;
    for p in -(m as i64)..=(m as i64) {
        // over the longer support (each is zero beyond its own)
        let (a, b) = (grid.weights(p), reference.weights(p));
        let zero = num_complex::Complex64::new(0.0, 0.0);
        for i in 0..a.len().max(b.len()) {
            let d = a.get(i).unwrap_or(&zero) - b.get(i).unwrap_or(&zero);
            worst = worst.max(d.norm() / peak);
        }
    }
    eprintln!(
        "grid vs per-frequency kernels: {worst:e} of the peak weight; grid {t_grid:.3} s \
         ({} evaluations), per frequency {t_ref:.3} s ({})",
        grid.diagnostics().harmonic_evaluations,
        reference.diagnostics().harmonic_evaluations
    );
    assert!(worst <= GRID_KERNEL_REL, "{worst:e}");
    assert!(worst > 0.0, "the two evaluations are not independent");
    assert_eq!(grid.weights(0).len(), reference.weights(0).len());
}

/// The kernels from the checked tables of the harmonics (the default,
/// `HarmonicsEvaluation::Table`) and from one quadrature per frequency may
/// differ by the tables' tolerances (1e-5 of `max_p |alpha_p|` in the
/// exact band, 1e-6 above it) and the quadrature's error (about 1e-6); as
/// weights, at most this fraction of the largest weight of `g_0`
/// (measured 1.5e-7: the errors are spread over the spectrum, each weight
/// sees their average).
const TABLE_KERNEL_REL: f64 = 1e-6;

/// The table and the per-frequency evaluation give the same kernels within
/// [`TABLE_KERNEL_REL`] on the run of issue 12's performance target
/// (`slab-discrete`, 84 m/s, `M = 8`, its own time step and length), the
/// table with fewer than half the quadratures; the tables' checked errors
/// meet their tolerances.
#[test]
fn table_kernels_agree_with_the_per_frequency_kernels() {
    use wheelrail::green::periodic::{
        PERIODIC_HIGH_TABLE_TOLERANCE, PERIODIC_INTERPOLATION_TOLERANCE, PERIODIC_TABLE_TOLERANCE,
    };
    let mut cfg = Config::preset("slab-discrete").unwrap();
    cfg.solver.track_harmonics = Some(8.0);
    let sys = System::from_config(&cfg).unwrap();
    let run = RunSettings::from_config(&cfg).resolve(&sys).unwrap();
    let m = 8;
    let build = |how| {
        let t = std::time::Instant::now();
        let g = PeriodicGreen::with_evaluation(
            sys.track(),
            run.velocity,
            run.dt,
            run.steps,
            m,
            &GreenOptions::default(),
            how,
        )
        .unwrap();
        (g, t.elapsed().as_secs_f64())
    };
    let (table, t_table) = build(HarmonicsEvaluation::Table);
    let (reference, t_ref) = build(HarmonicsEvaluation::PerFrequency);
    let peak = reference
        .weights(0)
        .iter()
        .map(|w| w.norm())
        .fold(0.0, f64::max);
    let mut worst: f64 = 0.0;
    for p in -(m as i64)..=(m as i64) {
        let (a, b) = (table.weights(p), reference.weights(p));
        let zero = num_complex::Complex64::new(0.0, 0.0);
        for i in 0..a.len().max(b.len()) {
            let d = a.get(i).unwrap_or(&zero) - b.get(i).unwrap_or(&zero);
            worst = worst.max(d.norm() / peak);
        }
    }
    let (dt, dr) = (table.diagnostics(), reference.diagnostics());
    eprintln!(
        "table vs per-frequency kernels: {worst:e} of the peak weight; table {t_table:.3} s \
         ({} evaluations, checked error {:e}, interpolant {:e}), per frequency {t_ref:.3} s ({})",
        dt.harmonic_evaluations, dt.table_error, dt.interpolation_error, dr.harmonic_evaluations
    );
    assert!(worst <= TABLE_KERNEL_REL, "{worst:e}");
    assert!(worst > 0.0, "the two evaluations are not independent");
    assert!(2 * dt.harmonic_evaluations < dr.harmonic_evaluations);
    assert!(dt.table_error > 0.0);
    assert!(dt.table_error <= PERIODIC_TABLE_TOLERANCE.max(PERIODIC_HIGH_TABLE_TOLERANCE));
    assert!(dt.interpolation_error <= PERIODIC_INTERPOLATION_TOLERANCE);
    assert_eq!(table.weights(0).len(), reference.weights(0).len());
}

/// The discrete track with the per-length values fixed tends to the
/// continuous one as `L -> 0`: the bay-averaged moving receptance
/// `alpha_0(Omega, V)` (what the kernel `g_0` transforms) deviates by
/// `O(L^2)` below the pinned-pinned frequency.
#[test]
fn dense_supports_tend_to_the_continuous_track() {
    // below the smeared track's critical speed (29 m/s: its sleeper layer
    // has no bending stiffness)
    const V: f64 = 20.0;
    let base = Config::preset("slab-discrete").unwrap();
    let l0 = base.track.support_spacing_m;
    let dev = |l: f64| -> f64 {
        let mut c = base.clone();
        let s = l / l0;
        c.track.support_spacing_m = l;
        c.track.support_pad_stiffness_n_per_m *= s;
        c.track.support_pad_damping_n_s_per_m *= s;
        c.track.support_mass_kg = c.track.support_mass_kg.map(|x| x * s);
        c.track.support_foundation_stiffness_n_per_m =
            c.track.support_foundation_stiffness_n_per_m.map(|x| x * s);
        c.track.support_foundation_damping_n_s_per_m =
            c.track.support_foundation_damping_n_s_per_m.map(|x| x * s);
        let d = c.track.track().unwrap();
        let e = c.track.continuous_equivalent().unwrap();
        [50.0, 300.0, 600.0]
            .iter()
            .map(|f| {
                let w = 2.0 * PI * f;
                let a = d.receptance(w, V).unwrap();
                let b = e.receptance(w, V).unwrap();
                (a - b).norm() / b.norm()
            })
            .fold(0.0, f64::max)
    };
    let (d1, d2, d3) = (dev(l0), dev(l0 / 2.0), dev(l0 / 4.0));
    assert!(d2 < d1 / 3.0 && d3 < d2 / 3.0, "{d1:e} {d2:e} {d3:e}");
    assert!(d3 < 1e-2, "{d3:e}");
}

/// The harmonic count: a requested `M` whose left-out harmonics exceed the
/// stated accuracy is refused naming the key and the smallest `M` that
/// meets it; the automatic one meets it; a time step too coarse for the
/// highest kept harmonic is refused.
#[test]
fn harmonic_count_rules() {
    let cfg = Config::preset("slab-discrete").unwrap();
    let sys = System::from_config(&cfg).unwrap();
    let mut s = RunSettings::from_config(&cfg);
    s.velocity = 60.0;
    let r = s.resolve(&sys).unwrap();
    let (m, tail) = (r.track_harmonics.unwrap(), r.harmonics_truncation.unwrap());
    assert!(m >= 1 && tail <= s.track_harmonics_tolerance, "{m} {tail}");
    s.track_harmonics = Some(1);
    s.track_harmonics_tolerance = 1e-4;
    match s.resolve(&sys) {
        Err(Error::Parameter(p)) => {
            let msg = p.to_string();
            assert!(
                msg.contains("track harmonics M") && msg.contains("use M >="),
                "{msg}"
            );
        }
        other => panic!("{other:?}"),
    }
    // M = 64 at 100 m/s: M V / L = 9.8 kHz needs dt <= 5.1e-6 s
    let mut s = RunSettings::from_config(&cfg);
    s.velocity = 100.0;
    s.track_harmonics = Some(64);
    s.track_harmonics_tolerance = 0.5;
    s.time_step = Some(6e-6);
    match s.resolve(&sys) {
        Err(Error::Parameter(p)) => {
            assert!(p.to_string().contains("support-passing harmonic"), "{p}");
        }
        other => panic!("{other:?}"),
    }
    // a whole number in the configuration
    let e = Config::from_toml_str("[solver]\ntrack_harmonics = 2.5\n", "test")
        .unwrap_err()
        .to_string();
    assert!(e.contains("solver.track_harmonics"), "{e}");
}

/// The parametric force by harmonic balance and by the smooth-rail march
/// (same harmonics kept) agree within the march's kernel budgets (tail
/// 1e-6, interpolant 1e-5 of `alpha_0`) and its steady-state tolerance, as
/// a fraction of the parametric force range (measured 2e-6 at 60 m/s).
const PARAMETRIC_METHODS_REL: f64 = 1e-4;
/// The sideband model's fundamental about the two parametric states
/// (compliance coefficients of the balance or of the march's last period;
/// measured 3.5e-7 at 84 m/s).
const SIDEBAND_METHODS_REL: f64 = 1e-4;

/// `solver.parametric_state`: the harmonic balance (default) and the
/// smooth-rail march give the same parametric state and corrugation
/// response; the run itself is the same march.
#[test]
fn parametric_state_by_balance_agrees_with_the_smooth_march() {
    use wheelrail::time_domain::{ParametricState, Solver};
    let cfg = Config::preset("slab-discrete").unwrap();
    let sys = System::from_config(&cfg).unwrap();
    let mut s = RunSettings::from_config(&cfg);
    s.velocity = 60.0;
    assert_eq!(s.parametric_state, ParametricState::HarmonicBalance);
    let run = |state| {
        let mut s = s.clone();
        s.parametric_state = state;
        let solver = Solver::new(&sys, s.resolve(&sys).unwrap()).unwrap();
        solver.run(s.amplitude).unwrap()
    };
    let hb = run(ParametricState::HarmonicBalance);
    let sm = run(ParametricState::SmoothMarch);
    let (p_hb, p_sm) = (hb.parametric.unwrap(), sm.parametric.unwrap());
    assert_eq!(p_hb.method, ParametricState::HarmonicBalance);
    assert!(p_hb.smooth.is_none() && !p_hb.balance.is_empty());
    assert_eq!(p_sm.method, ParametricState::SmoothMarch);
    assert!(p_sm.smooth.is_some() && p_sm.balance.is_empty());
    // the same march
    assert_eq!(hb.summary.q_max_n, sm.summary.q_max_n);
    assert_eq!(hb.summary.q_min_n, sm.summary.q_min_n);
    let range = p_sm.q_max - p_sm.q_min;
    assert!(range > 0.0);
    for (a, b) in [(p_hb.q_max, p_sm.q_max), (p_hb.q_min, p_sm.q_min)] {
        assert!(
            (a - b).abs() <= PARAMETRIC_METHODS_REL * range,
            "{a} {b} of {range}"
        );
    }
    // the march's parametric part at the corrugation frequency is below
    // its steady-state tolerance (the corrugation frequency is not a
    // support-passing harmonic): the corrugation responses agree
    let f_hb = hb.summary.force_fundamental_amplitude_n;
    let f_sm = sm.summary.force_fundamental_amplitude_n;
    let tol = s.steady_state_tolerance * hb.summary.dynamic_force_amplitude_n;
    assert!((f_hb - f_sm).abs() <= tol, "{f_hb} {f_sm} tol {tol}");
    let (d_hb, d_sm) = (p_hb.sidebands.at(0), p_sm.sidebands.at(0));
    let e = (d_hb - d_sm).norm() / d_sm.norm();
    assert!(e <= SIDEBAND_METHODS_REL, "{e:e}");
    // the balance's force along the bay at the march's instants
    let smooth = p_sm.smooth.as_ref().unwrap();
    let (a, len) = smooth.window;
    let q0 = sm.summary.q0_n;
    let worst = (a..a + len)
        .map(|i| {
            let t = i as f64 * smooth.history.dt;
            (p_hb.force_at(t, q0) - p_sm.force_at(t, q0)).abs()
        })
        .fold(0.0, f64::max);
    assert!(
        worst <= PARAMETRIC_METHODS_REL * range,
        "{worst} of {range}"
    );
}

/// Near `lambda = L / n` the sideband `-n` approaches zero frequency, where
/// the free wheelset's receptance is unbounded and `D_{-n}` vanishes like
/// `Omega_{-n}^2`; at `1e-6` relative detuning that is below `1e-9` of
/// `|D_0|`, so the system at `L / n` and beside it agree within this
/// fraction of `|D_0|` (the harmonics' quadrature tolerance, 1e-6, on the
/// two slightly different frequencies).
const COMMENSURATE_LIMIT_REL: f64 = 1e-5;

/// A corrugation of wavelength `L / n` (a harmonic of the support passing):
/// the sideband response is finite, its sideband at zero frequency is zero
/// and it is the limit of the responses beside it (it was NaN: the free
/// wheelset's receptance at zero frequency).
#[test]
fn sidebands_at_a_support_passing_harmonic_are_the_limit() {
    use wheelrail::frequency::sidebands::{balance_compliance, sideband_response};
    let sys = System::from_config(&Config::preset("ballasted-discrete").unwrap()).unwrap();
    let pt = sys.track().periodic().unwrap();
    let (v, p, n) = (40.0, 2, 2);
    let (c, _) = balance_compliance(&sys, pt, v, p, p).unwrap();
    let omega_l = 2.0 * PI * v / pt.spacing_m();
    let at = sideband_response(&sys, pt, n as f64 * omega_l, v, &c).unwrap();
    assert!(at.force_per_roughness.iter().all(|d| d.is_finite()));
    assert_eq!(at.at(-n).norm(), 0.0);
    let d0 = at.at(0).norm();
    for detune in [1.0 - 1e-6, 1.0 + 1e-6] {
        let beside = sideband_response(&sys, pt, n as f64 * omega_l * detune, v, &c).unwrap();
        for k in -(p as i64)..=(p as i64) {
            let e = (beside.at(k) - at.at(k)).norm() / d0;
            assert!(e <= COMMENSURATE_LIMIT_REL, "sideband {k}: {e:e} of |D_0|");
        }
    }
}

/// Largest difference of `g_0`'s weights with the adaptive folding from a
/// fixed 12-alias reference on `ballasted-discrete`, relative to the
/// largest weight: twice the periodic tail tolerance (1e-6 of the peak)
/// that bounds the leak before `t = 0`, because the ringing the truncation
/// leaves is larger just after `t = 0` than just before (measured 1.39e-6
/// after against a leak of 7.8e-7 before, 3 aliases).
const PERIODIC_FOLDING_VS_REFERENCE: f64 = 2e-6;

/// On a Timoshenko rail with Kelvin-Voigt damping one alias leaves a leak
/// before `t = 0` above the periodic tail tolerance: the kernels fold more
/// (keeping the exact band's table), their window is set by the decay
/// (before, it grew to 15.6 s at 84 m/s), and they agree with a fixed
/// 12-alias reference within [`PERIODIC_FOLDING_VS_REFERENCE`].
#[test]
fn periodic_folding_adapts_on_a_timoshenko_rail() {
    let cfg = Config::preset("ballasted-discrete").unwrap();
    let track = cfg.track.track().unwrap();
    let (v, dt, n, m) = (84.0, 7.44e-6, 1 << 15, 2);
    let auto = PeriodicGreen::new(track.as_ref(), v, dt, n, m, &GreenOptions::default()).unwrap();
    let fixed = GreenOptions {
        aliases: 12,
        max_aliases: 12,
        ..GreenOptions::default()
    };
    let reference = PeriodicGreen::new(track.as_ref(), v, dt, n, m, &fixed).unwrap();
    let d = auto.diagnostics();
    assert!(d.aliases > 1 && d.window_s < 1.0, "{d:?}");
    let (a, r) = (auto.weights(0), reference.weights(0));
    let peak = r.iter().fold(0.0f64, |x, w| x.max(w.norm()));
    let diff = a
        .iter()
        .zip(r.iter())
        .fold(0.0f64, |x, (p, q)| x.max((p - q).norm()))
        / peak;
    eprintln!(
        "aliases {} window {} s tail {:e}: {diff:e}",
        d.aliases, d.window_s, d.tail_ratio
    );
    assert!(diff < PERIODIC_FOLDING_VS_REFERENCE, "{diff:e}");
}

/// The harmonic balance from the kernels' exact-band table (what the run
/// uses) and from one quadrature per frequency may differ by the table's
/// tolerance (1e-5 of `max_p |alpha_p|`), which the balance's force
/// harmonics inherit relative to the largest of them (measured 1.4e-7 at
/// 84 m/s, M = 4: the table's actual errors at the support-passing
/// harmonics are far below its tolerance).
const BALANCE_TABLE_REL: f64 = 1e-5;

/// `slab-discrete` at 84 m/s and the kernels of `M = 4` harmonics (with
/// their exact-band table): the system, the kernels, `V` (m/s) and `M`.
fn table_case() -> (System, PeriodicGreen, f64, usize) {
    let sys = System::from_config(&Config::preset("slab-discrete").unwrap()).unwrap();
    let (v, dt, n, m) = (84.0, 2e-5, 20_000, 4);
    let g = PeriodicGreen::new(sys.track(), v, dt, n, m, &GreenOptions::default()).unwrap();
    (sys, g, v, m)
}

/// The harmonic balance of the parametric state takes its harmonics from
/// `PeriodicGreen::harmonics_table` where it covers them and agrees with
/// the balance from quadratures within [`BALANCE_TABLE_REL`]; a table of
/// another harmonic count is not used.
#[test]
fn balance_from_the_kernels_table_agrees_with_the_quadratures() {
    use wheelrail::frequency::sidebands::{balance_compliance, balance_compliance_with};
    let (sys, g, v, m) = table_case();
    let pt = sys.track().periodic().unwrap();
    let table = g
        .harmonics_table()
        .expect("the default evaluation builds the table");
    let (_, d_ref) = balance_compliance(&sys, pt, v, m, m).unwrap();
    let (_, d_tab) = balance_compliance_with(&sys, pt, v, m, m, Some(table)).unwrap();
    let peak = d_ref.iter().map(|d| d.norm()).fold(0.0, f64::max);
    let worst = d_ref
        .iter()
        .zip(&d_tab)
        .map(|(a, b)| (a - b).norm() / peak)
        .fold(0.0, f64::max);
    eprintln!("balance from the table vs quadratures: {worst:e} of the largest force harmonic");
    assert!(worst <= BALANCE_TABLE_REL, "{worst:e}");
    assert!(worst > 0.0, "the table was not used");
    // a table of M = 4 harmonics does not serve a balance with M = 2
    let (_, d2) = balance_compliance(&sys, pt, v, 2, 2).unwrap();
    let (_, d2_tab) = balance_compliance_with(&sys, pt, v, 2, 2, Some(table)).unwrap();
    assert_eq!(d2, d2_tab);
}

/// The `M`-harmonic and the `2P`-harmonic quadratures of the same
/// integrals (different partitions and error norms) agree within the
/// quadrature's stated tolerance, 1e-5 of `max_p |alpha_p|`.
const HARMONIC_QUADRATURE_REL: f64 = 1e-5;

/// The sideband system's harmonics kept to the march's `M`
/// (`sideband_harmonics_kept`): from the kernels' table (both signs of
/// `Omega_n`: the corrugation at 1 kHz, 4 sidebands of 129 Hz, and at
/// 300 Hz, where `Omega_n < 0`) they agree with their quadratures within
/// the table's tolerance, [`BALANCE_TABLE_REL`] of `max |alpha_j|`; they
/// equal the full system's harmonics `|j| <= M` from quadratures and are
/// zero beyond.
#[test]
fn kept_sideband_harmonics_from_the_table_agree_with_the_quadratures() {
    use wheelrail::frequency::sidebands::{sideband_harmonics, sideband_harmonics_kept};
    let (sys, g, v, m) = table_case();
    let pt = sys.track().periodic().unwrap();
    let table = g.harmonics_table().unwrap();
    for f_hz in [1000.0, 300.0] {
        let omega = 2.0 * PI * f_hz;
        let quad = sideband_harmonics_kept(pt, omega, v, m, m, None).unwrap();
        let tab = sideband_harmonics_kept(pt, omega, v, m, m, Some(table)).unwrap();
        let full = sideband_harmonics(pt, omega, v, m).unwrap();
        let scale = quad.iter().flatten().map(|a| a.norm()).fold(0.0, f64::max);
        let mut worst: f64 = 0.0;
        for ((q, t), f) in quad.iter().zip(&tab).zip(&full) {
            for (j, ((a, b), c)) in q.iter().zip(t).zip(f).enumerate() {
                let j = j as i64 - 2 * m as i64;
                if j.abs() > m as i64 {
                    assert_eq!((a.norm(), b.norm()), (0.0, 0.0), "j = {j}");
                } else {
                    worst = worst.max((a - b).norm() / scale);
                    assert!((a - c).norm() <= HARMONIC_QUADRATURE_REL * scale, "j = {j}");
                }
            }
        }
        eprintln!("{f_hz} Hz: kept harmonics from the table vs quadratures {worst:e}");
        assert!(worst <= BALANCE_TABLE_REL, "{worst:e}");
        assert!(worst > 0.0, "the table was not used");
    }
}
