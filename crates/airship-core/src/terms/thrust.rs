//! Thrusters: a force along the (vectored) thrust line at the thruster's position.

use super::Wrench;
use crate::vehicle::ThrusterSpec;
use nalgebra::Vector3;

#[derive(Debug, Clone)]
pub struct Thruster {
    pub name: String,
    pub position_m: Vector3<f64>,
    pub max_thrust_n: f64,
    pub share: f64,
    pub vector_min_rad: f64,
    pub vector_max_rad: f64,
}

impl Thruster {
    pub fn new(s: &ThrusterSpec) -> Self {
        Thruster {
            name: s.name.clone(),
            position_m: Vector3::from(s.position_m),
            max_thrust_n: s.max_thrust_n,
            share: s.share,
            vector_min_rad: s.vector_min_deg.to_radians(),
            vector_max_rad: s.vector_max_deg.to_radians(),
        }
    }

    /// Force and moment for a total thrust command (N, this thruster delivers `share` of it,
    /// clamped to 0..max) and a vectoring command (rad, clamped to the range; positive tilts the
    /// thrust line upwards: direction (cos mu, 0, -sin mu)).
    #[inline]
    pub fn eval(&self, thrust_cmd_n: f64, vector_cmd_rad: f64) -> Wrench {
        self.eval_with(
            thrust_cmd_n,
            crate::fastmath::sin_cos(self.vector_angle(vector_cmd_rad)),
        )
    }

    /// The vectoring angle this thruster takes for a command (clamped to its range).
    #[inline]
    pub fn vector_angle(&self, vector_cmd_rad: f64) -> f64 {
        vector_cmd_rad.clamp(self.vector_min_rad, self.vector_max_rad)
    }

    /// As [`Thruster::eval`] with (sin, cos) of the clamped vectoring angle given.
    #[inline]
    pub fn eval_with(&self, thrust_cmd_n: f64, (s, c): (f64, f64)) -> Wrench {
        let t = (self.share * thrust_cmd_n).clamp(0.0, self.max_thrust_n);
        let (fx, fz, r) = (t * c, -t * s, &self.position_m);
        // r x (fx, 0, fz), written out: the zero component is not free in IEEE arithmetic.
        Wrench {
            force: Vector3::new(fx, 0.0, fz),
            moment: Vector3::new(r.y * fz, r.z * fx - r.x * fz, -r.y * fx),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    fn t() -> Thruster {
        Thruster {
            name: "t".into(),
            position_m: Vector3::new(0.0, 0.0, 6.0),
            max_thrust_n: 1000.0,
            share: 0.5,
            vector_min_rad: -0.5,
            vector_max_rad: 1.6,
        }
    }
    #[test]
    fn thrust_below_the_cv_pitches_nose_up_and_clamps() {
        let w = t().eval(1000.0, 0.0);
        assert!((w.force.x - 500.0).abs() < 1e-12);
        // r x F = (0,0,6) x (500,0,0) = (0, 3000, 0): nose up.
        assert!((w.moment.y - 3000.0).abs() < 1e-9);
        assert!((t().eval(5000.0, 0.0).force.x - 1000.0).abs() < 1e-12);
        assert_eq!(t().eval(-100.0, 0.0).force.x, 0.0);
        // Vectored 90 deg up: pure -z (lift).
        let v = t().eval(1000.0, std::f64::consts::FRAC_PI_2);
        assert!(v.force.x.abs() < 1e-9 && (v.force.z + 500.0).abs() < 1e-9);
    }
}
