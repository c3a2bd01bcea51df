/* fixed_agree_tool.c - one half of `make fixed-agree` / `make fixed-determinism`
   (issue 6). Built twice, as the float build and with PANELCUT_FIXED; each
   build extracts every panel of the given ground-truth sheets at its click
   (the sheet's px_per_mm, edge kind AUTO, as tests/eval.c does) and writes

     outlines as text (-o FILE, default stdout), one block per panel:
       panel SHEET NAME STATUS N_POINTS N_DARTS MEAN_T2P_VS_TRUTH MS PEAK_BYTES
       p X Y        N_POINTS times: pc_panel_sample at 0.5 px
       d X Y        N_DARTS times: the dart apexes
     and, with --json DIR, DIR/SHEET.json: pc_write_json of the sheet's panels
     that extracted (the determinism check compares these byte for byte).

   Coordinates are printed with %.6f of the exact value (a Q16.16 value is
   v / 65536, exact in a double). PEAK_BYTES is the most heap the extraction
   held at once (a counting allocator; pointer-size dependent). tests/fixed_agree_cmp.c compares two such
   files. Usage: fixed_agree_tool [-o FILE] [--json DIR] [--quiet] SHEET.json...
   Exit status 0 when every sheet was read (failed extractions are data, not
   errors), 2 on usage or I/O errors. */
#define _POSIX_C_SOURCE 200809L
#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "panelcut.h"
#include "pct_eval.h"

#ifdef PANELCUT_FIXED
#define BUILD_NAME "fixed"
static pc_real to_real(double v) { return (pc_real)(v * 65536.0 + (v >= 0 ? 0.5 : -0.5)); }
static double from_real(pc_real v) { return v / 65536.0; }
#else
#define BUILD_NAME "float"
static pc_real to_real(double v) { return (pc_real)v; }
static double from_real(pc_real v) { return (double)v; }
#endif

static int file_write(void *user, const void *data, size_t n)
{ return fwrite(data, 1, n, (FILE *)user) == n; } /* non-zero = success */

/* Counting allocator: the peak of live bytes (a 16-byte size header per block). */
#define COUNT_HDR 16
typedef struct Count { size_t live, peak; } Count;
static void *count_alloc(void *user, size_t n)
{
    Count *c = (Count *)user;
    size_t *b = (size_t *)malloc(n + COUNT_HDR);
    if (!b) return NULL;
    *b = n; c->live += n;
    if (c->live > c->peak) c->peak = c->live;
    return (char *)b + COUNT_HDR;
}
static void count_free(void *user, void *ptr)
{
    Count *c = (Count *)user;
    size_t *b;
    if (!ptr) return;
    b = (size_t *)(void *)((char *)ptr - COUNT_HDR);
    c->live -= *b;
    free(b);
}

static const char *base_name(const char *p) { const char *s = strrchr(p, '/'); return s ? s + 1 : p; }

/* The sheet's name: its file name without ".json". */
static void sheet_name(const char *json, char *out, size_t n)
{
    size_t L;
    snprintf(out, n, "%s", base_name(json));
    L = strlen(out);
    if (L > 5 && !strcmp(out + L - 5, ".json")) out[L - 5] = 0;
}

