//! The finite-element model of the half axle (docs/model.md §2): the
//! independent check of the transfer-matrix modes.
//!
//! Interdependent-interpolation Timoshenko elements (cubic deflection,
//! quadratic rotation, exact static stiffness, no shear locking; consistent
//! mass with rotary inertia), the rigid bodies lumped at their nodes, the
//! symmetry `psi = 0` imposed at the centre. The stiffness and mass
//! matrices are banded (two degrees of freedom per node, half-bandwidth
//! [`BAND`]); they are assembled once into band storage ([`FePencil`]).
//!
//! Two solvers of `K x = lambda M x`:
//! - [`Wheelset::fe_modes`]: every mode with its value at the wheel, dense
//!   shift-invert symmetric eigensolver (faer), `O(n^3)`;
//! - [`FePencil::eigenvalues_up_to`]: the eigenvalues up to a bound only, by
//!   Sylvester's law of inertia (the number of negative pivots of the
//!   banded `LDL^T` of `K - sigma M` is the number of eigenvalues below
//!   `sigma`, the Sturm-sequence check of structural codes) and bisection,
//!   `O(n)` per count. [`Wheelset::modal`] checks its transfer-matrix modes
//!   against these.

use super::{Mode, Wheelset, FE_SHIFT_HZ, RIGID_MODE_TOLERANCE};
use crate::error::NumericalError;
use crate::math::numerics::gauss_legendre;

/// Half-bandwidth of the FE matrices: an element couples the two nodes'
/// `(v, psi)`, so a row reaches three neighbours ([`FePencil::count_below`]
/// is written for this band).
pub const BAND: usize = 3;

/// Relative width, of the eigenvalue, at which the bisection of
/// [`FePencil::eigenvalues_up_to`] stops: the `LDL^T`'s backward error
/// leaves the low eigenvalues uncertain at ~1e-12 anyway (frequencies to
/// 5e-13), four orders below the FE/TMM check.
const BISECTION_REL_WIDTH: f64 = 1e-12;

/// Bisection steps at most per eigenvalue (halving from the bound down to
/// [`BISECTION_REL_WIDTH`] takes ~60).
const MAX_BISECTIONS: usize = 200;

/// The mesh's stiffness and mass matrices in lower band storage:
/// `k[i][d] = K[i][i - d]`, `d = 0..=BAND` (N/m and kg per unit of the
/// degrees of freedom: displacement m, rotation rad).
#[derive(Debug, Clone)]
pub struct FePencil {
    k: Vec<[f64; BAND + 1]>,
    m: Vec<[f64; BAND + 1]>,
    wheel_dof: usize,
}

impl FePencil {
    /// Number of degrees of freedom.
    pub fn len(&self) -> usize {
        self.k.len()
    }

    /// Whether the mesh has no degree of freedom (never, for a built mesh).
    pub fn is_empty(&self) -> bool {
        self.k.is_empty()
    }

    /// The number of eigenvalues `lambda` (rad^2/s^2) of `K x = lambda M x`
    /// below `sigma`: the negative pivots of `LDL^T = K - sigma M` (no
    /// pivoting; a zero pivot is replaced by a tiny negative one, i.e.
    /// `sigma` is taken as just above the eigenvalue it hits).
    pub fn count_below(&self, sigma: f64) -> usize {
        // the band of three unrolled: the last three pivots D and their
        // reciprocals, the previous two rows of L (rows before the first
        // act as D = 1, L = 0, and the band entries before column 0 are 0)
        let (mut d1, mut d2, mut d3) = (1.0f64, 1.0f64, 1.0f64);
        let (mut inv1, mut inv2, mut inv3) = (1.0f64, 1.0f64, 1.0f64);
        // l1_1 = L[i-1][i-2], l1_2 = L[i-1][i-3], l2_1 = L[i-2][i-3]
        let (mut l1_1, mut l1_2, mut l2_1) = (0.0f64, 0.0f64, 0.0f64);
        let mut negative = 0;
        for (k, m) in self.k.iter().zip(&self.m) {
            let a = |d: usize| k[d] - sigma * m[d];
            let r3 = a(3) * inv3;
            let r2 = (a(2) - r3 * l2_1 * d3) * inv2;
            let r1 = (a(1) - r2 * l1_1 * d2 - r3 * l1_2 * d3) * inv1;
            let mut d = a(0) - r1 * r1 * d1 - r2 * r2 * d2 - r3 * r3 * d3;
            if d == 0.0 {
                d = -f64::MIN_POSITIVE;
            }
            negative += usize::from(d < 0.0);
            (d3, d2, d1) = (d2, d1, d);
            (inv3, inv2, inv1) = (inv2, inv1, 1.0 / d);
            (l2_1, l1_2, l1_1) = (l1_1, r2, r1);
        }
        negative
    }

