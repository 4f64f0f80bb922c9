"""nac-sim's control law per joint, for the reference scripts (driven_reference.py, Pinocchio;
mujoco_driven_reference.py, MuJoCo), from the JSON swing description they read:
    tau = kp (q_des - q) + kd (clamp(qd_des, +-w_max) - qd),
    clamped to braking * tau0 where tau opposes the motion, else to the concentric limit at |qd|
    (Hill's hyperbola tau0 (w_max - |qd|) / (w_max + |qd| / kappa), linear or constant; 0 at or
    beyond w_max).
"""

import numpy as np


def capped_torque(spec):
    """The law of `spec` as a function (q, qd, q_des, qd_des) -> torques (N m), per driven joint."""
    kp, kd = np.array(spec["kp"]), np.array(spec["kd"])
    tau0, w_max = np.array(spec["tau0"]), np.array(spec["w_max"])
    braking = spec["braking_factor"] * tau0
    law = spec["torque_velocity"]

    def concentric(w):
        w = np.abs(w)
        if law["kind"] == "hill":
            limit = tau0 * (w_max - w) / (w_max + w / law["curvature"])
        elif law["kind"] == "linear":
            limit = tau0 * (1.0 - w / w_max)
        else:
            limit = tau0.copy()
        return np.where(w >= w_max, 0.0, limit)

    def torque(q, v, q_des, qd_des):
        tau = kp * (q_des - q) + kd * (np.clip(qd_des, -w_max, w_max) - v)
        cap = np.where(tau * v < 0.0, braking, concentric(v))
        return np.clip(tau, -cap, cap)

    return torque
