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
ifeq ($(FIXED),1)
# The extraction's geometry is not yet overflow-safe in Q16.16 (issue 6):
# its accuracy tests run in the float build only.
TEST_SRC := $(filter-out tests/test_extract.c,$(TEST_SRC))
endif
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
