/* cpose/cpose.h - umbrella header: camera pose estimation in C99 (no heap, no globals, no I/O). */
#ifndef CPOSE_H
#define CPOSE_H

#include "types.h"
#include "linalg.h"
#include "gp3p.h"
#include "homography.h"
#include "relpose.h"
#include "sdp.h"

#endif /* CPOSE_H */
