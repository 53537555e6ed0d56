/* io — b/s/d files: writing point by point, reading solutions and branch tables. */
#define __STDC_WANT_IEC_60559_BFP_EXT__ 1 /* strfromd (ISO/IEC TS 18661-1, C23) */
#include "io.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#define RC_IO_VERSION "ridecont 0.1"

/* strfromd: glibc from 2.25 (ISO/IEC TS 18661-1); elsewhere the numbers go through snprintf */
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 25))
#define RC_IO_STRFROMD 1
#endif

/* A text formatted in memory and written whole by emit(); its buffer is kept and reused from
 * point to point (it grows to the largest block and then allocates no more). */
typedef struct rc_text {
    char *buf;
    size_t len, cap;
    int failed; /* an allocation failed: the text is incomplete */
} rc_text;

struct rc_output {
    rc_error err;
    const rc_system *sys;
    int fd_b, fd_s, fd_d; /* -1 when not open */
    char path_b[4096], path_s[4096], path_d[4096];
    int label_offset, branch_offset;
    int header_done;
    int kind, icp, nmon;
    char **monnames, **monunits;

    double *yrows;    /* an s block's outputs, a row of nout per row of the solution */
    size_t yrows_cap; /* doubles allocated at yrows */
    /* the b and d rows held back since the last write (output_rows), and a point's s block */
    rc_text text[3];
    double written_at; /* when the rows were last written (CLOCK_MONOTONIC, s) */
    double hold;       /* how long rows may be held back (s; rc_output_set_hold) */
    char note[1024];
    char notice[RC_ERRMSG_MAX]; /* what opening repaired, "" when nothing */
};

RC_ERROR_ACCESSORS(output)

/* Opens one of the run's files. Every mode appends (the writer always adds at the end); a
 * file to replace is truncated only once the run's lock is held (truncate_file). */
static int open_file(const char *path, int mode, rc_error *err)
{
    int flags = O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC;
    if (mode == RC_OUTPUT_CREATE)
        flags |= O_EXCL;
    int fd = open(path, flags, 0644);
    if (fd < 0) {
        if (errno == EEXIST)
            RC_ERR(err, RC_ERR_IO,
                   "%s " RC_EXISTS_NOT_REPLACED, path);
        else
            RC_ERR(err, RC_ERR_IO, "cannot open %s: %s", path, strerror(errno));
    }
    return fd;
}

/* Empties a regular file (a device such as /dev/null given as a file is left alone). */
static int truncate_file(int fd, const char *path, rc_error *err)
{
    struct stat st;
    if (fstat(fd, &st) == 0 && !S_ISREG(st.st_mode))
        return RC_OK;
    if (ftruncate(fd, 0))
        return RC_ERR(err, RC_ERR_IO, "cannot truncate %s: %s", path, strerror(errno));
    return RC_OK;
}

/* The lock on a run: an exclusive flock on its b-file, held while the output is open. Two
 * writers of the same files would interleave blocks and repeat branch numbers and labels,
 * so a second one is refused at once rather than made to wait. */
static int lock_run(int fd, const char *path, rc_error *err)
{
    if (flock(fd, LOCK_EX | LOCK_NB) == 0)
        return RC_OK;
    if (errno == EWOULDBLOCK)
        return RC_ERR(err, RC_ERR_IO,
                      "%s is being written by another ridecont run; wait until it ends or "
                      "write to other files", path);
    return RC_ERR(err, RC_ERR_IO, "cannot lock %s: %s", path, strerror(errno));
}

/* Writes one formatted row or block with a single write (a signal or a kill between two
 * points never leaves half of it); when the disk is full or the write fails part way, the
 * part written is cut off again, so the file ends with the last whole row or block. The files
 * are opened O_APPEND and the run's lock keeps other writers out, so the entry began `done`
 * bytes before the end: its start is asked for only on that failure, not before every write
 * (a system call a point and file saved). */
static int emit(rc_output *o, int fd, const char *path, const char *buf, size_t len)
{
    size_t done = 0;
    while (done < len) {
        ssize_t n = write(fd, buf + done, len - done);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0) {
            int e = n < 0 ? errno : ENOSPC;
            off_t end = done > 0 ? lseek(fd, 0, SEEK_END) : -1;
            if (end >= (off_t)done && ftruncate(fd, end - (off_t)done) == 0)
                return RC_ERR(&o->err, RC_ERR_IO,
                              "writing %s failed: %s (its incomplete last entry was removed)",
                              path, strerror(e));
            return RC_ERR(&o->err, RC_ERR_IO, "writing %s failed: %s", path, strerror(e));
        }
        done += (size_t)n;
    }
    return RC_OK;
}

/* The rows are held back at most this many bytes a file, and by default this long (seconds):
 * written a point at a time they took two system calls a point (4 % of a 550-point Duffing
 * run). */
static const double kRowsHold = 0.1;
static const size_t kRowsBytes = 1 << 16;

/* Room for `more` characters and the terminating NUL at the end of t; 0, or -1 (t->failed
 * set) when the buffer cannot grow. */
static int text_reserve(rc_text *t, size_t more)
{
    if (t->failed)
        return -1;
    if (t->len + more + 1 <= t->cap)
        return 0;
    size_t cap = t->cap ? t->cap : 256;
    while (cap < t->len + more + 1)
        cap *= 2;
    char *b = realloc(t->buf, cap);
    if (!b) {
        t->failed = 1;
        return -1;
    }
    t->buf = b;
    t->cap = cap;
    return 0;
}

/* Appends the NUL-terminated s, padded with spaces to `width` characters (on the left when
 * width > 0, on the right when width < 0, as printf's %*s and %-*s). */
static void text_pad(rc_text *t, int width, const char *s)
{
    size_t n = strlen(s), w = (size_t)(width < 0 ? -width : width);
    size_t pad = w > n ? w - n : 0;
    if (text_reserve(t, n + pad))
        return;
    if (width > 0) {
        memset(t->buf + t->len, ' ', pad);
        t->len += pad;
    }
    memcpy(t->buf + t->len, s, n);
    t->len += n;
    if (width < 0) {
        memset(t->buf + t->len, ' ', pad);
        t->len += pad;
    }
    t->buf[t->len] = '\0';
}

/* Appends what printf(fmt, ...) prints (headers and other rare lines). */
static void text_printf(rc_text *t, const char *fmt, ...)
{
    va_list ap, aq;
    va_start(ap, fmt);
    va_copy(aq, ap);
    char small[256];
    int n = vsnprintf(small, sizeof small, fmt, ap);
    va_end(ap);
    if (n >= 0 && (size_t)n < sizeof small) {
        text_pad(t, 0, small);
    } else if (n >= 0 && !text_reserve(t, (size_t)n)) {
        vsnprintf(t->buf + t->len, (size_t)n + 1, fmt, aq);
        t->len += (size_t)n;
    } else if (n < 0) {
        t->failed = 1;
    }
    va_end(aq);
}

/* Appends v as printf's "%*d" with this width. */
static void text_int(rc_text *t, int width, int v)
{
    char d[16];
    int k = (int)sizeof d - 1;
    d[k] = '\0';
    unsigned u = v < 0 ? 0u - (unsigned)v : (unsigned)v;
    do {
        d[--k] = (char)('0' + u % 10);
        u /= 10;
    } while (u);
    if (v < 0)
        d[--k] = '-';
    text_pad(t, width, d + k);
}

/* ---- decimal digits of a double, printf's %.Pe without printf -------------------------------
 * x is scaled by a power of ten into [10^P, 10^(P+1)) in double-double arithmetic (a pair hi
 * + lo, about 106 bits; T. J. Dekker, A floating-point technique for extending the available
 * precision, Numer. Math. 18, 1971): one product with, or quotient by, 10^k from a table of
 * pairs, whose relative error is below 2^-96; the integer nearest to the scaled value is the
 * digits. When the scaled value
 * lies within that error of a half-way point (or |x| is outside 1e-290 .. 1e300, not 0) the
 * rounding is not decided and the caller converts with strfromd, which is exact: the result
 * is always printf's. */
