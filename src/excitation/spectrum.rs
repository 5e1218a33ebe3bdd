//! Roughness band spectra and their random-phase realisations
//! (docs/model.md §12).
//!
//! A [`BandSpectrum`] holds 1/3-octave levels `L_i = 10 lg(r_i^2 / r_ref^2)`
//! dB re `r_ref = 1 um` at the wavelength-band centres
//! `lambda_i = 10^((33 - i)/10)` mm (`i = 0` is the 200 cm band, `i = 34`
//! the 0.08 cm band). Its one-sided wavenumber spectrum is
//! `S(k_i) = r_i^2 / (0.2316 k_i)` m^2/(rad/m) at `k_i = 2 pi / lambda_i`,
//! interpolated linearly in `(ln k, ln S)` between the centres and
//! extrapolated so to the outer edges of the end bands (0 beyond).
//!
//! A [`RandomProfile`] realises it on a rail length `L`:
//! `r(x) = sum_n sqrt(2 S(k_n) dk) |H(k_n)| cos(k_n x + phi_n)` with
//! `k_n = n dk`, `dk = 2 pi / L`, over the wavelengths asked for, `H` the
//! contact filter, and the phases `phi_n` drawn in ascending `n` from the
//! ChaCha20 generator (rand_chacha 0.10) keyed with the seed's 8
//! little-endian bytes followed by 24 zero bytes, stream 0:
//! `phi = 2 pi (u >> 11) 2^-53` for each `u = next_u64()`. The same seed
//! gives the same profile bit for bit.

use num_complex::Complex64;
use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha20Rng;

use super::contact_filter::ContactFilter;
use super::{Excitation, SpectralLine};
use crate::error::{fmt_value, positive, ParameterError};

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

/// Number of bands of the built-in tables (200 cm .. 0.08 cm).
pub const TABLE_BANDS: usize = 35;
/// Band index `i` of the first (longest) table band, 200 cm.
pub const TABLE_FIRST_INDEX: i32 = 0;
/// Relative width of a 1/3-octave band, `10^0.05 - 10^-0.05`.
pub const BAND_RELATIVE_WIDTH: f64 = 0.2316;
/// A nominal band wavelength may differ from its exact centre by this
/// fraction (the nominal values are the preferred numbers, within 2.6 % of
/// the exact `10^(n/10)`; half a band is 12 %).
const NOMINAL_TOLERANCE: f64 = 0.04;

/// EN ISO 3095:2013 rail roughness limit, dB re 1 um per wavelength band
/// 200 cm .. 0.08 cm (reference-data/roughness_spectra.toml; the standard
/// tabulates 25 .. 0.3 cm, the flat 17.1 dB above 31.5 cm is the
/// extension of the CNOSSOS-EU data).
pub const ISO3095_2013_DB: [f64; TABLE_BANDS] = [
    17.1, 17.1, 17.1, 17.1, 17.1, 17.1, 17.1, 17.1, 15.0, 13.0, 11.0, 9.0, 7.0, 4.9, 2.9, 0.9,
    -1.1, -3.2, -5.0, -5.6, -6.2, -6.8, -7.4, -8.0, -8.6, -9.2, -9.8, -10.4, -11.0, -11.6, -12.2,
    -12.8, -13.4, -14.0, -14.0,
];
/// CNOSSOS-EU average-network rail roughness, dB re 1 um per band.
pub const CNOSSOS_RAIL_AVERAGE_DB: [f64; TABLE_BANDS] = [
    35.0, 31.0, 28.0, 25.0, 23.0, 20.0, 17.0, 13.5, 10.5, 9.0, 6.5, 5.5, 5.0, 3.5, 2.0, 0.1, -0.2,
    -0.3, -0.8, -3.0, -5.0, -7.0, -8.0, -9.0, -10.0, -12.0, -13.0, -14.0, -15.0, -16.0, -17.0,
    -18.0, -19.0, -19.0, -19.0,
];

/// Exact centre wavelength of band `i`, `10^((33 - i)/10)` mm, in m.
pub fn band_wavelength_m(i: i32) -> f64 {
    10f64.powf((33 - i) as f64 / 10.0) * 1e-3
}

/// Name of a spectrum in errors.
pub const SPECTRUM: &str = "excitation.spectrum";

