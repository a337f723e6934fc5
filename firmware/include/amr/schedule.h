/* Timing a robot's own reference around the timed trajectories of the
 * robots with priority over it (issue 19, docs/fleet.md "Planning around
 * the others"): prioritised planning by path-velocity decomposition (Kant &
 * Zucker 1986) in the asynchronous, decentralised form of Cap, Novak,
 * Kleiner and Selecky (ADPP, 2015).
 *
 * The robot's reference, sampled every control period from where it is
 * now, gives the stations 0 .. n - 1 (the last one the goal). A schedule
 * says, for every period from now, whether the reference advances by one
 * station or waits: the robot's position after t periods is the station
 * s(t), s(0) = 0, s(t + 1) in {s(t), s(t) + 1}. Each peer given is a
 * polyline of positions dt periods apart from period t0 (before t0 at its
 * first, after its last for ever: parked at its goal), with a distance to
 * keep (`keep_end` from its last sample's time on). A schedule is *safe*
 * when at every period t >= 1 until arrival, and at every period after it
 * at the goal, station s(t) keeps at least that distance from every peer's
 * position at t (linear between its samples).
 *
 * amr_sched_plan finds the safe schedule of earliest arrival, exactly (a
 * breadth-first sweep over the periods of the set of stations a safe
 * schedule can be at, kept as one bit row per period), and of those the
 * one whose waits come first (backtracking prefers the advance): a robot
 * waits at rest at its start rather than stopping on the way. It is
 * complete within its horizon: when it reports no schedule, none exists
 * that arrives within the rows its memory holds. Memory: the caller's
 * work area, in the planner's phase memory (amr_planner_t.ws.sched): the
 * stations' positions, the peers' samples, then the rows, ceil(n / 32)
 * words each. No heap, no stdio. */
#ifndef AMR_SCHEDULE_H
#define AMR_SCHEDULE_H

#include <stdbool.h>
#include <stdint.h>

#include "amr/config.h"
#include "amr/err.h"
#include "amr/flood.h"

/* The work area: as large as the flood's four bit planes, so that the
 * planner's phase union does not grow. */
#define AMR_SCHED_WORK_WORDS (4u * AMR_FLOOD_WORDS)

typedef union {
    uint32_t w[AMR_SCHED_WORK_WORDS];
    float f[AMR_SCHED_WORK_WORDS];
} amr_sched_ws_t;

typedef struct {
    const float *x, *y; /* n samples (m) */
    uint32_t n;         /* >= 1 */
    float t0;           /* periods: the time of sample 0 from the schedule's period 0 */
    float dt;           /* periods between samples, > 0 */
    float keep;         /* m: the distance to keep from it */
    float keep_end;     /* m: the same from its last sample's time on (it is parked) */
} amr_sched_peer_t;

typedef struct {
    uint16_t at[AMR_SCHED_MAX_WAITS];  /* period of the first wait of each run */
    uint16_t len[AMR_SCHED_MAX_WAITS]; /* periods it waits */
    uint32_t n_waits;                  /* runs of waits */
    uint32_t arrival;                  /* the period at which it is at the goal */
    uint32_t rows;                     /* periods swept (work done) */
} amr_sched_t;

/* Where the caller writes the stations (2 floats each: x, y) and peer i's
 * samples (x[0..n), then y[0..n), n <= AMR_SHARE_MAX_SAMPLES) for a
 * schedule of n_st stations; NULL when they do not fit the work area. */
float *amr_sched_stations(amr_sched_ws_t *ws, uint32_t n_st);
float *amr_sched_peer_samples(amr_sched_ws_t *ws, uint32_t n_st, uint32_t i);

/* The safe schedule of earliest arrival for n_st >= 1 stations (written
 * at amr_sched_stations), waiting at station 0 for the first `hold`
 * periods (turning in place), around n_peers <= AMR_MAX_ROBOTS - 1 peers
 * (their samples anywhere). AMR_OK with *out; AMR_ERR_NO_PATH when no safe
 * schedule arrives within the horizon (every row the work area holds, at
 * most 65535 periods); AMR_ERR_CAPACITY when the stations or peers do not
 * fit or the schedule has more than AMR_SCHED_MAX_WAITS runs of waits;
 * AMR_ERR_ARG for a bad argument. */
amr_err_t amr_sched_plan(amr_sched_ws_t *ws, uint32_t n_st, uint32_t hold,
                         const amr_sched_peer_t *peers, uint32_t n_peers, amr_sched_t *out);

/* The schedule that waits the first `hold` periods at station 0 and then
 * advances every period to the last of n_st >= 1 stations: the reference
 * as it runs, after the turn in place. */
void amr_sched_untimed(amr_sched_t *s, uint32_t n_st, uint32_t hold);

/* The station a schedule is at after t periods (the goal's from arrival on). */
uint32_t amr_sched_station(const amr_sched_t *s, uint32_t t);

/* Whether the schedule waits in period t (between t and t + 1). */
bool amr_sched_waits(const amr_sched_t *s, uint32_t t);

/* A peer's position at period t (linear between its samples). */
void amr_sched_peer_at(const amr_sched_peer_t *p, float t, float *x, float *y);

#endif
