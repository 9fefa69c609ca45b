"""The TOML format of a study file, written once: :mod:`.config` parses it and
``minimax-track study --help`` prints :data:`TEXT` (so this module imports nothing).
"""

TEXT = """\
A study file is TOML. Every table but [study] is optional; the points are
[fixed] x [grid] x [random]. Relative paths are from the study file's folder.

  [study]
  function = "quadrotor_study.py:point"  # point function: "file.py:name" or "package.module:name"
  out = "results.parquet"        # result directory (Parquet parts); without it nothing is saved
  workers = 2                    # local workers (default: all cores)
  executor = "threads"           # "threads" | "processes" | "serial"
  scheduler = "tcp://host:8786"  # run on this Dask scheduler instead (optional)
  flush_interval = 2.0           # most seconds a result waits before it is written
  retry_errors = false           # on resume, also rerun points that failed
  retries = 2                    # reruns of a point whose worker broke
  progress = true                # progress bar (default: on a terminal only)
  blas_threads = "auto"          # BLAS threads per local worker: "auto" (cores/workers), n, "none"

  [fixed]                        # passed unchanged to every point
  duration = 30.0

  [grid]                         # full factorial, the last axis fastest
  rd_scale = { start = 0.1, stop = 10.0, num = 5, log = true }  # geometric, ends included
  wind_scale = [0.0, 1.0, 2.0]                                   # explicit values
  seed = { start = 0, stop = 4, step = 1 }                        # Python range: 0..3

  [random]                       # n seeded random points
  n = 20
  seed = 1
  [random.params]
  q = { loguniform = [0.1, 10.0] }   # also uniform = [lo, hi], normal = [mean, std],
  k = { integers = [1, 5] }          # integers = [lo, hi] (inclusive), choice = [...]

Integers and floats are different values (1 and 1.0 are different points).
A rerun of the same file resumes: points with a stored row are not run again."""
