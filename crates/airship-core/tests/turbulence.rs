//! Turbulence, gusts and shear (airship_core::turbulence): the generated field against the
//! models' closed forms, the gust's shape and timing along the hull, the shear profile, and the
//! model in a field that happens to be uniform against the steady-wind result.

mod common;

use airship_core::atmosphere::Atmosphere;
use airship_core::sim::{self, InputPlan, Integrator};
use airship_core::trim::{self, TrimRequest};
use airship_core::turbulence::{
    self, FormingFilter, Gust, Intensity, Scales, SpectrumModel, TurbulenceSpec, TurbulentAir,
    WindField, WindProfile,
};
use airship_core::{AirSample, Environment, Inputs, Model, State, SteadyAir};
use nalgebra::{UnitQuaternion, Vector3};
use std::f64::consts::PI;

fn field(m: &Model) -> WindField {
    WindField {
        atmosphere: Atmosphere::Fixed {
            density_kg_m3: m.air_density_kg_m3(),
        },
        wind_ned_m_s: Vector3::zeros(),
        profile: None,
        turbulence: None,
        reference_altitude_m: 300.0,
        gusts: vec![],
    }
}

fn cruise(m: &Model) -> (State, Inputs) {
    let tr = trim::trim(m, &TrimRequest::level(m, 12.861)).unwrap();
    let mut s = tr.state;
    s.position_ned_m = Vector3::new(0.0, 0.0, -300.0);
    (s, tr.inputs)
}

/// A straight, level flight along north at 10 m/s (for the field alone).
fn northward() -> State {
    State {
        velocity_m_s: Vector3::new(10.0, 0.0, 0.0),
        position_ned_m: Vector3::new(0.0, 0.0, -300.0),
        ..State::rest()
    }
}

fn scales(l: f64) -> Scales {
    Scales {
        sigma_m_s: [1.0, 1.0, 1.0],
        length_m: [l, l, l],
    }
}

/// One long record of the three components on the generator's own grid.
fn record(model: SpectrumModel, l: f64, seed: u64, n: usize) -> (Vec<[f64; 3]>, f64) {
    let m = common::skyship();
    let mut f = field(&m);
    f.turbulence = Some(TurbulenceSpec {
        model,
        scales: scales(l),
        seed,
    });
    let mut air = TurbulentAir::new(&f, &northward(), 40.0).unwrap();
    air.pattern_samples(0.0, n).unwrap()
}

/// Welch estimate of the one-sided spectrum Φ(Ω) (∫₀^∞ Φ dΩ = variance) of component k at the
/// DFT bins `bins` of Hann-windowed segments of `seg` samples, no overlap.
fn welch(x: &[[f64; 3]], k: usize, dx: f64, seg: usize, bins: &[usize]) -> Vec<f64> {
    let w: Vec<f64> = (0..seg)
        .map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / seg as f64).cos())
        .collect();
    let w2: f64 = w.iter().map(|v| v * v).sum();
    let segs = x.len() / seg;
    let mut out = vec![0.0; bins.len()];
    for (b, o) in bins.iter().zip(&mut out) {
        let (c, s): (Vec<f64>, Vec<f64>) = (0..seg)
            .map(|i| {
                let a = 2.0 * PI * (*b as f64) * i as f64 / seg as f64;
                (a.cos() * w[i], a.sin() * w[i])
            })
            .unzip();
        let mut acc = 0.0;
        for j in 0..segs {
            let y = &x[j * seg..(j + 1) * seg];
            let (mut re, mut im) = (0.0, 0.0);
            for i in 0..seg {
                re += y[i][k] * c[i];
                im += y[i][k] * s[i];
            }
            acc += re * re + im * im;
        }
        // Two-sided S = dx |X|^2 / (2 pi sum w^2); one-sided doubles it.
        *o = 2.0 * dx * acc / segs as f64 / (2.0 * PI * w2);
    }
    out
}

fn variance(x: &[[f64; 3]], k: usize) -> f64 {
    let n = x.len() as f64;
    let mean = x.iter().map(|v| v[k]).sum::<f64>() / n;
    x.iter().map(|v| (v[k] - mean).powi(2)).sum::<f64>() / n
}

