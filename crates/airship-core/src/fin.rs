//! Fin planform geometry and the geometry-only integrals of Eqs. (10), (20) and (22).
//!
//! A fin is a flat trapezoid in the plane through the centreline at roll angle Phi_F. In that plane
//! `s` is the distance from the centreline; the root chord sits at s = R_root (the hull radius at the
//! root chord's mid-station) and the tip at R_root + span. Unit vectors (body frame):
//! span direction e_s = (0, sin Phi_F, cos Phi_F), normal n = (0, cos Phi_F, -sin Phi_F)
//! (Eq. 19: F_y = F_NF cos Phi_F, F_z = -F_NF sin Phi_F).

use crate::factors;
use crate::hull::Hull;
use crate::quad;
use crate::vehicle::{ChordwiseSpec, FinSpec};
use nalgebra::Vector3;
use std::f64::consts::PI;

/// Chordwise quadrature: points xi (chord fraction) with weights W that already include
/// dDeltaCp/dalpha, so sum(W) is the section lift slope C_l_alpha (per rad).
fn chordwise_points(spec: &ChordwiseSpec) -> Vec<(f64, f64)> {
    match spec {
        ChordwiseSpec::FlatPlate => {
            // xi = (1 - cos th)/2 removes the 1/sqrt(xi) leading-edge singularity:
            // 4 sqrt((1-xi)/xi) dxi = 2 (1 + cos th) dth.
            quad::points(0.0, PI, 8)
                .into_iter()
                .map(|(th, w)| (0.5 * (1.0 - th.cos()), 2.0 * (1.0 + th.cos()) * w))
                .collect()
        }
        ChordwiseSpec::Table {
            x_over_c,
            dcp_dalpha,
        } => quad::points(x_over_c[0], x_over_c[x_over_c.len() - 1], 16)
            .into_iter()
            .map(|(xi, w)| (xi, factors::interp_clamped(x_over_c, dcp_dalpha, xi) * w))
            .collect(),
    }
}

/// Spanwise quadrature panels (5 points each).
const SPAN_PANELS: usize = 8;

/// One fin's planform and its geometry-only integrals, computed once at load: a flat trapezoid in
/// the plane through the centreline at roll angle Phi_F (Eqs. 16-22). Stations are distances from
/// the nose (eps); points are in body axes, m from the CV.
#[derive(Debug, Clone)]
pub struct FinGeometry {
    /// The fin's name from the vehicle file.
    pub name: String,
    /// Roll position Phi_F (rad) from the body's downward z axis towards starboard: 0 lower,
    /// pi/2 starboard, pi upper, 3 pi/2 port.
    pub roll_angle_rad: f64,
    /// Unit normal n = (0, cos Phi_F, -sin Phi_F), body axes: the direction of a positive normal
    /// force F_NF (Eq. 19) and of a positive flap's force.
    pub normal: Vector3<f64>,
    /// Unit span direction e_s = (0, sin Phi_F, cos Phi_F), body axes, from root to tip.
    pub span_dir: Vector3<f64>,
    /// Root distance from the centreline, R_root: the hull radius at the root chord's
    /// mid-station (m).
    pub s_root_m: f64,
    /// Tip distance from the centreline, R_root + span (m).
    pub s_tip_m: f64,
    /// Station of the root chord's leading edge (m from the nose).
    pub root_le_station_m: f64,
    tan_le_sweep: f64,
    /// Root chord (m).
    pub root_chord_m: f64,
    /// Tip chord (m).
    pub tip_chord_m: f64,
    /// Exposed planform area (root + tip chord) span / 2 (m^2).
    pub area_m2: f64,
    /// Exposed panel reflected in the hull surface: 2 span^2 / area.
    pub effective_aspect_ratio: f64,
    /// Sweep of the half-chord line (rad, positive with the tip further aft), used in Eq. (17).
    pub half_chord_sweep_rad: f64,
    /// Section lift slope int dDeltaCp/dalpha dxi (2 pi for the flat plate).
    pub section_lift_slope: f64,
    /// Quarter-chord point at mid-span (body frame, m from the CV): where alpha_F is taken (Eq. 18).
    pub reference_point_m: Vector3<f64>,
    /// Chord at mid-span (m).
    pub mid_chord_m: f64,
    /// Eq. (20) integral I0 of dDeltaCp/dalpha (1 + R^2/s^2) over the planform (m^2).
    pub int_0: f64,
    /// The same integral weighted by body x, I_x (m^3): the pitch/yaw moment arm of the normal
    /// force about the CV.
    pub int_x: f64,
    /// The same integral weighted by s, I_s (m^3): the roll moment arm of the normal force.
    pub int_s: f64,
    /// First station covered by the fin (m from the nose; the leading edge at root or tip).
    pub station_start_m: f64,
    /// Last station covered by the fin (m from the nose; the trailing edge at root or tip).
    pub station_end_m: f64,
    /// Quadrature of the planform: (station, s, weight incl. chord, dDeltaCp/dalpha and (1+R^2/s^2)).
    planform: Vec<(f64, f64, f64)>,
    /// Whether this is the geometry seen by a flow from the tail (u < 0): the chordwise loading is
    /// mirrored (the trailing edge leads), the reference point is a quarter chord from the trailing
    /// edge, and the downwash trails towards the nose.
    pub tail_leads: bool,
}