typedef struct dd {
    double hi, lo;
} dd;

static dd dd_mul(dd a, dd b)
{
    double p = a.hi * b.hi, e = fma(a.hi, b.hi, -p) + (a.hi * b.lo + a.lo * b.hi);
    dd r = {p + e, 0};
    r.lo = e - (r.hi - p);
    return r;
}

static dd dd_div(dd a, dd b)
{
    double q1 = a.hi / b.hi;
    dd t = dd_mul((dd){q1, 0}, b);
    double r = ((a.hi - t.hi) - t.lo + a.lo) / b.hi; /* a.hi - t.hi is exact */
    dd q = {q1 + r, 0};
    q.lo = r - (q.hi - q1);
    return q;
}

/* 10^k for k = 0 .. 308 as pairs hi + lo: hi the double nearest to 10^k, lo the double
 * nearest to 10^k - hi (exact for k <= 22; otherwise within 2^-106 relative). Computed in exact
 * rational arithmetic. */
static const dd kPow10[309] = {
    {0x1.0000000000000p+0, 0}, {0x1.4000000000000p+3, 0}, {0x1.9000000000000p+6, 0},
    {0x1.f400000000000p+9, 0}, {0x1.3880000000000p+13, 0}, {0x1.86a0000000000p+16, 0},
    {0x1.e848000000000p+19, 0}, {0x1.312d000000000p+23, 0}, {0x1.7d78400000000p+26, 0},
    {0x1.dcd6500000000p+29, 0}, {0x1.2a05f20000000p+33, 0}, {0x1.74876e8000000p+36, 0},
    {0x1.d1a94a2000000p+39, 0}, {0x1.2309ce5400000p+43, 0}, {0x1.6bcc41e900000p+46, 0},
    {0x1.c6bf526340000p+49, 0}, {0x1.1c37937e08000p+53, 0}, {0x1.6345785d8a000p+56, 0},
    {0x1.bc16d674ec800p+59, 0}, {0x1.158e460913d00p+63, 0}, {0x1.5af1d78b58c40p+66, 0},
    {0x1.b1ae4d6e2ef50p+69, 0}, {0x1.0f0cf064dd592p+73, 0},
    {0x1.52d02c7e14af6p+76, 0x1.0000000000000p+23},
    {0x1.a784379d99db4p+79, 0x1.0000000000000p+24},
    {0x1.08b2a2c280291p+83, -0x1.b000000000000p+29},
    {0x1.4adf4b7320335p+86, -0x1.1c00000000000p+32},
    {0x1.9d971e4fe8402p+89, -0x1.8c00000000000p+33},
    {0x1.027e72f1f1281p+93, 0x1.8440000000000p+38},
    {0x1.431e0fae6d721p+96, 0x1.f2a8000000000p+42},
    {0x1.93e5939a08ceap+99, -0x1.215c000000000p+44},
    {0x1.f8def8808b024p+102, 0x1.4b26800000000p+48},
    {0x1.3b8b5b5056e17p+106, -0x1.3107f00000000p+52},
    {0x1.8a6e32246c99cp+109, 0x1.82b6140000000p+55},
    {0x1.ed09bead87c03p+112, 0x1.e363990000000p+58},
    {0x1.3426172c74d82p+116, 0x1.5c3c7f4000000p+61},
    {0x1.812f9cf7920e3p+119, -0x1.265a307800000p+65},
    {0x1.e17b84357691bp+122, 0x1.900f436a00000p+68},
    {0x1.2ced32a16a1b1p+126, 0x1.e826288900000p+70},
    {0x1.78287f49c4a1dp+129, 0x1.988becaad0000p+75},
    {0x1.d6329f1c35ca5p+132, -0x1.0151182a7c000p+78},
    {0x1.25dfa371a19e7p+136, -0x1.069578d46c000p+79},
    {0x1.6f578c4e0a061p+139, -0x1.29075ae130e00p+85},
    {0x1.cb2d6f618c879p+142, -0x1.cd24c665f4600p+86},
    {0x1.1efc659cf7d4cp+146, -0x1.c80dbeffee2f0p+92},
    {0x1.66bb7f0435c9ep+149, 0x1.c5eed14016454p+95},
    {0x1.c06a5ec5433c6p+152, 0x1.bb542c80deb48p+95},
    {0x1.18427b3b4a05cp+156, -0x1.babad90bdd33dp+101},
    {0x1.5e531a0a1c873p+159, -0x1.14b4c7a76a406p+105},
    {0x1.b5e7e08ca3a8fp+162, 0x1.a61e066ebb2f9p+108},
    {0x1.11b0ec57e649ap+166, -0x1.782d3bfacb025p+112},
    {0x1.561d276ddfdc0p+169, 0x1.4e3ba83411e91p+112},
    {0x1.aba4714957d30p+172, 0x1.a1ca924116636p+115},
    {0x1.0b46c6cdd6e3ep+176, 0x1.051e9b68adfe2p+119},
    {0x1.4e1878814c9cep+179, -0x1.d73337b7a4d05p+125},
    {0x1.a19e96a19fc41p+182, -0x1.3400169638118p+126},
    {0x1.05031e2503da9p+186, -0x1.b020038778c2cp+132},
    {0x1.4643e5ae44d13p+189, -0x1.1c28046956f37p+135},
    {0x1.97d4df19d6057p+192, 0x1.9ccdfa7c534fcp+138},
    {0x1.fdca16e04b86dp+195, 0x1.0401791b6823bp+141},
    {0x1.3e9e4e4c2f344p+199, 0x1.2280ebb121165p+145},
    {0x1.8e45e1df3b015p+202, 0x1.6b21269d695bep+148},
    {0x1.f1d75a5709c1bp+205, -0x1.3a168fbb3c4d3p+151},
    {0x1.3726987666191p+209, -0x1.444e19d505b04p+155},
    {0x1.84f03e93ff9f5p+212, -0x1.2ac340948e389p+157},
    {0x1.e62c4e38ff872p+215, 0x1.1517de8c9c729p+159},
    {0x1.2fdbb0e39fb47p+219, 0x1.2b4bbac5f871ep+165},
    {0x1.7bd29d1c87a19p+222, 0x1.d87aa5ddda398p+166},
    {0x1.dac74463a989fp+225, 0x1.93a653d55431fp+171},
    {0x1.28bc8abe49f64p+229, -0x1.83b80b9aab60cp+175},
    {0x1.72ebad6ddc73dp+232, -0x1.e4a60e815638fp+178},
    {0x1.cfa698c95390cp+235, -0x1.5dcf9221abc73p+181},
    {0x1.21c81f7dd43a7p+239, 0x1.255e44aaf4a38p+185},
    {0x1.6a3a275d49491p+242, 0x1.bad75756c7318p+186},
    {0x1.c4c8b1349b9b5p+245, 0x1.8a634b4b1e3f7p+191},
    {0x1.1afd6ec0e1411p+249, 0x1.767e0f0ef2e7bp+195},
    {0x1.61bcca7119916p+252, -0x1.2be26d2d505e7p+198},
    {0x1.ba2bfd0d5ff5bp+255, 0x1.1249ef0eb713fp+200},
    {0x1.145b7e285bf99p+259, -0x1.52472a5b364e2p+202},
    {0x1.59725db272f7fp+262, 0x1.9649c2c37f079p+207},
    {0x1.afcef51f0fb5fp+265, -0x1.08f322e84da10p+204},
    {0x1.0de1593369d1bp+269, 0x1.7eb4d0145d9efp+215},
    {0x1.5159af8044462p+272, 0x1.bcc40832ea0d7p+217},
    {0x1.a5b01b605557bp+275, -0x1.d40af5c05b6f4p+220},
    {0x1.078e111c3556dp+279, -0x1.12436ccc1c92cp+225},
    {0x1.4971956342ac8p+282, -0x1.5b511ffc8edddp+226},
    {0x1.9bcdfabc1357ap+285, -0x1.b22567fbb2954p+229},
    {0x1.0160bcb58c16cp+289, 0x1.78544f8158316p+234},
    {0x1.41b8ebe2ef1c7p+292, 0x1.d6696361ae3dbp+237},
    {0x1.922726dbaae39p+295, 0x1.300ef0e867348p+238},
    {0x1.f6b0f092959c7p+298, 0x1.2f8255a450203p+244},
    {0x1.3a2e965b9d81dp+302, -0x1.c24e8a794debep+248},
    {0x1.88ba3bf284e24p+305, -0x1.32e22d17a166ep+251},
    {0x1.eae8caef261adp+308, -0x1.7f9ab85d89c09p+254},
    {0x1.32d17ed577d0cp+312, -0x1.bf02cce9d8616p+256},
    {0x1.7f85de8ad5c4fp+315, -0x1.1761c012273cep+260},
    {0x1.df67562d8b363p+318, -0x1.ae9d180b58861p+264},
    {0x1.2ba095dc7701ep+322, -0x1.8d222f071753cp+268},
    {0x1.7688bb5394c25p+325, 0x1.f2a8a6e45ae8fp+266},
    {0x1.d42aea2879f2ep+328, 0x1.137a9684eb8d2p+274},
    {0x1.249ad2594c37dp+332, -0x1.4f4d87b3b31f4p+276},
    {0x1.6dc186ef9f45cp+335, 0x1.2e6f8b2fb00c7p+280},
    {0x1.c931e8ab87173p+338, 0x1.7a0b6dfb9c0f9p+283},
    {0x1.1dbf316b346e8p+342, -0x1.3b8db42be7643p+283},
    {0x1.652efdc6018a2p+345, -0x1.8a712136e13d3p+286},
    {0x1.be7abd3781ecap+348, 0x1.f09794b3db33ap+294},
    {0x1.170cb642b133fp+352, -0x1.c9a1430f96ffcp+298},
    {0x1.5ccfe3d35d80ep+355, 0x1.87ecd8590680ap+300},
    {0x1.b403dcc834e12p+358, -0x1.0b0bf8c85befap+304},
    {0x1.108269fd210cbp+362, 0x1.6462120b1a290p+306},
    {0x1.54a3047c694fep+365, -0x1.2142b4b90fa66p+310},
    {0x1.a9cbc59b83a3dp+368, 0x1.4b364f0c56380p+314},
    {0x1.0a1f5b8132466p+372, 0x1.4f01f167b5e30p+318},
    {0x1.4ca732617ed80p+375, -0x1.74f648f97290fp+319},
    {0x1.9fd0fef9de8e0p+378, -0x1.d233db37cf353p+322},
    {0x1.03e29f5c2b18cp+382, -0x1.23606902e1814p+326},
    {0x1.44db473335defp+385, -0x1.6c38834399e19p+329},
    {0x1.961219000356bp+388, -0x1.71d1a90520168p+334},
    {0x1.fb969f40042c5p+391, 0x1.31b9ecb997e3ep+337},
    {0x1.3d3e2388029bbp+395, 0x1.3f1433f3feee7p+341},
    {0x1.8c8dac6a0342ap+398, 0x1.1db281e1fd541p+343},
    {0x1.efb1178484135p+401, -0x1.4d706ed2c1ab7p+347},
    {0x1.35ceaeb2d28c1p+405, -0x1.4199150ee42cap+349},
    {0x1.83425a5f872f1p+408, 0x1.370052d6b1642p+353},
    {0x1.e412f0f768fadp+411, 0x1.c26033c62ede9p+357},
    {0x1.2e8bd69aa19ccp+415, 0x1.997c205bdd4b2p+361},
    {0x1.7a2ecc414a03fp+418, 0x1.ffdb2872d49dep+364},
    {0x1.d8ba7f519c84fp+421, 0x1.7fd1f28f89c56p+367},
    {0x1.27748f9301d32p+425, -0x1.901cc86649e4ap+371},
    {0x1.7151b377c247ep+428, 0x1.7b80b0047445dp+369},
    {0x1.cda62055b2d9ep+431, -0x1.f12cf91fd3754p+377},
    {0x1.2087d4358fc82p+435, 0x1.c943e44c1bd6bp+381},
    {0x1.68a9c942f3ba3p+438, 0x1.dca6eaf916631p+381},
    {0x1.c2d43b93b0a8cp+441, -0x1.6b0bd69229011p+386},
    {0x1.19c4a53c4e697p+445, 0x1.8e8c4cf2532fbp+391},
    {0x1.6035ce8b6203dp+448, 0x1.e45ec05dcff73p+393},
    {0x1.b843422e3a84dp+451, -0x1.d144c7c55e058p+397},
    {0x1.132a095ce4930p+455, -0x1.4595f9b6b586ep+400},
    {0x1.57f48bb41db7cp+458, -0x1.96fb782462e8ap+403},
    {0x1.adf1aea12525bp+461, -0x1.fcba562d7ba2cp+406},
    {0x1.0cb70d24b7379p+465, -0x1.1efa3aee36a2ep+411},
    {0x1.4fe4d06de5057p+468, -0x1.9ae326a7112e5p+412},
    {0x1.a3de04895e46dp+471, -0x1.8066fc14355e8p+417},
    {0x1.066ac2d5daec4p+475, -0x1.c1017632856c3p+419},
    {0x1.4805738b51a75p+478, -0x1.18a0e9df9363ap+423},
    {0x1.9a06d06e26112p+481, 0x1.426db7510f86fp+425},
    {0x1.00444244d7cabp+485, 0x1.326124a4aa6d1p+431},
    {0x1.405552d60dbd6p+488, 0x1.fbe5b73754217p+432},
    {0x1.906aa78b912ccp+491, -0x1.614836beb5b59p+437},
    {0x1.f485516e7577fp+494, -0x1.b99a446e6322fp+440},
    {0x1.38d352e5096afp+498, 0x1.affe54ec0828ap+442},
    {0x1.8708279e4bc5bp+501, -0x1.e40215d8f5cd3p+445},
    {0x1.e8ca3185deb72p+504, -0x1.9740a6d3ccd02p+450},
    {0x1.317e5ef3ab327p+508, 0x1.7797bb9ffdeccp+446},
    {0x1.7dddf6b095ff1p+511, -0x1.fc5504aaf0053p+456},
    {0x1.dd55745cbb7edp+514, -0x1.eda91756b019fp+457},
    {0x1.2a5568b9f52f4p+518, 0x1.65bb28b4e8f7ep+462},
    {0x1.74eac2e8727b1p+521, 0x1.bf29f2e22335ep+465},
    {0x1.d22573a28f19dp+524, 0x1.8bbd1be6ab00dp+470},
    {0x1.2357684599702p+528, 0x1.775631702ae08p+474},
    {0x1.6c2d4256ffcc3p+531, -0x1.56a2119e533adp+474},
    {0x1.c73892ecbfbf4p+534, -0x1.358952c0bd013p+480},
    {0x1.1c835bd3f7d78p+538, 0x1.3e8a2c4789df4p+484},
    {0x1.63a432c8f5cd6p+541, 0x1.8e2cb7596c571p+487},
    {0x1.bc8d3f7b3340cp+544, -0x1.c9035a0712651p+485},
    {0x1.15d847ad00087p+548, 0x1.f712ef3ddca40p+494},
    {0x1.5b4e5998400a9p+551, 0x1.74d7ab0d53cd1p+497},
    {0x1.b221effe500d4p+554, -0x1.2df26a2f573fbp+500},
    {0x1.0f5535fef2084p+558, 0x1.43487da269783p+504},
    {0x1.532a837eae8a5p+561, 0x1.941a9d0b03d64p+507},
    {0x1.a7f5245e5a2cfp+564, -0x1.06debbb23b343p+510},
    {0x1.08f936baf85c1p+568, 0x1.b769956135fecp+513},
    {0x1.4b378469b6732p+571, -0x1.ed5e02a33e40dp+517},
    {0x1.9e056584240fep+574, -0x1.a2d60d3037440p+518},
    {0x1.02c35f729689fp+578, -0x1.4171720f88a2ap+524},
    {0x1.4374374f3c2c6p+581, 0x1.6e32316c9534cp+527},
    {0x1.945145230b378p+584, -0x1.b20a11c22bf0cp+527},
    {0x1.f965966bce056p+587, -0x1.0f464b195b768p+531},
    {0x1.3bdf7e0360c36p+591, -0x1.2a62fbbbf64a8p+537},
    {0x1.8ad75d8438f43p+594, 0x1.16088aaa1845cp+539},
    {0x1.ed8d34e547314p+597, -0x1.48eaa556c351bp+541},
    {0x1.3478410f4c7ecp+601, 0x1.cc9b562a717b4p+547},
    {0x1.819651531f9e8p+604, -0x1.c03dd44af225fp+550},
    {0x1.e1fbe5a7e7861p+607, 0x1.cfb2b6a251509p+553},
    {0x1.2d3d6f88f0b3dp+611, -0x1.78c1376a34b6ap+555},
    {0x1.788ccb6b2ce0cp+614, 0x1.14873d5d9f0dep+559},
    {0x1.d6affe45f818fp+617, 0x1.59a90cb506d15p+562},
    {0x1.262dfeebbb0f9p+621, 0x1.ec04d3f892217p+567},
    {0x1.6fb97ea6a9d38p+624, -0x1.31f3ee1292ac7p+569},
    {0x1.cba7de5054486p+627, -0x1.7e70e99737579p+572},
    {0x1.1f48eaf234ad4p+631, -0x1.778348ff414b6p+577},
    {0x1.671b25aec1d89p+634, -0x1.d5641b3f119e3p+580},
    {0x1.c0e1ef1a724ebp+637, -0x1.4abd220ed605cp+583},
    {0x1.188d357087713p+641, -0x1.4eb6354945c3ap+587},
    {0x1.5eb082cca94d7p+644, 0x1.5d9c3d6468cb8p+590},
    {0x1.b65ca37fd3a0dp+647, 0x1.6a06997b05fccp+592},
    {0x1.11f9e62fe4448p+651, 0x1.e2441fece3be0p+596},
    {0x1.56785fbbdd55ap+654, 0x1.2d6a93f40e56cp+600},
    {0x1.ac1677aad4ab1p+657, -0x1.0e758e1ddc273p+602},
    {0x1.0b8e0acac4eafp+661, -0x1.d484bc6954cc4p+607},
    {0x1.4e718d7d7625ap+664, 0x1.6cb428f8ac016p+609},
    {0x1.a20df0dcd3af1p+667, -0x1.1c0f6664947f2p+613},
    {0x1.0548b68a044d6p+671, 0x1.ce76600123309p+617},
    {0x1.469ae42c8560cp+674, 0x1.084fe005aff2cp+618},
    {0x1.98419d37a6b8fp+677, 0x1.4a63d8071bef7p+621},
    {0x1.fe52048590673p+680, -0x1.318198fb8e8a6p+625},
    {0x1.3ef342d37a408p+684, -0x1.bef0ff9d39168p+629},
    {0x1.8eb0138858d0ap+687, -0x1.17569fc243ae1p+633},
    {0x1.f25c186a6f04cp+690, 0x1.45a7709a56ccep+635},
    {0x1.37798f4285630p+694, -0x1.9a3baccfc4e00p+640},
    {0x1.8557f31326bbbp+697, 0x1.ff3567fc49e80p+643},
    {0x1.e6adefd7f06aap+700, 0x1.7f02c1fb5c621p+646},
    {0x1.302cb5e6f642ap+704, 0x1.ef61b93d19bd4p+650},
    {0x1.7c37e360b3d35p+707, 0x1.ace89e3180b26p+651},
    {0x1.db45dc38e0c82p+710, 0x1.8608b16f7837cp+656},
    {0x1.290ba9a38c7d1p+714, 0x1.f3c56ee5ab22dp+660},
    {0x1.734e940c6f9c6p+717, -0x1.1e926ac1d428fp+662},
    {0x1.d022390f8b837p+720, 0x1.4ce47d46db667p+666},
    {0x1.221563a9b7323p+724, -0x1.aff131b3b6e00p+670},
    {0x1.6a9abc9424febp+727, 0x1.c82503beb6d01p+672},
    {0x1.c5416bb92e3e6p+730, 0x1.d172257324208p+672},
    {0x1.1b48e353bce70p+734, -0x1.dba31513012d7p+679},
    {0x1.621b1c28ac20cp+737, -0x1.2945ed2be0bc7p+683},
    {0x1.baa1e332d728fp+740, -0x1.73976876d8eb8p+686},
    {0x1.14a52dffc6799p+744, 0x1.2f82bd6b70d9ap+689},
    {0x1.59ce797fb817fp+747, 0x1.bdb1b66326880p+693},
    {0x1.b04217dfa61dfp+750, 0x1.2d1e23fbf02a0p+696},
    {0x1.0e294eebc7d2cp+754, -0x1.c3cd298289e5cp+700},
    {0x1.51b3a2a6b9c76p+757, 0x1.cb3f8c1cd3a0dp+703},
    {0x1.a6208b5068394p+760, 0x1.f07b792044482p+703},
    {0x1.07d457124123dp+764, -0x1.d9365a897aaa6p+710},
    {0x1.49c96cd6d16ccp+767, -0x1.4f83f12bd954fp+713},
    {0x1.9c3bc80c85c7fp+770, -0x1.a364ed76cfaa3p+716},
    {0x1.01a55d07d39cfp+774, 0x1.e783ae56f8d68p+718},
    {0x1.420eb449c8843p+777, -0x1.9e9b661348f3ep+721},
    {0x1.9292615c3aa54p+780, -0x1.81908fe606cc3p+726},
    {0x1.f736f9b3494e9p+783, -0x1.e1f4b3df887f4p+729},
    {0x1.3a825c100dd11p+787, 0x1.52c70f944ab07p+733},
    {0x1.8922f31411456p+790, -0x1.58872c86a2a37p+736},
    {0x1.eb6bafd91596bp+793, 0x1.455c215ed2cefp+737},
    {0x1.33234de7ad7e3p+797, -0x1.34a66b24bc3ebp+741},
    {0x1.7fec216198ddcp+800, -0x1.6074017b7ad39p+746},
    {0x1.dfe729b9ff153p+803, -0x1.b89101da59888p+749},
    {0x1.2bf07a143f6d4p+807, -0x1.935aa12877f55p+753},
    {0x1.76ec98994f489p+810, -0x1.f831497295f2ap+756},
    {0x1.d4a7bebfa31abp+813, -0x1.763d9bcf3b6f5p+759},
    {0x1.24e8d737c5f0bp+817, -0x1.69e6816185259p+763},
    {0x1.6e230d05b76cdp+820, 0x1.3b9fde4619911p+766},
    {0x1.c9abd04725481p+823, -0x1.75782a28600abp+769},
    {0x1.1e0b622c774d0p+827, 0x1.9694e5a6c3f95p+773},
    {0x1.658e3ab795204p+830, 0x1.fc3a1f1074f7bp+776},
    {0x1.bef1c9657a686p+833, -0x1.84b7592b6dca7p+779},
    {0x1.17571ddf6c814p+837, -0x1.f2f297bb249e8p+783},
    {0x1.5d2ce55747a18p+840, 0x1.9050c2561239ep+786},
    {0x1.b4781ead1989ep+843, 0x1.f464f2eb96c85p+789},
    {0x1.10cb132c2ff63p+847, 0x1.c5f8be99f1e99p+790},
    {0x1.54fdd7f73bf3cp+850, -0x1.7222446fe4670p+795},
    {0x1.aa3d4df50af0bp+853, -0x1.ceaad58bdd80cp+798},
    {0x1.0a6650b926d67p+857, -0x1.109562bbb5384p+803},
    {0x1.4cffe4e7708c0p+860, 0x1.ab4544955d79bp+806},
    {0x1.a03fde214caf1p+863, -0x1.e9e96a454b27ep+809},
    {0x1.0427ead4cfed6p+867, 0x1.4dce1d94b1071p+813},
    {0x1.4531e58a03e8cp+870, -0x1.7af96c188adc9p+814},
    {0x1.967e5eec84e2fp+873, -0x1.d9b7c71ead93cp+817},
    {0x1.fc1df6a7a61bbp+876, -0x1.94096e39963e3p+822},
    {0x1.3d92ba28c7d15p+880, -0x1.7c85e4e3fde6ep+826},
    {0x1.8cf768b2f9c5ap+883, -0x1.b74ebc39fac12p+828},
    {0x1.f03542dfb8370p+886, 0x1.dadd94b7868e9p+831},
    {0x1.362149cbd3226p+890, 0x1.28ca7cf2b4192p+835},
    {0x1.83a99c3ec7eb0p+893, -0x1.468171e84f705p+839},
    {0x1.e494034e79e5cp+896, -0x1.9821ce62634c6p+842},
    {0x1.2edc82110c2f9p+900, 0x1.00eadf0281f04p+846},
    {0x1.7a93a2954f3b8p+903, -0x1.beda693cdd93bp+849},
    {0x1.d9388b3aa30a5p+906, 0x1.d16efc73eb077p+852},
    {0x1.27c35704a5e67p+910, 0x1.a2e55dc872e4ap+856},
    {0x1.71b42cc5cf601p+913, 0x1.0b9eb53a8f9ddp+859},
    {0x1.ce2137f743382p+916, -0x1.b1799d76cc7acp+862},
    {0x1.20d4c2fa8a031p+920, -0x1.dd804d47f9975p+861},
    {0x1.6909f3b92c83dp+923, 0x1.dab1f9f660803p+868},
    {0x1.c34c70a777a4dp+926, -0x1.d750c3c603afep+872},
    {0x1.1a0fc668aac70p+930, -0x1.4d24f4b7849bep+875},
    {0x1.6093b802d578cp+933, -0x1.a06e31e565c2dp+878},
    {0x1.b8b8a6038ad6fp+936, -0x1.0444df2f5f99cp+882},
    {0x1.137367c236c65p+940, 0x1.baa9e904c87fdp+885},
    {0x1.585041b2c477fp+943, -0x1.eb55ce5d02b02p+889},
    {0x1.ae64521f7595ep+946, 0x1.33a97c177947bp+891},
    {0x1.0cfeb353a97dbp+950, -0x1.3fb6127154333p+895},
    {0x1.503e602893dd2p+953, -0x1.c7d1cb86d4a00p+899},
    {0x1.a44df832b8d46p+956, -0x1.ce31f3444e400p+899},
    {0x1.06b0bb1fb384cp+960, -0x1.241be701561d0p+906},
    {0x1.485ce9e7a065fp+963, -0x1.6d22e0c1aba44p+909},
    {0x1.9a742461887f6p+966, 0x1.3794670de972bp+912},
    {0x1.008896bcf54fap+970, -0x1.ea19fcba70c29p+913},
    {0x1.40aabc6c32a38p+973, 0x1.b36bf082de61ap+919},
    {0x1.90d56b873f4c7p+976, -0x1.dfb9135c6a060p+922},
    {0x1.f50ac6690f1f8p+979, 0x1.50b14f98f6f10p+924},
    {0x1.3926bc01a973bp+983, 0x1.a4dda37f34ad4p+927},
    {0x1.87706b0213d0ap+986, -0x1.f1eaf3a0fe277p+930},
    {0x1.e94c85c298c4cp+989, 0x1.646693ddb093bp+935},
    {0x1.31cfd3999f7b0p+993, -0x1.213fe39571a3bp+939},
    {0x1.7e43c8800759cp+996, -0x1.698fdc7ace0cap+942},
    {0x1.ddd4baa009303p+999, -0x1.c3f3d399818fdp+945},
    {0x1.2aa4f4a405be2p+1003, -0x1.9a78643ff0f9ep+949},
    {0x1.754e31cd072dap+1006, -0x1.167d4fed38559p+944},
    {0x1.d2a1be4048f90p+1009, 0x1.fea3e35c17799p+955},
    {0x1.23a516e82d9bap+1013, 0x1.3f266e198eac0p+959},
    {0x1.6c8e5ca239029p+1016, -0x1.c43fd98036a41p+960},
    {0x1.c7b1f3cac7433p+1019, 0x1.cab0301fbbb2fp+963},
    {0x1.1ccf385ebc8a0p+1023, -0x1.c2a3c3d855605p+966}
};

