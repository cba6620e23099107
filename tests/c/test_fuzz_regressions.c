/* Regression tests for the findings of the fuzz campaign (tests/fuzz/, tools/bench/results/reliability.md):
 * each input is the minimised (or verbatim, 17 significant digits) reproducer of a contract violation.
 * A test checks the contract, not a particular answer: a documented error status, or a success whose
 * outputs are finite, whose rotations are rotations and whose poses satisfy the solver's equations.
 * They fail until the module owner fixes the bug (see the report). */
#include <math.h>
#include <string.h>

#include "testutil.h"

static int documented(int r, const int *ok)
{
    if (r >= 0) return 1;
    for (; *ok; ++ok)
        if (*ok == r) return 1;
    return 0;
}

static double rot_err(const double R[9])
{
    double RtR[9], e = 0;
    cpose_mat3_mul_tn(R, R, RtR);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) e = fmax(e, fabs(RtR[3 * i + j] - (i == j)));
    return e;
}

/* P3P, one world point 1e16 away from the others (fuzz_gp3p, entry p3p): returned 1 pose with a point
 * off its bearing by 81 degrees (sin 0.988), earlier also |R^T R - I| = 7e-4. */
START_TEST(test_p3p_far_point)
{
    const double pw[2][9] = {
        {4.9406564584124654e-324, -15.375, 4.9406564584124654e-324, 13.125, 15, 0.89846076474472414,
         -0.24035767677234948, -0.8090016587506933, 10000000000000000},
        {0, -15.375, 0, 13.125, 15, 0.89846076474472414, -0.24035767677234948, -0.8090016587506933, 1e16}};
    const double b[9] = {-1.011436225889347, -0.19638069400694375, 11.5, -0.0, 8.375, -1.0073257767829269,
                         5, 14.5, 0.8488413478015967};
    static const int ok[] = {CPOSE_ERR_DEGENERATE, CPOSE_ERR_NONFINITE, 0};
    for (int v = 0; v < 2; ++v) {
        cpose_pose P[4];
        int r = cpose_p3p(pw[v], b, P);
        ck_assert_msg(documented(r, ok), "p3p returned undocumented %d", r);
        for (int q = 0; q < r; ++q) {
            ck_assert_msg(rot_err(P[q].R) <= 1e-9, "pose %d: |R^T R - I| = %.3e", q, rot_err(P[q].R));
            for (int i = 0; i < 3; ++i) {
                double pc[3], c[3];
                cpose_mat3_vec(P[q].R, pw[v] + 3 * i, pc);
                for (int k = 0; k < 3; ++k) pc[k] += P[q].t[k];
                cpose_vec3_cross(pc, b + 3 * i, c);
                double s = cpose_vec3_norm(c) / (cpose_vec3_norm(pc) * cpose_vec3_norm(b + 3 * i));
                ck_assert_msg(s <= 1e-6 && cpose_vec3_dot(pc, b + 3 * i) > 0,
                              "variant %d pose %d: point %d off its bearing (sin = %.3e)", v, q, i, s);
            }
        }
    }
}
END_TEST

/* 8-point with 27 correspondences, one of them an outlier at -3.97e15 (fuzz_relpose, essential_8pt):
 * returned CPOSE_ERR_NO_CONVERGENCE, which the header does not document for cpose_essential_8pt. */
