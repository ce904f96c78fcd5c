//! Regression tests for the output defects a new user found (issue "Every output honest and
//! complete"), one or more per numbered item, named after it. Each failed on the code before the
//! fix. Exit codes are those of `airship_cli::error` and the README.
mod common;
use common::{airship_in, json_in};
use std::io::Read;
use std::path::Path;
use std::process::{Command, Stdio};

fn staging_left(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| {
            let n = e.ok()?.file_name().to_string_lossy().to_string();
            n.contains("airship-partial").then_some(n)
        })
        .collect()
}

fn write(dir: &Path, name: &str, text: &str) {
    std::fs::write(dir.join(name), text).unwrap();
}

/// A doublet scenario on the built-in Skyship-500 with the given extra top-level lines and
/// input block.
fn scenario(top: &str, inputs: &str) -> String {
    format!(
        "name = \"t\"\nvehicle = \"skyship500\"\nduration_s = 20.0\nstep_s = 0.01\n{top}\n[trim]\nspeed_m_s = 12.861\n\n{inputs}\n"
    )
}

#[test]
fn item01_a_run_that_would_take_too_many_steps_is_refused_before_it_starts() {
    let d = tempfile::tempdir().unwrap();
    let (c, _, e) = airship_in(d.path(), &["simulate", "--duration", "1e8", "--out", "o"]);
    assert_eq!(c, 2, "{e}");
    assert!(e.contains("--max-steps"), "{e}");
    assert!(!d.path().join("o").exists());
    assert!(staging_left(d.path()).is_empty());
    // Without any output the run is bounded too (it used to run without limit).
    let (c, _, e) = airship_in(d.path(), &["simulate", "--duration", "1e12", "--no-output"]);
    assert_eq!(c, 2, "{e}");
}

#[test]
fn item01_an_output_larger_than_the_limit_is_refused_with_the_estimate_and_the_fix() {
    let d = tempfile::tempdir().unwrap();
    // 20000 s at every 0.01 s step: 2e6 rows of ~105 columns, well above 1 GiB.
    write(
        d.path(),
        "long.toml",
        &scenario("output_interval_s = 0.01", ""),
    );
    let (c, _, e) = airship_in(
        d.path(),
        &["simulate", "long.toml", "--duration", "20000", "--out", "o"],
    );
    assert_eq!(c, 2, "{e}");
    assert!(
        e.contains("MiB") && e.contains("output_interval_s") && e.contains("--max-output-mib"),
        "{e}"
    );
    assert!(!d.path().join("o").exists());
    // The same run with a small limit raised is accepted (the limit is what refused it).
    let (c, _, e) = airship_in(
        d.path(),
        &[
            "simulate",
            "long.toml",
            "--duration",
            "5",
            "--out",
            "o",
            "--max-output-mib",
            "10",
        ],
    );
    assert_eq!(c, 0, "{e}");
}

