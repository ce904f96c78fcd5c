//! Time simulation: control-input plans (trim values plus signals, schedules and a speed hold) and
//! two integrators, a fixed-step RK4 (deterministic, bit-for-bit repeatable) and an adaptive
//! Dormand-Prince 5(4) with error control. The caller owns the state; an observer sees every step.

use crate::environment::Environment;
use crate::eom::{ControlCache, Inputs, State};
use crate::model::Model;
use nalgebra::{Quaternion, SVector, UnitQuaternion, Vector3};

/// The integrators' state vector, laid out as [`to_vector`] says.
pub type StateVector = SVector<f64, 13>;

/// [u v w p q r qw qx qy qz n e d]
pub fn to_vector(s: &State) -> StateVector {
    let q = s.attitude.quaternion();
    let mut x = StateVector::zeros();
    x.fixed_rows_mut::<3>(0).copy_from(&s.velocity_m_s);
    x.fixed_rows_mut::<3>(3).copy_from(&s.omega_rad_s);
    x[6] = q.w;
    x[7] = q.i;
    x[8] = q.j;
    x[9] = q.k;
    x.fixed_rows_mut::<3>(10).copy_from(&s.position_ned_m);
    x
}

/// Inverse of [`to_vector`]; the quaternion is normalised.
#[inline]
pub fn from_vector(x: &StateVector) -> State {
    let q = Quaternion::new(x[6], x[7], x[8], x[9]);
    State {
        velocity_m_s: Vector3::new(x[0], x[1], x[2]),
        omega_rad_s: Vector3::new(x[3], x[4], x[5]),
        // One division instead of four.
        attitude: UnitQuaternion::new_unchecked(q * (1.0 / q.norm())),
        position_ned_m: Vector3::new(x[10], x[11], x[12]),
    }
}

/// A command that a signal or schedule can drive.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Command {
    /// Elevator (rad).
    Elevator,
    /// Rudder (rad).
    Rudder,
    /// Aileron (rad).
    Aileron,
    /// Total thrust (N).
    Thrust,
    /// Thrust vectoring (rad).
    Vectoring,
}

impl Command {
    /// Add `v` (rad or N) to this command in `u`.
    #[inline]
    pub fn add(&self, u: &mut Inputs, v: f64) {
        match self {
            Command::Elevator => u.elevator_rad += v,
            Command::Rudder => u.rudder_rad += v,
            Command::Aileron => u.aileron_rad += v,
            Command::Thrust => u.thrust_n += v,
            Command::Vectoring => u.vectoring_rad += v,
        }
    }
}

/// Shapes of an input signal; values in the command's SI unit (rad or N), added to the trim value.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Shape {
    /// `value` from `start_s` on.
    Step {
        /// When it steps (s).
        start_s: f64,
        /// The step's size (the command's SI unit).
        value: f64,
    },
    /// From 0 at `start_s` to `value` at `end_s`, held after.
    Ramp {
        /// When it starts (s).
        start_s: f64,
        /// When it reaches its value (s).
        end_s: f64,
        /// The final value (the command's SI unit).
        value: f64,
    },
    /// +amplitude for `half_period_s`, then -amplitude for `half_period_s`, then 0.
    Doublet {
        /// When it starts (s).
        start_s: f64,
        /// Length of each half (s).
        half_period_s: f64,
        /// Size of each half (the command's SI unit).
        amplitude: f64,
    },
    /// Linear-frequency chirp from f0 to f1 (Hz) between start and end.
    SineSweep {
        /// When it starts (s).
        start_s: f64,
        /// When it ends (s).
        end_s: f64,
        /// Frequency at the start (Hz).
        f0_hz: f64,
        /// Frequency at the end (Hz).
        f1_hz: f64,
        /// Amplitude (the command's SI unit).
        amplitude: f64,
    },
}

