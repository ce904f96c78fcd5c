//! Normal force on the hull induced by the fins' downwash, Eqs. (21)-(22).
//!
//! Each fin's loading is a sheet of horseshoe vortices (docs/model.md derives the kernel): at a
//! centreline station eps the fin induces an air velocity along its lift direction of
//! w_d = V (C_La/C_la) alpha_F g(eps), g(eps) = int int dDeltaCp/dalpha (1 + R^2/s^2) K ds dx_F,
//! K = 1 / (8 pi d (d - (eps - eps_F))), the paper's Eq. (22) with stations measured aft.
//! Eq. (21) loads the hull with rho V S dw_d/deps per unit length along the same direction. All the
//! geometry goes into two numbers per fin (integrated by parts, S = 0 at nose and tail):
//! I_H = int S g' = -int g S' deps and I_Hx = int S x g' = -int g (S' x - S) deps,
//! so the force is -2 q0 (C_La/C_la) alpha_F I_H n and the moment -2 q0 (C_La/C_la) alpha_F I_Hx e_s.

use super::fin_normal::{FinAero, FinFlow};
use super::Wrench;
use crate::fin::FinGeometry;
use crate::hull::Hull;
use crate::quad;

/// The geometry of one fin's induced hull force (Eqs. 21-22), reduced to two integrals at load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DownwashGeometry {
    /// I_H = -int g S' deps (m^2): the induced force is 2 I_H c n, c the fin's lift scale.
    pub int_h_m2: f64,
    /// I_Hx = -int g (S' x - S) deps (m^3), x body x of the station: the induced moment about
    /// the CV is 2 I_Hx c e_s.
    pub int_hx_m3: f64,
}

impl DownwashGeometry {
    /// Integrates Eq. (22)'s kernel along the hull for this fin (Gauss quadrature, nose to tail).
    /// For a tail-leading geometry ([`FinGeometry::tail_leading`]) Eq. (21)'s derivative is taken
    /// downstream, towards the nose, which flips the sign of both integrals.
    pub fn new(fin: &FinGeometry, hull: &Hull) -> Self {
        let (mut ih, mut ihx) = (0.0, 0.0);
        for (eps, w) in quad::points(0.0, hull.length_m, 120) {
            let g = fin.downwash_kernel(eps);
            let ds = hull.area_slope(eps);
            let x = hull.x_of(eps);
            ih -= w * g * ds;
            ihx -= w * g * (ds * x - hull.area(eps));
        }
        let dir = if fin.tail_leads { -1.0 } else { 1.0 };
        DownwashGeometry {
            int_h_m2: dir * ih,
            int_hx_m3: dir * ihx,
        }
    }

    /// The induced wrench per unit of the fin's scale c = -q0 (C_La/C_la) alpha_F.
    pub fn unit(&self, fin: &FinAero) -> Wrench {
        Wrench {
            force: (2.0 * self.int_h_m2) * fin.geom.normal,
            moment: (2.0 * self.int_hx_m3) * fin.geom.span_dir,
        }
    }

    /// The force and moment about the CV this fin's downwash induces on the hull (Eq. 21), body
    /// axes, for the fin's flow `f`.
    pub fn eval(&self, fin: &FinAero, f: &FinFlow) -> Wrench {
        self.unit(fin) * fin.lift_scale(f)
    }
}
