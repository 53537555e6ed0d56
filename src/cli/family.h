/* cli — what `ridecont family` shares between its local engine (family.c) and its MPI engine
 * (family_mpi.c, the only file compiled against mpi.h, built as the module family_mpi.so that
 * family_module.c loads under mpirun). */
#ifndef RC_CLI_FAMILY_H
#define RC_CLI_FAMILY_H

#include <stdio.h>

#include "../study/study.h"

#define RC_FAMILY_MAX_VARS 32

typedef struct family {
    rc_study *study;
    const char *out;     /* the family's directory */
    int jobs, quiet;
    FILE *msg;           /* progress lines: the command's stderr, also while a member's run
                          * in this process has fd 2 on its log */
    unsigned char *todo; /* per member: still to run (no result file when the family started) */
    int ntodo, ndone, nfailed, nrunning;
} family;

/* Runs member k (from 0) in this process: the run command with the member's settings, its
 * output into the member's log, then its result file. RC_EXIT_OK once the result is recorded
 * (whether the member succeeded or not). */
int rc_family_run_member(family *fm, int k);
/* Counts member k as finished (running - 1, done or failed by its result file) and prints the
 * progress line unless quiet; rank: the MPI rank that ran it, or -1. */
void rc_family_progress(family *fm, int k, int rank);

/* The local engine: runs the members marked in fm->todo, up to fm->jobs processes at a time
 * (each `ridecont family FILE --out fm->out --member K`); a member whose process ends without a
 * result is recorded as failed. */
int rc_family_local(family *fm, const char *file);
/* -j ARG of command cmd into *jobs (1 to 4096); prints the error and returns RC_EXIT_INPUT
 * otherwise. */
int rc_family_jobs(const char *cmd, const char *arg, int *jobs);
/* Whether this process was started by mpirun (OpenMPI's or a PMIx launcher's environment). */
int rc_family_under_mpi(void);
/* The MPI engine: loads the module family_mpi.so (from $RIDECONT_MODULE_DIR when set, else
 * from BIN/../lib/ridecont, the build tree, PREFIX/lib/ridecont) and runs rc_family_mpi_run in
 * it. Exit status for the process; RC_EXIT_FAIL with the places tried printed when the module is
 * missing, does not load or is of another version. */
int rc_family_mpi(family *fm);
/* In the module: rank 0 hands the pending members out one at a time as ranks ask for work (and
 * runs members itself between requests, through a second thread), then writes the index. Exit
 * status for the process. */
int rc_family_mpi_run(family *fm);
/* The index and the plots of the family; exit status 0 when every member is done. */
int rc_family_finish(family *fm);

#endif
