/* LIN (paper Section IV-A, items 1-2): 8-point for n >= 8, 7-point for n = 7, then the (R, t) of the
 * essential matrix that keeps the points in front of both cameras. */
#include "relpose_internal.h"

int cpose__relpose_lin_sqrt(const double Rd[81], const double *x1, const double *x2, size_t n,
                            cpose_relpose_result *res)
{
    if (n == 7) return cpose_relpose_7pt(x1, x2, CPOSE_RELPOSE_7PT_SINGULAR_VALUES, res);
    double E[9];
    int st = cpose__essential_8pt_sqrt(Rd, E);
    if (st < 0) return res->status = st;
    cpose_pose p;
    int cnt = cpose__relpose_pose_from_essential(E, x1, x2, n, &p);
    if (cnt < 0) return res->status = cnt;
    st = cpose__relpose_finish(Rd, &p, 0, res);
    if (st < 0) return st;
    /* no majority in front: res keeps the best branch, flagged as not validated */
    if (2 * (size_t)cnt <= n) res->status = CPOSE_ERR_NO_SOLUTION;
    return res->status;
}

int cpose_relpose_lin(const double *x1, const double *x2, size_t n, cpose_relpose_result *res)
{
    if (!res) return CPOSE_ERR_INVALID_ARG;
    res->status = CPOSE_ERR_INVALID_ARG;
    int st = cpose__relpose_check_input(x1, x2, n, 7);
    if (st < 0) return res->status = st;
    double Rd[81];
    cpose__relpose_data_sqrt(x1, x2, n, Rd);
    return cpose__relpose_lin_sqrt(Rd, x1, x2, n, res);
}
