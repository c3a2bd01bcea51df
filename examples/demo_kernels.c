/* demo_kernels.c - shows panelcut's integer kernels on a scan.
   Usage: demo_kernels IN.png OUT.png [sigma]
   Loads IN (any stb_image format), makes it grey (pc_grey), runs Canny on
   I_gg = G_sigma * |grad I| (pc_gradient_blurred + pc_canny_u16, relative
   thresholds) and Harris corners on the grey image, and writes OUT as a
   colour PNG: the grey image faded, Canny edges in blue, Harris corners as
   small red crosses. */
#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>
#include "panelcut.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_CORNERS 400

static void put(unsigned char *rgb, int w, int h, int x, int y, int r, int g, int b)
{
    unsigned char *p;
    if (x < 0 || y < 0 || x >= w || y >= h) return;
    p = rgb + 3 * ((size_t)y * w + x);
    p[0] = (unsigned char)r; p[1] = (unsigned char)g; p[2] = (unsigned char)b;
}

static int fail(const char *what, pc_status s)
{
    fprintf(stderr, "demo_kernels: %s: %s\n", what, pc_status_str(s));
    return 1;
}

int main(int argc, char **argv)
{
    int w, h, c, i, n = 0, x, y;
    unsigned char *in, *grey, *edges, *rgb;
    uint16_t *igg;
    pc_image img;
    pc_canny_params cp;
    pc_harris_params hp;
    pc_corner *corners;
    pc_status s;
    pc_real sigma = PC_RI(2);
    long n_edges = 0;
    if (argc < 3) {
        fprintf(stderr, "usage: demo_kernels IN.png OUT.png [sigma (integer px, default 2)]\n");
        return 2;
    }
    if (argc > 3) sigma = PC_RI(atoi(argv[3]));
    in = stbi_load(argv[1], &w, &h, &c, 0);
    if (!in) { fprintf(stderr, "demo_kernels: cannot read %s: %s\n", argv[1], stbi_failure_reason()); return 1; }
    grey = malloc((size_t)w * h);
    edges = malloc((size_t)w * h);
    rgb = malloc((size_t)w * h * 3);
    igg = malloc((size_t)w * h * sizeof(uint16_t));
    corners = malloc(MAX_CORNERS * sizeof(pc_corner));
    if (!grey || !edges || !rgb || !igg || !corners) { fprintf(stderr, "demo_kernels: out of memory\n"); return 1; }
    img.width = w; img.height = h; img.stride = w * c; img.channels = c; img.data = in;
    if ((s = pc_grey(&img, grey, w)) != PC_OK) return fail("pc_grey", s);
    if ((s = pc_gradient_blurred(grey, w, h, w, sigma, igg, w, NULL)) != PC_OK) return fail("pc_gradient_blurred", s);
    memset(&cp, 0, sizeof cp);
    cp.relative = 1; /* high: 93rd percentile of the non-zero magnitudes (paper noise
                        is most of them), low = 0.4 high */
    cp.high_percentile = PC_RQ(93, 100);
    if ((s = pc_canny_u16(igg, w, h, w, &cp, edges, w, NULL)) != PC_OK) return fail("pc_canny_u16", s);
    memset(&hp, 0, sizeof hp);
    hp.sigma = PC_RI(1);
    hp.nms_radius = 4;
    if ((s = pc_harris(grey, w, h, w, NULL, 0, &hp, corners, MAX_CORNERS, &n, NULL)) != PC_OK)
        return fail("pc_harris", s);
    for (i = 0; i < w * h; i++) {
        unsigned char v = (unsigned char)(160 + grey[i] * 95 / 255); /* faded */
        rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = v;
        if (edges[i]) { rgb[3 * i] = 0; rgb[3 * i + 1] = 90; rgb[3 * i + 2] = 255; n_edges++; }
    }
    for (i = 0; i < n; i++) {
        int d;
        x = pc_r_round(corners[i].x);
        y = pc_r_round(corners[i].y);
        for (d = -4; d <= 4; d++) {
            put(rgb, w, h, x + d, y, 230, 0, 0);
            put(rgb, w, h, x, y + d, 230, 0, 0);
        }
    }
    if (!stbi_write_png(argv[2], w, h, 3, rgb, w * 3)) { fprintf(stderr, "demo_kernels: cannot write %s\n", argv[2]); return 1; }
    printf("%s: %dx%d, %d channel(s); %ld Canny edge px on I_gg, %d Harris corners -> %s\n",
           argv[1], w, h, c, n_edges, n, argv[2]);
    stbi_image_free(in);
    free(grey); free(edges); free(rgb); free(igg); free(corners);
    return 0;
}
