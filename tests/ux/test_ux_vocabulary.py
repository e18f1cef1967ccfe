"""Every JSON and netCDF output carries its metadata; one quantity has one name everywhere.

The end-to-end checks run every command (slow tier, ~20 s on 2 loaded cores); the fast
tier checks the same through the Python results (:func:`test_results_carry_metadata`).
"""

from __future__ import annotations

import json
import re

import pytest
import xarray as xr

from herringbone.cli import main
from herringbone.results.metadata import METADATA_KEYS

SET = "example:sondkar2012"
JSON_COMMANDS = {
    "modes": ["modes", SET],
    "excitation": ["excitation", SET],
    "phasing": ["phasing", SET, "--stagger", "90 deg"],
    "response": ["response", SET, "--mesh-freq", "500:1500:3", "--stagger", "90 deg"],
    "response --gyroscopic": ["response", SET, "--mesh-freq", "500:1500:3", "--gyroscopic"],
    "campbell": ["campbell", SET, "--speed-rpm", "0:10000:3", "--max-frequency", "3000"],
    "ntv": ["ntv", SET, "--mesh-freq", "500:1500:2"],
}
NETCDF_COMMANDS = ("modes", "response", "response --gyroscopic", "campbell", "ntv")
# The other commands with JSON and netCDF output, small runs (their own key vocabulary is
# not checked here, only the metadata block).
MEASURED = "frequency_hz,family\n987,in-phase\n1262,sequentially phased\n1902,in-phase\n"
MORE_COMMANDS = {
    "response --element-forces": ["response", SET, "--mesh-freq", "500:1500:3",
                                  "--element-forces"],
    "sensitivity": ["sensitivity", SET, "--parameter", "sun.polar_inertia",
                    "--max-frequency", "2000"],
    "sensitivity --gyroscopic": ["sensitivity", SET, "--gyroscopic",
                                 "sun.polar_inertia=0.01:0.03:2", "--speed-rpm", "0:10000:2"],
    "calibrate": ["calibrate", SET, "--measured", "{measured}", "--vary",
                  "sun.polar_inertia=0.001:0.05"],
    "load-sharing": ["load-sharing", "example:sondkar2012_errors", "--torque", "500:2000:2"],
    "error-response": ["error-response", "example:sondkar2012_runout", "--mesh-freq", "2000"],
    "ring": ["ring", "example:sondkar2012_thin_ring", "--limits", "5000", "--limits", "10000",
             "--max-frequency", "2000"],
    "ntv-branch": ["ntv-branch", SET, "--mesh-freq", "3000:3050", "--mesh-model", "I",
                   "--max-points", "3", "--no-stability"],
    "sensor": ["sensor", "example:sondkar2012_planetary", "--speed-rpm", "1000"],
}
# Commands that write no JSON or netCDF result, and why.
NO_DATA_OUTPUT = {
    "examples": "lists the bundled examples (text)",
    "example": "prints a bundled config (TOML)",
    "demo": "writes the HTML report of the bundled example",
    "report": "writes the HTML report of a config",
    # A store and its report tables, no --format: their metadata is checked in
    # tests/study/test_cli.py::test_study_store_and_report_tables_carry_the_run_metadata.
    "study": "writes a study store (case files carry the metadata)",
    "study-report": "writes the HTML report and metrics.nc (carries the metadata)",
}


def _cli_commands() -> list[str]:
    from herringbone.cli.app import app

    return sorted(c.name for c in app.registered_commands)


def _argv(name: str, folder) -> list[str]:
    """The small run of command ``name`` (any flag variant), KeyError for an unknown one."""
    variants = {**JSON_COMMANDS, **MORE_COMMANDS}
    argv = variants[name]
    measured = folder / "measured.csv"
    measured.write_text(MEASURED)
    return [str(measured) if a == "{measured}" else a for a in argv]


def _numeric(value) -> bool:
    """A number or a (nested) list of numbers (booleans are not numbers here)."""
    if isinstance(value, bool):
        return False
    if isinstance(value, int | float):
        return True
    return isinstance(value, list) and bool(value) and all(_numeric(v) for v in value)


def _leaves(doc):
    """(key, value) of every entry of nested dicts (lists of dicts: their first item)."""
    for key, value in doc.items():
        if isinstance(value, dict):
            yield from _leaves(value)
        elif isinstance(value, list) and value and isinstance(value[0], dict):
            yield from _leaves(value[0])
        else:
            yield key, value


