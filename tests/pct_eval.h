/* pct_eval.h - ground-truth sheets and the scores of patterns-dev (header-only,
   every function static inline; doubles throughout, independent of pc_real).

   Ground truth: pct_sheet_load() reads a sheet JSON of the patterns-dev format
   (image, width, height, px_per_mm, edge, panels[name, edge, click, outline,
   darts[apex, legs], landmarks], all_panels).

   Metric definitions (per panel; T = the true outline samples, the outline
   vertices; P = the predicted samples, pc_panel_sample at 0.5 px; both are
   closed polylines, last point joined to the first):
     d(q, X)      distance from point q to the closed polyline X: the minimum
                  over X's segments of the point-to-segment distance.
     t2p[i]       = d(T_i, P) for every true sample; p2t[j] = d(P_j, T).
     mean_t2p     mean of t2p.                      mean_p2t  mean of p2t.
     mean_sym     mean of t2p and p2t pooled (all |T| + |P| distances).
     p95_t2p      95th percentile of t2p; p95_sym of the pooled distances.
                  Percentile q of n values = the ceil(q n)-th smallest
                  (nearest rank; index ceil(q n) - 1 of the sorted list).
     hausdorff    max(max t2p, max p2t).
     darts        pairs (true apex, predicted apex) closer than the tolerance
                  are taken greedily, nearest first, one-to-one; darts_found
                  = pairs taken (tolerance PCT_DART_TOL = 2 px, as the task
                  brief; darts_found3 with the README's 3 px); false_darts =
                  predicted darts not paired (2 px; false_darts3 at 3 px);
                  dart recall = darts_found / darts_true (1 when no true dart).
   Pairing several predicted panels with the true ones (pct_pair_panels): all
   (true, predicted) pairs by mean_t2p, taken greedily smallest first,
   one-to-one; true panels left over are missed, predicted ones extra.
   Sheet / set aggregation (pct_agg): the mean of each metric over the panels
   scored (missed panels are not in the means, they are counted), the worst
   panel (largest mean_sym), darts found / true summed, false darts summed.

   Distances use a uniform grid of segment buckets (pct_seggrid), each query a
   ring search outward from the query's cell that stops once no unvisited
   cell can hold a nearer segment: exact, and about O(1) per query. */
#ifndef PCT_EVAL_H
#define PCT_EVAL_H
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "pct_json.h"

#define PCT_DART_TOL 2.0
#define PCT_DART_TOL_README 3.0

typedef struct pct_pt { double x, y; } pct_pt;
typedef struct pct_dart { pct_pt apex, legs[2]; } pct_dart;
typedef struct pct_landmark { char name[48]; pct_pt p; } pct_landmark;

typedef struct pct_tpanel {
    char name[64];
    char edge[16];
    pct_pt click;
    pct_pt *outline; int n_outline;
    pct_dart *darts; int n_darts;
    pct_landmark *landmarks; int n_landmarks;
} pct_tpanel;

typedef struct pct_sheet {
    char image[256];
    int width, height;
    double px_per_mm;
    char edge[16];
    int all_panels;            /* -1 absent, 0 false, 1 true */
    pct_tpanel *panels; int n_panels;
} pct_sheet;

/* ---- geometry ------------------------------------------------------------ */
static inline double pct_seg_dist2(pct_pt q, pct_pt a, pct_pt b)
{
    double dx = b.x - a.x, dy = b.y - a.y, L = dx * dx + dy * dy, t, ex, ey;
    if (L > 0) {
        t = ((q.x - a.x) * dx + (q.y - a.y) * dy) / L;
        if (t < 0) t = 0; else if (t > 1) t = 1;
    } else t = 0;
    ex = a.x + t * dx - q.x; ey = a.y + t * dy - q.y;
    return ex * ex + ey * ey;
}