impl Shape {
    #[inline]
    /// The signal's value at time t (s).
    pub fn value(&self, t: f64) -> f64 {
        match *self {
            Shape::Step { start_s, value } => {
                if t >= start_s {
                    value
                } else {
                    0.0
                }
            }
            Shape::Ramp {
                start_s,
                end_s,
                value,
            } => {
                if t <= start_s {
                    0.0
                } else if t >= end_s {
                    value
                } else {
                    value * (t - start_s) / (end_s - start_s)
                }
            }
            Shape::Doublet {
                start_s,
                half_period_s,
                amplitude,
            } => {
                if t < start_s || t >= start_s + 2.0 * half_period_s {
                    0.0
                } else if t < start_s + half_period_s {
                    amplitude
                } else {
                    -amplitude
                }
            }
            Shape::SineSweep {
                start_s,
                end_s,
                f0_hz,
                f1_hz,
                amplitude,
            } => {
                if t < start_s || t > end_s {
                    return 0.0;
                }
                let tau = t - start_s;
                let k = (f1_hz - f0_hz) / (end_s - start_s);
                amplitude * (2.0 * std::f64::consts::PI * (f0_hz * tau + 0.5 * k * tau * tau)).sin()
            }
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
/// A command driven by a shape, added to the trim value.
pub struct Signal {
    /// The command it drives.
    pub command: Command,
    /// Its shape over time.
    pub shape: Shape,
}

/// Piecewise-linear schedule: strictly increasing times and one column per command, held constant
/// outside the time range.
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    /// Row times (s), strictly increasing.
    pub time_s: Vec<f64>,
    /// Each command with one value per row (its SI unit).
    pub columns: Vec<(Command, Vec<f64>)>,
}

impl Schedule {
    /// Add the schedule's values at time t to `u`. A schedule without rows adds nothing; one row
    /// holds its values for all t; with more rows a NaN time gives NaN values, and so does a
    /// column whose length is not the number of rows.
    pub fn add_to(&self, t: f64, u: &mut Inputs) {
        let ts = &self.time_s;
        let n = ts.len();
        let Some(&t_last) = ts.last() else {
            return;
        };
        // Row i and the fraction f of the way to row i + 1 (two rows or more).
        let (i, f) = if n == 1 || t <= ts[0] {
            (0, 0.0)
        } else if t >= t_last {
            (n - 2, 1.0)
        } else if t.is_nan() {
            (0, f64::NAN)
        } else {
            // ts[0] < t < ts[n - 1]: the clamp only guards against unsorted times.
            let i = ts.partition_point(|&x| x <= t).clamp(1, n - 1) - 1;
            (i, (t - ts[i]) / (ts[i + 1] - ts[i]))
        };
        for (c, v) in &self.columns {
            // A column with another number of values than there are rows (the fields are public)
            // gives NaN, which the integrators refuse as a non-finite state, instead of panicking.
            let val = match (v.len() == n, n) {
                (false, _) => f64::NAN,
                (true, 1) => v[0],
                (true, _) => v[i] + f * (v[i + 1] - v[i]),
            };
            c.add(u, val);
        }
    }
}

/// Proportional speed hold on thrust: thrust += gain (target - airspeed). The paper uses one in its
/// rudder-step case (Sec. VI.B.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedHold {
    /// Airspeed to hold (m/s).
    pub target_m_s: f64,
    /// Thrust per m/s of airspeed error (N s/m).
    pub gain_n_per_m_s: f64,
}

/// What the pilot and controllers command over time.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct InputPlan {
    /// The trim inputs (including any trim aid), held unless something adds to them.
    pub base: Inputs,
    /// Signals added to the base.
    pub signals: Vec<Signal>,
    /// A schedule added to the base.
    pub schedule: Option<Schedule>,
    /// A proportional speed hold on thrust.
    pub speed_hold: Option<SpeedHold>,
}

impl InputPlan {
    #[inline]
    /// The commands at time t (s) in state s.
    pub fn at(&self, m: &Model, t: f64, s: &State) -> Inputs {
        let mut u = self.base;
        for sig in &self.signals {
            sig.command.add(&mut u, sig.shape.value(t));
        }
        if let Some(sch) = &self.schedule {
            sch.add_to(t, &mut u);
        }
        if let Some(h) = &self.speed_hold {
            let v = (s.velocity_m_s - m.wind_body(s)).norm();
            u.thrust_n += h.gain_n_per_m_s * (h.target_m_s - v);
        }
        u
    }

    /// The shortest time over which an input changes shape (a doublet's half period, a ramp or
    /// a sweep's length, a quarter period of a sweep's highest frequency, the closest two rows
    /// of a schedule), with what it is; None when the inputs have no such feature. A step
    /// longer than it would step over the input.
    pub fn shortest_feature_s(&self) -> Option<(f64, &'static str)> {
        let mut best: Option<(f64, &'static str)> = None;
        let mut take = |x: f64, what: &'static str| {
            if x > 0.0 && best.is_none_or(|(b, _)| x < b) {
                best = Some((x, what));
            }
        };
        for sig in &self.signals {
            match sig.shape {
                Shape::Step { .. } => {}
                Shape::Ramp { start_s, end_s, .. } => take(end_s - start_s, "a ramp's length"),
                Shape::Doublet { half_period_s, .. } => {
                    take(half_period_s, "a doublet's half period")
                }
                Shape::SineSweep {
                    start_s,
                    end_s,
                    f0_hz,
                    f1_hz,
                    ..
                } => {
                    take(end_s - start_s, "a sine sweep's length");
                    take(
                        0.25 / f0_hz.max(f1_hz),
                        "a quarter period of a sine sweep's highest frequency",
                    );
                }
            }
        }
        if let Some(sch) = &self.schedule {
            for w in sch.time_s.windows(2) {
                take(w[1] - w[0], "the closest rows of the schedule");
            }
        }
        best
    }

    /// The first time after t at which a signal jumps or changes slope (a step, a doublet's
    /// edges, a ramp's or a sweep's ends, a schedule's rows); None if there is none.
    pub fn next_breakpoint(&self, t: f64) -> Option<f64> {
        let mut next: Option<f64> = None;
        let mut edge = |e: f64| {
            if e > t && next.is_none_or(|n| e < n) {
                next = Some(e);
            }
        };
        for sig in &self.signals {
            match sig.shape {
                Shape::Step { start_s, .. } => edge(start_s),
                Shape::Ramp { start_s, end_s, .. } => {
                    edge(start_s);
                    edge(end_s);
                }
                Shape::Doublet {
                    start_s,
                    half_period_s,
                    ..
                } => {
                    edge(start_s);
                    edge(start_s + half_period_s);
                    edge(start_s + 2.0 * half_period_s);
                }
                Shape::SineSweep { start_s, end_s, .. } => {
                    edge(start_s);
                    edge(end_s);
                }
            }
        }
        if let Some(sch) = &self.schedule {
            let i = sch.time_s.partition_point(|&x| x <= t);
            if let Some(&e) = sch.time_s.get(i) {
                edge(e);
            }
        }
        next
    }

