/* panelcut - the command-line tool.

     panelcut extract IMAGE --at X,Y [--at X,Y ...] [--dpi N | --px-per-mm S]
                      [--test-box W,H] [--edge line|fill|auto] [--err-max E]
                      [--no-darts] [--jobs N] [--quiet] [-o OUT]
     panelcut auto IMAGE [--dpi N | --px-per-mm S] [--test-box W,H]
                      [--edge line|fill|auto] [--jobs N] [-q] [-o OUT]
     panelcut resize PANELS.json (--tape X1,Y1,X2,Y2:U1,V1,U2,V2 |
                      --pairs X,Y:U,V[;X,Y:U,V...] [--model similarity|affine|
                      projective|warp]) [--err-max E] [--size W,H]
                      [--px-per-mm S] [-o OUT]
     panelcut body MESH.obj [--view front|side] --px-per-mm S -o VIEW.png
                      [--tape-at H --fraction F [--ease E]]
     panelcut body MESH.obj --girth-at HEIGHT_MM
     panelcut --help | --version | COMMAND --help

   extract: one panel per click. OUT's extension picks the format: .json
   (default, on standard output when there is no -o or OUT is "-"), .svg,
   .dxf or .png (the scan in grey with the fitted curves, control points and
   darts drawn over it). resize: reads panelcut JSON (pc_json_read.h) and
   writes the transformed panels as .json, .svg or .dxf. body: OBJ meshes
   (pc_obj.h). Exit 0 on success, 1 on bad input (a one-line message naming
   the file, the argument or the failed stage), 2 on a usage error.

   Scale (extract and auto): --dpi / --px-per-mm, else the PNG's pHYs chunk
   (pc_png.h: read from the file's bytes, stb_image ignores it), else the
   printed test box pc_find_panels measures; the JSON's "image" says which
   in "px_per_mm_source".

   The tool only parses arguments, loads images with stb_image, meshes and
   JSON with its own small readers, and writes files with stdio; everything
   else is the library. */
#define _POSIX_C_SOURCE 200809L
#define _DEFAULT_SOURCE   /* glibc: MAP_ANONYMOUS and MADV_HUGEPAGE (pc_cli_alloc.h) */
#include "panelcut.h"
#include "pc_cli_alloc.h"
#include "pc_cli_util.h"
#include "pc_json_read.h"
#include "pc_obj.h"
#include "pc_png.h"
#include "pc_jpeg.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#if defined(__unix__) || defined(__APPLE__)
#include <pthread.h>
#define CLI_THREADS 1   /* elsewhere the jobs run in turn */
#endif

#define STB_IMAGE_IMPLEMENTATION
#define STBI_MALLOC(n) cli_alloc(n)
#define STBI_REALLOC(p, n) cli_realloc(p, n)
#define STBI_FREE(p) cli_free(p)
#define STBI_FAILURE_USERMSG
#define STBI_MAX_DIMENSIONS PANELCUT_MAX_SIDE /* larger images are refused anyway */
#include <stb_image.h>
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBIW_MALLOC(n) cli_alloc(n)
#define STBIW_REALLOC(p, n) cli_realloc(p, n)
#define STBIW_FREE(p) cli_free(p)
#include <stb_image_write.h>

#define MAX_CLICKS 256
#define EXIT_BAD 1
#define EXIT_USAGE 2

static const char *main_help =
    "panelcut " PANELCUT_VERSION " - sewing-pattern scans to cloth panels\n"
    "\n"
    "usage: panelcut COMMAND [ARGS]\n"
    "       panelcut --help | --version\n"
    "\n"
    "commands:\n"
    "  extract   one click near a panel's outline -> the panel as closed cubic\n"
    "            Bezier curves with its darts (JSON, SVG, DXF or a PNG overlay)\n"
    "  resize    panels of a panelcut JSON moved onto another size or body by a\n"
    "            tape, point pairs or a landmark warp (JSON, SVG or DXF)\n"
    "  body      a body mesh's front/side view as a PNG, or its girth at a height\n"
    "  auto      every panel of a whole sheet, no clicks (scale: given, the PNG's\n"
    "            pHYs chunk or a printed test box)\n"
    "\n"
    "`panelcut COMMAND --help` describes a command. Exit status: 0 success,\n"
    "1 bad input (the message names the file, argument or failed stage),\n"
    "2 usage error.\n";

static const char *extract_help =
    "usage: panelcut extract IMAGE --at X,Y [--at X,Y ...] [options]\n"
    "\n"
    "Extracts one panel per click from IMAGE (PNG, JPEG, BMP, ... read by\n"
    "stb_image). X,Y in px: x = column, y = row, pixel centres at integers.\n"
    "\n"
    "options:\n"
    "  --at X,Y          a click near the panel's outline (repeatable, up to 256)\n"
    "  --dpi N           scan resolution in dots per inch\n"
    "  --px-per-mm S     scan resolution in px per mm (not with --dpi)\n"
    "                    Without either: the PNG's pHYs chunk (metre unit,\n"
    "                    square pixels, 0.5..1000 px/mm; not when a test box\n"
    "                    on the sheet disagrees by > 5 %), else a printed test\n"
    "                    box found on the sheet, else unknown; the JSON's\n"
    "                    image.px_per_mm_source says which (\"caller\",\n"
    "                    \"png-phys\", \"test-box\" or null)\n"
    "  --test-box W,H    the test box's inner size in mm (default 100,50)\n"
    "  --edge KIND       line (drawn outline), fill (cut piece on a contrasting\n"
    "                    ground) or auto (default)\n"
    "  --err-max E       largest Bezier fitting error in px (default 0.5)\n"
    "  --no-darts        skip dart detection\n"
    "  -o, --output OUT  output file; its extension picks the format: .json,\n"
    "                    .svg, .dxf (pattern CAD: AAMA/ASTM D6673 layers, mm\n"
    "                    when the scale is known) or .png (overlay of the\n"
    "                    curves on the scan, a palette PNG with a pHYs chunk\n"
    "                    when the scale is known; the test box in cyan).\n"
    "  --png-scale F     the PNG overlay at F times the scan's size (0.01..1,\n"
    "                    default 1)\n"
    "                    Default: JSON on standard output (also for OUT \"-\")\n"
    "  -j, --jobs N      clicks extracted on N threads at once, or one click's\n"
    "                    steps (1..64; default the online processors, at most\n"
    "                    8; the output is the same for every N)\n"
    "  -q, --quiet       no progress bar (it is shown only when standard\n"
    "                    error is a terminal)\n"
    "  -h, --help        this text\n";

/* ---- errors --------------------------------------------------------------- */
static int usage_error(const char *cmd, const char *msg, const char *arg)
{
    fprintf(stderr, "panelcut: %s%s%s%s%s\n", cmd ? cmd : "", cmd ? ": " : "", msg,
            arg ? ": " : "", arg ? arg : "");
    fprintf(stderr, "Try 'panelcut %s%s--help'.\n", cmd ? cmd : "", cmd ? " " : "");
    return EXIT_USAGE;
}

/* ---- jobs on threads: the library's pc_parallel "parallel for" ------------ */
/* The library creates no threads; the tool hands it (and its own clicks)
   this runner: `jobs` threads (the calling one included) take the job
   indexes in turn. Results never depend on it (each job writes its own
   slot). --jobs 1, a failed pthread_create or a system without pthreads:
   the calling thread runs every job. */
typedef struct cli_runner {
    int jobs;
#ifdef CLI_THREADS
    pthread_mutex_t lock;
#endif
    int next, n;
    pc_job_fn job;
    void *ctx;
} cli_runner;

static int cli_runner_take(cli_runner *r)
{
    int i;
#ifdef CLI_THREADS
    pthread_mutex_lock(&r->lock);
#endif
    i = r->next < r->n ? r->next++ : -1;
#ifdef CLI_THREADS
    pthread_mutex_unlock(&r->lock);
#endif
    return i;
}

static void *cli_runner_worker(void *arg)
{
    cli_runner *r = (cli_runner *)arg;
    int i;
    while ((i = cli_runner_take(r)) >= 0) r->job(r->ctx, i);
    return NULL;
}

static void cli_run(void *user, int n, pc_job_fn job, void *ctx)
{
    cli_runner *r = (cli_runner *)user;
    r->next = 0; r->n = n; r->job = job; r->ctx = ctx;
#ifdef CLI_THREADS
    {
        pthread_t th[63];
        int k = 0, want = (r->jobs < n ? r->jobs : n) - 1;
        if (want > 63) want = 63;
        pthread_mutex_init(&r->lock, NULL);
        while (k < want && pthread_create(&th[k], NULL, cli_runner_worker, r) == 0) k++;
        cli_runner_worker(r);
        while (k-- > 0) pthread_join(th[k], NULL);
        pthread_mutex_destroy(&r->lock);
    }
#else
    cli_runner_worker(r);
#endif
}

/* --jobs N: 1..64; default the online processors (at most 8) */
static int default_jobs(void)
{
#if defined(CLI_THREADS) && defined(_SC_NPROCESSORS_ONLN)
    long c = sysconf(_SC_NPROCESSORS_ONLN);
    return c < 1 ? 1 : c > 8 ? 8 : (int)c;
#else
    return 1;
#endif
}

/* ---- progress bar on stderr ------------------------------------------------ */
typedef struct progress {
    int enabled, click, n_clicks, last_stage, last_fill, drawn;
#ifdef CLI_THREADS
    pthread_mutex_t lock;   /* the callback comes from the runner's threads */
#endif
} progress;

/* one click's job: its own context for the callback */
typedef struct click_progress { progress *pr; int click; } click_progress;

static const char *stage_name(int stage)
{
    switch (stage) {
    case PC_STAGE_ROUGH: return "rough trace";
    case PC_STAGE_GVF: return "GVF";
    case PC_STAGE_SNAKE: return "snake";
    case PC_STAGE_REFINE: return "refine";
    case PC_STAGE_DARTS: return "darts";
    case PC_STAGE_BEZIER: return "Bezier fit";
    case PC_STAGE_SHEET: return "sheet";
    default: return "working";
    }
}

