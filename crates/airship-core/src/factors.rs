//! Empirical and closed-form factors used by the force terms.
//!
//! Every curve of the paper (Figs. 2, 4, 5, 6, 10, 11) is here, each with its source. The digitised
//! tables live in `data/*.csv` (each with its published source in its header)
//! and are compiled into the library. Lamb's factors (Fig. 2) use their closed form.
//!
//! All lookups here are geometry-only and run once when a model is built, except
//! [`EtaDCurve`] which is resampled onto a uniform grid so the per-step lookup is an index.

use serde::{Deserialize, Serialize};

/// Parse a numeric CSV (comment lines start with `#`, one header line). Empty cells become NaN.
fn parse_csv(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .filter(|l| !l.trim_start().starts_with('#') && !l.trim().is_empty())
        .skip(1)
        .map(|l| {
            l.split(',')
                .map(|c| c.trim().parse::<f64>().unwrap_or(f64::NAN))
                .collect()
        })
        .collect()
}

/// Piecewise-linear interpolation in a sorted table, clamped at both ends.
pub fn interp_clamped(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    if x <= xs[0] {
        return ys[0];
    }
    let n = xs.len();
    if x >= xs[n - 1] {
        return ys[n - 1];
    }
    let i = xs.partition_point(|&v| v <= x) - 1;
    let t = (x - xs[i]) / (xs[i + 1] - xs[i]);
    ys[i] + t * (ys[i + 1] - ys[i])
}

fn columns(text: &str) -> (Vec<f64>, Vec<f64>) {
    let rows = parse_csv(text);
    (
        rows.iter().map(|r| r[0]).collect(),
        rows.iter().map(|r| r[1]).collect(),
    )
}

/// A two-column table parsed once, on first use.
type Table = std::sync::OnceLock<(Vec<f64>, Vec<f64>)>;

fn table<'a>(cell: &'a Table, text: &str) -> &'a (Vec<f64>, Vec<f64>) {
    cell.get_or_init(|| columns(text))
}

/// Lamb's added-mass factors of a prolate spheroid (the paper's Fig. 2, Eq. 8).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LambFactors {
    /// axial, k1
    pub k1: f64,
    /// transverse, k2
    pub k2: f64,
    /// rotation about a transverse axis, k'
    pub k_prime: f64,
}

/// Closed form of Lamb's k1, k2, k' for fineness ratio L/D >= 1 (Lamb, Hydrodynamics sec. 373).
/// At L/D = 1 (sphere) the limit k1 = k2 = 1/2, k' = 0 is returned.
pub fn lamb(fineness: f64) -> LambFactors {
    let e2 = 1.0 - 1.0 / (fineness * fineness);
    if e2 < 1e-6 {
        return LambFactors {
            k1: 0.5,
            k2: 0.5,
            k_prime: 0.0,
        };
    }
    let e = e2.sqrt();
    let l = 0.5 * ((1.0 + e) / (1.0 - e)).ln();
    let alpha0 = 2.0 * (1.0 - e2) / (e2 * e) * (l - e);
    let beta0 = 1.0 / e2 - (1.0 - e2) / (e2 * e) * l;
    let k1 = alpha0 / (2.0 - alpha0);
    let k2 = beta0 / (2.0 - beta0);
    let d = beta0 - alpha0;
    let k_prime = e2 * e2 * d / ((2.0 - e2) * (2.0 * e2 - (2.0 - e2) * d));
    LambFactors { k1, k2, k_prime }
}

/// Crossflow-drag efficiency eta vs fineness ratio (the paper's Fig. 6).
/// Jorgensen, NASA TR R-474 (1977) Fig. 2, digitised (see data/crossflow_eta.csv); clamped outside
/// L/D 1.46..39.
pub fn crossflow_eta(fineness: f64) -> f64 {
    static T: Table = Table::new();
    let (x, y) = table(&T, include_str!("../data/crossflow_eta.csv"));
    interp_clamped(x, y, fineness)
}

