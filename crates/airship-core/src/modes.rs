//! Stability modes across speed (Sec. VI.C.2): trim, linearise and eigen-analyse A_long and A_lat
//! at each speed, and name every eigenvalue from that speed's own eigenvalue and eigenvector.
//!
//! # Naming
//!
//! A name is "`<family> <kind>`", from one speed's 4x4 block alone, so the same speed gets the same
//! names whatever other speeds are in the sweep.
//!
//! - **Families** (the paper's Sec. VI.C names): longitudinal `surge`, `heave-pitch`,
//!   `pitch-incidence`; lateral `sideslip-yaw`, `yaw-roll`, `roll`. Each has signature components
//!   of the nondimensional eigenvector (u, v, w / u_e; p, q, r / (u_e / V^(1/3)); angles as they
//!   are): surge u, heave-pitch w, pitch-incidence q and theta; sideslip-yaw v, yaw-roll r, roll p
//!   and phi. A root's share of a component is its magnitude over the eigenvector's largest.
//!   1. The pendulum family (pitch-incidence, roll) is the complex pair with the largest
//!      rate + angle share, unless that pair's largest component is a translation or yaw state
//!      (u, w; v, r) and the block has two real roots: then those two real roots are the
//!      (overdamped) pendulum. Without a complex pair, the two real roots left by step 3.
//!   2. Any other complex pair (the block has two, or its one pair was not the pendulum) is the
//!      first or second family, whichever signature component is the larger share.
//!   3. The first and second families still free go to the real roots that maximise the summed
//!      share of their signature components (u and w; v and r); the real roots left over are the
//!      pendulum.
//!
//!   So the paper's structure (a pendulum pair, and two real roots dominated by u and w, or by v
//!   and r) gets the paper's names, and a family that has merged into another is absent.
//! - **Kind**, from the eigenvalue: a complex pair is an `oscillation`; a real root is a
//!   `subsidence` unless it is unstable, then a `divergence`. A real root is never an oscillation
//!   and a pair never a subsidence. A neutral real root (at hover) keeps the name `subsidence`.
//! - **Stability** ([`Stability`]): neutral when |Re(lambda)| <= [`NEUTRAL_TOLERANCE_1_S`], else
//!   stable (Re < 0) or unstable (Re > 0).
//! - A repeated eigenvalue with a 2-D eigenspace is given the orthonormal basis of its eigenspace
//!   nearest the state axes, each vector the one most along a single state. Each block has one at
//!   hover (free u and w, or v and r), split by the linearisation's noise: real neutral roots
//!   within [`NEUTRAL_TOLERANCE_1_S`] of each other count as one repeated eigenvalue.
//!
//! `continuity` is the similarity of a mode's eigenvector with the same-named mode's eigenspace at
//! the previous (lower) speed of the sweep (else the same family's, when the name's kind changed);
//! 1 when there is neither (the sweep's first speed, or a family absent at the previous speed). It reports how smoothly a mode changes; it does not name it.

use crate::linear::{self, LinearError, LinearModel, Mat4};
use crate::model::Model;
use crate::trim::{self, TrimError, TrimResult, TrimVar};
use nalgebra::{Complex, DMatrix, DVector};

/// One of the two 4x4 blocks of A that Eq. (31) decouples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Block {
    /// States u, w, q, theta (A's rows and columns 0..4).
    Longitudinal,
    /// States v, p, r, phi (A's rows and columns 4..8).
    Lateral,
}

impl Block {
    /// The block's state names, in A's order.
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
    /// "longitudinal" or "lateral".
    pub fn name(&self) -> &'static str {
        match self {
            Block::Longitudinal => "longitudinal",
            Block::Lateral => "lateral",
        }
    }
}

