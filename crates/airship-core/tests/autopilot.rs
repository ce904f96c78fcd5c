//! Scenario holds (autopilot.rs): default gains on the linear model, and flights with the holds.
mod common;
use airship_core::autopilot::*;
use airship_core::linear;
use airship_core::sim::{
    self, Command, Controller, InputPlan, Integrator, Shape, Signal, SpeedHold,
};
use airship_core::trim::{self, TrimRequest, TrimResult};
use airship_core::{Model, State};

/// 25 kt, the speed of the paper's Sec. VI.B cases.
const V25KT: f64 = 12.861;

fn small_fins() -> Model {
    Model::new(&common::spec(include_str!(
        "../../../tests/vehicles/skyship500_small_fins.toml"
    )))
    .unwrap()
}

fn trim25(m: &Model) -> TrimResult {
    trim::trim(m, &TrimRequest::level(m, V25KT)).unwrap()
}

fn max_re(e: &[nalgebra::Complex<f64>]) -> f64 {
    e.iter().map(|c| c.re).fold(f64::NEG_INFINITY, f64::max)
}

/// The PI speed hold of the rudder-step scenario with an integral (docs/scenario-file.md).
fn speed_pi() -> SpeedPi {
    SpeedPi {
        target_m_s: V25KT,
        gain_n_per_m_s: 10000.0,
        integral_gain_n_per_m: 2000.0,
    }
}

fn airspeed(m: &Model, s: &State) -> f64 {
    (s.velocity_m_s - m.wind_body(s)).norm()
}

#[test]
fn default_gains_stabilise_the_skyship_at_25_kt() {
    // Reference values: the closed-loop eigenvalues listed in docs/scenario-file.md, computed by
    // closed_loop_eigenvalues on this linearisation. Slowest root with every hold: the heading
    // root at -0.0381 1/s; tolerance 1e-3 1/s (the finite-difference linearisation reproduces
    // eigenvalues to about 1e-6 1/s; the margin covers changes of the model's last digits).
    let m = common::skyship();
    let lm = linear::linearize(&m, &trim25(&m), linear::RELATIVE_STEP);
    let open = closed_loop_eigenvalues(&lm, None, None, None).unwrap();
    assert_eq!(open.len(), 8);
    let all = closed_loop_eigenvalues(
        &lm,
        Some(&speed_pi()),
        Some(&AltitudeHold::DEFAULT),
        Some(&HeadingHold::DEFAULT),
    )
    .unwrap();
    // 8 states + altitude + heading + 3 integrals.
    assert_eq!(all.len(), 13);
    assert!((max_re(&all) + 0.0381).abs() < 1e-3, "{all:?}");
    // A non-finite linear model gives no eigenvalues rather than NaNs (or a hang in the QR
    // iteration).
    let mut bad = lm.clone();
    bad.a[(0, 0)] = f64::NAN;
    assert!(closed_loop_eigenvalues(&bad, None, None, Some(&HeadingHold::DEFAULT)).is_none());
    // Altitude alone: the free altitude and its integral become the pair -0.040 +- 0.047j.
    let alt = closed_loop_eigenvalues(&lm, None, Some(&AltitudeHold::DEFAULT), None).unwrap();
    assert!(
        alt.iter()
            .any(|c| (c.re + 0.0401).abs() < 1e-3 && (c.im.abs() - 0.0472).abs() < 1e-3),
        "{alt:?}"
    );
}

#[test]
fn default_heading_hold_stabilises_the_small_fin_ship_on_the_linear_model() {
    // Open loop: the sideslip-yaw divergence of `airship modes` (+0.1475 1/s, quoted in the test
    // vehicle's header); closed loop all stable (docs/scenario-file.md): the slowest root is the
    // longitudinal surge (-0.0178 1/s, which a heading hold does not touch), the slowest lateral
    // one the heading root at -0.0352 1/s. Tolerance 1e-3 1/s as above.
    let m = small_fins();
    let lm = linear::linearize(&m, &trim25(&m), linear::RELATIVE_STEP);
    let open = closed_loop_eigenvalues(&lm, None, None, None).unwrap();
    assert!((max_re(&open) - 0.1475).abs() < 1e-3, "{open:?}");
    let hdg = closed_loop_eigenvalues(&lm, None, None, Some(&HeadingHold::DEFAULT)).unwrap();
    assert!((max_re(&hdg) + 0.0178).abs() < 1e-3, "{hdg:?}");
    assert!(
        hdg.iter()
            .any(|c| (c.re + 0.0352).abs() < 1e-3 && c.im.abs() < 1e-9),
        "{hdg:?}"
    );
}