#[test]
fn dryden_variances_and_spectra_match_the_closed_forms() {
    // L = 16 m on a 1 m grid (the generator's spacing is min(L/16, 1 m)), 2^21 samples: a record
    // of T = 1.3e5 L. Statistical tolerances: the sample variance of a Gaussian process has
    // relative standard deviation sqrt(2 ∫ρ² dr / T) (ρ the correlation): ∫ρ² = L for the
    // longitudinal form e^{-r/L}, 5L/8 for the lateral (1 - r/2L) e^{-r/L}, so 0.4 % at most;
    // 2 % is five of those. Spectra: 512 Hann segments of 4096 samples, each bin's estimate has
    // relative standard deviation 1/sqrt(512) = 4.4 %; averaged over 9 adjacent bins (Hann makes
    // neighbours correlated: about 5 independent) it is about 2 %; 10 % is five of those. The
    // window's smoothing and the grid's aliasing bias it by less than 1 % at these frequencies
    // (L Ω from 0.3 to 3, the bins at least 12 from zero, Φ falling as Ω⁻² beyond).
    let l = 16.0;
    let (x, dx) = record(SpectrumModel::Dryden, l, 7, 1 << 21);
    assert_eq!(dx, 1.0);
    let sc = scales(l);
    for k in 0..3 {
        let v = variance(&x, k);
        assert!((v - 1.0).abs() < 0.02, "component {k}: variance {v}");
    }
    let seg = 4096;
    for lo in [0.3, 1.0, 3.0] {
        let centre = (lo / l * seg as f64 * dx / (2.0 * PI)).round() as usize;
        let bins: Vec<usize> = (centre - 4..=centre + 4).collect();
        for k in 0..3 {
            let est = welch(&x, k, dx, seg, &bins);
            let got: f64 = est.iter().sum::<f64>() / bins.len() as f64;
            let want: f64 = bins
                .iter()
                .map(|b| {
                    let om = 2.0 * PI * *b as f64 / (seg as f64 * dx);
                    turbulence::spectrum(SpectrumModel::Dryden, &sc, k, om)
                })
                .sum::<f64>()
                / bins.len() as f64;
            assert!(
                (got / want - 1.0).abs() < 0.10,
                "component {k} at L Omega = {lo}: {got} vs {want}"
            );
        }
    }
}

#[test]
fn von_karman_spectra_match_their_approximations_and_the_exact_forms() {
    // The forming filters are MIL-HDBK-1797's rational approximations of von Kármán's spectra.
    // (a) They follow the exact spectra within 3 % for L Ω ≤ 10 (a property of the published
    // coefficients: 0.97 to 1.02 by direct evaluation).
    let sc = scales(100.0);
    for k in [0, 2] {
        let f = FormingFilter::of(SpectrumModel::VonKarman, &sc, k);
        for lo in [0.01, 0.1, 0.3, 1.0, 3.0, 10.0] {
            let om = lo / 100.0;
            let r = f.spectrum(om) / turbulence::spectrum(SpectrumModel::VonKarman, &sc, k, om);
            assert!(
                (r - 1.0).abs() < 0.035,
                "component {k} at L Omega = {lo}: ratio {r}"
            );
        }
    }
    // (b) The generated record follows the approximations: variance 0.9687 σ² (u) and 0.9623 σ²
    // (v, w), the integrals of the approximations' spectra by independent quadrature (tan
    // substitution, 2e5 points), within the statistical tolerance argued in the Dryden test
    // (2 %); spectra within 10 %, as there.
    let l = 16.0;
    let (x, dx) = record(SpectrumModel::VonKarman, l, 11, 1 << 21);
    for (k, want) in [(0, 0.9687), (1, 0.9623), (2, 0.9623)] {
        let v = variance(&x, k);
        assert!((v / want - 1.0).abs() < 0.02, "component {k}: variance {v}");
    }
    let seg = 4096;
    let sc = scales(l);
    for lo in [0.3, 1.0, 3.0] {
        let centre = (lo / l * seg as f64 * dx / (2.0 * PI)).round() as usize;
        let bins: Vec<usize> = (centre - 4..=centre + 4).collect();
        for k in 0..3 {
            let f = FormingFilter::of(SpectrumModel::VonKarman, &sc, k);
            let got = welch(&x, k, dx, seg, &bins).iter().sum::<f64>() / 9.0;
            let want = bins
                .iter()
                .map(|b| f.spectrum(2.0 * PI * *b as f64 / (seg as f64 * dx)))
                .sum::<f64>()
                / 9.0;
            assert!(
                (got / want - 1.0).abs() < 0.10,
                "component {k} at L Omega = {lo}: {got} vs {want}"
            );
        }
    }
}