/* The "%02d" digits of 0 .. 99, two characters each. */
static const char kDigits2[] = "00010203040506070809101112131415161718192021222324252627282930313233"
                               "34353637383940414243444546474849505152535455565758596061626364656667"
                               "6869707172737475767778798081828384858687888990919293949596979899";

/* An estimate of floor(log10 a) for a normal a > 0 from its binary exponent e, a in [2^e,
 * 2^(e+1)): floor(e log10 2), plus one when a reaches the next power of ten as the table's
 * doubles compare (the estimate is exact or one too small near a power of ten; digits_e
 * corrects it). The products e log10 2 lie at least 4e-4 from an integer for |e| <= 1100. */
static int decimal_exponent(double a)
{
    uint64_t bits;
    memcpy(&bits, &a, sizeof bits);
    int e = (int)((bits >> 52) & 0x7ff) - 1023;
    double t = e * 0.30102999566398120;
    int E = (int)t;
    E -= t < E; /* floor for negative t */
    int k = E + 1;
    if (k >= 0 ? a >= kPow10[k].hi : a * kPow10[-k].hi >= 1)
        E++;
    return E;
}

/* The digits of a finite x as printf's "%.{prec}e" (prec 2 .. 17) into d (NUL-terminated):
 * their number, or -1 when the rounding is not decided here (then nothing is written). */
