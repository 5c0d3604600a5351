"""Run result files: a JSON header plus raw little-endian float64 rows, appended while a run runs.

Layout
------
A result set ``run`` is two files side by side::

    run.json   header: format tag and version, column names, units, metadata, status
    run.f64    data: rows of ``len(columns)`` little-endian float64 values, row after row,
               no padding, no framing

The number of rows is ``size(run.f64) // (8 * n_columns)``; the data file holds nothing else,
so a reader needs only the header to interpret it. The writer buffers rows and appends them in
chunks (``chunk_rows``, and at every :meth:`ResultWriter.flush`); the header is written once
at the start (``status: "running"``) and replaced atomically (write to a temporary file, then
``os.replace``) at :meth:`ResultWriter.close` with the final status (``"complete"`` or
``"failed"``), the row count and any closing information (e.g. the time, film and reason of a
failure). A run that dies leaves a readable set: every flushed row is there, the header says
``"running"``, and a row cut off in the middle of a write is dropped by the reader with a
:class:`TruncatedResultWarning`. :meth:`ResultWriter.reopen` continues a set after a
checkpoint restart, dropping a partial row and the rows written after the checkpoint time.

Why not HDF5
------------
- No extra dependency: ``numpy`` and ``json`` are enough to write and read it, in any language
  (``numpy.fromfile(path, "<f8").reshape(-1, n)``; MATLAB ``fread(fid, [n, inf], 'double')``).
- Append-safe: appending bytes to a flat file cannot corrupt what was written before. An HDF5
  file that is open for writing when the process is killed can lose its whole B-tree and
  superblock state (the classic "file signature not found"), unless SWMR mode and a careful
  flush discipline are used; a crash costs at most the unflushed chunk here.
- Readable while the run is still going (the reader counts complete rows at that moment),
  which is what a progress monitor or an early look at a spectrogram needs.
What it gives up: compression and ragged or string columns. Run-up results are a fixed set
of float channels at a decimated rate (a few MB per run), so neither is missed; anything
that is not a float channel goes into the metadata.

Column naming convention (used by the run-up driver and by :mod:`.plots`)
--------------------------------------------------------------------------
Columns are free-form strings; the run-up driver writes, in SI units:

=========================  =======  =========================================================
column                     unit     meaning
=========================  =======  =========================================================
``t``                      s        simulation time (the time column; first column)
``omega``                  rad/s    rotor speed Omega(t)
``<station>.ux``, ``.uy``  m        lateral displacement of a rotor station (sensor), fixed
                                    frame, y up (gravity along -y)
``<station>.uz``           m        axial displacement (when the rotor has an axial DOF)
``<station>.phix``, .phiy  rad      tilts of the station about x and y
``<bushing>.ux``, ``.uy``  m        lateral displacement of a floating ring (bushing)
``<bushing>.omega``        rad/s    ring speed (full-floating ring)
``<film>.ex``, ``.ey``     m        journal centre relative to the bore of one film
``<film>.eps``             1        normalised eccentricity  e / C
``<film>.Fx``, ``.Fy``     N        film force on the inner body (journal / ring)
``<film>.Mx``, ``.My``     N m      film tilting moments on the inner body
``<film>.hmin``            m        minimum film thickness
``<film>.pmax``            Pa       peak pressure
``<film>.torque``          N m      friction torque on the inner body
``<thrust>.Fz``            N        axial force of a thrust film (on the runner)
=========================  =======  =========================================================

``<film>`` names a film, e.g. ``"cs.inner"`` (shaft-bushing) and ``"cs.outer"``
(bushing-housing) of the compressor-side floating-ring bearing ``"cs"``, or just ``"brg1"``
for a plain journal bearing.

Metadata keys the driver sets (all optional for the file format, read by :mod:`.plots`):
``model`` (str), ``bearing_model`` (level, e.g. ``"V4"``), ``cavitation`` (str),
``stations`` (list of station names), ``bushings`` (list), ``films`` (dict film name ->
``{"clearance": m, "bearing": name, "kind": "journal"|"squeeze"|"thrust", ...}``),
``sample_rate`` (Hz of the written rows), ``omega_max`` (rad/s, the run-up's end speed),
``omega_start`` (rad/s), ``run_up_time`` (s), ``unbalance`` (free form), ``exudyn_hydro`` version.
"""
from __future__ import annotations

import json
import os
import warnings
from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path
from types import MappingProxyType
from typing import Mapping

import numpy as np

FORMAT_TAG = "exudyn_hydro.results"
FORMAT_VERSION = 1
_DTYPE = np.dtype("<f8")
#: Rows buffered before the writer appends them to disk (512 rows x 40 columns = 160 kB); a
#: crash loses at most this many rows (plus whatever came after the last ``flush()``).
DEFAULT_CHUNK_ROWS = 512


