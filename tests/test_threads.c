/* test_threads.c - extractions in several threads at once (pthreads; the
   library itself has no threads and no globals). Each job (a fixture panel
   or a synthetic panel, each thread with its own allocator or the default)
   is first run single-threaded; then PCT_THREADS threads run all jobs
   concurrently, in different orders, several rounds, and every result must
   equal the single-threaded one exactly: status, Bezier segments, dense
   boundary, darts (memcmp) and the JSON bytes. pc_find_panels with a
   pthreads "parallel for" (pc_parallel) must give the bytes of its run in
   turn, whatever the order its jobs run in. `make tsan` builds this test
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

/* ---- pc_parallel: a pthreads runner, a reversed one, a locked allocator ---- */
typedef struct runner {
    int threads, reverse, calls, n_seen;
    pthread_mutex_t lock;
    int next, n;
    pc_job_fn job;
    void *ctx;
    int ran[256];
} runner;

static void *runner_thread(void *arg)
{
    runner *r = (runner *)arg;
    for (;;) {
        int i;
        pthread_mutex_lock(&r->lock);
        i = r->next < r->n ? r->next++ : -1;
        if (i >= 0 && i < 256) r->ran[i]++;
        pthread_mutex_unlock(&r->lock);
        if (i < 0) return NULL;
        r->job(r->ctx, r->reverse ? r->n - 1 - i : i);
    }
}

static void runner_run(void *user, int n, pc_job_fn job, void *ctx)
{
    runner *r = (runner *)user;
    pthread_t th[8];
    int i, k = r->threads < 8 ? r->threads : 8;
    r->calls++;
    r->n_seen = n;
    r->next = 0; r->n = n; r->job = job; r->ctx = ctx;
    for (i = 0; i < k; i++) if (pthread_create(&th[i], NULL, runner_thread, r) != 0) break;
    runner_thread(r);   /* the calling thread works too */
    while (i-- > 0) pthread_join(th[i], NULL);
}

typedef struct locked_alloc { pthread_mutex_t lock; pct_falloc f; } locked_alloc;
static void *locked_alloc_alloc(void *user, size_t n)
{
    locked_alloc *l = (locked_alloc *)user;
    void *p;
    pthread_mutex_lock(&l->lock);
    p = pct_falloc_alloc(&l->f, n);
    pthread_mutex_unlock(&l->lock);
    return p;
}
static void locked_alloc_free(void *user, void *p)
{
    locked_alloc *l = (locked_alloc *)user;
    pthread_mutex_lock(&l->lock);
    pct_falloc_free(&l->f, p);
    pthread_mutex_unlock(&l->lock);
}

typedef struct sheet_run { pc_status st; int n, failed; pct_buf json; } sheet_run;

static void run_sheet(const pc_image *img, const pc_parallel *par, const pc_allocator *a,
                      pc_progress_fn prog, void *prog_user, sheet_run *out)
{
    pc_sheet_params sp;
    pc_sheet_result info;
    pc_panel *pans = NULL;
    pc_sheet_info sh;
    int i;
    memset(&sp, 0, sizeof sp);
    memset(out, 0, sizeof *out);
    if (par) sp.parallel = *par;
    sp.extract.progress = prog;
    sp.extract.progress_user = prog_user;
    out->st = pc_find_panels(img, &sp, a, &pans, &out->n, &info);
    if (out->st != PC_OK) return;
    out->failed = info.failed;
    sh.width = img->width; sh.height = img->height; sh.px_per_mm = info.px_per_mm;
    if (pc_write_json(&sh, pans, out->n, pct_buf_write, &out->json) != PC_OK) out->st = PC_ERR_WRITE;
    for (i = 0; i < out->n; i++) {   /* the boxes too: ids, clicks, seed boxes */
        char line[200];
        const pc_sheet_box *b = &info.boxes[i];
        snprintf(line, sizeof line, "\nbox %d %.3f %.3f %d %d %d %d %.3f %.3f %.3f %.3f", b->id,
                 (double)b->click.x, (double)b->click.y, b->seed_x0, b->seed_y0, b->seed_x1,
                 b->seed_y1, (double)b->x0, (double)b->y0, (double)b->x1, (double)b->y1);
        pct_buf_write(&out->json, line, strlen(line));
    }
    pc_sheet_free(pans, out->n, &info);
}

