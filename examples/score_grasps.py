#!/usr/bin/env python3
"""Score your own grasps, vectorised: sample three-contact grasps on a part's surface with NumPy and
score them all with one call to fingerforge.quality (the loop runs in C++, in parallel).

    python examples/score_grasps.py PART.stl [--grasps 100000] [--mu 0.6] [--seed 0]

Demo parts to try: `fingerforge parts --out parts` (docs/demo-parts.md).
"""
import argparse
import time

import numpy as np

import fingerforge as ff


def sample_grasps(part: ff.Part, count: int, rng: np.random.Generator):
    """Three contacts per grasp, uniformly by area on the part's triangles, normals inward."""
    v, f = part.vertices, part.faces  # read-only views of the part's own storage
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    cross = np.cross(b - a, c - a)
    area = np.linalg.norm(cross, axis=1)
    tri = rng.choice(len(f), size=(count, 3), p=area / area.sum())
    r1, r2 = rng.random((2, count, 3, 1))
    s = np.sqrt(r1)
    points = (1 - s) * a[tri] + s * (1 - r2) * b[tri] + s * r2 * c[tri]
    normals = -cross[tri] / area[tri][..., np.newaxis]  # inward
    return points, normals


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("part")
    ap.add_argument("--grasps", type=int, default=100_000)
    ap.add_argument("--mu", type=float, default=0.6)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()

    part = ff.load_part(args.part)
    points, normals = sample_grasps(part, args.grasps, np.random.default_rng(args.seed))
    t0 = time.perf_counter()
    q = ff.quality(points, normals, args.mu, bbox=part.extents[:2], d_f_max=80)
    seconds = time.perf_counter() - t0
    fc = q.force_closure
    print(f"{part}: {args.grasps} grasps scored in {seconds:.2f} s, {fc.sum()} in force closure")
    score = np.where(fc, q.q_fc + q.q_com + q.q_v, -np.inf)  # an equal-weights score of three measures
    for i in np.argsort(-score)[:5]:
        if not fc[i]:
            break
        print(f"  grasp {i}: Q_fc {q.q_fc[i]:.3f}  Q_com {q.q_com[i]:.3f}  Q_v {q.q_v[i]:.3f}  "
              f"contacts {np.round(points[i], 1).tolist()}")


if __name__ == "__main__":
    main()
