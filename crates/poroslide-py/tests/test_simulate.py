"""The simulation half of the API against the CLI (identical digits), closed forms
evaluated independently in numpy/scipy, bad input, pickling and threads."""

import csv
import io
import math
import pathlib
import pickle
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import poroslide as ps

ROOT = pathlib.Path(__file__).resolve().parents[3]
EXAMPLES = sorted((ROOT / "examples").glob("*.toml"))


# ------------------------------------------------------------------ helpers


def parse_csv(text):
    """CLI CSV -> (comments, {column: list}), numbers as floats, text kept."""
    lines = text.splitlines()
    comments = [line[2:] for line in lines if line.startswith("# ")]
    body = "\n".join(line for line in lines if not line.startswith("#"))
    reader = csv.reader(io.StringIO(body))
    header = next(reader)
    cols = {h: [] for h in header}
    for row in reader:
        for h, v in zip(header, row):
            cols[h].append(_value(v))
    return comments, cols


def _value(v):
    if v == "":
        return None
    if v in ("true", "false"):
        return v == "true"
    try:
        return float(v)
    except ValueError:
        return v


def stderr_warnings(p):
    return [line[len("warning: ") :] for line in p.stderr.splitlines() if line.startswith("warning: ")]


def assert_columns_equal(got, expected):
    """Exact equality of parsed CLI columns and result columns (== on floats)."""
    assert list(got) == list(expected), (list(got), list(expected))
    for k, v in expected.items():
        g = got[k]
        g = g.tolist() if isinstance(g, np.ndarray) else list(g)
        assert g == v, k


def assert_no_nan(result):
    for k, v in result.data.items():
        if isinstance(v, np.ndarray) and v.dtype.kind == "f":
            assert np.isfinite(v).all(), k


# ------------------------------------------------------------------ describe


@pytest.mark.parametrize(
    "contact, args",
    [
        (None, []),
        (ps.Contact(load="50mN"), ["--load", "50mN"]),
        (
            ps.Contact(ps.Film.from_spec(thickness="3um", mobility="2e-17"), radius="10mm"),
            ["--thickness", "3um", "--mobility", "2e-17", "--radius", "10mm"],
        ),
    ],
)
@pytest.mark.parametrize("velocity", [None, "45um/s", 2e-4])
def test_describe_matches_cli_json_exactly(cli, cli_json, contact, args, velocity):
    vargs = [] if velocity is None else ["--velocity", str(velocity)]
    expected = cli_json("describe", *args, *vargs)
    assert ps.describe(contact, velocity) == expected
    c = contact if contact is not None else ps.Contact()
    assert c.describe(velocity) == expected
    p = cli("describe", *args, *vargs)
    assert ps.describe_warnings(contact, velocity) == stderr_warnings(p)


def test_describe_warnings_thick_film_and_cavitation(cli):
    c = ps.Contact(ps.Film.from_spec(thickness="100um"), load="1mN")
    p = cli("describe", "--thickness", "100um", "--load", "1mN", "--velocity", "2mm/s")
    w = ps.describe_warnings(c, "2mm/s")
    assert w == stderr_warnings(p) and len(w) == 2
    assert "not thin" in w[0] and "cavitation" in w[1]


def test_describe_scales_closed_form():
    c = ps.Contact()
    d = c.describe("45um/s")
    f = c.film
    a0 = (4 * c.radius * f.thickness * c.load / (math.pi * f.modulus)) ** 0.25  # P13
    assert d["a0_m"] == pytest.approx(a0, rel=1e-14)
    assert d["tau_s"] == pytest.approx(a0**2 / (4 * f.mobility * f.modulus), rel=1e-14)  # P14
    assert d["pressure_scale_pa"] == pytest.approx(2 * c.load / (math.pi * a0**2), rel=1e-14)
    assert d["pe0"] == pytest.approx(d["tau_s"] * 45e-6 / d["a0_m"], rel=1e-15)


# ------------------------------------------------------------------ indent


@pytest.mark.parametrize(
    "kwargs, args",
    [
        ({}, []),
        ({"duration": "2min", "points": 41}, ["--duration", "2min", "--points", "41"]),
        ({"initial_radius": "160um", "points": 11}, ["--initial-radius", "160um", "--points", "11"]),
        ({"initial_radius": 0.0, "duration": 5.0, "points": 2}, ["--initial-radius", "0", "--duration", "5", "--points", "2"]),
    ],
)
def test_indent_matches_cli_json_and_csv_exactly(cli, cli_json, kwargs, args):
    r = ps.indent(**kwargs)
    assert r.to_report() == cli_json("indent", *args)
    _, cols = parse_csv(cli("indent", *args).stdout)
    assert_columns_equal(r.to_dict(), cols)
    assert_no_nan(r)
    assert r.model == "circular" and len(r) == len(cols["t_s"])


def test_indent_warnings_are_the_cli_stderr(cli, cli_json):
    c = ps.Contact(ps.Film.from_spec(thickness="100um"), load="1mN")
    args = ["--thickness", "100um", "--load", "1mN", "--points", "11"]
    r = ps.indent(c, points=11)
    p = cli("indent", *args)
    assert r.warnings == stderr_warnings(p) and "not thin" in r.warnings[0]
    assert r.to_report() == cli_json("indent", *args)