#define BAR 30
static int progress_cb(void *user, int stage, int done, int total)
{
    click_progress *cp = (click_progress *)user;
    progress *pr = cp->pr;
    char bar[BAR + 1];
    int fill, i;
    if (!pr->enabled) return 0;
    if (total <= 0) total = 1;
    if (done < 0) done = 0;
    if (done > total) done = total;
    fill = (int)((long long)done * BAR / total);
#ifdef CLI_THREADS
    pthread_mutex_lock(&pr->lock);
#endif
    if (cp->click != pr->click || stage != pr->last_stage || fill != pr->last_fill) {
        pr->click = cp->click;
        pr->last_stage = stage;
        pr->last_fill = fill;
        for (i = 0; i < BAR; i++) bar[i] = i < fill ? '#' : '.';
        bar[BAR] = 0;
        fprintf(stderr, "\rclick %d/%d [%s] %-12s", pr->click, pr->n_clicks, bar, stage_name(stage));
        fflush(stderr);
        pr->drawn = 1;
    }
#ifdef CLI_THREADS
    pthread_mutex_unlock(&pr->lock);
#endif
    return 0;
}

static void progress_clear(progress *pr)
{
    if (pr->enabled && pr->drawn) {
        fprintf(stderr, "\r%*s\r", BAR + 30, "");
        fflush(stderr);
        pr->drawn = 0;
    }
}

/* ---- PNG overlay ------------------------------------------------------------- */
/* The overlay is a palette PNG: 40 greys (the scan lightened to 96..255 in
   steps of 4: a scan's noise in 160 levels doubled the file's size) and
   the drawing colours, so it is a fraction of an RGB file's size. It is
   written here (stb_image_write's zlib, chunks and CRCs of our own) so that
   it can carry a pHYs chunk with the scale when that is known. */
enum { N_GREYS = 40, COL_RED = N_GREYS, COL_BLUE, COL_ORANGE, COL_GREEN, COL_MAGENTA, COL_LBLUE, COL_CYAN,
       N_COLOURS };
static const unsigned char colour_rgb[N_COLOURS - N_GREYS][3] = {
    { 214, 39, 40 }, { 31, 119, 180 }, { 255, 127, 14 }, { 44, 160, 44 }, { 200, 0, 200 },
    { 120, 170, 230 }, { 0, 170, 190 } };

/* what goes on the overlay besides the panels */
typedef struct overlay {
    double f;          /* output px per image px (0 < f <= 1; 1 = the scan's size) */
    double ppm;        /* the image's px/mm (0 = unknown): pHYs chunk of ppm * f */
    int plain;         /* curves and darts only (no control points, joins, clicks) */
    int n_box;         /* 4: the test box (bx, by), drawn in cyan */
    double bx[4], by[4];
    int tape;          /* 1: a tape (tx0, ty0) -> (tx1, ty1) in magenta */
    double tx0, ty0, tx1, ty1;
} overlay;

typedef struct canvas { unsigned char *px; int w, h; double f; } canvas;

static void plot_out(canvas *c, double x, double y, int r, int col)
{
    int cx, cy, dx, dy;
    if (!(x > -1e6 && x < 1e6 && y > -1e6 && y < 1e6)) return;
    cx = (int)floor(x + 0.5);
    cy = (int)floor(y + 0.5);
    for (dy = -r; dy <= r; dy++)
        for (dx = -r; dx <= r; dx++) {
            int px = cx + dx, py = cy + dy;
            if (dx * dx + dy * dy > r * r + r) continue;
            if (px < 0 || py < 0 || px >= c->w || py >= c->h) continue;
            c->px[(size_t)py * (size_t)c->w + (size_t)px] = (unsigned char)col;
        }
}

/* image px -> output px (pixel centres at integers in both) */
static double to_out(const canvas *c, double v) { return (v + 0.5) * c->f - 0.5; }

static void plot(canvas *c, double x, double y, int r, int col) { plot_out(c, to_out(c, x), to_out(c, y), r, col); }

static void line(canvas *c, double x0, double y0, double x1, double y1, int r, int col)
{
    double len, i_n;
    int n, i;
    x0 = to_out(c, x0); y0 = to_out(c, y0); x1 = to_out(c, x1); y1 = to_out(c, y1);
    len = hypot(x1 - x0, y1 - y0);
    if (!(len < 1e6)) return;
    n = (int)(len * 2) + 1;
    i_n = 1.0 / n;
    for (i = 0; i <= n; i++) plot_out(c, x0 + (x1 - x0) * i * i_n, y0 + (y1 - y0) * i * i_n, r, col);
}

static void square(canvas *c, double x, double y, int r, int col)
{
    int cx, cy, dx, dy;
    x = to_out(c, x); y = to_out(c, y);
    if (!(x > -1e6 && x < 1e6 && y > -1e6 && y < 1e6)) return;
    cx = (int)floor(x + 0.5);
    cy = (int)floor(y + 0.5);
    for (dy = -r; dy <= r; dy++)
        for (dx = -r; dx <= r; dx++) {
            int px = cx + dx, py = cy + dy;
            if (px < 0 || py < 0 || px >= c->w || py >= c->h) continue;
            c->px[(size_t)py * (size_t)c->w + (size_t)px] = (unsigned char)col;
        }
}

static int put_chunk(FILE *f, const char *type, const unsigned char *data, size_t n)
{
    unsigned char b[8];
    uint32_t crc = 0xffffffffu;
    size_t i;
    int k;
    if (n > 0x7fffffffu) return 0;
    b[0] = (unsigned char)(n >> 24); b[1] = (unsigned char)(n >> 16); b[2] = (unsigned char)(n >> 8);
    b[3] = (unsigned char)n;
    memcpy(b + 4, type, 4);
    for (i = 0; i < 4 + n; i++) {   /* CRC-32 over type and data (pc_png_crc, in one pass) */
        crc ^= i < 4 ? b[4 + i] : data[i - 4];
        for (k = 0; k < 8; k++) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
    }
    crc ^= 0xffffffffu;
    if (fwrite(b, 1, 8, f) != 8 || (n && fwrite(data, 1, n, f) != n)) return 0;
    b[0] = (unsigned char)(crc >> 24); b[1] = (unsigned char)(crc >> 16); b[2] = (unsigned char)(crc >> 8);
    b[3] = (unsigned char)crc;
    return fwrite(b, 1, 4, f) == 4;
}

/* An 8-bit palette PNG of px (w x h indices into pal, n_pal entries) with a
   pHYs chunk when ppm > 0 (px/m = ppm * 1000 rounded); 1 on success. */
static int write_png_indexed(const char *path, const unsigned char *px, int w, int h,
                             const unsigned char (*pal)[3], int n_pal, double ppm)
{
    static const unsigned char sig[8] = { 137, 80, 78, 71, 13, 10, 26, 10 };
    unsigned char ihdr[13], plte[256 * 3], phys[9], *raw, *z;
    size_t row = (size_t)w + 1, i;
    int y, zlen = 0, ok;
    FILE *f;
    if (w < 1 || h < 1 || n_pal < 1 || n_pal > 256 || (double)row * h > 2147483647.0) return 0;
    raw = (unsigned char *)cli_alloc(row * (size_t)h);
    if (!raw) return 0;
    for (y = 0; y < h; y++) {                  /* filter type 0 on every row (the best here) */
        raw[(size_t)y * row] = 0;
        memcpy(raw + (size_t)y * row + 1, px + (size_t)y * (size_t)w, (size_t)w);
    }
    z = stbi_zlib_compress(raw, (int)(row * (size_t)h), &zlen, 9);
    cli_free(raw);
    if (!z) return 0;
    for (i = 0; i < 4; i++) {
        ihdr[i] = (unsigned char)((uint32_t)w >> (24 - 8 * i));
        ihdr[4 + i] = (unsigned char)((uint32_t)h >> (24 - 8 * i));
    }
    ihdr[8] = 8; ihdr[9] = 3; ihdr[10] = ihdr[11] = ihdr[12] = 0;
    memcpy(plte, pal, (size_t)n_pal * 3);
    f = fopen(path, "wb");
    if (!f) { cli_free(z); return 0; }
    ok = fwrite(sig, 1, 8, f) == 8 && put_chunk(f, "IHDR", ihdr, 13) && put_chunk(f, "PLTE", plte, (size_t)n_pal * 3);
    if (ok && ppm > 0 && ppm * 1000 < 4e9) {
        uint32_t v = (uint32_t)(ppm * 1000 + 0.5);
        for (i = 0; i < 4; i++) phys[i] = phys[4 + i] = (unsigned char)(v >> (24 - 8 * i));
        phys[8] = 1;
        ok = put_chunk(f, "pHYs", phys, 9);
    }
    ok = ok && put_chunk(f, "IDAT", z, (size_t)zlen) && put_chunk(f, "IEND", NULL, 0);
    cli_free(z);
    if (fclose(f) != 0) ok = 0;
    if (!ok) remove(path);
    return ok;
}

/* The overlay: the scan (scaled by o->f, box-averaged) lightened to grey
   with the panels drawn over it; 1 on success. */
