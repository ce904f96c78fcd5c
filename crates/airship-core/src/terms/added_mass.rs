//! Added mass: the matrices of the hull (Eq. 8) and of the fins (Eqs. 9-10), and the Kirchhoff
//! coupling force and moment of Eq. (6), which contains the Munk moment.
//!
//! Index order of every 6x6 matrix: u v w p q r (0..5), SI units, about the CV.

use super::{AirMotion, Wrench};
use crate::factors::{self, LambFactors};
use crate::fin::FinGeometry;
use crate::hull::Hull;
use crate::quad;
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};
use std::f64::consts::PI;

/// Hull added mass from Lamb's factors (Eq. 8): diag(k1 m', k2 m', k2 m', 0, k' I', k' I'),
/// m' = rho V, I' = rho int S (x^2 + R^2/4) deps (displaced air's moment of inertia about a
/// transverse axis through the CV).
pub fn hull_matrix(hull: &Hull, lamb: &LambFactors, rho: f64) -> Matrix6<f64> {
    let m_air = rho * hull.volume_m3;
    let i_air = rho * hull.volume_second_moment_m5;
    Matrix6::from_diagonal(&Vector6::new(
        lamb.k1 * m_air,
        lamb.k2 * m_air,
        lamb.k2 * m_air,
        0.0,
        lamb.k_prime * i_air,
        lamb.k_prime * i_air,
    ))
}

/// Fin part of the 2-D transverse added mass of a section, per fin, for motion along that fin's
/// normal: half of Eq. (9)'s rho pi (b - R^2/b)^2, which is the value for a fin pair.
pub fn section_transverse_per_fin(rho: f64, r: f64, b: f64) -> f64 {
    0.5 * rho * PI * (b - r * r / b).powi(2)
}

/// Fin part of the 2-D roll added inertia per fin: a quarter of Eq. (9)'s 2 k44 rho b^4 / pi,
/// the value for four cruciform fins.
pub fn section_roll_per_fin(rho: f64, r: f64, b: f64) -> f64 {
    0.25 * 2.0 * factors::k44(r / b) * rho * b.powi(4) / PI
}

/// Strip integration of the fins' added mass (Eq. 10), generalised to any fin roll angle: each
/// strip of each fin adds eta_f m a a^T with a = d(v_n)/d(u v w p q r) = [0, n_y, n_z, 0, -n_z x,
/// n_y x], which reproduces m_F22, m_F33, m_F35 = -int m x, m_F26 = -m_F35, m_F55, m_F66 of Eq. (10)
/// for a cruciform; the roll term adds eta_f int m44 to m_F44.
///
/// Written as a = n_y P + n_z Q with P = [0, 1, 0, 0, 0, x] (lateral) and Q = [0, 0, 1, 0, -x, 0]
/// (longitudinal), so a fin adds n_y^2 int PP^T + n_z^2 int QQ^T + n_y n_z int (PQ^T + QP^T): the
/// cross (lateral-longitudinal) part of mirrored fins then cancels exactly, not to rounding, and a
/// tail symmetric about the x-z plane gives an exactly decoupled matrix (Eq. 31's block structure).
pub fn fin_matrix(
    fins: &[FinGeometry],
    hull: &Hull,
    rho: f64,
    eta_override: Option<f64>,
) -> Matrix6<f64> {
    let mut m = Matrix6::zeros();
    for fin in fins {
        let eta = eta_override.unwrap_or_else(|| {
            let (b, c) = fin.added_mass_plate();
            factors::fin_added_mass_efficiency(b, c)
        });
        // int m, int m x, int m x^2 of the transverse section, and int m44.
        let (mut i0, mut i1, mut i2, mut roll) = (0.0, 0.0, 0.0, 0.0);
        for (station, w) in quad::points(fin.station_start_m, fin.station_end_m, 200) {
            let Some(b) = fin.local_semispan(station) else {
                continue;
            };
            let r = fin.s_root_m;
            let x = hull.x_of(station);
            let k = eta * w * section_transverse_per_fin(rho, r, b);
            i0 += k;
            i1 += k * x;
            i2 += k * x * x;
            roll += eta * w * section_roll_per_fin(rho, r, b);
        }
        let (ny, nz) = (fin.normal.y, fin.normal.z);
        let (yy, zz, yz) = (ny * ny, nz * nz, ny * nz);
        let mut f = Matrix6::zeros();
        // n_y^2 PP^T (v, r) and n_z^2 QQ^T (w, q).
        f[(1, 1)] = yy * i0;
        f[(1, 5)] = yy * i1;
        f[(5, 1)] = yy * i1;
        f[(5, 5)] = yy * i2;
        f[(2, 2)] = zz * i0;
        f[(2, 4)] = -zz * i1;
        f[(4, 2)] = -zz * i1;
        f[(4, 4)] = zz * i2;
        // n_y n_z (PQ^T + QP^T): the lateral-longitudinal cross entries.
        for (i, j, v) in [(1, 2, i0), (1, 4, -i1), (5, 2, i1), (5, 4, -i2)] {
            f[(i, j)] += yz * v;
            f[(j, i)] += yz * v;
        }
        f[(3, 3)] = roll;
        m += f;
    }
    m
}

