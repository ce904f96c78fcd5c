//! Issue 11, item 9 from the outside: `airship modes` names each speed's modes the same whatever
//! the sweep, gives every mode its stability and family, and writes its table as modes.csv.
mod common;
use common::json_in as json;
use serde_json::Value;

/// (block, name, Re) of the modes at `speed`, sorted.
fn names_at(v: &Value, speed: f64) -> Vec<(String, String, f64)> {
    let sp = v["speeds"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["speed_m_s"].as_f64() == Some(speed))
        .expect("speed in the sweep");
    let mut out: Vec<_> = sp["modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| {
            (
                m["block"].as_str().unwrap().to_string(),
                m["name"].as_str().unwrap().to_string(),
                m["eigenvalue"][0].as_f64().unwrap(),
            )
        })
        .collect();
    out.sort_by(|a, b| (&a.0, &a.1).cmp(&(&b.0, &b.1)).then(a.2.total_cmp(&b.2)));
    out
}

#[test]
fn item09_names_at_30_m_s_agree_between_sweeps_and_every_mode_has_its_stability() {
    let d = tempfile::tempdir().unwrap();
    let hi = json(
        d.path(),
        &["modes", "--speeds", "30:45:5", "--json", "--out", "hi"],
    );
    let lo = json(
        d.path(),
        &["modes", "--speeds", "0:30:1", "--json", "--out", "lo"],
    );
    let (a, b) = (names_at(&hi, 30.0), names_at(&lo, 30.0));
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert_eq!((&x.0, &x.1), (&y.0, &y.1), "{a:?} vs {b:?}");
        // Same trim and linearisation at 30 m/s in both sweeps (1e-9 relative leaves rounding).
        assert!(
            (x.2 - y.2).abs() <= 1e-9 * x.2.abs().max(1e-6),
            "{x:?} vs {y:?}"
        );
    }
    for v in [&hi, &lo] {
        for sp in v["speeds"].as_array().unwrap() {
            for md in sp["modes"].as_array().unwrap() {
                let st = md["stability"].as_str().expect("stability");
                assert!(["stable", "neutral", "unstable"].contains(&st), "{md}");
                let fam = md["family"].as_str().expect("family");
                let name = md["name"].as_str().unwrap();
                assert!(name.starts_with(fam), "{name} / {fam}");
                // A real root is never an oscillation, a pair never a subsidence.
                let im = md["eigenvalue"][1].as_f64().unwrap();
                assert_eq!(name.ends_with("oscillation"), im != 0.0, "{md}");
                // The other keys are still there.
                for k in [
                    "block",
                    "eigenvalue",
                    "natural_frequency_rad_s",
                    "damping_ratio",
                    "time_constant_s",
                    "eigenvector",
                    "reference_state",
                    "continuity",
                ] {
                    assert!(md.get(k).is_some(), "{k}");
                }
            }
        }
    }
}

#[test]
fn item09_modes_writes_its_table_as_csv_and_a_root_locus() {
    let d = tempfile::tempdir().unwrap();
    let v = json(
        d.path(),
        &["modes", "--speeds", "0:30:1", "--json", "--out", "m"],
    );
    let dir = d.path().join("m");
    let csv = std::fs::read_to_string(dir.join("modes.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        header,
        [
            "speed_m_s",
            "block",
            "name",
            "family",
            "stability",
            "re",
            "im",
            "natural_frequency_rad_s",
            "damping_ratio",
            "time_constant_s",
            "reference_state",
            "abs_u",
            "abs_w",
            "abs_q",
            "abs_theta",
            "abs_v",
            "abs_p",
            "abs_r",
            "abs_phi",
        ]
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    // One row per speed and mode, in the JSON's order, with the same numbers.
    let modes: Vec<(&Value, &Value)> = v["speeds"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|s| {
            s["modes"]
                .as_array()
                .unwrap()
                .iter()
                .map(move |m| (&s["speed_m_s"], m))
        })
        .collect();
    assert_eq!(rows.len(), modes.len());
    assert_eq!(v["speeds"].as_array().unwrap().len(), 31);
    for (row, (speed, md)) in rows.iter().zip(&modes) {
        assert_eq!(row.len(), header.len(), "{row:?}");
        assert_eq!(row[0].parse::<f64>().unwrap(), speed.as_f64().unwrap());
        assert_eq!(row[1], md["block"].as_str().unwrap());
        assert_eq!(row[2], md["name"].as_str().unwrap());
        assert_eq!(row[3], md["family"].as_str().unwrap());
        assert_eq!(row[4], md["stability"].as_str().unwrap());
        // Shortest round-trip text; serde_json's parser may differ in the last bit.
        let (re, want) = (
            row[5].parse::<f64>().unwrap(),
            md["eigenvalue"][0].as_f64().unwrap(),
        );
        assert!((re - want).abs() <= 1e-15 * want.abs(), "{re} vs {want}");
        assert_eq!(row[9].is_empty(), md["time_constant_s"].is_null());
        // The block's own four magnitudes are filled, the other block's are empty.
        let filled = row[11..].iter().filter(|c| !c.is_empty()).count();
        assert_eq!(filled, 4, "{row:?}");
    }
    for f in [
        "root_locus.svg",
        "root_locus.png",
        "modes_longitudinal.svg",
        "eigenvectors.png",
    ] {
        assert!(dir.join(f).exists(), "{f}");
    }
    let files: Vec<&str> = v["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap())
        .collect();
    assert!(files.iter().any(|f| f.ends_with("modes.csv")), "{files:?}");
    // Units on every axis; markers (circles) on the eigenvalue plots.
    let svg = std::fs::read_to_string(dir.join("modes_lateral.svg")).unwrap();
    for label in [
        "real eigenvalue (1/s)",
        "natural frequency (rad/s)",
        "damping ratio (-)",
        "speed (m/s)",
    ] {
        assert!(svg.contains(label), "{label}");
    }
    assert!(svg.contains("<circle"));
    let rl = std::fs::read_to_string(dir.join("root_locus.svg")).unwrap();
    assert!(rl.contains("Re(lambda) (1/s)") && rl.contains("Im(lambda) (rad/s)"));
    assert!(rl.contains("<circle"));
}
