//! Viscous crossflow on the hull, Eqs. (11)-(15) (Hopkins' method).
//!
//! Aft of eps0 = 0.378 L + 0.527 eps1 the potential-flow normal force (already inside the Munk terms
//! of Eq. 6) is removed and a viscous crossflow force put in its place. q0 and gamma come from the
//! local velocity (u_V, v_V, w_V) at eps0.
//!
//! The products the equations need are written without gamma or the direction cosines
//! v_V/sqrt(v_V^2 + w_V^2), which are undefined at zero crossflow:
//! q0 sin 2 gamma = rho u_V c and q0 sin^2 gamma = rho c^2 / 2, with c = sqrt(v_V^2 + w_V^2), so
//! F_yV = -F_NV v_V / c = -(-rho u_V (k2 - k1) B + rho c eta C_DC A / 2) v_V, and likewise for the
//! rest. Every result is finite and continuous, at hover and at zero crossflow included.

use super::{AirMotion, Wrench};
use crate::factors::LambFactors;
use crate::hull::Hull;
use crate::quad;
use nalgebra::Vector3;

/// Geometry-only parts of Eqs. (11) and (14).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrossflowGeometry {
    /// eps0 (m from the nose) and its body x.
    pub eps0_m: f64,
    pub x0_m: f64,
    /// int_{eps0}^{L} dS/deps deps (m^2) and the same times x (m^3).
    pub int_ds: f64,
    pub int_ds_x: f64,
    /// int_{eps0}^{L} 2R deps (m^2) and the same times x (m^3).
    pub int_2r: f64,
    pub int_2r_x: f64,
    /// k2 - k1 (Lamb), eta and C_DC.
    pub k2_minus_k1: f64,
    pub eta: f64,
    pub cdc: f64,
}

impl CrossflowGeometry {
    pub fn new(hull: &Hull, lamb: &LambFactors, eta: f64, cdc: f64) -> Self {
        let l = hull.length_m;
        let eps0 = (0.378 * l + 0.527 * hull.eps1_m).min(l);
        let n = 400;
        CrossflowGeometry {
            eps0_m: eps0,
            x0_m: hull.x_of(eps0),
            int_ds: hull.area(l) - hull.area(eps0),
            int_ds_x: quad::integrate(eps0, l, n, |e| hull.area_slope(e) * hull.x_of(e)),
            int_2r: quad::integrate(eps0, l, n, |e| 2.0 * hull.radius(e)),
            int_2r_x: quad::integrate(eps0, l, n, |e| 2.0 * hull.radius(e) * hull.x_of(e)),
            k2_minus_k1: lamb.k2 - lamb.k1,
            eta,
            cdc,
        }
    }

    /// The full term (both parts of Eq. 11 and Eq. 14).
    #[inline]
    pub fn eval(&self, rho: f64, air: &AirMotion) -> Wrench {
        let (a, b) = self.parts(rho, air);
        a + b
    }

    /// (potential-flow removal, viscous crossflow) parts, separately.
    #[inline]
    pub fn parts(&self, rho: f64, air: &AirMotion) -> (Wrench, Wrench) {
        let vl = air.at(&Vector3::new(self.x0_m, 0.0, 0.0));
        let (u, v, w) = (vl.x, vl.y, vl.z);
        let c = (v * v + w * w).sqrt();
        // First term of Eq. (11)/(14) over c, and second term over c.
        let pot_f = -rho * u * self.k2_minus_k1 * self.int_ds;
        let pot_m = -rho * u * self.k2_minus_k1 * self.int_ds_x;
        let visc = 0.5 * rho * c * self.eta * self.cdc;
        let potential = Wrench {
            force: Vector3::new(0.0, -pot_f * v, -pot_f * w),
            moment: Vector3::new(0.0, pot_m * w, -pot_m * v),
        };
        let viscous = Wrench {
            force: Vector3::new(0.0, -visc * self.int_2r * v, -visc * self.int_2r * w),
            moment: Vector3::new(0.0, visc * self.int_2r_x * w, -visc * self.int_2r_x * v),
        };
        (potential, viscous)
    }
}
