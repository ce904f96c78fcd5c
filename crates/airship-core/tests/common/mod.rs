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
