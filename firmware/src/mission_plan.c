/* The mission's PLAN state in slices (docs/architecture.md, "Planning in
 * slices"): every period the motors are held and the plan goes on for at
 * most cfg.plan_units work units (amr_plan_step), so that the control
 * period is kept while planning; the trajectory is built in the period
 * after the path's last slice, or in the same one when the budget has room
 * for it (it weighs AMR_PLAN_STAGE_UNITS). The plan starts from the pose
 * of its first period (the robot holds meanwhile). */
#include <stdint.h>

#include "amr/mission.h"
#include "mission_telemetry.h"
#include "amr_msgs_event_t.h"

/* The request of the plan in progress, as PATH reports it. */
static void plan_request(const amr_mission_t *m, amr_plan_request_t *req)
{
    *req = m->cfg.plan;
    req->start[0] = m->plan_start[0];
    req->start[1] = m->plan_start[1];
    req->goal[0] = m->goal[0];
    req->goal[1] = m->goal[1];
    req->clearance = m->path_job.plan_c;
}

/* The first period of a plan: the given path (checked at once), or the
 * tracking margin's first try begun. */
static amr_err_t plan_begin(amr_mission_t *m, const hal_pose_t *pose)
{
    amr_plan_request_t req = m->cfg.plan;
    m->plan_start[0] = pose->x;
    m->plan_start[1] = pose->y;
    m->path_job.plan_c = req.clearance;
    m->path_job.traj_c = req.clearance;
    if (m->path_given && m->aside == AMR_MISSION_ASIDE_NONE) {
        return amr_mission_given_path(m, pose->x, pose->y, &m->path_job.traj_c);
    }
    m->path_given = false;
    req.start[0] = pose->x;
    req.start[1] = pose->y;
    req.goal[0] = m->goal[0];
    req.goal[1] = m->goal[1];
    /* the tracking margin's tries and the merged bends (mission_path.c):
     * the path the robot drives, which PATH carries */
    return amr_mission_path_begin(&m->path_job, &m->planner, &req, m->cfg.tracking_margin,
                                  m->cfg.robot.L, m->history, AMR_MISSION_HISTORY, &m->plan);
}

/* A failed plan or trajectory: back to the real goal when it was a
 * refuge's (a swarm may miss what the flood found; the peer rules keep it
 * safe meanwhile: it plans for the goal next period), else a fault. */
static void plan_failed(amr_mission_t *m, amr_err_t err)
{
    m->plan_phase = AMR_MISSION_PLAN_NONE;
    if (m->aside == AMR_MISSION_ASIDE_GOING) {
        m->goal[0] = m->real_goal[0];
        m->goal[1] = m->real_goal[1];
        m->aside = AMR_MISSION_ASIDE_NONE;
        return;
    }
    amr_mission_fault(m, err);
}

/* The path's answer: counted, published (PATH, CONVERGENCE). */
static void path_done(amr_mission_t *m, amr_err_t err)
{
    if (m->replanning) {
        m->replanning = false;
        m->replans++;
    }
    amr_plan_request_t req;
    plan_request(m, &req);
    amr_mission_pub_plan(m, &req, err == AMR_OK);
    if (err != AMR_OK) {
        plan_failed(m, err);
        return;
    }
    m->plan_phase = AMR_MISSION_PLAN_TRAJ;
}

/* The trajectory through the path, and tracking from the next period. */
static void build(amr_mission_t *m)
{
    m->ref_cached = false;
    amr_err_t err = amr_traj_build(&m->traj, m->cfg.plan.map, m->path_job.traj_c, m->plan.path,
                                   m->plan.n_points, &m->cfg.limits);
    if (err != AMR_OK) {
        plan_failed(m, err);
        return;
    }
    m->plan_phase = AMR_MISSION_PLAN_NONE;
    m->t = 0.0f;
    m->t_total = 0.0f;
    m->aligned = false;
    m->stop_pending = 0;
    amr_brake_reset(&m->brake);
    amr_tracker_reset(&m->tracker);
    /* timed (and shared) in the first period of tracking, from the pose
     * it starts from */
    m->sched_mode = AMR_MISSION_SCHED_NONE;
    amr_mission_set_state(m, AMR_MISSION_TRACK, "planned: track");
}

void amr_mission_plan_period(amr_mission_t *m, const hal_pose_t *pose, bool map_changed)
{
    /* the motors are commanded every period while planning: held */
    amr_mission_stop(m);
    m->plan_periods++;
    if (map_changed && m->plan_phase != AMR_MISSION_PLAN_NONE) {
        /* planned on the map as it was: again, from here */
        amr_plan_cancel(&m->planner);
        m->plan_phase = AMR_MISSION_PLAN_NONE;
        m->plan_restarts++;
        amr_mission_pub_event(m, AMR_MSGS_EVENT_T_REPLAN, AMR_MISSION_EV_BLOCKED,
                              "the map changed while planning: plan again");
    }
    const uint32_t budget = m->cfg.plan_units > 0u ? m->cfg.plan_units : UINT32_MAX;
    uint32_t used = 0;
    amr_err_t err = AMR_OK;
    if (m->plan_phase == AMR_MISSION_PLAN_NONE) {
        m->plan_phase = AMR_MISSION_PLAN_PATH;
        err = plan_begin(m, pose);
        if (err != AMR_MORE) {
            path_done(m, err); /* at once: a given path, or no try under way */
        }
    } else if (m->plan_phase == AMR_MISSION_PLAN_PATH) {
        err = AMR_MORE;
    }
    if (m->plan_phase == AMR_MISSION_PLAN_PATH && err == AMR_MORE) {
        err = amr_mission_path_step(&m->path_job, &m->planner, budget, &used);
        if (err == AMR_MORE) {
            return; /* the next slice in the next period */
        }
        path_done(m, err);
    }
    if (m->plan_phase == AMR_MISSION_PLAN_TRAJ &&
        (used == 0u || (used <= budget && budget - used >= AMR_PLAN_STAGE_UNITS))) {
        build(m);
    }
}