/// The paper's names for the normal structure (two real roots and one pendulum pair per block).
/// Longitudinal block, in [`LONG_FAMILIES`] order.
pub const LONG_NAMES: [&str; 3] = [
    "surge subsidence",
    "heave-pitch subsidence",
    "pitch-incidence oscillation",
];
/// The lateral counterpart of [`LONG_NAMES`].
pub const LAT_NAMES: [&str; 3] = [
    "sideslip-yaw subsidence",
    "yaw-roll subsidence",
    "roll oscillation",
];
/// Mode families of each block, the pendulum family last.
pub const LONG_FAMILIES: [&str; 3] = ["surge", "heave-pitch", "pitch-incidence"];
/// The lateral mode families, the pendulum (roll) last.
pub const LAT_FAMILIES: [&str; 3] = ["sideslip-yaw", "yaw-roll", "roll"];

/// Every name a mode can have: [family][kind], kinds subsidence, divergence, oscillation.
const LONG_ALL: [[&str; 3]; 3] = [
    ["surge subsidence", "surge divergence", "surge oscillation"],
    [
        "heave-pitch subsidence",
        "heave-pitch divergence",
        "heave-pitch oscillation",
    ],
    [
        "pitch-incidence subsidence",
        "pitch-incidence divergence",
        "pitch-incidence oscillation",
    ],
];
const LAT_ALL: [[&str; 3]; 3] = [
    [
        "sideslip-yaw subsidence",
        "sideslip-yaw divergence",
        "sideslip-yaw oscillation",
    ],
    [
        "yaw-roll subsidence",
        "yaw-roll divergence",
        "yaw-roll oscillation",
    ],
    ["roll subsidence", "roll divergence", "roll oscillation"],
];

impl Block {
    /// The block's families, the pendulum family last.
    pub fn families(&self) -> [&'static str; 3] {
        match self {
            Block::Longitudinal => LONG_FAMILIES,
            Block::Lateral => LAT_FAMILIES,
        }
    }
    /// Signature components (block state indices) of each family; the pendulum has two.
    fn signature(&self) -> [&'static [usize]; 3] {
        match self {
            Block::Longitudinal => [&[0], &[1], &[2, 3]],
            Block::Lateral => [&[0], &[2], &[1, 3]],
        }
    }
    /// Reference state (block index) each family's eigenvector is scaled to 1 by: u, w, q; v, r,
    /// phi (the paper's Fig. 20 convention as before).
    fn reference(&self, family: usize) -> usize {
        match (self, family) {
            (Block::Longitudinal, f) => [0, 1, 2][f],
            (Block::Lateral, f) => [0, 2, 3][f],
        }
    }
}

/// |Re(lambda)| (1/s) at or below which a mode is neutral. The finite-difference linearisation
/// (steps of `linear::RELATIVE_STEP` = 1e-5 of each variable's scale) leaves residues of about
/// K h on terms like K x|x| that have zero derivative: 1.04e-6 1/s measured at hover for the
/// Skyship-500 (its stalled fins), so 1e-5 is ten times above that noise. It is a time constant of
/// 1e5 s (over a day), 145 times below the slowest physical root seen at 1 m/s (the Skyship-500's
/// surge, -1.45e-3 1/s); only speeds below about 0.01 m/s, where the drag really is that small,
/// come out neutral. The same figure as the zero-speed validation check.
pub const NEUTRAL_TOLERANCE_1_S: f64 = 1e-5;

/// A mode's stability from its eigenvalue's real part ([`Stability::of`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Stability {
    /// Re(lambda) < -[`NEUTRAL_TOLERANCE_1_S`]: the mode decays.
    Stable,
    /// |Re(lambda)| <= [`NEUTRAL_TOLERANCE_1_S`]: neither decays nor grows measurably.
    Neutral,
    /// Re(lambda) > [`NEUTRAL_TOLERANCE_1_S`]: the mode grows.
    Unstable,
}

impl Stability {
    /// From an eigenvalue's real part with [`NEUTRAL_TOLERANCE_1_S`].
    pub fn of(lambda: Complex<f64>) -> Stability {
        if lambda.re.abs() <= NEUTRAL_TOLERANCE_1_S {
            Stability::Neutral
        } else if lambda.re < 0.0 {
            Stability::Stable
        } else {
            Stability::Unstable
        }
    }
    /// "stable", "neutral" or "unstable".
    pub fn name(&self) -> &'static str {
        match self {
            Stability::Stable => "stable",
            Stability::Neutral => "neutral",
            Stability::Unstable => "unstable",
        }
    }
}

