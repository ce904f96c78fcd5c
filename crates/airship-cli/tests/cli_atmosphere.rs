//! Altitude from the outside: `airship atmosphere`, `--altitude`, vehicles in the standard
//! atmosphere with and without a `[gas]` block, `[trim] altitude_m`, and their errors.
mod common;
use std::path::Path;

fn airship(dir: &Path, args: &[&str]) -> (i32, String, String) {
    common::airship_in(dir, args)
}

const SKYSHIP: &str = include_str!("../../../vehicles/skyship500.toml");

/// The Skyship-500 in the standard atmosphere, with `extra` appended.
fn isa_skyship(dir: &Path, extra: &str) -> String {
    let text = SKYSHIP.replace(
        "air_density_kg_m3 = 1.225 # ISA sea level",
        "atmosphere = \"isa\"",
    );
    assert_ne!(text, SKYSHIP);
    let p = dir.join("isa.toml");
    std::fs::write(&p, format!("{text}\n{extra}")).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn atmosphere_json_matches_us1976_table_i() {
    let v = common::json_in(
        Path::new("."),
        &["atmosphere", "--altitudes", "0:20000:10000", "--json"],
    );
    for k in [
        "altitude_m",
        "temperature_k",
        "pressure_pa",
        "density_kg_m3",
        "speed_of_sound_m_s",
    ] {
        assert_eq!(v[k].as_array().unwrap().len(), 3, "{k}");
    }
    // U.S. Standard Atmosphere 1976, Table I (geometric altitude): 0, 10, 20 km.
    let table = [
        (288.150, 1.01325e5, 1.2250, 340.294),
        (223.252, 2.6500e4, 4.1351e-1, 299.532),
        (216.650, 5.5293e3, 8.8910e-2, 295.069),
    ];
    for (i, (t, p, rho, a)) in table.iter().enumerate() {
        let f = |k: &str| v[k][i].as_f64().unwrap();
        // The table's 5-6 printed figures (half a unit in the last, doubled).
        assert!((f("temperature_k") - t).abs() < 1e-3);
        assert!((f("pressure_pa") - p).abs() < 1e-4 * p);
        assert!((f("density_kg_m3") - rho).abs() < 1e-4 * rho);
        assert!((f("speed_of_sound_m_s") - a).abs() < 1e-3);
    }
    // ISA + 15 K at sea level: T 303.15 K, p unchanged, rho = 101325/(287.05287 x 303.15).
    let hot = common::json_in(
        Path::new("."),
        &[
            "atmosphere",
            "--altitudes",
            "0:0:1",
            "--temperature-offset",
            "15",
            "--json",
        ],
    );
    assert!((hot["temperature_k"][0].as_f64().unwrap() - 303.15).abs() < 1e-9);
    assert_eq!(hot["pressure_pa"][0], 101325.0);
    assert!((hot["density_kg_m3"][0].as_f64().unwrap() - 1.16439).abs() < 1e-5);
}

#[test]
fn atmosphere_refuses_altitudes_out_of_range() {
    let (c, out, e) = airship(
        Path::new("."),
        &["atmosphere", "--altitudes", "0:60000:10000"],
    );
    assert_eq!(c, 2);
    assert!(out.is_empty());
    assert!(e.contains("--altitudes") && e.contains("60000"), "{e}");
    let (c, _, e) = airship(
        Path::new("."),
        &[
            "atmosphere",
            "--altitudes",
            "0:1000:500",
            "--temperature-offset",
            "500",
        ],
    );
    assert_eq!(c, 2);
    assert!(e.contains("--temperature-offset"), "{e}");
}

#[test]
fn trim_at_altitude_reports_altitude_density_and_heaviness() {
    let d = tempfile::tempdir().unwrap();
    let veh = isa_skyship(d.path(), "");
    let v = common::json_in(
        d.path(),
        &[
            "trim",
            &veh,
            "--speed",
            "25kt",
            "--altitude",
            "1000",
            "--json",
        ],
    );
    assert_eq!(v["altitude_m"], 1000.0);
    // Table I: 1.1117 kg/m^3 at 1000 m.
    assert!((v["air_density_kg_m3"].as_f64().unwrap() - 1.1117).abs() < 1e-4);
    let b = &v["static_balance"];
    // Heaviness (m - rho V) g with m = 6309 kg and V = 5150 m^3 (the file's published volume,
    // to 0.01 m^3 in the fitted profile): (6309 - 1.1117 x 5150) x 9.80665 = 5724.6 N. The
    // table's 5 figures of rho (5e-5 kg/m^3) are 2.5 N of buoyancy: 5 N.
    let h = b["heaviness_n"].as_f64().unwrap();
    assert!((h - 5724.6).abs() < 5.0, "{h}");
    // A fixed-density vehicle takes the standard day's air at --altitude, and says so.
    let (c, out, e) = airship(
        d.path(),
        &["trim", "--speed", "25kt", "--altitude", "1000", "--json"],
    );
    assert_eq!(c, 0, "{e}");
    assert!(e.contains("fixed air density"), "{e}");
    let w: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(w["air_density_kg_m3"], v["air_density_kg_m3"]);
    // Without --altitude the fixed-density vehicle's output has no air keys (unchanged).
    let plain = common::json_in(d.path(), &["trim", "--speed", "25kt", "--json"]);
    assert!(plain.get("altitude_m").is_none() && plain.get("static_balance").is_none());
    let (c, _, e) = airship(
        d.path(),
        &["forces", "--speed", "10", "--altitude", "60000"],
    );
    assert_eq!(c, 2);
    assert!(e.contains("--altitude"), "{e}");
}

#[test]
fn every_static_command_takes_the_altitude() {
    let d = tempfile::tempdir().unwrap();
    let veh = isa_skyship(d.path(), "");
    let rho_2000 = 1.0066; // Table I at 2000 m
    for args in [
        vec!["forces", veh.as_str(), "--speed", "10"],
        vec!["linearize", veh.as_str(), "--speed", "10"],
        vec!["modes", veh.as_str(), "--speeds", "10:12:2"],
        vec!["bode", veh.as_str(), "--speed", "10"],
        vec!["turn", veh.as_str(), "--speed", "10", "--rudder", "5:10:5"],
        vec!["vehicle", veh.as_str()],
    ] {
        let mut a = args.clone();
        a.extend(["--altitude", "2000", "--json"]);
        let v = common::json_in(d.path(), &a);
        assert_eq!(v["altitude_m"], 2000.0, "{args:?}");
        let rho = v["air_density_kg_m3"].as_f64().unwrap();
        assert!((rho - rho_2000).abs() < 1e-4, "{args:?}: {rho}");
    }
}

#[test]
fn vehicle_with_gas_reports_fill_and_pressure_height() {
    let d = tempfile::tempdir().unwrap();
    // Structure 4540 kg; helium filling the envelope but 900 m^3 at sea level (ballonets 60 %
    // full of their 1500 m^3). Pressure height where the gas fills V: p/T = (p0/T0) (V - 900)/V;
    // V = 5150: theta = (4250/5150)^(1/4.25588) = 0.955871, H = 288.15 x 0.044129/0.0065 =
    // 1956.3 m, Z = 1956.9 m (troposphere closed form, docs/model.md).
    let gas = "[gas]\ngas = \"helium\"\nballonet_fill = 0.6\n\
               [[gas.ballonets]]\nvolume_m3 = 750.0\nposition_m = [10.0, 0.0, 3.0]\n\
               [[gas.ballonets]]\nvolume_m3 = 750.0\nposition_m = [-10.0, 0.0, 3.0]\n";
    let veh = isa_skyship(d.path(), gas).replace('\\', "/");
    let text = std::fs::read_to_string(&veh)
        .unwrap()
        .replace("total_kg = 6309.0", "total_kg = 4540.0");
    std::fs::write(&veh, text).unwrap();
    let v = common::json_in(d.path(), &["vehicle", &veh, "--json"]);
    let g = &v["static_balance"]["gas"];
    assert_eq!(g["regime"], "ballonets");
    assert!((g["ballonet_fill"].as_f64().unwrap() - 0.6).abs() < 1e-9);
    // The fitted hull is 5150 m^3 to 0.01 m^3, so 1 m of tolerance on the closed form.
    let ph = g["pressure_height_m"].as_f64().unwrap();
    assert!((ph - 1956.9).abs() < 1.0, "{ph}");
    // Above the pressure height: venting, reported on stderr.
    let (c, out, e) = airship(d.path(), &["vehicle", &veh, "--altitude", "2500", "--json"]);
    assert_eq!(c, 0, "{e}");
    let w: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(w["static_balance"]["gas"]["regime"], "venting");
    assert_eq!(w["static_balance"]["gas"]["ballonet_fill"], 0.0);
    let (c, _, e) = airship(d.path(), &["vehicle", &veh, "--altitude", "2500"]);
    assert_eq!(c, 0);
    assert!(e.contains("vented"), "{e}");
    // The trim at altitude reports the heaviness there.
    let t = common::json_in(
        d.path(),
        &[
            "trim",
            &veh,
            "--speed",
            "25kt",
            "--altitude",
            "1000",
            "--json",
        ],
    );
    assert!(t["static_balance"]["heaviness_n"].is_number());
    assert_eq!(t["static_balance"]["altitude_m"], 1000.0);
}

#[test]
fn gas_and_environment_errors_name_the_field() {
    let d = tempfile::tempdir().unwrap();
    for (extra, field) in [
        (
            "[gas]\ngas = \"helium\"\nmass_kg = 800.0\nballonet_fill = 0.5\n",
            "gas.ballonet_fill",
        ),
        ("[gas]\nmass_kg = 800.0\n", "gas.gas"),
        (
            "[gas]\nmolar_mass_kg_mol = 4.0\nmass_kg = 800.0\n",
            "gas.molar_mass_kg_mol",
        ),
        (
            "[gas]\ngas = \"helium\"\nmass_kg = 800.0\nenvelope_volume_m3 = 9000.0\n",
            "gas.envelope_volume_m3",
        ),
        (
            "[gas]\ngas = \"helium\"\nmass_kg = 800.0\npurity = 1.5\n",
            "gas.purity",
        ),
    ] {
        let veh = isa_skyship(d.path(), extra);
        let (c, out, e) = airship(d.path(), &["vehicle", &veh]);
        assert_eq!(c, 2, "{extra}");
        assert!(out.is_empty());
        assert!(
            e.contains(&format!("`{field}`")) && e.contains("isa.toml"),
            "{e}"
        );
    }
    // Both, or neither, of the density and the atmosphere.
    let both = SKYSHIP.replace(
        "air_density_kg_m3 = 1.225 # ISA sea level",
        "air_density_kg_m3 = 1.225\natmosphere = \"isa\"",
    );
    let p = d.path().join("both.toml");
    std::fs::write(&p, both).unwrap();
    let (c, _, e) = airship(d.path(), &["vehicle", p.to_str().unwrap()]);
    assert_eq!(c, 2);
    assert!(
        e.contains("environment.atmosphere") && e.contains("both.toml"),
        "{e}"
    );
    // A gas block needs the standard atmosphere.
    let p = d.path().join("fixedgas.toml");
    std::fs::write(
        &p,
        format!("{SKYSHIP}\n[gas]\ngas = \"helium\"\nmass_kg = 800.0\n"),
    )
    .unwrap();
    let (c, _, e) = airship(d.path(), &["vehicle", p.to_str().unwrap()]);
    assert_eq!(c, 2);
    assert!(e.contains("`gas`") && e.contains("isa"), "{e}");
}

#[test]
fn a_scenario_trimmed_at_altitude_starts_and_flies_there() {
    let d = tempfile::tempdir().unwrap();
    let veh = isa_skyship(d.path(), "");
    let sc = format!(
        "name = \"high\"\nvehicle = \"{}\"\nduration_s = 5.0\n[trim]\nspeed_m_s = 12.861\naltitude_m = 1500.0\n",
        veh.replace('\\', "/")
    );
    std::fs::write(d.path().join("high.toml"), sc).unwrap();
    let v = common::json_in(d.path(), &["simulate", "high.toml", "--json"]);
    // Trimmed there and flown in the air there: 5 s later it is still within a metre of it.
    let down = v["final_state"]["down_m"].as_f64().unwrap();
    assert!((down + 1500.0).abs() < 1.0, "{down}");
    // The same at sea level differs (another density, another trim).
    let sea = format!(
        "name = \"low\"\nvehicle = \"{}\"\nduration_s = 5.0\n[trim]\nspeed_m_s = 12.861\n",
        veh.replace('\\', "/")
    );
    std::fs::write(d.path().join("low.toml"), sea).unwrap();
    let w = common::json_in(d.path(), &["simulate", "low.toml", "--json"]);
    assert_ne!(v["trim_elevator_deg"], w["trim_elevator_deg"]);
    // Out of the atmosphere's range, or both ways of giving the altitude: refused.
    for (block, field) in [
        ("altitude_m = 60000.0\n", "trim.altitude_m"),
        (
            "altitude_m = 100.0\nposition_ned_m = [0.0, 0.0, -100.0]\n",
            "trim.altitude_m",
        ),
    ] {
        let sc = format!(
            "name = \"bad\"\nvehicle = \"{}\"\nduration_s = 5.0\n[trim]\nspeed_m_s = 12.861\n{block}",
            veh.replace('\\', "/")
        );
        std::fs::write(d.path().join("bad.toml"), sc).unwrap();
        let (c, _, e) = airship(d.path(), &["simulate", "bad.toml"]);
        assert_eq!(c, 2);
        assert!(e.contains(field), "{e}");
    }
}
