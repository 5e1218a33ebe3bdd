//! The wheelset: a uniform free-free Timoshenko axle carrying rigid bodies
//! (axle boxes, wheels, brake discs), symmetric modes only (docs/model.md §2).
//!
//! Two independent methods give the symmetric natural frequencies and the
//! mass-normalised mode values at the wheel:
//! - [`Wheelset::fe_modes`]: a Timoshenko finite-element model of the half
//!   axle (interdependent-interpolation elements: cubic deflection, quadratic
//!   rotation, exact static stiffness, no shear locking; consistent mass with
//!   rotary inertia), symmetry `psi = 0` imposed at the centre;
//! - [`Wheelset::tmm_modes`]: the exact transfer-matrix frequency equation of
//!   the Timoshenko beam segments between the bodies, with the body jumps
//!   `V+ = V- - M w^2 v`, `M+ = M- - J w^2 psi`, roots bracketed by a scan
//!   and refined by Brent's method.
//!
//! [`WheelsetModes`] is the plan object the solvers use: the modes up to the
//! highest frequency kept, with the receptance `alpha_w(omega)` and the
//! Green's function `g_w(t)` at the wheel (the rigid translation included).

use num_complex::Complex64;

use crate::error::{Error, NumericalError, ParameterError};
use crate::math::numerics::{brent_root, expm4, gauss_legendre, mat4_mul, Mat4, MAT4_IDENTITY};

mod fe;
pub use fe::{FePencil, BAND as FE_BAND, FE_PAIRING_MARGIN};

/// Positions closer than this are taken as equal (a body at the axle
/// centre, mirror positions), m: hand-typed positions are given to 1 um at
/// best.
pub const POSITION_TOLERANCE_M: f64 = 1e-6;

/// The part a rigid body plays on the wheelset.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BodyKind {
    /// Axle box (journal bearing); the static load acts here.
    AxleBox,
    /// Wheel; the contact force acts here.
    Wheel,
    /// Brake disc.
    BrakeDisc,
}

/// A rigid body attached to the axle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxleBody {
    /// What the body is.
    pub kind: BodyKind,
    /// Distance of its centre from the left axle end, m.
    pub position_m: f64,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Mass-moment of inertia about the bending axis, kg m^2.
    pub inertia_kg_m2: f64,
}

/// The physical parameters of the wheelset: a uniform free-free Timoshenko
/// axle with rigid bodies, mirror-symmetric about the axle centre.
#[derive(Debug, Clone, PartialEq)]
pub struct WheelsetParams {
    /// Axle length `l`, m.
    pub axle_length_m: f64,
    /// Axle diameter (solid circle), m.
    pub axle_diameter_m: f64,
    /// Young's modulus `E`, Pa.
    pub young_modulus_pa: f64,
    /// Shear modulus `G`, Pa.
    pub shear_modulus_pa: f64,
    /// Density `rho`, kg/m^3.
    pub density_kg_per_m3: f64,
    /// Shear coefficient `kappa_a`.
    pub shear_coefficient: f64,
    /// Modal damping ratio `zeta_w` of every flexible mode.
    pub modal_damping_ratio: f64,
    /// Highest natural frequency kept in the modal sums, Hz.
    pub max_mode_frequency_hz: f64,
    /// The rigid bodies (the caller checks the mirror symmetry).
    pub bodies: Vec<AxleBody>,
}

impl WheelsetParams {
    /// Total wheelset mass (axle and bodies), kg.
    pub fn total_mass_kg(&self) -> f64 {
        let area = std::f64::consts::PI * self.axle_diameter_m.powi(2) / 4.0;
        self.density_kg_per_m3 * area * self.axle_length_m
            + self.bodies.iter().map(|b| b.mass_kg).sum::<f64>()
    }

