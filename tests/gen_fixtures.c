/* gen_fixtures.c - deterministic synthetic pattern sheets with ground truth.

   Writes fixtures/gen-*.png + .json (patterns-dev format) and
   fixtures/demo-sheet.png (+ .json). Everything comes from a fixed-seed
   SplitMix64 PRNG (no rand()), so a run reproduces the committed files.

   Panels are analytic: polygons whose edges are straight or cubic, corners
   sharp or rounded (a cubic arc), with V darts cut into edges (the outline
   goes in along one leg to the apex and out along the other). Each is drawn
   as a dark anti-aliased line (coverage from the distance to the centre line)
   or, on "fill" sheets, as a light region on a darker textured table (the
   outline is then the region boundary). Distractors: grainline arrows, text
   blocks (some running across the outline), dashed seam lines inside, fold
   brackets, notches (ticks across the edge, circles centred on it), a second
   panel a few mm away. Degradations: paper tint and texture, uneven light,
   blur, noise, small rotation, real JPEG artefacts (stb encode + decode).

   Usage: gen_fixtures [OUTDIR]   (default fixtures)
          gen_fixtures --stress N OUTDIR   (N random sheets; make stress-eval) */
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_IMPLEMENTATION
#include <stb_image_write.h>
#include <stb_image.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "pct_eval.h"

#define PI 3.14159265358979323846

