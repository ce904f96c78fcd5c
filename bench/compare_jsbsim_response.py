#!/usr/bin/env python3
"""Fly JSBSim 1.3.x's ZLT-NT and our vehicles/zeppelin_nt.toml at the same speeds and print a
side-by-side markdown table of their responses (docs/zeppelin-nt.md discusses it).

Rows, at 12.5, 15, 20 and 25 m/s (the turn at 15 m/s only):
  - level-flight thrust and trim incidence (alpha);
  - straight-flight yaw divergence: ours, the real part of the unstable lateral eigenvalue from
    `airship modes`; JSBSim's, the growth rate of the yaw rate in a zero-rudder straight run fitted
    as r(t) = a + b exp(lambda t), and the yaw rate it reaches after 60 s (the drift);
  - the steady turn at +10 deg rudder at 15 m/s: yaw rate, radius, sideslip; ours from `airship turn`,
    JSBSim's from 400 s with speed, altitude and envelope-pressure holds (its FCS also drives the
    electric lateral thruster from the rudder channel, as it does in flight);
  - the pitch oscillation's period and damping ratio: ours from `airship modes`; JSBSim's from a fit
    of a damped sinusoid to the pitch rate after an elevator doublet (thrust command and rudder
    held, elevator otherwise at its trim value);
  - the same turn flown: ours, scenarios/zeppelin_nt_turn.toml (trim at 15 m/s, +10 deg rudder at
    10 s, PI speed and altitude holds, 460 s), the yaw rate fitted over the last 60 s like JSBSim's;
  - a flight under holds: a +30 deg heading change at 15 m/s with speed, altitude and heading held,
    300 s; ours scenarios/zeppelin_nt_holds.toml, JSBSim's with this script's holds (heading target
    moved by 30 deg). Reported: the time to come within 1 deg of the new heading, the overshoot, the
    largest altitude and airspeed excursions after the first 60 s, the peak yaw rate.

How JSBSim's ZLT-NT is made to fly: `reset00`, then 150 ft above the ground (the car's gear is
below the hull at 20 ft), the weigh-off ballast inertia/pointmass-weight-lbs[0] = 2500 (as the
package's moored script sets it), fcs/static-trim-cmd-norm = 0.15 (CG under the centre of
buoyancy), all engines running at 1250 rpm with the same blade-pitch command (the speed hold), and
both ballonets holding 500 Pa of envelope pressure (otherwise its envelope drag factor grows up to
x20 as the pressure falls). Altitude is held by the elevator, heading by the rudder (except in the
runs that measure the free response).

Usage: compare_jsbsim_response.py PATH/TO/airship [--vehicle FILE] [--json OUT]
"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np
from scipy.optimize import curve_fit

import jsbsim

FT = 0.3048
LBF = 4.4482216152605
DT = 1.0 / 120.0
SPEEDS = [12.5, 15.0, 20.0, 25.0]
HEADING_STEP_DEG = 30.0
HOLDS_DURATION_S = 300.0
TURN_SPEED = 15.0
TURN_RUDDER_DEG = 10.0
RUDDER_MAX_DEG = 20.0  # JSBSim: fcs/yaw-trim-cmd-norm = 1 is 0.3491 rad of rudder
ELEVATOR_MAX_DEG = 20.0
PRESSURE_PSF = 500.0 / 47.880259  # 500 Pa

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def arg(name, default=None):
    return sys.argv[sys.argv.index(name) + 1] if name in sys.argv else default


AIRSHIP = sys.argv[1]
VEHICLE = arg("--vehicle", os.path.join(ROOT, "vehicles", "zeppelin_nt.toml"))
JSON_OUT = arg("--json")


# ---------------------------------------------------------------- JSBSim ----------------------

class quiet_stdout:
    """JSBSim prints its start-up banner and the model's warnings with C++ streams: silence fd 1/2."""

    def __enter__(self):
        sys.stdout.flush()
        self.saved = [os.dup(1), os.dup(2)]
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, 1)
        os.dup2(null, 2)
        os.close(null)

    def __exit__(self, *exc):
        os.dup2(self.saved[0], 1)
        os.dup2(self.saved[1], 2)
        for fd in self.saved:
            os.close(fd)


