# panelcut - build, test, bench.  `make` builds build/libpanelcut.a and the
# examples; `make test` runs the suite (plain and under ASan+UBSan);
# `make test FIXED=1` does the same with PANELCUT_FIXED.
CC      ?= cc
STB_INCLUDE ?= /usr/include/stb
OPT     ?= -O3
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
TEST_DEPS = $(wildcard tests/*.h tests/fuzz/*.h tests/fuzz/*.c examples/*.h)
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
# the tool runs clicks and whole-sheet panels on threads (pc_parallel)
$(B)/panelcut: LDLIBS += -pthread

$(B)/tests/%: tests/%.c panelcut.c panelcut.h $(TEST_DEPS)
	@mkdir -p $(B)/tests
	$(CC) $(APPFLAGS) $< panelcut.c $(LDLIBS) -o $@

$(B)/tests-san/%: tests/%.c panelcut.c panelcut.h $(TEST_DEPS)
	@mkdir -p $(B)/tests-san
	$(CC) -std=c99 -Wall -Wextra $(DEFS) $(SANFLAGS) -I. -isystem $(STB_INCLUDE) $< panelcut.c $(LDLIBS) -o $@

# The box Gaussian has x86 kernels (panelcut.c: SSE2, which every x86-64
# build has, or AVX2 when the compiler targets it; not with PANELCUT_NO_SIMD)
# beside the portable code that other targets run. The suite's own builds
# run the SSE2 ones; on an x86 host with AVX2 it adds tests/test_gauss_box.c
# (the box path against a brute-force reference) built with -mavx2 twice:
# the AVX2 path, and with -DPANELCUT_NO_SIMD the portable one (panelcut.c
# compiled with the library's warning flags both times).
AVX2_OK := $(shell grep -qw avx2 /proc/cpuinfo 2>/dev/null && \
             $(CC) -mavx2 -dM -E -x c /dev/null 2>/dev/null | grep -q __AVX2__ && echo y)
ifeq ($(AVX2_OK),y)
SIMD_TESTS = $(B)/tests-avx2/test_gauss_box $(B)/tests-avx2-nosimd/test_gauss_box
endif
$(B)/tests-avx2/%: tests/%.c panelcut.c panelcut.h $(TEST_DEPS)
	@mkdir -p $(B)/tests-avx2
	$(CC) $(LIBFLAGS) -mavx2 -c panelcut.c -o $@.o
	$(CC) $(APPFLAGS) -mavx2 $< $@.o $(LDLIBS) -o $@
$(B)/tests-avx2-nosimd/%: tests/%.c panelcut.c panelcut.h $(TEST_DEPS)
	@mkdir -p $(B)/tests-avx2-nosimd
	$(CC) $(LIBFLAGS) -mavx2 -DPANELCUT_NO_SIMD -c panelcut.c -o $@.o
	$(CC) $(APPFLAGS) -mavx2 -DPANELCUT_NO_SIMD $< $@.o $(LDLIBS) -o $@

# The whole suite runs twice: optimised, then under ASan+UBSan.
# The tool's end-to-end tests (tests/test_cli.sh on $(B)/panelcut) join the
# suite once the extraction is in panelcut.c (the tool links only then).
ifneq ($(shell grep -c 'pc_extract_panel.const pc_image' panelcut.c),0)
CLI_BIN  = $(B)/panelcut
CLI_TEST = tests/test_cli.sh
endif

test: check-stb $(TESTS) $(SIMD_TESTS) $(TESTS_SAN) $(CLI_BIN)
	@PANELCUT_BIN=$(CLI_BIN) sh tests/run.sh $(TESTS) $(SIMD_TESTS) $(TESTS_SAN) $(CLI_TEST)

test-plain: check-stb $(TESTS) $(SIMD_TESTS) $(CLI_BIN)
	@PANELCUT_BIN=$(CLI_BIN) sh tests/run.sh $(TESTS) $(SIMD_TESTS) $(CLI_TEST)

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

# `make bench-opencv` (issue 8): bench/bench_opencv.cpp times panelcut's
# kernels side by side with OpenCV's in one process (Debian's libopencv-dev
# 4.6; installed here when pkg-config does not find opencv4; never needed by
# the library, the examples or the tests). panelcut.c is compiled as C, the
# bench as C++; both sides run with glibc.malloc.hugetlb=1 (malloc on
# transparent huge pages: first touch of fresh memory is cheap).
# BENCH_OPENCV_ARGS = [largest size 0..2 (1000x1400, 3500x5000, 7000x10000)] [runs].
# Then bench/bench_wholejob.cpp: the whole job on a 300-dpi and a 150-dpi
# sheet (decode + every panel) against OpenCV's decode + gradient + sigma-8
# Gaussian + Canny of the same sheet.
BENCH_OPENCV_OPT  ?= -O3 -march=x86-64-v3
BENCH_OPENCV_ARGS ?=
BENCH_OPENCV_DIR   = build/bench-opencv
.PHONY: bench-opencv
bench-opencv:
	@pkg-config --exists opencv4 2>/dev/null || { \
	  SUDO=$$( [ "$$(id -u)" -eq 0 ] || echo sudo ); \
	  echo "bench-opencv: opencv4 not found by pkg-config: $$SUDO apt-get install -y pkg-config libopencv-dev"; \
	  $$SUDO apt-get install -y pkg-config libopencv-dev || \
	  { $$SUDO apt-get update && $$SUDO apt-get install -y pkg-config libopencv-dev; }; }
	@mkdir -p $(BENCH_OPENCV_DIR)
	$(CC) -std=c99 $(BENCH_OPENCV_OPT) -c panelcut.c -o $(BENCH_OPENCV_DIR)/panelcut.o
	$(CXX) -std=c++17 $(BENCH_OPENCV_OPT) -I. $$(pkg-config --cflags opencv4) bench/bench_opencv.cpp \
	  $(BENCH_OPENCV_DIR)/panelcut.o $$(pkg-config --libs opencv4) -lm -o $(BENCH_OPENCV_DIR)/bench_opencv
	GLIBC_TUNABLES=glibc.malloc.hugetlb=1 $(BENCH_OPENCV_DIR)/bench_opencv $(BENCH_OPENCV_ARGS)
	$(CXX) -std=c++17 $(BENCH_OPENCV_OPT) -I. -isystem /usr/include/stb $$(pkg-config --cflags opencv4) bench/bench_wholejob.cpp \
	  $(BENCH_OPENCV_DIR)/panelcut.o $$(pkg-config --libs opencv4) -lm -o $(BENCH_OPENCV_DIR)/bench_wholejob
	GLIBC_TUNABLES=glibc.malloc.hugetlb=1 $(BENCH_OPENCV_DIR)/bench_wholejob 5 \
	  fixtures/patterns-dev/brian-m36-hires1.png fixtures/patterns-dev/charlie-m36-multi1.png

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

# `make stress-eval [STRESS_N=40]`: a robustness sweep, not a test: STRESS_N
# generated sheets with every generator parameter drawn at random
# (gen_fixtures --stress, into build/stress/), scored by eval.
STRESS_N ?= 40
.PHONY: stress-eval
stress-eval: check-stb $(B)/eval
	@mkdir -p $(B)/stress
	$(CC) $(APPFLAGS) tests/gen_fixtures.c $(LDLIBS) -o $(B)/gen_fixtures
	$(B)/gen_fixtures --stress $(STRESS_N) $(B)/stress
	$(B)/eval $$(for f in $(B)/stress/stress-*.json; do printf -- '--sheet %s ' $$f; done)

$(B)/eval: tests/eval.c tests/pct_eval.h tests/pct_json.h tests/pct_pool.h $(B)/libpanelcut.a
	$(CC) $(APPFLAGS) tests/eval.c $(B)/libpanelcut.a $(LDLIBS) -pthread -o $@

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
# any error or definite/indirect leak fails (tests/valgrind.sh). VG_JOBS
# programs at a time (2: this machine's cores), the longest first.
VG_JOBS ?= 2
VG_FIRST = $(patsubst %,$(B)/tests-vg/%,test_alloc_fail test_adversarial test_transform)
TESTS_VG = $(patsubst tests/%.c,$(B)/tests-vg/%,$(TEST_SRC))
$(B)/tests-vg/%: tests/%.c panelcut.c panelcut.h $(TEST_DEPS)
	@mkdir -p $(B)/tests-vg
	$(CC) -std=c99 -Wall -Wextra $(DEFS) -O1 -g -I. -isystem $(STB_INCLUDE) $< panelcut.c $(LDLIBS) -o $@
valgrind: check-stb $(TESTS_VG)
	@PCT_JOBS=$(VG_JOBS) sh tests/valgrind.sh $(filter $(TESTS_VG),$(VG_FIRST)) $(filter-out $(VG_FIRST),$(TESTS_VG))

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
# $(B)/fuzz/work-<name>, the log to $(B)/fuzz/smoke-<name>.log); a crash,
# leak, timeout or out-of-memory leaves crash-*/leak-*/timeout-*/oom-* in
# $(B)/fuzz and fails, and so does a harness that executed no input.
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
FUZZ_ART = $(B)/fuzz/crash-* $(B)/fuzz/leak-* $(B)/fuzz/timeout-* $(B)/fuzz/oom-*
fuzz-smoke: fuzz
	@rm -f $(FUZZ_ART)
	@set -e; for f in $(FUZZERS); do \
	  mkdir -p $(B)/fuzz/work-$$f; \
	  echo "== fuzz_$$f for $(FUZZ_SECONDS) s"; \
	  ( cd $(B)/fuzz && ./fuzz_$$f -max_total_time=$(FUZZ_SECONDS) -timeout=20 -rss_limit_mb=2048 \
	      -print_final_stats=1 work-$$f $(CURDIR)/tests/fuzz/corpus/$$f > smoke-$$f.log 2>&1 ) || true; \
	  grep -E '^(stat::number_of_executed_units|stat::new_units_added|==[0-9]+==ERROR|SUMMARY)|crash-|timeout-|leak-|oom-' \
	    $(B)/fuzz/smoke-$$f.log || true; \
	  if [ -n "$$(ls $(FUZZ_ART) 2>/dev/null)" ]; then \
	    echo "fuzz-smoke: fuzz_$$f found a crash/leak/timeout/oom: $$(ls $(FUZZ_ART) 2>/dev/null)"; exit 1; fi; \
	  grep -Eq '^stat::number_of_executed_units: *[1-9]' $(B)/fuzz/smoke-$$f.log || \
	    { echo "fuzz-smoke: fuzz_$$f executed no input (see $(B)/fuzz/smoke-$$f.log)"; exit 1; }; \
	done; echo "fuzz-smoke: $(FUZZERS): no crash"

# ---- fixed point on ARM (issue 6; tests/fixed_*.{sh,awk,c}) ----------------
# `make check-fixed`: panelcut.c with PANELCUT_FIXED (1) for armel (soft-float
# ARM, -O2 and -O0): no soft-float helper or libm symbol; (2) for a Cortex-M0
# (-Os): the same check, code/data size, largest frame, no VLA (-Wvla) or
# dynamic frame, no recursion, deepest stack of each public call; (3) the test
# suite of `make test FIXED=1` (same TEST_SRC) built for armel and run under
# qemu-arm. `make fixed-agree`: fixed vs float outlines on every fixture
# sheet. `make fixed-determinism`: the fixed build's JSON on x86-64 and under
# qemu-arm, byte for byte. Packages: gcc-arm-linux-gnueabi
# libc6-dev-armel-cross gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-user.
ARM_CC   ?= arm-linux-gnueabi-gcc
ARM_NM   ?= arm-linux-gnueabi-nm
ARM_SYSROOT ?= /usr/arm-linux-gnueabi
M0_CC    ?= arm-none-eabi-gcc
M0_NM    ?= arm-none-eabi-nm
M0_SIZE  ?= arm-none-eabi-size
QEMU_ARM ?= qemu-arm
QEMU_RUN  = $(QEMU_ARM) -L $(ARM_SYSROOT)
M0_FLAGS  = -mcpu=cortex-m0 -mthumb -Os -ffunction-sections -fdata-sections -fstack-usage -fcallgraph-info=su
# arm-none-eabi's short enums and -Os give warnings the host build does not
# (type-limits on enum range checks, maybe-uninitialized): shown, not fatal;
# a VLA is an error.
M0_WARN   = $(filter-out -Werror,$(WARN)) -Wvla -Werror=vla
FX        = build/fixed
ARM_TESTS = $(patsubst tests/%.c,$(FX)/armel/tests/%,$(TEST_SRC))
AGREE_SHEETS ?= $(wildcard fixtures/gen-*.json) $(filter-out %/resize.json,$(wildcard fixtures/patterns-dev/*.json))
DETERMINISM_SHEETS ?= fixtures/gen-line-block.json fixtures/gen-fill-mat.json fixtures/gen-multi.json

.PHONY: check-fixed check-fixed-tools check-fixed-armel check-fixed-m0 check-fixed-source test-armel fixed-agree fixed-determinism

check-fixed-tools:
	@for t in $(ARM_CC) $(ARM_NM) $(M0_CC) $(M0_NM) $(M0_SIZE) $(QEMU_ARM); do command -v $$t >/dev/null 2>&1 || \
	 { echo "check-fixed: $$t not found: apt-get install gcc-arm-linux-gnueabi libc6-dev-armel-cross gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-user"; exit 1; }; done

# The static proof (steps 0-2: source scan, armel and Cortex-M0 symbols,
# M0 size/stack): a minute. `make check-fixed` (what .ci/run runs) adds
# step 3, the emulated test suite (test-armel).
check-fixed-static: check-fixed-tools
	@rc=0; \
	$(MAKE) --no-print-directory check-fixed-source || rc=1; \
	$(MAKE) --no-print-directory check-fixed-armel || rc=1; \
	$(MAKE) --no-print-directory check-fixed-m0 || rc=1; \
	if [ $$rc -eq 0 ]; then echo "check-fixed-static: ok"; else echo "check-fixed-static: FAILED (see above)"; fi; exit $$rc

# Every step runs; the target fails at the end if any did.
check-fixed: check-fixed-tools
	@rc=0; \
	echo "== check-fixed 0/5: no floating type, literal or math call in the preprocessed PANELCUT_FIXED panelcut.c"; \
	$(MAKE) --no-print-directory check-fixed-source || rc=1; \
	echo "== check-fixed 1/5: armel (soft-float ARM) symbols"; \
	$(MAKE) --no-print-directory check-fixed-armel || rc=1; \
	echo "== check-fixed 2/5: Cortex-M0"; \
	$(MAKE) --no-print-directory check-fixed-m0 || rc=1; \
	echo "== check-fixed 3/5: the FIXED=1 test suite on armel under $(QEMU_ARM)"; \
	$(MAKE) --no-print-directory FIXED=1 test-armel || rc=1; \
	echo "== check-fixed 4/5: fixed vs float outlines on every fixture sheet (0.25 px mean, 1 px max, same darts)"; \
	$(MAKE) --no-print-directory fixed-agree || rc=1; \
	echo "== check-fixed 5/5: fixed build's JSON byte-identical on x86-64 and armel"; \
	$(MAKE) --no-print-directory fixed-determinism || rc=1; \
	if [ $$rc -eq 0 ]; then echo "check-fixed: ok"; else echo "check-fixed: FAILED (see above)"; fi; exit $$rc

check-fixed-source:
	@mkdir -p $(FX)
	@$(CC) -std=c99 -DPANELCUT_FIXED -E panelcut.c > $(FX)/panelcut.i
	@awk -f tests/fixed_source.awk $(FX)/panelcut.i

$(FX)/armel/panelcut.o: panelcut.c panelcut.h
	@mkdir -p $(FX)/armel
	$(ARM_CC) $(WARN) -DPANELCUT_FIXED -O2 -c panelcut.c -o $@
$(FX)/armel/panelcut-O0.o: panelcut.c panelcut.h
	@mkdir -p $(FX)/armel
	$(ARM_CC) $(WARN) -DPANELCUT_FIXED -O0 -c panelcut.c -o $@

check-fixed-armel: $(FX)/armel/panelcut.o $(FX)/armel/panelcut-O0.o
	@sh tests/fixed_symbols.sh $(ARM_NM) $(FX)/armel/panelcut.o $(ARM_SYSROOT)/lib/libm.so.6 $(ARM_SYSROOT)/lib/libm.a
	@sh tests/fixed_symbols.sh $(ARM_NM) $(FX)/armel/panelcut-O0.o $(ARM_SYSROOT)/lib/libm.so.6 $(ARM_SYSROOT)/lib/libm.a

$(FX)/m0/panelcut.o: panelcut.c panelcut.h
	@mkdir -p $(FX)/m0
	$(M0_CC) $(M0_WARN) -DPANELCUT_FIXED $(M0_FLAGS) -c panelcut.c -o $@

check-fixed-m0: $(FX)/m0/panelcut.o
	@sh tests/fixed_symbols.sh $(M0_NM) $(FX)/m0/panelcut.o $$($(M0_CC) -mcpu=cortex-m0 -mthumb -print-file-name=libm.a)
	@$(M0_SIZE) $(FX)/m0/panelcut.o
	@echo "largest stack frames ($(FX)/m0/panelcut.su):"; sort -t'	' -k2,2n $(FX)/m0/panelcut.su | tail -5 | sed 's/^/  /'
	@if grep -v '	static$$' $(FX)/m0/panelcut.su; then echo "FAIL frames above are dynamic or bounded (VLA/alloca)"; exit 1; fi
	@echo "ok   every frame is static (no VLA or alloca; -Werror=vla)"
	@awk -v roots="$$($(M0_NM) -g --defined-only $(FX)/m0/panelcut.o | awk '$$2 == "T" {print $$3}' | tr '\n' ' ')" \
	  -f tests/fixed_stack.awk $(FX)/m0/panelcut.ci > $(FX)/m0/stack.txt; rc=$$?; \
	  grep -v '^stack ' $(FX)/m0/stack.txt; sort -k2,2n $(FX)/m0/stack.txt | grep '^stack ' | tail -3 | sed 's/^/  /'; \
	  echo "  (every public call: $(FX)/m0/stack.txt)"; exit $$rc

# The library in the armel test programs is the fixed build for armel
# (soft-float ABI, the default -march, no floating point:
# $(FX)/armel/tests/panelcut.o, the same flags as the library of `make test
# FIXED=1`; its symbols are checked like step 1's). The tests' own double
# maths is compiled for VFP (ARM_TEST_FP: the same armel calling convention,
# -mfloat-abi=softfp, with VFP instructions, which qemu-arm runs natively
# fast instead of emulating soft-float helpers: about 40x on a double loop).
ARM_TEST_FP ?= -march=armv7-a -mfloat-abi=softfp -mfpu=vfpv3-d16
# readdir of a 32-bit guest fails (EOVERFLOW) on the host's 64-bit directory
# offsets under qemu-arm: the tests that list fixtures/ and the fuzz corpora
# (test_eval_metrics, test_regress) found nothing. 64-bit offsets in the tests.
ARM_TEST_DEFS = -D_FILE_OFFSET_BITS=64
$(FX)/armel/tests/panelcut.o: panelcut.c panelcut.h
	@mkdir -p $(FX)/armel/tests
	$(ARM_CC) $(filter-out -DPANELCUT_FIXED,$(APPFLAGS)) -DPANELCUT_FIXED -c panelcut.c -o $@
$(FX)/armel/tests/%: tests/%.c $(FX)/armel/tests/panelcut.o panelcut.h $(TEST_DEPS)
	@mkdir -p $(FX)/armel/tests
	$(ARM_CC) $(filter-out -DPANELCUT_FIXED,$(APPFLAGS)) -DPANELCUT_FIXED $(ARM_TEST_DEFS) $(ARM_TEST_FP) -static $< $(FX)/armel/tests/panelcut.o -lm -o $@

# Each armel test runs through a small wrapper (qemu-arm -L SYSROOT BIN), so
# tests/run.sh counts it like any other, ARMEL_JOBS at a time (2: this
# machine's cores), the longest first. Emulation is about 5x slower than
# the host for the library (measured), so the per-call time bound of
# test_adversarial.c (PCT_CALL_BOUND_S, 30 s natively) is raised for it.
ARMEL_CALL_BOUND_S ?= 300
ARMEL_JOBS ?= 2
ARMEL_FIRST = $(patsubst %,$(FX)/armel/run/%,test_alloc_fail test_adversarial test_bezier)
ARMEL_RUN = $(patsubst $(FX)/armel/tests/%,$(FX)/armel/run/%,$(ARM_TESTS))
test-armel: check-stb $(ARM_TESTS) $(FX)/armel/tests/panelcut.o
	@test "$(FIXED)" = 1 || { echo "test-armel: use make FIXED=1 test-armel (or make check-fixed)"; exit 1; }
	@sh tests/fixed_symbols.sh $(ARM_NM) $(FX)/armel/tests/panelcut.o $(ARM_SYSROOT)/lib/libm.so.6 $(ARM_SYSROOT)/lib/libm.a
	@mkdir -p $(FX)/armel/run
	@for t in $(ARM_TESTS); do w=$(FX)/armel/run/$${t##*/}; \
	  printf '#!/bin/sh\n: "$${PCT_CALL_BOUND_S:=%s}"; export PCT_CALL_BOUND_S\nexec %s %s "$$@"\n' \
	    '$(ARMEL_CALL_BOUND_S)' '$(QEMU_RUN)' "$$t" > $$w; chmod +x $$w; done
	@PCT_JOBS=$(ARMEL_JOBS) sh tests/run.sh $(filter $(ARMEL_RUN),$(ARMEL_FIRST)) $(filter-out $(ARMEL_FIRST),$(ARMEL_RUN))

# ---- fixed vs float agreement, and determinism across x86-64 / armel -------
build/agree/tool-float: tests/fixed_agree_tool.c panelcut.c panelcut.h $(TEST_DEPS)
	@mkdir -p build/agree
	$(CC) $(APPFLAGS) -UPANELCUT_FIXED $< panelcut.c $(LDLIBS) -o $@
build/agree/tool-fixed: tests/fixed_agree_tool.c panelcut.c panelcut.h $(TEST_DEPS)
	@mkdir -p build/agree
	$(CC) $(APPFLAGS) -DPANELCUT_FIXED $< panelcut.c $(LDLIBS) -o $@
build/agree/tool-fixed-armel: tests/fixed_agree_tool.c panelcut.c panelcut.h $(TEST_DEPS)
	@mkdir -p build/agree
	$(ARM_CC) $(APPFLAGS) -DPANELCUT_FIXED -static $< panelcut.c -lm -o $@
build/agree/cmp: tests/fixed_agree_cmp.c tests/pct_eval.h tests/pct_json.h
	@mkdir -p build/agree
	$(CC) $(APPFLAGS) $< $(LDLIBS) -o $@

fixed-agree: check-stb build/agree/tool-float build/agree/tool-fixed build/agree/cmp
	build/agree/tool-float --quiet -o build/agree/float.txt $(AGREE_SHEETS)
	build/agree/tool-fixed --quiet -o build/agree/fixed.txt $(AGREE_SHEETS)
	build/agree/cmp build/agree/float.txt build/agree/fixed.txt

fixed-determinism: check-stb check-fixed-tools build/agree/tool-fixed build/agree/tool-fixed-armel
	@rm -rf build/agree/json-x86 build/agree/json-armel; mkdir -p build/agree/json-x86 build/agree/json-armel
	build/agree/tool-fixed --quiet --json build/agree/json-x86 -o build/agree/det-x86.txt $(DETERMINISM_SHEETS)
	$(QEMU_RUN) build/agree/tool-fixed-armel --quiet --json build/agree/json-armel -o build/agree/det-armel.txt $(DETERMINISM_SHEETS)
	@rc=0; for s in $(DETERMINISM_SHEETS); do n=$$(basename $$s .json); \
	  if cmp build/agree/json-x86/$$n.json build/agree/json-armel/$$n.json; then \
	    echo "ok   $$n.json identical on x86-64 and armel ($$(wc -c < build/agree/json-x86/$$n.json) bytes, $$(grep -o '"id"' build/agree/json-x86/$$n.json | wc -l) panels)"; \
	  else echo "FAIL $$n.json differs between x86-64 and armel"; rc=1; fi; done; \
	  sed '/^panel /s/ [^ ]* [^ ]*$$//' build/agree/det-x86.txt > build/agree/det-x86.cmp; \
	  sed '/^panel /s/ [^ ]* [^ ]*$$//' build/agree/det-armel.txt > build/agree/det-armel.cmp; \
	  if cmp build/agree/det-x86.cmp build/agree/det-armel.cmp; then echo "ok   the sampled outlines (0.5 px) are identical too"; \
	  else echo "FAIL the sampled outlines differ between x86-64 and armel"; rc=1; fi; exit $$rc
