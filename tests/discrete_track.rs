//! The discretely supported (periodic) track, docs/model.md §11 and
//! docs/verification.md §11: closed forms, limits and identities of the
//! Floquet model, and its agreement with the finite-element track (the
//! independent second method).

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use std::f64::consts::PI;
use wheelrail::track::finite_element::{FiniteElementTrack, MovingRun};
use wheelrail::track::{
    DiscreteTrack, DiscreteTrackParams, RailBeam, SlabTrack, SlabTrackParams, SupportMass, Track,
    WinklerBeam,
};
use wheelrail::{Error, ParameterError};

/// Heckl's finite superposition and the closed form: both exact, the
/// superposition truncated at 150 supports each side (the Floquet waves
/// decay far below rounding over 90 m) and solved densely; at 30 Hz and
/// above the free-rail cancellation costs at most a few 1e-10.
const HECKL_REL: f64 = 1e-9;

/// Euler-Bernoulli finite elements (Hermite cubics, 12 per bay, error
/// O(h^4)): the middle of a 121-bay track against the Floquet result.
const FE_EB_REL: f64 = 1e-4;

/// Timoshenko finite elements converge as O(h^2) (observed 2.4e-5 at
/// 200 Hz, 1.1e-2 at 2.5 kHz with 12 per bay); Richardson extrapolation of
/// 24 and 48 per bay: the 1e-3 away from band edges.
const FE_TIMO_REL: f64 = 1e-3;

/// Static receptance (transfer matrix at w = 0) against the static FE
/// solution (exact for Hermite elements, O(h^2) for Timoshenko at 48/bay).
const STATIC_REL: f64 = 1e-6;

/// Moving harmonics against the FE time integration, Euler-Bernoulli rail
/// (Newmark period error (w dt)^2 / 12, 12 elements per bay), relative to
/// alpha_0: 1e-3.
const FE_MOVING_REL: f64 = 1e-3;

/// Identities of one closed-form evaluation (reciprocity): rounding of the
/// geometric sums.
const IDENTITY_REL: f64 = 1e-11;

/// V -> 0 limit: quadrature tolerance 1e-6 of max |alpha_p| plus the O(V)
/// effect of V = 1 mm/s.
const V_TO_ZERO_REL: f64 = 1e-5;

fn uic60_eb() -> RailBeam {
    RailBeam::euler_bernoulli(60.2, 6.3777e6).unwrap()
}
fn uic60_timo() -> RailBeam {
    RailBeam::timoshenko(60.2, 6.3777e6, 2.435e8, 0.2387).unwrap()
}

fn params(rail: RailBeam, mass: bool) -> DiscreteTrackParams {
    DiscreteTrackParams {
        rail,
        spacing_m: 0.6,
        pad_stiffness_n_per_m: 200e6,
        pad_damping_n_s_per_m: 30e3,
        support_mass: mass.then_some(SupportMass {
            mass_kg: 150.0,
            foundation_stiffness_n_per_m: 60e6,
            foundation_damping_n_s_per_m: 80e3,
        }),
    }
}

fn rel(a: Complex64, b: Complex64) -> f64 {
    (a - b).norm() / b.norm()
}

/// Heckl's superposition on `2n + 1` supports (CASES.md §6), dense solve.
fn heckl(t: &DiscreteTrack, n: i64, x: f64, xf: f64, w: f64) -> Complex64 {
    let p = t.params();
    let rail = p.rail;
    let l = p.spacing_m;
    let ks = t.support_stiffness(w);
    let idx: Vec<i64> = (-n..=n).collect();
    let m = idx.len();
    let mut a = DMatrix::<Complex64>::zeros(m, m);
    let mut g = DVector::<Complex64>::zeros(m);
    for (i, &ni) in idx.iter().enumerate() {
        for (j, &nj) in idx.iter().enumerate() {
            a[(i, j)] = ks * rail.free_green((ni - nj) as f64 * l, w);
            if i == j {
                a[(i, j)] += Complex64::new(1.0, 0.0);
            }
        }
        g[i] = rail.free_green(ni as f64 * l - xf, w);
    }
    let u = a.lu().solve(&g).unwrap();
    let mut r = rail.free_green(x - xf, w);
    for (i, &ni) in idx.iter().enumerate() {
        r -= ks * rail.free_green(x - ni as f64 * l, w) * u[i];
    }
    r
}

