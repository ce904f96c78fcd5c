//! Stability modes across speed (Sec. VI.C.2): trim, linearise and eigen-analyse A_long and A_lat
//! at each speed; name the modes from their eigenvectors at the highest speed and follow each one
//! continuously to the others by eigenvector similarity, not by sort order.

use crate::linear::{self, LinearModel, Mat4};
use crate::model::Model;
use crate::trim::{self, TrimResult, TrimVar};
use nalgebra::{Complex, DMatrix, DVector};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Block {
    Longitudinal,
    Lateral,
}

impl Block {
    pub fn states(&self) -> [&'static str; 4] {
        match self {
            Block::Longitudinal => ["u", "w", "q", "theta"],
            Block::Lateral => ["v", "p", "r", "phi"],
        }
    }
    /// Nondimensionalising divisor kinds of the paper (Sec. VI.C.2): 0 = velocity (/u_e),
    /// 1 = rate (/(u_e / V^(1/3))), 2 = angle (unchanged).
    fn kinds(&self) -> [u8; 4] {
        match self {
            Block::Longitudinal => [0, 0, 1, 2],
            Block::Lateral => [0, 1, 1, 2],
        }
    }
    pub fn name(&self) -> &'static str {
        match self {
            Block::Longitudinal => "longitudinal",
            Block::Lateral => "lateral",
        }
    }
}

pub const LONG_NAMES: [&str; 3] = [
    "surge subsidence",
    "heave-pitch subsidence",
    "pitch-incidence oscillation",
];
pub const LAT_NAMES: [&str; 3] = [
    "sideslip-yaw subsidence",
    "yaw-roll subsidence",
    "roll oscillation",
];

