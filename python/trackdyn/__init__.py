"""trackdyn: vertical dynamic interaction of a railway wagon (or a train) and
a ballasted track (Sun & Dhanasekar 2002), from Python.

The Rust core does the work with the GIL released; numpy arrays and dicts
come back. Every function that takes ``out`` writes there the very output
directory the ``trackdyn`` command line writes (published whole or not at
all); without ``out`` the results come back in memory (receptance,
spectrum, sweep and Monte Carlo go through a temporary directory, removed
after, and say ``path: None``).

    >>> import trackdyn as td
    >>> sc = td.Scenario.load("analyses/newton-clark-1979.toml", set=["run.duration_s=0.05"])
    >>> r = td.run(sc)
    >>> r["contact_force_n_w4"].max()          # N
    >>> r.summary["peak_factor"]

Errors are :class:`TrackdynError` subclasses carrying the CLI's messages:
:class:`ScenarioError` (a bad key, TOML value or file),
:class:`InvalidValueError` (``field``, ``value``, ``rule``),
:class:`ResourceError`, :class:`SimulationError`, :class:`OutputError`,
:class:`Interrupted` (Ctrl-C or a callback returning ``False``).
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from typing import Any, Callable, Mapping, Optional, Sequence, Union

import numpy as _np

from . import _core
from ._core import (
    Interrupted,
    InvalidValueError,
    OutputError,
    ResourceError,
    RunResult,
    Scenario,
    ScenarioError,
    SimulationError,
    TrackdynError,
    schema,
)

__version__ = _core.__version__

__all__ = [
    "Scenario",
    "RunResult",
    "run",
    "modes",
    "receptance",
    "sweep",
    "montecarlo",
    "spectrum",
    "roughness",
    "schema",
    "scenario",
    "TrackdynError",
    "ScenarioError",
    "InvalidValueError",
    "ResourceError",
    "SimulationError",
    "OutputError",
    "Interrupted",
]

ScenarioLike = Union[Scenario, str, os.PathLike, Mapping[str, Any]]


def _table(folder: Union[str, os.PathLike], stem: str):
    """``stem.npy`` of an output folder as numpy: a structured array as
    written, or a 2-D array with the CSV header's column names as a dict."""
    folder = os.fspath(folder)
    arr = _np.load(os.path.join(folder, stem + ".npy"))
    if arr.dtype.names is not None:
        return arr
    with open(os.path.join(folder, stem + ".csv"), encoding="utf-8") as f:
        header = f.readline().strip().split(",")
    if arr.ndim == 2 and arr.shape[1] == len(header):
        return {name: arr[:, k] for k, name in enumerate(header)}
    return arr


@contextlib.contextmanager
def _output(out):
    """``out``, or a temporary directory removed afterwards (the result
    then says ``path: None``)."""
    if out is not None:
        yield os.fspath(out), False
        return
    with tempfile.TemporaryDirectory(prefix="trackdyn-") as tmp:
        yield os.path.join(tmp, "out"), True


def _with_table(d: dict, stem: str, temporary: bool) -> dict:
    """``d`` with its folder's ``stem.npy`` under ``"table"``; a temporary
    folder's path dropped (it is removed when the call returns)."""
    d["table"] = _table(d["path"], stem)
    if temporary:
        d["path"] = None
    return d


def scenario(source: ScenarioLike, set: Optional[Sequence[str]] = None) -> Scenario:
    """A :class:`Scenario` from a scenario, a TOML file path or a dict, with
    ``set`` overrides (``["run.speed_kmh=80"]``, as ``--set``) applied."""
    extra = list(set or [])
    if isinstance(source, Scenario):
        return source.with_set(extra) if extra else source
    if isinstance(source, Mapping):
        return Scenario.from_dict(dict(source), extra)
    if isinstance(source, (str, os.PathLike)):
        return Scenario.load(os.fspath(source), extra)
    raise TypeError(
        f"a scenario is a trackdyn.Scenario, a TOML file path or a dict, not {type(source).__name__}"
    )


def _progress_callback(progress: bool, callback: Optional[Callable], label: str):
    """The callback the core calls: the user's, and a tqdm bar if asked for
    and installed (silently none without tqdm)."""
    bar = None
    if progress:
        try:
            from tqdm.auto import tqdm  # type: ignore

            bar = tqdm(total=None, desc=label, unit="step")
        except ImportError:
            bar = None
    if bar is None and callback is None:
        return None, None

    def cb(step: int, steps: int, time_s: float):
        if bar is not None:
            if bar.total is None:
                bar.total = steps
            bar.n = step
            bar.refresh()
        if callback is not None:
            return callback(step, steps, time_s)
        return True

    return cb, bar


