"""Results of a study on disk: a directory of Parquet parts, written as results arrive.

Layout of ``<out>/``::

    _study.json                     what the study is (function, parameter names), informative
    part-<time_ns>-<pid>-<n>.parquet  rows, one file per flush; written to a hidden temporary
                                    file and renamed, so a killed writer never leaves half a part

Reading concatenates the parts and keeps one row per ``point_id`` (the newest part wins), so
parts may overlap (a compaction killed halfway, a point run twice after a worker died): the
point function is deterministic, and any copy is the answer. :meth:`ResultStore.compact`
merges the parts into one, at the start of a resumed run (reading costs about a millisecond
per part whatever its size, so a directory of many small parts made every resume slow) and
at the end of a run (a directory with a single file is also readable by
``pandas.read_parquet(out)``).
"""

import json
import os
import time
import uuid

from .._extras import require
from ..errors import InputError
from .rows import tidy, tidy_order

pd = require("pandas", "study", "minimax_track.study")
pa = require("pyarrow", "study", "minimax_track.study")
pq = require("pyarrow.parquet", "study", "minimax_track.study")

_PREFIX = "part-"
_TMP_PREFIX = ".tmp-"
#: Age in seconds past which a temporary file is taken as left by a killed writer (a live
#: one renames its file within the time of one write).
STALE_TMP_S = 60.0


def _concat(tables):
    try:  # pyarrow >= 14: unify missing / null-typed columns and int vs float
        return pa.concat_tables(tables, promote_options="permissive")
    except TypeError:  # older pyarrow
        return pa.concat_tables(tables, promote=True)


def _fsync(path):
    """Flush a file's (or on POSIX a directory's) data and metadata to the disk."""
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:  # a directory cannot be opened on Windows (nor needs syncing)
        return
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _read_part(path, columns=None):
    """One part as an Arrow table, or None when it has gone (a concurrent compaction)."""
    try:
        # ParquetFile, not read_table: half the time per small file (no dataset discovery)
        with pq.ParquetFile(path) as part:
            return part.read(columns=columns, use_threads=False)
    except FileNotFoundError:
        return None


def _latest_per_point(table):
    """The rows of ``table`` with the last row of each ``point_id`` kept (in its order)."""
    dup = table.column("point_id").to_pandas().duplicated(keep="last").to_numpy()
    return table.filter(pa.array(~dup)) if dup.any() else table


