//! Issue 16: reachable panics and hangs on user-sized data, one test per bug, each named after it.
//! Each failed or panicked on the code before its fix in the debug profile (overflow checks on).
mod common;

use airship_core::modes;
use airship_core::sim::{Command, InputPlan, Schedule};
use airship_core::{Inputs, State};

fn scheduled(sch: &Schedule, t: f64) -> Inputs {
    let mut u = Inputs::default();
    sch.add_to(t, &mut u);
    u
}

#[test]
fn sweep_of_no_speeds_underflowed() {
    // The issue reported a usize underflow in modes.rs for an empty speed list: both sweeps must
    // return nothing, not panic.
    let m = common::ellipsoid();
    let r = modes::sweep(&m, &[]).expect("nothing to trim, nothing to fail");
    assert!(r.is_empty());
    let p = modes::sweep_partial(&m, &[]);
    assert!(p.speeds.is_empty() && p.untrimmed.is_empty());
}

#[test]
fn one_row_schedule_underflowed_after_its_time() {
    // Schedule::add_to computed n - 2 for t past the last row; with one row that is 1 - 2. A
    // one-row schedule holds its values for all t, before, at and after its time.
    let sch = Schedule {
        time_s: vec![5.0],
        columns: vec![
            (Command::Elevator, vec![0.1]),
            (Command::Thrust, vec![250.0]),
        ],
    };
    for t in [
        -1e9,
        0.0,
        4.999,
        5.0,
        5.001,
        60.0,
        1e9,
        f64::INFINITY,
        f64::NAN,
    ] {
        let u = scheduled(&sch, t);
        assert_eq!((u.elevator_rad, u.thrust_n), (0.1, 250.0), "t = {t}");
    }
    // Through an input plan, as the simulator reads it.
    let plan = InputPlan {
        schedule: Some(sch),
        ..Default::default()
    };
    let m = common::ellipsoid();
    assert_eq!(plan.at(&m, 30.0, &State::rest()).elevator_rad, 0.1);
}

#[test]
fn schedule_without_rows_indexed_past_its_end() {
    // time_s[0] of an empty schedule panicked in every profile: no rows schedule nothing.
    let sch = Schedule {
        time_s: vec![],
        columns: vec![(Command::Rudder, vec![])],
    };
    for t in [-1.0, 0.0, 10.0] {
        assert_eq!(scheduled(&sch, t), Inputs::default());
    }
}

#[test]
fn schedule_at_a_nan_time_underflowed() {
    // A NaN time fell through both end comparisons to partition_point(..) - 1 = 0 - 1 (and in
    // release to an index of usize::MAX): it gives NaN values now. Times at and around the rows
    // are unchanged.
    let sch = Schedule {
        time_s: vec![0.0, 10.0, 20.0],
        columns: vec![(Command::Elevator, vec![0.0, 1.0, -1.0])],
    };
    assert!(scheduled(&sch, f64::NAN).elevator_rad.is_nan());
    for (t, want) in [
        (-5.0, 0.0),
        (0.0, 0.0),
        (2.5, 0.25),
        (10.0, 1.0),
        (15.0, 0.0),
        (20.0, -1.0),
        (f64::INFINITY, -1.0),
        (f64::NEG_INFINITY, 0.0),
    ] {
        assert_eq!(scheduled(&sch, t).elevator_rad, want, "t = {t}");
    }
}

#[test]
fn eigen_analysis_of_a_nan_matrix_did_not_refuse_it() {
    // A NaN or infinite entry went into the eigenvalue iteration (which cannot converge on it) and
    // came back as NaN eigenvalues or a hang; a non-square matrix panicked. Each is now refused,
    // naming the entry.
    use airship_core::linear::{self, LinearError};
    use nalgebra::DMatrix;
    let mut a = DMatrix::<f64>::identity(4, 4);
    a[(2, 1)] = f64::NAN;
    assert!(matches!(
        linear::eigen(&a),
        Err(LinearError::NonFinite { row: 2, col: 1, .. })
    ));
    a[(2, 1)] = f64::INFINITY;
    assert!(linear::eigen_bases(&a).is_err());
    assert!(matches!(
        linear::eigen(&DMatrix::<f64>::zeros(3, 4)),
        Err(LinearError::NotSquare { rows: 3, cols: 4 })
    ));
    // The same through the mode namer.
    let mut b = linear::Mat4::identity() * -1.0;
    b[(0, 3)] = f64::NAN;
    assert!(modes::block_modes(&b, modes::Block::Longitudinal, 10.0, 15.0).is_err());
    // A finite matrix still works: diag(-1, -2) has eigenvalues -1 and -2.
    let d = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![-1.0, -2.0]));
    let mut ev: Vec<f64> = linear::eigen(&d).unwrap().iter().map(|e| e.0.re).collect();
    ev.sort_by(f64::total_cmp);
    assert_eq!(ev, [-2.0, -1.0]);
}

