#!/usr/bin/env python3
"""Design one fingertip for every STL file in a folder, and plot FS against d_f when matplotlib is
installed.

    python examples/design_folder.py FOLDER [--out OUT] [--mass 100] [--d-f 5,11,17,25] [--method paper]

The job is a dict with the job file's keys (docs/job-file.md); fingerforge reads it with the
same reader as a job file. Demo parts: `fingerforge parts --out parts` (docs/demo-parts.md).
"""
import argparse
import sys
from pathlib import Path

import numpy as np

import fingerforge as ff


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder", type=Path)
    ap.add_argument("--out", type=Path, default=Path("out"))
    ap.add_argument("--mass", type=float, default=100.0, help="every part's mass (g)")
    ap.add_argument("--d-f", default="5,11,17,25", help="the tip spacings to try (mm)")
    ap.add_argument("--method", default="physical", choices=["physical", "paper"])
    args = ap.parse_args()

    files = sorted(args.folder.glob("*.stl"))
    if not files:
        print(f"{args.folder}: no .stl files", file=sys.stderr)
        return 2
    job = ff.Job({
        "method": args.method,
        "finger": {"d_f": [float(x) for x in args.d_f.split(",")]},
        "parts": [{"name": f.stem, "file": str(f.resolve()), "mass": args.mass} for f in files],
    })
    print(job.estimate()["text"])

    def progress(stage: str, done: int, total: int) -> None:
        print(f"\r{stage}: {done}/{total}", end="", file=sys.stderr, flush=True)

    result = ff.design(job, out=args.out, progress=progress)
    print(file=sys.stderr)
    print(result.summary(), end="")

    d = result.designs
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("(matplotlib is not installed: no plot)")
        return 0 if result.chosen else 3
    fig, ax = plt.subplots(figsize=(5, 3.2))
    ok = d["feasible_for_set"]
    ax.plot(d["d_f"][ok], d["fs"][ok], "o-", label="feasible for every part")
    ax.plot(d["d_f"][~ok], np.zeros((~ok).sum()), "x", color="grey", label="not feasible")
    if result.chosen:
        ax.plot([result.chosen["d_f"]], [result.chosen["fs"]], "*", ms=14, color="C3", label="chosen")
    ax.set_xlabel("d_f (mm)")
    ax.set_ylabel("FS (mean best Q_net)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out / "fs.png", dpi=120)
    print(f"plot: {args.out / 'fs.png'}")
    return 0 if result.chosen else 3


if __name__ == "__main__":
    sys.exit(main())
