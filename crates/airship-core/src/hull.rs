//! Hull geometry: the radius profile R(eps) and everything derived from it (volume, CV, S, dS/deps,
//! eps1, displaced-air inertia). `eps` is the distance from the nose along the centreline (m).

use crate::quad;
use serde::{Deserialize, Serialize};

/// How the hull radius varies along its length.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ProfileSpec {
    /// Ellipsoid of revolution with the hull's length and maximum diameter.
    Ellipsoid,
    /// Radius table: stations as a fraction of length (0 = nose, 1 = tail, increasing) and radius as
    /// a fraction of the maximum radius. Interpolated by a monotone cubic (Fritsch-Carlson PCHIP),
    /// so it is smooth (C1) and does not overshoot between points.
    Table {
        /// Stations eps/L: at least 3, strictly increasing, from exactly 0 (nose) to 1 (tail).
        x_over_l: Vec<f64>,
        /// Local radius R/R_max at each station, in [0, 1] with largest value 1.
        r_over_rmax: Vec<f64>,
    },
}

#[derive(Debug, Clone)]
enum Profile {
    Ellipsoid,
    Table(Pchip),
}

/// Monotone piecewise-cubic Hermite interpolant (Fritsch & Carlson 1980).
#[derive(Debug, Clone)]
pub struct Pchip {
    x: Vec<f64>,
    y: Vec<f64>,
    d: Vec<f64>,
}

impl Pchip {
    /// Interpolant through the points (x\[i\], y\[i\]); x strictly increasing, at least two points.
    /// Node slopes by Fritsch-Carlson (harmonic mean, zero at local extrema).
    pub fn new(x: &[f64], y: &[f64]) -> Self {
        let n = x.len();
        let h: Vec<f64> = (0..n - 1).map(|i| x[i + 1] - x[i]).collect();
        let delta: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
        let mut d = vec![0.0; n];
        if n == 2 {
            d[0] = delta[0];
            d[1] = delta[0];
        } else {
            for i in 1..n - 1 {
                if delta[i - 1] * delta[i] > 0.0 {
                    let w1 = 2.0 * h[i] + h[i - 1];
                    let w2 = h[i] + 2.0 * h[i - 1];
                    d[i] = (w1 + w2) / (w1 / delta[i - 1] + w2 / delta[i]);
                }
            }
            d[0] = end_slope(h[0], h[1], delta[0], delta[1]);
            d[n - 1] = end_slope(h[n - 2], h[n - 3], delta[n - 2], delta[n - 3]);
        }
        Pchip {
            x: x.to_vec(),
            y: y.to_vec(),
            d,
        }
    }

    fn segment(&self, t: f64) -> usize {
        let n = self.x.len();
        (self.x.partition_point(|&v| v <= t).max(1) - 1).min(n - 2)
    }

    /// Value and first derivative at t (clamped to the table).
    pub fn eval(&self, t: f64) -> (f64, f64) {
        let t = t.clamp(self.x[0], self.x[self.x.len() - 1]);
        let i = self.segment(t);
        let h = self.x[i + 1] - self.x[i];
        let s = (t - self.x[i]) / h;
        let (y0, y1, d0, d1) = (self.y[i], self.y[i + 1], self.d[i], self.d[i + 1]);
        let h00 = (1.0 + 2.0 * s) * (1.0 - s) * (1.0 - s);
        let h10 = s * (1.0 - s) * (1.0 - s);
        let h01 = s * s * (3.0 - 2.0 * s);
        let h11 = s * s * (s - 1.0);
        let v = h00 * y0 + h10 * h * d0 + h01 * y1 + h11 * h * d1;
        let dh00 = 6.0 * s * s - 6.0 * s;
        let dh10 = 3.0 * s * s - 4.0 * s + 1.0;
        let dh01 = -6.0 * s * s + 6.0 * s;
        let dh11 = 3.0 * s * s - 2.0 * s;
        let dv = (dh00 * y0 + dh01 * y1) / h + dh10 * d0 + dh11 * d1;
        (v, dv)
    }
}

