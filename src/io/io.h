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
 * Rows are appended point by point, each row and each s block with a single write, b and d
 * before s: an interrupted run or a full disk keeps every completed row, and a failed write is
 * cut back to the last whole row or block. A run's files are locked (flock on the b-file)
 * while open: a second writer is refused. No non-finite value is ever written (such a point
 * is refused with an error).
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
/* The typed forms of rc_errmsg and rc_errstatus for an rc_output. */
const char *rc_output_errmsg(const rc_output *h);
int rc_output_status(const rc_output *h);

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
/* Adds one point to the three files (s only when labelled). Its b and d rows may be held
 * back: they are written with a labelled point's s block, once the hold time (0.1 s unless
 * set) has passed since the last write or 64 KiB are held, and by rc_output_flush,
 * rc_output_comment and rc_output_close; so a run killed outright (SIGKILL) loses at most
 * its last 0.1 s. */
int rc_output_point(rc_output *o, const rc_point *p);
/* Writes the rows held back; RC_OK, or the write's error (both files' held rows are then
 * dropped, and what part of them was written is cut off again). NULL is a no-op. */
int rc_output_flush(rc_output *o);
/* How long rows may be held back, in seconds (0: every point is written at once). */
void rc_output_set_hold(rc_output *o, double seconds);
/* Writes the rows held back (ignoring a failure: call rc_output_flush first to see it) and
 * closes the files. NULL is a no-op. */
void rc_output_close(rc_output *o);
/* The label written for the point's label (labels continue across appended branches). */
int rc_output_label(const rc_output *o, int label);
/* The BR number written for the point's branch number (numbers continue across appended
 * branches). */
int rc_output_branch(const rc_output *o, int br);
/* Path of file 'b', 's' or 'd'. */
const char *rc_output_path(const rc_output *o, char which);
/* What opening in append mode repaired (an incomplete block cut off the end of the s-file, a
 * "#!" line in the d-file says the same), "" when nothing. */
const char *rc_output_notice(const rc_output *o);
/* Records the run's description (model, command line) for the headers; call before the first
 * point. */
void rc_output_set_note(rc_output *o, const char *note);
/* Adds the line "#! text" to the d-file (control characters escaped), e.g. why a run ended. */
int rc_output_comment(rc_output *o, const char *text);

/* ---- reading (src/io/read.c) ---------------------------------------------------------------
 * One reader per format; the rules (what is accepted, what is refused) are in doc/files.md.
 * Arrays grow with the input; every malformed input is an error "file:line: what is wrong". */

/* Lines of a text file, one at a time. */
typedef struct rc_linereader rc_linereader;
/* Opens `path` (copied); NULL with the reason in err. */
rc_linereader *rc_linereader_open(const char *path, rc_error *err);
/* The next line without its end of line in *line (valid until the next call): 1, 0 at the end
 * of the file, or an error (a read error, a NUL byte in the line) recorded in err. */
int rc_linereader_next(rc_linereader *lr, const char **line, rc_error *err);
/* 1-based number of the current line. */
int rc_linereader_lineno(const rc_linereader *lr);
const char *rc_linereader_path(const rc_linereader *lr);
/* 1 when the current line ended with '\n' (0: the file ends in the middle of it). */
int rc_linereader_terminated(const rc_linereader *lr);
/* Byte offset just after the current line. */
long rc_linereader_offset(const rc_linereader *lr);
/* NULL is a no-op. */
void rc_linereader_close(rc_linereader *lr);

/* A positive label number (decimal, the whole text, no overflow): 0, or -1. */
int rc_io_parse_label(const char *s, int *label);
/* A finite x as printf's "%.{prec}e" (prec 0 .. 17) in the C locale into buf (len bytes,
 * truncated as snprintf does): the same characters, without printf where the rounding of the
 * digits is decided in double-double arithmetic (almost always; else by strfromd or snprintf,
 * in the caller's locale). The files' numbers are written with it. */
