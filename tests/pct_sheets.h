/* pct_sheets.h - the tests' loop over ground-truth sheets: each sheet's
   JSON (pct_eval.h) and its PNG as grey (stb_image), every true panel
   handed to a callback. Include after stb_image.h, pc_test.h and
   pct_eval.h. R2D: a pc_real as a double in either build. */
#ifndef PCT_SHEETS_H
#define PCT_SHEETS_H

#ifdef PANELCUT_FIXED
#define R2D(r) ((double)(r) / 65536.0)
#else
#define R2D(r) ((double)(r))
#endif

/* The grey image of a sheet: its JSON path with .png for .json. */
static unsigned char *load_grey(const char *json, int *w, int *h)
{
    char png[512];
    int c;
    snprintf(png, sizeof png, "%.*s.png", (int)(strlen(json) - 5), json);
    return stbi_load(png, w, h, &c, 1);
}

/* Calls fn for every true panel of each sheet (a: the sheet's index; paths
   relative to PCT_FIXTURES), with the sheet's grey image loaded. */
typedef void (*panel_fn)(void *ctx, int a, const char *sheet, const pct_sheet *sh, int i,
                         const unsigned char *px, int w, int h);
static void for_each_panel(const char **sheets, int n, panel_fn fn, void *ctx)
{
    int a, i;
    for (a = 0; a < n; a++) {
        pct_sheet sh; char err[256], path[512]; int w, h;
        unsigned char *px;
        snprintf(path, sizeof path, PCT_FIXTURES "%s", sheets[a]);
        if (pct_sheet_load(path, &sh, err, sizeof err)) { CHECK(0, "%s: %s", path, err); continue; }
        px = load_grey(path, &w, &h);
        CHECK(px != NULL, "%s: image", path);
        if (!px) { pct_sheet_free(&sh); continue; }
        for (i = 0; i < sh.n_panels; i++) fn(ctx, a, sheets[a], &sh, i, px, w, h);
        stbi_image_free(px);
        pct_sheet_free(&sh);
    }
}
#endif
