//! Each force term on its own, against a closed form or a physical property.
mod common;

use airship_core::factors;
use airship_core::fin::{downwash_element, FinGeometry};
use airship_core::terms::added_mass::{self, Blocks};
use airship_core::terms::AirMotion;
use airship_core::vehicle::{ChordwiseSpec, FinSpec};
use airship_core::{Inputs, Model, State};
use nalgebra::{Matrix6, UnitQuaternion, Vector3};
use std::f64::consts::PI;

fn csv_rows(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect()
}

fn air(v: [f64; 3], w: [f64; 3]) -> AirMotion {
    AirMotion {
        v_air: Vector3::from(v),
        omega: Vector3::from(w),
    }
}

// ---------------------------------------------------------------- Lamb, Eq. (8)

#[test]
fn lamb_factors_match_the_closed_form_table() {
    // Reference: data/lamb_check_values.csv (Lamb's closed form, 5 decimals; Lamb's printed k1 at
    // L/D 2..5 agrees). Tolerance 1e-5: the table is rounded to 5 decimals.
    for r in csv_rows(include_str!("../data/lamb_check_values.csv")) {
        let k = factors::lamb(r[0]);
        assert!(
            (k.k1 - r[1]).abs() < 1e-5,
            "k1 at {}: {} vs {}",
            r[0],
            k.k1,
            r[1]
        );
        assert!(
            (k.k2 - r[2]).abs() < 1e-5,
            "k2 at {}: {} vs {}",
            r[0],
            k.k2,
            r[2]
        );
        assert!(
            (k.k_prime - r[3]).abs() < 1e-5,
            "k' at {}: {} vs {}",
            r[0],
            k.k_prime,
            r[3]
        );
    }
}

#[test]
fn ellipsoid_hull_added_mass_is_k_times_displaced_air() {
    // Eq. (8) with m' = rho V and I' = rho V (a^2 + b^2)/5 (solid ellipsoid, closed form).
    let m = common::ellipsoid();
    let (a, b) = (10.0_f64, 2.5_f64);
    let v = 4.0 / 3.0 * PI * a * b * b;
    let rho = 1.225;
    let k = factors::lamb(4.0);
    let i_air = rho * v * (a * a + b * b) / 5.0;
    let d = m.added_mass_hull().diagonal();
    let want = [
        k.k1 * rho * v,
        k.k2 * rho * v,
        k.k2 * rho * v,
        0.0,
        k.k_prime * i_air,
        k.k_prime * i_air,
    ];
    for i in 0..6 {
        assert!(
            (d[i] - want[i]).abs() <= 1e-9 * want[i].abs().max(1.0),
            "m{}{}: {} vs {}",
            i + 1,
            i + 1,
            d[i],
            want[i]
        );
    }
    // No fins, so the total is the hull's, and it has no off-diagonal terms.
    assert_eq!(m.added_mass(), m.added_mass_hull());
    assert!((m.added_mass() - Matrix6::from_diagonal(&d)).norm() == 0.0);
}

#[test]
fn lotte_hull_added_mass_matches_table_1_to_its_printed_precision() {
    // Paper Table 1, the paper's own prediction for the bare hull: m11 = 11 kg, m22 = 114 kg.
    // Tolerances (was 5 % on both): m11 within the paper's rounding, |m11 - 11| < 0.5 kg (it prints
    // whole kilograms; we get 10.89 kg, 1.001 % low); m22 within 1 % (114.8 kg: 0.7 %; the rounding
    // of 114 allows only 0.44 %, and our Lotte offsets are estimated). A 3 % error in V or in a Lamb
    // factor, which 5 % let through, fails the m22 bound.
    let m = common::lotte();
    let m11 = m.added_mass_hull()[(0, 0)];
    let m22 = m.added_mass_hull()[(1, 1)];
    assert!((m11 - 11.0).abs() < 0.5, "m11 = {m11}");
    assert!((m22 - 114.0).abs() / 114.0 < 0.01, "m22 = {m22}");
}

// ---------------------------------------------------------------- Fins' added mass, Eqs. (9)-(10)

fn rect_fin(name: &str, roll: f64, le: f64, chord: f64, span: f64) -> FinSpec {
    FinSpec {
        name: name.into(),
        roll_angle_deg: roll,
        root_chord_m: chord,
        tip_chord_m: chord,
        span_m: span,
        root_le_station_m: le,
        le_sweep_deg: 0.0,
        stall_angle_deg: 20.0,
        chordwise: ChordwiseSpec::FlatPlate,
        lift_slope_ratio: None,
        control: None,
    }
}

/// The ellipsoid vehicle with four rectangular unswept fins at the given roll angles.
fn finned_ellipsoid(rolls: [f64; 4], eta: Option<f64>) -> Model {
    let mut s = common::ellipsoid_spec();
    s.fins = rolls
        .iter()
        .map(|&r| rect_fin("f", r, 15.0, 3.0, 2.0))
        .collect();
    s.aerodynamics.fin_added_mass_efficiency = eta;
    Model::new(&s).unwrap()
}

#[test]
fn cruciform_fin_added_mass_matches_eq9_strip_integral() {
    // Rectangular fins, chord c = 3 m over stations 15..18 m, root radius R, tip b = R + 2: Eq. (9)
    // is constant along the chord, so Eq. (10) is closed form: m22 = eta rho pi (b - R^2/b)^2 c,
    // m35 = -m22 xbar, m55 = eta rho pi (b - R^2/b)^2 int x^2 dx, m44 = eta 2 k44 rho b^4 / pi c.
    let m = finned_ellipsoid([0.0, 90.0, 180.0, 270.0], Some(1.0));
    let rho = 1.225;
    let r = m.fins()[0].aero.geom.s_root_m;
    let b = r + 2.0;
    let sec = rho * PI * (b - r * r / b).powi(2);
    let (x1, x2) = (m.hull().x_of(18.0), m.hull().x_of(15.0));
    let int_x = 0.5 * (x2 * x2 - x1 * x1);
    let int_x2 = (x2.powi(3) - x1.powi(3)) / 3.0;
    let f = &m.added_mass_fins();
    let tol = 1e-9;
    assert!((f[(1, 1)] - sec * 3.0).abs() / (sec * 3.0) < tol);
    assert!((f[(2, 2)] - sec * 3.0).abs() / (sec * 3.0) < tol);
    assert!(
        (f[(2, 4)] + sec * int_x).abs() / (sec * int_x).abs() < tol,
        "m35"
    );
    assert!((f[(4, 4)] - sec * int_x2).abs() / (sec * int_x2) < tol);
    assert!((f[(5, 5)] - sec * int_x2).abs() / (sec * int_x2) < tol);
    let m44 = 2.0 * factors::k44(r / b) * rho * b.powi(4) / PI * 3.0;
    assert!((f[(3, 3)] - m44).abs() / m44 < tol);
    // m_F26 = -m_F35 (Eq. 10).
    assert!((f[(1, 5)] + f[(2, 4)]).abs() < 1e-9 * f[(2, 4)].abs());
    assert_eq!(f[(0, 0)], 0.0);
}

#[test]
fn x_tail_has_the_same_transverse_added_mass_as_plus_tail() {
    // Property: a cruciform section is isotropic in the y-z plane, so rotating it by 45 deg must not
    // change m22, m33, m55, m66.
    let p = finned_ellipsoid([0.0, 90.0, 180.0, 270.0], None);
    let x = finned_ellipsoid([45.0, 135.0, 225.0, 315.0], None);
    for i in [1, 2, 4, 5] {
        let (a, b) = (p.added_mass_fins()[(i, i)], x.added_mass_fins()[(i, i)]);
        assert!((a - b).abs() < 1e-9 * a, "m{}{}: {a} vs {b}", i + 1, i + 1);
    }
    assert!(x.added_mass_fins()[(1, 2)].abs() < 1e-9 * x.added_mass_fins()[(1, 1)]);
}

#[test]
fn added_mass_matrices_are_symmetric_positive_definite() {
    for m in [common::skyship(), common::lotte(), common::ellipsoid()] {
        let a = m.added_mass();
        assert!(
            (a - a.transpose()).norm() < 1e-9 * a.norm(),
            "{} not symmetric",
            m.spec().name
        );
        // m44 of a bare hull is 0 (Eq. 8): check M + M_A (what the EOM inverts) is PD, and M_A is PSD.
        let ev = a.symmetric_eigen().eigenvalues;
        assert!(ev.min() >= -1e-9 * a.norm(), "{}: {ev}", m.spec().name);
        let t = (m.mass_matrix() + a).symmetric_eigen().eigenvalues;
        assert!(t.min() > 0.0);
    }
    // With fins, M_A itself is positive definite except for the axial-roll directions being covered.
    let s = *common::skyship().added_mass();
    assert!(s.symmetric_eigen().eigenvalues.min() > 0.0);
}

