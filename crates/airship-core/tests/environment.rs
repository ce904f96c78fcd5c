//! The environment seam (airship_core::environment): the default steady air is today's model bit
//! for bit; density, wind and the air's acceleration reach the terms as their closed forms say.

mod common;

use airship_core::sim::{self, Controller, InputPlan, Integrator, Shape, Signal};
use airship_core::{AirSample, Environment, Inputs, Model, State, SteadyAir};
use nalgebra::{UnitQuaternion, Vector3};

/// A few states away from rest: moving, rotating, banked, climbing, displaced.
fn states() -> Vec<State> {
    let mut out = vec![State::rest()];
    for (v, w, (r, p, y)) in [
        ([12.0, 0.5, 0.8], [0.01, -0.02, 0.03], (0.05, 0.1, 0.3)),
        ([-3.0, 2.0, -1.0], [0.2, 0.1, -0.3], (-0.4, 0.2, 2.0)),
        ([25.0, -4.0, 6.0], [0.0, 0.0, 0.1], (0.0, -0.3, -1.0)),
    ] {
        out.push(State {
            velocity_m_s: Vector3::from(v),
            omega_rad_s: Vector3::from(w),
            attitude: UnitQuaternion::from_euler_angles(r, p, y),
            position_ned_m: Vector3::new(100.0, -50.0, -300.0),
        });
    }
    out
}

fn inputs() -> Inputs {
    Inputs {
        elevator_rad: 0.1,
        rudder_rad: -0.05,
        thrust_n: 2000.0,
        vectoring_rad: 0.2,
        ..Inputs::default()
    }
}

/// The same air as a SteadyAir, but declared non-uniform: the model then samples it at every
/// fin's reference point, on the general path.
struct SampledEverywhere(SteadyAir);
impl Environment for SampledEverywhere {
    fn air(&self, p: &Vector3<f64>, t: f64) -> AirSample {
        self.0.air(p, t)
    }
}

fn windy_skyship() -> Model {
    let mut s = common::skyship_spec();
    s.environment.wind_ned_m_s = [4.0, -3.0, 0.5];
    Model::new(&s).unwrap()
}

fn rel(a: &nalgebra::Vector6<f64>, b: &nalgebra::Vector6<f64>) -> f64 {
    (a - b).norm() / b.norm().max(1e-300)
}

#[test]
fn the_default_steady_air_is_bit_identical_to_the_model_without_an_environment() {
    // The requirement: today's uniform still air and steady wind as the default
    // implementation of the seam, with bit-identical results.
    for m in [common::skyship(), windy_skyship(), common::lotte()] {
        let env = m.steady_air();
        for s in states() {
            let u = inputs();
            assert_eq!(m.derivative_in(&env, 3.0, &s, &u), m.derivative(&s, &u));
            assert_eq!(m.terms_in(&env, 3.0, &s, &u), m.terms(&s, &u));
            assert_eq!(
                m.accelerations_in(&env, 3.0, &s, &u),
                m.accelerations(&s, &u)
            );
        }
        // A whole fixed-step run through the environment path equals the run without one.
        let plan = InputPlan {
            base: inputs(),
            ..InputPlan::default()
        };
        let init = states()[1];
        let rk4 = Integrator::Rk4 { step_s: 0.05 };
        let (a, _) = sim::fly(&m, &init, &plan, rk4, 5.0).unwrap();
        let mut last = init;
        let mut env = m.steady_air();
        sim::simulate_in(
            &m,
            &mut env,
            &init,
            &mut plan.clone(),
            rk4,
            5.0,
            |_, s, _| {
                last = *s;
                true
            },
        )
        .unwrap();
        assert_eq!(a, last);
    }
}

#[test]
fn air_sampled_at_every_fin_reproduces_the_steady_wind_result() {
    // A uniform wind field given point by point (the general path: per-fin samples, no batched
    // flows) is the steady-wind result. Tolerance 1e-12 relative: the batched and per-fin fin
    // flows agree to rounding (model.rs, `batched_fin_flows_match_the_per_fin_flow`).
    for m in [common::skyship(), windy_skyship()] {
        let env = SampledEverywhere(m.steady_air());
        for s in states() {
            let u = inputs();
            let got = m.accelerations_in(&env, 0.0, &s, &u);
            let want = m.accelerations(&s, &u);
            assert!(rel(&got, &want) < 1e-12, "{got} vs {want}");
        }
    }
}

