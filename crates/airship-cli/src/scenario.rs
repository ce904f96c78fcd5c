//! Scenario files (TOML): vehicle, initial trim, inputs, controllers, duration, step, outputs.
//! See docs/scenario-file.md for every field.

use crate::input::{self, InputError, Source};
use airship_core::sim::{Command, InputPlan, Integrator, Schedule, Shape, Signal, SpeedHold};
use airship_core::trim::{AidAxis, TrimVar};
use serde::Deserialize;
use std::path::{Path, PathBuf};

pub const BUILTIN_SCENARIOS: [(&str, &str); 3] = [
    (
        "elevator_doublet",
        include_str!("../../../scenarios/elevator_doublet.toml"),
    ),
    (
        "rudder_step",
        include_str!("../../../scenarios/rudder_step.toml"),
    ),
    (
        "steady_turns",
        include_str!("../../../scenarios/steady_turns.toml"),
    ),
];

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioSpec {
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// Built-in vehicle name or a path relative to the scenario file.
    pub vehicle: String,
    pub duration_s: Option<f64>,
    #[serde(default)]
    pub integrator: IntegratorKind,
    /// RK4 step, or the adaptive integrator's largest step (s).
    pub step_s: Option<f64>,
    /// Adaptive integrator tolerance (relative and absolute).
    pub tolerance: Option<f64>,
    /// Time between CSV rows (s); default: every step.
    pub output_interval_s: Option<f64>,
    /// Override of the vehicle's steady wind (NED, m/s).
    pub wind_ned_m_s: Option<[f64; 3]>,
    pub trim: TrimSpec,
    #[serde(default)]
    pub inputs: Vec<InputSpec>,
    pub schedule: Option<ScheduleSpec>,
    pub speed_hold: Option<SpeedHoldSpec>,
    pub turn_sweep: Option<TurnSweepSpec>,
}

#[derive(Debug, Clone, Copy, Deserialize, Default, PartialEq, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum IntegratorKind {
    #[default]
    Rk4,
    Adaptive,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrimSpec {
    pub speed_m_s: f64,
    #[serde(default)]
    pub climb_deg: f64,
    /// Explicit trim aids (external force/moment axes the trim may use), reported with the trim.
    #[serde(default)]
    pub aids: Vec<String>,
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq)]
#[serde(rename_all = "snake_case")]
pub enum CommandName {
    ElevatorDeg,
    RudderDeg,
    AileronDeg,
    ThrustN,
    VectoringDeg,
}

impl CommandName {
    pub fn command(&self) -> Command {
        match self {
            CommandName::ElevatorDeg => Command::Elevator,
            CommandName::RudderDeg => Command::Rudder,
            CommandName::AileronDeg => Command::Aileron,
            CommandName::ThrustN => Command::Thrust,
            CommandName::VectoringDeg => Command::Vectoring,
        }
    }
    /// Factor from the file's unit to SI (deg -> rad).
    pub fn to_si(&self) -> f64 {
        if *self == CommandName::ThrustN {
            1.0
        } else {
            std::f64::consts::PI / 180.0
        }
    }
    pub fn parse(s: &str) -> Option<CommandName> {
        Some(match s {
            "elevator_deg" => CommandName::ElevatorDeg,
            "rudder_deg" => CommandName::RudderDeg,
            "aileron_deg" => CommandName::AileronDeg,
            "thrust_n" => CommandName::ThrustN,
            "vectoring_deg" => CommandName::VectoringDeg,
            _ => return None,
        })
    }
}

/// An input signal added to the trim value of its command (units as the command name says).
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum InputSpec {
    Step {
        command: CommandName,
        start_s: f64,
        value: f64,
    },
    Ramp {
        command: CommandName,
        start_s: f64,
        end_s: f64,
        value: f64,
    },
    Doublet {
        command: CommandName,
        start_s: f64,
        half_period_s: f64,
        amplitude: f64,
    },
    SineSweep {
        command: CommandName,
        start_s: f64,
        end_s: f64,
        f0_hz: f64,
        f1_hz: f64,
        amplitude: f64,
    },
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScheduleSpec {
    /// CSV path relative to the scenario file: a `time_s` column and any of the command columns.
    pub file: String,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeedHoldSpec {
    pub gain_n_per_m_s: f64,
    /// Default: the trim speed.
    pub target_m_s: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TurnSweepSpec {
    /// [from, to, step] in degrees.
    pub rudder_deg: [f64; 3],
}

/// A scenario ready to run.
pub struct Scenario {
    pub spec: ScenarioSpec,
    pub vehicle_source: Source,
    pub plan: InputPlan,
    pub integrator: Integrator,
    pub duration_s: f64,
    pub output_interval_s: f64,
    pub aids: Vec<TrimVar>,
    pub rudders_deg: Option<Vec<f64>>,
}

fn err(src: &Source, field: &str, msg: impl std::fmt::Display) -> InputError {
    match input::locate(&src.text, field) {
        Some(l) => InputError(format!("{}: line {l}: field `{field}`: {msg}", src.name)),
        None => InputError(format!("{}: field `{field}`: {msg}", src.name)),
    }
}

fn finite(src: &Source, field: &str, v: f64) -> Result<f64, InputError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(err(src, field, format!("must be a finite number, got {v}")))
    }
}

fn positive(src: &Source, field: &str, v: f64) -> Result<f64, InputError> {
    finite(src, field, v)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(err(
            src,
            field,
            format!("must be greater than zero, got {v}"),
        ))
    }
}

