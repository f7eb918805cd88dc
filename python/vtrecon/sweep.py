"""Sweeps: many frames reconstructed on a Dask cluster (docs/python.md#sweeps).

``vtrecon.sweep(frames, options, client)`` maps frames onto a ``dask.distributed.Client`` (``client=None``: the
frames run one after the other in this process, the serial reference). A frame is a scene file path on a path every
worker can read, a :class:`vtrecon.Scene` (sent to the worker as arrays), or a dict ``{"scene": ..., "time_s": t}``.
Only results come back: the area function as numpy arrays, optionally the surface arrays, and the paths of the files
written under ``out``. Each frame is independent of the others (reconstruct_frame is a pure function of its scene and
options), so the results are bit-identical to the serial run for any number of workers.

Failures are isolated per frame: a frame whose input is bad (InputError) or whose run fails (RunError) is returned
with ``ok=False`` and the one-line message, and the other frames go on. A frame whose worker dies (killed, out of
memory) is rescheduled by Dask on another worker; other unexpected exceptions are retried ``retries`` times.

With ``out``, every frame's files go to ``out/frame_<index>`` and ``out/manifest.json`` records each frame's
status; a second run with the same ``out`` skips the frames the manifest lists as done whose files still exist.

Command line::

    python3 -m vtrecon.sweep SEQUENCE.json --scheduler tcp://host:8786 --out DIR
    python3 -m vtrecon.sweep SEQUENCE.json --local 2 --out DIR      # a LocalCluster of 2 worker processes
    python3 -m vtrecon.sweep SEQUENCE.json --out DIR --frame-timeout 600   # a frame gets at most 10 min

SEQUENCE.json: ``{"frames": [{"scene": "f000/scene.json", "time_s": 0.0}, ...], "reconstruction": {...}}``; scene
paths are relative to the sequence file's folder; the optional "reconstruction" object holds options for every
frame (the keys of a scene's "reconstruction" object).
"""
import argparse
import json
import os
import sys
import time
import types


MANIFEST = "manifest.json"
MANIFEST_FORMAT = "vtrecon-sequence-manifest"


def read_sequence(path):
    """Frames ({"index", "scene", "time_s"}) and common options of a sequence file; InputError when malformed."""
    from . import InputError
    try:
        with open(path) as f:
            seq = json.load(f)
    except OSError as e:
        raise InputError(f"{path}: cannot read the sequence file: {e.strerror}") from None
    except json.JSONDecodeError as e:
        raise InputError(f"{path}: line {e.lineno}: invalid JSON: {e.msg}") from None
    if not isinstance(seq, dict) or not isinstance(seq.get("frames"), list) or not seq["frames"]:
        raise InputError(f"{path}: /frames: expected a non-empty array of {{\"scene\": FILE, \"time_s\": T}}")
    base = os.path.dirname(os.path.abspath(path))
    frames = []
    for i, fr in enumerate(seq["frames"]):
        if not isinstance(fr, dict) or not isinstance(fr.get("scene"), str):
            raise InputError(f"{path}: /frames/{i}/scene: expected a scene file name, found {json.dumps(fr)}")
        t = fr.get("time_s", float(i))
        if not isinstance(t, (int, float)) or isinstance(t, bool):
            raise InputError(f"{path}: /frames/{i}/time_s: expected a number (s), found {json.dumps(t)}")
        frames.append({"index": i, "scene": os.path.join(base, fr["scene"]), "time_s": float(t)})
    options = seq.get("reconstruction", {})
    if not isinstance(options, dict):
        raise InputError(f"{path}: /reconstruction: expected an object, found {json.dumps(options)}")
    return frames, options


def _normalise(frames):
    out = []
    for i, fr in enumerate(frames):
        if isinstance(fr, dict):
            fr = dict(fr)
            fr.setdefault("index", i)
            fr.setdefault("time_s", float(i))
        else:
            fr = {"index": i, "scene": fr, "time_s": float(i)}
        if not isinstance(fr["scene"], str) and not hasattr(fr["scene"], "articulators"):
            fr["scene"] = os.fspath(fr["scene"])
        out.append(fr)
    return out


def _frame_dir(out, index):
    return os.path.join(out, f"frame_{index:04d}")


def run_frame(frame, options, out=None, return_surface=True, frame_timeout=0.0):
    """One frame, in whatever process runs it (a Dask worker or this one). Never raises InputError/RunError:
    they come back as ``ok=False`` with the message, so one bad frame does not stop a sweep. ``frame_timeout`` > 0:
    wall-clock seconds for the frame, loading included; past them it stops at its next stage boundary with a
    RunError naming the frame, the limit and the stage (see vtrecon.reconstruct's ``time_limit_s``)."""
    import vtrecon
    t0 = time.perf_counter()
    scene = frame["scene"]
    r = {"index": frame["index"], "time_s": frame["time_s"],
         "scene": scene if isinstance(scene, str) else (scene.source or "<arrays>"),
         "ok": False, "error": None, "error_type": None, "files": [], "pid": os.getpid()}
    try:
        if not isinstance(scene, vtrecon.Scene):
            scene = vtrecon.load_scene(str(scene))
        res = vtrecon._vtrecon._reconstruct(scene, options, float(frame_timeout), time.perf_counter() - t0,
                                            f"frame {frame['index']}")
        r["certified"] = res.certified
        r["area_function"] = res.area_function
        if return_surface:
            s = res.surface
            r["surface"] = {"vertices": s.vertices, "faces": s.faces, "labels": s.labels}
        if out is not None:
            r["files"] = res.save(_frame_dir(out, frame["index"]))
        r["ok"] = True
    except (vtrecon.InputError, vtrecon.RunError) as e:
        r["error"], r["error_type"] = str(e), type(e).__name__
    r["seconds"] = time.perf_counter() - t0
    return r


