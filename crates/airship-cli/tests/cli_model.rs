//! The model commands from the outside: JSON keys the issue promises, and bad input.
mod common;
use std::path::Path;

fn airship(args: &[&str]) -> (i32, String, String) {
    common::airship_in(Path::new("."), args)
}

fn json(args: &[&str]) -> serde_json::Value {
    common::json_in(Path::new("."), args)
}

const SKYSHIP: &str = include_str!("../../../vehicles/skyship500.toml");

#[test]
fn vehicle_json_has_the_promised_keys() {
    let v = json(&["vehicle", "--json"]);
    assert_eq!(v["hull"]["length_m"], 52.0);
    assert_eq!(v["hull"]["max_diameter_m"], 14.0);
    // Published volume 5,150 m^3 (airshipsonline.com Skyship 500 page); the estimated profile was fitted to it.
    assert!((v["hull"]["volume_m3"].as_f64().unwrap() - 5150.0).abs() < 5.0);
    assert!(v["hull"]["cv_from_nose_m"].as_f64().unwrap() > 20.0);
    assert_eq!(v["mass"]["total_kg"], 6309.0);
    assert_eq!(v["environment"]["air_density_kg_m3"], 1.225);
    let fins = v["fins"].as_array().unwrap();
    assert_eq!(fins.len(), 4);
    // Trapezoid (8.0 + 5.0)/2 x 4.25 = 27.625 m^2 (the estimate in vehicles/skyship500.toml).
    assert!((fins[0]["area_m2"].as_f64().unwrap() - 27.625).abs() < 1e-9);
}

#[test]
fn added_mass_json_is_three_6x6_matrices() {
    let v = json(&["added-mass", "lotte", "--json"]);
    for k in ["hull", "fins", "total"] {
        let m = v[k].as_array().unwrap();
        assert_eq!(m.len(), 6);
        assert!(m.iter().all(|r| r.as_array().unwrap().len() == 6));
    }
    let m11 = v["hull"][0][0].as_f64().unwrap();
    assert!((m11 - 11.0).abs() < 0.55, "Table 1: 11 kg, got {m11}");
}

#[test]
fn forces_names_every_term_and_aero_gives_both_curves() {
    let v = json(&[
        "forces", "--speed", "25kt", "--alpha", "4", "--beta", "-2", "--json",
    ]);
    for k in [
        "gravity",
        "buoyancy",
        "added_mass_coupling",
        "hull_viscous",
        "fin_normal",
        "fin_downwash_on_hull",
        "axial_drag_hull",
        "axial_drag_fins",
        "control_surfaces",
        "thrust",
    ] {
        assert!(v["terms"][k]["force_n"].is_array(), "{k}");
    }
    let a = json(&["aero", "--speed", "20", "--alpha-sweep", "-4:8:2", "--json"]);
    assert_eq!(a["alpha_deg"].as_array().unwrap().len(), 7);
    // Fins add normal force and reduce the (unstable) Munk pitching moment at positive alpha.
    let (cn_h, cn_f) = (
        a["hull"]["cn"][6].as_f64().unwrap(),
        a["hull_fins"]["cn"][6].as_f64().unwrap(),
    );
    let (cm_h, cm_f) = (
        a["hull"]["cm"][6].as_f64().unwrap(),
        a["hull_fins"]["cm"][6].as_f64().unwrap(),
    );
    assert!(cn_f > cn_h && cn_h > 0.0 && cm_f < cm_h);
}

/// Write a vehicle file with one substitution, run `vehicle` on it, expect exit 2 and the words.
fn bad_vehicle(from: &str, to: &str, expect: &[&str]) {
    assert!(SKYSHIP.contains(from), "fixture: {from}");
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("bad.toml");
    std::fs::write(&p, SKYSHIP.replacen(from, to, 1)).unwrap();
    let (code, out, err) = airship(&["vehicle", p.to_str().unwrap(), "--json"]);
    assert_eq!(code, 2, "{err}");
    assert!(out.is_empty(), "no output on error");
    assert!(!err.contains("panicked"), "{err}");
    assert!(err.contains("bad.toml"), "names the file: {err}");
    // "LINE" stands for the line the substituted text is on in the fixture.
    let line = SKYSHIP[..SKYSHIP.find(from).unwrap()].matches('\n').count() + 1;
    for e in expect {
        let e = e.replace("LINE", &format!("line {line}:"));
        assert!(err.contains(&e), "expected `{e}` in: {err}");
    }
}

