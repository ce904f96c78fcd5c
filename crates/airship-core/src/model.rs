//! A resolved vehicle: everything that depends only on geometry, mass and environment, computed
//! once, so that evaluating the equations of motion is a handful of arithmetic per term.

use crate::atmosphere::{AirState, Atmosphere, MAX_ALTITUDE_M, MIN_ALTITUDE_M};
use crate::environment::{StandardAir, SteadyAir};
use crate::factors::{self, EtaDCurve, LambFactors};
use crate::fin::FinGeometry;
use crate::gas::{Gas, GasState};
use crate::hull::Hull;
use crate::mass::{self as massprops, ComponentMass};
use crate::terms::added_mass::{self, Blocks};
use crate::terms::body_drag::DragBody;
use crate::terms::control_surface::{Flap, SurfaceCommands};
use crate::terms::fin_downwash::DownwashGeometry;
use crate::terms::fin_normal::{FinAero, FinBatch};
use crate::terms::hull_viscous::{CrossflowGeometry, PANELS};
use crate::terms::thrust::Thruster;
use crate::vehicle::{
    show, FinAddedMassCoupling, InertiaPoint, SpecError, ThrusterSpec, VehicleSpec,
};
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// One fin with everything its terms need.
#[derive(Debug, Clone)]
pub struct FinModel {
    /// Normal force and axial drag with the nose leading (Eqs. 16-20).
    pub aero: FinAero,
    /// The fin's induced force on the hull (Eqs. 21-22).
    pub downwash: DownwashGeometry,
    /// Its flap (Eqs. 24-27), if it has one.
    pub flap: Option<Flap>,
    /// Normal force plus induced hull force per unit of the fin's lift scale (they share it), for
    /// evaluations that only need the sum.
    pub lift_unit: crate::terms::Wrench,
    /// The same fin when the tail leads (u_F < 0): mirrored loading, reference point and downwash.
    pub reverse: FinReverse,
}

/// A fin's normal-force and downwash terms for flow from the tail (docs/model.md, "Reverse flow").
#[derive(Debug, Clone)]
pub struct FinReverse {
    /// Normal force and axial drag with the tail leading.
    pub aero: FinAero,
    /// The induced force on the hull with the tail leading.
    pub downwash: DownwashGeometry,
    /// Normal plus induced hull force per unit lift scale, with the tail leading.
    pub lift_unit: crate::terms::Wrench,
}

/// A resolved vehicle: built once from a [`VehicleSpec`] by [`Model::new`], read through its
/// accessors, evaluated by [`Model::derivative`] and [`Model::terms`] (and their `_in` forms).
#[derive(Debug, Clone)]
pub struct Model {
    pub(crate) spec: VehicleSpec,
    pub(crate) hull: Hull,
    pub(crate) lamb: LambFactors,
    pub(crate) rho: f64,
    pub(crate) g: f64,
    pub(crate) wind_ned: Vector3<f64>,
    pub(crate) mass_kg: f64,
    /// CG relative to the CV (body frame).
    pub(crate) cg_m: Vector3<f64>,
    /// Inertia tensor about the CV.
    pub(crate) inertia_cv: Matrix3<f64>,
    /// Rigid-body mass matrix of Eq. (2), about the CV.
    pub(crate) mass_matrix: Matrix6<f64>,
    pub(crate) added_mass_hull: Matrix6<f64>,
    pub(crate) added_mass_fins: Matrix6<f64>,
    /// M_A = M_AH + M_AF (Eq. 7).
    pub(crate) added_mass: Matrix6<f64>,
    pub(crate) added_mass_blocks: Blocks,
    /// The added mass of the velocity coupling of Eq. (6): M_A (the paper's form) or M_AH
    /// (`fin_added_mass_coupling = "mass_matrix_only"`).
    pub(crate) coupling_added_mass: Matrix6<f64>,
    pub(crate) coupling_blocks: Blocks,
    /// M_A and the coupling's added mass per unit density (kg/m^3), for air of another density
    /// than the one the model was built for.
    pub(crate) added_mass_unit: Matrix6<f64>,
    pub(crate) coupling_unit: Matrix6<f64>,
    /// M + the coupling's added mass: without wind, the rigid-body inertial terms and the
    /// added-mass coupling are one Kirchhoff expression in it.
    pub(crate) total_mass: SplitMatrix6,
    /// (M + M_A)^-1 as applied on the derivative path.
    pub(crate) total_mass_inverse_op: SplitMatrix6,
    /// (M + M_A)^-1.
    pub(crate) total_mass_inverse: Matrix6<f64>,
    /// (M + M_A)^-1 at any density (None: solved afresh, for matrices it cannot factor).
    pub(crate) density_inverse: Option<DensityInverse>,
    pub(crate) crossflow: CrossflowGeometry,
    /// C_DH0 S_H (m^2).
    pub(crate) hull_axial_cd_area_m2: f64,
    pub(crate) fins: Vec<FinModel>,
    /// The fins in batches of FinBatch::LANES, each with its packed flow geometry if it has one.
    pub(crate) fin_batches: Vec<Option<FinBatch>>,
    /// Where air that is not uniform is sampled, in body axes (m from the CV): the middles of
    /// the crossflow region's panels, of the nose-leading and of the tail-leading construction,
    /// each followed by the first batch of fins' reference points; geometry only, so kept here.
    pub(crate) sample_points: [[Vector3<f64>; PANELS + FinBatch::LANES]; 2],
    /// The reference points of each batch of fins after the first (body axes, m from the CV).
    pub(crate) fin_points: Vec<[Vector3<f64>; FinBatch::LANES]>,
    pub(crate) thrusters: Vec<Thruster>,
    /// Whether any thruster depends on the state (airspeed table, fade, rudder drive, own
    /// vectoring): those are evaluated at every state, the plain ones kept in the cache.
    pub(crate) state_thrust: bool,
    pub(crate) drag_bodies: Vec<DragBody>,
    /// The `[[masses]]` components in the body frame (empty for a `[mass]` vehicle).
    pub(crate) mass_components: Vec<ComponentMass>,
    /// This model's identity (unique per `Model::new`), so a [`crate::ControlCache`] filled
    /// for another model is never reused for this one.
    pub(crate) id: u64,
    /// The air the vehicle file describes (fixed density or ISA).
    pub(crate) atmosphere: Atmosphere,
    /// The altitude (m) the density-dependent quantities and the gas were built for.
    pub(crate) altitude_m: f64,
    /// The lifting gas, with its state at `altitude_m` (the part of `mass_kg` it accounts for).
    pub(crate) gas: Option<GasModel>,
}

/// The lifting gas of a model and its state where the model was built: the gas and ballonet
/// air in the model's mass, from which a simulation's other altitudes differ.
#[derive(Debug, Clone, PartialEq)]
pub struct GasModel {
    /// The gas and ballonets.
    pub gas: Gas,
    /// Their state at the model's altitude.
    pub built: GasState,
}

impl GasModel {
    /// The change of the weight (N, at the CV and the ballonets' centroid) in air of another
    /// temperature (K), pressure (Pa) and density (kg/m^3) than the model's: the ballonet air
    /// blown out or taken in, and the gas vented above the pressure height.
    #[inline]
    pub fn weight_change(
        &self,
        temperature_k: f64,
        pressure_pa: f64,
        density_kg_m3: f64,
        g: f64,
        down: &Vector3<f64>,
    ) -> crate::terms::Wrench {
        let now = self.gas.state(temperature_k, pressure_pa, density_kg_m3);
        let air = (now.ballonet_air_kg - self.built.ballonet_air_kg) * g * down;
        let gas = (now.gas_mass_kg - self.built.gas_mass_kg) * g * down;
        crate::terms::Wrench {
            force: air + gas,
            moment: self.gas.ballonet_centroid_m.cross(&air),
        }
    }
}

