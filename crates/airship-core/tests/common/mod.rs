#![allow(dead_code)]
use airship_core::{Model, VehicleSpec};

pub fn spec(text: &str) -> VehicleSpec {
    toml::from_str(text).expect("vehicle file parses")
}
pub fn skyship_spec() -> VehicleSpec {
    spec(include_str!("../../../../vehicles/skyship500.toml"))
}
pub fn lotte_spec() -> VehicleSpec {
    spec(include_str!("../../../../vehicles/lotte.toml"))
}
pub fn ellipsoid_spec() -> VehicleSpec {
    spec(include_str!("../../../../vehicles/ellipsoid.toml"))
}
pub fn skyship() -> Model {
    Model::new(&skyship_spec()).unwrap()
}
pub fn lotte() -> Model {
    Model::new(&lotte_spec()).unwrap()
}
pub fn ellipsoid() -> Model {
    Model::new(&ellipsoid_spec()).unwrap()
}
/// The Skyship-500 with its fins turned to a + tail (lower, starboard, upper, port) and the
/// plus tail's mixing (rudder on the vertical fins, elevator on the horizontal ones, gain 1), for
/// tests of a single fin's term whose closed form is simplest with the fin normal along an axis.
pub fn plus_tail_skyship() -> Model {
    let mut s = skyship_spec();
    for (f, (roll, elev, rud)) in s.fins.iter_mut().zip([
        (0.0, 0.0, 1.0),
        (90.0, 1.0, 0.0),
        (180.0, 0.0, -1.0),
        (270.0, -1.0, 0.0),
    ]) {
        f.roll_angle_deg = roll;
        let c = f.control.as_mut().expect("the Skyship's fins have flaps");
        c.elevator_gain = Some(elev);
        c.rudder_gain = Some(rud);
    }
    Model::new(&s).unwrap()
}

/// m/s per knot (1852 m / 3600 s, exact by definition).
pub const KT: f64 = 0.514_444_444_444_444_4;

pub fn thruster_spec(text: &str) -> airship_core::vehicle::ThrusterSpec {
    toml::from_str(text).expect("thruster parses")
}

/// The Skyship-500 rearranged like a Zeppelin NT's propulsion: the two side ducts vectored
/// together by the shared command, an aft propeller that swivels with the elevator, and a
/// lateral tail thruster on the rudder fading from 5 kt to 35 kt (JSBSim's ZLT-NT). The numbers
/// (thrusts, positions, shares) are ESTIMATES for the tests, not the NT's data.
pub fn nt_like_spec() -> VehicleSpec {
    let mut s = skyship_spec();
    s.thrusters[0].share = 0.35;
    s.thrusters[1].share = 0.35;
    s.thrusters.push(thruster_spec(
        r#"name = "aft"
position_m = [-25.0, 0.0, 0.0]
max_thrust_n = 4000.0
share = 0.3
vector_min_deg = 0.0
vector_max_deg = 90.0
vectoring = "elevator"
vectoring_gain = 2.0
thrust_vs_airspeed = { airspeed_m_s = [0.0, 20.0], max_thrust_fraction = [1.0, 0.5] }
"#,
    ));
    s.thrusters.push(thruster_spec(&format!(
        r#"name = "lateral"
position_m = [-25.0, 0.0, 0.0]
max_thrust_n = 1000.0
command = "rudder"
rudder_full_deg = 20.0
fade_start_m_s = {}
fade_end_m_s = {}
"#,
        5.0 * KT,
        35.0 * KT
    )));
    s.drag_bodies.push(airship_core::vehicle::DragBodySpec {
        name: "gondola".into(),
        position_m: [2.0, 0.0, 7.0],
        cd_area_m2: 3.0,
    });
    s
}
