/* bench_kernels.c - times panelcut's integer image kernels on a synthetic
   pattern sheet (light noisy paper, dark anti-aliased 2-3 px polylines and
   curves, text-like blobs) at 1000x1400 and 3500x5000. One warm-up run, then
   the median of 5 runs (CLOCK_MONOTONIC); prints ms and ns per pixel.
   Build and run: make bench. Usage: bench_kernels [runs] */
#define _POSIX_C_SOURCE 199309L
#include "panelcut.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <time.h>

static uint32_t rs = 2024u;
static uint32_t rnd(void) { rs ^= rs << 13; rs ^= rs >> 17; rs ^= rs << 5; return rs; }
static double frand(void) { return (rnd() & 0xffffff) / (double)0x1000000; }

static double now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

/* darkens pixels near segment (ax,ay)-(bx,by), half width hw, anti-aliased */
static void seg(unsigned char *img, int w, int h, double ax, double ay, double bx, double by, double hw, int ink)
{
    int x0 = (int)floor(fmin(ax, bx) - hw - 2), x1 = (int)ceil(fmax(ax, bx) + hw + 2);
    int y0 = (int)floor(fmin(ay, by) - hw - 2), y1 = (int)ceil(fmax(ay, by) + hw + 2), x, y;
    double vx = bx - ax, vy = by - ay, l2 = vx * vx + vy * vy + 1e-12;
    if (x0 < 0) x0 = 0;
    if (y0 < 0) y0 = 0;
    if (x1 > w - 1) x1 = w - 1;
    if (y1 > h - 1) y1 = h - 1;
    for (y = y0; y <= y1; y++)
        for (x = x0; x <= x1; x++) {
            double t = ((x - ax) * vx + (y - ay) * vy) / l2, d, cov;
            unsigned char *p = img + (size_t)y * w + x;
            int v;
            if (t < 0) t = 0;
            if (t > 1) t = 1;
            d = hypot(x - ax - t * vx, y - ay - t * vy);
            cov = hw + 0.5 - d;
            if (cov <= 0) continue;
            if (cov > 1) cov = 1;
            v = (int)(225 - cov * (225 - ink) + 0.5);
            if (v < *p) *p = (unsigned char)v;
        }
}

