//! Inlined elementary functions for the state-derivative path: a call into libm forces every live
//! floating-point register to be spilled around it, which costs more than the function itself.
//! The polynomials, rational approximations and range reductions are those of the Cephes library
//! (S. L. Moshier, public domain), accurate to double precision: tested against `std`.

const T3P8: f64 = 2.414_213_562_373_095; // tan(3 pi / 8)
const MOREBITS: f64 = 6.123_233_995_736_766e-17;
pub(crate) const P: [f64; 5] = [
    -8.750_608_600_031_904e-1,
    -1.615_753_718_733_365e1,
    -7.500_855_792_314_705e1,
    -1.228_866_684_490_136e2,
    -6.485_021_904_942_025e1,
];
pub(crate) const Q: [f64; 5] = [
    2.485_846_490_142_306e1,
    1.650_270_098_316_988_6e2,
    4.328_810_604_912_903e2,
    4.853_903_996_359_137e2,
    1.945_506_571_482_614e2,
];

/// Largest |x| for which [`atan_small`] needs no range reduction.
pub const ATAN_SMALL_MAX: f64 = 0.66;

/// atan(x) for |x| <= ATAN_SMALL_MAX: the core of [`atan`] without its range reduction.
#[inline]
pub fn atan_small(x: f64) -> f64 {
    let z = x * x;
    let p = (((P[0] * z + P[1]) * z + P[2]) * z + P[3]) * z + P[4];
    let q = ((((z + Q[0]) * z + Q[1]) * z + Q[2]) * z + Q[3]) * z + Q[4];
    x * (z * p / q) + x
}

/// atan(x) for finite x.
#[inline]
pub fn atan(x: f64) -> f64 {
    let a = x.abs();
    let (y0, t, more) = if a > T3P8 {
        (std::f64::consts::FRAC_PI_2, -1.0 / a, MOREBITS)
    } else if a > 0.66 {
        (
            std::f64::consts::FRAC_PI_4,
            (a - 1.0) / (a + 1.0),
            0.5 * MOREBITS,
        )
    } else {
        (0.0, a, 0.0)
    };
    let z = t * t;
    let p = (((P[0] * z + P[1]) * z + P[2]) * z + P[3]) * z + P[4];
    let q = ((((z + Q[0]) * z + Q[1]) * z + Q[2]) * z + Q[3]) * z + Q[4];
    let r = y0 + (t * (z * p / q) + t + more);
    r.copysign(x)
}

// Cephes sin.c: sin x = x + x^3 S(x^2), cos x = 1 - x^2/2 + x^4 C(x^2) on |x| <= pi/4.
const SIN: [f64; 6] = [
    1.589_623_015_765_465_7e-10,
    -2.505_074_776_285_780_7e-8,
    2.755_731_362_138_572_5e-6,
    -1.984_126_982_958_954e-4,
    8.333_333_333_322_118e-3,
    -1.666_666_666_666_663e-1,
];
const COS: [f64; 6] = [
    -1.135_853_652_138_768_2e-11,
    2.087_570_084_197_473e-9,
    -2.755_731_417_929_674e-7,
    2.480_158_728_885_170_5e-5,
    -1.388_888_888_887_305_6e-3,
    4.166_666_666_666_659e-2,
];
// pi/2 in three parts (Cephes' DP1..DP3 doubled): k * PIO2_1 is exact for the |k| used here.
const PIO2_1: f64 = 1.570_796_251_296_997;
const PIO2_2: f64 = 7.549_789_415_861_596e-8;
const PIO2_3: f64 = 5.390_302_858_158_119e-15;

/// x = k pi/2 + r with |r| <= pi/4: (k, r, r^2).
#[inline(always)]
fn reduce_quadrant(x: f64) -> (i64, f64, f64) {
    // Nearest integer by truncation (f64::round is a libm call on baseline x86-64).
    let y = x * std::f64::consts::FRAC_2_PI;
    let ki = (y + 0.5f64.copysign(y)) as i64;
    let k = ki as f64;
    let r = ((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
    (ki, r, r * r)
}

#[inline(always)]
fn sin_poly(r: f64, z: f64) -> f64 {
    let sp = ((((SIN[0] * z + SIN[1]) * z + SIN[2]) * z + SIN[3]) * z + SIN[4]) * z + SIN[5];
    r + r * z * sp
}

#[inline(always)]
fn cos_poly(z: f64) -> f64 {
    let cp = ((((COS[0] * z + COS[1]) * z + COS[2]) * z + COS[3]) * z + COS[4]) * z + COS[5];
    1.0 - 0.5 * z + z * z * cp
}

/// sin x, as [`sin_cos`]'s first value but evaluating one polynomial.
#[inline]
pub fn sin(x: f64) -> f64 {
    let (ki, r, z) = reduce_quadrant(x);
    let v = if ki & 1 == 0 {
        sin_poly(r, z)
    } else {
        cos_poly(z)
    };
    if ki & 2 == 0 {
        v
    } else {
        -v
    }
}

/// (sin x, cos x) for |x| up to a few thousand (the reduction keeps full accuracy while
/// k * PIO2_1 is exact); angles here are control deflections and vectoring, within +-pi.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let (ki, r, z) = reduce_quadrant(x);
    let (s, c) = (sin_poly(r, z), cos_poly(z));
    match ki & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn matches_std_atan_to_a_few_ulp() {
        let mut worst: f64 = 0.0;
        for i in -200_000..=200_000 {
            let x = (i as f64 / 2000.0).powi(3); // dense near 0, out to 1e6
            let (a, b) = (super::atan(x), x.atan());
            worst = worst.max((a - b).abs() / b.abs().max(1e-300));
        }
        assert!(worst < 4.0 * f64::EPSILON, "worst relative error {worst}");
        assert_eq!(super::atan(0.0), 0.0);
        // The unreduced core on its range, and odd.
        let mut worst: f64 = 0.0;
        for i in 1..=66_000 {
            let x = i as f64 * 1e-5;
            let (a, b) = (super::atan_small(x), x.atan());
            worst = worst.max((a - b).abs() / b);
            assert_eq!(super::atan_small(-x), -a);
        }
        assert!(
            worst < 4.0 * f64::EPSILON,
            "atan_small: worst relative error {worst}"
        );
        assert_eq!(super::atan_small(0.0), 0.0);
    }

    #[test]
    fn sin_cos_match_std_to_a_few_ulp() {
        // Absolute error against std, scaled by epsilon: both are within an ulp or two of exact.
        let (mut ws, mut wc): (f64, f64) = (0.0, 0.0);
        for i in -400_000..=400_000 {
            let x = i as f64 * 1e-5 * std::f64::consts::PI; // -4 pi .. 4 pi
            let (s, c) = super::sin_cos(x);
            ws = ws.max((s - x.sin()).abs());
            wc = wc.max((c - x.cos()).abs());
        }
        assert!(
            ws < 2.0 * f64::EPSILON && wc < 2.0 * f64::EPSILON,
            "sin {ws:e} cos {wc:e}"
        );
        assert_eq!(super::sin_cos(0.0), (0.0, 1.0));
        for i in -40_000..=40_000 {
            let x = i as f64 * 1e-4 * std::f64::consts::PI;
            assert_eq!(super::sin(x), super::sin_cos(x).0, "{x}");
        }
        // Relative accuracy near zero, where an absolute bound says nothing.
        let x = 1e-9;
        assert!((super::sin_cos(x).0 - x.sin()).abs() <= f64::EPSILON * x);
    }
}
