/* test_gauss_box.c - the box Gaussian (sigma > PC_GAUSS_EXACT_MAX) of
   pc_gaussian_u8 / pc_gaussian_u16 against a brute-force reference of its
   arithmetic: three horizontal box passes, then three vertical ones, each a
   sum over the clamped window normalised by the Q24 reciprocal of the width,
   floor((s recip + 2^23) / 2^24) (u8 planes: the first pass on the raw
   pixels keeps 8 more bits, floor((s recip + 2^15) / 2^16), and the last
   one drops them, floor((s recip + 2^31) / 2^32)). The widths are the
   library's variance match (the same search as pc__box_radii, copied here).
   The outputs must be equal byte for byte, padded strides and in place
   included. `make test` builds this program as the other tests (on x86-64:
   the SSE2 transposes) and, on an x86 host with AVX2, twice more with
   -mavx2: once with the AVX2 path and once with PANELCUT_NO_SIMD (the
   portable one). */
#include "panelcut.h"
#include "pc_test.h"
#include <stdint.h>

static uint32_t rng_state = 2463534242u;
static uint32_t rnd(void)
{
    rng_state ^= rng_state << 13; rng_state ^= rng_state >> 17; rng_state ^= rng_state << 5;
    return rng_state;
}

static uint64_t isqrt64(uint64_t n)
{
    uint64_t r = 0;
    while ((r + 1) * (r + 1) <= n) r++;
    return r;
}

/* Three odd widths whose variances sum closest to sigma^2 (s8 = sigma in
   Q8), at most 4 apart (as pc__box_radii); returned as radii. */
static void box_radii(int32_t s8, int *rad)
{
    int64_t target = 12 * (int64_t)s8 * s8, best = -1;
    int wl = (int)(isqrt64((uint64_t)(4 * (int64_t)s8 * s8 + 65536)) >> 8), a, b, c;
    if ((wl & 1) == 0) wl--;
    for (a = wl - 4 < 1 ? 1 : wl - 4; a <= wl + 4; a += 2)
        for (b = a; b <= a + 4; b += 2)
            for (c = b; c <= a + 4; c += 2) {
                int64_t v = ((int64_t)a * a + (int64_t)b * b + (int64_t)c * c - 3) * 65536;
                int64_t e = (v > target ? v - target : target - v) * 8 + (c - a);
                if (best < 0 || e < best) {
                    best = e;
                    rad[0] = (a - 1) / 2; rad[1] = (b - 1) / 2; rad[2] = (c - 1) / 2;
                }
            }
}

/* One box pass over n values at stride st (in place through tmp): window
   radius r, clamped ends, floor((s recip + 2^(sh-1)) / 2^sh). */
static void box_1d(uint32_t *v, int n, size_t st, int r, int sh, uint32_t *tmp)
{
    uint64_t recip = (((uint64_t)1 << 24) + (uint64_t)(2 * r + 1) / 2) / (uint64_t)(2 * r + 1);
    int i, k;
    for (i = 0; i < n; i++) {
        uint64_t s = 0;
        for (k = -r; k <= r; k++) {
            int j = i + k < 0 ? 0 : i + k >= n ? n - 1 : i + k;
            s += v[(size_t)j * st];
        }
        tmp[i] = (uint32_t)((s * recip + ((uint64_t)1 << (sh - 1))) >> sh);
    }
    for (i = 0; i < n; i++) v[(size_t)i * st] = tmp[i];
}

/* The reference blur of a w x h plane (values in p, row-major, stride w). */
static void box_ref(uint32_t *p, int w, int h, int is16, int32_t s8)
{
    int rad[3], x, y, k;
    uint32_t *tmp = malloc((size_t)(w > h ? w : h) * sizeof(uint32_t));
    box_radii(s8, rad);
    for (y = 0; y < h; y++)
        for (k = 0; k < 3; k++) box_1d(p + (size_t)y * w, w, 1, rad[k], k == 0 && !is16 ? 16 : 24, tmp);
    for (x = 0; x < w; x++)
        for (k = 0; k < 3; k++) box_1d(p + x, h, (size_t)w, rad[k], k == 2 && !is16 ? 32 : 24, tmp);
    free(tmp);
}

static uint32_t pixel(int kind, int x, int y, uint32_t mx)
{
    switch (kind) {
    case 0: return rnd() % (mx + 1);
    case 1: return ((x / 3 + y / 5) & 1) ? mx : 0;
    case 2: return (uint32_t)(x * 7 + y * 3) % (mx + 1);
    case 3: return mx;
    default: return rnd() % 61 == 0 ? mx : 0;
    }
}

/* Compares one size / kind / sigma, u8 or u16, out of place (padded strides,
   the padding checked unchanged) and in place; returns the mismatches. */