    /// Whether the inputs depend on the state as well as on time (a speed hold does).
    pub fn depends_on_state(&self) -> bool {
        self.speed_hold.is_some()
    }

    /// For a plan of steps and doublets only: the interval [a, b) around t over which the inputs
    /// do not change (a may be -inf, b +inf). None for plans with anything else.
    pub fn constant_interval(&self, t: f64) -> Option<(f64, f64)> {
        if self.schedule.is_some() || self.speed_hold.is_some() {
            return None;
        }
        let (mut a, mut b) = (f64::NEG_INFINITY, f64::INFINITY);
        let mut edge = |e: f64| {
            if e <= t {
                a = a.max(e);
            } else {
                b = b.min(e);
            }
        };
        for sig in &self.signals {
            // The same expressions as Shape::value's comparisons, which are all t >= edge.
            match sig.shape {
                Shape::Step { start_s, .. } => edge(start_s),
                Shape::Doublet {
                    start_s,
                    half_period_s,
                    ..
                } => {
                    edge(start_s);
                    edge(start_s + half_period_s);
                    edge(start_s + 2.0 * half_period_s);
                }
                _ => return None,
            }
        }
        Some((a, b))
    }
}

/// What commands the vehicle: the hook the integrators call at every evaluation with the time
/// and state, for speed holds, autopilots and controllers written outside this crate. An
/// [`InputPlan`] (trim values, signals, schedule, speed hold) is one; [`simulate_with`] and
/// [`fly_with`] take any.
///
/// `inputs` is called at every stage of a step (also of a rejected adaptive step), so it must
/// depend only on its arguments and on state that changes in `step_done`, which the integrators
/// call once per accepted step (integrate a PI term there).
pub trait Controller {
    /// The commands at time `t` (s) in state `s`.
    fn inputs(&self, m: &Model, t: f64, s: &State) -> Inputs;
    /// Whether the commands depend on the state (default true). False lets the integrators
    /// reuse them over [`Controller::constant_interval`].
    fn depends_on_state(&self) -> bool {
        true
    }
    /// For commands that depend on time only: the interval [a, b) around t over which they do
    /// not change, if known (default None: no reuse).
    fn constant_interval(&self, _t: f64) -> Option<(f64, f64)> {
        None
    }
    /// The first time after `t` at which the commands jump or change slope, if known (default
    /// None). The adaptive integrator ends a step there rather than step across it.
    fn next_breakpoint(&self, _t: f64) -> Option<f64> {
        None
    }
    /// Called after every accepted step with its end time and state (default: nothing). A
    /// controller whose [`Controller::depends_on_state`] is false must not change its commands
    /// here (the integrators reuse the last evaluation of a step as the first of the next).
    fn step_done(&mut self, _m: &Model, _t: f64, _s: &State) {}
}

/// A plan as a controller (borrowed: plans are not changed by flying them).
struct PlanRef<'p>(&'p InputPlan);

impl Controller for PlanRef<'_> {
    #[inline]
    fn inputs(&self, m: &Model, t: f64, s: &State) -> Inputs {
        self.0.at(m, t, s)
    }
    #[inline]
    fn depends_on_state(&self) -> bool {
        self.0.depends_on_state()
    }
    #[inline]
    fn constant_interval(&self, t: f64) -> Option<(f64, f64)> {
        self.0.constant_interval(t)
    }
    fn next_breakpoint(&self, t: f64) -> Option<f64> {
        self.0.next_breakpoint(t)
    }
}

impl Controller for InputPlan {
    fn inputs(&self, m: &Model, t: f64, s: &State) -> Inputs {
        self.at(m, t, s)
    }
    fn depends_on_state(&self) -> bool {
        InputPlan::depends_on_state(self)
    }
    fn constant_interval(&self, t: f64) -> Option<(f64, f64)> {
        InputPlan::constant_interval(self, t)
    }
    fn next_breakpoint(&self, t: f64) -> Option<f64> {
        InputPlan::next_breakpoint(self, t)
    }
}

/// What an integrator carries between evaluations: the model, the controller, the environment
/// (None: the model's own steady air, on its inlined path), the input-only parts of the last
/// evaluation and, for time-only controllers, the last inputs with the times [a, b) they hold for
/// (just t = a for commands that change continuously).
struct Evaluator<'a, 'e> {
    m: &'a Model,
    ctl: &'a mut dyn Controller,
    env: Option<&'a mut (dyn Environment + 'e)>,
    cache: ControlCache,
    last_inputs: Option<(f64, f64, Inputs)>,
    /// Inputs are asked for at times no later than this: just before the input breakpoint a step
    /// ends at, so every stage of that step sees the commands that held over it.
    input_time_cap: f64,
}

