//! Limits on vehicle fields (issue 11, items 10-11): values that were accepted without complaint
//! or blamed on the wrong field are refused by `Model::new`, naming the field that is wrong.
mod common;
use airship_core::{Model, SpecError, VehicleSpec};

fn refused(s: &VehicleSpec) -> SpecError {
    match Model::new(s) {
        Ok(_) => panic!("accepted: {s:?}"),
        Err(e) => {
            assert!(!e.message.contains("NaN"), "{e}");
            e
        }
    }
}

#[test]
fn shipped_vehicles_still_load() {
    for s in [
        common::skyship_spec(),
        common::lotte_spec(),
        common::ellipsoid_spec(),
    ] {
        Model::new(&s).unwrap_or_else(|e| panic!("{}: {e}", s.name));
    }
}

#[test]
fn item10_cg_far_outside_the_hull_is_refused() {
    let mut s = common::skyship_spec();
    s.mass.as_mut().unwrap().cg_m = [0.0, 0.0, 1000.0];
    let e = refused(&s);
    assert_eq!(e.field, "mass.cg_m");
    assert!(e.message.contains("outside the hull"), "{e}");
    // On the boundary (the largest radius, 7 m) it is accepted, as is a CG a little off axis.
    s.mass.as_mut().unwrap().cg_m = [0.0, 0.0, 7.0];
    Model::new(&s).unwrap();
    s.mass.as_mut().unwrap().cg_m = [1.0, 0.5, 5.0];
    Model::new(&s).unwrap();
    // Along the hull: the CG's station must lie within the hull's length.
    let cv = Model::new(&common::skyship_spec())
        .unwrap()
        .hull()
        .cv_from_nose_m;
    for x in [cv + 0.1, cv - 52.1, 1e300, -1e300] {
        s.mass.as_mut().unwrap().cg_m = [x, 0.0, 5.18];
        let e = refused(&s);
        assert_eq!(e.field, "mass.cg_m[0]", "{x}");
        assert!(e.message.contains("outside the hull's length"), "{e}");
    }
    s.mass.as_mut().unwrap().cg_m = [cv - 0.1, 0.0, 0.0];
    Model::new(&s).unwrap();
}

#[test]
fn item10_fin_roll_angle_400_is_refused() {
    let mut s = common::skyship_spec();
    for bad in [400.0, 360.5, -360.5] {
        s.fins[2].roll_angle_deg = bad;
        let e = refused(&s);
        assert_eq!(e.field, "fins[2].roll_angle_deg");
        assert!(e.message.contains("[-360, 360]"), "{e}");
    }
    for ok in [-45.0, 360.0, -360.0] {
        s.fins[2].roll_angle_deg = ok;
        Model::new(&s).unwrap();
    }
}

#[test]
fn item11_huge_mass_names_mass_field() {
    let mut s = common::skyship_spec();
    s.mass.as_mut().unwrap().total_kg = 1e308;
    let e = refused(&s);
    assert_eq!(e.field, "mass.total_kg", "{e}");
    assert!(e.message.contains("far too large"), "{e}");

    let mut s = common::skyship_spec();
    let j = &mut s.mass.as_mut().unwrap().inertia_kg_m2;
    (j.ixx, j.iyy, j.izz) = (1e308, 1e308, 1e308);
    s.mass.as_mut().unwrap().inertia_about = airship_core::vehicle::InertiaPoint::Cv;
    let e = refused(&s);
    assert!(e.field.starts_with("mass.inertia_kg_m2"), "{e}");

    let mut s = common::skyship_spec();
    s.mass.as_mut().unwrap().cg_m = [0.0, 1e300, 1e300];
    assert_eq!(refused(&s).field, "mass.cg_m");

    let mut s = common::skyship_spec();
    s.hull.length_m = 1e200;
    let e = refused(&s);
    assert_eq!(e.field, "hull.length_m", "{e}");
    assert!(e.message.contains("non-finite"), "{e}");

    let mut s = common::skyship_spec();
    s.hull.length_m = 1e-200;
    s.hull.max_diameter_m = 1e-200;
    s.mass.as_mut().unwrap().cg_m = [0.0; 3];
    s.fins.clear();
    s.thrusters.clear();
    let e = refused(&s);
    assert_eq!(e.field, "hull.max_diameter_m", "{e}");
    assert!(e.message.contains("far too small"), "{e}");

    // A huge swept fin's tip lies beyond the hull's length; an unswept one overflows.
    let mut s = common::skyship_spec();
    s.fins[1].span_m = 1e300;
    let e = refused(&s);
    assert_eq!(e.field, "fins[1].span_m", "{e}");
    assert!(e.message.contains("beyond the hull's length"), "{e}");
    s.fins[1].le_sweep_deg = 0.0;
    s.fins[1].tip_chord_m = 8.0;
    let e = refused(&s);
    assert_eq!(e.field, "fins[1].span_m", "{e}");
    assert!(e.message.contains("far too large"), "{e}");
}

#[test]
fn item11_vector_limits_message_names_both() {
    let mut s = common::skyship_spec();
    s.thrusters[1].vector_min_deg = 120.0;
    s.thrusters[1].vector_max_deg = 110.0;
    let e = refused(&s);
    assert_eq!(e.field, "thrusters[1].vector_max_deg");
    assert_eq!(
        e.message,
        "vector_max_deg (110) must not be below vector_min_deg (120)"
    );
    s.thrusters[1].vector_max_deg = 190.0;
    assert!(refused(&s).message.contains("[-180, 180]"));
}
