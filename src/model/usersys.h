/*
 * model/usersys — systems written by users in C, compiled and loaded at run time, as AUTO does
 * with its equations files.
 *
 * The C file defines
 *     rc_system *ridecont_system(void);
 * which creates the system with rc_system_create() and configures it with the setters of
 * base.h. `ridecont run` compiles it into a shared object with the system C compiler ($CC, or
 * cc) against ridecont's installed header, caches it (keyed by a hash of the compiler, the
 * include directory and every file the source includes, from the compiler's dependency list
 * cc -M), and loads it with dlopen. The cache directory ($RIDECONT_CACHE,
 * $XDG_CACHE_HOME/ridecont or $HOME/.cache/ridecont; none: an error) is created with mode
 * 0700, and a directory or object of another user, or writable by others, is refused. The
 * same file can be linked into one's own program instead (see doc/manual.md).
 */
#ifndef RC_MODEL_USERSYS_H
#define RC_MODEL_USERSYS_H

#include "../base/base.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rc_usersys rc_usersys;

/* Compiles (unless cached) and loads `source`; incdir is the directory holding ridecont.h.
 * On a compilation failure err holds a one-line message with the first compiler error and
 * *log (if non-NULL) the whole compiler output (caller frees). A system that gives df/dt
 * (rc_system_set_dfdt) has it compared once with central differences in t
 * (rc_system_check_dfdt, tolerance 1e-4): a disagreement is RC_ERR_CONFIG and no system. */
rc_usersys *rc_usersys_load(const char *source, const char *incdir, char **log, rc_error *err);
/* The system it defined (owned by the rc_usersys). */
rc_system *rc_usersys_system(rc_usersys *u);
/* Frees the system and unloads the object. NULL is a no-op. */
void rc_usersys_free(rc_usersys *u);

#ifdef __cplusplus
}
#endif
#endif
