//! Equations of motion, Eq. (1) with M replaced by M + M_A (Sec. IV.A):
//! (M + M_A) [vdot; wdot] = sum of the terms below, evaluated in this fixed order:
//! rigid-body inertial, added-mass coupling (Munk), steady-wind added-mass correction, hull
//! viscous crossflow, hull axial drag, thrust (all thrusters), the external (trim aid) force; then,
//! four fins at a time in file order, their flows, each fin's axial drag and flap, each fin's
//! normal force and induced force on the hull; then gravity and buoyancy; then the extra drag
//! bodies (`body_drag`, only for vehicles that have them). The order puts what
//! needs the least of the state first: the fins' incidences take longest, the renormalised attitude
//! arrives last. (`Terms::named` lists the same terms grouped by kind.)
//!
//! A sink that only sums (the integrators') gets the same terms with two pairs merged where they
//! share a factor: without wind, the rigid-body inertial terms and the added-mass coupling are one
//! Kirchhoff expression in M + M_A, and each fin's normal force and its induced hull force are one
//! precomputed wrench times the fin's lift scale. `summed_and_itemised_evaluations_agree` holds the
//! two to rounding. Parts that depend only on the inputs (flap coefficients, the thrust wrench)
//! can be kept between evaluations in a caller-owned [`ControlCache`].
//!
//! The state is owned by the caller. Attitude is a unit quaternion (body to NED), so no manoeuvre
//! meets a gimbal singularity; Euler angles are derived for output and for the linear model.

use crate::environment::Environment;
use crate::model::Model;
use crate::terms::added_mass::Blocks;
use crate::terms::control_surface::{Flap, FlapCoefficients, SurfaceCommands};
use crate::terms::fin_normal::{FinBatch, FinFlow};
use crate::terms::hull_viscous::PANELS;
use crate::terms::{added_mass, axial_drag, gravity, inertia, AirMotion, Wrench};
use nalgebra::{Matrix6, Quaternion, UnitQuaternion, Vector3, Vector6};
use serde::Serialize;

#[derive(Debug, Clone, Copy, PartialEq)]
/// The vehicle's state, owned by the caller: velocity, rates, attitude and position of the CV.
pub struct State {
    /// Inertial velocity of the CV in body axes (u, v, w), m/s.
    pub velocity_m_s: Vector3<f64>,
    /// Body rates (p, q, r), rad/s.
    pub omega_rad_s: Vector3<f64>,
    /// Rotation from body to NED axes.
    pub attitude: UnitQuaternion<f64>,
    /// Position of the CV in NED (m).
    pub position_ned_m: Vector3<f64>,
}

impl State {
    /// At rest, level, at the origin.
    pub fn rest() -> State {
        State {
            velocity_m_s: Vector3::zeros(),
            omega_rad_s: Vector3::zeros(),
            attitude: UnitQuaternion::identity(),
            position_ned_m: Vector3::zeros(),
        }
    }

    /// (roll phi, pitch theta, yaw psi) in rad, 3-2-1 sequence.
    pub fn euler(&self) -> (f64, f64, f64) {
        self.attitude.euler_angles()
    }

    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        self.velocity_m_s.iter().all(|v| v.is_finite())
            && self.omega_rad_s.iter().all(|v| v.is_finite())
            && self.attitude.coords.iter().all(|v| v.is_finite())
            && self.position_ned_m.iter().all(|v| v.is_finite())
    }
}

/// Time derivative of a [`State`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateDot {
    /// d/dt of the body velocity (u, v, w), m/s^2.
    pub velocity: Vector3<f64>,
    /// d/dt of the body rates (p, q, r), rad/s^2.
    pub omega: Vector3<f64>,
    /// dq/dt of the attitude quaternion.
    pub attitude: Quaternion<f64>,
    /// d/dt of the NED position: the velocity in NED (m/s).
    pub position: Vector3<f64>,
}

/// Control inputs. Angles in rad; thrust in N (total, split by the thrusters' shares).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Inputs {
    /// Elevator, positive trailing edge down.
    pub elevator_rad: f64,
    /// Rudder, positive trailing edge left.
    pub rudder_rad: f64,
    /// Aileron (differential flap) command, for vehicles whose flaps mix it.
    pub aileron_rad: f64,
    /// Total thrust command (N), split by the thrusters' shares.
    pub thrust_n: f64,
    /// Thrust vectoring angle, positive tilting thrust upwards.
    pub vectoring_rad: f64,
    /// An explicitly named external force and moment (the paper's "control force and moment" used
    /// to hold a trim the controls cannot), body axes about the CV.
    pub external: Wrench,
}

