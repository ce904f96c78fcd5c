//! `simulate`, `trim`, `turn`: flying the model.

use crate::commands::model::fixed;
use crate::error::Failure;
use crate::files::OutputSet;
use crate::input::{self, InputError};
use crate::output::{self, add_air, air_line, cell, emit, files_json, num, wrote};
use crate::plot::{write_figure, Figure, Panel, Series};
use crate::scenario::{self, Scenario};
use crate::units::SpeedArg;
use airship_core::limits::{self, Saturation};
use airship_core::modes;
use airship_core::sim;
use airship_core::trim::{self, TrimRequest, TrimResult, TrimVar, EQUATIONS};
use airship_core::turbulence::TurbulentAir;
use airship_core::{Environment, Inputs, Model, State, VehicleSpec};
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::io::{IsTerminal, Write};
use std::path::Path;

/// A trim failure as the CLI words it: the core's message plus the flag that adds the aid.
pub fn trim_error(e: &trim::TrimError) -> String {
    match (e.reason.is_none(), e.closing_aid()) {
        (true, Some(a)) => format!("{e} (--trim-aid {})", a.name()),
        _ => e.to_string(),
    }
}

/// The trim aids a trim applies (non-zero external force and moment), as "force_x = 12.3 N, ...".
pub fn aid_summary(r: &TrimResult) -> Option<String> {
    let ext = r.inputs.external.to_vector();
    let parts: Vec<String> = trim::AidAxis::ALL
        .iter()
        .filter(|a| ext[a.index()] != 0.0)
        .map(|a| format!("{} = {:.4} {}", a.name(), ext[a.index()], a.unit()))
        .collect();
    (!parts.is_empty()).then(|| parts.join(", "))
}

/// Print to stderr what a reader of a trim must know: the aids it applies and whether its attitude
/// is implausible.
pub fn report_trim(m: &Model, context: &str, r: &TrimResult) {
    if let Some(a) = aid_summary(r) {
        crate::warn!("note: {context}: the trim applies an explicit trim aid: {a}");
    }
    if let Some(w) = r.implausibility(m) {
        crate::warn!("warning: {context}: implausible trim: {w}");
    }
    for t in limits::thrusters_at_limit(m, &r.inputs, &r.state) {
        crate::warn!(
            "note: {context}: thruster `{}` delivers {:.1} N, all its airspeed table leaves there, of its {:.1} N share of the thrust command",
            m.thrusters()[t.index].name,
            t.available_n,
            t.share_n
        );
    }
}

/// Trim in level flight (or a climb), with optional explicit aids.
pub fn trim_level(
    m: &Model,
    speed: f64,
    climb_rad: f64,
    aids: &[TrimVar],
) -> Result<TrimResult, InputError> {
    let mut req = TrimRequest::level(m, speed);
    req.climb_rad = climb_rad;
    for a in aids {
        if !req.free.contains(a) {
            req.free.push(*a);
        }
    }
    let r = if aids.is_empty() && climb_rad == 0.0 && !trim::has_thrust(m) {
        // A vehicle without thrust cannot trim without aids: the same fallback as the sweeps
        // (an axial aid, then heave and pitch aids), every aid reported.
        trim::with_fallback(m, &req, None).map(|(r, _)| r)
    } else {
        trim::trim(m, &req)
    };
    r.map_err(|e| InputError(format!("trim at {speed} m/s: {}", trim_error(&e))))
}

pub fn trim_json(r: &TrimResult) -> Value {
    trim_json_with(r, None)
}

/// [`trim_json`] with the model's plausibility verdict as `warnings` (a list, empty when none).
pub fn trim_json_checked(m: &Model, r: &TrimResult) -> Value {
    trim_json_with(r, Some(m))
}

fn trim_json_with(r: &TrimResult, m: Option<&Model>) -> Value {
    let s = &r.state;
    let ext = r.inputs.external.to_vector();
    let aids: serde_json::Map<String, Value> = trim::AidAxis::ALL
        .iter()
        .filter(|a| ext[a.index()] != 0.0)
        .map(|a| {
            (
                format!("{}_{}", a.name(), if a.index() < 3 { "n" } else { "n_m" }),
                json!(ext[a.index()]),
            )
        })
        .collect();
    let residual: serde_json::Map<String, Value> = EQUATIONS
        .iter()
        .zip(r.residual)
        .map(|(n, v)| (n.to_string(), json!(v)))
        .collect();
    json!({
        "alpha_deg": r.alpha_rad.to_degrees(),
        "beta_deg": r.beta_rad.to_degrees(),
        "theta_deg": r.theta_rad.to_degrees(),
        "phi_deg": r.phi_rad.to_degrees(),
        "turn_rate_deg_s": r.turn_rate_rad_s.to_degrees(),
        "state": {
            "u_m_s": s.velocity_m_s.x, "v_m_s": s.velocity_m_s.y, "w_m_s": s.velocity_m_s.z,
            "p_rad_s": s.omega_rad_s.x, "q_rad_s": s.omega_rad_s.y, "r_rad_s": s.omega_rad_s.z,
        },
        "controls": {
            "thrust_n": r.inputs.thrust_n,
            "vectoring_deg": r.inputs.vectoring_rad.to_degrees(),
            "elevator_deg": r.inputs.elevator_rad.to_degrees(),
            "rudder_deg": r.inputs.rudder_rad.to_degrees(),
            "aileron_deg": r.inputs.aileron_rad.to_degrees(),
        },
        "trim_aids": aids,
        "warnings": m.and_then(|m| r.implausibility(m)).into_iter().collect::<Vec<_>>(),
        "residual": residual,
        "residual_max": r.max_residual(),
        "iterations": r.iterations,
    })
}

/// The stability of an equilibrium as JSON (null when its linearisation is not finite): `verdict`
/// ("stable", "neutral" or "unstable"), `stable` (verdict == stable), `eigenvalues` (all eight of
/// the linearisation, 1/s, largest real part first, each with its `block` and `stability`) and
/// `unstable` (one member of each unstable pair or real root, with `doubling_time_s` and
/// `frequency_rad_s`, 0 for a real root).
pub fn stability_json(st: Option<&modes::EquilibriumStability>) -> Value {
    let Some(st) = st else {
        return Value::Null;
    };
    json!({
        "verdict": st.verdict().name(),
        "stable": st.verdict() == modes::Stability::Stable,
        "eigenvalues": st.roots.iter().map(|r| json!({
            "re": num(r.eigenvalue.re), "im": num(r.eigenvalue.im),
            "block": r.block.name(), "stability": r.stability.name(),
        })).collect::<Vec<_>>(),
        "unstable": st.unstable().iter().map(|r| json!({
            "re": num(r.eigenvalue.re), "im": num(r.eigenvalue.im),
            "block": r.block.name(),
            "doubling_time_s": r.doubling_time_s().map(num).unwrap_or(Value::Null),
            "frequency_rad_s": num(r.eigenvalue.im.abs()),
        })).collect::<Vec<_>>(),
    })
}

/// One plain line on an equilibrium's stability, e.g. "unstable equilibrium: lateral mode with
/// real part +0.1475 1/s (doubling time 4.7 s); a simulation will depart from it".
pub fn stability_line(st: Option<&modes::EquilibriumStability>) -> String {
    let Some(st) = st else {
        return "stability unknown: the linearisation about this equilibrium is not finite".into();
    };
    match st.verdict() {
        modes::Stability::Unstable => {
            let parts: Vec<String> = st
                .unstable()
                .iter()
                .map(|r| {
                    let kind = if r.eigenvalue.im.abs() > 0.0 {
                        format!(" oscillating at {:.4} rad/s", r.eigenvalue.im.abs())
                    } else {
                        String::new()
                    };
                    format!(
                        "{} mode with real part {:+.4} 1/s{kind} (doubling time {:.3} s)",
                        r.block.name(),
                        r.eigenvalue.re,
                        r.doubling_time_s().unwrap_or(f64::INFINITY)
                    )
                })
                .collect();
            format!(
                "unstable equilibrium: {}; a simulation will depart from it",
                parts.join(", ")
            )
        }
        v => {
            let slow = &st.roots[0];
            format!(
                "{} equilibrium: slowest eigenvalue {:+.4}{:+.4}j 1/s ({} block)",
                v.name(),
                slow.eigenvalue.re,
                slow.eigenvalue.im.abs(),
                slow.block.name()
            )
        }
    }
}