/* ---- PRNG ---------------------------------------------------------------- */
static uint64_t rng_s;
static uint64_t rnext(void)
{
    uint64_t z = (rng_s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}
static double runi(void) { return (double)(rnext() >> 11) * (1.0 / 9007199254740992.0); }
static double rrange(double a, double b) { return a + (b - a) * runi(); }
static int rint_(int n) { return (int)(runi() * n); }
static double rgauss(void)
{
    double u = runi(), v = runi();
    if (u < 1e-300) u = 1e-300;
    return sqrt(-2 * log(u)) * cos(2 * PI * v);
}
/* lattice hash noise, smooth bilinear */
static uint32_t hash2(int x, int y, uint32_t seed)
{
    uint32_t h = (uint32_t)x * 374761393u + (uint32_t)y * 668265263u + seed * 2246822519u;
    h = (h ^ (h >> 13)) * 1274126177u;
    return h ^ (h >> 16);
}
static double vnoise(double x, double y, uint32_t seed)
{
    int xi = (int)floor(x), yi = (int)floor(y);
    double fx = x - xi, fy = y - yi, a, b, c, d;
    fx = fx * fx * (3 - 2 * fx); fy = fy * fy * (3 - 2 * fy);
    a = hash2(xi, yi, seed) / 4294967295.0; b = hash2(xi + 1, yi, seed) / 4294967295.0;
    c = hash2(xi, yi + 1, seed) / 4294967295.0; d = hash2(xi + 1, yi + 1, seed) / 4294967295.0;
    return (a + (b - a) * fx) * (1 - fy) + (c + (d - c) * fx) * fy - 0.5;
}
static double fbm(double x, double y, uint32_t seed)
{
    return vnoise(x, y, seed) + 0.5 * vnoise(2 * x, 2 * y, seed + 1) + 0.25 * vnoise(4 * x, 4 * y, seed + 2);
}

static void die(const char *m) { fprintf(stderr, "gen_fixtures: %s\n", m); exit(1); }
static void *xmalloc(size_t n) { void *p = calloc(1, n ? n : 1); if (!p) die("out of memory"); return p; }

/* ---- geometry ------------------------------------------------------------ */
typedef pct_pt V;
static V v2(double x, double y) { V p; p.x = x; p.y = y; return p; }
static V vadd(V a, V b) { return v2(a.x + b.x, a.y + b.y); }
static V vsub(V a, V b) { return v2(a.x - b.x, a.y - b.y); }
static V vmul(V a, double s) { return v2(a.x * s, a.y * s); }
static double vlen(V a) { return sqrt(a.x * a.x + a.y * a.y); }
static V vnorm(V a) { double l = vlen(a); return l > 0 ? vmul(a, 1 / l) : v2(1, 0); }
static V vlerp(V a, V b, double t) { return v2(a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t); }

typedef struct Piece { V p[4]; int corner; } Piece; /* corner: tangent break at p[0] */
static V bez(const Piece *c, double t)
{
    double u = 1 - t;
    return v2(u * u * u * c->p[0].x + 3 * u * u * t * c->p[1].x + 3 * u * t * t * c->p[2].x + t * t * t * c->p[3].x,
              u * u * u * c->p[0].y + 3 * u * u * t * c->p[1].y + 3 * u * t * t * c->p[2].y + t * t * t * c->p[3].y);
}
static V bezd(const Piece *c, double t)
{
    double u = 1 - t;
    V a = vsub(c->p[1], c->p[0]), b = vsub(c->p[2], c->p[1]), d = vsub(c->p[3], c->p[2]);
    return v2(3 * (u * u * a.x + 2 * u * t * b.x + t * t * d.x), 3 * (u * u * a.y + 2 * u * t * b.y + t * t * d.y));
}
static Piece line_piece(V a, V b, int corner)
{
    Piece c; c.p[0] = a; c.p[1] = vlerp(a, b, 1.0 / 3); c.p[2] = vlerp(a, b, 2.0 / 3); c.p[3] = b; c.corner = corner; return c;
}
/* sub-curve of c over [a, b] */
static Piece bez_sub(const Piece *c, double a, double b)
{
    Piece r; V p0 = bez(c, a), p3 = bez(c, b), d0 = bezd(c, a), d3 = bezd(c, b);
    double s = (b - a) / 3;
    r.p[0] = p0; r.p[1] = vadd(p0, vmul(d0, s)); r.p[2] = vsub(p3, vmul(d3, s)); r.p[3] = p3; r.corner = 0;
    return r;
}

typedef struct Poly { V *p; int n, cap; } Poly;
static void poly_push(Poly *q, V p)
{
    if (q->n == q->cap) { q->cap = q->cap ? q->cap * 2 : 256; q->p = (V *)realloc(q->p, (size_t)q->cap * sizeof(V)); if (!q->p) die("oom"); }
    q->p[q->n++] = p;
}

/* Samples a closed chain of pieces at spacing <= step (equal arc length
   within each piece); jstart[k] = index of piece k's first point. */
static void sample_pieces(const Piece *pc, int np, double step, Poly *out, int *jstart)
{
    int k, i;
    for (k = 0; k < np; k++) {
        double len = 0, acc, target; int m = 400, ns;
        V prev = pc[k].p[0];
        static double tab[4001];
        tab[0] = 0;
        for (i = 1; i <= m; i++) { V q = bez(&pc[k], (double)i / m); len += vlen(vsub(q, prev)); tab[i] = len; prev = q; }
        ns = (int)ceil(len / step); if (ns < 1) ns = 1;
        if (m < 8 * ns && 8 * ns <= 4000) {
            m = 8 * ns; len = 0; prev = pc[k].p[0];
            for (i = 1; i <= m; i++) { V q = bez(&pc[k], (double)i / m); len += vlen(vsub(q, prev)); tab[i] = len; prev = q; }
            ns = (int)ceil(len / step); if (ns < 1) ns = 1;
        }
        if (jstart) jstart[k] = out->n;
        poly_push(out, pc[k].p[0]);
        i = 0;
        for (acc = 1; acc < ns; acc++) {
            double f;
            target = len * acc / ns;
            while (i < m && tab[i + 1] < target) i++;
            f = tab[i + 1] > tab[i] ? (target - tab[i]) / (tab[i + 1] - tab[i]) : 0;
            poly_push(out, bez(&pc[k], (i + f) / m));
        }
    }
}

static int point_in_poly(V q, const V *p, int n)
{
    int i, j, c = 0;
    for (i = 0, j = n - 1; i < n; j = i++)
        if (((p[i].y > q.y) != (p[j].y > q.y)) && (q.x < (p[j].x - p[i].x) * (q.y - p[i].y) / (p[j].y - p[i].y) + p[i].x)) c = !c;
    return c;
}

/* ---- panel templates (mm, clockwise on screen) ---------------------------- */
enum { T_BLOCK, T_BODICE, T_SKIRT, T_SLEEVE, T_POCKET, T_POINT }; /* T_POINT: not in --stress */
typedef struct TVert { double x, y, r, bulge; } TVert; /* bulge: edge to next, outward mm */
typedef struct DartSlot { int edge; double t, w, d; } DartSlot;

static int template_verts(int tmpl, TVert *v, DartSlot *ds, int *nds, int *fold_edge)
{
    double W, H; int n = 0;
    *nds = 0; *fold_edge = -1;
#define TV(X, Y, R, B) (v[n].x = (X), v[n].y = (Y), v[n].r = (R), v[n].bulge = (B), n++)
#define DS(E, T, Wd, D) (ds[*nds].edge = (E), ds[*nds].t = (T), ds[*nds].w = (Wd), ds[*nds].d = (D), (*nds)++)
    switch (tmpl) {
    case T_BLOCK:
        W = rrange(120, 160); H = rrange(150, 200);
        TV(0, 0, runi() < 0.5 ? 0 : 10, 0); TV(W, 0, 0, rrange(-6, 10)); TV(W, H, 0, rrange(3, 9)); TV(0, H, 0, 0);
        DS(0, 0.3, 16, 65); DS(0, 0.72, 16, 60); DS(2, 0.5, 20, 70);
        *fold_edge = 3;
        break;
    case T_BODICE:
        TV(40, 0, 0, 0); TV(115, 18, 0, -14); TV(135, 80, 0, 2); TV(125, 215, 0, 5); TV(0, 220, 0, 0); TV(0, 48, 0, -12);
        DS(3, 0.45, 20, 68); DS(2, 0.3, 14, 45); DS(0, 0.5, 10, 40);
        *fold_edge = 4;
        break;
    case T_SKIRT:
        TV(30, 0, 0, 4); TV(190, 0, 0, 3); TV(225, 250, 0, 10); TV(0, 250, 0, 0);
        DS(0, 0.3, 16, 80); DS(0, 0.7, 16, 75); DS(1, 0.22, 12, 45);
        break;
    case T_SLEEVE:
        TV(0, 70, 0, 20); TV(95, 0, 0, 20); TV(190, 70, 0, 0); TV(160, 300, 0, -5); TV(30, 300, 0, 0);
        DS(2, 0.55, 12, 40);
        break;
    case T_POINT: /* a side point: the sides bend in over their last 45 mm,
                     25 degrees apart at the tip, 33 at 4-12 mm, 47 at 12-25 */
        TV(0, 10, 0, 0); TV(80, 0, 0, 0); TV(175, 35, 0, -3); TV(215, 58, 0, -3); TV(175, 75, 0, 0);
        TV(80, 95, 0, 0); TV(0, 100, 0, 0);
        break;
    default: /* pocket */
        W = rrange(100, 140); H = rrange(110, 150);
        TV(0, 0, 0, 0); TV(W, 0, 0, 0); TV(W, H, 12, 0); TV(0, H, 12, 0);
        break;
    }
#undef TV
#undef DS
    return n;
}

/* ---- one panel ------------------------------------------------------------ */
typedef struct PanelSpec {
    const char *name; int tmpl; double scale, rot_deg;
    int n_darts, ticks, circles, grain, text_in, text_cross, seam, fold;
    int row; double gap_mm;
} PanelSpec;

typedef struct Stroke { V *p; int n; int closed; double hw; double strength; int dashed; int disc; } Stroke;

typedef struct Panel {
    PanelSpec sp;
    Piece pc[64]; int np;         /* outline pieces (local mm, then px) */
    V dart_apex[3], dart_leg[3][2]; int nd;
    V vert[8]; int vsharp[8]; int nv;
    Stroke *st; int nst, capst;    /* distractor strokes (local mm, then px) */
    V notch[16]; int nnotch;
    /* placement */
    double lx0, ly0, lx1, ly1;     /* local bbox after rotation (mm) */
    double ox, oy;                 /* translation (mm) */
    Poly out; int jstart[64];      /* sampled outline (px) */
    V click;
} Panel;

static void add_stroke(Panel *P, const V *p, int n, int closed, double hw_px, double strength, int dashed)
{
    Stroke *s;
    if (n < 1) return;
    if (P->nst == P->capst) { P->capst = P->capst ? 2 * P->capst : 32; P->st = (Stroke *)realloc(P->st, (size_t)P->capst * sizeof *P->st); if (!P->st) die("oom"); }
    s = &P->st[P->nst++];
    s->p = (V *)xmalloc((size_t)n * sizeof(V)); memcpy(s->p, p, (size_t)n * sizeof(V));
    s->n = n; s->closed = closed; s->hw = hw_px; s->strength = strength; s->dashed = dashed; s->disc = 0;
}

/* Builds the outline pieces in local mm. */
static void build_outline(Panel *P)
{
    TVert tv[8]; DartSlot ds[4]; int nds, fold, n, k, i;
    Piece base[16]; int nb = 0, edge_piece[8];
    n = template_verts(P->sp.tmpl, tv, ds, &nds, &fold);
    for (k = 0; k < n; k++) {
        tv[k].x = tv[k].x * P->sp.scale + rrange(-2, 2); tv[k].y = tv[k].y * P->sp.scale + rrange(-2, 2);
        tv[k].bulge *= P->sp.scale;
    }
    /* rounded vertices need straight neighbours */
    for (k = 0; k < n; k++) if (tv[k].bulge != 0 || tv[(k + n - 1) % n].bulge != 0) tv[k].r = 0;
    P->nv = n;
    for (k = 0; k < n; k++) { P->vert[k] = v2(tv[k].x, tv[k].y); P->vsharp[k] = tv[k].r == 0; }
    for (k = 0; k < n; k++) {
        V A = P->vert[k], B = P->vert[(k + 1) % n], Pp = P->vert[(k + n - 1) % n], Nn = P->vert[(k + 2) % n];
        V u = vnorm(vsub(B, A)), S = A, E = B, nrm;
        double ta = 0, tb = 0, L = vlen(vsub(B, A));
        if (tv[k].r > 0) { V u1 = vnorm(vsub(A, Pp)); double phi = acos(fmax(-1, fmin(1, u1.x * u.x + u1.y * u.y))); ta = tv[k].r * tan(phi / 2); }
        if (tv[(k + 1) % n].r > 0) { V u2 = vnorm(vsub(Nn, B)); double phi = acos(fmax(-1, fmin(1, u.x * u2.x + u.y * u2.y))); tb = tv[(k + 1) % n].r * tan(phi / 2); }
        if (ta + tb > 0.8 * L) die("fillet too large");
        if (tv[k].r > 0) {
            V u1 = vnorm(vsub(A, Pp)), T1, T2; double phi = acos(fmax(-1, fmin(1, u1.x * u.x + u1.y * u.y))), kk = 4.0 / 3 * tan(phi / 4);
            T1 = vsub(A, vmul(u1, ta)); T2 = vadd(A, vmul(u, ta));
            base[nb].p[0] = T1; base[nb].p[1] = vadd(T1, vmul(u1, kk * tv[k].r));
            base[nb].p[2] = vsub(T2, vmul(u, kk * tv[k].r)); base[nb].p[3] = T2; base[nb].corner = 0; nb++;
        }
        S = vadd(A, vmul(u, ta)); E = vsub(B, vmul(u, tb));
        base[nb] = line_piece(S, E, tv[k].r == 0);
        nrm = v2(u.y, -u.x);
        if (tv[k].bulge != 0) {
            double h = tv[k].bulge * 4.0 / 3;
            base[nb].p[1] = vadd(base[nb].p[1], vmul(nrm, h)); base[nb].p[2] = vadd(base[nb].p[2], vmul(nrm, h));
        }
        edge_piece[k] = nb++;
    }
    /* darts: the first n_darts slots, jittered */
    P->np = 0; P->nd = 0;
    for (i = 0; i < nb; i++) {
        int e = -1, dj[3], ndj = 0, q;
        double lastt = 0;
        for (k = 0; k < n; k++) if (edge_piece[k] == i) e = k;
        if (e >= 0) for (q = 0; q < nds && q < P->sp.n_darts; q++) if (ds[q].edge == e) dj[ndj++] = q;
        if (!ndj) { P->pc[P->np++] = base[i]; continue; }
        for (q = 0; q < ndj; q++) {
            DartSlot d = ds[dj[q]];
            double tc = d.t + rrange(-0.04, 0.04), w = d.w * P->sp.scale * rrange(0.9, 1.1), dep = d.d * P->sp.scale * rrange(0.9, 1.1);
            V der = bezd(&base[i], tc), u = vnorm(der), in = v2(-u.y, u.x);
            double dt = (w / 2) / vlen(der), t1 = tc - dt, t2 = tc + dt;
            Piece s = bez_sub(&base[i], lastt, t1);
            s.corner = q == 0 ? base[i].corner : 1;
            P->pc[P->np++] = s;
            P->dart_leg[P->nd][0] = bez(&base[i], t1);
            P->dart_leg[P->nd][1] = bez(&base[i], t2);
            P->dart_apex[P->nd] = vadd(bez(&base[i], tc), vmul(in, dep));
            P->pc[P->np++] = line_piece(P->dart_leg[P->nd][0], P->dart_apex[P->nd], 1);
            P->pc[P->np++] = line_piece(P->dart_apex[P->nd], P->dart_leg[P->nd][1], 1);
            P->nd++;
            lastt = t2;
        }
        { Piece s = bez_sub(&base[i], lastt, 1); s.corner = 1; P->pc[P->np++] = s; }
    }
    P->np = P->np; (void)fold;
}

/* outline sampled in local mm (for inside tests / offsets) */
static void local_outline(const Panel *P, Poly *o) { o->n = 0; sample_pieces(P->pc, P->np, 0.25, o, NULL); }

static double arrow_head(V *buf, V tip, V dir, double len)
{
    V u = vnorm(dir), nrm = v2(-u.y, u.x);
    buf[0] = vadd(vsub(tip, vmul(u, len)), vmul(nrm, len * 0.45));
    buf[1] = tip;
    buf[2] = vsub(vsub(tip, vmul(u, len)), vmul(nrm, len * 0.45));
    return len;
}

static int inside_clear(V q, const Poly *o, const pct_seggrid *g, double clear)
{ return point_in_poly(q, o->p, o->n) && pct_seggrid_dist(g, q, NULL) >= clear; }

/* distractors in local mm; px sizes via ppm */
static void build_distractors(Panel *P, double ppm, double line_hw)
{
    Poly o = {0}; pct_seggrid g; double minx = 1e9, maxx = -1e9, miny = 1e9, maxy = -1e9; int i, k;
    V c;
    local_outline(P, &o);
    pct_seggrid_build(&g, o.p, o.n);
    for (i = 0; i < o.n; i++) { minx = fmin(minx, o.p[i].x); maxx = fmax(maxx, o.p[i].x); miny = fmin(miny, o.p[i].y); maxy = fmax(maxy, o.p[i].y); }
    c = v2((minx + maxx) / 2, (miny + maxy) / 2);
    if (P->sp.grain) {
        double L = (maxy - miny) * 0.45; V a, b, buf[3];
        for (k = 0; k < 20; k++) {
            a = v2(c.x + rrange(-0.1, 0.1) * (maxx - minx), c.y - L / 2); b = v2(a.x, c.y + L / 2);
            if (inside_clear(a, &o, &g, 10) && inside_clear(b, &o, &g, 10)) break;
            L *= 0.85;
        }
        { V seg[2]; seg[0] = a; seg[1] = b; add_stroke(P, seg, 2, 0, line_hw * 0.6, 0.75, 0); }
        arrow_head(buf, a, vsub(a, b), 5); add_stroke(P, buf, 3, 0, line_hw * 0.6, 0.75, 0);
        arrow_head(buf, b, vsub(b, a), 5); add_stroke(P, buf, 3, 0, line_hw * 0.6, 0.75, 0);
    }
    /* text blocks: rows of glyph strokes and dots */
    for (k = 0; k < P->sp.text_in + P->sp.text_cross; k++) {
        int cross = k >= P->sp.text_in, rows = 2 + rint_(3), cols = 6 + rint_(10), r, q, tries;
        double gw = rrange(2.6, 3.6), gh = gw * 1.3, lh = gh * 1.6;
        V o0 = c;
        for (tries = 0; tries < 60; tries++) {
            o0 = v2(rrange(minx, maxx), rrange(miny, maxy));
            if (cross) {
                /* start inside, run to the right past the outline */
                V e = v2(o0.x + cols * gw, o0.y);
                if (inside_clear(o0, &o, &g, 6) && !point_in_poly(e, o.p, o.n) && pct_seggrid_dist(&g, e, NULL) > 4) break;
            } else {
                V e = v2(o0.x + cols * gw, o0.y + rows * lh);
                if (inside_clear(o0, &o, &g, 8) && inside_clear(e, &o, &g, 8) && inside_clear(v2(e.x, o0.y), &o, &g, 8)
                    && inside_clear(v2(o0.x, e.y), &o, &g, 8)) break;
            }
        }
        if (tries == 60) continue;
        if (cross) rows = 1;
        for (r = 0; r < rows; r++) for (q = 0; q < cols; q++) {
            V b0 = v2(o0.x + q * gw, o0.y + r * lh), s[4]; int ns = 1 + rint_(3), m;
            if (rint_(7) == 0) continue; /* a space */
            if (rint_(5) == 0) { /* a dot-like blob */
                V d = vadd(b0, v2(gw * 0.4, gh * 0.7));
                add_stroke(P, &d, 1, 0, gw * 0.22 * ppm, 0.8, 0); continue;
            }
            for (m = 0; m < ns; m++) {
                s[0] = vadd(b0, v2(rrange(0, gw * 0.75), rrange(0, gh)));
                s[1] = vadd(b0, v2(rrange(0, gw * 0.75), rrange(0, gh)));
                add_stroke(P, s, 2, 0, 0.32 * ppm, 0.8, 0);
            }
        }
    }
    /* dashed seam line inside the cutting line */
    if (P->sp.seam) {
        double off = rrange(5, 9); Poly run = {0};
        int nn = o.n, w = 8;
        for (i = 0; i <= nn; i++) {
            int ok = 0; V q = v2(0, 0);
            if (i < nn) {
                V t = vnorm(vsub(o.p[(i + w) % nn], o.p[(i - w + nn) % nn])), in = v2(-t.y, t.x);
                q = vadd(o.p[i], vmul(in, off));
                ok = pct_seggrid_dist(&g, q, NULL) >= 0.9 * off && point_in_poly(q, o.p, o.n);
            }
            if (ok) poly_push(&run, q);
            if ((!ok || i == nn) && run.n > 1) {
                /* cut the run into dashes of 4 mm with 2 mm gaps */
                double acc = 0; int j0 = 0, j;
                for (j = 1; j < run.n; j++) {
                    acc += vlen(vsub(run.p[j], run.p[j - 1]));
                    if (acc >= 4) { add_stroke(P, run.p + j0, j - j0 + 1, 0, line_hw * 0.55, 0.6, 1); acc = 0;
                        while (j < run.n - 1 && acc < 2) { acc += vlen(vsub(run.p[j + 1], run.p[j])); j++; }
                        acc = 0; j0 = j; }
                }
                run.n = 0;
            } else if (!ok) run.n = 0;
        }
        free(run.p);
    }
    /* fold bracket along a straight edge (the template's fold edge, else the first straight one) */
    if (P->sp.fold) {
        TVert tv[8]; DartSlot ds[4]; int nds, fe;
        uint64_t keep = rng_s;
        template_verts(P->sp.tmpl, tv, ds, &nds, &fe);
        rng_s = keep;
        if (fe >= 0 && fe < P->nv) {
            V A = P->vert[fe], B = P->vert[(fe + 1) % P->nv], u = vnorm(vsub(B, A)), in = v2(-u.y, u.x), s[4], buf[3];
            double L = vlen(vsub(B, A));
            V a = vadd(A, vmul(u, 0.3 * L)), b = vadd(A, vmul(u, 0.7 * L));
            s[0] = vadd(a, vmul(in, 2.5)); s[1] = vadd(a, vmul(in, 12)); s[2] = vadd(b, vmul(in, 12)); s[3] = vadd(b, vmul(in, 2.5));
            add_stroke(P, s, 4, 0, line_hw * 0.6, 0.75, 0);
            arrow_head(buf, s[0], vmul(in, -1), 4); add_stroke(P, buf, 3, 0, line_hw * 0.6, 0.75, 0);
            arrow_head(buf, s[3], vmul(in, -1), 4); add_stroke(P, buf, 3, 0, line_hw * 0.6, 0.75, 0);
            P->notch[P->nnotch++] = vadd(a, vmul(u, 0)); P->notch[P->nnotch++] = b; /* keep clicks away */
        }
    }
    /* notches on smooth stretches: at random outline samples far from piece ends */
    {
        Poly so = {0}; int js[64], tot = P->sp.ticks + P->sp.circles, made = 0, tries = 0;
        sample_pieces(P->pc, P->np, 0.25, &so, js);
        while (made < tot && tries++ < 500) {
            int j = rint_(so.n), q, bad = 0; V t, in;
            for (q = 0; q < P->np; q++) { int d = abs(j - js[q]); if (d > so.n / 2) d = so.n - d; if (d * 0.25 < 12) bad = 1; }
            for (q = 0; q < P->nnotch; q++) if (vlen(vsub(so.p[j], P->notch[q])) < 25) bad = 1;
            if (bad) continue;
            t = vnorm(vsub(so.p[(j + 4) % so.n], so.p[(j - 4 + so.n) % so.n])); in = v2(-t.y, t.x);
            if (made < P->sp.ticks) {
                V s[2]; s[0] = vsub(so.p[j], vmul(in, 3)); s[1] = vadd(so.p[j], vmul(in, 3));
                add_stroke(P, s, 2, 0, line_hw * 0.8, 0.9, 0);
            } else {
                V cc[64]; int m; double rr = rrange(1.2, 1.7);
                for (m = 0; m < 64; m++) cc[m] = vadd(so.p[j], v2(rr * cos(2 * PI * m / 64), rr * sin(2 * PI * m / 64)));
                add_stroke(P, cc, 64, 1, 0.3 * ppm, 0.9, 0);
            }
            P->notch[P->nnotch++] = so.p[j];
            made++;
        }
        free(so.p);
    }
    pct_seggrid_free(&g); free(o.p);
}

/* ---- sheet ---------------------------------------------------------------- */
typedef struct SheetSpec {
    const char *name; uint64_t seed; int fill; int table; /* fill: 0 wood, 1 cutting mat */
    double ppm, rot_deg, line_w;
    double paper, tint_var, texture, noise, illum, blur; int jpeg_q;
    int n_panels; PanelSpec panels[4];
} SheetSpec;

typedef struct Img { int w, h; float *v; } Img;

static int stress_mode; /* gen_fixtures --stress */

/* stamps a polyline (open or closed) into a max-darkness buffer */
static void stamp(float *dark, int w, int h, const V *p, int n, int closed, double hw, double strength, const float *clip)
{
    int i, segs = closed ? n : n - 1;
    if (n == 1) segs = 1;
    for (i = 0; i < segs; i++) {
        V a = p[i], b = p[n == 1 ? 0 : (i + 1) % n];
        int x0 = (int)floor(fmin(a.x, b.x) - hw - 2), x1 = (int)ceil(fmax(a.x, b.x) + hw + 2);
        int y0 = (int)floor(fmin(a.y, b.y) - hw - 2), y1 = (int)ceil(fmax(a.y, b.y) + hw + 2), x, y;
        if (x0 < 0) x0 = 0;
        if (y0 < 0) y0 = 0;
        if (x1 > w - 1) x1 = w - 1;
        if (y1 > h - 1) y1 = h - 1;
        for (y = y0; y <= y1; y++) for (x = x0; x <= x1; x++) {
            double d = sqrt(pct_seg_dist2(v2(x, y), a, b)), c = hw + 0.5 - d;
            if (c <= 0) continue;
            if (c > 1) c = 1;
            c *= strength;
            if (clip) c *= clip[y * w + x];
            if (c > dark[y * w + x]) dark[y * w + x] = (float)c;
        }
    }
}

/* anti-aliased coverage of a closed polygon (px) into cov (max) */
static void fill_poly(float *cov, int w, int h, const V *p, int n)
{
    float *dist = (float *)xmalloc((size_t)w * h * sizeof(float));
    double *xs = (double *)xmalloc((size_t)n * sizeof(double));
    int i, x, y;
    for (i = 0; i < w * h; i++) dist[i] = 9;
    for (i = 0; i < n; i++) { /* distance band */
        V a = p[i], b = p[(i + 1) % n];
        int x0 = (int)floor(fmin(a.x, b.x) - 2), x1 = (int)ceil(fmax(a.x, b.x) + 2), y0 = (int)floor(fmin(a.y, b.y) - 2), y1 = (int)ceil(fmax(a.y, b.y) + 2);
        for (y = y0 < 0 ? 0 : y0; y <= y1 && y < h; y++) for (x = x0 < 0 ? 0 : x0; x <= x1 && x < w; x++) {
            float d = (float)sqrt(pct_seg_dist2(v2(x, y), a, b));
            if (d < dist[y * w + x]) dist[y * w + x] = d;
        }
    }
    for (y = 0; y < h; y++) {
        int nx = 0, k;
        for (i = 0; i < n; i++) {
            V a = p[i], b = p[(i + 1) % n];
            if ((a.y > y) != (b.y > y)) xs[nx++] = a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y);
        }
        qsort(xs, (size_t)nx, sizeof(double), pct_cmp_double);
        for (k = 0; k + 1 < nx; k += 2) {
            int xa = (int)ceil(xs[k]), xb = (int)floor(xs[k + 1]);
            for (x = xa < 0 ? 0 : xa; x <= xb && x < w; x++) cov[y * w + x] = 2; /* inside marker */
        }
    }
    for (i = 0; i < w * h; i++) {
        double c;
        int inside = cov[i] == 2;
        if (inside) c = dist[i] >= 0.5 ? 1 : 0.5 + dist[i];
        else c = dist[i] >= 0.5 ? 0 : 0.5 - dist[i];
        if (inside || c > cov[i]) cov[i] = (float)c;
    }
    free(dist); free(xs);
}