static int one(int w, int h, int kind, int32_t s8, int is16)
{
    int ss = w + (int)(rnd() % 5), ds = w + (int)(rnd() % 7), x, y, bad = 0;
    uint32_t mx = is16 ? (kind == 2 ? 1023u : 65535u) : 255u;
    uint32_t *ref = malloc((size_t)w * h * sizeof(uint32_t));
    size_t ns = (size_t)ss * h, nd = (size_t)ds * h, i;
    pc_real sigma = PC_RQ(s8, 256);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) ref[(size_t)y * w + x] = pixel(kind, x, y, mx);
    if (is16) {
        uint16_t *src = malloc(ns * 2), *dst = malloc(nd * 2);
        for (i = 0; i < ns; i++) src[i] = (uint16_t)(i * 40503u);
        for (i = 0; i < nd; i++) dst[i] = (uint16_t)(i * 2654435761u >> 11);
        for (y = 0; y < h; y++)
            for (x = 0; x < w; x++) src[(size_t)y * ss + x] = (uint16_t)ref[(size_t)y * w + x];
        bad += pc_gaussian_u16(src, w, h, ss, dst, ds, sigma, NULL) != PC_OK;
        box_ref(ref, w, h, 1, s8);
        for (y = 0; y < h; y++)
            for (x = 0; x < ds; x++) {
                size_t o = (size_t)y * ds + x;
                bad += x < w ? dst[o] != ref[(size_t)y * w + x] : dst[o] != (uint16_t)(o * 2654435761u >> 11);
            }
        bad += pc_gaussian_u16(src, w, h, ss, src, ss, sigma, NULL) != PC_OK;
        for (y = 0; y < h; y++)
            for (x = 0; x < w; x++) bad += src[(size_t)y * ss + x] != ref[(size_t)y * w + x];
        free(src); free(dst);
    } else {
        unsigned char *src = malloc(ns), *dst = malloc(nd);
        for (i = 0; i < ns; i++) src[i] = (unsigned char)(i * 40503u >> 3);
        for (i = 0; i < nd; i++) dst[i] = (unsigned char)(i * 2654435761u >> 11);
        for (y = 0; y < h; y++)
            for (x = 0; x < w; x++) src[(size_t)y * ss + x] = (unsigned char)ref[(size_t)y * w + x];
        bad += pc_gaussian_u8(src, w, h, ss, dst, ds, sigma, NULL) != PC_OK;
        box_ref(ref, w, h, 0, s8);
        for (y = 0; y < h; y++)
            for (x = 0; x < ds; x++) {
                size_t o = (size_t)y * ds + x;
                bad += x < w ? dst[o] != ref[(size_t)y * w + x] : dst[o] != (unsigned char)(o * 2654435761u >> 11);
            }
        bad += pc_gaussian_u8(src, w, h, ss, src, ss, sigma, NULL) != PC_OK;
        for (y = 0; y < h; y++)
            for (x = 0; x < w; x++) bad += src[(size_t)y * ss + x] != ref[(size_t)y * w + x];
        free(src); free(dst);
    }
    free(ref);
    return bad;
}

/* Widths around the 16- and 32-column blocks of the vector code (and the
   short ones the tile code handles column by column). */
static const int sizes[][2] = { { 1, 1 }, { 3, 2 }, { 2, 3 }, { 15, 17 }, { 16, 16 }, { 17, 5 },
                                { 31, 9 }, { 32, 33 }, { 33, 31 }, { 47, 20 }, { 64, 7 }, { 1, 50 },
                                { 50, 1 }, { 97, 40 }, { 257, 3 }, { 130, 70 } };

static void run_sigmas(int is16)
{
    int i, k, cmp = 0, bad = 0;
    int32_t s8;
    for (i = 0; i < (int)(sizeof sizes / sizeof sizes[0]); i++)
        for (k = 0; k < 5; k++)
            for (s8 = PC_GAUSS_EXACT_MAX * 256 + 1 + (i * 5 + k) % 37; s8 <= 32 * 256; s8 += 211) {
                int b = one(sizes[i][0], sizes[i][1], k, s8, is16);
                if (b && bad < 5) NOTE("%dx%d kind %d sigma %d/256: %d mismatches", sizes[i][0], sizes[i][1], k, (int)s8, b);
                bad += b != 0;
                cmp++;
            }
    NOTE("%s: %d size/kind/sigma cases (sigma 3..32, out of place and in place), %d differ", is16 ? "u16" : "u8", cmp, bad);
#if defined(__AVX2__) && !defined(PANELCUT_NO_SIMD)
    NOTE("built with AVX2: the AVX2 path");
#elif defined(__SSE2__) && !defined(PANELCUT_NO_SIMD)
    NOTE("built with SSE2: the SSE2 transposes");
#else
    NOTE("the portable path");
#endif
    CHECK(bad == 0, "%d cases differ", bad);
}

TEST(gaussian_box_u8_equals_brute_force_box_passes) { run_sigmas(0); }
TEST(gaussian_box_u16_equals_brute_force_box_passes) { run_sigmas(1); }

int main(void)
{
    RUN(gaussian_box_u8_equals_brute_force_box_passes);
    RUN(gaussian_box_u16_equals_brute_force_box_passes);
    return TEST_SUMMARY();
}
