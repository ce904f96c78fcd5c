//! `[[masses]]` (components and the parallel-axis theorem) and `datum = "nose"` (issue 15).
mod common;
use airship_core::mass::{combine, ComponentMass};
use airship_core::vehicle::{Datum, InertiaSpec, MassComponent};
use airship_core::{Inputs, Model, State, VehicleSpec};
use nalgebra::{Matrix3, Vector3};

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-12 * scale
}

fn inertia_spec(j: &Matrix3<f64>) -> InertiaSpec {
    InertiaSpec {
        ixx: j[(0, 0)],
        iyy: j[(1, 1)],
        izz: j[(2, 2)],
        ixy: -j[(0, 1)],
        ixz: -j[(0, 2)],
        iyz: -j[(1, 2)],
    }
}

fn component(name: &str, m: f64, p: [f64; 3], j: Option<InertiaSpec>) -> MassComponent {
    MassComponent {
        name: name.into(),
        mass_kg: m,
        position_m: p,
        inertia_kg_m2: j,
    }
}

/// The Skyship-500 with `[[masses]]` in place of `[mass]`.
fn with_masses(comps: Vec<MassComponent>) -> VehicleSpec {
    let mut s = common::skyship_spec();
    s.mass = None;
    s.masses = comps;
    s
}

fn assert_same_mass_model(a: &Model, b: &Model) {
    let sm = a.mass_kg();
    assert!(close(a.mass_kg(), b.mass_kg(), sm), "mass");
    let sc = a.cg_m().norm();
    for k in 0..3 {
        assert!(close(a.cg_m()[k], b.cg_m()[k], sc), "cg {k}");
    }
    let sj = a.inertia_cv().amax();
    for (x, y) in a.inertia_cv().iter().zip(b.inertia_cv().iter()) {
        assert!(close(*x, *y, sj), "inertia {x} {y}");
    }
    let smm = a.mass_matrix().amax();
    for (x, y) in a.mass_matrix().iter().zip(b.mass_matrix().iter()) {
        assert!(close(*x, *y, smm), "mass matrix {x} {y}");
    }
}

#[test]
fn the_same_ship_by_mass_and_by_masses_gives_the_same_model() {
    // The shipped Skyship-500's [mass] (6,309 kg, CG (0, 0, 5.18) m, its inertia about the CG, with
    // a product I_xz = 20,000 kg m^2 added), split into three components: helium at the CV as a
    // point mass (rho_He V, 0.1786 x 5,150 = 920 kg), an envelope-and-structure body with an
    // inertia and a product of its own, and a gondola whose position and inertia close the totals
    // (CG: sum m r = M r_g; inertia: J_cg = sum J_i + m_i (|d_i|^2 I - d_i d_i^T), d_i = r_i - r_g).
    // The two files must give the same Model to rounding (1e-12 relative).
    let mut s_mass = common::skyship_spec();
    s_mass.mass.as_mut().unwrap().inertia_kg_m2.ixz = 20000.0;
    let whole = Model::new(&s_mass).unwrap();
    let (m, cg) = (6309.0, Vector3::new(0.0, 0.0, 5.18));
    let jg = whole.inertia_cg();
    let steiner =
        |m: f64, d: Vector3<f64>| m * (Matrix3::identity() * d.norm_squared() - d * d.transpose());
    let (m_he, r_he) = (920.0, Vector3::zeros());
    let (m_env, r_env) = (1500.0, Vector3::new(1.0, 0.0, 5.0));
    let j_env = Matrix3::new(
        100000.0, 0.0, -5000.0, 0.0, 300000.0, 0.0, -5000.0, 0.0, 250000.0,
    );
    let m_g = m - m_he - m_env;
    let r_g = (cg * m - r_he * m_he - r_env * m_env) / m_g;
    let j_g =
        jg - steiner(m_he, r_he - cg) - j_env - steiner(m_env, r_env - cg) - steiner(m_g, r_g - cg);
    assert!(
        j_g.symmetric_eigenvalues().min() > 0.0,
        "fixture: a real gondola"
    );
    let parts = with_masses(vec![
        component("helium", m_he, [0.0; 3], None),
        component("envelope", m_env, r_env.into(), Some(inertia_spec(&j_env))),
        component("gondola", m_g, r_g.into(), Some(inertia_spec(&j_g))),
    ]);
    let parts = Model::new(&parts).unwrap();
    assert_same_mass_model(&whole, &parts);
    assert_eq!(parts.mass_components().len(), 3);
    assert_eq!(parts.mass_components()[2].name, "gondola");
    // And the flight: the same derivative at a pitching, sideslipping state with thrust.
    let st = State {
        velocity_m_s: Vector3::new(12.0, 0.5, 0.8),
        omega_rad_s: Vector3::new(0.01, 0.02, -0.03),
        ..State::rest()
    };
    let u = Inputs {
        thrust_n: 3000.0,
        elevator_rad: 0.1,
        ..Default::default()
    };
    let (a, b) = (whole.derivative(&st, &u), parts.derivative(&st, &u));
    let sa = a.velocity.norm() + a.omega.norm();
    assert!((a.velocity - b.velocity).norm() <= 1e-10 * sa);
    assert!((a.omega - b.omega).norm() <= 1e-10 * sa);
}