/// A trim as `airship trim --json` prints it (with its stability), and the trim itself; what
/// [`report_trim`] would print is in the value (`trim_aids`, `warnings`).
pub fn trim_value(
    m: &Model,
    speed: f64,
    climb_deg: f64,
    turn_rate_deg_s: f64,
    aids: &[TrimVar],
) -> Result<(TrimResult, Option<modes::EquilibriumStability>, Value), InputError> {
    let r = if turn_rate_deg_s == 0.0 {
        trim_level(m, speed, climb_deg.to_radians(), aids)?
    } else {
        // A steady turn at a given rate: the rudder is an unknown, the turn rate is fixed.
        if speed < trim::HOVER_SPEED_M_S {
            return Err(InputError(
                "--turn-rate: a steady turn needs airspeed".into(),
            ));
        }
        let mut req = TrimRequest::level(m, speed);
        req.climb_rad = climb_deg.to_radians();
        req.turn_rate_rad_s = turn_rate_deg_s.to_radians();
        req.free.extend_from_slice(aids);
        trim::trim(m, &req).map_err(|e| {
            InputError(format!(
                "trim at {speed} m/s turning at {turn_rate_deg_s} deg/s: {}",
                trim_error(&e)
            ))
        })?
    };
    let stability = modes::equilibrium_stability(m, &r);
    let mut v = trim_json_checked(m, &r);
    v["stability"] = stability_json(stability.as_ref());
    v["speed_m_s"] = json!(speed);
    v["climb_deg"] = json!(climb_deg);
    v["requested_turn_rate_deg_s"] = json!(turn_rate_deg_s);
    // The aids asked for (`trim_aids` lists those that act, fallback aids included), so the
    // same trim can be solved again from this object (the Python package's `Simulation`).
    v["requested_aids"] = json!(aids
        .iter()
        .filter_map(|a| match a {
            TrimVar::Aid(x) => Some(x.name()),
            _ => None,
        })
        .collect::<Vec<_>>());
    add_air(&mut v, m);
    if let Some(b) = crate::commands::model::balance_json(m) {
        v["static_balance"] = b;
    }
    Ok((r, stability, v))
}

pub fn trim_cmd(
    m: &Model,
    speed: f64,
    climb_deg: f64,
    turn_rate_deg_s: f64,
    aids: &[TrimVar],
    as_json: bool,
) -> Result<(), InputError> {
    let (r, stability, v) = trim_value(m, speed, climb_deg, turn_rate_deg_s, aids)?;
    report_trim(m, &format!("trim at {speed} m/s"), &r);
    if !as_json {
        output::out(&air_line(m));
    }
    emit(as_json, &v, || {
        let mut s = format!(
            "Trim at {speed} m/s, climb {climb_deg} deg, turn rate {turn_rate_deg_s} deg/s ({} iterations, largest scaled residual {:.2e})\n",
            r.iterations,
            r.max_residual()
        );
        s += &format!(
            "  alpha {} deg  beta {} deg  theta {} deg  phi {} deg\n",
            fixed(r.alpha_rad.to_degrees(), 4),
            fixed(r.beta_rad.to_degrees(), 4),
            fixed(r.theta_rad.to_degrees(), 4),
            fixed(r.phi_rad.to_degrees(), 4)
        );
        s += &format!(
            "  u {} m/s  w {} m/s\n  thrust {} N  vectoring {} deg  elevator {} deg  rudder {} deg\n",
            fixed(r.state.velocity_m_s.x, 4),
            fixed(r.state.velocity_m_s.z, 4),
            fixed(r.inputs.thrust_n, 2),
            fixed(r.inputs.vectoring_rad.to_degrees(), 3),
            fixed(r.inputs.elevator_rad.to_degrees(), 4),
            fixed(r.inputs.rudder_rad.to_degrees(), 4)
        );
        for (k, val) in v["trim_aids"].as_object().unwrap() {
            s += &format!("  trim aid {k} = {}\n", val);
        }
        for (n, val) in EQUATIONS.iter().zip(r.residual) {
            s += &format!("  residual {n:28} {val:+.3e}\n");
        }
        s += &format!("  {}\n", stability_line(stability.as_ref()));
        s + &crate::commands::model::balance_text(m)
    });
    Ok(())
}

/// One rudder angle of a steady-turn sweep: what was asked, what the flaps apply, the trim.
pub struct TurnPoint {
    pub rudder_command_deg: f64,
    /// The rudder as applied (the command limited to where every rudder flap is at its limit).
    pub rudder_deg: f64,
    pub saturated: bool,
    pub result: Result<TrimResult, String>,
    /// The stability of the turn found (None without a turn, or with a non-finite linearisation).
    pub stability: Option<modes::EquilibriumStability>,
}

impl TurnPoint {
    /// Turn radius (m); None in straight flight (zero yaw rate).
    pub fn radius_m(&self, speed: f64) -> Option<f64> {
        let r = self.result.as_ref().ok()?;
        (r.turn_rate_rad_s.abs() > 1e-9).then(|| speed / r.turn_rate_rad_s.abs())
    }
}

pub fn turn_sweep(m: &Model, speed: f64, rudders_deg: &[f64]) -> Vec<TurnPoint> {
    let limit = trim::control_limit(m, TrimVar::Rudder);
    let applied: Vec<f64> = rudders_deg
        .iter()
        .map(|d| {
            let r = d.to_radians();
            if limit > 0.0 {
                r.clamp(-limit, limit)
            } else {
                r
            }
        })
        .collect();
    trim::steady_turn_sweep(m, speed, &applied)
        .into_iter()
        .zip(rudders_deg.iter().zip(&applied))
        .map(|(r, (&d, &a))| {
            let saturated = a != d.to_radians();
            // Unsaturated: the command itself (no degree-radian round trip in the record).
            let applied_deg = if saturated {
                (a.to_degrees() * 1e9).round() / 1e9
            } else {
                d
            };
            if saturated {
                crate::warn!(
                    "warning: rudder {d} deg is beyond the flaps' limit: applied at {:.4} deg",
                    a.to_degrees()
                );
            }
            match &r {
                Err(e) => crate::warn!("warning: rudder {d} deg: {}", trim_error(e)),
                Ok(t) => report_trim(m, &format!("rudder {d} deg"), t),
            }
            TurnPoint {
                rudder_command_deg: d,
                rudder_deg: applied_deg,
                saturated,
                stability: r
                    .as_ref()
                    .ok()
                    .and_then(|t| modes::equilibrium_stability(m, t)),
                result: r.map_err(|e| trim_error(&e)),
            }
        })
        .collect()
}

