"""Artefacts: atomic writes, contract attributes, input hashing."""

import h5py
import pytest

from tirerr_cli import artefacts


def test_open_artefact_stamps_contract_attrs(tmp_path):
    p = tmp_path / "x.h5"
    with artefacts.open_artefact(p, "gen-road", "abc", "name: x\n") as f:
        f["d"] = [1, 2, 3]
    with h5py.File(p) as f:
        for k in ("tirerr_version", "stage", "created_utc", "inputs_sha256"):
            assert k in f.attrs
        assert f.attrs["stage"] == "gen-road"
        assert artefacts.read_config_yaml(p) == "name: x\n"
    assert artefacts.stored_inputs_sha256(p) == "abc"


def test_failed_write_leaves_old_file_and_no_temp(tmp_path):
    p = tmp_path / "x.h5"
    with artefacts.open_artefact(p, "s", "old", "") as f:
        f["d"] = [1]
    with pytest.raises(RuntimeError):
        with artefacts.open_artefact(p, "s", "new", "") as f:
            f["d"] = [2]
            raise RuntimeError("interrupted")
    assert artefacts.stored_inputs_sha256(p) == "old"
    assert sorted(q.name for q in tmp_path.iterdir()) == ["x.h5"]


def test_inputs_hash_depends_on_sections_files_and_upstream(tmp_path):
    data = tmp_path / "d.csv"
    data.write_text("a\n1\n")
    up = tmp_path / "up.h5"
    with artefacts.open_artefact(up, "s", "u1", ""):
        pass
    h0 = artefacts.inputs_sha256({"road": {"seed": 1}}, [data], [up])
    assert h0 == artefacts.inputs_sha256({"road": {"seed": 1}}, [data], [up])
    assert h0 != artefacts.inputs_sha256({"road": {"seed": 2}}, [data], [up])
    data.write_text("a\n2\n")
    h1 = artefacts.inputs_sha256({"road": {"seed": 1}}, [data], [up])
    assert h1 != h0
    with artefacts.open_artefact(up, "s", "u2", ""):
        pass
    assert artefacts.inputs_sha256({"road": {"seed": 1}}, [data], [up]) != h1