#[test]
fn intensities_and_scales_follow_mil_f_8785c() {
    // Low altitude, 300 m = 984.25 ft, moderate: the standard's formulas evaluated here with std's
    // powf; σ_w = 0.1 W20 = 3 kt.
    let h = 300.0 / 0.3048;
    let k: f64 = 0.177 + 0.000823 * h;
    let s = turbulence::mil_scales(SpectrumModel::Dryden, Intensity::Moderate, 300.0).unwrap();
    let sw = 3.0 * 1852.0 / 3600.0;
    assert!((s.sigma_m_s[2] - sw).abs() < 1e-12);
    assert!((s.sigma_m_s[0] - sw / k.powf(0.4)).abs() < 1e-12);
    assert!((s.length_m[0] - h / k.powf(1.2) * 0.3048).abs() < 1e-9);
    assert!((s.length_m[2] - 300.0).abs() < 1e-9);
    // 5000 ft, moderate (10⁻³): Fig. 7 between 3750 ft (10.6 ft/s) and 7500 ft (10.1 ft/s);
    // L = 1750 ft (Dryden), 2500 ft (von Kármán).
    let want = (10.6 - 0.5 * 1250.0 / 3750.0) * 0.3048;
    let s = turbulence::mil_scales(SpectrumModel::Dryden, Intensity::Moderate, 5000.0 * 0.3048)
        .unwrap();
    assert!((s.sigma_m_s[0] - want).abs() < 1e-12, "{:?}", s);
    assert!((s.length_m[1] - 1750.0 * 0.3048).abs() < 1e-9);
    let s = turbulence::mil_scales(SpectrumModel::VonKarman, Intensity::Severe, 5000.0 * 0.3048)
        .unwrap();
    assert!((s.length_m[0] - 2500.0 * 0.3048).abs() < 1e-9);
    // Severe (10⁻⁵) at 3750 ft exactly: 23.0 ft/s.
    let s =
        turbulence::mil_scales(SpectrumModel::Dryden, Intensity::Severe, 3750.0 * 0.3048).unwrap();
    assert!((s.sigma_m_s[2] - 23.0 * 0.3048).abs() < 1e-12);
    // Between 1000 and 2000 ft: halfway between the two models' values.
    let a =
        turbulence::mil_scales(SpectrumModel::Dryden, Intensity::Light, 1000.0 * 0.3048).unwrap();
    let b =
        turbulence::mil_scales(SpectrumModel::Dryden, Intensity::Light, 2000.0 * 0.3048).unwrap();
    let c =
        turbulence::mil_scales(SpectrumModel::Dryden, Intensity::Light, 1500.0 * 0.3048).unwrap();
    assert!((c.sigma_m_s[2] - 0.5 * (a.sigma_m_s[2] + b.sigma_m_s[2])).abs() < 1e-12);
    // Outside the standard's range: none.
    assert!(turbulence::mil_scales(SpectrumModel::Dryden, Intensity::Light, 1.0).is_none());
}

#[test]
fn the_same_seed_gives_the_same_field_and_another_seed_another() {
    let (a, _) = record(SpectrumModel::Dryden, 50.0, 42, 5000);
    let (b, _) = record(SpectrumModel::Dryden, 50.0, 42, 5000);
    let (c, _) = record(SpectrumModel::Dryden, 50.0, 43, 5000);
    assert_eq!(a, b);
    assert!(a.iter().zip(&c).all(|(x, y)| x != y));
}

#[test]
fn the_pattern_is_frozen_the_tail_sees_what_the_nose_saw() {
    // Taylor's hypothesis: a point 20 m behind another along the track sees, 2 s later at
    // 10 m/s, the same wind (exactly: the same ξ), also in a steady wind that carries the pattern.
    let m = common::skyship();
    let mut f = field(&m);
    f.wind_ned_m_s = Vector3::new(3.0, 1.0, 0.0);
    f.turbulence = Some(TurbulenceSpec {
        model: SpectrumModel::Dryden,
        scales: scales(30.0),
        seed: 1,
    });
    let mut s = northward();
    s.velocity_m_s.x = 13.0; // 10 m/s through the air along north, 3 m/s of tailwind
    let air = TurbulentAir::new(&f, &s, 40.0).unwrap();
    let (e, _, wc) = air.axes();
    assert!((e - Vector3::new(10.0, -1.0, 0.0).normalize()).norm() < 1e-12);
    for i in 0..50 {
        let t = i as f64 * 0.3;
        let nose = Vector3::new(10.0, 0.0, -300.0) + (e * 10.0 + wc) * t;
        let tail = nose - e * 20.0 + (e * 10.0 + wc) * 2.0;
        let (a, b) = (air.air(&nose, t), air.air(&tail, t + 2.0));
        assert!((a.wind_ned_m_s - b.wind_ned_m_s).norm() < 1e-12);
    }
    // And the turbulence varies along the way (the test above is not of a constant).
    let w0 = air.air(&Vector3::new(0.0, 0.0, -300.0), 0.0).wind_ned_m_s;
    let w1 = air.air(&Vector3::new(200.0, 0.0, -300.0), 0.0).wind_ned_m_s;
    assert!((w0 - w1).norm() > 1e-3);
}

