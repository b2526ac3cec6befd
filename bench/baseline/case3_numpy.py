#!/usr/bin/env python3
"""The paper's Case 3 closed loop written the way a user would write it in Python with numpy.

A baseline for spacearm's speed: it reuses nothing from spacearm and follows the
project's specification, docs/SPEC.md, directly. Its reference trajectory is docs/SPEC.md §2's
zero-velocity reading, which `spacearm run case3` used when this was written; compare.sh checks
that the two agree, so change them together.

- Plant: docs/SPEC.md §1's closed-form two-link free-floating robot (Table 1 parameters),
  forward dynamics by ``numpy.linalg.solve``.
- Nominal model: ``D0 = 0.8 D``, ``H0 = 0.8 H`` (docs/SPEC.md §2, Cases 3-4).
- Disturbance ``tau_d(t)`` and reference ``q_d(t)``: docs/SPEC.md §2.
- Controllers (docs/SPEC.md §3): NFTSMC (``rho = 1 + 2.2|e| + 2.8|edot|``, ``N = 20``) and the paper's
  NFTSMC-WNN (one wavelet network per coordinate, 27 Mexican-hat nodes on ``{-1, 0, 1}^3``,
  dilation 2, ``psi(0) = [0.1, 0.2, 0.5]``, ``N_hat(0) = 20``, ``nW = nN = 0.01``), surface
  ``b1 = b2 = 1``, ``g1 = 2``, ``g2 = 5/3``, ``eps = 0.5``, pure sign.
- Sampled data (docs/SPEC.md §4): the controller runs every ``Tc = 1e-4 s``; its torque is held while the
  plant takes one RK4 step of ``dt = Tc``, with the disturbance evaluated at the stage times;
  adaptive states advance by forward Euler.
- Initial state ``q(0) = [2, 2, 2] rad``, at rest.

Usage::

    python3 case3_numpy.py [--duration 20] [--controllers nftsmc_wnn,nftsmc]

Prints, per controller, the wall time, the time per closed-loop step and the final ``|e|``.
Pure numpy takes tens of microseconds per step, so use ``--duration`` to shorten the run.
"""

import argparse
import math
import time

import numpy as np

# --- docs/SPEC.md §1: plant ---------------------------------------------------------------------------

M_BODY = np.array([40.0, 4.0, 3.0])  # kg
I_BODY = np.array([16.67, 1.5, 1.5])  # kg m^2
L0, L1 = 1.0, 1.0  # m
LC1, LC2 = 0.5, 0.5  # m


def closed_form_constants():
    m0, m1, m2 = M_BODY
    i0, i1, i2 = I_BODY
    m = M_BODY.sum()
    return np.array([
        i0 + m0 * (m1 + m2) * L0**2 / m,
        i1 + (m0 * m1 * LC1**2 + m0 * m2 * L1**2 + m1 * m2 * (L1 - LC1) ** 2) / m,
        i2 + (m0 + m1) * m2 * LC2**2 / m,
        m0 * L0 * (m1 * LC1 + m2 * L1) / m,
        m0 * m2 * L0 * LC2 / m,
        m2 * LC2 * (m0 * L1 + m1 * (L1 - LC1)) / m,
    ])


A = closed_form_constants()