def run(
    source: ScenarioLike,
    *,
    set: Optional[Sequence[str]] = None,
    out: Optional[Union[str, os.PathLike]] = None,
    progress: bool = False,
    callback: Optional[Callable[[int, int, float], Optional[bool]]] = None,
    max_memory: Optional[str] = None,
    max_steps: Optional[float] = None,
) -> RunResult:
    """Run the time-domain simulation of a scenario.

    ``callback(step, steps, time_s)`` is called about 200 times a run;
    returning ``False`` stops it (:class:`Interrupted`). ``progress`` shows
    a tqdm bar when tqdm is installed. With ``out`` the CLI's output
    directory is written (``history.csv``/``.npy``, ``summary.json``,
    figures, ``scenario.toml``, ``run.json``). ``max_memory`` (``"8GiB"``)
    and ``max_steps`` are the CLI's limits; the estimate is checked before
    any work.
    """
    sc = scenario(source, set)
    cb, bar = _progress_callback(progress, callback, sc.title)
    try:
        return _core.run(
            sc,
            out=None if out is None else os.fspath(out),
            callback=cb,
            max_memory=max_memory,
            max_steps=max_steps,
        )
    finally:
        if bar is not None:
            bar.close()


def modes(
    source: ScenarioLike,
    *,
    set: Optional[Sequence[str]] = None,
    max_frequency_hz: float = 2000.0,
    damped: bool = True,
    out: Optional[Union[str, os.PathLike]] = None,
    max_memory: Optional[str] = None,
) -> dict:
    """The labelled natural frequencies up to ``max_frequency_hz``: a dict of
    ``frequency_hz``, ``damping_ratio``, ``label``, ``kinetic`` (modes ×
    ``kinetic_groups`` energy shares), ``strain``, ``contact_share``; with
    ``out`` the CLI's ``modes`` directory is written too."""
    return _core.modes(
        scenario(source, set),
        max_frequency_hz=max_frequency_hz,
        damped=damped,
        out=None if out is None else os.fspath(out),
        max_memory=max_memory,
    )


def receptance(
    source: ScenarioLike,
    out: Optional[Union[str, os.PathLike]] = None,
    *,
    set: Optional[Sequence[str]] = None,
    f_min_hz: float = 1.0,
    f_max_hz: Optional[float] = None,
    points: int = 2000,
    max_memory: Optional[str] = None,
) -> dict:
    """The track and coupled receptances (``trackdyn receptance``) written to
    ``out``; returns ``receptance.json`` as a dict with the table under
    ``"table"`` (``receptance.npy``: numpy columns by name)."""
    with _output(out) as (folder, temporary):
        d = _core.receptance(
            scenario(source, set),
            folder,
            f_min_hz=f_min_hz,
            f_max_hz=f_max_hz,
            points=points,
            max_memory=max_memory,
        )
        d = _with_table(d, "receptance", temporary)
    return d


def sweep(
    source: ScenarioLike,
    out: Optional[Union[str, os.PathLike]],
    vary: Sequence[str],
    *,
    set: Optional[Sequence[str]] = None,
    analysis: str = "run",
    threads: Optional[int] = None,
    max_memory: Optional[str] = None,
) -> str:
    """A sweep (``vary`` as ``--vary``: ``["run.speed_kmh=20:150:10"]``) of
    ``analysis`` (``"run"``, ``"modes"``, ``"receptance"``) in parallel on
    ``threads``, written to ``out``; returns ``sweep.json`` as a dict with
    ``sweep.npy`` (a structured array, one field per column: the varied
    values, then each result or tracked mode family) under ``"table"``."""
    import json

    with _output(out) as (folder, temporary):
        path = _core.sweep(
            scenario(source, set),
            folder,
            list(vary),
            analysis=analysis,
            threads=threads,
            max_memory=max_memory,
        )
        with open(os.path.join(path, "sweep.json"), encoding="utf-8") as f:
            d = json.load(f)
        if not isinstance(d, dict):
            d = {"points": d}
        d["path"] = None if temporary else path
        d["table"] = _table(path, "sweep")
    return d


