/* test_kernels.c - the integer image kernels: grey, Gaussian, Sobel, Canny,
   Harris, Hough, nearest edge. Expected values are analytic or computed
   here independently (in double); every measured value is printed. */
#include "panelcut.h"
#include "pc_test.h"
#include <math.h>
#include <stdint.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static double rl(pc_real v)
{
#ifdef PANELCUT_FIXED
    return v / 65536.0;
#else
    return (double)v;
#endif
}
static pc_real rq(int num, int den) { return PC_RQ(num, den); }

static uint32_t rng_state = 12345u;
static uint32_t rnd(void)
{
    rng_state ^= rng_state << 13; rng_state ^= rng_state >> 17; rng_state ^= rng_state << 5;
    return rng_state;
}

/* ---- drawing (supersampled 8x8) ---------------------------------------- */
typedef struct { double cx, cy, r; } disk_t;
typedef struct { double cx, cy, a, b, ang; } rect_t;

static int in_disk(const disk_t *d, double x, double y)
{ return (x - d->cx) * (x - d->cx) + (y - d->cy) * (y - d->cy) <= d->r * d->r; }
static int in_rect(const rect_t *r, double x, double y)
{
    double c = cos(r->ang), s = sin(r->ang), dx = x - r->cx, dy = y - r->cy;
    double u = c * dx + s * dy, v = -s * dx + c * dy;
    return fabs(u) <= r->a && fabs(v) <= r->b;
}
static void rect_corners(const rect_t *r, double *px, double *py)
{
    double c = cos(r->ang), s = sin(r->ang);
    int i;
    static const int su[4] = { 1, 1, -1, -1 }, sv[4] = { 1, -1, -1, 1 };
    for (i = 0; i < 4; i++) {
        double u = su[i] * r->a, v = sv[i] * r->b;
        px[i] = r->cx + c * u - s * v;
        py[i] = r->cy + s * u + c * v;
    }
}
static double seg_dist(double x, double y, double ax, double ay, double bx, double by)
{
    double vx = bx - ax, vy = by - ay, t = ((x - ax) * vx + (y - ay) * vy) / (vx * vx + vy * vy);
    if (t < 0) t = 0;
    if (t > 1) t = 1;
    return hypot(x - ax - t * vx, y - ay - t * vy);
}
static double rect_bdist(const rect_t *r, double x, double y)
{
    double px[4], py[4], best = 1e30;
    int i;
    rect_corners(r, px, py);
    for (i = 0; i < 4; i++) {
        double d = seg_dist(x, y, px[i], py[i], px[(i + 1) % 4], py[(i + 1) % 4]);
        if (d < best) best = d;
    }
    return best;
}

typedef int (*inside_fn)(const void *shape, double x, double y);
static int in_disk_v(const void *s, double x, double y) { return in_disk((const disk_t *)s, x, y); }
static int in_rect_v(const void *s, double x, double y) { return in_rect((const rect_t *)s, x, y); }

/* dark shape (fg) on light paper (bg), anti-aliased by 8x8 supersampling */
static void draw(unsigned char *img, int w, int h, inside_fn f, const void *shape, int fg, int bg)
{
    int x, y, i, j;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            int cnt = 0;
            for (j = 0; j < 8; j++)
                for (i = 0; i < 8; i++)
                    cnt += f(shape, x - 0.5 + (i + 0.5) / 8.0, y - 0.5 + (j + 0.5) / 8.0);
            img[y * w + x] = (unsigned char)(bg + (fg - bg) * cnt / 64.0 + 0.5);
        }
}

/* ---- grey --------------------------------------------------------------- */
static int grey_ref(const unsigned char *p, int c)
{
    if (c <= 2) return p[0];
    return (77 * p[0] + 150 * p[1] + 29 * p[2] + 128) >> 8;
}

static void grey_check(int c)
{
    int w = 37, h = 11, stride = w * c + 5, x, y, bad = 0, i;
    unsigned char *src = malloc((size_t)stride * h), out[48 * 11];
    pc_image img;
    for (i = 0; i < stride * h; i++) src[i] = (unsigned char)rnd();
    /* extremes */
    memset(src, 255, (size_t)c);
    memset(src + c, 0, (size_t)c);
    img.width = w; img.height = h; img.stride = stride; img.channels = c; img.data = src;
    CHECK(pc_grey(&img, out, 48) == PC_OK, "status");
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++)
            if (out[y * 48 + x] != grey_ref(src + y * stride + x * c, c)) bad++;
    NOTE("%d channels: %d of %d pixels differ from the formula; white -> %d, black -> %d",
         c, bad, w * h, out[0], out[1]);
    CHECK(bad == 0, "%d mismatches", bad);
    CHECK(out[0] == 255 && out[1] == 0, "%d %d", out[0], out[1]);
    free(src);
}
TEST(grey_1_channel_is_a_copy) { grey_check(1); }
TEST(grey_2_channels_ignores_alpha) { grey_check(2); }
TEST(grey_3_channels_bt601_rounded) { grey_check(3); }
TEST(grey_4_channels_bt601_rounded_alpha_ignored) { grey_check(4); }

/* ---- gaussian ----------------------------------------------------------- */
static const int sig_num[] = { 1, 2, 3, 4, 5, 6, 8, 12, 16, 24, 32, 48, 64 }; /* /2 */

TEST(gaussian_taps_sum_to_2_pow_14_and_match_sampled_gaussian)
{
    int32_t taps[256];
    int k, r, i;
    double worst = 0;
    for (k = 0; k < (int)(sizeof sig_num / sizeof sig_num[0]); k++) {
        double sg = sig_num[k] / 2.0, tot = 0, err = 0;
        long sum = 0;
        CHECK(pc_gaussian_taps(rq(sig_num[k], 2), taps, 256, &r) == PC_OK, "sigma %g", sg);
        for (i = -r; i <= r; i++) { sum += taps[i + r]; tot += exp(-i * i / (2 * sg * sg)); }
        for (i = -r; i <= r; i++) {
            double e = fabs(taps[i + r] - 16384.0 * exp(-i * i / (2 * sg * sg)) / tot);
            if (e > err) err = e;
            CHECK(taps[i + r] == taps[r - i], "symmetric");
        }
        CHECK(sum == 16384, "sigma %g sum %ld", sg, sum);
        CHECK(r == (int)ceil(3 * sg), "sigma %g radius %d", sg, r);
        if (err > worst) worst = err;
    }
    NOTE("taps vs round(2^14 g / sum g), truncated at ceil(3 sigma): max error %.3f units", worst);
    CHECK(worst <= 1.0, "%.3f", worst);
}

/* Blur a u16 impulse and compare with the continuous-sampled 2-D Gaussian
   (normalised over the whole plane); returns max |error| / peak. */
static double impulse_error(int s2, double *peak_out)
{
    int n = 257, c = 128, x, y;
    double sg = s2 / 2.0, err = 0, peak = 0, norm = 0;
    uint16_t *img = calloc((size_t)n * n, 2);
    img[c * n + c] = 65535;
    for (x = -400; x <= 400; x++) norm += exp(-x * x / (2 * sg * sg));
    CHECK(pc_gaussian_u16(img, n, n, n, img, n, rq(s2, 2), NULL) == PC_OK, "status");
    for (y = 0; y < n; y++)
        for (x = 0; x < n; x++) {
            double g = 65535.0 * exp(-((x - c) * (x - c) + (y - c) * (y - c)) / (2 * sg * sg)) / (norm * norm);
            double e = fabs(img[y * n + x] - g);
            if (g > peak) peak = g;
            if (e > err) err = e;
        }
    free(img);
    *peak_out = peak;
    return err / peak;
}

