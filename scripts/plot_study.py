#!/usr/bin/python3
"""Draws the in-silico user study (issue 5) as the paper's error-bar plots: errors and elapsed
time per trial, without and with haptic support, mean ± SD over the operators with every
operator as a dot.

usage: plot_study.py TRIALS_CSV OUT_DIR
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PROG = "plot_study.py"
COLUMNS = ["operator", "group", "procedure", "order", "phase", "condition", "model", "errors", "error_time_s",
           "deepest_mm", "elapsed_s", "reached_targets", "completed", "contact_ticks", "unfelt_contact_ticks",
           "deepest_unfelt_mm", "max_applied_force_N", "device_faults"]
OUTPUTS = {"errors": "study_errors.png", "elapsed_s": "study_time.png"}

EPILOG = f"""\
input: the per-trial CSV of `hapnav study`, a header line then one row per trial:
  {",".join(COLUMNS)}
  group 1|2 (Table 1), procedure 1-4 (Proc. of Table 1), order 1|2 (the trial's place in its
  phase), phase practice|task, condition without|with, model the force
  model of a `with` row (e.g. max_normal) and `none` for a `without` row, errors and
  reached_targets non-negative integers, error_time_s, deepest_mm and elapsed_s finite and >= 0,
  completed 0|1, contact_ticks a non-negative integer, unfelt_contact_ticks (a non-negative
  integer) and deepest_unfelt_mm (finite and >= 0) for a `with` row and `none` for a `without`
  row (no model, nothing owed), max_applied_force_N (the master device's largest applied force,
  N) finite and >= 0, device_faults a non-negative integer. Only task rows are plotted.

