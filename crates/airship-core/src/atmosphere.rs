//! The International Standard Atmosphere (ISO 2533:1975, identical to the U.S. Standard
//! Atmosphere 1976 below 32 km geopotential), with an optional temperature offset for hot and cold
//! days, and the fixed-density air of the vehicle file's `air_density_kg_m3`.
//!
//! Layers (geopotential altitude H, base temperature, lapse rate), from the standard's Table 4:
//! 0 m 288.15 K −6.5 K/km; 11 km 216.65 K 0; 20 km 216.65 K +1.0 K/km; 32 km 228.65 K +2.8 K/km;
//! 47 km 270.65 K 0 up to 51 km, the top of what this module evaluates. Altitude in is geometric
//! (the state's −down); it is converted to geopotential with the standard's Earth radius
//! r0 = 6 356 766 m, H = r0·h/(r0 + h).
//!
//! A temperature offset ΔT shifts the temperature at every altitude and keeps the pressure of the
//! standard day at that altitude (the usual "ISA + ΔT" convention, as in JSBSim's and most
//! performance tools' hot/cold days): ρ = p_ISA(H) / (R (T_ISA(H) + ΔT)).

/// Specific gas constant of dry air, R* / M0 (J/(kg K)) = 8.31432 / 0.0289644 (ISO 2533).
pub const R_AIR_J_KG_K: f64 = 287.052_87;
/// Standard gravity g0 (m/s^2), which defines geopotential altitude.
pub const G0_M_S2: f64 = 9.806_65;
/// Ratio of specific heats of air (ISO 2533).
pub const GAMMA_AIR: f64 = 1.4;
/// Sea-level standard pressure (Pa).
pub const P0_PA: f64 = 101_325.0;
/// Sea-level standard temperature (K).
pub const T0_K: f64 = 288.15;
/// Earth radius used by the standard to convert geometric to geopotential altitude (m).
pub const EARTH_RADIUS_M: f64 = 6_356_766.0;
/// Highest geometric altitude evaluated (m): the top of the 47–51 km isothermal layer.
pub const MAX_ALTITUDE_M: f64 = 51_000.0;
/// Lowest geometric altitude evaluated (m): the standard's tables start at −5 km (ISO 2533), and
/// the troposphere's formula holds there.
pub const MIN_ALTITUDE_M: f64 = -5_000.0;

/// (base geopotential altitude m, base temperature K, lapse rate K/m) of each layer.
const LAYERS: [(f64, f64, f64); 5] = [
    (0.0, 288.15, -0.0065),
    (11_000.0, 216.65, 0.0),
    (20_000.0, 216.65, 0.001),
    (32_000.0, 228.65, 0.0028),
    (47_000.0, 270.65, 0.0),
];

/// The state of the air at one altitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirState {
    /// Temperature (K).
    pub temperature_k: f64,
    /// Static pressure (Pa).
    pub pressure_pa: f64,
    /// Density (kg/m^3).
    pub density_kg_m3: f64,
    /// Speed of sound (m/s).
    pub speed_of_sound_m_s: f64,
}

/// Where the density comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Atmosphere {
    /// One density at every altitude: the vehicle file's `air_density_kg_m3`. Temperature and
    /// pressure are those of the standard sea level scaled to that density at 288.15 K.
    Fixed {
        /// Density (kg/m^3).
        density_kg_m3: f64,
    },
    /// The standard atmosphere, shifted by a temperature offset (K) at every altitude.
    Isa {
        /// Temperature offset from the standard day (K); positive is a hot day.
        temperature_offset_k: f64,
    },
}

/// Temperature and pressure of the standard day at a geometric altitude (m), or `None` outside
/// [`MIN_ALTITUDE_M`, `MAX_ALTITUDE_M`] or for a non-finite altitude.
pub fn isa_standard(altitude_m: f64) -> Option<(f64, f64)> {
    if !altitude_m.is_finite() || !(MIN_ALTITUDE_M..=MAX_ALTITUDE_M).contains(&altitude_m) {
        return None;
    }
    let h = EARTH_RADIUS_M * altitude_m / (EARTH_RADIUS_M + altitude_m);
    let k = G0_M_S2 / R_AIR_J_KG_K;
    let mut p_base = P0_PA;
    for (i, &(h_base, t_base, lapse)) in LAYERS.iter().enumerate() {
        let h_top = LAYERS.get(i + 1).map_or(f64::INFINITY, |l| l.0);
        let dh = h.min(h_top) - h_base;
        // Below the first layer's base the troposphere's formula continues (dh < 0).
        let (t, p) = if lapse == 0.0 {
            (t_base, p_base * (-k * dh / t_base).exp())
        } else {
            let t = t_base + lapse * dh;
            (t, p_base * (t / t_base).powf(-k / lapse))
        };
        if h <= h_top {
            return Some((t, p));
        }
        p_base = p;
    }
    None
}

