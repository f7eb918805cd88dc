#!/usr/bin/env bash
# CGAL Mesh_3 (`vtrecon volume`, defaults) and Gmsh (bench/baselines/gmsh_volume, keep and remesh modes) side by
# side on three closed labelled surfaces: the phantom's ground-truth cavity, its reconstruction, and a tube
# r = 10 mm, L = 100 mm. Every mesh is measured by the same code (`vtrecon quality --json`); time and peak memory
# come from /usr/bin/time -v. Prints a markdown table on stdout.
#   scripts/volume_compare.sh [PHANTOM_DIR] [BUILD_DIR]
# PHANTOM_DIR holds scene.json and ground_truth_cavity.ply (default meshes/phantom_default); BUILD_DIR holds
# tool/vtrecon and bench/baselines/gmsh_volume (configure with -DVTRECON_BUILD_BASELINES=ON; default build-gmsh).
# Work files go to a temporary folder (kept when KEEP=1). Gmsh runs single-threaded (General.NumThreads = 1).
# Each mesher run is stopped after TIMEOUT seconds (default 180; Gmsh's remesh mode can loop on fine input).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
phantom="${1:-$root/meshes/phantom_default}"
build="${2:-$root/build-gmsh}"
vt="$build/tool/vtrecon"
gm="$build/bench/baselines/gmsh_volume"
for f in "$phantom/scene.json" "$phantom/ground_truth_cavity.ply"; do
  [ -f "$f" ] || { echo "volume_compare: missing $f (make one with: vtrecon phantom --out DIR)" >&2; exit 2; }
done
[ -x "$vt" ] || { echo "volume_compare: missing $vt (build the vtrecon target)" >&2; exit 2; }
[ -x "$gm" ] || { echo "volume_compare: missing $gm (configure with -DVTRECON_BUILD_BASELINES=ON, build gmsh_volume)" >&2; exit 2; }
[ -x /usr/bin/time ] || { echo "volume_compare: needs /usr/bin/time (apt-get install time)" >&2; exit 2; }
work="$(mktemp -d /tmp/volume_compare.XXXXXX)"
if [ "${KEEP:-0}" = 1 ]; then echo "volume_compare: work files in $work" >&2; else trap 'rm -rf "$work"' EXIT; fi
rows="$work/rows.jsonl"
: > "$rows"
limit="${TIMEOUT:-180}"

# The surfaces. The tube is the one tests/mesh meshes: 128 segments, 40 rings, fan caps labelled inlet/outlet.
/usr/bin/python3 - "$work/tube.ply" <<'PY'
import math, sys
seg, rings, r, L = 128, 40, 10.0, 100.0
V = [(r * math.cos(2 * math.pi * i / seg), r * math.sin(2 * math.pi * i / seg), L * j / rings)
     for j in range(rings + 1) for i in range(seg)]
c0, c1 = len(V), len(V) + 1
V += [(0, 0, 0), (0, 0, L)]
F = []
for j in range(rings):
    for i in range(seg):
        a, b = j * seg + i, j * seg + (i + 1) % seg
        F += [((a, b, b + seg), 100), ((a, b + seg, a + seg), 100)]
for i in range(seg):
    a, b, top = i, (i + 1) % seg, rings * seg
    F += [((c0, b, a), 1), ((c1, top + a, top + b), 2)]
with open(sys.argv[1], "w") as f:
    f.write("ply\nformat ascii 1.0\nelement vertex %d\nproperty double x\nproperty double y\nproperty double z\n"
            "element face %d\nproperty list uchar int vertex_indices\nproperty int label\nend_header\n" % (len(V), len(F)))
    for v in V: f.write("%.17g %.17g %.17g\n" % v)
    for (a, b, c), l in F: f.write("3 %d %d %d %d\n" % (a, b, c, l))
PY
"$vt" -q reconstruct "$phantom/scene.json" --out "$work/rec" > "$work/rec.log" 2>&1 \
  || { echo "volume_compare: vtrecon reconstruct failed, see below" >&2; cat "$work/rec.log" >&2; exit 1; }
declare -A surfaces=([ground_truth]="$phantom/ground_truth_cavity.ply" [reconstructed]="$work/rec/cavity.ply"
                     [tube]="$work/tube.ply")