/// One named mode of a block at one speed: a real root or a complex pair of A_long or A_lat.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// "`<family> <kind>`", e.g. "surge subsidence", "roll oscillation", "yaw-roll divergence".
    pub name: &'static str,
    /// The mode family (one of [`Block::families`]).
    pub family: &'static str,
    /// Stable, neutral or unstable, from Re(lambda).
    pub stability: Stability,
    /// The block (longitudinal or lateral) whose eigenvalue this is.
    pub block: Block,
    /// For a complex pair, the member with Im > 0.
    pub eigenvalue: Complex<f64>,
    /// |lambda| (rad/s); for a real root its rate |Re lambda|.
    pub natural_frequency_rad_s: f64,
    /// -Re(lambda)/|lambda|: in (-1, 1) for a pair, 1 for a stable and -1 for an unstable real
    /// root, 0 at lambda = 0.
    pub damping_ratio: f64,
    /// -1/Re(lambda) (s); infinite for a neutral mode.
    pub time_constant_s: f64,
    /// Nondimensional eigenvector (block state order), scaled so `reference_state` is 1.
    pub eigenvector: [Complex<f64>; 4],
    /// The state (one of [`Block::states`]) whose eigenvector component is scaled to 1: the
    /// family's reference (u, w, q; v, r, phi), or the largest component if that one is zero.
    pub reference_state: &'static str,
    /// Similarity (norm of the projection of the unit nondimensional eigenvector) with the
    /// eigenspace of the same-named mode at the previous speed of the sweep, or of the same family
    /// when no mode there has this name; 1 at the first speed (see the module docs).
    pub continuity: f64,
}

/// The linear analysis at one speed of a sweep: its level trim, linear model and named modes.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedModes {
    /// Requested airspeed of the level trim (m/s).
    pub speed_m_s: f64,
    /// The level trim (with any fallback unknowns) the model is linearised about.
    pub trim: TrimResult,
    /// Unknowns the trim had to add to the plain level trim (see [`trim::level_with_fallback`]).
    pub trim_extra_unknowns: Vec<TrimVar>,
    /// The linear model (Eq. 28) about `trim`.
    pub linear: LinearModel,
    /// Eq. (31) coupling measures (see [`LinearModel::coupling`]).
    pub coupling: (f64, f64),
    /// Longitudinal then lateral, each ordered by family (as [`block_modes`]).
    pub modes: Vec<Mode>,
}

/// One eigenvalue of a block with its unit nondimensional eigenvector and eigenspace.
#[derive(Clone)]
struct Root {
    lambda: Complex<f64>,
    v: DVector<Complex<f64>>,
    /// Orthonormal basis of the eigenspace (one vector for a simple eigenvalue).
    space: Vec<DVector<Complex<f64>>>,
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
    unit(w)
}

fn unit(w: DVector<Complex<f64>>) -> DVector<Complex<f64>> {
    let n = w.norm();
    if n > 0.0 {
        w / Complex::new(n, 0.0)
    } else {
        w
    }
}

/// Norm of the projection of unit `v` onto the orthonormal basis `space`.
fn projection(v: &DVector<Complex<f64>>, space: &[DVector<Complex<f64>>]) -> f64 {
    space
        .iter()
        .map(|e| e.dotc(v).norm_sqr())
        .sum::<f64>()
        .sqrt()
}

