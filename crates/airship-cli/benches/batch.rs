//! Parallel batch speed-up: 16 runs of 100 s of the built-in elevator doublet over a table of mass,
//! CG and drag variations, on 1 and on 2 threads (target: at least 1.8x on 2 cores).
use airship_cli::commands::batch::{run_jobs, Job};
use airship_cli::scenario;
use criterion::{criterion_group, criterion_main, Criterion};
use std::time::Duration;

fn benches(c: &mut Criterion) {
    let sc = scenario::load(None, Some(100.0)).unwrap();
    let jobs: Vec<Job> = (0..16)
        .map(|i| Job {
            id: i.to_string(),
            scenario: 0,
            overrides: vec![
                (
                    "mass.total_kg".into(),
                    6309.0 * (1.0 + 0.002 * (i as f64 - 8.0)),
                ),
                ("mass.cg_m[2]".into(), 5.18 + 0.02 * i as f64),
                (
                    "aerodynamics.hull_axial_drag_coefficient".into(),
                    0.025 * (1.0 + 0.01 * i as f64),
                ),
            ],
            seed: None,
        })
        .collect();
    let scs = vec![sc];
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        c.bench_function(&format!("batch_16x100s_{threads}_threads"), |b| {
            b.iter(|| pool.install(|| run_jobs(&scs, &jobs)))
        });
    }
}

criterion_group! {
    name = batch;
    config = Criterion::default().warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(5)).sample_size(10);
    targets = benches
}
criterion_main!(batch);
