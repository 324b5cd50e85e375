"""ps.steady against the CLI (identical digits), closed forms and numpy edge cases."""

import csv
import math
import pickle

import numpy as np
import pytest

import poroslide as ps


def test_scalar_matches_cli_json_exactly(cli_json):
    expected = cli_json("steady", "--pe0", "6")
    got = ps.steady(6.0).to_dict()
    assert got == expected


def test_velocity_matches_cli_json_exactly(cli_json):
    expected = cli_json("steady", "--velocity", "45um/s")
    got = ps.steady(velocity="45um/s").to_dict()
    assert got == expected


def test_sweep_matches_cli_json_exactly(cli_json):
    report = cli_json("steady", "--pe0", "0.5:15", "--points", "37")
    expected = report["states"]
    # the CLI's own grid, fed back: the same inputs give the same digits
    got = ps.steady(np.array([row["pe0"] for row in expected]))
    for i, row in enumerate(expected):
        for key, value in row.items():
            assert got.data[key][i] == value, (i, key)
    assert got.context == report["context"]


def test_context_says_what_a_steady_state_is_the_answer_to(cli_json):
    # reduced units for Pe0 input (no film), the film with a velocity
    reduced = ps.steady(6.0).context
    assert reduced["units"] == "reduced" and reduced["setup"] is None and reduced["scales"] is None
    assert reduced["model"]["kind"] == "si" and reduced["model"]["edge_band"] == 0.01
    c = ps.Contact(load="100mN")
    s = ps.steady(velocity="20um/s", contact=c)
    assert s.context == cli_json("steady", "--velocity", "20um/s", "--load", "100mN")["context"]
    assert s.context["setup"]["load_n"] == 0.1 and s.context["scales"]["a0_m"] == c.a0
    assert s.context["setup"]["film"]["thickness_m"] == c.film.thickness
    assert s.context["velocity_m_per_s"] == 20e-6
    free = ps.steady([2.0, 3.0], model="free").context
    assert free == cli_json("steady", "--model", "free", "--pe0", "2:3", "--points", "2")["context"]
    assert free["model"]["kind"] == "free" and free["model"]["nodes"] == 16
    law = ps.steady(6.0, interfacial_stress="20kPa").context
    assert law["units"] == "dimensional" and law["friction"]["stress_pa"] == 20e3


def test_circle_below_pe0_one_and_lift_sum():
    s = ps.steady([0.2, 0.9, 3.0, 8.0])
    np.testing.assert_allclose(s.abar[:2], 1.0, rtol=0, atol=1e-12)
    np.testing.assert_allclose(s.zeta[:2], 1.0, rtol=0, atol=1e-12)
    np.testing.assert_allclose(s.lift + s.elastic_load, math.pi / 2, rtol=0, atol=1e-12)
    # the circle's dissipation integral I = pi/12 (MODEL.md §5)
    np.testing.assert_allclose(s.dissipation_integral[:2], math.pi / 12, rtol=1e-12)


@pytest.mark.parametrize(
    "values",
    [
        [1.5, 3.0],
        (1.5, 3.0),
        np.array([1.5, 3.0], dtype=np.float32),
        np.array([[1.5], [3.0]]),
        np.array([1.5, 0.0, 3.0, 0.0])[::2],
    ],
)
def test_array_like_inputs(values):
    s = ps.steady(values)
    ref = ps.steady(np.array([1.5, 3.0]))
    np.testing.assert_array_equal(s.abar, ref.abar)


def test_zero_d_and_numpy_scalars_give_scalars():
    for v in (np.float64(3.0), np.array(3.0), 3, np.int64(3)):
        s = ps.steady(v)
        assert isinstance(s.abar, float) and s.abar == ps.steady(3.0).abar


def test_empty_input():
    s = ps.steady(np.array([]))
    assert len(s) == 0 and s.abar.shape == (0,)