    /// Checks that every value is finite and positive and every body lies
    /// inside the axle.
    ///
    /// # Errors
    /// The first [`ParameterError`], naming the physical quantity.
    pub fn validate(&self) -> Result<(), ParameterError> {
        let pos = |name: &str, x: f64, unit: &'static str| {
            crate::error::positive(name, x, unit).map(|_| ())
        };
        pos("axle length l", self.axle_length_m, "m")?;
        pos("axle diameter", self.axle_diameter_m, "m")?;
        pos("axle Young's modulus E", self.young_modulus_pa, "Pa")?;
        pos("axle shear modulus G", self.shear_modulus_pa, "Pa")?;
        pos("axle density rho", self.density_kg_per_m3, "kg/m^3")?;
        pos("axle shear coefficient kappa", self.shear_coefficient, "")?;
        pos("modal damping ratio zeta_w", self.modal_damping_ratio, "")?;
        pos("highest mode frequency", self.max_mode_frequency_hz, "Hz")?;
        for (i, b) in self.bodies.iter().enumerate() {
            pos(&format!("body {i} position"), b.position_m, "m")?;
            pos(&format!("body {i} mass"), b.mass_kg, "kg")?;
            pos(&format!("body {i} inertia"), b.inertia_kg_m2, "kg m^2")?;
            if b.position_m >= self.axle_length_m {
                return Err(ParameterError::Inconsistent {
                    parameter: format!("body {i} position"),
                    reason: "the body lies outside the axle".into(),
                });
            }
        }
        Ok(())
    }
}

/// Largest element length of the finite-element check mesh, m. The
/// interdependent-interpolation element carries a constant shear strain, so
/// its frequencies converge like h^2 where shear matters (measured: 2.3e-4
/// relative at 4.1 kHz with 1 cm, 6e-5 with 5 mm); the check in
/// [`Wheelset::modal`] Richardson-extrapolates the meshes h and h/2, which
/// removes the h^2 term (measured 5e-6).
pub const FE_MAX_ELEMENT_LENGTH_M: f64 = 0.01;

/// Frequency step of the transfer-matrix root scan, Hz. Two symmetric
/// modes closer than this would be missed; the FE/TMM count check catches it.
pub const TMM_SCAN_STEP_HZ: f64 = 0.5;

/// Steps of [`TMM_SCAN_STEP_HZ`] between the points at which
/// [`Wheelset::modal`] first looks for the transfer-matrix roots (32 Hz:
/// symmetric wheelset modes lie tens of Hz apart or more; where two do fall
/// within one interval the count check against FE sends it back to the fine
/// scan).
pub const TMM_SCAN_STRIDE: usize = 64;

/// Relative size of the rigid-mode eigenvalue of the FE model compared with
/// the first flexible one, above which the model is reported as broken.
const RIGID_MODE_TOLERANCE: f64 = 1e-8;

/// Shift of the shift-invert FE eigenproblem, Hz (near the lowest flexible
/// modes, which are then resolved to ~1e-12 relative).
const FE_SHIFT_HZ: f64 = 100.0;

/// One symmetric mode of the free-free wheelset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode {
    /// Natural frequency, Hz (0 for the rigid translation).
    pub frequency_hz: f64,
    /// Deflection at the wheel of the mode normalised to unit modal mass of
    /// the whole wheelset, 1/sqrt(kg).
    pub wheel_value: f64,
}

impl Mode {
    /// Angular natural frequency, rad/s.
    pub fn omega(&self) -> f64 {
        2.0 * std::f64::consts::PI * self.frequency_hz
    }
}

/// A rigid body on the half axle, as the models see it.
#[derive(Debug, Clone, Copy)]
struct HalfBody {
    /// Position from the left end, m (at most l/2).
    y: f64,
    /// Mass on the half model, kg (half the mass for a body at the centre).
    mass: f64,
    /// Inertia on the half model, kg m^2.
    inertia: f64,
    /// Is this a wheel?
    wheel: bool,
}

/// A validated wheelset.
#[derive(Debug, Clone)]
pub struct Wheelset {
    params: WheelsetParams,
    /// Cross-section area, m^2.
    area: f64,
    /// Second moment of area, m^4.
    second_moment: f64,
    half_bodies: Vec<HalfBody>,
    wheel_y: f64,
}

