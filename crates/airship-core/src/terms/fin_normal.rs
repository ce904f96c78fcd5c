//! Fin normal force with hull interference, 3-D correction and stall, Eqs. (16)-(20), and the fins'
//! share of the axial drag of Eq. (23).
//!
//! alpha_F = atan(v_n / u_F) (Eq. 18) from the air-relative velocity at the fin's mid-span quarter
//! chord, with v_n the component along the fin normal n. We use atan2(v_n, |u_F|) so the fin also
//! opposes its normal motion in reverse flow and at hover, and clamp |alpha_F| to the stall angle as
//! the paper does. The force is F_NF n with F_NF = -q0 (C_La/C_la) alpha_F int_0: the minus sign makes
//! the fin push against its own normal velocity through the air (docs/model.md).
//! q0 = rho (u_F^2 + v_n^2) / 2 (the spanwise component v_t does not load a section).

use super::{AirMotion, Wrench};
use crate::fastmath;
use crate::fin::FinGeometry;
use nalgebra::Vector3;

/// The flow a fin sees, computed once per evaluation and shared by every fin-related term.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FinFlow {
    /// Axial (body x) velocity of the fin's reference point relative to the air (m/s); negative
    /// when the tail leads.
    pub u: f64,
    /// Velocity of the reference point relative to the air along the fin normal n (m/s); the
    /// normal force opposes it.
    pub v_n: f64,
    /// Dynamic pressure rho (u^2 + v_n^2) / 2 (Pa).
    pub q0: f64,
    /// sqrt(u^2 + v_n^2) (m/s).
    pub speed: f64,
    /// Geometric angle of attack after the stall clamp (rad).
    pub alpha: f64,
}

/// One fin's aerodynamic model (Eqs. 16-20, its share of Eq. 23), with the wrenches that depend
/// only on geometry precomputed.
#[derive(Debug, Clone)]
pub struct FinAero {
    /// The planform and its integrals (the tail-leading mirror image for reverse flow).
    pub geom: FinGeometry,
    /// C_L_alpha / C_l_alpha of Eq. (17).
    pub lift_slope_ratio: f64,
    /// Stall angle (rad, > 0): |alpha_F| is clamped to it.
    pub stall_rad: f64,
    /// tan(stall_rad): beyond |v_n| > tan(stall) |u_F| the incidence is clamped without an atan.
    pub tan_stall: f64,
    /// C_DF0 times this fin's share of S_F (m^2).
    pub axial_cd_area_m2: f64,
    /// r x n, so that v_n = n . v + (r x n) . omega without forming the point velocity.
    normal_arm: Vector3<f64>,
    /// The Eq. (19)-(20) wrench per unit of the scale c = -q0 (C_La/C_la) alpha_F.
    pub normal_unit: Wrench,
    /// The wrench of a unit axial force at the reference point.
    axial_unit: Wrench,
}

impl FinAero {
    /// Builds the fin from its geometry, C_L_alpha/C_l_alpha (Eq. 17), stall angle (rad) and
    /// C_DF0 times its share of S_F (m^2).
    pub fn new(
        geom: FinGeometry,
        lift_slope_ratio: f64,
        stall_rad: f64,
        axial_cd_area_m2: f64,
    ) -> FinAero {
        let r = geom.reference_point_m;
        FinAero {
            lift_slope_ratio,
            stall_rad,
            tan_stall: stall_rad.tan(),
            axial_cd_area_m2,
            normal_arm: r.cross(&geom.normal),
            normal_unit: Wrench {
                force: geom.int_0 * geom.normal,
                moment: geom.int_x * geom.span_dir - geom.int_s * Vector3::x(),
            },
            axial_unit: Wrench::at(Vector3::x(), &r),
            geom,
        }
    }

