/* fit — writing: the fitted constants file. */
#include "fit_impl.h"

/* ---------------------------------------------------------------------------------------------
 * the fitted constants file
 * ------------------------------------------------------------------------------------------- */
typedef struct lines {
    char **l;
    int n, cap;
} lines;

static void lines_free(lines *L)
{
    for (int i = 0; i < L->n; i++)
        free(L->l[i]);
    free(L->l);
}

/* every line of the file (through the io line reader) */
static int lines_read(const char *path, lines *L, rc_error *err)
{
    rc_linereader *lr = rc_linereader_open(path, err);
    if (!lr)
        return err->status;
    const char *line;
    int st;
    while ((st = rc_linereader_next(lr, &line, err)) > 0) {
        if (L->n == L->cap) {
            int nc = L->cap ? 2 * L->cap : 256;
            char **nl = realloc(L->l, sizeof(char *) * (size_t)nc);
            if (!nl) {
                st = RC_ERR(err, RC_ERR_NOMEM, "out of memory");
                break;
            }
            L->l = nl;
            L->cap = nc;
        }
        if (!(L->l[L->n] = rc_strdup(line))) {
            st = RC_ERR(err, RC_ERR_NOMEM, "out of memory");
            break;
        }
        L->n++;
    }
    rc_linereader_close(lr);
    return st;
}

/* canonical path of a file that may not exist yet (its directory must) */
static int canon(const char *path, char *out, size_t len)
{
    char *r = realpath(path, NULL);
    if (r) {
        snprintf(out, len, "%s", r);
        free(r);
        return 0;
    }
    char dir[4096];
    const char *slash = strrchr(path, '/');
    if (slash)
        snprintf(dir, sizeof dir, "%.*s", (int)(slash - path), path);
    else
        snprintf(dir, sizeof dir, ".");
    if (!*dir)
        snprintf(dir, sizeof dir, "/");
    r = realpath(dir, NULL);
    if (!r)
        return -1;
    snprintf(out, len, "%s/%s", r, slash ? slash + 1 : path);
    free(r);
    return 0;
}

/* "value = NEW  ; fitted (was OLD); comment" from the original line */
static char *value_line(const char *orig, double val)
{
    const char *p = orig;
    while (isspace((unsigned char)*p))
        p++;
    int indent = (int)(p - orig);
    const char *eq = strchr(p, '=');
    const char *v = eq ? eq + 1 : p;
    while (isspace((unsigned char)*v))
        v++;
    /* the comment: ';' anywhere, '#' after a blank */
    const char *cm = NULL;
    for (const char *q = v; *q && !cm; q++)
        if (*q == ';' || (*q == '#' && q > v && isspace((unsigned char)q[-1])))
            cm = q;
    size_t vl = cm ? (size_t)(cm - v) : strlen(v);
    while (vl > 0 && isspace((unsigned char)v[vl - 1]))
        vl--;
    const char *ct = "";
    if (cm) {
        ct = cm + 1;
        while (isspace((unsigned char)*ct))
            ct++;
    }
    char num[64];
    snprintf(num, sizeof num, "%.8g", val);
    size_t len = strlen(orig) + vl + 256;
    char *out = malloc(len);
    if (!out)
        return NULL;
    snprintf(out, len, "%*svalue = %-15s ; fitted (was %.*s)%s%s", indent, "", num, (int)vl, v,
             *ct ? "; " : "", ct);
    return out;
}

static int is_fit_section(const char *type)
{
    return !rc_strcasecmp(type, "fit") || !rc_strcasecmp(type, "free") ||
           !rc_strcasecmp(type, "target");
}

static const char *const kTypeLabel[] = {"frequency [Hz]", "damped frequency [Hz]", "damping ratio",
                                         "response", "damper force [N]"};

int rc_fit_check_output(rc_fit *f, const rc_conf *mc, const char *out, int force)
{
    if (!f || !mc || !out)
        return RC_ERR_ARG;
    char co[4096], cm[4096], cf[4096];
    if (!*out)
        return RC_ERR(&f->err, RC_ERR_ARG, "the output file name is empty");
    if (canon(out, co, sizeof co))
        return RC_ERR(&f->err, RC_ERR_IO, "cannot write %s: its directory does not exist", out);
    if (!canon(mc->path, cm, sizeof cm) && !strcmp(co, cm))
        return RC_ERR(&f->err, RC_ERR_ARG,
                      "the output %s is the model file itself: the original is never modified "
                      "(choose another name)",
                      out);
    if (*f->path && !canon(f->path, cf, sizeof cf) && !strcmp(co, cf))
        return RC_ERR(&f->err, RC_ERR_ARG,
                      "the output %s is the fit file itself: the original is never modified "
                      "(choose another name)",
                      out);
    if (!force && access(out, F_OK) == 0)
        return RC_ERR(&f->err, RC_ERR_IO, "%s " RC_EXISTS_NOT_REPLACED, out);
    return RC_OK;
}

