"""Many nonlinear runs: parameter sets, random-track seeds and speeds (issue 24, item 7).

:func:`run_batch` maps :func:`run_one` over :class:`RunSpec` items with
:func:`articss.parallel.run`, the project's one runner: processes by default (joblib's loky),
threads, or a dask cluster through ``joblib.parallel_config(backend="dask")`` around the same
call. Each item builds its own model (a model holds no state between runs, but building it in
the worker keeps the items independent and picklable: a spec is a few numbers and strings),
runs :func:`articss.nonlinear.simulate` on its track and returns a :class:`BatchRow` of the
run's running safety. The results do not depend on the backend or the number of workers
(tested: a threaded batch equals the serial one to the bit).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from itertools import product

from ..checks import KMH
from ..parallel import run as parallel_run
from ..results import result_dict

__all__ = ["RunSpec", "BatchRow", "run_one", "run_batch", "batch_grid"]


@dataclass(frozen=True)
class RunSpec:
    """One run of a batch.

    Attributes
    ----------
    speed : float
        m/s.
    duration : float
        s.
    track : str or None
        Random-track spectrum name (:func:`articss.nonlinear.random_track`), None: perfect
        track.
    seed : int
        Random-track seed.
    overrides : tuple of (str, float)
        Parameter overrides (``load_parameters`` keys, e.g. ``("k_sy", 2e5)``).
    n_cars : int
        Articulated cars.
    contact : str or None
        Contact pair (``"S1002/60E1/40"``), None: constant conicity.
    creep_law : str
        ``"linear"``, ``"she"`` or ``"polach"``.
    initial_y : float
        Initial lateral displacement of the leading wheelset (m).
    label : str
        Free text carried into the row.
    """

    speed: float
    duration: float
    track: str | None = "erri-low"
    seed: int = 1
    overrides: tuple = field(default_factory=tuple)
    n_cars: int = 1
    contact: str | None = None
    creep_law: str = "linear"
    initial_y: float = 0.0
    label: str = ""

    def __post_init__(self):
        if isinstance(self.overrides, Mapping):
            object.__setattr__(self, "overrides", tuple(sorted(self.overrides.items())))
        if not (self.speed > 0 and self.duration > 0):
            raise ValueError(f"RunSpec: speed (m/s) and duration (s) must be > 0, got "
                             f"{self.speed!r}, {self.duration!r}")


@dataclass(frozen=True)
class BatchRow:
    """The result of one run of a batch: the spec and the run's running safety.

    Attributes
    ----------
    spec : RunSpec
    safety : dict
        :meth:`articss.nonlinear.SafetyResult.to_dict` without the per-axle detail.
    evaluations : int
        Right-hand-side evaluations of the run.
    """

    spec: RunSpec
    safety: dict
    evaluations: int

    def to_dict(self) -> dict:
        """A flat row: the spec's values then the safety summary (CSV-ready).

        Returns
        -------
        dict
        """
        s = self.spec
        row = {"label": s.label, "speed_kmh": s.speed / KMH, "duration_s": s.duration,
               "track": s.track, "seed": s.seed, "n_cars": s.n_cars, "contact": s.contact,
               "creep_law": s.creep_law, **{f"set_{k}": v for k, v in s.overrides},
               **{k: v for k, v in self.safety.items() if k not in ("events", "notes")},
               "events": len(self.safety.get("events", [])),
               "evaluations": self.evaluations}
        return result_dict(row, list(row))


def run_one(spec: RunSpec) -> BatchRow:
    """Build the model of a spec, run it, judge it (:func:`articss.nonlinear.running_safety`).

    Parameters
    ----------
    spec : RunSpec

    Returns
    -------
    BatchRow
    """
    from ..consist import articulated
    from ..parameters import load_parameters
    from .model import nonlinear_model
    from .safety import running_safety
    from .simulate import simulate
    from .track import random_track

    params = load_parameters(overrides=dict(spec.overrides))
    model = nonlinear_model(articulated(spec.n_cars, params=params), spec.contact,
                            creep_law=spec.creep_law)
    track = None
    if spec.track is not None:
        length = spec.speed * spec.duration + float(model.lateral.wheelset_positions[-1]) + 50
        track = random_track(model, spec.track, length, seed=spec.seed)
    x0 = None
    if spec.initial_y:
        x0 = {f"{model.core.wr.names[0]}.y": spec.initial_y}
    run = simulate(model, spec.duration, V=spec.speed, track=track, x0=x0)
    safety = running_safety(run, model).to_dict()
    safety.pop("axles")
    return BatchRow(spec, safety, run.stats.evaluations)


def batch_grid(speeds: Sequence[float], seeds: Sequence[int] = (1,),
               parameter_sets: Sequence[Mapping] = ({},), **common) -> list[RunSpec]:
    """Every combination of speeds, seeds and parameter sets as :class:`RunSpec` items.

    Parameters
    ----------
    speeds : sequence of float
        m/s.
    seeds : sequence of int
        Random-track seeds.
    parameter_sets : sequence of mapping
        Parameter overrides, one mapping per set (``{}``: the baseline).
    **common
        Other :class:`RunSpec` fields (``duration``, ``track``, ``n_cars``, ``contact`` ...).

    Returns
    -------
    list of RunSpec
        Parameter set outermost, then seed, then speed.
    """
    return [RunSpec(speed=float(v), seed=int(s), overrides=dict(p), **common)
            for p, s, v in product(parameter_sets, seeds, speeds)]


def run_batch(specs: Sequence[RunSpec], n_jobs: int | None = None,
              backend: str | None = None, progress=None) -> list[BatchRow]:
    """Run many specs through :func:`articss.parallel.run`, in order.

    Parameters
    ----------
    specs : sequence of RunSpec
        The runs (:func:`batch_grid`).
    n_jobs : int, optional
        Workers (default one per core; 1: in this process).
    backend : str, optional
        joblib backend (``"loky"``, ``"threading"``, ``"dask"`` ...); a
        ``joblib.parallel_config`` context around the call works as well.
    progress : callable, optional
        Called with the fraction done.

    Returns
    -------
    list of BatchRow
        In the order of ``specs``.

    See Also
    --------
    articss.parallel.run
    """
    specs = list(specs)
    bad = [s for s in specs if not isinstance(s, RunSpec)]
    if bad:
        raise ValueError(f"run_batch takes RunSpec items (batch_grid), got "
                         f"{type(bad[0]).__name__}")
    return parallel_run(run_one, specs, n_jobs=n_jobs, progress=progress, backend=backend,
                        chunk=1)