/// The shipped rudder_step scenario's inputs (scenarios/rudder_step.toml): rudder +10 deg at 5 s.
fn rudder_step_plan(base: airship_core::Inputs, p_only: bool) -> InputPlan {
    InputPlan {
        base,
        signals: vec![Signal {
            command: Command::Rudder,
            shape: Shape::Step {
                start_s: 5.0,
                value: 10f64.to_radians(),
            },
        }],
        speed_hold: p_only.then_some(SpeedHold {
            target_m_s: V25KT,
            gain_n_per_m_s: 10000.0,
        }),
        ..Default::default()
    }
}

/// Largest |airspeed - target| / target over t >= from_s.
fn fly_speed_error(m: &Model, tr: &TrimResult, ctl: &mut dyn Controller, from_s: f64) -> f64 {
    let mut worst: f64 = 0.0;
    sim::simulate_with(
        m,
        &tr.state,
        ctl,
        Integrator::Rk4 { step_s: 0.01 },
        90.0,
        |t, s, _| {
            if t >= from_s {
                worst = worst.max((airspeed(m, s) - V25KT).abs() / V25KT);
            }
            true
        },
    )
    .unwrap();
    worst
}

#[test]
fn pi_speed_hold_holds_the_rudder_step_within_one_percent() {
    // Measured here: the scenario's proportional hold sags by 1.95 % (0.25 m/s; its header
    // estimates 3 %), the PI hold (the same 10 kN/(m/s) plus 2 kN/m of integral) stays within
    // 0.37 %. Asserted: the sag above 1.5 % and the PI hold within 1 % over the whole run (the
    // issue's figure), so the test fails if the integral stops acting.
    let m = common::skyship();
    let tr = trim25(&m);
    let mut p = Autopilot::new(rudder_step_plan(tr.inputs, true), None, None, None);
    let sag = fly_speed_error(&m, &tr, &mut p, 0.0);
    assert!(sag > 0.015, "the proportional hold sags: {sag}");
    let mut pi = Autopilot::new(
        rudder_step_plan(tr.inputs, false),
        Some(speed_pi()),
        None,
        None,
    );
    let err = fly_speed_error(&m, &tr, &mut pi, 0.0);
    assert!(err < 0.01, "PI hold: {err}");
}

#[test]
fn autopilot_with_only_the_plans_speed_hold_flies_the_plan_exactly() {
    // Wrapping a plan adds nothing when no integral or other hold is on: the final state equals
    // the plan flown directly, bit for bit (both add gain x error to the thrust, then 0 x 0).
    let m = common::skyship();
    let tr = trim25(&m);
    let plan = rudder_step_plan(tr.inputs, true);
    let (a, _) = sim::fly(&m, &tr.state, &plan, Integrator::Rk4 { step_s: 0.01 }, 20.0).unwrap();
    let mut ap = Autopilot::new(plan, None, None, None);
    let (b, _) = sim::fly_with(
        &m,
        &tr.state,
        &mut ap,
        Integrator::Rk4 { step_s: 0.01 },
        20.0,
    )
    .unwrap();
    assert_eq!(a.velocity_m_s, b.velocity_m_s);
    assert_eq!(a.position_ned_m, b.position_ned_m);
}

/// Largest heading excursion (rad) from 0 over a flight from the trim with a 0.5 deg/s yaw-rate
/// disturbance at t = 0.
fn heading_excursion(m: &Model, tr: &TrimResult, ctl: &mut dyn Controller, dur: f64) -> f64 {
    let mut s0 = tr.state;
    s0.omega_rad_s.z = 0.5f64.to_radians();
    let mut worst: f64 = 0.0;
    let r = sim::simulate_with(
        m,
        &s0,
        ctl,
        Integrator::Rk4 { step_s: 0.01 },
        dur,
        |_, s, _| {
            worst = worst.max(wrap_angle(s.euler().2).abs());
            true
        },
    );
    match r {
        Ok(_) => worst,
        Err(_) => f64::INFINITY,
    }
}

#[test]
fn heading_hold_makes_straight_flight_possible_on_a_directionally_unstable_ship() {
    // Without the hold the +0.147 1/s divergence doubles the disturbance every 4.7 s: after 60 s
    // the heading is far off (asserted > 30 deg). With the default hold the heading stays within
    // 3 deg (measured 0.34 deg; 3 deg is the "a few degrees").
    let m = small_fins();
    let tr = trim25(&m);
    let plan = InputPlan {
        base: tr.inputs,
        ..Default::default()
    };
    let mut free = Autopilot::new(plan.clone(), None, None, None);
    let off = heading_excursion(&m, &tr, &mut free, 60.0);
    assert!(off > 30f64.to_radians(), "diverges without the hold: {off}");
    let hold = HeadingHold {
        target_rad: 0.0,
        ..HeadingHold::DEFAULT
    };
    let mut held = Autopilot::new(plan, None, None, Some(hold));
    let on = heading_excursion(&m, &tr, &mut held, 120.0);
    assert!(on < 3f64.to_radians(), "held: {} deg", on.to_degrees());
}

