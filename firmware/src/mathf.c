#include "amr/mathf.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "simd.h"

float amr_expf(float x)
{
    return amr_expf_inline(x);
}

#if AMR_SIMD4

/* amr_expf_inline on four x in [-2, 0]: there kf = x log2(e) is in
 * [-2.9, 0], k in [-3, 0] and the scale 2^k normal, so the single-product
 * branch applies. Each lane does the scalar operations in the same order:
 * the rounding of k (kf -+ 0.5 by sign, then truncation), r, the Taylor
 * polynomial, the product by the bits of 2^k. */
static amr_v4f expf_unit4(amr_v4f x)
{
    const float ln2_hi = 0.693145751953125f, ln2_lo = 1.428606765330187e-6f;
    const amr_v4f half = {0.5f, 0.5f, 0.5f, 0.5f}, one = {1.0f, 1.0f, 1.0f, 1.0f};
    const amr_v4f zero = {0.0f, 0.0f, 0.0f, 0.0f};
    amr_v4f kf = x * 1.44269504088896341f;
    amr_v4i neg = kf < zero;
    amr_v4i k = __builtin_convertvector(amr_v4_sel(neg, kf - half, kf + half), amr_v4i);
    amr_v4f fk = __builtin_convertvector(k, amr_v4f);
    amr_v4f r = (x - fk * ln2_hi) - fk * ln2_lo;
    amr_v4f p = one + r * (one + r * (half + r * (1.0f / 6.0f + r * (1.0f / 24.0f +
                    r * (1.0f / 120.0f + r * (1.0f / 720.0f + r * (1.0f / 5040.0f)))))));
    amr_v4i b = (k + 127) << 23;
    return p * (amr_v4f)b;
}
#endif

void amr_expf_batch(float *dst, const float *src, uint32_t n)
{
    uint32_t i = 0;
#if AMR_SIMD4
    for (; i + 4u <= n; i += 4u) {
        amr_v4f x = amr_v4_load(src + i);
        amr_v4i in = (x >= -2.0f) & (x <= 0.0f); /* NaN: not in */
        uint64_t two[2];
        memcpy(two, &in, sizeof two);
        if ((two[0] & two[1]) == ~(uint64_t)0) {
            amr_v4_store(dst + i, expf_unit4(x));
        } else {
            for (uint32_t j = 0; j < 4u; ++j) {
                dst[i + j] = amr_expf_inline(x[j]);
            }
        }
    }
#endif
    for (; i < n; ++i) {
        dst[i] = amr_expf_inline(src[i]);
    }
}

float amr_logf(float x)
{
    if (!(x > 0.0f)) {
        return x == 0.0f ? -1e38f * 10.0f : NAN; /* log of a negative number or NaN */
    }
    if (x - x != 0.0f) {
        return x; /* +inf */
    }
    uint32_t b;
    memcpy(&b, &x, sizeof b);
    int32_t e = (int32_t)((b >> 23) & 0xFFu);
    float scale = 1.0f;
    if (e == 0) { /* subnormal: scale into the normal range first */
        x *= 16777216.0f;
        scale = -24.0f;
        memcpy(&b, &x, sizeof b);
        e = (int32_t)((b >> 23) & 0xFFu);
    } else {
        scale = 0.0f;
    }
    e -= 127;
    b = (b & 0x007FFFFFu) | 0x3F800000u; /* mantissa in [1, 2) */
    float m;
    memcpy(&m, &b, sizeof m);
    if (m > 1.41421356f) {
        m *= 0.5f;
        e += 1;
    }
    /* ln m = 2 atanh(s), s = (m - 1) / (m + 1), |s| <= 0.1716 */
    float s = (m - 1.0f) / (m + 1.0f);
    float s2 = s * s;
    float ln_m = 2.0f * s * (1.0f + s2 * (1.0f / 3.0f + s2 * (1.0f / 5.0f + s2 * (1.0f / 7.0f + s2 * (1.0f / 9.0f)))));
    float ef = (float)e + scale;
    return ef * 0.693145751953125f + (ef * 1.428606765330187e-6f + ln_m);
}