static const double e8_x1[81] = {
    -0.36170024688817032, 0.0013919424313472335, 1,
    -0.094016000484056048, -0.081533221932973132, 1,
    -0.40598656213662293, -0.33432026178614332, 1,
    -0.038973390515390081, 0.15363528682407032, 1,
    0.21979524289087876, 0.12282699953062504, 1,
    -0.10591217300388189, -0.42837809950384226, 1,
    0.16745185228421217, -0.13330150004109889, 1,
    -0.061258489020001465, -0.56740913928857972, 1,
    0.017978111985939592, -0.16253796198075537, 1,
    0.031078611779072212, 0.075422998392255414, 1,
    -0.052288954427637216, -0.18783262206322565, 1,
    -0.1496526336186301, -0.13228283831254201, 1,
    0.28891113130571489, -0.58290796944201939, 1,
    -0.070372831432742894, -0.13342755255089486, 1,
    -0.24246430274132771, 0.042169417592691182, 1,
    -0.31285770092564669, 0.15929361315747625, 1,
    -0.95382694465561535, 0.71667721954166497, 1,
    0.27446198756085621, -0.079541479147685876, 1,
    -0.022984549662630808, 0.10404182162484381, 1,
    -0.14730743056278267, -0.01209526408382124, 1,
    -0.28728509986713302, -0.34400423297476512, 1,
    -0.12886974179601693, -0.07088389913493727, 1,
    -0.32673219839980272, 0.0073423113021146699, 1,
    0.10081859425106203, -0.40042980841505454, 1,
    0.42474862253847673, -0.46649946102251755, 1,
    0.029707085278643849, -0.14544601724556899, 1,
    -0.71579702910358556, 0.26259251903198055, 1,
};
static const double e8_x2[81] = {
    -0.32875449810637186, -0.059846472003237859, 1,
    -0.091273096312532262, -0.150039555952346, 1,
    -0.38731197490763064, -0.35841710721221481, 1,
    -3971513081318202, 0.057863241042209072, 1,
    0.20331486521479666, 0.015184972958933207, 1,
    -0.1194914204284942, -0.45004432644522863, 1,
    0.14071104800173623, -0.21030676401172516, 1,
    -0.093673585875545889, -0.61070890534877054, 1,
    0.0049783322073657862, 0.22347137310222445, 1,
    0.030486492921920148, -0.015995592422325663, 1,
    -0.059795989215277456, -0.24783999851577035, 1,
    -0.13308395183154584, -0.17704468670223289, 1,
    0.23615555014458359, -0.65443795312045749, 1,
    -0.072064738257120994, -0.19559750747222887, 1,
    -0.21752874613678688, -0.030003713458781091, 1,
    -0.27274256696417964, 0.078816722977238171, 1,
    -0.70785637823431224, 0.53360419406289727, 1,
    0.24424975544549601, -0.17181626043377532, 1,
    -0.016171687429071942, 0.01262120153162319, 1,
    -0.13369266562189167, -0.083435508343548459, 1,
    -0.28515560327009709, -0.37985280341476602, 1,
    -0.1204637525394863, -0.1365085450163733, 1,
    -0.28759869575320179, -0.054727413914180852, 1,
    0.066472223123114738, -0.45220759714915193, 1,
    0.35386690711304969, -0.52568519117646018, 1,
    0.016658950539380404, -0.21429382743596734, 1,
    -0.58230072227609242, 0.18060839604331486, 1,
};

START_TEST(test_8pt_outlier_status)
{
    double E[9];
    static const int ok[] = {CPOSE_ERR_TOO_FEW_POINTS, CPOSE_ERR_NONFINITE, CPOSE_ERR_DEGENERATE, 0};
    int r = cpose_essential_8pt(e8_x1, e8_x2, 27, E);
    ck_assert_msg(documented(r, ok), "cpose_essential_8pt returned undocumented status %d (%s)", r, cpose_status_str(r));
    if (r >= 0)
        for (int i = 0; i < 9; ++i) ck_assert(isfinite(E[i]));
}
END_TEST

/* Algebraic error with finite input whose products overflow: returned CPOSE_OK with eta = NaN
 * (x2[2] * E[2][0] * x1[0] = 0 * 1e300 * 1e16) and with eta = +Inf (data x 1e150). */