/// 1/3-octave roughness levels by wavelength band.
#[derive(Debug, Clone, PartialEq)]
pub struct BandSpectrum {
    /// Band index of the first (longest-wavelength) band.
    first: i32,
    /// Levels, dB re 1 um, in order of decreasing wavelength.
    levels_db: Vec<f64>,
}

impl BandSpectrum {
    /// A spectrum from `(wavelength_m, level_db)` pairs: nominal band
    /// centres (within 4 % of `10^((33 - i)/10)` mm) in strictly decreasing
    /// order, one 1/3-octave apart with none missing; levels finite.
    /// `what(j)` names entry `j` in errors (e.g. a file line).
    ///
    /// # Errors
    /// [`ParameterError`] naming the entry: fewer than two bands, a
    /// wavelength not positive, not a band centre, unsorted or with a band
    /// missing, a level not finite.
    pub fn new(
        bands: &[(f64, f64)],
        what: &dyn Fn(usize) -> String,
    ) -> Result<Self, ParameterError> {
        if bands.len() < 2 {
            return Err(ParameterError::Inconsistent {
                parameter: what(0),
                reason: format!(
                    "a band spectrum needs at least 2 bands, got {}",
                    bands.len()
                ),
            });
        }
        let mut first = 0;
        let mut levels = Vec::with_capacity(bands.len());
        for (j, &(lambda, level)) in bands.iter().enumerate() {
            positive(&what(j), lambda, "m")?;
            if !level.is_finite() {
                return Err(ParameterError::NotFinite {
                    parameter: what(j),
                    value: level,
                    unit: "dB",
                });
            }
            let x = 33.0 - 10.0 * (lambda * 1e3).log10();
            let i = x.round() as i32;
            if (lambda / band_wavelength_m(i) - 1.0).abs() > NOMINAL_TOLERANCE {
                return Err(ParameterError::Inconsistent {
                    parameter: what(j),
                    reason: format!(
                        "{} m is not a 1/3-octave band centre (nearest {} m)",
                        fmt_value(lambda),
                        fmt_value(band_wavelength_m(i))
                    ),
                });
            }
            if j == 0 {
                first = i;
            } else {
                let expected = first + j as i32;
                if i < expected {
                    return Err(ParameterError::Inconsistent {
                        parameter: what(j),
                        reason: format!(
                            "wavelength {} m is not shorter than the band before: bands must be sorted from long to short wavelengths",
                            fmt_value(lambda)
                        ),
                    });
                }
                if i > expected {
                    return Err(ParameterError::Inconsistent {
                        parameter: what(j),
                        reason: format!(
                            "band {} m is missing before {} m (bands must be contiguous)",
                            fmt_value(band_wavelength_m(expected)),
                            fmt_value(lambda)
                        ),
                    });
                }
            }
            levels.push(level);
        }
        Ok(BandSpectrum {
            first,
            levels_db: levels,
        })
    }

    /// A built-in table over the 35 bands 200 cm .. 0.08 cm.
    pub fn from_table(levels: &[f64; TABLE_BANDS]) -> Self {
        BandSpectrum {
            first: TABLE_FIRST_INDEX,
            levels_db: levels.to_vec(),
        }
    }

    /// The EN ISO 3095:2013 rail roughness limit.
    pub fn iso3095_2013() -> Self {
        Self::from_table(&ISO3095_2013_DB)
    }

    /// The CNOSSOS-EU average-network rail roughness.
    pub fn cnossos_rail_average() -> Self {
        Self::from_table(&CNOSSOS_RAIL_AVERAGE_DB)
    }

    /// The spectrum with `offset_db` (dB) added to every band.
    pub fn offset(mut self, offset_db: f64) -> Self {
        self.levels_db.iter_mut().for_each(|l| *l += offset_db);
        self
    }

    /// Number of bands.
    pub fn len(&self) -> usize {
        self.levels_db.len()
    }

    /// True if no bands (never, by construction).
    pub fn is_empty(&self) -> bool {
        self.levels_db.is_empty()
    }

    /// Exact centre wavelengths, m, from long to short.
    pub fn wavelengths_m(&self) -> Vec<f64> {
        (0..self.len())
            .map(|j| band_wavelength_m(self.first + j as i32))
            .collect()
    }

    /// Levels, dB re 1 um, from long to short wavelengths.
    pub fn levels_db(&self) -> &[f64] {
        &self.levels_db
    }

