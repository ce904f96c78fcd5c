//! `simulate`, `trim`, `turn`: flying the model.

use crate::files::{ensure_dir, AtomicFile};
use crate::input::{self, InputError};
use crate::output::{emit, files_json, wrote};
use crate::plot::{write_figure, Figure, Panel, Series};
use crate::scenario::{self, Scenario};
use airship_core::sim;
use airship_core::trim::{self, TrimRequest, TrimResult, TrimVar, EQUATIONS};
use airship_core::{Inputs, Model, State, VehicleSpec};
use serde_json::{json, Value};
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
        eprintln!("note: {context}: the trim applies an explicit trim aid: {a}");
    }
    if let Some(w) = r.implausibility(m) {
        eprintln!("warning: {context}: implausible trim: {w}");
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

pub fn trim_cmd(
    m: &Model,
    speed: f64,
    climb_deg: f64,
    turn_rate_deg_s: f64,
    aids: &[TrimVar],
    as_json: bool,
) -> Result<(), InputError> {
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
    report_trim(m, &format!("trim at {speed} m/s"), &r);
    let mut v = trim_json_checked(m, &r);
    v["speed_m_s"] = json!(speed);
    v["climb_deg"] = json!(climb_deg);
    v["requested_turn_rate_deg_s"] = json!(turn_rate_deg_s);
    emit(as_json, &v, || {
        let mut s = format!(
            "Trim at {speed} m/s, climb {climb_deg} deg, turn rate {turn_rate_deg_s} deg/s ({} iterations, largest scaled residual {:.2e})\n",
            r.iterations,
            r.max_residual()
        );
        s += &format!(
            "  alpha {:.4} deg  beta {:.4} deg  theta {:.4} deg  phi {:.4} deg\n",
            r.alpha_rad.to_degrees(),
            r.beta_rad.to_degrees(),
            r.theta_rad.to_degrees(),
            r.phi_rad.to_degrees()
        );
        s += &format!(
            "  u {:.4} m/s  w {:.4} m/s\n  thrust {:.2} N  vectoring {:.3} deg  elevator {:.4} deg  rudder {:.4} deg\n",
            r.state.velocity_m_s.x, r.state.velocity_m_s.z, r.inputs.thrust_n, r.inputs.vectoring_rad.to_degrees(),
            r.inputs.elevator_rad.to_degrees(), r.inputs.rudder_rad.to_degrees()
        );
        for (k, val) in v["trim_aids"].as_object().unwrap() {
            s += &format!("  trim aid {k} = {}\n", val);
        }
        for (n, val) in EQUATIONS.iter().zip(r.residual) {
            s += &format!("  residual {n:28} {val:+.3e}\n");
        }
        s
    });
    Ok(())
}

pub struct TurnPoint {
    pub rudder_deg: f64,
    pub result: Option<TrimResult>,
}

pub fn turn_sweep(m: &Model, speed: f64, rudders_deg: &[f64]) -> Vec<TurnPoint> {
    let rad: Vec<f64> = rudders_deg.iter().map(|d| d.to_radians()).collect();
    trim::steady_turn_sweep(m, speed, &rad)
        .into_iter()
        .zip(rudders_deg)
        .map(|(r, &d)| {
            match &r {
                Err(e) => eprintln!("warning: rudder {d} deg: {}", trim_error(e)),
                Ok(t) => report_trim(m, &format!("rudder {d} deg"), t),
            }
            TurnPoint {
                rudder_deg: d,
                result: r.ok(),
            }
        })
        .collect()
}

fn opt(v: Option<f64>) -> Value {
    v.map(Value::from).unwrap_or(Value::Null)
}

pub fn turn_json(speed: f64, pts: &[TurnPoint]) -> Value {
    let col = |f: &dyn Fn(&TrimResult) -> f64| {
        pts.iter()
            .map(|p| opt(p.result.as_ref().map(f)))
            .collect::<Vec<_>>()
    };
    json!({
        "speed_m_s": speed,
        "rudder_deg": pts.iter().map(|p| p.rudder_deg).collect::<Vec<_>>(),
        "yaw_rate_deg_s": col(&|r| r.turn_rate_rad_s.to_degrees()),
        "turn_radius_m": col(&|r| if r.turn_rate_rad_s.abs() > 1e-9 { speed / r.turn_rate_rad_s.abs() } else { f64::MAX }),
        "roll_deg": col(&|r| r.phi_rad.to_degrees()),
        "sideslip_deg": col(&|r| r.beta_rad.to_degrees()),
        "thrust_n": col(&|r| r.inputs.thrust_n),
        "elevator_deg": col(&|r| r.inputs.elevator_rad.to_degrees()),
        "trim_aids": pts.iter().map(|p| p.result.as_ref().map(|r| trim_json(r)["trim_aids"].clone()).unwrap_or(Value::Null)).collect::<Vec<_>>(),
    })
}

fn turn_outputs(
    dir: &Path,
    speed: f64,
    pts: &[TurnPoint],
) -> Result<Vec<std::path::PathBuf>, InputError> {
    ensure_dir(dir)?;
    let mut f = AtomicFile::create(&dir.join("turn_sweep.csv"))?;
    let io = |e: std::io::Error| InputError(format!("writing turn_sweep.csv: {e}"));
    writeln!(
        f,
        "rudder_deg,yaw_rate_deg_s,turn_radius_m,roll_deg,sideslip_deg,thrust_n,elevator_deg"
    )
    .map_err(io)?;
    for p in pts {
        match &p.result {
            Some(r) => {
                let radius = if r.turn_rate_rad_s.abs() > 1e-9 {
                    speed / r.turn_rate_rad_s.abs()
                } else {
                    f64::INFINITY
                };
                writeln!(
                    f,
                    "{},{},{},{},{},{},{}",
                    p.rudder_deg,
                    r.turn_rate_rad_s.to_degrees(),
                    radius,
                    r.phi_rad.to_degrees(),
                    r.beta_rad.to_degrees(),
                    r.inputs.thrust_n,
                    r.inputs.elevator_rad.to_degrees()
                )
                .map_err(io)?;
            }
            None => writeln!(f, "{},,,,,,", p.rudder_deg).map_err(io)?,
        }
    }
    let mut files = vec![f.finish()?];
    let ok: Vec<&TurnPoint> = pts.iter().filter(|p| p.result.is_some()).collect();
    let x: Vec<f64> = ok.iter().map(|p| p.rudder_deg).collect();
    let fig = Figure {
        title: format!(
            "Steady-turn yaw rate at {:.2} m/s (form of Li & Nahon Fig. 16)",
            speed
        ),
        xlabel: "rudder (deg, trailing edge left positive)".into(),
        panels: vec![
            Panel {
                ylabel: "yaw rate (deg/s)".into(),
                series: vec![Series {
                    label: "yaw rate".into(),
                    x: x.clone(),
                    y: ok
                        .iter()
                        .map(|p| p.result.as_ref().unwrap().turn_rate_rad_s.to_degrees())
                        .collect(),
                    markers: false,
                }],
                log_x: false,
            },
            Panel {
                ylabel: "angle (deg)".into(),
                series: vec![
                    Series {
                        label: "roll".into(),
                        x: x.clone(),
                        y: ok
                            .iter()
                            .map(|p| p.result.as_ref().unwrap().phi_rad.to_degrees())
                            .collect(),
                        markers: false,
                    },
                    Series {
                        label: "sideslip".into(),
                        x: x.clone(),
                        y: ok
                            .iter()
                            .map(|p| p.result.as_ref().unwrap().beta_rad.to_degrees())
                            .collect(),
                        markers: false,
                    },
                ],
                log_x: false,
            },
        ],
    };
    files.extend(write_figure(dir, "turn_sweep", &fig)?);
    Ok(files)
}

pub fn turn_cmd(
    m: &Model,
    speed: f64,
    rudders_deg: &[f64],
    out: &Path,
    as_json: bool,
) -> Result<(), InputError> {
    if speed < trim::HOVER_SPEED_M_S {
        return Err(InputError(format!(
            "--speed: a steady turn needs airspeed (at least {} m/s)",
            trim::HOVER_SPEED_M_S
        )));
    }
    if trim::control_limit(m, TrimVar::Rudder) == 0.0 {
        eprintln!(
            "note: no flap of {} responds to the rudder: every steady turn is straight flight",
            m.spec.name
        );
    }
    let pts = turn_sweep(m, speed, rudders_deg);
    if pts.iter().all(|p| p.result.is_none()) {
        return Err(InputError(format!(
            "no steady turn could be trimmed at {speed} m/s for any rudder angle (each is reported above)"
        )));
    }
    let files = turn_outputs(out, speed, &pts)?;
    let mut v = turn_json(speed, &pts);
    v["files"] = files_json(&files);
    emit(as_json, &v, || {
        let mut s = format!(
            "Steady turns at {speed} m/s\n{:>10} {:>14} {:>14} {:>10} {:>10} {:>10}\n",
            "rudder", "yaw rate", "radius", "roll", "sideslip", "thrust"
        );
        s += &format!(
            "{:>10} {:>14} {:>14} {:>10} {:>10} {:>10}\n",
            "deg", "deg/s", "m", "deg", "deg", "N"
        );
        for p in &pts {
            match &p.result {
                Some(r) => {
                    let radius = if r.turn_rate_rad_s.abs() > 1e-9 {
                        speed / r.turn_rate_rad_s.abs()
                    } else {
                        f64::INFINITY
                    };
                    s += &format!(
                        "{:10.2} {:14.4} {:14.1} {:10.3} {:10.3} {:10.1}\n",
                        p.rudder_deg,
                        r.turn_rate_rad_s.to_degrees(),
                        radius,
                        r.phi_rad.to_degrees(),
                        r.beta_rad.to_degrees(),
                        r.inputs.thrust_n
                    );
                }
                None => s += &format!("{:10.2} {:>14}\n", p.rudder_deg, "no trim"),
            }
        }
        s += &wrote(&files);
        s
    });
    Ok(())
}

/// The scenario's vehicle as a model, with the scenario's wind override applied.
pub fn load_model(sc: &Scenario) -> Result<Model, InputError> {
    let mut spec: VehicleSpec = input::parse_toml(&sc.vehicle_source)?;
    if let Some(w) = sc.spec.wind_ned_m_s {
        spec.environment.wind_ned_m_s = w;
    }
    Model::new(&spec).map_err(|e| input::spec_error(&sc.vehicle_source, &e))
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
    h
}

/// One CSV row; also returns (airspeed, alpha, beta) for plotting.
pub fn csv_row(m: &Model, t: f64, s: &State, u: &Inputs, line: &mut String) -> (f64, f64, f64) {
    line.clear();
    let air = s.velocity_m_s - m.wind_body(s);
    let v = air.norm();
    let alpha = air.z.atan2(air.x);
    let beta = if v > 0.0 {
        (air.y / v).clamp(-1.0, 1.0).asin()
    } else {
        0.0
    };
    let (phi, theta, psi) = s.euler();
    let w = s.omega_rad_s;
    let vals = [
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
        u.elevator_rad.to_degrees(),
        u.rudder_rad.to_degrees(),
        u.aileron_rad.to_degrees(),
        u.thrust_n,
        u.vectoring_rad.to_degrees(),
    ];
    // ryu: shortest round-trip formatting, deterministic and several times faster than Display.
    let mut buf = ryu::Buffer::new();
    for (i, x) in vals.iter().enumerate() {
        if i > 0 {
            line.push(',');
        }
        line.push_str(buf.format(*x));
    }
    for (_, wr) in m.terms(s, u).named() {
        for x in wr.force.iter().chain(wr.moment.iter()) {
            line.push(',');
            line.push_str(buf.format(*x));
        }
    }
    (v, alpha, beta)
}

/// Command-line overrides of a scenario's integration settings.
#[derive(Debug, Clone, Default)]
pub struct SimOptions {
    pub duration_s: Option<f64>,
    pub step_s: Option<f64>,
    pub integrator: Option<scenario::IntegratorKind>,
    pub tolerance: Option<f64>,
    /// Fly without writing any file; print the run's statistics and final state.
    pub no_output: bool,
    pub json: bool,
}

fn apply_options(sc: &mut Scenario, o: &SimOptions) -> Result<(), InputError> {
    let bad = |flag: &str| {
        InputError(format!(
            "--{flag}: must be a finite number greater than zero"
        ))
    };
    let step = match o.step_s {
        Some(h) if !(h.is_finite() && h > 0.0) => return Err(bad("step")),
        Some(h) => h,
        None => match sc.integrator {
            sim::Integrator::Rk4 { step_s } => step_s,
            sim::Integrator::Adaptive { max_step_s, .. } => max_step_s,
        },
    };
    let tol = match (o.tolerance, sc.integrator) {
        (Some(t), _) if !(t.is_finite() && t > 0.0 && t < 1.0) => {
            return Err(InputError("--tolerance: must lie in (0, 1)".into()))
        }
        (Some(t), _) => t,
        (None, sim::Integrator::Adaptive { rtol, .. }) => rtol,
        (None, _) => 1e-8,
    };
    let kind = o.integrator.unwrap_or(match sc.integrator {
        sim::Integrator::Rk4 { .. } => scenario::IntegratorKind::Rk4,
        sim::Integrator::Adaptive { .. } => scenario::IntegratorKind::Adaptive,
    });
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
        } => {
            let tr = trim_level(m, *speed_m_s, *climb_rad, &sc.aids)?;
            report_trim(m, &format!("scenario {}", sc.spec.name), &tr);
            Ok((tr.state, tr.inputs))
        }
        scenario::Start::Initial { state, inputs } => Ok((*state, *inputs)),
    }
}