#[test]
fn two_point_masses_and_a_rod_of_point_masses_have_their_closed_forms() {
    // Two point masses (closed form): 2 kg at (3, 0, 1) and 6 kg at (-1, 0, 1): CG at
    // x = (6 - 6)/8 = 0, z = 1; about the CG, the reduced mass 2 x 6 / 8 = 1.5 kg at the 4 m
    // separation: I_yy = I_zz = 1.5 x 16 = 24, I_xx = 0; about the CV I_xx = 8 x 1 = 8, I_yy =
    // 2 (9 + 1) + 6 (1 + 1) = 32, I_zz = 2 x 9 + 6 x 1 = 24, I_xz = sum m x z = 6 - 6 = 0.
    let pm = |m: f64, p: [f64; 3]| ComponentMass {
        name: String::new(),
        mass_kg: m,
        position_m: Vector3::from(p),
        inertia_kg_m2: Matrix3::zeros(),
    };
    let p = combine(&[pm(2.0, [3.0, 0.0, 1.0]), pm(6.0, [-1.0, 0.0, 1.0])]);
    assert_eq!(p.cg_m, Vector3::new(0.0, 0.0, 1.0));
    assert_eq!(
        p.inertia_cg_kg_m2,
        Matrix3::from_diagonal(&Vector3::new(0.0, 24.0, 24.0))
    );
    assert_eq!(
        p.inertia_cv_kg_m2,
        Matrix3::from_diagonal(&Vector3::new(8.0, 32.0, 24.0))
    );
    // Collinear point masses alone have no inertia about their line: the Model refuses them,
    // naming the components.
    let e = Model::new(&with_masses(vec![
        component("a", 3000.0, [3.0, 0.0, 1.0], None),
        component("b", 3309.0, [-1.0, 0.0, 1.0], None),
    ]))
    .unwrap_err();
    assert_eq!(e.field, "masses");
    assert!(e.message.contains("positive definite"), "{}", e.message);
    // A rod of N = 11 point masses of 100 kg, evenly from x = -20 to 20 m on the axis, with a
    // 5,209 kg body at the CV (Ixx 275,201, Iyy = Izz 500,000 kg m^2): sum m x^2 over the rod is
    // M L^2 (N + 1) / (12 (N - 1)) = 1,100 x 40^2 x 12 / 120 = 176,000 kg m^2 (the discrete
    // rod; M L^2 / 12 as N grows), so I_yy = I_zz = 676,000 and I_xx = 275,201 about the CV,
    // which is also the CG.
    let mut comps: Vec<MassComponent> = (0..11)
        .map(|k| {
            component(
                &format!("rod{k}"),
                100.0,
                [-20.0 + 4.0 * k as f64, 0.0, 0.0],
                None,
            )
        })
        .collect();
    comps.push(component(
        "body",
        5209.0,
        [0.0; 3],
        Some(InertiaSpec {
            ixx: 275201.0,
            iyy: 500000.0,
            izz: 500000.0,
            ixy: 0.0,
            ixz: 0.0,
            iyz: 0.0,
        }),
    ));
    let rod = Model::new(&with_masses(comps)).unwrap();
    assert_eq!(rod.mass_kg(), 6309.0);
    assert!(rod.cg_m().norm() < 1e-12);
    let want = Matrix3::from_diagonal(&Vector3::new(275201.0, 676000.0, 676000.0));
    assert!(
        (rod.inertia_cv() - want).amax() <= 1e-12 * 676000.0,
        "{}",
        rod.inertia_cv()
    );
}

