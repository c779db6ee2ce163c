#!/usr/bin/env python3
"""The closed loop of `acsroute simulate`, re-implemented in Python with NumPy and SciPy.

A reference point for speed (issue 15): the same 300 s loop as acsroute's `Simulate`
(src/simulation/simulation.cpp), written as an ordinary time-stepping Python loop over NumPy
3-vectors, so that the C++ time can be compared with what the same computation costs in Python.

What is re-implemented (read from the C++, same equations, same order of operations where it is
cheap to keep):
  * plant (src/simulation/dynamics.cpp): rigid body with reaction wheels in total-momentum form,
    J_true w' = M_ext - w x (J_true w + A h) - A tau, h' = tau, q_IB' = q_IB (x) (0, w) / 2; the
    true inertia J_true = J + dJ in the plant, J in the controller; the quaternion is renormalised
    at every derivative evaluation and, in the state, at every control tick (as Unpack/Pack do);
  * disturbances (src/models/disturbances.cpp): gravity gradient on J + dJ, aerodynamic torque
    with the exponential (Vallado table 8-4) or fixed density at the geodetic height, the Earth's
    rotation; the inertia error acts through J_true;
  * law (7) (ControlLaw7) with the scenario's k_a, k_omega, optional feed-forward of M_ext, the
    camera frame R_BC; allocation to the wheels by least norm, then quantization, deadband, torque
    saturation and momentum saturation (src/models/wheels.cpp);
  * integrator: fixed-step RK4 with step tick / ceil(tick / simulation.step_s), the wheel torques
    held constant over each control period (1 / control.rate_Hz, 0.1 s at 10 Hz);
  * initial state: the reference at t0 with the scenario's initial error, wheels holding the rest
    of the initial total momentum (least norm);
  * outputs every simulation.output_interval_s: Euler angles 2-3-1 of F = R_CR, relative rate
    w_RC_C, the exact ground displacement (ray-ellipsoid intersection) and the image-velocity
    errors of the central image point; the summary maxima with the keys of `acsroute simulate
    --json`.

What is NOT re-implemented: the reference motion synthesis. The reference (R_IR, w_IR_R,
wdot_IR_R and the target point at every sample) is read from the CSV that `acsroute reference
SCENARIO --csv FILE` writes. The synthesis (route geometry, the p-equation dp/dt = rho V / (f (N
tau, e2)), exact attitude/rate/acceleration from Taylor jets) is a separate computation with far more
code than the loop, and the C++ benchmark BM_SimulatePaperSpan excludes it too (it synthesises once,
outside the timed loop); taking it from acsroute keeps this script short and makes both loops fly
the same reference. The CSV holds shortest-round-trip doubles, so the values are acsroute's own up
to a few ulp (the attitude passes through a quaternion, the target point through latitude and
longitude in degrees). The scenario is not validated here: acsroute has read it already.

Reference between samples: the closed loop needs the reference only at the control instants and
the output instants (the plant itself does not depend on it). When these lie on the sample grid --
the paper scenario: samples every 0.1 s, control at 10 Hz, outputs every 0.1 s -- the samples are
used as they are and there is no interpolation at all. Otherwise (a coarser sampling, or
--reference-stride to thin the CSV) the reference is interpolated with scipy.interpolate: the
attitude by a cubic Hermite spline of the quaternion whose slopes are the exact
q' = q (x) (0, w_IR_R) / 2 (then normalised), the rate by a cubic Hermite spline whose slopes are
the sampled acceleration, the acceleration and the target point by cubic splines.

Not supported (the script says so and stops): the Dormand-Prince integrator, the continuous law
(control.rate_Hz = 0), which would need the reference at every RK4 stage, and a constant extra
torque (not a scenario key).

Usage:
  closed_loop.py SCENARIO.json REFERENCE.csv [--repeat N] [--reference-stride K] [--out FILE]
Prints a JSON object: the maxima of `acsroute simulate --json` plus "timing" (seconds of the
simulation itself, wall and CPU, measured around `simulate()` only: no imports, no JSON/CSV
reading; the environment along the orbit, computed vectorised before the loop, is inside).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.interpolate import CubicHermiteSpline, CubicSpline
from scipy.linalg import cho_factor, cho_solve
from scipy.spatial.transform import Rotation

RAD_PER_DEG = math.pi / 180.0

# Vallado (2013), Table 8-4 (src/models/disturbances.cpp): base height [km], density [kg/m^3],
# scale height [km].
ATMOSPHERE = np.array([
    (0, 1.225, 7.249), (25, 3.899e-2, 6.349), (30, 1.774e-2, 6.682), (40, 3.972e-3, 7.554),
    (50, 1.057e-3, 8.382), (60, 3.206e-4, 7.714), (70, 8.770e-5, 6.549), (80, 1.905e-5, 5.799),
    (90, 3.396e-6, 5.382), (100, 5.297e-7, 5.877), (110, 9.661e-8, 7.263),
    (120, 2.438e-8, 9.473), (130, 8.484e-9, 12.636), (140, 3.845e-9, 16.149),
    (150, 2.070e-9, 22.523), (180, 5.464e-10, 29.740), (200, 2.789e-10, 37.105),
    (250, 7.248e-11, 45.546), (300, 2.418e-11, 53.628), (350, 9.518e-12, 53.298),
    (400, 3.725e-12, 58.515), (450, 1.585e-12, 60.828), (500, 6.967e-13, 63.822),
    (600, 1.454e-13, 71.835), (700, 3.614e-14, 88.667), (800, 1.170e-14, 124.64),
    (900, 5.245e-15, 181.05), (1000, 3.019e-15, 268.00),
])


# --------------------------------------------------------------------------------------------
# Small vector/rotation helpers (3-vectors as NumPy arrays)

def cross(a, b):
    """a x b for 3-vectors. np.cross costs ~18 us per call on length-3 arrays (NumPy 1.24);
    this is ~2 us and is what a NumPy user writes for a hot 3-vector loop."""
    return np.array([a[1] * b[2] - a[2] * b[1],
                     a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


def quat_to_matrix(q):
    """R_IB from a unit quaternion (w, x, y, z), Eigen's toRotationMatrix."""
    w, x, y, z = q
    tx, ty, tz = 2 * x, 2 * y, 2 * z
    twx, twy, twz = tx * w, ty * w, tz * w
    txx, txy, txz = tx * x, ty * x, tz * x
    tyy, tyz, tzz = ty * y, tz * y, tz * z
    return np.array([[1 - (tyy + tzz), txy - twz, txz + twy],
                     [txy + twz, 1 - (txx + tzz), tyz - twx],
                     [txz - twy, tyz + twx, 1 - (txx + tyy)]])


