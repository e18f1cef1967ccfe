"""Calibration against synthetic measurements made by the model itself.

Known parameters are set, the model's own modes (frequency, family, symmetry, energy) become
the "measurements", and the fit starts from the example's values: it must come back to the
known values (noise-free: 1e-6 relative), stay within the reported uncertainty with 1 %
noise, and call a parameter the frequencies do not depend on not identifiable.
"""

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from herringbone.analysis.calibration import calibrate
from herringbone.analysis.measured import MeasuredModes, model_groups, pair_modes, parse_measured
from herringbone.analysis.modal import modal_analysis
from herringbone.analysis.parameters import with_values
from herringbone.cli import main
from herringbone.errors import ConfigError
from herringbone.model.assembly import build_model
from tests.conftest import variant

TRUE = {"sun.polar_inertia": 0.015, "planet.bearing.axial": 4e7}
BOUNDS = {"sun.polar_inertia": (0.001, 0.05), "planet.bearing.axial": (0.0, 2e8)}
MAX_HZ = 4000.0


def _synthetic(values, noise=0.0, seed=0, energy=True):
    gs = with_values(variant(), values)
    groups = model_groups(modal_analysis(build_model(gs)))
    sel = np.flatnonzero(groups.frequency_hz < MAX_HZ)
    f = groups.frequency_hz[sel]
    if noise:
        f = f * (1 + noise * np.random.default_rng(seed).standard_normal(f.size))
    return MeasuredModes(
        frequency_hz=f,
        family=tuple(groups.family[sel]),
        symmetry=tuple(groups.symmetry[sel]),
        energy={c: groups.energy[c][sel] for c in ("mesh", "support", "planet_bearing")}
        if energy else {},
        source="synthetic",
    ), groups.modes[sel] + 1


@pytest.fixture(scope="module")
def noise_free():
    measured, modes = _synthetic(TRUE)
    return calibrate(variant(), measured, BOUNDS), modes


def test_noise_free_recovers_the_parameters(noise_free):
    result, modes = noise_free
    for path, value in zip(result.paths, result.value, strict=True):
        assert value == pytest.approx(TRUE[path], rel=1e-6), path
    assert np.abs(result.residual_percent).max() < 1e-6
    assert result.identifiable.all() and result.rank == 2
    # Paired by what the modes are: every synthetic mode with its own source mode.
    assert list(result.paired_measured) == list(range(len(modes)))
    np.testing.assert_array_equal(result.paired_mode, modes)


def test_one_percent_noise_within_reported_uncertainty():
    measured, _ = _synthetic(TRUE, noise=0.01, seed=3)
    result = calibrate(variant(), measured, BOUNDS, uncertainty_percent=1.0)
    for j, path in enumerate(result.paths):
        err = abs(result.value[j] - TRUE[path])
        # Three standard uncertainties: a 0.3 % chance per parameter of a false failure.
        assert err <= 3 * result.uncertainty[j], (path, err, result.uncertainty[j])
        assert result.uncertainty[j] < 0.2 * TRUE[path]  # and the uncertainty is informative


def test_parameter_without_influence_is_not_identifiable():
    """Only symmetric translational-tilting modes measured: they move the central members
    in x, y and tilt only, so an axial support stores no energy in them."""
    measured, _ = _synthetic(TRUE)
    keep = [i for i, f in enumerate(measured.family) if f == "translational-tilting"
            and measured.symmetry[i] == "symmetric"]
    only_tt = MeasuredModes(
        frequency_hz=measured.frequency_hz[keep],
        family=tuple(measured.family[i] for i in keep),
        symmetry=tuple(measured.symmetry[i] for i in keep),
        energy={c: v[keep] for c, v in measured.energy.items()},
        source="synthetic",
    )
    bounds = {"sun.support.radial": (5e7, 2e8), "ring.support.axial": (1e8, 2e9)}
    result = calibrate(variant(), only_tt, bounds)
    flags = dict(zip(result.paths, result.identifiable, strict=True))
    assert flags == {"sun.support.radial": True, "ring.support.axial": False}
    assert result.value[0] == pytest.approx(1e8, rel=1e-6)  # the radial support is recovered
    assert np.isinf(result.uncertainty[1])


