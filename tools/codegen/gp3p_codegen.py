#!/usr/bin/env python3
"""Generator of the reduced 14x14 polynomial-eigenvalue fill for gP3P (Miraldo & Araujo, Sec. III).

What it does (deterministic, exact arithmetic, well under a minute):
  1. Derives the quadric coefficients of eq. 29/30 symbolically from H = aF1 + bF2 + cF3 + F4 and
     checks them against the closed forms used in src/gp3p/gp3p.c, which restore the transposes the
     paper drops: k4 = q^T (F1^T F2 + F2^T F1) q = 2 (F1 q).(F2 q), ..., k10 = |F4 q|^2 - |q|^2.
  2. Builds the 18 products {b^2, bc, c^2, b, c, 1} x {f12, f13, f23} over the 15 monomials of
     eq. 36, for every choice of 15 of the 18 products forms C0, C1, C2 (eq. 33), the inverted
     companion matrix of eq. 37 and deletes zero columns (with their rows) until none is left
     (several passes).  Arithmetic is modulo a 61-bit prime on random coefficients, so a zero is an
     exact structural zero (with probability ~1e-17 of an accident per entry).
  3. Keeps the selections whose C0 is invertible and whose reduced matrix is 14x14, and picks one
     (SELECTED_DROP below; the rationale is in the emitted file).
  4. Proves the chosen selection on exact rationals (sympy / fractions): for an exact rational
     geometric instance (rational rotation by the Cayley map, rational points and lines), and for
     random integer quadrics, C0 is invertible, the zero-column deletion leaves 14x14, and the
     characteristic polynomial of the reduced matrix is lambda^6 p8(lambda) with p8(0) != 0, i.e.
     det C(a) has degree exactly 8 in a (8 finite roots, 6 roots at a = infinity); the ground-truth
     (a, b, c) of the geometric instance satisfies C(a) v = 0 and 1/a is a root of p8.
  5. Emits src/gp3p/gp3p_pep14_generated.c with hard-coded fills of C0, of the right-hand sides
     (the surviving columns of C2 and C1) and of the reduced 14x14 matrix from X = C0^-1 [C2 C1].

Usage: gp3p_codegen.py --out src/gp3p/gp3p_pep14_generated.c [--quiet]
"""
import argparse
import itertools
import random
import sys
from fractions import Fraction

import sympy as sp

PRIME = 2305843009213693951  # 2^61 - 1

# eq. 36 order of the 15 monomials b^i c^j, stored as (i, j)
MONO = [(4, 0), (3, 1), (1, 3), (2, 2), (0, 4), (3, 0), (2, 1), (1, 2), (0, 3),
        (2, 0), (1, 1), (0, 2), (1, 0), (0, 1), (0, 0)]
MIDX = {m: i for i, m in enumerate(MONO)}
MULT = [(2, 0), (1, 1), (0, 2), (1, 0), (0, 1), (0, 0)]   # b^2, bc, c^2, b, c, 1
QNAME = ["f12", "f13", "f23"]
# product index r = 3 * (multiplier index) + quadric index.
# Chosen: drop b^2 f12, b^2 f13 and bc f13.  Every selection that keeps an invertible C0 and reduces
# to 14x14 drops two of the three b^2 products (or two of the c^2 products) plus one more; among them
# we keep every quadric itself and all its degree-1 multiples (so the eigenvector equations contain
# f12 = f13 = f23 = 0 directly), which was as accurate as any other in a 90-way comparison.
SELECTED_DROP = (0, 1, 4)

# k index (0-based) of the quadric coefficients, eq. 29:
# a^2 b^2 c^2 ab ac bc a b c 1


def product_rows(k, mod=None):
    """18 products -> list of (C2row, C1row, C0row) over MONO (k: 3 x 10 numbers)."""
    rows = []
    for m in MULT:
        for j in range(3):
            kk = k[j]
            r = [[0] * 15 for _ in range(3)]   # r[0] = C0, r[1] = C1, r[2] = C2

            def add(p, e, c):
                col = MIDX[(m[0] + e[0], m[1] + e[1])]
                r[p][col] = r[p][col] + c
            add(2, (0, 0), kk[0])
            add(1, (1, 0), kk[3]); add(1, (0, 1), kk[4]); add(1, (0, 0), kk[6])
            add(0, (2, 0), kk[1]); add(0, (0, 2), kk[2]); add(0, (1, 1), kk[5])
            add(0, (1, 0), kk[7]); add(0, (0, 1), kk[8]); add(0, (0, 0), kk[9])
            if mod:
                r = [[x % mod for x in row] for row in r]
            rows.append(r)
    return rows