def _load_manifest(out):
    try:
        with open(os.path.join(out, MANIFEST)) as f:
            m = json.load(f)
        return {fr["index"]: fr for fr in m.get("frames", [])} if m.get("format") == MANIFEST_FORMAT else {}
    except (OSError, ValueError, KeyError, TypeError):
        return {}


def _write_manifest(out, results):
    entries = [{"index": r["index"], "time_s": r["time_s"], "scene": r["scene"],
                "status": "done" if r["ok"] else "failed", "error": r["error"],
                "dir": os.path.relpath(_frame_dir(out, r["index"]), out),
                "files": [os.path.relpath(p, out) for p in r["files"]]} for r in sorted(results, key=lambda r: r["index"])]
    tmp = os.path.join(out, MANIFEST + ".tmp")
    with open(tmp, "w") as f:
        json.dump({"format": MANIFEST_FORMAT, "version": 1, "frames": entries}, f, indent=1)
        f.write("\n")
    os.replace(tmp, os.path.join(out, MANIFEST))


def _resumable(entry, frame, out):
    return (entry is not None and entry.get("status") == "done" and entry.get("scene") == frame["scene"]
            and all(os.path.exists(os.path.join(out, p)) for p in entry.get("files", [])) and entry.get("files"))


def worker_config():
    """Dask configuration for worker processes that run VTRecon at full speed: use it as
    ``with dask.config.set(vtrecon.sweep.worker_config()): LocalCluster(...)`` (``--local`` does).

    Dask's nanny starts workers with ``MALLOC_TRIM_THRESHOLD_=65536`` (to hand freed memory back to the system).
    Setting that variable also fixes glibc's mmap threshold, so every allocation above 128 KiB becomes a fresh mmap
    and munmap; reconstruction allocates many such buffers (CGAL, Embree), and a frame then ran 1.2-1.5 times slower
    in a worker than in a plain process (measured in docs/python.md). This keeps Dask's other settings (one thread
    for OpenMP, MKL and OpenBLAS) and drops that one."""
    import dask
    env = dict(dask.config.get("distributed.nanny.pre-spawn-environ", {}) or {})
    env.pop("MALLOC_TRIM_THRESHOLD_", None)
    return {"distributed.nanny.pre-spawn-environ": env}


def run_frames(frames, options, out=None, return_surface=True, frame_timeout=0.0):
    """Several frames in one task, one after the other (see ``frames_per_task``); one result per frame."""
    return [run_frame(fr, options, out, return_surface, frame_timeout) for fr in frames]


