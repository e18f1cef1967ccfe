"""Golden numbers: what the commands print (``--format json``) for the bundled examples.

``python tests/golden/golden.py --regenerate`` rewrites ``sondkar2012.json`` beside this file
after an intended change of the numbers (say why in the commit message);
``python -m pytest -m golden`` compares today's output with it.

Tolerances follow the numerics, not the last run: eigen-solutions and linear solves are
reproducible to round-off (``RTOL``, relative to each value plus ``SCALE_TOL`` of the largest
value of the same field, so zeros and near-zeros compare sensibly); the harmonic-balance
Newton iteration stops at a residual of 1e-10 of the solution, so NTV numbers get ``NTV_RTOL``.
Strings, integers, booleans and list lengths compare exactly.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
import tempfile
from pathlib import Path

FILE = Path(__file__).with_name("sondkar2012.json")

RTOL = 1e-9
SCALE_TOL = 1e-9
NTV_RTOL = 1e-6

EXAMPLES = (
    "sondkar2012", "sondkar2012_counterphase", "sondkar2012_floating_sun",
    "sondkar2012_inphase", "sondkar2012_n3", "sondkar2012_n4", "sondkar2012_n5",
)
SET = "example:sondkar2012"
# name -> command line (each gets --format json --out FILE)
COMMANDS: dict[str, list[str]] = {
    **{f"modes {name}": ["modes", f"example:{name}"] for name in EXAMPLES},
    "excitation": ["excitation", SET],
    "phasing stagger 90": ["phasing", SET, "--stagger", "90 deg"],
    "response modal stagger 90": ["response", SET, "--mesh-freq", "100:10000:60",
                                  "--stagger", "90 deg"],
    "response direct stagger 0": ["response", SET, "--mesh-freq", "500:9500:10",
                                  "--stagger", "0", "--method", "direct"],
    "response floating sun": ["response", "example:sondkar2012_floating_sun",
                              "--mesh-freq", "200:10000:30"],
    "response gyroscopic": ["response", SET, "--mesh-freq", "100:10000:30", "--gyroscopic"],
    "response element forces stagger 90": ["response", SET, "--mesh-freq", "100:10000:30",
                                           "--stagger", "90 deg", "--element-forces"],
    "campbell": ["campbell", SET, "--speed-rpm", "0:20000:11", "--max-frequency", "6000"],
    **{f"ntv hb model {m}": ["ntv", SET, "--mesh-model", m, "--torque", "1000",
                            "--mesh-freq", "500:9000:8"] for m in ("I", "II", "III", "IV")},
}


def _element_forces(ds) -> dict:
    # Under the former per-spring names (``element_force`` holds the same numbers).
    from herringbone.results.element_force import legacy_element_forces

    return {name: values.tolist() for name, values in sorted(legacy_element_forces(ds).items())}


def _api_response_elements():
    from herringbone.analysis.response import forced_response
    from herringbone.api import build_model, load_gear_set

    model = build_model(load_gear_set(SET))
    ds = forced_response(model, [900.0, 2600.0, 5200.0, 8400.0], stagger=1.5707963267948966,
                         peaks=False).dataset
    return _element_forces(ds)


def _api_ntv_elements():
    from herringbone.analysis.ntv import ntv_response
    from herringbone.api import build_model, load_gear_set

    model = build_model(load_gear_set(SET))
    return _element_forces(ntv_response(model, [2400.0, 4000.0], mesh_model="II").dataset)


def _api_phased_excitation():
    import numpy as np

    from herringbone.analysis.excitation import stiffness_fluctuation, transmission_error
    from herringbone.api import build_model, load_gear_set

    model = build_model(load_gear_set(SET))
    out = {}
    for name, view in (("te", transmission_error), ("stiffness", stiffness_fluctuation)):
        phased = view(model, stagger=0.5, torque=1000.0)
        a = np.asarray(phased.amplitudes)
        out[name] = {"harmonics": [int(h) for h in phased.harmonics],
                     "real": a.real.tolist(), "imag": a.imag.tolist()}
    return out


# name -> Python call (numbers the commands do not print: element forces, the excitation)
API = {
    "api response element forces": _api_response_elements,
    "api ntv element forces": _api_ntv_elements,
    "api phased excitation, load case 1000 N m, stagger 0.5": _api_phased_excitation,
}
NAMES = [*COMMANDS, *API]


def scope_of(name: str) -> str:
    return "document" if name.startswith("api") else "field"


def rtol_of(name: str) -> float:
    return NTV_RTOL if name.startswith(("ntv", "api ntv")) else RTOL


def run(name: str) -> object:
    """Today's output of one golden entry (a command or a Python call)."""
    if name in API:
        return json.loads(json.dumps(API[name]()))
    return run_command(COMMANDS[name])


