"""Study report: case table, best and worst cases, sensitivity, failures (text and HTML).

Sensitivity of a metric to a parameter is its *main effect*: the spread (max - min) of the
metric's mean at each level of the parameter, the other parameters averaged out (for a full
grid, the usual main effect of a factorial design). A parameter with more distinct values
than :data:`herringbone.plot.study.MAX_LEVELS` (random samples) is summarised by the
correlation coefficient of metric and parameter instead.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import xarray as xr

from herringbone.plot.study import MAX_LEVELS, _levels

N_RANKED = 3


def parameters(ds: xr.Dataset) -> list[str]:
    """The study's parameter coordinates (one per axis), in definition order."""
    names = json.loads(ds.attrs.get("parameters", "[]"))
    return [n for n in names if n in ds.coords]


def metrics(ds: xr.Dataset) -> list[str]:
    return [v for v in ds.data_vars if "better" in ds[v].attrs]


def _fmt(value) -> str:
    if isinstance(value, float | np.floating):
        return "-" if np.isnan(value) else f"{value:.5g}"
    return str(value)


def case_table(ds: xr.Dataset) -> tuple[list[str], list[list]]:
    """Header and rows: case (numbered from 1), parameters, metrics, status."""
    params, mets = parameters(ds), metrics(ds)
    header = ["case"] + [_with_unit(ds, p) for p in params] + [_with_unit(ds, m) for m in mets]
    header.append("status")
    rows = []
    for i in range(ds.sizes["case"]):
        row = [case_number(ds["case"].values[i])]
        row += [_value(ds[p].values[i]) for p in params]
        row += [_value(ds[m].values[i]) for m in mets]
        row.append(str(ds["status"].values[i]))
        rows.append(row)
    return header, rows


def case_number(case_id) -> int:
    """The number a person reads for case id ``case_id`` (ids from 0, numbers from 1)."""
    return int(case_id) + 1


def _value(v):
    if isinstance(v, np.floating | float):
        return float(v)
    if isinstance(v, np.integer):
        return int(v)
    return str(v)


def _with_unit(ds, name: str) -> str:
    unit = ds[name].attrs.get("units", "")
    return f"{name} ({unit})" if unit else name


def ranked(ds: xr.Dataset, metric: str, n: int = N_RANKED) -> tuple[list[int], list[int]]:
    """Best and worst ``n`` ok cases by ``metric`` (its ``better`` sense): case ids (from 0;
    :func:`case_number` gives the printed numbers)."""
    ok = (ds["status"].values == "ok") & np.isfinite(ds[metric].values)
    ids = ds["case"].values[ok]
    order = np.argsort(ds[metric].values[ok], kind="stable")
    if ds[metric].attrs.get("better", "lower") == "higher":
        order = order[::-1]
    ranked_ids = [int(i) for i in ids[order]]
    return ranked_ids[:n], ranked_ids[::-1][:n]


def sensitivity(ds: xr.Dataset) -> list[tuple[str, str, str, float]]:
    """(metric, parameter, measure, value): main effect, or correlation for random axes."""
    ok = ds["status"].values == "ok"
    out = []
    for m in metrics(ds):
        y = ds[m].values
        for p in parameters(ds):
            x = ds[p].values
            levels = _levels(x[ok])
            if len(levels) <= MAX_LEVELS or not np.issubdtype(x.dtype, np.number):
                means = [np.nanmean(y[ok & (x == v)]) for v in levels]
                value = float(np.nanmax(means) - np.nanmin(means)) if means else np.nan
                out.append((m, p, "main effect", value))
            else:
                sel = ok & np.isfinite(y)
                r = float(np.corrcoef(x[sel].astype(float), y[sel])[0, 1]) if sel.sum() > 2 \
                    else np.nan
                out.append((m, p, "correlation", r))
    return out


def _counts(ds) -> dict[str, int]:
    values, counts = np.unique(ds["status"].values, return_counts=True)
    return dict(zip(values.tolist(), counts.tolist(), strict=True))


def _text_table(header: list[str], rows: list[list]) -> str:
    cells = [[_fmt(c) for c in r] for r in rows]
    widths = [max([len(h)] + [len(r[j]) for r in cells]) for j, h in enumerate(header)]
    line = "  ".join(h.rjust(w) for h, w in zip(header, widths, strict=True))
    body = ["  ".join(c.rjust(w) for c, w in zip(r, widths, strict=True)) for r in cells]
    return "\n".join([line, "-" * len(line)] + body)


def text_report(ds: xr.Dataset) -> str:
    """Plain-text report: counts, case table, best/worst, sensitivity, failures."""
    objective = ds.attrs.get("objective")
    counts = _counts(ds)
    lines = [
        f"study {ds.attrs.get('study', '')}: {ds.sizes['case']} cases "
        + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())),
        "",
        _text_table(*case_table(ds)),
    ]
    if objective in ds:
        best, worst = ranked(ds, objective)
        sense = ds[objective].attrs.get("better", "lower")
        lines += ["", f"objective {objective} ({sense} is better): best cases "
                  f"{[case_number(c) for c in best]}, worst cases "
                  f"{[case_number(c) for c in worst]}"]
    sens = sensitivity(ds)
    if sens:
        lines += ["", _text_table(["metric", "parameter", "measure", "value"],
                                  [list(s) for s in sens])]
    failed = np.isin(ds["status"].values, ["failed", "corrupt"])
    if failed.any():
        lines += ["", "failed cases:"]
        lines += [f"  case {case_number(c)}: {e}" for c, e in
                  zip(ds["case"].values[failed], ds["error"].values[failed], strict=True)]
    return "\n".join(lines)


