"""A measured background under the simulated records: its level, its draw and its spec."""

from __future__ import annotations

import numpy as np
import pytest

from gearsim.config import ConfigError
from gearsim.io.signal_files import write_signal
from gearsim.learn.background import load_background, mix_background
from gearsim.learn.spec import load_train_spec
from gearsim.learn.trainer import fit_model
from gearsim.simulate import simulate

from .conftest import TINY_SPEC


def test_the_background_goes_in_at_the_drawn_level():
    # RMS(signal) / RMS(segment) is the drawn ratio; the draw is uniform over the range, so
    # a range of one value fixes it: 20 dB means the segment at a tenth of the signal's RMS.
    rng = np.random.default_rng(0)
    signal = rng.standard_normal(4000)
    background = 3.0 * np.sin(np.arange(10_000) * 0.1)
    mixed = mix_background(signal, background, (20.0, 20.0), np.random.default_rng(1))
    added = mixed - signal
    assert np.sqrt(np.mean(added**2)) == pytest.approx(0.1 * signal.std(), rel=1e-3)
    # The added part is a segment of the background (here a sinusoid): its spectrum's peak
    # is the background's frequency, 0.1 rad per sample.
    peak = np.argmax(np.abs(np.fft.rfft(added)))
    assert peak / added.size * 2 * np.pi == pytest.approx(0.1, abs=2 * np.pi / added.size)


def test_the_same_generator_gives_the_same_mix_and_another_another():
    signal = np.random.default_rng(0).standard_normal(1000)
    background = np.random.default_rng(1).standard_normal(3000)
    a = mix_background(signal, background, (-10.0, 10.0), np.random.default_rng([7, 3]))
    b = mix_background(signal, background, (-10.0, 10.0), np.random.default_rng([7, 3]))
    c = mix_background(signal, background, (-10.0, 10.0), np.random.default_rng([7, 4]))
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)


def test_a_background_shorter_than_the_record_is_repeated():
    signal = np.ones(2500) + np.random.default_rng(0).standard_normal(2500)
    mixed = mix_background(signal, np.sin(np.arange(1000.0)), (0.0, 0.0), np.random.default_rng(2))
    assert mixed.shape == signal.shape and np.all(np.isfinite(mixed))


@pytest.fixture
def healthy_file(tmp_path):
    # A simulated healthy record stands for the measured one (a gearsim file with its rate).
    sig = simulate(
        {"sampling": {"n_samples": 24000}, "solver": {"settle_s": 0.01}, "sensor": {"bearing": 2}}
    )
    path = tmp_path / "healthy.h5"
    write_signal(sig, path)
    return path


def _spec_with_background(tmp_path, healthy_file, ratio="[-10.0, 10.0]"):
    text = TINY_SPEC + (
        "\n[model.background]\n"
        f'file = "{healthy_file.name}"\n'
        'channels = {2 = "acceleration"}\n'
        f"ratio_db = {ratio}\n"
    )
    path = tmp_path / "bg.toml"
    path.write_text(text)
    return path


def test_the_spec_takes_a_background_relative_to_itself(tmp_path, healthy_file, tiny_spec):
    spec = load_train_spec(_spec_with_background(tmp_path, healthy_file))
    assert spec.background is not None and spec.background.file == healthy_file
    assert spec.hash() != load_train_spec(tiny_spec).hash()
    loaded = load_background(spec.background, 12000.0)
    assert set(loaded) == {2} and loaded[2].size == 6000  # 24000 samples at 48 kHz -> 12 kHz


@pytest.mark.parametrize(
    ("ratio", "message"),
    [
        ("[10.0, -10.0]", "model.background.ratio_db: must be"),
        ("[-50.0, 0.0]", "model.background.ratio_db: must be"),
        ('"loud"', "model.background.ratio_db: must be"),
    ],
)
def test_a_bad_background_is_refused_in_one_line(tmp_path, healthy_file, ratio, message):
    with pytest.raises(ConfigError, match=message):
        load_train_spec(_spec_with_background(tmp_path, healthy_file, ratio))


def test_a_missing_background_file_is_named(tmp_path, healthy_file):
    path = _spec_with_background(tmp_path, healthy_file)
    healthy_file.unlink()
    with pytest.raises(ConfigError, match=r"model\.background\.file: no such file"):
        load_train_spec(path)


def test_the_background_changes_the_training_features(tmp_path, healthy_file, tiny_spec):
    from gearsim.dataset import generate

    plain = load_train_spec(tiny_spec)
    with_background = load_train_spec(_spec_with_background(tmp_path, healthy_file))
    folder = tmp_path / "data"
    generate(plain.dataset, folder, workers=0)
    a, _, _ = fit_model(plain, folder)
    b, _, _ = fit_model(with_background, folder)
    again, _, _ = fit_model(with_background, folder)
    assert not np.array_equal(a.classifier.mean, b.classifier.mean)
    assert np.array_equal(b.classifier.mean, again.classifier.mean)
    assert b.training["background"]["file"] == healthy_file.name
    assert len(b.training["background"]["sha256"]) == 64