/// Reference state (index in the block) a mode's eigenvector is scaled to 1 by.
fn reference_of(name: &str) -> usize {
    match name {
        "surge subsidence" => 0,
        "heave-pitch subsidence" => 1,
        "pitch-incidence oscillation" => 2,
        "sideslip-yaw subsidence" => 0,
        "yaw-roll subsidence" => 2,
        _ => 3, // roll oscillation: phi
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    pub name: &'static str,
    pub block: Block,
    pub eigenvalue: Complex<f64>,
    pub natural_frequency_rad_s: f64,
    pub damping_ratio: f64,
    /// -1/Re(lambda) (s); infinite for a neutral mode.
    pub time_constant_s: f64,
    /// Nondimensional eigenvector (block state order), scaled so `reference_state` is 1.
    pub eigenvector: [Complex<f64>; 4],
    pub reference_state: &'static str,
    /// Similarity |a^H b| of this mode's unit nondimensional eigenvector with the same mode's at
    /// the neighbouring speed it was followed from (1 at the speed where the block was named).
    pub continuity: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct SpeedModes {
    pub speed_m_s: f64,
    pub trim: TrimResult,
    /// Unknowns the trim had to add to the plain level trim (see [`trim::level_with_fallback`]).
    pub trim_extra_unknowns: Vec<TrimVar>,
    pub linear: LinearModel,
    /// Eq. (31) coupling measures (see [`LinearModel::coupling`]).
    pub coupling: (f64, f64),
    pub modes: Vec<Mode>,
}

/// One tracked eigenvalue of a block.
#[derive(Clone)]
struct Slot {
    lambda: Complex<f64>,
    /// Unit nondimensional eigenvector.
    v: DVector<Complex<f64>>,
    name: &'static str,
    continuity: f64,
}

fn nondim(
    v: &DVector<Complex<f64>>,
    kinds: [u8; 4],
    u_ref: f64,
    l_ref: f64,
) -> DVector<Complex<f64>> {
    let w = DVector::from_iterator(
        4,
        (0..4).map(|i| match kinds[i] {
            0 => v[i] / u_ref,
            1 => v[i] / (u_ref / l_ref),
            _ => v[i],
        }),
    );
    let n = w.norm();
    w / Complex::new(n, 0.0)
}

fn similarity(a: &DVector<Complex<f64>>, b: &DVector<Complex<f64>>) -> f64 {
    a.dotc(b).norm()
}

/// Name the four eigenvalues of a block from their eigenvectors: a complex pair is the block's
/// oscillation; of the real ones, the one most dominated by the first state (u or v) is the first
/// subsidence, the other the second. Without a complex pair, the two with the largest angle
/// components are the "oscillation" pair.
fn name_slots(block: Block, slots: &mut [Slot]) {
    let names = match block {
        Block::Longitudinal => LONG_NAMES,
        Block::Lateral => LAT_NAMES,
    };
    let scale = slots
        .iter()
        .map(|s| s.lambda.norm())
        .fold(0.0, f64::max)
        .max(1e-12);
    let mut osc: Vec<usize> = (0..4)
        .filter(|&i| slots[i].lambda.im.abs() > 1e-9 * scale)
        .collect();
    if osc.len() != 2 {
        let mut idx: Vec<usize> = (0..4).collect();
        let ang = |i: usize| slots[i].v[3].norm() + slots[i].v[2].norm();
        idx.sort_by(|&a, &b| ang(b).total_cmp(&ang(a)));
        osc = idx[..2].to_vec();
    }
    let mut rest: Vec<usize> = (0..4).filter(|i| !osc.contains(i)).collect();
    rest.sort_by(|&a, &b| slots[b].v[0].norm().total_cmp(&slots[a].v[0].norm()));
    slots[rest[0]].name = names[0];
    slots[rest[1]].name = names[1];
    for i in osc {
        slots[i].name = names[2];
    }
}

/// Eigenpairs of a block at one speed, as slots matched to the previous speed's slots.
fn track(a: &Mat4, block: Block, u_ref: f64, l_ref: f64, prev: Option<&[Slot]>) -> Vec<Slot> {
    let ad = DMatrix::from_fn(4, 4, |i, j| a[(i, j)]);
    let pairs = linear::eigen_bases(&ad);
    let kinds = block.kinds();
    let Some(prev) = prev else {
        let mut slots: Vec<Slot> = pairs
            .iter()
            .map(|(l, b)| Slot {
                lambda: *l,
                v: nondim(&b[0], kinds, u_ref, l_ref),
                name: "",
                continuity: 1.0,
            })
            .collect();
        name_slots(block, &mut slots);
        return slots;
    };
    // A vector for previous slot i inside new eigenspace j: the projection of the previous
    // (dimensional) vector onto the basis; for a simple eigenvalue that is its eigenvector.
    let bases: Vec<Vec<DVector<Complex<f64>>>> = pairs
        .iter()
        .map(|(_, b)| b.iter().map(|v| nondim(v, kinds, u_ref, l_ref)).collect())
        .collect();
    let candidate = |i: usize, j: usize| -> DVector<Complex<f64>> {
        let b = &bases[j];
        if b.len() == 1 {
            return b[0].clone();
        }
        let mut p = DVector::<Complex<f64>>::zeros(4);
        for e in b {
            p += e * e.dotc(&prev[i].v);
        }
        let n = p.norm();
        if n < 1e-12 {
            b[0].clone()
        } else {
            p / Complex::new(n, 0.0)
        }
    };
    let scale = pairs
        .iter()
        .map(|p| p.0.norm())
        .chain(prev.iter().map(|s| s.lambda.norm()))
        .fold(0.0, f64::max)
        .max(1e-9);
    let score = |i: usize, j: usize| {
        similarity(&prev[i].v, &candidate(i, j)) - (prev[i].lambda - pairs[j].0).norm() / scale
    };
    let mut best = (f64::NEG_INFINITY, [0usize; 4]);
    for p in permutations4() {
        // Each new eigenvalue once (a repeated eigenvalue appears twice in `pairs` already).
        let s: f64 = (0..4).map(|i| score(i, p[i])).sum();
        if s > best.0 {
            best = (s, p);
        }
    }
    (0..4)
        .map(|i| {
            let j = best.1[i];
            let v = candidate(i, j);
            Slot {
                lambda: pairs[j].0,
                continuity: similarity(&prev[i].v, &v),
                v,
                name: prev[i].name,
            }
        })
        .collect()
}

fn permutations4() -> Vec<[usize; 4]> {
    let mut out = Vec::with_capacity(24);
    for a in 0..4 {
        for b in 0..4 {
            for c in 0..4 {
                for d in 0..4 {
                    if a != b && a != c && a != d && b != c && b != d && c != d {
                        out.push([a, b, c, d]);
                    }
                }
            }
        }
    }
    out
}

fn to_modes(block: Block, slots: &[Slot]) -> Vec<Mode> {
    let scale = slots
        .iter()
        .map(|s| s.lambda.norm())
        .fold(0.0, f64::max)
        .max(1e-12);
    slots
        .iter()
        .filter(|s| {
            // One member of a complex pair (sigma + j omega), unless the pair joins two differently
            // named modes (an eigenvalue collision): then both are reported under their names.
            s.lambda.im >= -1e-9 * scale
                || !slots.iter().any(|o| {
                    o.name == s.name && (o.lambda - s.lambda.conj()).norm() <= 1e-7 * scale
                })
        })
        .map(|s| {
            let mut r = reference_of(s.name);
            let vmax = s.v.iter().map(|c| c.norm()).fold(0.0, f64::max);
            if s.v[r].norm() < 1e-6 * vmax {
                r = (0..4)
                    .max_by(|&a, &b| s.v[a].norm().total_cmp(&s.v[b].norm()))
                    .unwrap();
            }
            let k = s.v[r];
            let (wn, zeta) = linear::frequency_damping(s.lambda);
            Mode {
                name: s.name,
                block,
                eigenvalue: s.lambda,
                natural_frequency_rad_s: wn,
                damping_ratio: zeta,
                time_constant_s: linear::time_constant(s.lambda),
                eigenvector: [s.v[0] / k, s.v[1] / k, s.v[2] / k, s.v[3] / k],
                reference_state: block.states()[r],
                continuity: s.continuity,
            }
        })
        .collect()
}

#[derive(Debug, Clone, PartialEq)]
pub struct SweepError {
    pub speed_m_s: f64,
    pub message: String,
}

impl std::fmt::Display for SweepError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "at {} m/s: {}", self.speed_m_s, self.message)
    }
}