/// A rectangular fin pair (upper and lower, unswept, chord c, tip-to-tip span B) on a hull so slim
/// (0.2 mm radius at the fins) that the pair is a free thin plate.
fn plate_pair(chord: f64, b_tip_to_tip: f64) -> Model {
    let mut s = common::ellipsoid_spec();
    s.hull.length_m = 100.0;
    s.hull.max_diameter_m = 4e-4;
    s.mass.as_mut().unwrap().total_kg = 1.0;
    s.mass.as_mut().unwrap().cg_m = [0.0, 0.0, 0.0];
    s.mass.as_mut().unwrap().inertia_kg_m2.ixx = 1.0;
    s.mass.as_mut().unwrap().inertia_kg_m2.iyy = 1.0;
    s.mass.as_mut().unwrap().inertia_kg_m2.izz = 1.0;
    s.mass.as_mut().unwrap().inertia_kg_m2.ixz = 0.0;
    s.thrusters.clear();
    s.fins = [0.0, 180.0]
        .iter()
        .map(|&r| rect_fin("f", r, 50.0 - 0.5 * chord, chord, 0.5 * b_tip_to_tip))
        .collect();
    s.aerodynamics.fin_added_mass_efficiency = None;
    Model::new(&s).unwrap()
}

#[test]
fn fin_pair_on_a_vanishing_hull_has_the_thin_plate_added_mass() {
    // Regression for the eta_f basis error (C_A used as eta_f at every aspect ratio). A thin
    // rectangular plate of sides a <= b moving normal to itself carries rho C_A (pi/4) a^2 b, with
    // C_A published against b/a (Patton/Brennen, DNV-RP-H103 Table A-2: b/a = 1 -> 0.579,
    // 2 -> 0.757, 4 -> 0.872, 8 -> 0.934). The fin pair's m22 (its normal is y) must reproduce it at
    // spans B/c = 0.5, 1, 4, 8. Tolerance 1 %: the hull radius (2e-4 m) and the tip-to-tip span
    // measured through the hull axis differ from a free plate by O(R/B) < 1e-3; the quadrature of
    // a rectangle is exact.
    let rho = 1.225;
    for (b_over_c, c_a) in [(0.5, 0.757), (1.0, 0.579), (4.0, 0.872), (8.0, 0.934)] {
        let chord = 4.0;
        let span = b_over_c * chord;
        let m = plate_pair(chord, span);
        let (short, long) = if span < chord {
            (span, chord)
        } else {
            (chord, span)
        };
        let expected = rho * c_a * PI / 4.0 * short * short * long;
        let got = m.added_mass_fins()[(1, 1)];
        assert!(
            (got - expected).abs() / expected < 0.01,
            "B/c = {b_over_c}: m22 = {got}, thin plate {expected}"
        );
    }
}

#[test]
fn fin_added_mass_efficiency_follows_the_strip_basis() {
    // The factor itself: C_A(B/c) c/B for B > c, C_A(c/B) for B <= c (table values above), and the
    // strip-theory limits: -> 1 for a slender (B << c) pair, -> c/B for a long span.
    assert!((factors::fin_added_mass_efficiency(16.0, 4.0) - 0.872 / 4.0).abs() < 1e-12);
    assert!((factors::fin_added_mass_efficiency(2.0, 4.0) - 0.757).abs() < 1e-12);
    assert!((factors::fin_added_mass_efficiency(1.0, 1000.0) - 1.0).abs() < 1e-3);
    let long = factors::fin_added_mass_efficiency(1000.0, 1.0);
    assert!((long - 1e-3).abs() < 1e-5, "{long}");
}

// ---------------------------------------------------------------- Munk moment, Eq. (6)

#[test]
fn munk_moment_sign_magnitude_and_axial_limit() {
    let m = common::skyship();
    let b = Blocks::of(m.added_mass());
    let (m11, m33, m22) = (
        m.added_mass()[(0, 0)],
        m.added_mass()[(2, 2)],
        m.added_mass()[(1, 1)],
    );
    let (u, w, v) = (20.0, 1.5, -1.0);
    // Pitch plane: M_y = (m33 - m11) u w, nose-up for w > 0 (destabilising).
    let t = added_mass::coupling(&b, &air([u, 0.0, w], [0.0; 3]));
    assert!(t.moment.y > 0.0);
    assert!((t.moment.y - (m33 - m11) * u * w).abs() < 1e-9 * t.moment.y.abs());
    // Yaw plane: N = -(m22 - m11) u v: for v < 0 (sideslip from port) the nose turns further away.
    let t = added_mass::coupling(&b, &air([u, v, 0.0], [0.0; 3]));
    assert!((t.moment.z + (m22 - m11) * u * v).abs() < 1e-9 * t.moment.z.abs());
    assert!(t.moment.z * v < 0.0, "destabilising in yaw");
    // Steady translation: no force. Pure axial flow: no moment either.
    assert!(t.force.norm() < 1e-9);
    let t = added_mass::coupling(&b, &air([u, 0.0, 0.0], [0.0; 3]));
    assert!(t.moment.norm() < 1e-9 && t.force.norm() < 1e-9);
}

#[test]
fn inertial_and_coupling_in_wind_are_one_kirchhoff_expression_in_the_total_momentum() {
    // In a wind the rigid-body terms (Eq. 3) act at the inertial velocity v and the added-mass
    // coupling (Eq. 6) at the air-relative v_r = v - v_w. `kirchhoff_in_wind` forms both from
    // (M + M_A)(v_r, w), the momentum the model already has, plus the rigid body's part
    // (m v_w, m r_g x v_w). Reference: the two terms evaluated apart, as they are in a uniform
    // wind. The CG is off the CV and M_A is the Skyship-500's, fins included, so every product
    // of inertia and coupling block is exercised. Tolerance 1e-12 relative: the same products
    // summed in another order.
    let m = common::skyship();
    let coupling = Blocks::of(m.coupling_added_mass());
    // A CG off the CV in all three axes, and the rigid-body mass matrix of Eq. (2) for it.
    let cg = m.cg_m() + Vector3::new(0.4, -0.2, 0.9);
    let mut rb = Matrix6::zeros();
    let s = cg.cross_matrix() * m.mass_kg();
    rb.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(nalgebra::Matrix3::identity() * m.mass_kg()));
    rb.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-s));
    rb.fixed_view_mut::<3, 3>(3, 0).copy_from(&s);
    rb.fixed_view_mut::<3, 3>(3, 3).copy_from(m.inertia_cv());
    let total = Blocks::of(&(rb + m.coupling_added_mass()));
    for (v, w, wind) in [
        ([12.0, -2.0, 3.0], [0.05, -0.1, 0.2], [3.0, -1.0, 0.5]),
        ([-4.0, 1.0, -0.5], [-0.3, 0.02, 0.07], [-6.0, 2.0, 1.0]),
        ([0.0, 0.0, 0.0], [0.1, 0.0, -0.2], [0.0, 4.0, 0.0]),
    ] {
        let (v, w, wind) = (Vector3::from(v), Vector3::from(w), Vector3::from(wind));
        let a = AirMotion {
            v_air: v - wind,
            omega: w,
        };
        let p = total.m11 * a.v_air + total.m12 * w;
        let h = total.m21 * a.v_air + total.m22 * w;
        let got = added_mass::kirchhoff_in_wind(&a, &p, &h, m.mass_kg(), &cg, &wind);
        let want = airship_core::terms::inertia::inertial(m.mass_kg(), &cg, m.inertia_cv(), &v, &w)
            + added_mass::coupling(&coupling, &a);
        let scale = want.force.norm() + want.moment.norm();
        assert!(scale > 1.0);
        let d = (got.force - want.force).norm() + (got.moment - want.moment).norm();
        assert!(d <= 1e-12 * scale, "{got:?} vs {want:?}");
    }
}

