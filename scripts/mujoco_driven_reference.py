#!/usr/bin/env python3
"""A driven swing in MuJoCo with nac-sim's whole control law: the second independent reference.

Reads the same JSON swing description on stdin as scripts/driven_reference.py (written by
tests/it/driven_dynamics.rs): the URDF, the driven joints and their start angles, the control
law per joint (PD gains kp and kd, isometric torque tau0, unloaded speed w_max, the
torque-velocity model, the braking factor), the desired angles and speeds of every physics step
of dt seconds (held over it), and the mass properties of the body that carries one link (the
hand with its bat).

Loads the URDF with MuJoCo's own importer (a different parser and a different dynamics code from
nac-sim's and Pinocchio's), gives the named link's body those mass properties, removes the
joints that are not driven (as Pinocchio's reduced model locks them at 0), turns every
constraint off (no contacts, no joint limits: the reference is the free arm under the law, as
Pinocchio's), and steps MuJoCo's semi-implicit Euler (the URDF's joint damping implicit) at dt/40
(25 us at nac-sim's 1 ms). At every such step the law is evaluated on the step's start state and
applied as generalized forces (scripts/control_law.py):
    tau = kp (q_des - q) + kd (clamp(qd_des, +-w_max) - qd),
    clamped to braking * tau0 where tau opposes the motion, else to the concentric limit at |qd|
    (Hill's hyperbola tau0 (w_max - |qd|) / (w_max + |qd| / kappa), linear or constant; 0 at or
    beyond w_max),
and after it every joint's speed is clamped to +-w_max (nac-sim's velocity stop). Prints JSON:
{"mujoco": version, "dt": dt, "q": [[...] per physics step, the start first], "qd": [...]}.

Usage: python3 scripts/mujoco_driven_reference.py < swing.json
Needs `pip install mujoco==4.1.0`.
"""

import json
import sys

import mujoco
import numpy as np

from control_law import capped_torque


def build(spec_json):
    spec = mujoco.MjSpec.from_file(spec_json["urdf"])
    names = spec_json["joints"]
    for joint in list(spec.joints):
        if joint.name not in names:
            spec.delete(joint)
    body = spec_json.get("body")
    if body is not None:
        carrier = spec.body(body["link"])
        if carrier is None:
            sys.exit(f"link {body['link']}: no such body in MuJoCo's model of the URDF")
        inertia = np.array(body["inertia"])
        carrier.explicitinertial = True
        carrier.mass = body["mass"]
        carrier.ipos = body["com"]
        carrier.iquat = [1.0, 0.0, 0.0, 0.0]
        carrier.fullinertia = [
            inertia[0, 0],
            inertia[1, 1],
            inertia[2, 2],
            inertia[0, 1],
            inertia[0, 2],
            inertia[1, 2],
        ]
    spec.option.timestep = spec_json["dt"] / 40
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_EULER
    spec.option.gravity = [0.0, 0.0, -9.81]
    spec.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    return spec.compile()


def main():
    spec = json.load(sys.stdin)
    model = build(spec)
    data = mujoco.MjData(model)
    names = spec["joints"]
    qadr = np.array([model.joint(n).qposadr[0] for n in names])
    vadr = np.array([model.joint(n).dofadr[0] for n in names])
    w_max = np.array(spec["w_max"])
    law = capped_torque(spec)

    data.qpos[qadr] = spec["q0"]
    mujoco.mj_forward(model, data)
    out_q, out_v = [data.qpos[qadr].tolist()], [data.qvel[vadr].tolist()]
    for q_des, qd_des in zip(spec["q_des"], spec["qd_des"]):
        q_des, qd_des = np.array(q_des), np.array(qd_des)
        for _ in range(40):
            data.qfrc_applied[vadr] = law(data.qpos[qadr], data.qvel[vadr], q_des, qd_des)
            mujoco.mj_step(model, data)
            data.qvel[vadr] = np.clip(data.qvel[vadr], -w_max, w_max)
        out_q.append(data.qpos[qadr].tolist())
        out_v.append(data.qvel[vadr].tolist())
    print(json.dumps({"mujoco": mujoco.__version__, "dt": spec["dt"], "q": out_q, "qd": out_v}))


if __name__ == "__main__":
    main()