/// Orthonormal basis of span(basis) whose vectors lie nearest the state axes: the axis with the
/// largest projection first, then Gram-Schmidt on the next largest.
fn axis_aligned(given: &[DVector<Complex<f64>>]) -> Vec<DVector<Complex<f64>>> {
    // Orthonormalise first (nondimensionalising does not keep a basis orthogonal).
    let mut basis: Vec<DVector<Complex<f64>>> = Vec::with_capacity(given.len());
    for g in given {
        let mut p = g.clone();
        for o in &basis {
            let c = o.dotc(&p);
            p -= o * c;
        }
        let n = p.norm();
        if n < 1e-9 {
            return given.to_vec();
        }
        basis.push(p / Complex::new(n, 0.0));
    }
    let basis = &basis;
    let k = basis.len();
    let mut out: Vec<DVector<Complex<f64>>> = Vec::with_capacity(k);
    let mut used = [false; 4];
    while out.len() < k {
        let mut best: Option<(f64, usize, DVector<Complex<f64>>)> = None;
        for (j, done) in used.iter().enumerate() {
            if *done {
                continue;
            }
            let mut p = DVector::<Complex<f64>>::zeros(4);
            for e in basis {
                p += e * e[j].conj();
            }
            for o in &out {
                let c = o.dotc(&p);
                p -= o * c;
            }
            let n = p.norm();
            if best.as_ref().is_none_or(|b| n > b.0 + 1e-12) {
                best = Some((n, j, p));
            }
        }
        let (n, j, p) = best.expect("an axis left");
        used[j] = true;
        if n < 1e-9 {
            // Rounding: fall back to the basis as given.
            return basis.clone();
        }
        out.push(p / Complex::new(n, 0.0));
    }
    out
}

/// The eigenvalues of a block with unit nondimensional eigenvectors. The k copies of a repeated
/// eigenvalue share its k-dimensional eigenspace, given as its axis-aligned basis, one vector each.
/// Real neutral roots within [`NEUTRAL_TOLERANCE_1_S`] of each other (the double zero of each block
/// at hover, split by the linearisation's noise) are one repeated eigenvalue: their eigenspace is
/// spanned by the k smallest right singular vectors of A - lambda I.
fn roots(a: &Mat4, block: Block, u_ref: f64, l_ref: f64) -> Result<Vec<Root>, LinearError> {
    let ad = DMatrix::from_fn(4, 4, |i, j| a[(i, j)]);
    let pairs = linear::eigen_bases(&ad)?;
    let kinds = block.kinds();
    let tol = 1e-7 * ad.norm().max(1e-12);
    let scale = pairs
        .iter()
        .map(|p| p.0.norm())
        .fold(0.0, f64::max)
        .max(1e-12);
    let neutral_real =
        |l: Complex<f64>| !is_complex(l, scale) && l.re.abs() <= NEUTRAL_TOLERANCE_1_S;
    let same = |x: Complex<f64>, y: Complex<f64>| {
        (x - y).norm() <= tol
            || (neutral_real(x) && neutral_real(y) && (x - y).norm() <= NEUTRAL_TOLERANCE_1_S)
    };
    let mut out: Vec<Root> = Vec::with_capacity(4);
    for (i, (l, b)) in pairs.iter().enumerate() {
        let group: Vec<usize> = (0..pairs.len()).filter(|&j| same(pairs[j].0, *l)).collect();
        let basis: Vec<DVector<Complex<f64>>> = if group.len() > b.len() {
            let c = group.iter().map(|&j| pairs[j].0).sum::<Complex<f64>>()
                / Complex::new(group.len() as f64, 0.0);
            let shifted =
                ad.map(|v| Complex::new(v, 0.0)) - DMatrix::<Complex<f64>>::identity(4, 4) * c;
            let svd = shifted.svd(false, true);
            let vt = svd.v_t.expect("v_t");
            let mut idx: Vec<usize> = (0..4).collect();
            idx.sort_by(|&x, &y| svd.singular_values[x].total_cmp(&svd.singular_values[y]));
            idx[..group.len()]
                .iter()
                .map(|&r| vt.row(r).transpose().map(|c| c.conj()))
                .collect()
        } else {
            b.clone()
        };
        let space: Vec<_> = basis
            .iter()
            .map(|v| nondim(v, kinds, u_ref, l_ref))
            .collect();
        let space = if space.len() > 1 {
            axis_aligned(&space)
        } else {
            space
        };
        // Which copy of a repeated eigenvalue this is (0 for a simple one).
        let copy = group.iter().position(|&j| j == i).unwrap_or(0);
        let v = space[copy.min(space.len() - 1)].clone();
        out.push(Root {
            lambda: *l,
            v,
            space,
        });
    }
    Ok(out)
}

