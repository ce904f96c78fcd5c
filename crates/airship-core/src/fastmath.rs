//! A branch-light arctangent for the per-step fin incidence (libm's atan2 is several times slower).
//! The rational approximation and range reduction are those of the Cephes library's `atan`
//! (S. L. Moshier, public domain), accurate to double precision: tested against `f64::atan`.

const T3P8: f64 = 2.414_213_562_373_095_0; // tan(3 pi / 8)
const MOREBITS: f64 = 6.123_233_995_736_766e-17;
const P: [f64; 5] = [
    -8.750_608_600_031_904e-1,
    -1.615_753_718_733_365e1,
    -7.500_855_792_314_705e1,
    -1.228_866_684_490_136e2,
    -6.485_021_904_942_025e1,
];
const Q: [f64; 5] = [
    2.485_846_490_142_306e1,
    1.650_270_098_316_988_6e2,
    4.328_810_604_912_903e2,
    4.853_903_996_359_137e2,
    1.945_506_571_482_614e2,
];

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
    }
}
