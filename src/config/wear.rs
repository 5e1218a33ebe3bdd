//! The `[wear]` section: the frictional-work wear law and the traffic of
//! the corrugation-growth model (docs/model.md §13), one declaration per
//! key; [`WearSection::law`] builds the physics ([`crate::wear::WearLaw`]).

use super::declare::{choice, comment, number, section, Section};
use super::{ContactParams, STEEL_POISSON_RATIO, STEEL_YOUNG_MODULUS_PA};
use crate::error::{Error, ParameterError};
use crate::wear::law::names;
use crate::wear::{HertzPatch, SlipLaw, TrafficGroup, WearLaw, WearParams};

choice! {
    /// How the tangential force depends on the creepage (docs/model.md §13).
    #[derive(Default)]
    pub enum SlipLawKind {
        /// Partial slip, the cubic law of Vermeulen & Johnson (1964) with
        /// Kalker's creep coefficient `C_11`.
        #[default]
        VermeulenJohnson = "vermeulen_johnson",
        /// Full slip: the tangential force is `mu Q`.
        FullSlip = "full_slip",
    }
}

/// Wheel rolling radius of the patch when `[contact]` gives only the Hertz
/// constant, m: the geometry the paper's constant comes from
/// (docs/model.md §9).
pub const PAPER_WHEEL_RADIUS_M: f64 = 0.46;
/// Rail crown radius of the patch when `[contact]` gives only the Hertz
/// constant, m (docs/model.md §9).
pub const PAPER_RAIL_CROWN_RADIUS_M: f64 = 0.30;

section! {
    /// `[[wear.traffic]]`: one group of a traffic mix.
    pub struct TrafficParams in "wear.traffic", every key required {
        /// Velocity of the group, m/s.
        velocity_m_per_s: f64 => number("m/s", 0.1, 200.0,
            "running speed of the group",
            "the user's traffic"),
        /// Share of the passages.
        weight: f64 => number("", 1e-9, 1e9,
            "share of the wheel passages of the group (normalised by the sum of the weights)",
            "the user's traffic"),
    }
}

section! {
    /// `[wear]`: frictional-work wear of the rail under a steady
    /// longitudinal creepage and the traffic of the growth model
    /// (docs/model.md §13; reference-data/wear.toml gives the sources).
    pub struct WearSection in "wear",
        about "frictional-work wear w = k_w (frictional energy per area) and corrugation growth (docs/model.md §13)" {
        /// Wear coefficient `k_w`, m^3/J.
        wear_coefficient_m3_per_j: f64 = 6.8e-13 => number("m^3/J", 0.0, 1e-9,
            "wear coefficient k_w: worn volume per frictional energy (0: no wear)",
            "mild wear of rail steel, 5.3 ug/(m mm^2) per N/mm^2 of T gamma / A (Braghin et al., Wear 261 (2006) 1253) over 7850 kg/m^3 (reference-data/wear.toml)"),
        /// Friction coefficient `mu`.
        friction_coefficient: f64 = 0.3 => number("", 1e-3, 1.0,
            "wheel/rail friction coefficient",
            "dry rail, typical 0.3-0.5 (reference-data/wear.toml)"),
        /// Steady longitudinal creepage `gamma`.
        creepage: f64 = 0.002 => number("", 0.0, 0.2,
            "steady longitudinal creepage (traction or braking); 0: free rolling, no wear",
            "moderate traction, 0.1-0.5 % (reference-data/wear.toml)"),
        /// The slip law.
        slip_law: SlipLawKind = SlipLawKind::VermeulenJohnson => comment(
            "slip law: \"vermeulen_johnson\" (partial slip, T = mu Q [1 - (1 - gamma/gamma_s)^3], gamma_s = 3 mu Q / (G a b C_11))\nor \"full_slip\" (T = mu Q); default: vermeulen_johnson"),
        /// Kalker's creep coefficient `C_11`.
        kalker_c11: f64 = 4.3 => number("", 0.5, 20.0,
            "Kalker's longitudinal creep coefficient C_11 of the partial-slip law",
            "Kalker (1967) table, a/b = 1.3, nu = 0.3: about 4.3 (reference-data/wear.toml)")
            .when("slip_law", "vermeulen_johnson"),
        /// The traffic mix (empty: none).
        traffic: Vec<TrafficParams> = Vec::new() => comment(
            "traffic mix for the combined growth rate: [[wear.traffic]] groups of velocity_m_per_s and weight;\nnone by default"),
    }
}

impl WearSection {
    /// Checks every key against its range.
    ///
    /// # Errors
    /// The first [`ParameterError`] found.
    pub fn validate(&self) -> Result<(), ParameterError> {
        self.check_values(Self::SPEC.name)
    }

