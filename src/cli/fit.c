/* cli — `ridecont fit`. */
#include "cli.h"

int rc_cli_fit(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    rc_cli_error("fit: not available in this build yet");
    return RC_EXIT_FAIL;
}