/// The sweep as JSON. Documented nulls: every number of a rudder angle that could not be trimmed
/// (its reason is in `failed`), and `turn_radius_m` in straight flight (zero yaw rate).
pub fn turn_json(speed: f64, pts: &[TurnPoint]) -> Value {
    let col = |f: &dyn Fn(&TrimResult) -> f64| {
        pts.iter()
            .map(|p| p.result.as_ref().map(|r| num(f(r))).unwrap_or(Value::Null))
            .collect::<Vec<_>>()
    };
    json!({
        "speed_m_s": speed,
        "rudder_command_deg": pts.iter().map(|p| p.rudder_command_deg).collect::<Vec<_>>(),
        "rudder_deg": pts.iter().map(|p| p.rudder_deg).collect::<Vec<_>>(),
        "saturated": pts.iter().map(|p| p.saturated).collect::<Vec<_>>(),
        "yaw_rate_deg_s": col(&|r| r.turn_rate_rad_s.to_degrees()),
        "turn_radius_m": pts.iter().map(|p| p.radius_m(speed).map(num).unwrap_or(Value::Null)).collect::<Vec<_>>(),
        "roll_deg": col(&|r| r.phi_rad.to_degrees()),
        "sideslip_deg": col(&|r| r.beta_rad.to_degrees()),
        "thrust_n": col(&|r| r.inputs.thrust_n),
        "elevator_deg": col(&|r| r.inputs.elevator_rad.to_degrees()),
        "trim_aids": pts.iter().map(|p| p.result.as_ref().map(|r| trim_json(r)["trim_aids"].clone()).unwrap_or(Value::Null)).collect::<Vec<_>>(),
        "stability": pts.iter().map(|p| stability_json(p.stability.as_ref())).collect::<Vec<_>>(),
        "failed": pts.iter().filter_map(|p| p.result.as_ref().err().map(|e| json!({"rudder_command_deg": p.rudder_command_deg, "reason": e}))).collect::<Vec<_>>(),
    })
}

fn turn_outputs(
    set: &mut OutputSet,
    speed: &str,
    v: f64,
    pts: &[TurnPoint],
) -> Result<(), Failure> {
    let mut csv = String::from(
        "rudder_command_deg,rudder_deg,saturated,yaw_rate_deg_s,turn_radius_m,roll_deg,sideslip_deg,thrust_n,elevator_deg\n",
    );
    for p in pts {
        let _ = write!(
            csv,
            "{},{},{}",
            p.rudder_command_deg,
            cell(p.rudder_deg),
            p.saturated as u8
        );
        match &p.result {
            Ok(r) => {
                let _ = writeln!(
                    csv,
                    ",{},{},{},{},{},{}",
                    cell(r.turn_rate_rad_s.to_degrees()),
                    p.radius_m(v).map(cell).unwrap_or_default(),
                    cell(r.phi_rad.to_degrees()),
                    cell(r.beta_rad.to_degrees()),
                    cell(r.inputs.thrust_n),
                    cell(r.inputs.elevator_rad.to_degrees())
                );
            }
            Err(_) => csv += ",,,,,,\n",
        }
    }
    set.write("turn_sweep.csv", csv.as_bytes())?;
    let ok: Vec<(&TurnPoint, &TrimResult)> = pts
        .iter()
        .filter_map(|p| p.result.as_ref().ok().map(|r| (p, r)))
        .collect();
    let x: Vec<f64> = ok.iter().map(|(p, _)| p.rudder_deg).collect();
    let ser = |label: &str, f: &dyn Fn(&TrimResult) -> f64| Series {
        label: label.into(),
        x: x.clone(),
        y: ok.iter().map(|(_, r)| f(r)).collect(),
        markers: true,
    };
    let fig = Figure {
        title: format!("Steady turns at {speed} (form of Li & Nahon Fig. 16)"),
        xlabel: "rudder as applied (deg, trailing edge left positive)".into(),
        panels: vec![
            Panel {
                ylabel: "yaw rate (deg/s)".into(),
                series: vec![ser("yaw rate", &|r| r.turn_rate_rad_s.to_degrees())],
                log_x: false,
            },
            Panel {
                ylabel: "angle (deg)".into(),
                series: vec![
                    ser("roll", &|r| r.phi_rad.to_degrees()),
                    ser("sideslip", &|r| r.beta_rad.to_degrees()),
                ],
                log_x: false,
            },
        ],
    };
    write_figure(set, "turn_sweep", &fig)
}

/// The checks of a steady-turn sweep (airspeed, rudder range, a rudder to sweep), then the sweep:
/// one point per rudder angle; an error when no angle could be trimmed.
pub fn turn_points(
    m: &Model,
    speed_label: &str,
    speed: f64,
    rudders_deg: &[f64],
) -> Result<Vec<TurnPoint>, Failure> {
    if speed < trim::HOVER_SPEED_M_S {
        return Err(Failure::Input(format!(
            "--speed: a steady turn needs airspeed (at least {} m/s)",
            trim::HOVER_SPEED_M_S
        )));
    }
    if let Some(r) = rudders_deg.iter().find(|r| r.abs() > 360.0) {
        return Err(Failure::Input(format!(
            "--rudder: {r:e} deg is outside -360..360 deg"
        )));
    }
    if trim::control_limit(m, TrimVar::Rudder) == 0.0 {
        return Err(Failure::Input(format!(
            "no flap of {} responds to the rudder (no fin has a flap with a rudder gain): there is no rudder to sweep",
            m.spec().name
        )));
    }
    let pts = turn_sweep(m, speed, rudders_deg);
    if pts.iter().all(|p| p.result.is_err()) {
        return Err(Failure::Input(format!(
            "no steady turn could be trimmed at {speed_label} for any rudder angle (each is reported above); nothing written"
        )));
    }
    Ok(pts)
}

/// Trim every rudder angle of a sweep, print the table (or JSON), write the files into `out` if
/// given. Some angles failed: exit 3 after writing the rest; all failed: exit 2, nothing written.
pub fn turn_report(
    m: &Model,
    speed_label: &str,
    speed: f64,
    rudders_deg: &[f64],
    out: Option<&Path>,
    as_json: bool,
) -> Result<(), Failure> {
    let pts = turn_points(m, speed_label, speed, rudders_deg)?;
    let failed = pts.iter().filter(|p| p.result.is_err()).count();
    let files = match out {
        Some(dir) => {
            let mut set = OutputSet::begin(dir)?;
            turn_outputs(&mut set, speed_label, speed, &pts)?;
            set.commit()?
        }
        None => Vec::new(),
    };
    let mut v = turn_json(speed, &pts);
    v["files"] = files_json(&files);
    add_air(&mut v, m);
    if !as_json {
        output::out(&air_line(m));
    }
    emit(as_json, &v, || {
        let mut s = format!(
            "Steady turns at {speed_label}\n{:>10} {:>10} {:>14} {:>14} {:>10} {:>10} {:>10}\n",
            "rudder", "applied", "yaw rate", "radius", "roll", "sideslip", "thrust"
        );
        s += &format!(
            "{:>10} {:>10} {:>14} {:>14} {:>10} {:>10} {:>10}\n",
            "deg", "deg", "deg/s", "m", "deg", "deg", "N"
        );
        for p in &pts {
            let applied = format!("{:.2}{}", p.rudder_deg, if p.saturated { "*" } else { "" });
            match &p.result {
                Ok(r) => {
                    s += &format!(
                        "{:10.2} {:>10} {:>14} {:>14} {:>10} {:>10} {:>10}\n",
                        p.rudder_command_deg,
                        applied,
                        fixed(r.turn_rate_rad_s.to_degrees(), 4),
                        p.radius_m(speed)
                            .map(|x| format!("{x:.1}"))
                            .unwrap_or_else(|| "-".into()),
                        fixed(r.phi_rad.to_degrees(), 3),
                        fixed(r.beta_rad.to_degrees(), 3),
                        fixed(r.inputs.thrust_n, 1)
                    );
                }
                Err(_) => {
                    s += &format!(
                        "{:10.2} {:>10} {:>14}\n",
                        p.rudder_command_deg, applied, "no trim"
                    )
                }
            }
        }
        if pts.iter().any(|p| p.saturated) {
            s += "* rudder beyond the flaps' limit, applied at the limit\n";
        }
        if pts
            .iter()
            .any(|p| p.result.is_ok() && p.radius_m(speed).is_none())
        {
            s += "radius - : straight flight (zero yaw rate)\n";
        }
        let found: Vec<&TurnPoint> = pts.iter().filter(|p| p.result.is_ok()).collect();
        let departing: Vec<&&TurnPoint> = found
            .iter()
            .filter(|p| {
                p.stability
                    .as_ref()
                    .is_none_or(|st| st.verdict() != modes::Stability::Stable)
            })
            .collect();
        if departing.is_empty() {
            s += "every turn found is a stable equilibrium (every eigenvalue of its linearisation has a negative real part)\n";
        }
        for p in departing {
            s += &format!(
                "rudder {:.2} deg: {}\n",
                p.rudder_command_deg,
                stability_line(p.stability.as_ref())
            );
        }
        s += &wrote(&files);
        s
    });
    if failed > 0 {
        return Err(Failure::Partial(format!(
            "{failed} of {} rudder angles could not be trimmed (each is reported above; their cells are empty)",
            pts.len()
        )));
    }
    Ok(())
}