/// The static balance at one altitude: buoyancy of the hull's displaced air against the weight
/// of the whole vehicle with its gas and ballonet air there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticBalance {
    /// The altitude (m).
    pub altitude_m: f64,
    /// The air there.
    pub air: AirState,
    /// Buoyancy rho g V_hull (N).
    pub buoyancy_n: f64,
    /// Mass with gas and ballonet air there (kg).
    pub mass_kg: f64,
    /// Weight m g (N).
    pub weight_n: f64,
    /// Heaviness, weight minus buoyancy (N): positive is heavy, negative is light (static lift).
    pub heaviness_n: f64,
    /// The gas there, if the vehicle has a `[gas]` block.
    pub gas: Option<GasState>,
}

/// Source of [`Model`] identities.
static NEXT_MODEL_ID: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);

/// A 6x6 matrix in u v w p q r order, applied as two 3x3 blocks when it does not couple the
/// longitudinal (u, w, q) and lateral (v, p, r) motions, as for any vehicle symmetric about its
/// x-z plane: half the multiplications on the derivative path.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SplitMatrix6 {
    pub(crate) full: Matrix6<f64>,
    /// (longitudinal, lateral) blocks, when every cross entry is exactly zero.
    split: Option<(Matrix3<f64>, Matrix3<f64>)>,
}

const LON: [usize; 3] = [0, 2, 4];
const LAT: [usize; 3] = [1, 3, 5];

impl SplitMatrix6 {
    pub fn new(full: Matrix6<f64>) -> Self {
        let decoupled = LON.iter().all(|&i| {
            LAT.iter()
                .all(|&j| full[(i, j)] == 0.0 && full[(j, i)] == 0.0)
        });
        let block = |ix: &[usize; 3]| Matrix3::from_fn(|r, c| full[(ix[r], ix[c])]);
        SplitMatrix6 {
            split: decoupled.then(|| (block(&LON), block(&LAT))),
            full,
        }
    }

    #[cfg(test)]
    pub fn is_split(&self) -> bool {
        self.split.is_some()
    }

    #[inline(always)]
    pub fn apply(&self, x: &Vector6<f64>) -> Vector6<f64> {
        match &self.split {
            Some((lon, lat)) => {
                let a = lon * Vector3::new(x[0], x[2], x[4]);
                let b = lat * Vector3::new(x[1], x[3], x[5]);
                Vector6::new(a[0], b[0], a[1], b[1], a[2], b[2])
            }
            None => self.full * x,
        }
    }

    /// The transpose applied.
    #[inline(always)]
    pub fn apply_transposed(&self, x: &Vector6<f64>) -> Vector6<f64> {
        match &self.split {
            Some((lon, lat)) => {
                let a = lon.tr_mul(&Vector3::new(x[0], x[2], x[4]));
                let b = lat.tr_mul(&Vector3::new(x[1], x[3], x[5]));
                Vector6::new(a[0], b[0], a[1], b[1], a[2], b[2])
            }
            None => self.full.tr_mul(x),
        }
    }
}

/// (M + ρ U)^-1 for any density ρ, with M the rigid-body mass matrix and U the added mass per
/// unit density, both symmetric and M positive definite: with M = L Lᵀ and
/// L⁻¹ U L⁻ᵀ = Q Λ Qᵀ, M + ρ U = L Q (I + ρ Λ) Qᵀ Lᵀ, so
/// (M + ρ U)^-1 = V diag(1 / (1 + ρ λ_i)) Vᵀ with V = L⁻ᵀ Q. Exact in ρ (no approximation):
/// the air of a standard atmosphere, whose density changes at every evaluation, costs two
/// matrix products and six divisions instead of an LU factorisation per evaluation. For a vehicle
/// whose matrices decouple the longitudinal and lateral motions the two 3x3 blocks are factored
/// apart, so the decoupling stays exact.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct DensityInverse {
    v: SplitMatrix6,
    lambda: Vector6<f64>,
}

/// V and Λ of [`DensityInverse`] for one block (None unless M is positive definite and the
/// results finite).
macro_rules! density_factor {
    ($m:expr, $u:expr) => {{
        let m = $m;
        let u = $u;
        m.cholesky().and_then(|ch| {
            let l = ch.l();
            let li = l.try_inverse()?;
            let c = &li * u * li.transpose();
            let eig = nalgebra::SymmetricEigen::new((&c + c.transpose()) * 0.5);
            let v = li.transpose() * eig.eigenvectors;
            (v.iter()
                .chain(eig.eigenvalues.iter())
                .all(|x| x.is_finite()))
            .then_some((v, eig.eigenvalues))
        })
    }};
}

impl DensityInverse {
    /// None unless M and U are symmetric, M is positive definite and the factors are finite.
    pub fn new(m: &Matrix6<f64>, u: &Matrix6<f64>) -> Option<DensityInverse> {
        if m != &m.transpose() || u != &u.transpose() {
            return None;
        }
        let (ms, us) = (SplitMatrix6::new(*m), SplitMatrix6::new(*u));
        if let (Some((m_lon, m_lat)), Some((u_lon, u_lat))) = (&ms.split, &us.split) {
            let (v_lon, l_lon) = density_factor!(*m_lon, u_lon)?;
            let (v_lat, l_lat) = density_factor!(*m_lat, u_lat)?;
            let mut v = Matrix6::zeros();
            let mut lambda = Vector6::zeros();
            for (r, (&i, &j)) in LON.iter().zip(&LAT).enumerate() {
                lambda[i] = l_lon[r];
                lambda[j] = l_lat[r];
                for (c, (&k, &n)) in LON.iter().zip(&LAT).enumerate() {
                    v[(i, k)] = v_lon[(r, c)];
                    v[(j, n)] = v_lat[(r, c)];
                }
            }
            let v = SplitMatrix6::new(v);
            return v.split.is_some().then_some(DensityInverse { v, lambda });
        }
        let (v, lambda) = density_factor!(*m, u)?;
        Some(DensityInverse {
            v: SplitMatrix6::new(v),
            lambda,
        })
    }

    /// (M + ρ U)^-1 x.
    #[inline]
    pub fn apply(&self, rho: f64, x: &Vector6<f64>) -> Vector6<f64> {
        let mut y = self.v.apply_transposed(x);
        for (y, l) in y.iter_mut().zip(self.lambda.iter()) {
            *y /= 1.0 + rho * l;
        }
        self.v.apply(&y)
    }
}

fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

use crate::mass::steiner;

/// The vehicle's mass properties in the body frame, from `[mass]` or `[[masses]]` (in the file's
/// datum), with the checks that need the hull's CV: the stations of the CG and of every component,
/// overflow, the moments' bound and positive definiteness.
struct ResolvedMass {
    total_kg: f64,
    cg_m: Vector3<f64>,
    inertia_cv_kg_m2: Matrix3<f64>,
    inertia_cg_kg_m2: Matrix3<f64>,
    components: Vec<ComponentMass>,
}

fn station_err(field: String, what: &str, x: f64, station: f64, hull: &Hull) -> SpecError {
    spec_err(
        field,
        format!(
            "{what} (x = {} m, station {} m from the nose) lies outside the hull's \
             length (stations 0..{} m, the CV at {:.3} m): the mass includes the \
             envelope and its gas, so the CG lies within the hull",
            show(x),
            show((station * 1e3).round() / 1e3),
            hull.length_m,
            hull.cv_from_nose_m
        ),
    )
}