class NT:
    """JSBSim's ZLT-NT with the holds the comparison needs."""

    def __init__(self, speed):
        with quiet_stdout():
            self.fdm = fdm = jsbsim.FGFDMExec(jsbsim.get_default_root_dir())
            fdm.set_debug_level(0)
            fdm.load_model("ZLT-NT")
            fdm.load_ic("reset00", True)
        fdm["ic/h-agl-ft"] = 150.0
        fdm["ic/u-fps"] = speed / FT
        fdm.set_dt(DT)
        fdm.run_ic()
        fdm["inertia/pointmass-weight-lbs[0]"] = 2500.0
        fdm["fcs/static-trim-cmd-norm"] = 0.15
        fdm["propulsion/set-running"] = -1
        for i in range(3):
            fdm[f"fcs/mixture-cmd-norm[{i}]"] = 1.0
            fdm[f"fcs/propeller-speed-cmd-norm[{i}]"] = 1.0
        self.speed = speed
        self.h_ref = fdm["position/h-sl-ft"] * FT
        self.psi_ref = fdm["attitude/psi-rad"]
        self.thr_i = 0.5
        self.el_i = 0.0
        self.thr = 0.5
        self.hold_speed = True
        self.hold_altitude = True
        self.hold_heading = True
        self.elevator_cmd = 0.0  # normalised, used when the altitude hold is off
        self.rudder_cmd = 0.0  # normalised, used when the heading hold is off

    def __getitem__(self, k):
        return self.fdm[k]

    def t(self):
        return self.fdm.get_sim_time()

    def step(self):
        f = self.fdm
        if self.hold_speed:
            err = self.speed - f["velocities/vt-fps"] * FT
            self.thr_i = min(max(self.thr_i + 0.005 * err * DT, 0.0), 1.0)
            self.thr = min(max(self.thr_i + 0.05 * err, 0.0), 1.0)
        for i in range(3):
            f[f"fcs/thrust-cmd-norm[{i}]"] = self.thr
        if self.hold_altitude:
            dh = f["position/h-sl-ft"] * FT - self.h_ref
            self.el_i += 0.002 * dh * DT
            g = (15.0 / self.speed) ** 2  # control power grows with dynamic pressure
            el = g * (0.05 * dh + 0.1 * f["velocities/h-dot-fps"] * FT + 3.0 * f["velocities/q-rad_sec"]) + self.el_i
            self.elevator_cmd = min(max(el, -1.0), 1.0)
        f["fcs/pitch-trim-cmd-norm"] = self.elevator_cmd
        if self.hold_heading:
            dpsi = math.remainder(f["attitude/psi-rad"] - self.psi_ref, 2 * math.pi)
            self.rudder_cmd = min(max(2.0 * dpsi + 20.0 * f["velocities/r-rad_sec"], -1.0), 1.0)
        f["fcs/yaw-trim-cmd-norm"] = self.rudder_cmd
        c = min(max(0.5 * (PRESSURE_PSF - f["aero/envelope/pressure-psf"]), -1.0), 1.0)
        f["fcs/ballonet-inflation-cmd-norm[0]"] = c
        f["fcs/ballonet-inflation-cmd-norm[1]"] = c
        f.run()

    def run(self, seconds, record=None):
        rows = []
        for _ in range(int(round(seconds / DT))):
            self.step()
            if record:
                rows.append([self.t()] + [self.fdm[p] for p in record])
        return np.array(rows) if record else None

    def thrust_n(self):
        return sum(self.fdm[f"propulsion/engine[{i}]/thrust-lbs"] for i in range(3)) * LBF


