/* pc_cli_alloc.h - the panelcut tool's allocator: big blocks on huge pages.

   First touch of fresh memory costs about 10 us per 4 KiB page on the
   machines panelcut is measured on (bench/README.md): on a 3500x5000 sheet
   the decoder's two image-sized buffers, the grey copy and the extraction's
   region buffers spent a quarter of a 3-click run in page faults. Blocks of
   CLI_BIG_BLOCK bytes or more are therefore mapped on their own, aligned to
   2 MiB and marked MADV_HUGEPAGE (transparent huge pages in "madvise" mode,
   Debian's default: one fault per 2 MiB); smaller ones, and every block on
   a system without mmap/madvise, come from malloc. Used for stb_image
   (STBI_MALLOC...) and passed to the library as its pc_allocator; no state,
   so threads may share it. */
#ifndef PC_CLI_ALLOC_H
#define PC_CLI_ALLOC_H

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#if defined(__linux__)
#include <sys/mman.h>
#endif
#if defined(__linux__) && defined(MADV_HUGEPAGE) && defined(MAP_ANONYMOUS)
#define CLI_HUGE 1
#endif

#define CLI_BIG_BLOCK ((size_t)4 << 20)
#define CLI_HUGE_PAGE ((size_t)2 << 20)

/* 16 bytes before every block: its mapping (NULL: malloc'd) and length */
typedef struct cli_hdr { void *map; size_t len; } cli_hdr;

static void *cli_alloc(size_t n)
{
    cli_hdr *h;
    if (n > (size_t)-1 / 2 - 2 * CLI_HUGE_PAGE) return NULL;
#ifdef CLI_HUGE
    if (n >= CLI_BIG_BLOCK) {
        size_t len = (n + sizeof *h + CLI_HUGE_PAGE - 1) & ~(CLI_HUGE_PAGE - 1);
        size_t span = len + CLI_HUGE_PAGE, head;
        unsigned char *raw = (unsigned char *)mmap(NULL, span, PROT_READ | PROT_WRITE,
                                                   MAP_PRIVATE | MAP_ANONYMOUS, -1, 0), *base;
        if (raw != (unsigned char *)MAP_FAILED) {
            /* keep the 2 MiB-aligned part, give back the rest */
            head = (CLI_HUGE_PAGE - (size_t)((uintptr_t)raw & (CLI_HUGE_PAGE - 1))) & (CLI_HUGE_PAGE - 1);
            base = raw + head;
            if (head) munmap(raw, head);
            if (span - head > len) munmap(base + len, span - head - len);
            (void)madvise(base, len, MADV_HUGEPAGE);   /* a hint: without THP it is 4 KiB pages */
            h = (cli_hdr *)base;
            h->map = base;
            h->len = len;
            return h + 1;
        }
    }
#endif
    h = (cli_hdr *)malloc(n + sizeof *h);
    if (!h) return NULL;
    h->map = NULL;
    h->len = n;
    return h + 1;
}

static void cli_free(void *p)
{
    cli_hdr *h;
    if (!p) return;
    h = (cli_hdr *)p - 1;
#ifdef CLI_HUGE
    if (h->map) { munmap(h->map, h->len); return; }
#endif
    free(h);
}

static void *cli_realloc(void *p, size_t n)
{
    cli_hdr *h;
    size_t old;
    void *q;
    if (!p) return cli_alloc(n);
    h = (cli_hdr *)p - 1;
    old = h->map ? h->len - sizeof *h : h->len;
    if (!h->map && n < CLI_BIG_BLOCK) {   /* small stays small */
        cli_hdr *g = (cli_hdr *)realloc(h, n + sizeof *h);
        if (!g) return NULL;
        g->len = n;
        return g + 1;
    }
    if (h->map && n <= old) return p;
    q = cli_alloc(n);
    if (!q) return NULL;
    memcpy(q, p, old < n ? old : n);
    cli_free(p);
    return q;
}

/* the same as a pc_allocator */
static void *cli_pc_alloc(void *user, size_t n) { (void)user; return cli_alloc(n); }
static void cli_pc_free(void *user, void *p) { (void)user; cli_free(p); }
static pc_allocator cli_allocator(void)
{
    pc_allocator a;
    a.alloc = cli_pc_alloc;
    a.free = cli_pc_free;
    a.user = NULL;
    return a;
}

#endif /* PC_CLI_ALLOC_H */
