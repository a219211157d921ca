"""Extract the printed episodes of the authors' mountain-car notebook into a CSV (the printout check's
reference data).

    python scripts/notebook_printout.py NOTEBOOK OUT.csv

NOTEBOOK is ``AC_Continuous_Mountaincar.ipynb`` of github.com/baicenxiao/Shaping-Advice (commit
a5de626 was read). Its first cell prints one line per episode, "Episode: k, Steps in episode: s,
Cumulative reward: r", for 10 runs of 250 episodes, look-back advice; the runs follow one another,
so the run is the count of episode-0 lines so far. An episode reached the goal iff its return is
positive (the goal pays 100; the action cost of 999 steps is at most 99.9).
"""

from __future__ import annotations

import argparse
import json
import re
from pathlib import Path

import pandas as pd

LINE = re.compile(r"Episode: (\d+), Steps in episode: (\d+), Cumulative reward: (\S+)")


def episodes(notebook: Path) -> pd.DataFrame:
    """One row per printed episode: run, episode, length, env_return, reached_goal."""
    cell = json.loads(notebook.read_text())["cells"][0]
    text = "".join("".join(out.get("text", "")) for out in cell.get("outputs", []))
    rows, run = [], -1
    for match in LINE.finditer(text):
        episode, steps, ret = int(match[1]), int(match[2]), float(match[3])
        run += episode == 0
        rows.append({"run": run, "episode": episode, "length": steps, "env_return": ret, "reached_goal": ret > 0})
    return pd.DataFrame(rows)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("notebook", type=Path)
    parser.add_argument("out", type=Path)
    args = parser.parse_args()
    table = episodes(args.notebook)
    table.to_csv(args.out, index=False)
    print(f"{args.out}: {table.run.nunique()} runs, {len(table)} episodes")


if __name__ == "__main__":
    main()
