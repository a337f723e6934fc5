/* amr_sim run --reference-csv (ref_csv.h). */
#include "ref_csv.h"

#include <math.h>

#include "file_open.h"
#include "output.h"

bool ref_csv_open(ref_csv_t *c, const char *path, char *msg, size_t len)
{
    c->f = NULL;
    c->path = path;
    c->err = 0;
    if (path == NULL) {
        return true;
    }
    int e = 0;
    c->f = host_open_write(path, &e);
    if (c->f == NULL) {
        snprintf(msg, len, "--reference-csv: cannot write '%s': %s", path, host_open_error(e));
        return false;
    }
    out_printf(c->f, &c->err, "robot,traj,built_s,t,x,y,theta,v,w,s\n");
    return true;
}

void ref_csv_write(ref_csv_t *c, int32_t id, uint32_t index, float built_s, const amr_traj_t *tr)
{
    if (c->f == NULL || c->err != 0) {
        return;
    }
    double dur = (double)tr->duration;
    uint64_t n = dur > 0.0 ? (uint64_t)ceil(dur * (double)REF_CSV_HZ) : 0u;
    for (uint64_t k = 0; k <= n && c->err == 0; ++k) {
        /* on the 1 kHz grid to the first sample at or past the end (at
         * rest there: amr_traj_sample clamps), so that every step is one
         * period: a last step of a few microseconds would turn the
         * float rounding of its values into a finite difference */
        float t = (float)((double)k / (double)REF_CSV_HZ);
        amr_traj_ref_t r;
        amr_traj_sample(tr, t, &r);
        out_printf(c->f, &c->err, "%d,%u,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", (int)id,
                   (unsigned)index, (double)built_s, (double)t, (double)r.x, (double)r.y,
                   (double)r.theta, (double)r.v, (double)r.w, (double)r.s);
    }
}

int ref_csv_close(ref_csv_t *c, int rc)
{
    int out = out_close(c->f, "--reference-csv", c->path, c->err, rc);
    c->f = NULL;
    return out;
}
