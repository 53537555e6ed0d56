/* cli — commands of later issues (temporary while they are built). */
#include "cli.h"

int rc_cli_modes(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    rc_cli_error("modes: not built yet");
    return RC_EXIT_FAIL;
}
int rc_cli_plot(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    rc_cli_error("plot: not built yet");
    return RC_EXIT_FAIL;
}
int rc_cli_fit(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    rc_cli_error("fit: not built yet");
    return RC_EXIT_FAIL;
}
