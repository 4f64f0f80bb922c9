"""The installed package, run away from the checkout (scripts/check-relocated-wheel.sh).

    python relocated.py SWING_SUMMARY.json

Runs what a new user runs first: ``Swing()`` and ``evaluate`` (the imitation swing must be the
binary's, whose ``swing --summary`` is given), a recording, both Gymnasium environments through
``gymnasium.make`` and the episodic one through ``gymnasium.make_vec``, and ``learn`` on the toy
and on the baseball task. Prints one line per check; exits non-zero on the first failure.
"""

import json
import pathlib
import sys
import tempfile

import gymnasium as gym
import numpy as np

import nac_sim


def main(summary_path: str) -> None:
    here = pathlib.Path(nac_sim.__file__).resolve()
    print(f"nac_sim from {here.parent}")
    expected = json.loads(pathlib.Path(summary_path).read_text())["flight_distance_m"]

    swing = nac_sim.Swing()
    theta = swing.imitation_parameters()
    summary = swing.evaluate(theta)
    assert summary["flight_distance_m"] == expected, (summary["flight_distance_m"], expected)
    print(f"Swing().evaluate: {summary['flight_distance_m']:.4f} m, the binary's to the last digit (dim {swing.dim})")

    out = pathlib.Path(tempfile.mkdtemp())
    swing.record(theta, out / "swing.rrd")
    assert (out / "swing.rrd").stat().st_size > 10_000
    print("Swing().record: swing.rrd written")

    env = gym.make(nac_sim.SWING_EPISODE_ENV)
    env.reset(seed=1)
    _, reward, terminated, _, info = env.step(np.zeros(swing.dim))
    assert terminated and info["flight_distance_m"] == expected
    print(f"{nac_sim.SWING_EPISODE_ENV}: the zero action is the imitation swing (reward {reward:.3f})")

    vec = gym.make_vec(nac_sim.SWING_EPISODE_ENV, num_envs=2)
    vec.reset(seed=1)
    _, rewards, _, _, _ = vec.step(np.zeros((2, swing.dim)))
    assert list(rewards) == [reward, reward]
    print(f"make_vec({nac_sim.SWING_EPISODE_ENV}, 2): both swings the same")

    env = gym.make(nac_sim.SWING_CONTROL_ENV)
    env.reset(seed=1)
    terminated, steps = False, 0
    while not terminated:
        _, _, terminated, _, info = env.step(np.zeros(env.action_space.shape))
        steps += 1
    assert info["flight_distance_m"] == expected
    print(f"{nac_sim.SWING_CONTROL_ENV}: {steps} periods play the imitation swing")

    toy = nac_sim.learn("toy", episodes=60, run_dir=out / "toy_run")
    print(f"learn('toy'): {len(toy['score'])} points, final {toy['score'][-1]:.2f}")
    run = nac_sim.learn("baseball", episodes=8, run_dir=out / "baseball_run")
    learned = swing.evaluate(np.asarray(run["theta"]))["flight_distance_m"]
    print(f"learn('baseball'): {run['score'][0]:.2f} -> {run['score'][-1]:.2f} m; its θ evaluates to {learned:.2f} m")
    assert learned == run["score"][-1], (learned, run["score"][-1])


if __name__ == "__main__":
    main(sys.argv[1])
