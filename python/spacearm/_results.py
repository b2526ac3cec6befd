"""Result objects: :class:`Results`, :class:`Run`, :class:`Stop`, :class:`SweepResult`,
:class:`TuneResult` (with :class:`TuneValidation`) and :class:`Replay`.

They wrap the plain data the native core returns (dicts, lists and numpy arrays); nothing here
computes physics.
"""

from __future__ import annotations

import html
import importlib
import os
import pathlib
from dataclasses import dataclass
from typing import Any, Dict, Iterator, List, Mapping, Optional, Tuple, Union

import numpy as np

from ._spacearm import METRICS, TASK_METRICS, TIME_COLUMN, replay_html

__all__ = ["Replay", "Results", "Run", "Stop", "SweepResult", "TuneResult", "TuneValidation"]


class Replay:
    """A 3D replay page (the ``plots/replay.html`` of ``spacearm run``): every given run in one
    three.js scene, a self-contained HTML file that opens from disk with no network.

    In Jupyter the object shows the page inline (an ``iframe`` whose ``srcdoc`` is the page).

    Attributes:
        html: the page's text.
        path: where it was written, or None.
    """

    def __init__(self, html_text: str, path: Optional[pathlib.Path]) -> None:
        self.html: str = html_text
        self.path: Optional[pathlib.Path] = path

    def _repr_html_(self) -> str:
        return (
            '<iframe style="width: 100%; height: 620px; border: 0" '
            f'srcdoc="{html.escape(self.html, quote=True)}"></iframe>'
        )

    def __repr__(self) -> str:
        where = "" if self.path is None else f", path={str(self.path)!r}"
        return f"Replay({len(self.html)} characters{where})"


def _replay(
    scenario_toml: str, runs: List["Run"], path: Union[str, "os.PathLike[str]", None]
) -> Replay:
    page = replay_html(scenario_toml, [(r.label, dict(r.columns)) for r in runs])
    out = None
    if path is not None:
        out = pathlib.Path(path)
        out.write_text(page, encoding="utf-8")
    return Replay(page, out)


def _optional(module: str, what: str) -> Any:
    """Imports an optional dependency, or raises ImportError saying how to get it."""
    try:
        return importlib.import_module(module)
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(
            f"{what} needs the optional package `{module}`: pip install {module}"
        ) from e


@dataclass(frozen=True)
class Stop:
    """Why a run stopped before its end time.

    Attributes:
        kind: ``"non_finite"``, ``"out_of_bounds"``, ``"controller"``, ``"integrator"``,
            ``"monitor"`` or ``"python"`` (an exception in a Python controller run
            with ``on_error="stop"``).
        time: simulated time of the stop (s).
        quantity: ``"q"``, ``"qdot"`` or ``"tau"`` for state and torque stops, else None.
        coordinate: the coordinate index (0 is the base) for state and torque stops, else None.
        value: the offending value for state and torque stops, else None.
        bound: the bound that was exceeded (``out_of_bounds``), else None.
        message: the message the ``spacearm`` command prints for this stop.
        traceback: the Python traceback text (``kind == "python"``), else None.
    """

    kind: str
    time: float
    quantity: Optional[str]
    coordinate: Optional[int]
    value: Optional[float]
    bound: Optional[float]
    message: str
    traceback: Optional[str] = None

    def __str__(self) -> str:
        return self.message