impl<'a, 'e> Evaluator<'a, 'e> {
    fn new(
        m: &'a Model,
        ctl: &'a mut dyn Controller,
        env: Option<&'a mut (dyn Environment + 'e)>,
    ) -> Self {
        Evaluator {
            m,
            ctl,
            env,
            cache: ControlCache::new(m),
            last_inputs: None,
            input_time_cap: f64::INFINITY,
        }
    }

    /// The inputs at (t, s), by reference into the evaluator (no copy on the hot path).
    #[inline]
    fn inputs(&mut self, t: f64, s: &State) -> &Inputs {
        let t = t.min(self.input_time_cap);
        let valid = matches!(self.last_inputs, Some((a, b, _)) if t == a || (a <= t && t < b));
        if !valid || self.ctl.depends_on_state() {
            let u = self.ctl.inputs(self.m, t, s);
            let (a, b) = self.ctl.constant_interval(t).unwrap_or((t, t));
            self.last_inputs = Some((a, b, u));
        }
        &self.last_inputs.as_ref().expect("just set").2
    }

    #[inline]
    fn deriv(&mut self, t: f64, x: &StateVector) -> StateVector {
        let s = from_vector(x);
        self.inputs(t, &s);
        let u = &self.last_inputs.as_ref().expect("set by inputs()").2;
        let d = match &self.env {
            None => self.m.derivative_cached(&s, u, &mut self.cache),
            Some(e) => self.m.derivative_cached_in(&**e, t, &s, u, &mut self.cache),
        };
        let mut out = StateVector::zeros();
        out.fixed_rows_mut::<3>(0).copy_from(&d.velocity);
        out.fixed_rows_mut::<3>(3).copy_from(&d.omega);
        out[6] = d.attitude.w;
        out[7] = d.attitude.i;
        out[8] = d.attitude.j;
        out[9] = d.attitude.k;
        out.fixed_rows_mut::<3>(10).copy_from(&d.position);
        out
    }

    /// After an accepted step: the controller's and the environment's own states advance.
    fn step_done(&mut self, t: f64, x: &StateVector) {
        let s = from_vector(x);
        self.ctl.step_done(self.m, t, &s);
        if let Some(e) = &mut self.env {
            e.step_done(t, &s.position_ned_m);
        }
    }

    /// Whether the derivative at the end of an accepted step, evaluated as its last stage, is the
    /// derivative the next step starts from: true unless the inputs or the air may have changed
    /// in between (state-dependent commands, an environment with state of its own).
    fn last_stage_reusable(&self) -> bool {
        self.env.as_ref().is_none_or(|e| !e.has_state()) && !self.ctl.depends_on_state()
    }
}

/// Integrator choice.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Integrator {
    /// Classical 4th-order Runge-Kutta with a fixed step (s).
    Rk4 {
        /// The step (s).
        step_s: f64,
    },
    /// Dormand-Prince 5(4), error per step below atol + rtol |x| (RMS over the state), step at most
    /// `max_step_s`.
    Adaptive {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
        /// Largest step (s).
        max_step_s: f64,
    },
}

/// The adaptive integrator's default relative and absolute tolerance (per step, RMS over the
/// state), the one value the CLI and scenario files use when none is given (a scenario's
/// `tolerance` and `--tolerance` override it).
pub const DEFAULT_TOLERANCE: f64 = 1e-8;

/// The most fixed steps one run may take: 10^12 steps of a few microseconds each are weeks.
pub const MAX_STEPS: f64 = 1e12;

impl Integrator {
    /// Settings an integration can run with: a finite duration of at least zero, a finite step
    /// greater than zero and at most [`MAX_STEPS`] of them, tolerances in (0, 1). (A zero step
    /// would never end.)
    pub fn check(&self, duration_s: f64) -> Result<(), SimError> {
        let bad = |message: String| {
            Err(SimError {
                time_s: 0.0,
                kind: SimErrorKind::Settings,
                message,
            })
        };
        if !(duration_s.is_finite() && duration_s >= 0.0) {
            return bad(format!(
                "the duration must be finite and not negative, got {duration_s}"
            ));
        }
        match *self {
            Integrator::Rk4 { step_s } if !(step_s.is_finite() && step_s > 0.0) => {
                bad(format!("the RK4 step must be finite and greater than zero, got {step_s}"))
            }
            // A step so small that the run would not end in a lifetime (and whose count overflows
            // the step counter's precision) is refused rather than started.
            Integrator::Rk4 { step_s } if duration_s / step_s > MAX_STEPS => bad(format!(
                "the RK4 step {step_s} s would take {:.3e} steps over {duration_s} s (at most {MAX_STEPS:.0e})",
                duration_s / step_s
            )),
            Integrator::Adaptive {
                rtol,
                atol,
                max_step_s,
            } if !(max_step_s.is_finite()
                && max_step_s > 0.0
                && rtol > 0.0
                && rtol < 1.0
                && atol > 0.0
                && atol < 1.0) =>
            {
                bad(format!("the adaptive integrator needs a finite largest step > 0 and tolerances in (0, 1), got step {max_step_s}, rtol {rtol}, atol {atol}"))
            }
            _ => Ok(()),
        }
    }

