"""Results of a study on disk: a directory of Parquet parts, written as results arrive.

Layout of ``<out>/``::

    _study.json                     what the study is (function, parameter names), informative
    part-<time_ns>-<pid>-<n>.parquet  rows, one file per flush; written to a hidden temporary
                                    file and renamed, so a killed writer never leaves half a part

Reading concatenates the parts and keeps one row per ``point_id`` (the newest part wins), so
parts may overlap (a compaction killed halfway, a point run twice after a worker died): the
point function is deterministic, and any copy is the answer. :meth:`ResultStore.compact`
merges the parts into one (at the end of a run) so that a directory with a single file is
also readable by ``pandas.read_parquet(out)``.
"""

import json
import os
import time
import uuid

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from ..errors import InputError
from .rows import tidy

_PREFIX = "part-"


def _concat(tables):
    try:  # pyarrow >= 14: unify missing / null-typed columns and int vs float
        return pa.concat_tables(tables, promote_options="permissive")
    except TypeError:  # older pyarrow
        return pa.concat_tables(tables, promote=True)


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
        tmp = os.path.join(self.path, ".tmp-_study.json")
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

    def _table(self, parts):
        tables = []
        for p in parts:
            if p in self._written:
                tables.append(self._written[p])
                continue
            try:
                tables.append(pq.read_table(p))
            except FileNotFoundError:  # removed by a concurrent compaction
                continue
        return _concat(tables) if tables else None

    def read(self):
        """All stored rows, one per ``point_id`` (newest kept), as a DataFrame with the
        columns in the order of :func:`~minimax_track.study.rows.tidy`."""
        table = self._table(self.parts())
        if table is None:
            return pd.DataFrame({"point_id": pd.Series([], dtype=object)})
        df = table.to_pandas()
        df = df.drop_duplicates("point_id", keep="last").reset_index(drop=True)
        return tidy(df, (self.read_meta() or {}).get("parameters", []))

    def done_ids(self, include_errors=True):
        """Ids of the stored points (only ``status == "ok"`` ones unless include_errors)."""
        parts = self.parts()
        if not parts:
            return set()
        cols = ["point_id", "status"]
        tables = []
        for p in parts:
            try:
                tables.append(pq.read_table(p, columns=cols))
            except FileNotFoundError:
                continue
        if not tables:
            return set()
        df = _concat(tables).to_pandas().drop_duplicates("point_id", keep="last")
        if not include_errors:
            df = df[df["status"] == "ok"]
        return set(df["point_id"])

    # -- maintenance -----------------------------------------------------------------------

    def compact(self):
        """Merge every part into one (written before the old ones are removed, so a kill
        at any moment loses nothing). Also removes stale temporary files."""
        now = time.time()
        for f in os.listdir(self.path):
            full = os.path.join(self.path, f)
            if f.startswith(".tmp-") and now - os.path.getmtime(full) > 60:
                os.remove(full)
        parts = self.parts()
        if len(parts) <= 1:
            return
        df = self.read()
        self._write_frame(df)
        for p in parts:
            self._written.pop(p, None)
            try:
                os.remove(p)
            except FileNotFoundError:
                pass

    def _write_frame(self, df):
        return self._write_table(pa.Table.from_pandas(df, preserve_index=False))

    def _write_table(self, table):
        self._seq += 1
        name = f"{_PREFIX}{time.time_ns():020d}-{self._tag}-{self._seq:06d}.parquet"
        final = os.path.join(self.path, name)
        tmp = os.path.join(self.path, f".tmp-{name}")
        pq.write_table(table, tmp)
        os.replace(tmp, final)  # atomic: a reader sees the whole part or nothing
        self._written[final] = table
        return final


def read_results(path):
    """The stored rows of a study directory, one per point, as a DataFrame."""
    if not os.path.isdir(path):
        raise InputError(f"no study results at {os.fspath(path)!r}")
    return ResultStore(path).read()