TEST(gaussian_exact_impulse_matches_sampled_gaussian)
{
    int s2;
    double worst = 0, peak;
    for (s2 = 1; s2 <= 6; s2++) {
        double e = impulse_error(s2, &peak);
        NOTE("sigma %.1f (exact taps): max error %.3f%% of the peak (peak %.1f)", s2 / 2.0, 100 * e, peak);
        if (e > worst) worst = e;
    }
    CHECK(worst < 0.015, "worst %.4f", worst);
}

/* Line impulse (a bright column, or row) through the box path: the 1-D
   profile against the sampled Gaussian of the same sigma; max |error| / peak. */
static double line_impulse_error(int s2, int vertical, double *peak_out)
{
    int n = 401, m = 9, c = 200, i, x;
    double sg = s2 / 2.0, err = 0, peak = 0, norm = 0;
    int w = vertical ? m : n, h = vertical ? n : m;
    uint16_t *img = calloc((size_t)n * m, 2);
    for (i = 0; i < m; i++) img[vertical ? c * w + i : i * w + c] = 65535;
    for (x = -1000; x <= 1000; x++) norm += exp(-x * x / (2 * sg * sg));
    CHECK(pc_gaussian_u16(img, w, h, w, img, w, rq(s2, 2), NULL) == PC_OK, "status");
    for (x = 0; x < n; x++) {
        double g = 65535.0 * exp(-(x - c) * (x - c) / (2 * sg * sg)) / norm;
        double e = fabs(img[vertical ? x * w + 4 : 4 * w + x] - g);
        if (g > peak) peak = g;
        if (e > err) err = e;
    }
    free(img);
    *peak_out = peak;
    return err / peak;
}

TEST(gaussian_box_impulse_matches_gaussian)
{
    static const int s2s[] = { 7, 8, 10, 12, 16, 24, 32, 48, 64 };
    int i;
    double worst = 0, worst2 = 0, peak;
    for (i = 0; i < 9; i++) {
        double eh = line_impulse_error(s2s[i], 0, &peak), ev = line_impulse_error(s2s[i], 1, &peak), e2 = 0;
        if (s2s[i] <= 16) e2 = impulse_error(s2s[i], &peak);
        NOTE("sigma %.1f (3 box passes, variance matched): 1-D max error %.2f%% (rows) %.2f%% (columns) of the peak%s",
             s2s[i] / 2.0, 100 * eh, 100 * ev, "");
        if (s2s[i] <= 16) NOTE("  2-D impulse: max error %.2f%% of the peak (peak %.1f)", 100 * e2, peak);
        if (eh > worst) worst = eh;
        if (ev > worst) worst = ev;
        if (e2 > worst2) worst2 = e2;
    }
    NOTE("box approximation: worst 1-D error %.2f%%, worst 2-D error (sigma <= 8) %.2f%% of the peak",
         100 * worst, 100 * worst2);
    CHECK(worst < 0.07, "worst %.4f", worst);
    CHECK(worst2 < 0.12, "worst 2-D %.4f", worst2);
}

static void blob_image(unsigned char *img, int w, int h, int margin)
{
    int x, y;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            int v = 0;
            if (x >= margin && x < w - margin && y >= margin && y < h - margin) v = (int)(rnd() % 256);
            img[y * w + x] = (unsigned char)v;
        }
}

TEST(gaussian_preserves_image_sum_within_1_per_1000)
{
    static const int s2s[] = { 1, 2, 4, 6, 7, 10, 16, 32, 64 };
    int w = 420, h = 420, i, k;
    unsigned char *img = malloc((size_t)w * h), *out = malloc((size_t)w * h);
    uint16_t *i16 = malloc((size_t)w * h * 2), *o16 = malloc((size_t)w * h * 2);
    double worst8 = 0, worst16 = 0;
    blob_image(img, w, h, 100);
    for (k = 0; k < w * h; k++) i16[k] = (uint16_t)(img[k] * 257);
    for (i = 0; i < 9; i++) {
        double s0 = 0, s1 = 0, t0 = 0, t1 = 0, e8, e16;
        CHECK(pc_gaussian_u8(img, w, h, w, out, w, rq(s2s[i], 2), NULL) == PC_OK, "u8");
        CHECK(pc_gaussian_u16(i16, w, h, w, o16, w, rq(s2s[i], 2), NULL) == PC_OK, "u16");
        for (k = 0; k < w * h; k++) { s0 += img[k]; s1 += out[k]; t0 += i16[k]; t1 += o16[k]; }
        e8 = fabs(s1 - s0) / s0;
        e16 = fabs(t1 - t0) / t0;
        NOTE("sigma %.1f: u8 sum change %.2e, u16 sum change %.2e", s2s[i] / 2.0, e8, e16);
        if (e8 > worst8) worst8 = e8;
        if (e16 > worst16) worst16 = e16;
    }
    CHECK(worst8 < 1e-3 && worst16 < 1e-3, "%g %g", worst8, worst16);
    free(img); free(out); free(i16); free(o16);
}

TEST(gaussian_sigma_half_and_32_work_in_place_and_keep_constants)
{
    int w = 301, h = 97, k, bad = 0;
    unsigned char *img = malloc((size_t)w * h), *cpy = malloc((size_t)w * h);
    unsigned char c[64 * 3];
    memset(img, 77, (size_t)w * h);
    CHECK(pc_gaussian_u8(img, w, h, w, img, w, rq(1, 2), NULL) == PC_OK, "0.5");
    CHECK(pc_gaussian_u8(img, w, h, w, img, w, PC_RI(32), NULL) == PC_OK, "32");
    for (k = 0; k < w * h; k++) bad += img[k] != 77;
    NOTE("constant 77 image after sigma 0.5 and 32 (in place): %d pixels changed", bad);
    CHECK(bad == 0, "%d", bad);
    /* in place equals out of place */
    blob_image(img, w, h, 0);
    CHECK(pc_gaussian_u8(img, w, h, w, cpy, w, PC_RI(32), NULL) == PC_OK, "oop");
    CHECK(pc_gaussian_u8(img, w, h, w, img, w, PC_RI(32), NULL) == PC_OK, "ip");
    CHECK(memcmp(img, cpy, (size_t)w * h) == 0, "in place differs");
    /* tiny images, sigma far larger than the image */
    memset(c, 9, sizeof c);
    c[0] = 200;
    CHECK(pc_gaussian_u8(c, 1, 1, 1, c, 1, PC_RI(32), NULL) == PC_OK && c[0] == 200, "1x1 %d", c[0]);
    CHECK(pc_gaussian_u8(c, 3, 2, 64, c, 64, PC_RI(32), NULL) == PC_OK, "3x2");
    CHECK(pc_gaussian_u8(c, 3, 2, 64, c, 64, rq(1, 2), NULL) == PC_OK, "3x2");
    free(img); free(cpy);
}

