#!/bin/sh
# test_cli.sh - end-to-end tests of the panelcut tool: exit codes and messages
# of every error path, and each output format written from the demo sheet and
# read back: JSON by the tool's own reader (`resize` with an identity tape),
# SVG by rsvg-convert, DXF by ezdxf (tests/test_dxf.py) and LibreCAD's
# dxf2pdf, each when installed (skipped with a note otherwise).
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

# img_field FILE NAME: the value of "image"'s field NAME in panelcut JSON
img_field() { sed -n '2s/.*"'"$2"'": \(\[[^]]*\]\|"[^"]*"\|[^,}]*\).*/\1/p' "$1"; }
# png_info FILE: "W H COLOUR_TYPE PX_PER_M_X PX_PER_M_Y UNIT" (pHYs "- - -" if none)
png_info() {
  python3 -c '
import struct, sys
d = open(sys.argv[1], "rb").read(); i = 8; w = h = ct = None; ph = ("-", "-", "-")
while i + 8 <= len(d):
    n, t = struct.unpack(">I4s", d[i:i + 8])
    if t == b"IHDR": w, h = struct.unpack(">II", d[i + 8:i + 16]); ct = d[i + 17]
    if t == b"pHYs": ph = struct.unpack(">IIB", d[i + 8:i + 17])
    i += 12 + n
print(w, h, ct, *ph)' "$1"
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
run help_lists_commands     0 '' -- --help
check help_names_resize_body sh -c "grep -q resize '$TMP/out' && grep -q body '$TMP/out'"
run missing_file            1 'nope.png: cannot read image' -- extract "$TMP/nope.png" --at "$C1"
printf 'this is not an image\n' >"$TMP/bad.png"
run unreadable_image        1 'bad.png: cannot read image' -- extract "$TMP/bad.png" --at "$C1"
run click_outside           1 'click 1 (-40,10): point outside the image' -- extract "$SHEET" --at -40,10
run click_on_blank_paper    1 'click 2 (800,500)' -- extract "$SHEET" --at "$C1" --at 800,500 -o "$TMP/blank.json"
check blank_writes_nothing  test ! -e "$TMP/blank.json"
# malformed images (issue 7): each ends with exit 1 and a one-line message
head -c 3000 "$SHEET" >"$TMP/trunc.png"
: >"$TMP/zero.png"
mkdir -p "$TMP/adir.png"
python3 -c '
import struct, sys, zlib
def chunk(t, d): return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
sys.stdout.buffer.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 100000, 100000, 8, 0, 0, 0, 0))
                        + chunk(b"IDAT", zlib.compress(b"\x00" * 100)) + chunk(b"IEND", b""))' >"$TMP/huge.png"
run truncated_png           1 'trunc.png: cannot read image' -- extract "$TMP/trunc.png" --at "$C1"
run zero_byte_file          1 'zero.png: cannot read image' -- extract "$TMP/zero.png" --at "$C1"
run directory_as_image      1 'adir.png: cannot read image' -- extract "$TMP/adir.png" --at "$C1"
run header_100000_square    1 'huge.png: cannot read image' -- extract "$TMP/huge.png" --at "$C1"
check malformed_one_line    test "$(wc -l <"$TMP/err")" -eq 1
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

# ---- DXF ------------------------------------------------------------------
run dxf_file                0 '' -- extract "$SHEET" --at "$C1" --at "$C2" --at "$C3" --px-per-mm 2 -q -o "$TMP/a.dxf"
run dxf_json_same_panels    0 '' -- extract "$SHEET" --at "$C1" --at "$C2" --at "$C3" --px-per-mm 2 -q -o "$TMP/a3.json"
check dxf_is_r12            grep -q AC1009 "$TMP/a.dxf"
check dxf_three_blocks      test "$(grep -c '^PANEL-[0-9]*.$' "$TMP/a.dxf")" -eq 9   # BLOCK 2 + 3, INSERT 2
check dxf_ends_eof          sh -c "tail -c 5 '$TMP/a.dxf' | grep -q EOF"
run dxf_px_file             0 '' -- extract "$SHEET" --at "$C2" -q -o "$TMP/px.dxf"
run dxf_px_json             0 '' -- extract "$SHEET" --at "$C2" -q -o "$TMP/px.json"
PY=
for p in python3 /usr/bin/python3; do
  if command -v "$p" >/dev/null 2>&1 && "$p" -c 'import ezdxf' >/dev/null 2>&1; then PY=$p; break; fi
