"""ps.fit_* and ps.synth_* against the CLI (identical JSON and CSV digits), parameter
recovery, an independent scipy cross-check of the indentation fit, bad input,
pickling, threads, and Ctrl-C during long model fits."""

import csv
import io
import math
import os
import pickle
import signal
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

import poroslide as ps

ROOT = Path(__file__).resolve().parents[3]
CAMPAIGN = ROOT / "examples" / "campaign" / "campaign.toml"


def read_cli_csv(text):
    """Columns of a CSV written by the CLI, every cell parsed by float() (exact)."""
    rows = [line for line in text.splitlines() if line and not line.startswith("#")]
    reader = csv.reader(io.StringIO("\n".join(rows)))
    header = next(reader)
    cols = {h: [] for h in header}
    for row in reader:
        for h, v in zip(header, row):
            cols[h].append(v)
    return header, cols


@pytest.fixture(scope="module")
def data(cli, tmp_path_factory):
    """Data files written by `poroslide synth`, in a directory of their own."""
    d = tmp_path_factory.mktemp("fitdata")
    files = {
        "ind": ["indentation", "--noise", "0.3um"],
        "ind_off": ["indentation", "--time-offset", "2s", "--seed", "4"],
        "ind_lab": ["indentation", "--load", "100mN", "--seed", "5"],
        "tr": ["transient", "--force-noise", "0.2mN"],
        "tr_over": ["transient", "--seed", "3", "--initial-radius", "140um", "--force-noise", "0.3mN"],
        "slide": ["sliding", "--points", "60", "--duration", "30s", "--force-noise", "0.5mN"],
    }
    for name, args in files.items():
        cli("synth", *args, "--out", str(d / f"{name}.csv"))
    # a lab-style file: minutes and micrometres, semicolons and decimal commas
    ind = ps.read_series(d / "ind_lab.csv")
    with open(d / "lab.csv", "w") as f:
        f.write("# lab export\nTime (min);Radius (µm)\n")
        for t, a in zip(ind.t, ind.a):
            f.write(f"{repr(float(t / 60)).replace('.', ',')};{repr(float(a * 1e6)).replace('.', ',')}\n")
    return d


# ---- Python == CLI --json, each fit kind ---------------------------------------------


def test_indentation_matches_cli_json_exactly(cli_json, data):
    f = str(data / "ind.csv")
    assert ps.fit_indentation(file=f, load="200mN").to_dict() == cli_json("fit", "indentation", f, "--load", "200mN")


def test_indentation_options_match_cli_json_exactly(cli_json, data):
    f = str(data / "ind_off.csv")
    expected = cli_json(
        "fit", "indentation", f, "--load", "0.2N", "--radius", "25.9mm", "--thickness", "1.5um", "--fit-time-offset"
    )
    got = ps.fit_indentation(file=f, load=0.2, radius=0.0259, thickness=1.5e-6, fit_time_offset=True)
    assert got.to_dict() == expected
    assert got.fitted == ("a0", "tau", "time_offset")
    assert got.param_names == ("a0", "tau", "time_offset", "modulus", "mobility")


def test_column_and_unit_options_match_cli(cli_json, data):
    f = str(data / "lab.csv")
    expected = cli_json("fit", "indentation", f, "--load", "100mN")
    assert ps.fit_indentation(file=f, load="100mN").to_dict() == expected
    # the same file read with explicit columns and units
    args = ["--time-column", "time", "--time-unit", "min", "--radius-column", "radius", "--radius-unit", "um"]
    expected = cli_json("fit", "indentation", f, "--load", "100mN", *args)
    got = ps.fit_indentation(
        file=f, load="100mN", time_column="time", time_unit="min", radius_column="radius", radius_unit="um"
    )
    assert got.to_dict() == expected
    # and through read_series (the values are the file's, in SI)
    s = ps.read_series(f, time_column="time", time_unit="min", radius_column="radius", radius_unit="um")
    assert ps.fit_indentation(s, load="100mN").to_dict() == expected