#[test]
fn a_mass_fore_below_has_a_positive_ixz_and_aft_below_a_negative_one() {
    // I_xz = int x z dm (body axes, z down), the convention of [mass.inertia_kg_m2]: a 500 kg
    // gondola 5 m forward and 6 m below the CV adds +500 x 5 x 6 = +15,000 kg m^2 about the CV
    // (the tensor's (x, z) entry is -I_xz); 5 m aft, -15,000. The same +15,000 written as
    // [mass] ixz about the CV gives the same tensor.
    let body = || {
        component(
            "body",
            5809.0,
            [0.0; 3],
            Some(InertiaSpec {
                ixx: 275201.0,
                iyy: 850900.0,
                izz: 649699.0,
                ixy: 0.0,
                ixz: 0.0,
                iyz: 0.0,
            }),
        )
    };
    let fore = Model::new(&with_masses(vec![
        body(),
        component("gondola", 500.0, [5.0, 0.0, 6.0], None),
    ]))
    .unwrap();
    let aft = Model::new(&with_masses(vec![
        body(),
        component("gondola", 500.0, [-5.0, 0.0, 6.0], None),
    ]))
    .unwrap();
    assert!(
        close(fore.inertia_cv()[(0, 2)], -15000.0, 15000.0),
        "{}",
        fore.inertia_cv()[(0, 2)]
    );
    assert!(close(aft.inertia_cv()[(0, 2)], 15000.0, 15000.0));
    // About the CG the reduced mass 5809 x 500 / 6309 at (+-5, 6) m from the body.
    let mu = 5809.0 * 500.0 / 6309.0;
    assert!(close(fore.inertia_cg()[(0, 2)], -mu * 30.0, 15000.0));
    assert!(close(aft.inertia_cg()[(0, 2)], mu * 30.0, 15000.0));
    let mut s = common::skyship_spec();
    let ms = s.mass.as_mut().unwrap();
    ms.inertia_about = airship_core::vehicle::InertiaPoint::Cv;
    ms.cg_m = fore.cg_m().into();
    ms.inertia_kg_m2 = inertia_spec(fore.inertia_cv());
    assert!(ms.inertia_kg_m2.ixz > 0.0);
    assert_same_mass_model(&Model::new(&s).unwrap(), &fore);
}