def test_pairing_ignores_order_and_needs_the_signature():
    measured, modes = _synthetic(TRUE)
    order = np.random.default_rng(1).permutation(len(measured))
    shuffled = MeasuredModes(
        frequency_hz=measured.frequency_hz[order],
        family=tuple(measured.family[i] for i in order),
        symmetry=tuple(measured.symmetry[i] for i in order),
        energy={c: v[order] for c, v in measured.energy.items()},
        source="shuffled",
    )
    modal = modal_analysis(build_model(with_values(variant(), TRUE)))
    pairs, groups, _ = pair_modes(shuffled, modal)
    assert {k: int(groups.modes[g]) + 1 for k, g in pairs.items()} == {
        k: int(modes[order[k]]) for k in range(len(order))}
    # A measured mode whose energy signature no model mode has stays unpaired.
    odd = parse_measured("frequency_hz,family,U_mesh,U_sup,U_pb\n1900,in-phase,0.93,0,0.07\n")
    assert pair_modes(odd, modal)[0] == {}


def test_measured_csv_errors_name_the_column():
    with pytest.raises(ConfigError, match="frequency_hz"):
        parse_measured("f,family\n1000,planet\n")
    with pytest.raises(ConfigError, match="family"):
        parse_measured("frequency_hz,family\n1000,wobbly\n")
    with pytest.raises(ConfigError, match="U_mesh"):
        parse_measured("frequency_hz,U_mesh\n1000,1.5\n")
    with pytest.raises(ConfigError, match="unknown column"):
        parse_measured("frequency_hz,colour\n1000,red\n")


def test_cli_json_interface(tmp_path, capsys):
    measured, modes = _synthetic(TRUE, energy=False)
    csv = tmp_path / "measured.csv"
    rows = zip(measured.frequency_hz, measured.family, strict=True)
    csv.write_text("frequency_hz,family\n" + "".join(f"{float(f)!r},{fam}\n" for f, fam in rows))
    out = tmp_path / "calibrated.toml"
    code = main(["calibrate", "example:sondkar2012", "--measured", str(csv),
                 "--vary", "sun.polar_inertia=0.001:0.05",
                 "--vary", "planet.bearing.axial=0 N/um:200 N/um",
                 "--format", "json", "--write-config", str(out)])
    assert code == 0
    data = json.loads(capsys.readouterr().out)
    assert set(data) >= {"parameters", "residual_percent", "identifiable", "paired"}
    assert data["parameters"]["planet.bearing.axial"] == pytest.approx(4e7, rel=1e-6)
    assert len(data["residual_percent"]) == len(measured)
    assert all(data["identifiable"].values())
    assert {int(k): v for k, v in data["paired"].items()} == {
        i + 1: int(m) for i, m in enumerate(modes)}  # 1-based measured rows
    # The written config loads and reproduces the calibrated values.
    from herringbone.config.io import load_gear_set

    gs = load_gear_set(out)
    assert gs.sun.polar_inertia == pytest.approx(data["parameters"]["sun.polar_inertia"])


@pytest.mark.parametrize("vary, message", [
    ("sun.polar_inertia", "PATH=LOW:HIGH"),
    ("sun.polar_inertia=0.05:0.001", "LOW must be below HIGH"),
    ("sun.nothing=1:2", "no such gear-set field"),
    ("sun.support.axial=-1 N/um:2 N/um", "--vary"),
])
def test_cli_bad_vary_is_one_line(tmp_path, capsys, vary, message):
    csv = tmp_path / "m.csv"
    csv.write_text("frequency_hz\n1000\n")
    code = main(["calibrate", "example:sondkar2012", "--measured", str(csv), "--vary", vary])
    err = capsys.readouterr().err
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1


@settings(max_examples=60, deadline=None)
@given(
    header=st.lists(st.sampled_from(["frequency_hz", "family", "symmetry", "U_mesh", "U_pb",
                                     "shape:sun.M.x", "colour", ""]), min_size=1, max_size=4),
    cells=st.lists(st.lists(st.one_of(st.floats(allow_nan=True), st.text(max_size=6),
                                      st.sampled_from(["planet", "in-phase", "symmetric"])),
                            min_size=0, max_size=5), min_size=0, max_size=3),
)
def test_generated_measured_files_parse_or_fail_with_one_line(header, cells):
    text = ",".join(header) + "\n" + "".join(
        ",".join(str(c).replace(",", ";").replace("\n", " ") for c in row) + "\n"
        for row in cells)
    try:
        measured = parse_measured(text, "gen.csv")
    except ConfigError as exc:
        assert "\n" not in str(exc)
    else:
        assert len(measured) >= 1 and np.all(measured.frequency_hz > 0)