class Run:
    """One controller's run: its time series, metrics and status.

    Attributes:
        label: the controller's label in the scenario (its result folder is ``folder``).
        kind: the controller's kind (``nftsmc_wnn``, ``computed_torque_pd``, ``python``, ...).
        status: ``"ok"`` if the run reached its end time, else ``"stopped"``.
        stop: None, or a :class:`Stop` saying when and why it stopped.
        metrics: docs/SPEC.md §5 metrics: each metric's name (the columns of ``summary.csv``, in
            :data:`spacearm.METRICS` order) to a list with one value per coordinate, None where
            missing (e.g. ``rmse`` of a run that stopped before the window).
        task_metrics: for a scenario with an end-effector task (docs/SPEC.md §7.9), its metrics
            by the names of ``summary.csv``'s task columns (``task_position_error`` (m),
            ``task_orientation_error`` (rad), ... ``task_sigma_min``, ``task_path_delay`` (s),
            in :data:`spacearm.TASK_METRICS` order), one value per run, None where missing
            (e.g. the orientation of a position-only task); None without a task.
        metric_settings: ``{"delta": rad, "window": (t_a, t_b)}``.
        end_time: the last simulated time (s).
        counters: work counters (samples, plant steps, clips, ...).
        wall_time: wall-clock time of the run (s).
        columns: every recorded column, name to 1-D array, in file order (``t``, ``q0``, ...).
        n: the number of coordinates.
    """

    def __init__(self, data: Dict[str, Any], n: int, scenario_toml: Optional[str] = None) -> None:
        self._scenario_toml = scenario_toml
        self.label: str = data["label"]
        self.folder: str = data["folder"]
        self.kind: str = data["kind"]
        self.status: str = data["status"]
        stop = data["stop"]
        self.stop: Optional[Stop] = None if stop is None else Stop(**stop)
        self.metrics: Dict[str, List[Optional[float]]] = data["metrics"]
        self.task_metrics: Optional[Dict[str, Optional[float]]] = data["task_metrics"]
        self.metric_settings: Dict[str, Any] = data["metric_settings"]
        self.end_time: float = data["end_time"]
        self.counters: Dict[str, int] = data["counters"]
        self.wall_time: float = data["wall_time"]
        self.columns: Dict[str, np.ndarray] = data["columns"]
        self.n: int = n

    def __repr__(self) -> str:
        stop = "" if self.stop is None else f", stop={self.stop.message!r}"
        return (
            f"Run(label={self.label!r}, kind={self.kind!r}, status={self.status!r}, "
            f"samples={len(self.t)}{stop})"
        )

    def signal(self, prefix: str) -> np.ndarray:
        """The columns ``{prefix}0 .. {prefix}{n-1}`` as a 2-D array of shape (samples, n).

        ``prefix`` is one of :data:`spacearm.SIGNALS` (``q``, ``qdot``, ``qd``, ``e``, ``tau``,
        ``rho_hat``, ...). Raises KeyError if the run did not record that signal.
        """
        names = [f"{prefix}{i}" for i in range(self.n)]
        missing = [c for c in names if c not in self.columns]
        if missing:
            raise KeyError(
                f"run {self.label!r} has no column {missing[0]!r} "
                f"(recorded: {', '.join(self.columns) or 'nothing'})"
            )
        if not names:
            return np.empty((len(self.t), 0))
        return np.column_stack([self.columns[c] for c in names])

    @property
    def t(self) -> np.ndarray:
        """Sample times (s), 1-D."""
        return self.columns.get(TIME_COLUMN, np.empty(0))

    @property
    def q(self) -> np.ndarray:
        """Measured coordinates ``q`` (rad), shape (samples, n)."""
        return self._signal_or_empty("q")

    @property
    def qdot(self) -> np.ndarray:
        """Measured rates ``qdot`` (rad/s), shape (samples, n)."""
        return self._signal_or_empty("qdot")

    @property
    def q_d(self) -> np.ndarray:
        """Reference ``q_d`` (rad), shape (samples, n)."""
        return self._signal_or_empty("qd")

    @property
    def e(self) -> np.ndarray:
        """Tracking error ``e = q - q_d`` (rad), shape (samples, n)."""
        return self._signal_or_empty("e")

    @property
    def tau(self) -> np.ndarray:
        """Applied torque ``tau`` (N·m), shape (samples, n)."""
        return self._signal_or_empty("tau")

    def _signal_or_empty(self, prefix: str) -> np.ndarray:
        if not self.columns:
            return np.empty((0, self.n))
        return self.signal(prefix)

    def to_pandas(self) -> Any:
        """The recorded columns as a ``pandas.DataFrame`` (needs pandas)."""
        pd = _optional("pandas", "Run.to_pandas()")
        return pd.DataFrame(dict(self.columns))

    def to_polars(self) -> Any:
        """The recorded columns as a ``polars.DataFrame`` (needs polars)."""
        pl = _optional("polars", "Run.to_polars()")
        return pl.DataFrame(dict(self.columns))

    def replay(self, path: Union[str, "os.PathLike[str]", None] = None) -> Replay:
        """This run's 3D replay page (as ``plots/replay.html``, for this run alone); written to
        ``path`` if given. In Jupyter the returned :class:`Replay` shows inline."""
        if self._scenario_toml is None:
            raise ValueError(f"run {self.label!r} has no scenario to replay it with")
        return _replay(self._scenario_toml, [self], path)


