//! A finite-length finite-element model of the discretely supported track
//! (docs/verification.md §11), the independent second method for
//! [`crate::track::DiscreteTrack`].
//!
//! The rail is meshed with two-node beam elements of length `h = L / n_e`:
//! for a Timoshenko rail the shear-locking-free element with
//! interdependent interpolation (the exact static solution of the
//! Timoshenko equations; cubic deflection, quadratic rotation,
//! `Phi = 12 EI / (kGA h^2)`), for an Euler-Bernoulli rail its `Phi = 0`
//! limit, the Hermite cubic element; consistent mass (translation and
//! rotary inertia) from the same shape functions by 4-point Gauss
//! quadrature (exact for these polynomials). Kelvin-Voigt damping scales
//! the whole stiffness matrix by `1 + i w tau`. Every support node carries
//! the pad (`k_p + i w c_p`) to the ground or to a support-mass degree of
//! freedom on its foundation. The rail runs from `-(N + 1/2) L` to
//! `(N + 1/2) L` with supports at `n L`, `|n| <= N`, free ends. The complex
//! symmetric banded system (half bandwidth 4) is solved by banded Gaussian
//! elimination without pivoting (the damped dynamic stiffness is far from
//! singular; a zero pivot is reported).

// Index loops over small fixed-size matrices read as the formulas they code.
#![allow(clippy::needless_range_loop)]

use num_complex::Complex64;

use super::discrete::DiscreteTrackParams;
use crate::error::{Error, NumericalError, ParameterError};

const I: Complex64 = Complex64::new(0.0, 1.0);
const ZERO: Complex64 = Complex64::new(0.0, 0.0);

/// Half bandwidth of the assembled matrix.
pub(super) const BAND: usize = 4;

/// 4-point Gauss-Legendre nodes on `[0, 1]` and weights.
const GAUSS4: [(f64, f64); 4] = [
    (0.069_431_844_202_973_71, 0.173_927_422_568_726_93),
    (0.330_009_478_207_571_9, 0.326_072_577_431_273_07),
    (0.669_990_521_792_428_1, 0.326_072_577_431_273_07),
    (0.930_568_155_797_026_3, 0.173_927_422_568_726_93),
];

/// A finite track of `2N` bays (plus a half bay at each end).
#[derive(Debug, Clone)]
pub struct FiniteElementTrack {
    p: DiscreteTrackParams,
    /// Supports at `n L`, `|n| <= half_bays`.
    half_bays: usize,
    elements_per_bay: usize,
    h: f64,
    phi: f64,
    k_e: [[f64; 4]; 4],
    m_e: [[f64; 4]; 4],
    /// Global index of the first DOF (w) of every node.
    node_dof: Vec<usize>,
    /// Global index of each support's mass DOF (if any), by node.
    mass_dof: Vec<Option<usize>>,
    n_dof: usize,
}

impl FiniteElementTrack {
    /// Meshes the track: supports at `n L`, `|n| <= half_bays`,
    /// `elements_per_bay` elements per bay.
    ///
    /// # Errors
    /// [`ParameterError`] from [`DiscreteTrackParams::validate`], or for
    /// `half_bays` or `elements_per_bay` zero.
    pub fn new(
        p: &DiscreteTrackParams,
        half_bays: usize,
        elements_per_bay: usize,
    ) -> Result<Self, Error> {
        p.validate()?;
        if half_bays == 0 || elements_per_bay == 0 || elements_per_bay % 2 == 1 {
            return Err(ParameterError::Inconsistent {
                parameter: "finite-element track mesh".into(),
                reason: format!(
                    "{half_bays} half bays, {elements_per_bay} elements per bay: both must be \
                     > 0 and the elements per bay even (a node at mid-span)"
                ),
            }
            .into());
        }
        let h = p.spacing_m / elements_per_bay as f64;
        let (ei, m) = (p.rail.bending_stiffness_n_m2, p.rail.mass_kg_per_m);
        let (phi, kga, rhoi) = match p.rail.shear {
            Some(s) => (
                12.0 * ei / (s.shear_stiffness_n * h * h),
                s.shear_stiffness_n,
                s.rotary_inertia_kg_m,
            ),
            None => (0.0, f64::INFINITY, 0.0),
        };
        let mut k_e = [[0.0; 4]; 4];
        let mut m_e = [[0.0; 4]; 4];
        for (xi, wt) in GAUSS4 {
            let (nw, npsi, dpsi) = shape(xi, h, phi);
            for i in 0..4 {
                for j in 0..4 {
                    k_e[i][j] += wt * h * ei * dpsi[i] * dpsi[j];
                    m_e[i][j] += wt * h * (m * nw[i] * nw[j] + rhoi * npsi[i] * npsi[j]);
                }
            }
        }
        if phi > 0.0 {
            // constant shear strain w' - psi of each shape
            let c = phi / (1.0 + phi);
            let g = [-c / h, -0.5 * c, c / h, -0.5 * c];
            for i in 0..4 {
                for j in 0..4 {
                    k_e[i][j] += kga * h * g[i] * g[j];
                }
            }
        }
        let n_el = (2 * half_bays + 1) * elements_per_bay;
        let n_nodes = n_el + 1;
        let mut node_dof = Vec::with_capacity(n_nodes);
        let mut mass_dof = Vec::with_capacity(n_nodes);
        let mut next = 0usize;
        for i in 0..n_nodes {
            node_dof.push(next);
            next += 2;
            let support = Self::support_of_node(i, half_bays, elements_per_bay).is_some();
            if support && p.support_mass.is_some() {
                mass_dof.push(Some(next));
                next += 1;
            } else {
                mass_dof.push(None);
            }
        }
        Ok(FiniteElementTrack {
            p: *p,
            half_bays,
            elements_per_bay,
            h,
            phi,
            k_e,
            m_e,
            node_dof,
            mass_dof,
            n_dof: next,
        })
    }

