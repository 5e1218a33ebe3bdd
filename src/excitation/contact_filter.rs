//! The contact filter (docs/model.md §12): the contact patch averages the
//! roughness over its length, so short wavelengths excite the contact less
//! than a point would.
//!
//! - [`ContactFilter::None`]: `H = 1` (a point contact);
//! - [`ContactFilter::hertz_1d`]: the one-dimensional Hertz-weighted
//!   average over the patch length `2a`, `H(k a) = 2 J_1(k a) / (k a)`
//!   (`a` the Hertz semi-axis along the rail at the static load `Q0`);
//! - [`ContactFilter::cnossos`]: the tabulated CNOSSOS-EU filters (three
//!   tables: wheel load / wheel diameter 50 kN / 920 mm, 100 kN / 920 mm,
//!   50 kN / 680 mm), interpolated in load and diameter as stated on
//!   [`CnossosFilter::new`].
//!
//! [`ContactFilter::amplitude`] gives the amplitude factor `|H|` at a
//! wavenumber; a band level is corrected by `20 lg |H|` dB.

use crate::error::{fmt_value, positive, ParameterError};
use crate::excitation::spectrum::{band_wavelength_m, TABLE_BANDS, TABLE_FIRST_INDEX};

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

/// CNOSSOS-EU contact filter, wheel load 50 kN, wheel diameter 920 mm, dB
/// per wavelength band (200 cm .. 0.08 cm, reference-data/roughness_spectra.toml).
pub const CNOSSOS_50KN_920MM_DB: [f64; TABLE_BANDS] = [
    0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -0.1, -0.1, -0.3, -0.6, -1.1, -1.3,
    -3.5, -5.3, -8.0, -12.0, -16.8, -17.7, -18.0, -21.5, -21.8, -22.8, -24.0, -24.5, -25.0, -27.3,
    -28.1, -28.9, -29.7,
];
/// CNOSSOS-EU contact filter, 100 kN, 920 mm, dB per wavelength band.
pub const CNOSSOS_100KN_920MM_DB: [f64; TABLE_BANDS] = [
    0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -0.1, -0.2, -0.3, -0.6, -1.0, -1.8,
    -3.2, -5.4, -8.7, -12.2, -16.7, -17.7, -17.8, -20.7, -22.1, -22.8, -24.0, -24.5, -24.7, -27.0,
    -27.8, -28.6, -29.4, -30.2,
];
/// CNOSSOS-EU contact filter, 50 kN, 680 mm, dB per wavelength band.
pub const CNOSSOS_50KN_680MM_DB: [f64; TABLE_BANDS] = [
    0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -0.1, -0.2, -0.3, -0.7, -1.2,
    -2.0, -4.1, -6.0, -9.2, -13.8, -17.2, -17.7, -18.6, -21.5, -22.3, -23.1, -24.4, -24.5, -25.0,
    -28.0, -28.8, -29.6,
];

/// Name of the contact-patch semi-axis in errors.
pub const SEMI_AXIS: &str = "contact-patch semi-axis a";
/// Name of the wheel load of the CNOSSOS filter in errors.
pub const FILTER_LOAD: &str = "contact-filter wheel load";
/// Name of the wheel diameter of the CNOSSOS filter in errors.
pub const FILTER_DIAMETER: &str = "contact-filter wheel diameter";

/// The CNOSSOS-EU filter at one wheel load and diameter (the tables blended
/// as [`CnossosFilter::new`] states), in dB per table band.
#[derive(Debug, Clone, PartialEq)]
pub struct CnossosFilter {
    db: [f64; TABLE_BANDS],
    load_n: f64,
    diameter_m: f64,
}

impl CnossosFilter {
    /// The filter for the wheel load `load_n` (N) and wheel diameter
    /// `diameter_m` (m). The tables give 50 and 100 kN at 920 mm and 50 kN
    /// at 680 mm; between them the level (dB) is interpolated linearly in
    /// `log2(Q / 50 kN)` (load) plus linearly in `(920 mm - D) / 240 mm`
    /// (diameter), each fraction clamped to `[0, 1]`: a load or diameter
    /// outside the tabulated range takes the nearest table (no
    /// extrapolation). At a tabulated pair the table is returned exactly.
    ///
    /// # Errors
    /// [`ParameterError`] for a load or diameter not positive and finite.
    pub fn new(load_n: f64, diameter_m: f64) -> Result<Self, ParameterError> {
        positive(FILTER_LOAD, load_n, "N")?;
        positive(FILTER_DIAMETER, diameter_m, "m")?;
        let s_load = (load_n / 50e3).log2().clamp(0.0, 1.0);
        let s_diam = ((0.92 - diameter_m) / 0.24).clamp(0.0, 1.0);
        let mut db = [0.0; TABLE_BANDS];
        for (i, d) in db.iter_mut().enumerate() {
            let base = CNOSSOS_50KN_920MM_DB[i];
            *d = base
                + s_load * (CNOSSOS_100KN_920MM_DB[i] - base)
                + s_diam * (CNOSSOS_50KN_680MM_DB[i] - base);
        }
        Ok(CnossosFilter {
            db,
            load_n,
            diameter_m,
        })
    }

