#![warn(missing_docs)]
//! Airship flight dynamics after Li & Nahon, "Modeling and Simulation of Airship Dynamics",
//! J. Guidance, Control, and Dynamics 30(6), 2007.
//!
//! No I/O here: a [`vehicle::VehicleSpec`] goes in (deserialised by the caller), a
//! [`model::Model`] with every geometry-only quantity precomputed comes out, and
//! [`model::Model::derivative`] / [`model::Model::terms`] evaluate Eq. (1) and each of its terms.
//! See docs/model.md for every term, its equation and sign convention.
//!
//! # Start here
//!
//! The API a program needs, each re-exported at the crate root:
//!
//! | to | use |
//! |---|---|
//! | describe a vehicle | [`VehicleSpec`] (serde; [`VehicleSpec::validate`]) |
//! | build the model | [`Model::new`]; read it through its accessors |
//! | evaluate the dynamics | [`State`], [`Inputs`], [`Model::derivative`], [`Model::terms`] (each term by name, [`Terms::named`]) |
//! | trim | [`trim()`] with a [`TrimRequest`] (settings: [`TrimParams`]) → [`TrimResult`] |
//! | simulate | [`simulate()`] with an [`InputPlan`], or [`simulate_with`] and any [`Controller`] (e.g. [`autopilot::Autopilot`]); [`Integrator`] |
//! | fly in other air | [`Environment`] ([`SteadyAir`] is the default; [`atmosphere::Atmosphere`]) and the `_in` forms |
//! | linearise | [`linearize()`] → [`LinearModel`] (named states, inputs, units); [`linear::bode`] |
//! | modes across speed | [`sweep()`] → [`modes::SpeedModes`]; [`modes::equilibrium_stability`] |
//! | errors | [`Error`] over [`SpecError`], [`TrimError`], [`modes::SweepError`], [`sim::SimError`], [`LinearError`] |
//!
//! The other modules are the building blocks, public so that each physical effect can be tested
//! and read on its own: [`terms`] (one file per effect, each returning a [`Wrench`]), [`factors`]
//! (the empirical curves with their sources), [`hull`], [`fin`], [`mass`], [`mixing`],
//! [`limits`], [`aero`].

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
pub mod turbulence;
pub mod vehicle;

pub use environment::{AirSample, Environment, StandardAir, SteadyAir};
pub use eom::{ControlCache, FinLoad, Inputs, State, StateDot, Term, TermSink, Terms};
pub use error::Error;
pub use linear::{linearize, LinearError, LinearModel};
pub use model::Model;
pub use modes::sweep;
pub use sim::{simulate, simulate_with, Controller, InputPlan, Integrator};
pub use terms::Wrench;
pub use trim::{trim, TrimError, TrimParams, TrimRequest, TrimResult};
pub use vehicle::{SpecError, VehicleSpec};