impl Wheelset {
    /// Builds a wheelset from its parameters.
    ///
    /// # Errors
    /// [`ParameterError`] for any invalid value (see
    /// [`WheelsetParams::validate`]) or no wheel on the left half.
    pub fn new(params: &WheelsetParams) -> Result<Self, ParameterError> {
        params.validate()?;
        let d = params.axle_diameter_m;
        let area = std::f64::consts::PI * d * d / 4.0;
        let second_moment = std::f64::consts::PI * d.powi(4) / 64.0;
        let half = 0.5 * params.axle_length_m;
        let mut half_bodies: Vec<HalfBody> = params
            .bodies
            .iter()
            .filter(|b| b.position_m <= half + POSITION_TOLERANCE_M)
            .map(|b| {
                let at_centre = (b.position_m - half).abs() <= POSITION_TOLERANCE_M;
                let f = if at_centre { 0.5 } else { 1.0 };
                HalfBody {
                    y: if at_centre { half } else { b.position_m },
                    mass: f * b.mass_kg,
                    inertia: f * b.inertia_kg_m2,
                    wheel: b.kind == BodyKind::Wheel,
                }
            })
            .collect();
        half_bodies.sort_by(|a, b| a.y.total_cmp(&b.y));
        let wheel_y = half_bodies
            .iter()
            .find(|b| b.wheel)
            .map(|b| b.y)
            .ok_or_else(|| ParameterError::Inconsistent {
                parameter: "wheelset bodies".into(),
                reason: "no wheel on the left half of the axle".into(),
            })?;
        Ok(Wheelset {
            params: params.clone(),
            area,
            second_moment,
            half_bodies,
            wheel_y,
        })
    }

    /// The parameters it was built from.
    pub fn params(&self) -> &WheelsetParams {
        &self.params
    }

    /// Total mass, kg.
    pub fn total_mass(&self) -> f64 {
        self.params.total_mass_kg()
    }

    /// Position of the (left) wheel from the left axle end, m.
    pub fn wheel_position(&self) -> f64 {
        self.wheel_y
    }

    /// Onset of the second Timoshenko spectrum `sqrt(kappa G A / (rho I))`,
    /// Hz; above it the beam model loses physical meaning.
    pub fn second_spectrum_hz(&self) -> f64 {
        let p = &self.params;
        (p.shear_coefficient * p.shear_modulus_pa * self.area
            / (p.density_kg_per_m3 * self.second_moment))
            .sqrt()
            / (2.0 * std::f64::consts::PI)
    }

    /// Station positions of the half axle: ends, bodies, centre (sorted, unique).
    fn stations(&self) -> Vec<f64> {
        let half = 0.5 * self.params.axle_length_m;
        let mut s = vec![0.0];
        for b in &self.half_bodies {
            if b.y > 0.0 && b.y < half {
                s.push(b.y);
            }
        }
        s.push(half);
        s
    }

    // ---- transfer matrices ------------------------------------------------

    /// Reference length of the scaled state, m (half axle).
    fn lref(&self) -> f64 {
        0.5 * self.params.axle_length_m
    }