#[test]
fn added_mass_coupling_matches_the_component_form_of_kirchhoffs_equations() {
    // Replaces a "does no work" check, which holds for any matrix. For a diagonal M_A (the bare
    // ellipsoid, Eq. 8) Kirchhoff's equations written out by component (Imlay 1961, DTMB Rep. 1528;
    // Fossen, Handbook of Marine Craft Hydrodynamics, 2011, Sec. 6.3.1) give the force on the body
    //   X = m22 v r - m33 w q,  Y = m33 w p - m11 u r,  Z = m11 u q - m22 v p,
    //   K = (m22 - m33) v w + (m55 - m66) q r,  M = (m33 - m11) u w + (m66 - m44) p r,
    //   N = (m11 - m22) u v + (m44 - m55) p q.
    // Y = -m11 u r is the fluid's share of the centripetal force in a turn; M is the Munk moment.
    // Tolerance 1e-12 relative: the same products summed in another order.
    let m = common::ellipsoid();
    let d = m.added_mass().diagonal();
    let (m11, m22, m33, m44, m55, m66) = (d[0], d[1], d[2], d[3], d[4], d[5]);
    for (v, w) in [
        ([12.0, -2.0, 3.0], [0.05, -0.1, 0.2]),
        ([-4.0, 1.0, -0.5], [-0.3, 0.02, 0.07]),
        ([0.0, 0.0, 2.0], [0.1, 0.0, -0.2]),
    ] {
        let a = air(v, w);
        let t = added_mass::coupling(&Blocks::of(m.added_mass()), &a);
        let ([u, v, w], [p, q, r]) = (v, w);
        let want = [
            m22 * v * r - m33 * w * q,
            m33 * w * p - m11 * u * r,
            m11 * u * q - m22 * v * p,
            (m22 - m33) * v * w + (m55 - m66) * q * r,
            (m33 - m11) * u * w + (m66 - m44) * p * r,
            (m11 - m22) * u * v + (m44 - m55) * p * q,
        ];
        let got = t.to_vector();
        let scale = want.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
        for i in 0..6 {
            assert!(
                (got[i] - want[i]).abs() <= 1e-12 * scale,
                "component {i} at {v:?} {w:?}: {} vs {}",
                got[i],
                want[i]
            );
        }
    }
}

// ---------------------------------------------------------------- Viscous crossflow, Eqs. (11)-(15)

#[test]
fn crossflow_grows_like_sin_squared_at_large_angle() {
    let m = common::skyship();
    let v = 10.0;
    let at = |g: f64| {
        m.crossflow()
            .parts(1.225, &air([v * g.cos(), 0.0, v * g.sin()], [0.0; 3]))
    };
    let (_, ref90) = at(PI / 2.0);
    for deg in [30.0_f64, 50.0, 70.0, 85.0] {
        let g = deg.to_radians();
        let (pot, visc) = at(g);
        // The viscous part is exactly q0 eta C_DC sin^2(gamma) int 2R.
        assert!((visc.force.z / ref90.force.z - g.sin().powi(2)).abs() < 1e-12);
        // The potential-removal part goes like sin(2 gamma) and vanishes at 90 deg.
        let (p90, _) = at(PI / 2.0);
        assert!(p90.force.norm() < 1e-9 * ref90.force.norm());
        let (p45, _) = at(PI / 4.0);
        assert!((pot.force.z / p45.force.z - (2.0 * g).sin()).abs() < 1e-9);
    }
    // Both parts oppose the crossflow (w > 0 gives -z force) and the aft load pitches nose-down.
    let (pot, visc) = at(0.3);
    assert!(visc.force.z < 0.0 && pot.force.z < 0.0 && visc.moment.y < 0.0);
}

#[test]
fn crossflow_is_finite_and_continuous_at_zero_crossflow_and_zero_speed() {
    let m = common::skyship();
    let zero = m.crossflow().eval(1.225, &air([0.0; 3], [0.0; 3]));
    assert!(zero.is_finite() && zero.force.norm() == 0.0);
    let axial = m.crossflow().eval(1.225, &air([25.0, 0.0, 0.0], [0.0; 3]));
    assert!(axial.is_finite() && axial.force.norm() == 0.0);
    // Approaching zero crossflow the force goes to zero (no 0/0 jump).
    let tiny = m
        .crossflow()
        .eval(1.225, &air([25.0, 1e-9, 1e-9], [0.0; 3]));
    assert!(tiny.force.norm() < 1e-3);
    // Hover, pure heave: only the viscous part, finite.
    let heave = m.crossflow().eval(1.225, &air([0.0, 0.0, 2.0], [0.0; 3]));
    assert!(heave.is_finite() && heave.force.z < 0.0);
}

#[test]
fn crossflow_eps0_rule() {
    // eps0 = 0.378 L + 0.527 eps1 (Eq. 11); ellipsoid: dS/deps is most negative at the tail, eps1 = L.
    let m = common::ellipsoid();
    assert!((m.crossflow().eps0_m() - 0.905 * 20.0).abs() < 1e-9);
    assert!((m.crossflow().eta - factors::crossflow_eta(4.0)).abs() < 1e-15);
}

// ---------------------------------------------------------------- Fin normal force, Eqs. (16)-(20)

#[test]
fn rectangular_fin_planform_integral_has_closed_form() {
    // Flat plate (C_l_alpha = 2 pi), rectangular fin of chord c from s = R to b:
    // int int dCp/dalpha (1 + R^2/s^2) = 2 pi c (b - R^2/b).
    let h = common::ellipsoid();
    let g = FinGeometry::new(&rect_fin("f", 90.0, 15.0, 3.0, 2.0), h.hull());
    let (r, b) = (g.s_root_m, g.s_tip_m);
    let want = 2.0 * PI * 3.0 * (b - r * r / b);
    assert!(
        (g.int_0 - want).abs() / want < 1e-9,
        "{} vs {want}",
        g.int_0
    );
    assert!((g.section_lift_slope - 2.0 * PI).abs() < 1e-12);
    // The flat plate's centre of pressure is at the quarter chord: int x / int 0 = x(c/4).
    let xqc = h.hull().x_of(15.0 + 0.75);
    assert!((g.int_x / g.int_0 - xqc).abs() < 1e-9);
}

fn fins_only(m: &Model, a: AirMotion) -> airship_core::Wrench {
    m.fins().iter().fold(airship_core::Wrench::ZERO, |acc, f| {
        acc + f.aero.normal_force(&f.aero.flow(1.225, &a))
    })
}

#[test]
fn fins_alone_are_statically_stable_and_damp_rates() {
    let m = common::skyship();
    let u = 20.0;
    // Pitch: nose-up incidence (w > 0) gives a nose-down moment and an upward (-z) force.
    let t = fins_only(&m, air([u, 0.0, 1.0], [0.0; 3]));
    assert!(t.moment.y < 0.0 && t.force.z < 0.0);
    // Yaw: sideslip v > 0 gives a positive yawing moment (nose turns into the relative wind).
    let t = fins_only(&m, air([u, 1.0, 0.0], [0.0; 3]));
    assert!(t.moment.z > 0.0 && t.force.y < 0.0);
    // Damping: q, r and p each give a moment opposing them.
    assert!(fins_only(&m, air([u, 0.0, 0.0], [0.0, 0.05, 0.0])).moment.y < 0.0);
    assert!(fins_only(&m, air([u, 0.0, 0.0], [0.0, 0.0, 0.05])).moment.z < 0.0);
    assert!(fins_only(&m, air([u, 0.0, 0.0], [0.05, 0.0, 0.0])).moment.x < 0.0);
    // Also in reverse flow and at hover the fins oppose their normal motion.
    assert!(fins_only(&m, air([-5.0, 0.0, 1.0], [0.0; 3])).force.z < 0.0);
    assert!(fins_only(&m, air([0.0, 0.0, 1.0], [0.0; 3])).force.z < 0.0);
}

#[test]
fn fin_force_saturates_at_stall() {
    let m = common::plus_tail_skyship();
    let f = &m.fins()[1]; // starboard
    let at = |deg: f64| {
        let a = deg.to_radians();
        f.aero.normal_force(
            &f.aero
                .flow(1.225, &air([10.0 * a.cos(), 0.0, 10.0 * a.sin()], [0.0; 3])),
        )
    };
    let stall = 25.0_f64;
    // Below stall: linear in alpha_F at fixed q0 (alpha = atan(v_n/u) equals the incidence here).
    let (f5, f10) = (at(5.0).force.z, at(10.0).force.z);
    assert!((f10 / f5 - 2.0).abs() < 1e-9);
    // Above stall: alpha is clamped, q0 is the same, so the force is that at the stall angle.
    assert!((at(40.0).force.z - at(stall).force.z).abs() < 1e-9 * at(stall).force.z.abs());
}

// ---------------------------------------------------------------- Fin downwash, Eqs. (21)-(22)

