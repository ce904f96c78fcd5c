//! Scenario holds: a [`Controller`] that flies an [`InputPlan`] and adds PI speed, altitude and
//! heading holds to its commands.
//!
//! - Speed on thrust: thrust += K_p (V_t - V) + K_i ∫(V_t - V) dt, V the airspeed. With K_i = 0
//!   this is the plan's proportional [`SpeedHold`] (the paper's rudder-step case, Sec. VI.B.2).
//! - Altitude on elevator: a nose-up command
//!   n = K_h (h_t - h) + K_hi ∫(h_t - h) dt - K_θ (θ - θ_ref) - K_q q,
//!   applied as elevator -= n (a positive elevator pitches the nose down, docs/model.md), with
//!   h = -down. The pitch term gives the attitude loop its stiffness and the rate term its
//!   damping; an airship climbs by pitching (Sec. VI.B.1's doublet response).
//! - Heading on rudder: a nose-right command
//!   n = K_ψ wrap(ψ_t - ψ) + K_ψi ∫wrap(ψ_t - ψ) dt - K_r r,
//!   applied as rudder -= n (a positive rudder yaws the nose left), the error wrapped to ±180 deg
//!   so the hold turns the short way.
//!
//! The integral states advance only in [`Controller::step_done`] (once per accepted step, by the
//! error at the step's end times its length), so [`Controller::inputs`] is a pure function of its
//! arguments and the held integrals, as the trait requires. Anti-windup by conditional
//! integration: an integral does not grow while its channel is saturated ([`limits::applied`])
//! in the direction the integral would push it further.
//!
//! Default gains ([`AltitudeHold::DEFAULT`], [`HeadingHold::DEFAULT`]) were chosen on the
//! Skyship-500's linear model at 25 kt with [`closed_loop_eigenvalues`]; docs/scenario-file.md
//! lists them with the closed-loop eigenvalues.

use crate::eom::{Inputs, State};
use crate::limits;
use crate::linear::LinearModel;
use crate::model::Model;
use crate::sim::{Controller, InputPlan, SpeedHold};
use nalgebra::{Complex, DMatrix};
use std::f64::consts::PI;

/// PI hold of the airspeed on thrust.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedPi {
    /// Airspeed to hold (m/s).
    pub target_m_s: f64,
    /// N of thrust per m/s of speed error (≥ 0).
    pub gain_n_per_m_s: f64,
    /// N of thrust per (m/s · s) of integrated speed error, i.e. N/m (≥ 0).
    pub integral_gain_n_per_m: f64,
}

/// PI hold of the altitude (h = -down) on the elevator, with pitch and pitch-rate feedback.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AltitudeHold {
    /// Altitude to hold (m, up from the NED origin: minus down).
    pub target_m: f64,
    /// Nose-up elevator (rad) per m below the target.
    pub gain_rad_per_m: f64,
    /// Nose-up elevator (rad) per (m · s) of integrated altitude error.
    pub integral_gain_rad_per_m_s: f64,
    /// Nose-down elevator (rad) per rad of pitch above `pitch_ref_rad`.
    pub pitch_gain_rad_per_rad: f64,
    /// Nose-down elevator (rad) per rad/s of pitch rate.
    pub pitch_rate_gain_rad_per_rad_s: f64,
    /// The pitch attitude the pitch term holds when the altitude is on target (the trim's).
    pub pitch_ref_rad: f64,
}

impl AltitudeHold {
    /// Default gains (target and reference pitch 0: set them). On the Skyship-500 at 25 kt
    /// these move the altitude's free integrator (and the integral's) to -0.040 +- 0.047j 1/s and damp
    /// the pitch-incidence pair from zeta 0.43 to 0.74 (-0.36 +- 0.33j); every closed-loop root has
    /// Re <= -0.018 1/s (the surge root, which the speed hold is for). See docs/scenario-file.md.
    pub const DEFAULT: AltitudeHold = AltitudeHold {
        target_m: 0.0,
        gain_rad_per_m: 0.05,
        integral_gain_rad_per_m_s: 0.002,
        pitch_gain_rad_per_rad: 3.0,
        pitch_rate_gain_rad_per_rad_s: 8.0,
        pitch_ref_rad: 0.0,
    };
}