const POSITIONS: [(f64, f64); 4] = [(0.0, 0.0), (0.3, 0.3), (0.1, 0.45), (1.7, 0.2)];

#[test]
fn closed_form_matches_heckl_superposition() {
    for rail in [uic60_eb(), uic60_timo()] {
        for mass in [false, true] {
            let t =
                DiscreteTrack::new(&params(rail.with_damping_time(3e-6).unwrap(), mass)).unwrap();
            for f in [30.0, 800.0, 2500.0] {
                let w = 2.0 * PI * f;
                for (x, xf) in POSITIONS {
                    let a = t.receptance(x, xf, w);
                    let h = heckl(&t, 150, x, xf, w);
                    assert!(rel(a, h) <= HECKL_REL, "f = {f}, ({x}, {xf}): {a} vs {h}");
                }
            }
        }
    }
}

#[test]
fn finite_element_track_agrees_with_floquet_stationary() {
    // Euler-Bernoulli: Hermite elements, 12 per bay, 121 bays
    for mass in [false, true] {
        let p = params(uic60_eb().with_damping_time(3e-6).unwrap(), mass);
        let t = DiscreteTrack::new(&p).unwrap();
        let fe = FiniteElementTrack::new(&p, 60, 12).unwrap();
        for f in [0.0, 5.0, 50.0, 200.0, 800.0, 1100.0, 1500.0, 2500.0] {
            let w = 2.0 * PI * f;
            for (x, xf) in [(0.0, 0.0), (0.3, 0.3), (0.1, 0.45)] {
                let a = t.receptance(x, xf, w);
                let h = fe.receptance(x, xf, w).unwrap();
                assert!(
                    rel(a, h) <= FE_EB_REL,
                    "EB f = {f}, ({x}, {xf}): {a} vs {h}"
                );
            }
        }
    }
    // Timoshenko: O(h^2) elements, Richardson of 24 and 48 per bay, 81 bays
    let p = params(uic60_timo().with_damping_time(3e-6).unwrap(), true);
    let t = DiscreteTrack::new(&p).unwrap();
    let fe1 = FiniteElementTrack::new(&p, 40, 24).unwrap();
    let fe2 = FiniteElementTrack::new(&p, 40, 48).unwrap();
    for f in [0.0, 50.0, 200.0, 800.0, 1100.0, 1500.0, 2500.0] {
        let w = 2.0 * PI * f;
        for (x, xf) in [(0.0, 0.0), (0.3, 0.3), (0.1, 0.45)] {
            let a = t.receptance(x, xf, w);
            let h1 = fe1.receptance(x, xf, w).unwrap();
            let h2 = fe2.receptance(x, xf, w).unwrap();
            let h = (4.0 * h2 - h1) / 3.0;
            assert!(
                rel(a, h) <= FE_TIMO_REL,
                "Timoshenko f = {f}, ({x}, {xf}): {a} vs {h}"
            );
        }
    }
}

#[test]
fn static_receptance_is_finite_and_matches_the_static_fe_solution() {
    for rail in [uic60_eb(), uic60_timo()] {
        let p = params(rail, true);
        let t = DiscreteTrack::new(&p).unwrap();
        let fe = FiniteElementTrack::new(&p, 40, 48).unwrap();
        for (x, xf) in [(0.0, 0.0), (0.3, 0.3), (0.1, 0.45)] {
            let a = t.receptance(x, xf, 0.0);
            assert!(
                a.im.abs() <= 1e-12 * a.re.abs(),
                "static value is real: {a}"
            );
            let h = fe.receptance(x, xf, 0.0).unwrap();
            // the Timoshenko FE error at 48/bay is O(h^2) of the shear part
            let tol = if rail.is_timoshenko() {
                1e-4
            } else {
                STATIC_REL
            };
            assert!(rel(a, h) <= tol, "({x}, {xf}): {a} vs {h}");
        }
        // continuity where the transfer matrix hands over to the closed form
        let wl = wheelrail::track::discrete::LOW_FREQUENCY_RAD_S;
        for (x, xf) in POSITIONS {
            let lo = t.receptance(x, xf, wl * (1.0 - 1e-9));
            let hi = t.receptance(x, xf, wl * (1.0 + 1e-9));
            assert!(rel(lo, hi) <= 1e-9, "({x}, {xf}): {lo} vs {hi}");
            let mlo = t.propagation_constant(wl * (1.0 - 1e-9));
            let mhi = t.propagation_constant(wl * (1.0 + 1e-9));
            assert!(rel(mlo, mhi) <= 1e-8, "mu: {mlo} vs {mhi}");
        }
    }
}

