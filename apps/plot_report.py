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
    and field columns) -> contour maps of the last output time;
  * a staged run (summary.json: results.analysis "staged"; staged_handoffs.csv,
    handoff_NN_sph_monitor.csv, handoff_NN_particles_final.csv) ->
    staged_handoffs.png (Delta H and prism FS of every FEM -> SPH hand-off,
    stood / failed), staged_uplift.png (prism uplift over SPH time, one line
    per hand-off) and staged_sph_NN.png (the last hand-off's particles at the
    end, soil coloured by speed).  Each is drawn only from the files present;
  * a comparison (`seepfail compare`: compare.csv) -> compare.png, the
    failure head of each analysis (the full-domain SPH's bracket of held
    heads) against the experiment, and their wall times.
"""
import csv
import json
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


def time_unit(name, t):
    """Divisor and axis label that show the times t of column `name` best."""
    if name.endswith("_s") and t and max(t) > 3 * 3600:
        return 3600.0, "time [h]"
    if name.endswith("_s") and t and max(t) > 600:
        return 60.0, "time [min]"
    return 1.0, pretty(name)


def time_axis(header, rows):
    """Time column in the most readable unit."""
    t = column(rows, 0)
    scale, label = time_unit(header[0], t)
    return [v / scale for v in t], label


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


# --- staged runs: FEM -> SPH hand-offs ---------------------------------------

HANDOFF_FILE = re.compile(r"^handoff_(\d+)_(sph_monitor|particles_final)\.csv$")


def read_summary(out_dir):
    """summary.json as a dict ({} when absent or unreadable), its "results"
    and "parameters" dicts (empty when missing)."""
    try:
        with open(os.path.join(out_dir, "summary.json")) as f:
            summary = json.load(f)
    except (OSError, ValueError):
        summary = {}
    if not isinstance(summary, dict):
        summary = {}
    for key in ("results", "parameters"):
        if not isinstance(summary.get(key), dict):
            summary[key] = {}
    return summary


def parameter(summary, path, default):
    """A numeric case parameter from summary.json (path: subsection names,
    then the entry), else `default`."""
    value = summary.get("parameters", {})
    for key in path:
        if not isinstance(value, dict) or key not in value:
            return default
        value = value[key]
    try:
        return float(value)
    except (TypeError, ValueError):
        return default


def finite(v):
    return v is not None and not math.isnan(v) and not math.isinf(v)


def records(path):
    """Rows of a numeric CSV file as dicts keyed by its header."""
    _, header, rows = read_csv(path)
    return [dict(zip(header, r)) for r in rows]


def handoff_files(out_dir, kind):
    """{hand-off number: path} of the handoff_NN_<kind>.csv files."""
    found = {}
    for name in os.listdir(out_dir):
        m = HANDOFF_FILE.match(name)
        if m and m.group(2) == kind:
            found[int(m.group(1))] = os.path.join(out_dir, name)
    return found


def handoff_label(number, row, dH_m=None):
    """'#2: ΔH = 140 mm (failed)' from the hand-off's staged_handoffs.csv row
    (or a Delta H read elsewhere when the row is missing)."""
    if row is not None:
        dH_m = row.get("delta_H_m", dH_m)
    text = "#%d" % number
    if finite(dH_m):
        text += ": ΔH = %.0f mm" % (1e3 * dH_m)
    if row is not None and "sph_failed" in row:
        text += " (failed)" if row["sph_failed"] > 0.5 else " (stood)"
    return text


def fem_prism_file(out_dir):
    """The FEM time series with the Terzaghi prism FS (fem_safety_factors.csv,
    else any fem_*.csv whose first column is a time and that has a
    prism_safety_factor column)."""
    preferred = os.path.join(out_dir, "fem_safety_factors.csv")
    candidates = [preferred] if os.path.isfile(preferred) else []
    candidates += [os.path.join(out_dir, n) for n in sorted(os.listdir(out_dir))
                   if n.startswith("fem_") and n.endswith(".csv")]
    for path in candidates:
        _, header, rows = read_csv(path)
        if header and header[0].lower().startswith("time") and \
                "prism_safety_factor" in header and rows:
            return header, rows
    return None, None


def plot_staged_handoffs(out_dir, summary, handoffs):
    """Delta H of every hand-off over FEM time, stood / failed, annotated with
    the SPH's largest prism uplift; the FEM prism FS on a second axis."""
    if not handoffs:
        return None
    fem_header, fem_rows = fem_prism_file(out_dir)
    times = [h.get("fem_time_s", float("nan")) for h in handoffs]
    if not all(finite(t) for t in times):  # no FEM times: number the hand-offs
        times = [h.get("handoff", k + 1) for k, h in enumerate(handoffs)]
        scale, xlabel = 1.0, "hand-off"
        fem_rows = None
    else:
        all_t = times + (column(fem_rows, 0) if fem_rows else [])
        scale, xlabel = time_unit("fem_time_s", all_t)
        xlabel = "FEM " + xlabel
    x = [t / scale for t in times]

    fig, ax = plt.subplots(figsize=(8, 4.8))
    ax2 = ax.twinx()
    fs_colour = "tab:blue"
    fs_drawn = []
    if fem_rows:
        j_dH = fem_header.index("head_difference_m") if "head_difference_m" in fem_header else None
        j_fs = fem_header.index("prism_safety_factor")
        t_fem = [r[0] / scale for r in fem_rows]
        if j_dH is not None:
            ax.plot(t_fem, [1e3 * r[j_dH] for r in fem_rows], color="0.55", lw=1.2,
                    label="FEM ΔH")
        pts = [(t, r[j_fs]) for t, r in zip(t_fem, fem_rows) if finite(r[j_fs])]
        ax2.plot([p[0] for p in pts], [p[1] for p in pts], color=fs_colour, lw=1.0,
                 ls=":", label="FEM prism FS")
        fs_drawn += [p[1] for p in pts]

    dH = [1e3 * h.get("delta_H_m", float("nan")) for h in handoffs]
    failed = [h.get("sph_failed", 0.0) > 0.5 for h in handoffs]
    for state, marker, colour, label in ((False, "o", "tab:green", "hand-off: SPH stood"),
                                         (True, "X", "tab:red", "hand-off: SPH failed")):
        xs = [xi for xi, f in zip(x, failed) if f == state]
        ys = [yi for yi, f in zip(dH, failed) if f == state]
        if xs:
            ax.scatter(xs, ys, marker=marker, s=90, color=colour, edgecolor="k",
                       linewidths=0.6, zorder=4, label=label)
    for k, h in enumerate(handoffs):
        uplift = h.get("sph_max_uplift_m", float("nan"))
        text = "#%d" % h.get("handoff", k + 1)
        if finite(uplift):
            text += "\nuplift %.1f mm" % (1e3 * uplift)
        ax.annotate(text, (x[k], dH[k]), xytext=(-8, 8), textcoords="offset points",
                    ha="right", va="bottom", fontsize=7,
                    bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="0.7", alpha=0.85))

    fs = [h.get("prism_safety_factor", float("nan")) for h in handoffs]
    pts = [(xi, v) for xi, v in zip(x, fs) if finite(v)]
    if pts:
        ax2.scatter([p[0] for p in pts], [p[1] for p in pts], marker="s", s=40,
                    facecolor="none", edgecolor=fs_colour, linewidths=1.2, zorder=3,
                    label="prism FS at hand-off")
        fs_drawn += [p[1] for p in pts]
    ax2.axhline(1.0, color=fs_colour, lw=0.8, ls="--", alpha=0.6)
    # The FEM FS is huge at Delta H -> 0: show 0 .. 3 at most.
    top = max([v for v in fs_drawn if v <= 3.0] + [1.2])
    ax2.set_ylim(0.0, 1.08 * top)
    ax2.set_ylabel("Terzaghi prism FS (FEM)", color=fs_colour)
    ax2.tick_params(axis="y", colors=fs_colour)

    measured = summary.get("results", {}).get("measured_critical_head_m")
    heads = [v for v in dH if finite(v)]
    if isinstance(measured, (int, float)) and finite(float(measured)):
        ax.axhline(1e3 * measured, color="k", lw=1.0, ls="--",
                   label="measured critical ΔH = %.0f mm" % (1e3 * measured))
        heads.append(1e3 * measured)

    ax.set_xlabel(xlabel)
    ax.set_ylabel("head difference ΔH [mm]")
    ax.set_ylim(0.0, 1.25 * max(heads + [1.0]))  # room for the notes
    ax.set_xmargin(0.08)
    ax.grid(alpha=0.3)
    ax.set_zorder(ax2.get_zorder() + 1)  # markers and notes above the FS curve
    ax.patch.set_visible(False)
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, fontsize=7, loc="upper left")

    first = next((h for h, f in zip(handoffs, failed) if f), None)
    if first is not None:
        at = first.get("sph_delta_H_at_failure_m", float("nan"))
        if not finite(at):
            at = first.get("delta_H_m", float("nan"))
        title = "SPH failed at ΔH = %.0f mm (hand-off %d)" % (1e3 * at, first.get("handoff", 0))
        stood = [h.get("delta_H_m") for h, f in zip(handoffs, failed)
                 if not f and h.get("delta_H_m", float("nan")) < first.get("delta_H_m", 0.0)]
        if stood:
            title += ", stood at %.0f mm" % (1e3 * max(stood))
    else:
        title = "SPH stood at every hand-off (up to ΔH = %.0f mm)" % max(
            [v for v in dH if finite(v)] + [0.0])
    ax.set_title("staged hand-offs: " + title, fontsize=10)
    fig.tight_layout()
    return save(fig, out_dir, "staged_handoffs")


