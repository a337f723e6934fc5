#include "sim_json.h"

#include <math.h>

#include "amr/mathf.h"
#include "cost.h"

/* What the run did: lengths, errors, peaks, time. */
static void drive_json(json_t *o, const sim_robot_t *r)
{
    const amr_drive_t *d = &r->drive;
    const amr_mission_t *m = r->m;
    jset(o, "planned_length", jreal((double)m->plan.length));
    jset(o, "trajectory_length", jreal((double)m->traj.length));
    jset(o, "driven_length", jreal((double)d->driven));
    jset(o, "final_error", jreal((double)amr_distf(r->goal[0], r->goal[1], r->hal.pose.x, r->hal.pose.y)));
    jset(o, "max_cross_track", jreal((double)d->max_ct));
    jset(o, "max_tracking_error", jreal((double)d->max_te));
    jset(o, "duration_s", jreal((double)((float)r->hal.ticks * r->hal.ts)));
    /* null: the robot has not arrived (-1, no time to give); NaN is refused */
    jset(o, "arrival_s", r->arrival_s < 0.0f ? json_null() : jreal((double)r->arrival_s));
    jset(o, "peak_wheel_torque", jpair((double)d->peak_tl, (double)d->peak_tr));
    jset(o, "peak_wheel_speed", jreal((double)d->peak_ws));
    sim_motion_json(o, &r->motion);
    jset(o, "driven_collision_free", json_boolean(r->collision_free));
    jset(o, "collision_ticks", json_integer(r->collision_ticks));
    jset(o, "sharp_corners", json_integer(m->traj.sharp_corners));
    jset(o, "plan_ms", jreal(r->plan_ms));
    jset(o, "replans", json_integer(m->replans));
    jset(o, "blocked_replans", json_integer(m->blocked_replans));
    jset(o, "planning_periods", json_integer(m->plan_periods));
    jset(o, "peer_holds", json_integer(m->peer_holds));
    jset(o, "braked_stops", json_integer(m->brake.stops));
    jset(o, "immediate_stops", json_integer(m->immediate_stops));
    jset(o, "peer_reports_rejected", json_integer(m->peers.rejected));
    jset(o, "peer_stale_periods", json_integer(m->peers.stale_periods));
    jset(o, "arrived_short", json_boolean(m->arrived_short));
    jset(o, "asides", json_integer(m->asides));
    jset(o, "trajectories", json_integer(m->trajs));
    jset(o, "schedules", json_integer(m->schedules));
    jset(o, "schedule_failures", json_integer(m->sched_failures));
    jset(o, "scheduled_waits", json_integer(m->sched_waits));
    jset(o, "arrived_aside", json_boolean(m->arrived_aside));
    jset(o, "torque_energy", jreal(r->torque_energy));
    jset(o, "wheel_work", jreal(r->wheel_work));
}

json_t *sim_robot_json(const sim_world_t *w, const sim_robot_t *r)
{
    const amr_mission_t *m = r->m;
    const amr_plan_result_t *pr = &m->plan;
    /* at the clearance the planner optimised at and the trajectory used */
    float pc = w->clearance + m->cfg.tracking_margin;
    json_t *o = json_object();
    jset(o, "id", json_integer(r->id));
    jset(o, "success", json_boolean(sim_robot_success(r)));
    jset(o, "state", jstr(amr_mission_state_name(r->drive.st)));
    jset(o, "algorithm", jstr(amr_algo_name(r->cfg.plan.algo)));
    jset(o, "seed", json_integer(m->cfg.plan.seed));
    jset(o, "paper", json_boolean(m->cfg.plan.paper));
    jset(o, "set", w->set_text != NULL && w->set_text[0] != '\0' ? jstr(w->set_text) : json_null());
    jset(o, "start", jpair((double)r->start[0], (double)r->start[1]));
    jset(o, "goal", jpair((double)r->goal[0], (double)r->goal[1]));
    json_t *pose = jpair((double)r->hal.pose.x, (double)r->hal.pose.y);
    json_array_append_new(pose, jreal((double)r->hal.pose.theta));
    jset(o, "final_pose", pose);
    jset(o, "clearance", jreal((double)w->clearance));
    jset(o, "planning_clearance", jreal((double)pc));
    drive_json(o, r);
    amr_objective_t length;
    amr_objective_default(&length);
    amr_objective_set_robot(&length, &w->robot_model.model);
    amr_objective_terms_t t;
    amr_objective_terms(&length, &w->hm.map, pc, pr->path, pr->n_points, &t);
    jset(o, "terms", cost_terms_json(&t));
    jset(o, "waypoints", jpoints(pr->path, pr->n_points));
    if (r->drive.st == AMR_MISSION_FAULT) {
        jset(o, "fault", jstr(amr_err_str(m->fault)));
    }
    if (m->cfg.plan.objective != NULL) {
        jset(o, "objective", cost_objective_json(m->cfg.plan.objective, &w->hm.map, pc, pr->path,
                                                 pr->n_points));
    }
    jset(o, "faults", sim_faults_json(&r->faults));
    jset(o, "commands_dropped", json_integer(r->hal.cmds_dropped));
    jset(o, "watchdog_trips", json_integer(r->hal.watchdog_trips));
    jset(o, "ticks", json_integer((json_int_t)r->hal.ticks));
    return o;
}

