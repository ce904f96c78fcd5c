//! Rigid-body inertial terms tau_I of Eq. (3), corrected as in docs/model.md:
//! force  -m w x v - m w x (w x r_g),  moment  -m r_g x (w x v) - w x (J w).
//! `v` is the inertial velocity of the CV (not relative to the air), J about the CV.

use super::Wrench;
use nalgebra::{Matrix3, Vector3};

/// Rigid-body inertial (d'Alembert) wrench of Eq. (3) about the CV, body axes, from the mass (kg),
/// the CG position r_g (m from the CV), the inertia tensor J about the CV (kg m^2,
/// positive-integral products), the inertial CV velocity v (m/s) and the body rates w (rad/s).
#[inline]
pub fn inertial(
    mass_kg: f64,
    cg: &Vector3<f64>,
    inertia_cv: &Matrix3<f64>,
    v: &Vector3<f64>,
    w: &Vector3<f64>,
) -> Wrench {
    let wxv = w.cross(v);
    Wrench {
        force: -mass_kg * wxv - mass_kg * w.cross(&w.cross(cg)),
        moment: -mass_kg * cg.cross(&wxv) - w.cross(&(inertia_cv * w)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centripetal_force_of_offset_cg() {
        // Spinning about z at rate r with the CG at x = a: the CG needs the centripetal force
        // m r^2 a towards the axis, so the inertial (d'Alembert) force is +m r^2 a along +x.
        let t = inertial(
            10.0,
            &Vector3::new(2.0, 0.0, 0.0),
            &Matrix3::identity(),
            &Vector3::zeros(),
            &Vector3::new(0.0, 0.0, 3.0),
        );
        assert!((t.force.x - 10.0 * 9.0 * 2.0).abs() < 1e-12);
    }

    #[test]
    fn gyroscopic_moment_vanishes_about_a_principal_axis() {
        let j = Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0));
        let t = inertial(
            1.0,
            &Vector3::zeros(),
            &j,
            &Vector3::zeros(),
            &Vector3::new(0.0, 0.7, 0.0),
        );
        assert!(t.moment.norm() < 1e-15);
        // Off-axis: -w x (J w), closed form for w = (1, 1, 0): J w = (1, 2, 0), w x Jw = (0, 0, 1).
        let t = inertial(
            1.0,
            &Vector3::zeros(),
            &j,
            &Vector3::zeros(),
            &Vector3::new(1.0, 1.0, 0.0),
        );
        assert!((t.moment - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-15);
    }
}
