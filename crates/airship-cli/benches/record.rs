//! 100 s of Skyship-500 flight, RK4 at 100 Hz, writing the full CSV time history (every step, every
//! column) to a file, as `airship simulate` does with its built-in scenario.
use airship_cli::commands::flight::{load_model, record_csv, trim_level};
use airship_cli::scenario;
use airship_core::sim::Integrator;
use criterion::{criterion_group, criterion_main, Criterion};
use std::time::Duration;

fn benches(c: &mut Criterion) {
    // The built-in scenario (elevator doublet on the 25 kt trim), as `airship simulate` flies it.
    let mut sc = scenario::load(None, Some(100.0)).unwrap();
    let m = load_model(&sc).unwrap();
    let tr = trim_level(&m, sc.trim_speed().unwrap(), 0.0, &[]).unwrap();
    sc.plan.base = tr.inputs;
    let plan = sc.plan;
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
