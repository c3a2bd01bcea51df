/* fuzz_extract.c - libFuzzer harness (a): pc_extract_panel on arbitrary
   small images, clicks and parameters built from the input, optionally with
   the N-th allocation failing or a memory cap; every success goes through
   the writers and pc_panel_sample.
   Input: 17 header bytes, then pixels (raw mode) or drawing commands.
     0  mode: bit 0 draw, bits 1-2 channels - 1, bit 3 fail an allocation,
        bit 4 no_darts, bits 5-6 edge kind (3 = auto), bit 7 odd stride
     1, 2  width, height: 1 + b % 128
     3, 4 / 5, 6  click x / y: (v % ((side + 2) * 16)) / 16 - 1 (may be outside)
     7  search_radius (0 default)  8 gvf_iterations % 64  9 snake_iterations (x2)
     10 err_max b / 32  11 corner_deg % 171  12 dart_t1_deg % 91
     13 the allocation to fail (+1)  14 max_memory (b * 4 KiB, 0 none)
     15 px_per_mm b / 16  16 progress: cancel after b calls (0 never)
   Draw mode: byte 17 = paper level, then 6 bytes per stroke:
     x0 y0 x1 y1 (mod the sides), pen radius % 4, level. */
#include "fuzz_common.h"

#ifndef PCT_FUZZ_ENTRY
#define PCT_FUZZ_ENTRY LLVMFuzzerTestOneInput
#endif

static int fx_cancel(void *user, int stage, int done, int total)
{
    int *n = (int *)user;
    (void)stage; (void)done; (void)total;
    return --*n == 0;
}

int PCT_FUZZ_ENTRY(const uint8_t *d, size_t n);
int PCT_FUZZ_ENTRY(const uint8_t *d, size_t n)
{
    const char *H = "fuzz_extract";
    int w, h, ch, stride, x, y, k, cancel_after;
    unsigned char *grey, *img;
    pc_image im;
    pc_extract_params p;
    pc_point click;
    pct_falloc f;
    pc_allocator a;
    pc_panel pn;
    pc_status s;
    if (n < 17) return 0;
    w = 1 + d[1] % 128; h = 1 + d[2] % 128;
    ch = 1 + ((d[0] >> 1) & 3);
    stride = w * ch + ((d[0] & 128) ? 3 : 0);
    grey = (unsigned char *)malloc((size_t)w * h);
    img = (unsigned char *)malloc((size_t)stride * h);
    if (!grey || !img) { free(grey); free(img); return 0; }
    if (d[0] & 1) {   /* draw */
        const uint8_t *c = d + 17;
        size_t left = n - 17;
        memset(grey, left ? c[0] : 240, (size_t)w * h);
        if (left) { c++; left--; }
        for (; left >= 6; c += 6, left -= 6)
            pct_line(grey, w, h, c[0] % w, c[1] % h, c[2] % w, c[3] % h, c[4] % 4, c[5]);
    } else {          /* raw pixels, tiled */
        size_t m = n - 17, i;
        for (i = 0; i < (size_t)w * h; i++) grey[i] = m ? d[17 + i % m] : 255;
    }
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++)
            for (k = 0; k < ch; k++)
                img[(size_t)y * stride + (size_t)x * ch + k] =
                    k == 3 || (ch == 2 && k == 1) ? (unsigned char)(x * 7 + y) : grey[(size_t)y * w + x];
    for (y = 0; y < h; y++)   /* padding: garbage */
        for (x = w * ch; x < stride; x++) img[(size_t)y * stride + x] = (unsigned char)(x ^ y);
    im.width = w; im.height = h; im.stride = stride; im.channels = ch; im.data = img;
    click = pc_point_make(PC_R((double)((d[3] | d[4] << 8) % ((w + 2) * 16)) / 16.0 - 1.0),
                          PC_R((double)((d[5] | d[6] << 8) % ((h + 2) * 16)) / 16.0 - 1.0));
    memset(&p, 0, sizeof p);
    p.edge = (pc_edge_kind)(((d[0] >> 5) & 3) % 3);
    p.no_darts = (d[0] >> 4) & 1;
    p.search_radius = d[7];
    p.gvf_iterations = d[8] % 64;
    p.snake_iterations = d[9] * 2;
    p.err_max = PC_R(d[10] / 32.0);
    p.corner_deg = PC_RI(d[11] % 171);
    p.dart_t1_deg = PC_RI(d[12] % 91);
    p.max_memory = (size_t)d[14] * 4096;
    p.px_per_mm = PC_R(d[15] / 16.0);
    cancel_after = d[16];
    if (cancel_after) { p.progress = fx_cancel; p.progress_user = &cancel_after; }
    a = pct_falloc_make(&f, (d[0] & 8) ? (long)d[13] + 1 : 0);
    s = pc_extract_panel(&im, click, &p, &a, &pn);
    PCT_FUZZ_REQUIRE(H, (int)s >= 0 && s < PC_STATUS_COUNT);
    if (s == PC_OK) {
        PCT_FUZZ_REQUIRE(H, pn.n_segments > 0 && pn.n_boundary > 0);
        pct_fuzz_check_panel(H, &pn, w, h, p.px_per_mm, 1);
        pc_panel_free(&pn);
    } else {
        PCT_FUZZ_REQUIRE(H, !pn.segments && !pn.boundary && !pn.darts && !pn.n_segments && !pn.n_boundary);
    }
    PCT_FUZZ_REQUIRE(H, f.live == 0);
    PCT_FUZZ_REQUIRE(H, f.bad_free == 0);
    if (s == PC_ERR_NOMEM) PCT_FUZZ_REQUIRE(H, f.failed > 0 || p.max_memory > 0);
    free(grey);
    free(img);
    return 0;
}