def matrix_to_quat(R):
    """(w, x, y, z) of a rotation matrix (SciPy stores x, y, z, w)."""
    x, y, z, w = Rotation.from_matrix(R).as_quat()
    return np.array([w, x, y, z])


def quat_times_vector(q, v):
    """The Hamilton product q (x) (0, v) for q = (w, x, y, z)."""
    return np.concatenate(([-(q[1:] @ v)], q[0] * v + cross(q[1:], v)))


def rot_z(angle):
    """Active rotation about z (Eigen AngleAxis)."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rot_x(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def euler_231_matrix(alpha):
    """The rotation with the Euler angles 2-3-1 (alpha1, alpha2, alpha3) of sec. 3.2:
    R1(a1) R3(a3) R2(a2), passive elementary rotations (RotationFromEuler231)."""
    a1, a2, a3 = alpha
    c1, s1, c2, s2, c3, s3 = (math.cos(a1), math.sin(a1), math.cos(a2), math.sin(a2),
                              math.cos(a3), math.sin(a3))
    R1 = np.array([[1, 0, 0], [0, c1, s1], [0, -s1, c1]])
    R2 = np.array([[c2, 0, -s2], [0, 1, 0], [s2, 0, c2]])
    R3 = np.array([[c3, s3, 0], [-s3, c3, 0], [0, 0, 1]])
    return R1 @ R3 @ R2


def euler_231_angles(F):
    """(alpha1, alpha2, alpha3) of F laid out as the paper's A (EulerAngles231)."""
    a3 = math.asin(min(1.0, max(-1.0, F[0, 1])))
    a2 = math.atan2(-F[0, 2], F[0, 0])
    a1 = math.atan2(-F[2, 1], F[1, 1])
    return np.array([a1, a2, a3])


# --------------------------------------------------------------------------------------------
# Scenario (the subset of the format that the closed loop uses; docs/scenario-format.md)

@dataclass
class Scenario:
    name: str
    # Earth
    a: float
    flattening: float
    mu: float
    omega_earth: float
    greenwich0: float
    # orbit (Keplerian elements at t = 0)
    sma: float
    ecc: float
    incl: float
    raan: float
    argp: float
    mean_anomaly0: float
    # satellite
    J: np.ndarray
    R_BC: np.ndarray
    focal_length: float
    image_velocity: float
    axes: np.ndarray            # 3 x N wheel spin axes in B
    max_torque: float
    min_torque: float
    max_momentum: float
    quantization: float
    H0_I: np.ndarray
    # disturbances
    gravity_gradient: bool
    aero_enabled: bool
    drag_coefficient: float
    area: float
    cp_offset: float
    cp_direction: np.ndarray
    fixed_density: float | None
    dJ: np.ndarray
    # control
    k_a: float
    k_omega: float
    rate: float
    disturbances_known: bool
    # simulation
    step: float
    output_interval: float
    initial_attitude_error: np.ndarray
    initial_rate_error: np.ndarray
    open_loop: bool

    @property
    def e2(self):
        return self.flattening * (2.0 - self.flattening)

    @property
    def b(self):
        return self.a * (1.0 - self.flattening)


