/* amr_sim run --robot ID: this process runs one robot of a world (sim.h);
 * the others run in their own processes and their STATE messages come
 * over LCM, in lock-step on the simulated time (docs/fleet.md). */
#ifndef AMR_HOST_SIM_REMOTE_H
#define AMR_HOST_SIM_REMOTE_H

#include <stdbool.h>
#include <stdint.h>

#include "hal.h"
#include "sim.h"

/* An amr_state_t message of robot id as a peer's entry, and the seq of the
 * last TRAJ the robot sent (traj_seq may be NULL); false when it does not
 * decode. */
bool sim_state_decode(int32_t id, const uint8_t *data, uint32_t len, hal_peer_t *p,
                      int32_t *traj_seq);

/* An amr_traj_t message of robot id as a peer's trajectory; false when it
 * does not decode or its n_points is outside 2 .. AMR_SHARE_MAX_SAMPLES. */
bool sim_traj_decode(int32_t id, const uint8_t *data, uint32_t len, hal_peer_traj_t *t);

/* Subscribes the world's LCM handle to every AMR<id>/STATE and TRAJ. */
void sim_remote_open(sim_world_t *w);

/* Waits until every remote robot still under way has sent its STATE of
 * time >= t_us (republishing our own last STATE meanwhile, for a process
 * that joined late; w->peer_timeout_s at most, counted in
 * w->peer_timeouts), then hands the newest STATE of time <= t_us of each
 * to me's HAL. A robot that made the wait run out is absent: later ticks
 * only poll for it (the firmware's peer guard takes its last STATE as a
 * stale obstacle, grown by v_max times its age) until a new STATE of it
 * arrives, when it is waited for again. So a peer that never sends costs
 * one timeout per run, not one per tick. */
void sim_remote_sync(sim_world_t *w, sim_robot_t *me, uint64_t t_us);

/* Keeps me's newest STATE for republishing. */
void sim_remote_keep(sim_world_t *w, const sim_robot_t *me);

/* Sends me's final STATE a few times: a peer may still wait for it. */
void sim_remote_finish(sim_world_t *w, const sim_robot_t *me);

#endif
