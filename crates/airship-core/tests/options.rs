//! Every vehicle-file option and geometry path that no other test touches, each against a closed
//! form or a published value (issue 14, "Untested options").
mod common;

use airship_core::fin::FinGeometry;
use airship_core::hull::{Hull, Pchip, ProfileSpec};
use airship_core::terms::control_surface::SurfaceCommands;
use airship_core::terms::AirMotion;
use airship_core::vehicle::{ChordwiseSpec, ControlSurfaceSpec, FinSpec};
use airship_core::{Inputs, Model, State};
use nalgebra::Vector3;
use std::f64::consts::PI;

fn air(v: [f64; 3], w: [f64; 3]) -> AirMotion {
    AirMotion {
        v_air: Vector3::from(v),
        omega: Vector3::from(w),
    }
}

fn fin(roll: f64, le: f64, root: f64, tip: f64, span: f64, sweep: f64) -> FinSpec {
    FinSpec {
        name: "f".into(),
        roll_angle_deg: roll,
        root_chord_m: root,
        tip_chord_m: tip,
        span_m: span,
        root_le_station_m: le,
        le_sweep_deg: sweep,
        stall_angle_deg: 20.0,
        chordwise: ChordwiseSpec::FlatPlate,
        lift_slope_ratio: None,
        control: None,
    }
}