def _symmetric(rows):
    M = np.array(rows, dtype=float)
    return 0.5 * (M + M.T)


def load_scenario(path) -> Scenario:
    doc = json.loads(Path(path).read_text())
    earth = doc.get("earth", {})
    model = earth.get("model", "krasovsky1940")
    if model == "custom":
        a = float(earth["semi_major_axis_m"])
        f = (float(earth["flattening"]) if "flattening" in earth
             else 1.0 / float(earth["inverse_flattening"]))
    elif model == "wgs84":
        a, f = 6378137.0, 1.0 / 298.257223563
    else:
        a, f = 6378245.0, 1.0 / 298.3
    mu = float(earth.get("mu_m3_s2", 3.986004418e14))

    orbit = doc["orbit"]
    incl = orbit["inclination_deg"] * RAD_PER_DEG
    raan = orbit.get("raan_deg", 0.0) * RAD_PER_DEG
    if orbit["type"] == "circular":
        sma = float(orbit["radius_m"]) if "radius_m" in orbit else a + float(orbit["altitude_m"])
        ecc, argp = 0.0, 0.0
        m0 = orbit.get("arg_latitude_deg", 0.0) * RAD_PER_DEG
    else:
        sma, ecc = float(orbit["semi_major_axis_m"]), float(orbit["eccentricity"])
        argp = orbit.get("arg_perigee_deg", 0.0) * RAD_PER_DEG
        if "mean_anomaly_deg" in orbit:
            m0 = orbit["mean_anomaly_deg"] * RAD_PER_DEG
        else:
            nu = orbit["true_anomaly_deg"] * RAD_PER_DEG
            E = 2.0 * math.atan2(math.sqrt(1 - ecc) * math.sin(nu / 2),
                                 math.sqrt(1 + ecc) * math.cos(nu / 2))
            m0 = E - ecc * math.sin(E)

    sat = doc["satellite"]
    cam = sat["camera"]
    if "R_BC" in cam:
        R_BC = np.array(cam["R_BC"], dtype=float)
    elif "q_BC_wxyz" in cam:
        q = np.array(cam["q_BC_wxyz"], dtype=float)
        R_BC = quat_to_matrix(q / np.linalg.norm(q))
    else:
        R_BC = np.eye(3)
    wheels = sat["wheels"]

    sim = doc.get("simulation", {})
    if sim.get("integrator", "rk4") != "rk4":
        sys.exit("closed_loop.py: only simulation.integrator = \"rk4\" is re-implemented")
    layout = sim.get("wheels", "three_axis")
    if layout == "pyramid4":
        b = sim.get("pyramid_elevation_deg", 35.26438968275465) * RAD_PER_DEG
        az = np.arange(4) * math.pi / 2
        axes = np.vstack([math.cos(b) * np.cos(az), math.cos(b) * np.sin(az), np.full(4, math.sin(b))])
    elif layout == "custom":
        axes = np.array(sim["wheel_axes_B"], dtype=float).T
        axes = axes / np.linalg.norm(axes, axis=0)
    else:
        axes = np.eye(3)

    dist = doc.get("disturbances", {})
    aero = dist.get("aerodynamic", {})
    cp = np.array(aero.get("cp_direction_B", [1.0, 1.0, 1.0]), dtype=float)
    control = doc.get("control", {})
    if "k_a_Nm" not in control:
        sys.exit("closed_loop.py: the scenario gives no gains (control.k_a_Nm, k_omega_Nms)")
    rate = float(control.get("rate_Hz", 10.0))
    if rate == 0.0:
        sys.exit("closed_loop.py: the continuous law (control.rate_Hz = 0) is not re-implemented")

    return Scenario(
        name=doc.get("name", Path(path).stem),
        a=a, flattening=f, mu=mu,
        omega_earth=float(earth.get("rotation_rate_rad_s", 7.292115e-5)),
        greenwich0=earth.get("greenwich_angle_deg", 0.0) * RAD_PER_DEG,
        sma=sma, ecc=ecc, incl=incl, raan=raan, argp=argp, mean_anomaly0=m0,
        J=_symmetric(sat["inertia_kg_m2"]), R_BC=R_BC,
        focal_length=float(cam["focal_length_m"]), image_velocity=float(cam["image_velocity_m_s"]),
        axes=axes, max_torque=float(wheels["max_torque_Nm"]),
        min_torque=float(wheels.get("min_torque_Nm", 0.0)),
        max_momentum=float(wheels["max_momentum_Nms"]),
        quantization=float(sim.get("quantization_Nm", 0.0)),
        H0_I=np.array(sat.get("initial_total_momentum_Nms", [0.0, 0.0, 0.0]), dtype=float),
        gravity_gradient=bool(dist.get("gravity_gradient", True)),
        aero_enabled=bool(aero.get("enabled", True)),
        drag_coefficient=float(aero.get("drag_coefficient", 2.2)),
        area=float(aero.get("area_m2", 0.2)), cp_offset=float(aero.get("cp_offset_m", 0.05)),
        cp_direction=cp / np.linalg.norm(cp),
        fixed_density=(float(aero["density_kg_m3"]) if aero.get("density_model") == "fixed"
                       else None),
        dJ=_symmetric(dist.get("inertia_error_kg_m2", np.zeros((3, 3)))),
        k_a=float(control["k_a_Nm"]), k_omega=float(control["k_omega_Nms"]), rate=rate,
        disturbances_known=bool(control.get("disturbances_known", False)),
        step=float(sim.get("step_s", 0.05)),
        output_interval=float(sim.get("output_interval_s", 0.1)),
        initial_attitude_error=np.array(sim.get("initial_attitude_error_deg", [0, 0, 0]),
                                        dtype=float) * RAD_PER_DEG,
        initial_rate_error=np.array(sim.get("initial_rate_error_rad_s", [0, 0, 0]), dtype=float),
        open_loop=bool(sim.get("open_loop", False)),
    )