/// Velocity induced at p by a straight vortex segment a->b of unit strength (Biot-Savart).
fn segment(p: Vector3<f64>, a: Vector3<f64>, b: Vector3<f64>) -> Vector3<f64> {
    let (r1, r2) = (p - a, p - b);
    let c = r1.cross(&r2);
    let r0 = b - a;
    if c.norm_squared() < 1e-30 {
        return Vector3::zeros(); // p on the segment's line: no induced velocity
    }
    c / (4.0 * PI * c.norm_squared()) * r0.dot(&(r1 / r1.norm() - r2 / r2.norm()))
}

#[test]
fn eq22_kernel_is_the_biot_savart_field_of_a_horseshoe_element() {
    // Independent check of the derivation in docs/model.md: a horseshoe of strength G whose bound leg
    // spans s..s+ds at x_F (running inboard, so Kutta-Joukowski gives lift along -n for air flowing
    // aft) with legs trailing aft to (practically) infinity induces at the centreline point x the
    // velocity G ds 2 K along -n, K = downwash_element(x_F - x, s) = (1 + D/d)/(8 pi s^2).
    // Starboard fin (Phi = 90 deg): e_s = +y, n = (0, 0, -1), so the lift direction -n is +z.
    let (s, ds) = (3.0, 1e-3);
    let far = 1e7;
    for (xf, xp) in [
        (-10.0, -4.0),
        (-10.0, -10.0),
        (-10.0, -16.0),
        (-10.0, -40.0),
    ] {
        let p = Vector3::new(xp, 0.0, 0.0);
        let a = Vector3::new(xf, s + ds, 0.0);
        let b = Vector3::new(xf, s, 0.0);
        let v = segment(p, Vector3::new(xf - far, s + ds, 0.0), a)
            + segment(p, a, b)
            + segment(p, b, Vector3::new(xf - far, s, 0.0));
        let k = 2.0 * downwash_element(xf - xp, s + 0.5 * ds) * ds;
        // Lift direction -n = +z for this fin.
        assert!(v.x.abs() < 1e-6 * k && v.y.abs() < 1e-6 * k);
        assert!(
            (v.z - k).abs() < 1e-4 * k,
            "x_F - x = {}: {} vs {}",
            xf - xp,
            v.z,
            k
        );
    }
}

#[test]
fn fin_downwash_adds_to_the_fin_normal_force() {
    // The fins' carry-over onto the hull acts in the same sense as the fins' own force (the Akron
    // observation that motivates Eq. 21), and vanishes with the fin incidence.
    let m = common::skyship();
    let a = air([20.0, 0.0, 1.0], [0.0; 3]);
    let (mut fin, mut hull) = (0.0, 0.0);
    for f in m.fins() {
        let flow = f.aero.flow(1.225, &a);
        fin += f.aero.normal_force(&flow).force.z;
        hull += f.downwash.eval(&f.aero, &flow).force.z;
    }
    assert!(fin < 0.0 && hull < 0.0 && hull.abs() < fin.abs());
    let a0 = air([20.0, 0.0, 0.0], [0.0; 3]);
    for f in m.fins() {
        assert_eq!(
            f.downwash
                .eval(&f.aero, &f.aero.flow(1.225, &a0))
                .force
                .norm(),
            0.0
        );
    }
}

// ---------------------------------------------------------------- Control surfaces, Eqs. (24)-(27)

#[test]
fn flap_tau_and_moment_ratio_match_thin_airfoil_theory() {
    // Eq. (25) at c_f/c = 0.163 gives tau = 0.5 (to 1e-3: the ratio is quoted to 3 digits).
    assert!((factors::flap_tau(0.163) - 0.5).abs() < 1e-3);
    // Thin-airfoil theory for a flap hinged at theta_f: dCl = 2 (pi - th + sin th) delta,
    // dCm(1/4) = -(2 sin th - sin 2 th) delta / 4 (Glauert). Their ratio is Eq. (27).
    for cf in [0.1, 0.2, 0.3, 0.4, 0.6] {
        let th = (2.0_f64 * cf - 1.0).acos();
        let dcl = 2.0 * (PI - th + th.sin());
        let dcm = -(2.0 * th.sin() - (2.0 * th).sin()) / 4.0;
        assert!((factors::flap_dcm_dcl(cf) - dcm / dcl).abs() < 1e-12);
        assert!(
            factors::flap_dcm_dcl(cf) < 0.0,
            "a flap's lift acts aft of the quarter chord"
        );
        // tau is dCl/ddelta over 2 pi.
        assert!((factors::flap_tau(cf) - dcl / (2.0 * PI)).abs() < 1e-12);
    }
    // Whole-chord "flap" is a rotated plate: tau = 1, lift at the quarter chord.
    assert!(
        (factors::flap_tau(0.99999) - 1.0).abs() < 1e-3
            && factors::flap_dcm_dcl(0.99999).abs() < 1e-3
    );
}

#[test]
fn positive_elevator_pitches_nose_down_and_positive_rudder_yaws_nose_left() {
    let m = common::skyship();
    let s = State {
        velocity_m_s: Vector3::new(12.86, 0.0, 0.0),
        ..State::rest()
    };
    let base = m.terms(&s, &Inputs::default()).control_surfaces;
    assert_eq!(base.force.norm(), 0.0);
    let e = m
        .terms(
            &s,
            &Inputs {
                elevator_rad: 0.1,
                ..Default::default()
            },
        )
        .control_surfaces;
    assert!(
        e.moment.y < 0.0 && e.force.z < 0.0,
        "tail pushed up, nose down"
    );
    assert!(e.force.x < 0.0, "flap drag");
    let r = m
        .terms(
            &s,
            &Inputs {
                rudder_rad: 0.1,
                ..Default::default()
            },
        )
        .control_surfaces;
    assert!(
        r.moment.z < 0.0 && r.force.y > 0.0,
        "trailing edge left pushes the tail right"
    );
    assert!(r.moment.y.abs() < 1e-9 * r.moment.z.abs());
}

#[test]
fn flap_lift_is_eq24() {
    // Delta C_L = C_L_alpha tau eta_d k3D delta on the fin area at the fin's q0 (one fin, 5 deg),
    // every factor computed here from its source, not from the model:
    // - C_L_alpha = 2 pi A / (2 + sqrt(A^2 (1 + tan^2 L_c/2) + 4)) (Helmbold/DATCOM; the formula is
    //   pinned at known points in `helmbold_lift_slope_at_known_points`), A = 2 span^2 / area of the
    //   Skyship fin (root 8, tip 5, span 4.25 m, LE sweep 35 deg, from vehicles/skyship500.toml);
    // - tau = 1 - (th - sin th)/pi, th = acos(2 c_f/c - 1), c_f/c = 0.4 (Eq. 25);
    // - eta_d = 1.0 at 5 deg for c_f/c = 0.4 (Roskam Part VI Fig. 8.13, digitised table row 0.4);
    // - k3D bilinear in the digitised Roskam Fig. 8.53b grid (rows tau 0.6 and 0.8, columns AR 1
    //   and 1.5: 1.207, 1.173; 1.090, 1.074).
    // Tolerance 1e-9 relative: the same arithmetic in another order.
    let m = common::plus_tail_skyship();
    let f = &m.fins()[1];
    let flap = f.flap.as_ref().unwrap();
    let flow = f.aero.flow(1.225, &air([10.0, 0.0, 0.0], [0.0; 3]));
    let d = 5.0_f64.to_radians();
    let w = flap.eval(1.225, &flow, d);
    let (root, tip, span) = (8.0_f64, 5.0_f64, 4.25_f64);
    let area = 0.5 * (root + tip) * span;
    let aspect = 2.0 * span * span / area;
    let tan_c2 = 35f64.to_radians().tan() + (tip - root) / (2.0 * span);
    let cla = 2.0 * PI * aspect / (2.0 + (aspect * aspect * (1.0 + tan_c2 * tan_c2) + 4.0).sqrt());
    let th = (2.0_f64 * 0.4 - 1.0).acos();
    let tau = 1.0 - (th - th.sin()) / PI;
    let eta_d = 1.0;
    let ta = (aspect - 1.0) / 0.5;
    let row6 = 1.207 + ta * (1.173 - 1.207);
    let row8 = 1.090 + ta * (1.074 - 1.090);
    let k3d = row6 + (tau - 0.6) / 0.2 * (row8 - row6);
    let want = 0.5 * 1.225 * 100.0 * area * cla * tau * eta_d * k3d * d;
    let got = w.force.dot(&f.aero.geom.normal);
    assert!(
        (got - want).abs() < 1e-9 * want,
        "flap lift {got} N, Eq. 24 by hand {want} N"
    );
    // Deflection limit.
    assert!(
        (flap.deflection(&airship_core::terms::control_surface::SurfaceCommands {
            elevator: 1.0,
            ..Default::default()
        }) - 30f64.to_radians())
        .abs()
            < 1e-12
    );
}