@pytest.fixture(scope="module")
def documents():
    """JSON of every command (run once; capsys is function-scoped, so capture by --out)."""
    import tempfile
    from pathlib import Path

    out = {}
    with tempfile.TemporaryDirectory() as folder:
        for name, argv in JSON_COMMANDS.items():
            path = Path(folder) / f"{name.replace(' ', '_')}.json"
            assert main([*argv, "--format", "json", "--out", str(path)]) == 0, name
            out[name] = json.loads(path.read_text())
    return out


@pytest.mark.slow
def test_every_json_document_carries_the_same_metadata_keys(documents):
    for name, doc in documents.items():
        meta = doc.get("metadata")
        assert meta is not None, name
        assert set(meta) == set(METADATA_KEYS), name
        assert meta["gear_set"] == "sondkar2012" and meta["kind"] == "double-helical", name
        assert meta["planets"] == 4 and meta["analysis"] and meta["method"], name
        assert meta["torque_nm"] == pytest.approx(2000.0), name
    assert documents["response"]["metadata"]["stagger_deg"] == pytest.approx(90.0)
    assert documents["phasing"]["metadata"]["stagger_deg"] == pytest.approx(90.0)
    assert documents["campbell"]["metadata"]["stagger_deg"] == pytest.approx(0.0)
    assert "follows each mesh frequency" in documents["response --gyroscopic"]["metadata"]["speed"]
    from herringbone.config.io import load_gear_set

    damping = load_gear_set(SET).damping
    text = documents["response"]["metadata"]["damping"]
    assert f"a = {damping.stiffness_coefficient:g} s" in text
    assert f"b = {damping.mass_coefficient:g} 1/s" in text
    assert documents["modes"]["metadata"]["damping"] == "undamped"


@pytest.mark.slow
def test_the_same_quantity_has_the_same_key_in_every_sweep(documents):
    sweeps = ("response", "response --gyroscopic", "ntv")
    shared = ("mesh_frequency_hz", "meshes", "force_max_n", "force_rms_n", "dynamic_factor")
    for name in sweeps:
        for key in shared:
            assert key in documents[name], (name, key)
        assert documents[name]["meshes"] == documents["response"]["meshes"]
    # Dimensionless numbers (counts, indices, ratios, energy shares); every other number
    # says its unit, in lower case, at the end of its key.
    unit_free = {"dynamic_factor", "rest_mode", "orders", "order", "branch", "index",
                 "max_percentage_change", "change_percent", "damping_ratio", "dof",
                 "multiplicity", "planets", "sun_teeth", "ring_teeth", "harmonic", "sectors",
                 "teeth_per_planet", "symmetric_weight", "antisymmetric_weight", "eps_alpha",
                 "eps_beta", "load_factor", "mesh", "planet_bearing", "support", "connecting",
                 # the NTV solver's counts and Floquet/regime ratios
                 "iterations", "harmonics", "bdf_periods", "max_multiplier", "regime_period",
                 "off_order_fraction"}
    for name, doc in documents.items():
        for key, value in _leaves(doc):
            if key in unit_free or not _numeric(value):
                continue
            # nm: N m, torques only (torque_nm, as the load-sharing interface names it)
            assert re.search(r"_(hz|n|m|rpm|deg|rad|nm|hz_per_rpm|n_per_m|n_per_mm_um)$", key), (
                name, key)
            assert not key.endswith("_nm") or key.startswith("torque"), (name, key)
            assert key == key.lower(), (name, key)
    # Mode and branch numbers a person reads start at 1 in every command.
    assert documents["modes"]["modes"][0]["index"] == 1
    crossings = documents["campbell"]["crossings"]
    n_branches = len(documents["campbell"]["family"])
    assert crossings and all(1 <= c["branch"] <= n_branches for c in crossings)


@pytest.mark.slow
def test_every_netcdf_output_carries_the_metadata(tmp_path):
    for name in NETCDF_COMMANDS:
        path = tmp_path / f"{name.replace(' ', '_')}.nc"
        assert main([*JSON_COMMANDS[name], "--format", "netcdf", "--out", str(path)]) == 0
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            missing = set(METADATA_KEYS) - set(ds.attrs)
            assert not missing, (name, missing)
            assert ds.attrs["gear_set"] == "sondkar2012"


