"""ps.read_stack: image stacks into numpy arrays, and its errors."""

import struct

import numpy as np
import pytest

import poroslide as ps


def tiff_stack(pages):
    """A little-endian multi-page 16-bit grey TIFF of the uint16 arrays `pages`,
    written field by field (uncompressed, one strip per page)."""
    out = bytearray(b"II" + struct.pack("<HI", 42, 8))
    for k, page in enumerate(pages):
        h, w = page.shape
        data = page.astype("<u2").tobytes()
        entries = [(256, 4, w), (257, 4, h), (258, 3, 16), (259, 3, 1), (262, 3, 1),
                   (273, 4, 0), (277, 3, 1), (278, 4, h), (279, 4, len(data))]
        ifd_size = 2 + 12 * len(entries) + 4
        data_offset = len(out) + ifd_size
        next_ifd = 0 if k == len(pages) - 1 else data_offset + len(data) + (len(data) % 2)
        ifd = struct.pack("<H", len(entries))
        for tag, kind, value in entries:
            value = data_offset if tag == 273 else value
            if kind == 3:
                ifd += struct.pack("<HHIHH", tag, kind, 1, value, 0)
            else:
                ifd += struct.pack("<HHII", tag, kind, 1, value)
        out += ifd + struct.pack("<I", next_ifd) + data
        if len(out) % 2:
            out += b"\0"
    return bytes(out)


def test_a_multi_page_tiff_is_read_as_frames_height_width(tmp_path):
    rng = np.random.default_rng(3)
    pages = [rng.integers(0, 4096, size=(5, 7), dtype=np.uint16) for _ in range(3)]
    path = tmp_path / "stack.tif"
    path.write_bytes(tiff_stack(pages))
    stack = ps.read_stack(path)
    assert stack.shape == (3, 5, 7)
    assert stack.dtype == np.float32
    np.testing.assert_array_equal(stack, np.stack(pages).astype(np.float32))


def test_bad_stacks_raise_data_file_errors_naming_file_and_frame(tmp_path):
    with pytest.raises(ps.DataFileError) as e:
        ps.read_stack(tmp_path / "missing.tif")
    assert e.value.file.endswith("missing.tif") and e.value.frame is None
    with pytest.raises(ps.DataFileError, match="no .tif"):
        ps.read_stack(tmp_path)  # an empty folder
    good = tiff_stack([np.zeros((4, 4), np.uint16)] * 2)
    cut = tmp_path / "cut.tif"
    cut.write_bytes(good[: len(good) - 10])
    with pytest.raises(ps.DataFileError) as e:
        ps.read_stack(cut)
    assert e.value.frame == 1 and "cut.tif" in str(e.value)
    with pytest.raises(ps.PoroslideError, match="no file matches"):
        ps.read_stack(str(tmp_path / "img_*.png"))
    with pytest.raises(ps.InvalidInputError):
        ps.read_stack(3)


def test_measure_contact_matches_the_cli_json(tmp_path, cli):
    import json

    stack = tmp_path / "stack.tif"
    cli("images", "synth", "--out", str(stack), "--duration", "20s", "--frames", "3", "--seed", "5")
    report = json.loads(cli("images", "measure", str(stack), "--pixel-size", "0.95um",
                            "--frame-interval", "2s", "--start-time", "1s",
                            "--sliding-direction", "0", "--json").stdout)
    m = ps.measure_contact(stack, pixel_size="0.95um", frame_interval="2s", start_time="1s",
                           sliding_direction=0)
    assert len(m) == 3
    assert m.to_dict()["measurements"] == report["measurements"]
    assert m.to_dict()["contours"] == report["contours"]
    np.testing.assert_array_equal(m.t_s, [1.0, 3.0, 5.0])
    assert np.all(m.a_m > 1e-4)
    # the same frames as an array give the same radii (to 1e-9: the array and the file
    # paths were seen to differ in the 12th digit)
    frames = ps.read_stack(stack)
    again = ps.measure_contact(frames, pixel_size=0.95e-6, frame_times=[1.0, 3.0, 5.0],
                               sliding_direction=0)
    np.testing.assert_allclose(again.a_m, m.a_m, rtol=1e-9)
    assert list(m.to_pandas().columns)[:3] == ["frame", "t_s", "a_m"]
    with pytest.raises(ps.InvalidInputError):
        ps.measure_contact(frames, pixel_size="0.95um")
    with pytest.raises(ps.InvalidInputError):
        ps.measure_contact(np.zeros((2, 2, 2, 2)), pixel_size="0.95um", frame_interval="1s")


def _truth_columns(text):
    lines = [line for line in text.splitlines() if not line.startswith("#")]
    header = lines[0].split(",")
    rows = [[float(c) for c in line.split(",")] for line in lines[1:]]
    return {h: np.array([r[i] for r in rows]) for i, h in enumerate(header)}