#[test]
fn finite_element_track_agrees_with_floquet_moving_harmonics() {
    let p = params(uic60_eb().with_damping_time(3e-6).unwrap(), true);
    let t = DiscreteTrack::new(&p).unwrap();
    let fe = FiniteElementTrack::new(&p, 30, 12).unwrap();
    for (f, v, dt) in [(300.0, 30.0, 2e-5), (900.0, 30.0, 1e-5)] {
        let w = 2.0 * PI * f;
        let h = t.receptance_harmonics(w, v, 3).unwrap();
        let run = MovingRun {
            time_step_s: dt,
            start_m: -8.0,
            ramp_m: 1.5,
            window_bays: 5,
        };
        let g = fe.moving_harmonics(w, v, 3, &run).unwrap();
        for i in 0..7 {
            let e = (h[i] - g[i]).norm() / h[3].norm();
            assert!(
                e <= FE_MOVING_REL,
                "f = {f}, p = {}: {} vs {}",
                i as i64 - 3,
                h[i],
                g[i]
            );
        }
        // the harmonics are not a trivial zero: p = +-1 are a few per cent of alpha_0
        assert!(h[4].norm() > 1e-2 * h[3].norm() && h[2].norm() > 1e-2 * h[3].norm());
    }
}

/// Fourier coefficient `p` of the stationary point receptance along the
/// bay, by 64-point Gauss-Legendre (the receptance is smooth inside the
/// bay; its kinks sit at the supports, the ends).
fn bay_fourier(t: &DiscreteTrack, w: f64, p: i64) -> Complex64 {
    let l = t.spacing_m();
    let (nodes, weights) = gauss_legendre(64);
    let mut c = Complex64::new(0.0, 0.0);
    for (xg, wg) in nodes.iter().zip(&weights) {
        let x = 0.5 * l * (xg + 1.0);
        c += 0.5
            * wg
            * t.receptance(x, x, w)
            * Complex64::from_polar(1.0, -2.0 * PI * p as f64 * x / l);
    }
    c
}

fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n {
        let mut z = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        for _ in 0..100 {
            let (mut p1, mut p2) = (1.0, 0.0);
            for j in 0..n {
                let p3 = p2;
                p2 = p1;
                p1 = ((2 * j + 1) as f64 * z * p2 - j as f64 * p3) / (j + 1) as f64;
            }
            let pp = n as f64 * (z * p1 - p2) / (z * z - 1.0);
            let dz = p1 / pp;
            z -= dz;
            if dz.abs() < 1e-15 {
                x[i] = z;
                w[i] = 2.0 / ((1.0 - z * z) * pp * pp);
                break;
            }
        }
    }
    (x, w)
}

#[test]
fn harmonics_tend_to_the_bay_fourier_coefficients_as_v_vanishes() {
    for rail in [uic60_eb(), uic60_timo()] {
        let t = DiscreteTrack::new(&params(rail.with_damping_time(3e-6).unwrap(), true)).unwrap();
        for f in [0.0, 100.0, 1100.0] {
            let w = 2.0 * PI * f;
            let h = t.receptance_harmonics(w, 1e-3, 4).unwrap();
            for p in -4..=4i64 {
                let c = bay_fourier(&t, w, p);
                let hp = h[(p + 4) as usize];
                assert!(
                    (hp - c).norm() <= V_TO_ZERO_REL * h[4].norm(),
                    "{} f = {f}, p = {p}: {hp} vs {c}",
                    rail.is_timoshenko()
                );
            }
        }
    }
}

