#include "cli.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

bool cli_float(const char *opt, const char *s, float *out, char *msg, size_t len)
{
    char *end = NULL;
    errno = 0;
    double v = strtod(s, &end);
    /* strtod skips leading white space; a value does not start with it */
    if (isspace((unsigned char)s[0]) || end == s || *end != '\0' || !isfinite(v)) {
        snprintf(msg, len, "%s: '%s' is not a finite number", opt, s);
        return false;
    }
    if (fabs(v) > 1e30) {
        snprintf(msg, len, "%s: '%s' is out of range (magnitude at most 1e30)", opt, s);
        return false;
    }
    if (errno == ERANGE) {
        snprintf(msg, len, "%s: '%s' is too small a number (it underflows)", opt, s);
        return false;
    }
    *out = (float)v;
    return true;
}

bool cli_pair(const char *opt, const char *s, float out[2], char *msg, size_t len)
{
    char *end = NULL;
    errno = 0;
    double x = strtod(s, &end);
    if (end == s || *end != ',' || errno == ERANGE || !isfinite(x) || fabs(x) > 1e30) {
        snprintf(msg, len, "%s: '%s' is not X,Y (two finite numbers)", opt, s);
        return false;
    }
    const char *rest = end + 1;
    double y = strtod(rest, &end);
    if (end == rest || *end != '\0' || errno == ERANGE || !isfinite(y) || fabs(y) > 1e30) {
        snprintf(msg, len, "%s: '%s' is not X,Y (two finite numbers)", opt, s);
        return false;
    }
    out[0] = (float)x;
    out[1] = (float)y;
    return true;
}

bool cli_uint(const char *opt, const char *s, uint32_t lo, uint32_t hi, uint32_t *out,
              char *msg, size_t len)
{
    char *end = NULL;
    errno = 0;
    if (*s == '-' || *s == '+' || *s == ' ' || *s == '\0') {
        snprintf(msg, len, "%s: '%s' is not an integer in [%u, %u]", opt, s, (unsigned)lo,
                 (unsigned)hi);
        return false;
    }
    unsigned long long v = strtoull(s, &end, 10);
    if (end == s || *end != '\0' || errno == ERANGE || v < lo || v > hi) {
        snprintf(msg, len, "%s: '%s' is not an integer in [%u, %u]", opt, s, (unsigned)lo,
                 (unsigned)hi);
        return false;
    }
    *out = (uint32_t)v;
    return true;
}