def test_order_preserved_and_independent_of_sorting():
    x = np.array([12.0, 2.0, 7.5, 2.0, 0.5])
    s = ps.steady(x)
    np.testing.assert_array_equal(s.pe0, x)
    for i, p in enumerate(x):
        assert s.abar[i] == ps.steady(np.sort(x)).abar[np.searchsorted(np.sort(x), p)]


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -1.0, 1e300])
def test_bad_pe0_raises_invalid_input(bad):
    with pytest.raises(ps.InvalidInputError):
        ps.steady(bad)
    with pytest.raises(ps.InvalidInputError):
        ps.steady(np.array([1.0, bad]))


def test_bad_types():
    with pytest.raises(ps.InvalidInputError):
        ps.steady(["a", "b"])
    with pytest.raises(ps.InvalidInputError):
        ps.steady(velocity="5N")
    with pytest.raises(ps.InvalidInputError):
        ps.steady(1.0, config="fast")
    with pytest.raises(ps.InvalidInputError):
        ps.NumericalConfig(edge_scope="rim")
    with pytest.raises(ps.InvalidInputError):
        ps.NumericalConfig(harmonics=0)


def test_errors_are_value_errors():
    assert issubclass(ps.PoroslideError, ValueError)
    for cls in (ps.InvalidInputError, ps.NoAdmissibleShapeError, ps.ConvergenceError, ps.DataFileError):
        assert issubclass(cls, ps.PoroslideError)


def test_pickle_round_trip():
    s = ps.steady(np.linspace(1, 10, 5))
    assert pickle.loads(pickle.dumps(s)) == s
    c = ps.Contact(ps.Film.pdma(), radius="25.9mm", load="100mN")
    assert pickle.loads(pickle.dumps(c)) == c
    cfg = ps.NumericalConfig(edge_scope="axis")
    assert pickle.loads(pickle.dumps(cfg)) == cfg


def test_threads_give_serial_results():
    from concurrent.futures import ThreadPoolExecutor

    grids = [np.linspace(0.5 + k, 12 + k, 300) for k in range(8)]
    serial = [ps.steady(g).abar for g in grids]
    with ThreadPoolExecutor(max_workers=4) as pool:
        parallel = list(pool.map(lambda g: ps.steady(g).abar, grids))
    for a, b in zip(serial, parallel):
        np.testing.assert_array_equal(a, b)


def test_ctrl_c_interrupts_a_long_sweep():
    import os
    import signal
    import threading
    import time

    # the largest sweep of the free line, minutes of work on two cores: stopped
    # early, or the test fails; the bound leaves room for a loaded machine (a check
    # of behaviour, not of speed)
    values = np.linspace(1.5, 15, 100_000)
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        ps.steady(values, model="free")
    elapsed = time.perf_counter() - start
    timer.join()
    assert elapsed < 15.0, elapsed


def test_circular_friction_is_p36_below_pe0_one():
    # Ft/F = (√2/3) √Pe0 ā^(9/2) with ā = 1 for a steady circle (MODEL.md §5, P36)
    pe0 = np.array([0.05, 0.3, 0.7, 1.0])
    s = ps.steady(pe0)
    np.testing.assert_allclose(s.friction_ratio, math.sqrt(2) / 3 * np.sqrt(pe0), rtol=1e-12)


def test_config_options_are_the_cli_options(cli_json):
    # --harmonics N also sets 6 (N + 1) collocation points; NumericalConfig does the same
    expected = cli_json("steady", "--pe0", "7", "--harmonics", "32", "--edge-band", "0.005", "--edge-scope", "axis")
    cfg = ps.NumericalConfig(harmonics=32, edge_band=0.005, edge_scope="axis")
    assert cfg.collocation_points == 198
    assert ps.steady(7.0, config=cfg).to_dict() == expected
    assert ps.NumericalConfig() == ps.NumericalConfig(harmonics=24, collocation_points=150)