#[test]
fn a_gust_has_the_one_minus_cosine_shape_and_arrives_at_its_start_time() {
    // A vehicle at 10 m/s meets the front at start_s; the CV then sees
    // (v_m/2)(1 - cos(2π V (t - start)/ℓ)), and a point 20 m behind it 2 s later.
    let m = common::skyship();
    let mut f = field(&m);
    f.gusts = vec![Gust {
        direction_ned: Vector3::new(0.0, 0.0, -2.0),
        amplitude_m_s: 3.0,
        length_m: 40.0,
        start_s: 5.0,
    }];
    let s0 = northward();
    let air = TurbulentAir::new(&f, &s0, 40.0).unwrap();
    for i in 0..200 {
        let t = i as f64 * 0.05;
        let cv = s0.position_ned_m + Vector3::new(10.0 * t, 0.0, 0.0);
        let sx = 10.0 * (t - 5.0);
        let want = if sx > 0.0 && sx < 40.0 {
            1.5 * (1.0 - (2.0 * PI * sx / 40.0).cos())
        } else {
            0.0
        };
        let got = air.air(&cv, t);
        assert!((got.wind_ned_m_s - Vector3::new(0.0, 0.0, -want)).norm() < 1e-12);
        // Frozen in still air: the air particles do not accelerate.
        assert_eq!(got.wind_acceleration_ned_m_s2, Vector3::zeros());
        let behind = cv - Vector3::new(20.0, 0.0, 0.0);
        let sb = sx - 20.0;
        let want_b = if sb > 0.0 && sb < 40.0 {
            1.5 * (1.0 - (2.0 * PI * sb / 40.0).cos())
        } else {
            0.0
        };
        assert!((air.air(&behind, t).wind_ned_m_s.z + want_b).abs() < 1e-12);
    }
}

#[test]
fn the_shear_profiles_follow_their_laws() {
    let m = common::skyship();
    let mut f = field(&m);
    f.wind_ned_m_s = Vector3::new(0.0, 10.0, 0.0);
    f.reference_altitude_m = 10.0;
    let at = |f: &WindField, h: f64| {
        let air = TurbulentAir::new(f, &northward(), 40.0).unwrap();
        air.air(&Vector3::new(0.0, 0.0, -h), 0.0)
    };
    f.profile = Some(WindProfile::Power {
        exponent: 1.0 / 7.0,
        reference_height_m: 10.0,
    });
    for h in [0.5, 10.0, 50.0, 300.0] {
        let want = 10.0 * (h / 10.0f64).powf(1.0 / 7.0);
        assert!(
            (at(&f, h).wind_ned_m_s.y - want).abs() < 1e-12 * want.max(1.0),
            "{h}"
        );
    }
    assert_eq!(at(&f, -1.0).wind_ned_m_s, Vector3::zeros());
    f.profile = Some(WindProfile::Log {
        roughness_length_m: 0.03,
        reference_height_m: 10.0,
    });
    for h in [0.5, 10.0, 50.0, 300.0] {
        let want = 10.0 * (h / 0.03f64).ln() / (10.0f64 / 0.03).ln();
        assert!(
            (at(&f, h).wind_ned_m_s.y - want).abs() < 1e-12 * want,
            "{h}"
        );
    }
    // A horizontal wind's shear does not accelerate the air ((w·∇)W = w_down dW/d(down) = 0);
    // with an upward gust of 2 m/s there, Dw/Dt = -w_down dW/dh = 2 dW/dh (log law:
    // dW/dh = 10 / (h ln(h_ref/z0))).
    assert_eq!(at(&f, 50.0).wind_acceleration_ned_m_s2, Vector3::zeros());
    f.gusts = vec![Gust {
        direction_ned: Vector3::new(0.0, 0.0, -1.0),
        amplitude_m_s: 2.0,
        length_m: 100.0,
        start_s: 0.0,
    }];
    let air = TurbulentAir::new(&f, &northward(), 40.0).unwrap();
    // The front is at the CV at t = 0; 50 m into the gust is its peak.
    let (e, _, _) = air.axes();
    let a = air.air(&(e * 50.0 + Vector3::new(0.0, 0.0, -50.0)), 0.0);
    assert!((a.wind_ned_m_s.z + 2.0).abs() < 1e-12);
    let want = 2.0 * 10.0 / (50.0 * (10.0f64 / 0.03).ln());
    assert!((a.wind_acceleration_ned_m_s2.y - want).abs() < 1e-12);
}

/// Air given point by point that is the same everywhere: a SteadyAir the model must sample at
/// the fins and along the hull.
struct SampledEverywhere(SteadyAir);
impl Environment for SampledEverywhere {
    fn air(&self, p: &Vector3<f64>, t: f64) -> AirSample {
        self.0.air(p, t)
    }
}

fn states() -> Vec<State> {
    [
        ([12.0, 0.5, 0.8], [0.01, -0.02, 0.03], (0.05, 0.1, 0.3)),
        ([-6.0, 2.0, -1.0], [0.2, 0.1, -0.3], (-0.4, 0.2, 2.0)),
        ([25.0, -4.0, 6.0], [0.0, 0.0, 0.1], (0.0, -0.3, -1.0)),
    ]
    .into_iter()
    .map(|(v, w, (r, p, y))| State {
        velocity_m_s: Vector3::from(v),
        omega_rad_s: Vector3::from(w),
        attitude: UnitQuaternion::from_euler_angles(r, p, y),
        position_ned_m: Vector3::new(100.0, -50.0, -300.0),
    })
    .collect()
}

