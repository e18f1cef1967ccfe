"""The study store: one directory holding a study's definition and every finished case.

Layout::

    STORE/
      study.json          definition: study, base gear set, expanded cases, content hash
      cases/case-000012.nc  one netCDF per finished case (metrics, curves, status, error)
      index.jsonl         append-only: one line per stored case (monitoring, quick counts)
      runs.jsonl          append-only: one line per run start (cases submitted) and end

Every file appears atomically (written to a temporary name, flushed, ``os.replace``d), so a
killed run leaves only complete case files; they are the ground truth. Each index line
carries the SHA-256 of its case file: on resume a case file whose checksum does not match, or
that cannot be read, is removed and computed again; ``index.jsonl`` is rewritten without
torn lines and completed from the case files. ``study-report`` reports an unreadable case
and goes on. The driver process is the only
writer, so workers (local processes or a remote Dask cluster) need no shared file system.
"""

from __future__ import annotations

import hashlib
import json
import os
from contextlib import contextmanager
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
import xarray as xr

from herringbone.errors import ConfigError
from herringbone.study.case_io import (
    EncodedCase,
    read_case_file,
    write_case_file,
    write_encoded,
)
from herringbone.study.cases import Case, coordinate_units
from herringbone.study.metrics import METRICS, better
from herringbone.study.schema import Study

FORMAT = "herringbone-study-store"
VERSION = 1


