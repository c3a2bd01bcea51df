/* test_threads.c - extractions in several threads at once (pthreads; the
   library itself has no threads and no globals). Each job (a fixture panel
   or a synthetic panel, each thread with its own allocator or the default)
   is first run single-threaded; then PCT_THREADS threads run all jobs
   concurrently, in different orders, several rounds, and every result must
   equal the single-threaded one exactly: status, Bezier segments, dense
   boundary, darts (memcmp) and the JSON bytes. `make tsan` builds this test
   with -fsanitize=thread and runs it. */
#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>
#include <pthread.h>
#include "panelcut.h"
#include "pc_test.h"
#include "pct_synth.h"
#include "pct_eval.h"

#define PCT_THREADS 4
#define MAX_JOBS 16

typedef struct job {
    char name[160];
    pc_image img;
    pc_point click;
    pc_extract_params p;
    /* reference */
    pc_status st;
    pc_panel ref;
    pct_buf json;
} job;

typedef struct result {
    pc_status st;
    pc_bezier *segs; int ns;
    pc_point *bd; int nb;
    pc_dart *darts; int nd;
    pct_buf json;
} result;

static job g_jobs[MAX_JOBS];
static int g_nj;
static unsigned char *g_pixels[MAX_JOBS];
static int g_np;

static void run_job(const job *j, const pc_allocator *a, result *r)
{
    pc_panel pn;
    pc_sheet_info sh;
    memset(r, 0, sizeof *r);
    r->st = pc_extract_panel(&j->img, j->click, &j->p, a, &pn);
    if (r->st != PC_OK) return;
    r->ns = pn.n_segments; r->nb = pn.n_boundary; r->nd = pn.n_darts;
    r->segs = (pc_bezier *)malloc(sizeof *r->segs * (size_t)(pn.n_segments + 1));
    r->bd = (pc_point *)malloc(sizeof *r->bd * (size_t)(pn.n_boundary + 1));
    r->darts = (pc_dart *)malloc(sizeof *r->darts * (size_t)(pn.n_darts + 1));
    memcpy(r->segs, pn.segments, sizeof *r->segs * (size_t)pn.n_segments);
    memcpy(r->bd, pn.boundary, sizeof *r->bd * (size_t)pn.n_boundary);
    if (pn.n_darts) memcpy(r->darts, pn.darts, sizeof *r->darts * (size_t)pn.n_darts);
    sh.width = j->img.width; sh.height = j->img.height; sh.px_per_mm = j->p.px_per_mm;
    if (pc_write_json(&sh, &pn, 1, pct_buf_write, &r->json) != PC_OK) r->st = PC_ERR_WRITE;
    pc_panel_free(&pn);
}

static void result_free(result *r)
{
    free(r->segs); free(r->bd); free(r->darts); pct_buf_free(&r->json);
}

static int result_equal(const result *a, const result *b)
{
    if (a->st != b->st) return 0;
    if (a->st != PC_OK) return 1;
    if (a->ns != b->ns || a->nb != b->nb || a->nd != b->nd) return 0;
    if (memcmp(a->segs, b->segs, sizeof *a->segs * (size_t)a->ns)) return 0;
    if (memcmp(a->bd, b->bd, sizeof *a->bd * (size_t)a->nb)) return 0;
    if (a->nd && memcmp(a->darts, b->darts, sizeof *a->darts * (size_t)a->nd)) return 0;
    if (a->json.n != b->json.n || memcmp(a->json.p, b->json.p, a->json.n)) return 0;
    return 1;
}

static result g_ref[MAX_JOBS];

typedef struct worker {
    int id, rounds, mismatches, runs;
    long leaked;
} worker;

static void *worker_main(void *arg)
{
    worker *w = (worker *)arg;
    int r, k;
    pct_falloc f;
    pc_allocator a = pct_falloc_make(&f, 0);
    for (r = 0; r < w->rounds; r++)
        for (k = 0; k < g_nj; k++) {
            /* each thread walks the jobs from a different start and direction */
            int j = (w->id & 1) ? (w->id + r + k) % g_nj : (g_nj - 1 - (k + w->id * 3 + r) % g_nj);
            result res;
            run_job(&g_jobs[j], (w->id + k) & 1 ? &a : NULL, &res);
            if (!result_equal(&res, &g_ref[j])) w->mismatches++;
            w->runs++;
            result_free(&res);
        }
    w->leaked = f.live;
    return NULL;
}

