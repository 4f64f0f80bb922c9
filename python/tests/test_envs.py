"""The Gymnasium environments: they pass Gymnasium's checker and give the swing's return."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import nac_sim
from nac_sim.envs import SwingControlEnv, SwingEpisodeEnv


def test_both_environments_pass_the_checker():
    check_env(SwingEpisodeEnv(), skip_render_check=True)
    check_env(SwingControlEnv(), skip_render_check=True)


def test_the_environments_are_registered():
    env = gym.make(nac_sim.SWING_EPISODE_ENV)
    observation, _ = env.reset(seed=5)
    assert observation.shape == (1,)
    env = gym.make(nac_sim.SWING_CONTROL_ENV)
    observation, _ = env.reset(seed=5)
    assert observation.shape == (2 * env.unwrapped.control.dof + 1,)


def test_one_episode_step_is_one_swing():
    env = SwingEpisodeEnv()
    env.reset(seed=1)
    theta = env.swing.imitation_parameters()
    _, reward, terminated, truncated, info = env.step(theta)
    assert terminated and not truncated
    assert reward == env.swing.evaluate(theta)["return"]
    assert info["contact"]


def test_playing_the_imitation_per_period_is_the_imitation_swing():
    env = SwingControlEnv()
    observation, _ = env.reset(seed=2)
    assert observation[-1] == pytest.approx(1.0)
    total, steps, terminated = 0.0, 0, False
    while not terminated:
        _, reward, terminated, _, info = env.step(env.imitation_action())
        total += reward
        steps += 1
    assert steps == env.control.horizon
    expected = nac_sim.Swing().evaluate(nac_sim.Swing().imitation_parameters())
    assert info["flight_distance_m"] == pytest.approx(expected["flight_distance_m"], rel=1e-9, abs=1e-12)
    assert total == pytest.approx(expected["return"], rel=1e-9)


def test_seeding_does_not_change_a_deterministic_swing():
    env = SwingControlEnv()
    a, _ = env.reset(seed=1)
    b, _ = env.reset(seed=2)
    assert np.array_equal(a, b)
