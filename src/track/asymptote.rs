//! Short-time starts of the rail Green's function at the contact: the
//! analytic part the time domain integrates exactly (docs/model.md §3, §5,
//! §10). Each rail model supplies its own: [`EulerBernoulliStart`] (lossless
//! Euler-Bernoulli, `g_A ~ sqrt(t)`), [`EulerBernoulliKelvinVoigtStart`]
//! (`g_A ~ t^(3/4)` for `t << tau`, then `sqrt(t)`), [`TimoshenkoStart`]
//! (the shear wave: a jump `1 / (2 sqrt(m kGA))`, rounded over `tau` with
//! Kelvin-Voigt damping).

use num_complex::Complex64;
use rayon::prelude::*;

use crate::math::numerics::{csqrt, gauss_legendre};

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

/// The analytic start `g_A(t)` of a rail Green's function and its
/// receptance `alpha_A(W)`, chosen so that the remainder
/// `alpha_r - alpha_A` falls fast enough at high frequency for a plain FFT.
pub trait ShortTimeStart: Send + Sync + std::fmt::Debug {
    /// `alpha_A(W)`, m/N, at the frequency `W` (rad/s, >= 0).
    fn receptance(&self, w: f64) -> Complex64;
    /// `g_A(t)`, m/(N s) (0 for `t <= 0`).
    fn green(&self, t: f64) -> f64;
    /// Exact convolution weights of `g_A` against the unit hats of half
    /// width `dt` (s), `n` weights, m/N.
    fn weights(&self, dt: f64, n: usize) -> Vec<f64>;
    /// `b s(W)` for a remainder value `b = (alpha_r - alpha_A)(W)`, with the
    /// scale `s(W)` that makes the remainder smooth and slowly varying in
    /// `ln W` at high frequency (what the remainder's interpolant holds).
    fn scale_remainder(&self, b: Complex64, w: f64) -> Complex64;
    /// The inverse of [`Self::scale_remainder`]: `y / s(W)`.
    fn unscale_remainder(&self, y: Complex64, w: f64) -> Complex64;
    /// Decay rate of `g_A`, 1/s.
    fn decay_rate(&self) -> f64;
}

/// Smallest decay rate of the analytic part, 1/s (when the rail damping is
/// very light, `g_A` must still decay within the FFT window).
const MIN_GAMMA: f64 = 100.0;

/// The start of an Euler-Bernoulli rail (`EI`, `m`, damping `c` acting on
/// the rail): the free rail at the shifted frequency `W - i gamma`,
/// `alpha_A(W) = sqrt(2) / (4 EI^(1/4) m^(3/4)) (i W + gamma)^(-3/2)`,
/// `g_A(t) = e^{-gamma t} sqrt(t) / (sqrt(2 pi) (EI m^3)^(1/4))`; with
/// `gamma = c / (2 m)` it also cancels the damping term of the
/// high-frequency expansion, so `alpha_r - alpha_A` falls like `W^(-5/2)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerBernoulliStart {
    gamma: f64,
    c_a: f64,
    c_g: f64,
}

impl EulerBernoulliStart {
    /// The start of a rail of bending stiffness `ei` (N m^2), mass `m`
    /// (kg/m) with the viscous damping `c` (N s/m^2) acting on it.
    pub fn new(ei: f64, m: f64, c: f64) -> Self {
        let gamma = (c / (2.0 * m)).max(MIN_GAMMA);
        let c_a = std::f64::consts::SQRT_2 / (4.0 * ei.powf(0.25) * m.powf(0.75));
        let c_g = 1.0 / ((TWO_PI).sqrt() * (ei * m * m * m).powf(0.25));
        EulerBernoulliStart { gamma, c_a, c_g }
    }
}

impl ShortTimeStart for EulerBernoulliStart {
    fn receptance(&self, w: f64) -> Complex64 {
        // (gamma + i w)^(-3/2) without powf: z^-1.5 = 1/(z sqrt z), the
        // real-formula root (Re z = gamma > 0: away from the cut)
        let z = Complex64::new(self.gamma, w);
        self.c_a / (z * csqrt(z))
    }