/// Thin-plate added-mass coefficient C_A against the side ratio long/short (>= 1) of a rectangular
/// plate moving normal to its plane: added mass = rho C_A (pi/4) a^2 b with a the SHORT side and b
/// the long side. Patton/Brennen table as in DNV-RP-H103 Table A-2 (data/plate_added_mass_3d.csv).
/// A ratio below 1 is inverted (a plate has no preferred side); above the table's 10 it rises
/// linearly in 1/ratio to the strip-theory limit 1 at infinity.
pub fn plate_added_mass_coefficient(side_ratio: f64) -> f64 {
    let a = if side_ratio < 1.0 {
        1.0 / side_ratio
    } else {
        side_ratio
    };
    static T: Table = Table::new();
    let (x, y) = table(&T, include_str!("../data/plate_added_mass_3d.csv"));
    let last = x.len() - 1;
    if a > x[last] {
        let t = x[last] / a; // 1 at the table end, 0 at infinity
        return 1.0 - t * (1.0 - y[last]);
    }
    interp_clamped(x, y, a)
}

/// The fins' added-mass efficiency eta_f of Eq. (10) for a fin pair of tip-to-tip span B and chord c.
///
/// Eq. (10) integrates 2-D sections along x, each a plate as wide as B, so strip theory gives
/// rho (pi/4) B^2 c. The thin plate's 3-D value is rho C_A (pi/4) a^2 b on its short side a, so the
/// factor that makes the strip integral exact for a rectangular plate is
/// C_A(B/c) c/B when the span is the long side (B > c) and C_A(c/B) when it is the short one.
/// C_A alone is not eta_f when B > c: it would over-predict by B/c (0.86 instead of 0.23 on a fin
/// pair of B/c = 3.7).
pub fn fin_added_mass_efficiency(tip_to_tip_span_m: f64, chord_m: f64) -> f64 {
    let (b, c) = (tip_to_tip_span_m, chord_m);
    if b > c {
        plate_added_mass_coefficient(b / c) * c / b
    } else {
        plate_added_mass_coefficient(c / b)
    }
}

/// Body-fin roll factor k44 vs R/b for a cruciform section (the paper's Fig. 4, Eq. 9).
/// Exact 2-D potential theory (data/k44_cruciform.csv, Bryson's approach).
pub fn k44(r_over_b: f64) -> f64 {
    static T: Table = Table::new();
    let (x, y) = table(&T, include_str!("../data/k44_cruciform.csv"));
    interp_clamped(x, y, r_over_b)
}

/// theta_f of Eq. (25): acos(2 c_f/c - 1).
pub fn flap_theta(cf_over_c: f64) -> f64 {
    (2.0 * cf_over_c - 1.0).clamp(-1.0, 1.0).acos()
}

/// Theoretical flap effectiveness tau, Eq. (25): 1 - (theta_f - sin theta_f)/pi.
pub fn flap_tau(cf_over_c: f64) -> f64 {
    let th = flap_theta(cf_over_c);
    1.0 - (th - th.sin()) / std::f64::consts::PI
}

/// Flap-span factor K_b of a flap from the fin root over the fraction `f` (0..1] of a trapezoidal
/// fin's span with taper ratio `taper` = tip chord / root chord: the flapped share of the fin's
/// area, K_b = f (2 - (1 - taper) f) / (1 + taper).
///
/// This is the area-ratio estimate of the span factor: the flapped lift increment scaled by
/// S_flapped/S_ref, as in Raymer, "Aircraft Design: A Conceptual Approach" (flapped-area ratio of
/// the high-lift increment) and as DATCOM Sec. 6.1.5.1 / Roskam Part VI Sec. 8.1 chart the span
/// factor K_b (their lifting-surface chart, not digitised here, runs slightly above the area
/// ratio for an inboard flap). Exactly 1 at f = 1, 0 as f -> 0, increasing in f for any taper >= 0.
pub fn flap_span_factor(f: f64, taper: f64) -> f64 {
    if f == 1.0 {
        return 1.0;
    }
    f * (2.0 - (1.0 - taper) * f) / (1.0 + taper)
}

