"""The response's interfaces: given modes of another model, sweeps in any order."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from herringbone.analysis.modal import modes_of
from herringbone.analysis.response import forced_response
from herringbone.errors import ConfigError


def test_modes_of_another_gear_set_with_the_same_dofs_refused(phasing_sets):
    # 47/125 and 48/124: the same 126 DOFs, different stiffness matrices. Their modes used
    # for the other set gave forces 6 % off, silently.
    _, model, _ = phasing_sets["sondkar2012"]
    _, _, other_modes = phasing_sets["sondkar2012_inphase"]
    assert other_modes.shapes.shape[0] == model.dofs.size
    with pytest.raises(ConfigError, match="modal.*different model"):
        forced_response(model, [500.0, 1000.0], modal=other_modes, peaks=False)
    with pytest.raises(ConfigError, match="modal.*different model"):
        # direct at f = 0 deflates K with the given rigid-body modes
        forced_response(model, [0.0], method="direct", modal=other_modes, peaks=False)


def test_own_modes_accepted_also_pickled_and_after_another_model(phasing_sets):
    _, model, modes = phasing_sets["sondkar2012"]
    _, other, other_modes = phasing_sets["sondkar2012_inphase"]
    f = [0.0, 1258.0, 8525.0]
    ref = forced_response(model, f, modal=modes, peaks=False).dataset["force_max"].values
    with pytest.raises(ConfigError):
        modes_of(other, modes)  # refused for the other model ...
    for given in (modes, pickle.loads(pickle.dumps(modes))):  # ... still this model's
        assert modes_of(model, given) is given
        out = forced_response(model, f, modal=given, peaks=False).dataset["force_max"].values
        np.testing.assert_array_equal(out, ref)
    assert modes_of(other, other_modes) is other_modes


def test_unsorted_sweep_has_the_sorted_sweeps_peaks(phasing_sets):
    # find_peaks ran along the given order: a shuffled sweep had ~10x as many "peaks".
    _, model, modes = phasing_sets["sondkar2012"]
    f = np.linspace(0.0, 10000.0, 201)
    perm = np.random.default_rng(3).permutation(f.size)
    ds = forced_response(model, f, modal=modes, element_forces=False).dataset
    shuffled = forced_response(model, f[perm], modal=modes, element_forces=False).dataset
    np.testing.assert_array_equal(shuffled["force_max"].values, ds["force_max"].values[perm])
    assert ds.sizes["peak"] > 0

    def peaks(d):
        return sorted(zip(d["peak_mesh_frequency_hz"].values.tolist(),
                          d["peak_mesh"].values.tolist(), strict=True))

    assert peaks(shuffled) == peaks(ds)


def test_unsorted_sweep_plots_along_frequency(phasing_sets):
    """The response figure draws each curve along increasing mesh frequency whatever the
    sweep's order (it drew a zigzag in the given order), with the sorted sweep's values."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from herringbone.results.response import ResponseResult

    _, model, modes = phasing_sets["sondkar2012"]
    f = np.linspace(0.0, 6000.0, 61)
    perm = np.random.default_rng(4).permutation(f.size)
    shuffled = forced_response(model, f[perm], modal=modes, element_forces=False)
    sorted_fig = ResponseResult(shuffled.dataset.sortby("mesh_frequency")).plot()
    fig = shuffled.plot()
    for ax, ref in zip(fig.axes, sorted_fig.axes, strict=True):
        for line, want in zip(ax.get_lines(), ref.get_lines(), strict=True):
            x = np.asarray(line.get_xdata(), dtype=float)
            assert np.all(np.diff(x) > 0)
            np.testing.assert_array_equal(line.get_ydata(), want.get_ydata())
    plt.close(fig)
    plt.close(sorted_fig)
    # The comparison figure and the star/planetary pair draw along frequency too.
    from herringbone.plot.carrier import plot_response_pair
    from herringbone.plot.response import plot_sweep

    for make in (lambda r: plot_sweep({"a": r, "b": r}),
                 lambda r: plot_response_pair(r, r)):
        fig = make(shuffled)
        for ax in fig.axes:
            for line in ax.get_lines():
                x = np.asarray(line.get_xdata(), dtype=float)
                if x.size > 2:  # the curves (not peak marks)
                    assert np.all(np.diff(x) > 0)
        plt.close(fig)
    from herringbone.plot.interactive import sweep_figure

    for trace in sweep_figure({"a": shuffled}).data:
        assert np.all(np.diff(np.asarray(trace.x, dtype=float)) > 0)