    /// The support index `n` at node `i`, if any.
    fn support_of_node(i: usize, half_bays: usize, ne: usize) -> Option<i64> {
        // node 0 at -(N + 1/2) L; supports at nodes ne/2 + j ne
        let off = i as i64 - (ne / 2) as i64;
        if off >= 0 && off % ne as i64 == 0 {
            let j = off / ne as i64;
            if j <= 2 * half_bays as i64 {
                return Some(j - half_bays as i64);
            }
        }
        None
    }

    /// Number of degrees of freedom.
    pub fn dofs(&self) -> usize {
        self.n_dof
    }

    /// The DOFs and the deflection shape values `N_w(x)` of the element
    /// holding position `x` (m): the consistent load of a unit point force
    /// and the deflection `N_w^T u` there.
    ///
    /// # Errors
    /// [`ParameterError`] for `x` outside the rail.
    pub(super) fn point(&self, x: f64) -> Result<([usize; 4], [f64; 4]), ParameterError> {
        let (e, xi) = self.locate(x)?;
        let (nw, _, _) = shape(xi, self.h, self.phi);
        Ok((self.element_dofs(e), nw))
    }

    /// The rail's half length from the middle support, m (supports at
    /// `n L`, `|n| <= half_bays`, plus a half bay at each end).
    pub fn half_length_m(&self) -> f64 {
        -self.x_left()
    }

    /// Left end of the rail, m.
    fn x_left(&self) -> f64 {
        -(self.half_bays as f64 + 0.5) * self.p.spacing_m
    }

    /// Element index and local coordinate `xi` in `[0, 1]` of position `x`.
    pub(super) fn locate(&self, x: f64) -> Result<(usize, f64), ParameterError> {
        let n_el = (2 * self.half_bays + 1) * self.elements_per_bay;
        let s = (x - self.x_left()) / self.h;
        if !(s >= 0.0 && s <= n_el as f64) {
            return Err(ParameterError::Inconsistent {
                parameter: "finite-element track position".into(),
                reason: format!("x = {x} m is outside the meshed rail"),
            });
        }
        let e = (s.floor() as usize).min(n_el - 1);
        Ok((e, s - e as f64))
    }

    /// The four DOFs of element `e`.
    pub(super) fn element_dofs(&self, e: usize) -> [usize; 4] {
        let a = self.node_dof[e];
        let b = self.node_dof[e + 1];
        [a, a + 1, b, b + 1]
    }

