"""spacearm: robust control of free-floating space manipulators, from Python.

A native package over the Rust core (no subprocess): the same scenarios, simulator, metrics and
result files as the ``spacearm`` command, with numpy arrays in and out.

    >>> import spacearm
    >>> results = spacearm.run("case3", set={"sim.duration": 2})
    >>> wnn = results["NFTSMC-WNN"]
    >>> wnn.t.shape, wnn.e.shape            # (samples,), (samples, 3)
    >>> wnn.metrics["rmse"]                 # one value per coordinate

Scenarios are preset names (:func:`presets`), scenario TOML files, or dicts with the same
content (:func:`scenario` gives one to edit). ``set=`` overrides key paths exactly like
``spacearm run --set KEY=VALUE``. Bad input raises :class:`ScenarioError` with the message the
command prints. The GIL is released while the simulator runs, so Python threads run alongside.

A controller written in Python runs in the same simulator beside the scenario's own: pass an
object with ``update(t, q, qdot, q_d, qdot_d, qddot_d) -> tau`` as ``run(..., controller=obj)``.
"""

from __future__ import annotations

import hashlib
import os
import pathlib
import warnings
from typing import Any, Dict, Iterable, List, Mapping, Optional, Union

from . import _spacearm
from ._results import Replay, Results, Run, Stop, SweepResult, TuneResult, TuneValidation
from ._spacearm import METRICS, SIGNALS, TASK_METRICS, ScenarioError

__version__: str = _spacearm.__version__

__all__ = [
    "METRICS",
    "SIGNALS",
    "TASK_METRICS",
    "Model",
    "Replay",
    "Results",
    "Run",
    "ScenarioError",
    "Stop",
    "SweepResult",
    "TuneResult",
    "TuneValidation",
    "model",
    "presets",
    "reproduce",
    "run",
    "scenario",
    "sweep",
    "tune",
]

#: A scenario: a preset name, a path to a scenario TOML file, or a dict with its content.
ScenarioLike = Union[str, "os.PathLike[str]", Mapping[str, Any]]
#: Overrides: ``{key path: value}`` or ``["KEY=VALUE", ...]``.
Overrides = Union[Mapping[str, Any], Iterable[str], None]


def presets() -> List[str]:
    """The names of the built-in scenarios (the paper's cases and an open-loop run), in the
    order ``spacearm presets`` lists them."""
    return list(_spacearm.presets())


def scenario(name_or_path: ScenarioLike, *, set: Overrides = None) -> Dict[str, Any]:
    """The whole scenario as a dict: the content ``spacearm show NAME_OR_PATH`` prints.

    Every default is filled in, so the dict shows every setting; edit it and pass it to
    :func:`run`. ``set`` applies overrides first, as ``spacearm show --set`` does. Raises
    :class:`ScenarioError` if the scenario is unreadable or invalid.
    """
    return _spacearm.scenario(name_or_path, set)


def run(
    scenario: ScenarioLike,
    *,
    set: Overrides = None,
    jobs: Optional[int] = None,
    controller: Any = None,
    label: Optional[str] = None,
    builtins: bool = True,
    on_error: str = "raise",
    out: Union[str, "os.PathLike[str]", None] = None,
) -> Results:
    """Runs a scenario's controllers and returns their :class:`Results`.

    Args:
        scenario: a preset name, a scenario file path, or a scenario dict.
        set: overrides by key path, exactly like ``--set``: ``{"sim.duration": 2}``,
            ``{"controllers.NFTSMC-WNN.wnn.learning_rate": 0.02}``, or
            ``["sim.integrator=dopri5"]``. A str value is read as ``--set`` reads its VALUE
            (TOML, else plain text); other values are taken as they are.
        jobs: worker threads for the controllers (None: all cores).
        controller: a controller written in Python, run as one more run after the scenario's
            own: an object with ``update(t, q, qdot, q_d, qdot_d, qddot_d) -> tau`` (floats and
            1-D numpy arrays in, a sequence of n torques out, N·m) and optionally ``reset()``,
            called once before the run. It sees the same plant, disturbance, reference,
            sampling, actuator limits and metrics as the built-in controllers, and starts from
            the scenario's ``[initial]`` state. The arrays it is given are fresh each call.
        label: the Python controller's label (default: its ``label`` attribute, else its class
            name); it must differ from the scenario's labels.
        builtins: False runs only the Python controller (the scenario's controllers are still
            validated).
        on_error: what an exception inside the Python controller does: ``"raise"`` (default)
            re-raises it from ``run`` with its traceback once the other runs are done;
            ``"stop"`` stops that run as any failed run stops (``status == "stopped"``,
            ``stop.kind == "python"``, the traceback text in ``stop.traceback``) and returns the
            results. An exception in ``reset()`` is raised at once.
        out: also write the result folder ``spacearm run --out DIR --no-plots`` writes
            (``summary.csv``, ``<label>/timeseries.csv|.parquet``, ``metrics.json``,
            ``scenario.toml``).

    Raises:
        ScenarioError: bad scenario or overrides (the command's message).
    """
    if on_error not in ("raise", "stop"):
        raise ValueError(f"on_error = {on_error!r}: expected 'raise' or 'stop'")
    if controller is None:
        if label is not None or not builtins:
            raise ValueError("label= and builtins=False need a controller=")
        return Results(_spacearm.run(scenario, set, jobs, out))
    if not callable(getattr(controller, "update", None)):
        raise TypeError(
            "controller: expected an object with a method "
            "update(t, q, qdot, q_d, qdot_d, qddot_d) -> tau"
        )
    if label is None:
        label = getattr(controller, "label", None) or type(controller).__name__
    return Results(
        _spacearm.run_with(
            scenario, set, jobs, out, controller, str(label), builtins, on_error == "raise"
        )
    )


