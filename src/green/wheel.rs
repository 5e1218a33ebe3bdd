//! The wheel's convolution weights and its displacement under the contact
//! force (docs/model.md §5): each mode of the free-free wheelset and the
//! rigid translation in closed form.

use num_complex::Complex64;

use crate::wheelset::WheelsetModes;

/// `(e^x - 1 - x) / x^2`, accurate near 0.
fn phi2(x: Complex64) -> Complex64 {
    if x.norm() < 0.1 {
        // 1/2 + x/6 + x^2/24 + ...: 12 terms reach 1e-17 for |x| < 0.1
        let mut term = Complex64::new(0.5, 0.0);
        let mut sum = term;
        for k in 3..15 {
            term = term * x / k as f64;
            sum += term;
        }
        sum
    } else {
        (x.exp() - 1.0 - x) / (x * x)
    }
}

/// Convolution weights of the wheel Green's function `g_w` for the time
/// step `dt` (s), `n` weights, m/N: exact integrals of every modal term and
/// of the rigid translation against the hat functions.
pub fn wheel_weights(modes: &WheelsetModes, dt: f64, n: usize) -> Vec<f64> {
    let mut w = vec![0.0; n];
    if n == 0 {
        return w;
    }
    // rigid translation g = 2 t / M: w_0 = dt^2 / (3 M), w_m = 2 m dt^2 / M
    let m_tot = modes.total_mass();
    w[0] = dt * dt / (3.0 * m_tot);
    for (m, wm) in w.iter_mut().enumerate().skip(1) {
        *wm = 2.0 * m as f64 * dt * dt / m_tot;
    }
    let zeta = modes.damping_ratio();
    // per mode (x = lam dt, amp, factor, z = e^x); m >= 1 adds
    // amp Im(e^{lam m dt} dt 4 sinh^2(x/2) / x^2)
    let mut terms = Vec::with_capacity(modes.modes().len());
    for mode in modes.modes().iter().skip(1) {
        let wn = mode.omega();
        let wd = wn * (1.0 - zeta * zeta).sqrt();
        let amp = 2.0 * mode.wheel_value * mode.wheel_value / wd;
        let lam = Complex64::new(-zeta * wn, wd);
        let x = lam * dt;
        w[0] += amp * (dt * phi2(x)).im;
        let sh = (x * 0.5).sinh();
        let factor = dt * 4.0 * sh * sh / (x * x);
        terms.push((x, amp, factor, x.exp()));
    }
    // the modes of one weight together (independent recurrences; each
    // weight adds its modes in the same order as mode by mode would)
    let mut zm: Vec<Complex64> = terms.iter().map(|t| t.3).collect();
    for (m, wm) in w.iter_mut().enumerate().skip(1) {
        let refresh = m % 64 == 0;
        let mut acc = *wm;
        for (&(x, amp, factor, z), zm) in terms.iter().zip(zm.iter_mut()) {
            if refresh {
                // refresh the recurrence from the exact power
                *zm = (x * m as f64).exp();
            }
            acc += amp * (*zm * factor).im;
            *zm *= z;
        }
        *wm = acc;
    }
    w
}

