//! Turbulence, discrete gusts and wind shear: an [`Environment`] whose wind varies in space and
//! time, so that the hull, the fins and the CV each see the wind where they are.
//!
//! **The field.** Taylor's frozen-turbulence hypothesis: the turbulent velocities form a pattern
//! fixed in the air mass and carried by the mean wind W_c (the steady wind at the turbulence's
//! reference altitude). The pattern is one-dimensional: it varies along the horizontal unit vector
//! ê of the vehicle's initial air-relative track, with the air-mass coordinate
//! ξ(p, t) = ê · (p − W_c t). A vehicle flying along ê at airspeed V meets the pattern at the rate
//! dξ/dt = V; its nose meets each value (L/2)/V before the CV and its tail (L/2)/V after, so a
//! long hull feels the gradient of a gust as pitch and yaw moments. The three components are
//! taken along ê (longitudinal, u), along ê turned 90° to the right in the horizontal plane
//! (lateral, v) and down (vertical, w): the axes in which the one-dimensional spectra of
//! MIL-F-8785C (§3.7.2.3) are defined for separations along the flight path.
//!
//! **Spectra** (MIL-F-8785C §3.7.2, with its scale-length convention; MIL-HDBK-1797 §3.7 writes
//! the lateral and vertical scales as 2L_v, 2L_w): one-sided in the spatial frequency Ω (rad/m),
//! ∫₀^∞ Φ dΩ = σ².
//!
//! - Dryden: Φ_u = σ_u² (2L_u/π) / (1 + (L_u Ω)²);
//!   Φ_v = σ_v² (L_v/π) (1 + 3(L_v Ω)²) / (1 + (L_v Ω)²)², Φ_w the same with w.
//! - von Kármán: Φ_u = σ_u² (2L_u/π) / (1 + (1.339 L_u Ω)²)^(5/6);
//!   Φ_v = σ_v² (L_v/π) (1 + (8/3)(1.339 L_v Ω)²) / (1 + (1.339 L_v Ω)²)^(11/6). Generated
//!   through the rational approximations of MIL-HDBK-1797 (the forming filters of its von Kármán
//!   model, with s the spatial Laplace variable): H_u = σ_u √(2L_u) (1 + 0.25 L_u s) /
//!   (1 + 1.357 L_u s + 0.1987 (L_u s)²), H_v = σ_v √L_v (1 + 2.7478 L_v s + 0.3398 (L_v s)²) /
//!   (1 + 2.9958 L_v s + 1.9754 (L_v s)² + 0.1539 (L_v s)³). They follow the exact spectra within
//!   3 % for L Ω ≤ 10 and fall as Ω⁻² beyond; their variances are 0.969 σ_u² and 0.962 σ_v².
//!
//! **Generation.** Each component is the output of its forming filter (|H(iΩ)|² = π Φ(Ω)) driven by
//! unit white noise in ξ, sampled on a grid of spacing Δξ. The filter is discretised exactly
//! (Van Loan's matrix exponential for the transition matrix and the noise covariance), and its
//! initial state drawn from the stationary covariance, so the sampled sequence has exactly the
//! model's covariance at every lag, with no start-up transient. Between grid points the field is
//! interpolated linearly. The random numbers come from SplitMix64 (Steele, Lea and Flood 2014),
//! turned into normal numbers by Box–Muller with the logarithm, sine and cosine written here in
//! plain arithmetic: the field is a function of the seed alone, the same bit for bit on every
//! platform and with every version of the dependencies.
//!
//! **Intensities and scales** (MIL-F-8785C §3.7.2.3, MIL-HDBK-1797 §3.7): below 1000 ft,
//! L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2 (h in ft, at least 10 ft),
//! σ_w = 0.1 W20, σ_u = σ_v = σ_w / (0.177 + 0.000823 h)^0.4, with the wind speed at 20 ft
//! W20 = 15, 30, 45 kt for light, moderate, severe turbulence. From 2000 ft: L = 1750 ft (Dryden)
//! or 2500 ft (von Kármán) for all three, and σ_u = σ_v = σ_w from the probability-of-exceedance
//! curves of MIL-F-8785C Fig. 7 at 10⁻² (light), 10⁻³ (moderate), 10⁻⁵ (severe). Between 1000
//! and 2000 ft, σ and L are interpolated linearly in altitude (MIL-HDBK-1797).
//!
//! **Gusts**: the "1 − cosine" shape, v = (v_m/2)(1 − cos(2π s/ℓ)) for 0 ≤ s ≤ ℓ (ℓ the whole
//! length, twice the gradient distance H of CS-25.341(a); MIL-F-8785C §3.7.2.2's d_m is ℓ/2),
//! frozen in the air mass like the turbulence, with s = ξ − ξ_front.
//!
//! **Shear**: the steady wind W scaled by a profile with height h = −down: power law
//! (h/h_ref)^α, or log law ln(h/z0)/ln(h_ref/z0) (zero at and below z0).
//!
//! **The air's acceleration.** The pressure gradient and the added-mass reaction follow the air
//! particles' acceleration Dw/Dt (docs/model.md, "Environment"). A frozen pattern carried by the
//! mean wind has ∂w/∂t = −(ê·W_c) dw/dξ and advection (w·∇)w ≈ (ê·W_c) dw/dξ: the two cancel, and
//! what remains, the turbulence's advection by itself, is of second order in its intensity and is
//! not described by these Gaussian models (their derivatives do not exist at the grid's scale);
//! it is taken as zero. The steady shear's part is kept: (w·∇)W(h) = −w_down dW/dh, which
//! vanishes for a horizontal wind and is first order where turbulence or a gust has a vertical
//! component. Without turbulence and gusts, in a uniform wind, everything reduces to the
//! steady-wind result.

use crate::atmosphere::Atmosphere;
use crate::environment::{body_wind_by_points, AirSample, Environment};
use crate::eom::State;
use crate::fastmath;
use crate::vehicle::SpecError;
use nalgebra::{UnitQuaternion, Vector3};
use std::f64::consts::PI;

const FT: f64 = 0.3048;
const KT: f64 = 1852.0 / 3600.0;

/// The spectral form of the turbulence.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpectrumModel {
    /// Dryden's rational spectra (MIL-F-8785C).
    Dryden,
    /// von Kármán's spectra, generated through MIL-HDBK-1797's rational approximations.
    VonKarman,
}

/// The named intensities of MIL-F-8785C §3.7.2.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Intensity {
    /// W20 = 15 kt; probability of exceedance 10⁻² above 2000 ft.
    Light,
    /// W20 = 30 kt; 10⁻³.
    Moderate,
    /// W20 = 45 kt; 10⁻⁵.
    Severe,
}