    /// The RK4 step, or the adaptive integrator's largest step (s).
    pub fn step_s(&self) -> f64 {
        match *self {
            Integrator::Rk4 { step_s } => step_s,
            Integrator::Adaptive { max_step_s, .. } => max_step_s,
        }
    }

    /// Whether the step size adapts (Dormand-Prince).
    pub fn is_adaptive(&self) -> bool {
        matches!(self, Integrator::Adaptive { .. })
    }

    /// The number of steps a fixed-step run takes, or the fewest an adaptive run can take.
    pub fn min_steps(&self, duration_s: f64) -> f64 {
        (duration_s / self.step_s() - 1e-9).ceil().max(0.0)
    }
}

/// Simulation outcome.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SimStats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps (adaptive only).
    pub rejected: usize,
    /// Evaluations of the state derivative.
    pub derivative_evaluations: usize,
}

/// What kind of failure a [`SimError`] is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum SimErrorKind {
    /// The run could not start: a duration, step, tolerance or output interval it cannot use.
    Settings,
    /// The state (or the adaptive error estimate) became NaN or infinite: the run diverged, or
    /// an input was not a number.
    NonFiniteState,
    /// The adaptive step size fell below 1e-10 s: the dynamics are too stiff for the tolerances.
    StepTooSmall,
}

/// Why a simulation could not start or stopped.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct SimError {
    /// When (s).
    pub time_s: f64,
    /// What kind of failure.
    pub kind: SimErrorKind,
    /// What went wrong.
    pub message: String,
}

impl std::fmt::Display for SimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "simulation stopped at t = {:.4} s: {}",
            self.time_s, self.message
        )
    }
}

impl std::error::Error for SimError {}

/// A state that has become NaN or infinite ends the run with an error at that time.
fn finite_state(t: f64, x: &StateVector) -> Result<(), SimError> {
    if x.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(SimError {
            time_s: t,
            kind: SimErrorKind::NonFiniteState,
            message: "the state became non-finite (NaN or infinite)".into(),
        })
    }
}

/// One RK4 step of the state vector from t to t_next (the quaternion is renormalised after the
/// step).
#[inline]
fn rk4_step(ev: &mut Evaluator, t: f64, t_next: f64, x: &StateVector) -> StateVector {
    let h = t_next - t;
    let k1 = ev.deriv(t, x);
    let k2 = ev.deriv(t + 0.5 * h, &(x + 0.5 * h * k1));
    let k3 = ev.deriv(t + 0.5 * h, &(x + 0.5 * h * k2));
    let k4 = ev.deriv(t_next, &(x + h * k3));
    let mut xn = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    normalise_quaternion(&mut xn);
    xn
}

/// One RK4 step of a flight from `(t, x)` to `t_next` with any controller, taken exactly as
/// [`simulate_with`] takes each of its steps (the same stages, the quaternion renormalised, the
/// controller's `step_done` called after it): for a caller that advances a flight one step at a
/// time, e.g. a controller in another language closing the loop. Stepping k h to (k + 1) h
/// from t = 0 repeats a [`simulate_with`] run with step h bit for bit.
pub fn rk4_step_with(
    m: &Model,
    ctl: &mut dyn Controller,
    t: f64,
    t_next: f64,
    x: &StateVector,
) -> Result<StateVector, SimError> {
    let mut ev = Evaluator::new(m, ctl, None);
    let xn = rk4_step(&mut ev, t, t_next, x);
    finite_state(t_next, &xn)?;
    ev.step_done(t_next, &xn);
    Ok(xn)
}

#[inline]
fn normalise_quaternion(x: &mut StateVector) {
    let n = (x[6] * x[6] + x[7] * x[7] + x[8] * x[8] + x[9] * x[9]).sqrt();
    for i in 6..10 {
        x[i] /= n;
    }
}

/// Integrate from `initial` at t = 0 for `duration_s`. `observe(t, state, inputs)` is called at
/// t = 0 and after every accepted step; return false from it to stop early.
pub fn simulate(
    m: &Model,
    initial: &State,
    plan: &InputPlan,
    integrator: Integrator,
    duration_s: f64,
    observe: impl FnMut(f64, &State, &Inputs) -> bool,
) -> Result<SimStats, SimError> {
    simulate_with(
        m,
        initial,
        &mut PlanRef(plan),
        integrator,
        duration_s,
        observe,
    )
}

/// As [`simulate`], with any [`Controller`] commanding the vehicle.
pub fn simulate_with(
    m: &Model,
    initial: &State,
    controller: &mut dyn Controller,
    integrator: Integrator,
    duration_s: f64,
    observe: impl FnMut(f64, &State, &Inputs) -> bool,
) -> Result<SimStats, SimError> {
    simulate_env(
        m, None, initial, controller, integrator, duration_s, observe,
    )
}

/// As [`simulate_with`], flying in an [`Environment`] instead of the model's own steady air.
pub fn simulate_in(
    m: &Model,
    env: &mut dyn Environment,
    initial: &State,
    controller: &mut dyn Controller,
    integrator: Integrator,
    duration_s: f64,
    observe: impl FnMut(f64, &State, &Inputs) -> bool,
) -> Result<SimStats, SimError> {
    simulate_env(
        m,
        Some(env),
        initial,
        controller,
        integrator,
        duration_s,
        observe,
    )
}

