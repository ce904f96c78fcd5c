//! Control mixing derived from the fin layout when a flap's gains are omitted (issue 15).
mod common;
use airship_core::vehicle::{ChordwiseSpec, ControlSurfaceSpec, FinSpec};
use airship_core::{Inputs, Model, State, Wrench};
use nalgebra::Vector3;

/// A flapped fin of the ellipsoid (20 x 5 m): root leading edge at station 15 m, 3 m chords, 2 m
/// span, flap c_f/c = 0.3 with no gains (to be derived).
fn fin(roll: f64) -> FinSpec {
    FinSpec {
        name: format!("fin{roll}"),
        roll_angle_deg: roll,
        root_chord_m: 3.0,
        tip_chord_m: 3.0,
        span_m: 2.0,
        root_le_station_m: 15.0,
        le_sweep_deg: 0.0,
        stall_angle_deg: 20.0,
        chordwise: ChordwiseSpec::FlatPlate,
        lift_slope_ratio: None,
        control: Some(ControlSurfaceSpec {
            chord_ratio: 0.3,
            max_deflection_deg: 30.0,
            elevator_gain: None,
            rudder_gain: None,
            aileron_gain: None,
            span_fraction: 1.0,
        }),
    }
}

fn tail(rolls: &[f64]) -> Model {
    let mut s = common::ellipsoid_spec();
    s.fins = rolls.iter().map(|&r| fin(r)).collect();
    Model::new(&s).unwrap()
}

/// The flaps' lift wrench for one channel at 10 m/s axial flow: (W(+d) - W(-d)) / 2 keeps the part
/// odd in the deflection (the lift, Eq. 24) and removes the drag (Eq. 26, even in it), which is
/// not mixed.
fn channel(m: &Model, k: usize, d: f64) -> Wrench {
    let s = State {
        velocity_m_s: Vector3::new(10.0, 0.0, 0.0),
        ..State::rest()
    };
    let at = |x: f64| {
        let mut u = Inputs::default();
        match k {
            0 => u.elevator_rad = x,
            1 => u.rudder_rad = x,
            _ => u.aileron_rad = x,
        }
        m.terms(&s, &u).control_surfaces
    };
    (at(d) - at(-d)) * 0.5
}

/// Each derived channel's lift wrench: its own moment with the documented sign (elevator nose
/// down M_y < 0, rudder nose left M_z < 0, aileron M_x < 0 as the explicit gains' convention:
/// starboard flap's force up), every other moment and the side (elevator) or vertical (rudder)
/// force zero to 1e-12 of the primary moment (aileron: every force and other moment). The force
/// that comes with an aft fin's moment (F_z for elevator, F_y for rudder) is allowed.
fn assert_pure(m: &Model, what: &str) {
    let d = 3f64.to_radians();
    let e = channel(m, 0, d);
    let r = channel(m, 1, d);
    let a = channel(m, 2, d);
    let l = 20.0; // hull length: forces compared with moments / L
    assert!(e.moment.y < 0.0, "{what}: elevator pitches nose down");
    let se = e.moment.y.abs();
    assert!(
        e.force.y.abs() * l + e.moment.x.abs() + e.moment.z.abs() <= 1e-12 * se,
        "{what}: elevator {e:?}"
    );
    assert!(e.force.z < 0.0, "{what}: aft fins push the tail up");
    assert!(r.moment.z < 0.0, "{what}: rudder yaws nose left");
    let sr = r.moment.z.abs();
    assert!(
        r.force.z.abs() * l + r.moment.x.abs() + r.moment.y.abs() <= 1e-12 * sr,
        "{what}: rudder {r:?}"
    );
    assert!(r.force.y > 0.0, "{what}: the tail goes to starboard");
    assert!(a.moment.x < 0.0, "{what}: aileron rolls to port");
    let sa = a.moment.x.abs();
    assert!(
        (a.force.y.abs() + a.force.z.abs()) * l + a.moment.y.abs() + a.moment.z.abs() <= 1e-12 * sa,
        "{what}: aileron {a:?}"
    );
    for f in m.fins() {
        let fl = f.flap.as_ref().unwrap();
        assert!(fl.gains_derived);
        let g = [fl.gains.elevator, fl.gains.rudder, fl.gains.aileron];
        assert!(g.iter().all(|x| x.abs() <= 1.0 + 1e-15));
    }
    for k in 0..3 {
        let big = m
            .fins()
            .iter()
            .map(|f| {
                let g = f.flap.as_ref().unwrap().gains;
                [g.elevator, g.rudder, g.aileron][k].abs()
            })
            .fold(0.0, f64::max);
        assert!(
            (big - 1.0).abs() < 1e-15,
            "{what}: channel {k} normalised to 1, got {big}"
        );
    }
}

fn gains(m: &Model) -> Vec<[f64; 3]> {
    m.fins()
        .iter()
        .map(|f| {
            let g = f.flap.as_ref().unwrap().gains;
            [g.elevator, g.rudder, g.aileron]
        })
        .collect()
}