impl Intensity {
    /// Wind speed at 20 ft (m/s) of the low-altitude model.
    pub fn w20_m_s(self) -> f64 {
        KT * match self {
            Intensity::Light => 15.0,
            Intensity::Moderate => 30.0,
            Intensity::Severe => 45.0,
        }
    }
    /// Row of [`POE_FT_S`]: 10⁻², 10⁻³, 10⁻⁵.
    fn poe_row(self) -> usize {
        match self {
            Intensity::Light => 2,
            Intensity::Moderate => 3,
            Intensity::Severe => 5,
        }
    }
}

/// Altitudes (ft) of the columns of [`POE_FT_S`].
const POE_ALT_FT: [f64; 12] = [
    500.0, 1750.0, 3750.0, 7500.0, 15000.0, 25000.0, 35000.0, 45000.0, 55000.0, 65000.0, 75000.0,
    80000.0,
];
/// MIL-F-8785C Fig. 7, turbulence intensity σ (ft/s) against altitude, one row per probability
/// of exceedance: 2·10⁻¹, 10⁻¹, 10⁻², 10⁻³, 10⁻⁴, 10⁻⁵, 10⁻⁶ (as digitised in JSBSim's FGWinds).
const POE_FT_S: [[f64; 12]; 7] = [
    [3.2, 2.2, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [4.2, 3.6, 3.3, 1.6, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [6.6, 6.9, 7.4, 6.7, 4.6, 2.7, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0],
    [8.6, 9.6, 10.6, 10.1, 8.0, 6.6, 5.0, 4.2, 2.7, 0.0, 0.0, 0.0],
    [
        11.8, 13.0, 16.0, 15.1, 11.6, 9.7, 8.1, 8.2, 7.9, 4.9, 3.2, 2.1,
    ],
    [
        15.6, 17.6, 23.0, 23.6, 22.1, 20.0, 16.0, 15.1, 12.1, 7.9, 6.2, 5.1,
    ],
    [
        18.7, 21.5, 28.4, 30.2, 30.7, 31.0, 25.2, 23.1, 17.5, 10.7, 8.4, 7.2,
    ],
];

/// Intensities σ (m/s) and scale lengths L (m) of the three components (u, v, w).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scales {
    /// σ_u, σ_v, σ_w (m/s).
    pub sigma_m_s: [f64; 3],
    /// L_u, L_v, L_w (m), in MIL-F-8785C's convention.
    pub length_m: [f64; 3],
}

/// Lowest altitude of the low-altitude model (m): 10 ft.
pub const MIN_ALTITUDE_M: f64 = 10.0 * FT;

/// The standard's intensities and scales at an altitude (m), or None below 10 ft or above the
/// table (80 000 ft).
pub fn mil_scales(model: SpectrumModel, intensity: Intensity, altitude_m: f64) -> Option<Scales> {
    let h = altitude_m / FT;
    if !(10.0..=80_000.0).contains(&h) {
        return None;
    }
    let low = |h: f64| {
        let k = 0.177 + 0.000823 * h;
        let lu = h / powf(k, 1.2);
        let sw = 0.1 * intensity.w20_m_s();
        let su = sw / powf(k, 0.4);
        Scales {
            sigma_m_s: [su, su, sw],
            length_m: [lu * FT, lu * FT, h * FT],
        }
    };
    let high = |h: f64| {
        let row = &POE_FT_S[intensity.poe_row()];
        let j = POE_ALT_FT.iter().rposition(|&a| a <= h).unwrap_or(0);
        let s = if j + 1 >= POE_ALT_FT.len() {
            row[j]
        } else {
            let f = (h - POE_ALT_FT[j]) / (POE_ALT_FT[j + 1] - POE_ALT_FT[j]);
            row[j] + f * (row[j + 1] - row[j])
        } * FT;
        let l = match model {
            SpectrumModel::Dryden => 1750.0,
            SpectrumModel::VonKarman => 2500.0,
        } * FT;
        Scales {
            sigma_m_s: [s; 3],
            length_m: [l; 3],
        }
    };
    Some(if h <= 1000.0 {
        low(h)
    } else if h >= 2000.0 {
        high(h)
    } else {
        let (a, b) = (low(1000.0), high(2000.0));
        let f = (h - 1000.0) / 1000.0;
        let mix = |x: [f64; 3], y: [f64; 3]| std::array::from_fn(|k| x[k] + f * (y[k] - x[k]));
        Scales {
            sigma_m_s: mix(a.sigma_m_s, b.sigma_m_s),
            length_m: mix(a.length_m, b.length_m),
        }
    })
}

/// One-sided power spectral density Φ(Ω) ((m/s)² per rad/m) of component `k` (0 u, 1 v, 2 w) of
/// the model's exact form, at spatial frequency Ω (rad/m).
pub fn spectrum(model: SpectrumModel, scales: &Scales, k: usize, omega_rad_m: f64) -> f64 {
    let (s, l) = (scales.sigma_m_s[k], scales.length_m[k]);
    let x = l * omega_rad_m;
    match (model, k) {
        (SpectrumModel::Dryden, 0) => s * s * 2.0 * l / PI / (1.0 + x * x),
        (SpectrumModel::Dryden, _) => s * s * l / PI * (1.0 + 3.0 * x * x) / (1.0 + x * x).powi(2),
        (SpectrumModel::VonKarman, 0) => {
            let y = 1.339 * x;
            s * s * 2.0 * l / PI / powf(1.0 + y * y, 5.0 / 6.0)
        }
        (SpectrumModel::VonKarman, _) => {
            let y = 1.339 * x;
            s * s * l / PI * (1.0 + 8.0 / 3.0 * y * y) / powf(1.0 + y * y, 11.0 / 6.0)
        }
    }
}

/// A forming filter's transfer function in the spatial Laplace variable s (1/m), as polynomials
/// in z = L s (ascending powers) and a gain: H = gain · num(z) / den(z).
#[derive(Debug, Clone, PartialEq)]
pub struct FormingFilter {
    /// Numerator coefficients in z = L s, ascending; shorter than `den`.
    pub num: Vec<f64>,
    /// Denominator coefficients in z = L s, ascending (degree 1 to 3).
    pub den: Vec<f64>,
    /// Gain (m/s per unit white noise in √m).
    pub gain: f64,
    /// Scale length L (m).
    pub length_m: f64,
}

impl FormingFilter {
    /// The filter of component `k` (0 u, 1 v, 2 w): |H(iΩ)|² = π Φ(Ω) for Dryden; MIL-HDBK-1797's
    /// approximation for von Kármán.
    pub fn of(model: SpectrumModel, scales: &Scales, k: usize) -> FormingFilter {
        let (s, l) = (scales.sigma_m_s[k], scales.length_m[k]);
        let (num, den, gain) = match (model, k) {
            (SpectrumModel::Dryden, 0) => (vec![1.0], vec![1.0, 1.0], s * (2.0 * l).sqrt()),
            (SpectrumModel::Dryden, _) => {
                (vec![1.0, 3f64.sqrt()], vec![1.0, 2.0, 1.0], s * l.sqrt())
            }
            (SpectrumModel::VonKarman, 0) => (
                vec![1.0, 0.25],
                vec![1.0, 1.357, 0.1987],
                s * (2.0 * l).sqrt(),
            ),
            (SpectrumModel::VonKarman, _) => (
                vec![1.0, 2.7478, 0.3398],
                vec![1.0, 2.9958, 1.9754, 0.1539],
                s * l.sqrt(),
            ),
        };
        FormingFilter {
            num,
            den,
            gain,
            length_m: l,
        }
    }

    /// |H(iΩ)|² / π: the one-sided spectrum the filter generates, at Ω (rad/m).
    pub fn spectrum(&self, omega_rad_m: f64) -> f64 {
        let z = self.length_m * omega_rad_m;
        // Re and Im of a polynomial at i z.
        let eval = |c: &[f64]| {
            let (mut re, mut im) = (0.0, 0.0);
            for (k, &a) in c.iter().enumerate() {
                let p = z.powi(k as i32) * a;
                match k % 4 {
                    0 => re += p,
                    1 => im += p,
                    2 => re -= p,
                    _ => im -= p,
                }
            }
            re * re + im * im
        };
        self.gain * self.gain * eval(&self.num) / eval(&self.den) / PI
    }
}

/// Small dense matrices for the filters' discretisation, in plain loops (no platform-dependent
/// kernels, so the numbers are the same everywhere).
type Mat = [[f64; 6]; 6];
// The small dense matrix routines below index rows and columns as the formulas do.

#[allow(clippy::needless_range_loop)]
fn mat_mul(a: &Mat, b: &Mat, n: usize) -> Mat {
    let mut c = [[0.0; 6]; 6];
    for i in 0..n {
        for j in 0..n {
            let mut s = 0.0;
            for k in 0..n {
                s += a[i][k] * b[k][j];
            }
            c[i][j] = s;
        }
    }
    c
}

/// e^M by scaling and squaring with an 18-term Taylor series (‖M/2^k‖ ≤ 1/2).
#[allow(clippy::needless_range_loop)]
fn expm(m: &Mat, n: usize) -> Mat {
    let norm = (0..n)
        .map(|i| (0..n).map(|j| m[i][j].abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let mut k = 0;
    let mut scale = 1.0;
    while norm * scale > 0.5 {
        scale *= 0.5;
        k += 1;
    }
    let mut a = [[0.0; 6]; 6];
    for i in 0..n {
        for j in 0..n {
            a[i][j] = m[i][j] * scale;
        }
    }
    let mut e = [[0.0; 6]; 6];
    let mut term = [[0.0; 6]; 6];
    for i in 0..n {
        e[i][i] = 1.0;
        term[i][i] = 1.0;
    }
    for p in 1..=18 {
        term = mat_mul(&term, &a, n);
        for row in term.iter_mut().take(n) {
            for v in row.iter_mut().take(n) {
                *v /= p as f64;
            }
        }
        for i in 0..n {
            for j in 0..n {
                e[i][j] += term[i][j];
            }
        }
    }
    for _ in 0..k {
        e = mat_mul(&e, &e, n);
    }
    e
}

/// Lower Cholesky factor of a symmetric positive semi-definite matrix (pivots at or below zero,
/// from rounding, give a zero column).
#[allow(clippy::needless_range_loop)]
fn cholesky(a: &Mat, n: usize) -> Mat {
    let mut l = [[0.0; 6]; 6];
    for j in 0..n {
        let mut d = a[j][j];
        for k in 0..j {
            d -= l[j][k] * l[j][k];
        }
        if d <= 0.0 {
            continue;
        }
        let d = d.sqrt();
        l[j][j] = d;
        for i in j + 1..n {
            let mut s = a[i][j];
            for k in 0..j {
                s -= l[i][k] * l[j][k];
            }
            l[i][j] = s / d;
        }
    }
    l
}

/// A forming filter discretised exactly on a grid of spacing Δξ: x ← Φ x + G n (n unit normal),
/// y = C x.
#[derive(Debug, Clone)]
struct Discrete {
    n: usize,
    phi: Mat,
    g: Mat,
    c: [f64; 3],
    x: [f64; 3],
}

impl Discrete {
    #[allow(clippy::needless_range_loop)]
    fn new(f: &FormingFilter, dx: f64) -> Discrete {
        let n = f.den.len() - 1;
        let l = f.length_m;
        // Monic denominator in s: s^n + d_{n-1} s^{n-1} + ... + d_0; numerator over the same.
        let lead = f.den[n] * l.powi(n as i32);
        let d: Vec<f64> = (0..n).map(|k| f.den[k] * l.powi(k as i32) / lead).collect();
        let mut c = [0.0; 3];
        for (k, &a) in f.num.iter().enumerate() {
            c[k] = f.gain * a * l.powi(k as i32) / lead;
        }
        // Companion form: x_k' = x_{k+1}, x_{n-1}' = -sum d_k x_k + noise.
        let mut a = [[0.0; 6]; 6];
        for k in 0..n - 1 {
            a[k][k + 1] = 1.0;
        }
        for k in 0..n {
            a[n - 1][k] = -d[k];
        }
        // Van Loan: exp([[-A, B B^T], [0, A^T]] dx) = [[., F12], [0, F22]], Phi = F22^T,
        // Q = Phi F12.
        let mut m = [[0.0; 6]; 6];
        for i in 0..n {
            for j in 0..n {
                m[i][j] = -a[i][j] * dx;
                m[n + i][n + j] = a[j][i] * dx;
            }
        }
        m[n - 1][2 * n - 1] = dx;
        let e = expm(&m, 2 * n);
        let mut phi = [[0.0; 6]; 6];
        let mut f12 = [[0.0; 6]; 6];
        for i in 0..n {
            for j in 0..n {
                phi[i][j] = e[n + j][n + i];
                f12[i][j] = e[i][n + j];
            }
        }
        let mut q = mat_mul(&phi, &f12, n);
        for i in 0..n {
            for j in 0..i {
                let s = 0.5 * (q[i][j] + q[j][i]);
                q[i][j] = s;
                q[j][i] = s;
            }
        }
        Discrete {
            n,
            phi,
            g: cholesky(&q, n),
            c,
            x: [0.0; 3],
        }
    }

    /// The stationary covariance P = sum_k Phi^k Q Phi^kT, by doubling.
    #[allow(clippy::needless_range_loop)]
    fn stationary_factor(&self) -> Mat {
        let n = self.n;
        let mut q = [[0.0; 6]; 6];
        for i in 0..n {
            for j in 0..n {
                q[i][j] = (0..n).map(|k| self.g[i][k] * self.g[j][k]).sum();
            }
        }
        let mut s = q;
        let mut f = self.phi;
        for _ in 0..64 {
            let mut ft = [[0.0; 6]; 6];
            for i in 0..n {
                for j in 0..n {
                    ft[i][j] = f[j][i];
                }
            }
            let add = mat_mul(&mat_mul(&f, &s, n), &ft, n);
            for i in 0..n {
                for j in 0..n {
                    s[i][j] += add[i][j];
                }
            }
            f = mat_mul(&f, &f, n);
        }
        cholesky(&s, n)
    }

    #[allow(clippy::needless_range_loop)]
    fn draw(rng: &mut Normals, g: &Mat, n: usize) -> [f64; 3] {
        let mut z = [0.0; 3];
        for v in z.iter_mut().take(n) {
            *v = rng.next();
        }
        let mut out = [0.0; 3];
        for i in 0..n {
            out[i] = (0..=i).map(|k| g[i][k] * z[k]).sum();
        }
        out
    }

    fn start(&mut self, rng: &mut Normals) {
        let p = self.stationary_factor();
        self.x = Self::draw(rng, &p, self.n);
    }

    fn output(&self) -> f64 {
        (0..self.n).map(|k| self.c[k] * self.x[k]).sum()
    }

    fn step(&mut self, rng: &mut Normals) {
        let w = Self::draw(rng, &self.g, self.n);
        let mut x = [0.0; 3];
        for (i, xi) in x.iter_mut().enumerate().take(self.n) {
            *xi = (0..self.n).map(|k| self.phi[i][k] * self.x[k]).sum::<f64>() + w[i];
        }
        self.x = x;
    }
}

/// SplitMix64 (Steele, Lea and Flood, "Fast splittable pseudorandom number generators", OOPSLA
/// 2014), and standard normal numbers from it by Box–Muller.
#[derive(Debug, Clone)]
struct Normals {
    state: u64,
    spare: Option<f64>,
}

impl Normals {
    fn new(seed: u64) -> Normals {
        Normals {
            state: seed,
            spare: None,
        }
    }
    fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in (0, 1), never 0 (so its logarithm is finite).
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) * (1.0 / 9_007_199_254_740_992.0)
    }
    fn next(&mut self) -> f64 {
        if let Some(s) = self.spare.take() {
            return s;
        }
        let r = (-2.0 * ln(self.uniform())).sqrt();
        // The angle is reduced to (-pi, pi], where the inlined sine and cosine are accurate.
        let a = PI * (2.0 * self.uniform() - 1.0);
        let (s, c) = fastmath::sin_cos(a);
        self.spare = Some(r * s);
        r * c
    }
}

// ln 2 in a high part with trailing zero bits (k * LN2_HI is exact for the k used) and the rest
// (fdlibm's split).
const LN2_HI: f64 = 6.931_471_803_691_238e-1;
const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;

/// Natural logarithm in plain arithmetic (the same bits on every platform): x = m 2^e with m in
/// [√½, √2), ln m = 2 atanh((m − 1)/(m + 1)) by its series (|z| < 0.172, 12 terms: below 1e-19).
fn ln(x: f64) -> f64 {
    if x.is_nan() || x <= 0.0 || x.is_infinite() {
        return if x == 0.0 {
            f64::NEG_INFINITY
        } else {
            f64::NAN
        };
    }
    let mut bits = x.to_bits();
    let mut e = ((bits >> 52) & 0x7ff) as i64;
    if e == 0 {
        // Subnormal: scale into the normal range first.
        bits = (x * 2f64.powi(54)).to_bits();
        e = ((bits >> 52) & 0x7ff) as i64 - 54;
    }
    let mut m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    let mut e = (e - 1023) as f64;
    if m > std::f64::consts::SQRT_2 {
        m *= 0.5;
        e += 1.0;
    }
    let z = (m - 1.0) / (m + 1.0);
    let z2 = z * z;
    let mut s = 0.0;
    for k in (0..12).rev() {
        s = s * z2 + 1.0 / (2 * k + 1) as f64;
    }
    e * LN2_HI + (2.0 * z * s + e * LN2_LO)
}

/// e^x in plain arithmetic: x = k ln 2 + r, |r| ≤ ln2/2, e^r by 14 terms of its series.
fn exp(x: f64) -> f64 {
    if x.is_nan() {
        return x;
    }
    if x > 709.0 {
        return f64::INFINITY;
    }
    if x < -745.0 {
        return 0.0;
    }
    let k = (x / std::f64::consts::LN_2 + if x < 0.0 { -0.5 } else { 0.5 }) as i64;
    let r = (x - k as f64 * LN2_HI) - k as f64 * LN2_LO;
    let mut s = 1.0;
    for p in (1..=14).rev() {
        s = 1.0 + s * r / p as f64;
    }
    // 2^k in two factors, so that k down to -1074 stays representable.
    let half = k / 2;
    let two = |n: i64| f64::from_bits(((n + 1023) as u64) << 52);
    s * two(half) * two(k - half)
}

/// x^y for x > 0 in plain arithmetic.
fn powf(x: f64, y: f64) -> f64 {
    exp(y * ln(x))
}

/// The shape of the steady wind with height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WindProfile {
    /// W(h) = W (h / h_ref)^α, zero at and below the ground.
    Power {
        /// α (0.143 = 1/7 over open country, an engineering convention).
        exponent: f64,
        /// h_ref (m): the height at which the wind is the steady wind.
        reference_height_m: f64,
    },
    /// W(h) = W ln(h / z0) / ln(h_ref / z0), zero at and below z0.
    Log {
        /// Roughness length z0 (m).
        roughness_length_m: f64,
        /// h_ref (m): the height at which the wind is the steady wind.
        reference_height_m: f64,
    },
}

