//! `airship`: the command-line front end. Thin: it parses arguments and files, calls the library,
//! and prints. Every error a user can cause exits with code 2 and a message naming what is wrong.

mod commands;
mod input;
mod output;

use airship_core::Inputs;
use clap::{Parser, Subcommand};
use input::{parse_speed, parse_sweep, InputError, Sweep};

#[derive(Parser)]
#[command(
    name = "airship",
    version,
    about = "Airship flight dynamics after Li & Nahon (2007): aerodynamics, trim, simulation, linear models.",
    long_about = "Airship flight dynamics after Li & Nahon (2007).\n\n\
VEHICLE is a vehicle TOML file or a built-in name (skyship500, lotte, ellipsoid); without it the \
built-in Skyship-500 is used. Speeds are m/s, or with a unit: 25kt, 90km/h, 12m/s."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print the resolved vehicle: geometry, volume, CV, mass, fins, thrusters, environment.
    Vehicle {
        vehicle: Option<String>,
        #[arg(long)]
        json: bool,
    },
    /// Print the added-mass matrices of hull, fins and total (6x6, order u v w p q r, about the CV).
    AddedMass {
        vehicle: Option<String>,
        #[arg(long)]
        json: bool,
    },
    /// Every force term, by name, at a steady condition (no rotation, level attitude).
    Forces {
        vehicle: Option<String>,
        /// Airspeed (m/s, or e.g. 25kt).
        #[arg(long, value_parser = parse_speed)]
        speed: f64,
        /// Angle of attack (deg).
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        alpha: f64,
        /// Sideslip angle (deg).
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        beta: f64,
        /// Elevator (deg, trailing edge down positive).
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        elevator: f64,
        /// Rudder (deg, trailing edge left positive).
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        rudder: f64,
        /// Total thrust command (N).
        #[arg(long, default_value_t = 0.0)]
        thrust: f64,
        #[arg(long)]
        json: bool,
    },
    /// Normal-force and pitching-moment coefficients vs angle of attack, bare hull and hull with
    /// fins (the form of the paper's Fig. 13).
    Aero {
        vehicle: Option<String>,
        #[arg(long, value_parser = parse_speed)]
        speed: f64,
        /// A:B:STEP in degrees, e.g. 0:20:2.
        #[arg(long, value_parser = parse_sweep, allow_hyphen_values = true)]
        alpha_sweep: Sweep,
        #[arg(long)]
        json: bool,
    },
}

fn finite_arg(name: &str, v: f64) -> Result<f64, InputError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(InputError(format!("--{name}: must be a finite number")))
    }
}

fn run(cli: Cli) -> Result<(), InputError> {
    match cli.command {
        Command::Vehicle { vehicle, json } => {
            let (spec, m) = input::load_vehicle(vehicle.as_deref())?;
            commands::model::vehicle(&spec, &m, json)
        }
        Command::AddedMass { vehicle, json } => {
            let (_, m) = input::load_vehicle(vehicle.as_deref())?;
            commands::model::added_mass(&m, json)
        }
        Command::Forces { vehicle, speed, alpha, beta, elevator, rudder, thrust, json } => {
            let (_, m) = input::load_vehicle(vehicle.as_deref())?;
            let inputs = Inputs {
                elevator_rad: finite_arg("elevator", elevator)?.to_radians(),
                rudder_rad: finite_arg("rudder", rudder)?.to_radians(),
                thrust_n: finite_arg("thrust", thrust)?,
                ..Default::default()
            };
            commands::model::forces(&m, speed, finite_arg("alpha", alpha)?, finite_arg("beta", beta)?, &inputs, json)
        }
        Command::Aero { vehicle, speed, alpha_sweep, json } => {
            let (_, m) = input::load_vehicle(vehicle.as_deref())?;
            commands::model::aero(&m, speed, &alpha_sweep.0, json)
        }
    }
}

fn main() {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            std::process::exit(code);
        }
    };
    if let Err(e) = run(cli) {
        eprintln!("error: {e}");
        std::process::exit(2);
    }
}