pub fn simulate_cmd(arg: Option<&str>, out: &Path, opts: &SimOptions) -> Result<(), InputError> {
    let mut sc = scenario::load(arg, opts.duration_s)?;
    apply_options(&mut sc, opts)?;
    let m = load_model(&sc)?;
    if let Some(rudders) = &sc.rudders_deg {
        let speed = sc.trim_speed().expect("a turn sweep starts from [trim]");
        let pts = turn_sweep(&m, speed, rudders);
        let files = turn_outputs(out, speed, &pts)?;
        println!(
            "scenario {} ({}): {}: steady-turn sweep of {} rudder angles",
            sc.spec.name,
            m.spec.name,
            sc.spec.description,
            pts.len()
        );
        print!("{}", wrote(&files));
        return Ok(());
    }
    let (start, base) = initial_condition(&m, &sc)?;
    sc.plan.base = base;
    if opts.no_output {
        let t0 = std::time::Instant::now();
        let (last, stats) = sim::fly(&m, &start, &sc.plan, sc.integrator, sc.duration_s)
            .map_err(|e| InputError(format!("scenario {}: {e}", sc.spec.name)))?;
        let wall = t0.elapsed().as_secs_f64();
        let v = json!({
            "scenario": sc.spec.name, "vehicle": m.spec.name, "duration_s": sc.duration_s,
            "steps": stats.steps, "rejected_steps": stats.rejected, "derivative_evaluations": stats.derivative_evaluations,
            "stepping_wall_s": wall, "sim_seconds_per_wall_second": sc.duration_s / wall,
            "final_state": state_json(&last),
        });
        emit(opts.json, &v, || {
            format!(
                "scenario {} ({}): {} s simulated in {:.4} s of stepping ({:.0}x real time), {} steps, {} derivative evaluations\n",
                sc.spec.name, m.spec.name, sc.duration_s, wall, sc.duration_s / wall, stats.steps, stats.derivative_evaluations
            )
        });
        return Ok(());
    }
    ensure_dir(out)?;
    let csv_path = out.join("time_history.csv");
    let mut csv = AtomicFile::create(&csv_path)?;
    let progress =
        std::io::stderr().is_terminal() && sc.duration_s / sc.output_interval_s.min(0.01) > 2e5;
    let (stats, rows) = record_csv(
        &m,
        &start,
        &sc.plan,
        sc.integrator,
        sc.duration_s,
        sc.output_interval_s,
        &mut csv,
        progress,
    )
    .map_err(|e| {
        InputError(format!(
            "scenario {}: {e} ({})",
            sc.spec.name,
            csv_path.display()
        ))
    })?;
    let dur = sc.duration_s;
    let mut files = vec![csv.finish()?];
    files.extend(write_figure(
        out,
        "response",
        &response_figure(&sc, &m, &rows),
    )?);
    let from = match sc.trim_speed() {
        Some(v) => format!("trim at {v} m/s"),
        None => format!(
            "start from [initial] at {:.3} m/s",
            start.velocity_m_s.norm()
        ),
    };
    println!(
        "scenario {} ({}): {}\n{} s simulated, {} steps ({} rejected), {from}: thrust {:.1} N, elevator {:.3} deg",
        sc.spec.name, m.spec.name, sc.spec.description, dur, stats.steps, stats.rejected, base.thrust_n, base.elevator_rad.to_degrees()
    );
    print!("{}", wrote(&files));
    Ok(())
}