static unsigned char *load_fixture_png(const char *name, pc_image *img)
{
    char png[512];
    int w, h, c;
    unsigned char *px;
    snprintf(png, sizeof png, PCT_FIXTURES "%s", name);
    px = stbi_load(png, &w, &h, &c, 1);
    if (!px) return NULL;
    img->width = w; img->height = h; img->stride = w; img->channels = 1; img->data = px;
    return px;
}

TEST(find_panels_with_a_parallel_runner_gives_the_bytes_of_the_run_in_turn)
{
    pc_image img;
    unsigned char *px = load_fixture_png("gen-multi.png", &img);
    sheet_run ref, par, rev;
    runner r2, r1;
    pc_parallel p2, p1;
    locked_alloc la;
    pc_allocator a;
    int i, once = 1;
    CHECK(px != NULL, "gen-multi.png");
    if (!px) return;
    run_sheet(&img, NULL, NULL, NULL, NULL, &ref);
    CHECK(ref.st == PC_OK && ref.n == 4, "in turn: %s, %d panels (the fixture has 4)", pc_status_str(ref.st), ref.n);
    memset(&r2, 0, sizeof r2); pthread_mutex_init(&r2.lock, NULL); r2.threads = PCT_THREADS - 1;
    memset(&r1, 0, sizeof r1); pthread_mutex_init(&r1.lock, NULL); r1.threads = 0; r1.reverse = 1;
    p2.run = runner_run; p2.user = &r2;
    p1.run = runner_run; p1.user = &r1;
    memset(&la, 0, sizeof la); pthread_mutex_init(&la.lock, NULL);
    a.alloc = locked_alloc_alloc; a.free = locked_alloc_free; a.user = &la;
    run_sheet(&img, &p2, &a, NULL, NULL, &par);
    run_sheet(&img, &p1, NULL, NULL, NULL, &rev);
    CHECK(r2.calls == 1 && r2.n_seen == ref.n + ref.failed, "runner called %d times with %d jobs (%d seeds)",
          r2.calls, r2.n_seen, ref.n + ref.failed);
    for (i = 0; i < r2.n_seen && i < 256; i++) once &= r2.ran[i] == 1;
    CHECK(once, "every job index handed out exactly once");
    CHECK(par.st == PC_OK && par.json.n == ref.json.n && !memcmp(par.json.p, ref.json.p, ref.json.n),
          "%d threads: %s, %zu bytes vs %zu in turn", PCT_THREADS, pc_status_str(par.st), par.json.n, ref.json.n);
    CHECK(rev.st == PC_OK && rev.json.n == ref.json.n && !memcmp(rev.json.p, ref.json.p, ref.json.n),
          "jobs in reverse order: %s, %zu bytes", pc_status_str(rev.st), rev.json.n);
    CHECK(la.f.live == 0 && la.f.bad_free == 0, "locked allocator: %ld live, %ld bad frees after %ld allocations",
          la.f.live, la.f.bad_free, la.f.count);
    NOTE("gen-multi: %d panels, %zu bytes of JSON + boxes, identical in turn, on %d threads and reversed; %ld allocations from the threads",
         ref.n, ref.json.n, PCT_THREADS, la.f.count);
    free(ref.json.p); free(par.json.p); free(rev.json.p);
    pthread_mutex_destroy(&r2.lock); pthread_mutex_destroy(&r1.lock); pthread_mutex_destroy(&la.lock);
    free(px);
}

/* cancelling from the progress callback in one job of a parallel run */
typedef struct cancel_at { pthread_mutex_t lock; int sheet_calls, at; } cancel_at;
static int cancel_progress(void *user, int stage, int done, int total)
{
    cancel_at *c = (cancel_at *)user;
    int stop;
    (void)done; (void)total;
    if (stage != PC_STAGE_SHEET) return 0;
    pthread_mutex_lock(&c->lock);
    stop = ++c->sheet_calls >= c->at;
    pthread_mutex_unlock(&c->lock);
    return stop;
}

