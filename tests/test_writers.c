/* test_writers.c - pc_write_json, pc_write_svg and pc_write_dxf: panels built by hand with
   known Bezier segments, the output parsed back (a minimal JSON parser here,
   a minimal path-data reader for SVG) and the values compared. */
#include "panelcut.h"
#include "pc_test.h"
#include <math.h>

/* ---- reals <-> double (the test's own reference arithmetic) ----------- */
#ifdef PANELCUT_FIXED
static pc_real R(double v) { return (pc_real)llround(v * 65536.0); }
static double D(pc_real r) { return r / 65536.0; }
#else
static pc_real R(double v) { return (pc_real)v; }
static double D(pc_real r) { return (double)r; }
#endif

/* ---- a growing memory sink, and one that fails ------------------------- */
typedef struct sink {
    char *buf; size_t len, cap;
    int calls, fail_at;     /* fail_at: the call number (1-based) that fails; 0 never */
    size_t max_chunk; int zero_calls, calls_after_fail, failed;
} sink;

static int sink_write(void *user, const void *data, size_t n)
{
    sink *s = (sink *)user;
    s->calls++;
    if (s->failed) s->calls_after_fail++;
    if (n == 0) s->zero_calls++;
    if (n > s->max_chunk) s->max_chunk = n;
    if (s->fail_at && s->calls >= s->fail_at) { s->failed = 1; return 0; }
    if (s->len + n + 1 > s->cap) {
        size_t c = s->cap ? s->cap : 4096;
        while (c < s->len + n + 1) c *= 2;
        s->buf = (char *)realloc(s->buf, c);
        s->cap = c;
    }
    memcpy(s->buf + s->len, data, n);
    s->len += n;
    s->buf[s->len] = 0;
    return 1;
}

/* ---- minimal JSON parser to a tree ------------------------------------- */
enum { J_NULL, J_NUM, J_STR, J_ARR, J_OBJ, J_BOOL };
typedef struct jv {
    int type; double num; char *str;
    struct jv *items; char **keys; int n;
} jv;
typedef struct jp { const char *s; int err; } jp;

static void jws(jp *p) { while (*p->s == ' ' || *p->s == '\n' || *p->s == '\t' || *p->s == '\r') p->s++; }

static char *jstring(jp *p)
{
    const char *b;
    char *r;
    if (*p->s != '"') { p->err = 1; return NULL; }
    b = ++p->s;
    while (*p->s && *p->s != '"') { if (*p->s == '\\') p->s++; if (*p->s) p->s++; }
    if (*p->s != '"') { p->err = 1; return NULL; }
    r = (char *)malloc((size_t)(p->s - b) + 1);
    memcpy(r, b, (size_t)(p->s - b));
    r[p->s - b] = 0;
    p->s++;
    return r;
}

static void jparse(jp *p, jv *v)
{
    memset(v, 0, sizeof *v);
    jws(p);
    if (p->err) return;
    if (*p->s == '{' || *p->s == '[') {
        int obj = *p->s == '{';
        char close = obj ? '}' : ']';
        v->type = obj ? J_OBJ : J_ARR;
        p->s++;
        jws(p);
        if (*p->s == close) { p->s++; return; }
        for (;;) {
            jv item;
            char *key = NULL;
            jws(p);
            if (obj) {
                key = jstring(p);
                if (p->err) { free(key); return; }
                jws(p);
                if (*p->s != ':') { free(key); p->err = 1; return; }
                p->s++;
            }
            jparse(p, &item);
            v->items = (jv *)realloc(v->items, sizeof(jv) * (size_t)(v->n + 1));
            v->keys = (char **)realloc(v->keys, sizeof(char *) * (size_t)(v->n + 1));
            v->items[v->n] = item;
            v->keys[v->n] = key;
            v->n++;
            if (p->err) return;
            jws(p);
            if (*p->s == ',') { p->s++; continue; }
            if (*p->s == close) { p->s++; return; }
            p->err = 1;
            return;
        }
    } else if (*p->s == '"') {
        v->type = J_STR;
        v->str = jstring(p);
    } else if (!strncmp(p->s, "null", 4)) {
        v->type = J_NULL; p->s += 4;
    } else if (!strncmp(p->s, "true", 4) || !strncmp(p->s, "false", 5)) {
        v->type = J_BOOL; v->num = *p->s == 't'; p->s += *p->s == 't' ? 4 : 5;
    } else {
        /* JSON number grammar: -? (0 | [1-9][0-9]*) (. [0-9]+)? */
        const char *b = p->s;
        char *end;
        if (*p->s == '-') p->s++;
        if (*p->s == '0') p->s++;
        else if (*p->s >= '1' && *p->s <= '9') while (*p->s >= '0' && *p->s <= '9') p->s++;
        else { p->err = 1; return; }
        if (*p->s == '.') {
            p->s++;
            if (!(*p->s >= '0' && *p->s <= '9')) { p->err = 1; return; }
            while (*p->s >= '0' && *p->s <= '9') p->s++;
        }
        v->type = J_NUM;
        v->num = strtod(b, &end);
        if (end != p->s) p->err = 1;
    }
}

static void jfree(jv *v)
{
    int i;
    for (i = 0; i < v->n; i++) { jfree(&v->items[i]); free(v->keys ? v->keys[i] : NULL); }
    free(v->items); free(v->keys); free(v->str);
}

static int jparse_doc(const char *s, jv *v)
{
    jp p;
    p.s = s; p.err = 0;
    jparse(&p, v);
    jws(&p);
    if (*p.s) p.err = 1;
    return !p.err;
}

static const jv *jget(const jv *o, const char *key)
{
    int i;
    if (!o || o->type != J_OBJ) return NULL;
    for (i = 0; i < o->n; i++) if (!strcmp(o->keys[i], key)) return &o->items[i];
    return NULL;
}
static const jv *jat(const jv *a, int i)
{
    if (!a || a->type != J_ARR || i < 0 || i >= a->n) return NULL;
    return &a->items[i];
}
static double jnum(const jv *v) { return v && v->type == J_NUM ? v->num : NAN; }

/* ---- panels built by hand ---------------------------------------------- */
static pc_bezier line_seg(double x0, double y0, double x1, double y1)
{
    pc_bezier b;
    int i;
    for (i = 0; i < 4; i++) {
        b.p[i].x = R(x0 + (x1 - x0) * i / 3.0);
        b.p[i].y = R(y0 + (y1 - y0) * i / 3.0);
    }
    return b;
}

static pc_bezier cubic(double x0, double y0, double x1, double y1,
                       double x2, double y2, double x3, double y3)
{
    pc_bezier b;
    b.p[0] = pc_point_make(R(x0), R(y0)); b.p[1] = pc_point_make(R(x1), R(y1));
    b.p[2] = pc_point_make(R(x2), R(y2)); b.p[3] = pc_point_make(R(x3), R(y3));
    return b;
}

/* A 20.25 x 20.25 px square at (10.25, 5.75), clockwise on screen. */
static pc_bezier square_segs[4];
static pc_panel square_panel(void)
{
    pc_panel p;
    memset(&p, 0, sizeof p);
    square_segs[0] = line_seg(10.25, 5.75, 30.5, 5.75);
    square_segs[1] = line_seg(30.5, 5.75, 30.5, 26.0);
    square_segs[2] = line_seg(30.5, 26.0, 10.25, 26.0);
    square_segs[3] = line_seg(10.25, 26.0, 10.25, 5.75);
    p.segments = square_segs;
    p.n_segments = 4;
    p.click = pc_point_make(R(12.5), R(3.25));
    p.area = R(410.06);
    p.perimeter = R(81.0);
    return p;
}

