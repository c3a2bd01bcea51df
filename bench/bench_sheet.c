/* bench_sheet.c - whole-sheet time (pc_find_panels): charlie-m36-multi1
   (8 panels, 3092 x 4364) pasted on paper into a 3500 x 5000 sheet; how the
   time grows with the number of panels (panels erased from the sheet: 1, 2,
   4, 8 left) and with the sheet's area (the same 8 panels on 3500 x 5000,
   5000 x 7000, 7000 x 10000). Seeding alone (seeds_only) and the whole call.
   Not a test: it prints medians of RUNS runs. With `--jobs N` it also runs
   the 3500 x 5000 sheet with its panels' extractions on N pthreads
   (pc_sheet_params.parallel) and on one, in wall time. Build with -pthread. */
#define _POSIX_C_SOURCE 200809L
#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <pthread.h>
#include "panelcut.h"

#define RUNS 3

static double now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t); /* CPU time: the bench machine is shared */
    return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

static int cmp(const void *a, const void *b);

static double wall_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

/* a "parallel for" on pthreads: jobs threads take indexes in turn */
typedef struct runner { int jobs, next, n; pthread_mutex_t lock; pc_job_fn job; void *ctx; } runner;
static void *runner_worker(void *arg)
{
    runner *r = (runner *)arg;
    for (;;) {
        int i;
        pthread_mutex_lock(&r->lock);
        i = r->next < r->n ? r->next++ : -1;
        pthread_mutex_unlock(&r->lock);
        if (i < 0) return NULL;
        r->job(r->ctx, i);
    }
}
static void runner_run(void *user, int n, pc_job_fn job, void *ctx)
{
    runner *r = (runner *)user;
    pthread_t th[64];
    int k = 0;
    r->next = 0; r->n = n; r->job = job; r->ctx = ctx;
    while (k < r->jobs - 1 && k < 64 && pthread_create(&th[k], NULL, runner_worker, r) == 0) k++;
    runner_worker(r);
    while (k-- > 0) pthread_join(th[k], NULL);
}

static void run_jobs(const unsigned char *px, int W, int H, int jobs)
{
    double t[RUNS]; int r, n = 0;
    pc_image img; pc_sheet_params p; pc_panel *pans; pc_sheet_result info; runner rn;
    img.width = W; img.height = H; img.stride = W; img.channels = 1; img.data = px;
    memset(&p, 0, sizeof p);
    rn.jobs = jobs;
    pthread_mutex_init(&rn.lock, NULL);
    if (jobs > 1) { p.parallel.run = runner_run; p.parallel.user = &rn; }
    for (r = 0; r < RUNS; r++) {
        double t0 = wall_ms();
        pc_status st = pc_find_panels(&img, &p, NULL, &pans, &n, &info);
        t[r] = wall_ms() - t0;
        if (st != PC_OK) { printf("jobs %d: %s\n", jobs, pc_status_str(st)); return; }
        pc_sheet_free(pans, n, &info);
    }
    pthread_mutex_destroy(&rn.lock);
    qsort(t, RUNS, sizeof *t, cmp);
    printf("charlie-multi1 on 3500x5000, %2d panels, %d thread%s: %8.0f ms wall\n", n, jobs, jobs > 1 ? "s" : " ", t[RUNS / 2]);
}

static int cmp(const void *a, const void *b)
{ double x = *(const double *)a, y = *(const double *)b; return x < y ? -1 : x > y; }

static unsigned char *paper(int w, int h)
{
    unsigned char *p = (unsigned char *)malloc((size_t)w * h);
    unsigned s = 12345u; size_t i;
    for (i = 0; i < (size_t)w * h; i++) { s = s * 1103515245u + 12345u; p[i] = (unsigned char)(209 + ((s >> 16) % 13)); }
    return p;
}

static void paste(unsigned char *dst, int W, const unsigned char *src, int w, int h, int ox, int oy)
{ int y; for (y = 0; y < h; y++) memcpy(dst + (size_t)(y + oy) * W + ox, src + (size_t)y * w, (size_t)w); }