/// Simpson's rule with n (even) intervals.
fn simpson(a: f64, b: f64, n: usize, f: impl Fn(f64) -> f64) -> f64 {
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for i in 1..n {
        s += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

// ---------------------------------------------------------------- Planform integrals (Eq. 20)

#[test]
fn swept_tapered_planform_integrals_match_the_trapezoid_closed_forms() {
    // A swept, tapered flat-plate fin on the 20 x 5 m ellipsoid. With c(s) linear from c_r at the
    // root (s = R) to c_t at the tip (s = R + b) and the flat plate's 2 pi at the quarter chord:
    //   area = (c_r + c_t) b / 2; effective AR = 2 b^2 / area;
    //   tan(L_c/2) = tan(L_LE) + (c_t - c_r) / (2 b);
    //   I0 = 2 pi int c(s) (1 + R^2/s^2) ds
    //      = 2 pi [(c_r - k R)(b + R - R^2/(R + b)) + k ((R + b)^2 - R^2)/2 + k R^2 ln((R + b)/R)],
    //      k = (c_t - c_r)/b;
    //   I_x = 2 pi int c(s) (1 + R^2/s^2) x(le(s) + c(s)/4) ds, I_s = 2 pi int c (1 + R^2/s^2) s ds
    // (the last two by Simpson's rule on 2000 intervals, exact to 1e-12 for these smooth
    // integrands). Tolerance 1e-9: the code's 2-D Gauss rule is exact to rounding for the
    // polynomial parts and converges fast on 1/s^2.
    let h = common::ellipsoid();
    let (cr, ct, b, sweep, le_r) = (3.0, 1.2, 1.8, 40.0_f64, 14.5);
    let g = FinGeometry::new(&fin(90.0, le_r, cr, ct, b, sweep), h.hull());
    let r = g.s_root_m;
    assert!((r - h.hull().radius(le_r + 0.5 * cr)).abs() < 1e-15);
    let area = 0.5 * (cr + ct) * b;
    assert!((g.area_m2 - area).abs() < 1e-12);
    assert!((g.effective_aspect_ratio - 2.0 * b * b / area).abs() < 1e-12);
    let tan_c2 = sweep.to_radians().tan() + (ct - cr) / (2.0 * b);
    assert!((g.half_chord_sweep_rad - tan_c2.atan()).abs() < 1e-12);
    let k = (ct - cr) / b;
    let i0 = 2.0
        * PI
        * ((cr - k * r) * (b + r - r * r / (r + b))
            + k * ((r + b).powi(2) - r * r) / 2.0
            + k * r * r * ((r + b) / r).ln());
    assert!((g.int_0 - i0).abs() < 1e-9 * i0, "I0 {} vs {i0}", g.int_0);
    let c = |s: f64| cr + k * (s - r);
    let le = |s: f64| le_r + (s - r) * sweep.to_radians().tan();
    let ix = 2.0
        * PI
        * simpson(r, r + b, 2000, |s| {
            c(s) * (1.0 + r * r / (s * s)) * h.hull().x_of(le(s) + 0.25 * c(s))
        });
    let is = 2.0 * PI * simpson(r, r + b, 2000, |s| c(s) * (1.0 + r * r / (s * s)) * s);
    assert!(
        (g.int_x - ix).abs() < 1e-9 * ix.abs(),
        "I_x {} vs {ix}",
        g.int_x
    );
    assert!((g.int_s - is).abs() < 1e-9 * is, "I_s {} vs {is}", g.int_s);
    // alpha_F is taken at the mid-span quarter chord (Eq. 18).
    let sm = r + 0.5 * b;
    let xq = h.hull().x_of(le(sm) + 0.25 * c(sm));
    assert!((g.reference_point_m - Vector3::new(xq, sm, 0.0)).norm() < 1e-12);
    // Stations covered: the root LE to the root TE (the tip TE, 14.5 + 1.8 tan 40 + 1.2 = 17.21,
    // lies ahead of the root TE at 17.5).
    assert!((g.station_start_m - le_r).abs() < 1e-12);
    assert!((g.station_end_m - (le_r + cr)).abs() < 1e-12);
}

#[test]
fn chordwise_tables_give_their_lift_slope_and_centre_of_pressure() {
    // ChordwiseSpec::Table: dDeltaCp/dalpha given at chord fractions, linear between them.
    // Uniform 2 pi: slope 2 pi, centre of pressure at mid-chord. Linear 4 pi (1 - xi): slope 2 pi,
    // centre of pressure at c/3 (the centroid of a triangle). A table over 0..0.5 only
    // (8 pi (1 - 2 xi)): slope 2 pi, centre at c/6. The table's range is the loaded part of the
    // chord (no extrapolation beyond it). Rectangular fin c = 3 m at 15..18 m, so
    // int_x / int_0 is x at the centre of pressure. Tolerance 1e-12: 16-point Gauss on linear data.
    let h = common::ellipsoid();
    for (xs, dcp, slope, xcp) in [
        (vec![0.0, 1.0], vec![2.0 * PI, 2.0 * PI], 2.0 * PI, 0.5),
        (vec![0.0, 1.0], vec![4.0 * PI, 0.0], 2.0 * PI, 1.0 / 3.0),
        (vec![0.0, 0.5], vec![8.0 * PI, 0.0], 2.0 * PI, 1.0 / 6.0),
        // Loading only between 20 % and 60 % of the chord (5 pi there, nothing outside the table):
        // slope 5 pi x 0.4 = 2 pi, centre of pressure at 0.4 c.
        (vec![0.2, 0.6], vec![5.0 * PI, 5.0 * PI], 2.0 * PI, 0.4),
    ] {
        let mut f = fin(90.0, 15.0, 3.0, 3.0, 2.0, 0.0);
        f.chordwise = ChordwiseSpec::Table {
            x_over_c: xs.clone(),
            dcp_dalpha: dcp,
        };
        let g = FinGeometry::new(&f, h.hull());
        assert!(
            (g.section_lift_slope - slope).abs() < 1e-12,
            "{xs:?}: {}",
            g.section_lift_slope
        );
        let want = h.hull().x_of(15.0 + xcp * 3.0);
        assert!(
            (g.int_x / g.int_0 - want).abs() < 1e-12,
            "{xs:?}: {} vs {want}",
            g.int_x / g.int_0
        );
        // Reverse flow mirrors the loading: the centre of pressure moves to 1 - xcp.
        let gr = FinGeometry::tail_leading(&f, h.hull());
        let want_r = h.hull().x_of(15.0 + (1.0 - xcp) * 3.0);
        assert!((gr.int_x / gr.int_0 - want_r).abs() < 1e-12);
    }
}

// ---------------------------------------------------------------- Fin and flap options

fn with_fins(fins: Vec<FinSpec>, edit: impl Fn(&mut airship_core::VehicleSpec)) -> Model {
    let mut s = common::ellipsoid_spec();
    s.fins = fins;
    edit(&mut s);
    Model::new(&s).unwrap()
}

fn flapped(roll: f64, elev: f64, rud: f64, ail: f64) -> FinSpec {
    let mut f = fin(roll, 15.0, 3.0, 3.0, 2.0, 0.0);
    f.control = Some(ControlSurfaceSpec {
        chord_ratio: 0.3,
        max_deflection_deg: 30.0,
        elevator_gain: Some(elev),
        rudder_gain: Some(rud),
        aileron_gain: Some(ail),
        span_fraction: 1.0,
    });
    f
}

#[test]
fn lift_slope_ratio_override_replaces_helmbold_everywhere() {
    // `lift_slope_ratio` replaces Eq. (17)'s factor: the fin's normal force and its flap's lift
    // both scale with it exactly (Eqs. 16 and 24 are linear in C_L_alpha).
    let base = with_fins(vec![flapped(90.0, 1.0, 0.0, 0.0)], |_| {});
    let mut f = flapped(90.0, 1.0, 0.0, 0.0);
    f.lift_slope_ratio = Some(0.3);
    let over = with_fins(vec![f], |_| {});
    assert_eq!(over.fins()[0].aero.lift_slope_ratio, 0.3);
    let helm = base.fins()[0].aero.lift_slope_ratio;
    let a = air([10.0, 0.0, 0.7], [0.0; 3]);
    let fa = |m: &Model| {
        let f = &m.fins()[0];
        f.aero.normal_force(&f.aero.flow(1.225, &a)).force.z
    };
    assert!((fa(&over) / fa(&base) - 0.3 / helm).abs() < 1e-12);
    let cl = |m: &Model| m.fins()[0].flap.as_ref().unwrap().cl_delta;
    assert!((cl(&over) / cl(&base) - 0.3 / helm).abs() < 1e-12);
}

#[test]
fn raymer_eta_d_gives_the_published_chart_values() {
    // flap_eta_d = "raymer": 0.80 at 5-10 deg, 0.69 at 20, 0.52 at 30 deg (Raymer/Gudmundsson
    // plain-flap chart, quoted in data/plain_flap_eta_d.csv), linear between, 1 at 0 deg. The flap's
    // lift against the Roskam default (1.0 below 10 deg for c_f/c = 0.3, Roskam Part VI Fig. 8.13)
    // at 8 deg is therefore 0.80. Tolerance 1e-12: table values.
    use airship_core::factors::{EtaDCurve, EtaDSource};
    let r = EtaDCurve::new(EtaDSource::Raymer, 0.3);
    for (deg, want) in [
        (5.0, 0.80),
        (10.0, 0.80),
        (20.0, 0.69),
        (30.0, 0.52),
        (25.0, 0.605),
        (2.5, 0.90),
        (-20.0, 0.69),
    ] {
        let got = r.at(f64::to_radians(deg));
        assert!((got - want).abs() < 1e-12, "{deg}: {got} vs {want}");
    }
    let roskam = with_fins(vec![flapped(90.0, 1.0, 0.0, 0.0)], |_| {});
    let raymer = with_fins(vec![flapped(90.0, 1.0, 0.0, 0.0)], |s| {
        s.aerodynamics.flap_eta_d = EtaDSource::Raymer;
    });
    let lift = |m: &Model| {
        let s = State {
            velocity_m_s: Vector3::new(10.0, 0.0, 0.0),
            ..State::rest()
        };
        let u = Inputs {
            elevator_rad: 8f64.to_radians(),
            ..Default::default()
        };
        m.terms(&s, &u).control_surfaces.force.z
    };
    assert!((lift(&raymer) / lift(&roskam) - 0.80).abs() < 1e-12);
}

/// Flap wrenches of a model at 10 m/s axial flow for the given commands.
fn surfaces(m: &Model, e: f64, r: f64, a: f64) -> airship_core::Wrench {
    let s = State {
        velocity_m_s: Vector3::new(10.0, 0.0, 0.0),
        ..State::rest()
    };
    let u = Inputs {
        elevator_rad: e,
        rudder_rad: r,
        aileron_rad: a,
        ..Default::default()
    };
    m.terms(&s, &u).control_surfaces
}

#[test]
fn aileron_gains_give_a_pure_rolling_moment() {
    // + tail with aileron gain 1 on both horizontal fins (and elevator gains +1/-1): the starboard
    // flap pushes up (n = (0, 0, -1)) at y = +s_mid and the port flap down at y = -s_mid, so
    // aileron gives no force (beyond the flaps' drag), M_x = -2 s_mid F, no pitch or yaw; and
    // |M_x(aileron)| = s_mid |F_z(elevator)| at the same angle, since the elevator makes the same
    // two forces in the same sense. Tolerance 1e-12 relative: exact mirror images.
    let m = with_fins(
        vec![
            flapped(0.0, 0.0, 1.0, 0.0),
            flapped(90.0, 1.0, 0.0, 1.0),
            flapped(180.0, 0.0, -1.0, 0.0),
            flapped(270.0, -1.0, 0.0, 1.0),
        ],
        |_| {},
    );
    let d = 6f64.to_radians();
    let a = surfaces(&m, 0.0, 0.0, d);
    let e = surfaces(&m, d, 0.0, 0.0);
    let s_mid = m.fins()[1].aero.geom.s_root_m + 1.0;
    let scale = a.moment.x.abs();
    assert!(
        a.moment.x < 0.0,
        "positive aileron: starboard flap up, rolls to port"
    );
    assert!(a.force.y.abs() + a.force.z.abs() < 1e-12 * e.force.z.abs());
    assert!(a.moment.y.abs() + a.moment.z.abs() < 1e-12 * scale);
    assert!((a.moment.x.abs() - s_mid * e.force.z.abs()).abs() < 1e-12 * scale);
    // Lower and upper fins carry no aileron gain: their flaps do not move.
    let f0 = m.fins()[0].flap.as_ref().unwrap();
    assert_eq!(
        f0.deflection(&SurfaceCommands {
            aileron: d,
            ..Default::default()
        }),
        0.0
    );
}

#[test]
fn x_tail_mixing_gives_pure_elevator_rudder_and_aileron_wrenches() {
    // The built-in Skyship-500's X tail (fins at 45/135/225/315 deg, gains +-0.5): the elevator
    // alone gives only F_z, M_y (and flap drag F_x); the rudder only F_y, M_z; with an aileron gain
    // of 1 on every fin the aileron gives only M_x. Each flap then deflects delta/2 and pushes along
    // its normal at 45 deg, so the X tail's elevator force is 4 sin 45 F(delta/2) against the
    // + tail's 2 F(delta): ratio cos 45 deg exactly while eta_d is flat (1.0 below 10 deg for
    // c_f/c = 0.4, Roskam Fig. 8.13) and the lift linear in delta. Tolerances: 1e-12 relative for
    // the zeros (mirror-image fins), 1e-12 for the ratio (the same products).
    let x = common::skyship();
    let plus = common::plus_tail_skyship();
    let d = 4f64.to_radians();
    let e = surfaces(&x, d, 0.0, 0.0);
    assert!(e.force.z < 0.0 && e.moment.y < 0.0, "tail up, nose down");
    assert!(e.force.y.abs() + e.moment.x.abs() + e.moment.z.abs() < 1e-12 * e.force.z.abs());
    let r = surfaces(&x, 0.0, d, 0.0);
    assert!(r.force.y > 0.0 && r.moment.z < 0.0, "tail right, nose left");
    assert!(r.force.z.abs() + r.moment.x.abs() + r.moment.y.abs() < 1e-12 * r.force.y.abs());
    let pe = surfaces(&plus, d, 0.0, 0.0);
    let pr = surfaces(&plus, 0.0, d, 0.0);
    let c45 = std::f64::consts::FRAC_1_SQRT_2;
    assert!(
        (e.force.z / pe.force.z - c45).abs() < 1e-12,
        "{}",
        e.force.z / pe.force.z
    );
    assert!((e.moment.y / pe.moment.y - c45).abs() < 1e-12);
    assert!((r.force.y / pr.force.y - c45).abs() < 1e-12);
    assert!((r.moment.z / pr.moment.z - c45).abs() < 1e-12);
    // Aileron on the X tail: every flap the same way, forces cancel, a pure rolling moment.
    let mut s = common::skyship_spec();
    for f in &mut s.fins {
        f.control.as_mut().unwrap().aileron_gain = Some(1.0);
    }
    let xa = Model::new(&s).unwrap();
    let a = surfaces(&xa, 0.0, 0.0, d);
    assert!(a.moment.x.abs() > 0.0);
    assert!(
        a.force.y.abs() + a.force.z.abs() + a.moment.y.abs() + a.moment.z.abs()
            < 1e-12 * a.moment.x.abs()
    );
}

// ---------------------------------------------------------------- Drag areas, eta, thrust

#[test]
fn drag_area_and_crossflow_eta_overrides_are_used() {
    // hull_drag_area_m2 = 100: F_x = -rho C_DH0 100 u|u| / 2 (Eq. 23). fin_drag_area_m2 = 50: the
    // fins' axial drag sums to -rho C_DF0 50 u|u| / 2 (shares sum to 1; u_F = u in axial flow).
    // crossflow_eta = 0.5: the viscous crossflow scales by 0.5 / eta(L/D) exactly.
    let base = common::skyship();
    let mut s = common::skyship_spec();
    s.aerodynamics.hull_drag_area_m2 = Some(100.0);
    s.aerodynamics.fin_drag_area_m2 = Some(50.0);
    s.aerodynamics.crossflow_eta = Some(0.5);
    let m = Model::new(&s).unwrap();
    let st = State {
        velocity_m_s: Vector3::new(-8.0, 0.0, 0.0),
        ..State::rest()
    };
    let t = m.terms(&st, &Inputs::default());
    let q = 0.5 * 1.225 * 8.0 * 8.0;
    assert!((t.axial_drag_hull.force.x - q * 0.025 * 100.0).abs() < 1e-12 * q);
    assert!((t.axial_drag_fins.force.x - q * 0.006 * 50.0).abs() < 1e-12 * q);
    assert_eq!(m.crossflow().eta, 0.5);
    let a = air([10.0, 0.0, 2.0], [0.0; 3]);
    let (_, v1) = m.crossflow().parts(1.225, &a);
    let (_, v0) = base.crossflow().parts(1.225, &a);
    assert!((v1.force.z / v0.force.z - 0.5 / base.crossflow().eta).abs() < 1e-12);
}

#[test]
fn thruster_vectoring_is_clamped_to_its_range() {
    // Skyship-500 thrusters: vectoring -90..+110 deg. A 150 deg command acts as 110 deg, a -120 deg
    // command as -90 deg: force T (cos mu, 0, -sin mu) in total, for T within the 2 x 7000 N limit.
    let m = common::skyship();
    for (cmd, acts) in [(150.0_f64, 110.0_f64), (-120.0, -90.0), (30.0, 30.0)] {
        let w = m.thrust_wrench(5000.0, cmd.to_radians());
        let mu = acts.to_radians();
        let want = Vector3::new(5000.0 * mu.cos(), 0.0, -5000.0 * mu.sin());
        assert!(
            (w.force - want).norm() < 1e-9,
            "{cmd} deg: {:?} vs {want:?}",
            w.force
        );
    }
    // Thrust limit: each of the two takes half the command, at most 7000 N.
    assert!((m.thrust_wrench(20000.0, 0.0).force.x - 14000.0).abs() < 1e-9);
}

// ---------------------------------------------------------------- Table hulls: PCHIP and eps1

#[test]
fn pchip_slopes_are_fritsch_carlson_and_the_derivative_is_the_values_slope() {
    // Fritsch & Carlson (1980) with Brodlie's weights: at an interior node on a uniform grid the
    // slope is the harmonic mean of the neighbouring secant slopes, 2 / (1/d0 + 1/d1); at a local
    // extremum it is 0; linear data are reproduced exactly. x = 0..3, y = 0, 1, 3, 4:
    // secants 1, 2, 1 -> node slopes 4/3 at x = 1 and x = 2.
    let p = Pchip::new(&[0.0, 1.0, 2.0, 3.0], &[0.0, 1.0, 3.0, 4.0]);
    assert!((p.eval(1.0).1 - 4.0 / 3.0).abs() < 1e-14);
    assert!((p.eval(2.0).1 - 4.0 / 3.0).abs() < 1e-14);
    let q = Pchip::new(&[0.0, 1.0, 2.0, 3.0], &[0.0, 1.0, 0.5, 2.0]);
    assert_eq!(q.eval(1.0).1, 0.0);
    assert_eq!(q.eval(2.0).1, 0.0);
    let lin = Pchip::new(&[0.0, 0.5, 2.0, 3.0], &[1.0, 2.0, 5.0, 7.0]);
    for t in [0.1, 0.7, 1.9, 2.5] {
        let (v, d) = lin.eval(t);
        assert!((v - (1.0 + 2.0 * t)).abs() < 1e-14 && (d - 2.0).abs() < 1e-13);
    }
    // The returned derivative is the derivative of the returned value (central difference,
    // error ~ h^2 f''' ~ 1e-10 at h = 1e-5).
    for t in [0.3, 1.4, 2.2, 2.9] {
        let h = 1e-5;
        let fd = (p.eval(t + h).0 - p.eval(t - h).0) / (2.0 * h);
        assert!((p.eval(t).1 - fd).abs() < 1e-8, "{t}");
    }
}

#[test]
fn table_hull_area_slope_and_eps1_agree_with_the_profile() {
    // The Skyship-500's table hull: dS/deps (analytic, from the PCHIP derivative) against a central
    // difference of S (1e-6 of max |S'|), and eps1 (Eq. 11) against the most negative slope on an
    // independent grid of 52 000 points (1 mm), to the code's grid resolution L/4000 = 13 mm.
    // Then eps0 = 0.378 L + 0.527 eps1 exactly.
    let m = common::skyship();
    let h = &m.hull();
    let l = h.length_m;
    let mut smax = 0.0_f64;
    let mut worst = (0.0, f64::INFINITY);
    for i in 1..52000 {
        let e = l * i as f64 / 52000.0;
        let fd = (h.area(e + 1e-6) - h.area(e - 1e-6)) / 2e-6;
        smax = smax.max(fd.abs());
        if fd < worst.1 {
            worst = (e, fd);
        }
        assert!((h.area_slope(e) - fd).abs() < 1e-6 * 50.0, "{e}");
    }
    assert!(
        (h.eps1_m - worst.0).abs() <= l / 4000.0,
        "{} vs {}",
        h.eps1_m,
        worst.0
    );
    assert!((m.crossflow().eps0_m() - (0.378 * l + 0.527 * h.eps1_m)).abs() < 1e-12);
    // A table of an ellipse's exact offsets puts eps1 at the last interval: the ellipse's
    // slope -4 pi b^2 t / L is most negative at the tail.
    let xs: Vec<f64> = (0..=40).map(|i| i as f64 / 40.0).collect();
    let rs: Vec<f64> = xs
        .iter()
        .map(|x| (1.0 - (2.0 * x - 1.0_f64).powi(2)).max(0.0).sqrt())
        .collect();
    let t = Hull::new(
        20.0,
        5.0,
        &ProfileSpec::Table {
            x_over_l: xs,
            r_over_rmax: rs,
        },
    );
    assert!(t.eps1_m > 20.0 * 39.0 / 40.0, "{}", t.eps1_m);
}

// ---------------------------------------------------------------- Mass properties

#[test]
fn skyship_inertia_about_the_cv_by_hand() {
    // vehicles/skyship500.toml states the inertia about the CG (Ixx 275,201, Iyy 850,900,
    // Izz 649,699 kg m^2, no products), m = 6,309 kg, CG 5.18 m below the CV. Parallel axes:
    // I_yy,CV = 850,900 + 6,309 x 5.18^2 = 1,020,186 kg m^2 (the 1.020e6), the same shift on
    // I_xx, none on I_zz (the offset is along z). Tolerance 1e-9 relative.
    let m = common::skyship();
    let j = m.inertia_cv();
    let shift = 6309.0 * 5.18 * 5.18;
    assert!((j[(1, 1)] - 1_020_186.0).abs() < 1.0, "{}", j[(1, 1)]);
    for (i, want) in [(0, 275201.0 + shift), (1, 850900.0 + shift), (2, 649699.0)] {
        assert!((j[(i, i)] - want).abs() < 1e-9 * want, "{i}: {}", j[(i, i)]);
    }
    assert!(j[(0, 2)].abs() + j[(0, 1)].abs() + j[(1, 2)].abs() == 0.0);
}

#[test]
fn parallel_axis_theorem_moves_products_of_inertia_with_their_sign() {
    // CG at (1, 0, 2) m from the CV, inertia about the CG diagonal: about the CV
    // I_xz = int x z dm = m x_g z_g = 2 m, so J[0][2] = -I_xz = -2 m (positive-integral convention,
    // J = [[Ixx, -Ixy, -Ixz], ...]); I_xx += m z^2, I_yy += m (x^2 + z^2), I_zz += m x^2. The same
    // tensor stated about the CV must give the same model. And the rigid-body mass matrix of Eq. (2)
    // has M[u][q] = m z_g, M[w][q] = -m x_g (r_g x omega with omega = q e_y).
    let mut s = common::ellipsoid_spec();
    s.mass.as_mut().unwrap().cg_m = [1.0, 0.0, 2.0];
    let mk = 320.7;
    let m = Model::new(&s).unwrap();
    let j = m.inertia_cv();
    assert!((j[(0, 2)] + 2.0 * mk).abs() < 1e-9 && (j[(2, 0)] + 2.0 * mk).abs() < 1e-9);
    assert!((j[(0, 0)] - (801.75 + 4.0 * mk)).abs() < 1e-9);
    assert!((j[(1, 1)] - (6815.0 + 5.0 * mk)).abs() < 1e-9);
    assert!((j[(2, 2)] - (6815.0 + mk)).abs() < 1e-9);
    let mm = m.mass_matrix();
    assert!((mm[(0, 4)] - mk * 2.0).abs() < 1e-9 && (mm[(2, 4)] + mk * 1.0).abs() < 1e-9);
    let mut s2 = s.clone();
    s2.mass.as_mut().unwrap().inertia_about = airship_core::vehicle::InertiaPoint::Cv;
    s2.mass.as_mut().unwrap().inertia_kg_m2.ixx = j[(0, 0)];
    s2.mass.as_mut().unwrap().inertia_kg_m2.iyy = j[(1, 1)];
    s2.mass.as_mut().unwrap().inertia_kg_m2.izz = j[(2, 2)];
    s2.mass.as_mut().unwrap().inertia_kg_m2.ixz = 2.0 * mk;
    let m2 = Model::new(&s2).unwrap();
    assert!((m2.inertia_cv() - j).norm() < 1e-9);
}