static int write_png(const char *path, const unsigned char *grey, int w, int h,
                     const pc_panel *panels, int n, const overlay *o)
{
    unsigned char pal[N_COLOURS][3];
    canvas c;
    double f = o && o->f > 0 && o->f <= 1 ? o->f : 1;
    int p, s, k, ok, r, X, Y, ow = (int)floor(w * f + 0.5), oh = (int)floor(h * f + 0.5);
    int plain = o ? o->plain : 0;
    size_t npx;
    if (ow < 1) ow = 1;
    if (oh < 1) oh = 1;
    npx = (size_t)ow * (size_t)oh;
    c.px = (unsigned char *)cli_alloc(npx);
    if (!c.px) return 0;
    c.w = ow; c.h = oh; c.f = f;
    r = 1 + (ow > oh ? ow : oh) / 2000;
    for (k = 0; k < N_GREYS; k++) pal[k][0] = pal[k][1] = pal[k][2] = (unsigned char)(96 + k * 159 / (N_GREYS - 1));
    for (k = N_GREYS; k < N_COLOURS; k++) memcpy(pal[k], colour_rgb[k - N_GREYS], 3);
    for (Y = 0; Y < oh; Y++) {
        int y0 = (int)(Y / f), y1 = (int)((Y + 1) / f);
        if (y0 >= h) y0 = h - 1;
        if (y1 > h) y1 = h;
        if (y1 <= y0) y1 = y0 + 1;
        for (X = 0; X < ow; X++) {
            int x0 = (int)(X / f), x1 = (int)((X + 1) / f), xx, yy;
            unsigned long sum = 0, cnt;
            if (x0 >= w) x0 = w - 1;
            if (x1 > w) x1 = w;
            if (x1 <= x0) x1 = x0 + 1;
            for (yy = y0; yy < y1; yy++)
                for (xx = x0; xx < x1; xx++) sum += grey[(size_t)yy * (size_t)w + (size_t)xx];
            cnt = (unsigned long)(x1 - x0) * (unsigned long)(y1 - y0);
            c.px[(size_t)Y * (size_t)ow + (size_t)X] = (unsigned char)(((sum + cnt / 2) / cnt * (N_GREYS - 1) + 127) / 255);
        }
    }
    if (o && o->n_box == 4)
        for (k = 0; k < 4; k++) line(&c, o->bx[k], o->by[k], o->bx[(k + 1) % 4], o->by[(k + 1) % 4], r, COL_CYAN);
    for (p = 0; p < n; p++) {
        const pc_panel *pn = &panels[p];
        for (s = 0; s < pn->n_segments && !plain; s++) {
            double X4[4], Y4[4];
            for (k = 0; k < 4; k++) {
                X4[k] = pc_cli_double(pn->segments[s].p[k].x);
                Y4[k] = pc_cli_double(pn->segments[s].p[k].y);
            }
            line(&c, X4[0], Y4[0], X4[1], Y4[1], 0, COL_LBLUE);
            line(&c, X4[3], Y4[3], X4[2], Y4[2], 0, COL_LBLUE);
        }
        for (s = 0; s < pn->n_segments; s++) {
            double X4[4], Y4[4], len = 0, px, py;
            int steps;
            for (k = 0; k < 4; k++) {
                X4[k] = pc_cli_double(pn->segments[s].p[k].x);
                Y4[k] = pc_cli_double(pn->segments[s].p[k].y);
                if (k) len += hypot(X4[k] - X4[k - 1], Y4[k] - Y4[k - 1]);
            }
            if (!(len < 1e6)) continue;
            steps = (int)(len * 2 * f) + 2;
            px = X4[0]; py = Y4[0];
            for (k = 1; k <= steps; k++) {
                double t = (double)k / steps, u = 1 - t;
                double x = u * u * u * X4[0] + 3 * u * u * t * X4[1] + 3 * u * t * t * X4[2] + t * t * t * X4[3];
                double y = u * u * u * Y4[0] + 3 * u * u * t * Y4[1] + 3 * u * t * t * Y4[2] + t * t * t * Y4[3];
                line(&c, px, py, x, y, r, COL_RED);
                px = x; py = y;
            }
        }
        if (pn->n_segments == 0)
            for (s = 0; s < pn->n_boundary; s++) {
                pc_point a = pn->boundary[s], b = pn->boundary[(s + 1) % pn->n_boundary];
                line(&c, pc_cli_double(a.x), pc_cli_double(a.y), pc_cli_double(b.x), pc_cli_double(b.y), r,
                     COL_RED);
            }
        for (s = 0; s < pn->n_segments && !plain; s++) {
            square(&c, pc_cli_double(pn->segments[s].p[1].x), pc_cli_double(pn->segments[s].p[1].y), r + 1, COL_BLUE);
            square(&c, pc_cli_double(pn->segments[s].p[2].x), pc_cli_double(pn->segments[s].p[2].y), r + 1, COL_BLUE);
            square(&c, pc_cli_double(pn->segments[s].p[0].x), pc_cli_double(pn->segments[s].p[0].y), r + 2, COL_ORANGE);
        }
        for (s = 0; s < pn->n_darts; s++) {
            const pc_dart *d = &pn->darts[s];
            double ax = pc_cli_double(d->apex.x), ay = pc_cli_double(d->apex.y);
            for (k = 0; k < 2; k++)
                line(&c, pc_cli_double(d->legs[k].x), pc_cli_double(d->legs[k].y), ax, ay, r, COL_GREEN);
            plot(&c, ax, ay, r + 3, COL_GREEN);
        }
        for (s = 0; s < pn->n_notches && pn->notches; s++) { /* a notch: 10 px into the piece */
            double nx = pc_cli_double(pn->notches[s].at.x), ny = pc_cli_double(pn->notches[s].at.y);
            double dx = pc_cli_double(pn->notches[s].dir.x), dy = pc_cli_double(pn->notches[s].dir.y);
            line(&c, nx, ny, nx + (10 + 2 * r) / f * dx, ny + (10 + 2 * r) / f * dy, r, COL_GREEN);
        }
        if (!plain) {
            double cx = pc_cli_double(pn->click.x), cy = pc_cli_double(pn->click.y);
            double a = (4 + 2 * r) / f;
            line(&c, cx - a, cy, cx + a, cy, r, COL_MAGENTA);
            line(&c, cx, cy - a, cx, cy + a, r, COL_MAGENTA);
        }
    }
    if (o && o->tape) {
        line(&c, o->tx0, o->ty0, o->tx1, o->ty1, r, COL_MAGENTA);
        plot(&c, o->tx0, o->ty0, r + 2, COL_MAGENTA);
        plot(&c, o->tx1, o->ty1, r + 2, COL_MAGENTA);
    }
    ok = write_png_indexed(path, c.px, ow, oh, (const unsigned char (*)[3])pal, N_COLOURS, o ? o->ppm * f : 0);
    cli_free(c.px);
    return ok;
}

/* ---- JSON / SVG / DXF output ------------------------------------------------ */
enum { FMT_JSON, FMT_SVG, FMT_PNG, FMT_DXF };

/* The format from OUT's extension (OUT NULL or "-": JSON on stdout); -1
   when unknown or (allow_png 0) PNG. */
static int output_format(const char *out, int allow_png)
{
    char ext[16];
    if (!out || !strcmp(out, "-")) return FMT_JSON;
    pc_cli_ext(out, ext, sizeof ext);
    if (!strcmp(ext, "json")) return FMT_JSON;
    if (!strcmp(ext, "svg")) return FMT_SVG;
    if (!strcmp(ext, "dxf")) return FMT_DXF;
    if (allow_png && !strcmp(ext, "png")) return FMT_PNG;
    return -1;
}

/* Where px/mm came from, for the JSON's "image": "px_per_mm_source". */
enum { SRC_NONE, SRC_CALLER, SRC_PHYS, SRC_TEST_BOX };
static const char *source_json(int src)
{
    return src == SRC_CALLER ? "\"caller\"" : src == SRC_PHYS ? "\"png-phys\"" : src == SRC_TEST_BOX ? "\"test-box\"" : "null";
}
static const char *source_words(int src)
{
    return src == SRC_CALLER ? "given" : src == SRC_PHYS ? "from the PNG's pHYs chunk" : src == SRC_TEST_BOX ? "from the test box" : "unknown";
}

/* The JSON "image" fields of the scale: ", \"px_per_mm_source\": ..." and,
   when a test box was measured, ", \"test_box_px\": [W, H]" (its inner sides). */
static void scale_fields(char *buf, size_t cap, int src, int box_found, double box_w, double box_h)
{
    int k = snprintf(buf, cap, ", \"px_per_mm_source\": %s", source_json(src));
    if (box_found && k > 0 && (size_t)k < cap)
        snprintf(buf + k, cap - (size_t)k, ", \"test_box_px\": [%.2f, %.2f]", box_w, box_h);
}

/* pc_write_fn into a growing buffer */
typedef struct membuf { char *p; size_t n, cap; int failed; } membuf;
static int membuf_write(void *user, const void *data, size_t n)
{
    membuf *b = (membuf *)user;
    if (b->failed) return 0;
    if (n > b->cap - b->n) {
        size_t nc = b->cap ? b->cap : 1 << 16;
        char *np;
        while (nc - b->n < n) {
            if (nc > ((size_t)-1) / 2) { b->failed = 1; return 0; }
            nc *= 2;
        }
        np = (char *)realloc(b->p, nc);
        if (!np) { b->failed = 1; return 0; }
        b->p = np; b->cap = nc;
    }
    memcpy(b->p + b->n, data, n);
    b->n += n;
    return 1;
}

/* pc_write_json's bytes with the fields `extra` (", \"name\": value...")
   added to "image" (after its "px_per_mm" field, which the writer puts last
   in that object) */
static pc_status write_json_extra(FILE *f, const pc_sheet_info *sheet, const pc_panel *panels, int n,
                                  const char *extra)
{
    membuf b;
    pc_status st;
    const char *key = "\"px_per_mm\": ", *at, *end;
    size_t head;
    memset(&b, 0, sizeof b);
    st = pc_write_json(sheet, panels, n, membuf_write, &b);
    if (st != PC_OK) { free(b.p); return b.failed ? PC_ERR_NOMEM : st; }
    at = NULL;
    if (b.n > 0 && membuf_write(&b, "", 1)) {      /* a NUL for strstr, not written */
        b.n--;
        at = strstr(b.p, key);
    }
    end = at ? strchr(at, '}') : NULL;
    head = end ? (size_t)(end - b.p) : b.n;
    if (fwrite(b.p, 1, head, f) != head ||
        (end && (fputs(extra, f) == EOF || fwrite(end, 1, b.n - head, f) != b.n - head))) st = PC_ERR_WRITE;
    free(b.p);
    return st;
}

/* Writes the panels as JSON, SVG or DXF to out (NULL: stdout); on failure
   removes the file and gives the one-line reason in *why. image_extra
   (NULL: none): fields added to the JSON's "image" (write_json_extra). */