#[test]
fn reciprocity_passivity_and_periodicity() {
    for rail in [uic60_eb(), uic60_timo()] {
        let p = params(rail.with_damping_time(3e-6).unwrap(), true);
        let t = DiscreteTrack::new(&p).unwrap();
        for f in [0.0, 10.0, 100.0, 700.0, 1063.0, 1420.0, 3000.0] {
            let w = 2.0 * PI * f;
            for (x, xf) in [(0.1, 0.45), (1.7, 0.2), (-0.9, 0.35), (2.35, -1.1)] {
                let a = t.receptance(x, xf, w);
                let b = t.receptance(xf, x, w);
                assert!(rel(a, b) <= IDENTITY_REL, "f = {f}: {a} vs {b}");
            }
            if f > 0.0 {
                for i in 0..12 {
                    let x = 0.05 * i as f64;
                    assert!(
                        t.receptance(x, x, w).im <= 0.0,
                        "passivity f = {f}, x = {x}"
                    );
                    assert!(t.receptance(x, x, -w).im >= 0.0);
                }
            }
        }
        // periodicity: the FE middle bays (not periodic by construction) agree with
        // themselves shifted by L and with the closed form
        let fe = FiniteElementTrack::new(&p, 40, 12).unwrap();
        let w = 2.0 * PI * 400.0;
        for (x, xf) in [(0.1, 0.45), (0.3, 0.0)] {
            let a0 = fe.receptance(x, xf, w).unwrap();
            let a1 = fe.receptance(x + 0.6, xf + 0.6, w).unwrap();
            assert!(rel(a0, a1) <= 1e-6, "{a0} vs {a1}");
        }
    }
}

#[test]
fn pinned_pinned_frequencies_and_floquet_waves() {
    // reference values (reference-data/discrete_track.toml)
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/reference-data/discrete_track.toml"
    ))
    .unwrap();
    let v: toml::Value = toml::from_str(&text).unwrap();
    let pp = &v["pinned_pinned"]["spacing_0_6_m"];
    let (f_eb, f_t) = (
        pp["euler_bernoulli_hz"].as_float().unwrap(),
        pp["timoshenko_hz"].as_float().unwrap(),
    );
    // half a unit of the last published digit
    let half_digit = 0.05;
    for (rail, expect) in [(uic60_eb(), f_eb), (uic60_timo(), f_t)] {
        let t = DiscreteTrack::new(&params(rail, true)).unwrap();
        let f = t.pinned_pinned_frequency_hz();
        assert!((f - expect).abs() <= half_digit, "{f} vs {expect}");
        // mu = i pi there with no attenuation on a lossless rail: the nodes sit
        // on the (damped) supports
        let mu = t.floquet_waves(2.0 * PI * f).mu;
        assert!(
            mu.iter()
                .any(|m| m.re.abs() <= 1e-6 && (m.im.abs() - PI).abs() <= 1e-6),
            "{mu:?}"
        );
        // and it is an edge of an undamped pass band
        let bands = t.pass_bands_hz(3000.0);
        let d = bands
            .iter()
            .flat_map(|b| [b.0, b.1])
            .map(|e| (e - f).abs() / f)
            .fold(f64::INFINITY, f64::min);
        assert!(d <= 1e-6, "f_pp {f} not at a band edge of {bands:?}");
    }
    // decay rate: zero inside an undamped pass band, positive in a stop band
    let mut lossless = params(uic60_timo(), false);
    lossless.pad_damping_n_s_per_m = 0.0;
    let t = DiscreteTrack::new(&lossless).unwrap();
    let bands = t.pass_bands_hz(3000.0);
    assert!(bands.len() >= 2, "{bands:?}");
    let inside = 0.5 * (bands[0].0 + bands[0].1);
    let gap = 0.5 * (bands[0].1 + bands[1].0);
    assert!(
        t.decay_rate_db_per_m(2.0 * PI * inside) <= 1e-5,
        "{bands:?}"
    );
    assert!(t.decay_rate_db_per_m(2.0 * PI * gap) > 0.1, "{bands:?}");
    let dynt: &dyn Track = &t;
    assert_eq!(
        dynt.decay_rate_db_per_m(2.0 * PI * gap).unwrap(),
        t.decay_rate_db_per_m(2.0 * PI * gap)
    );
    // Euler-Bernoulli rail on very stiff supports: the mid-span receptance peaks
    // at the span's closed form (pi/L)^2 sqrt(EI/m) / (2 pi)
    let mut p = params(uic60_eb().with_damping_time(1e-6).unwrap(), false);
    p.pad_stiffness_n_per_m = 1e11;
    let t = DiscreteTrack::new(&p).unwrap();
    let closed = (PI / 0.6f64).powi(2) * (6.3777e6f64 / 60.2).sqrt() / (2.0 * PI);
    let peak = t.midspan_peak_hz(0.95 * closed, 1.05 * closed);
    // the stiff supports are not rigid: 1e11 N/m shifts the peak by 0.1 %
    assert!((peak - closed).abs() <= 2e-3 * closed, "{peak} vs {closed}");
}