/* Brute force: distance from q to the closed polyline (n >= 1 points). */
static inline double pct_dist_brute(pct_pt q, const pct_pt *pts, int n)
{
    double best = 1e300; int i;
    if (n <= 0) return 1e300;
    if (n == 1) return sqrt(pct_seg_dist2(q, pts[0], pts[0]));
    for (i = 0; i < n; i++) {
        double d = pct_seg_dist2(q, pts[i], pts[(i + 1) % n]);
        if (d < best) best = d;
    }
    return sqrt(best);
}

/* Shoelace sum (twice the signed area; positive = clockwise on screen). */
static inline double pct_shoelace(const pct_pt *p, int n)
{
    double s = 0; int i;
    for (i = 0; i < n; i++) { int j = (i + 1) % n; s += p[i].x * p[j].y - p[j].x * p[i].y; }
    return s;
}

/* ---- segment grid ---------------------------------------------------------- */
typedef struct pct_seggrid {
    const pct_pt *pts; int n;     /* closed polyline (not copied) */
    double x0, y0, cell;
    int gw, gh;
    int *start;                   /* gw*gh + 1 offsets into idx */
    int *idx;                     /* segment indices */
} pct_seggrid;

static inline void pct_seggrid_free(pct_seggrid *g)
{ if (g) { free(g->start); free(g->idx); memset(g, 0, sizeof *g); } }

/* Visits the cells a segment may touch: row by row, the x range of the part
   of the segment inside that row (plus one cell of slack for rounding). */
static inline void pct_seggrid_cells(const pct_seggrid *g, int s, int *count, int *fill, int *pos)
{
    pct_pt a = g->pts[s], b = g->pts[(s + 1) % g->n];
    double ay = (a.y - g->y0) / g->cell, by = (b.y - g->y0) / g->cell;
    double ax = (a.x - g->x0) / g->cell, bx = (b.x - g->x0) / g->cell;
    int r0 = (int)floor(ay < by ? ay : by), r1 = (int)floor(ay < by ? by : ay), r;
    if (r0 < 0) r0 = 0;
    if (r1 > g->gh - 1) r1 = g->gh - 1;
    for (r = r0; r <= r1; r++) {
        double ylo = r, yhi = r + 1.0, xa, xb, c0, c1;
        int k0, k1, k;
        if (by != ay) {
            double t0 = (ylo - ay) / (by - ay), t1 = (yhi - ay) / (by - ay), tt;
            if (t0 > t1) { tt = t0; t0 = t1; t1 = tt; }
            if (t0 < 0) t0 = 0;
            if (t1 > 1) t1 = 1;
            xa = ax + t0 * (bx - ax); xb = ax + t1 * (bx - ax);
        } else { xa = ax; xb = bx; }
        c0 = xa < xb ? xa : xb; c1 = xa < xb ? xb : xa;
        k0 = (int)floor(c0) - 1; k1 = (int)floor(c1) + 1;
        if (k0 < 0) k0 = 0;
        if (k1 > g->gw - 1) k1 = g->gw - 1;
        for (k = k0; k <= k1; k++) {
            int c = r * g->gw + k;
            if (count) count[c]++;
            else { g->idx[pos[c]++] = s; (void)fill; }
        }
    }
}

