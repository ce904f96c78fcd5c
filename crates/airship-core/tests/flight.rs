//! Trim, integrators and time simulation against closed forms and conservation laws.
mod common;

use airship_core::sim::{self, InputPlan, Integrator, Shape, Signal, SpeedHold};
use airship_core::trim::{self, TrimRequest};
use airship_core::{Model, State};
use nalgebra::{UnitQuaternion, Vector3};
use std::f64::consts::PI;

fn neutral(mut s: airship_core::VehicleSpec) -> Model {
    let v = Model::new(&s).unwrap().hull().volume_m3;
    s.mass.as_mut().unwrap().total_kg = s.environment.air_density_kg_m3.unwrap() * v;
    Model::new(&s).unwrap()
}

#[test]
fn neutrally_buoyant_ship_at_rest_stays_at_rest_for_an_hour() {
    let m = neutral(common::skyship_spec());
    let (last, st) = sim::fly(
        &m,
        &State::rest(),
        &InputPlan::default(),
        Integrator::Rk4 { step_s: 0.1 },
        3600.0,
    )
    .unwrap();
    assert_eq!(st.steps, 36000);
    // Equilibrium: weight m g and buoyancy rho g V cancel to floating-point rounding (one ulp of
    // 6e4 N is 7e-12 N), which can move the ship at most ~1e-8 m in an hour; 1e-6 m is the bound.
    assert!(
        last.position_ned_m.norm() < 1e-6 && last.velocity_m_s.norm() < 1e-9,
        "{last:?}"
    );
    assert!(last.attitude.angle() < 1e-12);
}

#[test]
fn pitch_pendulum_period_matches_the_mass_matrix_closed_form() {
    // At zero speed, released from a small pitch angle, the CG-below-CV pendulum is the linear system
    // (M + M_A) xdot = -K x with the only stiffness K_theta = m g z_g. Surge and heave (coupled to
    // pitch by m z_g and the fins' m35) are free, so the effective inertia is 1 / [(M + M_A)^-1]_qq
    // and T = 2 pi sqrt(I_eff / (m g z_g)).
    // The rigid-body part by hand from vehicles/skyship500.toml (not from the model): CG 5.18 m
    // below the CV, I_yy = 850,900 kg m^2 about the CG, so I_yy,CV = I_yy + m z_g^2 (parallel axes)
    // and M[u][q] = m z_g (Eq. 2); the added mass M_A is the model's (pinned by the added-mass tests).
    let m = neutral(common::skyship_spec());
    let (mass, zg) = (m.mass_kg(), 5.18);
    let a = &m.added_mass();
    let ix = [0usize, 2, 4];
    let mut lon = nalgebra::Matrix3::from_fn(|r, c| a[(ix[r], ix[c])]);
    lon[(0, 0)] += mass;
    lon[(1, 1)] += mass;
    lon[(2, 2)] += 850900.0 + mass * zg * zg;
    lon[(0, 2)] += mass * zg;
    lon[(2, 0)] += mass * zg;
    let i_eff = 1.0 / lon.try_inverse().unwrap()[(2, 2)];
    let period = 2.0 * std::f64::consts::PI * (i_eff / (mass * 9.80665 * zg)).sqrt();
    let theta0 = 1.0_f64.to_radians();
    let s0 = State {
        attitude: UnitQuaternion::from_euler_angles(0.0, theta0, 0.0),
        ..State::rest()
    };
    let mut crossings = Vec::new();
    let mut prev = (0.0, theta0);
    sim::simulate(
        &m,
        &s0,
        &InputPlan::default(),
        Integrator::Rk4 { step_s: 0.01 },
        4.2 * period,
        |t, s, _| {
            let th = s.euler().1;
            if prev.1 > 0.0 && th <= 0.0 || prev.1 < 0.0 && th >= 0.0 {
                crossings.push(prev.0 + (t - prev.0) * prev.1 / (prev.1 - th));
            }
            prev = (t, th);
            true
        },
    )
    .unwrap();
    assert!(crossings.len() >= 8, "{crossings:?}");
    let measured = (crossings[7] - crossings[1]) / 3.0;
    // 0.5 %: the aerodynamic terms are quadratic in the tiny velocities and shift the period far less.
    assert!(
        (measured - period).abs() / period < 5e-3,
        "measured {measured} s, closed form {period} s"
    );
}

