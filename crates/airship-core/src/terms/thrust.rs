//! Thrusters: a force along the (vectored) thrust line at the thruster's position.
//!
//! A *plain* thruster (on the thrust command, shared vectoring in the pitch plane, no airspeed
//! table) depends only on the inputs, so its wrench is cached between evaluations
//! (`ControlCache`). Any other one (an airspeed table, a rudder-driven lateral thruster with its
//! airspeed fade, vectoring from the elevator or in the yaw plane) is evaluated at every state by
//! [`Thruster::eval_at`].

use super::{AirMotion, Wrench};
use crate::eom::Inputs;
use crate::vehicle::{ThrustCommand, ThrusterSpec, VectorPlane, VectoringSource};
use nalgebra::Vector3;

/// A thruster resolved to the body frame.
#[derive(Debug, Clone)]
pub struct Thruster {
    /// Its name in the file.
    pub name: String,
    /// Where its force acts (body frame, m from the CV).
    pub position_m: Vector3<f64>,
    /// Largest thrust (N).
    pub max_thrust_n: f64,
    /// Its share of the thrust command.
    pub share: f64,
    /// Vectoring range (rad).
    pub vector_min_rad: f64,
    /// Vectoring range (rad).
    pub vector_max_rad: f64,
    /// Which command drives it (thrust, or the rudder for a lateral thruster).
    pub command: ThrustCommand,
    /// Which command sets its vectoring angle.
    pub vectoring: VectoringSource,
    /// rad of vectoring per rad of its command (1 for the shared command).
    pub vectoring_gain: f64,
    /// The plane it swivels in (pitch or yaw).
    pub vector_plane: VectorPlane,
    /// (axial airspeed m/s, available fraction of `max_thrust_n`), linear, held at the ends.
    pub airspeed_table: Option<(Vec<f64>, Vec<f64>)>,
    /// The rudder command (rad) that gives full thrust, for a rudder-driven thruster.
    pub rudder_full_rad: f64,
    /// (start, end) of the airspeed fade (m/s, the CV's airspeed).
    pub fade_m_s: Option<(f64, f64)>,
}

/// Linear interpolation in a strictly increasing table, held at the ends; NaN for a NaN abscissa
/// (so a NaN state is not turned into a number).
#[inline]
pub fn interp_held(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    let n = xs.len();
    if x <= xs[0] {
        return ys[0];
    }
    if x >= xs[n - 1] {
        return ys[n - 1];
    }
    // partition_point: the first index whose abscissa exceeds x (1..n-1 here).
    let i = xs.partition_point(|&v| v <= x);
    let (x0, x1, y0, y1) = (xs[i - 1], xs[i], ys[i - 1], ys[i]);
    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
}

/// The fade factor: 1 up to `start`, 0 from `end`, linear between (NaN for a NaN speed).
#[inline]
pub fn fade(start: f64, end: f64, v: f64) -> f64 {
    if v.is_nan() {
        f64::NAN
    } else if v <= start {
        1.0
    } else if v >= end {
        0.0
    } else {
        (end - v) / (end - start)
    }
}

impl Thruster {
    /// A thruster from its file entry (positions already in the body frame).
    pub fn new(s: &ThrusterSpec) -> Self {
        Thruster {
            name: s.name.clone(),
            position_m: Vector3::from(s.position_m),
            max_thrust_n: s.max_thrust_n,
            share: s.share,
            vector_min_rad: s.vector_min_deg.to_radians(),
            vector_max_rad: s.vector_max_deg.to_radians(),
            command: s.command,
            vectoring: s.vectoring,
            vectoring_gain: s.vectoring_gain.unwrap_or(1.0),
            vector_plane: s.vector_plane,
            airspeed_table: s
                .thrust_vs_airspeed
                .as_ref()
                .map(|t| (t.airspeed_m_s.clone(), t.max_thrust_fraction.clone())),
            rudder_full_rad: s.rudder_full_deg.unwrap_or(0.0).to_radians(),
            fade_m_s: s.fade_start_m_s.zip(s.fade_end_m_s),
        }
    }

    /// Whether the thruster's force depends only on the thrust and vectoring commands (the
    /// form every thruster had before airspeed tables, own vectoring and rudder drive).
    pub fn is_plain(&self) -> bool {
        self.command == ThrustCommand::Thrust
            && self.vectoring == VectoringSource::Shared
            && self.vector_plane == VectorPlane::Pitch
            && self.airspeed_table.is_none()
            && self.fade_m_s.is_none()
    }

