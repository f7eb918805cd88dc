"""VTRecon: vocal-tract reconstruction from articulator meshes (docs/python.md).

Arrays are numpy: vertices N x 3 float64 (mm), faces M x 3 int32, labels M int32. Errors are
:class:`InputError` (a ValueError: bad input) and :class:`RunError` (a RuntimeError: the run failed), with the
same one-line messages as the ``vtrecon`` command-line tool.
"""
from . import _vtrecon
from ._vtrecon import (InputError, Mesh, Result, RunError, Scene, TetMesh, acoustics, load_mesh, load_scene,
                       phantom, render)

__version__ = _vtrecon.__version__

__all__ = ["InputError", "RunError", "Mesh", "Scene", "Result", "TetMesh", "load_scene", "load_mesh",
           "reconstruct", "check_mesh", "tetrahedralize", "acoustics", "render", "phantom", "sweep",
           "__version__"]


def reconstruct(scene, *, time_limit_s=0.0, **options):
    """Reconstructs one frame, as ``vtrecon reconstruct`` does.

    ``scene`` is a :class:`Scene` or a scene file path. Keyword arguments are the keys of the scene's
    ``reconstruction`` object (docs/reconstruct.md: ``method="LoS"``, ``spacing_mm=1.5``, ``gc={"r_min_mm": 0.3}``,
    ...); they replace the scene's values. The GIL is released while the frame is reconstructed.
    ``time_limit_s`` > 0: wall-clock seconds for the call, loading included; past them the frame stops at its next
    stage boundary (a plane, a loft) with a :class:`RunError` naming the limit and the stage. 0: no limit.
    """
    import time
    t0 = time.perf_counter()
    if not isinstance(scene, Scene):
        scene = load_scene(str(scene))
    return _vtrecon._reconstruct(scene, options, float(time_limit_s), time.perf_counter() - t0, "frame")


def check_mesh(mesh, faces=None, *, self_intersections=True):
    """``vtrecon check --json`` of a :class:`Mesh`, or of ``(vertices, faces)``; adds 'certified' and 'problems'."""
    if faces is not None:
        mesh = Mesh(mesh, faces)
    return _vtrecon.check_mesh(mesh, self_intersections)


def tetrahedralize(mesh, faces=None, labels=None, **options):
    """Tetrahedral mesh (CGAL Mesh_3) of a certified, labelled, closed surface, as ``vtrecon reconstruct --volume``.

    Options are the keys of report.json's ``volume_mesh.options`` (``cell_size_mm=2.0``, ``seed=0``, ...).
    Returns ``(TetMesh, diagnostics dict)``.
    """
    if faces is not None:
        mesh = Mesh(mesh, faces, labels)
    return _vtrecon._tetrahedralize(mesh, options)


def __getattr__(name):
    # vtrecon.sweep is a module that can be called: vtrecon.sweep(frames, options, client) runs
    # vtrecon.sweep.sweep. Imported on first use, so `python3 -m vtrecon.sweep` finds it not yet imported.
    if name == "sweep":
        import importlib
        return importlib.import_module(".sweep", __name__)
    raise AttributeError(f"module 'vtrecon' has no attribute {name!r}")
