/* libFuzzer harness: cpose_gp3p, cpose_gp3p_rays (one entry per flag combination, with and without
 * CPOSE_GP3P_POLISH, and invalid flags), cpose_p3p and cpose_gp3p_batch (include/cpose/gp3p.h).
 * Valid instances: random pose, three world points, rays from random origins (non-central), from one
 * origin (central data given as non-central), or through the camera centre (P3P); points on a plane
 * through the world origin; far translations; then fz_perturb() breaks them (coincident, collinear,
 * parallel or zero directions, NaN/Inf, ...).
 * Contract checked on every call: the count is in range or a documented status; non-finite input
 * gives CPOSE_ERR_NONFINITE; every returned pose is finite, R is a rotation, and the three incidences
 * hold relative to the data scale (the point lies on its line: |(R p + t) x d^ - m^| small); with
 * CPOSE_FRONT_ONLY (and for P3P) every point is in front along its ray. */
#include "fuzz_common.h"

static const char *const names[] = {"gp3p",          "gp3p_rays",       "gp3p_rays_front", "gp3p_rays_pep14",
                                    "gp3p_rays_front_pep14", "gp3p_rays_octic", "gp3p_rays_front_octic",
                                    "gp3p_rays_badflags", "p3p", "gp3p_batch",
                                    /* appended (selector bytes of recorded inputs stay valid) */
                                    "gp3p_rays_polish", "gp3p_rays_pep14_polish", "gp3p_rays_front_octic_polish"};
enum { NENT = (int)(sizeof names / sizeof names[0]) };
static const unsigned rays_flags[] = {0u, CPOSE_FRONT_ONLY, CPOSE_GP3P_PEP14, CPOSE_FRONT_ONLY | CPOSE_GP3P_PEP14,
                                      CPOSE_GP3P_OCTIC, CPOSE_FRONT_ONLY | CPOSE_GP3P_OCTIC};
static const unsigned rays_flags_polish[] = {CPOSE_GP3P_POLISH, CPOSE_GP3P_PEP14 | CPOSE_GP3P_POLISH,
                                             CPOSE_FRONT_ONLY | CPOSE_GP3P_OCTIC | CPOSE_GP3P_POLISH};

FZ_HARNESS_INIT(names, NENT)

typedef struct {
    double pw[9], o[9], d[9], m[9];
} instance;

/* A valid instance: mode 2/3. kind: 0 non-central, 1 one common origin, 2 central (origin 0),
 * 3 points on a plane through the world origin, 4 far translation of world and camera frames. */
static void make_instance(fz_in *in, uint64_t *seed, instance *I, int central)
{
    double R[9], t[3];
    int kind = fz_u8(in) % 5;
    if (central && (kind == 1 || kind == 0)) kind = 2;
    double sc = ldexp(1.0, (int)(int8_t)fz_u8(in) % 24); /* overall scale 2^-23 .. 2^23 */
    fz_rotation(seed, R);
    for (int k = 0; k < 3; ++k) t[k] = fz_normal(seed) * 2 * sc;
    for (int i = 0; i < 9; ++i) I->pw[i] = fz_normal(seed) * sc;
    if (kind == 3) { /* p3 = a p1 + b p2: the plane through the points contains the origin */
        double a = fz_normal(seed), b = fz_normal(seed);
        for (int k = 0; k < 3; ++k) I->pw[6 + k] = a * I->pw[k] + b * I->pw[3 + k];
    }
    if (kind == 4) {
        double far = ldexp(1.0, fz_u8(in) % 30) * sc;
        for (int i = 0; i < 3; ++i)
            for (int k = 0; k < 3; ++k) I->pw[3 * i + k] += far * (k == 0 ? 1 : -0.5);
        for (int k = 0; k < 3; ++k) t[k] += far * (k == 2 ? 3 : 1);
    }
    for (int i = 0; i < 3; ++i) {
        double pc[3];
        fz_rot_apply(R, t, I->pw + 3 * i, pc);
        for (int k = 0; k < 3; ++k) {
            double ok = fz_normal(seed) * 0.5 * sc;
            I->o[3 * i + k] = (kind == 2 || central) ? 0.0 : (kind == 1 ? I->o[k] * (i > 0) + ok * (i == 0) : ok);
        }
        double lam = 0.5 + 2 * fz_unif(seed); /* directions need not be unit */
        for (int k = 0; k < 3; ++k) I->d[3 * i + k] = (pc[k] - I->o[3 * i + k]) * lam;
        fz_cross(I->o + 3 * i, I->d + 3 * i, I->m + 3 * i);
    }
}

