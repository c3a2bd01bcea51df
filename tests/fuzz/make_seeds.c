/* make_seeds.c - writes the seed corpora of tests/fuzz/corpus/{decode,json,obj}
   (run from the repository root: cc -Itests -I. -isystem /usr/include/stb
   tests/fuzz/make_seeds.c panelcut.c -lm && ./a.out). The extract seeds are
   hand-made (see fuzz_extract.c for the format). */
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>
#include <math.h>
#include "panelcut.h"
#include "pct_synth.h"

static void wfile(const char *path, const void *p, size_t n)
{
    FILE *f = fopen(path, "wb");
    if (!f) { perror(path); exit(1); }
    fwrite(p, 1, n, f);
    fclose(f);
}

static int buf_w(void *u, const void *d, size_t n) { return pct_buf_write(u, d, n); }
static void stbw(void *u, void *d, int n) { pct_buf_write(u, d, (size_t)n); }

int main(void)
{
    int w, h, k, i;
    pc_point c;
    const char *D = "tests/fuzz/corpus/decode/", *J = "tests/fuzz/corpus/json/";
    char path[256];
    for (k = 0; k < 2; k++) {
        unsigned char *g = pct_small_panel_kind(&w, &h, &c, k), *half, *rgb, *ga;
        pc_image img;
        pc_panel pn;
        pct_buf b;
        int hw = w / 2, hh = h / 2, x, y;
        /* half size keeps the seeds small; the 3 px line becomes 1.5 px */
        half = (unsigned char *)malloc((size_t)hw * hh);
        for (y = 0; y < hh; y++)
            for (x = 0; x < hw; x++)
                half[y * hw + x] = (unsigned char)((g[(2 * y) * w + 2 * x] + g[(2 * y) * w + 2 * x + 1] +
                                                    g[(2 * y + 1) * w + 2 * x] + g[(2 * y + 1) * w + 2 * x + 1] + 2) / 4);
        rgb = (unsigned char *)malloc((size_t)hw * hh * 3);
        ga = (unsigned char *)malloc((size_t)hw * hh * 2);
        for (i = 0; i < hw * hh; i++) {
            rgb[3 * i] = half[i]; rgb[3 * i + 1] = (unsigned char)(half[i] * 9 / 10); rgb[3 * i + 2] = half[i];
            ga[2 * i] = half[i]; ga[2 * i + 1] = 255;
        }
        memset(&b, 0, sizeof b);
        stbi_write_png_to_func(stbw, &b, hw, hh, 1, half, hw);
        snprintf(path, sizeof path, "%s%s-grey.png", D, k ? "piece" : "panel"); wfile(path, b.p, b.n); pct_buf_free(&b);
        stbi_write_png_to_func(stbw, &b, hw, hh, 3, rgb, hw * 3);
        snprintf(path, sizeof path, "%s%s-rgb.png", D, k ? "piece" : "panel"); wfile(path, b.p, b.n);
        snprintf(path, sizeof path, "%s%s-rgb-truncated.png", D, k ? "piece" : "panel"); wfile(path, b.p, b.n / 2); pct_buf_free(&b);
        stbi_write_png_to_func(stbw, &b, hw, hh, 2, ga, hw * 2);
        snprintf(path, sizeof path, "%s%s-ga.png", D, k ? "piece" : "panel"); wfile(path, b.p, b.n); pct_buf_free(&b);
        stbi_write_jpg_to_func(stbw, &b, hw, hh, 1, half, 40);
        snprintf(path, sizeof path, "%s%s.jpg", D, k ? "piece" : "panel"); wfile(path, b.p, b.n); pct_buf_free(&b);
        if (!k) {
            stbi_write_jpg_to_func(stbw, &b, hw, hh, 3, rgb, 60);
            snprintf(path, sizeof path, "%spanel-rgb.jpg", D); wfile(path, b.p, b.n); pct_buf_free(&b);
            stbi_write_bmp_to_func(stbw, &b, hw, hh, 1, half);
            snprintf(path, sizeof path, "%spanel.bmp", D); wfile(path, b.p, b.n); pct_buf_free(&b);
            stbi_write_tga_to_func(stbw, &b, hw, hh, 3, rgb);
            snprintf(path, sizeof path, "%spanel.tga", D); wfile(path, b.p, b.n); pct_buf_free(&b);
        }
        /* JSON: the full-size panel as pc_write_json writes it */
        img.width = w; img.height = h; img.stride = w; img.channels = 1; img.data = g;
        if (pc_extract_panel(&img, c, NULL, NULL, &pn) == PC_OK) {
            pc_sheet_info sh;
            sh.width = w; sh.height = h; sh.px_per_mm = k ? PC_R(2.5) : 0;
            pc_write_json(&sh, &pn, 1, buf_w, &b);
            snprintf(path, sizeof path, "%s%s.json", J, k ? "piece-ppm" : "panel"); wfile(path, b.p, b.n); pct_buf_free(&b);
            pc_panel_free(&pn);
        }
        free(g); free(half); free(rgb); free(ga);
    }
    {
        static const char mini[] =
            "{\"panelcut\":\"0.1.0\",\"image\":{\"width\":100,\"height\":80,\"px_per_mm\":null},\"panels\":[{\"click\":[10,10],"
            "\"segments\":[[10,10,40,10,70,10,90,10],[90,10,90,30,90,50,90,70],[90,70,60,70,30,70,10,70],[10,70,10,50,10,30,10,10]],"
            "\"darts\":[{\"apex\":[50,40],\"legs\":[[45,10],[55,10]]}],\"outline\":[[10,10],[90,10],[90,70],[10,70]],"
            "\"area\":4800,\"perimeter\":280}]}";
        static const char bad[] = "{\"panelcut\":\"0.1.0\",\"image\":{\"width\":1e999,\"height\":-0.0},\"panels\":[{\"segments\":[[\"\\ud800\",";
        wfile("tests/fuzz/corpus/json/mini.json", mini, sizeof mini - 1);
        wfile("tests/fuzz/corpus/json/bad.json", bad, sizeof bad - 1);
    }
    {   /* OBJ: a tetrahedron, a cube with quads, and a 16-sided torso (x straddles 0) */
        static const char tet[] = "v 0 0 0\nv 100 0 0\nv 0 100 0\nv 0 0 100\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n";
        static const char cube[] = "# cube\nv -50 0 -50\nv 50 0 -50\nv 50 0 50\nv -50 0 50\nv -50 100 -50\nv 50 100 -50\n"
                                   "v 50 100 50\nv -50 100 50\nf 1 2 3 4\nf 5 6 7 8\nf 1/1 2/2 6/6 5/5\nf 2//1 3//1 7//1 6//1\n"
                                   "f 3 4 8 7\nf -4 -8 -5 -1\nvn 0 1 0\nvt 0 0\n";
        pct_buf b;
        int r, s;
        memset(&b, 0, sizeof b);
        wfile("tests/fuzz/corpus/obj/tet.obj", tet, sizeof tet - 1);
        wfile("tests/fuzz/corpus/obj/cube.obj", cube, sizeof cube - 1);
        for (r = 0; r < 5; r++)
            for (s = 0; s < 16; s++) {
                char line[96];
                double a = 2 * 3.14159265358979 * s / 16, rad = 150 + 20 * sin(r);
                int n = snprintf(line, sizeof line, "v %.3f %.1f %.3f\n", rad * cos(a), 900.0 + 100 * r, 0.7 * rad * sin(a));
                pct_buf_write(&b, line, (size_t)n);
            }
        for (r = 0; r < 4; r++)
            for (s = 0; s < 16; s++) {
                char line[96];
                int a0 = r * 16 + s + 1, a1 = r * 16 + (s + 1) % 16 + 1;
                int n = snprintf(line, sizeof line, "f %d %d %d %d\n", a0, a1, a1 + 16, a0 + 16);
                pct_buf_write(&b, line, (size_t)n);
            }
        wfile("tests/fuzz/corpus/obj/torso.obj", b.p, b.n);
        pct_buf_free(&b);
    }
    return 0;
}