static void gauss_blur(float *v, int w, int h, double sigma)
{
    int r = (int)ceil(3 * sigma), i, x, y, k;
    double *kern = (double *)xmalloc((size_t)(2 * r + 1) * sizeof(double)), s = 0;
    float *tmp = (float *)xmalloc((size_t)w * h * sizeof(float));
    for (k = -r; k <= r; k++) { kern[k + r] = exp(-0.5 * k * k / (sigma * sigma)); s += kern[k + r]; }
    for (k = 0; k <= 2 * r; k++) kern[k] /= s;
    for (y = 0; y < h; y++) for (x = 0; x < w; x++) {
        double a = 0;
        for (k = -r; k <= r; k++) { int xx = x + k; xx = xx < 0 ? 0 : xx >= w ? w - 1 : xx; a += kern[k + r] * v[y * w + xx]; }
        tmp[y * w + x] = (float)a;
    }
    for (y = 0; y < h; y++) for (x = 0; x < w; x++) {
        double a = 0;
        for (k = -r; k <= r; k++) { int yy = y + k; yy = yy < 0 ? 0 : yy >= h ? h - 1 : yy; a += kern[k + r] * tmp[yy * w + x]; }
        v[y * w + x] = (float)a;
    }
    (void)i;
    free(kern); free(tmp);
}