/// Thrusters and drag bodies lie on or near the ship: within one hull diameter of its axis and of
/// its length (stations -D..L + D from the nose). A propeller may sit behind the stern or on an
/// outrigger, a gondola below the envelope, but a position a diameter beyond that is a typo (a
/// wrong datum, or millimetres for metres), and its lever arm would silently dominate the moments.
fn check_placements(spec: &VehicleSpec, hull: &Hull) -> Result<(), SpecError> {
    let d = spec.hull.max_diameter_m;
    let cv = hull.cv_from_nose_m;
    let items = spec
        .thrusters
        .iter()
        .enumerate()
        .map(|(i, t)| {
            (
                format!("thrusters[{i}].position_m"),
                "thruster",
                t.position_m,
            )
        })
        .chain(spec.drag_bodies.iter().enumerate().map(|(i, b)| {
            (
                format!("drag_bodies[{i}].position_m"),
                "drag body",
                b.position_m,
            )
        }));
    for (field, what, p) in items {
        let station = cv - spec.datum.position_to_cv(p, cv)[0];
        let radial = p[1].hypot(p[2]);
        if !(-d..=hull.length_m + d).contains(&station) || radial > d {
            return Err(spec_err(
                field,
                format!(
                    "the {what} lies at station {} m from the nose, {} m from the hull's axis: \
                     more than one hull diameter ({} m) beyond the hull (stations 0..{} m, the \
                     CV at {:.3} m); check the datum (`datum`) and the units (m)",
                    show((station * 1e3).round() / 1e3),
                    show((radial * 1e3).round() / 1e3),
                    show(d),
                    hull.length_m,
                    cv
                ),
            ));
        }
    }
    // In the body frame, whatever the datum: a rudder-driven thruster at the CV's station has no
    // lever arm for its side force.
    for (i, t) in spec.thrusters.iter().enumerate() {
        if t.command == crate::vehicle::ThrustCommand::Rudder
            && spec.datum.position_to_cv(t.position_m, cv)[0] == 0.0
        {
            return Err(spec_err(
                format!("thrusters[{i}].position_m[0]"),
                format!(
                    "a rudder-driven thruster at the CV's station ({cv:.3} m from the nose) gives \
                     no yaw moment; place it ahead of or behind the CV"
                ),
            ));
        }
    }
    Ok(())
}

/// The `[gas]` block in the body frame: the mixture's gas constant, the gas mass (given, or from
/// the ballonets' fill at its altitude), the envelope (at most the hull's volume) and the
/// ballonets' volume and centroid.
fn resolve_gas(
    gs: &crate::gas::GasSpec,
    spec: &VehicleSpec,
    hull: &Hull,
    atm: &Atmosphere,
) -> Result<Gas, SpecError> {
    let molar = match gs.gas {
        Some(crate::gas::LiftingGas::Helium) => crate::gas::M_HELIUM_KG_MOL,
        Some(crate::gas::LiftingGas::Hydrogen) => crate::gas::M_HYDROGEN_KG_MOL,
        None => gs.molar_mass_kg_mol.unwrap_or(0.0),
    };
    let r_gas = Gas::mixture_r(molar, gs.purity.unwrap_or(1.0));
    let envelope = gs.envelope_volume_m3.unwrap_or(hull.volume_m3);
    // The hull's profile is the outside of the envelope: 0.1 % allows a volume rounded from it.
    if envelope > hull.volume_m3 * 1.001 {
        return Err(spec_err(
            "gas.envelope_volume_m3",
            format!(
                "{} m^3 exceeds the hull's volume {:.1} m^3 (the envelope lies within the hull)",
                show(envelope),
                hull.volume_m3
            ),
        ));
    }
    let ballonets: f64 = gs.ballonets.iter().map(|b| b.volume_m3).sum();
    if ballonets >= envelope {
        return Err(spec_err(
            "gas.ballonets",
            format!(
                "their volume, {} m^3 in all, must be less than the envelope's {:.1} m^3",
                show(ballonets),
                envelope
            ),
        ));
    }
    let cv = hull.cv_from_nose_m;
    let mut centroid = Vector3::zeros();
    for (i, b) in gs.ballonets.iter().enumerate() {
        let p = Vector3::from(spec.datum.position_to_cv(b.position_m, cv));
        let station = cv - p.x;
        let r = (p.y * p.y + p.z * p.z).sqrt();
        if !(0.0..=hull.length_m).contains(&station) || r > 0.5 * spec.hull.max_diameter_m {
            return Err(spec_err(
                format!("gas.ballonets[{i}].position_m"),
                format!(
                    "({:.3}, {:.3}, {:.3}) m lies outside the hull's enclosing cylinder \
                     (stations 0..{} m, radius {} m): a ballonet is inside the envelope",
                    p.x,
                    p.y,
                    p.z,
                    hull.length_m,
                    0.5 * spec.hull.max_diameter_m
                ),
            ));
        }
        centroid += p * (b.volume_m3 / ballonets);
    }
    let mass = match (gs.mass_kg, gs.ballonet_fill) {
        (Some(m), _) => m,
        (None, fill) => {
            let h = gs.fill_altitude_m.unwrap_or(0.0);
            let a = atm.at(h).ok_or_else(|| {
                spec_err(
                    "gas.fill_altitude_m",
                    "the temperature offset makes the air colder than 0 K there",
                )
            })?;
            let v_gas = envelope - fill.unwrap_or(0.0) * ballonets;
            a.pressure_pa * v_gas / (r_gas * (a.temperature_k + gs.superheat_k))
        }
    };
    Ok(Gas {
        r_gas_j_kg_k: r_gas,
        mass_kg: mass,
        superheat_k: gs.superheat_k,
        envelope_volume_m3: envelope,
        ballonet_volume_m3: ballonets,
        ballonet_centroid_m: centroid,
    })
}

/// Add the gas (at the CV) and the ballonet air (at the ballonets' centroid) to the mass: point
/// masses (docs/model.md, "Lifting gas and ballonets", for why no inertia of their own).
fn add_gas_mass(mp: &mut ResolvedMass, gas: &Gas, st: &GasState) {
    let (mg, mb, rb) = (st.gas_mass_kg, st.ballonet_air_kg, gas.ballonet_centroid_m);
    let m = mp.total_kg + mg + mb;
    let cg = (mp.cg_m * mp.total_kg + rb * mb) / m;
    mp.inertia_cv_kg_m2 += steiner(mb, &rb);
    mp.inertia_cg_kg_m2 = mp.inertia_cv_kg_m2 - steiner(m, &cg);
    mp.total_kg = m;
    mp.cg_m = cg;
    if !mp.components.is_empty() {
        for (name, mass, pos) in [
            ("lifting gas", mg, Vector3::zeros()),
            ("ballonet air", mb, rb),
        ] {
            mp.components.push(ComponentMass {
                name: name.into(),
                mass_kg: mass,
                position_m: pos,
                inertia_kg_m2: Matrix3::zeros(),
            });
        }
    }
}