/* A circle of radius 50 about (60, 60) as 4 cubics, plus a degenerate one. */
static pc_bezier circle_segs[5];
static pc_panel circle_panel(void)
{
    pc_panel p;
    const double k = 0.5522847498 * 50, c = 60, r = 50;
    memset(&p, 0, sizeof p);
    circle_segs[0] = cubic(c + r, c, c + r, c + k, c + k, c + r, c, c + r);
    circle_segs[1] = cubic(c, c + r, c - k, c + r, c - r, c + k, c - r, c);
    circle_segs[2] = cubic(c - r, c, c - r, c - k, c - k, c - r, c, c - r);
    circle_segs[3] = cubic(c, c - r, c + k, c - r, c + r, c - k, c + r, c);
    circle_segs[4] = cubic(c + r, c, c + r, c, c + r, c, c + r, c);
    p.segments = circle_segs;
    p.n_segments = 5;
    p.click = pc_point_make(R(110), R(60));
    p.area = R(7853.98);
    p.perimeter = R(314.16);
    return p;
}

static void bez_eval(const pc_bezier *b, double t, double *x, double *y)
{
    double u = 1 - t, b0 = u * u * u, b1 = 3 * u * u * t, b2 = 3 * u * t * t, b3 = t * t * t;
    *x = b0 * D(b->p[0].x) + b1 * D(b->p[1].x) + b2 * D(b->p[2].x) + b3 * D(b->p[3].x);
    *y = b0 * D(b->p[0].y) + b1 * D(b->p[1].y) + b2 * D(b->p[2].y) + b3 * D(b->p[3].y);
}

static double seg_dist(double px, double py, double ax, double ay, double bx, double by)
{
    double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy, t = 0;
    if (l2 > 0) { t = ((px - ax) * dx + (py - ay) * dy) / l2; t = t < 0 ? 0 : t > 1 ? 1 : t; }
    dx = ax + t * dx - px; dy = ay + t * dy - py;
    return sqrt(dx * dx + dy * dy);
}

/* Distance from (x, y) to the panel's curves (dense polyline, 4000 per segment). */
static double curve_dist(const pc_panel *p, double x, double y)
{
    double best = 1e30;
    int i, j;
    for (i = 0; i < p->n_segments; i++) {
        double ax, ay, bx, by;
        bez_eval(&p->segments[i], 0, &ax, &ay);
        for (j = 1; j <= 4000; j++) {
            double d;
            bez_eval(&p->segments[i], j / 4000.0, &bx, &by);
            d = seg_dist(x, y, ax, ay, bx, by);
            if (d < best) best = d;
            ax = bx; ay = by;
        }
    }
    return best;
}

static int write_json(const pc_sheet_info *sh, const pc_panel *p, int n, sink *s, jv *doc)
{
    pc_status st;
    memset(s, 0, sizeof *s);
    st = pc_write_json(sh, p, n, sink_write, s);
    if (st != PC_OK) { NOTE("pc_write_json: %s", pc_status_str(st)); return 0; }
    if (!s->buf) return 0;
    if (!jparse_doc(s->buf, doc)) { NOTE("output is not JSON:\n%.400s", s->buf); return 0; }
    return 1;
}

/* ---- JSON tests -------------------------------------------------------- */
TEST(json_schema_top_level_fields)
{
    pc_sheet_info sh = { 640, 480, 0 };
    pc_panel p = square_panel();
    sink s; jv doc;
    const jv *img, *pan, *p0;
    if (!write_json(&sh, &p, 1, &s, &doc)) { CHECK(0, "no JSON"); free(s.buf); return; }
    CHECK(jget(&doc, "panelcut") && jget(&doc, "panelcut")->type == J_STR &&
          !strcmp(jget(&doc, "panelcut")->str, "0.1.0"), "panelcut version field");
    img = jget(&doc, "image");
    CHECK(jnum(jget(img, "width")) == 640 && jnum(jget(img, "height")) == 480,
          "width %g height %g", jnum(jget(img, "width")), jnum(jget(img, "height")));
    pan = jget(&doc, "panels");
    CHECK(pan && pan->type == J_ARR && pan->n == 1, "one panel (%d)", pan ? pan->n : -1);
    p0 = jat(pan, 0);
    CHECK(jnum(jget(p0, "id")) == 0, "id 0");
    CHECK(jget(p0, "segments") && jget(p0, "outline") && jget(p0, "darts") &&
          jget(p0, "area_px") && jget(p0, "perimeter_px") && jget(p0, "click"), "panel fields");
    CHECK(fabs(jnum(jat(jget(p0, "click"), 0)) - 12.5) < 0.005 &&
          fabs(jnum(jat(jget(p0, "click"), 1)) - 3.25) < 0.005, "click");
    jfree(&doc); free(s.buf);
}

TEST(json_px_per_mm_null_when_unknown)
{
    pc_sheet_info sh = { 10, 10, 0 };
    sink s; jv doc;
    if (!write_json(&sh, NULL, 0, &s, &doc)) { CHECK(0, "no JSON"); free(s.buf); return; }
    CHECK(jget(jget(&doc, "image"), "px_per_mm") && jget(jget(&doc, "image"), "px_per_mm")->type == J_NULL,
          "px_per_mm null");
    CHECK(jget(&doc, "panels") && jget(&doc, "panels")->type == J_ARR && jget(&doc, "panels")->n == 0,
          "empty panels array");
    jfree(&doc); free(s.buf);
}

TEST(json_px_per_mm_written_when_known)
{
    pc_sheet_info sh = { 10, 10, 0 };
    sink s; jv doc;
    double got;
    sh.px_per_mm = R(300.0 / 25.4);
    if (!write_json(&sh, NULL, 0, &s, &doc)) { CHECK(0, "no JSON"); free(s.buf); return; }
    got = jnum(jget(jget(&doc, "image"), "px_per_mm"));
    NOTE("px_per_mm 11.811024 written as %.6f", got);
    CHECK(fabs(got - D(sh.px_per_mm)) <= 0.0000005, "px_per_mm %.6f vs %.6f", got, D(sh.px_per_mm));
    jfree(&doc); free(s.buf);
}

TEST(json_segments_round_trip)
{
    pc_sheet_info sh = { 100, 100, 0 };
    pc_panel p[2];
    sink s; jv doc;
    const jv *segs;
    int i, k, q, bad = 0;
    double worst = 0;
    p[0] = square_panel();
    p[1] = circle_panel();
    if (!write_json(&sh, p, 2, &s, &doc)) { CHECK(0, "no JSON"); free(s.buf); return; }
    for (q = 0; q < 2; q++) {
        segs = jget(jat(jget(&doc, "panels"), q), "segments");
        CHECK(segs && segs->n == p[q].n_segments, "panel %d: %d segments", q, segs ? segs->n : -1);
        CHECK(jnum(jget(jat(jget(&doc, "panels"), q), "id")) == q, "id %d", q);
        for (i = 0; segs && i < segs->n; i++) {
            const jv *a = jat(segs, i);
            if (!a || a->n != 8) { bad++; continue; }
            for (k = 0; k < 4; k++) {
                double ex = fabs(jnum(jat(a, 2 * k)) - D(p[q].segments[i].p[k].x));
                double ey = fabs(jnum(jat(a, 2 * k + 1)) - D(p[q].segments[i].p[k].y));
                if (!(ex <= worst)) worst = ex;
                if (!(ey <= worst)) worst = ey;
            }
        }
    }
    NOTE("largest control point error %.5f px", worst);
    CHECK(bad == 0, "%d segments without 8 numbers", bad);
    CHECK(worst <= 0.005, "control points round-trip within 0.005 (%.5f)", worst);
    jfree(&doc); free(s.buf);
}

/* Outline of panel q: spacing <= 1 px, on the curves within 0.008 px, every
   curve point within 0.5 px of a sample, first point not repeated. */