    fn green(&self, t: f64) -> f64 {
        if t <= 0.0 {
            0.0
        } else {
            self.c_g * (-self.gamma * t).exp() * t.sqrt()
        }
    }

    /// 8-point Gauss-Legendre on each half of the hat (`s = dt u^2` on
    /// `[0, dt]` to absorb the square root); zero once below 1e-18 of the
    /// peak.
    fn weights(&self, dt: f64, n: usize) -> Vec<f64> {
        let (c_g, gamma) = (self.c_g, self.gamma);
        let (gx, gw) = gauss_legendre(8);
        let g = |s: f64| c_g * (-gamma * s).exp() * s.sqrt();
        // integral of g(s) * (linear weight) over [a, b]
        let seg = |a: f64, b: f64, hat: &dyn Fn(f64) -> f64| -> f64 {
            let (c, h) = (0.5 * (a + b), 0.5 * (b - a));
            gx.iter()
                .zip(&gw)
                .map(|(x, w)| w * h * g(c + h * x) * hat(c + h * x))
                .sum()
        };
        let first = |hat: &dyn Fn(f64) -> f64| -> f64 {
            // [0, dt] with s = dt u^2, ds = 2 dt u du
            gx.iter()
                .zip(&gw)
                .map(|(x, w)| {
                    let u = 0.5 * (x + 1.0);
                    let s = dt * u * u;
                    0.5 * w * g(s) * hat(s) * 2.0 * dt * u
                })
                .sum()
        };
        let mut out = vec![0.0; n];
        if n == 0 {
            return out;
        }
        out[0] = first(&|s| 1.0 - s / dt);
        let mut peak: f64 = out[0].abs();
        for (m, o) in out.iter_mut().enumerate().skip(1) {
            let tm = m as f64 * dt;
            let left = if m == 1 {
                first(&|s| s / dt)
            } else {
                seg(tm - dt, tm, &|s| 1.0 - (tm - s) / dt)
            };
            let right = seg(tm, tm + dt, &|s| 1.0 - (s - tm) / dt);
            *o = left + right;
            peak = peak.max(o.abs());
            if o.abs() < 1e-18 * peak && gamma * tm > 10.0 {
                break;
            }
        }
        out
    }

    /// `s = (gamma + i W)^(5/2)`, as `z^2 sqrt(z)`.
    fn scale_remainder(&self, b: Complex64, w: f64) -> Complex64 {
        let z = Complex64::new(self.gamma, w);
        b * z * z * csqrt(z)
    }

    fn unscale_remainder(&self, y: Complex64, w: f64) -> Complex64 {
        let z = Complex64::new(self.gamma, w);
        y / (z * z * csqrt(z))
    }

    fn decay_rate(&self) -> f64 {
        self.gamma
    }
}

/// Gamma(7/4).
const GAMMA_7_4: f64 = 0.919_062_526_848_883_3;
/// Gamma(3/2) = sqrt(pi) / 2.
const GAMMA_3_2: f64 = 0.886_226_925_452_758;

/// Kummer's function `M(c; a + c; -x)` for `x >= 0` (`a, c > 0`), in two
/// parts: for `x <= KUMMER_SWITCH` Kummer's transformation
/// `e^{-x} M(a; a + c; x)`, whose series of positive terms
/// [`kummer_series`] sums (without the `e^{-x}`); above it the asymptotic
/// series `Gamma(a+c)/Gamma(a) x^{-c} sum_s (c)_s (1-a)_s / s! x^{-s}`
/// (DLMF 13.7.2; the other part is `O(e^{-x})`, below 1e-17 of it), whose
/// sum [`asymptotic_sum`] gives (without the factor before it).
const KUMMER_SWITCH: f64 = 40.0;

/// `M(a; a + c; x)` by its series, `x <= KUMMER_SWITCH`.
fn kummer_series(a: f64, c: f64, x: f64) -> f64 {
    let (mut term, mut sum) = (1.0, 1.0);
    let mut n = 0.0;
    loop {
        term *= (a + n) / (a + c + n) * x / (n + 1.0);
        sum += term;
        n += 1.0;
        if n > x && term <= 1e-17 * sum {
            break;
        }
    }
    sum
}

