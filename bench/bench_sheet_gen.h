/* bench_sheet_gen.h - the synthetic pattern sheet of the kernel benches
   (bench_kernels.c, bench_opencv.cpp): light noisy paper, dark anti-aliased
   polylines (panel outlines), curves and text-like strokes. Valid C99 and
   C++; the RNG state rs carries over between calls (set it to repeat). */
#ifndef BENCH_SHEET_GEN_H
#define BENCH_SHEET_GEN_H
#include <math.h>
#include <stdint.h>
#include <stddef.h>

static int bench_imax(int a, int b) { return a > b ? a : b; }
static int bench_imin(int a, int b) { return a < b ? a : b; }
static uint32_t rs = 2024u;
static uint32_t rnd(void) { rs ^= rs << 13; rs ^= rs >> 17; rs ^= rs << 5; return rs; }
static double frand(void) { return (rnd() & 0xffffff) / (double)0x1000000; }

/* Darkens pixels near segment (ax,ay)-(bx,by), half width hw, anti-aliased.
   Only the pixels that can be within hw + 0.5 of it are visited: along the
   major axis, |minor - centre(major)| <= 2 (hw + 0.5) + 2 (the whole
   bounding box is too slow at 7000x10000; the values are the same). */
static void seg(unsigned char *img, int w, int h, double ax, double ay, double bx, double by, double hw, int ink)
{
    int x0 = (int)floor(fmin(ax, bx) - hw - 2), x1 = (int)ceil(fmax(ax, bx) + hw + 2);
    int y0 = (int)floor(fmin(ay, by) - hw - 2), y1 = (int)ceil(fmax(ay, by) + hw + 2);
    double vx = bx - ax, vy = by - ay, l2 = vx * vx + vy * vy + 1e-12, band = 2 * (hw + 0.5) + 2;
    int rows = fabs(vy) >= fabs(vx); /* walk rows, x window around the centre line */
    if (x0 < 0) x0 = 0;
    if (y0 < 0) y0 = 0;
    if (x1 > w - 1) x1 = w - 1;
    if (y1 > h - 1) y1 = h - 1;
    for (int y = y0; y <= y1; y++) {
        int xa = x0, xb = x1;
        if (rows) {
            double t = fabs(vy) > 1e-9 ? (y - ay) / vy : 0;
            t = t < 0 ? 0 : t > 1 ? 1 : t;
            double xc = ax + t * vx;
            xa = bench_imax(x0, (int)floor(xc - band));
            xb = bench_imin(x1, (int)ceil(xc + band));
        }
        for (int x = xa; x <= xb; x++) {
            if (!rows) { /* columns are the major axis: skip rows far from the line */
                double t = fabs(vx) > 1e-9 ? (x - ax) / vx : 0;
                t = t < 0 ? 0 : t > 1 ? 1 : t;
                if (fabs(y - (ay + t * vy)) > band) continue;
            }
            double t = ((x - ax) * vx + (y - ay) * vy) / l2, d, cov;
            unsigned char *p = img + (size_t)y * w + x;
            if (t < 0) t = 0;
            if (t > 1) t = 1;
            d = hypot(x - ax - t * vx, y - ay - t * vy);
            cov = hw + 0.5 - d;
            if (cov <= 0) continue;
            if (cov > 1) cov = 1;
            int v = (int)(225 - cov * (225 - ink) + 0.5);
            if (v < *p) *p = (unsigned char)v;
        }
    }
}

static void make_sheet(unsigned char *img, int w, int h)
{
    int i, k, n = (int)((double)w * h / 40000);
    for (size_t j = 0; j < (size_t)w * h; j++) img[j] = (unsigned char)(215 + rnd() % 21);
    for (k = 0; k < n / 4 + 4; k++) { /* polylines (panel outlines) */
        double x = frand() * w, y = frand() * h;
        int m = 3 + (int)(rnd() % 8);
        for (i = 0; i < m; i++) {
            double nx = x + (frand() - 0.5) * w * 0.3, ny = y + (frand() - 0.5) * h * 0.3;
            seg(img, w, h, x, y, nx, ny, 1.0 + frand() * 0.5, 40);
            x = nx; y = ny;
        }
    }
    for (k = 0; k < n / 8 + 2; k++) { /* curves */
        double cx = frand() * w, cy = frand() * h, r = 30 + frand() * w * 0.15, a0 = frand() * 6.28, da = 0.6 + frand() * 4;
        for (i = 0; i < 64; i++) {
            double a = a0 + da * i / 64, b = a0 + da * (i + 1) / 64;
            seg(img, w, h, cx + r * cos(a), cy + 0.7 * r * sin(a), cx + r * cos(b), cy + 0.7 * r * sin(b), 1.0, 50);
        }
    }
    for (k = 0; k < n * 4; k++) { /* text-like blobs: short strokes in a row */
        double x = frand() * w, y = frand() * h;
        for (i = 0; i < 6; i++) {
            double sx = x + i * 7;
            seg(img, w, h, sx, y, sx + (frand() - 0.5) * 4, y + 8, 0.8, 60);
            if (rnd() & 1) seg(img, w, h, sx, y + 4, sx + 4, y + 4, 0.8, 60);
        }
    }
}

#endif