    /// The level per table band (200 cm .. 0.08 cm), dB.
    pub fn levels_db(&self) -> &[f64; TABLE_BANDS] {
        &self.db
    }

    /// The wheel load and diameter, N and m.
    pub fn load_and_diameter(&self) -> (f64, f64) {
        (self.load_n, self.diameter_m)
    }

    /// The level at wavelength `lambda` (m), dB: linear in `lg lambda`
    /// between band centres, 0 dB above the longest band (the tables are 0
    /// there) and the last value below the shortest.
    pub fn level_db(&self, lambda: f64) -> f64 {
        // table index as a real number: lambda_i = 10^((33 - i)/10) mm
        let idx = 33.0 - 10.0 * (lambda * 1e3).log10() - TABLE_FIRST_INDEX as f64;
        if !(idx > 0.0) {
            return self.db[0];
        }
        let last = (TABLE_BANDS - 1) as f64;
        if idx >= last {
            return self.db[TABLE_BANDS - 1];
        }
        let i = idx.floor() as usize;
        let t = idx - i as f64;
        self.db[i] + t * (self.db[i + 1] - self.db[i])
    }
}

/// A contact filter.
#[derive(Debug, Clone, PartialEq)]
pub enum ContactFilter {
    /// No filter, `H = 1`.
    None,
    /// The one-dimensional Hertz average over `2a`; the field is the
    /// semi-axis `a` along the rail, m.
    Hertz1d {
        /// Semi-axis of the contact patch along the rail, m.
        semi_axis_m: f64,
    },
    /// The tabulated CNOSSOS-EU filter.
    Cnossos(Box<CnossosFilter>),
}

impl ContactFilter {
    /// The Hertz filter for the semi-axis `semi_axis_m` (m) along the rail.
    ///
    /// # Errors
    /// [`ParameterError`] naming [`SEMI_AXIS`] if not positive and finite.
    pub fn hertz_1d(semi_axis_m: f64) -> Result<Self, ParameterError> {
        positive(SEMI_AXIS, semi_axis_m, "m")?;
        Ok(ContactFilter::Hertz1d { semi_axis_m })
    }

    /// The CNOSSOS-EU filter at wheel load `load_n` (N) and diameter
    /// `diameter_m` (m) (see [`CnossosFilter::new`]).
    ///
    /// # Errors
    /// As [`CnossosFilter::new`].
    pub fn cnossos(load_n: f64, diameter_m: f64) -> Result<Self, ParameterError> {
        Ok(ContactFilter::Cnossos(Box::new(CnossosFilter::new(
            load_n, diameter_m,
        )?)))
    }

    /// The amplitude factor `|H(k)|` (dimensionless, 0..1) at the wavenumber
    /// `k` (rad/m, >= 0; the sign is ignored).
    pub fn amplitude(&self, wavenumber_rad_per_m: f64) -> f64 {
        let k = wavenumber_rad_per_m.abs();
        match self {
            ContactFilter::None => 1.0,
            ContactFilter::Hertz1d { semi_axis_m } => hertz_1d_transfer(k * semi_axis_m).abs(),
            ContactFilter::Cnossos(f) => {
                if k == 0.0 {
                    return 1.0;
                }
                10f64.powf(f.level_db(TWO_PI / k) / 20.0)
            }
        }
    }

    /// The correction of a band level at wavelength `lambda` (m), dB
    /// (`20 lg |H|`; `-inf` at a zero of the Hertz filter).
    pub fn level_db(&self, lambda: f64) -> f64 {
        match self {
            ContactFilter::Cnossos(f) => f.level_db(lambda),
            _ => 20.0 * self.amplitude(TWO_PI / lambda).log10(),
        }
    }

    /// The TOML spelling of the filter kind.
    pub fn name(&self) -> &'static str {
        match self {
            ContactFilter::None => "none",
            ContactFilter::Hertz1d { .. } => "hertz_1d",
            ContactFilter::Cnossos(_) => "cnossos",
        }
    }
}

/// `2 J_1(u) / u` (1 at `u = 0`; the series below `1e-4`).
pub fn hertz_1d_transfer(u: f64) -> f64 {
    if u.abs() < 1e-4 {
        1.0 - u * u / 8.0
    } else {
        2.0 * libm::j1(u) / u
    }
}