void rc_io_format_e(char *buf, size_t len, double x, int prec);

/* One s-file block as written, checked against its own header (counts, column ranges, names,
 * rows of `width` finite numbers). */
typedef struct rc_sblock {
    int label, type, branch, point, kind; /* type: RC_PT_*, kind: RC_PROBLEM_* */
    int n, npar, ntst, ncol, mult;
    double period;
    char **par_names; /* npar, in file order */
    double *par;      /* npar, in file order */
    double *mesh;     /* ntst + 1 */
    double tangent_period;
    double *tangent_par; /* npar in file order, or NULL: the block has no tangent */
    int width;           /* columns of a row: tau, n states, nout outputs, [n tangent] */
    int nout;
    int tan0;     /* 0-based first tangent column, -1 when none */
    char **names; /* nnames (= width) column names, names[0] = "tau" */
    int nnames;
    int nrow;  /* ntst * ncol + 1 (1 for an equilibrium) */
    double *v; /* nrow x width, row-major */
    int lineno;      /* line of the "#@ label=" header */
    long end_offset; /* byte offset after its last row */
} rc_sblock;

/* Reads the block with `label` (the first one with it). RC_ERR_NOTFOUND when there is none;
 * every block before it must be well formed. *out is the caller's (rc_sblock_free). */
int rc_sfile_read_block(const char *path, int label, rc_sblock **out, rc_error *err);
void rc_sblock_free(rc_sblock *b);

/* Every complete block of an s-file. A block the file ends inside (a run killed while writing
 * it) is not an error here: incomplete = 1, with its header line. */
typedef struct rc_sfile_index {
    int n;
    int *labels, *types; /* n each, in file order */
    int max_label;       /* 0 when none */
    int incomplete, incomplete_line;
    long complete_size; /* bytes up to the end of the last complete block's rows */
} rc_sfile_index;
rc_sfile_index *rc_sfile_scan(const char *path, rc_error *err);
void rc_sfile_index_free(rc_sfile_index *x);

/* When the s-file ends inside a block, cuts that block off (and restores the blank lines that
 * end the block before it); note (len bytes, may be NULL) receives a one-line description of
 * what was dropped, "" when nothing was. A missing file is not an error. */
int rc_sfile_drop_incomplete_tail(const char *path, char *note, size_t len, rc_error *err);

/* Reads the solution with `label` from an s-file (rc_sfile_read_block) for `sys` (NULL: no
 * check, parameters in file order). *tangent (NULL: not needed) receives the branch direction
 * stored with it, or NULL when the block has none (older files); *type its point type,
 * *branch (NULL: not needed) its branch. Returns 0, or an error with "file:line: message". */
int rc_io_read_solution(const char *path, int label, rc_sol **sol, rc_sol **tangent,
                        int *type, int *branch, const rc_system *sys, rc_error *err);
/* The labels in an s-file (the first `max`) and their count; negative on error. */
int rc_io_list_labels(const char *path, int *labels, int *types, int max, rc_error *err);

/* A branch file (or a diagnostics file: the same layout) read back. Its branches may have
 * different columns (an equilibrium branch and the orbits from its Hopf point, which have a
 * PERIOD column; a branch appended in another parameter): each has its own header, and a
 * column is found by name in the header of the branch (rc_table_branch_column). */
typedef struct rc_table {
    int ncol, nrow; /* ncol: the widest branch's column count, the row stride of v */
    char **names;  /* ncol names (those of branch 0) */
    char **units;  /* ncol units ("" when none) */
    char *units_line;
    double *v;     /* nrow x ncol, row-major; TY is stored as its type code (an unlocated
                      point, "BP?", as RC_PT_BP + RC_PT_UNLOCATED), -1 if unknown. A row of
                      a branch with fewer columns has NaN past them. */
    int *branch_start; /* row index where each branch starts (nbranch + 1 entries) */
    int nbranch;
    char ***branch_names, ***branch_units; /* each branch's own header, ncol entries each, ""
                                              past the branch's own columns (NULL: names, units) */
    int *branch_ncol;     /* each branch's own column count (NULL: ncol for every branch) */
    char **branch_models; /* each branch's "# model:" line (NULL when it has none) */
    char kind;     /* 'b' or 'd' (from the first line; 'b' when it does not say) */
    char model[256];
} rc_table;

