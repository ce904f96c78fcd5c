//! `sim::rk4_step_with`: a flight advanced one step at a time from outside (the Python package's
//! `Simulation.step`) is the integrators' own flight, bit for bit.
mod common;
use airship_core::sim::{self, InputPlan, Integrator, Shape, Signal};
use airship_core::trim::{self, TrimRequest};
use airship_core::Model;

#[test]
fn stepping_one_step_at_a_time_repeats_simulate_bit_for_bit() {
    let m = Model::new(&common::spec(include_str!(
        "../../../vehicles/skyship500.toml"
    )))
    .unwrap();
    let tr = trim::trim(&m, &TrimRequest::level(&m, 12.861)).unwrap();
    // A doublet: commands that change with time, so each stage's time matters too.
    let plan = InputPlan {
        base: tr.inputs,
        signals: vec![Signal {
            command: sim::Command::Elevator,
            shape: Shape::Doublet {
                start_s: 0.5,
                half_period_s: 0.4,
                amplitude: 5f64.to_radians(),
            },
        }],
        ..Default::default()
    };
    let h = 0.01;
    let mut reference = Vec::new();
    sim::simulate(
        &m,
        &tr.state,
        &plan,
        Integrator::Rk4 { step_s: h },
        2.0,
        |t, s, _| {
            reference.push((t, sim::to_vector(s)));
            true
        },
    )
    .unwrap();
    let mut ctl = plan.clone();
    let mut x = sim::to_vector(&tr.state);
    let mut t = 0.0;
    for (k, (t_ref, x_ref)) in reference.iter().enumerate().skip(1) {
        let t_next = k as f64 * h;
        x = sim::rk4_step_with(&m, &mut ctl, t, t_next, &x).unwrap();
        t = t_next;
        assert_eq!(t, *t_ref, "step {k}");
        // The observer's state went through from_vector (renormalised) and back: compare the
        // same way.
        assert_eq!(
            sim::to_vector(&sim::from_vector(&x)),
            *x_ref,
            "state after step {k}"
        );
    }
    assert_eq!(reference.len(), 201);
}
