"""cpose.relpose_sdp against an independent numpy + cvxpy/Clarabel reference of the same 30x30 SDP
(Chesi, eq. 34, in the basis y = q(r) (x) t), on a few seeded instances (issue 6)."""
import itertools
import warnings

import numpy as np
import pytest

import cpose

import cvxpy as cp  # noqa: E402  (a test requirement: tools/requirements-test.txt)

QPAIRS = [(a, b) for a in range(4) for b in range(a, 4)]


def skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def omega(r):
    w, x, y, z = r
    return np.array([[w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z]])


def yvec(r, t):
    return np.kron([r[a] * r[b] for a, b in QPAIRS], t)


def reference_model():
    """L (vec(E) = L y) fitted numerically, S, and the zero-polynomial Gram basis from exponents."""
    rng = np.random.default_rng(0)
    Y, E = [], []
    for _ in range(80):
        r, t = rng.normal(size=4), rng.normal(size=3)
        Y.append(yvec(r, t))
        E.append((skew(t) @ omega(r)).ravel())
    L = np.linalg.lstsq(np.array(Y), np.array(E), rcond=None)[0].T
    assert np.allclose(L, np.round(L), atol=1e-9)
    L = np.round(L)
    S = np.diag(np.kron([1.0 if a == b else 2.0 for a, b in QPAIRS], np.ones(3)))
    # exponent of y_i y_j
    expo = []
    for k, (a, b) in enumerate(QPAIRS):
        for j in range(3):
            e = np.zeros(7, int)
            e[a] += 1
            e[b] += 1
            e[4 + j] += 1
            expo.append(e)
    classes = {}
    for i, j in itertools.combinations_with_replacement(range(30), 2):
        classes.setdefault(tuple(expo[i] + expo[j]), []).append((i, j))
    assert len(classes) == 210
    basis = []
    for mem in classes.values():
        (i0, j0) = mem[0]
        for (i, j) in mem[1:]:
            B = np.zeros((30, 30))
            B[i, j] += 0.5
            B[j, i] += 0.5
            B[i0, j0] -= 0.5
            B[j0, i0] -= 0.5
            basis.append(B)
    assert len(basis) == 255
    return L, S, np.array(basis)


L_REF, S_REF, QB_REF = reference_model()


def clarabel_bound(x1, x2, scale):
    """max s s.t. P/scale - s S + Q(alpha) >= 0, congruence-scaled by (P/scale + S)^(-1/2) for Clarabel;
    returns the rigorous bound rebuilt from Clarabel's multipliers, (s + min(0, lambda_min(Z))) scale
    (|y| <= 1 and y^T S y = 1 on the constraint set), not Clarabel's value itself."""
    A = np.einsum("ni,nj->nij", x2, x1).reshape(-1, 9)
    P = L_REF.T @ (A.T @ A) @ L_REF / scale
    w, V = np.linalg.eigh(P + S_REF)
    T = V @ np.diag(w ** -0.5) @ V.T
    Bt = np.einsum("ij,kjl,lm->kim", T, QB_REF, T).reshape(255, 900).T
    a = cp.Variable(255)
    s = cp.Variable()
    Z = T @ P @ T - s * (T @ S_REF @ T) + cp.reshape(Bt @ a, (30, 30), order="C")
    prob = cp.Problem(cp.Maximize(s), [(Z + Z.T) / 2 >> 0])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # "solution may be inaccurate": checked by the tolerances below
        prob.solve(solver=cp.CLARABEL, tol_gap_abs=1e-11, tol_gap_rel=1e-11, tol_feas=1e-11,
                   tol_ktratio=1e-9, max_iter=100)
    assert prob.status in ("optimal", "optimal_inaccurate")
    Zr = P - float(s.value) * S_REF + np.einsum("k,kij->ij", a.value, QB_REF)
    return (float(s.value) + min(0.0, float(np.linalg.eigvalsh((Zr + Zr.T) / 2)[0]))) * scale