def test_indent_follows_p30_from_first_contact():
    # P30: t/τ = artanh(ā²) − ā², evaluated independently in numpy
    c = ps.Contact(load="300mN")
    r = ps.indent(c, duration="150s", points=76)
    abar, tbar = r.abar[1:], r.t[1:] / c.tau
    np.testing.assert_allclose(np.arctanh(abar**2) - abar**2, tbar, rtol=1e-9)
    assert r.abar[0] == 0.0 and r.a[0] == 0.0
    np.testing.assert_allclose(r.elastic_load, math.pi / 2 * r.abar**4, rtol=1e-13)


@pytest.mark.parametrize("a_i", ["60um", "160um"])
def test_indent_from_a_radius_matches_an_ode_integration_of_p29(a_i):
    from scipy.integrate import solve_ivp

    c = ps.Contact()
    r = ps.indent(c, duration="60s", points=31, initial_radius=a_i)
    a0 = ps.quantity(a_i, "length", "a") / c.a0
    # P29: ā⁴(1 + 2ā dā/dt̄) = 1  =>  dā/dt̄ = (ā⁻⁴ − 1)/(2ā)
    sol = solve_ivp(
        lambda t, a: (a**-4 - 1) / (2 * a), (0, 60 / c.tau), [a0], t_eval=r.t / c.tau, rtol=1e-12, atol=1e-14, method="DOP853"
    )
    np.testing.assert_allclose(r.abar, sol.y[0], rtol=1e-9)


# ------------------------------------------------------------------ slide

SLIDE_CASES = [
    ({}, []),
    ({"velocity": "45um/s", "static_time": "20s"}, ["--velocity", "45um/s", "--static-time", "20s"]),
    ({"velocity": "45um/s", "static_time": 51.9, "points": 61}, ["--velocity", "45um/s", "--static-time", "51.9", "--points", "61"]),
    ({"velocity": "45um/s", "initial_radius": "120um"}, ["--velocity", "45um/s", "--initial-radius", "120um"]),
    ({"velocity": "5um/s", "initial_radius": "150um", "duration": 30}, ["--velocity", "5um/s", "--initial-radius", "150um", "--duration", "30"]),
    ({"velocity": "10um/s", "static_time": "5s", "model": "circular"}, ["--velocity", "10um/s", "--static-time", "5s", "--model", "circular"]),
    (
        {"velocity": "45um/s", "static_time": "30s", "model": "approx", "steady_radius": "128um", "points": 51},
        ["--velocity", "45um/s", "--static-time", "30s", "--model", "approx", "--steady-radius", "128um", "--points", "51"],
    ),
    ({"velocity": "45um/s", "static_time": "3s", "model": "approx"}, ["--velocity", "45um/s", "--static-time", "3s", "--model", "approx"]),
    (
        {"velocity": "45um/s", "static_time": "10s", "model": "numerical", "config": ps.NumericalConfig(edge_scope="axis")},
        ["--velocity", "45um/s", "--static-time", "10s", "--model", "numerical", "--edge-scope", "axis"],
    ),
    (
        {"velocity": "100um/s", "static_time": "2s", "points": 21, "duration": "20s"},
        ["--velocity", "100um/s", "--static-time", "2s", "--points", "21", "--duration", "20s"],
    ),
]


@pytest.mark.parametrize("kwargs, args", SLIDE_CASES)
def test_slide_matches_cli_json_csv_and_stderr_exactly(cli, cli_json, kwargs, args):
    r = ps.slide(**kwargs)
    assert r.to_report() == cli_json("slide", *args)
    p = cli("slide", *args)
    _, cols = parse_csv(p.stdout)
    assert_columns_equal(r.to_dict(), cols)
    assert r.warnings == stderr_warnings(p)
    assert_no_nan(r)
    assert r.data["segment"].dtype == np.int64


def test_slide_on_another_contact_matches_cli(cli_json):
    c = ps.Contact(ps.Film.from_spec(modulus="20MPa"), load="100mN")
    r = ps.slide(c, velocity="20um/s", static_time="10s", points=41)
    expected = cli_json("slide", "--modulus", "20MPa", "--load", "100mN", "--velocity", "20um/s", "--static-time", "10s", "--points", "41")
    assert r.to_report() == expected


def test_slide_time_grid_and_summary():
    c = ps.Contact()
    n, d, t_sta = 31, 60.0, 20.0
    r = ps.slide(c, velocity="45um/s", static_time=t_sta, duration=d, points=n)
    # the exact uniform grid (start + (end − start)·i/(n − 1), last = end)
    grid = [0.0 + (d - 0.0) * i / (n - 1) for i in range(n - 1)] + [d]
    assert r.t_sli.tolist() == grid
    assert (r.t_tot == r.t_sli + t_sta).all()
    s = r.summary
    assert s["kind"] == "overshoot" and s["peak"] is True
    assert s["initial_over_steady_radius"] == s["initial_radius_m"] / s["steady_radius_m"] > 1
    assert s["initial_over_steady_friction"] > 1
    assert s["static_time_s"] == t_sta and s["equivalent_static_time"] is False
    assert s["steady_friction_n"] == s["steady_friction_ratio"] * c.load
    # the friction relaxes down to the steady value
    assert r.ft[0] > r.ft[-1] and r.a[0] == s["initial_radius_m"]
    np.testing.assert_allclose(r.a[-1], s["steady_radius_m"], rtol=2e-3)
    short = ps.slide(c, velocity="45um/s", static_time="1s", points=11)
    assert short.summary["kind"] == "undershoot" and not short.summary["peak"]