/// Fly a plan and write the CSV time history (header and one row every `interval_s`) to `w`.
/// Returns the integrator's statistics and the rows the response plot needs.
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
) -> Result<(sim::SimStats, Vec<[f64; 11]>), String> {
    writeln!(w, "{}", csv_header(m)).map_err(|e| e.to_string())?;
    let mut rows: Vec<[f64; 11]> = Vec::with_capacity((duration_s / interval_s) as usize + 2);
    let mut next_out = 0.0;
    let mut line = String::new();
    let mut io_err: Option<std::io::Error> = None;
    let mut last_pct = -1;
    let eps = 1e-9 * interval_s;
    let stats = sim::simulate(m, initial, plan, integrator, duration_s, |t, s, u| {
        if t + eps >= next_out || t >= duration_s - eps {
            let (v, a, b) = csv_row(m, t, s, u, &mut line);
            if let Err(e) = writeln!(w, "{line}") {
                io_err = Some(e);
                return false;
            }
            let (phi, theta, _) = s.euler();
            rows.push([
                t,
                v,
                a.to_degrees(),
                b.to_degrees(),
                s.omega_rad_s.y.to_degrees(),
                s.omega_rad_s.z.to_degrees(),
                theta.to_degrees(),
                phi.to_degrees(),
                u.elevator_rad.to_degrees(),
                u.rudder_rad.to_degrees(),
                u.thrust_n,
            ]);
            next_out += interval_s;
        }
        if progress {
            let pct = (100.0 * t / duration_s) as i32;
            if pct != last_pct {
                last_pct = pct;
                eprint!("\r[{:<50}] {pct:3}%", "#".repeat((pct / 2) as usize));
            }
        }
        true
    })
    .map_err(|e| e.to_string())?;
    if progress {
        eprintln!();
    }
    if let Some(e) = io_err {
        return Err(e.to_string());
    }
    Ok((stats, rows))
}