fn end_slope(h0: f64, h1: f64, del0: f64, del1: f64) -> f64 {
    let d = ((2.0 * h0 + h1) * del0 - h0 * del1) / (h0 + h1);
    if d.signum() != del0.signum() {
        0.0
    } else if del0.signum() != del1.signum() && d.abs() > 3.0 * del0.abs() {
        3.0 * del0
    } else {
        d
    }
}

/// Panels used for every hull integral (5 Gauss points each).
const HULL_PANELS: usize = 400;

impl ProfileSpec {
    /// The same profile turned end for end (tail first).
    pub fn mirrored(&self) -> ProfileSpec {
        match self {
            ProfileSpec::Ellipsoid => ProfileSpec::Ellipsoid,
            ProfileSpec::Table {
                x_over_l,
                r_over_rmax,
            } => ProfileSpec::Table {
                x_over_l: x_over_l.iter().rev().map(|x| 1.0 - x).collect(),
                r_over_rmax: r_over_rmax.iter().rev().copied().collect(),
            },
        }
    }
}

/// Resolved hull: the profile plus its geometry-only integrals.
#[derive(Debug, Clone)]
pub struct Hull {
    /// Overall length L, nose to tail along the centreline (m).
    pub length_m: f64,
    /// Maximum diameter D = 2 R_max (m).
    pub max_diameter_m: f64,
    profile: Profile,
    /// Enclosed volume V = int S deps of the actual profile (m^3).
    pub volume_m3: f64,
    /// Centre of volume, distance from the nose (eps_m of the paper: the body frame sits here).
    pub cv_from_nose_m: f64,
    /// Station of the most negative dS/deps (Eq. 11's eps1).
    pub eps1_m: f64,
    /// Second moment of volume about the transverse axis through the CV: int S (x^2 + R^2/4) deps
    /// (m^5); times rho it is the paper's I'.
    pub volume_second_moment_m5: f64,
}

impl Hull {
    /// Build from validated inputs (see `vehicle::validate`).
    pub fn new(length_m: f64, max_diameter_m: f64, spec: &ProfileSpec) -> Hull {
        let profile = match spec {
            ProfileSpec::Ellipsoid => Profile::Ellipsoid,
            ProfileSpec::Table {
                x_over_l,
                r_over_rmax,
            } => Profile::Table(Pchip::new(x_over_l, r_over_rmax)),
        };
        let mut hull = Hull {
            length_m,
            max_diameter_m,
            profile,
            volume_m3: 0.0,
            cv_from_nose_m: 0.0,
            eps1_m: 0.0,
            volume_second_moment_m5: 0.0,
        };
        let l = length_m;
        hull.volume_m3 = quad::integrate(0.0, l, HULL_PANELS, |e| hull.area(e));
        hull.cv_from_nose_m =
            quad::integrate(0.0, l, HULL_PANELS, |e| e * hull.area(e)) / hull.volume_m3;
        let cv = hull.cv_from_nose_m;
        hull.volume_second_moment_m5 = quad::integrate(0.0, l, HULL_PANELS, |e| {
            let r = hull.radius(e);
            hull.area(e) * ((cv - e).powi(2) + 0.25 * r * r)
        });
        // eps1: the most negative dS/deps on a grid of 4000 intervals (resolution L/4000).
        let n = 4000;
        let mut best = (0usize, f64::INFINITY);
        for i in 0..=n {
            let v = hull.area_slope(l * i as f64 / n as f64);
            if v < best.1 {
                best = (i, v);
            }
        }
        hull.eps1_m = l * best.0 as f64 / n as f64;
        hull
    }

