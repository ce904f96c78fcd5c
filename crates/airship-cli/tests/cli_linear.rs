//! Linear-analysis commands from the outside: keys, exports, and bad arguments.
mod common;
use common::airship_in;
use common::json_in as json;

fn numbers(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn linearize_json_and_exports_agree() {
    let d = tempfile::tempdir().unwrap();
    let v = json(
        d.path(),
        &["linearize", "--speed", "25kt", "--json", "--out", "lin"],
    );
    let states: Vec<&str> = v["states"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap())
        .collect();
    assert_eq!(states, ["u", "w", "q", "theta", "v", "p", "r", "phi"]);
    assert_eq!(v["A"].as_array().unwrap().len(), 8);
    assert_eq!(
        v["B"][0].as_array().unwrap().len(),
        v["inputs"].as_array().unwrap().len()
    );
    assert!(v["trim"]["residual_max"].as_f64().unwrap() < 1e-8);
    // A.csv holds the same numbers as the JSON (to the printed precision).
    let csv = std::fs::read_to_string(d.path().join("lin/A.csv")).unwrap();
    for (i, line) in csv.lines().enumerate() {
        let row: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let js = numbers(&v["A"][i]);
        for (a, b) in row.iter().zip(&js) {
            assert!((a - b).abs() <= 1e-12 * b.abs().max(1e-300), "{a} vs {b}");
        }
    }
    let m = std::fs::read_to_string(d.path().join("lin/linear_model.m")).unwrap();
    assert!(m.contains("A = [") && m.contains("state_names = {'u'"));
}

#[test]
fn modes_and_bode_json() {
    let d = tempfile::tempdir().unwrap();
    let v = json(
        d.path(),
        &["modes", "--speeds", "0:10:5", "--json", "--out", "m"],
    );
    let speeds = v["speeds"].as_array().unwrap();
    assert_eq!(speeds.len(), 3);
    let md = &speeds[2]["modes"][0];
    for k in [
        "name",
        "eigenvalue",
        "natural_frequency_rad_s",
        "damping_ratio",
        "eigenvector",
    ] {
        assert!(!md[k].is_null(), "{k}");
    }
    assert_eq!(md["eigenvalue"].as_array().unwrap().len(), 2);
    for f in [
        "modes_longitudinal.png",
        "modes_lateral.svg",
        "eigenvectors.png",
    ] {
        assert!(d.path().join("m").join(f).exists(), "{f}");
    }
    let b = json(
        d.path(),
        &[
            "bode", "--speed", "25kt", "--json", "--out", "b", "--points", "500",
        ],
    );
    assert_eq!(numbers(&b["frequency_rad_s"]).len(), 500);
    assert_eq!(numbers(&b["magnitude_db"]).len(), 500);
    let ph = numbers(&b["phase_deg"]);
    assert!(
        ph.windows(2).all(|w| (w[1] - w[0]).abs() < 90.0),
        "unwrapped"
    );
    let r = json(
        d.path(),
        &[
            "bode", "--speed", "25kt", "--input", "rudder", "--output", "r", "--json", "--out", "b",
        ],
    );
    assert_eq!(r["input"], "rudder");
}

#[test]
fn bad_linear_arguments_exit_2() {
    let d = tempfile::tempdir().unwrap();
    for args in [
        vec!["bode", "--speed", "10", "--input", "flaps"],
        vec!["bode", "--speed", "10", "--output", "x"],
        vec!["bode", "--speed", "10", "--w-min", "0"],
        vec!["modes", "--speeds", "10:0:1"],
        vec!["modes", "--speeds", "0:1000:500"],
        vec!["linearize", "--speed", "-3"],
    ] {
        let (c, _, e) = airship_in(d.path(), &args);
        assert_eq!(c, 2, "{args:?}: {e}");
        assert!(!e.contains("panicked"));
    }
}