impl std::error::Error for SweepError {}

/// A sweep that went on past the speeds it could not trim.
#[derive(Debug, Clone)]
pub struct PartialSweep {
    /// The speeds that were trimmed and analysed, ascending.
    pub speeds: Vec<SpeedModes>,
    /// The speeds that could not be trimmed, ascending, with why.
    pub untrimmed: Vec<SweepError>,
}

/// As [`sweep`], but a speed that cannot be trimmed is reported in `untrimmed` and the others are
/// analysed; modes are named and followed across the speeds that were trimmed.
pub fn sweep_partial(m: &Model, speeds: &[f64]) -> PartialSweep {
    let mut sorted: Vec<f64> = speeds.to_vec();
    sorted.sort_by(f64::total_cmp);
    sorted.dedup();
    let mut trims = Vec::with_capacity(sorted.len());
    let mut untrimmed = Vec::new();
    let mut prev_trim: Option<TrimResult> = None;
    for &v in &sorted {
        let start = prev_trim.as_ref().filter(|p| {
            v >= trim::HOVER_SPEED_M_S && p.state.velocity_m_s.norm() >= trim::HOVER_SPEED_M_S
        });
        match trim::level_with_fallback(m, v, start) {
            Ok((tr, extra)) => {
                prev_trim = Some(tr.clone());
                trims.push((v, tr, extra));
            }
            Err(e) => untrimmed.push(SweepError {
                speed_m_s: v,
                message: e.to_string(),
            }),
        }
    }
    PartialSweep {
        speeds: analyse(m, trims),
        untrimmed,
    }
}

/// Trim, linearise and analyse at each speed (m/s, any order). Results in ascending speed.
/// Below 1 m/s the velocity scale of the nondimensionalisation is 1 m/s (u_e = 0 would divide by 0).
///
/// Each block is named at the lowest speed of at least 1 m/s where it has exactly one complex pair
/// (the structure the paper describes), or else at the highest speed, and followed from there to
/// higher and lower speeds.
pub fn sweep(m: &Model, speeds: &[f64]) -> Result<Vec<SpeedModes>, SweepError> {
    let r = sweep_partial(m, speeds);
    match r.untrimmed.into_iter().next() {
        Some(e) => Err(e),
        None => Ok(r.speeds),
    }
}

/// Linearise and analyse trimmed points (ascending speed), naming and following the modes.
fn analyse(m: &Model, trims: Vec<(f64, TrimResult, Vec<trim::TrimVar>)>) -> Vec<SpeedModes> {
    if trims.is_empty() {
        return Vec::new();
    }
    let l_ref = m.reference_length_m();
    let sorted: Vec<f64> = trims.iter().map(|t| t.0).collect();
    let lms: Vec<_> = trims
        .iter()
        .map(|t| linear::linearize(m, &t.1, linear::RELATIVE_STEP))
        .collect();
    let extras: Vec<_> = trims.into_iter().map(|t| t.2).collect();
    let n = sorted.len();
    let mut per_block: Vec<Vec<Vec<Slot>>> = Vec::new();
    for block in [Block::Longitudinal, Block::Lateral] {
        let a_of = |k: usize| {
            if block == Block::Longitudinal {
                lms[k].a_long()
            } else {
                lms[k].a_lat()
            }
        };
        let u_ref = |k: usize| sorted[k].max(1.0);
        let complex_pairs = |k: usize| {
            let a = a_of(k);
            let ev = DMatrix::from_fn(4, 4, |i, j| a[(i, j)]).complex_eigenvalues();
            let sc = ev.iter().map(|l| l.norm()).fold(0.0, f64::max).max(1e-12);
            ev.iter().filter(|l| l.im > 1e-9 * sc).count()
        };
        let r = (0..n)
            .find(|&k| sorted[k] >= 1.0 && complex_pairs(k) == 1)
            .unwrap_or(n - 1);
        let mut slots: Vec<Option<Vec<Slot>>> = vec![None; n];
        slots[r] = Some(track(&a_of(r), block, u_ref(r), l_ref, None));
        for k in r + 1..n {
            slots[k] = Some(track(
                &a_of(k),
                block,
                u_ref(k),
                l_ref,
                slots[k - 1].as_deref(),
            ));
        }
        for k in (0..r).rev() {
            slots[k] = Some(track(
                &a_of(k),
                block,
                u_ref(k),
                l_ref,
                slots[k + 1].as_deref(),
            ));
        }
        per_block.push(slots.into_iter().map(|s| s.expect("tracked")).collect());
    }
    (0..n)
        .map(|k| {
            let mut modes = to_modes(Block::Longitudinal, &per_block[0][k]);
            modes.extend(to_modes(Block::Lateral, &per_block[1][k]));
            SpeedModes {
                speed_m_s: sorted[k],
                coupling: lms[k].coupling(),
                trim: lms[k].trim.clone(),
                trim_extra_unknowns: extras[k].clone(),
                linear: lms[k].clone(),
                modes,
            }
        })
        .collect()
}
