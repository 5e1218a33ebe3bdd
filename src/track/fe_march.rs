//! The time-domain march of the finite-element track under a moving point
//! force (docs/verification.md §11): the independent second method for the
//! moving-contact kernels of the periodic track.
//!
//! `M u'' + C u' + K u = Q(t) N(x(t))` with the real banded matrices of
//! [`FiniteElementTrack`] (`C = tau K_rail` plus the support dampers) and
//! the consistent load `N(x)` of the deflection shape functions at the
//! moving contact `x(t)`, integrated by Newmark's average-acceleration rule
//! (unconditionally stable, no numerical damping, period error
//! `(w dt)^2 / 12`). Each step is linear in the step's own force, so the
//! rail deflection at the contact is `z_n = z_pred + c_n Q_n` with
//! `c_n = N^T K_eff^{-1} N`: the same one-unknown structure as the
//! Green's-function march, and a contact law can be solved on it step by
//! step.

use super::finite_element::{FiniteElementTrack, BAND};
use crate::error::{Error, NumericalError, ParameterError};

const WIDTH: usize = 2 * BAND + 1;

#[inline]
fn idx(i: usize, j: usize) -> usize {
    i * WIDTH + (j + BAND - i)
}

/// Banded LU without pivoting in place (the matrices here are symmetric
/// positive definite).
fn factor(a: &mut [f64], n: usize, what: &'static str) -> Result<(), Error> {
    for k in 0..n {
        let piv = a[idx(k, k)];
        if !(piv > 0.0) {
            return Err(NumericalError::CheckFailed {
                what,
                detail: format!("pivot {piv} at DOF {k}"),
            }
            .into());
        }
        let hi = (k + BAND).min(n - 1);
        for i in (k + 1)..=hi {
            let fac = a[idx(i, k)] / piv;
            a[idx(i, k)] = fac;
            for j in (k + 1)..=hi {
                let v = a[idx(k, j)];
                a[idx(i, j)] -= fac * v;
            }
        }
    }
    Ok(())
}

/// Solves with the factors of [`factor`] in place.
fn solve(a: &[f64], b: &mut [f64]) {
    let n = b.len();
    for k in 0..n {
        let hi = (k + BAND).min(n - 1);
        let bk = b[k];
        for i in (k + 1)..=hi {
            b[i] -= a[idx(i, k)] * bk;
        }
    }
    for k in (0..n).rev() {
        let hi = (k + BAND).min(n - 1);
        let mut s = b[k];
        for j in (k + 1)..=hi {
            s -= a[idx(k, j)] * b[j];
        }
        b[k] = s / a[idx(k, k)];
    }
}

/// `y += A x` for a banded `A`.
fn band_mul_add(a: &[f64], x: &[f64], y: &mut [f64]) {
    let n = x.len();
    for i in 0..n {
        let lo = i.saturating_sub(BAND);
        let hi = (i + BAND).min(n - 1);
        let mut s = 0.0;
        for j in lo..=hi {
            s += a[idx(i, j)] * x[j];
        }
        y[i] += s;
    }
}

/// The Newmark march of a [`FiniteElementTrack`] under one moving point
/// force: [`Self::start_static`], then per step [`Self::predict`] at the
/// contact position and [`Self::commit`] of the step's force.
#[derive(Debug, Clone)]
pub struct FiniteElementMarch {
    fe: FiniteElementTrack,
    dt: f64,
    /// Factors of `K + (2/dt) C + (4/dt^2) M`.
    keff: Vec<f64>,
    /// Factors of `K` (the static start).
    kstat: Vec<f64>,
    m: Vec<f64>,
    c: Vec<f64>,
    u: Vec<f64>,
    vel: Vec<f64>,
    acc: Vec<f64>,
    /// The step's response without its own force, and to a unit force.
    u_pred: Vec<f64>,
    u_unit: Vec<f64>,
    tmp: Vec<f64>,
}