def test_transient_matches_cli_json_exactly(cli_json, data):
    f = str(data / "tr.csv")
    assert ps.fit_transient(file=f).to_dict() == cli_json("fit", "transient", f)
    expected = cli_json("fit", "transient", f, "--tau", "19s", "--a0", "138um")
    got = ps.fit_transient(file=f, tau="19s", a0="138um")
    assert got.to_dict() == expected
    assert got.extra["transient"] == "undershoot"
    assert got.extra["predicted_relaxation_time_s"] == expected["predicted_relaxation_time_s"]
    fixed = ps.fit_transient(file=f, initial_radius="110um")
    assert fixed.to_dict() == cli_json("fit", "transient", f, "--initial-radius", "110um")
    # a fixed initial radius is context, not an estimate
    assert "initial_radius" not in fixed.params and fixed.fixed["initial_radius_m"] == 110e-6
    assert fixed.covariance.shape == (2, 2)


def test_power_law_matches_cli_json_exactly(cli_json, data):
    files = [str(data / "tr.csv"), str(data / "tr_over.csv")]
    assert ps.fit_power_law(files).to_dict() == cli_json("fit", "power-law", *files)
    expected = cli_json("fit", "power-law", *files, "--steady-from", "30s")
    got = ps.fit_power_law([ps.read_series(f, need_force=True) for f in files], steady_from="30s")
    assert got.to_dict() == expected
    expected = cli_json("fit", "power-law", files[0], "--steady-radius", "128um", "--steady-force", "30mN")
    assert ps.fit_power_law(files[0], steady_radius="128um", steady_force=0.03).to_dict() == expected


def test_sliding_matches_cli_json_exactly(cli_json, data):
    f = str(data / "slide.csv")
    base = ["--load", "200mN", "--velocity", "45um/s", "--static-time", "5s"]
    got = ps.fit_sliding(file=f, load="200mN", velocity="45um/s", static_time="5s")
    assert got.to_dict() == cli_json("fit", "sliding", f, *base)
    assert got.fitted == ("modulus", "mobility")
    expected = cli_json("fit", "sliding", f, *base, "--fit-force", "--fit-edge-band", "--start-modulus", "25MPa")
    got = ps.fit_sliding(
        file=f, load="200mN", velocity="45um/s", static_time="5s", fit_force=True, fit_edge_band=True,
        start_modulus="25MPa",
    )
    assert got.to_dict() == expected
    assert got.fitted == ("modulus", "mobility", "edge_band", "friction_prefactor")
    assert got.start["modulus"] == 25e6 and got.start["friction_prefactor"] == 1.0


def test_sliding_solver_and_time_options_match_cli(cli_json, data):
    f = str(data / "slide.csv")
    base = ["--load", "200mN", "--velocity", "45um/s", "--static-time", "5s"]
    extra = ["--harmonics", "20", "--edge-band", "0.012", "--edge-scope", "axis", "--time-column", "t_tot_s"]
    expected = cli_json("fit", "sliding", f, *base, *extra)
    got = ps.fit_sliding(
        file=f, load="200mN", velocity="45um/s", static_time="5s", harmonics=20, edge_band=0.012,
        edge_scope="axis", time_column="t_tot_s",
    )
    assert got.to_dict() == expected
    assert got.fixed["edge_band"] == 0.012


def test_campaign_file_matches_cli_json_exactly(cli_json):
    assert ps.fit_campaign(CAMPAIGN).to_dict() == cli_json("fit", "campaign", str(CAMPAIGN))
    expected = cli_json("fit", "campaign", str(CAMPAIGN), "--fit-force")
    got = ps.fit_campaign(str(CAMPAIGN), fit_force=True)
    assert got.to_dict() == expected
    assert got.summary["rms_residual_force_n"] == expected["rms_residual_force_n"]
    assert [w["run"] for w in got.window] == [r["run"] for r in expected["runs"] if r["quantity"] == "a_m"]


