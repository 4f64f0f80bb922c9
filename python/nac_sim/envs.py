"""Gymnasium environments over nac-sim's swing.

``nac_sim/SwingEpisode-v0`` (:class:`SwingEpisodeEnv`): one step is one swing, a contextual
bandit. The action ``a ∈ [−1, 1]^dim`` sets the learners' parameters
``θ = θ_imitation + action_scale ⊙ a`` (``Swing.parameter_names`` names each entry): the
primitive's weights move by up to ``weight_scale`` (default 100, in the forcing term's units,
rad/s² scaled by τ²; the imitation's weights lie within ±500 and eNAC explores with σ = 20), the
log-duration by up to ``duration_scale`` (default ln 2: half to twice the demonstration's
duration), goal offsets (with ``learn_goal``) by up to ``goal_scale`` (default 0.5 rad). ``a = 0``
is the imitation swing. The observation is the context: the ball's centre relative to the
robot's root (m, 3 values) and the tee's height (m); with ``tee_heights=(low, high)`` each reset
draws the tee's height uniformly from ``np_random``, otherwise it is the configuration's. The
reward is the swing's return (the flight distance in m, or the strike or miss cost, less the
effort cost); the episode terminates after that step; ``info`` is the swing's summary.
``gymnasium.make_vec`` gives :class:`SwingEpisodeVectorEnv`, whose swings run in parallel on
nac-sim's threads (``Swing.evaluate_batch``).

``nac_sim/SwingControl-v0`` (:class:`SwingControlEnv`): one step is one control period
(``SwingControl.period`` s, 1 ms for the shipped arm). The observation is the measured joint
angles (rad) and velocities (rad/s) and the primitive's phase (1 → 0); the action
``a ∈ [−1, 1]^dof`` is a residual on the imitation's forcing term, ``f = f_imitation(phase) +
forcing_scale · a`` (default 100, the forcing term's units; ``residual=False`` plays
``forcing_scale · a`` alone). The rewards are the baseball task's per period, so that their sum
over a swing is the swing's return. The swing terminates at its horizon
(``SwingControl.horizon`` periods).

Both take the keyword arguments of :class:`nac_sim.Swing` (``urdf``, ``end_link``, ``config``)
through ``gymnasium.make``. There is no image rendering (``render_modes`` is empty): instead
``env.unwrapped.record_last(path)`` writes the last swing's Rerun recording, the ``.rrd`` of
``nac-sim swing`` (open it with ``rerun path``); the per-period environment needs
``record=True`` for it, so that its swings keep their trace.

The swing is deterministic: ``reset(seed=...)`` seeds ``self.np_random`` as Gymnasium asks (it
draws only the tee's height, when ``tee_heights`` is given), and the same actions give
bit-identical results.
"""

from __future__ import annotations

import math
from typing import Any, Optional, Sequence

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from ._nac_sim import Swing, SwingControl

#: Default largest move of a primitive weight for |a| = 1 (forcing-term units).
WEIGHT_SCALE = 100.0
#: Default largest move of the log-duration for |a| = 1: half to twice the demonstration's.
DURATION_SCALE = math.log(2.0)
#: Default largest goal offset for |a| = 1 (rad).
GOAL_SCALE = 0.5
#: Default forcing term for |a| = 1 in the per-period environment (forcing-term units).
FORCING_SCALE = 100.0
#: Bound of a joint velocity (rad/s) in the per-period observation space.
SPEED_BOUND = 1e3
#: Bound of the context's coordinates (m) in the episodic observation space.
CONTEXT_BOUND = 100.0


def _merged(config: Any, tee_height: float) -> dict:
    """``config`` (a dict, a JSON file's path or None) with ``scene.tee_height`` set."""
    if config is None:
        base: dict = {}
    elif isinstance(config, dict):
        base = {key: value for key, value in config.items()}
    else:
        import json

        with open(config, encoding="utf-8") as f:
            base = json.load(f)
    scene = dict(base.get("scene", {}))
    scene["tee_height"] = float(tee_height)
    base["scene"] = scene
    return base