START_TEST(test_algebraic_error_overflow)
{
    const double x1[3] = {1e16, 0, 1}, x2[3] = {1e16, 0, 0}, E[9] = {0, 0, 0, 0, 0, 0, 1e300, 0, 0};
    double eta = 0;
    int r = cpose_relpose_algebraic_error(x1, x2, 1, E, &eta);
    ck_assert_msg(r < 0 || isfinite(eta), "status %d with eta = %g", r, eta);
    const double y1[6] = {1e150, 2e150, 1e150, -1e150, 0.5e150, 1e150}, y2[6] = {1.1e150, 2e150, 1e150, -1e150, 0.4e150, 1e150};
    const double E2[9] = {0, -1, 0.2, 1, 0, -0.3, -0.1, 0.3, 0};
    r = cpose_relpose_algebraic_error(y1, y2, 2, E2, &eta);
    ck_assert_msg(r < 0 || isfinite(eta), "status %d with eta = %g (data x 1e150)", r, eta);
}
END_TEST

/* gP3P (Plücker) on finite data with moments up to 2.6e40 and directions down to 1e-309 (fuzz_gp3p,
 * entry gp3p): returned CPOSE_ERR_NO_CONVERGENCE, not documented in gp3p.h (INVALID_ARG, NONFINITE,
 * DEGENERATE). */
START_TEST(test_gp3p_no_convergence_status)
{
    const double pw[9] = {1.1576286962660205, -0.688507080078125, -52,
                          1.0297286228395607e-267, 3.5751381806148664e-57, -2.8998989288783497e-204,
                          -0.982940673828125, -1.6502718473409861, -1e-300};
    const double d[9] = {8.1277137244606129e-309, 9.7627212357831812e-309, -0.67340087890625,
                         5.3787595652865774e-249, 1.7814196552505783e-308, -85,
                         0.15539425881673663, 1.5503068970254389e-308, 2.6422086335047525e-260};
    const double m[9] = {5.9798683873836648e-290, -0.39347123801594897, -5.7044030255609328e-309,
                         9.8122690910698485e-309, 4.6047766118168324e-127, 0,
                         -1.8495460434533268e-259, -2.6422086335047528e+40, 1.0877598272202254};
    static const int ok[] = {CPOSE_ERR_INVALID_ARG, CPOSE_ERR_NONFINITE, CPOSE_ERR_DEGENERATE, 0};
    cpose_pose P[8];
    int r = cpose_gp3p(pw, d, m, P);
    ck_assert_msg(documented(r, ok), "cpose_gp3p returned undocumented status %d (%s)", r, cpose_status_str(r));
    for (int q = 0; q < r; ++q) ck_assert(rot_err(P[q].R) <= 1e-9);
}
END_TEST

/* gP3P rays, octic root finder, three nearly collinear world points far from the origin (fuzz_gp3p,
 * entries gp3p_rays_octic and gp3p_rays_front_octic): returned CPOSE_ERR_BUFFER_TOO_SMALL, which
 * gp3p.h does not document (more candidate roots than the 8 output slots). */
START_TEST(test_gp3p_octic_buffer_status)
{
    const double pw[9] = {3053452016.537282, -1526726734.5639775, -1526725141.0052483,
                          2097151.1102591222, -1048576.0539587757, -1048574.9594816266,
                          2097154.3506624908, -1048579.3853905115, -1048574.4976812899};
    const double d[9] = {6641995.8724153442, -422485.43386460724, 12478399.842236085,
                         4308429.0216714833, -274044.49098581931, 8094289.9238644466,
                         3808625.1213004622, -242254.48711097174, 7155299.9173997343};
    const double o[9] = {-0.91627536954858668, -0.34156047853642968, -0.41015162786276566,
                         -1.0099738951283004, 1.4484188302855538, 2.3964949818611121,
                         1.3937782406094976, -0.14019195871569351, 0.72647315042314198};
    static const int ok[] = {CPOSE_ERR_INVALID_ARG, CPOSE_ERR_NONFINITE, CPOSE_ERR_DEGENERATE, 0};
    const unsigned flags[2] = {CPOSE_GP3P_OCTIC, CPOSE_GP3P_OCTIC | CPOSE_FRONT_ONLY};
    for (int f = 0; f < 2; ++f) {
        cpose_pose P[8];
        int r = cpose_gp3p_rays(pw, o, d, flags[f], P);
        ck_assert_msg(documented(r, ok), "flags %u: undocumented status %d (%s)", flags[f], r, cpose_status_str(r));
    }
}
END_TEST