impl WindProfile {
    /// (factor, its derivative with height 1/m) at height h (m).
    pub fn factor(&self, h: f64) -> (f64, f64) {
        match *self {
            WindProfile::Power {
                exponent,
                reference_height_m,
            } => {
                if h <= 0.0 {
                    return (0.0, 0.0);
                }
                let f = powf(h / reference_height_m, exponent);
                (f, exponent * f / h)
            }
            WindProfile::Log {
                roughness_length_m,
                reference_height_m,
            } => {
                if h <= roughness_length_m {
                    return (0.0, 0.0);
                }
                let d = ln(reference_height_m / roughness_length_m);
                (ln(h / roughness_length_m) / d, 1.0 / (h * d))
            }
        }
    }

    fn check(&self) -> Result<(), SpecError> {
        let bad = |f: &str, m: &str| {
            Err(SpecError {
                field: format!("wind_profile.{f}"),
                message: m.into(),
            })
        };
        let (h, other) = match *self {
            WindProfile::Power {
                exponent,
                reference_height_m,
            } => (reference_height_m, ("exponent", exponent, 0.0, 1.0)),
            WindProfile::Log {
                roughness_length_m,
                reference_height_m,
            } => (
                reference_height_m,
                ("roughness_length_m", roughness_length_m, 0.0, f64::INFINITY),
            ),
        };
        if !(h.is_finite() && h > 0.0) {
            return bad(
                "reference_height_m",
                "must be a finite height above zero (m)",
            );
        }
        let (name, v, lo, hi) = other;
        if !(v.is_finite() && v >= lo && v <= hi && (name == "exponent" || v > 0.0)) {
            return bad(
                name,
                if name == "exponent" {
                    "must lie in 0..1"
                } else {
                    "must be a finite length above zero (m)"
                },
            );
        }
        if let WindProfile::Log {
            roughness_length_m, ..
        } = *self
        {
            if roughness_length_m >= h {
                return bad(
                    "roughness_length_m",
                    "must be below reference_height_m (the log law is zero at z0)",
                );
            }
        }
        Ok(())
    }
}

