#!/usr/bin/env python3
# The automatic midline in the mid-sagittal plane: the articulators cut by the plane through the glottis and lips
# landmarks (normal: the report's symmetry plane, else +y), the estimate's first guess (report.json
# midline_estimate.first_guess_mm) dashed and the final midline (the plane origins of sections.json) solid, for each
# result folder given. Usage (/usr/bin/python3: numpy and matplotlib from Debian):
#   python3 scripts/plot_midline_sagittal.py SCENE.json OUT.png RESULT_DIR [RESULT_DIR ...]
import json, os, sys
import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

scene_file, out, dirs = sys.argv[1], sys.argv[2], sys.argv[3:]
scene = json.load(open(scene_file))
g = np.array(scene["landmarks"]["glottis"], float)
l = np.array(scene["landmarks"]["lips"], float)
normal = np.array([0.0, 1.0, 0.0])
rep0 = json.load(open(os.path.join(dirs[0], "report.json")))
sym = (rep0.get("midline_estimate") or {}).get("symmetry_plane")
if sym:
    normal = np.array(sym["normal"], float)
e1 = (l - g) - (l - g).dot(normal) * normal
e1 /= np.linalg.norm(e1)
e2 = np.cross(normal, e1)
# The tract bends away from the chord towards the palate: draw that side up.
origins0 = [s["plane"]["origin_mm"] for s in json.load(open(os.path.join(dirs[0], "sections.json")))["sections"]]
if np.mean([(np.asarray(p) - g) @ e2 for p in origins0]) < 0:
    e2 = -e2
to2 = lambda p: np.array([(np.asarray(p) - g) @ e1, (np.asarray(p) - g) @ e2])


def read_obj(path):
    V, F = [], []
    for line in open(path):
        if line.startswith("v "):
            V.append([float(x) for x in line.split()[1:4]])
        elif line.startswith("f "):
            F.append([int(x.split("/")[0]) - 1 for x in line.split()[1:]])
    return np.array(V), F


plt.figure(figsize=(7, 7))
for a in scene["articulators"]:
    path = a["file"] if os.path.isabs(a["file"]) else os.path.join(os.path.dirname(scene_file), a["file"])
    if not path.endswith(".obj"):
        continue  # this sketch reads OBJ only
    V, F = read_obj(path)
    d = (V - g) @ normal
    for f in F:
        for i in range(1, len(f) - 1):
            t = [f[0], f[i], f[i + 1]]
            pts = []
            for u, w in ((0, 1), (1, 2), (2, 0)):
                du, dw = d[t[u]], d[t[w]]
                if (du > 0) != (dw > 0):
                    pts.append(to2(V[t[u]] + du / (du - dw) * (V[t[w]] - V[t[u]])))
            if len(pts) == 2:
                plt.plot([pts[0][0], pts[1][0]], [pts[0][1], pts[1][1]], color="0.55", lw=0.6)
for k, d in enumerate(dirs):
    col = "C%d" % k
    rep = json.load(open(os.path.join(d, "report.json")))
    m = rep.get("midline_estimate") or {}
    first = np.array([to2(p) for p in m.get("first_guess_mm", [])])
    if len(first):
        plt.plot(first[:, 0], first[:, 1], "--", color=col, lw=1, label="%s: first guess (%s)" % (os.path.basename(d.rstrip("/")), m.get("first_guess")))
    sec = json.load(open(os.path.join(d, "sections.json")))["sections"]
    mid = np.array([to2(s["plane"]["origin_mm"]) for s in sec])
    plt.plot(mid[:, 0], mid[:, 1], "-", color=col, lw=2, label="%s: midline, %d planes" % (os.path.basename(d.rstrip("/")), len(mid)))
plt.plot([0, to2(l)[0]], [0, to2(l)[1]], "ko", ms=4)
plt.axis("equal")
plt.xlabel("along the glottis-lips chord (mm)")
plt.ylabel("across it, in the mid-sagittal plane (mm)")
plt.legend(fontsize=8, loc="upper center")
plt.tight_layout()
tmp = out + ".tmp.png"
plt.savefig(tmp, dpi=90)
os.replace(tmp, out)
print("wrote", out)