void sim_telemetry_json(const sim_world_t *w, json_t *o)
{
    uint64_t errors = w->out.errors;
    for (uint32_t i = 0; i < w->n; ++i) {
        errors += w->robot[i].local ? w->robot[i].m->telemetry_errors : 0u;
    }
    jset(o, "telemetry_events", json_integer((json_int_t)w->out.events));
    jset(o, "telemetry_errors", json_integer((json_int_t)errors));
}

static bool apart(const sim_world_t *w)
{
    return !(w->min_sep < w->separation); /* INFINITY for a robot alone */
}

bool sim_world_success(const sim_world_t *w)
{
    bool ok = apart(w);
    for (uint32_t i = 0; i < w->n; ++i) {
        ok = ok && (!w->robot[i].local || sim_robot_success(&w->robot[i]));
    }
    return ok;
}

json_t *sim_world_json(const sim_world_t *w, const amr_objective_t *cost)
{
    bool obstacle_free = true;
    float ts = AMR_CONTROL_PERIOD_S;
    for (uint32_t i = 0; i < w->n; ++i) {
        if (w->robot[i].local) {
            obstacle_free = obstacle_free && w->robot[i].collision_free;
            ts = w->robot[i].hal.ts;
        }
    }
    json_t *o = json_object();
    jset(o, "success", json_boolean(sim_world_success(w)));
    jset(o, "scenario", jstr(w->name));
    jset(o, "map", jstr(w->map_name));
    jset(o, "clearance", jreal((double)w->clearance));
    /* null: no two robots were ever measured (a robot alone: INFINITY) */
    jset(o, "min_separation", isinf(w->min_sep) ? json_null() : jreal((double)w->min_sep));
    jset(o, "required_separation", jreal((double)w->separation));
    jset(o, "obstacle_collision_free", json_boolean(obstacle_free));
    jset(o, "events", json_integer(w->n_events));
    jset(o, "events_applied", json_integer(w->events_applied));
    jset(o, "ticks", json_integer(w->ticks));
    jset(o, "duration_s", jreal((double)((float)w->ticks * ts)));
    jset(o, "process_robot", json_integer(w->only));
    jset(o, "peer_timeouts", json_integer((json_int_t)w->peer_timeouts));
    jset(o, "peer_messages_rejected", json_integer((json_int_t)w->peer_messages_rejected));
    jset(o, "peer_messages_received", json_integer((json_int_t)w->drop.received));
    jset(o, "peer_messages_dropped", json_integer((json_int_t)w->drop.dropped));
    jset(o, "peer_trajs_received", json_integer((json_int_t)w->peer_trajs_received));
    jset(o, "realtime", json_boolean(w->realtime));
    jset(o, "timed", json_boolean(!w->untimed));
    jset(o, "late_periods", json_integer(w->late_periods));
    jset(o, "wall_ms", jreal(w->wall_ms));
    if (cost != NULL) {
        jset(o, "cost", cost_weights_json(cost));
    }
    json_t *robots = json_array();
    for (uint32_t i = 0; i < w->n; ++i) {
        if (w->robot[i].local) {
            json_array_append_new(robots, sim_robot_json(w, &w->robot[i]));
        }
    }
    jset(o, "robots", robots);
    sim_telemetry_json(w, o);
    return o;
}
