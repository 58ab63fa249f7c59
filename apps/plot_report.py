#!/usr/bin/env python3
"""Figures of a seepfail run: PNGs beside the CSV files of an output folder.

Usage: plot_report.py OUTPUT_DIR

Called by `seepfail run` after the results are written (and usable by hand on
any output folder).  Prints the name of every PNG it wrote, one per line, on
standard output; the program lists them in summary.json.

What it draws, from what the folder holds:
  * every time series (a CSV whose first column is a time) -> <name>.png,
    one panel per quantity group (safety factors, heads, fluxes, ...);
  * numbered profile files (phreatic lines, exit gradients, line probes:
    <stem>_NNNN.csv) -> one overlay figure <stem>.png, coloured by output time;
  * the FEM safety-factor / head field samples (fem_field_NNNN.csv with x, y
    and field columns) -> contour maps of the last output time.
"""
import csv
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    """Comment lines (#) and the header, then float rows."""
    comments, header, rows = [], None, []
    with open(path, newline="") as f:
        for line in f:
            if line.startswith("#"):
                comments.append(line[1:].strip())
                continue
            if header is None:
                header = [c.strip() for c in line.strip().split(",")]
                continue
            if not line.strip():
                continue
            try:
                rows.append([float(v) for v in line.strip().split(",")])
            except ValueError:
                continue
    return comments, header or [], rows


def save(fig, out_dir, stem):
    """Write <stem>.png atomically (temporary + rename); return its name."""
    png = os.path.join(out_dir, stem + ".png")
    fig.savefig(png + ".tmp.png", dpi=110)
    os.replace(png + ".tmp.png", png)
    plt.close(fig)
    return os.path.basename(png)


def column(rows, j):
    return [r[j] for r in rows if j < len(r)]


def pretty(name):
    """'head_m' -> 'head [m]'."""
    units = {"_m3_per_m": " [m³/m]", "_m": " [m]", "_s": " [s]", "_h": " [h]", "_mm": " [mm]",
             "_Pa": " [Pa]", "_kPa": " [kPa]", "_m3_per_s": " [m³/s]",
             "_m2_per_s": " [m²/s]", "_m_per_s": " [m/s]", "_kg": " [kg]"}
    for suffix, unit in sorted(units.items(), key=lambda kv: -len(kv[0])):
        if name.endswith(suffix):
            return name[: -len(suffix)].replace("_", " ") + unit
    return name.replace("_", " ")


def time_axis(header, rows):
    """Time column in the most readable unit."""
    t = column(rows, 0)
    name = header[0]
    if name.endswith("_s") and t and max(t) > 3 * 3600:
        return [v / 3600 for v in t], "time [h]"
    if name.endswith("_s") and t and max(t) > 600:
        return [v / 60 for v in t], "time [min]"
    return t, pretty(name)


