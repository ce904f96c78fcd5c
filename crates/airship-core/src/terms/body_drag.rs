//! Extra drag bodies (`[[drag_bodies]]`): gondola, engine pods and anything else the hull and
//! fin terms leave out, each as a drag area C_D S at a point.
//!
//! The force is quadratic drag along the air-relative velocity at the point,
//! F = -1/2 rho |V_p| V_p C_D S with V_p = v_air + omega x r (opposite the local air velocity,
//! magnitude 1/2 rho V_p^2 C_D S), and its moment about the CV is r x F. The drag coefficient is
//! taken as independent of the flow direction (a bluff body), which is the usual estimate for a
//! gondola's parasite drag area (Hoerner, "Fluid-Dynamic Drag", lists such areas per body).

use super::{AirMotion, Wrench};
use crate::vehicle::DragBodySpec;
use nalgebra::Vector3;

/// A body whose quadratic drag the hull and fin terms leave out (gondola, engine pod).
#[derive(Debug, Clone)]
pub struct DragBody {
    /// Its name in the file.
    pub name: String,
    /// Where the drag acts (body frame, m from the CV).
    pub position_m: Vector3<f64>,
    /// C_D S (m^2).
    pub cd_area_m2: f64,
}

impl DragBody {
    /// A drag body from its file entry (position already in the body frame).
    pub fn new(s: &DragBodySpec) -> Self {
        DragBody {
            name: s.name.clone(),
            position_m: Vector3::from(s.position_m),
            cd_area_m2: s.cd_area_m2,
        }
    }

    /// Force and moment about the CV at density rho and air motion `air` (of the CV).
    #[inline]
    pub fn eval(&self, rho: f64, air: &AirMotion) -> Wrench {
        let v = air.at(&self.position_m);
        let f = v * (-0.5 * rho * self.cd_area_m2 * v.norm());
        Wrench::at(f, &self.position_m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn vanishes_at_rest_and_opposes_the_local_air() {
        let b = DragBody {
            name: "g".into(),
            position_m: Vector3::new(1.0, 0.0, 5.0),
            cd_area_m2: 2.0,
        };
        let still = AirMotion {
            v_air: Vector3::zeros(),
            omega: Vector3::zeros(),
        };
        assert_eq!(b.eval(1.2, &still), Wrench::ZERO);
        let air = AirMotion {
            v_air: Vector3::new(10.0, 0.0, 0.0),
            omega: Vector3::zeros(),
        };
        // Closed form 1/2 rho V^2 C_D S = 0.5 * 1.2 * 100 * 2 = 120 N against +x; moment
        // r x F = (1, 0, 5) x (-120, 0, 0) = (0, -600, 0).
        let w = b.eval(1.2, &air);
        assert!((w.force - Vector3::new(-120.0, 0.0, 0.0)).norm() < 1e-12);
        assert!((w.moment - Vector3::new(0.0, -600.0, 0.0)).norm() < 1e-12);
    }
}
