/* One period of a mission as every application drives it (amr_sim run, each
 * robot of a scenario, the target's run command), and what a run measures
 * on the way. The application owns the clock and the plant; per period:
 *
 *     amr_drive_step(&d, &mission);            // the firmware's work
 *     if (amr_drive_start_heading(&d, &mission, &th))
 *         ... put the robot on heading th ...  // a test hook of the port
 *     if (!amr_drive_period_passes(&d)) stop;  // a failed first plan takes no time
 *     hal_wait_tick(hal);                      // the period passes, the plant moves
 *     amr_drive_settle(&d, &mission, x, y);    // the true pose after the period
 *     if (!amr_drive_under_way(&d)) stop;
 *
 * The first steps plan, a slice a period (amr_mission_config_t plan_units),
 * the robot holding; the period in which the mission ends is followed by
 * one more step that publishes the final STATE at rest. The statistics
 * leave out the periods before the first trajectory (the robot stands
 * still while it plans). */
#ifndef AMR_DRIVE_H
#define AMR_DRIVE_H

#include <stdbool.h>
#include <stdint.h>

#include "amr/mission.h"

typedef struct {
    amr_mission_state_t st; /* what the last step returned */
    bool was_under_way;     /* the mission planned or tracked before the last step */
    bool final_sent;        /* the final STATE at rest went out */
    uint32_t steps;         /* amr_drive_step calls */
    bool tracked;           /* the mission has tracked (a trajectory exists) */
    bool first_track;       /* the last step made the first plan's trajectory */
    uint32_t replan_at;     /* > 0: before step replan_at (from 1) a replan is asked
                               for (amr_mission_replan), if the mission tracks then */
    float last[2];          /* the true position after the previous period */
    float driven;           /* m, the true path's length */
    float max_ct;           /* m, largest distance of the true pose from the trajectory */
    float max_te;           /* m, largest distance from the timed reference */
    float peak_tl, peak_tr; /* N m, largest |torque| commanded per wheel */
    float peak_ws;          /* m/s, largest |wheel speed| commanded */
} amr_drive_t;

/* x, y: the true start position. */
void amr_drive_init(amr_drive_t *d, float x, float y);

/* True while the mission plans or tracks. */
bool amr_drive_under_way(const amr_drive_t *d);

/* One amr_mission_step; the peaks of the command it produced (from the
 * second step on). Returns the mission's state. */
amr_mission_state_t amr_drive_step(amr_drive_t *d, amr_mission_t *m);

/* True, with the heading of the trajectory's start in *theta, after the
 * step that ended the first plan (the mission tracks for the first time;
 * the robot has held since the start): a run starts aligned with its path
 * unless told otherwise. */
bool amr_drive_start_heading(const amr_drive_t *d, const amr_mission_t *m, float *theta);

/* Whether the period after the last step passes on the clock: always after
 * the first step except when the first plan already ended the mission. */
bool amr_drive_period_passes(const amr_drive_t *d);

/* After the period, with the plant's true position: the final STATE at rest
 * once the mission has ended (one more step), the driven length, and the
 * cross-track and tracking errors of a period the mission was under way. */
void amr_drive_settle(amr_drive_t *d, amr_mission_t *m, float x, float y);

#endif
