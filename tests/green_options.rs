//! The default options of the track Green's function are converged (moved
//! from the unit tests of `green`, which may not read the configuration).

use wheelrail::config::TrackParams;
use wheelrail::green::{GreenOptions, TrackGreen};
/// Largest weight difference from the 8-alias reference, relative to
/// the largest weight, of the default options and of coarser grids: the
/// truncation after one alias (2e-10 measured) with a margin of 5.
const DEFAULTS_VS_REFERENCE: f64 = 1e-9;

/// The default options are converged: folding more aliases, a finer
/// geometric grid or a wider exact band moves the weights by less than
/// [`DEFAULTS_VS_REFERENCE`] of their peak, while no alias at all is
/// measurably worse; every variant keeps its own tail bound.
#[test]
fn default_green_options_are_converged() {
    let t = TrackParams::default().model().unwrap();
    let dt = 4e-6;
    let n = 1 << 16;
    let green = |opts: GreenOptions| {
        let g = TrackGreen::new(&t, 84.0, dt, n, &opts).unwrap();
        assert!(
            g.diagnostics().tail_ratio <= opts.tail_tolerance,
            "{opts:?}: {:?}",
            g.diagnostics()
        );
        g
    };
    let reference = green(GreenOptions {
        aliases: 8,
        max_aliases: 8,
        ..GreenOptions::default()
    });
    let peak = reference
        .weights()
        .iter()
        .fold(0.0f64, |a, b| a.max(b.abs()));
    let diff = |opts: GreenOptions| {
        green(opts)
            .weights()
            .iter()
            .zip(reference.weights())
            .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()))
            / peak
    };
    let aliases = |p: usize| {
        diff(GreenOptions {
            aliases: p,
            max_aliases: p,
            ..GreenOptions::default()
        })
    };
    let (d0, d1, d3) = (aliases(0), aliases(1), aliases(3));
    assert_eq!(GreenOptions::default().aliases, 1);
    assert!(d1 < DEFAULTS_VS_REFERENCE, "default: {d1:e}");
    // the folding converges, and the one alias of the default matters
    assert!(d3 < d1 && d1 < d0, "{d0:e} {d1:e} {d3:e}");
    assert!(d0 > 10.0 * d1, "no alias: {d0:e} vs one: {d1:e}");
    for coarser in [
        GreenOptions {
            exact_up_to_hz: 1500.0,
            ..GreenOptions::default()
        },
        GreenOptions {
            points_per_octave: 16,
            ..GreenOptions::default()
        },
    ] {
        let d = diff(coarser);
        assert!(d < DEFAULTS_VS_REFERENCE, "{coarser:?}: {d:e}");
    }
}

/// Largest weight difference of the default (adaptive) folding from a
/// fixed 48-alias reference on the ballasted track, relative to the
/// largest weight: the leak tolerance before `t = 0` (1e-8 of the peak),
/// which bounds the ringing the truncation leaves on both sides of
/// `t = 0`, with a margin of 3.
const ADAPTIVE_FOLDING_VS_REFERENCE: f64 = 3e-8;

/// A Timoshenko rail with Kelvin-Voigt damping (the ballasted preset)
/// has a remainder `alpha_B` falling only like `W^-2`: one alias leaves
/// 1.3e-5 of the peak ringing at the Nyquist frequency about `t = 0`,
/// which no FFT period removes (the period grew to 15.6 s at 84 m/s
/// before the folding adapted). The adaptive folding reaches the
/// reference within [`ADAPTIVE_FOLDING_VS_REFERENCE`] with a window set by
/// the decay alone, and a single alias is measurably worse.
#[test]
fn adaptive_alias_folding_converges_on_a_timoshenko_rail() {
    let cfg = wheelrail::config::Config::preset("ballasted").unwrap();
    let track = cfg.track.track().unwrap();
    let (v, dt, n) = (84.0, 7.44e-6, 1 << 15);
    let green = |opts: GreenOptions| TrackGreen::new(track.as_ref(), v, dt, n, &opts).unwrap();
    let auto = green(GreenOptions::default());
    let reference = green(GreenOptions {
        aliases: 48,
        max_aliases: 48,
        ..GreenOptions::default()
    });
    let one = green(GreenOptions {
        aliases: 1,
        max_aliases: 1,
        max_fft_len: 1 << 17,
        ..GreenOptions::default()
    });
    let peak = reference
        .weights()
        .iter()
        .fold(0.0f64, |a, b| a.max(b.abs()));
    let diff = |g: &TrackGreen| {
        g.weights()
            .iter()
            .zip(reference.weights())
            .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()))
            / peak
    };
    let d = auto.diagnostics();
    assert!(d.aliases > 1, "{d:?}");
    assert!(
        d.tail_ratio <= GreenOptions::default().tail_tolerance,
        "{d:?}"
    );
    assert!(d.window_s < 1.0, "{d:?}");
    let (d_auto, d_one) = (diff(&auto), diff(&one));
    assert!(
        d_auto < ADAPTIVE_FOLDING_VS_REFERENCE,
        "adaptive: {d_auto:e}"
    );
    assert!(
        d_one > 100.0 * d_auto,
        "one alias: {d_one:e} vs adaptive {d_auto:e}"
    );
    eprintln!(
        "aliases {} window {} s: {d_auto:e}, one alias {d_one:e}",
        d.aliases, d.window_s
    );
}