static int write_panels(const char *out, int fmt, const pc_sheet_info *sheet, const pc_panel *panels,
                        int n, const char *image_extra, const char **why)
{
    FILE *f;
    pc_status st;
    int ok = 1;
    errno = 0;
    f = out ? fopen(out, "wb") : stdout;
    if (!f) { *why = strerror(errno); return 0; }
    st = fmt == FMT_SVG ? pc_write_svg(sheet, panels, n, pc_cli_file_write, f)
       : fmt == FMT_DXF ? pc_write_dxf(sheet, panels, n, pc_cli_file_write, f)
       : image_extra    ? write_json_extra(f, sheet, panels, n, image_extra)
                        : pc_write_json(sheet, panels, n, pc_cli_file_write, f);
    if (st != PC_OK) { ok = 0; *why = st == PC_ERR_WRITE && errno ? strerror(errno) : pc_status_str(st); }
    if (out) { if (fclose(f) != 0 && ok) { ok = 0; *why = strerror(errno); } }
    else if (fflush(f) != 0 && ok) { ok = 0; *why = "write failed"; }
    if (!ok && out) remove(out);
    return ok;
}

/* ---- extract ---------------------------------------------------------------- */
typedef struct click { double x, y; const char *text; } click;

static int is_opt(const char *a, const char *name, const char **inline_val)
{
    size_t n = strlen(name);
    *inline_val = NULL;
    if (strncmp(a, name, n)) return 0;
    if (a[n] == 0) return 1;
    if (a[n] == '=' && name[1] == '-') { *inline_val = a + n + 1; return 1; }
    return 0;
}

/* Writes the panels to OUT in format fmt (a PNG overlay needs the grey scan
   and takes o); 0, or EXIT_BAD after a one-line message. */
static int emit_panels(const char *cmd, const char *out, int fmt, const unsigned char *grey,
                       const pc_sheet_info *sheet, const pc_panel *panels, int n, const char *image_extra,
                       const overlay *o)
{
    const char *why = NULL;
    int ok;
    if (fmt == FMT_PNG) {
        ok = write_png(out, grey, sheet->width, sheet->height, panels, n, o);
        if (!ok) why = "cannot write PNG";
    } else ok = write_panels(out, fmt, sheet, panels, n, image_extra, &why);
    if (ok) return 0;
    fprintf(stderr, "panelcut: %s: %s: %s\n", cmd, out ? out : "standard output", why);
    return EXIT_BAD;
}

static char *read_file(const char *path, size_t *len, const char **why);

/* Loads IMAGE with stb_image and converts it to 8-bit grey; NULL (and a
   one-line message naming the command and the file) on failure. *phys_ppm:
   the px/mm of the file's PNG pHYs chunk (pc_png.h: metre unit, square
   pixels, 0.5..1000 px/mm), 0 when it has none or none usable. */
static unsigned char *load_grey(const char *cmd, const char *image, int *w, int *h, double *phys_ppm)
{
    int ch, unit;
    pc_image view;
    pc_status st;
    unsigned char *grey, *pixels;
    char *bytes;
    size_t len = 0;
    const char *why = NULL;
    uint32_t ppx, ppy;
    *phys_ppm = 0;
    bytes = read_file(image, &len, &why);
    if (!bytes) {
        fprintf(stderr, "panelcut: %s: %s: cannot read image: %s\n", cmd, image, why);
        return NULL;
    }
    if (pc_png_phys((const unsigned char *)bytes, len, &ppx, &ppy, &unit))
        pc_png_phys_px_per_mm(ppx, ppy, unit, phys_ppm);
    if (!pc_jpeg_dht_ok((const unsigned char *)bytes, len)) {
        free(bytes);
        fprintf(stderr, "panelcut: %s: %s: cannot read image: bad JPEG Huffman table\n", cmd, image);
        return NULL;
    }
    pixels = len <= 0x7fffffff ? stbi_load_from_memory((const unsigned char *)bytes, (int)len, w, h, &ch, 0) : NULL;
    free(bytes);
    if (!pixels) {
        fprintf(stderr, "panelcut: %s: %s: cannot read image: %s\n", cmd, image,
                len > 0x7fffffff ? "file too large" : stbi_failure_reason());
        return NULL;
    }
    view.width = *w; view.height = *h; view.stride = *w * ch; view.channels = ch; view.data = pixels;
    st = pc_image_check(&view);
    if (st != PC_OK) {
        fprintf(stderr, "panelcut: %s: %s: image %dx%d: %s\n", cmd, image, *w, *h, pc_status_str(st));
        stbi_image_free(pixels);
        return NULL;
    }
    if (ch == 1) return pixels;   /* already grey: no copy (cli_free frees it) */
    grey = (unsigned char *)cli_alloc((size_t)*w * (size_t)*h);
    if (!grey) {
        fprintf(stderr, "panelcut: %s: %s: out of memory for a %dx%d image\n", cmd, image, *w, *h);
        stbi_image_free(pixels);
        return NULL;
    }
    st = pc_grey(&view, grey, *w);
    stbi_image_free(pixels);
    if (st != PC_OK) {
        fprintf(stderr, "panelcut: %s: %s: grey conversion: %s\n", cmd, image, pc_status_str(st));
        cli_free(grey);
        return NULL;
    }
    return grey;
}

/* The printed test box measured without a scale (pc_find_panels with
   seeds_only: no extraction; about 0.1 s on a 13.5 Mpx sheet): 1 with its
   corners in ov, its inner sides and its px/mm; 0 when none is found. */
static int measure_test_box(const pc_image *view, pc_edge_kind edge, double bw, double bh, overlay *ov,
                            double *w_px, double *h_px, double *box_ppm)
{
    pc_sheet_params sp;
    pc_sheet_result info;
    pc_allocator al = cli_allocator();
    pc_panel *none = NULL;
    int n_none = 0, found = 0, k;
    memset(&sp, 0, sizeof sp);
    sp.extract.edge = edge;
    sp.test_box_w_mm = pc_cli_real(bw);
    sp.test_box_h_mm = pc_cli_real(bh);
    sp.seeds_only = 1;
    sp.max_panels = 4096;      /* more closed marks: no box looked for */
    memset(&info, 0, sizeof info);
    if (pc_find_panels(view, &sp, &al, &none, &n_none, &info) != PC_OK) return 0;
    if (info.test_box_found) {
        found = 1;
        ov->n_box = 4;
        for (k = 0; k < 4; k++) {
            ov->bx[k] = pc_cli_double(info.test_box[k].x);
            ov->by[k] = pc_cli_double(info.test_box[k].y);
        }
        *w_px = pc_cli_double(info.test_box_w_px);
        *h_px = pc_cli_double(info.test_box_h_px);
        *box_ppm = pc_cli_double(info.test_box_px_per_mm);
    }
    pc_sheet_free(none, n_none, &info);
    return found;
}

/* A pHYs scale against the test box printed on the sheet: more than 5 %
   apart (a default 72 or 96 dpi chunk of a program that did not scan the
   sheet; the library would then not know the box and count it as a panel)
   the chunk is not plausible and the box's scale is taken (*ppm, *src);
   1..5 % apart the chunk is kept with a note (a print not at 100 % makes
   the box differ from the scan's resolution). */
static void phys_vs_box(const char *cmd, int quiet, double *ppm, int *src, double box_ppm)
{
    double e = *ppm / box_ppm - 1;
    if (fabs(e) <= 0.01) return;
    if (!quiet)
        fprintf(stderr, "panelcut: %s: the PNG's pHYs chunk says %.6f px/mm, the test box %.6f (%+.1f %%): %s\n",
                cmd, *ppm, box_ppm, 100 * e, fabs(e) > 0.05 ? "pHYs ignored" : "pHYs used");
    if (fabs(e) > 0.05) { *ppm = box_ppm; *src = SRC_TEST_BOX; }
}

/* A click's extraction, a job of cli_run: writes only its own slot. */
typedef struct click_job {
    const pc_image *view;
    const click *clicks;
    pc_extract_params p;
    pc_panel *panels;
    pc_status *st;
    click_progress *cp;
    pc_allocator al;
} click_job;

static void click_job_run(void *ctx, int i)
{
    click_job *cj = (click_job *)ctx;
    pc_extract_params p = cj->p;
    p.progress = progress_cb;
    p.progress_user = &cj->cp[i];
    cj->st[i] = pc_extract_panel(cj->view, pc_point_make(pc_cli_real(cj->clicks[i].x), pc_cli_real(cj->clicks[i].y)),
                                 &p, &cj->al, &cj->panels[i]);
}

