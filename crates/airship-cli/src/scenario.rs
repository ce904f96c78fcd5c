//! Scenario files (TOML): vehicle, initial trim, inputs, controllers, duration, step, outputs.
//! See docs/scenario-file.md for every field.

use crate::input::{self, InputError, Source};
use airship_core::autopilot::{AltitudeHold, Autopilot, HeadingHold, SpeedPi};
use airship_core::sim::{Command, InputPlan, Integrator, Schedule, Shape, Signal, SpeedHold};
use airship_core::trim::{AidAxis, TrimVar};
use airship_core::turbulence::{
    self, Gust, Intensity, SpectrumModel, TurbulenceSpec, TurbulentAir, WindField, WindProfile,
};
use airship_core::{Model, VehicleSpec};
use serde::Deserialize;
use std::path::{Path, PathBuf};

pub const BUILTIN_SCENARIOS: [(&str, &str); 5] = [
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
    (
        "lotte_release",
        include_str!("../../../scenarios/lotte_release.toml"),
    ),
    (
        "moderate_turbulence",
        include_str!("../../../scenarios/moderate_turbulence.toml"),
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
    /// Start from a trim (exactly one of `trim` and `initial`).
    pub trim: Option<TrimSpec>,
    /// Start from a given state.
    pub initial: Option<InitialSpec>,
    #[serde(default)]
    pub inputs: Vec<InputSpec>,
    pub schedule: Option<ScheduleSpec>,
    pub speed_hold: Option<SpeedHoldSpec>,
    pub altitude_hold: Option<AltitudeHoldSpec>,
    pub heading_hold: Option<HeadingHoldSpec>,
    pub turn_sweep: Option<TurnSweepSpec>,
    /// Continuous turbulence (docs/scenario-file.md, "Turbulence, gusts and shear").
    pub turbulence: Option<TurbulenceToml>,
    /// Discrete 1 - cos gusts.
    #[serde(default)]
    pub gusts: Vec<GustToml>,
    /// The steady wind's variation with height.
    pub wind_profile: Option<WindProfileToml>,
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq)]
#[serde(rename_all = "snake_case")]
pub enum TurbulenceModelName {
    Dryden,
    VonKarman,
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq)]
#[serde(rename_all = "snake_case")]
pub enum IntensityName {
    Light,
    Moderate,
    Severe,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TurbulenceToml {
    pub model: TurbulenceModelName,
    pub intensity: Option<IntensityName>,
    /// σ of all three components (m/s), instead of `intensity`.
    pub sigma_m_s: Option<f64>,
    #[serde(default)]
    pub seed: u64,
    /// Altitude (m) of the scales and intensities; default the starting altitude.
    pub altitude_m: Option<f64>,
    /// One scale length for all three components (m), instead of the standard's.
    pub scale_length_m: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GustToml {
    pub direction_ned: [f64; 3],
    pub amplitude_m_s: f64,
    pub length_m: f64,
    pub start_s: f64,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "law", rename_all = "snake_case", deny_unknown_fields)]
pub enum WindProfileToml {
    Power {
        exponent: f64,
        reference_height_m: f64,
    },
    Log {
        roughness_length_m: f64,
        reference_height_m: f64,
    },
}

/// The air of a scenario beyond the vehicle's steady wind, checked: what
/// [`Scenario::environment`] builds the core's [`TurbulentAir`] from.
#[derive(Debug, Clone)]
pub struct AirSpec {
    pub turbulence: Option<TurbulenceSpec>,
    pub reference_altitude_m: f64,
    pub gusts: Vec<Gust>,
    pub profile: Option<WindProfile>,
    /// Height (m) the flight starts at (a trim's `altitude_m` / `position_ned_m`, default 0).
    pub start_altitude_m: f64,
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
    /// Altitude of the trim (m, = -down); or give `position_ned_m`.
    #[serde(default)]
    pub altitude_m: Option<f64>,
    /// Position of the trim, NED (m); default the origin (or `altitude_m`).
    #[serde(default)]
    pub position_ned_m: Option<[f64; 3]>,
}

/// A given initial state, and constant commands that the inputs and schedule add to.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialSpec {
    /// Body-axis velocity (u, v, w) relative to the ground (m/s).
    pub velocity_m_s: [f64; 3],
    /// Body rates (p, q, r) (deg/s).
    #[serde(default)]
    pub rates_deg_s: [f64; 3],
    /// Roll, pitch, yaw (deg), 3-2-1.
    #[serde(default)]
    pub attitude_deg: [f64; 3],
    #[serde(default)]
    pub position_ned_m: [f64; 3],
    #[serde(default)]
    pub elevator_deg: f64,
    #[serde(default)]
    pub rudder_deg: f64,
    #[serde(default)]
    pub aileron_deg: f64,
    #[serde(default)]
    pub thrust_n: f64,
    #[serde(default)]
    pub vectoring_deg: f64,
}