/* Reads a b- or d-file. NULL with "file:line: message" in err. */
rc_table *rc_table_read(const char *path, rc_error *err);
/* Checks a b- or d-file as rc_table_read does, without keeping its rows, and gives its
 * largest BR (0 when it has no rows). */
int rc_table_max_branch(const char *path, int *max_branch, rc_error *err);
/* The same check, giving the largest BR and the largest LAB (either pointer may be NULL). */
int rc_table_scan_max(const char *path, int *max_branch, int *max_label, rc_error *err);

/* A local maximum of a column along a branch. */
typedef struct rc_peak {
    int row;
    double x, y, prominence;
} rc_peak;

/* The local maxima of column yc along the rows r0..r1 (one branch, in branch order) whose
 * prominence (height above the higher of the lowest values reached on either side before a
 * higher value) is at least min_rel times the column's range there; sorted by decreasing y,
 * at most max of them. x is column xc. Returns the count. */
int rc_table_peaks(const rc_table *t, int xc, int yc, int r0, int r1, double min_rel,
                   rc_peak *out, int max);
void rc_table_free(rc_table *t);
/* Column index in the first branch by name (case-insensitive) or by 1-based number given as
 * a string; -1 if none. */
int rc_table_column(const rc_table *t, const char *name);
/* The same in the header of branch b (0-based, < t->nbranch); the index is into that
 * branch's rows and its names and units. */
int rc_table_branch_column(const rc_table *t, int b, const char *name);
/* The number of columns branch b has (its header's; t->ncol when branch_ncol is NULL). */
int rc_table_branch_ncol(const rc_table *t, int b);

/* ---- plotting (src/io/plot.c) ------------------------------------------------------------
 * gnuplot scripts for branch files and solution files, and running gnuplot on them.
 *
 * Branch plots (rc_plot_add_branch_file / rc_plot_add_table): one curve per file, branch and
 * y column, each in its own colour with a legend entry; rows with STAB = 1 solid, STAB = 0
 * dashed. Where the stability changes, the row where it changes ends the previous part and
 * starts the next, so the curve has no gap. Rows whose TY is a special point (not "--") are
 * marked with a dot and "TY LAB" (just "TY" when unlabelled), the texts placed apart from
 * each other and from the dots (a leader line when moved). Axis labels are "NAME [UNIT]" with
 * units from the "# units:" header line ("NAME" alone when a column has none). The title
 * is the model name ("# model:" line) unless set. Defaults: x = column 5 (the continued
 * parameter), y = the first monitor column (the one after L2), or L2 when there is none.
 * Columns are found by name in each branch's own header. Hopf diagrams: when the branches
 * drawn include equilibria and orbits (a PERIOD column), an orbit branch's max(NAME) is drawn
 * with its min(NAME) (same colour and style), the y label says so and the legend marks
 * "(equilibria)" and "(orbits)". A branch's first row that is marginal (MU within 1e-6 of 1
 * for orbits, of 0 for equilibria: the start at a Hopf point or a switched period doubling)
 * is drawn with the stability of its second row.
 *
 * Solution plots (rc_plot_add_solution): the rows of one s-file block against time
 * t = tau * period (the x column "t"), y = the named states or outputs (default: every
 * output, or every state when the block has no outputs). Names are looked up among the
 * outputs first, then the states. When the branch file of the same run (DIR/b.NAME beside
 * DIR/s.NAME) exists, it supplies the model name, the time unit (unit of PERIOD), the output
 * units (of the max(NAME) columns) and the continued parameter and stability for the title.
 *
 * The script is self-contained: every number is inline (gnuplot datablocks), so it can be
 * edited and run with `gnuplot FILE.gp` (gnuplot 5.2.6 or later: datablocks, keyentry).
 * Strings are written in single quotes, which gnuplot takes literally (text mode noenhanced).
 */