/* P3P with one world point at 2e80 (fuzz_gp3p, entry p3p): a returned pose puts point 0 off its
 * bearing by 18% of the scene scale. */
START_TEST(test_p3p_huge_point)
{
    const double pw[9] = {255.83962672920023, 9.9999999999999997e-155, 3968.0678964789422,
                          255.25014273983342, -126.61110760411191, 3967.6302511749163,
                          -2.0922094702622636e+80, 1.0423772826768637e+80, 1.0462052417729719e+80};
    const double b[9] = {-7.5365868476706837, 311.63264905445124, 1529.8607775931409,
                         -4.2880913494395241, 255.14233754297211, 1257.7966821886528,
                         -3.1544377744846668, 138.68272442396767, 680.15821822972953};
    static const int ok[] = {CPOSE_ERR_DEGENERATE, CPOSE_ERR_NONFINITE, 0};
    cpose_pose P[4];
    int r = cpose_p3p(pw, b, P);
    ck_assert_msg(documented(r, ok), "p3p returned undocumented %d", r);
    for (int q = 0; q < r; ++q)
        for (int i = 0; i < 3; ++i) {
            double pc[3], c[3];
            cpose_mat3_vec(P[q].R, pw + 3 * i, pc);
            for (int k = 0; k < 3; ++k) pc[k] += P[q].t[k];
            cpose_vec3_cross(pc, b + 3 * i, c);
            double s = cpose_vec3_norm(c) / (cpose_vec3_norm(pc) * cpose_vec3_norm(b + 3 * i));
            ck_assert_msg(s <= 1e-6, "pose %d: point %d off its bearing (sin = %.3e)", q, i, s);
        }
}
END_TEST

/* gP3P rays, PEP14 route (with CPOSE_GP3P_POLISH), finite data spanning 1e-310 ... 1e137 (fuzz_gp3p,
 * entry gp3p_rays_pep14_polish): returned CPOSE_ERR_SINGULAR, not documented in gp3p.h. */
START_TEST(test_gp3p_pep14_singular_status)
{
    const double pw[9] = {0.40161196182173747, 4, -0.77159987929130558,
                          -5.6365989627457076e-309, 5.1382739599059062e+77, -2.7535669869950993e+128,
                          -9.2214126633491002e+136, 0.99188232421875, -4.1882993418119765e-310};
    const double d[9] = {-1.1937117960769683e-12, -2.2209628927549591e-237, -2.0273500950324459e-261,
                         1.1210098525951708e-63, -2.2116202386716892e-309, 1.2389197573434679e-308,
                         0, 114, -0.907135009765625};
    const double o[9] = {1e-08, -5.8774717541114375e-39, 10000000000000000,
                         -3.6378973527498511e-235, 4.0987171943337073e-220, 6.64480488422319e+53,
                         96, 2.3277294785181325e-234, 1};
    static const int ok[] = {CPOSE_ERR_INVALID_ARG, CPOSE_ERR_NONFINITE, CPOSE_ERR_DEGENERATE, 0};
    const unsigned flags[2] = {CPOSE_GP3P_PEP14 | CPOSE_GP3P_POLISH, CPOSE_GP3P_PEP14};
    for (int f = 0; f < 2; ++f) {
        cpose_pose P[8];
        int r = cpose_gp3p_rays(pw, o, d, flags[f], P);
        ck_assert_msg(documented(r, ok), "flags %u: undocumented status %d (%s)", flags[f], r, cpose_status_str(r));
    }
}
END_TEST

/* gP3P with a moment of -1e300 on a line of direction ~5e125 (fuzz_gp3p, entry gp3p,
 * regressions/gp3p/gp3p-8e22280aed5e): |m / |d||^2 overflowed to Inf, so the Plücker test d . m = 0
 * (relative to |m|) passed, the parallel part of m was projected away, and a pose off that line by
 * 100 % came back with success. Now: a documented error, or poses on all three lines. */