/// How a time scenario starts.
#[derive(Debug, Clone, PartialEq)]
pub enum Start {
    /// From a level (or climbing) trim at this airspeed, with the scenario's trim aids, at a
    /// position (NED, m).
    Trim {
        speed_m_s: f64,
        climb_rad: f64,
        position_ned_m: [f64; 3],
    },
    /// From a given state with constant commands.
    Initial {
        state: airship_core::State,
        inputs: airship_core::Inputs,
    },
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
    /// N of thrust per (m/s s) of integrated speed error; default 0 (the proportional hold).
    pub integral_gain_n_per_m: Option<f64>,
}

/// PI altitude hold on the elevator (autopilot.rs); every gain defaults to
/// [`AltitudeHold::DEFAULT`].
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AltitudeHoldSpec {
    /// Altitude (m, = -down); default the starting altitude.
    pub target_m: Option<f64>,
    pub gain_rad_per_m: Option<f64>,
    pub integral_gain_rad_per_m_s: Option<f64>,
    pub pitch_gain_rad_per_rad: Option<f64>,
    pub pitch_rate_gain_rad_per_rad_s: Option<f64>,
    /// The pitch held on target (deg); default the starting pitch.
    pub pitch_ref_deg: Option<f64>,
}

/// PI heading hold on the rudder (autopilot.rs); every gain defaults to [`HeadingHold::DEFAULT`].
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeadingHoldSpec {
    /// Heading (deg from north, positive nose right); default the starting heading.
    pub target_deg: Option<f64>,
    pub gain_rad_per_rad: Option<f64>,
    pub integral_gain_rad_per_rad_s: Option<f64>,
    pub yaw_rate_gain_rad_per_rad_s: Option<f64>,
}

/// The holds a scenario asks for beyond the plan's proportional speed hold, checked; targets left
/// None default to the starting state (see [`Scenario::autopilot`]).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Holds {
    /// The speed hold with its integral gain, when `integral_gain_n_per_m` is given.
    pub speed: Option<SpeedPi>,
    pub altitude: Option<(AltitudeHold, Option<f64>, Option<f64>)>,
    pub heading: Option<(HeadingHold, Option<f64>)>,
}

impl Holds {
    pub fn any(&self) -> bool {
        self.speed.is_some() || self.altitude.is_some() || self.heading.is_some()
    }

    /// The controller for a flight from `start` with `plan`'s inputs, when the scenario uses a
    /// hold beyond the proportional speed hold (None: fly the plan itself, as before). Targets
    /// not given are the starting altitude, pitch and heading.
    pub fn autopilot(&self, plan: &InputPlan, start: &airship_core::State) -> Option<Autopilot> {
        if !self.any() {
            return None;
        }
        let (_, theta, psi) = start.euler();
        let altitude = self.altitude.map(|(h, target, pitch)| AltitudeHold {
            target_m: target.unwrap_or(-start.position_ned_m.z),
            pitch_ref_rad: pitch.unwrap_or(theta),
            ..h
        });
        let heading = self.heading.map(|(h, target)| HeadingHold {
            target_rad: target.unwrap_or(psi),
            ..h
        });
        Some(Autopilot::new(plan.clone(), self.speed, altitude, heading))
    }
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
    pub start: Start,
    /// Holds given with the keys of the autopilot (integral speed gain, altitude, heading).
    pub holds: Holds,
    /// Turbulence, gusts and shear, if the scenario has any.
    pub air: Option<AirSpec>,
    /// The scenario file, for messages about its fields.
    pub source: Source,
}

