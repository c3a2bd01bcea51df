/* pc_json_read.h - reads panelcut's JSON (the "panelcut" schema that
   pc_write_json writes) back into pc_panel structs, for `panelcut resize`.
   Header-only, static functions; for examples/ only.

   A strict RFC 8259 parser to a small tree (depth <= 64, strings with the
   standard escapes, numbers by the JSON grammar, finite), then a schema
   check with a one-line message naming the place that is wrong, e.g.
   "panels[1].segments[3]: want 8 numbers". It never crashes on garbage:
   every failure is a return value with the message in err.

     pcj_sheet sheet; pc_panel *panels; int n; char err[160];
     if (!pcj_read_panels(text, len, &sheet, &panels, &n, err, sizeof err)) fail(err);
     ... pcj_free_panels(panels, n);

   Each panel gets its segments, darts, notches and click, and its "outline" as the
   dense boundary (what a projective transform maps and refits); area and
   perimeter as written. The arrays are malloc'd with the panel's allocator
   left zero, so pc_panel_free (malloc/free) frees them. Coordinates must be
   finite and within +-1e6 px (+-32767 in the PANELCUT_FIXED build). */
#ifndef PC_JSON_READ_H
#define PC_JSON_READ_H

#include "panelcut.h"
#include "pc_cli_util.h"
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { PCJ_NULL, PCJ_BOOL, PCJ_NUM, PCJ_STR, PCJ_ARR, PCJ_OBJ };
#define PCJ_MAX_DEPTH 64

typedef struct pcj_val {
    int type;
    double num;
    char *str;              /* PCJ_STR */
    struct pcj_val *items;  /* PCJ_ARR / PCJ_OBJ */
    char **keys;            /* PCJ_OBJ */
    int n, cap;
} pcj_val;

typedef struct pcj_parser {
    const char *s, *end, *begin;
    int depth;
    char *err;
    size_t err_cap;
    int failed;
} pcj_parser;

static void pcj_fail(pcj_parser *p, const char *what)
{
    int line = 1;
    const char *c;
    if (p->failed) return;
    p->failed = 1;
    for (c = p->begin; c < p->s && c < p->end; c++) line += *c == '\n';
    snprintf(p->err, p->err_cap, "not panelcut JSON: line %d: %s", line, what);
}

static void pcj_free(pcj_val *v)
{
    int i;
    if (!v) return;
    for (i = 0; i < v->n; i++) {
        pcj_free(&v->items[i]);
        if (v->keys) free(v->keys[i]);
    }
    free(v->items);
    free(v->keys);
    free(v->str);
    memset(v, 0, sizeof *v);
}

static void pcj_ws(pcj_parser *p)
{
    while (p->s < p->end && (*p->s == ' ' || *p->s == '\n' || *p->s == '\t' || *p->s == '\r')) p->s++;
}

static int pcj_hex(char c)
{
    return c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10
         : c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1;
}

/* A string at p->s (on the opening quote); malloc'd UTF-8, NULL on error. */
static char *pcj_string(pcj_parser *p)
{
    const char *b;
    char *r, *o;
    size_t n;
    if (p->s >= p->end || *p->s != '"') { pcj_fail(p, "want a string"); return NULL; }
    b = ++p->s;
    while (p->s < p->end && *p->s != '"') {
        if ((unsigned char)*p->s < 0x20) { pcj_fail(p, "control character in a string"); return NULL; }
        if (*p->s == '\\') p->s++;
        p->s++;
    }
    if (p->s >= p->end) { pcj_fail(p, "unterminated string"); return NULL; }
    n = (size_t)(p->s - b);
    r = (char *)malloc(n + 1);
    if (!r) { pcj_fail(p, "out of memory"); return NULL; }
    for (o = r; b < p->s; b++) {
        if (*b != '\\') { *o++ = *b; continue; }
        b++;
        switch (*b) {
        case '"': *o++ = '"'; break;
        case '\\': *o++ = '\\'; break;
        case '/': *o++ = '/'; break;
        case 'b': *o++ = '\b'; break;
        case 'f': *o++ = '\f'; break;
        case 'n': *o++ = '\n'; break;
        case 'r': *o++ = '\r'; break;
        case 't': *o++ = '\t'; break;
        case 'u': {
            int k, h, c = 0;
            for (k = 1; k <= 4; k++) {
                h = b + k < p->s ? pcj_hex(b[k]) : -1;
                if (h < 0) { free(r); pcj_fail(p, "bad \\u escape"); return NULL; }
                c = c * 16 + h;
            }
            b += 4;
            /* code points as UTF-8 (surrogates written as they are: 3 bytes) */
            if (c < 0x80) *o++ = (char)c;
            else if (c < 0x800) { *o++ = (char)(0xC0 | (c >> 6)); *o++ = (char)(0x80 | (c & 63)); }
            else { *o++ = (char)(0xE0 | (c >> 12)); *o++ = (char)(0x80 | ((c >> 6) & 63)); *o++ = (char)(0x80 | (c & 63)); }
            break;
        }
        default: free(r); pcj_fail(p, "bad escape in a string"); return NULL;
        }
    }
    *o = 0;
    p->s++;
    return r;
}