#[test]
fn helmbold_lift_slope_at_known_points() {
    // C_L_alpha / C_l_alpha = A / (2 + sqrt(A^2 (1 + tan^2 L) + 4)) (DATCOM 4.1.3.2, Helmbold):
    // A = 2, L = 0: 2 / (2 + sqrt 8); A = 4, L = 45 deg: 4 / (2 + sqrt 36) = 1/2 exactly;
    // slender-wing limit (R. T. Jones): C_L_alpha -> pi A / 2, ratio -> A/4; A -> infinity: 1.
    let r = factors::lift_slope_ratio;
    assert!((r(2.0, 0.0) - 2.0 / (2.0 + 8f64.sqrt())).abs() < 1e-15);
    assert!((r(4.0, PI / 4.0) - 0.5).abs() < 1e-15);
    assert!((r(1e-3, 0.0) / 2.5e-4 - 1.0).abs() < 1e-3);
    assert!((r(1e6, 0.0) - 1.0).abs() < 1e-5);
}

#[test]
fn flap_k3d_reproduces_the_digitised_roskam_curve_at_tau_half() {
    // Roskam Part VI Fig. 8.53b / DATCOM Fig. 6.1.4.1-15 at tau = 0.5, digitised (data/
    // flap_k3d_tau0.5.csv, FAST-GA's k_a_delta.csv). At the grid's aspect ratios the grid must give
    // the digitised value (1e-12); between them, for AR >= 1 (every fin we fly: Skyship 1.31),
    // linear interpolation on the grid stays within 0.005 of the curve (its curvature over a 0.5..2
    // AR grid step; measured 0.004 at AR 1.816). Below AR 1 the grid (nodes 0, 0.5, 1) is too coarse
    // for the curve: at AR 0.237 it gives 1.547 against 1.498 (3 %), at 0.895 1.309 against 1.302,
    // which this test records rather than hides.
    for r in csv_rows(include_str!("../data/flap_k3d_tau0.5.csv")) {
        let (ar, k) = (r[0], r[1]);
        let got = factors::flap_k3d(0.5, ar);
        if [0.0, 0.5, 1.0, 2.0, 4.0, 5.0].contains(&ar) {
            assert!((got - k).abs() < 1e-12, "AR {ar}: {got} vs {k}");
        } else if ar >= 1.0 {
            assert!((got - k).abs() < 0.005, "AR {ar}: {got} vs {k}");
        } else {
            assert!((got - k).abs() < 0.05, "AR {ar}: {got} vs {k}");
        }
    }
    // tau = 1 (the whole chord turns): k3D = 1 at every aspect ratio.
    assert_eq!(factors::flap_k3d(1.0, 1.3), 1.0);
}

#[test]
fn flap_centre_of_pressure_and_drag_factor() {
    // Centre of pressure (Eq. 27): the flap's lift acts at (1/4 - dCm/dCL) c aft of the leading edge
    // at mid-span, with dCm/dCL from Glauert's thin-airfoil integrals (dCl = 2 (pi - th + sin th),
    // dCm_1/4 = -(2 sin th - sin 2 th)/4). Drag (Eq. 26): 1.7 (c_f/c)^1.38 (S_f/S_FA) sin^2 delta
    // with S_f/S_FA = c_f/c, as the force -rho |V| u S Delta C_D / 2. Skyship fin as a + tail
    // starboard fin (e_s = +y): root LE 34.64 m, LE sweep 35 deg, span 4.25, chords 8 and 5 m.
    let m = common::plus_tail_skyship();
    let f = &m.fins()[1];
    let flap = f.flap.as_ref().unwrap();
    let s_root = f.aero.geom.s_root_m;
    let s_mid = s_root + 0.5 * 4.25;
    let le = 34.64 + 0.5 * 4.25 * 35f64.to_radians().tan();
    let chord = 0.5 * (8.0 + 5.0);
    let th = (2.0_f64 * 0.4 - 1.0).acos();
    let dcm_dcl = -(2.0 * th.sin() - (2.0 * th).sin()) / 4.0 / (2.0 * (PI - th + th.sin()));
    let station = le + (0.25 - dcm_dcl) * chord;
    let x = m.hull().cv_from_nose_m - station;
    let cp = flap.center_of_pressure_m;
    assert!(
        (cp.x - x).abs() < 1e-12 && (cp.y - s_mid).abs() < 1e-12 && cp.z.abs() < 1e-12,
        "{cp:?} vs ({x}, {s_mid}, 0)"
    );
    assert!(
        dcm_dcl < 0.0 && station > le + 0.25 * chord,
        "aft of the quarter chord"
    );
    // The moment of the flap's wrench is r_cp x F: M_y / F_z = -x, M_x / F_z = s_mid.
    let flow = f.aero.flow(1.225, &air([10.0, 0.0, 0.0], [0.0; 3]));
    let d = 12f64.to_radians();
    let w = flap.eval(1.225, &flow, d);
    assert!((w.moment.y / w.force.z + x).abs() < 1e-9 * x.abs());
    assert!((w.moment.x / w.force.z - s_mid).abs() < 1e-9 * s_mid);
    let cd = 1.7 * 0.4_f64.powf(1.38) * 0.4;
    assert!((flap.cd_factor - cd).abs() < 1e-15);
    let drag = -0.5 * 1.225 * 10.0 * 10.0 * f.aero.geom.area_m2 * cd * d.sin().powi(2);
    assert!(
        (w.force.x - drag).abs() < 1e-9 * drag.abs(),
        "{} vs {drag}",
        w.force.x
    );
}

// ---------------------------------------------------------------- Whole model properties

fn neutral_skyship() -> Model {
    let mut s = common::skyship_spec();
    let v = Model::new(&s).unwrap().hull().volume_m3;
    s.mass.as_mut().unwrap().total_kg = s.environment.air_density_kg_m3.unwrap() * v;
    Model::new(&s).unwrap()
}

#[test]
fn neutrally_buoyant_ship_at_rest_in_still_air_has_zero_derivative() {
    let m = neutral_skyship();
    let d = m.derivative(&State::rest(), &Inputs::default());
    assert!(
        d.velocity.norm() < 1e-12 && d.omega.norm() < 1e-12,
        "{:?}",
        d
    );
    assert!(d.position.norm() == 0.0 && d.attitude.norm() == 0.0);
}

#[test]
fn moving_with_a_steady_wind_feels_no_aerodynamics() {
    // Air-relative velocity zero: every aerodynamic term vanishes, only statics remain.
    let mut s = common::skyship_spec();
    s.environment.wind_ned_m_s = [5.0, -3.0, 0.0];
    let m = Model::new(&s).unwrap();
    let att = UnitQuaternion::from_euler_angles(0.0, 0.0, 0.7);
    let st = State {
        velocity_m_s: att.inverse_transform_vector(&Vector3::new(5.0, -3.0, 0.0)),
        attitude: att,
        ..State::rest()
    };
    let t = m.terms(&st, &Inputs::default());
    for w in [
        t.hull_viscous,
        t.fin_normal,
        t.fin_downwash_on_hull,
        t.axial_drag_hull,
        t.axial_drag_fins,
        t.added_mass_coupling,
    ] {
        assert!(w.force.norm() < 1e-9 && w.moment.norm() < 1e-9);
    }
}

#[test]
fn symmetric_vehicle_in_symmetric_flight_has_no_lateral_force() {
    let m = common::skyship();
    let s = State {
        velocity_m_s: Vector3::new(20.0, 0.0, 1.2),
        omega_rad_s: Vector3::new(0.0, 0.02, 0.0),
        ..State::rest()
    };
    let t = m
        .terms(
            &s,
            &Inputs {
                elevator_rad: 0.1,
                thrust_n: 3000.0,
                ..Default::default()
            },
        )
        .total();
    // Mirror-image fins (sines and cosines exact and mirrored, `fin::sin_cos_deg`) cancel to the
    // rounding of the sum of their terms: measured 5e-13 N and 6e-12 N m against |F_z| = 4.5 kN and
    // |M_y| = 20 kN m, i.e. ~1e-16 relative. Bound 1e-12 of the same-plane force and moment (the
    // old absolute 1e-6 N m had no reason and would pass a 1e-6 leak of a 20 kN m moment).
    let (fs, ms) = (t.force.z.abs(), t.moment.y.abs());
    assert!(fs > 1e3 && ms > 1e3, "{t:?}");
    assert!(
        t.force.y.abs() < 1e-12 * fs
            && t.moment.x.abs() < 1e-12 * ms
            && t.moment.z.abs() < 1e-12 * ms,
        "{t:?}"
    );
}