/* ---- gradient ----------------------------------------------------------- */
TEST(sobel_on_linear_ramp_gives_8a_8b)
{
    int w = 24, h = 20, x, y, bad = 0, a = 3, b = 2;
    unsigned char img[24 * 20];
    int16_t gx[24 * 20], gy[24 * 20];
    uint16_t mag[24 * 20];
    int expect = (int)floor(sqrt(64.0 * (a * a + b * b)) + 0.5);
    for (y = 0; y < h; y++) for (x = 0; x < w; x++) img[y * w + x] = (unsigned char)(10 + a * x + b * y);
    CHECK(pc_gradient(img, w, h, w, gx, gy, mag, w) == PC_OK, "status");
    for (y = 1; y < h - 1; y++)
        for (x = 1; x < w - 1; x++)
            if (gx[y * w + x] != 8 * a || gy[y * w + x] != 8 * b || mag[y * w + x] != expect) bad++;
    NOTE("I = 10 + 3x + 2y: interior gx %d (8a = %d), gy %d (8b = %d), mag %d (round(8 sqrt(13)) = %d), %d bad",
         gx[5 * w + 5], 8 * a, gy[5 * w + 5], 8 * b, mag[5 * w + 5], expect, bad);
    CHECK(bad == 0, "%d", bad);
    /* clamp-to-edge: at the left border the difference spans one pixel */
    NOTE("border x=0: gx %d (clamped: 4a = %d)", gx[5 * w], 4 * a);
    CHECK(gx[5 * w] == 4 * a, "%d", gx[5 * w]);
    /* ideal unit step x 255 gives 4 * 255, diagonal maximum 1443 */
    {
        unsigned char s[9] = { 0, 0, 255, 0, 0, 255, 0, 0, 255 };
        unsigned char d[9] = { 0, 0, 0, 0, 0, 255, 0, 255, 255 };
        unsigned char q[9] = { 0, 0, 255, 0, 0, 255, 255, 255, 255 };
        uint16_t m1[9], m2[9], m3[9];
        pc_gradient(s, 3, 3, 3, NULL, NULL, m1, 3);
        pc_gradient(d, 3, 3, 3, NULL, NULL, m2, 3);
        pc_gradient(q, 3, 3, 3, NULL, NULL, m3, 3);
        NOTE("step 255: mag %d (expect 1020); corner mag %d", m1[4], m3[4]);
        CHECK(m1[4] == 1020, "%d", m1[4]);
        (void)m2;
    }
}

TEST(gradient_magnitude_is_rounded_sqrt_everywhere)
{
    int w = 200, h = 150, k, bad = 0;
    unsigned char *img = malloc((size_t)w * h);
    int16_t *gx = malloc((size_t)w * h * 2), *gy = malloc((size_t)w * h * 2);
    uint16_t *mag = malloc((size_t)w * h * 2);
    int maxm = 0;
    for (k = 0; k < w * h; k++) img[k] = (unsigned char)((rnd() & 1) ? 255 : 0);
    CHECK(pc_gradient(img, w, h, w, gx, gy, mag, w) == PC_OK, "status");
    for (k = 0; k < w * h; k++) {
        double e = sqrt((double)gx[k] * gx[k] + (double)gy[k] * gy[k]);
        if (mag[k] != (int)floor(e + 0.5)) bad++;
        if (mag[k] > maxm) maxm = mag[k];
    }
    NOTE("random binary image: %d of %d magnitudes differ from round(sqrt), largest %d", bad, w * h, maxm);
    CHECK(bad == 0 && maxm <= 1443, "%d %d", bad, maxm);
    free(img); free(gx); free(gy); free(mag);
}

TEST(gradient_blurred_equals_blurred_magnitude)
{
    int w = 120, h = 90, k, bad = 0;
    unsigned char *img = malloc((size_t)w * h);
    uint16_t *a = malloc((size_t)w * h * 2), *b = malloc((size_t)w * h * 2);
    blob_image(img, w, h, 20);
    CHECK(pc_gradient_blurred(img, w, h, w, PC_RI(2), a, w, NULL) == PC_OK, "status");
    pc_gradient(img, w, h, w, NULL, NULL, b, w);
    pc_gaussian_u16(b, w, h, w, b, w, PC_RI(2), NULL);
    for (k = 0; k < w * h; k++) bad += a[k] != b[k];
    NOTE("I_gg vs gaussian(|grad|): %d differ", bad);
    CHECK(bad == 0, "%d", bad);
    free(img); free(a); free(b);
}

/* ---- canny -------------------------------------------------------------- */
/* 4-connected flood over non-edge pixels from (sx, sy); returns 1 if it
   reaches the image border (the edge chain is open). */
static int flood_escapes(const unsigned char *e, int w, int h, int sx, int sy, int *filled)
{
    unsigned char *seen = calloc((size_t)w * h, 1);
    int *st = malloc(sizeof(int) * (size_t)w * h * 4 + 4), sp = 0, esc = 0, n = 0;
    if (e[sy * w + sx]) { free(seen); free(st); *filled = 0; return 0; }
    st[sp++] = sy * w + sx;
    seen[sy * w + sx] = 1;
    while (sp) {
        int p = st[--sp], x = p % w, y = p / w, d;
        static const int dx[4] = { 1, -1, 0, 0 }, dy[4] = { 0, 0, 1, -1 };
        n++;
        if (x == 0 || y == 0 || x == w - 1 || y == h - 1) esc = 1;
        for (d = 0; d < 4; d++) {
            int nx = x + dx[d], ny = y + dy[d];
            if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
            if (seen[ny * w + nx] || e[ny * w + nx]) continue;
            seen[ny * w + nx] = 1;
            st[sp++] = ny * w + nx;
        }
    }
    free(seen); free(st);
    *filled = n;
    return esc;
}

typedef double (*bdist_fn)(const void *shape, double x, double y);
static double disk_bd(const void *s, double x, double y)
{ const disk_t *d = (const disk_t *)s; return fabs(hypot(x - d->cx, y - d->cy) - d->r); }
static double rect_bd(const void *s, double x, double y) { return rect_bdist((const rect_t *)s, x, y); }

/* Runs Canny (u8, and u16 of the same image x 257) on one shape and checks
   completeness (every boundary pixel near an edge), precision (no edge far
   from the boundary) and closure. Returns failures. */
static int canny_shape(const char *name, inside_fn in, bdist_fn bd, const void *shape, int w, int h,
                       double sx, double sy, double *worst_miss, double *worst_far)
{
    unsigned char *img = malloc((size_t)w * h), *e = malloc((size_t)w * h);
    uint16_t *i16 = malloc((size_t)w * h * 2);
    pc_canny_params p;
    int pass, fails = 0, k;
    memset(&p, 0, sizeof p);
    p.sigma = PC_RI(1);
    p.relative = 1;
    draw(img, w, h, in, shape, 40, 220);
    for (k = 0; k < w * h; k++) i16[k] = (uint16_t)(img[k] * 257);
    for (pass = 0; pass < 2; pass++) {
        int x, y, nb = 0, ne = 0, filled, esc;
        double miss = 0, far = 0;
        pc_status s = pass == 0 ? pc_canny_u8(img, w, h, w, &p, e, w, NULL)
                                : pc_canny_u16(i16, w, h, w, &p, e, w, NULL);
        CHECK(s == PC_OK, "status %d", s);
        for (y = 0; y < h; y++)
            for (x = 0; x < w; x++) {
                if (e[y * w + x] != 0 && e[y * w + x] != 255) fails++;
                if (e[y * w + x]) {
                    double d = bd(shape, x, y);
                    ne++;
                    if (d > far) far = d;
                }
                if (bd(shape, x, y) <= 0.5) { /* a true boundary pixel */
                    double best = 1e9;
                    int dx, dy;
                    nb++;
                    for (dy = -2; dy <= 2; dy++)
                        for (dx = -2; dx <= 2; dx++) {
                            int xx = x + dx, yy = y + dy;
                            if (xx < 0 || yy < 0 || xx >= w || yy >= h || !e[yy * w + xx]) continue;
                            if (hypot(dx, dy) < best) best = hypot(dx, dy);
                        }
                    if (best > miss) miss = best;
                }
            }
        esc = flood_escapes(e, w, h, (int)floor(sx + 0.5), (int)floor(sy + 0.5), &filled);
        NOTE("%s %s: %d boundary px, %d edge px; boundary->edge max %.2f px, edge->boundary max %.2f px, %s (inside fill %d px)",
             name, pass ? "u16" : "u8", nb, ne, miss, far, esc ? "OPEN" : "closed", filled);
        if (miss > 1.0 || far > 1.5 || esc || filled == 0) fails++;
        if (miss > *worst_miss) *worst_miss = miss;
        if (far > *worst_far) *worst_far = far;
    }
    { /* u16 with the u8 values (the 32-bit magnitude path), no smoothing
         (whose rounding differs by type): the same edges as u8 */
        unsigned char *e8 = malloc((size_t)w * h);
        int diff = 0;
        pc_canny_params p0 = p;
        p0.sigma = 0;
        for (k = 0; k < w * h; k++) i16[k] = img[k];
        pc_canny_u8(img, w, h, w, &p0, e8, w, NULL);
        CHECK(pc_canny_u16(i16, w, h, w, &p0, e, w, NULL) == PC_OK, "u16");
        for (k = 0; k < w * h; k++) diff += e[k] != e8[k];
        if (diff) { fails++; NOTE("%s: u16 of the same values differs from u8 in %d px", name, diff); }
        free(e8);
    }
    free(img); free(e); free(i16);
    return fails;
}