def jsb_level(speed):
    nt = NT(speed)
    nt.run(360.0)
    rec = nt.run(60.0, ["aero/alpha-deg", "fcs/elevator-pos-deg", "velocities/vt-fps",
                        "propulsion/engine[0]/thrust-lbs", "propulsion/engine[1]/thrust-lbs",
                        "propulsion/engine[2]/thrust-lbs", "velocities/r-rad_sec"])
    out = {
        "thrust_n": float(np.mean(rec[:, 4] + rec[:, 5] + rec[:, 6]) * LBF),  # mean over the last 60 s
        "thrust_spread_n": float(np.std(rec[:, 4] + rec[:, 5] + rec[:, 6]) * LBF),
        "yaw_rate_rms_deg_s": float(np.degrees(np.sqrt(np.mean(rec[:, 7] ** 2)))),
        "speed_error_m_s": float(np.max(np.abs(rec[:, 3] * FT - speed))),
        "alpha_deg": float(np.mean(rec[:, 1])),
        "elevator_deg": float(np.mean(rec[:, 2])),
        "speed_m_s": float(np.mean(rec[:, 3]) * FT),
        "mass_kg": nt["inertia/mass-slugs"] * 14.5939029,
        "heaviness_n": (nt["inertia/weight-lbs"] - nt["buoyant_forces/gas-cell/buoyancy-lbs"]) * LBF,
        "elevator_saturated": bool(np.max(np.abs(rec[:, 2])) > ELEVATOR_MAX_DEG - 0.01),
    }
    return nt, out


def fit_growth(t, r, lo=0.03, hi=1.0):
    """Growth rate (1/s) of |r| while it grows from lo to hi deg/s: slope of ln|r| (least squares).
    None if that phase lasts less than 3 s (no clean exponential growth to fit)."""
    a = np.abs(r)
    stop = np.argmax(a >= hi) if np.any(a >= hi) else len(a)
    m = np.zeros(len(a), bool)
    m[:stop] = a[:stop] > lo
    if np.count_nonzero(m) * DT < 3.0:
        return None
    return float(np.polyfit(t[m], np.log(a[m]), 1)[0])


def jsb_yaw_divergence(nt):
    """Zero rudder from the held straight flight; speed, altitude and pressure still held."""
    nt.hold_heading = False
    nt.rudder_cmd = 0.0
    rec = nt.run(60.0, ["velocities/r-rad_sec", "aero/beta-deg"])
    t = rec[:, 0] - rec[0, 0]
    r = np.degrees(rec[:, 1])
    return {"lambda_1_s": fit_growth(t, r), "yaw_rate_after_60s_deg_s": float(r[-1]),
            "sideslip_after_60s_deg": float(rec[-1, 2])}


def damped(t, a, sigma, omega, phase, c):
    return a * np.exp(sigma * t) * np.cos(omega * t + phase) + c


def jsb_pitch(nt):
    """Elevator doublet from the held level flight; thrust command fixed, heading still held."""
    nt.run(30.0)
    nt.hold_speed = False
    nt.hold_altitude = False
    el0 = nt.elevator_cmd
    step = 5.0 / ELEVATOR_MAX_DEG
    nt.elevator_cmd = min(max(el0 + step, -1), 1)
    nt.run(5.0)
    nt.elevator_cmd = min(max(el0 - step, -1), 1)
    nt.run(5.0)
    nt.elevator_cmd = el0
    rec = nt.run(150.0, ["velocities/q-rad_sec"])
    t = rec[:, 0] - rec[0, 0]
    q = np.degrees(rec[:, 1])
    best = None
    for w0 in (0.1, 0.15, 0.2, 0.25, 0.3):
        try:
            p, _ = curve_fit(damped, t, q, p0=[np.max(np.abs(q)), -0.05, w0, 0.0, 0.0], maxfev=20000)
        except Exception:
            continue
        res = float(np.sum((damped(t, *p) - q) ** 2))
        if p[2] > 0 and (best is None or res < best[0]):
            best = (res, p)
    if best is None:
        return {"period_s": None, "damping_ratio": None}
    _, (a, sigma, omega, phase, c) = best
    wn = math.hypot(sigma, omega)
    rms = math.sqrt(best[0] / len(t))
    return {"period_s": 2 * math.pi / omega, "damping_ratio": -sigma / wn, "sigma_1_s": sigma,
            "fit_rms_deg_s": rms, "peak_deg_s": float(np.max(np.abs(q)))}


