//! The closed-form far-field tail of the moving-load harmonics' wavenumber
//! integral (docs/model.md §11.3; checked against quadrature in the
//! harmonics' tests).

use num_complex::Complex64;

use super::lattice::cdiv;
use super::DiscreteTrack;

const ONE: Complex64 = Complex64::new(1.0, 0.0);

/// The leading large-`|k|` behaviour of the rail flexibility along the
/// load's frequency `w = Omega + k V` (m^2/N), with `d = 1 + i tau w`
/// and `w / k -> V`: `H_inf(k) = 1 / (k^n (a + b k))`,
/// - Euler-Bernoulli: `H0 -> 1 / (EI d k^4)`, `n = 4`,
///   `a = EI (1 + i tau Omega)`, `b = i EI tau V` (N m^2, N m^3);
/// - Timoshenko: `H0 -> 1 / (k^2 (kappa G A d - m V^2))` (the rotary
///   inertia's `rho I V^2` cancels between numerator and denominator),
///   `n = 2`, `a = kappa G A (1 + i tau Omega) - m V^2`,
///   `b = i kappa G A tau V` (N, N m).
///
/// The `p = 0` integrand decays like `H0 ~ H_inf` (its Floquet part and
/// the other harmonics faster, like `H0^2`): `H_inf` is subtracted from it
/// in the two tails `|k| > K` and its integral there added in closed form,
/// so the mapped tails hold only the faster-decaying remainder (for the
/// Timoshenko rail they would otherwise have to resolve a `k^-2` decay
/// reaching out to `k ~ 1 / (tau V)`).
pub(super) struct Tail {
    /// `n`: 2 or 4.
    n: i32,
    /// `a`, N m^(n-2).
    a: Complex64,
    /// `b`, N m^(n-1).
    b: Complex64,
    /// `K`, 1/m: the tails start at `|k| = K`.
    kmax: f64,
}

impl Tail {
    /// The tail term of the track's rail at `Omega` (rad/s), `V` (m/s)
    /// beyond `K = kmax` (1/m).
    pub(super) fn new(track: &DiscreteTrack, omega: f64, v: f64, kmax: f64) -> Self {
        let rail = &track.p.rail;
        let tau = rail.damping_time_s;
        let (n, c, shift) = match rail.shear {
            None => (4, rail.bending_stiffness_n_m2, 0.0),
            // below the critical speed m V^2 << kappa G A (V far below
            // the shear wave speed): Re a > 0, so Im(a / b) < 0 in
            // `integral`
            Some(sh) => (2, sh.shear_stiffness_n, rail.mass_kg_per_m * v * v),
        };
        Tail {
            n,
            a: Complex64::new(c - shift, c * tau * omega),
            b: Complex64::new(0.0, c * tau * v),
            kmax,
        }
    }

    /// `H_inf(k)`, m^2/N.
    #[inline(always)]
    pub(super) fn leading(&self, k: f64) -> Complex64 {
        cdiv(ONE, k.powi(self.n) * (self.a + self.b * k))
    }

    /// `int_{|k| > K} H_inf dk`, m/N, by the recurrence
    /// `I_n = (J_n - b I_(n-1)) / a`, `J_n = int_{|k| > K} k^-n dk`
    /// (`2 / ((n - 1) K^(n-1))` for even `n`, 0 for odd), from
    /// `I_1 = int 1 / (k (a + b k)) dk = (ln(1 + a / (b K)) - ln(1 - a / (b K))) / a`
    /// (0 for `b = 0`; `Im(a / b) < 0`: along each tail the logarithm's
    /// argument `1 + a / (b k)` keeps the sign of its imaginary part, so
    /// the principal branch is continuous and vanishes at infinity).
    pub(super) fn integral(&self) -> Complex64 {
        let kk = self.kmax;
        let mut i = if self.b.im == 0.0 {
            Complex64::new(0.0, 0.0)
        } else {
            let r = self.a / (self.b * kk);
            ((ONE + r).ln() - (ONE - r).ln()) / self.a
        };
        for n in 2..=self.n {
            let j = if n % 2 == 0 {
                2.0 / ((n - 1) as f64 * kk.powi(n - 1))
            } else {
                0.0
            };
            i = (j - self.b * i) / self.a;
        }
        i
    }
}