# --------------------------------------------------------------------------------------------
# Earth, orbit, atmosphere (vectorised over times: the environment does not depend on the state)

def geodetic_to_cartesian(sc: Scenario, lat, lon):
    """p_EoX_E of surface points (h = 0), arrays of latitude/longitude [rad]."""
    sl = np.sin(lat)
    nu = sc.a / np.sqrt(1.0 - sc.e2 * sl * sl)
    return np.stack([nu * np.cos(lat) * np.cos(lon), nu * np.cos(lat) * np.sin(lon),
                     nu * (1.0 - sc.e2) * sl], axis=-1)


def geodetic_height(sc: Scenario, p_E):
    """Ellipsoidal height [m] of points p_E (n x 3): Bowring's iteration as in
    CartesianToGeodetic (each point iterates until its own |d beta| < 1e-15, at most 6 times)."""
    a, b, e2 = sc.a, sc.b, sc.e2
    ep2 = e2 / (1.0 - e2)
    x, y, z = p_E[:, 0], p_E[:, 1], p_E[:, 2]
    rxy = np.hypot(x, y)
    beta = np.arctan2(z * a, rxy * b)
    lat = np.zeros_like(beta)
    active = np.ones(beta.shape, dtype=bool)
    for _ in range(6):
        sb, cb = np.sin(beta), np.cos(beta)
        lat_new = np.arctan2(z + ep2 * b * sb ** 3, rxy - e2 * a * cb ** 3)
        lat = np.where(active, lat_new, lat)
        beta_new = np.arctan2((1.0 - sc.flattening) * np.sin(lat), np.cos(lat))
        done = np.abs(beta_new - beta) < 1e-15
        beta = np.where(active & ~done, beta_new, beta)
        active &= ~done
        if not active.any():
            break
    sl, cl = np.sin(lat), np.cos(lat)
    nu = a / np.sqrt(1.0 - e2 * sl * sl)
    return np.where(np.abs(cl) > 0.1, rxy / cl - nu, z / sl - nu * (1.0 - e2))


def exponential_density(height_m):
    h_km = height_m / 1000.0
    i = np.clip(np.searchsorted(ATMOSPHERE[:, 0], h_km, side="right") - 1, 0, None)
    h0, rho0, H = ATMOSPHERE[i, 0], ATMOSPHERE[i, 1], ATMOSPHERE[i, 2]
    return rho0 * np.exp(-(np.maximum(h_km, 0.0) - h0) / H)


def orbit_states(sc: Scenario, t):
    """Two-body position and velocity in I [m, m/s] at times t (Orbit::StateAt)."""
    n = math.sqrt(sc.mu / sc.sma ** 3)
    M = sc.mean_anomaly0 + n * t
    E = M + sc.ecc * np.sin(M)
    for _ in range(30):  # Newton on Kepler's equation (a no-op on a circle)
        dE = (E - sc.ecc * np.sin(E) - M) / (1.0 - sc.ecc * np.cos(E))
        E = E - dE
        if np.all(np.abs(dE) < 1e-15 * (1.0 + np.abs(E))):
            break
    cE, sE = np.cos(E), np.sin(E)
    sq = math.sqrt(1.0 - sc.ecc ** 2)
    Edot = n / (1.0 - sc.ecc * cE)
    zero = np.zeros_like(E)
    p_P = np.stack([sc.sma * (cE - sc.ecc), sc.sma * sq * sE, zero], axis=-1)
    v_P = np.stack([-sc.sma * sE * Edot, sc.sma * sq * cE * Edot, zero], axis=-1)
    R_IP = rot_z(sc.raan) @ rot_x(sc.incl) @ rot_z(sc.argp)
    return p_P @ R_IP.T, v_P @ R_IP.T


