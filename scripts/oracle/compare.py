#!/usr/bin/env python3
"""Independent oracles for spacearm's spatial free-floating model: MuJoCo and Pinocchio.

    python scripts/oracle/compare.py CASE.json RESULT.json

CASE.json is written by spacearm (crates/urdf/tests/oracle_support, or
`cargo run -p spacearm-urdf --example oracle_case -- FILE.urdf CASE.json`): the URDF path, the
coordinate names, random states of the full floating system with our inertia matrix, bias and
forward dynamics at each, and a 5 s open-loop trajectory. This script loads the same URDF into
both engines, evaluates the same quantities in the same coordinates, integrates the trajectory
with the same fixed-step RK4 and quaternion rule, and writes the largest discrepancies to
RESULT.json (also printed as a table). The Rust test asserts on them.

Coordinates (spacearm's, docs/SPEC.md §7): nu = (v0, w0, qdot) with v0 the velocity of the base frame
origin in the world frame and w0 the base angular velocity in the base frame; the generalized
force is (f world, n base frame, tau). MuJoCo's free joint uses exactly these, so its qM (via
mj_fullM), qfrc_bias and qacc compare directly. Pinocchio's free flyer keeps v = (R^T v0, w0,
qdot), i.e. v = P nu with P = diag(R^T, 1, 1); then M = P^T M_pin P, c = P^T (c_pin + M_pin
Pdot nu) with Pdot nu = (-w0 x R^T v0, 0, 0), and v0dot = R (a_lin + w0 x R^T v0).

Quaternion rule (the same as spacearm's rk4_step): Qdot = 1/2 Q (x) (0, w0) integrated as four
state components in every RK4 stage, the engines always given Q/|Q|, and Q renormalised after
each step. Joint torques are held over each step at their value at the step start.

Nothing is saved to or reloaded from MJCF (that would round inertias to 6 digits).

The trajectory's joint torques are a joint-space PD about the start plus a sinusoidal drive,
computed by both sides from their own state at each step start (the case's `drive`).

Each entry is compared on its own scale; RESULT.json gives, per engine, the largest ratio of a
difference to its scale (the Rust test holds the tolerances), eps being the double's epsilon and
H the oracle's inertia matrix at the state:
  mass_matrix   |dH_ij| / (eps sqrt(H_ii H_jj))
  bias          |dc_i| / (eps sqrt(H_ii nu^T H nu) w), w the largest base or joint rate
  acceleration  |da_i| / (eps cond(H) sqrt(a^T H a / H_ii))
  trajectory_*  |dx_i(t)| / max_t |x_i(t)|, each coordinate over its largest magnitude
and, under `<engine>_legacy`, the old rule: the largest difference over max(1, largest |entry|).
"""

import json
import sys

import mujoco
import numpy as np
import pinocchio as pin


def quat_to_rot(q):
    w, x, y, z = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def quat_rate(q, w):
    q0, q1, q2, q3 = q
    return 0.5 * np.array(
        [
            -q1 * w[0] - q2 * w[1] - q3 * w[2],
            q0 * w[0] + q2 * w[2] - q3 * w[1],
            q0 * w[1] + q3 * w[0] - q1 * w[2],
            q0 * w[2] + q1 * w[1] - q2 * w[0],
        ]
    )


def mujoco_model(urdf):
    """The URDF in MuJoCo with a free joint added to its root body (the base); gravity,
    contacts, constraints (joint limits) and springs/dampers off. Compiled in memory: no MJCF is
    written, so nothing is rounded."""
    spec = mujoco.MjSpec.from_file(urdf)
    spec.worldbody.first_body().add_freejoint()
    spec.option.gravity = [0.0, 0.0, 0.0]
    spec.option.disableflags |= (
        mujoco.mjtDisableBit.mjDSBL_CONTACT
        | mujoco.mjtDisableBit.mjDSBL_LIMIT
        | mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
        | mujoco.mjtDisableBit.mjDSBL_SPRING
        | mujoco.mjtDisableBit.mjDSBL_DAMPER
        | mujoco.mjtDisableBit.mjDSBL_GRAVITY
    )
    return spec.compile()