def run_command(args: list[str]) -> object:
    """Run one ``herringbone`` command in-process and parse its JSON output."""
    from herringbone.cli import main

    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "out.json"
        code = main([*args, "--format", "json", "--out", str(out)])
        if code != 0:
            raise RuntimeError(f"herringbone {' '.join(args)} exited {code}")
        return json.loads(out.read_text())


def collect(names: list[str] | None = None) -> dict[str, object]:
    """Today's output of the golden commands, by name."""
    return {name: run(name) for name in (names or NAMES)}


def _leaves(value, path: str, out: list) -> None:
    if isinstance(value, dict):
        for key in sorted(value):
            _leaves(value[key], f"{path}.{key}", out)
    elif isinstance(value, list):
        for i, item in enumerate(value):
            _leaves(item, f"{path}[{i}]", out)
    else:
        out.append((path, value))


def compare(actual, expected, rtol: float = RTOL, scope: str = "field") -> list[str]:
    """Differences between two JSON documents, one line each (empty when they agree).

    ``scope="field"``: a value's absolute tolerance is ``SCALE_TOL`` of the largest value of
    the same key path; ``"document"``: of the largest value in the document (for arrays
    whose symmetry-forbidden entries are pure round-off, e.g. element forces of 1e-10 N
    beside forces of 100 N).
    """
    a_leaves, e_leaves = [], []
    _leaves(actual, "", a_leaves)
    _leaves(expected, "", e_leaves)
    a_map, e_map = dict(a_leaves), dict(e_leaves)
    problems = [f"{p}: missing" for p in e_map if p not in a_map]
    problems += [f"{p}: unexpected" for p in a_map if p not in e_map]
    # the scale of a field: largest |value| over every list index of the same key path
    scale: dict[str, float] = {}
    for path, value in e_leaves:
        if isinstance(value, float):
            field = re.sub(r"\[\d+\]", "[]", path)
            scale[field] = max(scale.get(field, 0.0), abs(value))
    for path, want in e_leaves:
        if path not in a_map:
            continue
        got = a_map[path]
        if isinstance(want, float) or isinstance(got, float):
            if isinstance(want, bool) or isinstance(got, bool) or not all(
                isinstance(v, int | float) for v in (want, got)
            ):
                problems.append(f"{path}: {got!r} != {want!r}")
                continue
            field_scale = (max(scale.values()) if scope == "document"
                           else scale.get(re.sub(r"\[\d+\]", "[]", path), abs(want)))
            if not math.isclose(got, want, rel_tol=rtol, abs_tol=SCALE_TOL * field_scale):
                problems.append(f"{path}: {got!r} != {want!r} (rtol {rtol:g})")
        elif got != want or type(got) is not type(want):
            problems.append(f"{path}: {got!r} != {want!r}")
    return problems


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--regenerate", action="store_true", help=f"rewrite {FILE.name}")
    parser.add_argument("--check", action="store_true", help="compare, print differences")
    args = parser.parse_args(argv)
    today = collect()
    if args.regenerate:
        FILE.write_text(json.dumps(today, indent=1, sort_keys=True) + "\n")
        print(f"wrote {FILE} ({len(today)} commands)")
        return 0
    stored = json.loads(FILE.read_text())
    bad = 0
    for name, value in today.items():
        problems = compare(value, stored.get(name), rtol_of(name), scope_of(name))
        bad += bool(problems)
        for line in problems[:20]:
            print(f"{name}: {line}")
    print(f"{len(today) - bad} of {len(today)} commands unchanged")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
    sys.exit(main())
