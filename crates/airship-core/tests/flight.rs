//! Trim, integrators and time simulation against closed forms and conservation laws.
mod common;

use airship_core::sim::{self, InputPlan, Integrator, Shape, Signal, SpeedHold};
use airship_core::trim::{self, TrimRequest};
use airship_core::{Model, State};
use nalgebra::{UnitQuaternion, Vector3};

fn neutral(mut s: airship_core::VehicleSpec) -> Model {
    let v = Model::new(&s).unwrap().hull.volume_m3;
    s.mass.total_kg = s.environment.air_density_kg_m3 * v;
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
    let m = neutral(common::skyship_spec());
    let zg = m.cg_m.z;
    let i_eff = 1.0 / m.total_mass_inverse[(4, 4)];
    let period = 2.0 * std::f64::consts::PI * (i_eff / (m.mass_kg * m.g * zg)).sqrt();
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
    s.environment.air_density_kg_m3 = 0.0;
    s.environment.gravity_m_s2 = 0.0;
    s.mass.cg_m = [0.4, -0.2, 3.0];
    s.mass.inertia_kg_m2.ixz = -20000.0;
    Model::new(&s).unwrap()
}

fn energy_momentum(m: &Model, s: &State) -> (f64, Vector3<f64>, Vector3<f64>) {
    let v = s.velocity_m_s;
    let w = s.omega_rad_s;
    let mut vv = nalgebra::Vector6::zeros();
    vv.fixed_rows_mut::<3>(0).copy_from(&v);
    vv.fixed_rows_mut::<3>(3).copy_from(&w);
    let ke = 0.5 * (vv.transpose() * m.mass_matrix * vv)[0];
    let p_body = m.mass_kg * (v + w.cross(&m.cg_m));
    let h_cv = m.inertia_cv * w + m.mass_kg * m.cg_m.cross(&v);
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
    s.mass.total_kg += 500.0;
    s.thrusters.clear();
    let m = Model::new(&s).unwrap();
    let e = trim::trim(&m, &TrimRequest::level(&m, 0.0)).unwrap_err();
    assert!(
        e.to_string().contains("does not close") && e.residual > 1e-3,
        "{e}"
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
    let want = -(m.mass_kg - m.displaced_air_kg()) * m.g;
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
    // A proportional hold leaves an offset: extra turn drag D over the gain (a few kN / 3000 N/(m/s)).
    assert!((v - 12.86).abs() < 1.5, "airspeed {v}");
    assert!(last.omega_rad_s.z < -0.05, "turning left");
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