def test_slide_equivalent_static_time_is_p30():
    c = ps.Contact()
    r = ps.slide(c, velocity="45um/s", initial_radius="120um", points=11)
    abar = 120e-6 / c.a0
    assert r.summary["equivalent_static_time"] is True
    assert r.static_time == pytest.approx(c.tau * (np.arctanh(abar**2) - abar**2), rel=1e-13)
    assert r.t_tot[0] == r.static_time and r.t_sli[0] == 0.0
    # a radius above a0 has no equivalent static time
    r = ps.slide(c, velocity="5um/s", initial_radius="150um", points=5)
    assert r.static_time == 0.0 and (r.t_tot == r.t_sli).all()


def test_slide_circular_is_the_static_master_curve_with_p36_friction():
    # MODEL.md §8 (paper Fig. 3): with the circular model a(t_tot) is the static
    # indentation curve P30, and Ft/F = (√2/3)√Pe0 ā^(9/2) (P36)
    c = ps.Contact()
    for t_sta in (1.4, 19.1, 58.5):
        r = ps.slide(c, velocity="10um/s", static_time=t_sta, model="circular", points=31)
        abar = r.abar
        np.testing.assert_allclose(np.arctanh(abar**2) - abar**2, r.t_tot / c.tau, rtol=1e-9)
        pe0 = c.tau * 10e-6 / c.a0
        np.testing.assert_allclose(r.ft_over_f, math.sqrt(2) / 3 * math.sqrt(pe0) * abar**4.5, rtol=1e-13)
        assert r.warnings and "circular model assumes Pe0 <= 1" in r.warnings[0]


def test_slide_approx_given_radius_follows_p34():
    # P34: ã = a/a_s follows the indentation law in t̃ = t/τ_s, τ_s = τ a_s²/a0²,
    # from ã_ini: t̃ = ã_i² − ã² + ½ ln((ã²+1)/(ã_i²+1) · (ã_i²−1)/(ã²−1))
    c = ps.Contact()
    a_s = 128e-6
    r = ps.slide(c, velocity="45um/s", static_time="51.9s", model="approx", steady_radius=a_s, points=41)
    tau_s = c.tau * (a_s / c.a0) ** 2
    at = r.a / a_s
    ai = at[0]
    tt = ai**2 - at**2 + 0.5 * np.log((at**2 + 1) / (ai**2 + 1) * (ai**2 - 1) / (at**2 - 1))
    np.testing.assert_allclose(tt[1:], r.t_sli[1:] / tau_s, rtol=1e-8)
    # friction relative to steady: (a/a_s)^(9/2) (P38–P39)
    s = r.summary
    np.testing.assert_allclose(r.ft_over_f / s["steady_friction_ratio"], at**4.5, rtol=1e-12)
    assert r.model == "approximate" and s["kind"] == "overshoot"


def test_slide_result_api():
    r = ps.slide(velocity="45um/s", static_time="10s", points=11)
    for short, key in (("t_sli", "t_sli_s"), ("t_tot", "t_tot_s"), ("a", "a_m"), ("ft", "ft_n"), ("load", "load_n")):
        assert getattr(r, short) is r.data[key]
    assert r.zeta is r.data["zeta"] and len(r) == 11
    df = r.to_pandas()
    assert list(df.columns) == list(ps._simulate.SAMPLE_COLUMNS) and len(df) == 11
    assert df["ft_n"].tolist() == r.ft.tolist()
    with pytest.raises(AttributeError):
        r.nonexistent
    assert "MODEL.md" in ps.slide.__doc__ and "m/s" in ps.slide.__doc__
    for f in (ps.describe, ps.indent, ps.run, ps.field, ps.stiction_map, ps.figures, ps.Hold, ps.Slide, ps.LoadStep, ps.Protocol):
        assert f.__doc__ and "MODEL.md" in f.__doc__, f


# ------------------------------------------------------------------ run


PROTOCOL_TOML = """
model = "auto"
points = 81
[probe]
load = "200mN"
[[segment]]
kind = "hold"
duration = "20s"
[[segment]]
kind = "slide"
duration = "30s"
velocity = "45um/s"
[[segment]]
kind = "load"
load = "300mN"
[[segment]]
kind = "slide"
duration = "20s"
velocity = "10um/s"
[[segment]]
kind = "hold"
duration = "10s"
load = "150mN"
"""

PYTHON_PROTOCOL = [
    ps.Hold("20s"),
    ps.Slide("30s", "45um/s"),
    ps.LoadStep("300mN"),
    ps.Slide("20s", "10um/s"),
    ps.Hold("10s", load="150mN"),
]


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_run_example_files_match_cli_json_csv_and_stderr(cli, cli_json, path):
    expected = cli_json("run", str(path))
    r = ps.run(path)
    assert r.to_report() == expected
    assert ps.run(str(path)).to_report() == expected
    assert ps.run(toml=path.read_text()).to_report() == expected
    assert ps.run(path.read_text()) == ps.run(toml=path.read_text())
    p = cli("run", str(path))
    _, cols = parse_csv(p.stdout)
    df = r.to_pandas()
    assert list(df.columns) == list(cols)
    for k, v in cols.items():
        assert df[k].tolist() == v, k
    assert r.warnings == stderr_warnings(p)
    for run in r.values():
        assert_no_nan(run)


