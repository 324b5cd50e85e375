"""The native report classes: ps.FitReport (the library's fit report) and
ps.ProtocolReport (the library's protocol report) — getters, numpy dtypes and
shapes, to_dict() against the results built on them, equality and pickling."""

import json
import math
import pickle

import numpy as np
import pytest

import poroslide as ps


@pytest.fixture(scope="module")
def indentation():
    data = ps.synth_indentation(points=80, noise="0.3um", seed=2)
    return ps.fit_indentation(data.t, data.a, load="200mN")


@pytest.fixture(scope="module")
def sliding(tmp_path_factory):
    data = ps.synth_sliding(velocity="45um/s", static_time="3s", duration="30s", points=24, noise="0.3um", seed=5)
    f = tmp_path_factory.mktemp("reports") / "s45.csv"
    data.to_csv(f)
    run = ps.CampaignRun.sliding(str(f), load="200mN", velocity="45um/s", static_time="3s", name="s45")
    return run


# ---- FitReport ----------------------------------------------------------------------


def test_fit_report_getters_are_the_fit_result(indentation):
    fit = indentation
    r = fit.report
    assert isinstance(r, ps.FitReport) and r.kind == "indentation" == fit.kind
    assert r.param_names == fit.param_names == ("a0", "tau", "modulus", "mobility")
    assert r.fitted == fit.fitted == ("a0", "tau")
    assert r.estimates == fit.params and r.stderr == fit.stderr and r.units == fit.units
    assert r.ci95 == fit.ci95 and all(isinstance(v, tuple) and v[0] < v[1] for v in r.ci95.values())
    # the report's numbers are its JSON's
    d = r.to_dict()
    assert d == fit.to_dict()
    for e in d["estimates"]:
        assert (e["value"], e["stderr"]) == (r.estimates[e["key"]], r.stderr[e["key"]])
    assert r.rms_residual == d["rms_residual_m"] and r.rms_unit == "m"
    assert r.degrees_of_freedom == d["degrees_of_freedom"] == d["points"] - 2
    assert r.summary["points"] == 80 and r.summary["converged"] is True
    assert r.warnings == fit.warnings and r.extra == fit.extra and r.runs == []
    assert r.start == fit.start and set(r.start) == {"a0", "tau"}
    assert r.windows == fit.window and r.windows[0]["points"] == 80


def test_fit_report_arrays(indentation):
    r = indentation.report
    c = r.covariance
    assert c.dtype == np.float64 and c.shape == (4, 4)
    np.testing.assert_allclose(c, c.T, rtol=1e-12, atol=0)
    np.testing.assert_allclose(np.sqrt(np.diag(c)), [r.stderr[k] for k in r.param_names], rtol=1e-12)
    corr = r.correlation
    assert corr.dtype == np.float64 and corr.shape == (4, 4)
    assert np.all(np.diag(corr) == 1.0) and np.all(np.abs(corr) <= 1 + 1e-12)
    s = np.sqrt(np.diag(c))
    np.testing.assert_array_equal(corr[0, 1], c[0, 1] / (s[0] * s[1]))
    # new arrays each time: changing one changes no report
    c[0, 0] = -1.0
    assert r.covariance[0, 0] > 0
    res = r.residuals
    assert list(res) == ["run", "quantity", "x", "observed", "fitted", "residual"]
    for k in ("x", "observed", "fitted", "residual"):
        assert res[k].dtype == np.float64 and res[k].shape == (80,)
    assert res["quantity"] == ["a_m"] * 80 and len(res["run"]) == 80
    np.testing.assert_allclose(res["residual"], res["observed"] - res["fitted"], rtol=0, atol=1e-18)
    rms = math.sqrt(float(np.mean(res["residual"] ** 2)))
    assert rms == pytest.approx(r.rms_residual, rel=1e-12)


def test_closed_form_fits_have_no_criteria(indentation):
    r = indentation.report
    assert r.aic is None and r.bic is None and r.chi_squared is None


def test_fixed_values_stay_in_the_report_not_in_the_result(tmp_path):
    data = ps.synth_transient(points=60, seed=1)
    fit = ps.fit_transient(data.t, data.a, initial_radius="110um")
    assert "initial_radius" in fit.report.param_names and "initial_radius" not in fit.param_names
    keep = [fit.report.param_names.index(k) for k in fit.param_names]
    np.testing.assert_array_equal(fit.covariance, fit.report.covariance[np.ix_(keep, keep)])
    np.testing.assert_array_equal(fit.correlation, fit.report.correlation[np.ix_(keep, keep)])


def test_fit_reports_compare_and_pickle(indentation):
    r = indentation.report
    data = ps.synth_indentation(points=80, noise="0.3um", seed=2)
    again = ps.fit_indentation(data.t, data.a, load="200mN").report
    assert again == r and again is not r
    other = ps.fit_indentation(data.t, data.a, load="210mN").report
    assert other != r
    back = pickle.loads(pickle.dumps(r))
    assert back == r and back.to_dict() == r.to_dict()
    np.testing.assert_array_equal(back.covariance, r.covariance)
    for k, v in r.residuals.items():
        np.testing.assert_array_equal(back.residuals[k], v)
    assert repr(r).startswith("FitReport(indentation: a0=")
    with pytest.raises(TypeError):
        hash(r)