START_TEST(test_gp3p_overflowing_moment)
{
    const double pw[9] = {52, 5.4999856603348683e+125, 5.4999856603348683e+125,
                          5.4999856603348683e+125, 5.4999856603348683e+125, 1.4079963290457263e+128,
                          2.0400623205996867e+24, 1.2458993688871959e-205, 5.4999856603348683e+125};
    const double d[9] = {5.4999856603348683e+125, 3.75, 1.690315173915323e-317,
                         5.4999856603348683e+125, 5.4999856603348683e+125, 2.3622258539607224e+135,
                         7.1175030465470268e-38, 2.7234680864278366e+29, 2.9828686326709074e+88};
    const double m[9] = {-1.0000000000000001e+300, 3.9994278649507171e+110, -76,
                         9.9999999999999997e-155, -1.9416222598998952e-249, 49,
                         -1.1880155640590937, -1.4822633381466785, -6.5701758742626609e-299};
    static const int ok[] = {CPOSE_ERR_INVALID_ARG, CPOSE_ERR_NONFINITE, CPOSE_ERR_DEGENERATE, 0};
    cpose_pose P[8];
    int r = cpose_gp3p(pw, d, m, P);
    ck_assert_msg(r >= 0 || documented(r, ok), "undocumented status %d (%s)", r, cpose_status_str(r));
    /* every returned pose: each world point on its line, |(R p + t) x d - m| small against |m| */
    for (int q = 0; q < r; ++q)
        for (int i = 0; i < 3; ++i) {
            double pc[3], c[3];
            cpose_mat3_vec(P[q].R, pw + 3 * i, pc);
            for (int k = 0; k < 3; ++k) pc[k] += P[q].t[k];
            double dn = cpose_vec3_norm(d + 3 * i), u[3] = {d[3 * i] / dn, d[3 * i + 1] / dn, d[3 * i + 2] / dn};
            cpose_vec3_cross(pc, u, c);
            double e = 0, mm = 0;
            for (int k = 0; k < 3; ++k) {
                double mk = m[3 * i + k] / dn;
                e = fmax(e, fabs(c[k] - mk));
                mm = fmax(mm, fabs(mk));
            }
            ck_assert_msg(e <= 1e-6 * fmax(mm, cpose_vec3_norm(pc)), "pose %d: point %d off its line (%.3e)", q, i, e);
        }
}
END_TEST

/* Three nearly parallel rays (1.4e-7 rad) with coordinates of 1e16 (fuzz_gp3p, entry gp3p_rays,
 * regressions/gp3p/gp3p_rays-nearparallel-7a1c, finding 19): the solver's incidence test was relative
 * to the distance from its normalised frame's origin, the lines' nearest point, which is ~1e23 away
 * for such lines, and a pose off its line by 4e-5 of the caller's scale passed. Every returned pose
 * must meet the incidence tolerance (1e-9) relative to the caller's scale, on both routes. */
START_TEST(test_gp3p_nearly_parallel_far_lines)
{
    const double pw[9] = {-3.3557883479112296, 1e16, 1e16, 3, 1e16, 9.9999999999999997e-155,
                          9.9999999999999997e-155, 1, 1e16};
    const double d[9] = {0, 1e16, 0, -1e-300, 1e154, 1e-300, 0, 1e8, -14};
    const double o[9] = {2, 1e16, 1e16, 1e16, 2, 1e16, 3, 1e16, 9.9999999999999997e-155};
    static const unsigned flags[] = {0u, CPOSE_GP3P_PEP14, CPOSE_FRONT_ONLY};
    for (int f = 0; f < 3; ++f) {
        cpose_pose P[8];
        int r = cpose_gp3p_rays(pw, o, d, flags[f], P);
        ck_assert_msg(r >= 0 || r == CPOSE_ERR_DEGENERATE || r == CPOSE_ERR_NO_CONVERGENCE, "status %d", r);
        for (int q = 0; q < r; ++q)
            for (int i = 0; i < 3; ++i) {
                double pc[3], u[3], c[3], mh[3];
                cpose_mat3_vec(P[q].R, pw + 3 * i, pc);
                for (int k = 0; k < 3; ++k) pc[k] += P[q].t[k];
                double dn = cpose_vec3_norm(d + 3 * i);
                for (int k = 0; k < 3; ++k) u[k] = d[3 * i + k] / dn;
                cpose_vec3_cross(o + 3 * i, u, mh);
                cpose_vec3_cross(pc, u, c);
                double e[3] = {c[0] - mh[0], c[1] - mh[1], c[2] - mh[2]};
                double scale = cpose_vec3_norm(pc) + cpose_vec3_norm(mh) + cpose_vec3_norm(pw + 3 * i) +
                               cpose_vec3_norm(P[q].t);
                ck_assert_msg(cpose_vec3_norm(e) <= 1e-9 * scale, "flags %u pose %d: point %d off its line by %.3e of %.3e",
                              flags[f], q, i, cpose_vec3_norm(e), scale);
            }
    }
}
END_TEST

