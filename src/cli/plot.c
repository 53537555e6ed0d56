/* cli — `ridecont plot`. */
#include "cli.h"

int rc_cli_plot(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    rc_cli_error("plot: not available in this build yet");
    return RC_EXIT_FAIL;
}
