/* amr_sim run --reference-csv FILE (host only, issue 15's motion report,
 * tools/amrtools/motion_report.py): every reference a mission builds (each
 * robot; the first plan and each replan), sampled by amr_traj_sample at
 * REF_CSV_HZ from t = 0 to the first sample at or past its duration (at
 * rest there), so that the reference can be
 * checked against the limits far finer than the control period. One CSV
 * row per sample:
 *   robot,traj,built_s,t,x,y,theta,v,w,s
 * robot the robot's id, traj 0, 1, ... the references of that robot in the
 * order they were built, built_s the simulated time of the period that
 * built it, t the trajectory time passed to amr_traj_sample (the float
 * itself, %.9g: differences of t are exact), then the reference it gave
 * (pose, platform speed v and turn rate w, arc length s). The file is
 * opened through host_open_write and written through out_printf; a failed
 * write is one line naming the option and exit 1 (output.h). */
#ifndef AMR_HOST_REF_CSV_H
#define AMR_HOST_REF_CSV_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "amr/trajectory.h"

#define REF_CSV_HZ 1000u /* samples per second of trajectory time */

typedef struct {
    FILE *f;          /* NULL: no --reference-csv */
    const char *path;
    int err;          /* errno of the first failed write (output.h) */
} ref_csv_t;

/* Opens path and writes the header; false with one line in msg when it
 * cannot be written. path NULL: nothing to write (true). */
bool ref_csv_open(ref_csv_t *c, const char *path, char *msg, size_t len);

/* The rows of reference number index of robot id, built at built_s. */
void ref_csv_write(ref_csv_t *c, int32_t id, uint32_t index, float built_s, const amr_traj_t *tr);

/* Closes the file (if any): rc, or 1 with one line on stderr when a
 * write failed (out_close). */
int ref_csv_close(ref_csv_t *c, int rc);

#endif