fn simulate_env(
    m: &Model,
    env: Option<&mut dyn Environment>,
    initial: &State,
    controller: &mut dyn Controller,
    integrator: Integrator,
    duration_s: f64,
    mut observe: impl FnMut(f64, &State, &Inputs) -> bool,
) -> Result<SimStats, SimError> {
    run(
        m,
        env,
        initial,
        controller,
        integrator,
        duration_s,
        |t, x, ev| {
            let s = from_vector(x);
            let u = *ev.inputs(t, &s);
            observe(t, &s, &u)
        },
    )
}

/// As [`simulate`], but `observe` sees the state at t = 0, every `interval_s` (times j * interval,
/// rounded to the nanosecond so that 3 x 0.1 reads 0.3) and at the end. The fixed-step integrator
/// reports the first step at or after each output time (on a grid of whole steps, so choose an
/// interval that is a multiple of the step); the adaptive one interpolates its dense output
/// (Dormand-Prince's 4th-order continuous extension) at exactly the output times.
pub fn simulate_sampled(
    m: &Model,
    initial: &State,
    plan: &InputPlan,
    integrator: Integrator,
    duration_s: f64,
    interval_s: f64,
    observe: impl FnMut(f64, &State, &Inputs) -> bool,
) -> Result<SimStats, SimError> {
    simulate_sampled_with(
        m,
        initial,
        &mut PlanRef(plan),
        integrator,
        duration_s,
        interval_s,
        observe,
    )
}

/// As [`simulate_sampled`], with any [`Controller`].
pub fn simulate_sampled_with(
    m: &Model,
    initial: &State,
    controller: &mut dyn Controller,
    integrator: Integrator,
    duration_s: f64,
    interval_s: f64,
    observe: impl FnMut(f64, &State, &Inputs) -> bool,
) -> Result<SimStats, SimError> {
    sampled_env(
        m, None, initial, controller, integrator, duration_s, interval_s, observe,
    )
}

/// As [`simulate_sampled_with`], flying in an [`Environment`].
#[allow(clippy::too_many_arguments)]
pub fn simulate_sampled_in(
    m: &Model,
    env: &mut dyn Environment,
    initial: &State,
    controller: &mut dyn Controller,
    integrator: Integrator,
    duration_s: f64,
    interval_s: f64,
    observe: impl FnMut(f64, &State, &Inputs) -> bool,
) -> Result<SimStats, SimError> {
    sampled_env(
        m,
        Some(env),
        initial,
        controller,
        integrator,
        duration_s,
        interval_s,
        observe,
    )
}

#[allow(clippy::too_many_arguments)]
fn sampled_env(
    m: &Model,
    env: Option<&mut dyn Environment>,
    initial: &State,
    controller: &mut dyn Controller,
    integrator: Integrator,
    duration_s: f64,
    interval_s: f64,
    mut observe: impl FnMut(f64, &State, &Inputs) -> bool,
) -> Result<SimStats, SimError> {
    if !(interval_s.is_finite() && interval_s > 0.0) {
        return Err(SimError {
            time_s: 0.0,
            kind: SimErrorKind::Settings,
            message: format!(
                "the output interval must be finite and greater than zero, got {interval_s}"
            ),
        });
    }
    let mut j = 1u64;
    let eps = 1e-9 * interval_s;
    let mut obs = |t: f64, x: &StateVector, ev: &mut Evaluator| {
        let s = from_vector(x);
        let u = *ev.inputs(t, &s);
        observe(t, &s, &u)
    };
    match integrator {
        Integrator::Rk4 { .. } => run(
            m,
            env,
            initial,
            controller,
            integrator,
            duration_s,
            |t, x, ev| {
                if t == 0.0 {
                    return obs(t, x, ev);
                }
                if t + eps >= output_time(j, interval_s) || t >= duration_s - eps {
                    // The next output time after t, found directly (a loop would walk a tiny
                    // interval one output at a time).
                    j = ((t + eps) / interval_s).floor() as u64 + 1;
                    while output_time(j, interval_s) <= t + eps {
                        j += 1;
                    }
                    return obs(t, x, ev);
                }
                true
            },
        ),
        Integrator::Adaptive { .. } => run_dense(
            m, env, initial, controller, integrator, duration_s, interval_s, &mut obs,
        ),
    }
}

/// The j-th output time, j * interval rounded to the nanosecond when that is within a millionth
/// of the interval (so printed times are the decimals a user expects).
fn output_time(j: u64, interval_s: f64) -> f64 {
    let t = j as f64 * interval_s;
    let r = (t * 1e9).round() / 1e9;
    if (r - t).abs() <= 1e-6 * interval_s {
        r
    } else {
        t
    }
}

/// Fly a plan and return only the final state (and the integrator's statistics).
pub fn fly(
    m: &Model,
    initial: &State,
    plan: &InputPlan,
    integrator: Integrator,
    duration_s: f64,
) -> Result<(State, SimStats), SimError> {
    fly_with(m, initial, &mut PlanRef(plan), integrator, duration_s)
}

