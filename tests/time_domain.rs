//! Verification of the Green's functions and the non-linear time-domain
//! solver: transforms back to the receptances, the free-rail start, the
//! static limit, fast == direct through loss of contact, zero roughness,
//! the mean force, second-order convergence in the time step, and the
//! moving constant load on a beam on a Winkler foundation (docs/verification.md §1).

mod common;

use common::{num, nums, reference, rel};
use num_complex::Complex64;
use wheelrail::config::{Config, Engine, TrackParams};
use wheelrail::contact::Contact;
use wheelrail::convolution::{DirectConvolution, FastConvolution, FastConvolutionPlan};
use wheelrail::green::{sinc2, wheel_weights, GreenOptions, TrackGreen};
use wheelrail::math::quad;
use wheelrail::system::System;
use wheelrail::time_domain::{
    march, moving_load_from_rest, KernelResponse, MarchContact, RunSettings, Solver,
};
use wheelrail::track::{SlabTrack, Track, WinklerBeam};
use wheelrail::validation::closed_forms::slab_stationary_receptance;
use wheelrail::{Error, ParameterError};

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

/// The bound for the transform of the computed track Green's
/// function against `alpha_r` over 10..3000 Hz (measured ~3e-7).
const GREEN_TRANSFORM_TOL: f64 = 1e-4;
/// Fast and direct engines agree to this relative to `sum |g||q|`.
const FAST_DIRECT_TOL: f64 = 1e-12;
/// Values given to 7 significant digits are met to 1e-6 relative.
const SEVEN_DIGIT_TOL: f64 = 1e-6;

fn dtft(w: &[f64], omega: f64, dt: f64) -> Complex64 {
    // sum_m w_m e^{-i omega m dt} by a complex rotation, refreshed every 256
    let mut s = Complex64::new(0.0, 0.0);
    let rot = Complex64::from_polar(1.0, -omega * dt);
    let mut z = Complex64::new(1.0, 0.0);
    for (m, wm) in w.iter().enumerate() {
        if m % 256 == 0 {
            z = Complex64::from_polar(1.0, -omega * dt * m as f64);
        }
        s += wm * z;
        z *= rot;
    }
    s
}

#[test]
fn wheel_weights_are_exact_integrals_of_the_green_function() {
    let sys = System::from_config(&Config::default()).unwrap();
    let modes = sys.modes();
    let dt = 1e-5;
    let w = wheel_weights(modes, dt, 2001);
    for m in [0usize, 1, 2, 17, 2000] {
        let tm = m as f64 * dt;
        let hat = |s: f64| (1.0 - (s - tm).abs() / dt).max(0.0);
        let lo = (tm - dt).max(0.0);
        let r = quad::integrate(
            |s| Complex64::new(modes.green(s) * hat(s), 0.0),
            &[lo, tm, tm + dt],
            false,
            1e-14,
            0.0,
            1_000_000,
        )
        .unwrap();
        assert!(
            rel(w[m], r.value.re) < 1e-11,
            "m = {m}: {} vs {}",
            w[m],
            r.value.re
        );
    }
}

#[test]
fn wheel_flexible_weights_transform_to_the_receptance() {
    let sys = System::from_config(&Config::default()).unwrap();
    let modes = sys.modes();
    let dt = 1e-5;
    // 4 s: the slowest mode (77 Hz, zeta 0.016) has decayed by e^-31
    let n = 400_000;
    let rigid = wheelrail::wheelset::WheelsetModes::rigid(modes.total_mass());
    let w = wheel_weights(modes, dt, n);
    let wr = wheel_weights(&rigid, dt, n);
    let flex: Vec<f64> = w.iter().zip(&wr).map(|(a, b)| a - b).collect();
    for f in [10.0, 76.9, 300.0, 1000.0, 1247.5, 3000.0] {
        let om = TWO_PI * f;
        let got = dtft(&flex, om, dt) / sinc2(0.5 * om * dt);
        let want = modes.receptance(om) - rigid.receptance(om);
        assert!(
            (got - want).norm() < GREEN_TRANSFORM_TOL * want.norm(),
            "f = {f}: {got} vs {want}"
        );
    }
}