class ResultStore:
    """A study's result directory (created when missing).

    Parameters
    ----------
    path : str or os.PathLike
        The directory (a name like ``study.parquet`` is fine: it is a directory).
    """

    def __init__(self, path):
        self.path = os.fspath(path)
        if os.path.exists(self.path) and not os.path.isdir(self.path):
            raise InputError(f"study output {self.path!r} exists and is not a directory")
        os.makedirs(self.path, exist_ok=True)
        self._seq = 0
        self._tag = f"{os.getpid()}-{uuid.uuid4().hex[:6]}"
        # Parts this store wrote, kept in memory: reading them back from disk costs a
        # Parquet metadata parse per part (about 1 ms), which dominated short points.
        self._written = {}

    # -- writing ---------------------------------------------------------------------------

    def write(self, rows):
        """Write ``rows`` (list of flat dicts) as one new part; returns its path or None."""
        if not rows:
            return None
        # straight to Arrow (5x cheaper than through pandas); columns = union of the keys
        names = list(dict.fromkeys(k for r in rows for k in r))
        return self._write_table(pa.table({k: [r.get(k) for r in rows] for k in names}))

    def write_meta(self, meta):
        """Write ``study.json`` (informative: what produced these rows)."""
        tmp = os.path.join(self.path, f"{_TMP_PREFIX}_study.json")
        with open(tmp, "w") as fh:
            json.dump(meta, fh, indent=1, sort_keys=True, default=str)
        os.replace(tmp, os.path.join(self.path, "_study.json"))

    def read_meta(self):
        try:
            with open(os.path.join(self.path, "_study.json")) as fh:
                return json.load(fh)
        except (FileNotFoundError, json.JSONDecodeError):
            return None

    # -- reading ---------------------------------------------------------------------------

    def parts(self):
        """Part files, oldest first."""
        return sorted(os.path.join(self.path, f) for f in os.listdir(self.path)
                      if f.startswith(_PREFIX) and f.endswith(".parquet"))

    def _table(self, parts, columns=None):
        """The rows of ``parts``, one per ``point_id`` (the last kept), or None."""
        tables = []
        for p in parts:
            table = self._written.get(p)
            if table is None:
                table = _read_part(p, columns)
            elif columns is not None:
                table = table.select(columns)
            if table is not None:
                tables.append(table)
        return _latest_per_point(_concat(tables)) if tables else None

    def _parameters(self):
        return (self.read_meta() or {}).get("parameters", [])

    def read(self):
        """All stored rows, one per ``point_id`` (newest kept), as a DataFrame with the
        columns in the order of :func:`~minimax_track.study.rows.tidy`."""
        table = self._table(self.parts())
        if table is None:
            return pd.DataFrame({"point_id": pd.Series([], dtype=object)})
        return tidy(table.to_pandas(), self._parameters())

    def done_ids(self, include_errors=True):
        """Ids of the stored points (only ``status == "ok"`` ones unless include_errors)."""
        table = self._table(self.parts(), columns=["point_id", "status"])
        if table is None:
            return set()
        df = table.to_pandas()
        if not include_errors:
            df = df[df["status"] == "ok"]
        return set(df["point_id"])

    # -- maintenance -----------------------------------------------------------------------

    def compact(self):
        """Merge every part into one, one row per ``point_id``; also remove stale
        temporary files.

        Crash-safe: the merged part is complete on disk (temporary file, then rename)
        before the old parts are removed, and a kill in between leaves parts that overlap,
        which reading tolerates. Parts written meanwhile by another process are not
        touched.

        Returns
        -------
        int
            The number of parts merged (0 when there were fewer than two).
        """
        self._remove_stale_tmp()
        parts = self.parts()
        if len(parts) <= 1:
            return 0
        table = self._table(parts)
        # kept in Arrow: a pandas round trip would turn integer columns with gaps to float;
        # durable, because the parts it replaces are removed next
        self._write_table(table.select(tidy_order(table.column_names, self._parameters())),
                          durable=True)
        for p in parts:
            self._written.pop(p, None)
            try:
                os.remove(p)
            except FileNotFoundError:  # removed by a concurrent compaction
                pass
        return len(parts)

    def _remove_stale_tmp(self):
        now = time.time()
        for f in os.listdir(self.path):
            full = os.path.join(self.path, f)
            try:
                if f.startswith(_TMP_PREFIX) and now - os.path.getmtime(full) > STALE_TMP_S:
                    os.remove(full)
            except FileNotFoundError:  # renamed or removed by its writer meanwhile
                pass

    def _write_table(self, table, durable=False):
        """Write ``table`` as a new part (temporary file, then rename) and return its path.

        ``durable`` also syncs the file and the directory to the disk, so that the part
        survives a power cut once this returns (not only a kill of the process)."""
        self._seq += 1
        name = f"{_PREFIX}{time.time_ns():020d}-{self._tag}-{self._seq:06d}.parquet"
        final = os.path.join(self.path, name)
        tmp = os.path.join(self.path, f"{_TMP_PREFIX}{name}")
        pq.write_table(table, tmp)
        if durable:
            _fsync(tmp)
        os.replace(tmp, final)  # atomic: a reader sees the whole part or nothing
        if durable:
            _fsync(self.path)
        self._written[final] = table
        return final


def read_results(path):
    """The stored rows of a study directory, one per point, as a DataFrame."""
    if not os.path.isdir(path):
        raise InputError(f"no study results at {os.fspath(path)!r}")
    return ResultStore(path).read()
