/* test_body.c - pc_body_render (silhouette extent vs the mesh's bounding
   box), pc_body_girth (vs fixtures/bodies/measurements.json, the bodies'
   README figures: within 1 %) and pc_body_tape (the girth/4 + ease rule). */
#include "panelcut.h"
#include "pc_test.h"
#include "pct_json.h"
#include "../examples/pc_obj.h"
#include <math.h>

#ifdef PANELCUT_FIXED
#define R2D(v) ((double)(v) / 65536.0)
#else
#define R2D(v) ((double)(v))
#endif

static const char *names[4] = { "female_young_avg", "female_young_heavy", "male_young_avg", "male_young_slim" };
static pc_obj bodies[4];
static pct_json meas;
static int loaded;

static int load_all(void)
{
    int i;
    char path[256], err[128];
    if (loaded) return loaded > 0;
    loaded = -1;
    for (i = 0; i < 4; i++) {
        snprintf(path, sizeof path, PCT_FIXTURES "bodies/%s.obj", names[i]);
        if (pc_obj_load(path, &bodies[i])) { NOTE("cannot read %s", path); return 0; }
    }
    if (pct_json_load_file(PCT_FIXTURES "bodies/measurements.json", &meas, err, sizeof err)) { NOTE("%s", err); return 0; }
    loaded = 1;
    return 1;
}

static const pct_json *body_meas(int i)
{
    const pct_json *b = pct_json_get(&meas, "bodies");
    int k;
    for (k = 0; k < pct_json_len(b); k++) {
        const pct_json *e = pct_json_at(b, k);
        if (!strcmp(pct_json_str(pct_json_get(e, "name")), names[i])) return e;
    }
    return NULL;
}

static void bbox(const pc_obj *o, double mn[3], double mx[3])
{
    int i, k;
    for (k = 0; k < 3; k++) { mn[k] = 1e300; mx[k] = -1e300; }
    for (i = 0; i < o->nv; i++)
        for (k = 0; k < 3; k++) {
            double v = R2D(o->verts[3 * i + k]);
            if (v < mn[k]) mn[k] = v;
            if (v > mx[k]) mx[k] = v;
        }
}

/* ink extent of a silhouette: first/last row and column holding ink */
static void ink_extent(const unsigned char *img, int w, int h, int *x0, int *x1, int *y0, int *y1)
{
    int x, y;
    *x0 = w; *x1 = -1; *y0 = h; *y1 = -1;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++)
            if (img[(size_t)y * w + x] == PC_BODY_INK) {
                if (x < *x0) *x0 = x;
                if (x > *x1) *x1 = x;
                if (y < *y0) *y0 = y;
                if (y > *y1) *y1 = y;
            }
}

TEST(silhouette_extent_matches_bounding_box_front_and_side)
{
    int i, v;
    if (!load_all()) { CHECK(0, "fixtures missing"); return; }
    for (i = 0; i < 4; i++)
        for (v = 0; v < 2; v++) {
            unsigned char *img = NULL;
            int w, h, x0, x1, y0, y1, hk = v ? 2 : 0;
            pc_body_map map;
            double mn[3], mx[3], s = 1.5, ew, eh, px_top;
            pc_status st = pc_body_render(bodies[i].verts, bodies[i].nv, bodies[i].tris, bodies[i].nt,
                                          v ? PC_VIEW_SIDE : PC_VIEW_FRONT, PC_RQ(3, 2), 10, NULL, &img, &w, &h, &map);
            CHECK(st == PC_OK, "%s", pc_status_str(st));
            if (st != PC_OK) continue;
            bbox(&bodies[i], mn, mx);
            ink_extent(img, w, h, &x0, &x1, &y0, &y1);
            ew = (mx[hk] - mn[hk]) * s; eh = (mx[1] - mn[1]) * s;
            px_top = R2D(map.oy) - s * mx[1];
            NOTE("%s %s: %dx%d, ink %d..%d x %d..%d: width %d (bbox %.1f px), height %d (bbox %.1f px), top row %d (map %.2f)",
                 names[i], v ? "side" : "front", w, h, x0, x1, y0, y1, x1 - x0, ew, y1 - y0, eh, y0, px_top);
            CHECK(fabs((x1 - x0) - ew) <= 2.0, "width %d vs %.1f", x1 - x0, ew);
            CHECK(fabs((y1 - y0) - eh) <= 2.0, "height %d vs %.1f", y1 - y0, eh);
            CHECK(fabs(y0 - px_top) <= 1.0, "top %d vs %.2f", y0, px_top);
            CHECK(fabs(x0 - (R2D(map.ox) + s * mn[hk])) <= 1.0, "left %d", x0);
            pc_free(NULL, img);
        }
}

