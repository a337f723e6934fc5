/* One signed error enum for the whole core: 0 is success, negatives name
 * the failure (after lwIP err.h), the one positive value says a resumable
 * call has more to do. Hosts turn codes into messages. */
#ifndef AMR_ERR_H
#define AMR_ERR_H

typedef enum {
    AMR_MORE = 1,           /* not an error: work remains, call again (amr_plan_step) */
    AMR_OK = 0,
    AMR_ERR_ARG = -1,       /* an argument is NULL, NaN, out of range */
    AMR_ERR_CAPACITY = -2,  /* larger than the caller's buffer or a config capacity */
    AMR_ERR_RANGE = -3,     /* a point lies outside the map */
    AMR_ERR_BLOCKED = -4,   /* start or goal inside an obstacle or its clearance */
    AMR_ERR_NO_PATH = -5,   /* well-formed request, no collision-free path found */
    AMR_ERR_FORMAT = -6,    /* malformed input data (host loaders) */
    AMR_ERR_IO = -7,        /* a file could not be read (host) */
    AMR_ERR_STATE = -8,     /* call out of order (e.g. step before init) */
    AMR_ERR_GAVE_UP = -9    /* the mission gave up after its maximum number of replans */
} amr_err_t;

/* Short, static, English name of an error code ("bad argument", ...). */
const char *amr_err_str(amr_err_t err);

#endif