def test_free_line_steady_matches_the_cli(cli, cli_json):
    # steady(model="free") is the CLI's steady --model free
    s = ps.steady(6.0, model="free")
    assert isinstance(s, ps.FreeSteadyResult)
    j = cli_json("steady", "--model", "free", "--pe0", "6")
    for k in ("abar", "zeta", "friction_ratio", "front_radius_bar", "rear_radius_bar", "detachment_angle_deg", "dense_margin"):
        assert getattr(s, k) == j[k], k
    assert list(s.contour_rho_bar) == j["contour_rho_bar"]
    assert s.lift + s.elastic_load == pytest.approx(math.pi / 2, abs=1e-9)
    sweep = ps.steady([2.0, 4.0, 6.0], model="free")
    p = cli("steady", "--model", "free", "--pe0", "2:6", "--points", "3")
    rows = list(csv.DictReader(line for line in p.stdout.splitlines() if not line.startswith("#")))
    assert [float(r["abar"]) for r in rows] == list(sweep.abar)
    # a warm chain and a cold solve agree to the solver tolerance
    assert sweep.abar[2] == pytest.approx(s.abar, rel=1e-9)
    with pytest.raises(ps.InvalidInputError, match="model"):
        ps.steady(6.0, model="ellipse")


def test_steady_friction_law_matches_the_cli(cli_json):
    # the friction options of `poroslide steady` in Python
    s = ps.steady(6.0, interfacial_stress="20kPa", interfacial_log_slope="5kPa", friction_prefactor=0.8)
    j = cli_json(
        "steady", "--pe0", "6", "--interfacial-stress", "20kPa", "--interfacial-log-slope", "5kPa",
        "--friction-prefactor", "0.8",
    )
    for k in ("contact_area_m2", "ft_n", "ft_poro_n", "ft_interfacial_n", "ft_over_f", "interfacial_share"):
        assert getattr(s, k) == j[k], k
    assert s.ft_n == pytest.approx(s.ft_poro_n + s.ft_interfacial_n, rel=1e-12)
    sweep = ps.steady([1.0, 6.0], interfacial_stress="20kPa")
    assert sweep.ft_interfacial_n[1] > 0 and len(sweep.ft_n) == 2
    # tau_i < 0 in the range is refused, as by the CLI
    with pytest.raises(ps.InvalidInputError, match="interfacial"):
        ps.steady(6.0, interfacial_stress="-1kPa")
    # no law: outputs as before
    assert "ft_n" not in ps.steady(6.0).data


def test_sweep_ranges_are_the_library_limits():
    # one range per input, the CLI's: Pe0 up to 100, at most 100 000 states a sweep
    low, high, _ = ps._native.LIMITS["pe0"]
    assert (low, high) == (0.0, 100.0)
    with pytest.raises(ps.InvalidInputError, match="pe0"):
        ps.steady(np.array([1.0, 101.0]))
    with pytest.raises(ps.InvalidInputError, match="at most 100000"):
        ps.steady(np.linspace(1.5, 2.0, 100_001))


def test_cavitation_columns_match_the_cli(cli_json):
    report = cli_json("steady", "--pe0", "2:14", "--points", "4", "--cavitation")
    rows = report["states"]
    got = ps.steady(np.array([row["pe0"] for row in rows]), cavitation=True)
    keys = [k for k in rows[0] if k.startswith("min_")]
    assert len(keys) == 10
    for i, row in enumerate(rows):
        for key in keys:
            assert got.data[key][i] == row[key], (i, key)
    one = ps.steady(12.0, cavitation=True).to_dict()
    assert one == cli_json("steady", "--pe0", "12", "--cavitation")
    # the SI's rear is in tension at Pe0 = 12, on the sliding axis behind the centre
    assert one["min_stress_bar"] < 0 and one["min_stress_y_bar"] == 0.0 and one["min_stress_x_bar"] < 0
    assert one["min_pressure_bar"] < one["min_stress_bar"]
    scale = ps.Contact().pressure_scale
    assert math.isclose(one["min_stress_mpa"], one["min_stress_bar"] * scale * 1e-6, rel_tol=1e-15)
    assert "min_stress_bar" not in ps.steady(12.0).to_dict()


def test_cavitation_needs_a_model_with_a_field():
    with pytest.raises(ps.InvalidInputError, match="no pore pressure field"):
        ps.steady(6.0, model="approx", cavitation=True)
    with pytest.raises(ps.InvalidInputError, match="cavitation"):
        ps.steady(6.0, cavitation="yes")
    circle = ps.steady(0.5, model="circular", cavitation=True)
    # a resting-radius circle below Pe0 = 1: no tension inside, least stress on its line
    assert circle.min_stress_on_line and abs(circle.min_stress_bar) < 1e-12