def write_tables(ds: xr.Dataset, out: Path) -> None:
    """``metrics.csv`` (one row per case) and ``metrics.nc`` (the whole dataset)."""
    from herringbone.results.io import save_dataset

    out.mkdir(parents=True, exist_ok=True)
    header, rows = case_table(ds)
    header = header + ["error"]
    lines = [",".join(header)]
    for row, err in zip(rows, ds["error"].values, strict=True):
        cells = [_fmt(c) for c in row] + [str(err)]
        lines.append(",".join(f'"{c}"' if "," in c or '"' in c else c for c in
                              (x.replace('"', "'") for x in cells)))
    (out / "metrics.csv").write_text("\n".join(lines) + "\n")
    save_dataset(ds, out / "metrics.nc")


def add_to_report(report, ds: xr.Dataset, store: Path | None = None, max_curves: int = 9) -> None:
    """Add the study's tables and figures to a :class:`herringbone.report.html.Report`."""
    from herringbone.plot.study import heatmap_figure, response_figure, sensitivity_figure
    from herringbone.study.store import StudyStore

    params, mets = parameters(ds), metrics(ds)
    counts = _counts(ds)
    description = ds.attrs.get("description", "")
    report.text(
        f"Study {ds.attrs.get('study', '')}{': ' + description if description else ''}; "
        f"{ds.sizes['case']} cases ({', '.join(f'{k} {v}' for k, v in sorted(counts.items()))})."
    )
    report.table(*case_table(ds))
    objective = ds.attrs.get("objective")
    if objective in ds:
        best, worst = ranked(ds, objective)
        header, rows = case_table(ds)
        report.text(f"Best and worst cases by {objective} "
                    f"({ds[objective].attrs.get('better', 'lower')} is better):")
        report.table(["rank"] + header, [[f"best {k + 1}"] + rows[i] for k, i in enumerate(best)]
                     + [[f"worst {k + 1}"] + rows[i] for k, i in enumerate(worst)])
    sens = sensitivity(ds)
    if sens:
        report.text("Sensitivity: main effect = spread of the level means of the metric "
                    "(other parameters averaged); correlation for sampled parameters.")
        report.table(["metric", "parameter", "measure", "value"], [list(s) for s in sens])
    grid_params = [p for p in params if len(_levels(ds[p].values)) <= MAX_LEVELS]
    constant = []
    for m in mets:
        finite = ds[m].values[np.isfinite(ds[m].values)]
        if finite.size and np.ptp(finite) > 0:
            report.figure(sensitivity_figure(ds, m, params), f"{m} against each parameter.")
        elif finite.size:
            constant.append(f"{m} = {finite[0]:.6g}")
    if constant:
        report.text("The same in every ok case (no figure): " + ", ".join(constant) + ".")
    if len(grid_params) == 2 and objective in ds:
        report.figure(heatmap_figure(ds, objective, grid_params[0], grid_params[1]),
                      f"{objective} over the {grid_params[0]} x {grid_params[1]} grid.")
    if store is not None:
        ok = [int(c) for c in ds["case"].values[ds["status"].values == "ok"]][:max_curves]
        st = StudyStore(store)
        short = len(parameters(ds)) <= 2 and all(len(_case_label(ds, c)) <= 40 for c in ok)
        cases = [(_case_label(ds, c) if short else f"case {case_number(c)}", st.load_case(c))
                 for c in ok]
        if cases and "response_force_max" in cases[0][1]:
            for kind in ("sp", "rp"):
                report.figure(response_figure(cases, kind=kind),
                              f"Maximum {kind} mesh force against mesh frequency (LTI), "
                              f"first {len(cases)} ok cases.")
    failed = np.isin(ds["status"].values, ["failed", "corrupt"])
    if failed.any():
        report.text("Failed cases and their errors:")
        report.table(["case", "error"], [[case_number(c), str(e)] for c, e in zip(
            ds["case"].values[failed], ds["error"].values[failed], strict=True)])


def _case_label(ds, case_id: int) -> str:
    parts = []
    for p in parameters(ds):
        v = ds[p].values[case_id]
        parts.append(f"{p}={v:g}" if isinstance(v, np.floating | float) else f"{p}={v}")
    return ", ".join(parts)


def study_report(ds: xr.Dataset, out: Path, store: Path | None = None) -> Path:
    """Write ``out/report.html``, ``out/report.txt``, ``out/metrics.csv``, ``out/metrics.nc``."""
    from herringbone.report.html import Report

    out = Path(out)
    write_tables(ds, out)
    (out / "report.txt").write_text(text_report(ds) + "\n")
    report = Report(f"herringbone study: {ds.attrs.get('study', '')}")
    add_to_report(report, ds, store)
    return report.write(out / "report.html")
