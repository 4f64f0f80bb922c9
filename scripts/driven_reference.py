#!/usr/bin/env python3
"""A driven swing in Pinocchio, as an independent reference for nac-sim's joint dynamics.

Reads a JSON swing description on stdin (written by nac-sim's tests, see
tests/it/driven_dynamics.rs): the URDF, the driven joints and their start angles, nac-sim's
control law per joint (PD gains kp and kd, isometric torque tau0, unloaded speed w_max, the
torque-velocity model: Hill's hyperbola with curvature kappa or linear or constant, the braking
factor), the desired angles and speeds of every physics step of dt seconds (held over it), and
the mass properties (kg, m, kg m^2, in the link's frame) of the body that carries one link (the
hand with its bat, which the URDF does not contain).

Simulates the arm with Pinocchio's articulated-body algorithm (ABA), the other joints locked at
0, gravity (0, 0, -9.81) in the root's frame (nac-sim mounts the root with a yaw only), each
joint's URDF viscous damping, and the control law (scripts/control_law.py) evaluated continuously:
    tau = kp (q_des - q) + kd (clamp(qd_des, +-w_max) - qd),
    clamped to braking * tau0 where tau opposes the motion, else to the concentric limit at |qd|
    (tau0 (w_max - |qd|) / (w_max + |qd| / kappa) for Hill; 0 at or beyond w_max),
integrated by classical RK4 at dt/40 (25 us at nac-sim's 1 ms), every joint's speed
clamped to +-w_max after each step (nac-sim's velocity stop). Prints JSON:
{"pinocchio": version, "dt": dt, "q": [[...] per physics step, the start first],
 "qd": [[...] likewise]}.

Usage: python3 scripts/driven_reference.py < swing.json
Needs `pip install pin`.
"""

import json
import sys

import numpy as np
import pinocchio as pin

from control_law import capped_torque


def main():
    spec = json.load(sys.stdin)
    names = spec["joints"]
    full = pin.buildModelFromUrdf(spec["urdf"])
    lock = [
        full.getJointId(n)
        for n in full.names[1:]
        if n not in names and full.joints[full.getJointId(n)].nq > 0
    ]
    model = pin.buildReducedModel(full, lock, pin.neutral(full))
    model.gravity.linear = np.array([0.0, 0.0, -9.81])
    body = spec.get("body")
    if body is not None:
        # The body carrying `link`: its frame's placement in the joint that moves it.
        frame = model.frames[model.getFrameId(body["link"])]
        inertia = pin.Inertia(
            body["mass"], np.array(body["com"]), np.array(body["inertia"])
        )
        model.inertias[frame.parentJoint] = frame.placement.act(inertia)
    data = model.createData()
    ids = [model.getJointId(n) for n in names]
    for j in ids:
        if model.nqs[j] != 1:
            sys.exit(f"joint {model.names[j]}: only revolute joints are supported")
    iq = np.array([model.idx_qs[j] for j in ids])
    iv = np.array([model.idx_vs[j] for j in ids])
    damping = np.array(model.damping)
    w_max = np.array(spec["w_max"])
    law = capped_torque(spec)

    def torques(q, v, q_des, qd_des):
        out = np.zeros(model.nv)
        out[iv] = law(q[iq], v[iv], q_des, qd_des)
        return out

    def accel(q, v, q_des, qd_des):
        return pin.aba(model, data, q, v, torques(q, v, q_des, qd_des) - damping * v)

    def at(q, dq):
        return pin.integrate(model, q, dq)

    q = pin.neutral(model)
    q[iq] = spec["q0"]
    v = np.zeros(model.nv)
    h, per_period = spec["dt"] / 40, 40
    out_q, out_v = [q[iq].tolist()], [v[iv].tolist()]
    for q_des, qd_des in zip(spec["q_des"], spec["qd_des"]):
        q_des, qd_des = np.array(q_des), np.array(qd_des)
        for _ in range(per_period):
            k1v, k1a = v, accel(q, v, q_des, qd_des)
            v2 = v + 0.5 * h * k1a
            k2v, k2a = v2, accel(at(q, 0.5 * h * k1v), v2, q_des, qd_des)
            v3 = v + 0.5 * h * k2a
            k3v, k3a = v3, accel(at(q, 0.5 * h * k2v), v3, q_des, qd_des)
            v4 = v + h * k3a
            k4v, k4a = v4, accel(at(q, h * k3v), v4, q_des, qd_des)
            q = at(q, h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v))
            v = v + h / 6.0 * (k1a + 2 * k2a + 2 * k3a + k4a)
            v[iv] = np.clip(v[iv], -w_max, w_max)
        out_q.append(q[iq].tolist())
        out_v.append(v[iv].tolist())
    print(json.dumps({"pinocchio": pin.__version__, "dt": spec["dt"], "q": out_q, "qd": out_v}))


if __name__ == "__main__":
    main()