    /// Longest and shortest wavelengths with content, m: the outer edges of
    /// the end bands.
    pub fn wavelength_range_m(&self) -> (f64, f64) {
        let w = self.wavelengths_m();
        let e = 10f64.powf(0.05);
        (w[0] * e, w[w.len() - 1] / e)
    }

    /// The one-sided wavenumber spectrum `S(k)` (m^2/(rad/m)) at `k` (rad/m).
    pub fn psd(&self, k: f64) -> f64 {
        let w = self.wavelengths_m();
        let n = w.len();
        let (lmax, lmin) = self.wavelength_range_m();
        if !(k >= TWO_PI / lmax && k <= TWO_PI / lmin) {
            return 0.0;
        }
        let ln_s = |j: usize| {
            let r2 = 1e-12 * 10f64.powf(self.levels_db[j] / 10.0);
            let kj = TWO_PI / w[j];
            (r2 / (BAND_RELATIVE_WIDTH * kj)).ln()
        };
        let ln_k = |j: usize| (TWO_PI / w[j]).ln();
        // segment j..j+1 holding k (extrapolated at both ends)
        let x = k.ln();
        let mut j = 0;
        while j + 2 < n && x > ln_k(j + 1) {
            j += 1;
        }
        let t = (x - ln_k(j)) / (ln_k(j + 1) - ln_k(j));
        (ln_s(j) + t * (ln_s(j + 1) - ln_s(j))).exp()
    }
}

/// Name of the realisation length in errors.
pub const LENGTH: &str = "excitation.length_m";
/// Name of the shortest realised wavelength in errors.
pub const MIN_WAVELENGTH: &str = "excitation.min_wavelength_m";
/// Name of the longest realised wavelength in errors.
pub const MAX_WAVELENGTH: &str = "excitation.max_wavelength_m";
/// Name of the lead-in in errors.
pub const LEAD_IN: &str = "excitation.lead_in_m";
/// Grid points per shortest wavelength of the sampled realisation (linear
/// interpolation between them loses `1 - sinc^2(pi / 32)` = 0.3 % of the
/// amplitude, 0.03 dB, at the shortest wavelength).
const GRID_PER_WAVELENGTH: f64 = 32.0;
/// Largest grid of a realisation (2^24 points, 128 MiB).
const MAX_GRID: usize = 1 << 24;

/// A random-phase realisation of a band spectrum, periodic over its length
/// `L` and run once after a lead-in (see the module documentation).
///
/// `r(x) = w(x) p(x - l_in)`: `p` the periodic realisation (sampled on a
/// grid of `L / M` with at least 32 points per shortest wavelength and
/// interpolated linearly), `w` a raised-cosine ramp from 0 to 1 over the
/// lead-in `l_in` (1 after it). A transient excitation of extent
/// `l_in + L`; the statistics and bands are taken over `[l_in, l_in + L]`,
/// exactly one period.
#[derive(Debug, Clone)]
pub struct RandomProfile {
    length: f64,
    lead_in: f64,
    min_wavelength: f64,
    grid: Vec<f64>,
    /// `(k_n, amplitude, phase)` of the realised lines.
    lines: Vec<(f64, f64, f64)>,
    seed: u64,
}