/// The semi-axis (m) along the rail of the elliptic Hertz patch of a wheel of
/// rolling radius `r_wheel` (m) on a rail crown of transverse radius
/// `r_rail` (m), both of Young's modulus `young` (Pa) and Poisson's ratio
/// `nu`, at the normal load `load` (N): [`crate::contact::hertz_ellipse`]
/// (elliptic Hertz theory, the solve shared with the Hertz constant and the
/// wear law's patch).
///
/// # Errors
/// [`ParameterError`] for inputs not positive and finite or a Poisson's
/// ratio outside `[0, 0.5)`; a solve that does not converge (curvature
/// ratios beyond 1e12) is reported as an inconsistent geometry.
pub fn hertz_semi_axis_along_rail(
    r_wheel: f64,
    r_rail: f64,
    young: f64,
    nu: f64,
    load: f64,
) -> Result<f64, ParameterError> {
    positive("wheel radius", r_wheel, "m")?;
    positive("rail crown radius", r_rail, "m")?;
    positive("Young's modulus", young, "Pa")?;
    positive("contact load", load, "N")?;
    if !(0.0..0.5).contains(&nu) {
        return Err(ParameterError::Inconsistent {
            parameter: "Poisson's ratio".into(),
            reason: format!("nu = {} must lie in [0, 0.5)", fmt_value(nu)),
        });
    }
    crate::contact::hertz_ellipse(r_wheel, r_rail, young, nu, load)
        .map(|h| h.along_m)
        .map_err(|e| ParameterError::Inconsistent {
            parameter: "wheel radius".into(),
            reason: e.to_string(),
        })
}

/// The exact wavelength (m) of table band `i` (0: 200 cm).
pub fn table_wavelength_m(i: usize) -> f64 {
    band_wavelength_m(TABLE_FIRST_INDEX + i as i32)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Hertz filter at `k a = 0.01` differs from 1 by `(ka)^2/8`.
    const LONG_WAVE_TOL: f64 = 2e-5;
    /// Greenwood's approximation of the ellipse is within 1-2 % for curvature
    /// ratios below 5.
    const GREENWOOD_TOL: f64 = 0.02;

    #[test]
    fn filters_tend_to_one_at_long_wavelengths() {
        let h = ContactFilter::hertz_1d(6e-3).unwrap();
        assert!((h.amplitude(0.01 / 6e-3) - 1.0).abs() < LONG_WAVE_TOL);
        assert_eq!(h.amplitude(0.0), 1.0);
        // first zero of J1 at 3.8317: the filter vanishes there
        assert!(h.amplitude(3.831_705_97 / 6e-3) < 1e-8);
        let c = ContactFilter::cnossos(70e3, 0.92).unwrap();
        assert_eq!(c.amplitude(TWO_PI / 3.0), 1.0);
        assert_eq!(ContactFilter::None.amplitude(1e4), 1.0);
    }

    #[test]
    fn cnossos_equals_its_tables_at_the_tabulated_loads() {
        for (q, d, t) in [
            (50e3, 0.92, &CNOSSOS_50KN_920MM_DB),
            (100e3, 0.92, &CNOSSOS_100KN_920MM_DB),
            (50e3, 0.68, &CNOSSOS_50KN_680MM_DB),
        ] {
            let f = CnossosFilter::new(q, d).unwrap();
            for (i, l) in t.iter().enumerate() {
                // at the exact band centre the interpolation returns the table
                let got = f.level_db(table_wavelength_m(i));
                assert!((got - l).abs() < 1e-9, "{q} {d} band {i}: {got} vs {l}");
            }
        }
        // in between: between the two tables
        let f = CnossosFilter::new(70e3, 0.92).unwrap();
        let i = 20;
        let (a, b) = (CNOSSOS_50KN_920MM_DB[i], CNOSSOS_100KN_920MM_DB[i]);
        let l = f.levels_db()[i];
        assert!(l <= a.max(b) && l >= a.min(b));
        assert!(CnossosFilter::new(-1.0, 0.9).is_err());
    }

    #[test]
    fn hertz_semi_axis_of_the_default_contact() {
        // the paper's wheel 0.46 m on a 0.30 m crown at 70 kN: the patch is
        // longer along the rail (the smaller curvature)
        let a = hertz_semi_axis_along_rail(0.46, 0.30, 210e9, 0.3, 70e3).unwrap();
        let b = hertz_semi_axis_along_rail(0.30, 0.46, 210e9, 0.3, 70e3).unwrap();
        assert!(a > b, "{a} {b}");
        // Greenwood's approximation (a/b = (B/A)^(2/3), sqrt(a b) the sphere
        // value at R_e = sqrt(R_w R_r)) gives 6.38 mm
        let sphere = |r: f64| (3.0 * 70e3 * r / (4.0 * 210e9 / (2.0 * 0.91))).cbrt();
        let approx = sphere((0.46f64 * 0.30).sqrt()) * (0.46f64 / 0.30).cbrt();
        assert!((a / approx - 1.0).abs() < GREENWOOD_TOL, "{a} {approx}");
        // a circle is the sphere formula
        let c = hertz_semi_axis_along_rail(0.4, 0.4, 210e9, 0.3, 70e3).unwrap();
        assert!((c / sphere(0.4) - 1.0).abs() < 1e-12);
    }
}