/// A signal's [start_s, end_s]: both finite, the end after the start.
fn window(
    src: &Source,
    p: &dyn Fn(&str) -> String,
    start_s: f64,
    end_s: f64,
) -> Result<(), InputError> {
    finite(src, &p("start_s"), start_s)?;
    if end_s.is_finite() && end_s > start_s {
        Ok(())
    } else {
        Err(err(src, &p("end_s"), "must be a finite time after start_s"))
    }
}

/// Read, parse and check a scenario; `duration_override` replaces the file's duration.
pub fn load(arg: Option<&str>, duration_override: Option<f64>) -> Result<Scenario, InputError> {
    let src = input::read_source(
        arg.unwrap_or(BUILTIN_SCENARIOS[0].0),
        &BUILTIN_SCENARIOS,
        "scenario",
    )?;
    let spec: ScenarioSpec = input::parse_toml(&src)?;
    let base_dir: Option<PathBuf> = arg
        .map(Path::new)
        .filter(|p| p.exists())
        .and_then(|p| p.parent().map(Path::to_path_buf));
    let resolve = |f: &str| -> String {
        match &base_dir {
            Some(d) if !Path::new(f).is_absolute() && d.join(f).exists() => {
                d.join(f).to_string_lossy().to_string()
            }
            _ => f.to_string(),
        }
    };
    let vehicle_source =
        input::read_source(&resolve(&spec.vehicle), &input::BUILTIN_VEHICLES, "vehicle")
            .map_err(|e| err(&src, "vehicle", e))?;

    let speed = finite(&src, "trim.speed_m_s", spec.trim.speed_m_s)?;
    if !(0.0..=input::MAX_SPEED_M_S).contains(&speed) {
        return Err(err(
            &src,
            "trim.speed_m_s",
            format!("must lie in 0..{} m/s", input::MAX_SPEED_M_S),
        ));
    }
    finite(&src, "trim.climb_deg", spec.trim.climb_deg)?;
    let mut aids = Vec::new();
    for (i, a) in spec.trim.aids.iter().enumerate() {
        let axis = AidAxis::parse(a).ok_or_else(|| {
            err(
                &src,
                &format!("trim.aids[{i}]"),
                format!(
                    "`{a}` is not one of force_x, force_y, force_z, moment_x, moment_y, moment_z"
                ),
            )
        })?;
        aids.push(TrimVar::Aid(axis));
    }
    if let Some(w) = spec.wind_ned_m_s {
        for (k, v) in w.iter().enumerate() {
            finite(&src, &format!("wind_ned_m_s[{k}]"), *v)?;
        }
    }

    let rudders_deg = match &spec.turn_sweep {
        Some(t) => {
            let [a, b, st] = t.rudder_deg;
            Some(
                input::parse_range(&format!("{a}:{b}:{st}"))
                    .map_err(|e| err(&src, "turn_sweep.rudder_deg", e))?,
            )
        }
        None => None,
    };

    let duration = match (duration_override, spec.duration_s) {
        (Some(d), _) => {
            if !(d.is_finite() && d > 0.0) {
                return Err(InputError(format!(
                    "--duration: must be a finite number greater than zero, got {d}"
                )));
            }
            d
        }
        (None, Some(d)) => positive(&src, "duration_s", d)?,
        (None, None) if rudders_deg.is_some() => 0.0,
        (None, None) => {
            return Err(err(
                &src,
                "duration_s",
                "missing: a time scenario needs a duration",
            ))
        }
    };
    let step = positive(&src, "step_s", spec.step_s.unwrap_or(0.01))?;
    if rudders_deg.is_none() && step > duration {
        return Err(err(
            &src,
            "step_s",
            format!("is longer than the duration ({duration} s)"),
        ));
    }
    let integrator = match spec.integrator {
        IntegratorKind::Rk4 => Integrator::Rk4 { step_s: step },
        IntegratorKind::Adaptive => {
            let tol = spec.tolerance.unwrap_or(1e-8);
            if !(tol.is_finite() && tol > 0.0 && tol < 1.0) {
                return Err(err(
                    &src,
                    "tolerance",
                    format!("must lie in (0, 1), got {tol}"),
                ));
            }
            Integrator::Adaptive {
                rtol: tol,
                atol: tol,
                max_step_s: step,
            }
        }
    };
    let output_interval_s = positive(
        &src,
        "output_interval_s",
        spec.output_interval_s.unwrap_or(step),
    )?;

    let mut signals = Vec::new();
    for (i, s) in spec.inputs.iter().enumerate() {
        let p = |k: &str| format!("inputs[{i}].{k}");
        let (command, shape) = match *s {
            InputSpec::Step {
                command,
                start_s,
                value,
            } => (
                command,
                Shape::Step {
                    start_s: finite(&src, &p("start_s"), start_s)?,
                    value: finite(&src, &p("value"), value)? * command.to_si(),
                },
            ),
            InputSpec::Ramp {
                command,
                start_s,
                end_s,
                value,
            } => {
                window(&src, &p, start_s, end_s)?;
                (
                    command,
                    Shape::Ramp {
                        start_s,
                        end_s,
                        value: finite(&src, &p("value"), value)? * command.to_si(),
                    },
                )
            }
            InputSpec::Doublet {
                command,
                start_s,
                half_period_s,
                amplitude,
            } => (
                command,
                Shape::Doublet {
                    start_s: finite(&src, &p("start_s"), start_s)?,
                    half_period_s: positive(&src, &p("half_period_s"), half_period_s)?,
                    amplitude: finite(&src, &p("amplitude"), amplitude)? * command.to_si(),
                },
            ),
            InputSpec::SineSweep {
                command,
                start_s,
                end_s,
                f0_hz,
                f1_hz,
                amplitude,
            } => {
                window(&src, &p, start_s, end_s)?;
                (
                    command,
                    Shape::SineSweep {
                        start_s,
                        end_s,
                        f0_hz: positive(&src, &p("f0_hz"), f0_hz)?,
                        f1_hz: positive(&src, &p("f1_hz"), f1_hz)?,
                        amplitude: finite(&src, &p("amplitude"), amplitude)? * command.to_si(),
                    },
                )
            }
        };
        signals.push(Signal {
            command: command.command(),
            shape,
        });
    }
    let schedule = match &spec.schedule {
        Some(s) => {
            Some(load_schedule(&resolve(&s.file)).map_err(|e| err(&src, "schedule.file", e))?)
        }
        None => None,
    };
    let speed_hold = match &spec.speed_hold {
        Some(h) => Some(SpeedHold {
            gain_n_per_m_s: finite(&src, "speed_hold.gain_n_per_m_s", h.gain_n_per_m_s)?,
            target_m_s: finite(&src, "speed_hold.target_m_s", h.target_m_s.unwrap_or(speed))?,
        }),
        None => None,
    };
    Ok(Scenario {
        plan: InputPlan {
            base: Default::default(),
            signals,
            schedule,
            speed_hold,
        },
        spec,
        vehicle_source,
        integrator,
        duration_s: duration,
        output_interval_s,
        aids,
        rudders_deg,
    })
}