    /// Response vector to unit-amplitude harmonic point forces `loads`
    /// (position m, complex amplitude N) at the real frequency `w` (rad/s).
    ///
    /// # Errors
    /// [`ParameterError`] for a load outside the rail;
    /// [`NumericalError`] for a (near-)zero pivot.
    pub fn solve(&self, w: f64, loads: &[(f64, Complex64)]) -> Result<Vec<Complex64>, Error> {
        let n = self.n_dof;
        let width = 2 * BAND + 1;
        let mut a = vec![ZERO; n * width];
        let idx = |i: usize, j: usize| i * width + (j + BAND - i);
        let kv = Complex64::new(1.0, w * self.p.rail.damping_time_s);
        let n_el = (2 * self.half_bays + 1) * self.elements_per_bay;
        let mut se = [[ZERO; 4]; 4];
        for i in 0..4 {
            for j in 0..4 {
                se[i][j] = kv * self.k_e[i][j] - w * w * self.m_e[i][j];
            }
        }
        for e in 0..n_el {
            let d = self.element_dofs(e);
            for i in 0..4 {
                for j in 0..4 {
                    a[idx(d[i], d[j])] += se[i][j];
                }
            }
        }
        let wc = Complex64::new(w, 0.0);
        let kp = self.p.pad_stiffness_n_per_m + I * wc * self.p.pad_damping_n_s_per_m;
        for node in 0..self.node_dof.len() {
            if Self::support_of_node(node, self.half_bays, self.elements_per_bay).is_none() {
                continue;
            }
            let r = self.node_dof[node];
            a[idx(r, r)] += kp;
            if let (Some(md), Some(s)) = (self.mass_dof[node], self.p.support_mass) {
                let kf = s.foundation_stiffness_n_per_m + I * wc * s.foundation_damping_n_s_per_m
                    - s.mass_kg * w * w;
                a[idx(r, md)] -= kp;
                a[idx(md, r)] -= kp;
                a[idx(md, md)] += kp + kf;
            }
        }
        let mut f = vec![ZERO; n];
        for &(x, amp) in loads {
            let (e, xi) = self.locate(x)?;
            let (nw, _, _) = shape(xi, self.h, self.phi);
            let d = self.element_dofs(e);
            for i in 0..4 {
                f[d[i]] += amp * nw[i];
            }
        }
        // banded Gaussian elimination without pivoting
        let scale = a.iter().map(|v| v.norm()).fold(0.0, f64::max);
        for k in 0..n {
            let piv = a[idx(k, k)];
            if piv.norm() <= 1e-14 * scale {
                return Err(NumericalError::CheckFailed {
                    what: "finite-element track solve",
                    detail: format!("pivot {piv} at DOF {k} (w = {w} rad/s)"),
                }
                .into());
            }
            let hi = (k + BAND).min(n - 1);
            for i in (k + 1)..=hi {
                let fac = a[idx(i, k)] / piv;
                if fac == ZERO {
                    continue;
                }
                for j in k..=hi {
                    let v = a[idx(k, j)];
                    a[idx(i, j)] -= fac * v;
                }
                f[i] = f[i] - fac * f[k];
            }
        }
        for k in (0..n).rev() {
            let hi = (k + BAND).min(n - 1);
            let mut s = f[k];
            for j in (k + 1)..=hi {
                s -= a[idx(k, j)] * f[j];
            }
            f[k] = s / a[idx(k, k)];
        }
        Ok(f)
    }

    /// Rail deflection at `x` (m) of a response vector.
    ///
    /// # Errors
    /// [`ParameterError`] for `x` outside the rail.
    pub fn deflection(&self, u: &[Complex64], x: f64) -> Result<Complex64, Error> {
        let (e, xi) = self.locate(x)?;
        let (nw, _, _) = shape(xi, self.h, self.phi);
        let d = self.element_dofs(e);
        Ok((0..4).map(|i| nw[i] * u[d[i]]).sum())
    }

    /// Stationary receptance `alpha(x, x_F, w)`, m/N (positions from the
    /// middle support).
    ///
    /// # Errors
    /// As [`Self::solve`].
    pub fn receptance(&self, x: f64, x_f: f64, w: f64) -> Result<Complex64, Error> {
        let u = self.solve(w, &[(x_f, Complex64::new(1.0, 0.0))])?;
        self.deflection(&u, x)
    }
}

/// Settings of the moving-load run on the finite track
/// ([`FiniteElementTrack::moving_harmonics`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MovingRun {
    /// Time step of the Newmark (average acceleration) integration, s.
    pub time_step_s: f64,
    /// Where the load starts, m (it is switched on over `ramp_m`).
    pub start_m: f64,
    /// Length over which the load amplitude rises smoothly (`sin^2`), m.
    pub ramp_m: f64,
    /// Number of whole bays, starting at support 0, over which the steady
    /// response is analysed.
    pub window_bays: usize,
}

