"""The halo a decomposition would give each rank: the distinct rows of other ranks that a rank's
rows list as neighbours (docs/parallel.md, "Halo fraction"), for three cuts of the same
particles into R parts of nearly equal weight (list entries + 1 per row):

- id ranges: contiguous global ids, the cut `sph` makes today (its own figures are in
  `summary.json`, `mpi.halo_rows_per_rank`, with the pass's measured weights);
- Morton: contiguous ranges of the rows sorted by their Morton (Z-order) key, 10 bits per axis;
- RCB: recursive coordinate bisection, each part cut across its longest extent.

The neighbour lists are rebuilt here by brute force with sph's pair rule (`|x_ij| < R_i` or
`|x_ij| < R_j`, `R = support h + skin`), from a run's `particles.csv`. Usage:

    python studies/halo_fraction.py RUN/particles.csv SUPPORT SKIN_M

with SUPPORT the list support (2 for constant h, 2.2 with the Benz h's headroom) and SKIN_M the
skin in metres (`neighbour_skin * 2 * min h0`). Needs numpy.
"""

import sys

import numpy as np


def neighbours(x, h, support, skin):
    """Every row's neighbours by sph's pair rule (rows of 1000 at a time)."""
    n, reach = len(x), support * h + skin
    rows = []
    for a in range(0, n, 1000):
        b = min(n, a + 1000)
        d2 = ((x[a:b, None, :] - x[None, :, :]) ** 2).sum(-1)
        m = (d2 < reach[a:b, None] ** 2) | (d2 < reach[None, :] ** 2)
        for k in range(b - a):
            m[k, a + k] = False
        rows += [np.nonzero(m[k])[0] for k in range(b - a)]
    return rows


def halos(nbrs, owner, parts):
    """The distinct rows of other parts that each part's rows list."""
    out = []
    for r in range(parts):
        seen = set()
        for i in np.nonzero(owner == r)[0]:
            seen.update(nbrs[i][owner[nbrs[i]] != r].tolist())
        out.append(len(seen))
    return out


def morton(x):
    """Z-order keys of the positions, 10 bits per axis."""
    lo, hi = x.min(0), x.max(0)
    q = ((x - lo) / (hi - lo).max() * 1023).astype(np.int64)
    key = np.zeros(len(x), np.int64)
    for bit in range(10):
        for ax in range(3):
            key |= ((q[:, ax] >> bit) & 1) << (3 * bit + ax)
    return key


def cut(order, w, parts):
    """Owner of each row: `order` cut into `parts` ranges of nearly equal weight."""
    c = np.cumsum(w[order])
    owner = np.empty(len(order), int)
    owner[order] = np.minimum((c / c[-1] * parts - 1e-9).astype(int), parts - 1)
    return owner


def rcb(x, w, idx, parts):
    """Recursive coordinate bisection of the rows `idx` into `parts` index sets."""
    if parts == 1:
        return [idx]
    axis = np.argmax(x[idx].max(0) - x[idx].min(0))
    o = idx[np.argsort(x[idx, axis], kind="stable")]
    c = np.cumsum(w[o])
    k = np.searchsorted(c, c[-1] * (parts // 2) / parts)
    return rcb(x, w, o[:k], parts // 2) + rcb(x, w, o[k:], parts - parts // 2)


def main():
    d = np.genfromtxt(sys.argv[1], delimiter=",", names=True)
    x = np.stack([d["x_m"], d["y_m"], d["z_m"]], 1)
    nbrs = neighbours(x, d["smoothing_length_m"], float(sys.argv[2]), float(sys.argv[3]))
    n, w = len(x), np.array([len(v) for v in nbrs]) + 1.0
    print("| ranks | cut | rows per rank | halo rows per rank | halo / rows |")
    print("|---|---|---|---|---|")
    for parts in [2, 3, 4]:
        by_rcb = np.empty(n, int)
        for r, p in enumerate(rcb(x, w, np.arange(n), parts)):
            by_rcb[p] = r
        cuts = [
            ("id ranges", cut(np.arange(n), w, parts)),
            ("Morton", cut(np.argsort(morton(x), kind="stable"), w, parts)),
            ("RCB", by_rcb),
        ]
        for name, owner in cuts:
            hs = halos(nbrs, owner, parts)
            rows = [int((owner == r).sum()) for r in range(parts)]
            frac = ", ".join(f"{a / b:.3f}" for a, b in zip(hs, rows))
            print(f"| {parts} | {name} | {rows} | {hs} | {frac} |")


if __name__ == "__main__":
    main()
