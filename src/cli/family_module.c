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
enum { DIR_LEN = 4200, MAX_DIRS = 3 };

/* The directories to look for the module in, in order, into dirs; returns their number:
 * $RIDECONT_MODULE_DIR alone when it is set; otherwise the installed layout beside the
 * executable (BIN/../lib/ridecont; left out when /proc/self/exe cannot be read), the build tree
 * the executable was built in, and PREFIX/lib/ridecont. */
static int module_dirs(char dirs[MAX_DIRS][DIR_LEN])
{
    const char *env = getenv("RIDECONT_MODULE_DIR");
    if (env && *env) {
        snprintf(dirs[0], DIR_LEN, "%s", env);
        return 1;
    }
    int n = 0;
    char exe[4096];
    if (!rc_cli_exe_dir(exe, sizeof exe))
        snprintf(dirs[n++], DIR_LEN, "%s/../lib/ridecont", exe);
    snprintf(dirs[n++], DIR_LEN, "%s", RIDECONT_MODULE_BUILDDIR);
    snprintf(dirs[n++], DIR_LEN, "%s", RIDECONT_MODULE_LIBDIR);
    return n;
}

/* Loads the module at path and runs the family through it; the exit status, or RC_EXIT_FAIL
 * with the error printed when the module does not load or is of another version. The module
 * stays loaded: OpenMPI's components and threads may outlive MPI_Finalize until exit. */
static int run_module(const char *path, family *fm)
{
    /* global: OpenMPI's own plugins resolve libmpi's symbols through the global scope */
    void *h = dlopen(path, RTLD_NOW | RTLD_GLOBAL);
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
        dlclose(h);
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
    char dirs[MAX_DIRS][DIR_LEN], path[DIR_LEN + 32], tried[MAX_DIRS * (DIR_LEN + 2)] = "";
    int n = module_dirs(dirs);
    for (int k = 0; k < n; k++) {
        snprintf(path, sizeof path, "%.*s/" MODULE, DIR_LEN - 1, dirs[k]);
        if (!access(path, F_OK))
            return run_module(path, fm);
        size_t used = strlen(tried);
        snprintf(tried + used, sizeof tried - used, "%s%.*s", used ? ", " : "", DIR_LEN - 1,
                 dirs[k]);
    }
    rc_cli_error("family: started by mpirun, but the MPI module " MODULE " is in none of %s "
                 "(make builds it, make install installs it; RIDECONT_MODULE_DIR names its "
                 "directory)",
                 tried);
    return RC_EXIT_FAIL;
#endif
}