static int cmd_extract(int argc, char **argv)
{
    static const char *cmd = "extract";
    click clicks[MAX_CLICKS];
    int n_clicks = 0, i, dpi_given = 0, ppm_given = 0, no_darts = 0, quiet = 0, fmt, src = SRC_NONE;
    int box_found = 0;
    double px_per_mm = 0, err_max = 0, v, phys = 0, bw = 0, bh = 0, box_w = 0, box_h = 0;
    char extra[160];
    overlay ov;
    pc_edge_kind edge = PC_EDGE_AUTO;
    const char *image = NULL, *out = NULL;
    unsigned char *grey;
    int w, h;
    pc_image view;
    pc_panel *panels;
    pc_sheet_info sheet;
    progress pr;
    pc_status sts[MAX_CLICKS];
    click_progress cps[MAX_CLICKS];
    int jobs = default_jobs();

    memset(&ov, 0, sizeof ov);
    ov.f = 1;
    for (i = 0; i < argc; i++) {
        const char *a = argv[i], *val = NULL;
#define NEED_VALUE(name)                                                        \
        do { if (!val) { if (i + 1 >= argc) return usage_error(cmd, "missing value after", name); \
                         val = argv[++i]; } } while (0)
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) { fputs(extract_help, stdout); return 0; }
        else if (is_opt(a, "--at", &val)) {
            NEED_VALUE("--at");
            if (n_clicks == MAX_CLICKS) return usage_error(cmd, "too many --at (at most 256)", val);
            if (!pc_cli_pair(val, &clicks[n_clicks].x, &clicks[n_clicks].y) ||
                fabs(clicks[n_clicks].x) > 1e6 || fabs(clicks[n_clicks].y) > 1e6)
                return usage_error(cmd, "--at wants X,Y (two numbers), got", val);
            clicks[n_clicks].text = val;
            n_clicks++;
        } else if (is_opt(a, "--dpi", &val)) {
            NEED_VALUE("--dpi");
            if (!pc_cli_number(val, &v) || v <= 0 || v > 100000)
                return usage_error(cmd, "--dpi wants a positive number, got", val);
            px_per_mm = v / 25.4;
            dpi_given = 1;
        } else if (is_opt(a, "--px-per-mm", &val)) {
            NEED_VALUE("--px-per-mm");
            if (!pc_cli_number(val, &v) || v <= 0 || v > 10000)
                return usage_error(cmd, "--px-per-mm wants a positive number, got", val);
            px_per_mm = v;
            ppm_given = 1;
        } else if (is_opt(a, "--test-box", &val)) {
            NEED_VALUE("--test-box");
            if (!pc_cli_pair(val, &bw, &bh) || bw <= 0 || bh <= 0 || bw > 10000 || bh > 10000)
                return usage_error(cmd, "--test-box wants W,H in mm, got", val);
        } else if (is_opt(a, "--png-scale", &val)) {
            NEED_VALUE("--png-scale");
            if (!pc_cli_number(val, &v) || v < 0.01 || v > 1)
                return usage_error(cmd, "--png-scale wants a number in 0.01..1, got", val);
            ov.f = v;
        } else if (is_opt(a, "--edge", &val)) {
            NEED_VALUE("--edge");
            if (!strcmp(val, "line")) edge = PC_EDGE_LINE;
            else if (!strcmp(val, "fill")) edge = PC_EDGE_FILL;
            else if (!strcmp(val, "auto")) edge = PC_EDGE_AUTO;
            else return usage_error(cmd, "--edge wants line, fill or auto, got", val);
        } else if (is_opt(a, "--err-max", &val)) {
            NEED_VALUE("--err-max");
            if (!pc_cli_number(val, &v) || v <= 0 || v > 1000)
                return usage_error(cmd, "--err-max wants a positive number of px, got", val);
            err_max = v;
        } else if (is_opt(a, "--jobs", &val) || !strcmp(a, "-j")) {
            NEED_VALUE("--jobs");
            if (!pc_cli_number(val, &v) || v < 1 || v > 64 || v != (int)v)
                return usage_error(cmd, "--jobs wants a whole number 1..64, got", val);
            jobs = (int)v;
        } else if (!strcmp(a, "--no-darts")) no_darts = 1;
        else if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) quiet = 1;
        else if (!strcmp(a, "-o") || is_opt(a, "--output", &val)) {
            NEED_VALUE("-o");
            out = val;
        } else if (a[0] == '-' && a[1] != 0) return usage_error(cmd, "unknown option", a);
        else if (image) return usage_error(cmd, "more than one IMAGE", a);
        else image = a;
#undef NEED_VALUE
    }
    if (!image) return usage_error(cmd, "missing IMAGE", NULL);
    if (n_clicks == 0) return usage_error(cmd, "missing --at X,Y (one per panel)", NULL);
    if (dpi_given && ppm_given) return usage_error(cmd, "give --dpi or --px-per-mm, not both", NULL);
    if (out && !*out) return usage_error(cmd, "empty output name", NULL);
    fmt = output_format(out, 1);
    if (fmt < 0) return usage_error(cmd, "output format unknown (want .json, .svg, .dxf or .png)", out);
    if (out && !strcmp(out, "-")) out = NULL;

    grey = load_grey(cmd, image, &w, &h, &phys);
    if (!grey) return EXIT_BAD;
    view.width = w; view.height = h;
    view.stride = w; view.channels = 1; view.data = grey;
    /* the scale: the caller's, else the PNG's pHYs, else the test box */
    if (px_per_mm > 0) src = SRC_CALLER;
    else if (phys > 0) { px_per_mm = phys; src = SRC_PHYS; }
    if (src != SRC_CALLER) {   /* the test box: the scale, or a check of the pHYs one */
        double box_ppm = 0;
        box_found = measure_test_box(&view, edge, bw, bh, &ov, &box_w, &box_h, &box_ppm);
        if (box_found && src == SRC_NONE) { px_per_mm = box_ppm; src = SRC_TEST_BOX; }
        else if (box_found) phys_vs_box(cmd, quiet, &px_per_mm, &src, box_ppm);
    }
    if (!quiet && (src == SRC_PHYS || src == SRC_TEST_BOX))
        fprintf(stderr, "panelcut: %s: %.6f px/mm %s\n", cmd, px_per_mm, source_words(src));

    panels = (pc_panel *)calloc((size_t)n_clicks, sizeof *panels);
    if (!panels) { cli_free(grey); fprintf(stderr, "panelcut: %s: out of memory\n", cmd); return EXIT_BAD; }
    memset(&pr, 0, sizeof pr);
    pr.enabled = !quiet && isatty(fileno(stderr));
    pr.n_clicks = n_clicks;
    pr.last_stage = -1;
#ifdef CLI_THREADS
    pthread_mutex_init(&pr.lock, NULL);
#endif
    {   /* one job per click, on --jobs threads; the first failing click is reported */
        click_job cj;
        cli_runner run, inner;
        memset(&cj, 0, sizeof cj);
        cj.al = cli_allocator();
        cj.view = &view; cj.clicks = clicks; cj.panels = panels; cj.st = sts; cj.cp = cps;
        cj.p.edge = edge;
        cj.p.px_per_mm = pc_cli_real(px_per_mm);
        cj.p.err_max = pc_cli_real(err_max);
        cj.p.no_darts = no_darts;
        for (i = 0; i < n_clicks; i++) { cps[i].pr = &pr; cps[i].click = i + 1; sts[i] = PC_ERR_CANCELLED; }
        run.jobs = jobs;
        if (n_clicks == 1 && jobs > 1) {   /* one click: its stages' steps on the threads */
            inner.jobs = jobs;
            cj.p.parallel.run = cli_run;
            cj.p.parallel.user = &inner;
        }
        cli_run(&run, n_clicks, click_job_run, &cj);
    }
#ifdef CLI_THREADS
    pthread_mutex_destroy(&pr.lock);
#endif
    for (i = 0; i < n_clicks && sts[i] == PC_OK; i++) {}
    if (i < n_clicks) {
        int j;
        progress_clear(&pr);
        fprintf(stderr, "panelcut: %s: %s: click %d (%s): %s\n", cmd, image, i + 1, clicks[i].text,
                pc_status_str(sts[i]));
        for (j = 0; j < n_clicks; j++) if (sts[j] == PC_OK) pc_panel_free(&panels[j]);
        free(panels);
        cli_free(grey);
        return EXIT_BAD;
    }
    progress_clear(&pr);

    sheet.width = w;
    sheet.height = h;
    sheet.px_per_mm = pc_cli_real(px_per_mm);
    {
        int rc;
        scale_fields(extra, sizeof extra, src, box_found, box_w, box_h);
        ov.ppm = px_per_mm;
        rc = emit_panels(cmd, out, fmt, grey, &sheet, panels, n_clicks, extra, &ov);
        for (i = 0; i < n_clicks; i++) pc_panel_free(&panels[i]);
        free(panels);
        cli_free(grey);
        return rc;
    }
}

/* ---- auto: every panel of a sheet, no clicks (pc_find_panels) ---------------- */
static const char *auto_help =
    "usage: panelcut auto IMAGE [--dpi N | --px-per-mm S] [--edge line|fill|auto]\n"
    "                     [--test-box W,H] [--png-scale F] [-j N] [-q] [-o OUT]\n"
    "\n"
    "Finds every panel of a whole sheet (text, legends, arrows, the test box and\n"
    "small marks left out), in reading order. The scale is the one given, else\n"
    "the PNG's pHYs chunk (metre unit, square pixels, 0.5..1000 px/mm; not when\n"
    "the test box disagrees by more than 5 %), else the printed test box's\n"
    "(inner box W x H mm, default 100,50); the JSON's\n"
    "image.px_per_mm_source says which (\"caller\", \"png-phys\", \"test-box\" or\n"
    "null) and image.test_box_px gives the box's measured inner sides.\n"
    "OUT: .json (default: standard output), .svg, .dxf or .png (the overlay, as\n"
    "for extract, with the test box in cyan; --png-scale F draws it at F times\n"
    "the sheet's size, 0.01..1). -j, --jobs N: the panels extracted on N\n"
    "threads at once (1..64; default the online processors, at most 8; the\n"
    "output is the same for every N).\n";