#[test]
fn track_weights_transform_to_the_receptance() {
    let t = SlabTrack::new(&TrackParams::default().physics()).unwrap();
    let dt = 1e-5;
    for v in [0.0, 84.0] {
        let g = TrackGreen::new(&t, v, dt, 1 << 17, &GreenOptions::default()).unwrap();
        let w = g.weights();
        let mut worst: f64 = 0.0;
        for i in 0..30 {
            let f = 10.0 * 300f64.powf(i as f64 / 29.0); // 10 .. 3000 Hz
            let om = TWO_PI * f;
            let got = dtft(w, om, dt) / sinc2(0.5 * om * dt);
            let want = t.receptance(om, v).unwrap();
            let e = (got - want).norm() / want.norm();
            worst = worst.max(e);
            assert!(e < GREEN_TRANSFORM_TOL, "V = {v}, f = {f}: {got} vs {want}");
        }
        eprintln!(
            "V = {v}: worst transform error {worst:e}, {:?}",
            g.diagnostics()
        );
        // causality: the second half of the FFT period (negative times) is empty
        assert!(g.diagnostics().tail_ratio <= GreenOptions::default().tail_tolerance);
    }
}

/// `g_r` starts like the free rail: `g_r / g_free - 1 = O(t)` (the analytic
/// part carries `e^{-gamma t}`, the rest starts like `t^(3/2)`), so the
/// relative deviation must halve with `t` (between 1.6 and 2.4: higher terms).
#[test]
fn track_green_starts_like_the_free_rail() {
    let t = SlabTrack::new(&TrackParams::default().physics()).unwrap();
    let dt = 1e-6;
    let opts = GreenOptions {
        point_values: true,
        ..GreenOptions::default()
    };
    let g = TrackGreen::new(&t, 84.0, dt, 1 << 12, &opts).unwrap();
    let pv = g.point_values();
    let (ei, m): (f64, f64) = (6.4e6, 60.0);
    let free = |s: f64| s.sqrt() / ((TWO_PI).sqrt() * (ei * m * m * m).powf(0.25));
    let dev = |k: usize| (pv[k] / free(k as f64 * dt) - 1.0).abs();
    for k in [8usize, 16, 32, 64] {
        let ratio = dev(2 * k) / dev(k);
        assert!(
            (1.6..2.4).contains(&ratio),
            "t = {}: deviations {} {}",
            k as f64 * dt,
            dev(k),
            dev(2 * k)
        );
    }
    assert!(dev(8) < 1e-2, "{}", dev(8));
    // the free-rail formula itself against docs/verification.md §1
    let r = reference("closed_forms.toml");
    let ts = nums(&r, &["winkler_beam", "free_impulse_response", "t_s"]);
    let gs = nums(
        &r,
        &["winkler_beam", "free_impulse_response", "value_m_per_n_s"],
    );
    for (ti, gi) in ts.iter().zip(&gs) {
        assert!(rel(free(*ti), *gi) < 1e-6, "t = {ti}");
        // and the analytic part of the solver uses it (times e^{-gamma t})
        let ga = g.analytic_part(*ti) * (g.diagnostics().gamma_per_s * ti).exp();
        assert!(rel(ga, *gi) < 1e-6);
    }
}

#[test]
fn track_green_static_limit() {
    let t = SlabTrack::new(&TrackParams::default().physics()).unwrap();
    let dt = 1e-5;
    for v in [0.0, 84.0] {
        let g = TrackGreen::new(&t, v, dt, 1 << 17, &GreenOptions::default()).unwrap();
        let sum: f64 = g.weights().iter().sum();
        let want = if v == 0.0 {
            slab_stationary_receptance(t.params(), 0.0).re
        } else {
            t.receptance(0.0, v).unwrap().re
        };
        assert!(rel(sum, want) < 1e-6, "V = {v}: {sum:e} vs {want:e}");
    }
}

