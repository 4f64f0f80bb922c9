"""The Gymnasium environments: they pass Gymnasium's checker, act in [-1, 1] around the
imitation, observe the context, vectorise over evaluate_batch, and record."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import nac_sim
from nac_sim.envs import DURATION_SCALE, SwingControlEnv, SwingEpisodeEnv, SwingEpisodeVectorEnv


def test_both_environments_pass_the_checker():
    check_env(SwingEpisodeEnv(), skip_render_check=True)
    check_env(SwingEpisodeEnv(tee_heights=(0.6, 0.8)), skip_render_check=True)
    check_env(SwingControlEnv(), skip_render_check=True)


def test_the_environments_are_registered_with_their_keywords():
    env = gym.make(nac_sim.SWING_EPISODE_ENV, weight_scale=50.0)
    observation, _ = env.reset(seed=5)
    assert observation.shape == (4,)
    assert env.unwrapped.parameters.action_scale[0] == 50.0
    env = gym.make(nac_sim.SWING_CONTROL_ENV, forcing_scale=20.0)
    observation, _ = env.reset(seed=5)
    assert observation.shape == (2 * env.unwrapped.control.dof + 1,)
    assert env.unwrapped.forcing_scale == 20.0
    env = gym.make(nac_sim.SWING_EPISODE_ENV, batter="human")
    assert env.action_space.shape == (18 * 8 + 1,)
    env = gym.make(nac_sim.SWING_CONTROL_ENV, batter="human")
    assert env.unwrapped.control.dof == 18


def test_actions_are_scaled_around_the_imitation():
    env = SwingEpisodeEnv()
    swing = env.swing
    assert env.action_space.low.min() == -1.0 and env.action_space.high.max() == 1.0
    assert env.action_space.shape == (swing.dim,)
    theta0 = swing.imitation_parameters()
    np.testing.assert_array_equal(env.theta(np.zeros(swing.dim)), theta0)
    a = np.zeros(swing.dim)
    a[-1] = 1.0  # the log-duration: twice the demonstration's duration
    assert env.theta(a)[-1] == pytest.approx(DURATION_SCALE)
    a[0] = -0.5
    assert env.theta(a)[0] == pytest.approx(theta0[0] - 50.0)
    np.testing.assert_allclose(env.action(env.theta(a)), a)


def test_one_episode_step_is_one_swing_of_the_scaled_theta():
    env = SwingEpisodeEnv()
    env.reset(seed=1)
    rng = np.random.default_rng(3)
    action = rng.uniform(-0.05, 0.05, size=env.action_space.shape)
    _, reward, terminated, truncated, info = env.step(action)
    assert terminated and not truncated
    assert reward == env.swing.evaluate(env.theta(action))["return"]
    _, reward, _, _, info = env.step(np.zeros(env.action_space.shape))
    assert info["contact"] and reward == env.swing.evaluate(env.swing.imitation_parameters())["return"]


def test_the_observation_is_the_context_and_the_tee_height_is_drawn_from_the_seed():
    fixed = SwingEpisodeEnv()
    obs, _ = fixed.reset(seed=1)
    ball, root = np.array(fixed.swing.ball_position), np.array(fixed.swing.root_position)
    np.testing.assert_allclose(obs[:3], ball - root)
    assert obs[3] == pytest.approx(0.70)  # the default tee (m)
    env = SwingEpisodeEnv(tee_heights=(0.6, 0.8))
    heights = [env.reset(seed=s)[0][3] for s in (1, 2, 3)]
    assert len(set(heights)) == 3 and all(0.6 <= h <= 0.8 for h in heights)
    assert env.reset(seed=2)[0][3] == heights[1]
    # The swing follows the tee: the same action meets another ball.
    env.reset(seed=1)
    low = env.step(np.zeros(env.action_space.shape))[4]
    env.reset(seed=2)
    high = env.step(np.zeros(env.action_space.shape))[4]
    assert low["flight_distance_m"] != high["flight_distance_m"]
    with pytest.raises(ValueError, match="tee_heights"):
        SwingEpisodeEnv(tee_heights=(0.8, 0.6))
    with pytest.raises(ValueError, match="weight_scale"):
        SwingEpisodeEnv(weight_scale=float("nan"))


def test_the_vector_environment_is_the_single_one_in_parallel():
    vec = gym.make_vec(nac_sim.SWING_EPISODE_ENV, num_envs=3, tee_heights=(0.6, 0.8))
    assert isinstance(vec.unwrapped, SwingEpisodeVectorEnv)
    observations, _ = vec.reset(seed=4)
    rng = np.random.default_rng(5)
    actions = rng.uniform(-0.05, 0.05, size=(3,) + vec.single_action_space.shape)
    next_obs, rewards, terminated, truncated, infos = vec.step(actions)
    assert terminated.all() and not truncated.any()
    single = SwingEpisodeEnv()
    for i in range(3):
        swing = single.parameters.swing_for(float(observations[i][3]))
        assert rewards[i] == swing.evaluate(single.theta(actions[i]))["return"]
        assert infos["summaries"][i]["return"] == rewards[i]
    assert next_obs.shape == observations.shape and not np.array_equal(next_obs, observations)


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


def test_the_absolute_forcing_mode_plays_the_same_swing():
    residual, absolute = SwingControlEnv(), SwingControlEnv(residual=False, forcing_scale=1000.0)
    for env in (residual, absolute):
        env.reset(seed=1)
    done = False
    while not done:
        a = residual.step(residual.imitation_action())
        b = absolute.step(absolute.imitation_action())
        done = a[2]
        np.testing.assert_allclose(a[0], b[0], rtol=1e-9, atol=1e-12)


def test_seeding_does_not_change_a_deterministic_swing():
    env = SwingControlEnv()
    a, _ = env.reset(seed=1)
    b, _ = env.reset(seed=2)
    assert np.array_equal(a, b)


def test_the_last_swing_is_recorded_for_the_viewer(tmp_path):
    env = SwingEpisodeEnv()
    env.reset(seed=1)
    with pytest.raises(ValueError, match="before any swing"):
        env.record_last(tmp_path / "none.rrd")
    _, _, _, _, info = env.step(np.zeros(env.action_space.shape))
    summary = env.record_last(tmp_path / "episode.rrd")
    assert (tmp_path / "episode.rrd").stat().st_size > 10_000
    assert summary["flight_distance_m"] == info["flight_distance_m"]

    control = SwingControlEnv(record=True)
    control.reset(seed=1)
    done = False
    while not done:
        done = control.step(control.imitation_action())[2]
    control.record_last(tmp_path / "control.rrd")
    assert (tmp_path / "control.rrd").stat().st_size > 10_000
    with pytest.raises(nac_sim.InputError, match="record=True"):
        SwingControlEnv().record_last(tmp_path / "x.rrd")
