/* test_writer_bound.c - the writers bound their output: a small input that
   the CLI's JSON reader accepts (16 segments with control points within
   +-1e6 px, 899 bytes of JSON) once made pc_write_json / pc_write_dxf emit
   354 MB / 1.06 GB (found by fuzz_json). Each writer must now either stay
   under 64 MB for this panel or refuse it with PC_ERR_LIMIT before writing. */
#include "panelcut.h"
#include "pc_test.h"
#include "pct_synth.h"
#pragma GCC diagnostic ignored "-Wunused-function"
#include "examples/pc_json_read.h"

typedef struct cnt { size_t n; size_t cap; int stopped; } cnt;
static int count_write(void *u, const void *d, size_t n)
{
    cnt *c = (cnt *)u; (void)d;
    c->n += n;
    if (c->n > c->cap) { c->stopped = 1; return 0; }  /* do not write gigabytes */
    return 1;
}

TEST(writers_bound_their_output_for_a_small_input)
{
    FILE *f = fopen("tests/regress/json/writer-16-segments.json", "rb");
    static char buf[1 << 16];
    size_t len;
    pcj_sheet sh;
    pc_panel *p = NULL;
    int np = 0, which;
    char err[200];
    CHECK(f != NULL, "input");
    if (!f) return;
    len = fread(buf, 1, sizeof buf, f);
    fclose(f);
#ifdef PANELCUT_FIXED
    /* the fixed build holds +-32767 px (README "size limits"): its reader
       refuses this input with that message, and the writers' bound is
       tested at the range in tests/test_fixed_limits.c */
    CHECK(!pcj_read_panels(buf, len, &sh, &p, &np, err, sizeof err) && strstr(err, "32767") != NULL,
          "fixed build: the reader must refuse control points past +-32767: %s", err);
    NOTE("fixed build: %s", err);
    if (np) pcj_free_panels(p, np);
    return;
#endif
    CHECK(pcj_read_panels(buf, len, &sh, &p, &np, err, sizeof err) && np == 1, "read: %s", err);
    if (np != 1) return;
    for (which = 0; which < 3; which++) {
        pc_sheet_info si = { 100, 80, 0 };
        cnt c = { 0, (size_t)64 << 20, 0 };
        pc_status s = which == 0 ? pc_write_json(&si, p, 1, count_write, &c)
                    : which == 1 ? pc_write_svg(&si, p, 1, count_write, &c) : pc_write_dxf(&si, p, 1, count_write, &c);
        CHECK(s == PC_OK || s == PC_ERR_LIMIT, "writer %d: %s", which, pc_status_str(s));
        CHECK(!c.stopped, "writer %d: %zu bytes from a %zu-byte input (%d segments) passed the 64 MB bound",
              which, c.n, len, p->n_segments);
        NOTE("writer %d: %s, %zu bytes", which, pc_status_str(s), c.n);
    }
    pcj_free_panels(p, np);
}

int main(void)
{
    RUN(writers_bound_their_output_for_a_small_input);
    return TEST_SUMMARY();
}