/// Largest weight difference of the kernel from the decay-sized first
/// window against the one found after the 0.125 s trial window, relative
/// to the largest weight: both end on the same period, and their exact
/// bands differ by their interpolation decisions (within `BAND_TOLERANCE`,
/// 1e-9 of `|alpha_r|`; 2.9e-13 measured at 84 m/s).
const DECAY_WINDOW_VS_TRIAL: f64 = 1e-9;

/// The first window sized by the track's slowest free decay
/// (`GreenOptions::decay_window`) skips the trial window on the slab track
/// at 84 m/s and gives the same kernel; on the ballasted track it is
/// shorter than the 0.125 s start and changes nothing; on a lightly damped
/// ground it is capped where the run needs no longer window.
#[test]
fn decay_sized_first_window_gives_the_trial_windows_kernel() {
    use wheelrail::track::Track;
    let slab = TrackParams::default().model().unwrap();
    let rate = slab.free_decay_rate_per_s().unwrap();
    let (dt, n) = (7.44e-6, 1 << 16);
    let green = |track: &dyn Track, decay_window: bool| {
        let opts = GreenOptions {
            decay_window,
            ..GreenOptions::default()
        };
        TrackGreen::new(track, 84.0, dt, n, &opts).unwrap()
    };
    let (hint, trial) = (green(&slab, true), green(&slab, false));
    let (dh, dtr) = (hint.diagnostics(), trial.diagnostics());
    assert_eq!(dh.window_s, dtr.window_s, "{dh:?} vs {dtr:?}");
    assert!(
        dh.receptance_evaluations < dtr.receptance_evaluations,
        "{dh:?} vs {dtr:?}"
    );
    assert!(dh.tail_ratio <= GreenOptions::default().tail_tolerance);
    let peak = trial.weights().iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let d = hint
        .weights()
        .iter()
        .zip(trial.weights())
        .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()))
        / peak;
    assert!(d <= DECAY_WINDOW_VS_TRIAL, "{d:e}");
    eprintln!(
        "slowest free decay {rate:.2} 1/s, window {} s, evaluations {} vs {}: {d:e}",
        dh.window_s, dh.receptance_evaluations, dtr.receptance_evaluations
    );
    let cfg = wheelrail::config::Config::preset("ballasted").unwrap();
    let ballasted = cfg.track.track().unwrap();
    let (bh, bt) = (
        green(ballasted.as_ref(), true),
        green(ballasted.as_ref(), false),
    );
    assert_eq!(bh.weights(), bt.weights());
    // a ground damped 100 times less decays over tens of seconds: the
    // first window stops where a longer one adds nothing for the run (its
    // first half twice the run), as the later windows do
    let light = TrackParams {
        ground_damping_n_s_per_m2: 1e3,
        ..TrackParams::default()
    }
    .model()
    .unwrap();
    let n = 1 << 14;
    let cap = 4.0 * n as f64 * dt * (1.0 + 1e-12);
    let light_green = |decay_window: bool| {
        let opts = GreenOptions {
            decay_window,
            ..GreenOptions::default()
        };
        TrackGreen::new(&light, 84.0, dt, n, &opts).unwrap()
    };
    let (lh, lt) = (light_green(true), light_green(false));
    assert!(lh.diagnostics().window_s <= cap, "{:?}", lh.diagnostics());
    assert_eq!(lh.diagnostics().window_s, lt.diagnostics().window_s);
}
