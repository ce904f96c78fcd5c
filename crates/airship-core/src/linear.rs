//! Linear analysis (Sec. V and VI.C): finite-difference linearisation about a trim, eigen-analysis
//! of the longitudinal and lateral blocks, modes followed across speed, frequency response.

use crate::eom::{Inputs, State};
use crate::model::Model;
use crate::trim::TrimResult;
use nalgebra::{Complex, DMatrix, DVector, SMatrix, UnitQuaternion, Vector3};

/// The paper's state order X = [u, w, q, theta, v, p, r, phi] (Eq. 28).
pub const STATES: [&str; 8] = ["u", "w", "q", "theta", "v", "p", "r", "phi"];
/// SI unit of each entry of [`STATES`].
pub const STATE_UNITS: [&str; 8] = ["m/s", "m/s", "rad/s", "rad", "m/s", "rad/s", "rad/s", "rad"];
/// The input order U: elevator (positive trailing edge down), rudder (positive trailing edge
/// left), aileron (differential command), total thrust, vectoring (positive tilts thrust up).
pub const INPUTS: [&str; 5] = ["elevator", "rudder", "aileron", "thrust", "vectoring"];
/// SI unit of each entry of [`INPUTS`].
pub const INPUT_UNITS: [&str; 5] = ["rad", "rad", "rad", "N", "rad"];

/// An 8x8 matrix over the states X in [`STATES`] order (A, C).
pub type Mat8 = SMatrix<f64, 8, 8>;
/// An 8x5 matrix: rows the states in [`STATES`] order, columns the inputs in [`INPUTS`] order
/// (B, D).
pub type Mat8x5 = SMatrix<f64, 8, 5>;
/// A 4x4 block of A: longitudinal (u, w, q, theta) or lateral (v, p, r, phi).
pub type Mat4 = SMatrix<f64, 4, 4>;

/// A linear model dX/dt = A X + B U, y = C X + D U about a trim, with names and units.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearModel {
    /// State matrix dF/dX (Eq. 28) at the trim; entry (i, j) in units of X_i per second per unit
    /// of X_j ([`STATE_UNITS`]). u, v, w are the CV's inertial velocity in body axes.
    pub a: Mat8,
    /// Input matrix dF/dU at the trim; entry (i, j) in units of X_i per second per unit of U_j
    /// ([`INPUT_UNITS`]).
    pub b: Mat8x5,
    /// Outputs are the states themselves: C = I, D = 0.
    pub c: Mat8,
    /// Feedthrough matrix, zero.
    pub d: Mat8x5,
    /// The trim the model is linearised about (X and U are deviations from it).
    pub trim: TrimResult,
    /// Central-difference step used for each state, in [`STATES`] order and [`STATE_UNITS`].
    pub state_steps: [f64; 8],
    /// Difference step used for each input, in [`INPUTS`] order and [`INPUT_UNITS`] (a forward
    /// difference for thrust within one step of zero, where the model clamps).
    pub input_steps: [f64; 5],
}

impl LinearModel {
    /// The longitudinal block of A (Eq. 31): rows and columns u, w, q, theta.
    pub fn a_long(&self) -> Mat4 {
        self.a.fixed_view::<4, 4>(0, 0).into_owned()
    }
    /// The lateral block of A (Eq. 31): rows and columns v, p, r, phi.
    pub fn a_lat(&self) -> Mat4 {
        self.a.fixed_view::<4, 4>(4, 4).into_owned()
    }

    /// How far A is from the block-diagonal form of Eq. (31): the largest off-block element of each
    /// off-diagonal block relative to the largest element of the diagonal block on the same rows.
    pub fn coupling(&self) -> (f64, f64) {
        let amax = |r: usize, c: usize| {
            let mut m: f64 = 0.0;
            for i in r..r + 4 {
                for j in c..c + 4 {
                    m = m.max(self.a[(i, j)].abs());
                }
            }
            m
        };
        (
            amax(0, 4) / amax(0, 0).max(1e-300),
            amax(4, 0) / amax(4, 4).max(1e-300),
        )
    }
}

/// Build the full state from X at the trim's heading and position.
fn state_of(x: &[f64; 8], psi: f64) -> State {
    State {
        velocity_m_s: Vector3::new(x[0], x[4], x[1]),
        omega_rad_s: Vector3::new(x[5], x[2], x[6]),
        attitude: UnitQuaternion::from_euler_angles(x[7], x[3], psi),
        position_ned_m: Vector3::zeros(),
    }
}