static int digits_e(double x, int prec, char *d)
{
    double a = fabs(x);
    if (!(a == 0 || (a >= 1e-290 && a <= 1e300)) || prec < 1 || prec > 17)
        return -1;
    static const double kTen[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9,
                                  1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18};
    int E = a > 0 ? decimal_exponent(a) : 0;
    uint64_t D = 0;
    for (int tries = 0; tries < 3 && a > 0; tries++) {
        int k = prec - E;
        dd y = k >= 0 ? dd_mul((dd){a, 0}, kPow10[k]) : dd_div((dd){a, 0}, kPow10[-k]);
        /* y against the powers of ten as the pair's value (hi may round up to one) */
        double lo10 = kTen[prec], hi10 = kTen[prec + 1];
        if (y.hi < lo10 || (y.hi == lo10 && y.lo < 0)) {
            E--;
            continue;
        }
        if (y.hi > hi10 || (y.hi == hi10 && y.lo >= 0)) {
            E++;
            continue;
        }
        double fh = floor(y.hi), fl = floor(y.lo);
        double r = (y.hi - fh) + (y.lo - fl); /* both parts exact, in [0, 2) */
        D = (uint64_t)fh + (uint64_t)(int64_t)fl; /* fl may be negative: modular sum */
        if (r >= 1) {
            D++;
            r -= 1;
        }
        double tol = y.hi * 0x1p-96 + 0x1p-50;
        if (fabs(r - 0.5) <= tol)
            return -1; /* too close to a half-way point to decide here */
        D += r > 0.5;
        if (D >= (uint64_t)kTen[prec + 1]) { /* rounded up to the next power of ten */
            D /= 10;
            E++;
        }
        break;
    }
    if (a > 0 && (D < (uint64_t)kTen[prec] || D >= (uint64_t)kTen[prec + 1]))
        return -1; /* the decimal exponent was not found: left to the exact conversion */
    char m[24];
    int i = prec;
    for (; i >= 1; i -= 2) { /* two digits a division */
        unsigned q = (unsigned)(D % 100);
        D /= 100;
        m[i - 1] = kDigits2[2 * q];
        m[i] = kDigits2[2 * q + 1];
    }
    if (i == 0)
        m[0] = (char)('0' + D % 10);
    int n = 0;
    if (signbit(x))
        d[n++] = '-';
    d[n++] = m[0];
    d[n++] = '.';
    memcpy(d + n, m + 1, (size_t)prec);
    n += prec;
    d[n++] = 'e';
    d[n++] = E < 0 ? '-' : '+';
    int ae = E < 0 ? -E : E;
    if (ae >= 100)
        d[n++] = (char)('0' + ae / 100);
    d[n++] = (char)('0' + ae / 10 % 10);
    d[n++] = (char)('0' + ae % 10);
    d[n] = '\0';
    return n;
}

