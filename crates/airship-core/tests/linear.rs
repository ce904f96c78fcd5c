//! Linearisation, eigen-analysis, mode tracking and frequency response.
mod common;

use airship_core::linear::{self, LinearModel, Mat8, Mat8x5};
use airship_core::modes;
use airship_core::trim::{self, TrimRequest};
use airship_core::Model;
use nalgebra::{Complex, DMatrix, Vector3};

#[test]
fn jacobian_of_a_known_nonlinear_system() {
    // f(x, y) = (x^2 y, sin x + e^y); analytic J = [[2xy, x^2], [cos x, e^y]].
    let f = |x: &[f64]| vec![x[0] * x[0] * x[1], x[0].sin() + x[1].exp()];
    let (x, y) = (0.7, -0.3);
    let j = linear::jacobian(f, &[x, y], &[1e-5, 1e-5], &[f64::NEG_INFINITY; 2]).unwrap();
    let want = [[2.0 * x * y, x * x], [x.cos(), y.exp()]];
    for i in 0..2 {
        for k in 0..2 {
            // Central differences: error ~ h^2 f''' / 6 ~ 1e-10; rounding ~ eps/h ~ 1e-11.
            assert!(
                (j[(i, k)] - want[i][k]).abs() < 1e-9,
                "J[{i}][{k}] = {} vs {}",
                j[(i, k)],
                want[i][k]
            );
        }
    }
}

#[test]
fn pitch_row_of_a_matches_the_munk_derivative() {
    // Bare ellipsoid, no crossflow drag (C_DC = 0): at level trim the only pitching moments that
    // depend on w are the Munk moment, dM/dw = (m33 - m11) u, and the potential-flow removal of
    // Eq. (14), dM/dw = -rho u (k2 - k1) int_{eps0}^{L} dS/deps x deps. (M + M_A) A gives dM/dw.
    let mut s = common::ellipsoid_spec();
    s.aerodynamics.crossflow_drag_coefficient = 0.0;
    s.thrusters = common::skyship_spec().thrusters; // something to hold the speed
    for t in &mut s.thrusters {
        t.position_m = [0.0, t.position_m[1], 0.0];
    }
    s.mass.as_mut().unwrap().total_kg = 1.225 * Model::new(&s).unwrap().hull().volume_m3; // exactly neutral
    let m = Model::new(&s).unwrap();
    let tr = trim::trim(
        &m,
        &TrimRequest {
            free: vec![
                trim::TrimVar::Alpha,
                trim::TrimVar::Theta,
                trim::TrimVar::Thrust,
            ],
            ..TrimRequest::level(&m, 10.0)
        },
    )
    .unwrap();
    let lm = linear::linearize(&m, &tr, linear::RELATIVE_STEP);
    let u = tr.state.velocity_m_s.x;
    let mt = m.mass_matrix() + m.added_mass();
    // Rows of A in paper order -> body accelerations [udot, vdot, wdot, pdot, qdot, rdot].
    let rows = [0usize, 4, 1, 5, 2, 6];
    let col_w = 1;
    let dmdw: f64 = (0..6).map(|k| mt[(4, k)] * lm.a[(rows[k], col_w)]).sum();
    // The Munk moment comes from the coupling's added mass (M_AH for this vehicle's
    // `mass_matrix_only` option); the inertia from the whole M + M_A.
    let ma = &m.coupling_added_mass();
    let munk = (ma[(2, 2)] - ma[(0, 0)]) * u;
    let cf = &m.crossflow();
    let pot = -1.225 * u * cf.k2_minus_k1 * cf.forward.int_ds_x;
    let want = munk + pot;
    assert!(munk > 0.0, "Munk is destabilising");
    // 1e-6 relative: the central-difference truncation error at h = 1e-5 V.
    assert!(
        (dmdw - want).abs() < 1e-6 * want.abs(),
        "dM/dw = {dmdw}, closed form {want}"
    );
}