/* Finite data spanning 1e52 .. 1e-317 (fuzz_gp3p, entry gp3p_rays_front_pep14, finding 20,
 * regressions/gp3p/gp3p_rays_front_pep14-overflow-c29a): the PEP14 route's quadric coefficients
 * overflowed and its root finder's NONFINITE was returned, a status gp3p.h reserves for NaN/Inf input
 * (the default route said DEGENERATE). Every route must give DEGENERATE here (or valid poses). */
START_TEST(test_gp3p_pep14_overflowing_quadrics)
{
    const double pw[9] = {-1.8545827788744365e+52, -4.3180364477554958e+42, 1.0657470908001945e-255,
                          -4.3180364477547035e+42, -7.9899634193690931e+38, -4.3180343915734909e+42,
                          1.4790258265824722e-316, 4.9272298362694002e-287, 3.9050514917946107e-88};
    const double d[9] = {-1.2216096266483397e-308, 4.6259288482643666e-312, 2.0013595281862742,
                         0.568603515625, -1.2216096266483397e-308, 1.1842377851556779e-309,
                         3.8720648027934668e-309, -5.2376795692486984e+39, 7.0586071876918043e-317};
    const double o[9] = {3.4766799192933853e-310, 2.0069293625751226e-308, 2.0069293625751226e-308,
                         2.0069293625750752e-308, 2.0559671374956353e-308, -77, -77, -77, -77};
    static const unsigned flags[] = {0u, CPOSE_FRONT_ONLY, CPOSE_GP3P_PEP14, CPOSE_GP3P_PEP14 | CPOSE_FRONT_ONLY,
                                     CPOSE_GP3P_PEP14 | CPOSE_GP3P_POLISH, CPOSE_GP3P_OCTIC | CPOSE_FRONT_ONLY};
    for (int f = 0; f < 6; ++f) {
        cpose_pose P[8];
        int r = cpose_gp3p_rays(pw, o, d, flags[f], P);
        ck_assert_msg(r == CPOSE_ERR_DEGENERATE, "flags %u: status %d (%s)", flags[f], r, cpose_status_str(r));
    }
}
END_TEST

/* cpose_eig on an O(1) matrix with entries of 1e-300 and subnormals (fuzz_linalg, entry eig,
 * regressions/linalg/eig-tiny-entries-*): the negligible entries steered the balancing to scalings
 * of 2^+-500 and the eigenvector of lambda = pi came back with residual 0.13 |A| (linalg.h promises
 * <= 4e-14 |A|_F). Entries below eps^2 max|a_ij| are now zero to the backward error. */
