"""The vectorised family / symmetry vote of the Campbell branch labels equals a plain loop."""

import numpy as np

from herringbone.analysis.campbell import _largest_share


def _loop(names, weight):
    out = []
    for k in range(weight.shape[1]):
        shares = {}
        for j, name in enumerate(names):
            shares[name] = shares.get(name, 0.0) + weight[j, k]
        out.append(max(shares, key=shares.get))  # ties: the name met first
    return out


def test_largest_share_equals_the_loop_ties_included():
    rng = np.random.default_rng(7)
    for case in range(200):
        m = int(rng.integers(1, 12))
        names = np.array(rng.choice(["sun", "planet", "ring", "carrier"], m))
        shape = (m, int(rng.integers(1, 8)))
        # small integer weights make exact ties common
        weight = rng.integers(0, 3, shape).astype(float) if case % 2 else rng.random(shape)
        assert _largest_share(names, weight) == _loop(names, weight)
