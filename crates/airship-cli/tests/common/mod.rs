#![allow(dead_code)]
//! Running the `airship` binary from the CLI tests.
use std::path::Path;
use std::process::Command;

/// Run `airship ARGS` in `dir`: (exit code, stdout, stderr).
pub fn airship_in(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_airship"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// Run and parse the one JSON object it prints; the run must succeed.
pub fn json_in(dir: &Path, args: &[&str]) -> serde_json::Value {
    let (c, out, e) = airship_in(dir, args);
    assert_eq!(c, 0, "{e}");
    serde_json::from_str(&out).expect("one JSON object on stdout")
}