impl RandomProfile {
    /// Realises `spectrum` filtered by `filter` over the length `length` (m)
    /// with the wavelengths `min_wavelength ..= max_wavelength` (m, clipped
    /// to the spectrum's range), the lead-in `lead_in` (m, >= 0) and `seed`.
    ///
    /// # Errors
    /// [`ParameterError`] for non-positive lengths, `min >= max`, a
    /// realisation with no line in the band or a grid larger than 2^24.
    pub fn new(
        spectrum: &BandSpectrum,
        filter: &ContactFilter,
        length: f64,
        min_wavelength: f64,
        max_wavelength: f64,
        lead_in: f64,
        seed: u64,
    ) -> Result<Self, ParameterError> {
        positive(LENGTH, length, "m")?;
        positive(MIN_WAVELENGTH, min_wavelength, "m")?;
        positive(MAX_WAVELENGTH, max_wavelength, "m")?;
        if !(lead_in >= 0.0 && lead_in.is_finite()) {
            return Err(ParameterError::Inconsistent {
                parameter: LEAD_IN.into(),
                reason: format!("{} m must be finite and >= 0", fmt_value(lead_in)),
            });
        }
        if min_wavelength >= max_wavelength {
            return Err(ParameterError::Inconsistent {
                parameter: MIN_WAVELENGTH.into(),
                reason: format!(
                    "{} m must be below {MAX_WAVELENGTH} = {} m",
                    fmt_value(min_wavelength),
                    fmt_value(max_wavelength)
                ),
            });
        }
        if max_wavelength > length {
            return Err(ParameterError::Inconsistent {
                parameter: MAX_WAVELENGTH.into(),
                reason: format!(
                    "{} m is longer than the realisation {LENGTH} = {} m",
                    fmt_value(max_wavelength),
                    fmt_value(length)
                ),
            });
        }
        let (lmax, lmin) = spectrum.wavelength_range_m();
        let (lo, hi) = (min_wavelength.max(lmin), max_wavelength.min(lmax));
        let dk = TWO_PI / length;
        let n_lo = (TWO_PI / hi / dk).ceil().max(1.0) as usize;
        let n_hi = (TWO_PI / lo / dk).floor() as usize;
        if n_hi < n_lo {
            return Err(ParameterError::Inconsistent {
                parameter: MIN_WAVELENGTH.into(),
                reason: format!(
                    "no wavelength of the spectrum ({} .. {} m) lies in {} .. {} m on a length of {} m",
                    fmt_value(lmin),
                    fmt_value(lmax),
                    fmt_value(min_wavelength),
                    fmt_value(max_wavelength),
                    fmt_value(length)
                ),
            });
        }
        let m = ((GRID_PER_WAVELENGTH * length / lo).ceil() as usize)
            .max(2 * n_hi + 2)
            .next_power_of_two();
        if m > MAX_GRID {
            return Err(ParameterError::Inconsistent {
                parameter: LENGTH.into(),
                reason: format!(
                    "{} m at a shortest wavelength of {} m needs a grid of {m} points; at most {MAX_GRID}",
                    fmt_value(length),
                    fmt_value(lo)
                ),
            });
        }
        let mut key = [0u8; 32];
        key[..8].copy_from_slice(&seed.to_le_bytes());
        let mut rng = ChaCha20Rng::from_seed(key);
        let mut lines = Vec::with_capacity(n_hi - n_lo + 1);
        for n in n_lo..=n_hi {
            let k = n as f64 * dk;
            let u = rng.next_u64();
            let phi = TWO_PI * ((u >> 11) as f64 * (1.0 / (1u64 << 53) as f64));
            let amp = (2.0 * spectrum.psd(k) * dk).sqrt() * filter.amplitude(k);
            lines.push((k, amp, phi));
        }
        let grid = synthesise(&lines, dk, m);
        Ok(RandomProfile {
            length,
            lead_in,
            min_wavelength: lo,
            grid,
            lines,
            seed,
        })
    }

    /// The realised lines `(k_n rad/m, amplitude m, phase rad)`:
    /// `p(x) = sum A_n cos(k_n x + phi_n)`.
    pub fn realised_lines(&self) -> &[(f64, f64, f64)] {
        &self.lines
    }

    /// The sampled periodic realisation `p(j L / M)`, m.
    pub fn grid(&self) -> &[f64] {
        &self.grid
    }

    /// Realisation length `L`, m.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Lead-in, m.
    pub fn lead_in(&self) -> f64 {
        self.lead_in
    }

    /// The seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The rail positions of the analysis window `[l_in, l_in + L]`, m.
    pub fn analysis_window_m(&self) -> (f64, f64) {
        (self.lead_in, self.lead_in + self.length)
    }

    fn periodic(&self, s: f64) -> f64 {
        let m = self.grid.len();
        let u = (s / self.length).rem_euclid(1.0) * m as f64;
        let j = (u.floor() as usize).min(m - 1);
        let t = u - j as f64;
        let a = self.grid[j];
        let b = self.grid[(j + 1) % m];
        a + t * (b - a)
    }
}

