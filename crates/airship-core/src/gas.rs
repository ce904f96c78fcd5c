//! The lifting gas and the ballonets (`[gas]`): how much of the envelope the gas fills at an
//! altitude, how much air the ballonets hold, and the pressure height (docs/model.md, "Lifting gas
//! and ballonets").
//!
//! The gas is ideal and at the ambient pressure (the envelope's superpressure, a few hundred Pa,
//! is below 1 % of it and left out), at the air temperature plus a superheat. Its volume at
//! pressure p and gas temperature T_g is V_g = m_g R_g T_g / p. The envelope of volume V_env holds
//! the gas and the ballonets' air: the ballonets take up V_env − V_g, at the ambient density
//! (their air at the air's temperature and pressure). Climbing, the gas expands and the ballonets
//! blow their air out, until at the pressure height V_g = V_env and they are empty. Above it
//! the gas that no longer fits is vented (a relief valve). Below the altitude where the ballonets
//! are full (V_g = V_env − V_ballonets), the envelope cannot be kept taut: a state refused by the
//! static reports and flagged in a simulation.

use crate::atmosphere::{Atmosphere, MAX_ALTITUDE_M, MIN_ALTITUDE_M};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Universal gas constant R* (J/(mol K)), the value ISO 2533 uses, so that air's specific gas
/// constant is the atmosphere module's R_AIR = R* / M_air.
pub const R_UNIVERSAL_J_MOL_K: f64 = 8.314_32;
/// Molar mass of air (kg/mol), ISO 2533: 28.964420 kg/kmol (with R* this is R_AIR = 287.05287).
pub const M_AIR_KG_MOL: f64 = 0.028_964_42;
/// Molar mass of helium (kg/mol): standard atomic weight 4.002602 (IUPAC).
pub const M_HELIUM_KG_MOL: f64 = 0.004_002_602;
/// Molar mass of hydrogen H2 (kg/mol): 2 x 1.00794 (IUPAC 2007 standard atomic weight).
pub const M_HYDROGEN_KG_MOL: f64 = 0.002_015_88;

/// The lifting gas by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LiftingGas {
    /// Helium, 4.002602 g/mol.
    Helium,
    /// Hydrogen (H2), 2.01588 g/mol.
    Hydrogen,
}

/// One ballonet: an air bag inside the envelope.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BallonetSpec {
    /// Its name.
    #[serde(default)]
    pub name: String,
    /// Its volume when full (m^3).
    pub volume_m3: f64,
    /// Its centre, in the file's datum (default: the CV).
    #[serde(default)]
    pub position_m: [f64; 3],
}

/// `[gas]`: the lifting gas and the ballonets. With it, `[mass]` / `[[masses]]` are the vehicle
/// without its gas and ballonet air; both are added at the altitude the model is built for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GasSpec {
    /// The gas by name; or give `molar_mass_kg_mol`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gas: Option<LiftingGas>,
    /// The gas's molar mass (kg/mol) instead of a name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub molar_mass_kg_mol: Option<f64>,
    /// Mole (volume) fraction of the lifting gas in the cells, the rest air (default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub purity: Option<f64>,
    /// Mass of the cells' contents, gas and impurity (kg); or give `ballonet_fill`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_kg: Option<f64>,
    /// The ballonets' fill (fraction of their volume holding air, 0..1) at `fill_altitude_m`,
    /// from which the gas mass follows; instead of `mass_kg`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ballonet_fill: Option<f64>,
    /// The altitude of `ballonet_fill` (m, default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fill_altitude_m: Option<f64>,
    /// Gas temperature minus air temperature (K, default 0).
    #[serde(default)]
    pub superheat_k: f64,
    /// Volume inside the envelope, gas plus ballonets (m^3); default the hull's volume.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub envelope_volume_m3: Option<f64>,
    /// The ballonets (any number, also none).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub ballonets: Vec<BallonetSpec>,
}

/// Where the gas is, at one altitude.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum GasRegime {
    /// Between the ballonets-full altitude and the pressure height: gas and ballonet air fill
    /// the envelope.
    Ballonets,
    /// At or above the pressure height: the envelope is full of gas, what does not fit vented.
    Venting,
    /// Below the ballonets-full altitude: the ballonets are full and the gas does not fill the
    /// rest; the envelope goes slack.
    BallonetsFull,
}

/// The gas and ballonets at one altitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GasState {
    /// Which regime.
    pub regime: GasRegime,
    /// Gas temperature (K).
    pub gas_temperature_k: f64,
    /// Gas in the envelope (kg): the loaded mass, less what is vented above the pressure height.
    pub gas_mass_kg: f64,
    /// Gas vented above the pressure height (kg).
    pub vented_kg: f64,
    /// Volume of the gas (m^3).
    pub gas_volume_m3: f64,
    /// Air in the ballonets (m^3).
    pub ballonet_air_m3: f64,
    /// Air in the ballonets (kg), at the ambient density.
    pub ballonet_air_kg: f64,
    /// Fraction of the ballonets' volume holding air (0 when there are none).
    pub ballonet_fill: f64,
}

