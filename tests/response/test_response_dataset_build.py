"""The response dataset's fast construction and RMS (issue 15).

``response_dataset`` builds its coordinates from cached indexes and skips xarray's
re-validation; ``rms`` sums the real and imaginary parts without ``|X|``. Both against the
plain ways: xarray's public constructor and ``sqrt(sum |X|^2 / 2)``.
"""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from herringbone.analysis.response import forced_response
from herringbone.results.response import rms


def _public(ds: xr.Dataset, meshes) -> xr.Dataset:
    """The same dataset through xarray's public constructor (as the code built it before)."""
    data = {name: ds[name].variable.copy() for name in ds.data_vars}
    coords = {
        "mesh_frequency": xr.Variable("mesh_frequency", ds["mesh_frequency"].values,
                                      {"units": "Hz"}),
        "harmonic": ds["harmonic"].values.astype(int),
        "mesh": list(meshes.labels),
        "kind": ("mesh", meshes.kind.astype(str)),
        "planet": ("mesh", meshes.planet.astype(int)),
        "side": ("mesh", meshes.side.astype(str)),
    }
    out = xr.Dataset(data, coords=coords)
    out.attrs.update(ds.attrs)
    return out


def test_dataset_equals_public_construction(sondkar_model, sondkar_modes):
    model = sondkar_model
    f = np.array([0.0, 350.0, 1234.5, 4000.0])
    ds = forced_response(model, f, modal=sondkar_modes, element_forces=False,
                         peaks=False).dataset
    xr.testing.assert_identical(ds, _public(ds, model.meshes))
    for name in ("mesh_frequency", "harmonic", "mesh", "kind", "side"):
        assert ds[name].dtype == _public(ds, model.meshes)[name].dtype
    assert set(ds.xindexes) == {"mesh_frequency", "harmonic", "mesh"}
    one = ds.sel(mesh=model.meshes.labels[3], mesh_frequency=1234.5, harmonic=2)
    assert one["mesh_force"].item() == ds["mesh_force"].values[2, 1, 3]
    # Each dataset owns its coordinate values: changing one leaves the next alone.
    ds["planet"].values[:] = -1
    ds["mesh"].attrs["note"] = "changed"
    again = forced_response(model, f, modal=sondkar_modes, element_forces=False,
                            peaks=False).dataset
    np.testing.assert_array_equal(again["planet"].values, model.meshes.planet)
    assert again["mesh"].attrs == {}


@pytest.mark.parametrize("private", ["missing", "changed"])
def test_dataset_without_the_private_constructor(sondkar_model, sondkar_modes, monkeypatch,
                                                 private):
    """Another xarray (the project allows 2024.1 to 2026.x) may lack the private fast path
    or change its signature: the public constructor then gives the same dataset."""
    f = np.array([0.0, 350.0, 1234.5])
    fast = forced_response(sondkar_model, f, modal=sondkar_modes, element_forces=False,
                           peaks=False).dataset
    import herringbone.results.response as module

    def changed(*args, **kwargs):
        raise TypeError("unexpected keyword argument 'indexes'")

    monkeypatch.setattr(module, "_private_constructor",
                        lambda: None if private == "missing" else changed)
    slow = forced_response(sondkar_model, f, modal=sondkar_modes, element_forces=False,
                           peaks=False).dataset
    xr.testing.assert_identical(fast, slow)


def test_rms_equals_modulus_formula():
    rng = np.random.default_rng(7)
    x = rng.normal(size=(40, 5, 6)) + 1j * rng.normal(size=(40, 5, 6))
    want = np.sqrt(0.5 * np.sum(np.abs(x) ** 2, axis=1))
    # Sums of 10 squares in another order: a few ulp apart.
    np.testing.assert_allclose(rms(x, axis=1), want, rtol=1e-15, atol=0)
    # The same bits whatever the layout: harmonic-major, and a strided last axis (the path
    # without the interleaved real view).
    layout = np.ascontiguousarray(x.transpose(1, 0, 2)).transpose(1, 0, 2)
    np.testing.assert_array_equal(rms(layout, axis=1), rms(x, axis=1))
    np.testing.assert_array_equal(rms(x[..., ::2], axis=1), rms(x, axis=1)[..., ::2])
    assert rms(x[0, :, 0], axis=0) == pytest.approx(np.sqrt(0.5 * np.sum(np.abs(x[0, :, 0]) ** 2)),
                                                    rel=1e-15)
    np.testing.assert_allclose(rms(x), np.sqrt(0.5 * np.sum(np.abs(x) ** 2, axis=-2)),
                               rtol=1e-15, atol=0)
    real = x.real
    np.testing.assert_allclose(rms(real, axis=0), np.sqrt(0.5 * np.sum(real**2, axis=0)),
                               rtol=1e-15, atol=0)
