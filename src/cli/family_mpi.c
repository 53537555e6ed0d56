/* cli — the MPI engine of `ridecont family` (OpenMPI), built as a module of its own
 * (family_mpi.so) that the command loads only when mpirun started it (family_module.c), so that
 * no other run of the command loads libmpi and its seven libraries. Rank 0 owns the queue of
 * pending members: a second thread answers the other ranks' requests (each asks for a member
 * when it starts and whenever it finishes one), while rank 0's main thread takes members from
 * the same queue and runs them too; so N ranks run N members at a time. Results travel through
 * the members' files (a shared file system, as on a cluster), so the index is the local
 * engine's.
 *
 * Only this file includes mpi.h. Its undefined symbols (rc_family_run_member, rc_cli_error, the
 * study functions) are the command's own, exported by its -rdynamic link. */
#include <mpi.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "family.h"

/* the version the module was built for: the command refuses a module of another version, whose
 * idea of the family struct may differ */
const char rc_family_mpi_version[] = RIDECONT_VERSION;

enum { TAG_ASK = 1, TAG_MEMBER = 2 };

typedef struct queue {
    family *fm;
    pthread_mutex_t lock;
    int next, size; /* the next member to look at; ranks */
} queue;

/* the next pending member, or -1 (under the lock) */
static int take(queue *q)
{
    pthread_mutex_lock(&q->lock);
    int n = rc_study_size(q->fm->study), k = -1;
    while (q->next < n && !q->fm->todo[q->next])
        q->next++;
    if (q->next < n) {
        k = q->next++;
        q->fm->nrunning++;
    }
    pthread_mutex_unlock(&q->lock);
    return k;
}

static void finished(queue *q, int k, int rank)
{
    pthread_mutex_lock(&q->lock);
    rc_family_progress(q->fm, k, rank);
    pthread_mutex_unlock(&q->lock);
}

/* rank 0's second thread: answers requests until every other rank was told to stop. It polls
 * (with a millisecond's sleep) rather than blocking in MPI_Recv, which in OpenMPI spins and
 * would take a core from the members. */
static void *serve(void *arg)
{
    queue *q = arg;
    int stopped = 0;
    while (stopped < q->size - 1) {
        int flag = 0;
        MPI_Status st;
        MPI_Iprobe(MPI_ANY_SOURCE, TAG_ASK, MPI_COMM_WORLD, &flag, &st);
        if (!flag) {
            nanosleep(&(struct timespec){0, 1000000}, NULL);
            continue;
        }
        int done;
        MPI_Recv(&done, 1, MPI_INT, st.MPI_SOURCE, TAG_ASK, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (done >= 0)
            finished(q, done, st.MPI_SOURCE);
        int k = take(q);
        MPI_Send(&k, 1, MPI_INT, st.MPI_SOURCE, TAG_MEMBER, MPI_COMM_WORLD);
        stopped += k < 0;
    }
    return NULL;
}

static int worker(family *fm)
{
    int done = -1, k;
    for (;;) {
        MPI_Send(&done, 1, MPI_INT, 0, TAG_ASK, MPI_COMM_WORLD);
        MPI_Recv(&k, 1, MPI_INT, 0, TAG_MEMBER, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (k < 0)
            return RC_EXIT_OK;
        if (rc_family_run_member(fm, k)) /* rank 0 would wait for this rank forever */
            MPI_Abort(MPI_COMM_WORLD, RC_EXIT_FAIL);
        done = k;
    }
}

static int coordinator(family *fm, int size, int threaded)
{
    int n = rc_study_size(fm->study);
    fm->todo = rc_calloc((size_t)n, 1);
    if (!fm->todo) {
        rc_cli_error("out of memory");
        MPI_Abort(MPI_COMM_WORLD, RC_EXIT_FAIL);
    }
    for (int k = 0; k < n; k++)
        fm->ntodo += fm->todo[k] = rc_study_member_state(fm->study, fm->out, k) == RC_STUDY_PENDING;
    if (!fm->quiet)
        fprintf(fm->msg, "family: %d members, %d to run, %d MPI ranks\n", n, fm->ntodo, size);
    queue q = {fm, PTHREAD_MUTEX_INITIALIZER, 0, size};
    pthread_t th;
    int have_thread = threaded && size > 1 && !pthread_create(&th, NULL, serve, &q);
    if (!have_thread && size > 1) /* no second thread: rank 0 only hands out members */
        serve(&q);
    for (int k; (k = take(&q)) >= 0;) {
        if (rc_family_run_member(fm, k))
            MPI_Abort(MPI_COMM_WORLD, RC_EXIT_FAIL);
        finished(&q, k, 0);
    }
    if (have_thread)
        pthread_join(th, NULL);
    return rc_family_finish(fm);
}

int rc_family_mpi_run(family *fm)
{
    int provided = MPI_THREAD_SINGLE, rank = 0, size = 1;
    if (MPI_Init_thread(NULL, NULL, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS) {
        rc_cli_error("family: MPI_Init_thread failed");
        return RC_EXIT_FAIL;
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    int code = rank ? worker(fm) : coordinator(fm, size, provided >= MPI_THREAD_SERIALIZED);
    MPI_Finalize();
    return code;
}