#[test]
fn hull_panels_in_a_uniform_field_equal_the_cv_sampled_crossflow() {
    // The crossflow region's panels each sample the air; with the same wind everywhere they sum
    // to the paper's single-station construction. Tolerance 1e-13 relative: the panels' integrals
    // are the whole's on the same quadrature nodes, summed in another order.
    let mut spec = common::skyship_spec();
    spec.environment.wind_ned_m_s = [4.0, -3.0, 0.5];
    let m = Model::new(&spec).unwrap();
    let env = SampledEverywhere(m.steady_air());
    let u = Inputs::default();
    for s in states() {
        let a = m.terms_in(&env, 0.0, &s, &u).hull_viscous;
        let b = m.terms(&s, &u).hull_viscous;
        let scale = b.force.norm() + b.moment.norm();
        assert!(scale > 1.0);
        let d = (a.force - b.force).norm() + (a.moment - b.moment).norm();
        assert!(d < 1e-13 * scale, "{a:?} vs {b:?}");
    }
}

#[test]
fn a_field_without_turbulence_or_gusts_is_the_steady_wind_result() {
    // TurbulentAir with only the steady wind, sampled on the non-uniform path (hull panels, each
    // fin): the derivative equals the model's own steady wind to 1e-12 relative (per-fin and
    // batched fin flows agree to rounding), and a 20 s flight ends in the same state to 1e-9.
    let mut spec = common::skyship_spec();
    spec.environment.wind_ned_m_s = [4.0, -3.0, 0.0];
    let m = Model::new(&spec).unwrap();
    let mut f = field(&m);
    f.wind_ned_m_s = Vector3::new(4.0, -3.0, 0.0);
    let (s0, u0) = cruise(&m);
    let air = TurbulentAir::new(&f, &s0, 40.0).unwrap();
    for s in states() {
        let a = m.accelerations_in(&air, 1.0, &s, &u0);
        let b = m.accelerations(&s, &u0);
        assert!((a - b).norm() < 1e-12 * b.norm(), "{a} vs {b}");
    }
    let plan = InputPlan {
        base: u0,
        ..InputPlan::default()
    };
    let rk4 = Integrator::Rk4 { step_s: 0.05 };
    let (want, _) = sim::fly(&m, &s0, &plan, rk4, 20.0).unwrap();
    let mut air = TurbulentAir::new(&f, &s0, 40.0).unwrap();
    let mut ctl = plan.clone();
    let mut got = s0;
    sim::simulate_in(&m, &mut air, &s0, &mut ctl, rk4, 20.0, |_, s, _| {
        got = *s;
        true
    })
    .unwrap();
    assert!((got.velocity_m_s - want.velocity_m_s).norm() < 1e-9);
    assert!((got.position_ned_m - want.position_ned_m).norm() < 1e-9);
}

