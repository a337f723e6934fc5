/* Host telemetry: what the firmware hands to hal_telemetry_send goes out
 * live on an LCM URL and into an LCM log file (liblcm's eventlog), stamped
 * with simulated time so lcm-logplayer replays at the simulated rate. */
#ifndef AMR_HOST_LCM_OUT_H
#define AMR_HOST_LCM_OUT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "hal.h"
#include "host_config.h" /* AMR_LCM_PACE_NS: the pause after each live message */

/* The default live URL: multicast that never leaves this machine (ttl 0). */
#define AMR_LCM_DEFAULT_URL "udpm://239.255.76.67:7667?ttl=0"

typedef struct {
    void *lcm;            /* lcm_t *, NULL when not publishing live */
    void *log;            /* lcm_eventlog_t *, NULL without --log */
    hal_ctx_t *hal;       /* for the simulated timestamps */
    uint64_t events;
    uint64_t errors;      /* events not published or not logged */
    int log_err;          /* errno of the first event the log lost; 0 while it is whole */
} lcm_out_t;

/* Opens the URL (NULL or "" for none) and the log file (NULL for none).
 * On failure writes one line into msg and returns false. */
bool lcm_out_open(lcm_out_t *out, hal_ctx_t *hal, const char *url, const char *log_path,
                  char *msg, size_t msg_len);

/* The hal_host telemetry callback (user = the lcm_out_t). */
void lcm_out_send(void *user, const char *channel, const uint8_t *data, uint32_t len);

/* Flushes and closes; returns false when the log lost an event or its
 * last flush failed (log_err says why). An event not published live is
 * counted in errors only: the live URL is best effort. */
bool lcm_out_close(lcm_out_t *out);

#endif
