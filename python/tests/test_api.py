"""The Python API against the CLI: same area function and surface bit for bit, same error messages."""
import json
import os
import pickle
import threading

import numpy as np
import pytest

import vtrecon
from conftest import PHANTOM_SCENE, read_ascii_ply, run_tool


def test_version_and_error_types():
    assert vtrecon.__version__.count(".") == 2
    assert issubclass(vtrecon.InputError, ValueError)
    assert issubclass(vtrecon.RunError, RuntimeError)


def test_area_function_is_the_clis_bit_for_bit(cli_phantom, py_phantom):
    af = py_phantom.area_function
    rows = ["s_mm,area_mm2,total_area_mm2,polygons,perimeter_mm,leaked"]
    for s, a, t, n, p, l in zip(af["s_mm"], af["area_mm2"], af["total_area_mm2"], af["polygons"],
                                af["perimeter_mm"], af["leaked"]):
        rows.append("%.10g,%.10g,%.10g,%d,%.10g,%d" % (s, a, t, n, p, l))
    with open(cli_phantom / "area_function.csv") as f:
        assert f.read().splitlines() == rows
    assert len(rows) > 50


def test_surface_is_the_clis_bit_for_bit(cli_phantom, py_phantom):
    assert py_phantom.certified
    v, f, labels = read_ascii_ply(cli_phantom / "cavity.ply")
    s = py_phantom.surface
    assert s.vertices.dtype == np.float64 and s.faces.dtype == np.int32 and s.labels.dtype == np.int32
    assert np.array_equal(s.vertices, np.array(v))
    assert np.array_equal(s.faces, np.array(f))
    assert np.array_equal(s.labels, np.array(labels))
    assert np.array_equal(py_phantom.labels, s.labels)


def test_report_and_sections_match_the_clis(cli_phantom, py_phantom):
    with open(cli_phantom / "report.json") as f:
        cli = json.load(f)
    rep = py_phantom.report
    for key in ("planes", "leaked_planes", "options", "surface", "shifted_planes", "warnings"):
        assert rep[key] == cli[key], key
    # sections.json carries no timing (the per-plane detection times are in report.json times_s): equal as they are.
    with open(cli_phantom / "sections.json") as f:
        cli_sections = json.load(f)["sections"]
    py_sections = py_phantom.sections
    assert py_sections == cli_sections and len(py_sections) > 50
    assert {"polygons", "plane", "area_mm2"} <= set(py_sections[10])


def test_options_are_keyword_arguments_named_as_the_json_keys(py_phantom):
    r = vtrecon.reconstruct(PHANTOM_SCENE, spacing_mm=4.0, loft="none")
    assert r.report["options"]["spacing_mm"] == 4.0
    assert len(r.area_function["s_mm"]) < len(py_phantom.area_function["s_mm"]) * 0.6
    assert r.surface.faces.shape == (0, 3)


def test_scene_from_arrays_gives_the_same_result(py_phantom):
    sc = vtrecon.load_scene(PHANTOM_SCENE)
    arrays = [{k: a[k] for k in ("name", "role", "vertices", "faces")} for a in sc.articulators]
    again = vtrecon.Scene.from_arrays(arrays, sc.glottis, sc.lips, sc.midline, sc.reconstruction)
    r = vtrecon.reconstruct(again)
    assert np.array_equal(r.area_function["area_mm2"], py_phantom.area_function["area_mm2"])
    assert np.array_equal(r.surface.vertices, py_phantom.surface.vertices)
    sc2 = pickle.loads(pickle.dumps(sc))
    assert sc2.names == sc.names
    assert all(np.array_equal(a["vertices"], b["vertices"]) for a, b in zip(sc.articulators, sc2.articulators))


def _cli_and_python_messages(scene_file, tmp_path):
    code, _, errs = run_tool("reconstruct", scene_file, "--out", tmp_path / "out")
    assert code == 2
    with pytest.raises(vtrecon.InputError) as e:
        vtrecon.reconstruct(vtrecon.load_scene(str(scene_file)))
    return errs[-1], str(e.value)


