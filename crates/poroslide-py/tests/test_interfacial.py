"""The friction law of MODEL.md §11 from Python: the same numbers as the CLI's
``--interfacial-*`` and ``--friction-prefactor`` options, to the last digit."""

import numpy as np
import pytest

import poroslide as ps

LAW = dict(interfacial_stress="20kPa", interfacial_log_slope="5kPa")
LAW_ARGS = ["--interfacial-stress", "20kPa", "--interfacial-log-slope", "5kPa"]


def csv_columns(text):
    lines = [l for l in text.splitlines() if not l.startswith("#")]
    header = lines[0].split(",")
    rows = [l.split(",") for l in lines[1:]]
    return header, {h: [r[i] for r in rows] for i, h in enumerate(header)}


def test_slide_with_the_law_matches_the_cli(cli, cli_json):
    args = ["--velocity", "45um/s", "--static-time", "3s", "--duration", "20s", "--points", "11"]
    r = ps.slide(velocity="45um/s", static_time="3s", duration="20s", points=11, **LAW)
    assert r.to_report() == cli_json("slide", *args, *LAW_ARGS)
    header, cols = csv_columns(cli("slide", *args, *LAW_ARGS).stdout)
    assert list(r.to_pandas().columns) == header
    i = header.index("ft_n")
    assert header[i + 1 : i + 3] == ["ft_poro_n", "ft_interfacial_n"]
    for k in header:
        np.testing.assert_array_equal(r.data[k], np.array([float(v) for v in cols[k]]), err_msg=k)
    np.testing.assert_allclose(r.ft, r.ft_poro_n + r.ft_interfacial_n, rtol=1e-12)
    # the default law: the same numbers as no law, plus the two columns
    plain = ps.slide(velocity="45um/s", static_time="3s", duration="20s", points=11)
    same = ps.slide(velocity="45um/s", static_time="3s", duration="20s", points=11, friction_prefactor=1)
    for k in plain.data:
        np.testing.assert_array_equal(plain.data[k], same.data[k], err_msg=k)
    np.testing.assert_array_equal(same.ft_poro_n, plain.ft)
    assert "ft_poro_n" not in plain.to_pandas().columns


def test_run_and_stiction_map_with_the_law_match_the_cli(cli_json, tmp_path):
    toml = (
        'interfacial_stress = "20kPa"\n'
        "[[segment]]\nkind = \"hold\"\nduration = \"10s\"\n"
        "[[segment]]\nkind = \"slide\"\nduration = \"20s\"\nvelocity = \"10um/s\"\n"
    )
    path = tmp_path / "e.toml"
    path.write_text(toml)
    expected = cli_json("run", str(path), "--points", "9", "--interfacial-log-slope", "5kPa")
    got = ps.run(path, points=9, interfacial_log_slope="5kPa")
    assert got.to_report() == expected
    assert "ft_interfacial_n" in got["run"].to_pandas().columns
    m = ps.stiction_map([3.0, 6.0], static_time="30s", interfacial_stress="1MPa")
    assert m.to_report() == cli_json("stiction-map", "--pe0", "3:6", "--points", "2", "--static-time", "30s", "--interfacial-stress", "1MPa")


def test_synthetic_data_with_the_law_match_the_cli(cli):
    header, cols = csv_columns(cli("synth", "sliding", "--points", "9", "--duration", "10s", "--force-noise", "0.1mN", *LAW_ARGS).stdout)
    s = ps.synth_sliding(points=9, duration="10s", force_noise="0.1mN", **LAW)
    assert list(s.data) == header
    for k in header:
        np.testing.assert_array_equal(s.data[k], np.array([float(v) for v in cols[k]]), err_msg=k)
    assert s.truth["interfacial_stress_pa"] == 20e3 and s.truth["interfacial_log_slope_pa"] == 5e3
    args = ["synth", "transient", "--points", "9", "--velocity", "10um/s", *LAW_ARGS]
    header, cols = csv_columns(cli(*args).stdout)
    t = ps.synth_transient(points=9, velocity="10um/s", **LAW)
    for k in header:
        np.testing.assert_array_equal(t.data[k], np.array([float(v) for v in cols[k]]), err_msg=k)