/// `sum_s (c)_s (1-a)_s / s! x^{-s}`, `x > KUMMER_SWITCH`, up to its
/// smallest term.
fn asymptotic_sum(a: f64, c: f64, x: f64) -> f64 {
    let (mut term, mut sum) = (1.0f64, 1.0f64);
    for s in 0..200 {
        let s = s as f64;
        let next = term * (c + s) * (1.0 - a + s) / ((s + 1.0) * x);
        if next.abs() >= term.abs() || next.abs() <= 1e-17 * sum.abs() {
            sum += if next.abs() < term.abs() { next } else { 0.0 };
            break;
        }
        term = next;
        sum += term;
    }
    sum
}

/// A start of the form `alpha_A(W) = C p^{-a} (tau (p + b))^{-c}`,
/// `p = gamma + i W`, whose Green's function is
/// `g_A(t) = C e^{-gamma t} tau^{-c} t^{a+c-1} M(c; a+c; -b t) / Gamma(a+c)`
/// (the Laplace pair of `p^{-a} (p + b)^{-c}`), with `b = 1/tau - gamma`
/// (so that `tau (p + b) = 1 + i W tau` exactly) when `gamma tau <= 1/2`,
/// else `b = 1/tau`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct KelvinVoigtLaw {
    amplitude: f64,
    /// Exponent of `p`: 3/2 (Euler-Bernoulli) or 1 (Timoshenko).
    a: f64,
    /// Exponent of the Kelvin-Voigt factor: 1/4 or 1/2.
    c: f64,
    gamma: f64,
    tau: f64,
    b: f64,
    /// `C tau^{-c} / Gamma(a + c)`, the factor of `t^{a+c-1} e^{-(gamma+b) t}`
    /// times Kummer's series below the switch.
    near: f64,
    /// `C tau^{-c} b^{-c} / Gamma(a)`, the factor of `t^{a-1} e^{-gamma t}`
    /// times the asymptotic sum above it.
    far: f64,
}

impl KelvinVoigtLaw {
    fn new(amplitude: f64, euler_bernoulli: bool, gamma: f64, tau: f64) -> Self {
        let (a, c, gamma_ac, gamma_ratio) = if euler_bernoulli {
            (1.5, 0.25, GAMMA_7_4, GAMMA_7_4 / GAMMA_3_2)
        } else {
            (1.0, 0.5, GAMMA_3_2, GAMMA_3_2)
        };
        let b = if gamma * tau <= 0.5 {
            1.0 / tau - gamma
        } else {
            1.0 / tau
        };
        let near = amplitude * tau.powf(-c) / gamma_ac;
        KelvinVoigtLaw {
            amplitude,
            a,
            c,
            gamma,
            tau,
            b,
            near,
            far: near * gamma_ratio * b.powf(-c),
        }
    }

    /// `p^{-a}` and `z^{-c}` (`z = tau (p + b)`) at `W`.
    fn factors(&self, w: f64) -> (Complex64, Complex64, Complex64) {
        let p = Complex64::new(self.gamma, w);
        let z = self.tau * (p + self.b);
        // the real-formula root (Re p, Re z > 0: away from the cut)
        let pa = if self.a == 1.5 { p * csqrt(p) } else { p };
        let zc = if self.c == 0.25 {
            csqrt(csqrt(z))
        } else {
            csqrt(z)
        };
        (p, pa, zc)
    }

    fn receptance(&self, w: f64) -> Complex64 {
        let (_, pa, zc) = self.factors(w);
        self.amplitude / (pa * zc)
    }

    /// `g_A(t)` without `powf`: `a + c - 1` is 3/4 or 1/2 and `a - 1` is
    /// 1/2 or 0.
    fn green(&self, t: f64) -> f64 {
        if t <= 0.0 {
            return 0.0;
        }
        let x = self.b * t;
        let st = t.sqrt();
        if x <= KUMMER_SWITCH {
            let power = if self.c == 0.25 { st * st.sqrt() } else { st };
            self.near
                * (-(self.gamma + self.b) * t).exp()
                * power
                * kummer_series(self.a, self.c, x)
        } else {
            let power = if self.a == 1.5 { st } else { 1.0 };
            self.far * (-self.gamma * t).exp() * power * asymptotic_sum(self.a, self.c, x)
        }
    }