/// (sin, cos) of an angle in degrees, exact at multiples of 90 and with exactly mirrored values in
/// every quadrant, so that symmetric tails give exactly symmetric (decoupled) matrices.
pub fn sin_cos_deg(deg: f64) -> (f64, f64) {
    let d = deg.rem_euclid(360.0);
    let quadrant = (d / 90.0).floor();
    let rest = d - 90.0 * quadrant;
    let (s, c) = if rest == 0.0 {
        (0.0, 1.0)
    } else {
        rest.to_radians().sin_cos()
    };
    match quadrant as i32 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

impl FinGeometry {
    /// The fin as the paper describes it, for flow from the nose.
    pub fn new(spec: &FinSpec, hull: &Hull) -> FinGeometry {
        Self::build(spec, hull, false)
    }

    /// The same fin for flow from the tail (u < 0): the mirror image of the paper's construction.
    pub fn tail_leading(spec: &FinSpec, hull: &Hull) -> FinGeometry {
        Self::build(spec, hull, true)
    }

    fn build(spec: &FinSpec, hull: &Hull, tail_leads: bool) -> FinGeometry {
        let phi = spec.roll_angle_deg.to_radians();
        let (sin_phi, cos_phi) = sin_cos_deg(spec.roll_angle_deg);
        let normal = Vector3::new(0.0, cos_phi, -sin_phi);
        let span_dir = Vector3::new(0.0, sin_phi, cos_phi);
        let s_root = hull.radius(spec.root_le_station_m + 0.5 * spec.root_chord_m);
        let s_tip = s_root + spec.span_m;
        let tan_le = spec.le_sweep_deg.to_radians().tan();
        let area = 0.5 * (spec.root_chord_m + spec.tip_chord_m) * spec.span_m;
        let aspect = 2.0 * spec.span_m * spec.span_m / area;
        let half_chord_sweep =
            (tan_le + (spec.tip_chord_m - spec.root_chord_m) / (2.0 * spec.span_m)).atan();
        let mut chord_pts = chordwise_points(&spec.chordwise);
        if tail_leads {
            for p in &mut chord_pts {
                p.0 = 1.0 - p.0;
            }
        }
        let section_lift_slope: f64 = chord_pts.iter().map(|p| p.1).sum();
        let tip_le = spec.root_le_station_m + spec.span_m * tan_le;
        let mut g = FinGeometry {
            name: spec.name.clone(),
            roll_angle_rad: phi,
            normal,
            span_dir,
            s_root_m: s_root,
            s_tip_m: s_tip,
            root_le_station_m: spec.root_le_station_m,
            tan_le_sweep: tan_le,
            root_chord_m: spec.root_chord_m,
            tip_chord_m: spec.tip_chord_m,
            area_m2: area,
            effective_aspect_ratio: aspect,
            half_chord_sweep_rad: half_chord_sweep,
            section_lift_slope,
            reference_point_m: Vector3::zeros(),
            mid_chord_m: 0.0,
            int_0: 0.0,
            int_x: 0.0,
            int_s: 0.0,
            station_start_m: spec.root_le_station_m.min(tip_le),
            station_end_m: (spec.root_le_station_m + spec.root_chord_m)
                .max(tip_le + spec.tip_chord_m),
            planform: Vec::new(),
            tail_leads,
        };
        let s_mid = 0.5 * (s_root + s_tip);
        g.mid_chord_m = g.chord(s_mid);
        let qc = if tail_leads { 0.75 } else { 0.25 };
        let qc_station = g.le_station(s_mid) + qc * g.mid_chord_m;
        g.reference_point_m = Vector3::new(hull.x_of(qc_station), 0.0, 0.0) + s_mid * span_dir;
        for (s, ws) in quad::points(s_root, s_tip, SPAN_PANELS) {
            let c = g.chord(s);
            let interference = 1.0 + s_root * s_root / (s * s);
            for &(xi, wc) in &chord_pts {
                let station = g.le_station(s) + xi * c;
                g.planform.push((station, s, ws * wc * c * interference));
            }
        }
        for &(station, s, w) in &g.planform {
            g.int_0 += w;
            g.int_x += w * hull.x_of(station);
            g.int_s += w * s;
        }
        g
    }

    /// Leading-edge station at distance s from the centreline.
    pub fn le_station(&self, s: f64) -> f64 {
        self.root_le_station_m + (s - self.s_root_m) * self.tan_le_sweep
    }

    /// Local chord at distance s from the centreline.
    pub fn chord(&self, s: f64) -> f64 {
        let t = (s - self.s_root_m) / (self.s_tip_m - self.s_root_m);
        self.root_chord_m + t * (self.tip_chord_m - self.root_chord_m)
    }

    /// Largest s covered by the fin at a station, if any (the local semispan b of Eq. 9).
    pub fn local_semispan(&self, station: f64) -> Option<f64> {
        // le(s) <= station and le(s) + c(s) >= station are linear in s: intersect with [root, tip].
        let (mut lo, mut hi) = (self.s_root_m, self.s_tip_m);
        let span = self.s_tip_m - self.s_root_m;
        let dc = (self.tip_chord_m - self.root_chord_m) / span;
        // a + b (s - s_root) <= 0
        let mut clip = |a: f64, b: f64| {
            if b.abs() < 1e-12 {
                if a > 0.0 {
                    hi = lo - 1.0;
                }
            } else if b > 0.0 {
                hi = hi.min(self.s_root_m - a / b);
            } else {
                lo = lo.max(self.s_root_m - a / b);
            }
        };
        clip(self.root_le_station_m - station, self.tan_le_sweep);
        clip(
            station - self.root_le_station_m - self.root_chord_m,
            -(self.tan_le_sweep + dc),
        );
        (hi >= lo && lo <= self.s_root_m + 1e-9).then_some(hi)
    }

    /// Eq. (22) kernel integral g(eps) of this fin at a centreline station: the downwash there is
    /// V (C_L_alpha/C_l_alpha) alpha_F g along the fin's lift direction. See docs/model.md for the
    /// derivation (a horseshoe vortex per planform element). Distances are measured downstream:
    /// aft for the paper's geometry, forward when the tail leads.
    pub fn downwash_kernel(&self, station: f64) -> f64 {
        let dir = if self.tail_leads { -1.0 } else { 1.0 };
        self.planform
            .iter()
            .map(|&(st, s, w)| w * downwash_element(dir * (station - st), s))
            .sum()
    }

    /// The plate formed by the fin pair through the hull, (tip-to-tip span B, mean chord c) in m,
    /// on which the added-mass efficiency eta_f of Eq. (10) is based.
    pub fn added_mass_plate(&self) -> (f64, f64) {
        let mean_chord = self.area_m2 / (self.s_tip_m - self.s_root_m);
        (2.0 * self.s_tip_m, mean_chord)
    }
}

/// Downwash at the centreline, per unit bound-vortex strength of a planform element
/// (1/(8 pi d (d - Delta))) with Delta the distance of the point aft of the element and
/// d = sqrt(Delta^2 + s^2), written in the form that does not cancel far downstream:
/// (1 + Delta/d) / (8 pi s^2).
pub fn downwash_element(delta_aft: f64, s: f64) -> f64 {
    let d = (delta_aft * delta_aft + s * s).sqrt();
    (1.0 + delta_aft / d) / (8.0 * PI * s * s)
}

#[cfg(test)]
mod sin_cos_deg_tests {
    use super::sin_cos_deg;

    #[test]
    fn exact_at_right_angles_and_mirrored_between_quadrants() {
        assert_eq!(sin_cos_deg(0.0), (0.0, 1.0));
        assert_eq!(sin_cos_deg(90.0), (1.0, -0.0));
        assert_eq!(sin_cos_deg(180.0).0, -0.0);
        assert_eq!(sin_cos_deg(270.0), (-1.0, 0.0));
        assert_eq!(sin_cos_deg(-90.0), (-1.0, 0.0));
        let (s, c) = sin_cos_deg(45.0);
        assert_eq!(sin_cos_deg(135.0), (c, -s));
        assert_eq!(sin_cos_deg(225.0), (-s, -c));
        assert_eq!(sin_cos_deg(315.0), (-c, s));
        for d in [-400.0, -33.0, 12.5, 100.0, 719.0] {
            let (s, c) = sin_cos_deg(d);
            let r: f64 = f64::to_radians(d);
            assert!(
                (s - r.sin()).abs() < 1e-15 && (c - r.cos()).abs() < 1e-15,
                "{d}"
            );
        }
    }
}
