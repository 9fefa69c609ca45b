"""The plant and the controller as python-control systems: a plant from a StateSpace (and
back), and the controller (filter + law (17)) that python-control's own interconnect and
feedback close into the loop of mt.simulate."""

import numpy as np
import pytest

import minimax_track as mt
from minimax_track.loop_statespace import closed_loop_matrices, controller_statespace
from minimax_track.statespace_io import plant_to_statespace

plant_from_statespace = mt.Plant.from_statespace
from support.designs import real_design, stand_in
from support.plants import small_plant

control = pytest.importorskip("control")

# control.forced_response and mt.simulate run the same recursion with the products summed
# in another order (interconnected matrices against the C++ controller's steps): rounding
# only, ~1e-15 of the signal scale per step, and the loop is stable so it does not grow
# (measured at most 2e-14 of the scale over 300 steps, in dhat). 1e-11 leaves a margin of 500.
LOOP_ATOL = 1e-11


def names(prefix, k):
    return [f"{prefix}[{i}]" for i in range(k)]


def system(seed=0, n=4, m=2, p=3, dt=0.05):
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((n, n))
    A *= 0.95 / max(abs(np.linalg.eigvals(A)))
    return control.ss(A, rng.standard_normal((n, m)), rng.standard_normal((p, n)), 0, dt,
                      states=[f"s{i}" for i in range(n)])


# ---- Plant.from_statespace -------------------------------------------------------------

def test_plant_from_statespace_defaults():
    sys_ = system()
    G = np.ones((4, 1))
    plant = plant_from_statespace(sys_, G=G)
    assert np.array_equal(plant.A, sys_.A) and np.array_equal(plant.B, sys_.B)
    assert np.array_equal(plant.C, sys_.C) and np.array_equal(plant.G, G)
    assert np.array_equal(plant.Cr, sys_.C)  # track every measured output
    assert np.array_equal(plant.H, np.zeros((3, 1))) and np.array_equal(plant.V, np.eye(3))
    assert plant.dt == 0.05 and plant.state_names == ["s0", "s1", "s2", "s3"]


def test_plant_from_statespace_given_disturbance_model():
    sys_ = system(1)
    plant = plant_from_statespace(sys_, G=sys_.B, Cr=[1.0, 0.0, 0.0, 0.0], H=0.1 * np.ones((3, 2)),
                                  V=np.ones((3, 1)), state_names=list("abcd"))
    assert plant.Cr.shape == (1, 4)  # a 1-D Cr is one row, as in python-control
    assert plant.nd == 2 and plant.nv == 1 and plant.state_names == list("abcd")


def test_plant_from_unspecified_sample_time():
    sys_ = control.ss(system().A, system().B, system().C, 0, True)
    assert plant_from_statespace(sys_, G=sys_.B).dt is None
    assert plant_from_statespace(sys_, G=sys_.B, dt=0.2).dt == 0.2


def test_plant_from_continuous_system_is_zero_order_hold():
    rng = np.random.default_rng(2)
    A, B, C = rng.standard_normal((3, 3)), rng.standard_normal((3, 1)), rng.standard_normal((2, 3))
    G = rng.standard_normal((3, 2))
    plant = plant_from_statespace(control.ss(A, B, C, 0), G=G, dt=0.1)
    # python-control's own ZOH of the system with u and d as inputs.
    ref = control.sample_system(control.ss(A, np.hstack([B, G]), C, 0), 0.1, method="zoh")
    np.testing.assert_allclose(plant.A, ref.A, rtol=1e-13, atol=1e-15)  # expm to rounding
    np.testing.assert_allclose(np.hstack([plant.B, plant.G]), ref.B, rtol=1e-13, atol=1e-15)
    assert np.array_equal(plant.C, C) and plant.dt == 0.1


@pytest.mark.parametrize("call, match", [
    (lambda s: plant_from_statespace(s), "G is required"),
    (lambda s: plant_from_statespace(control.ss(s.A, s.B, s.C, np.ones((3, 2)), 0.05), G=s.B),
     r"D is not zero \(max \|D_ij\| = 1\)"),
    (lambda s: plant_from_statespace(control.ss(s.A, s.B, s.C, 0), G=s.B), "needs dt="),
    (lambda s: plant_from_statespace(s, G=s.B, dt=0.1), "contradicts the system's dt = 0.05"),
    (lambda s: plant_from_statespace(s, G=np.ones((3, 1))), "G must have 4 rows"),
    (lambda s: plant_from_statespace(control.tf([1.0], [1.0, 0.5], 0.05), G=1.0),
     "state-space system .* TransferFunction"),
    (lambda s: plant_from_statespace(s, G=s.B, V=np.ones((2, 2))), "V must"),
])
def test_plant_from_statespace_refusals(call, match):
    with pytest.raises(mt.InputError, match=match):
        call(system())