#[test]
fn midspan_receptance_is_several_times_the_support_one_near_pinned_pinned() {
    // ratio of the peak mid-span receptance near f_pp to the above-support one
    // at that frequency, for three rail damping times; it falls as the damping grows
    let mut ratios = Vec::new();
    for tau in [1e-6, 3e-6, 1e-5] {
        let t = DiscreteTrack::new(&params(uic60_timo().with_damping_time(tau).unwrap(), true))
            .unwrap();
        let f0 = t.pinned_pinned_frequency_hz();
        let fp = t.midspan_peak_hz(0.9 * f0, 1.1 * f0);
        let l = t.spacing_m();
        let w = 2.0 * PI * fp;
        let r = t.receptance(0.5 * l, 0.5 * l, w).norm() / t.receptance(0.0, 0.0, w).norm();
        println!("tau = {tau:e} s: mid-span peak {fp:.1} Hz (f_pp {f0:.1}), ratio {r:.2}");
        ratios.push(r);
    }
    assert!(ratios[1] > 3.0, "{ratios:?}");
    assert!(ratios[0] > ratios[1] && ratios[1] > ratios[2], "{ratios:?}");
}

#[test]
fn small_spacing_converges_to_the_winkler_beam() {
    // per-length values fixed: k = k_p / L, c = c_p / L
    let (ei, m, k, c) = (6.4e6, 60.0, 3e8, 5e4);
    let beam = WinklerBeam::new(ei, m, k, c).unwrap();
    let rail = RailBeam::euler_bernoulli(m, ei).unwrap();
    let w = 2.0 * PI * 300.0;
    let cont = beam.receptance(w, 0.0).unwrap();
    let mut errs = Vec::new();
    for l in [0.4, 0.2, 0.1, 0.05] {
        let p = DiscreteTrackParams {
            rail,
            spacing_m: l,
            pad_stiffness_n_per_m: k * l,
            pad_damping_n_s_per_m: c * l,
            support_mass: None,
        };
        let t = DiscreteTrack::new(&p).unwrap();
        // the bay average of the point receptance (the mean p = 0 harmonic)
        let a = bay_fourier(&t, w, 0);
        errs.push(rel(a, cont));
    }
    let rates: Vec<f64> = errs.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
    println!("L -> 0 errors {errs:?}, observed rates {rates:?}");
    // observed: second order in L
    assert!(rates.iter().all(|r| *r > 1.8), "{rates:?}");
    assert!(errs[3] < 1e-3);
}