fn resolve_mass(spec: &VehicleSpec, hull: &Hull) -> Result<ResolvedMass, SpecError> {
    let (l, d) = (spec.hull.length_m, spec.hull.max_diameter_m);
    let cv = hull.cv_from_nose_m;
    let datum = spec.datum;
    // Field names for the checks on the whole: `mass.*`, or the components'.
    let (r, total_field, inertia_field, components) = match &spec.mass {
        Some(ms) => {
            // The CG's station along the hull (its distance from the axis is checked by
            // `validate`). The CV datum keeps today's arithmetic exactly.
            let (cg_station, x_written) = match datum {
                crate::vehicle::Datum::Cv => (cv - ms.cg_m[0], ms.cg_m[0]),
                crate::vehicle::Datum::Nose => (ms.cg_m[0], cv - ms.cg_m[0]),
            };
            if !(0.0..=l).contains(&cg_station) {
                return Err(station_err(
                    "mass.cg_m[0]".into(),
                    "the CG",
                    x_written,
                    cg_station,
                    hull,
                ));
            }
            let m = ms.total_kg;
            let cg = Vector3::from(datum.position_to_cv(ms.cg_m, cv));
            let j = datum.inertia_to_cv(&ms.inertia_kg_m2);
            let stated = massprops::tensor(j.ixx, j.iyy, j.izz, j.ixy, j.ixz, j.iyz);
            let inertia_cv = match ms.inertia_about {
                InertiaPoint::Cv => stated,
                InertiaPoint::Cg => stated + steiner(m, &cg),
            };
            let inertia_cg = match ms.inertia_about {
                InertiaPoint::Cv => stated - steiner(m, &cg),
                InertiaPoint::Cg => stated,
            };
            (
                ResolvedMass {
                    total_kg: m,
                    cg_m: cg,
                    inertia_cv_kg_m2: inertia_cv,
                    inertia_cg_kg_m2: inertia_cg,
                    components: Vec::new(),
                },
                "mass.total_kg".to_string(),
                "mass.inertia_kg_m2".to_string(),
                false,
            )
        }
        None => {
            let mut comps = Vec::with_capacity(spec.masses.len());
            for (i, c) in spec.masses.iter().enumerate() {
                let station = match datum {
                    crate::vehicle::Datum::Cv => cv - c.position_m[0],
                    crate::vehicle::Datum::Nose => c.position_m[0],
                };
                let pos = Vector3::from(datum.position_to_cv(c.position_m, cv));
                if !(0.0..=l).contains(&station) {
                    return Err(station_err(
                        format!("masses[{i}].position_m[0]"),
                        "the component",
                        pos.x,
                        station,
                        hull,
                    ));
                }
                let j = c
                    .inertia_kg_m2
                    .as_ref()
                    .map(|j| {
                        let j = datum.inertia_to_cv(j);
                        massprops::tensor(j.ixx, j.iyy, j.izz, j.ixy, j.ixz, j.iyz)
                    })
                    .unwrap_or_else(Matrix3::zeros);
                comps.push(ComponentMass {
                    name: c.name.clone(),
                    mass_kg: c.mass_kg,
                    position_m: pos,
                    inertia_kg_m2: j,
                });
            }
            // The heaviest component is the one to name when a sum overflows.
            let heaviest = (0..comps.len())
                .max_by(|&a, &b| comps[a].mass_kg.total_cmp(&comps[b].mass_kg))
                .unwrap_or(0);
            let p = massprops::combine(&comps);
            if p.total_kg.is_finite() && p.total_kg <= 0.0 {
                return Err(spec_err(
                    "masses",
                    "the components' total mass must be greater than zero",
                ));
            }
            // A gondola may hang below the hull, but the whole ship's CG lies within it (as
            // `mass.cg_m` must).
            let radial = p.cg_m.y.hypot(p.cg_m.z);
            if radial > 0.5 * d {
                return Err(spec_err(
                    "masses",
                    format!(
                        "the components' CG lies {} m from the hull's axis, outside the hull \
                         (largest radius {} m): the mass includes the envelope and its gas, so \
                         the CG lies within the hull",
                        show((radial * 1e3).round() / 1e3),
                        show(0.5 * d)
                    ),
                ));
            }
            (
                ResolvedMass {
                    total_kg: p.total_kg,
                    cg_m: p.cg_m,
                    inertia_cv_kg_m2: p.inertia_cv_kg_m2,
                    inertia_cg_kg_m2: p.inertia_cg_kg_m2,
                    components: comps,
                },
                format!("masses[{heaviest}].mass_kg"),
                "masses".to_string(),
                true,
            )
        }
    };
    let (m, cg) = (r.total_kg, r.cg_m);
    // m times the CG offset (the mass matrix's coupling) and m |cg|^2 (the parallel-axis
    // shift) must stay finite: the CG lies within the hull, so only the mass can overflow them.
    let coupling = m * cg.amax();
    if !(m.is_finite()
        && cg.iter().all(|v| v.is_finite())
        && coupling.is_finite()
        && (coupling * cg.amax()).is_finite())
    {
        return Err(spec_err(
            total_field,
            format!(
                "{} kg is far too large: with the CG {} m from the CV the mass matrix \
                 (m times the CG offset, and its square) overflows finite arithmetic",
                show(if components {
                    spec.masses.iter().map(|c| c.mass_kg).fold(0.0, f64::max)
                } else {
                    m
                }),
                show(cg.norm())
            ),
        ));
    }
    if !(r.inertia_cv_kg_m2.iter().chain(r.inertia_cg_kg_m2.iter())).all(|v| v.is_finite()) {
        return Err(spec_err(
            inertia_field,
            "far too large: the tensor moved between the CG and the CV overflows finite arithmetic",
        ));
    }
    // No body whose mass lies within the hull's extent of its CG has a moment above
    // m (L^2 + D^2), the whole mass at that distance (a real airship's are about 0.05 m L^2).
    let i_max = m * (l * l + d * d);
    for (k, name) in ["ixx", "iyy", "izz"].iter().enumerate() {
        let i_k = r.inertia_cg_kg_m2[(k, k)];
        if i_k > i_max {
            return Err(spec_err(
                if components {
                    "masses".to_string()
                } else {
                    format!("mass.inertia_kg_m2.{name}")
                },
                format!(
                    "far too large: {} kg m^2 about the CG exceeds m (L^2 + D^2) = {} kg m^2, \
                     the whole mass at the hull's length and diameter from the CG",
                    show(i_k),
                    show(i_max)
                ),
            ));
        }
    }
    // Scaled to its largest entry, so that huge (finite) components cannot overflow the
    // eigenvalue computation into NaN and slip through.
    let scale = r.inertia_cg_kg_m2.amax();
    let eig_min = (r.inertia_cg_kg_m2 / scale).symmetric_eigenvalues().min();
    if eig_min.is_nan() || eig_min <= 0.0 {
        return Err(spec_err(
            if components {
                "masses"
            } else {
                "mass.inertia_kg_m2"
            },
            if components {
                "the components' inertia about their CG is not positive definite (they all lie \
                 on one line and none has an inertia of its own: give the envelope's or the \
                 gas's inertia)"
            } else {
                "the inertia tensor about the CG is not positive definite"
            },
        ));
    }
    Ok(r)
}

fn spec_err(field: impl Into<String>, message: impl Into<String>) -> SpecError {
    SpecError {
        field: field.into(),
        message: message.into(),
    }
}

/// A fin whose geometry overflows: its chordwise table when it has one with huge values, otherwise
/// its span (the one fin size not bounded by the hull).
fn fin_size_err(spec: &VehicleSpec, i: usize) -> SpecError {
    let f = &spec.fins[i];
    match &f.chordwise {
        crate::vehicle::ChordwiseSpec::Table { dcp_dalpha, .. }
            if dcp_dalpha.iter().any(|v| v.abs() > 1e100) =>
        {
            spec_err(
                format!("fins[{i}].chordwise.dcp_dalpha"),
                "far too large: the fin's loading integral overflows finite arithmetic",
            )
        }
        _ => spec_err(
            format!("fins[{i}].span_m"),
            format!(
                "{} m is far too large: the fin's geometry integrals are non-finite (they \
                 overflow finite arithmetic)",
                show(f.span_m)
            ),
        ),
    }
}

/// Gains for the flaps whose file gives none (all three omitted), from the layout of those flaps
/// ([`crate::mixing`]): each flap's lift wrench per radian at small deflection.
fn derive_mixing(spec: &VehicleSpec, fins: &mut [FinModel], length_m: f64) {
    let derived: Vec<usize> = spec
        .fins
        .iter()
        .enumerate()
        .filter(|(_, f)| f.control.as_ref().is_some_and(|c| !c.has_explicit_gains()))
        .map(|(i, _)| i)
        .collect();
    if derived.is_empty() {
        return;
    }
    let columns: Vec<Vector6<f64>> = derived
        .iter()
        .filter_map(|&i| fins[i].flap.as_ref())
        .map(|fl| {
            let w = crate::terms::Wrench::at(
                fl.area_m2 * fl.cl_delta * fl.eta_d.at(0.0) * fl.normal,
                &fl.center_of_pressure_m,
            );
            Vector6::new(
                w.force.x, w.force.y, w.force.z, w.moment.x, w.moment.y, w.moment.z,
            )
        })
        .collect();
    let [e, r, a] = crate::mixing::derive(&columns, length_m);
    for (k, &i) in derived.iter().enumerate() {
        if let Some(fl) = fins[i].flap.as_mut() {
            fl.gains = SurfaceCommands {
                elevator: e[k],
                rudder: r[k],
                aileron: a[k],
            };
            fl.gains_derived = true;
        }
    }
}

impl Model {
    /// Validate a vehicle and precompute everything that depends only on its geometry, mass and
    /// air; the error names the field responsible.
    pub fn new(spec: &VehicleSpec) -> Result<Model, SpecError> {
        Model::build(spec, 0.0, None)
    }

