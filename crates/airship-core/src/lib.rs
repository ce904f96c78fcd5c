#![warn(missing_docs)]
//! Airship flight dynamics after Li & Nahon, "Modeling and Simulation of Airship Dynamics",
//! J. Guidance, Control, and Dynamics 30(6), 2007.
//!
//! No I/O here: a [`vehicle::VehicleSpec`] goes in (deserialised by the caller), a
//! [`model::Model`] with every geometry-only quantity precomputed comes out, and
//! [`model::Model::derivative`] / [`model::Model::terms`] evaluate Eq. (1) and each of its terms.
//! See docs/model.md for every term, its equation and sign convention.

pub mod aero;
pub mod atmosphere;
pub mod autopilot;
pub mod environment;
pub mod eom;
pub mod error;
pub mod factors;
pub(crate) mod fastmath;
pub mod fin;
pub mod gas;
pub mod hull;
pub mod limits;
pub mod linear;
pub mod mass;
pub mod mixing;
pub mod model;
pub mod modes;
pub(crate) mod quad;
pub mod sim;
pub mod terms;
pub mod trim;
pub mod vehicle;

pub use environment::{AirSample, Environment, StandardAir, SteadyAir};
pub use eom::{ControlCache, Inputs, State, StateDot, Term, TermSink, Terms};
pub use error::Error;
pub use model::Model;
pub use terms::Wrench;
pub use vehicle::{SpecError, VehicleSpec};