typedef struct MemBuf { unsigned char *d; int n, cap; } MemBuf;
static void mem_write(void *ctx, void *data, int size)
{
    MemBuf *m = (MemBuf *)ctx;
    if (m->n + size > m->cap) { m->cap = (m->n + size) * 2; m->d = (unsigned char *)realloc(m->d, (size_t)m->cap); if (!m->d) die("oom"); }
    memcpy(m->d + m->n, data, (size_t)size); m->n += size;
}

static V xform(V p, const Panel *P, double ppm, double rot, V sc)
{
    /* local mm -> rotate about local centre -> translate -> px -> sheet rotation about sc */
    double a = P->sp.rot_deg * PI / 180, cx = (P->lx0 + P->lx1) / 2, cy = (P->ly0 + P->ly1) / 2;
    V q = v2(cos(a) * (p.x - cx) - sin(a) * (p.y - cy), sin(a) * (p.x - cx) + cos(a) * (p.y - cy));
    q = v2((q.x + P->ox) * ppm, (q.y + P->oy) * ppm);
    a = rot * PI / 180;
    q = vsub(q, sc);
    return vadd(sc, v2(cos(a) * q.x - sin(a) * q.y, sin(a) * q.x + cos(a) * q.y));
}

static void write_sheet(const char *dir, const SheetSpec *S)
{
    Panel *P = (Panel *)xmalloc((size_t)S->n_panels * sizeof(Panel));
    int i, k, j, w, h, nrows = 0;
    double rowx[4] = {0}, rowh[4] = {0}, rowy[4] = {0}, sw = 0, sh, margin = 18, hw = S->line_w / 2;
    char path[512];
    float *img, *dark, *ddark, *cov = NULL;
    V sc;
    FILE *f;
    unsigned char *u8;
    rng_s = S->seed;
    for (i = 0; i < S->n_panels; i++) {
        Poly o = {0}; double a;
        P[i].sp = S->panels[i];
        if (P[i].sp.scale == 0) P[i].sp.scale = 1;
        build_outline(&P[i]);
        build_distractors(&P[i], S->ppm, S->fill ? 1.0 : hw);
        /* bbox after the panel's rotation (about the unrotated bbox centre) */
        local_outline(&P[i], &o);
        P[i].lx0 = P[i].ly0 = 1e9; P[i].lx1 = P[i].ly1 = -1e9;
        for (k = 0; k < o.n; k++) { P[i].lx0 = fmin(P[i].lx0, o.p[k].x); P[i].lx1 = fmax(P[i].lx1, o.p[k].x); P[i].ly0 = fmin(P[i].ly0, o.p[k].y); P[i].ly1 = fmax(P[i].ly1, o.p[k].y); }
        a = P[i].sp.rot_deg * PI / 180;
        {
            double cx = (P[i].lx0 + P[i].lx1) / 2, cy = (P[i].ly0 + P[i].ly1) / 2, bx0 = 1e9, bx1 = -1e9, by0 = 1e9, by1 = -1e9;
            for (k = 0; k < o.n; k++) {
                double x = cos(a) * (o.p[k].x - cx) - sin(a) * (o.p[k].y - cy), y = sin(a) * (o.p[k].x - cx) + cos(a) * (o.p[k].y - cy);
                bx0 = fmin(bx0, x); bx1 = fmax(bx1, x); by0 = fmin(by0, y); by1 = fmax(by1, y);
            }
            /* place: rows left to right */
            j = P[i].sp.row; if (j + 1 > nrows) nrows = j + 1;
            if (rowx[j] == 0) rowx[j] = margin; else rowx[j] += P[i].sp.gap_mm;
            P[i].ox = rowx[j] - bx0; P[i].oy = -by0; /* y fixed below */
            rowx[j] += bx1 - bx0;
            if (by1 - by0 > rowh[j]) rowh[j] = by1 - by0;
            P[i].ly0 = P[i].ly0; /* keep */
            P[i].oy = -by0; P[i].ox = P[i].ox; P[i].click.x = by1 - by0; /* height, temp */
        }
        free(o.p);
    }
    for (j = 0; j < nrows; j++) { rowy[j] = j == 0 ? margin : rowy[j - 1] + rowh[j - 1] + 20; if (rowx[j] + margin > sw) sw = rowx[j] + margin; }
    sh = rowy[nrows - 1] + rowh[nrows - 1] + margin;
    for (i = 0; i < S->n_panels; i++) P[i].oy += rowy[P[i].sp.row] + (rowh[P[i].sp.row] - P[i].click.x) / 2;
    w = (int)ceil(sw * S->ppm); h = (int)ceil(sh * S->ppm);
    sc = v2(w / 2.0, h / 2.0);
    /* to px */
    for (i = 0; i < S->n_panels; i++) {
        for (k = 0; k < P[i].np; k++) for (j = 0; j < 4; j++) P[i].pc[k].p[j] = xform(P[i].pc[k].p[j], &P[i], S->ppm, S->rot_deg, sc);
        for (k = 0; k < P[i].nd; k++) {
            P[i].dart_apex[k] = xform(P[i].dart_apex[k], &P[i], S->ppm, S->rot_deg, sc);
            P[i].dart_leg[k][0] = xform(P[i].dart_leg[k][0], &P[i], S->ppm, S->rot_deg, sc);
            P[i].dart_leg[k][1] = xform(P[i].dart_leg[k][1], &P[i], S->ppm, S->rot_deg, sc);
        }
        for (k = 0; k < P[i].nv; k++) P[i].vert[k] = xform(P[i].vert[k], &P[i], S->ppm, S->rot_deg, sc);
        for (k = 0; k < P[i].nnotch; k++) P[i].notch[k] = xform(P[i].notch[k], &P[i], S->ppm, S->rot_deg, sc);
        for (k = 0; k < P[i].nst; k++) for (j = 0; j < P[i].st[k].n; j++) P[i].st[k].p[j] = xform(P[i].st[k].p[j], &P[i], S->ppm, S->rot_deg, sc);
        P[i].out.n = 0;
        sample_pieces(P[i].pc, P[i].np, 0.45, &P[i].out, P[i].jstart);
        if (pct_shoelace(P[i].out.p, P[i].out.n) <= 0) die("outline not clockwise");
        for (k = 0; k < P[i].out.n; k++) if (P[i].out.p[k].x < 8 || P[i].out.p[k].y < 8 || P[i].out.p[k].x > w - 9 || P[i].out.p[k].y > h - 9) die("panel off the sheet");
    }
    /* render */
    img = (float *)xmalloc((size_t)w * h * sizeof(float));
    dark = (float *)xmalloc((size_t)w * h * sizeof(float));
    ddark = (float *)xmalloc((size_t)w * h * sizeof(float));
    {
        uint32_t ns = (uint32_t)rnext(); double ga = rrange(0, 2 * PI), gx = cos(ga), gy = sin(ga), dpx = S->ppm;
        double paper = S->paper + rrange(-S->tint_var, S->tint_var);
        int x, y;
        for (y = 0; y < h; y++) for (x = 0; x < w; x++) {
            double v;
            if (!S->fill) v = paper * (1 + S->texture * fbm(x / (3.0 * dpx), y / (3.0 * dpx), ns) + 0.5 * S->texture * vnoise(x * 0.7, y * 0.7, ns + 9));
            else if (S->table == 0) { /* wood */
                double s = sin((y + 25 * fbm(x / 120.0, y / 30.0, ns)) / (2.2 * dpx));
                v = 128 + 18 * s + 40 * S->texture * fbm(x / 25.0, y / 6.0, ns + 3);
            } else { /* cutting mat with a 1 cm grid */
                double gxm = fmod(x / (10 * dpx), 1.0), gym = fmod(y / (10 * dpx), 1.0), dl;
                dl = fmin(fmin(gxm, 1 - gxm), fmin(gym, 1 - gym)) * 10 * dpx;
                v = 78 + 10 * S->texture * fbm(x / 20.0, y / 20.0, ns + 4);
                if (dl < 1.2) v += 35 * (1.2 - dl) / 1.2;
            }
            img[y * w + x] = (float)v;
        }
        if (S->fill) {
            /* shadows then pieces, printed marks clipped to the piece */
            float *sh_ = (float *)xmalloc((size_t)w * h * sizeof(float));
            double sdx = rrange(2, 4) * dpx / 2.4, sdy = rrange(2, 4) * dpx / 2.4;
            cov = (float *)xmalloc((size_t)w * h * sizeof(float));
            for (i = 0; i < S->n_panels; i++) {
                Poly sp = {0};
                for (k = 0; k < P[i].out.n; k++) poly_push(&sp, vadd(P[i].out.p[k], v2(sdx, sdy)));
                fill_poly(sh_, w, h, sp.p, sp.n); free(sp.p);
                fill_poly(cov, w, h, P[i].out.p, P[i].out.n);
            }
            gauss_blur(sh_, w, h, 2.5 * dpx / 2.4);
            for (k = 0; k < w * h; k++) {
                int yy = k / w, xx = k % w;
                double pv = paper * (1 + S->texture * 0.5 * fbm(xx / (3.0 * dpx), yy / (3.0 * dpx), ns + 7));
                double bg = img[k] * (1 - 0.45 * sh_[k]);
                img[k] = (float)(bg * (1 - cov[k]) + pv * cov[k]);
            }
            free(sh_);
        }
        for (i = 0; i < S->n_panels; i++) {
            if (!S->fill) stamp(dark, w, h, P[i].out.p, P[i].out.n, 1, hw, 0.82, NULL);
            for (k = 0; k < P[i].nst; k++) {
                Stroke *s = &P[i].st[k];
                stamp(dark, w, h, s->p, s->n, s->closed, s->hw, s->strength, cov);
                stamp(ddark, w, h, s->p, s->n, s->closed, s->hw, 1, NULL);
            }
        }
        for (k = 0; k < w * h; k++) {
            int yy = k / w, xx = k % w;
            double lum = 1 - S->illum * (0.5 + 0.5 * ((xx - w / 2.0) * gx + (yy - h / 2.0) * gy) / (0.5 * hypot(w, h)));
            img[k] = (float)(img[k] * (1 - dark[k]) * lum);
        }
        if (S->blur > 0) gauss_blur(img, w, h, S->blur);
        for (k = 0; k < w * h; k++) img[k] += (float)(S->noise * rgauss());
    }
    u8 = (unsigned char *)xmalloc((size_t)w * h);
    for (k = 0; k < w * h; k++) { double v = floor(img[k] + 0.5); u8[k] = (unsigned char)(v < 0 ? 0 : v > 255 ? 255 : v); }
    if (S->jpeg_q > 0) {
        MemBuf m = {0}; int jw, jh, jc; unsigned char *dec;
        if (!stbi_write_jpg_to_func(mem_write, &m, w, h, 1, u8, S->jpeg_q)) die("jpeg encode");
        dec = stbi_load_from_memory(m.d, m.n, &jw, &jh, &jc, 1);
        if (!dec || jw != w || jh != h) die("jpeg decode");
        memcpy(u8, dec, (size_t)w * h); stbi_image_free(dec); free(m.d);
    }
    snprintf(path, sizeof path, "%s/%s.png", dir, S->name);
    if (!stbi_write_png(path, w, h, 1, u8, w)) die("png write");
    /* clicks: smooth stretches, no distractor ink near, away from other panels */
    for (i = 0; i < S->n_panels; i++) {
        Panel *Q = &P[i]; int n = Q->out.n, tries, best = -1;
        double away = fmax(14, 6 * S->ppm);
        pct_seggrid *og = (pct_seggrid *)xmalloc((size_t)S->n_panels * sizeof(pct_seggrid));
        for (k = 0; k < S->n_panels; k++) pct_seggrid_build(&og[k], P[k].out.p, P[k].out.n);
        for (tries = 0; tries < 4000 && best < 0; tries++) {
            int c = rint_(n), bad = 0, x, y; V q = Q->out.p[c];
            for (k = 0; k < Q->np && !bad; k++) { int d = abs(c - Q->jstart[k]); if (d > n / 2) d = n - d; if (d * 0.45 < away) bad = 1; }
            for (k = 0; k < Q->nnotch && !bad; k++) if (vlen(vsub(q, Q->notch[k])) < away) bad = 1;
            for (k = 0; k < Q->nd && !bad; k++)
                if (pct_seg_dist2(q, Q->dart_apex[k], Q->dart_leg[k][0]) < 4 * away * away || pct_seg_dist2(q, Q->dart_apex[k], Q->dart_leg[k][1]) < 4 * away * away) bad = 1;
            for (k = 0; k < S->n_panels && !bad; k++) if (k != i && pct_seggrid_dist(&og[k], q, NULL) < 12) bad = 1;
            for (y = (int)q.y - 10; y <= (int)q.y + 10 && !bad; y++) for (x = (int)q.x - 10; x <= (int)q.x + 10; x++)
                if (x < 0 || y < 0 || x >= w || y >= h || ddark[y * w + x] > 0.02) { bad = 1; break; }
            if (!bad) best = c;
        }
        if (best < 0 && stress_mode) best = 0; /* a stress sheet: a click on the outline all the same */
        if (best < 0) die("no click position");
        {
            V t = vnorm(vsub(Q->out.p[(best + 3) % n], Q->out.p[(best - 3 + n) % n])), in = v2(-t.y, t.x);
            Q->click = vadd(Q->out.p[best], vmul(in, rrange(-2.2, 2.2)));
        }
        for (k = 0; k < S->n_panels; k++) pct_seggrid_free(&og[k]);
        free(og);
    }
    snprintf(path, sizeof path, "%s/%s.json", dir, S->name);
    f = fopen(path, "w");
    if (!f) die("json write");
    fprintf(f, "{\"image\":\"%s.png\",\"width\":%d,\"height\":%d,\"px_per_mm\":%.6f,\"design\":\"synthetic\",\"size\":\"gen\",\"edge\":\"%s\",\n \"panels\":[",
            S->name, w, h, S->ppm, S->fill ? "fill" : "line");
    for (i = 0; i < S->n_panels; i++) {
        Panel *Q = &P[i]; int nl = 0;
        fprintf(f, "%s\n  {\"name\":\"%s\",\"edge\":\"%s\",\"click\":[%.2f,%.2f],\"outline\":[", i ? "," : "", Q->sp.name, S->fill ? "fill" : "line", Q->click.x, Q->click.y);
        for (k = 0; k < Q->out.n; k++) fprintf(f, "%s[%.2f,%.2f]", k ? "," : "", Q->out.p[k].x, Q->out.p[k].y);
        fprintf(f, "],\n   \"darts\":[");
        for (k = 0; k < Q->nd; k++)
            fprintf(f, "%s{\"apex\":[%.2f,%.2f],\"legs\":[[%.2f,%.2f],[%.2f,%.2f]]}", k ? "," : "", Q->dart_apex[k].x, Q->dart_apex[k].y,
                    Q->dart_leg[k][0].x, Q->dart_leg[k][0].y, Q->dart_leg[k][1].x, Q->dart_leg[k][1].y);
        fprintf(f, "],\n   \"landmarks\":{");
        for (k = 0; k < Q->nv; k++) if (Q->vsharp[k]) fprintf(f, "%s\"corner%d\":[%.2f,%.2f]", nl++ ? "," : "", k, Q->vert[k].x, Q->vert[k].y);
        for (k = 0; k < Q->nd; k++) fprintf(f, "%s\"dart%dApex\":[%.2f,%.2f]", nl++ ? "," : "", k, Q->dart_apex[k].x, Q->dart_apex[k].y);
        fprintf(f, "}}");
    }
    fprintf(f, "],\n \"all_panels\":true}\n");
    fclose(f);
    {
        int nd = 0; for (i = 0; i < S->n_panels; i++) nd += P[i].nd;
        printf("%-22s %-4s %4d x %-4d  %d panel(s)  %d dart(s)\n", S->name, S->fill ? "fill" : "line", w, h, S->n_panels, nd);
    }
    for (i = 0; i < S->n_panels; i++) { for (k = 0; k < P[i].nst; k++) free(P[i].st[k].p); free(P[i].st); free(P[i].out.p); }
    free(P); free(img); free(dark); free(ddark); free(cov); free(u8);
}