fn vacuum() -> Model {
    let mut s = common::skyship_spec();
    s.environment.air_density_kg_m3 = Some(0.0);
    s.environment.gravity_m_s2 = 0.0;
    s.mass.as_mut().unwrap().cg_m = [0.4, -0.2, 3.0];
    s.mass.as_mut().unwrap().inertia_kg_m2.ixz = -20000.0;
    Model::new(&s).unwrap()
}

/// Kinetic energy, linear and angular momentum (NED, about the NED origin) from the vacuum
/// vehicle's numbers by hand, not from the model: mass 6,309 kg, CG r_g = (0.4, -0.2, 3.0) m from
/// the CV, inertia about the CG from vehicles/skyship500.toml with I_xz = -20,000 kg m^2
/// (J_xz = -I_xz). Koenig: T = m |v_G|^2 / 2 + w.J_G w / 2 with v_G = v + w x r_g; p = m v_G;
/// h_CV = J_G w + r_g x p.
fn energy_momentum(_m: &Model, s: &State) -> (f64, Vector3<f64>, Vector3<f64>) {
    let v = s.velocity_m_s;
    let w = s.omega_rad_s;
    let mass = 6309.0;
    let rg = Vector3::new(0.4, -0.2, 3.0);
    let jg = nalgebra::Matrix3::new(
        275201.0, 0.0, 20000.0, 0.0, 850900.0, 0.0, 20000.0, 0.0, 649699.0,
    );
    let vg = v + w.cross(&rg);
    let ke = 0.5 * mass * vg.norm_squared() + 0.5 * w.dot(&(jg * w));
    let p_body = mass * vg;
    let h_cv = jg * w + rg.cross(&p_body);
    let p = s.attitude.transform_vector(&p_body);
    let l = s.position_ned_m.cross(&p) + s.attitude.transform_vector(&h_cv);
    (ke, p, l)
}

fn tumbling() -> State {
    State {
        velocity_m_s: Vector3::new(3.0, -1.0, 0.5),
        omega_rad_s: Vector3::new(0.3, 0.8, -0.2),
        attitude: UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3),
        position_ned_m: Vector3::new(1.0, 2.0, -3.0),
    }
}

#[test]
fn vacuum_body_conserves_energy_and_momentum() {
    let m = vacuum();
    let s0 = tumbling();
    let (e0, p0, l0) = energy_momentum(&m, &s0);
    let drift = |h: f64| {
        let (last, _) = sim::fly(
            &m,
            &s0,
            &InputPlan::default(),
            Integrator::Rk4 { step_s: h },
            60.0,
        )
        .unwrap();
        let (e, p, l) = energy_momentum(&m, &last);
        (
            ((e - e0) / e0).abs(),
            (p - p0).norm() / p0.norm(),
            (l - l0).norm() / l0.norm(),
        )
    };
    let (de, dp, dl) = drift(0.005);
    // RK4 at 5 ms on a body tumbling at ~0.9 rad/s for 60 s: measured drifts are ~1e-9; the bound is
    // 1e-8, and halving the step must cut the angular-momentum drift by more than 10x (it is
    // truncation error of a 4th-order method, not a modelling error, which would not shrink).
    assert!(de < 1e-8, "energy drift {de}");
    assert!(dp < 1e-8, "momentum drift {dp}");
    assert!(dl < 1e-8, "angular momentum drift {dl}");
    let (_, _, dl2) = drift(0.0025);
    assert!(dl2 < dl / 10.0, "{dl} -> {dl2}");
}

#[test]
fn rk4_error_shrinks_sixteen_fold_when_the_step_halves() {
    let m = vacuum();
    let s0 = tumbling();
    let run = |h: f64| {
        let (last, _) = sim::fly(
            &m,
            &s0,
            &InputPlan::default(),
            Integrator::Rk4 { step_s: h },
            10.0,
        )
        .unwrap();
        sim::to_vector(&last)
    };
    let reference = run(0.0125);
    let e1 = (run(0.2) - reference).norm();
    let e2 = (run(0.1) - reference).norm();
    let ratio = e1 / e2;
    // Fourth order: 2^4 = 16; 13..19 allows the reference's own error and higher-order terms.
    assert!((13.0..19.0).contains(&ratio), "error ratio {ratio}");
}