/* Builds the grid over a closed polyline of n >= 1 points. 0 on success. */
static inline int pct_seggrid_build(pct_seggrid *g, const pct_pt *pts, int n)
{
    double xmin = 1e300, ymin = 1e300, xmax = -1e300, ymax = -1e300, len = 0, cell, area;
    int i, c, ncell, *pos;
    memset(g, 0, sizeof *g);
    if (!pts || n < 1) return -1;
    for (i = 0; i < n; i++) {
        pct_pt a = pts[i], b = pts[(i + 1) % n];
        if (!(a.x == a.x) || !(a.y == a.y) || fabs(a.x) > 1e12 || fabs(a.y) > 1e12) return -1;
        if (a.x < xmin) xmin = a.x;
        if (a.x > xmax) xmax = a.x;
        if (a.y < ymin) ymin = a.y;
        if (a.y > ymax) ymax = a.y;
        len += sqrt((b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y));
    }
    /* cell: at least twice the mean segment, and no more than ~4n cells */
    area = (xmax - xmin + 1e-9) * (ymax - ymin + 1e-9);
    cell = 2.0 * len / n;
    if (cell * cell * 4.0 * n < area) cell = sqrt(area / (4.0 * n));
    if (!(cell > 1e-9)) cell = 1.0;
    g->pts = pts; g->n = n; g->cell = cell;
    g->x0 = xmin; g->y0 = ymin;
    g->gw = (int)((xmax - xmin) / cell) + 1;
    g->gh = (int)((ymax - ymin) / cell) + 1;
    if (g->gw < 1) g->gw = 1;
    if (g->gh < 1) g->gh = 1;
    ncell = g->gw * g->gh;
    g->start = (int *)calloc((size_t)ncell + 1, sizeof(int));
    if (!g->start) return -1;
    for (i = 0; i < n; i++) pct_seggrid_cells(g, i, g->start + 1, NULL, NULL);
    for (c = 0; c < ncell; c++) g->start[c + 1] += g->start[c];
    g->idx = (int *)malloc(((size_t)g->start[ncell] + 1) * sizeof(int));
    pos = (int *)malloc((size_t)ncell * sizeof(int));
    if (!g->idx || !pos) { free(pos); pct_seggrid_free(g); return -1; }
    memcpy(pos, g->start, (size_t)ncell * sizeof(int));
    for (i = 0; i < n; i++) pct_seggrid_cells(g, i, NULL, NULL, pos);
    free(pos);
    return 0;
}

/* Exact distance from q to the polyline of the grid (segment index in *seg). */
static inline double pct_seggrid_dist(const pct_seggrid *g, pct_pt q, int *seg)
{
    double best = 1e300, fx = (q.x - g->x0) / g->cell, fy = (q.y - g->y0) / g->cell;
    int cx = (int)floor(fx), cy = (int)floor(fy), k, bs = -1;
    if (g->n == 1) { if (seg) *seg = 0; return sqrt(pct_seg_dist2(q, g->pts[0], g->pts[0])); }
    if (!(fx == fx) || !(fy == fy)) { if (seg) *seg = -1; return 1e300; }
    if (fx < 0) cx = 0; else if (cx > g->gw - 1) cx = g->gw - 1;
    if (fy < 0) cy = 0; else if (cy > g->gh - 1) cy = g->gh - 1;
    for (k = 0;; k++) {
        int x0 = cx - k, x1 = cx + k, y0 = cy - k, y1 = cy + k, x, y, any = 0;
        double lb = 1e300, d;
        for (y = y0; y <= y1; y++) {
            int step = (y == y0 || y == y1) ? 1 : x1 - x0;
            if (y < 0 || y >= g->gh) continue;
            if (step == 0) step = 1;
            for (x = x0; x <= x1; x += step) {
                int c, j;
                if (x < 0 || x >= g->gw) continue;
                c = y * g->gw + x;
                for (j = g->start[c]; j < g->start[c + 1]; j++) {
                    int s = g->idx[j];
                    double d2 = pct_seg_dist2(q, g->pts[s], g->pts[(s + 1) % g->n]);
                    if (d2 < best) { best = d2; bs = s; }
                }
            }
        }
        /* lower bound on the distance to any cell outside the visited block */
        if (x0 > 0) { any = 1; d = q.x - (g->x0 + x0 * g->cell); if (d < 0) d = 0; if (d < lb) lb = d; }
        if (x1 < g->gw - 1) { any = 1; d = (g->x0 + (x1 + 1) * g->cell) - q.x; if (d < 0) d = 0; if (d < lb) lb = d; }
        if (y0 > 0) { any = 1; d = q.y - (g->y0 + y0 * g->cell); if (d < 0) d = 0; if (d < lb) lb = d; }
        if (y1 < g->gh - 1) { any = 1; d = (g->y0 + (y1 + 1) * g->cell) - q.y; if (d < 0) d = 0; if (d < lb) lb = d; }
        if (!any) break;
        if (best < 1e300 && lb * lb > best) break;
    }
    if (seg) *seg = bs;
    return sqrt(best);
}

