/* pc_cli_util.h - small helpers of the panelcut command-line tool: strict
   number parsing, pc_real <-> double in either build, and a write callback
   onto a FILE. Header-only, static functions; for examples/ only (the
   library itself has no stdio and no double). */
#ifndef PC_CLI_UTIL_H
#define PC_CLI_UTIL_H

#include "panelcut.h"
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* pc_real from a double, clamped to the type's range (Q16.16: +-32767). */
static pc_real pc_cli_real(double v)
{
#ifdef PANELCUT_FIXED
    double s = v * 65536.0;
    if (s >= 2147483647.0) return PC_REAL_MAX;
    if (s <= -2147483648.0) return PC_REAL_MIN;
    return (pc_real)(s < 0 ? s - 0.5 : s + 0.5);
#else
    return (pc_real)v;
#endif
}

static double pc_cli_double(pc_real r)
{
#ifdef PANELCUT_FIXED
    return r / 65536.0;
#else
    return (double)r;
#endif
}

/* A whole string as one finite number; 0 when it is not one. */
static int pc_cli_number(const char *s, double *out)
{
    char *end;
    double v;
    if (!s || !*s) return 0;
    errno = 0;
    v = strtod(s, &end);
    if (end == s || *end || errno == ERANGE || !isfinite(v)) return 0;
    *out = v;
    return 1;
}

/* "X,Y" as two finite numbers; 0 when malformed. */
static int pc_cli_pair(const char *s, double *x, double *y)
{
    char buf[128];
    const char *comma;
    size_t n;
    if (!s) return 0;
    comma = strchr(s, ',');
    if (!comma || strchr(comma + 1, ',')) return 0;
    n = (size_t)(comma - s);
    if (n == 0 || n >= sizeof buf) return 0;
    memcpy(buf, s, n);
    buf[n] = 0;
    return pc_cli_number(buf, x) && pc_cli_number(comma + 1, y);
}

/* pc_write_fn onto a FILE *. */
static int pc_cli_file_write(void *user, const void *data, size_t n)
{
    return fwrite(data, 1, n, (FILE *)user) == n;
}

/* The extension of path after its last '.', lower-case in out ("" if none). */
static void pc_cli_ext(const char *path, char *out, size_t cap)
{
    const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
    size_t i = 0;
    out[0] = 0;
    if (!dot || (slash && dot < slash) || cap == 0) return;
    for (dot++; *dot && i + 1 < cap; dot++, i++)
        out[i] = (char)((*dot >= 'A' && *dot <= 'Z') ? *dot - 'A' + 'a' : *dot);
    out[i] = 0;
}

#endif