#[test]
fn linearisation_is_insensitive_to_the_step() {
    let m = common::skyship();
    let tr = trim::trim(&m, &TrimRequest::level(&m, 12.86)).unwrap();
    let a = linear::linearize(&m, &tr, 1e-5).a;
    for h in [1e-4, 1e-6] {
        let b = linear::linearize(&m, &tr, h).a;
        let rel = (a - b).abs().max() / a.abs().max();
        // Truncation O(h^2) and rounding O(eps/h) both stay below 1e-6 of the largest entry.
        assert!(rel < 1e-6, "step {h}: {rel}");
    }
}

#[test]
fn symmetric_vehicle_in_level_trim_has_no_longitudinal_to_lateral_coupling() {
    let m = common::skyship();
    for v in [0.0, 5.0, 12.86, 25.0] {
        let tr = trim::trim(&m, &TrimRequest::level(&m, v)).unwrap();
        let lm = linear::linearize(&m, &tr, linear::RELATIVE_STEP);
        let scale = lm.a.abs().max();
        for i in 4..8 {
            for j in 0..4 {
                assert!(
                    lm.a[(i, j)].abs() < 1e-12 * scale,
                    "A[{i}][{j}] = {} at {v} m/s",
                    lm.a[(i, j)]
                );
            }
        }
        let (long_from_lat, lat_from_long) = lm.coupling();
        assert!(
            lat_from_long < 1e-12 && long_from_lat < 1e-6,
            "{v}: {long_from_lat} {lat_from_long}"
        );
    }
}

#[test]
fn eigen_matches_analytic_cases() {
    // Damped oscillator: lambda = -zeta w +- j w sqrt(1 - zeta^2), closed form.
    let (w, z) = (2.0, 0.3);
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -w * w, -2.0 * z * w]);
    let ev = linear::eigen(&a).unwrap();
    let want = Complex::new(-z * w, w * (1.0 - z * z).sqrt());
    let l = ev.iter().find(|(l, _)| l.im > 0.0).unwrap().0;
    assert!((l - want).norm() < 1e-12);
    let (wn, zeta) = linear::frequency_damping(l);
    assert!((wn - w).abs() < 1e-12 && (zeta - z).abs() < 1e-12);
    // Upper-triangular 4x4: eigenvalues on the diagonal; every eigenvector satisfies A v = lambda v.
    let t = DMatrix::from_row_slice(
        4,
        4,
        &[
            -1.0, 2.0, 0.5, 3.0, 0.0, -0.2, 1.0, 0.0, 0.0, 0.0, 0.4, 2.0, 0.0, 0.0, 0.0, -3.0,
        ],
    );
    let ev = linear::eigen(&t).unwrap();
    let mut re: Vec<f64> = ev.iter().map(|(l, _)| l.re).collect();
    re.sort_by(f64::total_cmp);
    assert_eq!(re.len(), 4);
    for (got, want) in re.iter().zip([-3.0, -1.0, -0.2, 0.4]) {
        assert!((got - want).abs() < 1e-12);
    }
    let tc = t.map(|v| Complex::new(v, 0.0));
    for (l, v) in &ev {
        assert!((&tc * v - v * *l).norm() < 1e-10);
    }
}

#[test]
fn all_modes_are_neutrally_stable_at_zero_speed() {
    // The paper (Sec. VI.C.2): at zero speed every aerodynamic term is quadratic in velocity, so
    // no damping remains. Tolerance 1e-5 1/s: a term K x|x| (the stalled fins at hover) has zero
    // derivative but its central difference is K h, with h = 1e-5 m/s here; measured 1.04e-6.
    let m = common::skyship();
    let r = modes::sweep(&m, &[0.0]).unwrap();
    for md in &r[0].modes {
        assert!(
            md.eigenvalue.re.abs() < 1e-5,
            "{}: {}",
            md.name,
            md.eigenvalue
        );
    }
    // The two pendulum modes are oscillations at sqrt(m g z_g / I_eff) (closed form as in the
    // simulation test). 1e-4 relative: the file's 0.26 kg static heaviness adds a small surge
    // stiffness (m - rho V) g sin(theta), coupled to pitch through M + M_A (measured 1.9e-5).
    let pitch = r[0]
        .modes
        .iter()
        .find(|m| m.name == "pitch-incidence oscillation")
        .unwrap();
    // Rigid-body part by hand from vehicles/skyship500.toml: m = 6,309 kg, z_g = 5.18 m,
    // I_yy,CV = 850,900 + m z_g^2 (parallel axes), M[u][q] = m z_g; M_A from the model.
    let (mass, zg) = (6309.0, 5.18);
    let a = &m.added_mass();
    let ix = [0usize, 2, 4];
    let mut lon = nalgebra::Matrix3::from_fn(|r, c| a[(ix[r], ix[c])]);
    lon[(0, 0)] += mass;
    lon[(1, 1)] += mass;
    lon[(2, 2)] += 850900.0 + mass * zg * zg;
    lon[(0, 2)] += mass * zg;
    lon[(2, 0)] += mass * zg;
    let i_eff = 1.0 / lon.try_inverse().unwrap()[(2, 2)];
    let w = (mass * 9.80665 * zg / i_eff).sqrt();
    assert!(
        (pitch.eigenvalue.im - w).abs() < 1e-4 * w,
        "{} vs {w}",
        pitch.eigenvalue.im
    );
}

