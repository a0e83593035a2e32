"""Type stub of the `wenn` extension module (python/src/module.cpp), for editors."""

import os
from typing import Callable, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

PathLike = Union[str, os.PathLike]

class VerifyError(Exception):
    """A run file differs from its re-simulation; the message names the first difference."""

class State:
    """A field at one cycle K; arrays are read-only views of memory this object owns."""

    @property
    def field(self) -> str: ...
    @property
    def shape(self) -> tuple[int, ...]: ...
    @property
    def cycles(self) -> int:
        """K: the state is that after wavefronts 0..K-1."""
    @property
    def activation(self) -> npt.NDArray[np.int32]: ...
    @property
    def weights(self) -> npt.NDArray[np.uint8]:
        """shape + (neighbourhood slots,)"""
    @property
    def connections(self) -> npt.NDArray[np.uint8 | np.uint16]:
        """The adapted connection per neuron: 0 for none, k for neighbour i_k (slot k - 1);
        the run file's weights (uint16 when the neighbourhood has 255 slots or more)."""
    @property
    def slots(self) -> npt.NDArray[np.int16]:
        """The adapted slot per neuron, -1 for none (connections minus 1)."""
    @property
    def occupancy(self) -> npt.NDArray[np.uint8]: ...
    @property
    def offsets(self) -> npt.NDArray[np.int64]: ...
    @property
    def neurons(self) -> npt.NDArray[np.uint32] | npt.NDArray[np.int64]: ...
    def wavefront(self, k: int) -> npt.NDArray[np.uint32] | npt.NDArray[np.int64]: ...
    @property
    def attributes(self) -> dict[str, object]: ...

class Run(State):
    """A simulated field."""

    @property
    def status(self) -> str:
        """'equilibrium', 'cycle_budget' or 'cancelled'."""
    @property
    def cycles_run(self) -> int: ...
    @property
    def active(self) -> int: ...
    @property
    def neuron_updates(self) -> int: ...
    @property
    def field_seconds(self) -> float: ...

def simulate(
    occupancy: npt.NDArray[Union[np.bool_, np.uint8]],
    goal: Sequence[int],
    *,
    mode: str = "event",
    threads: Optional[int] = None,
    neighbourhood: int = 1,
    periodic: Optional[Sequence[bool]] = None,
    max_cycles: Optional[int] = None,
    out: Optional[PathLike] = None,
    on_cycle: Optional[Callable[[int, int], Optional[bool]]] = None,
    compress: str = "none",
    max_memory: Union[int, str, None] = None,
) -> Run: ...

class RunFile:
    @property
    def path(self) -> str: ...
    @property
    def fields(self) -> list[str]: ...
    @property
    def format_version(self) -> int: ...
    @property
    def wenn_version(self) -> str: ...
    @property
    def command_line(self) -> str: ...
    @property
    def scenario(self) -> Optional[str]: ...
    def attributes(self, field: Optional[str] = None) -> dict[str, object]: ...
    def path_rows(
        self, robot: str = "robot_1", kind: str = "holonomic"
    ) -> Optional[npt.NDArray[np.float64]]: ...
    def replay(self, cycle: Optional[int] = None, *, field: Optional[str] = None) -> State: ...
    def verify(self) -> list[str]: ...

def open(path: PathLike) -> RunFile: ...

class Robot:
    name: str
    field: Run
    path: Optional[npt.NDArray[np.float64]]
    carlike: Optional[npt.NDArray[np.float64]]
    why: Optional[str]
    carlike_why: Optional[str]
    @property
    def start(self) -> tuple[int, ...]: ...
    @property
    def goal(self) -> tuple[int, ...]: ...

class Coordination:
    """Several robots along their paths (section 4.6.3): the schedule, or why none."""

    outcome: str
    """'found', 'start_collides', 'goal_collides', 'blocked' or 'must_back_up'."""
    field: Optional[Run]
    """The coordination field when one group of robots has one, else None."""
    @property
    def fields(self) -> tuple[Run, ...]:
        """One field per group of two or more robots, in the order of groups."""
    @property
    def groups(self) -> tuple[list[str], ...]:
        """The robots that can meet, group by group ('robot_N')."""
    cells: list[Optional[npt.NDArray[np.int64]]]
    """Per robot, c x 2 first and last samples of its axis's cells, or None alone."""
    paths: list[npt.NDArray[np.float64]]
    """Per robot, n_a x 3 samples (x, y, theta): /paths/robot_N/coordination."""
    schedule: Optional[npt.NDArray[np.float64]]
    """T x R x 3 poses: /schedule."""
    samples: Optional[npt.NDArray[np.int64]]
    """T x R sample indices into paths[r]: /schedule_samples."""
    makespan: Optional[int]
    why: Optional[str]
    @property
    def robots(self) -> tuple[str, ...]:
        """The robots a failure names."""
    spacing: float

class Plan:
    scenario: str
    robots: list[Robot]
    coordination: Optional[Coordination]

def plan(
    scenario: PathLike,
    *,
    out: Optional[PathLike] = None,
    mode: str = "event",
    threads: Optional[int] = None,
    compress: str = "none",
    max_memory: Union[int, str, None] = None,
) -> Plan: ...
