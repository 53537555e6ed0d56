/* The b- and d-file harnesses: the table reader, peaks along every branch, a plot. */
#include "fuzz.h"

static void fuzz_table(const char *name, const uint8_t *data, size_t size)
{
    char path[1024];
    if (!fuzz_file(name, data, size, path, sizeof path))
        return;
    rc_error err;
    rc_table *t = rc_table_read(path, &err);
    if (!t)
        return;
    if (t->kind != 'b' && t->kind != 'd')
        abort();
    for (int b = 0; b < t->nbranch; b++) {
        rc_peak pk[3];
        int r0 = t->branch_start[b], r1 = t->branch_start[b + 1] - 1;
        for (int c = 0; c < rc_table_branch_ncol(t, b); c++) /* branches may differ */
            if (rc_table_peaks(t, 0, c, r0, r1, 0.05, pk, 3) > 3 ||
                rc_table_branch_column(t, b, t->branch_names[b][c]) < 0)
                abort();
    }
    rc_table_free(t);
    rc_plot *pl = rc_plot_create();
    if (pl && !rc_plot_add_branch_file(pl, path) && !rc_plot_set_output(pl, "fuzz.svg"))
        free(rc_plot_script(pl));
    rc_plot_free(pl);
}