/// A discrete "1 − cosine" gust.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gust {
    /// Direction of the gust velocity, NED (any length but zero; it is normalised).
    pub direction_ned: Vector3<f64>,
    /// Peak velocity v_m (m/s).
    pub amplitude_m_s: f64,
    /// Whole length ℓ (m): twice CS-25.341's gradient distance H.
    pub length_m: f64,
    /// Time (s) at which the gust's front reaches the CV, were the vehicle to keep its initial
    /// air-relative velocity (the front is fixed in the air mass).
    pub start_s: f64,
}

/// The turbulence of a scenario.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurbulenceSpec {
    /// Spectral form.
    pub model: SpectrumModel,
    /// Intensities and scale lengths.
    pub scales: Scales,
    /// Seed of the random numbers.
    pub seed: u64,
}

/// Everything the air does besides its density: the steady wind (at the reference height of the
/// profile, if any), the profile, turbulence, gusts.
#[derive(Debug, Clone, PartialEq)]
pub struct WindField {
    /// The density's source.
    pub atmosphere: Atmosphere,
    /// The steady wind, NED (m/s): the vehicle file's (or the scenario's).
    pub wind_ned_m_s: Vector3<f64>,
    /// Its variation with height, if any.
    pub profile: Option<WindProfile>,
    /// Turbulence, if any.
    pub turbulence: Option<TurbulenceSpec>,
    /// Altitude (m) at which the mean wind carries the frozen pattern; the turbulence's
    /// reference altitude.
    pub reference_altitude_m: f64,
    /// Discrete gusts.
    pub gusts: Vec<Gust>,
}

