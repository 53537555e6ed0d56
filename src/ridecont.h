/*
 * ridecont — numerical continuation of periodic vehicle responses (the public API).
 *
 * Include this one header. It brings the modules in dependency order:
 *   base     status codes, error records, the user-system descriptor rc_system
 *   la       LAPACK/BLAS, SLICOT periodic QZ and FFTW wrappers
 *   coll     orthogonal collocation for forced/autonomous periodic orbits and equilibria
 *   floquet  multipliers, stability, bifurcation test functions
 *   cont     pseudo-arclength continuation with special points (rc_cont)
 *   conf     constants files (INI) with file:line errors
 *   model    systems from constants files: user C systems and vehicle models
 *   modal    eigen-analysis of vehicle models, mode names, comfort checks
 *   fit      model updating and identification with NLopt
 *   io       branch/solution/diagnostic files and restarts; gnuplot plots
 *   sim      time integration with SUNDIALS CVODE (cross-checks, steady states)
 *
 * A minimal program (see doc/manual.md, "The C API"):
 *     rc_system *sys = ridecont_system();          // your system, as for `ridecont run`
 *     rc_cont *c = rc_cont_create(sys);
 *     rc_cont_set(c, "parameter", "omega");
 *     rc_cont_set(c, "STOP", "3");
 *     rc_cont_set_callback(c, on_point, NULL);
 *     int st = rc_cont_run(c);                     // RC_DONE, or RC_ENDED_MX at an MX point
 *     if (st < 0 || st == RC_ENDED_MX) fprintf(stderr, "%s\n", rc_cont_errmsg(c));
 *     rc_cont_free(c);
 *     rc_system_free(sys);
 *
 * Threads: the library keeps no mutable global state (the one static object is the lock around
 * FFTW's planner), so separate handles, each with its own rc_system, may be used from separate
 * threads at once; one handle is used by one thread at a time. Inside a handle the collocation
 * condenses its intervals with OpenMP threads for the larger models (OMP_NUM_THREADS, read when
 * the discretization is created; doc/manual.md, "Threads"); the results do not depend on the
 * number of threads. Set OPENBLAS_NUM_THREADS=1 before the first call.
 */
#ifndef RIDECONT_H
#define RIDECONT_H

#define RIDECONT_VERSION "0.1.0"

#include "base/base.h"
#include "la/la.h"
#include "coll/coll.h"
#include "floquet/floquet.h"
#include "cont/cont.h"
#include "conf/conf.h"
#include "flex/flex.h"
#include "model/usersys.h"
#include "model/vehicle.h"
#include "model/iso2631.h"
#include "model/model.h"
#include "modal/modal.h"
#include "fit/fit.h"
#include "io/io.h"
#include "sim/sim.h"
#include "sim/sweep.h"
#include "study/study.h"

#endif