def _frames_per_task(frames_per_task, n_frames, client):
    """0 = automatic: two tasks per worker, so that Dask's cost per task (tens of ms: scheduling, the round trip)
    is paid a few times per worker rather than once per frame, while a slow frame still leaves the other worker
    tasks to take. Measured in docs/python.md."""
    if frames_per_task > 0:
        return frames_per_task
    workers = max(1, len(client.scheduler_info().get("workers", {})))
    return max(1, -(-n_frames // (2 * workers)))


def sweep(frames, options=None, client=None, out=None, retries=2, return_surface=True, on_result=None,
          frame_timeout=0.0, frames_per_task=0):
    """Reconstructs every frame; returns one dict per frame, in frame order.

    Each dict: index, time_s, scene, ok, error (the one-line message when not ok), error_type, certified,
    area_function (numpy arrays, as Result.area_function), surface (vertices/faces/labels arrays, with
    return_surface), files (paths written under out), seconds, pid, and resumed=True for frames skipped because the
    manifest in ``out`` lists them as done. ``on_result(result)`` is called in this process as each frame finishes.
    ``frame_timeout`` (seconds, 0 = none): a frame still running after it stops at its next stage boundary and is
    returned with ok=False (RunError), recorded as failed in the manifest, so the next run with ``out`` retries it.
    ``frames_per_task`` (cluster only): frames sent to a worker together, in frame order (0 = automatic: two tasks
    per worker). A worker that dies takes its task's frames with it; Dask runs the task again elsewhere, and the
    results are the same because each frame depends only on its scene and options.
    """
    if not isinstance(frames_per_task, int) or isinstance(frames_per_task, bool) or frames_per_task < 0:
        from . import InputError
        raise InputError(f"sweep: frames_per_task must be an integer >= 0 (0 = automatic), got {frames_per_task!r}")
    if not isinstance(frame_timeout, (int, float)) or isinstance(frame_timeout, bool) or not frame_timeout >= 0 \
            or frame_timeout == float("inf"):
        from . import InputError
        raise InputError(f"sweep: frame_timeout must be a finite number of seconds >= 0 (0 = none), "
                         f"got {frame_timeout!r}")
    options = dict(options or {})
    frames = _normalise(frames)
    if out is not None:
        out = os.path.abspath(out)
        os.makedirs(out, exist_ok=True)
    done = _load_manifest(out) if out is not None else {}
    results, todo, resumed = [], [], []
    for fr in frames:
        e = done.get(fr["index"])
        if out is not None and isinstance(fr["scene"], str) and _resumable(e, fr, out):
            resumed.append({"index": fr["index"], "time_s": fr["time_s"], "scene": fr["scene"], "ok": True,
                            "error": None, "error_type": None, "resumed": True,
                            "files": [os.path.join(out, p) for p in e["files"]]})
        else:
            todo.append(fr)

    def finish(r):
        results.append(r)
        if out is not None:
            _write_manifest(out, results)
        if on_result is not None:
            on_result(r)

    for r in resumed:
        finish(r)
    if client is None:
        for fr in todo:
            finish(run_frame(fr, options, out, return_surface, frame_timeout))
    else:
        from distributed import as_completed
        k = _frames_per_task(frames_per_task, len(todo), client)
        tasks = [todo[i:i + k] for i in range(0, len(todo), k)]
        # Keys name the frames of each task (vtrecon-frames-<first>-<last>-<sweep>), for dashboards and for tests.
        keys = [f"vtrecon-frames-{t[0]['index']}-{t[-1]['index']}-{id(todo)}" for t in tasks]
        futures = client.map(run_frames, tasks, options=options, out=out, return_surface=return_surface,
                             frame_timeout=frame_timeout, retries=retries, pure=False, key=keys)
        for fut in as_completed(futures):
            for r in fut.result():
                finish(r)
    return sorted(results, key=lambda r: r["index"])


def main(argv=None):
    p = argparse.ArgumentParser(prog="python3 -m vtrecon.sweep",
                                description="Reconstruct every frame of a sequence on a Dask cluster.",
                                epilog="example: python3 -m vtrecon.sweep seq.json --scheduler tcp://head:8786 --out runs/seq")
    p.add_argument("sequence", help="sequence file: {\"frames\": [{\"scene\": FILE, \"time_s\": T}, ...]}")
    p.add_argument("--out", required=True, help="output folder: frame_<index>/ per frame and manifest.json")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--scheduler", help="address of a running Dask scheduler, e.g. tcp://head:8786")
    g.add_argument("--local", type=int, default=0, metavar="N",
                   help="start a LocalCluster of N worker processes (0: run serially in this process)")
    p.add_argument("--retries", type=int, default=2, help="retries of a frame after an unexpected worker error")
    p.add_argument("--frames-per-task", type=int, default=0, metavar="N",
                   help="frames sent to a worker together (0 = automatic: two tasks per worker)")
    p.add_argument("--frame-timeout", type=float, default=0.0, metavar="SECONDS",
                   help="wall-clock limit per frame: a frame still running stops at its next stage and is recorded "
                        "as failed (rerun with the same --out to retry it); 0 = no limit (default)")
    a = p.parse_args(argv)
    import vtrecon
    try:
        frames, options = read_sequence(a.sequence)
        client = cluster = None
        if a.scheduler:
            from distributed import Client
            client = Client(a.scheduler)
        elif a.local > 0:
            import dask
            from distributed import Client, LocalCluster
            with dask.config.set(worker_config()):
                cluster = LocalCluster(n_workers=a.local, threads_per_worker=1, processes=True, dashboard_address=None)
            client = Client(cluster)
        try:
            def report(r):
                state = "resumed" if r.get("resumed") else "ok" if r["ok"] else "FAILED: " + r["error"]
                print(f"frame {r['index']} (t = {r['time_s']:g} s): {state}", flush=True)
            results = sweep(frames, options, client=client, out=a.out, retries=a.retries, return_surface=False,
                            on_result=report, frame_timeout=a.frame_timeout, frames_per_task=a.frames_per_task)
        finally:
            if client is not None:
                client.close()
            if cluster is not None:
                cluster.close()
    except vtrecon.InputError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    failed = [r for r in results if not r["ok"]]
    print(f"{len(results) - len(failed)} of {len(results)} frames done, {len(failed)} failed; "
          f"manifest {os.path.join(os.path.abspath(a.out), MANIFEST)}")
    return 1 if failed else 0


class _CallableModule(types.ModuleType):
    """`vtrecon.sweep(...)` calls sweep() while `vtrecon.sweep.sweep` stays the function."""

    def __call__(self, *args, **kwargs):
        return sweep(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableModule

if __name__ == "__main__":
    sys.exit(main())
