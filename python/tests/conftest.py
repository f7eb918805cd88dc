"""Shared fixtures of the Python tests (run by ctest: python/CMakeLists.txt sets PYTHONPATH and the paths)."""
import os
import subprocess

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.environ.get("VTRECON_SOURCE_DIR", os.path.dirname(os.path.dirname(HERE)))
TOOL = os.environ.get("VTRECON_TOOL", os.path.join(SOURCE_DIR, "build", "tool", "vtrecon"))
PHANTOM_SCENE = os.path.join(SOURCE_DIR, "meshes", "phantom_default", "scene.json")


def run_tool(*args):
    """Runs the vtrecon CLI; returns (exit code, stdout, the stderr lines without the '[level] ' prefix)."""
    p = subprocess.run([TOOL, *map(str, args)], capture_output=True, text=True)
    errs = [line.split("] ", 1)[1] if line.startswith("[") and "] " in line else line for line in p.stderr.splitlines()]
    return p.returncode, p.stdout, errs


@pytest.fixture(scope="session")
def cli_phantom(tmp_path_factory):
    """`vtrecon reconstruct` of the bundled default phantom (meshes/phantom_default), once per session."""
    out = tmp_path_factory.mktemp("cli_phantom")
    code, _, errs = run_tool("--quiet", "reconstruct", PHANTOM_SCENE, "--out", out)
    assert code == 0, errs
    return out


@pytest.fixture(scope="session")
def py_phantom():
    """The same reconstruction through the Python package."""
    import vtrecon
    return vtrecon.reconstruct(vtrecon.load_scene(PHANTOM_SCENE))


def read_ascii_ply(path):
    """A minimal reader of the labelled ASCII PLY we write: exact floats via Python's float()."""
    with open(path) as f:
        lines = f.read().splitlines()
    end = lines.index("end_header")
    nv = int(next(l for l in lines if l.startswith("element vertex")).split()[2])
    nf = int(next(l for l in lines if l.startswith("element face")).split()[2])
    v = [[float(x) for x in l.split()] for l in lines[end + 1:end + 1 + nv]]
    f = [[int(x) for x in l.split()] for l in lines[end + 1 + nv:end + 1 + nv + nf]]
    return v, [r[1:4] for r in f], [r[4] for r in f]
