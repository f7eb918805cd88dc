"""VTRecon: vocal-tract reconstruction from articulator meshes (docs/python.md)."""
import os
from typing import Any, Callable, Optional, Sequence, Union

import numpy.typing as npt

from . import sweep as sweep
from ._vtrecon import (InputError as InputError, Mesh as Mesh, Result as Result, RunError as RunError,
                       Scene as Scene, TetMesh as TetMesh, acoustics as acoustics, load_mesh as load_mesh,
                       load_scene as load_scene, phantom as phantom, render as render)

__version__: str

def reconstruct(scene: Union[Scene, str, os.PathLike[str]], *, time_limit_s: float = 0.0, **options: Any) -> Result:
    """Reconstructs one frame as `vtrecon reconstruct` does. Keyword arguments are the keys of the scene's
    "reconstruction" object (docs/reconstruct.md) and replace the scene's values. Releases the GIL while it runs.
    time_limit_s > 0: wall-clock seconds (loading included) after which the frame stops at its next stage with a
    RunError naming the limit and the stage. Raises InputError (bad scene or option, the CLI's message) or
    RunError."""
def check_mesh(mesh: Union[Mesh, npt.ArrayLike], faces: Optional[npt.ArrayLike] = None, *,
               self_intersections: bool = True) -> dict[str, Any]:
    """`vtrecon check --json` of a Mesh or of (vertices, faces), plus "certified" and "problems"."""
def tetrahedralize(mesh: Union[Mesh, npt.ArrayLike], faces: Optional[npt.ArrayLike] = None,
                   labels: Optional[npt.ArrayLike] = None, **options: Any) -> tuple[TetMesh, dict[str, Any]]:
    """CGAL Mesh_3 of a certified labelled surface; options as report.json's volume_mesh.options keys."""