    /// Scaled state-space matrix `A` of `dx/dxi = A x`, `xi = y / L`, for
    /// `x = [v/L, psi, M L/EI, V L^2/EI]`.
    fn field_matrix(&self, omega: f64) -> Mat4 {
        let p = &self.params;
        let l = self.lref();
        let ei = p.young_modulus_pa * self.second_moment;
        let kga = p.shear_coefficient * p.shear_modulus_pa * self.area;
        let rho = p.density_kg_per_m3;
        let w2 = omega * omega;
        [
            [0.0, 1.0, 0.0, ei / (kga * l * l)],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, -rho * self.second_moment * w2 * l * l / ei, 0.0, -1.0],
            [-rho * self.area * w2 * l.powi(4) / ei, 0.0, 0.0, 0.0],
        ]
    }

    /// Transfer matrix of an axle segment of length `len` m (scaled state).
    fn field_transfer(&self, omega: f64, len: f64) -> Mat4 {
        let a = self.field_matrix(omega);
        let s = len / self.lref();
        let mut as_ = a;
        for row in as_.iter_mut() {
            for v in row.iter_mut() {
                *v *= s;
            }
        }
        expm4(&as_)
    }

    /// Jump across a rigid body (scaled state).
    fn body_jump(&self, omega: f64, mass: f64, inertia: f64) -> Mat4 {
        let p = &self.params;
        let l = self.lref();
        let ei = p.young_modulus_pa * self.second_moment;
        let w2 = omega * omega;
        let mut t = MAT4_IDENTITY;
        t[3][0] = -mass * w2 * l.powi(3) / ei;
        t[2][1] = -inertia * w2 * l / ei;
        t
    }

    /// Transfer matrix from the left end to the centre, bodies included;
    /// also returns the matrices at every station for mode shapes.
    fn half_transfer(&self, omega: f64) -> Mat4 {
        let st = self.stations();
        let mut t = MAT4_IDENTITY;
        for w in st.windows(2) {
            t = mat4_mul(&self.field_transfer(omega, w[1] - w[0]), &t);
            for b in self
                .half_bodies
                .iter()
                .filter(|b| (b.y - w[1]).abs() < 1e-12)
            {
                t = mat4_mul(&self.body_jump(omega, b.mass, b.inertia), &t);
            }
        }
        t
    }

    /// The symmetric frequency determinant: free left end (`M = V = 0`),
    /// symmetry at the centre (`psi = 0`, `V = 0`).
    pub fn tmm_determinant(&self, omega: f64) -> f64 {
        let t = self.half_transfer(omega);
        t[1][0] * t[3][1] - t[1][1] * t[3][0]
    }

    /// Symmetric modes up to `f_max` Hz by the exact transfer-matrix
    /// frequency equation, the rigid translation first; the mode values at
    /// the wheel come from the null vector and a Gauss-Legendre integral of
    /// the kinetic energy along the axle. The roots are bracketed by a scan
    /// in steps of [`TMM_SCAN_STEP_HZ`] and refined by Brent's method.
    ///
    /// # Errors
    /// [`NumericalError`] if a root cannot be refined.
    pub fn tmm_modes(&self, f_max: f64) -> Result<Vec<Mode>, NumericalError> {
        self.tmm_modes_scanned(f_max, 1)
    }

    /// [`Self::tmm_modes`] with the scan's sign changes looked for every
    /// `stride` steps of [`TMM_SCAN_STEP_HZ`] and then located on the fine
    /// grid by bisection over its points: the same brackets, hence the same
    /// roots bit for bit, wherever a coarse interval holds at most one root
    /// of the fine scan; an interval with two roots shows no sign change and
    /// loses both (the caller's count check against the FE model catches
    /// that, [`Self::modal`]).
    ///
    /// # Errors
    /// As [`Self::tmm_modes`].
    pub fn tmm_modes_scanned(
        &self,
        f_max: f64,
        stride: usize,
    ) -> Result<Vec<Mode>, NumericalError> {
        let two_pi = 2.0 * std::f64::consts::PI;
        let mut modes = vec![Mode {
            frequency_hz: 0.0,
            wheel_value: 1.0 / self.total_mass().sqrt(),
        }];
        let stride = stride.max(1);
        let nsteps = (f_max / TMM_SCAN_STEP_HZ).ceil() as usize;
        let grid = |k: usize| 0.5 * TMM_SCAN_STEP_HZ + k as f64 * TMM_SCAN_STEP_HZ;
        let det = |k: usize| self.tmm_determinant(two_pi * grid(k));
        // a sign change between grid points k-1 and k (as the fine scan)
        let changes = |d_prev: f64, d: f64| d == 0.0 || d.signum() != d_prev.signum();
        let mut k_prev = 0;
        let mut d_prev = det(0);
        while k_prev < nsteps {
            let k_next = (k_prev + stride).min(nsteps);
            let d_next = det(k_next);
            if changes(d_prev, d_next) {
                // a fine sign change in (k_prev, k_next], by bisection over the grid
                let (mut a, mut da, mut b, mut db) = (k_prev, d_prev, k_next, d_next);
                while b - a > 1 {
                    let c = a + (b - a) / 2;
                    let dc = det(c);
                    if changes(da, dc) {
                        (b, db) = (c, dc);
                    } else {
                        (a, da) = (c, dc);
                    }
                }
                let (f_prev, f) = (grid(a), grid(b));
                let root = brent_root(
                    |ff| self.tmm_determinant(two_pi * ff),
                    f_prev,
                    f,
                    1e-12 * f,
                    "wheelset transfer-matrix frequency",
                )?;
                if root <= f_max {
                    modes.push(Mode {
                        frequency_hz: root,
                        wheel_value: self.tmm_wheel_value(two_pi * root),
                    });
                }
                // go on from the bracket's end, as the fine scan
                (k_prev, d_prev) = (b, db);
            } else {
                (k_prev, d_prev) = (k_next, d_next);
            }
        }
        Ok(modes)
    }

    /// Mass-normalised wheel value of the symmetric mode at `omega`.
    fn tmm_wheel_value(&self, omega: f64) -> f64 {
        let t = self.half_transfer(omega);
        // null vector of [[t10, t11], [t30, t31]] (v0, psi0)
        let (a, b, c, d) = (t[1][0], t[1][1], t[3][0], t[3][1]);
        let (v0, p0) = if a.hypot(b) >= c.hypot(d) {
            (b, -a)
        } else {
            (d, -c)
        };
        let p = &self.params;
        let l = self.lref();
        let rho = p.density_kg_per_m3;
        let st = self.stations();
        let (gx, gw) = gauss_legendre(24);
        let mut x: [f64; 4] = [v0, p0, 0.0, 0.0];
        let mut kinetic = 0.0; // half wheelset, per omega^2
        let mut wheel_v = 0.0;
        let apply = |m: &Mat4, x: &[f64; 4]| -> [f64; 4] {
            let mut y = [0.0; 4];
            for i in 0..4 {
                for j in 0..4 {
                    y[i] += m[i][j] * x[j];
                }
            }
            y
        };
        for w in st.windows(2) {
            let len = w[1] - w[0];
            for (xg, wg) in gx.iter().zip(&gw) {
                let s = 0.5 * (xg + 1.0) * len;
                let y = apply(&self.field_transfer(omega, s), &x);
                let v = y[0] * l;
                let psi = y[1];
                kinetic += 0.5
                    * wg
                    * len
                    * (rho * self.area * v * v + rho * self.second_moment * psi * psi);
            }
            x = apply(&self.field_transfer(omega, len), &x);
            for b in self
                .half_bodies
                .iter()
                .filter(|b| (b.y - w[1]).abs() < 1e-12)
            {
                let v = x[0] * l;
                kinetic += b.mass * v * v + b.inertia * x[1] * x[1];
                if b.wheel {
                    wheel_v = v;
                }
                x = apply(&self.body_jump(omega, b.mass, b.inertia), &x);
            }
        }
        // full modal mass = 2 x half
        (wheel_v / (2.0 * kinetic).sqrt()).abs()
    }

    /// The modal plan of this wheelset: the exact transfer-matrix modes up to
    /// the highest frequency kept, checked against the (extrapolated) FE
    /// model: same number of modes, frequencies within
    /// [`crate::tolerances::WHEELSET_FE_TMM`].
    ///
    /// # Errors
    /// [`Error::Numerical`] if the two methods disagree.
    pub fn modal(&self) -> Result<WheelsetModes, Error> {
        let f_max = self.params.max_mode_frequency_hz;
        let h = FE_MAX_ELEMENT_LENGTH_M.min(self.params.axle_length_m / 200.0);
        let fe = self.fe_frequencies_extrapolated(h, f_max)?;
        let mut tmm = self.tmm_modes_scanned(f_max, TMM_SCAN_STRIDE)?;
        if tmm.len() != fe.len() {
            // two roots within one coarse interval: the fine scan
            tmm = self.tmm_modes(f_max)?;
        }
        check_modes_agree(&fe, &tmm)?;
        Ok(WheelsetModes::new(
            self.total_mass(),
            tmm,
            self.params.modal_damping_ratio,
        ))
    }
}

