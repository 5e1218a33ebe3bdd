//! The impact forces of a discrete defect (docs/model.md §12): P1, the
//! short peak of the contact resonance right after the defect, and P2, the
//! later, lower-frequency peak of the wheel and track masses moving
//! together on the track stiffness.
//!
//! With `t_d` the time the contact reaches the defect's deepest point (the
//! joint, the middle of a flat or bump): `P1 = max Q` over
//! `[t_d, t_d + P1_WINDOW_S]`, `P2 = max Q` over
//! `(t_d + P1_WINDOW_S, t_d + P2_WINDOW_S]`.

/// End of the P1 window after the defect, s: the contact resonance of a
/// wheel on a rail (0.5..2 kHz) peaks within half a period, 0.25..1 ms.
pub const P1_WINDOW_S: f64 = 1.0e-3;
/// End of the P2 window, s: the P2 resonance (30..100 Hz on stiff to soft
/// track) peaks within a quarter period, 2.5..8 ms; 20 ms holds it.
pub const P2_WINDOW_S: f64 = 20.0e-3;

/// The impact peaks of one run.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ImpactPeaks {
    /// P1, N.
    pub p1_n: f64,
    /// Time of P1, s.
    pub p1_time_s: f64,
    /// P2, N.
    pub p2_n: f64,
    /// Time of P2, s.
    pub p2_time_s: f64,
}

/// The peaks of the force record `q` (N, step `dt` s) for a defect reached
/// at `t_defect` (s); a window outside the record gives `Q = NaN` there.
pub fn impact_peaks(q: &[f64], dt: f64, t_defect: f64) -> ImpactPeaks {
    let peak = |a: f64, b: f64| {
        let i0 = ((a / dt).ceil().max(0.0) as usize).min(q.len());
        let i1 = ((b / dt).floor().max(0.0) as usize + 1).min(q.len());
        q[i0..i1.max(i0)]
            .iter()
            .enumerate()
            .fold((f64::NAN, f64::NAN), |(m, t), (i, &x)| {
                if m.is_nan() || x > m {
                    (x, (i0 + i) as f64 * dt)
                } else {
                    (m, t)
                }
            })
    };
    let (p1, t1) = peak(t_defect, t_defect + P1_WINDOW_S);
    let (p2, t2) = peak(t_defect + P1_WINDOW_S + dt, t_defect + P2_WINDOW_S);
    ImpactPeaks {
        p1_n: p1,
        p1_time_s: t1,
        p2_n: p2,
        p2_time_s: t2,
    }
}

/// The Jenkins et al. (1974) P2 estimate (docs/model.md §12), N: static
/// load `q0` (N), unsprung mass per wheel `m_u` (kg), total dip angle
/// `two_alpha` (rad), speed `v` (m/s), the track's effective mass `m_t`
/// (kg), stiffness `k_t` (N/m) and damping `c_t` (N s/m) per wheel.
pub fn jenkins_p2(q0: f64, m_u: f64, two_alpha: f64, v: f64, m_t: f64, k_t: f64, c_t: f64) -> f64 {
    let m = m_u + m_t;
    q0 + two_alpha
        * v
        * (m_u / m).sqrt()
        * (1.0 - c_t * std::f64::consts::PI / (4.0 * (k_t * m).sqrt()))
        * (k_t * m_u).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The example's value is given to 4 digits.
    const JENKINS_EXAMPLE_TOL: f64 = 2e-4;

    #[test]
    fn peaks_in_their_windows() {
        let dt = 1e-4;
        let mut q = vec![70e3; 1000];
        q[10 + 5] = 200e3; // 0.5 ms after the defect at 1 ms
        q[10 + 60] = 120e3; // 6 ms after
        q[10 + 400] = 150e3; // outside both
        let p = impact_peaks(&q, dt, 1e-3);
        assert_eq!((p.p1_n, p.p2_n), (200e3, 120e3));
        assert!((p.p1_time_s - 1.5e-3).abs() < 1e-12 && (p.p2_time_s - 7e-3).abs() < 1e-12);
        // the formula: no damping, no track mass: Q0 + 2 alpha V sqrt(K M)
        let j = jenkins_p2(70e3, 500.0, 0.01, 30.0, 0.0, 1e8, 0.0);
        assert!((j - (70e3 + 0.3 * (1e8f64 * 500.0).sqrt())).abs() < 1e-6);
        // docs/verification.md §8: the worked example gives 370.5 kN
        let p2 = jenkins_p2(83.4e3, 750.0, 0.02, 200.0 / 3.6, 245.0, 150e6, 55.4e3);
        assert!((p2 / 370.5e3 - 1.0).abs() < JENKINS_EXAMPLE_TOL, "{p2}");
    }
}