/// Magnitudes of a unit vector's components over its largest.
fn shares(v: &DVector<Complex<f64>>) -> [f64; 4] {
    let mx = v.iter().map(|c| c.norm()).fold(0.0, f64::max).max(1e-300);
    let mut s = [0.0; 4];
    for (i, c) in v.iter().enumerate() {
        s[i] = c.norm() / mx;
    }
    s
}

/// Whether an eigenvalue is complex: |Im| above 1e-9 of the block's largest |lambda| (the
/// eigen-solver's rounding; real roots of a real matrix come out with Im = 0 exactly).
fn is_complex(l: Complex<f64>, scale: f64) -> bool {
    l.im.abs() > 1e-9 * scale
}

/// Family index of each root (0, 1: surge / heave-pitch or sideslip-yaw / yaw-roll; 2: the
/// pendulum), see the module docs.
fn families_of(block: Block, rs: &[Root]) -> Vec<usize> {
    let n = rs.len();
    let scale = rs
        .iter()
        .map(|r| r.lambda.norm())
        .fold(0.0, f64::max)
        .max(1e-12);
    // Units: a complex pair (a member and its conjugate) or a real root.
    let mut pairs: Vec<[usize; 2]> = Vec::new();
    let mut reals: Vec<usize> = Vec::new();
    let mut taken = vec![false; n];
    for i in 0..n {
        if taken[i] {
            continue;
        }
        taken[i] = true;
        if !is_complex(rs[i].lambda, scale) {
            reals.push(i);
            continue;
        }
        let conj = rs[i].lambda.conj();
        match (0..n).filter(|&j| !taken[j]).min_by(|&a, &b| {
            (rs[a].lambda - conj)
                .norm()
                .total_cmp(&(rs[b].lambda - conj).norm())
        }) {
            Some(j) => {
                taken[j] = true;
                pairs.push([i, j]);
            }
            None => reals.push(i),
        }
    }
    let [s0, s1, pend] = block.signature();
    let sh: Vec<[f64; 4]> = rs.iter().map(|r| shares(&r.v)).collect();
    let own = |i: usize, f: &[usize]| f.iter().map(|&k| sh[i][k]).fold(0.0, f64::max);
    // Pendulum likeness: rate share + angle share (0..2).
    let pend_sum = |i: usize| pend.iter().map(|&k| sh[i][k]).sum::<f64>();
    let mut fam = vec![2usize; n];
    // The pendulum family: the most pendulum-like pair, unless its largest component is a
    // translation or yaw state and two real roots are there to be the (overdamped) pendulum.
    let pend_pair = pairs
        .iter()
        .copied()
        .max_by(|a, b| pend_sum(a[0]).total_cmp(&pend_sum(b[0])));
    let pair_is_pendulum = pend_pair
        .is_some_and(|p| own(p[0], pend) >= own(p[0], s0).max(own(p[0], s1)) || reals.len() < 2);
    let mut free = [true, true];
    for p in &pairs {
        if pair_is_pendulum && Some(*p) == pend_pair {
            continue;
        }
        // Any other pair: the translation or yaw family it is most dominated by.
        let f = if own(p[0], s0) >= own(p[0], s1) && free[0] || !free[1] {
            0
        } else {
            1
        };
        free[f] = false;
        fam[p[0]] = f;
        fam[p[1]] = f;
    }
    // Real roots: the free families 0 and 1 go to the real roots that maximise the summed share of
    // their signature components; the others are the pendulum.
    let want: Vec<usize> = (0..2).filter(|&f| free[f]).collect();
    let real_slots = if pair_is_pendulum || pend_pair.is_none() {
        want.len().min(reals.len())
    } else {
        // The pendulum takes two real roots.
        want.len().min(reals.len().saturating_sub(2))
    };
    let sig = |f: usize| if f == 0 { s0 } else { s1 };
    let mut best: (f64, Vec<usize>) = (f64::NEG_INFINITY, Vec::new());
    // Ordered choices of `real_slots` distinct real roots for the families in `want`.
    let mut choice = vec![0usize; real_slots];
    loop {
        let distinct = (0..real_slots).all(|a| (0..a).all(|b| choice[a] != choice[b]));
        if distinct {
            let t: f64 = (0..real_slots)
                .map(|k| own(reals[choice[k]], sig(want[k])))
                .sum();
            if t > best.0 + 1e-12 {
                best = (t, choice.clone());
            }
        }
        // Next choice (odometer over 0..reals.len()).
        let mut k = 0;
        while k < real_slots {
            choice[k] += 1;
            if choice[k] < reals.len() {
                break;
            }
            choice[k] = 0;
            k += 1;
        }
        if k == real_slots {
            break;
        }
    }
    for (k, &c) in best.1.iter().enumerate() {
        fam[reals[c]] = want[k];
    }
    fam
}

