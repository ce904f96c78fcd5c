//! Issue 11, item 9: mode names come from each speed's own eigenvalues and eigenvectors (not from
//! the sweep range), a real root is never an oscillation nor a pair a subsidence, and every mode
//! carries its stability.
mod common;

use airship_core::linear::Mat4;
use airship_core::modes::{self, Block, Mode, SpeedModes, Stability, NEUTRAL_TOLERANCE_1_S};
use airship_core::Model;
use nalgebra::Complex;

fn speeds(a: u32, b: u32) -> Vec<f64> {
    (a..=b).map(f64::from).collect()
}

/// (block, name, lambda) at a speed, sorted by block, name and Re.
fn names_at(r: &[SpeedModes], v: f64) -> Vec<Named> {
    let s = r
        .iter()
        .find(|s| s.speed_m_s == v)
        .expect("speed in the sweep");
    let mut out: Vec<_> = s
        .modes
        .iter()
        .map(|m| (m.block.name(), m.name, m.eigenvalue))
        .collect();
    out.sort_by(|a, b| (a.0, a.1).cmp(&(b.0, b.1)).then(a.2.re.total_cmp(&b.2.re)));
    out
}

/// Same names for the same eigenvalues. Eigenvalues to 1e-4 relative: Lotte's trim (with its
/// axial aid) depends on the continuation start at about 1e-5 relative (measured 7e-6).
type Named = (&'static str, &'static str, Complex<f64>);

fn same(a: &[Named], b: &[Named], at: &str) {
    fn n(x: &[Named]) -> Vec<(&'static str, &'static str)> {
        x.iter().map(|m| (m.0, m.1)).collect()
    }
    assert_eq!(n(a), n(b), "{at}");
    for (x, y) in a.iter().zip(b) {
        assert!(
            (x.2 - y.2).norm() <= 1e-4 * x.2.norm().max(1e-3),
            "{at}: {} vs {}",
            x.2,
            y.2
        );
    }
}