#[test]
fn adaptive_integrator_matches_rk4_in_flight() {
    let m = common::skyship();
    let tr = trim::trim(&m, &TrimRequest::level(&m, 12.86)).unwrap();
    let plan = InputPlan {
        base: tr.inputs,
        signals: vec![Signal {
            command: sim::Command::Elevator,
            shape: Shape::Ramp {
                start_s: 1.0,
                end_s: 3.0,
                value: 0.1,
            },
        }],
        ..Default::default()
    };
    let run = |i: Integrator| {
        let (last, _) = sim::fly(&m, &tr.state, &plan, i, 30.0).unwrap();
        (sim::to_vector(&last), last)
    };
    let (a, _) = run(Integrator::Rk4 { step_s: 0.01 });
    let (b, _) = run(Integrator::Adaptive {
        rtol: 1e-9,
        atol: 1e-9,
        max_step_s: 1.0,
    });
    let scale = a.abs().add_scalar(1.0);
    let rel = (a - b).component_div(&scale).abs().max();
    assert!(rel < 1e-6, "relative difference {rel}");
}

#[test]
fn trim_closes_at_hover_and_in_forward_flight_and_holds_for_100_s() {
    let m = common::skyship();
    for v in [0.0, 5.0, 12.86, 25.0] {
        let r =
            trim::trim(&m, &TrimRequest::level(&m, v)).unwrap_or_else(|e| panic!("{v} m/s: {e}"));
        assert!(r.max_residual() < 1e-8, "{v}: {:?}", r.residual);
        let air = r.state.velocity_m_s - m.wind_body(&r.state);
        assert!((air.norm() - v).abs() < 1e-12);
        let (last, _) = sim::fly(
            &m,
            &r.state,
            &InputPlan {
                base: r.inputs,
                ..Default::default()
            },
            Integrator::Rk4 { step_s: 0.01 },
            100.0,
        )
        .unwrap();
        // Held for 100 s: velocity within 1e-4 m/s and attitude within 1e-4 rad of the trim.
        assert!(
            (last.velocity_m_s - r.state.velocity_m_s).norm() < 1e-4,
            "{v}: {:?}",
            last.velocity_m_s
        );
        assert!(last.omega_rad_s.norm() < 1e-5, "{v}");
        assert!(
            (last.attitude.inverse() * r.state.attitude).angle() < 1e-4,
            "{v}"
        );
    }
}

#[test]
fn trim_fails_clearly_when_the_controls_cannot_hold_the_ship() {
    // 500 kg heavy with no thrusters at 5 m/s: nothing can carry 4.9 kN, the normal-force or
    // pitching equation must be named; with explicit aids the trim closes and reports them.
    let mut s = common::skyship_spec();
    s.mass.as_mut().unwrap().total_kg += 500.0;
    s.thrusters.clear();
    let m = Model::new(&s).unwrap();
    let e = trim::trim(&m, &TrimRequest::level(&m, 0.0)).unwrap_err();
    // Regression (the old check accepted any equation: the message always says "equation" and
    // "does not close"). The heaviness is vertical whatever the attitude; the trim can only tilt
    // it, and the residual is smallest along the heave axis, whose effective mass m + m33 is the
    // largest, so the normal-force equation is the one left open, by 500 g / (m + m33) over g.
    assert_eq!(e.equation, "normal force (wdot)", "{e}");
    assert!(
        e.to_string()
            .contains("the normal force (wdot) equation does not close"),
        "{e}"
    );
    let want = 500.0 / (m.mass_kg() + m.added_mass()[(2, 2)]);
    assert!(
        (e.residual - want).abs() < 0.02 * want,
        "{} vs {want}",
        e.residual
    );
    let mut req = TrimRequest::level(&m, 0.0);
    req.free = vec![
        trim::TrimVar::Theta,
        trim::TrimVar::Phi,
        trim::TrimVar::Aid(trim::AidAxis::ForceZ),
        trim::TrimVar::Aid(trim::AidAxis::ForceX),
    ];
    let r = trim::trim(&m, &req).unwrap();
    // The aid carries the heaviness: 500 kg x g (plus the profile's sub-kg heaviness).
    let want = -(m.mass_kg() - m.displaced_air_kg()) * m.gravity_m_s2();
    assert!(
        (r.inputs.external.force.z - want).abs() < 1e-6 * want.abs(),
        "{:?}",
        r.inputs.external
    );
}

