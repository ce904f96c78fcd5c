//! Malformed inputs from a user's trial (issue 11, items 9-11): each is refused with the file, the
//! field (dotted path), its line where it is written, and what is wrong, or (BOM/CRLF CSV files)
//! read as meant.
mod common;
use common::airship_in;
use std::path::Path;

const SKYSHIP: &str = include_str!("../../../vehicles/skyship500.toml");
const DOUBLET: &str = include_str!("../../../scenarios/elevator_doublet.toml");
const RUDDER_STEP: &str = include_str!("../../../scenarios/rudder_step.toml");

/// The 1-based line of the first occurrence of `from` in `text`.
fn line_of(text: &str, from: &str) -> usize {
    text[..text.find(from).unwrap_or_else(|| panic!("fixture: {from}"))]
        .matches('\n')
        .count()
        + 1
}

/// Run `vehicle` on the Skyship-500 with substitutions; expect exit 2 and the words, "LINE"
/// standing for "line N:" of the first substitution. Returns stderr.
fn bad_vehicle(subs: &[(&str, &str)], expect: &[&str]) -> String {
    let mut text = SKYSHIP.to_string();
    for (from, to) in subs {
        assert!(text.contains(from), "fixture: {from}");
        text = text.replacen(from, to, 1);
    }
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bad.toml"), &text).unwrap();
    let (code, out, err) = airship_in(dir.path(), &["vehicle", "bad.toml", "--json"]);
    assert_eq!(code, 2, "{subs:?}: {err}");
    assert!(out.is_empty(), "no output on error: {out}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(err.contains("bad.toml"), "names the file: {err}");
    assert!(!err.to_lowercase().contains("nan"), "no NaN in: {err}");
    let line = format!("line {}:", line_of(SKYSHIP, subs[0].0));
    for e in expect {
        let e = e.replace("LINE", &line);
        assert!(err.contains(&e), "{subs:?}: expected `{e}` in: {err}");
    }
    err
}

/// Write a scenario (and extra files) into a temp dir and run `simulate` on it.
fn simulate(scenario: &str, files: &[(&str, &[u8])]) -> (tempfile::TempDir, i32, String) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.toml"), scenario).unwrap();
    for (n, t) in files {
        std::fs::write(dir.path().join(n), t).unwrap();
    }
    let (code, _, err) = airship_in(dir.path(), &["simulate", "s.toml", "--out", "o"]);
    (dir, code, err)
}

/// The elevator doublet scenario without its doublet, shortened, plus `extra`.
fn steady(extra: &str) -> String {
    let start = DOUBLET.find("[[inputs]]").expect("the doublet");
    format!("{}{}", &DOUBLET[..start], extra).replace("duration_s = 60.0", "duration_s = 2.0")
}

#[test]
fn item10_cg_far_outside_the_hull_is_refused() {
    // 1000 m below the CV (the hull's largest radius is 7 m).
    bad_vehicle(
        &[("cg_m = [0.0, 0.0, 5.18]", "cg_m = [0.0, 0.0, 1000.0]")],
        &[
            "field `mass.cg_m`",
            "LINE",
            "outside the hull",
            "largest radius 7 m",
        ],
    );
    // Just outside the hull's radius, sideways.
    bad_vehicle(
        &[("cg_m = [0.0, 0.0, 5.18]", "cg_m = [0.0, 5.0, 5.18]")],
        &["field `mass.cg_m`", "LINE", "outside the hull"],
    );
    // Ahead of the nose: the station along the hull.
    bad_vehicle(
        &[("cg_m = [0.0, 0.0, 5.18]", "cg_m = [30.0, 0.0, 5.18]")],
        &["field `mass.cg_m[0]`", "LINE", "outside the hull's length"],
    );
    bad_vehicle(
        &[("cg_m = [0.0, 0.0, 5.18]", "cg_m = [-1e300, 0.0, 0.0]")],
        &["field `mass.cg_m[0]`", "LINE", "outside the hull's length"],
    );
}

#[test]
fn item10_fin_roll_angle_400_is_refused() {
    bad_vehicle(
        &[("roll_angle_deg = 135.0", "roll_angle_deg = 400.0")],
        &[
            "field `fins[0].roll_angle_deg`",
            "LINE",
            "[-360, 360]",
            "400",
        ],
    );
    bad_vehicle(
        &[("roll_angle_deg = 45.0", "roll_angle_deg = -361.0")],
        &["field `fins[1].roll_angle_deg`", "LINE", "[-360, 360]"],
    );
}

#[test]
fn item10_repeated_trim_aid_is_refused() {
    let sc = steady("").replace(
        "speed_m_s = 12.861   # 25 kt",
        "speed_m_s = 12.861\naids = [\"force_z\", \"moment_y\", \"force_z\"]",
    );
    let line = line_of(&sc, "aids = ");
    let (_d, code, err) = simulate(&sc, &[]);
    assert_eq!(code, 2, "{err}");
    for e in [
        "s.toml",
        &format!("line {line}:"),
        "field `trim.aids[2]`",
        "`force_z` repeats trim.aids[0]",
    ] {
        assert!(err.contains(e), "expected `{e}` in: {err}");
    }
}

