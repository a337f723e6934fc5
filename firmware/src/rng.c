#include "amr/rng.h"

static uint32_t splitmix32(uint32_t *x)
{
    uint32_t z = (*x += 0x9E3779B9u);
    z = (z ^ (z >> 16)) * 0x85EBCA6Bu;
    z = (z ^ (z >> 13)) * 0xC2B2AE35u;
    return z ^ (z >> 16);
}

void amr_rng_seed(amr_rng_t *rng, uint32_t seed)
{
    uint32_t x = seed;
    for (int i = 0; i < 4; ++i) {
        rng->s[i] = splitmix32(&x);
    }
    if ((rng->s[0] | rng->s[1] | rng->s[2] | rng->s[3]) == 0u) {
        rng->s[0] = 1u; /* the all-zero state is a fixed point */
    }
}