#[test]
fn steady_turn_yaw_rate_is_antisymmetric_and_grows_with_rudder() {
    let m = common::skyship();
    let rudders: Vec<f64> = (-6..=6).map(|i| (5.0 * i as f64).to_radians()).collect();
    let res: Vec<_> = trim::steady_turn_sweep(&m, 12.86, &rudders)
        .into_iter()
        .map(|r| r.unwrap())
        .collect();
    let yaw: Vec<f64> = res.iter().map(|r| r.turn_rate_rad_s).collect();
    for i in 0..13 {
        assert!(
            (yaw[i] + yaw[12 - i]).abs() < 1e-8,
            "antisymmetric at {i}: {yaw:?}"
        );
        assert!(res[i].max_residual() < 1e-8);
    }
    // Positive rudder (trailing edge left) turns the nose left: negative yaw rate, growing with it.
    for i in 6..12 {
        assert!(yaw[i + 1] < yaw[i], "{yaw:?}");
    }
    // Nonlinear: the gain per degree falls once fins approach stall (the paper's Fig. 16 shape).
    let gain_small = (yaw[7] - yaw[6]).abs();
    let gain_large = (yaw[12] - yaw[11]).abs();
    assert!(gain_large < gain_small);
}

#[test]
fn speed_hold_returns_to_the_target_speed() {
    let m = common::skyship();
    let tr = trim::trim(&m, &TrimRequest::level(&m, 12.86)).unwrap();
    let plan = InputPlan {
        base: tr.inputs,
        signals: vec![Signal {
            command: sim::Command::Rudder,
            shape: Shape::Step {
                start_s: 1.0,
                value: 0.1,
            },
        }],
        speed_hold: Some(SpeedHold {
            target_m_s: 12.86,
            gain_n_per_m_s: 3000.0,
        }),
        ..Default::default()
    };
    let (last, _) = sim::fly(
        &m,
        &tr.state,
        &plan,
        Integrator::Rk4 { step_s: 0.02 },
        200.0,
    )
    .unwrap();
    let v = (last.velocity_m_s - m.wind_body(&last)).norm();
    assert!(last.omega_rad_s.z < -0.05, "turning left");
    // The proportional law's exact steady state (replaces a +-1.5 m/s band). The flight settles
    // into a steady helix (derivative < 1e-6): the elevator stays at its level trim, so the
    // flight path is free to tilt. The trim, solved independently at the settled airspeed v and
    // flight-path angle with the flown elevator and rudder, gives the thrust that holds it; the law
    // commands T0 + K (target - v), and the two must agree. Tolerance 1e-3 N of the ~1.2 kN offset
    // (the trim closes to 1e-10 g (m + m_A) ~ 1e-5 N; the flight has settled to ~1e-8 m/s^2).
    let d = m.derivative(&last, &plan.at(&m, 200.0, &last));
    assert!(d.velocity.norm() + d.omega.norm() < 1e-6, "settled: {d:?}");
    let ned = last
        .attitude
        .transform_vector(&(last.velocity_m_s - m.wind_body(&last)));
    let gamma = (-ned.z / v).asin();
    let req = TrimRequest {
        speed_m_s: v,
        climb_rad: gamma,
        turn_rate_rad_s: last.omega_rad_s.z,
        inputs: airship_core::Inputs {
            rudder_rad: tr.inputs.rudder_rad + 0.1,
            ..tr.inputs
        },
        free: vec![
            trim::TrimVar::Alpha,
            trim::TrimVar::Beta,
            trim::TrimVar::Theta,
            trim::TrimVar::Phi,
            trim::TrimVar::Thrust,
            trim::TrimVar::TurnRate,
        ],
        params: Default::default(),
    };
    let helix = trim::trim(&m, &req).unwrap();
    let thrust_cmd = tr.inputs.thrust_n + 3000.0 * (12.86 - v);
    assert!(
        (helix.inputs.thrust_n - thrust_cmd).abs() < 1e-3,
        "the settled helix needs {} N at {v} m/s, the hold commands {thrust_cmd} N",
        helix.inputs.thrust_n
    );
    assert!((v - 12.86).abs() > 0.1, "the offset is real: {v}");
}

