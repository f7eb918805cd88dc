"""The example of docs/python.md runs as written (paths made absolute), and writes what it says."""
import os
import re

import pytest

from conftest import PHANTOM_SCENE, SOURCE_DIR


def test_docs_python_example_runs(tmp_path, monkeypatch):
    pytest.importorskip("matplotlib")
    pytest.importorskip("meshio")
    text = open(os.path.join(SOURCE_DIR, "docs", "python.md")).read()
    code = next(b for b in re.findall(r"```python\n(.*?)```", text, re.S) if "load_scene" in b)
    code = code.replace('"meshes/phantom_default/scene.json"', repr(PHANTOM_SCENE))
    monkeypatch.chdir(tmp_path)
    env = {}
    exec(compile(code, "docs/python.md", "exec"), env)
    assert env["r"].certified and env["img"].shape == (480, 640, 3)
    for f in ("area_function.png", "cavity.vtu", "results/py/cavity.ply", "results/py/area_function.csv"):
        assert (tmp_path / f).exists(), f
    import meshio
    m = meshio.read(tmp_path / "cavity.vtu")
    assert (m.cell_data["label"][0] == env["s"].labels).all()