TEST(girths_match_the_readme_within_one_percent)
{
    static const char *at[3] = { "bust", "waist", "hip" };
    int i, k;
    double worst = 0;
    if (!load_all()) { CHECK(0, "fixtures missing"); return; }
    for (i = 0; i < 4; i++) {
        const pct_json *mm = pct_json_get(body_meas(i), "measurements");
        CHECK(mm != NULL, "no measurements for %s", names[i]);
        if (!mm) continue;
        for (k = 0; k < 3; k++) {
            const pct_json *e = pct_json_get(mm, at[k]);
            double y = pct_json_num(pct_json_get(e, "y"), 0), g = pct_json_num(pct_json_get(e, "girth_hull"), 0);
            double L = pct_json_num(pct_json_get(e, "loop_length"), 0);
            int loops = (int)pct_json_num(pct_json_get(e, "loops_in_slice"), 0);
            pc_body_slice sl;
            pc_status st = pc_body_girth(bodies[i].verts, bodies[i].nv, bodies[i].tris, bodies[i].nt,
                                         PC_RQ((int)(y * 100 + 0.5), 100), NULL, &sl);
            double rel = fabs(R2D(sl.girth) - g) / g;
            CHECK(st == PC_OK, "%s", pc_status_str(st));
            NOTE("%s %s y %.2f: girth %.2f mm (README %.2f, %.3f%%), loop %.2f (%.2f), loops %d (%d)",
                 names[i], at[k], y, R2D(sl.girth), g, 100 * rel, R2D(sl.loop_length), L, sl.n_loops, loops);
            CHECK(rel < 0.01, "girth %.2f vs %.2f", R2D(sl.girth), g);
            CHECK(fabs(R2D(sl.loop_length) - L) / L < 0.01, "loop %.2f vs %.2f", R2D(sl.loop_length), L);
            CHECK(sl.n_loops == loops, "loops %d vs %d", sl.n_loops, loops);
            CHECK(sl.xmin < 0 && sl.xmax > 0, "torso straddles x = 0");
            if (rel > worst) worst = rel;
        }
    }
    NOTE("worst girth error %.3f%%", 100 * worst);
}

TEST(slice_above_the_head_is_degenerate)
{
    pc_body_slice sl;
    if (!load_all()) { CHECK(0, "fixtures missing"); return; }
    CHECK(pc_body_girth(bodies[0].verts, bodies[0].nv, bodies[0].tris, bodies[0].nt, PC_RI(2500), NULL, &sl)
          == PC_ERR_DEGENERATE, "above the head");
    CHECK(sl.n_loops == 0, "no loops");
}

TEST(bad_body_input_is_refused)
{
    pc_real v[9] = { 0 };
    int32_t t[3] = { 0, 1, 5 };
    unsigned char *img; int w, h; pc_body_map map; pc_body_slice sl;
    CHECK(pc_body_render(v, 3, t, 1, PC_VIEW_FRONT, PC_RI(1), 0, NULL, &img, &w, &h, &map) == PC_ERR_ARG, "index");
    t[2] = 2;
    CHECK(pc_body_render(v, 3, t, 1, PC_VIEW_FRONT, 0, 0, NULL, &img, &w, &h, &map) == PC_ERR_RANGE, "scale");
    CHECK(pc_body_girth(NULL, 3, t, 1, 0, NULL, &sl) == PC_ERR_ARG, "NULL");
}

TEST(target_tape_is_girth_fraction_plus_ease_on_the_view)
{
    pc_body_slice sl;
    pc_body_map map;
    unsigned char *img = NULL;
    int w, h;
    pc_point sp, ep;
    double L;
    if (!load_all()) { CHECK(0, "fixtures missing"); return; }
    CHECK(pc_body_render(bodies[0].verts, bodies[0].nv, bodies[0].tris, bodies[0].nt, PC_VIEW_FRONT,
                         PC_RI(1), 0, NULL, &img, &w, &h, &map) == PC_OK, "render");
    CHECK(pc_body_girth(bodies[0].verts, bodies[0].nv, bodies[0].tris, bodies[0].nt, PC_RQ(102840, 100), NULL, &sl) == PC_OK, "girth");
    CHECK(pc_body_tape(&sl, &map, PC_RQ(1, 4), PC_RI(10), &sp, &ep) == PC_OK, "tape");
    L = hypot(R2D(ep.x) - R2D(sp.x), R2D(ep.y) - R2D(sp.y));
    NOTE("waist girth %.2f mm: quarter + 10 mm ease = %.2f mm, tape %.2f px at 1 px/mm from (%.2f, %.2f) (centre column %.2f, waist row %.2f)",
         R2D(sl.girth), R2D(sl.girth) / 4 + 10, L, R2D(sp.x), R2D(sp.y), R2D(map.ox), R2D(map.oy) - 1028.4);
    CHECK(fabs(L - (R2D(sl.girth) / 4 + 10)) < 0.01, "length %.3f", L);
    CHECK(fabs(R2D(sp.y) - (R2D(map.oy) - 1028.4)) < 0.01, "row");
    CHECK(pc_body_tape(&sl, &map, 0, PC_RI(10), &sp, &ep) == PC_ERR_RANGE, "fraction 0");
    pc_free(NULL, img);
}

int main(void)
{
    int i;
    RUN(silhouette_extent_matches_bounding_box_front_and_side);
    RUN(girths_match_the_readme_within_one_percent);
    RUN(slice_above_the_head_is_degenerate);
    RUN(bad_body_input_is_refused);
    RUN(target_tape_is_girth_fraction_plus_ease_on_the_view);
    for (i = 0; i < 4; i++) pc_obj_free(&bodies[i]);
    if (loaded > 0) pct_json_free(&meas);
    return TEST_SUMMARY();
}