#[test]
fn a_vehicle_in_the_nose_datum_equals_the_same_vehicle_in_the_cv_datum() {
    // The Skyship-500 with products of inertia (ixy 1,000, ixz 20,000, iyz -500 kg m^2) and an
    // off-centre CG, written again from the nose (x aft = CV station - x, z up = -z; the turn
    // about y keeps I_xz and flips I_xy and I_yz), thrusters included; and the same for a
    // [[masses]] vehicle. Model-level equality to 1e-12 relative (the conversion rounds).
    let mut cv = common::skyship_spec();
    {
        let ms = cv.mass.as_mut().unwrap();
        ms.cg_m = [0.7, 0.2, 5.18];
        ms.inertia_kg_m2.ixy = 1000.0;
        ms.inertia_kg_m2.ixz = 20000.0;
        ms.inertia_kg_m2.iyz = -500.0;
    }
    let a = Model::new(&cv).unwrap();
    let st = a.hull().cv_from_nose_m;
    let to_nose = |p: [f64; 3]| [st - p[0], p[1], -p[2]];
    let mut nose = cv.clone();
    nose.datum = Datum::Nose;
    {
        let ms = nose.mass.as_mut().unwrap();
        ms.cg_m = to_nose(ms.cg_m);
        ms.inertia_kg_m2.ixy = -1000.0;
        ms.inertia_kg_m2.iyz = 500.0;
    }
    for t in &mut nose.thrusters {
        t.position_m = to_nose(t.position_m);
    }
    let b = Model::new(&nose).unwrap();
    assert_same_mass_model(&a, &b);
    assert!(a.inertia_cv()[(0, 1)] != 0.0 && a.inertia_cv()[(1, 2)] != 0.0);
    let u = Inputs {
        thrust_n: 6000.0,
        vectoring_rad: 0.5,
        ..Default::default()
    };
    let s = State {
        velocity_m_s: Vector3::new(8.0, 0.0, 0.3),
        ..State::rest()
    };
    let (ta, tb) = (a.terms(&s, &u).thrust, b.terms(&s, &u).thrust);
    assert!(ta.moment.norm() > 1000.0, "the thrusters have a moment arm");
    assert!(
        (ta.force - tb.force).norm() + (ta.moment - tb.moment).norm() <= 1e-12 * ta.moment.norm()
    );
    for (x, y) in a.thrusters().iter().zip(b.thrusters()) {
        assert!((x.position_m - y.position_m).norm() <= 1e-12 * st);
    }
    // [[masses]] in both datums: a gondola fore-below with its own products.
    let gondola_inertia = |ixy: f64, iyz: f64| InertiaSpec {
        ixx: 2000.0,
        iyy: 3000.0,
        izz: 2500.0,
        ixy,
        ixz: 300.0,
        iyz,
    };
    let body = |p: [f64; 3]| component("body", 5809.0, p, Some(inertia_spec(&a.inertia_cg())));
    let mc = with_masses(vec![
        body([0.0, 0.0, 4.0]),
        component(
            "gondola",
            500.0,
            [5.0, 0.5, 6.0],
            Some(gondola_inertia(100.0, -50.0)),
        ),
    ]);
    let mut mn = mc.clone();
    mn.datum = Datum::Nose;
    mn.masses = vec![
        body(to_nose([0.0, 0.0, 4.0])),
        component(
            "gondola",
            500.0,
            to_nose([5.0, 0.5, 6.0]),
            Some(gondola_inertia(-100.0, 50.0)),
        ),
    ];
    // The body's own tensor has products too: flip them for the nose axes.
    mn.masses[0].inertia_kg_m2.as_mut().unwrap().ixy *= -1.0;
    mn.masses[0].inertia_kg_m2.as_mut().unwrap().iyz *= -1.0;
    for t in &mut mn.thrusters {
        t.position_m = to_nose(t.position_m);
    }
    let (c, d) = (Model::new(&mc).unwrap(), Model::new(&mn).unwrap());
    assert_same_mass_model(&c, &d);
    let (gc, gd) = (&c.mass_components()[1], &d.mass_components()[1]);
    assert!((gc.position_m - gd.position_m).norm() <= 1e-12 * st);
    assert!((gc.inertia_kg_m2 - gd.inertia_kg_m2).amax() == 0.0);
    assert!(
        (c.from_nose(&gc.position_m) - Vector3::from(to_nose([5.0, 0.5, 6.0]))).norm()
            <= 1e-12 * st
    );
}

fn expect_err(spec: &VehicleSpec, field: &str, words: &str) {
    let e = Model::new(spec).unwrap_err();
    assert_eq!(e.field, field, "{e}");
    assert!(e.message.contains(words), "{e}");
}

