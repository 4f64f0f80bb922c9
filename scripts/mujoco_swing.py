#!/usr/bin/env python3
"""The same swing in MuJoCo, for `bench mujoco`'s side-by-side comparison (docs/benchmarks.md).

Loads nac-sim's arm URDF into MuJoCo with the bat nac-sim puts in its hand (--bat), mounts it
beside a tee with a free ball on flat ground as
nac-sim's scene does, and drives every joint with nac-sim's PD law (kp = 40 · effort per rad,
kd = 0.01 s · kp, torque capped at the effort) towards the desired angles nac-sim recorded for
a swing (`nac-sim swing --joints-csv PATH`). It reports MuJoCo's cost per physics step and per
rollout of STEPS steps (MuJoCo's own C++ rollout, one thread), and its own accuracy: the
largest joint-angle difference over the first 0.4 s (or the rollout) against the same swing at a
40 times finer step.

What differs from nac-sim's model (so the comparison is of cost, at equal step and equal
accuracy, not of outcomes): MuJoCo's actuators here cap torque at the effort at any speed, so
that its C++ rollout runs without Python per step (nac-sim derates it with Hill's hyperbola and
enforces the speed limits), and its contacts are soft. The swing in MuJoCo under nac-sim's whole
law, Hill cap, braking and speed limit included, is scripts/mujoco_driven_reference.py, the
accuracy reference of tests/it/driven_dynamics.rs.

Usage: python3 scripts/mujoco_swing.py JOINTS.csv [--urdf urdf/arm7.urdf] [--bat BAT.json] [--steps 451]
       [--repeats 30] [--integrator euler|implicitfast|rk4] [--horizon-ms 400] [--json OUT.json]
       [--no-accuracy] [--serve] [--mount X Y Z YAW_DEG] [--efforts E1,E2,...] [--bare]
--mount places the root as nac-sim's scene does (default: the shipped arm's, (0, 1.05, 1.40) m
turned -90 deg about Z); --efforts gives the driven joints' efforts (N·m, in the CSV's order)
where MuJoCo's importer keeps none. --bare loads a copy of the URDF without its visual and
collision elements (a robot package's meshes need not be found; nac-sim's Rapier world has no
collider either), with every joint nac-sim does not drive made fixed (nac-sim holds them) and
massless moving links given 1e-6 kg and 1e-10 kg·m² (MuJoCo refuses them).
With --serve it writes "ready", then for every line N read from standard input times N rollouts
and writes their times (s) as one JSON list, until its input ends: `bench mujoco` interleaves
those batches with its own, so that both engines are timed under the same load of the machine.
Needs `pip install mujoco==4.1.0`.
"""

import argparse
import csv
import json
import math
import statistics
import sys
import time

import mujoco
import numpy as np
from mujoco import rollout as mj_rollout


def load_targets(path):
    """Desired angles per 1 ms control period from nac-sim's joints CSV (rows after the first)."""
    with open(path) as f:
        rows = list(csv.reader(f))
    header, data = rows[0], rows[1:]
    names = [h[:-4] for h in header[1:] if h.endswith("_des")]
    q_des = []
    for row in data[1:]:
        values = [float(v) for v in row[1:]]
        q_des.append(values[0::2])
    return names, q_des


def add_bat(spec, bat):
    """Welds nac-sim's held bat to its end link: a body at the grip frame with the bat's mass
    properties and collision capsules. The capsules touch the ball, the tee and the ground but
    not the arm (nac-sim does not check a held bat against its own arm either)."""
    parent = spec.body(bat["parent"])
    body = parent.add_body(
        name="bat",
        pos=bat["pos"],
        quat=bat["quat"],
        mass=bat["mass"],
        ipos=bat["com"],
        inertia=bat["inertia"],
        explicitinertial=True,
    )
    for capsule in bat["capsules"]:
        body.add_geom(
            type=mujoco.mjtGeom.mjGEOM_CAPSULE,
            fromto=capsule["fromto"],
            size=[capsule["radius"], 0, 0],
            contype=2,
            conaffinity=2,
            density=0,
        )


def bare_copy(urdf, names, folder):
    """The URDF without visual and collision elements, the joints not in `names` fixed."""
    import os
    import xml.etree.ElementTree as ET

    tree = ET.parse(urdf)
    for link in tree.getroot().findall("link"):
        for tag in ("visual", "collision"):
            for e in link.findall(tag):
                link.remove(e)
    for joint in tree.getroot().findall("joint"):
        if joint.get("name") not in names:
            joint.set("type", "fixed")
            for e in joint.findall("mimic"):
                joint.remove(e)
    out = os.path.join(folder, "bare.urdf")
    tree.write(out)
    return out


