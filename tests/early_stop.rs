//! A run with the automatic duration stops a stated number of whole cycles
//! into its steady state; its results agree with a run marched over a long
//! fixed duration within the steady-state tolerance, and a duration given by
//! the user is marched exactly.

use wheelrail::config::Config;
use wheelrail::system::System;
use wheelrail::time_domain::{run, RunSettings, STEADY_STOP_CYCLES};

/// The bound: a run stops within this many cycles of the start of
/// its steady state.
const MOST_CYCLES_PAST_THE_START: f64 = 20.0;
/// Samples the monitor reads past the end of the last cycle (the
/// refinement of its extrema) plus one for the rounding of a cycle's end.
const SAMPLES_PAST_THE_LAST_CYCLE: f64 = 3.0;

#[test]
fn the_automatic_duration_stops_at_the_steady_state() {
    let cfg = Config::default();
    let sys = System::from_config(&cfg).unwrap();
    for v in [30.0, 84.0] {
        let mut s = RunSettings::from_config(&cfg);
        s.velocity = v;
        let early = run(&sys, &s).unwrap().summary;
        s.duration = Some(2.0);
        let full = run(&sys, &s).unwrap().summary;
        assert_eq!(full.steps, (2.0 / full.time_step_s).round() as usize + 1);
        // marched: the steady start plus at least the stated cycles; the
        // window may hold more when the newest cycle of a beating transient
        // sat just outside the tolerance while the window grew behind it
        let marched = early.duration_s;
        eprintln!(
            "V = {v}: marched {marched} s, steady from {} s ({} cycles); full run steady from {} s",
            early.steady_state_start_s, early.steady_cycles, full.steady_state_start_s
        );
        assert!(early.steady_cycles >= STEADY_STOP_CYCLES);
        let period = 1.0 / early.excitation_frequency_hz;
        let bound = early.steady_state_start_s
            + MOST_CYCLES_PAST_THE_START * period
            + SAMPLES_PAST_THE_LAST_CYCLE * early.time_step_s;
        assert!(
            marched <= bound,
            "V = {v}: marched {marched} s, more than {MOST_CYCLES_PAST_THE_START} cycles past the steady start {} s",
            early.steady_state_start_s
        );
        assert!(
            early.steps < full.steps / 2,
            "{} vs {}",
            early.steps,
            full.steps
        );
        // the results agree within the steady-state tolerance of the amplitude
        let tol = s.steady_state_tolerance * full.dynamic_force_amplitude_n;
        for (a, b, what) in [
            (early.q_max_n, full.q_max_n, "Q_max"),
            (early.q_min_n, full.q_min_n, "Q_min"),
            (early.q_mean_n, full.q_mean_n, "mean Q"),
            (
                early.force_fundamental_amplitude_n,
                full.force_fundamental_amplitude_n,
                "fundamental",
            ),
        ] {
            assert!(
                (a - b).abs() <= tol,
                "V = {v}: {what} {a} vs {b} (tol {tol} N)"
            );
        }
    }
}
