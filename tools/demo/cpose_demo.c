/* cpose demo: the solvers on real data bundled in data/ (see data/README.md for formats).
 *
 *   cpose_demo [--data DIR] [--gp3p FILE.csv] [--relpose FILE.csv] [--homography DIR]
 *
 * Without file options it runs every bundled problem: a 3-camera rig posed by gP3P inside a small
 * deterministic RANSAC (VGG Model House, Merton College I), relative pose of real view pairs by
 * LIN, EMMG and the SDP relaxation, and a chessboard homography decomposition; per problem it prints
 * the estimate, the error against ground truth and the time.
 */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cpose/cpose.h>

#include "csvio_impl.h"

static double now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}

/* Deterministic sampling so the demo prints the same table on every run. */
static uint64_t demo_rand(uint64_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 7;
    *s ^= *s << 17;
    return *s;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, size_t n)
{
    if (n == 0) return NAN;
    qsort(v, n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static double rad2deg(double r) { return r * 57.29577951308232; }

static void print_rule(void)
{
    printf("---------------------------------------------------------------------------------------------\n");
}

/* ---- gP3P on a camera rig ---------------------------------------------------------------------- */

/* Angle between ray i and the direction from its origin to the transformed world point. */
static double ray_angle(const double *row, const cpose_pose *P)
{
    double pc[3], v[3];
    cpose_mat3_vec(P->R, row, pc);
    for (int k = 0; k < 3; ++k) v[k] = pc[k] + P->t[k] - row[3 + k];
    double c = cpose_vec3_dot(v, row + 6), nv = cpose_vec3_norm(v), nd = cpose_vec3_norm(row + 6);
    if (nv == 0 || nd == 0) return 3.141592653589793;
    c /= nv * nd;
    return acos(c > 1 ? 1 : (c < -1 ? -1 : c));
}

static int run_gp3p(const char *path, const char *label)
{
    demo_table tab;
    if (demo_read_table(path, 10, &tab) != 0) return -1;
    int nR = 0, nt = 0;
    const double *gR = demo_directive(&tab, "R", &nR), *gt = demo_directive(&tab, "t", &nt);
    const size_t n = tab.rows, hyps = 500;
    const double thresh = 0.1 / 57.29577951308232; /* 0.1 degree */
    double *times = malloc(hyps * sizeof *times);
    uint64_t seed = 0x9e3779b97f4a7c15ULL;
    cpose_pose best = {{0}, {0}};
    size_t best_inl = 0, ntimes = 0, total_sol = 0;
    if (!times || n < 3) { demo_free_table(&tab); free(times); return -1; }
    for (size_t h = 0; h < hyps; ++h) {
        size_t idx[3];
        /* one ray per camera where the rig has three cameras, so the problem is truly non-central */
        for (int k = 0; k < 3; ++k) {
            size_t tries = 0;
            do {
                idx[k] = (size_t)(demo_rand(&seed) % n);
            } while (++tries < 1000 && ((int)tab.v[idx[k] * 10 + 9] != k ||
                                        (k > 0 && idx[k] == idx[k - 1])));
        }
        double Pw[9], O[9], D[9];
        for (int k = 0; k < 3; ++k)
            for (int c = 0; c < 3; ++c) {
                Pw[3 * k + c] = tab.v[idx[k] * 10 + c];
                O[3 * k + c] = tab.v[idx[k] * 10 + 3 + c];
                D[3 * k + c] = tab.v[idx[k] * 10 + 6 + c];
            }
        cpose_pose sols[8];
        double t0 = now_us();
        int ns = cpose_gp3p_rays(Pw, O, D, CPOSE_FRONT_ONLY, sols);
        times[ntimes++] = now_us() - t0;
        if (ns <= 0) continue;
        total_sol += (size_t)ns;
        for (int s = 0; s < ns; ++s) {
            size_t inl = 0;
            for (size_t i = 0; i < n; ++i) inl += ray_angle(tab.v + 10 * i, &sols[s]) < thresh;
            if (inl > best_inl) { best_inl = inl; best = sols[s]; }
        }
    }
    double med = median(times, ntimes);
    printf("%-28s n=%-5zu hyps=%zu  sols/hyp %.2f  inliers %5.1f%%  solve %6.2f us (median)\n",
           label, n, hyps, (double)total_sol / (double)hyps, 100.0 * (double)best_inl / (double)n, med);
    if (gR && gt && nR == 9 && nt == 3 && best_inl > 0) {
        double dt[3];
        for (int k = 0; k < 3; ++k) dt[k] = best.t[k] - gt[k];
        printf("%-28s rotation error %.4f deg   translation error %.4g (|t_gt| = %.4g)\n", "",
               rad2deg(cpose_rotation_angle(best.R, gR)), cpose_vec3_norm(dt), cpose_vec3_norm(gt));
    }
    printf("%-28s R = [%.5f %.5f %.5f; %.5f %.5f %.5f; %.5f %.5f %.5f]  t = [%.5f %.5f %.5f]\n", "",
           best.R[0], best.R[1], best.R[2], best.R[3], best.R[4], best.R[5], best.R[6], best.R[7], best.R[8],
           best.t[0], best.t[1], best.t[2]);
    free(times);
    demo_free_table(&tab);
    return 0;
}


/* ---- relative pose of a real view pair ---------------------------------------------------------- */

static double angle_between(const double a[3], const double b[3])
{
    double c[3];
    cpose_vec3_cross(a, b, c);
    return atan2(cpose_vec3_norm(c), cpose_vec3_dot(a, b));
}

static void print_relpose_row(const char *label, const char *method, int status, const double R[9],
                              const double t[3], const double *gR, const double *gt, double cost, size_t n,
                              double us, const char *extra)
{
    if (status < 0) {
        printf("%-18s %-5s failed: %s\n", label, method, cpose_status_str(status));
        return;
    }
    printf("%-18s %-5s rot %7.3f deg  transl %7.3f deg  zeta %.3e  %9.1f us %s\n", label, method,
           gR ? rad2deg(cpose_rotation_angle(R, gR)) : NAN, gt ? rad2deg(angle_between(t, gt)) : NAN,
           sqrt(cost / (double)n), us, extra);
}

static int run_relpose(const char *path, const char *label)
{
    demo_table tab;
    if (demo_read_table(path, 4, &tab) != 0) return -1;
    int c1 = 0, c2 = 0, cR = 0, ct = 0;
    const double *K1 = demo_directive(&tab, "K1", &c1), *K2 = demo_directive(&tab, "K2", &c2);
    const double *gR = demo_directive(&tab, "R", &cR), *gt = demo_directive(&tab, "t", &ct);
    size_t n = tab.rows;
    if (!K1 || !K2 || c1 != 9 || c2 != 9) {
        fprintf(stderr, "%s: needs K1 and K2 lines\n", path);
        demo_free_table(&tab);
        return -1;
    }
    if (cR != 9) gR = NULL;
    if (ct != 3) gt = NULL;
    double *p1 = malloc(2 * n * sizeof *p1), *p2 = malloc(2 * n * sizeof *p2);
    double *x1 = malloc(3 * n * sizeof *x1), *x2 = malloc(3 * n * sizeof *x2);
    int rc = -1;
    if (!p1 || !p2 || !x1 || !x2) goto done;
    for (size_t i = 0; i < n; ++i) {
        p1[2 * i] = tab.v[4 * i]; p1[2 * i + 1] = tab.v[4 * i + 1];
        p2[2 * i] = tab.v[4 * i + 2]; p2[2 * i + 1] = tab.v[4 * i + 3];
    }
    if (cpose_normalize_points(K1, p1, n, x1) < 0 || cpose_normalize_points(K2, p2, n, x2) < 0) goto done;

    cpose_relpose_result lin;
    double t0 = now_us();
    int st = cpose_relpose_lin(x1, x2, n, &lin); /* 8-point for N >= 8, 7-point for N = 7, + cheirality */
    double us = now_us() - t0;
    char nbuf[80];
    snprintf(nbuf, sizeof nbuf, "%.40s", label);
    print_relpose_row(nbuf, "LIN", st, lin.R, lin.t, gR, gt, lin.cost, n, us, "");
    snprintf(nbuf, sizeof nbuf, "  N=%zu", n);

    cpose_relpose_result res;
    t0 = now_us();
    cpose_pose init;
    memcpy(init.R, lin.R, sizeof init.R);
    memcpy(init.t, lin.t, sizeof init.t);
    int se = cpose_relpose_emmg(x1, x2, n, st >= 0 ? &init : NULL, NULL, &res);
    us = now_us() - t0;
    char extra[96];
    snprintf(extra, sizeof extra, "(%d it)", res.iterations);
    print_relpose_row(nbuf, "EMMG", se, res.R, res.t, gR, gt, res.cost, n, us, extra);

    cpose_sdp_report rep;
    t0 = now_us();
    int ss = cpose_relpose_sdp(x1, x2, n, NULL, &res, &rep);
    us = now_us() - t0;
    snprintf(extra, sizeof extra, "gap %.1e %s", rep.gap, rep.certified ? "certified" : "NOT certified");
    print_relpose_row("", "SDP", ss, res.R, res.t, gR, gt, res.cost, n, us, extra);
    rc = 0;
done:
    free(p1); free(p2); free(x1); free(x2);
    demo_free_table(&tab);
    return rc;
}

static int cmp_str(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

static int run_relpose_dir(const char *dir)
{
    DIR *d = opendir(dir);
    char *names[256];
    int count = 0, rc = 0;
    struct dirent *e;
    if (!d) {
        fprintf(stderr, "cannot open %s\n", dir);
        return -1;
    }
    while ((e = readdir(d)) && count < 256) {
        size_t len = strlen(e->d_name);
        if (len > 4 && !strcmp(e->d_name + len - 4, ".csv")) names[count++] = strdup(e->d_name);
    }
    closedir(d);
    qsort(names, (size_t)count, sizeof names[0], cmp_str);
    for (int i = 0; i < count; ++i) {
        char path[8192], label[64];
        snprintf(path, sizeof path, "%.4000s/%.4000s", dir, names[i]);
        snprintf(label, sizeof label, "%.*s", (int)(strlen(names[i]) < 60 ? strlen(names[i]) - 4 : 56), names[i]);
        rc |= run_relpose(path, label) != 0;
        free(names[i]);
    }
    return rc;
}


/* ---- chessboard homographies ----------------------------------------------------------------------- */

typedef struct {
    char image[64];
    double src[54 * 3], dst[54 * 3]; /* board (bx, by, 1) and normalised image points */
    size_t n;
    double R[9], t[3];
    int has_gt;
} demo_board;

/* corners.csv: image,corner,board_x,board_y,pixel_u,pixel_v,norm_x,norm_y; poses.csv: image,R(9),t(3). */
static int read_boards(const char *dir, demo_board *b, int maxb)
{
    char path[4200], line[1024];
    int nb = 0;
    snprintf(path, sizeof path, "%.4000s/corners.csv", dir);
    FILE *f = fopen(path, "r");
    if (!f) { fprintf(stderr, "cannot open %s\n", path); return -1; }
    while (fgets(line, sizeof line, f)) {
        char name[64];
        double v[7];
        if (line[0] == '#' || sscanf(line, "%63[^,],%lf,%lf,%lf,%lf,%lf,%lf,%lf", name, &v[0], &v[1], &v[2],
                                     &v[3], &v[4], &v[5], &v[6]) != 8)
            continue;
        int k = nb - 1;
        if (k < 0 || strcmp(b[k].image, name) != 0) {
            if (nb == maxb) break;
            k = nb++;
            memset(&b[k], 0, sizeof b[k]);
            snprintf(b[k].image, sizeof b[k].image, "%s", name);
        }
        if (b[k].n == 54) continue;
        double *s = b[k].src + 3 * b[k].n, *d = b[k].dst + 3 * b[k].n;
        s[0] = v[1]; s[1] = v[2]; s[2] = 1.0;
        d[0] = v[5]; d[1] = v[6]; d[2] = 1.0;
        b[k].n++;
    }
    fclose(f);
    snprintf(path, sizeof path, "%.4000s/poses.csv", dir);
    f = fopen(path, "r");
    if (!f) return nb;
    while (fgets(line, sizeof line, f)) {
        char name[64];
        double v[12];
        if (line[0] == '#' || sscanf(line, "%63[^,],%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", name, &v[0],
                                     &v[1], &v[2], &v[3], &v[4], &v[5], &v[6], &v[7], &v[8], &v[9], &v[10],
                                     &v[11]) != 13)
            continue;
        for (int k = 0; k < nb; ++k)
            if (!strcmp(b[k].image, name)) {
                memcpy(b[k].R, v, sizeof b[k].R);
                memcpy(b[k].t, v + 9, sizeof b[k].t);
                b[k].has_gt = 1;
            }
    }
    fclose(f);
    return nb;
}

/* Board pose from the board->image homography: the board plane Z = 0 passes through the board
 * origin, so decompose in a frame shifted by one unit along the normal (points (bx, by, 1) on the
 * plane Z = 1), then shift back: t = t' + R e3. Both signs of the DLT homography are tried and the
 * pose with every corner in front of the camera is kept. */
static int board_pose(const demo_board *b, cpose_pose *out)
{
    static const double plane[4] = {0, 0, 1, 1};
    double H[9];
    int st = cpose_homography_dlt(b->src, b->dst, b->n, H);
    if (st < 0) return st;
    for (int sign = 0; sign < 2; ++sign) {
        cpose_pose P;
        if (cpose_homography_decompose_known_plane(H, plane, &P) == 1) {
            size_t front = 0;
            for (size_t i = 0; i < b->n; ++i) {
                double pc[3];
                cpose_mat3_vec(P.R, b->src + 3 * i, pc);
                front += pc[2] + P.t[2] > 0;
            }
            if (front == b->n) {
                for (int k = 0; k < 3; ++k) P.t[k] += P.R[3 * k + 2];
                *out = P;
                return 1;
            }
        }
        for (int k = 0; k < 9; ++k) H[k] = -H[k];
    }
    return CPOSE_ERR_NO_SOLUTION;
}

static int run_homography(const char *dir)
{
    demo_board *b = malloc(16 * sizeof *b);
    int nb = b ? read_boards(dir, b, 16) : -1, rc = 0;
    if (nb <= 0) { free(b); return -1; }
    printf("known board plane: H by DLT (Hartley), pose by cpose_homography_decompose_known_plane\n");
    for (int k = 0; k < nb; ++k) {
        cpose_pose P;
        double t0 = now_us();
        int st = board_pose(&b[k], &P);
        double us = now_us() - t0;
        if (st < 0) { printf("  %-12s failed: %s\n", b[k].image, cpose_status_str(st)); rc = -1; continue; }
        double dt[3];
        for (int i = 0; i < 3; ++i) dt[i] = P.t[i] - b[k].t[i];
        printf("  %-12s n=%zu  rot %.3f deg  transl %.2f mm (|t| = %.0f mm)  %.1f us\n", b[k].image, b[k].n,
               b[k].has_gt ? rad2deg(cpose_rotation_angle(P.R, b[k].R)) : NAN,
               b[k].has_gt ? 1e3 * cpose_vec3_norm(dt) : NAN, 1e3 * cpose_vec3_norm(b[k].t), us);
    }
    /* Two-view decomposition between the first two boards: the motion camera A -> camera B. */
    if (nb >= 2 && b[0].has_gt && b[1].has_gt && b[0].n == b[1].n) {
        const demo_board *A = &b[1], *B = &b[0];
        double H[9], R12[9], t12[3], n1[3], d1;
        cpose_homography_motion m[4];
        int st = cpose_homography_dlt(A->dst, B->dst, A->n, H);
        int nm = st < 0 ? st : cpose_homography_decompose(H, A->dst, B->dst, A->n, m);
        cpose_mat3_mul_nt(B->R, A->R, R12);
        double RtA[3];
        cpose_mat3_vec(R12, A->t, RtA);
        for (int i = 0; i < 3; ++i) { t12[i] = B->t[i] - RtA[i]; n1[i] = A->R[3 * i + 2]; }
        d1 = cpose_vec3_dot(n1, A->t);
        printf("two views %s -> %s: cpose_homography_decompose with points: %d solution(s)%s\n", A->image, B->image,
               nm, nm == 2 && m[0].ambiguous ? ", flagged ambiguous" : "");
        for (int s = 0; s < nm; ++s) {
            double td[3], nn = cpose_vec3_norm(n1);
            for (int i = 0; i < 3; ++i) td[i] = t12[i] / d1;
            double dtd[3];
            for (int i = 0; i < 3; ++i) dtd[i] = m[s].t_over_d[i] - td[i];
            double c = fabs(cpose_vec3_dot(m[s].normal, n1)) / nn;
            printf("  #%d rot %.3f deg  |t/d - gt| %.4f (|t/d| = %.3f)  normal %.3f deg\n", s,
                   rad2deg(cpose_rotation_angle(m[s].R, R12)), cpose_vec3_norm(dtd), cpose_vec3_norm(td),
                   rad2deg(acos(c > 1 ? 1 : c)));
        }
        if (nm == 2 && m[0].ambiguous) {
            /* The two-fold ambiguity: all 54 corners lie on the board plane, so both motions explain
             * the two views equally well (same H, all corners in front, no parallax to prefer one).
             * Extra knowledge resolves it; here the board normal of view A from its own single-view
             * pose (known board plane), oriented away from camera A. */
            cpose_pose PA;
            if (board_pose(A, &PA) == 1) {
                double nA[3] = { PA.R[2], PA.R[5], PA.R[8] }, sgn = cpose_vec3_dot(nA, PA.t) < 0 ? -1.0 : 1.0;
                int j = cpose_vec3_dot(m[1].normal, nA) * sgn > cpose_vec3_dot(m[0].normal, nA) * sgn ? 1 : 0;
                printf("  ambiguous: planar points cannot separate #0 and #1; the board normal of %s from its\n"
                       "  single-view pose selects #%d (rot %.3f deg)\n", A->image, j,
                       rad2deg(cpose_rotation_angle(m[j].R, R12)));
            }
        }
    }
    free(b);
    return rc;
}

int main(int argc, char **argv)
{
    const char *data = "data", *gp3p_file = NULL, *relpose_file = NULL, *homog_file = NULL;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--data") && i + 1 < argc) data = argv[++i];
        else if (!strcmp(argv[i], "--gp3p") && i + 1 < argc) gp3p_file = argv[++i];
        else if (!strcmp(argv[i], "--relpose") && i + 1 < argc) relpose_file = argv[++i];
        else if (!strcmp(argv[i], "--homography") && i + 1 < argc) homog_file = argv[++i];
        else {
            fprintf(stderr, "usage: %s [--data DIR] [--gp3p FILE] [--relpose FILE] [--homography DIR]\n", argv[0]);
            return 2;
        }
    }
    int rc = 0;
    char path[4096];
    printf("cpose %s demo\n", cpose_version());
    if (gp3p_file || relpose_file || homog_file) {
        if (gp3p_file) rc |= run_gp3p(gp3p_file, gp3p_file) != 0;
        if (relpose_file) rc |= run_relpose(relpose_file, "user pair") != 0;
        if (homog_file) rc |= run_homography(homog_file) != 0;
        return rc;
    }
    print_rule();
    printf("gP3P (Miraldo & Araujo): 3-camera rig, RANSAC over minimal samples, one ray per camera\n");
    print_rule();
    snprintf(path, sizeof path, "%s/gp3p/house_rig.csv", data);
    rc |= run_gp3p(path, "VGG Model House (0,4,8)") != 0;
    snprintf(path, sizeof path, "%s/gp3p/college_rig.csv", data);
    rc |= run_gp3p(path, "VGG Merton College I (0,1,2)") != 0;
    print_rule();
    printf("Relative pose (Chesi): LIN 8-point, EMMG (Riemannian Gauss-Newton), SDP relaxation + certificate\n");
    printf("errors against ground truth; zeta = sqrt(eta / N) (Chesi eq. 38), normalised coordinates\n");
    print_rule();
    snprintf(path, sizeof path, "%s/vgg", data);
    rc |= run_relpose_dir(path) != 0;
    print_rule();
    printf("Planar homography: OpenCV sample chessboard (left*.jpg), 9x6 corners\n");
    print_rule();
    snprintf(path, sizeof path, "%s/chessboard", data);
    rc |= run_homography(path) != 0;
    return rc;
}