    /// As [`Model::new`], at a geometric altitude (m): the density there (for ISA; a fixed
    /// density stays) and the gas's state there. Outside −5..51 km it is refused.
    pub fn new_at_altitude(spec: &VehicleSpec, altitude_m: f64) -> Result<Model, SpecError> {
        Model::build(spec, altitude_m, None)
    }

    fn build(
        spec: &VehicleSpec,
        altitude_m: f64,
        density_kg_m3: Option<f64>,
    ) -> Result<Model, SpecError> {
        spec.validate()?;
        let hull = Hull::new(
            spec.hull.length_m,
            spec.hull.max_diameter_m,
            &spec.hull.profile,
        );
        // Finite but absurd sizes overflow (or underflow) the hull's integrals: name the size.
        let (l, d) = (spec.hull.length_m, spec.hull.max_diameter_m);
        if hull.volume_m3.is_finite() && hull.volume_m3 <= 0.0 {
            return Err(spec_err(
                "hull.max_diameter_m",
                format!(
                    "a {} x {} m hull is far too small: its volume underflows to zero",
                    show(l),
                    show(d)
                ),
            ));
        }
        if ![
            hull.volume_m3,
            hull.cv_from_nose_m,
            hull.volume_second_moment_m5,
        ]
        .iter()
        .all(|v| v.is_finite())
        {
            return Err(spec_err(
                "hull.length_m",
                format!(
                    "a {} x {} m hull is far too large: its volume and moments are non-finite \
                     (they overflow finite arithmetic)",
                    show(l),
                    show(d)
                ),
            ));
        }
        let env = &spec.environment;
        let atmosphere = env.atmosphere();
        let air = atmosphere.at(altitude_m).ok_or_else(|| {
            spec_err(
                "altitude_m",
                format!(
                    "{} m is outside the standard atmosphere's range {MIN_ALTITUDE_M}..{MAX_ALTITUDE_M} m \
                     (or the temperature offset makes the air colder than 0 K there)",
                    show(altitude_m)
                ),
            )
        })?;
        let rho = density_kg_m3.unwrap_or(air.density_kg_m3);
        let lamb = factors::lamb(hull.fineness());
        let ae = &spec.aerodynamics;

        check_placements(spec, &hull)?;
        let mut mp = resolve_mass(spec, &hull)?;
        let gas = match &spec.gas {
            None => None,
            Some(gs) => {
                let gas = resolve_gas(gs, spec, &hull, &atmosphere)?;
                let built = gas.state(air.temperature_k, air.pressure_pa, air.density_kg_m3);
                add_gas_mass(&mut mp, &gas, &built);
                Some(GasModel { gas, built })
            }
        };
        let (m, cg, inertia_cv) = (mp.total_kg, mp.cg_m, mp.inertia_cv_kg_m2);
        let mut mass_matrix = Matrix6::zeros();
        mass_matrix
            .fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * m));
        mass_matrix
            .fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(-m * skew(&cg)));
        mass_matrix
            .fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&(m * skew(&cg)));
        mass_matrix
            .fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&inertia_cv);

        let mirrored = Hull::new(
            spec.hull.length_m,
            spec.hull.max_diameter_m,
            &spec.hull.profile.mirrored(),
        );
        let geoms: Vec<FinGeometry> = spec
            .fins
            .iter()
            .map(|f| FinGeometry::new(f, &hull))
            .collect();
        let added_mass_hull = added_mass::hull_matrix(&hull, &lamb, rho);
        let added_mass_fins =
            added_mass::fin_matrix(&geoms, &hull, rho, ae.fin_added_mass_efficiency);
        let added_mass = added_mass_hull + added_mass_fins;
        let unit_hull = added_mass::hull_matrix(&hull, &lamb, 1.0);
        let added_mass_unit =
            unit_hull + added_mass::fin_matrix(&geoms, &hull, 1.0, ae.fin_added_mass_efficiency);
        let coupling_unit = match ae.fin_added_mass_coupling {
            FinAddedMassCoupling::Paper => added_mass_unit,
            FinAddedMassCoupling::MassMatrixOnly => unit_hull,
        };
        for (i, g) in geoms.iter().enumerate() {
            if !(g.area_m2.is_finite() && g.int_0.is_finite()) {
                return Err(fin_size_err(spec, i));
            }
        }
        if !added_mass_fins.iter().all(|v| v.is_finite()) {
            // The largest fin, when it is absurd; otherwise the density.
            let big = (0..geoms.len())
                .max_by(|&a, &b| geoms[a].area_m2.total_cmp(&geoms[b].area_m2))
                .filter(|&i| geoms[i].area_m2 > 1e50);
            if let Some(i) = big {
                return Err(fin_size_err(spec, i));
            }
        }
        if !added_mass.iter().all(|v| v.is_finite()) {
            return Err(spec_err(
                "environment.air_density_kg_m3",
                format!(
                    "{} kg/m^3 is far too large: the added mass overflows finite arithmetic",
                    show(rho)
                ),
            ));
        }
        let coupling_added_mass = match ae.fin_added_mass_coupling {
            FinAddedMassCoupling::Paper => added_mass,
            FinAddedMassCoupling::MassMatrixOnly => added_mass_hull,
        };
        let total_mass_inverse = (mass_matrix + added_mass).try_inverse().ok_or(SpecError {
            field: "mass".into(),
            message: "the total mass matrix M + M_A is singular".into(),
        })?;

        let eta = ae
            .crossflow_eta
            .unwrap_or_else(|| factors::crossflow_eta(hull.fineness()));
        let crossflow =
            CrossflowGeometry::new(&hull, &mirrored, &lamb, eta, ae.crossflow_drag_coefficient);
        let hull_area = ae
            .hull_drag_area_m2
            .unwrap_or(hull.volume_m3.powf(2.0 / 3.0));
        let total_fin_area: f64 = geoms.iter().map(|g| g.area_m2).sum();
        let fin_ref_area = ae.fin_drag_area_m2.unwrap_or(total_fin_area);

        let mut downwash_cache: Vec<(String, DownwashGeometry)> = Vec::new();
        let fins: Vec<FinModel> = spec
            .fins
            .iter()
            .zip(geoms)
            .map(|(fs, geom)| {
                let kappa = fs.lift_slope_ratio.unwrap_or_else(|| {
                    factors::lift_slope_ratio(
                        geom.effective_aspect_ratio,
                        geom.half_chord_sweep_rad,
                    )
                });
                let flap = fs.control.as_ref().map(|c| {
                    let tau = factors::flap_tau(c.chord_ratio);
                    let k3d = factors::flap_k3d(tau, geom.effective_aspect_ratio);
                    let f = c.span_fraction;
                    // Flap-span factor K_b: the flapped share of the fin's area (1 for a
                    // full-span flap, exactly, so full-span flaps are unchanged).
                    let kb = factors::flap_span_factor(f, fs.tip_chord_m / fs.root_chord_m);
                    // The lift acts at mid-span of the flapped part, at its local chord.
                    let (s_mid, chord) = if f == 1.0 {
                        (0.5 * (geom.s_root_m + geom.s_tip_m), geom.mid_chord_m)
                    } else {
                        let s = geom.s_root_m + 0.5 * f * (geom.s_tip_m - geom.s_root_m);
                        (s, geom.chord(s))
                    };
                    let dcm = factors::flap_dcm_dcl(c.chord_ratio);
                    let station = geom.le_station(s_mid) + (0.25 - dcm) * chord;
                    Flap::new(
                        // Gains the file omits are derived below, from every fin's flap.
                        SurfaceCommands {
                            elevator: c.elevator_gain.unwrap_or(0.0),
                            rudder: c.rudder_gain.unwrap_or(0.0),
                            aileron: c.aileron_gain.unwrap_or(0.0),
                        },
                        c.max_deflection_deg.to_radians(),
                        kappa * geom.section_lift_slope * tau * k3d * kb,
                        tau,
                        k3d,
                        EtaDCurve::new(ae.flap_eta_d, c.chord_ratio),
                        // S_f/S_FA of Eq. (26): c_f/c over the flapped share K_b of the fin.
                        1.7 * c.chord_ratio.powf(1.38) * c.chord_ratio * kb,
                        geom.area_m2,
                        geom.normal,
                        Vector3::new(hull.x_of(station), 0.0, 0.0) + s_mid * geom.span_dir,
                    )
                });
                let share = if total_fin_area > 0.0 {
                    geom.area_m2 / total_fin_area
                } else {
                    0.0
                };
                // The downwash integral depends only on the planform and its station, not on the roll
                // angle: fins of a symmetric tail share it.
                let key = format!(
                    "{:?}",
                    (
                        fs.root_chord_m,
                        fs.tip_chord_m,
                        fs.span_m,
                        fs.root_le_station_m,
                        fs.le_sweep_deg,
                        &fs.chordwise
                    )
                );
                let downwash = match downwash_cache.iter().find(|(k, _)| *k == key) {
                    Some((_, d)) => *d,
                    None => {
                        let d = DownwashGeometry::new(&geom, &hull);
                        downwash_cache.push((key, d));
                        d
                    }
                };
                let axial_cd_area = ae.fin_axial_drag_coefficient * fin_ref_area * share;
                let stall = fs.stall_angle_deg.to_radians();
                let aero = FinAero::new(geom, kappa, stall, axial_cd_area);
                let rev_geom = FinGeometry::tail_leading(fs, &hull);
                let rev_downwash = DownwashGeometry::new(&rev_geom, &hull);
                let rev_aero = FinAero::new(rev_geom, kappa, stall, axial_cd_area);
                FinModel {
                    lift_unit: aero.normal_unit + downwash.unit(&aero),
                    aero,
                    downwash,
                    flap,
                    reverse: FinReverse {
                        lift_unit: rev_aero.normal_unit + rev_downwash.unit(&rev_aero),
                        aero: rev_aero,
                        downwash: rev_downwash,
                    },
                }
            })
            .collect();

        let mut fins = fins;
        derive_mixing(spec, &mut fins, l);

        let derived = [
            crossflow.forward.int_2r_x,
            crossflow.forward.int_ds_x,
            crossflow.reverse.int_2r_x,
            crossflow.reverse.int_ds_x,
        ];
        if !derived.iter().all(|v| v.is_finite()) {
            return Err(spec_err(
                "hull.length_m",
                format!(
                    "a {} x {} m hull is far too large: its crossflow integrals are non-finite \
                     (they overflow finite arithmetic)",
                    show(l),
                    show(d)
                ),
            ));
        }
        if let Some(i) = fins.iter().position(|f| {
            !(f.downwash.int_h_m2.is_finite()
                && f.reverse.downwash.int_h_m2.is_finite()
                && f.aero.geom.int_0.is_finite())
        }) {
            return Err(fin_size_err(spec, i));
        }
        if !total_mass_inverse.iter().all(|v| v.is_finite()) {
            return Err(spec_err(
                "mass",
                "the total mass matrix M + M_A has a non-finite inverse (a mass or inertia is far \
                 too large or too small for finite arithmetic)",
            ));
        }
        Ok(Model {
            id: NEXT_MODEL_ID.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
            spec: spec.clone(),
            lamb,
            rho,
            g: env.gravity_m_s2,
            wind_ned: Vector3::from(env.wind_ned_m_s),
            mass_kg: m,
            cg_m: cg,
            inertia_cv,
            mass_matrix,
            added_mass_hull,
            added_mass_fins,
            added_mass_blocks: Blocks::of(&added_mass),
            coupling_blocks: Blocks::of(&coupling_added_mass),
            total_mass: SplitMatrix6::new(mass_matrix + coupling_added_mass),
            coupling_added_mass,
            added_mass_unit,
            coupling_unit,
            total_mass_inverse_op: SplitMatrix6::new(total_mass_inverse),
            density_inverse: DensityInverse::new(&mass_matrix, &added_mass_unit),
            added_mass,
            total_mass_inverse,
            crossflow,
            hull_axial_cd_area_m2: ae.hull_axial_drag_coefficient * hull_area,
            fin_batches: fins
                .chunks(FinBatch::LANES)
                .map(|c| FinBatch::new(c.iter().map(|f| &f.aero)))
                .collect(),
            sample_points: [&crossflow.forward, &crossflow.reverse].map(|st| {
                let mut p = [Vector3::zeros(); PANELS + FinBatch::LANES];
                for (p, x) in p.iter_mut().zip(st.panels.x_m) {
                    p.x = x;
                }
                for (p, fin) in p[PANELS..].iter_mut().zip(&fins) {
                    *p = fin.aero.geom.reference_point_m;
                }
                p
            }),
            fin_points: fins
                .chunks(FinBatch::LANES)
                .skip(1)
                .map(|c| {
                    let mut p = [Vector3::zeros(); FinBatch::LANES];
                    for (p, fin) in p.iter_mut().zip(c) {
                        *p = fin.aero.geom.reference_point_m;
                    }
                    p
                })
                .collect(),
            fins,
            thrusters: spec
                .thrusters
                .iter()
                .map(|t| {
                    Thruster::new(&ThrusterSpec {
                        position_m: spec.datum.position_to_cv(t.position_m, hull.cv_from_nose_m),
                        ..t.clone()
                    })
                })
                .collect(),
            state_thrust: spec.thrusters.iter().any(|t| !Thruster::new(t).is_plain()),
            drag_bodies: spec
                .drag_bodies
                .iter()
                .map(|b| {
                    DragBody::new(&crate::vehicle::DragBodySpec {
                        position_m: spec.datum.position_to_cv(b.position_m, hull.cv_from_nose_m),
                        ..b.clone()
                    })
                })
                .collect(),
            mass_components: mp.components,
            hull,
            atmosphere,
            altitude_m,
            gas,
        })
    }

    /// The vehicle this model was built from (a copy: build a new model to change it).
    pub fn spec(&self) -> &VehicleSpec {
        &self.spec
    }
    /// The hull's geometry (profile, volume, CV).
    pub fn hull(&self) -> &Hull {
        &self.hull
    }
    /// Lamb's inertia factors k1, k2, k' at the hull's fineness.
    pub fn lamb(&self) -> &LambFactors {
        &self.lamb
    }
    /// The air density the density-dependent terms (M_A, M + M_A and its inverse, buoyancy) were
    /// built for (kg/m^3). [`Model::with_air_density`] rebuilds them for another.
    pub fn air_density_kg_m3(&self) -> f64 {
        self.rho
    }
    /// The vehicle file's air: its density and steady wind, the environment every evaluation
    /// that names none flies in.
    pub fn steady_air(&self) -> SteadyAir {
        SteadyAir {
            density_kg_m3: self.rho,
            wind_ned_m_s: self.wind_ned,
        }
    }
    /// Gravitational acceleration (m/s^2).
    pub fn gravity_m_s2(&self) -> f64 {
        self.g
    }
    /// The vehicle file's steady wind, velocity of the air in NED (m/s).
    pub fn wind_ned_m_s(&self) -> Vector3<f64> {
        self.wind_ned
    }
    /// Total mass including lifting gas and ballonet air (kg).
    pub fn mass_kg(&self) -> f64 {
        self.mass_kg
    }
    /// CG relative to the CV, body axes (m).
    pub fn cg_m(&self) -> Vector3<f64> {
        self.cg_m
    }
    /// Inertia tensor about the CV, body axes (kg m^2).
    pub fn inertia_cv(&self) -> &Matrix3<f64> {
        &self.inertia_cv
    }
    /// Rigid-body mass matrix M of Eq. (2), about the CV.
    pub fn mass_matrix(&self) -> &Matrix6<f64> {
        &self.mass_matrix
    }
    /// The hull's added mass M_AH (Eq. 7).
    pub fn added_mass_hull(&self) -> &Matrix6<f64> {
        &self.added_mass_hull
    }
    /// The fins' added mass M_AF (Eqs. 8-10).
    pub fn added_mass_fins(&self) -> &Matrix6<f64> {
        &self.added_mass_fins
    }
    /// M_A = M_AH + M_AF (Eq. 7).
    pub fn added_mass(&self) -> &Matrix6<f64> {
        &self.added_mass
    }
    /// The added mass the velocity coupling of Eq. (6) uses: M_A, or M_AH with
    /// `fin_added_mass_coupling = "mass_matrix_only"`.
    pub fn coupling_added_mass(&self) -> &Matrix6<f64> {
        &self.coupling_added_mass
    }
    /// M + the coupling's added mass.
    pub fn total_mass(&self) -> &Matrix6<f64> {
        &self.total_mass.full
    }
    /// (M + M_A)^-1.
    pub fn total_mass_inverse(&self) -> &Matrix6<f64> {
        &self.total_mass_inverse
    }
    /// The hull's crossflow integrals (Eqs. 11-15), forward and reverse flow.
    pub fn crossflow(&self) -> &CrossflowGeometry {
        &self.crossflow
    }
    /// C_DH0 S_H of the hull's axial drag (Eq. 23), m^2.
    pub fn hull_axial_cd_area_m2(&self) -> f64 {
        self.hull_axial_cd_area_m2
    }
    /// The fins, in file order.
    pub fn fins(&self) -> &[FinModel] {
        &self.fins
    }
    /// The thrusters, in file order (positions in the body frame, whatever the file's datum).
    pub fn thrusters(&self) -> &[Thruster] {
        &self.thrusters
    }
    /// The extra drag bodies (`[[drag_bodies]]`), in file order.
    pub fn drag_bodies(&self) -> &[DragBody] {
        &self.drag_bodies
    }
    /// The `[[masses]]` components in the body frame, in file order (empty for a `[mass]` file).
    pub fn mass_components(&self) -> &[ComponentMass] {
        &self.mass_components
    }
    /// Inertia tensor about the CG, body axes (kg m^2).
    pub fn inertia_cg(&self) -> Matrix3<f64> {
        self.inertia_cv - steiner(self.mass_kg, &self.cg_m)
    }
    /// A body-frame position measured from the nose: (station aft, y starboard, z up).
    pub fn from_nose(&self, p: &Vector3<f64>) -> Vector3<f64> {
        Vector3::from(crate::vehicle::cv_to_nose(
            [p.x, p.y, p.z],
            self.hull.cv_from_nose_m,
        ))
    }

    /// The same vehicle in air of another density: every density-dependent quantity (M_A, M + M_A
    /// and its inverse, the buoyancy) is rebuilt, not scaled after the fact.
    pub fn with_air_density(&self, air_density_kg_m3: f64) -> Result<Model, SpecError> {
        if self.atmosphere.is_fixed() {
            let mut spec = self.spec.clone();
            spec.environment.air_density_kg_m3 = Some(air_density_kg_m3);
            return Model::new(&spec);
        }
        Model::build(&self.spec, self.altitude_m, Some(air_density_kg_m3))
    }

    /// The same vehicle built at another altitude (m): the density there (ISA) and the gas's
    /// state there; a fixed density stays what it is.
    pub fn at_altitude(&self, altitude_m: f64) -> Result<Model, SpecError> {
        Model::build(&self.spec, altitude_m, None)
    }

    /// The altitude (m) this model was built for (0 unless [`Model::at_altitude`]).
    pub fn altitude_m(&self) -> f64 {
        self.altitude_m
    }

    /// The vehicle file's atmosphere.
    pub fn atmosphere(&self) -> &Atmosphere {
        &self.atmosphere
    }

    /// The lifting gas and its state at the model's altitude, if the vehicle has `[gas]`.
    pub fn gas(&self) -> Option<&GasModel> {
        self.gas.as_ref()
    }

    /// The environment a simulation of this vehicle flies in: [`Model::steady_air`] for a fixed
    /// density, the standard atmosphere by altitude (with the steady wind) for ISA.
    pub fn standard_air(&self) -> StandardAir {
        StandardAir {
            atmosphere: self.atmosphere,
            wind_ned_m_s: self.wind_ned,
        }
    }

    /// Buoyancy, weight and heaviness at an altitude (m), the gas's state there included; `None`
    /// outside the atmosphere's range. For a fixed density this is the same at every altitude.
    pub fn static_balance(&self, altitude_m: f64) -> Option<StaticBalance> {
        let air = self.atmosphere.at(altitude_m)?;
        let (mass, gas) = match &self.gas {
            None => (self.mass_kg, None),
            Some(gm) => {
                let st = gm
                    .gas
                    .state(air.temperature_k, air.pressure_pa, air.density_kg_m3);
                // The model's mass holds the gas and ballonet air at its own altitude.
                let fixed = self.mass_kg - gm.built.gas_mass_kg - gm.built.ballonet_air_kg;
                (fixed + st.gas_mass_kg + st.ballonet_air_kg, Some(st))
            }
        };
        let buoyancy = air.density_kg_m3 * self.g * self.hull.volume_m3;
        let weight = mass * self.g;
        Some(StaticBalance {
            altitude_m,
            air,
            buoyancy_n: buoyancy,
            mass_kg: mass,
            weight_n: weight,
            heaviness_n: weight - buoyancy,
            gas,
        })
    }

    /// Mass of the displaced air (kg).
    pub fn displaced_air_kg(&self) -> f64 {
        self.rho * self.hull.volume_m3
    }

    /// Reference area volume^(2/3) and length volume^(1/3) of the aerodynamic coefficients.
    pub fn reference_area_m2(&self) -> f64 {
        self.hull.volume_m3.powf(2.0 / 3.0)
    }
    /// Reference length volume^(1/3) (m).
    pub fn reference_length_m(&self) -> f64 {
        self.hull.volume_m3.cbrt()
    }
}

