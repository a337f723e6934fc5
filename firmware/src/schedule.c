/* Timing the reference around the robots with priority (amr/schedule.h). */
#include "amr/schedule.h"

#include <math.h>
#include <string.h>

#include "amr/mathf.h"

#define PEER_SLOTS (AMR_MAX_ROBOTS - 1u)
#define PEER_FLOATS (2u * AMR_SHARE_MAX_SAMPLES)
#define MAX_ROWS 65536u

/* Words before the rows: the stations, then a slot of samples per peer. */
static uint32_t rows_base(uint32_t n_st)
{
    return 2u * n_st + PEER_SLOTS * PEER_FLOATS;
}

float *amr_sched_stations(amr_sched_ws_t *ws, uint32_t n_st)
{
    if (ws == NULL || n_st == 0u || n_st > AMR_SCHED_WORK_WORDS ||
        rows_base(n_st) >= AMR_SCHED_WORK_WORDS) {
        return NULL;
    }
    return &ws->f[0];
}

float *amr_sched_peer_samples(amr_sched_ws_t *ws, uint32_t n_st, uint32_t i)
{
    if (amr_sched_stations(ws, n_st) == NULL || i >= PEER_SLOTS) {
        return NULL;
    }
    return &ws->f[2u * n_st + i * PEER_FLOATS];
}

void amr_sched_peer_at(const amr_sched_peer_t *p, float t, float *x, float *y)
{
    float u = (t - p->t0) / p->dt;
    if (!(u > 0.0f) || p->n == 1u) {
        *x = p->x[0];
        *y = p->y[0];
        return;
    }
    float last = (float)(p->n - 1u);
    if (u >= last) {
        *x = p->x[p->n - 1u];
        *y = p->y[p->n - 1u];
        return;
    }
    uint32_t k = (uint32_t)u;
    k = k + 1u < p->n ? k : p->n - 2u;
    float f = u - (float)k;
    *x = p->x[k] + f * (p->x[k + 1u] - p->x[k]);
    *y = p->y[k] + f * (p->y[k + 1u] - p->y[k]);
}

typedef struct {
    const float *st;       /* stations, x y interleaved */
    uint32_t n_st;
    const amr_sched_peer_t *peers;
    uint32_t n_peers;
    float q[2u * PEER_SLOTS]; /* the peers' positions at the period in hand */
    float keep[PEER_SLOTS];   /* and the distances to keep from them */
} sweep_t;

static void peers_at(sweep_t *s, uint32_t t)
{
    for (uint32_t i = 0; i < s->n_peers; ++i) {
        const amr_sched_peer_t *p = &s->peers[i];
        amr_sched_peer_at(p, (float)t, &s->q[2u * i], &s->q[2u * i + 1u]);
        s->keep[i] = (float)t >= p->t0 + (float)(p->n - 1u) * p->dt ? p->keep_end : p->keep;
    }
}

/* Station k keeps its distance from every peer at the positions in s->q. */
static bool safe(const sweep_t *s, uint32_t k)
{
    float x = s->st[2u * k], y = s->st[2u * k + 1u];
    for (uint32_t i = 0; i < s->n_peers; ++i) {
        if (!(amr_distf(x, y, s->q[2u * i], s->q[2u * i + 1u]) >= s->keep[i])) {
            return false;
        }
    }
    return true;
}

/* The last period >= 1 at which the goal is not safe, from the peers'
 * positions up to t_end + 1 (after their last samples they all stand
 * still): 0 when none; UINT32_MAX when it is not safe for ever. A robot
 * that reaches the goal at period t may stay there when t exceeds it. One
 * scan of t_end + 1 periods, however often the sweep reaches the goal. */
static uint32_t goal_last_unsafe(sweep_t *s, uint32_t t_end)
{
    uint32_t last = 0u;
    for (uint32_t u = 1u; u <= t_end + 1u; ++u) {
        peers_at(s, u);
        if (!safe(s, s->n_st - 1u)) {
            last = u;
        }
    }
    return last == t_end + 1u ? UINT32_MAX : last;
}

static bool bit(const uint32_t *row, uint32_t k)
{
    return (row[k >> 5] >> (k & 31u)) & 1u;
}

/* The peers that can come within their distance of a station: those whose
 * samples' bounding box, grown by the larger distance, meets the stations'
 * (linear between samples, so the box holds the whole motion); into out,
 * returns how many. The others never make a station unsafe. */
