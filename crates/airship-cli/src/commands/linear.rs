//! `linearize`, `modes`, `bode`: the linear model, its modes across speed, frequency response.

use crate::error::Failure;
use crate::files::OutputSet;
use crate::input::InputError;
use crate::output::{add_air, air_line, emit, files_json, matrix_json, wrote};
use crate::plot::{write_figure, Figure, Panel, Series};
use crate::units::SpeedArg;
use airship_core::linear::{self, LinearModel, INPUTS, INPUT_UNITS, STATES, STATE_UNITS};
use airship_core::modes::{self, Mode, SpeedModes};
use airship_core::trim;
use airship_core::Model;
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::Path;

/// The linear model about the level trim at `speed` (with the sweeps' fallback aids), and the
/// unknowns the trim needed besides the usual ones; the trim is reported on stderr.
pub fn linear_at(m: &Model, speed: f64) -> Result<(LinearModel, Vec<trim::TrimVar>), InputError> {
    let (tr, extra) = trim::level_with_fallback(m, speed, None).map_err(|e| {
        InputError(format!(
            "trim at {speed} m/s: {}",
            crate::commands::flight::trim_error(&e)
        ))
    })?;
    crate::commands::flight::report_trim(m, &format!("trim at {speed} m/s"), &tr);
    let lm = linear::linearize(m, &tr, linear::RELATIVE_STEP);
    if !(lm.a.iter().all(|v| v.is_finite()) && lm.b.iter().all(|v| v.is_finite())) {
        return Err(InputError(format!(
            "the linear model at {speed} m/s is not finite"
        )));
    }
    Ok((lm, extra))
}

fn extra_names(extra: &[trim::TrimVar]) -> Vec<String> {
    extra
        .iter()
        .map(|v| match v {
            trim::TrimVar::Aid(a) => format!("trim aid {}", a.name()),
            other => format!("{other:?}").to_lowercase(),
        })
        .collect()
}

/// The linear model as `airship linearize --json` prints it (without `files`).
pub fn linear_json(lm: &LinearModel, speed: f64, extra: &[trim::TrimVar]) -> Value {
    let (lf, lt) = lm.coupling();
    json!({
        "speed_m_s": speed,
        "states": STATES, "state_units": STATE_UNITS,
        "inputs": INPUTS, "input_units": INPUT_UNITS,
        "outputs": STATES, "output_units": STATE_UNITS,
        "A": matrix_json(&lm.a), "B": matrix_json(&lm.b), "C": matrix_json(&lm.c), "D": matrix_json(&lm.d),
        "trim": crate::commands::flight::trim_json(&lm.trim),
        "trim_aids": crate::commands::flight::trim_json(&lm.trim)["trim_aids"].clone(),
        "trim_extra_unknowns": extra_names(extra),
        "block_coupling": {"longitudinal_rows_lateral_columns": lf, "lateral_rows_longitudinal_columns": lt},
        "finite_difference": {"relative_step": linear::RELATIVE_STEP, "state_steps": lm.state_steps, "input_steps": lm.input_steps},
    })
}

fn csv_matrix<R: nalgebra::Dim, C: nalgebra::Dim, S: nalgebra::RawStorage<f64, R, C>>(
    m: &nalgebra::Matrix<f64, R, C, S>,
) -> String {
    let mut s = String::new();
    for r in 0..m.nrows() {
        let row: Vec<String> = (0..m.ncols()).map(|c| format!("{:e}", m[(r, c)])).collect();
        s += &row.join(",");
        s.push('\n');
    }
    s
}

fn octave_matrix<R: nalgebra::Dim, C: nalgebra::Dim, S: nalgebra::RawStorage<f64, R, C>>(
    name: &str,
    m: &nalgebra::Matrix<f64, R, C, S>,
) -> String {
    let mut s = format!("{name} = [\n");
    for r in 0..m.nrows() {
        let row: Vec<String> = (0..m.ncols()).map(|c| format!("{:e}", m[(r, c)])).collect();
        let _ = writeln!(s, "  {};", row.join(", "));
    }
    s + "];\n"
}

