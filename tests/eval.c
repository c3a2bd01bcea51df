/* eval.c - scores pc_extract_panel on the ground-truth sheets (`make eval`).

   For each sheet (default: fixtures/gen-*.json, then
   fixtures/patterns-dev/ *.json): load the PNG as grey (stb_image), call
   pc_extract_panel at each true panel's click with the sheet's px_per_mm,
   sample the result with pc_panel_sample at 0.5 px and score it against the
   truth with pct_eval.h (metric definitions there). Prints one row per panel
   and totals per set.

   Usage: eval [--set gen|dev|all] [--sheet FILE.json]... [--pred-out DIR]
               [--score-pred DIR] [--edge] [--quiet] [--jobs N]
     --set        which fixtures (default all)
     --sheet      one sheet (repeatable; replaces --set)
     --pred-out   also write DIR/NAME.json predictions (README format)
     --score-pred score prediction files DIR/NAME.json instead of extracting
                  (panels paired with the truth as in pct_pair_panels)
     --edge       pass the truth's edge kind (line/fill) instead of AUTO
     --quiet      totals only
     --jobs N     each extraction's steps on a pool of N threads
                  (pc_extract_params.parallel): the same scores
   Exit status 0 when it ran (the scores are not a pass/fail), 2 on usage or
   I/O errors. */
#define _POSIX_C_SOURCE 200809L
#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "panelcut.h"
#include "pct_eval.h"
#include "pct_pool.h"

#ifndef PCT_FIXTURES_DIR
#define PCT_FIXTURES_DIR "fixtures"
#endif

#ifdef PANELCUT_FIXED
static pc_real to_real(double v) { return (pc_real)(v * 65536.0 + (v >= 0 ? 0.5 : -0.5)); }
static double from_real(pc_real v) { return v / 65536.0; }
#else
static pc_real to_real(double v) { return (pc_real)v; }
static double from_real(pc_real v) { return (double)v; }
#endif

typedef struct Opts { int edge, quiet, jobs; pool *pl; const char *pred_out, *score_pred; } Opts;

