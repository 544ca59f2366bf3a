#!/usr/bin/python3
"""Objects per real one against answers a day, with and without looking again (issue 27, item 7).

Reads the live.csv of `semap-eval live --refine on` runs made with --answers-per-day N and
--look-again 0 or B, and draws the worst and the mean seed of each. Needs Debian's
python3-matplotlib (not installed by scripts/setup: only the docs' figure uses it).

  eval/plots/objects_per_real_by_answers.py --out docs/objects_per_real_by_answers.png \\
      --run 0:0:DIR --run 1:0:DIR ... --run 0:0.5:DIR ...   (ANSWERS:LOOK_BUDGET:DIR)
"""

import argparse
import csv
import os
import sys


def seeds_of(directory):
    with open(os.path.join(directory, "live.csv"), newline="") as f:
        return [float(row["learned_per_distinct"]) for row in csv.DictReader(f)]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--run", action="append", required=True, help="ANSWERS:LOOK_BUDGET:DIR")
    parser.add_argument("--out", required=True, help="the PNG to write")
    args = parser.parse_args()
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        sys.exit("needs python3-matplotlib (apt install python3-matplotlib)")
    lines = {}  # look budget -> [(answers, worst, mean)]
    for run in args.run:
        answers, budget, directory = run.split(":", 2)
        values = seeds_of(directory)
        lines.setdefault(float(budget), []).append((int(answers), max(values), sum(values) / len(values)))
    fig, ax = plt.subplots(figsize=(6, 4))
    for budget, points in sorted(lines.items()):
        points.sort()
        label = "no looks" if budget == 0 else f"looking again ({budget:g} of the tour)"
        x = [p[0] for p in points]
        line, = ax.plot(x, [p[2] for p in points], marker="o", label=f"{label}: mean")
        ax.plot(x, [p[1] for p in points], marker="v", linestyle="--", color=line.get_color(),
                label=f"{label}: worst seed")
    ax.axhline(1.2, color="grey", linewidth=0.8)
    ax.text(0, 1.25, "the bar with 3 answers a day: 1.2", fontsize=8, color="grey")
    ax.set_xlabel("answers a day (a simulated user, from the truth)")
    ax.set_ylabel("live objects per real one")
    ax.set_ylim(bottom=0)
    ax.set_title("The house, 5 seeds of 8 days, the laser alone, refinement on")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)


if __name__ == "__main__":
    main()