static int pcj_digit(const pcj_parser *p) { return p->s < p->end && *p->s >= '0' && *p->s <= '9'; }

static void pcj_number(pcj_parser *p, pcj_val *v)
{
    const char *b = p->s;
    char buf[64];
    size_t n;
    if (p->s < p->end && *p->s == '-') p->s++;
    if (p->s < p->end && *p->s == '0') p->s++;
    else if (pcj_digit(p)) while (pcj_digit(p)) p->s++;
    else { pcj_fail(p, "unexpected character"); return; }
    if (p->s < p->end && *p->s == '.') {
        p->s++;
        if (!pcj_digit(p)) { pcj_fail(p, "bad number"); return; }
        while (pcj_digit(p)) p->s++;
    }
    if (p->s < p->end && (*p->s == 'e' || *p->s == 'E')) {
        p->s++;
        if (p->s < p->end && (*p->s == '+' || *p->s == '-')) p->s++;
        if (!pcj_digit(p)) { pcj_fail(p, "bad number"); return; }
        while (pcj_digit(p)) p->s++;
    }
    n = (size_t)(p->s - b);
    if (n >= sizeof buf) { pcj_fail(p, "number too long"); return; }
    memcpy(buf, b, n);
    buf[n] = 0;
    v->type = PCJ_NUM;
    if (!pc_cli_number(buf, &v->num)) pcj_fail(p, "number out of range");
}

static int pcj_word(pcj_parser *p, const char *w)
{
    size_t n = strlen(w);
    if ((size_t)(p->end - p->s) < n || memcmp(p->s, w, n)) return 0;
    p->s += n;
    return 1;
}

static void pcj_value(pcj_parser *p, pcj_val *v)
{
    memset(v, 0, sizeof *v);
    pcj_ws(p);
    if (p->failed) return;
    if (p->s >= p->end) { pcj_fail(p, "unexpected end of input"); return; }
    if (*p->s == '{' || *p->s == '[') {
        int obj = *p->s == '{';
        char close = obj ? '}' : ']';
        if (++p->depth > PCJ_MAX_DEPTH) { pcj_fail(p, "nested too deeply"); return; }
        v->type = obj ? PCJ_OBJ : PCJ_ARR;
        p->s++;
        pcj_ws(p);
        if (p->s < p->end && *p->s == close) { p->s++; p->depth--; return; }
        for (;;) {
            char *key = NULL;
            pcj_ws(p);
            if (obj) {
                key = pcj_string(p);
                if (p->failed) return;
                pcj_ws(p);
                if (p->s >= p->end || *p->s != ':') { free(key); pcj_fail(p, "want ':'"); return; }
                p->s++;
            }
            if (v->n == v->cap) {
                int c = v->cap ? v->cap * 2 : 4;
                pcj_val *it = c > 0x1000000 ? NULL : (pcj_val *)realloc(v->items, sizeof *it * (size_t)c);
                char **ks = it ? (char **)realloc(v->keys, sizeof *ks * (size_t)c) : NULL;
                if (it) v->items = it;
                if (ks) v->keys = ks;
                if (!it || !ks) { free(key); pcj_fail(p, "out of memory"); return; }
                v->cap = c;
            }
            v->keys[v->n] = key;
            pcj_value(p, &v->items[v->n]);
            v->n++;
            if (p->failed) return;
            pcj_ws(p);
            if (p->s < p->end && *p->s == ',') { p->s++; continue; }
            if (p->s < p->end && *p->s == close) { p->s++; p->depth--; return; }
            pcj_fail(p, obj ? "want ',' or '}'" : "want ',' or ']'");
            return;
        }
    } else if (*p->s == '"') {
        v->type = PCJ_STR;
        v->str = pcj_string(p);
    } else if (pcj_word(p, "null")) v->type = PCJ_NULL;
    else if (pcj_word(p, "true")) { v->type = PCJ_BOOL; v->num = 1; }
    else if (pcj_word(p, "false")) v->type = PCJ_BOOL;
    else pcj_number(p, v);
}

