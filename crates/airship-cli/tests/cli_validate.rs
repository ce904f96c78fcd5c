//! `airship validate` from the outside: table, JSON keys, exit code semantics, the HTML report.
mod common;

use common::airship_in;
use std::process::Command;

const KEYS: [&str; 7] = [
    "id",
    "claim",
    "source",
    "expected",
    "ours",
    "tolerance",
    "verdict",
];

fn validate_json(dir: &std::path::Path, envs: &[(&str, &str)]) -> (i32, serde_json::Value) {
    let out = Command::new(env!("CARGO_BIN_EXE_airship"))
        .current_dir(dir)
        .args(["validate", "--json"])
        .envs(envs.iter().copied())
        .output()
        .expect("runs");
    let code = out.status.code().unwrap_or(-1);
    let v: serde_json::Value =
        serde_json::from_slice(&out.stdout).expect("one JSON object on stdout");
    (code, v)
}

#[test]
fn json_has_every_key_and_the_exit_code_follows_the_failures() {
    let dir = tempfile::tempdir().unwrap();
    let (code, v) = validate_json(dir.path(), &[]);
    let checks = v["checks"].as_array().expect("checks");
    assert!(checks.len() >= 40, "{} checks", checks.len());
    for c in checks {
        for k in KEYS {
            assert!(c[k].is_string(), "{k} missing in {c}");
        }
        assert!(["pass", "fail", "known-miss"].contains(&c["verdict"].as_str().unwrap()));
        assert!(["closed form", "reproduced", "calibrated"].contains(&c["basis"].as_str().unwrap()));
        assert!(!c["source"].as_str().unwrap().is_empty());
        assert!(!c["tolerance"].as_str().unwrap().is_empty());
        assert_eq!(c["tampered"], false);
    }
    let n = |verdict: &str| checks.iter().filter(|c| c["verdict"] == verdict).count();
    assert_eq!(v["passed"].as_u64().unwrap() as usize, n("pass"));
    assert_eq!(v["failed"].as_u64().unwrap() as usize, n("fail"));
    // Whatever the physics gives today: exit 1 exactly when some check fails.
    assert_eq!(code, if n("fail") > 0 { 1 } else { 0 });
    // The checks the issue asks for are there.
    let ids: Vec<&str> = checks.iter().map(|c| c["id"].as_str().unwrap()).collect();
    for id in [
        "lamb-sphere",
        "lamb-ld4",
        "lamb-ld10",
        "ellipsoid-volume-cv",
        "fin-thin-plate-ar0.5",
        "fin-thin-plate-ar1",
        "fin-thin-plate-ar4",
        "fin-thin-plate-ar8",
        "flap-tau",
        "flap-cm-ratio",
        "pendulum-roll",
        "vacuum-torque-free",
        "galilean-wind",
        "modes-neutral-at-zero-speed",
        "table1-bare-m22-vs-prediction",
        "table1-fins-m55-vs-cfd",
        "eq31-lateral-rows-zero",
        "modes-same-set-every-speed",
        "pitch-incidence-damping-falls-14-30",
        "yaw-roll-subsidence-less-stable-25-30",
        "roll-oscillation-damping-rises",
        "turn-nonlinear",
        "rudder-step-yaw-rate-settles",
    ] {
        assert!(ids.contains(&id), "{id} missing");
    }
    // These closed forms do not depend on the physics under revision: they must pass.
    for id in [
        "lamb-sphere",
        "lamb-ld4",
        "lamb-ld10",
        "ellipsoid-volume-cv",
        "flap-tau",
        "flap-cm-ratio",
        "vacuum-torque-free",
    ] {
        let c = checks.iter().find(|c| c["id"] == id).unwrap();
        assert_eq!(c["verdict"], "pass", "{c}");
    }
}

