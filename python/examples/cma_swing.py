"""Optimises the swing's parameters with pycma (PyPI `cma`) through nac-sim's Python API.

    python python/examples/cma_swing.py [EVALUATIONS] [SEED] [--json PATH]

The same problem as nac-sim's own CMA-ES on the baseball task (`nac-sim baseball --algo cmaes`):
θ is the learners' θ (the primitive's weights and its log-duration), starting from the imitation
with σ₀ = 3 on the weights and 0.1 on the log-duration (pycma's `CMA_stds`), 20 swings per
generation evaluated in parallel with `evaluate_batch`; it minimises the negative return. Prints
the final mean's flight distance and the best mean swing's of any generation; `--json` writes
them.
"""

import json
import sys

import cma
import numpy as np

import nac_sim

#: nac-sim's CMA-ES settings for the swing: σ on the weights, on the log-duration, λ.
SIGMA_WEIGHTS, SIGMA_DURATION, POPULATION = 3.0, 0.1, 20


def main(evaluations: int = 600, seed: int = 1) -> dict:
    swing = nac_sim.Swing()
    x0 = swing.imitation_parameters()
    start = swing.evaluate(x0)["flight_distance_m"]
    stds = np.ones(swing.dim)
    stds[swing.weight_dim :] = SIGMA_DURATION / SIGMA_WEIGHTS
    options = {"popsize": POPULATION, "seed": seed, "maxfevals": evaluations, "verbose": -9, "CMA_stds": stds}
    es = cma.CMAEvolutionStrategy(x0, SIGMA_WEIGHTS, options)
    # The best mean swing over the generations, as nac-sim's CMA-ES reports its best (the mean
    # evaluated once per update, outside the budget of exploring swings).
    best = start
    while not es.stop():
        thetas = np.array(es.ask())
        summaries = swing.evaluate_batch(thetas)
        es.tell(list(thetas), [-s["return"] for s in summaries])
        best = max(best, swing.evaluate(np.asarray(es.mean))["flight_distance_m"])
    mean = swing.evaluate(np.asarray(es.mean))["flight_distance_m"]
    print(f"pycma: imitation {start:.2f} m -> mean {mean:.2f} m, best mean swing {best:.2f} m after {es.countevals} swings")
    return {"seed": seed, "evaluations": es.countevals, "imitation_m": start, "final_mean_m": mean, "best_m": best}


if __name__ == "__main__":
    args = sys.argv[1:]
    out = None
    if "--json" in args:
        i = args.index("--json")
        out = args[i + 1]
        del args[i : i + 2]
    result = main(*(int(a) for a in args[:2]))
    if out:
        with open(out, "w", encoding="utf-8") as f:
            json.dump(result, f, indent=2)