# ---- Plant.to_statespace ---------------------------------------------------------------

def test_plant_round_trip():
    plant = small_plant(dt=0.01)
    sys_ = plant_to_statespace(plant)
    assert sys_.input_labels == names("u", plant.m) and sys_.output_labels == names("y", plant.p)
    assert sys_.state_labels == plant.state_names and sys_.dt == 0.01
    back = plant_from_statespace(sys_, G=plant.G, Cr=plant.Cr, H=plant.H, V=plant.V)
    for k in ("A", "B", "G", "Cr", "C", "H", "V"):
        assert np.array_equal(getattr(back, k), getattr(plant, k)), k
    assert back.dt == plant.dt and back.state_names == plant.state_names


def test_plant_statespace_all_signals_are_equation_1():
    plant = small_plant(seed=3, nv=5)
    sys_ = plant_to_statespace(plant, inputs=("u", "d", "w", "v"), outputs=("y", "yr"))
    assert sys_.dt is True
    rng = np.random.default_rng(3)
    x, u = rng.standard_normal(plant.n), rng.standard_normal(plant.m)
    d, w = rng.standard_normal(plant.nd), rng.standard_normal(plant.nd)
    v = rng.standard_normal(plant.nv)
    q = np.concatenate([u, d, w, v])
    np.testing.assert_allclose(sys_.A @ x + sys_.B @ q,
                               plant.A @ x + plant.B @ u + plant.G @ (d + w),
                               rtol=1e-14, atol=1e-14)
    out = sys_.C @ x + sys_.D @ q
    np.testing.assert_allclose(out, np.concatenate([plant.C @ x + plant.H @ (d + w) + plant.V @ v,
                                                    plant.Cr @ x]), rtol=1e-14, atol=1e-14)


def test_plant_statespace_refuses_unknown_groups():
    with pytest.raises(mt.InputError, match="inputs must be a non-empty sequence"):
        plant_to_statespace(small_plant(), inputs="u")
    with pytest.raises(mt.InputError, match="outputs must be a non-empty sequence"):
        plant_to_statespace(small_plant(), outputs=("e",))


# ---- Design.controller_statespace ------------------------------------------------------

def test_controller_statespace_signals():
    plant = small_plant(dt=0.02)
    des = real_design(plant)
    K = controller_statespace(des)
    p, r, m, na = plant.p, plant.r, plant.m, plant.n + plant.nd
    assert K.input_labels == names("y", p) + names("r_next", r) + names("r", r)
    assert K.output_labels == names("u", m) and K.state_labels == names("zp", na)
    assert K.dt == 0.02
    Ke = controller_statespace(des, estimates=True)
    assert Ke.output_labels == names("u", m) + names("xhat", plant.n) + names("dhat", plant.nd)
    Kp = controller_statespace(des, preview=2)
    assert Kp.input_labels[-2 * r:] == [f"r_ahead{j}[{i}]" for j in (1, 2) for i in range(r)]


def test_controller_statespace_of_a_stand_in_needs_the_plant():
    plant = small_plant()
    with pytest.raises(mt.InputError, match="needs the plant"):
        controller_statespace(stand_in(plant))
    assert controller_statespace(stand_in(plant), plant=plant).ninputs == plant.p + 2 * plant.r


def loop_signals(plant, N=300, seed=0, reference=True):
    rng = np.random.default_rng(seed)
    r = np.cumsum(rng.standard_normal((N + 1, plant.r)), axis=0) * reference
    return dict(r=r, d=rng.standard_normal((N, plant.nd)),
                w=0.1 * rng.standard_normal((N, plant.nd)),
                v=0.1 * rng.standard_normal((N, plant.nv)), x0=rng.standard_normal(plant.n),
                xhat0=rng.standard_normal(plant.n + plant.nd))


