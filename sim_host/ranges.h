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
 *    expresses any ratio;
 *  - a robot description (robots/README.md) is of a robot a table or a
 *    cart could carry: wheels of at most 1 m radius, an axle of at most
 *    5 m, at most 1000 kg and 1000 kg m^2; speeds of at most 10 m/s (2 m
 *    a control period: a step still checked cell by cell), accelerations
 *    of at most 100 m/s^2 and 1000 rad/s^2, turns of at most 100 rad/s,
 *    wheel torques of at most 1000 N m, jerk of at most 1e4 m/s^3. Every
 *    one is > 0: a zero limit is no robot (a jerk limit is left out to
 *    have none). Whatever the bounds, the products the dynamics forms
 *    (M a r, I alpha r / L) stay far below FLT_MAX.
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
/* a robot description (robots/NAME.yaml), each value in (0, max] and at
 * least HOST_ROBOT_MIN in its unit (a float of less may be 0 or subnormal) */
#define HOST_ROBOT_MIN 1e-6
#define HOST_WHEEL_RADIUS_MAX 1  /* m: wheel_radius */
#define HOST_AXLE_MAX 5          /* m: axle_length */
#define HOST_MASS_MAX 1000       /* kg: mass */
#define HOST_INERTIA_MAX 1000    /* kg m^2: inertia */
#define HOST_SPEED_MAX 10        /* m/s: limits.speed, limits.wheel_speed */
#define HOST_ACCEL_MAX 100       /* m/s^2: limits.acceleration */
#define HOST_ANG_SPEED_MAX 100   /* rad/s: limits.angular_speed */
#define HOST_ANG_ACCEL_MAX 1000  /* rad/s^2: limits.angular_acceleration */
#define HOST_TORQUE_MAX 1000     /* N m: limits.wheel_torque */
#define HOST_JERK_MAX 10000      /* m/s^3: limits.jerk (optional) */

#endif
