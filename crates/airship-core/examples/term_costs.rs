//! Rough cost of each term of the state derivative, for profiling (not a benchmark: use
//! `cargo bench` for the figures). `cargo run --release -p airship-core --example term_costs`.
use airship_core::terms::{added_mass, gravity, inertia, AirMotion};
use airship_core::{Inputs, Model, State, VehicleSpec};
use nalgebra::{UnitQuaternion, Vector3};
use std::hint::black_box;
use std::time::Instant;
fn main() {
    let spec: VehicleSpec =
        toml::from_str(include_str!("../../../vehicles/skyship500.toml")).unwrap();
    let m = Model::new(&spec).unwrap();
    let blocks = added_mass::Blocks::of(m.added_mass());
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
    let air = AirMotion {
        v_air: s.velocity_m_s,
        omega: s.omega_rad_s,
    };
    let n = 2_000_000;
    macro_rules! t {
        ($name:expr, $e:expr) => {{
            let t0 = Instant::now();
            for _ in 0..n {
                black_box($e);
            }
            println!(
                "{:30} {:8.1} ns",
                $name,
                t0.elapsed().as_nanos() as f64 / n as f64
            );
        }};
    }
    t!("derivative", m.derivative(black_box(&s), black_box(&u)));
    let mut cache = airship_core::ControlCache::new(&m);
    t!(
        "derivative, inputs cached",
        m.derivative_cached(black_box(&s), black_box(&u), &mut cache)
    );
    t!("terms", m.terms(black_box(&s), black_box(&u)));
    t!(
        "gravity",
        gravity::gravity(
            m.mass_kg(),
            m.gravity_m_s2(),
            &m.cg_m(),
            black_box(&Vector3::z())
        )
    );
    t!(
        "inertial",
        inertia::inertial(
            m.mass_kg(),
            &m.cg_m(),
            m.inertia_cv(),
            black_box(&s.velocity_m_s),
            &s.omega_rad_s
        )
    );
    t!("coupling", added_mass::coupling(&blocks, black_box(&air)));
    t!("crossflow", m.crossflow().eval(1.225, black_box(&air)));
    t!("fin flow x4", {
        let mut a = 0.0;
        for f in m.fins() {
            a += f.aero.flow(1.225, black_box(&air)).alpha;
        }
        a
    });
    let flows: Vec<_> = m.fins().iter().map(|f| f.aero.flow(1.225, &air)).collect();
    t!("fin normal x4", {
        let mut a = airship_core::Wrench::ZERO;
        for (f, fl) in m.fins().iter().zip(&flows) {
            a += f.aero.normal_force(black_box(fl));
        }
        a
    });
    t!("fin downwash x4", {
        let mut a = airship_core::Wrench::ZERO;
        for (f, fl) in m.fins().iter().zip(&flows) {
            a += f.downwash.eval(&f.aero, black_box(fl));
        }
        a
    });
    t!("fin axial x4", {
        let mut a = airship_core::Wrench::ZERO;
        for (f, fl) in m.fins().iter().zip(&flows) {
            a += f.aero.axial_drag(1.225, black_box(fl));
        }
        a
    });
    t!("flap x4", {
        let mut a = airship_core::Wrench::ZERO;
        for (f, fl) in m.fins().iter().zip(&flows) {
            if let Some(fp) = &f.flap {
                a += fp.eval(1.225, black_box(fl), 0.05);
            }
        }
        a
    });
    t!("thrust x2", {
        let mut a = airship_core::Wrench::ZERO;
        for th in m.thrusters() {
            a += th.eval(black_box(2000.0), 0.0);
        }
        a
    });
    t!(
        "mass inverse",
        m.total_mass_inverse() * black_box(nalgebra::Vector6::repeat(1.0))
    );
}
