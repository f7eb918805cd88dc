#!/usr/bin/env python3
"""Generates the hostile corpus (docs/robustness.md): one folder per case under OUT, each with scene.json (or the
input file the case is about) and case.json saying how to run `vtrecon` on it and what must come out:

  {"args": [...], "exit": [1, 2], "message": "regex one [error] line must match", "out": "folder that must stay empty"}

Cases start from the committed default phantom (meshes/phantom_default) and break one thing. Usage:
  make_hostile_corpus.py OUT [CASE ...]      (no CASE: all cases except the 5-million-triangle one)
  make_hostile_corpus.py --list
"""
import json
import math
import os
import random
import shutil
import struct
import sys

SRC = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
PHANTOM = os.path.join(SRC, "meshes", "phantom_default")


def read_ply(path):
    """The phantom's binary little-endian PLY (double x y z, uchar-count int faces) -> (vertices, faces)."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode().split("\n")
    nv = int(next(l for l in header if l.startswith("element vertex")).split()[2])
    nf = int(next(l for l in header if l.startswith("element face")).split()[2])
    assert "property double x" in header and "property list uchar int vertex_indices" in header
    extra = [l for l in header if l.startswith("property int label")]
    v = [struct.unpack_from("<3d", data, end + 24 * i) for i in range(nv)]
    off, faces = end + 24 * nv, []
    for _ in range(nf):
        n = data[off]
        faces.append(struct.unpack_from("<%di" % n, data, off + 1))
        off += 1 + 4 * n + (4 if extra else 0)
    return v, faces


def write_obj(path, v, f):
    with open(path, "w") as out:
        out.write("".join("v %.9g %.9g %.9g\n" % p for p in v))
        out.write("".join("f " + " ".join(str(i + 1) for i in face) + "\n" for face in f))


def write_binary_stl(path, v, f):
    with open(path, "wb") as out:
        out.write(b"hostile".ljust(80, b" ") + struct.pack("<I", len(f)))
        for a, b, c in f:
            out.write(struct.pack("<3f", 0, 0, 0) + struct.pack("<9f", *v[a], *v[b], *v[c]) + b"\0\0")


def base_scene():
    with open(os.path.join(PHANTOM, "scene.json")) as f:
        s = json.load(f)
    s["reconstruction"] = {}
    for a in s["articulators"]:
        a["file"] = os.path.join(PHANTOM, a["file"])
    return s


def tongue(s):
    return next(a for a in s["articulators"] if a["role"] == "tongue")


class Case:
    def __init__(self, out, name):
        self.dir = os.path.join(out, name)
        shutil.rmtree(self.dir, ignore_errors=True)
        os.makedirs(self.dir)
        self.spec = {"exit": [2], "message": ".", "out": os.path.join(self.dir, "out")}

    def path(self, name):
        return os.path.join(self.dir, name)

    def scene(self, s, name="scene.json", text=None):
        with open(self.path(name), "w") as f:
            f.write(text if text is not None else json.dumps(s, indent=1))
        return self.path(name)

    def reconstruct(self, scene_file, exit_codes, message, *extra):
        self.spec.update({"args": ["reconstruct", scene_file, "--out", self.spec["out"], *extra],
                          "exit": exit_codes, "message": message})

    def done(self):
        with open(self.path("case.json"), "w") as f:
            json.dump(self.spec, f, indent=1)


def replace_tongue(c, s, v, f, name="tongue.obj", writer=write_obj):
    writer(c.path(name), v, f)
    tongue(s)["file"] = c.path(name)


# --- the cases -------------------------------------------------------------------------------------------------

def empty_file(c):
    s = base_scene()
    open(c.path("tongue.obj"), "w").close()
    tongue(s)["file"] = c.path("tongue.obj")
    c.reconstruct(c.scene(s), [2], r"tongue.*(empty|no triangles|no faces)")


def garbage_obj(c):
    s = base_scene()
    rnd = random.Random(20)
    with open(c.path("tongue.obj"), "wb") as f:
        f.write(bytes(rnd.randrange(256) for _ in range(65536)))
    tongue(s)["file"] = c.path("tongue.obj")
    c.reconstruct(c.scene(s), [2], r"tongue\.obj")


def truncated_ply(c):
    s = base_scene()
    with open(os.path.join(PHANTOM, "tongue.ply"), "rb") as f:
        data = f.read()
    with open(c.path("tongue.ply"), "wb") as f:
        f.write(data[: len(data) // 2])
    tongue(s)["file"] = c.path("tongue.ply")
    c.reconstruct(c.scene(s), [2], r"tongue\.ply.*(truncated|end of file|short)")


def truncated_stl(c):
    s = base_scene()
    v, f = read_ply(os.path.join(PHANTOM, "tongue.ply"))
    write_binary_stl(c.path("full.stl"), v, f)
    with open(c.path("full.stl"), "rb") as src, open(c.path("tongue.stl"), "wb") as dst:
        data = src.read()
        dst.write(data[: len(data) // 2 + 7])
    os.remove(c.path("full.stl"))
    tongue(s)["file"] = c.path("tongue.stl")
    c.reconstruct(c.scene(s), [2], r"tongue\.stl")


def face_index_past_end(c):
    s = base_scene()
    v, f = read_ply(os.path.join(PHANTOM, "tongue.ply"))
    f = list(f)
    f[10] = (f[10][0], f[10][1], len(v) + 5)
    replace_tongue(c, s, v, f)
    c.reconstruct(c.scene(s), [2], r"tongue\.obj.*(index|vertex)")


def nan_coordinates(c):
    s = base_scene()
    v, f = read_ply(os.path.join(PHANTOM, "tongue.ply"))
    v = list(v)
    v[3] = (float("nan"), v[3][1], v[3][2])
    with open(c.path("tongue.obj"), "w") as out:
        out.write("".join(("v nan %r %r\n" % p[1:]) if i == 3 else "v %r %r %r\n" % p for i, p in enumerate(v)))
        out.write("".join("f %d %d %d\n" % (a + 1, b + 1, cc + 1) for a, b, cc in f))
    tongue(s)["file"] = c.path("tongue.obj")
    c.reconstruct(c.scene(s), [2], r"tongue\.obj.*(NaN|nan|finite)")


def inf_coordinates(c):
    s = base_scene()
    v, f = read_ply(os.path.join(PHANTOM, "tongue.ply"))
    with open(c.path("tongue.obj"), "w") as out:
        out.write("".join(("v inf %r %r\n" % p[1:]) if i == 7 else "v %r %r %r\n" % p for i, p in enumerate(v)))
        out.write("".join("f %d %d %d\n" % (a + 1, b + 1, cc + 1) for a, b, cc in f))
    tongue(s)["file"] = c.path("tongue.obj")
    c.reconstruct(c.scene(s), [2], r"tongue\.obj.*(inf|finite)")


def huge_coordinates(c):
    s = base_scene()
    v, f = read_ply(os.path.join(PHANTOM, "tongue.ply"))
    replace_tongue(c, s, [(x * 1e10, y * 1e10, z * 1e10) for x, y, z in v], f)
    c.reconstruct(c.scene(s), [2], r"extends over .* mm")


def one_point(c):
    s = base_scene()
    v, f = read_ply(os.path.join(PHANTOM, "tongue.ply"))
    replace_tongue(c, s, [(1.0, 2.0, 3.0)] * len(v), f)
    c.reconstruct(c.scene(s), [2], r"tongue.*degenerate")


def zero_area_faces(c):
    s = base_scene()
    v = [(float(i), 0.5 * i, 0.0) for i in range(300)]  # all on one line
    f = [(i, i + 1, i + 2) for i in range(298)]
    replace_tongue(c, s, v, f)
    c.reconstruct(c.scene(s), [2], r"tongue.*degenerate")


def duplicate_faces(c):
    s = base_scene()
    v, f = read_ply(os.path.join(PHANTOM, "tongue.ply"))
    replace_tongue(c, s, v, list(f) + list(f[:50]))
    c.reconstruct(c.scene(s), [2], r"tongue.*duplicate faces")


def inverted_normals(c):
    s = base_scene()
    v, f = read_ply(os.path.join(PHANTOM, "tongue.ply"))
    replace_tongue(c, s, v, [(a, cc, b) for a, b, cc in f])
    c.reconstruct(c.scene(s), [2], r"tongue.*inwards")


def self_intersecting(c):
    s = base_scene()
    v, f = read_ply(os.path.join(PHANTOM, "tongue.ply"))
    # A second copy of the tongue shifted by 3 mm, in the same mesh: a closed surface that crosses itself.
    n = len(v)
    v2 = list(v) + [(x + 3.0, y, z) for x, y, z in v]
    f2 = list(f) + [(a + n, b + n, cc + n) for a, b, cc in f]
    replace_tongue(c, s, v2, f2)
    c.reconstruct(c.scene(s), [2], r"tongue.*(self-intersect|intersects itself)")


def non_manifold_fans(c):
    s = base_scene()
    v, f = read_ply(os.path.join(PHANTOM, "tongue.ply"))
    v = list(v)
    f = list(f)
    # Three extra fins on one edge of the tongue: that edge is shared by five faces.
    a, b, _ = f[0]
    for k in range(3):
        v.append((v[a][0] + 5.0 + k, v[a][1] + 2.0 * k, v[a][2] + 1.0))
        f.append((a, b, len(v) - 1))
    replace_tongue(c, s, v, f)
    c.reconstruct(c.scene(s), [2], r"tongue.*non-manifold")


def huge_articulator(c):
    """5 million triangles: a finely subdivided copy of the tongue (1:4 splits). Must reconstruct (exit 0)."""
    s = base_scene()
    v, f = read_ply(os.path.join(PHANTOM, "tongue.ply"))
    v = list(v)
    while len(f) < 5_000_000:
        mid, nf = {}, []

        def m(i, j):
            key = (min(i, j), max(i, j))
            if key not in mid:
                mid[key] = len(v)
                v.append(tuple((p + q) / 2 for p, q in zip(v[i], v[j])))
            return mid[key]

        for a, b, cc in f:
            ab, bc, ca = m(a, b), m(b, cc), m(cc, a)
            nf += [(a, ab, ca), (ab, b, bc), (ca, bc, cc), (ab, bc, ca)]
        f = nf
    with open(c.path("tongue.ply"), "wb") as out:
        out.write(("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty double x\nproperty double y\n"
                   "property double z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n"
                   % (len(v), len(f))).encode())
        out.write(b"".join(struct.pack("<3d", *p) for p in v))
        out.write(b"".join(struct.pack("<B3i", 3, *t) for t in f))
    tongue(s)["file"] = c.path("tongue.ply")
    c.reconstruct(c.scene(s), [0], r"")
    c.spec["triangles"] = len(f)


def identical_articulators(c):
    s = base_scene()
    t = dict(tongue(s))
    t["name"] = "tongue_copy"
    s["articulators"].append(t)
    c.reconstruct(c.scene(s), [2], r"identical")


def landmarks_inside_articulator(c):
    s = base_scene()
    g, l = s["landmarks"]["glottis"], s["landmarks"]["lips"]
    lo = [min(p, q) - 30 for p, q in zip(g, l)]
    hi = [max(p, q) + 30 for p, q in zip(g, l)]
    v = [(x, y, z) for z in (lo[2], hi[2]) for y in (lo[1], hi[1]) for x in (lo[0], hi[0])]
    f = [(0, 2, 3), (0, 3, 1), (4, 5, 7), (4, 7, 6), (0, 1, 5), (0, 5, 4), (2, 6, 7), (2, 7, 3), (0, 4, 6),
         (0, 6, 2), (1, 3, 7), (1, 7, 5)]
    write_obj(c.path("block.obj"), v, f)
    s["articulators"].append({"name": "block", "role": "other", "file": c.path("block.obj"), "units": "mm"})
    c.reconstruct(c.scene(s), [2], r"block.*contains both landmarks")


def landmarks_swapped(c):
    s = base_scene()
    lm = s["landmarks"]
    lm["glottis"], lm["lips"] = lm["lips"], lm["glottis"]
    lm["midline"] = lm["midline"][::-1]
    c.reconstruct(c.scene(s), [2], r"swapped")


def landmarks_1km_apart(c):
    s = base_scene()
    s["landmarks"]["lips"] = [0.0, 1.0e6, 0.0]
    del s["landmarks"]["midline"]
    s["reconstruction"] = {"grid": "semi_polar"}
    c.reconstruct(c.scene(s), [2], r"(apart|extends over)")


def metres_declared_mm(c):
    s = base_scene()
    for a in s["articulators"]:
        v, f = read_ply(a["file"])
        write_obj(c.path(a["name"] + ".obj"), [(x / 1000, y / 1000, z / 1000) for x, y, z in v], f)
        a["file"] = c.path(a["name"] + ".obj")
    lm = s["landmarks"]
    lm["glottis"] = [x / 1000 for x in lm["glottis"]]
    lm["lips"] = [x / 1000 for x in lm["lips"]]
    lm["midline"] = [[x / 1000 for x in p] for p in lm["midline"]]
    c.reconstruct(c.scene(s), [2], r"extends over only .*units")


def json_nested_10000(c):
    c.reconstruct(c.scene(None, text='{"version": 1, "articulators": ' + "[" * 10000 + "]" * 10000 + "}"), [2],
                  r"scene\.json")


def number_1e400(c):
    s = base_scene()
    s["landmarks"]["glottis"][0] = "@@"
    text = json.dumps(s, indent=1).replace('"@@"', "1e400", 1)
    c.reconstruct(c.scene(None, text=text), [2], r"scene\.json.*1e400")


def duplicate_keys(c):
    s = base_scene()
    text = json.dumps(s, indent=1)
    text = text.replace('"version": 1', '"version": 1, "version": 2', 1)
    c.reconstruct(c.scene(None, text=text), [2], r"scene\.json.*(duplicate|version)")


def utf8_and_spaces_in_paths(c):
    """Not an error: a scene in a folder named with UTF-8 and spaces must work (exit 0)."""
    sub = os.path.join(c.dir, "Stimmtrakt – ä ö ü 声道")
    os.makedirs(sub)
    s = base_scene()
    for a in s["articulators"]:
        dst = os.path.join(sub, "mesh " + os.path.basename(a["file"]))
        shutil.copy(a["file"], dst)
        a["file"] = os.path.basename(dst)
    c.spec["out"] = os.path.join(sub, "résultats et sorties")
    c.reconstruct(c.scene(s, name=os.path.join(sub, "scène 1.json")), [0], r"")


def missing_shared(c):
    with open(os.path.join(SRC, "meshes", "artisynth_badin", "scene.json")) as f:
        s = json.load(f)
    for a in s["articulators"]:
        a["file"] = os.path.join(c.dir, "no_shared_here", os.path.basename(a["file"]))
    c.reconstruct(c.scene(s), [2], r"(tongue|articulators/0).*no_shared_here")


def out_is_a_file(c):
    s = base_scene()
    with open(c.path("out"), "w") as f:
        f.write("I am a file\n")
    c.spec["out_is_file"] = True
    c.reconstruct(c.scene(s), [2], r"out.*(is a file|cannot create|not a directory)")


CASES = [empty_file, garbage_obj, truncated_ply, truncated_stl, face_index_past_end, nan_coordinates,
         inf_coordinates, huge_coordinates, one_point, zero_area_faces, duplicate_faces, inverted_normals,
         self_intersecting, non_manifold_fans, huge_articulator, identical_articulators, landmarks_inside_articulator,
         landmarks_swapped, landmarks_1km_apart, metres_declared_mm, json_nested_10000, number_1e400,
         duplicate_keys, utf8_and_spaces_in_paths, missing_shared, out_is_a_file]
HEAVY = {"huge_articulator"}


def main(argv):
    if argv[1:] == ["--list"]:
        print("\n".join(c.__name__ for c in CASES))
        return 0
    out, names = argv[1], argv[2:]
    by_name = {c.__name__: c for c in CASES}
    todo = names or [c.__name__ for c in CASES if c.__name__ not in HEAVY]
    for n in todo:
        if n not in by_name:
            print("unknown case " + n, file=sys.stderr)
            return 2
        c = Case(out, n)
        by_name[n](c)
        c.done()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