def R_EI_at(sc: Scenario, t):
    """R_EI(t) = R_IE(t)^T for an array of times (n x 3 x 3)."""
    th = sc.greenwich0 + sc.omega_earth * np.asarray(t)
    c, s = np.cos(th), np.sin(th)
    R = np.zeros(th.shape + (3, 3))
    R[..., 0, 0], R[..., 0, 1], R[..., 1, 0], R[..., 1, 1], R[..., 2, 2] = c, s, -s, c, 1.0
    return R


def environment(sc: Scenario, t):
    """The attitude-independent environment at times t: position in I, velocity relative to the
    co-rotating atmosphere in I, density (EnvironmentAt)."""
    p_I, v_I = orbit_states(sc, t)
    w_IE_I = np.array([0.0, 0.0, sc.omega_earth])
    v_rel = v_I - np.cross(w_IE_I, p_I)
    if not sc.aero_enabled:
        return p_I, np.zeros_like(p_I), np.zeros(len(t))
    if sc.fixed_density is not None:
        rho = np.full(len(t), sc.fixed_density)
    else:
        p_E = np.einsum("nij,nj->ni", R_EI_at(sc, t), p_I)
        rho = exponential_density(geodetic_height(sc, p_E))
    return p_I, v_rel, rho


# --------------------------------------------------------------------------------------------
# Reference (from `acsroute reference --csv`)

@dataclass
class ReferenceSeries:
    t: np.ndarray          # [s]
    R_IR: np.ndarray       # n x 3 x 3
    w_IR_R: np.ndarray     # n x 3 [rad/s]
    wdot_IR_R: np.ndarray  # n x 3 [rad/s^2]
    p_EoT_E: np.ndarray    # n x 3 [m], the target (surface point at the CSV's lat/lon)
    range_m: np.ndarray    # n


def load_reference(path, sc: Scenario, stride: int = 1) -> ReferenceSeries:
    """Reads the CSV of `acsroute reference --csv`; stride > 1 keeps every stride-th sample
    (and the last), to exercise the interpolation."""
    d = np.genfromtxt(path, delimiter=",", names=True)
    keep = np.arange(0, len(d), stride)
    if keep[-1] != len(d) - 1:
        keep = np.append(keep, len(d) - 1)
    d = d[keep]
    q_xyzw = np.stack([d["q_IR_x"], d["q_IR_y"], d["q_IR_z"], d["q_IR_w"]], axis=-1)
    return ReferenceSeries(
        t=d["t_s"],
        R_IR=Rotation.from_quat(q_xyzw).as_matrix(),
        w_IR_R=np.stack([d[f"w_IR_R_{c}_rad_s"] for c in "xyz"], axis=-1),
        wdot_IR_R=np.stack([d[f"wdot_IR_R_{c}_rad_s2"] for c in "xyz"], axis=-1),
        p_EoT_E=geodetic_to_cartesian(sc, d["lat_deg"] * RAD_PER_DEG, d["lon_deg"] * RAD_PER_DEG),
        range_m=d["range_m"])


class ReferenceAt:
    """The reference at the instants the loop asks for: the sample itself when the instant is a
    sample time (to 1e-9 s), else the interpolants described in the module docstring."""

    def __init__(self, ref: ReferenceSeries, times):
        self.ref = ref
        times = np.minimum(np.asarray(times), ref.t[-1])
        idx = np.clip(np.searchsorted(ref.t, times), 0, len(ref.t) - 1)
        prev = np.clip(idx - 1, 0, None)
        idx = np.where(np.abs(ref.t[prev] - times) < np.abs(ref.t[idx] - times), prev, idx)
        on_grid = np.abs(ref.t[idx] - times) <= 1e-9
        self.interpolated = int((~on_grid).sum())
        R, w, wd, p = (ref.R_IR[idx].copy(), ref.w_IR_R[idx].copy(), ref.wdot_IR_R[idx].copy(),
                       ref.p_EoT_E[idx].copy())
        if self.interpolated:
            off = times[~on_grid]
            # Cubic Hermite in the quaternion with the exact slopes q' = q (x) (0, w_IR_R) / 2,
            # then normalised (RotationSpline's natural end conditions, zero angular
            # acceleration at the ends, cost ~h^2 |wdot| there: 1.7e-7 rad at 0.2 s spacing).
            q = Rotation.from_matrix(ref.R_IR).as_quat()[:, [3, 0, 1, 2]]  # (w, x, y, z)
            if len(q) > 1:  # one sign along the series (q and -q are the same attitude)
                flip = np.cumprod(np.where(np.sum(q[1:] * q[:-1], axis=1) < 0, -1.0, 1.0))
                q[1:] *= flip[:, None]
            q_dot = 0.5 * np.stack([quat_times_vector(qi, wi) for qi, wi in zip(q, ref.w_IR_R)])
            qi = CubicHermiteSpline(ref.t, q, q_dot, axis=0)(off)
            qi /= np.linalg.norm(qi, axis=1)[:, None]
            R[~on_grid] = Rotation.from_quat(qi[:, [1, 2, 3, 0]]).as_matrix()
            w[~on_grid] = CubicHermiteSpline(ref.t, ref.w_IR_R, ref.wdot_IR_R, axis=0)(off)
            wd[~on_grid] = CubicSpline(ref.t, ref.wdot_IR_R, axis=0)(off)
            p[~on_grid] = CubicSpline(ref.t, ref.p_EoT_E, axis=0)(off)
        self.times, self.R_IR, self.w_IR_R, self.wdot_IR_R, self.p_EoT_E = times, R, w, wd, p

    def __call__(self, k):
        """The reference at the k-th control tick."""
        return self.R_IR[k], self.w_IR_R[k], self.wdot_IR_R[k], self.p_EoT_E[k]