def mass_coriolis(q, qd):
    """D(q) and the Christoffel-form H(q, qdot) of docs/SPEC.md §1 (3x3 arrays)."""
    a1, a2, a3, a4, a5, a6 = A
    c1, c2, c12 = np.cos(q[1]), np.cos(q[2]), np.cos(q[1] + q[2])
    s1, s2, s12 = np.sin(q[1]), np.sin(q[2]), np.sin(q[1] + q[2])
    d00 = a1 + a2 + a3 + 2 * a4 * c1 + 2 * a5 * c12 + 2 * a6 * c2
    d01 = a2 + a3 + a4 * c1 + a5 * c12 + 2 * a6 * c2
    d02 = a3 + a5 * c12 + a6 * c2
    d11 = a2 + a3 + 2 * a6 * c2
    d12 = a3 + a6 * c2
    D = np.array([[d00, d01, d02], [d01, d11, d12], [d02, d12, a3]])
    big_a = a4 * s1 + a5 * s12
    big_b = a5 * s12 + a6 * s2
    c = a6 * s2
    qd0, qd1, qd2 = qd
    H = np.array([
        [-big_a * qd1 - big_b * qd2, -big_a * (qd0 + qd1) - big_b * qd2, -big_b * (qd0 + qd1 + qd2)],
        [big_a * qd0 - c * qd2, -c * qd2, -c * (qd0 + qd1 + qd2)],
        [big_b * qd0 + c * qd1, c * (qd0 + qd1), 0.0],
    ])
    return D, H


def acceleration(q, qd, tau):
    D, H = mass_coriolis(q, qd)
    return np.linalg.solve(D, tau - H @ qd)


# --- docs/SPEC.md §2: disturbance, reference, nominal model -------------------------------------------

KAPPA = 0.8


def disturbance(t):
    w = 200 * math.pi * t
    return np.array([
        0.5 * math.sin(t) + 0.5 * math.sin(w),
        0.5 * math.cos(t) - 0.5 * math.sin(w),
        0.5 * math.cos(t) - 0.5 * math.cos(w),
    ])


# The literal reading of the paper's trajectory (docs/SPEC.md §2), qdot_d(0) = [0, -2, 0].
REF_C0 = np.array([1.25, 1.35, 0.55])
REF_C1 = np.array([-1.4, 1.0, 1.0])  # coefficients of e^-t
REF_C4 = np.array([0.35, 0.25, -0.25])  # coefficients of e^-4t


def reference(t):
    a, b = math.exp(-t), math.exp(-4 * t)
    return (
        REF_C0 + REF_C1 * a + REF_C4 * b,
        -REF_C1 * a - 4 * REF_C4 * b,
        REF_C1 * a + 16 * REF_C4 * b,
    )


# --- docs/SPEC.md §3: controllers ---------------------------------------------------------------------

B1, B2, G1, G2 = 1.0, 1.0, 2.0, 5.0 / 3.0
EPS = 0.5


def sig(x, a):
    return np.abs(x) ** a * np.sign(x)


def surface(e, edot):
    """s, the equivalent acceleration and ds/dedot of the NFTSM surface (paper eq. 13-16)."""
    s = e + B1 * sig(e, G1) + B2 * sig(edot, G2)
    eq = -(1 / (B2 * G2)) * (1 + B1 * G1 * np.abs(e) ** (G1 - 1)) * sig(edot, 2 - G2)
    ds_dedot = B2 * G2 * np.abs(edot) ** (G2 - 1)
    return s, eq, ds_dedot


class Nftsmc:
    """Model-based NFTSMC (paper eq. 22)."""

    name = "NFTSMC"

    def update(self, q, qd, q_ref, qd_ref, qdd_ref, tc):
        e, edot = q - q_ref, qd - qd_ref
        s, eq, _ = surface(e, edot)
        rho = 1.0 + 2.2 * np.abs(e) + 2.8 * np.abs(edot)
        v = qdd_ref + eq - (rho + EPS) * np.sign(s) - 20.0 * s
        D, H = mass_coriolis(q, qd)
        return KAPPA * D @ v + KAPPA * H @ qd


# Node centres {-1, 0, 1}^3, node j = (l0 * 3 + l1) * 3 + l2 on (e, edot, s).
CENTRES = np.array([[a, b, c] for a in (-1, 0, 1) for b in (-1, 0, 1) for c in (-1, 0, 1)], float)
DILATION = 2.0