/// PI hold of the heading on the rudder, with yaw-rate damping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingHold {
    /// Heading ψ (rad, from north, positive nose right).
    pub target_rad: f64,
    /// Nose-right rudder (rad) per rad of heading error.
    pub gain_rad_per_rad: f64,
    /// Nose-right rudder (rad) per (rad · s) of integrated heading error.
    pub integral_gain_rad_per_rad_s: f64,
    /// Nose-left rudder (rad) per rad/s of yaw rate.
    pub yaw_rate_gain_rad_per_rad_s: f64,
}

impl HeadingHold {
    /// Default gains (target 0: set it). On the Skyship-500 at 25 kt the heading's free integrator
    /// becomes -0.038 1/s with a pair at -0.24 +- 0.15j; on the directionally unstable test ship
    /// (tests/vehicles/skyship500_small_fins.toml, open loop +0.147 1/s) every root is stable, the
    /// slowest at -0.035 1/s. See docs/scenario-file.md.
    pub const DEFAULT: HeadingHold = HeadingHold {
        target_rad: 0.0,
        gain_rad_per_rad: 6.0,
        integral_gain_rad_per_rad_s: 0.2,
        yaw_rate_gain_rad_per_rad_s: 20.0,
    };
}

/// An angle wrapped to [-pi, pi).
pub fn wrap_angle(a: f64) -> f64 {
    (a + PI).rem_euclid(2.0 * PI) - PI
}

/// An [`InputPlan`] with PI holds added to its commands. The plan's own proportional speed hold,
/// if any, becomes the speed hold's proportional part (with no integral) unless a [`SpeedPi`] is
/// given, which replaces it.
#[derive(Debug, Clone, PartialEq)]
pub struct Autopilot {
    plan: InputPlan,
    speed: Option<SpeedPi>,
    altitude: Option<AltitudeHold>,
    heading: Option<HeadingHold>,
    /// Integrated errors: speed (m), altitude (m s), heading (rad s).
    integral: [f64; 3],
    /// Time of the last accepted step (s).
    last_t: f64,
}

impl Autopilot {
    /// The plan with the holds added (each `None` is not flown).
    pub fn new(
        mut plan: InputPlan,
        speed: Option<SpeedPi>,
        altitude: Option<AltitudeHold>,
        heading: Option<HeadingHold>,
    ) -> Autopilot {
        let from_plan = plan.speed_hold.take().map(|h: SpeedHold| SpeedPi {
            target_m_s: h.target_m_s,
            gain_n_per_m_s: h.gain_n_per_m_s,
            integral_gain_n_per_m: 0.0,
        });
        Autopilot {
            plan,
            speed: speed.or(from_plan),
            altitude,
            heading,
            integral: [0.0; 3],
            last_t: 0.0,
        }
    }

    /// The plan the holds act on.
    pub fn plan(&self) -> &InputPlan {
        &self.plan
    }

    /// Integrated errors so far: speed (m), altitude (m s), heading (rad s).
    pub fn integrals(&self) -> [f64; 3] {
        self.integral
    }

    /// The errors target - value: airspeed (m/s), altitude (m), wrapped heading (rad).
    fn errors(&self, m: &Model, s: &State) -> [f64; 3] {
        let mut e = [0.0; 3];
        if let Some(h) = &self.speed {
            e[0] = h.target_m_s - (s.velocity_m_s - m.wind_body(s)).norm();
        }
        if let Some(h) = &self.altitude {
            e[1] = h.target_m - (-s.position_ned_m.z);
        }
        if let Some(h) = &self.heading {
            e[2] = wrap_angle(h.target_rad - s.euler().2);
        }
        e
    }
}