#[test]
fn another_density_equals_the_model_rebuilt_for_it() {
    // Density-dependent terms (M_A, M + M_A and its inverse, buoyancy, every dynamic pressure)
    // follow the environment's density: the same as a model built for that density, to the
    // rounding of scaling M_A and solving instead of inverting (1e-10 relative).
    let m = windy_skyship();
    for rho in [0.9, 1.4, 0.0] {
        let other = m.with_air_density(rho).unwrap();
        assert_eq!(other.air_density_kg_m3(), rho);
        let env = SteadyAir {
            density_kg_m3: rho,
            wind_ned_m_s: m.wind_ned_m_s(),
        };
        for s in states() {
            let u = inputs();
            let got = m.accelerations_in(&env, 0.0, &s, &u);
            let want = other.accelerations(&s, &u);
            assert!(rel(&got, &want) < 1e-10, "rho {rho}: {got} vs {want}");
        }
        // The added mass rebuilt, not frozen: M_A scales with the density.
        let k = rho / m.air_density_kg_m3();
        let d = (other.added_mass() - m.added_mass() * k).norm();
        assert!(d <= 1e-12 * m.added_mass().norm());
    }
}

/// Air at rest until t = 0, then accelerating uniformly: w = a t, dw/dt = Dw/Dt = a.
struct AcceleratingAir {
    rho: f64,
    a_ned: Vector3<f64>,
}
impl Environment for AcceleratingAir {
    fn air(&self, _p: &Vector3<f64>, t: f64) -> AirSample {
        AirSample {
            density_kg_m3: self.rho,
            wind_ned_m_s: self.a_ned * t,
            wind_rate_ned_m_s2: self.a_ned,
            wind_acceleration_ned_m_s2: self.a_ned,
            ..AirSample::still(self.rho)
        }
    }
    fn is_uniform(&self) -> bool {
        true
    }
}

#[test]
fn a_body_as_dense_as_the_air_moves_with_uniformly_accelerating_air() {
    // Closed form: in air accelerating at a, the pressure gradient pushes rho V a on the displaced
    // volume and the added-mass reaction is M_A[:, 0..3] a; a body of mass rho V with its CG at
    // the CV then satisfies (M + M_A) [a; 0] = M_A[:, 0..3] a + [rho V a; 0] exactly, so it
    // accelerates with the air and never rotates, whatever M_A couples (the Skyship's fins
    // couple translation and rotation). Without either term it lags.
    let mut spec = common::skyship_spec();
    let rho = spec.environment.air_density_kg_m3.unwrap();
    spec.thrusters.clear();
    spec.mass.as_mut().unwrap().cg_m = [0.0; 3];
    let volume = Model::new(&spec).unwrap().hull().volume_m3;
    spec.mass.as_mut().unwrap().total_kg = rho * volume;
    let m = Model::new(&spec).unwrap();
    let env = AcceleratingAir {
        rho,
        a_ned: Vector3::new(0.3, -0.2, 0.1),
    };
    let a0 = m.accelerations_in(&env, 0.0, &State::rest(), &Inputs::default());
    for i in 0..3 {
        assert!((a0[i] - env.a_ned[i]).abs() < 1e-12, "{a0}");
        assert!(a0[i + 3].abs() < 1e-12, "{a0}");
    }
    // Flown for 20 s: it keeps up with the air (v = a t, airspeed stays zero). RK4 integrates
    // a constant acceleration exactly; 1e-9 covers rounding over 400 steps.
    let mut env = env;
    let mut last = State::rest();
    sim::simulate_in(
        &m,
        &mut env,
        &State::rest(),
        &mut InputPlan::default(),
        Integrator::Rk4 { step_s: 0.05 },
        20.0,
        |_, s, _| {
            last = *s;
            true
        },
    )
    .unwrap();
    assert!((last.velocity_m_s - env.a_ned * 20.0).norm() < 1e-9 * 20.0);
    assert!((last.position_ned_m - env.a_ned * 200.0).norm() < 1e-8 * 200.0);
    assert!(last.omega_rad_s.norm() < 1e-12);

    // A body twice as heavy (buoyancy not equal to weight is irrelevant along x) lags by the
    // closed form udot = (m11 + rho V) a / (m + m11) for a CG at the CV and a body at rest.
    spec.mass.as_mut().unwrap().total_kg = 2.0 * rho * volume;
    let heavy = Model::new(&spec).unwrap();
    let ax = AcceleratingAir {
        rho,
        a_ned: Vector3::new(0.3, 0.0, 0.0),
    };
    let got = heavy.accelerations_in(&ax, 0.0, &State::rest(), &Inputs::default())[0];
    let m11 = heavy.added_mass()[(0, 0)];
    let want = (m11 + rho * volume) * 0.3 / (spec.mass.as_mut().unwrap().total_kg + m11);
    assert!((got - want).abs() < 1e-12 * want, "{got} vs {want}");
    let t = heavy.terms_in(&ax, 0.0, &State::rest(), &Inputs::default());
    assert!((t.added_mass_wind.force.x - m11 * 0.3).abs() < 1e-9 * m11);
    assert!((t.buoyancy.force.x - rho * volume * 0.3).abs() < 1e-9 * rho * volume);
}