/* printf's "%.{prec}e" of x into d (room for 48 characters): the number of characters. */
static size_t format_e(char *d, double x, int prec)
{
    int n = digits_e(x, prec, d);
    if (n >= 0)
        return (size_t)n;
#ifdef RC_IO_STRFROMD
    const char *f = prec == 17 ? "%.17e" : prec == 13 ? "%.13e" : prec == 2 ? "%.2e" : NULL;
    if (f)
        strfromd(d, 48, f, x);
    else
#endif
        snprintf(d, 48, "%.*e", prec, x);
    return strlen(d);
}

void rc_io_format_e(char *buf, size_t len, double x, int prec)
{
    char d[48];
    if (len == 0)
        return;
    size_t n = format_e(d, x, prec);
    if (n >= len)
        n = len - 1;
    memcpy(buf, d, n);
    buf[n] = '\0';
}

/* Appends a finite x as printf's " %*.*e" with this width and precision: a space, then the
 * number right-aligned in `width`. The digits are rc_io_format_e's: glibc takes its slow path
 * for every printf call once any custom conversion is registered, as libquadmath does for
 * __float128 (it is loaded with gfortran's runtime, which LAPACK and SLICOT need), and its
 * exact conversion is general-purpose multi-precision arithmetic. */
static void text_e(rc_text *t, int width, int prec, double x)
{
    char d[48];
    size_t n = format_e(d, x, prec), w = width > 0 ? (size_t)width : 0;
    size_t pad = w > n ? w - n : 0;
    if (text_reserve(t, 1 + pad + n))
        return;
    char *o = t->buf + t->len;
    *o++ = ' ';
    memset(o, ' ', pad);
    memcpy(o + pad, d, n);
    t->len += 1 + pad + n;
    t->buf[t->len] = '\0';
}