    /// Every eigenvalue `lambda` (rad^2/s^2) of `K x = lambda M x` up to
    /// `lambda_max`, ascending with multiplicity, the rigid translation
    /// first as exactly 0 and the flexible ones to [`BISECTION_REL_WIDTH`];
    /// the first flexible one is always included.
    ///
    /// # Errors
    /// [`NumericalError`] unless exactly one eigenvalue lies within
    /// `RIGID_MODE_TOLERANCE` times the first flexible one of 0 and none
    /// below (the rigid translation of a free axle), as the dense solver.
    pub fn eigenvalues_up_to(&self, lambda_max: f64) -> Result<Vec<f64>, NumericalError> {
        let mut bound = lambda_max.max(f64::MIN_POSITIVE);
        while self.count_below(bound) < 2 && bound < f64::MAX / 4.0 {
            bound *= 4.0;
        }
        let total = self.count_below(lambda_max).max(2);
        // brackets of every index, narrowed by every count
        // (count_below(lo[j]) <= j < count_below(hi[j]))
        let mut lo = vec![0.0; total];
        let mut hi = vec![bound; total];
        let mut out = vec![0.0; total];
        for index in 1..total {
            for _ in 0..MAX_BISECTIONS {
                let (a, b) = (lo[index], hi[index]);
                let mid = 0.5 * (a + b);
                if b - a <= BISECTION_REL_WIDTH * b || mid <= a || mid >= b {
                    break;
                }
                let c = self.count_below(mid);
                for h in &mut hi[..c.min(total)] {
                    *h = h.min(mid);
                }
                for l in &mut lo[c.min(total)..] {
                    *l = l.max(mid);
                }
            }
            out[index] = 0.5 * (lo[index] + hi[index]);
        }
        let first = out[1];
        let tau = RIGID_MODE_TOLERANCE * first;
        let (below, near) = (self.count_below(-tau), self.count_below(tau));
        if below != 0 || near != 1 {
            return Err(NumericalError::CheckFailed {
                what: "wheelset FE rigid translation",
                detail: format!(
                    "{below} eigenvalue(s) below -{tau:e} and {near} below {tau:e} (first flexible {first:e})"
                ),
            });
        }
        Ok(out)
    }

    /// The dense matrices `(K, M)` of the band storage.
    fn dense(&self) -> (faer::Mat<f64>, faer::Mat<f64>) {
        let n = self.len();
        let full = |b: &[[f64; BAND + 1]]| {
            faer::Mat::<f64>::from_fn(n, n, |r, s| {
                let (i, j) = if r >= s { (r, s) } else { (s, r) };
                if i - j <= BAND {
                    b[i][i - j]
                } else {
                    0.0
                }
            })
        };
        (full(&self.k), full(&self.m))
    }
}

