/* pc_test.h - the test suite's tiny harness. Each tests/test_*.c is one
   program; each TEST is one behaviour, named for it. CHECK records a failure
   with the measured values; main() calls RUN(name) for each test and ends
   with TEST_SUMMARY(), which prints "RESULT passed failed" for tests/run.sh. */
#ifndef PC_TEST_H
#define PC_TEST_H
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int pct_failed_now, pct_passed, pct_failed;

#define TEST(name) static void name(void)
#define CHECK(cond, ...) do { if (!(cond)) { \
    printf("    check failed at %s:%d: %s: ", __FILE__, __LINE__, #cond); \
    printf(__VA_ARGS__); printf("\n"); pct_failed_now = 1; } } while (0)
#define NOTE(...) do { printf("    "); printf(__VA_ARGS__); printf("\n"); } while (0)
#define RUN(name) do { pct_failed_now = 0; printf("  %s\n", #name); fflush(stdout); name(); \
    if (pct_failed_now) { pct_failed++; printf("FAIL %s\n", #name); } \
    else { pct_passed++; printf("ok   %s\n", #name); } fflush(stdout); } while (0)
#define TEST_SUMMARY() (printf("RESULT %d %d\n", pct_passed, pct_failed), pct_failed ? 1 : 0)

/* Directory of the bundled fixtures (tests run from the repository root). */
#ifndef PCT_FIXTURES
#define PCT_FIXTURES "fixtures/"
#endif
#endif