pub fn turn_cmd(
    m: &Model,
    speed: &SpeedArg,
    rudders_deg: &[f64],
    out: Option<&Path>,
    as_json: bool,
) -> Result<(), Failure> {
    turn_report(m, &speed.label(), speed.m_s, rudders_deg, out, as_json)
}

/// The scenario's vehicle as a model, with the scenario's wind override applied.
pub fn load_model(sc: &Scenario) -> Result<Model, InputError> {
    Ok(load_flight_model(sc)?.0)
}

/// As [`load_model`], with the steady wind before the scenario's `[wind_profile]` (the
/// profile's reference wind, for [`Scenario::environment`]).
pub fn load_flight_model(sc: &Scenario) -> Result<(Model, [f64; 3]), InputError> {
    let mut spec: VehicleSpec = input::parse_toml(&sc.vehicle_source)?;
    let wind = sc.apply_wind(&mut spec);
    let m = start_model(&spec, sc).map_err(|e| start_error(sc, &e))?;
    sc.check_hold_controls(&m)?;
    Ok((m, wind))
}
/// A model error naming the vehicle file's field, or the scenario's starting altitude.
pub fn start_error(sc: &Scenario, e: &airship_core::SpecError) -> InputError {
    if e.field == "altitude_m" {
        let field = match sc.start {
            scenario::Start::Trim { .. } => "trim.position_ned_m[2]",
            scenario::Start::Initial { .. } => "initial.position_ned_m[2]",
        };
        InputError(format!(
            "scenario {}: field `{field}`: {}",
            sc.spec.name, e.message
        ))
    } else {
        input::spec_error(&sc.vehicle_source, e)
    }
}

/// A scenario's vehicle built at its starting altitude (the `[trim]` position or the
/// `[initial]` one): in the standard atmosphere the trim and the start then see the air there, and
/// the flight starts at the model's own density. A fixed density builds as `Model::new` does.
pub fn start_model(spec: &VehicleSpec, sc: &Scenario) -> Result<Model, airship_core::SpecError> {
    let down = match &sc.start {
        scenario::Start::Trim { position_ned_m, .. } => position_ned_m[2],
        scenario::Start::Initial { state, .. } => state.position_ned_m.z,
    };
    if spec.environment.atmosphere.is_none() || down == 0.0 {
        Model::new(spec)
    } else {
        Model::new_at_altitude(spec, -down)
    }
}

/// The environment a scenario's vehicle flies in: the standard atmosphere by altitude, or
/// `None` for a fixed density (the model's own steady air, as before).
pub fn flight_air(m: &Model) -> Option<airship_core::StandardAir> {
    (!m.atmosphere().is_fixed()).then(|| m.standard_air())
}

/// The air a scenario flies in: its turbulence, gusts or wind profile (over the vehicle's own
/// atmosphere), or the vehicle's standard atmosphere by altitude; `None` is the model's own steady
/// air, exactly as before either existed.
#[derive(Debug, Clone)]
pub enum FlightAir {
    /// The vehicle's standard atmosphere, with its steady wind.
    Standard(airship_core::StandardAir),
    /// The scenario's wind field (its rows carry the wind columns).
    Field(Box<TurbulentAir>),
}

impl airship_core::Environment for FlightAir {
    #[inline]
    fn air(&self, p: &nalgebra::Vector3<f64>, t: f64) -> airship_core::AirSample {
        match self {
            FlightAir::Standard(a) => a.air(p, t),
            FlightAir::Field(a) => a.air(p, t),
        }
    }
    fn density_and_wind_at(
        &self,
        p: &[nalgebra::Vector3<f64>],
        t: f64,
        out: &mut [(f64, nalgebra::Vector3<f64>)],
    ) {
        match self {
            FlightAir::Standard(a) => a.density_and_wind_at(p, t, out),
            FlightAir::Field(a) => a.density_and_wind_at(p, t, out),
        }
    }
    fn density_and_body_wind_at(
        &self,
        p: &nalgebra::Vector3<f64>,
        attitude: &nalgebra::UnitQuaternion<f64>,
        offsets: &[nalgebra::Vector3<f64>],
        t: f64,
        out: &mut [(f64, nalgebra::Vector3<f64>)],
    ) {
        match self {
            FlightAir::Standard(a) => a.density_and_body_wind_at(p, attitude, offsets, t, out),
            FlightAir::Field(a) => a.density_and_body_wind_at(p, attitude, offsets, t, out),
        }
    }
    fn is_uniform(&self) -> bool {
        match self {
            FlightAir::Standard(a) => a.is_uniform(),
            FlightAir::Field(a) => a.is_uniform(),
        }
    }
    fn step_done(&mut self, t: f64, p: &nalgebra::Vector3<f64>) {
        match self {
            FlightAir::Standard(a) => a.step_done(t, p),
            FlightAir::Field(a) => a.step_done(t, p),
        }
    }
    fn has_state(&self) -> bool {
        match self {
            FlightAir::Standard(a) => a.has_state(),
            FlightAir::Field(a) => a.has_state(),
        }
    }
}

/// A scenario's air for a flight of `m` from `start` ([`FlightAir`]); `wind_ned_m_s` is the
/// reference wind [`Scenario::apply_wind`] returned and `seed` replaces the turbulence's.
pub fn scenario_air(
    sc: &Scenario,
    m: &Model,
    wind_ned_m_s: [f64; 3],
    start: &State,
    seed: Option<u64>,
) -> Result<Option<FlightAir>, InputError> {
    Ok(match sc.environment(m, wind_ned_m_s, start, seed)? {
        Some(field) => Some(FlightAir::Field(Box::new(field))),
        None => flight_air(m).map(FlightAir::Standard),
    })
}

/// CSV header of a time history: states, inputs, air data, then every term's force and moment.
pub fn csv_header(m: &Model) -> String {
    let mut h = String::from(
        "time_s,u_m_s,v_m_s,w_m_s,p_deg_s,q_deg_s,r_deg_s,phi_deg,theta_deg,psi_deg,north_m,east_m,down_m,\
airspeed_m_s,alpha_deg,beta_deg,elevator_deg,rudder_deg,aileron_deg,thrust_n,vectoring_deg",
    );
    let t = m.terms(&State::rest(), &Inputs::default());
    for (name, _) in t.named() {
        for c in ["fx_n", "fy_n", "fz_n", "mx_n_m", "my_n_m", "mz_n_m"] {
            h += &format!(",{name}_{c}");
        }
    }
    h + COMMAND_COLUMNS
}

/// The columns a flight in turbulence, gusts or shear appends: the wind at the CV, NED.
pub const WIND_COLUMNS: &str = ",wind_n_m_s,wind_e_m_s,wind_d_m_s";

