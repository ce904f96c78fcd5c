//! `airship`: the command-line front end. Thin: it parses arguments and files, calls the library,
//! and prints. Exit codes are in `airship_cli::error` and the README: 0 every result exists, 1 a
//! validation check failed, 2 bad input or no result, 3 partial results, 4 an output could not be
//! written, 130/143 interrupted, 141 stdout closed by its reader.

use airship_cli::error::Failure;
use airship_cli::units::{parse_speed_arg, SpeedArg};
use airship_cli::{commands, input};

use airship_core::trim::{AidAxis, TrimVar};
use airship_core::Inputs;
use clap::{Parser, Subcommand};
use input::{parse_sweep, InputError, Sweep};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "airship",
    version,
    about = "Airship flight dynamics after Li & Nahon (2007): aerodynamics, trim, simulation, linear models.",
    long_about = "Airship flight dynamics after Li & Nahon (2007).\n\n\
VEHICLE is a vehicle TOML file or a built-in name (skyship500, lotte, ellipsoid); without it the \
built-in Skyship-500 is used. Speeds are m/s, or with a unit: 25kt, 90km/h, 12m/s.\n\n\
Files are written only with --out DIR, as one set: into a staging folder beside DIR, moved into \
DIR when every file is complete (a failed or interrupted run leaves DIR as it was). --json always \
prints JSON on stdout.\n\n\
Exit codes: 0 every requested result exists; 1 `validate`: a check failed; 2 bad input, or no \
result (no trim, a diverging run); 3 partial result (some sweep points or batch runs failed; \
each is reported and marked in the output); 4 an output could not be written; 130/143 \
interrupted by SIGINT/SIGTERM (nothing written); 141 stdout closed by its reader."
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
        /// Altitude (m, -5000..51000): report the air there and the static balance (buoyancy,
        /// weight, heaviness; with [gas] the gas, ballonet fill and pressure height). A vehicle with
        /// a fixed air_density_kg_m3 takes the standard day's air there (a note on stderr).
        #[arg(long, allow_hyphen_values = true)]
        altitude: Option<f64>,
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
        /// Altitude (m, -5000..51000; geometric, = -down): the model at that altitude's air
        /// (standard atmosphere; a vehicle with a fixed air_density_kg_m3 takes the standard day's
        /// air there, with a note on stderr) and, with [gas], the gas's state there.
        #[arg(long, allow_hyphen_values = true)]
        altitude: Option<f64>,
        /// Airspeed (m/s, or e.g. 25kt).
        #[arg(long, value_parser = parse_speed_arg, allow_hyphen_values = true)]
        speed: SpeedArg,
        /// Angle of attack (deg, -180..180).
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        alpha: f64,
        /// Sideslip angle (deg, -90..90).
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        beta: f64,
        /// Elevator (deg, trailing edge down positive).
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        elevator: f64,
        /// Rudder (deg, trailing edge left positive).
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        rudder: f64,
        /// Total thrust command (N). Commands beyond an actuator's limit are applied at the limit
        /// and reported (`controls`, `saturated`).
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        thrust: f64,
        #[arg(long)]
        json: bool,
    },
    /// Normal-force and pitching-moment coefficients vs angle of attack, bare hull and hull with
    /// fins (the form of the paper's Fig. 13).
    Aero {
        vehicle: Option<String>,
        #[arg(long, value_parser = parse_speed_arg, allow_hyphen_values = true)]
        speed: SpeedArg,
        /// A:B:STEP in degrees, e.g. 0:20:2.
        #[arg(long, value_parser = parse_sweep, allow_hyphen_values = true)]
        alpha_sweep: Sweep,
        #[arg(long)]
        json: bool,
    },
    /// Run a scenario (default: the built-in elevator doublet at 25 kt) and print its statistics.
    /// With --out DIR, also writes DIR/time_history.csv (all states, inputs as applied, air data,
    /// every force term, then the raw commands and a saturation column) and
    /// DIR/response.svg/.png. A scenario with [turn_sweep] gives the steady-turn table instead
    /// (DIR/turn_sweep.csv/.svg/.png with --out). SCENARIO is a file or a built-in name
    /// (elevator_doublet, rudder_step, steady_turns, lotte_release, moderate_turbulence). A
    /// scenario's [turbulence], [[gusts]] and [wind_profile] fly it through a frozen turbulence
    /// field, discrete gusts and shear (the CSV then ends with the wind at the CV).
    Simulate {
        scenario: Option<String>,
        /// Output directory (nothing is written without it).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override the scenario's duration (s).
        #[arg(long, allow_hyphen_values = true)]
        duration: Option<f64>,
        /// Override the integrator.
        #[arg(long, value_enum)]
        integrator: Option<airship_cli::scenario::IntegratorKind>,
        /// Override the RK4 step (or the adaptive integrator's largest step), s. Must not exceed
        /// the duration or the shortest feature of the inputs (a doublet's half period, ...).
        #[arg(long, allow_hyphen_values = true)]
        step: Option<f64>,
        /// Override the adaptive integrator's tolerance.
        #[arg(long, allow_hyphen_values = true)]
        tolerance: Option<f64>,
        /// Write no files (the default without --out; kept for scripts, refused with --out).
        #[arg(long, conflicts_with = "out")]
        no_output: bool,
        /// Print the run's summary (statistics, final state, saturation, files) as JSON.
        #[arg(long)]
        json: bool,
        /// Refuse a run whose time history would be larger than this (MiB), before it starts.
        #[arg(long, default_value_t = 1024.0, allow_hyphen_values = true)]
        max_output_mib: f64,
        /// Refuse a run that would take more integration steps than this.
        #[arg(long, default_value_t = 100_000_000.0, allow_hyphen_values = true)]
        max_steps: f64,
    },
    /// Trim in steady straight flight: states, controls and the residual of every equation, and
    /// the stability of the equilibrium found (eigenvalues of its linearisation; an unstable one
    /// is said plainly: a simulation will depart from it). JSON: `stability` with `verdict`
    /// (stable, neutral, unstable), `stable`, `eigenvalues` [{re, im, block, stability}] (1/s)
    /// and `unstable` [{re, im, block, doubling_time_s, frequency_rad_s}].
    Trim {
        vehicle: Option<String>,
        /// Altitude (m, -5000..51000; geometric, = -down): the model at that altitude's air
        /// (standard atmosphere; a vehicle with a fixed air_density_kg_m3 takes the standard day's
        /// air there, with a note on stderr) and, with [gas], the gas's state there.
        #[arg(long, allow_hyphen_values = true)]
        altitude: Option<f64>,
        #[arg(long, value_parser = parse_speed_arg, allow_hyphen_values = true)]
        speed: SpeedArg,
        /// Climb angle (deg, -89..89).
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        climb: f64,
        /// Steady turn rate (deg/s, -90..90, positive turning right); the rudder becomes an
        /// unknown.
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        turn_rate: f64,
        /// Explicit trim aids the solver may use, comma separated: force_x, force_y, force_z,
        /// moment_x, moment_y, moment_z (reported with the result; each at most once).
        #[arg(long, value_delimiter = ',')]
        trim_aid: Vec<String>,
        #[arg(long)]
        json: bool,
    },
    /// Steady turns: yaw rate and turn radius for each rudder angle, speed held by thrust
    /// (the form of the paper's Fig. 16). With --out, writes DIR/turn_sweep.csv/.svg/.png. A
    /// rudder beyond the limit is applied at the limit and flagged; a rudder angle that cannot
    /// be trimmed is reported and left empty (null in JSON), and the exit code is 3. Each turn
    /// found is reported stable or unstable (JSON `stability`, one per rudder angle, as in `trim`;
    /// null for an angle without a turn).
    Turn {
        vehicle: Option<String>,
        /// Altitude (m, -5000..51000; geometric, = -down): the model at that altitude's air
        /// (standard atmosphere; a vehicle with a fixed air_density_kg_m3 takes the standard day's
        /// air there, with a note on stderr) and, with [gas], the gas's state there.
        #[arg(long, allow_hyphen_values = true)]
        altitude: Option<f64>,
        #[arg(long, value_parser = parse_speed_arg, allow_hyphen_values = true)]
        speed: SpeedArg,
        /// A:B:STEP in degrees, e.g. -30:30:5.
        #[arg(long, value_parser = parse_sweep, allow_hyphen_values = true)]
        rudder: Sweep,
        /// Output directory (nothing is written without it).
        #[arg(long)]
        out: Option<PathBuf>,
        #[arg(long)]
        json: bool,
    },
    /// Linearise about level trim by central differences: A, B (and C = I, D = 0) in the paper's
    /// state order [u, w, q, theta, v, p, r, phi]. With --out, also writes A.csv, B.csv, C.csv,
    /// D.csv, linear_model.json and linear_model.m (Octave/MATLAB).
    Linearize {
        vehicle: Option<String>,
        /// Altitude (m, -5000..51000; geometric, = -down): the model at that altitude's air
        /// (standard atmosphere; a vehicle with a fixed air_density_kg_m3 takes the standard day's
        /// air there, with a note on stderr) and, with [gas], the gas's state there.
        #[arg(long, allow_hyphen_values = true)]
        altitude: Option<f64>,
        #[arg(long, value_parser = parse_speed_arg, allow_hyphen_values = true)]
        speed: SpeedArg,
        #[arg(long)]
        json: bool,
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Stability modes across speed: trim, linearise and eigen-analyse the longitudinal and lateral
    /// blocks at each speed; each mode named from its own eigenvector and flagged stable, neutral or
    /// unstable. With --out, writes DIR/modes.csv and the plots. A speed that cannot be trimmed is
    /// reported and skipped, and the exit code is 3.
    Modes {
        vehicle: Option<String>,
        /// Altitude (m, -5000..51000; geometric, = -down): the model at that altitude's air
        /// (standard atmosphere; a vehicle with a fixed air_density_kg_m3 takes the standard day's
        /// air there, with a note on stderr) and, with [gas], the gas's state there.
        #[arg(long, allow_hyphen_values = true)]
        altitude: Option<f64>,
        /// A:B:STEP in m/s, e.g. 0:30:1.
        #[arg(long, value_parser = parse_sweep, allow_hyphen_values = true)]
        speeds: Sweep,
        #[arg(long)]
        json: bool,
        /// Output directory (nothing is written without it).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Frequency response (Bode) of one state to one input of the linear model at a speed. With
    /// --out, writes DIR/bode.svg/.png of that response. An input that has no effect on the
    /// output is refused (its magnitude would be -inf dB).
    Bode {
        vehicle: Option<String>,
        /// Altitude (m, -5000..51000; geometric, = -down): the model at that altitude's air
        /// (standard atmosphere; a vehicle with a fixed air_density_kg_m3 takes the standard day's
        /// air there, with a note on stderr) and, with [gas], the gas's state there.
        #[arg(long, allow_hyphen_values = true)]
        altitude: Option<f64>,
        #[arg(long, value_parser = parse_speed_arg, allow_hyphen_values = true)]
        speed: SpeedArg,
        /// elevator, rudder, aileron, thrust or vectoring.
        #[arg(long, default_value = "elevator")]
        input: String,
        /// u, w, q, theta, v, p, r or phi.
        #[arg(long, default_value = "q")]
        output: String,
        /// Lowest and highest frequency (rad/s, within 1e-6..1e6) and the number of log-spaced
        /// points (2..100000).
        #[arg(long, default_value_t = 0.01)]
        w_min: f64,
        #[arg(long, default_value_t = 10.0)]
        w_max: f64,
        #[arg(long, default_value_t = 500)]
        points: usize,
        #[arg(long)]
        json: bool,
        /// Output directory (nothing is written without it).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Run many scenarios, or one scenario over a table of vehicle-parameter variations (e.g. a
    /// Monte-Carlo dispersion), in parallel on all cores. Prints the summary table (CSV) on
    /// stdout, or with --out writes DIR/batch_summary.csv. A failed run is reported, its status
    /// says why and its numbers are empty; the exit code is then 3 (2 if every run failed).
    Batch {
        /// Scenario files or built-in names (default: the elevator doublet).
        scenarios: Vec<String>,
        /// CSV: optional `run` column, then dotted vehicle fields (mass.total_kg, mass.cg_m[2],
        /// fins[*].stall_angle_deg, ...), one row of values per run; a `turbulence.seed` column
        /// sets the scenario's turbulence seed per run (a dispersion over turbulence).
        #[arg(long)]
        variations: Option<String>,
        #[arg(long, allow_hyphen_values = true)]
        duration: Option<f64>,
        /// Worker threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Output directory (without it the summary is printed on stdout).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// The International Standard Atmosphere (ISO 2533 / US Standard Atmosphere 1976) at each
    /// altitude: temperature, pressure, density, speed of sound. JSON: arrays `altitude_m`,
    /// `temperature_k`, `pressure_pa`, `density_kg_m3`, `speed_of_sound_m_s`. Altitudes outside
    /// -5000..51000 m are refused.
    Atmosphere {
        /// A:B:STEP in metres (geometric altitude), e.g. 0:20000:1000.
        #[arg(long, value_parser = parse_sweep, allow_hyphen_values = true)]
        altitudes: Sweep,
        /// Temperature offset from the standard day (K, -100..100): the temperature shifts at
        /// every altitude, the pressure stays the standard day's.
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        temperature_offset: f64,
        #[arg(long)]
        json: bool,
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
    let mut out: Vec<TrimVar> = Vec::new();
    for n in names {
        let a = AidAxis::parse(n.trim()).map(TrimVar::Aid).ok_or_else(|| {
            InputError(format!("--trim-aid: `{n}` is not one of force_x, force_y, force_z, moment_x, moment_y, moment_z"))
        })?;
        if out.contains(&a) {
            return Err(InputError(format!(
                "--trim-aid: `{}` is given more than once",
                n.trim()
            )));
        }
        out.push(a);
    }
    Ok(out)
}

/// A finite value within [lo, hi] (the flag's documented range).
fn ranged_arg(name: &str, v: f64, lo: f64, hi: f64, unit: &str) -> Result<f64, InputError> {
    finite_arg(name, v)?;
    if (lo..=hi).contains(&v) {
        Ok(v)
    } else {
        let show = |x: f64| {
            if x == 0.0 || (1e-4..1e9).contains(&x.abs()) {
                format!("{x}")
            } else {
                format!("{x:e}")
            }
        };
        Err(InputError(format!(
            "--{name}: {} {unit} is outside {}..{} {unit}",
            show(v),
            show(lo),
            show(hi)
        )))
    }
}

fn finite_arg(name: &str, v: f64) -> Result<f64, InputError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(InputError(format!("--{name}: must be a finite number")))
    }
}

fn run(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Vehicle {
            vehicle,
            altitude,
            json,
        } => {
            let (spec, m) = input::load_vehicle(vehicle.as_deref())?;
            let m = input::at_altitude(m, altitude)?;
            Ok(commands::model::vehicle(&spec, &m, json)?)
        }
        Command::AddedMass { vehicle, json } => {
            let (_, m) = input::load_vehicle(vehicle.as_deref())?;
            Ok(commands::model::added_mass(&m, json)?)
        }
        Command::Forces {
            vehicle,
            altitude,
            speed,
            alpha,
            beta,
            elevator,
            rudder,
            thrust,
            json,
        } => {
            let (alpha, beta) = (
                ranged_arg("alpha", alpha, -180.0, 180.0, "deg")?,
                ranged_arg("beta", beta, -90.0, 90.0, "deg")?,
            );
            let (_, m) = input::load_vehicle(vehicle.as_deref())?;
            let m = input::at_altitude(m, altitude)?;
            let inputs = Inputs {
                elevator_rad: ranged_arg("elevator", elevator, -360.0, 360.0, "deg")?.to_radians(),
                rudder_rad: ranged_arg("rudder", rudder, -360.0, 360.0, "deg")?.to_radians(),
                thrust_n: finite_arg("thrust", thrust)?,
                ..Default::default()
            };
            Ok(commands::model::forces(
                &m, speed.m_s, alpha, beta, &inputs, json,
            )?)
        }
        Command::Aero {
            vehicle,
            speed,
            alpha_sweep,
            json,
        } => {
            if let Some(a) = alpha_sweep.0.iter().find(|a| a.abs() > 180.0) {
                return Err(
                    InputError(format!("--alpha-sweep: {a} deg is outside -180..180 deg")).into(),
                );
            }
            let (_, m) = input::load_vehicle(vehicle.as_deref())?;
            Ok(commands::model::aero(&m, speed.m_s, &alpha_sweep.0, json)?)
        }
        Command::Simulate {
            scenario,
            out,
            duration,
            integrator,
            step,
            tolerance,
            no_output: _,
            json,
            max_output_mib,
            max_steps,
        } => {
            let opts = commands::flight::SimOptions {
                duration_s: duration,
                step_s: step,
                integrator,
                tolerance,
                json,
                max_output_bytes: ranged_arg("max-output-mib", max_output_mib, 0.0, 1e9, "MiB")?
                    * 1048576.0,
                max_steps: ranged_arg("max-steps", max_steps, 1.0, 1e15, "steps")?,
            };
            commands::flight::simulate_cmd(scenario.as_deref(), out.as_deref(), &opts)
        }
        Command::Batch {
            scenarios,
            variations,
            duration,
            threads,
            out,
        } => commands::batch::batch_cmd(
            &scenarios,
            variations.as_deref(),
            duration,
            threads,
            out.as_deref(),
        ),
        Command::Trim {
            vehicle,
            altitude,
            speed,
            climb,
            turn_rate,
            trim_aid,
            json,
        } => {
            let (climb, turn) = (
                ranged_arg("climb", climb, -89.0, 89.0, "deg")?,
                ranged_arg("turn-rate", turn_rate, -90.0, 90.0, "deg/s")?,
            );
            let aids = parse_aids(&trim_aid)?;
            let (_, m) = input::load_vehicle(vehicle.as_deref())?;
            let m = input::at_altitude(m, altitude)?;
            Ok(commands::flight::trim_cmd(
                &m, speed.m_s, climb, turn, &aids, json,
            )?)
        }
        Command::Linearize {
            vehicle,
            altitude,
            speed,
            json,
            out,
        } => {
            let (_, m) = input::load_vehicle(vehicle.as_deref())?;
            let m = input::at_altitude(m, altitude)?;
            commands::linear::linearize_cmd(&m, &speed, out.as_deref(), json)
        }
        Command::Modes {
            vehicle,
            altitude,
            speeds,
            json,
            out,
        } => {
            let (_, m) = input::load_vehicle(vehicle.as_deref())?;
            let m = input::at_altitude(m, altitude)?;
            commands::linear::modes_cmd(&m, &speeds.0, out.as_deref(), json)
        }
        Command::Bode {
            vehicle,
            altitude,
            speed,
            input,
            output,
            w_min,
            w_max,
            points,
            json,
            out,
        } => {
            let (lo, hi) = commands::linear::BODE_RANGE_RAD_S;
            if !(w_min.is_finite()
                && w_max.is_finite()
                && w_min >= lo
                && w_max <= hi
                && w_max > w_min)
            {
                return Err(InputError(format!(
                    "--w-min and --w-max: need {lo:e} <= w_min < w_max <= {hi:e} rad/s (got {w_min:e} and {w_max:e})"
                ))
                .into());
            }
            if !(2..=100_000).contains(&points) {
                return Err(InputError("--points: between 2 and 100000".into()).into());
            }
            let (_, m) = input::load_vehicle(vehicle.as_deref())?;
            let m = input::at_altitude(m, altitude)?;
            commands::linear::bode_cmd(
                &m,
                &speed,
                &input,
                &output,
                (w_min, w_max, points),
                out.as_deref(),
                json,
            )
        }
        Command::Turn {
            vehicle,
            altitude,
            speed,
            rudder,
            out,
            json,
        } => {
            let (_, m) = input::load_vehicle(vehicle.as_deref())?;
            let m = input::at_altitude(m, altitude)?;
            commands::flight::turn_cmd(&m, &speed, &rudder.0, out.as_deref(), json)
        }
        Command::Atmosphere {
            altitudes,
            temperature_offset,
            json,
        } => {
            let dt = ranged_arg("temperature-offset", temperature_offset, -100.0, 100.0, "K")?;
            Ok(commands::model::atmosphere_cmd(&altitudes.0, dt, json)?)
        }
        Command::Validate { json, out } => {
            let code = commands::validate::validate_cmd(out.as_deref(), json)?;
            if code != 0 {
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
    airship_cli::files::install_signal_handler();
    if let Err(e) = run(cli) {
        match e {
            Failure::Partial(_) => airship_cli::warn!("partial result: {e}"),
            _ => airship_cli::warn!("error: {e}"),
        }
        std::process::exit(e.exit_code());
    }
}
