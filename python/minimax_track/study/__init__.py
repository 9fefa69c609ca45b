"""Parameter studies: a point function over a grid or random sample of named parameters,
run on local threads / processes or a Dask cluster, results in Parquet, resumable.

Example::

    from minimax_track.study import Grid, LogUniform, RandomSample, run_study, design_row

    def point(rd_scale, seed):
        d = mt.design(plant, weights.scaled(Rd=rd_scale))
        res = simulate(plant, d, r, w=noise, seed=seed)
        return {**design_row(d), **metrics_row(res)}

    df = run_study(point, Grid(rd_scale=[0.1, 1, 10]) * Grid(seed=range(5)),
                   out="rd_study.parquet")

From the command line: ``minimax-track study study.toml`` (format in
:mod:`minimax_track.study.config`). Needs the ``study`` extra (pandas, pyarrow, tqdm; dask
and distributed for clusters).
"""

from .function import FunctionRef
from .rows import KEY_CHECKS, design_row, evaluate, flatten, metrics_row
from .runner import Study, run_study
from .space import (Choice, Distribution, Fixed, Grid, Integers, LogUniform, Normal, Points,
                    RandomSample, Space, Uniform, canonical, point_id)
from .store import ResultStore, read_results

__all__ = [
    "Study", "run_study", "read_results", "ResultStore", "FunctionRef",
    "Space", "Grid", "RandomSample", "Points", "Fixed", "Distribution", "Uniform", "LogUniform",
    "Normal", "Integers", "Choice", "point_id", "canonical",
    "design_row", "metrics_row", "flatten", "evaluate", "KEY_CHECKS",
]