#[cfg(test)]
mod tests {
    //! The derivative path's internal fast forms against their plain definitions.
    use super::*;
    use crate::eom::{Inputs, State};
    use crate::terms::fin_normal::FinFlow;
    use crate::terms::AirMotion;

    fn spec_of(name: &str) -> VehicleSpec {
        let text = match name {
            "skyship500" => include_str!("../../../vehicles/skyship500.toml"),
            "lotte" => include_str!("../../../vehicles/lotte.toml"),
            _ => include_str!("../../../vehicles/ellipsoid.toml"),
        };
        toml::from_str(text).expect("shipped vehicle parses")
    }
    fn skyship_spec() -> VehicleSpec {
        spec_of("skyship500")
    }
    fn model(name: &str) -> Model {
        Model::new(&spec_of(name)).unwrap()
    }
    fn skyship() -> Model {
        model("skyship500")
    }
    fn air(v: [f64; 3], w: [f64; 3]) -> AirMotion {
        AirMotion {
            v_air: Vector3::from(v),
            omega: Vector3::from(w),
        }
    }

    #[test]
    fn symmetric_vehicles_have_exactly_decoupled_mass_matrices() {
        // A vehicle symmetric about its x-z plane cannot couple longitudinal (u, w, q) and lateral
        // (v, p, r) accelerations. With fin normals exact at right angles the zeros are exact, and the
        // derivative path applies M + M_A and its inverse as two 3x3 blocks.
        for m in [skyship(), model("lotte"), model("ellipsoid")] {
            assert!(m.total_mass.is_split(), "{}", m.spec.name);
            assert!(m.total_mass_inverse_op.is_split(), "{}", m.spec.name);
        }
        // The split product equals the full one; an asymmetric matrix is not split.
        let m = skyship();
        let x = nalgebra::Vector6::new(1.0, -2.0, 3.0, -0.5, 0.25, 0.7);
        let full = m.total_mass_inverse * x;
        assert!((m.total_mass_inverse_op.apply(&x) - full).norm() <= 1e-15 * full.norm());
        let mut a = m.total_mass.full;
        a[(0, 1)] = 1.0;
        let op = SplitMatrix6::new(a);
        assert!(!op.is_split());
        assert_eq!(op.apply(&x), a * x);
        // A CG off the plane of symmetry couples them.
        let mut spec = skyship_spec();
        spec.mass.as_mut().unwrap().cg_m[1] = 0.3;
        assert!(!Model::new(&spec).unwrap().total_mass.is_split());
    }

