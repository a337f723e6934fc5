/* The mission's telemetry (DESIGN.md 4): PATH, CONVERGENCE and TRAJ with
 * a plan, STATE and WHEEL_CMD every period, EVENT on changes; encoded into
 * the mission's buffer and handed to the HAL. Private to mission.c and
 * mission_telemetry.c. */
#ifndef AMR_MISSION_TELEMETRY_H
#define AMR_MISSION_TELEMETRY_H

#include <stdbool.h>
#include <stdint.h>

#include "amr/mission.h"

void amr_mission_pub_event(amr_mission_t *m, int8_t kind, int16_t code, const char *detail);
void amr_mission_pub_plan(amr_mission_t *m, const amr_plan_request_t *req, bool ok);
void amr_mission_pub_traj(amr_mission_t *m);
void amr_mission_pub_tick(amr_mission_t *m, const hal_pose_t *pose);
/* After the peer guard's update: one PEER_REJECTED EVENT when it rejected
 * reports this period (own, inconsistent: how many of them claimed this
 * robot's id, or were replays, jumps or clocks ahead). */
void amr_mission_log_rejected(amr_mission_t *m, uint32_t own, uint32_t inconsistent);

/* amr_traj_sample of the mission's trajectory, remembering the last one. */
void amr_mission_sample_ref(amr_mission_t *m, float t, amr_traj_ref_t *ref);

#endif
