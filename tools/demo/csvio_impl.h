/* Implementation of csvio.h, included once by the demo (tools/ programs are single files). */
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csvio.h"

int demo_read_table(const char *path, size_t expected_cols, demo_table *t)
{
    FILE *f = fopen(path, "r");
    char line[4096];
    size_t cap = 0;
    memset(t, 0, sizeof *t);
    if (!f) {
        fprintf(stderr, "cannot open %s\n", path);
        return -1;
    }
    t->cols = expected_cols;
    while (fgets(line, sizeof line, f)) {
        char *p = line;
        while (isspace((unsigned char)*p)) ++p;
        if (*p == '\0') continue;
        if (*p == '#') continue;
        if (isalpha((unsigned char)*p) || *p == '_') {
            /* "name,v1,v2,..." is a directive (K1, R, t, ...); a line of names only is the header */
            char *q = p;
            int k = 0;
            size_t len = 0;
            while (q[len] && q[len] != ',' && !isspace((unsigned char)q[len])) ++len;
            q += len;
            while (*q == ',' || isspace((unsigned char)*q)) ++q;
            if (t->ndir < 16 && len < 32) {
                while (k < 16) {
                    char *end;
                    double x = strtod(q, &end);
                    if (end == q) break;
                    t->dval[t->ndir][k++] = x;
                    q = end;
                    while (*q == ',' || isspace((unsigned char)*q)) ++q;
                }
            }
            if (k > 0) {
                memcpy(t->dname[t->ndir], p, len);
                t->dname[t->ndir][len] = '\0';
                t->dcount[t->ndir++] = k;
            }
            continue;
        }
        if (t->rows == cap) {
            cap = cap ? 2 * cap : 256;
            double *nv = realloc(t->v, cap * t->cols * sizeof *nv);
            if (!nv) { fclose(f); demo_free_table(t); return -1; }
            t->v = nv;
        }
        for (size_t c = 0; c < t->cols; ++c) {
            char *end;
            t->v[t->rows * t->cols + c] = strtod(p, &end);
            if (end == p) {
                fprintf(stderr, "%s: row %zu has fewer than %zu numbers\n", path, t->rows + 1, t->cols);
                fclose(f);
                demo_free_table(t);
                return -1;
            }
            p = end;
            while (*p == ',' || isspace((unsigned char)*p)) ++p;
        }
        t->rows++;
    }
    fclose(f);
    return 0;
}

void demo_free_table(demo_table *t)
{
    free(t->v);
    t->v = NULL;
    t->rows = 0;
}

const double *demo_directive(const demo_table *t, const char *name, int *count)
{
    for (int i = 0; i < t->ndir; ++i)
        if (strcmp(t->dname[i], name) == 0) {
            if (count) *count = t->dcount[i];
            return t->dval[i];
        }
    return NULL;
}