    /// The flow at the fin's reference point for air density `rho` (kg/m^3) and the body's
    /// air-relative motion: u, v_n, q0 and alpha_F = atan2(v_n, |u|) clamped at stall (Eq. 18).
    #[inline]
    pub fn flow(&self, rho: f64, air: &AirMotion) -> FinFlow {
        let (r, v, w) = (&self.geom.reference_point_m, &air.v_air, &air.omega);
        // x of v + w x r, and (v + w x r) . n.
        let u = v.x + (w.y * r.z - w.z * r.y);
        let v_n = self.geom.normal.dot(v) + self.normal_arm.dot(w);
        let speed2 = u * u + v_n * v_n;
        let ua = u.abs();
        // atan2(v_n, |u|) clamped to the stall angle.
        let alpha = if v_n == 0.0 {
            0.0
        } else if v_n.abs() >= ua * self.tan_stall {
            self.stall_rad.copysign(v_n)
        } else if self.tan_stall <= fastmath::ATAN_SMALL_MAX {
            // |v_n / u| < tan(stall) <= 0.66: no range reduction needed.
            fastmath::atan_small(v_n / ua)
        } else {
            fastmath::atan(v_n / ua)
        };
        FinFlow {
            u,
            v_n,
            q0: 0.5 * rho * speed2,
            speed: speed2.sqrt(),
            alpha,
        }
    }

    /// The stall clamp on the tangent, for [`FinBatch`]: exact to rounding only when no range
    /// reduction is needed.
    fn batchable(&self) -> bool {
        self.tan_stall <= fastmath::ATAN_SMALL_MAX && self.geom.normal.x == 0.0
    }

    /// The scale c = -q0 (C_La/C_la) alpha_F shared by the normal force and the induced hull force.
    #[inline]
    pub fn lift_scale(&self, f: &FinFlow) -> f64 {
        -f.q0 * self.lift_slope_ratio * f.alpha
    }

    /// Eqs. (19)-(20): the normal force c int_0 n and its moments c (int_x e_s - int_s e_x).
    #[inline]
    pub fn normal_force(&self, f: &FinFlow) -> Wrench {
        self.normal_unit * self.lift_scale(f)
    }

    /// This fin's part of Eq. (23), -rho C_DF0 S u_F |u_F| / 2, at its reference point.
    #[inline]
    pub fn axial_drag(&self, rho: f64, f: &FinFlow) -> Wrench {
        self.axial_unit * super::axial_drag::axial_drag(rho, self.axial_cd_area_m2, f.u)
    }
}

/// Up to [`FinBatch::LANES`] fins' flow geometry side by side, so that the flows and incidences of a
/// whole batch are straight-line arithmetic over arrays that the compiler turns into packed
/// instructions. Only for fins that stall below atan(0.66) = 33 deg: the incidence is then the
/// unreduced arctangent of the tangent clamped to +-tan(stall) (u = 0 gives +-inf, clamped;
/// v_n = 0 gives 0), equal to [`FinAero::flow`] to rounding.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FinBatch {
    pub len: usize,
    r_y: [f64; FinBatch::LANES],
    r_z: [f64; FinBatch::LANES],
    /// Zero (a batched fin's normal has none), kept so that [`FinBatch::flows_each`] sums as
    /// [`FinAero::flow`] does.
    n_x: [f64; FinBatch::LANES],
    n_y: [f64; FinBatch::LANES],
    n_z: [f64; FinBatch::LANES],
    arm_x: [f64; FinBatch::LANES],
    arm_y: [f64; FinBatch::LANES],
    arm_z: [f64; FinBatch::LANES],
    tan_stall: [f64; FinBatch::LANES],
    stall: [f64; FinBatch::LANES],
}

impl FinBatch {
    pub const LANES: usize = 4;

