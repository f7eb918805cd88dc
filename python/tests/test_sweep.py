"""vtrecon.sweep on a LocalCluster of 2 worker processes: results identical to the serial run, one failing frame
isolated, a worker killed mid-sweep retried; the `python3 -m vtrecon.sweep` command line with its manifest."""
import json
import os
import signal
import subprocess
import sys

import numpy as np
import pytest

import vtrecon

distributed = pytest.importorskip("distributed")
dask = pytest.importorskip("dask")

OPTIONS = {"spacing_mm": 3.0}  # fewer planes: a quicker frame, the same code paths


@pytest.fixture(scope="module")
def sequence(tmp_path_factory):
    """8 phantom frames (noise seeds 1..8) written to a shared folder, and a sequence file listing them."""
    d = tmp_path_factory.mktemp("sequence")
    frames = []
    for k in range(8):
        vtrecon.phantom(resolution=0.5, noise_mm=0.1, seed=k + 1, out=str(d / f"f{k}"))
        frames.append({"scene": f"f{k}/scene.json", "time_s": 0.01 * k})
    (d / "seq.json").write_text(json.dumps({"frames": frames, "reconstruction": OPTIONS}))
    return d


@pytest.fixture(scope="module")
def serial(sequence):
    frames, options = vtrecon.sweep.read_sequence(str(sequence / "seq.json"))
    res = vtrecon.sweep(frames, options)
    assert [r["ok"] for r in res] == [True] * 8, [r["error"] for r in res]
    return frames, res


@pytest.fixture(scope="module")
def client():
    with dask.config.set(vtrecon.sweep.worker_config()), \
            distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c:
        with distributed.Client(c) as cl:
            yield cl


def same(a, b):
    assert a["index"] == b["index"] and a["ok"] and b["ok"]
    for k in a["area_function"]:
        assert np.array_equal(a["area_function"][k], b["area_function"][k]), k
    for k in ("vertices", "faces", "labels"):
        assert np.array_equal(a["surface"][k], b["surface"][k]), k


def test_cluster_results_are_identical_to_serial(serial, client):
    frames, ref = serial
    res = vtrecon.sweep(frames, OPTIONS, client=client)
    assert len({r["pid"] for r in res}) == 2  # both worker processes took frames
    assert os.getpid() not in {r["pid"] for r in res}
    for a, b in zip(ref, res):
        same(a, b)
    assert not np.array_equal(res[0]["area_function"]["area_mm2"], res[1]["area_function"]["area_mm2"])  # frames differ


def test_worker_config_drops_only_the_malloc_trim_threshold(client):
    env = client.run(lambda: {k: os.environ.get(k) for k in ("MALLOC_TRIM_THRESHOLD_", "OMP_NUM_THREADS")})
    assert len(env) == 2
    for e in env.values():
        assert e["MALLOC_TRIM_THRESHOLD_"] is None  # Dask's default would set 65536 (1.2-1.5x slower frames)
        assert e["OMP_NUM_THREADS"] == "1"          # Dask's other settings are kept


def test_frames_per_task_changes_nothing_but_the_batching(serial, client):
    frames, ref = serial
    for k in (1, 3, len(frames)):  # one frame per task, uneven batches, everything in one task
        res = vtrecon.sweep(frames, OPTIONS, client=client, frames_per_task=k)
        assert [r["index"] for r in res] == list(range(len(frames)))
        for a, b in zip(ref, res):
            same(a, b)
        if k == len(frames):
            assert len({r["pid"] for r in res}) == 1  # a single task runs in a single worker
    with pytest.raises(vtrecon.InputError, match="frames_per_task"):
        vtrecon.sweep(frames, OPTIONS, client=client, frames_per_task=-1)


def test_a_failing_frame_is_reported_and_the_others_complete(serial, client, tmp_path):
    frames, ref = serial
    broken = tmp_path / "broken.json"
    broken.write_text('{"articulators": [')
    frames = [dict(f) for f in frames]
    frames[3]["scene"] = str(broken)
    res = vtrecon.sweep(frames, OPTIONS, client=client)
    assert [r["ok"] for r in res] == [True] * 3 + [False] + [True] * 4
    assert res[3]["error_type"] == "InputError" and "broken.json" in res[3]["error"]
    for k in (0, 1, 2, 4, 5, 6, 7):
        same(ref[k], res[k])


