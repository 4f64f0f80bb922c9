"""Gymnasium environments over nac-sim's swing.

``nac_sim/SwingEpisode-v0`` (:class:`SwingEpisodeEnv`): one step is one swing. The action is the
primitive's parameter vector (``Swing.dim`` weights, joint-major); the reward is the swing's
return (the flight distance in m, or the strike or miss cost, less the effort cost); the episode
terminates after that step. The observation is a constant ``[1.0]`` (the task has no state before
the swing: it is a black-box optimisation, as the paper's episodic setting).

``nac_sim/SwingControl-v0`` (:class:`SwingControlEnv`): one step is one control period
(``SwingControl.period`` s). The observation is the measured joint angles (rad) and velocities
(rad/s) and the primitive's phase (1 → 0); the action is the primitive's forcing term per joint
(rad); the rewards are the baseball task's per period, so that their sum over a swing is the
swing's return. The swing terminates at its horizon (``SwingControl.horizon`` periods).

The swing is deterministic: ``reset(seed=...)`` seeds ``self.np_random`` as Gymnasium asks, and
the same actions give bit-identical results whatever the seed.
"""

from __future__ import annotations

from typing import Any, Optional

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from ._nac_sim import Swing, SwingControl

#: Bound of a parameter (weight) of the episodic action space; the imitation's are within ±500.
PARAMETER_BOUND = 1e4
#: Bound of a forcing term (rad) of the per-period action space.
FORCING_BOUND = 1e4
#: Bound of a joint velocity (rad/s) in the per-period observation space.
SPEED_BOUND = 1e3


class SwingEpisodeEnv(gym.Env):
    """One swing per episode: ``step(theta)`` runs it and returns its return as the reward."""

    metadata = {"render_modes": []}

    def __init__(self, urdf=None, end_link=None, config=None):
        self.swing = Swing(urdf=urdf, end_link=end_link, config=config)
        self.action_space = spaces.Box(-PARAMETER_BOUND, PARAMETER_BOUND, shape=(self.swing.dim,), dtype=np.float64)
        self.observation_space = spaces.Box(0.0, 1.0, shape=(1,), dtype=np.float64)
        self._observation = np.ones(1, dtype=np.float64)

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        super().reset(seed=seed)
        return self._observation.copy(), {}

    def step(self, action):
        theta = np.asarray(action, dtype=np.float64).reshape(self.swing.dim)
        summary = self.swing.evaluate(theta)
        return self._observation.copy(), float(summary["return"]), True, False, summary


class SwingControlEnv(gym.Env):
    """One control period per step: forcing terms in, joint state and phase out."""

    metadata = {"render_modes": []}

    def __init__(self, urdf=None, end_link=None, config=None):
        self.control = SwingControl(urdf=urdf, end_link=end_link, config=config)
        dof = self.control.dof
        self.action_space = spaces.Box(-FORCING_BOUND, FORCING_BOUND, shape=(dof,), dtype=np.float64)
        low = np.concatenate([np.full(dof, -4 * np.pi), np.full(dof, -SPEED_BOUND), [0.0]])
        self.observation_space = spaces.Box(low, -low + np.r_[np.zeros(2 * dof), 1.0], dtype=np.float64)
        self._running = False

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        super().reset(seed=seed)
        self._running = True
        return self._clip(self.control.reset()), {}

    def imitation_action(self) -> np.ndarray:
        """The imitation's forcing terms for the current phase (what the demonstration plays)."""
        return self.control.imitation_forcing()

    def step(self, action):
        forcing = np.asarray(action, dtype=np.float64).reshape(self.control.dof)
        observation, reward, terminated, info = self.control.step(forcing)
        self._running = not terminated
        return self._clip(observation), float(reward), bool(terminated), False, info

    def _clip(self, observation: np.ndarray) -> np.ndarray:
        return np.clip(observation, self.observation_space.low, self.observation_space.high)


def register(episode_id: str, control_id: str) -> None:
    """Registers both environments with Gymnasium (once)."""
    for env_id, entry, steps in [
        (episode_id, "nac_sim.envs:SwingEpisodeEnv", 1),
        (control_id, "nac_sim.envs:SwingControlEnv", None),
    ]:
        if env_id not in gym.registry:
            gym.register(id=env_id, entry_point=entry, max_episode_steps=steps)