#[test]
fn bode_and_jacobian_indexed_past_their_arguments() {
    // bode(lm, 7, 0, ..) indexed B's 8th column (there are 5 inputs) and panicked; jacobian with
    // fewer steps than variables indexed past them. Both are refused.
    use airship_core::linear::{self, LinearError};
    let m = common::skyship();
    let tr = airship_core::trim::trim(&m, &airship_core::trim::TrimRequest::level(&m, 10.0))
        .expect("trims at 10 m/s");
    let lm = linear::linearize(&m, &tr, linear::RELATIVE_STEP);
    let w = [0.1, 1.0];
    assert!(matches!(
        linear::bode(&lm, 7, 0, &w),
        Err(LinearError::NoSuchInput { index: 7 })
    ));
    assert!(matches!(
        linear::bode(&lm, 0, 8, &w),
        Err(LinearError::NoSuchOutput { index: 8 })
    ));
    assert!(linear::bode(&lm, 0, 0, &w).is_ok());
    let f = |x: &[f64]| vec![x[0] * x[0]];
    assert!(matches!(
        linear::jacobian(f, &[1.0, 2.0], &[1e-5], &[f64::NEG_INFINITY; 2]),
        Err(LinearError::Lengths {
            expected: 2,
            got: 1,
            ..
        })
    ));
    // A function whose output length changes between evaluations.
    let g = |x: &[f64]| vec![0.0; if x[0] > 1.0 { 2 } else { 1 }];
    assert!(linear::jacobian(g, &[1.0], &[1e-3], &[f64::NEG_INFINITY]).is_err());
}

#[test]
fn adaptive_run_ended_with_a_step_below_1e_10_s() {
    // `airship simulate --integrator adaptive` on the default scenario (largest step 0.01 s over
    // 60 s) accumulated t to within 1e-11 s of the end and then refused the remaining sliver as
    // "adaptive step size fell below 1e-10 s". The last step now stretches to end exactly there.
    let m = common::skyship();
    let tr = airship_core::trim::trim(&m, &airship_core::trim::TrimRequest::level(&m, 12.861))
        .expect("trims at 25 kt");
    let plan = InputPlan {
        base: tr.inputs,
        ..InputPlan::default()
    };
    let adaptive = airship_core::sim::Integrator::Adaptive {
        rtol: 1e-6,
        atol: 1e-6,
        max_step_s: 0.01,
    };
    let mut last_t = 0.0;
    airship_core::sim::simulate(&m, &tr.state, &plan, adaptive, 60.0, |t, _, _| {
        last_t = t;
        true
    })
    .expect("the run reaches its end");
    assert_eq!(last_t, 60.0);
}

#[test]
fn forces_listed_each_fins_load_with_the_forward_flow_geometry_in_reverse_flow() {
    // `airship forces --alpha 170` listed per-fin normal forces computed with the nose-leading
    // geometry while the `fin_normal` term used the mirrored one (tail leading): the list summed
    // to -23 262 N m of pitching moment against the term's -29 067 N m. `Model::fin_loads` uses
    // the term's geometry, so the loads sum to the term (to rounding: 1e-9 relative) in both
    // directions of flow, and say which fins see the flow from the tail.
    let m = common::skyship();
    for (alpha_deg, reversed) in [(10.0_f64, false), (170.0, true), (-150.0, true)] {
        let s = State {
            velocity_m_s: airship_core::aero::air_velocity(10.0, alpha_deg.to_radians(), 0.1),
            ..State::rest()
        };
        let loads = m.fin_loads(&s);
        assert_eq!(loads.len(), m.fins().len());
        assert!(
            loads.iter().all(|l| l.tail_leading == reversed),
            "alpha {alpha_deg}"
        );
        let sum = loads
            .iter()
            .fold(airship_core::Wrench::ZERO, |a, l| a + l.normal_force);
        let term = m.terms(&s, &Inputs::default()).fin_normal;
        let scale = term.moment.norm().max(term.force.norm());
        assert!(scale > 1.0, "a load to compare at alpha {alpha_deg}");
        assert!(
            (sum.force - term.force).norm() <= 1e-9 * scale
                && (sum.moment - term.moment).norm() <= 1e-9 * scale,
            "alpha {alpha_deg}: fins sum to {sum:?}, the term is {term:?}"
        );
    }
}