typedef struct rc_plot rc_plot;
/* The typed forms of rc_errmsg and rc_errstatus for an rc_plot. */
const char *rc_plot_errmsg(const rc_plot *h);
int rc_plot_status(const rc_plot *h);

enum { RC_PLOT_PNG = 1, RC_PLOT_SVG = 2, RC_PLOT_PDF = 3 };

#define RC_PLOT_WIDTH_DEFAULT 900
#define RC_PLOT_HEIGHT_DEFAULT 600

/* An empty plot. NULL when out of memory. */
rc_plot *rc_plot_create(void);
/* Frees the plot and every table it read itself. NULL is a no-op. */
void rc_plot_free(rc_plot *pl);

/* Reads a branch file (rc_table_read) and adds its branches. The legend names it by `path`. */
int rc_plot_add_branch_file(rc_plot *pl, const char *path);
/* Adds the branches of a table the caller owns (borrowed: it must outlive the plot's last
 * script), named `name` (copied) in the legend. */
int rc_plot_add_table(rc_plot *pl, const rc_table *t, const char *name);
/* Adds the solution with `label` from an s-file (read and kept by the plot). Branch tables and
 * solutions cannot be mixed in one plot. RC_ERR_NOTFOUND when there is no such label. */
int rc_plot_add_solution(rc_plot *pl, const char *spath, int label);

/* Adds a `ridecont sim` time history (h.NAME, doc/files.md; read and kept by the plot): the
 * rows of its last `record` forcing periods, the settled motion sim classified, against t, or
 * a phase portrait (x a column name) with its Poincare points (t = k T_F) marked. Its y
 * columns must be named. It mixes with s-file solutions, not with branch tables. */
int rc_plot_add_history(rc_plot *pl, const char *path);
/* What a file is by its first line: 'h' a `ridecont sim` history, 's' an s-file ("#@ label="),
 * 'b' anything else (a branch file, or not a ridecont file), 0 when it cannot be read. */
int rc_plot_file_kind(const char *path);

/* x column: a name (case-insensitive) or a 1-based column number; NULL = the default. For
 * solutions also "t" (time, the default) or a state/output name (a phase portrait). Copied;
 * checked against every source when the script is made. */
int rc_plot_set_x(rc_plot *pl, const char *col);
/* Adds a y column (as for x). Without any, the default described above. Copied. */
int rc_plot_add_y(rc_plot *pl, const char *col);
/* The title (copied); NULL = the default. */
int rc_plot_set_title(rc_plot *pl, const char *title);
/* The image file; its extension chooses the format (.png pngcairo, .svg svg, .pdf pdfcairo).
 * RC_ERR_ARG for any other extension. Copied. */
int rc_plot_set_output(rc_plot *pl, const char *path);
/* Image size in pixels (PDF: width/100 by height/100 inches); 100..10000 each. */
int rc_plot_set_size(rc_plot *pl, int width, int height);
/* The gnuplot program (default "gnuplot", searched on PATH). Copied. */
int rc_plot_set_gnuplot(rc_plot *pl, const char *program);
/* The x or y axis ('x', 'y') from lo to hi (finite, lo < hi; in dB when rc_plot_set_db). */
int rc_plot_set_range(rc_plot *pl, char axis, double lo, double hi);
/* A logarithmic x or y axis (on != 0); a range or reference line at or below 0 is then an
 * error when the script is made. */