def plot_staged_uplift(out_dir, summary, by_number):
    """Prism uplift over SPH time of every hand-off, with the failure
    threshold (SPH / Failure monitor / Uplift threshold, 2 mm by default)."""
    monitors = handoff_files(out_dir, "sph_monitor")
    if not monitors:
        return None
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    cmap = plt.get_cmap("viridis")
    drawn = 0
    numbers = sorted(monitors)
    for k, n in enumerate(numbers):
        _, header, rows = read_csv(monitors[n])
        if "prism_uplift_m" not in header or not rows:
            continue
        j = header.index("prism_uplift_m")
        t, u = column(rows, 0), [1e3 * v for v in column(rows, j)]
        dH0 = rows[0][header.index("delta_H_m")] if "delta_H_m" in header else None
        row = by_number.get(n)
        colour = cmap(0.85 * k / max(1, len(numbers) - 1))
        ax.plot(t[: len(u)], u, lw=1.4, color=colour, label=handoff_label(n, row, dH0))
        tf = row.get("sph_failure_time_s", float("nan")) if row else float("nan")
        if row and row.get("sph_failed", 0.0) > 0.5 and finite(tf) and len(t) >= 2:
            # Mark the failure on its curve (uplift interpolated at t_fail).
            uf = u[-1]
            for a in range(len(t) - 1):
                if t[a] <= tf <= t[a + 1]:
                    w = (tf - t[a]) / (t[a + 1] - t[a]) if t[a + 1] > t[a] else 0.0
                    uf = u[a] + w * (u[a + 1] - u[a])
                    break
            ax.plot([tf], [uf], marker="X", ms=9, color="tab:red", mec="k", mew=0.6,
                    ls="none", zorder=4)
        drawn += 1
    if drawn == 0:
        plt.close(fig)
        return None
    threshold = parameter(summary, ("SPH", "Failure monitor", "Uplift threshold"), 2e-3)
    ax.axhline(1e3 * threshold, color="tab:red", lw=1.0, ls="--",
               label="failure threshold %.3g mm" % (1e3 * threshold))
    ax.set_xlabel("SPH time [s]")
    ax.set_ylabel("prism uplift [mm]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    ax.set_title("Terzaghi prism uplift in the SPH of each hand-off (X: failure)",
                 fontsize=10)
    fig.tight_layout()
    return save(fig, out_dir, "staged_uplift")


