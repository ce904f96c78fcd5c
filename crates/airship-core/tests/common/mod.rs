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
