"""Type stubs of the native module (python/src/*.cpp). Arrays: vertices N x 3 float64 (mm), faces M x 3 int32,
labels M int32."""
from typing import Any, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

class InputError(ValueError):
    """Bad input: a missing or malformed file, a field of the wrong type, an option out of range (CLI exit 2)."""

class RunError(RuntimeError):
    """The input was acceptable but the run could not produce a valid result (CLI exit 1)."""

class Mesh:
    """A triangle mesh in mm, optionally labelled per face (inlet 1, outlet 2, bridge 3, cap 4, wall_k 100+k)."""
    name: str
    def __init__(self, vertices: npt.ArrayLike, faces: npt.ArrayLike, labels: Optional[npt.ArrayLike] = None) -> None: ...
    @property
    def vertices(self) -> npt.NDArray[np.float64]: ...
    @property
    def faces(self) -> npt.NDArray[np.int32]: ...
    @property
    def labels(self) -> npt.NDArray[np.int32]: ...
    @property
    def label_names(self) -> dict[int, str]:
        """{label: name} for the labels present."""
    def save(self, path: str) -> None:
        """Writes .ply (labelled: ASCII, meshio-readable), .stl, .obj (a group per label) or .vtp, atomically."""

class Scene:
    """One frame: articulator meshes with roles, landmarks and the scene's reconstruction options."""
    @staticmethod
    def from_arrays(articulators: Sequence[dict[str, Any]], glottis: npt.ArrayLike, lips: npt.ArrayLike,
                    midline: Optional[npt.ArrayLike] = None, reconstruction: Optional[dict[str, Any]] = None,
                    source: str = "") -> "Scene":
        """articulators: [{"name", "role", "vertices", "faces"}]; roles as in docs/scene.md."""
    @property
    def source(self) -> str: ...
    @property
    def articulators(self) -> list[dict[str, Any]]:
        """[{"name", "role", "file", "vertices", "faces"}]"""
    @property
    def names(self) -> list[str]: ...
    @property
    def glottis(self) -> npt.NDArray[np.float64]: ...
    @property
    def lips(self) -> npt.NDArray[np.float64]: ...
    @property
    def midline(self) -> npt.NDArray[np.float64]: ...
    @property
    def reconstruction(self) -> dict[str, Any]: ...

class Result:
    """One reconstructed frame."""
    @property
    def certified(self) -> bool:
        """The surface passed certification (closed, manifold, outward, free of self-intersections)."""
    @property
    def surface(self) -> Mesh:
        """The labelled cavity surface (longest stretch); empty when lofting failed."""
    @property
    def labels(self) -> npt.NDArray[np.int32]: ...
    @property
    def sections(self) -> list[dict[str, Any]]:
        """One dict per plane, as in sections.json (2D and 3D polygons, per-edge labels, areas, diagnostics)."""
    @property
    def area_function(self) -> dict[str, npt.NDArray[Any]]:
        """s_mm, area_mm2, total_area_mm2, polygons, perimeter_mm, leaked: area_function.csv's columns, unrounded."""
    @property
    def report(self) -> dict[str, Any]:
        """The frame's report.json (without the tool's ground-truth comparisons and file lists)."""
    @property
    def stretches(self) -> list[dict[str, Any]]: ...
    def save(self, out: str) -> list[str]:
        """Writes sections.json, area_function.csv, report.json and (certified) cavity.ply/.stl/.vtp/.obj."""

class TetMesh:
    """A tetrahedral mesh (mm) with labelled boundary triangles."""
    @property
    def nodes(self) -> npt.NDArray[np.float64]: ...
    @property
    def tets(self) -> npt.NDArray[np.int32]: ...
    @property
    def subdomains(self) -> npt.NDArray[np.int32]: ...
    @property
    def boundary_faces(self) -> npt.NDArray[np.int32]: ...
    @property
    def boundary_labels(self) -> npt.NDArray[np.int32]: ...
    def quality(self) -> dict[str, Any]:
        """What `vtrecon quality --json` prints."""
    def save(self, path: str) -> None:
        """.msh (Gmsh 4.1), .vtu, .mesh (MEDIT) or .node (TetGen)."""

def load_scene(path: str) -> Scene:
    """Reads a scene file and its meshes (docs/scene.md), validated like the CLI."""
def load_mesh(path: str) -> Mesh:
    """Reads a mesh (PLY with labels, OBJ, STL, anything assimp reads), welded, in mm."""
def check_mesh(mesh: Mesh, self_intersections: bool = True) -> dict[str, Any]: ...
def acoustics(area_function: Union[dict[str, Any], str], df_Hz: float = 5.0) -> dict[str, Any]:
    """formants.json as a dict (formants_Hz {"F1": ..}, bandwidths_Hz, ...) and the transfer function (frequency_Hz, complex u_lips,
    p_radiated) of Result.area_function, an area-function CSV, or a result folder."""
def render(scene: Scene, surface: Optional[Mesh] = None, view: str = "lateral", width: int = 800, height: int = 600,
           articulators: bool = True, articulator_opacity: float = 1.0, supersample: int = 2) -> npt.NDArray[np.uint8]:
    """An off-screen picture, height x width x 3 RGB; views: lateral, frontal, superior, posterior, oblique."""
def phantom(vowel: str = "a", gap_mm: float = 0.0, overlap_mm: float = 0.0, tissue_mm: float = 10.0,
            branches: Sequence[str] = (), resolution: float = 1.0, noise_mm: float = 0.0, seed: int = 1,
            out: str = "") -> dict[str, Any]:
    """A phantom with a known cavity: {"scene": Scene, "cavity": Mesh, "ground_truth": dict, "scene_file"}."""
def _reconstruct(scene: Scene, options: dict[str, Any], time_limit_s: float = 0.0, elapsed_s: float = 0.0,
                 what: str = "frame") -> Result: ...
def _tetrahedralize(surface: Mesh, options: dict[str, Any]) -> tuple[TetMesh, dict[str, Any]]: ...
