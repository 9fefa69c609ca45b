"""minimax_track: discrete-time minimax tracking control with joint state and disturbance
estimation (the six-step design of "Discrete time minimax tracking control with state and
disturbance estimation II"), with a C++ core.

Where things are (Python side; each module converts and checks its inputs with
:mod:`._convert` and hands the work to the C++ core ``_core``):

* the design: :mod:`.plant` (equation (1)), :mod:`.synthesis` (``Weights``, ``design`` ->
  ``Design``, the six steps run in C++), :mod:`.controller` (the runtime controller,
  ``design.controller()``);
* Riccati and LQ tools: :mod:`.riccati` (``dare``, ``dlqr``, ``dlqe``), :mod:`.pole_placement`;
* simulation: :mod:`.simulation` (one run), :mod:`.montecarlo` (many, on C++ threads), both
  on the inputs of :mod:`.sim_inputs`; :mod:`.metrics`; :mod:`.loop_statespace` (the loop as
  an LTI system, for python-control); :mod:`.signals` (references, noise, earth frame);
* analysis: :mod:`.norms` (``hinf_norm``, ``sigma_max_response``);
* :mod:`.blas` (the run-time BLAS of the large products, ``build_info``);
* :mod:`.errors`; :mod:`.models` (the quadrotor), :mod:`.scenarios` (Section V),
  :mod:`.study` (parameter studies), :mod:`.cli` (``minimax-track``).
"""

import os as _os

# Development builds: MINIMAX_TRACK_CORE_DIR names a CMake build directory holding _core.
if _os.environ.get("MINIMAX_TRACK_CORE_DIR"):
    __path__.insert(0, _os.environ["MINIMAX_TRACK_CORE_DIR"])

from .errors import (DesignError, IllConditionedWarning, IndefiniteCostWarning,  # noqa: E402
                     InfeasibleError, InputError, NumericalError, UnboundedWarning)
from . import signals  # noqa: E402
from .blas import build_info, use_blas  # noqa: E402
from .bounds import (LoopPeakGains, PaperBounds, decay_bound, error_bound,  # noqa: E402
                     loop_peak_gains, paper_bounds, peak_gain, ramp_error)
from .controller import Controller  # noqa: E402
from .synthesis import Design, Weights, design  # noqa: E402
from .loop_statespace import closed_loop_statespace, controller_statespace  # noqa: E402
from .metrics import Metrics, tracking_metrics  # noqa: E402
from .montecarlo import MonteCarloResult, monte_carlo  # noqa: E402
from .norms import hinf_norm, sigma_max_response  # noqa: E402
from .pole_placement import place  # noqa: E402
from .preview import PreviewGains, preview_gains, preview_reach  # noqa: E402
from .plant import Plant  # noqa: E402
from .riccati import dare, dlqe, dlqe_filter, dlqr, solve_dare  # noqa: E402
from .signals import EarthFrame, GaussianNoise, UniformNoise, realisation_seed  # noqa: E402
from .simulation import SimulationResult, buffer_pool_bytes, release_buffers, simulate  # noqa: E402
from .worst_case import LoopNorms, WorstCase, loop_norms, worst_case_disturbance  # noqa: E402

__version__ = "0.1.0"

__all__ = [
    # the design of the paper: plant (1), weights, the six steps, the runtime controller
    # (``design.controller()``)
    "Plant", "Weights", "design", "Design", "Controller",
    # Riccati and LQ tools (python-control's conventions)
    "dare", "solve_dare", "dlqr", "dlqe", "dlqe_filter", "place",
    # simulation of the closed loop, its metrics, and the loop as an LTI system
    "simulate", "SimulationResult", "monte_carlo", "MonteCarloResult",
    "tracking_metrics", "Metrics", "release_buffers", "buffer_pool_bytes",
    "closed_loop_statespace", "controller_statespace",
    # preview tracking: the optimal law when the reference is known ahead (ERRATA E9)
    "preview_gains", "preview_reach", "PreviewGains",
    # analysis: the H-infinity norm and singular-value response of a discrete-time system;
    # the guarantees of a design (the real loop's norms, the worst-case disturbance)
    "hinf_norm", "sigma_max_response", "loop_norms", "LoopNorms", "worst_case_disturbance",
    "WorstCase",
    # the paper's l_inf bounds as numbers: exact peak-to-peak gains, error bounds, (21)/(23)
    "peak_gain", "decay_bound", "loop_peak_gains", "LoopPeakGains", "error_bound", "ramp_error",
    "paper_bounds", "PaperBounds",
    # signals: references, disturbances, noise sources, the earth frame
    "signals", "GaussianNoise", "UniformNoise", "EarthFrame", "realisation_seed",
    # the build and its kernels: the run-time BLAS of the large products
    "build_info", "use_blas",
    # errors and warnings
    "DesignError", "InputError", "NumericalError", "InfeasibleError", "IllConditionedWarning",
    "UnboundedWarning", "IndefiniteCostWarning",
]

from .blas import _load_at_import as _load_blas  # noqa: E402

_load_blas()  # MINIMAX_TRACK_BLAS (default: scipy-openblas32's OpenBLAS when installed)