def jsb_turn():
    nt = NT(TURN_SPEED)
    nt.run(120.0)
    nt.hold_heading = False
    nt.rudder_cmd = TURN_RUDDER_DEG / RUDDER_MAX_DEG
    nt.run(340.0)
    rec = nt.run(60.0, ["attitude/psi-rad", "aero/beta-deg", "velocities/vt-fps", "attitude/phi-deg",
                        "fcs/elevator-pos-deg", "fcs/throttle-pos-norm[3]", "position/h-sl-ft"])
    psi = np.unwrap(rec[:, 1])
    rate = float(np.polyfit(rec[:, 0], psi, 1)[0])
    v = float(np.mean(rec[:, 3]) * FT)
    return {"yaw_rate_deg_s": math.degrees(rate), "radius_m": v / abs(rate) if rate else None,
            "sideslip_deg": float(np.mean(rec[:, 2])), "roll_deg": float(np.mean(rec[:, 4])), "airspeed_m_s": v,
            "thrust_n": nt.thrust_n(), "elevator_deg": float(np.mean(rec[:, 5])),
            "lateral_thruster_throttle": float(np.mean(rec[:, 6])),
            "sink_rate_m_s": -float(np.polyfit(rec[:, 0], rec[:, 7] * FT, 1)[0])}


def holds_metrics(t, psi_deg, h_m, v_m_s, r_deg_s, target_deg, speed):
    """The heading change's figures, from the records of either simulator (t from the change, h
    from the held altitude, psi from the heading before the change)."""
    err = np.abs(psi_deg - target_deg)
    within = np.nonzero(err > 1.0)[0]
    settle = float(t[within[-1] + 1]) if len(within) and within[-1] + 1 < len(t) else (0.0 if not len(within) else None)
    late = t >= 60.0
    return {"time_to_within_1deg_s": settle,
            "overshoot_deg": float(max(0.0, np.max(psi_deg - target_deg))),
            "heading_error_end_deg": float(psi_deg[-1] - target_deg),
            "altitude_excursion_m": float(np.max(np.abs(h_m[late]))),
            "speed_excursion_pct": float(100 * np.max(np.abs(v_m_s[late] - speed)) / speed),
            "peak_yaw_rate_deg_s": float(np.max(np.abs(r_deg_s)))}


def jsb_holds():
    """Held straight flight at 15 m/s, then the heading target moved by HEADING_STEP_DEG."""
    nt = NT(TURN_SPEED)
    nt.run(120.0)
    psi0 = nt.psi_ref
    nt.psi_ref = psi0 + math.radians(HEADING_STEP_DEG)
    rec = nt.run(HOLDS_DURATION_S, ["attitude/psi-rad", "position/h-sl-ft", "velocities/vt-fps", "velocities/r-rad_sec"])
    t = rec[:, 0] - rec[0, 0]
    psi = np.degrees(np.unwrap(rec[:, 1]) - psi0)
    h = rec[:, 2] * FT
    return holds_metrics(t, psi, h - nt.h_ref, rec[:, 3] * FT, np.degrees(rec[:, 4]),
                         HEADING_STEP_DEG, TURN_SPEED)


# ---------------------------------------------------------------- ours ------------------------

def ours(*args):
    p = subprocess.run([AIRSHIP, *args, "--json"], capture_output=True, text=True)
    if p.returncode not in (0, 3):
        sys.exit(f"airship {' '.join(args)} failed ({p.returncode}): {p.stderr.strip()}")
    return json.loads(p.stdout), p.stderr.strip()


