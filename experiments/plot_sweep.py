#!/usr/bin/python3
"""Charts of a `softpath sweep` (docs/sweeps.md): success rate, mean step time, max volume error
and max penetration per swept combination, one panel each, as a PNG.

Bars are grouped by method (integrator and linear solver, where swept); inside a group one bar
per setting of the other swept keys (dt, stiffness, ...), the same colour for the same setting
in every group. A combination's runs (its seeds and base configs) are pooled: success rate and
mean step time over the runs, max volume error and max penetration the worst run's.

Usage:
  plot_sweep.py DIR/results.csv [--out FILE.png|DIR] [--group-by KEY ...] [--table]

--table also prints the per-combination numbers as a Markdown table. Needs matplotlib
(Debian: apt-get install python3-matplotlib, for /usr/bin/python3).
"""
import argparse
import csv
import json
import math
import os
import sys

METHOD_KEYS = ["simulation.integrator", "simulation.linear_solver", "volume.method", "roadmap.planner"]


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def load(csv_path):
    with open(csv_path, newline="") as f:
        rows = list(csv.DictReader(f))
    meta_path = os.path.join(os.path.dirname(os.path.abspath(csv_path)), "sweep.json")
    if os.path.exists(meta_path):
        with open(meta_path) as f:
            params = json.load(f)["parameter_columns"]
    else:  # results.csv alone: the columns between `base` and the first column of result.json
        header = list(rows[0].keys()) if rows else []
        end = header.index("name") if "name" in header else 2
        params = header[2:end]
    return rows, params


class Combination:
    def __init__(self, key):
        self.key = key  # ((column, value), ...) without the seed
        self.runs = []

    def value(self, column):
        return dict(self.key).get(column, "")

    def stats(self):
        n = len(self.runs)
        ok = sum(1 for r in self.runs if r.get("success") == "true")
        steps = [number(r.get("timing.mean_step_s")) * 1e3 for r in self.runs]
        steps = [s for s in steps if not math.isnan(s)]
        wall = sum(number(r.get("timing.total_s")) for r in self.runs)
        simulated = sum(number(r.get("physics.simulated_time")) for r in self.runs)
        worst = lambda col: max((number(r.get(col)) for r in self.runs), default=math.nan)
        return {
            "runs": n,
            "success": 100.0 * ok / n if n else math.nan,
            "step_ms": sum(steps) / len(steps) if steps else math.nan,
            "wall_per_sim_s": wall / simulated if simulated > 0 else math.nan,
            "volume_error": worst("physics.max_volume_error"),
            "penetration": worst("physics.max_penetration"),
        }


def combinations(rows, params):
    swept = [p for p in params if p != "seed"]
    combos = {}
    for r in rows:
        key = tuple((p, r.get(p, "")) for p in swept if r.get(p, "") != "")
        combos.setdefault(key, Combination(key)).runs.append(r)
    return list(combos.values()), swept


def label(combo, columns, keys=True):
    parts = []
    for c in columns:
        v = combo.value(c)
        if v:
            parts.append("%s=%s" % (c.split(".")[-1], v) if keys else v)
    return ", ".join(parts) if parts else "(all)"


def markdown(combos, method_cols, setting_cols):
    head = "| %s | runs | success | mean step [ms] | wall / simulated s | max volume error | max penetration |" % (
        " | ".join(c.split(".")[-1] for c in method_cols + setting_cols))
    lines = [head, "|" + "---|" * (len(method_cols) + len(setting_cols) + 6)]
    for c in combos:
        s = c.stats()
        cells = [c.value(k) or "–" for k in method_cols + setting_cols]
        ok = round(s["success"] * s["runs"] / 100)
        lines.append("| %s | %d | %d/%d | %.2f | %.2f | %.4f | %.2g |" % (
            " | ".join(cells), s["runs"], ok, s["runs"], s["step_ms"], s["wall_per_sim_s"], s["volume_error"],
            s["penetration"]))
    return "\n".join(lines)