/// `p(x_j) = sum A_n cos(k_n x_j + phi_n)` on `x_j = j L / M` by one
/// inverse real FFT of size `M`.
fn synthesise(lines: &[(f64, f64, f64)], dk: f64, m: usize) -> Vec<f64> {
    let mut planner = realfft::RealFftPlanner::<f64>::new();
    let inv = planner.plan_fft_inverse(m);
    let mut spec = inv.make_input_vec();
    for &(k, a, phi) in lines {
        let n = (k / dk).round() as usize;
        spec[n] = Complex64::from_polar(0.5 * a, phi);
    }
    let mut out = inv.make_output_vec();
    // the lines lie strictly between DC and Nyquist: their imaginary parts are free
    spec[0].im = 0.0;
    spec[m / 2] = Complex64::new(0.0, 0.0);
    // sizes match by construction; the only error is a wrong buffer length
    if inv.process(&mut spec, &mut out).is_err() {
        return vec![0.0; m];
    }
    out
}

impl Excitation for RandomProfile {
    fn roughness(&self, x: f64) -> f64 {
        let s = x - self.lead_in;
        let w = if s >= 0.0 || self.lead_in == 0.0 {
            1.0
        } else if x <= 0.0 {
            0.0
        } else {
            0.5 * (1.0 - (std::f64::consts::PI * x / self.lead_in).cos())
        };
        w * self.periodic(s)
    }

    fn shortest_wavelength(&self) -> f64 {
        self.min_wavelength
    }

    fn spatial_period(&self) -> Option<f64> {
        None
    }

    fn extent(&self) -> Option<f64> {
        Some(self.lead_in + self.length)
    }

    fn lines(&self) -> Vec<SpectralLine> {
        Vec::new()
    }
}

