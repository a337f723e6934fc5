/* Float maths that must round identically on the host (glibc) and the
 * target (newlib): the core never calls libm's transcendental functions,
 * whose last bit differs between C libraries. sqrtf is IEEE correctly
 * rounded on both (SSE sqrtss, VFP vsqrt) and is used directly. */
#ifndef AMR_MATHF_H
#define AMR_MATHF_H

#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <string.h>

/* e^x for float x; relative error below 2e-7 on [-87, 88]; 0 below -87.3,
 * +inf above 88.7. Only + - * and exact scaling by powers of two. */
float amr_expf(float x);

/* amr_expf itself, for inlining in hot loops (the same operations, so the
 * same bits). */
static inline float amr_expf_inline(float x);

/* dst[i] = amr_expf(src[i]) for i < n, bit for bit (dst may be src).
 * Inputs in [-2, 0] (where the scaling by 2^k is one exact product) take
 * the same operations four at a time when the compiler has SSE2 vectors
 * (lane-wise IEEE single precision, no contraction; only where
 * FLT_EVAL_METHOD is 0); every other input,
 * and every input elsewhere, takes amr_expf_inline. */
void amr_expf_batch(float *dst, const float *src, uint32_t n);

/* ln x for float x > 0 (NaN for x < 0 or NaN, -inf for 0); relative error
 * below 3e-7. Same contract as amr_expf. */
float amr_logf(float x);

/* sin and cos of x (radians), |x| < 1e5; absolute error below 2e-7 after
 * an exact-ish Cody-Waite reduction by pi/2. */
float amr_sinf(float x);
float amr_cosf(float x);

/* atan2(y, x) in (-pi, pi]; absolute error below 3e-7; atan2(0, 0) = 0. */
float amr_atan2f(float y, float x);

/* x wrapped to (-pi, pi], in bounded time for every float. Up to
 * |x| = AMR_WRAP_PI_LOOP_MAX by steps of 2 pi (the float 2 pi); beyond,
 * first reduced exactly modulo the float 2 pi (fmodf's result, computed
 * without libm, so host and target agree bit for bit). A NaN is returned
 * as it is; an infinity has no angle and gives NaN (callers that must
 * not see one check their input with amr_isfinitef). */
#define AMR_WRAP_PI_LOOP_MAX 256.0f
float amr_wrap_pi(float x);

#define AMR_PI_F 3.14159265358979f

static inline bool amr_isfinitef(float v)
{
    return v == v && v - v == 0.0f;
}

/* v within [lo, hi] (lo <= hi): lo below it, hi above it, else v (NaN
 * passes through). */
static inline float amr_clampf(float v, float lo, float hi)
{
    return v < lo ? lo : (v > hi ? hi : v);
}

/* Length of the vector (x, y), written sqrtf(x * x + y * y) on purpose:
 * two products, one sum and the correctly rounded root, the same bits on
 * every target wherever it is inlined (the build contracts no FMA,
 * -ffp-contract=off). Not hypotf, whose last bit is the C library's. */
static inline float amr_normf(float x, float y)
{
    return sqrtf(x * x + y * y);
}

/* Distance from (ax, ay) to (bx, by): amr_normf(bx - ax, by - ay). The
 * order of a pair does not matter: a - b is exactly -(b - a) (round to
 * nearest is symmetric), so the squares are the same. */
static inline float amr_distf(float ax, float ay, float bx, float by)
{
    return amr_normf(bx - ax, by - ay);
}

static inline float amr_expf_inline(float x)
{
    if (!(x == x)) {
        return x;
    }
    if (x < -87.3f) {
        return 0.0f;
    }
    if (x > 88.7f) {
        return (float)1e38f * 10.0f; /* overflow to +inf */
    }
    /* x = k ln2 + r, |r| <= ln2 / 2, ln2 split in two for exactness. */
    const float ln2_hi = 0.693145751953125f, ln2_lo = 1.428606765330187e-6f;
    float kf = x * 1.44269504088896341f;
    int32_t k = (int32_t)(kf < 0.0f ? kf - 0.5f : kf + 0.5f);
    float r = (x - (float)k * ln2_hi) - (float)k * ln2_lo;
    /* e^r by its Taylor series to degree 7 (error < 1e-8 for |r| <= 0.347). */
    float p = 1.0f + r * (1.0f + r * (0.5f + r * (1.0f / 6.0f + r * (1.0f / 24.0f +
                  r * (1.0f / 120.0f + r * (1.0f / 720.0f + r * (1.0f / 5040.0f)))))));
    /* Scale by 2^k: p is in [0.7, 1.42], so for k in [-125, 127] p 2^k is
     * a normal float and one exact product does; else two exact steps (k
     * in [-126, 128]), as the product can round once, only at the end. */
    if (k >= -125 && k <= 127) {
        uint32_t b = (uint32_t)(k + 127) << 23;
        float s;
        memcpy(&s, &b, sizeof s);
        return p * s;
    }
    int32_t k1 = k / 2, k2 = k - k1;
    uint32_t b1 = (uint32_t)(k1 + 127) << 23, b2 = (uint32_t)(k2 + 127) << 23;
    float s1, s2;
    memcpy(&s1, &b1, sizeof s1);
    memcpy(&s2, &b2, sizeof s2);
    return p * s1 * s2;
}

#endif
