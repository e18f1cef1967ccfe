"""Campbell branches name their rest mode (the modes table's 1-based number) one to one."""

from __future__ import annotations

import numpy as np
import pytest

import herringbone as hb
from herringbone.analysis.campbell import campbell
from herringbone.analysis.modal import modal_analysis


@pytest.mark.parametrize(("planets", "sun", "planet"), [(4, 47, 39), (3, 49, 38)])
def test_each_branch_names_its_own_rest_mode(tmp_path, planets, sun, planet):
    """Degenerate pairs (the translational-tilting modes) are two branches and two modes: the
    argmax labelling named the first member twice and the second never."""
    path = tmp_path / "mine.toml"
    path.write_text(f'extends = "example:sondkar2012"\nname = "mine"\n[planets]\n'
                    f'count = {planets}\n[sun]\nteeth = {sun}\n[planet]\nteeth = {planet}\n')
    gear_set = hb.load_gear_set(path)
    model = hb.build_model(gear_set)
    modes = modal_analysis(model)
    result = campbell(model, [0.0, 500.0], max_frequency_hz=3000.0, modal=modes)
    rest = result.dataset["rest_mode"].values
    assert len(set(rest.tolist())) == rest.size
    f_rest = modes.dataset["frequency_hz"].values[rest - 1]  # 1-based, as in the modes table
    np.testing.assert_allclose(result.dataset["frequency_hz"].values[0], f_rest, rtol=1e-6)
    pairs = modes.dataset["multiplicity"].values[rest - 1] == 2
    assert pairs.sum() >= 4  # the test covers degenerate pairs