impl Inputs {
    /// The commands the flaps mix.
    pub fn surfaces(&self) -> SurfaceCommands {
        SurfaceCommands {
            elevator: self.elevator_rad,
            rudder: self.rudder_rad,
            aileron: self.aileron_rad,
        }
    }
}

/// One fin's normal force at a state ([`Model::fin_loads`]).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct FinLoad {
    /// The fin's name from the vehicle file.
    pub name: String,
    /// Its incidence (rad), as limited by its stall model.
    pub alpha_rad: f64,
    /// Dynamic pressure of the flow it sees (Pa).
    pub dynamic_pressure_pa: f64,
    /// Whether the axial flow reaches it from the tail (the mirrored geometry is used).
    pub tail_leading: bool,
    /// Its normal force and moment about the CV (Eqs. 16-20).
    pub normal_force: Wrench,
}

/// Every term's force and moment, by name (body axes, about the CV).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Terms {
    /// Weight at the CG (Eq. 3).
    pub gravity: Wrench,
    /// Buoyancy of the displaced air at the CV (Eq. 4), and the pressure gradient of accelerating air.
    pub buoyancy: Wrench,
    /// Rigid-body inertial terms (Eq. 3).
    pub inertial: Wrench,
    /// Added-mass velocity coupling, the Munk moment included (Eq. 6).
    pub added_mass_coupling: Wrench,
    /// The added-mass terms of a wind: rotation through a steady wind, accelerating air.
    pub added_mass_wind: Wrench,
    /// Viscous crossflow on the hull (Eqs. 11-15).
    pub hull_viscous: Wrench,
    /// Fin normal forces (Eqs. 16-20).
    pub fin_normal: Wrench,
    /// The fins' induced force on the hull (Eqs. 21-22).
    pub fin_downwash_on_hull: Wrench,
    /// Axial drag of the hull (Eq. 23).
    pub axial_drag_hull: Wrench,
    /// Axial drag of the fins (Eq. 23).
    pub axial_drag_fins: Wrench,
    /// Flap forces (Eqs. 24-27).
    pub control_surfaces: Wrench,
    /// Thrust of every thruster.
    pub thrust: Wrench,
    /// The explicitly named external force (a trim aid).
    pub external: Wrench,
    /// The extra drag bodies (`[[drag_bodies]]`), all together.
    pub body_drag: Wrench,
}

impl Terms {
    /// Every term by name, in the documented order (the names of the CSV columns and the keys of
    /// `forces`). An iterator, so adding a term changes no signature.
    pub fn named(&self) -> impl ExactSizeIterator<Item = (&'static str, Wrench)> + Clone {
        [
            ("gravity", self.gravity),
            ("buoyancy", self.buoyancy),
            ("inertial", self.inertial),
            ("added_mass_coupling", self.added_mass_coupling),
            ("added_mass_wind", self.added_mass_wind),
            ("hull_viscous", self.hull_viscous),
            ("fin_normal", self.fin_normal),
            ("fin_downwash_on_hull", self.fin_downwash_on_hull),
            ("axial_drag_hull", self.axial_drag_hull),
            ("axial_drag_fins", self.axial_drag_fins),
            ("control_surfaces", self.control_surfaces),
            ("thrust", self.thrust),
            ("external", self.external),
            ("body_drag", self.body_drag),
        ]
        .into_iter()
    }

    /// The sum of every term.
    pub fn total(&self) -> Wrench {
        let t = self.gravity
            + self.buoyancy
            + self.inertial
            + self.added_mass_coupling
            + self.added_mass_wind
            + self.hull_viscous
            + self.fin_normal
            + self.fin_downwash_on_hull
            + self.axial_drag_hull
            + self.axial_drag_fins
            + self.control_surfaces
            + self.thrust
            + self.external;
        // Added only when present, so a vehicle without drag bodies sums exactly as before (a
        // -0 component stays -0).
        if self.body_drag == Wrench::ZERO {
            t
        } else {
            t + self.body_drag
        }
    }
}

