//! Trim: find the attitude, incidence and controls for which the state derivative vanishes at a
//! given airspeed, climb angle and turn rate (Sec. VI.B).
//!
//! Unknowns are a chosen set of [`TrimVar`]s; equations are the six body accelerations plus the
//! flight-path condition. They are solved by Levenberg-Marquardt on scaled variables with a
//! central-difference Jacobian. Where the controls cannot hold the ship (e.g. heavy at low speed),
//! the paper applies "some control force and moment": here that is an explicitly named
//! [`TrimVar::Aid`], reported with the result.

use crate::eom::{Inputs, State};
use crate::model::Model;
use crate::terms::Wrench;
use nalgebra::{DMatrix, DVector, UnitQuaternion, Vector3};

/// Axes of an external trim aid (body axes, about the CV).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AidAxis {
    ForceX,
    ForceY,
    ForceZ,
    MomentX,
    MomentY,
    MomentZ,
}

impl AidAxis {
    pub const ALL: [AidAxis; 6] = [
        AidAxis::ForceX,
        AidAxis::ForceY,
        AidAxis::ForceZ,
        AidAxis::MomentX,
        AidAxis::MomentY,
        AidAxis::MomentZ,
    ];
    pub fn name(&self) -> &'static str {
        [
            "force_x", "force_y", "force_z", "moment_x", "moment_y", "moment_z",
        ][self.index()]
    }
    pub fn unit(&self) -> &'static str {
        if self.index() < 3 {
            "N"
        } else {
            "N m"
        }
    }
    pub fn index(&self) -> usize {
        AidAxis::ALL.iter().position(|a| a == self).unwrap()
    }
    pub fn parse(s: &str) -> Option<AidAxis> {
        AidAxis::ALL.iter().copied().find(|a| a.name() == s)
    }
}

/// A trim unknown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrimVar {
    Alpha,
    Beta,
    Theta,
    Phi,
    Thrust,
    Vectoring,
    Elevator,
    Rudder,
    Aileron,
    TurnRate,
    Aid(AidAxis),
}

/// What to trim for. `inputs` holds the values of the controls that are not free (and the starting
/// guess of those that are).
#[derive(Debug, Clone, PartialEq)]
pub struct TrimRequest {
    /// Airspeed (m/s).
    pub speed_m_s: f64,
    /// Climb angle of the air-relative velocity (rad).
    pub climb_rad: f64,
    /// Turn rate about the vertical (rad/s), unless TurnRate is free (then a starting guess).
    pub turn_rate_rad_s: f64,
    pub inputs: Inputs,
    pub free: Vec<TrimVar>,
}

/// Below this airspeed (m/s) a trim is a hover trim: incidence and control surfaces have no
/// authority, so thrust magnitude and vectoring balance the static heaviness instead.
pub const HOVER_SPEED_M_S: f64 = 0.5;

/// The unknowns of a trim in forward flight.
fn forward_flight_unknowns() -> Vec<TrimVar> {
    vec![
        TrimVar::Alpha,
        TrimVar::Beta,
        TrimVar::Theta,
        TrimVar::Phi,
        TrimVar::Thrust,
        TrimVar::Elevator,
        TrimVar::Rudder,
    ]
}

impl TrimRequest {
    /// Steady straight level flight at a speed. In forward flight the unknowns are incidence,
    /// sideslip, pitch, roll, thrust, elevator and rudder; at hover they are pitch, roll, thrust and
    /// vectoring, starting from the thrust that carries the static heaviness straight up (or down).
    pub fn level(m: &Model, speed_m_s: f64) -> TrimRequest {
        let mut req = TrimRequest {
            speed_m_s,
            climb_rad: 0.0,
            turn_rate_rad_s: 0.0,
            inputs: Inputs::default(),
            free: forward_flight_unknowns(),
        };
        if speed_m_s < HOVER_SPEED_M_S {
            let heaviness_n = (m.mass_kg - m.displaced_air_kg()) * m.g;
            req.free = vec![
                TrimVar::Alpha,
                TrimVar::Beta,
                TrimVar::Theta,
                TrimVar::Phi,
                TrimVar::Thrust,
                TrimVar::Vectoring,
            ];
            req.inputs.thrust_n = heaviness_n.abs();
            req.inputs.vectoring_rad = std::f64::consts::FRAC_PI_2.copysign(heaviness_n);
        }
        req
    }
}

