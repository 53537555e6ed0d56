/* cli — finds and loads the MPI engine of `ridecont family` (family_mpi.so, built from
 * family_mpi.c) when mpirun started the command. The command itself is not linked with libmpi:
 * loading libmpi and the seven libraries it needs costs every process about 3 ms at start, and
 * only a family under mpirun calls MPI. */
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "family.h"

#define MODULE "family_mpi.so"

typedef int (*mpi_run_fn)(family *fm);

int rc_family_under_mpi(void)
{
    return getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMIX_RANK") || getenv("PMI_RANK");
}

#ifndef RC_NO_MPI
/* The k-th place (from 0) to look for the module, as a directory into buf (len bytes):
 * $RIDECONT_MODULE_DIR alone when it is set; otherwise the installed layout beside the
 * executable (BIN/../lib/ridecont), the build tree the executable was built in, and
 * PREFIX/lib/ridecont. Returns 0 past the last place. */
static int module_dir(int k, char *buf, size_t len)
{
    const char *env = getenv("RIDECONT_MODULE_DIR");
    if (env && *env) {
        snprintf(buf, len, "%s", env);
        return k == 0;
    }
    if (k == 0) {
        char exe[4096];
        if (rc_cli_exe_dir(exe, sizeof exe))
            exe[0] = '\0'; /* unreadable: an impossible path, tried and listed as such */
        snprintf(buf, len, "%s/../lib/ridecont", exe);
    } else if (k == 1)
        snprintf(buf, len, "%s", RIDECONT_MODULE_BUILDDIR);
    else if (k == 2)
        snprintf(buf, len, "%s", RIDECONT_MODULE_LIBDIR);
    return k <= 2;
}

/* Loads the module at path and runs the family through it; the exit status, or RC_EXIT_FAIL
 * with the error printed when the module does not load or is of another version. The module
 * stays loaded: OpenMPI's components and threads may outlive MPI_Finalize until exit. */
static int run_module(const char *path, family *fm)
{
    void *h = dlopen(path, RTLD_NOW | RTLD_GLOBAL); /* global: OpenMPI's own plugins need libmpi's symbols */
    if (!h) {
        rc_cli_error("family: cannot load the MPI module: %s", dlerror());
        return RC_EXIT_FAIL;
    }
    const char *version = dlsym(h, "rc_family_mpi_version");
    mpi_run_fn run;
    *(void **)(&run) = dlsym(h, "rc_family_mpi_run");
    if (!version || !run || strcmp(version, RIDECONT_VERSION)) {
        rc_cli_error("family: %s is not the MPI module of ridecont %s (%s%s): rebuild and "
                     "reinstall it",
                     path, RIDECONT_VERSION, version ? "its version " : "no version",
                     version ? version : "");
        return RC_EXIT_FAIL;
    }
    return run(fm);
}
#endif

int rc_family_mpi(family *fm)
{
#ifdef RC_NO_MPI
    (void)fm;
    rc_cli_error("family: started by mpirun, but this ridecont was built without MPI "
                 "(make deps installs OpenMPI; then rebuild)");
    return RC_EXIT_FAIL;
#else
    char dir[4200], path[4300], tried[3 * 4300] = "";
    for (int k = 0; module_dir(k, dir, sizeof dir); k++) {
        snprintf(path, sizeof path, "%s/" MODULE, dir);
        if (!access(path, F_OK))
            return run_module(path, fm);
        size_t used = strlen(tried);
        snprintf(tried + used, sizeof tried - used, "%s%s", used ? ", " : "", dir);
    }
    rc_cli_error("family: started by mpirun, but the MPI module " MODULE " is in none of %s "
                 "(make builds it, make install installs it; RIDECONT_MODULE_DIR names its "
                 "directory)",
                 tried);
    return RC_EXIT_FAIL;
#endif
}
