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
    /// Elevator, positive trailing edge down (rad, or rad of flap per rad as a gain).
    pub elevator: f64,
    /// Rudder, positive trailing edge left.
    pub rudder: f64,
    /// Aileron (differential flap).
    pub aileron: f64,
}

/// The deflection-only part of a flap's forces, Eqs. (24) and (26): it changes only when the
/// commands do, so integrators keep it between evaluations at the same inputs.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FlapCoefficients {
    /// The flap's deflection after mixing and its limit (rad).
    pub delta_rad: f64,
    /// Delta C_L (Eq. 24).
    pub lift: f64,
    /// Delta C_D (Eq. 26).
    pub drag: f64,
}

/// A fin's plain flap (Eqs. 24-27): its mixing, limits and the geometry of its force.
#[derive(Debug, Clone)]
pub struct Flap {
    /// Rad of flap per rad of each command.
    pub gains: SurfaceCommands,
    /// Whether `gains` were derived from the fin layout (the file gave none).
    pub gains_derived: bool,
    /// Deflection limit (rad), either way.
    pub max_deflection_rad: f64,
    /// C_L_alpha tau k_3D (per rad), and its parts for reporting.
    pub cl_delta: f64,
    /// Flap effectiveness tau (Eq. 25).
    pub tau: f64,
    /// Three-dimensional correction k_3D of the flap's lift (Eq. 24).
    pub k3d: f64,
    /// The eta_d curve of Fig. 10 at this flap's chord ratio.
    pub eta_d: EtaDCurve,
    /// 1.7 (c_f/c)^1.38 S_f/S_FA.
    pub cd_factor: f64,
    /// The fin's area S_FA (m^2), the reference of the flap's coefficients.
    pub area_m2: f64,
    /// The fin's unit normal, body axes: the direction of the flap's lift.
    pub normal: Vector3<f64>,
    /// Where the flap's lift acts (body frame).
    pub center_of_pressure_m: Vector3<f64>,
    /// Wrenches of the force area * n and area * e_x at the centre of pressure.
    lift_unit: Wrench,
    drag_unit: Wrench,
}

impl Flap {
    /// A flap from its gains, limit, lift slope and factors, area, normal and centre of pressure.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        gains: SurfaceCommands,
        max_deflection_rad: f64,
        cl_delta: f64,
        tau: f64,
        k3d: f64,
        eta_d: EtaDCurve,
        cd_factor: f64,
        area_m2: f64,
        normal: Vector3<f64>,
        center_of_pressure_m: Vector3<f64>,
    ) -> Flap {
        Flap {
            gains,
            gains_derived: false,
            max_deflection_rad,
            cl_delta,
            tau,
            k3d,
            eta_d,
            cd_factor,
            area_m2,
            normal,
            center_of_pressure_m,
            lift_unit: Wrench::at(area_m2 * normal, &center_of_pressure_m),
            drag_unit: Wrench::at(Vector3::new(area_m2, 0.0, 0.0), &center_of_pressure_m),
        }
    }

    /// Deflection (rad) for the commands, clamped to the limit.
    #[inline]
    pub fn deflection(&self, c: &SurfaceCommands) -> f64 {
        let d = self.gains.elevator * c.elevator
            + self.gains.rudder * c.rudder
            + self.gains.aileron * c.aileron;
        d.clamp(-self.max_deflection_rad, self.max_deflection_rad)
    }

    /// Delta C_L and Delta C_D at a deflection (rad).
    #[inline]
    pub fn coefficients(&self, delta: f64) -> FlapCoefficients {
        let s = crate::fastmath::sin(delta);
        FlapCoefficients {
            delta_rad: delta,
            lift: self.cl_delta * self.eta_d.at(delta) * delta,
            drag: self.cd_factor * s * s,
        }
    }

    /// Lift q0 S Delta C_L along n and drag rho |V| u S Delta C_D / 2 against u, at the centre of
    /// pressure.
    #[inline]
    pub fn force(&self, rho: f64, f: &FinFlow, c: &FlapCoefficients) -> Wrench {
        let mut w = self.lift_unit * (f.q0 * c.lift);
        w += self.drag_unit * (-0.5 * rho * f.speed * f.u * c.drag);
        w
    }

    /// The whole term at a deflection (rad). Not on the derivative path, which keeps the
    /// coefficients between evaluations at the same inputs ([`FlapCoefficients`]): the one-call
    /// form for tests/terms.rs and examples/term_costs.rs.
    pub fn eval(&self, rho: f64, f: &FinFlow, delta: f64) -> Wrench {
        self.force(rho, f, &self.coefficients(delta))
    }
}