/// As [`fly`], with any [`Controller`].
pub fn fly_with(
    m: &Model,
    initial: &State,
    controller: &mut dyn Controller,
    integrator: Integrator,
    duration_s: f64,
) -> Result<(State, SimStats), SimError> {
    let mut last = to_vector(initial);
    let stats = run(
        m,
        None,
        initial,
        controller,
        integrator,
        duration_s,
        |_, x, _| {
            last = *x;
            true
        },
    )?;
    Ok((from_vector(&last), stats))
}

/// The integration loop; the observer sees the state vector and can ask the evaluator for the
/// inputs (so a caller that does not need them does not pay for them).
fn run(
    m: &Model,
    env: Option<&mut dyn Environment>,
    initial: &State,
    ctl: &mut dyn Controller,
    integrator: Integrator,
    duration_s: f64,
    mut observe: impl FnMut(f64, &StateVector, &mut Evaluator) -> bool,
) -> Result<SimStats, SimError> {
    let mut x = to_vector(initial);
    let mut stats = SimStats::default();
    integrator.check(duration_s)?;
    let mut ev = Evaluator::new(m, ctl, env);
    if !observe(0.0, &x, &mut ev) {
        return Ok(stats);
    }
    let check = finite_state;
    match integrator {
        Integrator::Rk4 { step_s } => {
            // A step that does not divide the duration shortens the last step, so the run ends
            // at the duration (not at the next multiple of the step).
            let n = (duration_s / step_s - 1e-9).ceil().max(0.0) as usize;
            let mut t = 0.0;
            for k in 1..=n {
                // The step ends on the grid time k h (not the accumulated t + h).
                let grid = k as f64 * step_s;
                let t_next = if k == n && (grid - duration_s).abs() > 1e-9 * step_s {
                    duration_s
                } else {
                    grid
                };
                x = rk4_step(&mut ev, t, t_next, &x);
                t = t_next;
                stats.steps += 1;
                stats.derivative_evaluations += 4;
                check(t, &x)?;
                ev.step_done(t, &x);
                if !observe(t, &x, &mut ev) {
                    break;
                }
            }
        }
        Integrator::Adaptive {
            rtol,
            atol,
            max_step_s,
        } => {
            dopri5(
                &mut ev,
                &mut x,
                duration_s,
                rtol,
                atol,
                max_step_s,
                &mut stats,
                &mut observe,
                &check,
                None,
            )?;
        }
    }
    Ok(stats)
}

#[allow(clippy::too_many_arguments)]
fn run_dense(
    m: &Model,
    env: Option<&mut dyn Environment>,
    initial: &State,
    ctl: &mut dyn Controller,
    integrator: Integrator,
    duration_s: f64,
    interval_s: f64,
    observe: &mut impl FnMut(f64, &StateVector, &mut Evaluator) -> bool,
) -> Result<SimStats, SimError> {
    integrator.check(duration_s)?;
    let Integrator::Adaptive {
        rtol,
        atol,
        max_step_s,
    } = integrator
    else {
        unreachable!("run_dense is for the adaptive integrator")
    };
    let mut x = to_vector(initial);
    let mut stats = SimStats::default();
    let mut ev = Evaluator::new(m, ctl, env);
    if !observe(0.0, &x, &mut ev) {
        return Ok(stats);
    }
    let check = finite_state;
    let mut j = 1u64;
    let eps = 1e-9 * interval_s;
    let mut dense = |t0: f64, t1: f64, d: &Dense, x1: &StateVector, ev: &mut Evaluator| -> bool {
        loop {
            let tj = output_time(j, interval_s).min(duration_s);
            if tj > t1 + eps {
                return true;
            }
            let at_end = (tj - t1).abs() <= eps;
            let xj = if at_end {
                *x1
            } else {
                let mut xi = d.at((tj - t0) / (t1 - t0));
                normalise_quaternion(&mut xi);
                xi
            };
            j += 1;
            if !observe(tj, &xj, ev) {
                return false;
            }
            if at_end && t1 >= duration_s - eps {
                return true;
            }
        }
    };
    dopri5(
        &mut ev,
        &mut x,
        duration_s,
        rtol,
        atol,
        max_step_s,
        &mut stats,
        &mut |_, _, _| true,
        &check,
        Some(&mut dense),
    )?;
    Ok(stats)
}

/// Dormand-Prince's continuous extension over one accepted step (Hairer, Norsett & Wanner,
/// "Solving ODEs I", Sec. II.6, the coefficients of their DOPRI5 code's CONTD5).
struct Dense {
    y0: StateVector,
    ydiff: StateVector,
    bspl: StateVector,
    r4: StateVector,
    r5: StateVector,
}

impl Dense {
    fn new(y0: &StateVector, y1: &StateVector, k: &[StateVector; 7], h: f64) -> Dense {
        const D: [f64; 7] = [
            -12715105075.0 / 11282082432.0,
            0.0,
            87487479700.0 / 32700410799.0,
            -10690763975.0 / 1880347072.0,
            701980252875.0 / 199316789632.0,
            -1453857185.0 / 822651844.0,
            69997945.0 / 29380423.0,
        ];
        let ydiff = y1 - y0;
        let bspl = h * k[0] - ydiff;
        let r4 = ydiff - h * k[6] - bspl;
        let mut r5 = StateVector::zeros();
        for i in 0..7 {
            r5 += (h * D[i]) * k[i];
        }
        Dense {
            y0: *y0,
            ydiff,
            bspl,
            r4,
            r5,
        }
    }

