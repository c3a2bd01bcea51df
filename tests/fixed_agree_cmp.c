/* fixed_agree_cmp.c - the comparison of `make fixed-agree` (issue 6): reads the
   outlines the float and the fixed build of tests/fixed_agree_tool.c wrote
   for the same sheets and prints, per panel, how far the fixed outline is
   from the float one, then the totals.

   Per panel (both extractions ok): the distances from every fixed sample to
   the float outline and from every float sample to the fixed outline (closed
   polylines, tests/pct_eval.h), pooled: "mean" is their mean, "max" their
   maximum (the Hausdorff distance). Darts agree when both builds found the
   same number and the apexes pair one-to-one within --dart-tol (1 px). The
   truth columns are each build's mean_t2p against the sheet's ground truth.

   A panel fails when its status differs between the builds, its mean is over
   --mean (0.25 px), its max over --max (1 px), or its darts differ. Ends
   with "fixed-agree: N panels, N agree, N fail" and exits 1 when any failed,
   2 on usage or I/O errors.
   Usage: fixed_agree_cmp FLOAT.txt FIXED.txt [--mean M] [--max M] [--dart-tol T] */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "pct_eval.h"

typedef struct Block {
    char sheet[128], name[128], status[64];
    int n, nd;
    double truth, ms, peak;
    pct_pt *p, *d;
} Block;

static void block_free(Block *b) { free(b->p); free(b->d); memset(b, 0, sizeof *b); }

/* Reads the next panel block; 1 read, 0 end of file, -1 malformed. */
static int block_read(FILE *f, Block *b)
{
    char line[512];
    int k;
    memset(b, 0, sizeof *b);
    for (;;) {
        if (!fgets(line, sizeof line, f)) return 0;
        if (!strncmp(line, "panel ", 6)) break;
        if (!strncmp(line, "build ", 6)) continue;
        return -1;
    }
    if (sscanf(line, "panel %127s %127s %63s %d %d %lf %lf %lf", b->sheet, b->name, b->status, &b->n, &b->nd, &b->truth, &b->ms,
               &b->peak) < 7 || b->n < 0 || b->nd < 0) return -1;
    b->p = (pct_pt *)malloc(((size_t)b->n + 1) * sizeof *b->p);
    b->d = (pct_pt *)malloc(((size_t)b->nd + 1) * sizeof *b->d);
    if (!b->p || !b->d) return -1;
    for (k = 0; k < b->n; k++)
        if (!fgets(line, sizeof line, f) || sscanf(line, "p %lf %lf", &b->p[k].x, &b->p[k].y) != 2) return -1;
    for (k = 0; k < b->nd; k++)
        if (!fgets(line, sizeof line, f) || sscanf(line, "d %lf %lf", &b->d[k].x, &b->d[k].y) != 2) return -1;
    return 1;
}