fn reference_solver(cfg: &Config) -> (System, RunSettings) {
    (
        System::from_config(cfg).unwrap(),
        RunSettings::from_config(cfg),
    )
}

#[test]
fn fast_and_direct_marches_agree_through_loss_of_contact() {
    let cfg = Config::default();
    let (sys, mut s) = reference_solver(&cfg);
    // 100 um at 84 m/s: the wheel leaves the rail every cycle
    s.amplitude = 100e-6;
    s.duration = Some(0.05);
    let run = s.resolve(&sys).unwrap();
    let solver = Solver::new(&sys, run).unwrap();
    let g = solver.kernels().combined.clone();
    let n = run.steps;
    let c = sys.contact();
    let mc = MarchContact::about_static_load(c);
    let drive = run.roughness(s.amplitude).unwrap();
    let plan = FastConvolutionPlan::new(&g, n).unwrap();
    let mut fast = KernelResponse::new(FastConvolution::new(&plan), g[0]);
    let mut direct = KernelResponse::new(DirectConvolution::new(&g, n).unwrap(), g[0]);
    let (mut qf, mut df) = (vec![0.0; n], vec![0.0; n]);
    let (mut qd, mut dd) = (vec![0.0; n], vec![0.0; n]);
    let sf = march(&mut fast, mc, &drive, run.dt, &mut qf, &mut df).unwrap();
    let sd = march(&mut direct, mc, &drive, run.dt, &mut qd, &mut dd).unwrap();
    assert!(
        sf.steps_without_contact > n / 20,
        "the case must lose contact: {sf:?}"
    );
    assert_eq!(sf.steps_without_contact, sd.steps_without_contact);
    // compare the histories h_n = sum_{j<n} G_{n-j} dQ_j relative to sum |G||dQ|
    let mut worst: f64 = 0.0;
    for k in 0..n {
        let (mut hf, mut hd, mut scale) = (0.0, 0.0, 0.0);
        if k % 97 != 0 {
            continue;
        }
        for j in 0..k {
            hf += g[k - j] * (qf[j] - mc.q_ref);
            hd += g[k - j] * (qd[j] - mc.q_ref);
            scale += (g[k - j] * (qd[j] - mc.q_ref)).abs();
        }
        if scale > 0.0 {
            worst = worst.max((hf - hd).abs() / scale);
        }
    }
    assert!(worst < FAST_DIRECT_TOL, "history difference {worst:e}");
    let qdiff = qf
        .iter()
        .zip(&qd)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        qdiff < FAST_DIRECT_TOL * c.static_load() * 10.0,
        "force difference {qdiff:e} N"
    );
}

#[test]
fn zero_roughness_keeps_the_static_load() {
    let cfg = Config::default();
    let (sys, mut s) = reference_solver(&cfg);
    s.duration = Some(0.1);
    let solver = Solver::new(&sys, s.resolve(&sys).unwrap()).unwrap();
    let r = solver.run(0.0).unwrap();
    let q0 = sys.contact().static_load();
    let worst = r
        .history
        .q
        .iter()
        .map(|q| (q - q0).abs())
        .fold(0.0, f64::max);
    // round-off of the Newton solve about delta_0: a few ulps of Q0
    assert!(worst <= 16.0 * f64::EPSILON * q0, "{worst:e} N");
    assert!(r.history.z_rail.iter().all(|z| z.abs() < 1e-18));
}

