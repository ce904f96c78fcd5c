//! Reading vehicle and scenario files: TOML parsing, validation, and errors that name the file, the
//! field, the line where it can be found, and the problem.

use airship_core::{Model, SpecError, VehicleSpec};
use serde::de::DeserializeOwned;
use std::fmt;
use std::path::Path;

/// The vehicles built into the binary, by name. The first is the default.
pub const BUILTIN_VEHICLES: [(&str, &str); 3] = [
    (
        "skyship500",
        include_str!("../../../vehicles/skyship500.toml"),
    ),
    ("lotte", include_str!("../../../vehicles/lotte.toml")),
    (
        "ellipsoid",
        include_str!("../../../vehicles/ellipsoid.toml"),
    ),
];

/// A user-facing error; the CLI prints it and exits with code 2.
#[derive(Debug)]
pub struct InputError(pub String);

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for InputError {}

impl From<String> for InputError {
    fn from(s: String) -> Self {
        InputError(s)
    }
}

/// A source text and the name to show in messages.
pub struct Source {
    pub name: String,
    pub text: String,
}

/// Read a file, or take a built-in by name when no such file exists.
pub fn read_source(arg: &str, builtins: &[(&str, &str)], what: &str) -> Result<Source, InputError> {
    let p = Path::new(arg);
    if p.exists() {
        let text = std::fs::read_to_string(p)
            .map_err(|e| InputError(format!("{arg}: cannot read {what} file: {e}")))?;
        return Ok(Source {
            name: arg.to_string(),
            text,
        });
    }
    if let Some((n, t)) = builtins.iter().find(|(n, _)| *n == arg) {
        return Ok(Source {
            name: format!("built-in {what} `{n}`"),
            text: t.to_string(),
        });
    }
    let names: Vec<&str> = builtins.iter().map(|(n, _)| *n).collect();
    Err(InputError(format!(
        "{arg}: cannot read {what} file: no such file (built-in {what}s: {})",
        names.join(", ")
    )))
}

/// Deserialize TOML, turning parser errors into "file: line N: message".
pub fn parse_toml<T: DeserializeOwned>(src: &Source) -> Result<T, InputError> {
    toml::from_str(&src.text).map_err(|e| {
        let msg = e.message().to_string();
        match e.span() {
            Some(span) => {
                let line = src.text[..span.start.min(src.text.len())]
                    .matches('\n')
                    .count()
                    + 1;
                InputError(format!("{}: line {line}: {msg}", src.name))
            }
            None => InputError(format!("{}: {msg}", src.name)),
        }
    })
}

/// Describe a validation error with the line of its field where it can be found.
pub fn spec_error(src: &Source, e: &SpecError) -> InputError {
    match locate(&src.text, &e.field) {
        Some(line) => InputError(format!(
            "{}: line {line}: field `{}`: {}",
            src.name, e.field, e.message
        )),
        None => InputError(format!("{}: field `{}`: {}", src.name, e.field, e.message)),
    }
}

/// Load and resolve a vehicle (default: the built-in Skyship-500).
pub fn load_vehicle(arg: Option<&str>) -> Result<(VehicleSpec, Model), InputError> {
    let src = read_source(
        arg.unwrap_or(BUILTIN_VEHICLES[0].0),
        &BUILTIN_VEHICLES,
        "vehicle",
    )?;
    let spec: VehicleSpec = parse_toml(&src)?;
    let model = Model::new(&spec).map_err(|e| spec_error(&src, &e))?;
    Ok((spec, model))
}

/// Split "fins[1].control.chord_ratio" into [("fins", Some(1)), ("control", None), ...].
fn segments(path: &str) -> Vec<(String, Option<usize>)> {
    path.split('.')
        .map(|seg| match seg.find('[') {
            Some(i) => (seg[..i].to_string(), seg[i + 1..seg.len() - 1].parse().ok()),
            None => (seg.to_string(), None),
        })
        .collect()
}

/// Line (1-based) where a dotted field path is written, by a scan of table headers and keys.
/// Returns None when the field is not written in the file (e.g. a missing or defaulted field).
pub fn locate(text: &str, path: &str) -> Option<usize> {
    let segs = segments(path);
    let mut header: Vec<(String, Option<usize>)> = Vec::new();
    let mut counts: std::collections::HashMap<String, usize> = Default::default();
    let mut best: Option<(usize, usize)> = None; // (matched depth, line)
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.starts_with("[[") {
            let name = line
                .trim_matches(|c| c == '[' || c == ']')
                .trim()
                .to_string();
            let n = counts.entry(name.clone()).or_insert(0);
            header = name.split('.').map(|s| (s.to_string(), None)).collect();
            if let Some(last) = header.last_mut() {
                last.1 = Some(*n);
            }
            *n += 1;
            continue;
        }
        if line.starts_with('[') {
            let name = line.trim_matches(|c| c == '[' || c == ']').trim();
            header = name.split('.').map(|s| (s.to_string(), None)).collect();
            continue;
        }
        let Some(eq) = line.find('=') else { continue };
        let key = line[..eq].trim();
        // The header must be a prefix of the path (indices must agree where given).
        if header.len() >= segs.len() {
            continue;
        }
        let prefix_ok = header
            .iter()
            .zip(&segs)
            .all(|(h, s)| h.0 == s.0 && (h.1.is_none() || s.1.is_none() || h.1 == s.1));
        if !prefix_ok || key != segs[header.len()].0 {
            continue;
        }
        // Deeper parts of the path written inline on this line count as a better match.
        let mut depth = header.len() + 1;
        for s in &segs[header.len() + 1..] {
            if line[eq..].contains(&s.0) {
                depth += 1;
            }
        }
        if best.is_none_or(|(d, _)| depth > d) {
            best = Some((depth, i + 1));
        }
    }
    best.map(|(_, l)| l)
}

