#!/usr/bin/env python3
"""Generate src/gp3p/quadrics_octic_generated.c: the hidden-variable octic of three quadrics.

Three quadrics in (h, x, y) are first normalised (quadrics_octic.c) by the inverse of their 3x3
matrix of pure quadratic coefficients in (x, y), which turns them into
    E1 = x^2 + A1 x + B1 y + G1,  E2 = x y + A2 x + B2 y + G2,  E3 = y^2 + A3 x + B3 y + G3,
with A_i, B_i linear and G_i quadratic in the hidden variable h:
    A_i = e[i][0] + e[i][1] h,  B_i = e[i][2] + e[i][3] h,  G_i = e[i][4] + e[i][5] h + e[i][6] h^2.
Multiplication by x and y is then closed on span{1, x, y} modulo (E1, E2, E3), and the two syzygies
    L1 = x E2 - y E1,   L2 = y E2 - x E3     (reduced by E1..E3 to polynomials linear in x, y)
together with L3 = y L1 (reduced) give three equations M(h) (1, x, y)^T = 0. det M(h) has degree
exactly 8 in h (the degree bound is 8, and it is the monic eliminant of the system: checked below
against a lexicographic Groebner basis on random rational systems), so its roots are the h of the 8
solutions; x and y follow from the kernel of M(h). The choice y L1 matters: x L1 gives det == 0
identically (checked below), y L1 and x L2 both give the eliminant.

Emitted: cpose__octic_rows (entries of M as polynomials in h, degree <= 4) and cpose__octic_det
(det M by a polynomial cross product, coefficients p[0..8] of h^0..h^8), both two polynomial
coefficients per two-lane operation (cpose__v2 of gp3p_internal.h; conv_pairs plans the products and is
checked against the convolution on random integers): rows ~330 and det ~340 instructions per call
(435 and 469 as scalar code; tools/bench/results/gp3p.md, "gP3P, session 3").
Usage: octic_codegen.py --out PATH   (deterministic; about 5 s)
"""
import argparse
import random
import re

import sympy as sp

h, x, y = sp.symbols("h x y")
E = sp.symbols("e0:3_0:7")
e = [E[7 * i:7 * i + 7] for i in range(3)]


def normalised(ev):
    A = [ev[i][0] + ev[i][1] * h for i in range(3)]
    B = [ev[i][2] + ev[i][3] * h for i in range(3)]
    G = [ev[i][4] + ev[i][5] * h + ev[i][6] * h ** 2 for i in range(3)]
    lead = [x ** 2, x * y, y ** 2]
    return [lead[i] + A[i] * x + B[i] * y + G[i] for i in range(3)]


def reduce_xy(p, Es):
    """Replace x^2, xy, y^2 by their normal forms until p is linear in (x, y)."""
    p = sp.expand(p)
    tails = [sp.expand(Es[0] - x ** 2), sp.expand(Es[1] - x * y), sp.expand(Es[2] - y ** 2)]
    while True:
        P = sp.Poly(p, x, y)
        if P.total_degree() <= 1:
            return p
        out = 0
        for (i, j), co in P.terms():
            if i + j <= 1:
                out += co * x ** i * y ** j
            elif i >= 2:
                out -= co * x ** (i - 2) * y ** j * tails[0]
            elif i == 1:
                out -= co * y ** (j - 1) * tails[1]
            else:
                out -= co * y ** (j - 2) * tails[2]
        p = sp.expand(out)


def matrix_rows(ev, third="yL1"):
    Es = normalised(ev)
    L1 = reduce_xy(x * Es[1] - y * Es[0], Es)
    L2 = reduce_xy(y * Es[1] - x * Es[2], Es)
    L3 = reduce_xy((y if third in ("yL1",) else x) * (L1 if third in ("yL1", "xL1") else L2), Es)
    rows = []
    for L in (L1, L2, L3):
        P = sp.Poly(L, x, y)
        rows.append([sp.expand(P.coeff_monomial(m)) for m in (1, x, y)])
    return rows