    /// The state at the fraction theta in [0, 1] of the step.
    fn at(&self, th: f64) -> StateVector {
        let th1 = 1.0 - th;
        self.y0 + th * (self.ydiff + th1 * (self.bspl + th * (self.r4 + th1 * self.r5)))
    }
}

type DenseObserver<'o> = &'o mut dyn FnMut(f64, f64, &Dense, &StateVector, &mut Evaluator) -> bool;

// Dormand-Prince 5(4) tableau.
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
const B5: [f64; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];
const B4: [f64; 7] = [
    5179.0 / 57600.0,
    0.0,
    7571.0 / 16695.0,
    393.0 / 640.0,
    -92097.0 / 339200.0,
    187.0 / 2100.0,
    1.0 / 40.0,
];

#[allow(clippy::too_many_arguments)]
fn dopri5(
    ev: &mut Evaluator,
    x: &mut StateVector,
    duration: f64,
    rtol: f64,
    atol: f64,
    max_step: f64,
    stats: &mut SimStats,
    observe: &mut impl FnMut(f64, &StateVector, &mut Evaluator) -> bool,
    check: &impl Fn(f64, &StateVector) -> Result<(), SimError>,
    mut dense: Option<DenseObserver>,
) -> Result<(), SimError> {
    let mut t = 0.0;
    let mut h = max_step.min(0.01).min(duration);
    let mut k = [StateVector::zeros(); 7];
    k[0] = ev.deriv(t, x);
    stats.derivative_evaluations += 1;
    while t < duration {
        // A step that would leave a sliver of the run (rounding of the accumulated time) is
        // stretched to end exactly at the duration, instead of a last step of 1e-11 s.
        let remaining = duration - t;
        h = h.min(max_step);
        if h >= remaining || remaining - h <= 1e-9 * remaining {
            h = remaining;
        }
        if h < 1e-10 {
            return Err(SimError {
                time_s: t,
                kind: SimErrorKind::StepTooSmall,
                message: "adaptive step size fell below 1e-10 s".into(),
            });
        }
        // A step that would cross an input breakpoint ends on it instead (the step size the
        // error control chose is kept for the next step), and every stage of it sees the inputs
        // that held before the breakpoint: the integrand is smooth over each step.
        let mut step = h;
        let mut end = if h == remaining { duration } else { t + h };
        let breakpoint = ev
            .ctl
            .next_breakpoint(t)
            .filter(|&b| b > t && b < t + h && b < duration);
        if let Some(b) = breakpoint {
            step = b - t;
            end = b;
            ev.input_time_cap = b.next_down();
        }
        for i in 1..7 {
            let mut xi = *x;
            for j in 0..i {
                if A[i][j] != 0.0 {
                    xi += (step * A[i][j]) * k[j];
                }
            }
            let ti = if C[i] == 1.0 { end } else { t + C[i] * step };
            k[i] = ev.deriv(ti, &xi);
        }
        ev.input_time_cap = f64::INFINITY;
        stats.derivative_evaluations += 6;
        let mut x5 = *x;
        let mut err = StateVector::zeros();
        for i in 0..7 {
            x5 += (step * B5[i]) * k[i];
            err += (step * (B5[i] - B4[i])) * k[i];
        }
        let mut e2 = 0.0;
        for i in 0..13 {
            let sc = atol + rtol * x[i].abs().max(x5[i].abs());
            e2 += (err[i] / sc).powi(2);
        }
        let e = (e2 / 13.0).sqrt();
        if e <= 1.0 {
            let t0 = t;
            t = end;
            let d = dense.as_ref().map(|_| Dense::new(x, &x5, &k, step));
            normalise_quaternion(&mut x5);
            *x = x5;
            check(t, x)?;
            ev.step_done(t, x);
            // The last stage was evaluated at the step's end (first same as last), so it starts
            // the next step, unless the inputs change there (a breakpoint, state-dependent
            // commands) or the air does: then the derivative there is evaluated afresh. The
            // renormalisation of the quaternion in between changes it by rounding only.
            if breakpoint.is_none() && ev.last_stage_reusable() {
                k[0] = k[6];
            } else {
                k[0] = ev.deriv(t, x);
                stats.derivative_evaluations += 1;
            }
            stats.steps += 1;
            let go = match (&mut dense, &d) {
                (Some(f), Some(d)) => f(t0, t, d, x, ev),
                _ => observe(t, x, ev),
            };
            if !go {
                return Ok(());
            }
            if breakpoint.is_some() {
                // The error was measured over the shortened step: keep the size chosen before.
                continue;
            }
        } else {
            stats.rejected += 1;
            if breakpoint.is_some() {
                // Scale what was tried, not the longer step it replaced.
                h = step;
            }
        }
        let factor = if e == 0.0 {
            5.0
        } else {
            (0.9 * e.powf(-0.2)).clamp(0.2, 5.0)
        };
        if !factor.is_finite() {
            return Err(SimError {
                time_s: t,
                kind: SimErrorKind::NonFiniteState,
                message: "the error estimate became non-finite".into(),
            });
        }
        h *= factor;
    }
    Ok(())
}