def test_campaign_residuals_match_cli_csv(cli, tmp_path):
    out = tmp_path / "res.csv"
    cli("fit", "campaign", str(CAMPAIGN), "--residuals", str(out))
    header, cols = read_cli_csv(out.read_text())
    frame = ps.fit_campaign(CAMPAIGN).to_pandas()
    assert list(frame.columns) == header
    assert list(frame["run"]) == cols["run"] and list(frame["quantity"]) == cols["quantity"]
    for k in ("x", "observed", "fitted", "residual"):
        np.testing.assert_array_equal(frame[k].to_numpy(), np.array([float(v) for v in cols[k]]), err_msg=k)


def test_campaign_from_python_runs_equals_the_file(cli_json):
    d = CAMPAIGN.parent
    runs = [
        ps.CampaignRun.indentation(d / "indent_200mN.csv", load="200mN", name="indent_200mN.csv"),
        ps.CampaignRun.sliding(
            ps.read_series(d / "slide_200mN_45um_s.csv"), load="200mN", velocity="45um/s", static_time="3s",
            name="slide_200mN_45um_s.csv",
        ),
        ps.CampaignRun(
            str(d / "slide_100mN_10um_s.csv"), "sliding", 0.1, velocity=10e-6, static_time=10.0,
            name="slide_100mN_10um_s.csv",
        ),
    ]
    expected = cli_json("fit", "campaign", str(CAMPAIGN))
    assert ps.fit_campaign(runs=runs, thickness="1.5um", radius="25.9mm").to_dict() == expected
    # a file's runs followed by Python runs: the same fit as all of them in Python
    extra = ps.CampaignRun.indentation(
        ps.read_series(d / "indent_200mN.csv"), load="200mN", name="again"
    )
    mixed = ps.fit_campaign(CAMPAIGN, [extra])
    assert mixed.to_dict() == ps.fit_campaign(runs=runs + [extra]).to_dict()
    assert [r["run"] for r in mixed.runs][-1] == "again"


# ---- synth == CLI ----------------------------------------------------------------------


@pytest.mark.parametrize(
    "args, make",
    [
        (["indentation"], lambda: ps.synth_indentation()),
        (
            ["indentation", "--load", "100mN", "--time-offset", "3s", "--seed", "9", "--points", "50",
             "--duration", "30s", "--noise", "1um", "--radius", "20mm", "--thickness", "2um"],
            lambda: ps.synth_indentation(
                load="100mN", time_offset="3s", seed=9, points=50, duration="30s", noise="1um",
                film=ps.Film.from_spec(thickness="2um"), radius="20mm",
            ),
        ),
        (["transient"], lambda: ps.synth_transient()),
        (
            ["transient", "--force-noise", "1mN", "--initial-radius", "140um", "--steady-radius", "120um",
             "--relaxation-time", "5s", "--steady-force", "20mN", "--duration", "20s", "--points", "77",
             "--seed", "2"],
            lambda: ps.synth_transient(
                force_noise="1mN", initial_radius="140um", steady_radius="120um", relaxation_time="5s",
                steady_force="20mN", duration="20s", points=77, seed=2,
            ),
        ),
        (["sliding", "--points", "40"], lambda: ps.synth_sliding(points=40)),
        (
            ["sliding", "--points", "30", "--harmonics", "20", "--edge-band", "0.02", "--force-noise", "1mN",
             "--velocity", "10um/s", "--modulus", "20MPa", "--static-time", "12s", "--load", "150mN"],
            lambda: ps.synth_sliding(
                points=30, harmonics=20, edge_band=0.02, force_noise="1mN", velocity="10um/s",
                film=ps.Film.from_spec(modulus="20MPa"), static_time="12s", load="150mN",
            ),
        ),
    ],
)
def test_synth_matches_cli_csv_exactly(cli, args, make):
    header, cols = read_cli_csv(cli("synth", *args).stdout)
    got = make()
    assert list(got.data) == header
    for k in header:
        np.testing.assert_array_equal(got.data[k], np.array([float(v) for v in cols[k]]), err_msg=k)


