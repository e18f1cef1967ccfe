"""A sun and a ring that both float radially make a mechanism (they translate together while
the planets turn on their pins, straining no mesh): load sharing refuses it in one line naming
the missing radial support, not the fixed member's torsional support, which is there."""

from __future__ import annotations

import numpy as np
import pytest

from herringbone.analysis.load_sharing import load_sharing
from herringbone.analysis.ntv.operator import rigid_modes
from herringbone.cli import main
from herringbone.config.io import load_gear_set
from herringbone.model.assembly import build_model


def _config(tmp_path, supports: str):
    path = tmp_path / "float.toml"
    path.write_text('extends = "example:sondkar2012_errors"\n' + supports)
    return path


def test_sun_and_ring_both_floating_name_the_radial_support(tmp_path, capsys):
    path = _config(tmp_path, "[sun.support]\nradial = 0\n[ring.support]\nradial = 0\n")
    gear_set = load_gear_set(str(path))
    assert gear_set.carrier.support.torsional > 0
    assert rigid_modes(build_model(gear_set)).shape[1] == 3  # the train's turn + 2 in-plane
    assert main(["load-sharing", str(path), "--torque", "1000"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("error: ring.support.radial: the gear train cannot carry torque")
    assert "carrier" not in err[-1]


@pytest.mark.parametrize("member", ["sun", "ring"])
def test_either_one_floating_alone_carries_the_torque(tmp_path, member):
    path = _config(tmp_path, f"[{member}.support]\nradial = 0\n")
    ds = load_sharing(load_gear_set(str(path)), [1000.0]).dataset
    assert np.isfinite(ds["k_gamma"].values).all() and ds["k_gamma"].values[0] > 1.0