fn near(a: &[[f64; 3]], b: &[[f64; 3]]) -> bool {
    a.iter()
        .zip(b)
        .all(|(x, y)| x.iter().zip(y).all(|(p, q)| (p - q).abs() < 1e-12))
}

#[test]
fn plus_tail_derives_the_plus_mixing() {
    // Lower, starboard, upper, port (docs/model.md: roll 0 = lower, 90 starboard): the derived gains
    // are the hand mixing of docs/model.md (elevator +1 starboard, -1 port; rudder +1 lower, -1 upper)
    // and aileron +1 on all four (each flap's force along its normal gives -s F_n of rolling moment).
    let m = tail(&[0.0, 90.0, 180.0, 270.0]);
    assert_pure(&m, "+ tail");
    let want = [
        [0.0, 1.0, 1.0],
        [1.0, 0.0, 1.0],
        [0.0, -1.0, 1.0],
        [-1.0, 0.0, 1.0],
    ];
    assert!(near(&gains(&m), &want), "{:?}", gains(&m));
}

#[test]
fn x_tail_and_three_fin_tails_give_pure_channels() {
    // X tail (45/135/225/315); inverted Y: an upper fin and two lower ones at 60 deg from the
    // bottom (60/180/300, the roll angle measured from the downward z axis towards starboard);
    // its mirror image, the Y with a ventral fin (0/120/240); and an irregular 3-fin tail.
    // For the inverted Y the closed form is elevator (1, 0, -1) (sin phi), rudder (1/2, -1, 1/2)
    // (cos phi), aileron (1, 1, 1): these vectors are orthogonal to each other over 60/180/300.
    assert_pure(&tail(&[45.0, 135.0, 225.0, 315.0]), "X tail");
    let iy = tail(&[60.0, 180.0, 300.0]);
    assert_pure(&iy, "inverted Y");
    let want = [[1.0, 0.5, 1.0], [0.0, -1.0, 1.0], [-1.0, 0.5, 1.0]];
    assert!(near(&gains(&iy), &want), "{:?}", gains(&iy));
    assert_pure(&tail(&[0.0, 120.0, 240.0]), "Y");
    assert_pure(&tail(&[20.0, 150.0, 250.0]), "irregular three-fin tail");
}

#[test]
fn skyship_x_tail_derived_gains_equal_the_files_hand_mixing() {
    // vehicles/skyship500.toml gives elevator_gain = sign(sin phi)/2, rudder_gain = sign(cos phi)/2
    // and no aileron. With its gains removed, the derived elevator and rudder gains are the file's
    // times 2 (normalised to a largest |gain| of 1 instead of 1/2), and the derived aileron is 1 on
    // every flap (the file has none: its aileron channel does nothing).
    let file = common::skyship();
    let mut s = common::skyship_spec();
    for f in &mut s.fins {
        let c = f.control.as_mut().unwrap();
        c.elevator_gain = None;
        c.rudder_gain = None;
    }
    let derived = Model::new(&s).unwrap();
    for (a, b) in file.fins().iter().zip(derived.fins()) {
        let (ga, gb) = (a.flap.as_ref().unwrap(), b.flap.as_ref().unwrap());
        assert!(!ga.gains_derived && gb.gains_derived);
        assert!((gb.gains.elevator - 2.0 * ga.gains.elevator).abs() < 1e-12);
        assert!((gb.gains.rudder - 2.0 * ga.gains.rudder).abs() < 1e-12);
        assert_eq!(ga.gains.aileron, 0.0);
        assert!((gb.gains.aileron - 1.0).abs() < 1e-12);
    }
}

#[test]
fn explicit_gains_override_and_an_impossible_channel_gets_zero_gains() {
    // One given gain makes the flap explicit (the others 0, as before derivation existed).
    let mut s = common::ellipsoid_spec();
    s.fins = vec![fin(0.0), fin(180.0)];
    s.fins[0].control.as_mut().unwrap().rudder_gain = Some(0.7);
    let m = Model::new(&s).unwrap();
    let f0 = m.fins()[0].flap.as_ref().unwrap();
    assert!(!f0.gains_derived);
    assert_eq!(
        (f0.gains.elevator, f0.gains.rudder, f0.gains.aileron),
        (0.0, 0.7, 0.0)
    );
    // The other flap is derived on its own. A single upper fin's force is horizontal, so it
    // cannot pitch: elevator gain 0. Its normal points to port, so a positive deflection pushes
    // the tail to port (nose right): the rudder takes -1 (its rolling moment cannot be removed by
    // one flap: the least-squares answer, normalised).
    let f1 = m.fins()[1].flap.as_ref().unwrap();
    assert!(f1.gains_derived);
    assert_eq!(f1.gains.elevator, 0.0);
    assert_eq!(f1.gains.rudder, -1.0);
    // A vertical pair (lower and upper), both derived: no elevator; rudder +1 / -1.
    let v = tail(&[0.0, 180.0]);
    assert!(
        near(&gains(&v), &[[0.0, 1.0, 1.0], [0.0, -1.0, 1.0]]),
        "{:?}",
        gains(&v)
    );
}