class MuJoCoOracle:
    """MuJoCo (see mujoco_model)."""

    name = "mujoco"

    def __init__(self, urdf, coordinates):
        self.m = mujoco_model(urdf)
        self.d = mujoco.MjData(self.m)
        self.n = len(coordinates)
        self.qadr = [self.m.joint(c).qposadr[0] for c in coordinates]
        self.vadr = [self.m.joint(c).dofadr[0] for c in coordinates]
        assert self.m.nv == 6 + self.n, (self.m.nv, self.n)
        # Our velocity index -> MuJoCo dof index.
        self.perm = np.array(list(range(6)) + self.vadr)

    def load(self, s):
        d = self.d
        d.qpos[:3] = s["position"]
        d.qpos[3:7] = np.asarray(s["quaternion"]) / np.linalg.norm(s["quaternion"])
        d.qvel[:3] = s["v0"]
        d.qvel[3:6] = s["w0"]
        for k in range(self.n):
            d.qpos[self.qadr[k]] = s["q"][k]
            d.qvel[self.vadr[k]] = s["qdot"][k]

    def evaluate(self, s, force):
        """(M, c, nudot) in our coordinates for state s and generalized force (f, n, tau)."""
        self.load(s)
        d = self.d
        d.qfrc_applied[:] = 0.0
        d.qfrc_applied[self.perm] = force
        mujoco.mj_forward(self.m, d)
        full = np.zeros((self.m.nv, self.m.nv))
        mujoco.mj_fullM(self.m, d, full)  # MuJoCo 4.x: (model, data, dst)
        p = self.perm
        return full[np.ix_(p, p)], d.qfrc_bias[p].copy(), d.qacc[p].copy()


class PinocchioOracle:
    """Pinocchio's URDF model on a free flyer, without gravity."""

    name = "pinocchio"

    def __init__(self, urdf, coordinates):
        self.m = pin.buildModelFromUrdf(urdf, pin.JointModelFreeFlyer())
        self.m.gravity = pin.Motion.Zero()  # Pinocchio's default is -9.81 m/s² along z
        self.d = self.m.createData()
        self.n = len(coordinates)
        self.joints = [self.m.joints[self.m.getJointId(c)] for c in coordinates]
        assert self.m.nv == 6 + self.n

    def vectors(self, s):
        r = quat_to_rot(s["quaternion"])
        q = np.zeros(self.m.nq)
        v = np.zeros(self.m.nv)
        quat = np.asarray(s["quaternion"]) / np.linalg.norm(s["quaternion"])
        q[:3] = s["position"]
        q[3:7] = [quat[1], quat[2], quat[3], quat[0]]  # x y z w
        vb = r.T @ np.asarray(s["v0"])
        v[:3] = vb
        v[3:6] = s["w0"]
        for k, j in enumerate(self.joints):
            if j.nq == 2:  # continuous joint: (cos, sin)
                q[j.idx_q] = np.cos(s["q"][k])
                q[j.idx_q + 1] = np.sin(s["q"][k])
            else:
                q[j.idx_q] = s["q"][k]
            v[j.idx_v] = s["qdot"][k]
        return r, q, v, vb

    def evaluate(self, s, force):
        r, q, v, vb = self.vectors(s)
        m, d = self.m, self.d
        nv = m.nv
        perm = np.array(list(range(6)) + [j.idx_v for j in self.joints])
        P = np.eye(nv)
        P[:3, :3] = r.T
        pin.crba(m, d, q)
        mp = np.triu(d.M) + np.triu(d.M, 1).T
        cp = pin.nonLinearEffects(m, d, q, v)
        w0 = np.asarray(s["w0"])
        pdot_nu = np.zeros(nv)
        pdot_nu[:3] = -np.cross(w0, vb)
        # Our nu in pinocchio's dof order: (v0, w0, qdot[perm]).
        M = P.T @ mp @ P
        c = P.T @ (cp + mp @ pdot_nu)
        # tau_pin = P^-T Q: (R^T f, n, tau).
        force = np.asarray(force, dtype=float)
        fp = np.zeros(nv)
        fp[:3] = r.T @ force[:3]
        fp[3:6] = force[3:6]
        fp[perm[6:]] = force[6:]
        a = pin.aba(m, d, q, v, fp)
        acc = np.zeros(nv)
        acc[:3] = r @ (a[:3] + np.cross(w0, vb))
        acc[3:6] = a[3:6]
        acc[6:] = a[perm[6:]]
        return M[np.ix_(perm, perm)], c[perm], acc


