"""`etact.fit`: recovering a known key from synthetic data, and the errors of bad input."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import etact
from conftest import TABLE2

pd = pytest.importorskip("pandas")

KEY = "material.thermal_conductivity"
TRUE_K = 171.6  # the Table 2 V's 156 W/(m K), 10 % higher
BOUNDS = {KEY: (50.0, 400.0)}


def simulated(**overrides):
    """The columns of `simulate` of the Table 2 V with `overrides`, as a DataFrame."""
    d = etact.Design.from_file(TABLE2["V"]).with_overrides(overrides)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", etact.EtactWarning)
        return pd.DataFrame(d.simulate(samples=41))


def noisy(data, column="displacement_m", relative=1e-7, seed=1):
    """`data` with Gaussian noise of `relative` × the column's peak, and its sigma."""
    sigma = relative * float(np.abs(data[column]).max())
    noise = np.random.default_rng(seed).normal(0.0, sigma, len(data))
    out = data[["time_s", column]].copy()
    out[column] = out[column] + noise
    out[f"sigma_{column}"] = sigma
    return out


def check_recovered(r, exact=True):
    """The true conductivity recovered, within its interval. Exact data give χ² ≈ 0
    and an interval of a few ulps about the value: contained up to rounding."""
    p = r["parameters"][KEY]
    assert r["converged"] is True
    assert r["free"] == [KEY]
    assert p["value"] == pytest.approx(TRUE_K, rel=1e-6)
    lo, hi = p["ci95"]
    assert lo <= p["value"] <= hi
    slack = 1e-12 * TRUE_K if exact else 0.0
    assert lo - slack <= TRUE_K <= hi + slack
    assert p["bounds"] == [50.0, 400.0]
    assert r["params"]["material"]["thermal_conductivity"] == p["value"]


def same_fit(a, b):
    """The same fit, up to the evaluation counts of starts run in parallel."""
    for k in ("parameters", "correlation", "chi2_per_dof", "residual_rms", "converged",
              "uncertainties", "points", "dof", "warnings", "params"):
        assert a[k] == b[k], k
    assert len(a["datasets"]) == len(b["datasets"])
    for da, db in zip(a["datasets"], b["datasets"]):
        assert da["axis"] == db["axis"]
        assert [s["data"] for s in da["series"]] == [s["data"] for s in db["series"]]
        assert [s["model"] for s in da["series"]] == [s["model"] for s in db["series"]]


def test_fit_recovers_the_conductivity_from_noisy_data(tmp_path):
    data = noisy(simulated(**{KEY: TRUE_K}))
    design = etact.Design.from_file(TABLE2["V"])
    r = etact.fit(design, data, BOUNDS)
    check_recovered(r, exact=False)
    assert r["uncertainties"] == "stated"
    assert r["dof"] == 40
    p = r["parameters"][KEY]
    assert 0 < p["std_error"] < 1e-6 * TRUE_K
    assert p["ci95"][1] - p["ci95"][0] > 0
    assert 0.3 < r["chi2_per_dof"] < 3
    # The same data from a CSV file.
    path = tmp_path / "noisy.csv"
    data.to_csv(path, index=False)
    same_fit(r, etact.fit(design, path, BOUNDS))


def test_fit_recovers_the_conductivity():
    data = simulated(**{KEY: TRUE_K})
    r = etact.fit(etact.Design.from_file(TABLE2["V"]), data, BOUNDS)
    check_recovered(r)
    assert r["parameters"][KEY]["start"] == pytest.approx(156.0, rel=1e-12)
    assert r["correlation"] == [[1.0]]
    assert len(r["starts"]) == 4
    # The fitted design, and the data against the model, one frame per data set.
    fitted = etact.Design.from_dict(r["params"])
    assert fitted.to_dict()["material"]["thermal_conductivity"] == pytest.approx(TRUE_K)
    [frame] = r["frames"]
    assert isinstance(frame, pd.DataFrame)
    outputs = [c for c in data.columns if c not in ("time_s", "phase")]
    assert list(frame.columns) == ["time_s"] + [
        c for name in outputs for c in (name, f"{name}_model")
    ]
    np.testing.assert_array_equal(frame["time_s"], data["time_s"])
    np.testing.assert_array_equal(frame["displacement_m"], data["displacement_m"])
    np.testing.assert_allclose(
        frame["displacement_m_model"], data["displacement_m"], rtol=1e-6, atol=1e-15
    )
    assert frame.attrs["label"] == "data"
    assert r["datasets"][0]["axis_name"] == "time_s"


def test_dataframe_and_csv_path_give_the_same_fit(cli, tmp_path):
    p = cli.run("simulate", "--set", f"{KEY}={TRUE_K}", "--samples", "41", "--format", "csv")
    assert p.returncode == 0, p.stderr
    path = tmp_path / "step.csv"
    path.write_text(p.stdout)
    design = etact.Design.from_file(TABLE2["V"])
    by_path = etact.fit(design, path, BOUNDS)
    check_recovered(by_path)
    assert by_path["datasets"][0]["label"] == str(path)
    by_str = etact.fit(design, str(path), BOUNDS)
    same_fit(by_path, by_str)
    # The Python engine parses as float() does: the file's numbers exactly.
    frame = pd.read_csv(path, engine="python")
    by_frame = etact.fit(design, frame, BOUNDS)
    same_fit(by_path, by_frame)
    # The command's rows are the library's: the same fit as on Design.simulate.
    same_fit(by_path, etact.fit(design, simulated(**{KEY: TRUE_K}), BOUNDS))
    # The design as a path, the keys as a list (a decade either side of 156).
    same_fit(by_path, etact.fit(TABLE2["V"], frame, BOUNDS))
    r = etact.fit(design, frame, [KEY])
    assert r["parameters"][KEY]["bounds"] == pytest.approx([15.6, 1560.0])
    assert r["parameters"][KEY]["value"] == pytest.approx(TRUE_K, rel=1e-6)