#[test]
fn schedules_and_signals_shape_the_inputs() {
    let sch = sim::Schedule {
        time_s: vec![0.0, 10.0],
        columns: vec![(sim::Command::Elevator, vec![0.0, 1.0])],
    };
    let plan = InputPlan {
        schedule: Some(sch),
        ..Default::default()
    };
    let m = common::ellipsoid();
    assert!((plan.at(&m, 2.5, &State::rest()).elevator_rad - 0.25).abs() < 1e-15);
    assert_eq!(plan.at(&m, 20.0, &State::rest()).elevator_rad, 1.0);
    let d = Shape::Doublet {
        start_s: 1.0,
        half_period_s: 2.0,
        amplitude: 0.1,
    };
    assert_eq!(
        (d.value(0.5), d.value(1.5), d.value(3.5), d.value(5.5)),
        (0.0, 0.1, -0.1, 0.0)
    );
    let s = Shape::SineSweep {
        start_s: 0.0,
        end_s: 10.0,
        f0_hz: 0.1,
        f1_hz: 0.1,
        amplitude: 2.0,
    };
    assert!(
        (s.value(2.5) - 2.0).abs() < 1e-12,
        "quarter period of 0.1 Hz"
    );
}

#[test]
fn ramp_chirp_and_multi_column_schedules_have_their_shapes() {
    // Ramp: 0 before the start, linear to the value at the end, held after.
    let r = Shape::Ramp {
        start_s: 2.0,
        end_s: 6.0,
        value: 0.4,
    };
    for (t, want) in [
        (0.0, 0.0),
        (2.0, 0.0),
        (3.0, 0.1),
        (4.0, 0.2),
        (6.0, 0.4),
        (9.0, 0.4),
    ] {
        assert!(
            (r.value(t) - want).abs() < 1e-15,
            "ramp at {t}: {}",
            r.value(t)
        );
    }
    // Linear chirp f0 -> f1 over T: the phase is 2 pi (f0 tau + (f1 - f0) tau^2 / (2 T)), so the
    // n-th zero is at tau_n = (-f0 + sqrt(f0^2 + k n)) / k (k = (f1 - f0)/T) and the crests lie
    // half-way in phase; near the end the crests are 1/f1 apart. 0.2 -> 2 Hz over 10 s.
    let (f0, f1, big_t, amp) = (0.2, 2.0, 10.0, 1.5);
    let c = Shape::SineSweep {
        start_s: 1.0,
        end_s: 1.0 + big_t,
        f0_hz: f0,
        f1_hz: f1,
        amplitude: amp,
    };
    let k = (f1 - f0) / big_t;
    let at_phase = |cycles: f64| (-f0 + (f0 * f0 + 2.0 * k * cycles).sqrt()) / k;
    let mut n = 1.0;
    while at_phase(n / 2.0) < big_t {
        let tz = at_phase(n / 2.0);
        assert!(c.value(1.0 + tz).abs() < 1e-9, "zero {n} at {tz}");
        let tc = at_phase(n / 2.0 - 0.25);
        assert!(
            (c.value(1.0 + tc).abs() - amp).abs() < 1e-9,
            "crest at {tc}"
        );
        n += 1.0;
    }
    assert!(n > 20.0, "about (f0 + f1) T = 22 half-cycles: {n}");
    // The last whole cycle, between tau_a and tau_b: for a linear chirp exactly
    // (tau_b - tau_a) (f0 + k (tau_a + tau_b)/2) = 1, here with a mean frequency near f1.
    let cycles = ((f0 + f1) / 2.0 * big_t).floor();
    let (ta, tb) = (at_phase(cycles - 1.0), at_phase(cycles));
    assert!(((tb - ta) * (f0 + k * (ta + tb) / 2.0) - 1.0).abs() < 1e-12);
    assert!(f0 + k * (ta + tb) / 2.0 > 0.9 * f1);
    for tau in [ta, 0.5 * (ta + tb), tb] {
        let want = amp * (2.0 * PI * (f0 * tau + 0.5 * k * tau * tau)).sin();
        assert!((c.value(1.0 + tau) - want).abs() < 1e-9);
    }
    assert_eq!((c.value(0.5), c.value(11.5)), (0.0, 0.0));
    // A schedule with several columns interpolates each (and adds it to the base inputs).
    let sch = sim::Schedule {
        time_s: vec![0.0, 2.0, 4.0],
        columns: vec![
            (sim::Command::Elevator, vec![0.0, 0.2, 0.2]),
            (sim::Command::Rudder, vec![0.1, -0.1, 0.3]),
            (sim::Command::Thrust, vec![100.0, 300.0, 0.0]),
        ],
    };
    let plan = InputPlan {
        base: airship_core::Inputs {
            thrust_n: 50.0,
            ..Default::default()
        },
        schedule: Some(sch),
        ..Default::default()
    };
    let m = common::ellipsoid();
    let u = plan.at(&m, 3.0, &State::rest());
    assert!((u.elevator_rad - 0.2).abs() < 1e-15);
    assert!((u.rudder_rad - 0.1).abs() < 1e-15);
    assert!((u.thrust_n - 200.0).abs() < 1e-12);
    let u = plan.at(&m, 1.0, &State::rest());
    assert!((u.elevator_rad - 0.1).abs() < 1e-15 && u.rudder_rad.abs() < 1e-15);
    assert!((u.thrust_n - 250.0).abs() < 1e-12);
}