/// The terms, as keys for a [`TermSink`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Term {
    /// [`Terms::gravity`]
    Gravity,
    /// [`Terms::buoyancy`]
    Buoyancy,
    /// [`Terms::inertial`]
    Inertial,
    /// [`Terms::added_mass_coupling`]
    AddedMassCoupling,
    /// [`Terms::added_mass_wind`]
    AddedMassWind,
    /// [`Terms::hull_viscous`]
    HullViscous,
    /// [`Terms::fin_normal`]
    FinNormal,
    /// [`Terms::fin_downwash_on_hull`]
    FinDownwashOnHull,
    /// [`Terms::axial_drag_hull`]
    AxialDragHull,
    /// [`Terms::axial_drag_fins`]
    AxialDragFins,
    /// [`Terms::control_surfaces`]
    ControlSurfaces,
    /// [`Terms::thrust`]
    Thrust,
    /// [`Terms::external`]
    External,
    /// [`Terms::body_drag`]
    BodyDrag,
}

/// Where [`Model::evaluate`] puts each term's wrench.
pub trait TermSink {
    /// Whether the sink keeps the terms apart; one that does not lets the evaluation merge terms
    /// that share a factor.
    const ITEMISED: bool = true;
    /// Take one term's wrench.
    fn add(&mut self, term: Term, w: Wrench);
}

impl TermSink for Wrench {
    const ITEMISED: bool = false;
    #[inline(always)]
    fn add(&mut self, _: Term, w: Wrench) {
        *self += w;
    }
}

impl TermSink for Terms {
    #[inline(always)]
    fn add(&mut self, term: Term, w: Wrench) {
        let f = match term {
            Term::Gravity => &mut self.gravity,
            Term::Buoyancy => &mut self.buoyancy,
            Term::Inertial => &mut self.inertial,
            Term::AddedMassCoupling => &mut self.added_mass_coupling,
            Term::AddedMassWind => &mut self.added_mass_wind,
            Term::HullViscous => &mut self.hull_viscous,
            Term::FinNormal => &mut self.fin_normal,
            Term::FinDownwashOnHull => &mut self.fin_downwash_on_hull,
            Term::AxialDragHull => &mut self.axial_drag_hull,
            Term::AxialDragFins => &mut self.axial_drag_fins,
            Term::ControlSurfaces => &mut self.control_surfaces,
            Term::Thrust => &mut self.thrust,
            Term::External => &mut self.external,
            Term::BodyDrag => &mut self.body_drag,
        };
        *f += w;
    }
}

impl Model {
    /// Wind in body axes.
    #[inline]
    pub fn wind_body(&self, s: &State) -> Vector3<f64> {
        if self.wind_ned == Vector3::zeros() {
            return Vector3::zeros();
        }
        s.attitude.inverse_transform_vector(&self.wind_ned)
    }

    /// The air-relative motion of the CV.
    #[inline]
    pub fn air_motion(&self, s: &State) -> AirMotion {
        AirMotion {
            v_air: s.velocity_m_s - self.wind_body(s),
            omega: s.omega_rad_s,
        }
    }

    /// Each fin's own part of the `fin_normal` term at a state in the model's steady air: its
    /// incidence, dynamic pressure, whether the flow reaches it from the tail, and its normal
    /// force and moment about the CV, with the same geometry the term uses (the mirrored one in
    /// reverse flow), so that the loads sum to `Terms::fin_normal`. For reports; not on the
    /// derivative path (it allocates).
    pub fn fin_loads(&self, s: &State) -> Vec<FinLoad> {
        let air = self.air_motion(s);
        self.fins
            .iter()
            .map(|fin| {
                let mut flow = fin.aero.flow(self.rho, &air);
                let tail_leading = flow.u < 0.0;
                let aero = if tail_leading {
                    flow = fin.reverse.aero.flow(self.rho, &air);
                    &fin.reverse.aero
                } else {
                    &fin.aero
                };
                FinLoad {
                    name: fin.aero.geom.name.clone(),
                    alpha_rad: flow.alpha,
                    dynamic_pressure_pa: flow.q0,
                    tail_leading,
                    normal_force: aero.normal_force(&flow),
                }
            })
            .collect()
    }

    /// Every term at a state and input, by name.
    pub fn terms(&self, s: &State, u: &Inputs) -> Terms {
        let mut t = Terms::default();
        self.evaluate(s, u, &mut t);
        t
    }

