"""The model classes (the library's ModelSpec and its configurations), the contact
state and the model comparison: built from the library's serde types, accepted by
every ``model=`` argument, and the same numbers as the names and the CLI."""

import json
import pickle

import pytest

import poroslide as ps


def test_model_objects_read_and_write_the_library_settings():
    si = ps.SIModel()
    assert si.kind == "si" and si.harmonics == 24 and si.collocation_points == 150
    assert si.edge_scope == "contour" and si.interpolate is True
    # harmonics alone: 6 (N + 1) collocation points, as the CLI's --harmonics
    assert ps.SIModel(harmonics=30).collocation_points == 186
    free = ps.FreeModel(harmonics=64)
    assert free.kind == "free" and free.harmonics == 64 and free.nodes == 16
    approx = ps.ApproximateModel(steady_abar=0.9)
    assert approx.steady_abar == 0.9 and approx.si["harmonics"] == 24
    assert ps.ApproximateModel(si=ps.SIModel(edge_band=0.02)).si["edge_band"] == 0.02
    assert ps.CircularModel().to_dict() == {"kind": "circular"}
    # one range of the edge band for every model (MODEL.md §7 item 3): 0 < w̄ ≤ 0.5
    for model in (ps.SIModel, ps.FreeModel):
        with pytest.raises(ps.InvalidInputError, match="edge_band"):
            model(edge_band=0.0)
    for m in (si, free, approx, ps.CircularModel(), ps.SIModel(edge_scope="axis", edge_band=0.005)):
        d = m.to_dict()
        back = ps.ModelSpec.from_dict(d)
        assert type(back) is type(m) and back == m and hash(back) == hash(m)
        assert json.loads(json.dumps(d)) == d
        assert pickle.loads(pickle.dumps(m)) == m
        assert repr(m).startswith(type(m).__name__ + "(")
        assert isinstance(m, ps.ModelSpec)
    assert ps.SIModel() != ps.SIModel(harmonics=30)
    assert ps.SIModel() != "si"
    # the old names of a report's kind
    assert ps.ModelSpec.from_dict({"kind": "numerical", "harmonics": 30}) == ps.SIModel(
        harmonics=30, collocation_points=150
    )


def test_model_objects_are_frozen_and_refuse_bad_settings():
    si = ps.SIModel()
    with pytest.raises(AttributeError):
        si.harmonics = 3  # type: ignore[misc]
    with pytest.raises(AttributeError, match="harmonic"):
        si.harmonic  # noqa: B018
    with pytest.raises(ps.InvalidInputError, match="harmonic"):
        ps.SIModel(harmonic=3)
    with pytest.raises(ps.InvalidInputError, match="harmonics"):
        ps.SIModel(harmonics=0)
    with pytest.raises(ps.InvalidInputError, match="edge_scope|edge"):
        ps.FreeModel(edge_scope="everywhere")
    with pytest.raises(ps.InvalidInputError, match="nodes"):
        ps.FreeModel(nodes=1)
    with pytest.raises(ps.InvalidInputError, match="steady_abar"):
        ps.ApproximateModel(steady_abar=-1.0)
    with pytest.raises(ps.InvalidInputError, match="si"):
        ps.ApproximateModel(si=ps.FreeModel())
    with pytest.raises(ps.InvalidInputError, match="kind"):
        ps.ModelSpec.from_dict({"harmonics": 3})
    with pytest.raises(ps.InvalidInputError, match="kind 'free'"):
        ps.SIModel.from_dict({"kind": "free"})


def test_steady_takes_a_model_object_with_the_numbers_of_its_name():
    by_name = ps.steady(6.0)
    by_object = ps.steady(6.0, model=ps.SIModel())
    assert by_object.to_dict() == by_name.to_dict()
    banded = ps.steady([2.0, 6.0], config=ps.NumericalConfig(edge_band=0.02))
    assert ps.steady([2.0, 6.0], model=ps.SIModel(edge_band=0.02)) == banded
    assert by_name.context["model"] == ps.SIModel().to_dict()
    with pytest.raises(ps.InvalidInputError, match="config"):
        ps.steady(6.0, model=ps.SIModel(), config=ps.NumericalConfig(edge_band=0.02))
    with pytest.raises(ps.InvalidInputError, match="model"):
        ps.steady(6.0, model=3)  # type: ignore[arg-type]


def test_steady_states_are_contact_states_with_the_columns_of_the_library():
    s = ps.steady([2.0, 6.0])
    assert len(s.states) == 2
    for i, state in enumerate(s.states):
        assert isinstance(state, ps.ContactState)
        assert state.abar == s.abar[i] and state.zeta == s.zeta[i]
        assert set(state.to_dict()) == {k for k in s.to_dict() if k != "context"}
        # Option -> None: the SI model has no dense margin
        assert state.dense_margin is None
    theta, rho = s.states[1].contour(5)
    assert list(theta) == [0.0, 45.0, 90.0, 135.0, 180.0] and rho[0] == 1.0
    assert s.states[0] == ps.steady(2.0).states[0]
    with pytest.raises(AttributeError):
        s.states[0].no_such_field  # noqa: B018


