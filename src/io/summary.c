/* io — branch summaries: peaks of a column along a branch. */
#include <math.h>
#include <stdlib.h>

#include "io.h"

static int by_y_desc(const void *a, const void *b)
{
    double ya = ((const rc_peak *)a)->y, yb = ((const rc_peak *)b)->y;
    return (ya < yb) - (ya > yb);
}

int rc_table_peaks(const rc_table *t, int xc, int yc, int r0, int r1, double min_rel,
                   rc_peak *out, int max)
{
    if (!t || xc < 0 || yc < 0 || xc >= t->ncol || yc >= t->ncol || r0 < 0 || r1 >= t->nrow ||
        r1 < r0 || max <= 0)
        return 0;
    const double *v = t->v;
    int nc = t->ncol;
#define Y(r) v[(size_t)(r) * nc + yc]
    double lo = INFINITY, hi = -INFINITY;
    for (int r = r0; r <= r1; r++) {
        lo = fmin(lo, Y(r));
        hi = fmax(hi, Y(r));
    }
    double range = hi - lo;
    int n = 0;
    rc_peak *all = malloc(sizeof *all * (size_t)(r1 - r0 + 1));
    if (!all)
        return 0;
    for (int r = r0; r <= r1; r++) {
        double y = Y(r);
        /* a maximum: not below its neighbours, strictly above at least one (plateaus once) */
        int left_ok = r == r0 || Y(r - 1) < y;
        int right_ok = r == r1 || Y(r + 1) <= y;
        if (!left_ok || !right_ok)
            continue;
        double lmin = y, rmin = y;
        for (int k = r - 1; k >= r0 && Y(k) <= y; k--)
            lmin = fmin(lmin, Y(k));
        for (int k = r + 1; k <= r1 && Y(k) <= y; k++)
            rmin = fmin(rmin, Y(k));
        double prom = y - fmax(lmin, rmin);
        /* at a branch end the prominence is measured on the one side there is */
        if (r == r0)
            prom = y - rmin;
        if (r == r1)
            prom = y - lmin;
        if (range > 0 && prom < min_rel * range)
            continue;
        all[n].row = r;
        all[n].x = v[(size_t)r * nc + xc];
        all[n].y = y;
        all[n].prominence = prom;
        n++;
    }
#undef Y
    qsort(all, (size_t)n, sizeof *all, by_y_desc);
    int k = n < max ? n : max;
    for (int i = 0; i < k; i++)
        out[i] = all[i];
    free(all);
    return k;
}
