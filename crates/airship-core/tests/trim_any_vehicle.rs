//! Trim for any vehicle (bounded, robust, with named aids) and flights that start from a given
//! state rather than a trim.
mod common;

use airship_core::modes;
use airship_core::sim::{self, InputPlan, Integrator};
use airship_core::trim::{self, AidAxis, TrimRequest, TrimVar};
use airship_core::{Inputs, Model, State};
use nalgebra::{UnitQuaternion, Vector3};
use std::f64::consts::PI;

/// Every unknown of a trim inside its bounds, and no aid.
fn assert_within_controls(m: &Model, r: &trim::TrimResult, v: f64) {
    let t_max = trim::thrust_limit(m);
    assert!(
        r.inputs.thrust_n >= 0.0 && r.inputs.thrust_n <= t_max + 1e-9,
        "{v} m/s: thrust {}",
        r.inputs.thrust_n
    );
    for (c, x) in [
        (TrimVar::Elevator, r.inputs.elevator_rad),
        (TrimVar::Rudder, r.inputs.rudder_rad),
    ] {
        assert!(
            x.abs() <= trim::control_limit(m, c) + 1e-12,
            "{v} m/s: {c:?} {x}"
        );
    }
    assert_eq!(
        r.inputs.external,
        airship_core::Wrench::ZERO,
        "{v} m/s: no aid"
    );
    assert!(
        r.implausibility(m).is_none(),
        "{v} m/s: {:?}",
        r.implausibility(m)
    );
}

#[test]
fn skyship_trims_without_aids_from_hover_to_its_thrust_limited_top_speed() {
    // Regression: "no trim found" at 36-50 m/s although a trim exists (the unbounded solver wandered
    // to thrusts above the 14 kN limit). Bounded now: every speed from 0 to 53 m/s closes with the
    // controls within their limits and no aid; at 54 m/s the 14 kN are not enough (the constant
    // maximum thrust of the file is an estimate: see vehicles/skyship500.toml) and the failure names
    // the axial equation and the force_x aid that would close it.
    let m = common::skyship();
    for k in 0..=53 {
        let v = k as f64;
        let (r, extra) =
            trim::level_with_fallback(&m, v, None).unwrap_or_else(|e| panic!("{v} m/s: {e}"));
        assert!(
            extra.iter().all(|x| !matches!(x, TrimVar::Aid(_))),
            "{v} m/s: needed {extra:?}"
        );
        assert_within_controls(&m, &r, v);
        assert!(r.max_residual() < 1e-8);
    }
    let e = trim::trim(&m, &TrimRequest::level(&m, 54.0)).unwrap_err();
    assert_eq!(e.equation, "axial force (udot)");
    assert_eq!(e.closing_aid(), Some(AidAxis::ForceX));
    assert!((e.best.inputs.thrust_n - trim::thrust_limit(&m)).abs() < 1e-6);
    // With the fallback, the axial aid closes it and is named.
    let (r, extra) = trim::level_with_fallback(&m, 54.0, None).unwrap();
    assert!(extra.contains(&TrimVar::Aid(AidAxis::ForceX)), "{extra:?}");
    assert!(r.inputs.external.force.x > 0.0);
}

#[test]
fn trim_does_not_depend_on_the_start_or_the_sweep_range() {
    // The same trim at 40 m/s from the default start, from a start at the thrust limit, and inside
    // sweeps 0..45 and 30..45 m/s (continuation from different neighbours). 1e-9 rad: all close to
    // a residual below 1e-10 on a well-conditioned problem.
    let m = common::skyship();
    let alone = trim::trim(&m, &TrimRequest::level(&m, 40.0)).unwrap();
    let mut req = TrimRequest::level(&m, 40.0);
    req.inputs.thrust_n = trim::thrust_limit(&m);
    let far = trim::trim(&m, &req).unwrap();
    let wide = modes::sweep(&m, &(0..=45).map(|k| k as f64).collect::<Vec<_>>()).unwrap();
    let narrow = modes::sweep(&m, &[30.0, 35.0, 40.0, 45.0]).unwrap();
    let at40 =
        |s: &[modes::SpeedModes]| s.iter().find(|x| x.speed_m_s == 40.0).unwrap().trim.clone();
    for r in [far, at40(&wide), at40(&narrow)] {
        assert!((r.alpha_rad - alone.alpha_rad).abs() < 1e-9);
        assert!((r.inputs.elevator_rad - alone.inputs.elevator_rad).abs() < 1e-9);
        assert!((r.inputs.thrust_n - alone.inputs.thrust_n).abs() < 1e-5);
    }
}

