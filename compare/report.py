"""fsiv report: an HTML page with PNG plots from the outputs of `fsiv pair` / `fsiv converge`.

Reads DIR/compare.json (fsiv pair) with the two run files it names, and DIR/converge.json
(fsiv converge) when present; writes DIR/report.html and DIR/*.png beside them.
Plots: time series of both runs (max |u|, solid volume change, max |u| inside the solid,
kinetic and elastic energy; a run that blew up is drawn to its last regular snapshot),
interface overlays (zero contours of solid_phi_s, and dashed
those of the fluids' level sets phi_<fluid>) at the
snapshots nearest the given times (default: four spread over the run), and for a
convergence ladder the error against grid spacing (with reference slopes) and against
run time.
"""
import html
import json
import os
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fsiv_results import RunFile  # noqa: E402

COLOURS = {"sls": "tab:blue", "zfm": "tab:red", "none": "tab:gray"}


# Line styles as well as colours: the two back-ends' curves often lie within a line's
# width of each other, and a dashed line over a solid one shows both.
STYLES = {"sls": "-", "zfm": "--"}


def series_plot(runs, out):
    # (series, title, y label, scale to plot); lengths, times and energies are in the scene's units
    names = [("max_velocity", "max |u| in the domain", "velocity", 1.0),
             ("solid_volume_change", "solid volume change", "(V - V0) / V0  [%]", 100.0),
             ("solid_max_velocity_inside", "max |u| inside the solid", "velocity", 1.0),
             ("kinetic_energy", "kinetic energy", "energy", 1.0),
             ("solid_elastic_energy", "elastic energy", "energy", 1.0)]
    fig, axes = plt.subplots(1, len(names), figsize=(3.4 * len(names), 3.2))
    for ax, (key, title, ylabel, scale) in zip(axes, names):
        for backend, run in runs:
            s = run.series
            if key in s:
                t = s["t"]
                keep = t <= run.good_until()
                ax.plot(t[keep], scale * s[key][keep], label=backend, color=COLOURS.get(backend),
                        linestyle=STYLES.get(backend, "-"))
        ax.set_xlabel("t")
        ax.set_ylabel(ylabel)
        ax.set_title(title, fontsize=10)
        if key == "solid_max_velocity_inside":
            ax.set_yscale("log")
        else:
            ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4))
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)


def distance_plot(times, out):
    """The interface distance between the two runs over time, in grid spacings."""
    t = [x["t"] for x in times if x.get("interface")]
    if not t:
        return False
    fig, ax = plt.subplots(figsize=(5, 3.2))
    ax.plot(t, [x["interface"]["hausdorff_dx"] for x in times if x.get("interface")], "o-", label="Hausdorff")
    ax.plot(t, [x["interface"]["mean_dx"] for x in times if x.get("interface")], "s--", label="mean")
    ax.set_xlabel("t")
    ax.set_ylabel("distance between the interfaces / dx")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return True


def overlay_plot(runs, times, out):
    n = len(times)
    fig, axes = plt.subplots(1, n, figsize=(4.2 * n, 4.2), squeeze=False)
    for ax, t in zip(axes[0], times):
        for backend, run in runs:
            snap = run.snapshot_near(t)
            if snap is None or "solid_phi_s" not in snap:
                continue
            xc, yc = run.cell_centres()
            style = STYLES.get(backend, "-")
            ax.contour(xc, yc, snap["solid_phi_s"], levels=[0.0], colors=COLOURS.get(backend), linewidths=1.2,
                       linestyles="dashed" if style == "--" else "solid")
            ax.plot([], [], color=COLOURS.get(backend), linestyle=style, label=backend)
            # the fluids' interfaces too (the droplet's drop and pool), dashed
            for name in snap:
                if name.startswith("phi_"):
                    ax.contour(xc, yc, snap[name], levels=[0.0], colors=COLOURS.get(backend),
                               linewidths=0.8, linestyles="dashed")
        ax.set_aspect("equal")
        ax.set_xlabel("x")
        ax.set_ylabel("y")
        ax.set_title("t = %.4g" % t, fontsize=10)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def bilinear(xc, yc, field, px, py):
    """A cell-centred field at points (px, py), bilinear, clamped to the centres' box."""
    fx = np.clip((px - xc[0]) / (xc[1] - xc[0]), 0, len(xc) - 1.000001)
    fy = np.clip((py - yc[0]) / (yc[1] - yc[0]), 0, len(yc) - 1.000001)
    i, j = fx.astype(int), fy.astype(int)
    a, b = fx - i, fy - j
    return ((1 - a) * (1 - b) * field[j, i] + a * (1 - b) * field[j, i + 1] + (1 - a) * b * field[j + 1, i]
            + a * b * field[j + 1, i + 1])