    /// Weights by Gauss-Legendre (10 points) in `u = s^(1/q)` on every step
    /// `[k dt, (k+1) dt]`, `q = 4` (`t^{3/4}` start) or 2 (`t^{1/2}`), where
    /// the integrand is a polynomial times an entire function; the steps
    /// before `100 tau` are cut into 8 pieces (the start bends on the scale
    /// `tau`). One set of nodes per step gives both half hats it carries
    /// (the falling one of weight `k` and the rising one of weight `k + 1`);
    /// zero once below 1e-18 of the peak after `gamma t > 10`.
    fn weights(&self, dt: f64, n: usize) -> Vec<f64> {
        let (gx, gw) = gauss_legendre(10);
        let quarter = self.c == 0.25;
        let root = |s: f64| if quarter { s.sqrt().sqrt() } else { s.sqrt() };
        // (integral of g (s - s0)/dt, integral of g (s1 - s)/dt) over [s0, s1]
        let step = |k: usize| -> (f64, f64) {
            let (s0, s1) = (k as f64 * dt, (k + 1) as f64 * dt);
            let pieces = if s1 < 100.0 * self.tau { 8 } else { 1 };
            let (u0, u1) = (root(s0), root(s1));
            let hu = (u1 - u0) / pieces as f64;
            let (mut rise, mut fall) = (0.0, 0.0);
            for j in 0..pieces {
                let (a, b) = (u0 + hu * j as f64, u0 + hu * (j + 1) as f64);
                let (cm, h) = (0.5 * (a + b), 0.5 * (b - a));
                for (x, wgt) in gx.iter().zip(&gw) {
                    let u = cm + h * x;
                    // s = u^q, ds = q u^(q-1) du
                    let (s, jac) = if quarter {
                        let u2 = u * u;
                        (u2 * u2, 4.0 * u2 * u)
                    } else {
                        (u * u, 2.0 * u)
                    };
                    let f = wgt * h * self.green(s) * jac;
                    rise += f * ((s - s0) / dt);
                    fall += f * ((s1 - s) / dt);
                }
            }
            (rise, fall)
        };
        let mut out = vec![0.0; n];
        let mut peak: f64 = 0.0;
        // the rising half hat of weight m, from step m - 1
        let mut rise_before = 0.0;
        // the steps are independent: a block of them in parallel, then
        // summed in order (the same values as one step after the other)
        for m0 in (0..n).step_by(KV_WEIGHT_BLOCK) {
            let m1 = (m0 + KV_WEIGHT_BLOCK).min(n);
            let steps: Vec<(f64, f64)> = (m0..m1).into_par_iter().map(step).collect();
            for (m, (rise, fall)) in (m0..m1).zip(steps) {
                let o = rise_before + fall;
                out[m] = o;
                rise_before = rise;
                peak = peak.max(o.abs());
                if o.abs() < 1e-18 * peak && self.gamma * (m as f64 * dt) > 10.0 {
                    return out;
                }
            }
        }
        out
    }
}

/// Steps of [`KelvinVoigtLaw::weights`] computed in parallel at a time
/// (40960 Gauss-Legendre points, a few milliseconds; at most one block is
/// computed beyond the last non-zero weight).
const KV_WEIGHT_BLOCK: usize = 4096;