#[test]
fn thrusterless_vehicles_trim_level_with_a_named_axial_aid_equal_to_their_drag() {
    // Regression: Lotte at 10 m/s "trimmed" at alpha = theta = 85 deg with 718 N and 3.6 kN m of
    // aids, the ellipsoid at -91.5 deg. A vehicle without thrust now trims level, near zero incidence,
    // with an axial aid. For the fore-aft symmetric, neutrally buoyant ellipsoid the trim is exactly
    // alpha = 0 and the aid is its axial drag, Eq. (23): 1/2 rho C_DH0 V^(2/3) u^2
    // (0.5 x 1.225 x 0.025 x 261.80^(2/3) x 100 = 62.7 N).
    let e = common::ellipsoid();
    let (r, _) = trim::level_with_fallback(&e, 10.0, None).unwrap();
    let drag = 0.5 * 1.225 * 0.025 * e.hull().volume_m3.powf(2.0 / 3.0) * 100.0;
    assert!(
        (r.inputs.external.force.x - drag).abs() < 1e-6 * drag,
        "{:?}",
        r.inputs.external
    );
    assert!(r.alpha_rad.abs() < 1e-6 && r.theta_rad.abs() < 1e-6);
    let l = common::lotte();
    for v in [2.0, 5.0, 10.0] {
        let (r, _) = trim::level_with_fallback(&l, v, None).unwrap();
        assert!(
            r.alpha_rad.abs() < 1f64.to_radians(),
            "{v}: alpha {}",
            r.alpha_rad.to_degrees()
        );
        assert!(r.implausibility(&l).is_none());
        assert!(
            r.inputs.external.force.x > 0.0,
            "{v}: the aid carries the drag"
        );
    }
}

#[test]
fn an_implausible_trim_is_named() {
    let m = common::lotte();
    let (mut r, _) = trim::level_with_fallback(&m, 10.0, None).unwrap();
    assert!(r.implausibility(&m).is_none());
    r.alpha_rad = 85f64.to_radians();
    let why = r
        .implausibility(&m)
        .expect("85 deg of incidence is implausible");
    assert!(why.contains("alpha") && why.contains("stall"), "{why}");
    r.alpha_rad = 0.0;
    r.theta_rad = 60f64.to_radians();
    assert!(r.implausibility(&m).unwrap().contains("pitch"));
}

#[test]
fn a_speed_that_cannot_be_trimmed_is_reported_and_the_sweep_goes_on() {
    // One bad point (NaN: no trim can close) must not abort the others.
    let m = common::skyship();
    let r = modes::sweep_partial(&m, &[10.0, f64::NAN, 20.0]);
    assert_eq!(r.speeds.len(), 2);
    assert_eq!(r.untrimmed.len(), 1);
    assert!(r.untrimmed[0].speed_m_s.is_nan());
    assert!(modes::sweep(&m, &[10.0, f64::NAN]).is_err());
    assert!(modes::sweep_partial(&m, &[]).speeds.is_empty());
}

#[test]
fn trim_controls_stay_within_their_limits_in_steady_turns() {
    // Regression: turn trims reported elevator 69 deg (beyond any flap's 30 deg). Every command
    // of a steady-turn trim lies within the range where some flap still responds.
    let m = common::skyship();
    let rud: Vec<f64> = (-6..=6).map(|k| (5.0 * k as f64).to_radians()).collect();
    for r in trim::steady_turn_sweep(&m, 12.86, &rud)
        .into_iter()
        .flatten()
    {
        assert!(r.inputs.elevator_rad.abs() <= trim::control_limit(&m, TrimVar::Elevator) + 1e-12);
        assert!(r.inputs.thrust_n >= 0.0 && r.inputs.thrust_n <= trim::thrust_limit(&m));
    }
}

// ---------------------------------------------------------------- Flights from a given state

fn still(m: &Model, s: &State, duration: f64, mut f: impl FnMut(f64, &State)) {
    let plan = InputPlan {
        base: Inputs::default(),
        signals: vec![],
        schedule: None,
        speed_hold: None,
    };
    sim::simulate(
        m,
        s,
        &plan,
        Integrator::Rk4 { step_s: 0.01 },
        duration,
        |t, s, _| {
            f(t, s);
            true
        },
    )
    .unwrap();
}

