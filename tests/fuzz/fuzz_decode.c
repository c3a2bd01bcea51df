/* fuzz_decode.c - libFuzzer harness (b): the CLI's input path. Bytes ->
   stb_image (stbi_load_from_memory, STBI_MAX_DIMENSIONS = PANELCUT_MAX_SIDE
   as examples/panelcut.c) -> pc_image_check -> pc_grey -> pc_extract_panel
   at the centre and at a point from the input's last bytes; before that the
   same bytes through the CLI's pHYs reader (examples/pc_png.h, which must
   never read outside them and only give scales in its range). Deviation from
   the CLI, for the fuzzer's memory limit only: headers claiming more than
   2^22 pixels are skipped before decoding (stbi_info_from_memory), and
   only images up to 512 x 512 are extracted from. */
#include "panelcut.h"
#define STBI_MAX_DIMENSIONS PANELCUT_MAX_SIDE
#define STBI_FAILURE_USERMSG
#ifndef PCT_FUZZ_NO_STB_IMPL
#define STB_IMAGE_IMPLEMENTATION
#endif
#include <stb_image.h>
#include "fuzz_common.h"
#include "../../examples/pc_png.h"
#include "../../examples/pc_jpeg.h"

#ifndef PCT_FUZZ_ENTRY
#define PCT_FUZZ_ENTRY LLVMFuzzerTestOneInput
#endif

int PCT_FUZZ_ENTRY(const uint8_t *d, size_t n);
int PCT_FUZZ_ENTRY(const uint8_t *d, size_t n)
{
    const char *H = "fuzz_decode";
    int w, h, ch, k;
    unsigned char *px, *grey;
    pc_image view;
    pc_status s;
    if (n < 4 || n > (size_t)1 << 24) return 0;
    {
        uint32_t ppx, ppy;
        int unit;
        double ppm = 0;
        if (pc_png_phys(d, n, &ppx, &ppy, &unit) && pc_png_phys_px_per_mm(ppx, ppy, unit, &ppm))
            PCT_FUZZ_REQUIRE(H, ppm >= PC_PNG_PPM_MIN && ppm <= PC_PNG_PPM_MAX);
    }
    if (!pc_jpeg_dht_ok(d, n)) return 0; /* the CLI refuses it before stb_image */
    if (!stbi_info_from_memory(d, (int)n, &w, &h, &ch)) return 0;
    if (w < 1 || h < 1 || (double)w * h > (double)(1 << 22)) return 0;
    px = stbi_load_from_memory(d, (int)n, &w, &h, &ch, 0);
    if (!px) return 0;
    view.width = w; view.height = h; view.stride = w * ch; view.channels = ch; view.data = px;
    s = pc_image_check(&view);
    if (s != PC_OK) { stbi_image_free(px); return 0; }
    grey = (unsigned char *)malloc((size_t)w * h);
    if (!grey) { stbi_image_free(px); return 0; }
    PCT_FUZZ_REQUIRE(H, pc_grey(&view, grey, w) == PC_OK);
    if (w <= 512 && h <= 512) {
        pc_image g;
        g.width = w; g.height = h; g.stride = w; g.channels = 1; g.data = grey;
        for (k = 0; k < 2; k++) {
            pc_panel pn;
            pct_falloc f;
            pc_allocator a = pct_falloc_make(&f, 0);
            pc_point c = k == 0 ? pc_point_make(PC_RI(w / 2), PC_RI(h / 2))
                                : pc_point_make(PC_RI(d[n - 1] % w), PC_RI(d[n - 2] % h));
            /* the colour view once, as pc_grey's input, the grey copy once */
            s = pc_extract_panel(k ? &view : &g, c, NULL, &a, &pn);
            PCT_FUZZ_REQUIRE(H, (int)s >= 0 && s < PC_STATUS_COUNT);
            if (s == PC_OK) { pct_fuzz_check_panel(H, &pn, w, h, 0, 0); pc_panel_free(&pn); }
            PCT_FUZZ_REQUIRE(H, f.live == 0);
        }
    }
    free(grey);
    stbi_image_free(px);
    return 0;
}