def test_errors_carry_the_clis_messages(tmp_path):
    # 1. a missing scene file
    cli, py = _cli_and_python_messages(tmp_path / "missing.json", tmp_path)
    assert cli == py and "missing.json" in py
    # 2. a bad option value in the scene's reconstruction object
    with open(PHANTOM_SCENE) as f:
        scene = json.load(f)
    base = os.path.dirname(PHANTOM_SCENE)
    for a in scene["articulators"]:
        a["file"] = os.path.join(base, a["file"])
    scene.pop("reconstruction", None)
    bad = dict(scene, reconstruction={"spacing_mm": -1})
    (tmp_path / "bad_option.json").write_text(json.dumps(bad))
    cli, py = _cli_and_python_messages(tmp_path / "bad_option.json", tmp_path)
    assert cli == py and "/reconstruction/spacing_mm" in py
    # 3. an unknown articulator role
    bad = json.loads(json.dumps(scene))
    bad["articulators"][0]["role"] = "nose"
    (tmp_path / "bad_role.json").write_text(json.dumps(bad))
    cli, py = _cli_and_python_messages(tmp_path / "bad_role.json", tmp_path)
    assert cli == py and "/articulators/0/role" in py
    # a bad keyword argument names itself
    with pytest.raises(ValueError, match="keyword arguments: /reconstruction/method: expected one of"):
        vtrecon.reconstruct(PHANTOM_SCENE, method="XX")


def test_the_gil_is_released_while_reconstructing():
    sc = vtrecon.load_scene(PHANTOM_SCENE)
    done = threading.Event()
    worker = threading.Thread(target=lambda: (vtrecon.reconstruct(sc, loft="none"), done.set()))
    ticks = 0
    worker.start()
    while not done.is_set():
        ticks += 1  # only advances while the reconstruction does not hold the GIL
    worker.join()
    assert ticks > 10000


def test_check_mesh_and_tetrahedralize(py_phantom):
    c = vtrecon.check_mesh(py_phantom.surface)
    assert c["certified"] and c["problems"] == [] and c["faces"] == len(py_phantom.labels)
    s = py_phantom.surface
    c2 = vtrecon.check_mesh(s.vertices, s.faces[:-1])  # one face removed: open
    assert not c2["certified"] and c2["boundary_edges"] == 3
    tets, diag = vtrecon.tetrahedralize(s, cell_size_mm=4.0, facet_size_mm=4.0)
    q = tets.quality()
    assert q["tets"] == len(tets.tets) > 100 and q["inverted"] == 0
    assert set(np.unique(tets.boundary_labels)) <= set(np.unique(s.labels))
    with pytest.raises(vtrecon.InputError, match="unknown option 'cell_size'"):
        vtrecon.tetrahedralize(s, cell_size=4.0)


def test_acoustics_of_the_area_function(cli_phantom, py_phantom):
    a = vtrecon.acoustics(py_phantom.area_function)
    code, _, errs = run_tool("acoustics", cli_phantom, "--out", cli_phantom / "ac")
    assert code == 0, errs
    with open(cli_phantom / "ac" / "formants.json") as f:
        cli = json.load(f)
    # the CLI reads area_function.csv (10 significant digits): equal to that precision
    f, fc = a["formants_Hz"], cli["formants_Hz"]
    assert f["F1"] == pytest.approx(fc["F1"], rel=1e-7) and 200 < f["F1"] < 1200
    assert f["F2"] == pytest.approx(fc["F2"], rel=1e-7)
    assert a["frequency_Hz"].shape == a["u_lips"].shape and a["u_lips"].dtype == np.complex128


def test_render_returns_an_rgb_array(py_phantom):
    sc = vtrecon.load_scene(PHANTOM_SCENE)
    img = vtrecon.render(sc, py_phantom.surface, view="lateral", width=160, height=120, articulator_opacity=0.3)
    assert img.shape == (120, 160, 3) and img.dtype == np.uint8
    non_white = np.count_nonzero(np.any(img < 250, axis=2))
    assert 0.05 * 160 * 120 < non_white < 0.95 * 160 * 120
    with pytest.raises(vtrecon.InputError):
        vtrecon.render(sc, view="sideways")


def test_phantom_writes_the_scene_the_cli_writes(tmp_path):
    p = vtrecon.phantom(vowel="i", resolution=0.5, out=str(tmp_path / "ph"))
    assert os.path.exists(p["scene_file"])
    sc = vtrecon.load_scene(p["scene_file"])
    assert sc.names == p["scene"].names and len(sc.names) >= 5
    assert p["cavity"].labels.size == p["cavity"].faces.shape[0]
    assert p["ground_truth"]["volumes"] if "volumes" in p["ground_truth"] else p["ground_truth"]
    with pytest.raises(vtrecon.InputError):
        vtrecon.phantom(vowel="zz")
