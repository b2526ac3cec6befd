"""Type stubs of the native core ``spacearm._spacearm`` (use the package ``spacearm``)."""

from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

__version__: str
#: Metric names, in the order of ``summary.csv``'s columns.
METRICS: List[str]
#: An end-effector task's metric names, in the order of ``summary.csv``'s task columns.
TASK_METRICS: List[str]
#: Column-name prefixes of the recorded signals (``q``, ``qdot``, ``qd``, ``e``, ``tau``, ...).
SIGNALS: List[str]
#: The name of the time column, ``"t"``.
TIME_COLUMN: str

class ScenarioError(ValueError):
    """Bad input: an unreadable or invalid scenario or sweep, or an override that cannot apply."""

class Model:
    """A robot's dynamics ``D(q) qddot + H(q, qdot) qdot = tau`` on numpy arrays."""

    @property
    def n(self) -> int:
        """The number of coordinates (base first)."""
    @property
    def nominal(self) -> bool:
        """True for the controllers' nominal model, False for the plant."""
    @property
    def kappa(self) -> float:
        """The nominal model's scale ``D0 = kappa D`` (1 for the plant)."""
    def mass_matrix(self, q: npt.ArrayLike) -> np.ndarray:
        """The inertia matrix ``D(q)`` (kg·m²), shape (n, n)."""
    def coriolis_matrix(self, q: npt.ArrayLike, qdot: npt.ArrayLike) -> np.ndarray:
        """The Coriolis/centrifugal matrix ``H(q, qdot)`` (kg·m²/s), shape (n, n)."""
    def mass_and_coriolis(
        self, q: npt.ArrayLike, qdot: npt.ArrayLike
    ) -> Tuple[np.ndarray, np.ndarray]:
        """``(D(q), H(q, qdot))`` in one call."""
    def forward_dynamics(
        self, q: npt.ArrayLike, qdot: npt.ArrayLike, tau: npt.ArrayLike
    ) -> np.ndarray:
        """The accelerations ``qddot = D^-1 (tau - H qdot)`` (rad/s²), shape (n,)."""
    def frame_pose(
        self,
        q: npt.ArrayLike,
        link: str,
        base_orientation: Optional[Sequence[float]] = None,
        base_position: Optional[Sequence[float]] = None,
    ) -> Tuple[np.ndarray, np.ndarray]:
        """A link frame's position (3,) and unit quaternion ``w, x, y, z`` (4,), world."""
    def generalized_jacobian(
        self,
        q: npt.ArrayLike,
        link: str,
        base_orientation: Optional[Sequence[float]] = None,
    ) -> np.ndarray:
        """The generalized Jacobian ``J*`` (6, n): linear then angular velocity, world axes."""

def presets() -> List[str]:
    """The names of the built-in scenarios."""

def preset_descriptions() -> List[Tuple[str, str]]:
    """``(name, description)`` of every built-in scenario."""

def scenario(scenario: Any, set: Any = None) -> Dict[str, Any]:
    """The whole scenario as a dict (what ``spacearm show`` prints)."""

def scenario_source(source: Any) -> Dict[str, Any]:
    """The raw TOML tree of a preset or file, before defaults and validation."""

def run(scenario: Any, set: Any = None, jobs: Optional[int] = None, out: Any = None) -> Dict[str, Any]:
    """Runs a scenario's controllers; the outcome as plain data."""

def run_with(
    scenario: Any,
    set: Any,
    jobs: Optional[int],
    out: Any,
    controller: Any,
    label: str,
    builtins: bool,
    raise_errors: bool,
) -> Dict[str, Any]:
    """Runs a scenario's controllers and a Python controller; the outcome as plain data."""

def sweep(
    spec: Any, jobs: Optional[int] = None, out: Any = None, plots: bool = True
) -> Dict[str, Any]:
    """Plans and runs a sweep; its tables as column lists; `out` also writes its folder."""

def sweep_shard(spec: Any, index: int, count: int, jobs: Optional[int] = None) -> str:
    """Runs shard `index` of `count` of a sweep; the shard's rows file as text."""

def sweep_merge(
    spec: Any, shards: List[str], out: Any = None, plots: bool = True
) -> Dict[str, Any]:
    """Merges a sweep's shard texts into its tables; `out` also writes its folder."""

def tune(
    spec: Any,
    jobs: Optional[int] = None,
    out: Any = None,
    resume: bool = False,
    fresh: bool = False,
    plots: bool = True,
    runner: Any = None,
) -> Dict[str, Any]:
    """Runs a tune (file or dict) as ``spacearm tune`` does; `runner` runs its batches."""

def tune_tasks(
    spec: Any, validation: bool, tasks: List[Tuple[int, List[float], int]], jobs: Optional[int] = None
) -> str:
    """Runs tasks ``(run, gains, draw)`` of a tune; their rows file as text."""

def reproduce(
    out: Any,
    duration: Optional[float] = None,
    jobs: Optional[int] = None,
    sensitivity: bool = True,
    quiet: bool = False,
    record_every: Optional[int] = None,
    robustness: bool = True,
    tuning: bool = True,
    tuning_budget: Optional[int] = None,
) -> Tuple[int, str]:
    """Writes the reproduction report; the command's exit status and its log."""

def model(scenario: Any, set: Any = None, nominal: bool = False) -> Model:
    """The scenario's plant or nominal model."""

def replay_html(scenario_toml: str, runs: List[Tuple[str, Dict[str, Any]]]) -> str:
    """The 3D replay page of runs (label, recorded columns) of a scenario."""