/// The raw commands (before the actuators' limits) and the saturation flags, appended to every
/// time-history row; the input columns before them are the commands as applied.
/// `saturated` is the sum of elevator 1, rudder 2, aileron 4, any flap 8, thrust 16, vectoring 32.
pub const COMMAND_COLUMNS: &str =
    ",elevator_cmd_deg,rudder_cmd_deg,aileron_cmd_deg,thrust_cmd_n,vectoring_cmd_deg,saturated";

/// What [`csv_row`] computed besides the line, for the plot and the saturation log.
pub struct RowData {
    pub airspeed_m_s: f64,
    pub alpha_rad: f64,
    pub beta_rad: f64,
    /// The commands as applied.
    pub applied: Inputs,
    pub saturation: Saturation,
}

/// One CSV row of the commands `u`: the inputs as applied, then the raw commands and the
/// saturation flags.
pub fn csv_row(m: &Model, t: f64, s: &State, u: &Inputs, line: &mut String) -> RowData {
    csv_row_in(m, None, t, s, u, line)
}

/// As [`csv_row`], in a scenario's air when given: the air data and the terms with its wind at
/// the CV (and wherever the model samples it), and [`WIND_COLUMNS`] at the end.
pub fn csv_row_in(
    m: &Model,
    env: Option<&FlightAir>,
    t: f64,
    s: &State,
    u: &Inputs,
    line: &mut String,
) -> RowData {
    line.clear();
    let mut vals = Vec::with_capacity(ROW_CAPACITY);
    let (row, saturated_at) = row_values_in(m, env, t, s, u, &mut vals);
    // ryu: shortest round-trip formatting, deterministic and several times faster than Display.
    let mut buf = ryu::Buffer::new();
    for (i, x) in vals.iter().enumerate() {
        if i > 0 {
            line.push(',');
        }
        if i == saturated_at {
            // The saturation flags, an integer.
            line.push_str(&row.saturation.bits().to_string());
        } else {
            line.push_str(buf.format(*x));
        }
    }
    row
}

/// Room for a row of every vehicle without reallocating (21 + 6 per term + 6 command columns
/// + 3 wind columns).
const ROW_CAPACITY: usize = 160;

/// The numbers of one time-history row, in the columns of [`csv_header`], appended to `vals`
/// (the `saturated` flags as a float); what [`csv_row`] formats.
pub fn row_values(m: &Model, t: f64, s: &State, u: &Inputs, vals: &mut Vec<f64>) -> RowData {
    row_values_in(m, None, t, s, u, vals).0
}

/// As [`row_values`], in a scenario's air when given (then [`WIND_COLUMNS`] follow the
/// `saturated` flags); also returns the index of the `saturated` column.
pub fn row_values_in(
    m: &Model,
    env: Option<&FlightAir>,
    t: f64,
    s: &State,
    u: &Inputs,
    vals: &mut Vec<f64>,
) -> (RowData, usize) {
    let (a, sat) = limits::applied_at(m, u, s);
    let (v, alpha, beta, wind) = match env {
        None => {
            let ad = airship_core::aero::air_data(m, s);
            (ad.airspeed_m_s, ad.alpha_rad, ad.beta_rad, None)
        }
        Some(e) => {
            let w = e.air(&s.position_ned_m, t).wind_ned_m_s;
            let air = s.velocity_m_s - s.attitude.inverse_transform_vector(&w);
            let v = air.norm();
            let beta = if v > 0.0 {
                (air.y / v).clamp(-1.0, 1.0).asin()
            } else {
                0.0
            };
            // Only a scenario's wind field adds the wind columns.
            let columns = matches!(e, FlightAir::Field(_)).then_some(w);
            (v, air.z.atan2(air.x), beta, columns)
        }
    };
    let (phi, theta, psi) = s.euler();
    let w = s.omega_rad_s;
    vals.extend_from_slice(&[
        t,
        s.velocity_m_s.x,
        s.velocity_m_s.y,
        s.velocity_m_s.z,
        w.x.to_degrees(),
        w.y.to_degrees(),
        w.z.to_degrees(),
        phi.to_degrees(),
        theta.to_degrees(),
        psi.to_degrees(),
        s.position_ned_m.x,
        s.position_ned_m.y,
        s.position_ned_m.z,
        v,
        alpha.to_degrees(),
        beta.to_degrees(),
        a.elevator_rad.to_degrees(),
        a.rudder_rad.to_degrees(),
        a.aileron_rad.to_degrees(),
        a.thrust_n,
        a.vectoring_rad.to_degrees(),
    ]);
    // In a scenario's air, or the vehicle's standard atmosphere, the terms are those of the
    // air where the ship is.
    let terms = match (env, flight_air(m)) {
        (Some(e), _) => m.terms_in(e, t, s, u),
        (None, Some(standard)) => m.terms_in(&standard, t, s, u),
        (None, None) => m.terms(s, u),
    };
    for (_, wr) in terms.named() {
        vals.extend(wr.force.iter().chain(wr.moment.iter()));
    }
    vals.extend_from_slice(&[
        u.elevator_rad.to_degrees(),
        u.rudder_rad.to_degrees(),
        u.aileron_rad.to_degrees(),
        u.thrust_n,
        u.vectoring_rad.to_degrees(),
        f64::from(sat.bits()),
    ]);
    let saturated_at = vals.len() - 1;
    if let Some(w) = wind {
        vals.extend(w.iter());
    }
    (
        RowData {
            airspeed_m_s: v,
            alpha_rad: alpha,
            beta_rad: beta,
            applied: a,
            saturation: sat,
        },
        saturated_at,
    )
}

/// Command-line overrides of a scenario's integration settings, and the run's limits.
#[derive(Debug, Clone)]
pub struct SimOptions {
    pub duration_s: Option<f64>,
    pub step_s: Option<f64>,
    pub integrator: Option<scenario::IntegratorKind>,
    pub tolerance: Option<f64>,
    pub json: bool,
    /// Refuse a run whose time history would exceed this many bytes.
    pub max_output_bytes: f64,
    /// Refuse a run that would take more steps than this.
    pub max_steps: f64,
}

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions {
            duration_s: None,
            step_s: None,
            integrator: None,
            tolerance: None,
            json: false,
            max_output_bytes: 1024.0 * 1048576.0,
            max_steps: 1e8,
        }
    }
}

