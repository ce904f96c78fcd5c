#!/usr/bin/env python3
"""Independent cross-check of the linear analysis against numpy, scipy and python-control.

Runs the `airship` binary given as the first argument, loads its exported linear model the way a
user would (numpy.loadtxt of A.csv ..., control.ss), and compares:
  1. eigenvalues of A_long and A_lat from `airship modes` with numpy.linalg.eigvals;
  2. the Bode response (magnitude and phase) from `airship bode` with scipy.signal.freqresp and
     control.frequency_response;
  3. the JSON matrices with the CSV exports.
Prints one line per check and a closing 'N passed, N failed' line; exits 1 on any failure.
"""
import json
import subprocess
import sys
import tempfile

import numpy as np
import scipy.signal
import control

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
    return json.loads(subprocess.run([AIRSHIP, *args, "--json"], check=True, capture_output=True, text=True).stdout)


with tempfile.TemporaryDirectory() as d:
    for speed in ["0", "5", "12.861", "25"]:
        lin = run("linearize", "--speed", speed, "--out", d)
        A = np.loadtxt(f"{d}/A.csv", delimiter=",")
        B = np.loadtxt(f"{d}/B.csv", delimiter=",")
        C = np.loadtxt(f"{d}/C.csv", delimiter=",")
        D = np.loadtxt(f"{d}/D.csv", delimiter=",")
        check(f"{speed} m/s: A.csv equals JSON A", np.allclose(A, np.array(lin["A"]), rtol=1e-12, atol=0))
        modes = run("modes", "--speeds", f"{speed}:{speed}:1", "--out", d)["speeds"][0]["modes"]
        ours = {}
        for m in modes:
            lam = complex(*m["eigenvalue"])
            ours.setdefault(m["block"], []).append(lam)
        for block, sl in (("longitudinal", slice(0, 4)), ("lateral", slice(4, 8))):
            ref = np.linalg.eigvals(A[sl, sl])
            scale = max(1e-9, np.abs(ref).max())
            # Every eigenvalue we report (one per complex pair) must be one numpy finds; and every
            # numpy eigenvalue with Im >= 0 must be one we report (a conjugate counts for its pair).
            mine = ours[block]
            err1 = max(min(abs(l - r) for r in ref) for l in mine)
            err2 = max(min(min(abs(r - l), abs(r - l.conjugate())) for l in mine) for r in ref)
            # 1e-8 relative: both are the same matrix; the eigen-solvers differ only in rounding.
            check(f"{speed} m/s {block} eigenvalues vs numpy", max(err1, err2) < 1e-8 * scale, f"{mine} vs {ref}")
        if float(speed) > 0:
            for inp, out, i, o in (("elevator", "q", 0, 2), ("rudder", "r", 1, 6)):
                bode = run("bode", "--speed", speed, "--input", inp, "--output", out, "--points", "200", "--out", d)
                w = np.array(bode["frequency_rad_s"])
                _, h = scipy.signal.freqresp((A, B[:, [i]], C[[o], :], D[[o]][:, [i]]), w)
                mag = 20 * np.log10(np.abs(h))
                ph = np.degrees(np.angle(h))
                ours_ph = np.array(bode["phase_deg"])
                dph = (ours_ph - ph + 180) % 360 - 180
                check(f"{speed} m/s {out}/{inp} magnitude vs scipy", np.allclose(mag, bode["magnitude_db"], atol=1e-8), np.abs(mag - bode["magnitude_db"]).max())
                check(f"{speed} m/s {out}/{inp} phase vs scipy", np.abs(dph).max() < 1e-7, np.abs(dph).max())
                sys_ = control.ss(A, B, C, D)
                resp = control.frequency_response(sys_[o, i], w)
                hm = np.abs(np.asarray(resp.complex).reshape(-1))
                check(f"{speed} m/s {out}/{inp} magnitude vs python-control", np.allclose(20 * np.log10(hm), bode["magnitude_db"], atol=1e-8))
                # Phases too (a sign error in B or C flips the phase by 180 deg and leaves every
                # magnitude alone): python-control's angle against ours, modulo 360.
                pc_ph = np.degrees(np.angle(np.asarray(resp.complex).reshape(-1)))
                dpc = (ours_ph - pc_ph + 180) % 360 - 180
                check(f"{speed} m/s {out}/{inp} phase vs python-control", np.abs(dpc).max() < 1e-7, np.abs(dpc).max())

print(f"crosscheck: {passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