impl Controller for Autopilot {
    fn inputs(&self, m: &Model, t: f64, s: &State) -> Inputs {
        let mut u = self.plan.at(m, t, s);
        let e = self.errors(m, s);
        let i = &self.integral;
        if let Some(h) = &self.speed {
            u.thrust_n += h.gain_n_per_m_s * e[0] + h.integral_gain_n_per_m * i[0];
        }
        if let Some(h) = &self.altitude {
            let (_, theta, _) = s.euler();
            let nose_up = h.gain_rad_per_m * e[1] + h.integral_gain_rad_per_m_s * i[1]
                - h.pitch_gain_rad_per_rad * (theta - h.pitch_ref_rad)
                - h.pitch_rate_gain_rad_per_rad_s * s.omega_rad_s.y;
            u.elevator_rad -= nose_up;
        }
        if let Some(h) = &self.heading {
            let nose_right = h.gain_rad_per_rad * e[2] + h.integral_gain_rad_per_rad_s * i[2]
                - h.yaw_rate_gain_rad_per_rad_s * s.omega_rad_s.z;
            u.rudder_rad -= nose_right;
        }
        u
    }

    fn next_breakpoint(&self, t: f64) -> Option<f64> {
        self.plan.next_breakpoint(t)
    }

    fn step_done(&mut self, m: &Model, t: f64, s: &State) {
        let dt = t - self.last_t;
        self.last_t = t;
        let e = self.errors(m, s);
        // Conditional integration (anti-windup): skip a channel whose command is beyond the
        // actuator's limit in the direction its integral would push it further.
        let raw = self.inputs(m, t, s);
        let (applied, _) = limits::applied_at(m, &raw, s);
        let pushes_further = |excess: f64, push: f64| excess * push > 0.0;
        if let Some(h) = &self.speed {
            let push = h.integral_gain_n_per_m * e[0];
            if !pushes_further(raw.thrust_n - applied.thrust_n, push) {
                self.integral[0] += e[0] * dt;
            }
        }
        if let Some(h) = &self.altitude {
            // Elevator is minus the nose-up command.
            let push = -h.integral_gain_rad_per_m_s * e[1];
            if !pushes_further(raw.elevator_rad - applied.elevator_rad, push) {
                self.integral[1] += e[1] * dt;
            }
        }
        if let Some(h) = &self.heading {
            let push = -h.integral_gain_rad_per_rad_s * e[2];
            if !pushes_further(raw.rudder_rad - applied.rudder_rad, push) {
                self.integral[2] += e[2] * dt;
            }
        }
    }
}

/// Eigenvalues (1/s) of the linear model `lm` (about a trim) with the holds closed around it:
/// the states X of Eq. (28), plus the altitude and heading when their holds are on, plus one
/// integrator per hold with a non-zero integral gain. The holds' targets and reference pitch are
/// taken at the trim. Kinematics linearised at the trim: dh/dt = -d(down)/dt from the body
/// velocity and Euler angles, dψ/dt = (q sin φ + r cos φ) / cos θ (Eq. 29). The airspeed
/// perturbation is the velocity perturbation along the trim velocity (steady air). None when the
/// closed-loop matrix is not finite (e.g. a trim at 90 deg pitch, where dψ/dt is undefined, or
/// non-finite gains): no eigenvalue could be trusted.
pub fn closed_loop_eigenvalues(
    lm: &LinearModel,
    speed: Option<&SpeedPi>,
    altitude: Option<&AltitudeHold>,
    heading: Option<&HeadingHold>,
) -> Option<Vec<Complex<f64>>> {
    let a = closed_loop_matrix(lm, speed, altitude, heading);
    a.iter()
        .all(|v| v.is_finite())
        .then(|| a.complex_eigenvalues().iter().copied().collect())
}

