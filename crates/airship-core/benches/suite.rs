//! The speed targets in one suite (issues: model, simulation, linear analysis, benchmarks).
//! `cargo bench -p airship-core` for the full run, `cargo bench -p airship-core -- --quick` for a
//! short check (under a minute). See bench/README.md for the figures.
use airship_core::linear;
use airship_core::modes;
use airship_core::sim::{self, InputPlan, Integrator, Shape, Signal};
use airship_core::trim::{self, TrimRequest};
use airship_core::{Inputs, Model, State, VehicleSpec};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{UnitQuaternion, Vector3};
use std::hint::black_box;
use std::time::Duration;

fn skyship() -> Model {
    let spec: VehicleSpec =
        toml::from_str(include_str!("../../../vehicles/skyship500.toml")).unwrap();
    Model::new(&spec).unwrap()
}

/// The built-in doublet's plan on a 25 kt trim.
fn doublet(m: &Model) -> (State, InputPlan) {
    let tr = trim::trim(m, &TrimRequest::level(m, 12.861)).unwrap();
    let plan = InputPlan {
        base: tr.inputs,
        signals: vec![Signal {
            command: sim::Command::Elevator,
            shape: Shape::Doublet {
                start_s: 5.0,
                half_period_s: 4.0,
                amplitude: 5f64.to_radians(),
            },
        }],
        ..Default::default()
    };
    (tr.state, plan)
}

fn benches(c: &mut Criterion) {
    let m = skyship();
    // A generic flight state: every term active (incidence, sideslip, rates, deflections, thrust).
    let s = State {
        velocity_m_s: Vector3::new(12.8, 0.6, 0.9),
        omega_rad_s: Vector3::new(0.01, 0.02, -0.03),
        attitude: UnitQuaternion::from_euler_angles(0.02, 0.05, 0.3),
        position_ned_m: Vector3::zeros(),
    };
    let u = Inputs {
        elevator_rad: 0.05,
        rudder_rad: -0.1,
        thrust_n: 2000.0,
        ..Default::default()
    };
    c.bench_function("state_derivative", |b| {
        b.iter(|| m.derivative(black_box(&s), black_box(&u)))
    });
    // What the integrators pay per evaluation: the input-only parts (flap coefficients, thrust)
    // kept from the previous evaluation at the same inputs.
    let mut cache = airship_core::ControlCache::new(&m);
    c.bench_function("state_derivative_cached_inputs", |b| {
        b.iter(|| m.derivative_cached(black_box(&s), black_box(&u), &mut cache))
    });

    let (s0, plan) = doublet(&m);
    c.bench_function("flight_100s_rk4_100hz_no_samples", |b| {
        b.iter(|| {
            let (last, _) =
                sim::fly(&m, &s0, &plan, Integrator::Rk4 { step_s: 0.01 }, 100.0).unwrap();
            black_box(last)
        })
    });

    // The stepping of the JSBSim comparison (bench/compare_jsbsim.sh), without the process.
    // Flat sampling: each run is ~40 ms, too long for criterion's growing iteration counts.
    let mut long = c.benchmark_group("long");
    long.sampling_mode(criterion::SamplingMode::Flat)
        .sample_size(10);
    long.bench_function("flight_600s_rk4_120hz_no_samples", |b| {
        b.iter(|| {
            let (last, _) = sim::fly(
                &m,
                &s0,
                &plan,
                Integrator::Rk4 {
                    step_s: 1.0 / 120.0,
                },
                600.0,
            )
            .unwrap();
            black_box(last)
        })
    });
    long.finish();

    c.bench_function("trim_12_86", |b| {
        b.iter(|| trim::trim(&m, &TrimRequest::level(&m, black_box(12.86))).unwrap())
    });

    let tr = trim::trim(&m, &TrimRequest::level(&m, 12.86)).unwrap();
    c.bench_function("linearize_12_86", |b| {
        b.iter(|| linear::linearize(&m, black_box(&tr), linear::RELATIVE_STEP))
    });

    let speeds: Vec<f64> = (0..=300).map(|i| 0.1 * i as f64).collect();
    c.bench_function("mode_sweep_301_speeds", |b| {
        b.iter(|| modes::sweep(&m, black_box(&speeds)).unwrap())
    });

    let lm = linear::linearize(&m, &tr, linear::RELATIVE_STEP);
    let freqs = linear::log_grid(0.01, 10.0, 500);
    c.bench_function("bode_500_frequencies", |b| {
        b.iter(|| linear::bode(black_box(&lm), 0, 2, &freqs).unwrap())
    });

    let rudders: Vec<f64> = (-6..=6).map(|i| (5.0 * i as f64).to_radians()).collect();
    c.bench_function("turn_sweep_-30_30_5", |b| {
        b.iter(|| trim::steady_turn_sweep(&m, 12.861, black_box(&rudders)))
    });

    c.bench_function("model_build", |b| b.iter(skyship));
}

criterion_group! {
    name = suite;
    config = Criterion::default().warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(3)).sample_size(30);
    targets = benches
}
criterion_main!(suite);