def plot_time_series(path, out_dir):
    _, header, rows = read_csv(path)
    if len(header) < 2 or len(rows) < 2:
        return None
    t, tlabel = time_axis(header, rows)
    quantities = header[1:]
    n = min(len(quantities), 12)
    ncols = 1 if n <= 3 else 2
    nrows = math.ceil(n / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(7 * ncols, 2.4 * nrows + 0.6),
                             squeeze=False, sharex=True)
    for k in range(nrows * ncols):
        ax = axes[k // ncols][k % ncols]
        if k >= n:
            ax.set_visible(False)
            continue
        y = column(rows, k + 1)
        ax.plot(t[: len(y)], y, lw=1.4)
        ax.set_ylabel(pretty(quantities[k]), fontsize=8)
        ax.grid(alpha=0.3)
        if "safety" in quantities[k].lower() or quantities[k].lower().startswith("fs"):
            ax.axhline(1.0, color="r", lw=0.8, ls="--")
    for ax in axes[-1]:
        ax.set_xlabel(tlabel)
    stem = os.path.splitext(os.path.basename(path))[0]
    fig.suptitle(stem.replace("_", " "))
    fig.tight_layout()
    return save(fig, out_dir, stem)


def plot_profiles(stem, paths, out_dir):
    fig, ax = plt.subplots(figsize=(7, 4.5))
    cmap = plt.get_cmap("viridis")
    drawn = 0
    for k, path in enumerate(paths):
        comments, header, rows = read_csv(path)
        if len(header) < 2 or not rows:
            continue
        label = next((c for c in comments if "time" in c.lower()), os.path.basename(path))
        ax.plot(column(rows, 0), column(rows, 1), lw=1.2,
                color=cmap(k / max(1, len(paths) - 1)), label=label)
        ax.set_xlabel(pretty(header[0]))
        ax.set_ylabel(pretty(header[1]))
        drawn += 1
    if drawn == 0:
        plt.close(fig)
        return None
    if drawn <= 12:
        ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    ax.set_title(stem.replace("_", " "))
    fig.tight_layout()
    return save(fig, out_dir, stem)


def plot_field(path, out_dir):
    """Contour maps of a sampled field file: columns x, y, then fields."""
    _, header, rows = read_csv(path)
    if len(header) < 3 or len(rows) < 10:
        return []
    import matplotlib.tri as mtri

    x, y = column(rows, 0), column(rows, 1)
    try:
        tri = mtri.Triangulation(x, y)
    except Exception:  # degenerate sample set
        return []
    # Cell centres of a non-convex section (a dike's slopes, a pile's
    # slit): the Delaunay hull bridges the gaps with long triangles; leave
    # out any triangle with an edge over 3x its vertices' spacing.
    near = [float("inf")] * len(x)
    edges = []
    for a, b, c in tri.triangles:
        lens = []
        for i, j in ((a, b), (b, c), (c, a)):
            d = math.hypot(x[i] - x[j], y[i] - y[j])
            near[i] = min(near[i], d)
            near[j] = min(near[j], d)
            lens.append(d)
        edges.append(max(lens))
    tri.set_mask([edges[k] > 3.0 * max(near[v] for v in t)
                  for k, t in enumerate(tri.triangles)])
    written = []
    for j in range(2, len(header)):
        v = column(rows, j)
        fig, ax = plt.subplots(figsize=(8, 4.5))
        name = header[j]
        if "fs" in name.lower() or "safety" in name.lower():
            vv = [min(max(val, 0.0), 3.0) for val in v]
            c = ax.tricontourf(tri, vv, levels=[0, 0.5, 0.8, 1.0, 1.2, 1.5, 2.0, 3.0],
                               cmap="RdYlGn")
            ax.tricontour(tri, vv, levels=[1.0], colors="k", linewidths=1.2)
        else:
            c = ax.tricontourf(tri, v, levels=20, cmap="viridis")
            ax.tricontour(tri, v, levels=10, colors="k", linewidths=0.4)
        fig.colorbar(c, ax=ax, label=pretty(name))
        ax.set_aspect("equal")
        ax.set_xlabel(pretty(header[0]))
        ax.set_ylabel(pretty(header[1]))
        ax.set_title(pretty(name))
        fig.tight_layout()
        written.append(save(fig, out_dir, "map_" + name))
    return written


def main():
    if len(sys.argv) != 2 or not os.path.isdir(sys.argv[1]):
        print("usage: plot_report.py OUTPUT_DIR", file=sys.stderr)
        return 2
    out_dir = sys.argv[1]
    numbered = re.compile(r"^(.*)_(\d{4,})\.csv$")
    profiles, fields, written = {}, [], []
    for name in sorted(os.listdir(out_dir)):
        if not name.endswith(".csv") or name.startswith("."):
            continue
        path = os.path.join(out_dir, name)
        m = numbered.match(name)
        if m and m.group(1).endswith("field"):
            fields.append(path)
        elif m:
            profiles.setdefault(m.group(1), []).append(path)
        else:
            _, header, _ = read_csv(path)
            if header and header[0].lower().startswith("time"):
                png = plot_time_series(path, out_dir)
                if png:
                    written.append(png)
    for stem, paths in sorted(profiles.items()):
        # At most ~12 curves: thin out long histories evenly, keep the last.
        if len(paths) > 12:
            step = math.ceil(len(paths) / 12)
            paths = paths[::step] + ([paths[-1]] if paths[-1] not in paths[::step] else [])
        png = plot_profiles(stem, paths, out_dir)
        if png:
            written.append(png)
    if fields:
        written.extend(plot_field(fields[-1], out_dir))
    for png in written:
        print(png)
    return 0


if __name__ == "__main__":
    sys.exit(main())