#[test]
fn steady_state_mean_force_is_the_static_load() {
    let cfg = Config::default();
    let (sys, mut s) = reference_solver(&cfg);
    // the identity holds once the transient has decayed: march over the
    // decay time of the slowest wheelset mode plus 40 cycles
    s.duration =
        Some(wheelrail::time_domain::settings::decay_time(&sys) + 40.0 * s.wavelength / s.velocity);
    let r = wheelrail::time_domain::run(&sys, &s).unwrap();
    let q0 = sys.contact().static_load();
    // the wheelset is free to move as a rigid body: any other mean would
    // accelerate it; whole cycles, least-squares mean: 1e-9 of Q0
    assert!(rel(r.summary.q_mean_n, q0) < 1e-9, "{}", r.summary.q_mean_n);
    assert!(r.summary.consistency_residual_m < 1e-12);
    // a run stopped at its steady state keeps the mean within the
    // steady-state tolerance of the dynamic force amplitude
    s.duration = None;
    let e = wheelrail::time_domain::run(&sys, &s).unwrap().summary;
    assert!(
        (e.q_mean_n - q0).abs() <= s.steady_state_tolerance * e.dynamic_force_amplitude_n,
        "{}",
        e.q_mean_n
    );
}

#[test]
fn q_max_converges_at_second_order_in_the_time_step() {
    let cfg = Config::default();
    let (sys, s) = reference_solver(&cfg);
    let period = s.wavelength / s.velocity;
    let q = |n: f64| {
        let mut s2 = s.clone();
        s2.time_step = Some(period / n);
        s2.duration = Some(1.0);
        wheelrail::time_domain::run(&sys, &s2)
            .unwrap()
            .summary
            .q_max_n
    };
    let (a, b, c) = (q(24.0), q(48.0), q(96.0));
    let order = ((a - b) / (b - c)).abs().log2();
    eprintln!("Q_max: {a} {b} {c}, observed order {order}");
    assert!(order >= 1.8, "observed order {order}");
}

#[test]
fn rigid_wheel_on_a_winkler_beam_settles_on_the_moving_load_deflection() {
    let r = reference("closed_forms.toml");
    let (ei, m, k) = (
        num(&r, &["winkler_beam", "bending_stiffness_n_m2"]),
        num(&r, &["winkler_beam", "mass_kg_per_m"]),
        num(&r, &["winkler_beam", "foundation_stiffness_n_per_m2"]),
    );
    let p = num(&r, &["winkler_beam", "load_n"]);
    let alphas = nums(&r, &["winkler_beam", "moving_load", "alpha_v"]);
    let want = nums(&r, &["winkler_beam", "moving_load", "deflection_m"]);
    let contact = Contact::from_constant(9.41e10, p).unwrap();
    // Richardson in the foundation damping c: the deflection is even in c
    // (x -> -x), so (64 w(c) - 20 w(2c) + w(4c)) / 45 removes the c^2 and c^4
    // terms; with c = 500 N s/m^2 the remainder (computed from alpha_r(0, V; c)
    // by residues) is 2e-9 at alpha_v = 0.9, 3e-14 at 0.5. The damping is
    // light, so the load rises along a smooth step over 1 s, which hardly
    // excites the wheel's bounce on the rail; a light wheel (50 kg) makes that
    // bounce decay fast. (The wheel falls freely from rest, so the march
    // carries displacements ~ P t^2 / 2M: the run stops at 2.5 s, where their
    // round-off is ~1e-9 of the deflection.)
    let c = 500.0;
    for (a, w_ref) in alphas.iter().zip(&want) {
        let settle = |cc: f64| {
            let beam = WinklerBeam::new(ei, m, k, cc).unwrap();
            let v = a * beam.critical_speed();
            let (dt, steps) = (5e-5, 50_000);
            let (q, zr) =
                moving_load_from_rest(&beam, 50.0, p, 1.0, &contact, v, dt, steps, Engine::Fast)
                    .unwrap();
            let tail = &zr[steps - 2000..];
            let mean = tail.iter().sum::<f64>() / tail.len() as f64;
            let spread = tail.iter().map(|z| (z - mean).abs()).fold(0.0, f64::max);
            let loss = q.iter().skip(1).filter(|x| **x == 0.0).count();
            (mean, spread, loss, beam.receptance(0.0, v).unwrap().re * p)
        };
        let (w1, s1, loss1, exact1) = settle(c);
        let (w2, _, _, _) = settle(2.0 * c);
        let (w4, _, _, _) = settle(4.0 * c);
        eprintln!("alpha_v {a}: settled {w1:e} (spread {s1:e}), P alpha_r(0,V) {exact1:e}");
        assert_eq!(loss1, 0, "the smooth load never lifts the wheel");
        // settled on the damped steady deflection P alpha_r(0, V)
        assert!(
            rel(w1, exact1) < 1e-6 && s1 < 1e-6 * w1,
            "{w1:e} vs {exact1:e}"
        );
        let extrapolated = (64.0 * w1 - 20.0 * w2 + w4) / 45.0;
        eprintln!("  extrapolated to c = 0: {extrapolated:e}, closed form {w_ref:e}");
        // the closed-form values are given to 7 digits
        assert!(
            rel(extrapolated, *w_ref) < SEVEN_DIGIT_TOL,
            "alpha_v {a}: {extrapolated:e} vs {w_ref:e}"
        );
    }
}

