/* Tiny reader for the demo's plain-text formats (see data/README.md): comma-separated numbers,
 * '#' comment lines, "name,v1,..." directive lines, and one header line of column names. */
#ifndef CPOSE_DEMO_CSVIO_H
#define CPOSE_DEMO_CSVIO_H

#include <stddef.h>

typedef struct {
    double *v;          /* rows * cols values, row-major */
    size_t rows, cols;
    /* up to 16 directive lines "name,v1,v2,..." (K1, K2, R, t, ...) */
    int ndir;
    char dname[16][32];
    double dval[16][16];
    int dcount[16];
} demo_table;

/* Returns 0 on success; prints a message and returns -1 on failure. */
int demo_read_table(const char *path, size_t expected_cols, demo_table *t);
void demo_free_table(demo_table *t);
/* Values of directive `name`, or NULL; *count receives how many. */
const double *demo_directive(const demo_table *t, const char *name, int *count);

#endif
