//! One file per physical effect. Each term returns a body-frame force and moment about the CV
//! (the body-frame origin) and can be evaluated and tested on its own.

pub mod added_mass;
pub mod axial_drag;
pub mod body_drag;
pub mod control_surface;
pub mod fin_downwash;
pub mod fin_normal;
pub mod gravity;
pub mod hull_viscous;
pub mod inertia;
pub mod thrust;

use nalgebra::{Vector3, Vector6};
use serde::Serialize;

/// A force (N) and a moment about the CV (N m), body axes.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Wrench {
    /// Force (N), body axes (x forward, y starboard, z down).
    pub force: Vector3<f64>,
    /// Moment about the CV (N m), body axes; positive by the right-hand rule (roll right wing
    /// down, pitch nose up, yaw nose right).
    pub moment: Vector3<f64>,
}

impl Wrench {
    /// No force and no moment.
    pub const ZERO: Wrench = Wrench {
        force: Vector3::new(0.0, 0.0, 0.0),
        moment: Vector3::new(0.0, 0.0, 0.0),
    };

    /// A force applied at a point r (body frame, m from the CV).
    #[inline]
    pub fn at(force: Vector3<f64>, r: &Vector3<f64>) -> Wrench {
        Wrench {
            force,
            moment: r.cross(&force),
        }
    }

    /// The six components in the order of Eq. (1)'s right-hand side:
    /// (F_x, F_y, F_z, M_x, M_y, M_z).
    #[inline]
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(
            self.force.x,
            self.force.y,
            self.force.z,
            self.moment.x,
            self.moment.y,
            self.moment.z,
        )
    }

    /// The inverse of [`Wrench::to_vector`]: (F_x, F_y, F_z, M_x, M_y, M_z) to a wrench.
    pub fn from_vector(v: &Vector6<f64>) -> Wrench {
        Wrench {
            force: Vector3::new(v[0], v[1], v[2]),
            moment: Vector3::new(v[3], v[4], v[5]),
        }
    }

    /// True when all six components are finite (no NaN or infinity).
    pub fn is_finite(&self) -> bool {
        self.force
            .iter()
            .chain(self.moment.iter())
            .all(|v| v.is_finite())
    }
}

impl std::ops::Add for Wrench {
    type Output = Wrench;
    #[inline]
    fn add(self, o: Wrench) -> Wrench {
        Wrench {
            force: self.force + o.force,
            moment: self.moment + o.moment,
        }
    }
}

impl std::ops::Sub for Wrench {
    type Output = Wrench;
    #[inline]
    fn sub(self, o: Wrench) -> Wrench {
        Wrench {
            force: self.force - o.force,
            moment: self.moment - o.moment,
        }
    }
}

impl std::ops::Mul<f64> for Wrench {
    type Output = Wrench;
    #[inline]
    fn mul(self, k: f64) -> Wrench {
        Wrench {
            force: self.force * k,
            moment: self.moment * k,
        }
    }
}

impl std::ops::AddAssign for Wrench {
    #[inline]
    fn add_assign(&mut self, o: Wrench) {
        self.force += o.force;
        self.moment += o.moment;
    }
}

/// The motion every aerodynamic term sees: the CV's velocity relative to the air and the body
/// rates, both in body axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirMotion {
    /// Velocity of the CV relative to the air (m/s), body axes: the inertial velocity less the
    /// air's (wind) velocity.
    pub v_air: Vector3<f64>,
    /// Body rates (p, q, r) (rad/s), body axes.
    pub omega: Vector3<f64>,
}

impl AirMotion {
    /// Velocity relative to the air of the body point r (m from the CV).
    #[inline]
    pub fn at(&self, r: &Vector3<f64>) -> Vector3<f64> {
        self.v_air + self.omega.cross(r)
    }
}