    /// None if there are too many fins or one of them cannot be batched.
    pub fn new<'a>(fins: impl IntoIterator<Item = &'a FinAero>) -> Option<FinBatch> {
        let z = [0.0; FinBatch::LANES];
        let mut b = FinBatch {
            len: 0,
            r_y: z,
            r_z: z,
            n_x: z,
            n_y: z,
            n_z: z,
            arm_x: z,
            arm_y: z,
            arm_z: z,
            tan_stall: z,
            stall: z,
        };
        for f in fins {
            if b.len == FinBatch::LANES || !f.batchable() {
                return None;
            }
            let i = b.len;
            let r = &f.geom.reference_point_m;
            (b.r_y[i], b.r_z[i]) = (r.y, r.z);
            (b.n_x[i], b.n_y[i], b.n_z[i]) = (f.geom.normal.x, f.geom.normal.y, f.geom.normal.z);
            (b.arm_x[i], b.arm_y[i], b.arm_z[i]) = (f.normal_arm.x, f.normal_arm.y, f.normal_arm.z);
            (b.tan_stall[i], b.stall[i]) = (f.tan_stall, f.stall_rad);
            b.len += 1;
        }
        Some(b)
    }

    /// The flows of the batch's fins (lanes past `len` are meaningless).
    #[inline(always)]
    pub fn flows(&self, rho: f64, air: &AirMotion) -> [FinFlow; FinBatch::LANES] {
        #[cfg(target_arch = "x86_64")]
        let [u, v_n, alpha, speed] = self.lanes_sse2(air);
        #[cfg(not(target_arch = "x86_64"))]
        let [u, v_n, alpha, speed] = self.lanes_scalar(air);
        std::array::from_fn(|i| FinFlow {
            u: u[i],
            v_n: v_n[i],
            q0: 0.5 * rho * (u[i] * u[i] + v_n[i] * v_n[i]),
            speed: speed[i],
            alpha: alpha[i],
        })
    }

    /// [u, v_n, alpha, speed] per lane, one lane at a time: the reference for the packed version.
    #[cfg(any(test, not(target_arch = "x86_64")))]
    #[inline(always)]
    pub fn lanes_scalar(&self, air: &AirMotion) -> [[f64; 4]; 4] {
        let (v, w) = (&air.v_air, &air.omega);
        let mut out = [[0.0; 4]; 4];
        #[allow(clippy::needless_range_loop)] // one index across eight parallel arrays
        for i in 0..FinBatch::LANES {
            let u = v.x + (w.y * self.r_z[i] - w.z * self.r_y[i]);
            let v_n = (self.n_y[i] * v.y + self.n_z[i] * v.z)
                + ((self.arm_x[i] * w.x + self.arm_y[i] * w.y) + self.arm_z[i] * w.z);
            let t = v_n / u.abs().max(f64::MIN_POSITIVE);
            // max/min in the order of the packed maxpd/minpd, which return the second operand
            // when the first is NaN (q0 carries the NaN then).
            let t = lane_min(lane_max(t, -self.tan_stall[i]), self.tan_stall[i]);
            out[0][i] = u;
            out[1][i] = v_n;
            out[2][i] = fastmath::atan_small(t);
            out[3][i] = (u * u + v_n * v_n).sqrt();
        }
        out
    }

    /// The same with SSE2 (always present on x86-64), two lanes per instruction, through the
    /// safe wrappers of `safe_arch`: the same packed instructions, operation for operation, with
    /// no `unsafe` here.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    pub fn lanes_sse2(&self, air: &AirMotion) -> [[f64; 4]; 4] {
        use safe_arch::*;
        let (v, w) = (&air.v_air, &air.omega);
        let mut out = [[0.0; 4]; 4];
        let c = set_splat_m128d;
        let (vx, vy, vz) = (c(v.x), c(v.y), c(v.z));
        let (wx, wy, wz) = (c(w.x), c(w.y), c(w.z));
        let sign = c(-0.0);
        let tiny = c(f64::MIN_POSITIVE);
        for h in 0..2 {
            let i = 2 * h;
            let ld = |a: &[f64; 4]| m128d::from_array([a[i], a[i + 1]]);
            let u = add_m128d(
                vx,
                sub_m128d(mul_m128d(wy, ld(&self.r_z)), mul_m128d(wz, ld(&self.r_y))),
            );
            let vn = add_m128d(
                add_m128d(mul_m128d(ld(&self.n_y), vy), mul_m128d(ld(&self.n_z), vz)),
                add_m128d(
                    add_m128d(
                        mul_m128d(ld(&self.arm_x), wx),
                        mul_m128d(ld(&self.arm_y), wy),
                    ),
                    mul_m128d(ld(&self.arm_z), wz),
                ),
            );
            let ua = max_m128d(bitandnot_m128d(sign, u), tiny);
            let ts = ld(&self.tan_stall);
            let t = min_m128d(max_m128d(div_m128d(vn, ua), bitxor_m128d(ts, sign)), ts);
            let a = atan_small_m128d(t);
            let speed = sqrt_m128d(add_m128d(mul_m128d(u, u), mul_m128d(vn, vn)));
            for (row, x) in out.iter_mut().zip([u, vn, a, speed]) {
                [row[i], row[i + 1]] = x.to_array();
            }
        }
        out
    }
}