def study_hash(study: Study, base: dict, cases: list[Case]) -> str:
    """Content hash of what determines the results (not the name, paths or objective)."""
    payload = {
        "base": base,
        "cases": [c.to_json() for c in cases],
        "analyses": study.analyses.model_dump(mode="json"),
        "metrics": [m.model_dump(mode="json") for m in study.metrics],
    }
    text = json.dumps(payload, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _atomic_write_text(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    with open(tmp, "w") as fh:
        fh.write(text)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)


def file_sha256(path: Path) -> str:
    """Hex SHA-256 of a file's bytes."""
    digest = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def _ends_torn(path: Path) -> bool:
    """True when a non-empty file does not end with a newline (a torn last line)."""
    try:
        with open(path, "rb") as fh:
            fh.seek(0, os.SEEK_END)
            if fh.tell() == 0:
                return False
            fh.seek(-1, os.SEEK_END)
            return fh.read(1) != b"\n"
    except OSError:
        return False


def _append_line(path: Path, record: dict) -> None:
    """Append one JSON line with a single write (O_APPEND), flushed to disk.

    After a torn last line (a kill mid-write) the record starts on a new line, so the torn
    line never swallows it.
    """
    line = (json.dumps(record, default=str) + "\n").encode()
    if _ends_torn(path):
        line = b"\n" + line
    fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
    try:
        os.write(fd, line)
        os.fsync(fd)
    finally:
        os.close(fd)


def read_lines(path: Path) -> list[dict]:
    """Records of a JSON-lines file; an unparsable (torn) line is skipped."""
    if not path.is_file():
        return []
    out = []
    for line in path.read_bytes().decode("utf-8", errors="replace").splitlines():
        try:
            record = json.loads(line)
        except json.JSONDecodeError:
            continue
        if isinstance(record, dict):
            out.append(record)
    return out


@contextmanager
def interrupts_deferred():
    """Hold SIGINT (Ctrl-C) until the block ends, then raise it as ``KeyboardInterrupt``.

    Only the main thread can install signal handlers; elsewhere the block runs as is.
    """
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    received = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: received.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if received and previous is not signal.SIG_IGN:
        if callable(previous):
            previous(signal.SIGINT, None)  # Python's default raises KeyboardInterrupt
        else:
            raise KeyboardInterrupt


class StudyStore:
    """A study store directory (see the module docstring for the layout)."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self._meta: dict | None = None

    # -- creation ------------------------------------------------------------------------
    @property
    def meta_path(self) -> Path:
        return self.path / "study.json"

    @property
    def cases_dir(self) -> Path:
        return self.path / "cases"

    @property
    def index_path(self) -> Path:
        return self.path / "index.jsonl"

    @property
    def runs_path(self) -> Path:
        return self.path / "runs.jsonl"

    def exists(self) -> bool:
        return self.meta_path.is_file()

    @classmethod
    def create(cls, path: str | Path, study: Study, base: dict, cases: list[Case]) -> StudyStore:
        """Create a new store; refuses a folder that already holds files."""
        store = cls(path)
        if store.path.exists() and not store.path.is_dir():
            raise ConfigError("--out", f"{store.path} is a file; a study store is a folder")
        if store.path.exists() and any(store.path.iterdir()):
            raise ConfigError(
                "--out",
                f"{store.path} already exists and is not empty; pass --resume to continue the "
                "study stored there, or choose another --out",
            )
        try:
            store.cases_dir.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise ConfigError("--out", f"cannot create the study store {store.path}: "
                                       f"{exc.strerror or exc}") from None
        meta = {
            "format": FORMAT,
            "version": VERSION,
            "created": datetime.now(UTC).isoformat(),
            "hash": study_hash(study, base, cases),
            "study": study.model_dump(mode="json"),
            "base": base,
            "cases": [c.to_json() for c in cases],
            "coordinate_units": coordinate_units(study),
            "metric_units": {m.label: METRICS[m.kind].unit for m in study.metrics},
            "metric_better": {m.label: better(m) for m in study.metrics},
        }
        _atomic_write_text(store.meta_path, json.dumps(meta, indent=1, default=str))
        return store

    @classmethod
    def open(cls, path: str | Path) -> StudyStore:
        store = cls(path)
        if not store.exists():
            raise ConfigError(str(path), "not a study store (no study.json)")
        meta = store.meta
        if meta.get("format") != FORMAT:
            raise ConfigError(str(path), "study.json is not a herringbone study store")
        return store

    # -- definition ----------------------------------------------------------------------
    @property
    def meta(self) -> dict:
        if self._meta is None:
            try:
                meta = json.loads(self.meta_path.read_bytes().decode("utf-8"))
            except (UnicodeDecodeError, json.JSONDecodeError):
                raise ConfigError(
                    str(self.meta_path), "study.json is damaged (not valid JSON); the case files "
                    "in cases/ are intact, but the store cannot be read without its definition"
                ) from None
            if not isinstance(meta, dict) or not {"hash", "study", "cases"} <= set(meta):
                raise ConfigError(str(self.meta_path), "study.json lacks the study definition")
            self._meta = meta
        return self._meta

    @property
    def hash(self) -> str:
        return self.meta["hash"]

    def study(self) -> Study:
        return Study.model_validate(self.meta["study"])

    def cases(self) -> list[Case]:
        return [Case.from_json(c) for c in self.meta["cases"]]

    # -- cases ---------------------------------------------------------------------------
    def case_path(self, case_id: int) -> Path:
        return self.cases_dir / f"case-{case_id:06d}.nc"

    def stored_ids(self) -> set[int]:
        """Ids of the cases whose result file is in place (the ground truth)."""
        if not self.cases_dir.is_dir():
            return set()
        return {
            int(p.name[5:11]) for p in self.cases_dir.glob("case-*.nc") if len(p.name) == 14
        }

    def write_case(self, ds: xr.Dataset | EncodedCase) -> Path:
        """Store one finished case atomically, then append its index line.

        ``ds`` may come encoded by the worker (:class:`~herringbone.study.case_io.EncodedCase`):
        then only its bytes are written here.

        A Ctrl-C arriving meanwhile is held until both are written (a half-written HDF5
        file would otherwise be closed from a finaliser, and the case lost).
        """
        case_id = int(ds.attrs["case"])
        path = self.case_path(case_id)
        tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
        write = write_encoded if isinstance(ds, EncodedCase) else write_case_file
        with interrupts_deferred():
            write(ds, tmp, f"case {case_id}")  # flushed to disk either way
            checksum = file_sha256(tmp)
            os.replace(tmp, path)
            _append_line(self.index_path, {**_index_record(ds), "sha256": checksum})
        return path

    def load_case(self, case_id: int) -> xr.Dataset:
        path = self.case_path(case_id)
        if not path.is_file():
            raise ConfigError(f"case {case_id}", "not stored (pending or out of range)")
        return read_case_file(path)

    def index(self) -> list[dict]:
        return read_lines(self.index_path)

    def runs(self) -> list[dict]:
        return read_lines(self.runs_path)

    def log_run(self, record: dict) -> None:
        with interrupts_deferred():
            _append_line(self.runs_path, record)

    @contextmanager
    def lock(self):
        """Hold the store for one run; a second concurrent run is refused.

        An advisory ``flock`` on ``STORE/.lock``: the kernel releases it when the holder
        dies, so a killed run never leaves the store locked.
        """
        fh = open(self.path / ".lock", "a+")  # noqa: SIM115 - held for the whole run
        try:
            try:
                import fcntl

                fcntl.flock(fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
            except ImportError:  # pragma: no cover - not POSIX: no locking
                pass
            except OSError:
                raise ConfigError(
                    str(self.path), "another run is using this study store right now"
                ) from None
            yield self
        finally:
            fh.close()

    def checksums(self) -> dict[int, str | None]:
        """SHA-256 of each indexed case file, from the index (None for older lines)."""
        sums = {}
        for record in self.index():
            try:
                sums[int(record["case"])] = record.get("sha256")
            except (KeyError, TypeError, ValueError):
                continue
        return sums

    def intact(self, case_id: int, sums: dict[int, str | None]) -> bool:
        """False when the case file's bytes differ from the checksum its index line holds."""
        expected = sums.get(case_id)
        return expected is None or file_sha256(self.case_path(case_id)) == expected

    def verify(self) -> list[int]:
        """Remove every case file that fails its index checksum or cannot be read; returns
        their ids (computed again by the next run)."""
        sums = self.checksums()
        removed = []
        for case_id in sorted(self.stored_ids()):
            path = self.case_path(case_id)
            expected = sums.get(case_id)
            ok = file_sha256(path) == expected if expected else self._readable(case_id)
            if not ok:
                path.unlink(missing_ok=True)
                removed.append(case_id)
        return removed

    def _readable(self, case_id: int) -> bool:
        try:
            ds = read_case_file(self.case_path(case_id))
            return int(ds.attrs["case"]) == case_id and "status" in ds.attrs
        except Exception:  # any failure to read means: compute it again
            return False

    def repair(self) -> int:
        """Make the store consistent before a run; returns the index lines added.

        Removes leftover temporary files and corrupt case files (:meth:`verify`), rewrites
        ``index.jsonl`` without torn lines or lines of removed cases, and indexes every
        stored case once (cases stored just before a kill).
        """
        for tmp in self.cases_dir.glob(".case-*.tmp-*"):
            tmp.unlink(missing_ok=True)
        for tmp in self.cases_dir.glob(".case-*.tmp"):
            tmp.unlink(missing_ok=True)
        removed = set(self.verify())
        stored = self.stored_ids()
        records = [r for r in self.index()
                   if isinstance(r.get("case"), int) and r["case"] in stored]
        if self.index_path.is_file():
            _atomic_write_text(self.index_path,
                               "".join(json.dumps(r, default=str) + "\n" for r in records))
        indexed = {r["case"] for r in records}
        added = 0
        for case_id in sorted(stored - indexed - removed):
            path = self.case_path(case_id)
            ds = self.load_case(case_id)
            _append_line(self.index_path, {**_index_record(ds), "sha256": file_sha256(path)})
            added += 1
        return added


def _index_record(ds: xr.Dataset) -> dict:
    a = ds.attrs
    return {
        "case": int(a["case"]),
        "status": str(a["status"]),
        "error": str(a.get("error", "")),
        "finished": str(a.get("finished", "")),
        "elapsed_s": float(a.get("elapsed_s", np.nan)),
        "run_id": str(a.get("run_id", "")),
    }


def _base_metadata(base, study) -> dict:
    """The run metadata of the study's base gear set (empty when the base alone is invalid)."""
    from herringbone.config.io import load_gear_set
    from herringbone.errors import HerringboneError
    from herringbone.study.compute import case_metadata

    try:
        meta = case_metadata(load_gear_set(base), study.analyses)
    except (HerringboneError, TypeError, ValueError):
        return {}
    return {**meta, "analysis": f"design study {study.name} (base gear set)"}


def open_study(path: str | Path) -> xr.Dataset:
    """The study's metrics by case, with parameter coordinates.

    Returns
    -------
    xarray.Dataset
        Dimension ``case``; one variable per metric (NaN where failed or pending);
        ``status`` ("ok", "failed" or "pending"), ``error``, ``elapsed_s``, ``started`` and
        ``finished`` (UTC) and ``run_id`` of the computation that produced the case; a
        coordinate per parameter (and per config path of zipped parameters), with ``units``
        attrs. attrs: study name, hash, objective, metric units and sense.
    """
    store = StudyStore.open(path)
    meta = store.meta
    study = store.study()
    cases = store.cases()
    n = len(cases)
    metrics = [m.label for m in study.metrics]
    values = {m: np.full(n, np.nan) for m in metrics}
    status = np.full(n, "pending", dtype=object)
    error = np.full(n, "", dtype=object)
    finished = np.full(n, "", dtype=object)
    started = np.full(n, "", dtype=object)
    run_id = np.full(n, "", dtype=object)
    elapsed = np.full(n, np.nan)
    sums = store.checksums()
    for case_id in sorted(store.stored_ids()):
        if case_id >= n:
            continue
        try:
            if not store.intact(case_id, sums):
                raise ValueError("checksum mismatch")
            ds = store.load_case(case_id)
            a = ds.attrs
            str(a["status"])
        except Exception as exc:  # a damaged case file: reported, the others still read
            status[case_id] = "corrupt"
            why = str(exc) if str(exc) == "checksum mismatch" else type(exc).__name__
            error[case_id] = (f"case file {store.case_path(case_id).name} cannot be read "
                              f"({why}); run the study again with --resume")
            continue
        status[case_id], error[case_id] = str(a["status"]), str(a.get("error", ""))
        finished[case_id], run_id[case_id] = str(a.get("finished", "")), str(a.get("run_id", ""))
        started[case_id] = str(a.get("started", ""))
        elapsed[case_id] = float(a.get("elapsed_s", np.nan))
        for m in metrics:
            if m in ds:
                values[m][case_id] = float(ds[m].values)
    coords: dict = {"case": np.arange(n)}
    names = list(dict.fromkeys(k for c in cases for k in c.coords))
    units = meta.get("coordinate_units", {})
    for name in names:
        column = [c.coords.get(name) for c in cases]
        if all(isinstance(v, int | float) and not isinstance(v, bool) for v in column):
            coords[name] = ("case", np.asarray(column, dtype=float))
        else:
            coords[name] = ("case", np.asarray([str(v) for v in column], dtype=str))
    data = {m: ("case", values[m]) for m in metrics}
    data.update(
        status=("case", status.astype(str)),
        error=("case", error.astype(str)),
        started=("case", started.astype(str)),
        finished=("case", finished.astype(str)),
        run_id=("case", run_id.astype(str)),
        elapsed_s=("case", elapsed),
    )
    ds = xr.Dataset(data, coords=coords)
    # Ids count from 0 (cases/case-000000.nc); a person reads case numbers, from 1.
    ds["case"].attrs["long_name"] = ("case id, from 0 as in the case files "
                                     "cases/case-NNNNNN.nc (case_number = case + 1)")
    ds = ds.assign_coords(case_number=("case", np.arange(n) + 1, {
        "long_name": "case number as the reports and tables print it, from 1"}))
    for name in names:
        if units.get(name):
            ds[name].attrs["units"] = units[name]
    for m in metrics:
        ds[m].attrs["units"] = meta.get("metric_units", {}).get(m, "")
        ds[m].attrs["better"] = meta.get("metric_better", {}).get(m, "lower")
    ds.attrs.update(
        study=study.name,
        description=study.description,
        hash=meta["hash"],
        objective=study.objective_metric.label,
        parameters=json.dumps([p.label for p in study.parameters]),
        store=str(store.path),
    )
    ds.attrs.update(_base_metadata(meta.get("base"), study))
    return ds