#[test]
fn bad_components_are_refused_naming_the_field() {
    let good = || {
        vec![
            component(
                "body",
                5809.0,
                [0.0; 3],
                Some(InertiaSpec {
                    ixx: 3e5,
                    iyy: 8e5,
                    izz: 6e5,
                    ixy: 0.0,
                    ixz: 0.0,
                    iyz: 0.0,
                }),
            ),
            component("gondola", 500.0, [0.0, 0.0, 6.0], None),
        ]
    };
    assert!(Model::new(&with_masses(good())).is_ok());
    // Both, or neither.
    let mut both = with_masses(good());
    both.mass = common::skyship_spec().mass;
    expect_err(&both, "masses", "exactly one");
    expect_err(&with_masses(vec![]), "mass", "exactly one");
    let edit = |f: &dyn Fn(&mut Vec<MassComponent>)| {
        let mut c = good();
        f(&mut c);
        with_masses(c)
    };
    expect_err(
        &edit(&|c| c[1].mass_kg = f64::NAN),
        "masses[1].mass_kg",
        "finite",
    );
    expect_err(
        &edit(&|c| c[1].mass_kg = -1.0),
        "masses[1].mass_kg",
        "negative",
    );
    expect_err(
        &edit(&|c| c[1].position_m[2] = f64::INFINITY),
        "masses[1].position_m[2]",
        "finite",
    );
    expect_err(
        &edit(&|c| c[1].position_m[2] = 14.5),
        "masses[1].position_m",
        "more than the hull's diameter",
    );
    // A gondola may hang below the hull (the Skyship-500's radius is 7 m: 10 m below the axis is
    // accepted), but the whole ship's CG must lie within it: everything 10 m below puts it there.
    assert!(Model::new(&edit(&|c| c[1].position_m[2] = 10.0)).is_ok());
    expect_err(
        &edit(&|c| {
            c[0].position_m[2] = 10.0;
            c[1].position_m[2] = 10.0;
        }),
        "masses",
        "the components' CG lies 10 m from the hull's axis, outside the hull",
    );
    expect_err(
        &edit(&|c| c[1].position_m[0] = 40.0),
        "masses[1].position_m[0]",
        "outside the hull",
    );
    expect_err(
        &edit(&|c| c[0].inertia_kg_m2.as_mut().unwrap().izz = 2e6),
        "masses[0].inertia_kg_m2",
        "triangle",
    );
    expect_err(
        &edit(&|c| c[0].inertia_kg_m2.as_mut().unwrap().ixz = 5e5),
        "masses[0].inertia_kg_m2",
        "semi-definite",
    );
    expect_err(
        &edit(&|c| c[0].inertia_kg_m2.as_mut().unwrap().ixx = -1.0),
        "masses[0].inertia_kg_m2.ixx",
        "negative",
    );
    expect_err(
        &edit(&|c| c[0].inertia_kg_m2.as_mut().unwrap().iyz = f64::NAN),
        "masses[0].inertia_kg_m2.iyz",
        "finite",
    );
    // A zero mass is allowed (an empty ballonet), with no inertia of its own.
    assert!(Model::new(&edit(&|c| c[1].mass_kg = 0.0)).is_ok());
    expect_err(
        &edit(&|c| {
            c[1].mass_kg = 0.0;
            c[1].inertia_kg_m2 = c[0].inertia_kg_m2.clone();
        }),
        "masses[1].inertia_kg_m2.ixx",
        "zero mass",
    );
    expect_err(
        &edit(&|c| {
            c.iter_mut().for_each(|c| {
                c.mass_kg = 0.0;
                c.inertia_kg_m2 = None;
            })
        }),
        "masses",
        "greater than zero",
    );
    // Huge masses: the sum overflows; named, no panic.
    expect_err(
        &edit(&|c| {
            c[0].mass_kg = 1e308;
            c[1].mass_kg = 1.7e308;
            c[0].inertia_kg_m2 = None;
        }),
        "masses[1].mass_kg",
        "far too large",
    );
}