impl FinBatch {
    /// The flows of the batch's fins, each in its own air: `rho[i]` is the density at fin i and
    /// (`v_air[0][i]`, `v_air[1][i]`, `v_air[2][i]`) the body's air-relative velocity there
    /// (body axes; lanes past `len` are meaningless), `omega` the body rates. Bit for bit what
    /// [`FinAero::flow`] gives fin by fin (the same operations, the same stall branches as masks),
    /// for air that differs from fin to fin.
    #[inline(always)]
    pub fn flows_each(
        &self,
        rho: &[f64; FinBatch::LANES],
        v_air: &[[f64; FinBatch::LANES]; 3],
        omega: &Vector3<f64>,
    ) -> [FinFlow; FinBatch::LANES] {
        #[cfg(target_arch = "x86_64")]
        return self.flows_each_sse2(rho, v_air, omega);
        #[cfg(not(target_arch = "x86_64"))]
        return self.flows_each_scalar(rho, v_air, omega);
    }

    /// [`FinBatch::flows_each`] one lane at a time, as [`FinAero::flow`] computes: the reference
    /// for the packed version.
    #[cfg(any(test, not(target_arch = "x86_64")))]
    #[inline(always)]
    pub fn flows_each_scalar(
        &self,
        rho: &[f64; FinBatch::LANES],
        v_air: &[[f64; FinBatch::LANES]; 3],
        w: &Vector3<f64>,
    ) -> [FinFlow; FinBatch::LANES] {
        std::array::from_fn(|i| {
            let v = Vector3::new(v_air[0][i], v_air[1][i], v_air[2][i]);
            let rho = rho[i];
            let u = v.x + (w.y * self.r_z[i] - w.z * self.r_y[i]);
            let v_n = (self.n_x[i] * v.x + self.n_y[i] * v.y + self.n_z[i] * v.z)
                + (self.arm_x[i] * w.x + self.arm_y[i] * w.y + self.arm_z[i] * w.z);
            let speed2 = u * u + v_n * v_n;
            let ua = u.abs();
            let alpha = if v_n == 0.0 {
                0.0
            } else if v_n.abs() >= ua * self.tan_stall[i] {
                self.stall[i].copysign(v_n)
            } else {
                fastmath::atan_small(v_n / ua)
            };
            FinFlow {
                u,
                v_n,
                q0: 0.5 * rho * speed2,
                speed: speed2.sqrt(),
                alpha,
            }
        })
    }