done
# py_check NAME DXF JSON: tests/test_dxf.py's lines, its counts added to ours
py_check() {
  "$PY" tests/test_dxf.py "$2" "$3" >"$TMP/py.out" 2>&1
  sed "s/^\(ok  \|FAIL\) /\1 $1:/" "$TMP/py.out" | grep -v '^RESULT '
  res=$(grep '^RESULT ' "$TMP/py.out" | tail -1)
  if [ -z "$res" ]; then echo "FAIL $1: tests/test_dxf.py did not report"; failed=$((failed + 1)); return; fi
  passed=$((passed + $(echo "$res" | cut -d' ' -f2))); failed=$((failed + $(echo "$res" | cut -d' ' -f3)))
}
if [ -n "$PY" ]; then
  py_check ezdxf_mm "$TMP/a.dxf" "$TMP/a3.json"
  py_check ezdxf_px "$TMP/px.dxf" "$TMP/px.json"
else
  echo "    ezdxf not installed (Debian python3-ezdxf): DXF not read back"
fi
if command -v librecad >/dev/null 2>&1 && command -v timeout >/dev/null 2>&1; then
  # LibreCAD hangs on some broken files: a time limit; a drawing-free DXF
  # gives a ~1 kB PDF, the demo's panels tens of kB
  printf '  0\r\nSECTION\r\n  2\r\nENTITIES\r\n  0\r\nENDSEC\r\n  0\r\nEOF\r\n' >"$TMP/empty.dxf"
  (cd "$TMP" && QT_QPA_PLATFORM=offscreen timeout 60 librecad dxf2pdf -o empty.pdf empty.dxf >/dev/null 2>&1;
   QT_QPA_PLATFORM=offscreen timeout 60 librecad dxf2pdf -o a.pdf a.dxf >/dev/null 2>&1)
  check librecad_dxf2pdf    test "$(head -c 4 "$TMP/a.pdf" 2>/dev/null)" = '%PDF'
  check librecad_draws_panels test "$(wc -c <"$TMP/a.pdf" 2>/dev/null || echo 0)" -gt $((4 * $(wc -c <"$TMP/empty.pdf" 2>/dev/null || echo 100000)))
else
  echo "    librecad not installed (Debian librecad): dxf2pdf not tried"
fi

# ---- resize: JSON read back by the tool's own reader ------------------------
ID=0,0,100,0:0,0,100,0
run resize_identity         0 '' -- resize "$TMP/a3.json" --tape "$ID" -o "$TMP/r1.json"
check resize_keeps_segments sh -c "grep '\"segments\"' '$TMP/a3.json' >'$TMP/s0'; grep '\"segments\"' '$TMP/r1.json' >'$TMP/s1'; cmp -s '$TMP/s0' '$TMP/s1'"
check resize_keeps_darts    sh -c "grep '\"darts\"' '$TMP/a3.json' >'$TMP/d0'; grep '\"darts\"' '$TMP/r1.json' >'$TMP/d1'; cmp -s '$TMP/d0' '$TMP/d1'"
check resize_keeps_image    grep -q '"width": 942, "height": 584, "px_per_mm": 2.000000' "$TMP/r1.json"
run resize_identity_again   0 '' -- resize "$TMP/r1.json" --tape "$ID" -o "$TMP/r2.json"
check resize_round_trip_stable cmp -s "$TMP/r1.json" "$TMP/r2.json"
# the outline (resampled from the written, rounded segments) within 0.02 px
# (0.01 mm at 2 px/mm; both files round to 0.01 px)
# of the original outline's polyline: every point against the chords near
# the same place
check resize_outline_close  awk -v A="$TMP/a3.json" -v B="$TMP/r1.json" '
function load(f, X, Y, N,   l, k, n, t, m) {
  k = 0
  while ((getline l <f) > 0) if (l ~ /"outline"/) {
    k++; gsub(/[^-0-9.]+/, " ", l); n = split(l, t, " "); N[k] = n / 2
    for (m = 1; m <= n / 2; m++) { X[k, m] = t[2 * m - 1]; Y[k, m] = t[2 * m] } }
  return k }