def sweep(
    sweep_file_or_dict: Union[str, "os.PathLike[str]", Mapping[str, Any]],
    *,
    jobs: Optional[int] = None,
    out: Union[str, "os.PathLike[str]", None] = None,
    arrow: Optional[bool] = None,
    client: Any = None,
    shards: Optional[int] = None,
    plots: bool = True,
) -> SweepResult:
    """Runs a grid or seeded Monte Carlo sweep, as ``spacearm sweep FILE`` does.

    Args:
        sweep_file_or_dict: a sweep TOML file, or a dict with its content. In a dict,
            ``scenario`` may also be a scenario dict; a scenario path is relative to the
            working directory (in a file, to the file). With a cluster, give absolute paths
            (the workers may run elsewhere).
        jobs: worker threads (None: all cores); with ``client``, threads per shard.
        out: also write the folder ``spacearm sweep --out DIR`` writes (``runs.csv``,
            ``runs.parquet``, ``summary.csv``, ``summary.json`` and, with ``plots``, the same
            ``figures/*.svg``).
        arrow: tables as pyarrow (True) or dicts of numpy arrays (False); None: pyarrow if it
            is installed.
        client: a ``dask.distributed.Client``: the sweep's shards run as Dask tasks on its
            workers (pure tasks, so Dask retries one whose worker is lost), and are merged
            here into exactly the tables a local sweep gives. Progress shows on Dask's
            dashboard. None runs locally.
        shards: how many shards to cut the sweep into with a client (default: twice the
            number of workers); runs ``k % shards == i - 1`` make shard ``i``, as
            ``spacearm sweep --shard i/shards`` does.
        plots: with ``out``, also draw the sweep's figures (False: as ``--no-plots``).

    Raises:
        ScenarioError: bad sweep, scenario or swept key (the command's message), or shards
            that do not make up the sweep.
    """
    if client is None:
        return SweepResult(_spacearm.sweep(sweep_file_or_dict, jobs, out, plots), arrow)
    spec = _plain(sweep_file_or_dict)
    if shards is None:
        shards = 2 * max(1, len(client.scheduler_info().get("workers", {})))
    if shards < 1:
        raise ValueError(f"shards = {shards}: expected at least 1")
    futures = client.map(
        _run_shard,
        [spec] * shards,
        range(1, shards + 1),
        [shards] * shards,
        [jobs] * shards,
        pure=True,
        key=[f"spacearm-shard-{i}-of-{shards}" for i in range(1, shards + 1)],
    )
    texts = client.gather(futures)
    return SweepResult(_spacearm.sweep_merge(spec, list(texts), out, plots), arrow)


def _run_shard(spec: Any, index: int, count: int, jobs: Optional[int]) -> str:
    """One shard of a sweep, on a cluster worker (a module-level function, so that it pickles)."""
    return _spacearm.sweep_shard(spec, index, count, jobs)


def _plain(value: Any) -> Any:
    """A sweep or tune argument as plain, picklable data: a path as a str, a mapping as a dict."""
    if isinstance(value, Mapping):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    return value


def tune(
    tune_file_or_dict: Union[str, "os.PathLike[str]", Mapping[str, Any]],
    *,
    out: Union[str, "os.PathLike[str]", None] = None,
    jobs: Optional[int] = None,
    client: Any = None,
    chunks: Optional[int] = None,
    resume: bool = False,
    fresh: bool = False,
    arrow: Optional[bool] = None,
    plots: bool = True,
) -> TuneResult:
    """Tunes a controller's gains, as ``spacearm tune FILE --out DIR`` does (docs/tuning.md).

    Args:
        tune_file_or_dict: a tune TOML file, or a dict with its content. In a dict, paths
            (``scenario``, ``sweep``) are relative to the working directory (in a file, to the
            file). With a cluster, give absolute paths (the workers may run elsewhere).
        out: also write the folder the command writes (``evaluations.csv``,
            ``evaluations.parquet``, ``best.toml``, ``validation.csv``, ``summary.md`` and, with
            ``plots``, ``figures/``), keeping the command's journal beside it while the tune
            runs (``OUT.journal``).
        jobs: worker threads (None: all cores); with ``client``, threads per Dask task.
        client: a ``dask.distributed.Client``: each generation's runs (and the validation's)
            run as Dask tasks on its workers (pure tasks with keys made from their content, so
            Dask retries one whose worker is lost); the optimiser is told their results here.
            The files are the same bytes as a local tune's, whatever the number of workers or
            chunks. None runs locally.
        chunks: with a client, how many Dask tasks each generation's runs are cut into
            (default: twice the number of workers); runs ``k % chunks == i`` make chunk ``i``.
        resume: with ``out``, finish the tune an interrupted journal holds (as ``--resume``):
            the same bytes as an uninterrupted tune.
        fresh: with ``out``, discard an existing journal and start over (as ``--fresh``).
            Without either, an existing journal is refused.
        arrow: the evaluations table as pyarrow (True) or a dict of numpy arrays (False);
            None: pyarrow if it is installed.
        plots: with ``out``, also draw the convergence and gains figures (False: as
            ``--no-plots``).

    Raises:
        ScenarioError: a bad tune file, scenario, sweep file or key (the command's message,
            naming the key), or a journal left by an interrupted tune.
    """
    runner = None
    spec: Any = tune_file_or_dict
    if client is not None:
        spec = _plain(tune_file_or_dict)
        if chunks is None:
            chunks = 2 * max(1, len(client.scheduler_info().get("workers", {})))
        if chunks < 1:
            raise ValueError(f"chunks = {chunks}: expected at least 1")
        runner = _DaskTasks(client, spec, chunks, jobs)
    elif chunks is not None:
        raise ValueError("chunks= needs a client=")
    data = _spacearm.tune(spec, jobs, out, resume, fresh, plots, runner)
    return TuneResult(data, arrow)