# run CASE MESHER MSH CMD...: times CMD, measures MSH, appends one JSON line (a failed run gets a row too).
run() {
  local case="$1" mesher="$2" msh="$3"; shift 3
  local rc=0
  /usr/bin/time -v -o "$work/time.txt" timeout "$limit" "$@" > "$work/out.txt" 2> "$work/err.txt" || rc=$?
  [ "$rc" != 124 ] || echo "did not finish within $limit s" >> "$work/err.txt"
  if [ "$rc" = 0 ] && "$vt" -q quality "$msh" --json > "$work/q.json" 2>> "$work/err.txt"; then :; else
    echo '{}' > "$work/q.json"; [ "$rc" != 0 ] || rc=quality
  fi
  "$vt" -q check "${surfaces[$case]}" --json > "$work/check.json" 2>/dev/null || echo '{}' > "$work/check.json"
  /usr/bin/python3 - "$case" "$mesher" "$rc" "$work/time.txt" "$work/q.json" "$work/check.json" "$work/err.txt" \
    >> "$rows" <<'PY'
import json, re, sys
case, mesher, rc, timef, qf, cf, errf = sys.argv[1:]
t = open(timef).read()
def field(name):
    m = re.search(re.escape(name) + r": (.*)", t)
    return m.group(1).strip() if m else ""
wall = field("Elapsed (wall clock) time (h:mm:ss or m:ss)")
parts = [float(p) for p in wall.split(":")] if wall else [0]
wall_s = sum(p * 60 ** i for i, p in enumerate(reversed(parts)))
q, c = json.load(open(qf)), json.load(open(cf))
def find(d, key):
    if isinstance(d, dict) and key in d: return d[key]
    for v in (d.values() if isinstance(d, dict) else d if isinstance(d, list) else []):
        r = find(v, key)
        if r is not None: return r
    return None
err = open(errf).read().strip().splitlines()
print(json.dumps({"case": case, "mesher": mesher, "rc": rc, "wall_s": wall_s,
                  "cpu_s": float(field("User time (seconds)") or 0) + float(field("System time (seconds)") or 0),
                  "peak_mib": float(field("Maximum resident set size (kbytes)") or 0) / 1024, "quality": q,
                  "surface_volume": find(c, "volume_mm3"), "error": err[-1] if err and rc != "0" else ""}))
PY
}

for case in ground_truth reconstructed tube; do
  s="${surfaces[$case]}"
  run "$case" "Mesh_3 (vtrecon volume)" "$work/$case.mesh3.msh" "$vt" -q volume "$s" -o "$work/$case.mesh3.msh"
  run "$case" "Gmsh keep (Delaunay)" "$work/$case.keep.msh" "$gm" "$s" -o "$work/$case.keep.msh" --mode keep
  run "$case" "Gmsh keep (HXT)" "$work/$case.hxt.msh" "$gm" "$s" -o "$work/$case.hxt.msh" --mode keep --algorithm hxt
  run "$case" "Gmsh remesh 2.5 mm" "$work/$case.remesh.msh" "$gm" "$s" -o "$work/$case.remesh.msh" --mode remesh
done

/usr/bin/python3 - "$rows" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
print("| surface | mesher | tets | min dihedral | max radius-edge | slivers < 10 deg | inverted | volume vs surface "
      "| boundary labels | wall time | CPU time | peak memory |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
for r in rows:
    q = r["quality"]
    if not q:
        print("| %s | %s | failed (exit %s): %s | | | | | | | %.1f s | %.1f s | %.0f MiB |"
              % (r["case"], r["mesher"], r["rc"], r["error"].replace("|", "/")[:120], r["wall_s"], r["cpu_s"],
                 r["peak_mib"]))
        continue
    sv = r["surface_volume"]
    vol = "%+.2f %%" % (100 * (q["volume_mm3"] / sv - 1)) if sv else "n/a"
    names = [b["name"] for b in q["boundary"]]
    names = "%d%s" % (len(names), " (incl. unknown)" if "unknown" in names else "") if names else ""
    re_max = q["radius_edge_ratio"]["max"]
    print("| %s | %s | %d | %.2f deg | %s | %d | %d | %s | %s | %.1f s | %.1f s | %.0f MiB |"
          % (r["case"], r["mesher"], q["tets"], q["min_dihedral_deg"]["min"],
             "%.2f" % re_max if re_max is not None else "inf", q["slivers"], q["inverted"], vol, names or "none",
             r["wall_s"], r["cpu_s"], r["peak_mib"]))
PY
echo
echo "Machine: $(nproc) cores, $(uname -sr); load while measured: $(uptime | sed 's/.*load average/load average/')"
