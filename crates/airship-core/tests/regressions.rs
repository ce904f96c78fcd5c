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
