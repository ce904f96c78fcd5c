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

fn matrix(v: &serde_json::Value, rows: usize, cols: usize) -> nalgebra::DMatrix<f64> {
    nalgebra::DMatrix::from_fn(rows, cols, |i, j| v[i][j].as_f64().unwrap())
}

#[test]
fn modes_and_bode_are_the_eigenvalues_and_transfer_function_of_the_exported_model() {
    // Not only keys: the `modes` eigenvalues at 10 m/s must be the eigenvalues of the two 4x4
    // blocks of `linearize`'s A (each once; 1e-6 1/s: the mode sweep trims by continuation from
    // 5 m/s, so its trim differs from a cold start by the trim tolerance), and `bode` q/delta_E
    // must be G(jw) = [(jw I - A)^-1 B]_(q, elevator) computed here from the exported A and B, in
    // magnitude (1e-6 dB) and phase (1e-6 deg, modulo 360; the command unwraps along its grid).
    let d = tempfile::tempdir().unwrap();
    let lin = json(d.path(), &["linearize", "--speed", "10", "--json"]);
    let a = matrix(&lin["A"], 8, 8);
    let b = matrix(&lin["B"], 8, 5);
    let modes = json(d.path(), &["modes", "--speeds", "5:10:5", "--json"]);
    let at10 = &modes["speeds"][1];
    assert_eq!(at10["speed_m_s"].as_f64().unwrap(), 10.0);
    for (names, r0) in [
        (
            [
                "surge subsidence",
                "heave-pitch subsidence",
                "pitch-incidence oscillation",
            ],
            0,
        ),
        (
            [
                "sideslip-yaw subsidence",
                "yaw-roll subsidence",
                "roll oscillation",
            ],
            4,
        ),
    ] {
        let block = a.view((r0, r0), (4, 4)).into_owned();
        let mut ev: Vec<nalgebra::Complex<f64>> =
            block.complex_eigenvalues().iter().copied().collect();
        let listed: Vec<&serde_json::Value> = at10["modes"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|m| names.contains(&m["name"].as_str().unwrap()))
            .collect();
        // One entry per mode: a complex pair is listed once and stands for both eigenvalues.
        for m in listed {
            let l = nalgebra::Complex::new(
                m["eigenvalue"][0].as_f64().unwrap(),
                m["eigenvalue"][1].as_f64().unwrap(),
            );
            let pair = if l.im != 0.0 {
                vec![l, l.conj()]
            } else {
                vec![l]
            };
            for l in pair {
                let (k, dist) = ev
                    .iter()
                    .enumerate()
                    .map(|(k, e)| (k, (e - l).norm()))
                    .fold((0, f64::INFINITY), |x, y| if y.1 < x.1 { y } else { x });
                assert!(dist < 1e-6, "{}: {l} not among {ev:?}", m["name"]);
                ev.remove(k);
            }
        }
        assert!(ev.is_empty(), "{names:?} leave {ev:?} unnamed");
    }
    let bode = json(
        d.path(),
        &[
            "bode", "--speed", "10", "--input", "elevator", "--output", "q", "--w-min", "0.001",
            "--w-max", "10", "--points", "40", "--json",
        ],
    );
    let ws = numbers(&bode["frequency_rad_s"]);
    let mag = numbers(&bode["magnitude_db"]);
    let ph = numbers(&bode["phase_deg"]);
    let ac = a.map(|x| nalgebra::Complex::new(x, 0.0));
    let bc = b.column(0).map(|x| nalgebra::Complex::new(x, 0.0));
    for (i, w) in ws.iter().enumerate() {
        let m = nalgebra::DMatrix::<nalgebra::Complex<f64>>::identity(8, 8)
            * nalgebra::Complex::new(0.0, *w)
            - &ac;
        let x = m.lu().solve(&bc).unwrap();
        let g = x[2];
        assert!(
            (mag[i] - 20.0 * g.norm().log10()).abs() < 1e-6,
            "|G| at {w}"
        );
        let dp = (ph[i] - g.arg().to_degrees()).rem_euclid(360.0);
        assert!(
            dp.min(360.0 - dp) < 1e-6,
            "phase at {w}: {} vs {}",
            ph[i],
            g.arg().to_degrees()
        );
    }
}