# --------------------------------------------------------------------------------------------
# The closed loop

@dataclass
class Summary:
    max_attitude_error: np.ndarray = field(default_factory=lambda: np.zeros(3))
    max_rate_error: np.ndarray = field(default_factory=lambda: np.zeros(3))
    max_displacement: float = 0.0
    max_dV_along: float = 0.0
    max_dV_cross: float = 0.0
    max_wheel_momentum: np.ndarray | None = None
    max_lost_torque: float = 0.0
    saturated: int = 0
    deadband: int = 0
    momentum_saturated: int = 0
    updates: int = 0
    steps: int = 0
    duration: float = 0.0
    failure: str | None = None
    reference_interpolated: int = 0  # loop instants not on the sample grid


def tick_times(sc: Scenario, ref: ReferenceSeries):
    """Control ticks t0 + k tick, k = 0..n_ticks, and the RK4 split of a tick."""
    tick = 1.0 / sc.rate
    t0, t_end = ref.t[0], ref.t[-1]
    n_ticks = int(math.floor((t_end - t0) / tick + 1e-9))
    n_sub = max(1, math.ceil(tick / sc.step - 1e-9))
    out_every = max(1, round(sc.output_interval / tick))
    return t0 + np.arange(n_ticks + 1) * tick, tick, n_sub, tick / n_sub, out_every


def intersect_ray(sc: Scenario, origin, direction):
    """Nearest intersection of origin + s u (u = direction / |direction|) with the ellipsoid,
    or None (IntersectRay: a tangent ray counts as a miss for the simulation)."""
    u = direction / np.linalg.norm(direction)
    k = sc.a / sc.b
    o = np.array([origin[0], origin[1], origin[2] * k])
    d = np.array([u[0], u[1], u[2] * k])
    A, B, C = d @ d, o @ d, o @ o - sc.a * sc.a
    disc = B * B - A * C
    if C < 0.0 or disc <= 1e-12 * B * B or B >= 0.0:
        return None
    return origin + C / (-B + math.sqrt(disc)) * u