/// The modes of one 4x4 block (state order [`Block::states`]) from that matrix alone: one mode per
/// real eigenvalue and one per complex pair (the Im > 0 member), named as the module docs say,
/// ordered by family then by descending real part; `continuity` is 1. `u_ref` (m/s) and `l_ref`
/// (m) nondimensionalise the eigenvectors (u_e and V^(1/3)).
pub fn block_modes(
    a: &Mat4,
    block: Block,
    u_ref: f64,
    l_ref: f64,
) -> Result<Vec<Mode>, LinearError> {
    Ok(named(a, block, u_ref, l_ref)?
        .into_iter()
        .map(|(m, _)| m)
        .collect())
}

/// A unit nondimensional eigenspace basis.
type Space = Vec<DVector<Complex<f64>>>;

/// As [`block_modes`], with each mode's eigenspace (unit nondimensional basis).
fn named(
    a: &Mat4,
    block: Block,
    u_ref: f64,
    l_ref: f64,
) -> Result<Vec<(Mode, Space)>, LinearError> {
    let rs = roots(a, block, u_ref, l_ref)?;
    let fam = families_of(block, &rs);
    let scale = rs
        .iter()
        .map(|r| r.lambda.norm())
        .fold(0.0, f64::max)
        .max(1e-12);
    let all = match block {
        Block::Longitudinal => LONG_ALL,
        Block::Lateral => LAT_ALL,
    };
    let mut out: Vec<(usize, Mode, Space)> = rs
        .iter()
        .zip(&fam)
        .filter(|(r, _)| !(is_complex(r.lambda, scale) && r.lambda.im < 0.0))
        .map(|(r, &f)| {
            let stability = Stability::of(r.lambda);
            let kind = if is_complex(r.lambda, scale) {
                2
            } else if stability == Stability::Unstable {
                1
            } else {
                0
            };
            let mut k = block.reference(f);
            let vmax = r.v.iter().map(|c| c.norm()).fold(0.0, f64::max);
            if r.v[k].norm() < 1e-6 * vmax {
                k = (0..4)
                    .max_by(|&a, &b| r.v[a].norm().total_cmp(&r.v[b].norm()))
                    .unwrap();
            }
            let c = r.v[k];
            let (wn, zeta) = linear::frequency_damping(r.lambda);
            let md = Mode {
                name: all[f][kind],
                family: block.families()[f],
                stability,
                block,
                eigenvalue: r.lambda,
                natural_frequency_rad_s: wn,
                damping_ratio: zeta,
                time_constant_s: linear::time_constant(r.lambda),
                eigenvector: [r.v[0] / c, r.v[1] / c, r.v[2] / c, r.v[3] / c],
                reference_state: block.states()[k],
                continuity: 1.0,
            };
            (f, md, r.space.clone())
        })
        .collect();
    out.sort_by(|a, b| {
        a.0.cmp(&b.0)
            .then(b.1.eigenvalue.re.total_cmp(&a.1.eigenvalue.re))
            .then(b.1.eigenvalue.im.total_cmp(&a.1.eigenvalue.im))
    });
    Ok(out.into_iter().map(|(_, m, s)| (m, s)).collect())
}

/// A speed of a sweep that could not be analysed, and why.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct SweepError {
    /// The speed that failed (m/s).
    pub speed_m_s: f64,
    /// Why: the trim failed, or its linear model could not be analysed.
    pub reason: SweepReason,
}

