//! Verification of the physical models against independent truth: the
//! closed forms of docs/verification.md (reference-data/closed_forms.toml), the exact
//! transfer-matrix wheelset against finite elements, residues against
//! quadrature, identities (passivity, conjugate symmetry).

mod common;

use approx::assert_relative_eq;
use common::{num, nums, reference, rel};
use num_complex::Complex64;
use wheelrail::config::{BodyParams, BodyRole, TrackParams, WheelsetParams};
use wheelrail::contact::{hertz_constant, Contact};
use wheelrail::track::{
    min_phase_velocity, residues, MovingResponse, RationalTrack, SlabTrack, SlabTrackParams, Track,
    WinklerBeam,
};
use wheelrail::validation::closed_forms::{
    slab_stationary_receptance, winkler_stationary_receptance,
};
use wheelrail::wheelset::Wheelset;

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

/// Closed forms that are exact formulas are met to this (issue: <= 1e-9).
const EXACT_CLOSED_FORM_TOL: f64 = 1e-9;
/// Published 7-significant-digit values are met to half a unit in the last
/// digit, plus rounding: 1e-6 relative.
const SEVEN_DIGIT_TOL: f64 = 1e-6;
/// 5-significant-digit values: 1e-4 relative... of the leading digit:
/// half a unit in the 5th digit is at most 5e-5 relative.
const FIVE_DIGIT_TOL: f64 = 6e-5;
/// Residues vs adaptive Gauss-Kronrod (integrated to 1e-10) over 1..5000 Hz
/// (issue: <= 1e-6).
const RESIDUE_VS_QUADRATURE_TOL: f64 = 1e-6;
/// FE (2.5 mm elements) vs exact transfer matrix, every symmetric mode up
/// to 5 kHz (issue: <= 1e-4).
const FE_VS_TMM_TOL: f64 = 1e-4;

fn winkler() -> (WinklerBeam, f64) {
    let t = reference("closed_forms.toml");
    let ei = num(&t, &["winkler_beam", "bending_stiffness_n_m2"]);
    let m = num(&t, &["winkler_beam", "mass_kg_per_m"]);
    let k = num(&t, &["winkler_beam", "foundation_stiffness_n_per_m2"]);
    // lowest accepted damping, 1 N s/m^2: its effect on the static and
    // moving-load deflections is O((c V beta / k)^2) < 1e-10
    (
        WinklerBeam::new(ei, m, k, 1.0).unwrap(),
        num(&t, &["winkler_beam", "load_n"]),
    )
}

#[test]
fn winkler_static_deflection_matches_closed_form_values() {
    let t = reference("closed_forms.toml");
    let (beam, p) = winkler();
    let xs = nums(&t, &["winkler_beam", "static", "x_m"]);
    let ws = nums(&t, &["winkler_beam", "static", "deflection_m"]);
    for (x, w) in xs.iter().zip(&ws) {
        assert!(
            rel(beam.static_deflection(p, *x), *w) < SEVEN_DIGIT_TOL,
            "x = {x}"
        );
    }
    // the residue machinery at Omega = 0, V = 0 gives the same point deflection
    let a = beam.receptance(0.0, 0.0).unwrap();
    assert!(rel(a.re * p, beam.static_deflection(p, 0.0)) < EXACT_CLOSED_FORM_TOL);
    assert!(a.im.abs() < 1e-20);
}

#[test]
fn winkler_receptance_residues_match_closed_form() {
    let (beam, _) = winkler();
    let beam_c = WinklerBeam::new(6.4e6, 60.0, 1e8, 2e4).unwrap();
    for b in [&beam, &beam_c] {
        for f in [1.0, 30.0, 150.0, 205.0, 300.0, 1000.0, 5000.0] {
            let w = TWO_PI * f;
            let res = b.receptance(w, 0.0).unwrap();
            let cf = winkler_stationary_receptance(b, w);
            assert!(
                (res - cf).norm() < EXACT_CLOSED_FORM_TOL * cf.norm(),
                "f = {f}: {res} vs {cf}"
            );
        }
    }
}

/// The free-beam limit `-(1+i)/(4 EI kappa^3)`: a beam on the softest
/// accepted foundation (1e5 N/m^2, 1 N s/m^2) at 5 kHz differs from it by
/// `k/(m w^2) ~ 2e-6` and `c/(m w) ~ 5e-7`.
const FREE_BEAM_LIMIT_TOL: f64 = 1e-5;

