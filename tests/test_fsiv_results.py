"""compare/fsiv_results.py against the files fsiv writes.

    python3 tests/test_fsiv_results.py FSIV SOURCE_DIR WORK_DIR

Runs a coarse elastic-wall cavity with each back-end, and checks that the reader's series
and snapshots are those `fsiv run --json` and `fsiv sample --json` report, that a
.partial opens as incomplete, and that files that are not run files are refused with
their name in the message. Exit 0 when every check holds.
"""
import json
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

fsiv, source, work = sys.argv[1:4]
sys.path.insert(0, os.path.join(source, "compare"))
from fsiv_results import RunFile  # noqa: E402

shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


scene = os.path.join(source, "data", "scenes", "cavity_elastic_wall.toml")
for backend in ("sls", "zfm"):
    out = os.path.join(work, backend + ".h5")
    run_json = json.loads(subprocess.run(
        [fsiv, "run", scene, "--solid", backend, "--set", "grid.nx=17", "--set", "grid.ny=17",
         "--set", "time.end=0.5", "--set", "output.interval=0.25", "--out", out, "--json"],
        check=True, capture_output=True, text=True).stdout)
    with RunFile(out) as run:
        check(run.complete and run.status == run_json["status"] == "completed", backend + ": status completed")
        check(run.steps == run_json["steps"] == len(run.series["t"]), backend + ": steps = series rows = fsiv run's")
        check(abs(run.series["t"][-1] - run_json["t"]) < 1e-12, backend + ": last series time = fsiv run's t")
        check(np.all(np.diff(run.series["t"]) > 0), backend + ": series times increase")
        check("[grid]" in run.scene and run.attrs["solid_backend"] == backend, backend + ": scene text and back-end")
        times = [s.time for s in run.snapshots]
        check(len(times) == 3 and abs(times[0]) < 1e-12 and abs(times[-1] - 0.5) < 1e-9,
              backend + ": three snapshots, the first at t = 0 and the last at the end (got %s)" % times)
        last = run.snapshot_near(0.49)
        check(last is run.snapshots[-1], backend + ": snapshot_near picks the nearest")
        xc, yc = run.cell_centres()
        u = last["velocity_cell"]
        check(u.shape[:2] == (len(yc), len(xc)) == (17, 17), backend + ": a cell field is (ny, nx)")
        check(last["solid_phi_s"].shape == (17, 17), backend + ": solid_phi_s is (ny, nx)")
        # fsiv sample along x = xc[8] at the last snapshot reads the same cell values
        sample = json.loads(subprocess.run(
            [fsiv, "sample", out, "--field", "u", "--line", "x=%.17g" % xc[8], "--json"],
            check=True, capture_output=True, text=True).stdout)
        sampled = np.array([p[2] for p in sample["points"]])
        ys = np.array([p[1] for p in sample["points"]])
        mine = np.interp(ys, yc, u[:, 8, 0])
        check(np.max(np.abs(sampled - mine)) < 1e-12,
              backend + ": u along x = %.4f matches fsiv sample (largest difference %.2e)"
              % (xc[8], np.max(np.abs(sampled - mine))))
        try:
            last["no_such_field"]
            check(False, backend + ": an unknown field raises KeyError")
        except KeyError as e:
            check("no_such_field" in str(e), backend + ": an unknown field raises KeyError naming it")

partial = os.path.join(work, "sls.h5.partial")
shutil.copy(os.path.join(work, "sls.h5"), partial)
with RunFile(partial) as run:
    check(not run.complete, "a .partial opens, marked incomplete")

plain = os.path.join(work, "plain.h5")
with h5py.File(plain, "w") as f:
    f["x"] = np.zeros(3)
for path, what in ((plain, "an HDF5 file without /grid"), (scene, "a TOML file")):
    try:
        RunFile(path)
        check(False, what + " is refused")
    except ValueError as e:
        check(path in str(e), what + " is refused, naming the file: " + str(e))
try:
    RunFile(os.path.join(work, "missing.h5"))
    check(False, "a missing file is refused")
except FileNotFoundError as e:
    check("missing.h5" in str(e), "a missing file is refused, naming it")

print("%d failure(s)" % len(failures))
sys.exit(1 if failures else 0)
