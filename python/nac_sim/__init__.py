"""nac-sim from Python: the T-ball swing of a URDF arm as a NumPy function, the learning loop of
the command line, and Gymnasium environments (registered on import).

    >>> import nac_sim
    >>> swing = nac_sim.Swing()                     # the shipped 7-DOF arm and its demonstration
    >>> theta = swing.imitation_parameters()        # where learning starts
    >>> swing.evaluate(theta)["flight_distance_m"]  # one simulated swing (Rapier) and flight

Errors carry nac-sim's one-line messages: ``InputError`` (a ``ValueError``) for bad input,
``SimulationError`` (a ``RuntimeError``) for failures at run time.
"""

from ._nac_sim import InputError, SimulationError, Swing, SwingControl, learn
from . import envs as _envs

__all__ = ["InputError", "SimulationError", "Swing", "SwingControl", "learn", "SWING_EPISODE_ENV", "SWING_CONTROL_ENV"]

#: Gymnasium id of the episodic environment: one step is one swing.
SWING_EPISODE_ENV = "nac_sim/SwingEpisode-v0"
#: Gymnasium id of the per-control-period environment.
SWING_CONTROL_ENV = "nac_sim/SwingControl-v0"

_envs.register(SWING_EPISODE_ENV, SWING_CONTROL_ENV)
