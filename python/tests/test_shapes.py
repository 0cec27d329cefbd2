"""The U and the line beam, current drives and temperature-dependent laws: Design.paper,
summary, simulate, profile and sweep against the command's JSON; the closed form refuses
laws unless constant_properties=True."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import etact
from conftest import DATA

FILES = {"U": DATA / "u-benchmark.json", "line": DATA / "line-beam.json"}
SHAPE_CASES = [(shape, medium) for shape in ("U", "line") for medium in ("vacuum", "air")]
LAWS = 'material.temperature_dependence.preset="single-crystal-silicon"'


def args(shape: str, medium: str) -> list[str]:
    return ["--params", str(FILES[shape]), "--set", f"environment.medium={medium}"]


def quiet(f, *a, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", etact.EtactWarning)
        return f(*a, **kw)


@pytest.mark.parametrize(("shape", "medium"), SHAPE_CASES)
def test_paper_gives_the_u_and_the_line_beam(shape, medium):
    d = etact.Design.paper(shape, medium)
    expected = etact.Design.from_file(FILES[shape]).with_overrides(
        {"environment.medium": medium}
    )
    assert d == expected
    assert d.to_dict()["geometry"]["shape"] == shape
    assert repr(d).startswith(f"<etact.Design: {shape}-shaped,")
    if shape == "U":
        assert "beam pairs" not in repr(d)


@pytest.mark.parametrize("solver", ["analytic", "fv"])
@pytest.mark.parametrize(("shape", "medium"), SHAPE_CASES)
def test_summary_equals_the_command(cli, shape, medium, solver):
    d = etact.Design.paper(shape, medium)
    expected = cli.json("summary", "--json", "--solver", solver, *args(shape, medium))
    got = d.summary(solver=solver)
    assert got == expected
    assert got["beam_length_m"] > 0 and got["steady"]["max_rise_K"] > 0


@pytest.mark.parametrize("solver", ["analytic", "fv"])
@pytest.mark.parametrize("shape", ["U", "line"])
def test_simulate_and_profile_equal_the_command(cli, shape, solver):
    d = etact.Design.paper(shape, "air")
    got = quiet(d.simulate, samples=41, solver=solver)
    expected = cli.json(
        "simulate", "--format", "json", "--samples", "41", "--solver", solver,
        *args(shape, "air"),
    )
    assert set(got) == set(expected) - {"warnings", "solver_stats"}
    for key in got:
        np.testing.assert_array_equal(got[key], np.array(expected[key]), err_msg=key)
    got = d.profile(1e-3, 21, solver=solver)
    expected = cli.json(
        "profile", "--format", "json", "--time", "1e-3", "--points", "21", "--solver",
        solver, *args(shape, "air"),
    )
    assert set(got) == set(expected)
    for key in ("x_m", "rise_K", "temperature_K"):
        np.testing.assert_array_equal(got[key], np.array(expected[key]), err_msg=key)


def test_laws_follow_the_finite_volumes(cli):
    d = etact.Design.paper("V").with_overrides(
        {"material.temperature_dependence.preset": "single-crystal-silicon"}
    )
    base = ["--params", str(DATA / "paper-table2-v.json"), "--set", LAWS]
    expected = cli.json("summary", "--json", "--solver", "fv", *base)
    got = d.summary("fv")
    assert got == expected
    constant = etact.Design.paper("V").summary("fv")
    # k falls and ρ̂ rises with T: the laws change the answer.
    assert got["steady"]["max_rise_K"] != constant["steady"]["max_rise_K"]


def test_laws_give_the_resistance_over_time_and_the_periodic_state(cli):
    d = etact.Design.paper("V").with_overrides(
        {"material.temperature_dependence.preset": "single-crystal-silicon"}
    )
    base = ["--params", str(DATA / "paper-table2-v.json"), "--set", LAWS]
    times = [0.0, 1e-3, 8e-3]
    expected = cli.json(
        "simulate", "--solver", "fv", "--times", "0,1e-3,8e-3", "--format", "json", *base
    )
    got = quiet(d.simulate, times, solver="fv")
    np.testing.assert_array_equal(got["resistance_ohm"], np.array(expected["resistance_ohm"]))
    # Cold at t = 0, hotter (silicon's resistivity rises with T) while heated.
    summary = d.summary("fv")
    assert got["resistance_ohm"][0] == summary["resistance_ohm"]
    assert got["resistance_ohm"][1] > 1.1 * got["resistance_ohm"][0]
    # The periodic state with laws (by shooting) and the maximum frequency from it.
    periodic = cli.json(
        "cycles", "--solver", "fv", "--period", "1e-3", "--format", "json", *base
    )["periodic"]
    table = quiet(d.cycles, 1e-3, solver="fv")
    assert table["periodic"] == periodic
    assert 0 < quiet(d.max_frequency, 0.1, solver="fv")["max_frequency_Hz"] < 1e4


def test_closed_form_refuses_laws_unless_constant_properties(cli):
    d = etact.Design.paper("V").with_overrides(
        {"material.temperature_dependence.preset": "polysilicon"}
    )
    for call in (
        lambda: d.summary(),
        lambda: d.simulate(samples=5),
        lambda: d.profile(1e-3),
        lambda: d.cycles(1e-3),
        lambda: d.max_frequency(0.1),
    ):
        with pytest.raises(ValueError, match="material.temperature_dependence") as e:
            call()
        assert 'solver="fv"' in str(e.value) and "constant_properties=True" in str(e.value)
        assert "\n" not in str(e.value)
    with pytest.raises(ValueError, match="constant_properties applies to solver=\"analytic\""):
        d.summary("fv", constant_properties=True)
    base = [
        "--params", str(DATA / "paper-table2-v.json"),
        "--set", 'material.temperature_dependence.preset="polysilicon"',
    ]
    expected = cli.json("summary", "--json", "--constant-properties", *base)
    got = d.summary(constant_properties=True)
    assert got == expected
    assert any("--constant-properties" in w for w in got["warnings"])
    # At the ambient values, the numbers of the design without laws.
    plain = etact.Design.paper("V").summary()
    assert got["steady"] == plain["steady"]
    with pytest.warns(etact.EtactWarning, match="constant properties"):
        r = d.simulate(samples=5, constant_properties=True)
    assert r["time_s"].shape == (5,)


def test_runaway_current_is_reachable(cli):
    overrides = {
        "drive.voltage": None,
        "drive.current": 3e-3,
        "material.temperature_dependence.preset": "single-crystal-silicon",
    }
    d = etact.Design.paper("V").with_overrides(overrides)
    assert "I = 0.003 A" in repr(d)
    got = d.summary("fv")
    expected = cli.json(
        "summary", "--json", "--solver", "fv", "--params", str(DATA / "paper-table2-v.json"),
        "--set", "drive.voltage=null", "--set", "drive.current=3e-3", "--set", LAWS,
    )
    assert got == expected
    assert got["runaway_current_A"] > 3e-3


def test_sweep_over_the_u_equals_summary():
    spec = {
        "base": str(FILES["U"]),
        "vary": {
            "geometry.hot_arm_length": {"values": [240e-6, 300e-6]},
            "drive.current": {"values": [2e-3, 4e-3]},
        },
        "outputs": ["displacement_m", "steady.max_temperature_K"],
    }
    cols = etact.sweep(spec, as_frame=False)
    assert list(cols["geometry.hot_arm_length"]) == [240e-6, 240e-6, 300e-6, 300e-6]
    for i in range(4):
        d = etact.Design.paper("U").with_overrides(
            {
                "geometry.hot_arm_length": float(cols["geometry.hot_arm_length"][i]),
                "drive.voltage": None,
                "drive.current": float(cols["drive.current"][i]),
            }
        )
        s = d.summary()
        assert cols["displacement_m"][i] == s["displacement_m"]
        assert cols["steady.max_temperature_K"][i] == s["steady"]["max_temperature_K"]


def test_sweep_of_laws_needs_the_finite_volumes():
    spec = {
        "base": str(DATA / "paper-table2-v.json"),
        "vary": {"material.temperature_dependence.conductivity_exponent": {"values": [0, 1.3]}},
        "outputs": ["steady.max_temperature_K"],
    }
    key = "material.temperature_dependence.conductivity_exponent"
    with pytest.raises(ValueError, match=f"vary `{key}`: the closed form assumes constant"):
        etact.sweep(spec, as_frame=False)
    cols = etact.sweep(spec, "fv", as_frame=False)
    t = cols["steady.max_temperature_K"]
    assert t[1] > t[0]
    d = etact.Design.paper("V").with_overrides({key: 1.3})
    assert t[1] == d.summary("fv")["steady"]["max_temperature_K"]
    with pytest.raises(ValueError, match="\"V\"-shaped, which has no geometry.arm_gap"):
        etact.sweep(
            {"base": str(DATA / "paper-table2-v.json"),
             "vary": {"geometry.arm_gap": {"values": [2e-6]}},
             "outputs": ["displacement_m"]},
            as_frame=False,
        )


def test_sweep_note_names_the_current():
    spec = {
        "base": str(DATA / "paper-table2-v.json"),
        "vary": {"drive.current": {"values": [1e-3, 2e-3]}},
        "outputs": ["rise_time_s"],
    }
    cols, info = etact._native.sweep_columns(spec)
    assert "rises ∝ I²" in info["note"] and "drive.current" in info["note"]
    # The rise time does not depend on the current in the linear model.
    assert cols["rise_time_s"][0] == pytest.approx(cols["rise_time_s"][1], rel=1e-12)


def test_frequency_response_is_the_command(cli):
    d = etact.Design.paper("V")
    expected = cli.json(
        "frequency-response", "--frequencies", "1,170.8,1e4", "--format", "json",
        "--params", str(DATA / "paper-table2-v.json"),
    )
    got = d.frequency_response([1.0, 170.8, 1e4])
    np.testing.assert_array_equal(got["frequency_Hz"], np.array(expected["frequency_Hz"]))
    for name in ("beam_mean_rise_K", "shuttle_mid_rise_K", "max_rise_K", "resistance_ohm",
                 "displacement_m"):
        for part in ("magnitude", "magnitude_dB", "phase_deg"):
            np.testing.assert_array_equal(
                got[name][part], np.array(expected[name][part]), err_msg=f"{name}.{part}"
            )
    assert got["cutoff_Hz"] == expected["cutoff_Hz"]
    # −3 dB at the cut-off: the second frequency is the beam mean's, to 4 digits.
    assert abs(got["beam_mean_rise_K"]["magnitude_dB"][1] + 3.0103) < 1e-3
    with pytest.raises(ValueError, match="frequencies"):
        d.frequency_response([0.0])


def test_frequency_response_ac_and_frame_are_the_command(cli):
    d = etact.Design.paper("V")
    for kw, args in (({"drive": "ac"}, ["--drive", "ac"]),
                     ({"mechanics": "frame"}, ["--mechanics", "frame"])):
        expected = cli.json(
            "frequency-response", "--frequencies", "10,1e5", "--format", "json",
            "--params", str(DATA / "paper-table2-v.json"), *args,
        )
        got = d.frequency_response([10.0, 1e5], **kw)
        np.testing.assert_array_equal(
            got["response_frequency_Hz"], np.array(expected["response_frequency_Hz"])
        )
        np.testing.assert_array_equal(
            got["displacement_m"]["magnitude"], np.array(expected["displacement_m"]["magnitude"])
        )
        assert got["cutoff_Hz"] == expected["cutoff_Hz"]
        assert got["drive"] == expected["drive"]
    with pytest.raises(ValueError, match="mechanics"):
        d.frequency_response([1.0], mechanics="nonlinear")
    with pytest.raises(ValueError, match="drive"):
        d.frequency_response([1.0], drive="dc")
