# panelcut - build, test, bench.  `make` builds build/libpanelcut.a and the
# examples; `make test` runs the suite (plain and under ASan+UBSan);
# `make test FIXED=1` does the same with PANELCUT_FIXED.
CC      ?= cc
STB_INCLUDE ?= /usr/include/stb
OPT     ?= -O2
WARN    = -std=c99 -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes -Wcast-qual -Werror
ifeq ($(FIXED),1)
DEFS    = -DPANELCUT_FIXED
B       = build/fixed
else
DEFS    =
B       = build
endif
CFLAGS  ?= $(OPT)
LIBFLAGS = $(WARN) $(DEFS) $(CFLAGS)
# examples and tests include stb (which is not -Wpedantic/-Wshadow clean)
APPFLAGS = -std=c99 -Wall -Wextra $(DEFS) $(CFLAGS) -I. -isystem $(STB_INCLUDE)
SANFLAGS = -O1 -g -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
LDLIBS  = -lm

TEST_SRC = $(wildcard tests/test_*.c)
TESTS    = $(patsubst tests/%.c,$(B)/tests/%,$(TEST_SRC))
TESTS_SAN = $(patsubst tests/%.c,$(B)/tests-san/%,$(TEST_SRC))
TEST_DEPS = $(wildcard tests/*.h)
EXAMPLES = $(B)/panelcut $(B)/demo_kernels $(B)/stages

.PHONY: all lib examples test test-plain test-san test-cli demo demo-kernels eval bench clean check-stb
all: lib examples
lib: $(B)/libpanelcut.a

check-stb:
	@test -f $(STB_INCLUDE)/stb_image.h -a -f $(STB_INCLUDE)/stb_image_write.h || \
	 { echo "stb headers not found in $(STB_INCLUDE): apt-get install libstb-dev, or make STB_INCLUDE=DIR"; exit 1; }

$(B)/panelcut.o: panelcut.c panelcut.h
	@mkdir -p $(B)
	$(CC) $(LIBFLAGS) -c panelcut.c -o $@

$(B)/libpanelcut.a: $(B)/panelcut.o
	rm -f $@ && ar rcs $@ $^

examples: check-stb $(EXAMPLES)
$(B)/%: examples/%.c $(B)/libpanelcut.a $(wildcard examples/*.h)
	$(CC) $(APPFLAGS) $< $(B)/libpanelcut.a $(LDLIBS) -o $@

$(B)/tests/%: tests/%.c panelcut.c panelcut.h $(TEST_DEPS)
	@mkdir -p $(B)/tests
	$(CC) $(APPFLAGS) $< panelcut.c $(LDLIBS) -o $@

$(B)/tests-san/%: tests/%.c panelcut.c panelcut.h $(TEST_DEPS)
	@mkdir -p $(B)/tests-san
	$(CC) -std=c99 -Wall -Wextra $(DEFS) $(SANFLAGS) -I. -isystem $(STB_INCLUDE) $< panelcut.c $(LDLIBS) -o $@

# The whole suite runs twice: optimised, then under ASan+UBSan.
# The tool's end-to-end tests (tests/test_cli.sh on $(B)/panelcut) join the
# suite once the extraction is in panelcut.c (the tool links only then).
ifneq ($(shell grep -c 'pc_extract_panel.const pc_image' panelcut.c),0)
CLI_BIN  = $(B)/panelcut
CLI_TEST = tests/test_cli.sh
endif

test: check-stb $(TESTS) $(TESTS_SAN) $(CLI_BIN)
	@PANELCUT_BIN=$(CLI_BIN) sh tests/run.sh $(TESTS) $(TESTS_SAN) $(CLI_TEST)

test-plain: check-stb $(TESTS) $(CLI_BIN)
	@PANELCUT_BIN=$(CLI_BIN) sh tests/run.sh $(TESTS) $(CLI_TEST)

test-cli: check-stb $(B)/panelcut
	@PANELCUT_BIN=$(B)/panelcut sh tests/run.sh tests/test_cli.sh

# `make demo`: the panels of the bundled demo sheet (its clicks are the
# "click" fields of fixtures/demo-sheet.json) as build/demo.{json,svg,dxf,png}.
DEMO_AT = $(shell grep -o '"click":\[[^]]*\]' fixtures/demo-sheet.json | sed 's/.*\[\(.*\)\]/--at \1/')
demo: check-stb $(B)/panelcut
	@mkdir -p build
	@for f in json svg dxf png; do \
	  echo "$(B)/panelcut extract fixtures/demo-sheet.png --px-per-mm 2 $(DEMO_AT) -q -o build/demo.$$f"; \
	  $(B)/panelcut extract fixtures/demo-sheet.png --px-per-mm 2 $(DEMO_AT) -q -o build/demo.$$f || exit 1; \
	done

demo-kernels: check-stb $(B)/demo_kernels
	$(B)/demo_kernels fixtures/demo-sheet.png build/demo-kernels.png

bench: check-stb
	@mkdir -p $(B)
	$(CC) -std=c99 -O3 -march=x86-64-v3 $(DEFS) -I. -isystem $(STB_INCLUDE) bench/bench_kernels.c panelcut.c $(LDLIBS) -o $(B)/bench_kernels
	$(B)/bench_kernels
	$(CC) -std=c99 -O3 -march=x86-64-v3 $(DEFS) -I. -isystem $(STB_INCLUDE) bench/bench_extract.c panelcut.c $(LDLIBS) -o $(B)/bench_extract
	$(B)/bench_extract

clean:
	rm -rf build

# ---- fixtures and evaluation (tests/gen_fixtures.c, tests/eval.c) ----------
# `make fixtures` regenerates fixtures/gen-*.{png,json} and fixtures/demo-sheet.*
# (deterministic; the output is committed). `make eval [EVAL_ARGS=...]` scores
# pc_extract_panel on fixtures/gen-*.json and fixtures/patterns-dev/*.json.
.PHONY: fixtures
fixtures: check-stb
	@mkdir -p $(B)
	$(CC) $(APPFLAGS) tests/gen_fixtures.c $(LDLIBS) -o $(B)/gen_fixtures
	$(B)/gen_fixtures fixtures

$(B)/eval: tests/eval.c tests/pct_eval.h tests/pct_json.h $(B)/libpanelcut.a
	$(CC) $(APPFLAGS) tests/eval.c $(B)/libpanelcut.a $(LDLIBS) -o $@

eval: check-stb $(B)/eval
	$(B)/eval $(EVAL_ARGS)

# ---- reliability (issue 7): threads, tsan, valgrind, determinism, fuzzing --
# tests/test_threads.c needs -pthread (plain, sanitizer and valgrind builds).
$(B)/tests/test_threads $(B)/tests-san/test_threads $(B)/tests-vg/test_threads: LDLIBS += -pthread

# `make tsan`: tests/test_threads.c under ThreadSanitizer (clang if present).
TSAN_CC ?= $(shell command -v clang >/dev/null 2>&1 && echo clang || echo $(CC))
.PHONY: tsan valgrind determinism fuzz fuzz-smoke
tsan: check-stb
	@mkdir -p $(B)/tests-tsan
	$(TSAN_CC) -std=c99 -Wall -Wextra $(DEFS) -O1 -g -fsanitize=thread -I. -isystem $(STB_INCLUDE) \
	  tests/test_threads.c panelcut.c -lm -pthread -o $(B)/tests-tsan/test_threads
	@TSAN_OPTIONS="halt_on_error=1 exitcode=66" sh tests/run.sh $(B)/tests-tsan/test_threads

# `make valgrind`: every test program (-O1 -g, no -march) under memcheck;
# any error or definite/indirect leak fails (tests/valgrind.sh).
TESTS_VG = $(patsubst tests/%.c,$(B)/tests-vg/%,$(TEST_SRC))
$(B)/tests-vg/%: tests/%.c panelcut.c panelcut.h $(TEST_DEPS)
	@mkdir -p $(B)/tests-vg
	$(CC) -std=c99 -Wall -Wextra $(DEFS) -O1 -g -I. -isystem $(STB_INCLUDE) $< panelcut.c $(LDLIBS) -o $@
valgrind: check-stb $(TESTS_VG)
	@sh tests/valgrind.sh $(TESTS_VG)

# `make determinism`: the JSON of tests/determinism.c from -O0 and -O2 builds
# (and clang -O2 when present) must be byte-identical. -ffp-contract=off in
# every build: a fused multiply-add (allowed by default in GNU C on FMA
# targets, e.g. -march=native) rounds differently and moves outlines by ulps.
DET_CC2 ?= $(shell command -v clang >/dev/null 2>&1 && echo clang)
DETFLAGS = -std=c99 -ffp-contract=off $(DEFS) -I. -isystem $(STB_INCLUDE)
determinism: check-stb
	@mkdir -p $(B)/det
	$(CC) $(DETFLAGS) -O0 tests/determinism.c panelcut.c -lm -o $(B)/det/det-O0
	$(CC) $(DETFLAGS) -O2 tests/determinism.c panelcut.c -lm -o $(B)/det/det-O2
	$(B)/det/det-O0 > $(B)/det/O0.txt
	$(B)/det/det-O2 > $(B)/det/O2.txt
	cmp $(B)/det/O0.txt $(B)/det/O2.txt
	@if [ -n "$(DET_CC2)" ]; then \
	  $(DET_CC2) $(DETFLAGS) -O2 tests/determinism.c panelcut.c -lm -o $(B)/det/det-cc2 && \
	  $(B)/det/det-cc2 > $(B)/det/cc2.txt && cmp $(B)/det/O0.txt $(B)/det/cc2.txt && \
	  echo "determinism: $(CC) -O0, $(CC) -O2 and $(DET_CC2) -O2 give identical JSON"; \
	else echo "determinism: $(CC) -O0 and -O2 give identical JSON"; fi

# `make fuzz`: libFuzzer harnesses tests/fuzz/fuzz_*.c (clang; on Debian the
# runtime is in libclang-rt-14-dev). `make fuzz-smoke`: each for FUZZ_SECONDS
# from its seed corpus tests/fuzz/corpus/<name>/ (new units go to
# $(B)/fuzz/work-<name>); a crash leaves crash-* in $(B)/fuzz and fails.
FUZZ_CC ?= clang
FUZZ_SECONDS ?= 15
FUZZFLAGS = -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
  -fsanitize-ignorelist=tests/fuzz/ubsan-ignore.txt $(DEFS) -I. -isystem $(STB_INCLUDE)
FUZZERS = extract decode json obj
FUZZ_BINS = $(patsubst %,$(B)/fuzz/fuzz_%,$(FUZZERS))
$(B)/fuzz/fuzz_%: tests/fuzz/fuzz_%.c tests/fuzz/fuzz_common.h panelcut.c panelcut.h $(TEST_DEPS) $(wildcard examples/*.h)
	@mkdir -p $(B)/fuzz
	$(FUZZ_CC) $(FUZZFLAGS) $< panelcut.c -lm -o $@
fuzz: check-stb $(FUZZ_BINS)
fuzz-smoke: fuzz
	@rm -f $(B)/fuzz/crash-* $(B)/fuzz/leak-* $(B)/fuzz/timeout-*
	@set -e; for f in $(FUZZERS); do \
	  mkdir -p $(B)/fuzz/work-$$f; \
	  echo "== fuzz_$$f for $(FUZZ_SECONDS) s"; \
	  ( cd $(B)/fuzz && ./fuzz_$$f -max_total_time=$(FUZZ_SECONDS) -timeout=20 -rss_limit_mb=2048 \
	      -print_final_stats=1 work-$$f $(CURDIR)/tests/fuzz/corpus/$$f 2>&1 | \
	      grep -E '^(stat::number_of_executed_units|stat::new_units_added|==[0-9]+==ERROR|SUMMARY)|crash-|timeout-|leak-' ) || true; \
	  if ls $(B)/fuzz/crash-* $(B)/fuzz/leak-* $(B)/fuzz/timeout-* >/dev/null 2>&1; then \
	    echo "fuzz-smoke: fuzz_$$f found a crash/leak/timeout: $$(ls $(B)/fuzz/crash-* $(B)/fuzz/leak-* $(B)/fuzz/timeout-* 2>/dev/null)"; exit 1; fi; \
	done; echo "fuzz-smoke: $(FUZZERS): no crash"