static void check_outline(const pc_panel *p, const jv *outline, const char *what)
{
    int i, n = outline ? outline->n : 0, j;
    double max_gap = 0, max_off = 0, max_cover = 0;
    CHECK(n > 2, "%s: outline has %d points", what, n);
    for (i = 0; i < n; i++) {
        const jv *a = jat(outline, i), *b = jat(outline, (i + 1) % n);
        double dx = jnum(jat(b, 0)) - jnum(jat(a, 0)), dy = jnum(jat(b, 1)) - jnum(jat(a, 1));
        double gap = sqrt(dx * dx + dy * dy), off = curve_dist(p, jnum(jat(a, 0)), jnum(jat(a, 1)));
        if (!(gap <= max_gap)) max_gap = gap;
        if (!(off <= max_off)) max_off = off;
    }
    for (i = 0; i < p->n_segments; i++) {
        for (j = 0; j < 200; j++) {
            double x, y, best = 1e30;
            int m;
            bez_eval(&p->segments[i], j / 200.0, &x, &y);
            for (m = 0; m < n; m++) {
                double dx = jnum(jat(jat(outline, m), 0)) - x, dy = jnum(jat(jat(outline, m), 1)) - y;
                double d = sqrt(dx * dx + dy * dy);
                if (d < best) best = d;
            }
            if (best > max_cover) max_cover = best;
        }
    }
    NOTE("%s: %d points, largest gap %.4f px, largest distance to the curves %.5f px, "
         "largest curve-to-sample %.4f px", what, n, max_gap, max_off, max_cover);
    CHECK(max_gap <= 1.0, "%s: spacing %.4f > 1 px", what, max_gap);
    CHECK(max_off <= 0.008, "%s: a sample is %.5f px off the curves", what, max_off);
    CHECK(max_cover <= 0.5, "%s: a curve point is %.4f px from every sample", what, max_cover);
    if (n > 1) {
        double dx = jnum(jat(jat(outline, 0), 0)) - jnum(jat(jat(outline, n - 1), 0));
        double dy = jnum(jat(jat(outline, 0), 1)) - jnum(jat(jat(outline, n - 1), 1));
        CHECK(sqrt(dx * dx + dy * dy) > 0.01, "%s: first point repeated at the end", what);
    }
}

TEST(json_outline_spacing_and_on_curves)
{
    pc_sheet_info sh = { 200, 200, 0 };
    pc_panel p[2];
    sink s; jv doc;
    p[0] = square_panel();
    p[1] = circle_panel();
    if (!write_json(&sh, p, 2, &s, &doc)) { CHECK(0, "no JSON"); free(s.buf); return; }
    check_outline(&p[0], jget(jat(jget(&doc, "panels"), 0), "outline"), "square");
    check_outline(&p[1], jget(jat(jget(&doc, "panels"), 1), "outline"), "circle");
    /* the first sample is the first segment's start */
    CHECK(fabs(jnum(jat(jat(jget(jat(jget(&doc, "panels"), 1), "outline"), 0), 0)) - 110) < 0.005,
          "circle outline starts at the chain's start");
    jfree(&doc); free(s.buf);
}

TEST(json_outline_of_long_curved_segment)
{
    /* one long S-shaped segment closed by a straight one: speed varies along t */
    pc_sheet_info sh = { 2000, 2000, 0 };
    pc_panel p;
    pc_bezier segs[2];
    sink s; jv doc;
    memset(&p, 0, sizeof p);
    segs[0] = cubic(100, 100, 1500, 50, 200, 1400, 1600, 1500);
    segs[1] = line_seg(1600, 1500, 100, 100);
    p.segments = segs; p.n_segments = 2;
    if (!write_json(&sh, &p, 1, &s, &doc)) { CHECK(0, "no JSON"); free(s.buf); return; }
    check_outline(&p, jget(jat(jget(&doc, "panels"), 0), "outline"), "S curve");
    jfree(&doc); free(s.buf);
}

TEST(json_area_perimeter_written_as_given)
{
    pc_sheet_info sh = { 100, 100, 0 };
    pc_panel p[2];
    sink s; jv doc;
    double a0, p0, a1, p1;
    p[0] = square_panel();
    p[1] = circle_panel();
    if (!write_json(&sh, p, 2, &s, &doc)) { CHECK(0, "no JSON"); free(s.buf); return; }
    a0 = jnum(jget(jat(jget(&doc, "panels"), 0), "area_px"));
    p0 = jnum(jget(jat(jget(&doc, "panels"), 0), "perimeter_px"));
    a1 = jnum(jget(jat(jget(&doc, "panels"), 1), "area_px"));
    p1 = jnum(jget(jat(jget(&doc, "panels"), 1), "perimeter_px"));
    NOTE("area %.2f %.2f, perimeter %.2f %.2f", a0, a1, p0, p1);
    CHECK(fabs(a0 - D(p[0].area)) <= 0.005 && fabs(p0 - 81.0) <= 0.005, "square %g %g", a0, p0);
    CHECK(fabs(a1 - D(p[1].area)) <= 0.005 && fabs(p1 - D(p[1].perimeter)) <= 0.005, "circle %g %g", a1, p1);
    jfree(&doc); free(s.buf);
}

TEST(json_darts_written)
{
    pc_sheet_info sh = { 100, 100, 0 };
    pc_panel p = square_panel();
    pc_dart d[2];
    sink s; jv doc;
    const jv *darts;
    d[0].apex = pc_point_make(R(20), R(15.5));
    d[0].legs[0] = pc_point_make(R(18), R(5.75));
    d[0].legs[1] = pc_point_make(R(22), R(5.75));
    d[1].apex = pc_point_make(R(25.125), R(20));
    d[1].legs[0] = pc_point_make(R(30.5), R(18));
    d[1].legs[1] = pc_point_make(R(30.5), R(22.5));
    p.darts = d; p.n_darts = 2;
    if (!write_json(&sh, &p, 1, &s, &doc)) { CHECK(0, "no JSON"); free(s.buf); return; }
    darts = jget(jat(jget(&doc, "panels"), 0), "darts");
    CHECK(darts && darts->n == 2, "2 darts (%d)", darts ? darts->n : -1);
    if (darts && darts->n == 2) {
        const jv *a = jget(jat(darts, 1), "apex"), *l = jget(jat(darts, 1), "legs");
        CHECK(fabs(jnum(jat(a, 0)) - 25.125) <= 0.005 && fabs(jnum(jat(a, 1)) - 20) <= 0.005,
              "apex %g %g", jnum(jat(a, 0)), jnum(jat(a, 1)));
        CHECK(l && l->n == 2 && fabs(jnum(jat(jat(l, 1), 1)) - 22.5) <= 0.005, "legs");
        CHECK(fabs(jnum(jat(jat(jget(jat(darts, 0), "legs"), 0), 0)) - 18) <= 0.005, "first leg");
    }
    jfree(&doc); free(s.buf);
}

TEST(json_panel_without_segments_writes_dense_boundary)
{
    pc_sheet_info sh = { 100, 100, 0 };
    pc_panel p;
    pc_point b[4];
    sink s; jv doc;
    const jv *o, *segs;
    int i, n;
    double gap = 0;
    memset(&p, 0, sizeof p);
    b[0] = pc_point_make(R(10), R(10)); b[1] = pc_point_make(R(15), R(10));
    b[2] = pc_point_make(R(15), R(13.5)); b[3] = pc_point_make(R(10), R(13.5));
    p.boundary = b; p.n_boundary = 4;
    if (!write_json(&sh, &p, 1, &s, &doc)) { CHECK(0, "no JSON"); free(s.buf); return; }
    segs = jget(jat(jget(&doc, "panels"), 0), "segments");
    o = jget(jat(jget(&doc, "panels"), 0), "outline");
    CHECK(segs && segs->type == J_ARR && segs->n == 0, "segments empty");
    n = o ? o->n : 0;
    CHECK(n >= 17, "outline densified to <= 1 px (%d points for 17 px)", n);
    for (i = 0; i < n; i++) {
        const jv *a = jat(o, i), *c = jat(o, (i + 1) % n);
        double dx = jnum(jat(c, 0)) - jnum(jat(a, 0)), dy = jnum(jat(c, 1)) - jnum(jat(a, 1));
        double g = sqrt(dx * dx + dy * dy);
        if (g > gap) gap = g;
    }
    CHECK(gap <= 1.0, "gap %.3f", gap);
    CHECK(n > 0 && fabs(jnum(jat(jat(o, 0), 0)) - 10) < 0.005 && fabs(jnum(jat(jat(o, 0), 1)) - 10) < 0.005,
          "starts at the boundary's first point");
    jfree(&doc); free(s.buf);
}

