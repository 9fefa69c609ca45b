"""Shared helpers for the tests: random plants that satisfy the paper's assumptions."""

import numpy as np
import pytest

import minimax_track as mt
from support.plants import random_dynamics, random_plant  # noqa: F401 (the tests import them from here)


def default_weights(plant, q2=10.0, rd=1.0):
    """Moderate weights for a random plant."""
    return mt.Weights(np.eye(plant.m), rd * np.eye(2 * plant.nd), q2 * np.eye(plant.r),
                      1e-2 * np.eye(plant.nd), 1e-3 * np.eye(plant.nv))


@pytest.fixture
def restore_blas():
    """The run-time BLAS as it was before the test (which may switch it)."""
    before = mt.build_info()["blas"]
    yield
    mt.use_blas(before["library"] or "eigen", min_size=before["min_size"] or mt.blas.MIN_SIZE)


@pytest.fixture
def plant():
    return random_plant(1)


@pytest.fixture
def weights(plant):
    return default_weights(plant)


@pytest.hookimpl(trylast=True)  # after -k, -m and --deselect have removed what they remove
def pytest_collection_modifyitems(session, config, items):
    """When the C++ unit tests are selected: start their build now, in the background, and
    run them last (tests/support/cpp_build.py), so that it compiles while the rest runs."""
    from support import cpp_build

    cpp = [item for item in items if item.path.name == "test_cpp_core.py"]
    if not cpp or not cpp_build.available():
        return
    items[:] = [item for item in items if item not in cpp] + cpp
    if len(items) > len(cpp):  # with other tests to run meanwhile
        reporter = config.pluginmanager.get_plugin("terminalreporter")
        if reporter is not None:
            reporter.write_line(f"[C++ tests] building {cpp_build.BUILD} in the background; "
                                "they run last")
        cpp_build.start()


def pytest_unconfigure(config):
    """A background build that no test waited for (-x, Ctrl-C) ends with the session."""
    from support import cpp_build

    cpp_build.stop()