fn vehicles() -> [(&'static str, Model); 2] {
    [
        ("skyship500", common::skyship()),
        ("lotte", common::lotte()),
    ]
}

#[test]
fn item09_mode_names_do_not_depend_on_the_sweep_range() {
    // The user's case: 30 m/s inside 0..30 step 1 and inside 30, 35, 40, 45. Also every speed of
    // 30..45 inside 0..45 step 1, and each speed swept on its own. The linearisation at a speed
    // does not depend on the sweep (trim_any_vehicle::trim_does_not_depend_on_the_start_or_the_
    // sweep_range), so the names must agree exactly.
    for (vn, m) in vehicles() {
        let low = modes::sweep(&m, &speeds(0, 30)).unwrap();
        let wide = modes::sweep(&m, &speeds(0, 45)).unwrap();
        let narrow = modes::sweep(&m, &[30.0, 35.0, 40.0, 45.0]).unwrap();
        same(
            &names_at(&low, 30.0),
            &names_at(&narrow, 30.0),
            &format!("{vn} at 30 m/s"),
        );
        for v in [30.0, 35.0, 40.0, 45.0] {
            let alone = modes::sweep(&m, &[v]).unwrap();
            let at = format!("{vn} at {v} m/s");
            same(&names_at(&wide, v), &names_at(&narrow, v), &at);
            same(&names_at(&alone, v), &names_at(&narrow, v), &at);
        }
    }
}

fn is_complex(md: &Mode) -> bool {
    md.eigenvalue.im != 0.0
}

#[test]
fn item09_real_roots_are_never_oscillations_and_complex_pairs_never_subsidences() {
    for (vn, m) in vehicles() {
        let r = modes::sweep(&m, &speeds(0, 45)).unwrap();
        for s in &r {
            for block in [Block::Longitudinal, Block::Lateral] {
                let mut count = 0;
                for md in s.modes.iter().filter(|m| m.block == block) {
                    let at = format!("{vn} {} m/s {}: {}", s.speed_m_s, md.name, md.eigenvalue);
                    // Real roots of a real matrix come out of the Schur form with Im exactly 0.
                    let kind = md.name.strip_prefix(md.family).expect("family first");
                    if is_complex(md) {
                        assert_eq!(kind, " oscillation", "{at}");
                        assert!(md.eigenvalue.im > 0.0, "{at}: the Im > 0 member");
                        count += 2;
                    } else {
                        assert!(
                            kind == " subsidence" || kind == " divergence",
                            "{at}: a real root"
                        );
                        count += 1;
                    }
                    assert!(block.families().contains(&md.family), "{at}");
                }
                // Every eigenvalue of the block is reported once (a pair by its Im > 0 member).
                assert_eq!(count, 4, "{vn} {} m/s {}", s.speed_m_s, block.name());
            }
        }
    }
}

#[test]
fn item09_every_mode_carries_its_stability() {
    // Tolerance 1e-5 1/s (modes::NEUTRAL_TOLERANCE_1_S): the hover residue of the linearisation is
    // ~1e-6 1/s. The ellipsoid has unstable roots (Munk moment without fins).
    for m in [common::skyship(), common::lotte(), common::ellipsoid()] {
        let r = modes::sweep(&m, &speeds(0, 45)).unwrap();
        let mut seen = [0usize; 3];
        for s in &r {
            for md in &s.modes {
                let re = md.eigenvalue.re;
                let want = if re.abs() <= NEUTRAL_TOLERANCE_1_S {
                    Stability::Neutral
                } else if re < 0.0 {
                    Stability::Stable
                } else {
                    Stability::Unstable
                };
                assert_eq!(
                    md.stability, want,
                    "{} at {} m/s: {re}",
                    md.name, s.speed_m_s
                );
                seen[want as usize] += 1;
                // A divergence is exactly an unstable real root.
                assert_eq!(
                    md.name.ends_with("divergence"),
                    !is_complex(md) && want == Stability::Unstable,
                    "{} at {} m/s",
                    md.name,
                    s.speed_m_s
                );
                if s.speed_m_s == 0.0 {
                    assert_eq!(md.stability, Stability::Neutral, "{} at hover", md.name);
                }
            }
        }
        assert!(seen[0] > 0 && seen[1] > 0, "{seen:?}");
        if m.spec().name.to_lowercase().contains("ellipsoid") {
            assert!(seen[2] > 0, "the ellipsoid has unstable modes");
        }
    }
    assert_eq!(Stability::Stable.name(), "stable");
    assert_eq!(Stability::Neutral.name(), "neutral");
    assert_eq!(Stability::Unstable.name(), "unstable");
}

/// A block matrix from a translation part (diagonal d0 on state 0, d1 on state `i1`) and a 2x2
/// pendulum on (rate, angle): rate' = -c rate - k angle, angle' = rate.
fn block(d0: f64, i1: usize, d1: f64, rate: usize, angle: usize, c: f64, k: f64) -> Mat4 {
    let mut a = Mat4::zeros();
    a[(0, 0)] = d0;
    a[(i1, i1)] = d1;
    a[(rate, rate)] = -c;
    a[(rate, angle)] = -k;
    a[(angle, rate)] = 1.0;
    a
}

fn summary(ms: &[Mode]) -> Vec<(&'static str, Stability)> {
    ms.iter().map(|m| (m.name, m.stability)).collect()
}

#[test]
fn item09_hand_made_blocks_get_the_names_of_their_eigenvalues_and_eigenvectors() {
    use Stability::*;
    let lon = |d0, d1, c, k| {
        modes::block_modes(
            &block(d0, 1, d1, 2, 3, c, k),
            Block::Longitudinal,
            10.0,
            15.0,
        )
        .expect("a finite block")
    };
    // Normal structure: -0.05 (u), -1 (w), -0.05 +- 0.4975j (q, theta).
    let ms = lon(-0.05, -1.0, 0.1, 0.25);
    assert_eq!(
        summary(&ms),
        [
            ("surge subsidence", Stable),
            ("heave-pitch subsidence", Stable),
            ("pitch-incidence oscillation", Stable),
        ]
    );
    assert!((ms[2].eigenvalue.im - (0.25f64 - 0.0025).sqrt()).abs() < 1e-12);
    assert_eq!(ms[0].family, "surge");
    assert_eq!(ms[2].family, "pitch-incidence");
    assert_eq!(ms[0].reference_state, "u");
    // An unstable surge root is a divergence; an overdamped pendulum (roots -0.382, -2.618) keeps
    // its family as two subsidences.
    assert_eq!(
        summary(&lon(0.02, -1.0, 3.0, 1.0)),
        [
            ("surge divergence", Unstable),
            ("heave-pitch subsidence", Stable),
            ("pitch-incidence subsidence", Stable),
            ("pitch-incidence subsidence", Stable),
        ]
    );
    // A neutral double root (free u and w, as at hover) and an undamped pendulum.
    let ms = lon(0.0, 0.0, 0.0, 0.25);
    assert_eq!(
        summary(&ms),
        [
            ("surge subsidence", Neutral),
            ("heave-pitch subsidence", Neutral),
            ("pitch-incidence oscillation", Neutral),
        ]
    );
    assert!(
        (ms[0].eigenvector[0].norm() - 1.0).abs() < 1e-12 && ms[0].eigenvector[1].norm() < 1e-12
    );
    assert!(
        (ms[1].eigenvector[1].norm() - 1.0).abs() < 1e-12 && ms[1].eigenvector[0].norm() < 1e-12
    );
    // An unstable pendulum pair (negative damping) is an oscillation, unstable.
    assert_eq!(lon(-0.05, -1.0, -0.1, 0.25)[2].stability, Unstable);

    // Lateral [v p r phi]: v -0.05, r -1, roll pendulum on (p, phi).
    let lat = |a: Mat4| modes::block_modes(&a, Block::Lateral, 10.0, 15.0).expect("a finite block");
    assert_eq!(
        summary(&lat(block(-0.05, 2, -1.0, 1, 3, 0.1, 0.8))),
        [
            ("sideslip-yaw subsidence", Stable),
            ("yaw-roll subsidence", Stable),
            ("roll oscillation", Stable),
        ]
    );
    // A v-r complex pair (-0.5 +- 1.414j, r the larger share) and an overdamped roll pendulum:
    // the pair is not the pendulum, the two real roll roots are.
    let mut a = block(0.0, 2, 0.0, 1, 3, 3.0, 1.0);
    a[(0, 0)] = -0.5;
    a[(0, 2)] = -(10.0 / 15.0); // dimensional: nondimensional r = r * 15 / 10
    a[(2, 0)] = 2.0 * (15.0 / 10.0);
    a[(2, 2)] = -0.5;
    let ms = lat(a);
    assert_eq!(
        summary(&ms),
        [
            ("yaw-roll oscillation", Stable),
            ("roll subsidence", Stable),
            ("roll subsidence", Stable),
        ]
    );
    assert!((ms[0].eigenvalue.im - 2f64.sqrt()).abs() < 1e-9);
    assert_eq!(ms[0].family, "yaw-roll");
}

#[test]
fn item09_continuity_follows_the_same_named_mode() {
    // Skyship-500 0..30 m/s keeps the paper's structure; each mode's eigenvector at one speed is
    // close to the same-named mode's (eigenspace) at the previous speed, and 1 at the first.
    let m = common::skyship();
    let r = modes::sweep(&m, &speeds(0, 30)).unwrap();
    for md in &r[0].modes {
        assert_eq!(md.continuity, 1.0);
    }
    for s in &r[1..] {
        for md in &s.modes {
            assert!(
                md.continuity >= 0.9 && md.continuity <= 1.0 + 1e-12,
                "{} at {}: {}",
                md.name,
                s.speed_m_s,
                md.continuity
            );
        }
    }
}