/* The text written for the click's x = v. */
static void click_text(double v, char *out, size_t cap)
{
    pc_sheet_info sh = { 1, 1, 0 };
    pc_panel p;
    sink s;
    const char *a;
    size_t n = 0;
    memset(&p, 0, sizeof p);
    memset(&s, 0, sizeof s);
    p.click = pc_point_make(R(v), 0);
    out[0] = 0;
    if (pc_write_json(&sh, &p, 1, sink_write, &s) != PC_OK || !s.buf) { free(s.buf); return; }
    a = strstr(s.buf, "\"click\": [");
    if (a) {
        a += strlen("\"click\": [");
        while (a[n] && a[n] != ',' && n + 1 < cap) { out[n] = a[n]; n++; }
    }
    out[n] = 0;
    free(s.buf);
}

TEST(number_format_rounding_and_sign)
{
    /* dyadic values: exact in float and in Q16.16 */
    static const struct { double v; const char *s; } cases[] = {
        { 0.0, "0.00" }, { -0.0, "0.00" }, { 0.125, "0.13" }, { -0.125, "-0.13" },
        { 2.375, "2.38" }, { -2.625, "-2.63" }, { 0.0625, "0.06" }, { -0.00390625, "0.00" },
        { -0.0048828125, "0.00" }, { 1234.5, "1234.50" }, { -7, "-7.00" }, { 0.5, "0.50" },
        { 32767.75, "32767.75" }, { -32768, "-32768.00" }, { 0.99609375, "1.00" },
        { -0.99609375, "-1.00" }, { 9.9951171875, "10.00" }
    };
    char buf[64];
    int i;
    for (i = 0; i < (int)(sizeof cases / sizeof cases[0]); i++) {
        click_text(cases[i].v, buf, sizeof buf);
        CHECK(!strcmp(buf, cases[i].s), "%.10g written \"%s\", want \"%s\"", cases[i].v, buf, cases[i].s);
    }
}

TEST(number_format_non_dyadic)
{
    char buf[64];
    double vals[] = { 1.23, -4.56, 100.01, -0.01, 17.3 };
    int i;
    for (i = 0; i < 5; i++) {
        double v = D(R(vals[i])), got;
        click_text(vals[i], buf, sizeof buf);
        got = strtod(buf, NULL);
        CHECK(fabs(got - v) <= 0.005 + 1e-9 && strchr(buf, '.') && strlen(strchr(buf, '.')) == 3,
              "%.6f written \"%s\"", v, buf);
    }
}

#ifndef PANELCUT_FIXED
TEST(number_format_nan_inf_and_huge_are_null)
{
    char buf[64];
    click_text(NAN, buf, sizeof buf);
    CHECK(!strcmp(buf, "null"), "NaN written \"%s\"", buf);
    click_text(INFINITY, buf, sizeof buf);
    CHECK(!strcmp(buf, "null"), "inf written \"%s\"", buf);
    click_text(-INFINITY, buf, sizeof buf);
    CHECK(!strcmp(buf, "null"), "-inf written \"%s\"", buf);
    click_text(1e13, buf, sizeof buf);
    CHECK(!strcmp(buf, "null"), "1e13 written \"%s\"", buf);
    click_text(-123456789.0, buf, sizeof buf);
    CHECK(!strcmp(buf, "-123456792.00"), "-123456789 (float -123456792) written \"%s\"", buf);
    click_text(1e-30, buf, sizeof buf);
    CHECK(!strcmp(buf, "0.00"), "1e-30 written \"%s\"", buf);
}
#endif

TEST(json_write_failure_gives_err_write)
{
    pc_sheet_info sh = { 200, 200, 0 };
    pc_panel p[2];
    sink s;
    int at;
    pc_status st;
    p[0] = square_panel();
    p[1] = circle_panel();
    for (at = 1; at <= 4; at++) {
        memset(&s, 0, sizeof s);
        s.fail_at = at;
        st = pc_write_json(&sh, p, 2, sink_write, &s);
        CHECK(st == PC_ERR_WRITE, "fail at call %d: %s", at, pc_status_str(st));
        CHECK(s.calls_after_fail == 0, "fail at call %d: %d calls after the failure", at, s.calls_after_fail);
        free(s.buf);
    }
    /* failing on the last (flush) call too */
    memset(&s, 0, sizeof s);
    st = pc_write_json(&sh, p, 2, sink_write, &s);
    at = s.calls;
    free(s.buf);
    memset(&s, 0, sizeof s);
    s.fail_at = at;
    st = pc_write_json(&sh, p, 2, sink_write, &s);
    CHECK(st == PC_ERR_WRITE, "fail at the last call %d: %s", at, pc_status_str(st));
    free(s.buf);
}

TEST(json_chunks_small_and_non_empty)
{
    pc_sheet_info sh = { 200, 200, 0 };
    pc_panel p = circle_panel();
    sink s;
    memset(&s, 0, sizeof s);
    CHECK(pc_write_json(&sh, &p, 1, sink_write, &s) == PC_OK, "ok");
    NOTE("%lu bytes in %d calls, largest %lu", (unsigned long)s.len, s.calls, (unsigned long)s.max_chunk);
    CHECK(s.calls > 1 && s.max_chunk <= 512 && s.zero_calls == 0, "chunks %d, largest %lu, empty %d",
          s.calls, (unsigned long)s.max_chunk, s.zero_calls);
    free(s.buf);
}

TEST(writers_bad_arguments)
{
    pc_sheet_info sh = { 10, 10, 0 }, neg = { -1, 10, 0 };
    pc_panel p = square_panel(), q;
    sink s;
    memset(&s, 0, sizeof s);
    CHECK(pc_write_json(NULL, &p, 1, sink_write, &s) == PC_ERR_ARG, "NULL sheet");
    CHECK(pc_write_json(&sh, NULL, 1, sink_write, &s) == PC_ERR_ARG, "NULL panels");
    CHECK(pc_write_json(&sh, &p, -1, sink_write, &s) == PC_ERR_ARG, "negative count");
    CHECK(pc_write_json(&sh, &p, 1, NULL, &s) == PC_ERR_ARG, "NULL write");
    CHECK(pc_write_json(&neg, &p, 1, sink_write, &s) == PC_ERR_ARG, "negative width");
    q = p; q.segments = NULL;
    CHECK(pc_write_json(&sh, &q, 1, sink_write, &s) == PC_ERR_ARG, "NULL segments");
    q = p; q.n_darts = 1;
    CHECK(pc_write_json(&sh, &q, 1, sink_write, &s) == PC_ERR_ARG, "NULL darts");
    q = p; q.n_segments = -2;
    CHECK(pc_write_svg(&sh, &q, 1, sink_write, &s) == PC_ERR_ARG, "svg negative segments");
    CHECK(pc_write_svg(NULL, &p, 1, sink_write, &s) == PC_ERR_ARG, "svg NULL sheet");
    CHECK(s.calls == 0, "nothing written on bad arguments (%d calls)", s.calls);
    free(s.buf);
}

