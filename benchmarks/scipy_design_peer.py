"""The paper's six-step design written plainly with numpy/scipy: the peer of bench_design.py.

Not part of the package. It follows ERRATA's one-page method and mt.design's gamma search
(same bracket, same four feasibility conditions, same 1e-6 relative tolerance), so that
both do the same work and find the same gamma:

1. K1 by LQR on (A, B) with Q1 = I, R1 = I (scipy.linalg.solve_discrete_are), phi = A - B K1.
2. The augmented Kalman filter on [x; d] designed on A (ERRATA E8). On the quadrotor the
   augmented pair has undetectable modes at 1 (E11) and scipy's solver fails on the
   filter equation ("Failed to find a finite solution", ERRATA N2). So the peer does what
   a plain implementation would: it iterates the filter Riccati recursion
   ``P+ = Aa (P - Lf Ca P) Aa' + Qp``, ``Lf = P Ca' (Ca P Ca' + RN)^-1``, from P = Qp until
   the gain's relative change over one step is below ``filter_step_tol`` (default 1e-12,
   about 600 steps on the quadrotor; 1e-12 per step leaves the gain within ~1e-10 of
   its limit, the accuracy of mt's doubling with its 1e-10 tolerance). When scipy's
   solver succeeds (a detectable filter) that is used instead.
3. B+ = pinv(B), M3 = I - B B+.
4. F = Cr (I - phi)^-1 B, F+ = pinv(F).
5. gamma search: at each gamma, scipy.linalg.solve_discrete_are on (phi, [B, Bd], Q,
   blkdiag(Ru, -gamma^2 Rd)), then the four conditions of mt's search, in its order:
   (1) the solver succeeded and rho((I + M P)^-1 phi) < 1, (2) P >= 0
   (lambda_min / |lambda|_max >= -1e-9), (3) gamma^2 Rd - Bd' P Bd > 0
   (lambda_min / (gamma^2 ||Rd||_F) > 1e-12), (4) rho(phi - B Kx2) < 1. The bracket
   starts at 1.01 sqrt(lambda_max(Rd^-1/2 Bd' P_lqr Bd Rd^-1/2)) (P_lqr the MDARE without
   the disturbance player) and grows by 4 until feasible, then bisects to 1e-6 relative.
   Then M2, T, Z [S1; S2] = [Q Hr; 0], Kx2, KS1, KS2.
6. Kx, Kr, Kd of the final law (17).

No input validation, no mode analysis and no final verification: mt.design does those
and the peer does not, which favours the peer.
"""

import types

import numpy as np
import scipy.linalg as sl


def lqr(A, B, Q, R):
    """Step 1: K of u = -K x by scipy's DARE."""
    X = sl.solve_discrete_are(A, B, Q, R)
    return np.linalg.solve(R + B.T @ X @ B, B.T @ X @ A)


def filter_gain(Aa, Ca, Qp, RN, step_tol=1e-12, max_steps=100000):
    """Step 2: current-estimate filter gain Lf (na, p) and the number of Riccati steps.

    scipy's DARE when it works; otherwise the Riccati recursion to a settled gain.
    """
    try:
        P = sl.solve_discrete_are(Aa.T, Ca.T, Qp, RN)
        return np.linalg.solve(Ca @ P @ Ca.T + RN, Ca @ P).T, 0
    except (np.linalg.LinAlgError, ValueError):
        pass
    P, L = Qp.copy(), None
    for k in range(max_steps):
        Ln = np.linalg.solve(Ca @ P @ Ca.T + RN, Ca @ P).T
        if L is not None and np.linalg.norm(Ln - L) <= step_tol * np.linalg.norm(Ln):
            return Ln, k
        L = Ln
        P = Aa @ (P - L @ (Ca @ P)) @ Aa.T + Qp
        P = 0.5 * (P + P.T)
    raise np.linalg.LinAlgError(f"filter gain did not settle in {max_steps} Riccati steps")


def spectral_radius(X):
    return float(np.max(np.abs(np.linalg.eigvals(X))))


def minimax_M(B, Bd, Ru, Rd, gamma):
    M = B @ np.linalg.solve(Ru, B.T) - Bd @ np.linalg.solve(Rd, Bd.T) / gamma ** 2
    return 0.5 * (M + M.T)


def evaluate_gamma(phi, B, Bd, Q, Ru, Rd, gamma):
    """The four feasibility conditions; returns (feasible, failed, P, Kx2, M)."""
    n = phi.shape[0]
    Bbar = np.hstack([B, Bd])
    Rbar = sl.block_diag(Ru, -gamma ** 2 * Rd)
    try:
        P = sl.solve_discrete_are(phi, Bbar, Q, Rbar)
    except (np.linalg.LinAlgError, ValueError):
        return False, "mdare", None, None, None
    M = minimax_M(B, Bd, Ru, Rd, gamma)
    W = np.eye(n) + M @ P
    if not spectral_radius(np.linalg.solve(W, phi)) < 1.0:
        return False, "mdare", None, None, None
    ev = np.linalg.eigvalsh(0.5 * (P + P.T))
    if ev[0] / max(np.max(np.abs(ev)), 1e-300) < -1e-9:
        return False, "P_psd", None, None, None
    Hd = gamma ** 2 * Rd - Bd.T @ P @ Bd
    hmin = np.linalg.eigvalsh(0.5 * (Hd + Hd.T))[0] / (gamma ** 2 * np.linalg.norm(Rd))
    if not hmin > 1e-12:
        return False, "hessian", None, None, None
    Kx2 = np.linalg.solve(Ru, B.T @ P @ np.linalg.solve(W, phi))
    if not spectral_radius(phi - B @ Kx2) < 1.0:
        return False, "phi2_stable", None, None, None
    return True, "", P, Kx2, M