static void add_fixture(const char *json, int max_panels)
{
    pct_sheet sh;
    char err[256], path[512], png[512];
    int w, h, c, i;
    unsigned char *px;
    snprintf(path, sizeof path, PCT_FIXTURES "%s", json);
    if (pct_sheet_load(path, &sh, err, sizeof err)) { CHECK(0, "%s: %s", path, err); return; }
    snprintf(png, sizeof png, "%.*s.png", (int)(strlen(path) - 5), path);
    px = stbi_load(png, &w, &h, &c, 1);
    CHECK(px != NULL, "%s", png);
    if (!px) { pct_sheet_free(&sh); return; }
    g_pixels[g_np++] = px;
    for (i = 0; i < sh.n_panels && i < max_panels && g_nj < MAX_JOBS; i++) {
        job *j = &g_jobs[g_nj++];
        memset(j, 0, sizeof *j);
        snprintf(j->name, sizeof j->name, "%s/%s", json, sh.panels[i].name);
        j->img.width = w; j->img.height = h; j->img.stride = w; j->img.channels = 1; j->img.data = px;
        j->click = pc_point_make(PC_R(sh.panels[i].click.x), PC_R(sh.panels[i].click.y));
        j->p.px_per_mm = PC_R(sh.px_per_mm);
    }
    pct_sheet_free(&sh);
}

static void add_synthetic(void)
{
    int w, h, kind;
    pc_point c;
    for (kind = 0; kind < 2 && g_nj < MAX_JOBS; kind++) {
        unsigned char *px = pct_small_panel_kind(&w, &h, &c, kind);
        job *j = &g_jobs[g_nj++];
        g_pixels[g_np++] = px;
        memset(j, 0, sizeof *j);
        snprintf(j->name, sizeof j->name, "synthetic %s", kind ? "cut piece" : "panel");
        j->img.width = w; j->img.height = h; j->img.stride = w; j->img.channels = 1; j->img.data = px;
        j->click = c;
    }
    {   /* a failing job too: a click on blank paper */
        job *j = &g_jobs[g_nj++];
        *j = g_jobs[g_nj - 2];
        snprintf(j->name, sizeof j->name, "synthetic blank click");
        j->click = pc_point_make(PC_RI(100), PC_RI(120));
    }
}

TEST(concurrent_extractions_equal_the_single_threaded_ones)
{
    pthread_t th[PCT_THREADS];
    worker wk[PCT_THREADS];
    int i, total_runs = 0, mism = 0, ok = 0;
    int rounds = pct_quick() ? 1 : 2;
    add_synthetic();
    add_fixture("gen-line-block.json", 1);
    if (!pct_quick()) {
        add_fixture("gen-line-thick.json", 1);
        add_fixture("demo-sheet.json", 3);
    } else {
        add_fixture("demo-sheet.json", 1);
    }
    for (i = 0; i < g_nj; i++) {
        run_job(&g_jobs[i], NULL, &g_ref[i]);
        ok += g_ref[i].st == PC_OK;
        NOTE("%-36s %s, %d segments, %d boundary points, %d darts, %zu JSON bytes", g_jobs[i].name,
             pc_status_str(g_ref[i].st), g_ref[i].ns, g_ref[i].nb, g_ref[i].nd, g_ref[i].json.n);
    }
    CHECK(ok >= g_nj - 1, "%d of %d jobs extract", ok, g_nj);
    for (i = 0; i < PCT_THREADS; i++) {
        wk[i].id = i; wk[i].rounds = rounds; wk[i].mismatches = wk[i].runs = 0; wk[i].leaked = 0;
        CHECK(pthread_create(&th[i], NULL, worker_main, &wk[i]) == 0, "pthread_create %d", i);
    }
    for (i = 0; i < PCT_THREADS; i++) {
        pthread_join(th[i], NULL);
        total_runs += wk[i].runs;
        mism += wk[i].mismatches;
        CHECK(wk[i].leaked == 0, "thread %d leaked %ld", i, wk[i].leaked);
    }
    CHECK(mism == 0, "%d of %d concurrent results differ from the single-threaded ones", mism, total_runs);
    NOTE("%d threads, %d jobs, %d concurrent extractions, %d differences", PCT_THREADS, g_nj, total_runs, mism);
    for (i = 0; i < g_nj; i++) result_free(&g_ref[i]);
    for (i = 0; i < g_np; i++) free(g_pixels[i]);
}

int main(void)
{
    RUN(concurrent_extractions_equal_the_single_threaded_ones);
    return TEST_SUMMARY();
}