def simulate(sc: Scenario, ref: ReferenceSeries) -> Summary:
    J, J_true = sc.J, sc.J + sc.dJ
    J_true_inv = np.linalg.inv(J_true)
    R_BC, A = sc.R_BC, sc.axes
    nw = A.shape[1]
    # Least-norm distribution P = A^T (A A^T)^-1 (Cholesky, as LeastNormTorques).
    P = A.T @ cho_solve(cho_factor(A @ A.T), np.eye(3))
    w_IE_I = np.array([0.0, 0.0, sc.omega_earth])

    ticks, tick, n_sub, h, out_every = tick_times(sc, ref)
    n_ticks = len(ticks) - 1
    reference = ReferenceAt(ref, ticks)

    # The environment at every time the loop needs it, computed once, vectorised: the RK4 stage
    # times tj, tj + h/2, tj + h of every step j of every tick, and the ticks themselves.
    tj = (ticks[:-1, None] + np.arange(n_sub)[None, :] * h).ravel()
    stage_t = np.stack([tj, tj + 0.5 * h, tj + h], axis=-1)
    p_st, vrel_st, rho_st = environment(sc, stage_t.ravel())
    p_st, vrel_st, rho_st = (p_st.reshape(-1, 3, 3), vrel_st.reshape(-1, 3, 3),
                             rho_st.reshape(-1, 3))
    p_tick, v_tick = orbit_states(sc, ticks)
    env_tick = environment(sc, ticks)
    R_EI_tick = R_EI_at(sc, ticks)
    aero_k = 0.5 * sc.drag_coefficient * sc.area * sc.cp_offset

    def env_torque(R_BI, p_I, vrel_I, rho):
        """Gravity gradient on J + dJ and aerodynamic torque in B (EnvironmentalTorques)."""
        M = np.zeros(3)
        if sc.gravity_gradient:
            r = R_BI @ p_I
            r2 = r @ r
            M = M + 3.0 * sc.mu / (r2 * r2 * math.sqrt(r2)) * cross(r, J_true @ r)
        if sc.aero_enabled:
            v_B = R_BI @ vrel_I
            v = math.sqrt(v_B @ v_B)
            if v > 0.0:
                M = M - rho * aero_k * v * v * cross(sc.cp_direction, v_B / v)
        return M

    def rates(x, A_tau, tau, p_I, vrel_I, rho):
        """d/dt [q, w, h] with the motor torques held (PlantDerivative)."""
        q = x[:4] / math.sqrt(x[:4] @ x[:4])
        w, hw = x[4:7], x[7:]
        M_ext = env_torque(quat_to_matrix(q).T, p_I, vrel_I, rho)
        H = J_true @ w + A @ hw
        w_dot = J_true_inv @ (M_ext - cross(w, H) - A_tau)
        q_dot = 0.5 * quat_times_vector(q, w)
        return np.concatenate((q_dot, w_dot, tau))

    def control(k, q, w, hw):
        """Law (7) at tick k, then the wheels (ControlLaw7, AllocateWheelTorques)."""
        R_IR, w_IR_R, wdot_IR_R, _ = reference(k)
        R_IB = quat_to_matrix(q)
        Amat = R_IB.T @ R_IR @ R_BC.T            # R_BD, the paper's A
        w_ref, wdot_ref = R_BC @ w_IR_R, R_BC @ wdot_IR_R
        Aw_ref = Amat @ w_ref
        w_rel = w - Aw_ref
        S = np.array([Amat[1, 2] - Amat[2, 1], Amat[2, 0] - Amat[0, 2], Amat[0, 1] - Amat[1, 0]])
        M = (cross(w, J @ w) - J @ cross(w_rel, Aw_ref) + J @ (Amat @ wdot_ref)
             - sc.k_a * S - sc.k_omega * w_rel)
        if sc.disturbances_known:
            p_I, vrel_I, rho = (e[k] for e in env_tick)
            M = M - env_torque(R_IB.T, p_I, vrel_I, rho)
        gyro = cross(w, A @ hw)
        tau = -P @ (M + gyro)
        if sc.quantization > 0.0:  # std::round: halves away from zero
            tau = sc.quantization * np.sign(tau) * np.floor(np.abs(tau) / sc.quantization + 0.5)
        small = np.abs(tau) < sc.min_torque
        in_deadband = bool(np.any(small & (tau != 0.0)))
        tau = np.where(small, 0.0, tau)
        big = np.abs(tau) > sc.max_torque
        tau = np.where(big, np.copysign(sc.max_torque, tau), tau)
        full = (np.abs(hw) >= sc.max_momentum) & (tau * hw > 0.0)
        tau = np.where(full, 0.0, tau)
        lost = M - (-(A @ tau) - gyro)
        return tau, bool(big.any()), in_deadband, bool(full.any()), math.sqrt(lost @ lost)

    s = Summary(max_wheel_momentum=np.zeros(nw))

    def emit(k, q, w, hw):
        """One output row folded into the maxima; False if the boresight misses the Earth."""
        t = ticks[k]
        R_IR, w_IR_R, _, p_T_E = reference(k)
        R_IB = quat_to_matrix(q)
        R_IC = R_IB @ R_BC
        F = R_IC.T @ R_IR                        # R_CR
        alpha = euler_231_angles(F)
        w_RC_C = R_BC.T @ w - F @ w_IR_R
        R_EI = R_EI_tick[k]
        p_S, v_S = p_tick[k], v_tick[k]
        hit = intersect_ray(sc, R_EI @ p_S, R_EI @ R_IC[:, 0])
        if hit is None:
            s.failure = f"the boresight does not meet the Earth at t = {t:.3f} s"
            return False
        r_p = R_EI.T @ hit
        rho = r_p - p_S
        v_rel = cross(w_IE_I, r_p) - v_S - cross(R_IB @ w, rho)
        kf = sc.focal_length / math.sqrt(rho @ rho)
        d = hit - p_T_E
        s.max_displacement = max(s.max_displacement, math.sqrt(d @ d))
        s.max_dV_along = max(s.max_dV_along, abs(kf * (v_rel @ R_IC[:, 1]) + sc.image_velocity))
        s.max_dV_cross = max(s.max_dV_cross, abs(kf * (v_rel @ R_IC[:, 2])))
        s.max_attitude_error = np.maximum(s.max_attitude_error, np.abs(alpha))
        s.max_rate_error = np.maximum(s.max_rate_error, np.abs(w_RC_C))
        s.max_wheel_momentum = np.maximum(s.max_wheel_momentum, np.abs(hw))
        s.duration = t - ticks[0]
        return True

    # Initial state: the reference at t0 with the requested error; the wheels hold the rest of
    # the total momentum (least norm).
    R_IR0, w_IR_R0, _, _ = reference(0)
    F0 = euler_231_matrix(sc.initial_attitude_error)
    R_IB0 = R_IR0 @ F0.T @ R_BC.T
    q0 = matrix_to_quat(R_IB0)
    q0 /= np.linalg.norm(q0)
    w0 = R_BC @ (F0 @ w_IR_R0 + sc.initial_rate_error)
    h0 = P @ (R_IB0.T @ sc.H0_I - J_true @ w0)
    x = np.concatenate((q0, w0, h0))

    for k in range(n_ticks + 1):
        x[:4] /= math.sqrt(x[:4] @ x[:4])      # back on the unit sphere at every tick
        q, w, hw = x[:4], x[4:7], x[7:]
        if sc.open_loop:
            tau = np.zeros(nw)
        else:
            tau, sat, dead, msat, lost = control(k, q, w, hw)
            s.updates += 1
            s.saturated += sat
            s.deadband += dead
            s.momentum_saturated += msat
            s.max_lost_torque = max(s.max_lost_torque, lost)
        if k % out_every == 0 and not emit(k, q, w, hw):
            break
        if k == n_ticks:
            break
        A_tau = A @ tau
        for j in range(n_sub):                   # RK4, the torques held over the tick
            n = k * n_sub + j
            p, vr, rh = p_st[n], vrel_st[n], rho_st[n]
            k1 = rates(x, A_tau, tau, p[0], vr[0], rh[0])
            k2 = rates(x + 0.5 * h * k1, A_tau, tau, p[1], vr[1], rh[1])
            k3 = rates(x + 0.5 * h * k2, A_tau, tau, p[1], vr[1], rh[1])
            k4 = rates(x + h * k3, A_tau, tau, p[2], vr[2], rh[2])
            x = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
            s.steps += 1
    s.reference_interpolated = reference.interpolated
    return s