#[test]
fn coarse_time_step_and_short_duration_are_refused() {
    let cfg = Config::default();
    let (sys, s) = reference_solver(&cfg);
    let mut bad = s.clone();
    bad.time_step = Some(1e-4);
    match bad.resolve(&sys) {
        Err(Error::Parameter(ParameterError::TimeStepTooCoarse {
            max_time_step,
            rule,
            ..
        })) => {
            assert!(
                max_time_step < 5e-5 && rule.contains("steps per corrugation cycle"),
                "{rule}"
            );
        }
        other => panic!("{other:?}"),
    }
    let mut short = s.clone();
    short.duration = Some(0.005);
    assert!(matches!(
        short.resolve(&sys),
        Err(Error::Parameter(ParameterError::DurationTooShort { .. }))
    ));
    // long enough to resolve but too short to settle: the analysis says so
    let mut unsettled = s.clone();
    unsettled.duration = Some(0.03);
    match wheelrail::time_domain::run(&sys, &unsettled) {
        Err(Error::Parameter(ParameterError::DurationTooShort { reason, .. })) => {
            assert!(reason.contains("steady"), "{reason}")
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn engines_agree_on_the_summary() {
    let cfg = Config::default();
    let (sys, mut s) = reference_solver(&cfg);
    s.duration = Some(0.25);
    s.velocity = 40.0;
    s.amplitude = 1e-6;
    // a short run: the comparison of the engines needs no tight steady state
    s.steady_state_tolerance = 1e-3;
    let run = s.resolve(&sys).unwrap();
    let fast = Solver::new(&sys, run).unwrap().run(s.amplitude).unwrap();
    s.engine = Engine::Direct;
    let run = s.resolve(&sys).unwrap();
    let direct = Solver::new(&sys, run).unwrap().run(s.amplitude).unwrap();
    assert!(rel(fast.summary.q_max_n, direct.summary.q_max_n) < 1e-12);
    assert!(rel(fast.summary.q_min_n, direct.summary.q_min_n) < 1e-12);
}

/// The contact-resonance search with its scan continued along frequency
/// returns the same bits as the scan with a fresh (exact) receptance
/// evaluation per point, at the velocities of the study and beyond.
#[test]
fn continued_resonance_scan_is_the_exact_one() {
    use wheelrail::frequency::{
        peak_in_band, peak_in_band_exact, RESONANCE_SEARCH_MAX_HZ, RESONANCE_SEARCH_MIN_HZ,
    };
    let sys = System::from_config(&Config::default()).unwrap();
    for v in [1.0, 10.0, 47.0, 84.0, 100.0, 150.0] {
        let (lo, hi) = (RESONANCE_SEARCH_MIN_HZ, RESONANCE_SEARCH_MAX_HZ);
        let (f, q) = peak_in_band(&sys, v, lo, hi).unwrap();
        let (fe, qe) = peak_in_band_exact(&sys, v, lo, hi).unwrap();
        assert_eq!(f.to_bits(), fe.to_bits(), "V = {v}: {f} vs {fe} Hz");
        assert_eq!(q.to_bits(), qe.to_bits(), "V = {v}: {q} vs {qe} N/m");
    }
}
