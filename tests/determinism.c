/* determinism.c - prints pc_write_json of a fixed set of extractions (every
   panel of three fixtures, a synthetic panel and cut piece) to stdout.
   `make determinism` builds it twice (-O0 and -O2, both -ffp-contract=off so
   that no build fuses a*b+c into an FMA) and with clang when present, and
   compares the outputs byte for byte (cmp). Not one of the test_*.c: `make
   test` does not run it. */
#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>
#include "panelcut.h"
#ifndef PCT_FIXTURES
#define PCT_FIXTURES "fixtures/"
#endif
#include "pct_synth.h"
#include "pct_eval.h"

static int emit(const pc_image *img, pc_point click, pc_real ppm)
{
    pc_extract_params p;
    pc_panel pn;
    pc_sheet_info sh;
    pct_buf b;
    pc_status s;
    memset(&p, 0, sizeof p);
    memset(&b, 0, sizeof b);
    p.px_per_mm = ppm;
    s = pc_extract_panel(img, click, &p, NULL, &pn);
    printf("status %s\n", pc_status_str(s));
    if (s != PC_OK) return 0;
    sh.width = img->width; sh.height = img->height; sh.px_per_mm = ppm;
    s = pc_write_json(&sh, &pn, 1, pct_buf_write, &b);
    if (s == PC_OK) fwrite(b.p, 1, b.n, stdout);
    printf("\n");
    pct_buf_free(&b);
    pc_panel_free(&pn);
    return s == PC_OK;
}

int main(void)
{
    static const char *sheets[] = {"gen-line-block.json", "gen-line-bodice.json", "gen-fill-mat.json"};
    int i, k, ok = 0;
    for (i = 0; i < 3; i++) {
        pct_sheet sh;
        char err[256], path[512], png[512];
        int w, h, c;
        unsigned char *px;
        snprintf(path, sizeof path, PCT_FIXTURES "%s", sheets[i]);
        if (pct_sheet_load(path, &sh, err, sizeof err)) { fprintf(stderr, "%s: %s\n", path, err); return 2; }
        snprintf(png, sizeof png, "%.*s.png", (int)(strlen(path) - 5), path);
        px = stbi_load(png, &w, &h, &c, 1);
        if (!px) { fprintf(stderr, "%s: cannot read\n", png); return 2; }
        for (k = 0; k < sh.n_panels; k++) {
            pc_image img;
            img.width = w; img.height = h; img.stride = w; img.channels = 1; img.data = px;
            printf("%s %s\n", sheets[i], sh.panels[k].name);
            ok += emit(&img, pc_point_make(PC_R(sh.panels[k].click.x), PC_R(sh.panels[k].click.y)), PC_R(sh.px_per_mm));
        }
        stbi_image_free(px);
        pct_sheet_free(&sh);
    }
    for (k = 0; k < 2; k++) {
        int w, h;
        pc_point c;
        unsigned char *px = pct_small_panel_kind(&w, &h, &c, k);
        pc_image img;
        img.width = w; img.height = h; img.stride = w; img.channels = 1; img.data = px;
        printf("synthetic %d\n", k);
        ok += emit(&img, c, 0);
        free(px);
    }
    fprintf(stderr, "determinism: %d panels written\n", ok);
    return ok > 0 ? 0 : 1;
}