def summary_json(sc: Scenario, s: Summary) -> dict:
    """The keys of `acsroute simulate --json` (SimulationSummaryJson)."""
    frac = (lambda n: n / s.updates) if s.updates else (lambda n: 0.0)
    return {
        "scenario": sc.name,
        "k_a_Nm": sc.k_a,
        "k_omega_Nms": sc.k_omega,
        "max_attitude_error_rad": s.max_attitude_error.tolist(),
        "max_rate_error_rad_s": s.max_rate_error.tolist(),
        "max_displacement_m": s.max_displacement,
        "max_image_velocity_error_along_m_s": s.max_dV_along,
        "max_image_velocity_error_cross_m_s": s.max_dV_cross,
        "max_wheel_momentum_Nms": s.max_wheel_momentum.tolist(),
        "max_lost_torque_Nm": s.max_lost_torque,
        "saturated_fraction": frac(s.saturated),
        "deadband_fraction": frac(s.deadband),
        "momentum_saturated_fraction": frac(s.momentum_saturated),
        "steps": s.steps,
        "rejected_steps": 0,
        "duration_s": s.duration,
        "failure": s.failure,
    }


def run(scenario_path, reference_csv, repeat=1, stride=1):
    """Loads the inputs (untimed), runs simulate() `repeat` times (timed) and returns the JSON
    object with the maxima and the timing."""
    sc = load_scenario(scenario_path)
    ref = load_reference(reference_csv, sc, stride)
    times, cpu = [], []
    for _ in range(repeat):
        start, start_cpu = time.perf_counter(), time.process_time()
        s = simulate(sc, ref)
        times.append(time.perf_counter() - start)
        cpu.append(time.process_time() - start_cpu)
    out = summary_json(sc, s)
    out["reference_samples"] = len(ref.t)
    out["reference_interpolated_instants"] = s.reference_interpolated
    out["timing"] = {"simulate_s": times, "simulate_min_s": min(times),
                     "simulate_median_s": float(np.median(times)),
                     "simulate_cpu_s": cpu, "simulate_cpu_median_s": float(np.median(cpu))}
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("scenario", help="scenario JSON (as given to acsroute simulate)")
    ap.add_argument("reference_csv", help="CSV of `acsroute reference SCENARIO --csv FILE`")
    ap.add_argument("--repeat", type=int, default=1, help="timed runs of the loop (default 1)")
    ap.add_argument("--reference-stride", type=int, default=1,
                    help="keep every K-th reference sample (interpolate in between)")
    ap.add_argument("--out", help="write the JSON here instead of stdout")
    args = ap.parse_args(argv)
    out = json.dumps(run(args.scenario, args.reference_csv, max(1, args.repeat),
                         max(1, args.reference_stride)), indent=2, sort_keys=True)
    if args.out:
        Path(args.out).write_text(out + "\n")
    else:
        print(out)


if __name__ == "__main__":
    main()
