//! Mass properties from named components (`[[masses]]`): total mass, CG and inertia by the
//! parallel-axis theorem, for the rigid-body mass matrix of Eq. (2).

use nalgebra::{Matrix3, Vector3};

/// One component, resolved to the body (CV) frame.
#[derive(Debug, Clone, PartialEq)]
pub struct ComponentMass {
    /// The component's name in the file.
    pub name: String,
    /// Its mass (kg, at least 0).
    pub mass_kg: f64,
    /// Its own CG, body frame (m from the CV).
    pub position_m: Vector3<f64>,
    /// About its own CG, body axes (J = [[Ixx, -Ixy, -Ixz], ...], I_xz = int x z dm).
    pub inertia_kg_m2: Matrix3<f64>,
}

/// The whole vehicle's mass properties.
#[derive(Debug, Clone, PartialEq)]
pub struct MassProperties {
    /// Total mass (kg), lifting gas and ballonet air included.
    pub total_kg: f64,
    /// CG, body frame (m from the CV).
    pub cg_m: Vector3<f64>,
    /// About the CG, body axes.
    pub inertia_cg_kg_m2: Matrix3<f64>,
    /// About the CV, body axes.
    pub inertia_cv_kg_m2: Matrix3<f64>,
}

/// The inertia tensor of the positive-integral convention from its six components.
pub fn tensor(ixx: f64, iyy: f64, izz: f64, ixy: f64, ixz: f64, iyz: f64) -> Matrix3<f64> {
    Matrix3::new(ixx, -ixy, -ixz, -ixy, iyy, -iyz, -ixz, -iyz, izz)
}

/// Parallel-axis shift m (|d|^2 I - d d^T): a mass m at offset d from the reference point.
pub fn steiner(m: f64, d: &Vector3<f64>) -> Matrix3<f64> {
    m * (Matrix3::identity() * d.norm_squared() - d * d.transpose())
}

/// Total mass, CG = sum m_i r_i / m, and J = sum (J_i + steiner(m_i, r_i - p)) about p = the CG
/// and p = the CV. Each is summed directly about its own point (rather than one moved to the other
/// afterwards), so neither loses digits to the difference of two large tensors. The caller checks
/// that the total is positive and everything finite.
pub fn combine(components: &[ComponentMass]) -> MassProperties {
    let total: f64 = components.iter().map(|c| c.mass_kg).sum();
    let first: Vector3<f64> = components
        .iter()
        .map(|c| c.position_m * c.mass_kg)
        .sum::<Vector3<f64>>();
    let cg = first / total;
    let about = |p: &Vector3<f64>| {
        components
            .iter()
            .map(|c| c.inertia_kg_m2 + steiner(c.mass_kg, &(c.position_m - p)))
            .sum::<Matrix3<f64>>()
    };
    MassProperties {
        total_kg: total,
        cg_m: cg,
        inertia_cg_kg_m2: about(&cg),
        inertia_cv_kg_m2: about(&Vector3::zeros()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_point_masses_have_the_closed_form_inertia() {
        // m1 = 1 kg at (2, 0, 0), m2 = 3 kg at (-2, 0, 0): CG at x = (2 - 6)/4 = -1 m; about the CG
        // the reduced mass m1 m2/(m1 + m2) = 0.75 kg at the 4 m separation gives Iyy = Izz = 12,
        // Ixx = 0; about the CV, sum m x^2 = 4 + 12 = 16.
        let pm = |m: f64, x: f64| ComponentMass {
            name: String::new(),
            mass_kg: m,
            position_m: Vector3::new(x, 0.0, 0.0),
            inertia_kg_m2: Matrix3::zeros(),
        };
        let p = combine(&[pm(1.0, 2.0), pm(3.0, -2.0)]);
        assert_eq!(p.total_kg, 4.0);
        assert_eq!(p.cg_m, Vector3::new(-1.0, 0.0, 0.0));
        assert_eq!(
            p.inertia_cg_kg_m2,
            Matrix3::from_diagonal(&Vector3::new(0.0, 12.0, 12.0))
        );
        assert_eq!(
            p.inertia_cv_kg_m2,
            Matrix3::from_diagonal(&Vector3::new(0.0, 16.0, 16.0))
        );
    }
}
