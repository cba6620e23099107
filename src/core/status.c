/* Status strings and version: the only "core" module, shared by every solver. */
#include <cpose/types.h>

const char *cpose_status_str(int status)
{
    if (status >= 0) return "ok";
    switch (status) {
    case CPOSE_ERR_INVALID_ARG: return "invalid argument (NULL pointer, size or option out of range)";
    case CPOSE_ERR_NONFINITE: return "non-finite input (NaN or Inf)";
    case CPOSE_ERR_DEGENERATE: return "degenerate geometry";
    case CPOSE_ERR_NO_CONVERGENCE: return "iteration did not converge";
    case CPOSE_ERR_BUFFER_TOO_SMALL: return "output buffer too small";
    case CPOSE_ERR_TOO_FEW_POINTS: return "too few points for this method";
    case CPOSE_ERR_NO_SOLUTION: return "no solution passed validation";
    case CPOSE_ERR_SINGULAR: return "singular matrix";
    case CPOSE_ERR_NOT_SUPPORTED: return "not supported in this build";
    default: return "unknown error";
    }
}

const char *cpose_version(void) { return CPOSE_VERSION_STRING; }

int cpose_version_number(void)
{
    return CPOSE_VERSION_MAJOR * 10000 + CPOSE_VERSION_MINOR * 100 + CPOSE_VERSION_PATCH;
}