static int cmd_auto(int argc, char **argv)
{
    static const char *cmd = "auto";
    const char *image = NULL, *out = NULL;
    double px_per_mm = 0, v, bw = 0, bh = 0, phys = 0;
    pc_edge_kind edge = PC_EDGE_AUTO;
    int i, w, h, fmt, n = 0, quiet = 0, src;
    char extra[160];
    overlay ov;
    unsigned char *grey;
    pc_image view;
    pc_sheet_params sp;
    pc_sheet_result info;
    pc_allocator al = cli_allocator();
    pc_panel *panels = NULL;
    pc_sheet_info sheet;
    pc_status st;
    cli_runner run;
    int jobs = default_jobs();
    memset(&ov, 0, sizeof ov);
    ov.f = 1;
    for (i = 0; i < argc; i++) {
        const char *a = argv[i], *val = NULL;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) { fputs(auto_help, stdout); return 0; }
        if (is_opt(a, "--dpi", &val) || is_opt(a, "--px-per-mm", &val)) {
            int dpi = !strncmp(a, "--dpi", 5);
            if (!val) { if (i + 1 >= argc) return usage_error(cmd, "missing value after", a); val = argv[++i]; }
            if (!pc_cli_number(val, &v) || v <= 0 || v > 100000) return usage_error(cmd, "wants a positive number, got", val);
            px_per_mm = dpi ? v / 25.4 : v;
        } else if (is_opt(a, "--edge", &val)) {
            if (!val) { if (i + 1 >= argc) return usage_error(cmd, "missing value after", a); val = argv[++i]; }
            if (!strcmp(val, "line")) edge = PC_EDGE_LINE;
            else if (!strcmp(val, "fill")) edge = PC_EDGE_FILL;
            else if (!strcmp(val, "auto")) edge = PC_EDGE_AUTO;
            else return usage_error(cmd, "--edge wants line, fill or auto, got", val);
        } else if (is_opt(a, "--test-box", &val)) {
            if (!val) { if (i + 1 >= argc) return usage_error(cmd, "missing value after", a); val = argv[++i]; }
            if (!pc_cli_pair(val, &bw, &bh) || bw <= 0 || bh <= 0 || bw > 10000 || bh > 10000)
                return usage_error(cmd, "--test-box wants W,H in mm, got", val);
        } else if (is_opt(a, "--png-scale", &val)) {
            if (!val) { if (i + 1 >= argc) return usage_error(cmd, "missing value after", a); val = argv[++i]; }
            if (!pc_cli_number(val, &v) || v < 0.01 || v > 1)
                return usage_error(cmd, "--png-scale wants a number in 0.01..1, got", val);
            ov.f = v;
        } else if (is_opt(a, "--jobs", &val) || !strcmp(a, "-j")) {
            if (!val) { if (i + 1 >= argc) return usage_error(cmd, "missing value after", a); val = argv[++i]; }
            if (!pc_cli_number(val, &v) || v < 1 || v > 64 || v != (int)v)
                return usage_error(cmd, "--jobs wants a whole number 1..64, got", val);
            jobs = (int)v;
        } else if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) quiet = 1;
        else if (!strcmp(a, "-o") || is_opt(a, "--output", &val)) {
            if (!val) { if (i + 1 >= argc) return usage_error(cmd, "missing value after", "-o"); val = argv[++i]; }
            out = val;
        } else if (a[0] == '-' && a[1] != 0) return usage_error(cmd, "unknown option", a);
        else if (image) return usage_error(cmd, "more than one IMAGE", a);
        else image = a;
    }
    (void)quiet;
    if (!image) return usage_error(cmd, "missing IMAGE", NULL);
    if (out && !*out) return usage_error(cmd, "empty output name", NULL);
    fmt = output_format(out, 1);
    if (fmt < 0) return usage_error(cmd, "output format unknown (want .json, .svg, .dxf or .png)", out);
    if (out && !strcmp(out, "-")) out = NULL;
    grey = load_grey(cmd, image, &w, &h, &phys);
    if (!grey) return EXIT_BAD;
    view.width = w; view.height = h;
    view.stride = w; view.channels = 1; view.data = grey;
    memset(&sp, 0, sizeof sp);
    sp.extract.edge = edge;
    /* the caller's scale, else the pHYs chunk's (checked against the test
       box); else pc_find_panels looks for the test box */
    if (px_per_mm <= 0 && phys > 0) {
        overlay tmp;
        double a_px, b_px, box_ppm, use = phys;
        int s2 = SRC_PHYS;
        memset(&tmp, 0, sizeof tmp);
        if (measure_test_box(&view, edge, bw, bh, &tmp, &a_px, &b_px, &box_ppm)) {
            phys_vs_box(cmd, quiet, &use, &s2, box_ppm);
            if (s2 == SRC_TEST_BOX) phys = 0;   /* pc_find_panels takes the box */
        }
    }
    sp.extract.px_per_mm = pc_cli_real(px_per_mm > 0 ? px_per_mm : phys);
    sp.test_box_w_mm = pc_cli_real(bw);
    sp.test_box_h_mm = pc_cli_real(bh);
    memset(&info, 0, sizeof info);
    run.jobs = jobs;
    sp.parallel.run = cli_run;   /* the panels' extractions on --jobs threads */
    sp.parallel.user = &run;
    st = pc_find_panels(&view, &sp, &al, &panels, &n, &info);
    if (st != PC_OK) {
        fprintf(stderr, "panelcut: %s: %s: %s\n", cmd, image, pc_status_str(st));
        cli_free(grey);
        return EXIT_BAD;
    }
    src = info.scale_source == PC_SCALE_CALLER ? (px_per_mm > 0 ? SRC_CALLER : SRC_PHYS)
        : info.scale_source == PC_SCALE_TEST_BOX ? SRC_TEST_BOX : SRC_NONE;
    if (!quiet) {
        fprintf(stderr, "panelcut: %s: %d panels", cmd, n);
        if (src == SRC_NONE) fprintf(stderr, ", scale unknown");
        else fprintf(stderr, ", %.6f px/mm %s", pc_cli_double(info.px_per_mm), source_words(src));
        if (info.test_box_found)
            fprintf(stderr, ", test box %.2f x %.2f px", pc_cli_double(info.test_box_w_px),
                    pc_cli_double(info.test_box_h_px));
        fprintf(stderr, "%s\n", info.failed ? " (some seeds not extracted)" : "");
    }
    sheet.width = w; sheet.height = h; sheet.px_per_mm = info.px_per_mm;
    scale_fields(extra, sizeof extra, src, info.test_box_found, pc_cli_double(info.test_box_w_px),
                 pc_cli_double(info.test_box_h_px));
    ov.ppm = pc_cli_double(info.px_per_mm);
    if (info.test_box_found) {
        int k;
        ov.n_box = 4;
        for (k = 0; k < 4; k++) { ov.bx[k] = pc_cli_double(info.test_box[k].x); ov.by[k] = pc_cli_double(info.test_box[k].y); }
    }
    i = emit_panels(cmd, out, fmt, grey, &sheet, panels, n, extra, &ov); /* 0 or EXIT_BAD */
    pc_sheet_free(panels, n, &info);
    cli_free(grey);
    return i;
}

/* ---- resize ------------------------------------------------------------------ */
#define MAX_PAIRS 1024
#define MAX_JSON_BYTES ((size_t)1 << 29) /* 512 MiB */

/* The whole file in a malloc'd buffer; NULL with errno-style reason in *why. */
static char *read_file(const char *path, size_t *len, const char **why)
{
    FILE *f;
    char *buf = NULL, *nb;
    size_t cap = 0, n = 0, r;
    errno = 0;
    f = fopen(path, "rb");
    if (!f) { *why = strerror(errno); return NULL; }
    for (;;) {
        if (n == cap) {
            cap = cap ? cap * 2 : 65536;
            if (cap > MAX_JSON_BYTES) { *why = "file too large"; free(buf); fclose(f); return NULL; }
            nb = (char *)realloc(buf, cap + 1);
            if (!nb) { *why = "out of memory"; free(buf); fclose(f); return NULL; }
            buf = nb;
        }
        r = fread(buf + n, 1, cap - n, f);
        n += r;
        if (r == 0) break;
    }
    if (ferror(f)) { *why = errno ? strerror(errno) : "read error"; free(buf); fclose(f); return NULL; }
    fclose(f);
    buf[n] = 0;
    *len = n;
    return buf;
}

/* "A,B,C,D" as 4 finite numbers (into v[0..3]); 0 when malformed. */
static int parse_quad(const char *s, size_t len, double v[4])
{
    char buf[256];
    const char *c;
    int k = 0;
    if (len == 0 || len >= sizeof buf) return 0;
    memcpy(buf, s, len);
    buf[len] = 0;
    c = buf;
    for (k = 0; k < 4; k++) {
        const char *comma = strchr(c, ',');
        char num[64];
        size_t m = comma ? (size_t)(comma - c) : strlen(c);
        if ((k < 3) != (comma != NULL) || m == 0 || m >= sizeof num) return 0;
        memcpy(num, c, m);
        num[m] = 0;
        if (!pc_cli_number(num, &v[k]) || fabs(v[k]) > 1e6) return 0;
        if (comma) c = comma + 1;
    }
    return 1;
}

/* "X1,Y1,X2,Y2:U1,V1,U2,V2" */
static int parse_tape(const char *s, double a[4], double b[4])
{
    const char *colon = strchr(s, ':');
    if (!colon || strchr(colon + 1, ':')) return 0;
    return parse_quad(s, (size_t)(colon - s), a) && parse_quad(colon + 1, strlen(colon + 1), b);
}

/* "X,Y:U,V;X,Y:U,V..." into src/dst (cap pairs); the count, or -1. */
static int parse_pairs(const char *s, pc_point *src, pc_point *dst, int cap)
{
    int n = 0;
    while (*s) {
        const char *semi = strchr(s, ';'), *colon;
        size_t len = semi ? (size_t)(semi - s) : strlen(s);
        char buf[256];
        double x, y, u, v;
        if (len == 0 || len >= sizeof buf || n == cap) return -1;
        memcpy(buf, s, len);
        buf[len] = 0;
        colon = strchr(buf, ':');
        if (!colon || strchr(colon + 1, ':')) return -1;
        buf[colon - buf] = 0;
        if (!pc_cli_pair(buf, &x, &y) || !pc_cli_pair(colon + 1, &u, &v)) return -1;
        if (fabs(x) > 1e6 || fabs(y) > 1e6 || fabs(u) > 1e6 || fabs(v) > 1e6) return -1;
        src[n] = pc_point_make(pc_cli_real(x), pc_cli_real(y));
        dst[n] = pc_point_make(pc_cli_real(u), pc_cli_real(v));
        n++;
        if (!semi) break;
        s = semi + 1;
        if (!*s) return -1; /* trailing ';' */
    }
    return n;
}

static const char *resize_help =
    "usage: panelcut resize PANELS.json (--tape X1,Y1,X2,Y2:U1,V1,U2,V2 |\n"
    "                       --pairs X,Y:U,V[;X,Y:U,V...] [--model M]) [options]\n"
    "\n"
    "Moves every panel of PANELS.json (panelcut's JSON, as `extract` writes it)\n"
    "onto another size or body. Coordinates in px as in the JSON; U,V in the\n"
    "target image's px.\n"
    "\n"
    "options:\n"
    "  --tape T          the panel's tape X1,Y1 -> X2,Y2 and the target's tape\n"
    "                    U1,V1 -> U2,V2: rotation, one scale and translation\n"
    "                    (the paper's section 3.1; never a reflection)\n"
    "  --pairs P         point pairs X,Y:U,V separated by ';' (up to 1024)\n"
    "  --model M         for --pairs: similarity (>= 2 pairs, least squares),\n"
    "                    affine (>= 3), projective (>= 4, a photo at an angle)\n"
    "                    or warp (>= 2 landmarks: grading; see the README).\n"
    "                    Default: similarity for 2 pairs, affine for more\n"
    "  --err-max E       Bezier refitting error in px for projective and warp\n"
    "                    (default 0.5)\n"
    "  --size W,H        the target image's size written in the output\n"
    "                    (default: the input's)\n"
    "  --px-per-mm S     the target image's scale (default: the input's)\n"
    "  -o, --output OUT  .json (default, standard output for none or \"-\"),\n"
    "                    .svg or .dxf\n"
    "  -q, --quiet       no residual / reflection notes on standard error\n"
    "  -h, --help        this text\n";

