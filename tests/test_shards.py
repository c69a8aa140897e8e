"""Dataset storage: shard plans, paper splits, atomic resumable generation, integrity checks."""

import json

import numpy as np
import pytest

from drake_catch.learning.errors import DatasetError
from drake_catch.learning.shards import (
    MANIFEST,
    generate,
    load_split,
    plan_shards,
    read_manifest,
    split_like_paper,
)

SPLITS = {"train": 7, "validation": 2, "test": 3}


def make_shard(plan):
    index = np.arange(plan.first_index, plan.first_index + plan.count)
    return {"index": index, "square": index**2}


def test_plan_covers_every_sample_once_in_order():
    plans = plan_shards(SPLITS, 3)
    assert [p.filename for p in plans] == ["train-00000.npz", "train-00001.npz",
                                           "train-00002.npz", "validation-00000.npz",
                                           "test-00000.npz"]
    indices = [i for p in plans for i in range(p.first_index, p.first_index + p.count)]
    assert indices == list(range(12))


def test_split_like_paper_keeps_the_proportions_and_one_per_split():
    assert split_like_paper(6296, (5437, 376, 483)) == (5437, 376, 483)
    assert split_like_paper(459, (379, 40, 40)) == (379, 40, 40)
    assert split_like_paper(3, (379, 40, 40)) == (1, 1, 1)
    with pytest.raises(ValueError, match="at least 3"):
        split_like_paper(2, (379, 40, 40))


def test_generation_lists_checksummed_shards_and_loads_in_order(tmp_path):
    manifest = generate(tmp_path, "toy", {"a": 1}, SPLITS, 3, make_shard)
    assert manifest["complete"] and len(manifest["shards"]) == 5
    train = load_split(tmp_path, "train", "toy")
    np.testing.assert_array_equal(train["index"], np.arange(7))
    np.testing.assert_array_equal(load_split(tmp_path, "test", "toy")["square"], [81, 100, 121])
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temporaries


def test_interrupted_generation_resumes_without_loss_or_duplicates(tmp_path):
    calls = []

    def failing(plan):
        if plan.filename == "validation-00000.npz" and not calls:
            calls.append(plan.filename)
            raise KeyboardInterrupt  # as if killed while making the fourth shard
        return make_shard(plan)

    with pytest.raises(KeyboardInterrupt):
        generate(tmp_path, "toy", {"a": 1}, SPLITS, 3, failing)
    manifest = read_manifest(tmp_path)
    assert not manifest["complete"]
    written = sorted(manifest["shards"])
    assert written == ["train-00000.npz", "train-00001.npz", "train-00002.npz"]
    before = {name: (tmp_path / name).read_bytes() for name in written}
    with pytest.raises(DatasetError, match="did not finish"):
        load_split(tmp_path, "train", "toy")

    made = []

    def counting(plan):
        made.append(plan.filename)
        return make_shard(plan)

    generate(tmp_path, "toy", {"a": 1}, SPLITS, 3, counting)
    assert made == ["validation-00000.npz", "test-00000.npz"]  # nothing redone
    for name, data in before.items():
        assert (tmp_path / name).read_bytes() == data  # nothing rewritten
    every = np.concatenate([load_split(tmp_path, s, "toy")["index"] for s in SPLITS])
    np.testing.assert_array_equal(every, np.arange(12))


def test_another_config_in_the_same_folder_is_refused(tmp_path):
    generate(tmp_path, "toy", {"a": 1}, SPLITS, 3, make_shard)
    with pytest.raises(DatasetError, match=r"another config .*use a new --out folder"):
        generate(tmp_path, "toy", {"a": 2}, SPLITS, 3, make_shard)


def test_missing_or_altered_shard_is_named(tmp_path):
    generate(tmp_path, "toy", {"a": 1}, SPLITS, 3, make_shard)
    shard = tmp_path / "test-00000.npz"
    data = bytearray(shard.read_bytes())
    data[len(data) // 2] ^= 0xFF
    shard.write_bytes(bytes(data))
    with pytest.raises(DatasetError, match=r"test-00000\.npz: checksum differs"):
        load_split(tmp_path, "train", "toy")  # any split: training must not start
    shard.unlink()
    with pytest.raises(DatasetError, match=r"test-00000\.npz: shard listed in the manifest is "
                                           "missing"):
        load_split(tmp_path, "train", "toy")


def test_wrong_kind_missing_folder_and_broken_manifest(tmp_path):
    generate(tmp_path, "toy", {"a": 1}, SPLITS, 3, make_shard)
    with pytest.raises(DatasetError, match="a toy dataset, expected a trajectories dataset"):
        load_split(tmp_path, "train", "trajectories")
    with pytest.raises(DatasetError, match="no such dataset folder"):
        load_split(tmp_path / "nowhere", "train", "toy")
    (tmp_path / MANIFEST).write_text("{not json")
    with pytest.raises(DatasetError, match="unreadable manifest"):
        load_split(tmp_path, "train", "toy")
    (tmp_path / MANIFEST).write_text(json.dumps({"kind": "toy"}))
    with pytest.raises(DatasetError, match="no 'format_version' entry"):
        load_split(tmp_path, "train", "toy")