def test_several_data_sets_and_stated_uncertainties():
    data = simulated(**{KEY: TRUE_K})[["time_s", "displacement_m"]].copy()
    data["sigma_displacement_m"] = 1e-9
    rise = simulated(**{KEY: TRUE_K})[["time_s", "beam_mean_rise_K"]]
    with pytest.warns(etact.EtactWarning, match="some columns have stated uncertainties"):
        r = etact.fit(etact.Design.paper("V"), [data, rise], BOUNDS, starts=2)
    check_recovered(r)
    assert r["uncertainties"] == "estimated"
    assert r["points"] == 2 * 41
    assert [f.attrs["label"] for f in r["frames"]] == ["data[0]", "data[1]"]
    assert list(r["frames"][0].columns) == ["time_s", "displacement_m", "displacement_m_model"]
    assert list(r["frames"][1].columns) == ["time_s", "beam_mean_rise_K", "beam_mean_rise_K_model"]
    stated = etact.fit(etact.Design.paper("V"), data, BOUNDS, starts=1)
    assert stated["uncertainties"] == "stated"
    assert stated["datasets"][0]["series"][0]["sigma"] == [1e-9] * 41


def test_frequency_response_data():
    truth = etact.Design.paper("V").with_overrides({KEY: TRUE_K})
    f = np.geomspace(10.0, 1e4, 25)
    resp = truth.frequency_response(f)["displacement_m"]
    data = pd.DataFrame(
        {"frequency_Hz": f, "magnitude": resp["magnitude"], "phase_deg": resp["phase_deg"]}
    )
    r = etact.fit(etact.Design.paper("V"), data, BOUNDS, starts=2)
    check_recovered(r)
    assert r["datasets"][0]["axis_name"] == "frequency_Hz"
    assert list(r["frames"][0].columns) == [
        "frequency_Hz", "magnitude", "magnitude_model", "phase_deg", "phase_deg_model"
    ]


def test_quasi_static_data():
    truth = etact.Design.paper("V").with_overrides({KEY: TRUE_K})
    volts = [1.0, 2.0, 3.0, 4.0, 5.0]
    rise = [
        truth.with_overrides({"drive.voltage": v}).summary()["steady"]["beam_mean_rise_K"]
        for v in volts
    ]
    data = pd.DataFrame({"voltage_V": volts, "beam_mean_rise_K": rise}).set_index("voltage_V")
    r = etact.fit(etact.Design.paper("V"), data, BOUNDS, starts=2)
    check_recovered(r)
    assert r["datasets"][0]["axis_name"] == "voltage_V"
    np.testing.assert_allclose(r["frames"][0]["beam_mean_rise_K_model"], rise, rtol=1e-6)


GOOD = pd.DataFrame({"time_s": [0.0, 1e-4, 2e-4, 3e-4], "displacement_m": [0, 1e-6, 1.5e-6, 2e-6]})


def test_unknown_free_key_raises_value_error():
    with pytest.raises(ValueError, match="material.thermal_conductivty"):
        etact.fit(etact.Design.paper("V"), GOOD, ["material.thermal_conductivty"])
    with pytest.raises(ValueError, match="geometry.beam_widht"):
        etact.fit(etact.Design.paper("V"), GOOD, {"geometry.beam_widht": (1e-6, 1e-5)})


def test_repeated_times_raise_value_error():
    data = GOOD.copy()
    data.loc[2, "time_s"] = data.loc[1, "time_s"]
    with pytest.raises(ValueError, match="time_s must increase strictly.*repeats"):
        etact.fit(etact.Design.paper("V"), data, BOUNDS)


def test_missing_axis_column_raises_value_error():
    data = GOOD.rename(columns={"time_s": "t"})
    with pytest.raises(ValueError, match="no axis column"):
        etact.fit(etact.Design.paper("V"), data, BOUNDS)


@pytest.mark.parametrize(
    ("data", "free", "kwargs", "message"),
    [
        (GOOD, {KEY: (400.0, 50.0)}, {}, "LO < HI"),
        (GOOD, {KEY: "wide"}, {}, "not \\(lo, hi\\)"),
        (GOOD, [], {}, "no free key"),
        (GOOD, [KEY, KEY], {}, "named twice"),
        (GOOD, ["geometry.beam_pairs"], {}, "geometry.beam_pairs"),
        (GOOD.assign(displacement_um=1.0), [KEY], {}, "unknown column `displacement_um`"),
        (GOOD.assign(displacement_m=math.nan), [KEY], {}, "displacement_m"),
        ([GOOD, 3], [KEY], {}, "data\\[1\\]"),
        ("does-not-exist.csv", [KEY], {}, "does-not-exist.csv"),
        (GOOD, [KEY], {"starts": 0}, "starts"),
        (GOOD, [KEY], {"solver": "exact"}, "solver"),
        (GOOD, [KEY], {"frequency_drive": "dc"}, "frequency_drive"),
    ],
)
def test_bad_input_raises_value_error(data, free, kwargs, message):
    with pytest.raises(ValueError, match=message):
        etact.fit(etact.Design.paper("V"), data, free, **kwargs)
