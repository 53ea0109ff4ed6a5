"""Many meshes at once, on Dask distributed: the Python side of `pcofm detect --out-dir`.

    import pcofm.batch
    rows = pcofm.batch.detect_many(["scans/", "extra.off"], "results", **{"basis.k": 60})

writes, like the CLI's batch mode, results/<stem>.map (one mirror index per line),
results/<stem>.json (the report) and, with ply=True, results/<stem>.ply per mesh, and
results/summary.csv with one row per mesh in input order (mesh, status, exit,
confidence, seconds, error; status ok, no_symmetry, error or skipped). A mesh that
fails gets its error in its row; the others still run. Meshes whose outputs exist
are skipped unless force=True, so an interrupted run resumes.

client: any ``distributed.Client`` (a cluster of many machines, a Slurm or Kubernetes
deployment through dask-jobqueue / dask-kubernetes); None starts a LocalCluster of
`workers` processes (default: min(2, cores)) for the call. Each mesh is one task;
results stream back as they finish (:func:`detect_iter`), and the tasks of a worker
that dies are run again by the scheduler. With client=None the script must guard its
entry point with ``if __name__ == "__main__":`` (Dask starts worker processes).
Every worker needs pcofm importable and the paths readable (a shared file system).
Requires Debian's python3-distributed.
"""

import csv
import json
import os
import time

SUMMARY_COLUMNS = ["mesh", "status", "exit", "confidence", "seconds", "error"]
_MESH_EXTENSIONS = (".off", ".obj", ".ply", ".stl")


def _error(subject, problem):
    from . import _error as make
    return make(subject, problem)


def stem(path):
    """The file name without directories, ".xz" and the mesh extension."""
    name = os.path.basename(str(path))
    if name.lower().endswith(".xz"):
        name = name[:-3]
    base, ext = os.path.splitext(name)
    return base if base else name


def _is_mesh(path):
    name = os.path.basename(path).lower()
    if name.endswith(".xz"):
        name = name[:-3]
    return name.endswith(_MESH_EXTENSIONS)


def expand(paths):
    """Files as given, directories as their mesh files (sorted), in order."""
    if isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    out = []
    for p in paths:
        p = os.fspath(p)
        if os.path.isdir(p):
            found = sorted(os.path.join(p, f) for f in os.listdir(p)
                           if _is_mesh(f) and os.path.isfile(os.path.join(p, f)))
            if not found:
                raise _error(p, "no mesh files (.off, .obj, .ply, .stl, optionally .xz)")
            out += found
        else:
            out.append(p)
    return out


def outputs(out_dir, path, ply=False):
    """(map, report, ply or None) paths of one mesh's outputs."""
    base = os.path.join(out_dir, stem(path))
    return base + ".map", base + ".json", (base + ".ply") if ply else None


def _row(path, status="error", exit_code=1, confidence=None, seconds=0.0, error=""):
    return {"mesh": path, "status": status, "exit": exit_code, "confidence": confidence,
            "seconds": seconds, "error": error}


def finished_row(path, out_dir, ply=False):
    """The 'skipped' row of a mesh whose outputs exist (from its report), or None."""
    map_path, report, ply_path = outputs(out_dir, path, ply)
    if not (os.path.isfile(map_path) and os.path.isfile(report)):
        return None
    if ply_path and not os.path.isfile(ply_path):
        return None
    try:
        with open(report) as f:
            j = json.load(f)
        return _row(path, "skipped", 0 if j["reliable"] else 3, float(j["confidence"]))
    except (OSError, ValueError, KeyError, TypeError):
        return None  # unreadable: run it again


