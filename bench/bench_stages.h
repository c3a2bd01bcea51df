/* bench_stages.h - what bench_extract.c and bench_click.c share: a
   monotonic clock, the progress callback that stamps when each stage of
   pc_extract_panel starts, and medians. Each program includes it once. */
#ifndef BENCH_STAGES_H
#define BENCH_STAGES_H
#include <stdlib.h>
#include <time.h>

#define NSTAGE 8 /* stamps 1..6: PC_STAGE_ROUGH .. PC_STAGE_BEZIER; 0 and 7 for the caller */

static double now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

typedef struct stamp { double t[NSTAGE]; int seen[NSTAGE]; } stamp;

static int on_progress(void *user, int stage, int done, int total)
{
    stamp *s = (stamp *)user;
    (void)done; (void)total;
    if (stage > 0 && stage < NSTAGE && !s->seen[stage]) { s->seen[stage] = 1; s->t[stage] = now_ms(); }
    return 0;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double median(double *v, int n) { qsort(v, (size_t)n, sizeof *v, cmp); return v[n / 2]; }

#endif
