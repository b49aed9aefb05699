"""Open fsiv's XDMF files in ParaView: check every field, and draw the interfaces.

    pvpython compare/paraview_view.py --check RUN.xmf [RUN_zfm_BODY.xmf ...]
    xvfb-run -a pvpython compare/paraview_view.py --png OUT.png SLS.xmf ZFM.xmf

--check opens each file with ParaView's default reader (what File > Open picks) and, at
every time step, compares the arrays ParaView loaded with the attributes the .xmf names
(cell fields on the grid, node fields on a ZFM mesh), and contours solid_phi_s at 0 on
the grid: a snapshot with a solid must give a non-empty contour. It prints one line per
file and exits 1 if anything is missing.

--png draws the last time step of the first file: |velocity| on the grid, and the zero
contour of solid_phi_s of every file given (the first white, the next red, then yellow),
as compare/paraview_interfaces.png in the README. Rendering needs a display; without
one, run it under xvfb-run.
"""
import argparse
import os
import sys
import xml.etree.ElementTree as ET

from paraview import servermanager as sm
from paraview.simple import (CellDatatoPointData, ColorBy, Contour, GetActiveViewOrCreate, OpenDataFile, Render,
                             SaveScreenshot, Show, Text)


def attributes_by_time(path):
    """{time: set of attribute names} as the .xmf declares them, and whether it is a mesh."""
    root = ET.parse(path).getroot()
    out, mesh = {}, False
    for grid in root.iter("Grid"):
        if grid.get("GridType") != "Uniform":
            continue
        time = grid.find("Time")
        t = float(time.get("Value")) if time is not None else 0.0
        out[t] = {a.get("Name") for a in grid.findall("Attribute")}
        topology = grid.find("Topology")
        mesh = mesh or (topology is not None and topology.get("TopologyType") == "Triangle")
    return out, mesh


def leaves(data):
    if data.IsA("vtkMultiBlockDataSet"):
        for k in range(data.GetNumberOfBlocks()):
            yield from leaves(data.GetBlock(k))
    elif data is not None:
        yield data


def loaded_arrays(data):
    names = set()
    for leaf in leaves(data):
        for fields in (leaf.GetCellData(), leaf.GetPointData()):
            names.update(fields.GetArrayName(i) for i in range(fields.GetNumberOfArrays()))
    return names


def check(path):
    declared, mesh = attributes_by_time(path)
    reader = OpenDataFile(path)
    if reader is None:
        return ["%s: ParaView has no reader for it" % path]
    times = list(reader.TimestepValues) if reader.TimestepValues else [0.0]
    problems = []
    if len(times) != len(declared):
        problems.append("%s: %d time steps in ParaView, %d in the file" % (path, len(times), len(declared)))
    contour = None
    for t in times:
        reader.UpdatePipeline(t)
        names = loaded_arrays(sm.Fetch(reader))
        want = declared.get(min(declared, key=lambda d: abs(d - t)), set())
        missing = sorted(want - names)
        if missing:
            problems.append("%s, t = %g: ParaView loaded no %s" % (path, t, ", ".join(missing)))
        if not mesh and "solid_phi_s" in want:
            if contour is None:
                contour = Contour(Input=CellDatatoPointData(Input=reader), ContourBy=["POINTS", "solid_phi_s"],
                                  Isosurfaces=[0.0])
            contour.UpdatePipeline(t)
            points = sum(leaf.GetNumberOfPoints() for leaf in leaves(sm.Fetch(contour)))
            if points == 0:
                problems.append("%s, t = %g: the zero contour of solid_phi_s is empty" % (path, t))
    kind = "mesh" if mesh else "grid"
    print("%s: %s, %s, %d time steps, %s" % (path, type(reader).__name__, kind, len(times),
                                              "every declared field loaded" if not problems else "PROBLEMS"))
    return problems


def draw(paths, png):
    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = [1000, 560]
    view.OrientationAxesVisibility = 0
    first = OpenDataFile(paths[0])
    t = first.TimestepValues[-1] if first.TimestepValues else 0.0
    view.ViewTime = t
    shown = Show(first, view)
    ColorBy(shown, ("CELLS", "velocity", "Magnitude"))
    shown.SetScalarBarVisibility(view, True)
    # The first interface wide and the next ones narrow over it, so that curves a fraction
    # of a cell apart both show.
    styles = (("white", [1, 1, 1], 7.0), ("red", [1, 0, 0], 2.5), ("yellow", [1, 1, 0], 2.5))
    legend = []
    for path, (name, colour, width) in zip(paths, styles):
        reader = first if path == paths[0] else OpenDataFile(path)
        lines = Contour(Input=CellDatatoPointData(Input=reader), ContourBy=["POINTS", "solid_phi_s"], Isosurfaces=[0.0])
        d = Show(lines, view)
        ColorBy(d, None)
        d.AmbientColor = d.DiffuseColor = colour
        d.LineWidth = width
        legend.append("%s: %s" % (name, path.rsplit("/", 1)[-1]))
    label = Show(Text(Text="solid_phi_s = 0 at t = %g   (%s)" % (t, ", ".join(legend))), view)
    label.WindowLocation = "Upper Center"
    label.FontSize = 14
    view.InteractionMode = "2D"
    view.ResetCamera()
    Render(view)
    SaveScreenshot(png, view, ImageResolution=[1000, 560])
    print("%s: t = %g, |velocity| of %s, zero contours of solid_phi_s of %s" % (png, t, paths[0], ", ".join(paths)))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("files", nargs="+", help="fsiv's .xmf files")
    parser.add_argument("--check", action="store_true", help="check that every declared field loads")
    parser.add_argument("--png", help="draw the interfaces into this PNG")
    args = parser.parse_args()
    if not args.check and not args.png:
        parser.error("give --check, --png, or both")
    problems = []
    if args.check:
        for path in args.files:
            problems += check(path)
    if args.png:
        draw([p for p in args.files if attributes_by_time(p)[1] is False], args.png)
    for p in problems:
        print("FAIL " + p)
    sys.stdout.flush()
    # ParaView 5.11 can crash while it tears down after a render under Xvfb (SIGSEGV once
    # the PNG is written): leave without the teardown, so that the exit code is this one.
    os._exit(1 if problems else 0)


if __name__ == "__main__":
    main()