static void run(const char *what, const unsigned char *px, int W, int H, int seeds_only)
{
    double t[RUNS]; int r, n = 0;
    pc_image img; pc_sheet_params p; pc_panel *pans; pc_sheet_result info;
    img.width = W; img.height = H; img.stride = W; img.channels = 1; img.data = px;
    memset(&p, 0, sizeof p);
    p.seeds_only = seeds_only;
    for (r = 0; r < RUNS; r++) {
        double t0 = now_ms();
        pc_status st = pc_find_panels(&img, &p, NULL, &pans, &n, &info);
        t[r] = now_ms() - t0;
        if (st != PC_OK) { printf("%s: %s\n", what, pc_status_str(st)); return; }
        pc_sheet_free(pans, n, &info);
    }
    qsort(t, RUNS, sizeof *t, cmp);
    printf("%-34s %5d x %5d  %2d panels  %-8s %8.0f ms\n", what, W, H, n, seeds_only ? "seeding" : "total", t[RUNS / 2]);
}

int main(int argc, char **argv)
{
    int w, h, c, k, i, jobs = argc > 2 && !strcmp(argv[1], "--jobs") ? atoi(argv[2]) : 0;
    unsigned char *src = stbi_load("fixtures/patterns-dev/charlie-m36-multi1.png", &w, &h, &c, 1);
    static const int sizes[3][2] = {{3500, 5000}, {5000, 7000}, {7000, 10000}};
    pc_image img; pc_sheet_params p; pc_panel *pans; pc_sheet_result info; int n;
    if (!src) { printf("fixture missing\n"); return 2; }
    if (jobs > 1) {   /* threads: the 8-panel sheet, wall time, N threads and one */
        unsigned char *s = paper(3500, 5000);
        paste(s, 3500, src, w, h, (3500 - w) / 2, (5000 - h) / 2);
        run_jobs(s, 3500, 5000, 1);
        run_jobs(s, 3500, 5000, jobs);
        free(s);
        stbi_image_free(src);
        return 0;
    }
    for (k = 0; k < 3; k++) {
        int W = sizes[k][0], H = sizes[k][1];
        unsigned char *s = paper(W, H);
        char what[64];
        paste(s, W, src, w, h, (W - w) / 2, (H - h) / 2);
        snprintf(what, sizeof what, "charlie-multi1 on %dx%d", W, H);
        run(what, s, W, H, 1);
        run(what, s, W, H, 0);
        free(s);
    }
    /* fewer panels: erase the seeds' boxes (in reading order, from the end) */
    img.width = w; img.height = h; img.stride = w; img.channels = 1; img.data = src;
    memset(&p, 0, sizeof p); p.seeds_only = 1;
    if (pc_find_panels(&img, &p, NULL, &pans, &n, &info) != PC_OK) return 1;
    for (k = 4; k >= 1; k /= 2) {
        unsigned char *s = paper(3500, 5000), *cut = (unsigned char *)malloc((size_t)w * h);
        char what[64];
        memcpy(cut, src, (size_t)w * h);
        for (i = k; i < n; i++) {
            int x, y;
            for (y = info.boxes[i].seed_y0 - 3; y <= info.boxes[i].seed_y1 + 3; y++)
                for (x = info.boxes[i].seed_x0 - 3; x <= info.boxes[i].seed_x1 + 3; x++)
                    if (x >= 0 && y >= 0 && x < w && y < h) cut[(size_t)y * w + x] = 215;
        }
        paste(s, 3500, cut, w, h, (3500 - w) / 2, (5000 - h) / 2);
        snprintf(what, sizeof what, "first %d panels kept", k);
        run(what, s, 3500, 5000, 0);
        free(s); free(cut);
    }
    pc_sheet_free(pans, n, &info);
    stbi_image_free(src);
    return 0;
}
