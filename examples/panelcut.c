/* panelcut - the command-line tool.

     panelcut extract IMAGE --at X,Y [--at X,Y ...] [--dpi N | --px-per-mm S]
                      [--edge line|fill|auto] [--err-max E] [--no-darts]
                      [--quiet] [-o OUT]
     panelcut --help | --version | extract --help

   One panel per click. OUT's extension picks the format: .json (default, on
   standard output when there is no -o or OUT is "-"), .svg, or .png (the
   scan in grey with the fitted curves, control points and darts drawn over
   it). Exit 0 on success, 1 on bad input (a one-line message naming the
   file, the argument or the failed stage), 2 on a usage error.

   The tool only parses arguments, loads the image with stb_image and writes
   files with stdio; everything else is the library. */
#define _POSIX_C_SOURCE 200809L
#include "panelcut.h"
#include "pc_cli_util.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define STB_IMAGE_IMPLEMENTATION
#define STBI_FAILURE_USERMSG
#define STBI_MAX_DIMENSIONS PANELCUT_MAX_SIDE /* larger images are refused anyway */
#include <stb_image.h>
#define STB_IMAGE_WRITE_IMPLEMENTATION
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
    "            Bezier curves with its darts (JSON, SVG or a PNG overlay)\n"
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
    "  --edge KIND       line (drawn outline), fill (cut piece on a contrasting\n"
    "                    ground) or auto (default)\n"
    "  --err-max E       largest Bezier fitting error in px (default 0.5)\n"
    "  --no-darts        skip dart detection\n"
    "  -o, --output OUT  output file; its extension picks the format: .json,\n"
    "                    .svg or .png (overlay of the curves on the scan).\n"
    "                    Default: JSON on standard output (also for OUT \"-\")\n"
    "  -q, --quiet       no progress bar (it is shown only when standard\n"
    "                    error is a terminal)\n"
    "  -h, --help        this text\n";

/* ---- errors --------------------------------------------------------------- */
static int usage_error(const char *cmd, const char *msg, const char *arg)
{
    fprintf(stderr, "panelcut: %s%s%s%s%s\n", cmd ? cmd : "", cmd ? ": " : "", msg,
            arg ? ": " : "", arg ? arg : "");
    fprintf(stderr, "Try 'panelcut %s--help'.\n", cmd ? "extract " : "");
    return EXIT_USAGE;
}

/* ---- progress bar on stderr ------------------------------------------------ */
typedef struct progress {
    int enabled, click, n_clicks, last_stage, last_fill, drawn;
} progress;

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
    progress *pr = (progress *)user;
    char bar[BAR + 1];
    int fill, i;
    if (!pr->enabled) return 0;
    if (total <= 0) total = 1;
    if (done < 0) done = 0;
    if (done > total) done = total;
    fill = (int)((long long)done * BAR / total);
    if (stage == pr->last_stage && fill == pr->last_fill) return 0;
    pr->last_stage = stage;
    pr->last_fill = fill;
    for (i = 0; i < BAR; i++) bar[i] = i < fill ? '#' : '.';
    bar[BAR] = 0;
    fprintf(stderr, "\rclick %d/%d [%s] %-12s", pr->click, pr->n_clicks, bar, stage_name(stage));
    fflush(stderr);
    pr->drawn = 1;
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
typedef struct canvas { unsigned char *rgb; int w, h, r; } canvas;

static void plot(canvas *c, double x, double y, int r, const unsigned char col[3])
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
            memcpy(c->rgb + ((size_t)py * (size_t)c->w + (size_t)px) * 3, col, 3);
        }
}

static void line(canvas *c, double x0, double y0, double x1, double y1, int r,
                 const unsigned char col[3])
{
    double len = hypot(x1 - x0, y1 - y0);
    int n = (int)(len * 2) + 1, i;
    if (!(len < 1e6)) return;
    for (i = 0; i <= n; i++) {
        double t = (double)i / n;
        plot(c, x0 + (x1 - x0) * t, y0 + (y1 - y0) * t, r, col);
    }
}

static void square(canvas *c, double x, double y, int r, const unsigned char col[3])
{
    int cx, cy, dx, dy;
    if (!(x > -1e6 && x < 1e6 && y > -1e6 && y < 1e6)) return;
    cx = (int)floor(x + 0.5);
    cy = (int)floor(y + 0.5);
    for (dy = -r; dy <= r; dy++)
        for (dx = -r; dx <= r; dx++) {
            int px = cx + dx, py = cy + dy;
            if (px < 0 || py < 0 || px >= c->w || py >= c->h) continue;
            memcpy(c->rgb + ((size_t)py * (size_t)c->w + (size_t)px) * 3, col, 3);
        }
}