def _write_atomically(path, write, suffix=""):
    tmp = f"{path}.tmp{os.getpid()}{suffix}"
    try:
        write(tmp)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def detect_one(path, out_dir, ply=False, options=None):
    """One mesh, as `pcofm detect --out-dir` does it; returns its summary row and never
    raises for a bad mesh (the error goes in the row; no outputs are left)."""
    import numpy as np

    import pcofm
    t0 = time.time()
    row = _row(path)
    written = []
    try:
        V, F = pcofm.load_mesh(path)
        r = pcofm.detect_symmetry(V, F, options=options, input_path=path)
        map_path, report, ply_path = outputs(out_dir, path, ply)

        def save_map(tmp):
            np.savetxt(tmp, np.asarray(r.vertex_map), fmt="%d")

        def save_report(tmp):
            with open(tmp, "w") as f:
                f.write(r.report_json() + "\n")

        _write_atomically(map_path, save_map)
        written.append(map_path)
        if ply_path:
            colors = pcofm.symmetry_colors(V, F, r.vertex_map)
            _write_atomically(ply_path, lambda tmp: pcofm.save_mesh(tmp, V, F, colors), ".ply")
            written.append(ply_path)
        _write_atomically(report, save_report)
        row.update(status="ok" if r.reliable else "no_symmetry", exit=0 if r.reliable else 3,
                   confidence=float(r.confidence))
    except pcofm.Error as e:
        msg = str(e)
        row["error"] = msg if msg.startswith(path) else f"{path}: {e.problem if e.subject == 'mesh' else msg}"
    except Exception as e:  # noqa: BLE001 - one bad mesh must not end the batch
        row["error"] = f"{path}: {type(e).__name__}: {e}"
    if row["error"]:
        for w in written:
            if os.path.exists(w):
                os.remove(w)
    row["seconds"] = time.time() - t0
    return row


def _start(client, workers):
    if client is not None:
        return client, None
    from distributed import Client, LocalCluster
    n = workers or max(1, min(2, os.cpu_count() or 1))
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                           dashboard_address=None)
    return Client(cluster), cluster


def detect_iter(paths, out_dir, client=None, force=False, ply=False, workers=None, task=None,
                **options):
    """Yields (index, row) as meshes finish (index: the mesh's place in the input).

    task: the per-mesh function, detect_one by default (same signature), e.g. to add
    outputs. options: detection options by dotted name (``**{"basis.k": 60}``).
    """
    from distributed import as_completed
    inputs = expand(paths)
    if not inputs:
        raise _error("paths", "no meshes to process")
    seen = {}
    for p in inputs:
        s = stem(p)
        if s in seen:
            raise _error(p, f"has the same name as {seen[s]} "
                            f"(outputs {os.path.join(out_dir, s)}.* would collide)")
        seen[s] = p
    os.makedirs(out_dir, exist_ok=True)
    task = task or detect_one
    todo = []
    for i, p in enumerate(inputs):
        done = None if force else finished_row(p, out_dir, ply)
        if done is not None:
            yield i, done
        else:
            todo.append((i, p))
    if not todo:
        return
    client, cluster = _start(client, workers)
    try:
        futures = {client.submit(task, p, out_dir, ply, dict(options) or None,
                                 key=f"pcofm-detect-{i}-{stem(p)}", pure=False): (i, p)
                   for i, p in todo}
        for fut in as_completed(futures):
            i, p = futures[fut]
            try:
                yield i, fut.result()
            except Exception as e:  # noqa: BLE001 - e.g. KilledWorker after repeated deaths
                yield i, _row(p, error=f"{p}: {type(e).__name__}: {e}")
    finally:
        if cluster is not None:
            client.close()
            cluster.close()


def write_summary(path, rows):
    """summary.csv in the CLI's format."""
    def write(tmp):
        with open(tmp, "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(SUMMARY_COLUMNS)
            for r in rows:
                conf = "" if r["confidence"] is None else f"{r['confidence']:.4f}"
                w.writerow([r["mesh"], r["status"], r["exit"], conf, f"{r['seconds']:.3f}",
                            r["error"]])
    _write_atomically(path, write)


def detect_many(paths, out_dir, client=None, force=False, ply=False, workers=None,
                progress=None, task=None, **options):
    """Detects the symmetry of every mesh of `paths` (files and directories) on Dask.

    Writes out_dir/<stem>.map, .json (.ply with ply=True) and out_dir/summary.csv; returns
    the rows (dicts with the summary's columns) in input order. progress: optional
    callable(row) called as each mesh finishes. See the module's documentation.
    """
    inputs = expand(paths)
    rows = [None] * len(inputs)
    for i, row in detect_iter(inputs, out_dir, client=client, force=force, ply=ply,
                              workers=workers, task=task, **options):
        rows[i] = row
        if progress is not None:
            progress(row)
    write_summary(os.path.join(out_dir, "summary.csv"), rows)
    return rows