/// Read a schedule CSV: header `time_s,<command>,...`, numeric rows, strictly increasing time.
/// Errors name the file, line and column.
pub fn load_schedule(path: &str) -> Result<Schedule, String> {
    let csv = input::Csv::read(path, "schedule CSV")?;
    let h = csv.header_line;
    let tcol = csv
        .names
        .iter()
        .position(|n| n == "time_s")
        .ok_or_else(|| format!("{path}: line {h}: no `time_s` column in the header"))?;
    let mut cols = Vec::new();
    for (j, n) in csv.names.iter().enumerate().filter(|(j, _)| *j != tcol) {
        let c = CommandName::parse(n).ok_or_else(|| {
            format!("{path}: line {h}: column {} `{n}` is not a command (elevator_deg, rudder_deg, aileron_deg, thrust_n, vectoring_deg)", j + 1)
        })?;
        cols.push((j, c));
    }
    if cols.is_empty() {
        return Err(format!(
            "{path}: line {h}: no command column besides time_s"
        ));
    }
    let mut time: Vec<f64> = Vec::new();
    let mut values: Vec<Vec<f64>> = vec![Vec::new(); cols.len()];
    for r in 0..csv.rows.len() {
        let t = csv.number(r, tcol)?;
        if let Some(&last) = time.last() {
            if t <= last {
                return Err(format!(
                    "{path}: line {}, column {} (`time_s`): time {t} is not after the previous {last} (times must increase)",
                    csv.rows[r].0,
                    tcol + 1
                ));
            }
        }
        time.push(t);
        for (k, (j, c)) in cols.iter().enumerate() {
            values[k].push(csv.number(r, *j)? * c.to_si());
        }
    }
    Ok(Schedule {
        time_s: time,
        columns: cols
            .iter()
            .zip(values)
            .map(|((_, c), v)| (c.command(), v))
            .collect(),
    })
}
