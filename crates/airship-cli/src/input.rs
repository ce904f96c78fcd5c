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

/// An input error's message taken apart: the file (a source's name), the line and the field
/// where the messages of [`parse_toml`] and [`spec_error`] (and the scenario's checks, in the same
/// form) give them, and the problem. For callers that report errors as data (the Python package).
#[derive(Debug, Clone, PartialEq)]
pub struct Located {
    pub file: Option<String>,
    pub line: Option<usize>,
    pub field: Option<String>,
    pub problem: String,
}

/// Take apart "FILE: line N: field `F`: PROBLEM" (each part but the problem optional) for the
/// first of `files` that the message starts with; a message about none of them is all problem.
pub fn locate_message(msg: &str, files: &[&str]) -> Located {
    let mut out = Located {
        file: None,
        line: None,
        field: None,
        problem: msg.to_string(),
    };
    let Some((file, mut rest)) = files
        .iter()
        .find_map(|f| Some((*f, msg.strip_prefix(f)?.strip_prefix(": ")?)))
    else {
        return out;
    };
    out.file = Some(file.to_string());
    if let Some((n, r)) = rest
        .strip_prefix("line ")
        .and_then(|r| r.split_once(": "))
        .and_then(|(n, r)| Some((n.parse().ok()?, r)))
    {
        out.line = Some(n);
        rest = r;
    }
    if let Some((f, r)) = rest
        .strip_prefix("field `")
        .and_then(|r| r.split_once("`: "))
    {
        out.field = Some(f.to_string());
        rest = r;
    }
    out.problem = rest.to_string();
    out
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

/// The model at `--altitude` (m), if given. A vehicle in the standard atmosphere is rebuilt at
/// that altitude's density (and its gas's state there). A vehicle with a fixed
/// `air_density_kg_m3` is flown in the standard day's air at that altitude instead, and a note on
/// stderr says so (the flag acts; the vehicle file says nothing about altitude).
pub fn at_altitude(m: Model, altitude_m: Option<f64>) -> Result<Model, InputError> {
    use airship_core::atmosphere::{MAX_ALTITUDE_M, MIN_ALTITUDE_M};
    let Some(h) = altitude_m else {
        return Ok(m);
    };
    if !h.is_finite() || !(MIN_ALTITUDE_M..=MAX_ALTITUDE_M).contains(&h) {
        return Err(InputError(format!(
            "--altitude: {h} m is outside the standard atmosphere's range {MIN_ALTITUDE_M}..{MAX_ALTITUDE_M} m"
        )));
    }
    let built = if m.atmosphere().is_fixed() {
        let mut spec = m.spec().clone();
        let fixed = m.air_density_kg_m3();
        spec.environment.air_density_kg_m3 = None;
        spec.environment.atmosphere = Some(airship_core::vehicle::AtmosphereKind::Isa);
        let isa = Model::new_at_altitude(&spec, h);
        if let Ok(isa) = &isa {
            crate::warn!(
                "note: vehicle {} has a fixed air density ({fixed} kg/m^3); --altitude {h} takes the standard atmosphere's {:.5} kg/m^3 there (standard day)",
                spec.name,
                isa.air_density_kg_m3()
            );
        }
        isa
    } else {
        m.at_altitude(h)
    };
    built.map_err(|e| {
        InputError(format!(
            "--altitude {h}: field `{}`: {}",
            e.field, e.message
        ))
    })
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

/// Line (1-based) where a dotted field path (`fins[1].control.chord_ratio`) is written, from the
/// spans of the parsed document (toml_edit): exact for sub-tables of arrays of tables
/// (`[fins.control]` after the second `[[fins]]`), dotted keys, inline tables and arrays written
/// over several lines. A table is located at its header, a key at its name, an array element at
/// its value. Returns None when the field is not written in the file (a missing or defaulted
/// field) or the text does not parse.
pub fn locate(text: &str, path: &str) -> Option<usize> {
    let doc = toml_edit::Document::parse(text).ok()?;
    let mut node = Node::Item(doc.as_item());
    let mut at: Option<usize> = None;
    for (name, index) in segments(path) {
        let (key, item) = node.child(&name)?;
        // A table written under its own header is found there; anything else at its key.
        let span = match item {
            toml_edit::Item::Table(t) => t.span().or(key.span()),
            _ => key.span(),
        };
        at = span.map(|s| s.start).or(at);
        node = Node::Item(item);
        if let Some(i) = index {
            let (element, span) = node.element(i)?;
            at = span.map(|s| s.start).or(at);
            node = element;
        }
    }
    at.map(|offset| text[..offset.min(text.len())].matches('\n').count() + 1)
}

/// A place in a parsed document that a path segment can step into.
#[derive(Clone, Copy)]
enum Node<'a> {
    Item(&'a toml_edit::Item),
    Table(&'a toml_edit::Table),
    Value(&'a toml_edit::Value),
}

impl<'a> Node<'a> {
    /// The key and item of a table's (or inline table's) entry.
    fn child(self, name: &str) -> Option<(&'a toml_edit::Key, &'a toml_edit::Item)> {
        match self {
            Node::Item(i) => i.as_table_like()?.get_key_value(name),
            Node::Table(t) => t.get_key_value(name),
            Node::Value(v) => v.as_inline_table()?.get_key_value(name),
        }
    }

    /// Element `i` of an array of tables or of an array value, with its span.
    fn element(self, i: usize) -> Option<(Node<'a>, Option<std::ops::Range<usize>>)> {
        use toml_edit::{Item, Value};
        let array = match self {
            Node::Item(Item::ArrayOfTables(a)) => {
                return a.get(i).map(|t| (Node::Table(t), t.span()))
            }
            Node::Item(Item::Value(Value::Array(a))) | Node::Value(Value::Array(a)) => a,
            _ => return None,
        };
        array.get(i).map(|v| (Node::Value(v), v.span()))
    }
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
    if !v.is_finite() {
        return Err(format!("`{s}`: a speed must be a finite number"));
    }
    if v < 0.0 {
        return Err(format!(
            "`{s}`: a speed must not be negative (it is the airspeed's magnitude; the flow's \
             direction comes from the angles)"
        ));
    }
    // +0.0 for "-0", so that no "-0" is printed.
    let ms = v * factor + 0.0;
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
    // Each value rounded to the decimals written in A, B and STEP, so that 50:51:0.1 gives 50.4,
    // not 50.400000000000006.
    let places = parts.iter().map(|p| decimals(p.trim())).max().unwrap_or(0);
    Ok((0..=n)
        .map(|i| round_to(a + i as f64 * st, places))
        .collect())
}

/// The number of decimal places a number is written with: "0.25" 2, "1e-1" 1, "2.5e1" 0, "50" 0
/// (at most 17, the most an f64 carries).
fn decimals(s: &str) -> usize {
    let (mantissa, exp) = match s.find(['e', 'E']) {
        Some(i) => (&s[..i], s[i + 1..].parse::<i64>().unwrap_or(0)),
        None => (s, 0),
    };
    let frac = mantissa.split_once('.').map_or(0, |(_, f)| f.len()) as i64;
    (frac - exp).clamp(0, 17) as usize
}

/// x rounded to `places` decimals (as printed, the nearest f64 to the decimal).
fn round_to(x: f64, places: usize) -> f64 {
    let v: f64 = format!("{x:.places$}").parse().unwrap_or(x);
    v + 0.0 // no -0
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
    fn messages_come_apart_into_file_line_field_problem() {
        let src = Source {
            name: "v.toml".into(),
            text: "name = \"x\"\n[mass]\ntotal_kg = -1\n".into(),
        };
        let e = spec_error(&src, &SpecError::new("mass.total_kg", "must be positive"));
        let l = locate_message(&e.0, &["other.toml", "v.toml"]);
        assert_eq!(l.file.as_deref(), Some("v.toml"));
        assert_eq!(l.line, Some(3));
        assert_eq!(l.field.as_deref(), Some("mass.total_kg"));
        assert_eq!(l.problem, "must be positive");
        let l = locate_message("v.toml: line 2: expected `=`", &["v.toml"]);
        assert_eq!(
            (l.line, l.field, l.problem.as_str()),
            (Some(2), None, "expected `=`")
        );
        let l = locate_message("trim at 5 m/s: no trim", &["v.toml"]);
        assert_eq!(
            (l.file, l.problem.as_str()),
            (None, "trim at 5 m/s: no trim")
        );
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

    #[test]
    fn negative_speeds_say_so() {
        let e = parse_speed("-5").unwrap_err();
        assert!(e.contains("must not be negative"), "{e}");
        assert!(parse_speed("inf").unwrap_err().contains("finite"));
        assert_eq!(parse_speed("-0").unwrap().to_bits(), 0.0f64.to_bits());
    }

    #[test]
    fn item09_sweep_values_are_exact_decimals() {
        // Each value is the decimal it stands for (the nearest f64), not a + i step's rounding.
        let v = parse_range("50:51:0.1").unwrap();
        assert_eq!(v.len(), 11);
        assert_eq!(v[4], 50.4);
        for (i, x) in v.iter().enumerate() {
            let want: f64 = format!("{}.{}", 50 + i / 10, i % 10).parse().unwrap();
            assert_eq!(*x, want, "value {i}");
        }
        assert_eq!(parse_range("0:0.3:1e-1").unwrap(), vec![0.0, 0.1, 0.2, 0.3]);
        assert_eq!(
            parse_range("-0.3:0:0.1").unwrap(),
            vec![-0.3, -0.2, -0.1, 0.0]
        );
        assert_eq!(parse_range("0:20:2.5e0").unwrap()[3], 7.5);
        assert_eq!(
            parse_range("0:2e3:5e2").unwrap(),
            vec![0.0, 500.0, 1000.0, 1500.0, 2000.0]
        );
    }

    #[test]
    fn decimals_count_the_written_places() {
        assert_eq!(decimals("0.25"), 2);
        assert_eq!(decimals("1e-1"), 1);
        assert_eq!(decimals("2.5E1"), 0);
        assert_eq!(decimals("1.5e-3"), 4);
        assert_eq!(decimals("7"), 0);
    }

    #[test]
    fn locates_keys_in_sub_tables_of_arrays_of_tables() {
        // Issue 16: `[fins.control]` belongs to the latest `[[fins]]`.
        let text = "[[fins]]\nspan_m = 1\n[fins.control]\nchord_ratio = 0.4\n[[fins]]\nspan_m = 2\n[fins.control]\nchord_ratio = 1.4\n[[thrusters]]\nname = \"a\"\n[hull.profile]\nkind = \"table\"\n[[fins]]\ncontrol.chord_ratio = 3\n";
        assert_eq!(locate(text, "fins[0].control.chord_ratio"), Some(4));
        assert_eq!(locate(text, "fins[1].control.chord_ratio"), Some(8));
        assert_eq!(locate(text, "fins[1].span_m"), Some(6));
        assert_eq!(locate(text, "fins[1].control"), Some(7));
        assert_eq!(locate(text, "hull.profile"), Some(11));
        assert_eq!(locate(text, "fins[2].control.chord_ratio"), Some(14));
        assert_eq!(locate(text, "thrusters[0].name"), Some(10));
    }

    #[test]
    fn locates_keys_after_arrays_written_over_several_lines() {
        // Rows of a multi-line array start with `[`, like a table header: a line scanner took
        // them for headers and lost every later key. Element indices of array values are found
        // at the element.
        let text = "[[thrusters]]\nname = \"a\"\nthrust_vs_airspeed = [\n  [0.0, 1.0],\n  [10.0, 0.5],\n]\nshare = 2.0\n[mass]\n\"total_kg\" = 5\ncg_m = [0,\n 0, 1]\n";
        assert_eq!(locate(text, "thrusters[0].share"), Some(7));
        assert_eq!(locate(text, "thrusters[0].thrust_vs_airspeed[1]"), Some(5));
        assert_eq!(locate(text, "thrusters[0].thrust_vs_airspeed"), Some(3));
        assert_eq!(locate(text, "mass.total_kg"), Some(9));
        assert_eq!(locate(text, "mass.cg_m[2]"), Some(11));
        assert_eq!(locate(text, "thrusters[1].name"), None);
        assert_eq!(locate("not [ toml", "a"), None);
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
        // Spreadsheets write a UTF-8 byte-order mark and CRLF line endings: accept both.
        let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
        let mut lines = text
            .lines()
            .map(|l| l.trim_end_matches('\r'))
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
        let (h, header) = lines
            .next()
            .ok_or_else(|| format!("{path}: the {what} is empty"))?;
        let names: Vec<String> = header.split(',').map(|c| c.trim().to_string()).collect();
        // A repeated column would be summed or overwritten, depending on its reader: refuse it.
        for (j, n) in names.iter().enumerate() {
            if let Some(k) = names[..j].iter().position(|m| m == n) {
                return Err(format!(
                    "{path}: line {}: column {} `{n}` repeats column {} (each column may appear once)",
                    h + 1,
                    j + 1,
                    k + 1
                ));
            }
        }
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
