/* test_determinism.c - the same input gives byte-identical output: repeated
   runs, every allocator (default, counting, block), and every equivalent
   view of the image (grey; grey with a padded stride whose padding is
   garbage; RGB and grey+alpha with the same grey) give the same JSON and
   SVG bytes. Across builds (-O0 / -O2, gcc / clang): `make determinism`
   (tests/determinism.c). */
#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>
#include "panelcut.h"
#include "pc_test.h"
#include "pct_synth.h"

typedef struct out2 { pc_status st; pct_buf json, svg; } out2;

static out2 run(const pc_image *img, pc_point click, const pc_allocator *a, pc_real ppm)
{
    out2 o;
    pc_extract_params p;
    pc_panel pn;
    pc_sheet_info sh;
    memset(&o, 0, sizeof o);
    memset(&p, 0, sizeof p);
    p.px_per_mm = ppm;
    o.st = pc_extract_panel(img, click, &p, a, &pn);
    if (o.st != PC_OK) return o;
    sh.width = img->width; sh.height = img->height; sh.px_per_mm = ppm;
    if (pc_write_json(&sh, &pn, 1, pct_buf_write, &o.json) != PC_OK) o.st = PC_ERR_WRITE;
    if (pc_write_svg(&sh, &pn, 1, pct_buf_write, &o.svg) != PC_OK) o.st = PC_ERR_WRITE;
    pc_panel_free(&pn);
    return o;
}

static int same(const out2 *a, const out2 *b)
{
    return a->st == b->st && a->json.n == b->json.n && a->svg.n == b->svg.n &&
           (!a->json.n || !memcmp(a->json.p, b->json.p, a->json.n)) &&
           (!a->svg.n || !memcmp(a->svg.p, b->svg.p, a->svg.n));
}

static void o_free(out2 *o) { pct_buf_free(&o->json); pct_buf_free(&o->svg); }

static void check_image(const char *name, const unsigned char *g, int w, int h, pc_point click, pc_real ppm)
{
    pc_image img;
    out2 ref, o;
    pct_falloc f;
    pc_allocator a;
    pc_block_allocator b;
    size_t ws = 0, i;
    unsigned char *block, *pad, *rgb, *ga;
    int k, y, variants = 0, diffs = 0;
    uint64_t seed = 1;
    img.width = w; img.height = h; img.stride = w; img.channels = 1; img.data = g;
    ref = run(&img, click, NULL, ppm);
    CHECK(ref.st == PC_OK, "%s: %s", name, pc_status_str(ref.st));
    for (k = 0; k < 3; k++) { o = run(&img, click, NULL, ppm); diffs += !same(&ref, &o); variants++; o_free(&o); }
    a = pct_falloc_make(&f, 0);
    o = run(&img, click, &a, ppm); diffs += !same(&ref, &o); variants++; o_free(&o);
    CHECK(f.live == 0, "leak");
    pc_extract_workspace_size(w, h, NULL, &ws);
    block = (unsigned char *)malloc(ws);
    a = pc_block_allocator_init(&b, block, ws);
    o = run(&img, click, &a, ppm); diffs += !same(&ref, &o); variants++; o_free(&o);
    free(block);
    /* padded stride, garbage in the padding */
    pad = (unsigned char *)malloc((size_t)(w + 13) * h);
    for (i = 0; i < (size_t)(w + 13) * h; i++) pad[i] = (unsigned char)(pct_rand(&seed) >> 56);
    for (y = 0; y < h; y++) memcpy(pad + (size_t)y * (w + 13), g + (size_t)y * w, (size_t)w);
    img.stride = w + 13; img.data = pad;
    o = run(&img, click, NULL, ppm); diffs += !same(&ref, &o); variants++; o_free(&o);
    /* RGB and grey+alpha of the same grey (BT.601 of equal channels is the grey) */
    rgb = (unsigned char *)malloc((size_t)w * h * 3);
    ga = (unsigned char *)malloc((size_t)w * h * 2);
    for (i = 0; i < (size_t)w * h; i++) {
        rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = g[i];
        ga[2 * i] = g[i]; ga[2 * i + 1] = (unsigned char)(i * 7);
    }
    img.stride = 3 * w; img.channels = 3; img.data = rgb;
    o = run(&img, click, NULL, ppm); diffs += !same(&ref, &o); variants++; o_free(&o);
    img.stride = 2 * w; img.channels = 2; img.data = ga;
    o = run(&img, click, NULL, ppm); diffs += !same(&ref, &o); variants++; o_free(&o);
    CHECK(diffs == 0, "%s: %d of %d variants differ", name, diffs, variants);
    NOTE("%-24s %zu JSON + %zu SVG bytes, identical across %d runs/allocators/image views", name, ref.json.n,
         ref.svg.n, variants);
    free(pad); free(rgb); free(ga);
    o_free(&ref);
}

TEST(same_input_gives_identical_bytes)
{
    int w, h, k, c;
    pc_point click;
    unsigned char *g;
    for (k = 0; k < 2; k++) {
        g = pct_small_panel_kind(&w, &h, &click, k);
        check_image(k ? "synthetic cut piece" : "synthetic panel", g, w, h, click, 0);
        free(g);
    }
    if (!pct_quick()) {
        g = stbi_load(PCT_FIXTURES "gen-line-block.png", &w, &h, &c, 1);
        CHECK(g != NULL, "fixture");
        if (g) {
            check_image("gen-line-block", g, w, h, pc_point_make(PC_R(44.60), PC_R(78.79)), PC_R(2.4));
            stbi_image_free(g);
        }
    }
}

int main(void)
{
    RUN(same_input_gives_identical_bytes);
    return TEST_SUMMARY();
}
