pub mod flight;
pub mod model;
