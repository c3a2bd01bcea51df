/* fuzz_json.c - libFuzzer harness (c): the JSON reader that `panelcut
   resize` uses (examples/pc_json_read.h: pcj_read_panels). Every panel it
   accepts goes on through what resize does with it: pc_panel_transform
   (similarity, and a projective map that refits), pc_panel_sample, and the
   writers. The test suite's own reader (tests/pct_json.h) parses the same
   bytes too. */
#include "fuzz_common.h"
#pragma GCC diagnostic ignored "-Wunused-function" /* the CLI helpers it pulls in */
#include "../../examples/pc_json_read.h"
#include "../pct_json.h"

#ifndef PCT_FUZZ_ENTRY
#define PCT_FUZZ_ENTRY LLVMFuzzerTestOneInput
#endif

int PCT_FUZZ_ENTRY(const uint8_t *d, size_t n);
int PCT_FUZZ_ENTRY(const uint8_t *d, size_t n)
{
    const char *H = "fuzz_json";
    pcj_sheet sheet;
    pc_panel *panels = NULL;
    int np = 0, i;
    char err[256];
    pct_json root;
    if (n > (size_t)1 << 20) return 0;
    err[0] = 0;
    if (pcj_read_panels((const char *)d, n, &sheet, &panels, &np, err, sizeof err)) {
        PCT_FUZZ_REQUIRE(H, np > 0 && panels != NULL);
        for (i = 0; i < np && i < 8; i++) {
            pc_panel out;
            pc_transform t;
            pc_point src[4], dst[4];
            pc_status s;
            pct_fuzz_check_panel(H, &panels[i], sheet.width, sheet.height, PC_R(sheet.px_per_mm), 1);
            s = pc_transform_similarity_2pt(pc_point_make(0, 0), pc_point_make(PC_RI(10), 0),
                                            pc_point_make(PC_RI(5), PC_RI(5)), pc_point_make(PC_RI(5), PC_RI(17)), &t);
            PCT_FUZZ_REQUIRE(H, s == PC_OK);
            s = pc_panel_transform(&panels[i], &t, 0, NULL, &out);
            PCT_FUZZ_REQUIRE(H, (int)s >= 0 && s < PC_STATUS_COUNT);
            if (s == PC_OK) pc_panel_free(&out);
            src[0] = pc_point_make(0, 0); src[1] = pc_point_make(PC_RI(100), 0);
            src[2] = pc_point_make(PC_RI(100), PC_RI(100)); src[3] = pc_point_make(0, PC_RI(100));
            dst[0] = pc_point_make(PC_RI(3), PC_RI(1)); dst[1] = pc_point_make(PC_RI(98), PC_RI(4));
            dst[2] = pc_point_make(PC_RI(110), PC_RI(104)); dst[3] = pc_point_make(PC_RI(-2), PC_RI(96));
            if (pc_transform_fit_projective(src, dst, 4, &t, NULL, NULL) == PC_OK) {
                s = pc_panel_transform(&panels[i], &t, 0, NULL, &out);
                PCT_FUZZ_REQUIRE(H, (int)s >= 0 && s < PC_STATUS_COUNT);
                if (s == PC_OK) pc_panel_free(&out);
            }
        }
        pcj_free_panels(panels, np);
    } else {
        PCT_FUZZ_REQUIRE(H, panels == NULL && np == 0);
        PCT_FUZZ_REQUIRE(H, err[0] != 0 && memchr(err, 0, sizeof err) != NULL);
    }
    if (pct_json_parse((const char *)d, n, &root, err, sizeof err) == 0) pct_json_free(&root);
    return 0;
}
