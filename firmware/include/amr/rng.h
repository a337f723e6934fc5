/* Deterministic PRNG owned by each algorithm instance, never the C library's:
 * xoshiro128** (Blackman & Vigna), seeded through splitmix32. 32-bit
 * integer arithmetic only, so host and Cortex-M4 produce the same stream. */
#ifndef AMR_RNG_H
#define AMR_RNG_H

#include <stdint.h>

typedef struct {
    uint32_t s[4];
} amr_rng_t;

void amr_rng_seed(amr_rng_t *rng, uint32_t seed);

static inline uint32_t amr_rng_rotl(uint32_t x, int k) { return (x << k) | (x >> (32 - k)); }

/* The next 32 bits of the stream (inline: the optimizers draw millions). */
static inline uint32_t amr_rng_u32(amr_rng_t *rng)
{
    uint32_t *s = rng->s;
    uint32_t result = amr_rng_rotl(s[1] * 5u, 7) * 9u;
    uint32_t t = s[1] << 9;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = amr_rng_rotl(s[3], 11);
    return result;
}

/* Uniform float in [0, 1): the top 24 bits, exactly representable. */
static inline float amr_rng_uniform(amr_rng_t *rng)
{
    return (float)(amr_rng_u32(rng) >> 8) * (1.0f / 16777216.0f);
}

#endif