def gap_plot(runs, times, out):
    """Where the overlaid interfaces lie within a line's width: the second run's signed
    distance (its solid_phi_s, bilinear) at the first run's zero contour, in grid
    spacings, against the arc length along that contour; positive where the first
    run's interface lies outside the second's solid."""
    if len(runs) < 2:
        return False
    (name_a, a), (name_b, b) = runs[0], runs[1]
    fig, ax = plt.subplots(figsize=(7, 3.4))
    drawn = False
    for n, t in enumerate(times):
        sa, sb = a.snapshot_near(t), b.snapshot_near(t)
        if sa is None or sb is None or "solid_phi_s" not in sa or "solid_phi_s" not in sb:
            continue
        xc, yc = a.cell_centres()
        dx = xc[1] - xc[0]
        probe = plt.figure()
        segments = probe.gca().contour(xc, yc, sa["solid_phi_s"], levels=[0.0]).allsegs[0]
        plt.close(probe)
        offset = 0.0
        for k, seg in enumerate(segments):
            if len(seg) < 2:
                continue
            arc = offset + np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(seg, axis=0).T))])
            gap = bilinear(xc, yc, sb["solid_phi_s"], seg[:, 0], seg[:, 1]) / dx
            ax.plot(arc, gap, color=plt.cm.viridis(n / max(1, len(times) - 1)),
                    label="t = %.4g" % t if k == 0 else None)
            offset = arc[-1]
            drawn = True
    if not drawn:
        plt.close(fig)
        return False
    ax.axhline(0.0, color="gray", lw=0.8)
    ax.set_xlabel("arc length along the %s interface (scene length units)" % name_a)
    ax.set_ylabel("%s's signed distance / dx" % name_b)
    ax.set_title("%s's interface seen from %s's: positive outside %s's solid" % (name_a, name_b, name_b), fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return True


def converge_plots(conv, out_h, out_cost):
    """Per quantity, the error against h (or, with an extrapolated reference for a profile,
    the norms of successive differences) with its fitted line and the finest level's band,
    and the error against run time."""
    names = []
    for ladder in conv["ladders"].values():
        for q in ladder.get("quantities", []):
            if q["quantity"] not in names:
                names.append(q["quantity"])
    n = max(1, len(names))
    fig, axes = plt.subplots(1, n, figsize=(4.5 * n, 4), squeeze=False)
    fig2, axes2 = plt.subplots(1, n, figsize=(4.5 * n, 4), squeeze=False)
    for col, name in enumerate(names):
        ax, ax2 = axes[0][col], axes2[0][col]
        failures = []
        for backend, ladder in conv["ladders"].items():
            q = next((q for q in ladder.get("quantities", []) if q["quantity"] == name), None)
            if q is not None and q.get("failure"):
                failures.append("%s: %s" % (backend, q["failure"]))
            if q is None or q.get("failure"):
                continue
            runs = ladder["runs"]
            h_all = np.array([r["h"] for r in runs])
            wall = np.array([r["wall_s"] for r in runs])
            if q.get("error") and all(e is not None and e > 0 for e in q["error"]):
                h = np.array(q["error_h"])
                e = np.array(q["error"])
                w = np.array([wall[list(h_all).index(x)] for x in h])
                label = "%s (error)" % backend
            elif q.get("differences") and all(d is not None and abs(d) > 0 for d in q["differences"]):
                h = h_all[:-1]
                e = np.abs(np.array(q["differences"]))
                w = wall[:-1]
                label = "%s (successive differences)" % backend
            else:
                continue
            colour = COLOURS.get(backend)
            ax.loglog(h, e, "o-", color=colour, label=label)
            ax2.loglog(w, e, "o-", color=colour, label=backend)
            p = q.get("order")
            if p is not None and np.isfinite(p) and len(h) >= 2:
                ax.loglog(h, e[-1] * (h / h[-1]) ** p, ":", color=colour, lw=0.8)
            band = q.get("band")
            if band is not None and band > 0:
                ax.errorbar([h_all[-1]], [band], fmt="s", color=colour, ms=4, capsize=3)
        for a in (ax, ax2):  # a quantity that could not be measured says why where its plot would be
            if failures:
                a.text(0.5, 0.5, textwrap.fill("; ".join(failures), 50), ha="center", va="center", fontsize=7,
                       transform=a.transAxes)
        ax.set_xlabel("h (%s)" % conv.get("refine", "grid"))
        ax.set_title("%s\nagainst %s; squares: band U of the finest" % (name, conv.get("reference", "")), fontsize=8)
        ax2.set_xlabel("run time [s]")
        ax2.set_title(name, fontsize=8)
        for a in (ax, ax2):
            a.grid(alpha=0.3, which="both")
            if a.get_legend_handles_labels()[0]:
                a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out_h, dpi=110)
    fig2.tight_layout()
    fig2.savefig(out_cost, dpi=110)
    plt.close(fig)
    plt.close(fig2)


