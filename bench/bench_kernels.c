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
#include "bench_sheet_gen.h"

static double now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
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
