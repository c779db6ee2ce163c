#!/usr/bin/env python3
"""Checks that closed_loop.py runs the same closed loop as `acsroute simulate`.

Runs `acsroute reference SCENARIO --csv` and `acsroute simulate SCENARIO --json`, then the Python
loop on that reference, and compares every maximum of the JSON against a tolerance derived from
an error budget (not from the observed difference):

1. Rounding (always). Both loops compute the same formulas in double precision, in a different
   order (NumPy vs Eigen), from the same inputs (the CSV holds shortest-round-trip doubles; the
   reference attitude passes through a quaternion, a few ulp). Each RK4 step leaves ~c = 2 ulp of
   difference in the O(1) attitude quaternion (the update and the renormalisation). The closed loop
   does not let these grow without bound: an attitude perturbation is forgotten over the loop's
   memory, and a persistent one of d per step is a rate bias d/h whose steady attitude offset is
   k_omega d / (2 k_a h). So over N_mem = max(k_omega / (2 k_a), 2 J_max / k_omega) / h steps
   (2 J / k_omega: the decay time 1 / (zeta w_n) of J a'' + k_omega a' + 2 k_a a = 0):
     d_alpha = (c N_mem + 4) eps                       [rad]  (+4 eps: the reference's quaternion)
     d_omega = w_n,max d_alpha + c eps / h              [rad/s]
     d_disp  = 2 rho_max d_alpha + 8 eps a              [m]    (2: oblique line of sight; 8 eps a:
                                                                the target through lat/lon [deg])
     d_dV    = f d_omega + f V_orb / rho_min d_alpha    [m/s]  (focal-plane velocity of a rate and
                                                                of a pointing error)
     d_h     = J_max d_omega + n_steps eps max|h|       [N m s]
     d_lost  = 2 k_a d_alpha + k_omega d_omega          [N m]
   Counts (steps, saturated/deadband fractions) must agree exactly: a deadband or saturation
   decision flips only if a wheel command lies within ~d_lost of its threshold at one of the
   updates.
2. Interpolation (only if the loop's instants fall between reference samples, e.g. with
   --reference-stride K; on the paper scenario the 10 Hz control and the 0.1 s outputs lie on the
   0.1 s sample grid and closed_loop.py uses the samples as they are: this term is then exactly
   zero). The interpolation error of the reference is measured at the samples the stride leaves
   out: dR (attitude angle), dw (rate), dwd (acceleration), dp (target point). The Python plant
   tracks the interpolated reference: the law sees a torque error
   dM = 2 k_a dR + k_omega dw + J_max dwd, whose responses are bounded by the static gain
   1 / (2 k_a) (attitude) and the peak gain 1 / k_omega (rate) of the PD loop, and the errors are
   measured against a reference that is off by dR, dw:
     d_alpha += 2 dR + (k_omega dw + J_max dwd) / (2 k_a)
     d_omega += dw + dM / k_omega
   and the other budgets as above from these, plus dp for the displacement.

The tolerance is 10 times the estimate (the constants are orders of magnitude). Exit code 0 if
every maximum is within its tolerance, 1 otherwise.

Usage: check_closed_loop.py --acsroute BUILD/acsroute SCENARIO [--reference-stride K]
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, str(Path(__file__).resolve().parent))
import closed_loop as cl  # noqa: E402

EPS = np.finfo(float).eps
SAFETY = 10.0


def interpolation_errors(sc, csv, stride):
    """Max interpolation error of the reference at the samples a stride leaves out."""
    if stride <= 1:
        return dict(dR=0.0, dw=0.0, dwd=0.0, dp=0.0)
    full = cl.load_reference(csv, sc)
    thin = cl.load_reference(csv, sc, stride)
    at = cl.ReferenceAt(thin, full.t)
    dR = (Rotation.from_matrix(at.R_IR).inv() * Rotation.from_matrix(full.R_IR)).magnitude()
    return dict(dR=float(dR.max()),
                dw=float(np.linalg.norm(at.w_IR_R - full.w_IR_R, axis=1).max()),
                dwd=float(np.linalg.norm(at.wdot_IR_R - full.wdot_IR_R, axis=1).max()),
                dp=float(np.linalg.norm(at.p_EoT_E - full.p_EoT_E, axis=1).max()))


def budget(sc, ref, cpp, interp):
    """Estimated |acsroute - python| per JSON key (see the module docstring)."""
    _, _, n_sub, h, _ = cl.tick_times(sc, ref)
    J_diag = np.diag(sc.J)
    J_max = float(J_diag.max())
    w_n = float(np.sqrt(2 * sc.k_a / J_diag).max())
    n_mem = max(sc.k_omega / (2 * sc.k_a), 2 * J_max / sc.k_omega) / h
    c = 2.0
    d_alpha = (c * n_mem + 4) * EPS
    d_omega = w_n * d_alpha + c * EPS / h
    dM = 2 * sc.k_a * interp["dR"] + sc.k_omega * interp["dw"] + J_max * interp["dwd"]
    d_alpha += 2 * interp["dR"] + (sc.k_omega * interp["dw"] + J_max * interp["dwd"]) / (2 * sc.k_a)
    d_omega += interp["dw"] + dM / sc.k_omega
    rho_min, rho_max = float(ref.range_m.min()), float(ref.range_m.max())
    v_orb = math.sqrt(sc.mu / sc.sma)
    d_disp = 2 * rho_max * d_alpha + 8 * EPS * sc.a + interp["dp"]
    d_dV = sc.focal_length * d_omega + sc.focal_length * v_orb / rho_min * d_alpha
    h_max = max(cpp["max_wheel_momentum_Nms"])
    d_h = J_max * d_omega + cpp["steps"] * EPS * h_max
    d_lost = 2 * sc.k_a * d_alpha + sc.k_omega * d_omega
    return {
        "max_attitude_error_rad": d_alpha,
        "max_rate_error_rad_s": d_omega,
        "max_displacement_m": d_disp,
        "max_image_velocity_error_along_m_s": d_dV,
        "max_image_velocity_error_cross_m_s": d_dV,
        "max_wheel_momentum_Nms": d_h,
        "max_lost_torque_Nm": d_lost,
        "saturated_fraction": 0.0,
        "deadband_fraction": 0.0,
        "momentum_saturated_fraction": 0.0,
        "steps": 0.0,
        "duration_s": 0.0,
    }, dict(n_mem=n_mem, h=h, n_sub=n_sub, w_n=w_n, rho_max=rho_max)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--acsroute", required=True, help="path of the acsroute binary")
    ap.add_argument("scenario")
    ap.add_argument("--reference-stride", type=int, default=1,
                    help="thin the reference to every K-th sample (exercises the interpolation)")
    args = ap.parse_args(argv)
    stride = max(1, args.reference_stride)

    with tempfile.TemporaryDirectory(prefix="acsroute-pycheck-") as tmp:
        csv = Path(tmp) / "reference.csv"
        if subprocess.run([args.acsroute, "reference", args.scenario, "--csv", str(csv)],
                          stdout=subprocess.DEVNULL).returncode != 0:
            sys.exit("acsroute reference failed")
        sim = subprocess.run([args.acsroute, "simulate", args.scenario, "--json"],
                             stdout=subprocess.PIPE, text=True)
        if sim.returncode not in (0, 1):
            sys.exit(f"acsroute simulate failed (exit code {sim.returncode})")
        cpp = json.loads(sim.stdout)
        py = cl.run(args.scenario, csv, stride=stride)
        sc = cl.load_scenario(args.scenario)
        ref = cl.load_reference(csv, sc, stride)
        interp = interpolation_errors(sc, csv, stride)

    est, info = budget(sc, ref, cpp, interp)
    print(f"scenario {args.scenario}: reference stride {stride} "
          f"({py['reference_interpolated_instants']} of the loop's instants interpolated)")
    print(f"budget: eps = {EPS:.3g}, RK4 step h = {info['h']:.4g} s, loop memory "
          f"N_mem = {info['n_mem']:.0f} steps, w_n,max = {info['w_n']:.3g} rad/s, "
          f"rho_max = {info['rho_max']:.4g} m")
    if stride > 1:
        print("interpolation error at the left-out samples: "
              + ", ".join(f"{k} = {v:.3g}" for k, v in interp.items()))
    print(f"tolerance = {SAFETY:g} x estimate\n")
    header = f"{'quantity':<42} {'acsroute':>22} {'python':>22} {'|diff|':>9} {'rel':>9} " \
             f"{'estimate':>9} {'tol':>9}  ok"
    print(header)
    print("-" * len(header))
    ok_all = True
    if cpp.get("failure") != py.get("failure"):
        print(f"failure differs: acsroute {cpp.get('failure')!r}, python {py.get('failure')!r}")
        ok_all = False
    for key, e in est.items():
        a, b = np.atleast_1d(cpp[key]).astype(float), np.atleast_1d(py[key]).astype(float)
        for i, (x, y) in enumerate(zip(a, b)):
            d = abs(x - y)
            tol = SAFETY * e
            ok = d <= tol
            ok_all &= bool(ok)
            name = key if len(a) == 1 else f"{key}[{i}]"
            rel = d / abs(x) if x != 0 else 0.0
            print(f"{name:<42} {x:>22.16g} {y:>22.16g} {d:>9.2g} {rel:>9.2g} {e:>9.2g} "
                  f"{tol:>9.2g}  {'yes' if ok else 'NO'}")
    print("\nagreement:", "all maxima within tolerance" if ok_all else "FAILED")
    return 0 if ok_all else 1


if __name__ == "__main__":
    sys.exit(main())
