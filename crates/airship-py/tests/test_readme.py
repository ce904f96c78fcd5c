"""The README's Python session runs as written (trim, linearize, control.damp, a closed loop in
Python, a 1000-run dispersion on a LocalCluster), and its results are what it claims."""

import re

import numpy as np
import pytest

from conftest import ROOT


def readme_block():
    text = (ROOT / "README.md").read_text()
    section = text[text.index("## Python\n") :]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


def test_the_readme_session_runs_as_written():
    pytest.importorskip("control")
    pytest.importorskip("distributed")
    env = {"__name__": "__readme__"}
    exec(compile(readme_block(), "README.md", "exec"), env)
    summary, history, trim = env["summary"], env["history"], env["trim"]
    # Every one of the 1000 runs flew (the dispersion is small: 0.5 % of the mass, 2 % of the
    # CG's depth) and the summary is in the table's order.
    assert len(summary["run"]) == 1000 and summary["status"].count("ok") == 1000
    assert summary["run"] == [str(i) for i in range(1, 1001)]
    # The loop held the pitch: the same disturbance flown without feedback (computed here) moves
    # the pitch at least four times as far (the criterion of test_simulate.py's doublet).
    m = env["m"]
    sim = env["airship"].Simulation(m, trim=trim, step=0.01)
    for k in range(3000):
        sim.step(elevator_deg=env["e0"] + (5.0 if 500 <= k < 900 else 0.0))
    open_loop = np.abs(sim.history()["theta_deg"] - trim["theta_deg"]).max()
    closed = np.abs(history["theta_deg"] - trim["theta_deg"]).max()
    assert closed <= 0.25 * open_loop
    # control.damp's damping ratios: every mode of the 25 kt linear model is damped (the trim
    # is reported stable, as `airship trim` says).
    assert trim["stability"]["verdict"] == "stable" and np.all(env["zeta"] > 0)
