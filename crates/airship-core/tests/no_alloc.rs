//! The state-derivative path allocates nothing (issue: benchmarks, "Rules"), and an integration's
//! allocations do not grow with its length. Counted by a global allocator, per thread so that
//! the test harness's own threads do not interfere.
// Implementing GlobalAlloc is unsafe by definition: the one exception to the workspace's
// `unsafe_code = "deny"`.
#![allow(unsafe_code)]
mod common;

use airship_core::sim::{self, InputPlan, Integrator, Shape, Signal};
use airship_core::trim::{self, TrimRequest};
use airship_core::{ControlCache, Inputs, State};
use nalgebra::{UnitQuaternion, Vector3};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_in(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(|c| c.get());
    f();
    ALLOCATIONS.with(|c| c.get()) - before
}

#[test]
fn derivative_path_allocates_nothing() {
    // The counter itself sees allocations (or every check below would pass vacuously).
    assert!(
        allocations_in(|| {
            std::hint::black_box(vec![1u8; 10]);
        }) >= 1
    );
    let m = common::skyship();
    let s = State {
        velocity_m_s: Vector3::new(12.8, 0.6, 0.9),
        omega_rad_s: Vector3::new(0.01, 0.02, -0.03),
        attitude: UnitQuaternion::from_euler_angles(0.02, 0.05, 0.3),
        position_ned_m: Vector3::zeros(),
    };
    let mut u = Inputs {
        elevator_rad: 0.05,
        rudder_rad: -0.1,
        thrust_n: 2000.0,
        ..Default::default()
    };
    let mut cache = ControlCache::new(&m);
    let n = allocations_in(|| {
        for k in 0..100 {
            // Changing inputs make the cache recompute (within its reserved capacity).
            u.elevator_rad = 0.001 * k as f64;
            u.thrust_n = 2000.0 + k as f64;
            std::hint::black_box(m.derivative(&s, &u));
            std::hint::black_box(m.derivative_cached(&s, &u, &mut cache));
            std::hint::black_box(m.total_wrench(&s, &u));
            std::hint::black_box(m.terms(&s, &u));
        }
    });
    assert_eq!(n, 0, "allocations on the derivative path");

    // The same with every state-dependent addition: airspeed-table and elevator-vectored thrust,
    // a rudder-driven thruster with its fade, a drag body.
    let nt = airship_core::Model::new(&common::nt_like_spec()).unwrap();
    let mut nt_cache = ControlCache::new(&nt);
    let n = allocations_in(|| {
        for k in 0..100 {
            u.rudder_rad = 0.002 * k as f64;
            u.thrust_n = 6000.0 + k as f64;
            std::hint::black_box(nt.derivative(&s, &u));
            std::hint::black_box(nt.derivative_cached(&s, &u, &mut nt_cache));
            std::hint::black_box(nt.total_wrench(&s, &u));
            std::hint::black_box(nt.terms(&s, &u));
        }
    });
    assert_eq!(
        n, 0,
        "allocations on the derivative path (state-dependent thrust, drag bodies)"
    );

    // A whole flight allocates a fixed amount up front (the integrator's cache), not per step.
    let tr = trim::trim(&m, &TrimRequest::level(&m, 12.86)).unwrap();
    let plan = InputPlan {
        base: tr.inputs,
        signals: vec![Signal {
            command: sim::Command::Elevator,
            shape: Shape::Doublet {
                start_s: 1.0,
                half_period_s: 1.0,
                amplitude: 0.05,
            },
        }],
        ..Default::default()
    };
    let fly = |seconds: f64, integ: Integrator| {
        allocations_in(|| {
            std::hint::black_box(sim::fly(&m, &tr.state, &plan, integ, seconds).unwrap());
        })
    };
    for integ in [
        Integrator::Rk4 { step_s: 0.01 },
        Integrator::Adaptive {
            rtol: 1e-9,
            atol: 1e-9,
            max_step_s: 0.1,
        },
    ] {
        let (short, long) = (fly(1.0, integ), fly(20.0, integ));
        assert_eq!(
            short, long,
            "{integ:?}: allocations grow with the flight's length"
        );
        assert!(long <= 2, "{integ:?}: {long} allocations");
    }
}