/* The whole text as one JSON value; 0 with a message in err on failure. */
static int pcj_parse(const char *text, size_t len, pcj_val *root, char *err, size_t cap)
{
    pcj_parser p;
    p.s = p.begin = text;
    p.end = text + len;
    p.depth = 0;
    p.err = err;
    p.err_cap = cap;
    p.failed = 0;
    pcj_value(&p, root);
    if (!p.failed) {
        pcj_ws(&p);
        if (p.s != p.end) pcj_fail(&p, "text after the JSON value");
    }
    if (p.failed) { pcj_free(root); return 0; }
    return 1;
}

static const pcj_val *pcj_get(const pcj_val *o, const char *key)
{
    int i;
    if (!o || o->type != PCJ_OBJ) return NULL;
    for (i = 0; i < o->n; i++) if (o->keys[i] && !strcmp(o->keys[i], key)) return &o->items[i];
    return NULL;
}

/* ---- the panelcut schema ------------------------------------------------- */
typedef struct pcj_sheet { int width, height; double px_per_mm; /* 0 = null */ } pcj_sheet;

#ifdef PANELCUT_FIXED
#define PCJ_COORD_MAX 32767.0
#else
#define PCJ_COORD_MAX 1e6
#endif

static int pcj_err(char *err, size_t cap, const char *fmt, ...)
{
    va_list ap;
    int m;
    m = snprintf(err, cap, "not panelcut JSON: ");
    va_start(ap, fmt);
    if (m >= 0 && (size_t)m < cap) vsnprintf(err + m, cap - (size_t)m, fmt, ap);
    va_end(ap);
    return 0;
}

static int pcj_coord(const pcj_val *v, pc_real *out)
{
    if (!v || v->type != PCJ_NUM || !(v->num >= -PCJ_COORD_MAX && v->num <= PCJ_COORD_MAX)) return 0;
    *out = pc_cli_real(v->num);
    return 1;
}

/* [x, y] */
static int pcj_point(const pcj_val *v, pc_point *p)
{
    return v && v->type == PCJ_ARR && v->n == 2 && pcj_coord(&v->items[0], &p->x) &&
           pcj_coord(&v->items[1], &p->y);
}

static void pcj_free_panels(pc_panel *panels, int n)
{
    int i;
    if (!panels) return;
    for (i = 0; i < n; i++) pc_panel_free(&panels[i]);
    free(panels);
}

#define PCJ_MAX_ITEMS 0x400000 /* per array: segments, outline, darts */