def test_slide_takes_a_model_object(cli_json):
    args = dict(velocity="45um/s", static_time="5s", duration="20s", points=11)
    by_name = ps.slide(**args, model="approx")
    by_object = ps.slide(**args, model=ps.ApproximateModel())
    assert by_object == by_name
    expected = cli_json("slide", "--velocity", "45um/s", "--static-time", "5s", "--duration", "20s",
                        "--points", "11", "--model", "approx")
    assert by_object.to_report() == expected


def test_compare_fits_is_the_cli_comparison_bit_for_bit(tmp_path, cli_json):
    data = ps.synth_sliding(velocity="45um/s", static_time="3s", duration="30s", points=24, noise="0.3um", seed=5)
    f = tmp_path / "s45.csv"
    data.to_csv(f)
    run = ps.CampaignRun.sliding(str(f), load="200mN", velocity="45um/s", static_time="3s", name=str(f))
    c = ps.compare_fits(runs=[run], models=["si", ps.ApproximateModel()])
    expected = cli_json("fit", "sliding", str(f), "--load", "200mN", "--velocity", "45um/s",
                        "--static-time", "3s", "--model", "si,approx")
    # through JSON: every float the same bits, every key the same
    assert json.loads(json.dumps(c.to_dict())) == expected
    assert c.preferred == expected["preferred"] and c.points == expected["points"]
    assert [s["model"] for s in c.scores] == ["si", "approximate"]
    weights = sum(s["akaike_weight"] for s in c.scores)
    assert abs(weights - 1.0) < 1e-12
    frame = c.to_pandas()
    assert list(frame["model"]) == ["si", "approximate"]
    assert {"aic", "bic", "delta_aic", "akaike_weight", "chi_squared", "modulus_ci95_low"} <= set(frame.columns)
    assert "preferred" in repr(c)
    with pytest.raises(ps.InvalidInputError, match="two or more"):
        ps.compare_fits(runs=[run], models=["si"])


def test_setup_classes_are_the_library_types(cli_json):
    film = ps.Film.from_spec(modulus="20MPa")
    c = ps.Contact(film, radius="20mm", load="100mN")
    # to_dict is the library's ContactSetup, the film with its label
    d = c.to_dict()
    assert d == {
        "film": {"thickness_m": 1.5e-6, "modulus_pa": 20e6, "mobility_m4_per_n_s": film.mobility,
                 "label": "custom (from PDMA with overrides)"},
        "radius_m": 0.02,
        "load_n": 0.1,
    }
    back = ps.Contact.from_dict(d)
    assert back == c and hash(back) == hash(c) and back.film.label == film.label
    assert ps.Film.from_dict(film.to_dict()) == film
    assert pickle.loads(pickle.dumps(c)).tau == c.tau
    # a JSON report's context.setup (no label) reads back as the same setup
    context = cli_json("steady", "--modulus", "20MPa", "--radius", "20mm", "--load", "100mN",
                       "--velocity", "10um/s")["context"]
    assert ps.Contact.from_dict(context["setup"]) == c
    assert ps.Contact.from_dict(context["setup"]).film.label == "custom"
    # the library validates: a film thicker than the probe, a negative load, unknown keys
    with pytest.raises(ps.InvalidInputError, match="load"):
        ps.Contact(load="-1mN")
    with pytest.raises(ps.InvalidInputError):
        ps.Contact.from_dict({**d, "radius_m": 1e-6})
    with pytest.raises(ps.InvalidInputError, match="unknown field"):
        ps.Film.from_dict({**film.to_dict(), "colour": "blue"})
    with pytest.raises(ps.InvalidInputError, match="unknown field `colour`"):
        ps.Contact.from_dict({**d, "colour": "blue"})
    with pytest.raises(ps.InvalidInputError, match="expected a poroslide.Film"):
        ps.Contact(film="pdma")
    with pytest.raises(AttributeError):
        c.load = 0.3  # type: ignore[misc]
    # units in strings and SI floats give the same bits
    assert ps.Contact(ps.Film(1.5e-6, "27MPa", 9e-18), 0.0259, 0.2) == ps.Contact(
        ps.Film("1.5um", 27e6, "9e-18"), "25.9mm", "200mN"
    )


def test_numerical_config_is_the_library_config():
    cfg = ps.NumericalConfig(harmonics=30, edge_scope="axis")
    # its attributes are the library's fields
    assert cfg.to_dict() == {**ps.NumericalConfig().to_dict(), "harmonics": 30, "collocation_points": 186,
                             "edge_scope": "axis"}
    assert cfg.harmonics == 30 and cfg.collocation_points == 186 and cfg.zeta_min == 0.2
    assert set(cfg.to_dict()) == set(ps.SIModel().to_dict()) - {"kind"}
    assert ps.NumericalConfig.from_dict(cfg.to_dict()) == cfg
    assert ps.SIModel(**cfg.to_dict()).to_dict() == {"kind": "si", **cfg.to_dict()}
    assert pickle.loads(pickle.dumps(cfg)) == cfg and hash(cfg) == hash(ps.NumericalConfig.from_dict(cfg.to_dict()))
    assert repr(cfg).startswith("NumericalConfig(") and "harmonics=30" in repr(cfg)
    with pytest.raises(ps.InvalidInputError, match="unknown field"):
        ps.NumericalConfig(harmonic=30)
    with pytest.raises(AttributeError):
        cfg.colour  # noqa: B018
