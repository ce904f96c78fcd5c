//! Control mixing derived from the fin layout, for flaps whose gains the vehicle file omits.
//!
//! Each flap's force per unit deflection at small angles is q0 C_L_alpha tau eta_d(0) k_3D S n at
//! its centre of pressure (Eqs. 24 and 27), the same q0 on every fin in axial flow, so the column
//! w_i = cl_delta_i eta_d,i(0) S_i (n_i, r_i x n_i) is its wrench per radian up to q0. A channel's
//! gains g solve A g = e in the least-squares, minimum-norm sense (pseudo-inverse), where A holds
//! the rows of the wrench the channel controls and e asks for its moment and zero in every other
//! constrained row:
//!
//! - elevator: M_y = -1 (trailing edge down, nose down), F_y = M_x = M_z = 0; F_z is free: the
//!   normal force of fins aft of the CV necessarily comes with their pitching moment;
//! - rudder: M_z = -1 (trailing edge left, nose left), F_z = M_x = M_y = 0; F_y free;
//! - aileron: M_x = -1 (starboard flap's force up, the convention of the explicit gains: the ship
//!   rolls to port), F_y = F_z = M_y = M_z = 0.
//!
//! F_x has no lift part (n has no x component); the flaps' drag (Eq. 26) is even in the deflection
//! and is not mixed. Moment rows are divided by the hull length so that they weigh like forces
//! when the system has no exact solution. The gains are scaled so the largest |gain| is 1; a
//! channel the flaps cannot produce (its moment not above 1e-9 of the best) gets zero gains, and
//! a gain below 1e-12 of the largest is zero (an exact zero is not left as rounding noise).

use nalgebra::{DMatrix, DVector, Vector6};

/// The three channels' gains per flap (elevator, rudder, aileron), in the order of `columns`.
pub fn derive(columns: &[Vector6<f64>], length_m: f64) -> [Vec<f64>; 3] {
    // (primary row, its target, constrained zero rows), wrench order Fx Fy Fz Mx My Mz.
    let channels: [(usize, [usize; 3]); 3] = [(4, [1, 3, 5]), (5, [2, 3, 4]), (3, [1, 2, 4])];
    let mut out: [Vec<f64>; 3] = Default::default();
    for (k, (primary, zeros)) in channels.iter().enumerate() {
        let mut rows = vec![*primary];
        rows.extend_from_slice(zeros);
        if k == 2 {
            rows.push(5); // aileron: no yawing moment either
        }
        out[k] = solve(columns, &rows, length_m);
    }
    out
}

fn solve(columns: &[Vector6<f64>], rows: &[usize], length_m: f64) -> Vec<f64> {
    let n = columns.len();
    let zero = vec![0.0; n];
    if n == 0 {
        return zero;
    }
    let weight = |r: usize| if r >= 3 { 1.0 / length_m } else { 1.0 };
    let a = DMatrix::from_fn(rows.len(), n, |i, j| columns[j][rows[i]] * weight(rows[i]));
    let mut e = DVector::zeros(rows.len());
    e[0] = -1.0;
    let svd = a.clone().svd(true, true);
    let smax = svd.singular_values.max();
    if !(smax.is_finite() && smax > 0.0) {
        return zero;
    }
    let Ok(pinv) = svd.pseudo_inverse(1e-12 * smax) else {
        return zero;
    };
    let g = pinv * e;
    let big = g.amax();
    // The achieved primary moment (in the target's sense) against the largest a unit gain vector
    // could give.
    let achieved = -a.row(0).dot(&g.transpose());
    if !(big.is_finite() && big > 0.0 && achieved > 1e-9 * a.row(0).norm() * g.norm()) {
        return zero;
    }
    // A gain below 1e-12 of the largest is zero: the decomposition leaves rounding (1e-15) where
    // the exact gain is zero (the elevator on an inverted Y's upper flap), and a flap with such
    // a gain would count as unsaturated up to 1e15 times its limit (limits::applied,
    // trim::control_limit). +0.0 so that no -0 is reported.
    g.iter()
        .map(|x| x / big)
        .map(|x| if x.abs() < 1e-12 { 0.0 } else { x + 0.0 })
        .collect()
}
