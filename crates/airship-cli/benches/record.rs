//! 100 s of Skyship-500 flight, RK4 at 100 Hz, writing the full CSV time history (every step, every
//! column) to a file, as `airship simulate` does.
use airship_cli::commands::flight::record_csv;
use airship_core::sim::{self, InputPlan, Integrator, Shape, Signal};
use airship_core::trim::{self, TrimRequest};
use airship_core::{Model, VehicleSpec};
use criterion::{criterion_group, criterion_main, Criterion};
use std::time::Duration;

fn benches(c: &mut Criterion) {
    let spec: VehicleSpec =
        toml::from_str(include_str!("../../../vehicles/skyship500.toml")).unwrap();
    let m = Model::new(&spec).unwrap();
    let tr = trim::trim(&m, &TrimRequest::level(&m, 12.861)).unwrap();
    let plan = InputPlan {
        base: tr.inputs,
        signals: vec![Signal {
            command: sim::Command::Elevator,
            shape: Shape::Doublet {
                start_s: 5.0,
                half_period_s: 4.0,
                amplitude: 0.087,
            },
        }],
        ..Default::default()
    };
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("time_history.csv");
    c.bench_function("flight_100s_rk4_100hz_full_csv", |b| {
        b.iter(|| {
            let f = std::fs::File::create(&path).unwrap();
            let mut w = std::io::BufWriter::with_capacity(1 << 16, f);
            record_csv(
                &m,
                &tr.state,
                &plan,
                Integrator::Rk4 { step_s: 0.01 },
                100.0,
                0.01,
                &mut w,
                false,
            )
            .unwrap()
        })
    });
}

criterion_group! {
    name = record;
    config = Criterion::default().warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(5)).sample_size(10);
    targets = benches
}
criterion_main!(record);