    /// Every term at time `t` (s) in an environment, by name.
    pub fn terms_in<E: Environment + ?Sized>(
        &self,
        env: &E,
        t: f64,
        s: &State,
        u: &Inputs,
    ) -> Terms {
        let mut terms = Terms::default();
        self.evaluate_in(env, t, s, u, &mut terms);
        terms
    }

    /// The sum of every term (what Eq. (1) needs), by the same code path as [`Model::terms`].
    #[inline]
    pub fn total_wrench(&self, s: &State, u: &Inputs) -> Wrench {
        let mut w = Wrench::ZERO;
        self.evaluate(s, u, &mut w);
        w
    }

    /// Evaluate every term in the documented order into a sink: a [`Terms`] keeps them apart,
    /// a [`Wrench`] only sums them (the integrators' path, which then stores nothing per term).
    /// The air is the vehicle file's ([`Model::steady_air`]).
    #[inline]
    pub fn evaluate<S: TermSink>(&self, s: &State, u: &Inputs, sink: &mut S) {
        self.evaluate_in(&self.steady_air(), 0.0, s, u, sink);
    }

    /// As [`Model::evaluate`], at time `t` (s) in an environment.
    #[inline]
    pub fn evaluate_in<S: TermSink, E: Environment + ?Sized>(
        &self,
        env: &E,
        t: f64,
        s: &State,
        u: &Inputs,
        sink: &mut S,
    ) {
        let cmd = u.surfaces();
        self.evaluate_with(
            env,
            t,
            s,
            u,
            |flap| flap.coefficients(flap.deflection(&cmd)),
            self.thrust_wrench(u.thrust_n, u.vectoring_rad),
            sink,
        );
    }

    /// As [`Model::evaluate`], with the input-only parts taken from a cache that is brought up to
    /// date for `u` first (the same numbers, bit for bit).
    #[inline]
    pub fn evaluate_cached<S: TermSink>(
        &self,
        s: &State,
        u: &Inputs,
        cache: &mut ControlCache,
        sink: &mut S,
    ) {
        self.evaluate_cached_in(&self.steady_air(), 0.0, s, u, cache, sink);
    }

    /// As [`Model::evaluate_cached`], at time `t` (s) in an environment; returns the density at
    /// the CV, which sets the mass matrix.
    #[inline]
    pub fn evaluate_cached_in<S: TermSink, E: Environment + ?Sized>(
        &self,
        env: &E,
        t: f64,
        s: &State,
        u: &Inputs,
        cache: &mut ControlCache,
        sink: &mut S,
    ) -> f64 {
        cache.update(self, u);
        let mut flaps = cache.flaps.iter();
        self.evaluate_with(
            env,
            t,
            s,
            u,
            |_| *flaps.next().expect("one cached coefficient set per flap"),
            cache.thrust,
            sink,
        )
    }

    /// Total thrust wrench of every plain thruster, the ones that depend only on the thrust and
    /// vectoring commands ([`crate::terms::thrust::Thruster::is_plain`]; the others are in
    /// [`Model::state_thrust_wrench`]). They usually share one vectoring range, so the last sine
    /// and cosine are reused.
    pub fn thrust_wrench(&self, thrust_n: f64, vectoring_rad: f64) -> Wrench {
        let mut last_mu = f64::NAN;
        let mut sc = (0.0, 1.0);
        let mut w = Wrench::ZERO;
        for th in self.thrusters.iter().filter(|t| t.is_plain()) {
            let mu = th.vector_angle(vectoring_rad);
            if mu != last_mu {
                sc = crate::fastmath::sin_cos(mu);
                last_mu = mu;
            }
            w += th.eval_with(thrust_n, sc);
        }
        w
    }

    /// Total thrust wrench of the thrusters that depend on the state or on commands other than
    /// thrust and vectoring (airspeed table, fade, rudder drive, own vectoring), at the CV's air
    /// motion. Zero for a vehicle without such thrusters.
    pub fn state_thrust_wrench(&self, u: &Inputs, air: &AirMotion) -> Wrench {
        let mut w = Wrench::ZERO;
        for th in self.thrusters.iter().filter(|t| !t.is_plain()) {
            w += th.eval_at(u, air);
        }
        w
    }