#[test]
fn altitude_hold_returns_to_the_target_after_an_elevator_doublet() {
    // A 10 deg elevator doublet at 5 s (half period 5 s). Measured here: without the hold the ship
    // peaks 2.4 m off and stays 0.19 m off at 160 s (the pendulum restores the attitude, not the
    // altitude); with the default hold it peaks 1.0 m off and is back within 1.5 mm. Asserted: free
    // end more than 0.1 m off; held peak below the free peak and end within 0.02 m (the slowest
    // closed-loop root, -0.040 1/s, decays by e^-6 in the 150 s after the doublet: ~2 mm of a
    // 1 m peak; 0.02 m is ten times that).
    let m = common::skyship();
    let tr = trim25(&m);
    let (_, theta, _) = tr.state.euler();
    let plan = InputPlan {
        base: tr.inputs,
        signals: vec![Signal {
            command: Command::Elevator,
            shape: Shape::Doublet {
                start_s: 5.0,
                half_period_s: 5.0,
                amplitude: 10f64.to_radians(),
            },
        }],
        ..Default::default()
    };
    let fly = |ctl: &mut dyn Controller| -> (f64, f64) {
        let mut peak: f64 = 0.0;
        let mut last = 0.0;
        sim::simulate_with(
            &m,
            &tr.state,
            ctl,
            Integrator::Rk4 { step_s: 0.01 },
            160.0,
            |_, s, _| {
                last = -s.position_ned_m.z;
                peak = peak.max(last.abs());
                true
            },
        )
        .unwrap();
        (peak, last)
    };
    let (free_peak, free_end) = fly(&mut Autopilot::new(plan.clone(), None, None, None));
    assert!(free_end.abs() > 0.1, "drifts without the hold: {free_end}");
    let hold = AltitudeHold {
        target_m: 0.0,
        pitch_ref_rad: theta,
        ..AltitudeHold::DEFAULT
    };
    let (peak, end) = fly(&mut Autopilot::new(plan, None, Some(hold), None));
    assert!(peak > 0.1 && peak < free_peak, "{peak} vs {free_peak}");
    assert!(end.abs() < 0.02, "back at the target: {end}");
}

#[test]
fn integral_does_not_wind_up_while_the_rudder_is_saturated() {
    // A heading target 90 deg away saturates the rudder (6 x 1.57 rad asked, 30 deg available)
    // from the first step; the integral must stay at zero while it is saturated.
    let m = common::skyship();
    let tr = trim25(&m);
    let plan = InputPlan {
        base: tr.inputs,
        ..Default::default()
    };
    let hold = HeadingHold {
        target_rad: 90f64.to_radians(),
        ..HeadingHold::DEFAULT
    };
    let mut ap = Autopilot::new(plan, None, None, Some(hold));
    let (s, _) = sim::fly_with(
        &m,
        &tr.state,
        &mut ap,
        Integrator::Rk4 { step_s: 0.01 },
        2.0,
    )
    .unwrap();
    let u = ap.inputs(&m, 2.0, &s);
    assert!(airship_core::limits::applied(&m, &u).1.rudder, "saturated");
    assert_eq!(ap.integrals()[2], 0.0);
    // inputs is pure: the same arguments give the same commands.
    assert_eq!(ap.inputs(&m, 2.0, &s), u);
}

#[test]
fn equilibrium_stability_matches_the_mode_sweep() {
    // modes::equilibrium_stability on the full 8 x 8 linearisation against modes::sweep's
    // block-wise eigenvalues at the same speed (`airship modes` prints the same): at level trim
    // the blocks decouple (Eq. 31), so the eight eigenvalues must agree to rounding (1e-9 1/s).
    use airship_core::modes::{self, Block, Stability};
    let m = common::skyship();
    let st = modes::equilibrium_stability(&m, &trim25(&m)).unwrap();
    assert_eq!(st.roots.len(), 8);
    assert_eq!(st.verdict(), Stability::Stable);
    assert!(st.unstable().is_empty());
    let sweep = modes::sweep(&m, &[V25KT]).unwrap();
    for md in &sweep[0].modes {
        assert!(
            st.roots
                .iter()
                .any(|r| (r.eigenvalue - md.eigenvalue).norm() < 1e-9 && r.block == md.block),
            "{} {:?}",
            md.name,
            md.eigenvalue
        );
    }
    // The small-fin ship: one unstable root, lateral, +0.1475 1/s (its vehicle file's header).
    let m = small_fins();
    let st = modes::equilibrium_stability(&m, &trim25(&m)).unwrap();
    assert_eq!(st.verdict(), Stability::Unstable);
    let un = st.unstable();
    assert_eq!(un.len(), 1);
    assert_eq!(un[0].block, Block::Lateral);
    assert!((un[0].eigenvalue.re - 0.1475).abs() < 1e-3);
    let td = un[0].doubling_time_s().unwrap();
    assert!((td - std::f64::consts::LN_2 / un[0].eigenvalue.re).abs() < 1e-12);
}