#[test]
fn released_from_a_small_roll_at_rest_the_ship_swings_at_the_pendulum_period() {
    // Closed form: a small roll oscillation at rest has the period 2 pi sqrt(I_eff / (m g z_G)),
    // with I_eff = 1 / [(M + M_A)^-1]_pp (the lateral coupling of the mass matrix included) and
    // m g z_G the gravity moment per radian (neutral buoyancy, CG z_G below the CV). Measured from
    // successive upward zero crossings of phi over 3 periods; 0.5 %: the crossings are interpolated
    // linearly between 0.01 s steps and the 1 deg amplitude leaves a sin(phi)/phi error of 5e-5.
    let m = common::ellipsoid();
    let i_eff = 1.0 / m.total_mass_inverse()[(3, 3)];
    let t_closed = 2.0 * PI * (i_eff / (m.mass_kg() * m.gravity_m_s2() * m.cg_m().z)).sqrt();
    let s0 = State {
        attitude: UnitQuaternion::from_euler_angles(1f64.to_radians(), 0.0, 0.0),
        ..State::rest()
    };
    let mut last = (0.0, 1.0);
    let mut ups = Vec::new();
    still(&m, &s0, 4.0 * t_closed, |t, s| {
        let phi = s.euler().0;
        if last.1 < 0.0 && phi >= 0.0 {
            ups.push(last.0 + (t - last.0) * (-last.1) / (phi - last.1));
        }
        last = (t, phi);
    });
    assert!(ups.len() >= 3, "{ups:?}");
    let period = (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64;
    assert!(
        (period - t_closed).abs() < 0.005 * t_closed,
        "{period} vs {t_closed}"
    );
}

#[test]
fn a_torque_free_axisymmetric_body_in_vacuum_precesses_at_the_closed_form_rate() {
    // Vacuum (rho = 0, g = 0), CG at the CV, I_yy = I_zz = I: Euler's equations give p constant and
    // (q, r) turning in body axes at Omega = (I - I_xx)/I p: q = q0 cos Omega t + r0 sin Omega t,
    // r = r0 cos Omega t - q0 sin Omega t, |(q, r)| constant. RK4 at 0.01 s over 30 s: 1e-8 rad/s.
    let mut s = common::ellipsoid_spec();
    s.environment.air_density_kg_m3 = Some(0.0);
    s.environment.gravity_m_s2 = 0.0;
    s.mass.as_mut().unwrap().cg_m = [0.0; 3];
    let m = Model::new(&s).unwrap();
    let (ixx, i) = (m.inertia_cv()[(0, 0)], m.inertia_cv()[(1, 1)]);
    assert_eq!(i, m.inertia_cv()[(2, 2)]);
    let (p, q0, r0) = (0.5, 0.1, -0.05);
    let s0 = State {
        omega_rad_s: Vector3::new(p, q0, r0),
        ..State::rest()
    };
    let omega = (i - ixx) / i * p;
    still(&m, &s0, 30.0, |t, s| {
        let (c, sn) = ((omega * t).cos(), (omega * t).sin());
        let w = s.omega_rad_s;
        assert!((w.x - p).abs() < 1e-8, "p at {t}");
        assert!((w.y - (q0 * c + r0 * sn)).abs() < 1e-8, "q at {t}");
        assert!((w.z - (r0 * c - q0 * sn)).abs() < 1e-8, "r at {t}");
    });
}

#[test]
fn lotte_released_at_10_m_s_decelerates_and_stays_finite() {
    // No thrust: the axial drag only takes speed away, and the flight stays finite and upright.
    let m = common::lotte();
    let s0 = State {
        velocity_m_s: Vector3::new(10.0, 0.0, 0.0),
        ..State::rest()
    };
    let mut prev = f64::INFINITY;
    still(&m, &s0, 120.0, |_, s| {
        assert!(s.is_finite());
        let v = s.velocity_m_s.norm();
        assert!(v <= prev + 1e-9, "speed rose: {v} after {prev}");
        prev = v;
        let (phi, theta, _) = s.euler();
        assert!(phi.abs() < 0.1 && theta.abs() < 0.1);
    });
    assert!(prev < 5.0, "after 120 s: {prev} m/s");
}
