//! Fin normal force with hull interference, 3-D correction and stall, Eqs. (16)-(20), and the fins'
//! share of the axial drag of Eq. (23).
//!
//! alpha_F = atan(v_n / u_F) (Eq. 18) from the air-relative velocity at the fin's mid-span quarter
//! chord, with v_n the component along the fin normal n. We use atan2(v_n, |u_F|) so the fin also
//! opposes its normal motion in reverse flow and at hover, and clamp |alpha_F| to the stall angle as
//! the paper does. The force is F_NF n with F_NF = -q0 (C_La/C_la) alpha_F int_0: the minus sign makes
//! the fin push against its own normal velocity through the air (docs/model.md, NOTES.md).
//! q0 = rho (u_F^2 + v_n^2) / 2 (the spanwise component v_t does not load a section).

use super::{AirMotion, Wrench};
use crate::fastmath;
use crate::fin::FinGeometry;
use nalgebra::Vector3;

/// The flow a fin sees, computed once per evaluation and shared by every fin-related term.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FinFlow {
    /// Axial and normal air-relative velocity at the reference point (m/s).
    pub u: f64,
    pub v_n: f64,
    /// Dynamic pressure rho (u^2 + v_n^2) / 2 (Pa).
    pub q0: f64,
    /// Geometric angle of attack after the stall clamp (rad).
    pub alpha: f64,
}

#[derive(Debug, Clone)]
pub struct FinAero {
    pub geom: FinGeometry,
    /// C_L_alpha / C_l_alpha of Eq. (17).
    pub lift_slope_ratio: f64,
    pub stall_rad: f64,
    /// tan(stall_rad): beyond |v_n| > tan(stall) |u_F| the incidence is clamped without an atan.
    pub tan_stall: f64,
    /// C_DF0 times this fin's share of S_F (m^2).
    pub axial_cd_area_m2: f64,
    /// r x n, so that v_n = n . v + (r x n) . omega without forming the point velocity.
    normal_arm: Vector3<f64>,
    /// The Eq. (19)-(20) wrench per unit of the scale c = -q0 (C_La/C_la) alpha_F.
    pub normal_unit: Wrench,
    /// The wrench of a unit axial force at the reference point.
    axial_unit: Wrench,
}

impl FinAero {
    pub fn new(
        geom: FinGeometry,
        lift_slope_ratio: f64,
        stall_rad: f64,
        axial_cd_area_m2: f64,
    ) -> FinAero {
        let r = geom.reference_point_m;
        FinAero {
            lift_slope_ratio,
            stall_rad,
            tan_stall: stall_rad.tan(),
            axial_cd_area_m2,
            normal_arm: r.cross(&geom.normal),
            normal_unit: Wrench {
                force: geom.int_0 * geom.normal,
                moment: geom.int_x * geom.span_dir - geom.int_s * Vector3::x(),
            },
            axial_unit: Wrench::at(Vector3::x(), &r),
            geom,
        }
    }

    #[inline]
    pub fn flow(&self, rho: f64, air: &AirMotion) -> FinFlow {
        let (r, v, w) = (&self.geom.reference_point_m, &air.v_air, &air.omega);
        // x of v + w x r, and (v + w x r) . n.
        let u = v.x + (w.y * r.z - w.z * r.y);
        let v_n = self.geom.normal.dot(v) + self.normal_arm.dot(w);
        let speed2 = u * u + v_n * v_n;
        let ua = u.abs();
        // atan2(v_n, |u|) clamped to the stall angle.
        let alpha = if v_n == 0.0 {
            0.0
        } else if v_n.abs() >= ua * self.tan_stall {
            self.stall_rad.copysign(v_n)
        } else if self.tan_stall <= fastmath::ATAN_SMALL_MAX {
            // |v_n / u| < tan(stall) <= 0.66: no range reduction needed.
            fastmath::atan_small(v_n / ua)
        } else {
            fastmath::atan(v_n / ua)
        };
        FinFlow {
            u,
            v_n,
            q0: 0.5 * rho * speed2,
            alpha,
        }
    }

    /// The scale c = -q0 (C_La/C_la) alpha_F shared by the normal force and the induced hull force.
    #[inline]
    pub fn lift_scale(&self, f: &FinFlow) -> f64 {
        -f.q0 * self.lift_slope_ratio * f.alpha
    }

    /// Eqs. (19)-(20): the normal force c int_0 n and its moments c (int_x e_s - int_s e_x).
    #[inline]
    pub fn normal_force(&self, f: &FinFlow) -> Wrench {
        self.normal_unit * self.lift_scale(f)
    }

    /// This fin's part of Eq. (23), -rho C_DF0 S u_F |u_F| / 2, at its reference point.
    #[inline]
    pub fn axial_drag(&self, rho: f64, f: &FinFlow) -> Wrench {
        self.axial_unit * super::axial_drag::axial_drag(rho, self.axial_cd_area_m2, f.u)
    }
}
