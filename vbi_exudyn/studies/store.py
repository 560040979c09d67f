"""Results of a study: finished parts on disk, and one labelled ``xarray.Dataset``.

Parts
-----
Each finished run is written as it completes to ``<out>.parts/<run_id>.npz``
(written to a temporary file in the same folder, then ``os.replace``-d, with
Ctrl-C held back until the part is on disk, so a part is either complete or
absent and no temporary file is left behind, also after Ctrl-C). A part holds the run's
outputs (float64) and a JSON ``meta`` record (run id, case labels, samples, error
message and traceback). A re-run of the same study reuses the parts whose
``run_id`` matches (same task and version, parameters, seed and kept outputs),
so an interrupted study completes without recomputing finished runs, and
editing a study (another speed, more samples) only computes what is new. One
study process per output file at a time.

Dataset
-------
Dimensions: the case dims (axes of the study file, in file order), ``sample``,
then the extra dims of the outputs (e.g. ``point``). Each kept output is a
float64 variable with ``units`` and ``long_name``; ``error`` (str, over the case
dims and ``sample``) is ``""`` for a good run, the failure ``"Type: message"``
(outputs NaN), ``"excluded by [[study.exclude]] rule k"`` or ``"not computed"``.
Attributes hold the study (``study_json``), task, version and seed scheme; no
timestamps, so a resumed study gives a dataset identical to an uninterrupted
one. Saved as NetCDF 3 with ``engine="scipy"`` (no netCDF4 library needed;
strings are stored as UTF-8 character arrays).
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import tempfile
import threading
from collections.abc import Iterable, Iterator, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from .. import __version__
from ..errors import ModelFileError
from .spec import Run, Study

__all__ = [
    "PartStore",
    "parts_dir_for",
    "build_dataset",
    "save_dataset",
    "load_dataset",
    "SEED_SCHEME",
    "NOT_COMPUTED",
]

NOT_COMPUTED = "not computed"
SEED_SCHEME = (
    "numpy.random.SeedSequence(entropy=root_seed, spawn_key=(w0, w1, w2, w3, sample)), "
    "w0..w3 = first four little-endian 32-bit words of sha256 of the canonical JSON of the "
    "seed-axis labels (numbers as floats); cases without randomness: seed None, one run "
    "copied to every sample"
)

Outcome = tuple["dict[str, np.ndarray] | None", "str | None"]


def parts_dir_for(out: str | Path) -> Path:
    """Folder of the finished parts of the study written to ``out``: ``<out>.parts``."""
    out = Path(out)
    return out.with_name(out.name + ".parts")


@contextlib.contextmanager
def _sigint_deferred() -> Iterator[None]:
    """Hold back Ctrl-C (SIGINT) for the block; raise ``KeyboardInterrupt`` after it.

    A part write is short (milliseconds), and an interrupt between creating the
    temporary file and the ``try`` that removes it would leave it behind. In a
    thread other than the main one (no signal handlers there) this does nothing.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    try:
        previous = signal.getsignal(signal.SIGINT)
    except (ValueError, OSError):  # pragma: no cover - no signal support
        yield
        return
    if previous in (signal.SIG_IGN, None):
        yield
        return
    received: list[tuple[int, Any]] = []

    def hold(signum: int, frame: Any) -> None:
        received.append((signum, frame))

    signal.signal(signal.SIGINT, hold)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if received:
        if callable(previous):
            previous(*received[0])
        else:  # SIG_DFL: the default action ends the process
            raise KeyboardInterrupt


class PartStore:
    """The ``<out>.parts/`` folder of a study.

    Parameters
    ----------
    folder : str or Path
        The parts folder (created when the first part is written).
    """

    def __init__(self, folder: str | Path) -> None:
        self.folder = Path(folder)

    def path(self, run_id: str) -> Path:
        """Path of the part of ``run_id``."""
        return self.folder / f"{run_id}.npz"

    def write(self, run: Run, result: Mapping[str, np.ndarray] | None, error: str | None,
              traceback_text: str | None = None) -> Path:
        """Write the part of ``run`` atomically and return its path."""
        self.folder.mkdir(parents=True, exist_ok=True)
        meta = {
            "run_id": run.run_id,
            "index": list(run.index),
            "labels": run.labels,
            "samples": list(run.samples),
            "error": error,
            "traceback": traceback_text,
        }
        arrays: dict[str, np.ndarray] = {"meta": np.array(json.dumps(meta))}
        if result is not None:
            for k, v in result.items():
                arrays[f"out__{k}"] = np.asarray(v, dtype=np.float64)
        with _sigint_deferred():
            fd, tmp = tempfile.mkstemp(prefix=f".{run.run_id}.", suffix=".tmp",
                                       dir=self.folder)
            try:
                with os.fdopen(fd, "wb") as fh:
                    np.savez(fh, **arrays)
                os.replace(tmp, self.path(run.run_id))
            except BaseException:
                with contextlib.suppress(OSError):
                    os.unlink(tmp)
                raise
        return self.path(run.run_id)

    def read(self, run_id: str) -> tuple[dict[str, np.ndarray] | None, str | None, dict] | None:
        """Return ``(outputs or None, error or None, meta)`` of a part, ``None`` if absent.

        An unreadable (truncated) part counts as absent.
        """
        p = self.path(run_id)
        if not p.is_file():
            return None
        try:
            with np.load(p, allow_pickle=False) as z:
                meta = json.loads(str(z["meta"]))
                outs = {k[5:]: z[k].copy() for k in z.files if k.startswith("out__")}
        except (OSError, ValueError, KeyError, EOFError):
            return None
        if meta.get("run_id") != run_id:
            return None
        err = meta.get("error")
        return (None if err else outs), err, meta

    def run_ids(self) -> set[str]:
        """Run ids of the parts present."""
        if not self.folder.is_dir():
            return set()
        return {p.stem for p in self.folder.glob("*.npz")}

    def load(self, runs: Iterable[Run], shapes: Mapping[str, tuple[int, ...]]
             ) -> dict[str, Outcome]:
        """Return ``run_id -> (outputs, error)`` of the parts present for ``runs``.

        Parts lacking an output or with a wrong shape are ignored (recomputed).
        """
        present = self.run_ids()
        out: dict[str, Outcome] = {}
        for run in runs:
            if run.run_id not in present:
                continue
            got = self.read(run.run_id)
            if got is None:
                continue
            res, err, _ = got
            if res is not None and any(
                k not in res or res[k].shape != tuple(s) for k, s in shapes.items()
            ):
                continue
            out[run.run_id] = (
                None if res is None else {k: res[k] for k in shapes},
                err,
            )
        return out

    def remove_temporaries(self) -> None:
        """Delete left-over temporary files (of an interrupted write)."""
        if self.folder.is_dir():
            for p in self.folder.glob(".*.tmp"):
                with contextlib.suppress(OSError):
                    p.unlink()