def test_a_model_fit_has_its_runs_and_criteria(sliding):
    fit = ps.fit_campaign(runs=[sliding])
    r = fit.report
    # a campaign of one sliding run is a sliding fit
    assert r.kind == "sliding" == fit.kind and r.runs == fit.runs
    assert [(b["run"], b["quantity"], b["points"]) for b in r.runs] == [("s45", "a_m", 24)]
    # the criteria of the comparison's module documentation, from the runs
    k = r.summary["parameters"]
    term = sum(b["points"] * math.log(b["rms_residual"] ** 2) for b in r.runs)
    n = sum(b["points"] for b in r.runs)
    assert r.aic == pytest.approx(term + 2 * k, rel=1e-12, abs=1e-9)
    assert r.bic == pytest.approx(term + k * math.log(n), rel=1e-12, abs=1e-9)
    assert r.chi_squared is None
    back = pickle.loads(pickle.dumps(fit))
    assert back == fit and back.report == r and back.to_dict() == fit.to_dict()


def test_comparison_reports_are_the_fits_of_each_model(sliding):
    c = ps.compare_fits(runs=[sliding], models=["si", "approx"])
    reports = c.reports
    assert [type(r) for r in reports] == [ps.FitReport, ps.FitReport]
    for r, s in zip(reports, c.scores):
        assert (r.aic, r.bic, r.chi_squared) == (s["aic"], s["bic"], s["chi_squared"])
        assert r.runs == s["runs"]
    # the report of the SI model alone is the same fit, without a comparison's χ²
    alone = ps.fit_campaign(runs=[sliding], model="si").report
    assert alone.to_dict() == reports[0].to_dict() and alone.aic == reports[0].aic
    assert alone != reports[0] and alone.chi_squared is None
    assert pickle.loads(pickle.dumps(reports[1])) == reports[1]


# ---- ProtocolReport -----------------------------------------------------------------


def test_protocol_report_columns_are_the_sample_fields():
    run = ps.slide(velocity="45um/s", static_time="5s", duration="20s", points=11)
    r = run.report
    assert isinstance(r, ps.ProtocolReport) and len(r) == 11 == len(run)
    cols = r.columns
    assert tuple(cols) == tuple(ps._native.fields("sample"))
    for k, v in cols.items():
        assert v.shape == (11,), k
        assert v.dtype == (np.int64 if k == "segment" else np.float64), k
        np.testing.assert_array_equal(v, run.data[k], err_msg=k)
    area = r.contact_area_m2
    assert area.dtype == np.float64 and area.shape == (11,) and np.all(area > 0)
    assert r.model == run.model and r.transients == run.transients and r.stats == run.stats
    assert r.scales["a0_m"] == ps.Contact().a0 and r.protocol["initial_radius_m"] == 0.0
    assert [s["kind"] for s in r.protocol["segments"]] == ["hold", "slide"]
    d = r.to_dict()
    assert d == run.to_report() and list(d) == ["model", "protocol", "scales", "samples", "transients", "warnings", "stats"]
    assert d["samples"][3]["segment"] == int(cols["segment"][3]) and d["samples"][3]["a_m"] == float(cols["a_m"][3])
    assert "ProtocolReport(model=" in repr(r)


def test_protocol_report_with_a_friction_law_has_its_columns():
    run = ps.slide(velocity="45um/s", static_time="5s", duration="20s", points=6, interfacial_stress="1MPa")
    cols = run.report.columns
    assert tuple(cols) == tuple(ps._native.fields("sample_friction"))
    np.testing.assert_allclose(cols["ft_n"], cols["ft_poro_n"] + cols["ft_interfacial_n"], rtol=1e-15)
    assert np.all(cols["ft_interfacial_n"] > 0)


def test_protocol_reports_compare_and_pickle():
    p = ps.Protocol([ps.Hold("10s"), ps.Slide("20s", "45um/s"), ps.LoadStep("300mN"), ps.Slide("10s", "45um/s")])
    result = ps.run({"a": p, "b": [ps.Hold("5s")]}, points=21)
    r = result["a"].report
    assert r == ps.run(p, points=21)["run"].report
    assert r != result["b"].report
    back = pickle.loads(pickle.dumps(r))
    assert back == r and back.to_dict() == r.to_dict()
    np.testing.assert_array_equal(back.contact_area_m2, r.contact_area_m2)
    # through JSON: every float the same bits
    assert json.loads(json.dumps(back.to_dict())) == r.to_dict()
    assert pickle.loads(pickle.dumps(result)) == result
    indent = ps.indent(duration="19s", points=5)
    assert pickle.loads(pickle.dumps(indent.report)) == indent.report and len(indent.report) == 5