    /// `f` of the added-mass blocks at a density: the precomputed ones at the model's own (by
    /// reference: a copy of the 36 entries cost as much as using them), else scaled from the
    /// blocks per unit density.
    #[inline(always)]
    fn with_blocks_at<R>(
        &self,
        rho: f64,
        own: &Blocks,
        unit: &Matrix6<f64>,
        f: impl FnOnce(&Blocks) -> R,
    ) -> R {
        if rho == self.rho {
            f(own)
        } else {
            f(&Blocks::of(&(unit * rho)))
        }
    }

    /// Evaluate every term; returns the density at the CV.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn evaluate_with<S: TermSink, E: Environment + ?Sized>(
        &self,
        env: &E,
        t: f64,
        s: &State,
        u: &Inputs,
        mut flap_coefficients: impl FnMut(&Flap) -> FlapCoefficients,
        thrust: Wrench,
        sink: &mut S,
    ) -> f64 {
        let cv = env.air(&s.position_ned_m, t);
        let uniform = env.is_uniform();
        // Air that is not uniform is sampled, in one call, at the crossflow region's panels and
        // the first batch of fins' reference points without waiting for the CV's air, so that the
        // two lookups overlap (each is a long chain of dependent operations; measured: sampling
        // after the CV's air is known costs 7 % more per derivative). The panels are those of the
        // construction the ground velocity picks; the air-relative velocity picks below, and in
        // the rare mismatch (a wind from astern faster than the ship) they are sampled again.
        let mut sampled = [(0.0, Vector3::zeros()); PANELS + FinBatch::LANES];
        let sampled_reverse = s.velocity_m_s.x < 0.0;
        let first_fins = self.fins.len().min(FinBatch::LANES);
        if !uniform {
            let n = PANELS + first_fins;
            env.density_and_body_wind_at(
                &s.position_ned_m,
                &s.attitude,
                &self.sample_points[usize::from(sampled_reverse)][..n],
                t,
                &mut sampled[..n],
            );
        }
        let to_body = |v: &Vector3<f64>| {
            if v.x == 0.0 && v.y == 0.0 && v.z == 0.0 {
                Vector3::zeros()
            } else {
                s.attitude.inverse_transform_vector(v)
            }
        };
        let wind_b = to_body(&cv.wind_ned_m_s);
        let air_accel_b = to_body(&cv.wind_acceleration_ned_m_s2);
        let air = AirMotion {
            v_air: s.velocity_m_s - wind_b,
            omega: s.omega_rad_s,
        };
        let rho = cv.density_kg_m3;
        let own_density = rho == self.rho;
        let still_air = wind_b == Vector3::zeros();
        let steady_air = air_accel_b == Vector3::zeros();
        // A uniform steady wind keeps the two terms apart, bit for bit as before air that varies
        // along the hull existed.
        if !S::ITEMISED && own_density && (still_air || !uniform) {
            // Rigid-body inertial + added-mass coupling: -C(M + M_A) at the one velocity (M_A as the
            // coupling takes it); in wind, the same momentum plus the rigid body's share of it.
            let v = &air.v_air;
            let w = &air.omega;
            let ph = self
                .total_mass
                .apply(&Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z));
            let p = Vector3::new(ph[0], ph[1], ph[2]);
            let h = Vector3::new(ph[3], ph[4], ph[5]);
            sink.add(
                Term::AddedMassCoupling,
                if still_air {
                    added_mass::kirchhoff(&air, &p, &h)
                } else {
                    added_mass::kirchhoff_in_wind(&air, &p, &h, self.mass_kg, &self.cg_m, &wind_b)
                },
            );
        } else {
            sink.add(
                Term::Inertial,
                inertia::inertial(
                    self.mass_kg,
                    &self.cg_m,
                    &self.inertia_cv,
                    &s.velocity_m_s,
                    &s.omega_rad_s,
                ),
            );
            let coupling =
                self.with_blocks_at(rho, &self.coupling_blocks, &self.coupling_unit, |b| {
                    added_mass::coupling(b, &air)
                });
            sink.add(Term::AddedMassCoupling, coupling);
        }
        if !(still_air && steady_air) {
            let w = self.with_blocks_at(
                rho,
                &self.added_mass_blocks,
                &self.added_mass_unit,
                |blocks| {
                    let mut w = Wrench::ZERO;
                    if !still_air {
                        w += added_mass::steady_wind(blocks, &s.omega_rad_s, &wind_b);
                    }
                    if !steady_air {
                        w += added_mass::accelerating_air(blocks, &air_accel_b);
                    }
                    w
                },
            );
            sink.add(Term::AddedMassWind, w);
        }
        let hull_viscous = if uniform {
            self.crossflow.eval(rho, &air)
        } else {
            let reverse = air.v_air.x < 0.0;
            if reverse != sampled_reverse {
                env.density_and_body_wind_at(
                    &s.position_ned_m,
                    &s.attitude,
                    &self.sample_points[usize::from(reverse)][..PANELS],
                    t,
                    &mut sampled[..PANELS],
                );
            }
            let rho_p = std::array::from_fn(|j| sampled[j].0);
            let dw = std::array::from_fn(|j| sampled[j].1 - wind_b);
            self.crossflow.eval_panels(&rho_p, &dw, &air)
        };
        sink.add(Term::HullViscous, hull_viscous);
        sink.add(
            Term::AxialDragHull,
            axial_drag::hull(rho, self.hull_axial_cd_area_m2, air.v_air.x),
        );
        sink.add(Term::Thrust, thrust);
        if self.state_thrust {
            // Not cached: these thrusters depend on the airspeed (or on the surfaces' commands).
            sink.add(Term::Thrust, self.state_thrust_wrench(u, &air));
        }
        sink.add(Term::External, u.external);
        // Flows first, a few fins at a time: their arctangents are independent and overlap. The
        // terms that do not need the incidence go in before those that do.
        for (k, (fins, batch)) in self
            .fins
            .chunks(FinBatch::LANES)
            .zip(&self.fin_batches)
            .enumerate()
        {
            // Air that is not uniform is sampled at each fin's reference point: its own wind
            // (the air motion's velocity) and density, kept one array per component (the
            // packed flows read them two lanes at a time).
            let mut rho_f = [rho; FinBatch::LANES];
            let v = &air.v_air;
            let mut v_f = [
                [v.x; FinBatch::LANES],
                [v.y; FinBatch::LANES],
                [v.z; FinBatch::LANES],
            ];
            if !uniform {
                let mut more;
                let n = fins.len();
                let here = if k == 0 {
                    &sampled[PANELS..PANELS + n]
                } else {
                    more = [(rho, wind_b); FinBatch::LANES];
                    env.density_and_body_wind_at(
                        &s.position_ned_m,
                        &s.attitude,
                        &self.fin_points[k - 1][..n],
                        t,
                        &mut more[..n],
                    );
                    &more[..n]
                };
                let g = &s.velocity_m_s;
                for (i, h) in here.iter().enumerate() {
                    rho_f[i] = h.0;
                    v_f[0][i] = g.x - h.1.x;
                    v_f[1][i] = g.y - h.1.y;
                    v_f[2][i] = g.z - h.1.z;
                }
            }
            let motion = |i: usize| {
                if uniform {
                    air
                } else {
                    AirMotion {
                        v_air: Vector3::new(v_f[0][i], v_f[1][i], v_f[2][i]),
                        omega: s.omega_rad_s,
                    }
                }
            };
            let flows = match batch {
                Some(b) if uniform => b.flows(rho, &air),
                Some(b) => b.flows_each(&rho_f, &v_f, &s.omega_rad_s),
                None => {
                    let mut flows = [FinFlow::default(); FinBatch::LANES];
                    for (i, (fl, fin)) in flows.iter_mut().zip(fins).enumerate() {
                        *fl = fin.aero.flow(rho_f[i], &motion(i));
                    }
                    flows
                }
            };
            // A fin whose axial flow comes from the tail takes its mirrored geometry (reference
            // point, loading and downwash); the axial velocity is the same at both reference points.
            let mut reversed = [false; FinBatch::LANES];
            let mut flows = flows;
            for (i, ((flow, fin), rev)) in flows.iter_mut().zip(fins).zip(&mut reversed).enumerate()
            {
                if flow.u < 0.0 {
                    *flow = fin.reverse.aero.flow(rho_f[i], &motion(i));
                    *rev = true;
                }
            }
            for ((flow, fin), &rho) in flows.iter().zip(fins).zip(&rho_f) {
                sink.add(Term::AxialDragFins, fin.aero.axial_drag(rho, flow));
                if let Some(flap) = &fin.flap {
                    let k = flap_coefficients(flap);
                    if k.delta_rad != 0.0 {
                        sink.add(Term::ControlSurfaces, flap.force(rho, flow, &k));
                    }
                }
            }
            let mut lift = Wrench::ZERO;
            for ((flow, fin), &rev) in flows.iter().zip(fins).zip(&reversed) {
                let (aero, downwash, unit) = if rev {
                    let r = &fin.reverse;
                    (&r.aero, &r.downwash, &r.lift_unit)
                } else {
                    (&fin.aero, &fin.downwash, &fin.lift_unit)
                };
                let c = aero.lift_scale(flow);
                if S::ITEMISED {
                    sink.add(Term::FinNormal, aero.normal_unit * c);
                    sink.add(Term::FinDownwashOnHull, downwash.unit(aero) * c);
                } else {
                    lift += *unit * c;
                }
            }
            if !S::ITEMISED {
                sink.add(Term::FinNormal, lift);
            }
        }
        // Third row of the body-to-NED rotation, i.e. R^T e_z, from the quaternion directly. Last,
        // because the attitude is the last part of the state to be ready (it is renormalised).
        let q = s.attitude.quaternion();
        let down = Vector3::new(
            2.0 * (q.i * q.k - q.w * q.j),
            2.0 * (q.j * q.k + q.w * q.i),
            q.w * q.w - q.i * q.i - q.j * q.j + q.k * q.k,
        );
        let mut weight = gravity::gravity(self.mass_kg, self.g, &self.cg_m, &down);
        if let (Some(gas), false) = (&self.gas, own_density) {
            // Air of another density than the model's: the ballonets hold another mass of air
            // (and above the pressure height some gas is vented).
            weight += gas.weight_change(cv.temperature_k, cv.pressure_pa, rho, self.g, &down);
        }
        sink.add(Term::Gravity, weight);
        let mut buoyancy = gravity::buoyancy(rho, self.g, self.hull.volume_m3, &down);
        if !steady_air {
            buoyancy.force +=
                gravity::accelerating_air_buoyancy(rho, self.hull.volume_m3, &air_accel_b);
        }
        sink.add(Term::Buoyancy, buoyancy);
        if !self.drag_bodies.is_empty() {
            // Appended last, so vehicles without drag bodies sum exactly as before. Air that is
            // not uniform is sampled at each body's point, as at each fin.
            let mut w = Wrench::ZERO;
            for b in &self.drag_bodies {
                w += if uniform {
                    b.eval(rho, &air)
                } else {
                    let mut here = [(rho, wind_b)];
                    env.density_and_body_wind_at(
                        &s.position_ned_m,
                        &s.attitude,
                        std::slice::from_ref(&b.position_m),
                        t,
                        &mut here,
                    );
                    b.eval(
                        here[0].0,
                        &AirMotion {
                            v_air: s.velocity_m_s - here[0].1,
                            omega: s.omega_rad_s,
                        },
                    )
                };
            }
            sink.add(Term::BodyDrag, w);
        }
        rho
    }

    /// (M + M_A)^-1 applied to a wrench, with M_A at density rho: precomputed at the model's
    /// own density; at any other through the density-factored inverse (`DensityInverse`), or an
    /// LU solve for matrices it cannot factor.
    #[inline]
    fn solve_mass(&self, rho: f64, w: &Wrench) -> Vector6<f64> {
        let x = w.to_vector();
        if rho == self.rho {
            self.total_mass_inverse_op.apply(&x)
        } else if let Some(d) = &self.density_inverse {
            d.apply(rho, &x)
        } else {
            self.solve_mass_lu(rho, &x)
        }
    }

    /// (M + M_A)^-1 x at density rho by an LU factorisation of its own.
    pub(crate) fn solve_mass_lu(&self, rho: f64, x: &Vector6<f64>) -> Vector6<f64> {
        (self.mass_matrix + self.added_mass_unit * rho)
            .lu()
            .solve(x)
            .unwrap_or_else(|| Vector6::repeat(f64::NAN))
    }

    /// Body accelerations [udot, vdot, wdot, pdot, qdot, rdot] = (M + M_A)^-1 * sum of terms.
    #[inline]
    pub fn accelerations(&self, s: &State, u: &Inputs) -> Vector6<f64> {
        self.total_mass_inverse_op
            .apply(&self.total_wrench(s, u).to_vector())
    }

    /// As [`Model::accelerations`], at time `t` (s) in an environment.
    pub fn accelerations_in<E: Environment + ?Sized>(
        &self,
        env: &E,
        t: f64,
        s: &State,
        u: &Inputs,
    ) -> Vector6<f64> {
        let mut w = Wrench::ZERO;
        let cmd = u.surfaces();
        let rho = self.evaluate_with(
            env,
            t,
            s,
            u,
            |flap| flap.coefficients(flap.deflection(&cmd)),
            self.thrust_wrench(u.thrust_n, u.vectoring_rad),
            &mut w,
        );
        self.solve_mass(rho, &w)
    }

    /// The full state derivative.
    #[inline]
    pub fn derivative(&self, s: &State, u: &Inputs) -> StateDot {
        self.state_dot(s, &self.accelerations(s, u))
    }

    /// The full state derivative at time `t` (s) in an environment.
    pub fn derivative_in<E: Environment + ?Sized>(
        &self,
        env: &E,
        t: f64,
        s: &State,
        u: &Inputs,
    ) -> StateDot {
        self.state_dot(s, &self.accelerations_in(env, t, s, u))
    }

    /// As [`Model::derivative`], keeping the input-only parts in `cache` (bit-for-bit the same).
    #[inline]
    pub fn derivative_cached(&self, s: &State, u: &Inputs, cache: &mut ControlCache) -> StateDot {
        self.derivative_cached_in(&self.steady_air(), 0.0, s, u, cache)
    }

    /// As [`Model::derivative_in`], keeping the input-only parts in `cache`.
    #[inline]
    pub fn derivative_cached_in<E: Environment + ?Sized>(
        &self,
        env: &E,
        t: f64,
        s: &State,
        u: &Inputs,
        cache: &mut ControlCache,
    ) -> StateDot {
        let mut w = Wrench::ZERO;
        let rho = self.evaluate_cached_in(env, t, s, u, cache, &mut w);
        self.state_dot(s, &self.solve_mass(rho, &w))
    }

    #[inline]
    fn state_dot(&self, s: &State, a: &Vector6<f64>) -> StateDot {
        let w = s.omega_rad_s;
        StateDot {
            velocity: Vector3::new(a[0], a[1], a[2]),
            omega: Vector3::new(a[3], a[4], a[5]),
            attitude: s.attitude.quaternion() * Quaternion::from_imag(w) * 0.5,
            position: s.attitude.transform_vector(&s.velocity_m_s),
        }
    }
}