def prove(n_trials=3):
    """Degree 8 and equality with the eliminant on random rational systems (exact arithmetic)."""
    rng = random.Random(20261212)
    for _ in range(n_trials):
        f = []
        for _j in range(3):
            co = [sp.Rational(rng.randint(-30, 30), rng.randint(1, 9)) for _k in range(10)]
            mons = [h ** 2, x ** 2, y ** 2, h * x, h * y, x * y, h, x, y, 1]
            f.append(sum(c * m for c, m in zip(co, mons)))
        Q = sp.Matrix([[sp.Poly(fj, x, y).coeff_monomial(m) for m in (x ** 2, x * y, y ** 2)] for fj in f])
        assert Q.det() != 0
        En = [sp.expand(v) for v in Q.inv() * sp.Matrix(f)]
        ev = []
        for En_i in En:
            P = sp.Poly(En_i - sp.Poly(En_i, x, y).coeff_monomial(1), x, y)
            g = sp.Poly(sp.Poly(En_i, x, y).coeff_monomial(1), h)
            ax = sp.Poly(P.coeff_monomial(x), h)
            by = sp.Poly(P.coeff_monomial(y), h)
            ev.append([ax.coeff_monomial(1), ax.coeff_monomial(h), by.coeff_monomial(1), by.coeff_monomial(h),
                       g.coeff_monomial(1), g.coeff_monomial(h), g.coeff_monomial(h ** 2)])
        G = sp.groebner(f, x, y, h, order="lex")
        elim = [g for g in G.exprs if not g.has(x) and not g.has(y)]
        assert len(elim) == 1
        elim = sp.Poly(elim[0], h).monic()
        assert elim.degree() == 8
        for third, want in (("yL1", True), ("xL2", True), ("xL1", False)):
            d = sp.Poly(sp.Matrix(matrix_rows(ev, third)).det(), h)
            if want:
                assert d.degree() == 8 and sp.expand(d.monic().as_expr() - elim.as_expr()) == 0, third
            else:
                assert d.is_zero, third


class PolyVal:
    """A polynomial in h: C names of its coefficients and their sympy values (in the e symbols)."""

    def __init__(self, c, s):
        self.c, self.s = c, s


class PolyEmitter:
    """Emits C statements for sums and products of polynomials in h, tracking the exact values."""

    def __init__(self, lines):
        self.lines = lines

    def leaf(self, i, js):
        return PolyVal([f"e[{i}][{j}]" for j in js], [e[i][j] for j in js])

    def lin(self, name, terms):
        """sum of sign * P over (sign, P) terms, coefficient-wise."""
        n = max(len(P.c) for _, P in terms)
        c, sv = [], []
        for d in range(n):
            parts, val = [], 0
            for sg, P in terms:
                if d < len(P.c):
                    parts.append(("+ " if sg > 0 else "- ") + P.c[d])
                    val += sg * P.s[d]
            expr = " ".join(parts)
            expr = expr[2:] if expr.startswith("+ ") else "-" + expr[2:]
            self.lines.append(f"    const double {name}{d} = {expr};")
            c.append(f"{name}{d}")
            sv.append(sp.expand(val))
        return PolyVal(c, sv)

    def mul(self, name, P, Q):
        c, sv = [], []
        for d in range(len(P.c) + len(Q.c) - 1):
            parts, val = [], 0
            for i in range(len(P.c)):
                j = d - i
                if 0 <= j < len(Q.c):
                    parts.append(f"{P.c[i]} * {Q.c[j]}")
                    val += P.s[i] * Q.s[j]
            self.lines.append(f"    const double {name}{d} = {' + '.join(parts)};")
            c.append(f"{name}{d}")
            sv.append(sp.expand(val))
        return PolyVal(c, sv)


