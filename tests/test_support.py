"""The test helpers' own checks: the stand-in design gives a stable loop with the
steady-state gains it claims (else the simulation tests prove nothing)."""

import numpy as np

from support.designs import augmented, stand_in
from support.plants import small_plant


def test_stand_in_loop_is_stable():
    # The stand-in must give a stable closed loop, or the other tests prove nothing:
    # separation, so eig(A - B Kx) and eig(Aa (I - L Ca)) must be inside the circle.
    plant = small_plant()
    des = stand_in(plant)
    Aa, Ca = augmented(plant)
    assert max(abs(np.linalg.eigvals(plant.A - plant.B @ des.Kx))) < 1
    assert max(abs(np.linalg.eigvals(Aa @ (np.eye(plant.n + plant.nd) - des.L @ Ca)))) < 1


def test_stand_in_steady_state_gain():
    # Kr, Kd solve the steady-state equations: Cr x_ss = r for constant r and d.
    plant = small_plant()
    des = stand_in(plant)
    n = plant.n
    rng = np.random.default_rng(5)
    r, d = rng.standard_normal(plant.r), rng.standard_normal(plant.nd)
    phi = plant.A - plant.B @ des.Kx
    x = np.linalg.solve(np.eye(n) - phi, plant.B @ (des.Kr @ r + des.Kd @ d) + plant.G @ d)
    np.testing.assert_allclose(plant.Cr @ x, r, atol=1e-12)


def test_background_cpp_build_can_be_stopped(monkeypatch, tmp_path):
    """stop() ends a running build's whole process group at once (pytest_unconfigure calls
    it, so that a session ended by -x or Ctrl-C leaves no compiler running behind it), and
    keeps the build folder (a failed configure would otherwise start it afresh)."""
    import time

    from support import cpp_build

    (tmp_path / "CMakeCache.txt").write_text("")
    monkeypatch.setattr(cpp_build, "BUILD", tmp_path)
    monkeypatch.setattr(cpp_build, "_configure_command",
                        lambda: ["sh", "-c", "sleep 60 & sleep 60; wait"])
    build = cpp_build.Build()
    deadline = time.monotonic() + 10
    while build._proc is None and time.monotonic() < deadline:
        time.sleep(0.01)
    started = time.monotonic()
    build.stop()
    assert time.monotonic() - started < 10  # not the 60 s of the commands
    assert build.returncode not in (None, 0)
    assert build._proc.poll() is not None
    assert (tmp_path / "CMakeCache.txt").exists()
