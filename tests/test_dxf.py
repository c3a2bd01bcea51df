#!/usr/bin/env python3
"""test_dxf.py DXF JSON - reads panelcut's DXF with ezdxf (Debian's
python3-ezdxf) and checks it against the JSON the tool wrote for the same
panels: the R12 version and units, one BLOCK per panel and nothing else in
BLOCKS, one INSERT per block in ENTITIES, each block's layer-1 closed
POLYLINE equal to the JSON "outline" within 0.01 mm (after converting px to
mm and flipping y: y_dxf = (H - 1 - y) / px_per_mm), and the layers holding
what panelcut.h's table says (1: POLYLINE + TEXT, 2 / 3: POINT, 8: LINE).
Prints "ok NAME" / "FAIL NAME" lines and "RESULT passed failed"."""
import json
import math
import sys

import ezdxf

passed = failed = 0


def check(name, cond, detail=""):
    global passed, failed
    if cond:
        print("ok   " + name + (": " + detail if detail else ""))
        passed += 1
    else:
        print("FAIL " + name + (": " + detail if detail else ""))
        failed += 1


def main():
    dxf_path, json_path = sys.argv[1], sys.argv[2]
    doc = ezdxf.readfile(dxf_path)
    js = json.load(open(json_path))
    img = js["image"]
    s = img["px_per_mm"] or 1.0
    h = img["height"]
    panels = js["panels"]
    check("dxf_version_R12", doc.dxfversion == "AC1009", doc.dxfversion)
    check("dxf_units", doc.header.get("$INSUNITS", 0) == (4 if img["px_per_mm"] else 0),
          "$INSUNITS %s" % doc.header.get("$INSUNITS"))
    # ezdxf adds its own *Model_Space / *Paper_Space layout blocks on load
    blocks = [b for b in doc.blocks if not b.name.startswith("*")]
    names = ["PANEL-%d" % p["id"] for p in panels]
    check("dxf_one_block_per_panel", [b.name for b in blocks] == names,
          "%s vs %s" % ([b.name for b in blocks], names))
    ents = list(doc.modelspace())
    check("dxf_entities_only_inserts", all(e.dxftype() == "INSERT" for e in ents)
          and [e.dxf.name for e in ents] == names, "%d entities" % len(ents))
    allowed = {("POLYLINE", "1"), ("TEXT", "1"), ("POINT", "2"), ("POINT", "3"), ("LINE", "4"), ("LINE", "8")}
    worst = 0.0
    for p, b in zip(panels, blocks):
        kinds = {(e.dxftype(), e.dxf.layer) for e in b}
        check("dxf_%s_layers" % b.name, kinds <= allowed, str(sorted(kinds)))
        # layer 4: one LINE per JSON notch, starting at its "at"
        n4 = [e for e in b if e.dxftype() == "LINE" and e.dxf.layer == "4"]
        want = [((x / s), (h - 1 - y) / s) for x, y in (q["at"] for q in p.get("notches", []))]
        got = sorted((e.dxf.start.x, e.dxf.start.y) for e in n4)
        check("dxf_%s_notch_lines" % b.name, len(got) == len(want) and
              all(abs(a[0] - c[0]) < 0.01 and abs(a[1] - c[1]) < 0.01 for a, c in zip(got, sorted(want))),
              "%d lines, %d notches" % (len(got), len(want)))
        polys = [e for e in b if e.dxftype() == "POLYLINE"]
        ok = len(polys) == 1 and polys[0].is_closed
        check("dxf_%s_one_closed_polyline" % b.name, ok)
        if not ok:
            continue
        verts = [(v.dxf.location.x, v.dxf.location.y) for v in polys[0].vertices]
        out = [(x / s, (h - 1 - y) / s) for x, y in p["outline"]]
        same_n = len(verts) == len(out)
        d = max((math.hypot(a[0] - b_[0], a[1] - b_[1]) for a, b_ in zip(verts, out)), default=1e9)
        worst = max(worst, d)
        check("dxf_%s_outline_matches_json" % b.name, same_n and d <= 0.01,
              "%d vertices vs %d outline points, largest difference %.5f %s"
              % (len(verts), len(out), d, "mm" if img["px_per_mm"] else "px"))
        darts = len(p["darts"])
        # the dart legs are layer 8's LINEs (layer 4's are the notches)
        lines = [e for e in b if e.dxftype() == "LINE" and e.dxf.layer == "8"]
        check("dxf_%s_dart_legs" % b.name, len(lines) == 2 * darts, "%d LINEs for %d darts" % (len(lines), darts))
        texts = sorted(e.dxf.text for e in b if e.dxftype() == "TEXT")
        check("dxf_%s_piece_text" % b.name, texts == ["Piece Name: " + b.name, "Quantity: 1"], str(texts))
        # every turn / curve point that is not a dart apex lies on a vertex
        apexes = [(a["apex"][0] / s, (h - 1 - a["apex"][1]) / s) for a in p["darts"]]
        pts = [(e.dxf.location.x, e.dxf.location.y) for e in b if e.dxftype() == "POINT"]
        off = [q for q in pts if min(math.hypot(q[0] - v[0], q[1] - v[1]) for v in verts) > 0.001
               and min([math.hypot(q[0] - a[0], q[1] - a[1]) for a in apexes] or [1]) > 0.001]
        check("dxf_%s_points_on_vertices" % b.name, not off, "%d points, %d off the polyline" % (len(pts), len(off)))
    print("    largest DXF-vs-JSON outline difference %.5f" % worst)
    print("RESULT %d %d" % (passed, failed))
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    try:
        sys.exit(main())
    except Exception as e:  # a reader failure is a test failure, not a crash
        print("FAIL dxf_read: %s: %s" % (type(e).__name__, e))
        print("RESULT %d %d" % (passed, failed + 1))
        sys.exit(1)