#[test]
fn turn_trim_at_a_given_rate_inverts_the_rudder_sweep() {
    // Two routes to the same steady turn: fix the rudder and solve for the rate, or fix the rate
    // and solve for the rudder. They must agree (to the trim tolerance).
    let m = common::skyship();
    let sweep = trim::steady_turn_sweep(&m, 12.86, &[8f64.to_radians()])
        .remove(0)
        .unwrap();
    let mut req = TrimRequest::level(&m, 12.86);
    req.turn_rate_rad_s = sweep.turn_rate_rad_s;
    let r = trim::trim(&m, &req).unwrap();
    assert!(
        (r.inputs.rudder_rad - 8f64.to_radians()).abs() < 1e-7,
        "{}",
        r.inputs.rudder_rad.to_degrees()
    );
    assert!((r.phi_rad - sweep.phi_rad).abs() < 1e-7);
}

#[test]
fn steady_wind_is_galilean() {
    // A uniform steady wind only moves the frame: flying the same manoeuvre in wind W from the same
    // air-relative state must give the same air-relative motion, and positions that differ by W t.
    // This exercises the air-relative aerodynamics and the added-mass wind term together.
    let still = common::skyship();
    let mut spec = common::skyship_spec();
    let w_ned = Vector3::new(5.0, -3.0, 0.5);
    spec.environment.wind_ned_m_s = [w_ned.x, w_ned.y, w_ned.z];
    let windy = Model::new(&spec).unwrap();
    let tr = trim::trim(&still, &TrimRequest::level(&still, 12.86)).unwrap();
    let plan = InputPlan {
        base: tr.inputs,
        signals: vec![Signal {
            command: sim::Command::Rudder,
            shape: Shape::Step {
                start_s: 1.0,
                value: 0.2,
            },
        }],
        ..Default::default()
    };
    let s0 = tr.state;
    let s0w = State {
        velocity_m_s: s0.velocity_m_s + s0.attitude.inverse_transform_vector(&w_ned),
        ..s0
    };
    let t = 40.0;
    let (a, _) = sim::fly(&still, &s0, &plan, Integrator::Rk4 { step_s: 0.01 }, t).unwrap();
    let (b, _) = sim::fly(&windy, &s0w, &plan, Integrator::Rk4 { step_s: 0.01 }, t).unwrap();
    let air_b = b.velocity_m_s - b.attitude.inverse_transform_vector(&w_ned);
    // 1e-9: both runs integrate the same equations up to rounding; the yaw turned by ~100 deg.
    assert!(
        (air_b - a.velocity_m_s).norm() < 1e-9,
        "{} vs {}",
        air_b,
        a.velocity_m_s
    );
    assert!((b.omega_rad_s - a.omega_rad_s).norm() < 1e-10);
    assert!((b.position_ned_m - a.position_ned_m - w_ned * t).norm() < 1e-7);
    assert!(a.euler().2.abs() > 0.5, "the ship turned");
}