static uint32_t near_peers(const float *st, uint32_t n_st, const amr_sched_peer_t *peers,
                           uint32_t n_peers, amr_sched_peer_t *out)
{
    float x0 = st[0], x1 = st[0], y0 = st[1], y1 = st[1];
    for (uint32_t k = 1; k < n_st; ++k) {
        x0 = st[2u * k] < x0 ? st[2u * k] : x0;
        x1 = st[2u * k] > x1 ? st[2u * k] : x1;
        y0 = st[2u * k + 1u] < y0 ? st[2u * k + 1u] : y0;
        y1 = st[2u * k + 1u] > y1 ? st[2u * k + 1u] : y1;
    }
    uint32_t n = 0;
    for (uint32_t i = 0; i < n_peers; ++i) {
        const amr_sched_peer_t *p = &peers[i];
        float g = p->keep > p->keep_end ? p->keep : p->keep_end;
        float px0 = p->x[0], px1 = p->x[0], py0 = p->y[0], py1 = p->y[0];
        for (uint32_t k = 1; k < p->n; ++k) {
            px0 = p->x[k] < px0 ? p->x[k] : px0;
            px1 = p->x[k] > px1 ? p->x[k] : px1;
            py0 = p->y[k] < py0 ? p->y[k] : py0;
            py1 = p->y[k] > py1 ? p->y[k] : py1;
        }
        if (!(px1 < x0 - g || px0 > x1 + g || py1 < y0 - g || py0 > y1 + g)) {
            out[n++] = *p;
        }
    }
    return n;
}

static bool peers_valid(const amr_sched_peer_t *peers, uint32_t n_peers, uint32_t *t_end)
{
    *t_end = 0u;
    for (uint32_t i = 0; i < n_peers; ++i) {
        const amr_sched_peer_t *p = &peers[i];
        if (p->x == NULL || p->y == NULL || p->n == 0u || p->n > AMR_SHARE_MAX_SAMPLES ||
            !(p->dt > 0.0f) || !amr_isfinitef(p->dt) || !amr_isfinitef(p->t0) ||
            !(p->keep >= 0.0f) || !amr_isfinitef(p->keep) || !(p->keep_end >= 0.0f) ||
            !amr_isfinitef(p->keep_end)) {
            return false;
        }
        float end = p->t0 + (float)(p->n - 1u) * p->dt;
        if (end > (float)MAX_ROWS) {
            end = (float)MAX_ROWS;
        }
        uint32_t e = end > 0.0f ? (uint32_t)ceilf(end) : 0u;
        *t_end = e > *t_end ? e : *t_end;
    }
    return true;
}

/* Row t + 1 from row t over stations lo .. hi + 1; false when it is empty.
 * The range of its stations goes back in *lo, *hi. */
static bool sweep_row(sweep_t *s, const uint32_t *cur, uint32_t *next, uint32_t words, bool may_move,
                      uint32_t *lo, uint32_t *hi)
{
    memset(next, 0, words * sizeof *next);
    uint32_t top = *hi + 1u < s->n_st ? *hi + 1u : s->n_st - 1u;
    uint32_t new_lo = UINT32_MAX, new_hi = 0u;
    for (uint32_t k = *lo; k <= top; ++k) {
        bool from = bit(cur, k) || (may_move && k > 0u && bit(cur, k - 1u));
        if (from && safe(s, k)) {
            next[k >> 5] |= 1u << (k & 31u);
            new_lo = k < new_lo ? k : new_lo;
            new_hi = k;
        }
    }
    *lo = new_lo;
    *hi = new_hi;
    return new_lo != UINT32_MAX;
}

/* The waits of the schedule that arrives at `arrival`, backwards from the
 * goal preferring the advance (so the waits come first). */
static amr_err_t backtrack(const uint32_t *rows, uint32_t words, uint32_t n_st, uint32_t hold,
                           amr_sched_t *out)
{
    uint16_t at[AMR_SCHED_MAX_WAITS], len[AMR_SCHED_MAX_WAITS];
    uint32_t n = 0, k = n_st - 1u;
    for (uint32_t t = out->arrival; t > 0u; --t) {
        const uint32_t *prev = rows + (size_t)(t - 1u) * words;
        if (t - 1u >= hold && k > 0u && bit(prev, k - 1u)) {
            --k;
            continue;
        }
        uint16_t p = (uint16_t)(t - 1u); /* waits in period t - 1 */
        if (n > 0u && at[n - 1u] == p + 1u) {
            at[n - 1u] = p;
            len[n - 1u]++;
        } else if (n == AMR_SCHED_MAX_WAITS) {
            return AMR_ERR_CAPACITY;
        } else {
            at[n] = p;
            len[n] = 1u;
            n++;
        }
    }
    out->n_waits = n;
    for (uint32_t i = 0; i < n; ++i) {
        out->at[i] = at[n - 1u - i];
        out->len[i] = len[n - 1u - i];
    }
    return AMR_OK;
}