/// The highest airspeed a command accepts: the model's aerodynamics are incompressible, so
/// anything near the speed of sound is outside it.
pub const MAX_SPEED_M_S: f64 = 150.0;

/// Parse a speed: metres per second by default, or with a unit suffix `kt`, `m/s`, `km/h`.
pub fn parse_speed(s: &str) -> Result<f64, String> {
    let t = s.trim();
    let (num, factor) = if let Some(n) = t.strip_suffix("kt") {
        (n, 1852.0 / 3600.0) // the international knot, exactly
    } else if let Some(n) = t.strip_suffix("km/h") {
        (n, 1.0 / 3.6)
    } else if let Some(n) = t.strip_suffix("m/s") {
        (n, 1.0)
    } else {
        (t, 1.0)
    };
    let v: f64 = num
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a speed (a number in m/s, or with kt, km/h, m/s)"))?;
    if !v.is_finite() || v < 0.0 {
        return Err(format!("`{s}`: a speed must be finite and not negative"));
    }
    let ms = v * factor;
    if ms > MAX_SPEED_M_S {
        return Err(format!("`{s}`: above {MAX_SPEED_M_S} m/s, outside the model (its aerodynamics are incompressible)"));
    }
    Ok(ms)
}

/// Parse "A:B:STEP" into the inclusive list of values.
pub fn parse_range(s: &str) -> Result<Vec<f64>, String> {
    let parts: Vec<&str> = s.split(':').collect();
    let bad = || format!("`{s}` is not a range A:B:STEP (numbers, STEP > 0, B >= A)");
    if parts.len() != 3 {
        return Err(bad());
    }
    let v: Vec<f64> = parts
        .iter()
        .map(|p| p.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| bad())?;
    let (a, b, st) = (v[0], v[1], v[2]);
    if !(a.is_finite() && b.is_finite() && st.is_finite()) || st <= 0.0 || b < a {
        return Err(bad());
    }
    let n = ((b - a) / st + 1e-9).floor() as usize;
    if n > 100_000 {
        return Err(format!("`{s}`: more than 100000 points"));
    }
    Ok((0..=n).map(|i| a + i as f64 * st).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locates_fields_in_tables_arrays_and_inline_tables() {
        let text = "name = \"x\"\n[hull]\nlength_m = 5\n[[fins]]\nspan_m = 1\n[[fins]]\nspan_m = 2\ncontrol = { chord_ratio = 2 }\n[mass.inertia_kg_m2]\nixx = 1\n";
        assert_eq!(locate(text, "hull.length_m"), Some(3));
        assert_eq!(locate(text, "fins[1].span_m"), Some(7));
        assert_eq!(locate(text, "fins[0].span_m"), Some(5));
        assert_eq!(locate(text, "fins[1].control.chord_ratio"), Some(8));
        assert_eq!(locate(text, "mass.inertia_kg_m2.ixx"), Some(10));
        assert_eq!(locate(text, "mass.total_kg"), None);
    }

    #[test]
    fn speeds_and_ranges() {
        assert!((parse_speed("25kt").unwrap() - 12.861).abs() < 1e-3);
        assert_eq!(parse_speed("12.5").unwrap(), 12.5);
        assert!(
            parse_speed("fast").is_err()
                && parse_speed("-1").is_err()
                && parse_speed("nan").is_err()
        );
        assert_eq!(
            parse_range("-2:2:1").unwrap(),
            vec![-2.0, -1.0, 0.0, 1.0, 2.0]
        );
        assert!(parse_range("1:0:1").is_err() && parse_range("0:1:0").is_err());
    }
}

/// An A:B:STEP argument (a newtype so clap takes it as one value).
#[derive(Debug, Clone)]
pub struct Sweep(pub Vec<f64>);

pub fn parse_sweep(s: &str) -> Result<Sweep, String> {
    parse_range(s).map(Sweep)
}

/// A CSV file: a header and rows, comment (`#`) and blank lines skipped, every row as wide as the
/// header. Line numbers are kept for messages.
pub struct Csv {
    pub path: String,
    pub names: Vec<String>,
    pub header_line: usize,
    /// (1-based line, cells)
    pub rows: Vec<(usize, Vec<String>)>,
}

impl Csv {
    pub fn read(path: &str, what: &str) -> Result<Csv, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("{path}: cannot read {what}: {e}"))?;
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
        let (h, header) = lines
            .next()
            .ok_or_else(|| format!("{path}: the {what} is empty"))?;
        let names: Vec<String> = header.split(',').map(|c| c.trim().to_string()).collect();
        let mut rows = Vec::new();
        for (i, l) in lines {
            let cells: Vec<String> = l.split(',').map(|c| c.trim().to_string()).collect();
            if cells.len() != names.len() {
                return Err(format!(
                    "{path}: line {}: {} values, the header has {} columns",
                    i + 1,
                    cells.len(),
                    names.len()
                ));
            }
            rows.push((i + 1, cells));
        }
        if rows.is_empty() {
            return Err(format!("{path}: the {what} has no rows"));
        }
        Ok(Csv {
            path: path.to_string(),
            names,
            header_line: h + 1,
            rows,
        })
    }

    /// The finite number in row `r`, column `j`, or an error naming the file, line and column.
    pub fn number(&self, r: usize, j: usize) -> Result<f64, String> {
        let (line, cells) = &self.rows[r];
        let at = format!(
            "{}: line {line}, column {} (`{}`)",
            self.path,
            j + 1,
            self.names[j]
        );
        let v: f64 = cells[j]
            .parse()
            .map_err(|_| format!("{at}: `{}` is not a number", cells[j]))?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(format!("{at}: must be finite, got {v}"))
        }
    }
}