BEGIN {
  ka = load(A, ax, ay, na); kb = load(B, bx, by, nb); if (ka != kb || ka < 1) exit 1
  for (k = 1; k <= ka; k++) { if (na[k] < 10) exit 1
    for (i = 1; i <= nb[k]; i++) { c = int(i * na[k] / nb[k]); best = 1e9
      for (j = c - 8; j <= c + 8; j++) {
        p = (j % na[k] + na[k]) % na[k] + 1; q = p % na[k] + 1
        dx = ax[k, q] - ax[k, p]; dy = ay[k, q] - ay[k, p]; l2 = dx * dx + dy * dy; t = 0
        if (l2 > 0) { t = ((bx[k, i] - ax[k, p]) * dx + (by[k, i] - ay[k, p]) * dy) / l2; t = t < 0 ? 0 : t > 1 ? 1 : t }
        ex = ax[k, p] + t * dx - bx[k, i]; ey = ay[k, p] + t * dy - by[k, i]; d = ex * ex + ey * ey
        if (d < best) best = d }
      if (best > 0.02 * 0.02) exit 1 } }
  exit 0 }'
run resize_stdout           0 '' -- resize "$TMP/a3.json" --tape "$ID"
check resize_stdout_json    grep -q '"panelcut": "0.1.0"' "$TMP/out"
# a tape twice as long at (10, 20): control points x' = 10 + 2x, y' = 20 + 2y
run resize_scale_tape       0 '' -- resize "$TMP/a.json" --tape 0,0,100,0:10,20,210,20 --size 2000,1200 --px-per-mm 4 -o "$TMP/s2.json"
check resize_scaled_coords  awk -v A="$TMP/a.json" -v B="$TMP/s2.json" 'BEGIN {
  while ((getline l <A) > 0) if (l ~ /"segments"/) { gsub(/[^-0-9.]+/, " ", l); a = a l }
  while ((getline l <B) > 0) if (l ~ /"segments"/) { gsub(/[^-0-9.]+/, " ", l); b = b l }
  na = split(a, x, " "); nb = split(b, y, " "); if (na != nb || na < 8) exit 1
  for (i = 1; i <= na; i++) { w = (i % 2 ? 10 : 20) + 2 * x[i]; d = w - y[i]; if (d > 0.03 || d < -0.03) exit 1 } exit 0 }'
check resize_target_image   grep -q '"width": 2000, "height": 1200, "px_per_mm": 4.000000' "$TMP/s2.json"
run resize_pairs_affine     0 'rms residual' -- resize "$TMP/a.json" --pairs "0,0:5,5;100,0:205,5;0,100:5,105" -o "$TMP/af.json"
run resize_pairs_projective 0 '' -- resize "$TMP/a.json" --pairs "0,0:0,0;900,0:900,10;900,580:890,570;0,580:0,580" --model projective -q -o "$TMP/pr.dxf"
run resize_warp             0 '' -- resize "$TMP/a3.json" --pairs "40,440:42,441;390,70:391,72;690,270:688,272" --model warp -q -o "$TMP/wp.svg"
check resize_warp_svg       test "$(grep -c '<path id="panel-[0-9]*" ' "$TMP/wp.svg")" -eq 3
run resize_reflection_noted 0 'reflection' -- resize "$TMP/a.json" --pairs "0,0:0,0;100,0:-100,0;0,100:0,100" -o "$TMP/mir.json"
if command -v rsvg-convert >/dev/null 2>&1; then
  check resize_svg_renders  rsvg-convert -o "$TMP/wp.svg.png" "$TMP/wp.svg"
fi
if [ -n "$PY" ]; then
  run resize_dxf            0 '' -- resize "$TMP/a3.json" --tape "$ID" -o "$TMP/r1.dxf"
  py_check ezdxf_resized "$TMP/r1.dxf" "$TMP/r1.json"
