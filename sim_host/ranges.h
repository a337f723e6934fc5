/* The ranges amr_sim accepts for the values it reads, from files and from
 * the command line, stated once (DESIGN.md 3: a value outside its range is
 * exit 1 with one line naming the file and field, or the option, and the
 * value). docs/architecture.md ("Value ranges") has them as a table and
 * --help quotes them (HOST_STR). The map's own geometry (resolution,
 * origin) is the firmware's, amr/map.h, which amr_map_init checks too; the
 * ranges here are chosen so that nothing the simulator does with an
 * accepted value overflows or loses precision:
 *  - a point of an accepted map lies within (32768 + 65535) x 100 m < 1e7 m
 *    of 0 (amr/map.h), so HOST_COORD_MAX bounds every start, goal and event
 *    rectangle worth reading; the map check rejects what lies outside the
 *    map itself;
 *  - a clearance of HOST_CLEARANCE_MAX is 10^4 cells at the finest
 *    resolution (1e-3 m): far inside the int32 arithmetic of the checker;
 *  - a heading beyond one turn either way is a mistake (degrees, most
 *    likely), not an angle to wrap;
 *  - times are simulated seconds, at most 10 h (180,000 control periods of
 *    0.2 s: the tick count fits a uint32 with room to spare);
 *  - a cost weight of at most 1000 keeps the objective's value (terms of
 *    the order of a path's length, turning and torque energy) finite and
 *    far below FLT_MAX; only the weights' ratios matter, and [0, 1000]
 *    expresses any ratio.
 */
#ifndef AMR_HOST_RANGES_H
#define AMR_HOST_RANGES_H

#define HOST_STR_(x) #x
#define HOST_STR(x) HOST_STR_(x) /* a range's bound as text, for --help */

#define HOST_COORD_MAX 1e7       /* m: |x|, |y| of scenario starts, goals, event rectangles */
#define HOST_CLEARANCE_MAX 10    /* m: --clearance, a scenario's clearance: [0, 10] */
#define HOST_HEADING_MAX 6.2832  /* rad: |--heading|, |theta| of a scenario start (2 pi, up) */
#define HOST_TIME_MAX 36000      /* s: --max-time, --peer-timeout, event times */
#define HOST_WEIGHT_MAX 1000     /* --cost weights: [0, 1000] */

#endif
