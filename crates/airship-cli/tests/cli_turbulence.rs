//! `[turbulence]`, `[[gusts]]`, `[wind_profile]` from the outside: repeatable to the byte, seeds
//! that differ give flights that differ, bad blocks refused naming file and field, batch
//! dispersions over seeds.
mod common;
use common::{airship_in, json_in};
use std::path::Path;

fn scenario(seed: u64, extra: &str) -> String {
    format!(
        "name = \"turb\"\nvehicle = \"skyship500\"\nduration_s = 10.0\noutput_interval_s = 0.1\n\
         [trim]\nspeed_m_s = 12.861\n\
         [turbulence]\nmodel = \"von_karman\"\nintensity = \"light\"\nseed = {seed}\naltitude_m = 150.0\n{extra}"
    )
}

fn csv(dir: &Path, file: &str, out: &str) -> String {
    let (c, _, e) = airship_in(dir, &["simulate", file, "--out", out]);
    assert_eq!(c, 0, "{e}");
    std::fs::read_to_string(dir.join(out).join("time_history.csv")).unwrap()
}

#[test]
fn the_same_seed_is_byte_identical_and_another_seed_differs() {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("a.toml"), scenario(5, "")).unwrap();
    std::fs::write(d.path().join("b.toml"), scenario(6, "")).unwrap();
    let (a1, a2, b) = (
        csv(d.path(), "a.toml", "a1"),
        csv(d.path(), "a.toml", "a2"),
        csv(d.path(), "b.toml", "b"),
    );
    assert_eq!(a1, a2);
    assert_ne!(a1, b);
    // The rows end with the wind at the CV, and it is not still.
    let header = a1.lines().next().unwrap();
    assert!(header.ends_with(",saturated,wind_n_m_s,wind_e_m_s,wind_d_m_s"));
    let last = a1.lines().last().unwrap();
    let wd: f64 = last.rsplit(',').next().unwrap().parse().unwrap();
    assert!(wd != 0.0);
    // The JSON reports the air.
    let v = json_in(d.path(), &["simulate", "a.toml", "--json"]);
    assert_eq!(v["air"]["turbulence"]["model"], "von_karman");
    assert_eq!(v["air"]["turbulence"]["seed"], 5);
}

#[test]
fn without_the_blocks_nothing_changes_in_the_outputs() {
    // The built-in doublet has none of the blocks: no wind columns, no `air` key.
    let d = tempfile::tempdir().unwrap();
    let (c, _, e) = airship_in(d.path(), &["simulate", "--duration", "2", "--out", "o"]);
    assert_eq!(c, 0, "{e}");
    let t = std::fs::read_to_string(d.path().join("o/time_history.csv")).unwrap();
    assert!(t.lines().next().unwrap().ends_with(",saturated"));
    let v = json_in(d.path(), &["simulate", "--duration", "2", "--json"]);
    assert!(v.get("air").is_none());
}

#[test]
fn the_built_in_turbulence_scenario_flies_and_writes_its_plots() {
    let d = tempfile::tempdir().unwrap();
    let (c, _, e) = airship_in(
        d.path(),
        &[
            "simulate",
            "moderate_turbulence",
            "--duration",
            "20",
            "--out",
            "o",
        ],
    );
    assert_eq!(c, 0, "{e}");
    for f in ["time_history.csv", "response.svg", "response.png"] {
        assert!(d.path().join("o").join(f).exists(), "{f}");
    }
}