TEST(a_cancel_in_a_parallel_job_fails_the_call_and_frees_everything)
{
    pc_image img;
    unsigned char *px = load_fixture_png("gen-multi.png", &img);
    sheet_run out;
    runner r2;
    pc_parallel p2;
    locked_alloc la;
    pc_allocator a;
    cancel_at c;
    CHECK(px != NULL, "gen-multi.png");
    if (!px) return;
    memset(&r2, 0, sizeof r2); pthread_mutex_init(&r2.lock, NULL); r2.threads = 1;
    p2.run = runner_run; p2.user = &r2;
    memset(&la, 0, sizeof la); pthread_mutex_init(&la.lock, NULL);
    a.alloc = locked_alloc_alloc; a.free = locked_alloc_free; a.user = &la;
    memset(&c, 0, sizeof c); pthread_mutex_init(&c.lock, NULL); c.at = 3;
    run_sheet(&img, &p2, &a, cancel_progress, &c, &out);
    CHECK(out.st == PC_ERR_CANCELLED && out.n == 0, "%s, %d panels", pc_status_str(out.st), out.n);
    CHECK(la.f.live == 0, "%ld allocations live after the cancel", la.f.live);
    NOTE("cancelled at the 3rd job's start: %s; %ld allocations, none live", pc_status_str(out.st), la.f.count);
    free(out.json.p);
    pthread_mutex_destroy(&r2.lock); pthread_mutex_destroy(&la.lock); pthread_mutex_destroy(&c.lock);
    free(px);
}

/* ---- pc_extract_params.parallel: one extraction's steps on threads ---- */
TEST(one_extraction_on_a_parallel_runner_gives_the_panel_of_the_run_in_turn)
{
    static const char *const sheets[2] = { "patterns-dev/breanna-f40-1.json", "patterns-dev/breanna-f40-fill1.json" };
    int s, k, first = g_nj, first_px = g_np, darts = 0;
    /* breanna-f40-1: the sleeve and the front (two darts); fill1: the back */
    for (s = 0; s < (pct_quick() ? 1 : 2); s++) add_fixture(sheets[s], 2 - s);
    CHECK(g_nj > first, "fixtures loaded");
    for (k = first; k < g_nj; k++) {
        job *j = &g_jobs[k];
        result ref, par, rev;
        runner r3, r1;
        run_job(j, NULL, &ref);
        CHECK(ref.st == PC_OK, "%s in turn: %s", j->name, pc_status_str(ref.st));
        darts += ref.nd;
        memset(&r3, 0, sizeof r3); pthread_mutex_init(&r3.lock, NULL); r3.threads = PCT_THREADS - 1;
        memset(&r1, 0, sizeof r1); pthread_mutex_init(&r1.lock, NULL); r1.threads = 0; r1.reverse = 1;
        j->p.parallel.run = runner_run; j->p.parallel.user = &r3;
        run_job(j, NULL, &par);
        j->p.parallel.user = &r1;
        run_job(j, NULL, &rev);
        memset(&j->p.parallel, 0, sizeof j->p.parallel);
        /* every GVF iteration and both refinement passes go through run */
        CHECK(r3.calls >= 20 && r3.n_seen == 8, "%s: runner called %d times (last with %d jobs)", j->name,
              r3.calls, r3.n_seen);
        CHECK(result_equal(&par, &ref), "%s on %d threads: %s, %d segments, %zu JSON bytes vs %zu in turn", j->name,
              PCT_THREADS, pc_status_str(par.st), par.ns, par.json.n, ref.json.n);
        CHECK(result_equal(&rev, &ref), "%s, parts in reverse order: %s, %zu JSON bytes", j->name,
              pc_status_str(rev.st), rev.json.n);
        NOTE("%s: %d runner calls, %d segments, %d darts, %zu JSON bytes, identical in turn, on %d threads and reversed",
             j->name, r3.calls, ref.ns, ref.nd, ref.json.n, PCT_THREADS);
        result_free(&ref); result_free(&par); result_free(&rev);
        pthread_mutex_destroy(&r3.lock); pthread_mutex_destroy(&r1.lock);
    }
    CHECK(darts >= 2, "%d darts among the panels (the closed-dart search's Hough ran on threads)", darts);
    g_nj = first;
    for (k = first_px; k < g_np; k++) free(g_pixels[k]);
    g_np = first_px;
}

