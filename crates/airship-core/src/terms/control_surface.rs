//! Control-surface (plain flap) forces, Eqs. (24)-(27).
//!
//! Lift increment Delta C_L = C_L_alpha tau eta_d k_3D delta (Eq. 24) on the fin area, along the fin
//! normal n for a positive deflection, acting at the chordwise point where Eq. (27)'s quarter-chord
//! moment puts it: c/4 - (dCm/dCL) c aft of the leading edge, at mid-span. Drag increment
//! Delta C_D = 1.7 (c_f/c)^1.38 (S_f/S_FA) sin^2 delta (Eq. 26) opposing the axial flow.

use super::fin_normal::FinFlow;
use super::Wrench;
use crate::factors::EtaDCurve;
use nalgebra::Vector3;

/// Control commands that flaps mix (rad).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SurfaceCommands {
    pub elevator: f64,
    pub rudder: f64,
    pub aileron: f64,
}

#[derive(Debug, Clone)]
pub struct Flap {
    pub gains: SurfaceCommands,
    pub max_deflection_rad: f64,
    /// C_L_alpha tau k_3D (per rad), and its parts for reporting.
    pub cl_delta: f64,
    pub tau: f64,
    pub k3d: f64,
    pub eta_d: EtaDCurve,
    /// 1.7 (c_f/c)^1.38 S_f/S_FA.
    pub cd_factor: f64,
    pub area_m2: f64,
    pub normal: Vector3<f64>,
    /// Where the flap's lift acts (body frame).
    pub center_of_pressure_m: Vector3<f64>,
}

impl Flap {
    /// Deflection (rad) for the commands, clamped to the limit.
    #[inline]
    pub fn deflection(&self, c: &SurfaceCommands) -> f64 {
        let d = self.gains.elevator * c.elevator
            + self.gains.rudder * c.rudder
            + self.gains.aileron * c.aileron;
        d.clamp(-self.max_deflection_rad, self.max_deflection_rad)
    }

    #[inline]
    pub fn eval(&self, rho: f64, f: &FinFlow, delta: f64) -> Wrench {
        let dcl = self.cl_delta * self.eta_d.at(delta) * delta;
        let s = delta.sin();
        let dcd = self.cd_factor * s * s;
        let speed = (f.u * f.u + f.v_n * f.v_n).sqrt();
        let drag_x = -0.5 * rho * speed * f.u * self.area_m2 * dcd;
        let force = (f.q0 * self.area_m2 * dcl) * self.normal + Vector3::new(drag_x, 0.0, 0.0);
        Wrench::at(force, &self.center_of_pressure_m)
    }
}