static int pcj_panel(const pcj_val *v, int i, pc_panel *p, char *err, size_t cap)
{
    const pcj_val *segs = pcj_get(v, "segments"), *out = pcj_get(v, "outline"), *darts = pcj_get(v, "darts");
    const pcj_val *click = pcj_get(v, "click"), *notches = pcj_get(v, "notches"), *x;
    int j, k;
    memset(p, 0, sizeof *p);
    if (!v || v->type != PCJ_OBJ) return pcj_err(err, cap, "panels[%d]: want an object", i);
    if (!segs || segs->type != PCJ_ARR) return pcj_err(err, cap, "panels[%d]: no \"segments\" array", i);
    if (out && out->type != PCJ_ARR) return pcj_err(err, cap, "panels[%d].outline: want an array", i);
    if (darts && darts->type != PCJ_ARR) return pcj_err(err, cap, "panels[%d].darts: want an array", i);
    if (segs->n > PCJ_MAX_ITEMS || (out && out->n > PCJ_MAX_ITEMS) || (darts && darts->n > PCJ_MAX_ITEMS))
        return pcj_err(err, cap, "panels[%d]: too many items", i);
    if (segs->n == 0 && (!out || out->n < 3))
        return pcj_err(err, cap, "panels[%d]: no segments and no outline", i);
    if (click && !pcj_point(click, &p->click))
        return pcj_err(err, cap, "panels[%d].click: want [x, y]", i);
    if (segs->n) {
        p->segments = (pc_bezier *)calloc((size_t)segs->n, sizeof *p->segments);
        if (!p->segments) return pcj_err(err, cap, "out of memory");
        for (j = 0; j < segs->n; j++) {
            const pcj_val *s = &segs->items[j];
            if (s->type != PCJ_ARR || s->n != 8) {
                pc_panel_free(p);
                return pcj_err(err, cap, "panels[%d].segments[%d]: want 8 numbers", i, j);
            }
            for (k = 0; k < 4; k++)
                if (!pcj_coord(&s->items[2 * k], &p->segments[j].p[k].x) ||
                    !pcj_coord(&s->items[2 * k + 1], &p->segments[j].p[k].y)) {
                    pc_panel_free(p);
                    return pcj_err(err, cap, "panels[%d].segments[%d]: want 8 numbers within +-%g", i, j,
                                   PCJ_COORD_MAX);
                }
        }
        p->n_segments = segs->n;
        /* the chain's joins as written (2 decimals): make it closed exactly */
        for (j = 0; j < segs->n; j++) {
            pc_point *e = &p->segments[j].p[3], b = p->segments[(j + 1) % segs->n].p[0];
            double dx = pc_cli_double(e->x) - pc_cli_double(b.x), dy = pc_cli_double(e->y) - pc_cli_double(b.y);
            if (dx * dx + dy * dy > 0.02 * 0.02) {
                pc_panel_free(p);
                return pcj_err(err, cap, "panels[%d].segments[%d]: does not end where segment %d starts", i, j,
                               (j + 1) % segs->n);
            }
            *e = b;
        }
    }
    if (out && out->n) {
        p->boundary = (pc_point *)calloc((size_t)out->n, sizeof *p->boundary);
        if (!p->boundary) { pc_panel_free(p); return pcj_err(err, cap, "out of memory"); }
        for (j = 0; j < out->n; j++)
            if (!pcj_point(&out->items[j], &p->boundary[j])) {
                pc_panel_free(p);
                return pcj_err(err, cap, "panels[%d].outline[%d]: want [x, y]", i, j);
            }
        p->n_boundary = out->n;
    }
    if (darts && darts->n) {
        p->darts = (pc_dart *)calloc((size_t)darts->n, sizeof *p->darts);
        if (!p->darts) { pc_panel_free(p); return pcj_err(err, cap, "out of memory"); }
        for (j = 0; j < darts->n; j++) {
            const pcj_val *d = &darts->items[j], *legs = pcj_get(d, "legs");
            if (!pcj_point(pcj_get(d, "apex"), &p->darts[j].apex) || !legs || legs->type != PCJ_ARR ||
                legs->n != 2 || !pcj_point(&legs->items[0], &p->darts[j].legs[0]) ||
                !pcj_point(&legs->items[1], &p->darts[j].legs[1])) {
                pc_panel_free(p);
                return pcj_err(err, cap, "panels[%d].darts[%d]: want {\"apex\": [x, y], \"legs\": [[x, y], [x, y]]}", i, j);
            }
        }
        p->n_darts = darts->n;
    }
    if (notches && notches->type == PCJ_ARR && notches->n > 0) {
        if (notches->n > PCJ_MAX_ITEMS) { pc_panel_free(p); return pcj_err(err, cap, "panels[%d]: too many items", i); }
        p->notches = (pc_notch *)calloc((size_t)notches->n, sizeof *p->notches);
        if (!p->notches) { pc_panel_free(p); return pcj_err(err, cap, "out of memory"); }
        for (j = 0; j < notches->n; j++) {
            const pcj_val *q = &notches->items[j];
            if (!pcj_point(pcj_get(q, "at"), &p->notches[j].at) || !pcj_point(pcj_get(q, "dir"), &p->notches[j].dir)) {
                pc_panel_free(p);
                return pcj_err(err, cap, "panels[%d].notches[%d]: want {\"at\": [x, y], \"dir\": [dx, dy]}", i, j);
            }
        }
        p->n_notches = notches->n;
    } else if (notches && notches->type != PCJ_ARR) {
        pc_panel_free(p);
        return pcj_err(err, cap, "panels[%d].notches: want an array", i);
    }
    x = pcj_get(v, "area_px");
    if (x && x->type == PCJ_NUM) p->area = pc_cli_real(x->num);
    x = pcj_get(v, "perimeter_px");
    if (x && x->type == PCJ_NUM) p->perimeter = pc_cli_real(x->num);
    return 1;
}

