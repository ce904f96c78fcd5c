"""Bad input raises the package's exceptions with the file, field and line, never a crash.
Each expected line is the line of the file written here that holds the bad value."""

import pytest

import airship
from conftest import ROOT


def lotte_with(old, new):
    text = (ROOT / "vehicles" / "lotte.toml").read_text()
    assert old in text
    return text.replace(old, new, 1)


def line_of(text, needle):
    return next(i + 1 for i, l in enumerate(text.splitlines()) if needle in l)


def test_a_validation_error_names_file_field_and_line(tmp_path, cli):
    base = (ROOT / "vehicles" / "lotte.toml").read_text()
    key = next(l for l in base.splitlines() if l.strip().startswith("total_kg"))
    text = lotte_with(key, "total_kg = -5.0")
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(airship.VehicleError) as e:
        airship.Vehicle.from_file(path)
    assert e.value.file == str(path)
    assert e.value.field == "mass.total_kg"
    assert e.value.line == line_of(text, "total_kg = -5.0")
    # The message is the CLI's.
    p = __import__("subprocess").run([__import__("conftest").cli_path(), "vehicle", str(path)], capture_output=True, text=True)
    assert p.returncode == 2 and str(e.value) in p.stderr


def test_a_syntax_error_names_the_line_and_key():
    text = lotte_with('name = "', 'name == "')
    with pytest.raises(airship.VehicleError) as e:
        airship.Vehicle.from_toml(text, name="mine.toml")
    assert e.value.file == "mine.toml"
    assert e.value.line == line_of(text, 'name == "')


def test_an_unknown_field_names_its_path():
    text = lotte_with("total_kg", "total_kgx")
    with pytest.raises(airship.VehicleError) as e:
        airship.Vehicle.from_toml(text)
    assert e.value.file == "<string>"
    assert e.value.field == "mass.total_kgx"
    assert e.value.line == line_of(text, "total_kgx")


def test_missing_files_and_unknown_builtins(tmp_path):
    with pytest.raises(airship.VehicleError) as e:
        airship.Vehicle.from_file(tmp_path / "none.toml")
    assert e.value.file == str(tmp_path / "none.toml")
    with pytest.raises(airship.VehicleError, match="skyship500"):
        airship.Vehicle.builtin("zeppelin")
    with pytest.raises(airship.ScenarioError):
        airship.simulate(str(tmp_path / "none.toml"))


def test_a_scenario_error_names_file_field_and_line(tmp_path):
    text = 'name = "x"\nvehicle = "skyship500"\nduration_s = 5.0\n[trim]\nspeed_m_s = 500.0\n'
    path = tmp_path / "s.toml"
    path.write_text(text)
    with pytest.raises(airship.ScenarioError) as e:
        airship.simulate(str(path))
    assert (e.value.file, e.value.field, e.value.line) == (str(path), "trim.speed_m_s", 5)
    with pytest.raises(airship.ScenarioError) as e:
        airship.simulate(text)
    assert (e.value.file, e.value.field, e.value.line) == ("<string>", "trim.speed_m_s", 5)


def test_a_scenario_with_a_bad_vehicle_names_the_vehicle_file(tmp_path):
    base = (ROOT / "vehicles" / "lotte.toml").read_text()
    key = next(l for l in base.splitlines() if l.strip().startswith("total_kg"))
    veh = tmp_path / "v.toml"
    veh.write_text(lotte_with(key, "total_kg = -5.0"))
    scen = tmp_path / "s.toml"
    scen.write_text('name = "x"\nvehicle = "v.toml"\nduration_s = 5.0\n[trim]\nspeed_m_s = 5.0\n')
    with pytest.raises(airship.VehicleError) as e:
        airship.simulate(str(scen))
    assert e.value.field == "mass.total_kg" and e.value.file.endswith("v.toml")


def test_bad_arguments():
    m = airship.Model(airship.Vehicle.builtin("skyship500"))
    with pytest.raises(ValueError):
        m.forces(151.0)
    with pytest.raises(TypeError, match="not a control"):
        m.forces(10.0, flaps_deg=3.0)
    with pytest.raises(ValueError):
        m.trim(10.0, aids=("force_q",))
    with pytest.raises(ValueError):
        m.bode(10.0, "elevator", "nosuch", [1.0])
    with pytest.raises(ValueError):
        airship.Simulation(m, trim=10.0, step=0.0)
    with pytest.raises(ValueError):
        airship.Simulation(m)
    sim = airship.Simulation(m, trim=10.0)
    with pytest.raises(ValueError):
        sim.step(elevator_deg=float("nan"))
    with pytest.raises(ValueError):
        m.derivative([1.0, 2.0])


def test_no_trim_is_a_trim_error():
    # The ellipsoid has no thrusters and no flaps: a 10 deg climb at 10 m/s has no equilibrium
    # without aids (the CLI says the same, exit 2).
    m = airship.Model(airship.Vehicle.builtin("ellipsoid"))
    with pytest.raises(airship.TrimError):
        m.trim(10.0, climb_deg=10.0)


def test_a_diverging_flight_is_a_simulation_error():
    m = airship.Model(airship.Vehicle.builtin("skyship500"))
    sim = airship.Simulation(m, initial=[1e300, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0])
    with pytest.raises(airship.SimulationError):
        sim.step()


def test_errors_are_airship_errors_and_pickle_with_their_location():
    import pickle

    e = airship.VehicleError("f: line 3: field `a.b`: bad", file="f", field="a.b", line=3, problem="bad")
    r = pickle.loads(pickle.dumps(e))
    assert isinstance(r, airship.AirshipError)
    assert (r.file, r.field, r.line, r.problem, str(r)) == ("f", "a.b", 3, "bad", str(e))
