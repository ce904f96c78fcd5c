//! Viscous crossflow on the hull, Eqs. (11)-(15) (Hopkins' method).
//!
//! Aft of eps0 = 0.378 L + 0.527 eps1 the potential-flow normal force (already inside the Munk terms
//! of Eq. 6) is removed and a viscous crossflow force put in its place. q0 and gamma come from the
//! local velocity (u_V, v_V, w_V) at eps0.
//!
//! When the tail leads (u < 0) the construction is mirrored: eps0 is measured from the tail on the
//! hull turned end for end, and the crossflow acts on the part of the hull downstream of it, so a
//! fore-aft symmetric hull gives F_z(180 - alpha) = F_z(alpha) and M_y(180 - alpha) = -M_y(alpha).
//!
//! The products the equations need are written without gamma or the direction cosines
//! v_V/sqrt(v_V^2 + w_V^2), which are undefined at zero crossflow:
//! q0 sin 2 gamma = rho u_V c and q0 sin^2 gamma = rho c^2 / 2, with c = sqrt(v_V^2 + w_V^2), so
//! F_yV = -F_NV v_V / c = -(-rho u_V (k2 - k1) B + rho c eta C_DC A / 2) v_V, and likewise for the
//! rest. Every result is finite and continuous, at hover and at zero crossflow included.

use super::{AirMotion, Wrench};
use crate::factors::LambFactors;
use crate::hull::Hull;
use crate::quad;
use nalgebra::Vector3;

/// The stations and integrals of Eqs. (11) and (14) for one direction of the axial flow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrossflowStations {
    /// eps0, the station where the crossflow construction starts (m from the nose).
    pub eps0_m: f64,
    /// Body x of eps0 (m, positive forward of the CV): where the local velocity u_V, v_V, w_V is
    /// taken.
    pub x0_m: f64,
    /// B = int dS/deps deps (m^2) over the part of the hull downstream of eps0.
    pub int_ds: f64,
    /// B_x = int dS/deps x deps (m^3), x body x, over the same part.
    pub int_ds_x: f64,
    /// A = int 2R deps (m^2), the planform area of the same part.
    pub int_2r: f64,
    /// A_x = int 2R x deps (m^3), x body x, over the same part.
    pub int_2r_x: f64,
    /// The same region cut into [`PANELS`] equal panels, for air that is not uniform.
    pub panels: CrossflowPanels,
}

/// Number of panels the crossflow region is cut into when the wind differs along the hull.
pub const PANELS: usize = 4;

/// The crossflow region in equal panels: each panel's share of B, B_x, A, A_x (summing to the
/// whole, on the same quadrature nodes) and the body x of its middle, where the wind is sampled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrossflowPanels {
    /// Body x of each panel's middle (m).
    pub x_m: [f64; PANELS],
    /// Each panel's int dS/deps deps (m^2).
    pub int_ds: [f64; PANELS],
    /// Each panel's int dS/deps x deps (m^3).
    pub int_ds_x: [f64; PANELS],
    /// Each panel's int 2R deps (m^2).
    pub int_2r: [f64; PANELS],
    /// Each panel's int 2R x deps (m^3).
    pub int_2r_x: [f64; PANELS],
}

impl CrossflowStations {
    /// Hopkins' construction with the nose leading: eps0 = 0.378 L + 0.527 eps1, integrals from
    /// eps0 to the tail.
    fn nose_leading(hull: &Hull) -> Self {
        let l = hull.length_m;
        let eps0 = (0.378 * l + 0.527 * hull.eps1_m).min(l);
        let n = 400;
        let h = (l - eps0) / PANELS as f64;
        let ends = |j: usize| (eps0 + j as f64 * h, eps0 + (j + 1) as f64 * h);
        let k = n / PANELS;
        let panels = CrossflowPanels {
            x_m: std::array::from_fn(|j| hull.x_of(eps0 + (j as f64 + 0.5) * h)),
            int_ds: std::array::from_fn(|j| hull.area(ends(j).1) - hull.area(ends(j).0)),
            int_ds_x: std::array::from_fn(|j| {
                quad::integrate(ends(j).0, ends(j).1, k, |e| {
                    hull.area_slope(e) * hull.x_of(e)
                })
            }),
            int_2r: std::array::from_fn(|j| {
                quad::integrate(ends(j).0, ends(j).1, k, |e| 2.0 * hull.radius(e))
            }),
            int_2r_x: std::array::from_fn(|j| {
                quad::integrate(ends(j).0, ends(j).1, k, |e| {
                    2.0 * hull.radius(e) * hull.x_of(e)
                })
            }),
        };
        CrossflowStations {
            panels,
            eps0_m: eps0,
            x0_m: hull.x_of(eps0),
            int_ds: hull.area(l) - hull.area(eps0),
            int_ds_x: quad::integrate(eps0, l, n, |e| hull.area_slope(e) * hull.x_of(e)),
            int_2r: quad::integrate(eps0, l, n, |e| 2.0 * hull.radius(e)),
            int_2r_x: quad::integrate(eps0, l, n, |e| 2.0 * hull.radius(e) * hull.x_of(e)),
        }
    }

    /// The same construction with the tail leading (u < 0), built on the hull mirrored end for end
    /// (its eps1 and eps0 measured from the tail) and mapped back to this hull's frame. Under the
    /// mirror x -> -x and dS/deps -> -dS/deps, so per unit length the loading keeps its form and only
    /// the region changes: int dS/deps -> -int', int dS/deps x -> int', int 2R -> int', int 2R x -> -int'.
    fn tail_leading(mirrored: &Hull) -> Self {
        let m = Self::nose_leading(mirrored);
        CrossflowStations {
            eps0_m: mirrored.length_m - m.eps0_m,
            x0_m: -m.x0_m,
            int_ds: -m.int_ds,
            int_ds_x: m.int_ds_x,
            int_2r: m.int_2r,
            int_2r_x: -m.int_2r_x,
            panels: CrossflowPanels {
                x_m: m.panels.x_m.map(|x| -x),
                int_ds: m.panels.int_ds.map(|v| -v),
                int_ds_x: m.panels.int_ds_x,
                int_2r: m.panels.int_2r,
                int_2r_x: m.panels.int_2r_x.map(|v| -v),
            },
        }
    }
}

