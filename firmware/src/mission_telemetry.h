/* The mission's telemetry (DESIGN.md 4): PATH, CONVERGENCE and TRAJ with
 * a plan, STATE and WHEEL_CMD every period, EVENT on changes; encoded into
 * the mission's buffer and handed to the HAL; and the reference's timing.
 * Private to mission.c, mission_telemetry.c, mission_schedule.c,
 * mission_path.c and mission_plan.c. */
#ifndef AMR_MISSION_TELEMETRY_H
#define AMR_MISSION_TELEMETRY_H

#include <stdbool.h>
#include <stdint.h>

#include "amr/mission.h"

/* mission.c: the state (an EVENT when it changes), the motors stopped
 * (the command logged as sent), a fault (stopped, FAULT). */
void amr_mission_set_state(amr_mission_t *m, amr_mission_state_t st, const char *detail);
void amr_mission_stop(amr_mission_t *m);
void amr_mission_fault(amr_mission_t *m, amr_err_t why);

/* mission_plan.c: one period of PLAN (a slice of the plan, the motors
 * held); a map update restarts a plan in progress. */
void amr_mission_plan_period(amr_mission_t *m, const hal_pose_t *pose, bool map_changed);

void amr_mission_pub_event(amr_mission_t *m, int8_t kind, int16_t code, const char *detail);
void amr_mission_pub_plan(amr_mission_t *m, const amr_plan_request_t *req, bool ok);
void amr_mission_pub_traj(amr_mission_t *m);
void amr_mission_pub_tick(amr_mission_t *m, const hal_pose_t *pose);
/* After the peer guard's update: one PEER_REJECTED EVENT when it rejected
 * reports this period (own, inconsistent: how many of them claimed this
 * robot's id, or were replays, jumps or clocks ahead). */
void amr_mission_log_rejected(amr_mission_t *m, uint32_t own, uint32_t inconsistent);

/* The peers' shared trajectories (mission_schedule.c): whether a mission
 * state is a moving one; the remaining path of the peer of slot s from its
 * shared trajectory (false when it shared none or one it could not have
 * sent); whether that remaining path keeps keep + its deviation from next
 * (no need to yield to it: it waits aside, or passes elsewhere). */
bool amr_mission_peer_moving(int8_t s);
bool amr_mission_peer_remaining(amr_mission_t *m, const amr_peer_slot_t *s, hal_peer_traj_t *t,
                                float *xy, uint32_t *n);
bool amr_mission_off_its_way(amr_mission_t *m, const amr_peer_slot_t *s, const amr_traj_ref_t *next,
                             float keep);

/* The reference's timing (mission_schedule.c): searched from the present
 * (m->t, heading theta), shared (TRAJ, seq + 1) when publish or when it
 * changed (else the timing shared stands); checked each tracking period
 * (late by half a period: timed again and shared; the trajectories of the
 * robots of higher priority changed: timed again); whether this period
 * waits (counted); whether slot s is a robot it is timed around; where the
 * timing puts the reference after j periods. */
void amr_mission_schedule(amr_mission_t *m, float theta, bool publish);
void amr_mission_schedule_check(amr_mission_t *m, float theta);
bool amr_mission_schedule_waits(amr_mission_t *m);
bool amr_mission_scheduled_around(amr_mission_t *m, const amr_peer_slot_t *s);
void amr_mission_scheduled_ref(amr_mission_t *m, uint32_t j, amr_traj_ref_t *r);

/* The path amr_mission_set_path gave, for the plan step from (x, y)
 * (mission_path.c): checked again from there; *traj_c the clearance of
 * its fillets. Clears path_given. */
amr_err_t amr_mission_given_path(amr_mission_t *m, float x, float y, float *traj_c);

/* amr_traj_sample of the mission's trajectory, remembering the last one. */
void amr_mission_sample_ref(amr_mission_t *m, float t, amr_traj_ref_t *ref);

/* Planned stops (mission_brake.c, amr/brake.h): whether the chords the
 * governor would drive braking to rest from (x, y) along the reference
 * are free at the clearance (a map update's choice between braking and
 * stopping at once); whether stopping the motors now breaks a_max or
 * alpha_max (counted: immediate_stops); the reason of a pending replan
 * (AMR_MISSION_EV_*); the turn rate of the coming period turning in place
 * by `turn` to the start heading (or braking the turn while a replan is
 * pending), recorded in the governor. */
bool amr_mission_brake_free(const amr_mission_t *m, float x, float y);
bool amr_mission_stop_breaks_limits(const amr_mission_t *m);
const char *amr_mission_pending_why(int16_t code);
float amr_mission_align_rate(amr_mission_t *m, float turn);

#endif