#[test]
fn modes_keep_their_identity_across_speed() {
    let m = common::skyship();
    let speeds: Vec<f64> = (0..=60).map(|i| 0.5 * i as f64).collect();
    let r = modes::sweep(&m, &speeds).unwrap();
    assert_eq!(r.len(), 61);
    for s in &r {
        // Each tracked mode's eigenvector stays similar to its neighbour's: |a^H b| >= 0.9 for unit
        // nondimensional vectors. At exactly zero speed each block has a repeated zero eigenvalue
        // whose eigenvectors are defined only up to their 2-D eigenspace (checked for eigenvalue
        // continuity instead).
        for md in &s.modes {
            if s.speed_m_s > 0.0 {
                assert!(
                    md.continuity >= 0.9,
                    "{} at {} m/s: {}",
                    md.name,
                    s.speed_m_s,
                    md.continuity
                );
            }
        }
        // The names are present by construction; what can go wrong is the assignment. Each named
        // mode's eigenvalue must be an eigenvalue of its own block of A (4 longitudinal, 4 lateral,
        // each used once): the multisets agree to 1e-9 1/s (one Schur form against another).
        let lm = &s.linear;
        for (names, block) in [
            (&modes::LONG_NAMES[..], lm.a_long()),
            (&modes::LAT_NAMES[..], lm.a_lat()),
        ] {
            let mut want: Vec<Complex<f64>> =
                linear::eigen(&DMatrix::from_column_slice(4, 4, block.as_slice()))
                    .unwrap()
                    .into_iter()
                    .map(|(l, _)| l)
                    .collect();
            for n in names {
                let md = s.modes.iter().find(|m| m.name == *n).unwrap();
                let (k, d) = want
                    .iter()
                    .enumerate()
                    .map(|(k, l)| (k, (l - md.eigenvalue).norm()))
                    .fold((0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
                assert!(
                    d < 1e-9,
                    "{n} at {} m/s: {} not in {want:?}",
                    s.speed_m_s,
                    md.eigenvalue
                );
                want.remove(k);
            }
        }
    }
    // The surge mode is the 1-DOF forward-speed motion at every speed (paper, mode 1).
    for s in &r[1..] {
        let surge = s
            .modes
            .iter()
            .find(|m| m.name == "surge subsidence")
            .unwrap();
        assert!(
            surge.eigenvector.iter().skip(1).all(|c| c.norm() < 0.2),
            "{:?}",
            surge.eigenvector
        );
    }
    // Stability rises with speed for the subsidence modes (paper, Fig. 19a / 21a).
    let re = |k: usize, n: &str| {
        r[k].modes
            .iter()
            .find(|m| m.name == n)
            .unwrap()
            .eigenvalue
            .re
    };
    assert!(
        re(60, "surge subsidence") < re(20, "surge subsidence") && re(20, "surge subsidence") < 0.0
    );
    assert!(re(60, "heave-pitch subsidence") < re(20, "heave-pitch subsidence"));
}

fn with_a_b(a: Mat8, b: Mat8x5) -> LinearModel {
    let m = common::skyship();
    let tr = trim::trim(&m, &TrimRequest::level(&m, 10.0)).unwrap();
    LinearModel {
        a,
        b,
        ..linear::linearize(&m, &tr, linear::RELATIVE_STEP)
    }
}

#[test]
fn bode_matches_first_and_second_order_closed_forms() {
    let freqs = linear::log_grid(0.01, 100.0, 200);
    // First order: x0' = -a x0 + k u0, G = k / (s + a): |G| = k / sqrt(w^2 + a^2), phase -atan(w/a).
    let (a0, k) = (0.5, 2.0);
    let mut a = -Mat8::identity();
    a[(0, 0)] = -a0;
    let mut b = Mat8x5::zeros();
    b[(0, 0)] = k;
    let lm = with_a_b(a, b);
    let (mag, ph) = linear::bode(&lm, 0, 0, &freqs).unwrap();
    for (i, w) in freqs.iter().enumerate() {
        let g = k / (w * w + a0 * a0).sqrt();
        assert!((mag[i] - 20.0 * g.log10()).abs() < 1e-9);
        assert!((ph[i] + (w / a0).atan().to_degrees()).abs() < 1e-9);
    }
    // Second order: G = wn^2 / (s^2 + 2 z wn s + wn^2); phase runs 0 -> -180 continuously.
    let (wn, z) = (1.5, 0.2);
    let mut a = -Mat8::identity();
    a[(0, 0)] = 0.0;
    a[(0, 1)] = 1.0;
    a[(1, 0)] = -wn * wn;
    a[(1, 1)] = -2.0 * z * wn;
    let mut b = Mat8x5::zeros();
    b[(1, 1)] = wn * wn;
    let lm = with_a_b(a, b);
    let (mag, ph) = linear::bode(&lm, 1, 0, &freqs).unwrap();
    for (i, w) in freqs.iter().enumerate() {
        let g = Complex::new(wn * wn, 0.0) / Complex::new(wn * wn - w * w, 2.0 * z * wn * w);
        assert!((mag[i] - 20.0 * g.norm().log10()).abs() < 1e-9);
        let want = -(2.0 * z * wn * w).atan2(wn * wn - w * w).to_degrees();
        assert!((ph[i] - want).abs() < 1e-9, "{w}: {} vs {want}", ph[i]);
    }
    // Resonant peak 1 / (2 z sqrt(1 - z^2)) near wn.
    let peak = mag.iter().cloned().fold(f64::MIN, f64::max);
    assert!((peak - 20.0 * (1.0 / (2.0 * z * (1.0 - z * z).sqrt())).log10()).abs() < 0.05);
}

#[test]
fn b_matrix_signs_and_columns_follow_the_documented_conventions() {
    // Inputs [elevator, rudder, aileron, thrust, vectoring]; rows X = [u, w, q, theta, v, p, r, phi].
    // delta_E > 0 (trailing edge down) pitches the nose down: B[q][elevator] < 0, and moves nothing
    // lateral; delta_R > 0 (trailing edge left) yaws the nose left: B[r][rudder] < 0, nothing
    // longitudinal (1e-9 of the column; mirror-image fins). Swapping the two columns fails both.
    // Thrust: the thrust line (two ducts 6.4 m below the CV) gives B[:, thrust] = (M + M_A)^-1 of the
    // unit-thrust wrench (1, 0, 0; 0, 6.4, 0): u up, q up (nose-up couple); 1e-6 relative (the
    // central difference is exact for a linear input, up to rounding over h = 1e-5 x 14 kN).
    // Aileron (no aileron gains on the built-in ship): zero column.
    let m = common::skyship();
    let tr = trim::trim(&m, &TrimRequest::level(&m, 12.86)).unwrap();
    let lm = linear::linearize(&m, &tr, linear::RELATIVE_STEP);
    let b = &lm.b;
    let (q, r, u) = (2, 6, 0);
    assert!(b[(q, 0)] < 0.0, "B[q][elevator] = {}", b[(q, 0)]);
    assert!(b[(r, 1)] < 0.0, "B[r][rudder] = {}", b[(r, 1)]);
    let col = |j: usize| (0..8).fold(0.0_f64, |a, i| a.max(b[(i, j)].abs()));
    for i in 4..8 {
        assert!(
            b[(i, 0)].abs() < 1e-9 * col(0),
            "lateral row {i} of the elevator column"
        );
    }
    for i in 0..4 {
        assert!(
            b[(i, 1)].abs() < 1e-9 * col(1),
            "longitudinal row {i} of the rudder column"
        );
    }
    assert_eq!(col(2), 0.0, "no aileron gains");
    let unit = nalgebra::Vector6::new(1.0, 0.0, 0.0, 0.0, 6.4, 0.0);
    let acc = m.total_mass_inverse() * unit;
    for (row, k) in [(0usize, 0usize), (1, 2), (2, 4), (4, 1), (5, 3), (6, 5)] {
        assert!(
            (b[(row, 3)] - acc[k]).abs() < 1e-6 * acc.abs().max(),
            "B[{row}][thrust] = {} vs {}",
            b[(row, 3)],
            acc[k]
        );
    }
    assert!(b[(u, 3)] > 0.0 && b[(q, 3)] > 0.0);
}

#[test]
fn a_steady_wind_enters_the_linear_model_as_the_closed_form_says() {
    // Tail wind W = 5 m/s from the south (blowing north, NED (5, 0, 0)), heading north, level trim
    // at the same airspeed: the trim is the still-air one moved by the wind (Galilean), and in the
    // linear model the velocity columns are unchanged, while pitching the ship tilts the wind in
    // body axes, wind_b = (W cos th, 0, W sin th), so the air-relative velocity changes by
    // -d(wind_b)/d(theta) = (W sin th, 0, -W cos th) per radian:
    //   A_wind[:, theta] = A_still[:, theta] + W sin(th) A[:, u] - W cos(th) A[:, w]
    // on the acceleration rows (the kinematic rows are unchanged). Tolerance 1e-6 of the largest
    // entry of A (the step test's bound).
    let still = common::skyship();
    let mut s = common::skyship_spec();
    s.environment.wind_ned_m_s = [5.0, 0.0, 0.0];
    let windy = Model::new(&s).unwrap();
    let t0 = trim::trim(&still, &TrimRequest::level(&still, 12.86)).unwrap();
    let t1 = trim::trim(&windy, &TrimRequest::level(&windy, 12.86)).unwrap();
    assert!(
        (t0.theta_rad - t1.theta_rad).abs() < 1e-9 && (t0.alpha_rad - t1.alpha_rad).abs() < 1e-9
    );
    assert!((t1.inputs.thrust_n - t0.inputs.thrust_n).abs() < 1e-5 * t0.inputs.thrust_n);
    let th = t1.theta_rad;
    let ground = t1.state.attitude.transform_vector(&t1.state.velocity_m_s);
    let air = t0.state.attitude.transform_vector(&t0.state.velocity_m_s);
    assert!((ground - air - Vector3::new(5.0, 0.0, 0.0)).norm() < 1e-9);
    let a0 = linear::linearize(&still, &t0, linear::RELATIVE_STEP).a;
    let a1 = linear::linearize(&windy, &t1, linear::RELATIVE_STEP).a;
    let tol = 1e-6 * a0.abs().max();
    let (cu, cw, cth, cv) = (0, 1, 3, 4);
    for i in 0..8 {
        for j in [cu, cw, cv] {
            assert!((a1[(i, j)] - a0[(i, j)]).abs() < tol, "A[{i}][{j}]");
        }
        if i == 3 || i == 7 {
            continue;
        }
        let want = a0[(i, cth)] + 5.0 * th.sin() * a0[(i, cu)] - 5.0 * th.cos() * a0[(i, cw)];
        assert!(
            (a1[(i, cth)] - want).abs() < tol,
            "A[{i}][theta] = {} vs {want} (still air {})",
            a1[(i, cth)],
            a0[(i, cth)]
        );
    }
    assert!(
        (a1[(2, cth)] - a0[(2, cth)]).abs() > 100.0 * tol,
        "the wind term is exercised"
    );
}