class TruncatedResultWarning(UserWarning):
    """The data file ends in a partial row (the run died during a write); it was ignored."""


def result_paths(path) -> tuple[Path, Path]:
    """``(header, data)`` paths of a result set given as ``run``, ``run.json`` or ``run.f64``."""
    p = Path(path)
    if p.suffix in (".json", ".f64"):
        p = p.with_suffix("")
    return p.with_name(p.name + ".json"), p.with_name(p.name + ".f64")


def _jsonable(obj):
    """``json.dumps`` default: numpy scalars and arrays, paths, sets."""
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, (Path, os.PathLike)):
        return str(obj)
    if isinstance(obj, (set, frozenset, tuple)):
        return list(obj)
    raise TypeError(f"metadata value of type {type(obj).__name__} is not JSON-serialisable")


def _write_header_atomic(path: Path, header: dict) -> None:
    text = json.dumps(header, indent=1, default=_jsonable, allow_nan=True)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def _read_header(path: Path) -> dict:
    with open(path, encoding="utf-8") as f:
        header = json.load(f)
    if header.get("format") != FORMAT_TAG:
        raise ValueError(f"{path} is not an {FORMAT_TAG} header (format={header.get('format')!r})")
    if int(header.get("version", 0)) > FORMAT_VERSION:
        raise ValueError(f"{path}: format version {header['version']} is newer than this "
                         f"reader ({FORMAT_VERSION})")
    return header