    #[test]
    fn batched_fin_flows_match_the_per_fin_flow() {
        // The derivative path computes the fins' flows four at a time (packed SSE2 on x86-64). They must
        // equal FinAero::flow: u, v_n and q0 to rounding of the regrouped dot product, alpha to a few
        // ulps (the clamp acts on the tangent, not the angle), over forward, reverse, hover, stalled and
        // zero-incidence flows (speed with them); and the packed lanes must equal the scalar reference bit for bit.
        let m = skyship();
        let batch = m.fin_batches[0]
            .as_ref()
            .expect("Skyship fins stall at 25 deg: batched");
        assert_eq!(batch.len, 4);
        let cases = [
            ([12.0, 0.4, -0.3], [0.01, -0.02, 0.03]),
            ([-4.0, 1.5, 2.0], [0.0, 0.05, -0.1]),
            ([0.0, 0.0, 0.0], [0.0, 0.0, 0.0]),
            ([0.0, 0.0, 0.5], [0.0, 0.0, 0.0]),
            ([3.0, -9.0, 12.0], [0.2, -0.3, 0.1]),
            ([25.0, 0.0, 0.0], [0.0, 0.0, 0.0]),
            ([1e-12, 1e-14, -1e-13], [1e-15, 0.0, 0.0]),
        ];
        for (v, w) in cases {
            let a = air(v, w);
            let flows = batch.flows(1.225, &a);
            for (i, fin) in m.fins.iter().enumerate() {
                let want = fin.aero.flow(1.225, &a);
                let got = flows[i];
                let tol = 1e-15 * (1.0 + want.u.abs() + want.v_n.abs());
                assert!((got.u - want.u).abs() <= tol && (got.v_n - want.v_n).abs() <= tol);
                assert!((got.q0 - want.q0).abs() <= 1e-14 * (1.0 + want.q0));
                assert!((got.speed - want.speed).abs() <= 1e-15 * (1.0 + want.speed));
                assert!(
                    (got.speed * got.speed * 0.5 * 1.225 - got.q0).abs() <= 1e-13 * (1.0 + got.q0)
                );
                assert!(
                    (got.alpha - want.alpha).abs() <= 4.0 * f64::EPSILON,
                    "{v:?} {w:?} fin {i}"
                );
            }
            #[cfg(target_arch = "x86_64")]
            assert_eq!(batch.lanes_sse2(&a), batch.lanes_scalar(&a));
        }
        let mut spec = skyship_spec();
        spec.fins[1].stall_angle_deg = 40.0;
        assert!(Model::new(&spec).unwrap().fin_batches[0].is_none());
    }