#[test]
fn free_beam_limit() {
    let (ei, m) = (6.4e6, 60.0);
    let soft = WinklerBeam::new(ei, m, 1e5, 1.0).unwrap();
    let w = TWO_PI * 5000.0;
    let kappa = (m * w * w / ei).powf(0.25);
    let free = Complex64::new(-1.0, -1.0) / (4.0 * ei * kappa.powi(3));
    let a = soft.receptance(w, 0.0).unwrap();
    assert!(
        (a - free).norm() < FREE_BEAM_LIMIT_TOL * free.norm(),
        "{a} vs {free}"
    );
}

#[test]
fn winkler_critical_speed_and_moving_load() {
    let t = reference("closed_forms.toml");
    let (beam, p) = winkler();
    let v_cr = num(&t, &["winkler_beam", "critical_speed", "value_m_per_s"]);
    // numeric minimum of the phase velocity of w(k) = sqrt((EI k^4 + k)/m)
    let (ei, m, k) = (6.4e6, 60.0, 1e8);
    let (_, v_num) = min_phase_velocity(|q| ((ei * q.powi(4) + k) / m).sqrt()).unwrap();
    let exact = (4.0 * k * ei / (m * m)).powf(0.25);
    assert!(
        rel(v_num, exact) < EXACT_CLOSED_FORM_TOL,
        "{v_num} vs {exact}"
    );
    assert!(rel(beam.critical_speed(), v_cr) < FIVE_DIGIT_TOL);
    // moving constant load: alpha_r(0, V) P against (P beta / 2k) / sqrt(1 - a^2)
    let alphas = nums(&t, &["winkler_beam", "moving_load", "alpha_v"]);
    let ws = nums(&t, &["winkler_beam", "moving_load", "deflection_m"]);
    for (a, w) in alphas.iter().zip(&ws) {
        let v = a * beam.critical_speed();
        let got = beam.receptance(0.0, v).unwrap().re * p;
        assert!(
            rel(got, beam.moving_static_deflection_undamped(p, v)) < EXACT_CLOSED_FORM_TOL,
            "alpha_v = {a}"
        );
        assert!(
            rel(got, *w) < SEVEN_DIGIT_TOL,
            "alpha_v = {a}: {got} vs {w}"
        );
    }
    // and V >= V_cr is refused, naming the critical speed
    let e = beam
        .receptance(0.0, 1.01 * beam.critical_speed())
        .unwrap_err()
        .to_string();
    assert!(e.contains("critical speed 918.29"), "{e}");
}

#[test]
fn slab_track_cut_on_dispersion_and_critical_speed() {
    let p = TrackParams::default();
    let t = SlabTrack::new(&p.physics()).unwrap();
    // cut-on: roots of m1 m2 w^4 - [m1 (k1 + k2) + m2 k1] w^2 + k1 k2 = 0
    let (m1, m2, k1, k2) = (
        p.rail_mass_kg_per_m,
        p.slab_mass_kg_per_m,
        p.pad_stiffness_n_per_m2,
        p.ground_stiffness_n_per_m2,
    );
    let b = m1 * (k1 + k2) + m2 * k1;
    let d = (b * b - 4.0 * m1 * m2 * k1 * k2).sqrt();
    let w_hi = ((b + d) / (2.0 * m1 * m2)).sqrt();
    let w_lo = ((b - d) / (2.0 * m1 * m2)).sqrt();
    let f = t.cut_on_frequencies_hz();
    assert!(rel(f[0], w_lo / TWO_PI) < EXACT_CLOSED_FORM_TOL);
    assert!(rel(f[1], w_hi / TWO_PI) < EXACT_CLOSED_FORM_TOL);
    // the dispersion branches satisfy the undamped dispersion relation
    for k in [0.1, 1.0, 1.2, 3.0, 10.0] {
        for w in t.dispersion_pair(k) {
            let lhs = (p.rail_bending_stiffness_n_m2 * k.powi(4) + k1 - m1 * w * w)
                * (p.slab_bending_stiffness_n_m2 * k.powi(4) + k1 + k2 - m2 * w * w);
            let scale = (p.rail_bending_stiffness_n_m2 * k.powi(4) + k1 + m1 * w * w)
                * (p.slab_bending_stiffness_n_m2 * k.powi(4) + k1 + k2 + m2 * w * w);
            assert!((lhs - k1 * k1).abs() < 1e-12 * scale, "k = {k}");
        }
    }
    // docs/model.md §9: "track cut-on frequencies about 63 and 252 Hz; track critical speed about 456 m/s"
    let r = reference("closed_forms.toml");
    let cut = nums(&r, &["slab_track", "cut_on_hz"]);
    // (rounded to 1 Hz in docs/model.md)
    assert!(
        (f[0] - cut[0]).abs() < 0.5 && (f[1] - cut[1]).abs() < 0.5,
        "{f:?}"
    );
    assert!((t.critical_speed() - num(&r, &["slab_track", "critical_speed_m_per_s"])).abs() < 0.5);
    // the minimum is a true minimum of the phase velocity
    let kc = t.critical_wavenumber();
    for s in [0.9, 0.99, 1.01, 1.1] {
        assert!(t.dispersion_pair(kc * s)[0] / (kc * s) > t.critical_speed());
    }
}