def test_run_python_protocol_equals_the_toml(tmp_path, cli, cli_json):
    f = tmp_path / "protocol.toml"
    f.write_text(PROTOCOL_TOML)
    expected = cli_json("run", str(f))
    r = ps.run(PYTHON_PROTOCOL, points=81)
    assert r.to_report() == expected
    assert ps.run(ps.Protocol(PYTHON_PROTOCOL), points=81) == r
    assert ps.run({"run": PYTHON_PROTOCOL}, points=81) == r
    assert ps.run(f).to_report() == r.to_report()
    run = r["run"]
    assert r[0] is run and list(r) == ["run"] and len(r) == 1
    # the load changes: the radius is continuous, ā jumps with a0(F)
    assert set(run.load.tolist()) == {0.2, 0.3, 0.15}
    assert run.transients[0]["kind"] == "overshoot" and len(run.transients) == 2


def test_run_several_named_runs_with_models_and_warnings(tmp_path, cli, cli_json):
    text = """
title = "two runs"
model = "circular"
points = 31
[[run]]
name = "slow"
[[run.segment]]
kind = "hold"
duration = "5s"
[[run.segment]]
kind = "slide"
duration = "20s"
velocity = "5um/s"
[[run]]
name = "fast"
initial_radius = "100um"
[[run.segment]]
kind = "slide"
duration = "20s"
velocity = "30um/s"
"""
    f = tmp_path / "two.toml"
    f.write_text(text)
    expected = cli_json("run", str(f))
    runs = {
        "slow": [ps.Hold(5), ps.Slide(20, 5e-6)],
        "fast": ps.Protocol([ps.Slide("20s", "30um/s")], initial_radius="100um"),
    }
    r = ps.run(runs, points=31, model="circular")
    assert r.to_report()["runs"] == expected["runs"]
    rf = ps.run(f)
    assert rf.to_report() == expected and rf.title == "two runs"
    p = cli("run", str(f))
    assert rf.warnings == stderr_warnings(p) and any("run 'fast'" in w for w in rf.warnings)
    # overrides, as the CLI's --points and --model
    assert ps.run(f, points=11, model="approx").to_report() == cli_json("run", str(f), "--points", "11", "--model", "approx")


def test_run_contact_and_initial_radius_with_segments(cli_json, tmp_path):
    c = ps.Contact(load="100mN")
    r = ps.run([ps.Slide("10s", "20um/s")], contact=c, initial_radius="80um", points=21)
    f = tmp_path / "c.toml"
    f.write_text(
        'points = 21\ninitial_radius = "80um"\n[probe]\nload = "100mN"\n'
        '[[segment]]\nkind = "slide"\nduration = "10s"\nvelocity = "20um/s"\n'
    )
    assert r.to_report() == cli_json("run", str(f))


def test_run_toml_errors_name_file_line_and_key(tmp_path):
    # TOML syntax errors have their line (tomllib's); the schema's errors say where
    # the value stands in the document's dict (the line is gone once it is a dict)
    with pytest.raises(ps.InvalidInputError, match=r"^<toml>:1: .*array declaration"):
        ps.run(toml="[[segment]\n")
    with pytest.raises(ps.InvalidInputError, match=r"^<toml>: segment\[0\]\.kind: .*velocity"):
        ps.run(toml='[[segment]]\nkind = "slide"\nduration = "5s"\n')
    with pytest.raises(ps.InvalidInputError, match=r"duraton"):
        ps.run(toml='[[segment]]\nkind = "hold"\nduraton = "5s"\n')
    f = tmp_path / "bad.toml"
    f.write_text('[[segment]]\nkind = "hold"\nduration = "5mm"\n')
    with pytest.raises(ps.InvalidInputError, match=r"bad.toml: segment\[0\]\.duration: 'duration': .*a time"):
        ps.run(f)
    with pytest.raises(ps.InvalidInputError, match="no experiment file"):
        ps.run(tmp_path / "missing.toml")
    # a path holding "=" is still a path when the file exists
    odd = tmp_path / "t_sta=1s.toml"
    odd.write_text('[[segment]]\nkind = "hold"\nduration = "1s"\n')
    assert len(ps.run(str(odd))["run"]) == 301
    with pytest.raises(ps.InvalidInputError, match="unknown model"):
        ps.run(toml='model = "elastic"\n[[segment]]\nkind = "hold"\nduration = "5s"\n')
    with pytest.raises(ps.InvalidInputError, match="steady_radius"):
        ps.run(toml='steady_radius = "120um"\n[[segment]]\nkind = "hold"\nduration = "5s"\n')
    with pytest.raises(ps.InvalidInputError, match="contact"):
        ps.run(f, contact=ps.Contact())
    with pytest.raises(ps.InvalidInputError):
        ps.run(ps.Protocol([ps.Hold(1)]), toml="x = 1")


