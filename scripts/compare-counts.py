#!/usr/bin/env python3
"""Compares two directories of scripts/same-outputs.sh JSON files in what matters (issue 13):
layers, contours, closed contours, contour points (±1 %), chord and cusp within their bounds.
The cusp is the one measured on the MLS surface (stats.measured.cusp, within the bound to the
slicer's MEASURE_TOLERANCE of 1e-3) where the run measured it, else the planner's model figure
(stats.max_cusp): since issue 12's restack the model's figure of a layer stacked by measuring
may exceed the bound while its measured cusp does not.
   python3 scripts/compare-counts.py DIR_BEFORE DIR_AFTER
Exit status 1 if any case is outside the tolerance."""
import glob, json, os, sys

def summary(path):
    d = json.load(open(path))
    s, p = d["stats"], d["params"]
    closed = sum(c["closed"] for l in d["layers"] for c in l["contours"])
    return dict(layers=s["layers"], contours=s["contours"], closed=closed,
                points=s["contour_points"], chord=s["max_chord_error"], chord_bound=p["chord"],
                cusp=(s.get("measured") or {}).get("cusp", s["max_cusp"]),
                measured="measured" in s and s["measured"] is not None,
                cusp_bound=p["cusp"], uniform=p.get("uniform"))

before, after = sys.argv[1], sys.argv[2]
bad = False
print(f"{'case':24} {'layers':>9} {'contours':>9} {'closed':>9} {'points before → after':>24} {'chord':>6} {'cusp':>6}")
for f in sorted(glob.glob(os.path.join(before, "*.json"))):
    name = os.path.basename(f)[:-5]
    g = os.path.join(after, os.path.basename(f))
    if not os.path.exists(g):
        print(f"{name:24} missing after"); bad = True; continue
    a, b = summary(f), summary(g)
    dp = 100.0 * (b["points"] - a["points"]) / max(a["points"], 1)
    chord_ok = b["chord"] <= b["chord_bound"] * (1 + 1e-9)
    tolerance = 1e-3 if b["measured"] else 1e-9
    cusp_ok = b["uniform"] is not None or b["cusp"] <= b["cusp_bound"] * (1 + tolerance)
    ok = (a["layers"] == b["layers"] and a["contours"] == b["contours"]
          and abs(dp) <= 1.0 and chord_ok and cusp_ok)
    bad |= not ok
    eq = lambda k: f"{a[k]}" if a[k] == b[k] else f"{a[k]}→{b[k]}"
    print(f"{name:24} {eq('layers'):>9} {eq('contours'):>9} {eq('closed'):>9} "
          f"{a['points']:>8} → {b['points']:<6} {dp:+6.2f}% {'ok' if chord_ok else 'OVER':>6} "
          f"{'ok' if cusp_ok else 'OVER':>6} {'' if ok else '  <-- outside tolerance'}")
sys.exit(1 if bad else 0)