def reference_bound(x1, x2, eta):
    """Best rigorous Clarabel bound over the scalings eta and 10 eta (Clarabel's accuracy at min eta ~1e-7
    depends on the scaling; a rigorous bound never exceeds min eta, so the max is still a bound)."""
    ref = clarabel_bound(x1, x2, eta)
    if ref < eta * (1 - 1e-6):
        ref = max(ref, clarabel_bound(x1, x2, 10 * eta))
    return ref


def scene(rng, n, noise_px=1.0):
    """Paper-like protocol: object sphere r = 150 at 400 mm, wide baseline, pixel noise U[-1, 1]."""
    K = np.array([[800.0, 20.0, 400.0], [0, 600.0, 300.0], [0, 0, 1]])
    c = np.array([0, 0, 400.0])
    az, el = rng.uniform(0, 2 * np.pi), np.deg2rad(rng.uniform(10, 40))
    d = np.array([np.sin(el) * np.cos(az), np.sin(el) * np.sin(az), -np.cos(el)])
    C2 = c + rng.uniform(300, 500) * d
    z = (c - C2) / np.linalg.norm(c - C2)
    x = np.cross([0, 1.0, 0], z)
    x /= np.linalg.norm(x)
    R = np.vstack([x, np.cross(z, x), z])
    t = -R @ C2
    X = []
    while len(X) < n:
        u = rng.normal(size=3)
        p = c + 150 * rng.uniform() ** (1 / 3) * u / np.linalg.norm(u)
        q = R @ p + t
        p1, p2 = K @ p, K @ q
        p1, p2 = p1[:2] / p1[2], p2[:2] / p2[2]
        if 0 <= p1[0] <= 800 and 0 <= p1[1] <= 600 and 0 <= p2[0] <= 800 and 0 <= p2[1] <= 600:
            X.append((p1, p2))
    p1 = np.array([a for a, _ in X]) + noise_px * rng.uniform(-1, 1, (n, 2))
    p2 = np.array([b for _, b in X]) + noise_px * rng.uniform(-1, 1, (n, 2))
    Ki = np.linalg.inv(K)
    x1 = np.hstack([p1, np.ones((n, 1))]) @ Ki.T
    x2 = np.hstack([p2, np.ones((n, 1))]) @ Ki.T
    return x1, x2, R, t / np.linalg.norm(t)


def eta(x1, x2, R, t):
    E = skew(t) @ R
    return float(np.sum(np.einsum("ni,ij,nj->n", x2, E, x1) ** 2))


def test_reference_model_is_the_papers_polynomial():
    rng = np.random.default_rng(1)
    x1, x2, _, _ = scene(rng, 12)
    A = np.einsum("ni,nj->nij", x2, x1).reshape(-1, 9)
    P = L_REF.T @ (A.T @ A) @ L_REF
    for _ in range(20):
        r = rng.normal(size=4)
        r /= np.linalg.norm(r)
        t = rng.normal(size=3)
        t /= np.linalg.norm(t)
        y = yvec(r, t)
        assert y @ P @ y == pytest.approx(eta(x1, x2, omega(r), t), rel=1e-12)
        assert y @ S_REF @ y == pytest.approx(1.0, rel=1e-14)
        assert np.max(np.abs(np.einsum("kij,i,j->k", QB_REF, y, y))) < 1e-15


# (7, 21): certified by the interior-point stage; (7, 22): EMMG stops in a local minimum, the search
# finds the global one; the others by the first-order search
@pytest.mark.parametrize("n,seed,path", [(7, 21, "full"), (7, 22, "search"), (8, 11, None), (12, 12, None),
                                         (100, 14, None)])
