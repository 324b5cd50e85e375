"""Inputs and results cross process boundaries (pickle): multiprocessing and
concurrent.futures work unchanged, and a worker process computes the same bits."""

import pickle
from concurrent.futures import ProcessPoolExecutor

import numpy as np

import poroslide as ps


def _slide(args):
    contact, velocity, static_time = args
    return ps.slide(contact, velocity=velocity, static_time=static_time, duration="30s", points=61)


def test_process_pool_gives_the_serial_results():
    contact = ps.Contact(ps.Film.pdma(), radius="25.9mm", load="200mN")
    jobs = [(contact, v, t) for v in ("10um/s", "45um/s") for t in (2.0, 30.0)]
    serial = [_slide(j) for j in jobs]
    with ProcessPoolExecutor(max_workers=2) as pool:
        parallel = list(pool.map(_slide, jobs))
    for a, b in zip(serial, parallel):
        assert a == b
        np.testing.assert_array_equal(a.ft, b.ft)


def test_fit_and_config_objects_pickle():
    data = ps.synth_indentation(load="200mN", noise="0.5um", seed=4)
    fit = ps.fit_indentation(data.t, data.a, load="200mN")
    for obj in (data, fit, ps.NumericalConfig(harmonics=16), ps.Film.pdma(), ps.Slide(10.0, "45um/s")):
        assert pickle.loads(pickle.dumps(obj)) == obj