#[test]
fn timoshenko_tends_to_euler_bernoulli() {
    let eb =
        DiscreteTrack::new(&params(uic60_eb().with_damping_time(3e-6).unwrap(), true)).unwrap();
    let stiff = RailBeam::timoshenko(60.2, 6.3777e6, 2.435e8 * 1e4, 0.2387 * 1e-4)
        .unwrap()
        .with_damping_time(3e-6)
        .unwrap();
    let t = DiscreteTrack::new(&params(stiff, true)).unwrap();
    for f in [10.0, 200.0, 1000.0, 2500.0] {
        let w = 2.0 * PI * f;
        for (x, xf) in POSITIONS {
            let a = t.receptance(x, xf, w);
            let b = eb.receptance(x, xf, w);
            // shear and rotary inertia scaled by 1e4 / 1e-4: effects of order 1e-4
            assert!(rel(a, b) <= 1e-3, "f = {f}: {a} vs {b}");
        }
    }
}

#[test]
fn critical_speed_tends_to_the_continuous_one() {
    let (ei, m, k) = (6.4e6, 60.0, 1e8);
    let rail = RailBeam::euler_bernoulli(m, ei).unwrap();
    let v_cont = (4.0 * k * ei / (m * m)).powf(0.25);
    let p = DiscreteTrackParams {
        rail,
        spacing_m: 0.1,
        pad_stiffness_n_per_m: k * 0.1,
        pad_damping_n_s_per_m: 0.0,
        support_mass: None,
    };
    let t = DiscreteTrack::new(&p).unwrap();
    let v = t.critical_speed();
    assert!((v - v_cont).abs() <= 1e-2 * v_cont, "{v} vs {v_cont}");
    // the dispersion reports the unfolded lowest band; cut-on near sqrt(k/m)
    let cut = t.cut_on_frequencies_hz();
    let f0 = (k / m).sqrt() / (2.0 * PI);
    assert!((cut[0] - f0).abs() <= 1e-2 * f0, "{cut:?} vs {f0}");
    assert_eq!(t.dispersion(2.0).len(), 1);
}

#[test]
fn bad_input_names_the_parameter() {
    let good = params(uic60_eb(), true);
    let cases: Vec<(DiscreteTrackParams, &str)> = vec![
        (
            DiscreteTrackParams {
                spacing_m: 0.0,
                ..good
            },
            "support spacing L",
        ),
        (
            DiscreteTrackParams {
                spacing_m: f64::NAN,
                ..good
            },
            "support spacing L",
        ),
        (
            DiscreteTrackParams {
                pad_stiffness_n_per_m: -1.0,
                ..good
            },
            "support pad stiffness k_p",
        ),
        (
            DiscreteTrackParams {
                pad_damping_n_s_per_m: -1.0,
                ..good
            },
            "support pad damping c_p",
        ),
        (
            DiscreteTrackParams {
                support_mass: Some(SupportMass {
                    mass_kg: 0.0,
                    ..good.support_mass.unwrap()
                }),
                ..good
            },
            "support mass M_s",
        ),
        (
            DiscreteTrackParams {
                support_mass: Some(SupportMass {
                    foundation_stiffness_n_per_m: f64::INFINITY,
                    ..good.support_mass.unwrap()
                }),
                ..good
            },
            "support foundation stiffness k_f",
        ),
    ];
    for (p, name) in cases {
        match DiscreteTrack::new(&p) {
            Err(Error::Parameter(e)) => assert_eq!(e.parameter(), name),
            other => panic!("{name}: {other:?}"),
        }
    }
    let t = DiscreteTrack::new(&good).unwrap();
    // harmonics: count, velocity
    assert!(matches!(
        t.receptance_harmonics(100.0, 10.0, 65),
        Err(Error::Parameter(ParameterError::OutOfRange { .. }))
    ));
    assert!(matches!(
        t.receptance_harmonics(100.0, -1.0, 2),
        Err(Error::Parameter(_))
    ));
    assert!(matches!(
        t.receptance_harmonics(100.0, 2.0 * t.critical_speed(), 2),
        Err(Error::Parameter(ParameterError::AboveCriticalSpeed { .. }))
    ));
    // lossless: harmonics refused, stationary receptance fine (vanishing-damping limit)
    let mut lossless = good;
    lossless.pad_damping_n_s_per_m = 0.0;
    lossless.support_mass = None;
    let tl = DiscreteTrack::new(&lossless).unwrap();
    assert!(matches!(
        tl.receptance_harmonics(100.0, 10.0, 2),
        Err(Error::Parameter(_))
    ));
    assert!(tl.receptance(0.3, 0.3, 2.0 * PI * 700.0).norm().is_finite());
    // the single moving receptance is the harmonic p = 0, through the Track trait
    let dynt: &dyn Track = &t;
    let w = 2.0 * PI * 300.0;
    assert_eq!(
        dynt.moving_receptance(10.0).unwrap().evaluate(w).unwrap(),
        t.receptance_harmonics(w, 10.0, 0).unwrap()[0]
    );
    assert!(dynt.moving_receptance(2.0 * t.critical_speed()).is_err());
    assert!(dynt.periodic().is_some());
    let slab = SlabTrack::new(&SlabTrackParams {
        rail_mass_kg_per_m: 60.0,
        rail_bending_stiffness_n_m2: 6.4e6,
        pad_stiffness_n_per_m2: 3e8,
        pad_damping_n_s_per_m2: 4e4,
        slab_mass_kg_per_m: 700.0,
        slab_bending_stiffness_n_m2: 3e7,
        ground_stiffness_n_per_m2: 2e8,
        ground_damping_n_s_per_m2: 1e5,
    })
    .unwrap();
    let dyns: &dyn Track = &slab;
    assert!(dyns.periodic().is_none());
}

