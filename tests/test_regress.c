/* test_regress.c - replays every regression input (tests/regress/<harness>/)
   and every seed corpus file (tests/fuzz/corpus/<harness>/) through the
   fuzz harnesses (tests/fuzz/fuzz_*.c, included here with their entry
   points renamed), in the ordinary plain and ASan+UBSan test builds. A
   harness aborts on a broken invariant, so a regression fails the run.
   tests/regress/stb/ holds inputs that trip stb_image itself (not replayed:
   see its README). */
#ifndef _GNU_SOURCE
#define _GNU_SOURCE
#endif
#include <dirent.h>
#include <sys/stat.h>
#define PCT_FUZZ_ENTRY fuzz_extract_one
#include "fuzz/fuzz_extract.c"
#undef PCT_FUZZ_ENTRY
#define PCT_FUZZ_ENTRY fuzz_decode_one
#include "fuzz/fuzz_decode.c"
#undef PCT_FUZZ_ENTRY
#define PCT_FUZZ_ENTRY fuzz_json_one
#include "fuzz/fuzz_json.c"
#undef PCT_FUZZ_ENTRY
#define PCT_FUZZ_ENTRY fuzz_obj_one
#include "fuzz/fuzz_obj.c"
#undef PCT_FUZZ_ENTRY
#include "pc_test.h"

typedef int (*entry_fn)(const uint8_t *, size_t);

static int replay_dir(const char *dir, entry_fn fn)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    int n = 0;
    if (!d) return 0;
    while ((e = readdir(d)) != NULL) {
        char path[1024];
        FILE *f;
        long len;
        uint8_t *buf;
        struct stat st;
        if (e->d_name[0] == '.' || !strcmp(e->d_name, "README.md")) continue;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        if (stat(path, &st) != 0 || !S_ISREG(st.st_mode)) continue;
        f = fopen(path, "rb");
        if (!f) continue;
        fseek(f, 0, SEEK_END);
        len = ftell(f);
        fseek(f, 0, SEEK_SET);
        buf = (uint8_t *)malloc((size_t)len + 1);
        if (buf && fread(buf, 1, (size_t)len, f) == (size_t)len) {
            printf("    %s\n", path);
            fflush(stdout);
            fn(buf, (size_t)len);   /* aborts on a broken invariant */
            n++;
        }
        free(buf);
        fclose(f);
    }
    closedir(d);
    return n;
}

static void replay(const char *name, entry_fn fn)
{
    char a[256], b[256];
    int n;
    snprintf(a, sizeof a, "tests/regress/%s", name);
    snprintf(b, sizeof b, "tests/fuzz/corpus/%s", name);
    n = replay_dir(a, fn);
    n += replay_dir(b, fn);
    CHECK(n > 0, "no inputs for %s", name);
    NOTE("%s: %d inputs replayed", name, n);
}

TEST(extract_regressions_and_seeds_pass) { replay("extract", fuzz_extract_one); }
TEST(decode_regressions_and_seeds_pass) { replay("decode", fuzz_decode_one); }
TEST(json_regressions_and_seeds_pass) { replay("json", fuzz_json_one); }
TEST(obj_regressions_and_seeds_pass) { replay("obj", fuzz_obj_one); }

int main(void)
{
    RUN(extract_regressions_and_seeds_pass);
    RUN(decode_regressions_and_seeds_pass);
    RUN(json_regressions_and_seeds_pass);
    RUN(obj_regressions_and_seeds_pass);
    return TEST_SUMMARY();
}