class _SwingParameters:
    """The episodic action's map to θ, and the context, shared by the single and vector env."""

    def __init__(
        self,
        urdf=None,
        end_link=None,
        config=None,
        learn_duration: bool = True,
        learn_goal: bool = False,
        weight_scale: float = WEIGHT_SCALE,
        duration_scale: float = DURATION_SCALE,
        goal_scale: float = GOAL_SCALE,
        tee_heights: Optional[Sequence[float]] = None,
        batter: Optional[str] = None,
    ):
        for name, value in [("weight_scale", weight_scale), ("duration_scale", duration_scale), ("goal_scale", goal_scale)]:
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be positive and finite, got {value}")
        if tee_heights is not None:
            low, high = (float(v) for v in tee_heights)
            if not (math.isfinite(low) and math.isfinite(high) and 0 < low <= high):
                raise ValueError(f"tee_heights must be (low, high) with 0 < low <= high (m), got {tee_heights}")
            tee_heights = (low, high)
        self._kwargs = dict(urdf=urdf, end_link=end_link, learn_duration=learn_duration, learn_goal=learn_goal,
                            batter=batter)
        self._config = config
        self.tee_heights = tee_heights
        self.swing = Swing(config=config, **self._kwargs)
        self._swings = {}
        self.theta0 = self.swing.imitation_parameters()
        scale = np.full(self.swing.dim, float(weight_scale))
        names = self.swing.parameter_names
        for i, name in enumerate(names):
            if name == "log_duration":
                scale[i] = duration_scale
            elif name.startswith("goal_offset["):
                scale[i] = goal_scale
        self.action_scale = scale
        self.action_space = spaces.Box(-1.0, 1.0, shape=(self.swing.dim,), dtype=np.float64)
        self.observation_space = spaces.Box(-CONTEXT_BOUND, CONTEXT_BOUND, shape=(4,), dtype=np.float64)
        self.last_theta: Optional[np.ndarray] = None

    def theta(self, action) -> np.ndarray:
        """The learners' θ of ``action`` (clipped to [−1, 1])."""
        a = np.clip(np.asarray(action, dtype=np.float64).reshape(self.swing.dim), -1.0, 1.0)
        return self.theta0 + self.action_scale * a

    def action(self, theta) -> np.ndarray:
        """The action of θ (unclipped: outside [−1, 1] when θ lies beyond the scales)."""
        return (np.asarray(theta, dtype=np.float64) - self.theta0) / self.action_scale

    def swing_for(self, tee_height: Optional[float]) -> Swing:
        """The swing with the tee at ``tee_height`` (m), built once per height."""
        if tee_height is None:
            return self.swing
        if tee_height not in self._swings:
            self._swings[tee_height] = Swing(config=_merged(self._config, tee_height), **self._kwargs)
        return self._swings[tee_height]

    def draw_tee_height(self, rng: np.random.Generator) -> Optional[float]:
        if self.tee_heights is None:
            return None
        low, high = self.tee_heights
        return float(rng.uniform(low, high))

    @staticmethod
    def context(swing: Swing) -> np.ndarray:
        ball = np.asarray(swing.ball_position) - np.asarray(swing.root_position)
        tee = swing.ball_position[2] - swing.ball_radius
        return np.clip(np.r_[ball, tee], -CONTEXT_BOUND, CONTEXT_BOUND)

    def record_last(self, swing: Swing, path) -> dict:
        if self.last_theta is None:
            raise ValueError("record_last before any swing")
        return swing.record(self.last_theta, path)


class SwingEpisodeEnv(gym.Env):
    """One swing per episode: ``step(a)`` runs the swing of θ(a) and returns its return."""

    metadata = {"render_modes": []}

    def __init__(self, urdf=None, end_link=None, config=None, learn_duration=True, learn_goal=False,
                 weight_scale=WEIGHT_SCALE, duration_scale=DURATION_SCALE, goal_scale=GOAL_SCALE,
                 tee_heights=None, batter=None):
        self.parameters = _SwingParameters(urdf, end_link, config, learn_duration, learn_goal,
                                           weight_scale, duration_scale, goal_scale, tee_heights, batter)
        self.action_space = self.parameters.action_space
        self.observation_space = self.parameters.observation_space
        self._swing = self.parameters.swing

    @property
    def swing(self) -> Swing:
        """The swing the next step runs (its tee at this episode's height)."""
        return self._swing

    def theta(self, action) -> np.ndarray:
        """The learners' θ an action plays."""
        return self.parameters.theta(action)

    def action(self, theta) -> np.ndarray:
        """The action that plays θ."""
        return self.parameters.action(theta)

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        super().reset(seed=seed)
        self._swing = self.parameters.swing_for(self.parameters.draw_tee_height(self.np_random))
        return self.parameters.context(self._swing), {}

    def step(self, action):
        theta = self.parameters.theta(action)
        summary = self._swing.evaluate(theta)
        self.parameters.last_theta = theta
        return self.parameters.context(self._swing), float(summary["return"]), True, False, summary

    def record_last(self, path) -> dict:
        """Writes the last swing's Rerun recording to ``path`` (the swing is deterministic: it is
        run again with its trace kept); returns its summary."""
        return self.parameters.record_last(self._swing, path)


