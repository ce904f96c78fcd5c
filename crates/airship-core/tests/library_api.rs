//! The core as a library (issue "The core as a library others build on"): what another program
//! relies on, each guarded by a test named after the bug or the promise.
mod common;
use airship_core::aero;
use airship_core::trim::{self, TrimParams, TrimRequest};
use airship_core::{ControlCache, Inputs, State};

fn moving(u: f64) -> State {
    State {
        velocity_m_s: nalgebra::Vector3::new(u, 0.4, 0.9),
        omega_rad_s: nalgebra::Vector3::new(0.01, 0.02, -0.01),
        ..State::rest()
    }
}

#[test]
fn a_control_cache_met_with_another_model_is_not_reused() {
    // It used to keep the first model's flap coefficients (same flap count: silently wrong) or
    // index past them (more flaps: a panic).
    let (sky, lotte, plus) = (
        common::skyship(),
        common::lotte(),
        common::plus_tail_skyship(),
    );
    let u = Inputs {
        elevator_rad: 0.2,
        rudder_rad: -0.1,
        thrust_n: 900.0,
        ..Default::default()
    };
    let s = moving(12.0);
    let mut cache = ControlCache::new(&lotte);
    // Lotte has no flaps; the Skyship-500 has four (more flaps than the cache holds).
    for m in [&lotte, &sky, &plus, &sky] {
        let d = m.derivative_cached(&s, &u, &mut cache);
        assert_eq!(d, m.derivative(&s, &u), "{}", m.spec().name);
    }
}

#[test]
fn air_data_inverts_air_velocity() {
    let m = common::skyship();
    for (v, a, b) in [(12.0, 0.1, -0.05), (3.0, -0.4, 0.3), (25.0, 0.0, 0.0)] {
        let s = State {
            velocity_m_s: aero::air_velocity(v, a, b) + m.wind_ned_m_s(),
            ..State::rest()
        };
        let ad = aero::air_data(&m, &s);
        assert!((ad.airspeed_m_s - v).abs() < 1e-12);
        assert!((ad.alpha_rad - a).abs() < 1e-12);
        assert!((ad.beta_rad - b).abs() < 1e-12);
    }
    let rest = aero::air_data(&m, &State::rest());
    assert_eq!((rest.alpha_rad, rest.beta_rad), (0.0, 0.0));
}

#[test]
fn trim_params_act_and_default_to_the_documented_values() {
    let d = TrimParams::default();
    assert_eq!(
        (d.target_residual, d.accept_residual, d.max_iterations),
        (1e-10, 1e-8, 200)
    );
    assert_eq!(d.target_residual, trim::TRIM_TOLERANCE);
    let m = common::skyship();
    let ok = trim::trim(&m, &TrimRequest::level(&m, 12.86)).unwrap();
    assert!(ok.max_residual() < d.accept_residual);
    // One iteration from the cold start cannot close the trim: the parameter must act.
    let mut req = TrimRequest::level(&m, 12.86);
    req.params.max_iterations = 1;
    let r = trim::trim_from(&m, &req, None);
    assert!(r.is_err(), "{r:?}");
}

/// A pitch-attitude hold written outside the crate: elevator = trim + kp (theta - theta0) + kd q
/// (a positive elevator, trailing edge down, pitches the nose down), against a constant external
/// nose-up moment. Counts its accepted steps.
struct PitchHold {
    trim: Inputs,
    theta0: f64,
    kp: f64,
    kd: f64,
    disturbance_n_m: f64,
    steps: usize,
}

impl airship_core::sim::Controller for PitchHold {
    fn inputs(&self, _m: &airship_core::Model, _t: f64, s: &State) -> Inputs {
        let (_, theta, _) = s.euler();
        let mut u = self.trim;
        u.elevator_rad += self.kp * (theta - self.theta0) + self.kd * s.omega_rad_s.y;
        u.external.moment.y += self.disturbance_n_m;
        u
    }
    fn step_done(&mut self, _m: &airship_core::Model, _t: f64, _s: &State) {
        self.steps += 1;
    }
}