def build(urdf, names, dt, integrator, bat=None, mount=(0.0, 1.05, 1.40, -90.0), efforts=None,
          bare=False):
    if bare:
        import tempfile

        urdf = bare_copy(urdf, names, tempfile.mkdtemp())
    spec = mujoco.MjSpec.from_file(urdf)
    if bare:
        # A robot package's end link is often fixed to its parent: it stays a body of its own,
        # for the held bat to be welded to. Massless links that a joint moves (the human-body
        # model's chain them between its 3-DOF joints) get MuJoCo's smallest mass and inertia.
        spec.compiler.fusestatic = False
        spec.compiler.boundmass = 1e-6
        spec.compiler.boundinertia = 1e-10
    if bat is not None:
        add_bat(spec, bat)
    spec.option.timestep = dt
    spec.option.integrator = {
        "euler": mujoco.mjtIntegrator.mjINT_EULER,
        "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
        "rk4": mujoco.mjtIntegrator.mjINT_RK4,
    }[integrator]
    spec.option.gravity = [0, 0, -9.81]
    root = spec.worldbody.first_body()
    # nac-sim's mount: the root at (x, y, z) m, turned by the yaw about Z.
    root.pos = list(mount[:3])
    half = math.radians(mount[3]) / 2
    root.quat = [math.cos(half), 0, 0, math.sin(half)]
    world = spec.worldbody
    # The ground, the tee and the ball touch the arm (contype 1) and the bat (contype 2).
    scene = {"contype": 3, "conaffinity": 3}
    world.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[100, 100, 0.1], **scene)
    world.add_geom(
        type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.02, 0.35, 0], pos=[0, 0, 0.35], **scene
    )
    ball = world.add_body(pos=[0, 0, 0.70 + 0.0366])
    ball.add_freejoint()
    ball.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.0366, 0, 0], mass=0.145, **scene)
    model0 = spec.compile()
    for k, name in enumerate(names):
        j = model0.joint(name)
        effort = float(model0.jnt_actfrcrange[j.id][1]) if model0.jnt_actfrclimited[j.id] else None
        if effort is None or effort <= 0:
            effort = efforts[k] if efforts else EFFORT[name]
        kp, kd = 40.0 * effort, 0.01 * 40.0 * effort
        # force = kp·ctrl − kp·q − kd·q̇ with ctrl = q_des + (kd/kp)·q̇_des: nac-sim's PD law.
        spec.add_actuator(
            target=name,
            trntype=mujoco.mjtTrn.mjTRN_JOINT,
            gaintype=mujoco.mjtGain.mjGAIN_FIXED,
            gainprm=[kp] + [0] * 9,
            biastype=mujoco.mjtBias.mjBIAS_AFFINE,
            biasprm=[0, -kp, -kd] + [0] * 7,
            forcelimited=True,
            forcerange=[-effort, effort],
            ctrllimited=False,
        )
    return spec.compile()


# The efforts of urdf/arm7.urdf (N·m), used when MuJoCo's importer keeps no force range.
EFFORT = {
    "shoulder_yaw": 90.0,
    "shoulder_pitch": 90.0,
    "shoulder_roll": 48.0,
    "elbow": 58.0,
    "wrist_roll": 14.7,
    "wrist_pitch": 9.7,
    "wrist_yaw": 10.3,
}


def rollout(model, names, q_des, steps, control_dt=0.001):
    """Runs `steps` control periods from the first desired pose; returns joint angles per period."""
    data = mujoco.MjData(model)
    qadr = [model.joint(n).qposadr[0] for n in names]
    for k, a in enumerate(qadr):
        data.qpos[a] = q_des[0][k]
    mujoco.mj_forward(model, data)
    substeps = max(1, round(control_dt / model.opt.timestep))
    out = []
    for i in range(steps):
        row = q_des[min(i, len(q_des) - 1)]
        prev = q_des[max(i - 1, 0)]
        for k in range(len(names)):
            qd = (row[k] - prev[k]) / control_dt
            data.ctrl[k] = row[k] + 0.01 * qd
        for _ in range(substeps):
            mujoco.mj_step(model, data)
        out.append([float(data.qpos[a]) for a in qadr])
    return out