/// The stated quadrature accuracy: the default tolerance (1e-5 on the
/// conservative |K15 - G7| estimate) against a 1e-10 run; the docs state
/// an observed actual error of at most 3.5e-7 of alpha_0.
const HARMONICS_ACTUAL_REL: f64 = 1e-6;

#[test]
fn harmonics_quadrature_meets_its_stated_accuracy() {
    use wheelrail::track::discrete::harmonics::{harmonics_with_estimate, HarmonicsOptions};
    for (rail, f) in [
        (uic60_eb(), 500.0),
        (uic60_timo(), 1100.0),
        (uic60_timo(), 0.0),
    ] {
        let t = DiscreteTrack::new(&params(rail.with_damping_time(3e-6).unwrap(), true)).unwrap();
        let w = 2.0 * PI * f;
        let fine = HarmonicsOptions {
            rel_tol: 1e-10,
            max_evaluations: 2_000_000,
        };
        let r = harmonics_with_estimate(&t, w, 30.0, 8, &fine).unwrap();
        let h = harmonics_with_estimate(&t, w, 30.0, 8, &HarmonicsOptions::default()).unwrap();
        let e = h
            .values
            .iter()
            .zip(&r.values)
            .map(|(a, b)| (a - b).norm())
            .fold(0.0, f64::max)
            / r.values[8].norm();
        assert!(e <= HARMONICS_ACTUAL_REL, "f = {f}: {e:e}");
        assert!(
            h.error_estimate >= e * r.values[8].norm(),
            "the estimate is an upper bound"
        );
    }
}

/// The parallel scan of the force-transfer peak
/// (`frequency::peak_in_band_exact`) picks the same peak, to the bit, as
/// the sequential scan and search of `math::numerics::bracketed_max` over
/// the same evaluations (on the periodic track, where the scan is not
/// continued).
#[test]
fn parallel_peak_scan_is_the_sequential_one() {
    use wheelrail::frequency::{peak_in_band_exact, receptance_point, PEAK_XTOL, SCAN_POINTS};
    let cfg = wheelrail::config::Config::preset("slab-discrete").expect("preset");
    let system = wheelrail::system::System::from_config(&cfg).expect("system");
    let (v, f1, f2) = (84.0, 500.0f64, 2000.0f64);
    let parallel = peak_in_band_exact(&system, v, f1, f2).unwrap();
    let sequential = wheelrail::math::numerics::bracketed_max(
        |x| {
            receptance_point(&system, x.exp(), v).map_or(f64::NAN, |p| p.force_per_roughness.norm())
        },
        f1.ln(),
        f2.ln(),
        SCAN_POINTS,
        PEAK_XTOL,
        "force-transfer peak",
    )
    .unwrap();
    assert_eq!(parallel, (sequential.0.exp(), sequential.1));
}
