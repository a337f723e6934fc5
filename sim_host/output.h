/* amr_sim's outputs cannot lie (DESIGN.md 3: a failed write is exit 1).
 * glibc drops a stream's buffer when a write fails, and a later fflush or
 * fclose then returns 0: only ferror remembers, and not why. So each
 * output keeps the errno of its first failed write (an int the caller
 * holds beside its FILE *, 0 while all is well), and out_close turns it
 * into one line on stderr and exit 1. */
#ifndef AMR_HOST_OUTPUT_H
#define AMR_HOST_OUTPUT_H

#include <stdio.h>

#include "host_text.h" /* HOST_PRINTF */

/* fprintf; when it fails, *err takes errno (only the first failure). */
void out_printf(FILE *f, int *err, const char *fmt, ...) HOST_PRINTF(3, 4);

/* One CSV field (RFC 4180): s as it is, or, when it holds a comma, a
 * double quote, CR or LF, in double quotes with each quote doubled; then
 * sep (',' or '\n'; '\0' for none). Every text field of amr_sim's CSV
 * goes through here. */
void out_csv_field(FILE *f, int *err, const char *s, char sep);

/* Flushes f and, unless it is stdout (main closes that), closes it; f may
 * be NULL (no such output). When anything written to f was lost (err, a
 * failed flush or close, or ferror) it prints one line
 *   "amr_sim: OPT: write to 'PATH' failed: REASON"
 * ("amr_sim: write to stdout failed: REASON" for opt NULL) and returns 1,
 * unless rc is already 1 (that line is out: one line only). Otherwise
 * returns rc. */
int out_close(FILE *f, const char *opt, const char *path, int err, int rc);

/* The end of every command (main): flushes and closes stdout; rc, or 1
 * with "amr_sim: write to stdout failed: REASON" when its output was lost
 * (no second line when rc is 1 already). */
int out_finish_stdout(int rc);

#endif