/* ---- SVG --------------------------------------------------------------- */
/* The value of attribute name in the element that starts at e. */
static int svg_attr(const char *e, const char *name, char *out, size_t cap)
{
    char pat[64];
    const char *a, *end = strchr(e, '>');
    size_t n = 0;
    sprintf(pat, " %s=\"", name);
    a = strstr(e, pat);
    if (!a || (end && a > end)) return 0;
    a += strlen(pat);
    while (a[n] && a[n] != '"' && n + 1 < cap) { out[n] = a[n]; n++; }
    out[n] = 0;
    return 1;
}

/* Numbers of path data d (commands skipped), count in *n. */
static int path_numbers(const char *d, double *v, int max)
{
    int n = 0;
    while (*d && n < max) {
        char *end;
        if ((*d >= '0' && *d <= '9') || *d == '-' || *d == '.') { v[n++] = strtod(d, &end); d = end; }
        else d++;
    }
    return n;
}

TEST(svg_px_paths_from_segments)
{
    pc_sheet_info sh = { 640, 480, 0 };
    pc_panel p[2];
    pc_dart dart;
    sink s;
    char d[8192], val[64];
    const char *e;
    double v[64], worst = 0;
    int n, i;
    p[0] = square_panel();
    p[1] = circle_panel();
    dart.apex = pc_point_make(R(60), R(80)); dart.legs[0] = pc_point_make(R(55), R(110));
    dart.legs[1] = pc_point_make(R(65.25), R(110));
    p[1].darts = &dart; p[1].n_darts = 1;
    memset(&s, 0, sizeof s);
    CHECK(pc_write_svg(&sh, p, 2, sink_write, &s) == PC_OK, "ok");
    if (!s.buf) return;
    e = strstr(s.buf, "<svg");
    CHECK(e && svg_attr(e, "width", val, sizeof val) && !strcmp(val, "640.00"), "width \"%s\"", val);
    CHECK(e && svg_attr(e, "height", val, sizeof val) && !strcmp(val, "480.00"), "height \"%s\"", val);
    CHECK(e && svg_attr(e, "viewBox", val, sizeof val) && !strcmp(val, "-0.50 -0.50 640.00 480.00"),
          "viewBox \"%s\"", val);
    CHECK(strstr(s.buf, "xmlns=\"http://www.w3.org/2000/svg\"") != NULL, "namespace");
    e = strstr(s.buf, "id=\"panel-1\"");
    CHECK(e != NULL, "path id panel-1");
    if (e) {
        while (e > s.buf && *e != '<') e--;
        CHECK(svg_attr(e, "d", d, sizeof d), "d attribute");
        CHECK(d[0] == 'M' && strstr(d, " Z") && strstr(d, " C "), "M ... C ... Z: %.60s", d);
        n = path_numbers(d, v, 64);
        CHECK(n == 2 + 6 * 5, "%d numbers in circle path", n);
        for (i = 0; i < n && n == 32; i++) {
            int seg = i < 2 ? 0 : (i - 2) / 6, k = i < 2 ? 0 : 1 + ((i - 2) % 6) / 2;
            pc_point q = p[1].segments[seg].p[k];
            double ref = (i % 2 == 0) ? D(q.x) : D(q.y);
            if (fabs(v[i] - ref) > worst) worst = fabs(v[i] - ref);
        }
        NOTE("largest SVG coordinate error %.5f px", worst);
        CHECK(worst <= 0.005, "coordinates round-trip (%.5f)", worst);
    }
    e = strstr(s.buf, "id=\"panel-1-dart-0\"");
    CHECK(e != NULL, "dart path");
    if (e) {
        while (e > s.buf && *e != '<') e--;
        svg_attr(e, "d", d, sizeof d);
        n = path_numbers(d, v, 64);
        CHECK(n == 6 && fabs(v[2] - 60) < 0.005 && fabs(v[3] - 80) < 0.005 && fabs(v[4] - 65.25) < 0.005,
              "dart polyline leg-apex-leg: %s", d);
    }
    CHECK(strstr(s.buf, "id=\"panel-0\"") != NULL, "path id panel-0");
    CHECK(s.len > 6 && !strcmp(s.buf + s.len - 7, "</svg>\n"), "ends with </svg>");
    free(s.buf);
}

TEST(svg_mm_when_scale_known)
{
    pc_sheet_info sh = { 400, 200, 0 };
    pc_panel p = square_panel();
    sink s;
    char d[4096], val[64];
    double v[64];
    int n;
    const char *e;
    sh.px_per_mm = R(4);
    memset(&s, 0, sizeof s);
    CHECK(pc_write_svg(&sh, &p, 1, sink_write, &s) == PC_OK, "ok");
    if (!s.buf) return;
    e = strstr(s.buf, "<svg");
    CHECK(e && svg_attr(e, "width", val, sizeof val) && !strcmp(val, "100.000mm"), "width \"%s\"", val);
    CHECK(e && svg_attr(e, "height", val, sizeof val) && !strcmp(val, "50.000mm"), "height \"%s\"", val);
    CHECK(e && svg_attr(e, "viewBox", val, sizeof val) && !strcmp(val, "-0.125 -0.125 100.000 50.000"),
          "viewBox \"%s\"", val);
    e = strstr(s.buf, "id=\"panel-0\"");
    if (e) {
        while (e > s.buf && *e != '<') e--;
        svg_attr(e, "d", d, sizeof d);
        n = path_numbers(d, v, 64);
        CHECK(n == 26 && fabs(v[0] - 10.25 / 4) <= 0.00051 && fabs(v[1] - 5.75 / 4) <= 0.00051,
              "start in mm: %.80s", d);
    } else CHECK(0, "no panel-0");
    free(s.buf);
}

TEST(svg_write_failure_gives_err_write)
{
    pc_sheet_info sh = { 200, 200, 0 };
    pc_panel p = circle_panel();
    sink s;
    pc_status st;
    memset(&s, 0, sizeof s);
    s.fail_at = 1;
    st = pc_write_svg(&sh, &p, 1, sink_write, &s);
    CHECK(st == PC_ERR_WRITE, "%s", pc_status_str(st));
    free(s.buf);
    memset(&s, 0, sizeof s);
    s.fail_at = 2;
    st = pc_write_svg(&sh, &p, 1, sink_write, &s);
    CHECK(st == PC_ERR_WRITE && s.calls_after_fail == 0, "%s, %d calls after", pc_status_str(st), s.calls_after_fail);
    free(s.buf);
}

/* ---- DXF: the file read back as group code / value pairs --------------- */
typedef struct dxf_pair { int code; char *val; } dxf_pair;
typedef struct dxf_doc { dxf_pair *p; int n; int crlf_only, bad; } dxf_doc;

static void dxf_free(dxf_doc *d)
{
    int i;
    for (i = 0; i < d->n; i++) free(d->p[i].val);
    free(d->p);
}

/* Lines in pairs: a code line (an integer, spaces allowed), a value line. */
static int dxf_parse(const char *s, dxf_doc *d)
{
    const char *l = s;
    int line = 0, code = 0;
    memset(d, 0, sizeof *d);
    d->crlf_only = 1;
    while (*l) {
        const char *e = strchr(l, '\n');
        size_t n = e ? (size_t)(e - l) : strlen(l);
        char *v;
        if (!e || n == 0 || l[n - 1] != '\r') d->crlf_only = 0;
        else n--;
        v = (char *)malloc(n + 1);
        memcpy(v, l, n);
        v[n] = 0;
        if (line % 2 == 0) {
            char *end;
            code = (int)strtol(v, &end, 10);
            if (end == v || *end) d->bad = 1;
            free(v);
        } else {
            d->p = (dxf_pair *)realloc(d->p, sizeof(dxf_pair) * (size_t)(d->n + 1));
            d->p[d->n].code = code;
            d->p[d->n].val = v;
            d->n++;
        }
        line++;
        l = e ? e + 1 : l + n;
    }
    if (line % 2) d->bad = 1;
    return !d->bad && d->n > 0;
}