impl Atmosphere {
    /// The air at a geometric altitude (m), or `None` where it is not defined (outside the
    /// standard's range for ISA, a temperature offset that makes the temperature non-positive).
    pub fn at(&self, altitude_m: f64) -> Option<AirState> {
        let (t, p) = match *self {
            Atmosphere::Fixed { density_kg_m3 } => {
                return Some(AirState {
                    temperature_k: T0_K,
                    pressure_pa: density_kg_m3 * R_AIR_J_KG_K * T0_K,
                    density_kg_m3,
                    speed_of_sound_m_s: (GAMMA_AIR * R_AIR_J_KG_K * T0_K).sqrt(),
                })
            }
            Atmosphere::Isa {
                temperature_offset_k,
            } => {
                let (t, p) = isa_standard(altitude_m)?;
                (t + temperature_offset_k, p)
            }
        };
        if t.is_nan() || t <= 0.0 {
            return None;
        }
        Some(AirState {
            temperature_k: t,
            pressure_pa: p,
            density_kg_m3: p / (R_AIR_J_KG_K * t),
            speed_of_sound_m_s: (GAMMA_AIR * R_AIR_J_KG_K * t).sqrt(),
        })
    }

    /// Density at a geometric altitude (m). Outside the evaluated range the nearest end's value
    /// is returned, so that a simulation straying out of range never produces NaN; callers that
    /// must refuse such altitudes check [`Atmosphere::at`] first.
    pub fn density_kg_m3(&self, altitude_m: f64) -> f64 {
        self.at_clamped(altitude_m).density_kg_m3
    }

    /// The air at a geometric altitude (m), the nearest end's outside the evaluated range (a NaN
    /// altitude takes sea level). A temperature offset that leaves no positive temperature gives
    /// zero density and pressure at the offset temperature clamped to 1 K (validation refuses
    /// such offsets; this only keeps the result finite).
    pub fn at_clamped(&self, altitude_m: f64) -> AirState {
        let clamped = if altitude_m.is_nan() {
            0.0
        } else {
            altitude_m.clamp(MIN_ALTITUDE_M, MAX_ALTITUDE_M)
        };
        self.at(clamped).unwrap_or(AirState {
            temperature_k: 1.0,
            pressure_pa: 0.0,
            density_kg_m3: 0.0,
            speed_of_sound_m_s: 0.0,
        })
    }

    /// Whether the density is the same at every altitude.
    pub fn is_fixed(&self) -> bool {
        matches!(self, Atmosphere::Fixed { .. })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sea level and layer bases from ISO 2533 Table 4 / US 1976 Table I (5 significant figures).
    #[test]
    fn layer_bases_match_the_tables() {
        let isa = Atmosphere::Isa {
            temperature_offset_k: 0.0,
        };
        let s = isa.at(0.0).unwrap();
        assert!((s.density_kg_m3 - 1.2250).abs() < 5e-5);
        assert!((s.speed_of_sound_m_s - 340.29).abs() < 0.01);
        // Geometric 11 019 m is geopotential 11 000 m: 22 632 Pa, 216.65 K.
        let s = isa.at(11_019.1).unwrap();
        assert!((s.pressure_pa - 22_632.0).abs() < 2.0, "{}", s.pressure_pa);
        assert!((s.temperature_k - 216.65).abs() < 1e-3);
        // Geometric 20 063 m is geopotential 20 000 m: 5 474.9 Pa.
        let s = isa.at(20_063.1).unwrap();
        assert!((s.pressure_pa - 5_474.9).abs() < 1.0, "{}", s.pressure_pa);
        assert!(isa.at(MAX_ALTITUDE_M + 1.0).is_none());
    }
}