/* Control characters (a newline in a name would start a new row) written as \n, \t, \r or
 * \xHH, so header lines stay single lines. */
static void escape_text(char *dst, size_t cap, const char *src)
{
    size_t n = 0;
    for (const unsigned char *p = (const unsigned char *)src; *p && n + 5 < cap; p++) {
        if (*p >= 0x20 && *p != 0x7f)
            dst[n++] = (char)*p;
        else if (*p == '\n' || *p == '\t' || *p == '\r') {
            dst[n++] = '\\';
            dst[n++] = *p == '\n' ? 'n' : *p == '\t' ? 't' : 'r';
        } else
            n += (size_t)snprintf(dst + n, cap - n, "\\x%02x", *p);
    }
    dst[n] = '\0';
}

/* Largest label and branch already in the run's files (0 when none), after cutting off an
 * incomplete block at the end of the s-file (note: what was cut, "" when nothing). Labels come
 * from the s-file's blocks and the b-file's LAB column: a b row whose s block a kill or a full
 * disk kept out still owns its number. Files that cannot be read are an error: appending would
 * reuse their labels. */
static int scan_existing(rc_output *o, char *note, size_t len, rc_error *err)
{
    if (rc_sfile_drop_incomplete_tail(o->path_s, note, len, err))
        return err->status;
    struct stat st;
    if (stat(o->path_s, &st) == 0) {
        rc_sfile_index *x = rc_sfile_scan(o->path_s, err);
        if (!x)
            return err->status;
        o->label_offset = x->max_label;
        rc_sfile_index_free(x);
    }
    int lab_b = 0;
    if (rc_table_scan_max(o->path_b, &o->branch_offset, &lab_b, err))
        return err->status;
    if (lab_b > o->label_offset)
        o->label_offset = lab_b;
    return RC_OK;
}

rc_output *rc_output_open(const char *dir, const char *name, const rc_system *sys,
                          const rc_cont *c, int mode, rc_error *err)
{
    rc_output *o = rc_calloc(1, sizeof *o);
    if (!o) {
        RC_ERR(err, RC_ERR_NOMEM, "out of memory");
        return NULL;
    }
    o->sys = sys;
    o->written_at = rc_monotonic_seconds();
    o->hold = kRowsHold;
    snprintf(o->path_b, sizeof o->path_b, "%s/b.%s", dir, name);
    snprintf(o->path_s, sizeof o->path_s, "%s/s.%s", dir, name);
    snprintf(o->path_d, sizeof o->path_d, "%s/d.%s", dir, name);
    char tail_note[RC_ERRMSG_MAX] = "";
    if (mode == RC_OUTPUT_APPEND) {
        struct stat st;
        if (stat(o->path_b, &st) != 0)
            mode = RC_OUTPUT_CREATE;
    }
    if (mode == RC_OUTPUT_CREATE) {
        /* refuse before creating anything */
        const char *paths[3] = {o->path_b, o->path_s, o->path_d};
        for (int i = 0; i < 3; i++) {
            struct stat st;
            if (stat(paths[i], &st) == 0) {
                RC_ERR(err, RC_ERR_IO,
                       "%s " RC_EXISTS_NOT_REPLACED,
                       paths[i]);
                free(o);
                return NULL;
            }
        }
    }
    o->fd_s = o->fd_d = -1;
    o->fd_b = open_file(o->path_b, mode, err);
    if (o->fd_b < 0 || lock_run(o->fd_b, o->path_b, err) ||
        (mode == RC_OUTPUT_REPLACE && truncate_file(o->fd_b, o->path_b, err))) {
        rc_output_close(o);
        return NULL;
    }
    /* under the lock: no other writer adds labels or cuts the s-file meanwhile */
    if (mode == RC_OUTPUT_APPEND && scan_existing(o, tail_note, sizeof tail_note, err)) {
        rc_output_close(o);
        return NULL;
    }
    o->fd_s = open_file(o->path_s, mode, err);
    o->fd_d = o->fd_s >= 0 ? open_file(o->path_d, mode, err) : -1;
    if (o->fd_d < 0 ||
        (mode == RC_OUTPUT_REPLACE && (truncate_file(o->fd_s, o->path_s, err) ||
                                       truncate_file(o->fd_d, o->path_d, err)))) {
        rc_output_close(o);
        return NULL;
    }
    if (tail_note[0]) {
        snprintf(o->notice, sizeof o->notice, "%s", tail_note);
        if (rc_output_comment(o, tail_note)) {
            rc_error_copy(err, &o->err);
            rc_output_close(o);
            return NULL;
        }
    }
    o->kind = rc_cont_problem(c);
    o->icp = rc_cont_parameter(c);
    o->nmon = rc_cont_monitor_count(c);
    o->monnames = rc_calloc((size_t)(o->nmon ? o->nmon : 1), sizeof(char *));
    o->monunits = rc_calloc((size_t)(o->nmon ? o->nmon : 1), sizeof(char *));
    if (!o->monnames || !o->monunits) {
        rc_output_close(o);
        RC_ERR(err, RC_ERR_NOMEM, "out of memory");
        return NULL;
    }
    for (int k = 0; k < o->nmon; k++) {
        o->monnames[k] = rc_strdup(rc_cont_monitor_name(c, k));
        o->monunits[k] = rc_strdup(rc_cont_monitor_unit(c, k));
        if (!o->monnames[k] || !o->monunits[k]) {
            rc_output_close(o);
            RC_ERR(err, RC_ERR_NOMEM, "out of memory");
            return NULL;
        }
    }
    return o;
}