TEST(canny_antialiased_disks_edges_near_boundary_and_closed)
{
    static const double rads[] = { 6.3, 11.7, 24.2, 47.5 };
    int i, fails = 0;
    double wm = 0, wf = 0;
    for (i = 0; i < 4; i++) {
        disk_t d;
        int n = (int)(2 * rads[i] + 24);
        char name[32];
        d.cx = n / 2.0 + 0.37; d.cy = n / 2.0 - 0.21; d.r = rads[i];
        snprintf(name, sizeof name, "disk r=%.1f", rads[i]);
        fails += canny_shape(name, in_disk_v, disk_bd, &d, n, n, d.cx, d.cy, &wm, &wf);
    }
    NOTE("disks: worst boundary->edge %.2f px, worst edge->boundary %.2f px", wm, wf);
    CHECK(fails == 0, "%d shape checks failed", fails);
}

TEST(canny_rotated_rectangles_edges_near_boundary_and_closed)
{
    static const double angs[] = { 0, 7, 17, 30, 45, 62, 81 };
    int i, fails = 0;
    double wm = 0, wf = 0;
    for (i = 0; i < 7; i++) {
        rect_t r;
        char name[32];
        r.cx = 60.3; r.cy = 55.6; r.a = 38; r.b = 21; r.ang = angs[i] * M_PI / 180;
        snprintf(name, sizeof name, "rect %g deg", angs[i]);
        fails += canny_shape(name, in_rect_v, rect_bd, &r, 121, 112, r.cx, r.cy, &wm, &wf);
    }
    NOTE("rectangles: worst boundary->edge %.2f px, worst edge->boundary %.2f px", wm, wf);
    CHECK(fails == 0, "%d shape checks failed", fails);
}

TEST(canny_absolute_thresholds_and_flat_image)
{
    int w = 64, h = 64, k, n = 0;
    unsigned char img[64 * 64], e[64 * 64];
    pc_canny_params p;
    disk_t d = { 32.2, 31.7, 20 };
    memset(&p, 0, sizeof p);
    memset(img, 128, sizeof img);
    p.relative = 1;
    CHECK(pc_canny_u8(img, w, h, w, &p, e, w, NULL) == PC_OK, "flat");
    for (k = 0; k < w * h; k++) n += e[k] != 0;
    CHECK(n == 0, "flat image has %d edges", n);
    draw(img, w, h, in_disk_v, &d, 40, 220);
    p.relative = 0; p.low = PC_RI(100); p.high = PC_RI(300);
    CHECK(pc_canny_u8(img, w, h, w, &p, e, w, NULL) == PC_OK, "abs");
    for (k = n = 0; k < w * h; k++) n += e[k] != 0;
    NOTE("absolute 100/300 on a disk r=20 (contrast 180): %d edge px (circumference %.0f)", n, 2 * M_PI * 20);
    CHECK(n > 100 && n < 200, "%d", n);
    p.low = PC_RI(2000); p.high = PC_RI(3000);
    CHECK(pc_canny_u8(img, w, h, w, &p, e, w, NULL) == PC_OK, "abs high");
    for (k = n = 0; k < w * h; k++) n += e[k] != 0;
    CHECK(n == 0, "thresholds above the largest magnitude still give %d edges", n);
}

/* ---- harris ------------------------------------------------------------- */
TEST(harris_response_matches_direct_formula)
{
    int w = 40, h = 30, x, y, bad = 0;
    unsigned char img[40 * 30];
    int64_t resp[40 * 30];
    for (x = 0; x < w * h; x++) img[x] = (unsigned char)rnd();
    CHECK(pc_harris_response(img, w, h, w, resp, w, 0) == PC_OK, "status");
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            int64_t sxx = 0, sxy = 0, syy = 0, tr, r;
            int dx, dy;
            for (dy = -1; dy <= 1; dy++)
                for (dx = -1; dx <= 1; dx++) {
                    int cx = x + dx < 0 ? 0 : x + dx >= w ? w - 1 : x + dx;
                    int cy = y + dy < 0 ? 0 : y + dy >= h ? h - 1 : y + dy, i, j;
                    int64_t gx = 0, gy = 0;
                    static const int k3[3] = { 1, 2, 1 };
                    for (j = -1; j <= 1; j++)
                        for (i = -1; i <= 1; i++) {
                            int px = cx + i < 0 ? 0 : cx + i >= w ? w - 1 : cx + i;
                            int py = cy + j < 0 ? 0 : cy + j >= h ? h - 1 : cy + j;
                            gx += i * k3[j + 1] * img[py * w + px];
                            gy += j * k3[i + 1] * img[py * w + px];
                        }
                    sxx += gx * gx; sxy += gx * gy; syy += gy * gy;
                }
            tr = sxx + syy;
            r = sxx * syy - sxy * sxy - (41 * tr * tr) / 1024;
            if (resp[y * w + x] != r) bad++;
        }
    NOTE("random image: %d of %d responses differ from the direct formula", bad, w * h);
    CHECK(bad == 0, "%d", bad);
}

TEST(harris_rotated_square_four_corners_none_on_edges)
{
    int w = 120, h = 120, n = 0, i, j, fails = 0;
    unsigned char img[120 * 120];
    rect_t r = { 60.4, 59.7, 30, 30, 0 };
    pc_corner c[64];
    pc_harris_params hp;
    double angs[3] = { 20, 33, 45 }, px[4], py[4];
    memset(&hp, 0, sizeof hp);
    hp.threshold_ratio = rq(1, 10);
    for (j = 0; j < 3; j++) {
        double worst = 0, far = 0;
        r.ang = angs[j] * M_PI / 180;
        draw(img, w, h, in_rect_v, &r, 40, 220);
        rect_corners(&r, px, py);
        CHECK(pc_harris(img, w, h, w, NULL, 0, &hp, c, 64, &n, NULL) == PC_OK, "status");
        for (i = 0; i < 4; i++) {
            double best = 1e9;
            int k;
            for (k = 0; k < n; k++) {
                double d = hypot(rl(c[k].x) - px[i], rl(c[k].y) - py[i]);
                if (d < best) best = d;
            }
            if (best > worst) worst = best;
        }
        for (i = 0; i < n; i++) {
            double best = 1e9;
            int k;
            for (k = 0; k < 4; k++) {
                double d = hypot(rl(c[i].x) - px[k], rl(c[i].y) - py[k]);
                if (d < best) best = d;
            }
            if (best > far) far = best;
        }
        NOTE("square at %g deg: %d corners; true corner -> found max %.2f px; found -> true corner max %.2f px",
             angs[j], n, worst, far);
        if (worst > 1.5 || far > 1.5 || n != 4) fails++;
    }
    CHECK(fails == 0, "%d squares failed", fails);
}