/// The closed-loop matrix of [`closed_loop_eigenvalues`], states in the order X (8), h, ψ, then
/// the integrals of speed, altitude and heading errors (each only when present).
pub fn closed_loop_matrix(
    lm: &LinearModel,
    speed: Option<&SpeedPi>,
    altitude: Option<&AltitudeHold>,
    heading: Option<&HeadingHold>,
) -> DMatrix<f64> {
    // Indices in X = [u, w, q, theta, v, p, r, phi].
    const U: usize = 0;
    const W: usize = 1;
    const Q: usize = 2;
    const TH: usize = 3;
    const V: usize = 4;
    const R: usize = 6;
    const PH: usize = 7;
    const H: usize = 8;
    const PSI: usize = 9;
    const IV: usize = 10;
    const IH: usize = 11;
    const IPSI: usize = 12;
    let s = &lm.trim.state;
    let (u0, v0, w0) = (s.velocity_m_s.x, s.velocity_m_s.y, s.velocity_m_s.z);
    let (q0, r0) = (s.omega_rad_s.y, s.omega_rad_s.z);
    let (ph, th, _) = s.euler();
    let (sph, cph, sth, cth) = (ph.sin(), ph.cos(), th.sin(), th.cos());
    let mut a = DMatrix::<f64>::zeros(13, 13);
    for i in 0..8 {
        for j in 0..8 {
            a[(i, j)] = lm.a[(i, j)];
        }
    }
    // h' = -(-sθ u + sφ cθ v + cφ cθ w)
    a[(H, U)] = sth;
    a[(H, V)] = -sph * cth;
    a[(H, W)] = -cph * cth;
    a[(H, TH)] = cth * u0 + sph * sth * v0 + cph * sth * w0;
    a[(H, PH)] = -(cph * cth * v0 - sph * cth * w0);
    // ψ' = (q sφ + r cφ) / cθ
    a[(PSI, Q)] = sph / cth;
    a[(PSI, R)] = cph / cth;
    a[(PSI, TH)] = (q0 * sph + r0 * cph) * sth / (cth * cth);
    a[(PSI, PH)] = (q0 * cph - r0 * sph) / cth;
    // Feedback: B column of each command times its law, in perturbations.
    let vt = (u0 * u0 + v0 * v0 + w0 * w0).sqrt().max(1e-9);
    let dv = [(U, u0 / vt), (V, v0 / vt), (W, w0 / vt)];
    let add = |a: &mut DMatrix<f64>, col: usize, row_gain: &[(usize, f64)]| {
        for i in 0..8 {
            let b = lm.b[(i, col)];
            for &(j, g) in row_gain {
                a[(i, j)] += b * g;
            }
        }
    };
    let mut keep = [true; 13];
    match speed {
        Some(h) => {
            // δT = -K_p δV + K_i I_v, I_v' = -δV
            let mut law: Vec<(usize, f64)> = dv
                .iter()
                .map(|&(j, c)| (j, -h.gain_n_per_m_s * c))
                .collect();
            law.push((IV, h.integral_gain_n_per_m));
            add(&mut a, 3, &law);
            for &(j, c) in &dv {
                a[(IV, j)] = -c;
            }
            keep[IV] = h.integral_gain_n_per_m != 0.0;
        }
        None => keep[IV] = false,
    }
    match altitude {
        Some(h) => {
            // δe = -(K_h (-δh) + K_hi I_h - K_θ δθ - K_q δq), I_h' = -δh
            add(
                &mut a,
                0,
                &[
                    (H, h.gain_rad_per_m),
                    (IH, -h.integral_gain_rad_per_m_s),
                    (TH, h.pitch_gain_rad_per_rad),
                    (Q, h.pitch_rate_gain_rad_per_rad_s),
                ],
            );
            a[(IH, H)] = -1.0;
            keep[IH] = h.integral_gain_rad_per_m_s != 0.0;
        }
        None => {
            keep[H] = false;
            keep[IH] = false;
        }
    }
    match heading {
        Some(h) => {
            add(
                &mut a,
                1,
                &[
                    (PSI, h.gain_rad_per_rad),
                    (IPSI, -h.integral_gain_rad_per_rad_s),
                    (R, h.yaw_rate_gain_rad_per_rad_s),
                ],
            );
            a[(IPSI, PSI)] = -1.0;
            keep[IPSI] = h.integral_gain_rad_per_rad_s != 0.0;
        }
        None => {
            keep[PSI] = false;
            keep[IPSI] = false;
        }
    }
    let idx: Vec<usize> = (0..13).filter(|&i| keep[i]).collect();
    DMatrix::from_fn(idx.len(), idx.len(), |i, j| a[(idx[i], idx[j])])
}

#[cfg(test)]
mod tests {
    use super::wrap_angle;
    use std::f64::consts::PI;

    #[test]
    fn wrap_takes_the_short_way() {
        assert!((wrap_angle(350f64.to_radians()) + 10f64.to_radians()).abs() < 1e-12);
        assert!((wrap_angle(-190f64.to_radians()) - 170f64.to_radians()).abs() < 1e-12);
        assert!((wrap_angle(0.3) - 0.3).abs() < 1e-15);
        assert_eq!(wrap_angle(PI), -PI);
    }
}
