#!/bin/sh
# test_cli.sh - end-to-end tests of the panelcut tool: exit codes and messages
# of every error path, and each output format written from the demo sheet.
# Prints "ok NAME" / "FAIL NAME" and "RESULT passed failed" like the C tests
# (tests/run.sh sums it). The binary: $PANELCUT_BIN, default build/panelcut.
BIN=${PANELCUT_BIN:-build/panelcut}
SHEET=fixtures/demo-sheet.png
# the demo sheet's three panels (fixtures/demo-sheet.json "click")
C1=36.67,440.88 C2=388.55,70.38 C3=684.71,272.47
TMP=${TMPDIR:-/tmp}/panelcut-cli-$$
mkdir -p "$TMP" || exit 1
trap 'rm -rf "$TMP"' EXIT
passed=0 failed=0

if [ ! -x "$BIN" ]; then
  echo "FAIL $BIN is not built"
  echo "RESULT 0 1"
  exit 1
fi

# run NAME WANT_RC [grep pattern for stderr or ''] -- ARGS...
run() {
  name=$1 want=$2 pat=$3; shift 4
  "$BIN" "$@" >"$TMP/out" 2>"$TMP/err"; rc=$?
  if [ "$rc" -ne "$want" ]; then
    echo "    exit $rc, want $want: $BIN $*"; sed 's/^/    stderr: /' "$TMP/err" | head -3
    echo "FAIL $name"; failed=$((failed + 1)); return 1
  fi
  if [ -n "$pat" ] && ! grep -q -- "$pat" "$TMP/err"; then
    echo "    stderr lacks \"$pat\":"; sed 's/^/    stderr: /' "$TMP/err" | head -3
    echo "FAIL $name"; failed=$((failed + 1)); return 1
  fi
  if [ "$rc" -ne 0 ] && [ "$(wc -l <"$TMP/err")" -lt 1 ]; then
    echo "    no message"; echo "FAIL $name"; failed=$((failed + 1)); return 1
  fi
  echo "ok   $name"; passed=$((passed + 1)); return 0
}

check() { # NAME CONDITION-COMMAND...
  name=$1; shift
  if "$@"; then echo "ok   $name"; passed=$((passed + 1));
  else echo "FAIL $name"; failed=$((failed + 1)); fi
}

run help_exits_0            0 '' -- --help
check help_names_extract    grep -q extract "$TMP/out"
run version_exits_0         0 '' -- --version
check version_is_0_1_0      grep -q '^panelcut 0.1.0$' "$TMP/out"
run extract_help_exits_0    0 '' -- extract --help
check extract_help_lists_at grep -q -- '--at X,Y' "$TMP/out"
run no_command_is_usage     2 '' --
run unknown_command         2 'unknown command' -- frobnicate
run missing_image           2 'missing IMAGE' -- extract
run missing_click           2 'missing --at' -- extract "$SHEET"
run at_without_value        2 'missing value' -- extract "$SHEET" --at
run at_not_numeric          2 '--at wants X,Y' -- extract "$SHEET" --at 10,abc
run at_one_number           2 '--at wants X,Y' -- extract "$SHEET" --at 10
run at_nan                  2 '--at wants X,Y' -- extract "$SHEET" --at nan,3
run unknown_option          2 'unknown option' -- extract "$SHEET" --at "$C1" --frob
run dpi_and_px_per_mm       2 'not both' -- extract "$SHEET" --at "$C1" --dpi 300 --px-per-mm 2
run bad_dpi                 2 '--dpi' -- extract "$SHEET" --at "$C1" --dpi -3
run bad_edge                2 '--edge' -- extract "$SHEET" --at "$C1" --edge round
run bad_err_max             2 '--err-max' -- extract "$SHEET" --at "$C1" --err-max 0
run unknown_format          2 'output format' -- extract "$SHEET" --at "$C1" -o "$TMP/x.doc"
run missing_file            1 'nope.png: cannot read image' -- extract "$TMP/nope.png" --at "$C1"
printf 'this is not an image\n' >"$TMP/bad.png"
run unreadable_image        1 'bad.png: cannot read image' -- extract "$TMP/bad.png" --at "$C1"
run click_outside           1 'click 1 (-40,10): point outside the image' -- extract "$SHEET" --at -40,10
run click_on_blank_paper    1 'click 2 (800,500)' -- extract "$SHEET" --at "$C1" --at 800,500 -o "$TMP/blank.json"
check blank_writes_nothing  test ! -e "$TMP/blank.json"
run unwritable_output       1 'cannot\|No such file' -- extract "$SHEET" --at "$C1" -o "$TMP/no/such/dir/x.json"

run json_to_stdout          0 '' -- extract "$SHEET" --at "$C1" --at "$C2" --at "$C3" --px-per-mm 2 -q
check json_has_version      grep -q '"panelcut": "0.1.0"' "$TMP/out"
check json_has_3_panels     test "$(grep -o '"id": [0-9]*' "$TMP/out" | wc -l)" -eq 3
check json_px_per_mm        grep -q '"px_per_mm": 2.000000' "$TMP/out"
check json_segments         grep -q '"segments": \[\[' "$TMP/out"
check json_outline          grep -q '"outline": \[\[' "$TMP/out"
check json_darts_area       grep -q '"area_px": [0-9.]*, "perimeter_px": [0-9.]*}' "$TMP/out"
run json_file               0 '' -- extract "$SHEET" --at "$C1" -o "$TMP/a.json"
check json_file_written     grep -q '"width": 942, "height": 584' "$TMP/a.json"
check json_quiet_stdout_empty test ! -s "$TMP/out"
run svg_file                0 '' -- extract "$SHEET" --at "$C1" --at "$C2" -o "$TMP/a.svg"
check svg_two_paths         test "$(grep -c '<path id="panel-[0-9]*" ' "$TMP/a.svg")" -eq 2
check svg_ends              grep -q '</svg>' "$TMP/a.svg"
if command -v rsvg-convert >/dev/null 2>&1; then
  check svg_renders_in_rsvg rsvg-convert -o "$TMP/a.svg.png" "$TMP/a.svg"
  check svg_render_is_png   test "$(head -c 4 "$TMP/a.svg.png" | od -An -c | tr -d ' ')" = '211PNG'
  run svg_mm_file           0 '' -- extract "$SHEET" --at "$C2" --px-per-mm 2 -o "$TMP/mm.svg"
  check svg_mm_size         grep -q 'width="471.000mm" height="292.000mm"' "$TMP/mm.svg"
  check svg_mm_renders      rsvg-convert -o "$TMP/mm.svg.png" "$TMP/mm.svg"
else
  echo "    rsvg-convert not installed (Debian librsvg2-bin): SVG rendering not checked"
fi
run png_file                0 '' -- extract "$SHEET" --at "$C1" --at "$C3" -o "$TMP/a.png"
check png_magic             test "$(head -c 4 "$TMP/a.png" | od -An -c | tr -d ' ')" = '211PNG'
run no_darts_option         0 '' -- extract "$SHEET" --at "$C1" --no-darts --edge line --err-max 0.75 --dpi 50.8
check no_darts_empty        grep -q '"darts": \[\]' "$TMP/out"

echo "RESULT $passed $failed"
[ "$failed" -eq 0 ]