int rc_plot_set_log(rc_plot *pl, char axis, int on);
/* Branch plots: y drawn as 20 log10(y / ref) dB (ref > 0, in the y columns' unit); a row with
 * y <= 0 is an error when the script is made. Not for solutions. */
int rc_plot_set_db(rc_plot *pl, double ref);
/* A horizontal reference line at y (in the plotted unit) with a label (copied; NULL or ""
 * none), e.g. the ISO 2631-1 comfort thresholds. Repeatable. */
int rc_plot_add_ref(rc_plot *pl, double y, const char *label);
/* The legend's name (copied) for the source added last, instead of its file name. */
int rc_plot_set_legend(rc_plot *pl, const char *name);
/* Branch plots: only the branches whose BR is br (0: every branch, the default). */
int rc_plot_set_branch(rc_plot *pl, int br);

/* The gnuplot script (caller frees), or NULL with the reason on the handle: RC_ERR_NOTFOUND
 * for an unknown column, RC_ERR_ARG when nothing was added or no output is set. */
char *rc_plot_script(rc_plot *pl);
/* Writes the script to `path`. */
int rc_plot_write_script(rc_plot *pl, const char *path);
/* Makes the script and runs gnuplot on it; RC_OK once the image file exists and is not empty.
 * gnuplot missing or failing is RC_ERR_IO with gnuplot's own message. */
int rc_plot_render(rc_plot *pl);

/* The RC_PLOT_* format of a file name by its extension (case-insensitive), or -1. */
int rc_plot_format(const char *path);
/* Runs `program` (NULL: "gnuplot") on a script text: the script goes to a temporary file,
 * gnuplot's stdout and stderr are captured. RC_OK when it exits with status 0; otherwise
 * RC_ERR_IO with a one-line message (gnuplot not found, or its error with the script line). */
int rc_gnuplot_run(const char *program, const char *script, rc_error *err);
/* Writes s to f as a gnuplot single-quoted string, taken literally: '' for a quote, and control
 * characters (a newline would end the command and start another) as spaces. Every text that
 * reaches a gnuplot script from outside (file names, titles, column names) goes through it or
 * through the plot module's own copy of the rule. */
void rc_plot_fputs_quoted(FILE *f, const char *s);

/* ---- end of plotting ---------------------------------------------------------------------- */

/* ---- AUTO-07p files (src/io/auto.c) --------------------------------------------------------
 * AUTO-07p's b., s. and d. formats (doc/files.md has the layout and the mapping): ridecont's
 * parameter k (1-based, in the system's order) is PAR(k) for k <= 10 and PAR(k + 1) above, the
 * period is PAR(11); PT < 0 marks a stable point; TY is AUTO's type number. */

/* Writes OUTDIR/b.NAME, s.NAME, d.NAME (NAME NULL: the input's) in AUTO-07p's format from the
 * ridecont run whose branch file is bpath (DIR/b.NAME; s and d beside it, each optional).
 * Existing files are an error unless force. */
int rc_auto_export(const char *bpath, const char *outdir, const char *name, int force,
                   rc_error *err);
/* 1 when the first line of path is an AUTO-07p s-file header (12 or 16 integers). */
int rc_auto_is_sfile(const char *path);
/* Reads the solution with `label` from an AUTO-07p s-file as a solution of sys (its states,
 * parameters PAR as above; IPS 1 or NTST 0: an equilibrium; else a forced orbit of sys's
 * forcing, whose period PAR(11) must be a multiple M of the forcing period, or an autonomous
 * orbit). *tangent (NULL: not needed) receives the direction stored with it (ICP, RLDOT, UDOT),
 * or NULL when the block has none; *type (NULL: not needed) the point type. "file:line: message" errors;
 * RC_ERR_NOTFOUND when there is no such label. */
int rc_auto_read_solution(const char *path, int label, const rc_system *sys, rc_sol **sol,
                          rc_sol **tangent, int *type, rc_error *err);

#ifdef __cplusplus
}
#endif
#endif
