/* stages.c - the extraction's stages side by side, for a person to look at:
   the scan, the rough trace (pc_rough_contour), the dense boundary after the
   snake and sub-pixel refinement, and the final Bezier curves with their
   control points and darts.
   usage: stages IMAGE X Y OUT.png [SCALE]   (a crop around the panel) */
#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "panelcut.h"

typedef struct canvas { unsigned char *rgb; int w, h; } canvas;

static void plot(canvas *c, float x, float y, const unsigned char col[3])
{
    int X = (int)(x + 0.5f), Y = (int)(y + 0.5f);
    if (X < 0 || Y < 0 || X >= c->w || Y >= c->h) return;
    memcpy(c->rgb + ((size_t)Y * c->w + X) * 3, col, 3);
}

static void line(canvas *c, float x0, float y0, float x1, float y1, const unsigned char col[3])
{
    float dx = x1 - x0, dy = y1 - y0, len = dx * dx + dy * dy;
    int n, i;
    n = 1;
    while ((float)n * n < len) n++;
    for (i = 0; i <= 2 * n; i++) plot(c, x0 + dx * i / (2 * n), y0 + dy * i / (2 * n), col);
}

int main(int argc, char **argv)
{
    int w, h, ch, x0, y0, x1, y1, cw, chh, k, i, s;
    unsigned char *g;
    pc_image img;
    pc_contour rough;
    pc_panel panel;
    pc_extract_params p;
    pc_status st;
    canvas cv;
    float scale;
    static const unsigned char red[3] = {220, 30, 30}, blue[3] = {30, 80, 230}, green[3] = {0, 160, 60},
                               orange[3] = {255, 140, 0}, magenta[3] = {200, 0, 200};
    if (argc < 5) { fprintf(stderr, "usage: stages IMAGE X Y OUT.png [SCALE]\n"); return 2; }
    scale = argc > 5 ? (float)atof(argv[5]) : 1.0f;
    g = stbi_load(argv[1], &w, &h, &ch, 1);
    if (!g) { fprintf(stderr, "stages: cannot read %s\n", argv[1]); return 1; }
    img.width = w; img.height = h; img.stride = w; img.channels = 1; img.data = g;
    memset(&p, 0, sizeof p);
    st = pc_rough_contour(g, w, h, w, pc_point_make((pc_real)atof(argv[2]), (pc_real)atof(argv[3])), &p, NULL, &rough, NULL);
    if (st != PC_OK) { fprintf(stderr, "stages: rough: %s\n", pc_status_str(st)); return 1; }
    st = pc_extract_panel(&img, pc_point_make((pc_real)atof(argv[2]), (pc_real)atof(argv[3])), &p, NULL, &panel);
    if (st != PC_OK) { fprintf(stderr, "stages: extract: %s\n", pc_status_str(st)); return 1; }
    /* crop: the panel's bounding box plus a margin */
    x0 = w; y0 = h; x1 = 0; y1 = 0;
    for (i = 0; i < panel.n_boundary; i++) {
        int X = (int)panel.boundary[i].x, Y = (int)panel.boundary[i].y;
        if (X < x0) x0 = X;
        if (Y < y0) y0 = Y;
        if (X > x1) x1 = X;
        if (Y > y1) y1 = Y;
    }
    x0 = x0 > 20 ? x0 - 20 : 0; y0 = y0 > 20 ? y0 - 20 : 0;
    x1 = x1 + 20 < w ? x1 + 20 : w - 1; y1 = y1 + 20 < h ? y1 + 20 : h - 1;
    cw = (int)((x1 - x0 + 1) * scale); chh = (int)((y1 - y0 + 1) * scale);
    cv.w = cw * 4 + 30; cv.h = chh;
    cv.rgb = (unsigned char *)malloc((size_t)cv.w * cv.h * 3);
    memset(cv.rgb, 255, (size_t)cv.w * cv.h * 3);
    for (s = 0; s < 4; s++)
        for (k = 0; k < chh; k++)
            for (i = 0; i < cw; i++) {
                int X = x0 + (int)(i / scale), Y = y0 + (int)(k / scale);
                unsigned char v = g[(size_t)Y * w + X];
                if (s) v = (unsigned char)(160 + v * 95 / 255); /* faded under the drawing */
                memset(cv.rgb + ((size_t)k * cv.w + s * (cw + 10) + i) * 3, v, 3);
            }
#define TX(px, s_) (((px) - x0) * scale + (s_) * (cw + 10))
#define TY(py) (((py) - y0) * scale)
    for (i = 0; i < rough.n; i++) {
        pc_point a = rough.pts[i], b = rough.pts[(i + 1) % rough.n];
        line(&cv, TX(a.x, 1), TY(a.y), TX(b.x, 1), TY(b.y), orange);
    }
    for (i = 0; i < panel.n_boundary; i++) {
        pc_point a = panel.boundary[i], b = panel.boundary[(i + 1) % panel.n_boundary];
        line(&cv, TX(a.x, 2), TY(a.y), TX(b.x, 2), TY(b.y), blue);
    }
    {
        pc_point *sp; int ns;
        if (pc_panel_sample(&panel, (pc_real)0.5f, NULL, &sp, &ns) == PC_OK) {
            for (i = 0; i < ns; i++) {
                pc_point a = sp[i], b = sp[(i + 1) % ns];
                line(&cv, TX(a.x, 3), TY(a.y), TX(b.x, 3), TY(b.y), red);
            }
            pc_free(NULL, sp);
        }
        for (i = 0; i < panel.n_segments; i++) {
            const pc_bezier *b = &panel.segments[i];
            line(&cv, TX(b->p[0].x, 3), TY(b->p[0].y), TX(b->p[1].x, 3), TY(b->p[1].y), green);
            line(&cv, TX(b->p[3].x, 3), TY(b->p[3].y), TX(b->p[2].x, 3), TY(b->p[2].y), green);
            for (k = -2; k <= 2; k++) {
                plot(&cv, TX(b->p[0].x, 3) + k, TY(b->p[0].y), green);
                plot(&cv, TX(b->p[0].x, 3), TY(b->p[0].y) + k, green);
            }
        }
        for (i = 0; i < panel.n_darts; i++)
            for (k = -4; k <= 4; k++) {
                plot(&cv, TX(panel.darts[i].apex.x, 3) + k, TY(panel.darts[i].apex.y) + k, magenta);
                plot(&cv, TX(panel.darts[i].apex.x, 3) + k, TY(panel.darts[i].apex.y) - k, magenta);
            }
    }
    if (!stbi_write_png(argv[4], cv.w, cv.h, 3, cv.rgb, cv.w * 3)) { fprintf(stderr, "stages: cannot write %s\n", argv[4]); return 1; }
    printf("rough %d points, boundary %d points, %d segments, %d darts\n", rough.n, panel.n_boundary,
           panel.n_segments, panel.n_darts);
    pc_contour_free(&rough);
    pc_panel_free(&panel);
    free(cv.rgb);
    stbi_image_free(g);
    return 0;
}