#[test]
fn every_term_is_finite_at_hover_and_in_reverse_flight() {
    let m = common::skyship();
    for v in [
        [0.0, 0.0, 0.0],
        [-10.0, 0.0, 0.0],
        [0.0, 3.0, -2.0],
        [-5.0, 1.0, 4.0],
        [1e-12, 0.0, 0.0],
    ] {
        let s = State {
            velocity_m_s: Vector3::from(v),
            omega_rad_s: Vector3::new(0.01, -0.02, 0.03),
            ..State::rest()
        };
        for (name, w) in m
            .terms(
                &s,
                &Inputs {
                    elevator_rad: 0.2,
                    rudder_rad: -0.3,
                    thrust_n: 2000.0,
                    ..Default::default()
                },
            )
            .named()
        {
            assert!(w.is_finite(), "{name} at {v:?}");
        }
    }
}

#[test]
fn summed_and_itemised_evaluations_agree() {
    // The integrators use the summed sink, `airship forces` the itemised one. The summed one merges
    // terms that share a factor (inertial + coupling without wind, fin normal + induced hull force),
    // so the totals agree to rounding: 1e-12 of the total, a few hundred ulps of the largest term.
    // In wind only the fin merge applies.
    let mut windy = common::skyship_spec();
    windy.environment.wind_ned_m_s = [3.0, -2.0, 0.5];
    for m in [common::skyship(), Model::new(&windy).unwrap()] {
        let s = State {
            velocity_m_s: Vector3::new(11.0, -1.2, 2.1),
            omega_rad_s: Vector3::new(0.03, -0.02, 0.05),
            attitude: UnitQuaternion::from_euler_angles(0.1, -0.2, 1.0),
            ..State::rest()
        };
        let u = Inputs {
            elevator_rad: 0.1,
            rudder_rad: -0.2,
            aileron_rad: 0.05,
            thrust_n: 3000.0,
            vectoring_rad: 0.3,
            ..Default::default()
        };
        let t = m.terms(&s, &u);
        let a = t.total().to_vector();
        let b = m.total_wrench(&s, &u).to_vector();
        assert!((a - b).norm() <= 1e-12 * a.norm(), "{a} vs {b}");
        // The merge is not a no-op: the rigid-body and coupling terms are each far larger than the
        // difference, so dropping either from the merged expression would fail the check above.
        assert!(t.inertial.to_vector().norm() > 1e3 * (a - b).norm());
        assert!(t.added_mass_coupling.to_vector().norm() > 1e3 * (a - b).norm());
    }
}

#[test]
fn cached_and_direct_derivatives_are_bit_identical() {
    // The integrators keep the input-only parts (flap coefficients, thrust) in a ControlCache; it
    // must give exactly what the direct evaluation gives, through changes of each input in turn
    // and back, and propagate a NaN input rather than hold a stale value.
    let m = common::skyship();
    let s = State {
        velocity_m_s: Vector3::new(9.0, 0.7, -0.4),
        omega_rad_s: Vector3::new(-0.01, 0.02, 0.04),
        attitude: UnitQuaternion::from_euler_angles(-0.05, 0.1, 2.0),
        ..State::rest()
    };
    let base = Inputs {
        elevator_rad: 0.1,
        thrust_n: 2000.0,
        ..Default::default()
    };
    let mut seq = vec![base, base];
    for k in 0..5 {
        let mut u = base;
        match k {
            0 => u.elevator_rad = -0.2,
            1 => u.rudder_rad = 0.3,
            2 => u.aileron_rad = 0.05,
            3 => u.thrust_n = 5000.0,
            _ => u.vectoring_rad = 0.7,
        }
        seq.extend([u, u, base]);
    }
    let mut cache = airship_core::ControlCache::new(&m);
    for u in &seq {
        assert_eq!(m.derivative_cached(&s, u, &mut cache), m.derivative(&s, u));
    }
    let mut bad = base;
    bad.rudder_rad = f64::NAN;
    assert!(m
        .derivative_cached(&s, &bad, &mut cache)
        .velocity
        .x
        .is_nan());
    let mut bad = base;
    bad.vectoring_rad = f64::NAN;
    assert!(m
        .derivative_cached(&s, &bad, &mut cache)
        .velocity
        .x
        .is_nan());
    assert_eq!(
        m.derivative_cached(&s, &base, &mut cache),
        m.derivative(&s, &base)
    );
}

#[test]
fn fin_incidence_is_atan2_clamped_at_stall() {
    let m = common::skyship();
    let f = &m.fins()[2];
    for (u, w, v) in [
        (10.0, 1.0, 0.5),
        (-3.0, 0.2, -2.0),
        (0.0, 1.0, 0.0),
        (5.0, -40.0, 3.0),
        (1e-9, 0.0, 1e-12),
    ] {
        let a = air([u, v, w], [0.0, 0.01, -0.02]);
        let flow = f.aero.flow(1.225, &a);
        let vl = a.at(&f.aero.geom.reference_point_m);
        let want = vl
            .dot(&f.aero.geom.normal)
            .atan2(vl.x.abs())
            .clamp(-f.aero.stall_rad, f.aero.stall_rad);
        assert!(
            (flow.alpha - want).abs() < 1e-15,
            "{u} {v} {w}: {} vs {want}",
            flow.alpha
        );
    }
}

// ---------------------------------------------------------------- Reverse flow (u < 0)

/// The spec turned end for end: profile mirrored, every fin's leading edge where its trailing edge
/// was (a trapezoid stays a trapezoid), CG, thrusters and inertia products mirrored in x.
fn mirrored_spec(s: &airship_core::VehicleSpec) -> airship_core::VehicleSpec {
    let mut m = s.clone();
    let l = s.hull.length_m;
    m.hull.profile = s.hull.profile.mirrored();
    for f in &mut m.fins {
        let tan_le = f.le_sweep_deg.to_radians().tan();
        let root_te = f.root_le_station_m + f.root_chord_m;
        f.root_le_station_m = l - root_te;
        let tan_le_m = -tan_le + (f.root_chord_m - f.tip_chord_m) / f.span_m;
        f.le_sweep_deg = tan_le_m.atan().to_degrees();
    }
    m.mass.as_mut().unwrap().cg_m[0] = -m.mass.as_mut().unwrap().cg_m[0];
    m.thrusters.clear();
    m
}

/// Hull and fin aerodynamic terms (no gravity, thrust or inertia) at an air-relative motion.
fn aero_terms(m: &Model, v: [f64; 3], w: [f64; 3]) -> [airship_core::Wrench; 3] {
    let s = State {
        velocity_m_s: Vector3::from(v),
        omega_rad_s: Vector3::from(w),
        ..State::rest()
    };
    let t = m.terms(&s, &Inputs::default());
    [t.hull_viscous, t.fin_normal, t.fin_downwash_on_hull]
}

fn mirror_wrench(w: &airship_core::Wrench) -> airship_core::Wrench {
    airship_core::Wrench {
        force: Vector3::new(-w.force.x, w.force.y, w.force.z),
        moment: Vector3::new(w.moment.x, -w.moment.y, -w.moment.z),
    }
}

#[test]
fn tail_first_flow_is_the_mirror_image_of_nose_first_flow() {
    // Regression for reverse flow: the crossflow construction (eps0), the fins' quarter chord and
    // their downwash assumed the nose leads, so at u < 0 the hull force pushed along the crossflow.
    // Mirror symmetry x -> -x: the vehicle in flow from the tail must see exactly what its mirror
    // image sees in flow from the nose, with v_air -> (-u, v, w), omega -> (p, -q, -r), forces
    // -> (-Fx, Fy, Fz), moments -> (Mx, -My, -Mz). Checked on the Skyship-500 (an asymmetric profile,
    // swept tapered X-tail fins). Tolerance 1e-9 relative: the same sums in another order.
    let m = common::skyship();
    let mm = Model::new(&mirrored_spec(&common::skyship_spec())).unwrap();
    for (v, w) in [
        ([-10.0, 0.0, 1.5], [0.0, 0.0, 0.0]),
        ([-12.0, -2.0, 0.7], [0.0, 0.0, 0.0]),
        ([-8.0, 1.0, 3.0], [0.02, -0.03, 0.04]),
        ([-3.0, 0.0, 9.0], [0.0, 0.0, 0.0]),
    ] {
        let rev = aero_terms(&m, v, w);
        let fwd = aero_terms(&mm, [-v[0], v[1], v[2]], [w[0], -w[1], -w[2]]);
        for (name, (a, b)) in ["hull_viscous", "fin_normal", "fin_downwash_on_hull"]
            .iter()
            .zip(rev.iter().zip(fwd.iter()))
        {
            let b = mirror_wrench(b);
            let scale = b.force.norm() + b.moment.norm() / 10.0 + 1e-9;
            assert!(
                (a.force - b.force).norm() + (a.moment - b.moment).norm() / 10.0 < 1e-9 * scale,
                "{name} at v = {v:?}, w = {w:?}: {a:?} vs mirrored {b:?}"
            );
            assert!(b.force.norm() > 0.0, "{name} is exercised");
        }
    }
}

