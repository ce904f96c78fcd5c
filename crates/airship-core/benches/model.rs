//! Model benchmarks: one full state-derivative evaluation of the Skyship-500 (all terms).
use airship_core::{Inputs, Model, State, VehicleSpec};
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use nalgebra::{UnitQuaternion, Vector3};

fn skyship() -> Model {
    let spec: VehicleSpec =
        toml::from_str(include_str!("../../../vehicles/skyship500.toml")).unwrap();
    Model::new(&spec).unwrap()
}

fn derivative(c: &mut Criterion) {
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
    c.bench_function("state_derivative_skyship500", |b| {
        b.iter(|| m.derivative(black_box(&s), black_box(&u)))
    });
    c.bench_function("model_build_skyship500", |b| b.iter(skyship));
}

criterion_group!(benches, derivative);
criterion_main!(benches);