#[test]
fn an_upward_gust_pitches_the_nose_up_at_the_cv_and_down_at_the_fins() {
    // A 10 m upward 1-cos gust of 2 m/s meets the Skyship-500 trimmed at 25 kt. Expected from the
    // terms' closed forms: at the CV the air-relative w rises, and the Munk moment
    // M_y = u w (m33 - m11) (Eq. 6) turns the nose up; when the gust is over the fins their normal
    // force points up at x < 0, a nose-down moment. Timing: the gust's peak is at the CV at
    // start + (ℓ/2)/V and at the fins' reference point (|x_f| + ℓ/2)/V later; before the front
    // reaches the CV (the foremost point sampled) nothing changes at all.
    let m = common::skyship();
    let (s0, u0) = cruise(&m);
    let v = 12.861;
    let mut f = field(&m);
    f.gusts = vec![Gust {
        direction_ned: Vector3::new(0.0, 0.0, -1.0),
        amplitude_m_s: 2.0,
        length_m: 10.0,
        start_s: 5.0,
    }];
    let xf = m.fins()[0].aero.geom.reference_point_m.x;
    assert!(xf < -10.0, "the fins lie aft of the CV: {xf}");
    let air = TurbulentAir::new(&f, &s0, 40.0).unwrap();
    // The reference is the same still air on the same (non-uniform) path, so that the two differ
    // by the gust alone, bit for bit where it is absent.
    let steady = SampledEverywhere(SteadyAir {
        density_kg_m3: m.air_density_kg_m3(),
        wind_ned_m_s: Vector3::zeros(),
    });
    // Pitch acceleration along the undisturbed straight path.
    let qdot = |env: &dyn Environment, t: f64| {
        let mut s = s0;
        s.position_ned_m += s0.attitude.transform_vector(&s0.velocity_m_s) * t;
        m.accelerations_in(env, t, &s, &u0)[4]
    };
    let dq = |t: f64| qdot(&air, t) - qdot(&steady, t);
    for t in [0.0, 2.0, 4.99, 5.0] {
        assert_eq!(dq(t), 0.0, "at {t} s, before the front reaches the CV");
    }
    let at_cv = 5.0 + 5.0 / v;
    let at_fins = 5.0 + (-xf + 5.0) / v;
    assert!(
        dq(at_cv) > 0.0,
        "nose up with the gust at the CV: {}",
        dq(at_cv)
    );
    assert!(
        dq(at_fins) < 0.0,
        "nose down with the gust at the fins: {}",
        dq(at_fins)
    );
    // Flown: q leaves its trim value only after the front reaches the CV, first nose up.
    let plan = InputPlan {
        base: u0,
        ..InputPlan::default()
    };
    let rk4 = Integrator::Rk4 { step_s: 0.02 };
    let mut base = Vec::new();
    let mut still = steady;
    let mut ctl = plan.clone();
    sim::simulate_in(&m, &mut still, &s0, &mut ctl, rk4, 12.0, |t, s, _| {
        base.push((t, s.omega_rad_s.y));
        true
    })
    .unwrap();
    let mut air = TurbulentAir::new(&f, &s0, 40.0).unwrap();
    let mut ctl = plan.clone();
    let mut i = 0;
    let mut first: Option<(f64, f64)> = None;
    sim::simulate_in(&m, &mut air, &s0, &mut ctl, rk4, 12.0, |t, s, _| {
        let d = s.omega_rad_s.y - base[i].1;
        i += 1;
        if t <= 5.0 {
            assert_eq!(d, 0.0, "at {t} s");
        } else if first.is_none() && d != 0.0 {
            first = Some((t, d));
        }
        true
    })
    .unwrap();
    let (t1, d1) = first.expect("the gust moves q");
    assert!(
        t1 <= 5.0 + 0.02 + 1e-9 && d1 > 0.0,
        "first change at {t1} s: {d1}"
    );
}

/// A field asked point by point only (the trait's default `density_and_wind_at`).
struct OnePointAtATime<'a>(&'a TurbulentAir);
impl Environment for OnePointAtATime<'_> {
    fn air(&self, p: &Vector3<f64>, t: f64) -> AirSample {
        self.0.air(p, t)
    }
}

#[test]
fn the_batched_density_and_wind_are_the_pointwise_air_bit_for_bit() {
    // The model asks for the hull's panels and each batch of fins in one call; the field must
    // give there exactly what `air` gives point by point (ISA density, shear, turbulence and a
    // gust, points inside and beyond the generated pattern), and so must the derivative.
    let m = common::skyship();
    let mut f = field(&m);
    f.atmosphere = Atmosphere::Isa {
        temperature_offset_k: 10.0,
    };
    f.wind_ned_m_s = Vector3::new(3.0, -2.0, 0.0);
    f.profile = Some(WindProfile::Power {
        exponent: 0.143,
        reference_height_m: 10.0,
    });
    f.turbulence = Some(TurbulenceSpec {
        model: SpectrumModel::VonKarman,
        scales: turbulence::mil_scales(SpectrumModel::VonKarman, Intensity::Severe, 300.0).unwrap(),
        seed: 3,
    });
    f.gusts = vec![Gust {
        direction_ned: Vector3::new(0.0, 0.3, -1.0),
        amplitude_m_s: 3.0,
        length_m: 40.0,
        start_s: 1.0,
    }];
    let start = northward();
    let air = TurbulentAir::new(&f, &start, m.hull().length_m).unwrap();
    let points: Vec<Vector3<f64>> = (0..400)
        .map(|k| {
            let k = k as f64;
            Vector3::new(
                -3000.0 + 15.0 * k,
                7.0 * (k * 0.3).sin(),
                -300.0 + 20.0 * (k * 0.7).cos(),
            )
        })
        .collect();
    for t in [0.0, 1.3, 2.0, 4.5] {
        let mut got = vec![(0.0, Vector3::zeros()); points.len()];
        air.density_and_wind_at(&points, t, &mut got);
        for (p, (rho, w)) in points.iter().zip(&got) {
            let want = air.air(p, t);
            assert_eq!(rho.to_bits(), want.density_kg_m3.to_bits(), "{p} {t}");
            assert_eq!(
                w.map(f64::to_bits),
                want.wind_ned_m_s.map(f64::to_bits),
                "{p} {t}"
            );
        }
    }
    let u = Inputs {
        elevator_rad: 0.05,
        thrust_n: 1000.0,
        ..Default::default()
    };
    for s in states() {
        for t in [0.0, 1.3, 2.0] {
            let a = m.derivative_in(&air, t, &s, &u);
            let b = m.derivative_in(&OnePointAtATime(&air), t, &s, &u);
            assert_eq!(a, b, "{t}");
        }
    }
}

