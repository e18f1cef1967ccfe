"""Study definition and case expansion: grids, zipped axes, ranges, seeded samples, errors."""

from __future__ import annotations

import math

import numpy as np
import pytest

from herringbone.config.io import read_source
from herringbone.errors import ConfigError
from herringbone.study.cases import apply_overrides, case_gear_set, expand_cases
from herringbone.study.schema import check_path, load_study, study_example_names

BASE = {"name": "t", "base": "example:sondkar2012", "analyses": {"modes": {}},
        "metrics": [{"kind": "lowest_natural_frequency"}]}


def study(parameters, **extra):
    return load_study({**BASE, "parameters": parameters, **extra})


def test_grid_is_a_product_in_definition_order():
    s = study([
        {"path": "excitation.stagger", "values": ["0 deg", "90 deg", "180 deg"]},
        {"path": "sun.support.radial", "start": "50 N/um", "stop": "150 N/um", "count": 2},
    ])
    cases = expand_cases(s)
    assert len(cases) == 6
    assert [c.coords["excitation.stagger"] for c in cases] == [0, 0, 90, 90, 180, 180]
    assert [c.coords["sun.support.radial"] for c in cases[:2]] == pytest.approx([50, 150])
    gs = case_gear_set(s.base_data(), cases[3])
    assert gs.excitation.stagger == pytest.approx(math.pi / 2)
    assert gs.sun.support.radial == pytest.approx(150e6)  # SI from the range (N/m)


def test_zipped_axis_sets_several_paths_together():
    s = study([{"name": "phasing", "paths": ["sun.teeth", "ring.teeth"],
                "values": [[47, 125], [48, 124], [46, 126]], "labels": ["SP", "IP", "CP"]}])
    cases = expand_cases(s)
    assert [c.coords["phasing"] for c in cases] == ["SP", "IP", "CP"]
    gs = case_gear_set(s.base_data(), cases[2])
    assert (gs.sun.teeth, gs.ring.teeth, gs.planet.teeth) == (46, 126, 39)


def test_integer_range_stays_integer_and_list_items_are_addressable():
    s = study([{"path": "planets.count", "start": 3, "stop": 5, "count": 3}])
    assert [c.overrides["planets.count"] for c in expand_cases(s)] == [3, 4, 5]
    base, _ = read_source("example:sondkar2012")
    data = apply_overrides(base, {"excitation.sun_planet.transmission_error.1.amplitude": 1e-7})
    te = data["excitation"]["sun_planet"]["transmission_error"]
    assert te[1]["amplitude"] == 1e-7 and te[1]["harmonic"] == 2
    assert te[0] == base["excitation"]["sun_planet"]["transmission_error"][0]
    assert base["excitation"]["sun_planet"]["transmission_error"][1]["amplitude"] == "0.088 um"


def test_random_samples_are_seeded_and_follow_the_distribution():
    params = [
        {"path": "meshes.sun_planet_stiffness", "distribution": "normal", "std": "20 N/um"},
        {"path": "sun.support.tilting", "distribution": "uniform", "tolerance": "1e6 N*m/rad"},
    ]
    a = expand_cases(study(params, samples=400, seed=3))
    b = expand_cases(study(params, samples=400, seed=3))
    c = expand_cases(study(params, samples=400, seed=4))
    k = np.array([x.overrides["meshes.sun_planet_stiffness"] for x in a])
    t = np.array([x.overrides["sun.support.tilting"] for x in a])
    assert [x.overrides for x in a] == [x.overrides for x in b]
    assert [x.overrides for x in a] != [x.overrides for x in c]
    # mean 564.75 N/um from the base set; 400 samples: standard error of the mean 1 N/um
    assert abs(k.mean() - 564.75e6) < 4 * 20e6 / np.sqrt(400)
    assert k.std() == pytest.approx(20e6, rel=0.15)
    assert t.min() >= 4e6 and t.max() <= 6e6  # base 5e6 +- 1e6
    assert a[0].coords["meshes.sun_planet_stiffness"] == pytest.approx(k[0] / 1e6)  # N/um


@pytest.mark.parametrize(
    ("path", "needle"),
    [
        ("teeth.sun", "no field 'sun' in teeth"),
        ("excitation.stager", "did you mean stagger"),
        ("sun.support", "is a table"),
        ("excitation.load_cases.first.torque", "index it by number"),
    ],
)
def test_bad_paths_fail_at_load_with_one_line(path, needle):
    with pytest.raises(ConfigError, match=needle):
        check_path(path)
    with pytest.raises(ConfigError, match=r"parameters\[0\]\.path"):
        study([{"path": path, "values": [1]}])


def test_definition_errors_are_one_line():
    with pytest.raises(ConfigError, match="needs the campbell analysis"):
        load_study({**BASE, "parameters": [{"path": "planets.count", "values": [4]}],
                    "metrics": [{"kind": "gyroscopic_change"}]})
    with pytest.raises(ConfigError, match="samples"):
        study([{"path": "sun.mass", "distribution": "normal", "std": 0.1}])
    with pytest.raises(ConfigError, match="exactly one of values"):
        study([{"path": "sun.mass", "values": [1], "start": 1}])
    with pytest.raises(ConfigError, match="one per path"):
        study([{"paths": ["sun.teeth", "ring.teeth"], "values": [[47]]}])


def test_relative_base_is_resolved_from_the_study_folder(tmp_path):
    (tmp_path / "sets").mkdir()
    (tmp_path / "sets" / "mine.toml").write_text('extends = "example:sondkar2012"\nname = "mine"\n')
    (tmp_path / "s.toml").write_text(
        'name = "s"\nbase = "sets/mine.toml"\n[[parameters]]\npath = "planets.count"\n'
        'values = [4]\n[analyses.modes]\n[[metrics]]\nkind = "lowest_natural_frequency"\n'
    )
    s = load_study(tmp_path / "s.toml")
    assert s.base_data()["name"] == "mine"


def test_bundled_example_study():
    assert "stagger_phasing" in study_example_names()
    cases = expand_cases(load_study("example:stagger_phasing"))
    assert len(cases) == 9
    assert {c.coords["phasing"] for c in cases} == {"SP", "IP", "CP"}


@pytest.mark.parametrize("field, value", [("samples", True), ("samples", "10"),
                                          ("seed", True), ("seed", 2.0), ("seed", -1)])
def test_sample_count_and_seed_are_integers_not_booleans_strings_or_negative(field, value):
    params = [{"path": "sun.mass", "distribution": "uniform", "low": 2.0, "high": 3.0}]
    extra = {"samples": 4, field: value}
    with pytest.raises(ConfigError, match=field):
        study(params, **extra)