def main(folder, chosen):
    parts = ["<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>fsiv report</title>",
             "<style>body{font-family:sans-serif;max-width:1400px}td,th{padding:2px 8px;text-align:right}"
             "table{border-collapse:collapse}tr:nth-child(even){background:#f3f3f3}"
             "img{max-width:100%;height:auto}</style></head><body>",
             "<h1>fsiv report: %s</h1>" % html.escape(folder)]
    cmp_path = os.path.join(folder, "compare.json")
    if os.path.exists(cmp_path):
        with open(cmp_path) as fh:
            c = json.load(fh)
        parts.append("<p>Scene <code>%s</code> %s</p>" % (html.escape(c.get("scene", "")),
                                                          html.escape(" ".join("--set " + s for s in c.get("sets", [])))))
        parts.append("<table><tr><th>back-end</th><th>status</th><th>steps</th><th>wall [s]</th>"
                     "<th>dV/V final</th><th>max |dV/V|</th><th>dV/V from det A, final</th><th>max |u| inside, end</th></tr>")
        for key in ("a", "b"):
            r = c[key]
            parts.append("<tr><td>%s</td><td>%s</td><td>%d</td><td>%.2f</td><td>%.3e</td><td>%.3e</td><td>%.3e</td>"
                         "<td>%.3e</td></tr>"
                         % (r["backend"], html.escape(r["status"]), r["steps"], r["wall_s"], r["volume_change_final"],
                            r["volume_change_max"], r.get("volume_change_det_final", 0.0),
                            r["max_velocity_inside_final"]))
        parts.append("</table>")
        if c["b"]["wall_s"] > 0:
            parts.append("<p>Cost ratio %s / %s = %.3f (solver wall time of each run).</p>"
                         % (c["a"]["backend"], c["b"]["backend"], c["a"]["wall_s"] / c["b"]["wall_s"]))
        parts.append("<h2>Interface distance and velocity difference</h2><table><tr><th>t</th>"
                     "<th>Hausdorff / dx</th><th>mean / dx</th><th>|du| L2</th><th>|du| Linf</th>"
                     "<th>inside solid Linf</th></tr>")
        for t in c["times"]:
            i = t.get("interface")
            parts.append("<tr><td>%.4g</td><td>%s</td><td>%s</td><td>%.3e</td><td>%.3e</td><td>%.3e</td></tr>"
                         % (t["t"], "%.3f" % i["hausdorff_dx"] if i else "-", "%.3f" % i["mean_dx"] if i else "-",
                            t["velocity_domain"]["l2"], t["velocity_domain"]["linf"], t["velocity_solid"]["linf"]))
        parts.append("</table>")
        runs = []
        for key in ("a", "b"):
            p = c[key]["path"]
            if not os.path.isabs(p) and not os.path.exists(p):
                p = os.path.join(folder, os.path.basename(p))
            runs.append((c[key]["backend"], RunFile(p)))
        series_plot(runs, os.path.join(folder, "series.png"))
        parts.append("<h2>Time series</h2><img src='series.png' alt='time series of both runs: max |u|, "
                     "solid volume change, max |u| inside the solid, kinetic and elastic energy'>")
        if distance_plot(c["times"], os.path.join(folder, "distance.png")):
            parts.append("<h2>Interface distance</h2><img src='distance.png' alt='Hausdorff and mean distance "
                         "between the two runs&#39; interfaces over time, in grid spacings'>")
        times = [t["t"] for t in c["times"]]
        if chosen:
            times = chosen
        elif len(times) > 4:
            times = [times[int(round(k * (len(times) - 1) / 3))] for k in range(4)]
        if times:
            overlay_plot(runs, times, os.path.join(folder, "interfaces.png"))
            parts.append("<h2>Interfaces (zero contour of the solid's signed distance)</h2><img src='interfaces.png' "
                         "alt='the interfaces of both runs overlaid at %s'>" % ", ".join("t = %.4g" % t for t in times))
            if gap_plot(runs, times, os.path.join(folder, "interface_gap.png")):
                parts.append("<p>Their difference, magnified: the second run's signed distance along the first "
                             "run's interface.</p><img src='interface_gap.png' alt='the signed distance of one "
                             "run&#39;s interface from the other&#39;s, in grid spacings, along the interface'>")
    conv_path = os.path.join(folder, "converge.json")
    if os.path.exists(conv_path):
        with open(conv_path) as fh:
            conv = json.load(fh)
        converge_plots(conv, os.path.join(folder, "error_h.png"), os.path.join(folder, "error_cost.png"))
        parts.append("<h2>Convergence: %s</h2><pre>%s</pre><img src='error_h.png' alt='error against the ladder&#39;s "
                     "spacing, per quantity'> <img src='error_cost.png' alt='error against the run time, per quantity'>"
                     % (html.escape(conv.get("metric", "")), html.escape(conv.get("table", ""))))
    parts.append("</body></html>")
    with open(os.path.join(folder, "report.html"), "w") as fh:
        fh.write("\n".join(parts))
    print(os.path.join(folder, "report.html"))


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit("usage: report.py DIR [TIME ...]")
    main(sys.argv[1], [float(t) for t in sys.argv[2:]])