const char *rc_output_notice(const rc_output *o) { return o->notice; }

void rc_output_set_note(rc_output *o, const char *note)
{
    if (o && note)
        escape_text(o->note, sizeof o->note, note);
}

/* Writes the rows held back, the b-file's and then the d-file's, each with one write (emit);
 * after a failure neither is kept, so the next attempt does not repeat rows. */
static int output_rows(rc_output *o)
{
    rc_text *fb = &o->text[0], *fd = &o->text[1];
    int st = RC_OK;
    if (fb->len)
        st = emit(o, o->fd_b, o->path_b, fb->buf, fb->len);
    if (st == RC_OK && fd->len)
        st = emit(o, o->fd_d, o->path_d, fd->buf, fd->len);
    fb->len = fd->len = 0;
    o->written_at = rc_monotonic_seconds();
    return st;
}

int rc_output_flush(rc_output *o)
{
    return o ? output_rows(o) : RC_OK;
}

void rc_output_set_hold(rc_output *o, double seconds)
{
    if (o)
        o->hold = seconds > 0 ? seconds : 0;
}

int rc_output_comment(rc_output *o, const char *text)
{
    int st = output_rows(o); /* the line follows the rows before it */
    if (st)
        return st;
    char line[1100];
    escape_text(line + 3, sizeof line - 4, text);
    memcpy(line, "#! ", 3);
    size_t n = strlen(line);
    line[n++] = '\n';
    return emit(o, o->fd_d, o->path_d, line, n);
}

void rc_output_close(rc_output *o)
{
    if (!o)
        return;
    /* rows still held back (an error here has no one to go to: a caller that wants it calls
     * rc_output_flush first) */
    if (o->fd_b >= 0 && o->fd_d >= 0)
        output_rows(o);
    /* closing the b-file releases the run's lock, so it goes last */
    if (o->fd_s >= 0)
        close(o->fd_s);
    if (o->fd_d >= 0)
        close(o->fd_d);
    if (o->fd_b >= 0)
        close(o->fd_b);
    for (int k = 0; k < o->nmon; k++) {
        free(o->monnames ? o->monnames[k] : NULL);
        free(o->monunits ? o->monunits[k] : NULL);
    }
    free(o->monnames);
    free(o->monunits);
    free(o->yrows);
    for (int i = 0; i < 3; i++)
        free(o->text[i].buf);
    free(o);
}

int rc_output_label(const rc_output *o, int label)
{
    return label > 0 ? label + o->label_offset : 0;
}

int rc_output_branch(const rc_output *o, int br) { return br + o->branch_offset; }

const char *rc_output_path(const rc_output *o, char which)
{
    return which == 'b' ? o->path_b : which == 's' ? o->path_s : o->path_d;
}

/* parameter order in the files: the continued parameter first, then the others */
static int par_at(const rc_output *o, int npar, int k)
{
    if (o->icp < 0)
        return k;
    if (k == 0)
        return o->icp;
    return k <= o->icp ? k - 1 : k;
    (void)npar;
}

/* The header lines of the b-file (into fb) and the d-file (into fd). */
static void write_headers(rc_output *o, const rc_point *p, rc_text *fb, rc_text *fd)
{
    const rc_system *sys = o->sys;
    int npar = p->npar, orbit = p->kind != RC_PROBLEM_EQUILIBRIUM;
    int appended = o->branch_offset > 0;
    if (appended) {
        text_printf(fb, "\n\n");
        text_printf(fd, "\n\n");
    }
    rc_text *f[2] = {fb, fd};
    for (int i = 0; i < 2; i++) {
        text_printf(f[i], "# %s %s file\n", RC_IO_VERSION, i == 0 ? "branch" : "diagnostics");
        char model[512];
        escape_text(model, sizeof model, rc_system_name(sys));
        text_printf(f[i], "# model: %s\n", model);
        text_printf(f[i], "# problem: %s; continued parameter: %s; NTST %d; NCOL %d\n",
                rc_problem_name(p->kind),
                p->icp >= 0 ? rc_system_par_name(sys, p->icp) : "(none)", p->ntst, p->ncol);
        if (o->note[0])
            text_printf(f[i], "# %s\n", o->note);
    }
    /* units, one per column ("-" for none), then the column names */
    text_printf(fb, "# units: %s %s %s %s", "-", "-", "-", "-");
    for (int k = 0; k < npar; k++) {
        const char *u = rc_system_par_unit(sys, par_at(o, npar, k));
        text_printf(fb, " %s", *u ? u : "-");
    }
    if (orbit)
        text_printf(fb, " %s", *rc_system_time_unit(sys) ? rc_system_time_unit(sys) : "-");
    text_printf(fb, " -");
    for (int k = 0; k < o->nmon; k++) {
        const char *u = o->monunits[k];
        text_printf(fb, " %s", *u ? u : "-");
    }
    text_printf(fb, " - -\n");
    text_printf(fb, "# %4s %6s %3s %5s", "BR", "PT", "TY", "LAB");
    for (int k = 0; k < npar; k++)
        text_printf(fb, " %21s", rc_system_par_name(sys, par_at(o, npar, k)));
    if (orbit)
        text_printf(fb, " %21s", "PERIOD");
    text_printf(fb, " %21s", "L2");
    for (int k = 0; k < o->nmon; k++)
        text_printf(fb, " %21s", o->monnames[k]);
    text_printf(fb, " %4s %21s\n", "STAB", "MU");
    text_printf(fd, "# %4s %6s %3s %5s %5s %21s %21s %5s %9s", "BR", "PT", "TY", "LAB", "ITERS",
            "DS", "ARCLENGTH", "NTST", "ERR");
    for (int k = 0; k < p->nmult; k++) {
        char re[32], im[32];
        snprintf(re, sizeof re, orbit ? "re(mu%d)" : "re(lambda%d)", k + 1);
        snprintf(im, sizeof im, orbit ? "im(mu%d)" : "im(lambda%d)", k + 1);
        text_printf(fd, " %21s %21s", re, im);
    }
    text_printf(fd, "\n");
    o->header_done = 1;
}

static int finite_point(const rc_point *p)
{
    if (!rc_all_finite(p->par, (size_t)p->npar) || !isfinite(p->period) || !isfinite(p->l2) ||
        !isfinite(p->mu) || !isfinite(p->ds) || !isfinite(p->arclength))
        return 0;
    if (!rc_all_finite(p->mon, (size_t)p->nmon) ||
        !rc_all_finite(p->mult_re, (size_t)p->nmult) ||
        !rc_all_finite(p->mult_im, (size_t)p->nmult))
        return 0;
    const rc_sol *s = p->sol;
    if (s && !rc_all_finite(s->u, (size_t)rc_sol_rows(s) * s->n))
        return 0;
    return 1;
}

/* The outputs of solution s at each of its rows into o->yrows (row r at r nout): 0; 1 when one
 * of them cannot be evaluated; -1 when there is no memory for them. */
