"""minimax_track: discrete-time minimax tracking control with joint state and disturbance
estimation (the six-step design of "Discrete time minimax tracking control with state and
disturbance estimation II"), with a C++ core.
"""

import os as _os

# Development builds: MINIMAX_TRACK_CORE_DIR names a CMake build directory holding _core.
if _os.environ.get("MINIMAX_TRACK_CORE_DIR"):
    __path__.insert(0, _os.environ["MINIMAX_TRACK_CORE_DIR"])

from .errors import DesignError, InfeasibleError, InputError, NumericalError  # noqa: E402
from .design import Design, Weights, design  # noqa: E402
from .plant import Plant  # noqa: E402
from .riccati import dare, dlqe, dlqe_filter, dlqr, solve_dare  # noqa: E402

__version__ = "0.1.0"

__all__ = [
    "Plant", "Weights", "Design", "design", "DesignError", "InputError", "NumericalError", "InfeasibleError",
    "dare", "solve_dare", "dlqr", "dlqe", "dlqe_filter",
]
