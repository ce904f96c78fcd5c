//! Axial drag of hull and fins, Eq. (23).
//!
//! The paper writes -q0 C_D0 S cos^2(alpha) for forward flight. We take the incidence as the total
//! angle between centreline and velocity, so q0 cos^2 = rho u^2 / 2, and give the force the sign that
//! opposes u: F_x = -rho C_D0 S u |u| / 2. It is the paper's term in the vertical plane, the same in
//! the horizontal plane by symmetry, vanishes at u = 0 and opposes u when flying backwards.

use super::Wrench;
use nalgebra::Vector3;

/// Axial drag force along x for axial air-relative velocity u (m/s), with C_D0 S = `cd_area_m2`.
#[inline]
pub fn axial_drag(rho: f64, cd_area_m2: f64, u: f64) -> f64 {
    -0.5 * rho * cd_area_m2 * u * u.abs()
}

/// Hull axial drag, acting along the centreline (no moment about the CV).
#[inline]
pub fn hull(rho: f64, cd_area_m2: f64, u: f64) -> Wrench {
    Wrench {
        force: Vector3::new(axial_drag(rho, cd_area_m2, u), 0.0, 0.0),
        moment: Vector3::zeros(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn opposes_axial_velocity_both_ways_and_vanishes_at_rest() {
        assert!(axial_drag(1.2, 10.0, 5.0) < 0.0);
        assert!(axial_drag(1.2, 10.0, -5.0) > 0.0);
        assert_eq!(axial_drag(1.2, 10.0, 0.0), 0.0);
        // Closed form q C S at u = 10 m/s.
        assert!((axial_drag(1.2, 10.0, 10.0) + 0.5 * 1.2 * 100.0 * 10.0).abs() < 1e-12);
        // Antisymmetric in u.
        assert_eq!(axial_drag(1.2, 10.0, 3.0), -axial_drag(1.2, 10.0, -3.0));
    }
}