#[test]
fn slab_track_stationary_closed_form_matches_residues() {
    let t = SlabTrack::new(&TrackParams::default().physics()).unwrap();
    for i in 0..60 {
        let f = 10f64.powf(i as f64 / 59.0 * 3.7); // 1 .. 5000 Hz
        let w = TWO_PI * f;
        let a = t.receptance(w, 0.0).unwrap();
        let cf = slab_stationary_receptance(t.params(), w);
        assert!(
            (a - cf).norm() < EXACT_CLOSED_FORM_TOL * cf.norm(),
            "f = {f}: {a} vs {cf}"
        );
    }
}

/// The limits of docs/verification.md §2 are approached as the large stiffness grows.
/// Welded (stiff pad): the load still bends the rail locally on the pad,
/// a flexibility `1/(8 EI1 beta1^3)`, `beta1 = (k1/4EI1)^(1/4)`, so the
/// deviation falls like `k1^(-3/4)`: 10^0.75 = 5.6 per decade. Rigid slab:
/// the slab under the pad moves by O(1/k2), so the deviation falls tenfold
/// per decade. Within 20 % (higher-order terms).
#[test]
fn slab_track_limits_converge() {
    let base = TrackParams::default();
    let w = TWO_PI * 300.0;
    // very stiff pad welds rail and slab into one beam on the ground
    let welded = |k1: f64| {
        let mut p = base.clone();
        p.pad_stiffness_n_per_m2 = k1;
        let t = SlabTrack::new(&p.physics()).unwrap();
        let one = WinklerBeam::new(
            p.rail_bending_stiffness_n_m2 + p.slab_bending_stiffness_n_m2,
            p.rail_mass_kg_per_m + p.slab_mass_kg_per_m,
            p.ground_stiffness_n_per_m2,
            p.ground_damping_n_s_per_m2,
        )
        .unwrap();
        let a = t.receptance(w, 0.0).unwrap();
        let b = one.receptance(w, 0.0).unwrap();
        (a - b).norm() / b.norm()
    };
    let (e1, e2) = (welded(1e11), welded(1e12));
    let rate = 10f64.powf(0.75);
    assert!(
        e2 < 0.05 && (e1 / e2 / rate - 1.0).abs() < 0.2,
        "welded: {e1:e} {e2:e}"
    );
    // a rigid slab leaves the rail on the pad alone
    let rigid = |k2: f64| {
        let mut p = base.clone();
        p.ground_stiffness_n_per_m2 = k2;
        let t = SlabTrack::new(&p.physics()).unwrap();
        let one = WinklerBeam::new(
            p.rail_bending_stiffness_n_m2,
            p.rail_mass_kg_per_m,
            p.pad_stiffness_n_per_m2,
            p.pad_damping_n_s_per_m2,
        )
        .unwrap();
        let a = t.receptance(w, 0.0).unwrap();
        let b = one.receptance(w, 0.0).unwrap();
        (a - b).norm() / b.norm()
    };
    let (e1, e2) = (rigid(1e11), rigid(1e12));
    assert!(
        e2 < 0.01 && (e1 / e2 - 10.0).abs() < 2.0,
        "rigid slab: {e1:e} {e2:e}"
    );
}

#[test]
fn residues_match_quadrature_over_the_band() {
    let t = SlabTrack::new(&TrackParams::default().physics()).unwrap();
    for v in [0.0, 30.0, 84.0] {
        let mut worst: f64 = 0.0;
        for i in 0..40 {
            let f = 10f64.powf(i as f64 / 39.0 * 3.69897); // 1 .. 5000 Hz
            let w = TWO_PI * f;
            let a = t.receptance(w, v).unwrap();
            let q = residues::quadrature(&t, w, v, 1e-10).unwrap();
            let e = (a - q.value).norm() / a.norm();
            worst = worst.max(e);
            assert!(
                e < RESIDUE_VS_QUADRATURE_TOL,
                "V = {v}, f = {f}: {a} vs {}",
                q.value
            );
        }
        eprintln!("V = {v}: worst residue/quadrature difference {worst:e}");
    }
}