static int solution_outputs(rc_output *o, const rc_sol *s)
{
    int nout = rc_system_nout(o->sys), rows = rc_sol_rows(s);
    size_t need = (size_t)rows * (size_t)nout;
    if (need > o->yrows_cap) {
        double *b = realloc(o->yrows, need * sizeof(double));
        if (!b)
            return -1;
        o->yrows = b;
        o->yrows_cap = need;
    }
    rc_error e;
    for (int r = 0; r < rows; r++)
        if (rc_system_eval_outputs(o->sys, s->period * rc_sol_tau(s, r), s->u + (size_t)r * s->n,
                                   s->par, o->yrows + (size_t)r * nout, &e))
            return 1;
    return 0;
}

/* The s-file block of a labelled point, into f. */
static void write_solution(rc_output *o, const rc_point *p, int label, int branch, rc_text *f)
{
    const rc_sol *s = p->sol;
    const rc_system *sys = o->sys;
    text_printf(f, "#@ label=%d type=%s branch=%d point=%d problem=%s n=%d npar=%d ntst=%d ncol=%d "
               "mult=%d period=%.17g\n",
            label, rc_point_type_str(p->type), branch, p->pt, rc_problem_name(s->kind), s->n,
            s->npar, s->ntst, s->ncol, s->mult, s->period);
    text_printf(f, "#@ par");
    for (int k = 0; k < s->npar; k++)
        text_printf(f, " %s=%.17g", rc_system_par_name(sys, k), s->par[k]);
    text_printf(f, "\n#@ mesh");
    for (int j = 0; j <= s->ntst; j++)
        text_printf(f, " %.17g", s->mesh[j]);
    /* the branch direction (a BP restart switches branches with it) */
    const rc_sol *tg = p->tangent;
    if (tg && (tg->ntst != s->ntst || tg->ncol != s->ncol || tg->n != s->n))
        tg = NULL;
    if (tg) {
        text_printf(f, "\n#@ tangent period=%.17g", tg->period);
        for (int k = 0; k < tg->npar; k++)
            text_printf(f, " %s=%.17g", rc_system_par_name(sys, k), tg->par[k]);
    }
    /* the outputs at each row, when they can all be evaluated, follow the states: evaluated
     * once, into o->yrows, and written from there */
    int nout = rc_system_nout(sys), rows = rc_sol_rows(s), got = solution_outputs(o, s);
    const double *y = o->yrows;
    int with_out = got == 0;
    if (got < 0)
        f->failed = 1; /* the block is incomplete: the write says so (out of memory) */
    text_printf(f, "\n#@ columns tau=1 states=2-%d", s->n + 1);
    int tcol = s->n + 2 + (with_out ? nout : 0);
    if (with_out)
        text_printf(f, " outputs=%d-%d", s->n + 2, s->n + 1 + nout);
    if (tg)
        text_printf(f, " tangent=%d-%d", tcol, tcol + s->n - 1);
    text_printf(f, " time=tau*period\n# %22s", "tau");
    for (int i = 0; i < s->n; i++)
        text_printf(f, " %24s", rc_system_state_name(sys, i));
    for (int i = 0; with_out && i < nout; i++)
        text_printf(f, " %24s", rc_system_output_name(sys, i));
    for (int i = 0; tg && i < s->n; i++) {
        char h[80];
        snprintf(h, sizeof h, "d(%s)", rc_system_state_name(sys, i));
        text_printf(f, " %24s", h);
    }
    text_printf(f, "\n");
    /* the rows' room at once (25 characters a number, a space and the newline a row), so that
     * the buffer does not grow through every size up to the block's */
    int ncols = 1 + s->n + (with_out ? nout : 0) + (tg ? s->n : 0);
    text_reserve(f, (size_t)rows * (25 * (size_t)ncols + 2));
    for (int r = 0; r < rows; r++) {
        const double *u = s->u + (size_t)r * s->n;
        text_pad(f, 0, " ");
        text_e(f, 24, 17, rc_sol_tau(s, r));
        for (int i = 0; i < s->n; i++)
            text_e(f, 24, 17, u[i]);
        for (int i = 0; with_out && i < nout; i++)
            text_e(f, 24, 17, y[(size_t)r * nout + i]);
        for (int i = 0; tg && i < s->n; i++)
            text_e(f, 24, 17, tg->u[(size_t)r * s->n + i]);
        text_pad(f, 0, "\n");
    }
    text_printf(f, "\n\n");
}

/* The columns every b and d row starts with, printf's "  %4d %6d  %-3s%5d". */
static void text_row_start(rc_text *t, int branch, int pt, const char *ty, int label)
{
    text_pad(t, 0, "  ");
    text_int(t, 4, branch);
    text_pad(t, 0, " ");
    text_int(t, 6, pt);
    text_pad(t, 0, "  ");
    text_pad(t, -3, ty);
    text_int(t, 5, label);
}

/* The point's b and d rows are added to those held back, which go out before its s block:
 * when the disk fills up, every completed row is kept (an s block is the largest write). */
int rc_output_point(rc_output *o, const rc_point *p)
{
    if (!finite_point(p))
        return RC_ERR(&o->err, RC_ERR_NAN,
                      "point %d has a non-finite value; it was not written", p->pt);
    rc_text *fb = &o->text[0], *fd = &o->text[1], *fs = &o->text[2];
    size_t held_b = fb->len, held_d = fd->len;
    int headers = !o->header_done;
    fs->len = 0;
    if (headers)
        write_headers(o, p, fb, fd);
    int label = rc_output_label(o, p->label), branch = p->br + o->branch_offset;
    int orbit = p->kind != RC_PROBLEM_EQUILIBRIUM;
    const char *ty = rc_point_type_str(p->type);
    /* then " %21.13e" per value and " %4d %21.13e" */
    text_row_start(fb, branch, p->pt, ty, label);
    for (int k = 0; k < p->npar; k++)
        text_e(fb, 21, 13, p->par[par_at(o, p->npar, k)]);
    if (orbit)
        text_e(fb, 21, 13, p->period);
    text_e(fb, 21, 13, p->l2);
    for (int k = 0; k < p->nmon; k++)
        text_e(fb, 21, 13, p->mon[k]);
    text_pad(fb, 0, " ");
    text_int(fb, 4, p->stable);
    text_e(fb, 21, 13, p->mu);
    text_pad(fb, 0, "\n");
    /* then " %5d %21.13e %21.13e %5d %9.2e" and the multipliers */
    text_row_start(fd, branch, p->pt, ty, label);
    text_pad(fd, 0, " ");
    text_int(fd, 5, p->iters);
    text_e(fd, 21, 13, p->ds);
    text_e(fd, 21, 13, p->arclength);
    text_pad(fd, 0, " ");
    text_int(fd, 5, p->ntst);
    text_e(fd, 9, 2, p->err);
    for (int k = 0; k < p->nmult; k++) {
        text_e(fd, 21, 13, p->mult_re[k]);
        text_e(fd, 21, 13, p->mult_im[k]);
    }
    text_pad(fd, 0, "\n");
    if (p->reason && p->reason[0]) {
        char reason[1024];
        escape_text(reason, sizeof reason, p->reason);
        text_printf(fd, "#! point %d %s: %s\n", p->pt, ty, reason);
    }
    if (label > 0 && p->sol)
        write_solution(o, p, label, branch, fs);
    int st = RC_OK;
    for (int i = 0; i < 3; i++)
        if (o->text[i].failed) {
            o->text[i].failed = 0;
            if (st == RC_OK)
                st = RC_ERR(&o->err, RC_ERR_NOMEM, "out of memory");
        }
    if (st != RC_OK) { /* the point's incomplete rows go; those before it stay held */
        fb->len = held_b;
        fd->len = held_d;
        if (headers)
            o->header_done = 0;
        return st;
    }
    /* a labelled point's rows go out with its block, so that every s-file label is in the
     * b-file whenever the run stops */
    if (fs->len || fb->len >= kRowsBytes || fd->len >= kRowsBytes ||
        !(rc_monotonic_seconds() - o->written_at < o->hold))
        st = output_rows(o);
    if (st == RC_OK && fs->len)
        st = emit(o, o->fd_s, o->path_s, fs->buf, fs->len);
    return st;
}
