"""The run-time BLAS (minimax_track.blas, cpp/.../linalg/blas.hpp): what build_info reports,
the same answers with and without it (to rounding), and clear errors for a library that
cannot serve."""

import ctypes.util
import os
import subprocess
import sys

import numpy as np
import pytest

import minimax_track as mt
from minimax_track import blas

HAVE_OPENBLAS = blas._scipy_openblas() is not None
needs_openblas = pytest.mark.skipif(not HAVE_OPENBLAS, reason="scipy-openblas32 not installed")


def test_build_info_names_compiler_eigen_simd_and_blas():
    info = mt.build_info()
    assert info["compiler"] and info["eigen"].startswith("3.")
    assert "SSE2" in info["simd"]  # the baseline x86-64 build (the wheel targets no more)
    assert set(info["blas"]) == {"loaded", "library", "core", "min_size"}
    assert info["kernels"] in ("avx2+fma", "baseline")


def _random_dare(n, seed):
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((n, n))
    A *= 1.05 / max(abs(np.linalg.eigvals(A)))
    return A, rng.standard_normal((n, max(1, n // 5))), np.eye(n), np.eye(max(1, n // 5))


@pytest.mark.skipif(mt.build_info()["kernels"] != "avx2+fma",
                    reason="this process runs the baseline kernels already")
def test_baseline_kernels_forced_by_the_environment_agree(tmp_path):
    # MINIMAX_TRACK_ISA=baseline (isa.hpp) runs Eigen's SSE2 products and solves instead of the
    # AVX2 + FMA kernels; the answers differ by rounding only: X to the equation's condition
    # times eps (these systems: condition < 1e3, so 1e-11 leaves a factor of ~50), gamma within
    # gamma_tol (each search stops at its own point within it).
    code = ("import sys, numpy as np, minimax_track as mt\n"
            "sys.path.insert(0, sys.argv[2])\n"
            "from test_blas import _random_dare\n"
            "from minimax_track.scenarios.quadrotor_spiral import design_quadrotor, paper_weights\n"
            "X = [mt.dare(*_random_dare(n, 3))[0] for n in (5, 14, 30, 60)]\n"
            "gamma = design_quadrotor(paper_weights()).gamma\n"
            "np.savez(sys.argv[1], *X, gamma=gamma, kernels=mt.build_info()['kernels'])\n")
    env = dict(os.environ, MINIMAX_TRACK_ISA="baseline")
    out = subprocess.run([sys.executable, "-c", code, str(tmp_path / "b.npz"),
                          os.path.dirname(__file__)], env=env, capture_output=True, text=True,
                         timeout=300)
    assert out.returncode == 0, out.stderr
    got = np.load(tmp_path / "b.npz")
    assert str(got["kernels"]) == "baseline"
    for i, n in enumerate((5, 14, 30, 60)):
        X = mt.dare(*_random_dare(n, 3))[0]
        assert np.linalg.norm(got[f"arr_{i}"] - X) <= 1e-11 * np.linalg.norm(X), n
    from minimax_track.scenarios.quadrotor_spiral import design_quadrotor, paper_weights
    D = design_quadrotor(paper_weights())
    assert abs(float(got["gamma"]) - D.gamma) <= 2 * 1e-6 * D.gamma  # gamma_tol, the default


@needs_openblas
def test_openblas_is_loaded_by_default_and_names_its_kernels():
    # the test session imported the package without MINIMAX_TRACK_BLAS (conftest sets none)
    if os.environ.get(blas.ENV, "auto") != "auto":
        pytest.skip(f"{blas.ENV} is set")
    b = mt.build_info()["blas"]
    assert b["loaded"] and "scipy_openblas" in b["library"] and b["core"]


@needs_openblas
def test_the_library_found_is_the_one_scipy_openblas32_names():
    # found without importing the package (blas._scipy_openblas); this imports it to compare
    import scipy_openblas32

    expected = os.path.join(scipy_openblas32.get_lib_dir(),
                            scipy_openblas32.get_library(fullname=True))
    assert os.path.samefile(blas._scipy_openblas(), expected)


def _stable(n, seed):
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((n, n))
    A *= 0.95 / max(abs(np.linalg.eigvals(A)))
    return A, rng.standard_normal((n, 3))


@needs_openblas
@pytest.mark.parametrize("n", [blas.MIN_SIZE - 1, blas.MIN_SIZE, 90])
def test_dare_with_and_without_openblas_agree(n, restore_blas):
    A, B = _stable(n, n)
    Q, R = np.eye(n), np.eye(3)
    mt.use_blas("eigen")
    eig = mt.solve_dare(A, B, Q, R, method="doubling")
    assert not mt.build_info()["blas"]["loaded"]
    mt.use_blas("auto")
    ob = mt.solve_dare(A, B, Q, R, method="doubling")
    assert mt.build_info()["blas"]["loaded"]
    # Another summation order moves X by about cond * eps relative; 1e-10 leaves room for a
    # condition of 1e5 (these equations: ~1e2-1e3, measured differences 1e-15 - 3e-14).
    rel = np.abs(eig.X - ob.X).max() / np.abs(eig.X).max()
    assert rel < 1e-10 and eig.condition < 1e5
    if n < blas.MIN_SIZE:  # below the threshold every kernel is Eigen's: the same bits
        assert rel == 0.0
    assert ob.stabilizing  # and verified by the core, which raises otherwise


@needs_openblas
def test_design_with_and_without_openblas_agree(restore_blas):
    # a 48-state random plant takes the BLAS path in the gamma search's Riccati solves and
    # in the certificates' Schur forms
    from conftest import default_weights
    from support.plants import random_plant

    plant = random_plant(3, n=48)
    w = default_weights(plant)
    tol = 1e-6
    mt.use_blas("eigen")
    d_eig = mt.design(plant, w, gamma_tol=tol)
    mt.use_blas("auto")
    d_ob = mt.design(plant, w, gamma_tol=tol)
    # Each gamma is verified feasible with an infeasible trial within tol * gamma below it,
    # so the two lie within about 2 tol of each other; the gains move with gamma (slope
    # O(1) here), so 1e-4 relative is ample and still catches a wrong kernel (O(1) errors).
    assert abs(d_eig.gamma - d_ob.gamma) <= 2.5 * tol * d_eig.gamma
    scale = np.abs(d_eig.Kx).max()
    assert np.abs(d_eig.Kx - d_ob.Kx).max() <= 1e-4 * scale


@needs_openblas
def test_complex_schur_users_with_and_without_openblas_agree(restore_blas):
    # zgees serves the H-infinity norm's frequency response and the mode analysis from
    # MIN_SIZE states on: the same norm and the same named mode with either library.
    n = 60
    A, B = _stable(n, 7)
    C = np.random.default_rng(8).standard_normal((2, n))
    A[0, :] = 0.0
    A[0, 0] = 1.0  # a mode at 1 along x0 ...
    B[0, :] = 0.0  # ... that B does not reach: dlqr names it, whichever kernels run
    results = {}
    for library in ("eigen", "auto"):
        mt.use_blas(library)
        stable = A.copy()
        stable[0, 0] = 0.5
        norm = mt.hinf_norm((stable, B, C, np.zeros((2, 3))), dt=True)
        with pytest.raises(mt.InputError, match="not stabilisable") as err:
            mt.dlqr(A, B, np.eye(n), np.eye(3))
        results[library] = norm, str(err.value)
    # The level-set iteration stops at rtol = 1e-8; either Schur form is exact to ~1e-14.
    assert results["eigen"][0] == pytest.approx(results["auto"][0], rel=1e-9)
    assert results["eigen"][1] == results["auto"][1] and "x0" in results["auto"][1]


@needs_openblas
def test_level_set_pencil_with_infinite_eigenvalues_agrees(restore_blas):
    # The H-infinity norm's level-set pencil goes to LAPACK's dggev from MIN_SIZE rows. A
    # singular A (pure delays: x_{k+1} = shifted x_k) makes the pencil singular in E, so QZ
    # returns infinite eigenvalues, which both libraries must skip alike.
    n = 12  # pencil 24 >= MIN_SIZE
    A = np.diag(np.full(n - 1, 0.9), -1)  # nilpotent-like chain: eigenvalues 0
    B = np.zeros((n, 2))
    B[0, 0], B[3, 1] = 1.0, 0.5
    C = np.random.default_rng(4).standard_normal((2, n))
    assert 2 * n >= blas.MIN_SIZE
    norms = {}
    for library in ("eigen", "auto"):
        mt.use_blas(library)
        norms[library] = mt.hinf_norm((A, B, C, np.zeros((2, 2))), dt=True)[0]
    # rtol = 1e-8 of the level-set iteration; both QZ variants are exact to ~1e-14.
    assert norms["eigen"] == pytest.approx(norms["auto"], rel=1e-9)
    assert norms["auto"] > 0.1


def test_a_library_that_cannot_serve_is_named_and_changes_nothing(restore_blas):
    before = mt.build_info()["blas"]
    with pytest.raises(mt.InputError, match="/nonexistent/libblas.so"):
        mt.use_blas("/nonexistent/libblas.so")
    libc = ctypes.util.find_library("c") or "libc.so.6"
    with pytest.raises(mt.InputError, match="no symbol dgemm_"):
        mt.use_blas(libc)
    with pytest.raises(mt.InputError, match="min_size"):
        mt.use_blas(libc, min_size=0)
    with pytest.raises(mt.InputError, match="min_size must be an int"):
        mt.use_blas("auto", min_size=40.5)
    assert mt.build_info()["blas"] == before


@pytest.mark.parametrize("value, loaded", [("eigen", False), ("/nonexistent/x.so", False)])
def test_environment_variable_at_import(value, loaded):
    code = ("import warnings, minimax_track as mt\n"
            "print(mt.build_info()['blas']['loaded'])\n")
    env = dict(os.environ, **{blas.ENV: value})
    out = subprocess.run([sys.executable, "-W", "always", "-c", code], env=env,
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == str(loaded)
    if value.startswith("/"):  # a library that cannot be loaded warns and keeps Eigen's kernels
        assert "RuntimeWarning" in out.stderr and "/nonexistent/x.so" in out.stderr