static int run_sheet(const char *json, FILE *out, const char *json_dir, int quiet)
{
    char dir[512], path[1100], name[128], err[256];
    const char *slash = strrchr(json, '/');
    pct_sheet sh;
    pc_panel *panels;
    int w, h, c, i, k, n_ok = 0;
    unsigned char *px;
    if (pct_sheet_load(json, &sh, err, sizeof err)) { fprintf(stderr, "fixed_agree_tool: %s: %s\n", json, err); return -1; }
    if (slash) { size_t L = (size_t)(slash - json); if (L >= sizeof dir) L = sizeof dir - 1; memcpy(dir, json, L); dir[L] = 0; }
    else snprintf(dir, sizeof dir, ".");
    sheet_name(json, name, sizeof name);
    snprintf(path, sizeof path, "%s/%s", dir, sh.image);
    px = stbi_load(path, &w, &h, &c, 1);
    if (!px) { fprintf(stderr, "fixed_agree_tool: cannot load %s\n", path); pct_sheet_free(&sh); return -1; }
    panels = (pc_panel *)calloc((size_t)sh.n_panels + 1, sizeof *panels);
    if (!panels) { stbi_image_free(px); pct_sheet_free(&sh); return -1; }
    for (i = 0; i < sh.n_panels; i++) {
        const pct_tpanel *t = &sh.panels[i];
        pc_image img; pc_extract_params p; pc_panel panel;
        pc_point *pts = NULL; int n = 0;
        pc_status st;
        pct_score s;
        clock_t t0;
        double ms;
        Count cnt = { 0, 0 };
        pc_allocator al;
        al.alloc = count_alloc; al.free = count_free; al.user = &cnt;
        memset(&p, 0, sizeof p); memset(&panel, 0, sizeof panel); memset(&s, 0, sizeof s);
        img.width = w; img.height = h; img.stride = w; img.channels = 1; img.data = px;
        p.px_per_mm = to_real(sh.px_per_mm);
        t0 = clock();
        st = pc_extract_panel(&img, pc_point_make(to_real(t->click.x), to_real(t->click.y)), &p, &al, &panel);
        ms = 1000.0 * (double)(clock() - t0) / CLOCKS_PER_SEC;
        if (st == PC_OK) {
            pc_status ss = pc_panel_sample(&panel, to_real(0.5), NULL, &pts, &n);
            if (ss != PC_OK) { pc_panel_free(&panel); st = ss; n = 0; pts = NULL; }
        }
        if (st == PC_OK) {
            pct_pt *pp = (pct_pt *)malloc(((size_t)n + 1) * sizeof *pp);
            pct_pt *ap = (pct_pt *)malloc(((size_t)panel.n_darts + 1) * sizeof *ap);
            if (pp && ap) {
                for (k = 0; k < n; k++) { pp[k].x = from_real(pts[k].x); pp[k].y = from_real(pts[k].y); }
                for (k = 0; k < panel.n_darts; k++) { ap[k].x = from_real(panel.darts[k].apex.x); ap[k].y = from_real(panel.darts[k].apex.y); }
                pct_score_panel(t, pp, n, ap, panel.n_darts, &s);
                fprintf(out, "panel %s %s ok %d %d %.6f %.1f %lu\n", name, t->name[0] ? t->name : "-", n, panel.n_darts,
                        s.ok ? s.mean_t2p : -1.0, ms, (unsigned long)cnt.peak);
                for (k = 0; k < n; k++) fprintf(out, "p %.6f %.6f\n", pp[k].x, pp[k].y);
                for (k = 0; k < panel.n_darts; k++) fprintf(out, "d %.6f %.6f\n", ap[k].x, ap[k].y);
            } else fprintf(out, "panel %s %s %s 0 0 -1 %.1f %lu\n", name, t->name[0] ? t->name : "-", "nomem", ms, (unsigned long)cnt.peak);
            free(pp); free(ap);
            panels[n_ok++] = panel;
        } else {
            char stname[64]; size_t q;
            snprintf(stname, sizeof stname, "%s", pc_status_str(st));
            for (q = 0; stname[q]; q++) if (stname[q] == ' ') stname[q] = '_';
            fprintf(out, "panel %s %s %s 0 0 -1 %.1f %lu\n", name, t->name[0] ? t->name : "-", stname, ms, (unsigned long)cnt.peak);
        }
        if (!quiet) fprintf(stderr, "  [%s] %s %s: %s, %d points, %d darts, %.0f ms\n", BUILD_NAME, name, t->name,
                            st == PC_OK ? "ok" : pc_status_str(st), n, st == PC_OK ? panels[n_ok - 1].n_darts : 0, ms);
        free(pts);
    }
    if (json_dir) {
        FILE *jf;
        pc_sheet_info info;
        snprintf(path, sizeof path, "%s/%s.json", json_dir, name);
        jf = fopen(path, "wb");
        info.width = w; info.height = h; info.px_per_mm = to_real(sh.px_per_mm);
        if (!jf || pc_write_json(&info, panels, n_ok, file_write, jf) != PC_OK) {
            fprintf(stderr, "fixed_agree_tool: cannot write %s\n", path);
            if (jf) fclose(jf);
            for (i = 0; i < n_ok; i++) pc_panel_free(&panels[i]);
            free(panels); stbi_image_free(px); pct_sheet_free(&sh);
            return -1;
        }
        fclose(jf);
    }
    for (i = 0; i < n_ok; i++) pc_panel_free(&panels[i]);
    free(panels);
    stbi_image_free(px);
    pct_sheet_free(&sh);
    return 0;
}

int main(int argc, char **argv)
{
    FILE *out = stdout;
    const char *json_dir = NULL;
    int i, quiet = 0, bad = 0, n_sheets = 0;
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-o") && i + 1 < argc) {
            out = fopen(argv[++i], "w");
            if (!out) { fprintf(stderr, "fixed_agree_tool: cannot write %s\n", argv[i]); return 2; }
        } else if (!strcmp(argv[i], "--json") && i + 1 < argc) json_dir = argv[++i];
        else if (!strcmp(argv[i], "--quiet")) quiet = 1;
        else if (argv[i][0] == '-') {
            fprintf(stderr, "usage: fixed_agree_tool [-o FILE] [--json DIR] [--quiet] SHEET.json...\n");
            return 2;
        }
    }
    fprintf(out, "build %s\n", BUILD_NAME);
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-o") || !strcmp(argv[i], "--json")) { i++; continue; }
        if (!strcmp(argv[i], "--quiet")) continue;
        n_sheets++;
        if (run_sheet(argv[i], out, json_dir, quiet)) bad = 1;
        fflush(out);
    }
    if (out != stdout) fclose(out);
    if (!n_sheets) { fprintf(stderr, "fixed_agree_tool: no sheet given\n"); return 2; }
    return bad ? 2 : 0;
}