    /// Whether the shared vectoring command turns this thruster.
    pub fn takes_shared_vectoring(&self) -> bool {
        self.command == ThrustCommand::Thrust && self.vectoring == VectoringSource::Shared
    }

    /// The thrust available (N) at an axial airspeed at the thruster (m/s).
    #[inline]
    pub fn available_n(&self, axial_airspeed_m_s: f64) -> f64 {
        match &self.airspeed_table {
            Some((xs, ys)) => self.max_thrust_n * interp_held(xs, ys, axial_airspeed_m_s),
            None => self.max_thrust_n,
        }
    }

    /// Force and moment at a state (any thruster; the plain ones give [`Thruster::eval`]'s
    /// force). The table reads the axial airspeed at the thruster, (v_air + omega x r)_x, the
    /// inflow of a propeller on the body axis; the fade reads the CV's airspeed |v_air|.
    #[inline]
    pub fn eval_at(&self, u: &Inputs, air: &AirMotion) -> Wrench {
        let r = &self.position_m;
        let avail = self.available_n(air.at(r).x);
        let fade = match self.fade_m_s {
            Some((a, b)) => fade(a, b, air.v_air.norm()),
            None => 1.0,
        };
        if !(avail >= 0.0 && fade >= 0.0) {
            // A NaN state: say so in every component rather than clamp it away.
            return Wrench {
                force: Vector3::repeat(f64::NAN),
                moment: Vector3::repeat(f64::NAN),
            };
        }
        let force = match self.command {
            ThrustCommand::Thrust => {
                let t = (self.share * u.thrust_n).clamp(0.0, avail) * fade;
                let cmd = match self.vectoring {
                    VectoringSource::Shared => u.vectoring_rad,
                    VectoringSource::Elevator => self.vectoring_gain * u.elevator_rad,
                };
                let (s, c) = crate::fastmath::sin_cos(self.vector_angle(cmd));
                match self.vector_plane {
                    VectorPlane::Pitch => Vector3::new(t * c, 0.0, -t * s),
                    VectorPlane::Yaw => Vector3::new(t * c, t * s, 0.0),
                }
            }
            ThrustCommand::Rudder => {
                // A positive rudder yaws the nose left (negative r moment): a push to starboard
                // behind the CV, to port ahead of it.
                let k = (u.rudder_rad / self.rudder_full_rad).clamp(-1.0, 1.0);
                let side = if r.x < 0.0 { 1.0 } else { -1.0 };
                Vector3::new(0.0, side * avail * fade * k, 0.0)
            }
        };
        Wrench::at(force, r)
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
            command: ThrustCommand::Thrust,
            vectoring: VectoringSource::Shared,
            vectoring_gain: 1.0,
            vector_plane: VectorPlane::Pitch,
            airspeed_table: None,
            rudder_full_rad: 0.0,
            fade_m_s: None,
        }
    }
    #[test]
    fn interpolation_is_linear_held_at_the_ends_and_keeps_nan() {
        let (xs, ys) = ([0.0, 10.0, 20.0], [1.0, 0.8, 0.5]);
        assert_eq!(interp_held(&xs, &ys, -5.0), 1.0);
        assert_eq!(interp_held(&xs, &ys, 25.0), 0.5);
        assert_eq!(interp_held(&xs, &ys, 10.0), 0.8);
        // Midway between (10, 0.8) and (20, 0.5): 0.65.
        assert!((interp_held(&xs, &ys, 15.0) - 0.65).abs() < 1e-15);
        assert!(interp_held(&xs, &ys, f64::NAN).is_nan());
        assert_eq!(interp_held(&[3.0], &[0.4], 1.0), 0.4);
        assert_eq!(interp_held(&[3.0], &[0.4], 9.0), 0.4);
    }
    #[test]
    fn fade_is_full_below_start_none_above_end_linear_between() {
        assert_eq!(fade(2.0, 6.0, 1.0), 1.0);
        assert_eq!(fade(2.0, 6.0, 2.0), 1.0);
        assert_eq!(fade(2.0, 6.0, 6.0), 0.0);
        assert_eq!(fade(2.0, 6.0, 7.0), 0.0);
        assert_eq!(fade(2.0, 6.0, 5.0), 0.25);
        assert!(fade(2.0, 6.0, f64::NAN).is_nan());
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