#[test]
fn reverse_flow_on_a_fore_aft_symmetric_hull_gives_mirrored_forces() {
    // The case: ellipsoid 20 x 5 m at 10 m/s. F_z(180 - alpha) = F_z(alpha) and
    // M_y(180 - alpha) = -M_y(alpha) by symmetry; at alpha = 5 deg, F_z = -57.2 N (crossflow
    // pushes against the crossflow), so at 175 deg too.
    let m = common::ellipsoid();
    for deg in [5.0_f64, 30.0, 60.0, 85.0] {
        let a = deg.to_radians();
        let b = (180.0 - deg).to_radians();
        let fa = m
            .crossflow()
            .eval(1.225, &air([10.0 * a.cos(), 0.0, 10.0 * a.sin()], [0.0; 3]));
        let fb = m
            .crossflow()
            .eval(1.225, &air([10.0 * b.cos(), 0.0, 10.0 * b.sin()], [0.0; 3]));
        assert!(
            fa.force.z < 0.0 && fb.force.z < 0.0,
            "{deg}: against the crossflow"
        );
        assert!(
            (fa.force.z - fb.force.z).abs() < 1e-9 * fa.force.z.abs(),
            "{deg}"
        );
        assert!(
            (fa.moment.y + fb.moment.y).abs() < 1e-9 * fa.moment.y.abs(),
            "{deg}"
        );
    }
}

// ---------------------------------------------------------------- Static coefficients

#[test]
fn bare_hull_aero_does_not_leak_fin_added_mass() {
    // Regression: the bare-hull C_m used the total M_A, so the fins' added mass leaked into the
    // hull's Munk moment. The bare-hull columns must equal those of the same vehicle with its fins
    // removed, exactly, and the bare-hull C_m must be the closed form: Munk (k2 - k1) rho V u w
    // plus the crossflow part, with nothing of the fins.
    use airship_core::aero::Configuration;
    for coupling in [
        airship_core::vehicle::FinAddedMassCoupling::Paper,
        airship_core::vehicle::FinAddedMassCoupling::MassMatrixOnly,
    ] {
        let mut s = common::skyship_spec();
        s.aerodynamics.fin_added_mass_coupling = coupling;
        let with = Model::new(&s).unwrap();
        s.fins.clear();
        let bare = Model::new(&s).unwrap();
        for deg in [0.0_f64, 5.0, 10.0, 20.0] {
            let a = deg.to_radians();
            let h = with.static_coefficients(12.86, a, Configuration::BareHull);
            let b = bare.static_coefficients(12.86, a, Configuration::BareHull);
            let bf = bare.static_coefficients(12.86, a, Configuration::HullWithFins);
            assert_eq!(h, b, "{deg} deg");
            assert!((b.0 - bf.0).abs() < 1e-12 && (b.1 - bf.1).abs() < 1e-12);
        }
        let a = 5.0_f64.to_radians();
        let (u, w) = (12.86 * a.cos(), 12.86 * a.sin());
        let ma = &bare.added_mass_hull();
        let munk = (ma[(2, 2)] - ma[(0, 0)]) * u * w;
        let cf = bare.crossflow().eval(1.225, &air([u, 0.0, w], [0.0; 3]));
        let q = 0.5 * 1.225 * 12.86 * 12.86;
        let want =
            (munk + cf.moment.y) / (q * bare.reference_area_m2() * bare.reference_length_m());
        let got = with
            .static_coefficients(12.86, a, Configuration::BareHull)
            .1;
        assert!((got - want).abs() < 1e-12 * want.abs(), "{got} vs {want}");
    }
}

#[test]
fn fin_added_mass_coupling_option_changes_only_the_velocity_coupling() {
    // "paper": M_A = M_AH + M_AF in the Kirchhoff coupling; "mass_matrix_only": M_AH there. The
    // mass matrix M + M_A is the same; the coupling differs by exactly the coupling of M_AF alone,
    // whose steady pitch part is the fins' Munk couple (m_F33 - m_F11) u w (Eq. 6).
    let mut s = common::skyship_spec();
    s.aerodynamics.fin_added_mass_coupling = airship_core::vehicle::FinAddedMassCoupling::Paper;
    let paper = Model::new(&s).unwrap();
    s.aerodynamics.fin_added_mass_coupling =
        airship_core::vehicle::FinAddedMassCoupling::MassMatrixOnly;
    let alt = Model::new(&s).unwrap();
    assert_eq!(paper.total_mass_inverse(), alt.total_mass_inverse());
    assert_eq!(paper.coupling_added_mass(), paper.added_mass());
    assert_eq!(alt.coupling_added_mass(), alt.added_mass_hull());
    let a = air([12.0, -1.0, 1.5], [0.01, -0.02, 0.03]);
    let cp = added_mass::coupling(&added_mass::Blocks::of(paper.coupling_added_mass()), &a);
    let ca = added_mass::coupling(&added_mass::Blocks::of(alt.coupling_added_mass()), &a);
    let cf = added_mass::coupling(&Blocks::of(paper.added_mass_fins()), &a);
    let d = cp - ca - cf;
    assert!(d.force.norm() + d.moment.norm() < 1e-9 * (cp.force.norm() + cp.moment.norm()));
    // Through the whole evaluation (summed and itemised paths): the same difference.
    let st = State {
        velocity_m_s: a.v_air,
        omega_rad_s: a.omega,
        ..State::rest()
    };
    let dw =
        paper.total_wrench(&st, &Inputs::default()) - alt.total_wrench(&st, &Inputs::default());
    assert!((dw.moment - cf.moment).norm() < 1e-9 * cf.moment.norm());
    let steady = added_mass::coupling(
        &Blocks::of(paper.added_mass_fins()),
        &air([12.0, 0.0, 1.5], [0.0; 3]),
    );
    let f = &paper.added_mass_fins();
    assert!(
        (steady.moment.y - (f[(2, 2)] - f[(0, 0)]) * 12.0 * 1.5).abs()
            < 1e-9 * steady.moment.y.abs()
    );
}

// ---------------------------------------------------------------- Oracles added for issue 14

/// The ellipsoid's crossflow integrals from eps0 = 0.905 L to the tail in closed form
/// (semi-axes a, b; t = eps/a - 1, t0 = 0.81): (B, B_x, A, A_x) of docs/model.md,
/// B = S(L) - S(eps0) = -pi b^2 (1 - t0^2), B_x = int S' x = 2 pi b^2 a (1 - t0^3)/3,
/// A = int 2R = a b (pi/2 - t0 sqrt(1 - t0^2) - asin t0), A_x = int 2R x = -2 a^2 b (1 - t0^2)^1.5 / 3.
fn ellipsoid_crossflow_integrals(a: f64, b: f64) -> (f64, f64, f64, f64) {
    let t0 = 0.81_f64;
    (
        -PI * b * b * (1.0 - t0 * t0),
        2.0 * PI * b * b * a * (1.0 - t0.powi(3)) / 3.0,
        a * b * (PI / 2.0 - t0 * (1.0 - t0 * t0).sqrt() - t0.asin()),
        -2.0 * a * a * b * (1.0 - t0 * t0).powf(1.5) / 3.0,
    )
}

