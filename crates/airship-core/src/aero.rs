//! Static normal-force and pitching-moment coefficients of the bare hull and of the hull with fins
//! (the form of the paper's Fig. 13), from the same terms the equations of motion use.

use crate::terms::added_mass::{self, Blocks};
use crate::terms::{AirMotion, Wrench};
use crate::{Inputs, Model, State};
use nalgebra::Vector3;

/// Air-relative body velocity at airspeed V, angle of attack alpha and sideslip beta (rad):
/// (V cos a cos b, V sin b, V sin a cos b).
pub fn air_velocity(speed_m_s: f64, alpha_rad: f64, beta_rad: f64) -> Vector3<f64> {
    Vector3::new(
        speed_m_s * alpha_rad.cos() * beta_rad.cos(),
        speed_m_s * beta_rad.sin(),
        speed_m_s * alpha_rad.sin() * beta_rad.cos(),
    )
}

/// Air data of a state: airspeed (m/s), angle of attack atan2(w, u) and sideslip asin(v / V)
/// (rad) of the air-relative body velocity (the state's velocity less the wind). The inverse of
/// [`air_velocity`]; zero angles at zero airspeed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirData {
    /// Airspeed |v_air| (m/s), >= 0.
    pub airspeed_m_s: f64,
    /// Angle of attack atan2(w, u) (rad), positive with the air coming from below (w > 0);
    /// in (-pi, pi].
    pub alpha_rad: f64,
    /// Sideslip asin(v / V) (rad), positive with the air coming from starboard (v > 0);
    /// in [-pi/2, pi/2], zero at zero airspeed.
    pub beta_rad: f64,
}

/// [`AirData`] of state `s` in the model's steady wind: the CV's air-relative velocity in body
/// axes, v - R^T w_wind, resolved into airspeed, angle of attack and sideslip.
pub fn air_data(m: &Model, s: &State) -> AirData {
    let air = s.velocity_m_s - m.wind_body(s);
    let v = air.norm();
    AirData {
        airspeed_m_s: v,
        alpha_rad: air.z.atan2(air.x),
        beta_rad: if v > 0.0 {
            (air.y / v).clamp(-1.0, 1.0).asin()
        } else {
            0.0
        },
    }
}

/// Which aerodynamic terms a coefficient includes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Configuration {
    /// The hull alone: its own added mass M_AH in the Munk moment (Eq. 6) and its viscous
    /// crossflow (Eqs. 11-15). Independent of the fins by construction.
    BareHull,
    /// Hull and fins: the coupling with the model's M_A, crossflow, fin normal forces (Eqs. 16-20)
    /// and the fins' downwash on the hull (Eqs. 21-22). Flaps at zero.
    HullWithFins,
}

impl Model {
    /// The static aerodynamic wrench (no rotation, controls at zero) at airspeed V and angle of
    /// attack alpha (rad), sideslip zero, level attitude.
    pub fn static_aero_wrench(&self, speed_m_s: f64, alpha_rad: f64, c: Configuration) -> Wrench {
        let v_air = air_velocity(speed_m_s, alpha_rad, 0.0);
        match c {
            Configuration::BareHull => {
                let air = AirMotion {
                    v_air,
                    omega: Vector3::zeros(),
                };
                added_mass::coupling(&Blocks::of(&self.added_mass_hull), &air)
                    + self.crossflow.eval(self.rho, &air)
            }
            Configuration::HullWithFins => {
                let s = State {
                    velocity_m_s: v_air + self.wind_ned,
                    ..State::rest()
                };
                let t = self.terms(&s, &Inputs::default());
                t.added_mass_coupling + t.hull_viscous + t.fin_normal + t.fin_downwash_on_hull
            }
        }
    }

    /// (C_N, C_m): C_N positive for a force opposing +w ("up" at positive alpha), C_m nose-up
    /// positive about the CV, on the reference area volume^(2/3) and length volume^(1/3).
    /// Zero at zero speed, where they are undefined.
    pub fn static_coefficients(
        &self,
        speed_m_s: f64,
        alpha_rad: f64,
        c: Configuration,
    ) -> (f64, f64) {
        let q = 0.5 * self.rho * speed_m_s * speed_m_s;
        if q == 0.0 {
            return (0.0, 0.0);
        }
        let w = self.static_aero_wrench(speed_m_s, alpha_rad, c);
        let a = self.reference_area_m2();
        (
            -w.force.z / (q * a),
            w.moment.y / (q * a * self.reference_length_m()),
        )
    }
}
