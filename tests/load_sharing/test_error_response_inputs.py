"""Bad inputs of error-response that used to run (or hang) instead of stopping in one line."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from herringbone.analysis.error_response import _stiffness_kappa, error_response
from herringbone.errors import ConfigError
from herringbone.model.assembly import build_model
from tests.conftest import variant

KBAR_SP = 564.75  # N/um, the bundled set's sun-planet mean stiffness


def _with_stiffness(amplitude_n_per_um: float, harmonic: int = 1):
    return variant({
        "excitation": {"load_cases": [], "sun_planet": {"stiffness": [
            {"harmonic": harmonic, "amplitude": f"{amplitude_n_per_um!r} N/um", "phase": 0.3}]}},
        "errors": {"planets": [{"planet": 1, "runout": "20 um"}]},
    })


@settings(max_examples=8, deadline=None)
@given(ratio=st.floats(1.0, 5.0), harmonic=st.integers(1, 3))
def test_a_stiffness_harmonic_above_the_mean_is_refused(ratio, harmonic):
    """k(t) = kbar + khat cos(...) < 0 somewhere: the contact force k(t) max(p, 0) would be
    negative (and the ntv solve ran for minutes); one line naming the stiffness table."""
    model = build_model(_with_stiffness(ratio * KBAR_SP * 1.001, harmonic))  # grid: 5e-6
    with pytest.raises(ConfigError) as err:
        _stiffness_kappa(model, None, 667.0)
    assert err.value.field == "excitation.sun_planet.stiffness"
    assert "must stay > 0" in str(err.value)


def test_a_stiffness_harmonic_below_the_mean_is_kept():
    kappa = _stiffness_kappa(build_model(_with_stiffness(0.95 * KBAR_SP)), None, 667.0)
    assert set(kappa) == {1, -1}


@pytest.mark.parametrize("mesh_model", ["ltv", "ntv"])
def test_error_response_refuses_a_negative_stiffness(mesh_model):
    with pytest.raises(ConfigError, match="excitation.sun_planet.stiffness"):
        error_response(_with_stiffness(2 * KBAR_SP), [1000.0], mesh_model=mesh_model,
                       torque=667.0)


@pytest.mark.parametrize("torque", ["0", "-667", "-2 kN*m"])
def test_a_non_positive_torque_names_the_flag(torque, capsys):
    from herringbone.cli import main

    assert main(["error-response", "example:sondkar2012_runout", "--mesh-model", "ntv",
                 "--torque", torque]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("error: --torque:") and "> 0" in err[-1]


def test_a_numpy_integer_harmonic_count_is_an_integer():
    """harmonics=np.int64(1) (from a sweep over arrays) was refused as 'not an integer'."""
    import numpy as np

    gs = variant({"errors": {"planets": [{"planet": 1, "runout": "5 um"}]}})
    ds = error_response(gs, [1000.0], mesh_model="ntv", harmonics=np.int64(1),
                        torque=667.0).dataset
    assert int(ds.attrs["harmonics"]) == 1 and bool(ds["converged"].values[0])


@pytest.mark.parametrize("harmonics", [0, 33, 2.0, True, "4"])
def test_a_bad_harmonic_count_is_one_line(harmonics):
    with pytest.raises(ConfigError, match="harmonics"):
        error_response(variant({"errors": {"planets": [{"planet": 1, "runout": "5 um"}]}}),
                       [1000.0], mesh_model="ntv", harmonics=harmonics, torque=667.0)


def test_the_period_refusal_offers_only_remedies_that_work(capsys):
    """Sun + planet runout (L = 1833) at --harmonics 32: at most 21 harmonics fit; sun, planet
    and ring (L = 229125): no harmonic count fits, so lowering it is not offered."""
    from herringbone.cli import main

    assert main(["error-response", "example:sondkar2012_runout", "--mesh-model", "ntv",
                 "--harmonics", "32"]) == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert "planet1 runout" in err and "sun_runout" in err and "at most 21" in err
    gs = variant({"errors": {"sun_runout": "5 um", "ring_runout": "5 um",
                             "planets": [{"planet": 1, "runout": "5 um"}]}})
    with pytest.raises(ConfigError) as exc:
        error_response(gs, [1000.0], mesh_model="ntv", harmonics=1, torque=667.0)
    assert "229125" in str(exc.value) and "--harmonics" not in str(exc.value)
    assert "ring_runout" in str(exc.value)


@pytest.mark.slow
def test_an_integration_stopped_by_its_cap_is_not_converged(monkeypatch, capsys, tmp_path):
    """A separated point whose time integration is capped (here at 2 periods, where its
    periodicity cannot be measured) is reported converged = false in the JSON, with the CLI's
    warning line, never as a solution (15 s: slow)."""
    import json

    import herringbone.analysis.error_time as error_time
    from herringbone.cli import main
    from tests.load_sharing.test_error_ntv_independent import SPUR

    monkeypatch.setattr(error_time, "MAX_PERIODS", 2)
    config = tmp_path / "spur.toml"
    config.write_text(_toml(SPUR))
    out = tmp_path / "r.json"
    assert main(["error-response", str(config), "--mesh-model", "ntv", "--mesh-freq", "1000",
                 "--torque", "100", "--format", "json", "--out", str(out)]) == 0
    assert "did not converge" in capsys.readouterr().err
    result = json.loads(out.read_text())
    assert result["method"] == ["time integration"] and result["converged"] == [False]


def _toml(data: dict) -> str:
    import tomli_w

    return 'extends = "example:sondkar2012"\n' + tomli_w.dumps(data)


@pytest.mark.parametrize("f_mesh", [1e-3, 1e-320])
def test_a_period_too_long_to_integrate_allocates_nothing(f_mesh):
    """At a low mesh frequency the Newmark step count of one period is astronomic: the
    integrator says infeasible before allocating its samples (it raised MemoryError, a
    traceback from the CLI for a separated long-period point at 10 Hz; OverflowError at
    1e-320 Hz)."""
    from herringbone.analysis.error_time import NewmarkSolver
    from tests.load_sharing.test_error_time import _planet_runout

    _, _, problem, rec, _ = _planet_runout("20 um")
    assert not NewmarkSolver(problem, rec, f_mesh).feasible
    assert NewmarkSolver(problem, rec, 1000.0).feasible


def test_every_analysis_refuses_a_negative_stiffness(capsys, tmp_path):
    """The refusal lives where the excitation is built, so ntv (which gave zero mesh forces
    everywhere: every mesh 'separated') and the LTI response refuse it too, in one line."""
    from herringbone.cli import main

    gs = _with_stiffness(1.5 * KBAR_SP)
    with pytest.raises(ConfigError, match="excitation.sun_planet.stiffness"):
        build_model(gs).mesh_excitation()
    path = tmp_path / "negative.toml"
    path.write_text('extends = "example:sondkar2012"\n[excitation]\nload_cases = []\n'
                    "[[excitation.sun_planet.stiffness]]\nharmonic = 1\n"
                    'amplitude = "700 N/um"\nphase = 0\n')
    for command in (["ntv", str(path), "--mesh-freq", "2000:3000:2"],
                    ["response", str(path), "--mesh-freq", "2000:3000:3"]):
        assert main(command) == 2
        err = [line for line in capsys.readouterr().err.splitlines()
               if line.startswith("error:")]
        assert len(err) == 1 and "excitation.sun_planet.stiffness" in err[0]
        assert "falls to" in err[0]
