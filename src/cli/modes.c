/* cli — `ridecont modes`. */
#include "cli.h"

int rc_cli_modes(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    rc_cli_error("modes: not available in this build yet");
    return RC_EXIT_FAIL;
}