/// The resolved gas and ballonets (body frame).
#[derive(Debug, Clone, PartialEq)]
pub struct Gas {
    /// Specific gas constant of the cells' mixture (J/(kg K)).
    pub r_gas_j_kg_k: f64,
    /// Mass of the cells' contents as loaded (kg).
    pub mass_kg: f64,
    /// Gas minus air temperature (K).
    pub superheat_k: f64,
    /// Envelope volume (m^3).
    pub envelope_volume_m3: f64,
    /// The ballonets' volume, all together (m^3).
    pub ballonet_volume_m3: f64,
    /// The ballonets' volume centroid (body frame, m): where their air is (each is filled to
    /// the same fraction). The gas is taken at the CV.
    pub ballonet_centroid_m: Vector3<f64>,
}

impl Gas {
    /// Specific gas constant of a mixture of a gas of molar mass `molar_kg_mol` (mole fraction
    /// `purity`) with air.
    pub fn mixture_r(molar_kg_mol: f64, purity: f64) -> f64 {
        R_UNIVERSAL_J_MOL_K / (purity * molar_kg_mol + (1.0 - purity) * M_AIR_KG_MOL)
    }

    /// The gas and ballonets in air of a temperature (K), pressure (Pa) and density (kg/m^3).
    #[inline]
    pub fn state(&self, temperature_k: f64, pressure_pa: f64, density_kg_m3: f64) -> GasState {
        let t_g = temperature_k + self.superheat_k;
        let rt_over_p = self.r_gas_j_kg_k * t_g / pressure_pa;
        let free = self.mass_kg * rt_over_p;
        let empty_at = self.envelope_volume_m3 - self.ballonet_volume_m3;
        let (regime, gas_mass, gas_volume) = if free >= self.envelope_volume_m3 {
            (
                GasRegime::Venting,
                self.envelope_volume_m3 / rt_over_p,
                self.envelope_volume_m3,
            )
        } else if free < empty_at {
            (GasRegime::BallonetsFull, self.mass_kg, free)
        } else {
            (GasRegime::Ballonets, self.mass_kg, free)
        };
        // Slack envelope: the ballonets hold no more than their volume.
        let air_m3 = (self.envelope_volume_m3 - gas_volume).min(self.ballonet_volume_m3);
        GasState {
            regime,
            gas_temperature_k: t_g,
            gas_mass_kg: gas_mass,
            vented_kg: self.mass_kg - gas_mass,
            gas_volume_m3: gas_volume,
            ballonet_air_m3: air_m3,
            ballonet_air_kg: density_kg_m3 * air_m3,
            ballonet_fill: if self.ballonet_volume_m3 > 0.0 {
                air_m3 / self.ballonet_volume_m3
            } else {
                0.0
            },
        }
    }

    /// The altitude (m) where the free gas volume reaches `volume_m3`, or `None` if it does not
    /// within the atmosphere's range (the free volume grows with altitude).
    fn altitude_of_volume(&self, atm: &Atmosphere, volume_m3: f64) -> Option<f64> {
        let excess = |h: f64| {
            let a = atm.at(h)?;
            Some(
                self.mass_kg * self.r_gas_j_kg_k * (a.temperature_k + self.superheat_k)
                    / a.pressure_pa
                    - volume_m3,
            )
        };
        let (mut lo, mut hi) = (MIN_ALTITUDE_M, MAX_ALTITUDE_M);
        if excess(lo)? >= 0.0 || excess(hi)? < 0.0 {
            return None;
        }
        // Bisection to well below a millimetre (56 km / 2^40).
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            if excess(mid)? < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(0.5 * (lo + hi))
    }

    /// The pressure height (m): the altitude where the gas fills the envelope and the ballonets
    /// are empty. `None` when the gas would fill it only outside −5..51 km.
    pub fn pressure_height_m(&self, atm: &Atmosphere) -> Option<f64> {
        self.altitude_of_volume(atm, self.envelope_volume_m3)
    }

    /// The altitude (m) below which the ballonets are full and the envelope goes slack; `None`
    /// when that is outside −5..51 km.
    pub fn ballonets_full_altitude_m(&self, atm: &Atmosphere) -> Option<f64> {
        self.altitude_of_volume(atm, self.envelope_volume_m3 - self.ballonet_volume_m3)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::atmosphere::R_AIR_J_KG_K;

    #[test]
    fn helium_and_hydrogen_gas_constants() {
        // R = R*/M: helium 8.31432 / 0.004002602 = 2077.23 J/(kg K); hydrogen 8.31432 / 0.00201588
        // = 4124.41 J/(kg K) (hand calculation; tables list 2077.1 and 4124.2 with R* = 8.314462).
        assert!((Gas::mixture_r(M_HELIUM_KG_MOL, 1.0) - 2077.23).abs() < 0.01);
        assert!((Gas::mixture_r(M_HYDROGEN_KG_MOL, 1.0) - 4124.41).abs() < 0.01);
        // Purity 0 is air: R*/M0 = 287.052874, of which R_AIR_J_KG_K keeps 8 figures.
        assert!((Gas::mixture_r(M_HELIUM_KG_MOL, 0.0) - R_AIR_J_KG_K).abs() < 1e-5);
    }
}