fi
# resize's error paths
run resize_help             0 '' -- resize --help
check resize_help_lists_tape grep -q -- '--tape' "$TMP/out"
run resize_missing_input    2 'missing PANELS.json' -- resize --tape "$ID"
run resize_no_transform     2 'give --tape or --pairs' -- resize "$TMP/a.json"
run resize_tape_and_pairs   2 'give --tape or --pairs' -- resize "$TMP/a.json" --tape "$ID" --pairs 0,0:0,0
run resize_bad_tape         2 '--tape wants' -- resize "$TMP/a.json" --tape 0,0,1:1,1,2,2
run resize_bad_tape_text    2 '--tape wants' -- resize "$TMP/a.json" --tape 0,0,1,x:0,0,1,0
run resize_zero_tape        1 '--tape: degenerate' -- resize "$TMP/a.json" --tape 5,5,5,5:0,0,1,0
run resize_bad_pairs        2 '--pairs wants' -- resize "$TMP/a.json" --pairs "0,0:1,1;"
run resize_bad_model        2 '--model wants' -- resize "$TMP/a.json" --pairs "0,0:0,0;1,0:1,0;0,1:0,1" --model spline
run resize_too_few_pairs    2 'needs at least 4 pairs' -- resize "$TMP/a.json" --pairs "0,0:0,0;1,0:1,0;0,1:0,1" --model projective
run resize_collinear_pairs  1 '--pairs: ' -- resize "$TMP/a.json" --pairs "0,0:0,0;1,0:1,0;2,0:2,0" --model affine
run resize_png_refused      2 'output format' -- resize "$TMP/a.json" --tape "$ID" -o "$TMP/x.png"
run resize_missing_file     1 'nope.json: cannot read' -- resize "$TMP/nope.json" --tape "$ID"
run resize_image_not_json   1 'not panelcut JSON: line' -- resize "$SHEET" --tape "$ID"
printf '{"panelcut": "0.1.0", "image": {"width": 10, "height": 10}, "panels": [{"segments": [[1, 2, 3]]}]}' >"$TMP/w1.json"
run resize_wrong_json       1 'panels\[0\].segments\[0\]: want 8 numbers' -- resize "$TMP/w1.json" --tape "$ID"
printf '{"image": {"width": 10, "height": 10}, "panels": []}' >"$TMP/w2.json"
run resize_json_not_panelcut 1 'no "panelcut" version' -- resize "$TMP/w2.json" --tape "$ID"
printf '{"panelcut": "0.1.0", "image": {"width": 10, "height": 10, "px_per_mm": null}, "panels": [' >"$TMP/w3.json"
run resize_truncated_json   1 'unexpected end of input' -- resize "$TMP/w3.json" --tape "$ID"
head -c 4000 "$TMP/a.json" >"$TMP/w4.json"
run resize_cut_json         1 'not panelcut JSON' -- resize "$TMP/w4.json" --tape "$ID"
awk 'BEGIN { for (i = 0; i < 5000; i++) printf "["; print "" }' >"$TMP/w5.json"
run resize_deep_json        1 'nested too deeply' -- resize "$TMP/w5.json" --tape "$ID"
printf '{"panelcut": "0.1.0", "image": {"width": 10, "height": 10}, "panels": [{"segments": [[0,0,1,0,2,0,3,0],[9,9,1,1,1,1,0,0]]}]}' >"$TMP/w6.json"
run resize_open_chain       1 'does not end where segment 1 starts' -- resize "$TMP/w6.json" --tape "$ID"
printf '{"panelcut": "0.1.0", "image": {"width": 10, "height": 10}, "panels": [{"segments": [[0,0,1,0,2,0,1e300,0]]}]}' >"$TMP/w7.json"
run resize_huge_number      1 'want 8 numbers within' -- resize "$TMP/w7.json" --tape "$ID"

