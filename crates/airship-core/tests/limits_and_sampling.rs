//! Actuator limits as recorded (limits::applied) and sampled output of the integrators
//! (sim::simulate_sampled): the properties the CLI's records rely on.
mod common;
use airship_core::limits;
use airship_core::sim::{self, InputPlan, Integrator, Shape, Signal};
use airship_core::trim::{self, TrimRequest};
use airship_core::{Inputs, State};

fn at_speed(u: f64) -> State {
    State {
        velocity_m_s: nalgebra::Vector3::new(u, 0.3, 0.8),
        omega_rad_s: nalgebra::Vector3::new(0.01, -0.02, 0.015),
        ..State::rest()
    }
}

#[test]
fn applied_commands_give_exactly_the_forces_of_the_raw_ones() {
    // Property: every term clamps at its actuator, so the limited commands must not change a
    // single force; and within the limits they are the commands themselves.
    let m = common::skyship();
    let s = at_speed(12.0);
    for (e, r, t, v) in [
        (1e6, -1e6, -5e4, 3.0),
        (0.5, 2.0, 1e9, -3.0),
        (0.9, 0.9, 800.0, 0.0),
        (-0.3, 1.5, 800.0, 0.0),
        (-0.9, 0.2, 500.0, 0.1),
    ] {
        let u = Inputs {
            elevator_rad: e,
            rudder_rad: r,
            thrust_n: t,
            vectoring_rad: v,
            ..Default::default()
        };
        let (a, sat) = limits::applied(&m, &u);
        let (d0, d1) = (m.derivative(&s, &u), m.derivative(&s, &a));
        assert_eq!(d0.velocity, d1.velocity, "{u:?}");
        assert_eq!(d0.omega, d1.omega, "{u:?}");
        let lim = trim::control_limit(&m, trim::TrimVar::Rudder);
        // Rudder far beyond its limit with a small elevator: every rudder flap is saturated, so
        // the rudder is recorded within the single-channel limit plus what the elevator frees.
        if e.abs() < 1.0 && r.abs() > lim {
            assert!(sat.rudder && a.rudder_rad.abs() < r.abs(), "{a:?}");
        }
        assert!(a.thrust_n >= 0.0 && a.thrust_n <= trim::thrust_limit(&m));
        assert_eq!(sat.thrust, !(0.0..=trim::thrust_limit(&m)).contains(&t));
    }
    let small = Inputs {
        elevator_rad: 0.1,
        rudder_rad: -0.05,
        thrust_n: 800.0,
        ..Default::default()
    };
    let (a, sat) = limits::applied(&m, &small);
    assert_eq!(a, small);
    assert!(!sat.any());
    // One channel alone: its limit is trim::control_limit (60 deg for the X tail's 0.5 gains on
    // 30 deg flaps).
    let alone = Inputs {
        elevator_rad: 1e6,
        ..Default::default()
    };
    let (a, sat) = limits::applied(&m, &alone);
    assert!((a.elevator_rad.to_degrees() - 60.0).abs() < 1e-9, "{a:?}");
    assert!(sat.elevator && sat.flap);
    // Two channels at equal huge commands cancel on two of the X tail's flaps (they stay at 0):
    // no smaller command gives the same forces, so the raw commands are what is applied; the
    // saturated flaps are flagged.
    let both = Inputs {
        elevator_rad: 1e6,
        rudder_rad: -1e6,
        ..Default::default()
    };
    let (a, sat) = limits::applied(&m, &both);
    assert_eq!((a.elevator_rad, a.rudder_rad), (1e6, -1e6));
    assert!(sat.flap && !sat.elevator && !sat.rudder);
}

#[test]
fn an_x_tail_flap_saturates_from_mixing_before_either_channel_does() {
    // Skyship-500 X tail: gains +-0.5, flaps 30 deg. Elevator 40 and rudder 40 deg are each below
    // the channel limit of 60 deg, but one diagonal pair of flaps gets 0.5 (40 + 40) = 40 > 30.
    let m = common::skyship();
    let u = Inputs {
        elevator_rad: 40f64.to_radians(),
        rudder_rad: 40f64.to_radians(),
        ..Default::default()
    };
    let (_, sat) = limits::applied(&m, &u);
    assert!(!sat.elevator && !sat.rudder && sat.flap, "{sat:?}");
    assert_eq!(sat.names(), vec!["flap"]);
    assert_eq!(sat.bits(), 8);
}

fn doublet_plan(base: Inputs) -> InputPlan {
    InputPlan {
        base,
        signals: vec![Signal {
            command: sim::Command::Elevator,
            shape: Shape::Doublet {
                start_s: 1.0,
                half_period_s: 1.5,
                amplitude: 5f64.to_radians(),
            },
        }],
        ..Default::default()
    }
}

#[test]
fn rk4_with_a_step_that_does_not_divide_the_duration_ends_at_the_duration() {
    // It used to round the number of steps, ending at 100 s for a 60 s run with a 100 s step.
    let m = common::skyship();
    let tr = trim::trim(&m, &TrimRequest::level(&m, 12.86)).unwrap();
    let plan = doublet_plan(tr.inputs);
    let mut times = Vec::new();
    let st = sim::simulate(
        &m,
        &tr.state,
        &plan,
        Integrator::Rk4 { step_s: 0.7 },
        10.0,
        |t, _, _| {
            times.push(t);
            true
        },
    )
    .unwrap();
    assert_eq!(st.steps, 15);
    assert_eq!(*times.last().unwrap(), 10.0);
    assert!((times[14] - 9.8).abs() < 1e-12);
}

