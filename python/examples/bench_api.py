"""Speed of the Python API against the swing itself (docs/benchmarks.md).

    python python/examples/bench_api.py [SWINGS]

Prints evaluate_batch's rollouts per second at 1 and 2 threads, for the imitation swing repeated
(compare with the rollout time of `nac-sim bench swing`, the same swing) and for swings around
it (weights perturbed by σ = 10), and the per-step overhead of the per-control-period
environment: its wall time per swing, less `Swing.evaluate`'s, divided by the swing's periods.
"""

import sys
import time

import numpy as np

import nac_sim
from nac_sim.envs import SwingControlEnv


def rollouts_per_second(swing, thetas, threads):
    swing.evaluate_batch(thetas[:4], threads=threads)  # warm up
    start = time.perf_counter()
    swing.evaluate_batch(thetas, threads=threads)
    return len(thetas) / (time.perf_counter() - start)


def main(swings: int = 200) -> None:
    swing = nac_sim.Swing()
    rng = np.random.default_rng(1)
    imitation = np.tile(swing.imitation_parameters(), (swings, 1))
    around = imitation.copy()
    around[:, : swing.weight_dim] += rng.normal(0.0, 10.0, size=(swings, swing.weight_dim))
    for name, thetas in (("the imitation", imitation), ("around it", around)):
        for threads in (1, 2):
            best = max(rollouts_per_second(swing, thetas, threads) for _ in range(3))
            print(f"evaluate_batch, {name}, {threads} thread(s): {best:.1f} rollouts/s")
    theta = swing.imitation_parameters()
    env = SwingControlEnv()
    repeats = 20
    evaluate, stepped = [], []
    for _ in range(repeats):
        start = time.perf_counter()
        swing.evaluate(theta)
        evaluate.append(time.perf_counter() - start)
        env.reset()
        terminated = False
        start = time.perf_counter()
        while not terminated:
            _, _, terminated, _, _ = env.step(env.imitation_action())
        stepped.append(time.perf_counter() - start)
    horizon = env.control.horizon
    overhead = (np.median(stepped) - np.median(evaluate)) / horizon
    print(
        f"per-period environment: {np.median(stepped) * 1e3:.2f} ms per swing of {horizon} periods "
        f"against evaluate's {np.median(evaluate) * 1e3:.2f} ms: {overhead * 1e6:.1f} µs per step of overhead"
    )


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:2]))
