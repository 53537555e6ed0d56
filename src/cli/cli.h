/* cli — the ridecont command: argument handling and printing only; all numerics live in the
 * library. Exit status: 0 ok, 1 runtime failure, 2 bad input (command line or constants
 * file), 3 the branch ended at an MX point, 128 + signal a run ended by SIGINT/SIGTERM. */
#ifndef RC_CLI_H
#define RC_CLI_H

#include <stdio.h>

#include "../ridecont.h"

enum { RC_EXIT_OK = 0, RC_EXIT_FAIL = 1, RC_EXIT_INPUT = 2, RC_EXIT_MX = 3 };

/* Prints "ridecont: msg" to stderr. */
void rc_cli_error(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;
/* Exit status for a library status (configuration errors are input errors). */
int rc_cli_exit_for(int status);
/* `how` (e.g. " (use --force to replace it)") when msg says a file exists and replacing it was
 * not asked for (RC_EXISTS_NOT_REPLACED), else "": the command-line hint the library omits. */
const char *rc_cli_replace_hint(const char *msg, const char *how);
/* The directory of the running executable (/proc/self/exe without its last component) into buf
 * (len bytes); -1 when it cannot be read or does not fit. */
int rc_cli_exe_dir(char *buf, size_t len);
/* The directory holding ridecont.h for compiling user systems. */
void rc_cli_include_dir(char *buf, size_t len);
/* Applies "NAME=VALUE" to a continuation. */
int rc_cli_apply_set(rc_cont *c, const char *arg);
/* --set NAME=VALUE for the commands that set parameters on the system itself (modes, fit):
 * splits it into key (klen bytes) and *value; `model` is skipped and a parameter of sys set.
 * Returns 1 when done so, 0 when NAME is no parameter (for the caller), -1 after printing an
 * error (no '=', not a number). */
int rc_cli_set_par(rc_system *sys, const char *arg, char *key, size_t klen, const char **value);
/* Applies the [run] keys of conf (all but `model`) to a continuation and marks them used;
 * prints "file:line: [run]: reason" on failure. */
int rc_cli_apply_run_section(rc_conf *conf, rc_cont *c);

/* The `model` key (nonlinear | linear) from [run] or a --set, into opt->linear. */
int rc_cli_model_key(rc_conf *conf, const char *const *sets, int nsets, rc_model_options *opt,
                     rc_error *err);

/* The model of conf, with the `model` key ([run] or --set) applied; need_vehicle: NULL, or the
 * message for a file that is not a vehicle model. On failure prints the error, sets *code
 * (RC_EXIT_INPUT or RC_EXIT_FAIL) and returns NULL. */
rc_model *rc_cli_load_model(rc_conf *conf, const char *const *sets, int nsets,
                            const char *need_vehicle, int *code);

/* " (did you mean 'NAME'?)" into buf when key is no run key, `model` nor parameter of sys (may
 * be NULL) but near one of them or of the [fit] keys; else "". Returns buf. */
const char *rc_cli_key_hint(const rc_system *sys, const char *key, char *buf, size_t len);
/* "; did you mean 'max(x)'?" when the engine's message msg says that a UZR or STOP value names
 * an unknown column: the column of sys nearest to the first such name in value; "" else. */
const char *rc_cli_column_hint(const rc_system *sys, const char *key, const char *value,
                               const char *msg, char *buf, size_t len);
/* What to try when a branch ended at an MX point with this reason (static text). */
const char *rc_cli_mx_hint(const char *reason);

/* 1 when an argument after the command is --help or -h. */
int rc_cli_wants_help(int argc, char **argv);
/* Prints the usage and options of command cmd to f; -1 when there is no such command. */
int rc_cli_help(const char *cmd, FILE *f);

int rc_cli_run(int argc, char **argv);
int rc_cli_modes(int argc, char **argv);
int rc_cli_plot(int argc, char **argv);
int rc_cli_fit(int argc, char **argv);
int rc_cli_summary(int argc, char **argv);
int rc_cli_keys(int argc, char **argv);
int rc_cli_family(int argc, char **argv);
int rc_cli_optimize(int argc, char **argv);
/* A command-line word that is no known option: an unknown option is an error ("CMD: unknown
 * option", with "(or it needs a value)" when a --long option is last), else the constants
 * file, once. Returns -1 after printing the error. */
int rc_cli_operand(const char *cmd, const char *arg, int has_value, const char **ini);
/* *name, or when NULL the constants file's name without directory and extension (into stem);
 * -1 after printing an error for an empty name or one with '/'. */
int rc_cli_file_name(const char *ini, const char **name, char *stem, size_t len);
/* The model of conf for a command that only sets parameters (sim, psd): loads it, validates
 * the [run] keys (unused) and applies the --set values (parameters on the system; run keys
 * validated). Returns RC_EXIT_OK or the exit code after printing the error; *model is freed by
 * the caller (also on failure). */
int rc_cli_load_for_pars(rc_conf *conf, const char *const *sets, int nsets, rc_model **model);
/* Reads a constants file; NULL after printing its file:line error (the caller exits 2). The
 * caller frees the result with rc_conf_free. */
rc_conf *rc_cli_read_conf(const char *path);
int rc_cli_sim(int argc, char **argv);
int rc_cli_psd(int argc, char **argv);
int rc_cli_export(int argc, char **argv);
int rc_cli_sweep(int argc, char **argv);
/* The [fit] and [target] keys ("section.key"), or NULL while the fit command is not built. */
const char *const *rc_cli_fit_keys(void);

#endif