class NftsmcWnn:
    """The paper's NFTSMC-WNN (eq. 20-24): rho_hat from a Mexican-hat wavelet network per
    coordinate and an adaptive N_hat."""

    name = "NFTSMC-WNN"

    def __init__(self):
        self.weights = np.repeat(np.array([[0.1], [0.2], [0.5]]), 27, axis=1)  # (3, 27)
        self.n_hat = np.full(3, 20.0)

    def update(self, q, qd, q_ref, qd_ref, qdd_ref, tc):
        e, edot = q - q_ref, qd - qd_ref
        s, eq, ds_dedot = surface(e, edot)
        x = np.stack([e, edot, s], axis=1)  # (3 coordinates, 3 inputs)
        z = (x[:, None, :] - CENTRES[None, :, :]) / DILATION  # (3, 27, 3)
        omega = ((1 - z**2) * np.exp(-(z**2) / 2)).prod(axis=2)  # (3, 27)
        rho_hat = (self.weights * omega).sum(axis=1)
        v = qdd_ref + eq - (rho_hat + EPS) * np.sign(s) - self.n_hat * s
        D, H = mass_coriolis(q, qd)
        tau = KAPPA * D @ v + KAPPA * H @ qd
        # Adaptive laws (eq. 23), forward Euler over Tc, after the torque.
        self.weights = self.weights + tc * 0.01 * (ds_dedot * np.abs(s))[:, None] * omega
        self.n_hat = self.n_hat + tc * 0.01 * ds_dedot * s**2
        return tau


CONTROLLERS = {"nftsmc": Nftsmc, "nftsmc_wnn": NftsmcWnn}


# --- docs/SPEC.md §4: sampled-data loop ----------------------------------------------------------------


def run(controller, duration, tc=1e-4):
    steps = int(round(duration / tc))
    q = np.array([2.0, 2.0, 2.0])
    qd = np.zeros(3)
    errors = np.empty((steps + 1, 3))  # recorded like a user would, for plots
    start = time.perf_counter()
    for k in range(steps):
        t = k * tc
        q_ref, qd_ref, qdd_ref = reference(t)
        errors[k] = q - q_ref
        tau = controller.update(q, qd, q_ref, qd_ref, qdd_ref, tc)
        # RK4 with the torque held (zero-order hold) and the disturbance at the stage times.
        h = tc
        k1x, k1v = qd, acceleration(q, qd, tau + disturbance(t))
        q2, v2 = q + 0.5 * h * k1x, qd + 0.5 * h * k1v
        k2x, k2v = v2, acceleration(q2, v2, tau + disturbance(t + 0.5 * h))
        q3, v3 = q + 0.5 * h * k2x, qd + 0.5 * h * k2v
        k3x, k3v = v3, acceleration(q3, v3, tau + disturbance(t + 0.5 * h))
        q4, v4 = q + h * k3x, qd + h * k3v
        k4x, k4v = v4, acceleration(q4, v4, tau + disturbance(t + h))
        q = q + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x)
        qd = qd + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
    wall = time.perf_counter() - start
    errors[steps] = q - reference(steps * tc)[0]
    return wall, steps, errors


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--duration", type=float, default=20.0, help="simulated time (s), default 20")
    parser.add_argument(
        "--controllers",
        default="nftsmc_wnn",
        help="comma-separated: nftsmc_wnn (default), nftsmc",
    )
    args = parser.parse_args()
    print(f"numpy {np.__version__}: Case 3, {args.duration:g} s at Tc = dt = 1e-4 s, RK4, one thread")
    for kind in args.controllers.split(","):
        controller = CONTROLLERS[kind.strip()]()
        wall, steps, errors = run(controller, args.duration)
        final = np.abs(errors[-1])
        print(
            f"{controller.name:12} wall {wall:8.3f} s  {wall / steps * 1e6:9.2f} us/step  "
            f"final |e| = [{final[0]:.12e}, {final[1]:.12e}, {final[2]:.12e}] rad"
        )


if __name__ == "__main__":
    main()
