/* Shared helpers of the loader fuzz harnesses (tests/fuzz/README.md).
 *
 * The loaders read files by path, so every harness writes its input into
 * a per-process temporary directory (created once with mkdtemp, removed at
 * exit) under fixed file names, calls the loader on that path, and checks
 * the loader's contract, aborting (so libFuzzer records a crash) when it
 * does not hold:
 *   - failure: the code is AMR_ERR_FORMAT, AMR_ERR_IO, AMR_ERR_CAPACITY or
 *     AMR_ERR_ARG; the message is one non-empty line without control
 *     characters that starts with a file path the harness expects followed
 *     by ':'; the output struct is left zeroed;
 *   - success: the message is empty and the result is well-formed; maps are
 *     freed with amr_host_map_free (LeakSanitizer catches a leak). */
#ifndef AMR_FUZZ_COMMON_H
#define AMR_FUZZ_COMMON_H

#include <errno.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "amr/err.h"

/* Large enough that no message is cut before its path (paths < 4096). */
#define FUZZ_MSG_LEN 16384

#if defined(__GNUC__)
#define FUZZ_PRINTF(a, b) __attribute__((format(printf, a, b)))
#define FUZZ_UNUSED __attribute__((unused))
#else
#define FUZZ_PRINTF(a, b)
#define FUZZ_UNUSED
#endif

static void fuzz_die(const char *fmt, ...) FUZZ_PRINTF(1, 2);

#include <stdarg.h>

