"""``gearsim train`` on a tiny spec: the model file is the same bit for bit on a retrain,
whatever the worker count; ``gearsim diagnose --model`` reports both verdicts; crafted or
missing model files and bad specs are refused in one line with nothing written."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from gearsim.cli.main import app
from gearsim.learn import load_model, train


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    from .conftest import TINY_SPEC

    folder = tmp_path_factory.mktemp("train")
    spec = folder / "tiny.toml"
    spec.write_text(TINY_SPEC)
    summary = train(spec, folder / "a.model", workers=0)
    return folder, spec, summary


def test_train_writes_a_loadable_model(trained):
    folder, _, summary = trained
    model = load_model(folder / "a.model")
    assert summary.n_records == 16  # 8 cases at 48 and 12 kHz
    assert summary.per_class == {"none": 4, "inner": 4, "outer": 4, "ball": 4}
    assert model.spec_hash == summary.spec_hash
    assert model.training["feature_fs_hz"] == [48000.0, 12000.0]
    assert summary.training_accuracy > 0.5
    assert (folder / "a.model.dataset" / "manifest.json").is_file()


def test_retrain_is_bit_identical(trained):
    folder, spec, _ = trained
    # A new dataset folder (simulated again) and another worker count.
    train(spec, folder / "b.model", dataset=folder / "other.dataset", workers=2)
    assert (folder / "a.model").read_bytes() == (folder / "b.model").read_bytes()


def _simulated_inner(folder):
    out = folder / "inner.npz"
    result = CliRunner().invoke(
        app,
        [
            "simulate", "--fault", "inner", "--set", "bearings.2.preset=skf6205",
            "--set", "sampling.duration_s=0.6", "--set", "sampling.n_samples=28800",
            "--out", str(out), "--no-progress",
        ],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    return out


def test_diagnose_with_model_json(trained):
    folder, _, _ = trained
    rec = _simulated_inner(folder)
    result = CliRunner().invoke(
        app, ["diagnose", str(rec), "--model", str(folder / "a.model"), "--json"]
    )
    assert result.exit_code == 0, result.output
    doc = json.loads(result.stdout)
    assert doc["verdict"] in ("none", "inner", "outer", "ball")
    assert doc["rule_verdict"] in ("none", "inner", "outer", "ball", "cage", "uncertain")
    p = doc["probabilities"]
    assert set(p) == {"none", "inner", "outer", "ball"}
    assert abs(sum(p.values()) - 1.0) < 1e-9
    assert doc["verdict"] == max(p, key=p.get)
    assert doc["model"]["spec_hash"] == load_model(folder / "a.model").spec_hash
    text = CliRunner().invoke(app, ["diagnose", str(rec), "--model", str(folder / "a.model")])
    assert text.exit_code == 0, text.output
    assert f"model verdict: {doc['verdict']}" in text.stdout
    assert f"rule-based verdict: {doc['rule_verdict']}" in text.stdout


def test_diagnose_refuses_a_crafted_model(trained, tmp_path):
    import zipfile

    folder, _, _ = trained
    evil = tmp_path / "evil.model"
    with zipfile.ZipFile(folder / "a.model") as src, zipfile.ZipFile(evil, "w") as dst:
        for name in src.namelist():
            dst.writestr(name, src.read(name))
        dst.writestr("extra.pkl", b"\x80\x04K\x01.")
    rec = _simulated_inner(tmp_path)
    result = CliRunner().invoke(app, ["diagnose", str(rec), "--model", str(evil)])
    assert result.exit_code == 2
    lines = result.output.strip().splitlines()
    assert lines == ["error: model evil.model: not a gearsim model file (unexpected member "
                     "'extra.pkl')"]  # fmt: skip


def test_train_bad_spec_one_line_nothing_written(tmp_path, tiny_spec):
    bad = tmp_path / "bad.toml"
    bad.write_text(tiny_spec.read_text().replace("[48000.0, 12000.0]", "[7000.0]"))
    out = tmp_path / "m.model"
    result = CliRunner().invoke(app, ["train", str(bad), "--out", str(out)])
    assert result.exit_code == 2
    assert result.output.strip().splitlines() == [
        "error: model.feature_fs_hz: 7000 Hz must be the dataset's 48000 Hz divided by an "
        "integer 1 to 16"
    ]
    assert not out.exists()
    assert not (tmp_path / "m.model.dataset").exists()


def test_train_cli_prints_the_summary(tmp_path, tiny_spec):
    out = tmp_path / "m.model"
    result = CliRunner().invoke(
        app, ["train", str(tiny_spec), "--out", str(out), "-j", "0", "--no-progress"]
    )
    assert result.exit_code == 0, result.output
    assert "16 records (none: 4, inner: 4, outer: 4, ball: 4)" in result.stdout
    model = load_model(out)
    assert np.all(np.isfinite(model.classifier.coef))


@pytest.mark.real_data
def test_diagnose_a_cwru_record_with_a_model(trained, real_file):
    folder, _, _ = trained
    rec = real_file("cwru/12k_Drive_End_IR007_1_106.mat")
    result = CliRunner().invoke(
        app,
        [
            "diagnose", str(rec), "--channel", "DE", "--bearing-type", "skf6205",
            "--model", str(folder / "a.model"), "--json",
        ],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    doc = json.loads(result.stdout)
    assert doc["rule_verdict"] == "inner"
    assert doc["verdict"] == max(doc["probabilities"], key=doc["probabilities"].get)
    assert doc["record_samples"] / doc["fs_hz"] > 10.0  # a 10 s record ...
    assert doc["model"]["elapsed_s"] < 1.0  # ... classified in under a second


def test_the_example_spec_trains_one_model_for_both_ends_and_rates():
    from pathlib import Path

    from gearsim.learn.spec import load_train_spec

    path = Path(__file__).resolve().parents[2] / "examples" / "cwru_sim2real.toml"
    spec = load_train_spec(path)
    assert spec.feature_fs_hz == (48000.0, 12000.0)
    assert [c.fault for c in spec.dataset.classes] == ["none", "inner", "outer", "ball"]
    base = spec.dataset.base_config()
    assert [b.preset for b in base.bearings[:2]] == ["skf6205", "skf6203"]  # DE, FE
    assert set(spec.dataset.sweep["fault.bearing"].choices) == {1, 2}
    assert set(spec.dataset.class_sweep(0)["sensor.bearing"].choices) == {1, 2}


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["-j", "-1"], "error: --workers must be 0 or more, got -1"),
        (["--out", "."], "error: --out"),
    ],
)
def test_train_bad_options_one_line(tmp_path, tiny_spec, args, message):
    out = ["--out", str(tmp_path / "m.model")] if "--out" not in args else []
    result = CliRunner().invoke(app, ["train", str(tiny_spec), *out, *args])
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(message), result.output
    assert not (tmp_path / "m.model").exists()


def test_diagnose_missing_model_one_line(tmp_path):
    rec = _simulated_inner(tmp_path)
    result = CliRunner().invoke(app, ["diagnose", str(rec), "--model", str(tmp_path / "no.model")])
    assert result.exit_code == 2
    assert result.output.strip().splitlines() == [
        "error: model no.model: cannot read (No such file or directory)"
    ]