/// A turbulence pattern sampled on a grid in ξ, generated as far ahead as the vehicle needs.
#[derive(Debug, Clone)]
struct Pattern {
    rng: Normals,
    filters: [Discrete; 3],
    dx: f64,
    inv_dx: f64,
    /// ξ of `samples[0]`.
    xi_first: f64,
    /// Samples dropped from the front (so that ξ_k = origin + (dropped + k) dx exactly).
    dropped: u64,
    origin: f64,
    samples: Vec<[f64; 3]>,
    /// (samples.len() - 1) as f64, kept so that a lookup converts no integer.
    top: f64,
}

impl Pattern {
    fn push(&mut self) {
        for f in &mut self.filters {
            f.step(&mut self.rng);
        }
        self.samples
            .push(std::array::from_fn(|k| self.filters[k].output()));
        self.top = (self.samples.len() - 1) as f64;
    }

    fn extend_to(&mut self, xi: f64) {
        while self.xi_first + (self.samples.len() as f64 - 1.0) * self.dx < xi {
            self.push();
        }
    }

    /// Drop the samples behind ξ (they are never queried again).
    fn drop_before(&mut self, xi: f64) {
        let n = ((xi - self.xi_first) * self.inv_dx).floor();
        if n > 65_536.0 {
            let n = n as usize;
            self.samples.drain(..n);
            self.top = (self.samples.len() - 1) as f64;
            self.dropped += n as u64;
            self.xi_first = self.origin + self.dropped as f64 * self.dx;
        }
    }

    /// (value, slope d/dξ) of the three components at ξ; held at the ends.
    #[inline]
    fn at(&self, xi: f64) -> ([f64; 3], [f64; 3]) {
        match self.interval(xi) {
            Ok((a, b, f)) => (
                std::array::from_fn(|k| a[k] + f * (b[k] - a[k])),
                std::array::from_fn(|k| (b[k] - a[k]) * self.inv_dx),
            ),
            Err(end) => (end, [0.0; 3]),
        }
    }

    /// The value alone: the same numbers as [`Pattern::at`]'s first.
    #[inline(always)]
    fn value_at(&self, xi: f64) -> [f64; 3] {
        match self.interval(xi) {
            Ok((a, b, f)) => std::array::from_fn(|k| a[k] + f * (b[k] - a[k])),
            Err(end) => end,
        }
    }

    /// The grid interval ξ lies in and the fraction along it, or the end sample it is beyond.
    #[inline(always)]
    fn interval(&self, xi: f64) -> Result<([f64; 3], [f64; 3], f64), [f64; 3]> {
        let s = (xi - self.xi_first) * self.inv_dx;
        if !(s > 0.0 && s < self.top) {
            let end = if s > 0.0 { self.samples.len() - 1 } else { 0 };
            return Err(self.samples[end]);
        }
        // 0 < s < len - 1 < 2^53: the signed conversion is exact, and cheaper than the unsigned
        // one, which x86-64 lacks.
        let k = s as i64;
        // i <= len - 2 already (s < len - 1); the bound only spares the checks.
        let i = (k as usize).min(self.samples.len() - 2);
        Ok((self.samples[i], self.samples[i + 1], s - k as f64))
    }
}

/// The pattern's axes and the steady wind in body axes, for [`TurbulentAir`]'s wind at points
/// fixed in the body.
struct BodyAxes {
    /// ê, the lateral axis and down.
    e: Vector3<f64>,
    l: Vector3<f64>,
    d: Vector3<f64>,
    /// The steady wind.
    w: Vector3<f64>,
}

impl BodyAxes {
    /// The wind at offset `r` (body axes) of a CV at ξ = `xi_cv`.
    #[inline(always)]
    fn wind(&self, pat: &Pattern, xi_cv: f64, r: &Vector3<f64>) -> Vector3<f64> {
        let (e, l, d, w) = (&self.e, &self.l, &self.d, &self.w);
        let [u, v, z] = pat.value_at(xi_cv + ((e.x * r.x + e.y * r.y) + e.z * r.z));
        Vector3::new(
            w.x + ((e.x * u + l.x * v) + d.x * z),
            w.y + ((e.y * u + l.y * v) + d.y * z),
            w.z + ((e.z * u + l.z * v) + d.z * z),
        )
    }