static int cmp_str(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

/* JSON files in dir whose name starts with prefix, sorted. */
static int list_json(const char *dir, const char *prefix, char ***out)
{
    DIR *d = opendir(dir); struct dirent *e; int n = 0, cap = 0; char **v = NULL;
    *out = NULL;
    if (!d) return 0;
    while ((e = readdir(d))) {
        size_t L = strlen(e->d_name);
        if (L < 6 || strcmp(e->d_name + L - 5, ".json") || strncmp(e->d_name, prefix, strlen(prefix))) continue;
        if (!strcmp(e->d_name, "resize.json")) continue;
        if (n == cap) { cap = cap ? cap * 2 : 32; v = (char **)realloc(v, (size_t)cap * sizeof *v); if (!v) break; }
        v[n] = (char *)malloc(strlen(dir) + L + 2);
        if (!v[n]) break;
        sprintf(v[n], "%s/%s", dir, e->d_name);
        n++;
    }
    closedir(d);
    if (v) qsort(v, (size_t)n, sizeof *v, cmp_str);
    *out = v;
    return n;
}

static const char *base_name(const char *p) { const char *s = strrchr(p, '/'); return s ? s + 1 : p; }

static void dir_of(const char *p, char *out, size_t n)
{
    const char *s = strrchr(p, '/');
    size_t k = s ? (size_t)(s - p) : 1;
    if (!s) { snprintf(out, n, "."); return; }
    if (k >= n) k = n - 1;
    memcpy(out, p, k); out[k] = 0;
}

static void print_row(const char *sheet, const char *panel, const char *status, const pct_score *s, double ms, const Opts *o)
{
    if (o->quiet) return;
    if (s && s->ok)
        printf("%-24s %-22s %-10s %7.2f %7.2f %7.2f %8.2f   %d/%d %5d %8.1f\n", sheet, panel, status, s->mean_sym, s->mean_t2p,
               s->p95_sym, s->hausdorff, s->darts_found, s->darts_true, s->false_darts, ms);
    else
        printf("%-24s %-22s %-10s %7s %7s %7s %8s   %d/%d %5s %8.1f\n", sheet, panel, status, "-", "-", "-", "-",
               0, s ? s->darts_true : 0, "-", ms);
}

typedef struct Worst { char sheet[96], panel[64]; double v; } Worst;

static void agg_note(pct_agg *a, Worst *w, const pct_score *s, int darts_true, const char *sheet, const char *panel)
{
    int before = a->worst_index;
    pct_agg_add(a, s, darts_true, a->panels);
    if (a->worst_index != before) { snprintf(w->sheet, sizeof w->sheet, "%s", sheet); snprintf(w->panel, sizeof w->panel, "%s", panel); w->v = a->worst_mean_sym; }
}

static void write_point(FILE *f, double x, double y, int first) { fprintf(f, "%s[%.2f,%.2f]", first ? "" : ",", x, y); }

/* Scores one sheet by calling the library. */
static int eval_sheet_extract(const char *json, const pct_sheet *sh, const Opts *o, pct_agg *agg, Worst *worst)
{
    char dir[512], path[1024], sheetname[96];
    int w, h, c, i;
    unsigned char *px;
    FILE *pf = NULL;
    dir_of(json, dir, sizeof dir);
    snprintf(sheetname, sizeof sheetname, "%s", base_name(json));
    if (strlen(sheetname) > 5) sheetname[strlen(sheetname) - 5] = 0;
    snprintf(path, sizeof path, "%s/%s", dir, sh->image);
    px = stbi_load(path, &w, &h, &c, 1);
    if (!px) { fprintf(stderr, "eval: cannot load %s\n", path); return -1; }
    if (o->pred_out) {
        snprintf(path, sizeof path, "%s/%s.json", o->pred_out, sheetname);
        pf = fopen(path, "w");
        if (!pf) fprintf(stderr, "eval: cannot write %s\n", path);
        else fprintf(pf, "{\"image\":\"%s\",\"panels\":[", sh->image);
    }
    for (i = 0; i < sh->n_panels; i++) {
        const pct_tpanel *t = &sh->panels[i];
        pc_image img; pc_extract_params p; pc_panel panel; pc_status st, st_x;
        pc_point *pts = NULL; int n = 0, k;
        pct_score s; clock_t t0, t1; double ms;
        memset(&p, 0, sizeof p); memset(&panel, 0, sizeof panel); memset(&s, 0, sizeof s);
        s.darts_true = t->n_darts;
        img.width = w; img.height = h; img.stride = w; img.channels = 1; img.data = px;
        p.px_per_mm = to_real(sh->px_per_mm);
        if (o->edge) p.edge = !strcmp(t->edge, "fill") ? PC_EDGE_FILL : PC_EDGE_LINE;
        if (o->pl) p.parallel = pool_parallel(o->pl);
        t0 = clock();
        st = pc_extract_panel(&img, pc_point_make(to_real(t->click.x), to_real(t->click.y)), &p, NULL, &panel);
        st_x = st;
        t1 = clock();
        ms = 1000.0 * (double)(t1 - t0) / CLOCKS_PER_SEC;
        if (st == PC_OK) st = pc_panel_sample(&panel, to_real(0.5), NULL, &pts, &n);
        if (st == PC_OK && n > 0) {
            pct_pt *pp = (pct_pt *)malloc((size_t)n * sizeof *pp), *ap = (pct_pt *)malloc(((size_t)panel.n_darts + 1) * sizeof *ap);
            if (pp && ap) {
                for (k = 0; k < n; k++) { pp[k].x = from_real(pts[k].x); pp[k].y = from_real(pts[k].y); }
                for (k = 0; k < panel.n_darts; k++) { ap[k].x = from_real(panel.darts[k].apex.x); ap[k].y = from_real(panel.darts[k].apex.y); }
                pct_score_panel(t, pp, n, ap, panel.n_darts, &s);
                if (pf) {
                    fprintf(pf, "%s\n {\"name\":\"%s\",\"status\":\"ok\",\"ms\":%.1f,\"outline\":[", i ? "," : "", t->name, ms);
                    for (k = 0; k < n; k++) write_point(pf, pp[k].x, pp[k].y, k == 0);
                    fprintf(pf, "],\"darts\":[");
                    for (k = 0; k < panel.n_darts; k++) { fprintf(pf, "%s{\"apex\":", k ? "," : ""); write_point(pf, ap[k].x, ap[k].y, 1); fprintf(pf, "}"); }
                    fprintf(pf, "]}");
                }
            }
            free(pp); free(ap);
        } else if (pf) {
            fprintf(pf, "%s\n {\"name\":\"%s\",\"status\":\"%s\",\"outline\":[],\"darts\":[]}", i ? "," : "", t->name, pc_status_str(st));
        }
        s.darts_true = t->n_darts;
        print_row(sheetname, t->name, st == PC_OK ? "ok" : pc_status_str(st), &s, ms, o);
        agg_note(agg, worst, &s, t->n_darts, sheetname, t->name);
        free(pts);
        if (st_x == PC_OK) pc_panel_free(&panel);
    }
    if (pf) { fprintf(pf, "\n]}\n"); fclose(pf); }
    stbi_image_free(px);
    return 0;
}

/* Scores one sheet from a predictions file. */
static int eval_sheet_pred(const char *json, const pct_sheet *sh, const Opts *o, pct_agg *agg, Worst *worst)
{
    char path[1024], sheetname[96], err[200];
    pct_json root; const pct_json *panels;
    pct_ppanel *pp = NULL; int npp, i, k, *pair, extra;
    snprintf(sheetname, sizeof sheetname, "%s", base_name(json));
    if (strlen(sheetname) > 5) sheetname[strlen(sheetname) - 5] = 0;
    snprintf(path, sizeof path, "%s/%s.json", o->score_pred, sheetname);
    if (pct_json_load_file(path, &root, err, sizeof err)) { fprintf(stderr, "eval: %s: %s\n", path, err); memset(&root, 0, sizeof root); }
    panels = pct_json_get(&root, "panels");
    npp = pct_json_len(panels); if (npp < 0) npp = 0;
    pp = (pct_ppanel *)calloc((size_t)npp + 1, sizeof *pp);
    pair = (int *)malloc(((size_t)sh->n_panels + 1) * sizeof *pair);
    if (!pp || !pair) { free(pp); free(pair); pct_json_free(&root); return -1; }
    for (i = 0; i < npp; i++) {
        const pct_json *pj = pct_json_at(panels, i), *darts = pct_json_get(pj, "darts");
        int nd = pct_json_len(darts);
        pct_read_points(pct_json_get(pj, "outline"), &pp[i].outline, &pp[i].n_outline);
        if (pp[i].n_outline < 1) continue; /* a failed extraction */
        pp[i].apex = (pct_pt *)calloc((size_t)(nd > 0 ? nd : 0) + 1, sizeof(pct_pt));
        for (k = 0; k < nd && pp[i].apex; k++)
            if (pct_json_point(pct_json_get(pct_json_at(darts, k), "apex"), &pp[i].apex[pp[i].n_apex].x, &pp[i].apex[pp[i].n_apex].y) == 0) pp[i].n_apex++;
    }
    { int m = 0; /* drop empty predictions */
        for (i = 0; i < npp; i++) { if (pp[i].n_outline > 0) pp[m++] = pp[i]; else { free(pp[i].outline); free(pp[i].apex); } }
        npp = m; }
    extra = pct_pair_panels(sh, pp, npp, pair);
    for (i = 0; i < sh->n_panels; i++) {
        pct_score s; memset(&s, 0, sizeof s); s.darts_true = sh->panels[i].n_darts;
        if (pair[i] >= 0) pct_score_panel(&sh->panels[i], pp[pair[i]].outline, pp[pair[i]].n_outline, pp[pair[i]].apex, pp[pair[i]].n_apex, &s);
        print_row(sheetname, sh->panels[i].name, pair[i] >= 0 ? "paired" : "missed", &s, 0, o);
        agg_note(agg, worst, &s, sh->panels[i].n_darts, sheetname, sh->panels[i].name);
    }
    if (extra > 0 && !o->quiet) printf("%-24s %d extra predicted panel(s)\n", sheetname, extra);
    for (i = 0; i < npp; i++) { free(pp[i].outline); free(pp[i].apex); }
    free(pp); free(pair); pct_json_free(&root);
    return 0;
}

static void print_totals(const char *set, const pct_agg *a, const Worst *w)
{
    printf("== %s: %d panels, %d scored, %d missed | mean %.3f  mean t->p %.3f  p95 %.3f  p95 t->p %.3f  hausdorff %.3f (means over scored panels)\n",
           set, a->panels, a->scored, a->missed, pct_agg_mean(a, a->sum_mean_sym), pct_agg_mean(a, a->sum_mean_t2p),
           pct_agg_mean(a, a->sum_p95_sym), pct_agg_mean(a, a->sum_p95_t2p), pct_agg_mean(a, a->sum_hausdorff));
    printf("   darts found %d/%d at %.0f px (%d at %.0f px), false darts %d", a->darts_found, a->darts_true, PCT_DART_TOL,
           a->darts_found3, PCT_DART_TOL_README, a->false_darts);
    if (a->worst_index >= 0) printf(" | worst panel %s/%s mean %.3f", w->sheet, w->panel, w->v);
    printf("\n");
}

static int run_set(const char *title, char **files, int n, const Opts *o, pct_agg *all, Worst *wall)
{
    pct_agg a; Worst w; int i, bad = 0;
    pct_agg_init(&a); memset(&w, 0, sizeof w);
    if (!o->quiet) {
        printf("%-24s %-22s %-10s %7s %7s %7s %8s   %s %5s %8s\n", "sheet", "panel", "status", "mean", "t->p", "p95", "hausdorff", "darts", "false", "ms");
    }
    for (i = 0; i < n; i++) {
        pct_sheet sh; char err[200];
        if (pct_sheet_load(files[i], &sh, err, sizeof err)) { fprintf(stderr, "eval: %s: %s\n", files[i], err); bad = 1; continue; }
        if (o->score_pred) eval_sheet_pred(files[i], &sh, o, &a, &w);
        else if (eval_sheet_extract(files[i], &sh, o, &a, &w)) bad = 1;
        pct_sheet_free(&sh);
    }
    print_totals(title, &a, &w);
    /* fold into the overall totals */
    all->panels += a.panels; all->scored += a.scored; all->missed += a.missed;
    all->sum_mean_t2p += a.sum_mean_t2p; all->sum_mean_sym += a.sum_mean_sym; all->sum_p95_t2p += a.sum_p95_t2p;
    all->sum_p95_sym += a.sum_p95_sym; all->sum_hausdorff += a.sum_hausdorff;
    all->darts_true += a.darts_true; all->darts_found += a.darts_found; all->darts_found3 += a.darts_found3;
    all->false_darts += a.false_darts; all->false_darts3 += a.false_darts3;
    if (a.worst_index >= 0 && a.worst_mean_sym > all->worst_mean_sym) { all->worst_mean_sym = a.worst_mean_sym; all->worst_index = 0; *wall = w; }
    return bad;
}

int main(int argc, char **argv)
{
    Opts o; const char *set = "all"; char **one = NULL; int none = 0, i, bad = 0, nsets = 0;
    pct_agg all; Worst wall;
    memset(&o, 0, sizeof o); memset(&wall, 0, sizeof wall); pct_agg_init(&all);
    one = (char **)calloc((size_t)argc + 1, sizeof *one);
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--set") && i + 1 < argc) set = argv[++i];
        else if (!strcmp(argv[i], "--sheet") && i + 1 < argc) one[none++] = argv[++i];
        else if (!strcmp(argv[i], "--pred-out") && i + 1 < argc) o.pred_out = argv[++i];
        else if (!strcmp(argv[i], "--score-pred") && i + 1 < argc) o.score_pred = argv[++i];
        else if (!strcmp(argv[i], "--edge")) o.edge = 1;
        else if (!strcmp(argv[i], "--quiet")) o.quiet = 1;
        else if (!strcmp(argv[i], "--jobs") && i + 1 < argc) o.jobs = atoi(argv[++i]);
        else { fprintf(stderr, "usage: eval [--set gen|dev|all] [--sheet FILE.json]... [--pred-out DIR] [--score-pred DIR] [--edge] [--quiet] [--jobs N]\n"); return 2; }
    }
    /* --jobs N > 1: each extraction's steps on a pool of N threads
       (pc_extract_params.parallel); the scores must not change */
    if (o.jobs > 1) { static pool pl; pool_start(&pl, o.jobs); o.pl = &pl; }
    if (none) { bad |= run_set("selected", one, none, &o, &all, &wall); nsets++; }
    else {
        if (!strcmp(set, "gen") || !strcmp(set, "all")) {
            char **f; int n = list_json(PCT_FIXTURES_DIR, "gen-", &f), k;
            bad |= run_set("gen", f, n, &o, &all, &wall); nsets++;
            for (k = 0; k < n; k++) free(f[k]);
            free(f);
        }
        if (!strcmp(set, "dev") || !strcmp(set, "all")) {
            char **f; int n = list_json(PCT_FIXTURES_DIR "/patterns-dev", "", &f), k;
            bad |= run_set("patterns-dev", f, n, &o, &all, &wall); nsets++;
            for (k = 0; k < n; k++) free(f[k]);
            free(f);
        }
        if (!nsets) { fprintf(stderr, "eval: unknown set %s\n", set); return 2; }
    }
    if (nsets > 1) print_totals("all", &all, &wall);
    free(one);
    if (o.pl) pool_stop(o.pl);
    return bad ? 2 : 0;
}