static void make_sheet(unsigned char *img, int w, int h)
{
    int i, k, n = (int)((double)w * h / 40000);
    for (i = 0; i < w * h; i++) img[i] = (unsigned char)(215 + rnd() % 21);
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

static int cmpd(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

typedef struct {
    int w, h;
    unsigned char *grey, *rgb, *tmp, *edges;
    uint16_t *u16, *u16b;
    int16_t *gx, *gy;
    int64_t *resp;
    pc_corner *corners;
    pc_line *lines;
} ctx_t;

enum { K_GREY, K_G1, K_G2, K_G3, K_G8, K_G32, K_G16_2, K_G16_8, K_GRAD, K_IGG2, K_IGG8,
       K_CANNY, K_CANNY_IGG, K_HRESP, K_HARRIS, K_HOUGH, K_NEAREST, K_COUNT };
static const char *names[K_COUNT] = {
    "grey (RGB)", "gaussian_u8 s=1", "gaussian_u8 s=2", "gaussian_u8 s=3", "gaussian_u8 s=8 (box)",
    "gaussian_u8 s=32 (box)", "gaussian_u16 s=2", "gaussian_u16 s=8 (box)", "gradient gx,gy,mag",
    "gradient_blurred s=2", "gradient_blurred s=8", "canny_u8 s=1 rel", "canny_u16 on I_gg s=2",
    "harris_response", "harris s=0 top 500", "hough (canny edges)", "nearest_edge x1000 r=25"
};

static int run(ctx_t *c, int k)
{
    int w = c->w, h = c->h, n = 0, i, ex, ey;
    pc_image im = { w, h, 3 * w, 3, c->rgb };
    pc_canny_params cp;
    pc_harris_params hp;
    memset(&cp, 0, sizeof cp);
    memset(&hp, 0, sizeof hp);
    switch (k) {
    case K_GREY: return pc_grey(&im, c->tmp, w);
    case K_G1: return pc_gaussian_u8(c->grey, w, h, w, c->tmp, w, PC_RI(1), NULL);
    case K_G2: return pc_gaussian_u8(c->grey, w, h, w, c->tmp, w, PC_RI(2), NULL);
    case K_G3: return pc_gaussian_u8(c->grey, w, h, w, c->tmp, w, PC_RI(3), NULL);
    case K_G8: return pc_gaussian_u8(c->grey, w, h, w, c->tmp, w, PC_RI(8), NULL);
    case K_G32: return pc_gaussian_u8(c->grey, w, h, w, c->tmp, w, PC_RI(32), NULL);
    case K_G16_2: return pc_gaussian_u16(c->u16, w, h, w, c->u16b, w, PC_RI(2), NULL);
    case K_G16_8: return pc_gaussian_u16(c->u16, w, h, w, c->u16b, w, PC_RI(8), NULL);
    case K_GRAD: return pc_gradient(c->grey, w, h, w, c->gx, c->gy, c->u16b, w);
    case K_IGG2: return pc_gradient_blurred(c->grey, w, h, w, PC_RI(2), c->u16b, w, NULL);
    case K_IGG8: return pc_gradient_blurred(c->grey, w, h, w, PC_RI(8), c->u16b, w, NULL);
    case K_CANNY:
        cp.sigma = PC_RI(1); cp.relative = 1;
        return pc_canny_u8(c->grey, w, h, w, &cp, c->edges, w, NULL);
    case K_CANNY_IGG:
        cp.relative = 1;
        return pc_canny_u16(c->u16, w, h, w, &cp, c->tmp, w, NULL);
    case K_HRESP: return pc_harris_response(c->grey, w, h, w, c->resp, w, 0);
    case K_HARRIS: return pc_harris(c->grey, w, h, w, NULL, 0, &hp, c->corners, 500, &n, NULL);
    case K_HOUGH: return pc_hough_lines(c->edges, w, h, w, NULL, 0, NULL, c->lines, 64, &n, NULL);
    case K_NEAREST:
        for (i = 0; i < 1000; i++) {
            pc_point p = pc_point_make(PC_RI((int)(rnd() % (unsigned)w)), PC_RI((int)(rnd() % (unsigned)h)));
            pc_status s = pc_nearest_edge(c->edges, w, h, w, p, 25, &ex, &ey);
            if (s != PC_OK && s != PC_ERR_NO_EDGE) return s;
        }
        return PC_OK;
    }
    return PC_ERR_ARG;
}

int main(int argc, char **argv)
{
    static const int sizes[2][2] = { { 1000, 1400 }, { 3500, 5000 } };
    int runs = argc > 1 ? atoi(argv[1]) : 5, si, k, r;
    if (runs < 1 || runs > 99) runs = 5;
    printf("panelcut %s kernels, median of %d runs after a warm-up\n", PANELCUT_VERSION, runs);
    printf("%-26s %12s %8s %12s %8s\n", "kernel", "1000x1400", "ns/px", "3500x5000", "ns/px");
    {
        double res[2][K_COUNT];
        for (si = 0; si < 2; si++) {
            ctx_t c;
            size_t n;
            int i;
            c.w = sizes[si][0]; c.h = sizes[si][1];
            n = (size_t)c.w * c.h;
            c.grey = malloc(n); c.rgb = malloc(3 * n); c.tmp = malloc(n); c.edges = malloc(n);
            c.u16 = malloc(2 * n); c.u16b = malloc(2 * n); c.gx = malloc(2 * n); c.gy = malloc(2 * n);
            c.resp = malloc(8 * n); c.corners = malloc(500 * sizeof(pc_corner)); c.lines = malloc(64 * sizeof(pc_line));
            if (!c.grey || !c.rgb || !c.tmp || !c.edges || !c.u16 || !c.u16b || !c.gx || !c.gy || !c.resp) {
                fprintf(stderr, "out of memory\n");
                return 1;
            }
            make_sheet(c.grey, c.w, c.h);
            for (i = 0; i < (int)n; i++) {
                c.rgb[3 * i] = c.grey[i]; c.rgb[3 * i + 1] = (unsigned char)(c.grey[i] * 0.97);
                c.rgb[3 * i + 2] = (unsigned char)(c.grey[i] * 0.9);
            }
            pc_gradient_blurred(c.grey, c.w, c.h, c.w, PC_RI(2), c.u16, c.w, NULL);
            for (k = 0; k < K_COUNT; k++) {
                double t[99];
                if (k == K_HOUGH || k == K_NEAREST) { /* on the Canny edges */
                    pc_canny_params cp;
                    memset(&cp, 0, sizeof cp); cp.sigma = PC_RI(1); cp.relative = 1;
                    pc_canny_u8(c.grey, c.w, c.h, c.w, &cp, c.edges, c.w, NULL);
                }
                if (run(&c, k) != PC_OK) { fprintf(stderr, "%s failed\n", names[k]); return 1; }
                for (r = 0; r < runs; r++) {
                    double t0 = now_ms();
                    run(&c, k);
                    t[r] = now_ms() - t0;
                }
                qsort(t, (size_t)runs, sizeof t[0], cmpd);
                res[si][k] = t[runs / 2];
            }
            free(c.grey); free(c.rgb); free(c.tmp); free(c.edges); free(c.u16); free(c.u16b);
            free(c.gx); free(c.gy); free(c.resp); free(c.corners); free(c.lines);
        }
        for (k = 0; k < K_COUNT; k++) {
            double px0 = 1000.0 * 1400, px1 = 3500.0 * 5000;
            if (k == K_NEAREST)
                printf("%-26s %10.2fms %8s %10.2fms %8s\n", names[k], res[0][k], "-", res[1][k], "-");
            else
                printf("%-26s %10.2fms %8.2f %10.2fms %8.2f\n", names[k], res[0][k], res[0][k] * 1e6 / px0,
                       res[1][k], res[1][k] * 1e6 / px1);
        }
    }
    return 0;
}
