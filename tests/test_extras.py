"""A missing optional dependency gives one line naming the extra to install, never a
traceback chain: each lazy import of the package is tried with its module hidden (an entry
None in sys.modules, or a meta-path finder that refuses it, as an uninstalled package
behaves)."""

import subprocess
import sys
import textwrap

import numpy as np
import pytest

import minimax_track as mt
from minimax_track._extras import MissingExtraError, friendly_missing, require
from support.designs import stand_in
from support.plants import small_plant


def hide(monkeypatch, name):
    """Make ``import name`` (and its submodules) fail as if it were not installed."""
    for key in [k for k in sys.modules if k == name or k.startswith(name + ".")]:
        monkeypatch.setitem(sys.modules, key, None)
    monkeypatch.setitem(sys.modules, name, None)


class Refuse:
    """A meta-path finder that refuses one package, as a missing one is refused."""

    def __init__(self, name):
        self.name = name

    def find_spec(self, fullname, path=None, target=None):
        if fullname == self.name or fullname.startswith(self.name + "."):
            raise ModuleNotFoundError(f"No module named {fullname!r}", name=fullname)
        return None


def one_line(exc_info, text):
    """The error's whole message is ``text``, on one line, without a chained cause."""
    exc = exc_info.value
    assert str(exc) == text and "\n" not in str(exc)
    assert exc.__cause__ is None and exc.__suppress_context__
    assert friendly_missing(exc) == text


def test_require_returns_the_module():
    import json
    import os.path
    assert require("json", "plot") is json
    assert require("os.path", "plot") is os.path  # a dotted name: the submodule


def test_require_hidden_module(monkeypatch):
    hide(monkeypatch, "pandas")
    with pytest.raises(MissingExtraError) as info:
        require("pandas", what="my table")
    one_line(info, 'my table needs pandas: pip install "minimax_track[pandas]"')
    assert info.value.module == "pandas" and info.value.extra == "pandas"
    assert isinstance(info.value, ImportError)


def test_require_refused_by_a_finder(monkeypatch):
    for key in [k for k in sys.modules if k == "control" or k.startswith("control.")]:
        monkeypatch.delitem(sys.modules, key)
    monkeypatch.setattr(sys, "meta_path", [Refuse("control")] + sys.meta_path)
    with pytest.raises(ImportError) as info:
        require("control.matlab", what="X", otherwise="pass Y")
    one_line(info, 'X needs control: pip install "minimax_track[control]" (or pass Y)')


def test_to_pandas_without_pandas(monkeypatch):
    plant = small_plant()
    res = mt.simulate(plant, stand_in(plant), np.zeros((4, 2)))
    hide(monkeypatch, "pandas")
    with pytest.raises(ImportError) as info:
        res.to_pandas()
    one_line(info, 'SimulationResult.to_pandas needs pandas: pip install "minimax_track[pandas]"')


def test_plot_without_matplotlib(monkeypatch):
    plant = small_plant()
    res = mt.simulate(plant, stand_in(plant), np.zeros((4, 2)))
    hide(monkeypatch, "matplotlib")
    with pytest.raises(ImportError) as info:
        res.plot()
    one_line(info, 'SimulationResult.plot needs matplotlib: pip install "minimax_track[plot]"')


def test_scenario_figures_without_matplotlib(monkeypatch):
    from minimax_track.scenarios import plots
    hide(monkeypatch, "matplotlib")
    with pytest.raises(ImportError) as info:
        plots._figure(4, 3)
    one_line(info, 'plotting the quadrotor figures needs matplotlib: '
                   'pip install "minimax_track[plot]"')


def test_hinf_norm_of_a_control_object_without_control(monkeypatch):
    class LooksLikeControl:
        dt, ninputs, noutputs = 1.0, 1, 1

    hide(monkeypatch, "control")
    with pytest.raises(ImportError) as info:
        mt.hinf_norm(LooksLikeControl())
    one_line(info, 'hinf_norm of a python-control system needs control: '
                   'pip install "minimax_track[control]"')


def test_lqg_servo_without_control(monkeypatch):
    from minimax_track.scenarios.quadrotor_spiral.lqg_servo import design_lqg_servo
    hide(monkeypatch, "control")
    with pytest.raises(ImportError) as info:
        design_lqg_servo(small_plant(), None, np.zeros((6, 4)))
    one_line(info, 'lqg_servo needs control: pip install "minimax_track[control]"')


def test_dask_executor_without_distributed(monkeypatch):
    from minimax_track.study.executors import dask_client
    hide(monkeypatch, "distributed")
    with pytest.raises(ImportError) as info:
        dask_client("tcp://127.0.0.1:1")
    one_line(info, 'the dask executor needs distributed: pip install "minimax_track[study]"')


def test_study_import_without_pyarrow():
    """A fresh interpreter (the study's modules import pyarrow when they load)."""
    code = textwrap.dedent("""
        import sys
        sys.modules["pyarrow"] = None
        from minimax_track._extras import friendly_missing
        try:
            import minimax_track.study
        except ImportError as exc:
            print(friendly_missing(exc))
            print(exc.__cause__ is None and exc.__suppress_context__)
    """)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120, check=True).stdout.splitlines()
    assert out == ['minimax_track.study needs pyarrow: pip install "minimax_track[study]"',
                   "True"]


def test_friendly_missing_other_errors():
    raw = ModuleNotFoundError("No module named 'tqdm'", name="tqdm.auto")
    assert friendly_missing(raw) == 'tqdm is not installed: pip install "minimax_track[study]"'
    # not an optional dependency of the package, or not an import error: a bug to show
    assert friendly_missing(ModuleNotFoundError("x", name="numpyy")) is None
    assert friendly_missing(ModuleNotFoundError("x")) is None
    assert friendly_missing(ValueError("pandas")) is None
