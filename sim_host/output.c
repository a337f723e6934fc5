#include "output.h"

#include <errno.h>
#include <stdbool.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

/* The errno of a failure just now; EIO when the library left none. */
static int failed_errno(void) { return errno != 0 ? errno : EIO; }

void out_printf(FILE *f, int *err, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    errno = 0;
    int n = vfprintf(f, fmt, ap);
    va_end(ap);
    if (n < 0 && *err == 0) {
        *err = failed_errno();
    }
}

void out_csv_field(FILE *f, int *err, const char *s, char sep)
{
    errno = 0;
    bool ok = true;
    if (s[strcspn(s, ",\"\r\n")] == '\0') {
        ok = fputs(s, f) >= 0;
    } else {
        ok = fputc('"', f) != EOF;
        for (const char *q = s; ok && *q != '\0'; ++q) {
            ok = (*q != '"' || fputc('"', f) != EOF) && fputc(*q, f) != EOF;
        }
        ok = ok && fputc('"', f) != EOF;
    }
    ok = ok && (sep == '\0' || fputc(sep, f) != EOF);
    if (!ok && *err == 0) {
        *err = failed_errno();
    }
}

int out_close(FILE *f, const char *opt, const char *path, int err, int rc)
{
    if (f == NULL) {
        return rc;
    }
    errno = 0;
    if (fflush(f) != 0 && err == 0) {
        err = failed_errno();
    }
    if (ferror(f) && err == 0) {
        err = EIO; /* a write nobody checked failed; its errno is gone */
    }
    errno = 0;
    if (f != stdout && fclose(f) != 0 && err == 0) {
        err = failed_errno();
    }
    if (err == 0 || rc == EXIT_FAILURE) {
        return err == 0 ? rc : EXIT_FAILURE;
    }
    if (opt == NULL) {
        fprintf(stderr, "amr_sim: write to stdout failed: %s\n", strerror(err));
    } else {
        fprintf(stderr, "amr_sim: %s: write to '%s' failed: %s\n", opt, path, strerror(err));
    }
    return EXIT_FAILURE;
}

int out_finish_stdout(int rc)
{
    rc = out_close(stdout, NULL, NULL, 0, rc);
    errno = 0;
    /* EBADF: stdout was closed and nothing was written to it (a write
     * would have failed above) */
    if (fclose(stdout) != 0 && errno != EBADF) {
        int err = failed_errno();
        if (rc != EXIT_FAILURE) {
            fprintf(stderr, "amr_sim: write to stdout failed: %s\n", strerror(err));
        }
        rc = EXIT_FAILURE;
    }
    return rc;
}