#[test]
fn hull_crossflow_side_force_and_yaw_moment_match_the_ellipsoid_closed_form() {
    // Eqs. (11)-(15) in the yaw plane on the 20 x 5 m ellipsoid, sideslip and yaw rate:
    // v_V = v + r x0 at eps0 (x0 = -8.1 m), c = |v_V|,
    //   F_y = -[-rho u (k2 - k1) B + rho c eta C_DC A / 2] v_V,
    //   M_z = -[-rho u (k2 - k1) B_x + rho c eta C_DC A_x / 2] v_V,
    // with the integrals in closed form (above). Signs: both parts oppose the sideslip, and the aft
    // load turns the nose into the relative wind (M_z > 0 for v_V > 0). Tolerance 1e-6 relative:
    // the 400-panel Gauss rule on sqrt(1 - t^2), whose slope is unbounded at the tail
    // (measured 2e-8).
    let m = common::ellipsoid();
    let (rho, u) = (1.225, 10.0);
    let k = factors::lamb(4.0);
    let (bb, bx, aa, ax) = ellipsoid_crossflow_integrals(10.0, 2.5);
    let x0 = m.crossflow().forward.x0_m;
    assert!((x0 + 8.1).abs() < 1e-12);
    for (v, r) in [(1.5, 0.0), (-2.0, 0.0), (0.0, 0.05), (0.8, -0.1)] {
        let t = m.crossflow().eval(rho, &air([u, v, 0.0], [0.0, 0.0, r]));
        let vv: f64 = v + r * x0;
        let c = vv.abs();
        let visc = 0.5 * rho * c * m.crossflow().eta * 1.2;
        let fy = -(-rho * u * (k.k2 - k.k1) * bb + visc * aa) * vv;
        let mz = -(-rho * u * (k.k2 - k.k1) * bx + visc * ax) * vv;
        assert!(
            (t.force.y - fy).abs() < 1e-6 * fy.abs(),
            "v {v} r {r}: F_y {} vs {fy}",
            t.force.y
        );
        assert!(
            (t.moment.z - mz).abs() < 1e-6 * mz.abs(),
            "v {v} r {r}: M_z {} vs {mz}",
            t.moment.z
        );
        assert!(t.force.y * vv < 0.0 && t.moment.z * vv > 0.0, "v {v} r {r}");
        assert!(t.force.z.abs() + t.moment.y.abs() + t.moment.x.abs() < 1e-12 * fy.abs());
    }
}

#[test]
fn fin_downwash_on_the_hull_is_eq21_integrated_directly() {
    // Eq. (21) directly: the hull carries rho V S dw_d/deps per unit length, w_d = V (C_La/C_la)
    // alpha_F g(eps) along the fin's lift direction, g the Eq. (22) kernel integral (itself checked
    // against Biot-Savart above). Here dw_d/deps is a central difference of g on a 1 mm grid and the
    // integral a trapezoid rule, independent of the code's integration by parts. Starboard fin of
    // a + tail (n = (0, 0, -1), e_s = +y) on the 20 x 5 m ellipsoid: the hull force is along the
    // fin's own force and its moment M_y = int x dF_z, nose-down for w > 0 like the fin's.
    // Tolerance 1e-4 relative: the O(h^2) difference and trapezoid errors (h = 1 mm).
    let m = finned_ellipsoid([0.0, 90.0, 180.0, 270.0], None);
    let f = &m.fins()[1];
    let flow = f.aero.flow(1.225, &air([20.0, 0.0, 1.0], [0.0; 3]));
    let got = f.downwash.eval(&f.aero, &flow);
    let own = f.aero.normal_force(&flow);
    let n = 20000;
    let h = 20.0 / n as f64;
    let g = |e: f64| f.aero.geom.downwash_kernel(e);
    let (mut j0, mut j1) = (0.0, 0.0);
    for i in 1..n {
        let e = i as f64 * h;
        let dg = (g(e + h) - g(e - h)) / (2.0 * h);
        j0 += h * m.hull().area(e) * dg;
        j1 += h * m.hull().area(e) * m.hull().x_of(e) * dg;
    }
    // Force along the lift direction (-n sign(alpha)): F = -rho V^2 kappa alpha J0 n.
    let scale = -1.225 * flow.speed * flow.speed * f.aero.lift_slope_ratio * flow.alpha;
    let fz = scale * j0 * f.aero.geom.normal.z;
    let my = scale * j1 * f.aero.geom.span_dir.y;
    assert!(
        (got.force.z - fz).abs() < 1e-4 * fz.abs(),
        "F_z {} vs {fz}",
        got.force.z
    );
    assert!(
        (got.moment.y - my).abs() < 1e-4 * my.abs(),
        "M_y {} vs {my}",
        got.moment.y
    );
    assert!(got.force.z < 0.0 && own.force.z < 0.0, "up, with the fin");
    assert!(
        got.moment.y < 0.0 && own.moment.y < 0.0,
        "nose-down, with the fin"
    );
    assert!(got.force.y.abs() + got.moment.z.abs() < 1e-12 * got.force.z.abs());
}

#[test]
fn k44_and_the_roll_added_inertia_of_flat_fins() {
    // k44 (Fig. 4) is normalised so that R/b = 0, a cruciform of flat plates, gives exactly
    // m44 = (2/pi) rho b^4 per unit length (Bryson 1954; data/k44_cruciform.csv): k44(0) = 1.
    assert_eq!(factors::k44(0.0), 1.0);
    assert_eq!(factors::k44(1.0), 0.0, "no fin left when b = R");
    // Through the model: four rectangular fins (chord c) on a hull of radius 2e-4 m at the fins,
    // eta_f = 1: m44 = (2/pi) rho b^4 c. Tolerance 1e-3: R/b = 1e-4 and k44 rises as (R/b)^2.
    let rho = 1.225;
    let (c, span) = (4.0, 3.0);
    let roll_of = |rolls: &[f64]| {
        let mut s = common::ellipsoid_spec();
        s.hull.length_m = 100.0;
        s.hull.max_diameter_m = 4e-4;
        s.mass.as_mut().unwrap().total_kg = 1.0;
        s.mass.as_mut().unwrap().cg_m = [0.0; 3];
        s.mass.as_mut().unwrap().inertia_kg_m2.ixx = 1.0;
        s.mass.as_mut().unwrap().inertia_kg_m2.iyy = 1.0;
        s.mass.as_mut().unwrap().inertia_kg_m2.izz = 1.0;
        s.thrusters.clear();
        s.fins = rolls
            .iter()
            .map(|&r| rect_fin("f", r, 50.0 - 0.5 * c, c, span))
            .collect();
        s.aerodynamics.fin_added_mass_efficiency = Some(1.0);
        let m = Model::new(&s).unwrap();
        (m.added_mass_fins()[(3, 3)], m.fins()[0].aero.geom.s_tip_m)
    };
    let (m44, b) = roll_of(&[0.0, 90.0, 180.0, 270.0]);
    let want = 2.0 / PI * rho * b.powi(4) * c;
    assert!((m44 - want).abs() / want < 1e-3, "{m44} vs {want}");
    // Two fins (a flat plate of half-width b): the exact value is pi rho b^4 / 8 per unit length
    // (Lamb, Hydrodynamics sec. 72). The model gives each fin a quarter of the cruciform value,
    // rho b^4 / pi for the pair: 8/pi^2 = 0.81 of the exact value, 19 % low. This pins that
    // known deviation of the generalisation to non-cruciform tails (docs/model.md, Eq. 9).
    let (m44_2, b) = roll_of(&[0.0, 180.0]);
    let plate = PI / 8.0 * rho * b.powi(4) * c;
    assert!(
        (m44_2 / plate - 8.0 / (PI * PI)).abs() < 1e-3,
        "{m44_2} vs {plate}"
    );
}

#[test]
fn crossflow_eta_reproduces_jorgensen_and_allen_perkins() {
    // Jorgensen, NASA TR R-474 (1977) Fig. 2, digitised (data/crossflow_eta.csv): the nodes exactly.
    let text = include_str!("../data/crossflow_eta.csv");
    for r in csv_rows(text) {
        assert!((factors::crossflow_eta(r[0]) - r[1]).abs() < 1e-12);
    }
    // Allen & Perkins, NACA TR 1048 (1951), the same curve family as quoted independently:
    // L/D 2, 4, 6, 10, 20 -> 0.57, 0.60, 0.62, 0.66, 0.74 (L/D 4 -> 0.60, the point).
    // Tolerance 0.025: the two published curves differ by up to 0.022 (at L/D 10), and both are
    // read off figures.
    for (ld, eta) in [
        (2.0, 0.57),
        (4.0, 0.60),
        (6.0, 0.62),
        (10.0, 0.66),
        (20.0, 0.74),
    ] {
        let got = factors::crossflow_eta(ld);
        assert!((got - eta).abs() < 0.025, "L/D {ld}: {got} vs {eta}");
    }
}
