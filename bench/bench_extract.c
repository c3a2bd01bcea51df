/* bench_extract.c - click-to-curves time per stage for one panel, pasted
   into a 1000x1400 and a 3500x5000 sheet (the same panel: the time must not
   grow with the sheet's area), and the peak working memory against the
   panel region's size. Stage times come from the progress callback, which
   the library calls as each stage starts. Not a test: it prints medians. */
#define _POSIX_C_SOURCE 200809L
#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "panelcut.h"
#include "bench_stages.h"

#define RUNS 7
int main(int argc, char **argv)
{
    const char *fix = argc > 1 ? argv[1] : "fixtures/gen-line-bodice.png";
    int pw, ph, c, si;
    unsigned char *panel = stbi_load(fix, &pw, &ph, &c, 1);
    static const int sizes[2][2] = {{1000, 1400}, {3500, 5000}};
    static const char *names[NSTAGE] = {"", "rough", "gvf", "snake", "refine", "darts", "bezier", ""};
    double totals[2] = {0, 0};
    /* the fixture's click (gen-line-bodice: see its JSON); passed as argv too */
    double cx = argc > 3 ? atof(argv[2]) : 0, cy = argc > 3 ? atof(argv[3]) : 0;
    if (!panel) { fprintf(stderr, "bench_extract: cannot read %s\n", fix); return 1; }
    if (argc <= 3) { /* find the first dark pixel on the middle row as a click */
        int x;
        for (x = 0; x < pw; x++) if (panel[(ph / 2) * pw + x] < 100) { cx = x; cy = ph / 2; break; }
    }
    printf("panel %s (%dx%d), click (%.1f, %.1f), median of %d runs\n", fix, pw, ph, cx, cy, RUNS);
    printf("%-10s %8s %8s %8s %8s %8s %8s %9s %10s %12s\n", "sheet", "rough", "gvf", "snake", "refine", "darts",
           "bezier", "total ms", "peak MB", "region px");
    for (si = 0; si < 2; si++) {
        int W = sizes[si][0], H = sizes[si][1], y, r, k;
        unsigned char *sheet = (unsigned char *)malloc((size_t)W * H);
        double st[NSTAGE][RUNS], tot[RUNS], med[NSTAGE];
        size_t peak = 0, region = 0;
        int ox = (W - pw) / 3, oy = (H - ph) / 3;
        memset(sheet, 236, (size_t)W * H);
        for (y = 0; y < ph; y++) memcpy(sheet + (size_t)(oy + y) * W + ox, panel + (size_t)y * pw, (size_t)pw);
        for (r = 0; r < RUNS + 1; r++) {
            pc_image img = {W, H, W, 1, sheet};
            pc_extract_params p;
            pc_panel out;
            stamp s;
            double t0, t1;
            memset(&p, 0, sizeof p);
            memset(&s, 0, sizeof s);
            p.progress = on_progress; p.progress_user = &s;
            t0 = now_ms();
            {
                pc_status e = pc_extract_panel(&img, pc_point_make((pc_real)(cx + ox), (pc_real)(cy + oy)), &p, NULL, &out);
                if (e != PC_OK) { fprintf(stderr, "bench_extract: %dx%d: %s\n", W, H, pc_status_str(e)); return 1; }
            }
            t1 = now_ms();
            if (r == 0) { pc_panel_free(&out); continue; } /* warm-up */
            s.t[0] = t0; s.t[7] = t1;
            for (k = 1; k <= 6; k++) {
                int nx = k + 1;
                while (nx < 7 && !s.seen[nx]) nx++;
                st[k][r - 1] = s.seen[k] ? s.t[nx] - s.t[k] : 0;
            }
            tot[r - 1] = t1 - t0;
            peak = out.diag.peak_memory;
            region = (size_t)out.diag.region_w * out.diag.region_h;
            pc_panel_free(&out);
        }
        for (k = 1; k <= 6; k++) med[k] = median(st[k], RUNS);
        totals[si] = median(tot, RUNS);
        printf("%4dx%-5d %8.1f %8.1f %8.1f %8.1f %8.1f %8.1f %9.1f %10.1f %12zu\n", W, H, med[1], med[2], med[3],
               med[4], med[5], med[6], totals[si], peak / 1048576.0, region);
        printf("           peak / region px = %.1f bytes\n", region ? (double)peak / region : 0);
        free(sheet);
    }
    printf("time ratio 3500x5000 / 1000x1400 = %.2f (sheet area ratio %.1f)\n", totals[1] / totals[0],
           3500.0 * 5000 / (1000.0 * 1400));
    (void)names;
    stbi_image_free(panel);
    return 0;
}