    /// [`BodyAxes::wind`] two points at a time with SSE2, operation for operation; returns how
    /// many points it did (a last odd one is left to the scalar path, as is a pair of which
    /// either point lies beyond the pattern's ends).
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    fn winds_sse2(
        &self,
        pat: &Pattern,
        xi_cv: f64,
        rho: f64,
        offsets: &[Vector3<f64>],
        out: &mut [(f64, Vector3<f64>)],
    ) -> usize {
        use safe_arch::*;
        let c = set_splat_m128d;
        let (e, l, d, w) = (&self.e, &self.l, &self.d, &self.w);
        // Below 2^31 the truncation to i32 is the scalar path's to i64.
        let top = c(pat.top.min(2_147_483_647.0));
        let (first, inv) = (c(pat.xi_first), c(pat.inv_dx));
        let zero = c(0.0);
        let last = pat.samples.len() - 1;
        let pairs = offsets.len() / 2;
        for (r, o) in offsets.chunks_exact(2).zip(out.chunks_exact_mut(2)) {
            let two = |f: fn(&Vector3<f64>) -> f64| m128d::from_array([f(&r[0]), f(&r[1])]);
            let (rx, ry, rz) = (two(|v| v.x), two(|v| v.y), two(|v| v.z));
            let dot = add_m128d(
                add_m128d(mul_m128d(c(e.x), rx), mul_m128d(c(e.y), ry)),
                mul_m128d(c(e.z), rz),
            );
            let s = mul_m128d(sub_m128d(add_m128d(c(xi_cv), dot), first), inv);
            let inside = bitand_m128d(cmp_gt_mask_m128d(s, zero), cmp_lt_mask_m128d(s, top));
            if move_mask_m128d(inside) != 0b11 {
                for (r, o) in r.iter().zip(o.iter_mut()) {
                    *o = (rho, self.wind(pat, xi_cv, r));
                }
                continue;
            }
            let k = truncate_m128d_to_m128i(s);
            let f = sub_m128d(s, convert_to_m128d_from_lower2_i32_m128i(k));
            let [i0, i1, _, _] = <[i32; 4]>::from(k);
            let (i0, i1) = ((i0 as usize).min(last - 1), (i1 as usize).min(last - 1));
            let (a0, b0, a1, b1) = (
                &pat.samples[i0],
                &pat.samples[i0 + 1],
                &pat.samples[i1],
                &pat.samples[i1 + 1],
            );
            let comp = |j: usize| {
                let a = m128d::from_array([a0[j], a1[j]]);
                let b = m128d::from_array([b0[j], b1[j]]);
                add_m128d(a, mul_m128d(f, sub_m128d(b, a)))
            };
            let (u, v, z) = (comp(0), comp(1), comp(2));
            let out_axis = |ex: f64, lx: f64, dx: f64, wx: f64| {
                add_m128d(
                    c(wx),
                    add_m128d(
                        add_m128d(mul_m128d(c(ex), u), mul_m128d(c(lx), v)),
                        mul_m128d(c(dx), z),
                    ),
                )
                .to_array()
            };
            let x = out_axis(e.x, l.x, d.x, w.x);
            let y = out_axis(e.y, l.y, d.y, w.y);
            let zz = out_axis(e.z, l.z, d.z, w.z);
            o[0] = (rho, Vector3::new(x[0], y[0], zz[0]));
            o[1] = (rho, Vector3::new(x[1], y[1], zz[1]));
        }
        2 * pairs
    }
}

/// The shortest turbulence scale length accepted (m): see [`TurbulentAir::new`].
pub const MIN_SCALE_LENGTH_M: f64 = 1.0;

/// How far ahead of (and behind) the vehicle the pattern is kept (m): further than any step
/// travels.
const MARGIN_M: f64 = 2000.0;

/// A gust placed in the air mass.
#[derive(Debug, Clone, Copy)]
struct PlacedGust {
    vector: Vector3<f64>,
    length_m: f64,
    front_xi: f64,
}

/// Air with shear, turbulence and gusts: an [`Environment`] that is not uniform.
#[derive(Debug, Clone)]
pub struct TurbulentAir {
    atmosphere: Atmosphere,
    wind_ned: Vector3<f64>,
    profile: Option<WindProfile>,
    /// ê, the lateral axis, and the convection velocity W_c (horizontal components only enter ξ).
    along: Vector3<f64>,
    lateral: Vector3<f64>,
    convection: Vector3<f64>,
    pattern: Option<Pattern>,
    gusts: Vec<PlacedGust>,
    reach_m: f64,
}

impl TurbulentAir {
    /// The field for a flight from `initial`; `reach_m` bounds the distance from the CV of every
    /// point the model samples (half the hull's length and more is enough). Errors name the
    /// field (`turbulence.…`, `gusts[i].…`, `wind_profile.…`).
    pub fn new(
        field: &WindField,
        initial: &State,
        reach_m: f64,
    ) -> Result<TurbulentAir, SpecError> {
        let bad = |f: String, m: &str| SpecError {
            field: f,
            message: m.into(),
        };
        if let Some(p) = &field.profile {
            p.check()?;
        }
        let profile_at = |h: f64| field.profile.map_or(1.0, |p| p.factor(h).0);
        let convection = field.wind_ned_m_s * profile_at(field.reference_altitude_m);
        let air_vel = initial.attitude.transform_vector(&initial.velocity_m_s)
            - field.wind_ned_m_s * profile_at(-initial.position_ned_m.z);
        let horizontal = Vector3::new(air_vel.x, air_vel.y, 0.0);
        let along = if horizontal.norm() > 1e-3 {
            horizontal.normalize()
        } else {
            let x = initial.attitude.transform_vector(&Vector3::x());
            let h = Vector3::new(x.x, x.y, 0.0);
            if h.norm() > 1e-9 {
                h.normalize()
            } else {
                Vector3::x()
            }
        };
        let lateral = Vector3::new(-along.y, along.x, 0.0);
        let xi_of = |p: &Vector3<f64>, t: f64| along.dot(&(p - convection * t));
        let xi0 = xi_of(&initial.position_ned_m, 0.0);
        let speed = along.dot(&air_vel);
        let pattern = match &field.turbulence {
            None => None,
            Some(t) => {
                for k in 0..3 {
                    let (s, l) = (t.scales.sigma_m_s[k], t.scales.length_m[k]);
                    if !(s.is_finite() && (0.0..=100.0).contains(&s)) {
                        return Err(bad("turbulence.sigma_m_s".into(), "must lie in 0..100 m/s"));
                    }
                    // The pattern's grid is a sixteenth of the shortest scale: below 1 m it
                    // would hold millions of points per kilometre (a typo's 1e-6 m, 10^10), and
                    // the model samples the hull a few metres apart, so such scales are not
                    // resolved anyway.
                    if !(l.is_finite() && (MIN_SCALE_LENGTH_M..=1e5).contains(&l)) {
                        return Err(bad(
                            "turbulence.scale_length_m".into(),
                            "must lie in [1, 1e5] m",
                        ));
                    }
                }
                let lmin = t
                    .scales
                    .length_m
                    .iter()
                    .cloned()
                    .fold(f64::INFINITY, f64::min);
                // Fine enough for the shortest scale and for the fins' spacing.
                let dx = (lmin / 16.0).min(1.0);
                let mut rng = Normals::new(t.seed);
                let mut filters: [Discrete; 3] = std::array::from_fn(|k| {
                    Discrete::new(&FormingFilter::of(t.model, &t.scales, k), dx)
                });
                for f in &mut filters {
                    f.start(&mut rng);
                }
                let origin = xi0 - reach_m - MARGIN_M;
                let mut p = Pattern {
                    samples: vec![std::array::from_fn(|k| filters[k].output())],
                    rng,
                    filters,
                    dx,
                    inv_dx: 1.0 / dx,
                    xi_first: origin,
                    dropped: 0,
                    origin,
                    top: 0.0,
                };
                p.extend_to(xi0 + reach_m + MARGIN_M);
                Some(p)
            }
        };
        let mut gusts = Vec::with_capacity(field.gusts.len());
        for (i, g) in field.gusts.iter().enumerate() {
            let f = |k: &str| format!("gusts[{i}].{k}");
            let n = g.direction_ned.norm();
            if !(n.is_finite() && n > 0.0) {
                return Err(bad(
                    f("direction_ned"),
                    "must be a finite vector of non-zero length",
                ));
            }
            if !(g.amplitude_m_s.is_finite() && g.amplitude_m_s.abs() <= 100.0) {
                return Err(bad(f("amplitude_m_s"), "must lie within +-100 m/s"));
            }
            if !(g.length_m.is_finite() && g.length_m > 0.0 && g.length_m <= 1e5) {
                return Err(bad(f("length_m"), "must lie in (0, 1e5] m"));
            }
            if !(g.start_s.is_finite() && g.start_s >= 0.0) {
                return Err(bad(f("start_s"), "must be a finite time, at least 0 s"));
            }
            if speed < 0.1 {
                return Err(bad(
                    f("start_s"),
                    "the gust is frozen in the air mass and the vehicle starts with no \
                     air-relative speed (below 0.1 m/s) to carry it there",
                ));
            }
            gusts.push(PlacedGust {
                vector: g.direction_ned / n * g.amplitude_m_s,
                length_m: g.length_m,
                front_xi: xi0 + speed * g.start_s,
            });
        }
        Ok(TurbulentAir {
            atmosphere: field.atmosphere,
            wind_ned: field.wind_ned_m_s,
            profile: field.profile,
            along,
            lateral,
            convection,
            pattern,
            gusts,
            reach_m,
        })
    }