/// Residues vs adaptive Gauss-Kronrod integrated to 1e-10, at single
/// points: the quadrature's own error with a margin of 10.
const RESIDUES_VS_QUADRATURE_AT_POINTS: f64 = 1e-9;
/// Residues or quadrature vs the closed form at V = 0: the residues are exact
/// (rounding of the degree-8 roots), the quadrature within its 1e-10 with a
/// margin of 10.
const STATIONARY_CLOSED_FORM_AT_POINTS: f64 = 1e-9;

/// The three ways to the rail receptance agree at the contact resonance
/// (1050 Hz) and below the first cut-on (50 Hz), stationary and at 84 m/s
/// (the closed form exists at V = 0 only). (Replaces a track test that only
/// printed these numbers.)
#[test]
fn residues_quadrature_and_closed_form_agree_at_the_sample_points() {
    let params = TrackParams::default().physics();
    let t = SlabTrack::new(&params).unwrap();
    let rel = |a: Complex64, b: Complex64| (a - b).norm() / b.norm();
    for (f, v) in [(1050.0, 0.0), (1050.0, 84.0), (50.0, 84.0), (50.0, 0.0)] {
        let w = TWO_PI * f;
        let a = t.receptance(w, v).unwrap();
        let q = residues::quadrature(&t, w, v, 1e-10).unwrap();
        assert!(q.evaluations > 0);
        let e = rel(a, q.value);
        assert!(
            e < RESIDUES_VS_QUADRATURE_AT_POINTS,
            "f = {f} Hz, V = {v} m/s: residues {a:e}, quadrature {:e}: {e:e}",
            q.value
        );
        if v == 0.0 {
            let cf = slab_stationary_receptance(&params, w);
            for (what, x) in [("residues", a), ("quadrature", q.value)] {
                let e = rel(x, cf);
                assert!(
                    e < STATIONARY_CLOSED_FORM_AT_POINTS,
                    "f = {f} Hz: {what} {x:e} vs closed form {cf:e}: {e:e}"
                );
            }
        }
    }
}

/// The `quadrature` crate (double-exponential rule), used only as an
/// independent cross-check with explicit breakpoints: its error estimate
/// is checked and it must agree to 1e-6.
#[test]
fn residues_match_the_quadrature_crate() {
    let t = SlabTrack::new(&TrackParams::default().physics()).unwrap();
    for (f, v) in [(50.0, 84.0), (252.0, 30.0), (1050.0, 84.0), (3000.0, 0.0)] {
        let w = TWO_PI * f;
        let a = t.receptance(w, v).unwrap();
        let mut rx = t.residues(v).unwrap();
        rx.evaluate(w).unwrap();
        // breakpoints at each peak and at +-1, +-4 half-widths around it, so
        // that every segment sees a smooth part of the Lorentzian-like peak
        let mut br: Vec<f64> = Vec::new();
        for z in rx.roots() {
            for m in [-4.0, -1.0, 0.0, 1.0, 4.0] {
                br.push(z.re + m * z.im.abs());
            }
        }
        br.push(0.0);
        br.sort_by(f64::total_cmp);
        // map the tails: k = b +- s/(1-s)
        let h =
            |k: f64| t.flexibility(Complex64::new(k, 0.0), Complex64::new(w + k * v, 0.0)) / TWO_PI;
        let mut total = Complex64::new(0.0, 0.0);
        let scale = a.norm();
        let mut seg = |fun: &dyn Fn(f64) -> Complex64, a: f64, b: f64| {
            if b <= a {
                return;
            }
            for part in [0, 1] {
                let r = quadrature::double_exponential::integrate(
                    // its target is an absolute error: integrate alpha-scaled values
                    |x| {
                        if part == 0 {
                            fun(x).re / scale
                        } else {
                            fun(x).im / scale
                        }
                    },
                    a,
                    b,
                    1e-12,
                );
                // its own error estimate must claim the accuracy needed
                assert!(
                    r.error_estimate <= 1e-9,
                    "[{a:e}, {b:e}]: {:e} +- {:e}",
                    r.integral,
                    r.error_estimate
                );
                if part == 0 {
                    total.re += r.integral * scale;
                } else {
                    total.im += r.integral * scale;
                }
            }
        };
        for wdw in br.windows(2) {
            seg(&h, wdw[0], wdw[1]);
        }
        let (lo, hi) = (br[0], br[br.len() - 1]);
        seg(
            &|s: f64| h(hi + s / (1.0 - s)) / ((1.0 - s) * (1.0 - s)),
            0.0,
            1.0 - 1e-12,
        );
        seg(
            &|s: f64| h(lo - s / (1.0 - s)) / ((1.0 - s) * (1.0 - s)),
            0.0,
            1.0 - 1e-12,
        );
        assert!(
            (total - a).norm() < RESIDUE_VS_QUADRATURE_TOL * a.norm(),
            "f = {f}, V = {v}: {total} vs {a}"
        );
    }
}