/* d[i] = distance from a[i] to the closed polyline b, for all i. 0 on success. */
static inline int pct_dists(const pct_pt *a, int na, const pct_pt *b, int nb, double *d)
{
    pct_seggrid g; int i;
    if (na < 0 || nb < 1) return -1;
    if (pct_seggrid_build(&g, b, nb)) return -1;
    for (i = 0; i < na; i++) d[i] = pct_seggrid_dist(&g, a[i], NULL);
    pct_seggrid_free(&g);
    return 0;
}

static inline int pct_cmp_double(const void *a, const void *b)
{ double x = *(const double *)a, y = *(const double *)b; return x < y ? -1 : x > y; }

/* Nearest-rank percentile q (0..1) of n values (sorts v in place). */
static inline double pct_percentile(double *v, int n, double q)
{
    int k;
    if (n <= 0) return 0;
    qsort(v, (size_t)n, sizeof *v, pct_cmp_double);
    k = (int)ceil(q * n - 1e-9) - 1;
    if (k < 0) k = 0;
    if (k > n - 1) k = n - 1;
    return v[k];
}

/* ---- scores -------------------------------------------------------------- */
typedef struct pct_score {
    int ok;                       /* 1 scored; 0 not (missed / failed) */
    int n_true, n_pred;           /* samples */
    double mean_t2p, mean_p2t, mean_sym;
    double p95_t2p, p95_sym;
    double max_t2p, max_p2t, hausdorff;
    int darts_true, darts_pred;
    int darts_found, false_darts;     /* at PCT_DART_TOL (2 px) */
    int darts_found3, false_darts3;   /* at PCT_DART_TOL_README (3 px) */
} pct_score;

/* Greedy one-to-one matching of apexes within tol: nearest pairs first. */
static inline int pct_match_darts(const pct_pt *t, int nt, const pct_pt *p, int np, double tol)
{
    int i, j, m = 0, npair = 0, k;
    double *dd; int *pi, *pj, *order; char *ut, *up;
    if (nt <= 0 || np <= 0) return 0;
    dd = (double *)malloc((size_t)nt * np * sizeof *dd);
    pi = (int *)malloc((size_t)nt * np * sizeof *pi);
    pj = (int *)malloc((size_t)nt * np * sizeof *pj);
    order = (int *)malloc((size_t)nt * np * sizeof *order);
    ut = (char *)calloc((size_t)nt, 1); up = (char *)calloc((size_t)np, 1);
    if (dd && pi && pj && order && ut && up) {
        for (i = 0; i < nt; i++) for (j = 0; j < np; j++) {
            double d = hypot(t[i].x - p[j].x, t[i].y - p[j].y);
            if (d <= tol) { dd[npair] = d; pi[npair] = i; pj[npair] = j; order[npair] = npair; npair++; }
        }
        /* insertion sort by distance (few darts) */
        for (i = 1; i < npair; i++) {
            int o = order[i];
            for (k = i - 1; k >= 0 && dd[order[k]] > dd[o]; k--) order[k + 1] = order[k];
            order[k + 1] = o;
        }
        for (k = 0; k < npair; k++) {
            int o = order[k];
            if (!ut[pi[o]] && !up[pj[o]]) { ut[pi[o]] = 1; up[pj[o]] = 1; m++; }
        }
    }
    free(dd); free(pi); free(pj); free(order); free(ut); free(up);
    return m;
}

/* Scores one predicted panel (closed polyline pred of np points, dart apexes
   papex) against one true panel. 0 on success (s->ok = 1). */