/* The Hough's theta rows in parts give the lines of the run in turn. */
TEST(hough_votes_in_parts_give_the_lines_of_the_run_in_turn)
{
    int w = 400, h = 300, x, y, i, n_ref = 0, n_par = 0;
    unsigned char *e = (unsigned char *)calloc((size_t)w * h, 1);
    pc_line ref[64], par[64];
    pc_hough_params hp;
    runner r3;
    uint32_t seed = 12345;
    CHECK(e != NULL, "map");
    if (!e) return;
    for (i = 0; i < 12; i++) {   /* 12 random lines and some noise */
        int x0 = (int)((seed = seed * 1103515245u + 12345u) >> 8) % w, y0 = (int)((seed = seed * 1103515245u + 12345u) >> 8) % h;
        int x1 = (int)((seed = seed * 1103515245u + 12345u) >> 8) % w, y1 = (int)((seed = seed * 1103515245u + 12345u) >> 8) % h;
        int k, steps = abs(x1 - x0) > abs(y1 - y0) ? abs(x1 - x0) : abs(y1 - y0);
        for (k = 0; k <= steps; k++) {
            x = x0 + (steps ? (x1 - x0) * k / steps : 0); y = y0 + (steps ? (y1 - y0) * k / steps : 0);
            e[(size_t)y * w + x] = 255;
        }
    }
    for (i = 0; i < 3000; i++) {
        x = (int)((seed = seed * 1103515245u + 12345u) >> 8) % w; y = (int)((seed = seed * 1103515245u + 12345u) >> 8) % h;
        e[(size_t)y * w + x] = 255;
    }
    memset(&hp, 0, sizeof hp);
    hp.theta_steps = 360; hp.min_votes = 30;
    CHECK(pc_hough_lines(e, w, h, w, NULL, 0, &hp, ref, 64, &n_ref, NULL) == PC_OK && n_ref >= 8,
          "in turn: %d lines", n_ref);
    memset(&r3, 0, sizeof r3); pthread_mutex_init(&r3.lock, NULL); r3.threads = PCT_THREADS - 1;
    hp.parallel.run = runner_run; hp.parallel.user = &r3;
    CHECK(pc_hough_lines(e, w, h, w, NULL, 0, &hp, par, 64, &n_par, NULL) == PC_OK, "in parts");
    CHECK(r3.calls == 1 && r3.n_seen == 8, "runner called %d times with %d jobs", r3.calls, r3.n_seen);
    CHECK(n_par == n_ref && !memcmp(par, ref, sizeof *ref * (size_t)n_ref), "%d lines in parts vs %d in turn, %s",
          n_par, n_ref, n_par == n_ref && !memcmp(par, ref, sizeof *ref * (size_t)n_ref) ? "equal" : "different");
    NOTE("%d lines (votes %d..%d), equal in 8 parts on %d threads", n_ref, ref[n_ref > 0 ? n_ref - 1 : 0].votes,
         ref[0].votes, PCT_THREADS);
    pthread_mutex_destroy(&r3.lock);
    free(e);
}

int main(void)
{
    RUN(concurrent_extractions_equal_the_single_threaded_ones);
    RUN(find_panels_with_a_parallel_runner_gives_the_bytes_of_the_run_in_turn);
    RUN(a_cancel_in_a_parallel_job_fails_the_call_and_frees_everything);
    RUN(one_extraction_on_a_parallel_runner_gives_the_panel_of_the_run_in_turn);
    RUN(hough_votes_in_parts_give_the_lines_of_the_run_in_turn);
    return TEST_SUMMARY();
}