#[test]
fn a_controller_written_outside_the_crate_closes_the_loop() {
    use airship_core::sim::{self, Integrator};
    let m = common::skyship();
    let tr = trim::trim(&m, &TrimRequest::level(&m, 12.86)).unwrap();
    let theta0 = tr.theta_rad;
    let worst = |kp: f64, kd: f64| -> (f64, usize, usize) {
        let mut c = PitchHold {
            trim: tr.inputs,
            theta0,
            kp,
            kd,
            disturbance_n_m: 20_000.0,
            steps: 0,
        };
        let mut dev: f64 = 0.0;
        let st = sim::simulate_with(
            &m,
            &tr.state,
            &mut c,
            Integrator::Rk4 { step_s: 0.02 },
            60.0,
            |_, s, _| {
                dev = dev.max((s.euler().1 - theta0).abs());
                true
            },
        )
        .unwrap();
        (dev, st.steps, c.steps)
    };
    let (open, _, _) = worst(0.0, 0.0);
    let (closed, steps, seen) = worst(6.0, 10.0);
    assert!(
        open > 0.01,
        "the disturbance pitches the open-loop ship: {open}"
    );
    assert!(
        closed < 0.5 * open,
        "the hold keeps theta: {closed} vs {open} rad"
    );
    assert_eq!(seen, steps, "step_done once per accepted step");
    // An InputPlan through the hook gives exactly what `simulate` gives.
    let plan = airship_core::sim::InputPlan {
        base: tr.inputs,
        ..Default::default()
    };
    let (a, _) = sim::fly(&m, &tr.state, &plan, Integrator::Rk4 { step_s: 0.05 }, 10.0).unwrap();
    let mut p2 = plan.clone();
    let (b, _) = sim::fly_with(
        &m,
        &tr.state,
        &mut p2,
        Integrator::Rk4 { step_s: 0.05 },
        10.0,
    )
    .unwrap();
    assert_eq!(a, b);
}

#[test]
fn the_start_here_path_runs_from_the_crate_root_alone() {
    // The crate documentation's "Start here" table: vehicle -> model -> trim -> simulate ->
    // linearise -> modes, with names imported from the root only. The checks are physical: a
    // trimmed level flight stays level when flown with its own inputs (to 1e-6 m/s over 10 s,
    // RK4's error at a 0.05 s step is far below that), the linear model has the documented eight
    // states (longitudinal u w q theta, lateral v p r phi) with finite entries, and the sweep
    // gives one result per speed.
    use airship_core::{
        linearize, simulate, sweep, trim, InputPlan, Integrator, Model, TrimRequest, VehicleSpec,
    };
    let spec: VehicleSpec = common::skyship_spec();
    let m = Model::new(&spec).expect("the built-in Skyship-500 is valid");
    let tr = trim(&m, &TrimRequest::level(&m, 12.0)).expect("trims at 12 m/s");
    let plan = InputPlan {
        base: tr.inputs,
        ..InputPlan::default()
    };
    let mut last = tr.state;
    simulate(
        &m,
        &tr.state,
        &plan,
        Integrator::Rk4 { step_s: 0.05 },
        10.0,
        |_, s, _| {
            last = *s;
            true
        },
    )
    .expect("flies");
    assert!((last.velocity_m_s - tr.state.velocity_m_s).norm() < 1e-6);
    let lm = linearize(&m, &tr, airship_core::linear::RELATIVE_STEP);
    let n = airship_core::linear::STATES.len();
    assert_eq!((n, lm.a.nrows(), lm.a.ncols()), (8, 8, 8));
    assert!(lm.a.iter().all(|v| v.is_finite()));
    let modes = sweep(&m, &[8.0, 12.0]).expect("trims at both speeds");
    assert_eq!(modes.len(), 2);
}
