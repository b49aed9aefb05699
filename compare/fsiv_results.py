"""fsiv_results: an fsiv run file (HDF5) read into NumPy arrays by name.

    from fsiv_results import RunFile
    with RunFile("cavity_elastic_wall.h5") as run:
        print(run.status, run.stop_reason, run.steps)
        t, umax = run.series["t"], run.series["max_velocity"]
        snap = run.snapshot_near(20.0)      # the snapshot nearest t = 20
        phi = snap["solid_phi_s"]           # cell-centred: shape (ny, nx)
        xc, yc = run.cell_centres()

The layout it reads (README, "Outputs"): root attributes (status, stop_reason, steps,
solid_backend, version, ...), /scene (the resolved scene, TOML text), /grid (x_nodes,
y_nodes), /series (one array per column, one row per step) and /snapshots/NNNNNN (the
fields of one instant; attributes time, step and last_good). A `.partial` file, the run
still being written or stopped by SIGKILL, opens too: `run.complete` is then False.
Used by report.py; needs h5py and NumPy.
"""
import os

import h5py
import numpy as np


def _text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


class Snapshot:
    """One snapshot: its time, step and fields, each read from the file when asked for."""

    def __init__(self, group):
        self._group = group
        self.name = group.name.rsplit("/", 1)[-1]
        self.time = float(group.attrs["time"])
        self.step = int(group.attrs.get("step", 0))
        self.last_good = bool(group.attrs.get("last_good", 0))

    @property
    def fields(self):
        """The names of the fields it holds."""
        return list(self._group.keys())

    def __contains__(self, name):
        return name in self._group

    def __iter__(self):
        return iter(self._group.keys())

    def __getitem__(self, name):
        if name not in self._group:
            raise KeyError("snapshot %s (t = %g) has no field '%s'; it has: %s"
                           % (self.name, self.time, name, ", ".join(self.fields)))
        return np.asarray(self._group[name][()])

    def __repr__(self):
        return "Snapshot(%s, t=%g, step=%d)" % (self.name, self.time, self.step)


class RunFile:
    """A run file, open for reading. The series and the grid are read at once; a
    snapshot's fields when they are asked for, so keep the file open until then (use
    `with`, or call close())."""

    def __init__(self, path):
        if not os.path.exists(path):
            raise FileNotFoundError("%s: no such run file" % path)
        try:
            self._file = h5py.File(path, "r")
        except OSError as e:
            raise ValueError("%s: not an HDF5 file that can be opened (%s)" % (path, e)) from e
        missing = [g for g in ("grid", "series", "snapshots") if g not in self._file]
        if missing:
            self._file.close()
            raise ValueError("%s: not an fsiv run file (no /%s)" % (path, ", /".join(missing)))
        self.path = path
        self.complete = not path.endswith(".partial")
        self.attrs = {k: (_text(v) if isinstance(v, (bytes, str)) else v) for k, v in self._file.attrs.items()}
        self.status = self.attrs.get("status", "running")
        self.stop_reason = self.attrs.get("stop_reason", "")
        self.steps = int(self.attrs.get("steps", len(self._file["series"]["t"]) if "t" in self._file["series"] else 0))
        self.scene = _text(self._file["scene"][()]) if "scene" in self._file else ""
        self.x_nodes = np.asarray(self._file["grid"]["x_nodes"][()])
        self.y_nodes = np.asarray(self._file["grid"]["y_nodes"][()])
        self.series = {name: np.asarray(d[()]) for name, d in self._file["series"].items()}
        self.snapshots = sorted((Snapshot(g) for g in self._file["snapshots"].values()), key=lambda s: s.time)

    def cell_centres(self):
        """The x and y of the cell centres (1-D arrays: nx and ny values)."""
        return 0.5 * (self.x_nodes[1:] + self.x_nodes[:-1]), 0.5 * (self.y_nodes[1:] + self.y_nodes[:-1])

    def snapshot_near(self, t):
        """The snapshot nearest time t, or None if the file holds none."""
        if not self.snapshots:
            return None
        return min(self.snapshots, key=lambda s: abs(s.time - t))

    def good_until(self):
        """The last time whose state is trusted: infinity, or for a run that blew up the
        last regular snapshot's time (the steps after it may already be diverging)."""
        if self.status != "blew_up":
            return np.inf
        times = [s.time for s in self.snapshots if not s.last_good]
        return max(times) if times else np.inf

    def close(self):
        self._file.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def __repr__(self):
        return "RunFile(%r, status=%r, steps=%d, snapshots=%d)" % (self.path, self.status, self.steps,
                                                                    len(self.snapshots))
