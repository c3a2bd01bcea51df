/* pct_pool.h - a pthreads pool behind pc_parallel, for the tests and benches.

   pool_start(&pl, N) starts N - 1 workers that wait between calls (a "parallel
   for" that created threads on every call would time pthread_create, not
   panelcut); pool_parallel(&pl) is the pc_parallel to hand to the library;
   pool_stop(&pl) joins them. The calling thread takes jobs too. */
#ifndef PCT_POOL_H
#define PCT_POOL_H
#include <pthread.h>
#include "panelcut.h"

#define POOL_MAX 16

typedef struct pool {
    pthread_t th[POOL_MAX];
    pthread_mutex_t lock;
    pthread_cond_t go, done;
    int nth, gen, quit;
    int next, n, busy;      /* the current call: next job, jobs, workers in it */
    pc_job_fn job;
    void *ctx;
} pool;

static void pool_take(pool *pl)
{
    for (;;) {
        int i;
        pc_job_fn job;
        void *ctx;
        pthread_mutex_lock(&pl->lock);
        i = pl->next < pl->n ? pl->next++ : -1;
        job = pl->job; ctx = pl->ctx;
        pthread_mutex_unlock(&pl->lock);
        if (i < 0) return;
        job(ctx, i);
    }
}

static void *pool_worker(void *arg)
{
    pool *pl = (pool *)arg;
    int seen = 0;
    pthread_mutex_lock(&pl->lock);
    for (;;) {
        while (pl->gen == seen && !pl->quit) pthread_cond_wait(&pl->go, &pl->lock);
        if (pl->quit) break;
        seen = pl->gen;
        pl->busy++;
        pthread_mutex_unlock(&pl->lock);
        pool_take(pl);
        pthread_mutex_lock(&pl->lock);
        if (--pl->busy == 0) pthread_cond_signal(&pl->done);
    }
    pthread_mutex_unlock(&pl->lock);
    return NULL;
}

static void pool_run(void *user, int n, pc_job_fn job, void *ctx)
{
    pool *pl = (pool *)user;
    pthread_mutex_lock(&pl->lock);
    pl->job = job; pl->ctx = ctx; pl->next = 0; pl->n = n;
    pl->gen++;
    pthread_cond_broadcast(&pl->go);
    pthread_mutex_unlock(&pl->lock);
    pool_take(pl);
    pthread_mutex_lock(&pl->lock);   /* every job taken: wait for those still running */
    while (pl->busy > 0) pthread_cond_wait(&pl->done, &pl->lock);
    pthread_mutex_unlock(&pl->lock);
}

static void pool_start(pool *pl, int threads)
{
    int k;
    pthread_mutex_init(&pl->lock, NULL);
    pthread_cond_init(&pl->go, NULL);
    pthread_cond_init(&pl->done, NULL);
    pl->gen = 0; pl->quit = 0; pl->busy = 0; pl->next = 0; pl->n = 0; pl->nth = 0;
    if (threads > POOL_MAX) threads = POOL_MAX;
    for (k = 0; k < threads - 1; k++)
        if (pthread_create(&pl->th[pl->nth], NULL, pool_worker, pl) == 0) pl->nth++;
}

static pc_parallel pool_parallel(pool *pl)
{
    pc_parallel p;
    p.run = pool_run;
    p.user = pl;
    return p;
}

static void pool_stop(pool *pl)
{
    int k;
    pthread_mutex_lock(&pl->lock);
    pl->quit = 1;
    pthread_cond_broadcast(&pl->go);
    pthread_mutex_unlock(&pl->lock);
    for (k = 0; k < pl->nth; k++) pthread_join(pl->th[k], NULL);
    pthread_cond_destroy(&pl->done);
    pthread_cond_destroy(&pl->go);
    pthread_mutex_destroy(&pl->lock);
}
#endif