/// `Im alpha <= 0` for `omega > 0` (passivity, `e^{i omega t}`): an
/// identity for the stationary track and the wheelset.
#[test]
fn passivity_and_conjugate_symmetry() {
    let t = SlabTrack::new(&TrackParams::default().physics()).unwrap();
    let ws = Wheelset::new(&WheelsetParams::default().physics())
        .unwrap()
        .modal()
        .unwrap();
    for i in 0..200 {
        let f = 10f64.powf(i as f64 / 199.0 * 3.7);
        let w = TWO_PI * f;
        assert!(t.receptance(w, 0.0).unwrap().im <= 0.0, "track f = {f}");
        assert!(ws.receptance(w).im <= 0.0, "wheel f = {f}");
        for v in [0.0, 30.0, 84.0] {
            let a = t.receptance(w, v).unwrap();
            let b = t.receptance(-w, v).unwrap();
            assert!((b - a.conj()).norm() < 1e-12 * a.norm(), "f = {f}, V = {v}");
        }
    }
}

#[test]
fn polynomial_roots_pass_their_residual_check() {
    let t = SlabTrack::new(&TrackParams::default().physics()).unwrap();
    let mut rx = t.residues(84.0).unwrap();
    let mut num_p = Vec::new();
    let mut den = Vec::new();
    for f in [1.0, 63.0, 252.0, 1050.0, 5000.0] {
        let w = TWO_PI * f;
        rx.evaluate(w).unwrap();
        t.moving_polynomials(w, 84.0, &mut num_p, &mut den);
        assert_eq!(rx.roots().len(), 8);
        for z in rx.roots() {
            let r = wheelrail::math::poly::eval(&den, *z).norm()
                / wheelrail::math::poly::eval_scale(&den, *z);
            assert!(
                r < wheelrail::math::poly::ROOT_RESIDUAL_TOL,
                "f = {f}: |p(root)| = {r:e}"
            );
        }
        assert_eq!(rx.roots().iter().filter(|z| z.im > 0.0).count(), 4);
    }
}

#[test]
fn velocity_at_or_above_critical_is_refused() {
    let t = SlabTrack::new(&TrackParams::default().physics()).unwrap();
    let vcr = t.critical_speed();
    for v in [vcr, vcr * 1.5] {
        let e = t.receptance(100.0, v).unwrap_err();
        let s = e.to_string();
        assert!(s.contains("critical speed 455.87"), "{s}");
        assert!(matches!(
            e,
            wheelrail::Error::Parameter(wheelrail::ParameterError::AboveCriticalSpeed { .. })
        ));
    }
    assert!(t.receptance(100.0, 0.999 * vcr).is_ok());
}

// ---- wheelset ---------------------------------------------------------------

#[test]
fn wheelset_fe_matches_transfer_matrix_up_to_5_khz() {
    let ws = Wheelset::new(&WheelsetParams::default().physics()).unwrap();
    let tmm = ws.tmm_modes(5000.0).unwrap();
    // mesh: interdependent-interpolation Timoshenko elements of at most 2.5 mm
    let fe: Vec<_> = ws
        .fe_modes(0.0025)
        .unwrap()
        .into_iter()
        .filter(|m| m.frequency_hz <= 5000.0)
        .collect();
    assert_eq!(fe.len(), tmm.len());
    assert!(
        tmm.len() >= 8,
        "expected the symmetric modes up to 5 kHz, got {}",
        tmm.len()
    );
    for (a, b) in fe.iter().zip(&tmm).skip(1) {
        assert!(
            rel(a.frequency_hz, b.frequency_hz) < FE_VS_TMM_TOL,
            "{} vs {}",
            a.frequency_hz,
            b.frequency_hz
        );
        // mode values at the wheel converge alike (h^2)
        assert!(
            rel(a.wheel_value, b.wheel_value) < 10.0 * FE_VS_TMM_TOL,
            "{} vs {}",
            a.wheel_value,
            b.wheel_value
        );
    }
    // the rigid translation: 1/sqrt(M_ws)
    assert_relative_eq!(
        tmm[0].wheel_value,
        1.0 / ws.total_mass().sqrt(),
        max_relative = 1e-15
    );
}

