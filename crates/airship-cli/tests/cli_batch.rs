//! `batch` from the outside: parallel runs agree with serial ones; bad tables are refused.
mod common;
use common::airship_in;

const TABLE: &str = "run,mass.total_kg,mass.cg_m[2],fins[*].stall_angle_deg\na,6309,5.18,25\nb,6400,5.0,22\nc,6200,5.4,28\nd,6309,4.0,25\n";

#[test]
fn parallel_batch_matches_serial_and_varies_the_vehicle() {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("mc.csv"), TABLE).unwrap();
    let (c, _, e) = airship_in(
        d.path(),
        &[
            "batch",
            "--variations",
            "mc.csv",
            "--duration",
            "30",
            "--threads",
            "2",
            "--out",
            "p",
        ],
    );
    assert_eq!(c, 0, "{e}");
    let (c, _, e) = airship_in(
        d.path(),
        &[
            "batch",
            "--variations",
            "mc.csv",
            "--duration",
            "30",
            "--threads",
            "1",
            "--out",
            "s",
        ],
    );
    assert_eq!(c, 0, "{e}");
    let p = std::fs::read_to_string(d.path().join("p/batch_summary.csv")).unwrap();
    let s = std::fs::read_to_string(d.path().join("s/batch_summary.csv")).unwrap();
    assert_eq!(p, s, "thread count must not change results");
    let rows: Vec<Vec<&str>> = p.lines().skip(1).map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 4);
    assert!(rows.iter().all(|r| r[2] == "ok"), "{p}");
    // Heavier ship (run b) needs more elevator or thrust than the reference (run a).
    assert_ne!(rows[0][3], rows[1][3]);
    // Two scenarios without a table: one row each.
    let (c, _, e) = airship_in(
        d.path(),
        &[
            "batch",
            "elevator_doublet",
            "rudder_step",
            "--duration",
            "10",
            "--out",
            "two",
        ],
    );
    assert_eq!(c, 0, "{e}");
    assert_eq!(
        std::fs::read_to_string(d.path().join("two/batch_summary.csv"))
            .unwrap()
            .lines()
            .count(),
        3
    );
}

#[test]
fn bad_variation_tables_exit_2_before_running() {
    for (table, expect) in [
        ("run,mass.totl_kg\n1,6000\n", "totl_kg"),
        ("run,mass.total_kg\n1,nan\n", "line 2"),
        ("run,mass.total_kg\n1\n", "line 2"),
        ("run,fins[9].span_m\n1,3\n", "out of range"),
        ("run,name\n1,3\n", "not a number"),
    ] {
        let d = tempfile::tempdir().unwrap();
        std::fs::write(d.path().join("mc.csv"), table).unwrap();
        let (c, _, e) = airship_in(d.path(), &["batch", "--variations", "mc.csv", "--out", "o"]);
        assert_eq!(c, 2, "{table}: {e}");
        assert!(e.contains("mc.csv") && e.contains(expect), "{table}: {e}");
        assert!(!d.path().join("o").exists());
    }
}
