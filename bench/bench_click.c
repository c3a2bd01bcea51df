/* bench_click.c - one click on a sheet, timed stage by stage, in a loop.

   bench_click [--kept | --block MB] [--runs N] [--jobs N] sheet.png x y

   Runs pc_extract_panel at (x, y) N times (default 9) in one process and
   prints the median time of each stage (from the progress callback: a
   stage ends when the next one reports) and of the whole call, and the page
   faults of each run (getrusage). Memory, three ways:
     (default)   the C library's malloc, as an app that passes no allocator;
     --kept      the same, after mallopt(M_TRIM_THRESHOLD, 1 GB) and
                 mallopt(M_MMAP_THRESHOLD, 32 MB) (glibc only): the heap is
                 never given back, so a run touches no fresh pages;
     --block MB  a pc_block_allocator over one block of MB megabytes,
                 touched before the first run.
   A single run (--runs 1) in a fresh process is the cold case. --jobs N
   hands the extraction a "parallel for" (pc_extract_params.parallel) over a
   pool of N threads (tests/pct_pool.h), started before the first run.

   Build from the repository root (GNU C mode, as bench/README.md's
   figures: gcc contracts a * b + c into FMAs there, about 6 % faster than
   -std=c99, which keeps them apart):
     cc -O3 -march=x86-64-v3 -I. -isystem /usr/include/stb \
        bench/bench_click.c panelcut.c -lm -pthread -o bench_click */
#define _POSIX_C_SOURCE 200809L
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#include <stb_image.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/resource.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include "panelcut.h"
#include "bench_stages.h"
#include "../tests/pct_pool.h"

#define MAX_RUNS 101
#define N_STAGES 6

static long minor_faults(void)
{
    struct rusage u;
    getrusage(RUSAGE_SELF, &u);
    return u.ru_minflt;
}

int main(int argc, char **argv)
{
    static const char *names[N_STAGES] = { "rough", "gvf", "snake", "refine", "darts", "bezier" };
    static double t_stage[N_STAGES][MAX_RUNS], t_total[MAX_RUNS];
    int runs = 9, kept = 0, i = 1, r, k, w, h, c, jobs = 1;
    pool pl;
    size_t block_mb = 0;
    unsigned char *grey, *block = NULL;
    pc_block_allocator ba;
    pc_allocator alloc;
    pc_image img;
    pc_point click;
    for (; i < argc && argv[i][0] == '-'; i++) {
        if (!strcmp(argv[i], "--kept")) kept = 1;
        else if (!strcmp(argv[i], "--block") && i + 1 < argc) block_mb = (size_t)atol(argv[++i]);
        else if (!strcmp(argv[i], "--runs") && i + 1 < argc) runs = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--jobs") && i + 1 < argc) jobs = atoi(argv[++i]);
        else break;
    }
    if (argc - i != 3 || runs < 1 || runs > MAX_RUNS || jobs < 1 || jobs > POOL_MAX) {
        fprintf(stderr, "usage: bench_click [--kept | --block MB] [--runs N (1..%d)] [--jobs N (1..%d)] sheet.png x y\n",
                MAX_RUNS, POOL_MAX);
        return 2;
    }
    if (kept) {
#if defined(__GLIBC__)
        mallopt(M_TRIM_THRESHOLD, 1 << 30);
        mallopt(M_MMAP_THRESHOLD, 32 << 20);
#else
        fprintf(stderr, "bench_click: --kept needs glibc; running with the default malloc\n");
#endif
    }
    grey = stbi_load(argv[i], &w, &h, &c, 1);
    if (!grey) { fprintf(stderr, "bench_click: cannot read %s\n", argv[i]); return 1; }
    if (block_mb) {
        block = (unsigned char *)malloc(block_mb << 20);
        if (!block) { fprintf(stderr, "bench_click: no %zu MB block\n", block_mb); return 1; }
        memset(block, 1, block_mb << 20);
    }
    img.data = grey; img.width = w; img.height = h; img.stride = w; img.channels = 1;
    click = pc_point_make((pc_real)atof(argv[i + 1]), (pc_real)atof(argv[i + 2]));
    if (jobs > 1) pool_start(&pl, jobs);
    for (r = 0; r < runs; r++) {
        stamp s;
        pc_extract_params p;
        pc_panel pn;
        pc_status st;
        double t0, t1;
        long f0;
        memset(&s, 0, sizeof s);
        memset(&p, 0, sizeof p);
        p.progress = on_progress;
        p.progress_user = &s;
        if (jobs > 1) p.parallel = pool_parallel(&pl);
        if (block) alloc = pc_block_allocator_init(&ba, block, block_mb << 20);
        f0 = minor_faults();
        t0 = now_ms();
        st = pc_extract_panel(&img, click, &p, block ? &alloc : NULL, &pn);
        t1 = now_ms();
        if (st != PC_OK) { fprintf(stderr, "bench_click: %s\n", pc_status_str(st)); return 1; }
        /* a stage that did not report took no time */
        s.t[0] = t0;
        for (k = 1; k <= N_STAGES; k++) if (!s.seen[k]) s.t[k] = s.t[k - 1];
        s.t[N_STAGES + 1] = t1;
        for (k = 0; k < N_STAGES; k++) t_stage[k][r] = s.t[k + 2] - s.t[k + 1];
        t_total[r] = t1 - t0;
        if (r == 0)
            printf("region %dx%d, %d GVF and %d snake iterations, %d segments, peak %.1f MB\n",
                   pn.diag.region_w, pn.diag.region_h, pn.diag.gvf_iterations, pn.diag.snake_iterations,
                   pn.diag.bezier_segments, (double)pn.diag.peak_memory / 1e6);
        printf("run %d: %.1f ms, %ld page faults\n", r, t_total[r], minor_faults() - f0);
        if (!block) pc_panel_free(&pn);
    }
    printf("median of %d, ms:", runs);
    for (k = 0; k < N_STAGES; k++) printf(" %s %.1f", names[k], median(t_stage[k], runs));
    printf(" total %.1f\n", median(t_total, runs));
    if (jobs > 1) pool_stop(&pl);
    stbi_image_free(grey);
    free(block);
    return 0;
}
