#!/usr/bin/env python3
"""Writes the libFuzzer seed corpora under tests/fuzz/corpus/<target>/ (committed; rerun after a format change).
Seeds are small valid files of each format plus a few near-misses, so the fuzzer starts inside the grammar."""
import os
import struct
import sys

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus")


def put(target, name, data):
    d = os.path.join(root, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


# A unit tetrahedron and a unit cube.
tv = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
tf = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
cv = [(x, y, z) for z in (0, 1) for y in (0, 1) for x in (0, 1)]
cq = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]

# OBJ
put("obj", "tet.obj", "".join(f"v {x} {y} {z}\n" for x, y, z in tv) + "".join(f"f {a+1} {b+1} {c+1}\n" for a, b, c in tf))
put("obj", "cube_quads.obj", "# cube\no cube\n" + "".join(f"v {x}.0 {y}.0 {z}.0\n" for x, y, z in cv) +
    "vn 0 0 1\nvt 0 0\n" + "".join("f " + " ".join(f"{i+1}/1/1" for i in q) + "\n" for q in cq))
put("obj", "negative_indices.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\ng part\ns off\nusemtl x\nmtllib a.mtl\n")
put("obj", "exponents.obj", "v 1e2 -2.5E-3 +3\nv 1e400 0 0\nv nan 0 0\nv 0 1 0\nf 1//1 2//1 4//1\n")

# PLY
def ply_header(fmt, nv, nf, vtype="float", label=True):
    h = f"ply\nformat {fmt} 1.0\ncomment seed\nelement vertex {nv}\n"
    h += f"property {vtype} x\nproperty {vtype} y\nproperty {vtype} z\n"
    h += f"element face {nf}\nproperty list uchar int vertex_indices\n"
    if label:
        h += "property int label\n"
    return h + "end_header\n"

put("ply", "tet_ascii.ply", ply_header("ascii", 4, 4) + "".join(f"{x} {y} {z}\n" for x, y, z in tv) +
    "".join(f"3 {a} {b} {c} {i}\n" for i, (a, b, c) in enumerate(tf)))
put("ply", "cube_quads_ascii.ply", ply_header("ascii", 8, 6, label=False) + "".join(f"{x} {y} {z}\n" for x, y, z in cv) +
    "".join("4 " + " ".join(map(str, q)) + "\n" for q in cq))
for endian, fmt in (("<", "binary_little_endian"), (">", "binary_big_endian")):
    for vt, code in (("float", "f"), ("double", "d")):
        body = b"".join(struct.pack(endian + code * 3, *v) for v in tv)
        body += b"".join(struct.pack(endian + "B3ii", 3, a, b, c, i) for i, (a, b, c) in enumerate(tf))
        put("ply", f"tet_{fmt}_{vt}.ply", ply_header(fmt, 4, 4, vt).encode() + body)
put("ply", "extra_element.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
    "property float z\nproperty uchar red\nelement edge 1\nproperty int vertex1\nproperty int vertex2\n"
    "element face 1\nproperty list uint8 uint32 vertex_indices\nend_header\n0 0 0 1\n1 0 0 2\n0 1 0 3\n0 1\n3 0 1 2\n")

# assimp path: first byte picks the extension (0 -> .stl, 1 -> .off)
stl_ascii = "solid t\n" + "".join(
    "facet normal 0 0 0\nouter loop\n" + "".join(f"vertex {tv[i][0]} {tv[i][1]} {tv[i][2]}\n" for i in f) +
    "endloop\nendfacet\n" for f in tf) + "endsolid t\n"
put("assimp", "tet_ascii.stl", b"\x00" + stl_ascii.encode())
stl_bin = b"seed".ljust(80, b" ") + struct.pack("<I", len(tf))
for f in tf:
    stl_bin += struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *tv[i]) for i in f) + b"\x00\x00"
put("assimp", "tet_binary.stl", b"\x00" + stl_bin)
off = "OFF\n8 6 0\n" + "".join(f"{x} {y} {z}\n" for x, y, z in cv) + "".join("4 " + " ".join(map(str, q)) + "\n" for q in cq)
put("assimp", "cube.off", b"\x01" + off.encode())

# Scene JSON
scene = """{"version": 1, "name": "s", "articulators": [
 {"name": "a", "role": "tongue", "file": "m.obj", "units": "mm"},
 {"name": "b", "role": "pharynx", "file": "m.obj", "units": "cm", "transform": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}],
 "landmarks": {"units": "mm", "glottis": [0, 0, 0], "lips": [0, 0, 100], "midline": [[0,0,0],[0,0,50],[0,0,100]]},
 "reconstruction": {"method": "GC", "spacing": 2}}
"""
put("scene", "scene.json", scene)
put("scene", "minimal.json", '{"version": 1, "articulators": [{"name": "a", "role": "tongue", "file": "m.obj"}],'
    ' "landmarks": {"glottis": [0,0,0], "lips": [0,0,1]}}')