def rate(oracle, s, force):
    _, _, acc = oracle.evaluate(s, force)
    return {
        "position": np.asarray(s["v0"], dtype=float),
        "quaternion": quat_rate(np.asarray(s["quaternion"], dtype=float), np.asarray(s["w0"], dtype=float)),
        "q": np.asarray(s["qdot"], dtype=float),
        "v0": acc[:3],
        "w0": acc[3:6],
        "qdot": acc[6:],
    }


KEYS = ["position", "quaternion", "q", "v0", "w0", "qdot"]


def advance(s, k, h):
    return {key: np.asarray(s[key], dtype=float) + h * k[key] for key in KEYS}


def rk4(oracle, s, force, dt):
    k1 = rate(oracle, s, force)
    k2 = rate(oracle, advance(s, k1, 0.5 * dt), force)
    k3 = rate(oracle, advance(s, k2, 0.5 * dt), force)
    k4 = rate(oracle, advance(s, k3, dt), force)
    out = {key: np.asarray(s[key], dtype=float) + dt / 6.0 * (k1[key] + 2 * (k2[key] + k3[key]) + k4[key]) for key in KEYS}
    out["quaternion"] = out["quaternion"] / np.linalg.norm(out["quaternion"])
    return out


def torques(drive, t, q, qdot):
    """The joint torques at t in joint state (q, qdot): the Drive of
    crates/urdf/tests/oracle_support/mod.rs, term by term in the same order."""
    a, q0 = drive["a"], drive["q0"]
    wn, zeta = drive["wn"], drive["zeta"]
    out = []
    for row in a:
        tau = 0.0
        for j, a_kj in enumerate(row):
            u = drive["drive"] * np.sin((0.7 + 0.23 * j) * t + 0.4 * j) - wn * wn * (q[j] - q0[j]) - 2.0 * zeta * wn * qdot[j]
            tau += a_kj * u
        out.append(tau)
    return out


EPS = float(np.finfo(float).eps)


def legacy(ours, theirs):
    """The largest difference over max(1, largest |entry|): one scale for every entry."""
    ours = np.asarray(ours, dtype=float)
    theirs = np.asarray(theirs, dtype=float)
    return float(np.max(np.abs(ours - theirs)) / max(1.0, float(np.max(np.abs(theirs)))))


def scaled(ours, theirs, scale):
    """The largest per-entry difference, each entry over its own scale (a NaN anywhere is NaN)."""
    diff = np.abs(np.asarray(ours, dtype=float) - np.asarray(theirs, dtype=float))
    if np.isnan(diff).any():
        return float("nan")
    # An exact match passes whatever its scale (an entry that stays 0 has scale 0).
    with np.errstate(divide="ignore", invalid="ignore"):
        d = np.where(diff == 0.0, 0.0, diff / scale)
    return float(np.max(d))


def state_scales(s, M, acc):
    """The scale of each entry at one state, from the oracle's M (see the module's rules)."""
    d = np.sqrt(np.diag(M))
    nu = np.concatenate([s["v0"], s["w0"], s["qdot"]]).astype(float)
    rate = max(float(np.max(np.abs(s["w0"]))), float(np.max(np.abs(s["qdot"]))))
    cond = float(np.linalg.cond(M))
    return {
        "mass_matrix": EPS * np.outer(d, d),
        "bias": EPS * d * np.sqrt(nu @ M @ nu) * rate,
        "acceleration": EPS * cond * np.sqrt((acc @ M @ acc) / np.diag(M)),
    }


