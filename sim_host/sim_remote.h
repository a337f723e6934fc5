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

/* Subscribes the world's LCM handle to every AMR<id>/TICK, TRAJ and BYE.
 *
 * The lock-step (docs/fleet.md): after each tick k a process publishes its
 * robot's AMR<id>/TICK, two amr_state_t back to back: the first's utime is
 * the tick's time (k Ts) and its mission_state the drive's state after the
 * tick; the second is the last STATE the robot published in that tick
 * (the settle's final STATE at rest, stamped (k + 1) Ts, when the mission
 * ended in it). That is exactly what one process hands the peers before
 * tick k + 1 (sim.c deliver_local), with the TRAJ its traj_seq names. A
 * BYE carries the robot's last TICK. */
void sim_remote_open(sim_world_t *w);

/* Waits until every remote robot not ended or absent has sent its TICK of
 * time t_us and the TRAJ it names (republishing our own last two TICKs
 * and their TRAJs meanwhile, for a process that joined late or lost them;
 * w->peer_timeout_s at most, counted in w->peer_timeouts), then hands each
 * to me's HAL as one process would (the --peer-drop stream drawn as one
 * process draws it). A robot that made the wait run out is absent: later
 * ticks only poll for it (the peer guard takes its last STATE as a stale
 * obstacle, grown by v_max times its age) until a new TICK of it arrives,
 * when it is waited for again; its newest TICK before t_us is handed over.
 * So a peer that never sends costs one timeout per run, not one per tick.
 * Returns whether a robot is still under way after tick t_us (me_under_way,
 * or a remote robot's TICK says so, or one never heard from): one process
 * ends its loop there. */
bool sim_remote_sync(sim_world_t *w, sim_robot_t *me, uint64_t t_us, bool me_under_way);

/* After the tick of time tick_us: me's TICK, kept for republishing and
 * published. */
void sim_remote_keep(sim_world_t *w, const sim_robot_t *me, uint64_t tick_us);

/* Sends me's last TICK (and the TRAJ it names) a few times, each with a
 * BYE that carries it: a peer may still wait for it. */
void sim_remote_finish(sim_world_t *w, const sim_robot_t *me);

#endif