def montecarlo(
    source: ScenarioLike,
    out: Optional[Union[str, os.PathLike]],
    runs: int,
    *,
    set: Optional[Sequence[str]] = None,
    seed: int = 1,
    sample: Optional[Sequence[str]] = None,
    quantities: Optional[Sequence[str]] = None,
    threads: Optional[int] = None,
    max_memory: Optional[str] = None,
) -> dict:
    """``runs`` Monte Carlo realisations (master ``seed``, ``sample`` as
    ``--sample``) in parallel on ``threads``, written to ``out``; returns
    ``stats.json`` as a dict, with ``runs.npy`` (a structured array: one
    record per run) under ``"table"``. The same seed gives the same bytes on
    every thread count."""
    with _output(out) as (folder, temporary):
        d = _core.montecarlo(
            scenario(source, set),
            folder,
            runs,
            seed=seed,
            sample=list(sample or []),
            quantities=list(quantities or []),
            threads=threads,
            max_memory=max_memory,
        )
        d = _with_table(d, "runs", temporary)
    return d


def spectrum(
    source: Optional[ScenarioLike],
    out: Optional[Union[str, os.PathLike]] = None,
    *,
    from_run: Optional[Union[str, os.PathLike, RunResult]] = None,
    set: Optional[Sequence[str]] = None,
    signals: Optional[Sequence[str]] = None,
    predict: bool = False,
    points: int = 2000,
    settle_s: Optional[float] = None,
    segment_s: Optional[float] = None,
    f_min_hz: Optional[float] = None,
    f_max_hz: Optional[float] = None,
    prominence_db: float = 6.0,
    progress: bool = False,
    callback: Optional[Callable[[int, int, float], Optional[bool]]] = None,
    max_memory: Optional[str] = None,
) -> dict:
    """Welch spectra, one-third-octave bands and peaks of a run's signals
    (``trackdyn spectrum``), written to ``out``; returns ``spectrum.json`` as
    a dict with the PSD table (``spectrum.npy``, columns by name) under
    ``"table"`` (``bands.npy`` and the figures are in ``out``).

    Of ``source`` run here, or of a finished run: ``from_run`` is a
    :class:`RunResult` written with ``out`` or its directory. ``predict``
    adds the frequency-domain prediction from the roughness spectrum.
    """
    if isinstance(from_run, RunResult):
        if from_run.path is None:
            raise ValueError("from_run: the run was not written (run it with out=...)")
        from_run = from_run.path
    sc = None if source is None else scenario(source, set)
    cb, bar = _progress_callback(progress, callback, "spectrum")
    with contextlib.ExitStack() as stack:
        folder, temporary = stack.enter_context(_output(out))
        try:
            d = _core.spectrum(
                sc,
                folder,
                from_run=None if from_run is None else os.fspath(from_run),
                signals=None if signals is None else list(signals),
                predict=predict,
                points=points,
                settle_s=settle_s,
                segment_s=segment_s,
                f_min_hz=f_min_hz,
                f_max_hz=f_max_hz,
                prominence_db=prominence_db,
                callback=cb,
                max_memory=max_memory,
            )
        finally:
            if bar is not None:
                bar.close()
        d = _with_table(d, "spectrum", temporary)
    return d


def roughness(
    spectrum: str,
    *,
    out: Optional[Union[str, os.PathLike]] = None,
    band_m: Optional[Sequence[float]] = None,
    length_m: float = 1000.0,
    dx_m: Optional[float] = None,
    start_m: float = 0.0,
    seed: int = 1,
    method: str = "fft",
    cosines: int = 1000,
    random_amplitudes: bool = False,
    max_memory: Optional[str] = None,
) -> dict:
    """A random rail profile from a roughness spectrum (``trackdyn
    roughness``): ``spectrum`` is ``"fra1"`` … ``"fra6"``, ``"german_low"``,
    ``"german_high"``, ``"iso3095"``, a CSV table, or several joined by
    ``+``. Returns ``x_m`` and ``depth_m`` (numpy, m), and the target
    one-sided PSD ``target_psd_m2_per_rad_per_m`` at the profile's FFT
    wavenumbers ``wavenumber_rad_per_m``; with ``out`` also the CLI's
    directory and its ``summary`` (rms against the target)."""
    return _core.roughness(
        spectrum,
        out=None if out is None else os.fspath(out),
        band_m=None if band_m is None else (float(band_m[0]), float(band_m[1])),
        length_m=length_m,
        dx_m=dx_m,
        start_m=start_m,
        seed=seed,
        method=method,
        cosines=cosines,
        random_amplitudes=random_amplitudes,
        max_memory=max_memory,
    )