/// A vertical gust that blows only where east > 1 m, after t = 5 s.
struct SideGust;
impl Environment for SideGust {
    fn air(&self, p: &Vector3<f64>, t: f64) -> AirSample {
        let mut a = AirSample::still(1.225);
        if t >= 5.0 && p.y > 1.0 {
            a.wind_ned_m_s = Vector3::new(0.0, 0.0, -5.0); // rising air
        }
        a
    }
}

#[test]
fn wind_where_one_fin_is_and_when_it_blows_loads_that_fin_only() {
    // A + tail in level flight at 10 m/s heading north: body y is east, so the rising air
    // reaches only the starboard (horizontal) fin, and only after t = 5 s. Rising air meets that
    // fin from below: it pushes it up (body force z < 0) and, aft of the CV, pitches the nose
    // down (moment y < 0). The hull, sampled at the CV (y = 0), sees still air.
    let m = common::plus_tail_skyship();
    let s = State {
        velocity_m_s: Vector3::new(10.0, 0.0, 0.0),
        ..State::rest()
    };
    let u = Inputs::default();
    let still = m.terms_in(&SideGust, 4.0, &s, &u);
    assert_eq!(still.fin_normal, m.terms(&s, &u).fin_normal);
    let gust = m.terms_in(&SideGust, 6.0, &s, &u);
    assert_eq!(gust.hull_viscous, still.hull_viscous);
    let df = gust.fin_normal.force - still.fin_normal.force;
    let dm = gust.fin_normal.moment - still.fin_normal.moment;
    assert!(
        df.z < -1.0 && df.x.abs() < 1e-9 && df.y.abs() < 1e-9,
        "{df}"
    );
    assert!(dm.y < 0.0, "{dm}");
    // Only the starboard fin: the same as that fin's own normal force in a 5 m/s upwash.
    let fin = &m.fins()[1];
    assert!(fin.aero.geom.reference_point_m.y > 1.0);
    let up = airship_core::terms::AirMotion {
        v_air: Vector3::new(10.0, 0.0, 5.0),
        omega: Vector3::zeros(),
    };
    let flat = airship_core::terms::AirMotion {
        v_air: Vector3::new(10.0, 0.0, 0.0),
        omega: Vector3::zeros(),
    };
    let f_up = fin.aero.normal_force(&fin.aero.flow(1.225, &up));
    let f_flat = fin.aero.normal_force(&fin.aero.flow(1.225, &flat));
    assert!((df - (f_up.force - f_flat.force)).norm() < 1e-9 * df.norm());
}

/// A plan with a doublet, counting how often and when its inputs are asked for.
struct Counted {
    plan: InputPlan,
    asked_at_or_after_edge: std::cell::Cell<usize>,
}
impl Controller for Counted {
    fn inputs(&self, m: &Model, t: f64, s: &State) -> Inputs {
        self.plan.at(m, t, s)
    }
    fn depends_on_state(&self) -> bool {
        false
    }
    fn next_breakpoint(&self, t: f64) -> Option<f64> {
        self.plan.next_breakpoint(t)
    }
    fn step_done(&mut self, _m: &Model, _t: f64, _s: &State) {
        self.asked_at_or_after_edge
            .set(self.asked_at_or_after_edge.get() + 1);
    }
}