#[test]
fn schedule_with_a_short_column_indexed_past_its_end() {
    // A column with fewer values than rows (the fields are public) indexed past its end. It
    // gives NaN now, and a simulation flying it stops with an error instead of a panic.
    let sch = Schedule {
        time_s: vec![0.0, 10.0, 20.0],
        columns: vec![(Command::Elevator, vec![0.0, 1.0])],
    };
    assert!(scheduled(&sch, 15.0).elevator_rad.is_nan());
    let m = common::skyship();
    let plan = InputPlan {
        schedule: Some(sch),
        ..Default::default()
    };
    let rk4 = airship_core::sim::Integrator::Rk4 { step_s: 0.1 };
    let r = airship_core::sim::simulate(&m, &State::rest(), &plan, rk4, 20.0, |_, _, _| true);
    assert!(r.is_err(), "a NaN command must not fly silently");
}

#[test]
fn eigen_of_an_empty_matrix_underflowed_inside_nalgebra() {
    // nalgebra's Schur decomposition subtracts 1 from the dimension: a 0 x 0 matrix panicked
    // with overflow checks on. It has no eigenvalues.
    use airship_core::linear;
    let a = nalgebra::DMatrix::<f64>::zeros(0, 0);
    assert!(linear::eigen(&a).unwrap().is_empty());
    assert!(linear::eigen_bases(&a).unwrap().is_empty());
}

#[test]
fn trim_with_a_nan_acceptance_threshold_accepted_any_residual() {
    // `residual > NaN` is false: a NaN accept_residual accepted an unconverged point as a trim.
    // Unusable parameters are refused, naming the parameter.
    use airship_core::trim::{self, TrimParams, TrimRequest};
    let m = common::skyship();
    for params in [
        TrimParams {
            accept_residual: f64::NAN,
            max_iterations: 1,
            ..TrimParams::default()
        },
        TrimParams {
            jacobian_step: 0.0,
            ..TrimParams::default()
        },
        TrimParams {
            max_iterations: 0,
            ..TrimParams::default()
        },
        TrimParams {
            accept_residual: 1e-12,
            ..TrimParams::default()
        },
    ] {
        let req = TrimRequest {
            params,
            ..TrimRequest::level(&m, 10.0)
        };
        let e = trim::trim(&m, &req).expect_err("unusable parameters");
        assert_eq!(e.equation, "parameters", "{params:?}");
        assert!(e.to_string().contains("trim parameters"), "{e}");
    }
    // The defaults pass the check and trim.
    assert!(TrimParams::default().problem().is_none());
    assert!(trim::trim(&m, &TrimRequest::level(&m, 10.0)).is_ok());
}

#[test]
fn rk4_with_a_step_of_1e_300_s_would_never_end() {
    // A positive but tiny step passed the check and started a run of ~1e301 steps.
    use airship_core::sim::{Integrator, MAX_STEPS};
    assert!(Integrator::Rk4 { step_s: 1e-300 }.check(60.0).is_err());
    assert!(Integrator::Rk4 {
        step_s: 60.0 / MAX_STEPS
    }
    .check(60.0)
    .is_ok());
    assert!(Integrator::Rk4 { step_s: 0.01 }.check(60.0).is_ok());
}

#[test]
fn the_core_error_repeated_its_message_in_an_error_chain() {
    // `Error` printed the inner error and also returned it as `source`: a chain printer
    // ("error: X; caused by: X") showed each message twice. It is transparent now.
    use std::error::Error as _;
    let e: airship_core::Error = airship_core::linear::eigen(&nalgebra::DMatrix::zeros(2, 3))
        .unwrap_err()
        .into();
    assert!(e.source().is_none());
    assert!(
        e.to_string().contains('2') && e.to_string().contains('3'),
        "{e}"
    );
}

#[test]
fn simulation_errors_could_only_be_told_apart_by_their_message() {
    // SimError carried a message only: a bad setting and a diverged run looked alike to a program.
    use airship_core::sim::{Integrator, SimErrorKind};
    let e = Integrator::Rk4 { step_s: 0.0 }.check(1.0).unwrap_err();
    assert_eq!(e.kind, SimErrorKind::Settings);
    let m = common::skyship();
    let plan = InputPlan {
        base: Inputs {
            elevator_rad: f64::NAN,
            ..Inputs::default()
        },
        ..Default::default()
    };
    let e = airship_core::sim::simulate(
        &m,
        &State::rest(),
        &plan,
        Integrator::Rk4 { step_s: 0.1 },
        1.0,
        |_, _, _| true,
    )
    .unwrap_err();
    assert_eq!(e.kind, SimErrorKind::NonFiniteState, "{e}");
}