/// Turbulence alone in air of one density: the case `TurbulentAir` answers at points fixed in the
/// body from the CV's pattern coordinate instead of point by point.
fn plain_turbulence(m: &Model, seed: u64) -> WindField {
    let mut f = field(m);
    f.wind_ned_m_s = Vector3::new(3.0, -2.0, 0.0);
    f.turbulence = Some(TurbulenceSpec {
        model: SpectrumModel::Dryden,
        scales: turbulence::mil_scales(SpectrumModel::Dryden, Intensity::Severe, 300.0).unwrap(),
        seed,
    });
    f
}

#[test]
fn winds_at_points_fixed_in_the_body_are_the_winds_there_turned_into_body_axes() {
    // Reference: the field at each point placed in NED (`air`), turned into body axes. The field
    // forms xi of a body point as the CV's plus e_b . r and the wind from its axes in body axes:
    // the same sums in another order. Tolerance 1e-11 m/s: a few ulps of xi (<= 1e-12 m at
    // 3 km) times the pattern's slope (severe: under 10 m/s per m on its 1 m grid), and a few ulps
    // of winds under 30 m/s. Points beyond the generated pattern (3 km ahead and behind), an odd
    // count (the paired path's last point is done alone), and a field with a profile, gusts and
    // the standard atmosphere (answered point by point) are included.
    let m = common::skyship();
    let mut full = plain_turbulence(&m, 5);
    full.atmosphere = Atmosphere::Isa {
        temperature_offset_k: -5.0,
    };
    full.profile = Some(WindProfile::Power {
        exponent: 0.143,
        reference_height_m: 10.0,
    });
    full.gusts = vec![Gust {
        direction_ned: Vector3::new(0.0, 0.3, -1.0),
        amplitude_m_s: 3.0,
        length_m: 40.0,
        start_s: 0.5,
    }];
    let offsets: Vec<Vector3<f64>> = (0..13)
        .map(|k| {
            let k = k as f64;
            Vector3::new(
                -40.0 + 7.0 * k,
                3.0 * (k * 0.9).sin(),
                4.0 * (k * 0.4).cos(),
            )
        })
        .chain([
            Vector3::new(3000.0, 0.0, 0.0),
            Vector3::new(-3000.0, 1.0, 0.0),
        ])
        .collect();
    for f in [plain_turbulence(&m, 5), full] {
        let air = TurbulentAir::new(&f, &northward(), m.hull().length_m).unwrap();
        for s in states() {
            for t in [0.0, 0.7, 2.5] {
                let mut got = vec![(0.0, Vector3::zeros()); offsets.len()];
                air.density_and_body_wind_at(&s.position_ned_m, &s.attitude, &offsets, t, &mut got);
                for (r, (rho, w)) in offsets.iter().zip(&got) {
                    let want = air.air(&(s.position_ned_m + s.attitude * r), t);
                    let want_b = s.attitude.inverse_transform_vector(&want.wind_ned_m_s);
                    assert_eq!(*rho, want.density_kg_m3);
                    assert!((w - want_b).norm() < 1e-11, "{r} {t}: {w} vs {want_b}");
                }
            }
        }
    }
}

#[test]
fn the_derivative_in_plain_turbulence_is_the_one_from_the_field_point_by_point() {
    // The model in the field answered at body points (the fast path) against the same field
    // asked one NED point at a time. Tolerance 1e-12 relative to the accelerations: the winds
    // agree to 1e-11 m/s (previous test) at airspeeds of 10-25 m/s.
    let m = common::skyship();
    let air = TurbulentAir::new(&plain_turbulence(&m, 9), &northward(), m.hull().length_m).unwrap();
    let u = Inputs {
        elevator_rad: 0.05,
        rudder_rad: -0.1,
        thrust_n: 1000.0,
        ..Default::default()
    };
    for s in states() {
        for t in [0.0, 1.3, 2.0] {
            let a = m.accelerations_in(&air, t, &s, &u);
            let b = m.accelerations_in(&OnePointAtATime(&air), t, &s, &u);
            assert!((a - b).norm() <= 1e-12 * b.norm(), "{t}: {a} vs {b}");
        }
    }
}

/// A vertical wind that grows northwards (1/s per metre north, times the position), with a
/// steady northerly component: air that is not uniform along the hull, simple enough to sample
/// by hand.
struct RisingNorthwards {
    rho: f64,
    north_m_s: f64,
}
impl Environment for RisingNorthwards {
    fn air(&self, p: &Vector3<f64>, _t: f64) -> AirSample {
        AirSample {
            wind_ned_m_s: Vector3::new(self.north_m_s, 0.0, -0.05 * p.x),
            ..AirSample::still(self.rho)
        }
    }
}