/// Apply the command-line overrides to a scenario, each checked against it.
pub fn apply_options(sc: &mut Scenario, o: &SimOptions) -> Result<(), InputError> {
    if sc.rudders_deg.is_some() {
        // A turn sweep is a set of trims: no time, no integrator.
        for (flag, given) in [
            ("duration", o.duration_s.is_some()),
            ("step", o.step_s.is_some()),
            ("integrator", o.integrator.is_some()),
            ("tolerance", o.tolerance.is_some()),
        ] {
            if given {
                return Err(InputError(format!(
                    "--{flag}: scenario {} is a steady-turn sweep (a set of trims, no time integration): the flag does not apply",
                    sc.spec.name
                )));
            }
        }
        return Ok(());
    }
    if let Some(d) = o.duration_s {
        if !(d.is_finite() && d > 0.0) {
            return Err(InputError(format!(
                "--duration: must be a finite number greater than zero, got {d}"
            )));
        }
        sc.duration_s = d;
    }
    let bad = |flag: &str| {
        InputError(format!(
            "--{flag}: must be a finite number greater than zero"
        ))
    };
    let step = match o.step_s {
        Some(h) if !(h.is_finite() && h > 0.0) => return Err(bad("step")),
        Some(h) => h,
        None => sc.integrator.step_s(),
    };
    if step > sc.duration_s {
        return Err(InputError(format!(
            "{}: the step {step} s is longer than the duration {} s",
            if o.step_s.is_some() {
                "--step"
            } else {
                "step_s"
            },
            sc.duration_s
        )));
    }
    if let Some((feature, what)) = sc.plan.shortest_feature_s() {
        if step > feature {
            return Err(InputError(format!(
                "{}: the step {step} s is longer than the shortest feature of the inputs ({what}, {feature} s): the integrator would step over it",
                if o.step_s.is_some() { "--step" } else { "step_s" },
            )));
        }
    }
    let tol = match (o.tolerance, sc.integrator) {
        (Some(t), _) if !(t.is_finite() && t > 0.0 && t < 1.0) => {
            return Err(InputError("--tolerance: must lie in (0, 1)".into()))
        }
        (Some(t), _) => t,
        (None, sim::Integrator::Adaptive { rtol, .. }) => rtol,
        (None, _) => sim::DEFAULT_TOLERANCE,
    };
    let kind = o.integrator.unwrap_or(if sc.integrator.is_adaptive() {
        scenario::IntegratorKind::Adaptive
    } else {
        scenario::IntegratorKind::Rk4
    });
    if o.tolerance.is_some() && kind == scenario::IntegratorKind::Rk4 {
        return Err(InputError(
            "--tolerance: applies to the adaptive integrator only (this run uses RK4; add --integrator adaptive)".into(),
        ));
    }
    sc.integrator = match kind {
        scenario::IntegratorKind::Rk4 => sim::Integrator::Rk4 { step_s: step },
        scenario::IntegratorKind::Adaptive => sim::Integrator::Adaptive {
            rtol: tol,
            atol: tol,
            max_step_s: step,
        },
    };
    if o.step_s.is_some() && sc.spec.output_interval_s.is_none() {
        sc.output_interval_s = step;
    }
    Ok(())
}

fn state_json(s: &State) -> Value {
    let (phi, theta, psi) = s.euler();
    json!({
        "u_m_s": s.velocity_m_s.x, "v_m_s": s.velocity_m_s.y, "w_m_s": s.velocity_m_s.z,
        "p_rad_s": s.omega_rad_s.x, "q_rad_s": s.omega_rad_s.y, "r_rad_s": s.omega_rad_s.z,
        "phi_rad": phi, "theta_rad": theta, "psi_rad": psi,
        "north_m": s.position_ned_m.x, "east_m": s.position_ned_m.y, "down_m": s.position_ned_m.z,
    })
}

/// The state a time scenario starts from and the commands it holds there: its trim (reported
/// like every trim), or its `[initial]` block.
pub fn initial_condition(m: &Model, sc: &Scenario) -> Result<(State, Inputs), InputError> {
    match &sc.start {
        scenario::Start::Trim {
            speed_m_s,
            climb_rad,
            position_ned_m,
        } => {
            let tr = trim_level(m, *speed_m_s, *climb_rad, &sc.aids)?;
            report_trim(m, &format!("scenario {}", sc.spec.name), &tr);
            let state = State {
                position_ned_m: nalgebra::Vector3::from(*position_ned_m),
                ..tr.state
            };
            Ok((state, tr.inputs))
        }
        scenario::Start::Initial { state, inputs } => Ok((*state, *inputs)),
    }
}

/// Which channels saturated during a run, and when first.
#[derive(Debug, Clone, Default)]
pub struct SaturationLog {
    pub any: Saturation,
    /// (channel, first time saturated, rows saturated)
    pub channels: Vec<(&'static str, f64, usize)>,
}

impl SaturationLog {
    pub fn add(&mut self, t: f64, s: Saturation) {
        if !s.any() {
            return;
        }
        self.any = self.any.union(s);
        for n in s.names() {
            match self.channels.iter_mut().find(|c| c.0 == n) {
                Some(c) => c.2 += 1,
                None => self.channels.push((n, t, 1)),
            }
        }
    }

    pub fn json(&self, rows: usize) -> Value {
        Value::from(
            self.channels
                .iter()
                .map(|(n, t, k)| json!({"channel": n, "first_time_s": t, "rows": k, "of_rows": rows}))
                .collect::<Vec<_>>(),
        )
    }