    /// The same with SSE2, two lanes per instruction; the branches of [`FinAero::flow`] become
    /// masks over lanes that compute every branch.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    fn flows_each_sse2(
        &self,
        rho: &[f64; FinBatch::LANES],
        v_air: &[[f64; FinBatch::LANES]; 3],
        w: &Vector3<f64>,
    ) -> [FinFlow; FinBatch::LANES] {
        use safe_arch::*;
        let mut out = [FinFlow::default(); FinBatch::LANES];
        let sign = set_splat_m128d(-0.0);
        let zero = set_splat_m128d(0.0);
        let c = set_splat_m128d;
        let (wx, wy, wz) = (c(w.x), c(w.y), c(w.z));
        for h in 0..2 {
            let i = 2 * h;
            let ld = |a: &[f64; 4]| m128d::from_array([a[i], a[i + 1]]);
            let (vx, vy, vz) = (ld(&v_air[0]), ld(&v_air[1]), ld(&v_air[2]));
            let rho = ld(rho);
            let u = add_m128d(
                vx,
                sub_m128d(mul_m128d(wy, ld(&self.r_z)), mul_m128d(wz, ld(&self.r_y))),
            );
            let vn = add_m128d(
                add_m128d(
                    add_m128d(mul_m128d(ld(&self.n_x), vx), mul_m128d(ld(&self.n_y), vy)),
                    mul_m128d(ld(&self.n_z), vz),
                ),
                add_m128d(
                    add_m128d(
                        mul_m128d(ld(&self.arm_x), wx),
                        mul_m128d(ld(&self.arm_y), wy),
                    ),
                    mul_m128d(ld(&self.arm_z), wz),
                ),
            );
            let speed2 = add_m128d(mul_m128d(u, u), mul_m128d(vn, vn));
            let ua = bitandnot_m128d(sign, u);
            let stalled = cmp_ge_mask_m128d(
                bitandnot_m128d(sign, vn),
                mul_m128d(ua, ld(&self.tan_stall)),
            );
            let clamped = bitor_m128d(ld(&self.stall), bitand_m128d(vn, sign));
            let below = atan_small_m128d(div_m128d(vn, ua));
            let alpha = bitandnot_m128d(
                cmp_eq_mask_m128d(vn, zero),
                bitor_m128d(
                    bitand_m128d(stalled, clamped),
                    bitandnot_m128d(stalled, below),
                ),
            );
            let q0 = mul_m128d(mul_m128d(set_splat_m128d(0.5), rho), speed2);
            let speed = sqrt_m128d(speed2);
            let [u, vn, q0, speed, alpha] = [u, vn, q0, speed, alpha].map(|x| x.to_array());
            for k in 0..2 {
                out[i + k] = FinFlow {
                    u: u[k],
                    v_n: vn[k],
                    q0: q0[k],
                    speed: speed[k],
                    alpha: alpha[k],
                };
            }
        }
        out
    }
}

/// fastmath::atan_small on two lanes, operation for operation.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn atan_small_m128d(t: safe_arch::m128d) -> safe_arch::m128d {
    use safe_arch::*;
    let c = set_splat_m128d;
    let z = mul_m128d(t, t);
    let hp = |acc: m128d, k: f64| add_m128d(mul_m128d(acc, z), c(k));
    let p = hp(
        hp(
            hp(hp(c(fastmath::P[0]), fastmath::P[1]), fastmath::P[2]),
            fastmath::P[3],
        ),
        fastmath::P[4],
    );
    let q = hp(
        hp(
            hp(
                hp(add_m128d(z, c(fastmath::Q[0])), fastmath::Q[1]),
                fastmath::Q[2],
            ),
            fastmath::Q[3],
        ),
        fastmath::Q[4],
    );
    add_m128d(mul_m128d(t, div_m128d(mul_m128d(z, p), q)), t)
}

/// maxpd/minpd semantics: the second operand unless the first compares greater (less).
#[cfg(any(test, not(target_arch = "x86_64")))]
#[inline(always)]
fn lane_max(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}
#[cfg(any(test, not(target_arch = "x86_64")))]
#[inline(always)]
fn lane_min(a: f64, b: f64) -> f64 {
    if a < b {
        a
    } else {
        b
    }
}