def test_segments_validate_their_arguments():
    assert ps.Hold("2min").duration == 120.0
    assert ps.Slide("1s", "45um/s").velocity == pytest.approx(45e-6, rel=1e-15)
    assert ps.LoadStep("300mN").load == pytest.approx(0.3, rel=1e-15)
    for bad in (
        lambda: ps.Hold(0),
        lambda: ps.Hold("-1s"),
        lambda: ps.Hold("5mm"),
        lambda: ps.Hold(float("nan")),
        lambda: ps.Slide("1s", 0),
        lambda: ps.Slide("1s", "5N"),
        lambda: ps.LoadStep("-1N"),
        lambda: ps.Hold(1, load=0),
        lambda: ps.Protocol([]),
        lambda: ps.Protocol([ps.LoadStep(1)]),
        lambda: ps.Protocol(["hold"]),
        lambda: ps.Protocol(3),
        lambda: ps.Protocol([ps.Hold(1)], contact="paper"),
        lambda: ps.Protocol([ps.Hold(1)], initial_radius="-1um"),
        lambda: ps.run(None),
        lambda: ps.run({}),
        lambda: ps.run([ps.Hold(1)], points=1),
        lambda: ps.run([ps.Hold(1)], model="elastic"),
        lambda: ps.run([ps.Hold(1)], steady_radius="1um"),
        lambda: ps.run(ps.Protocol([ps.Hold(1)]), contact=ps.Contact()),
        lambda: ps.run({1: [ps.Hold(1)]}),
    ):
        with pytest.raises(ps.InvalidInputError):
            bad()
    with pytest.raises(ps.InvalidInputError, match="Slide.velocity"):
        ps.Slide("1s", "fast")


# ------------------------------------------------------------------ field


FIELD_CASES = [
    ({"pe0": 6.0}, ["--pe0", "6"]),
    ({"pe0": 0.5, "points": 11}, ["--pe0", "0.5", "--points", "11"]),
    ({"velocity": "45um/s"}, ["--velocity", "45um/s"]),
    ({"pe0": 6.0, "abar": 0.98}, ["--pe0", "6", "--abar", "0.98"]),
    ({"pe0": 3.0, "abar": 0.9, "abar_dot": 0.2, "zeta": 0.8, "points": 21}, ["--pe0", "3", "--abar", "0.9", "--abar-dot", "0.2", "--zeta", "0.8", "--points", "21"]),
    ({"pe0": 6.0, "grid": 12}, ["--pe0", "6", "--grid", "12"]),
    ({"pe0": 8.0, "abar": 0.9, "grid": (15, 7)}, ["--pe0", "8", "--abar", "0.9", "--grid", "15x7"]),
    ({"pe0": 6.0, "config": ps.NumericalConfig(edge_scope="axis")}, ["--pe0", "6", "--edge-scope", "axis"]),
]


@pytest.mark.parametrize("kwargs, args", FIELD_CASES)
def test_field_matches_cli_json_and_csv_exactly(cli, cli_json, kwargs, args):
    f = ps.field(**kwargs)
    assert f.to_report() == cli_json("field", *args)
    p = cli("field", *args)
    _, cols = parse_csv(p.stdout)
    df = f.to_pandas()
    assert list(df.columns) == list(cols)
    for k, v in cols.items():
        assert df[k].tolist() == v, k
    assert f.warnings == stderr_warnings(p)
    assert_no_nan(f)


def test_field_of_the_steady_circle_is_the_closed_form():
    # Pe0 <= 1: steady circle ā = 1, ζ = 1, all α_n = 0 (MODEL.md §4), so along
    # y = 0 (r̄ cosθ = x̄): p̄ = Pe0 x̄ (1 − x̄²), elastic ā²(1 − x̄²), σ̄ = p̄ + elastic
    pe0 = 0.7
    f = ps.field(pe0, points=41)
    assert f.abar == pytest.approx(1.0, abs=1e-12) and f.zeta == 1.0 and f.abar_dot == 0.0
    x = f.x
    np.testing.assert_allclose(x, np.linspace(-1, 1, 41), atol=1e-15)
    np.testing.assert_allclose(f.pressure, pe0 * x * (1 - x**2), atol=1e-10)
    np.testing.assert_allclose(f.elastic, 1 - x**2, atol=1e-12)
    np.testing.assert_allclose(f.stress, f.pressure + f.elastic, atol=1e-15)
    assert "steady" in f.what


def test_field_grid_layout():
    f = ps.field(6.0, grid=(9, 5))
    assert f.shape == (5, 9) and f.x.size == 9 and f.y.size == 5 and f.inside.dtype == bool
    p = f.pressure.reshape(f.shape)
    assert (p[~f.inside.reshape(f.shape)] == 0).all()
    assert f.y[0] == -1.0 and f.y[-1] == 1.0


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({}, "pe0"),
        ({"pe0": 1.0, "velocity": "1um/s"}, "pe0"),
        ({"pe0": -1.0}, "pe0"),
        ({"pe0": 101.0}, "pe0"),
        ({"pe0": float("nan")}, "pe0"),
        ({"pe0": "fast"}, "pe0"),
        ({"velocity": "2m/s"}, "velocity"),
        ({"velocity": "5N"}, "velocity"),
        ({"pe0": 6.0, "abar": 0.0}, "abar"),
        ({"pe0": 6.0, "abar": 11.0}, "abar"),
        ({"pe0": 6.0, "abar": 0.9, "zeta": 0.5}, "abar_dot"),
        ({"pe0": 6.0, "abar": 0.9, "abar_dot": 0.1}, "zeta"),
        ({"pe0": 6.0, "abar_dot": 0.1, "zeta": 0.5}, "abar_dot"),
        ({"pe0": 6.0, "abar": 0.9, "abar_dot": 0.1, "zeta": 1.5}, "zeta"),
        ({"pe0": 6.0, "points": 1}, "points"),
        ({"pe0": 6.0, "points": 10.5}, "points"),
        ({"pe0": 6.0, "grid": 1}, "grid"),
        ({"pe0": 6.0, "grid": (3, 4, 5)}, "grid"),
        ({"pe0": 6.0, "grid": "10"}, "grid"),
        ({"pe0": 6.0, "config": "axis"}, "config"),
    ],
)
def test_field_bad_input_names_the_argument(kwargs, name):
    with pytest.raises(ps.InvalidInputError, match=name):
        ps.field(**kwargs)