impl FiniteElementTrack {
    /// Real banded matrices `(K, C, M)` of the time-domain model
    /// (`C = tau K_rail` plus the support dampers).
    pub(super) fn assemble_real(&self) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let n = self.n_dof;
        let width = 2 * BAND + 1;
        let idx = |i: usize, j: usize| i * width + (j + BAND - i);
        let mut k = vec![0.0; n * width];
        let mut c = vec![0.0; n * width];
        let mut m = vec![0.0; n * width];
        let tau = self.p.rail.damping_time_s;
        let n_el = (2 * self.half_bays + 1) * self.elements_per_bay;
        for e in 0..n_el {
            let d = self.element_dofs(e);
            for i in 0..4 {
                for j in 0..4 {
                    k[idx(d[i], d[j])] += self.k_e[i][j];
                    c[idx(d[i], d[j])] += tau * self.k_e[i][j];
                    m[idx(d[i], d[j])] += self.m_e[i][j];
                }
            }
        }
        let (kp, cp) = (self.p.pad_stiffness_n_per_m, self.p.pad_damping_n_s_per_m);
        for node in 0..self.node_dof.len() {
            if Self::support_of_node(node, self.half_bays, self.elements_per_bay).is_none() {
                continue;
            }
            let r = self.node_dof[node];
            k[idx(r, r)] += kp;
            c[idx(r, r)] += cp;
            if let (Some(md), Some(s)) = (self.mass_dof[node], self.p.support_mass) {
                k[idx(r, md)] -= kp;
                k[idx(md, r)] -= kp;
                k[idx(md, md)] += kp + s.foundation_stiffness_n_per_m;
                c[idx(r, md)] -= cp;
                c[idx(md, r)] -= cp;
                c[idx(md, md)] += cp + s.foundation_damping_n_s_per_m;
                m[idx(md, md)] += s.mass_kg;
            }
        }
        (k, c, m)
    }

    /// The moving-load receptance harmonics `alpha_p(Omega, V)`,
    /// `p = -M..M` (index `p + M`), m/N, of the finite track by time
    /// integration: the load `e^{i Omega t}` (ramped in over
    /// `run.ramp_m`) moves at `V` from `run.start_m` with `x = V t` (above
    /// support 0 at `t = 0`); Newmark's average-acceleration rule (period
    /// error `(w dt)^2 / 12`) with the consistent load `N(V t)` and the
    /// response `z(t) = N(V t)^T u(t)`; then `alpha_p` are the Fourier
    /// coefficients of `z(t) e^{-i Omega t}` over `run.window_bays` whole
    /// bays from support 0 (trapezoidal rule, exact for the periodic
    /// steady state).
    ///
    /// # Errors
    /// [`ParameterError`] for a path outside the rail or a bad step;
    /// [`NumericalError`] for a zero pivot.
    pub fn moving_harmonics(
        &self,
        omega: f64,
        v: f64,
        m: usize,
        run: &MovingRun,
    ) -> Result<Vec<Complex64>, Error> {
        let l = self.p.spacing_m;
        let dt = run.time_step_s;
        if !(v > 0.0 && dt > 0.0 && run.ramp_m > 0.0 && run.window_bays > 0) {
            return Err(ParameterError::Inconsistent {
                parameter: "finite-element moving run".into(),
                reason: "V, time step, ramp and window must be > 0".into(),
            }
            .into());
        }
        let x_end = run.window_bays as f64 * l;
        self.locate(run.start_m)?;
        self.locate(x_end)?;
        // the load is complex, the matrices real: one real march for each
        // part of the load
        let mut re = super::fe_march::FiniteElementMarch::new(self, dt)?;
        let mut im = re.clone();
        let t0 = run.start_m / v;
        let t_ramp = run.ramp_m / v;
        let t_end = x_end / v;
        let steps = ((t_end - t0) / dt).ceil() as usize;
        let period = l / v;
        let per_bay = (period / dt).round() as usize;
        // the window must be sampled on a grid through t = 0
        let n_before = (-t0 / dt).round() as usize;
        let t_start = -(n_before as f64) * dt;
        let load = |t: f64| -> Complex64 {
            let r = if t - t_start >= t_ramp {
                1.0
            } else {
                let s = (0.5 * std::f64::consts::PI * (t - t_start) / t_ramp).sin();
                s * s
            };
            r * Complex64::from_polar(1.0, omega * t)
        };
        let window = per_bay * run.window_bays;
        let mut z = Vec::with_capacity(window + 1);
        let total = (n_before + window).max(steps);
        for step in 1..=total {
            let t = t_start + step as f64 * dt;
            let x = v * t;
            let f = load(t);
            let zr = re.advance(x, f.re)?;
            let zi = im.advance(x, f.im)?;
            if step >= n_before && step < n_before + window {
                z.push(Complex64::new(zr, zi) * Complex64::from_polar(1.0, -omega * t));
            }
            if step >= n_before + window {
                break;
            }
        }
        let wl = 2.0 * std::f64::consts::PI / period;
        let nz = z.len() as f64;
        let out = (0..(2 * m + 1))
            .map(|i| {
                let p = i as f64 - m as f64;
                z.iter()
                    .enumerate()
                    .map(|(j, zj)| zj * Complex64::from_polar(1.0, -p * wl * j as f64 * dt))
                    .sum::<Complex64>()
                    / nz
            })
            .collect();
        Ok(out)
    }
}

