"""Optimises the swing's parameters with pycma (PyPI `cma`) through nac-sim's Python API.

    python python/examples/cma_swing.py [EVALUATIONS] [SEED]

Starts from the imitation with nac-sim's own CMA-ES settings for the swing (σ₀ = 3 in weight
units, 20 swings per generation), each generation evaluated in parallel with `evaluate_batch`;
minimises the negative return; prints the final mean's flight distance and the best swing's.
"""

import sys

import cma
import numpy as np

import nac_sim


def main(evaluations: int = 600, seed: int = 1) -> float:
    swing = nac_sim.Swing()
    x0 = swing.imitation_parameters()
    start = swing.evaluate(x0)["flight_distance_m"]
    es = cma.CMAEvolutionStrategy(x0, 3.0, {"popsize": 20, "seed": seed, "maxfevals": evaluations, "verbose": -9})
    best = start
    while not es.stop():
        thetas = np.array(es.ask())
        summaries = swing.evaluate_batch(thetas)
        es.tell(list(thetas), [-s["return"] for s in summaries])
        best = max([best] + [s["flight_distance_m"] for s in summaries if s["contact"]])
    mean = swing.evaluate(np.asarray(es.mean))["flight_distance_m"]
    print(f"pycma: imitation {start:.2f} m -> mean {mean:.2f} m, best swing {best:.2f} m after {es.countevals} swings")
    return mean


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:3]))