class ResultWriter:
    """Append rows of float channels to a result set (``<path>.json`` + ``<path>.f64``).

    Parameters
    ----------
    path : str or Path
        The set's stem (``results/run``; a ``.json`` or ``.f64`` suffix is stripped).
    columns : sequence of str
        Unique column names (see the module docstring for the convention).
    units : sequence of str or mapping, optional
        One unit string per column (or a dict name -> unit; missing ones are ``""``).
    metadata : mapping, optional
        JSON-serialisable run description (numpy scalars and arrays are converted).
    time_column : str or None
        The column that holds time (default ``"t"``); ``None`` if there is none.
    chunk_rows : int
        Rows buffered in memory before they are appended to the data file.
    overwrite : bool
        Replace an existing set of the same name (default ``False``: an error).

    Rows are appended with :meth:`append` (one row, or a 2-D block of rows), written to disk
    every ``chunk_rows`` rows and at :meth:`flush`; :meth:`close` flushes and rewrites the header
    with the final status. Used as a context manager, an exception marks the set ``"failed"``
    with the exception text and re-raises. NaN and inf are stored as they are.
    """

    def __init__(self, path, columns, units=None, metadata=None, *, time_column="t",
                 chunk_rows=DEFAULT_CHUNK_ROWS, overwrite=False, _reopen=False):
        self.header_path, self.data_path = result_paths(path)
        cols = [str(c) for c in columns]
        if not cols:
            raise ValueError("columns must name at least one column")
        if len(set(cols)) != len(cols):
            dup = sorted({c for c in cols if cols.count(c) > 1})
            raise ValueError(f"column names must be unique, repeated: {dup}")
        if time_column is not None and time_column not in cols:
            raise ValueError(f"time_column {time_column!r} is not among the columns")
        if units is None:
            units = [""] * len(cols)
        elif isinstance(units, Mapping):
            unknown = set(units) - set(cols)
            if unknown:
                raise ValueError(f"units given for unknown columns: {sorted(unknown)}")
            units = [str(units.get(c, "")) for c in cols]
        else:
            units = [str(u) for u in units]
            if len(units) != len(cols):
                raise ValueError(f"{len(units)} units for {len(cols)} columns")
        if int(chunk_rows) < 1:
            raise ValueError(f"chunk_rows must be >= 1, got {chunk_rows!r}")
        self.columns = tuple(cols)
        self.units = tuple(units)
        self.metadata = dict(metadata or {})
        self.time_column = time_column
        self.chunk_rows = int(chunk_rows)
        self._buf: list[np.ndarray] = []
        self._n_buf = 0
        self._closed = False
        self._header = {
            "format": FORMAT_TAG, "version": FORMAT_VERSION, "dtype": "<f8",
            "columns": list(self.columns), "units": list(self.units),
            "time_column": time_column, "metadata": self.metadata,
            "created": datetime.now(timezone.utc).isoformat(timespec="seconds"),
            "status": "running", "n_rows": None, "info": {},
        }
        # fail now, not at close, if the metadata cannot be stored
        json.dumps(self.metadata, default=_jsonable, allow_nan=True)
        if _reopen:
            self.n_rows = self.data_path.stat().st_size // (_DTYPE.itemsize * len(cols))
            self._header["status"] = "running"
            self._f = open(self.data_path, "ab")
        else:
            if not overwrite and (self.header_path.exists() or self.data_path.exists()):
                raise FileExistsError(f"result set {self.header_path.with_suffix('')} exists "
                                      f"(pass overwrite=True or use ResultWriter.reopen)")
            self.header_path.parent.mkdir(parents=True, exist_ok=True)
            self._f = open(self.data_path, "wb")
            self.n_rows = 0
        _write_header_atomic(self.header_path, self._header)

    # ------------------------------------------------------------------ resume
    @classmethod
    def reopen(cls, path, keep_until=None, *, chunk_rows=DEFAULT_CHUNK_ROWS):
        """Continue an existing set (checkpoint restart): return a writer that appends to it.

        A partial last row is cut off. With ``keep_until`` (a time, in the units of the time
        column), the rows with time > ``keep_until`` are cut off too: they were written after
        the checkpoint the run restarts from and will be computed again. Columns, units and
        metadata are taken from the existing header; the status goes back to ``"running"``.
        """
        hpath, dpath = result_paths(path)
        header = _read_header(hpath)
        n_col = len(header["columns"])
        rowbytes = _DTYPE.itemsize * n_col
        size = dpath.stat().st_size
        n = size // rowbytes
        if keep_until is not None:
            tc = header.get("time_column")
            if tc is None:
                raise ValueError("keep_until needs a time column, the set has none")
            k = header["columns"].index(tc)
            t = np.memmap(dpath, dtype=_DTYPE, mode="r", shape=(n, n_col))[:, k] if n else []
            n = int(np.searchsorted(np.asarray(t), keep_until, side="right"))
        if n * rowbytes != size:
            with open(dpath, "r+b") as f:
                f.truncate(n * rowbytes)
        w = cls(path, header["columns"], header["units"], header.get("metadata"),
                time_column=header.get("time_column"), chunk_rows=chunk_rows, _reopen=True)
        w._header["created"] = header.get("created", w._header["created"])
        info = dict(header.get("info") or {})
        info.setdefault("reopened", []).append(
            {"at": datetime.now(timezone.utc).isoformat(timespec="seconds"), "rows_kept": n})
        w._header["info"] = info
        _write_header_atomic(w.header_path, w._header)
        return w

    # ------------------------------------------------------------------ writing
    def append(self, rows) -> None:
        """Append one row (length ``n_columns``) or a 2-D block ``(n, n_columns)`` of rows."""
        if self._closed:
            raise ValueError("append to a closed ResultWriter")
        a = np.asarray(rows, dtype=float)
        if a.ndim == 1:
            a = a[None, :]
        if a.ndim != 2 or a.shape[1] != len(self.columns):
            raise ValueError(f"rows must have {len(self.columns)} columns, got shape "
                             f"{np.shape(rows)}")
        self._buf.append(np.array(a, dtype=_DTYPE, copy=True, order="C"))
        self._n_buf += a.shape[0]
        if self._n_buf >= self.chunk_rows:
            self._write_buffer()

    def _write_buffer(self) -> None:
        if not self._buf:
            return
        block = self._buf[0] if len(self._buf) == 1 else np.concatenate(self._buf)
        self._f.write(block.tobytes())
        self._f.flush()          # hand the chunk to the OS: a killed process keeps it
        self.n_rows += block.shape[0]
        self._buf.clear()
        self._n_buf = 0

    def flush(self, fsync=False) -> None:
        """Write the buffered rows and flush the file (``fsync``: also to the disk)."""
        if self._closed:
            return
        self._write_buffer()
        self._f.flush()
        if fsync:
            os.fsync(self._f.fileno())

    def update_metadata(self, **items) -> None:
        """Add or replace metadata entries; written now (header rewrite) and at close."""
        json.dumps(items, default=_jsonable, allow_nan=True)
        self.metadata.update(items)
        _write_header_atomic(self.header_path, self._header)

    def close(self, status="complete", **info) -> None:
        """Flush, close the data file and write the final header.

        ``status`` is ``"complete"`` or ``"failed"``; keyword ``info`` (JSON-serialisable) is
        stored under ``info`` in the header, e.g. ``close("failed", time=0.12, film="cs.inner",
        reason="...")``.
        """
        if self._closed:
            return
        if status not in ("complete", "failed"):
            raise ValueError(f"status must be 'complete' or 'failed', got {status!r}")
        self._write_buffer()
        self._f.flush()
        os.fsync(self._f.fileno())
        self._f.close()
        self._closed = True
        self._header["status"] = status
        self._header["n_rows"] = int(self.n_rows)
        self._header["closed"] = datetime.now(timezone.utc).isoformat(timespec="seconds")
        self._header["info"].update(info)
        _write_header_atomic(self.header_path, self._header)

    @property
    def closed(self) -> bool:
        return self._closed

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb):
        if exc_type is None:
            self.close("complete")
        else:
            self.close("failed", error=f"{exc_type.__name__}: {exc}")
        return False

    def __repr__(self):
        return (f"ResultWriter({str(self.header_path.with_suffix(''))!r}, "
                f"{len(self.columns)} columns, {self.n_rows + self._n_buf} rows)")