/// A.csv, B.csv, C.csv, D.csv (numpy.loadtxt), linear_model.json and linear_model.m (Octave/MATLAB).
fn write_exports(set: &mut OutputSet, lm: &LinearModel, v: &Value) -> Result<(), Failure> {
    set.write("A.csv", csv_matrix(&lm.a).as_bytes())?;
    set.write("B.csv", csv_matrix(&lm.b).as_bytes())?;
    set.write("C.csv", csv_matrix(&lm.c).as_bytes())?;
    set.write("D.csv", csv_matrix(&lm.d).as_bytes())?;
    set.write(
        "linear_model.json",
        serde_json::to_string_pretty(v).expect("json").as_bytes(),
    )?;
    let q = |xs: &[&str]| {
        xs.iter()
            .map(|x| format!("'{x}'"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut m = format!(
        "% Linear airship model about trim at {} m/s (airship linearize). States and outputs: {}; inputs: {}.\n% Units: states {}; inputs {}.\n",
        v["speed_m_s"], STATES.join(" "), INPUTS.join(" "), STATE_UNITS.join(" "), INPUT_UNITS.join(" ")
    );
    m += &octave_matrix("A", &lm.a);
    m += &octave_matrix("B", &lm.b);
    m += &octave_matrix("C", &lm.c);
    m += &octave_matrix("D", &lm.d);
    let _ = writeln!(
        m,
        "state_names = {{{}}};\ninput_names = {{{}}};",
        q(&STATES),
        q(&INPUTS)
    );
    m += "if exist('ss') == 2 || exist('ss') == 5\n  sys = ss(A, B, C, D, 'StateName', state_names, 'InputName', input_names, 'OutputName', state_names);\nend\n";
    set.write("linear_model.m", m.as_bytes())
}

pub fn linearize_cmd(
    m: &Model,
    speed_arg: &SpeedArg,
    out: Option<&Path>,
    as_json: bool,
) -> Result<(), Failure> {
    let speed = speed_arg.m_s;
    let (lm, extra) = linear_at(m, speed)?;
    let mut v = linear_json(&lm, speed, &extra);
    let mut files = Vec::new();
    if let Some(dir) = out {
        let mut set = OutputSet::begin(dir)?;
        write_exports(&mut set, &lm, &v)?;
        files = set.commit()?;
    }
    v["files"] = files_json(&files);
    add_air(&mut v, m);
    if !as_json {
        crate::output::out(&air_line(m));
    }
    emit(as_json, &v, || {
        let mut s = format!(
            "Linear model about level trim at {} (states {}; inputs {})\n",
            speed_arg.label(),
            STATES.join(" "),
            INPUTS.join(" ")
        );
        if !extra.is_empty() {
            s += &format!(
                "note: the trim needed {} besides the usual unknowns\n",
                extra_names(&extra).join(", ")
            );
        }
        if let Some(a) = crate::commands::flight::aid_summary(&lm.trim) {
            s += &format!("trim aids: {a}\n");
        }
        s += "A =\n";
        s += &crate::output::matrix_text(&lm.a, "  ");
        s += "B =\n";
        s += &crate::output::matrix_text(&lm.b, "  ");
        let (lf, lt) = lm.coupling();
        s += &format!("block coupling (Eq. 31): long rows/lat columns {lf:.3e}, lat rows/long columns {lt:.3e}\n");
        s + &wrote(&files)
    });
    Ok(())
}

fn c2(c: nalgebra::Complex<f64>) -> Value {
    json!([c.re, c.im])
}

fn mode_json(md: &Mode) -> Value {
    let states = md.block.states();
    json!({
        "name": md.name,
        "family": md.family,
        "stability": md.stability.name(),
        "block": md.block.name(),
        "eigenvalue": c2(md.eigenvalue),
        "natural_frequency_rad_s": md.natural_frequency_rad_s,
        "damping_ratio": md.damping_ratio,
        "time_constant_s": if md.time_constant_s.is_finite() { json!(md.time_constant_s) } else { Value::Null },
        "eigenvector": states.iter().zip(md.eigenvector.iter()).map(|(s, c)| (s.to_string(), c2(*c))).collect::<serde_json::Map<_, _>>(),
        "reference_state": md.reference_state,
        "continuity": md.continuity,
    })
}

/// A mode sweep as `airship modes --json` prints it (without `files`).
pub fn modes_json(m: &Model, sweep: &modes::PartialSweep) -> Value {
    let mut v = json!({
        "vehicle": m.spec().name,
        "nondimensionalisation": "u, v, w / u_e; p, q, r / (u_e / V^(1/3)); angles unchanged; u_e taken as 1 m/s below 1 m/s",
        "speeds": sweep.speeds.iter().map(|s| json!({
            "speed_m_s": s.speed_m_s,
            "trim_extra_unknowns": extra_names(&s.trim_extra_unknowns),
            "trim_aids": crate::commands::flight::trim_json(&s.trim)["trim_aids"].clone(),
            "block_coupling": [s.coupling.0, s.coupling.1],
            "modes": s.modes.iter().map(mode_json).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "untrimmed": sweep.untrimmed.iter().map(|e| json!({"speed_m_s": e.speed_m_s, "reason": e.trim().map_or_else(|| e.message(), crate::commands::flight::trim_error)})).collect::<Vec<_>>(),
    });
    add_air(&mut v, m);
    v
}

pub fn modes_cmd(
    m: &Model,
    speeds: &[f64],
    out: Option<&Path>,
    as_json: bool,
) -> Result<(), Failure> {
    if let Some(v) = speeds
        .iter()
        .find(|v| **v < 0.0 || **v > crate::input::MAX_SPEED_M_S)
    {
        return Err(Failure::Input(format!(
            "--speeds: {v} m/s is outside 0..{} m/s (the model's aerodynamics are incompressible)",
            crate::input::MAX_SPEED_M_S
        )));
    }
    let sweep = modes::sweep_partial(m, speeds);
    for e in &sweep.untrimmed {
        crate::warn!("warning: mode sweep: {e} (speed skipped)");
    }
    if sweep.speeds.is_empty() {
        return Err(Failure::Input(
            "mode sweep: no speed of the sweep could be trimmed (each is reported above); nothing written".into(),
        ));
    }
    for sp in &sweep.speeds {
        if let Some(a) = crate::commands::flight::aid_summary(&sp.trim) {
            crate::warn!(
                "note: trim at {} m/s applies an explicit trim aid: {a}",
                sp.speed_m_s
            );
        }
    }
    let files = match out {
        Some(dir) => {
            let mut set = OutputSet::begin(dir)?;
            mode_plots(&mut set, m, &sweep.speeds)?;
            set.commit()?
        }
        None => Vec::new(),
    };
    let mut v = modes_json(m, &sweep);
    v["files"] = files_json(&files);
    if !as_json {
        crate::output::out(&air_line(m));
    }
    let r = sweep.speeds;
    emit(as_json, &v, || {
        let mut s = format!(
            "Modes of {} (eigenvalue, natural frequency, damping ratio, stability)\n",
            m.spec().name
        );
        for sp in &r {
            s += &format!(
                "{} m/s{}\n",
                sp.speed_m_s,
                match crate::commands::flight::aid_summary(&sp.trim) {
                    Some(a) => format!(" (trim aids: {a})"),
                    None if sp.trim_extra_unknowns.is_empty() => String::new(),
                    None => format!(
                        " (trim used {})",
                        extra_names(&sp.trim_extra_unknowns).join(", ")
                    ),
                }
            );
            for md in &sp.modes {
                s += &format!(
                    "  {:12} {:30} {:>11.5} {:>+11.5}j  wn {:8.5} rad/s  zeta {:7.4}  {}\n",
                    md.block.name(),
                    md.name,
                    md.eigenvalue.re,
                    md.eigenvalue.im,
                    md.natural_frequency_rad_s,
                    md.damping_ratio,
                    md.stability.name()
                );
            }
        }
        s += &wrote(&files);
        s
    });
    if !sweep.untrimmed.is_empty() {
        return Err(Failure::Partial(format!(
            "{} of {} speeds could not be trimmed (each is reported above and listed in `untrimmed`)",
            sweep.untrimmed.len(),
            speeds.len()
        )));
    }
    Ok(())
}

/// `modes.csv`: one row per speed and mode. Eigenvector magnitudes are of the nondimensional
/// eigenvector scaled so `reference_state` is 1 (as in the JSON); the other block's columns are
/// empty. An infinite time constant (a neutral mode) is an empty field.
fn modes_csv(r: &[SpeedModes]) -> String {
    // Shortest round-trip text, in exponent form for very small or large magnitudes.
    let num = |x: f64| {
        if x == 0.0 || (1e-4..1e15).contains(&x.abs()) {
            format!("{x}")
        } else {
            format!("{x:e}")
        }
    };
    let all_states: Vec<&str> = modes::Block::Longitudinal
        .states()
        .into_iter()
        .chain(modes::Block::Lateral.states())
        .collect();
    let mut s = String::from(
        "speed_m_s,block,name,family,stability,re,im,natural_frequency_rad_s,damping_ratio,time_constant_s,reference_state",
    );
    for st in &all_states {
        let _ = write!(s, ",abs_{st}");
    }
    s.push('\n');
    for sp in r {
        for md in &sp.modes {
            let tc = if md.time_constant_s.is_finite() {
                num(md.time_constant_s)
            } else {
                String::new()
            };
            let _ = write!(
                s,
                "{},{},{},{},{},{},{},{},{},{},{}",
                sp.speed_m_s,
                md.block.name(),
                md.name,
                md.family,
                md.stability.name(),
                num(md.eigenvalue.re),
                num(md.eigenvalue.im),
                num(md.natural_frequency_rad_s),
                num(md.damping_ratio),
                tc,
                md.reference_state
            );
            let states = md.block.states();
            for st in &all_states {
                match states.iter().position(|x| x == st) {
                    Some(i) => {
                        let _ = write!(s, ",{}", num(md.eigenvector[i].norm()));
                    }
                    None => s.push(','),
                }
            }
            s.push('\n');
        }
    }
    s
}

/// Whether a series has something to show: a finite point that is not zero.
fn shows(se: &Series) -> bool {
    se.x.iter()
        .zip(&se.y)
        .any(|(x, y)| x.is_finite() && y.is_finite() && *y != 0.0)
}

/// Panels without empty or all-zero series, and without panels left empty.
fn keep_shown(panels: Vec<Panel>) -> Vec<Panel> {
    panels
        .into_iter()
        .map(|p| Panel {
            series: p.series.into_iter().filter(shows).collect(),
            ..p
        })
        .filter(|p| !p.series.is_empty())
        .collect()
}

/// The mode names of a block that occur in the sweep, in family order then first appearance.
fn names_in(r: &[SpeedModes], block: modes::Block, oscillation: bool) -> Vec<&'static str> {
    let mut names: Vec<(usize, &'static str)> = Vec::new();
    for s in r {
        for md in s.modes.iter().filter(|m| m.block == block) {
            let osc = md.eigenvalue.im != 0.0;
            let f = block
                .families()
                .iter()
                .position(|f| *f == md.family)
                .unwrap_or(3);
            if osc == oscillation && !names.iter().any(|n| n.1 == md.name) {
                names.push((f, md.name));
            }
        }
    }
    names.sort_by_key(|n| n.0);
    names.into_iter().map(|n| n.1).collect()
}

/// The figures of `modes`: Figs. 19 and 21 (real eigenvalues vs speed; frequency and damping of
/// the oscillations), the root locus of both blocks, and Fig. 20 (Argand diagrams of the
/// eigenvectors at the highest speed). Every eigenvalue is a marker.
fn mode_figures(m: &Model, r: &[SpeedModes]) -> Vec<(&'static str, Figure)> {
    let mut figs = Vec::new();
    let range = match (r.first(), r.last()) {
        (Some(a), Some(b)) => format!("{}..{} m/s", a.speed_m_s, b.speed_m_s),
        _ => String::new(),
    };
    for (block, fig, stem) in [
        (modes::Block::Longitudinal, "19", "modes_longitudinal"),
        (modes::Block::Lateral, "21", "modes_lateral"),
    ] {
        let pick = |name: &str, f: &dyn Fn(&Mode) -> f64| -> Series {
            let mut x = Vec::new();
            let mut y = Vec::new();
            for s in r {
                for md in s
                    .modes
                    .iter()
                    .filter(|md| md.block == block && md.name == name)
                {
                    x.push(s.speed_m_s);
                    y.push(f(md));
                }
            }
            Series {
                label: name.to_string(),
                x,
                y,
                markers: true,
            }
        };
        let real = names_in(r, block, false);
        let osc = names_in(r, block, true);
        let panels = keep_shown(vec![
            Panel {
                ylabel: "real eigenvalue (1/s)".into(),
                series: real.iter().map(|n| pick(n, &|m| m.eigenvalue.re)).collect(),
                log_x: false,
            },
            Panel {
                ylabel: "natural frequency (rad/s)".into(),
                series: osc
                    .iter()
                    .map(|n| pick(n, &|m| m.natural_frequency_rad_s))
                    .collect(),
                log_x: false,
            },
            Panel {
                ylabel: "damping ratio (-)".into(),
                series: osc.iter().map(|n| pick(n, &|m| m.damping_ratio)).collect(),
                log_x: false,
            },
        ]);
        figs.push((
            stem,
            Figure {
                title: format!(
                    "{} {} modes vs speed, {range} (form of Li & Nahon Fig. {fig})",
                    m.spec().name,
                    block.name()
                ),
                xlabel: "speed (m/s)".into(),
                panels,
            },
        ));
    }
    // Root locus: every eigenvalue of the sweep (both members of a pair), one colour per family.
    let locus = [modes::Block::Longitudinal, modes::Block::Lateral]
        .into_iter()
        .map(|block| Panel {
            ylabel: format!("{} Im(lambda) (rad/s)", block.name()),
            series: block
                .families()
                .iter()
                .map(|fam| {
                    let mut x = Vec::new();
                    let mut y = Vec::new();
                    for md in r
                        .iter()
                        .flat_map(|s| &s.modes)
                        .filter(|md| md.block == block && md.family == *fam)
                    {
                        x.push(md.eigenvalue.re);
                        y.push(md.eigenvalue.im);
                        if md.eigenvalue.im != 0.0 {
                            x.push(md.eigenvalue.re);
                            y.push(-md.eigenvalue.im);
                        }
                    }
                    Series {
                        label: fam.to_string(),
                        x,
                        y,
                        markers: true,
                    }
                })
                .filter(|se| !se.x.is_empty())
                .collect(),
            log_x: false,
        })
        .filter(|p| !p.series.is_empty())
        .collect();
    figs.push((
        "root_locus",
        Figure {
            title: format!(
                "{} root locus, {range} (one marker per speed and eigenvalue, coloured by mode family)",
                m.spec().name
            ),
            xlabel: "Re(lambda) (1/s)".into(),
            panels: locus,
        },
    ));
    if let Some(top) = r.last() {
        let circle = Series {
            label: "|largest| = 1".into(),
            x: (0..=72)
                .map(|k| (k as f64 * 5.0).to_radians().cos())
                .collect(),
            y: (0..=72)
                .map(|k| (k as f64 * 5.0).to_radians().sin())
                .collect(),
            markers: false,
        };
        let mut panels = Vec::new();
        for md in &top.modes {
            // Each component (a marker in the complex plane) over the largest one, so that one is
            // 1 + 0j and the unit circle bounds the axes: no component dwarfs the others' scale.
            let big = md
                .eigenvector
                .iter()
                .copied()
                .max_by(|a, b| a.norm().total_cmp(&b.norm()))
                .unwrap_or(nalgebra::Complex::new(1.0, 0.0));
            let mut series: Vec<Series> = md
                .block
                .states()
                .iter()
                .zip(md.eigenvector.iter())
                .map(|(s, c)| (s, c / big))
                .filter(|(_, c)| c.norm() >= 1e-3)
                .map(|(s, c)| Series {
                    label: format!("{s} (|{s}| {:.3})", c.norm()),
                    x: vec![c.re],
                    y: vec![c.im],
                    markers: true,
                })
                .collect();
            series.push(Series {
                label: circle.label.clone(),
                x: circle.x.clone(),
                y: circle.y.clone(),
                markers: false,
            });
            panels.push(Panel {
                ylabel: format!("{} Im (-)", md.name),
                series,
                log_x: false,
            });
        }
        figs.push((
            "eigenvectors",
            Figure {
                title: format!(
                    "Eigenvectors at {} m/s over their largest component (< 0.1 % left out), form of Fig. 20",
                    top.speed_m_s
                ),
                xlabel: "Re (-), nondimensional component over the mode's largest".into(),
                panels,
            },
        ));
    }
    figs
}

/// Everything `modes` writes into `dir`: its figures (SVG and PNG) and `modes.csv`. The one place
/// this command touches the file system.
fn mode_plots(set: &mut OutputSet, m: &Model, r: &[SpeedModes]) -> Result<(), Failure> {
    for (stem, fig) in mode_figures(m, r) {
        write_figure(set, stem, &fig)?;
    }
    set.write("modes.csv", modes_csv(r).as_bytes())
}

pub fn state_index(name: &str) -> Result<usize, InputError> {
    STATES.iter().position(|s| *s == name).ok_or_else(|| {
        InputError(format!(
            "--output: `{name}` is not a state ({})",
            STATES.join(", ")
        ))
    })
}

pub fn input_index(name: &str) -> Result<usize, InputError> {
    INPUTS.iter().position(|s| *s == name).ok_or_else(|| {
        InputError(format!(
            "--input: `{name}` is not an input ({})",
            INPUTS.join(", ")
        ))
    })
}

/// The frequencies `bode` accepts (rad/s): far beyond any airship mode on both sides, and within
/// what the complex arithmetic of (jwI - A)^-1 B resolves.
pub const BODE_RANGE_RAD_S: (f64, f64) = (1e-6, 1e6);

/// A frequency response and what it was computed from.
pub struct BodeData {
    /// The linear model it is of.
    pub lm: LinearModel,
    /// The trim's unknowns besides the usual ones.
    pub extra: Vec<trim::TrimVar>,
    pub freqs: Vec<f64>,
    pub magnitude_db: Vec<f64>,
    pub phase_deg: Vec<f64>,
    /// "<output unit> per <input unit>".
    pub unit: String,
}

/// The response of `output` to `input` at `speed` at the frequencies `freqs` (rad/s); refused
/// when it is zero or not finite.
pub fn bode_data(
    m: &Model,
    speed: f64,
    speed_label: &str,
    input: &str,
    output: &str,
    freqs: Vec<f64>,
) -> Result<BodeData, Failure> {
    let (i, o) = (input_index(input)?, state_index(output)?);
    let (lm, extra) = linear_at(m, speed)?;
    let (mag, ph) = linear::bode(&lm, i, o, &freqs)
        .map_err(|e| Failure::Input(format!("bode: {e}; nothing written")))?;
    if mag.iter().all(|x| *x == f64::NEG_INFINITY) {
        return Err(Failure::Input(format!(
            "bode: {input} has no effect on {output} at {speed_label} (the transfer function is zero at every frequency); nothing written",
        )));
    }
    if let Some(k) = mag
        .iter()
        .zip(&ph)
        .position(|(a, b)| !(a.is_finite() && b.is_finite()))
    {
        return Err(Failure::Input(format!(
            "bode: the response {output}/{input} is not finite at {} rad/s (magnitude {} dB); nothing written",
            freqs[k], mag[k]
        )));
    }
    Ok(BodeData {
        lm,
        extra,
        freqs,
        magnitude_db: mag,
        phase_deg: ph,
        unit: format!("{} per {}", STATE_UNITS[o], INPUT_UNITS[i]),
    })
}

/// A frequency response as `airship bode --json` prints it (without `files`).
pub fn bode_json(d: &BodeData, speed: f64, input: &str, output: &str) -> Value {
    json!({
        "speed_m_s": speed,
        "input": input, "output": output,
        "units": d.unit,
        "frequency_rad_s": d.freqs, "magnitude_db": d.magnitude_db, "phase_deg": d.phase_deg,
        "trim_extra_unknowns": extra_names(&d.extra),
        "trim_aids": crate::commands::flight::trim_json(&d.lm.trim)["trim_aids"].clone(),
    })
}

pub fn bode_cmd(
    m: &Model,
    speed_arg: &SpeedArg,
    input: &str,
    output: &str,
    w: (f64, f64, usize),
    out: Option<&Path>,
    as_json: bool,
) -> Result<(), Failure> {
    let speed = speed_arg.m_s;
    let freqs = linear::log_grid(w.0, w.1, w.2);
    let d = bode_data(m, speed, &speed_arg.label(), input, output, freqs)?;
    let (freqs, mag, ph, unit, lm) = (&d.freqs, &d.magnitude_db, &d.phase_deg, &d.unit, &d.lm);
    let files = match out {
        Some(dir) => {
            let mut set = OutputSet::begin(dir)?;
            let line = |y: Vec<f64>| Series {
                label: format!("{output}/{input}"),
                x: freqs.clone(),
                y,
                markers: false,
            };
            let fig = Figure {
                title: format!(
                    "{} {output}/{input} frequency response at {} (form of Li & Nahon Figs. 17-18)",
                    m.spec().name,
                    speed_arg.label()
                ),
                xlabel: "frequency (rad/s)".into(),
                panels: vec![
                    Panel {
                        ylabel: format!("|{output}/{input}| (dB re 1 {unit})"),
                        series: vec![line(mag.clone())],
                        log_x: true,
                    },
                    Panel {
                        ylabel: "phase (deg)".into(),
                        series: vec![line(ph.clone())],
                        log_x: true,
                    },
                ],
            };
            write_figure(&mut set, "bode", &fig)?;
            set.commit()?
        }
        None => Vec::new(),
    };
    let mut v = bode_json(&d, speed, input, output);
    v["files"] = files_json(&files);
    add_air(&mut v, m);
    if !as_json {
        crate::output::out(&air_line(m));
    }
    emit(as_json, &v, || {
        let aids = crate::commands::flight::aid_summary(&lm.trim)
            .map(|a| format!("trim aids: {a}\n"))
            .unwrap_or_default();
        let mut s = aids
            + &format!(
                "Frequency response {output}/{input} at {} ({unit})\n{:>14} {:>12} {:>12}\n",
                speed_arg.label(),
                "rad/s",
                "dB",
                "deg"
            );
        let step = (freqs.len() / 25).max(1);
        for k in (0..freqs.len()).step_by(step) {
            s += &format!("{:14.5} {:12.4} {:12.3}\n", freqs[k], mag[k], ph[k]);
        }
        s += &wrote(&files);
        s
    });
    Ok(())
}