#[test]
fn bad_blocks_are_refused_naming_the_file_and_the_field() {
    let d = tempfile::tempdir().unwrap();
    for (name, text, want) in [
        (
            "both.toml",
            scenario(1, "sigma_m_s = 1.0\n"),
            "field `turbulence.sigma_m_s`: give either intensity or sigma_m_s",
        ),
        (
            "noalt.toml",
            scenario(1, "").replace("altitude_m = 150.0\n", ""),
            "field `turbulence.altitude_m`: missing, and the flight starts at 0 m",
        ),
        (
            "gust.toml",
            scenario(
                1,
                "[[gusts]]\ndirection_ned = [0.0, 0.0, 0.0]\namplitude_m_s = 1.0\nlength_m = 10.0\nstart_s = 1.0\n",
            ),
            "field `gusts[0].direction_ned`: must not be the zero vector",
        ),
        (
            "log.toml",
            scenario(
                1,
                "[wind_profile]\nlaw = \"log\"\nroughness_length_m = 20.0\nreference_height_m = 10.0\n",
            ),
            "field `wind_profile.roughness_length_m`: must be below reference_height_m",
        ),
        (
            "nan.toml",
            scenario(1, "").replace("intensity = \"light\"", "sigma_m_s = nan"),
            "field `turbulence.sigma_m_s`: must be a finite number",
        ),
        (
            // A scale of 1e-6 m made a pattern grid of 6e-8 m: 10^11 points to generate before
            // the flight began (memory exhausted, no message).
            "tiny_scale.toml",
            scenario(1, "scale_length_m = 1e-6
"),
            "field `turbulence.scale_length_m`: must be at least 1 m (the hull is sampled a few \
             metres apart; a shorter scale is not resolved), got 0.000001",
        ),
    ] {
        std::fs::write(d.path().join(name), text).unwrap();
        let (c, _, e) = airship_in(d.path(), &["simulate", name, "--out", "x"]);
        assert_eq!(c, 2, "{name}: {e}");
        assert!(e.contains(name) && e.contains(want), "{name}: {e}");
        assert!(!d.path().join("x").exists());
    }
    // An unknown key is refused by name too.
    std::fs::write(d.path().join("typo.toml"), scenario(1, "sigma = 1.0\n")).unwrap();
    let (c, _, e) = airship_in(d.path(), &["simulate", "typo.toml"]);
    assert_eq!(c, 2);
    assert!(e.contains("typo.toml") && e.contains("sigma"), "{e}");
}

#[test]
fn batch_disperses_over_turbulence_seeds() {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("t.toml"), scenario(1, "")).unwrap();
    std::fs::write(
        d.path().join("seeds.csv"),
        "run,turbulence.seed\na,1\nb,2\nc,1\n",
    )
    .unwrap();
    let (c, out, e) = airship_in(d.path(), &["batch", "t.toml", "--variations", "seeds.csv"]);
    assert_eq!(c, 0, "{e}");
    let rows: Vec<&str> = out.lines().skip(1).collect();
    assert_eq!(rows.len(), 3);
    let tail = |r: &str| r.split_once(',').unwrap().1.to_string();
    // Seed 1 twice: the same numbers; seed 2: others.
    assert_eq!(tail(rows[0]), tail(rows[2]));
    assert_ne!(tail(rows[0]), tail(rows[1]));
    // The seed of the file is the one the table's seed-1 rows reproduce.
    let (c, single, e) = airship_in(d.path(), &["batch", "t.toml"]);
    assert_eq!(c, 0, "{e}");
    assert_eq!(tail(single.lines().nth(1).unwrap()), tail(rows[0]));
    // A seed column on a scenario without turbulence, or a seed that is not a whole number.
    std::fs::write(d.path().join("frac.csv"), "run,turbulence.seed\na,1.5\n").unwrap();
    let (c, _, e) = airship_in(d.path(), &["batch", "t.toml", "--variations", "frac.csv"]);
    assert_eq!(c, 2, "{e}");
    assert!(
        e.contains("frac.csv") && e.contains("turbulence.seed"),
        "{e}"
    );
    let (c, _, e) = airship_in(
        d.path(),
        &["batch", "elevator_doublet", "--variations", "seeds.csv"],
    );
    assert_eq!(c, 2, "{e}");
    assert!(e.contains("no [turbulence] block"), "{e}");
}

