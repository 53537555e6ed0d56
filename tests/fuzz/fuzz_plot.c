/* Fuzz harness: gnuplot script generation from names the user or the files control (legend and
 * file name, title, column names, x and y choices, image name). The input is split at NUL bytes
 * into those strings. The script must stay a script of ridecont's own commands: outside the
 * datablocks every line is a comment, a set/unset/plot command or a plot continuation, and
 * outside quoted strings no command separator, shell escape or backquote appears. */
#include "fuzz.h"

#define NF 8

/* the line with quoted strings removed; 0 when a quote is not closed */
static int unquote(const char *l, char *out)
{
    size_t k = 0;
    for (const char *p = l; *p; p++) {
        if (*p == '\'') {
            for (p++; *p && !(*p == '\'' && p[1] != '\''); p++)
                if (*p == '\'')
                    p++; /* '' inside */
            if (!*p)
                return 0;
            continue;
        }
        if (*p == '"') {
            for (p++; *p && *p != '"'; p++)
                if (*p == '\\' && p[1])
                    p++;
            if (!*p)
                return 0;
            continue;
        }
        out[k++] = *p;
    }
    out[k] = '\0';
    return 1;
}

static void check_script(const char *s)
{
    size_t n = strlen(s);
    char *line = malloc(n + 1), *bare = malloc(n + 1);
    if (!line || !bare)
        abort();
    int in_block = 0, continued = 0;
    for (const char *p = s; *p;) {
        size_t len = strcspn(p, "\n");
        memcpy(line, p, len);
        line[len] = '\0';
        p += len + (p[len] == '\n');
        if (in_block) {
            in_block = strcmp(line, "EOD") != 0;
            continue;
        }
        if (!unquote(line, bare))
            abort();
        if (line[0] == '#') { /* a comment must not continue onto the next line */
            if (len && line[len - 1] == '\\')
                abort();
            continue;
        }
        if (strpbrk(bare, ";`!"))
            abort();
        size_t bl = strlen(bare);
        int cont = bl && bare[bl - 1] == '\\';
        if (!continued && bare[0] == '$' && strstr(bare, " << EOD"))
            in_block = 1;
        else if (!continued && strncmp(bare, "set ", 4) && strncmp(bare, "unset ", 6) &&
                 strncmp(bare, "plot ", 5) && bare[0])
            abort();
        continued = cont;
    }
    free(line);
    free(bare);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = fuzz_text(data, size);
    if (!text)
        return 0;
    const char *f[NF];
    size_t at = 0;
    for (int i = 0; i < NF; i++) {
        f[i] = at <= size ? text + at : "";
        at += strlen(f[i]) + 1;
    }
    /* a branch of 5 rows with the user's names for the parameter and the monitor column */
    char *names[9] = {"BR", "PT", "TY", "LAB", (char *)f[3], "L2", (char *)f[4], "STAB", "MU"};
    char *units[9] = {"", "", "", "", (char *)f[5], "", "", "", ""};
    double v[5 * 9];
    for (int r = 0; r < 5; r++) {
        double row[9] = {1, r + 1, r == 2 ? RC_PT_LP : RC_PT_NONE, r == 2 ? 1 : 0,
                         0.1 * r, 1 + r % 3, 2 - 0.2 * r * r, r < 3, 0.5};
        memcpy(v + 9 * r, row, sizeof row);
    }
    int starts[2] = {0, 5};
    rc_table t = {9, 5, names, units, NULL, v, starts, 1, NULL, NULL, NULL, NULL, 'b', ""};
    snprintf(t.model, sizeof t.model, "%s", f[6]);
    rc_plot *pl = rc_plot_create();
    char out[600];
    snprintf(out, sizeof out, "%.500s.png", f[7]);
    if (pl && !rc_plot_add_table(pl, &t, f[0]) && !rc_plot_set_output(pl, out) &&
        !rc_plot_set_title(pl, *f[1] ? f[1] : NULL) && !rc_plot_set_x(pl, *f[2] ? f[2] : NULL) &&
        !rc_plot_add_y(pl, *f[4] ? f[4] : "L2")) {
        char *s = rc_plot_script(pl);
        if (s)
            check_script(s);
        free(s);
    }
    rc_plot_free(pl);
    free(text);
    return 0;
}