#[test]
fn crossflow_panels_sampled_for_the_ground_velocity_were_kept_when_the_air_came_from_astern() {
    // The model samples the crossflow panels before the CV's air is known, at the panels of the
    // construction the ground velocity picks (tail leading for u < 0). When the air-relative
    // axial flow has the other sign (a wind from astern faster than the ship, or from ahead
    // faster than it backs) the panels must be sampled again where the construction really
    // is. Reference: the crossflow of the construction `stations` picks, its panels sampled by
    // hand. Tolerance 1e-12 relative: the same wind, turned into body axes in another order.
    let m = common::skyship();
    let rho = m.air_density_kg_m3();
    for (ground_u, wind_north) in [(2.0, 6.0), (-2.0, -6.0), (8.0, 2.0), (-8.0, -2.0)] {
        let env = RisingNorthwards {
            rho,
            north_m_s: wind_north,
        };
        let s = State {
            velocity_m_s: Vector3::new(ground_u, 0.3, 0.5),
            omega_rad_s: Vector3::new(0.0, 0.01, -0.02),
            attitude: UnitQuaternion::from_euler_angles(0.02, 0.05, 0.0),
            position_ned_m: Vector3::new(20.0, 0.0, -100.0),
        };
        let got = m.terms_in(&env, 0.0, &s, &Inputs::default()).hull_viscous;
        let wind_at = |r: &Vector3<f64>| {
            let p = s.position_ned_m + s.attitude * r;
            s.attitude
                .inverse_transform_vector(&env.air(&p, 0.0).wind_ned_m_s)
        };
        let w_cv = wind_at(&Vector3::zeros());
        let air = airship_core::terms::AirMotion {
            v_air: s.velocity_m_s - w_cv,
            omega: s.omega_rad_s,
        };
        assert_eq!(
            air.v_air.x < 0.0,
            wind_north > ground_u,
            "the case it is meant to be"
        );
        let cf = m.crossflow();
        let panels = &cf.stations(&air).panels;
        let dw = panels
            .x_m
            .map(|x| wind_at(&Vector3::new(x, 0.0, 0.0)) - w_cv);
        let want = cf.eval_panels(&[rho; 4], &dw, &air);
        let scale = want.force.norm() + want.moment.norm();
        assert!(scale > 10.0, "{want:?}");
        let d = (got.force - want.force).norm() + (got.moment - want.moment).norm();
        assert!(
            d <= 1e-12 * scale,
            "u {ground_u}, wind {wind_north}: {got:?} vs {want:?}"
        );
    }
}

#[test]
fn fins_past_the_first_four_see_the_air_at_their_own_reference_points() {
    // The first four fins' air comes with the crossflow panels' in one call; each further batch
    // of four asks for its own. A Skyship-500 with two more fins (at 0 and 180 deg of roll, so
    // in the second batch) in air that varies along north: each fin's normal force against its
    // flow computed fin by fin from the wind sampled by hand at its reference point. Tolerance
    // 1e-12 relative: the same wind, turned into body axes in another order, and the packed
    // flows are bit for bit the per-fin ones (model.rs tests).
    let mut spec = common::skyship_spec();
    for roll in [0.0, 180.0] {
        let mut f = spec.fins[0].clone();
        f.name = format!("extra {roll}");
        f.roll_angle_deg = roll;
        f.control = None;
        spec.fins.push(f);
    }
    let m = Model::new(&spec).unwrap();
    assert_eq!(m.fins().len(), 6);
    let rho = m.air_density_kg_m3();
    let env = RisingNorthwards {
        rho,
        north_m_s: 1.0,
    };
    for s in states() {
        if s.velocity_m_s.x < 2.0 {
            continue; // forward flight: no fin in reverse flow
        }
        let got = m.terms_in(&env, 0.0, &s, &Inputs::default()).fin_normal;
        let mut want = airship_core::terms::Wrench::ZERO;
        for fin in m.fins() {
            let r = fin.aero.geom.reference_point_m;
            let p = s.position_ned_m + s.attitude * r;
            let w = s
                .attitude
                .inverse_transform_vector(&env.air(&p, 0.0).wind_ned_m_s);
            let air = airship_core::terms::AirMotion {
                v_air: s.velocity_m_s - w,
                omega: s.omega_rad_s,
            };
            let flow = fin.aero.flow(rho, &air);
            assert!(flow.u > 0.0);
            want += fin.aero.normal_unit * fin.aero.lift_scale(&flow);
        }
        let scale = want.force.norm() + want.moment.norm();
        assert!(scale > 10.0, "{want:?}");
        let d = (got.force - want.force).norm() + (got.moment - want.moment).norm();
        assert!(d <= 1e-12 * scale, "{got:?} vs {want:?}");
    }
}
