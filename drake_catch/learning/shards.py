"""Datasets on disk: compressed .npz shards listed, with checksums, in a manifest.

A dataset folder holds `manifest.json` and shards `<split>-<NNNNN>.npz`. Every shard
is generated from (seed, shard number) alone, so an interrupted generation resumes at
the first shard the manifest does not list: nothing written before is redone, lost or
duplicated. Shards and the manifest are written to a temporary name and renamed, so a
kill leaves either the old file or the new one, never half of one.
"""

from __future__ import annotations

import hashlib
import io
import json
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from drake_catch.files import write_bytes_atomically
from drake_catch.learning.errors import DatasetError
from drake_catch.seeds import is_evaluation_seed

MANIFEST = "manifest.json"
FORMAT_VERSION = 1


@dataclass(frozen=True)
class ShardPlan:
    """One shard to generate: its split, its number in the split, its sample indices."""

    split: str
    number: int
    first_index: int
    count: int

    @property
    def filename(self) -> str:
        return f"{self.split}-{self.number:05d}.npz"


def plan_shards(split_sizes: dict[str, int], shard_size: int) -> list[ShardPlan]:
    """Cuts each split into shards of at most `shard_size` samples, in split order."""
    plans, index = [], 0
    for split, size in split_sizes.items():
        for number, start in enumerate(range(0, size, shard_size)):
            count = min(shard_size, size - start)
            plans.append(ShardPlan(split, number, index, count))
            index += count
    return plans


def sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as stream:
        for block in iter(lambda: stream.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def write_shard(path: Path, arrays: dict[str, np.ndarray]) -> str:
    """Writes one compressed shard atomically; returns its SHA-256."""
    buffer = io.BytesIO()
    np.savez_compressed(buffer, **arrays)
    write_bytes_atomically(path, buffer.getvalue())
    return hashlib.sha256(buffer.getvalue()).hexdigest()


def write_manifest(folder: Path, manifest: dict) -> None:
    write_bytes_atomically(folder / MANIFEST, (json.dumps(manifest, indent=1) + "\n").encode())


def read_manifest(folder: Path) -> dict:
    """The manifest, or a DatasetError naming what is wrong with it."""
    path = Path(folder) / MANIFEST
    if not Path(folder).is_dir():
        raise DatasetError(f"{folder}: no such dataset folder")
    if not path.is_file():
        raise DatasetError(f"{path}: missing (not a dataset folder, or never generated)")
    try:
        manifest = json.loads(path.read_text())
    except (OSError, ValueError) as error:
        raise DatasetError(f"{path}: unreadable manifest ({error})") from None
    for key in ("kind", "format_version", "splits", "shards", "complete"):
        if key not in manifest:
            raise DatasetError(f"{path}: manifest has no {key!r} entry")
    return manifest


def generate(folder: Path, kind: str, config: dict, split_sizes: dict[str, int],
             shard_size: int, make_shard: Callable[[ShardPlan], dict[str, np.ndarray]],
             progress: Callable[[Iterable, int, int], Iterable] | None = None,
             map_shards: Callable | None = None) -> dict:
    """Generates (or resumes) a dataset; returns the finished manifest.

    `make_shard(plan)` returns the shard's arrays, each with `plan.count` rows.
    `map_shards(make_shard, plans)` may run them in parallel (in any order);
    `progress(iterable, done, total)` wraps the stream of finished shards.
    A folder holding another kind, config or split is refused rather than mixed in.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    plans = plan_shards(split_sizes, shard_size)
    identity = {"kind": kind, "format_version": FORMAT_VERSION, "config": config,
                "splits": split_sizes, "shard_size": shard_size}
    if (folder / MANIFEST).exists():
        manifest = read_manifest(folder)
        for key, value in identity.items():
            if manifest.get(key) != value:
                raise DatasetError(
                    f"{folder / MANIFEST}: holds a dataset with another {key} "
                    f"({manifest.get(key)!r}, asked for {value!r}); use a new --out folder")
        _verify_listed(folder, manifest)
    else:
        manifest = {**identity, "shards": {}, "complete": False}
        write_manifest(folder, manifest)
    todo = [plan for plan in plans if plan.filename not in manifest["shards"]]
    finished = (map_shards or _serial_map)(make_shard, todo)
    if progress is not None:
        finished = progress(finished, len(plans) - len(todo), len(plans))
    for plan, arrays in finished:
        _check_rows(plan, arrays)
        digest = write_shard(folder / plan.filename, arrays)
        manifest["shards"][plan.filename] = {"split": plan.split, "first_index": plan.first_index,
                                             "count": plan.count, "sha256": digest}
        write_manifest(folder, manifest)
    manifest["complete"] = True
    write_manifest(folder, manifest)
    return manifest


def _serial_map(make_shard, plans):
    for plan in plans:
        yield plan, make_shard(plan)


def _check_rows(plan: ShardPlan, arrays: dict[str, np.ndarray]) -> None:
    for name, array in arrays.items():
        if len(array) != plan.count:
            raise AssertionError(f"{plan.filename}: {name} has {len(array)} rows, "
                                 f"expected {plan.count}")


def _verify_listed(folder: Path, manifest: dict) -> None:
    for filename, entry in manifest["shards"].items():
        path = folder / filename
        if not path.is_file():
            raise DatasetError(f"{path}: shard listed in the manifest is missing")
        if sha256(path) != entry["sha256"]:
            raise DatasetError(f"{path}: checksum differs from the manifest's "
                               "(the shard was altered or truncated)")


def load_split(folder: Path, split: str, kind: str) -> dict[str, np.ndarray]:
    """Every array of one split, concatenated in sample order, after checking the dataset.

    Refuses (DatasetError, naming the file) an incomplete dataset, another kind, and a
    missing or altered shard of any split, so training never starts on broken data.
    """
    folder = Path(folder)
    manifest = read_manifest(folder)
    if manifest["kind"] != kind:
        raise DatasetError(f"{folder / MANIFEST}: a {manifest['kind']} dataset, "
                           f"expected a {kind} dataset")
    if not manifest["complete"]:
        raise DatasetError(f"{folder / MANIFEST}: generation did not finish; "
                           "run the same dataset command again to resume it")
    if split not in manifest["splits"]:
        raise DatasetError(f"{folder / MANIFEST}: no {split!r} split "
                           f"(has {', '.join(manifest['splits'])})")
    _verify_listed(folder, manifest)
    expected = plan_shards(manifest["splits"], manifest["shard_size"])
    missing = [p.filename for p in expected if p.filename not in manifest["shards"]]
    if missing:
        raise DatasetError(f"{folder / missing[0]}: shard missing from the manifest")
    parts: dict[str, list[np.ndarray]] = {}
    for plan in (p for p in expected if p.split == split):
        try:
            with np.load(folder / plan.filename) as shard:
                for name in shard.files:
                    parts.setdefault(name, []).append(shard[name])
        except (OSError, ValueError) as error:
            raise DatasetError(f"{folder / plan.filename}: unreadable shard ({error})") from None
    return {name: np.concatenate(arrays) for name, arrays in parts.items()}


# Words drawn per sample seed; a run of 8 reserved ones has odds of about 1e-43.
_SEED_WORDS = 8


def sample_seed(seed: int, index: int) -> int:
    """A 32-bit seed for sample `index` of a dataset generated with `seed`.

    The first word of SeedSequence([seed, index]) that is not a seed the tests, tuning or
    published experiments throw (drake_catch.seeds.is_evaluation_seed): a network never
    trains on a throw it is measured on. About one sample in 200,000 skips a word; none
    of the shipped networks' datasets did (tests/test_experiment_engine.py).
    """
    words = np.random.SeedSequence([seed, index]).generate_state(_SEED_WORDS)
    for word in words:
        if not is_evaluation_seed(int(word)):
            return int(word)
    raise AssertionError(f"{_SEED_WORDS} reserved seeds in a row for ({seed}, {index})")


def split_like_paper(total: int, paper: tuple[int, int, int]) -> tuple[int, int, int]:
    """`total` samples cut into train/validation/test in the paper's proportions.

    Each split gets at least one sample, so `total` must be at least 3.
    """
    if total < 3:
        raise ValueError(f"expected at least 3 samples (one per split), got {total}")
    whole = sum(paper)
    validation = max(1, round(total * paper[1] / whole))
    test = max(1, round(total * paper[2] / whole))
    return total - validation - test, validation, test


def load_splits(folder: Path, kind: str) -> dict[str, dict[str, np.ndarray]]:
    """The train, validation and test splits of a dataset (`load_split` each)."""
    return {split: load_split(folder, split, kind) for split in ("train", "validation", "test")}