    /// ξ, the air-mass coordinate along the pattern, of a point at a time.
    #[inline]
    pub fn xi_m(&self, position_ned_m: &Vector3<f64>, time_s: f64) -> f64 {
        self.along.x * (position_ned_m.x - self.convection.x * time_s)
            + self.along.y * (position_ned_m.y - self.convection.y * time_s)
    }

    /// The pattern's axes in NED: ê (longitudinal), lateral, and the convection velocity W_c.
    pub fn axes(&self) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        (self.along, self.lateral, self.convection)
    }

    /// The turbulence's (u, v, w) components (m/s, pattern axes) at ξ, without gusts or the mean
    /// wind; zero without turbulence.
    pub fn turbulence_at(&self, xi_m: f64) -> [f64; 3] {
        self.pattern.as_ref().map_or([0.0; 3], |p| p.at(xi_m).0)
    }

    /// The generated grid of the pattern from ξ = `from_m` on, `count` samples (extending it as
    /// needed), and the spacing (m): the raw sequence the spectra are checked on.
    pub fn pattern_samples(&mut self, from_m: f64, count: usize) -> Option<(Vec<[f64; 3]>, f64)> {
        let p = self.pattern.as_mut()?;
        let i0 = ((from_m - p.xi_first) * p.inv_dx).ceil().max(0.0) as usize;
        p.extend_to(p.xi_first + (i0 + count) as f64 * p.dx);
        Some((p.samples[i0..i0 + count].to_vec(), p.dx))
    }
}

impl TurbulentAir {
    /// The density at a height (m).
    #[inline(always)]
    fn density(&self, h: f64) -> f64 {
        match self.atmosphere {
            Atmosphere::Fixed { density_kg_m3 } => density_kg_m3,
            a => a.at_clamped(h).density_kg_m3,
        }
    }

    /// [`Environment::density_and_body_wind_at`] point by point, for air with a profile, gusts
    /// or the standard atmosphere: apart, so that the common case carries none of its constants.
    #[inline(never)]
    fn body_wind_anywhere(
        &self,
        position_ned_m: &Vector3<f64>,
        attitude: &UnitQuaternion<f64>,
        offsets_body_m: &[Vector3<f64>],
        t: f64,
        out: &mut [(f64, Vector3<f64>)],
    ) {
        body_wind_by_points(self, position_ned_m, attitude, offsets_body_m, t, out);
    }

    /// The wind at a point (NED) and, with `SLOPES`, its slope d/dξ and the profile's dW/dh
    /// (zeros without): one code for [`Environment::air`] and
    /// [`Environment::density_and_wind_at`], so that both give the same wind.
    #[inline(always)]
    fn wind<const SLOPES: bool>(
        &self,
        p: &Vector3<f64>,
        t: f64,
    ) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let h = -p.z;
        let (mut wind, shear) = match &self.profile {
            None => (self.wind_ned, Vector3::zeros()),
            Some(pr) => {
                let (f, df) = pr.factor(h);
                (self.wind_ned * f, self.wind_ned * df)
            }
        };
        let xi = self.xi_m(p, t);
        let mut slope = Vector3::zeros();
        if let Some(pat) = &self.pattern {
            let (v, s) = pat.at(xi);
            wind += self.along * v[0] + self.lateral * v[1] + Vector3::new(0.0, 0.0, v[2]);
            if SLOPES {
                slope += self.along * s[0] + self.lateral * s[1] + Vector3::new(0.0, 0.0, s[2]);
            }
        }
        for g in &self.gusts {
            let s = xi - g.front_xi;
            if s > 0.0 && s < g.length_m {
                let k = 2.0 * PI / g.length_m;
                let (sn, cs) = fastmath::sin_cos(k * s - PI);
                // cos(ks) = -cos(ks - pi), sin(ks) = -sin(ks - pi): the reduced angle lies in (-pi, pi).
                wind += g.vector * (0.5 * (1.0 + cs));
                if SLOPES {
                    slope -= g.vector * (0.5 * k * sn);
                }
            }
        }
        (wind, slope, shear)
    }
}

impl Environment for TurbulentAir {
    #[inline]
    fn air(&self, p: &Vector3<f64>, t: f64) -> AirSample {
        // The standard atmosphere gives its pressure and temperature too (a `[gas]` vehicle's
        // gas follows them); a fixed density keeps `AirSample::still`'s.
        let base = match self.atmosphere {
            Atmosphere::Fixed { density_kg_m3 } => AirSample::still(density_kg_m3),
            a => {
                let st = a.at_clamped(-p.z);
                AirSample {
                    pressure_pa: st.pressure_pa,
                    temperature_k: st.temperature_k,
                    ..AirSample::still(st.density_kg_m3)
                }
            }
        };
        let (wind, slope, shear) = self.wind::<true>(p, t);
        let c = self.along.x * self.convection.x + self.along.y * self.convection.y;
        AirSample {
            wind_ned_m_s: wind,
            wind_rate_ned_m_s2: -slope * c,
            wind_acceleration_ned_m_s2: -shear * wind.z,
            ..base
        }
    }

