#!/usr/bin/env python3
"""Independent check of the linearisation itself (check_linear.py checks only the linear algebra).

Runs the `airship` binary given as the first argument. `airship forces --json` prints, at a steady
condition (airspeed, alpha, beta, controls; level attitude, no rotation), the body accelerations
[udot, vdot, wdot, pdot, qdot, rdot] of Eq. (1). Here those are differentiated by central
differences, in Python, about the trim that `airship linearize --json` reports, and compared with
the columns of its A (u, w, v) and B (elevator, rudder, thrust), entry by entry:

  d(accel)/du = (acc(u + h) - acc(u - h)) / 2h, with (u, v, w) -> (V, alpha, beta) done here.

The attitude does not matter for these columns: gravity and buoyancy depend on the attitude only, the
aerodynamics on the air velocity and rates only (no wind in the built-in vehicles), so the level
attitude of `forces` has the same derivatives as the trim attitude. Tolerance: 1e-7 of the largest
entry of the column block (the step h = 1e-4 V gives a truncation error ~h^2 |f^(3)| ~ 1e-9 relative;
both sides carry rounding ~1e-11 / h). Prints one line per check and 'N passed, N failed'; exits 1
on any failure.
"""
import json
import math
import subprocess
import sys

import numpy as np

AIRSHIP = sys.argv[1]
passed = failed = 0


def check(name, ok, detail=""):
    global passed, failed
    if ok:
        passed += 1
        print(f"ok   {name}")
    else:
        failed += 1
        print(f"FAIL {name}: {detail}")


def run(*args):
    out = subprocess.run([AIRSHIP, *args, "--json"], check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def accelerations(vehicle, u, v, w, elevator_rad, rudder_rad, thrust_n):
    speed = math.sqrt(u * u + v * v + w * w)
    alpha = math.degrees(math.atan2(w, u))
    beta = math.degrees(math.asin(v / speed))
    f = run("forces", vehicle, "--speed", repr(speed), "--alpha", repr(alpha), "--beta", repr(beta),
            "--elevator", repr(math.degrees(elevator_rad)), "--rudder", repr(math.degrees(rudder_rad)),
            "--thrust", repr(thrust_n))
    a = np.array(f["accelerations"])
    # Body accelerations [udot vdot wdot pdot qdot rdot] -> rows of A in the paper's order
    # X = [u, w, q, theta, v, p, r, phi]: (0, 1, 2, 4, 5, 6) <- (0, 2, 4, 1, 3, 5).
    return {0: a[0], 1: a[2], 2: a[4], 4: a[1], 5: a[3], 6: a[5]}


for vehicle, speed in (("skyship500", "25kt"), ("skyship500", "8"), ("skyship500", "20")):
    lin = run("linearize", vehicle, "--speed", speed)
    A, B = np.array(lin["A"]), np.array(lin["B"])
    t = lin["trim"]
    x0 = dict(u=t["state"]["u_m_s"], v=t["state"]["v_m_s"], w=t["state"]["w_m_s"],
              elevator_rad=math.radians(t["controls"]["elevator_deg"]),
              rudder_rad=math.radians(t["controls"]["rudder_deg"]), thrust_n=t["controls"]["thrust_n"])
    vel = math.sqrt(x0["u"] ** 2 + x0["v"] ** 2 + x0["w"] ** 2)
    if x0["thrust_n"] <= 10.0:
        print(f"skip {vehicle} {speed}: trim thrust {x0['thrust_n']} N is at the clamp")
        continue
    rows = (0, 1, 2, 4, 5, 6)
    for name, key, h, mat, col in (("u", "u", 1e-4 * vel, A, 0), ("w", "w", 1e-4 * vel, A, 1),
                                   ("v", "v", 1e-4 * vel, A, 4), ("elevator", "elevator_rad", 1e-4, B, 0),
                                   ("rudder", "rudder_rad", 1e-4, B, 1), ("thrust", "thrust_n", 1.0, B, 3)):
        xp, xm = dict(x0), dict(x0)
        xp[key] += h
        xm[key] -= h
        ap, am = accelerations(vehicle, **xp), accelerations(vehicle, **xm)
        fd = np.array([(ap[r] - am[r]) / (2 * h) for r in rows])
        ours = mat[list(rows), col]
        scale = max(np.abs(mat[list(rows)]).max(), 1e-12)
        err = np.abs(fd - ours).max()
        check(f"{vehicle} {speed}: column {name} of {'A' if mat is A else 'B'} vs a central difference of `forces`",
              err < 1e-7 * scale, f"max error {err:.3e} (scale {scale:.3e}): fd {fd} vs {ours}")
        print(f"     (relative error {err / scale:.1e})")
    # Signs the conventions fix (docs/model.md): delta_E > 0 pitches the nose down, delta_R > 0
    # yaws it left, thrust below the CV pitches the nose up.
    check(f"{vehicle} {speed}: B[q, elevator] < 0 and B[r, rudder] < 0", B[2, 0] < 0 and B[6, 1] < 0, f"{B[2, 0]} {B[6, 1]}")

print(f"fd-crosscheck: {passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