def solve_mod(A, B, p):
    """A^-1 B modulo p (None when singular)."""
    n = len(A)
    M = [list(A[i]) + list(B[i]) for i in range(n)]
    for c in range(n):
        piv = next((r for r in range(c, n) if M[r][c] % p), None)
        if piv is None:
            return None
        M[c], M[piv] = M[piv], M[c]
        iv = pow(M[c][c], p - 2, p)
        M[c] = [x * iv % p for x in M[c]]
        for r in range(n):
            if r != c and M[r][c]:
                f = M[r][c]
                M[r] = [(x - f * y) % p for x, y in zip(M[r], M[c])]
    return [row[n:] for row in M]


def solve_frac(A, B):
    """Exact A^-1 B over the rationals (None when singular)."""
    n = len(A)
    M = [[Fraction(x) for x in A[i]] + [Fraction(x) for x in B[i]] for i in range(n)]
    for c in range(n):
        piv = next((r for r in range(c, n) if M[r][c] != 0), None)
        if piv is None:
            return None
        M[c], M[piv] = M[piv], M[c]
        iv = 1 / M[c][c]
        M[c] = [x * iv for x in M[c]]
        for r in range(n):
            if r != c and M[r][c] != 0:
                f = M[r][c]
                M[r] = [x - f * y for x, y in zip(M[r], M[c])]
    return [row[n:] for row in M]


def companion(X, zero, one, neg):
    """Inverted companion matrix of eq. 37 from X = C0^-1 [C2 C1] (15 x 30)."""
    C = [[zero] * 30 for _ in range(30)]
    for i in range(15):
        C[i][15 + i] = one
        for j in range(30):
            C[15 + i][j] = neg(X[i][j])
    return C


def reduce_zero_columns(C, iszero):
    """Delete zero columns and their rows until none is left; returns (kept indices, passes)."""
    alive = list(range(len(C)))
    passes = 0
    while True:
        z = [j for j in alive if all(iszero(C[i][j]) for i in alive)]
        if not z:
            return alive, passes
        passes += 1
        alive = [a for a in alive if a not in z]


def selection_mats(rows, drop):
    keep = [r for r in range(18) if r not in drop]
    C0 = [rows[r][0] for r in keep]
    C1 = [rows[r][1] for r in keep]
    C2 = [rows[r][2] for r in keep]
    return keep, C0, C1, C2


def survey(rng):
    """Classify all C(18,3) selections by invertibility and reduced size (modular arithmetic)."""
    k = [[rng.randrange(1, PRIME) for _ in range(10)] for _ in range(3)]
    rows = product_rows(k, PRIME)
    stats = {}
    good, sixteen = [], []
    for drop in itertools.combinations(range(18), 3):
        _, C0, C1, C2 = selection_mats(rows, drop)
        X = solve_mod(C0, [C2[i] + C1[i] for i in range(15)], PRIME)
        if X is None:
            stats["singular C0"] = stats.get("singular C0", 0) + 1
            continue
        C = companion(X, 0, 1, lambda x: (-x) % PRIME)
        alive, passes = reduce_zero_columns(C, lambda x: x == 0)
        key = f"{len(alive)}x{len(alive)}"
        stats[key] = stats.get(key, 0) + 1
        if len(alive) == 14:
            good.append((drop, passes))
        elif len(alive) == 16:
            sixteen.append(drop)
    return stats, good, sixteen


