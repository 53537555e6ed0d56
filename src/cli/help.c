/* cli — `ridecont COMMAND --help` and `ridecont help COMMAND`: each command's usage and
 * options. tests/cli/test_help.sh checks that every option a command's parser accepts is listed
 * here. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

typedef struct cmd_help {
    const char *name, *text;
} cmd_help;

static const cmd_help helps[] = {
    {"run",
     "usage: ridecont run FILE.ini [options]\n"
     "Continues one branch of the constants file's system and writes DIR/b.NAME (the branch),\n"
     "DIR/s.NAME (labelled solutions) and DIR/d.NAME (diagnostics).\n"
     "  --set NAME=VALUE  set a parameter or a run key (repeatable; overrides the file);\n"
     "                    `ridecont keys` lists the run keys\n"
     "  --out DIR         output directory (created; default .)\n"
     "  --name NAME       file name stem (default: the constants file's name without extension)\n"
     "  --restart LABEL   start from the point labelled LABEL in DIR/s.NAME; the new branch is\n"
     "                    appended to the same files (branch switching at HB, PD, BP points)\n"
     "  --from S-FILE     with --restart: take the label from this s-file (new files)\n"
     "  --force           replace existing output files\n"
     "  --quiet, -q       no progress line and no summary\n"
     "  --verbose, -v     one line per point on stdout\n"
     "  --help, -h        this text\n"
     "Exit status: 0 ok, 1 failure, 2 bad input, 3 the branch ended at an MX point (the\n"
     "message says what to try), 130/143 ended by SIGINT/SIGTERM at its last point, which is\n"
     "stored with a label (restart with --restart LABEL).\n"},
    {"modes",
     "usage: ridecont modes FILE.ini [--set NAME=VALUE]... [--shapes | --all]\n"
     "Natural frequencies, damping ratios and mode shapes of a vehicle model at its static\n"
     "equilibrium, each mode's dominant motion named, and the comfort checks (damping ratio,\n"
     "roll frequency, modes in 8-10 Hz).\n"
     "  --set NAME=VALUE  set a parameter (or `model`; repeatable)\n"
     "  --shapes          print each mode's shape (components above 5 % of the largest)\n"
     "  --all             print each mode's shape with every component\n"
     "  --help, -h        this text\n"},
    {"plot",
     "usage: ridecont plot DIR/b.NAME [DIR/b.OTHER ...] [--x COL] [--y COL]... [-o FILE]\n"
     "       ridecont plot DIR/s.NAME --label N [--label M]... [--x NAME] [--y NAME]... [-o FILE]\n"
     "       ridecont plot DIR/s.NAME:N [DIR2/s.OTHER:M]... [--y NAME]... [-o FILE]\n"
     "       ridecont plot DIR/h.NAME [DIR/h.OTHER ...] --phase X,Y | --y NAME [-o FILE]\n"
     "  -o, --output FILE image: .png, .svg or .pdf (default: the first input file + .png)\n"
     "  --x, -x COL       x column: name (case-insensitive) or 1-based number\n"
     "                    (default: column 5, the continued parameter; for solutions t)\n"
     "  --y, -y COL       y column, repeatable (default: the first monitor column, or L2;\n"
     "                    for solutions every output)\n"
     "  --label N         plot the solution with label N of each s-file (repeatable);\n"
     "                    S-FILE:N takes label N of that file only\n"
     "  --phase X,Y       phase portrait: Y against X (states or outputs) of the orbits, or of\n"
     "                    a `ridecont sim` history h.NAME (its last recorded periods, with\n"
     "                    the Poincare points t = k T_F marked); the same as --x X --y Y\n"
     "  --script F.gp     write the gnuplot script instead of running gnuplot\n"
     "  --title TEXT      title (default: the model name)\n"
     "  --size WxH        image size in pixels (default 900x600)\n"
     "  --xrange LO:HI    x axis from LO to HI (--yrange: the y axis, in dB with --db)\n"
     "  --yrange LO:HI    y axis from LO to HI\n"
     "  --logx, --logy    logarithmic x or y axis\n"
     "  --db REF          branch plots: y as 20 log10(y/REF) dB (REF in the y unit, > 0)\n"
     "  --ref Y[=LABEL]   a horizontal reference line at Y (plotted unit), repeatable;\n"
     "                    e.g. --ref '0.315=ISO 2631-1: a little uncomfortable'\n"
     "  --legend NAME     the legend's name for the file before it (default: file name)\n"
     "  --branch N        branch plots: only the branch with BR = N\n"
     "  --quiet, -q       no message on success\n"
     "  --help, -h        this text\n"
     "gnuplot is taken from PATH, or from $RIDECONT_GNUPLOT.\n"},
    {"fit",
     "usage: ridecont fit FILE.ini [--set NAME=VALUE]... [-o FITTED.ini [--force]]\n"
     "                    [--quiet | --verbose]\n"
     "Model updating and identification with NLopt, driven by the [fit], [free] and [target]\n"
     "sections; prints the estimates, their uncertainties and the targets' residuals.\n"
     "  --set NAME=VALUE  set a [fit] key, a run key or a parameter (repeatable)\n"
     "  -o, --output FILE write the model with the fitted values to FILE\n"
     "  --force           with -o: replace an existing FILE (never the model or fit file)\n"
     "  --quiet, -q       leave out the sensitivity matrix and its analysis\n"
     "  --verbose, -v     print every evaluation of the objective to stderr\n"
     "  --help, -h        this text\n"},
    {"summary",
     "usage: ridecont summary DIR/b.NAME... [--x COL] [--y COL]... [--format F]\n"
     "Per branch, by its own column names: its range, the special points with their\n"
     "parameter values and labels (an LP on a fold curve is a cusp), the peaks of the chosen\n"
     "columns, the ISO 2631-1 comfort class of weighted accelerations, and a table of the\n"
     "special points.\n"
     "  --x COL           x column (default: the continued parameter)\n"
     "  --y COL           column whose peaks are listed, repeatable (default: every\n"
     "                    ISO-weighted acceleration)\n"
     "  --format F        text (default), csv (a row per special point and y column) or\n"
     "                    json (every branch: range, special points, peaks)\n"
     "  --help, -h        this text\n"},
    {"sim",
     "usage: ridecont sim FILE.ini [--from S-FILE --label N] [--periods N] [--perturb EPS]\n"
     "                    [--set NAME=VALUE]... [options]\n"
     "Integrates a forced system in time (CVODE) from a labelled orbit or from rest, writes the\n"
     "history DIR/h.NAME and a figure (history, phase portrait, Poincare section, spectrum), and\n"
     "says whether the motion settles on the orbit, on a period-M orbit (M = 1..8), or stays\n"
     "quasi-periodic or irregular, with the Poincare-map return distances d_M it decided on.\n"
     "  --from S-FILE     start from the orbit labelled --label N in this s-file (its parameters,\n"
     "  --label N         --set values on top; default: from rest, every state 0)\n"
     "  --periods N       forcing periods to integrate (default 600)\n"
     "  --record K        the last K periods are classified and give the spectrum (default 64)\n"
     "  --perturb EPS     move each state by EPS times its range on the orbit (default 0)\n"
     "  --set NAME=VALUE  set a parameter (or `model`; repeatable)\n"
     "  --tol TOL         d_M <= TOL is a period-M orbit (default 1e-4)\n"
     "  --rtol R          CVODE relative tolerance (default 1e-10; absolute R/100)\n"
     "  --samples S       samples per forcing period in the history (default 32)\n"
     "  --y NAME          output (or state) of the history and spectrum (default: first output)\n"
     "  --phase A,B       states of the phase portrait and Poincare section\n"
     "  --out DIR         output directory (created; default .)\n"
     "  --name NAME       file name stem (default: the constants file's name)\n"
     "  -o FILE.png       the figure (default DIR/h.NAME.png; the script is DIR/h.NAME.gp)\n"
     "  --no-plot         no figure and no script\n"
     "  --force           replace an existing history file\n"
     "  --quiet, -q       print nothing on success\n"
     "  --help, -h        this text\n"
     "Exit status: 0 whatever the motion does, 1 integration failure, 2 bad input.\n"},
    {"export",
     "usage: ridecont export --auto DIR/b.NAME [--out ADIR] [--name NAME] [--force]\n"
     "Writes the run's branch, solution and diagnostics files (DIR/b.NAME, s.NAME, d.NAME) in\n"
     "AUTO-07p's format, for AUTO-07p's own tools (its Python parseB/parseS, plaut).\n"
     "ridecont's parameter k is PAR(k) (PAR(k+1) above 10), the period PAR(11); doc/files.md.\n"
     "  --auto            the AUTO-07p format (the only one)\n"
     "  --out ADIR        output directory (created; default DIR/auto)\n"
     "  --name NAME       file name stem (default: the run's NAME)\n"
     "  --force           replace existing files\n"
     "  --quiet, -q       no message on success\n"
     "  --help, -h        this text\n"},
    {"psd",
     "usage: ridecont psd FILE.ini --class A..H --speed KM/H --amplitude PAR [options]\n"
     "Response of a linear model (model = linear for a vehicle) to an ISO 8608 random road: the\n"
     "response PSD |H(f)|^2 G_d(f) of every output, with H per unit of the road amplitude PAR of\n"
     "the model's own (sine) excitation, and its RMS and ISO-weighted RMS over the band.\n"
     "  --class C         ISO 8608 road class A .. H (G_d(0.1 cycles/m) = 16e-6 * 4^k m^3)\n"
     "  --speed V         speed in km/h\n"
     "  --amplitude PAR   the parameter that is the road amplitude (m) of the excitation\n"
     "  --par NAME        the frequency parameter (default: the [run] parameter)\n"
     "  --fmin F, --fmax F  band in Hz (default 0.5 to 80)\n"
     "  --points N        log-spaced frequencies (default 2000)\n"
     "  --set NAME=VALUE  set a parameter (or `model`; repeatable)\n"
     "  --out DIR         directory of the table p.NAME (default .)\n"
     "  --name NAME       file name stem (default: the constants file's name)\n"
     "  --force           replace an existing table\n"
     "  --quiet, -q       print nothing on success\n"
     "  --help, -h        this text\n"},
    {"sweep",
     "usage: ridecont sweep FILE.ini [--from F0 --to F1 --points N] [--set NAME=VALUE]...\n"
     "                      [--up | --down | --both] [options]\n"
     "Steady states by CVODE time integration at N equally spaced values of the [run]\n"
     "parameter, up and down, each started from the state the previous one settled on; writes\n"
     "DIR/sweep.NAME (branch 1 up, branch 2 down; `ridecont plot` draws it) and prints where\n"
     "the two sweeps jump. It finds stable orbits only.\n"
     "  --from F0, --to F1  the swept range (default: [run] STOP = F0, F1)\n"
     "  --points N        values in the range, ends included (default 60)\n"
     "  --up, --down      one direction only (default --both: up, then down)\n"
     "  --set NAME=VALUE  set a parameter (or `model`; repeatable)\n"
     "  --tol TOL         settled when the Poincare map moves less than TOL per period,\n"
     "                    relative to max(1, |u|) (default 1e-7)\n"
     "  --max-periods K   periods allowed per value (default 1000; beyond: STAB 0, exit 1)\n"
     "  --rtol R, --atol A  CVODE's tolerances (default 1e-10, 1e-12)\n"
     "  --samples M       samples per period for L2, max, min, rms (default 400)\n"
     "  --jump-tol D      up and down differ where their Poincare states differ by more than\n"
     "                    D relative to max(1, |u|) (default 1e-3)\n"
     "  --out DIR         output directory (created; default .)\n"
     "  --name NAME       file name stem (default: the constants file's name without extension)\n"
     "  --force           replace an existing DIR/sweep.NAME\n"
     "  --quiet, -q       no progress bar and no summary\n"
     "  --help, -h        this text\n"
     "Exit status: 0 ok, 1 failure or a value that did not settle, 2 bad input.\n"},
    {"keys",
     "usage: ridecont keys\n"
     "Every key the constants-file readers and the run accept, one section.key per line.\n"
     "  --help, -h        this text\n"},
    {"family",
     "usage: ridecont family FILE.ini [-j N] [--out DIR] [--slurm | --collect | --member K]\n"
     "                       [--quiet]\n"
     "Runs a family of continuations: the [family] section's model at every combination (or\n"
     "list) of its assignments, each member in DIR/mNNNN, then DIR/index.csv and the family\n"
     "plots. Under mpirun the ranks share the members; finished members are skipped.\n"
     "  -j, --jobs N      local processes (default: the number of cores)\n"
     "  --out DIR         the family's directory (default: FILE without .ini, plus .family)\n"
     "  --slurm           write DIR/family.sbatch, a Slurm job array over the pending members\n"
     "  --collect         build the index and plots from the members' results only\n"
     "  --member K        run member K only (what each Slurm array task does)\n"
     "  --quiet, -q       no progress lines\n"
     "  --help, -h        this text\n"
     "Exit status: 0 every member ok, 1 a member failed (its reason is in the index), 2 bad\n"
     "input.\n"},
    {"optimize",
     "usage: ridecont optimize FILE.ini [-j N] [--out DIR] [--quiet]\n"
     "Design optimisation with NLopt: the [optimize] section's objective and constraints,\n"
     "evaluated on the continued branch, over the [design NAME] variables; a population first\n"
     "(run side by side as a family), then COBYLA from its best design.\n"
     "  -j, --jobs N      local processes for each batch of designs (default: the cores)\n"
     "  --out DIR         output directory (history.csv, evals/, final/, the plots)\n"
     "  --quiet, -q       no progress lines\n"
     "  --help, -h        this text\n"},
};

int rc_cli_wants_help(int argc, char **argv)
{
    for (int i = 1; i < argc; i++)
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h"))
            return 1;
    return 0;
}

int rc_cli_help(const char *cmd, FILE *f)
{
    for (size_t i = 0; i < sizeof helps / sizeof helps[0]; i++)
        if (!strcmp(cmd, helps[i].name)) {
            fputs(helps[i].text, f);
            return 0;
        }
    return -1;
}