/// Checks that the FE frequencies (Hz) and the transfer-matrix modes agree
/// (count and frequency).
fn check_modes_agree(fe: &[f64], tmm: &[Mode]) -> Result<(), NumericalError> {
    if fe.len() != tmm.len() {
        return Err(NumericalError::CheckFailed {
            what: "wheelset modes",
            detail: format!(
                "FE finds {} symmetric modes, transfer matrices {}",
                fe.len(),
                tmm.len()
            ),
        });
    }
    for (&a, b) in fe.iter().zip(tmm).skip(1) {
        let rel = (a - b.frequency_hz).abs() / b.frequency_hz;
        if rel > crate::tolerances::WHEELSET_FE_TMM {
            return Err(NumericalError::CheckFailed {
                what: "wheelset modes",
                detail: format!(
                    "FE {a} Hz vs transfer matrix {} Hz (relative {rel:e})",
                    b.frequency_hz
                ),
            });
        }
    }
    Ok(())
}

/// Modal data of the wheelset at the wheel: the plan object of the wheel
/// receptance and Green's function.
#[derive(Debug, Clone)]
pub struct WheelsetModes {
    total_mass: f64,
    modes: Vec<Mode>,
    zeta: f64,
}

impl WheelsetModes {
    /// Builds the plan from a mode list whose first entry is the rigid
    /// translation (only the total mass is used for it).
    pub fn new(total_mass: f64, modes: Vec<Mode>, zeta: f64) -> Self {
        WheelsetModes {
            total_mass,
            modes,
            zeta,
        }
    }

