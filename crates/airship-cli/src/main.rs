//! `airship`: the command-line front end. Thin: it parses arguments and files, calls the library,
//! and prints. Every error a user can cause exits with code 2 and a message naming what is wrong.

use airship_cli::{commands, input};

use airship_core::trim::{AidAxis, TrimVar};
use airship_core::Inputs;
use clap::{Parser, Subcommand};
use input::{parse_speed, parse_sweep, InputError, Sweep};
use std::path::PathBuf;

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
    /// Run a scenario (default: the built-in elevator doublet at 25 kt): writes DIR/time_history.csv
    /// (all states, inputs, airspeed, alpha, beta and every force term) and DIR/response.svg/.png.
    /// A scenario with [turn_sweep] writes DIR/turn_sweep.csv/.svg/.png instead. SCENARIO is a
    /// file or a built-in name (elevator_doublet, rudder_step, steady_turns, lotte_release).
    Simulate {
        scenario: Option<String>,
        /// Output directory.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Override the scenario's duration (s).
        #[arg(long)]
        duration: Option<f64>,
        /// Override the integrator.
        #[arg(long, value_enum)]
        integrator: Option<airship_cli::scenario::IntegratorKind>,
        /// Override the RK4 step (or the adaptive integrator's largest step), s.
        #[arg(long)]
        step: Option<f64>,
        /// Override the adaptive integrator's tolerance.
        #[arg(long)]
        tolerance: Option<f64>,
        /// Fly without writing files; print the run's statistics and final state.
        #[arg(long)]
        no_output: bool,
        /// With --no-output: print the statistics as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Trim in steady straight flight: states, controls and the residual of every equation.
    Trim {
        vehicle: Option<String>,
        #[arg(long, value_parser = parse_speed)]
        speed: f64,
        /// Climb angle (deg).
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        climb: f64,
        /// Steady turn rate (deg/s, positive turning right); the rudder becomes an unknown.
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        turn_rate: f64,
        /// Explicit trim aids the solver may use, comma separated: force_x, force_y, force_z,
        /// moment_x, moment_y, moment_z (reported with the result).
        #[arg(long, value_delimiter = ',')]
        trim_aid: Vec<String>,
        #[arg(long)]
        json: bool,
    },
    /// Steady turns: yaw rate and turn radius for each rudder angle, speed held by thrust
    /// (the form of the paper's Fig. 16). Writes DIR/turn_sweep.csv/.svg/.png.
    Turn {
        vehicle: Option<String>,
        #[arg(long, value_parser = parse_speed)]
        speed: f64,
        /// A:B:STEP in degrees, e.g. -30:30:5.
        #[arg(long, value_parser = parse_sweep, allow_hyphen_values = true)]
        rudder: Sweep,
        #[arg(long, default_value = "out")]
        out: PathBuf,
        #[arg(long)]
        json: bool,
    },
    /// Linearise about level trim by central differences: A, B (and C = I, D = 0) in the paper's
    /// state order [u, w, q, theta, v, p, r, phi]. With --out, also writes A.csv, B.csv, C.csv,
    /// D.csv, linear_model.json and linear_model.m (Octave/MATLAB).
    Linearize {
        vehicle: Option<String>,
        #[arg(long, value_parser = parse_speed)]
        speed: f64,
        #[arg(long)]
        json: bool,
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Stability modes across speed: trim, linearise and eigen-analyse the longitudinal and lateral
    /// blocks at each speed; named modes followed continuously. Writes plots into DIR.
    Modes {
        vehicle: Option<String>,
        /// A:B:STEP in m/s, e.g. 0:30:1.
        #[arg(long, value_parser = parse_sweep)]
        speeds: Sweep,
        #[arg(long)]
        json: bool,
        #[arg(long, default_value = "out")]
        out: PathBuf,
    },
    /// Frequency response (Bode) of one state to one input of the linear model at a speed.
    Bode {
        vehicle: Option<String>,
        #[arg(long, value_parser = parse_speed)]
        speed: f64,
        /// elevator, rudder, aileron, thrust or vectoring.
        #[arg(long, default_value = "elevator")]
        input: String,
        /// u, w, q, theta, v, p, r or phi.
        #[arg(long, default_value = "q")]
        output: String,
        /// Lowest and highest frequency (rad/s) and the number of log-spaced points.
        #[arg(long, default_value_t = 0.01)]
        w_min: f64,
        #[arg(long, default_value_t = 10.0)]
        w_max: f64,
        #[arg(long, default_value_t = 500)]
        points: usize,
        #[arg(long)]
        json: bool,
        #[arg(long, default_value = "out")]
        out: PathBuf,
    },
    /// Run many scenarios, or one scenario over a table of vehicle-parameter variations (e.g. a
    /// Monte-Carlo dispersion), in parallel on all cores; writes DIR/batch_summary.csv.
    Batch {
        /// Scenario files or built-in names (default: the elevator doublet).
        scenarios: Vec<String>,
        /// CSV: optional `run` column, then dotted vehicle fields (mass.total_kg, mass.cg_m[2],
        /// fins[*].stall_angle_deg, ...), one row of values per run.
        #[arg(long)]
        variations: Option<String>,
        #[arg(long)]
        duration: Option<f64>,
        /// Worker threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        #[arg(long, default_value = "out")]
        out: PathBuf,
    },
    /// Check the model against every closed form and published claim we can test (Lamb's factors,
    /// thin-plate fins, flap theory, pendulum, vacuum, wind; the paper's Table 1, Eq. 31, the
    /// Sec. VI.C mode statements, Figs. 14-16): prints id, claim, source, expected, ours,
    /// tolerance and verdict (pass, fail, known-miss) for each check. Exit code 1 if any check
    /// fails (known misses do not count). With --out, writes DIR/validation.html: one
    /// self-contained page (inline SVG plots, no network) with the table, plots and sources.
    Validate {
        /// Print {"checks": [...], "passed": N, "failed": N, ...} as JSON.
        #[arg(long)]
        json: bool,
        /// Directory for validation.html.
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

fn parse_aids(names: &[String]) -> Result<Vec<TrimVar>, InputError> {
    names
        .iter()
        .map(|n| {
            AidAxis::parse(n.trim()).map(TrimVar::Aid).ok_or_else(|| {
                InputError(format!("--trim-aid: `{n}` is not one of force_x, force_y, force_z, moment_x, moment_y, moment_z"))
            })
        })
        .collect()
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
        Command::Forces {
            vehicle,
            speed,
            alpha,
            beta,
            elevator,
            rudder,
            thrust,
            json,
        } => {
            let (_, m) = input::load_vehicle(vehicle.as_deref())?;
            let inputs = Inputs {
                elevator_rad: finite_arg("elevator", elevator)?.to_radians(),
                rudder_rad: finite_arg("rudder", rudder)?.to_radians(),
                thrust_n: finite_arg("thrust", thrust)?,
                ..Default::default()
            };
            commands::model::forces(
                &m,
                speed,
                finite_arg("alpha", alpha)?,
                finite_arg("beta", beta)?,
                &inputs,
                json,
            )
        }
        Command::Aero {
            vehicle,
            speed,
            alpha_sweep,
            json,
        } => {
            let (_, m) = input::load_vehicle(vehicle.as_deref())?;
            commands::model::aero(&m, speed, &alpha_sweep.0, json)
        }
        Command::Simulate {
            scenario,
            out,
            duration,
            integrator,
            step,
            tolerance,
            no_output,
            json,
        } => {
            let opts = commands::flight::SimOptions {
                duration_s: duration,
                step_s: step,
                integrator,
                tolerance,
                no_output,
                json,
            };
            commands::flight::simulate_cmd(scenario.as_deref(), &out, &opts)
        }
        Command::Batch {
            scenarios,
            variations,
            duration,
            threads,
            out,
        } => commands::batch::batch_cmd(&scenarios, variations.as_deref(), duration, threads, &out),
        Command::Trim {
            vehicle,
            speed,
            climb,
            turn_rate,
            trim_aid,
            json,
        } => {
            let (_, m) = input::load_vehicle(vehicle.as_deref())?;
            let (climb, turn) = (
                finite_arg("climb", climb)?,
                finite_arg("turn-rate", turn_rate)?,
            );
            commands::flight::trim_cmd(&m, speed, climb, turn, &parse_aids(&trim_aid)?, json)
        }
        Command::Linearize {
            vehicle,
            speed,
            json,
            out,
        } => {
            let (_, m) = input::load_vehicle(vehicle.as_deref())?;
            commands::linear::linearize_cmd(&m, speed, out.as_deref(), json)
        }
        Command::Modes {
            vehicle,
            speeds,
            json,
            out,
        } => {
            let (_, m) = input::load_vehicle(vehicle.as_deref())?;
            commands::linear::modes_cmd(&m, &speeds.0, &out, json)
        }
        Command::Bode {
            vehicle,
            speed,
            input,
            output,
            w_min,
            w_max,
            points,
            json,
            out,
        } => {
            if !(w_min.is_finite() && w_max.is_finite() && w_min > 0.0 && w_max > w_min) {
                return Err(InputError(
                    "--w-min and --w-max: need 0 < w_min < w_max (rad/s)".into(),
                ));
            }
            if !(2..=100_000).contains(&points) {
                return Err(InputError("--points: between 2 and 100000".into()));
            }
            let (_, m) = input::load_vehicle(vehicle.as_deref())?;
            commands::linear::bode_cmd(
                &m,
                speed,
                &input,
                &output,
                (w_min, w_max, points),
                &out,
                json,
            )
        }
        Command::Turn {
            vehicle,
            speed,
            rudder,
            out,
            json,
        } => {
            let (_, m) = input::load_vehicle(vehicle.as_deref())?;
            commands::flight::turn_cmd(&m, speed, &rudder.0, &out, json)
        }
        Command::Validate { json, out } => {
            let code = commands::validate::validate_cmd(out.as_deref(), json)?;
            if code != 0 {
                let _ = std::io::Write::flush(&mut std::io::stdout());
                std::process::exit(code);
            }
            Ok(())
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