static void fill_instance(fz_in *in, int mode, uint64_t *seed, instance *I, int central)
{
    if (mode < 2) {
        fz_fill(in, mode, I->pw, 9);
        fz_fill(in, mode, I->d, 9);
        if (central) memset(I->o, 0, sizeof I->o);
        else fz_fill(in, mode, I->o, 9);
        if (fz_u8(in) & 1) fz_fill(in, mode, I->m, 9);
        else
            for (int i = 0; i < 3; ++i) fz_cross(I->o + 3 * i, I->d + 3 * i, I->m + 3 * i);
    } else {
        make_instance(in, seed, I, central);
        if (mode == 2) {
            /* perturb points, origins or directions (moments follow unless m itself is perturbed) */
            int what = fz_u8(in) % 4;
            double *arr = what == 0 ? I->pw : what == 1 ? I->d : what == 2 ? I->o : I->m;
            fz_perturb(in, arr, 3, 3);
            if (what != 3)
                for (int i = 0; i < 3; ++i) fz_cross(I->o + 3 * i, I->d + 3 * i, I->m + 3 * i);
        }
    }
    fz_track("points_world", I->pw, 3, 3);
    fz_track("dirs", I->d, 3, 3);
    fz_track("origins", I->o, 3, 3);
    fz_track("moments", I->m, 3, 3);
}

/* RMS distance of the world points from their centroid (overflow-safe through max-scaling). */
static double spread(const double pw[9])
{
    double sc = fz_maxabs(pw, 9);
    if (sc == 0) return 0;
    double c[3] = {0, 0, 0}, s = 0;
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) c[k] += pw[3 * i + k] / sc / 3;
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) s += (pw[3 * i + k] / sc - c[k]) * (pw[3 * i + k] / sc - c[k]);
    return sqrt(s / 3) * sc;
}

#define INC_TOL 1e-6

/* Incidence of pose P with lines (d, m): distance of R p_i + t to line i relative to the scale. */
static void check_incidence(const instance *I, const cpose_pose *P, const double *origins, int front, int idx)
{
    FZ_REQUIRE(fz_finite(P->R, 9) && fz_finite(P->t, 3), "pose %d not finite", idx);
    fz_check_rotation(P->R);
    double s = spread(I->pw);
    for (int i = 0; i < 3; ++i) {
        double pc[3], dh[3], mh[3], r[3];
        fz_rot_apply(P->R, P->t, I->pw + 3 * i, pc);
        double dn = fz_norm3(I->d + 3 * i);
        for (int k = 0; k < 3; ++k) { dh[k] = I->d[3 * i + k] / dn; mh[k] = I->m[3 * i + k] / dn; }
        fz_cross(pc, dh, r);
        for (int k = 0; k < 3; ++k) r[k] -= mh[k];
        /* rounding floor of R p + t: the magnitudes of p and t enter, not only the spread */
        double dist = fz_norm3(r), scale = s + fz_norm3(pc) + fz_norm3(mh) + fz_norm3(I->pw + 3 * i) + fz_norm3(P->t);
        fz_note_res(dist / scale);
        FZ_REQUIRE(dist <= INC_TOL * scale, "pose %d: point %d off its line by %.3e (scale %.3e, rel %.3e)", idx, i,
                   dist, scale, dist / scale);
        if (front) {
            double v[3];
            for (int k = 0; k < 3; ++k) v[k] = pc[k] - origins[3 * i + k];
            double dd = fz_dot(dh, v);
            FZ_REQUIRE(dd >= -INC_TOL * (scale + fz_norm3(origins + 3 * i)), "pose %d: point %d behind its ray (%.3e)",
                       idx, i, dd);
        }
    }
}