static inline int pct_score_panel(const pct_tpanel *t, const pct_pt *pred, int np,
                           const pct_pt *papex, int n_papex, pct_score *s)
{
    double *d, *pool, sum_t = 0, sum_p = 0;
    int i, nt = t->n_outline;
    pct_pt *tap;
    memset(s, 0, sizeof *s);
    s->darts_true = t->n_darts; s->darts_pred = n_papex;
    s->false_darts = n_papex; s->false_darts3 = n_papex;
    if (nt < 1 || np < 1) return -1;
    d = (double *)malloc(((size_t)nt + np) * sizeof *d);
    pool = (double *)malloc(((size_t)nt + np) * sizeof *pool);
    if (!d || !pool) { free(d); free(pool); return -1; }
    if (pct_dists(t->outline, nt, pred, np, d) || pct_dists(pred, np, t->outline, nt, d + nt)) {
        free(d); free(pool); return -1;
    }
    for (i = 0; i < nt; i++) { sum_t += d[i]; if (d[i] > s->max_t2p) s->max_t2p = d[i]; }
    for (i = nt; i < nt + np; i++) { sum_p += d[i]; if (d[i] > s->max_p2t) s->max_p2t = d[i]; }
    s->n_true = nt; s->n_pred = np;
    s->mean_t2p = sum_t / nt; s->mean_p2t = sum_p / np;
    s->mean_sym = (sum_t + sum_p) / (nt + np);
    s->hausdorff = s->max_t2p > s->max_p2t ? s->max_t2p : s->max_p2t;
    memcpy(pool, d, ((size_t)nt + np) * sizeof *pool);
    s->p95_t2p = pct_percentile(d, nt, 0.95);
    s->p95_sym = pct_percentile(pool, nt + np, 0.95);
    free(d); free(pool);
    tap = (pct_pt *)malloc(((size_t)t->n_darts + 1) * sizeof *tap);
    if (!tap) return -1;
    for (i = 0; i < t->n_darts; i++) tap[i] = t->darts[i].apex;
    s->darts_found = pct_match_darts(tap, t->n_darts, papex, n_papex, PCT_DART_TOL);
    s->darts_found3 = pct_match_darts(tap, t->n_darts, papex, n_papex, PCT_DART_TOL_README);
    s->false_darts = n_papex - s->darts_found;
    s->false_darts3 = n_papex - s->darts_found3;
    free(tap);
    s->ok = 1;
    return 0;
}

/* A predicted panel, for pairing. */
typedef struct pct_ppanel { pct_pt *outline; int n_outline; pct_pt *apex; int n_apex; } pct_ppanel;

/* Pairs true panels with predicted ones (greedy on mean_t2p, one-to-one):
   pair_of[i] = predicted index of true panel i, or -1 (missed). Returns the
   number of extra (unpaired) predicted panels, or -1 on failure. */
static inline int pct_pair_panels(const pct_sheet *sh, const pct_ppanel *pp, int npp, int *pair_of)
{
    int nt = sh->n_panels, i, j, k, npair = 0, used = 0;
    double *cost; int *ord; char *up;
    for (i = 0; i < nt; i++) pair_of[i] = -1;
    if (npp <= 0) return 0;
    cost = (double *)malloc((size_t)nt * npp * sizeof *cost + 1);
    ord = (int *)malloc((size_t)nt * npp * sizeof *ord + 1);
    up = (char *)calloc((size_t)npp + 1, 1);
    if (!cost || !ord || !up) { free(cost); free(ord); free(up); return -1; }
    for (i = 0; i < nt; i++) {
        const pct_tpanel *t = &sh->panels[i];
        double *d = (double *)malloc(((size_t)t->n_outline + 1) * sizeof *d);
        for (j = 0; j < npp; j++) {
            double sum = 0; int q;
            cost[i * npp + j] = 1e300;
            if (d && t->n_outline > 0 && pp[j].n_outline > 0 &&
                pct_dists(t->outline, t->n_outline, pp[j].outline, pp[j].n_outline, d) == 0) {
                for (q = 0; q < t->n_outline; q++) sum += d[q];
                cost[i * npp + j] = sum / t->n_outline;
            }
            ord[npair++] = i * npp + j;
        }
        free(d);
    }
    for (k = 1; k < npair; k++) {
        int o = ord[k], m;
        for (m = k - 1; m >= 0 && cost[ord[m]] > cost[o]; m--) ord[m + 1] = ord[m];
        ord[m + 1] = o;
    }
    for (k = 0; k < npair; k++) {
        int o = ord[k]; i = o / npp; j = o % npp;
        if (cost[o] >= 1e300) break;
        if (pair_of[i] < 0 && !up[j]) { pair_of[i] = j; up[j] = 1; used++; }
    }
    free(cost); free(ord); free(up);
    return npp - used;
}