/// Why a speed of a sweep could not be analysed.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum SweepReason {
    /// It could not be trimmed (kept whole: the worst equation, the best point).
    Trim(TrimError),
    /// Its linear model could not be analysed (a non-finite entry).
    Linear(LinearError),
}

impl SweepError {
    /// The reason, as text.
    pub fn message(&self) -> String {
        match &self.reason {
            SweepReason::Trim(e) => e.to_string(),
            SweepReason::Linear(e) => format!("its linear model cannot be analysed: {e}"),
        }
    }
    /// The trim failure, when that is the reason.
    pub fn trim(&self) -> Option<&TrimError> {
        match &self.reason {
            SweepReason::Trim(e) => Some(e),
            SweepReason::Linear(_) => None,
        }
    }
}

impl std::fmt::Display for SweepError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "at {} m/s: {}", self.speed_m_s, self.message())
    }
}

/// No `source`: `Display` prints the reason already (a chain printer would repeat it); the typed
/// reason is the public `reason` field.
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
/// analysed.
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
                reason: SweepReason::Trim(e),
            }),
        }
    }
    let (speeds, unanalysed) = analyse(m, trims);
    untrimmed.extend(unanalysed);
    untrimmed.sort_by(|a, b| a.speed_m_s.total_cmp(&b.speed_m_s));
    PartialSweep { speeds, untrimmed }
}

/// Trim, linearise and analyse at each speed (m/s, any order). Results in ascending speed.
/// Below 1 m/s the velocity scale of the nondimensionalisation is 1 m/s (u_e = 0 would divide by 0).
///
/// Each speed's modes are named from that speed alone (module docs).
pub fn sweep(m: &Model, speeds: &[f64]) -> Result<Vec<SpeedModes>, SweepError> {
    let r = sweep_partial(m, speeds);
    match r.untrimmed.into_iter().next() {
        Some(e) => Err(e),
        None => Ok(r.speeds),
    }
}

/// Linearise and analyse trimmed points (ascending speed): name each speed's modes on their own,
/// then measure each mode's continuity with the previous speed.
fn analyse(
    m: &Model,
    trims: Vec<(f64, TrimResult, Vec<trim::TrimVar>)>,
) -> (Vec<SpeedModes>, Vec<SweepError>) {
    let l_ref = m.reference_length_m();
    let mut out: Vec<SpeedModes> = Vec::with_capacity(trims.len());
    let mut failed = Vec::new();
    let mut prev: Vec<(Mode, Space)> = Vec::new();
    for (v, tr, extra) in trims {
        let lm = linear::linearize(m, &tr, linear::RELATIVE_STEP);
        let u_ref = v.max(1.0);
        let both = named(&lm.a_long(), Block::Longitudinal, u_ref, l_ref).and_then(|mut c| {
            c.extend(named(&lm.a_lat(), Block::Lateral, u_ref, l_ref)?);
            Ok(c)
        });
        let mut cur = match both {
            Ok(c) => c,
            Err(e) => {
                failed.push(SweepError {
                    speed_m_s: v,
                    reason: SweepReason::Linear(e),
                });
                continue;
            }
        };
        if !prev.is_empty() {
            for (md, _) in cur.iter_mut() {
                let w = unit(DVector::from_column_slice(&md.eigenvector));
                let best = |f: &dyn Fn(&Mode) -> bool| {
                    prev.iter()
                        .filter(|(p, _)| p.block == md.block && f(p))
                        .map(|(_, sp)| projection(&w, sp))
                        .fold(None, |a: Option<f64>, x| Some(a.map_or(x, |a| a.max(x))))
                };
                let (name, family) = (md.name, md.family);
                md.continuity = best(&|p| p.name == name)
                    .or_else(|| best(&|p| p.family == family))
                    .unwrap_or(1.0);
            }
        }
        let modes = cur.iter().map(|(md, _)| md.clone()).collect();
        prev = cur;
        out.push(SpeedModes {
            speed_m_s: v,
            coupling: lm.coupling(),
            trim: lm.trim.clone(),
            trim_extra_unknowns: extra,
            linear: lm,
            modes,
        });
    }
    (out, failed)
}

