"""The calibration report: identifiability threshold, units of the printed values, column
names, and the --vary errors (review findings on ``herringbone calibrate``)."""

import numpy as np
import pytest

from herringbone.analysis.calibration import MAX_RELATIVE_UNCERTAINTY, identifiability
from herringbone.cli import main
from herringbone.cli.calibrate import display_unit
from tests.fidelity.test_calibration import TRUE, _synthetic


def _two_parameters(sigma_percent, value, threshold=MAX_RELATIVE_UNCERTAINTY):
    """Diagonal sensitivities: u(p_j) = sigma / J_jj * span_j, known in closed form."""
    jac = np.array([[2.0, 0.0], [0.0, 0.5], [0.0, 0.0]])
    span = np.array([1.0, 10.0])
    ident = identifiability(jac, np.zeros(3), span, sigma_percent, value=value,
                            max_relative_uncertainty=threshold)
    expected = sigma_percent / 100 / np.diag(jac[:2]) * span
    np.testing.assert_allclose(ident["uncertainty"], expected, rtol=1e-12)
    return ident


def test_a_large_relative_uncertainty_is_not_identifiable():
    # sigma 32 %: u = 0.16 on 0.25 (64 %) and u = 6.4 on 40 (16 %); both within the bounds
    # and of full rank, so only the relative threshold (25 %) tells them apart.
    ident = _two_parameters(32.0, np.array([0.25, 40.0]))
    np.testing.assert_allclose(ident["relative_uncertainty"], [0.64, 0.16], rtol=1e-12)
    assert ident["rank"] == 2
    assert ident["identifiable"].tolist() == [False, True]
    # The threshold is the caller's: at 70 % both pass.
    assert _two_parameters(32.0, np.array([0.25, 40.0]), 0.7)["identifiable"].all()


def test_relative_uncertainty_of_a_zero_value_uses_the_bound_range():
    ident = _two_parameters(10.0, np.array([0.0, 40.0]))  # u = 0.05 on a range of 1
    assert ident["relative_uncertainty"][0] == pytest.approx(0.05, rel=1e-12)
    assert ident["identifiable"].tolist() == [True, True]


def test_without_an_uncertainty_the_rank_decides():
    jac = np.array([[1.0, 0.0], [0.0, 0.0]])  # second parameter in the null space
    ident = identifiability(jac, np.zeros(2), np.ones(2), None, value=np.ones(2))
    assert ident["identifiable"].tolist() == [True, False]


@pytest.mark.parametrize("parts, si, expected", [
    (["0 N/um", "200 N/um"], (0.0, 2e8), ("N/um", 1e6)),
    (["0.001", "0.05"], (0.001, 0.05), ("SI", 1.0)),
    (["15 mm", "0.04"], (0.015, 0.04), ("mm", 1e-3)),
    (["1e6 N*m/rad", "1e7 N*m/rad"], (1e6, 1e7), ("N*m/rad", 1.0)),
])
def test_display_unit_is_the_unit_of_the_bound(parts, si, expected):
    unit, per = display_unit(parts, si)
    assert unit == expected[0] and per == pytest.approx(expected[1], rel=1e-12)


def test_table_prints_in_the_bound_unit_with_named_columns(tmp_path, capsys):
    measured, _ = _synthetic(TRUE, energy=False)
    csv = tmp_path / "measured.csv"
    rows = zip(measured.frequency_hz, measured.family, strict=True)
    csv.write_text("frequency_hz,family\n" + "".join(f"{float(f)!r},{fam}\n" for f, fam in rows))
    code = main(["calibrate", "example:sondkar2012", "--measured", str(csv),
                 "--vary", "sun.polar_inertia=0.001:0.05",
                 "--vary", "planet.bearing.axial=0 N/um:200 N/um"])
    assert code == 0
    lines = capsys.readouterr().out.splitlines()
    row = next(line.split() for line in lines if line.startswith("planet.bearing.axial"))
    # parameter, unit, start, calibrated, +-, +- %, low, high: 40 N/um, not 4e+07 N/m.
    assert row[1] == "N/um"
    assert float(row[2]) == pytest.approx(100.0, rel=1e-4)  # the example's 100 N/um
    assert float(row[3]) == pytest.approx(TRUE["planet.bearing.axial"] / 1e6, rel=1e-4)
    assert float(row[6]) == 0.0 and float(row[7]) == pytest.approx(200.0)
    inertia = next(line.split() for line in lines if line.startswith("sun.polar_inertia"))
    assert inertia[1] == "SI" and float(inertia[3]) == pytest.approx(0.015, rel=1e-4)
    header = next(line for line in lines if "model Hz" in line)
    assert "measured Hz" in header and "f meas" not in header
    assert "identifiable" in "\n".join(lines) and "25 % of the value" in "\n".join(lines)


@pytest.mark.parametrize("vary", ["=1:2", " =1:2", "=0.001:0.05"])
def test_vary_with_an_empty_path_names_the_flag(tmp_path, capsys, vary):
    csv = tmp_path / "m.csv"
    csv.write_text("frequency_hz\n1000\n")
    code = main(["calibrate", "example:sondkar2012", "--measured", str(csv), "--vary", vary])
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert "--vary" in err and "path before '=' is empty" in err


def _groups(energy_rows, freqs):
    from herringbone.analysis.measured import ModelGroups

    n = len(freqs)
    cats = ("mesh", "support", "planet_bearing", "connecting")
    return ModelGroups(np.arange(n), tuple(np.array([k]) for k in range(n)), np.array(freqs),
                       np.array(["rotational-axial"] * n), np.array(["antisymmetric"] * n),
                       {c: np.array([row[j] for row in energy_rows]) for j, c in
                        enumerate(cats)}, np.arange(n))


def test_shares_summing_to_one_compare_without_the_connecting_structure():
    """Table 2.4's shares are of U = U_sup + U_mesh + U_pb (Sondkar Eq. 2.37): a model mode
    with 57 % connecting-structure energy and mesh : bearing = 0.40 : 0.03 has the signature
    0.93 / 0.00 / 0.07 of the three."""
    from herringbone.analysis.measured import pair_modes, parse_measured

    groups = _groups([(0.40, 0.0, 0.03, 0.57)], [1850.0])
    table = parse_measured("frequency_hz,family,U_mesh,U_sup,U_pb\n1902,in-phase,0.93,0,0.07\n")
    assert pair_modes(table, None, groups)[0] == {0: 0}
    # The same mode against shares that do not sum to 1 (fractions of the whole energy):
    # compared as they are, so 0.93 of the whole is not 0.40.
    partial = parse_measured("frequency_hz,family,U_mesh\n1902,in-phase,0.93\n")
    assert pair_modes(partial, None, groups)[0] == {}
    assert pair_modes(parse_measured("frequency_hz,U_mesh\n1902,0.45\n"), None, groups)[0] \
        == {0: 0}
    # Renormalised, the split still has to match: 0.20 : 0.23 is 0.47 / 0.53.
    other = _groups([(0.20, 0.0, 0.23, 0.57)], [1850.0])
    assert pair_modes(table, None, other)[0] == {}