    /// A rigid wheelset of total mass `m` kg (rigid translation only).
    pub fn rigid(total_mass: f64) -> Self {
        WheelsetModes {
            total_mass,
            modes: vec![Mode {
                frequency_hz: 0.0,
                wheel_value: 1.0 / total_mass.sqrt(),
            }],
            zeta: 0.0,
        }
    }

    /// Total mass, kg.
    pub fn total_mass(&self) -> f64 {
        self.total_mass
    }

    /// The modes, rigid translation first.
    pub fn modes(&self) -> &[Mode] {
        &self.modes
    }

    /// Modal damping ratio of the flexible modes.
    pub fn damping_ratio(&self) -> f64 {
        self.zeta
    }

    /// Wheel receptance `alpha_w(omega)`, m/N: displacement of one wheel per
    /// unit pair of equal forces on both wheels,
    /// `-2/(M_ws w^2) + sum_n 2 phi_n^2 / (w_n^2 - w^2 + 2 i zeta w_n w)`.
    /// Singular at `omega = 0` (the free rigid translation).
    pub fn receptance(&self, omega: f64) -> Complex64 {
        let mut a = Complex64::new(-2.0 / (self.total_mass * omega * omega), 0.0);
        for m in self.modes.iter().skip(1) {
            let wn = m.omega();
            let den = Complex64::new(wn * wn - omega * omega, 2.0 * self.zeta * wn * omega);
            a += 2.0 * m.wheel_value * m.wheel_value / den;
        }
        a
    }

    /// Wheel Green's function `g_w(t)`, m/(N s): `2 t / M_ws + sum_n 2 phi_n^2
    /// exp(-zeta w_n t) sin(w_dn t) / w_dn` for `t >= 0`, 0 before.
    pub fn green(&self, t: f64) -> f64 {
        if t <= 0.0 {
            return 0.0;
        }
        let mut g = 2.0 * t / self.total_mass;
        for m in self.modes.iter().skip(1) {
            let wn = m.omega();
            let wd = wn * (1.0 - self.zeta * self.zeta).sqrt();
            g += 2.0 * m.wheel_value * m.wheel_value * (-self.zeta * wn * t).exp() * (wd * t).sin()
                / wd;
        }
        g
    }
}