def read_particles(path):
    """A particles CSV (x, z, vx, vz numeric; phase, kind names): the header
    comment and a list of (x, z, speed, phase, kind)."""
    particles = []
    with open(path, newline="") as f:
        lines = f.read().splitlines()
    comments = [line[1:].strip() for line in lines if line.startswith("#")]
    comment = comments[0] if comments else ""
    reader = csv.reader(line for line in lines if line.strip() and not line.startswith("#"))
    header = [c.strip() for c in next(reader, [])]
    try:
        jx, jz, jvx, jvz = (header.index(c) for c in
                            ("x_m", "z_m", "vx_m_per_s", "vz_m_per_s"))
        jp, jk = header.index("phase"), header.index("kind")
    except ValueError:
        return comment, []
    for r in reader:
        try:
            particles.append((float(r[jx]), float(r[jz]),
                              math.hypot(float(r[jvx]), float(r[jvz])),
                              r[jp].strip(), r[jk].strip()))
        except (IndexError, ValueError):
            continue
    return comment, particles


def plot_staged_particles(out_dir, summary, by_number):
    """The last hand-off's particles at the end of its SPH: free water light
    blue (soil, superposed on its pore water, drawn on top), soil coloured by
    speed, walls grey, the pressure layer purple; one square per particle."""
    from matplotlib.lines import Line2D

    finals = handoff_files(out_dir, "particles_final")
    if not finals:
        return None
    n = max(finals)
    comment, particles = read_particles(finals[n])
    if not particles:
        return None
    xs, zs = [p[0] for p in particles], [p[1] for p in particles]
    width, height = max(xs) - min(xs), max(zs) - min(zs)
    aspect = width / height if height > 0 else 1.0
    fig, ax = plt.subplots(figsize=(min(14.0, max(6.0, 4.6 * aspect + 2.4)), 5.6))
    groups = [  # drawing order: later groups on top
        (lambda p: p[3] == "air" and p[4] == "fluid", "0.88", "air"),
        (lambda p: p[3] == "water" and p[4] == "fluid", "#9ecae1", "water"),
        (lambda p: p[4] == "wall", "0.45", "wall"),
        (lambda p: p[4] == "pressure", "tab:purple", "pressure layer"),
    ]
    collections, handles = [], []
    for keep, colour, label in groups:
        sel = [p for p in particles if keep(p)]
        if sel:
            collections.append(ax.scatter([p[0] for p in sel], [p[1] for p in sel],
                                          s=4, marker="s", color=colour, linewidths=0))
            handles.append(Line2D([], [], marker="s", ls="none", ms=8, color=colour,
                                  label=label))
    soil = [p for p in particles if p[3] == "soil" and p[4] == "fluid"]
    if soil:
        speed = sorted(p[2] for p in soil)
        # A few fast particles would wash out the rest: clip at the 99th
        # percentile (the colour bar's arrow says so).
        vmax = speed[min(len(speed) - 1, int(0.99 * len(speed)))]
        vmax = vmax if vmax > 0 else max(speed[-1], 1e-9)
        cmap = plt.get_cmap("YlOrBr")
        sc = ax.scatter([p[0] for p in soil], [p[1] for p in soil], s=4, marker="s",
                        c=[p[2] for p in soil], cmap=cmap, vmin=0.0, vmax=vmax,
                        linewidths=0)
        collections.append(sc)
        handles.append(Line2D([], [], marker="s", ls="none", ms=8, color=cmap(0.45),
                              label="soil (colour: speed)"))
        fig.colorbar(sc, ax=ax, label="soil speed [m/s]", shrink=0.85,
                     extend="max" if speed[-1] > vmax else "neither")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    ax.grid(alpha=0.2)
    ax.legend(handles=handles, fontsize=8, loc="upper center",
              bbox_to_anchor=(0.5, -0.12), ncol=len(handles), frameon=False)

    row = by_number.get(n)
    title = "hand-off %d at the end of its SPH" % n
    m = re.search(r"t\s*=\s*([0-9.eE+-]+)\s*s", comment)
    if m:
        title += " (t = %s s)" % m.group(1)
    if row is not None:
        title += ": ΔH = %.0f mm, " % (1e3 * row.get("delta_H_m", float("nan")))
        tf = row.get("sph_failure_time_s", float("nan"))
        if row.get("sph_failed", 0.0) > 0.5:
            title += "failed" + (" at t = %.2f s" % tf if finite(tf) else "")
        else:
            title += "stood"
    ax.set_title(title, fontsize=10)
    fig.tight_layout()

    # Marker size: one particle spacing (SPH / Particle spacing, else the
    # mean spacing of the bounding box) in points, once the layout is fixed.
    spacing = parameter(summary, ("SPH", "Particle spacing"), float("nan"))
    if not finite(spacing) or spacing <= 0:
        spacing = math.sqrt(width * height / len(particles)) if width * height > 0 else 0.0
    if spacing > 0:
        fig.canvas.draw()
        x0, x1 = ax.get_xlim()
        points_per_m = ax.get_window_extent().width / fig.dpi * 72.0 / (x1 - x0)
        for c in collections:
            c.set_sizes([(spacing * points_per_m) ** 2])
    return save(fig, out_dir, "staged_sph_%02d" % n)


