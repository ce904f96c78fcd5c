//! Printing: JSON on stdout with `--json`, a readable table otherwise.

use nalgebra::{Dim, Matrix, RawStorage};
use serde_json::Value;

pub fn emit(as_json: bool, v: &Value, text: impl FnOnce() -> String) {
    if as_json {
        println!("{}", serde_json::to_string_pretty(v).expect("json"));
    } else {
        print!("{}", text());
    }
}

pub fn matrix_json<R: Dim, C: Dim, S: RawStorage<f64, R, C>>(m: &Matrix<f64, R, C, S>) -> Value {
    Value::from(
        (0..m.nrows())
            .map(|r| (0..m.ncols()).map(|c| m[(r, c)]).collect::<Vec<f64>>())
            .collect::<Vec<_>>(),
    )
}

pub fn matrix_text<R: Dim, C: Dim, S: RawStorage<f64, R, C>>(
    m: &Matrix<f64, R, C, S>,
    indent: &str,
) -> String {
    let mut s = String::new();
    for r in 0..m.nrows() {
        s += indent;
        for c in 0..m.ncols() {
            s += &format!("{:>13.5e}", m[(r, c)]);
        }
        s += "\n";
    }
    s
}

/// The written files as a JSON list of paths (the `files` key of every command that writes).
pub fn files_json(files: &[std::path::PathBuf]) -> Value {
    Value::from(
        files
            .iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>(),
    )
}

/// "wrote PATH" lines for the written files.
pub fn wrote(files: &[std::path::PathBuf]) -> String {
    files
        .iter()
        .map(|f| format!("wrote {}\n", f.display()))
        .collect()
}