#[test]
fn a_trim_at_altitude_was_taken_to_start_at_the_ground_for_the_wind_profile_and_turbulence() {
    // Regression: the scenario's air took a [trim] start to be at h = 0 even with
    // `[trim] altitude_m`, so (1) a [wind_profile] trimmed the ship in the profile's zero wind at
    // the ground and then flew it in the wind at its real height, and (2) [turbulence] without
    // altitude_m was refused as starting at 0 m. Trimmed at 100 m in a 5 m/s north wind given at
    // 10 m with the 1/7 power law, the wind at the CV is 5 (100/10)^(1/7) = 6.9487 m/s (closed
    // form), and the trim in that wind is (nearly) an equilibrium: the airspeed stays at the
    // trim's 12.861 m/s within 1e-3 m/s. Not exactly: the trim sees the CV's wind everywhere,
    // while the flight's fins and hull panels above and below the CV see the profile's shear
    // (measured drift 1.9e-5 m/s over 10 s). Before the fix the airspeed fell to 5.9-6.8 m/s.
    let d = tempfile::tempdir().unwrap();
    std::fs::write(
        d.path().join("p.toml"),
        "name = \"p\"\nvehicle = \"skyship500\"\nduration_s = 10.0\noutput_interval_s = 0.5\n\
         wind_ned_m_s = [5.0, 0.0, 0.0]\n[trim]\nspeed_m_s = 12.861\naltitude_m = 100.0\n\
         [wind_profile]\nlaw = \"power\"\nexponent = 0.14285714285714285\nreference_height_m = 10.0\n",
    )
    .unwrap();
    let text = csv(d.path(), "p.toml", "p");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let (va, wn) = (col("airspeed_m_s"), col("wind_n_m_s"));
    let expected_wind = 5.0 * 10f64.powf(1.0 / 7.0);
    for (i, l) in lines.enumerate() {
        let x: Vec<f64> = l.split(',').map(|v| v.parse().unwrap()).collect();
        if i == 0 {
            // At exactly 100 m. 1e-8 relative: the profile's power is the core's own
            // platform-independent arithmetic (turbulence.rs), not libm's powf (3e-10 apart).
            // Later rows move with the ship's sub-millimetre drift in height.
            assert!(
                (x[wn] - expected_wind).abs() < 1e-8 * expected_wind,
                "wind {}",
                x[wn]
            );
        }
        assert!((x[va] - 12.861).abs() < 1e-3, "airspeed {}", x[va]);
    }
    // Turbulence without altitude_m takes the trim's 100 m.
    std::fs::write(
        d.path().join("t.toml"),
        "name = \"t\"\nvehicle = \"skyship500\"\nduration_s = 5.0\n[trim]\nspeed_m_s = 12.861\n\
         altitude_m = 100.0\n[turbulence]\nmodel = \"dryden\"\nintensity = \"light\"\n",
    )
    .unwrap();
    let v = json_in(d.path(), &["simulate", "t.toml", "--json"]);
    assert_eq!(v["air"]["turbulence"]["altitude_m"], 100.0, "{}", v["air"]);
}

#[test]
fn the_flight_air_forwarded_the_fields_own_answer_at_body_points() {
    // `FlightAir` wraps the scenario's field; a method it does not forward falls back to the
    // trait's default (each point in NED, turned into body axes), which gives the same air in
    // other rounding and at several times the cost. Bit for bit the field's own answer.
    use airship_cli::commands::flight::FlightAir;
    use airship_core::atmosphere::Atmosphere;
    use airship_core::turbulence::{self, Intensity, SpectrumModel, TurbulenceSpec, TurbulentAir};
    use airship_core::{Environment, State};
    use nalgebra::{UnitQuaternion, Vector3};
    let field = turbulence::WindField {
        atmosphere: Atmosphere::Fixed { density_kg_m3: 1.2 },
        wind_ned_m_s: Vector3::new(2.0, -1.0, 0.0),
        profile: None,
        turbulence: Some(TurbulenceSpec {
            model: SpectrumModel::Dryden,
            scales: turbulence::mil_scales(SpectrumModel::Dryden, Intensity::Severe, 300.0)
                .unwrap(),
            seed: 4,
        }),
        reference_altitude_m: 300.0,
        gusts: vec![],
    };
    let start = State {
        velocity_m_s: Vector3::new(12.0, 0.0, 0.0),
        position_ned_m: Vector3::new(0.0, 0.0, -300.0),
        ..State::rest()
    };
    let air = TurbulentAir::new(&field, &start, 40.0).unwrap();
    let attitude = UnitQuaternion::from_euler_angles(0.1, 0.05, 0.7);
    let offsets: Vec<Vector3<f64>> = (0..7)
        .map(|k| Vector3::new(-20.0 + 6.0 * k as f64, 1.0, -2.0))
        .collect();
    let p = Vector3::new(30.0, -10.0, -300.0);
    let mut want = vec![(0.0, Vector3::zeros()); 7];
    let mut got = want.clone();
    air.density_and_body_wind_at(&p, &attitude, &offsets, 1.5, &mut want);
    FlightAir::Field(Box::new(air))
        .density_and_body_wind_at(&p, &attitude, &offsets, 1.5, &mut got);
    assert_eq!(format!("{got:?}"), format!("{want:?}"));
}
