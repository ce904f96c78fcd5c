//! The air the vehicle flies in: the seam between the model and whatever describes the atmosphere
//! and the wind. The model asks an [`Environment`] for the air at a point and time; it samples it
//! at the CV (hull, gravity, buoyancy and the added-mass terms) and, when the air is not the same
//! everywhere, at each fin's reference point (its flow, normal force, downwash on the hull, flap
//! and axial drag). [`SteadyAir`], uniform density and a steady wind, is the default: the vehicle
//! file's `[environment]`, and with it every result is bit for bit what it was before the seam.

use crate::atmosphere::{Atmosphere, R_AIR_J_KG_K, T0_K};
use nalgebra::{UnitQuaternion, Vector3};

/// The air at one point and instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirSample {
    /// Density (kg/m^3).
    pub density_kg_m3: f64,
    /// Velocity of the air, NED (m/s).
    pub wind_ned_m_s: Vector3<f64>,
    /// Rate of change of the wind at the fixed point, dw/dt, NED (m/s^2): what a filter driving
    /// the wind integrates.
    pub wind_rate_ned_m_s2: Vector3<f64>,
    /// Acceleration of the air particle there, Dw/Dt = dw/dt + (w . grad) w, NED (m/s^2). It sets
    /// the pressure gradient the air exerts on the displaced volume and the added-mass reaction
    /// (docs/model.md, "Environment").
    pub wind_acceleration_ned_m_s2: Vector3<f64>,
    /// Static pressure (Pa): what the lifting gas's volume follows.
    pub pressure_pa: f64,
    /// Temperature (K).
    pub temperature_k: f64,
}

impl AirSample {
    /// Still air of a density, at the standard sea-level temperature and the pressure that
    /// gives that density there (as [`Atmosphere::Fixed`]).
    pub fn still(density_kg_m3: f64) -> AirSample {
        AirSample {
            density_kg_m3,
            wind_ned_m_s: Vector3::zeros(),
            wind_rate_ned_m_s2: Vector3::zeros(),
            wind_acceleration_ned_m_s2: Vector3::zeros(),
            pressure_pa: density_kg_m3 * R_AIR_J_KG_K * T0_K,
            temperature_k: T0_K,
        }
    }
}

/// What the air does where the vehicle flies.
///
/// `air` must depend only on its arguments and on state that changes in `step_done`: the
/// integrators call it at every stage of a step (also of a rejected adaptive step). State of its
/// own (turbulence filters, a gust's phase) advances in `step_done`, once per accepted step, the
/// same contract as [`crate::sim::Controller`].
pub trait Environment {
    /// The air at a position (NED, m) and time (s).
    fn air(&self, position_ned_m: &Vector3<f64>, time_s: f64) -> AirSample;
    /// The density (kg/m^3) and the wind (NED, m/s) at several points at one instant, into `out`
    /// (one pair per position): what the model needs at the hull's panels and at each batch of
    /// fins when the air is not uniform, asked for in one call. The default takes them from
    /// [`Environment::air`]; an implementation may share the work between the points and skip
    /// what `air` gives besides, but must give exactly `air`'s density and wind at each point.
    #[inline]
    fn density_and_wind_at(
        &self,
        positions_ned_m: &[Vector3<f64>],
        time_s: f64,
        out: &mut [(f64, Vector3<f64>)],
    ) {
        for (p, o) in positions_ned_m.iter().zip(out) {
            let a = self.air(p, time_s);
            *o = (a.density_kg_m3, a.wind_ned_m_s);
        }
    }
    /// The density (kg/m^3) and the wind in body axes (m/s) at points fixed in the body, into
    /// `out` (one pair per point): `offsets_body_m` are the points' positions from the CV in
    /// body axes, the CV is at `position_ned_m` and `attitude` turns body axes into NED.
    /// This is what the model asks for at the hull's panels and the fins when the air is not
    /// uniform. The default places each point in NED, takes
    /// [`Environment::density_and_wind_at`] there and turns the wind into body axes; an
    /// implementation may do the same in another order (the same air to rounding), and must
    /// write every entry of `out` (the model reads each).
    #[inline]
    fn density_and_body_wind_at(
        &self,
        position_ned_m: &Vector3<f64>,
        attitude: &UnitQuaternion<f64>,
        offsets_body_m: &[Vector3<f64>],
        time_s: f64,
        out: &mut [(f64, Vector3<f64>)],
    ) {
        body_wind_by_points(self, position_ned_m, attitude, offsets_body_m, time_s, out);
    }
    /// Whether the air is the same at every point at a given instant (default false). When true
    /// the model samples it once, at the CV, for the whole vehicle.
    fn is_uniform(&self) -> bool {
        false
    }
    /// Called after every accepted integration step with its end time and the CV's position.
    fn step_done(&mut self, _time_s: f64, _position_ned_m: &Vector3<f64>) {}
    /// Whether `step_done` can change what `air` returns (default true, the safe answer). When
    /// false, Dormand-Prince reuses a step's last stage as the next step's first, as it does
    /// without an environment.
    fn has_state(&self) -> bool {
        true
    }
}

