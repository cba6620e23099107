/* README quick start: pose of a 3-camera rig from three rays (built by the install test). */
#include <cpose/cpose.h>
#include <stdio.h>

int main(void)
{
    const double X[9] = {1, 0, 0,  0, 1, 0.5,  -1, -0.5, 1};       /* world points, one per row */
    const double o[9] = {0, 0, 0,  0.5, 0, 0,  -0.5, 0, 0};        /* ray origins (rig frame)  */
    const double d[9] = {0.9660254037844387, 0.3, 3.0,             /* ray directions           */
                         -0.9, 0.6660254037844386, 3.5,
                         -0.01602540378443873, -1.1330127018922194, 4.0};
    cpose_pose poses[8];
    int n = cpose_gp3p_rays(X, o, d, CPOSE_FRONT_ONLY, poses);
    if (n < 0) {
        fprintf(stderr, "gp3p failed: %s\n", cpose_status_str(n));
        return 1;
    }
    for (int i = 0; i < n; ++i)
        printf("pose %d: t = (%.6f, %.6f, %.6f)\n", i, poses[i].t[0], poses[i].t[1], poses[i].t[2]);
    return n > 0 ? 0 : 1;   /* the true pose is R = Rz(30 deg), t = (0.1, -0.2, 3) */
}