@dataclass(frozen=True)
class RunResults:
    """Contents of a result set. Arrays are read-only views of one ``(n_rows, n_columns)`` block.

    ``time`` is the time column (``None`` if the set has none); ``columns`` maps each name
    to its array; ``units`` maps each name to its unit; ``status`` is ``"running"`` (still
    being written, or the run died), ``"complete"`` or ``"failed"``; ``info`` holds what the
    writer stored at close (e.g. a failure's time, film and reason).
    """

    time: np.ndarray | None
    columns: Mapping[str, np.ndarray]
    units: Mapping[str, str]
    metadata: Mapping
    status: str
    info: Mapping
    data: np.ndarray

    def __getitem__(self, name) -> np.ndarray:
        try:
            return self.columns[name]
        except KeyError:
            raise KeyError(f"no column {name!r}; columns are {list(self.columns)}") from None

    def __contains__(self, name) -> bool:
        return name in self.columns

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(self.columns)

    @property
    def n_rows(self) -> int:
        return self.data.shape[0]

    @property
    def complete(self) -> bool:
        return self.status == "complete"

    def with_prefix(self, prefix) -> dict[str, np.ndarray]:
        """Columns ``<prefix>.<name>`` as a dict keyed by ``<name>``."""
        p = prefix + "."
        return {k[len(p):]: v for k, v in self.columns.items() if k.startswith(p)}


class ResultReader:
    """Open a result set for reading; the header is read here, the rows by :meth:`read`.

    The set may still be written by a running simulation: :attr:`n_rows` counts the complete
    rows on disk at the moment of the call.
    """

    def __init__(self, path):
        self.header_path, self.data_path = result_paths(path)
        self.header = _read_header(self.header_path)
        self.columns = tuple(self.header["columns"])
        self.units = dict(zip(self.columns, self.header["units"]))
        self.metadata = self.header.get("metadata", {})
        self.time_column = self.header.get("time_column")
        self.status = self.header.get("status", "running")

    @property
    def n_rows(self) -> int:
        size = self.data_path.stat().st_size if self.data_path.exists() else 0
        return size // (_DTYPE.itemsize * len(self.columns))

    def read(self, start=0, stop=None) -> RunResults:
        """Read rows ``start:stop`` (all by default) into a :class:`RunResults`.

        A partial last row (a write cut off by a crash) is ignored with a
        :class:`TruncatedResultWarning`.
        """
        n_col = len(self.columns)
        rowbytes = _DTYPE.itemsize * n_col
        size = self.data_path.stat().st_size if self.data_path.exists() else 0
        n_full, rest = divmod(size, rowbytes)
        if rest:
            warnings.warn(f"{self.data_path}: the last {rest} bytes are a partial row "
                          f"(the run stopped during a write); {n_full} complete rows read",
                          TruncatedResultWarning, stacklevel=2)
        n_head = self.header.get("n_rows")
        if self.status != "running" and n_head is not None and n_head != n_full:
            warnings.warn(f"{self.data_path}: header says {n_head} rows, file holds {n_full}",
                          TruncatedResultWarning, stacklevel=2)
        i0, i1, _ = slice(start, stop).indices(n_full)
        i1 = max(i1, i0)
        with open(self.data_path, "rb") as f:
            f.seek(i0 * rowbytes)
            flat = np.fromfile(f, dtype=_DTYPE, count=(i1 - i0) * n_col)
        data = flat.reshape(i1 - i0, n_col).astype(float, copy=False)
        data.setflags(write=False)
        cols = {c: data[:, k] for k, c in enumerate(self.columns)}
        time = cols[self.time_column] if self.time_column else None
        return RunResults(time=time, columns=MappingProxyType(cols),
                          units=MappingProxyType(dict(self.units)),
                          metadata=MappingProxyType(dict(self.metadata)), status=self.status,
                          info=MappingProxyType(dict(self.header.get("info") or {})), data=data)


def read_results(path, start=0, stop=None) -> RunResults:
    """Read a result set (``run``, ``run.json`` or ``run.f64``); see :class:`ResultReader`."""
    return ResultReader(path).read(start, stop)