def test_synth_images_renders_the_cli_stack_to_the_bit(tmp_path, cli):
    stack, truth = tmp_path / "stack.tif", tmp_path / "truth.csv"
    args = ("--velocity", "45um/s", "--static-time", "20s", "--duration", "4s", "--frames", "3",
            "--frame-size", "240x200", "--pixel-size", "1.5um", "--sliding-direction", "30",
            "--seed", "11", "--n-gel", "1.45")
    cli("images", "synth", "--out", str(stack), "--truth", str(truth), *args)
    s = ps.synth_images(velocity="45um/s", static_time="20s", duration="4s", frames=3,
                        frame_size=(240, 200), pixel_size="1.5um", sliding_direction=30,
                        seed=11, n_gel=1.45)
    assert s.frames.shape == (3, 200, 240) and s.frames.dtype == np.float32
    np.testing.assert_array_equal(s.frames, ps.read_stack(stack))
    expected = _truth_columns(truth.read_text())
    assert list(s.truth) == list(expected)
    for key, column in expected.items():
        np.testing.assert_array_equal(s.truth[key], column, err_msg=key)
    assert s.truth["zeta"][-1] < 1.0  # sliding: the rear has receded
    assert list(s.to_pandas().columns) == list(expected)
    # an indentation by default, and bad options by name
    assert len(ps.synth_images(duration="10s", frames=2, frame_size=64, pixel_size="4um")) == 2
    with pytest.raises(ps.InvalidInputError, match="frames"):
        ps.synth_images(frames=1)
    with pytest.raises(ps.InvalidInputError, match="model"):
        ps.synth_images(velocity="10um/s", model="ellipse")


def test_a_campaign_naming_a_stack_fits_as_the_cli_fits_it(tmp_path, cli, cli_json):
    cli("images", "synth", "--out", str(tmp_path / "stack.tif"), "--duration", "30s",
        "--frames", "6", "--seed", "3")
    campaign = tmp_path / "campaign.toml"
    campaign.write_text(
        '[[run]]\nkind = "indentation"\nload = "200mN"\n'
        '[run.stack]\npath = "stack.tif"\npixel_size = "0.95um"\n'
        'frame_interval = "5s"\nstart_time = "5s"\nsliding_direction = 0\n'
    )
    assert ps.fit_campaign(campaign).to_dict() == cli_json("fit", "campaign", str(campaign))
    campaign.write_text(campaign.read_text().replace('frame_interval = "5s"\n', ""))
    with pytest.raises(ps.PoroslideError, match="frame_interval and frame_times"):
        ps.fit_campaign(campaign)


def test_optics_defaults_are_the_librarys(tmp_path, cli):
    import json

    stack = tmp_path / "stack.tif"
    cli("images", "synth", "--out", str(stack), "--duration", "20s", "--frames", "2", "--seed", "3")
    report = json.loads(cli("images", "measure", str(stack), "--pixel-size", "0.95um",
                            "--frame-interval", "2s", "--sliding-direction", "0", "--json").stdout)
    # the CLI's default optics (the library's OpticsSpec::default(), in its report)
    optics = report["config"]["optics"]
    assert dict(ps.OPTICS_DEFAULTS) == {
        "wavelength": optics["wavelength_m"], "bandwidth": optics["bandwidth_fwhm_m"],
        "illumination_na": optics["illumination_na"], "n_glass": optics["substrate_index"],
        "n_gel": optics["film_index"], "n_water": optics["water_index"], "n_sphere": optics["sphere_index"],
    }
    with pytest.raises(TypeError):
        ps.OPTICS_DEFAULTS["n_gel"] = 1.5  # type: ignore[index]
    # no option and every option at its default are the same measurement
    plain = ps.measure_contact(stack, pixel_size="0.95um", frame_interval="2s", sliding_direction=0)
    given = ps.measure_contact(stack, pixel_size="0.95um", frame_interval="2s", sliding_direction=0,
                               **ps.OPTICS_DEFAULTS)
    assert plain.to_dict() == given.to_dict()
    assert plain.to_dict()["measurements"] == report["measurements"]
    other = ps.measure_contact(stack, pixel_size="0.95um", frame_interval="2s", sliding_direction=0,
                               illumination_na=0.2)
    assert other.to_dict() != plain.to_dict()
    with pytest.raises(ps.InvalidInputError, match="unknown option 'n_film'.*n_gel"):
        ps.measure_contact(stack, pixel_size="0.95um", frame_interval="2s", n_film=1.4)
    with pytest.raises(ps.InvalidInputError, match="wavelength"):
        ps.synth_images(frames=2, wavelength="5N")