def test_sdp_matches_clarabel_reference(n, seed, path):
    rng = np.random.default_rng(seed)
    x1, x2, Rg, tg = scene(rng, n)
    res = cpose.relpose_sdp(x1, x2)
    if path is not None:
        assert res.path == path
    assert isinstance(res, cpose.SdpRelativePose)
    assert res.cost == pytest.approx(eta(x1, x2, res.R, res.t), rel=1e-9)
    assert np.allclose(res.R @ res.R.T, np.eye(3), atol=1e-12) and np.linalg.det(res.R) > 0
    ref = reference_bound(x1, x2, res.cost)
    # the reference is a lower bound on min eta: cpose's feasible eta cannot be below it (up to the
    # reference's own accuracy), and cpose's rigorous bound cannot exceed cpose's eta
    assert res.cost >= ref * (1 - 1e-6)
    assert res.lower_bound <= res.cost * (1 + 1e-12)
    assert res.certified  # small N included: the interior-point stage certifies where projections stall
    assert res.gap <= 1e-6
    assert res.cost == pytest.approx(ref, rel=2e-6)   # the global optimum, as the reference says
    assert ref <= res.cost * (1 + 1e-9)               # both bounds are rigorous
    assert res.lower_bound <= res.cost * (1 + 1e-12)
    # the bound holds at random poses and at the truth
    for _ in range(200):
        q = rng.normal(size=4)
        t = rng.normal(size=3)
        assert res.lower_bound <= eta(x1, x2, omega(q / np.linalg.norm(q)), t / np.linalg.norm(t)) * (1 + 1e-9)
    assert res.lower_bound <= eta(x1, x2, Rg, tg) * (1 + 1e-9)


def test_certified_fraction_and_dispatch():
    rng = np.random.default_rng(21)
    cert = 0
    for _ in range(20):
        x1, x2, Rg, tg = scene(rng, 12)
        r = cpose.relative_pose(x1, x2, method="sdp")
        assert r.method == "sdp" and r.path in ("fast", "full", "search")
        assert r.iterations > 0 and 0 <= r.gap <= 1 and isinstance(r.certified, bool)
        cert += r.certified
        # global minimum: never above EMMG from the truth
        em = cpose.relative_pose(x1, x2, method="emmg", init=(Rg, tg))
        assert r.cost <= em.cost * (1 + 1e-6) or not r.certified
    assert cert >= 16


def test_noise_free_and_full_sdp():
    rng = np.random.default_rng(31)
    x1, x2, Rg, tg = scene(rng, 9, noise_px=0.0)
    r = cpose.relpose_sdp(x1, x2)
    assert r.certified
    assert np.allclose(r.R, Rg, atol=1e-7) and np.allclose(r.t, tg, atol=1e-7)
    x1, x2, Rg, tg = scene(rng, 30)
    a = cpose.relpose_sdp(x1, x2)
    b = cpose.relpose_sdp(x1, x2, full_sdp=True)
    assert b.path != "fast"
    if a.certified and b.certified:
        assert b.cost == pytest.approx(a.cost, rel=2e-6)


def test_bad_input():
    rng = np.random.default_rng(41)
    x1, x2, _, _ = scene(rng, 10)
    with pytest.raises(cpose.Error) as e:
        cpose.relpose_sdp(x1[:6], x2[:6])
    assert e.value.status == cpose.lib.CPOSE_ERR_TOO_FEW_POINTS
    bad = x1.copy()
    bad[3, 0] = np.nan
    with pytest.raises(cpose.Error) as e:
        cpose.relpose_sdp(bad, x2)
    assert e.value.status == cpose.lib.CPOSE_ERR_NONFINITE
    with pytest.raises(cpose.Error) as e:
        cpose.relpose_sdp(x1, x2, gap_tol=2.0)
    assert e.value.status == cpose.lib.CPOSE_ERR_INVALID_ARG
    with pytest.raises(cpose.Error) as e:
        cpose.relative_pose(x1, x2, method="sdp", use_lapacke=True)
    assert e.value.status == cpose.lib.CPOSE_ERR_NOT_SUPPORTED
    with pytest.raises(ValueError):
        cpose.relpose_sdp(x1, x2[:9])
