#ifndef AMR_HOST_FLEET_H
#define AMR_HOST_FLEET_H

#include <stdbool.h>
#include <stddef.h>

#include "amr/map.h"
#include "amr/objective.h"

/* amr_sim run --scenario FILE [--robot ID]: every robot of a scenario file
 * in one process, or one robot of it per process over LCM (docs/fleet.md). */
int cmd_fleet(int argc, char **argv);

/* Parses --cost "length=1,clearance=..,smooth=..,energy=.." into o (the
 * default objective first, then the named weights); false with one line in
 * msg otherwise. */
bool fleet_parse_cost(const char *opt, const char *spec, amr_objective_t *o, char *msg,
                      size_t len);

/* Prints `, "objective": {"weights": {...}, "terms": {...}, "value": v}`
 * for the polyline xy (n points) at clearance c: the JSON of a --cost run. */
void fleet_print_objective(const amr_objective_t *o, const amr_map_t *map, float c,
                           const float *xy, uint32_t n);

#endif