impl FiniteElementMarch {
    /// The march of `fe` at the time step `dt` (s), at rest.
    ///
    /// # Errors
    /// [`ParameterError`] for `dt` not finite and positive;
    /// [`NumericalError`] for a non-positive pivot.
    pub fn new(fe: &FiniteElementTrack, dt: f64) -> Result<Self, Error> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(ParameterError::NotPositive {
                parameter: "finite-element march time step".into(),
                value: dt,
                unit: "s",
            }
            .into());
        }
        let n = fe.dofs();
        let (k, c, m) = fe.assemble_real();
        let (a0, a1) = (4.0 / (dt * dt), 2.0 / dt);
        let mut keff: Vec<f64> = (0..k.len()).map(|i| k[i] + a1 * c[i] + a0 * m[i]).collect();
        factor(&mut keff, n, "finite-element march")?;
        let mut kstat = k;
        factor(&mut kstat, n, "finite-element static solve")?;
        Ok(FiniteElementMarch {
            fe: fe.clone(),
            dt,
            keff,
            kstat,
            m,
            c,
            u: vec![0.0; n],
            vel: vec![0.0; n],
            acc: vec![0.0; n],
            u_pred: vec![0.0; n],
            u_unit: vec![0.0; n],
            tmp: vec![0.0; n],
        })
    }

    /// The track.
    pub fn track(&self) -> &FiniteElementTrack {
        &self.fe
    }

    /// Rests in the static equilibrium under the force `q` (N) at `x` (m)
    /// and returns the static deflection there, m.
    ///
    /// # Errors
    /// [`ParameterError`] for `x` outside the rail.
    pub fn start_static(&mut self, x: f64, q: f64) -> Result<f64, Error> {
        let (d, nw) = self.fe.point(x)?;
        self.u.iter_mut().for_each(|v| *v = 0.0);
        for i in 0..4 {
            self.u[d[i]] += q * nw[i];
        }
        solve(&self.kstat, &mut self.u);
        self.vel.iter_mut().for_each(|v| *v = 0.0);
        self.acc.iter_mut().for_each(|v| *v = 0.0);
        Ok((0..4).map(|i| nw[i] * self.u[d[i]]).sum())
    }

    /// The next step with the contact at `x` (m): `(z_pred, c)`, the
    /// deflection there without the step's own force (m) and its
    /// compliance to that force (m/N).
    ///
    /// # Errors
    /// [`ParameterError`] for `x` outside the rail.
    pub fn predict(&mut self, x: f64) -> Result<(f64, f64), Error> {
        let dt = self.dt;
        let (a0, a1) = (4.0 / (dt * dt), 2.0 / dt);
        let (d, nw) = self.fe.point(x)?;
        self.u_pred.iter_mut().for_each(|v| *v = 0.0);
        self.rhs_add_history(a0, a1);
        solve(&self.keff, &mut self.u_pred);
        self.u_unit.iter_mut().for_each(|v| *v = 0.0);
        for i in 0..4 {
            self.u_unit[d[i]] += nw[i];
        }
        solve(&self.keff, &mut self.u_unit);
        let z = (0..4).map(|i| nw[i] * self.u_pred[d[i]]).sum();
        let c = (0..4).map(|i| nw[i] * self.u_unit[d[i]]).sum();
        Ok((z, c))
    }

    /// One step with a prescribed force `q` (N) at `x` (m): returns the
    /// deflection there, m (one solve; [`Self::predict`] and
    /// [`Self::commit`] when the force depends on the deflection).
    ///
    /// # Errors
    /// [`ParameterError`] for `x` outside the rail.
    pub fn advance(&mut self, x: f64, q: f64) -> Result<f64, Error> {
        let dt = self.dt;
        let (a0, a1) = (4.0 / (dt * dt), 2.0 / dt);
        let (d, nw) = self.fe.point(x)?;
        self.u_pred.iter_mut().for_each(|v| *v = 0.0);
        for i in 0..4 {
            self.u_pred[d[i]] += q * nw[i];
        }
        self.rhs_add_history(a0, a1);
        solve(&self.keff, &mut self.u_pred);
        self.u_unit.iter_mut().for_each(|v| *v = 0.0);
        self.commit(0.0);
        Ok((0..4).map(|i| nw[i] * self.u[d[i]]).sum())
    }

    /// Adds `M (a0 u + (4/dt) v + a) + C (a1 u + v)` to `u_pred`.
    fn rhs_add_history(&mut self, a0: f64, a1: f64) {
        let dt = self.dt;
        for i in 0..self.u.len() {
            self.tmp[i] = a0 * self.u[i] + (4.0 / dt) * self.vel[i] + self.acc[i];
        }
        band_mul_add(&self.m, &self.tmp, &mut self.u_pred);
        for i in 0..self.u.len() {
            self.tmp[i] = a1 * self.u[i] + self.vel[i];
        }
        band_mul_add(&self.c, &self.tmp, &mut self.u_pred);
    }

    /// Completes the predicted step with its force `q` (N).
    pub fn commit(&mut self, q: f64) {
        let dt = self.dt;
        let a0 = 4.0 / (dt * dt);
        for i in 0..self.u.len() {
            let u_new = self.u_pred[i] + q * self.u_unit[i];
            let a_new = a0 * (u_new - self.u[i]) - (4.0 / dt) * self.vel[i] - self.acc[i];
            self.vel[i] += 0.5 * dt * (self.acc[i] + a_new);
            self.acc[i] = a_new;
            self.u[i] = u_new;
        }
    }

    /// The rail deflection at `x` (m) now, m.
    ///
    /// # Errors
    /// [`ParameterError`] for `x` outside the rail.
    pub fn deflection(&self, x: f64) -> Result<f64, Error> {
        let (d, nw) = self.fe.point(x)?;
        Ok((0..4).map(|i| nw[i] * self.u[d[i]]).sum())
    }
}
