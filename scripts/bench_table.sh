#!/usr/bin/env bash
# Regenerates the results table in docs/benchmarks.md: our reconstructions and the baselines (when built with
# -DVTRECON_BUILD_BASELINES=ON) on one phantom with ground truth, each compared with `vtrecon compare`.
#   scripts/bench_table.sh [PHANTOM_DIR] [BUILD_DIR]
# PHANTOM_DIR holds scene.json, ground_truth.json, ground_truth_cavity.ply (default meshes/phantom_default);
# BUILD_DIR holds tool/vtrecon and bench/baselines/* (default build-bench). Work files go to a temporary folder.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
phantom="${1:-$root/meshes/phantom_default}"
build="${2:-$root/build-bench}"
vt="$build/tool/vtrecon"
doc="$root/docs/benchmarks.md"
for f in "$phantom/scene.json" "$phantom/ground_truth.json" "$phantom/ground_truth_cavity.ply"; do
  [ -f "$f" ] || { echo "bench_table: missing $f (make one with: vtrecon phantom --out DIR)" >&2; exit 2; }
done
[ -x "$vt" ] || { echo "bench_table: missing $vt (build the vtrecon target)" >&2; exit 2; }
[ -x /usr/bin/time ] || { echo "bench_table: needs /usr/bin/time (apt-get install time)" >&2; exit 2; }
work="$(mktemp -d /tmp/bench_table.XXXXXX)"
trap 'rm -rf "$work"' EXIT
scene="$phantom/scene.json"
truth="$phantom/ground_truth_cavity.ply"
rows="$work/rows.jsonl"
: > "$rows"

# row NAME COMPUTE_S WALL_S PEAK_KB MESH : compares MESH with the truth and appends one JSON line.
row() {
  local name="$1" compute="$2" wall="$3" kb="$4" mesh="$5"
  "$vt" -q compare "$mesh" "$truth" --json > "$work/cmp.json"
  /usr/bin/python3 - "$name" "$compute" "$wall" "$kb" "$work/cmp.json" >> "$rows" <<'PY'
import json, sys
name, compute, wall, kb, cmp = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
c = json.load(open(cmp))
print(json.dumps({"method": name, "compute_s": compute, "wall_s": wall, "peak_mib": kb / 1024, "mean_mm": c["mean_mm"],
                  "p95_mm": c["p95_mm"], "max_mm": c["max_mm"], "volume_error": c["volume_error"],
                  "volume_mm3": c["a"]["volume_mm3"], "truth_volume_mm3": c["b"]["volume_mm3"],
                  "truth_to_recon_max_mm": c["b_to_a"]["max_mm"]}))
PY
}

# ours METHOD LOFT: one `vtrecon reconstruct`; compute time = its in-process total (BVH + stages); returns 1 when
# no certified surface was written.
ours() {
  local method="$1" loft="$2" out="$work/ours_$1_$2"
  if ! /usr/bin/time -f "%e %M" -o "$work/time.txt" "$vt" -q reconstruct "$scene" --out "$out" --method "$method" \
       --loft "$loft" > /dev/null 2> "$work/ours.err"; then
    echo "bench_table: $method + $loft: no certified surface ($( (grep '\[error\]' "$work/ours.err" || tail -1 "$work/ours.err") | tail -1))" >&2
    return 1
  fi
  local compute
  compute=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["times_s"]["total"])' \
            "$out/report.json")
  read -r wall kb < "$work/time.txt"
  row "VTRecon $method + $loft" "$compute" "$wall" "$kb" "$out/cavity.ply"
}

load="$(cut -d' ' -f1-3 /proc/loadavg)"
ours GC branching || ours GC tube
ours LoS tube

aw="$build/bench/baselines/alpha_wrap_cavity"
if [ -x "$aw" ]; then
  for alpha in 2 1 0.5; do
    /usr/bin/time -f "%e %M" -o "$work/time.txt" "$aw" "$scene" --alpha "$alpha" --offset 0.05 \
      --out "$work/aw_$alpha.ply" > "$work/aw.json"
    compute=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["wrap_time_s"])' "$work/aw.json")
    read -r wall kb < "$work/time.txt"
    row "CGAL alpha wrap, seeded, alpha $alpha mm, offset 0.05 mm" "$compute" "$wall" "$kb" "$work/aw_$alpha.ply"
  done
else
  echo "bench_table: $aw not built (configure with -DVTRECON_BUILD_BASELINES=ON); skipped" >&2
fi

vdb="$build/bench/baselines/openvdb_cavity"
if [ -x "$vdb" ]; then
  for voxel in 1 0.5 0.25; do
    /usr/bin/time -f "%e %M" -o "$work/time.txt" "$vdb" "$scene" --voxel "$voxel" --closing 0.5 --threads 1 --out "$work/vdb_$voxel.ply" \
      > "$work/vdb.json"
    compute=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["compute_time_s"])' \
              "$work/vdb.json")
    read -r wall kb < "$work/time.txt"
    row "OpenVDB voxels $voxel mm, closing 0.5 mm, 1 thread" "$compute" "$wall" "$kb" "$work/vdb_$voxel.ply"
  done
fi

table="$work/table.md"
/usr/bin/python3 - "$rows" "$phantom/ground_truth.json" "$load" "$(nproc)" > "$table" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
gt = json.load(open(sys.argv[2]))
branches = gt.get("branches", [])
smallest = min((b["added_volume_mm3"] for b in branches), default=0.0)
ref = rows[0]["compute_s"] if rows else 1.0
print(f"Phantom: {sys.argv[2].rsplit('/', 2)[-2]}, {len(branches)} side branches "
      f"({', '.join(b['name'] for b in branches)}; smallest adds {smallest:.0f} mm³). "
      f"Machine: {sys.argv[4]}-core Debian 12 VM, load average at start {sys.argv[3]}.\n")
print("| method | compute s | wall s | × first row | peak MiB | mean mm | p95 mm | max mm | volume error | "
      "missing mm³ | truth→recon max mm | side branches |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
for r in rows:
    missing = r["truth_volume_mm3"] - r["volume_mm3"]
    # Proxy for "all side branches present": no truth point (pocket bottoms included) lies more than 1.5 mm from
    # the reconstruction, and the volume missing is less than the smallest branch's added volume.
    present = "yes" if r["truth_to_recon_max_mm"] < 1.5 and missing < smallest else "no"
    print(f"| {r['method']} | {r['compute_s']:.3f} | {r['wall_s']:.2f} | {r['compute_s'] / ref:.1f} | "
          f"{r['peak_mib']:.0f} | {r['mean_mm']:.3f} | {r['p95_mm']:.3f} | {r['max_mm']:.3f} | "
          f"{100 * r['volume_error']:+.2f}% | {missing:.0f} | {r['truth_to_recon_max_mm']:.2f} | {present} |")
PY
cat "$table"
if [ -f "$doc" ] && grep -q '<!-- bench_table:begin -->' "$doc"; then
  /usr/bin/python3 - "$doc" "$table" <<'PY'
import os, sys
doc, table = sys.argv[1], open(sys.argv[2]).read()
s = open(doc).read()
a, b = s.index("<!-- bench_table:begin -->"), s.index("<!-- bench_table:end -->")
s = s[:a] + "<!-- bench_table:begin -->\n" + table + s[b:]
open(doc + ".tmp", "w").write(s)
os.replace(doc + ".tmp", doc)
PY
  echo "bench_table: table written to $doc" >&2
fi
