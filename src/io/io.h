/*
 * io — branch, solution and diagnostics files; reading solutions for restarts.
 *
 * For a run called NAME in directory DIR:
 *   DIR/b.NAME  one row per point; '#' header lines, the last naming every column:
 *               BR PT TY LAB <parameters> [PERIOD] L2 <monitors> STAB MU
 *               and the one before it ("# units: ...") giving each column's unit ("-": none)
 *   DIR/s.NAME  one block per labelled point (label, type, parameters, NTST, NCOL, period,
 *               mesh and the solution rows tau u_1 .. u_n y_1 .. y_m, the outputs y at time
 *               t = tau * period); blocks are separated by two blank lines, so gnuplot's
 *               `index` selects them
 *   DIR/d.NAME  per point: Newton iterations, step, arclength, NTST and all multipliers
 *               (eigenvalues for equilibria), and the reason of an MX
 * Rows are appended and flushed point by point, so an interrupted run keeps every completed
 * point. No non-finite value is ever written (such a point is refused with an error).
 * See doc/files.md for the exact formats.
 */
#ifndef RC_IO_H
#define RC_IO_H

#include <stdio.h>

#include "../base/base.h"
#include "../coll/coll.h"
#include "../cont/cont.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rc_output rc_output;

enum {
    RC_OUTPUT_CREATE = 0,  /* fail when a file exists */
    RC_OUTPUT_REPLACE = 1, /* replace existing files */
    RC_OUTPUT_APPEND = 2   /* append a new branch to existing ridecont files */
};

/* Opens DIR/{b,s,d}.NAME for a run of `c` on `sys` (both borrowed; call after rc_cont_start
 * has succeeded or from the first callback: the columns come from c). mode is RC_OUTPUT_*.
 * Returns NULL on failure with the reason in err. */
rc_output *rc_output_open(const char *dir, const char *name, const rc_system *sys,
                          const rc_cont *c, int mode, rc_error *err);
/* Writes one point to the three files (s only when labelled) and flushes them. */
int rc_output_point(rc_output *o, const rc_point *p);
/* Closes the files. NULL is a no-op. */
void rc_output_close(rc_output *o);
/* The label written for the point's label (labels continue across appended branches). */
int rc_output_label(const rc_output *o, int label);
/* Path of file 'b', 's' or 'd'. */
const char *rc_output_path(const rc_output *o, char which);
/* Records the run's description (model, command line) for the headers; call before the first
 * point. */
void rc_output_set_note(rc_output *o, const char *note);

/* Reads the solution with `label` from an s-file. *type receives its point type, *branch its
 * branch. Returns 0, or an error with "file:line: message" in err. */
int rc_io_read_solution(const char *path, int label, rc_sol **sol, int *type, int *branch,
                        const rc_system *sys, rc_error *err);
/* The labels in an s-file (up to max) and their count; negative on error. */
int rc_io_list_labels(const char *path, int *labels, int *types, int max, rc_error *err);

/* A branch file read back: column names and rows (for plotting and tests). */
typedef struct rc_table {
    int ncol, nrow;
    char **names;  /* ncol names */
    char **units;  /* ncol units ("" when none) */
    char *units_line;
    double *v;     /* nrow x ncol, row-major; TY is stored as its type code, -1 if unknown */
    int *branch_start; /* row index where each branch starts (nbranch + 1 entries) */
    int nbranch;
    char model[256];
} rc_table;

rc_table *rc_table_read(const char *path, rc_error *err);
void rc_table_free(rc_table *t);
/* Column index by name (case-insensitive) or by 1-based number given as a string; -1 if none. */
int rc_table_column(const rc_table *t, const char *name);

#ifdef __cplusplus
}
#endif
#endif