static int cmd_resize(int argc, char **argv)
{
    static const char *cmd = "resize";
    const char *in = NULL, *out = NULL, *tape = NULL, *pairs = NULL, *model = NULL, *why = NULL;
    double err_max = 0, px_per_mm = -1, v, size_w = -1, size_h = -1;
    int i, quiet = 0, fmt, n_pairs = 0, n_panels = 0, reflects = 0, ok;
    static pc_point src[MAX_PAIRS], dst[MAX_PAIRS];
    char *text;
    size_t len;
    char err[200];
    pcj_sheet js;
    pc_panel *panels, *outp;
    pc_transform t;
    pc_real rms = 0;
    pc_status st = PC_OK;
    pc_sheet_info sheet;
    enum { M_SIM, M_AFF, M_PROJ, M_WARP } m = M_SIM;

    for (i = 0; i < argc; i++) {
        const char *a = argv[i], *val = NULL;
#define NEED_VALUE(name)                                                        \
        do { if (!val) { if (i + 1 >= argc) return usage_error(cmd, "missing value after", name); \
                         val = argv[++i]; } } while (0)
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) { fputs(resize_help, stdout); return 0; }
        else if (is_opt(a, "--tape", &val)) { NEED_VALUE("--tape"); tape = val; }
        else if (is_opt(a, "--pairs", &val)) { NEED_VALUE("--pairs"); pairs = val; }
        else if (is_opt(a, "--model", &val)) { NEED_VALUE("--model"); model = val; }
        else if (is_opt(a, "--err-max", &val)) {
            NEED_VALUE("--err-max");
            if (!pc_cli_number(val, &v) || v <= 0 || v > 1000)
                return usage_error(cmd, "--err-max wants a positive number of px, got", val);
            err_max = v;
        } else if (is_opt(a, "--px-per-mm", &val)) {
            NEED_VALUE("--px-per-mm");
            if (!pc_cli_number(val, &v) || v <= 0 || v > 10000)
                return usage_error(cmd, "--px-per-mm wants a positive number, got", val);
            px_per_mm = v;
        } else if (is_opt(a, "--size", &val)) {
            NEED_VALUE("--size");
            if (!pc_cli_pair(val, &size_w, &size_h) || size_w < 1 || size_h < 1 || size_w > PC_MAX_SIDE ||
                size_h > PC_MAX_SIDE || size_w != floor(size_w) || size_h != floor(size_h))
                return usage_error(cmd, "--size wants W,H (whole px), got", val);
        } else if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) quiet = 1;
        else if (!strcmp(a, "-o") || is_opt(a, "--output", &val)) { NEED_VALUE("-o"); out = val; }
        else if (a[0] == '-' && a[1] != 0) return usage_error(cmd, "unknown option", a);
        else if (in) return usage_error(cmd, "more than one PANELS.json", a);
        else in = a;
#undef NEED_VALUE
    }
    if (!in) return usage_error(cmd, "missing PANELS.json", NULL);
    if (!tape == !pairs) return usage_error(cmd, "give --tape or --pairs (one of them)", NULL);
    if (tape && model) return usage_error(cmd, "--model goes with --pairs, not --tape", NULL);
    if (out && !*out) return usage_error(cmd, "empty output name", NULL);
    fmt = output_format(out, 0);
    if (fmt < 0) return usage_error(cmd, "output format unknown (want .json, .svg or .dxf)", out);
    if (out && !strcmp(out, "-")) out = NULL;
    if (tape) {
        double a4[4], b4[4];
        if (!parse_tape(tape, a4, b4))
            return usage_error(cmd, "--tape wants X1,Y1,X2,Y2:U1,V1,U2,V2 (numbers), got", tape);
        src[0] = pc_point_make(pc_cli_real(a4[0]), pc_cli_real(a4[1]));
        src[1] = pc_point_make(pc_cli_real(a4[2]), pc_cli_real(a4[3]));
        dst[0] = pc_point_make(pc_cli_real(b4[0]), pc_cli_real(b4[1]));
        dst[1] = pc_point_make(pc_cli_real(b4[2]), pc_cli_real(b4[3]));
        n_pairs = 2;
    } else {
        n_pairs = parse_pairs(pairs, src, dst, MAX_PAIRS);
        if (n_pairs < 1) return usage_error(cmd, "--pairs wants X,Y:U,V[;X,Y:U,V...] (numbers), got", pairs);
        if (!model) m = n_pairs <= 2 ? M_SIM : M_AFF;
        else if (!strcmp(model, "similarity")) m = M_SIM;
        else if (!strcmp(model, "affine")) m = M_AFF;
        else if (!strcmp(model, "projective")) m = M_PROJ;
        else if (!strcmp(model, "warp")) m = M_WARP;
        else return usage_error(cmd, "--model wants similarity, affine, projective or warp, got", model);
        {
            static const int need[4] = { 2, 3, 4, 2 };
            static const char *names[4] = { "similarity", "affine", "projective", "warp" };
            if (n_pairs < need[m]) {
                char msg[96];
                snprintf(msg, sizeof msg, "--model %s needs at least %d pairs, got", names[m], need[m]);
                snprintf(err, sizeof err, "%d", n_pairs);
                return usage_error(cmd, msg, err);
            }
        }
    }

    /* the transform (before reading the file: a bad tape is the argument's fault) */
    if (tape) st = pc_transform_similarity_2pt(src[0], src[1], dst[0], dst[1], &t);
    else if (m == M_SIM) st = pc_transform_fit_similarity(src, dst, n_pairs, &t, &rms);
    else if (m == M_AFF) st = pc_transform_fit_affine(src, dst, n_pairs, &t, &rms, &reflects);
    else if (m == M_PROJ) st = pc_transform_fit_projective(src, dst, n_pairs, &t, &rms, &reflects);
    if (st != PC_OK) {
        fprintf(stderr, "panelcut: %s: %s: %s\n", cmd, tape ? "--tape" : "--pairs", pc_status_str(st));
        return EXIT_BAD;
    }
    if (!quiet && !tape && m != M_WARP)
        fprintf(stderr, "panelcut: %s: %s fit of %d pairs, rms residual %.3f px\n", cmd,
                m == M_SIM ? "similarity" : m == M_AFF ? "affine" : "projective", n_pairs, pc_cli_double(rms));
    if (reflects && !quiet)
        fprintf(stderr, "panelcut: %s: note: the transform mirrors the panels (reflection)\n", cmd);

    text = read_file(in, &len, &why);
    if (!text) { fprintf(stderr, "panelcut: %s: %s: cannot read: %s\n", cmd, in, why); return EXIT_BAD; }
    ok = pcj_read_panels(text, len, &js, &panels, &n_panels, err, sizeof err);
    free(text);
    if (!ok) { fprintf(stderr, "panelcut: %s: %s: %s\n", cmd, in, err); return EXIT_BAD; }

    outp = (pc_panel *)calloc((size_t)n_panels, sizeof *outp);
    if (!outp) { pcj_free_panels(panels, n_panels); fprintf(stderr, "panelcut: %s: out of memory\n", cmd); return EXIT_BAD; }
    for (i = 0; i < n_panels; i++) {
        st = m == M_WARP ? pc_panel_warp(&panels[i], src, dst, n_pairs, pc_cli_real(err_max), NULL, &outp[i])
                         : pc_panel_transform(&panels[i], &t, pc_cli_real(err_max), NULL, &outp[i]);
        if (st != PC_OK) {
            fprintf(stderr, "panelcut: %s: %s: panel %d: %s\n", cmd, in, i, pc_status_str(st));
            pcj_free_panels(outp, i);
            pcj_free_panels(panels, n_panels);
            return EXIT_BAD;
        }
    }
    pcj_free_panels(panels, n_panels);
    sheet.width = size_w > 0 ? (int)size_w : js.width;
    sheet.height = size_h > 0 ? (int)size_h : js.height;
    sheet.px_per_mm = pc_cli_real(px_per_mm > 0 ? px_per_mm : js.px_per_mm);
    ok = write_panels(out, fmt, &sheet, outp, n_panels, NULL, &why);
    pcj_free_panels(outp, n_panels);
    if (!ok) {
        fprintf(stderr, "panelcut: %s: %s: %s\n", cmd, out ? out : "standard output", why);
        return EXIT_BAD;
    }
    return 0;
}

/* ---- body -------------------------------------------------------------------- */
static const char *body_help =
    "usage: panelcut body MESH.obj [--view front|side] --px-per-mm S -o VIEW.png\n"
    "                     [--margin M] [--tape-at HEIGHT_MM --fraction F [--ease E]]\n"
    "                     [--panels PANELS.json]\n"
    "       panelcut body MESH.obj --girth-at HEIGHT_MM\n"
    "\n"
    "MESH.obj: a triangle mesh in mm (+y up, facing +z), read by examples/pc_obj.h.\n"
    "\n"
    "With -o: renders the body's orthographic front (or side) view, the body in\n"
    "one grey value on white, and prints the mm-to-px mapping as JSON:\n"
    "  {\"image\": ..., \"width\": W, \"height\": H, \"view\": ..., \"px_per_mm\": S,\n"
    "   \"ox\": OX, \"oy\": OY}   px = OX + S * x_mm (side: z_mm), py = OY - S * y_mm\n"
    "With --tape-at the JSON also gives \"tape\": [U1, V1, U2, V2], the target tape\n"
    "for `resize --tape` on that view: F * girth + E mm long at that height, from\n"
    "the centre line outwards (F = 0.25 for a quarter panel).\n"
    "With --panels the view is drawn as an overlay instead: the silhouette\n"
    "lightened, the panels of PANELS.json (in the view's px, as `resize --tape`\n"
    "with the tape above writes them) in red, their darts in green and the tape\n"
    "in magenta (a palette PNG with the view's scale in its pHYs chunk).\n"
    "With --girth-at: prints {\"height_mm\": H, \"girth_mm\": G, \"loops\": N} (G: the\n"
    "torso's girth as a tape measure reads it, N: loops the plane cuts).\n"
    "\n"
    "options:\n"
    "  --view V          front (default) or side\n"
    "  --px-per-mm S     the view's scale\n"
    "  --margin M        px of paper round the body (default 10)\n"
    "  --panels P        draw the panels of P (panelcut JSON) over the view\n"
    "  -h, --help        this text\n";