/* ---- aggregation --------------------------------------------------------- */
typedef struct pct_agg {
    int panels, scored, missed;
    double sum_mean_t2p, sum_mean_sym, sum_p95_t2p, sum_p95_sym, sum_hausdorff;
    int darts_true, darts_found, darts_found3, false_darts, false_darts3;
    double worst_mean_sym; int worst_index;   /* index given to pct_agg_add */
} pct_agg;

static inline void pct_agg_init(pct_agg *a) { memset(a, 0, sizeof *a); a->worst_index = -1; a->worst_mean_sym = -1; }
/* Adds one panel's score (s->ok == 0 counts as missed; its true darts still count). */
static inline void pct_agg_add(pct_agg *a, const pct_score *s, int darts_true, int index)
{
    a->panels++;
    a->darts_true += darts_true;
    if (!s || !s->ok) { a->missed++; return; }
    a->scored++;
    a->sum_mean_t2p += s->mean_t2p; a->sum_mean_sym += s->mean_sym;
    a->sum_p95_t2p += s->p95_t2p; a->sum_p95_sym += s->p95_sym;
    a->sum_hausdorff += s->hausdorff;
    a->darts_found += s->darts_found; a->darts_found3 += s->darts_found3;
    a->false_darts += s->false_darts; a->false_darts3 += s->false_darts3;
    if (s->mean_sym > a->worst_mean_sym) { a->worst_mean_sym = s->mean_sym; a->worst_index = index; }
}
static inline double pct_agg_mean(const pct_agg *a, double sum) { return a->scored ? sum / a->scored : 0; }

/* ---- loading ------------------------------------------------------------- */
static inline void pct_sheet_free(pct_sheet *s)
{
    int i;
    if (!s) return;
    for (i = 0; i < s->n_panels; i++) {
        free(s->panels[i].outline); free(s->panels[i].darts); free(s->panels[i].landmarks);
    }
    free(s->panels);
    memset(s, 0, sizeof *s);
}

static inline void pct_copy_str(char *dst, size_t n, const char *src)
{
    if (!src) src = "";
    size_t k = strlen(src);
    if (k > n - 1) k = n - 1;
    memcpy(dst, src, k); dst[k] = 0;
}

/* Reads an array of [x, y] into a malloc'd array. 0 on success. */
static inline int pct_read_points(const pct_json *arr, pct_pt **out, int *n)
{
    int k, len = pct_json_len(arr);
    *out = NULL; *n = 0;
    if (len < 0 || arr->type != PCT_JARR) return -1;
    *out = (pct_pt *)malloc(((size_t)len + 1) * sizeof **out);
    if (!*out) return -1;
    for (k = 0; k < len; k++)
        if (pct_json_point(pct_json_at(arr, k), &(*out)[k].x, &(*out)[k].y)) { free(*out); *out = NULL; return -1; }
    *n = len;
    return 0;
}