put("scene", "nested.json", '{"version": 1, "articulators": [[[[{}]]]], "landmarks": {"glottis": [1e400, -0, 1e-400]}}')
put("scene", "fem.json", '{"version": 1, "articulators": [{"name": "t", "role": "tongue", "file": "m.node", '
    '"units": "m"}], "landmarks": {"glottis": [0,0,0], "lips": [0,0,1]}}')

# ANSYS .node + .elem (split at the first NUL byte): one hexahedron, one tetrahedron
hexn = "".join(f"{i+1} {x} {y} {z}\n" for i, (x, y, z) in enumerate(cv))
hexe = "1 2 4 3 5 6 8 7 1 1 1 1 0 1\n"
put("fem_ansys", "hex.bin", (hexn + "\0" + hexe).encode())
tetn = "".join(f"{i+1} {x} {y} {z}\n" for i, (x, y, z) in enumerate(tv))
put("fem_ansys", "tet.bin", (tetn + "\0" + "1 2 3 3 4 4 4 4 1 1 1 1 0 1\n").encode())
put("fem_ansys", "two_hex.bin", (hexn + "".join(f"{i+9} {x} {y} {z+1}\n" for i, (x, y, z) in enumerate(cv[4:])) + "\0"
    + hexe + "5 6 8 7 9 10 12 11 1 1 1 1 0 2\n").encode())

# TetGen .node + .ele
tg_node = "# tetgen\n4 3 0 0\n" + "".join(f"{i} {x} {y} {z}\n" for i, (x, y, z) in enumerate(tv))
put("fem_tetgen", "tet0.bin", (tg_node + "\0" + "1 4 0\n0 0 1 2 3\n").encode())
tg_node1 = "5 3 1 1\n" + "".join(f"{i+1} {x} {y} {z} 0.5 1\n" for i, (x, y, z) in enumerate(tv + [(1, 1, 1)]))
put("fem_tetgen", "two_tets1.bin", (tg_node1 + "\0" + "2 4 1\n1 1 2 3 4 7\n2 2 3 4 5 7\n").encode())
put("fem_tetgen", "tet10.bin", (tg_node + "\0" + "1 10 0\n0 0 1 2 3 0 1 2 3 0 1\n").encode())

# MSH 4.1 and 2.2: one tetrahedron (physical 1) and its four faces (physical 2), with names
names = '$PhysicalNames\n2\n2 2 "wall_0"\n3 1 "air"\n$EndPhysicalNames\n'
n41 = "$Nodes\n1 4 1 4\n3 1 0 4\n1\n2\n3\n4\n" + "".join(f"{x} {y} {z}\n" for x, y, z in tv) + "$EndNodes\n"
e41 = ("$Elements\n2 5 1 5\n2 1 2 4\n" + "".join(f"{i+1} {a+1} {b+1} {c+1}\n" for i, (a, b, c) in enumerate(tf)) +
       "3 1 4 1\n5 1 2 3 4\n$EndElements\n")
ent = "$Entities\n0 0 1 1\n1 0 0 0 1 1 1 1 2 0\n1 0 0 0 1 1 1 1 1 0\n$EndEntities\n"
put("msh", "tet41.msh", "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n" + names + ent + n41 + e41)
n22 = "$Nodes\n4\n" + "".join(f"{i+1} {x} {y} {z}\n" for i, (x, y, z) in enumerate(tv)) + "$EndNodes\n"
e22 = ("$Elements\n5\n" + "".join(f"{i+1} 2 2 2 1 {a+1} {b+1} {c+1}\n" for i, (a, b, c) in enumerate(tf)) +
       "5 4 2 1 1 1 2 3 4\n$EndElements\n")
put("msh", "tet22.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n" + names + n22 + e22)
put("msh", "binary_flag.msh", "$MeshFormat\n4.1 1 8\n$EndMeshFormat\n")

# Area-function CSV, both headers
put("area_function", "story.csv", "x_cm_from_glottis,area_cm2\n0.19841,0.4500\n0.59524,0.2000\n0.99206,0.2600\n")
put("area_function", "reconstruction.csv", "s_mm,area_mm2,total_area_mm2,polygons,perimeter_mm,leaked\n"
    "0.05,120,120,1,40,0\n2,130.5,131,2,41,0\n4,0,0,0,0,1\n6,90,90,1,35,0\n")
put("area_function", "no_perimeter.csv", "area_mm2,s_mm\n10,0\n20,1\n")
print("seed corpora written under", root, file=sys.stderr)
