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
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c:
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
        killed["frames"] = [int(str(k).split("-")[2]) for k in keys]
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