impl Scenario {
    /// The trim airspeed of a scenario that starts from a trim.
    pub fn trim_speed(&self) -> Option<f64> {
        match self.start {
            Start::Trim { speed_m_s, .. } => Some(speed_m_s),
            Start::Initial { .. } => None,
        }
    }

    /// Refuse a hold whose channel nothing on the vehicle responds to: its integrator would wind
    /// up against a command that moves nothing (a heading hold on a ship without rudder drove the
    /// recorded rudder to -180 deg, unsaturated, with the heading stuck).
    pub fn check_hold_controls(&self, m: &airship_core::Model) -> Result<(), InputError> {
        use airship_core::trim;
        use airship_core::vehicle::{ThrustCommand, VectoringSource};
        let elevator = trim::control_limit(m, TrimVar::Elevator) > 0.0
            || m.thrusters().iter().any(|t| {
                t.vectoring == VectoringSource::Elevator && t.vector_max_rad > t.vector_min_rad
            });
        let rudder = trim::control_limit(m, TrimVar::Rudder) > 0.0
            || m.thrusters()
                .iter()
                .any(|t| t.command == ThrustCommand::Rudder);
        let checks = [
            (
                self.spec.speed_hold.is_some() && !trim::has_thrust(m),
                "speed_hold",
                "the thrust command (no thruster with a share and a maximum thrust)",
            ),
            (
                self.spec.altitude_hold.is_some() && !elevator,
                "altitude_hold",
                "the elevator command (no flap with an elevator gain, no thruster vectored by it)",
            ),
            (
                self.spec.heading_hold.is_some() && !rudder,
                "heading_hold",
                "the rudder command (no flap with a rudder gain, no rudder-driven thruster)",
            ),
        ];
        for (bad, field, what) in checks {
            if bad {
                return Err(err(
                    &self.source,
                    field,
                    format!(
                        "the hold works through {what}, and nothing on vehicle `{}` responds to it",
                        m.spec().name
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The controller for a flight from `start` with the scenario's plan, if it uses holds
    /// beyond the proportional speed hold (see [`Holds::autopilot`]).
    pub fn autopilot(&self, start: &airship_core::State) -> Option<Autopilot> {
        self.holds.autopilot(&self.plan, start)
    }

    /// Apply the scenario's wind to a vehicle spec: its `wind_ned_m_s` override, then, with a
    /// `[wind_profile]`, the profile's value at the starting height (what the trim and the
    /// model's own steady air see). Returns the steady wind before the profile: the profile's
    /// reference wind.
    pub fn apply_wind(&self, spec: &mut VehicleSpec) -> [f64; 3] {
        if let Some(w) = self.spec.wind_ned_m_s {
            spec.environment.wind_ned_m_s = w;
        }
        let w = spec.environment.wind_ned_m_s;
        if let Some(p) = self.air.as_ref().and_then(|a| a.profile) {
            let f = p
                .factor(self.air.as_ref().map_or(0.0, |a| a.start_altitude_m))
                .0;
            spec.environment.wind_ned_m_s = w.map(|x| x * f);
        }
        w
    }

    /// The scenario's air for a flight of `m` from `start` (None: the model's steady air, as
    /// before); `wind_ned_m_s` is the reference wind [`Scenario::apply_wind`] returned and
    /// `seed` replaces the turbulence's.
    pub fn environment(
        &self,
        m: &Model,
        wind_ned_m_s: [f64; 3],
        start: &airship_core::State,
        seed: Option<u64>,
    ) -> Result<Option<TurbulentAir>, InputError> {
        let Some(a) = &self.air else {
            return Ok(None);
        };
        let mut turbulence = a.turbulence;
        if let (Some(t), Some(s)) = (turbulence.as_mut(), seed) {
            t.seed = s;
        }
        let field = WindField {
            // The vehicle's own: a fixed density, or the standard atmosphere by altitude.
            atmosphere: *m.atmosphere(),
            wind_ned_m_s: nalgebra::Vector3::from(wind_ned_m_s),
            profile: a.profile,
            turbulence,
            reference_altitude_m: a.reference_altitude_m,
            gusts: a.gusts.clone(),
        };
        TurbulentAir::new(&field, start, m.hull().length_m)
            .map(Some)
            .map_err(|e| err(&self.source, &e.field, e.message))
    }
}

/// The `[turbulence]`, `[[gusts]]` and `[wind_profile]` blocks, checked.
fn air_spec(
    src: &Source,
    spec: &ScenarioSpec,
    start: &Start,
) -> Result<Option<AirSpec>, InputError> {
    if spec.turbulence.is_none() && spec.gusts.is_empty() && spec.wind_profile.is_none() {
        return Ok(None);
    }
    let start_altitude_m = match start {
        // `0.0 -`: the origin is 0 m, not -0 m, in messages.
        Start::Trim { position_ned_m, .. } => 0.0 - position_ned_m[2],
        Start::Initial { state, .. } => -state.position_ned_m.z,
    };
    let mut reference_altitude_m = start_altitude_m;
    let turbulence = match &spec.turbulence {
        None => None,
        Some(t) => {
            let model = match t.model {
                TurbulenceModelName::Dryden => SpectrumModel::Dryden,
                TurbulenceModelName::VonKarman => SpectrumModel::VonKarman,
            };
            if let Some(h) = t.altitude_m {
                reference_altitude_m = finite(src, "turbulence.altitude_m", h)?;
            }
            let top = 80_000.0 * 0.3048;
            if !(turbulence::MIN_ALTITUDE_M..=top).contains(&reference_altitude_m) {
                let f = "turbulence.altitude_m";
                let why = format!(
                    "the standard's scales and intensities hold from 10 ft ({:.3} m) to 80 000 ft ({top:.0} m)",
                    turbulence::MIN_ALTITUDE_M
                );
                return Err(err(
                    src,
                    f,
                    match t.altitude_m {
                        Some(h) => format!("{h} m is outside them: {why}"),
                        None => format!(
                            "missing, and the flight starts at {reference_altitude_m} m \
                             (`[trim] altitude_m` or `position_ned_m`, default the NED origin): \
                             {why}; give altitude_m"
                        ),
                    },
                ));
            }
            let intensity = match t.intensity {
                None => None,
                Some(IntensityName::Light) => Some(Intensity::Light),
                Some(IntensityName::Moderate) => Some(Intensity::Moderate),
                Some(IntensityName::Severe) => Some(Intensity::Severe),
            };
            let mut scales = turbulence::mil_scales(
                model,
                intensity.unwrap_or(Intensity::Moderate),
                reference_altitude_m,
            )
            .expect("altitude checked above");
            match (intensity, t.sigma_m_s) {
                (Some(_), Some(_)) => {
                    return Err(err(
                        src,
                        "turbulence.sigma_m_s",
                        "give either intensity or sigma_m_s, not both",
                    ))
                }
                (None, None) => {
                    return Err(err(
                        src,
                        "turbulence",
                        "needs intensity (\"light\", \"moderate\", \"severe\") or sigma_m_s",
                    ))
                }
                (None, Some(sg)) => {
                    finite(src, "turbulence.sigma_m_s", sg)?;
                    if !(0.0..=100.0).contains(&sg) {
                        return Err(err(
                            src,
                            "turbulence.sigma_m_s",
                            format!("must lie in 0..100 m/s, got {sg}"),
                        ));
                    }
                    scales.sigma_m_s = [sg; 3];
                }
                (Some(_), None) => {}
            }
            if let Some(l) = t.scale_length_m {
                positive(src, "turbulence.scale_length_m", l)?;
                if l > 1e5 {
                    return Err(err(
                        src,
                        "turbulence.scale_length_m",
                        format!("must be at most 1e5 m, got {l}"),
                    ));
                }
                if l < airship_core::turbulence::MIN_SCALE_LENGTH_M {
                    return Err(err(
                        src,
                        "turbulence.scale_length_m",
                        format!(
                            "must be at least {} m (the hull is sampled a few metres apart; a \
                             shorter scale is not resolved), got {l}",
                            airship_core::turbulence::MIN_SCALE_LENGTH_M
                        ),
                    ));
                }
                scales.length_m = [l; 3];
            }
            Some(TurbulenceSpec {
                model,
                scales,
                seed: t.seed,
            })
        }
    };
    let mut gusts = Vec::new();
    for (i, g) in spec.gusts.iter().enumerate() {
        let f = |k: &str| format!("gusts[{i}].{k}");
        for (k, v) in g.direction_ned.iter().enumerate() {
            finite(src, &format!("gusts[{i}].direction_ned[{k}]"), *v)?;
        }
        let d = nalgebra::Vector3::from(g.direction_ned);
        if d.norm() == 0.0 {
            return Err(err(src, &f("direction_ned"), "must not be the zero vector"));
        }
        finite(src, &f("amplitude_m_s"), g.amplitude_m_s)?;
        if g.amplitude_m_s.abs() > 100.0 {
            return Err(err(
                src,
                &f("amplitude_m_s"),
                format!("must lie within +-100 m/s, got {}", g.amplitude_m_s),
            ));
        }
        positive(src, &f("length_m"), g.length_m)?;
        if g.length_m > 1e5 {
            return Err(err(
                src,
                &f("length_m"),
                format!("must be at most 1e5 m, got {}", g.length_m),
            ));
        }
        finite(src, &f("start_s"), g.start_s)?;
        if g.start_s < 0.0 {
            return Err(err(
                src,
                &f("start_s"),
                format!("must not be negative, got {}", g.start_s),
            ));
        }
        gusts.push(Gust {
            direction_ned: d,
            amplitude_m_s: g.amplitude_m_s,
            length_m: g.length_m,
            start_s: g.start_s,
        });
    }
    let profile = match &spec.wind_profile {
        None => None,
        Some(WindProfileToml::Power {
            exponent,
            reference_height_m,
        }) => {
            finite(src, "wind_profile.exponent", *exponent)?;
            if !(0.0..=1.0).contains(exponent) {
                return Err(err(
                    src,
                    "wind_profile.exponent",
                    format!("must lie in 0..1, got {exponent}"),
                ));
            }
            Some(WindProfile::Power {
                exponent: *exponent,
                reference_height_m: positive(
                    src,
                    "wind_profile.reference_height_m",
                    *reference_height_m,
                )?,
            })
        }
        Some(WindProfileToml::Log {
            roughness_length_m,
            reference_height_m,
        }) => {
            let z0 = positive(src, "wind_profile.roughness_length_m", *roughness_length_m)?;
            let h = positive(src, "wind_profile.reference_height_m", *reference_height_m)?;
            if z0 >= h {
                return Err(err(
                    src,
                    "wind_profile.roughness_length_m",
                    format!("must be below reference_height_m ({h} m), got {z0}"),
                ));
            }
            Some(WindProfile::Log {
                roughness_length_m: z0,
                reference_height_m: h,
            })
        }
    };
    Ok(Some(AirSpec {
        turbulence,
        reference_altitude_m,
        gusts,
        profile,
        start_altitude_m,
    }))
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
    let base_dir: Option<PathBuf> = arg
        .map(Path::new)
        .filter(|p| p.exists())
        .and_then(|p| p.parent().map(Path::to_path_buf));
    from_source(src, base_dir, duration_override)
}

/// As [`load`], from a scenario's text (`src`); a relative vehicle path is looked up in
/// `base_dir` first (the scenario file's folder), then from the working directory.
pub fn from_source(
    src: Source,
    base_dir: Option<PathBuf>,
    duration_override: Option<f64>,
) -> Result<Scenario, InputError> {
    let spec: ScenarioSpec = input::parse_toml(&src)?;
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

    let mut aids = Vec::new();
    let (start, speed) = match (&spec.trim, &spec.initial) {
        (Some(_), Some(_)) => {
            return Err(err(
                &src,
                "initial",
                "give either [trim] or [initial], not both",
            ))
        }
        (None, None) => {
            return Err(InputError(format!(
                "{}: the scenario needs a [trim] or an [initial] block",
                src.name
            )))
        }
        (Some(t), None) => {
            let speed = finite(&src, "trim.speed_m_s", t.speed_m_s)?;
            if !(0.0..=input::MAX_SPEED_M_S).contains(&speed) {
                return Err(err(
                    &src,
                    "trim.speed_m_s",
                    format!("must lie in 0..{} m/s", input::MAX_SPEED_M_S),
                ));
            }
            finite(&src, "trim.climb_deg", t.climb_deg)?;
            if t.climb_deg.abs() >= 90.0 {
                return Err(err(&src, "trim.climb_deg", "must lie in (-90, 90) deg"));
            }
            for (i, a) in t.aids.iter().enumerate() {
                let axis = AidAxis::parse(a).ok_or_else(|| {
                    err(
                        &src,
                        &format!("trim.aids[{i}]"),
                        format!(
                            "`{a}` is not one of force_x, force_y, force_z, moment_x, moment_y, moment_z"
                        ),
                    )
                })?;
                if let Some(j) = aids.iter().position(|v| *v == TrimVar::Aid(axis)) {
                    return Err(err(
                        &src,
                        &format!("trim.aids[{i}]"),
                        format!("`{a}` repeats trim.aids[{j}] (each aid axis may be given once)"),
                    ));
                }
                aids.push(TrimVar::Aid(axis));
            }
            let position_ned_m = match (t.altitude_m, t.position_ned_m) {
                (Some(_), Some(_)) => {
                    return Err(err(
                        &src,
                        "trim.altitude_m",
                        "give either altitude_m or position_ned_m (whose third element is the down coordinate, -altitude), not both",
                    ))
                }
                (Some(h), None) => [0.0, 0.0, -h],
                (None, Some(p)) => p,
                (None, None) => [0.0; 3],
            };
            for (k, x) in position_ned_m.iter().enumerate() {
                let f = if t.altitude_m.is_some() {
                    "trim.altitude_m".to_string()
                } else {
                    format!("trim.position_ned_m[{k}]")
                };
                finite(&src, &f, *x)?;
                // The standard atmosphere's range for the altitude; as [initial] for the rest.
                let (lo, hi) = if k == 2 {
                    (
                        -airship_core::atmosphere::MAX_ALTITUDE_M,
                        -airship_core::atmosphere::MIN_ALTITUDE_M,
                    )
                } else {
                    (-1e7, 1e7)
                };
                if !(lo..=hi).contains(x) {
                    let msg = if k == 2 {
                        format!(
                            "the altitude {} m is outside the standard atmosphere's range {}..{} m",
                            -x,
                            airship_core::atmosphere::MIN_ALTITUDE_M,
                            airship_core::atmosphere::MAX_ALTITUDE_M
                        )
                    } else {
                        format!("must lie within +-1e7 m, got {x}")
                    };
                    return Err(err(&src, &f, msg));
                }
            }
            (
                Start::Trim {
                    speed_m_s: speed,
                    climb_rad: t.climb_deg.to_radians(),
                    position_ned_m,
                },
                speed,
            )
        }
        (None, Some(ini)) => {
            let (state, inputs) = initial_state(&src, ini)?;
            let speed = state.velocity_m_s.norm();
            (Start::Initial { state, inputs }, speed)
        }
    };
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

    if rudders_deg.is_some() && matches!(start, Start::Initial { .. }) {
        return Err(err(
            &src,
            "initial",
            "a [turn_sweep] scenario trims at each rudder angle: give [trim], not [initial]",
        ));
    }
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
            let tol = spec
                .tolerance
                .unwrap_or(airship_core::sim::DEFAULT_TOLERANCE);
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
            gain_n_per_m_s: {
                let g = finite(&src, "speed_hold.gain_n_per_m_s", h.gain_n_per_m_s)?;
                if g < 0.0 {
                    return Err(err(
                        &src,
                        "speed_hold.gain_n_per_m_s",
                        format!(
                            "must not be negative, got {g}: the hold adds gain x (target - airspeed) \
                             to the thrust, so a negative gain pushes harder the faster the ship \
                             flies and the speed runs away"
                        ),
                    ));
                }
                g
            },
            target_m_s: finite(&src, "speed_hold.target_m_s", h.target_m_s.unwrap_or(speed))?,
        }),
        None => None,
    };
    let holds = holds(&src, &spec, speed_hold.as_ref())?;
    if rudders_deg.is_some() && (spec.altitude_hold.is_some() || spec.heading_hold.is_some()) {
        let f = if spec.altitude_hold.is_some() {
            "altitude_hold"
        } else {
            "heading_hold"
        };
        return Err(err(
            &src,
            f,
            "a [turn_sweep] scenario solves steady turns, it flies no time history to hold",
        ));
    }
    let air = air_spec(&src, &spec, &start)?;
    if rudders_deg.is_some() && air.is_some() {
        let f = if spec.turbulence.is_some() {
            "turbulence"
        } else if spec.gusts.is_empty() {
            "wind_profile"
        } else {
            "gusts"
        };
        return Err(err(
            &src,
            f,
            "a [turn_sweep] scenario solves steady turns in steady air: turbulence, gusts and \
             a wind profile need a time history",
        ));
    }
    Ok(Scenario {
        air,
        source: src,
        holds,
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
        start,
    })
}

/// A gain: finite and not negative (each hold's gains are signed so that a positive gain
/// opposes the error; a negative one would drive the error away).
fn gain(src: &Source, field: &str, v: Option<f64>, default: f64) -> Result<f64, InputError> {
    let g = finite(src, field, v.unwrap_or(default))?;
    if g < 0.0 {
        return Err(err(
            src,
            field,
            format!(
                "must not be negative, got {g}: the holds' gains are signed so that a positive \
                 gain opposes the error, and a negative one drives the error away"
            ),
        ));
    }
    Ok(g)
}

/// The `integral_gain_n_per_m` of `[speed_hold]`, `[altitude_hold]` and `[heading_hold]`, checked.
fn holds(
    src: &Source,
    spec: &ScenarioSpec,
    speed: Option<&SpeedHold>,
) -> Result<Holds, InputError> {
    let mut h = Holds::default();
    if let (Some(s), Some(p)) = (&spec.speed_hold, speed) {
        if let Some(ki) = s.integral_gain_n_per_m {
            h.speed = Some(SpeedPi {
                target_m_s: p.target_m_s,
                gain_n_per_m_s: p.gain_n_per_m_s,
                integral_gain_n_per_m: gain(
                    src,
                    "speed_hold.integral_gain_n_per_m",
                    Some(ki),
                    0.0,
                )?,
            });
        }
    }
    if let Some(a) = &spec.altitude_hold {
        let d = AltitudeHold::DEFAULT;
        let target = match a.target_m {
            Some(x) => {
                let x = finite(src, "altitude_hold.target_m", x)?;
                if x.abs() > 1e7 {
                    return Err(err(
                        src,
                        "altitude_hold.target_m",
                        format!("must lie within +-1e7 m, got {x}"),
                    ));
                }
                Some(x)
            }
            None => None,
        };
        let pitch = match a.pitch_ref_deg {
            Some(x) => {
                let x = finite(src, "altitude_hold.pitch_ref_deg", x)?;
                if x.abs() >= 90.0 {
                    return Err(err(
                        src,
                        "altitude_hold.pitch_ref_deg",
                        format!("must lie in (-90, 90) deg, got {x}"),
                    ));
                }
                Some(x.to_radians())
            }
            None => None,
        };
        let f = |k: &str| format!("altitude_hold.{k}");
        h.altitude = Some((
            AltitudeHold {
                gain_rad_per_m: gain(
                    src,
                    &f("gain_rad_per_m"),
                    a.gain_rad_per_m,
                    d.gain_rad_per_m,
                )?,
                integral_gain_rad_per_m_s: gain(
                    src,
                    &f("integral_gain_rad_per_m_s"),
                    a.integral_gain_rad_per_m_s,
                    d.integral_gain_rad_per_m_s,
                )?,
                pitch_gain_rad_per_rad: gain(
                    src,
                    &f("pitch_gain_rad_per_rad"),
                    a.pitch_gain_rad_per_rad,
                    d.pitch_gain_rad_per_rad,
                )?,
                pitch_rate_gain_rad_per_rad_s: gain(
                    src,
                    &f("pitch_rate_gain_rad_per_rad_s"),
                    a.pitch_rate_gain_rad_per_rad_s,
                    d.pitch_rate_gain_rad_per_rad_s,
                )?,
                ..d
            },
            target,
            pitch,
        ));
    }
    if let Some(a) = &spec.heading_hold {
        let d = HeadingHold::DEFAULT;
        let target = match a.target_deg {
            Some(x) => {
                let x = finite(src, "heading_hold.target_deg", x)?;
                if x.abs() > 360.0 {
                    return Err(err(
                        src,
                        "heading_hold.target_deg",
                        format!("must lie within +-360 deg, got {x}"),
                    ));
                }
                Some(x.to_radians())
            }
            None => None,
        };
        let f = |k: &str| format!("heading_hold.{k}");
        h.heading = Some((
            HeadingHold {
                gain_rad_per_rad: gain(
                    src,
                    &f("gain_rad_per_rad"),
                    a.gain_rad_per_rad,
                    d.gain_rad_per_rad,
                )?,
                integral_gain_rad_per_rad_s: gain(
                    src,
                    &f("integral_gain_rad_per_rad_s"),
                    a.integral_gain_rad_per_rad_s,
                    d.integral_gain_rad_per_rad_s,
                )?,
                yaw_rate_gain_rad_per_rad_s: gain(
                    src,
                    &f("yaw_rate_gain_rad_per_rad_s"),
                    a.yaw_rate_gain_rad_per_rad_s,
                    d.yaw_rate_gain_rad_per_rad_s,
                )?,
                ..d
            },
            target,
        ));
    }
    Ok(h)
}

/// The state and constant commands of an `[initial]` block, each field checked.
fn initial_state(
    src: &Source,
    ini: &InitialSpec,
) -> Result<(airship_core::State, airship_core::Inputs), InputError> {
    let vec3 = |field: &str, v: [f64; 3], limit: f64| -> Result<[f64; 3], InputError> {
        for (k, x) in v.iter().enumerate() {
            let f = format!("initial.{field}[{k}]");
            finite(src, &f, *x)?;
            if x.abs() > limit {
                return Err(err(src, &f, format!("must lie within +-{limit}, got {x}")));
            }
        }
        Ok(v)
    };
    let v = vec3("velocity_m_s", ini.velocity_m_s, input::MAX_SPEED_M_S)?;
    let w = vec3("rates_deg_s", ini.rates_deg_s, 360.0)?;
    let a = vec3("attitude_deg", ini.attitude_deg, 360.0)?;
    if a[1].abs() > 90.0 {
        return Err(err(
            src,
            "initial.attitude_deg[1]",
            format!("the pitch must lie within +-90 deg, got {}", a[1]),
        ));
    }
    let p = vec3("position_ned_m", ini.position_ned_m, 1e7)?;
    let scalar = |field: &str, x: f64, lo: f64, hi: f64| -> Result<f64, InputError> {
        let f = format!("initial.{field}");
        finite(src, &f, x)?;
        if !(lo..=hi).contains(&x) {
            return Err(err(src, &f, format!("must lie in {lo}..{hi}, got {x}")));
        }
        Ok(x)
    };
    let inputs = airship_core::Inputs {
        elevator_rad: scalar("elevator_deg", ini.elevator_deg, -90.0, 90.0)?.to_radians(),
        rudder_rad: scalar("rudder_deg", ini.rudder_deg, -90.0, 90.0)?.to_radians(),
        aileron_rad: scalar("aileron_deg", ini.aileron_deg, -90.0, 90.0)?.to_radians(),
        thrust_n: scalar("thrust_n", ini.thrust_n, 0.0, 1e9)?,
        vectoring_rad: scalar("vectoring_deg", ini.vectoring_deg, -180.0, 180.0)?.to_radians(),
        external: Default::default(),
    };
    let d = |x: f64| x.to_radians();
    let state = airship_core::State {
        velocity_m_s: nalgebra::Vector3::from(v),
        omega_rad_s: nalgebra::Vector3::new(d(w[0]), d(w[1]), d(w[2])),
        attitude: nalgebra::UnitQuaternion::from_euler_angles(d(a[0]), d(a[1]), d(a[2])),
        position_ned_m: nalgebra::Vector3::from(p),
    };
    Ok((state, inputs))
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
