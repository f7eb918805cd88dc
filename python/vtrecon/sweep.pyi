"""Sweeps over Dask (docs/python.md#sweeps). The module itself is callable: vtrecon.sweep(...) == sweep.sweep(...)."""
from typing import Any, Callable, Optional, Sequence

MANIFEST: str
MANIFEST_FORMAT: str

def read_sequence(path: str) -> tuple[list[dict[str, Any]], dict[str, Any]]:
    """Frames [{"index", "scene", "time_s"}] and the common options of a sequence file."""
def run_frame(frame: dict[str, Any], options: dict[str, Any], out: Optional[str] = None,
              return_surface: bool = True, frame_timeout: float = 0.0) -> dict[str, Any]:
    """One frame; InputError/RunError (a frame past frame_timeout seconds too) come back as ok=False with the
    message."""
def sweep(frames: Sequence[Any], options: Optional[dict[str, Any]] = None, client: Any = None,
          out: Optional[str] = None, retries: int = 2, return_surface: bool = True,
          on_result: Optional[Callable[[dict[str, Any]], None]] = None,
          frame_timeout: float = 0.0, frames_per_task: int = 0) -> list[dict[str, Any]]:
    """Reconstructs every frame (on client, else serially here); one result dict per frame, in frame order."""
def worker_config() -> dict[str, Any]:
    """Dask config for worker processes without Dask's MALLOC_TRIM_THRESHOLD_ (1.2-1.5x faster frames)."""
def main(argv: Optional[Sequence[str]] = None) -> int: ...
def __call__(frames: Sequence[Any], options: Optional[dict[str, Any]] = None, client: Any = None,
             **kwargs: Any) -> list[dict[str, Any]]: ...