#[test]
fn integrators_see_exactly_the_planned_inputs() {
    // The integrators reuse inputs over the intervals where a plan of steps and doublets is
    // constant (and at repeated times otherwise). Every step's inputs must still equal the plan's
    // value at that time, at and around each edge, for both integrators and for a plan that
    // changes continuously (ramp) as well.
    let m = common::skyship();
    let tr = trim::trim(&m, &TrimRequest::level(&m, 12.86)).unwrap();
    let sig = |command, shape| Signal { command, shape };
    let stepped = InputPlan {
        base: tr.inputs,
        signals: vec![
            sig(
                sim::Command::Rudder,
                Shape::Step {
                    start_s: 0.35,
                    value: 0.05,
                },
            ),
            sig(
                sim::Command::Elevator,
                Shape::Doublet {
                    start_s: 0.5,
                    half_period_s: 0.25,
                    amplitude: 0.1,
                },
            ),
        ],
        ..Default::default()
    };
    let edges = stepped.constant_interval(0.6).unwrap();
    assert_eq!(edges, (0.5, 0.75));
    assert_eq!(
        stepped.constant_interval(0.1).unwrap(),
        (f64::NEG_INFINITY, 0.35)
    );
    assert_eq!(
        stepped.constant_interval(2.0).unwrap(),
        (1.0, f64::INFINITY)
    );
    let mut ramped = stepped.clone();
    ramped.signals.push(sig(
        sim::Command::Thrust,
        Shape::Ramp {
            start_s: 0.2,
            end_s: 0.9,
            value: 500.0,
        },
    ));
    assert!(ramped.constant_interval(0.6).is_none());
    for plan in [&stepped, &ramped] {
        for integ in [
            Integrator::Rk4 { step_s: 0.05 },
            Integrator::Adaptive {
                rtol: 1e-8,
                atol: 1e-8,
                max_step_s: 0.05,
            },
        ] {
            let mut n = 0;
            sim::simulate(&m, &tr.state, plan, integ, 1.5, |t, s, u| {
                assert_eq!(*u, plan.at(&m, t, s), "t = {t}");
                n += 1;
                true
            })
            .unwrap();
            assert!(n > 25);
        }
    }
}

