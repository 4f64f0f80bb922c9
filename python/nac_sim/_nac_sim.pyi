"""Type stubs of nac-sim's extension module."""

import os
from typing import Any, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

ConfigLike = Union[dict, str, os.PathLike, None]

class InputError(ValueError):
    """Bad input: a malformed file, an unknown configuration key, an out-of-range value."""

class SimulationError(RuntimeError):
    """A failure at run time: a diverged simulation, an output that cannot be written."""

class Swing:
    """A T-ball swing of one arm (default: the shipped 7-DOF arm), built once. θ is the learners'
    θ of ``nac-sim baseball``: the weights (joint-major), then the log-duration (``learn_duration``),
    then a goal offset per joint in rad (``learn_goal``)."""

    def __init__(
        self,
        urdf: Optional[Union[str, os.PathLike]] = None,
        end_link: Optional[str] = None,
        config: ConfigLike = None,
        learn_duration: bool = True,
        learn_goal: bool = False,
        batter: Optional[str] = None,
    ) -> None:
        """``batter``: ``"arm"`` or ``"human"`` (the full-body batter, both hands on the bat), as
        ``--batter``, dressed over ``config``'s scene."""
    @property
    def dim(self) -> int:
        """Entries of θ: joints × basis functions, plus the log-duration and goal offsets learned."""
    @property
    def weight_dim(self) -> int:
        """The weights at θ's start: joints × basis functions."""
    @property
    def parameter_names(self) -> list[str]:
        """One name per entry of θ: ``weight[JOINT][k]``, ``log_duration``, ``goal_offset[JOINT]``."""
    @property
    def duration(self) -> float:
        """The primitive's duration at log-duration 0 (s): the demonstration's."""
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def urdf(self) -> str: ...
    @property
    def ball_position(self) -> tuple[float, float, float]:
        """The ball's centre on the tee, world frame (m)."""
    @property
    def ball_radius(self) -> float:
        """The ball's radius (m)."""
    @property
    def root_position(self) -> tuple[float, float, float]:
        """Where the robot's root link stands, world frame (m)."""
    def imitation_parameters(self) -> npt.NDArray[np.float64]:
        """Where learning starts: the imitation's weights, log-duration 0, goal offsets 0."""
    def evaluate(self, theta: npt.NDArray[np.float64]) -> dict[str, Any]:
        """One swing of ``theta``: the fields of ``nac-sim swing --summary`` and ``return``."""
    def evaluate_batch(self, thetas: npt.NDArray[np.float64], threads: Optional[int] = None) -> list[dict[str, Any]]:
        """One swing per row of ``thetas`` (n × dim), in parallel with the GIL released."""
    def record(self, theta: npt.NDArray[np.float64], path: Union[str, os.PathLike]) -> dict[str, Any]:
        """One swing, its Rerun recording written to ``path``."""

class SwingControl:
    """The swing one control period at a time (for the per-period Gymnasium environment)."""

    def __init__(
        self,
        urdf: Optional[Union[str, os.PathLike]] = None,
        end_link: Optional[str] = None,
        config: ConfigLike = None,
        record: bool = False,
        batter: Optional[str] = None,
    ) -> None: ...
    @property
    def dof(self) -> int: ...
    @property
    def horizon(self) -> int: ...
    @property
    def period(self) -> float: ...
    def imitation_forcing(self) -> npt.NDArray[np.float64]: ...
    def reset(self) -> npt.NDArray[np.float64]: ...
    def step(self, forcing: npt.NDArray[np.float64]) -> tuple[npt.NDArray[np.float64], float, bool, dict[str, Any]]: ...
    def record_last(self, path: Union[str, os.PathLike]) -> None:
        """The last finished swing's Rerun recording (needs ``record=True``)."""

def learn(
    task: str = "baseball",
    algo: Optional[str] = None,
    episodes: Optional[int] = None,
    seed: Optional[int] = None,
    config: ConfigLike = None,
    rollouts: Optional[int] = None,
    step_size: Optional[float] = None,
    threads: Optional[int] = None,
    run_dir: Optional[Union[str, os.PathLike]] = None,
    batter: Optional[str] = None,
) -> dict[str, Any]:
    """The command line's learning loop: {episodes, score, score_label, theta, summary};
    ``batter`` (baseball only) is ``--batter``."""