    /// The Hertz patch at the static load of `contact`: its radii and
    /// elastic constants, or those of the paper's geometry
    /// ([`PAPER_WHEEL_RADIUS_M`], [`PAPER_RAIL_CROWN_RADIUS_M`], steel)
    /// when only the Hertz constant is given.
    ///
    /// # Errors
    /// As [`HertzPatch::from_geometry`], naming the `contact.*` keys.
    pub fn patch(&self, contact: &ContactParams) -> Result<HertzPatch, Error> {
        HertzPatch::from_geometry(
            contact.wheel_radius_m.unwrap_or(PAPER_WHEEL_RADIUS_M),
            contact
                .rail_crown_radius_m
                .unwrap_or(PAPER_RAIL_CROWN_RADIUS_M),
            contact.young_modulus_pa.unwrap_or(STEEL_YOUNG_MODULUS_PA),
            contact.poisson_ratio.unwrap_or(STEEL_POISSON_RATIO),
            contact.static_load_n,
        )
        .map_err(|e| match e {
            Error::Parameter(p) => Error::Parameter(key_of(p)),
            other => other,
        })
    }

    /// The wear law on the patch of `contact`.
    ///
    /// # Errors
    /// [`ParameterError`] naming the `wear.*` or `contact.*` key.
    pub fn law(&self, contact: &ContactParams) -> Result<WearLaw, Error> {
        self.validate()?;
        let e = contact.young_modulus_pa.unwrap_or(STEEL_YOUNG_MODULUS_PA);
        let nu = contact.poisson_ratio.unwrap_or(STEEL_POISSON_RATIO);
        let slip_law = match self.slip_law {
            SlipLawKind::FullSlip => SlipLaw::FullSlip,
            SlipLawKind::VermeulenJohnson => SlipLaw::VermeulenJohnson {
                c11: self.kalker_c11,
                shear_modulus_pa: e / (2.0 * (1.0 + nu)),
            },
        };
        let p = WearParams {
            wear_coefficient_m3_per_j: self.wear_coefficient_m3_per_j,
            friction_coefficient: self.friction_coefficient,
            creepage: self.creepage,
            slip_law,
        };
        Ok(WearLaw::new(p, self.patch(contact)?).map_err(key_of)?)
    }

    /// The traffic mix (empty when none is given).
    pub fn traffic_groups(&self) -> Vec<TrafficGroup> {
        self.traffic
            .iter()
            .map(|t| TrafficGroup {
                velocity_m_per_s: t.velocity_m_per_s,
                weight: t.weight,
            })
            .collect()
    }
}

/// The physics names of the wear law and its patch, and their keys.
const WEAR_KEYS: &[(&str, &str)] = &[
    (names::WEAR_COEFFICIENT, "wear.wear_coefficient_m3_per_j"),
    (names::FRICTION, "wear.friction_coefficient"),
    (names::CREEPAGE, "wear.creepage"),
    (names::C11, "wear.kalker_c11"),
    (names::SHEAR_MODULUS, "contact.young_modulus_pa"),
    (names::WHEEL_RADIUS, "contact.wheel_radius_m"),
    (names::RAIL_RADIUS, "contact.rail_crown_radius_m"),
    (names::YOUNG, "contact.young_modulus_pa"),
    (names::POISSON, "contact.poisson_ratio"),
    (names::STATIC_LOAD, "contact.static_load_n"),
];

fn key_of(p: ParameterError) -> ParameterError {
    match WEAR_KEYS.iter().find(|(n, _)| p.parameter() == *n) {
        Some((_, key)) => p.with_parameter(key),
        None => p,
    }
}

#[cfg(test)]
mod tests {
    use crate::config::Config;

    #[test]
    fn defaults_build_a_law_and_round_trip() {
        let cfg = Config::default();
        let law = cfg.wear.law(&cfg.contact).unwrap();
        assert!(law.static_depth() > 0.0);
        let text = crate::config::default_toml();
        let back = Config::from_toml_str(&text, "defaults").unwrap();
        assert_eq!(back.wear, cfg.wear);
    }

    #[test]
    fn keys_are_validated_with_their_names() {
        let e = Config::from_toml_str("[wear]\ncreepage = -0.1\n", "t").unwrap_err();
        assert!(e.to_string().contains("wear.creepage"), "{e}");
        let e = Config::from_toml_str("[wear]\nfriction_coefficient = 3.0\n", "t").unwrap_err();
        assert!(e.to_string().contains("wear.friction_coefficient"), "{e}");
        let e = Config::from_toml_str("[wear]\nslip_law = \"full_slip\"\nkalker_c11 = 4.0\n", "t")
            .unwrap_err();
        assert!(e.to_string().contains("kalker_c11"), "{e}");
        let cfg = Config::from_toml_str(
            "[wear]\ncreepage = 0.0\n[[wear.traffic]]\nvelocity_m_per_s = 30.0\nweight = 2.0\n",
            "t",
        )
        .unwrap();
        assert_eq!(cfg.wear.law(&cfg.contact).unwrap().depth_slope(), 0.0);
        assert_eq!(cfg.wear.traffic_groups().len(), 1);
    }
}
