#!/usr/bin/env python3
"""The passive dynamics of a URDF arm in Pinocchio, as an independent reference for nac-sim's.

Loads the URDF as it ships with Pinocchio's own parser (no meshes needed: only the kinematic tree
and the inertials), locks every joint but the ones named (at 0), and lets the arm fall from the
start angles under gravity (0, 0, -9.81) in the root's frame, joint torques zero but each joint's
URDF viscous damping: articulated-body forward dynamics (ABA, exact for massless intermediate
links and point masses alike), integrated by classical RK4 at a 0.1 ms step. Prints JSON:
{"pinocchio": version, "dt": 0.001, "joints": [...], "q": [[...] per ms, the start first]}.

Usage: python3 scripts/passive_reference.py URDF --joints A,B,... --q0 0.1,0.2,...
       [--duration 0.3]
Needs `pip install pin`.
"""

import argparse
import json

import numpy as np
import pinocchio as pin


def main():
    p = argparse.ArgumentParser()
    p.add_argument("urdf")
    p.add_argument("--joints", required=True)
    p.add_argument("--q0", required=True)
    p.add_argument("--duration", type=float, default=0.3)
    a = p.parse_args()
    names = a.joints.split(",")
    q0 = [float(v) for v in a.q0.split(",")]
    full = pin.buildModelFromUrdf(a.urdf)
    lock = [
        full.getJointId(n)
        for n in full.names[1:]
        if n not in names and full.joints[full.getJointId(n)].nq > 0
    ]
    model = pin.buildReducedModel(full, lock, pin.neutral(full))
    model.gravity.linear = np.array([0.0, 0.0, -9.81])
    data = model.createData()
    ids = [model.getJointId(n) for n in names]
    damping = np.array(model.damping)

    def angles(q):
        # A revolute joint's angle is its coordinate; a continuous one's is (cos, sin).
        out = []
        for j in ids:
            i = model.idx_qs[j]
            if model.nqs[j] == 2:
                out.append(float(np.arctan2(q[i + 1], q[i])))
            else:
                out.append(float(q[i]))
        return out

    q = pin.neutral(model)
    for j, angle in zip(ids, q0):
        i = model.idx_qs[j]
        if model.nqs[j] == 2:
            q[i], q[i + 1] = np.cos(angle), np.sin(angle)
        else:
            q[i] = angle
    v = np.zeros(model.nv)

    def accel(q, v):
        return pin.aba(model, data, q, v, -damping * v)

    def at(q, dq):
        return pin.integrate(model, q, dq)

    h = 1e-4
    per_ms = 10
    out = [angles(q)]
    for _ in range(int(round(a.duration * 1e3))):
        for _ in range(per_ms):
            k1v, k1a = v, accel(q, v)
            k2v, k2a = v + 0.5 * h * k1a, accel(at(q, 0.5 * h * k1v), v + 0.5 * h * k1a)
            k3v, k3a = v + 0.5 * h * k2a, accel(at(q, 0.5 * h * k2v), v + 0.5 * h * k2a)
            k4v, k4a = v + h * k3a, accel(at(q, h * k3v), v + h * k3a)
            q = at(q, h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v))
            v = v + h / 6.0 * (k1a + 2 * k2a + 2 * k3a + k4a)
        out.append(angles(q))
    print(
        json.dumps(
            {"pinocchio": pin.__version__, "dt": 1e-3, "joints": names, "q": out}
        )
    )


if __name__ == "__main__":
    main()