/// Shape functions at `xi` in `[0, 1]` of an element of length `h` with
/// shear parameter `phi`: deflection `N_w`, rotation `N_psi` and its
/// derivative `dN_psi/dx`, for the DOFs `(w_1, psi_1, w_2, psi_2)`.
pub(super) fn shape(xi: f64, h: f64, phi: f64) -> ([f64; 4], [f64; 4], [f64; 4]) {
    let d = 1.0 + phi;
    let (x2, x3) = (xi * xi, xi * xi * xi);
    let nw = [
        (2.0 * x3 - 3.0 * x2 - phi * xi + 1.0 + phi) / d,
        h * (x3 - (2.0 + 0.5 * phi) * x2 + (1.0 + 0.5 * phi) * xi) / d,
        -(2.0 * x3 - 3.0 * x2 - phi * xi) / d,
        h * (x3 - (1.0 - 0.5 * phi) * x2 - 0.5 * phi * xi) / d,
    ];
    let npsi = [
        6.0 * (x2 - xi) / (d * h),
        (3.0 * x2 - (4.0 + phi) * xi + 1.0 + phi) / d,
        -6.0 * (x2 - xi) / (d * h),
        (3.0 * x2 - (2.0 - phi) * xi) / d,
    ];
    let dpsi = [
        6.0 * (2.0 * xi - 1.0) / (d * h * h),
        (6.0 * xi - (4.0 + phi)) / (d * h),
        -6.0 * (2.0 * xi - 1.0) / (d * h * h),
        (6.0 * xi - (2.0 - phi)) / (d * h),
    ];
    (nw, npsi, dpsi)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The interdependent-interpolation element: each shape solves the
    /// static Timoshenko equations exactly (polynomial identities up to
    /// rounding).
    const IDENTITY_REL: f64 = 1e-12;

    #[test]
    fn shape_functions_solve_the_static_timoshenko_equations() {
        let (h, ei, kga) = (0.05, 6.4e6, 2.5e8);
        let phi = 12.0 * ei / (kga * h * h);
        let dx = 1e-4;
        for xi in [0.2, 0.5, 0.8] {
            let (nw, np, dp) = shape(xi, h, phi);
            let (nw2, np2, dp2) = shape(xi + dx, h, phi);
            let (nw0, np0, dp0) = shape(xi - dx, h, phi);
            for i in 0..4 {
                // EI psi'' + kGA (w' - psi) = 0 with central differences (exact for quadratics)
                let wprime = (nw2[i] - nw0[i]) / (2.0 * dx * h);
                let psi2 = (dp2[i] - dp0[i]) / (2.0 * dx * h);
                let r = ei * psi2 + kga * (wprime - np[i]);
                let scale = ei * psi2.abs() + kga * np[i].abs() + kga * wprime.abs();
                assert!(r.abs() <= 1e-6 * scale, "shape {i}: {r} of {scale}");
                // psi' from finite differences matches dpsi
                let dnum = (np2[i] - np0[i]) / (2.0 * dx * h);
                assert!((dnum - dp[i]).abs() <= 1e-6 * (dp[i].abs() + 1.0 / h));
                let _ = nw[i];
            }
        }
        // nodal values
        let (nw, np, _) = shape(0.0, h, phi);
        let (nw1, np1, _) = shape(1.0, h, phi);
        let e = [nw[0], np[1], nw1[2], np1[3]];
        let z = [
            nw[1], nw[2], nw[3], np[0], np[2], np[3], nw1[0], nw1[1], nw1[3], np1[0], np1[1],
            np1[2],
        ];
        assert!(e.iter().all(|v| (v - 1.0).abs() <= IDENTITY_REL));
        assert!(z.iter().all(|v| v.abs() <= IDENTITY_REL * h.max(1.0)));
    }
}