    #[test]
    fn batched_fin_flows_in_air_that_differs_from_fin_to_fin_equal_the_per_fin_flow_bit_for_bit() {
        // Air that is not uniform gives each fin its own density and wind; the packed flows must
        // then be exactly FinAero::flow's, so that a flight in turbulence is what it was when the
        // fins were evaluated one at a time. Cases: forward, reverse, hover, stalled both ways,
        // zero incidence, u = 0 (stalled by the comparison, not by a division), tiny and NaN.
        let m = skyship();
        let batch = m.fin_batches[0].as_ref().expect("batched");
        let lanes = [
            [
                [12.0, 0.4, -0.3],
                [12.5, -1.4, 2.3],
                [11.0, 3.0, 0.1],
                [13.0, 0.0, -6.0],
            ],
            [
                [-4.0, 1.5, 2.0],
                [-4.0, 0.0, 0.0],
                [0.0, 0.0, 0.5],
                [0.0, 0.0, 0.0],
            ],
            [
                [3.0, -9.0, 12.0],
                [25.0, 0.0, 0.0],
                [1e-12, 1e-14, -1e-13],
                [f64::NAN, 1.0, 0.0],
            ],
            [
                [0.0, 2.0, -2.0],
                [5.0, -30.0, 30.0],
                [-5.0, 30.0, -30.0],
                [1.0, f64::NAN, 0.0],
            ],
        ];
        let omegas = [[0.01, -0.02, 0.03], [0.0, 0.0, 0.0], [0.2, -0.3, 0.1]];
        // Bits, with every NaN as one (which operand's payload an operation passes on is not
        // the arithmetic's).
        let bits = |f: &FinFlow| {
            [f.u, f.v_n, f.q0, f.speed, f.alpha].map(|x| if x.is_nan() { 1 } else { x.to_bits() })
        };
        for v in lanes {
            for w in omegas {
                let each: [(f64, AirMotion); FinBatch::LANES] =
                    std::array::from_fn(|i| (1.0 + 0.1 * i as f64, air(v[i], w)));
                let rho = each.map(|e| e.0);
                let v_air: [[f64; FinBatch::LANES]; 3] =
                    std::array::from_fn(|k| each.map(|e| e.1.v_air[k]));
                let omega = each[0].1.omega;
                let got = batch.flows_each(&rho, &v_air, &omega);
                assert_eq!(
                    got.map(|f| bits(&f)),
                    batch
                        .flows_each_scalar(&rho, &v_air, &omega)
                        .map(|f| bits(&f))
                );
                for (i, fin) in m.fins.iter().enumerate() {
                    let want = fin.aero.flow(each[i].0, &each[i].1);
                    assert_eq!(bits(&got[i]), bits(&want), "{v:?} {w:?} fin {i}");
                }
            }
        }
    }

    #[test]
    fn the_density_factored_inverse_solves_m_plus_rho_u_at_any_density() {
        // (M + rho U)^-1 x through V diag(1/(1 + rho lambda)) V^T against an LU solve of
        // M + rho U itself (nalgebra's, with partial pivoting) and against the residual, from the
        // ISA's density at 20 km (0.089 kg/m^3) to twice sea level's. The two are the same
        // inverse computed by two routes: they differ by rounding, of order cond(M + rho U) eps;
        // they show at most 6e-15 relative here, and 1e-13 leaves a factor 15 over that.
        for m in [skyship(), model("lotte"), model("ellipsoid")] {
            let d = m
                .density_inverse
                .as_ref()
                .expect("symmetric, positive definite");
            assert!(d.v.is_split(), "{}: decoupling kept exact", m.spec.name);
            for rho in [0.089, 0.3, 0.7364, 1.0, 1.225, 1.5, 2.45] {
                let a = m.mass_matrix + m.added_mass_unit * rho;
                for x in [
                    nalgebra::Vector6::new(1.0, -2.0, 3.0, -0.5, 0.25, 0.7),
                    nalgebra::Vector6::new(5e3, 0.0, -2e4, 0.0, 3e5, 0.0),
                    nalgebra::Vector6::new(0.0, 7e2, 0.0, -4e4, 0.0, 9e4),
                ] {
                    let got = d.apply(rho, &x);
                    let want = m.solve_mass_lu(rho, &x);
                    let e = (got - want).norm() / want.norm();
                    let r = (a * got - x).norm() / x.norm();
                    assert!(
                        e <= 1e-13 && r <= 1e-13,
                        "{} rho {rho}: {e:e} {r:e}",
                        m.spec.name
                    );
                }
            }
        }
        // At the model's own density the derivative keeps the precomputed inverse (bit for bit as
        // before); elsewhere it takes this one.
        let m = skyship();
        let s = State {
            velocity_m_s: Vector3::new(12.0, 0.3, 0.5),
            omega_rad_s: Vector3::new(0.01, 0.02, -0.01),
            ..State::rest()
        };
        let u = Inputs::default();
        let air = |rho| SteadyAir {
            density_kg_m3: rho,
            wind_ned_m_s: Vector3::zeros(),
        };
        let w = m.total_wrench(&s, &u).to_vector();
        assert_eq!(
            m.accelerations_in(&air(m.rho), 0.0, &s, &u),
            m.total_mass_inverse_op.apply(&w)
        );
        let mut wr = crate::terms::Wrench::ZERO;
        m.evaluate_in(&air(0.9), 0.0, &s, &u, &mut wr);
        assert_eq!(
            m.accelerations_in(&air(0.9), 0.0, &s, &u),
            m.density_inverse
                .as_ref()
                .unwrap()
                .apply(0.9, &wr.to_vector())
        );
    }
}