fn inputs_of(base: &Inputs, u: &[f64; 5]) -> Inputs {
    Inputs {
        elevator_rad: u[0],
        rudder_rad: u[1],
        aileron_rad: u[2],
        thrust_n: u[3],
        vectoring_rad: u[4],
        external: base.external,
    }
}

/// F(X, U) of Eq. (28): body accelerations from Eq. (1), Euler rates from Eq. (29).
pub(crate) fn f(m: &Model, x: &[f64; 8], u: &[f64; 5], base: &Inputs, psi: f64) -> [f64; 8] {
    let s = state_of(x, psi);
    let a = m.accelerations(&s, &inputs_of(base, u));
    let (p, q, r, th, ph) = (x[5], x[2], x[6], x[3], x[7]);
    let phidot = p + (q * ph.sin() + r * ph.cos()) * th.tan();
    let thdot = q * ph.cos() - r * ph.sin();
    [a[0], a[2], a[4], thdot, a[1], a[3], a[5], phidot]
}

/// What the linear-analysis functions refuse, rather than panic, hang or return NaN.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum LinearError {
    /// An eigen-analysis of a matrix that is not square.
    NotSquare {
        /// Number of rows of the matrix.
        rows: usize,
        /// Number of columns of the matrix.
        cols: usize,
    },
    /// A matrix entry that is NaN or infinite (the eigenvalue iteration would not converge).
    NonFinite {
        /// Row of the first such entry (0-based, column by column).
        row: usize,
        /// Column of the first such entry (0-based).
        col: usize,
        /// The offending value (NaN or +-infinity).
        value: f64,
    },
    /// An input index beyond [`INPUTS`].
    NoSuchInput {
        /// The requested input index (0-based); valid ones are 0..INPUTS.len().
        index: usize,
    },
    /// An output index beyond [`STATES`] (the outputs are the states).
    NoSuchOutput {
        /// The requested output index (0-based); valid ones are 0..STATES.len().
        index: usize,
    },
    /// Arguments whose lengths disagree (the point, the steps, the bounds, or a function's
    /// output from one evaluation to the next).
    Lengths {
        /// Which argument has the wrong length, in words ("the steps", ...).
        what: &'static str,
        /// The length it should have.
        expected: usize,
        /// The length it has.
        got: usize,
    },
}

impl std::fmt::Display for LinearError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LinearError::NotSquare { rows, cols } => {
                write!(
                    f,
                    "a {rows} x {cols} matrix has no eigenvalues (it is not square)"
                )
            }
            LinearError::NonFinite { row, col, value } => {
                write!(
                    f,
                    "the matrix entry ({row}, {col}) is {value}: not a finite number"
                )
            }
            LinearError::NoSuchInput { index } => write!(
                f,
                "input {index} does not exist (the inputs are {} : 0..{})",
                INPUTS.join(", "),
                INPUTS.len() - 1
            ),
            LinearError::NoSuchOutput { index } => write!(
                f,
                "output {index} does not exist (the outputs are the states {} : 0..{})",
                STATES.join(", "),
                STATES.len() - 1
            ),
            LinearError::Lengths {
                what,
                expected,
                got,
            } => write!(f, "{what} has {got} entries, expected {expected}"),
        }
    }
}

impl std::error::Error for LinearError {}

/// The first non-finite entry of a matrix, as an error.
fn finite(a: &DMatrix<f64>) -> Result<(), LinearError> {
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            let value = a[(i, j)];
            if !value.is_finite() {
                return Err(LinearError::NonFinite {
                    row: i,
                    col: j,
                    value,
                });
            }
        }
    }
    Ok(())
}

/// Relative central-difference step. For a smooth F the truncation error is O(h^2) and rounding
/// O(eps/h); h ~ eps^(1/3) balances them. 1e-5 of each variable's scale (below) is that order.
pub const RELATIVE_STEP: f64 = 1e-5;