    fn density_and_wind_at(
        &self,
        positions_ned_m: &[Vector3<f64>],
        t: f64,
        out: &mut [(f64, Vector3<f64>)],
    ) {
        for (p, o) in positions_ned_m.iter().zip(out) {
            *o = (self.density(-p.z), self.wind::<false>(p, t).0);
        }
    }

    fn density_and_body_wind_at(
        &self,
        position_ned_m: &Vector3<f64>,
        attitude: &UnitQuaternion<f64>,
        offsets_body_m: &[Vector3<f64>],
        t: f64,
        out: &mut [(f64, Vector3<f64>)],
    ) {
        // Turbulence in air of one density without a profile or gusts: the pattern is a function
        // of ξ alone, and ξ of a point fixed in the body is the CV's plus ê in body axes dotted
        // with its offset. The wind is then formed in body axes from the pattern's axes in body
        // axes (turned once, not per point): W_b + ê_b u + l_b v + d_b w.
        let (Atmosphere::Fixed { density_kg_m3 }, None, true, Some(pat)) = (
            self.atmosphere,
            &self.profile,
            self.gusts.is_empty(),
            &self.pattern,
        ) else {
            return self.body_wind_anywhere(position_ned_m, attitude, offsets_body_m, t, out);
        };
        let xi_cv = self.xi_m(position_ned_m, t);
        // The rows of the body-to-NED rotation are NED's axes in body axes; ê and the lateral
        // axis are horizontal, so each is two rows' combination.
        let r = attitude.to_rotation_matrix().into_inner();
        let (north, east, down) = (
            r.row(0).transpose(),
            r.row(1).transpose(),
            r.row(2).transpose(),
        );
        let (a, w) = (&self.along, &self.wind_ned);
        let axes = BodyAxes {
            e: north * a.x + east * a.y,
            l: east * a.x - north * a.y,
            d: down,
            w: north * w.x + east * w.y + down * w.z,
        };
        let n = offsets_body_m.len().min(out.len());
        #[cfg(target_arch = "x86_64")]
        let done = axes.winds_sse2(
            pat,
            xi_cv,
            density_kg_m3,
            &offsets_body_m[..n],
            &mut out[..n],
        );
        #[cfg(not(target_arch = "x86_64"))]
        let done = 0;
        for (r, o) in offsets_body_m[done..n].iter().zip(&mut out[done..n]) {
            *o = (density_kg_m3, axes.wind(pat, xi_cv, r));
        }
    }

    fn step_done(&mut self, t: f64, position_ned_m: &Vector3<f64>) {
        let xi = self.xi_m(position_ned_m, t);
        let reach = self.reach_m;
        if let Some(p) = &mut self.pattern {
            p.extend_to(xi + reach + MARGIN_M);
            p.drop_before(xi - reach - MARGIN_M);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_arithmetic_ln_and_exp_match_std() {
        for i in 1..20_000 {
            let x = (i as f64 * 0.37).powi(3) * 1e-6;
            let (a, b) = (ln(x), x.ln());
            assert!(
                (a - b).abs() <= 4e-16 * b.abs().max(1.0),
                "ln {x}: {a} vs {b}"
            );
            let y = (i as f64 - 10_000.0) * 0.07;
            let (a, b) = (exp(y), y.exp());
            assert!((a - b).abs() <= 4e-15 * b, "exp {y}: {a} vs {b}");
        }
    }

    /// The discretisation against the closed form for the first-order filter: Phi = e^(-dx/L),
    /// Q = sigma^2 (1 - Phi^2) (the exact discrete Ornstein-Uhlenbeck process).
    #[test]
    fn first_order_discretisation_is_exact() {
        let sc = Scales {
            sigma_m_s: [1.5, 1.0, 1.0],
            length_m: [200.0, 100.0, 100.0],
        };
        let d = Discrete::new(&FormingFilter::of(SpectrumModel::Dryden, &sc, 0), 1.0);
        let phi = (-1.0f64 / 200.0).exp();
        assert!((d.phi[0][0] - phi).abs() < 1e-15);
        // y = c x: variance of one step's noise in y.
        let q = (d.c[0] * d.g[0][0]).powi(2);
        assert!(
            (q - 1.5f64.powi(2) * (1.0 - phi * phi)).abs() < 1e-13,
            "{q}"
        );
    }
    /// The paired (SSE2) winds at body points against the point-by-point ones, bit for bit:
    /// pairs inside the pattern, pairs with one or both points beyond its ends (held there), and
    /// points exactly on grid nodes.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn paired_body_winds_are_the_point_by_point_ones_bit_for_bit() {
        let field = WindField {
            atmosphere: Atmosphere::Fixed { density_kg_m3: 1.2 },
            wind_ned_m_s: Vector3::new(2.0, 1.0, 0.0),
            profile: None,
            turbulence: Some(TurbulenceSpec {
                model: SpectrumModel::VonKarman,
                scales: mil_scales(SpectrumModel::VonKarman, Intensity::Severe, 300.0).unwrap(),
                seed: 11,
            }),
            reference_altitude_m: 300.0,
            gusts: vec![],
        };
        let start = State {
            velocity_m_s: Vector3::new(10.0, 0.0, 0.0),
            position_ned_m: Vector3::new(0.0, 0.0, -300.0),
            ..State::rest()
        };
        let air = TurbulentAir::new(&field, &start, 60.0).unwrap();
        let pat = air.pattern.as_ref().unwrap();
        let axes = BodyAxes {
            e: Vector3::new(0.96, 0.2, -0.19),
            l: Vector3::new(-0.2, 0.97, 0.05),
            d: Vector3::new(0.19, 0.0, 0.98),
            w: Vector3::new(1.5, -0.3, 0.2),
        };
        let xi_cv = 12.34;
        let node = (pat.xi_first + 40.0 * pat.dx - xi_cv) / axes.e.x;
        let offsets: Vec<Vector3<f64>> = [
            (-30.0, 2.0, 1.0),
            (-25.0, -2.0, 0.5),
            (node, 0.0, 0.0),
            (5.0, 0.0, -3.0),
            (1e4, 0.0, 0.0),
            (-20.0, 1.0, 1.0),
            (-1e4, 0.0, 0.0),
            (1e4, 1.0, 0.0),
            (3.0, 3.0, 3.0),
        ]
        .into_iter()
        .map(|(x, y, z)| Vector3::new(x, y, z))
        .collect();
        let mut out = vec![(0.0, Vector3::zeros()); offsets.len()];
        let done = axes.winds_sse2(pat, xi_cv, 1.2, &offsets, &mut out);
        assert_eq!(done, 8);
        for (r, (rho, w)) in offsets.iter().zip(&out).take(done) {
            assert_eq!(*rho, 1.2);
            assert_eq!(
                w.map(f64::to_bits),
                axes.wind(pat, xi_cv, r).map(f64::to_bits),
                "{r}"
            );
        }
    }
}