/*                    name  tmpl  scale rot  darts tick circ grain tin tcross seam fold row gap */
#define PS(n, t, sc, r, d, ti, ci, g, tx, tc, se, fo, row, gap) {n, t, sc, r, d, ti, ci, g, tx, tc, se, fo, row, gap}
static const SheetSpec sheets[] = {
    {"gen-line-block", 101, 0, 0, 2.4, 0, 3.0, 238, 4, 0.03, 2.0, 0.08, 0.5, 0, 1,
     {PS("block", T_BLOCK, 1.5, 0, 1, 1, 0, 1, 1, 0, 0, 0, 0, 0)}},
    {"gen-line-bodice", 102, 0, 0, 2.4, 0, 2.6, 232, 6, 0.05, 3.0, 0.15, 0.6, 0, 1,
     {PS("front", T_BODICE, 1.4, 0, 2, 2, 0, 1, 2, 0, 0, 1, 0, 0)}},
    {"gen-line-notches", 103, 0, 0, 2.5, 0, 3.2, 235, 5, 0.04, 2.5, 0.1, 0.7, 0, 1,
     {PS("skirt", T_SKIRT, 1.2, 0, 0, 3, 3, 1, 1, 1, 0, 0, 0, 0)}},
    {"gen-line-seam-near", 104, 0, 0, 2.2, 0, 2.8, 230, 6, 0.05, 3.0, 0.12, 0.6, 0, 2,
     {PS("left", T_BLOCK, 1.2, 0, 1, 1, 1, 1, 1, 0, 1, 1, 0, 0), PS("right", T_POCKET, 1.3, 0, 0, 0, 1, 0, 1, 0, 1, 0, 0, 5)}},
    {"gen-line-rotated", 105, 0, 0, 2.4, 2.5, 3.0, 226, 8, 0.06, 3.5, 0.25, 0.9, 0, 1,
     {PS("skirt", T_SKIRT, 1.3, 0, 3, 1, 1, 1, 1, 1, 1, 0, 0, 0)}},
    {"gen-line-jpeg", 106, 0, 0, 2.4, -1.2, 2.2, 228, 8, 0.05, 4.0, 0.18, 0.8, 45, 2,
     {PS("sleeve", T_SLEEVE, 1.1, 0, 1, 2, 0, 1, 1, 0, 0, 0, 0, 0), PS("pocket", T_POCKET, 0.9, 0, 0, 0, 2, 1, 1, 0, 1, 0, 0, 15)}},
    {"gen-line-thick", 107, 0, 0, 2.0, 0.8, 4.0, 215, 10, 0.09, 5.0, 0.22, 1.0, 0, 1,
     {PS("front", T_BODICE, 1.5, 0, 3, 1, 1, 1, 1, 1, 1, 1, 0, 0)}},
    {"gen-line-thin", 108, 0, 0, 2.6, 0, 2.0, 240, 4, 0.03, 2.0, 0.1, 0.55, 70, 1,
     {PS("block", T_BLOCK, 1.4, 0, 2, 2, 2, 1, 1, 1, 1, 0, 0, 0)}},
    {"gen-fill-wood", 109, 1, 0, 2.2, 0, 0, 236, 6, 0.04, 3.0, 0.2, 0.7, 0, 2,
     {PS("front", T_BODICE, 1.3, 4, 1, 0, 2, 1, 1, 0, 0, 0, 0, 0), PS("pocket", T_POCKET, 1.2, -6, 0, 0, 1, 1, 1, 0, 0, 0, 0, 28)}},
    {"gen-fill-mat", 110, 1, 1, 2.4, 1.5, 0, 232, 6, 0.04, 3.5, 0.25, 0.8, 55, 1,
     {PS("skirt", T_SKIRT, 1.2, -3, 2, 0, 2, 1, 2, 0, 0, 0, 0, 0)}},
    {"gen-multi", 111, 0, 0, 2.0, 0.6, 2.6, 233, 6, 0.05, 3.0, 0.15, 0.7, 60, 4,
     {PS("front", T_BODICE, 0.9, 0, 2, 1, 1, 1, 1, 1, 1, 1, 0, 0), PS("sleeve", T_SLEEVE, 0.8, 0, 1, 1, 1, 1, 1, 0, 0, 0, 0, 12),
      PS("block", T_BLOCK, 0.8, 0, 1, 0, 1, 1, 1, 1, 1, 0, 1, 0), PS("pocket", T_POCKET, 0.8, 0, 0, 1, 0, 0, 1, 0, 1, 0, 1, 12)}},
    /* found by make stress-eval (its sheet 34): a dart of 15 degrees whose
       trace stops 23 px short of the apex, the legs' fits meeting 2 px past it */
    {"gen-line-narrow-dart", 2034, 0, 0, 2.583, 0, 1.9932, 236.55, 7.538, 0.0807, 3.876, 0.2232, 0.9748, 0, 1,
     {PS("block", T_BLOCK, 1.2716, 0, 2, 1, 1, 0, 0, 1, 1, 1, 0, 0)}},
    /* make stress-eval's sheet 75: a short dart with a notch ring on a leg,
       whose sides, fitted past the merge zone, ran round the mouth's corner */
    {"gen-line-short-dart", 2075, 0, 0, 1.935, -0.1364, 2.1166, 243.11, 9.128, 0.0216, 3.796, 0.2273, 0.819, 0, 1,
     {PS("bodice", T_BODICE, 0.8116, 0, 2, 3, 2, 1, 1, 1, 1, 0, 0, 0)}},
    /* make stress-eval's sheet 342: a panel drawn 5 px inside the rough
       stage's window, where the opening's frame along the window joined it */
    {"gen-line-near-border", 2342, 0, 1, 1.9831, 0.7602, 4.104, 214.59, 3.738, 0.0645, 2.304, 0.1986, 0.6533, 54, 1,
     {PS("skirt", T_SKIRT, 1.2499, 0, 2, 1, 1, 0, 0, 1, 0, 0, 0, 0)}},
    /* make stress-eval's sheet 200 (its parameters in full: rounded, the
       sheet no longer shows it): a notch tick across a slanted line, the
       refined outline running 3 px out along the tick over a few points */
    {"gen-line-tick-spike", 2200, 0, 0, 2.618348861822688, -2.3508337240594179, 4.1173822008125889, 233.27773820247464,
     7.180829495980154, 0.082283848644998658, 3.7619172274920838, 0.064280352678336899, 0.78564301898661748, 70, 2,
     {PS("a", T_BLOCK, 1.3400302769351642, 0, 1, 1, 2, 0, 1, 0, 1, 1, 0, 0),
      PS("b", T_BODICE, 1.300713034704023, 0, 0, 3, 0, 1, 1, 0, 0, 0, 0, 17.311134318342205)}},
    /* a side point whose sides curve into it (as breanna's front at its
       side seam): straight fits of the sides meet short of the apex */
    {"gen-line-sharp-tip", 113, 0, 0, 2.4, 0, 3.6, 234, 6, 0.05, 3.0, 0.15, 0.7, 0, 2,
     {PS("point", T_POINT, 1.5, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 0), PS("thin", T_POINT, 1.1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 12)}},
    {"demo-sheet", 112, 0, 0, 2.0, 0, 2.8, 242, 3, 0.025, 1.8, 0.06, 0.6, 0, 3,
     {PS("front", T_BODICE, 0.95, 0, 1, 1, 0, 1, 1, 0, 0, 0, 0, 0), PS("sleeve", T_SLEEVE, 0.85, 0, 0, 1, 0, 1, 1, 0, 0, 0, 0, 15),
      PS("pocket", T_POCKET, 0.9, 0, 0, 0, 0, 1, 1, 0, 1, 0, 0, 15)}},
};
/* fields: name seed fill table ppm rot line_w paper tint_var texture noise illum blur jpeg_q n_panels */

