//! Printing: JSON on stdout with `--json`, a readable table otherwise. A closed stdout (a reader
//! such as `head` that stopped early) ends the program quietly with exit 141, never a panic.

use crate::error::{EXIT_BROKEN_PIPE, EXIT_IO};
use nalgebra::{Dim, Matrix, RawStorage};
use serde_json::Value;
use std::io::Write;

/// Write to stdout; on a closed pipe, clean up and exit quietly.
pub fn out(s: &str) {
    let mut o = std::io::stdout().lock();
    if let Err(e) = o.write_all(s.as_bytes()).and_then(|_| o.flush()) {
        crate::files::remove_all_staging();
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(EXIT_BROKEN_PIPE);
        }
        let _ = writeln!(std::io::stderr(), "error: writing to stdout: {e}");
        std::process::exit(EXIT_IO);
    }
}

/// A line on stderr (warnings, notes); a closed stderr is ignored.
#[macro_export]
macro_rules! warn {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($t)*);
    }};
}

/// For a vehicle in the standard atmosphere, the altitude and density its model was built at
/// (`altitude_m`, `air_density_kg_m3`); nothing for a fixed density, whose outputs stay as they
/// were.
pub fn add_air(v: &mut Value, m: &airship_core::Model) {
    if !m.atmosphere().is_fixed() {
        v["altitude_m"] = Value::from(m.altitude_m());
        v["air_density_kg_m3"] = Value::from(m.air_density_kg_m3());
    }
}

/// The text line of [`add_air`] (empty for a fixed density).
pub fn air_line(m: &airship_core::Model) -> String {
    if m.atmosphere().is_fixed() {
        String::new()
    } else {
        format!(
            "air      {:.5} kg/m^3 at {} m ({})\n",
            m.air_density_kg_m3(),
            m.altitude_m(),
            atmosphere_name(m.atmosphere())
        )
    }
}

/// "ISA", "ISA +10 K", or "fixed density".
pub fn atmosphere_name(a: &airship_core::atmosphere::Atmosphere) -> String {
    match *a {
        airship_core::atmosphere::Atmosphere::Isa {
            temperature_offset_k: dt,
        } => {
            if dt == 0.0 {
                "ISA".into()
            } else {
                format!("ISA {dt:+} K")
            }
        }
        airship_core::atmosphere::Atmosphere::Fixed { .. } => "fixed density".into(),
    }
}

pub fn emit(as_json: bool, v: &Value, text: impl FnOnce() -> String) {
    if as_json {
        out(&(serde_json::to_string_pretty(v).expect("json") + "\n"));
    } else {
        out(&text());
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

/// A number for JSON: finite values as numbers, anything else as null (JSON has no inf or NaN;
/// each command documents what a null means where one can appear).
pub fn num(x: f64) -> Value {
    if x.is_finite() {
        Value::from(x)
    } else {
        Value::Null
    }
}

/// The same value in a CSV cell: empty where JSON has null.
pub fn cell(x: f64) -> String {
    if x.is_finite() {
        ryu::Buffer::new().format(x).to_string()
    } else {
        String::new()
    }
}