# ---- body ------------------------------------------------------------------
BODY=fixtures/bodies/female_young_avg.obj
if [ -f "$BODY" ]; then
  run body_help             0 '' -- body --help
  run body_front_png        0 '' -- body "$BODY" --px-per-mm 0.5 -o "$TMP/front.png" --tape-at 1000 --fraction 0.25 --ease 10
  check body_png_magic      test "$(head -c 4 "$TMP/front.png" | od -An -c | tr -d ' ')" = '211PNG'
  check body_mapping_json   grep -q '"view": "front", "px_per_mm": 0.500000, "ox": [0-9.-]*, "oy": [0-9.-]*, "tape": \[' "$TMP/out"
  run body_girth            0 '' -- body "$BODY" --girth-at 1000
  check body_girth_json     grep -q '^{"height_mm": 1000.00, "girth_mm": [0-9.]*, "loops": [0-9]*}$' "$TMP/out"
  run body_girth_above_head 1 'girth at 5000 mm' -- body "$BODY" --girth-at 5000
  run body_not_a_mesh       1 'cannot read mesh' -- body README.md --girth-at 1000
  run body_missing_mesh     1 'nope.obj: cannot read mesh' -- body "$TMP/nope.obj" --girth-at 1000
  run body_both_modes       2 'one of them' -- body "$BODY" --girth-at 1000 -o "$TMP/f.png" --px-per-mm 1
  run body_no_scale         2 'missing --px-per-mm' -- body "$BODY" -o "$TMP/f.png"
  run body_bad_view         2 '--view wants' -- body "$BODY" --view top --px-per-mm 1 -o "$TMP/f.png"
  # a panel placed on the front view (README, resizing): the demo bodice's
  # waist, centre-front corner -> side-waist corner, onto the quarter waist
  # (girth / 4 + 10 mm) at the body's waist height, 1028 mm
  run body_panel_extract    0 '' -- extract "$SHEET" --at "$C1" --px-per-mm 2 -q -o "$TMP/bp.json"
  run body_panel_tape       0 '' -- body "$BODY" --px-per-mm 1 -o "$TMP/bv.png" --tape-at 1028 --fraction 0.25 --ease 10
  check body_tape_value     grep -q '"width": 992, "height": 1611, .*"tape": \[495.37, 571.79, 668.33, 571.79\]' "$TMP/out"
  run body_panel_resize     0 '' -- resize "$TMP/bp.json" --tape 36.00,497.32,280.02,485.19:495.37,571.79,668.33,571.79 --size 992,1611 --px-per-mm 1 -o "$TMP/bpr.json"
  # the corners the tape was drawn between land on the body's tape ends
  check body_panel_on_tape  awk -v F="$TMP/bpr.json" 'BEGIN { while ((getline l <F) > 0) if (l ~ /"segments"/) { gsub(/[^-0-9.]+/, " ", l); n = split(l, t, " ") }
    a = b = 1e9; for (i = 1; i + 1 <= n; i += 8) { da = (t[i] - 495.37) ^ 2 + (t[i + 1] - 571.79) ^ 2; db = (t[i] - 668.33) ^ 2 + (t[i + 1] - 571.79) ^ 2
      if (da < a) a = da; if (db < b) b = db }
    printf "    panel corners %.3f px and %.3f px from the tape ends\n", sqrt(a), sqrt(b); exit !(sqrt(a) < 0.05 && sqrt(b) < 0.05) }'
  run body_panels_overlay   0 '' -- body "$BODY" --px-per-mm 1 -o "$TMP/bo.png" --tape-at 1028 --fraction 0.25 --ease 10 --panels "$TMP/bpr.json"
  if command -v python3 >/dev/null 2>&1; then
    check body_overlay_info test "$(png_info "$TMP/bo.png")" = "992 1611 3 1000 1000 1"
    # decoded: the tape's ends magenta, the panel's red curve drawn (palette
    # PNG, filter 0 rows as the tool writes them)
    check body_overlay_pixels python3 -c '
import struct, sys, zlib
d = open(sys.argv[1], "rb").read(); i = 8; z = b""; pal = None
while i < len(d):
    n, t = struct.unpack(">I4s", d[i:i + 8])
    if t == b"IHDR": w, h = struct.unpack(">II", d[i + 8:i + 16])
    if t == b"PLTE": pal = [tuple(d[i + 8 + k:i + 11 + k]) for k in range(0, n, 3)]
    if t == b"IDAT": z += d[i + 8:i + 8 + n]
    i += 12 + n
raw = zlib.decompress(z)
px = lambda x, y: pal[raw[y * (w + 1) + 1 + x]]
red = sum(1 for y in range(h) for x in range(w) if px(x, y) == (214, 39, 40))
print("    %d red px, tape ends %s %s, body grey %s, paper %s" % (red, px(495, 572), px(668, 572), px(495, 800), px(5, 5)))
sys.exit(not (red > 1500 and px(495, 572) == px(668, 572) == (200, 0, 200) and px(5, 5) == (255, 255, 255) and px(495, 800)[0] < 200))' "$TMP/bo.png"
  fi
  run body_panels_needs_view 2 'go with -o VIEW.png' -- body "$BODY" --girth-at 1000 --panels "$TMP/bpr.json"
  run body_panels_missing   1 'nope.json: cannot read' -- body "$BODY" --px-per-mm 1 -o "$TMP/bx.png" --panels "$TMP/nope.json"
  run body_panels_size_note 0 'is for a 942x584 image, the view is' -- body "$BODY" --px-per-mm 1 -o "$TMP/bx.png" --panels "$TMP/bp.json"
fi

