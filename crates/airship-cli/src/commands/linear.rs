//! `linearize`, `modes`, `bode`: the linear model, its modes across speed, frequency response.

use crate::error::Failure;
use crate::files::OutputSet;
use crate::input::InputError;
use crate::output::{emit, files_json, matrix_json, wrote};
use crate::plot::{write_figure, Figure, Panel, Series};
use crate::units::SpeedArg;
use airship_core::linear::{self, LinearModel, INPUTS, INPUT_UNITS, STATES, STATE_UNITS};
use airship_core::modes::{self, Mode, SpeedModes};
use airship_core::trim;
use airship_core::Model;
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::Path;

fn linear_at(m: &Model, speed: f64) -> Result<(LinearModel, Vec<trim::TrimVar>), InputError> {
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

fn linear_json(lm: &LinearModel, speed: f64, extra: &[trim::TrimVar]) -> Value {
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
    let r = sweep.speeds;
    if r.is_empty() {
        return Err(Failure::Input(
            "mode sweep: no speed of the sweep could be trimmed (each is reported above); nothing written".into(),
        ));
    }
    for sp in &r {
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
            mode_plots(&mut set, m, &r)?;
            set.commit()?
        }
        None => Vec::new(),
    };
    let v = json!({
        "vehicle": m.spec.name,
        "nondimensionalisation": "u, v, w / u_e; p, q, r / (u_e / V^(1/3)); angles unchanged; u_e taken as 1 m/s below 1 m/s",
        "speeds": r.iter().map(|s| json!({
            "speed_m_s": s.speed_m_s,
            "trim_extra_unknowns": extra_names(&s.trim_extra_unknowns),
            "trim_aids": crate::commands::flight::trim_json(&s.trim)["trim_aids"].clone(),
            "block_coupling": [s.coupling.0, s.coupling.1],
            "modes": s.modes.iter().map(mode_json).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "untrimmed": sweep.untrimmed.iter().map(|e| json!({"speed_m_s": e.speed_m_s, "reason": e.message})).collect::<Vec<_>>(),
        "files": files_json(&files),
    });
    emit(as_json, &v, || {
        let mut s = format!(
            "Modes of {} (eigenvalue, natural frequency, damping ratio)\n",
            m.spec.name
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
                    "  {:12} {:30} {:>11.5} {:>+11.5}j  wn {:8.5} rad/s  zeta {:7.4}\n",
                    md.block.name(),
                    md.name,
                    md.eigenvalue.re,
                    md.eigenvalue.im,
                    md.natural_frequency_rad_s,
                    md.damping_ratio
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

/// Figs. 19 and 21 (real eigenvalues vs speed; frequency and damping of the oscillations) and
/// Fig. 20 (Argand diagrams of the eigenvectors at the highest speed).
fn mode_plots(set: &mut OutputSet, m: &Model, r: &[SpeedModes]) -> Result<(), Failure> {
    for (block, names, fig) in [
        (modes::Block::Longitudinal, modes::LONG_NAMES, "19"),
        (modes::Block::Lateral, modes::LAT_NAMES, "21"),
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
        let panels = vec![
            Panel {
                ylabel: "real eigenvalue (1/s)".into(),
                series: vec![
                    pick(names[0], &|m| m.eigenvalue.re),
                    pick(names[1], &|m| m.eigenvalue.re),
                ],
                log_x: false,
            },
            Panel {
                ylabel: "natural frequency (rad/s)".into(),
                series: vec![pick(names[2], &|m| m.natural_frequency_rad_s)],
                log_x: false,
            },
            Panel {
                ylabel: "damping ratio".into(),
                series: vec![pick(names[2], &|m| m.damping_ratio)],
                log_x: false,
            },
        ];
        let f = Figure {
            title: format!(
                "{} {} modes vs speed (form of Li & Nahon Fig. {fig})",
                m.spec.name,
                block.name()
            ),
            xlabel: "speed (m/s)".into(),
            panels,
        };
        write_figure(set, &format!("modes_{}", block.name()), &f)?;
    }
    if let Some(top) = r.last() {
        let mut panels = Vec::new();
        for md in &top.modes {
            let states = md.block.states();
            let series = states
                .iter()
                .zip(md.eigenvector.iter())
                .map(|(s, c)| Series {
                    label: s.to_string(),
                    x: vec![0.0, c.re],
                    y: vec![0.0, c.im],
                    markers: false,
                })
                .collect();
            panels.push(Panel {
                ylabel: format!("{} (Im)", md.name),
                series,
                log_x: false,
            });
        }
        let f = Figure {
            title: format!(
                "Eigenvectors at {} m/s, nondimensional (form of Li & Nahon Fig. 20)",
                top.speed_m_s
            ),
            xlabel: "real part".into(),
            panels,
        };
        write_figure(set, "eigenvectors", &f)?;
    }
    Ok(())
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
    let (i, o) = (input_index(input)?, state_index(output)?);
    let (lm, extra) = linear_at(m, speed)?;
    let freqs = linear::log_grid(w.0, w.1, w.2);
    let (mag, ph) = linear::bode(&lm, i, o, &freqs);
    if mag.iter().all(|x| *x == f64::NEG_INFINITY) {
        return Err(Failure::Input(format!(
            "bode: {input} has no effect on {output} at {} (the transfer function is zero at every frequency); nothing written",
            speed_arg.label()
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
    let unit = format!("{} per {}", STATE_UNITS[o], INPUT_UNITS[i]);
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
                    m.spec.name,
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
    let v = json!({
        "speed_m_s": speed,
        "input": input, "output": output,
        "units": unit,
        "frequency_rad_s": freqs, "magnitude_db": mag, "phase_deg": ph,
        "trim_extra_unknowns": extra_names(&extra),
        "trim_aids": crate::commands::flight::trim_json(&lm.trim)["trim_aids"].clone(),
        "files": files_json(&files),
    });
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