outputs, in OUT_DIR (created if missing), one figure per measure:
  study_errors.png  errors per trial
  study_time.png    elapsed time per trial (s)
  Each figure has one group per force model: "without support" (every `without` task row, the
  same baseline in every group) next to "with support" (the task rows with that model), in the
  order the models first appear. Dots are the operators (an operator with several task rows of
  one condition and model is drawn at their mean; a thin line joins an operator's two dots), the
  error bar is the mean ± the sample SD (n - 1) of the operators.

exit status: 0 when both figures are written; 2 for a bad command line, a missing or unreadable
file, a malformed CSV (the message names the file and line) or no task rows.
"""


class StudyError(Exception):
    pass


def fail_at(path, line, message):
    raise StudyError(f"{path}:{line}: {message}")


def parse_int(path, line, name, text, allowed=None):
    try:
        value = int(text)
    except ValueError:
        fail_at(path, line, f"{name} must be an integer, got '{text}'")
    if value < 0 or (allowed is not None and value not in allowed):
        rule = " or ".join(str(a) for a in allowed) if allowed is not None else ">= 0"
        fail_at(path, line, f"{name} must be {rule}, got {value}")
    return value


def parse_float(path, line, name, text):
    try:
        value = float(text)
    except ValueError:
        fail_at(path, line, f"{name} must be a number, got '{text}'")
    if not math.isfinite(value) or value < 0.0:
        fail_at(path, line, f"{name} must be finite and >= 0, got {text}")
    return value


def parse_choice(path, line, name, text, choices):
    if text not in choices:
        fail_at(path, line, f"{name} must be {' or '.join(choices)}, got '{text}'")
    return text


def read_trials(path):
    """The task rows of `path` as dicts, after checking every row (practice rows included)."""
    try:
        with open(path, newline="", encoding="utf-8") as f:
            reader = csv.reader(f)
            try:
                rows = [(reader.line_num, row) for row in reader]
            except csv.Error as e:
                fail_at(path, reader.line_num, f"not CSV: {e}")
    except (OSError, UnicodeDecodeError) as e:
        raise StudyError(f"{path}: cannot read: {e}")
    if not rows:
        fail_at(path, 1, "empty file, expected the header " + ",".join(COLUMNS))
    line, header = rows[0]
    if header != COLUMNS:
        fail_at(path, line, f"header is '{','.join(header)}', expected '{','.join(COLUMNS)}'")
    trials = []
    for line, row in rows[1:]:
        if len(row) != len(COLUMNS):
            fail_at(path, line, f"{len(row)} fields, the header has {len(COLUMNS)}")
        raw = dict(zip(COLUMNS, row))
        if not raw["operator"]:
            fail_at(path, line, "operator is empty")
        t = {"operator": raw["operator"]}
        t["group"] = parse_choice(path, line, "group", raw["group"], ["1", "2"])
        t["procedure"] = parse_int(path, line, "procedure", raw["procedure"], [1, 2, 3, 4])
        t["order"] = parse_int(path, line, "order", raw["order"], [1, 2])
        t["phase"] = parse_choice(path, line, "phase", raw["phase"], ["practice", "task"])
        t["condition"] = parse_choice(path, line, "condition", raw["condition"], ["without", "with"])
        t["model"] = raw["model"]
        if t["condition"] == "without" and t["model"] != "none":
            fail_at(path, line, f"model must be none for condition without, got '{t['model']}'")
        if t["condition"] == "with" and t["model"] in ("", "none"):
            fail_at(path, line, f"condition with needs a force model, got '{t['model']}'")
        t["errors"] = parse_int(path, line, "errors", raw["errors"])
        for name in ["error_time_s", "deepest_mm", "elapsed_s"]:
            t[name] = parse_float(path, line, name, raw[name])
        t["reached_targets"] = parse_int(path, line, "reached_targets", raw["reached_targets"])
        t["completed"] = parse_int(path, line, "completed", raw["completed"], [0, 1])
        t["contact_ticks"] = parse_int(path, line, "contact_ticks", raw["contact_ticks"])
        if t["condition"] == "without":
            for name in ["unfelt_contact_ticks", "deepest_unfelt_mm"]:
                if raw[name] != "none":
                    fail_at(path, line, f"{name} must be none for condition without, got '{raw[name]}'")
        else:
            t["unfelt_contact_ticks"] = parse_int(path, line, "unfelt_contact_ticks", raw["unfelt_contact_ticks"])
            t["deepest_unfelt_mm"] = parse_float(path, line, "deepest_unfelt_mm", raw["deepest_unfelt_mm"])
        t["max_applied_force_N"] = parse_float(path, line, "max_applied_force_N", raw["max_applied_force_N"])
        t["device_faults"] = parse_int(path, line, "device_faults", raw["device_faults"])
        if t["phase"] == "task":
            trials.append(t)
    if not trials:
        raise StudyError(f"{path}: no task rows (phase task) to plot")
    return trials


def mean_sd(values):
    n = len(values)
    mean = sum(values) / n
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1)) if n > 1 else 0.0
    return mean, sd


def per_operator(trials, measure, condition, model):
    """{operator: mean of `measure` over its task rows of (condition, model)}."""
    values = {}
    for t in trials:
        if t["condition"] == condition and t["model"] == model:
            values.setdefault(t["operator"], []).append(float(t[measure]))
    return {op: sum(v) / len(v) for op, v in values.items()}


def draw(trials, measure, ylabel, title, out_png):
    models = []
    for t in trials:
        if t["condition"] == "with" and t["model"] not in models:
            models.append(t["model"])
    operators = []
    for t in trials:
        if t["operator"] not in operators:
            operators.append(t["operator"])
    # The same horizontal offset for an operator in every column, so its dots line up.
    spread = 0.24
    offset = {op: (spread * (i / (len(operators) - 1) - 0.5) if len(operators) > 1 else 0.0)
              for i, op in enumerate(operators)}

    baseline = per_operator(trials, measure, "without", "none")
    columns = []  # (x, label, colour, {operator: value})
    groups = models if models else [None]
    for g, model in enumerate(groups):
        x0 = 2.6 * g
        if baseline:
            columns.append((x0, "without\nsupport", "0.45", baseline))
        if model is not None:
            colour = "tab:red" if model == "max_normal" else "tab:blue"
            label = "with support" + ("" if len(models) == 1 else "\n" + model)
            columns.append((x0 + 1.0, label, colour, per_operator(trials, measure, "with", model)))

    fig, ax = plt.subplots(figsize=(max(3.6, 2.0 + 1.5 * len(columns)), 3.4))
    if baseline:
        for g, model in enumerate(models):
            with_values = columns[2 * g + 1][3]
            for op in operators:
                if op in baseline and op in with_values:
                    x0 = 2.6 * g
                    ax.plot([x0 + offset[op], x0 + 1.0 + offset[op]], [baseline[op], with_values[op]],
                            color="0.8", lw=0.6, zorder=1)
    for x, _, colour, values in columns:
        ops = [op for op in operators if op in values]
        ax.scatter([x + offset[op] for op in ops], [values[op] for op in ops], s=14, color=colour,
                   alpha=0.6, edgecolors="none", zorder=2)
        mean, sd = mean_sd([values[op] for op in ops])
        ax.errorbar([x + spread / 2 + 0.18], [mean], yerr=[sd], fmt="o", color="black", ms=5,
                    capsize=4, lw=1.2, zorder=3)
    ax.set_xticks([c[0] for c in columns])
    ax.set_xticklabels([c[1] for c in columns], fontsize=8)
    if len(models) > 1:
        for g, model in enumerate(models):
            ax.text(2.6 * g + 0.5, 1.01, model + ("  (paper's model)" if model == "max_normal" else ""),
                    transform=ax.get_xaxis_transform(), ha="center", va="bottom", fontsize=8)
    elif len(models) == 1:
        title += f"  (force model {models[0]})"
    ax.set_xlim(columns[0][0] - 0.6, columns[-1][0] + 0.7)
    ax.set_ylim(bottom=0.0)
    ax.set_ylabel(ylabel, fontsize=8)
    ax.tick_params(axis="y", labelsize=7)
    ax.grid(axis="y", alpha=0.3)
    ax.set_title(title + "\n(dots: operators; bar: mean ± SD)", fontsize=9, pad=16 if len(models) > 1 else 6)
    fig.tight_layout()
    fig.savefig(out_png, dpi=110, metadata={"Software": None})
    plt.close(fig)


def main(argv):
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0],
                                     epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("trials_csv", metavar="TRIALS_CSV", help="per-trial CSV of `hapnav study`")
    parser.add_argument("out_dir", metavar="OUT_DIR", help="folder for study_errors.png and study_time.png")
    args = parser.parse_args(argv[1:])  # exits 2 on a bad command line
    try:
        trials = read_trials(args.trials_csv)
        try:
            os.makedirs(args.out_dir, exist_ok=True)
        except OSError as e:
            raise StudyError(f"{args.out_dir}: cannot create the output folder: {e}")
        for measure, ylabel, title in [("errors", "errors per trial", "Errors (contact onsets with untouchable tissue)"),
                                       ("elapsed_s", "elapsed time (s)", "Elapsed time")]:
            out_png = os.path.join(args.out_dir, OUTPUTS[measure])
            try:
                draw(trials, measure, ylabel, title, out_png)
            except OSError as e:
                raise StudyError(f"{out_png}: cannot write: {e}")
            print(f"{PROG}: wrote {out_png}")
    except StudyError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
