"""Every surface file `vtrecon reconstruct` writes, read back by meshio (Debian 5.0), VTK (python3-vtk9) and assimp
(assimp-utils): same counts and labels as the surface itself. docs/outputs.md lists which reader sees what."""
import re
import shutil
import subprocess

import numpy as np
import pytest

meshio = pytest.importorskip("meshio")


@pytest.fixture(scope="module")
def expected(py_phantom):
    s = py_phantom.surface
    assert py_phantom.certified and s.labels.size == s.faces.shape[0]
    return s


def label_names(labels):
    import vtrecon
    return [vtrecon.Mesh(np.zeros((3, 3)), np.array([[0, 1, 2]]), np.array([l])).label_names[l]
            for l in np.unique(labels)]


def test_meshio_reads_the_labelled_ply(cli_phantom, expected):
    m = meshio.read(cli_phantom / "cavity.ply")
    assert np.array_equal(m.points, expected.vertices)
    assert len(m.cells) == 1 and m.cells[0].type == "triangle"
    assert np.array_equal(m.cells[0].data, expected.faces)
    assert np.array_equal(m.cell_data["label"][0], expected.labels)


def test_meshio_reads_obj_groups_in_label_order(cli_phantom, expected):
    m = meshio.read(cli_phantom / "cavity.obj")
    assert np.array_equal(m.points, expected.vertices)
    labels, counts = np.unique(expected.labels, return_counts=True)
    assert [len(c.data) for c in m.cells] == list(counts)
    order = np.argsort(expected.labels, kind="stable")
    assert np.array_equal(np.concatenate([c.data for c in m.cells]), expected.faces[order])


def test_meshio_reads_the_stl(cli_phantom, expected):
    m = meshio.read(cli_phantom / "cavity.stl")
    assert sum(len(c.data) for c in m.cells) == expected.faces.shape[0]


def test_vtk_reads_the_vtp_with_labels_and_names(cli_phantom, expected):
    vtk = pytest.importorskip("vtk")
    from vtk.util.numpy_support import vtk_to_numpy
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(str(cli_phantom / "cavity.vtp"))
    r.Update()
    pd = r.GetOutput()
    assert pd.GetNumberOfPoints() == expected.vertices.shape[0]
    assert pd.GetNumberOfPolys() == expected.faces.shape[0]
    assert np.array_equal(vtk_to_numpy(pd.GetPoints().GetData()), expected.vertices)
    assert np.array_equal(vtk_to_numpy(pd.GetCellData().GetArray("label")), expected.labels)
    names = pd.GetFieldData().GetAbstractArray("label_name")
    assert [names.GetValue(i) for i in range(names.GetNumberOfValues())] == label_names(expected.labels)
    values = vtk_to_numpy(pd.GetFieldData().GetArray("label_value"))
    assert np.array_equal(values, np.unique(expected.labels))


@pytest.mark.parametrize("name,reader", [("cavity.ply", "vtkPLYReader"), ("cavity.obj", "vtkOBJReader"),
                                         ("cavity.stl", "vtkSTLReader")])
def test_vtk_reads_ply_obj_stl(cli_phantom, expected, name, reader):
    vtk = pytest.importorskip("vtk")
    r = getattr(vtk, reader)()
    r.SetFileName(str(cli_phantom / name))
    r.Update()
    assert r.GetOutput().GetNumberOfCells() == expected.faces.shape[0]
    if name == "cavity.obj":  # one group per label, in label order
        from vtk.util.numpy_support import vtk_to_numpy
        groups = vtk_to_numpy(r.GetOutput().GetCellData().GetArray("GroupIds"))
        _, counts = np.unique(groups, return_counts=True)
        assert list(counts) == list(np.unique(expected.labels, return_counts=True)[1])


def assimp_meshes(path):
    """(name, vertices, faces) per mesh as `assimp info` lists them."""
    if shutil.which("assimp") is None:
        pytest.skip("assimp (assimp-utils) is not installed")
    out = subprocess.run(["assimp", "info", str(path)], capture_output=True, text=True, check=True).stdout
    return [(m[0], int(m[1]), int(m[2])) for m in re.findall(r"^\s+\d+ \((.*)\): \[(\d+) / \d+ / (\d+) \|", out, re.M)]


def test_assimp_reads_obj_groups_as_meshes_named_by_label(cli_phantom, expected):
    meshes = assimp_meshes(cli_phantom / "cavity.obj")
    labels, counts = np.unique(expected.labels, return_counts=True)
    assert [(n, f) for n, _, f in meshes] == list(zip(label_names(expected.labels), counts))


@pytest.mark.parametrize("name", ["cavity.ply", "cavity.stl"])
def test_assimp_reads_ply_and_stl(cli_phantom, expected, name):
    meshes = assimp_meshes(cli_phantom / name)
    assert sum(f for _, _, f in meshes) == expected.faces.shape[0]