class _DaskTasks:
    """Runs a tune's batches of runs as Dask tasks: called by the native tune with
    ``(identity, validation, generation, tasks)``, each task ``(run, gains, draw)``; returns
    the rows texts of its chunks."""

    def __init__(self, client: Any, spec: Any, chunks: int, jobs: Optional[int]) -> None:
        self.client = client
        self.spec = spec
        self.chunks = chunks
        self.jobs = jobs

    def __call__(
        self, identity: str, validation: bool, generation: int, tasks: List[Any]
    ) -> List[str]:
        count = max(1, min(self.chunks, len(tasks)))
        parts = [tasks[i::count] for i in range(count)]
        # The key names the content (the tune's identity, draw set, tasks), so a rerun of the
        # same batch is the same Dask task, and a resumed generation's smaller batch another.
        what = "validation" if validation else f"generation-{generation}"
        keys = []
        for i, part in enumerate(parts):
            token = hashlib.sha256(repr((identity, validation, part)).encode()).hexdigest()
            keys.append(f"spacearm-tune-{what}-{i + 1}-of-{count}-{token[:24]}")
        futures = self.client.map(
            _run_tune_tasks,
            [self.spec] * count,
            [validation] * count,
            parts,
            [self.jobs] * count,
            pure=True,
            key=keys,
        )
        return list(self.client.gather(futures))


def _run_tune_tasks(spec: Any, validation: bool, tasks: List[Any], jobs: Optional[int]) -> str:
    """One chunk of a tune's runs, on a cluster worker (a module-level function, so that it
    pickles): the tuner rebuilt from the tune file or dict, the chunk's rows as text."""
    return _spacearm.tune_tasks(spec, validation, tasks, jobs)


def reproduce(
    out_dir: Union[str, "os.PathLike[str]"],
    *,
    duration: Optional[float] = None,
    jobs: Optional[int] = None,
    sensitivity: bool = True,
    quiet: bool = False,
    record_every: Optional[int] = None,
    robustness: bool = True,
    tuning: bool = True,
    tuning_budget: Optional[int] = None,
) -> pathlib.Path:
    """Reproduces the paper: every case of its study and the HTML report, as
    ``spacearm reproduce --out OUT_DIR`` does. Returns the path of ``index.html``.

    ``duration`` shortens every run (s) for quick checks; ``sensitivity=False``,
    ``robustness=False`` and ``tuning=False`` skip the sensitivity grid, the robustness study
    and the tuning study (``--no-sensitivity``, ``--no-robustness``, ``--no-tuning``);
    ``tuning_budget`` is the tuning study's budget in evaluations (default 25); ``quiet``
    silences the progress log; ``record_every`` is the cases' recording interval in control
    samples (default 200; 10 for the presets' own). Warns if a run stopped early.
    """
    code, log = _spacearm.reproduce(
        out_dir, duration, jobs, sensitivity, quiet, record_every, robustness, tuning, tuning_budget
    )
    if log and not quiet:
        print(log, end="")
    if code != 0:
        warnings.warn("spacearm.reproduce: some runs stopped early", RuntimeWarning, stacklevel=2)
    return pathlib.Path(out_dir) / "index.html"


Model = _spacearm.Model


def model(scenario: ScenarioLike, *, set: Overrides = None, nominal: bool = False) -> "Model":
    """The scenario's plant (or, with ``nominal=True``, the controllers' nominal model
    ``D0 = kappa D``, ``H0 = kappa H`` or its perturbed parameters) as a :class:`Model` with
    ``mass_matrix(q)``, ``coriolis_matrix(q, qdot)`` and ``forward_dynamics(q, qdot, tau)`` on
    numpy arrays."""
    return _spacearm.model(scenario, set, nominal)