def ours_flown(scenario):
    """Fly a shipped scenario with --vehicle's file in place of its own; the named columns of its
    time_history.csv."""
    text = open(os.path.join(ROOT, "scenarios", scenario)).read()
    lines = [f"vehicle = {json.dumps(os.path.abspath(VEHICLE))}" if l.startswith("vehicle =") else l
             for l in text.splitlines()]
    with tempfile.TemporaryDirectory() as d:
        sc = os.path.join(d, scenario)
        with open(sc, "w") as f:
            f.write("\n".join(lines) + "\n")
        out = os.path.join(d, "out")
        p = subprocess.run([AIRSHIP, "simulate", sc, "--out", out], capture_output=True, text=True)
        if p.returncode != 0:
            sys.exit(f"airship simulate {scenario} failed ({p.returncode}): {p.stderr.strip()}")
        with open(os.path.join(out, "time_history.csv")) as f:
            rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def ours_turn_flown():
    c = ours_flown("zeppelin_nt_turn.toml")
    last = c["time_s"] >= c["time_s"][-1] - 60.0
    rate = float(np.polyfit(c["time_s"][last], np.unwrap(np.radians(c["psi_deg"][last])), 1)[0])
    v = float(np.mean(c["airspeed_m_s"][last]))
    mean = lambda k: float(np.mean(c[k][last]))
    return {"yaw_rate_deg_s": math.degrees(rate), "radius_m": v / abs(rate) if rate else None,
            "sideslip_deg": mean("beta_deg"), "roll_deg": mean("phi_deg"), "airspeed_m_s": v,
            "thrust_n": mean("thrust_n"), "elevator_deg": mean("elevator_deg"),
            "sink_rate_m_s": float(np.polyfit(c["time_s"][last], c["down_m"][last], 1)[0]),
            "saturated": sorted({int(x) for x in c["saturated"][last]})}


def ours_holds():
    c = ours_flown("zeppelin_nt_holds.toml")
    return holds_metrics(c["time_s"], np.degrees(np.unwrap(np.radians(c["psi_deg"]))), -c["down_m"],
                         c["airspeed_m_s"], c["r_deg_s"], HEADING_STEP_DEG, TURN_SPEED)


def ours_all():
    out = {"level": {}, "modes": {}}
    for v in SPEEDS:
        d, _ = ours("trim", VEHICLE, "--speed", repr(v))
        out["level"][v] = {"thrust_n": d["controls"]["thrust_n"], "alpha_deg": d["alpha_deg"],
                           "elevator_deg": d["controls"]["elevator_deg"], "trim_aids": d["trim_aids"]}
        m, _ = ours("modes", VEHICLE, "--speeds", f"{v}:{v}:1")
        modes = m["speeds"][0]["modes"]
        lat = [x for x in modes if x["block"] == "lateral" and x["eigenvalue"][1] == 0.0]
        unstable = [x for x in lat if x["eigenvalue"][0] > 0]
        pitch = [x for x in modes if x["family"] == "pitch-incidence"]
        rec = {"lambda_1_s": max(x["eigenvalue"][0] for x in unstable) if unstable else max(x["eigenvalue"][0] for x in lat),
               "lateral_unstable": bool(unstable)}
        if pitch and pitch[0]["eigenvalue"][1] != 0.0:
            re, im = pitch[0]["eigenvalue"]
            rec.update(period_s=2 * math.pi / abs(im), damping_ratio=pitch[0]["damping_ratio"], sigma_1_s=re)
        else:
            rec.update(period_s=None, damping_ratio=None)
        out["modes"][v] = rec
    d, err = ours("turn", VEHICLE, "--speed", repr(TURN_SPEED), "--rudder", f"{TURN_RUDDER_DEG}:{TURN_RUDDER_DEG}:1")
    out["turn"] = {"yaw_rate_deg_s": d["yaw_rate_deg_s"][0], "radius_m": d["turn_radius_m"][0],
                   "sideslip_deg": d["sideslip_deg"][0], "roll_deg": d["roll_deg"][0], "thrust_n": d["thrust_n"][0],
                   "elevator_deg": d["elevator_deg"][0], "trim_aids": d["trim_aids"][0] if d["trim_aids"] else {}}
    out["turn_flown"] = ours_turn_flown()
    out["holds"] = ours_holds()
    return out