/// The start of a Kelvin-Voigt Euler-Bernoulli rail (`EI* = EI (1 + i w tau)`,
/// mass `m`, pad damping `c` on the rail): the free rail's receptance
/// `sqrt(2) / (4 EI*^(1/4) m^(3/4)) (i W)^(-3/2)` at the shifted frequency,
/// `alpha_A(W) = sqrt(2) / (4 EI^(1/4) m^(3/4)) (gamma + i W)^(-3/2) (1 + i W tau)^(-1/4)`,
/// `gamma = c / (2m)`, which falls like `W^(-7/4)` once `W tau >> 1`.
/// Its Green's function (the Laplace pair of `p^(-3/2) (p + b)^(-1/4)`,
/// `b = 1/tau - gamma`):
/// `g_A(t) = C e^{-gamma t} tau^(-1/4) t^(3/4) M(1/4; 7/4; -b t) / Gamma(7/4)`,
/// `C = sqrt(2) / (4 EI^(1/4) m^(3/4))`, Kummer's `M`; it starts like
/// `t^(3/4)` (the rail is stiffened at high frequency) and joins the lossless
/// `sqrt(t)` start for `t >> tau`. The remainder `alpha_r - alpha_A` falls
/// like `alpha_A / W` (the pad's stiffness and the Doppler shift of the
/// damping, `tau k V`, are left in it), and is held as
/// `(alpha_r - alpha_A) (gamma + i W)^(5/2) (1 + i W tau)^(1/4)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerBernoulliKelvinVoigtStart {
    law: KelvinVoigtLaw,
}

impl EulerBernoulliKelvinVoigtStart {
    /// The start of a rail of bending stiffness `ei` (N m^2), mass `m`
    /// (kg/m) with the viscous damping `c` (N s/m^2) acting on it and the
    /// Kelvin-Voigt damping time `tau` (s, > 0).
    pub fn new(ei: f64, m: f64, c: f64, tau: f64) -> Self {
        let gamma = (c / (2.0 * m)).max(MIN_GAMMA);
        let c_a = std::f64::consts::SQRT_2 / (4.0 * ei.powf(0.25) * m.powf(0.75));
        EulerBernoulliKelvinVoigtStart {
            law: KelvinVoigtLaw::new(c_a, true, gamma, tau),
        }
    }
}

impl ShortTimeStart for EulerBernoulliKelvinVoigtStart {
    fn receptance(&self, w: f64) -> Complex64 {
        self.law.receptance(w)
    }

    fn green(&self, t: f64) -> f64 {
        self.law.green(t)
    }

    fn weights(&self, dt: f64, n: usize) -> Vec<f64> {
        self.law.weights(dt, n)
    }

    fn scale_remainder(&self, b: Complex64, w: f64) -> Complex64 {
        let (p, pa, zc) = self.law.factors(w);
        b * pa * p * zc
    }

    fn unscale_remainder(&self, y: Complex64, w: f64) -> Complex64 {
        let (p, pa, zc) = self.law.factors(w);
        y / (pa * p * zc)
    }

    fn decay_rate(&self) -> f64 {
        self.law.gamma
    }
}

/// The start of a Timoshenko rail (mass `m`, shear stiffness `kGA`, pad
/// damping `c` on the rail, Kelvin-Voigt damping time `tau >= 0`).
///
/// At high frequency the shear wave carries the point receptance: the two
/// free waves have `k_1^2 ~ m W^2 / kGA` and `k_2^2 ~ rhoI W^2 / EI`, with
/// amplitudes `a_j = -i B(k_j) / A'(k_j)`: `a_1 -> -i / (2 W sqrt(m kGA))`,
/// `a_2 = O(W^-3)` (the rotary-inertia wave). The rail then acts as a string
/// of tension `kGA`, whose moving-point receptance does not depend on `V`;
/// with the pad damping (`-m w^2 + i w c = -m (w - i gamma)^2 + m gamma^2`,
/// `gamma = c / (2m)`) and `kGA* = kGA (1 + i w tau)`:
///
/// `alpha_A(W) = 1 / (2 sqrt(m kGA) (gamma + i W) (1 + i W tau)^(1/2))`,
///
/// - `tau = 0`: `g_A(t) = e^{-gamma t} / (2 sqrt(m kGA))`, a jump at `t = 0`
///   (weights in closed form);
/// - `tau > 0`: `g_A(t) = e^{-gamma t} erf(sqrt(b t)) / (2 sqrt(m kGA) sqrt(tau b))`,
///   `b = 1/tau - gamma` (the Laplace pair of `p^-1 (p + b)^(-1/2)`), which
///   rises like `sqrt(t)` over the time `tau` to the same plateau.
///
/// The remainder falls like `alpha_A / W^2` (rotary-inertia wave, pad
/// stiffness, the shear cut-on `sqrt(kGA / rhoI)` far below) and is held as
/// `(alpha_r - alpha_A) (gamma + i W)^3 (1 + i W tau)^(1/2)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimoshenkoStart {
    amplitude: f64,
    gamma: f64,
    /// `None` for `tau = 0`.
    law: Option<KelvinVoigtLaw>,
}

