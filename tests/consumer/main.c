/* Downstream smoke test: compiles against the installed headers and library only. */
#include <cpose/cpose.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

int main(void)
{
    double A[9] = {4, 1, 0, 1, 3, 0, 0, 0, 2}, w[3], V[9];
    if (strcmp(cpose_version(), CPOSE_VERSION_STRING) != 0) return 1;
    if (cpose_sym3_eig(A, w, V) != CPOSE_OK) return 2;
    /* eigenvalues of the 2x2 block: (7 +- sqrt 5) / 2, and 2 */
    if (fabs(w[0] - 2.0) > 1e-14 || fabs(w[2] - (7.0 + sqrt(5.0)) / 2.0) > 1e-14) return 3;
    printf("consumer ok: cpose %s, %s\n", cpose_version(), cpose_status_str(CPOSE_ERR_DEGENERATE));
    return 0;
}