/* Builds a sheet from a parsed ground-truth tree. 0 on success. */
static inline int pct_sheet_from_json(const pct_json *root, pct_sheet *s, char *err, size_t errn)
{
    const pct_json *panels; int i, np;
    memset(s, 0, sizeof *s);
#define PCT_SHEET_FAIL(msg) do { if (err && errn) snprintf(err, errn, "sheet: %s", msg); pct_sheet_free(s); return -1; } while (0)
    if (!root || root->type != PCT_JOBJ) PCT_SHEET_FAIL("not an object");
    pct_copy_str(s->image, sizeof s->image, pct_json_str(pct_json_get(root, "image")));
    s->width = (int)pct_json_num(pct_json_get(root, "width"), 0);
    s->height = (int)pct_json_num(pct_json_get(root, "height"), 0);
    s->px_per_mm = pct_json_num(pct_json_get(root, "px_per_mm"), 0);
    pct_copy_str(s->edge, sizeof s->edge, pct_json_str(pct_json_get(root, "edge")));
    s->all_panels = pct_json_bool(pct_json_get(root, "all_panels"), -1);
    panels = pct_json_get(root, "panels");
    np = pct_json_len(panels);
    if (np < 0 || panels->type != PCT_JARR) PCT_SHEET_FAIL("no panels array");
    s->panels = (pct_tpanel *)calloc((size_t)np + 1, sizeof *s->panels);
    if (!s->panels) PCT_SHEET_FAIL("out of memory");
    for (i = 0; i < np; i++) {
        const pct_json *pj = pct_json_at(panels, i), *darts, *lm;
        pct_tpanel *t = &s->panels[i];
        int k, nd, nl;
        s->n_panels = i + 1;
        if (!pj || pj->type != PCT_JOBJ) PCT_SHEET_FAIL("panel is not an object");
        pct_copy_str(t->name, sizeof t->name, pct_json_str(pct_json_get(pj, "name")));
        pct_copy_str(t->edge, sizeof t->edge, pct_json_str(pct_json_get(pj, "edge")));
        if (!t->edge[0]) pct_copy_str(t->edge, sizeof t->edge, s->edge);
        if (pct_json_point(pct_json_get(pj, "click"), &t->click.x, &t->click.y)) PCT_SHEET_FAIL("panel without click");
        if (pct_read_points(pct_json_get(pj, "outline"), &t->outline, &t->n_outline) || t->n_outline < 3)
            PCT_SHEET_FAIL("panel without outline");
        darts = pct_json_get(pj, "darts");
        nd = darts ? pct_json_len(darts) : 0;
        if (nd < 0) PCT_SHEET_FAIL("darts is not an array");
        t->darts = (pct_dart *)calloc((size_t)nd + 1, sizeof *t->darts);
        if (!t->darts) PCT_SHEET_FAIL("out of memory");
        for (k = 0; k < nd; k++) {
            const pct_json *dj = pct_json_at(darts, k), *legs = pct_json_get(dj, "legs");
            pct_dart *d = &t->darts[k];
            if (pct_json_point(pct_json_get(dj, "apex"), &d->apex.x, &d->apex.y)) PCT_SHEET_FAIL("dart without apex");
            if (legs && (pct_json_len(legs) != 2 || pct_json_point(pct_json_at(legs, 0), &d->legs[0].x, &d->legs[0].y)
                         || pct_json_point(pct_json_at(legs, 1), &d->legs[1].x, &d->legs[1].y)))
                PCT_SHEET_FAIL("bad dart legs");
            t->n_darts = k + 1;
        }
        lm = pct_json_get(pj, "landmarks");
        nl = lm && lm->type == PCT_JOBJ ? lm->len : 0;
        t->landmarks = (pct_landmark *)calloc((size_t)nl + 1, sizeof *t->landmarks);
        if (!t->landmarks) PCT_SHEET_FAIL("out of memory");
        for (k = 0; k < nl; k++) {
            pct_landmark *L = &t->landmarks[t->n_landmarks];
            if (pct_json_point(pct_json_at(lm, k), &L->p.x, &L->p.y)) continue;
            pct_copy_str(L->name, sizeof L->name, pct_json_key(lm, k));
            t->n_landmarks++;
        }
    }
#undef PCT_SHEET_FAIL
    return 0;
}

static inline int pct_sheet_load(const char *path, pct_sheet *s, char *err, size_t errn)
{
    pct_json root; int r;
    memset(s, 0, sizeof *s);
    if (pct_json_load_file(path, &root, err, errn)) return -1;
    r = pct_sheet_from_json(&root, s, err, errn);
    pct_json_free(&root);
    return r;
}

/* Index of the landmark named name, or -1. */
static inline int pct_landmark_find(const pct_tpanel *t, const char *name)
{
    int k;
    for (k = 0; k < t->n_landmarks; k++) if (!strcmp(t->landmarks[k].name, name)) return k;
    return -1;
}
#endif