def worse(table, quantity, value):
    old = table.get(quantity, 0.0)
    table[quantity] = value if (np.isnan(value) or np.isnan(old)) else max(old, value)


def compare(case, oracle):
    """The largest discrepancies: `scaled` by the rules of the module docstring, and `legacy`."""
    new, old = {}, {}
    for st in case["states"]:
        s = st["state"]
        force = np.concatenate([st["base_force"], st["base_torque"], st["tau"]])
        M, c, acc = oracle.evaluate(s, force)
        scales = state_scales(s, M, acc)
        for quantity, theirs in (("mass_matrix", M), ("bias", c), ("acceleration", acc)):
            worse(new, quantity, scaled(st[quantity], theirs, scales[quantity]))
            worse(old, quantity, legacy(st[quantity], theirs))
    traj = case["trajectory"]
    s = {key: np.asarray(traj["initial"][key], dtype=float) for key in KEYS}
    dt = traj["dt"]
    every = traj["sample_every"]
    samples = traj["samples"]
    ours, theirs = [], []

    def vectors(state):
        return {
            "trajectory_q": np.asarray(state["q"], dtype=float),
            "trajectory_quaternion": np.asarray(state["quaternion"], dtype=float),
            "trajectory_position": np.asarray(state["position"], dtype=float),
            "trajectory_velocity": np.concatenate([state["v0"], state["w0"], state["qdot"]]).astype(float),
        }

    def record(sample, s):
        ref, got = vectors(sample["state"]), vectors(s)
        # Q and -Q are the same attitude.
        if np.dot(ref["trajectory_quaternion"], got["trajectory_quaternion"]) < 0:
            got["trajectory_quaternion"] = -got["trajectory_quaternion"]
        ours.append(ref)
        theirs.append(got)

    record(samples[0], s)
    for step in range(traj["steps"]):
        t = step * dt
        force = np.concatenate([np.zeros(3), traj["base_torque"], torques(traj["drive"], t, s["q"], s["qdot"])])
        s = rk4(oracle, s, force, dt)
        if (step + 1) % every == 0:
            record(samples[(step + 1) // every], s)
    for quantity in ("trajectory_q", "trajectory_quaternion", "trajectory_position", "trajectory_velocity"):
        a = np.array([x[quantity] for x in ours])
        b = np.array([x[quantity] for x in theirs])
        # Each coordinate over its own largest magnitude along the trajectory.
        new[quantity] = scaled(a, b, np.max(np.abs(b), axis=0))
        old[quantity] = max(legacy(x, y) for x, y in zip(a, b))
    return new, old


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        sys.exit(2)
    case = json.load(open(sys.argv[1]))
    result = {
        "versions": {"mujoco": mujoco.__version__, "pinocchio": pin.__version__},
        "urdf": case["urdf"],
    }
    for cls in (MuJoCoOracle, PinocchioOracle):
        oracle = cls(case["urdf"], case["coordinates"])
        new, old = compare(case, oracle)
        result[oracle.name] = new
        result[oracle.name + "_legacy"] = old
    json.dump(result, open(sys.argv[2], "w"), indent=1)
    print(f"{case['urdf']}: largest discrepancy per entry, each over its own scale (module docstring)")
    for name in ("mujoco", "pinocchio"):
        print(f"  {name:<10}" + "  ".join(f"{k} {v:.2g}" for k, v in result[name].items()))
    print("  and by the single scale max(1, largest |entry|):")
    for name in ("mujoco", "pinocchio"):
        print(f"  {name:<10}" + "  ".join(f"{k} {v:.2g}" for k, v in result[name + "_legacy"].items()))


if __name__ == "__main__":
    main()