/* An entity: from a code-0 pair to the next; layer, the 10/20 and 11/21
   coordinates, text, 70 flags. */
typedef struct dxf_ent {
    const char *type, *layer, *name, *text;
    double x, y, x1, y1;
    int flags;
} dxf_ent;

static int dxf_entity(const dxf_doc *d, int i, dxf_ent *e)
{
    memset(e, 0, sizeof *e);
    e->type = d->p[i].val;
    e->layer = "";
    for (i++; i < d->n && d->p[i].code != 0; i++) {
        const char *v = d->p[i].val;
        switch (d->p[i].code) {
        case 8: e->layer = v; break;
        case 2: e->name = v; break;
        case 1: e->text = v; break;
        case 10: e->x = atof(v); break;
        case 20: e->y = atof(v); break;
        case 11: e->x1 = atof(v); break;
        case 21: e->y1 = atof(v); break;
        case 70: e->flags = atoi(v); break;
        default: break;
        }
    }
    return i;
}

/* What one block holds. */
typedef struct dxf_block {
    char name[32];
    double vx[4096], vy[4096]; int nv, n_poly, poly_closed, poly_layer_ok;
    double px[64], py[64]; int np; char play[64];
    double lx0[16], ly0[16], lx1[16], ly1[16]; int nl, lines_layer_ok;
    int texts_layer_ok, has_name, has_quantity, others;
} dxf_block;

typedef struct dxf_read {
    dxf_block b[4]; int nb;
    char inserts[4][32]; int ni, insert_other;
    int acadver, insunits, sections_ok, blocks_only, layers[16], n_layers, eof, comment_first;
} dxf_read;

static int dxf_read_all(const char *text, dxf_read *r, dxf_doc *d)
{
    int i = 0, sec = 0;
    static const char *order[4] = { "HEADER", "TABLES", "BLOCKS", "ENTITIES" };
    memset(r, 0, sizeof *r);
    if (!dxf_parse(text, d)) return 0;
    r->comment_first = d->p[0].code == 999;
    r->sections_ok = 1;
    r->blocks_only = 1;
    r->insunits = -1;
    for (i = 0; i < d->n; i++) {
        if (d->p[i].code == 9 && !strcmp(d->p[i].val, "$ACADVER") && i + 1 < d->n)
            r->acadver = !strcmp(d->p[i + 1].val, "AC1009");
        if (d->p[i].code == 9 && !strcmp(d->p[i].val, "$INSUNITS") && i + 1 < d->n)
            r->insunits = atoi(d->p[i + 1].val);
        if (d->p[i].code == 0 && !strcmp(d->p[i].val, "SECTION")) {
            if (i + 1 >= d->n || sec >= 4 || strcmp(d->p[i + 1].val, order[sec])) r->sections_ok = 0;
            sec++;
        }
        if (d->p[i].code == 0 && !strcmp(d->p[i].val, "LAYER") && i + 1 < d->n && d->p[i + 1].code == 2 &&
            r->n_layers < 16)
            r->layers[r->n_layers++] = atoi(d->p[i + 1].val);
        if (d->p[i].code == 0 && !strcmp(d->p[i].val, "EOF")) r->eof = i == d->n - 1;
        if (d->p[i].code == 2 && !strcmp(d->p[i].val, "BLOCKS") && i > 0 && d->p[i - 1].code == 0) {
            /* inside BLOCKS: BLOCK ... ENDBLK only */
            int j = i + 1;
            while (j < d->n && !(d->p[j].code == 0 && !strcmp(d->p[j].val, "ENDSEC"))) {
                dxf_ent e;
                dxf_block *b;
                if (d->p[j].code != 0 || strcmp(d->p[j].val, "BLOCK") || r->nb == 4) { r->blocks_only = 0; j++; continue; }
                b = &r->b[r->nb++];
                memset(b, 0, sizeof *b);
                j = dxf_entity(d, j, &e);
                snprintf(b->name, sizeof b->name, "%s", e.name ? e.name : "");
                b->poly_layer_ok = b->lines_layer_ok = b->texts_layer_ok = 1;
                while (j < d->n && !(d->p[j].code == 0 && !strcmp(d->p[j].val, "ENDBLK"))) {
                    j = dxf_entity(d, j, &e);
                    if (!strcmp(e.type, "POLYLINE")) {
                        b->n_poly++;
                        b->poly_closed = (e.flags & 1) != 0;
                        if (strcmp(e.layer, "1")) b->poly_layer_ok = 0;
                    } else if (!strcmp(e.type, "VERTEX")) {
                        if (b->nv < 4096) { b->vx[b->nv] = e.x; b->vy[b->nv] = e.y; b->nv++; }
                        if (strcmp(e.layer, "1")) b->poly_layer_ok = 0;
                    } else if (!strcmp(e.type, "SEQEND")) {
                    } else if (!strcmp(e.type, "POINT")) {
                        if (b->np < 64) { b->px[b->np] = e.x; b->py[b->np] = e.y; b->play[b->np] = (char)atoi(e.layer); b->np++; }
                    } else if (!strcmp(e.type, "LINE")) {
                        if (b->nl < 16) { b->lx0[b->nl] = e.x; b->ly0[b->nl] = e.y; b->lx1[b->nl] = e.x1; b->ly1[b->nl] = e.y1; b->nl++; }
                        if (strcmp(e.layer, "8")) b->lines_layer_ok = 0;
                    } else if (!strcmp(e.type, "TEXT")) {
                        if (strcmp(e.layer, "1")) b->texts_layer_ok = 0;
                        if (e.text && !strncmp(e.text, "Piece Name: ", 12)) b->has_name = 1;
                        if (e.text && !strcmp(e.text, "Quantity: 1")) b->has_quantity = 1;
                    } else b->others++;
                }
                if (j < d->n) j = dxf_entity(d, j, &e); /* ENDBLK */
            }
            i = j;
        }
        if (d->p[i].code == 2 && !strcmp(d->p[i].val, "ENTITIES") && i > 0 && d->p[i - 1].code == 0) {
            int j = i + 1;
            while (j < d->n && !(d->p[j].code == 0 && !strcmp(d->p[j].val, "ENDSEC"))) {
                dxf_ent e;
                j = dxf_entity(d, j, &e);
                if (!strcmp(e.type, "INSERT") && r->ni < 4 && e.x == 0 && e.y == 0)
                    snprintf(r->inserts[r->ni++], 32, "%s", e.name ? e.name : "");
                else r->insert_other++;
            }
            i = j - 1;
        }
    }
    return 1;
}

static int write_dxf(const pc_sheet_info *sh, const pc_panel *p, int n, sink *s, dxf_read *r, dxf_doc *d)
{
    pc_status st;
    memset(s, 0, sizeof *s);
    st = pc_write_dxf(sh, p, n, sink_write, s);
    if (st != PC_OK) { NOTE("pc_write_dxf: %s", pc_status_str(st)); return 0; }
    if (!s->buf || !dxf_read_all(s->buf, r, d)) { NOTE("output is not DXF:\n%.300s", s->buf ? s->buf : ""); dxf_free(d); return 0; }
    return 1;
}

/* The square with two darts, and the circle. */
static pc_dart dxf_darts[2];
static void dxf_panels(pc_panel p[2])
{
    p[0] = square_panel();
    dxf_darts[0].apex = pc_point_make(R(20), R(15.5));
    dxf_darts[0].legs[0] = pc_point_make(R(18), R(5.75));
    dxf_darts[0].legs[1] = pc_point_make(R(22), R(5.75));
    dxf_darts[1].apex = pc_point_make(R(25.125), R(20));
    dxf_darts[1].legs[0] = pc_point_make(R(30.5), R(18));
    dxf_darts[1].legs[1] = pc_point_make(R(30.5), R(22.5));
    p[0].darts = dxf_darts; p[0].n_darts = 2;
    p[1] = circle_panel();
}