def search_gamma(phi, B, Bd, Q, Ru, Rd, tol=1e-6, gamma_min=1e-8, gamma_max=1e8):
    """Smallest feasible gamma to relative tol, with mt's bracketing; returns (gamma, P, Kx2, M, log)."""
    best = dict(gamma=0.0)
    log = []

    def trial(g):
        ok, failed, P, K, M = evaluate_gamma(phi, B, Bd, Q, Ru, Rd, g)
        log.append((g, ok, failed))
        if ok and (best["gamma"] == 0.0 or g < best["gamma"]):
            best.update(gamma=g, P=P, Kx2=K, M=M)
        return ok

    g0 = 1.0
    try:
        Pl = sl.solve_discrete_are(phi, B, Q, Ru)
        Ld = np.linalg.cholesky(Rd)
        Hb = np.linalg.solve(Ld, np.linalg.solve(Ld, Bd.T @ Pl @ Bd).T)
        lam = np.max(np.linalg.eigvalsh(0.5 * (Hb + Hb.T)))
        if lam > 0 and np.isfinite(lam):
            g0 = np.sqrt(lam)
    except np.linalg.LinAlgError:
        pass
    g0 = min(max(g0, gamma_min), gamma_max)
    hi, lo = 1.01 * g0, 0.0
    while not trial(hi):
        lo = hi
        if hi >= gamma_max:
            raise ValueError(f"no feasible gamma up to {gamma_max}")
        hi = min(4.0 * hi, gamma_max)
    if lo == 0.0:
        lo = hi
        while lo > gamma_min:
            lo = max(lo / 4.0, gamma_min)
            if not trial(lo):
                break
            hi = lo
        if log[-1][1]:
            return best["gamma"], best["P"], best["Kx2"], best["M"], log
    for _ in range(200):
        if hi - lo <= tol * hi:
            break
        mid = 0.5 * (lo + hi)
        if trial(mid):
            hi = mid
        else:
            lo = mid
    return best["gamma"], best["P"], best["Kx2"], best["M"], log


def design(A, B, G, Cr, C, H, V, Ru, Rd, Q2, Qw, Qv, gamma_tol=1e-6, filter_step_tol=1e-12,
           gamma=None):
    """The six steps; returns a namespace with the Design's names (gamma, K1, phi, L, Kx, ...).

    ``gamma`` given: no search, the design at that gamma (it must be feasible)."""
    n, m = B.shape
    nd = G.shape[1]
    r = Cr.shape[0]
    In = np.eye(n)
    # Step 1.
    K1 = lqr(A, B, In, np.eye(m))
    phi = A - B @ K1
    # Step 2.
    Aa = np.block([[A, G], [np.zeros((nd, n)), np.eye(nd)]])
    Ca = np.hstack([C, H])
    Qp = np.zeros((n + nd, n + nd))
    Qp[n:, n:] = Qw
    RN = V @ Qv @ V.T
    L, filter_steps = filter_gain(Aa, Ca, Qp, 0.5 * (RN + RN.T), filter_step_tol)
    # Step 3.
    Bplus = np.linalg.pinv(B)
    M3 = In - B @ Bplus
    # Step 4.
    ImP = In - phi
    ImP_B = np.linalg.solve(ImP, B)
    ImP_M3G = np.linalg.solve(ImP, M3 @ G)
    F = Cr @ ImP_B
    Fplus = np.linalg.pinv(F)
    # Step 5.
    Bd = np.hstack([G, -B @ Bplus @ G])
    Q = Cr.T @ Q2 @ Cr
    Hr = Cr.T @ np.linalg.inv(Cr @ Cr.T)
    if gamma is None:
        gamma, P, Kx2, M, log = search_gamma(phi, B, Bd, Q, Ru, Rd, gamma_tol)
    else:
        ok, failed, P, Kx2, M = evaluate_gamma(phi, B, Bd, Q, Ru, Rd, gamma)
        if not ok:
            raise ValueError(f"gamma = {gamma} is not feasible ({failed})")
        log = [(gamma, ok, failed)]
    M2 = np.linalg.inv(In + P @ M)
    T = phi.T @ M2
    Z = np.block([[In, -T], [T, In - 2.0 * T]])
    S = np.linalg.solve(Z, np.vstack([Q @ Hr, np.zeros((n, r))]))
    S1, S2 = S[:n], S[n:]
    BtM2 = B.T @ M2
    KS1 = np.linalg.solve(Ru, BtM2 @ S1)
    KS2 = np.linalg.solve(Ru, BtM2 @ S2)
    # Step 6.
    Kx = K1 + Kx2
    Kr = (Kx2 @ ImP_B + np.eye(m)) @ Fplus
    Kd = (Kx2 @ ImP_M3G - Kx2 @ ImP_B @ Fplus @ Cr @ ImP_M3G - Fplus @ Cr @ ImP_M3G
          - Bplus @ G)
    return types.SimpleNamespace(gamma=gamma, K1=K1, phi=phi, L=L, filter_steps=filter_steps,
                                 Bplus=Bplus, M3=M3, F=F, Fplus=Fplus, Bd=Bd, Q=Q, Hr=Hr, M=M,
                                 P=P, M2=M2, T=T, S1=S1, S2=S2, Kx2=Kx2, KS1=KS1, KS2=KS2,
                                 Kx=Kx, Kr=Kr, Kd=Kd, gamma_log=log)


def design_plant(plant, weights, **kw):
    """design() on a minimax_track Plant and Weights (the arrays only)."""
    return design(plant.A, plant.B, plant.G, plant.Cr, plant.C, plant.H, plant.V,
                  weights.Ru, weights.Rd, weights.Q2, weights.Qw, weights.Qv, **kw)
