//! Command-line options and scenario fields against closed forms (issue 14): the order and sign of
//! `--alpha`/`--beta`, `aero` against the ellipsoid's closed form, speed units, `--climb`, scenario
//! wind, trim aids and speed-hold target, multi-column schedules, batch tables without `run`.
mod common;
use common::{airship_in, json_in};
use std::f64::consts::PI;
use std::path::Path;

const ELLIPSOID: &str = include_str!("../../../vehicles/ellipsoid.toml");
const SKYSHIP: &str = include_str!("../../../vehicles/skyship500.toml");
const DOUBLET: &str = include_str!("../../../scenarios/elevator_doublet.toml");

fn f(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// The 20 x 5 m ellipsoid's crossflow integrals from eps0 = 0.905 L to the tail, in closed form
/// (t = eps/a - 1, t0 = 0.81): B = -pi b^2 (1 - t0^2), B_x = 2 pi b^2 a (1 - t0^3)/3,
/// A = a b (pi/2 - t0 sqrt(1 - t0^2) - asin t0), A_x = -2 a^2 b (1 - t0^2)^1.5 / 3.
fn ellipsoid_integrals() -> (f64, f64, f64, f64) {
    let (a, b, t0) = (10.0_f64, 2.5_f64, 0.81_f64);
    (
        -PI * b * b * (1.0 - t0 * t0),
        2.0 * PI * b * b * a * (1.0 - t0.powi(3)) / 3.0,
        a * b * (PI / 2.0 - t0 * (1.0 - t0 * t0).sqrt() - t0.asin()),
        -2.0 * a * a * b * (1.0 - t0 * t0).powf(1.5) / 3.0,
    )
}

#[test]
fn forces_alpha_and_beta_have_their_order_and_sign() {
    // `forces ellipsoid --speed 10 --alpha 4 --beta -2`: air velocity (V cos a cos b, V sin b,
    // V sin a cos b). On the bare ellipsoid the hull crossflow (Eqs. 11-15, closed-form integrals
    // above) and the Munk moment (m33 - m11) u w, -(m22 - m11) u v are known, so swapping alpha and
    // beta, or flipping beta's sign, moves or flips F_y, F_z, M_y, M_z. Tolerance 1e-6 relative
    // (the 400-panel quadrature of sqrt(1 - t^2) near the tail, measured 2e-8).
    let d = Path::new(".");
    let veh = json_in(d, &["vehicle", "ellipsoid", "--json"]);
    let (k1, k2) = (f(&veh["hull"]["lamb_k1"]), f(&veh["hull"]["lamb_k2"]));
    let eta = f(&veh["aerodynamics"]["crossflow_eta"]);
    let am = json_in(d, &["added-mass", "ellipsoid", "--json"]);
    let (m11, m22, m33) = (
        f(&am["hull"][0][0]),
        f(&am["hull"][1][1]),
        f(&am["hull"][2][2]),
    );
    let v = json_in(
        d,
        &[
            "forces",
            "ellipsoid",
            "--speed",
            "10",
            "--alpha",
            "4",
            "--beta",
            "-2",
            "--json",
        ],
    );
    let (a, b) = (4f64.to_radians(), (-2f64).to_radians());
    let (u, vv, w) = (
        10.0 * a.cos() * b.cos(),
        10.0 * b.sin(),
        10.0 * a.sin() * b.cos(),
    );
    let rho = 1.225;
    let (bb, bx, aa, ax) = ellipsoid_integrals();
    let c = (vv * vv + w * w).sqrt();
    let visc = 0.5 * rho * c * eta * 1.2;
    let pf = -rho * u * (k2 - k1) * bb + visc * aa;
    let pm = -rho * u * (k2 - k1) * bx + visc * ax;
    let hv = &v["terms"]["hull_viscous"];
    let want = [
        ("F_y", f(&hv["force_n"][1]), -pf * vv),
        ("F_z", f(&hv["force_n"][2]), -pf * w),
        ("M_y", f(&hv["moment_n_m"][1]), pm * w),
        ("M_z", f(&hv["moment_n_m"][2]), -pm * vv),
    ];
    for (name, got, want) in want {
        assert!(
            (got - want).abs() < 1e-6 * want.abs(),
            "hull_viscous {name}: {got} vs {want}"
        );
    }
    assert!(
        f(&hv["force_n"][1]) > 0.0,
        "beta < 0: v < 0, the side force is +y"
    );
    let munk = &v["terms"]["added_mass_coupling"]["moment_n_m"];
    let (my, mz) = ((m33 - m11) * u * w, -(m22 - m11) * u * vv);
    assert!((f(&munk[1]) - my).abs() < 1e-9 * my.abs());
    assert!((f(&munk[2]) - mz).abs() < 1e-9 * mz.abs());
    assert!(f(&munk[0]).abs() < 1e-9 * my.abs());
}

#[test]
fn aero_matches_the_ellipsoid_closed_form_at_every_angle() {
    // Ellipsoid with C_DC = 0: only the potential-flow parts remain. Munk moment
    // (k2 - k1) rho V u w, and the removal of the potential load aft of eps0 (Eq. 11, 14):
    //   F_z = rho u w (k2 - k1) B,  M_y = (k2 - k1) rho u w (V - B_x)
    // with B = -pi b^2 (1 - t0^2), B_x = 2 pi b^2 a (1 - t0^3)/3 (closed forms above), so
    //   C_N = -F_z / (q V^(2/3)), C_m = M_y / (q V^(2/3) V^(1/3)), q = rho U^2 / 2.
    // Checked at every angle of a sweep through zero, with or without fins (there are none).
    // Tolerance 1e-9 relative plus 1e-12 absolute (at alpha = 0): B and B_x enter through
    // S(eps0) (analytic) and a smooth Gauss integral.
    let dir = tempfile::tempdir().unwrap();
    let text = ELLIPSOID.replace(
        "crossflow_drag_coefficient = 1.2",
        "crossflow_drag_coefficient = 0.0",
    );
    assert_ne!(text, ELLIPSOID);
    std::fs::write(dir.path().join("e.toml"), text).unwrap();
    let v = json_in(
        dir.path(),
        &[
            "aero",
            "e.toml",
            "--speed",
            "15",
            "--alpha-sweep",
            "-12:12:3",
            "--json",
        ],
    );
    let veh = json_in(dir.path(), &["vehicle", "e.toml", "--json"]);
    let (k1, k2) = (f(&veh["hull"]["lamb_k1"]), f(&veh["hull"]["lamb_k2"]));
    let vol = 4.0 / 3.0 * PI * 10.0 * 2.5 * 2.5;
    let (bb, bx, _, _) = ellipsoid_integrals();
    let (rho, speed) = (1.225, 15.0);
    let q = 0.5 * rho * speed * speed;
    let alphas: Vec<f64> = v["alpha_deg"].as_array().unwrap().iter().map(f).collect();
    assert_eq!(alphas, (-4..=4).map(|i| 3.0 * i as f64).collect::<Vec<_>>());
    for (i, deg) in alphas.iter().enumerate() {
        let a = deg.to_radians();
        let (u, w) = (speed * a.cos(), speed * a.sin());
        let cn = -(rho * u * w * (k2 - k1) * bb) / (q * vol.powf(2.0 / 3.0));
        let cm = (k2 - k1) * rho * u * w * (vol - bx) / (q * vol);
        for key in ["hull", "hull_fins"] {
            let (gn, gm) = (f(&v[key]["cn"][i]), f(&v[key]["cm"][i]));
            assert!(
                (gn - cn).abs() < 1e-9 * cn.abs() + 1e-12,
                "{key} C_N at {deg}: {gn} vs {cn}"
            );
            assert!(
                (gm - cm).abs() < 1e-9 * cm.abs() + 1e-12,
                "{key} C_m at {deg}: {gm} vs {cm}"
            );
        }
        if *deg > 0.0 {
            assert!(
                cn > 0.0 && cm > 0.0,
                "up and nose-up (Munk) at positive alpha"
            );
        }
    }
}

#[test]
fn forces_refuses_non_finite_forces_within_the_speed_limit() {
    // The finite-forces guard itself (the old test stopped at the speed limit): a vehicle whose
    // weight overflows (1e308 kg x g = inf) at an ordinary 10 m/s.
    let dir = tempfile::tempdir().unwrap();
    let text = ELLIPSOID
        .replace("total_kg = 320.7", "total_kg = 1e308")
        .replace("cg_m = [0.0, 0.0, 0.5]", "cg_m = [0.0, 0.0, 0.0]")
        .replace("inertia_about = \"cg\"", "inertia_about = \"cv\"");
    std::fs::write(dir.path().join("huge.toml"), text).unwrap();
    let (c, out, e) = airship_in(
        dir.path(),
        &["forces", "huge.toml", "--speed", "10", "--json"],
    );
    assert_eq!(c, 2, "{e}");
    assert!(out.is_empty(), "{out}");
    assert!(e.contains("not finite"), "{e}");
    assert!(!e.contains("above 150"), "the speed is fine: {e}");
}

#[test]
fn speeds_with_km_per_hour_and_knots() {
    // 90 km/h = 25 m/s exactly; 25 kt = 25 x 1852 / 3600 = 12.8611 m/s (the international knot).
    let d = Path::new(".");
    let t = json_in(d, &["trim", "--speed", "90km/h", "--json"]);
    assert_eq!(f(&t["speed_m_s"]), 25.0);
    let (u, w) = (f(&t["state"]["u_m_s"]), f(&t["state"]["w_m_s"]));
    assert!(((u * u + w * w).sqrt() - 25.0).abs() < 1e-9);
    let v = json_in(d, &["forces", "--speed", "36km/h", "--json"]);
    assert_eq!(f(&v["speed_m_s"]), 10.0);
    let k = json_in(d, &["forces", "--speed", "25kt", "--json"]);
    assert!((f(&k["speed_m_s"]) - 25.0 * 1852.0 / 3600.0).abs() < 1e-12);
}

#[test]
fn climb_trims_fly_the_requested_flight_path() {
    // `trim --speed 12.861 --climb 3`: theta - alpha = 3 deg (no sideslip or bank), and the climb
    // rate u sin(theta) - w cos(theta) = V sin 3 deg. (Steeper or slower, e.g. 5 deg at 10 m/s,
    // the elevator cannot hold the pitch against the CG-below-CV pendulum and the trim fails.)
    let t = json_in(
        Path::new("."),
        &["trim", "--speed", "12.861", "--climb", "3", "--json"],
    );
    assert_eq!(f(&t["climb_deg"]), 3.0);
    let (al, th) = (f(&t["alpha_deg"]), f(&t["theta_deg"]));
    assert!((th - al - 3.0).abs() < 1e-7, "theta {th} alpha {al}");
    let (u, w) = (f(&t["state"]["u_m_s"]), f(&t["state"]["w_m_s"]));
    let thr = th.to_radians();
    let climb = u * thr.sin() - w * thr.cos();
    assert!(
        (climb - 12.861 * 3f64.to_radians().sin()).abs() < 1e-8,
        "{climb}"
    );
    assert!(f(&t["residual_max"]) < 1e-8);
}

/// The elevator-doublet scenario with its doublet removed and `extra` appended.
fn steady_scenario(extra: &str, vehicle: &str) -> String {
    let s = DOUBLET.replace(
        "vehicle = \"skyship500\"",
        &format!("vehicle = \"{vehicle}\""),
    );
    let start = s.find("[[inputs]]").expect("the doublet");
    let end = s[start..]
        .find("amplitude")
        .map(|i| start + i + s[start + i..].find('\n').unwrap() + 1)
        .unwrap();
    format!("{}{}{}", &s[..start], &s[end..], extra)
}

fn fly_json(dir: &Path, scenario: &str, duration: &str) -> serde_json::Value {
    std::fs::write(dir.join("s.toml"), scenario).unwrap();
    json_in(
        dir,
        &[
            "simulate",
            "s.toml",
            "--duration",
            duration,
            "--no-output",
            "--json",
        ],
    )
}

#[test]
fn scenario_wind_moves_the_ship_with_the_air() {
    // `wind_ned_m_s = [3, 0, 0]` in the scenario (the vehicle file has none): trimmed level at
    // 12.861 m/s heading north, the ship flies at V + 3 m/s over the ground for 20 s: 317.22 m.
    // Without the override it would fly 257.22 m. Tolerance 1e-3 m (the trim holds to ~1e-7 m/s).
    let dir = tempfile::tempdir().unwrap();
    let sc = steady_scenario("", "skyship500")
        .replace("[trim]", "wind_ned_m_s = [3.0, 0.0, 0.0]\n\n[trim]");
    let v = fly_json(dir.path(), &sc, "20");
    let fs = &v["final_state"];
    assert!(
        (f(&fs["north_m"]) - (12.861 + 3.0) * 20.0).abs() < 1e-3,
        "{fs}"
    );
    assert!(f(&fs["east_m"]).abs() < 1e-6 && f(&fs["down_m"]).abs() < 1e-3);
}

/// Skyship-500 1,000 kg heavy with 100 N of thrust: it cannot hold itself up at 5 m/s.
fn heavy(dir: &Path) {
    let v = SKYSHIP
        .replace("total_kg = 6309.0", "total_kg = 7309.0")
        .replace("max_thrust_n = 7000.0", "max_thrust_n = 100.0");
    std::fs::write(dir.join("heavy.toml"), v).unwrap();
}

#[test]
fn scenario_trim_aids_hold_a_heavy_ship_level() {
    // `[trim] aids = ["force_z", "moment_y"]`: the trim's explicit aid is part of the flown inputs,
    // so the heavy ship flies level at 5 m/s (without it the trim fails; with the aid but not
    // flying it, it would sink at ~0.8 m/s^2). After 30 s it is where the trim says: 150 m north,
    // at the same height (1e-3 m).
    let dir = tempfile::tempdir().unwrap();
    heavy(dir.path());
    let sc = steady_scenario("", "heavy.toml").replace(
        "speed_m_s = 12.861",
        "speed_m_s = 5.0\naids = [\"force_z\", \"moment_y\"]",
    );
    assert!(sc.contains("aids"), "{sc}");
    let v = fly_json(dir.path(), &sc, "30");
    let fs = &v["final_state"];
    assert!((f(&fs["north_m"]) - 150.0).abs() < 1e-3, "{fs}");
    assert!(f(&fs["down_m"]).abs() < 1e-3, "{fs}");
    let (c, _, e) = airship_in(
        dir.path(),
        &["simulate", "s.toml", "--duration", "1", "--no-output"],
    );
    assert_eq!(c, 0, "{e}");
    std::fs::write(
        dir.path().join("s.toml"),
        sc.replace("aids = [\"force_z\", \"moment_y\"]", ""),
    )
    .unwrap();
    let (c, _, e) = airship_in(
        dir.path(),
        &["simulate", "s.toml", "--duration", "1", "--no-output"],
    );
    assert_eq!(c, 2, "without the aid the trim must fail: {e}");
}

#[test]
fn scenario_speed_hold_target_sets_the_steady_speed() {
    // `[speed_hold] target_m_s = 14, gain 2000 N/(m/s)` from a trim at 12.861 m/s. The proportional
    // law is an exact relation at every instant: thrust = T0 + K (14 - airspeed), with T0 the trim
    // thrust (from `trim`, independently of the run). Checked on every CSV row (1e-6 N), and the
    // ship speeds up towards the target and settles between (the law leaves an offset). With the
    // target ignored (the default, the trim speed) every row would be off by K x 1.139 = 2.3 kN.
    let dir = tempfile::tempdir().unwrap();
    let sc = steady_scenario(
        "\n[speed_hold]\ngain_n_per_m_s = 2000.0\ntarget_m_s = 14.0\n",
        "skyship500",
    );
    std::fs::write(dir.path().join("s.toml"), sc).unwrap();
    let (c, _, e) = airship_in(
        dir.path(),
        &["simulate", "s.toml", "--duration", "200", "--out", "o"],
    );
    assert_eq!(c, 0, "{e}");
    let csv = std::fs::read_to_string(dir.path().join("o/time_history.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let (kt, kv) = (col("thrust_n"), col("airspeed_m_s"));
    let t0 = json_in(dir.path(), &["trim", "--speed", "12.861", "--json"]);
    let thrust0 = f(&t0["controls"]["thrust_n"]);
    let mut last = 0.0;
    for l in csv.lines().skip(1) {
        let r: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        let want = thrust0 + 2000.0 * (14.0 - r[kv]);
        assert!(
            (r[kt] - want).abs() < 1e-6,
            "t = {}: {} vs {want}",
            r[0],
            r[kt]
        );
        last = r[kv];
    }
    assert!(last > 12.861 + 0.3 && last < 14.0, "{last}");
}

#[test]
fn multi_column_schedules_drive_every_column() {
    // A schedule with elevator, rudder and thrust columns: each is interpolated linearly and added
    // to the trim value, in its unit (deg, N).
    let dir = tempfile::tempdir().unwrap();
    let sc = steady_scenario("\n[schedule]\nfile = \"in.csv\"\n", "skyship500")
        .replace("duration_s = 60.0", "duration_s = 4.0");
    std::fs::write(dir.path().join("s.toml"), sc).unwrap();
    std::fs::write(
        dir.path().join("in.csv"),
        "time_s,elevator_deg,rudder_deg,thrust_n\n0,0,2,100\n2,4,-2,300\n4,4,0,0\n",
    )
    .unwrap();
    let (c, _, e) = airship_in(dir.path(), &["simulate", "s.toml", "--out", "o"]);
    assert_eq!(c, 0, "{e}");
    let csv = std::fs::read_to_string(dir.path().join("o/time_history.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    let at = |t: f64, n: &str| rows.iter().find(|r| (r[0] - t).abs() < 1e-9).unwrap()[col(n)];
    let t = json_in(dir.path(), &["trim", "--speed", "12.861", "--json"]);
    let (e0, th0) = (
        f(&t["controls"]["elevator_deg"]),
        f(&t["controls"]["thrust_n"]),
    );
    for (time, e, r, th) in [(1.0, 2.0, 0.0, 200.0), (3.0, 4.0, -1.0, 150.0)] {
        assert!((at(time, "elevator_deg") - e0 - e).abs() < 1e-9, "{time}");
        assert!((at(time, "rudder_deg") - r).abs() < 1e-9, "{time}");
        assert!((at(time, "thrust_n") - th0 - th).abs() < 1e-6, "{time}");
    }
}

#[test]
fn batch_tables_without_a_run_column_are_numbered() {
    // No `run` column: runs are named 1, 2, ... in table order, and the heavier ship of row 2 needs
    // more thrust at the trim (its summary differs in the trim thrust).
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("mc.csv"), "mass.total_kg\n6309\n6500\n").unwrap();
    let (c, _, e) = airship_in(
        dir.path(),
        &[
            "batch",
            "--variations",
            "mc.csv",
            "--duration",
            "2",
            "--out",
            "o",
        ],
    );
    assert_eq!(c, 0, "{e}");
    let s = std::fs::read_to_string(dir.path().join("o/batch_summary.csv")).unwrap();
    let rows: Vec<Vec<&str>> = s.lines().skip(1).map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 2);
    assert_eq!((rows[0][0], rows[1][0]), ("1", "2"));
    assert!(rows.iter().all(|r| r[2] == "ok"), "{s}");
}

#[test]
fn variation_paths_reach_every_fin_and_the_right_index() {
    // `fins[*].stall_angle_deg` must set every fin, `mass.cg_m[2]` only the third component
    // (replaces an assert_ne! on two summary cells).
    use airship_cli::commands::batch::set_path;
    let mut v: toml::Value = toml::from_str(SKYSHIP).unwrap();
    set_path(&mut v, "fins[*].stall_angle_deg", 17.5).unwrap();
    set_path(&mut v, "mass.cg_m[2]", 4.25).unwrap();
    set_path(&mut v, "fins[1].span_m", 3.0).unwrap();
    let spec: airship_core::VehicleSpec = v.try_into().unwrap();
    assert_eq!(spec.fins.len(), 4);
    assert!(spec.fins.iter().all(|f| f.stall_angle_deg == 17.5));
    assert_eq!(spec.mass.as_ref().unwrap().cg_m, [0.0, 0.0, 4.25]);
    let spans: Vec<f64> = spec.fins.iter().map(|f| f.span_m).collect();
    assert_eq!(spans, [4.25, 3.0, 4.25, 4.25]);
}