static int cmd_body(int argc, char **argv)
{
    static const char *cmd = "body";
    const char *mesh = NULL, *out = NULL, *why = NULL, *panels_json = NULL;
    double ppm = 0, girth_at = -1, tape_at = -1, fraction = 0, ease = 0, v, margin = 10;
    int i, fraction_given = 0, ease_given = 0;
    pc_body_view view = PC_VIEW_FRONT;
    pc_obj obj;
    pc_status st;
    char ext[16];

    for (i = 0; i < argc; i++) {
        const char *a = argv[i], *val = NULL;
#define NEED_VALUE(name)                                                        \
        do { if (!val) { if (i + 1 >= argc) return usage_error(cmd, "missing value after", name); \
                         val = argv[++i]; } } while (0)
#define NUMBER(name, lo, hi, dst)                                                \
        do { NEED_VALUE(name); if (!pc_cli_number(val, &v) || v < (lo) || v > (hi)) \
                 return usage_error(cmd, name " wants a number in " #lo ".." #hi ", got", val); \
             dst = v; } while (0)
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) { fputs(body_help, stdout); return 0; }
        else if (is_opt(a, "--view", &val)) {
            NEED_VALUE("--view");
            if (!strcmp(val, "front")) view = PC_VIEW_FRONT;
            else if (!strcmp(val, "side")) view = PC_VIEW_SIDE;
            else return usage_error(cmd, "--view wants front or side, got", val);
        } else if (is_opt(a, "--px-per-mm", &val)) {
            NUMBER("--px-per-mm", 0.001, 100, ppm);
        } else if (is_opt(a, "--margin", &val)) {
            NUMBER("--margin", 0, 10000, margin);
        } else if (is_opt(a, "--girth-at", &val)) {
            NUMBER("--girth-at", -30000, 30000, girth_at);
        } else if (is_opt(a, "--tape-at", &val)) {
            NUMBER("--tape-at", -30000, 30000, tape_at);
        } else if (is_opt(a, "--fraction", &val)) {
            NUMBER("--fraction", 0.001, 1, fraction);
            fraction_given = 1;
        } else if (is_opt(a, "--ease", &val)) {
            NUMBER("--ease", -1000, 1000, ease);
            ease_given = 1;
        } else if (is_opt(a, "--panels", &val)) { NEED_VALUE("--panels"); panels_json = val; }
        else if (!strcmp(a, "-o") || is_opt(a, "--output", &val)) { NEED_VALUE("-o"); out = val; }
        else if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) { /* nothing to silence */ }
        else if (a[0] == '-' && a[1] != 0) return usage_error(cmd, "unknown option", a);
        else if (mesh) return usage_error(cmd, "more than one MESH", a);
        else mesh = a;
#undef NUMBER
#undef NEED_VALUE
    }
    if (!mesh) return usage_error(cmd, "missing MESH.obj", NULL);
    if ((girth_at != -1) == (out != NULL)) return usage_error(cmd, "give -o VIEW.png or --girth-at H (one of them)", NULL);
    if (out) {
        if (ppm <= 0) return usage_error(cmd, "missing --px-per-mm S for the view", NULL);
        pc_cli_ext(out, ext, sizeof ext);
        if (strcmp(ext, "png")) return usage_error(cmd, "the view is written as .png, got", out);
        if ((tape_at != -1) != fraction_given || (ease_given && tape_at == -1))
            return usage_error(cmd, "--tape-at and --fraction go together (and --ease with them)", NULL);
    } else if (tape_at != -1 || fraction_given || ease_given || panels_json)
        return usage_error(cmd, "--tape-at / --fraction / --ease / --panels go with -o VIEW.png", NULL);

    errno = 0;
    if (pc_obj_load(mesh, &obj) != 0) {
        why = errno ? strerror(errno) : "not a triangle mesh";
        fprintf(stderr, "panelcut: %s: %s: cannot read mesh: %s\n", cmd, mesh, why);
        return EXIT_BAD;
    }
    if (obj.nv < 3 || obj.nt < 1) {
        fprintf(stderr, "panelcut: %s: %s: cannot read mesh: no triangles\n", cmd, mesh);
        pc_obj_free(&obj);
        return EXIT_BAD;
    }
    if (girth_at != -1) {
        pc_body_slice sl;
        st = pc_body_girth(obj.verts, obj.nv, obj.tris, obj.nt, pc_cli_real(girth_at), NULL, &sl);
        pc_obj_free(&obj);
        if (st != PC_OK) {
            fprintf(stderr, "panelcut: %s: %s: girth at %g mm: %s\n", cmd, mesh, girth_at, pc_status_str(st));
            return EXIT_BAD;
        }
        printf("{\"height_mm\": %.2f, \"girth_mm\": %.2f, \"loops\": %d}\n", girth_at, pc_cli_double(sl.girth),
               sl.n_loops);
        return fflush(stdout) == 0 ? 0 : EXIT_BAD;
    }
    {
        unsigned char *px = NULL;
        int w, h, okw;
        pc_body_map map;
        pc_point sp, ep;
        int with_tape = tape_at != -1;
        st = pc_body_render(obj.verts, obj.nv, obj.tris, obj.nt, view, pc_cli_real(ppm), (int)margin, NULL, &px,
                            &w, &h, &map);
        if (st != PC_OK) {
            pc_obj_free(&obj);
            fprintf(stderr, "panelcut: %s: %s: render: %s\n", cmd, mesh, pc_status_str(st));
            return EXIT_BAD;
        }
        if (with_tape) {
            pc_body_slice sl;
            st = pc_body_girth(obj.verts, obj.nv, obj.tris, obj.nt, pc_cli_real(tape_at), NULL, &sl);
            if (st == PC_OK) st = pc_body_tape(&sl, &map, pc_cli_real(fraction), pc_cli_real(ease), &sp, &ep);
            if (st != PC_OK) {
                pc_free(NULL, px);
                pc_obj_free(&obj);
                fprintf(stderr, "panelcut: %s: %s: tape at %g mm: %s\n", cmd, mesh, tape_at, pc_status_str(st));
                return EXIT_BAD;
            }
        }
        pc_obj_free(&obj);
        if (panels_json) {   /* the panels (and the tape) drawn over the view */
            char err[200], *text;
            size_t len;
            pcj_sheet js;
            pc_panel *pans = NULL;
            int n_pans = 0, ok;
            overlay ov;
            text = read_file(panels_json, &len, &why);
            if (!text) {
                pc_free(NULL, px);
                fprintf(stderr, "panelcut: %s: %s: cannot read: %s\n", cmd, panels_json, why);
                return EXIT_BAD;
            }
            ok = pcj_read_panels(text, len, &js, &pans, &n_pans, err, sizeof err);
            free(text);
            if (!ok) {
                pc_free(NULL, px);
                fprintf(stderr, "panelcut: %s: %s: %s\n", cmd, panels_json, err);
                return EXIT_BAD;
            }
            if (js.width != w || js.height != h)
                fprintf(stderr, "panelcut: %s: note: %s is for a %dx%d image, the view is %dx%d "
                        "(resize --size %d,%d puts that in)\n", cmd, panels_json, js.width, js.height, w, h, w, h);
            memset(&ov, 0, sizeof ov);
            ov.f = 1;
            ov.ppm = pc_cli_double(map.scale);
            ov.plain = 1;
            if (with_tape) {
                ov.tape = 1;
                ov.tx0 = pc_cli_double(sp.x); ov.ty0 = pc_cli_double(sp.y);
                ov.tx1 = pc_cli_double(ep.x); ov.ty1 = pc_cli_double(ep.y);
            }
            okw = write_png(out, px, w, h, pans, n_pans, &ov);
            pcj_free_panels(pans, n_pans);
        } else okw = stbi_write_png(out, w, h, 1, px, w);
        pc_free(NULL, px);
        if (!okw) {
            fprintf(stderr, "panelcut: %s: %s: cannot write PNG\n", cmd, out);
            return EXIT_BAD;
        }
        printf("{\"image\": \"%s\", \"width\": %d, \"height\": %d, \"view\": \"%s\", \"px_per_mm\": %.6f, "
               "\"ox\": %.3f, \"oy\": %.3f", out, w, h, view == PC_VIEW_SIDE ? "side" : "front",
               pc_cli_double(map.scale), pc_cli_double(map.ox), pc_cli_double(map.oy));
        if (with_tape)
            printf(", \"tape\": [%.2f, %.2f, %.2f, %.2f]", pc_cli_double(sp.x), pc_cli_double(sp.y),
                   pc_cli_double(ep.x), pc_cli_double(ep.y));
        printf("}\n");
        return fflush(stdout) == 0 ? 0 : EXIT_BAD;
    }
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fputs(main_help, stderr);
        return EXIT_USAGE;
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
        fputs(main_help, stdout);
        return 0;
    }
    if (!strcmp(argv[1], "--version") || !strcmp(argv[1], "-V")) {
        printf("panelcut %s\n", PANELCUT_VERSION);
        return 0;
    }
    if (!strcmp(argv[1], "extract")) return cmd_extract(argc - 2, argv + 2);
    if (!strcmp(argv[1], "resize")) return cmd_resize(argc - 2, argv + 2);
    if (!strcmp(argv[1], "body")) return cmd_body(argc - 2, argv + 2);
    if (!strcmp(argv[1], "auto")) return cmd_auto(argc - 2, argv + 2);
    return usage_error(NULL, "unknown command", argv[1]);
}
