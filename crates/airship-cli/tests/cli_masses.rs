//! `[[masses]]`, `datum` and derived mixing from the outside: the `vehicle` report and errors that
//! name file, field and line (issue 15).
mod common;
use std::path::Path;

const SKYSHIP: &str = include_str!("../../../vehicles/skyship500.toml");

/// The Skyship-500 with its [mass] table replaced by `masses` (TOML text).
fn with_masses(masses: &str) -> String {
    let a = SKYSHIP.find("[mass]").unwrap();
    let b = SKYSHIP.find("# Fins.").unwrap();
    format!("{}{}\n{}", &SKYSHIP[..a], masses, &SKYSHIP[b..])
}

// Helium at the CV (0.1786 kg/m^3 x 5,150 m^3 = 920 kg), an envelope body with inertia, a gondola
// 5 m forward and 6 m below (a point mass); 6,309 kg in all, as the shipped file.
const PARTS: &str = r#"
[[masses]]
name = "helium"
mass_kg = 920.0
position_m = [0.0, 0.0, 0.0]

[[masses]]
name = "envelope"
mass_kg = 4889.0
position_m = [0.0, 0.0, 0.0]
[masses.inertia_kg_m2]
ixx = 275201.0
iyy = 850900.0
izz = 649699.0

[[masses]]
name = "gondola"
mass_kg = 500.0
position_m = [5.0, 0.0, 6.0]
"#;

fn run(text: &str, args: &[&str]) -> (i32, String, String, tempfile::TempDir) {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("v.toml");
    std::fs::write(&p, text).unwrap();
    let mut a = vec!["vehicle", p.to_str().unwrap()];
    a.extend_from_slice(args);
    let (c, o, e) = common::airship_in(Path::new("."), &a);
    (c, o, e, dir)
}