# ------------------------------------------------------------------ stiction map


@pytest.mark.parametrize(
    "kwargs, args",
    [
        ({}, []),
        ({"pe0": [0, 7, 30, 59]}, None),
        ({"static_time": "10s"}, ["--static-time", "10s"]),
        ({"static_time": 0.0}, ["--static-time", "0"]),
        ({"contact": ps.Contact(load="100mN"), "static_time": "30s"}, ["--load", "100mN", "--static-time", "30s"]),
        ({"config": ps.NumericalConfig(edge_scope="axis")}, ["--edge-scope", "axis"]),
    ],
)
def test_stiction_map_matches_cli_json_and_csv_exactly(cli, cli_json, kwargs, args):
    if args is None:  # some points of the CLI's own grid, fed back: the same digits
        full = cli_json("stiction-map")
        expected = [full["points"][i] for i in kwargs["pe0"]]
        got = ps.stiction_map([row["pe0"] for row in expected]).to_report()
        assert got == {"context": full["context"], "points": expected}
        return
    m = ps.stiction_map(**kwargs)
    assert m.to_report() == cli_json("stiction-map", *args)
    _, cols = parse_csv(cli("stiction-map", *args).stdout)
    assert_columns_equal(m.to_dict(), cols)


def test_stiction_map_cavitation_matches_the_cli(cli, cli_json):
    args = ["--pe0", "2:14", "--points", "4", "--static-time", "30s", "--cavitation"]
    expected = cli_json("stiction-map", *args)
    m = ps.stiction_map([row["pe0"] for row in expected["points"]], static_time="30s", cavitation=True)
    assert m.to_report() == expected
    _, cols = parse_csv(cli("stiction-map", *args).stdout)
    assert_columns_equal(m.to_dict(), cols)
    assert list(m.to_pandas().columns) == list(cols)
    # the SI's rear is in tension at Pe0 = 14, the stress in MPa on the paper's scale
    assert m.min_stress_bar[-1] < 0
    scale = ps.Contact().pressure_scale
    assert math.isclose(m.min_stress_mpa[-1], m.min_stress_bar[-1] * scale * 1e-6, rel_tol=1e-15)
    assert "min_stress_bar" not in ps.stiction_map([6.0]).to_dict()
    with pytest.raises(ps.InvalidInputError, match="cavitation"):
        ps.stiction_map([6.0], cavitation=1)


def test_column_lists_are_the_cli_csv_headers(cli):
    """The Python column lists come from the library's row types, as the CLI's."""
    from poroslide._maps import _CAVITATION
    from poroslide._simulate import FRICTION_COLUMNS, SAMPLE_COLUMNS

    _, cols = parse_csv(cli("stiction-map", "--pe0", "3:6", "--points", "2").stdout)
    assert ps.StictionMap.columns == tuple(cols)
    _, cols = parse_csv(cli("stiction-map", "--pe0", "3:6", "--points", "2", "--cavitation").stdout)
    assert ps.StictionMap.columns + _CAVITATION == tuple(cols)
    _, cols = parse_csv(cli("steady", "--pe0", "3:6", "--points", "2").stdout)
    assert ps.SteadyResult.columns[: len(cols)] == tuple(cols)
    _, cols = parse_csv(cli("slide", "--velocity", "45um/s", "--points", "3").stdout)
    assert SAMPLE_COLUMNS == tuple(cols)
    law = ["--interfacial-stress", "20kPa"]
    _, cols = parse_csv(cli("slide", "--velocity", "45um/s", "--points", "3", *law).stdout)
    i = SAMPLE_COLUMNS.index("ft_n") + 1
    assert SAMPLE_COLUMNS[:i] + FRICTION_COLUMNS + SAMPLE_COLUMNS[i:] == tuple(cols)


def test_stiction_map_cli_ranges(cli_json):
    expected = cli_json("stiction-map", "--pe0", "2:12", "--points", "23", "--static-time", "5s")
    m = ps.stiction_map([row["pe0"] for row in expected["points"]], static_time="5s")
    assert m.to_report() == expected
    # the map says what it is for
    c = ps.Contact()
    assert m.context["setup"]["radius_m"] == 0.0259 and m.context["scales"]["tau_s"] == c.tau
    assert m.context["static_time_s"] == 5.0 and "friction" not in m.context