START_TEST(test_eig_tiny_entries)
{
    const double A[49] = {
        3.141592653589793, 0.16968163568530023, 1.3221744917196108, 3.0, 0.5, 3.0, 0.0,
        -5e-324, -5e-324, -5e-324, -5e-324, -5e-324, -5e-324, 7.875,
        -5e-324, -5e-324, -1.0, -5e-324, -5e-324, -5e-324, -5e-324,
        -5e-324, -0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        0.0, -1e-300, 3.0, -5e-324, -0.0933538865857682, 3.0, -5e-324,
        -5e-324, -5e-324, -5e-324, -1.0, -5e-324, -5e-324, -5e-324,
        3.0, -5e-324, -1e-300, -0.0, -5e-324, -5e-324, -5e-324};
    double wr[7], wi[7], V[49], fro = 0.0;
    for (int i = 0; i < 49; ++i) fro += A[i] * A[i];
    fro = sqrt(fro);
    ck_assert_int_eq(cpose_eig(A, 7, wr, wi, V), CPOSE_OK);
    for (int j = 0; j < 7; ++j) {
        if (wi[j] != 0.0) continue;
        double r2 = 0.0;
        for (int i = 0; i < 7; ++i) {
            double s = -wr[j] * V[7 * i + j];
            for (int k = 0; k < 7; ++k) s += A[7 * i + k] * V[7 * k + j];
            r2 += s * s;
        }
        ck_assert_msg(sqrt(r2) <= 4e-14 * fro, "eigenpair %d (lambda %.17g): residual %.3e", j, wr[j], sqrt(r2));
    }
}
END_TEST

/* cpose_eig on a structured 16x16 O(1) matrix (fuzz_linalg, entry eig, regressions/linalg/
 * eig-structured-1169101d; 11-fold defective eigenvalue 0, geometric multiplicity 4): the QR
 * deflation test fell back on eps times the norm of the whole Hessenberg matrix where two diagonal
 * entries were zero, and the balancing had grown entries outside the active window to 3e19, so the
 * subdiagonal 0.1 of the block of -1.17, 0.23 +- 0.14i was dropped: eigenvalues -1.41, 0.71, 0 with
 * success (values only), and an eigenvector with residual 0.13 |A| (then NO_CONVERGENCE). Oracle:
 * the power sums sum_j lambda_j^k = tr(A^k), k = 1..4, which a backward-stable eigenvalue set meets
 * to ~k n eps ||A||_F^k, defective eigenvalues included; and the eigenpair residuals of linalg.h. */