/// The names of the trim equations, in residual order.
pub const EQUATIONS: [&str; 7] = [
    "axial force (udot)",
    "side force (vdot)",
    "normal force (wdot)",
    "rolling moment (pdot)",
    "pitching moment (qdot)",
    "yawing moment (rdot)",
    "flight path (climb angle)",
];

#[derive(Debug, Clone, PartialEq)]
pub struct TrimResult {
    pub state: State,
    pub inputs: Inputs,
    pub alpha_rad: f64,
    pub beta_rad: f64,
    pub theta_rad: f64,
    pub phi_rad: f64,
    pub turn_rate_rad_s: f64,
    /// Scaled residuals of [`EQUATIONS`]: linear accelerations over g, angular accelerations times
    /// hull length over g, flight-path error in m/s over max(1, V).
    pub residual: [f64; 7],
    pub iterations: usize,
}

impl TrimResult {
    pub fn max_residual(&self) -> f64 {
        self.residual.iter().fold(0.0, |a, r| a.max(r.abs()))
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct TrimError {
    /// The equation that closes worst, and by how much (scaled).
    pub equation: &'static str,
    pub residual: f64,
    pub best: Box<TrimResult>,
}

impl std::fmt::Display for TrimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "no trim found: the {} equation does not close (scaled residual {:.3e}); controls at the best point: \
             thrust {:.1} N, elevator {:.2} deg, rudder {:.2} deg. If the controls are at their limits, \
             allow an explicit trim aid (e.g. --trim-aid force_z,moment_y)",
            self.equation,
            self.residual,
            self.best.inputs.thrust_n,
            self.best.inputs.elevator_rad.to_degrees(),
            self.best.inputs.rudder_rad.to_degrees()
        )
    }
}

impl std::error::Error for TrimError {}

/// Tolerance on the largest scaled residual.
pub const TRIM_TOLERANCE: f64 = 1e-10;

struct Problem<'a> {
    m: &'a Model,
    req: &'a TrimRequest,
    scales: Vec<f64>,
    lin_scale: f64,
    ang_scale: f64,
}

impl Problem<'_> {
    fn scale_of(&self, v: TrimVar) -> f64 {
        let max_thrust: f64 = self
            .m
            .thrusters
            .iter()
            .map(|t| t.max_thrust_n)
            .sum::<f64>()
            .max(1.0);
        let mg = self.m.mass_kg * self.m.g.max(1.0);
        match v {
            TrimVar::Thrust => max_thrust,
            TrimVar::TurnRate => 0.1,
            TrimVar::Aid(a) if a.index() < 3 => mg,
            TrimVar::Aid(_) => mg * self.m.hull.length_m,
            _ => 1.0,
        }
    }

    /// State and inputs for scaled unknowns z.
    fn build(&self, z: &[f64]) -> (State, Inputs, [f64; 5]) {
        let r = self.req;
        let (mut alpha, mut beta, mut theta, mut phi, mut turn) =
            (0.0, 0.0, r.climb_rad, 0.0, r.turn_rate_rad_s);
        let mut u = r.inputs;
        let mut ext = u.external.to_vector();
        for (k, v) in r.free.iter().enumerate() {
            let x = z[k] * self.scales[k];
            match v {
                TrimVar::Alpha => alpha = x,
                TrimVar::Beta => beta = x,
                TrimVar::Theta => theta = x,
                TrimVar::Phi => phi = x,
                TrimVar::Thrust => u.thrust_n = x,
                TrimVar::Vectoring => u.vectoring_rad = x,
                TrimVar::Elevator => u.elevator_rad = x,
                TrimVar::Rudder => u.rudder_rad = x,
                TrimVar::Aileron => u.aileron_rad = x,
                TrimVar::TurnRate => turn = x,
                TrimVar::Aid(a) => ext[a.index()] = x,
            }
        }
        u.external = Wrench::from_vector(&ext);
        let att = UnitQuaternion::from_euler_angles(phi, theta, 0.0);
        let v_air = r.speed_m_s
            * Vector3::new(
                alpha.cos() * beta.cos(),
                beta.sin(),
                alpha.sin() * beta.cos(),
            );
        let s = State {
            velocity_m_s: v_air + att.inverse_transform_vector(&self.m.wind_ned),
            omega_rad_s: att.inverse_transform_vector(&Vector3::new(0.0, 0.0, turn)),
            attitude: att,
            position_ned_m: Vector3::zeros(),
        };
        (s, u, [alpha, beta, theta, phi, turn])
    }

    fn residual(&self, z: &[f64]) -> [f64; 7] {
        let (s, u, _) = self.build(z);
        let a = self.m.accelerations(&s, &u);
        let v_air = s.velocity_m_s - self.m.wind_body(&s);
        let climb = -s.attitude.transform_vector(&v_air).z;
        let v = self.req.speed_m_s;
        [
            a[0] / self.lin_scale,
            a[1] / self.lin_scale,
            a[2] / self.lin_scale,
            a[3] / self.ang_scale,
            a[4] / self.ang_scale,
            a[5] / self.ang_scale,
            (climb - v * self.req.climb_rad.sin()) / v.max(1.0),
        ]
    }
}

