//! Trim for any vehicle and scenarios that start from `[initial]`, from the outside.
mod common;
use common::{airship_in, json_in};

#[test]
fn trim_beyond_the_top_speed_names_the_axial_equation_and_the_force_x_aid() {
    // Regression: the hint always suggested `force_z,moment_y`, whatever equation failed.
    let d = tempfile::tempdir().unwrap();
    let (code, out, err) = airship_in(d.path(), &["trim", "--speed", "60", "--json"]);
    assert_eq!(code, 2, "{err}");
    assert!(out.is_empty());
    assert!(
        err.contains("axial force (udot)") && err.contains("--trim-aid force_x"),
        "{err}"
    );
    assert!(!err.contains("force_z,moment_y"), "{err}");
    // With the aid it closes, and the aid is reported.
    let v = json_in(
        d.path(),
        &["trim", "--speed", "60", "--trim-aid", "force_x", "--json"],
    );
    assert!(v["trim_aids"]["force_x_n"].as_f64().unwrap() > 0.0, "{v}");
    assert!(v["controls"]["thrust_n"].as_f64().unwrap() <= 14000.0 + 1e-6);
}

#[test]
fn thrusterless_vehicles_are_analysable_with_a_reported_axial_aid() {
    // Regression: Lotte at 10 m/s "trimmed" at alpha = theta = 85 deg with 718 N and 3.6 kN m of
    // aids, silently. Now level (|alpha| < 1 deg) with the axial aid in text and JSON.
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    for veh in ["lotte", "ellipsoid"] {
        let t = json_in(p, &["trim", veh, "--speed", "10", "--json"]);
        assert!(
            t["trim_aids"]["force_x_n"].as_f64().unwrap() > 0.0,
            "{veh}: {t}"
        );
        assert!(t["alpha_deg"].as_f64().unwrap().abs() < 1.0, "{veh}");
        let v = json_in(p, &["linearize", veh, "--speed", "10", "--json"]);
        assert!(
            v["trim"]["alpha_deg"].as_f64().unwrap().abs() < 1.0,
            "{veh}: {}",
            v["trim"]
        );
        assert!(v["trim_aids"]["force_x_n"].as_f64().unwrap() > 0.0, "{veh}");
        let (code, out, err) = airship_in(p, &["linearize", veh, "--speed", "10"]);
        assert_eq!(code, 0, "{err}");
        assert!(out.contains("trim aids: force_x"), "{out}");
        let m = json_in(
            p,
            &["modes", veh, "--speeds", "2:10:4", "--json", "--out", "m"],
        );
        for s in m["speeds"].as_array().unwrap() {
            assert!(
                s["trim_aids"]["force_x_n"].as_f64().unwrap() > 0.0,
                "{veh}: {s}"
            );
        }
        assert_eq!(m["untrimmed"].as_array().unwrap().len(), 0);
        // Neither vehicle has a flap or a thruster: every input of the linear model is without
        // effect, and bode says so instead of plotting -inf dB.
        let (code, _, err) = airship_in(
            p,
            &[
                "bode", veh, "--speed", "5", "--input", "elevator", "--output", "q", "--json",
            ],
        );
        assert_eq!(code, 2, "{err}");
        assert!(err.contains("no effect"), "{err}");
    }
}

fn write_scenario(dir: &std::path::Path, body: &str) -> String {
    let p = dir.join("s.toml");
    std::fs::write(&p, body).unwrap();
    p.to_string_lossy().into()
}

const HEAD: &str = "name = \"t\"\nvehicle = \"skyship500\"\nduration_s = 2.0\nstep_s = 0.01\n";

#[test]
fn an_initial_block_starts_the_flight_from_the_given_state() {
    let d = tempfile::tempdir().unwrap();
    let s = write_scenario(
        d.path(),
        &format!(
            "{HEAD}[initial]\nvelocity_m_s = [8.0, 0.0, 0.5]\nrates_deg_s = [0.0, 1.0, 0.0]\nattitude_deg = [2.0, 3.0, 10.0]\nposition_ned_m = [0.0, 0.0, -100.0]\nthrust_n = 500.0\nelevator_deg = 1.0\n"
        ),
    );
    let (code, _, err) = airship_in(d.path(), &["simulate", &s, "--out", "o"]);
    assert_eq!(code, 0, "{err}");
    let csv = std::fs::read_to_string(d.path().join("o/time_history.csv")).unwrap();
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let row: Vec<f64> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|c| c.parse().unwrap())
        .collect();
    let col = |n: &str| {
        row[head
            .iter()
            .position(|h| *h == n)
            .unwrap_or_else(|| panic!("{n}"))]
    };
    assert_eq!(col("time_s"), 0.0);
    for (n, want) in [
        ("u_m_s", 8.0),
        ("w_m_s", 0.5),
        ("q_deg_s", 1.0),
        ("phi_deg", 2.0),
        ("theta_deg", 3.0),
        ("psi_deg", 10.0),
        ("down_m", -100.0),
        ("thrust_n", 500.0),
        ("elevator_deg", 1.0),
    ] {
        assert!((col(n) - want).abs() < 1e-9, "{n}: {} vs {want}", col(n));
    }
}

#[test]
fn initial_blocks_are_validated() {
    let d = tempfile::tempdir().unwrap();
    for (body, words) in [
        (
            format!("{HEAD}[trim]\nspeed_m_s = 10.0\n[initial]\nvelocity_m_s = [1.0, 0.0, 0.0]\n"),
            vec!["initial", "not both"],
        ),
        (HEAD.to_string(), vec!["[trim] or an [initial]"]),
        (
            format!("{HEAD}[initial]\nvelocity_m_s = [nan, 0.0, 0.0]\n"),
            vec!["initial.velocity_m_s[0]", "finite"],
        ),
        (
            format!("{HEAD}[initial]\nvelocity_m_s = [1.0, 0.0, 0.0]\nattitude_deg = [0.0, 95.0, 0.0]\n"),
            vec!["initial.attitude_deg[1]", "pitch"],
        ),
        (
            format!("{HEAD}[initial]\nvelocity_m_s = [1.0, 0.0, 0.0]\nthrust_n = -5.0\n"),
            vec!["initial.thrust_n"],
        ),
        (
            format!("{HEAD}[initial]\nvelocity_m_s = [1.0, 0.0, 0.0]\nspeed = 3\n"),
            vec!["speed"],
        ),
    ] {
        let s = write_scenario(d.path(), &body);
        let (code, out, err) = airship_in(d.path(), &["simulate", &s, "--out", "bad"]);
        assert_eq!(code, 2, "{body}: {err}");
        assert!(out.is_empty() && !d.path().join("bad").exists(), "{body}");
        for w in words {
            assert!(err.contains(w), "{body}: expected `{w}` in {err}");
        }
    }
}

#[test]
fn the_built_in_lotte_release_decelerates_without_thrust() {
    let d = tempfile::tempdir().unwrap();
    let v = json_in(
        d.path(),
        &["simulate", "lotte_release", "--no-output", "--json"],
    );
    let u = v["final_state"]["u_m_s"].as_f64().unwrap();
    assert!(u > 0.0 && u < 5.0, "released at 10 m/s, after 120 s: {u}");
}