/// Jacobian of f at x0 by central differences with per-variable steps; where x0 - h would cross
/// `lower[j]` (a bound the model clamps at), a forward difference is used instead.
pub fn jacobian(
    f: impl Fn(&[f64]) -> Vec<f64>,
    x0: &[f64],
    steps: &[f64],
    lower: &[f64],
) -> Result<DMatrix<f64>, LinearError> {
    for (what, v) in [("the steps", steps), ("the lower bounds", lower)] {
        if v.len() != x0.len() {
            return Err(LinearError::Lengths {
                what,
                expected: x0.len(),
                got: v.len(),
            });
        }
    }
    let f0 = f(x0);
    let mut jac = DMatrix::zeros(f0.len(), x0.len());
    for j in 0..x0.len() {
        let h = steps[j];
        let mut xp = x0.to_vec();
        xp[j] += h;
        let one_sided = x0[j] - h < lower[j];
        let (fm, div) = if one_sided {
            (f0.clone(), h)
        } else {
            let mut xm = x0.to_vec();
            xm[j] -= h;
            (f(&xm), 2.0 * h)
        };
        let fp = f(&xp);
        for v in [&fp, &fm] {
            if v.len() != f0.len() {
                return Err(LinearError::Lengths {
                    what: "the function's output",
                    expected: f0.len(),
                    got: v.len(),
                });
            }
        }
        for i in 0..f0.len() {
            jac[(i, j)] = (fp[i] - fm[i]) / div;
        }
    }
    Ok(jac)
}

/// Linearise about a trim by central differences, with steps `relative_step` times a scale per
/// variable: velocities max(V, 1 m/s), rates and angles 1 rad(/s), control angles 1 rad, thrust
/// the vehicle's total maximum thrust (one-sided at zero thrust, where the model clamps).
pub fn linearize(m: &Model, trim: &TrimResult, relative_step: f64) -> LinearModel {
    let s = &trim.state;
    let (phi, theta, psi) = s.euler();
    let x0 = [
        s.velocity_m_s.x,
        s.velocity_m_s.z,
        s.omega_rad_s.y,
        theta,
        s.velocity_m_s.y,
        s.omega_rad_s.x,
        s.omega_rad_s.z,
        phi,
    ];
    let ui = &trim.inputs;
    let u0 = [
        ui.elevator_rad,
        ui.rudder_rad,
        ui.aileron_rad,
        ui.thrust_n,
        ui.vectoring_rad,
    ];
    let vscale = trim.state.velocity_m_s.norm().max(1.0);
    let tscale: f64 = m
        .thrusters
        .iter()
        .map(|t| t.max_thrust_n)
        .sum::<f64>()
        .max(1.0);
    let state_steps = [vscale, vscale, 1.0, 1.0, vscale, 1.0, 1.0, 1.0].map(|v| v * relative_step);
    let input_steps = [1.0, 1.0, 1.0, tscale, 1.0].map(|v| v * relative_step);
    let fx = |x: &[f64]| f(m, x.try_into().unwrap(), &u0, ui, psi).to_vec();
    let fu = |u: &[f64]| f(m, &x0, u.try_into().unwrap(), ui, psi).to_vec();
    // The lengths are fixed by the types: these cannot fail.
    let ja = jacobian(fx, &x0, &state_steps, &[f64::NEG_INFINITY; 8]).expect("8 states");
    let jb = jacobian(
        fu,
        &u0,
        &input_steps,
        &[
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
            0.0,
            f64::NEG_INFINITY,
        ],
    )
    .expect("5 inputs");
    LinearModel {
        a: Mat8::from_fn(|i, j| ja[(i, j)]),
        b: Mat8x5::from_fn(|i, j| jb[(i, j)]),
        c: Mat8::identity(),
        d: Mat8x5::zeros(),
        trim: trim.clone(),
        state_steps,
        input_steps,
    }
}

/// An eigenvalue and a unit eigenvector.
pub type EigenPair = (Complex<f64>, DVector<Complex<f64>>);

/// An eigenvalue with an orthonormal basis of its eigenspace.
pub type EigenBasis = (Complex<f64>, Vec<DVector<Complex<f64>>>);