/// The parts of an evaluation that depend only on the inputs (flap coefficients, thrust), kept
/// between evaluations at unchanged inputs: an integrator evaluates several states per step and
/// inputs are mostly piecewise constant. The caller owns it; [`Model::evaluate_cached`] updates it.
#[derive(Debug, Clone)]
pub struct ControlCache {
    /// The model the cached parts belong to: a cache met with another model starts afresh (it
    /// used to reuse that model's coefficients, or index past them).
    model_id: u64,
    surfaces: Option<SurfaceCommands>,
    flaps: Vec<FlapCoefficients>,
    thrust_key: Option<(f64, f64)>,
    thrust: Wrench,
}

impl ControlCache {
    /// An empty cache for a model.
    pub fn new(m: &Model) -> ControlCache {
        ControlCache {
            model_id: m.id,
            surfaces: None,
            flaps: Vec::with_capacity(m.fins.len()),
            thrust_key: None,
            thrust: Wrench::ZERO,
        }
    }

    /// Recompute whatever `u` changed (NaN inputs always recompute, so they propagate).
    #[inline]
    pub fn update(&mut self, m: &Model, u: &Inputs) {
        if self.model_id != m.id {
            *self = ControlCache::new(m);
        }
        let cmd = u.surfaces();
        if self.surfaces != Some(cmd) {
            self.flaps.clear();
            self.flaps.extend(
                m.fins
                    .iter()
                    .filter_map(|f| f.flap.as_ref())
                    .map(|f| f.coefficients(f.deflection(&cmd))),
            );
            self.surfaces = Some(cmd);
        }
        let key = (u.thrust_n, u.vectoring_rad);
        if self.thrust_key != Some(key) {
            self.thrust = m.thrust_wrench(key.0, key.1);
            self.thrust_key = Some(key);
        }
    }
}