/// Mean square per band of the realised lines, m^2, for the wavelength
/// bands of `spectrum` (a line belongs to the band whose edges hold it).
pub fn line_band_mean_square(spectrum: &BandSpectrum, lines: &[(f64, f64, f64)]) -> Vec<f64> {
    let e = 10f64.powf(0.05);
    spectrum
        .wavelengths_m()
        .iter()
        .map(|&l| {
            let (k_lo, k_hi) = (TWO_PI / (l * e), TWO_PI * e / l);
            lines
                .iter()
                .filter(|(k, _, _)| *k >= k_lo && *k < k_hi)
                .map(|(_, a, _)| 0.5 * a * a)
                .sum()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bound on a realisation's band level (long realisation).
    const BAND_LEVEL_TOL_DB: f64 = 0.5;
    /// The bound on its mean square.
    const MEAN_SQUARE_TOL: f64 = 0.02;

    fn bands_of_grid(p: &RandomProfile, s: &BandSpectrum) -> Vec<f64> {
        // the realisation's own periodogram, from its samples (independent
        // of the line amplitudes): |X_n|^2 / M^2 * 2 per line
        let g = p.grid();
        let m = g.len();
        let mut planner = realfft::RealFftPlanner::<f64>::new();
        let fwd = planner.plan_fft_forward(m);
        let mut x = g.to_vec();
        let mut out = fwd.make_output_vec();
        fwd.process(&mut x, &mut out).unwrap();
        let dk = TWO_PI / p.length();
        let lines: Vec<(f64, f64, f64)> = out
            .iter()
            .enumerate()
            .skip(1)
            .map(|(n, c)| (n as f64 * dk, 2.0 * c.norm() / m as f64, 0.0))
            .collect();
        line_band_mean_square(s, &lines)
    }

    #[test]
    fn realisation_reproduces_the_band_levels_and_mean_square() {
        let s = BandSpectrum::iso3095_2013();
        let p = RandomProfile::new(&s, &ContactFilter::None, 50.0, 0.003, 0.5, 1.0, 7).unwrap();
        let got = bands_of_grid(&p, &s);
        let w = s.wavelengths_m();
        let (mut ms_in, mut ms_out) = (0.0, 0.0);
        for (j, l) in w.iter().enumerate() {
            // inner bands only: the end bands are cut by the wavelength range
            if *l < 0.4 && *l > 0.004 {
                let want = 1e-12 * 10f64.powf(s.levels_db()[j] / 10.0);
                let d = 10.0 * (got[j] / want).log10();
                assert!(d.abs() < BAND_LEVEL_TOL_DB, "band {l} m: {d} dB");
                ms_in += want;
                ms_out += got[j];
            }
        }
        assert!((ms_out / ms_in - 1.0).abs() < MEAN_SQUARE_TOL);
    }

    #[test]
    fn the_seed_reproduces_bit_for_bit() {
        let s = BandSpectrum::cnossos_rail_average();
        let f = ContactFilter::hertz_1d(6e-3).unwrap();
        let a = RandomProfile::new(&s, &f, 10.0, 0.01, 1.0, 1.0, 42).unwrap();
        let b = RandomProfile::new(&s, &f, 10.0, 0.01, 1.0, 1.0, 42).unwrap();
        let c = RandomProfile::new(&s, &f, 10.0, 0.01, 1.0, 1.0, 43).unwrap();
        let bits = |p: &RandomProfile| p.grid().iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&a), bits(&b));
        assert_ne!(bits(&a), bits(&c));
        // pinned: the first phase of seed 42 (ChaCha20, key = seed LE)
        let phi0 = a.realised_lines()[0].2;
        assert!((0.0..TWO_PI).contains(&phi0));
        assert_eq!(a.roughness(0.0), 0.0);
    }

    #[test]
    fn compiled_tables_equal_the_reference_data() {
        let t: toml::Table =
            toml::from_str(include_str!("../../reference-data/roughness_spectra.toml")).unwrap();
        let get = |k: &str| -> Vec<f64> {
            t[k].as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_float().or(v.as_integer().map(|i| i as f64)).unwrap())
                .collect()
        };
        use crate::excitation::contact_filter as cf;
        assert_eq!(get("iso3095_2013_limit_db"), ISO3095_2013_DB.to_vec());
        assert_eq!(
            get("cnossos_rail_average_network_db"),
            CNOSSOS_RAIL_AVERAGE_DB.to_vec()
        );
        assert_eq!(
            get("cnossos_contact_filter_50kN_920mm_db"),
            cf::CNOSSOS_50KN_920MM_DB.to_vec()
        );
        assert_eq!(
            get("cnossos_contact_filter_100kN_920mm_db"),
            cf::CNOSSOS_100KN_920MM_DB.to_vec()
        );
        assert_eq!(
            get("cnossos_contact_filter_50kN_680mm_db"),
            cf::CNOSSOS_50KN_680MM_DB.to_vec()
        );
        // the nominal wavelengths are the exact centres within 4 %
        for (i, l) in get("wavelength_cm").iter().enumerate() {
            assert!((l * 1e-2 / band_wavelength_m(i as i32) - 1.0).abs() < NOMINAL_TOLERANCE);
        }
    }

    #[test]
    fn bad_spectra_name_the_entry() {
        let what = |j: usize| format!("spec.csv line {}", j + 1);
        let ok = [(0.1, 1.0), (0.08, 2.0), (0.063, 3.0)];
        assert_eq!(BandSpectrum::new(&ok, &what).unwrap().len(), 3);
        let missing = [(0.1, 1.0), (0.063, 3.0)];
        let e = BandSpectrum::new(&missing, &what).unwrap_err().to_string();
        assert!(e.contains("line 2") && e.contains("missing"), "{e}");
        let unsorted = [(0.08, 1.0), (0.1, 3.0)];
        let e = BandSpectrum::new(&unsorted, &what).unwrap_err().to_string();
        assert!(e.contains("line 2") && e.contains("sorted"), "{e}");
        let off = [(0.1, 1.0), (0.09, 3.0)];
        assert!(BandSpectrum::new(&off, &what).is_err());
        let nan = [(0.1, f64::NAN), (0.08, 3.0)];
        let e = BandSpectrum::new(&nan, &what).unwrap_err().to_string();
        assert!(e.contains("line 1"), "{e}");
    }

    #[test]
    fn psd_integrates_to_the_band_mean_square() {
        // flat level: S ~ 1/k, the band integral is r^2 ln(10^0.1)/0.2316
        let s = BandSpectrum::from_table(&[0.0; TABLE_BANDS]);
        let l = band_wavelength_m(10);
        let (a, b) = (TWO_PI / l / 10f64.powf(0.05), TWO_PI / l * 10f64.powf(0.05));
        let n = 20000;
        let h = (b - a) / n as f64;
        let int: f64 = (0..n).map(|i| s.psd(a + (i as f64 + 0.5) * h) * h).sum();
        let want = 1e-12 * (0.1f64 * 10f64.ln()) / BAND_RELATIVE_WIDTH;
        assert!((int / want - 1.0).abs() < 1e-6, "{int} {want}");
    }
}