TEST(dxf_structure_blocks_inserts_layers)
{
    pc_sheet_info sh = { 200, 150, 0 };
    pc_panel p[2];
    sink s; dxf_read r; dxf_doc d;
    int i;
    sh.px_per_mm = R(2);
    dxf_panels(p);
    if (!write_dxf(&sh, p, 2, &s, &r, &d)) { CHECK(0, "no DXF"); free(s.buf); return; }
    CHECK(d.crlf_only, "every line ends in CR LF");
    CHECK(r.comment_first, "a 999 comment first");
    CHECK(r.acadver, "$ACADVER AC1009");
    CHECK(r.insunits == 4, "$INSUNITS 4 (mm), got %d", r.insunits);
    CHECK(r.sections_ok, "sections HEADER TABLES BLOCKS ENTITIES in order");
    CHECK(r.eof, "ends with EOF");
    CHECK(r.n_layers == 6 && r.layers[0] == 0 && r.layers[1] == 1 && r.layers[2] == 2 && r.layers[3] == 3 &&
          r.layers[4] == 4 && r.layers[5] == 8, "layer table 0 1 2 3 4 8 (%d layers)", r.n_layers);
    CHECK(r.blocks_only && r.nb == 2, "BLOCKS holds exactly 2 BLOCKs (%d, only %d)", r.nb, r.blocks_only);
    CHECK(r.ni == 2 && r.insert_other == 0, "ENTITIES holds exactly 2 INSERTs at 0,0 (%d, %d others)", r.ni, r.insert_other);
    for (i = 0; i < r.nb && i < 2; i++) {
        char want[32];
        snprintf(want, sizeof want, "PANEL-%d", i);
        CHECK(!strcmp(r.b[i].name, want) && !strcmp(r.inserts[i], want), "block/insert %d: %s %s", i, r.b[i].name, r.inserts[i]);
        CHECK(r.b[i].n_poly == 1 && r.b[i].poly_closed && r.b[i].poly_layer_ok,
              "block %d: one closed POLYLINE on layer 1 (%d)", i, r.b[i].n_poly);
        CHECK(r.b[i].texts_layer_ok && r.b[i].has_name && r.b[i].has_quantity, "block %d: name/quantity TEXT on 1", i);
        CHECK(r.b[i].others == 0, "block %d: %d unexpected entities", i, r.b[i].others);
    }
    dxf_free(&d); free(s.buf);
}

/* DXF mm -> image px */
static void dxf_to_px(double X, double Y, double s, int H, double *x, double *y)
{
    *x = X * s;
    *y = (H - 1) - Y * s;
}

TEST(dxf_polyline_on_curves_mm_and_json_outline)
{
    pc_sheet_info sh = { 200, 150, 0 };
    pc_panel p[2];
    sink s, sj; dxf_read r; dxf_doc d; jv doc;
    int q, i;
    const double S = 2.5;
    sh.px_per_mm = R(S);
    dxf_panels(p);
    if (!write_dxf(&sh, p, 2, &s, &r, &d)) { CHECK(0, "no DXF"); free(s.buf); return; }
    if (!write_json(&sh, p, 2, &sj, &doc)) { CHECK(0, "no JSON"); dxf_free(&d); free(s.buf); free(sj.buf); return; }
    for (q = 0; q < 2 && q < r.nb; q++) {
        const dxf_block *b = &r.b[q];
        const jv *o = jget(jat(jget(&doc, "panels"), q), "outline");
        double off = 0, gap = 0, vs_json = 0, area = 0;
        CHECK(o && o->n == b->nv, "panel %d: %d vertices, JSON outline %d points", q, b->nv, o ? o->n : -1);
        for (i = 0; i < b->nv; i++) {
            double x, y, x2, y2, dd, jx, jy;
            int k = (i + 1) % b->nv;
            dxf_to_px(b->vx[i], b->vy[i], S, sh.height, &x, &y);
            dxf_to_px(b->vx[k], b->vy[k], S, sh.height, &x2, &y2);
            dd = curve_dist(&p[q], x, y) / S; /* mm */
            if (dd > off) off = dd;
            dd = hypot(x2 - x, y2 - y);
            if (dd > gap) gap = dd;
            area += b->vx[i] * b->vy[k] - b->vx[k] * b->vy[i];
            if (o && i < o->n) {
                jx = jnum(jat(jat(o, i), 0)); jy = jnum(jat(jat(o, i), 1));
                dd = hypot(jx - x, jy - y) / S;
                if (!(dd <= vs_json)) vs_json = dd;
            }
        }
        NOTE("panel %d: %d vertices, largest distance to the curves %.5f mm, largest gap %.3f px, "
             "largest difference from the JSON outline %.5f mm", q, b->nv, off, gap, vs_json);
        CHECK(off <= 0.01, "panel %d: a vertex is %.5f mm off the curves", q, off);
        CHECK(gap <= 1.0, "panel %d: vertices %.3f px apart", q, gap);
        CHECK(vs_json <= 0.01, "panel %d: %.5f mm from the JSON outline", q, vs_json);
        CHECK(area < 0, "panel %d: still clockwise as seen (negative area in y-up DXF; 2A = %.1f)", q, area);
    }
    jfree(&doc); free(sj.buf);
    dxf_free(&d); free(s.buf);
}

static int dxf_has_point(const dxf_block *b, int layer, double X, double Y)
{
    int i;
    for (i = 0; i < b->np; i++)
        if (b->play[i] == layer && fabs(b->px[i] - X) < 0.001 && fabs(b->py[i] - Y) < 0.001) return 1;
    return 0;
}

static int dxf_has_vertex(const dxf_block *b, double X, double Y)
{
    int i;
    for (i = 0; i < b->nv; i++)
        if (fabs(b->vx[i] - X) < 0.001 && fabs(b->vy[i] - Y) < 0.001) return 1;
    return 0;
}

