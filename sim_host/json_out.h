/* amr_sim's JSON on jansson: every summary is built as a json_t and
 * printed once, so names with quotes, backslashes or control characters
 * come out escaped and the output always parses. Floats print as "%.9g"
 * (JSON_REAL_PRECISION(9): a float's shortest round trip), keys in the
 * order they were set.
 *
 * What JSON cannot hold is refused, never printed as something else
 * (DESIGN.md 3): jreal and jstr put a mark in place of a non-finite number
 * or a string that is not UTF-8, and json_print prints nothing of an
 * object holding a mark, one line naming the field instead, exit 1. A
 * field that may be unknown says so with json_null() where it is set, and
 * its documentation says when (min_separation, arrival_s). */
#ifndef AMR_HOST_JSON_OUT_H
#define AMR_HOST_JSON_OUT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <jansson.h>

/* A number; a mark when not finite (a bug, or an input out of range):
 * json_print says "amr_sim: internal: non-finite FIELD". */
json_t *jreal(double v);
/* A string; a mark when it is not UTF-8 (a file name, say; JSON strings
 * are Unicode): json_print says "amr_sim: FIELD: 'VALUE' is not UTF-8 ...",
 * VALUE with every byte outside printable ASCII as \xNN. */
json_t *jstr(const char *s);
/* [a, b] */
json_t *jpair(double a, double b);
/* [[x, y], ...] of n points */
json_t *jpoints(const float *xy, uint32_t n);

/* Sets key to v in o and takes v's reference. */
void jset(json_t *o, const char *key, json_t *v);

/* The first mark in o: its message (without "amr_sim: ") in msg, naming
 * the field by its path ("length", "robots[0].final_error",
 * "waypoints[2][1]"); false when o holds none. */
bool json_refused(const json_t *o, char *msg, size_t len);

/* Prints o as one line on f and drops the reference: EXIT_SUCCESS; 1
 * after one line on stderr, with nothing on f, when o holds a mark. A
 * failed write leaves its errno in *err (the first one) for out_close
 * (output.h) to report. */
int json_print(FILE *f, int *err, json_t *o);

/* json_print on stdout, flushed: EXIT_SUCCESS, or 1 after one line on
 * stderr (a mark, or "amr_sim: write to stdout failed: REASON"). */
int json_print_stdout(json_t *o);

#endif