typedef struct { double ax, ay, bx, by, cx, cy, half; } vshape_t;
static int in_v(const void *s, double x, double y)
{
    const vshape_t *v = (const vshape_t *)s;
    return seg_dist(x, y, v->ax, v->ay, v->bx, v->by) <= v->half ||
           seg_dist(x, y, v->ax, v->ay, v->cx, v->cy) <= v->half;
}

TEST(harris_finds_apex_of_narrow_20_degree_dart)
{
    int w = 140, h = 100, n = 0, k;
    unsigned char img[140 * 100];
    vshape_t v;
    pc_corner c[32];
    pc_harris_params hp;
    double best = 1e9, len = 100, a1 = -10 * M_PI / 180, a2 = 10 * M_PI / 180;
    v.ax = 20.3; v.ay = 50.2; v.half = 1.5;
    v.bx = v.ax + len * cos(a1); v.by = v.ay + len * sin(a1);
    v.cx = v.ax + len * cos(a2); v.cy = v.ay + len * sin(a2);
    draw(img, w, h, in_v, &v, 30, 230);
    memset(&hp, 0, sizeof hp);
    hp.threshold_ratio = rq(1, 10);
    CHECK(pc_harris(img, w, h, w, NULL, 0, &hp, c, 32, &n, NULL) == PC_OK, "status");
    for (k = 0; k < n; k++) {
        double d = hypot(rl(c[k].x) - v.ax, rl(c[k].y) - v.ay);
        if (d < best) best = d;
    }
    NOTE("20 degree dart of 3 px strokes, apex (%.1f, %.1f): %d corners, nearest %.2f px from the apex",
         v.ax, v.ay, n, best);
    CHECK(best <= 1.5, "%.2f", best);
}

TEST(harris_mask_limits_corners)
{
    int w = 100, h = 100, n = 0, k, bad = 0;
    unsigned char img[100 * 100], mask[100 * 100];
    rect_t r = { 50.2, 49.6, 25, 25, 0.3 };
    pc_corner c[16];
    draw(img, w, h, in_rect_v, &r, 40, 220);
    for (k = 0; k < w * h; k++) mask[k] = (unsigned char)((k % w) < 50);
    CHECK(pc_harris(img, w, h, w, mask, w, NULL, c, 16, &n, NULL) == PC_OK, "status");
    for (k = 0; k < n; k++) bad += rl(c[k].x) >= 50.5;
    for (k = 1; k < n; k++) bad += c[k].response > c[k - 1].response;
    NOTE("mask on the left half: %d corners, %d outside or out of order", n, bad);
    CHECK(n >= 2 && bad == 0, "%d %d", n, bad);
}

/* ---- hough -------------------------------------------------------------- */
TEST(hough_two_lines_15_degrees_apart)
{
    int w = 300, h = 240, x, y, n = 0, i, k;
    unsigned char *e = calloc((size_t)w * h, 1);
    double th[2] = { 37.3 * M_PI / 180, 52.3 * M_PI / 180 }, rho[2] = { 150.4, 170.8 };
    pc_line ln[8];
    pc_hough_params hp;
    double wt = 0, wr = 0;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++)
            for (i = 0; i < 2; i++)
                if (fabs(x * cos(th[i]) + y * sin(th[i]) - rho[i]) <= 0.5) e[y * w + x] = 255;
    memset(&hp, 0, sizeof hp);
    CHECK(pc_hough_lines(e, w, h, w, NULL, 0, &hp, ln, 8, &n, NULL) == PC_OK, "status");
    CHECK(n >= 2, "%d lines", n);
    for (i = 0; i < 2 && n >= 2; i++) {
        double bt = 1e9, br = 0;
        for (k = 0; k < 2; k++) {
            double dt = fabs(rl(ln[k].theta) - th[i]) * 180 / M_PI;
            if (dt < bt) { bt = dt; br = fabs(rl(ln[k].rho) - rho[i]); }
        }
        NOTE("line theta %.1f deg rho %.1f: found within %.3f deg, %.3f px (votes %d, %d)",
             th[i] * 180 / M_PI, rho[i], bt, br, ln[0].votes, ln[1].votes);
        if (bt > wt) wt = bt;
        if (br > wr) wr = br;
    }
    CHECK(wt <= 0.5 && wr <= 1.0, "%.3f deg %.3f px", wt, wr);
    for (k = 1; k < n; k++) CHECK(ln[k].votes <= ln[k - 1].votes, "order");
    free(e);
}

TEST(hough_line_near_theta_zero_wraps)
{
    int w = 100, h = 100, y, n = 0;
    unsigned char e[100 * 100];
    pc_line ln[4];
    memset(e, 0, sizeof e);
    for (y = 0; y < h; y++) e[y * w + 40] = 1;
    CHECK(pc_hough_lines(e, w, h, w, NULL, 0, NULL, ln, 4, &n, NULL) == PC_OK, "status");
    NOTE("vertical line x = 40: %d lines, first theta %.4f rad rho %.3f votes %d", n,
         n ? rl(ln[0].theta) : -1.0, n ? rl(ln[0].rho) : -1.0, n ? ln[0].votes : 0);
    CHECK(n >= 1 && ln[0].votes == 100, "votes");
    CHECK(n >= 1 && (fabs(rl(ln[0].theta)) < 0.01 || fabs(rl(ln[0].theta) - M_PI) < 0.01), "theta");
    CHECK(n >= 1 && fabs(fabs(rl(ln[0].rho)) - 40) < 0.5, "rho");
}

/* ---- nearest edge ------------------------------------------------------- */
TEST(nearest_edge_matches_brute_force)
{
    int trial, bad = 0, nedge = 0, nnone = 0;
    for (trial = 0; trial < 400; trial++) {
        int w = 5 + (int)(rnd() % 60), h = 5 + (int)(rnd() % 60), stride = w + (int)(rnd() % 4);
        int dens = 1 + (int)(rnd() % 200), k, cx, cy, radius = (int)(rnd() % 30), ex = -1, ey = -1;
        int bx = -1, by = -1, best = -1, x, y;
        unsigned char *e = malloc((size_t)stride * h);
        pc_status s;
        for (k = 0; k < stride * h; k++) e[k] = (unsigned char)(rnd() % 1000 < (unsigned)dens ? 1 + rnd() % 255 : 0);
        cx = (int)(rnd() % (unsigned)w); cy = (int)(rnd() % (unsigned)h);
        for (y = 0; y < h; y++)
            for (x = 0; x < w; x++) {
                int d = (x - cx) * (x - cx) + (y - cy) * (y - cy);
                if (!e[y * stride + x] || d > radius * radius) continue;
                if (best < 0 || d < best) { best = d; bx = x; by = y; }
            }
        s = pc_nearest_edge(e, w, h, stride, pc_point_make(PC_RI(cx) + rq(1, 5), PC_RI(cy) - rq(1, 5)), radius, &ex, &ey);
        if (best < 0) { nnone++; if (s != PC_ERR_NO_EDGE) bad++; }
        else { nedge++; if (s != PC_OK || ex != bx || ey != by) bad++; }
        free(e);
    }
    NOTE("400 random maps: %d found, %d without an edge in range, %d disagree with brute force", nedge, nnone, bad);
    CHECK(bad == 0, "%d", bad);
}