    pub fn text(&self, rows: usize) -> String {
        self.channels
            .iter()
            .map(|(n, t, k)| {
                format!("warning: the {n} command exceeded the actuators' limit (first at t = {t} s, {k} of {rows} recorded rows); the applied value is recorded\n")
            })
            .collect()
    }
}

/// Bytes per time-history row, at most: every column is a shortest round-trip number of at most
/// 24 characters (ryu's bound) plus its separator.
fn row_bytes_bound(m: &Model) -> f64 {
    25.0 * csv_header(m).split(',').count() as f64
}

pub fn simulate_cmd(
    arg: Option<&str>,
    out: Option<&Path>,
    opts: &SimOptions,
) -> Result<(), Failure> {
    let mut sc = scenario::load(arg, None)?;
    apply_options(&mut sc, opts)?;
    let (m, wind) = load_flight_model(&sc)?;
    if let Some(rudders) = &sc.rudders_deg {
        let speed = sc.trim_speed().expect("a turn sweep starts from [trim]");
        if !opts.json {
            output::out(&format!(
                "scenario {} ({}): {}: steady-turn sweep of {} rudder angles\n",
                sc.spec.name,
                m.spec().name,
                sc.spec.description,
                rudders.len()
            ));
        }
        return turn_report(&m, &format!("{speed} m/s"), speed, rudders, out, opts.json);
    }
    let steps = sc.integrator.min_steps(sc.duration_s);
    if steps > opts.max_steps {
        return Err(Failure::Input(format!(
            "scenario {}: {} s at a step of {} s is {steps:.3e} steps, more than --max-steps {:.3e}: shorten the duration, lengthen the step or raise --max-steps",
            sc.spec.name,
            sc.duration_s,
            sc.integrator.step_s(),
            opts.max_steps
        )));
    }
    let rows_est = (sc.duration_s / sc.output_interval_s).floor() + 2.0;
    if rows_est > opts.max_steps {
        return Err(Failure::Input(format!(
            "scenario {}: output_interval_s {} s over {} s is {rows_est:.3e} rows, more than --max-steps {:.3e}: lengthen output_interval_s",
            sc.spec.name, sc.output_interval_s, sc.duration_s, opts.max_steps
        )));
    }
    if out.is_some() {
        let bytes = rows_est * row_bytes_bound(&m);
        if bytes > opts.max_output_bytes {
            return Err(Failure::Input(format!(
                "scenario {}: the time history would be up to {:.0} MiB ({rows_est:.0} rows every {} s), more than --max-output-mib {:.0}: set output_interval_s in the scenario (e.g. {:.3} s keeps it under the limit), shorten the duration or raise --max-output-mib",
                sc.spec.name,
                bytes / 1048576.0,
                sc.output_interval_s,
                opts.max_output_bytes / 1048576.0,
                sc.output_interval_s * bytes / opts.max_output_bytes * 1.01,
            )));
        }
    }
    let (start, base) = initial_condition(&m, &sc)?;
    sc.plan.base = base;
    let mut autopilot = sc.autopilot(&start);
    let mut env = scenario_air(&sc, &m, wind, &start, None)?;
    let mut plan_ctl = sc.plan.clone();
    let fail = |e: String| {
        Failure::Input(format!(
            "scenario {}: {e}{}",
            sc.spec.name,
            if out.is_some() {
                " (no output written)"
            } else {
                ""
            }
        ))
    };
    let t0 = std::time::Instant::now();
    let (stats, rec_rows, sat, last, files) = match out {
        Some(dir) => {
            let mut set = OutputSet::begin(dir)?;
            let mut csv = set.create("time_history.csv")?;
            let progress = std::io::stderr().is_terminal() && rows_est > 2e5;
            let rec = match (env.as_mut(), autopilot.as_mut()) {
                (Some(e), ap) => record_csv_in(
                    &m,
                    e,
                    &start,
                    match ap {
                        Some(ap) => ap,
                        None => &mut plan_ctl,
                    },
                    sc.integrator,
                    sc.duration_s,
                    sc.output_interval_s,
                    &mut csv,
                    progress,
                ),
                (None, Some(ap)) => record_csv_with(
                    &m,
                    &start,
                    ap,
                    sc.integrator,
                    sc.duration_s,
                    sc.output_interval_s,
                    &mut csv,
                    progress,
                ),
                (None, None) => record_csv(
                    &m,
                    &start,
                    &sc.plan,
                    sc.integrator,
                    sc.duration_s,
                    sc.output_interval_s,
                    &mut csv,
                    progress,
                ),
            }
            .map_err(fail)?;
            crate::files::finish(csv, "time_history.csv")?;
            write_figure(
                &mut set,
                "response",
                &response_figure(&sc, &m, &rec.plot_rows),
            )?;
            let files = set.commit()?;
            (rec.stats, rec.rows, rec.saturation, rec.last, files)
        }
        None => {
            let mut sat = SaturationLog::default();
            let mut rows = 0usize;
            let mut last = start;
            let observe = |t: f64, s: &State, u: &Inputs| {
                sat.add(t, limits::applied_at(&m, u, s).1);
                rows += 1;
                last = *s;
                true
            };
            let (dur, dt) = (sc.duration_s, sc.output_interval_s);
            match (env.as_mut(), autopilot.as_mut()) {
                (Some(e), ap) => {
                    let ctl: &mut dyn sim::Controller = match ap {
                        Some(ap) => ap,
                        None => &mut plan_ctl,
                    };
                    sim::simulate_sampled_in(&m, e, &start, ctl, sc.integrator, dur, dt, observe)
                }
                (None, Some(ap)) => {
                    sim::simulate_sampled_with(&m, &start, ap, sc.integrator, dur, dt, observe)
                }
                (None, None) => {
                    sim::simulate_sampled(&m, &start, &sc.plan, sc.integrator, dur, dt, observe)
                }
            }
            .map_err(|e| fail(e.to_string()))
            .map(|stats| (stats, rows, sat, last, Vec::new()))?
        }
    };
    let wall = t0.elapsed().as_secs_f64();
    if let Some(gm) = m.gas() {
        // The gas has no state of its own in a flight (docs/model.md): say where that matters.
        let (h, atm) = (-last.position_ned_m.z, m.atmosphere());
        if let Some(ph) = gm.gas.pressure_height_m(atm).filter(|ph| h > *ph) {
            crate::warn!("warning: the run ended at {h:.1} m, above the pressure height {ph:.1} m: the gas there is taken as vented (a descent after venting would regain it; docs/model.md)");
        }
        if let Some(full) = gm.gas.ballonets_full_altitude_m(atm).filter(|f| h < *f) {
            crate::warn!("warning: the run ended at {h:.1} m, below {full:.1} m where the ballonets are full: the envelope would go slack there (the model keeps the hull's shape)");
        }
    }
    let from = match sc.trim_speed() {
        Some(v) => format!("trim at {v} m/s"),
        None => format!(
            "start from [initial] at {:.3} m/s",
            start.velocity_m_s.norm()
        ),
    };
    let v = json!({
        "scenario": sc.spec.name, "vehicle": m.spec().name, "duration_s": sc.duration_s,
        "start": from,
        "trim_thrust_n": base.thrust_n, "trim_elevator_deg": base.elevator_rad.to_degrees(),
        "steps": stats.steps, "rejected_steps": stats.rejected, "derivative_evaluations": stats.derivative_evaluations,
        "rows": rec_rows,
        "wall_s": wall, "sim_seconds_per_wall_second": num(sc.duration_s / wall),
        "final_state": state_json(&last),
        "saturation": sat.json(rec_rows),
        "files": files_json(&files),
    });
    let mut v = v;
    if let Some(a) = &sc.air {
        v["air"] = air_json(a);
    }
    if !opts.json && sat.any.any() {
        crate::warn!("{}", sat.text(rec_rows).trim_end());
    }
    emit(opts.json, &v, || {
        let mut s = format!(
            "scenario {} ({}): {}\n{} s simulated in {wall:.3} s, {} steps ({} rejected), {} derivative evaluations; {from}: thrust {:.1} N, elevator {:.3} deg\n",
            sc.spec.name, m.spec().name, sc.spec.description, sc.duration_s, stats.steps, stats.rejected,
            stats.derivative_evaluations, base.thrust_n, base.elevator_rad.to_degrees()
        );
        if files.is_empty() {
            s += "no files written (pass --out DIR for time_history.csv and response.svg/.png)\n";
        }
        s + &wrote(&files)
    });
    Ok(())
}

/// What [`record_csv`] gives: statistics, the number of rows written, the saturation log, the
/// final state, and at most [`PLOT_ROWS`] evenly spaced rows for the response plot.
pub struct Recording {
    pub stats: sim::SimStats,
    pub rows: usize,
    pub saturation: SaturationLog,
    pub last: State,
    pub plot_rows: Vec<[f64; 11]>,
}

/// The response plot keeps at most about this many rows (memory stays bounded however long the run).
pub const PLOT_ROWS: usize = 4000;

/// Fly a plan and stream the CSV time history (header, then one row every `interval_s`) to `w`.
#[allow(clippy::too_many_arguments)]
pub fn record_csv<W: Write>(
    m: &Model,
    initial: &State,
    plan: &sim::InputPlan,
    integrator: sim::Integrator,
    duration_s: f64,
    interval_s: f64,
    w: &mut W,
    progress: bool,
) -> Result<Recording, String> {
    record_csv_by(
        m,
        None,
        initial,
        duration_s,
        interval_s,
        w,
        progress,
        |observe| {
            sim::simulate_sampled(
                m, initial, plan, integrator, duration_s, interval_s, observe,
            )
        },
    )
}

/// As [`record_csv_with`], flying in a scenario's air; the rows carry its wind at the CV.
#[allow(clippy::too_many_arguments)]
pub fn record_csv_in<W: Write>(
    m: &Model,
    env: &mut FlightAir,
    initial: &State,
    ctl: &mut dyn sim::Controller,
    integrator: sim::Integrator,
    duration_s: f64,
    interval_s: f64,
    w: &mut W,
    progress: bool,
) -> Result<Recording, String> {
    // The observer samples its own copy (the integrator holds the flight's); both are the same
    // function of the seed, the copy kept as far ahead as the observed state.
    let mut seen = env.clone();
    record_csv_by(
        m,
        Some(&mut seen),
        initial,
        duration_s,
        interval_s,
        w,
        progress,
        |observe| {
            sim::simulate_sampled_in(
                m, env, initial, ctl, integrator, duration_s, interval_s, observe,
            )
        },
    )
}

/// Every time-history row of a scenario flown from its start, as numbers in the columns of
/// `time_history.csv`, with that header: the flight `simulate` makes (its air, its holds or its
/// plan), for callers that want the numbers rather than the file (the Python package). `m` and
/// `wind_ned_m_s` are what [`load_flight_model`] returned for `sc`.
pub fn scenario_rows(
    m: &Model,
    sc: &mut Scenario,
    wind_ned_m_s: [f64; 3],
) -> Result<(String, Vec<f64>), String> {
    let (start, base) = initial_condition(m, sc).map_err(|e| e.0)?;
    sc.plan.base = base;
    let mut env = scenario_air(sc, m, wind_ned_m_s, &start, None).map_err(|e| e.0)?;
    let header = format!(
        "{}{}",
        csv_header(m),
        if matches!(env, Some(FlightAir::Field(_))) {
            WIND_COLUMNS
        } else {
            ""
        }
    );
    // The rows sample their own copy of the air, kept as far ahead as the observed state (as
    // `record_csv_in` does).
    let mut seen = env.clone();
    let mut autopilot = sc.autopilot(&start);
    let mut plan_ctl = sc.plan.clone();
    let mut vals = Vec::new();
    let observe = |t: f64, s: &State, u: &Inputs| {
        if let Some(e) = seen.as_mut() {
            airship_core::Environment::step_done(e, t, &s.position_ned_m);
        }
        row_values_in(m, seen.as_ref(), t, s, u, &mut vals);
        true
    };
    let (dur, dt, i) = (sc.duration_s, sc.output_interval_s, sc.integrator);
    match (env.as_mut(), autopilot.as_mut()) {
        (Some(e), ap) => {
            let ctl: &mut dyn sim::Controller = match ap {
                Some(ap) => ap,
                None => &mut plan_ctl,
            };
            sim::simulate_sampled_in(m, e, &start, ctl, i, dur, dt, observe)
        }
        (None, Some(ap)) => sim::simulate_sampled_with(m, &start, ap, i, dur, dt, observe),
        (None, None) => sim::simulate_sampled(m, &start, &sc.plan, i, dur, dt, observe),
    }
    .map_err(|e| format!("scenario {}: {e}", sc.spec.name))?;
    Ok((header, vals))
}

/// What `simulate --json` reports of a scenario's air.
fn air_json(a: &scenario::AirSpec) -> Value {
    json!({
        "turbulence": a.turbulence.map(|t| json!({
            "model": match t.model {
                airship_core::turbulence::SpectrumModel::Dryden => "dryden",
                airship_core::turbulence::SpectrumModel::VonKarman => "von_karman",
            },
            "sigma_m_s": t.scales.sigma_m_s,
            "scale_length_m": t.scales.length_m,
            "seed": t.seed,
            "altitude_m": a.reference_altitude_m,
        })),
        "gusts": a.gusts.len(),
        "wind_profile": a.profile.map(|p| match p {
            airship_core::turbulence::WindProfile::Power { .. } => "power",
            airship_core::turbulence::WindProfile::Log { .. } => "log",
        }),
    })
}

/// As [`record_csv`], with any [`sim::Controller`] (a scenario's holds) instead of a plan.
#[allow(clippy::too_many_arguments)]
pub fn record_csv_with<W: Write>(
    m: &Model,
    initial: &State,
    ctl: &mut dyn sim::Controller,
    integrator: sim::Integrator,
    duration_s: f64,
    interval_s: f64,
    w: &mut W,
    progress: bool,
) -> Result<Recording, String> {
    record_csv_by(
        m,
        None,
        initial,
        duration_s,
        interval_s,
        w,
        progress,
        |observe| {
            sim::simulate_sampled_with(m, initial, ctl, integrator, duration_s, interval_s, observe)
        },
    )
}

type Observer<'o> = &'o mut dyn FnMut(f64, &State, &Inputs) -> bool;

#[allow(clippy::too_many_arguments)]
fn record_csv_by<W: Write>(
    m: &Model,
    mut env: Option<&mut FlightAir>,
    initial: &State,
    duration_s: f64,
    interval_s: f64,
    w: &mut W,
    progress: bool,
    fly: impl FnOnce(Observer) -> Result<sim::SimStats, sim::SimError>,
) -> Result<Recording, String> {
    let wind_cols = if matches!(env, Some(FlightAir::Field(_))) {
        WIND_COLUMNS
    } else {
        ""
    };
    writeln!(w, "{}{wind_cols}", csv_header(m)).map_err(|e| e.to_string())?;
    let rows_est = (duration_s / interval_s).floor() as usize + 2;
    let stride = rows_est.div_ceil(PLOT_ROWS).max(1);
    let mut plot_rows: Vec<[f64; 11]> = Vec::with_capacity(rows_est.min(PLOT_ROWS) + 2);
    let mut line = String::new();
    let mut io_err: Option<std::io::Error> = None;
    let mut last_pct = -1;
    let mut k = 0usize;
    let mut sat = SaturationLog::default();
    let mut last = *initial;
    let stats = fly(&mut |t, s, u| {
        let row = match env.as_deref_mut() {
            None => csv_row(m, t, s, u, &mut line),
            Some(e) => {
                e.step_done(t, &s.position_ned_m);
                csv_row_in(m, Some(e), t, s, u, &mut line)
            }
        };
        sat.add(t, row.saturation);
        if let Err(e) = writeln!(w, "{line}") {
            io_err = Some(e);
            return false;
        }
        let at_end = t >= duration_s - 1e-9 * interval_s;
        if k.is_multiple_of(stride) || at_end {
            let (phi, theta, _) = s.euler();
            let ap = row.applied;
            plot_rows.push([
                t,
                row.airspeed_m_s,
                row.alpha_rad.to_degrees(),
                row.beta_rad.to_degrees(),
                s.omega_rad_s.y.to_degrees(),
                s.omega_rad_s.z.to_degrees(),
                theta.to_degrees(),
                phi.to_degrees(),
                ap.elevator_rad.to_degrees(),
                ap.rudder_rad.to_degrees(),
                ap.thrust_n,
            ]);
        }
        k += 1;
        last = *s;
        if progress {
            let pct = (100.0 * t / duration_s) as i32;
            if pct != last_pct {
                last_pct = pct;
                let _ = write!(
                    std::io::stderr(),
                    "\r[{:<50}] {pct:3}%",
                    "#".repeat((pct / 2) as usize)
                );
            }
        }
        true
    })
    .map_err(|e| e.to_string())?;
    if progress {
        crate::warn!("");
    }
    if let Some(e) = io_err {
        return Err(format!("writing time_history.csv: {e}"));
    }
    Ok(Recording {
        stats,
        rows: k,
        saturation: sat,
        last,
        plot_rows,
    })
}

fn response_figure(sc: &Scenario, m: &Model, rows: &[[f64; 11]]) -> Figure {
    let t: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    let col = |k: usize| rows.iter().map(|r| r[k]).collect::<Vec<f64>>();
    // A trace that is zero throughout (e.g. the yaw rate of a longitudinal run, which is
    // rounding noise of order 1e-15) says nothing and would only crowd the legend: it is left
    // out, and a panel with no trace is dropped. "Zero" is below 1e-9 in the plotted unit (deg,
    // deg/s, m/s, N), far below anything a plot resolves.
    let series = |label: &str, k: usize| {
        let y = col(k);
        y.iter().any(|v| v.abs() >= 1e-9).then(|| Series {
            label: label.into(),
            x: t.clone(),
            y,
            markers: false,
        })
    };
    let panel = |ylabel: &str, s: Vec<Option<Series>>| {
        let series: Vec<Series> = s.into_iter().flatten().collect();
        (!series.is_empty()).then(|| Panel {
            ylabel: ylabel.into(),
            series,
            log_x: false,
        })
    };
    let from = match sc.trim_speed() {
        Some(v) => format!(", from trim at {v} m/s"),
        None => String::new(),
    };
    Figure {
        title: format!("{} — {}{from}", sc.spec.name, m.spec().name),
        xlabel: "time (s)".into(),
        panels: [
            panel(
                "rate (deg/s)",
                vec![series("pitch rate q", 4), series("yaw rate r", 5)],
            ),
            panel(
                "attitude (deg)",
                vec![series("pitch theta", 6), series("roll phi", 7)],
            ),
            panel(
                "air angles (deg)",
                vec![series("alpha", 2), series("beta", 3)],
            ),
            panel("airspeed (m/s)", vec![series("airspeed", 1)]),
            panel(
                "controls as applied (deg)",
                vec![series("elevator", 8), series("rudder", 9)],
            ),
            panel("thrust as applied (N)", vec![series("thrust", 10)]),
        ]
        .into_iter()
        .flatten()
        .collect(),
    }
}