def close(got, want, name):
    assert got.shape == want.shape, name
    np.testing.assert_allclose(got, want, rtol=0, atol=LOOP_ATOL * (1 + np.abs(want).max()),
                               err_msg=name)


def test_interconnect_closes_the_loop_of_simulate():
    plant = small_plant(dt=0.01)
    des = real_design(plant)
    P = plant_to_statespace(plant, inputs=("u", "d", "w", "v"), outputs=("y", "yr"))
    K = controller_statespace(des, estimates=True)
    n, nd, m, p, r = plant.n, plant.nd, plant.m, plant.p, plant.r
    inputs = (names("r_next", r) + names("r", r) + names("d", nd) + names("w", nd)
              + names("v", plant.nv))
    outputs = names("yr", r) + names("u", m) + names("y", p) + names("xhat", n) + names("dhat", nd)
    # Signals with the same name are connected: y (plant -> controller), u (controller -> plant).
    loop = control.interconnect([P, K], inplist=inputs, outlist=outputs, inputs=inputs,
                                outputs=outputs)
    s = loop_signals(plant)
    N = s["d"].shape[0]
    sim = mt.simulate(plant, des, record_signals=True, **s)
    U = np.hstack([s["r"][1:], s["r"][:-1], s["d"], s["w"], s["v"]]).T
    resp = control.forced_response(loop, T=0.01 * np.arange(N), U=U,
                                   X0=np.concatenate([s["x0"], s["xhat0"]]))
    Y = resp.outputs.T
    cuts = np.cumsum([0, r, m, p, n, nd])
    for i, (name, want) in enumerate([("yr", sim.yr[:N]), ("u", sim.u), ("y", sim.y),
                                      ("xhat", sim.xhat), ("dhat", sim.dhat)]):
        close(Y[:, cuts[i]:cuts[i + 1]], want, name)
    close(resp.states[:n].T, sim.x[:N], "x")
    # The same loop as closed_loop_matrices: the same poles.
    got = np.linalg.eigvals(loop.A)
    want = np.linalg.eigvals(closed_loop_matrices(plant, des)[0])
    assert max(min(abs(z - want)) for z in got) < 1e-9


def test_feedback_closes_the_regulator_loop_of_simulate():
    # control.feedback with sign +1 (u is the controller's output): references zero, the
    # external input is [u-injection (zero); d; w; v], the output y.
    plant = small_plant(seed=2, dt=0.01)
    des = real_design(plant)
    m, p, nd, nv = plant.m, plant.p, plant.nd, plant.nv
    P = plant_to_statespace(plant, inputs=("u", "d", "w", "v"), outputs=("y",))
    Ky = controller_statespace(des)[:, :p]  # y -> u (the reference inputs unused)
    pad = control.ss([], [], [], np.vstack([np.eye(m), np.zeros((2 * nd + nv, m))]), 0.01)
    loop = control.feedback(P, pad * Ky, sign=1)
    s = loop_signals(plant, seed=5, reference=False)
    N = s["d"].shape[0]
    sim = mt.simulate(plant, des, record_signals=True, **s)
    U = np.hstack([np.zeros((N, m)), s["d"], s["w"], s["v"]]).T
    resp = control.forced_response(loop, T=0.01 * np.arange(N), U=U,
                                   X0=np.concatenate([s["x0"], s["xhat0"]]))
    close(resp.outputs.reshape(p, N).T, sim.y, "y")
    close(resp.states[:plant.n].T, sim.x[:N], "x")


def test_methods_on_plant_and_design():
    # The methods are the module functions (one implementation each).
    sys = system()
    p1 = mt.Plant.from_statespace(sys, G=sys.B)
    p2 = plant_from_statespace(sys, G=sys.B)
    for name in ("A", "B", "G", "Cr", "C", "H", "V"):
        np.testing.assert_array_equal(getattr(p1, name), getattr(p2, name))
    a, b = p1.to_statespace(), plant_to_statespace(p1)
    np.testing.assert_array_equal(a.A, b.A)
    assert a.input_labels == b.input_labels and a.output_labels == b.output_labels
    design = real_design(small_plant(seed=3))
    k1, k2 = design.controller_statespace(preview=2), controller_statespace(design, preview=2)
    for name in ("A", "B", "C", "D"):
        np.testing.assert_array_equal(getattr(k1, name), getattr(k2, name))
    assert k1.input_labels == k2.input_labels