/// Eigenvalues of a real square matrix, each with an orthonormal basis of its eigenspace: one
/// vector for a simple eigenvalue, k vectors for k (numerically) repeated eigenvalues (the k
/// smallest right singular vectors of A - lambda I), so callers can pick a vector inside it.
pub fn eigen_bases(a: &DMatrix<f64>) -> Result<Vec<EigenBasis>, LinearError> {
    if !a.is_square() {
        return Err(LinearError::NotSquare {
            rows: a.nrows(),
            cols: a.ncols(),
        });
    }
    finite(a)?;
    let n = a.nrows();
    // nalgebra's Schur decomposition underflows on an empty matrix; it has no eigenvalues.
    if n == 0 {
        return Ok(Vec::new());
    }
    let vals = a.clone().complex_eigenvalues();
    let ac = a.map(|v| Complex::new(v, 0.0));
    let tol = 1e-7 * a.norm().max(1e-12);
    let out = vals
        .iter()
        .map(|&lam| {
            let k = vals
                .iter()
                .filter(|&&o| (o - lam).norm() <= tol)
                .count()
                .max(1);
            let shifted = &ac - DMatrix::<Complex<f64>>::identity(n, n) * lam;
            let svd = shifted.svd(false, true);
            let vt = svd.v_t.expect("v_t");
            let mut idx: Vec<usize> = (0..n).collect();
            idx.sort_by(|&i, &j| svd.singular_values[i].total_cmp(&svd.singular_values[j]));
            let basis = idx[..k]
                .iter()
                .map(|&r| {
                    let v: DVector<Complex<f64>> = vt.row(r).transpose().map(|c| c.conj());
                    let nrm = v.norm();
                    v / Complex::new(nrm, 0.0)
                })
                .collect();
            (lam, basis)
        })
        .collect();
    Ok(out)
}

/// Eigenvalues and unit eigenvectors (the first basis vector of each eigenspace).
pub fn eigen(a: &DMatrix<f64>) -> Result<Vec<EigenPair>, LinearError> {
    Ok(eigen_bases(a)?
        .into_iter()
        .map(|(l, mut b)| (l, b.swap_remove(0)))
        .collect())
}

/// Natural frequency (rad/s) and damping ratio of an eigenvalue: |lambda| and -Re/|lambda|.
/// A real eigenvalue has damping ratio 1 (stable) or -1 (unstable); zero gives (0, 0).
pub fn frequency_damping(l: Complex<f64>) -> (f64, f64) {
    let wn = l.norm();
    if wn == 0.0 {
        (0.0, 0.0)
    } else {
        (wn, -l.re / wn)
    }
}

/// Time constant (s) of a real eigenvalue, -1/lambda (negative: unstable; infinite: neutral).
pub fn time_constant(l: Complex<f64>) -> f64 {
    if l.re == 0.0 {
        f64::INFINITY
    } else {
        -1.0 / l.re
    }
}

/// Frequency response of output `out` to input `inp` at each frequency (rad/s):
/// G(jw) = C (jw I - A)^-1 B + D. Magnitude in dB, phase in degrees, unwrapped along the grid.
pub fn bode(
    lm: &LinearModel,
    inp: usize,
    out: usize,
    freqs: &[f64],
) -> Result<(Vec<f64>, Vec<f64>), LinearError> {
    if inp >= INPUTS.len() {
        return Err(LinearError::NoSuchInput { index: inp });
    }
    if out >= STATES.len() {
        return Err(LinearError::NoSuchOutput { index: out });
    }
    finite(&DMatrix::from_fn(8, 8, |i, j| lm.a[(i, j)]))?;
    finite(&DMatrix::from_fn(8, 5, |i, j| lm.b[(i, j)]))?;
    let a = lm.a.map(|v| Complex::new(v, 0.0));
    let b = lm.b.column(inp).map(|v| Complex::new(v, 0.0));
    let c = lm.c.row(out).map(|v| Complex::new(v, 0.0));
    let d = Complex::new(lm.d[(out, inp)], 0.0);
    let mut mag = Vec::with_capacity(freqs.len());
    let mut phase = Vec::with_capacity(freqs.len());
    let mut prev: Option<f64> = None;
    for &w in freqs {
        let mut m = -a;
        for i in 0..8 {
            m[(i, i)] += Complex::new(0.0, w);
        }
        let x = m
            .lu()
            .solve(&b)
            .unwrap_or_else(|| nalgebra::SVector::from_element(Complex::new(f64::INFINITY, 0.0)));
        let g = (c * x)[0] + d;
        mag.push(20.0 * g.norm().log10());
        let mut ph = g.arg().to_degrees();
        if let Some(p) = prev {
            ph += 360.0 * ((p - ph) / 360.0).round();
        }
        prev = Some(ph);
        phase.push(ph);
    }
    Ok((mag, phase))
}

/// n frequencies log-spaced from w0 to w1 (rad/s).
pub fn log_grid(w0: f64, w1: f64, n: usize) -> Vec<f64> {
    let (a, b) = (w0.log10(), w1.log10());
    (0..n)
        .map(|i| 10f64.powf(a + (b - a) * i as f64 / (n.max(2) - 1) as f64))
        .collect()
}
