#!/usr/bin/env python3
"""Run JSBSim (ZLT-NT from reset00) and airship (Skyship-500, every term on) for 600 s of
simulated time at 120 Hz each, neither writing output, 5 times alternately. Report, for each, the
median simulated seconds per wall-clock second timed two ways (whole process including start-up,
and stepping only, as each program measures its own stepping loop) and the peak memory (max RSS of
the process); then the same for our adaptive integrator at the loosest tolerance whose final state
matches the 120 Hz RK4 run to 1e-6. The last line is the ratio ours/JSBSim.

Usage: compare_jsbsim.py PATH/TO/airship [--repeats N]
"""
import json
import os
import statistics
import subprocess
import sys
import time

AIRSHIP = sys.argv[1]
REPEATS = int(sys.argv[sys.argv.index("--repeats") + 1]) if "--repeats" in sys.argv else 5
DURATION = 600.0
STEP = 1.0 / 120.0

JSBSIM_CHILD = r"""
import json, sys, time
import jsbsim
fdm = jsbsim.FGFDMExec(jsbsim.get_default_root_dir())
fdm.set_debug_level(0)
fdm.load_model("ZLT-NT")
fdm.load_ic("reset00", True)
fdm.disable_output()
fdm.set_dt(1.0 / 120.0)
fdm.run_ic()
n = 0
t0 = time.perf_counter()
while fdm.get_sim_time() < %r - 1e-9:
    fdm.run()
    n += 1
wall = time.perf_counter() - t0
print(json.dumps({"steps": n, "sim_s": fdm.get_sim_time(), "stepping_wall_s": wall}))
""" % DURATION


def run(cmd):
    """Run a child; return (whole-process wall s, max RSS MiB, its JSON output)."""
    t0 = time.perf_counter()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    out = p.stdout.read()
    _, status, ru = os.wait4(p.pid, 0)
    wall = time.perf_counter() - t0
    p.returncode = os.waitstatus_to_exitcode(status)
    if p.returncode != 0:
        sys.exit(f"{cmd[0]} failed with exit code {p.returncode}")
    try:
        data = json.loads(out)
    except json.JSONDecodeError:  # JSBSim may print its own messages first: take the last line
        data = json.loads(out.strip().splitlines()[-1])
    return wall, ru.ru_maxrss / 1024.0, data


def ours(extra):
    return [AIRSHIP, "simulate", "--duration", str(DURATION), "--no-output", "--json", *extra]


def state_vector(fs):
    keys = ["u_m_s", "v_m_s", "w_m_s", "p_rad_s", "q_rad_s", "r_rad_s", "phi_rad", "theta_rad", "psi_rad", "north_m", "east_m", "down_m"]
    return [fs[k] for k in keys]


def rel_err(a, b):
    # Relative on each state with a unit floor in SI (m/s, rad/s, rad, m), so states that are near
    # zero in the reference are compared absolutely.
    return max(abs(x - y) / max(abs(y), 1.0) for x, y in zip(a, b))


rk4 = ["--integrator", "rk4", "--step", repr(STEP)]
results = {"jsbsim": [], "ours": []}
for _ in range(REPEATS):
    results["jsbsim"].append(run([sys.executable, "-c", JSBSIM_CHILD]))
    results["ours"].append(run(ours(rk4)))

reference = state_vector(results["ours"][0][2]["final_state"])
chosen = None
for tol in [1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 3e-9, 1e-9, 3e-10, 1e-10, 1e-11]:
    _, _, out = run(ours(["--integrator", "adaptive", "--tolerance", repr(tol), "--step", "10"]))
    err = rel_err(state_vector(out["final_state"]), reference)
    if err <= 1e-6:
        chosen = (tol, err)
        break
if chosen is None:
    sys.exit("no adaptive tolerance down to 1e-11 matched the RK4 run to 1e-6")
results["adaptive"] = [run(ours(["--integrator", "adaptive", "--tolerance", repr(chosen[0]), "--step", "10"])) for _ in range(REPEATS)]


def summary(runs):
    whole = statistics.median(DURATION / r[0] for r in runs)
    stepping = statistics.median(DURATION / r[2]["stepping_wall_s"] for r in runs)
    rss = max(r[1] for r in runs)
    return whole, stepping, rss


rows = {k: summary(v) for k, v in results.items()}
print(f"600 s of simulated time, 120 Hz, {REPEATS} alternating runs each, medians (simulated s per wall-clock s)")
print(f"{'':34} {'whole process':>14} {'stepping only':>14} {'peak RSS MiB':>13}")
labels = {"jsbsim": "JSBSim ZLT-NT (Python bindings)", "ours": "airship Skyship-500, RK4 120 Hz", "adaptive": f"airship adaptive, tol {chosen[0]:g}"}
for k, (w, s, m) in rows.items():
    print(f"{labels[k]:34} {w:14.0f} {s:14.0f} {m:13.1f}")
print(f"adaptive run matches RK4 final state to {chosen[1]:.1e} (relative, unit floor)")
j = rows["jsbsim"]
print(f"ratio ours/JSBSim: RK4 stepping {rows['ours'][1] / j[1]:.1f}x, RK4 whole process {rows['ours'][0] / j[0]:.1f}x, "
      f"adaptive stepping {rows['adaptive'][1] / j[1]:.1f}x, adaptive whole process {rows['adaptive'][0] / j[0]:.1f}x")