static int is_extreme_input(const instance *I)
{
    return fz_maxabs(I->pw, 9) > 1e150 || fz_maxabs(I->d, 9) > 1e150 || fz_maxabs(I->o, 9) > 1e150 ||
           fz_maxabs(I->m, 9) > 1e150;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_in in;
    fz_init(&in, data, size);
    int sel = fz_select(&in);
    int mode = fz_u8(&in) & 3;
    uint64_t seed = fz_u64(&in);
    instance I;
    cpose_pose poses[8];
    uint8_t nullsel = fz_u8(&in);
    int null_arg = nullsel < 4 ? 1 + nullsel % 4 : 0; /* which pointer is NULL (1..4), 0: none */
    static const int documented[] = {CPOSE_ERR_INVALID_ARG, CPOSE_ERR_NONFINITE, CPOSE_ERR_DEGENERATE, 0};
    /* the PEP14 route may also report a failed eigenvalue iteration (gp3p.h) */
    static const int documented_pep14[] = {CPOSE_ERR_INVALID_ARG, CPOSE_ERR_NONFINITE, CPOSE_ERR_DEGENERATE,
                                           CPOSE_ERR_NO_CONVERGENCE, 0};

    if (sel == 8) { /* P3P */
        fill_instance(&in, mode, &seed, &I, 1);
        const double *a = null_arg == 1 ? NULL : I.pw, *b = null_arg == 2 ? NULL : I.d;
        cpose_pose *out = null_arg == 3 ? NULL : poses;
        int r = cpose_p3p(a, b, out);
        fz_check_ret(r, 0, 4, documented);
        if (null_arg && null_arg <= 3) { FZ_REQUIRE(r == CPOSE_ERR_INVALID_ARG, "NULL gave %d", r); return 0; }
        int fin = fz_finite(I.pw, 9) && fz_finite(I.d, 9);
        /* NaN/Inf anywhere: NONFINITE, whatever degeneracy the data have besides */
        if (!fin) { FZ_REQUIRE(r == CPOSE_ERR_NONFINITE, "non-finite input gave %d", r); return 0; }
        if (r == CPOSE_ERR_NONFINITE) FZ_REQUIRE(is_extreme_input(&I), "finite input gave NONFINITE");
        if (r <= 0) return 0;
        fz_ok_count[sel]++;
        if (fz_skip_extreme(I.pw, 9) || fz_skip_extreme(I.d, 9)) return 0;
        memset(I.m, 0, sizeof I.m);
        memset(I.o, 0, sizeof I.o);
        for (int q = 0; q < r; ++q) check_incidence(&I, &poses[q], I.o, 1, q);
        return 0;
    }

    if (sel == 9) { /* batch: each block must equal the single call bit for bit */
        enum { NB = 3 };
        static double pw[9 * NB], dd[9 * NB], mm[9 * NB];
        static cpose_pose bp[8 * NB];
        int counts[NB];
        size_t n = fz_u8(&in) % (NB + 1);
        for (size_t b = 0; b < n; ++b) {
            fill_instance(&in, mode, &seed, &I, 0);
            memcpy(pw + 9 * b, I.pw, sizeof I.pw);
            memcpy(dd + 9 * b, I.d, sizeof I.d);
            memcpy(mm + 9 * b, I.m, sizeof I.m);
        }
        int r = cpose_gp3p_batch(null_arg == 1 ? NULL : pw, dd, mm, n, null_arg == 2 ? NULL : bp, null_arg == 3 ? NULL : counts);
        static const int okb[] = {CPOSE_ERR_INVALID_ARG, 0};
        fz_check_ret(r, 0, 0, okb);
        if (null_arg && null_arg <= 3 && (n > 0 || null_arg == 3)) { FZ_REQUIRE(r == CPOSE_ERR_INVALID_ARG, "NULL gave %d", r); return 0; }
        if (r < 0) return 0;
        fz_ok_count[sel]++;
        for (size_t b = 0; b < n; ++b) {
            cpose_pose single[8];
            int c = cpose_gp3p(pw + 9 * b, dd + 9 * b, mm + 9 * b, single);
            FZ_REQUIRE(c == counts[b], "batch count %d != single %d (problem %zu)", counts[b], c, b);
            for (int q = 0; q < c; ++q)
                FZ_REQUIRE(memcmp(&single[q], &bp[8 * b + (size_t)q], sizeof single[q]) == 0, "batch pose differs");
        }
        return 0;
    }

    fill_instance(&in, mode, &seed, &I, 0);
    int r;
    unsigned flags = 0;
    const double *a = null_arg == 1 ? NULL : I.pw;
    cpose_pose *out = null_arg == 4 ? NULL : poses;
    if (sel == 0) {
        r = cpose_gp3p(a, null_arg == 2 ? NULL : I.d, null_arg == 3 ? NULL : I.m, out);
    } else {
        if (sel == 7) {
            uint8_t f = fz_u8(&in);
            flags = (f & 1) ? (CPOSE_GP3P_PEP14 | CPOSE_GP3P_OCTIC | (f & 1u)) : (16u << (f % 24));
        } else if (sel >= 10) {
            flags = rays_flags_polish[sel - 10];
        } else {
            flags = rays_flags[sel - 1];
        }
        r = cpose_gp3p_rays(a, null_arg == 2 ? NULL : I.o, null_arg == 3 ? NULL : I.d, flags, out);
    }
    fz_check_ret(r, 0, 8, (sel != 7 && (flags & CPOSE_GP3P_PEP14)) ? documented_pep14 : documented);
    if (null_arg) { FZ_REQUIRE(r == CPOSE_ERR_INVALID_ARG, "NULL argument %d gave %d", null_arg, r); return 0; }
    int fin = fz_finite(I.pw, 9) && fz_finite(I.d, 9) && (sel == 0 ? fz_finite(I.m, 9) : fz_finite(I.o, 9));
    if (sel == 7) { /* bad flags are checked before the data: INVALID_ARG whatever the data */
        FZ_REQUIRE(r == CPOSE_ERR_INVALID_ARG, "invalid flags 0x%x gave %d", flags, r);
        return 0;
    }
    if (!fin) { fz_nonfinite_ret(r); return 0; }
    if (r == CPOSE_ERR_NONFINITE) FZ_REQUIRE(is_extreme_input(&I), "finite input gave NONFINITE");
    if (r <= 0) return 0;
    fz_ok_count[sel]++;
    if (sel != 0) /* the rays entry point: the moments are o x d */
        for (int i = 0; i < 3; ++i) fz_cross(I.o + 3 * i, I.d + 3 * i, I.m + 3 * i);
    if (fz_skip_extreme(I.pw, 9) || fz_skip_extreme(I.d, 9) || fz_skip_extreme(I.m, 9)) return 0;
    for (int q = 0; q < r; ++q) check_incidence(&I, &poses[q], I.o, (flags & CPOSE_FRONT_ONLY) != 0, q);
    return 0;
}
