#!/usr/bin/python3
"""Draws forces.csv of `hapnav curve` as the paper's Fig. 6: force magnitude against time, one
panel per force model, with the moment the tool's surface reaches the region marked.

usage: plot_forces.py FORCES_CSV OUT_PNG
"""
import csv
import sys
from array import array

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_columns(path):
    """The header and the columns the figure draws (t, tool_distance, every *_mag) as arrays of
    doubles, read row by row: a long run's ticks.csv (streamed to disk by hapnav) is never held
    whole, only these columns at 8 bytes a value."""
    with open(path, newline="") as f:
        rows = csv.reader(f)
        header = next(rows, None)
        if header is None:
            raise SystemExit(f"plot_forces.py: {path}: no samples")
        wanted = [i for i, name in enumerate(header) if name in ("t", "tool_distance") or name.endswith("_mag")]
        cols = {header[i]: array("d") for i in wanted}
        count = 0
        for line_no, row in enumerate(rows, start=2):
            if len(row) != len(header):
                raise SystemExit(f"plot_forces.py: {path}:{line_no}: {len(row)} fields, header has {len(header)}")
            for i in wanted:
                cols[header[i]].append(float(row[i]))
            count += 1
    if count < 1:
        raise SystemExit(f"plot_forces.py: {path}: no samples")
    return header, cols


def main(argv):
    if len(argv) != 3:
        raise SystemExit(__doc__)
    header, cols = read_columns(argv[1])
    models = [h[: -len("_mag")] for h in header if h.endswith("_mag")]
    if not models:
        raise SystemExit(f"plot_forces.py: {argv[1]}: no *_mag columns")
    t = cols["t"]
    contact = next((t[i] for i, d in enumerate(cols["tool_distance"]) if d <= 0.0), None)

    ncols = 2 if len(models) > 1 else 1
    nrows = (len(models) + ncols - 1) // ncols
    fig, axes = plt.subplots(nrows, ncols, figsize=(5.2 * ncols, 2.1 * nrows), sharex=True, squeeze=False)
    for ax in axes.flat[len(models):]:
        ax.set_visible(False)
    for ax, model in zip(axes.flat, models):
        ax.plot(t, cols[model + "_mag"], color="tab:red" if model == "max_normal" else "tab:blue", lw=1.2)
        if contact is not None:
            ax.axvline(contact, color="0.4", ls="--", lw=0.8)
        ax.set_title(model + ("  (paper's model)" if model == "max_normal" else ""), fontsize=9)
        ax.set_ylabel("|F| (N)", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)", fontsize=8)
    fig.suptitle("Force against time on one approach (dashed: tool surface reaches the region)", fontsize=10)
    fig.tight_layout()
    fig.savefig(argv[2], dpi=110, metadata={"Software": None})
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