impl Wheelset {
    /// The FE matrices of the half axle with elements no longer than
    /// `max_element_length` m, in band storage.
    pub fn fe_pencil(&self, max_element_length: f64) -> FePencil {
        let p = &self.params;
        let (e, g, rho, kappa) = (
            p.young_modulus_pa,
            p.shear_modulus_pa,
            p.density_kg_per_m3,
            p.shear_coefficient,
        );
        let (a, i2) = (self.area, self.second_moment);
        let ei = e * i2;
        let kga = kappa * g * a;
        // node coordinates
        let st = self.stations();
        let mut nodes = vec![0.0];
        for w in st.windows(2) {
            let len = w[1] - w[0];
            let n = (len / max_element_length).ceil().max(1.0) as usize;
            for k in 1..=n {
                nodes.push(w[0] + len * k as f64 / n as f64);
            }
        }
        let nn = nodes.len();
        // dofs: 2 per node (v, psi); the centre psi is removed (symmetry)
        let ndof_full = 2 * nn;
        let removed = 2 * (nn - 1) + 1;
        let map = |d: usize| -> Option<usize> {
            use std::cmp::Ordering;
            match d.cmp(&removed) {
                Ordering::Less => Some(d),
                Ordering::Equal => None,
                Ordering::Greater => Some(d - 1),
            }
        };
        let n = ndof_full - 1;
        let mut kb = vec![[0.0f64; BAND + 1]; n];
        let mut mb = vec![[0.0f64; BAND + 1]; n];
        let (gx, gw) = gauss_legendre(5);
        for el in 0..nn - 1 {
            let h = nodes[el + 1] - nodes[el];
            let phi = 12.0 * ei / (kga * h * h);
            let c = 1.0 / (1.0 + phi);
            let mut ke = [[0.0; 4]; 4];
            let mut me = [[0.0; 4]; 4];
            for (xg, wg) in gx.iter().zip(&gw) {
                let xi = 0.5 * (xg + 1.0);
                let wgt = 0.5 * wg * h;
                let (x2, x3) = (xi * xi, xi * xi * xi);
                let nv = [
                    c * (2.0 * x3 - 3.0 * x2 - phi * xi + 1.0 + phi),
                    c * h * (x3 - (2.0 + 0.5 * phi) * x2 + (1.0 + 0.5 * phi) * xi),
                    -c * (2.0 * x3 - 3.0 * x2 - phi * xi),
                    c * h * (x3 - (1.0 - 0.5 * phi) * x2 - 0.5 * phi * xi),
                ];
                // d/dy = (1/h) d/dxi
                let dnv = [
                    c * (6.0 * x2 - 6.0 * xi - phi) / h,
                    c * (3.0 * x2 - (4.0 + phi) * xi + 1.0 + 0.5 * phi),
                    -c * (6.0 * x2 - 6.0 * xi - phi) / h,
                    c * (3.0 * x2 - (2.0 - phi) * xi - 0.5 * phi),
                ];
                let np = [
                    6.0 * c * (x2 - xi) / h,
                    c * (3.0 * x2 - (4.0 + phi) * xi + 1.0 + phi),
                    -6.0 * c * (x2 - xi) / h,
                    c * (3.0 * x2 - (2.0 - phi) * xi),
                ];
                let dnp = [
                    6.0 * c * (2.0 * xi - 1.0) / (h * h),
                    c * (6.0 * xi - (4.0 + phi)) / h,
                    -6.0 * c * (2.0 * xi - 1.0) / (h * h),
                    c * (6.0 * xi - (2.0 - phi)) / h,
                ];
                for r in 0..4 {
                    for s in 0..4 {
                        let gam_r = dnv[r] - np[r];
                        let gam_s = dnv[s] - np[s];
                        ke[r][s] += wgt * (ei * dnp[r] * dnp[s] + kga * gam_r * gam_s);
                        me[r][s] += wgt * (rho * a * nv[r] * nv[s] + rho * i2 * np[r] * np[s]);
                    }
                }
            }
            let dofs = [2 * el, 2 * el + 1, 2 * el + 2, 2 * el + 3];
            for r in 0..4 {
                let Some(gr) = map(dofs[r]) else { continue };
                for s in 0..4 {
                    let Some(gs) = map(dofs[s]) else { continue };
                    if gr >= gs {
                        kb[gr][gr - gs] += ke[r][s];
                        mb[gr][gr - gs] += me[r][s];
                    }
                }
            }
        }
        // rigid bodies at their nodes
        let mut wheel_dof = 0;
        for b in &self.half_bodies {
            let node = nodes
                .iter()
                .enumerate()
                .min_by(|x, y| (x.1 - b.y).abs().total_cmp(&(y.1 - b.y).abs()))
                .map(|(k, _)| k)
                .unwrap_or(0);
            if let Some(d) = map(2 * node) {
                mb[d][0] += b.mass;
                if b.wheel {
                    wheel_dof = d;
                }
            }
            if let Some(d) = map(2 * node + 1) {
                mb[d][0] += b.inertia;
            }
        }
        FePencil {
            k: kb,
            m: mb,
            wheel_dof,
        }
    }