/* ---- bad input ---------------------------------------------------------- */
TEST(bad_input_returns_named_status)
{
    unsigned char b[64], e[64];
    uint16_t b16[64];
    int16_t g[64];
    int32_t taps[64];
    int64_t resp[64];
    int r, n, fails = 0;
    pc_image img = { 4, 4, 4, 1, b };
    pc_canny_params cp;
    pc_harris_params hp;
    pc_hough_params hq;
    pc_corner cs[4];
    pc_line ls[4];
    pc_real nan_ = 0;
#ifndef PANELCUT_FIXED
    nan_ = (pc_real)NAN;
#endif
    memset(b, 0, sizeof b); memset(b16, 0, sizeof b16);
    memset(&cp, 0, sizeof cp); memset(&hp, 0, sizeof hp); memset(&hq, 0, sizeof hq);
#define EXPECT(call, st) do { pc_status s_ = (call); if (s_ != (st)) { fails++; \
        printf("    %s -> %d, expected %s\n", #call, s_, #st); } } while (0)
    /* grey */
    EXPECT(pc_grey(NULL, e, 4), PC_ERR_ARG);
    EXPECT(pc_grey(&img, NULL, 4), PC_ERR_ARG);
    EXPECT(pc_grey(&img, e, 3), PC_ERR_SIZE);
    img.channels = 0; EXPECT(pc_grey(&img, e, 4), PC_ERR_ARG);
    img.channels = 5; EXPECT(pc_grey(&img, e, 4), PC_ERR_ARG);
    img.channels = 2; EXPECT(pc_grey(&img, e, 4), PC_ERR_SIZE); /* stride 4 < 2 * 4 */
    img.channels = 1; img.width = 0; EXPECT(pc_grey(&img, e, 4), PC_ERR_SIZE);
    img.width = -3; EXPECT(pc_grey(&img, e, 4), PC_ERR_SIZE);
    img.width = 4; img.height = PC_MAX_SIDE + 1; EXPECT(pc_grey(&img, e, 4), PC_ERR_SIZE);
    img.height = 4; img.data = NULL; EXPECT(pc_grey(&img, e, 4), PC_ERR_ARG);
    /* gaussian */
    EXPECT(pc_gaussian_u8(NULL, 4, 4, 4, e, 4, PC_RI(1), NULL), PC_ERR_ARG);
    EXPECT(pc_gaussian_u8(b, 4, 4, 4, NULL, 4, PC_RI(1), NULL), PC_ERR_ARG);
    EXPECT(pc_gaussian_u8(b, 0, 4, 4, e, 4, PC_RI(1), NULL), PC_ERR_SIZE);
    EXPECT(pc_gaussian_u8(b, 4, -1, 4, e, 4, PC_RI(1), NULL), PC_ERR_SIZE);
    EXPECT(pc_gaussian_u8(b, 4, 4, 3, e, 4, PC_RI(1), NULL), PC_ERR_SIZE);
    EXPECT(pc_gaussian_u8(b, 4, 4, 4, e, 2, PC_RI(1), NULL), PC_ERR_SIZE);
    EXPECT(pc_gaussian_u8(b, 40000, 4, 40000, e, 40000, PC_RI(1), NULL), PC_ERR_SIZE);
    EXPECT(pc_gaussian_u8(b, 4, 4, 4, e, 4, 0, NULL), PC_ERR_RANGE);
    EXPECT(pc_gaussian_u8(b, 4, 4, 4, e, 4, PC_RI(-1), NULL), PC_ERR_RANGE);
    EXPECT(pc_gaussian_u8(b, 4, 4, 4, e, 4, rq(49, 100), NULL), PC_ERR_RANGE);
    EXPECT(pc_gaussian_u8(b, 4, 4, 4, e, 4, PC_RI(33), NULL), PC_ERR_RANGE);
    EXPECT(pc_gaussian_u16(b16, 4, 4, 4, b16, 4, rq(3201, 100), NULL), PC_ERR_RANGE);
#ifndef PANELCUT_FIXED
    EXPECT(pc_gaussian_u8(b, 4, 4, 4, e, 4, nan_, NULL), PC_ERR_RANGE);
    EXPECT(pc_gaussian_taps(nan_, taps, 64, &r), PC_ERR_RANGE);
#endif
    EXPECT(pc_gaussian_u16(NULL, 4, 4, 4, b16, 4, PC_RI(1), NULL), PC_ERR_ARG);
    EXPECT(pc_gaussian_u16(b16, 4, 4, 4, b16, 3, PC_RI(1), NULL), PC_ERR_SIZE);
    EXPECT(pc_gaussian_taps(PC_RI(1), NULL, 64, &r), PC_ERR_ARG);
    EXPECT(pc_gaussian_taps(PC_RI(1), taps, 64, NULL), PC_ERR_ARG);
    EXPECT(pc_gaussian_taps(PC_RI(3), taps, 18, &r), PC_ERR_SIZE);
    EXPECT(pc_gaussian_taps(PC_RI(3), taps, 19, &r), PC_OK);
    EXPECT(pc_gaussian_taps(0, taps, 64, &r), PC_ERR_RANGE);
    /* gradient */
    EXPECT(pc_gradient(NULL, 4, 4, 4, g, g, NULL, 4), PC_ERR_ARG);
    EXPECT(pc_gradient(b, 0, 4, 4, g, NULL, NULL, 4), PC_ERR_SIZE);
    EXPECT(pc_gradient(b, 4, 4, 3, g, NULL, NULL, 4), PC_ERR_SIZE);
    EXPECT(pc_gradient(b, 4, 4, 4, g, NULL, NULL, 3), PC_ERR_SIZE);
    EXPECT(pc_gradient(b, 4, PC_MAX_SIDE + 1, 4, g, NULL, NULL, 4), PC_ERR_SIZE);
    EXPECT(pc_gradient_blurred(b, 4, 4, 4, PC_RI(1), NULL, 4, NULL), PC_ERR_ARG);
    EXPECT(pc_gradient_blurred(b, 4, 4, 4, 0, b16, 4, NULL), PC_ERR_RANGE);
    EXPECT(pc_gradient_blurred(b, 4, 4, 4, PC_RI(40), b16, 4, NULL), PC_ERR_RANGE);
    EXPECT(pc_gradient_blurred(b, 4, 4, 4, PC_RI(1), b16, 2, NULL), PC_ERR_SIZE);
    /* canny */
    EXPECT(pc_canny_u8(NULL, 4, 4, 4, &cp, e, 4, NULL), PC_ERR_ARG);
    EXPECT(pc_canny_u8(b, 4, 4, 4, NULL, e, 4, NULL), PC_ERR_ARG);
    EXPECT(pc_canny_u8(b, 4, 4, 4, &cp, NULL, 4, NULL), PC_ERR_ARG);
    EXPECT(pc_canny_u8(b, 4, 0, 4, &cp, e, 4, NULL), PC_ERR_SIZE);
    EXPECT(pc_canny_u8(b, 4, 4, 4, &cp, e, 3, NULL), PC_ERR_SIZE);
    EXPECT(pc_canny_u8(b, 4, 4, 4, &cp, e, 4, NULL), PC_ERR_RANGE); /* absolute, high 0 */
    cp.low = PC_RI(50); cp.high = PC_RI(20);
    EXPECT(pc_canny_u8(b, 4, 4, 4, &cp, e, 4, NULL), PC_ERR_RANGE); /* low > high */
    cp.low = PC_RI(-1); cp.high = PC_RI(20);
    EXPECT(pc_canny_u8(b, 4, 4, 4, &cp, e, 4, NULL), PC_ERR_RANGE);
    cp.low = PC_RI(10);
    EXPECT(pc_canny_u8(b, 4, 4, 4, &cp, e, 4, NULL), PC_OK);
    cp.sigma = PC_RI(-1);
    EXPECT(pc_canny_u8(b, 4, 4, 4, &cp, e, 4, NULL), PC_ERR_RANGE);
    cp.sigma = PC_RI(40);
    EXPECT(pc_canny_u16(b16, 4, 4, 4, &cp, e, 4, NULL), PC_ERR_RANGE);
    cp.sigma = 0; cp.relative = 1; cp.high_percentile = rq(3, 2);
    EXPECT(pc_canny_u8(b, 4, 4, 4, &cp, e, 4, NULL), PC_ERR_RANGE);
    cp.high_percentile = PC_RI(-1);
    EXPECT(pc_canny_u8(b, 4, 4, 4, &cp, e, 4, NULL), PC_ERR_RANGE);
    cp.high_percentile = 0; cp.low_ratio = PC_RI(2);
    EXPECT(pc_canny_u8(b, 4, 4, 4, &cp, e, 4, NULL), PC_ERR_RANGE);
    cp.low_ratio = 0; cp.relative = 2;
    EXPECT(pc_canny_u8(b, 4, 4, 4, &cp, e, 4, NULL), PC_ERR_RANGE);
#ifndef PANELCUT_FIXED
    cp.relative = 1; cp.high_percentile = nan_;
    EXPECT(pc_canny_u8(b, 4, 4, 4, &cp, e, 4, NULL), PC_ERR_RANGE);
    cp.high_percentile = 0; cp.sigma = nan_;
    EXPECT(pc_canny_u8(b, 4, 4, 4, &cp, e, 4, NULL), PC_ERR_RANGE);
#endif
    /* harris */
    EXPECT(pc_harris_response(NULL, 4, 4, 4, resp, 4, 0), PC_ERR_ARG);
    EXPECT(pc_harris_response(b, 4, 4, 4, NULL, 4, 0), PC_ERR_ARG);
    EXPECT(pc_harris_response(b, 4, 4, 4, resp, 3, 0), PC_ERR_SIZE);
    EXPECT(pc_harris_response(b, 4, 4, 4, resp, 4, -5), PC_ERR_RANGE);
    EXPECT(pc_harris_response(b, 4, 4, 4, resp, 4, 1000), PC_ERR_RANGE);
    EXPECT(pc_harris(NULL, 4, 4, 4, NULL, 0, NULL, cs, 4, &n, NULL), PC_ERR_ARG);
    EXPECT(pc_harris(b, 4, 4, 4, NULL, 0, NULL, NULL, 4, &n, NULL), PC_ERR_ARG);
    EXPECT(pc_harris(b, 4, 4, 4, NULL, 0, NULL, cs, 4, NULL, NULL), PC_ERR_ARG);
    EXPECT(pc_harris(b, 4, 4, 4, NULL, 0, NULL, cs, 0, &n, NULL), PC_ERR_SIZE);
    EXPECT(pc_harris(b, -4, 4, 4, NULL, 0, NULL, cs, 4, &n, NULL), PC_ERR_SIZE);
    EXPECT(pc_harris(b, 4, 4, 4, e, 2, NULL, cs, 4, &n, NULL), PC_ERR_SIZE);
    hp.threshold_ratio = rq(3, 2);
    EXPECT(pc_harris(b, 4, 4, 4, NULL, 0, &hp, cs, 4, &n, NULL), PC_ERR_RANGE);
    hp.threshold_ratio = PC_RI(-1);
    EXPECT(pc_harris(b, 4, 4, 4, NULL, 0, &hp, cs, 4, &n, NULL), PC_ERR_RANGE);
    hp.threshold_ratio = 0; hp.nms_radius = -1;
    EXPECT(pc_harris(b, 4, 4, 4, NULL, 0, &hp, cs, 4, &n, NULL), PC_ERR_RANGE);
    hp.nms_radius = 0; hp.sigma = PC_RI(50);
    EXPECT(pc_harris(b, 4, 4, 4, NULL, 0, &hp, cs, 4, &n, NULL), PC_ERR_RANGE);
    hp.sigma = 0; hp.k_num = -1;
    EXPECT(pc_harris(b, 4, 4, 4, NULL, 0, &hp, cs, 4, &n, NULL), PC_ERR_RANGE);
    hp.k_num = 0;
    EXPECT(pc_harris(b, 4, 4, 4, NULL, 0, &hp, cs, 4, &n, NULL), PC_OK);
    CHECK(n == 0, "flat image has %d corners", n);
    /* hough */
    EXPECT(pc_hough_lines(NULL, 4, 4, 4, NULL, 0, NULL, ls, 4, &n, NULL), PC_ERR_ARG);
    EXPECT(pc_hough_lines(b, 4, 4, 4, NULL, 0, NULL, NULL, 4, &n, NULL), PC_ERR_ARG);
    EXPECT(pc_hough_lines(b, 4, 4, 4, NULL, 0, NULL, ls, 4, NULL, NULL), PC_ERR_ARG);
    EXPECT(pc_hough_lines(b, 4, 4, 3, NULL, 0, NULL, ls, 4, &n, NULL), PC_ERR_SIZE);
    EXPECT(pc_hough_lines(b, 0, 4, 4, NULL, 0, NULL, ls, 4, &n, NULL), PC_ERR_SIZE);
    EXPECT(pc_hough_lines(b, 4, 4, 4, e, 1, NULL, ls, 4, &n, NULL), PC_ERR_SIZE);
    EXPECT(pc_hough_lines(b, 4, 4, 4, NULL, 0, NULL, ls, -1, &n, NULL), PC_ERR_SIZE);
    hq.theta_steps = -3;
    EXPECT(pc_hough_lines(b, 4, 4, 4, NULL, 0, &hq, ls, 4, &n, NULL), PC_ERR_RANGE);
    hq.theta_steps = 0; hq.rho_res = PC_RI(-1);
    EXPECT(pc_hough_lines(b, 4, 4, 4, NULL, 0, &hq, ls, 4, &n, NULL), PC_ERR_RANGE);
    hq.rho_res = 0; hq.min_votes = -1;
    EXPECT(pc_hough_lines(b, 4, 4, 4, NULL, 0, &hq, ls, 4, &n, NULL), PC_ERR_RANGE);
    hq.min_votes = 0; hq.nms_rho = -2;
    EXPECT(pc_hough_lines(b, 4, 4, 4, NULL, 0, &hq, ls, 4, &n, NULL), PC_ERR_RANGE);
    hq.nms_rho = 0;
    EXPECT(pc_hough_lines(b, 4, 4, 4, NULL, 0, &hq, ls, 4, &n, NULL), PC_OK);
    CHECK(n == 0, "empty edge map has %d lines", n);
    /* nearest edge */
    memset(e, 0, sizeof e);
    e[5] = 1;
    EXPECT(pc_nearest_edge(NULL, 4, 4, 4, pc_point_make(0, 0), 5, &r, &n), PC_ERR_ARG);
    EXPECT(pc_nearest_edge(e, 4, 4, 4, pc_point_make(0, 0), 5, NULL, &n), PC_ERR_ARG);
    EXPECT(pc_nearest_edge(e, 4, 0, 4, pc_point_make(0, 0), 5, &r, &n), PC_ERR_SIZE);
    EXPECT(pc_nearest_edge(e, 4, 4, 2, pc_point_make(0, 0), 5, &r, &n), PC_ERR_SIZE);
    EXPECT(pc_nearest_edge(e, 4, 4, 4, pc_point_make(0, 0), -1, &r, &n), PC_ERR_RANGE);
    EXPECT(pc_nearest_edge(e, 4, 4, 4, pc_point_make(PC_RI(-1), 0), 5, &r, &n), PC_ERR_OUTSIDE);
    EXPECT(pc_nearest_edge(e, 4, 4, 4, pc_point_make(0, PC_RI(4)), 5, &r, &n), PC_ERR_OUTSIDE);
    EXPECT(pc_nearest_edge(e, 4, 4, 4, pc_point_make(rq(7, 2), 0), 5, &r, &n), PC_ERR_OUTSIDE);
    EXPECT(pc_nearest_edge(e, 4, 4, 4, pc_point_make(rq(-1, 2), rq(-1, 2)), 5, &r, &n), PC_OK);
#ifndef PANELCUT_FIXED
    EXPECT(pc_nearest_edge(e, 4, 4, 4, pc_point_make(nan_, 0), 5, &r, &n), PC_ERR_OUTSIDE);
#endif
    EXPECT(pc_nearest_edge(e, 4, 4, 4, pc_point_make(PC_RI(3), PC_RI(3)), 1, &r, &n), PC_ERR_NO_EDGE);
    (void)nan_;
#undef EXPECT
    NOTE("%d bad-input calls returned the wrong status", fails);
    CHECK(fails == 0, "%d", fails);
}

/* Every call frees what it allocates, on success and when the allocator fails. */
static long live_blocks, alloc_budget;
static void *count_alloc(void *u, size_t n) { (void)u; if (alloc_budget-- <= 0) return NULL; live_blocks++; return malloc(n); }
static void count_free(void *u, void *p) { (void)u; if (p) { live_blocks--; free(p); } }

TEST(temporaries_freed_on_success_and_on_allocation_failure)
{
    pc_allocator al = { count_alloc, count_free, NULL };
    int w = 80, h = 60, budget, bad = 0, n;
    unsigned char img[80 * 60], e[80 * 60];
    uint16_t o16[80 * 60];
    pc_canny_params cp;
    pc_harris_params hp;
    pc_corner cs[8];
    pc_line ls[8];
    disk_t d = { 40, 30, 20 };
    draw(img, w, h, in_disk_v, &d, 40, 220);
    memset(&cp, 0, sizeof cp); cp.sigma = PC_RI(5); cp.relative = 1;
    memset(&hp, 0, sizeof hp); hp.sigma = PC_RI(1);
    for (budget = 0; budget < 12; budget++) {
        pc_status s;
        alloc_budget = budget; s = pc_canny_u8(img, w, h, w, &cp, e, w, &al);
        bad += live_blocks != 0 || (s != PC_OK && s != PC_ERR_NOMEM);
        alloc_budget = budget; s = pc_gradient_blurred(img, w, h, w, PC_RI(4), o16, w, &al);
        bad += live_blocks != 0 || (s != PC_OK && s != PC_ERR_NOMEM);
        alloc_budget = budget; s = pc_harris(img, w, h, w, NULL, 0, &hp, cs, 8, &n, &al);
        bad += live_blocks != 0 || (s != PC_OK && s != PC_ERR_NOMEM);
        alloc_budget = budget; s = pc_hough_lines(e, w, h, w, NULL, 0, NULL, ls, 8, &n, &al);
        bad += live_blocks != 0 || (s != PC_OK && s != PC_ERR_NOMEM);
    }
    NOTE("allocation budgets 0..11 over canny/I_gg/harris/hough: %d leaks or wrong statuses", bad);
    CHECK(bad == 0, "%d", bad);
}

/* Temporaries are freed in stack order, so a pc_block_allocator block is
   empty after every call, whether it succeeded or ran out of room. */
TEST(block_allocator_empty_after_each_call_in_any_block_size)
{
    static unsigned char block[1 << 20];
    int w = 80, h = 60, n, size, bad = 0, ok = 0, k;
    unsigned char img[80 * 60], e[80 * 60];
    uint16_t o16[80 * 60];
    pc_canny_params cp;
    pc_harris_params hp;
    pc_corner cs[8];
    pc_line ls[8];
    disk_t d = { 40, 30, 20 };
    draw(img, w, h, in_disk_v, &d, 40, 220);
    memset(&hp, 0, sizeof hp); hp.sigma = PC_RI(2);
    for (size = 0; size <= 200000; size += 1531) {
        for (k = 0; k < 6; k++) {
            pc_block_allocator b;
            pc_allocator al = pc_block_allocator_init(&b, block, (size_t)size);
            pc_status s = PC_OK;
            memset(&cp, 0, sizeof cp); cp.relative = 1; cp.sigma = k == 1 ? PC_RI(6) : PC_RI(1);
            if (k <= 1) s = pc_canny_u8(img, w, h, w, &cp, e, w, &al);
            if (k == 2) s = pc_canny_u16(o16, w, h, w, &cp, e, w, &al);
            if (k == 3) s = pc_gradient_blurred(img, w, h, w, k == 3 ? PC_RI(9) : PC_RI(2), o16, w, &al);
            if (k == 4) s = pc_harris(img, w, h, w, NULL, 0, &hp, cs, 8, &n, &al);
            if (k == 5) s = pc_hough_lines(e, w, h, w, NULL, 0, NULL, ls, 8, &n, &al);
            if (b.used != 0 || (s != PC_OK && s != PC_ERR_NOMEM)) bad++;
            ok += s == PC_OK;
        }
    }
    NOTE("block sizes 0..200000: %d calls succeeded, %d left the block in use or gave a wrong status", ok, bad);
    CHECK(bad == 0 && ok > 0, "%d %d", bad, ok);
}

int main(void)
{
    RUN(grey_1_channel_is_a_copy);
    RUN(grey_2_channels_ignores_alpha);
    RUN(grey_3_channels_bt601_rounded);
    RUN(grey_4_channels_bt601_rounded_alpha_ignored);
    RUN(gaussian_taps_sum_to_2_pow_14_and_match_sampled_gaussian);
    RUN(gaussian_exact_impulse_matches_sampled_gaussian);
    RUN(gaussian_box_impulse_matches_gaussian);
    RUN(gaussian_preserves_image_sum_within_1_per_1000);
    RUN(gaussian_sigma_half_and_32_work_in_place_and_keep_constants);
    RUN(sobel_on_linear_ramp_gives_8a_8b);
    RUN(gradient_magnitude_is_rounded_sqrt_everywhere);
    RUN(gradient_blurred_equals_blurred_magnitude);
    RUN(canny_antialiased_disks_edges_near_boundary_and_closed);
    RUN(canny_rotated_rectangles_edges_near_boundary_and_closed);
    RUN(canny_absolute_thresholds_and_flat_image);
    RUN(harris_response_matches_direct_formula);
    RUN(harris_rotated_square_four_corners_none_on_edges);
    RUN(harris_finds_apex_of_narrow_20_degree_dart);
    RUN(harris_mask_limits_corners);
    RUN(hough_two_lines_15_degrees_apart);
    RUN(hough_line_near_theta_zero_wraps);
    RUN(nearest_edge_matches_brute_force);
    RUN(bad_input_returns_named_status);
    RUN(temporaries_freed_on_success_and_on_allocation_failure);
    RUN(block_allocator_empty_after_each_call_in_any_block_size);
    return TEST_SUMMARY();
}
