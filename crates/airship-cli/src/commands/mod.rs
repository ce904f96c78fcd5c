pub mod batch;
pub mod flight;
pub mod linear;
pub mod model;
pub mod validate;