/* text[0..len-1] -> sheet and panels (*panels malloc'd; free with
   pcj_free_panels). 0 with a one-line message in err on any failure. */
static int pcj_read_panels(const char *text, size_t len, pcj_sheet *sheet, pc_panel **panels, int *n,
                           char *err, size_t cap)
{
    pcj_val root;
    const pcj_val *ver, *img, *pans, *x;
    pc_panel *ps;
    int i;
    *panels = NULL;
    *n = 0;
    memset(sheet, 0, sizeof *sheet);
    if (!pcj_parse(text, len, &root, err, cap)) return 0;
    ver = pcj_get(&root, "panelcut");
    img = pcj_get(&root, "image");
    pans = pcj_get(&root, "panels");
    if (root.type != PCJ_OBJ || !ver || ver->type != PCJ_STR) {
        pcj_free(&root);
        return pcj_err(err, cap, "no \"panelcut\" version string at the top");
    }
    if (!img || img->type != PCJ_OBJ) { pcj_free(&root); return pcj_err(err, cap, "no \"image\" object"); }
    x = pcj_get(img, "width");
    if (x && x->type == PCJ_NUM && x->num >= 0 && x->num <= PC_MAX_SIDE) sheet->width = (int)x->num;
    else { pcj_free(&root); return pcj_err(err, cap, "image.width: want 0..%d", PC_MAX_SIDE); }
    x = pcj_get(img, "height");
    if (x && x->type == PCJ_NUM && x->num >= 0 && x->num <= PC_MAX_SIDE) sheet->height = (int)x->num;
    else { pcj_free(&root); return pcj_err(err, cap, "image.height: want 0..%d", PC_MAX_SIDE); }
    x = pcj_get(img, "px_per_mm");
    if (x && x->type == PCJ_NUM && x->num > 0 && x->num <= 10000) sheet->px_per_mm = x->num;
    else if (x && x->type != PCJ_NULL) { pcj_free(&root); return pcj_err(err, cap, "image.px_per_mm: want a positive number or null"); }
    if (!pans || pans->type != PCJ_ARR) { pcj_free(&root); return pcj_err(err, cap, "no \"panels\" array"); }
    if (pans->n == 0) { pcj_free(&root); return pcj_err(err, cap, "no panels"); }
    ps = (pc_panel *)calloc((size_t)pans->n, sizeof *ps);
    if (!ps) { pcj_free(&root); return pcj_err(err, cap, "out of memory"); }
    for (i = 0; i < pans->n; i++)
        if (!pcj_panel(&pans->items[i], i, &ps[i], err, cap)) {
            pcj_free_panels(ps, i);
            pcj_free(&root);
            return 0;
        }
    *panels = ps;
    *n = pans->n;
    pcj_free(&root);
    return 1;
}

#endif
