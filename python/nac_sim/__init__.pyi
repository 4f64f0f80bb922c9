from ._nac_sim import InputError as InputError, SimulationError as SimulationError, Swing as Swing, SwingControl as SwingControl, learn as learn

SWING_EPISODE_ENV: str
SWING_CONTROL_ENV: str