/* --stress N: N sheets of one or two panels with every parameter drawn at
   random over the ranges the fixed sheets span (and a little past them), for
   a robustness sweep (`make stress-eval`), not for the committed fixtures. */
static uint64_t st_s;
static double st_u(double a, double b)
{
    uint64_t z = (st_s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return a + (b - a) * (double)(z >> 11) / 9007199254740992.0;
}
static int st_i(int a, int b) { int v = a + (int)st_u(0, b - a + 1); return v > b ? b : v; }

static void write_stress(const char *dir, int n)
{
    static char names[2][16] = {"a", "b"};
    char sname[64];
    int k;
    for (k = 0; k < n; k++) {
        SheetSpec S;
        int j;
        memset(&S, 0, sizeof S);
        st_s = 0x5EED0000ull + (uint64_t)k;
        snprintf(sname, sizeof sname, "stress-%03d", k);
        S.name = sname; S.seed = 2000 + (uint64_t)k;
        S.fill = st_u(0, 1) < 0.25; S.table = st_i(0, 1);
        S.ppm = st_u(1.9, 2.7); S.rot_deg = st_u(0, 1) < 0.5 ? 0 : st_u(-3, 3);
        S.line_w = S.fill ? 0 : st_u(1.8, 4.2);
        S.paper = st_u(212, 244); S.tint_var = st_u(3, 10); S.texture = st_u(0.02, 0.09);
        S.noise = st_u(1.5, 5); S.illum = st_u(0.05, 0.25); S.blur = st_u(0.5, 1.0);
        S.jpeg_q = st_u(0, 1) < 0.3 ? st_i(45, 85) : 0;
        S.n_panels = st_u(0, 1) < 0.3 ? 2 : 1;
        for (j = 0; j < S.n_panels; j++) {
            PanelSpec *P = &S.panels[j];
            P->name = names[j]; P->tmpl = st_i(T_BLOCK, T_POCKET);
            P->scale = P->tmpl == T_POCKET ? st_u(0.8, 1.3) : st_u(0.8, 1.5);
            P->rot_deg = S.fill ? st_u(-6, 6) : 0;
            P->n_darts = P->tmpl == T_POCKET ? 0 : st_i(0, 3);
            P->ticks = st_i(0, 3); P->circles = S.fill ? 0 : st_i(0, 2);
            P->grain = st_i(0, 1); P->text_in = st_i(0, 1); P->text_cross = S.fill ? 0 : st_i(0, 1);
            P->seam = S.fill ? 0 : st_i(0, 1); P->fold = S.fill ? 0 : st_i(0, 1);
            P->row = 0; P->gap_mm = j ? st_u(5, 25) : 0;
        }
        write_sheet(dir, &S);
    }
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "fixtures";
    size_t i;
    if (argc > 3 && !strcmp(argv[1], "--stress")) { stress_mode = 1; write_stress(argv[3], atoi(argv[2])); return 0; }
    for (i = 0; i < sizeof sheets / sizeof sheets[0]; i++) write_sheet(dir, &sheets[i]);
    return 0;
}
