"""Model files: the round trip, bit-for-bit writes, and crafted files refused without
executing anything."""

from __future__ import annotations

import io
import json
import pickle
import zipfile
from pathlib import Path

import numpy as np
import pytest

from gearsim.learn.classifier import CLASSES, LinearClassifier
from gearsim.learn.features import FeatureDefinition, feature_names
from gearsim.learn.model_file import ModelFile, ModelFileError, load_model, model_bytes, save_model


def _model(seed: int = 0) -> ModelFile:
    d = FeatureDefinition()
    names = feature_names(d)
    rng = np.random.default_rng(seed)
    f = len(names)
    clf = LinearClassifier(
        classes=CLASSES,
        feature_names=names,
        mean=rng.standard_normal(f),
        scale=rng.uniform(0.5, 2.0, f),
        coef=rng.standard_normal((4, f)),
        intercept=rng.standard_normal(4),
    )
    return ModelFile(clf, d, "0.0.test", "0123456789abcdef", {"records_per_class": {"none": 1}})


def _members(path: Path) -> dict[str, bytes]:
    with zipfile.ZipFile(path) as zf:
        return {n: zf.read(n) for n in zf.namelist()}


def _write(path: Path, members: dict[str, bytes]) -> Path:
    with zipfile.ZipFile(path, "w") as zf:
        for name, data in members.items():
            zf.writestr(name, data)
    return path


def _npy(array: np.ndarray, allow_pickle: bool = False) -> bytes:
    buf = io.BytesIO()
    np.lib.format.write_array(buf, array, allow_pickle=allow_pickle)
    return buf.getvalue()


def test_round_trip(tmp_path):
    m = _model()
    path = save_model(m, tmp_path / "a.model")
    back = load_model(path)
    assert back.spec_hash == m.spec_hash and back.gearsim_version == "0.0.test"
    assert back.definition == m.definition
    assert back.classifier.classes == CLASSES
    np.testing.assert_array_equal(back.classifier.coef, m.classifier.coef)
    x = np.random.default_rng(1).standard_normal(len(m.classifier.feature_names))
    np.testing.assert_array_equal(back.classifier.predict_proba(x), m.classifier.predict_proba(x))
    assert "spec 0123456789abcdef" in repr(back)


def test_same_model_same_bytes(tmp_path):
    assert model_bytes(_model()) == model_bytes(_model())
    assert model_bytes(_model(0)) != model_bytes(_model(1))
    a = save_model(_model(), tmp_path / "a.model").read_bytes()
    b = save_model(_model(), tmp_path / "b.model").read_bytes()
    assert a == b


class _Payload:
    """Unpickling this creates the file named by ``marker``."""

    def __init__(self, marker: str) -> None:
        self.marker = marker

    def __reduce__(self):
        return (Path.touch, (Path(self.marker),))


def test_a_pickle_payload_is_refused_and_never_runs(tmp_path):
    path = save_model(_model(), tmp_path / "a.model")
    marker = tmp_path / "pwned"
    # The payload really runs when unpickled: the check below is meaningful.
    pickle.loads(pickle.dumps(_Payload(str(tmp_path / "control"))))
    assert (tmp_path / "control").exists()
    members = _members(path)
    payload = np.empty(1, dtype=object)
    payload[0] = _Payload(str(marker))
    members["coef.npy"] = _npy(payload, allow_pickle=True)
    bad = _write(tmp_path / "evil.model", members)
    with pytest.raises(ModelFileError) as info:
        load_model(bad)
    message = str(info.value)
    assert "\n" not in message
    assert "coef.npy" in message and "dtype '|O'" in message
    assert not marker.exists()


def test_a_raw_pickle_under_an_npy_name_is_refused(tmp_path):
    members = _members(save_model(_model(), tmp_path / "a.model"))
    members["mean.npy"] = pickle.dumps(_Payload(str(tmp_path / "pwned")))
    with pytest.raises(ModelFileError, match=r"mean\.npy is not a \.npy array"):
        load_model(_write(tmp_path / "evil.model", members))
    assert not (tmp_path / "pwned").exists()


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ("extra member", "unexpected member 'code.py'"),
        ("missing member", "no 'intercept.npy'"),
        ("float32 coef", "coef.npy has dtype '<f4'"),
        ("header key", "header: unexpected key 'exec'"),
        ("header format", "header: format 'other'"),
        ("feature names", "feature_names differ"),
        ("definition type", "feature_definition: n_harmonics: must be an integer 1 to 20"),
        ("coef shape", "coef: shape"),
        ("not json", "header is not JSON"),
    ],
)
def test_crafted_files_are_refused_in_one_line(tmp_path, change, message):
    members = _members(save_model(_model(), tmp_path / "a.model"))
    header = json.loads(np.load(io.BytesIO(members["header.npy"])).tobytes())
    if change == "extra member":
        members["code.py"] = b"print('hi')"
    elif change == "missing member":
        del members["intercept.npy"]
    elif change == "float32 coef":
        members["coef.npy"] = _npy(np.zeros((4, len(header["feature_names"])), np.float32))
    elif change == "coef shape":
        members["coef.npy"] = _npy(np.zeros((3, len(header["feature_names"]))))
    elif change == "not json":
        members["header.npy"] = _npy(np.frombuffer(b"{not json", dtype=np.uint8))
    else:
        if change == "header key":
            header["exec"] = "os.system('true')"
        elif change == "header format":
            header["format"] = "other"
        elif change == "definition type":
            header["feature_definition"]["n_harmonics"] = "5"
        elif change == "feature names":
            header["feature_names"] = [*header["feature_names"][:-1], "x"]
        text = json.dumps(header).encode()
        members["header.npy"] = _npy(np.frombuffer(text, dtype=np.uint8))
    with pytest.raises(ModelFileError) as info:
        load_model(_write(tmp_path / "bad.model", members))
    assert message in str(info.value)
    assert "\n" not in str(info.value)


def test_not_a_zip_and_missing_file(tmp_path):
    p = tmp_path / "x.model"
    p.write_bytes(b"\x80\x04K\x01.")  # a pickle
    with pytest.raises(ModelFileError, match="not a zip archive"):
        load_model(p)
    with pytest.raises(ModelFileError, match="cannot read"):
        load_model(tmp_path / "absent.model")