# ---------------------------------------------------------------- table -----------------------

def sat_names(bits):
    """The saturated channels of the time history's `saturated` bit flags (limits::Saturation)."""
    return "+".join(n for i, n in enumerate(["elevator", "rudder", "aileron", "flap", "thrust", "vectoring"]) if bits >> i & 1)


def fmt(x, nd=2):
    if x is None:
        return "-"
    t = f"{x:.{nd}f}"
    return t[1:] if t.startswith("-") and float(t) == 0.0 else t  # no "-0.00"


def main():
    jsb = {"level": {}, "yaw": {}, "pitch": {}}
    for v in SPEEDS:
        nt, lev = jsb_level(v)
        jsb["level"][v] = lev
        jsb["yaw"][v] = jsb_yaw_divergence(nt)
        nt2, _ = jsb_level(v)
        jsb["pitch"][v] = jsb_pitch(nt2)
    jsb["turn"] = jsb_turn()
    jsb["holds"] = jsb_holds()
    us = ours_all()

    rows = []
    for v in SPEEDS:
        rows.append((f"level thrust, N @ {v:g} m/s", fmt(us["level"][v]["thrust_n"], 0), fmt(jsb["level"][v]["thrust_n"], 0)))
    for v in SPEEDS:
        sat = " (elevator at its limit)" if jsb["level"][v]["elevator_saturated"] else ""
        rows.append((f"trim alpha, deg @ {v:g} m/s", fmt(us["level"][v]["alpha_deg"]), fmt(jsb["level"][v]["alpha_deg"]) + sat))
    for v in SPEEDS:
        rows.append((f"trim elevator, deg @ {v:g} m/s", fmt(us["level"][v]["elevator_deg"]), fmt(jsb["level"][v]["elevator_deg"])))
    for v in SPEEDS:
        y = jsb["yaw"][v]
        rows.append((f"yaw divergence lambda, 1/s @ {v:g} m/s", fmt(us["modes"][v]["lambda_1_s"], 3),
                     f"{fmt(y['lambda_1_s'], 3)} (yaw rate after 60 s at zero rudder: {y['yaw_rate_after_60s_deg_s']:+.2f} deg/s)"))
    t_us, t_j = us["turn"], jsb["turn"]
    aids = ", ".join(f"{k} {v:.0f}" for k, v in t_us["trim_aids"].items())
    rows.append((f"turn +{TURN_RUDDER_DEG:g} deg rudder @ {TURN_SPEED:g} m/s (ours solved by `airship turn`, JSBSim flown): yaw rate, deg/s",
                 fmt(t_us["yaw_rate_deg_s"]) + (f" (with trim aids: {aids})" if aids else ""), fmt(t_j["yaw_rate_deg_s"])))
    rows.append(("  turn radius, m", fmt(t_us["radius_m"], 0), fmt(t_j["radius_m"], 0)))
    rows.append(("  turn sideslip, deg", fmt(t_us["sideslip_deg"], 1), fmt(t_j["sideslip_deg"], 1)))
    rows.append(("  turn roll, deg", fmt(t_us["roll_deg"], 1), fmt(t_j["roll_deg"], 1)))
    rows.append(("  turn thrust, N", fmt(t_us["thrust_n"], 0), fmt(t_j["thrust_n"], 0)))
    rows.append(("  turn elevator, deg", fmt(t_us["elevator_deg"], 1), fmt(t_j["elevator_deg"], 1)))
    f_us = us["turn_flown"]
    rows.append((f"turn +{TURN_RUDDER_DEG:g} deg rudder @ {TURN_SPEED:g} m/s, both flown with speed and altitude held: yaw rate, deg/s",
                 fmt(f_us["yaw_rate_deg_s"]), fmt(t_j["yaw_rate_deg_s"])))
    rows.append(("  flown turn radius, m", fmt(f_us["radius_m"], 0), fmt(t_j["radius_m"], 0)))
    rows.append(("  flown turn sideslip, deg", fmt(f_us["sideslip_deg"], 1), fmt(t_j["sideslip_deg"], 1)))
    rows.append(("  flown turn roll, deg", fmt(f_us["roll_deg"], 1), fmt(t_j["roll_deg"], 1)))
    rows.append(("  flown turn airspeed, m/s", fmt(f_us["airspeed_m_s"], 1), fmt(t_j["airspeed_m_s"], 1)))
    sat = f" (saturated: {', '.join(sat_names(b) for b in f_us['saturated'] if b) or 'none'})"
    rows.append(("  flown turn thrust, N", fmt(f_us["thrust_n"], 0) + sat, fmt(t_j["thrust_n"], 0)))
    rows.append(("  flown turn elevator, deg", fmt(f_us["elevator_deg"], 1), fmt(t_j["elevator_deg"], 1)))
    rows.append(("  flown turn sink rate, m/s", fmt(f_us["sink_rate_m_s"], 2), fmt(t_j["sink_rate_m_s"], 2)))
    h_us, h_j = us["holds"], jsb["holds"]
    lab = f"heading +{HEADING_STEP_DEG:g} deg under speed, altitude, heading holds @ {TURN_SPEED:g} m/s"
    rows.append((f"{lab}: time to within 1 deg, s", fmt(h_us["time_to_within_1deg_s"], 0), fmt(h_j["time_to_within_1deg_s"], 0)))
    rows.append(("  heading overshoot, deg", fmt(h_us["overshoot_deg"], 1), fmt(h_j["overshoot_deg"], 1)))
    rows.append((f"  heading error after {HOLDS_DURATION_S:g} s, deg", fmt(h_us["heading_error_end_deg"], 2), fmt(h_j["heading_error_end_deg"], 2)))
    rows.append(("  peak yaw rate, deg/s", fmt(h_us["peak_yaw_rate_deg_s"], 2), fmt(h_j["peak_yaw_rate_deg_s"], 2)))
    rows.append(("  largest altitude excursion after 60 s, m", fmt(h_us["altitude_excursion_m"], 2), fmt(h_j["altitude_excursion_m"], 2)))
    rows.append(("  largest airspeed excursion after 60 s, %", fmt(h_us["speed_excursion_pct"], 2), fmt(h_j["speed_excursion_pct"], 2)))
    for v in SPEEDS:
        rows.append((f"pitch oscillation period, s @ {v:g} m/s", fmt(us["modes"][v]["period_s"], 1), fmt(jsb["pitch"][v]["period_s"], 1)))
    for v in SPEEDS:
        p = jsb["pitch"][v]
        extra = f" (fit rms {p['fit_rms_deg_s']:.3f} of peak {p['peak_deg_s']:.2f} deg/s)" if p.get("fit_rms_deg_s") is not None else ""
        rows.append((f"pitch oscillation damping ratio @ {v:g} m/s", fmt(us["modes"][v]["damping_ratio"], 3), fmt(p["damping_ratio"], 3) + extra))

    print(f"JSBSim {jsbsim.__version__} ZLT-NT vs airship with {os.path.relpath(VEHICLE, ROOT)}")
    print(f"JSBSim loaded state: mass {jsb['level'][15.0]['mass_kg']:.0f} kg, static heaviness "
          f"{jsb['level'][15.0]['heaviness_n']:.0f} N")
    print()
    print("| quantity | ours (airship) | JSBSim ZLT-NT |")
    print("|---|---|---|")
    for r in rows:
        print(f"| {r[0]} | {r[1]} | {r[2]} |")
    if JSON_OUT:
        with open(JSON_OUT, "w") as f:
            json.dump({"jsbsim_version": jsbsim.__version__, "vehicle": os.path.relpath(VEHICLE, ROOT),
                       "table": [{"quantity": a, "ours": b, "jsbsim": c} for a, b, c in rows],
                       "ours": us, "jsbsim": jsb}, f, indent=2, default=str)


if __name__ == "__main__":
    main()
