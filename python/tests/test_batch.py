"""pcofm.batch.detect_many on a Dask LocalCluster of 2 workers: the CLI's batch outputs,
a bad mesh in the summary, resuming, and a worker that dies mid-task."""
import csv
import os
import subprocess

import numpy as np
import pytest

import pcofm

distributed = pytest.importorskip("distributed")
import pcofm.batch  # noqa: E402

OPTIONS = {"basis.k": 20}


@pytest.fixture(scope="module")
def cluster():
    c = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                 dashboard_address=None)
    client = distributed.Client(c)
    yield client
    client.close()
    c.close()


@pytest.fixture(scope="module")
def meshes(tmp_path_factory):
    d = tmp_path_factory.mktemp("meshes")
    for kind in ("animal", "humanoid"):
        s = pcofm.make_shape(kind, target_vertices=1200)
        pcofm.save_mesh(str(d / f"{kind}.off"), s["V"], s["F"])
    (d / "broken.off").write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n")  # truncated
    (d / "readme.txt").write_text("not a mesh\n")
    return d


def read_summary(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def test_detect_many_writes_what_the_cli_writes(tmp_path, meshes, cluster):
    out = tmp_path / "py"
    seen = []
    rows = pcofm.batch.detect_many(str(meshes), str(out), client=cluster, progress=seen.append,
                                   **OPTIONS)
    assert [os.path.basename(r["mesh"]) for r in rows] == ["animal.off", "broken.off",
                                                           "humanoid.off"]
    assert len(seen) == 3
    summary = read_summary(out / "summary.csv")
    assert [r["status"] for r in summary] == ["ok", "error", "ok"]
    assert summary[1]["exit"] == "1" and "truncated" in summary[1]["error"]
    assert not (out / "broken.map").exists() and not (out / "broken.json").exists()
    for r in (summary[0], summary[2]):
        assert r["exit"] == "0" and float(r["confidence"]) > 0.5
    # The CLI's batch mode on the same directory: same maps, same summary but the seconds.
    cli = os.environ.get("PCOFM_CLI")
    if cli:
        ref = tmp_path / "cli"
        subprocess.run([cli, "detect", str(meshes), "--out-dir", str(ref), "--quiet",
                        "--k", "20"], check=False)
        for name in ("animal.map", "humanoid.map"):
            assert (out / name).read_text() == (ref / name).read_text(), name
        cli_rows = read_summary(ref / "summary.csv")
        for a, b in zip(summary, cli_rows):
            assert (a["mesh"], a["status"], a["exit"], a["confidence"]) == \
                   (b["mesh"], b["status"], b["exit"], b["confidence"])
    # Again: the finished meshes are skipped, the broken one is tried again.
    rows = pcofm.batch.detect_many(str(meshes), str(out), client=cluster, **OPTIONS)
    assert [r["status"] for r in rows] == ["skipped", "error", "skipped"]
    assert rows[0]["confidence"] == pytest.approx(float(summary[0]["confidence"]), abs=1e-4)


def die_once(path, out_dir, ply, options):
    """The worker running the first attempt on the animal dies (os._exit)."""
    flag = os.path.join(out_dir, "died")
    if path.endswith("animal.off") and not os.path.exists(flag):
        open(flag, "w").close()
        os._exit(1)
    return pcofm.batch.detect_one(path, out_dir, ply, options)


def test_a_worker_that_dies_has_its_task_run_again(tmp_path, meshes, cluster):
    out = tmp_path / "die"
    rows = pcofm.batch.detect_many([meshes / "animal.off", meshes / "humanoid.off"], str(out),
                                   client=cluster, task=die_once, ply=True, **OPTIONS)
    assert (out / "died").exists()  # the first attempt did kill its worker
    assert [r["status"] for r in rows] == ["ok", "ok"]
    assert (out / "animal.ply").exists() and (out / "animal.map").exists()
    T = np.loadtxt(out / "animal.map", dtype=int)
    assert T.shape == (pcofm.load_mesh(str(meshes / "animal.off"))[0].shape[0],)


def test_colliding_names_are_refused(tmp_path, meshes):
    other = tmp_path / "other"
    other.mkdir()
    (other / "animal.off.xz").write_bytes(b"")
    with pytest.raises(pcofm.Error, match="same name"):
        list(pcofm.batch.detect_iter([meshes / "animal.off", other / "animal.off.xz"],
                                     str(tmp_path / "o")))