/// The interdependent-interpolation element carries a constant shear
/// strain: its frequency error falls like h^2 (observed order 1.8..2.2).
#[test]
fn wheelset_fe_converges_at_second_order() {
    let ws = Wheelset::new(&WheelsetParams::default().physics()).unwrap();
    let tmm = ws.tmm_modes(5000.0).unwrap();
    let e = |h: f64| {
        let fe = ws.fe_modes(h).unwrap();
        rel(fe[8].frequency_hz, tmm[8].frequency_hz)
    };
    let order = (e(0.02) / e(0.01)).log2();
    assert!((1.8..2.2).contains(&order), "observed order {order}");
}

/// The banded inertia-count bisection and the dense eigensolver solve the
/// same FE pencil; both resolve the low modes to ~1e-12 (measured 2.4e-11
/// at most, on the first flexible mode): a margin of 40.
const FE_BANDED_VS_DENSE_TOL: f64 = 1e-9;

/// A wheelset with a brake disc between the wheels and heavier wheels than
/// the default: modes other than the default's.
fn wheelset_with_disc() -> Wheelset {
    let mut p = WheelsetParams::default();
    for b in p.bodies.iter_mut().filter(|b| b.role == BodyRole::Wheel) {
        b.mass_kg *= 1.3;
    }
    p.bodies.push(BodyParams {
        role: BodyRole::BrakeDisc,
        position_m: 0.5 * p.axle_length_m,
        mass_kg: 120.0,
        inertia_kg_m2: 5.0,
    });
    Wheelset::new(&p.physics()).unwrap()
}

/// The check of the modal plan (`Wheelset::modal`) uses the banded
/// eigenvalues of the two meshes: they equal the dense extrapolation.
#[test]
fn wheelset_banded_fe_frequencies_equal_the_dense_ones() {
    for ws in [
        Wheelset::new(&WheelsetParams::default().physics()).unwrap(),
        wheelset_with_disc(),
    ] {
        let f_max = ws.params().max_mode_frequency_hz;
        let banded = ws.fe_frequencies_extrapolated(0.01, f_max).unwrap();
        let dense: Vec<f64> = ws
            .fe_modes_extrapolated(0.01)
            .unwrap()
            .iter()
            .map(|m| m.frequency_hz)
            .filter(|&f| f <= f_max)
            .collect();
        assert_eq!(banded.len(), dense.len());
        assert!(banded.len() >= 5, "{banded:?}");
        assert_eq!(banded[0], 0.0);
        for (b, d) in banded.iter().zip(&dense).skip(1) {
            assert!(rel(*b, *d) < FE_BANDED_VS_DENSE_TOL, "{b} vs {d}");
        }
    }
}

/// Sylvester's law of inertia: the negative pivots of `K - sigma M` count
/// the dense eigenvalues below `sigma`, at every midpoint between two.
#[test]
fn wheelset_fe_inertia_counts_the_eigenvalues_below() {
    let ws = wheelset_with_disc();
    let pencil = ws.fe_pencil(0.02);
    let omegas: Vec<f64> = ws
        .fe_modes(0.02)
        .unwrap()
        .iter()
        .map(|m| m.omega())
        .collect();
    assert_eq!(omegas.len(), pencil.len());
    for k in 1..40 {
        let sigma = (0.5 * (omegas[k - 1] + omegas[k])).powi(2);
        assert_eq!(pencil.count_below(sigma), k, "sigma = {sigma:e}");
    }
    assert_eq!(pencil.count_below(-1.0), 0);
}

/// The modal plan's scan looks every `TMM_SCAN_STRIDE` steps and bisects
/// over the fine grid: the same roots bit for bit; a stride wider than the
/// gap between two modes loses both (what the FE count check catches).
#[test]
fn wheelset_strided_scan_finds_the_fine_scan_roots() {
    for ws in [
        Wheelset::new(&WheelsetParams::default().physics()).unwrap(),
        wheelset_with_disc(),
    ] {
        let f_max = ws.params().max_mode_frequency_hz;
        let fine = ws.tmm_modes(f_max).unwrap();
        let strided = ws
            .tmm_modes_scanned(f_max, wheelrail::wheelset::TMM_SCAN_STRIDE)
            .unwrap();
        assert_eq!(strided, fine);
        let coarse = ws.tmm_modes_scanned(f_max, 20_000).unwrap();
        assert!(coarse.len() < fine.len());
    }
}