class Results(Mapping[str, Run]):
    """The runs of one scenario, label to :class:`Run`, in scenario order.

    ``results["NFTSMC-WNN"]``, ``len(results)``, ``list(results)`` (labels),
    ``results.keys()``, ``results.values()`` and ``results.items()`` behave as for a dict. A
    Python controller's run comes after the scenario's own controllers.

    Attributes:
        name: the scenario's name.
        description: the scenario's description.
        n: the number of coordinates.
        scenario_toml: the scenario as TOML, as written to ``scenario.toml``.
    """

    def __init__(self, data: Dict[str, Any]) -> None:
        self.name: str = data["name"]
        self.description: str = data["description"]
        self.n: int = data["n"]
        self.scenario_toml: str = data["scenario_toml"]
        self._runs: Dict[str, Run] = {}
        for r in data["runs"]:
            run = Run(r, self.n, self.scenario_toml)
            self._runs[run.label] = run

    def __getitem__(self, label: str) -> Run:
        try:
            return self._runs[label]
        except KeyError:
            raise KeyError(
                f"no run labelled {label!r} (labels: {', '.join(self._runs)})"
            ) from None

    def __iter__(self) -> Iterator[str]:
        return iter(self._runs)

    def __len__(self) -> int:
        return len(self._runs)

    def __repr__(self) -> str:
        runs = ", ".join(f"{k!r}: {v.status}" for k, v in self._runs.items())
        return f"Results({self.name!r}, {{{runs}}})"

    @property
    def stopped(self) -> List[Run]:
        """The runs that stopped before their end time."""
        return [r for r in self._runs.values() if r.stop is not None]

    def summary(self) -> List[Dict[str, Any]]:
        """One row per run and coordinate, the columns of ``summary.csv``: label, controller,
        status (``completed``/``stopped``, as the file says), coordinate, every metric,
        end_time, and in a task scenario the run's task metrics on each of its rows
        (:data:`spacearm.TASK_METRICS`)."""
        rows = []
        task = any(r.task_metrics is not None for r in self._runs.values())
        for run in self._runs.values():
            for i in range(self.n):
                row: Dict[str, Any] = {
                    "label": run.label,
                    "controller": run.kind,
                    "status": "completed" if run.stop is None else "stopped",
                    "coordinate": i,
                }
                for m in METRICS:
                    row[m] = run.metrics[m][i]
                row["end_time"] = run.end_time
                if task:
                    for m in TASK_METRICS:
                        row[m] = None if run.task_metrics is None else run.task_metrics[m]
                rows.append(row)
        return rows

    def to_pandas(self) -> Any:
        """:meth:`summary` as a ``pandas.DataFrame`` (needs pandas)."""
        pd = _optional("pandas", "Results.to_pandas()")
        return pd.DataFrame(self.summary())

    def replay(self, path: Union[str, "os.PathLike[str]", None] = None) -> Replay:
        """The 3D replay page of every run (the bytes ``spacearm run`` writes as
        ``plots/replay.html``); written to ``path`` if given. In Jupyter the returned
        :class:`Replay` shows inline."""
        return _replay(self.scenario_toml, list(self._runs.values()), path)


def _table(columns: List[Tuple[str, Any, Any]], arrow: bool) -> Any:
    """Builds a pyarrow table (missing values as nulls) or a dict of numpy arrays (missing
    values as NaN)."""
    if arrow:
        pa = _optional("pyarrow", "arrow tables")
        arrays = {}
        for name, values, valid in columns:
            if valid is not None:
                arrays[name] = pa.array(values, mask=~valid)
            else:
                arrays[name] = pa.array(values)
        return pa.table(arrays)
    out = {}
    for name, values, _valid in columns:
        if isinstance(values, np.ndarray):
            out[name] = values
        else:
            out[name] = np.array(values, dtype=object)
    return out


def _have_pyarrow() -> bool:
    try:
        importlib.import_module("pyarrow")
    except ImportError:
        return False
    return True


class SweepResult:
    """A finished sweep: one row per run, and statistics per metric column.

    Attributes:
        runs: ``run``, ``status`` (``ok``/``stopped``/``invalid``), ``error``, one column per
            swept key, then ``<label>.<metric><i>`` for every controller and coordinate — the
            columns of ``runs.csv``.
        summary: per metric column: ``column``, ``count``, ``mean``, ``std``, ``min``, ``p5``,
            ``p50``, ``p95``, ``max`` — the columns of ``summary.csv``.
        keys: the swept key paths.
        metric_columns: the metric column names.

    Both tables are ``pyarrow.Table`` objects when pyarrow is installed (missing values as
    nulls), else dicts of column name to numpy array (missing values as NaN, text as object
    arrays).
    """

    def __init__(self, data: Dict[str, Any], arrow: Optional[bool] = None) -> None:
        if arrow is None:
            arrow = _have_pyarrow()
        self.keys: List[str] = data["keys"]
        self.metric_columns: List[str] = data["metric_columns"]
        self.runs: Any = _table(data["runs"], arrow)
        self.summary: Any = _table(data["summary"], arrow)

    def __len__(self) -> int:
        """The number of runs."""
        first = self.runs["run"]
        return len(first)

    def __repr__(self) -> str:
        return f"SweepResult(runs={len(self)}, keys={self.keys!r})"



