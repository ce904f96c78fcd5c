//! Gravity (Eq. 3, tau_G) and aerostatic buoyancy (Eq. 4, tau_AS).
//!
//! `down` is the unit vector of the NED down axis in body axes, R^T e_z; for Euler angles it is
//! [-sin th, cos th sin ph, cos th cos ph], the bracket of both equations.

use super::Wrench;
use nalgebra::Vector3;

/// Weight m g acting at the CG r_g (Eq. 3): F_G = m g down, moment r_g x F_G.
#[inline]
pub fn gravity(mass_kg: f64, g: f64, cg: &Vector3<f64>, down: &Vector3<f64>) -> Wrench {
    Wrench::at(mass_kg * g * down, cg)
}

/// Buoyancy of the displaced air at the CV (Eq. 4): F_AS = -rho g V_B down, moment r_v x F_AS with
/// r_v = 0 because the body frame sits at the CV.
#[inline]
pub fn buoyancy(rho: f64, g: f64, volume_m3: f64, down: &Vector3<f64>) -> Wrench {
    Wrench {
        force: -rho * g * volume_m3 * down,
        moment: Vector3::zeros(),
    }
}

/// The pressure gradient of air accelerating at a (body axes, m/s^2) on the displaced volume:
/// rho V a at the CV. In accelerating air the pressure field is that of hydrostatics in g - a,
/// so the buoyancy of Eq. (4) becomes rho V (a - g); this is the part in a (docs/model.md,
/// "Environment").
#[inline]
pub fn accelerating_air_buoyancy(
    rho: f64,
    volume_m3: f64,
    air_accel_body: &Vector3<f64>,
) -> Vector3<f64> {
    rho * volume_m3 * air_accel_body
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    fn down_of(roll: f64, pitch: f64, yaw: f64) -> Vector3<f64> {
        let q = UnitQuaternion::from_euler_angles(roll, pitch, yaw);
        q.inverse_transform_vector(&Vector3::z())
    }

    #[test]
    fn buoyancy_is_rho_g_v_upwards_at_any_attitude() {
        // Closed form: |F| = rho g V, directed against gravity, whatever the attitude.
        for &(r, p, y) in &[
            (0.0, 0.0, 0.0),
            (0.3, -0.7, 2.0),
            (3.0, 1.2, -1.0),
            (-1.5, 0.1, 0.4),
        ] {
            let d = down_of(r, p, y);
            let b = buoyancy(1.225, 9.81, 5000.0, &d);
            assert!((b.force.norm() - 1.225 * 9.81 * 5000.0).abs() < 1e-8);
            assert!((b.force.normalize() + d).norm() < 1e-12);
            assert_eq!(b.moment, Vector3::zeros());
        }
    }

    #[test]
    fn euler_bracket_matches_eq3() {
        // The paper's bracket [-sin th, cos th sin ph, cos th cos ph].
        let (ph, th) = (0.4_f64, -0.3_f64);
        let d = down_of(ph, th, 1.0);
        let e = Vector3::new(-th.sin(), th.cos() * ph.sin(), th.cos() * ph.cos());
        assert!((d - e).norm() < 1e-12);
    }

    #[test]
    fn restoring_moment_vanishes_level_and_restores_when_pitched() {
        let cg = Vector3::new(0.0, 0.0, 5.0); // CG below CV
        let level = gravity(6000.0, 9.81, &cg, &down_of(0.0, 0.0, 0.0));
        assert!(level.moment.norm() < 1e-9);
        // Pitched nose-up (theta > 0) the moment must be nose-down (negative M_y); rolled to
        // starboard (phi > 0) it must roll back (negative M_x).
        let up = gravity(6000.0, 9.81, &cg, &down_of(0.0, 0.1, 0.0));
        assert!(up.moment.y < 0.0);
        let rolled = gravity(6000.0, 9.81, &cg, &down_of(0.1, 0.0, 0.0));
        assert!(rolled.moment.x < 0.0);
        // Magnitude: m g z_g sin(theta).
        assert!((up.moment.y + 6000.0 * 9.81 * 5.0 * 0.1_f64.sin()).abs() < 1e-6);
    }
}
