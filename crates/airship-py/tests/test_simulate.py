"""Time histories against `airship simulate --out` (the CSV), Simulation.step against the CLI's
own flight, and a pitch controller written in Python closing the loop."""

import numpy as np
import pytest

import airship
from conftest import read_csv_columns, same_numbers

U25KT = 12.861  # 25 kt


@pytest.mark.parametrize("name", ["elevator_doublet", "rudder_step", "lotte_release"])
def test_simulate_is_the_cli_csv(cli, tmp_path, name):
    # RK4 runs are deterministic: every column of every row bit-identical to the CSV.
    cli("simulate", name, "--out", tmp_path)
    want = read_csv_columns(tmp_path / "time_history.csv")
    got = airship.simulate(name)
    assert list(got) == list(want)
    for k in want:
        assert same_numbers(got[k], want[k]), k


def test_simulate_takes_a_scenario_text_and_a_duration(cli, tmp_path):
    from conftest import ROOT

    text = (ROOT / "scenarios" / "elevator_doublet.toml").read_text()
    cli("simulate", "elevator_doublet", "--duration", 12, "--out", tmp_path)
    want = read_csv_columns(tmp_path / "time_history.csv")
    got = airship.simulate(text, duration=12.0)
    assert got["time_s"][-1] == 12.0
    for k in want:
        assert same_numbers(got[k], want[k]), k


HOLD = """
name = "trim_hold"
vehicle = "skyship500"
duration_s = 3.0
step_s = 0.01
output_interval_s = 0.01
[trim]
speed_m_s = 12.861
"""


def test_stepping_the_trim_is_the_cli_flight(cli, tmp_path):
    # Held at the trim's commands, a Simulation stepped from Python takes the same RK4 steps
    # (grid times k h, the same stages) as the CLI's run of a scenario that only trims: the
    # history must be the CSV bit for bit.
    scen = tmp_path / "hold.toml"
    scen.write_text(HOLD)
    cli("simulate", scen, "--out", tmp_path / "out")
    want = read_csv_columns(tmp_path / "out" / "time_history.csv")
    m = airship.Model(airship.Vehicle.builtin("skyship500"))
    sim = airship.Simulation(m, trim=U25KT, step=0.01)
    for _ in range(300):
        x = sim.step()
    assert sim.time == 3.0
    assert np.array_equal(x, sim.state) and x.shape == (13,)
    got = sim.history()
    assert list(got) == list(want)
    for k in want:
        assert same_numbers(got[k], want[k]), k


def test_state_layout_matches_the_history():
    m = airship.Model(airship.Vehicle.builtin("skyship500"))
    sim = airship.Simulation(m, trim=U25KT)
    x = sim.step(elevator_deg=0.0)
    h = sim.history()
    assert airship.STATE_LAYOUT[:3] == ["u_m_s", "v_m_s", "w_m_s"]
    assert x[0] == h["u_m_s"][-1] and x[2] == h["w_m_s"][-1]
    assert np.degrees(x[4]) == pytest.approx(h["q_deg_s"][-1], rel=1e-15)
    assert x[10] == h["north_m"][-1]
    # A unit quaternion (the integrator renormalises it every step).
    assert np.linalg.norm(x[6:10]) == pytest.approx(1.0, abs=1e-15)


def doublet(t, start=5.0, half=4.0, amplitude=5.0):
    """The built-in elevator_doublet's input (scenarios/elevator_doublet.toml): +5 deg for 4 s
    from t = 5 s, then -5 deg for 4 s."""
    if start <= t < start + half:
        return amplitude
    if start + half <= t < start + 2 * half:
        return -amplitude
    return 0.0


def fly_doublet(m, gain_deg_per_deg, duration=40.0, step=0.01):
    sim = airship.Simulation(m, trim=U25KT, step=step)
    trim = m.trim(U25KT)
    e0, theta0 = trim["controls"]["elevator_deg"], trim["theta_deg"]
    theta = []
    for k in range(int(round(duration / step))):
        pitch = np.degrees(sim.euler[1])
        # Elevator positive trailing edge down pitches the nose down, so a nose-up error
        # (pitch above the trim's) needs more elevator: a positive gain.
        sim.step(elevator_deg=e0 + doublet(k * step) + gain_deg_per_deg * (pitch - theta0))
        theta.append(np.degrees(sim.euler[1]) - theta0)
    return np.array(theta)


def test_a_python_pitch_controller_holds_attitude_through_the_doublet(cli, tmp_path):
    m = airship.Model(airship.Vehicle.builtin("skyship500"))
    theta0 = m.trim(U25KT)["theta_deg"]
    open_loop = fly_doublet(m, 0.0)
    # Without feedback the flight stepped from Python is the CLI's doublet: its largest pitch
    # excursion is that of the CLI's CSV, to the hold's timing at the doublet's edges (the
    # CLI's last stage before an edge sees the new command, the hold's does not) and the CSV's
    # 0.05 s sampling of the peak: 1 %.
    cli("simulate", "elevator_doublet", "--duration", 40, "--out", tmp_path)
    theta_cli = read_csv_columns(tmp_path / "time_history.csv")["theta_deg"] - theta0
    peak_open = np.abs(open_loop).max()
    assert peak_open == pytest.approx(np.abs(theta_cli).max(), rel=0.01)
    closed = fly_doublet(m, 30.0)
    # "Holds attitude", as a criterion: with the loop closed the doublet moves the pitch by at
    # most a quarter of the open loop's excursion, and the pitch is back at the trim's within
    # 0.05 deg at 40 s (the doublet ended at 13 s). The elevator is weak against the hull's
    # pendulum stiffness at 25 kt, so the gain is high: 30 deg of elevator per degree of pitch
    # (the commands stay within 10 deg, a third of the flaps' 30 deg limit).
    assert np.abs(closed).max() <= 0.25 * peak_open
    assert abs(closed[-1]) < 0.05


def test_adaptive_steps_agree_with_rk4():
    # Dormand-Prince (tolerance 1e-10) and RK4 at 0.01 s integrate the same flight: after 2 s
    # of a held 2 deg elevator step they agree to 1e-7 of the speed (both errors far below).
    m = airship.Model(airship.Vehicle.builtin("skyship500"))
    a = airship.Simulation(m, trim=U25KT, step=0.01)
    b = airship.Simulation(m, trim=U25KT, step=0.01, integrator="adaptive", tolerance=1e-10)
    for _ in range(200):
        xa, xb = a.step(elevator_deg=2.0), b.step(elevator_deg=2.0)
    assert np.allclose(xa, xb, rtol=0, atol=1e-7 * U25KT)