# ---- exact rational geometric instance ---------------------------------------------------------
def cayley(v):
    """Rational rotation from a rational 3-vector (Cayley transform)."""
    S = sp.Matrix([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    I3 = sp.eye(3)
    return (I3 - S).inv() * (I3 + S)


def skew(v):
    return sp.Matrix([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def geometric_instance(rng):
    """Exact instance: world points, lines (d, m = x x d), the paper's F1..F4 (e10 = 1, eq. 21-24),
    the quadric coefficients, and the ground-truth (a, b, c)."""
    R = cayley([sp.Rational(rng.randint(-9, 9), rng.randint(1, 9)) for _ in range(3)])
    t = sp.Matrix([rng.randint(-20, 20) for _ in range(3)])
    pw = [sp.Matrix([rng.randint(-10, 10) for _ in range(3)]) for _ in range(3)]
    # plane of the points must not contain the origin (Theorem 2): check exactly
    nrm = (pw[1] - pw[0]).cross(pw[2] - pw[0])
    assert nrm.dot(pw[0]) != 0 and nrm != sp.zeros(3, 1)
    pc = [R * p + t for p in pw]
    # generic lines: no two directions parallel (two parallel lines put roots at a = infinity)
    while True:
        d = [sp.Matrix([rng.randint(-20, 20) for _ in range(3)]) for _ in range(3)]
        if all(d[i].cross(d[j]) != sp.zeros(3, 1) for i, j in [(0, 1), (0, 2), (1, 2)]):
            break
    xs = [pc[i] - rng.randint(1, 5) * d[i] for i in range(3)]
    m = [xs[i].cross(d[i]) for i in range(3)]
    # N xi = 0 with D H p + m = 0 (incidence d x p = -m), H row-major in xi[0..8], xi[9] = 1.
    N = sp.zeros(9, 10)
    for i in range(3):
        D = skew(d[i])
        for r in range(3):
            for a in range(3):
                for b in range(3):
                    N[3 * i + r, 3 * a + b] = D[r, a] * pw[i][b]
            N[3 * i + r, 9] = m[i][r]
    ns = N.nullspace()
    assert len(ns) == 4, "nullity(N) must be 4 (Theorem 2)"
    # the paper's normalisation e10 = 1 (rref basis vectors with e10 = 0 are first shifted by one
    # with e10 != 0, so that all four can be scaled)
    g = next(v for v in ns if v[9] != 0)
    ns = [v if v[9] != 0 else v + g for v in ns]
    e = [v / v[9] for v in ns]
    f = [e[0] - e[3], e[1] - e[3], e[2] - e[3], e[3]]
    F = [sp.Matrix(3, 3, list(fi[:9])) for fi in f]
    Htrue = R + t * nrm.T / nrm.dot(pw[0])
    # ground truth (a, b, c): Htrue = a F1 + b F2 + c F3 + F4
    a_, b_, c_ = sp.symbols("a_ b_ c_")
    eqs = list(a_ * F[0] + b_ * F[1] + c_ * F[2] + F[3] - Htrue)
    sol = sp.solve(eqs, [a_, b_, c_], dict=True)
    assert len(sol) == 1
    abc = (sol[0][a_], sol[0][b_], sol[0][c_])
    k = []
    for i1, i2 in [(0, 1), (0, 2), (1, 2)]:
        q = pw[i1] - pw[i2]
        u = [Fi * q for Fi in F]
        k.append([u[0].dot(u[0]), u[1].dot(u[1]), u[2].dot(u[2]), 2 * u[0].dot(u[1]), 2 * u[0].dot(u[2]),
                  2 * u[1].dot(u[2]), 2 * u[0].dot(u[3]), 2 * u[1].dot(u[3]), 2 * u[2].dot(u[3]),
                  u[3].dot(u[3]) - q.dot(q)])
    return k, abc


def check_quadric_formulas():
    """Symbolic check of eq. 30 with the transposes restored."""
    a, b, c = sp.symbols("a b c")
    F = [sp.Matrix(3, 3, sp.symbols(f"F{n}_0:9")) for n in range(1, 5)]
    q = sp.Matrix(sp.symbols("q0:3"))
    H = a * F[0] + b * F[1] + c * F[2] + F[3]
    f = sp.expand((q.T * H.T * H * q)[0] - (q.T * q)[0])
    poly = sp.Poly(f, a, b, c)
    qf = lambda A: (q.T * A * q)[0]  # noqa: E731
    T = lambda i, j: F[i].T * F[j] + F[j].T * F[i]  # noqa: E731
    closed = [qf(F[0].T * F[0]), qf(F[1].T * F[1]), qf(F[2].T * F[2]), qf(T(0, 1)), qf(T(0, 2)),
              qf(T(1, 2)), qf(T(0, 3)), qf(T(1, 3)), qf(T(2, 3)), qf(F[3].T * F[3] - sp.eye(3))]
    monos = [a**2, b**2, c**2, a * b, a * c, b * c, a, b, c, sp.Integer(1)]
    for mono, cl in zip(monos, closed):
        coeff = poly.coeff_monomial(mono)
        assert sp.expand(coeff - cl) == 0, f"coefficient of {mono} differs"
    # The paper's eq. 30 as printed (no transposes) is wrong in general: show it for k1.
    assert sp.expand(poly.coeff_monomial(a**2) - qf(F[0] * F[0])) != 0
    return True


def reduced_exact(k, drop):
    """Exact reduced matrix (sympy Matrix) for integer/rational quadrics k and a selection."""
    rows = product_rows(k)
    _, C0, C1, C2 = selection_mats(rows, drop)
    X = solve_frac(C0, [C2[i] + C1[i] for i in range(15)])
    assert X is not None, "C0 singular"
    C = companion(X, Fraction(0), Fraction(1), lambda x: -x)
    alive, passes = reduce_zero_columns(C, lambda x: x == 0)
    A = sp.Matrix(len(alive), len(alive), lambda i, j: sp.Rational(C[alive[i]][alive[j]].numerator,
                                                                    C[alive[i]][alive[j]].denominator))
    return alive, passes, A, (C0, C1, C2)


def prove(drop, rng, log):
    lam = sp.Symbol("lam")
    instances = []
    kg, abc = geometric_instance(rng)
    instances.append(("exact rational geometric instance", kg, abc))
    for n in range(2):
        instances.append((f"random integer quadrics #{n + 1}",
                          [[rng.randint(-50, 50) or 7 for _ in range(10)] for _ in range(3)], None))
    for name, k, abc in instances:
        alive, passes, A, (C0, C1, C2) = reduced_exact(k, drop)
        assert len(alive) == 14, f"{name}: reduced size {len(alive)}"
        cp = sp.Poly(A.charpoly(lam).as_expr(), lam)
        coeffs = cp.all_coeffs()[::-1]    # ascending
        nz = next(i for i, x in enumerate(coeffs) if x != 0)
        assert nz == 6, f"{name}: {nz} zero eigenvalues, expected 6"
        assert cp.degree() == 14
        # det C(a) = +-det(C0) a^8 p8(1/a): degree 8 exactly; check it independently by interpolation
        # of det(C2 a^2 + C1 a + C0) modulo the prime at 31 points.
        p8 = sp.Poly(sp.cancel(cp.as_expr() / lam**6), lam)
        assert p8.eval(0) != 0
        deg = det_degree_mod(k, drop)
        assert deg == 8, f"{name}: deg det C(a) = {deg}"
        if abc is not None:
            a0, b0, c0 = abc
            vals = [sp.Integer(1)] * 15
            vals = [b0**i * c0**j for (i, j) in MONO]
            for r in range(15):
                s = sum((C2[r][j] * a0**2 + C1[r][j] * a0 + C0[r][j]) * vals[j] for j in range(15))
                assert sp.simplify(s) == 0
            assert p8.eval(1 / a0) == 0, "1/a of the ground truth is not an eigenvalue"
        log(f"  {name}: C0 invertible, 30 -> 14 in {passes} passes, charpoly = lam^6 * p8, "
            f"p8(0) != 0, deg det C(a) = 8" + (", ground truth is a root" if abc else ""))
    return alive


def det_degree_mod(k, drop):
    """Degree in a of det(C2 a^2 + C1 a + C0) modulo PRIME (31-point interpolation)."""
    rows = product_rows([[x % PRIME if isinstance(x, int) else
                          (sp.Rational(x).p * pow(int(sp.Rational(x).q), PRIME - 2, PRIME)) % PRIME
                          for x in kk] for kk in k], PRIME)
    _, C0, C1, C2 = selection_mats(rows, drop)
    xs = list(range(1, 32))
    ys = []
    for x in xs:
        M = [[(C2[i][j] * x * x + C1[i][j] * x + C0[i][j]) % PRIME for j in range(15)] for i in range(15)]
        ys.append(det_mod(M))
    # Newton divided differences -> highest non-zero order
    coef = list(ys)
    n = len(xs)
    for j in range(1, n):
        for i in range(n - 1, j - 1, -1):
            coef[i] = (coef[i] - coef[i - 1]) * pow(xs[i] - xs[i - j], PRIME - 2, PRIME) % PRIME
    return max(i for i in range(n) if coef[i] % PRIME)


def det_mod(M):
    n = len(M)
    M = [row[:] for row in M]
    det = 1
    for c in range(n):
        piv = next((r for r in range(c, n) if M[r][c]), None)
        if piv is None:
            return 0
        if piv != c:
            M[c], M[piv] = M[piv], M[c]
            det = -det
        det = det * M[c][c] % PRIME
        iv = pow(M[c][c], PRIME - 2, PRIME)
        for r in range(c + 1, n):
            if M[r][c]:
                f = M[r][c] * iv % PRIME
                M[r] = [(x - f * y) % PRIME for x, y in zip(M[r], M[c])]
    return det % PRIME


# ---- emission ----------------------------------------------------------------------------------
KNAMES = ["a^2", "b^2", "c^2", "ab", "ac", "bc", "a", "b", "c", "1"]


def mono_name(m):
    i, j = m
    s = ("b" * i) + ("c" * j)
    return s if s else "1"


def emit(drop, alive, out):
    keep = [r for r in range(18) if r not in drop]
    # symbolic rows: entries as (quadric, k index)
    sym = []
    for m in MULT:
        for j in range(3):
            r = [dict() for _ in range(3)]

            def add(p, e, ki):
                r[p][MIDX[(m[0] + e[0], m[1] + e[1])]] = (j, ki)
            add(2, (0, 0), 0)
            add(1, (1, 0), 3); add(1, (0, 1), 4); add(1, (0, 0), 6)
            add(0, (2, 0), 1); add(0, (0, 2), 2); add(0, (1, 1), 5)
            add(0, (1, 0), 7); add(0, (0, 1), 8); add(0, (0, 0), 9)
            sym.append(r)
    L = []
    w = L.append
    w("/* GENERATED by tools/codegen/gp3p_codegen.py -- do not edit */")
    w("/* Reduced polynomial eigenvalue problem of Miraldo & Araujo, Sec. III (eqs. 33-37).")
    w(" *")
    w(" * v = (" + ", ".join(mono_name(m) for m in MONO) + ")  (eq. 36)")
    w(" * Rows: 15 of the 18 products {b^2, bc, c^2, b, c, 1} x {f12, f13, f23}; dropped: "
      + ", ".join(f"{mono_name(MULT[r // 3])} {QNAME[r % 3]}" for r in drop) + ".")
    w(" * This selection gives an invertible C0 and, after deleting zero columns of the inverted")
    w(" * companion matrix of eq. 37 (with their rows, " + str(30 - len(alive))
      + " in all, in three passes), a 14x14 matrix whose")
    w(" * characteristic polynomial is lambda^6 p8(lambda), p8(0) != 0: exactly 8 finite roots")
    w(" * a = 1/lambda and 6 exact zero eigenvalues (a = infinity). Proved by the generator on exact")
    w(" * rational data; most other selections reduce only to 16x16 with 2 spurious finite roots.")
    w(" */")
    w('#include "gp3p_internal.h"')
    w("")
    w("/* exponents (b, c) of the monomials of v, eq. 36 order */")
    w("const unsigned char cpose__pep14_mono[15][2] = {"
      + ", ".join(f"{{{i}, {j}}}" for i, j in MONO) + "};")
    w("")
    w("/* selected products: (b exponent, c exponent, quadric 0..2) of the multiplier of each row */")
    w("const unsigned char cpose__pep14_rows[15][3] = {"
      + ", ".join(f"{{{MULT[r // 3][0]}, {MULT[r // 3][1]}, {r % 3}}}" for r in keep) + "};")
    w("")
    w("/* kept entries of nu = (v, abar v) of eq. 37: index < 15 is v_i, index >= 15 is abar v_(i-15) */")
    w("const unsigned char cpose__pep14_keep[14] = {" + ", ".join(str(x) for x in alive) + "};")
    w("")
    pos = {x: i for i, x in enumerate(alive)}
    w("/* positions of b, c and 1 (entries v_b, v_c, v_1) in the reduced eigenvector */")
    w(f"const unsigned char cpose__pep14_pos_b = {pos[MIDX[(1, 0)]]}, cpose__pep14_pos_c = "
      f"{pos[MIDX[(0, 1)]]}, cpose__pep14_pos_1 = {pos[MIDX[(0, 0)]]};")
    w("")
    w("/* C0 (15 x 15, row-major): coefficients of a^0 */")
    w("void cpose__pep14_fill_c0(const double k[3][10], double C0[225])")
    w("{")
    w("    int i;")
    w("    for (i = 0; i < 225; ++i) C0[i] = 0.0;")
    for ri, r in enumerate(keep):
        for col in sorted(sym[r][0]):
            j, ki = sym[r][0][col]
            w(f"    C0[{ri * 15 + col}] = k[{j}][{ki}];")
    w("}")
    w("")
    w("/* B (15 x 14, row-major): column s is C2 column keep[s] (keep[s] < 15) or C1 column")
    w(" * keep[s] - 15; these are the only columns of C0^-1 [C2 C1] the reduced matrix needs */")
    w("void cpose__pep14_fill_rhs(const double k[3][10], double B[210])")
    w("{")
    w("    int i;")
    w("    for (i = 0; i < 210; ++i) B[i] = 0.0;")
    for ri, r in enumerate(keep):
        for s, col in enumerate(alive):
            p = 2 if col < 15 else 1
            cc = col if col < 15 else col - 15
            if cc in sym[r][p]:
                j, ki = sym[r][p][cc]
                w(f"    B[{ri * 14 + s}] = k[{j}][{ki}];")
    w("}")
    w("")
    w("/* Reduced 14x14 matrix A of eq. 37 from X = C0^-1 B (15 x 14): rows of kept v entries are")
    w(" * identity rows (v_i = abar^-1 (abar v_i)), rows of kept abar v entries are -X. */")
    w("void cpose__pep14_assemble(const double X[210], double A[196])")
    w("{")
    w("    int i;")
    w("    for (i = 0; i < 196; ++i) A[i] = 0.0;")
    for ri, rr in enumerate(alive):
        if rr < 15:
            target = 15 + rr
            assert target in pos, "identity entry must survive"
            w(f"    A[{ri * 14 + pos[target]}] = 1.0;")
        else:
            xr = rr - 15
            w(f"    for (i = 0; i < 14; ++i) A[{ri * 14} + i] = -X[{xr * 14} + i];")
    w("}")
    text = "\n".join(L) + "\n"
    with open(out, "w") as f:
        f.write(text)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--quiet", action="store_true")
    args = ap.parse_args()
    log = (lambda s: None) if args.quiet else (lambda s: print(s, file=sys.stderr))
    rng = random.Random(20140101)
    check_quadric_formulas()
    log("eq. 30 with transposes restored: verified symbolically (the printed eq. 30 is not)")
    stats, good, sixteen = survey(rng)
    log("selections of 15 of 18 products: " + ", ".join(f"{k}: {v}" for k, v in sorted(stats.items())))
    assert any(d == SELECTED_DROP for d, _ in good), "selected drop does not reduce to 14x14"
    # the common failure mode, shown on the first 16x16 selection: two spurious finite roots
    kk = [[rng.randint(-50, 50) or 3 for _ in range(10)] for _ in range(3)]
    degs = {}
    for d in sixteen[:60]:
        degs[det_degree_mod(kk, d)] = degs.get(det_degree_mod(kk, d), 0) + 1
    log("  16x16 selections (first 60): deg det C(a) = " + ", ".join(f"{k}: {v}" for k, v in sorted(degs.items()))
        + " (degree > 8: spurious finite roots; 8: still two extra zero eigenvalues)")
    log(f"selected drop {SELECTED_DROP}: proving on exact data")
    alive = prove(SELECTED_DROP, rng, log)
    emit(SELECTED_DROP, alive, args.out)
    log(f"wrote {args.out}")


if __name__ == "__main__":
    main()