#[test]
fn dormand_prince_reuses_its_last_stage_and_ends_steps_on_input_breakpoints() {
    let m = common::skyship();
    let trim = airship_core::trim::trim(&m, &airship_core::trim::TrimRequest::level(&m, 12.86))
        .expect("the Skyship trims level at 25 kt");
    let mut plan = InputPlan {
        base: trim.inputs,
        ..InputPlan::default()
    };
    let adaptive = Integrator::Adaptive {
        rtol: 1e-8,
        atol: 1e-8,
        max_step_s: 1.0,
    };
    // First same as last: with time-only inputs and no breakpoint, 6 evaluations per step
    // attempt plus the first (Dormand & Prince's FSAL property; it was 7).
    let stats = sim::simulate(&m, &trim.state, &plan, adaptive, 30.0, |_, _, _| true).unwrap();
    assert_eq!(
        stats.derivative_evaluations,
        1 + 6 * (stats.steps + stats.rejected),
        "{stats:?}"
    );
    // A doublet: every edge is the end of an accepted step (exactly), and the run matches a
    // fine fixed-step run (RK4 at 1 ms, whose own error is ~1e-12) to 1e-6 relative in the
    // final state, the tolerance's order.
    plan.signals.push(Signal {
        command: airship_core::sim::Command::Elevator,
        shape: Shape::Doublet {
            start_s: 2.3,
            half_period_s: 1.7,
            amplitude: 0.1,
        },
    });
    let mut times = Vec::new();
    let mut ctl = Counted {
        plan: plan.clone(),
        asked_at_or_after_edge: Default::default(),
    };
    let mut last = trim.state;
    let stats = sim::simulate_with(&m, &trim.state, &mut ctl, adaptive, 30.0, |t, s, _| {
        times.push(t);
        last = *s;
        true
    })
    .unwrap();
    for edge in [2.3, 2.3 + 1.7, 2.3 + 3.4] {
        assert!(times.contains(&edge), "{edge} not a step end: {times:?}");
    }
    // Three breakpoints: three extra evaluations, at the steps that end on them.
    assert_eq!(
        stats.derivative_evaluations,
        1 + 6 * (stats.steps + stats.rejected) + 3,
        "{stats:?}"
    );
    let (fine, _) = sim::fly(
        &m,
        &trim.state,
        &plan,
        Integrator::Rk4 { step_s: 1e-3 },
        30.0,
    )
    .unwrap();
    let d = sim::to_vector(&last) - sim::to_vector(&fine);
    assert!(d.norm() < 1e-6 * sim::to_vector(&fine).norm(), "{d}");
}

#[test]
fn dormand_prince_in_the_default_steady_air_reuses_its_last_stage_like_the_run_without_one() {
    // Steady air has no state of its own (`has_state` false): the adaptive run through the
    // environment path takes the same steps, ends in the same state and costs the same number of
    // derivative evaluations (6 per step, first same as last) as the run without an environment.
    let m = windy_skyship();
    let plan = InputPlan {
        base: inputs(),
        ..InputPlan::default()
    };
    let init = states()[1];
    let dp = Integrator::Adaptive {
        rtol: 1e-7,
        atol: 1e-7,
        max_step_s: 0.5,
    };
    let mut a = init;
    let plain = sim::simulate(&m, &init, &plan, dp, 5.0, |_, s, _| {
        a = *s;
        true
    })
    .unwrap();
    let mut b = init;
    let mut env = m.steady_air();
    let through = sim::simulate_in(
        &m,
        &mut env,
        &init,
        &mut plan.clone(),
        dp,
        5.0,
        |_, s, _| {
            b = *s;
            true
        },
    )
    .unwrap();
    assert_eq!(a, b);
    assert_eq!(plain.steps, through.steps);
    assert_eq!(plain.derivative_evaluations, through.derivative_evaluations);
    assert!(plain.steps > 5, "{plain:?}");
}
