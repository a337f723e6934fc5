#include "amr/err.h"

const char *amr_err_str(amr_err_t err)
{
    switch (err) {
    case AMR_MORE: return "more work to do";
    case AMR_OK: return "ok";
    case AMR_ERR_ARG: return "bad argument";
    case AMR_ERR_CAPACITY: return "exceeds capacity";
    case AMR_ERR_RANGE: return "outside the map";
    case AMR_ERR_BLOCKED: return "inside an obstacle or its clearance";
    case AMR_ERR_NO_PATH: return "no collision-free path found";
    case AMR_ERR_FORMAT: return "malformed input";
    case AMR_ERR_IO: return "cannot read file";
    case AMR_ERR_STATE: return "called out of order";
    case AMR_ERR_GAVE_UP: return "gave up after the maximum number of replans";
    }
    return "unknown error";
}