/// [`Environment::density_and_body_wind_at`] point by point: each placed in NED, the wind
/// there turned into body axes.
#[inline]
pub(crate) fn body_wind_by_points<E: Environment + ?Sized>(
    env: &E,
    position_ned_m: &Vector3<f64>,
    attitude: &UnitQuaternion<f64>,
    offsets_body_m: &[Vector3<f64>],
    time_s: f64,
    out: &mut [(f64, Vector3<f64>)],
) {
    let body_to_ned = attitude.to_rotation_matrix().into_inner();
    const CHUNK: usize = 8;
    for (offsets, out) in offsets_body_m.chunks(CHUNK).zip(out.chunks_mut(CHUNK)) {
        let mut points = [*position_ned_m; CHUNK];
        for (p, r) in points.iter_mut().zip(offsets) {
            *p += body_to_ned * r;
        }
        let n = offsets.len().min(out.len());
        env.density_and_wind_at(&points[..n], time_s, &mut out[..n]);
        for o in out[..n].iter_mut() {
            o.1 = body_to_ned.tr_mul(&o.1);
        }
    }
}

/// Uniform air of one density moving with one steady wind: the vehicle file's `[environment]`
/// and the default of every evaluation that names no environment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyAir {
    /// Density (kg/m^3).
    pub density_kg_m3: f64,
    /// Velocity of the air, NED (m/s).
    pub wind_ned_m_s: Vector3<f64>,
}

impl Environment for SteadyAir {
    #[inline(always)]
    fn air(&self, _position_ned_m: &Vector3<f64>, _time_s: f64) -> AirSample {
        AirSample {
            wind_ned_m_s: self.wind_ned_m_s,
            ..AirSample::still(self.density_kg_m3)
        }
    }
    #[inline(always)]
    fn is_uniform(&self) -> bool {
        true
    }
    fn has_state(&self) -> bool {
        false
    }
}

/// The vehicle file's `[environment]` with `atmosphere = "isa"`: the standard atmosphere by
/// altitude (−down of the position) and a steady wind. Within the hull's height the density
/// changes by about 1e-4 per metre (0.15 % across a 15 m hull), so the air is sampled once, at the
/// CV, for the whole vehicle (`is_uniform`). Outside −5..51 km the nearest end's air is taken
/// ([`Atmosphere::at_clamped`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StandardAir {
    /// The atmosphere (a fixed density gives [`SteadyAir`]'s air).
    pub atmosphere: Atmosphere,
    /// Velocity of the air, NED (m/s).
    pub wind_ned_m_s: Vector3<f64>,
}

impl Environment for StandardAir {
    #[inline]
    fn air(&self, position_ned_m: &Vector3<f64>, _time_s: f64) -> AirSample {
        let a = self.atmosphere.at_clamped(-position_ned_m.z);
        AirSample {
            wind_ned_m_s: self.wind_ned_m_s,
            pressure_pa: a.pressure_pa,
            temperature_k: a.temperature_k,
            ..AirSample::still(a.density_kg_m3)
        }
    }
    #[inline]
    fn is_uniform(&self) -> bool {
        true
    }
    /// None: the air is a function of the position alone.
    fn has_state(&self) -> bool {
        false
    }
}