#[test]
fn item10_repeated_schedule_column_is_refused() {
    let sc = steady("\n[schedule]\nfile = \"in.csv\"\n");
    let (d, code, err) = simulate(
        &sc,
        &[(
            "in.csv",
            b"# a comment\ntime_s,elevator_deg,elevator_deg\n0,1,1\n2,1,1\n",
        )],
    );
    assert_eq!(code, 2, "{err}");
    for e in [
        "in.csv: line 2:",
        "column 3 `elevator_deg` repeats column 2",
        "field `schedule.file`",
    ] {
        assert!(err.contains(e), "expected `{e}` in: {err}");
    }
    assert!(!d.path().join("o/time_history.csv").exists());
    // The same in a batch variations table (shared reader), where it would overwrite.
    std::fs::write(
        d.path().join("v.csv"),
        "run,mass.total_kg,mass.total_kg\na,6309,6400\n",
    )
    .unwrap();
    let (code, _, err) = airship_in(
        d.path(),
        &[
            "batch",
            "--variations",
            "v.csv",
            "--duration",
            "1",
            "--out",
            "b",
        ],
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("v.csv: line 1:") && err.contains("column 3 `mass.total_kg` repeats column 2"),
        "{err}"
    );
}

#[test]
fn item10_bom_and_crlf_csv_are_read() {
    // The same schedule written plainly, with a byte-order mark, with CRLF, and with both: each
    // flies, and the elevator time history is the same.
    let sc = steady("\n[schedule]\nfile = \"in.csv\"\n");
    let plain = "time_s,elevator_deg\n0,0\n2,4\n";
    let history = |csv: &[u8]| -> String {
        let (d, code, err) = simulate(&sc, &[("in.csv", csv)]);
        assert_eq!(code, 0, "{err}");
        std::fs::read_to_string(d.path().join("o/time_history.csv")).unwrap()
    };
    let want = history(plain.as_bytes());
    let crlf = plain.replace('\n', "\r\n");
    for (what, text) in [
        ("BOM", format!("\u{feff}{plain}")),
        ("CRLF", crlf.clone()),
        ("BOM and CRLF", format!("\u{feff}{crlf}")),
    ] {
        assert_eq!(history(text.as_bytes()), want, "{what}");
    }
    // A batch variations table with both.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("v.csv"),
        "\u{feff}run,mass.total_kg\r\na,6309\r\n",
    )
    .unwrap();
    let (code, _, err) = airship_in(
        dir.path(),
        &[
            "batch",
            "--variations",
            "v.csv",
            "--duration",
            "1",
            "--out",
            "b",
        ],
    );
    assert_eq!(code, 0, "{err}");
    let s = std::fs::read_to_string(dir.path().join("b/batch_summary.csv")).unwrap();
    assert!(s.lines().nth(1).unwrap().starts_with("a,"), "{s}");
}

#[test]
fn item10_negative_speed_hold_gain_is_refused() {
    let sc = RUDDER_STEP.replace("gain_n_per_m_s = 10000.0", "gain_n_per_m_s = -10000.0");
    let line = line_of(&sc, "gain_n_per_m_s = -");
    let (_d, code, err) = simulate(&sc, &[]);
    assert_eq!(code, 2, "{err}");
    for e in [
        "s.toml",
        &format!("line {line}:"),
        "field `speed_hold.gain_n_per_m_s`",
        "must not be negative",
        "runs away",
    ] {
        assert!(err.contains(e), "expected `{e}` in: {err}");
    }
}

#[test]
fn item11_huge_mass_names_mass_field() {
    let e = bad_vehicle(
        &[("total_kg = 6309.0", "total_kg = 1e308")],
        &[
            "field `mass.total_kg`",
            "LINE",
            "far too large",
            "overflows",
        ],
    );
    assert!(!e.contains("field `hull`"), "{e}");
    // Other huge values in the mass block and the sizes: the right field, no NaN.
    bad_vehicle(
        &[
            ("ixx = 275201.0", "ixx = 1e308"),
            ("iyy = 850900.0", "iyy = 1e308"),
            ("izz = 649699.0", "izz = 1e308"),
        ],
        &["field `mass.inertia_kg_m2", "far too large"],
    );
    bad_vehicle(
        &[("cg_m = [0.0, 0.0, 5.18]", "cg_m = [0.0, 0.0, 1e300]")],
        &["field `mass.cg_m`", "LINE", "outside the hull"],
    );
    bad_vehicle(
        &[("length_m = 52.0", "length_m = 1e200")],
        &["field `hull.length_m`", "LINE", "far too large"],
    );
    bad_vehicle(
        &[
            ("length_m = 52.0", "length_m = 1e200"),
            ("max_diameter_m = 14.0", "max_diameter_m = 1e200"),
        ],
        &["field `hull.length_m`", "LINE", "far too large"],
    );
    bad_vehicle(
        &[("span_m = 4.25", "span_m = 1e300")],
        &["field `fins[0].span_m`", "LINE", "beyond the hull's length"],
    );
}

#[test]
fn item11_vector_limits_message_names_both() {
    bad_vehicle(
        &[("vector_min_deg = -90.0", "vector_min_deg = 120.0")],
        &[
            "field `thrusters[0].vector_max_deg`",
            "vector_max_deg (110) must not be below vector_min_deg (120)",
        ],
    );
}

#[test]
fn item11_negative_speed_message() {
    for args in [
        ["forces", "--speed=-5", "--json"],
        ["trim", "--speed=-5kt", "--json"],
    ] {
        let (code, out, err) = airship_in(Path::new("."), &args);
        assert_eq!(code, 2, "{err}");
        assert!(out.is_empty());
        assert!(err.contains("a speed must not be negative"), "{err}");
    }
}