amr_err_t amr_sched_plan(amr_sched_ws_t *ws, uint32_t n_st, uint32_t hold,
                         const amr_sched_peer_t *peers, uint32_t n_peers, amr_sched_t *out)
{
    uint32_t t_end = 0u;
    if (out == NULL || (n_peers > 0u && peers == NULL)) {
        return AMR_ERR_ARG;
    }
    memset(out, 0, sizeof *out);
    if (n_peers > PEER_SLOTS || amr_sched_stations(ws, n_st) == NULL) {
        return ws == NULL || n_st == 0u ? AMR_ERR_ARG : AMR_ERR_CAPACITY;
    }
    if (!peers_valid(peers, n_peers, &t_end)) {
        return AMR_ERR_ARG;
    }
    amr_sched_peer_t near[PEER_SLOTS];
    sweep_t s = {.st = ws->f, .n_st = n_st, .peers = near};
    s.n_peers = near_peers(ws->f, n_st, peers, n_peers, near);
    (void)peers_valid(near, s.n_peers, &t_end); /* the horizon of those that matter */
    if (s.n_peers == 0u) {
        amr_sched_untimed(out, n_st, hold); /* nobody near: no rows to sweep */
        return AMR_OK;
    }
    uint32_t words = (n_st + 31u) / 32u, base = rows_base(n_st);
    if ((AMR_SCHED_WORK_WORDS - base) / words < 2u) {
        return AMR_ERR_CAPACITY;
    }
    uint32_t max_rows = (AMR_SCHED_WORK_WORDS - base) / words;
    max_rows = max_rows < MAX_ROWS ? max_rows : MAX_ROWS;
    /* beyond the horizon nothing is searched: a peer's motion after it
     * counts as where it stands then */
    /* cppcheck-suppress knownConditionTrueFalse ; max_rows >= 2 (above), not 0 */
    t_end = t_end < max_rows ? t_end : max_rows;
    uint32_t goal_unsafe = goal_last_unsafe(&s, t_end);
    if (goal_unsafe == UINT32_MAX) {
        out->rows = 1u;
        return AMR_ERR_NO_PATH; /* a peer stands on the goal for ever */
    }
    uint32_t *rows = &ws->w[base];
    memset(rows, 0, words * sizeof *rows);
    rows[0] = 1u;
    uint32_t lo = 0u, hi = 0u, t = 0u;
    for (;;) {
        const uint32_t *cur = rows + (size_t)t * words;
        if (bit(cur, n_st - 1u) && (t > 0u ? t : 1u) > goal_unsafe) {
            out->arrival = t;
            out->rows = t + 1u;
            return backtrack(rows, words, n_st, hold, out);
        }
        /* cppcheck-suppress knownConditionTrueFalse ; its value analysis takes
         * max_rows for 0, which the capacity test above rules out */
        if (t + 1u == max_rows) {
            break; /* the horizon */
        }
        peers_at(&s, t + 1u);
        if (!sweep_row(&s, cur, rows + (size_t)(t + 1u) * words, words, t >= hold, &lo, &hi)) {
            out->rows = t + 2u;
            return AMR_ERR_NO_PATH; /* trapped: no safe station at t + 1 */
        }
        ++t;
    }
    out->rows = max_rows;
    return AMR_ERR_NO_PATH;
}

void amr_sched_untimed(amr_sched_t *s, uint32_t n_st, uint32_t hold)
{
    memset(s, 0, sizeof *s);
    uint16_t h = (uint16_t)(hold < 65535u ? hold : 65535u);
    s->n_waits = (uint32_t)(h != 0u); /* one run of waits, or none */
    s->len[0] = h;
    s->arrival = (uint32_t)h + n_st - 1u;
}

uint32_t amr_sched_station(const amr_sched_t *s, uint32_t t)
{
    uint32_t u = t < s->arrival ? t : s->arrival, waited = 0u;
    for (uint32_t i = 0; i < s->n_waits; ++i) {
        uint32_t a = s->at[i], b = a + s->len[i];
        if (a < u) {
            waited += (b < u ? b : u) - a;
        }
    }
    return u - waited;
}

bool amr_sched_waits(const amr_sched_t *s, uint32_t t)
{
    for (uint32_t i = 0; i < s->n_waits; ++i) {
        if (t >= s->at[i] && t < (uint32_t)s->at[i] + s->len[i]) {
            return true;
        }
    }
    return false;
}