static int write_png(const char *path, const unsigned char *grey, int w, int h,
                     const pc_panel *panels, int n)
{
    static const unsigned char red[3] = { 214, 39, 40 }, blue[3] = { 31, 119, 180 },
                               orange[3] = { 255, 127, 14 }, green[3] = { 44, 160, 44 },
                               magenta[3] = { 200, 0, 200 }, lblue[3] = { 120, 170, 230 };
    canvas c;
    size_t npx = (size_t)w * (size_t)h, i;
    int p, s, k, ok, r = 1 + (w > h ? w : h) / 2000;
    if (npx / (size_t)h != (size_t)w || npx > ((size_t)-1) / 3) return 0;
    c.rgb = (unsigned char *)malloc(npx * 3);
    if (!c.rgb) return 0;
    c.w = w; c.h = h; c.r = r;
    for (i = 0; i < npx; i++) {
        unsigned char v = (unsigned char)(96 + grey[i] * 159 / 255); /* lightened grey */
        c.rgb[3 * i] = c.rgb[3 * i + 1] = c.rgb[3 * i + 2] = v;
    }
    for (p = 0; p < n; p++) {
        const pc_panel *pn = &panels[p];
        for (s = 0; s < pn->n_segments; s++) {
            double X[4], Y[4];
            for (k = 0; k < 4; k++) {
                X[k] = pc_cli_double(pn->segments[s].p[k].x);
                Y[k] = pc_cli_double(pn->segments[s].p[k].y);
            }
            line(&c, X[0], Y[0], X[1], Y[1], 0, lblue);
            line(&c, X[3], Y[3], X[2], Y[2], 0, lblue);
        }
        for (s = 0; s < pn->n_segments; s++) {
            double X[4], Y[4], len = 0, px, py;
            int steps;
            for (k = 0; k < 4; k++) {
                X[k] = pc_cli_double(pn->segments[s].p[k].x);
                Y[k] = pc_cli_double(pn->segments[s].p[k].y);
                if (k) len += hypot(X[k] - X[k - 1], Y[k] - Y[k - 1]);
            }
            if (!(len < 1e6)) continue;
            steps = (int)(len * 2) + 2;
            px = X[0]; py = Y[0];
            for (k = 1; k <= steps; k++) {
                double t = (double)k / steps, u = 1 - t;
                double x = u * u * u * X[0] + 3 * u * u * t * X[1] + 3 * u * t * t * X[2] + t * t * t * X[3];
                double y = u * u * u * Y[0] + 3 * u * u * t * Y[1] + 3 * u * t * t * Y[2] + t * t * t * Y[3];
                line(&c, px, py, x, y, r, red);
                px = x; py = y;
            }
        }
        if (pn->n_segments == 0)
            for (s = 0; s < pn->n_boundary; s++) {
                pc_point a = pn->boundary[s], b = pn->boundary[(s + 1) % pn->n_boundary];
                line(&c, pc_cli_double(a.x), pc_cli_double(a.y), pc_cli_double(b.x),
                     pc_cli_double(b.y), r, red);
            }
        for (s = 0; s < pn->n_segments; s++) {
            square(&c, pc_cli_double(pn->segments[s].p[1].x), pc_cli_double(pn->segments[s].p[1].y), r + 1, blue);
            square(&c, pc_cli_double(pn->segments[s].p[2].x), pc_cli_double(pn->segments[s].p[2].y), r + 1, blue);
            square(&c, pc_cli_double(pn->segments[s].p[0].x), pc_cli_double(pn->segments[s].p[0].y), r + 2, orange);
        }
        for (s = 0; s < pn->n_darts; s++) {
            const pc_dart *d = &pn->darts[s];
            double ax = pc_cli_double(d->apex.x), ay = pc_cli_double(d->apex.y);
            for (k = 0; k < 2; k++)
                line(&c, pc_cli_double(d->legs[k].x), pc_cli_double(d->legs[k].y), ax, ay, r, green);
            plot(&c, ax, ay, r + 3, green);
        }
        {
            double cx = pc_cli_double(pn->click.x), cy = pc_cli_double(pn->click.y);
            int a = 4 + 2 * r;
            line(&c, cx - a, cy, cx + a, cy, r, magenta);
            line(&c, cx, cy - a, cx, cy + a, r, magenta);
        }
    }
    ok = stbi_write_png(path, w, h, 3, c.rgb, w * 3);
    free(c.rgb);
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

static int cmd_extract(int argc, char **argv)
{
    static const char *cmd = "extract";
    click clicks[MAX_CLICKS];
    int n_clicks = 0, i, dpi_given = 0, ppm_given = 0, no_darts = 0, quiet = 0, fmt;
    double px_per_mm = 0, err_max = 0, v;
    pc_edge_kind edge = PC_EDGE_AUTO;
    const char *image = NULL, *out = NULL;
    char ext[16];
    unsigned char *pixels, *grey;
    int w, h, ch;
    pc_image view;
    pc_status st;
    pc_panel *panels;
    pc_sheet_info sheet;
    progress pr;
    enum { FMT_JSON, FMT_SVG, FMT_PNG, FMT_DXF };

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
    fmt = FMT_JSON;
    if (out && strcmp(out, "-")) {
        pc_cli_ext(out, ext, sizeof ext);
        if (!strcmp(ext, "json")) fmt = FMT_JSON;
        else if (!strcmp(ext, "svg")) fmt = FMT_SVG;
        else if (!strcmp(ext, "png")) fmt = FMT_PNG;
        else if (!strcmp(ext, "dxf")) fmt = FMT_DXF;
        else return usage_error(cmd, "output format unknown (want .json, .svg, .dxf or .png)", out);
    } else out = NULL;

    pixels = stbi_load(image, &w, &h, &ch, 0);
    if (!pixels) {
        fprintf(stderr, "panelcut: %s: %s: cannot read image: %s\n", cmd, image, stbi_failure_reason());
        return EXIT_BAD;
    }
    view.width = w; view.height = h; view.stride = w * ch; view.channels = ch; view.data = pixels;
    st = pc_image_check(&view);
    if (st != PC_OK) {
        fprintf(stderr, "panelcut: %s: %s: image %dx%d: %s\n", cmd, image, w, h, pc_status_str(st));
        stbi_image_free(pixels);
        return EXIT_BAD;
    }
    grey = (unsigned char *)malloc((size_t)w * (size_t)h);
    if (!grey) {
        fprintf(stderr, "panelcut: %s: %s: out of memory for a %dx%d image\n", cmd, image, w, h);
        stbi_image_free(pixels);
        return EXIT_BAD;
    }
    st = pc_grey(&view, grey, w);
    stbi_image_free(pixels);
    if (st != PC_OK) {
        fprintf(stderr, "panelcut: %s: %s: grey conversion: %s\n", cmd, image, pc_status_str(st));
        free(grey);
        return EXIT_BAD;
    }
    view.stride = w; view.channels = 1; view.data = grey;

    panels = (pc_panel *)calloc((size_t)n_clicks, sizeof *panels);
    if (!panels) { free(grey); fprintf(stderr, "panelcut: %s: out of memory\n", cmd); return EXIT_BAD; }
    memset(&pr, 0, sizeof pr);
    pr.enabled = !quiet && isatty(fileno(stderr));
    pr.n_clicks = n_clicks;
    pr.last_stage = -1;
    for (i = 0; i < n_clicks; i++) {
        pc_extract_params p;
        memset(&p, 0, sizeof p);
        p.edge = edge;
        p.px_per_mm = pc_cli_real(px_per_mm);
        p.err_max = pc_cli_real(err_max);
        p.no_darts = no_darts;
        p.progress = progress_cb;
        p.progress_user = &pr;
        pr.click = i + 1;
        pr.last_stage = -1;
        st = pc_extract_panel(&view, pc_point_make(pc_cli_real(clicks[i].x), pc_cli_real(clicks[i].y)),
                              &p, NULL, &panels[i]);
        if (st != PC_OK) {
            int j;
            progress_clear(&pr);
            fprintf(stderr, "panelcut: %s: %s: click %d (%s): %s\n", cmd, image, i + 1, clicks[i].text,
                    pc_status_str(st));
            for (j = 0; j < i; j++) pc_panel_free(&panels[j]);
            free(panels);
            free(grey);
            return EXIT_BAD;
        }
    }
    progress_clear(&pr);

    sheet.width = w;
    sheet.height = h;
    sheet.px_per_mm = pc_cli_real(px_per_mm);
    {
        int ok = 1;
        const char *why = NULL;
        if (fmt == FMT_PNG) {
            ok = write_png(out, grey, w, h, panels, n_clicks);
            if (!ok) why = "cannot write PNG";
        } else {
            FILE *f;
            errno = 0;
            f = out ? fopen(out, "wb") : stdout;
            if (!f) { ok = 0; why = strerror(errno); }
            else {
                st = fmt == FMT_SVG ? pc_write_svg(&sheet, panels, n_clicks, pc_cli_file_write, f)
                   : fmt == FMT_DXF ? pc_write_dxf(&sheet, panels, n_clicks, pc_cli_file_write, f)
                                    : pc_write_json(&sheet, panels, n_clicks, pc_cli_file_write, f);
                if (st != PC_OK) { ok = 0; why = st == PC_ERR_WRITE && errno ? strerror(errno) : pc_status_str(st); }
                if (out) { if (fclose(f) != 0 && ok) { ok = 0; why = strerror(errno); } }
                else if (fflush(f) != 0 && ok) { ok = 0; why = "write failed"; }
                if (!ok && out) remove(out);
            }
        }
        for (i = 0; i < n_clicks; i++) pc_panel_free(&panels[i]);
        free(panels);
        free(grey);
        if (!ok) {
            fprintf(stderr, "panelcut: %s: %s: %s\n", cmd, out ? out : "standard output", why);
            return EXIT_BAD;
        }
    }
    return 0;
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
    return usage_error(NULL, "unknown command", argv[1]);
}