def plot(combos, method_cols, setting_cols, title, out_png):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        sys.exit("plot_sweep.py needs matplotlib: apt-get install python3-matplotlib (then run it with /usr/bin/python3)")

    methods, settings = [], []
    for c in combos:
        m, s = label(c, method_cols, keys=False), label(c, setting_cols)
        if m not in methods:
            methods.append(m)
        if s not in settings:
            settings.append(s)
    colours = plt.get_cmap("tab10" if len(settings) <= 10 else "tab20")
    panels = [("success", "success rate [%]"), ("step_ms", "mean step time [ms]"),
              ("volume_error", "max volume error (relative)"), ("penetration", "max penetration")]
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.2))
    by_method = {m: [c for c in combos if label(c, method_cols, keys=False) == m] for m in methods}
    width = 0.8 / max(len(v) for v in by_method.values())
    for ax, (metric, ylabel) in zip(axes.flat, panels):
        labelled = set()
        for gi, m in enumerate(methods):
            start = gi - width * (len(by_method[m]) - 1) / 2
            for k, c in enumerate(by_method[m]):
                v = c.stats()[metric]
                si = settings.index(label(c, setting_cols))
                ax.bar(start + k * width, 0 if math.isnan(v) else v, width * 0.92, color=colours(si % colours.N),
                       label=None if si in labelled else settings[si])
                if metric == "success" and v == 0:  # a bar of height 0 would look like a missing one
                    ax.text(start + k * width, 1, "0", ha="center", va="bottom", fontsize=6)
                labelled.add(si)
        ax.set_xticks(range(len(methods)))
        ax.set_xticklabels([m.replace(", ", "\n") for m in methods], fontsize=8)
        ax.set_xlabel(" / ".join(c.split(".")[-1] for c in method_cols), fontsize=8)
        ax.set_ylabel(ylabel, fontsize=9)
        ax.tick_params(axis="y", labelsize=8)
        ax.grid(axis="y", color="#dddddd", linewidth=0.6)
        ax.set_axisbelow(True)
        if metric == "success":
            ax.set_ylim(0, 105)
    handles, labels = [], []
    for ax in axes.flat:
        for h, l in zip(*ax.get_legend_handles_labels()):
            if l not in labels:
                handles.append(h)
                labels.append(l)
    order = sorted(range(len(labels)), key=lambda i: settings.index(labels[i]))
    fig.legend([handles[i] for i in order], [labels[i] for i in order], loc="lower center",
               ncol=min(4, len(labels)), fontsize=8, frameon=False)
    fig.suptitle(title, fontsize=11)
    fig.tight_layout(rect=(0, 0.04 + 0.03 * math.ceil(len(labels) / 4), 1, 0.97))
    fig.savefig(out_png, dpi=80)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("results", help="results.csv written by softpath sweep")
    ap.add_argument("--out", help="PNG file, or a directory for results.png (default: beside results.csv)")
    ap.add_argument("--group-by", nargs="+", metavar="KEY",
                    help="swept keys that make a bar group (default: integrator and linear solver where swept)")
    ap.add_argument("--table", action="store_true", help="print a Markdown table of the combinations")
    args = ap.parse_args()

    rows, params = load(args.results)
    if not rows:
        sys.exit("%s: no runs" % args.results)
    combos, swept = combinations(rows, params)
    method_cols = args.group_by or [k for k in METHOD_KEYS if k in swept] or swept[:1]
    for k in method_cols:
        if k not in swept:
            sys.exit("--group-by %s: not a swept key (swept: %s)" % (k, ", ".join(swept)))
    setting_cols = [k for k in swept if k not in method_cols]

    out = args.out or os.path.dirname(os.path.abspath(args.results))
    if not out.endswith(".png"):
        os.makedirs(out, exist_ok=True)
        out = os.path.join(out, "results.png")
    name = rows[0].get("name", "")
    meta = os.path.join(os.path.dirname(os.path.abspath(args.results)), "sweep.json")
    if os.path.exists(meta):
        with open(meta) as f:
            name = json.load(f).get("name", name)
    plot(combos, method_cols, setting_cols, "softpath sweep %s: %d runs, %d combinations" % (name, len(rows), len(combos)),
         out)
    if args.table:
        print(markdown(combos, method_cols, setting_cols))
    print("wrote %s" % out, file=sys.stderr)


if __name__ == "__main__":
    main()