fn response_figure(sc: &Scenario, m: &Model, rows: &[[f64; 11]]) -> Figure {
    let step = (rows.len() / 3000).max(1);
    let pick: Vec<&[f64; 11]> = rows.iter().step_by(step).collect();
    let t: Vec<f64> = pick.iter().map(|r| r[0]).collect();
    let col = |k: usize| pick.iter().map(|r| r[k]).collect::<Vec<f64>>();
    let series = |label: &str, k: usize| Series {
        label: label.into(),
        x: t.clone(),
        y: col(k),
        markers: false,
    };
    Figure {
        title: format!("{} — {}", sc.spec.name, m.spec.name),
        xlabel: "time (s)".into(),
        panels: vec![
            Panel {
                ylabel: "rate (deg/s)".into(),
                series: vec![series("pitch rate q", 4), series("yaw rate r", 5)],
                log_x: false,
            },
            Panel {
                ylabel: "attitude (deg)".into(),
                series: vec![series("pitch theta", 6), series("roll phi", 7)],
                log_x: false,
            },
            Panel {
                ylabel: "air angles (deg)".into(),
                series: vec![series("alpha", 2), series("beta", 3)],
                log_x: false,
            },
            Panel {
                ylabel: "airspeed (m/s)".into(),
                series: vec![series("airspeed", 1)],
                log_x: false,
            },
            Panel {
                ylabel: "controls (deg)".into(),
                series: vec![series("elevator", 8), series("rudder", 9)],
                log_x: false,
            },
            Panel {
                ylabel: "thrust (N)".into(),
                series: vec![series("thrust", 10)],
                log_x: false,
            },
        ],
    }
}