#[test]
fn steady_turn_trim_flown_for_100_s_stays_steady() {
    // A steady turn (rudder 8 deg at 25 kt, turn rate solved) is an equilibrium of the body-axis
    // equations: flown for 100 s with RK4 at 10 ms, the body velocities and rates must stay at the
    // trim values (1e-4 m/s, 1e-6 rad/s), the bank angle too, and the heading must advance by
    // r_turn x 100 s. Tolerances: the trim closes to 1e-10 (scaled), so a 1e-9 m/s^2 residual
    // acceleration drifts ~1e-7 m/s in 100 s; 1e-4 leaves room for the slow modes' response to it.
    let m = common::skyship();
    let tr = trim::steady_turn_sweep(&m, 12.86, &[8f64.to_radians()])
        .remove(0)
        .unwrap();
    let plan = InputPlan {
        base: tr.inputs,
        ..Default::default()
    };
    let (last, _) = sim::fly(
        &m,
        &tr.state,
        &plan,
        Integrator::Rk4 { step_s: 0.01 },
        100.0,
    )
    .unwrap();
    assert!(
        (last.velocity_m_s - tr.state.velocity_m_s).norm() < 1e-4,
        "{:?} vs {:?}",
        last.velocity_m_s,
        tr.state.velocity_m_s
    );
    assert!((last.omega_rad_s - tr.state.omega_rad_s).norm() < 1e-6);
    let (phi, theta, psi) = last.euler();
    assert!((phi - tr.phi_rad).abs() < 1e-5 && (theta - tr.theta_rad).abs() < 1e-5);
    let turned = tr.turn_rate_rad_s * 100.0;
    let d = (psi - turned + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
        - std::f64::consts::PI;
    assert!(d.abs() < 1e-4, "heading {psi} vs {turned}");
    assert!(tr.turn_rate_rad_s.abs() > 0.01, "a real turn");
}

#[test]
fn climb_trim_flies_the_requested_flight_path() {
    // --climb: the air-relative velocity climbs at gamma (3 deg at 25 kt: a 5 deg climb at 10 m/s
    // needs more nose-up moment against the CG-below-CV pendulum than the elevator has, and the trim
    // rightly fails there). With beta = phi = 0 the flight-path angle
    // is theta - alpha, and the NED climb rate -d(down)/dt is V sin gamma; flown for 60 s the
    // altitude gained is V sin(gamma) 60 s (1e-3 m: the trim's hold as above).
    let m = common::skyship();
    let gamma = 3f64.to_radians();
    let mut req = TrimRequest::level(&m, 12.86);
    req.climb_rad = gamma;
    let r = trim::trim(&m, &req).unwrap();
    assert!(r.max_residual() < 1e-8);
    assert!((r.theta_rad - r.alpha_rad - gamma).abs() < 1e-9, "{r:?}");
    assert!(r.beta_rad.abs() < 1e-9 && r.phi_rad.abs() < 1e-9);
    let ned = r.state.attitude.transform_vector(&r.state.velocity_m_s);
    assert!((-ned.z - 12.86 * gamma.sin()).abs() < 1e-9);
    let plan = InputPlan {
        base: r.inputs,
        ..Default::default()
    };
    let (last, _) = sim::fly(&m, &r.state, &plan, Integrator::Rk4 { step_s: 0.01 }, 60.0).unwrap();
    let climbed = -last.position_ned_m.z;
    assert!(
        (climbed - 60.0 * 12.86 * gamma.sin()).abs() < 1e-3,
        "{climbed} m vs {}",
        60.0 * 12.86 * gamma.sin()
    );
}

/// A body spinning steadily about its principal x axis in vacuum: v = 0, w = (p, 0, 0) constant,
/// and the quaternion obeys the linear ODE qdot = q (x) (0, w)/2, whose exact solution is
/// q(t) = q0 (x) (cos(p t/2), sin(p t/2), 0, 0): x' = A x with eigenvalues +-i p/2.
fn spin_error(p: f64, tol: f64, duration: f64) -> (f64, sim::SimStats) {
    let mut s = common::skyship_spec();
    s.environment.air_density_kg_m3 = Some(0.0);
    s.environment.gravity_m_s2 = 0.0;
    s.mass.as_mut().unwrap().cg_m = [0.0; 3];
    let m = Model::new(&s).unwrap();
    let q0 = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
    let s0 = State {
        omega_rad_s: Vector3::new(p, 0.0, 0.0),
        attitude: q0,
        ..State::rest()
    };
    let (last, st) = sim::fly(
        &m,
        &s0,
        &InputPlan::default(),
        Integrator::Adaptive {
            rtol: tol,
            atol: tol,
            max_step_s: 10.0,
        },
        duration,
    )
    .unwrap();
    let exact = q0 * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), p * duration);
    let err = (last.attitude.quaternion().coords - exact.quaternion().coords).norm();
    (err, st)
}

#[test]
fn dormand_prince_error_scales_with_the_tolerance_and_rejects_steps() {
    // On x' = A x (the spin above) the global error of an error-per-step controlled 5(4) pair grows
    // with the tolerance like tol^(5/5)..tol^(5/4)x(log): over three decades of tolerance the error
    // must shrink by between 10^2.5 and 10^4 and stay within 1000 tol (measured ~30 tol). A first
    // step of 10 ms at p = 40 rad/s turns the body 0.2 rad, far beyond a 1e-10 tolerance, so steps
    // are rejected and the run is still accurate.
    let (e6, s6) = spin_error(2.0, 1e-6, 20.0);
    let (e9, s9) = spin_error(2.0, 1e-9, 20.0);
    assert!(e6 < 1e-3 && e9 < 1e-6, "{e6} {e9}");
    let ratio = e6 / e9;
    assert!(
        (10f64.powf(2.5)..1e4).contains(&ratio),
        "error ratio {ratio} ({e6} / {e9})"
    );
    assert!(s9.steps > 3 * s6.steps, "{} vs {}", s9.steps, s6.steps);
    let (e, st) = spin_error(40.0, 1e-10, 2.0);
    assert!(st.rejected > 0, "{st:?}");
    assert!(e < 1e-7, "{e}");
}