def test_synth_to_csv_reads_back_identically(tmp_path, cli_json):
    s = ps.synth_sliding(points=25, force_noise="0.5mN", seed=11)
    path = tmp_path / "s.csv"
    s.to_csv(path)
    back = ps.read_series(path, need_force=True)
    np.testing.assert_array_equal(back.t, s.t_sli_s)
    np.testing.assert_array_equal(back.a, s.a_m)
    np.testing.assert_array_equal(back.ft, s.ft_n)
    # the CLI fits the Python-written file exactly as Python fits the arrays
    expected = cli_json("fit", "sliding", str(path), "--load", "200mN", "--velocity", "45um/s", "--static-time", "5s")
    got = ps.fit_sliding(s.series(name=str(path)), load="200mN", velocity="45um/s", static_time="5s")
    assert got.to_dict() == expected


# ---- parameter recovery ---------------------------------------------------------------


def covers(fit, name, truth):
    lo, hi = fit.ci95[name]
    return lo <= truth <= hi


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_indentation_recovers_the_truth(seed):
    contact = ps.Contact(ps.Film.from_spec(modulus="20MPa"), load="150mN")
    s = ps.synth_indentation(contact, seed=seed, noise="0.5um", time_offset="1.5s")
    fit = ps.fit_indentation(s.series(), load="150mN", fit_time_offset=True)
    truth = s.truth
    assert covers(fit, "a0", truth["a0_m"]) and covers(fit, "tau", truth["tau_s"])
    assert covers(fit, "time_offset", truth["time_offset_s"])
    assert covers(fit, "modulus", truth["modulus_pa"]) and covers(fit, "mobility", truth["mobility_m4_per_n_s"])


@pytest.mark.parametrize("seed", [1, 2])
def test_transient_recovers_the_truth(seed):
    s = ps.synth_transient(seed=seed, initial_radius="140um")
    fit = ps.fit_transient(s.t, s.a)
    assert fit.extra["transient"] == "overshoot"
    for name in ("steady_radius", "relaxation_time", "initial_radius"):
        assert covers(fit, name, s.truth[f"{name}_m" if name != "relaxation_time" else "relaxation_time_s"]), name


def test_sliding_recovers_the_truth():
    film = ps.Film.from_spec(modulus="33MPa", mobility="1.3e-17")
    s = ps.synth_sliding(film=film, points=50, duration="40s", seed=5, force_noise="0.5mN")
    fit = ps.fit_sliding(s.t, s.a, load="200mN", velocity="45um/s", static_time="5s")
    assert covers(fit, "modulus", film.modulus) and covers(fit, "mobility", film.mobility)
    assert covers(fit, "a0", s.truth["a0_m"]) and covers(fit, "tau", s.truth["tau_s"])
    # with the friction force too; started near the truth (from the PDMA film's
    # default start, a(t) and Ft(t) together fall into another minimum, E ≈ 20 MPa)
    fit = ps.fit_sliding(
        s.t, s.a, s.ft, load="200mN", velocity="45um/s", static_time="5s", fit_force=True,
        start_modulus="30MPa", start_mobility="1.4e-17",
    )
    assert covers(fit, "modulus", film.modulus) and covers(fit, "mobility", film.mobility)
    assert covers(fit, "friction_prefactor", 1.0)


def test_power_law_recovers_nine_halves():
    runs = [ps.synth_transient(seed=k, initial_radius=r, noise="0.2um", force_noise="0.1mN").series(name=f"r{k}")
            for k, r in enumerate(["100um", "140um"])]
    fit = ps.fit_power_law(runs)
    assert covers(fit, "exponent", 4.5)
    assert fit.extra["exponent_expected"] == 4.5 and fit.extra["files"] == 2


# ---- independent cross-check: scipy.optimize.curve_fit ---------------------------------