/* sin and cos on |r| <= pi/4 by their Taylor series (error < 4e-9). */
static float sin_kernel(float r)
{
    float r2 = r * r;
    return r + r * r2 * (-1.0f / 6.0f + r2 * (1.0f / 120.0f + r2 * (-1.0f / 5040.0f +
                                                                   r2 * (1.0f / 362880.0f))));
}

static float cos_kernel(float r)
{
    float r2 = r * r;
    return 1.0f + r2 * (-0.5f + r2 * (1.0f / 24.0f + r2 * (-1.0f / 720.0f + r2 * (1.0f / 40320.0f +
                                                                             r2 * (-1.0f / 3628800.0f)))));
}

/* x = k pi/2 + r with pi/2 in three parts (Cody-Waite). */
static int32_t reduce_half_pi(float x, float *r)
{
    const float p1 = 1.5703125f, p2 = 4.83751296997070312e-4f, p3 = 7.54978995489188216e-8f;
    float kf = x * 0.636619772367581343f;
    int32_t k = (int32_t)(kf < 0.0f ? kf - 0.5f : kf + 0.5f);
    float fk = (float)k;
    *r = ((x - fk * p1) - fk * p2) - fk * p3;
    return k;
}

float amr_sinf(float x)
{
    float r;
    int32_t k = reduce_half_pi(x, &r);
    switch (k & 3) {
    case 0: return sin_kernel(r);
    case 1: return cos_kernel(r);
    case 2: return -sin_kernel(r);
    default: return -cos_kernel(r);
    }
}

float amr_cosf(float x)
{
    float r;
    int32_t k = reduce_half_pi(x, &r);
    switch (k & 3) {
    case 0: return cos_kernel(r);
    case 1: return -sin_kernel(r);
    case 2: return -cos_kernel(r);
    default: return sin_kernel(r);
    }
}

/* atan on [0, 1]: reduce to |t| <= tan(pi/8) around 0 or pi/4. */
static float atan_unit(float z)
{
    float base = 0.0f;
    if (z > 0.41421356f) {
        z = (z - 1.0f) / (z + 1.0f);
        base = 0.785398163397448f;
    }
    float z2 = z * z;
    float p = z * (1.0f + z2 * (-1.0f / 3.0f + z2 * (1.0f / 5.0f + z2 * (-1.0f / 7.0f +
              z2 * (1.0f / 9.0f + z2 * (-1.0f / 11.0f + z2 * (1.0f / 13.0f + z2 * (-1.0f / 15.0f +
              z2 * (1.0f / 17.0f)))))))));
    return base + p;
}

float amr_atan2f(float y, float x)
{
    const float pi = 3.14159265358979f;
    if (x == 0.0f && y == 0.0f) {
        return 0.0f;
    }
    float ax = x < 0.0f ? -x : x, ay = y < 0.0f ? -y : y;
    float a = ay <= ax ? atan_unit(ay / ax) : 0.5f * pi - atan_unit(ax / ay);
    if (x < 0.0f) {
        a = pi - a;
    }
    return y < 0.0f ? -a : a;
}

/* |x| mod two_pi for finite x >= 0, exactly (what fmodf gives, without
 * libm): d runs over two_pi 2^k from the largest <= x down to two_pi, and
 * x - d for d <= x < 2d is exact (Sterbenz). At most 2 x 128 steps. */
static float mod_two_pi(float x, float two_pi)
{
    float d = two_pi;
    while (d <= x * 0.5f) {
        d *= 2.0f;
    }
    while (d >= two_pi) {
        if (x >= d) {
            x -= d;
        }
        d *= 0.5f;
    }
    return x;
}

float amr_wrap_pi(float x)
{
    const float two_pi = 6.28318530717959f, pi = 3.14159265358979f;
    if (!amr_isfinitef(x)) {
        return x - x; /* NaN stays NaN, an infinity becomes NaN */
    }
    if (fabsf(x) > AMR_WRAP_PI_LOOP_MAX) {
        x = x < 0.0f ? -mod_two_pi(-x, two_pi) : mod_two_pi(x, two_pi);
    }
    /* |x| <= AMR_WRAP_PI_LOOP_MAX: at most 41 steps (the rounding of the
     * steps as it always was, so that small angles keep their bits) */
    while (x > pi) {
        x -= two_pi;
    }
    while (x <= -pi) {
        x += two_pi;
    }
    return x;
}