class VPolyEmitter:
    """PolyEmitter's arithmetic two coefficients per two-lane operation (cpose__v2, gp3p_internal.h):
    every polynomial lives in a local array padded with zeros to an even length, sums are pairwise,
    and a product p_i (q_j, q_j+1) is one multiply and one add (conv_pairs). The exact values are
    tracked as in PolyEmitter (the same polynomials)."""

    def __init__(self, lines):
        self.lines = lines

    def _new(self, name, n):
        npad = 2 * ((n + 1) // 2)
        self.lines.append(f"    CPOSE__GP3P_ALIGN16 double {name}[{npad}];")
        return npad

    def leaf(self, i, js):
        # copied to aligned locals (rows of e are not 16-byte aligned: in-place reads cost more)
        name = f"le{i}_{js[0]}"
        npad = self._new(name, len(js))
        for t in range(npad // 2):
            j0 = js[2 * t]
            if 2 * t + 1 < len(js):
                self.lines.append(f"    cpose__v2_st({name} + {2 * t}, cpose__v2_ld(&e[{i}][{j0}]));")
            else:
                self.lines.append(f"    cpose__v2_st({name} + {2 * t}, cpose__v2_set(e[{i}][{j0}], 0.0));")
        P = PolyVal([f"{name}[{d}]" for d in range(len(js))], [e[i][j] for j in js])
        P.arr, P.n = name, npad
        P.el = lambda d, name=name: f"{name}[{d}]"
        return P

    def lin(self, name, terms):
        n = max(len(P.c) for _, P in terms)
        npad = self._new(name[:-1], n)
        for t in range(npad // 2):
            expr = None
            for sg, P in terms:
                if 2 * t >= len(P.c):
                    continue
                v = f"cpose__v2_ld({P.arr} + {2 * t})"
                if expr is None:
                    expr = v if sg > 0 else f"cpose__v2_sub(cpose__v2_set(0.0, 0.0), {v})"
                else:
                    expr = f"cpose__v2_{'add' if sg > 0 else 'sub'}({expr}, {v})"
            self.lines.append(f"    cpose__v2_st({name[:-1]} + {2 * t}, {expr});")
        sv = []
        for d in range(n):
            val = 0
            for sg, P in terms:
                if d < len(P.s):
                    val += sg * P.s[d]
            sv.append(sp.expand(val))
        P = PolyVal([f"{name[:-1]}[{d}]" for d in range(n)], sv)
        P.arr, P.n = name[:-1], npad
        P.el = lambda d, nm=name[:-1]: f"{nm}[{d}]"
        return P

    def mul(self, name, P, Q):
        dp, dq = len(P.c) - 1, len(Q.c) - 1
        n = dp + dq + 1
        npad = self._new(name[:-1], n)
        plan = conv_pairs(dp, dq, Q.n)
        for t in range(npad // 2):
            expr = None
            for (i, j0, kind) in plan.get(t, []):
                if kind == "ld":
                    q = f"cpose__v2_ld({Q.arr} + {j0})"
                elif kind == "lo":
                    q = f"cpose__v2_set({Q.el(j0)}, 0.0)"
                else:
                    q = f"cpose__v2_set(0.0, {Q.el(j0 + 1)})"
                term = f"cpose__v2_mul(cpose__v2_set({P.el(i)}, {P.el(i)}), {q})"
                expr = term if expr is None else f"cpose__v2_add({expr}, {term})"
            self.lines.append(f"    cpose__v2_st({name[:-1]} + {2 * t}, {expr});")
        sv = []
        for d in range(n):
            val = 0
            for i in range(dp + 1):
                j = d - i
                if 0 <= j <= dq:
                    val += P.s[i] * Q.s[j]
            sv.append(sp.expand(val))
        R = PolyVal([f"{name[:-1]}[{d}]" for d in range(n)], sv)
        R.arr, R.n = name[:-1], npad
        R.el = lambda d, nm=name[:-1]: f"{nm}[{d}]"
        return R


def structured_rows(em):
    """M(h) from A_i = e[i][0] + e[i][1] h, B_i = e[i][2] + e[i][3] h, G_i = e[i][4] + e[i][5] h + e[i][6] h^2
    (E_1, E_2, E_3 = e[0], e[1], e[2]). Reducing x^2, xy, y^2 by E1..E3 by hand:
      L1 = x E2 - y E1 = l0 + lx x + ly y,  l0 = -A2 G1 - (B2 - A1) G2 + B1 G3,
           lx = G2 - A2 B2 + B1 A3,  ly = -G1 + B1 (B3 - A2) - B2 (B2 - A1);
      L2 = y E2 - x E3 = k0 + kx x + lx y,  k0 = (B3 - A2) G2 - B2 G3 + A3 G1,  kx = (B3 - A2) A2 - A3 (B2 - A1) - G3;
      y L1 = -(lx G2 + ly G3) - (lx A2 + ly A3) x + (l0 - lx B2 - ly B3) y.
    main() checks each entry against the reduction by reduce_xy in exact arithmetic."""
    A = [em.leaf(i, (0, 1)) for i in range(3)]
    B = [em.leaf(i, (2, 3)) for i in range(3)]
    G = [em.leaf(i, (4, 5, 6)) for i in range(3)]
    d21 = em.lin("d21_", [(1, B[1]), (-1, A[0])])  # B2 - A1
    d32 = em.lin("d32_", [(1, B[2]), (-1, A[1])])  # B3 - A2
    l0 = em.lin("l0_", [(-1, em.mul("m1_", A[1], G[0])), (-1, em.mul("m2_", d21, G[1])),
                        (1, em.mul("m3_", B[0], G[2]))])
    lx = em.lin("lx_", [(1, G[1]), (-1, em.mul("m4_", A[1], B[1])), (1, em.mul("m5_", B[0], A[2]))])
    ly = em.lin("ly_", [(-1, G[0]), (1, em.mul("m6_", B[0], d32)), (-1, em.mul("m7_", B[1], d21))])
    k0 = em.lin("k0_", [(1, em.mul("m8_", d32, G[1])), (-1, em.mul("m9_", B[1], G[2])),
                        (1, em.mul("m10_", A[2], G[0]))])
    kx = em.lin("kx_", [(1, em.mul("m11_", d32, A[1])), (-1, em.mul("m12_", A[2], d21)), (-1, G[2])])
    r0 = em.lin("r0_", [(-1, em.mul("m13_", lx, G[1])), (-1, em.mul("m14_", ly, G[2]))])
    rx = em.lin("rx_", [(-1, em.mul("m15_", lx, A[1])), (-1, em.mul("m16_", ly, A[2]))])
    ry = em.lin("ry_", [(1, l0), (-1, em.mul("m17_", lx, B[1])), (-1, em.mul("m18_", ly, B[2]))])
    return [[l0, lx, ly], [k0, kx, lx], [r0, rx, ry]]


def c_expr(expr):
    s = sp.ccode(expr)
    s = re.sub(r"pow\(([^(),]+), 2\)", r"\1*\1", s)
    assert "pow" not in s
    for i in range(3):
        for j in range(7):
            s = s.replace(f"e{i}_{j}", f"e[{i}][{j}]")
    return s


def conv_pairs(dp, dq, slots_q):
    """Plan of the product P Q (degrees dp, dq; Q's coefficients stored at j < slots_q, zero beyond
    dq) in coefficient pairs (2t, 2t + 1): per pair a list of (i, j0, kind), the term p_i (q_j0, q_j0+1)
    with kind 'ld' (one two-lane load; a lane beyond dq reads a stored zero), 'lo' (only q_j0) or 'hi'
    (only q_j0+1)."""
    plan = {}
    for t in range((dp + dq) // 2 + 1):
        for i in range(dp + 1):
            j0 = 2 * t - i
            in0, in1 = 0 <= j0 <= dq, 0 <= j0 + 1 <= dq
            if not (in0 or in1):
                continue
            if j0 >= 0 and j0 + 1 < slots_q:
                kind = "ld"
            elif in0:
                kind = "lo"
            else:
                kind = "hi"
            plan.setdefault(t, []).append((i, j0, kind))
    return plan


def emit_det(lines, deg):
    """det M = row0 . (row1 x row2) with two polynomial coefficients per two-lane operation
    (gp3p_internal.h): each product term p_i (q_j, q_j+1) is one multiply and one add. The plan is
    checked here on random integers against the direct convolution (exact in double)."""
    rng = random.Random(5)
    lines.append(f"/* Entry degrees in h: {deg}. det M = row0 . (row1 x row2), degree <= 8, two coefficients per")
    lines.append(" * two-lane operation (cpose__v2, gp3p_internal.h). */")
    lines.append("void cpose__octic_det(const double rows[3][3][5], double p[9])")
    lines.append("{")
    comps = ((1, 2), (2, 0), (0, 1))
    cdeg = [max(deg[1][j] + deg[2][k], deg[1][k] + deg[2][j]) for (j, k) in comps]
    lines.append(f"    CPOSE__GP3P_ALIGN16 double cr[3][{2 * ((max(cdeg) + 2) // 2)}];")

    def emit_product(acc, first, Pc, dp, Qc, dq, slots, sign, bname):
        """acc[t] (+|-)= P Q in pairs; Pc(i), Qc(j) give C expressions; first: set of unset acc[t]."""
        plan = conv_pairs(dp, dq, slots)
        for i in range(dp + 1):
            lines.append(f"    const cpose__v2 {bname}{i} = cpose__v2_set({Pc(i)}, {Pc(i)});")
        for t in sorted(plan):
            for (i, j0, kind) in plan[t]:
                if kind == "ld":
                    q = f"cpose__v2_ld(&{Qc(j0)})"
                elif kind == "lo":
                    q = f"cpose__v2_set({Qc(j0)}, 0.0)"
                else:
                    q = f"cpose__v2_set(0.0, {Qc(j0 + 1)})"
                term = f"cpose__v2_mul({bname}{i}, {q})"
                if t in first:
                    first.discard(t)
                    lines.append(f"    {acc}{t} = {term if sign > 0 else 'cpose__v2_sub(cpose__v2_set(0.0, 0.0), ' + term + ')'};")
                else:
                    op = "cpose__v2_add" if sign > 0 else "cpose__v2_sub"
                    lines.append(f"    {acc}{t} = {op}({acc}{t}, {term});")
        return plan

    # numeric check of the plans: a pairwise evaluation equals the convolution
    def check(dp, dq, slots):
        P = [rng.randint(-9, 9) for _ in range(dp + 1)]
        Q = [rng.randint(-9, 9) for _ in range(dq + 1)] + [0] * (slots - dq - 1)
        plan = conv_pairs(dp, dq, slots)
        out = [0] * (2 * (max(plan) + 1))
        for t, terms in plan.items():
            for (i, j0, kind) in terms:
                lo = Q[j0] if kind in ("ld", "lo") else 0
                hi = Q[j0 + 1] if kind in ("ld", "hi") else 0
                out[2 * t] += P[i] * lo
                out[2 * t + 1] += P[i] * hi
        ref = [sum(P[i] * Q[d - i] for i in range(dp + 1) if 0 <= d - i <= dq) for d in range(dp + dq + 1)]
        assert out[:len(ref)] == ref and all(v == 0 for v in out[len(ref):]), (dp, dq)

    for comp, (j, k) in enumerate(comps):
        npair = cdeg[comp] // 2 + 1
        acc = f"c{comp}_"
        lines.append("    cpose__v2 " + ", ".join(f"{acc}{t}" for t in range(npair)) + ";")
        first = set(range(npair))
        check(deg[1][j], deg[2][k], 5)
        check(deg[1][k], deg[2][j], 5)
        emit_product(acc, first, lambda i, j=j: f"rows[1][{j}][{i}]", deg[1][j],
                     lambda jj, k=k: f"rows[2][{k}][{jj}]", deg[2][k], 5, 1, f"a{comp}_")
        emit_product(acc, first, lambda i, k=k: f"rows[1][{k}][{i}]", deg[1][k],
                     lambda jj, j=j: f"rows[2][{j}][{jj}]", deg[2][j], 5, -1, f"b{comp}_")
        assert not first
        for t in range(npair):
            lines.append(f"    cpose__v2_st(&cr[{comp}][{2 * t}], {acc}{t});")
    lines.append("    cpose__v2 " + ", ".join(f"p_{t}" for t in range(5)) + ";")
    first = set(range(5))
    for comp in range(3):
        stored = 2 * (cdeg[comp] // 2 + 1)  # the pairs written above
        check(deg[0][comp], cdeg[comp], stored)
        emit_product("p_", first, lambda i, comp=comp: f"rows[0][{comp}][{i}]", deg[0][comp],
                     lambda jj, comp=comp: f"cr[{comp}][{jj}]", cdeg[comp], stored, 1, f"r{comp}_")
    assert not first
    for t in range(4):
        lines.append(f"    cpose__v2_st(p + {2 * t}, p_{t});")
    lines.append("    p[8] = cpose__v2_lo(p_4);")
    lines.append("}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    prove()
    rows = matrix_rows(e)
    lines = []
    lines.append("/* GENERATED by tools/codegen/octic_codegen.py -- do not edit */")
    lines.append("/* Hidden-variable octic of three normalised quadrics (derivation in the generator's docstring).")
    lines.append(" * Checked by the generator in exact arithmetic: det M(h) is the monic eliminant of degree 8. */")
    lines.append('#include "gp3p_internal.h"')
    lines.append("")
    lines.append("/* M(h)[r][col] = sum_d rows[r][col][d] h^d, columns act on (1, x, y); rows L1, L2, y*L1.")
    lines.append(" * Computed by polynomial arithmetic on A_i, B_i (linear) and G_i (quadratic in h), the form")
    lines.append(" * of structured_rows() in the generator (checked there against the reduced syzygies). */")
    lines.append("void cpose__octic_rows(const double e[3][7], double rows[3][3][5])")
    lines.append("{")
    em = VPolyEmitter(lines)
    srows = structured_rows(em)
    # quadrics_octic.c evaluates M[1][2] as M[0][1] (the same polynomial lx, the same C names)
    assert srows[0][1] is srows[1][2]
    degs = []
    for r in range(3):
        for c in range(3):
            P = sp.Poly(rows[r][c], h)
            assert P.degree() <= 4
            S = srows[r][c]
            # the structured form is the same polynomial (exact arithmetic)
            assert sp.expand(sum(co * h ** d for d, co in enumerate(S.s)) - rows[r][c]) == 0, (r, c)
            degs.append(P.degree())
            for t in range(2):
                if 2 * t < len(S.c):
                    lines.append(f"    cpose__v2_st(&rows[{r}][{c}][{2 * t}], cpose__v2_ld({S.arr} + {2 * t}));")
                else:
                    lines.append(f"    cpose__v2_st(&rows[{r}][{c}][{2 * t}], cpose__v2_set(0.0, 0.0));")
            lines.append(f"    rows[{r}][{c}][4] = {S.c[4] if len(S.c) > 4 else '0.0'};")
    lines.append("}")
    lines.append("")
    deg = [degs[3 * r:3 * r + 3] for r in range(3)]
    emit_det(lines, deg)
    with open(args.out, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