def test_indentation_agrees_with_scipy_curve_fit():
    from scipy.optimize import brentq, curve_fit

    s = ps.synth_indentation(seed=13, noise="0.4um", points=120)
    t, a = s.t, s.a

    def abar(tbar):
        # invert P30, t̄ = artanh(ā²) − ā² (MODEL.md §5)
        if tbar <= 0:
            return 0.0
        return brentq(lambda x: math.atanh(x * x) - x * x - tbar, 1e-12, 1 - 1e-16, xtol=1e-300, rtol=1e-15, maxiter=500)

    def model(t, a0, tau):
        return a0 * np.array([abar(ti / tau) for ti in t])

    def jac(t, a0, tau):
        ab = np.array([abar(ti / tau) for ti in t])
        rate = (ab**-4 - 1) / (2 * ab)  # P29: ā⁴ (1 + 2 ā dā/dt̄) = 1
        return np.column_stack([ab, -a0 * rate * t / tau**2])

    fit = ps.fit_indentation(t, a, load="200mN")
    p0 = [fit.params["a0"] * 1.01, fit.params["tau"] * 0.97]
    popt, pcov = curve_fit(model, t, a, p0=p0, jac=jac, method="lm", ftol=1e-15, xtol=1e-15, gtol=1e-15)
    np.testing.assert_allclose([fit.params["a0"], fit.params["tau"]], popt, rtol=1e-6)
    np.testing.assert_allclose([fit.stderr["a0"], fit.stderr["tau"]], np.sqrt(np.diag(pcov)), rtol=1e-6)
    np.testing.assert_allclose(fit.covariance[:2, :2], pcov, rtol=1e-5)
    # derived E = 4 R e0 F/(π a0⁴): perfectly anticorrelated with a0 (delta method)
    i, j = fit.param_names.index("a0"), fit.param_names.index("modulus")
    assert fit.correlation[i, j] == pytest.approx(-1.0, abs=1e-9)
    np.testing.assert_allclose(np.sqrt(np.diag(fit.covariance)), [fit.stderr[k] for k in fit.param_names], rtol=1e-15)


# ---- results ---------------------------------------------------------------------------


def test_result_fields_are_consistent(data):
    fit = ps.fit_indentation(file=data / "ind.csv", load="200mN")
    d = fit.to_dict()
    assert fit.kind == "indentation" and fit.version == ps.__version__
    assert fit.params["a0"] == d["a0_m"] and fit.stderr["tau"] == d["tau_stderr_s"]
    assert list(fit.ci95["modulus"]) == d["modulus_ci95_pa"]
    assert fit.summary["rms_residual"] == d["rms_residual_m"] and fit.summary["rms_unit"] == "m"
    assert fit.summary["degrees_of_freedom"] == d["points"] - 2
    assert fit.termination == d["termination"] and fit.iterations == d["iterations"]
    assert fit.evaluations == d["evaluations"]
    assert fit.fixed == {"thickness_m": 1.5e-6, "probe_radius_m": 0.0259, "load_n": 0.2, "fit_time_offset": False}
    assert set(fit.start) == {"a0", "tau"} and all(v > 0 for v in fit.start.values())
    w = fit.window[0]
    assert w["run"] == str(data / "ind.csv") and w["points"] == 200 and w["last_s"] == 60.0
    assert fit.context["window"] == fit.window and fit.context["version"] == ps.__version__
    # the JSON's context holds the fixed inputs, the data and the start
    c = d["context"]
    assert c["inputs"] == fit.fixed
    assert c["data"] == [{"file": str(data / "ind.csv"), "time_column": "t_s", "rows": 200}]
    assert c["start"] == {"a0_m": fit.start["a0"], "tau_s": fit.start["tau"]}
    assert "context" not in fit.extra
    r = fit.residuals
    np.testing.assert_allclose(r["residual"], r["observed"] - r["fitted"], rtol=0, atol=1e-18)
    assert fit.covariance.shape == (4, 4) and np.allclose(fit.covariance, fit.covariance.T, rtol=1e-12, atol=0)
    c = fit.correlation
    assert np.all(np.abs(c) <= 1 + 1e-12) and np.all(np.diag(c) == 1)
    frame = fit.to_pandas()
    assert list(frame.columns) == ["run", "quantity", "x", "observed", "fitted", "residual"] and len(frame) == 200
    # to_dict is a copy
    fit.to_dict()["estimates"].clear()
    assert fit.to_dict()["estimates"]