/// dCm(1/4)/dCL of a flap deflection, Eq. (27) with the minus sign (see docs/model.md):
/// -(2 sin th_f - sin 2 th_f) / (8 (pi - th_f + sin th_f)).
pub fn flap_dcm_dcl(cf_over_c: f64) -> f64 {
    let th = flap_theta(cf_over_c);
    -(2.0 * th.sin() - (2.0 * th).sin()) / (8.0 * (std::f64::consts::PI - th + th.sin()))
}

/// 3-D flap effectiveness k_3D vs (tau, aspect ratio) (the paper's Fig. 11 and its family).
/// Roskam Part VI Fig. 8.53b / DATCOM 6.1.4.1-15, digitised (data/flap_k3d_grid.csv, and tau = 1
/// gives 1). Bilinear in (tau, AR); an empty cell (outside a digitised curve) takes the nearest
/// digitised value of its row; tau and AR are clamped to the table.
pub fn flap_k3d(tau: f64, aspect: f64) -> f64 {
    let g = k3d_grid();
    let row_at = |i: usize| interp_clamped(&g.aspects, &g.rows[i], aspect);
    let col: Vec<f64> = (0..g.taus.len()).map(row_at).collect();
    interp_clamped(&g.taus, &col, tau)
}

/// The k_3D grid of data/flap_k3d_grid.csv: one row per tau (the last, tau = 1, all ones), one
/// column per aspect ratio, empty cells filled from their row's nearest digitised value.
struct K3dGrid {
    aspects: Vec<f64>,
    taus: Vec<f64>,
    rows: Vec<Vec<f64>>,
}

/// The grid, parsed once, on first use.
fn k3d_grid() -> &'static K3dGrid {
    static GRID: std::sync::OnceLock<K3dGrid> = std::sync::OnceLock::new();
    GRID.get_or_init(|| {
        let text = include_str!("../data/flap_k3d_grid.csv");
        let header = text
            .lines()
            .find(|l| !l.starts_with('#'))
            .expect("k3d header");
        let aspects: Vec<f64> = header
            .split(',')
            .skip(1)
            .map(|h| h.trim().trim_start_matches("ar_").parse().expect("ar"))
            .collect();
        let mut taus = Vec::new();
        let mut rows: Vec<Vec<f64>> = Vec::new();
        for r in parse_csv(text) {
            taus.push(r[0]);
            let vals: Vec<f64> = r[1..].to_vec();
            rows.push(fill_nearest(&vals));
        }
        taus.push(1.0);
        rows.push(vec![1.0; aspects.len()]);
        K3dGrid {
            aspects,
            taus,
            rows,
        }
    })
}

fn fill_nearest(vals: &[f64]) -> Vec<f64> {
    let known: Vec<usize> = (0..vals.len()).filter(|&i| vals[i].is_finite()).collect();
    (0..vals.len())
        .map(|i| {
            if vals[i].is_finite() {
                vals[i]
            } else {
                let j = *known
                    .iter()
                    .min_by_key(|&&j| (j as isize - i as isize).unsigned_abs())
                    .expect("row has a value");
                vals[j]
            }
        })
        .collect()
}

/// Which published plain-flap correction eta_d (the paper's Fig. 10) to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EtaDSource {
    /// Roskam Part VI Fig. 8.13 (DATCOM type), digitised in data/plain_flap_eta_d.csv;
    /// depends on c_f/c and deflection.
    #[default]
    Roskam,
    /// Raymer/Gudmundsson-type chart: 0.80 at 5-10 deg, 0.69 at 20, 0.52 at 30, 0.45 at 40,
    /// 0.37 at 60 deg (values quoted in data/plain_flap_eta_d.csv); 1.0 at 0 deg is an estimate
    /// (a flap at zero deflection needs no correction) and makes the curve continuous.
    Raymer,
}