# auto: every panel of a sheet (gen-multi: 4 panels, no test box)
run auto_gen_multi          0 '' -- auto fixtures/gen-multi.png -q -o "$TMP/auto.json"
check auto_finds_4_panels   test "$(grep -o '"id": [0-9]*' "$TMP/auto.json" | wc -l)" -eq 4
run auto_missing_image      2 'missing IMAGE' -- auto
run auto_bad_test_box       2 '--test-box' -- auto fixtures/gen-multi.png --test-box 0,5

# --jobs: clicks (extract) and panels (auto) on threads; the bytes never change
run extract_jobs_1          0 '' -- extract "$SHEET" --at $C1 --at $C2 --at $C3 -j 1 -q -o "$TMP/j1.json"
run extract_jobs_3          0 '' -- extract "$SHEET" --at $C1 --at $C2 --at $C3 --jobs 3 -q -o "$TMP/j3.json"
check extract_jobs_same_bytes cmp -s "$TMP/j1.json" "$TMP/j3.json"
run auto_jobs_1             0 '' -- auto fixtures/gen-multi.png -j 1 -q -o "$TMP/aj1.json"
run auto_jobs_2             0 '' -- auto fixtures/gen-multi.png --jobs=2 -q -o "$TMP/aj2.json"
check auto_jobs_same_bytes  cmp -s "$TMP/aj1.json" "$TMP/aj2.json"
check auto_jobs_default_same cmp -s "$TMP/aj1.json" "$TMP/auto.json"
run extract_jobs_0          2 '--jobs wants' -- extract "$SHEET" --at $C1 -j 0
run extract_jobs_not_whole  2 '--jobs wants' -- extract "$SHEET" --at $C1 --jobs 1.5
run auto_jobs_too_many      2 '--jobs wants' -- auto fixtures/gen-multi.png --jobs 65
run extract_jobs_fail_names_click 1 'click 2 (800,500)' -- extract "$SHEET" --at $C1 --at 800,500 --at $C3 -j 3