    /// Symmetric modes by the Timoshenko finite-element model with elements no
    /// longer than `max_element_length` m, ascending, the rigid translation
    /// first (frequency 0); all modes of the half model are returned.
    ///
    /// # Errors
    /// [`NumericalError`] if the mass matrix is not positive definite, the
    /// eigensolver fails or the rigid mode is not found.
    pub fn fe_modes(&self, max_element_length: f64) -> Result<Vec<Mode>, NumericalError> {
        let pencil = self.fe_pencil(max_element_length);
        let n = pencil.len();
        let wheel_dof = pencil.wheel_dof;
        let (kmat, mmat) = pencil.dense();
        // K x = lambda M x  ->  (L^-1 K L^-T) u = lambda u,  x = L^-T u
        // Shift-invert so that the low modes are computed to full relative
        // accuracy (the plain reduction L^-1 K L^-T resolves eigenvalues only
        // to eps * lambda_max, and lambda_max of the shear modes is ~1e17):
        // (K + s M) = R R^T, C = R^-1 M R^-T, C y = mu y, lambda = 1/mu - s,
        // x = R^-T y / sqrt(mu) has x^T M x = 1.
        let shift = (2.0 * std::f64::consts::PI * FE_SHIFT_HZ).powi(2);
        let mut a = kmat.clone();
        for r in 0..n {
            for s in 0..n {
                a[(r, s)] += shift * mmat[(r, s)];
            }
        }
        let llt = a
            .llt(faer::Side::Lower)
            .map_err(|e| NumericalError::CheckFailed {
                what: "wheelset FE shifted stiffness matrix",
                detail: format!("not positive definite ({e:?})"),
            })?;
        let l = llt.L().to_owned();
        let mut y = mmat.clone();
        l.solve_lower_triangular_in_place(&mut y);
        let mut z = y.transpose().to_owned();
        l.solve_lower_triangular_in_place(&mut z);
        let zs = faer::Mat::<f64>::from_fn(n, n, |r, s| 0.5 * (z[(r, s)] + z[(s, r)]));
        let evd = zs.self_adjoint_eigen(faer::Side::Lower).map_err(|e| {
            NumericalError::NoConvergence {
                what: "wheelset FE eigenproblem",
                detail: format!("{e:?}"),
            }
        })?;
        // mu ascending -> lambda descending: reverse
        let mu: Vec<f64> = (0..n).rev().map(|k| evd.S()[k]).collect();
        if mu.iter().any(|&m| !(m > 0.0)) {
            return Err(NumericalError::CheckFailed {
                what: "wheelset FE eigenproblem",
                detail: "non-positive eigenvalue of the shifted-inverse problem".into(),
            });
        }
        let lam: Vec<f64> = mu.iter().map(|m| 1.0 / m - shift).collect();
        let mut x = faer::Mat::<f64>::from_fn(n, n, |r, k| evd.U()[(r, n - 1 - k)]);
        l.transpose().solve_upper_triangular_in_place(&mut x);
        for k in 0..n {
            let sc = 1.0 / mu[k].sqrt();
            for r in 0..n {
                x[(r, k)] *= sc;
            }
        }
        if lam.len() < 2 || lam[0].abs() > RIGID_MODE_TOLERANCE * lam[1].abs() {
            return Err(NumericalError::CheckFailed {
                what: "wheelset FE rigid translation",
                detail: format!(
                    "lowest eigenvalue {:e} is not ~0 (next {:e})",
                    lam.first().copied().unwrap_or(f64::NAN),
                    lam.get(1).copied().unwrap_or(f64::NAN)
                ),
            });
        }
        let m_total = self.total_mass();
        let mut modes = Vec::with_capacity(n);
        modes.push(Mode {
            frequency_hz: 0.0,
            wheel_value: 1.0 / m_total.sqrt(),
        });
        for k in 1..n {
            // x^T M_half x = 1; full mode = mirror, full modal mass 2 -> / sqrt 2
            let v = x[(wheel_dof, k)] / std::f64::consts::SQRT_2;
            modes.push(Mode {
                frequency_hz: lam[k].max(0.0).sqrt() / (2.0 * std::f64::consts::PI),
                wheel_value: v.abs(),
            });
        }
        Ok(modes)
    }