@dataclass(frozen=True)
class TuneValidation:
    """The tuned gains against the starting ones on the tune's fresh validation draws (the
    rows of ``validation.csv``).

    Attributes:
        note: what the draws are (``"32 fresh draws"``).
        start: the starting gains' statistic of the objective, None if they failed.
        tuned: the tuned gains', None if they failed.
        improvement: ``100 (start - tuned) / start`` (%), None if either failed.
        start_error: why the starting gains failed, else None.
        tuned_error: why the tuned gains failed, else None.
        start_draws: the starting gains' objective per draw (None: that draw failed).
        tuned_draws: the tuned gains' objective per draw.
    """

    note: str
    start: Optional[float]
    tuned: Optional[float]
    improvement: Optional[float]
    start_error: Optional[str]
    tuned_error: Optional[str]
    start_draws: List[Optional[float]]
    tuned_draws: List[Optional[float]]


#: The files of a tune's folder, as :attr:`TuneResult.paths` names them.
_TUNE_FILES = (
    "evaluations.csv",
    "evaluations.parquet",
    "best.toml",
    "validation.csv",
    "summary.md",
    "figures",
)


class TuneResult:
    """A finished tune: every evaluation, the best gains and the validation.

    Attributes:
        evaluations: one row per evaluation, the columns of ``evaluations.csv``:
            ``evaluation``, ``generation``, ``status`` (``ok``/``failed``), ``objective`` (the
            penalty if failed), ``best`` (best so far), one column per tuned key,
            ``draw<d>`` (each draw's objective) and ``reason``. A ``pyarrow.Table`` when
            pyarrow is installed (missing values as nulls), else a dict of column name to
            numpy array (missing values as NaN, text as object arrays).
        keys: the tuned key paths.
        label: the tuned controller's label.
        optimiser: the optimiser's name.
        statistic: the statistic over the draws (``mean``, ``worst``, ``p90``, ...).
        draws: the number of draws per evaluation.
        best: the best gains, ``{key path: value}``, None if every evaluation failed.
        best_objective: their objective on the tuning draws, else None.
        best_evaluation: their evaluation's number, else None.
        validation: a :class:`TuneValidation`, None without validation draws or tuned gains.
        best_toml: the scenario with the best gains (``best.toml``), else None.
        summary_md: ``summary.md``'s text.
        out: the folder written (with ``out=``), else None.
        paths: with ``out=``, each file of the folder (``"evaluations.csv"``,
            ``"best.toml"``, ``"figures"``, ...) to its path; empty without.
    """

    def __init__(self, data: Dict[str, Any], arrow: Optional[bool] = None) -> None:
        if arrow is None:
            arrow = _have_pyarrow()
        self.evaluations: Any = _table(data["evaluations"], arrow)
        self.keys: List[str] = data["keys"]
        self.label: str = data["label"]
        self.optimiser: str = data["optimiser"]
        self.statistic: str = data["statistic"]
        self.draws: int = data["draws"]
        self.best: Optional[Dict[str, float]] = data["best"]
        self.best_objective: Optional[float] = data["best_objective"]
        self.best_evaluation: Optional[int] = data["best_evaluation"]
        v = data["validation"]
        self.validation: Optional[TuneValidation] = None if v is None else TuneValidation(**v)
        self.best_toml: Optional[str] = data["best_toml"]
        self.summary_md: str = data["summary_md"]
        self.out: Optional[pathlib.Path] = None if data["out"] is None else pathlib.Path(data["out"])
        self.paths: Dict[str, pathlib.Path] = {}
        if self.out is not None:
            for name in _TUNE_FILES:
                if (self.out / name).exists():
                    self.paths[name] = self.out / name

    def __len__(self) -> int:
        """The number of evaluations."""
        return len(self.evaluations["evaluation"])

    def __repr__(self) -> str:
        return (
            f"TuneResult({self.label!r}, evaluations={len(self)}, "
            f"best_objective={self.best_objective!r})"
        )