def test_stiction_map_closed_forms():
    c = ps.Contact()
    t_sta = 8.0
    m = ps.stiction_map(np.linspace(0.2, 14, 40), static_time=t_sta)
    a_i = None
    for i, p in enumerate(m.pe0):
        a_s = m.steady_abar[i]
        t_c = m.critical_static_time_bar[i]
        if p <= 1:
            # no peak possible below Pe0 = 1 (MODEL.md §8)
            assert t_c is None and m.critical_static_time_s[i] is None and m.peak[i] is False
            assert a_s == pytest.approx(1.0, abs=1e-12)
            continue
        # t_c/τ = artanh(ā_s²) − ā_s² (MODEL.md §8), evaluated in numpy
        assert t_c == pytest.approx(np.arctanh(a_s**2) - a_s**2, rel=1e-12)
        assert m.critical_static_time_s[i] == t_c * c.tau
        assert m.peak[i] == (t_sta / c.tau > t_c)
        a_i = m.initial_abar[i]
        assert np.arctanh(a_i**2) - a_i**2 == pytest.approx(t_sta / c.tau, rel=1e-9)
        if m.peak[i]:
            assert m.peak_over_steady[i] == pytest.approx((a_i / a_s) ** 4.5, rel=1e-13)
        else:
            assert m.peak_over_steady[i] == 1.0
    assert a_i is not None
    assert m.velocity_m_per_s.tolist() == (m.pe0 * c.a0 / c.tau).tolist()


def test_stiction_map_chunks_are_exact_and_order_is_kept():
    x = np.linspace(0.5, 15, 50)
    m = ps.stiction_map(x)
    rng = np.random.default_rng(3)
    perm = rng.permutation(50)
    mp = ps.stiction_map(x[perm])
    np.testing.assert_array_equal(mp.steady_abar, m.steady_abar[perm])
    for i in range(0, 50, 7):
        one = ps.stiction_map(x[i : i + 1])
        assert one.steady_abar[0] == m.steady_abar[i]
        assert one.critical_static_time_bar[0] == m.critical_static_time_bar[i]


def test_stiction_map_inputs():
    m = ps.stiction_map(6.0)
    assert len(m) == 1 and m.static_time_s == [None] and m.peak == [None]
    assert len(ps.stiction_map([])) == 0
    ref = ps.stiction_map([2.0, 6.0])
    for values in ([2, 6], (2.0, 6.0), np.array([2.0, 6.0], dtype=np.float32), np.array([[2.0], [6.0]]), np.array([2.0, 0, 6.0])[::2]):
        assert ps.stiction_map(values) == ref
    for bad in ([float("nan")], [-1.0], [101.0], ["a"], [True]):
        with pytest.raises(ps.InvalidInputError, match="pe0"):
            ps.stiction_map(bad)
    with pytest.raises(ps.InvalidInputError, match="static_time"):
        ps.stiction_map([2.0], static_time="-1s")
    with pytest.raises(ps.InvalidInputError, match="contact"):
        ps.stiction_map([2.0], contact=1)


# ------------------------------------------------------------------ figures


def test_figures_quick_match_the_cli_files(cli, tmp_path):
    ours, theirs = tmp_path / "py", tmp_path / "cli"
    paths = ps.figures(ours, quick=True, data=True)
    cli("figures", "--quick", "--data", "--out", str(theirs))
    assert all(isinstance(p, pathlib.Path) and p.is_file() for p in paths)
    assert sorted(p.name for p in paths) == sorted(p.name for p in theirs.iterdir())
    for p in paths:
        assert p.parent == ours
        # PNG, SVG, CSV and the index: byte-identical to the CLI's
        assert p.read_bytes() == (theirs / p.name).read_bytes(), p.name


def test_figures_bad_input(tmp_path):
    with pytest.raises(ps.InvalidInputError, match="out_dir"):
        ps.figures(3)
    with pytest.raises(ps.InvalidInputError, match="quick"):
        ps.figures(tmp_path, quick="yes")
    for dpi in (10, 601, 150.5, True, "200"):
        with pytest.raises(ps.InvalidInputError, match="dpi"):
            ps.figures(tmp_path, quick=True, dpi=dpi)
    blocker = tmp_path / "file"
    blocker.write_text("x")
    with pytest.raises(OSError):
        ps.figures(blocker / "sub", quick=True)


# ------------------------------------------------------------------ bad input, failures


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"velocity": "5N"}, "velocity"),
        ({"velocity": -1e-6}, "velocity"),
        ({"velocity": 0}, "velocity"),
        ({"velocity": float("inf")}, "velocity"),
        ({"velocity": True}, "velocity"),
        ({"static_time": "-1s"}, "static_time"),
        ({"static_time": "3mm"}, "static_time"),
        ({"initial_radius": 0}, "initial_radius"),
        ({"static_time": 1, "initial_radius": "100um"}, "static_time"),
        ({"duration": 0}, "duration"),
        ({"points": 1}, "points"),
        ({"points": 2.5}, "points"),
        ({"points": 10**8}, "points"),
        ({"model": "elastic"}, "model"),
        ({"model": 3}, "model"),
        ({"steady_radius": "128um"}, "steady_radius"),
        ({"model": "approx", "steady_radius": "-1um"}, "steady_radius"),
        ({"config": "axis"}, "config"),
    ],
)
def test_slide_bad_input_names_the_argument(kwargs, name):
    with pytest.raises(ps.InvalidInputError, match=name):
        ps.slide(**kwargs)


def test_bad_contact_and_indent_input():
    with pytest.raises(ps.InvalidInputError, match="contact"):
        ps.slide("paper")
    with pytest.raises(ps.InvalidInputError, match="contact"):
        ps.indent(1.0)
    with pytest.raises(ps.InvalidInputError, match="duration"):
        ps.indent(duration="-5s")
    with pytest.raises(ps.InvalidInputError, match="initial_radius"):
        ps.indent(initial_radius="-5um")
    with pytest.raises(ps.InvalidInputError, match="velocity"):
        ps.describe(velocity="0um/s")


