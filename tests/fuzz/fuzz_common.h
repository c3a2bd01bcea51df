/* fuzz_common.h - shared by the libFuzzer harnesses (tests/fuzz/fuzz_*.c).
   Each harness defines PCT_FUZZ_ENTRY (LLVMFuzzerTestOneInput unless the
   includer renames it: tests/test_regress.c replays the regression inputs
   and seed corpora through every harness in the ordinary test builds). A
   broken invariant calls pct_fuzz_fail, which aborts: libFuzzer reports a
   crash, the regression test a failure. */
#ifndef PCT_FUZZ_COMMON_H
#define PCT_FUZZ_COMMON_H
#include <stdint.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "panelcut.h"
#include "../pct_synth.h"

static void pct_fuzz_fail(const char *harness, const char *what)
{
    fprintf(stderr, "%s: invariant broken: %s\n", harness, what);
    abort();
}
#define PCT_FUZZ_REQUIRE(h, cond) do { if (!(cond)) pct_fuzz_fail(h, #cond); } while (0)

/* A write callback that keeps only a byte count and checks chunk sizes. */
typedef struct pct_sink { size_t n; long calls; } pct_sink;
static int pct_sink_write(void *user, const void *data, size_t n)
{
    pct_sink *s = (pct_sink *)user;
    if (!data || n == 0 || n > 512) pct_fuzz_fail("sink", "write chunk NULL, empty or > 512 bytes");
    s->n += n; s->calls++;
    return 1;
}

/* The checks every successful panel must pass, then JSON, SVG and DXF out
   (same chunking rule for all three). */
static void pct_fuzz_check_panel(const char *h, const pc_panel *pn, int w, int hgt, pc_real ppm, int full)
{
    int i;
    pc_sheet_info sh;
    pct_sink sk;
    PCT_FUZZ_REQUIRE(h, pn->n_segments >= 0 && pn->n_boundary >= 0 && pn->n_darts >= 0);
    PCT_FUZZ_REQUIRE(h, (pn->n_segments == 0) == (pn->segments == NULL));
    for (i = 0; i + 1 < pn->n_segments; i++)
        PCT_FUZZ_REQUIRE(h, pn->segments[i].p[3].x == pn->segments[i + 1].p[0].x &&
                            pn->segments[i].p[3].y == pn->segments[i + 1].p[0].y);
    sh.width = w; sh.height = hgt; sh.px_per_mm = ppm;
    /* each writer succeeds, or refuses an outline too long to write
       (PC_ERR_LIMIT) before writing anything */
    {
        int wr;
        for (wr = 0; wr < 3; wr++) {
            pc_status ws;
            memset(&sk, 0, sizeof sk);
            ws = wr == 0 ? pc_write_json(&sh, pn, 1, pct_sink_write, &sk)
               : wr == 1 ? pc_write_svg(&sh, pn, 1, pct_sink_write, &sk) : pc_write_dxf(&sh, pn, 1, pct_sink_write, &sk);
            PCT_FUZZ_REQUIRE(h, ws == PC_OK || (ws == PC_ERR_LIMIT && sk.calls == 0));
        }
    }
    if (full && pn->n_segments > 0) {
        pc_point *pts = NULL;
        int n = 0;
        pc_status s = pc_panel_sample(pn, PC_RQ(1, 2), NULL, &pts, &n);
        PCT_FUZZ_REQUIRE(h, s == PC_OK || s == PC_ERR_LIMIT || s == PC_ERR_NOMEM);
        PCT_FUZZ_REQUIRE(h, s == PC_OK ? (pts != NULL && n > 0) : (pts == NULL && n == 0));
        pc_free(NULL, pts);
    }
}
#endif