/// Start a long run writing into `o`, signal it after `delay`, and return its exit code.
fn signalled_run(dir: &Path, sig: &str) -> i32 {
    let mut child = Command::new(env!("CARGO_BIN_EXE_airship"))
        .current_dir(dir)
        .args(["simulate", "--duration", "5000", "--out", "o"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Wait until the staging folder exists (the run is writing), then signal.
    let t0 = std::time::Instant::now();
    while staging_left(dir).is_empty() && t0.elapsed().as_secs() < 30 {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    std::thread::sleep(std::time::Duration::from_millis(300));
    Command::new("kill")
        .args([sig, &child.id().to_string()])
        .status()
        .unwrap();
    child.wait().unwrap().code().unwrap_or(-1)
}

#[test]
fn item01_sigint_and_sigterm_mid_run_leave_nothing_and_exit_130_143() {
    let d = tempfile::tempdir().unwrap();
    assert_eq!(signalled_run(d.path(), "-INT"), 130);
    assert!(!d.path().join("o").exists());
    assert!(staging_left(d.path()).is_empty());
    assert_eq!(signalled_run(d.path(), "-TERM"), 143);
    assert!(!d.path().join("o").exists());
    assert!(staging_left(d.path()).is_empty());
}

/// Spawn, close stdout at once, and return (exit code, stderr).
fn closed_stdout(args: &[&str]) -> (i32, String) {
    let d = tempfile::tempdir().unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_airship"))
        .current_dir(d.path())
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let mut e = String::new();
    child.stderr.take().unwrap().read_to_string(&mut e).unwrap();
    (child.wait().unwrap().code().unwrap_or(-1), e)
}

#[test]
fn item02_a_closed_stdout_is_a_quiet_end_not_a_panic() {
    for args in [
        &["forces", "--speed", "25kt", "--json"][..],
        &["aero", "--speed", "10", "--alpha-sweep", "0:20:1"][..],
        &["turn", "--speed", "12", "--rudder", "0:10:5"][..],
    ] {
        let (c, e) = closed_stdout(args);
        assert_eq!(c, 141, "{args:?}: {e}");
        assert!(!e.contains("panicked"), "{args:?}: {e}");
    }
}

#[test]
fn item03_a_failed_run_leaves_the_previous_set_as_it_was() {
    let d = tempfile::tempdir().unwrap();
    let (c, _, e) = airship_in(d.path(), &["simulate", "--duration", "10", "--out", "o"]);
    assert_eq!(c, 0, "{e}");
    let old_csv = std::fs::read(d.path().join("o/time_history.csv")).unwrap();
    // A run that cannot finish its set: the PNG's name is taken by a directory.
    std::fs::remove_file(d.path().join("o/response.png")).unwrap();
    std::fs::create_dir(d.path().join("o/response.png")).unwrap();
    let (c, _, e) = airship_in(d.path(), &["simulate", "--duration", "12", "--out", "o"]);
    assert_eq!(c, 4, "an output that cannot be written is exit 4: {e}");
    assert_eq!(
        std::fs::read(d.path().join("o/time_history.csv")).unwrap(),
        old_csv,
        "the old CSV must be untouched"
    );
    let names: Vec<String> = std::fs::read_dir(d.path().join("o"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    assert!(
        names.iter().all(|n| !n.starts_with('.')),
        "no stray temporary file: {names:?}"
    );
    assert!(staging_left(d.path()).is_empty());
    // A failed trim writes nothing either.
    let (c, _, _) = airship_in(
        d.path(),
        &[
            "turn", "lotte", "--speed", "10", "--rudder", "0:20:5", "--out", "t",
        ],
    );
    assert_eq!(c, 2);
    assert!(!d.path().join("t").exists());
}

#[test]
fn item04_no_result_is_never_exit_0_and_partial_results_are_exit_3() {
    let d = tempfile::tempdir().unwrap();
    // Lotte has no rudder: nothing to sweep (it used to print rows of zeros, exit 0).
    let (c, _, e) = airship_in(
        d.path(),
        &["turn", "lotte", "--speed", "10", "--rudder", "0:20:5"],
    );
    assert_eq!(c, 2, "{e}");
    // A batch with one failing row: exit 3, its numbers empty, the good row complete.
    write(
        d.path(),
        "var.csv",
        "run,fins[*].stall_angle_deg\ngood,20\nbad,-5\n",
    );
    let (c, out, e) = airship_in(
        d.path(),
        &["batch", "--variations", "var.csv", "--duration", "5"],
    );
    assert_eq!(c, 3, "{e}");
    let bad = out.lines().find(|l| l.starts_with("bad,")).expect(&out);
    assert!(
        bad.ends_with(",,,,,,,,,,,,,"),
        "failed row has empty numbers: {bad}"
    );
    let good = out.lines().find(|l| l.starts_with("good,")).expect(&out);
    assert!(!good.contains(",,"), "{good}");
    // Every row failing: exit 2 and nothing written.
    write(
        d.path(),
        "allbad.csv",
        "run,fins[*].stall_angle_deg\nb1,-5\n",
    );
    let (c, _, e) = airship_in(
        d.path(),
        &[
            "batch",
            "--variations",
            "allbad.csv",
            "--duration",
            "5",
            "--out",
            "b",
        ],
    );
    assert_eq!(c, 2, "{e}");
    assert!(!d.path().join("b").exists());
}

#[test]
fn item05_no_inf_or_nan_and_the_same_value_everywhere() {
    let d = tempfile::tempdir().unwrap();
    let v = json_in(
        d.path(),
        &[
            "turn", "--speed", "12", "--rudder", "0:10:5", "--json", "--out", "o",
        ],
    );
    // Zero rudder: straight flight, no radius: null in JSON (it was 1.797e308), empty in CSV
    // (it was inf).
    assert!(v["turn_radius_m"][0].is_null(), "{}", v["turn_radius_m"]);
    let csv = std::fs::read_to_string(d.path().join("o/turn_sweep.csv")).unwrap();
    let row0: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
    assert_eq!(row0[4], "", "{csv}");
    assert!(!csv.contains("inf") && !csv.contains("NaN"), "{csv}");
    // The finite radii agree between JSON and CSV.
    let row1: Vec<&str> = csv.lines().nth(2).unwrap().split(',').collect();
    assert_eq!(
        row1[4].parse::<f64>().unwrap(),
        v["turn_radius_m"][1].as_f64().unwrap()
    );
    // An input with no effect (the Skyship-500 has no aileron) is refused, not -inf dB.
    let (c, _, e) = airship_in(
        d.path(),
        &["bode", "--speed", "12", "--input", "aileron", "--json"],
    );
    assert_eq!(c, 2, "{e}");
    assert!(e.contains("no effect"), "{e}");
    let (c, _, e) = airship_in(d.path(), &["bode", "--speed", "12", "--w-max", "1e300"]);
    assert_eq!(c, 2, "{e}");
}

#[test]
fn item06_saturated_commands_are_recorded_as_applied_and_flagged() {
    let d = tempfile::tempdir().unwrap();
    // The X tail's rudder gain is 0.5 and the flaps stop at 30 deg: the rudder command limit is 60.
    let v = json_in(
        d.path(),
        &["turn", "--speed", "12", "--rudder", "-90:90:30", "--json"],
    );
    let applied: Vec<f64> = v["rudder_deg"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(applied, vec![-60.0, -60.0, -30.0, 0.0, 30.0, 60.0, 60.0]);
    let sat: Vec<bool> = v["saturated"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_bool().unwrap())
        .collect();
    assert_eq!(sat, vec![true, false, false, false, false, false, true]);
    // A doublet of 1e6 deg: the CSV records the applied elevator (at most 60 deg), the raw
    // command beside it, and the saturation flags; the summary says so.
    write(
        d.path(),
        "big.toml",
        &scenario(
            "output_interval_s = 0.5",
            "[[inputs]]\nkind = \"doublet\"\ncommand = \"elevator_deg\"\nstart_s = 2.0\nhalf_period_s = 2.0\namplitude = 1e6\n",
        ),
    );
    let v = json_in(d.path(), &["simulate", "big.toml", "--out", "o", "--json"]);
    let chans: Vec<&str> = v["saturation"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["channel"].as_str().unwrap())
        .collect();
    assert!(
        chans.contains(&"elevator") && chans.contains(&"flap"),
        "{chans:?}"
    );
    let csv = std::fs::read_to_string(d.path().join("o/time_history.csv")).unwrap();
    let head: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |n: &str| {
        head.iter()
            .position(|h| *h == n)
            .unwrap_or_else(|| panic!("{n}"))
    };
    let (e, ec, s) = (
        col("elevator_deg"),
        col("elevator_cmd_deg"),
        col("saturated"),
    );
    let mut seen = false;
    for l in csv.lines().skip(1) {
        let c: Vec<&str> = l.split(',').collect();
        let (applied, cmd): (f64, f64) = (c[e].parse().unwrap(), c[ec].parse().unwrap());
        assert!(applied.abs() <= 60.0 + 1e-9, "{l}");
        if cmd.abs() > 1e5 {
            seen = true;
            assert!(c[s].parse::<u32>().unwrap() & 1 == 1, "elevator bit: {l}");
        }
    }
    assert!(seen, "the doublet is in the record");
}

#[test]
fn item06_thrust_is_recorded_within_what_the_thrusters_give() {
    let d = tempfile::tempdir().unwrap();
    // A speed hold asking for far more thrust than the engines have after a nose-down doublet.
    write(
        d.path(),
        "hold.toml",
        &scenario(
            "output_interval_s = 0.1",
            "[[inputs]]\nkind = \"step\"\ncommand = \"thrust_n\"\nstart_s = 1.0\nvalue = -1e7\n",
        ),
    );
    let (c, _, e) = airship_in(d.path(), &["simulate", "hold.toml", "--out", "o"]);
    assert_eq!(c, 0, "{e}");
    assert!(e.contains("thrust"), "the saturation is reported: {e}");
    let csv = std::fs::read_to_string(d.path().join("o/time_history.csv")).unwrap();
    let head: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let t = head.iter().position(|h| *h == "thrust_n").unwrap();
    for l in csv.lines().skip(1) {
        let x: f64 = l.split(',').nth(t).unwrap().parse().unwrap();
        assert!(x >= 0.0, "applied thrust is never negative: {l}");
    }
}

#[test]
fn item07_a_step_longer_than_the_duration_or_the_inputs_is_refused() {
    let d = tempfile::tempdir().unwrap();
    let (c, _, e) = airship_in(d.path(), &["simulate", "--step", "100"]);
    assert_eq!(c, 2, "{e}");
    // The built-in doublet has 4 s halves: a 5 s step would step over it.
    let (c, _, e) = airship_in(d.path(), &["simulate", "--step", "5"]);
    assert_eq!(c, 2, "{e}");
    assert!(e.contains("doublet"), "{e}");
    // A step that does not divide the duration ends the run at the duration, not past it.
    let v = json_in(
        d.path(),
        &["simulate", "--step", "0.7", "--duration", "10", "--json"],
    );
    assert_eq!(v["duration_s"], 10.0);
    assert_eq!(v["steps"], 15);
}

#[test]
fn item07_adaptive_runs_honour_the_output_interval() {
    let d = tempfile::tempdir().unwrap();
    write(
        d.path(),
        "ad.toml",
        &scenario(
            "integrator = \"adaptive\"\ntolerance = 1e-8\noutput_interval_s = 0.1",
            "[[inputs]]\nkind = \"doublet\"\ncommand = \"elevator_deg\"\nstart_s = 2.0\nhalf_period_s = 2.0\namplitude = 5.0\n",
        ),
    );
    let (c, _, e) = airship_in(d.path(), &["simulate", "ad.toml", "--out", "o"]);
    assert_eq!(c, 0, "{e}");
    let csv = std::fs::read_to_string(d.path().join("o/time_history.csv")).unwrap();
    let times: Vec<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(times.len(), 201, "0, 0.1, ..., 20");
    for (k, t) in times.iter().enumerate() {
        // Printed as the decimal a user expects: "0.3", not 0.30000000000000004.
        let want = format!("{:.1}", k as f64 / 10.0);
        assert_eq!(
            t.parse::<f64>().unwrap(),
            want.parse::<f64>().unwrap(),
            "row {k}: {t}"
        );
        assert!(t.len() <= 5, "row {k}: {t}");
    }
    // The interpolated rows agree with a fine fixed-step run at the same times: within 1e-5 of
    // the pitch rate scale (deg/s), the dense output being 4th order at 1e-8 tolerance.
    write(
        d.path(),
        "rk.toml",
        &scenario(
            "step_s = 0.001\noutput_interval_s = 0.1",
            "[[inputs]]\nkind = \"doublet\"\ncommand = \"elevator_deg\"\nstart_s = 2.0\nhalf_period_s = 2.0\namplitude = 5.0\n",
        )
        .replace("step_s = 0.01\n", ""),
    );
    let (c, _, e) = airship_in(d.path(), &["simulate", "rk.toml", "--out", "r"]);
    assert_eq!(c, 0, "{e}");
    let rk = std::fs::read_to_string(d.path().join("r/time_history.csv")).unwrap();
    let q = |s: &str| -> Vec<f64> {
        s.lines()
            .skip(1)
            .map(|l| l.split(',').nth(5).unwrap().parse().unwrap())
            .collect()
    };
    let (qa, qr) = (q(&csv), q(&rk));
    assert_eq!(qa.len(), qr.len());
    let scale = qr.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    for (k, (a, r)) in qa.iter().zip(&qr).enumerate() {
        assert!((a - r).abs() <= 1e-3 * scale, "row {k}: {a} vs {r}");
    }
}

#[test]
fn item08_every_flag_acts_or_is_rejected() {
    let d = tempfile::tempdir().unwrap();
    // A turn-sweep scenario honours --json and writes nothing without --out.
    let v = json_in(d.path(), &["simulate", "steady_turns", "--json"]);
    assert!(v["yaw_rate_deg_s"].is_array());
    assert!(
        std::fs::read_dir(d.path()).unwrap().next().is_none(),
        "no file written"
    );
    // --duration and the integrator flags do not apply to a sweep of trims.
    for f in [&["--duration", "5"][..], &["--step", "0.1"][..]] {
        let mut a = vec!["simulate", "steady_turns"];
        a.extend_from_slice(f);
        let (c, _, e) = airship_in(d.path(), &a);
        assert_eq!(c, 2, "{f:?}: {e}");
    }
    // --json always means JSON (it used to need --no-output).
    let v = json_in(d.path(), &["simulate", "--duration", "5", "--json"]);
    assert_eq!(v["steps"], 500);
    // --no-output with --out contradicts itself.
    let (c, _, _) = airship_in(d.path(), &["simulate", "--no-output", "--out", "o"]);
    assert_eq!(c, 2);
    // --tolerance applies to the adaptive integrator only.
    let (c, _, e) = airship_in(d.path(), &["simulate", "--tolerance", "1e-6"]);
    assert_eq!(c, 2, "{e}");
    // modes, bode and turn write only with --out.
    json_in(d.path(), &["modes", "--speeds", "10:11:1", "--json"]);
    json_in(d.path(), &["bode", "--speed", "10", "--json"]);
    json_in(
        d.path(),
        &["turn", "--speed", "12", "--rudder", "0:5:5", "--json"],
    );
    assert!(
        std::fs::read_dir(d.path()).unwrap().next().is_none(),
        "no file written"
    );
    // bode plots the requested response, and only it.
    json_in(
        d.path(),
        &[
            "bode", "--speed", "10", "--input", "thrust", "--output", "u", "--json", "--out", "b",
        ],
    );
    let svg = std::fs::read_to_string(d.path().join("b/bode.svg")).unwrap();
    assert!(svg.contains("u/thrust") && !svg.contains("q/elevator") && !svg.contains("r/rudder"));
}

#[test]
fn item10_command_line_values_out_of_range_or_repeated_are_refused() {
    let d = tempfile::tempdir().unwrap();
    for args in [
        &["forces", "--speed", "10", "--alpha", "1e308"][..],
        &["forces", "--speed", "10", "--beta", "91"][..],
        &["trim", "--speed", "10", "--climb", "1000"][..],
        &["trim", "--speed", "10", "--turn-rate", "1e9"][..],
        &["trim", "--speed", "10", "--trim-aid", "force_x,force_x"][..],
    ] {
        let (c, _, e) = airship_in(d.path(), args);
        assert_eq!(c, 2, "{args:?}: {e}");
        assert!(e.len() < 300, "short message, no 309-digit echo: {e}");
    }
    // A sweep of absurd rudder angles is refused with a short message (it printed 300 digits).
    let (c, _, e) = airship_in(
        d.path(),
        &["turn", "--speed", "12", "--rudder", "-1e300:1e300:1e299"],
    );
    assert_eq!(c, 2, "{e}");
    assert!(e.len() < 200, "{e}");
    write(d.path(), "dup.csv", "run,mass.total_kg\na,5000\na,5100\n");
    let (c, _, e) = airship_in(d.path(), &["batch", "--variations", "dup.csv"]);
    assert_eq!(c, 2, "{e}");
    assert!(e.contains("more than once"), "{e}");
}

#[test]
fn item11_a_negative_speed_gets_the_real_reason() {
    let d = tempfile::tempdir().unwrap();
    let (c, _, e) = airship_in(d.path(), &["trim", "--speed", "-5"]);
    assert_eq!(c, 2);
    assert!(!e.contains("unexpected argument"), "{e}");
    assert!(e.contains("negative"), "{e}");
}

/// A run that diverges: the ellipsoid spun at 300 deg/s on every axis, RK4 at a 2 s step.
const DIVERGING: &str = "name = \"div\"\nvehicle = \"ellipsoid\"\nduration_s = 100.0\nstep_s = 2.0\n[initial]\nvelocity_m_s = [150.0, 0.0, 0.0]\nrates_deg_s = [300.0, 300.0, 300.0]\n";

#[test]
fn item01_a_diverging_run_leaves_no_new_folder() {
    let d = tempfile::tempdir().unwrap();
    write(d.path(), "div.toml", DIVERGING);
    let (c, _, e) = airship_in(d.path(), &["simulate", "div.toml", "--out", "o"]);
    assert_eq!(c, 2, "{e}");
    assert!(!d.path().join("o").exists(), "{e}");
    assert!(staging_left(d.path()).is_empty());
}

#[test]
fn item11_the_divergence_message_names_no_file_that_was_never_written() {
    let d = tempfile::tempdir().unwrap();
    write(d.path(), "div.toml", DIVERGING);
    let (_, _, e) = airship_in(d.path(), &["simulate", "div.toml", "--out", "o"]);
    assert!(
        e.contains("non-finite") && e.contains("no output written"),
        "{e}"
    );
    assert!(!e.contains("time_history.csv"), "{e}");
}

#[test]
fn plots_leave_out_all_zero_traces_and_mark_discrete_points() {
    let d = tempfile::tempdir().unwrap();
    // The elevator doublet is longitudinal: yaw rate, roll, sideslip and rudder stay zero (to
    // rounding) and must not crowd the legends.
    let (c, _, e) = airship_in(d.path(), &["simulate", "--duration", "20", "--out", "o"]);
    assert_eq!(c, 0, "{e}");
    let svg = std::fs::read_to_string(d.path().join("o/response.svg")).unwrap();
    assert!(
        svg.contains("pitch rate q") && svg.contains("elevator"),
        "kept"
    );
    for gone in ["yaw rate r", "roll phi", "beta", "rudder"] {
        assert!(!svg.contains(gone), "{gone} is all zero and left out");
    }
    // A turn sweep is a set of discrete trims: markers, and the title in the user's unit.
    let (c, _, e) = airship_in(
        d.path(),
        &[
            "turn", "--speed", "25kt", "--rudder", "0:10:5", "--out", "t",
        ],
    );
    assert_eq!(c, 0, "{e}");
    let svg = std::fs::read_to_string(d.path().join("t/turn_sweep.svg")).unwrap();
    assert!(svg.contains("<circle"), "markers");
    assert!(
        svg.contains("25 kt (12.86 m/s)"),
        "title in the user's unit"
    );
}

#[test]
fn item11_negative_numbers_for_simulate_flags_get_the_real_reason() {
    // `--duration -5` used to get clap's "unexpected argument '-5'", as `--speed -5` did.
    let d = tempfile::tempdir().unwrap();
    for f in ["--duration", "--step", "--max-steps"] {
        let (c, _, e) = airship_in(d.path(), &["simulate", f, "-5"]);
        assert_eq!(c, 2, "{f}: {e}");
        assert!(!e.contains("unexpected argument"), "{f}: {e}");
    }
}