/// Solve a trim request from the default start: the fixed inputs as given, every other unknown
/// zero except pitch, which starts at the climb angle.
pub fn trim(m: &Model, req: &TrimRequest) -> Result<TrimResult, TrimError> {
    trim_from(m, req, None)
}

/// As [`trim`], starting from a previous result (continuation).
pub fn trim_from(
    m: &Model,
    req: &TrimRequest,
    start: Option<&TrimResult>,
) -> Result<TrimResult, TrimError> {
    let g = m.g.max(1e-3);
    let mut p = Problem {
        m,
        req,
        scales: Vec::new(),
        lin_scale: g,
        ang_scale: g / m.hull.length_m,
    };
    p.scales = req.free.iter().map(|v| p.scale_of(*v)).collect();
    let n = req.free.len();
    let mut z: Vec<f64> = req
        .free
        .iter()
        .zip(&p.scales)
        .map(|(v, s)| {
            let x = match (v, start) {
                (TrimVar::Alpha, Some(r)) => r.alpha_rad,
                (TrimVar::Beta, Some(r)) => r.beta_rad,
                (TrimVar::Theta, Some(r)) => r.theta_rad,
                (TrimVar::Theta, None) => req.climb_rad,
                (TrimVar::Phi, Some(r)) => r.phi_rad,
                (TrimVar::Thrust, Some(r)) => r.inputs.thrust_n,
                (TrimVar::Vectoring, Some(r)) => r.inputs.vectoring_rad,
                (TrimVar::Elevator, Some(r)) => r.inputs.elevator_rad,
                (TrimVar::Rudder, Some(r)) => r.inputs.rudder_rad,
                (TrimVar::Aileron, Some(r)) => r.inputs.aileron_rad,
                (TrimVar::TurnRate, Some(r)) => r.turn_rate_rad_s,
                (TrimVar::TurnRate, None) => req.turn_rate_rad_s,
                (TrimVar::Aid(a), Some(r)) => r.inputs.external.to_vector()[a.index()],
                (TrimVar::Thrust, None) => req.inputs.thrust_n,
                (TrimVar::Elevator, None) => req.inputs.elevator_rad,
                (TrimVar::Rudder, None) => req.inputs.rudder_rad,
                (TrimVar::Vectoring, None) => req.inputs.vectoring_rad,
                _ => 0.0,
            };
            x / s
        })
        .collect();
    let norm2 = |r: &[f64; 7]| r.iter().map(|v| v * v).sum::<f64>();
    let mut r = p.residual(&z);
    let mut lambda = 1e-3;
    let mut iterations = 0;
    let h = 1e-7;
    while iterations < 200 {
        if r.iter().all(|v| v.abs() < TRIM_TOLERANCE) {
            break;
        }
        iterations += 1;
        let mut jac = DMatrix::<f64>::zeros(7, n);
        for k in 0..n {
            let mut zp = z.clone();
            let mut zm = z.clone();
            zp[k] += h;
            zm[k] -= h;
            let (rp, rm) = (p.residual(&zp), p.residual(&zm));
            for i in 0..7 {
                jac[(i, k)] = (rp[i] - rm[i]) / (2.0 * h);
            }
        }
        let rv = DVector::from_row_slice(&r);
        let jtj = jac.transpose() * &jac;
        let jtr = jac.transpose() * rv;
        let mut improved = false;
        for _ in 0..30 {
            let mut a = jtj.clone();
            for k in 0..n {
                a[(k, k)] += lambda * (jtj[(k, k)] + 1e-12);
            }
            let Some(step) = a.lu().solve(&(-&jtr)) else {
                lambda *= 10.0;
                continue;
            };
            let zn: Vec<f64> = z.iter().zip(step.iter()).map(|(a, b)| a + b).collect();
            let rn = p.residual(&zn);
            if rn.iter().all(|v| v.is_finite()) && norm2(&rn) < norm2(&r) {
                z = zn;
                r = rn;
                lambda = (lambda / 10.0).max(1e-12);
                improved = true;
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    let (state, mut inputs, [alpha, beta, theta, phi, turn]) = p.build(&z);
    // Negative thrust acts as zero in the model (thrusters clamp at 0): report what acts.
    inputs.thrust_n = inputs.thrust_n.max(0.0);
    let result = TrimResult {
        state,
        inputs,
        alpha_rad: alpha,
        beta_rad: beta,
        theta_rad: theta,
        phi_rad: phi,
        turn_rate_rad_s: turn,
        residual: r,
        iterations,
    };
    let (worst, value) = r.iter().enumerate().fold((0, 0.0_f64), |acc, (i, v)| {
        if v.abs() > acc.1 {
            (i, v.abs())
        } else {
            acc
        }
    });
    if value > 1e-8 {
        return Err(TrimError {
            equation: EQUATIONS[worst],
            residual: value,
            best: Box::new(result),
        });
    }
    Ok(result)
}

/// Steady turn at a fixed rudder angle: the turn rate is an unknown, speed held by thrust
/// (the steady state of the paper's Fig. 16).
pub fn steady_turn_request(speed_m_s: f64, rudder_rad: f64) -> TrimRequest {
    let mut free = forward_flight_unknowns();
    // The rudder is given; the turn rate is what it produces.
    free.retain(|v| *v != TrimVar::Rudder);
    free.push(TrimVar::TurnRate);
    TrimRequest {
        speed_m_s,
        climb_rad: 0.0,
        turn_rate_rad_s: 0.0,
        inputs: Inputs {
            rudder_rad,
            ..Inputs::default()
        },
        free,
    }
}

/// Steady turns for each rudder angle (rad), solved by continuation outwards from the angle
/// nearest zero so each solve starts next to its neighbour's solution. Results in input order.
pub fn steady_turn_sweep(
    m: &Model,
    speed_m_s: f64,
    rudders_rad: &[f64],
) -> Vec<Result<TrimResult, TrimError>> {
    let mut out: Vec<Option<Result<TrimResult, TrimError>>> = vec![None; rudders_rad.len()];
    let mut order: Vec<usize> = (0..rudders_rad.len()).collect();
    order.sort_by(|&a, &b| rudders_rad[a].abs().total_cmp(&rudders_rad[b].abs()));
    let mut last_pos: Option<TrimResult> = None;
    let mut last_neg: Option<TrimResult> = None;
    for i in order {
        let d = rudders_rad[i];
        let prev = if d >= 0.0 {
            last_pos.as_ref().or(last_neg.as_ref())
        } else {
            last_neg.as_ref().or(last_pos.as_ref())
        };
        let r = trim_from(m, &steady_turn_request(speed_m_s, d), prev);
        if let Ok(ok) = &r {
            if d >= 0.0 {
                last_pos = Some(ok.clone());
            }
            if d <= 0.0 {
                last_neg = Some(ok.clone());
            }
        }
        out[i] = Some(r);
    }
    out.into_iter()
        .map(|r| r.expect("every angle solved"))
        .collect()
}

/// Level trim that, where the elevator has no authority (e.g. near the speed where the
/// CG-below-CV pendulum reverses the elevator's steady effect), first frees the thrust vectoring
/// and then, as the paper does, adds an explicit pitch and heave trim aid. Returns the result and
/// the unknowns that had to be added (empty when the plain level trim closed).
pub fn level_with_fallback(
    m: &Model,
    speed_m_s: f64,
    start: Option<&TrimResult>,
) -> Result<(TrimResult, Vec<TrimVar>), TrimError> {
    let base = TrimRequest::level(m, speed_m_s);
    let extras: [&[TrimVar]; 3] = [
        &[],
        &[TrimVar::Vectoring],
        &[
            TrimVar::Vectoring,
            TrimVar::Aid(AidAxis::ForceZ),
            TrimVar::Aid(AidAxis::MomentY),
        ],
    ];
    let mut last = None;
    for extra in extras {
        if base.free.contains(&TrimVar::Vectoring)
            && extra.contains(&TrimVar::Vectoring)
            && extra.len() == 1
        {
            continue;
        }
        let mut req = base.clone();
        for v in extra {
            if !req.free.contains(v) {
                req.free.push(*v);
            }
        }
        for st in [start, None] {
            match trim_from(m, &req, st) {
                Ok(r) => return Ok((r, extra.to_vec())),
                Err(e) => last = Some(e),
            }
        }
    }
    Err(last.expect("tried"))
}