def test_fit_sliding_with_fit_interfacial_matches_the_cli(cli, cli_json, tmp_path):
    path = tmp_path / "interf.csv"
    cli("synth", "sliding", "--velocity", "45um/s", "--static-time", "3s", "--duration", "40s", "--points", "80",
        "--force-noise", "0.5mN", "--interfacial-stress", "500kPa", "--seed", "4", "--out", str(path))
    base = ["--load", "200mN", "--velocity", "45um/s", "--static-time", "3s", "--fit-force", "--fit-interfacial"]
    expected = cli_json("fit", "sliding", str(path), *base)
    got = ps.fit_sliding(file=path, load="200mN", velocity="45um/s", static_time="3s", fit_force=True, fit_interfacial=True)
    assert got.to_dict() == expected
    assert "interfacial_stress" in got.params
    lo, hi = got.ci95["interfacial_stress"]
    assert lo < 500e3 < hi
    assert got.extra["correlation_c_tau_0"] < 0
    with pytest.raises(ps.InvalidInputError, match="fit_force"):
        ps.fit_sliding(file=path, load="200mN", velocity="45um/s", static_time="3s", fit_interfacial=True)


def test_a_steady_state_record_is_not_identifiable(cli, tmp_path):
    path = tmp_path / "long.csv"
    cli("synth", "sliding", "--velocity", "45um/s", "--static-time", "3s", "--duration", "300s", "--points", "100",
        "--force-noise", "0.5mN", "--interfacial-stress", "500kPa", "--out", str(path))
    s = ps.read_series(path, need_force=True)
    keep = s.t >= 150.0
    with pytest.raises(ps.NotIdentifiableError, match="c and tau_0 cannot be told apart"):
        ps.fit_sliding(s.t[keep], s.a[keep], s.ft[keep], load="200mN", velocity="45um/s", static_time="3s",
                       fit_force=True, fit_interfacial=True)


def test_power_law_mixed_exponent_matches_the_cli(cli, cli_json, tmp_path):
    files = []
    for a_ini, seed in (("110um", "8"), ("140um", "9")):
        f = tmp_path / f"{a_ini}.csv"
        cli("synth", "transient", "--initial-radius", a_ini, "--force-noise", "0.05mN", "--interfacial-stress", "200kPa",
            "--seed", seed, "--out", str(f))
        files.append(str(f))
    expected = cli_json("fit", "power-law", *files, "--steady-from", "30s", "--interfacial-share", "0.3")
    got = ps.fit_power_law(files, steady_from="30s", interfacial_share=0.3)
    assert got.to_dict() == expected
    assert got.extra["exponent_mixed_law"] < 4.5
    expected = cli_json("fit", "power-law", *files, "--steady-from", "30s", "--interfacial-stress", "200kPa")
    assert ps.fit_power_law(files, steady_from="30s", interfacial_stress="200kPa").to_dict() == expected


def test_bad_friction_arguments_are_named():
    with pytest.raises(ps.InvalidInputError, match="interfacial_stress"):
        ps.slide(interfacial_stress="abc")
    with pytest.raises(ps.InvalidInputError, match="friction_prefactor"):
        ps.slide(friction_prefactor=-1)
    with pytest.raises(ps.InvalidInputError, match="interfacial_reference_velocity"):
        ps.slide(interfacial_reference_velocity=0)
    with pytest.raises(ps.InvalidInputError, match="negative"):
        ps.slide(velocity="0.1um/s", interfacial_stress="5kPa", interfacial_log_slope="5kPa", points=3)
    with pytest.raises(ps.InvalidInputError, match="velocity"):
        ps.synth_transient(interfacial_log_slope="1kPa")
    assert ps.friction_args() is None
    assert ps.friction_args(interfacial_stress="20kPa") == (None, 20e3, None, None)