#[test]
fn bad_vehicle_files_name_file_field_line_and_problem() {
    bad_vehicle(
        "length_m = 52.0",
        "length_m = -52.0",
        &["hull.length_m", "LINE", "greater than zero"],
    );
    bad_vehicle("length_m = 52.0", "lenght_m = 52.0", &["lenght_m", "LINE"]);
    bad_vehicle("length_m = 52.0", "", &["length_m", "missing"]);
    bad_vehicle(
        "total_kg = 6309.0",
        "total_kg = \"heavy\"",
        &["LINE", "invalid type"],
    );
    bad_vehicle(
        "total_kg = 6309.0",
        "total_kg = 0.0",
        &["mass.total_kg", "greater than zero"],
    );
    bad_vehicle(
        "total_kg = 6309.0",
        "total_kg = nan",
        &["mass.total_kg", "finite"],
    );
    bad_vehicle(
        "iyy = 850900.0",
        "iyy = inf",
        &["mass.inertia_kg_m2.iyy", "finite", "LINE"],
    );
    bad_vehicle(
        "root_le_station_m = 34.64",
        "root_le_station_m = 48.0",
        &["fins[0].root_le_station_m", "outside the hull", "LINE"],
    );
    bad_vehicle(
        "chord_ratio = 0.4, max_deflection_deg = 30.0, elevator_gain = 0.5",
        "chord_ratio = 1.4, max_deflection_deg = 30.0, elevator_gain = 0.5",
        &["fins[0].control.chord_ratio", "LINE"],
    );
    bad_vehicle(
        "max_diameter_m = 14.0",
        "max_diameter_m = 0.0",
        &["hull.max_diameter_m"],
    );
    bad_vehicle("[hull]", "[hull", &["line"]);
    // Finite but absurd sizes would overflow the derived quantities into inf/NaN: refused.
    bad_vehicle(
        "length_m = 52.0",
        "length_m = 1e200",
        &["hull", "non-finite"],
    );
}

#[test]
fn unreadable_file_and_bad_arguments_exit_2() {
    let (code, _, err) = airship(&["vehicle", "/nonexistent/v.toml"]);
    assert_eq!(code, 2);
    assert!(err.contains("/nonexistent/v.toml") && err.contains("cannot read"));
    let (code, _, err) = airship(&["forces", "--speed", "fast"]);
    assert_eq!(code, 2, "{err}");
    let (code, _, err) = airship(&["aero", "--speed", "10", "--alpha-sweep", "5:0:1"]);
    assert_eq!(code, 2, "{err}");
    let (code, _, err) = airship(&["forces", "--speed", "10", "--alpha", "nan"]);
    assert_eq!(code, 2, "{err}");
    // A speed above the model's range (150 m/s) is refused by the speed parser. (The guard on
    // non-finite forces behind it is tested on its own, within the speed limit:
    // cli_options.rs, `forces_refuses_non_finite_forces_within_the_speed_limit`.)
    let (code, out, err) = airship(&["forces", "--speed", "1e200", "--json"]);
    assert_eq!(code, 2, "{err}");
    assert!(out.is_empty() && err.contains("above 150 m/s, outside the model"));
}

#[test]
fn thrust_shares_that_do_not_sum_to_one_are_refused_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("shares.toml");
    std::fs::write(&p, SKYSHIP.replacen("share = 0.5", "share = 0.4", 1)).unwrap();
    let (code, out, err) = airship(&["vehicle", p.to_str().unwrap(), "--json"]);
    assert_eq!(code, 2, "{err}");
    assert!(out.is_empty());
    // The shares 0.4 + 0.5 = 0.9.
    for e in ["thrusters[1].share", "sum to 0.9", "must sum to 1"] {
        assert!(err.contains(e), "expected `{e}` in: {err}");
    }
}

#[test]
fn a_drag_body_is_a_new_term_of_forces_and_listed_by_vehicle() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("gondola.toml");
    let text = format!(
        "{SKYSHIP}\n[[drag_bodies]]\nname = \"gondola\"\nposition_m = [0.0, 0.0, 7.0]\ncd_area_m2 = 2.0\n"
    );
    std::fs::write(&p, text).unwrap();
    let path = p.to_str().unwrap();
    let v = json(&["forces", path, "--speed", "10", "--json"]);
    // Closed form at 10 m/s head-on, rho 1.225: 1/2 rho V^2 C_D S = 0.5 * 1.225 * 100 * 2 =
    // 122.5 N against +x, at r = (0, 0, 7): M = r x F = (0, 7 * -122.5, 0).
    let f = v["terms"]["body_drag"]["force_n"][0].as_f64().unwrap();
    let my = v["terms"]["body_drag"]["moment_n_m"][1].as_f64().unwrap();
    assert!((f + 122.5).abs() < 1e-9, "{f}");
    assert!((my + 857.5).abs() < 1e-9, "{my}");
    let w = json(&["vehicle", path, "--json"]);
    assert_eq!(w["drag_bodies"][0]["name"], "gondola");
    assert_eq!(w["drag_bodies"][0]["cd_area_m2"], 2.0);
    // Without drag bodies the term is there and zero.
    let plain = json(&["forces", "--speed", "10", "--json"]);
    assert_eq!(plain["terms"]["body_drag"]["force_n"][0], 0.0);
}