/// One eigenvalue of the linearisation about an equilibrium (a trim or a steady turn).
#[derive(Debug, Clone, PartialEq)]
pub struct EquilibriumRoot {
    /// 1/s.
    pub eigenvalue: Complex<f64>,
    /// Stable, neutral or unstable (within the neutral tolerance).
    pub stability: Stability,
    /// The block whose states carry most of the nondimensional eigenvector (the paper's
    /// Sec. VI.C scaling: velocities over u_e, rates over u_e / V^(1/3)); in a steady turn the
    /// blocks couple, so this names where the mode mostly lives.
    pub block: Block,
}

impl EquilibriumRoot {
    /// Time (s) for an unstable mode's amplitude to double, ln 2 / Re; None unless unstable.
    pub fn doubling_time_s(&self) -> Option<f64> {
        (self.stability == Stability::Unstable).then(|| std::f64::consts::LN_2 / self.eigenvalue.re)
    }
}

/// The stability of an equilibrium: every eigenvalue of its full 8 x 8 linearisation (Eq. 28;
/// the full matrix, not the blocks of Eq. 31, because a steady turn couples them).
#[derive(Debug, Clone, PartialEq)]
pub struct EquilibriumStability {
    /// Sorted by real part, largest first; a complex pair as both members.
    pub roots: Vec<EquilibriumRoot>,
}

impl EquilibriumStability {
    /// Unstable if any root is; else neutral if any root is within [`NEUTRAL_TOLERANCE_1_S`] of
    /// the imaginary axis; else stable.
    pub fn verdict(&self) -> Stability {
        let has = |s: Stability| self.roots.iter().any(|r| r.stability == s);
        if has(Stability::Unstable) {
            Stability::Unstable
        } else if has(Stability::Neutral) {
            Stability::Neutral
        } else {
            Stability::Stable
        }
    }

    /// The unstable roots, one member (Im >= 0) of each complex pair, largest real part first.
    pub fn unstable(&self) -> Vec<&EquilibriumRoot> {
        self.roots
            .iter()
            .filter(|r| r.stability == Stability::Unstable && r.eigenvalue.im >= 0.0)
            .collect()
    }
}

/// Linearise about an equilibrium (`linear::linearize` at [`linear::RELATIVE_STEP`]) and classify
/// its eigenvalues. None when the linearisation is not finite (no eigenvalues can be trusted).
pub fn equilibrium_stability(m: &Model, eq: &TrimResult) -> Option<EquilibriumStability> {
    let lm = linear::linearize(m, eq, linear::RELATIVE_STEP);
    if !lm.a.iter().all(|v| v.is_finite()) {
        return None;
    }
    let a = DMatrix::from_fn(8, 8, |i, j| lm.a[(i, j)]);
    let u_ref = eq.state.velocity_m_s.norm().max(1.0);
    let l_ref = m.reference_length_m();
    // Nondimensional scale of X = [u, w, q, theta, v, p, r, phi].
    let scale = [
        u_ref,
        u_ref,
        u_ref / l_ref,
        1.0,
        u_ref,
        u_ref / l_ref,
        u_ref / l_ref,
        1.0,
    ];
    let mut roots: Vec<EquilibriumRoot> = linear::eigen(&a)
        .ok()?
        .into_iter()
        .map(|(lambda, v)| {
            let share = |r: std::ops::Range<usize>| -> f64 {
                r.map(|i| (v[i] / scale[i]).norm_sqr()).sum()
            };
            let block = if share(0..4) >= share(4..8) {
                Block::Longitudinal
            } else {
                Block::Lateral
            };
            EquilibriumRoot {
                eigenvalue: lambda,
                stability: Stability::of(lambda),
                block,
            }
        })
        .collect();
    roots.sort_by(|x, y| {
        y.eigenvalue
            .re
            .total_cmp(&x.eigenvalue.re)
            .then(y.eigenvalue.im.total_cmp(&x.eigenvalue.im))
    });
    Some(EquilibriumStability { roots })
}