def test_no_admissible_shape_is_raised_with_where(cli):
    # ā = 1 at Pe0 = 15 is beyond the SI's shape family (MODEL.md §10)
    with pytest.raises(ps.NoAdmissibleShapeError) as e:
        ps.field(15.0, abar=1.0)
    assert e.value.pe0 == 15.0 and e.value.abar == 1.0
    with pytest.raises(ps.NoAdmissibleShapeError) as e:
        ps.slide(velocity="150um/s", static_time="60s")
    assert e.value.pe0 == pytest.approx(20.652173913043477) and 0.99 < e.value.abar < 1
    assert "segment 1" in str(e.value)
    assert cli("slide", "--velocity", "150um/s", "--static-time", "60s", check=False).returncode == 2
    with pytest.raises(ps.NoAdmissibleShapeError, match="run 'run'"):
        ps.run([ps.Slide("10s", "200um/s")], initial_radius="138um")
    # an edge scope on the axis admits it (the CLI's hint)
    r = ps.slide(velocity="150um/s", static_time="60s", config=ps.NumericalConfig(edge_scope="axis"), points=11)
    assert r.summary["kind"] == "overshoot"
    assert pickle.loads(pickle.dumps(e.value)).pe0 == e.value.pe0


# ------------------------------------------------------------------ pickle, threads


def test_pickle_round_trips():
    objects = [
        ps.slide(velocity="45um/s", static_time="10s", points=11),
        ps.indent(points=11),
        ps.run(PYTHON_PROTOCOL, points=21),
        ps.field(6.0, points=11),
        ps.field(6.0, grid=5),
        ps.stiction_map([0.5, 6.0], static_time="5s"),
        ps.Hold("5s"),
        ps.Hold("5s", load="100mN"),
        ps.Slide("5s", "10um/s"),
        ps.LoadStep("300mN"),
        ps.Protocol(PYTHON_PROTOCOL, ps.Contact(load="100mN"), "50um"),
    ]
    for obj in objects:
        back = pickle.loads(pickle.dumps(obj))
        assert back == obj and type(back) is type(obj)
    r = objects[0]
    back = pickle.loads(pickle.dumps(r))
    assert back.summary == r.summary and back.warnings == r.warnings and back.to_report() == r.to_report()
    rr = pickle.loads(pickle.dumps(objects[2]))
    assert rr.to_report() == objects[2].to_report()
    assert ps.run(pickle.loads(pickle.dumps(objects[-1])), points=11) == ps.run(objects[-1], points=11)


def test_results_compare_by_value():
    a = ps.slide(velocity="45um/s", static_time="10s", points=11)
    assert a == ps.slide(velocity="45um/s", static_time="10s", points=11)
    assert a != ps.slide(velocity="45um/s", static_time="11s", points=11)
    assert ps.Hold(5) == ps.Hold("5s") and ps.Hold(5) != ps.Slide(5, 1e-6)


def test_four_threads_equal_serial_calls():
    jobs = [
        lambda: ps.slide(velocity="45um/s", static_time="20s", points=61),
        lambda: ps.slide(velocity="30um/s", static_time="5s", points=61, model="approx"),
        lambda: ps.slide(velocity="60um/s", initial_radius="130um", points=61, config=ps.NumericalConfig(edge_scope="axis")),
        lambda: ps.run(PYTHON_PROTOCOL, points=61),
        lambda: ps.stiction_map(np.linspace(0.5, 15, 40), static_time="10s"),
        lambda: ps.field(6.0, grid=30),
        lambda: ps.indent(points=101),
        lambda: ps.run(EXAMPLES[0]),
    ]
    serial = [job() for job in jobs]
    with ThreadPoolExecutor(max_workers=4) as pool:
        for _ in range(2):
            futures = [pool.submit(job) for job in jobs for _ in range(2)]
            results = [f.result() for f in futures]
            for k, r in enumerate(results):
                assert r == serial[k // 2], k


def test_docstring_examples_run():
    import doctest

    from poroslide import _maps, _simulate

    results = [doctest.testmod(m, optionflags=doctest.ELLIPSIS) for m in (_simulate, _maps)]
    assert sum(r.attempted for r in results) >= 8 and all(r.failed == 0 for r in results)


def test_stiction_map_is_interrupted_by_ctrl_c():
    import os
    import signal
    import threading
    import time

    x = np.linspace(0.5, 15, 40000)  # a few seconds of work
    timer = threading.Timer(0.2, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            ps.stiction_map(x)
    finally:
        timer.cancel()
    assert time.monotonic() - start < 1.5
    # and the next call is unaffected
    assert ps.stiction_map([6.0]) == ps.stiction_map(np.array([6.0]))


def test_free_line_model_matches_the_cli(cli_json):
    # MODEL.md §10, the CLI's --model free (a short, cheap run: Pe0 = 2.75)
    args = ["slide", "--velocity", "20um/s", "--static-time", "20s", "--duration", "10s", "--points", "6", "--model", "free"]
    expected = cli_json(*args)
    got = ps.slide(velocity="20um/s", static_time="20s", duration="10s", points=6, model="free")
    assert got.to_report() == expected