def _coord_values(values: tuple[Any, ...]) -> np.ndarray:
    if all(isinstance(v, str) for v in values):
        return np.array(values, dtype=object)
    if all(isinstance(v, bool) for v in values):
        return np.array(values, dtype=bool)
    if all(isinstance(v, int) and not isinstance(v, bool) for v in values):
        arr = np.array(values, dtype=np.int64)
        if np.all(np.abs(arr) < 2**31):
            return arr.astype(np.int32)  # NetCDF 3 has no 64-bit integers
        return arr.astype(np.float64)
    return np.array(values, dtype=np.float64)


def build_dataset(study: Study, outcomes: Mapping[str, Outcome],
                  runs: list[Run] | None = None) -> xr.Dataset:
    """Assemble the labelled dataset of ``study`` from ``run_id -> (outputs, error)``.

    Runs absent from ``outcomes`` are marked ``"not computed"`` (NaN outputs).
    """
    tdef = study.task_def
    runs = study.runs() if runs is None else runs
    dims = study.dims
    case_shape = study.shape
    n_s = study.samples
    extra = study.extra_coords()

    coords: dict[str, Any] = {}
    for d, axes in study.dim_axes.items():
        for a in axes:
            coords[a] = xr.Variable(
                (d,), _coord_values(study.axes[a]),
                attrs={"units": tdef.param_units[a]} if a in tdef.param_units else {},
            )
    coords["sample"] = xr.Variable(("sample",), np.arange(n_s, dtype=np.int32),
                                   attrs={"long_name": "random sample (seed) index"})
    for d, vals in extra.items():
        arr = np.asarray(vals)
        if arr.dtype.kind in "US":
            arr = arr.astype(object)
        coords[d] = xr.Variable((d,), arr, attrs={"units": tdef.coord_units[d]}
                                if d in tdef.coord_units else {})

    error = np.full((*case_shape, n_s), "", dtype=object)
    for case in study.cases():
        if case.excluded is not None:
            error[case.index] = f"excluded by [[study.exclude]] rule {case.excluded + 1}"
    data: dict[str, np.ndarray] = {}
    for o in study.outputs:
        shape = tuple(len(extra[d]) for d in tdef.output(o).dims)
        data[o] = np.full((*case_shape, n_s, *shape), np.nan)

    for run in runs:
        got = outcomes.get(run.run_id)
        for s in run.samples:
            idx = (*run.index, s)
            if got is None:
                error[idx] = NOT_COMPUTED
                continue
            res, err = got
            if err is not None or res is None:
                error[idx] = err or "unknown error"
                continue
            for o in study.outputs:
                data[o][idx] = res[o]

    data_vars: dict[str, Any] = {}
    for o in study.outputs:
        spec = tdef.output(o)
        data_vars[o] = xr.Variable(
            (*dims, "sample", *spec.dims), data[o],
            attrs={"units": spec.unit, "long_name": spec.description or o},
        )
    data_vars["error"] = xr.Variable(
        (*dims, "sample"), error,
        attrs={"long_name": "error message of the run ('' when it succeeded)"},
    )
    attrs = {
        "title": study.name,
        "description": study.description,
        "task": study.task,
        "task_version": tdef.version,
        "root_seed": str(study.root_seed),
        "samples": np.int32(study.samples),
        "seed_axes": ",".join(study.seed_axes),
        "seed_scheme": SEED_SCHEME,
        "study_json": study.to_json(),
        "source": f"vbi_exudyn {__version__} (vbi study)",
    }
    return xr.Dataset(data_vars, coords=coords, attrs=attrs)


def save_dataset(ds: xr.Dataset, path: str | Path) -> Path:
    """Write ``ds`` to NetCDF (``engine="scipy"``) atomically; return the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        ds.to_netcdf(tmp, engine="scipy")
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    return path


def load_dataset(path: str | Path) -> xr.Dataset:
    """Read a study dataset written by :func:`save_dataset` (into memory)."""
    path = Path(path)
    if not path.is_file():
        raise ModelFileError(f"results file {str(path)!r} does not exist")
    try:
        return xr.load_dataset(path, engine="scipy")
    except (OSError, ValueError, TypeError) as exc:
        raise ModelFileError(f"cannot read results file {str(path)!r}: {exc}") from None