def test_pickle_round_trip(data):
    for fit in (
        ps.fit_indentation(file=data / "ind.csv", load="200mN"),
        ps.fit_transient(file=data / "tr.csv", initial_radius="110um"),
        ps.fit_sliding(file=data / "slide.csv", load="200mN", velocity="45um/s", static_time="5s"),
    ):
        back = pickle.loads(pickle.dumps(fit))
        assert back == fit
        assert back.to_dict() == fit.to_dict() and back.param_names == fit.param_names
        np.testing.assert_array_equal(back.covariance, fit.covariance)
    s = ps.synth_transient(points=20)
    assert pickle.loads(pickle.dumps(s)) == s
    series = ps.read_series(data / "slide.csv", need_force=True)
    assert pickle.loads(pickle.dumps(series)) == series


@pytest.mark.parametrize(
    "convert",
    [
        lambda x: list(x),
        lambda x: x.astype(np.float32).astype(np.float64),  # values exactly representable below
        lambda x: np.repeat(x, 2)[::2],
        lambda x: x.reshape(-1, 1),
    ],
)
def test_lists_float32_and_non_contiguous_arrays(convert):
    s = ps.synth_indentation(points=60, seed=3)
    t = s.t.astype(np.float32).astype(np.float64)
    a = s.a.astype(np.float32).astype(np.float64)
    ref = ps.fit_indentation(t, a, load="200mN")
    got = ps.fit_indentation(convert(t), convert(a), load="200mN")
    assert got.to_dict() == ref.to_dict()
    got32 = ps.fit_indentation(t.astype(np.float32), a.astype(np.float32), load="200mN")
    assert got32.to_dict() == ref.to_dict()


def test_four_threads_at_once_equal_serial(data):
    jobs = [
        lambda: ps.fit_indentation(file=data / "ind.csv", load="200mN"),
        lambda: ps.fit_transient(file=data / "tr.csv"),
        lambda: ps.fit_sliding(file=data / "slide.csv", load="200mN", velocity="45um/s", static_time="5s"),
        lambda: ps.fit_campaign(CAMPAIGN),
    ]
    serial = [job() for job in jobs]
    with ThreadPoolExecutor(4) as pool:
        parallel = list(pool.map(lambda job: job(), jobs))
        again = list(pool.map(lambda job: job(), jobs[::-1]))[::-1]
    assert parallel == serial and again == serial


# ---- errors -----------------------------------------------------------------------------


def test_constant_data_are_not_identifiable():
    t = np.arange(1.0, 60.0)
    with pytest.raises(ps.NotIdentifiableError) as e:
        ps.fit_indentation(t, np.full(t.size, 138e-6), load="200mN")
    assert "no information on tau" in str(e.value) and e.value.state
    with pytest.raises(ps.NotIdentifiableError):
        ps.fit_indentation(t, np.full(t.size, 138e-6), load="200mN", fit_time_offset=True)


