//! Flight commands from the outside: outputs, repeatability, and bad scenario input.
mod common;
use common::airship_in;

const DOUBLET: &str = include_str!("../../../scenarios/elevator_doublet.toml");

#[test]
fn default_simulation_writes_csv_and_plots_and_is_byte_identical_twice() {
    let d = tempfile::tempdir().unwrap();
    let (c1, _, e1) = airship_in(d.path(), &["simulate", "--out", "a", "--duration", "20"]);
    assert_eq!(c1, 0, "{e1}");
    let (c2, _, e2) = airship_in(d.path(), &["simulate", "--out", "b", "--duration", "20"]);
    assert_eq!(c2, 0, "{e2}");
    let a = std::fs::read(d.path().join("a/time_history.csv")).unwrap();
    let b = std::fs::read(d.path().join("b/time_history.csv")).unwrap();
    assert_eq!(a, b, "the same scenario twice must give byte-identical CSV");
    let text = String::from_utf8(a).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    for k in [
        "time_s",
        "u_m_s",
        "q_deg_s",
        "theta_deg",
        "airspeed_m_s",
        "alpha_deg",
        "beta_deg",
        "elevator_deg",
        "thrust_n",
        "fin_normal_fz_n",
        "hull_viscous_my_n_m",
    ] {
        assert!(header.contains(&k), "{k}");
    }
    // 20 s at 0.05 s per row, plus the row at t = 0.
    assert_eq!(text.lines().count(), 1 + 401);
    // What was flown, not only the columns: the built-in doublet (+5 deg elevator from 5 s, -5 deg
    // from 9 s, 0 from 13 s, on the trim value) at 25 kt (12.861 m/s airspeed at t = 0), and the
    // response's sign (delta_E > 0 pitches the nose down: q < 0 by 7 s; the reverse by 11 s).
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    let at = |t: f64, n: &str| rows.iter().find(|r| (r[0] - t).abs() < 1e-9).unwrap()[col(n)];
    let e0 = at(0.0, "elevator_deg");
    for (t, de) in [
        (4.95, 0.0),
        (5.0, 5.0),
        (8.95, 5.0),
        (9.0, -5.0),
        (12.95, -5.0),
        (13.0, 0.0),
    ] {
        assert!(
            (at(t, "elevator_deg") - e0 - de).abs() < 1e-9,
            "elevator at {t}"
        );
    }
    assert!((at(0.0, "airspeed_m_s") - 12.861).abs() < 1e-9);
    assert!(at(0.0, "q_deg_s").abs() < 1e-9);
    assert!(at(7.0, "q_deg_s") < -0.1 && at(11.0, "q_deg_s") > 0.1);
    let png = std::fs::read(d.path().join("a/response.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    let svg = std::fs::read_to_string(d.path().join("a/response.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("pitch rate q"));
    // No temporary files are left behind.
    assert!(std::fs::read_dir(d.path().join("a")).unwrap().all(|e| !e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .starts_with('.')));
}

#[test]
fn trim_and_turn_json() {
    let d = tempfile::tempdir().unwrap();
    let (c, out, e) = airship_in(d.path(), &["trim", "--speed", "12.86", "--json"]);
    assert_eq!(c, 0, "{e}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v["residual_max"].as_f64().unwrap() < 1e-8);
    assert!(v["controls"]["thrust_n"].as_f64().unwrap() > 0.0);
    let (c, out, e) = airship_in(
        d.path(),
        &[
            "turn", "--speed", "25kt", "--rudder", "-10:10:5", "--json", "--out", "t",
        ],
    );
    assert_eq!(c, 0, "{e}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let r: Vec<f64> = v["rudder_deg"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let y: Vec<f64> = v["yaw_rate_deg_s"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(r, vec![-10.0, -5.0, 0.0, 5.0, 10.0]);
    assert!((y[0] + y[4]).abs() < 1e-6 && y[0] > y[1] && y[1] > 0.0);
    assert!(
        d.path().join("t/turn_sweep.png").exists() && d.path().join("t/turn_sweep.csv").exists()
    );
}

#[test]
fn trim_that_cannot_close_names_the_equation() {
    let d = tempfile::tempdir().unwrap();
    let v = include_str!("../../../vehicles/skyship500.toml")
        .replace("total_kg = 6309.0", "total_kg = 7309.0")
        .replace("max_thrust_n = 7000.0", "max_thrust_n = 100.0");
    std::fs::write(d.path().join("heavy.toml"), v).unwrap();
    let (c, _, e) = airship_in(d.path(), &["trim", "heavy.toml", "--speed", "5"]);
    assert_eq!(c, 2, "{e}");
    // Regression: "does not close" and "equation" are in every trim failure; the equation left
    // open must be named. 1,000 kg of heaviness that 5 m/s of lift and 200 N of thrust cannot carry
    // leaves the vertical (normal-force) balance open.
    assert!(
        e.contains("the normal force (wdot) equation does not close"),
        "{e}"
    );
    let (c, out, e) = airship_in(
        d.path(),
        &[
            "trim",
            "heavy.toml",
            "--speed",
            "5",
            "--trim-aid",
            "force_z,moment_y",
            "--json",
        ],
    );
    assert_eq!(c, 0, "{e}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    // The aids close exactly the balance the rest cannot (replaces "< -5000 N" against 9.8 kN).
    // `forces` at the trim's alpha, controls and a level attitude gives the total body force and
    // moment F_lev; the trim flies at pitch theta, where the heaviness (W - B) has body components
    // (-sin th, 0, cos th) and the CG-below-CV weight a moment -m g z_g sin th about y. So
    //   aid_z = -(F_lev,z - (W - B)) - (W - B) cos th,
    //   aid_My = -M_lev,y + m g z_g sin th,
    // and the axial balance F_lev,x - (W - B) sin th = 0 holds with no aid. Tolerance 1e-3 N
    // (and N m): the trim closes to 1e-10 g (m + m_A), ~1e-5 N.
    let num = |x: &serde_json::Value| x.as_f64().unwrap();
    let deg = |k: &str| num(&v[k]);
    let c = &v["controls"];
    let arg = |x: f64| x.to_string();
    let (c2, out2, e2) = airship_in(
        d.path(),
        &[
            "forces",
            "heavy.toml",
            "--speed",
            "5",
            "--alpha",
            &arg(deg("alpha_deg")),
            "--beta",
            &arg(deg("beta_deg")),
            "--elevator",
            &arg(num(&c["elevator_deg"])),
            "--rudder",
            &arg(num(&c["rudder_deg"])),
            "--thrust",
            &arg(num(&c["thrust_n"])),
            "--json",
        ],
    );
    assert_eq!(c2, 0, "{e2}");
    let fo: serde_json::Value = serde_json::from_str(&out2).unwrap();
    let tot = &fo["total"];
    let (mass, g, zg) = (7309.0, 9.80665, 5.18);
    let veh = common::json_in(d.path(), &["vehicle", "heavy.toml", "--json"]);
    let heavy_n = num(&veh["mass"]["static_heaviness_kg"]) * g;
    assert!((heavy_n - 1000.0 * g).abs() < 0.01 * heavy_n, "{heavy_n}");
    let th = deg("theta_deg").to_radians();
    let aid_z = -(num(&tot["force_n"][2]) - heavy_n) - heavy_n * th.cos();
    let aid_my = -num(&tot["moment_n_m"][1]) + mass * g * zg * th.sin();
    let got_z = num(&v["trim_aids"]["force_z_n"]);
    let got_my = num(&v["trim_aids"]["moment_y_n_m"]);
    assert!((got_z - aid_z).abs() < 1e-3, "aid F_z {got_z} vs {aid_z}");
    assert!(
        (got_my - aid_my).abs() < 1e-3,
        "aid M_y {got_my} vs {aid_my}"
    );
    assert!((num(&tot["force_n"][0]) - heavy_n * th.sin()).abs() < 1e-3);
    assert!(
        got_z < -0.5 * heavy_n,
        "the aid carries most of the heaviness: {got_z}"
    );
}

/// Run a scenario in an empty directory; expect exit 2, the words, and no output files at all.
fn bad_scenario(scenario: &str, extra: &[(&str, &str)], expect: &[&str]) {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("s.toml"), scenario).unwrap();
    for (name, text) in extra {
        std::fs::write(d.path().join(name), text).unwrap();
    }
    let (c, out, e) = airship_in(d.path(), &["simulate", "s.toml", "--out", "o"]);
    assert_eq!(c, 2, "{e}\n{out}");
    assert!(!e.contains("panicked"), "{e}");
    for w in expect {
        assert!(e.contains(w), "expected `{w}` in: {e}");
    }
    let written = d.path().join("o");
    assert!(
        !written.exists() || std::fs::read_dir(&written).unwrap().next().is_none(),
        "partial output written"
    );
}

#[test]
fn bad_scenarios_give_clear_errors_and_no_partial_output() {
    let line_of = |s: &str| DOUBLET[..DOUBLET.find(s).unwrap()].matches('\n').count() + 1;
    bad_scenario(
        &DOUBLET.replace("duration_s = 60.0", "duration_s = -1.0"),
        &[],
        &[
            "s.toml",
            &format!("line {}", line_of("duration_s = 60.0")),
            "duration_s",
            "greater than zero",
        ],
    );
    bad_scenario(
        &DOUBLET.replace("half_period_s = 4.0", "half_perod_s = 4.0"),
        &[],
        &[
            "s.toml",
            "half_perod_s",
            &format!("line {}", line_of("[[inputs]]")),
        ],
    );
    bad_scenario(
        &DOUBLET.replace("amplitude = 5.0", "amplitude = nan"),
        &[],
        &["inputs[0].amplitude", "finite"],
    );
    bad_scenario(
        &DOUBLET.replace("command = \"elevator_deg\"", "command = \"flaps\""),
        &[],
        &["s.toml", "line"],
    );
    bad_scenario(
        &DOUBLET.replace("vehicle = \"skyship500\"", "vehicle = \"nosuch.toml\""),
        &[],
        &["nosuch.toml", "cannot read"],
    );
    let sched = format!("{DOUBLET}\n[schedule]\nfile = \"in.csv\"\n");
    bad_scenario(
        &sched,
        &[("in.csv", "time_s,elevator_deg\n0,0\n1,2\n1,3\n")],
        &["in.csv", "line 4", "column 1", "increase"],
    );
    bad_scenario(
        &sched,
        &[("in.csv", "t,elevator_deg\n0,0\n")],
        &["in.csv", "time_s"],
    );
    bad_scenario(
        &sched,
        &[("in.csv", "time_s,elevator_deg\n0,0\n1,nan\n")],
        &["in.csv", "line 3", "column 2", "finite"],
    );
    bad_scenario(
        &sched,
        &[("in.csv", "time_s,elevator_deg\n0,0\n1\n")],
        &["in.csv", "line 3"],
    );
    bad_scenario(
        &sched,
        &[("in.csv", "time_s,flap_deg\n0,0\n")],
        &["in.csv", "flap_deg"],
    );
}

#[test]
fn schedule_csv_drives_the_inputs() {
    let d = tempfile::tempdir().unwrap();
    let s = DOUBLET.replace("duration_s = 60.0", "duration_s = 4.0")
        + "\n[schedule]\nfile = \"in.csv\"\n";
    // Replace the doublet by a schedule: elevator ramps 0 -> 4 deg over 2 s on top of the trim.
    let s = s.replace("[[inputs]]\nkind = \"doublet\"\ncommand = \"elevator_deg\"\nstart_s = 5.0\nhalf_period_s = 4.0\namplitude = 5.0\n", "");
    std::fs::write(d.path().join("s.toml"), s).unwrap();
    std::fs::write(d.path().join("in.csv"), "time_s,elevator_deg\n0,0\n2,4\n").unwrap();
    let (c, _, e) = airship_in(d.path(), &["simulate", "s.toml", "--out", "o"]);
    assert_eq!(c, 0, "{e}");
    let csv = std::fs::read_to_string(d.path().join("o/time_history.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let k = header.iter().position(|h| *h == "elevator_deg").unwrap();
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    let at = |t: f64| rows.iter().find(|r| (r[0] - t).abs() < 1e-9).unwrap()[k];
    assert!((at(1.0) - at(0.0) - 2.0).abs() < 1e-9 && (at(3.0) - at(0.0) - 4.0).abs() < 1e-9);
}