def controls(names, q_des, steps, control_dt=0.001):
    """The actuators' controls per control period: q_des + (kd/kp)·q̇_des, q̇_des by differences."""
    out = np.zeros((steps, len(names)))
    for i in range(steps):
        row = q_des[min(i, len(q_des) - 1)]
        prev = q_des[max(i - 1, 0)]
        for k in range(len(names)):
            out[i, k] = row[k] + 0.01 * (row[k] - prev[k]) / control_dt
    return out


def initial_state(model, names, q0):
    data = mujoco.MjData(model)
    for k, n in enumerate(names):
        data.qpos[model.joint(n).qposadr[0]] = q0[k]
    mujoco.mj_forward(model, data)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state = np.zeros(mujoco.mj_stateSize(model, spec))
    mujoco.mj_getState(model, data, state, spec)
    return data, state


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("joints_csv")
    p.add_argument("--urdf", default="urdf/arm7.urdf")
    p.add_argument("--steps", type=int, default=451)
    p.add_argument("--repeats", type=int, default=30)
    p.add_argument("--integrator", default="euler", choices=["euler", "implicitfast", "rk4"])
    p.add_argument("--horizon-ms", type=int, default=400, help="span of the accuracy check")
    p.add_argument("--json")
    p.add_argument("--no-accuracy", action="store_true", help="time only (no 40x finer run)")
    p.add_argument("--serve", action="store_true", help="time batches asked for on stdin")
    p.add_argument("--bat", help="JSON of the bat nac-sim holds in the end link (bench mujoco)")
    p.add_argument("--mount", type=float, nargs=4, default=[0.0, 1.05, 1.40, -90.0],
                   metavar=("X", "Y", "Z", "YAW_DEG"), help="the root's place (m) and yaw (deg)")
    p.add_argument("--efforts", help="the driven joints' efforts (N·m), comma-separated")
    p.add_argument("--bare", action="store_true", help="no meshes; joints not driven fixed")
    a = p.parse_args()
    efforts = [float(x) for x in a.efforts.split(",")] if a.efforts else None
    names, q_des = load_targets(a.joints_csv)
    bat = None
    if a.bat:
        with open(a.bat) as f:
            bat = json.load(f)
    model = build(a.urdf, names, 0.001, a.integrator, bat, a.mount, efforts, a.bare)
    # Timing: MuJoCo's own C++ rollout of the control sequence, one thread, no Python per step.
    ctrl = controls(names, q_des, a.steps)[None]
    data, state0 = initial_state(model, names, q_des[0])
    mj_rollout.rollout(model, data, state0[None], ctrl)
    if a.serve:
        print("ready", flush=True)
        for line in sys.stdin:
            batch = []
            for _ in range(int(line)):
                t0 = time.perf_counter()
                mj_rollout.rollout(model, data, state0[None], ctrl)
                batch.append(time.perf_counter() - t0)
            print(json.dumps(batch), flush=True)
        return 0
    times = []
    for _ in range(a.repeats):
        t0 = time.perf_counter()
        mj_rollout.rollout(model, data, state0[None], ctrl)
        times.append(time.perf_counter() - t0)
    step_only = statistics.median(times) / a.steps
    horizon = min(a.horizon_ms, a.steps)
    error = 0.0
    if not a.no_accuracy:
        fine = build(a.urdf, names, 0.001 / 40, a.integrator, bat, a.mount, efforts, a.bare)
        coarse_q = rollout(model, names, q_des, a.steps)
        fine_q = rollout(fine, names, q_des, a.steps)
        error = max(
            abs(x - y) for r, s in zip(coarse_q[:horizon], fine_q[:horizon]) for x, y in zip(r, s)
        )
    result = {
        "mujoco": mujoco.__version__,
        "integrator": a.integrator,
        "steps": a.steps,
        "rollout_ms_median": statistics.median(times) * 1e3,
        "rollout_ms_min": min(times) * 1e3,
        "step_us": step_only * 1e6,
        "joint_error_rad_vs_fine": error,
        "horizon_ms": horizon,
    }
    print(
        f"MuJoCo {result['mujoco']} ({a.integrator}, 1 ms): {result['step_us']:.1f} µs per step, "
        f"{result['rollout_ms_median']:.2f} ms per rollout of {a.steps} steps (median of {a.repeats}); "
        f"joint error vs a 25 µs step over the first {horizon} ms: {error:.5f} rad"
    )
    if a.json:
        with open(a.json, "w") as f:
            json.dump(result, f, indent=2)


if __name__ == "__main__":
    sys.exit(main())