/// The 3x3 blocks of an added-mass matrix (Eq. 5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Blocks {
    /// Translational block, force per linear acceleration (rows and columns u v w; kg).
    pub m11: Matrix3<f64>,
    /// Force per angular acceleration (rows u v w, columns p q r; kg m).
    pub m12: Matrix3<f64>,
    /// Moment about the CV per linear acceleration (rows p q r, columns u v w; kg m).
    pub m21: Matrix3<f64>,
    /// Rotational block, moment per angular acceleration (rows and columns p q r; kg m^2).
    pub m22: Matrix3<f64>,
}

impl Blocks {
    /// Splits a 6x6 matrix in u v w p q r order into its four 3x3 blocks.
    pub fn of(m: &Matrix6<f64>) -> Blocks {
        Blocks {
            m11: m.fixed_view::<3, 3>(0, 0).into_owned(),
            m12: m.fixed_view::<3, 3>(0, 3).into_owned(),
            m21: m.fixed_view::<3, 3>(3, 0).into_owned(),
            m22: m.fixed_view::<3, 3>(3, 3).into_owned(),
        }
    }
}

/// Velocity-coupling part of Eq. (6), with v the velocity relative to the air:
/// force  -w x (M11 v + M12 w),  moment  -v x (M11 v + M12 w) - w x (M21 v + M22 w).
/// In steady translation only -v x (M11 v) remains: the Munk moment.
#[inline(always)]
pub fn coupling(b: &Blocks, air: &AirMotion) -> Wrench {
    let (v, w) = (&air.v_air, &air.omega);
    let p = b.m11 * v + b.m12 * w;
    let h = b.m21 * v + b.m22 * w;
    kirchhoff(air, &p, &h)
}

/// The same from the momentum p and angular momentum h already formed: -w x p, -v x p - w x h.
#[inline(always)]
pub fn kirchhoff(air: &AirMotion, p: &Vector3<f64>, h: &Vector3<f64>) -> Wrench {
    let (v, w) = (&air.v_air, &air.omega);
    Wrench {
        force: -w.cross(p),
        moment: -v.cross(p) - w.cross(h),
    }
}

/// The rigid-body inertial terms ([`crate::terms::inertia::inertial`], at the inertial velocity
/// v) and the added-mass coupling ([`coupling`], at the air-relative velocity v_r = v − v_w, v_w
/// the wind in body axes) in one Kirchhoff expression, from `p`, `h` = (M + M_A) (v_r, w), the
/// total momentum at the air-relative velocity. The rigid body's momentum is M (v, w) =
/// M (v_r, w) + (m v_w, m r_g × v_w), so with p' = p + m v_w and h' = h + m r_g × v_w:
/// force −w × p', moment −w × h' − v_r × p' − v_w × p_RB, p_RB = m (v + w × r_g) (the rigid
/// body's moment is −v × p_RB, not −v_r × p_RB). In still air it is [`kirchhoff`].
#[inline(always)]
pub fn kirchhoff_in_wind(
    air: &AirMotion,
    p: &Vector3<f64>,
    h: &Vector3<f64>,
    mass_kg: f64,
    cg: &Vector3<f64>,
    wind_body: &Vector3<f64>,
) -> Wrench {
    let (vr, w) = (&air.v_air, &air.omega);
    let p_all = p + wind_body * mass_kg;
    let h_all = h + cg.cross(wind_body) * mass_kg;
    let p_rb = (vr + wind_body + w.cross(cg)) * mass_kg;
    Wrench {
        force: -w.cross(&p_all),
        moment: -vr.cross(&p_all) - w.cross(&h_all) - wind_body.cross(&p_rb),
    }
}

/// Air accelerating at a (body axes, the air particle's acceleration Dw/Dt): the air-relative
/// acceleration is then vdot - a (besides the rotation's part), so moving -M_A (vdot_rel, wdot) to
/// the left of Eq. (1) leaves +M_A[:, 0..3] a on the right. With the pressure gradient on the
/// displaced volume ([`crate::terms::gravity::accelerating_air_buoyancy`]) a body as dense as the
/// air, with its CG at the CV, moves with the air.
#[inline]
pub fn accelerating_air(b: &Blocks, air_accel_body: &Vector3<f64>) -> Wrench {
    Wrench {
        force: b.m11 * air_accel_body,
        moment: b.m21 * air_accel_body,
    }
}

/// In a steady wind the air-relative acceleration is vdot + w x v_wind (v_wind in body axes), so
/// moving -M_A (vdot_rel, wdot) to the left of Eq. (1) leaves -M_A[:, 0..3] (w x v_wind) on the right.
#[inline]
pub fn steady_wind(b: &Blocks, omega: &Vector3<f64>, wind_body: &Vector3<f64>) -> Wrench {
    let a = omega.cross(wind_body);
    Wrench {
        force: -(b.m11 * a),
        moment: -(b.m21 * a),
    }
}