/// Geometry-only parts of Eqs. (11) and (14), for both directions of the axial flow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrossflowGeometry {
    /// The nose-leading construction (u >= 0), the paper's.
    pub forward: CrossflowStations,
    /// The tail-leading construction (u < 0): the mirror image of the paper's.
    pub reverse: CrossflowStations,
    /// k2 - k1 of Lamb's factors (Eq. 8) at the hull's fineness ratio: the potential-flow part
    /// of Eq. (11).
    pub k2_minus_k1: f64,
    /// Crossflow efficiency eta (Fig. 6), Jorgensen's at the hull's L/D unless overridden.
    pub eta: f64,
    /// Crossflow drag coefficient C_DC of a circular cylinder section (Eq. 11), from the vehicle
    /// file (1.2 subcritical).
    pub cdc: f64,
}

impl CrossflowGeometry {
    /// `mirrored` is the same hull turned end for end ([`ProfileSpec::mirrored`](crate::hull::ProfileSpec::mirrored)).
    pub fn new(hull: &Hull, mirrored: &Hull, lamb: &LambFactors, eta: f64, cdc: f64) -> Self {
        CrossflowGeometry {
            forward: CrossflowStations::nose_leading(hull),
            reverse: CrossflowStations::tail_leading(mirrored),
            k2_minus_k1: lamb.k2 - lamb.k1,
            eta,
            cdc,
        }
    }

    /// eps0 of the paper's (nose-leading) construction, m from the nose.
    pub fn eps0_m(&self) -> f64 {
        self.forward.eps0_m
    }

    /// The full term (both parts of Eq. 11 and Eq. 14).
    #[inline]
    pub fn eval(&self, rho: f64, air: &AirMotion) -> Wrench {
        let (a, b) = self.parts(rho, air);
        a + b
    }

    /// The construction the axial flow picks: the paper's for u >= 0, the mirrored one for u < 0.
    #[inline]
    pub fn stations(&self, air: &AirMotion) -> &CrossflowStations {
        self.stations_for(air.v_air.x < 0.0)
    }

    /// The tail-leading construction if `reverse`, else the paper's.
    #[inline]
    pub fn stations_for(&self, reverse: bool) -> &CrossflowStations {
        if reverse {
            &self.reverse
        } else {
            &self.forward
        }
    }

    /// The full term in air that differs along the hull: the crossflow region in [`PANELS`]
    /// panels, each with its own density and wind. `wind_change_body[j]` is the wind at panel j
    /// minus the wind at the CV (body axes): the panel's local velocity is the paper's velocity
    /// at eps0 less that change (the rotation's part stays the one at eps0, as in Eq. 12), so
    /// with the same wind everywhere the panels sum to [`CrossflowGeometry::eval`].
    #[inline(always)]
    pub fn eval_panels(
        &self,
        rho: &[f64; PANELS],
        wind_change_body: &[Vector3<f64>; PANELS],
        air: &AirMotion,
    ) -> Wrench {
        let st = self.stations(air);
        let vl = air.at(&Vector3::new(st.x0_m, 0.0, 0.0));
        let p = &st.panels;
        let mut f = Vector3::zeros();
        let mut m = Vector3::zeros();
        for j in 0..PANELS {
            let v_loc = vl - wind_change_body[j];
            let (u, v, w) = (v_loc.x, v_loc.y, v_loc.z);
            let c = (v * v + w * w).sqrt();
            let r = rho[j];
            let pot = -r * u * self.k2_minus_k1;
            let visc = 0.5 * r * c * self.eta * self.cdc;
            let fk = pot * p.int_ds[j] + visc * p.int_2r[j];
            let mk = pot * p.int_ds_x[j] + visc * p.int_2r_x[j];
            f.y -= fk * v;
            f.z -= fk * w;
            m.y += mk * w;
            m.z -= mk * v;
        }
        Wrench {
            force: f,
            moment: m,
        }
    }

    /// (potential-flow removal, viscous crossflow) parts, separately. The axial velocity is the
    /// same at every point of the centreline, so its sign picks the construction; at u = 0 (pure
    /// crossflow) the paper's is used.
    #[inline]
    pub fn parts(&self, rho: f64, air: &AirMotion) -> (Wrench, Wrench) {
        let st = self.stations(air);
        let vl = air.at(&Vector3::new(st.x0_m, 0.0, 0.0));
        let (u, v, w) = (vl.x, vl.y, vl.z);
        let c = (v * v + w * w).sqrt();
        // First term of Eq. (11)/(14) over c, and second term over c.
        let pot_f = -rho * u * self.k2_minus_k1 * st.int_ds;
        let pot_m = -rho * u * self.k2_minus_k1 * st.int_ds_x;
        let visc = 0.5 * rho * c * self.eta * self.cdc;
        let potential = Wrench {
            force: Vector3::new(0.0, -pot_f * v, -pot_f * w),
            moment: Vector3::new(0.0, pot_m * w, -pot_m * v),
        };
        let viscous = Wrench {
            force: Vector3::new(0.0, -visc * st.int_2r * v, -visc * st.int_2r * w),
            moment: Vector3::new(0.0, visc * st.int_2r_x * w, -visc * st.int_2r_x * v),
        };
        (potential, viscous)
    }
}