#[test]
fn a_zero_or_non_finite_step_is_an_error_not_a_hang() {
    let m = common::skyship();
    let plan = InputPlan::default();
    for h in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let r = sim::fly(
            &m,
            &State::rest(),
            &plan,
            Integrator::Rk4 { step_s: h },
            1.0,
        );
        assert!(r.is_err(), "step {h}");
    }
    let r = sim::fly(
        &m,
        &State::rest(),
        &plan,
        Integrator::Adaptive {
            rtol: 1e-8,
            atol: 1e-8,
            max_step_s: 0.0,
        },
        1.0,
    );
    assert!(r.is_err());
}

#[test]
fn adaptive_dense_output_lands_on_the_output_times_and_matches_a_fine_rk4() {
    // Reference: RK4 at 1 ms (global error ~ h^4, far below the tolerance) sampled at the same
    // 0.1 s times. The dense output is 4th order; at rtol = atol = 1e-9 the interpolated states
    // agree within 1e-6 of each state's scale (velocity m/s, rates rad/s).
    // A smooth input (a chirp), so the reference has no discontinuity to straddle.
    let m = common::skyship();
    let tr = trim::trim(&m, &TrimRequest::level(&m, 12.86)).unwrap();
    let plan = InputPlan {
        base: tr.inputs,
        signals: vec![Signal {
            command: sim::Command::Elevator,
            shape: Shape::SineSweep {
                start_s: 0.0,
                end_s: 6.0,
                f0_hz: 0.1,
                f1_hz: 0.5,
                amplitude: 5f64.to_radians(),
            },
        }],
        ..Default::default()
    };
    let mut rows_a: Vec<(f64, State)> = Vec::new();
    sim::simulate_sampled(
        &m,
        &tr.state,
        &plan,
        Integrator::Adaptive {
            rtol: 1e-9,
            atol: 1e-9,
            max_step_s: 0.5,
        },
        6.0,
        0.1,
        |t, s, _| {
            rows_a.push((t, *s));
            true
        },
    )
    .unwrap();
    let mut rows_r: Vec<(f64, State)> = Vec::new();
    sim::simulate_sampled(
        &m,
        &tr.state,
        &plan,
        Integrator::Rk4 { step_s: 0.001 },
        6.0,
        0.1,
        |t, s, _| {
            rows_r.push((t, *s));
            true
        },
    )
    .unwrap();
    assert_eq!(rows_a.len(), 61);
    assert_eq!(rows_r.len(), 61);
    for (k, ((ta, sa), (tr_, sr))) in rows_a.iter().zip(&rows_r).enumerate() {
        let want: f64 = format!("{:.1}", k as f64 * 0.1).parse().unwrap();
        assert_eq!(*ta, want, "row {k}: adaptive time exactly the decimal");
        assert!((tr_ - want).abs() < 1e-9, "row {k}: rk4 time {tr_}");
        assert!(
            (sa.velocity_m_s - sr.velocity_m_s).norm() < 1e-6 * 13.0,
            "row {k}"
        );
        assert!((sa.omega_rad_s - sr.omega_rad_s).norm() < 1e-6, "row {k}");
    }
}

#[test]
fn the_shortest_input_feature_is_the_doublet_half_period() {
    let plan = doublet_plan(Inputs::default());
    assert_eq!(plan.shortest_feature_s().map(|f| f.0), Some(1.5));
    assert_eq!(InputPlan::default().shortest_feature_s(), None);
}

#[test]
fn applied_at_clips_thrust_to_what_the_airspeed_leaves() {
    // The Skyship-500's ducts (7,000 N each, share 0.5) with an airspeed table: full at rest,
    // half from 20 m/s (the table's end value, held beyond). At 20 m/s of axial airspeed each
    // delivers at most 3,500 N, so the thrust command stops acting at 3,500 / 0.5 = 7,000 N
    // (closed form), where the static limit is 14,000 N.
    let mut spec = common::skyship_spec();
    for t in &mut spec.thrusters {
        t.thrust_vs_airspeed = Some(airship_core::vehicle::ThrustTable {
            airspeed_m_s: vec![0.0, 20.0],
            max_thrust_fraction: vec![1.0, 0.5],
        });
    }
    let m = airship_core::Model::new(&spec).unwrap();
    // Level flight at 20 m/s, no rotation: the axial airspeed at both ducts is 20 m/s.
    let s = State {
        velocity_m_s: nalgebra::Vector3::new(20.0, 0.0, 0.0),
        ..State::rest()
    };
    for (cmd, want, saturated) in [(10_000.0, 7_000.0, true), (6_000.0, 6_000.0, false)] {
        let u = Inputs {
            thrust_n: cmd,
            ..Default::default()
        };
        let (a, sat) = limits::applied_at(&m, &u, &s);
        assert_eq!(a.thrust_n, want, "{cmd}");
        assert_eq!(sat.thrust, saturated, "{cmd}");
        // Exactly the raw command's forces.
        let (d0, d1) = (m.derivative(&s, &u), m.derivative(&s, &a));
        assert_eq!(d0.velocity, d1.velocity, "{cmd}");
        assert_eq!(d0.omega, d1.omega, "{cmd}");
    }
    // Without a state the static limit applies, as before: 10,000 N is within 14,000 N.
    let u = Inputs {
        thrust_n: 10_000.0,
        ..Default::default()
    };
    let (a, sat) = limits::applied(&m, &u);
    assert_eq!(a.thrust_n, 10_000.0);
    assert!(!sat.thrust);
    // And a vehicle without tables gives the same at any state as without one.
    let plain = common::skyship();
    let u = Inputs {
        thrust_n: 20_000.0,
        ..Default::default()
    };
    assert_eq!(
        limits::applied_at(&plain, &u, &s),
        limits::applied(&plain, &u)
    );
}