int main(int argc, char **argv)
{
    double lim_mean = 0.25, lim_max = 1.0, dart_tol = 1.0;
    const char *fa = NULL, *fb = NULL;
    FILE *A, *B;
    int i, panels = 0, both_ok = 0, agree = 0, fail = 0, st_diff = 0, dart_diff = 0, over_mean = 0, over_max = 0;
    int truth_n = 0;
    double peak_max = 0, peak_sum = 0;
    char peak_at[260] = "-";
    double sum_mean = 0, worst_mean = 0, worst_max = 0, sum_truth_a = 0, sum_truth_b = 0, ms_a = 0, ms_b = 0;
    char worst_mean_at[260] = "-", worst_max_at[260] = "-";
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--mean") && i + 1 < argc) lim_mean = atof(argv[++i]);
        else if (!strcmp(argv[i], "--max") && i + 1 < argc) lim_max = atof(argv[++i]);
        else if (!strcmp(argv[i], "--dart-tol") && i + 1 < argc) dart_tol = atof(argv[++i]);
        else if (!fa) fa = argv[i];
        else if (!fb) fb = argv[i];
        else fa = NULL, fb = NULL, i = argc;
    }
    if (!fa || !fb) { fprintf(stderr, "usage: fixed_agree_cmp FLOAT.txt FIXED.txt [--mean M] [--max M] [--dart-tol T]\n"); return 2; }
    A = fopen(fa, "r"); B = fopen(fb, "r");
    if (!A || !B) { fprintf(stderr, "fixed_agree_cmp: cannot read %s\n", !A ? fa : fb); return 2; }
    printf("%-22s %-22s %-8s %-8s %6s %6s %6s %5s  %s\n", "sheet", "panel", "float", "fixed", "mean", "max",
           "darts", "", "truth mean_t2p float/fixed");
    for (;;) {
        Block a, b;
        int ra = block_read(A, &a), rb = block_read(B, &b), bad = 0, dok = 1, ok_a, ok_b;
        double mean = -1, mx = -1;
        if (ra == 0 && rb == 0) break;
        if (ra < 0 || rb < 0 || ra != rb || strcmp(a.sheet, b.sheet) || strcmp(a.name, b.name)) {
            fprintf(stderr, "fixed_agree_cmp: the files do not list the same panels (near %s %s / %s %s)\n",
                    ra > 0 ? a.sheet : "?", ra > 0 ? a.name : "?", rb > 0 ? b.sheet : "?", rb > 0 ? b.name : "?");
            block_free(&a); block_free(&b);
            return 2;
        }
        panels++;
        ms_a += a.ms; ms_b += b.ms;
        peak_sum += b.peak;
        if (b.peak > peak_max) { peak_max = b.peak; snprintf(peak_at, sizeof peak_at, "%s %s", b.sheet, b.name); }
        ok_a = !strcmp(a.status, "ok") && a.n > 0; ok_b = !strcmp(b.status, "ok") && b.n > 0;
        if (strcmp(a.status, b.status)) { st_diff++; bad = 1; }
        if (ok_a && ok_b) {
            double *d = (double *)malloc(((size_t)a.n + b.n) * sizeof *d), s = 0;
            int k;
            both_ok++;
            if (!d || pct_dists(b.p, b.n, a.p, a.n, d) || pct_dists(a.p, a.n, b.p, b.n, d + b.n)) {
                fprintf(stderr, "fixed_agree_cmp: out of memory\n"); return 2;
            }
            mx = 0;
            for (k = 0; k < a.n + b.n; k++) { s += d[k]; if (d[k] > mx) mx = d[k]; }
            mean = s / (a.n + b.n);
            free(d);
            dok = a.nd == b.nd && pct_match_darts(a.d, a.nd, b.d, b.nd, dart_tol) == a.nd;
            if (!dok) { dart_diff++; bad = 1; }
            if (mean > lim_mean) { over_mean++; bad = 1; }
            if (mx > lim_max) { over_max++; bad = 1; }
            sum_mean += mean;
            if (mean > worst_mean) { worst_mean = mean; snprintf(worst_mean_at, sizeof worst_mean_at, "%s %s", a.sheet, a.name); }
            if (mx > worst_max) { worst_max = mx; snprintf(worst_max_at, sizeof worst_max_at, "%s %s", a.sheet, a.name); }
            if (a.truth >= 0 && b.truth >= 0) { sum_truth_a += a.truth; sum_truth_b += b.truth; truth_n++; }
        }
        if (bad) fail++; else agree++;
        if (ok_a && ok_b)
            printf("%-22s %-22s %-8s %-8s %6.3f %6.3f %2d/%-3d %-5s  %.3f/%.3f%s\n", a.sheet, a.name, a.status, b.status,
                   mean, mx, a.nd, b.nd, dok ? "" : "DIFF", a.truth, b.truth, bad ? "  FAIL" : "");
        else
            printf("%-22s %-22s %-8.8s %-8.8s %6s %6s %2d/%-3d %-5s  -%s\n", a.sheet, a.name, a.status, b.status,
                   "-", "-", a.nd, b.nd, "", bad ? "  FAIL" : "");
        block_free(&a); block_free(&b);
    }
    fclose(A); fclose(B);
    printf("totals: %d panels, %d extracted by both builds, %d status differences\n", panels, both_ok, st_diff);
    if (both_ok) {
        printf("  fixed vs float outline: mean of per-panel means %.4f px (worst %.4f px, %s), largest max %.4f px (%s)\n",
               sum_mean / both_ok, worst_mean, worst_mean_at, worst_max, worst_max_at);
        printf("  panels over %.2f px mean: %d, over %.2f px max: %d, dart sets differing (%.1f px): %d\n",
               lim_mean, over_mean, lim_max, over_max, dart_tol, dart_diff);
    }
    if (truth_n)
        printf("  mean_t2p against the truth (panels both builds extracted): float %.4f px, fixed %.4f px\n",
               sum_truth_a / truth_n, sum_truth_b / truth_n);
    printf("  extraction time: float %.1f s, fixed %.1f s (ratio %.2f)\n", ms_a / 1000, ms_b / 1000, ms_a > 0 ? ms_b / ms_a : 0);
    if (panels)
        printf("  fixed build's peak heap per extraction: mean %.1f MB, largest %.1f MB (%s)\n",
               peak_sum / panels / 1048576.0, peak_max / 1048576.0, peak_at);
    printf("fixed-agree: %d panels, %d agree, %d fail\n", panels, agree, fail);
    return fail ? 1 : 0;
}