/// The wheel displacement the force increments `q_j - q_ref` (N) cause:
/// `y[n] = sum_{j <= n} w_{n-j} (q_j - q_ref)` (m) with the weights of
/// [`wheel_weights`], by recursion over the modes in `O(N modes)` operations
/// and one output array (no FFT): the rigid translation through the running
/// sums `C_n = sum_{j<n} dq_j`, `R_n = R_{n-1} + C_n`, each mode through
/// `S_n = z (S_{n-1} + dq_{n-1})`, `z = e^{lambda dt}`. Equal to the
/// convolution with the weights up to rounding.
pub fn wheel_response(modes: &WheelsetModes, dt: f64, q: &[f64], q_ref: f64) -> Vec<f64> {
    let n = q.len();
    let m_tot = modes.total_mass();
    let rigid = 2.0 * dt * dt / m_tot;
    let mut w0 = dt * dt / (3.0 * m_tot);
    let zeta = modes.damping_ratio();
    // per mode: (z, amp * factor) so that the term is Im(c S_n)
    let mut poles = Vec::with_capacity(modes.modes().len());
    for mode in modes.modes().iter().skip(1) {
        let wn = mode.omega();
        let wd = wn * (1.0 - zeta * zeta).sqrt();
        let amp = 2.0 * mode.wheel_value * mode.wheel_value / wd;
        let x = Complex64::new(-zeta * wn, wd) * dt;
        w0 += amp * (dt * phi2(x)).im;
        let sh = (x * 0.5).sinh();
        let factor = dt * 4.0 * sh * sh / (x * x);
        poles.push((x.exp(), factor * amp));
    }
    let mut sums = vec![Complex64::new(0.0, 0.0); poles.len()];
    let (mut c, mut r) = (0.0, 0.0);
    let mut y = Vec::with_capacity(n);
    let mut prev = 0.0;
    for &qn in q {
        // advance the sums to step n with dq_{n-1} = prev
        c += prev;
        r += c;
        let mut modal = 0.0;
        for (s, &(z, amp)) in sums.iter_mut().zip(&poles) {
            *s = z * (*s + prev);
            modal += (amp * *s).im;
        }
        let dq = qn - q_ref;
        y.push(w0 * dq + rigid * r + modal);
        prev = dq;
    }
    y
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wheelset::Mode;

    /// Relative to `sum |w| |dq|`: the recursion and the direct sum differ
    /// by rounding only (a few ulp per step of the recursion).
    const RECURSION_TOL: f64 = 1e-12;

    /// The weights mode by mode, as [`wheel_weights`] computed them before
    /// it took the modes of one weight together.
    fn wheel_weights_by_mode(modes: &WheelsetModes, dt: f64, n: usize) -> Vec<f64> {
        let mut w = vec![0.0; n];
        let m_tot = modes.total_mass();
        w[0] = dt * dt / (3.0 * m_tot);
        for (m, wm) in w.iter_mut().enumerate().skip(1) {
            *wm = 2.0 * m as f64 * dt * dt / m_tot;
        }
        let zeta = modes.damping_ratio();
        for mode in modes.modes().iter().skip(1) {
            let wn = mode.omega();
            let wd = wn * (1.0 - zeta * zeta).sqrt();
            let amp = 2.0 * mode.wheel_value * mode.wheel_value / wd;
            let x = Complex64::new(-zeta * wn, wd) * dt;
            w[0] += amp * (dt * phi2(x)).im;
            let sh = (x * 0.5).sinh();
            let factor = dt * 4.0 * sh * sh / (x * x);
            let z = x.exp();
            let mut zm = z;
            for (m, wm) in w.iter_mut().enumerate().skip(1) {
                if m % 64 == 0 {
                    zm = (x * m as f64).exp();
                }
                *wm += amp * (zm * factor).im;
                zm *= z;
            }
        }
        w
    }

    fn test_modes() -> WheelsetModes {
        WheelsetModes::new(
            1460.0,
            vec![
                Mode {
                    frequency_hz: 0.0,
                    wheel_value: 0.026,
                },
                Mode {
                    frequency_hz: 77.0,
                    wheel_value: 2.6e-3,
                },
                Mode {
                    frequency_hz: 1250.0,
                    wheel_value: 1.9e-2,
                },
                Mode {
                    frequency_hz: 4500.0,
                    wheel_value: 1.1e-3,
                },
            ],
            0.01,
        )
    }

    /// Taking the modes of one weight together changes no bit.
    #[test]
    fn wheel_weights_are_those_mode_by_mode() {
        let modes = test_modes();
        for n in [1, 2, 63, 64, 65, 1000] {
            let a = wheel_weights(&modes, 7.4e-6, n);
            let b = wheel_weights_by_mode(&modes, 7.4e-6, n);
            assert_eq!(a.len(), b.len());
            for (m, (x, y)) in a.iter().zip(&b).enumerate() {
                assert_eq!(x.to_bits(), y.to_bits(), "n = {n}, weight {m}: {x} vs {y}");
            }
        }
    }

    /// The recursion of [`wheel_response`] equals the direct convolution
    /// with [`wheel_weights`] relative to `sum |w| |dq|` (rounding only).
    #[test]
    fn wheel_response_is_the_convolution_with_the_weights() {
        let modes = test_modes();
        let (dt, n, q_ref) = (7.4e-6, 3000, 7e4);
        let w = wheel_weights(&modes, dt, n);
        let q: Vec<f64> = (0..n)
            .map(|i| q_ref + 4e4 * (0.05 * i as f64).sin() + 3e3 * (0.7 * i as f64).cos())
            .collect();
        let y = wheel_response(&modes, dt, &q, q_ref);
        for k in 0..n {
            let (mut s, mut a) = (0.0, 0.0);
            for j in 0..=k {
                s += w[k - j] * (q[j] - q_ref);
                a += (w[k - j] * (q[j] - q_ref)).abs();
            }
            assert!(
                (y[k] - s).abs() <= RECURSION_TOL * a,
                "step {k}: {} vs {s}",
                y[k]
            );
        }
    }
}
