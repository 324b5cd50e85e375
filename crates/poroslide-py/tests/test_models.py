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