TEST(dxf_turn_curve_points_and_dart_legs)
{
    pc_sheet_info sh = { 200, 150, 0 };
    pc_panel p[2];
    sink s; dxf_read r; dxf_doc d;
    const double S = 2;
    int i, n2 = 0, n3 = 0, on_poly = 0;
    sh.px_per_mm = R(S);
    dxf_panels(p);
    if (!write_dxf(&sh, p, 2, &s, &r, &d) || r.nb != 2) { CHECK(0, "no DXF"); free(s.buf); return; }
    /* square: 4 corners + 2 darts x (apex + 2 legs) turn points, no curve points */
    for (i = 0; i < r.b[0].np; i++) n2 += r.b[0].play[i] == 2, n3 += r.b[0].play[i] == 3;
    CHECK(n2 == 10 && n3 == 0, "square: %d turn points (want 10), %d curve points (want 0)", n2, n3);
    CHECK(dxf_has_point(&r.b[0], 2, 10.25 / S, (149 - 5.75) / S) && dxf_has_point(&r.b[0], 2, 30.5 / S, (149 - 26.0) / S),
          "square corners on layer 2");
    CHECK(dxf_has_point(&r.b[0], 2, 20 / S, (149 - 15.5) / S) && dxf_has_point(&r.b[0], 2, 30.5 / S, (149 - 22.5) / S),
          "dart apex and leg end on layer 2");
    CHECK(r.b[0].nl == 4 && r.b[0].lines_layer_ok, "4 dart legs as LINEs on layer 8 (%d)", r.b[0].nl);
    if (r.b[0].nl == 4)
        CHECK(fabs(r.b[0].lx0[0] - 18 / S) < 0.001 && fabs(r.b[0].ly0[0] - (149 - 5.75) / S) < 0.001 &&
              fabs(r.b[0].lx1[0] - 20 / S) < 0.001 && fabs(r.b[0].ly1[0] - (149 - 15.5) / S) < 0.001,
              "first leg: leg end -> apex (%.3f,%.3f)-(%.3f,%.3f)", r.b[0].lx0[0], r.b[0].ly0[0], r.b[0].lx1[0], r.b[0].ly1[0]);
    /* circle: 4 smooth joins (the degenerate fifth segment adds none) */
    n2 = n3 = 0;
    for (i = 0; i < r.b[1].np; i++) {
        n2 += r.b[1].play[i] == 2, n3 += r.b[1].play[i] == 3;
        on_poly += dxf_has_vertex(&r.b[1], r.b[1].px[i], r.b[1].py[i]);
    }
    CHECK(n2 == 0 && n3 == 4, "circle: %d turn points (want 0), %d curve points (want 4)", n2, n3);
    CHECK(on_poly == r.b[1].np, "circle: %d of %d points are polyline vertices", on_poly, r.b[1].np);
    CHECK(dxf_has_point(&r.b[1], 3, 60 / S, (149 - 110.0) / S), "curve point at the bottom of the circle");
    for (i = 0, on_poly = 0; i < r.b[0].np; i++) on_poly += dxf_has_vertex(&r.b[0], r.b[0].px[i], r.b[0].py[i]);
    /* the hand-made darts' leg ends are not segment joins here: only the corners are vertices */
    CHECK(on_poly == 4, "square: %d of %d points are vertices (want the 4 corners)", on_poly, r.b[0].np);
    dxf_free(&d); free(s.buf);
}

TEST(dxf_px_when_scale_unknown)
{
    pc_sheet_info sh = { 200, 150, 0 };
    pc_panel p[2];
    sink s; dxf_read r; dxf_doc d;
    double off = 0;
    int i;
    dxf_panels(p);
    if (!write_dxf(&sh, p, 2, &s, &r, &d) || r.nb != 2) { CHECK(0, "no DXF"); free(s.buf); return; }
    CHECK(r.insunits == 0, "$INSUNITS 0 (unitless), got %d", r.insunits);
    CHECK(strstr(s.buf, "units image px") != NULL, "the comment says px");
    for (i = 0; i < r.b[1].nv; i++) {
        double dd = curve_dist(&p[1], r.b[1].vx[i], 149 - r.b[1].vy[i]);
        if (dd > off) off = dd;
    }
    NOTE("circle in px: largest distance to the curves %.5f px", off);
    CHECK(off <= 0.01, "vertex %.5f px off the curves", off);
    CHECK(dxf_has_point(&r.b[0], 2, 10.25, 149 - 5.75), "corner in px, y flipped");
    dxf_free(&d); free(s.buf);
}

TEST(dxf_empty_boundary_only_and_errors)
{
    pc_sheet_info sh = { 100, 100, 0 };
    pc_panel p;
    pc_point b[4];
    sink s; dxf_read r; dxf_doc d;
    pc_status st;
    if (write_dxf(&sh, NULL, 0, &s, &r, &d)) {
        CHECK(r.nb == 0 && r.ni == 0 && r.sections_ok && r.eof, "no panels: empty BLOCKS and ENTITIES");
        dxf_free(&d);
    } else CHECK(0, "no DXF for 0 panels");
    free(s.buf);
    memset(&p, 0, sizeof p);
    b[0] = pc_point_make(R(10), R(10)); b[1] = pc_point_make(R(15), R(10));
    b[2] = pc_point_make(R(15), R(13.5)); b[3] = pc_point_make(R(10), R(13.5));
    p.boundary = b; p.n_boundary = 4;
    if (write_dxf(&sh, &p, 1, &s, &r, &d)) {
        CHECK(r.nb == 1 && r.b[0].n_poly == 1 && r.b[0].nv >= 17, "boundary-only panel: polyline of %d vertices",
              r.nb ? r.b[0].nv : -1);
        dxf_free(&d);
    } else CHECK(0, "no DXF for a boundary-only panel");
    free(s.buf);
    CHECK(pc_write_dxf(NULL, &p, 1, sink_write, &s) == PC_ERR_ARG, "NULL sheet");
    CHECK(pc_write_dxf(&sh, NULL, 1, sink_write, &s) == PC_ERR_ARG, "NULL panels");
    CHECK(pc_write_dxf(&sh, &p, -1, sink_write, &s) == PC_ERR_ARG, "negative count");
    CHECK(pc_write_dxf(&sh, &p, 1, NULL, &s) == PC_ERR_ARG, "NULL write");
    memset(&s, 0, sizeof s);
    s.fail_at = 3;
    st = pc_write_dxf(&sh, &p, 1, sink_write, &s);
    CHECK(st == PC_ERR_WRITE && s.calls_after_fail == 0 && s.max_chunk <= 512,
          "%s, %d calls after the failure", pc_status_str(st), s.calls_after_fail);
    free(s.buf);
}

/* area_px of a 400 x 300 px panel: 120 000 px^2 in both builds (the fixed
   build's Q16.16 pc_panel.area saturates at 32 767; the writer takes the
   curves' 64-bit area then) */
TEST(json_area_of_a_large_panel_is_exact_in_both_builds)
{
    pc_bezier seg[4];
    pc_panel p;
    pc_sheet_info si;
    sink k;
    const char *q;
    double a = -1;
    seg[0] = line_seg(10, 10, 410, 10); seg[1] = line_seg(410, 10, 410, 310);
    seg[2] = line_seg(410, 310, 10, 310); seg[3] = line_seg(10, 310, 10, 10);
    memset(&p, 0, sizeof p);
    p.segments = seg; p.n_segments = 4;
    p.area = pc_bezier_chain_area(seg, 4);
    memset(&si, 0, sizeof si); si.width = 420; si.height = 320;
    memset(&k, 0, sizeof k);
    CHECK(pc_write_json(&si, &p, 1, sink_write, &k) == PC_OK, "json");
    q = k.buf ? strstr(k.buf, "\"area_px\": ") : NULL;
    if (q) a = atof(q + 11);
    NOTE("pc_panel.area %.2f, JSON area_px %.2f", D(p.area), a);
    CHECK(fabs(fabs(a) - 120000.0) < 0.01, "area_px %.2f", a);
    free(k.buf);
}

int main(void)
{
    RUN(json_schema_top_level_fields);
    RUN(json_px_per_mm_null_when_unknown);
    RUN(json_px_per_mm_written_when_known);
    RUN(json_segments_round_trip);
    RUN(json_outline_spacing_and_on_curves);
    RUN(json_outline_of_long_curved_segment);
    RUN(json_area_perimeter_written_as_given);
    RUN(json_darts_written);
    RUN(json_panel_without_segments_writes_dense_boundary);
    RUN(number_format_rounding_and_sign);
    RUN(number_format_non_dyadic);
#ifndef PANELCUT_FIXED
    RUN(number_format_nan_inf_and_huge_are_null);
#endif
    RUN(json_write_failure_gives_err_write);
    RUN(json_chunks_small_and_non_empty);
    RUN(writers_bad_arguments);
    RUN(svg_px_paths_from_segments);
    RUN(svg_mm_when_scale_known);
    RUN(svg_write_failure_gives_err_write);
    RUN(dxf_structure_blocks_inserts_layers);
    RUN(json_area_of_a_large_panel_is_exact_in_both_builds);
    RUN(dxf_polyline_on_curves_mm_and_json_outline);
    RUN(dxf_turn_curve_points_and_dart_legs);
    RUN(dxf_px_when_scale_unknown);
    RUN(dxf_empty_boundary_only_and_errors);
    return TEST_SUMMARY();
}
