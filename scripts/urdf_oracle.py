#!/usr/bin/env python3
"""urdfdom through Pinocchio as the judge of a URDF reading.

    urdf_oracle.py JOBS.json OUT.json

JOBS.json is a list of {"urdf": PATH, "report": PATH or null}, each report a `nac-sim check
--json` of that file (with --probes). For each file this loads the URDF with
pinocchio.buildModelFromUrdf (urdfdom parses it; fixed base) and writes, in the same order:

    {"accepted": bool, "error": urdfdom's first error where it refuses, "logged": every error
     urdfdom logged (it logs an element it cannot read, and reads on),
     "joints": [{"name", "type", "parent"}],            # every joint of the model but the universe
     "bodies": {joint: {"mass", "com", "inertia"}},      # "" for the root's body (joint 0)
     "probes": [{"links": {link: [position, rotation row-major]}, "gravity": [torque per driven joint]}]}

The probes are the report's configurations: its driven joints at their angles, held joints at
their `held_at`, followers (`<mimic>` of a driven joint) at multiplier · leader + offset
(continuous joints as Pinocchio's (cos, sin)), the rest neutral. A leader's gravity torque is
its own plus each follower's times its multiplier (virtual work through the coupling). Units: SI.
"""

import json
import os
import sys
import tempfile

import numpy as np
import pinocchio as pin


def errors_in(log: str) -> list:
    """urdfdom's logged errors ("Error:   …" lines)."""
    return [l.strip()[len("Error:"):].strip() for l in log.splitlines() if l.strip().startswith("Error:")]


def load(path: str):
    """(model or None, urdfdom's logged errors, the refusal's text or None); urdfdom's log (on
    fd 2) is captured: it logs an element it cannot read and reads on."""
    with tempfile.TemporaryFile(mode="w+") as err:
        saved = os.dup(2)
        os.dup2(err.fileno(), 2)
        model, refusal = None, None
        try:
            model = pin.buildModelFromUrdf(path)
        except Exception as e:  # noqa: BLE001 - any refusal is data here
            refusal = str(e).splitlines()[0]
        finally:
            os.dup2(saved, 2)
            os.close(saved)
        err.seek(0)
        logged = errors_in(err.read())
    if refusal and logged:
        refusal = logged[0]
    return model, logged, refusal


def set_angle(model, q, name: str, value: float) -> None:
    if not model.existJointName(name):
        return
    j = model.joints[model.getJointId(name)]
    if j.nq == 1:
        q[j.idx_q] = value
    elif j.nq == 2 and j.nv == 1:
        q[j.idx_q], q[j.idx_q + 1] = np.cos(value), np.sin(value)


def judge(job: dict) -> dict:
    model, logged, error = load(job["urdf"])
    if model is None:
        return {"accepted": False, "error": error, "logged": logged}
    data = model.createData()
    joints = [{"name": model.names[i], "type": model.joints[i].shortname(),
               "parent": model.names[model.parents[i]]} for i in range(1, model.njoints)]
    bodies = {}
    for i in range(model.njoints):
        inertia = model.inertias[i]
        bodies["" if i == 0 else model.names[i]] = {
            "mass": float(inertia.mass), "com": inertia.lever.tolist(),
            "inertia": np.asarray(inertia.inertia).reshape(-1).tolist()}
    out = {"accepted": True, "error": None, "logged": logged, "joints": joints, "bodies": bodies, "probes": []}
    report = json.load(open(job["report"])) if job.get("report") else None
    if not report:
        return out
    held = {j["name"]: j["held_at"] for j in report["joints"] if j.get("held_at")}
    for p in report["probes"]:
        q = pin.neutral(model)
        for name, value in held.items():
            set_angle(model, q, name, value)
        for name, value in zip(report["driven"], p["q"]):
            set_angle(model, q, name, value)
        angle = dict(zip(report["driven"], p["q"]))
        followers = [(j["name"], *j["follows"]) for j in report["joints"] if j.get("follows")]
        for name, leader, m, o in followers:
            set_angle(model, q, name, m * angle[leader] + o)
        pin.framesForwardKinematics(model, data, q)
        links = {}
        for f, frame in enumerate(model.frames):
            if frame.type == pin.FrameType.BODY:
                m = data.oMf[f]
                links[frame.name] = [m.translation.tolist(), np.asarray(m.rotation).reshape(-1).tolist()]
        g = pin.computeGeneralizedGravity(model, data, q)
        gravity = []
        def torque(name):
            j = model.joints[model.getJointId(name)] if model.existJointName(name) else None
            return float(g[j.idx_v]) if j is not None else None
        for name in report["driven"]:
            tau = torque(name)
            for follower, leader, m, _ in followers:
                if leader == name and tau is not None:
                    tau += m * torque(follower)
            gravity.append(tau)
        out["probes"].append({"links": links, "gravity": gravity})
    return out


def main() -> None:
    jobs = json.load(open(sys.argv[1]))
    results = [judge(job) for job in jobs]
    with open(sys.argv[2], "w") as f:
        json.dump({"pinocchio": pin.__version__, "results": results}, f)


if __name__ == "__main__":
    main()