class SwingEpisodeVectorEnv(VectorEnv):
    """``num_envs`` swings per step, run in parallel by ``Swing.evaluate_batch`` (the GIL
    released); each sub-environment's results are exactly :class:`SwingEpisodeEnv`'s. Every
    episode is one step, so every step terminates and resets in the same step
    (``AutoresetMode.SAME_STEP``): the observation returned is the next context."""

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.SAME_STEP}

    def __init__(self, num_envs: int = 1, threads: Optional[int] = None, max_episode_steps: Optional[int] = None, **kwargs):
        if num_envs < 1:
            raise ValueError(f"num_envs must be at least 1, got {num_envs}")
        self.parameters = _SwingParameters(**kwargs)
        self.num_envs = num_envs
        self.threads = threads
        self.single_action_space = self.parameters.action_space
        self.single_observation_space = self.parameters.observation_space
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self._heights: list[Optional[float]] = [None] * num_envs

    def _draw(self) -> np.ndarray:
        self._heights = [self.parameters.draw_tee_height(self.np_random) for _ in range(self.num_envs)]
        return np.stack([self.parameters.context(self.parameters.swing_for(h)) for h in self._heights])

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        super().reset(seed=seed, options=options)
        if self._np_random is None:
            self._np_random, self._np_random_seed = gym.utils.seeding.np_random()
        return self._draw(), {}

    def step(self, actions):
        actions = np.asarray(actions, dtype=np.float64).reshape(self.num_envs, -1)
        thetas = np.stack([self.parameters.theta(a) for a in actions])
        summaries: list[dict] = [None] * self.num_envs  # type: ignore[list-item]
        for height in dict.fromkeys(self._heights):
            rows = [i for i, h in enumerate(self._heights) if h == height]
            batch = self.parameters.swing_for(height).evaluate_batch(thetas[rows], threads=self.threads)
            for i, summary in zip(rows, batch):
                summaries[i] = summary
        rewards = np.array([s["return"] for s in summaries], dtype=np.float64)
        done = np.ones(self.num_envs, dtype=bool)
        infos = {"summaries": summaries}
        return self._draw(), rewards, done, np.zeros(self.num_envs, dtype=bool), infos


class SwingControlEnv(gym.Env):
    """One control period per step: a forcing-term residual in, joint state and phase out."""

    metadata = {"render_modes": []}

    def __init__(self, urdf=None, end_link=None, config=None, forcing_scale=FORCING_SCALE, residual=True, record=False,
                 batter=None):
        if not (math.isfinite(forcing_scale) and forcing_scale > 0):
            raise ValueError(f"forcing_scale must be positive and finite, got {forcing_scale}")
        self.control = SwingControl(urdf=urdf, end_link=end_link, config=config, record=record, batter=batter)
        self.forcing_scale = float(forcing_scale)
        self.residual = bool(residual)
        dof = self.control.dof
        self.action_space = spaces.Box(-1.0, 1.0, shape=(dof,), dtype=np.float64)
        low = np.concatenate([np.full(dof, -4 * np.pi), np.full(dof, -SPEED_BOUND), [0.0]])
        self.observation_space = spaces.Box(low, -low + np.r_[np.zeros(2 * dof), 1.0], dtype=np.float64)

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        super().reset(seed=seed)
        return self._clip(self.control.reset()), {}

    def imitation_action(self) -> np.ndarray:
        """The action that plays the imitation's forcing terms in this period (zeros when
        ``residual``)."""
        if self.residual:
            return np.zeros(self.control.dof)
        return self.control.imitation_forcing() / self.forcing_scale

    def forcing(self, action) -> np.ndarray:
        """The forcing terms an action plays in this period (forcing-term units)."""
        a = np.clip(np.asarray(action, dtype=np.float64).reshape(self.control.dof), -1.0, 1.0)
        forcing = self.forcing_scale * a
        if self.residual:
            forcing = forcing + self.control.imitation_forcing()
        return forcing

    def step(self, action):
        observation, reward, terminated, info = self.control.step(self.forcing(action))
        return self._clip(observation), float(reward), bool(terminated), False, info

    def record_last(self, path) -> None:
        """Writes the last finished swing's Rerun recording to ``path`` (needs ``record=True``)."""
        self.control.record_last(path)

    def _clip(self, observation: np.ndarray) -> np.ndarray:
        return np.clip(observation, self.observation_space.low, self.observation_space.high)


def register(episode_id: str, control_id: str) -> None:
    """Registers both environments with Gymnasium (once); the episodic one with its vector
    entry point."""
    if episode_id not in gym.registry:
        gym.register(
            id=episode_id,
            entry_point="nac_sim.envs:SwingEpisodeEnv",
            vector_entry_point="nac_sim.envs:SwingEpisodeVectorEnv",
            max_episode_steps=1,
        )
    if control_id not in gym.registry:
        gym.register(id=control_id, entry_point="nac_sim.envs:SwingControlEnv")