    /// FE frequencies Richardson-extrapolated from the meshes `h` and `h/2`
    /// (`f^2 = (4 f_{h/2}^2 - f_h^2) / 3`, the shear-strain error being
    /// O(h^2)); mode values from the finer mesh.
    ///
    /// # Errors
    /// As [`Wheelset::fe_modes`].
    pub fn fe_modes_extrapolated(&self, h: f64) -> Result<Vec<Mode>, NumericalError> {
        let coarse = self.fe_modes(h)?;
        let fine = self.fe_modes(0.5 * h)?;
        Ok(fine
            .iter()
            .zip(&coarse)
            .map(|(f, c)| {
                let l2 = (4.0 * f.frequency_hz.powi(2) - c.frequency_hz.powi(2)) / 3.0;
                Mode {
                    frequency_hz: l2.max(0.0).sqrt(),
                    wheel_value: f.wheel_value,
                }
            })
            .collect())
    }

    /// The FE frequencies (Hz) up to `f_max` Hz, Richardson-extrapolated from
    /// the meshes `h` and `h/2` as [`Self::fe_modes_extrapolated`] (the same
    /// values within the bisection's width), by inertia counts and bisection
    /// on the banded matrices ([`FePencil::eigenvalues_up_to`]): only the
    /// eigenvalues needed, `O(n)` per count instead of the dense `O(n^3)`.
    /// The eigenvalues of each mesh are paired by index as in the dense
    /// extrapolation, up to [`FE_PAIRING_MARGIN`] times `f_max` on the fine
    /// mesh.
    ///
    /// # Errors
    /// [`NumericalError`] if a mesh has not exactly one rigid translation
    /// ([`FePencil::eigenvalues_up_to`]).
    pub fn fe_frequencies_extrapolated(
        &self,
        h: f64,
        f_max: f64,
    ) -> Result<Vec<f64>, NumericalError> {
        let two_pi = 2.0 * std::f64::consts::PI;
        let lam_max = (two_pi * FE_PAIRING_MARGIN * f_max).powi(2);
        // the two meshes on two threads
        let coarse_pencil = self.fe_pencil(h);
        let (fine, coarse) = std::thread::scope(|s| {
            let coarse = s.spawn(|| coarse_pencil.eigenvalues_up_to(lam_max));
            let fine = self.fe_pencil(0.5 * h).eigenvalues_up_to(lam_max);
            let coarse = coarse
                .join()
                .unwrap_or_else(|p| std::panic::resume_unwind(p));
            (fine, coarse)
        });
        let fine = fine?;
        let mut coarse = coarse?;
        let mut bound = lam_max;
        while coarse.len() < fine.len() && coarse.len() < coarse_pencil.len() {
            bound *= 4.0;
            coarse = coarse_pencil.eigenvalues_up_to(bound)?;
        }
        let mut out = vec![0.0];
        for (f, c) in fine.iter().zip(&coarse).skip(1) {
            let (ff, fc) = (f.sqrt() / two_pi, c.sqrt() / two_pi);
            let l2 = (4.0 * ff * ff - fc * fc) / 3.0;
            let fx = l2.max(0.0).sqrt();
            if fx <= f_max {
                out.push(fx);
            }
        }
        Ok(out)
    }
}

/// How far above `f_max` (a factor) the fine mesh's eigenvalues are
/// computed for [`Wheelset::fe_frequencies_extrapolated`]: an extrapolated
/// frequency is below `f_max` only if its fine one is below this factor
/// times `f_max` unless the coarse mesh is more than 60 % stiffer, far
/// beyond a usable mesh.
pub const FE_PAIRING_MARGIN: f64 = 1.5;