/// A slender axle tends to the Euler-Bernoulli free-free frequencies; the
/// Timoshenko correction falls like (radius of gyration / length)^2.
#[test]
fn wheelset_tends_to_euler_bernoulli_when_slender() {
    let t = reference("closed_forms.toml");
    let bl = nums(&t, &["free_free_beam", "b_l"]);
    let d = 0.05;
    let mut errs = Vec::new();
    for l in [2.0, 4.0, 8.0] {
        // two wheels of negligible mass (1e-3 kg on a 30+ kg axle)
        let p = WheelsetParams {
            axle_length_m: l,
            axle_diameter_m: d,
            max_mode_frequency_hz: 1e5,
            contact_spacing_m: 0.5 * l,
            bodies: vec![
                BodyParams {
                    role: BodyRole::Wheel,
                    position_m: 0.25 * l,
                    mass_kg: 1e-3,
                    inertia_kg_m2: 1e-6,
                },
                BodyParams {
                    role: BodyRole::Wheel,
                    position_m: 0.75 * l,
                    mass_kg: 1e-3,
                    inertia_kg_m2: 1e-6,
                },
            ],
            ..WheelsetParams::default()
        };
        let ws = Wheelset::new(&p.physics()).unwrap();
        let (e, rho) = (p.young_modulus_pa, p.density_kg_per_m3);
        let a = std::f64::consts::PI * d * d / 4.0;
        let i = std::f64::consts::PI * d.powi(4) / 64.0;
        let f_eb = |b: f64| b * b / (TWO_PI * l * l) * (e * i / (rho * a)).sqrt();
        let f5 = f_eb(bl[4]) * 1.05;
        let modes = ws.tmm_modes(f5).unwrap();
        // symmetric modes are the 1st, 3rd and 5th roots
        let expect = [f_eb(bl[0]), f_eb(bl[2]), f_eb(bl[4])];
        assert_eq!(modes.len(), 4, "L = {l}");
        let err: Vec<f64> = modes[1..]
            .iter()
            .zip(&expect)
            .map(|(m, f)| rel(m.frequency_hz, *f))
            .collect();
        errs.push(err);
    }
    for n in 0..3 {
        let ratio1 = errs[0][n] / errs[1][n];
        let ratio2 = errs[1][n] / errs[2][n];
        assert!(
            (3.0..5.0).contains(&ratio1) && (3.0..5.0).contains(&ratio2),
            "mode {n}: {errs:?}"
        );
    }
    assert!(errs[2].iter().all(|e| *e < 2e-3), "{errs:?}");
}

#[test]
fn wheelset_receptance_identities() {
    let ws = Wheelset::new(&WheelsetParams::default().physics())
        .unwrap()
        .modal()
        .unwrap();
    for f in [5.0, 76.913, 300.0, 1247.0, 4000.0] {
        let w = TWO_PI * f;
        let a = ws.receptance(w);
        let b = ws.receptance(-w);
        assert_relative_eq!(b, a.conj(), max_relative = 1e-15);
    }
    // at low frequency the free rigid translation dominates: -2/(M w^2)
    let w = TWO_PI * 0.01;
    let a = ws.receptance(w);
    assert!(rel(a.re, -2.0 / (ws.total_mass() * w * w)) < 1e-6);
}

// ---- contact --------------------------------------------------------------

#[test]
fn hertz_constant_matches_elliptic_theory_values() {
    let t = reference("closed_forms.toml");
    let h = |k: &str| num(&t, &["hertz", k]);
    let c = hertz_constant(
        h("wheel_radius_m"),
        h("rail_crown_radius_m"),
        h("young_modulus_pa"),
        h("poisson_ratio"),
    )
    .unwrap();
    assert!(
        rel(c, h("hertz_constant_n_per_m1_5")) < FIVE_DIGIT_TOL,
        "{c:e}"
    );
    // sphere: exact formula, and the elliptic path tends to it as B/A -> 1
    let (e, nu, r) = (
        h("young_modulus_pa"),
        h("poisson_ratio"),
        h("sphere_radius_m"),
    );
    let estar = e / (2.0 * (1.0 - nu * nu));
    let sphere = 4.0 / 3.0 * estar * r.sqrt();
    assert!(rel(sphere, h("sphere_hertz_constant_n_per_m1_5")) < FIVE_DIGIT_TOL);
    assert!(rel(hertz_constant(r, r, e, nu).unwrap(), sphere) < EXACT_CLOSED_FORM_TOL);
    // near-circular ellipse through the eccentricity equation: C_H deviates
    // from the sphere value by O(B/A - 1)
    let near = hertz_constant(r * (1.0 + 1e-4), r, e, nu).unwrap();
    assert!(rel(near, sphere) < 1e-4, "{near:e} vs {sphere:e}");
    // swapping the radii swaps the curvatures: same constant
    let swapped = hertz_constant(h("rail_crown_radius_m"), h("wheel_radius_m"), e, nu).unwrap();
    assert!(rel(swapped, c) < 1e-12);
}