START_TEST(test_eig_structured_deflation)
{
    enum { N = 16 };
    static const struct { int i, j; double v; } ent[] = {
        {0, 5, -0.86928957279233399}, {1, 11, -2.3334428807713552}, {1, 15, -0.44671852454358096},
        {2, 0, -0.0066897530496032049}, {2, 1, -0.25654461496802716}, {2, 2, -0.7052424521621139},
        {2, 3, -0.53882961589185885}, {2, 4, 0.99999999999999989}, {2, 5, 0.99999999999999989},
        {2, 6, 0.99999999999999989}, {2, 7, 0.99999999999999989}, {2, 9, -2.2250738585072014e-308},
        {3, 6, -0.52331230948920626}, {3, 7, -0.32642518924533814}, {4, 8, 0.0}, {4, 9, 0.0}, {4, 10, 0.0},
        {4, 11, 0.87339903920701678}, {5, 9, 0.0}, {5, 10, 0.0}, {5, 11, 0.0}, {5, 12, 1.053692769324702},
        {5, 13, 0.99999999999999989}, {5, 14, 0.99999999999999989}, {5, 15, 0.99999999999999989},
        {6, 0, 0.99999999999999989}, {6, 1, 0.99999999999999989}, {6, 2, 0.99999999999999989},
        {6, 3, 0.99999999999999989}, {6, 4, 0.0}, {6, 5, 0.0}, {6, 6, 0.0}, {6, 7, 0.0}, {6, 8, 0.0},
        {6, 9, 0.0}, {6, 10, 0.0}, {6, 11, 0.0}, {6, 12, 0.99999999999999989}, {6, 13, 0.99999999999999989},
        {6, 14, 0.99999999999999989}, {6, 15, 0.99999999999999989}, {7, 0, 0.99999999999999989},
        {7, 1, 0.99999999999999989}, {7, 2, 9.9999999999999997e-155}, {9, 3, -2.2250738585072014e-308},
        {9, 7, -1.4109138321276657}, {9, 8, -7.25}, {10, 7, 10.375}, {12, 11, 2}, {12, 12, 0.4017213414728158},
        {12, 13, -1e-300}, {12, 14, 0.0}, {12, 15, 0.0}, {13, 0, 0.0}, {13, 1, 0.0}, {13, 2, 0.0},
        {13, 3, 0.0}, {13, 4, 0.0}, {13, 11, -1}, {13, 12, 5e-324}, {13, 13, -0.71779283616872425},
        {14, 5, 9.9999999999999998e-17}, {14, 11, -2.2250738585072014e-308}};
    double A[N * N], P[N * N], Q[N * N], wr[N], wi[N], wr2[N], wi2[N], V[N * N], fro = 0.0;
    for (int i = 0; i < N * N; ++i) A[i] = -5e-324; /* the fuzz fill: the rest are -DBL_TRUE_MIN */
    for (size_t e = 0; e < sizeof ent / sizeof ent[0]; ++e) A[N * ent[e].i + ent[e].j] = ent[e].v;
    for (int i = 0; i < N * N; ++i) fro += A[i] * A[i];
    fro = sqrt(fro);
    ck_assert_int_eq(cpose_eig(A, N, wr, wi, NULL), CPOSE_OK);
    ck_assert_int_eq(cpose_eig(A, N, wr2, wi2, V), CPOSE_OK);
    for (int j = 0; j < N; ++j) ck_assert(wr2[j] == wr[j] && wi2[j] == wi[j]);
    memcpy(P, A, sizeof P); /* P = A^k */
    for (int k = 1; k <= 4; ++k) {
        if (k > 1) {
            for (int i = 0; i < N; ++i)
                for (int j = 0; j < N; ++j) {
                    double s = 0.0;
                    for (int l = 0; l < N; ++l) s += P[N * i + l] * A[N * l + j];
                    Q[N * i + j] = s;
                }
            memcpy(P, Q, sizeof P);
        }
        double tr = 0.0, sum = 0.0;
        for (int i = 0; i < N; ++i) tr += P[N * i + i];
        for (int j = 0; j < N; ++j) { /* Re (wr + i wi)^k */
            double re = 1.0, im = 0.0;
            for (int p = 0; p < k; ++p) {
                double t = re * wr[j] - im * wi[j];
                im = re * wi[j] + im * wr[j];
                re = t;
            }
            sum += re;
        }
        ck_assert_msg(fabs(sum - tr) <= 10.0 * k * N * DBL_EPSILON * pow(fro, k),
                      "power sum k = %d: sum lambda^k %.17g, tr A^k %.17g", k, sum, tr);
    }
    for (int j = 0; j < N; ++j) {
        if (wi[j] != 0.0) continue;
        double r2 = 0.0;
        for (int i = 0; i < N; ++i) {
            double s = -wr[j] * V[N * i + j];
            for (int k = 0; k < N; ++k) s += A[N * i + k] * V[N * k + j];
            r2 += s * s;
        }
        ck_assert_msg(sqrt(r2) <= 4e-14 * fro, "eigenpair %d (lambda %.17g): residual %.3e", j, wr[j], sqrt(r2));
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("fuzz_regressions");
    TCase *tc = tcase_create("fuzz_regressions");
    tcase_add_test(tc, test_p3p_far_point);
    tcase_add_test(tc, test_8pt_outlier_status);
    tcase_add_test(tc, test_algebraic_error_overflow);
    tcase_add_test(tc, test_gp3p_no_convergence_status);
    tcase_add_test(tc, test_gp3p_octic_buffer_status);
    tcase_add_test(tc, test_p3p_huge_point);
    tcase_add_test(tc, test_gp3p_pep14_singular_status);
    tcase_add_test(tc, test_gp3p_overflowing_moment);
    tcase_add_test(tc, test_gp3p_nearly_parallel_far_lines);
    tcase_add_test(tc, test_gp3p_pep14_overflowing_quadrics);
    tcase_add_test(tc, test_eig_tiny_entries);
    tcase_add_test(tc, test_eig_structured_deflation);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