@pytest.fixture(scope="module")
def results(sondkar_model, sondkar_modes):
    """One result of every analysis, small (two mesh frequencies, two speeds)."""
    from herringbone.analysis.campbell import campbell
    from herringbone.analysis.gyroscopic_response import gyroscopic_response
    from herringbone.analysis.ntv import ntv_response
    from herringbone.analysis.response import forced_response

    f = [800.0, 1200.0]
    return {
        "modes": sondkar_modes,
        "response": forced_response(sondkar_model, f, modal=sondkar_modes, stagger=0.5),
        "gyroscopic": gyroscopic_response(sondkar_model, f, modal=sondkar_modes),
        "campbell": campbell(sondkar_model, [0.0, 5000.0], max_frequency_hz=2000.0,
                             modal=sondkar_modes),
        "ntv": ntv_response(sondkar_model, f),
    }


def test_results_carry_metadata_in_json_and_netcdf(results, tmp_path):
    import math

    for name, result in results.items():
        doc = json.loads(result.to_json())
        assert set(doc["metadata"]) == set(METADATA_KEYS), name
        assert set(METADATA_KEYS) <= set(result.dataset.attrs), name  # what netCDF writes
    # One netCDF round trip (the slow tier writes every command's file).
    path = results["ntv"].save(tmp_path / "ntv.nc")
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        for key in METADATA_KEYS:
            got, want = ds.attrs[key], results["ntv"].dataset.attrs[key]
            if isinstance(want, float):
                assert got == pytest.approx(want), key
            else:
                assert got == want, key
    meta = json.loads(results["response"].to_json())["metadata"]
    assert meta["stagger_deg"] == pytest.approx(math.degrees(0.5))
    assert meta["method"] == "modal" and meta["torque_nm"] == pytest.approx(2000.0)


def test_tables_use_one_set_of_column_names(results):
    """What `response` and `ntv` print (their tables are the results' table())."""
    response, ntv = results["response"].table(), results["ntv"].table()
    for column in ("max F (N)", "max K_D", "max F_rms (N)", "mesh"):
        assert column in response and column in ntv, column
    header = next(line for line in ntv.splitlines() if "max F (N)" in line)
    for old in (r"\bDF\b", r"\bsep\b", r"\brms F\b"):  # whole words: "BDF periods" is fine
        assert not re.search(old, header), old
    assert "static mesh load W" in response and "static mesh load W" in ntv


def test_every_cli_command_is_covered_by_the_metadata_test():
    """A new command must join MORE_COMMANDS (or NO_DATA_OUTPUT, with the reason)."""
    commands = set(_cli_commands())
    covered = {argv[0] for argv in {**JSON_COMMANDS, **MORE_COMMANDS}.values()}
    assert set(NO_DATA_OUTPUT) <= commands
    assert commands - set(NO_DATA_OUTPUT) == covered


@pytest.mark.slow
@pytest.mark.parametrize("command", _cli_commands())
def test_every_command_json_and_netcdf_carry_the_metadata(command, tmp_path):
    """Over the CLI's own command list: a command without metadata (or without a small run
    here) fails."""
    if command in NO_DATA_OUTPUT:
        pytest.skip(NO_DATA_OUTPUT[command])
    variants = [n for n, argv in {**JSON_COMMANDS, **MORE_COMMANDS}.items() if argv[0] == command]
    assert variants, f"{command}: add a small run to MORE_COMMANDS"
    for name in variants:
        argv = _argv(name, tmp_path)
        doc_path, nc_path = tmp_path / "out.json", tmp_path / "out.nc"
        assert main([*argv, "--format", "json", "--out", str(doc_path)]) == 0, name
        meta = json.loads(doc_path.read_text())["metadata"]
        assert set(meta) == set(METADATA_KEYS), name
        assert meta["gear_set"].startswith("sondkar2012") and meta["analysis"], name
        assert meta["planets"] == 4 and meta["method"] and meta["damping"], name
        assert main([*argv, "--format", "netcdf", "--out", str(nc_path)]) == 0, name
        with xr.open_dataset(nc_path, engine="h5netcdf") as ds:
            missing = set(METADATA_KEYS) - set(ds.attrs)
            assert not missing, (name, missing)