#[test]
fn contact_stiffness_and_static_compression() {
    let t = reference("closed_forms.toml");
    let h = |k: &str| num(&t, &["hertz", k]);
    let ct =
        Contact::from_constant(h("paper_hertz_constant_n_per_m1_5"), h("static_load_n")).unwrap();
    assert!(rel(ct.linear_stiffness(), h("linear_stiffness_n_per_m")) < FIVE_DIGIT_TOL);
    // delta_0 given as 82.10 um (4 digits)
    assert!(rel(ct.static_compression(), h("static_compression_m")) < 1e-4);
    // exact identities of the Hertz law
    let d0 = ct.static_compression();
    assert!(rel(ct.force(d0), ct.static_load()) < 1e-14);
    let dd = 1e-7 * d0;
    let k_num = (ct.force(d0 + dd) - ct.force(d0 - dd)) / (2.0 * dd);
    assert!(rel(k_num, ct.linear_stiffness()) < 1e-8);
    assert_eq!(ct.force(-1e-6), 0.0);
    assert_eq!(ct.force(0.0), 0.0);
}

// moved from the unit tests of `wheelset` (which may not read the configuration)
/// FE (1 cm IIE elements) vs exact transfer matrix: required <= 1e-4 by the
/// issue; the converged mesh reaches far below.
const FE_TMM_FREQ_TOL: f64 = 1e-4;

#[test]
fn fe_matches_tmm() {
    let ws = Wheelset::new(&WheelsetParams::default().physics()).unwrap();
    let fe = ws.fe_modes(0.0025).unwrap();
    let tmm = ws.tmm_modes(5000.0).unwrap();
    let fe: Vec<_> = fe
        .into_iter()
        .filter(|m| m.frequency_hz <= 5000.0)
        .collect();
    assert_eq!(fe.len(), tmm.len());
    for (a, b) in fe.iter().zip(&tmm) {
        eprintln!(
            "{:10.3} {:10.3}  {:.6e} {:.6e}",
            a.frequency_hz, b.frequency_hz, a.wheel_value, b.wheel_value
        );
    }
    for (a, b) in fe.iter().zip(&tmm).skip(1) {
        assert!((a.frequency_hz - b.frequency_hz).abs() < FE_TMM_FREQ_TOL * b.frequency_hz);
    }
}

/// The static closed form of the two-layer track (any rail beam, any slab
/// bending stiffness) against the Euler-Bernoulli closed form at `w = 0`,
/// against its own limits (`kGA -> inf` gives Euler-Bernoulli, `EI_2 -> 0`
/// the locally reacting slab), and against the track models' residue
/// receptance at rest and a vanishing frequency on all three beams of the
/// presets.
#[test]
fn two_layer_static_closed_form_meets_the_models_and_its_limits() {
    use wheelrail::validation::closed_forms::two_layer_static_receptance;
    let p = TrackParams::default().physics();
    let eb = two_layer_static_receptance(&p, None).unwrap();
    let cf = slab_stationary_receptance(&p, 0.0).re;
    assert_relative_eq!(eb, cf, max_relative = EXACT_CLOSED_FORM_TOL);
    // a very stiff shear joins the Euler-Bernoulli rail (relative change
    // about EI k^2 / kGA at the deflection's wavenumber, 1e-9 here)
    let stiff = two_layer_static_receptance(&p, Some(1e18)).unwrap();
    assert_relative_eq!(stiff, eb, max_relative = 1e-8);
    // a vanishing slab bending stiffness joins the locally reacting slab
    let soft = SlabTrackParams {
        slab_bending_stiffness_n_m2: 1e-3,
        ..p
    };
    let zero = SlabTrackParams {
        slab_bending_stiffness_n_m2: 0.0,
        ..p
    };
    let a_soft = two_layer_static_receptance(&soft, None).unwrap();
    let a_zero = two_layer_static_receptance(&zero, None).unwrap();
    assert_relative_eq!(a_soft, a_zero, max_relative = 1e-6);
    // the models (residues at V = 0, 1e-3 Hz) on slab and both ballasted beams
    for name in ["slab", "ballasted"] {
        let cfg = wheelrail::config::Config::preset(name).unwrap();
        let kga = cfg.track.rail_shear().map(|s| s.shear_stiffness_n);
        let track = cfg.track.track().unwrap();
        let model = track.receptance(TWO_PI * 1e-3, 0.0).unwrap().re;
        let closed = two_layer_static_receptance(&cfg.track.physics(), kga).unwrap();
        assert_relative_eq!(model, closed, max_relative = STATIC_MODEL_TOL);
    }
}

/// The residue receptance at 1e-3 Hz against the static closed form: the
/// frequency's own effect (`m w^2 / k ~ 1e-10`) and the roots' rounding.
const STATIC_MODEL_TOL: f64 = 1e-8;