def test_bad_data_file_names_file_and_line(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("# comment\nt_s,a_m\n1,1e-4\n2,1.1e-4\n3,oops\n")
    with pytest.raises(ps.DataFileError) as e:
        ps.fit_indentation(file=bad, load="200mN")
    assert e.value.file == str(bad) and e.value.line == 5 and "oops" in str(e.value)
    bad.write_text("t_s,a_m\n1,1e-4\n1,1.1e-4\n")
    with pytest.raises(ps.DataFileError) as e:
        ps.read_series(bad)
    assert e.value.line == 3
    with pytest.raises(ps.DataFileError) as e:
        ps.fit_indentation(file=tmp_path / "missing.csv", load="200mN")
    assert e.value.file == str(tmp_path / "missing.csv") and e.value.line is None
    bad.write_text("time,b\n0,1\n")
    with pytest.raises(ps.DataFileError, match="no contact radius column"):
        ps.read_series(bad)
    with pytest.raises(ps.DataFileError, match="no friction force column"):
        ps.fit_sliding(file=data_file(tmp_path), load="200mN", velocity="45um/s", static_time="5s", fit_force=True)


def data_file(tmp_path):
    p = tmp_path / "noforce.csv"
    ps.synth_indentation(points=10).to_csv(p)
    return p


def test_bad_campaign_file(tmp_path):
    toml = tmp_path / "c.toml"
    toml.write_text('thickness = "1.5um"\n[[run]]\nfile = "x.csv"\nkind = "indentation"\nload = "200mN"\n')
    with pytest.raises(ps.DataFileError) as e:
        ps.fit_campaign(toml)
    assert e.value.file == str(tmp_path / "x.csv")
    toml.write_text('thickness = "1.5um"\nbogus = 1\n')
    with pytest.raises(ps.DataFileError) as e:
        ps.fit_campaign(toml)
    # an unknown key: the schema names it (the line is gone once the TOML is a dict)
    assert e.value.file == str(toml) and e.value.line is None and "bogus" in str(e.value)
    toml.write_text('thickness = "1.5um"\n[[run]\n')
    with pytest.raises(ps.DataFileError) as e:
        ps.fit_campaign(toml)
    assert e.value.file == str(toml) and e.value.line == 2
    toml.write_text('[[run]]\nfile = "x.csv"\nkind = "indentation"\nload = "5um"\n')
    with pytest.raises(ps.DataFileError, match="load"):
        ps.fit_campaign(toml)


@pytest.mark.parametrize(
    "t, a, match",
    [
        ([1.0, 2.0, float("nan")], [1e-4, 1.1e-4, 1.2e-4], r"t\[2\]"),
        ([1.0, 2.0, 3.0], [1e-4, float("inf"), 1.2e-4], r"a\[1\]"),
        ([1.0, 2.0, 3.0], [1e-4, 1.1e-4], "lengths"),
        ([], [], "empty"),
        ([1.0, 3.0, 2.0], [1e-4, 1.1e-4, 1.2e-4], "strictly increasing"),
        (["a", "b"], [1e-4, 1e-4], "numbers"),
    ],
)
def test_bad_arrays_raise_invalid_input(t, a, match):
    with pytest.raises(ps.InvalidInputError, match=match):
        ps.fit_indentation(t, a, load="200mN")


def test_bad_options_raise_invalid_input(data):
    s = ps.synth_indentation(points=30)
    for kwargs in (
        dict(load="5um"),  # wrong unit
        dict(load="200mN", radius="1s"),
        dict(load=-1.0),
        dict(load="200mN", thickness=float("nan")),
        dict(load="200mN", fit_time_offset="yes"),
        dict(load="200mN", time_unit="ms"),  # column options without a file
    ):
        with pytest.raises(ps.InvalidInputError):
            ps.fit_indentation(s.t, s.a, **kwargs)
    with pytest.raises(ps.InvalidInputError):
        ps.fit_indentation(s.t, load="200mN")
    with pytest.raises(ps.InvalidInputError):
        ps.fit_indentation(s.t, s.a, file=data / "ind.csv", load="200mN")
    with pytest.raises(ps.InvalidInputError, match="together"):
        ps.fit_transient(s.t, s.a, tau="19s")
    with pytest.raises(ps.InvalidInputError):
        ps.fit_sliding(s.t, s.a, load="200mN", velocity="45um/s", static_time="5s", fit_force=True)
    with pytest.raises(ps.InvalidInputError):
        ps.fit_sliding(s.t, s.a, load="200mN", velocity="45mN", static_time="5s")
    with pytest.raises(ps.InvalidInputError):
        ps.fit_sliding(s.t, s.a, load="200mN", velocity="45um/s", static_time="5s", edge_band=0.9)
    with pytest.raises(ps.InvalidInputError):
        ps.fit_campaign()
    with pytest.raises(ps.InvalidInputError):
        ps.fit_campaign(runs=[ps.CampaignRun(s.series(), "rolling", "200mN")])
    with pytest.raises(ps.InvalidInputError):
        ps.synth_indentation(points=1)
    with pytest.raises(ps.InvalidInputError):
        ps.synth_transient(noise="-1um")
    with pytest.raises(ps.InvalidInputError):
        ps.synth_sliding(contact=ps.Contact(), load="100mN")
    with pytest.raises(ps.InvalidInputError):
        ps.synth_indentation(seed=-1)


# ---- Ctrl-C ------------------------------------------------------------------------------


def long_sliding_fit():
    s = ps.synth_sliding(points=4000, duration="120s", force_noise="1mN")
    return lambda: ps.fit_sliding(
        s.t, s.a, s.ft, load="200mN", velocity="45um/s", static_time="5s", fit_force=True, fit_edge_band=True,
        start_modulus="5MPa", start_mobility="1e-16",
    )


def long_campaign_fit():
    runs = [
        ps.CampaignRun.sliding(
            ps.synth_sliding(points=2500, duration="100s", static_time=f"{ts}s", seed=k).series(name=f"run{k}"),
            load="200mN", velocity="45um/s", static_time=f"{ts}s",
        )
        for k, ts in enumerate([2, 4, 6, 8])
    ]
    return lambda: ps.fit_campaign(runs=runs, fit_edge_band=True)


@pytest.mark.skipif(os.name != "posix", reason="delivers SIGINT with os.kill")
@pytest.mark.parametrize("make", [long_sliding_fit, long_campaign_fit], ids=["sliding", "campaign"])
def test_ctrl_c_interrupts_a_long_fit(make):
    fit = make()
    sent = []

    def interrupt():
        sent.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(0.3, interrupt)
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            fit()
    finally:
        timer.cancel()
    end = time.monotonic()
    assert sent, f"the fit ended after {end - start:.2f} s, before the interrupt: make it longer"
    assert end - sent[0] < 1.5, f"KeyboardInterrupt {end - sent[0]:.2f} s after SIGINT"
    # the process is fine afterwards: the next fit runs to the end
    s = ps.synth_sliding(points=30, duration="30s")
    assert ps.fit_sliding(s.t, s.a, load="200mN", velocity="45um/s", static_time="5s").kind == "sliding"


def test_read_series_warns_about_radii_read_as_metres(tmp_path):
    # radii in µm under a header without a unit were read as metres silently
    f = tmp_path / "um.csv"
    f.write_text("t,a\n0,100\n1,110\n2,118\n")
    with pytest.warns(UserWarning, match=r"has no unit.*radius_unit=\"um\""):
        s = ps.read_series(f)
    assert float(s.data["radius_m"][0]) == 100.0
    f.write_text("t,a [um]\n0,100\n1,110\n2,118\n")
    import warnings as w

    with w.catch_warnings():
        w.simplefilter("error")
        s = ps.read_series(f)
    assert float(s.data["radius_m"][0]) == pytest.approx(1e-4)


def test_fit_sliding_with_the_free_line_matches_the_cli(tmp_path, cli_json):
    # fit_sliding(model="free") is the CLI's fit sliding --model free
    # (Pe0 = 0.69: both models are the circle, and the fit is fast)
    data = ps.synth_sliding(velocity="5um/s", static_time="10s", duration="30s", points=16, noise="0.1um", seed=3)
    f = tmp_path / "s5.csv"
    data.to_csv(f)
    r = ps.fit_sliding(file=f, load="200mN", velocity="5um/s", static_time="10s", model="free")
    j = cli_json("fit", "sliding", str(f), "--load", "200mN", "--velocity", "5um/s", "--static-time", "10s", "--model", "free")
    assert r.params["modulus"] == j["modulus_pa"]
    lo, hi = r.ci95["modulus"]
    assert lo <= 2.727814e7 <= hi
    with pytest.raises(ps.InvalidInputError, match="model"):
        ps.fit_sliding(file=f, load="200mN", velocity="5um/s", static_time="10s", model="ellipse")