static void fuzz_die(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("FUZZ CONTRACT VIOLATION: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    abort();
}

static char fuzz_dir[4096];
static char fuzz_files[4][4096];
static int fuzz_n_files;

static void fuzz_cleanup(void)
{
    for (int i = 0; i < fuzz_n_files; ++i) {
        (void)unlink(fuzz_files[i]);
    }
    if (fuzz_dir[0] != '\0') {
        (void)rmdir(fuzz_dir);
    }
}

/* The per-process directory, created on first use. */
static const char *fuzz_tmpdir(void)
{
    if (fuzz_dir[0] == '\0') {
        /* $TMPDIR, else /dev/shm when there is one: every input is written
         * to a file and read back, and on a disk-backed /tmp the page-cache
         * writeback costs more than the loader itself (a third of all
         * samples in perf) */
        const char *base = getenv("TMPDIR");
        if (base == NULL || base[0] == '\0') {
            base = access("/dev/shm", W_OK | X_OK) == 0 ? "/dev/shm" : "/tmp";
        }
        int n = snprintf(fuzz_dir, sizeof fuzz_dir, "%s/amr_fuzz.XXXXXX", base);
        if (n < 0 || (size_t)n >= sizeof fuzz_dir || mkdtemp(fuzz_dir) == NULL) {
            fprintf(stderr, "fuzz: cannot create a temporary directory under %s: %s\n", base,
                    strerror(errno));
            exit(2);
        }
        atexit(fuzz_cleanup);
    }
    return fuzz_dir;
}

/* "<tmpdir>/<name>", registered for removal at exit. */
static const char *fuzz_path(const char *name)
{
    const char *dir = fuzz_tmpdir();
    for (int i = 0; i < fuzz_n_files; ++i) {
        const char *slash = strrchr(fuzz_files[i], '/');
        if (slash != NULL && strcmp(slash + 1, name) == 0) {
            return fuzz_files[i];
        }
    }
    if (fuzz_n_files == (int)(sizeof fuzz_files / sizeof fuzz_files[0])) {
        fprintf(stderr, "fuzz: too many file names\n");
        exit(2);
    }
    char *p = fuzz_files[fuzz_n_files++];
    snprintf(p, sizeof fuzz_files[0], "%s/%s", dir, name);
    return p;
}

/* Writes data[0..size) to path (truncating); exits on a host failure,
 * which is not a finding. */
static void fuzz_write(const char *path, const uint8_t *data, size_t size)
{
    FILE *fp = fopen(path, "wb");
    if (fp == NULL || (size > 0 && fwrite(data, 1, size, fp) != size) || fclose(fp) != 0) {
        fprintf(stderr, "fuzz: cannot write %s: %s\n", path, strerror(errno));
        exit(2);
    }
}

static bool fuzz_is_control(unsigned char c)
{
    return c < 0x20u || c == 0x7fu;
}

/* True when msg starts with path as host_fail writes it (control
 * characters shown as '?') followed by ':'. */
static bool fuzz_msg_names(const char *msg, const char *path, size_t path_len)
{
    size_t i = 0;
    for (; i < path_len; ++i) {
        unsigned char want = (unsigned char)path[i];
        if (fuzz_is_control(want)) {
            want = '?';
        }
        if ((unsigned char)msg[i] != want) {
            return false;
        }
    }
    return msg[i] == ':';
}

static const char *fuzz_err_name(amr_err_t rc)
{
    switch (rc) {
    case AMR_OK: return "AMR_OK";
    case AMR_MORE: return "AMR_MORE";
    case AMR_ERR_ARG: return "AMR_ERR_ARG";
    case AMR_ERR_CAPACITY: return "AMR_ERR_CAPACITY";
    case AMR_ERR_RANGE: return "AMR_ERR_RANGE";
    case AMR_ERR_BLOCKED: return "AMR_ERR_BLOCKED";
    case AMR_ERR_NO_PATH: return "AMR_ERR_NO_PATH";
    case AMR_ERR_FORMAT: return "AMR_ERR_FORMAT";
    case AMR_ERR_IO: return "AMR_ERR_IO";
    case AMR_ERR_STATE: return "AMR_ERR_STATE";
    case AMR_ERR_GAVE_UP: return "AMR_ERR_GAVE_UP";
    }
    return "(not an amr_err_t)";
}

/* The failure half of the contract, first part: the code, and one
 * non-empty line without control characters. */
static FUZZ_UNUSED void fuzz_check_failure(const char *who, amr_err_t rc, const char *msg)
{
    if (rc != AMR_ERR_FORMAT && rc != AMR_ERR_IO && rc != AMR_ERR_CAPACITY && rc != AMR_ERR_ARG) {
        fuzz_die("%s failed with %d (%s), not FORMAT/IO/CAPACITY/ARG; message '%s'", who, (int)rc,
                 fuzz_err_name(rc), msg);
    }
    size_t len = strnlen(msg, FUZZ_MSG_LEN);
    if (len == 0) {
        fuzz_die("%s failed with %s and an empty message", who, fuzz_err_name(rc));
    }
    if (len == FUZZ_MSG_LEN) {
        fuzz_die("%s failed with %s and an unterminated message", who, fuzz_err_name(rc));
    }
    for (size_t i = 0; i < len; ++i) {
        if (fuzz_is_control((unsigned char)msg[i])) {
            fuzz_die("%s failed with %s and a message with control character 0x%02x at %zu "
                     "(not one line): '%s'",
                     who, fuzz_err_name(rc), (unsigned)(unsigned char)msg[i], i, msg);
        }
    }
}

/* Second part: the message starts with path (the file loaded) and ':'. */
static FUZZ_UNUSED void fuzz_check_names(const char *who, amr_err_t rc, const char *msg,
                                         const char *path)
{
    if (!fuzz_msg_names(msg, path, strlen(path))) {
        fuzz_die("%s failed with %s; message does not start with '%s:': '%s'", who,
                 fuzz_err_name(rc), path, msg);
    }
}

/* With AMR_FUZZ_VERBOSE set, prints each load's code and message to
 * stderr (for looking at a corpus or a regression by hand). */
static FUZZ_UNUSED void fuzz_report(const char *who, amr_err_t rc, const char *msg)
{
    static int verbose = -1;
    if (verbose < 0) {
        verbose = getenv("AMR_FUZZ_VERBOSE") != NULL;
    }
    if (verbose) {
        fprintf(stderr, "%s: %s: %s\n", who, fuzz_err_name(rc), msg);
    }
}

/* The struct a failed load must leave zeroed. The fast test is libc's
 * memcmp against zeros (not instrumented for coverage); the byte loop runs
 * only to name the first bad byte. */
static FUZZ_UNUSED void fuzz_check_zero(const char *who, const void *p, size_t n)
{
    static const unsigned char zeros[8192];
    const unsigned char *b = p;
    size_t done = 0;
    while (done < n) {
        size_t k = n - done < sizeof zeros ? n - done : sizeof zeros;
        if (memcmp(b + done, zeros, k) != 0) {
            break;
        }
        done += k;
    }
    for (size_t i = done; i < n; ++i) {
        if (b[i] != 0) {
            fuzz_die("%s failed but left byte %zu of its output non-zero (0x%02x)", who, i,
                     (unsigned)b[i]);
        }
    }
}

static FUZZ_UNUSED void fuzz_check_success_msg(const char *who, const char *msg)
{
    if (msg[0] != '\0') {
        fuzz_die("%s succeeded but left a message: '%s'", who, msg);
    }
}

#endif