#[test]
fn vehicle_reports_components_both_frames_and_gains() {
    let (code, out, err, _d) = run(&with_masses(PARTS), &["--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["mass"]["total_kg"], 6309.0);
    let c = v["mass"]["components"].as_array().unwrap();
    assert_eq!(c.len(), 3);
    assert_eq!(c[2]["name"], "gondola");
    // CG: 500 x (5, 0, 6) / 6309 (closed form); the gondola's I_xz about the CV: +500 x 5 x 6, the
    // tensor's (x, z) entry -15,000.
    let cg = v["mass"]["cg_m"].as_array().unwrap();
    assert!((cg[0].as_f64().unwrap() - 2500.0 / 6309.0).abs() < 1e-12);
    assert!((v["mass"]["inertia_about_cv_kg_m2"][0][2].as_f64().unwrap() + 15000.0).abs() < 1e-9);
    // From the nose: (CV station - x, y, -z).
    let st = v["hull"]["cv_from_nose_m"].as_f64().unwrap();
    let g = &c[2]["position_from_nose_m"];
    assert!((g[0].as_f64().unwrap() - (st - 5.0)).abs() < 1e-12);
    assert_eq!(g[2].as_f64().unwrap(), -6.0);
    let t = &v["thrusters"][0]["position_from_nose_m"];
    assert!((t[0].as_f64().unwrap() - (st + 2.0)).abs() < 1e-12 && t[2].as_f64().unwrap() == -6.4);
    assert_eq!(v["frames"]["datum"], "cv");
    // The shipped X tail's hand gains, reported as written.
    let fl = &v["fins"][0]["flap"];
    assert_eq!(fl["gains"]["elevator"], 0.5);
    assert_eq!(fl["gains_derived"], false);
    // Text: components and both frames.
    let (code, out, err, _d) = run(&with_masses(PARTS), &[]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("gondola") && out.contains("from the nose"),
        "{out}"
    );
}

#[test]
fn nose_datum_and_derived_gains_in_the_report() {
    // The same parts written from the nose: the report's body-frame numbers are the same; the
    // flaps without gains get derived ones (2 x the file's for this X tail).
    let (_, out, _, _d) = run(&with_masses(PARTS), &["--json"]);
    let a: serde_json::Value = serde_json::from_str(&out).unwrap();
    let st = a["hull"]["cv_from_nose_m"].as_f64().unwrap();
    let nose = with_masses(
        &PARTS
            .replace(
                "position_m = [5.0, 0.0, 6.0]",
                &format!("position_m = [{}, 0.0, -6.0]", st - 5.0),
            )
            .replace(
                "position_m = [0.0, 0.0, 0.0]",
                &format!("position_m = [{st}, 0.0, 0.0]"),
            ),
    )
    .replace("description =", "datum = \"nose\"\ndescription =")
    .replace(
        "position_m = [-2.0, 2.4, 6.4]",
        &format!("position_m = [{}, 2.4, -6.4]", st + 2.0),
    )
    .replace(
        "position_m = [-2.0, -2.4, 6.4]",
        &format!("position_m = [{}, -2.4, -6.4]", st + 2.0),
    )
    .replace(", elevator_gain = 0.5, rudder_gain = -0.5", "")
    .replace(", elevator_gain = 0.5, rudder_gain = 0.5", "")
    .replace(", elevator_gain = -0.5, rudder_gain = 0.5", "")
    .replace(", elevator_gain = -0.5, rudder_gain = -0.5", "");
    let (code, out, err, _d) = run(&nose, &["--json"]);
    assert_eq!(code, 0, "{err}");
    let b: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(b["frames"]["datum"], "nose");
    for k in 0..3 {
        let (x, y) = (
            a["mass"]["cg_m"][k].as_f64().unwrap(),
            b["mass"]["cg_m"][k].as_f64().unwrap(),
        );
        assert!((x - y).abs() < 1e-12 * st, "cg {k}: {x} {y}");
        let (x, y) = (
            a["thrusters"][0]["position_m"][k].as_f64().unwrap(),
            b["thrusters"][0]["position_m"][k].as_f64().unwrap(),
        );
        assert!((x - y).abs() < 1e-12 * st, "thruster {k}");
    }
    for (i, want) in [
        (0, [1.0, -1.0]),
        (1, [1.0, 1.0]),
        (2, [-1.0, 1.0]),
        (3, [-1.0, -1.0]),
    ] {
        let fl = &b["fins"][i]["flap"];
        assert_eq!(fl["gains_derived"], true);
        assert!((fl["gains"]["elevator"].as_f64().unwrap() - want[0]).abs() < 1e-12);
        assert!((fl["gains"]["rudder"].as_f64().unwrap() - want[1]).abs() < 1e-12);
        assert!((fl["gains"]["aileron"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    }
    let (_, out, _, _d) = run(&nose, &[]);
    assert!(out.contains("(derived)"), "{out}");
}

#[test]
fn bad_masses_name_file_field_and_line() {
    let text = with_masses(&PARTS.replace("mass_kg = 500.0", "mass_kg = -500.0"));
    let line = text[..text.find("mass_kg = -500.0").unwrap()]
        .matches('\n')
        .count()
        + 1;
    let (code, out, err, _d) = run(&text, &["--json"]);
    assert_eq!(code, 2, "{err}");
    assert!(out.is_empty());
    assert!(
        err.contains("v.toml") && err.contains(&format!("line {line}:")),
        "{err}"
    );
    assert!(
        err.contains("masses[2].mass_kg") && err.contains("negative"),
        "{err}"
    );
    // An inertia field of the second component, located in its sub-table.
    let text = with_masses(&PARTS.replace("izz = 649699.0", "izz = 2649699.0"));
    let line = text[..text.find("[masses.inertia_kg_m2]").unwrap()]
        .matches('\n')
        .count()
        + 1;
    let (code, _, err, _d) = run(&text, &[]);
    assert_eq!(code, 2);
    assert!(
        err.contains("masses[1].inertia_kg_m2")
            && err.contains(&format!("line {line}:"))
            && err.contains("triangle"),
        "{err}"
    );
    // Both [mass] and [[masses]]: refused, naming both.
    let both = format!("{SKYSHIP}\n{PARTS}");
    let (code, _, err, _d) = run(&both, &[]);
    assert_eq!(code, 2);
    assert!(err.contains("`masses`") && err.contains("[mass]"), "{err}");
    // Neither.
    let (code, _, err, _d) = run(&with_masses(""), &[]);
    assert_eq!(code, 2);
    assert!(
        err.contains("`mass`") && err.contains("[[masses]]"),
        "{err}"
    );
    // A component outside the hull's length, and a huge mass: named, no panic.
    let far = with_masses(&PARTS.replace(
        "position_m = [5.0, 0.0, 6.0]",
        "position_m = [40.0, 0.0, 6.0]",
    ));
    let (code, _, err, _d) = run(&far, &[]);
    assert_eq!(code, 2);
    assert!(
        err.contains("masses[2].position_m[0]") && !err.contains("panicked"),
        "{err}"
    );
    let huge = with_masses(
        &PARTS
            .replace("mass_kg = 920.0", "mass_kg = 1.7e308")
            .replace("mass_kg = 500.0", "mass_kg = 1.7e308"),
    );
    let (code, _, err, _d) = run(&huge, &[]);
    assert_eq!(code, 2);
    assert!(
        err.contains("masses[") && err.contains("far too large") && !err.contains("panicked"),
        "{err}"
    );
}

#[test]
fn vehicle_text_rounds_the_cg_and_prints_no_negative_zero() {
    // A [[masses]] vehicle's CG is a derived number (2500 / 6309 = 0.39626... m): the text report
    // gives it to the millimetre like every other position. A ship whose mass is its displaced
    // air less 0.01 kg has a heaviness of -0.01 kg, "+0.0" to one decimal, not "-0.0".
    let (code, out, err, _d) = run(&with_masses(PARTS), &[]);
    assert_eq!(code, 0, "{err}");
    let line = out.lines().find(|l| l.starts_with("mass ")).unwrap();
    assert!(line.contains("CG [0.396, 0.000, 0.476] m"), "{line}");
    let (_, j, _, _d) = run(&with_masses(PARTS), &["--json"]);
    let v: serde_json::Value = serde_json::from_str(&j).unwrap();
    let air = v["mass"]["displaced_air_kg"].as_f64().unwrap();
    let light = with_masses(&PARTS.replace(
        "mass_kg = 4889.0",
        &format!("mass_kg = {}", 4889.0 + (air - 6309.0) - 0.01),
    ));
    let (code, out, err, _d) = run(&light, &[]);
    assert_eq!(code, 0, "{err}");
    let line = out.lines().find(|l| l.starts_with("mass ")).unwrap();
    assert!(line.contains("heaviness +0.0 kg"), "{line}");
    // Nor in the positions (the thrusters' y = -2.4 m is not a negative zero).
    for l in out
        .lines()
        .filter(|l| l.starts_with("thruster") || l.contains(" m from the nose"))
    {
        assert!(!l.contains("-0.000"), "{l}");
    }
}