def plot_staged(out_dir):
    """The staged figures, each only from the files it needs; a problem with
    one is reported on stderr and does not stop the others."""
    summary = read_summary(out_dir)
    analysis = summary.get("results", {}).get("analysis")
    table = os.path.join(out_dir, "staged_handoffs.csv")
    if analysis is not None and analysis != "staged":
        return []
    handoffs = records(table) if os.path.isfile(table) else []
    if analysis is None and not handoffs:
        return []
    by_number = {int(h["handoff"]): h for h in handoffs if finite(h.get("handoff"))}
    written = []
    for draw, args in ((plot_staged_handoffs, (out_dir, summary, handoffs)),
                       (plot_staged_uplift, (out_dir, summary, by_number)),
                       (plot_staged_particles, (out_dir, summary, by_number))):
        try:
            png = draw(*args)
        except Exception as e:  # noqa: BLE001 -- keep the other figures
            plt.close("all")
            print("plot_report.py: %s: %s" % (draw.__name__, e), file=sys.stderr)
            continue
        if png:
            written.append(png)
    return written


def plot_compare(out_dir):
    """compare.csv (seepfail compare) -> compare.png: failure heads against
    the experiment, and wall times."""
    path = os.path.join(out_dir, "compare.csv")
    if not os.path.isfile(path):
        return []
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            rows.append(r)
    if not rows:
        return []

    def num(v):
        try:
            x = float(v)
        except (TypeError, ValueError):
            return float("nan")
        return x

    names = [r["analysis"] for r in rows]
    fail = [1000 * num(r["failure_head_m"]) for r in rows]
    low = [1000 * num(r["last_standing_head_m"]) for r in rows]
    wall = [num(r["wall_s"]) for r in rows]
    measured = 1000 * num(rows[0].get("measured_critical_head_m"))
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 0.6 * len(rows) + 2.2),
                                 gridspec_kw={"width_ratios": [3, 2]})
    y = list(range(len(rows)))[::-1]
    for k, (yk, f, lo) in enumerate(zip(y, fail, low)):
        colour = "C%d" % k
        if finite(f):
            ax.barh(yk, f, color=colour, alpha=0.8)
            ax.text(f, yk, " %.0f" % f, va="center", fontsize=9)
        if finite(lo) and finite(f) and names[k].startswith("full-domain"):
            # the bracket: stood at lo, failed at f
            ax.barh(yk, f - lo, left=lo, color="none", edgecolor="k",
                    hatch="//", label="full-domain bracket (stood, failed]")
        elif finite(lo) and not finite(f):
            ax.barh(yk, lo, color=colour, alpha=0.3)
            ax.text(lo, yk, " > %.0f (stood)" % lo, va="center", fontsize=9)
    if finite(measured) and measured > 0:
        ax.axvline(measured, color="k", ls="--",
                   label="experiment %.0f mm (seed P1 Table 2.1.1)" % measured)
    ax.set_yticks(y)
    ax.set_yticklabels(names)
    ax.set_xlabel("water-level difference at failure dH [mm]")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2,
              fontsize=8)
    ax.set_title("failure head")
    bx.barh(y, wall, color=["C%d" % k for k in range(len(rows))], alpha=0.8)
    for yk, w in zip(y, wall):
        if finite(w):
            bx.text(w, yk, " %.0f s" % w, va="center", fontsize=9)
    bx.set_xscale("log")
    shown = [w for w in wall if finite(w) and w > 0]
    if shown:
        bx.set_xlim(min(shown) / 2, max(shown) * 3)
    bx.set_yticks(y)
    bx.set_yticklabels([])
    bx.set_xlabel("wall time [s] (log)")
    bx.set_title("wall time")
    fig.tight_layout()
    return [save(fig, out_dir, "compare")]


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
    written.extend(plot_staged(out_dir))
    written.extend(plot_compare(out_dir))
    for png in written:
        print(png)
    return 0


if __name__ == "__main__":
    sys.exit(main())