def test_a_worker_killed_mid_sweep_is_retried_elsewhere(serial, client):
    frames, ref = serial
    killed = {}

    def kill_a_busy_worker(result):
        if killed:
            return
        busy = {w: keys for w, keys in client.processing().items() if keys}
        if not busy:
            return
        w, keys = next(iter(busy.items()))
        killed["pid"] = client.run(os.getpid)[w]
        # Keys vtrecon-frames-<first>-<last>-<sweep>: every frame of every task the worker holds.
        killed["frames"] = [i for k in keys for i in range(int(str(k).split("-")[2]), int(str(k).split("-")[3]) + 1)]
        os.kill(killed["pid"], signal.SIGKILL)

    res = vtrecon.sweep(frames, OPTIONS, client=client, on_result=kill_a_busy_worker)
    assert killed, "no worker was busy after the first frame"
    for a, b in zip(ref, res):
        same(a, b)
    for k in killed["frames"]:  # the frames the killed worker was running were run again by another process
        assert res[k]["pid"] != killed["pid"]


def test_command_line_with_manifest_and_resume(sequence, serial, tmp_path):
    frames, ref = serial
    seq = json.loads((sequence / "seq.json").read_text())
    seq["frames"] = seq["frames"][:3]
    (sequence / "seq3.json").write_text(json.dumps(seq))
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "vtrecon.sweep", str(sequence / "seq3.json"), "--local", "2", "--out", str(out)]
    p = subprocess.run(cmd, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert "3 of 3 frames done, 0 failed" in p.stdout
    manifest = json.loads((out / "manifest.json").read_text())
    assert [f["status"] for f in manifest["frames"]] == ["done"] * 3
    csv = (out / "frame_0001" / "area_function.csv").read_text().splitlines()
    assert float(csv[5].split(",")[1]) == pytest.approx(ref[1]["area_function"]["area_mm2"][4], rel=1e-9)
    p = subprocess.run(cmd[:-4] + ["--out", str(out)], capture_output=True, text=True)  # serial, resumes
    assert p.returncode == 0 and p.stdout.count(": resumed") == 3, p.stdout
    bad = subprocess.run([sys.executable, "-m", "vtrecon.sweep", str(tmp_path / "none.json"), "--out", str(out)],
                         capture_output=True, text=True)
    assert bad.returncode == 2 and "none.json" in bad.stderr


def test_frame_timeout_fails_frames_and_a_rerun_retries_them(sequence, serial, tmp_path):
    frames, ref = serial
    # A limit every frame has passed by its first check: each frame fails alone, naming itself, the limit, the stage.
    res = vtrecon.sweep(frames[:3], OPTIONS, out=str(tmp_path / "out"), frame_timeout=1e-9)
    assert [r["ok"] for r in res] == [False] * 3
    for r in res:
        assert r["error_type"] == "RunError"
        assert r["error"].startswith(f"frame {r['index']}: stopped at the time limit of 1e-09 s (wall clock, "), r
        assert " s elapsed) in " in r["error"]
    manifest = json.loads((tmp_path / "out" / "manifest.json").read_text())
    assert [f["status"] for f in manifest["frames"]] == ["failed"] * 3
    assert all(f["files"] == [] for f in manifest["frames"])
    assert not (tmp_path / "out" / "frame_0000").exists()  # nothing half-written
    # A generous limit changes nothing; the same `out` without a limit retries the failed frames.
    res = vtrecon.sweep(frames[:3], OPTIONS, out=str(tmp_path / "out"), frame_timeout=1e5)
    assert [r["ok"] and not r.get("resumed") for r in res] == [True] * 3
    for a, b in zip(ref[:3], res):
        same(a, b)
    with pytest.raises(vtrecon.InputError):
        vtrecon.sweep(frames[:1], OPTIONS, frame_timeout=-1)
    with pytest.raises(vtrecon.RunError, match="frame: stopped at the time limit of 1e-09 s"):
        vtrecon.reconstruct(frames[0]["scene"], time_limit_s=1e-9, **OPTIONS)


def test_command_line_frame_timeout_exits_1(sequence, tmp_path):
    seq = json.loads((sequence / "seq.json").read_text())
    seq["frames"] = seq["frames"][:2]
    (sequence / "seq2.json").write_text(json.dumps(seq))
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "vtrecon.sweep", str(sequence / "seq2.json"), "--out", str(out),
           "--frame-timeout", "0.000001"]
    p = subprocess.run(cmd, capture_output=True, text=True)
    assert p.returncode == 1, p.stdout + p.stderr
    assert "frame 1 (t = 0.01 s): FAILED: frame 1: stopped at the time limit of 1e-06 s" in p.stdout, p.stdout
    assert "0 of 2 frames done, 2 failed" in p.stdout
    p = subprocess.run(cmd[:-2], capture_output=True, text=True)  # no limit: the failed frames are run again
    assert p.returncode == 0 and "2 of 2 frames done, 0 failed" in p.stdout, p.stdout