    /// Local radius R(eps) (m); zero outside the hull.
    pub fn radius(&self, eps: f64) -> f64 {
        if !(0.0..=self.length_m).contains(&eps) {
            return 0.0;
        }
        let b = 0.5 * self.max_diameter_m;
        match &self.profile {
            Profile::Ellipsoid => {
                let t = 2.0 * eps / self.length_m - 1.0;
                b * (1.0 - t * t).max(0.0).sqrt()
            }
            Profile::Table(p) => b * p.eval(eps / self.length_m).0.max(0.0),
        }
    }

    /// Cross-section area S(eps) = pi R^2 (m^2).
    pub fn area(&self, eps: f64) -> f64 {
        let r = self.radius(eps);
        std::f64::consts::PI * r * r
    }

    /// dS/deps (m), analytic for both profile kinds.
    pub fn area_slope(&self, eps: f64) -> f64 {
        if !(0.0..=self.length_m).contains(&eps) {
            return 0.0;
        }
        let b = 0.5 * self.max_diameter_m;
        let pi = std::f64::consts::PI;
        match &self.profile {
            Profile::Ellipsoid => {
                let t = 2.0 * eps / self.length_m - 1.0;
                -pi * b * b * 2.0 * t * 2.0 / self.length_m
            }
            Profile::Table(p) => {
                let (r, dr) = p.eval(eps / self.length_m);
                2.0 * pi * b * b * r.max(0.0) * dr / self.length_m
            }
        }
    }

    /// Fineness ratio L/D.
    pub fn fineness(&self) -> f64 {
        self.length_m / self.max_diameter_m
    }

    /// Body-frame x (forward from the CV) of a station eps.
    pub fn x_of(&self, eps: f64) -> f64 {
        self.cv_from_nose_m - eps
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn ellipsoid_volume_cv_and_inertia_match_closed_form() {
        // Closed forms for an ellipsoid of revolution, semi-axes a = L/2, b = D/2:
        // V = 4/3 pi a b^2, CV at L/2, int S (x^2 + R^2/4) = V (a^2 + b^2)/5.
        let h = Hull::new(52.0, 14.0, &ProfileSpec::Ellipsoid);
        let (a, b) = (26.0_f64, 7.0_f64);
        let v = 4.0 / 3.0 * PI * a * b * b;
        assert!((h.volume_m3 - v).abs() / v < 1e-9);
        assert!((h.cv_from_nose_m - 26.0).abs() < 1e-9);
        let i = v * (a * a + b * b) / 5.0;
        assert!((h.volume_second_moment_m5 - i).abs() / i < 1e-9);
        // dS/deps = -4 pi b^2 t / L is most negative at the tail.
        assert!((h.eps1_m - 52.0).abs() < 1e-9);
    }

    #[test]
    fn table_of_an_ellipse_reproduces_the_ellipsoid() {
        // A dense table of the exact ellipse: PCHIP must recover the volume to < 0.1 %.
        let n = 201;
        let xs: Vec<f64> = (0..n).map(|i| i as f64 / (n - 1) as f64).collect();
        let rs: Vec<f64> = xs
            .iter()
            .map(|x| (1.0 - (2.0 * x - 1.0_f64).powi(2)).sqrt())
            .collect();
        let t = Hull::new(
            16.0,
            4.0,
            &ProfileSpec::Table {
                x_over_l: xs,
                r_over_rmax: rs,
            },
        );
        let e = Hull::new(16.0, 4.0, &ProfileSpec::Ellipsoid);
        assert!((t.volume_m3 - e.volume_m3).abs() / e.volume_m3 < 1e-3);
        assert!((t.cv_from_nose_m - 8.0).abs() < 1e-3);
    }

    #[test]
    fn pchip_is_monotone_and_interpolates() {
        let p = Pchip::new(&[0.0, 1.0, 2.0, 3.0], &[0.0, 1.0, 1.0, 0.0]);
        assert!((p.eval(1.0).0 - 1.0).abs() < 1e-15);
        for i in 0..=100 {
            let v = p.eval(1.0 + i as f64 / 100.0).0;
            assert!(v <= 1.0 + 1e-12, "overshoot {v}");
        }
    }
}