int rc_fit_write(const rc_fit *fc, rc_conf *mc, const char *out, int force, const char *command)
{
    rc_fit *f = (rc_fit *)fc;
    if (!f || !mc || !out)
        return RC_ERR_ARG;
    if (!f->ran)
        return RC_ERR(&f->err, RC_ERR_STATE, "no fitted values to write (run the fit first)");
    int cst = rc_fit_check_output(f, mc, out, force);
    if (cst)
        return cst;
    char co[4096];
    if (canon(out, co, sizeof co))
        return RC_ERR(&f->err, RC_ERR_IO, "cannot write %s", out);
    lines L = {NULL, 0, 0};
    if (lines_read(mc->path, &L, &f->err)) {
        lines_free(&L);
        return f->err.status;
    }
    double *pv = rc_calloc((size_t)f->npar + 1, sizeof(double));
    char *drop = rc_calloc((size_t)L.n + 1, 1);
    char **repl = rc_calloc((size_t)L.n + 1, sizeof(char *));
    int *changed = rc_calloc((size_t)f->npar + 1, sizeof(int));
    int ret = RC_OK;
    FILE *fp = NULL;
    char tmp[4200];
    tmp[0] = '\0';
    if (!pv || !drop || !repl || !changed) {
        ret = RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
        goto done;
    }
    rc_fit_get_pars(f, pv);
    for (int i = 0; i < f->nfree; i++) {
        changed[f->fp[i].par] = 1;
        for (int k = 0; k < f->fp[i].ntied; k++)
            changed[f->fp[i].tied[k]] = 1;
    }
    /* fit sections of the model file are left out */
    for (int i = 0; i < mc->nsec; i++) {
        if (!is_fit_section(mc->sec[i].type))
            continue;
        int a = mc->sec[i].line, b = L.n + 1;
        for (int j = 0; j < mc->nsec; j++)
            if (mc->sec[j].line > a && mc->sec[j].line < b)
                b = mc->sec[j].line;
        for (int ln = a; ln < b && ln <= L.n; ln++)
            drop[ln - 1] = 1;
    }
    /* the value lines of the changed parameters */
    int nappend = 0;
    for (int ip = 0; ip < f->npar; ip++) {
        if (!changed[ip])
            continue;
        rc_conf_sec *s = rc_conf_find(mc, "parameter", rc_system_par_name(f->sys, ip));
        rc_conf_kv *kv = s ? rc_conf_get(s, "value") : NULL;
        if (!kv || kv->line < 1 || kv->line > L.n) {
            nappend++;
            continue;
        }
        free(repl[kv->line - 1]);
        repl[kv->line - 1] = value_line(L.l[kv->line - 1], pv[ip]);
        if (!repl[kv->line - 1]) {
            ret = RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
            goto done;
        }
        /* continuation lines of that value */
        for (int ln = kv->line;
             ln < L.n && L.l[ln][0] && isspace((unsigned char)L.l[ln][0]) &&
             strspn(L.l[ln], " \t") < strlen(L.l[ln]) && L.l[ln][strspn(L.l[ln], " \t")] != ';' &&
             L.l[ln][strspn(L.l[ln], " \t")] != '#';
             ln++)
            drop[ln] = 1;
    }
    {
        const char *slash = strrchr(co, '/');
        snprintf(tmp, sizeof tmp, "%.*s/.%s.XXXXXX", (int)(slash - co), co, slash + 1);
        int fd = mkstemp(tmp);
        /* mkstemp makes the file private: give it the mode of the file it replaces, or the
         * usual one of a constants file */
        struct stat st;
        if (fd >= 0)
            fchmod(fd, stat(out, &st) == 0 ? (st.st_mode & 07777) : 0644);
        if (fd < 0 || !(fp = fdopen(fd, "w"))) {
            if (fd >= 0)
                close(fd);
            ret = RC_ERR(&f->err, RC_ERR_IO, "cannot write %s: %s", out, strerror(errno));
            tmp[0] = '\0';
            goto done;
        }
    }
    /* the record of the fit */
    fprintf(fp, "; ---- model updating: written by ridecont fit "
                "--------------------------------------------\n");
    if (command)
        fprintf(fp, "; command: %s\n", command);
    fprintf(fp, "; model: %s%s%s\n", mc->path, strcmp(f->path, mc->path) ? "; fit: " : "",
            strcmp(f->path, mc->path) ? f->path : "");
    fprintf(fp, "; algorithm %s; NLopt %s (%s); %d model evaluations; %d start%s, %s\n", f->algstr,
            rc_fit_result_name(f->result), rc_fit_result_str(f->result), f->evals, f->nstarts,
            f->nstarts == 1 ? "" : "s",
            f->nstarts == 1   ? "one optimum"
            : f->noptima == 1 ? "all reached the same optimum"
                              : "NOT all at the same optimum");
    fprintf(fp, "; objective (sum of squared residuals) %.6g at the start, %.6g fitted\n", f->obj0,
            f->obj);
    fprintf(fp, ";   %-22s %15s %15s %10s %12s\n", "free parameter", "start", "fitted", "change",
            "1-sigma");
    for (int i = 0; i < f->nfree; i++) {
        const rc_fit_param *q = &f->fp[i];
        char sg[32] = "-";
        if (isfinite(q->sigma))
            snprintf(sg, sizeof sg, "%.3g", q->sigma);
        fprintf(fp, ";   %-22s %15.8g %15.8g %+9.2f%% %12s%s%s\n", q->name, q->start, q->value,
                q->start != 0 ? 100 * (q->value / q->start - 1) : 0.0, sg,
                q->flags & RC_FIT_AT_BOUND ? "  at a bound" : "",
                q->flags & (RC_FIT_INSENSITIVE | RC_FIT_UNRESOLVED) ? "  NOT IDENTIFIABLE" : "");
        for (int k = 0; k < q->ntied; k++)
            fprintf(fp, ";     %-20s %15.8g %15.8g %+9.2f%%   (tied to %s)\n",
                    rc_system_par_name(f->sys, q->tied[k]), q->tied_start[k], pv[q->tied[k]],
                    q->start != 0 ? 100 * (q->value / q->start - 1) : 0.0, q->name);
    }
    fprintf(fp, ";   %-22s %-34s %12s %12s %12s %9s\n", "target", "quantity", "value", "start",
            "fitted", "error");
    for (int i = 0; i < f->nres; i++) {
        const rc_fit_resid *q = &f->res[i];
        char nm[64];
        if (q->type == RC_FIT_DAMPER)
            snprintf(nm, sizeof nm, "%s[%d]", q->target, q->point + 1);
        else
            snprintf(nm, sizeof nm, "%s", q->target);
        fprintf(fp, ";   %-22s %-34.34s %12.6g %12.6g %12.6g %+8.3f%%\n", nm,
                q->type <= RC_FIT_DAMPING ? q->what : kTypeLabel[q->type], q->value, q->start,
                q->model, q->value != 0 ? 100 * (q->model / q->value - 1) : 0.0);
    }
    fprintf(fp,
            "; condition number of the sensitivity matrix %.4g. The values before the fit are "
            "kept in the\n; comment of each changed line (\"fitted (was ...)\").\n",
            f->cond);
    fprintf(fp, "; ------------------------------------------------------------------------------"
                "------------\n");
    for (int i = 0; i < L.n; i++) {
        if (drop[i])
            continue;
        fprintf(fp, "%s\n", repl[i] ? repl[i] : L.l[i]);
    }
    if (nappend) {
        for (int ip = 0; ip < f->npar; ip++) {
            if (!changed[ip])
                continue;
            rc_conf_sec *s = rc_conf_find(mc, "parameter", rc_system_par_name(f->sys, ip));
            rc_conf_kv *kv = s ? rc_conf_get(s, "value") : NULL;
            if (kv && kv->line >= 1 && kv->line <= L.n)
                continue;
            fprintf(fp, "[parameter %s]\nvalue = %.8g        ; fitted (was %.8g)\n",
                    rc_system_par_name(f->sys, ip), pv[ip], f->p0[ip]);
        }
    }
    if (fflush(fp) || ferror(fp)) {
        ret = RC_ERR(&f->err, RC_ERR_IO, "cannot write %s: %s", out, strerror(errno));
        goto done;
    }
    if (fclose(fp)) {
        fp = NULL;
        ret = RC_ERR(&f->err, RC_ERR_IO, "cannot write %s: %s", out, strerror(errno));
        goto done;
    }
    fp = NULL;
    if (rename(tmp, out)) {
        ret = RC_ERR(&f->err, RC_ERR_IO, "cannot write %s: %s", out, strerror(errno));
        goto done;
    }
    tmp[0] = '\0';
done:
    if (fp)
        fclose(fp);
    if (tmp[0])
        unlink(tmp);
    if (repl)
        for (int i = 0; i < L.n; i++)
            free(repl[i]);
    free(repl);
    free(drop);
    free(changed);
    free(pv);
    lines_free(&L);
    return ret;
}