/// The Roskam eta_d table of data/plain_flap_eta_d.csv: its deflections (deg), its c_f/c rows and
/// one column of values per deflection.
struct RoskamEtaD {
    deflections_deg: Vec<f64>,
    cf_over_c: Vec<f64>,
    columns: Vec<Vec<f64>>,
}

/// The table, parsed once, on first use.
fn roskam_eta_d() -> &'static RoskamEtaD {
    static TABLE: std::sync::OnceLock<RoskamEtaD> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        let text = include_str!("../data/plain_flap_eta_d.csv");
        let header = text.lines().find(|l| !l.starts_with('#')).expect("header");
        let deflections_deg: Vec<f64> = header
            .split(',')
            .skip(1)
            .map(|h| {
                h.trim()
                    .trim_start_matches("delta_")
                    .trim_end_matches("deg")
                    .parse()
                    .expect("deg")
            })
            .collect();
        let rows = parse_csv(text);
        let cf_over_c = rows.iter().map(|r| r[0]).collect();
        let columns = (0..deflections_deg.len())
            .map(|j| rows.iter().map(|r| r[j + 1]).collect())
            .collect();
        RoskamEtaD {
            deflections_deg,
            cf_over_c,
            columns,
        }
    })
}

/// eta_d as a function of |deflection| for one flap, resampled every 0.5 deg from 0 to 90 deg so a
/// step needs no search. Beyond the last published point (60 deg) the value is held.
#[derive(Debug, Clone)]
pub struct EtaDCurve {
    values: Vec<f64>,
}

const ETA_D_STEP_DEG: f64 = 0.5;

impl EtaDCurve {
    /// Builds the eta_d curve (Fig. 10) of a flap with chord ratio `cf_over_c` (c_f/c) from the
    /// chosen chart: Roskam's interpolated in c_f/c (clamped to its range), or Raymer's, which
    /// does not depend on c_f/c.
    pub fn new(source: EtaDSource, cf_over_c: f64) -> Self {
        let (deg, val): (Vec<f64>, Vec<f64>) = match source {
            EtaDSource::Roskam => {
                let t = roskam_eta_d();
                let vals = t
                    .columns
                    .iter()
                    .map(|col| interp_clamped(&t.cf_over_c, col, cf_over_c))
                    .collect();
                (t.deflections_deg.clone(), vals)
            }
            EtaDSource::Raymer => (
                vec![0.0, 5.0, 10.0, 20.0, 30.0, 40.0, 60.0],
                vec![1.0, 0.80, 0.80, 0.69, 0.52, 0.45, 0.37],
            ),
        };
        let n = (90.0 / ETA_D_STEP_DEG) as usize + 2;
        let values = (0..n)
            .map(|i| interp_clamped(&deg, &val, i as f64 * ETA_D_STEP_DEG))
            .collect();
        EtaDCurve { values }
    }

    /// eta_d at |delta| (rad); linear between grid points.
    #[inline]
    pub fn at(&self, delta_rad: f64) -> f64 {
        let d = (delta_rad.abs().to_degrees() / ETA_D_STEP_DEG).min((self.values.len() - 2) as f64);
        let i = d as usize;
        let t = d - i as f64;
        self.values[i] + t * (self.values[i + 1] - self.values[i])
    }
}

/// Ratio C_L_alpha / C_l_alpha of a finite wing to its section (Eq. 17), from the DATCOM/Helmbold
/// lifting-surface formula C_L_alpha = 2 pi A / (2 + sqrt(A^2 (1 + tan^2 Lambda_c/2) + 4)) with a
/// section slope of 2 pi, incompressible. `aspect` is the effective aspect ratio.
pub fn lift_slope_ratio(aspect: f64, half_chord_sweep_rad: f64) -> f64 {
    let t = half_chord_sweep_rad.tan();
    aspect / (2.0 + (aspect * aspect * (1.0 + t * t) + 4.0).sqrt())
}