# ---- scale from the PNG's pHYs chunk (issue 9) ------------------------------
# phys_png IN OUT PX_PER_M_X PX_PER_M_Y UNIT [ok|badcrc|short|after]: IN with
# a pHYs chunk put in after IHDR (after: after the first IDAT; badcrc: its
# CRC off by one; short: 5 bytes of data with a matching CRC)
phys_png() {
  python3 - "$@" <<'PYEOF'
import struct, sys, zlib
src, dst, x, y, unit = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
mode = sys.argv[6] if len(sys.argv) > 6 else "ok"
d = open(src, "rb").read()
data = struct.pack(">IIB", x, y, unit)
if mode == "short": data = data[:5]
crc = zlib.crc32(b"pHYs" + data) & 0xffffffff
if mode == "badcrc": crc = (crc + 1) & 0xffffffff
ch = struct.pack(">I", len(data)) + b"pHYs" + data + struct.pack(">I", crc)
pos = 8
while True:   # after IHDR, or after the first IDAT
    n, t = struct.unpack(">I4s", d[pos:pos + 8])
    pos += 12 + n
    if t == (b"IDAT" if mode == "after" else b"IHDR"): break
open(dst, "wb").write(d[:pos] + ch + d[pos:])
PYEOF
}
if command -v python3 >/dev/null 2>&1; then
  phys_png "$SHEET" "$TMP/p2.png" 2000 2000 1
  run phys_extract            0 '' -- extract "$TMP/p2.png" --at "$C1" -q -o "$TMP/p2.json"
  check phys_2_px_per_mm      test "$(img_field "$TMP/p2.json" px_per_mm)" = 2.000000
  check phys_source           test "$(img_field "$TMP/p2.json" px_per_mm_source)" = '"png-phys"'
  # same panel as with --px-per-mm 2: the scale really went into the extraction
  run phys_vs_caller          0 '' -- extract "$SHEET" --at "$C1" --px-per-mm 2 -q -o "$TMP/c2.json"
  check phys_same_panel       sh -c "sed 1,2d '$TMP/p2.json' >'$TMP/x1'; sed 1,2d '$TMP/c2.json' >'$TMP/x2'; cmp -s '$TMP/x1' '$TMP/x2'"
  check caller_source         test "$(img_field "$TMP/c2.json" px_per_mm_source)" = '"caller"'
  run phys_note_on_stderr     0 '2.000000 px/mm from the PNG' -- extract "$TMP/p2.png" --at "$C1" -o "$TMP/p2b.json"
  # 150 dpi = 5905.5 px/m, written 5906: read back exactly 5.906000
  phys_png "$SHEET" "$TMP/p150.png" 5906 5906 1
  run phys_150dpi             0 '' -- extract "$TMP/p150.png" --at "$C2" -q --no-darts
  # exact in the float build; the Q16.16 build (make FIXED=1: $BIN under
  # build/fixed/) holds px/mm to 1/65536, so within half of that there
  case "$BIN" in */fixed/*) QTOL=0.0000077 ;; *) QTOL=0 ;; esac
  check phys_5906_exact       awk -v v="$(img_field "$TMP/out" px_per_mm)" -v t="$QTOL" 'BEGIN { d = v - 5.906; exit !(v != "" && d <= t + 5e-7 && -d <= t + 5e-7) }'
  run phys_px_per_mm_overrides 0 '' -- extract "$TMP/p150.png" --at "$C2" --px-per-mm 2.5 -q --no-darts
  check phys_override_value   sh -c "test \"\$(sed -n 2p '$TMP/out')\" = ' \"image\": {\"width\": 942, \"height\": 584, \"px_per_mm\": 2.500000, \"px_per_mm_source\": \"caller\"},'"
  run phys_dpi_overrides      0 '' -- extract "$TMP/p150.png" --at "$C2" --dpi 127 -q --no-darts
  check phys_dpi_value        test "$(img_field "$TMP/out" px_per_mm)" = 5.000000
  # ignored: bad CRC, 5-byte chunk, after IDAT, unit 0, x != y, 0.1 px/mm
  for m in "badcrc 2000 2000 1" "short 2000 2000 1" "after 2000 2000 1" "ok 2000 2000 0" "ok 2000 2100 1" "ok 100 100 1"; do
    set -- $m
    phys_png "$SHEET" "$TMP/pb.png" "$2" "$3" "$4" "$1"
    run "phys_ignored_$1_$2_$3_$4" 0 '' -- extract "$TMP/pb.png" --at "$C2" -q --no-darts
    check "phys_ignored_$1_$2_$3_$4_null" sh -c "test \"\$(sed -n 2p '$TMP/out')\" = ' \"image\": {\"width\": 942, \"height\": 584, \"px_per_mm\": null, \"px_per_mm_source\": null},'"
  done
  # a file cut inside its pHYs chunk: not an image (stb_image), exit 1
  head -c 40 "$TMP/p2.png" >"$TMP/cut.png"
  run phys_cut_file           1 'cut.png: cannot read image' -- extract "$TMP/cut.png" --at "$C2"
  # auto: the pHYs scale for every panel; --px-per-mm still first
  run auto_phys               0 '3 panels, 2.000000 px/mm from the PNG' -- auto "$TMP/p2.png" -o "$TMP/ap.json"
  check auto_phys_source      test "$(img_field "$TMP/ap.json" px_per_mm_source)" = '"png-phys"'
  check auto_phys_3_panels    test "$(grep -o '"id": [0-9]*' "$TMP/ap.json" | wc -l)" -eq 3
  run auto_caller_over_phys   0 '' -- auto "$TMP/p2.png" --px-per-mm 2.2 -q
  check auto_caller_source    test "$(img_field "$TMP/out" px_per_mm_source)" = '"caller"'
  check auto_caller_value     awk -v v="$(img_field "$TMP/out" px_per_mm)" -v t="$QTOL" 'BEGIN { d = v - 2.2; exit !(v != "" && d <= t + 5e-7 && -d <= t + 5e-7) }'
else
  echo "    python3 not installed: pHYs files not written, pHYs not checked"
fi
# the PNG overlay: a palette PNG (colour type 3) that carries the scale in pHYs
if command -v python3 >/dev/null 2>&1; then
  run overlay_half_size     0 '' -- auto "$SHEET" --px-per-mm 2 --png-scale 0.5 -q -o "$TMP/half.png"
  check overlay_half_info   test "$(png_info "$TMP/half.png")" = "471 292 3 1000 1000 1"
  run overlay_full_size     0 '' -- extract "$SHEET" --at "$C1" --px-per-mm 2 -q -o "$TMP/full.png"
  check overlay_full_info   test "$(png_info "$TMP/full.png")" = "942 584 3 2000 2000 1"
  run overlay_no_scale      0 '' -- extract "$SHEET" --at "$C1" -q -o "$TMP/nos.png"
  check overlay_no_phys     test "$(png_info "$TMP/nos.png")" = "942 584 3 - - -"
  # the overlay read back by the tool: its pHYs gives the scale
  run overlay_read_back     0 '' -- extract "$TMP/full.png" --at "$C1" -q
  check overlay_phys_scale  test "$(img_field "$TMP/out" px_per_mm)_$(img_field "$TMP/out" px_per_mm_source)" = '2.000000_"png-phys"'
  check overlay_small       test "$(wc -c <"$TMP/full.png")" -lt 300000
fi
# JPEG input: a baseline JPEG of the demo sheet reads; a JPEG whose Huffman
# table would overflow stb_image's (tests/regress/stb/) is refused before
# stb_image sees it (examples/pc_jpeg.h)
run jpeg_reads               0 '' -- extract fixtures/demo-sheet.jpg --at "$C1" --quiet -o "$TMP/j.json"
check jpeg_one_panel         test "$(grep -o '"id": [0-9]*' "$TMP/j.json" | wc -l)" -eq 1
run jpeg_bad_huffman_refused 1 'bad JPEG Huffman table' -- extract tests/regress/stb/huffman-count-overflow.jpg --at 10,10
run bad_png_scale           2 '--png-scale wants' -- auto "$SHEET" --png-scale 0 -o "$TMP/x.png"
run bad_png_scale_extract   2 '--png-scale wants' -- extract "$SHEET" --at "$C1" --png-scale 1.5 -o "$TMP/x.png"
run auto_no_scale           0 'scale unknown' -- auto "$SHEET" -o "$TMP/an.json"
check auto_no_scale_null    test "$(img_field "$TMP/an.json" px_per_mm_source)" = null
# the test box of the 150-dpi whole sheet (truth 5.905512 px/mm, inner box
# 100 x 50 mm): extract takes the scale from it, within 0.2 %
MULTI=fixtures/patterns-dev/charlie-m36-multi1.png
if [ -f "$MULTI" ]; then
  run test_box_extract      0 'px/mm from the test box' -- extract "$MULTI" --at 114.5,1133 --no-darts -o "$TMP/tb.json"
  check test_box_source     test "$(img_field "$TMP/tb.json" px_per_mm_source)" = '"test-box"'
  check test_box_within_0_2pct awk -v s="$(img_field "$TMP/tb.json" px_per_mm)" 'BEGIN { e = (s - 5.905512) / 5.905512; printf "    test box px/mm %s, error %+.3f %%\n", s, 100 * e; exit !(e < 0.002 && e > -0.002) }'
  # its measured inner sides against 100 x 50 mm at the true scale (590.55 x 295.28 px)
  check test_box_sides      awk -v s="$(img_field "$TMP/tb.json" test_box_px | tr -d '[],')" 'BEGIN { split(s, v, " ")
    ew = v[1] / 590.5512 - 1; eh = v[2] / 295.2756 - 1; printf "    test box %s x %s px, errors %+.3f %%, %+.3f %%\n", v[1], v[2], 100 * ew, 100 * eh
    exit !(ew < 0.002 && ew > -0.002 && eh < 0.002 && eh > -0.002) }'
  # a pHYs chunk against the sheet's test box: a default 72 dpi (2835 px/m,
  # -52 %) is not plausible, the box's scale is taken and the box is not
  # counted as a panel; 150 dpi (5906 px/m, +0.008 %) is used
  if command -v python3 >/dev/null 2>&1; then
    phys_png "$MULTI" "$TMP/m72.png" 2835 2835 1
    run phys_72dpi_vs_box   0 'pHYs chunk says 2.835000 px/mm, the test box 5.9076[0-9]* (-52.0 %): pHYs ignored' -- auto "$TMP/m72.png" -o "$TMP/m72.json"
    check phys_72dpi_8_panels test "$(grep -o '"id": [0-9]*' "$TMP/m72.json" | wc -l)" -eq 8
    check phys_72dpi_source test "$(img_field "$TMP/m72.json" px_per_mm_source)" = '"test-box"'
    phys_png "$MULTI" "$TMP/m150.png" 5906 5906 1
    run phys_150dpi_sheet   0 '' -- extract "$TMP/m150.png" --at 114.5,1133 --no-darts -o "$TMP/m150.json"
    check phys_150dpi_used  test "$(img_field "$TMP/m150.json" px_per_mm_source)" = '"png-phys"'
    check phys_150dpi_no_note sh -c "! grep -q 'pHYs chunk says' '$TMP/err'"
  fi
fi

echo "RESULT $passed $failed"
[ "$failed" -eq 0 ]