#[test]
fn a_check_that_fails_makes_the_command_exit_one() {
    // The test hook forces one check that passes to fail: the exit code must follow it.
    let dir = tempfile::tempdir().unwrap();
    let (code, v) = validate_json(dir.path(), &[("AIRSHIP_VALIDATE_TAMPER", "lamb-ld4")]);
    assert_eq!(code, 1);
    let c = v["checks"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["id"] == "lamb-ld4")
        .unwrap();
    assert_eq!(c["verdict"], "fail");
    assert_eq!(c["tampered"], true);
}

#[test]
fn table_and_html_report_are_written_atomically_and_self_contained() {
    let dir = tempfile::tempdir().unwrap();
    let (code, out, err) = airship_in(dir.path(), &["validate", "--out", "rep"]);
    assert!(code == 0 || code == 1, "{err}");
    for head in [
        "id",
        "claim",
        "source",
        "expected",
        "ours",
        "tolerance",
        "verdict",
    ] {
        assert!(out.lines().next().unwrap().contains(head), "{out}");
    }
    assert!(out.contains("passed,") && out.contains("failed"), "{out}");
    let rep = dir.path().join("rep");
    let names: Vec<String> = std::fs::read_dir(&rep)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    // Only the finished file: no temporary left behind.
    assert_eq!(names, vec!["validation.html".to_string()]);
    let html = std::fs::read_to_string(rep.join("validation.html")).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>") && html.trim_end().ends_with("</html>"));
    assert!(
        html.matches("<svg").count() >= 4,
        "the plots are inline SVG"
    );
    // No network: no external references except the SVG namespace identifier.
    let stripped = html.replace("xmlns=\"http://www.w3.org/2000/svg\"", "");
    assert!(
        !stripped.contains("http://") && !stripped.contains("https://"),
        "external reference"
    );
    for tag in ["<script", "<link", "<img", "@import", "url("] {
        assert!(!html.contains(tag), "{tag}");
    }
    assert!(html.contains("lamb-ld4") && html.contains("Table 1"));
}

#[test]
fn a_bad_output_directory_is_a_user_error() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("file"), "x").unwrap();
    let (code, _, err) = airship_in(dir.path(), &["validate", "--out", "file/sub"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.starts_with("error:"), "{err}");
}

#[test]
fn readme_lists_every_check() {
    // The README's Validation table is checked against the command: the same ids, in order, with
    // the same basis and verdict (regenerate it with tests/readme_validation_table.py).
    let dir = tempfile::tempdir().unwrap();
    let (_, v) = validate_json(dir.path(), &[]);
    let want: Vec<(String, String, String)> = v["checks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            let s = |k: &str| c[k].as_str().unwrap().to_string();
            (s("id"), s("basis"), s("verdict"))
        })
        .collect();
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../README.md")).unwrap();
    let section = readme
        .split("\n## Validation\n")
        .nth(1)
        .expect("README has a Validation section");
    let section = section.split("\n## ").next().unwrap();
    let listed: Vec<(String, String, String)> = section
        .lines()
        .filter_map(|l| l.strip_prefix("| `"))
        .map(|l| {
            let id = l.split('`').next().unwrap().to_string();
            let mut cells = l.trim_end().trim_end_matches('|').rsplitn(3, '|');
            let verdict = cells.next().unwrap().trim().to_string();
            let basis = cells.next().unwrap().trim().to_string();
            (id, basis, verdict)
        })
        .collect();
    assert_eq!(
        listed, want,
        "README Validation table vs `airship validate`"
    );
}

#[test]
fn baseline_names_existing_checks() {
    let dir = tempfile::tempdir().unwrap();
    let (_, v) = validate_json(dir.path(), &[]);
    let ids: Vec<&str> = v["checks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["id"].as_str().unwrap())
        .collect();
    let base: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../tests/validation_baseline.json"
        ))
        .unwrap(),
    )
    .unwrap();
    for id in base["passed"].as_array().unwrap() {
        assert!(ids.contains(&id.as_str().unwrap()), "{id} is not a check");
    }
}