impl TimoshenkoStart {
    /// The start of a rail of mass `m` (kg/m) and shear stiffness `kga` (N)
    /// with the viscous damping `c` (N s/m^2) acting on it and the
    /// Kelvin-Voigt damping time `tau` (s, >= 0).
    pub fn new(m: f64, kga: f64, c: f64, tau: f64) -> Self {
        let gamma = (c / (2.0 * m)).max(MIN_GAMMA);
        let amplitude = 1.0 / (2.0 * (m * kga).sqrt());
        TimoshenkoStart {
            amplitude,
            gamma,
            law: (tau > 0.0).then(|| KelvinVoigtLaw::new(amplitude, false, gamma, tau)),
        }
    }

    /// `g_A(0+)`, m/(N s): the jump `1 / (2 sqrt(m kGA))` of the lossless
    /// rail (0 with Kelvin-Voigt damping, whose start rises over `tau`).
    pub fn jump(&self) -> f64 {
        if self.law.is_some() {
            0.0
        } else {
            self.amplitude
        }
    }

    /// `p^3` and the Kelvin-Voigt factor `(1 + i W tau)^(1/2)` (1 for `tau = 0`).
    fn scale(&self, w: f64) -> Complex64 {
        let p = Complex64::new(self.gamma, w);
        match &self.law {
            Some(l) => {
                let (_, _, zc) = l.factors(w);
                p * p * p * zc
            }
            None => p * p * p,
        }
    }
}

/// `(e^{-a} - 1 + a) / a^2`, accurate near 0 (`a >= 0`).
fn exp_hat_first(a: f64) -> f64 {
    if a < 0.1 {
        // 1/2 - a/6 + a^2/24 - ...: 12 terms reach 1e-17 for a < 0.1
        let mut term = 0.5;
        let mut sum = term;
        for k in 3..15 {
            term *= -a / k as f64;
            sum += term;
        }
        sum
    } else {
        ((-a).exp() - 1.0 + a) / (a * a)
    }
}

impl ShortTimeStart for TimoshenkoStart {
    fn receptance(&self, w: f64) -> Complex64 {
        match &self.law {
            Some(l) => l.receptance(w),
            None => self.amplitude / Complex64::new(self.gamma, w),
        }
    }

    fn green(&self, t: f64) -> f64 {
        match &self.law {
            Some(l) => l.green(t),
            None if t <= 0.0 => 0.0,
            None => self.amplitude * (-self.gamma * t).exp(),
        }
    }

    /// `tau = 0`: `w_0 = C dt (e^{-a} - 1 + a) / a^2`,
    /// `w_m = C dt e^{-gamma m dt} (sinh(a/2) / (a/2))^2`, `a = gamma dt`;
    /// `tau > 0`: Gauss-Legendre in `u = sqrt(s)`.
    fn weights(&self, dt: f64, n: usize) -> Vec<f64> {
        if let Some(l) = &self.law {
            return l.weights(dt, n);
        }
        let mut out = vec![0.0; n];
        if n == 0 {
            return out;
        }
        let a = self.gamma * dt;
        out[0] = self.amplitude * dt * exp_hat_first(a);
        let sh = if a < 1e-4 {
            1.0 + a * a / 24.0
        } else {
            (0.5 * a).sinh() / (0.5 * a)
        };
        let f = self.amplitude * dt * sh * sh;
        for (m, o) in out.iter_mut().enumerate().skip(1) {
            let tm = m as f64 * dt;
            *o = f * (-self.gamma * tm).exp();
            if *o < 1e-18 * f && self.gamma * tm > 10.0 {
                break;
            }
        }
        out
    }

    fn scale_remainder(&self, b: Complex64, w: f64) -> Complex64 {
        b * self.scale(w)
    }

    fn unscale_remainder(&self, y: Complex64, w: f64) -> Complex64 {
        y / self.scale(w)
    }

    fn decay_rate(&self) -> f64 {
        self.gamma
    }
}
