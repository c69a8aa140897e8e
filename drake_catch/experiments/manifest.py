"""An experiment folder's manifest: what made its records, checked before any run adds to it.

A folder holds the results of one experiment kind, one base scenario and one package
version. A run that would mix in other results is refused, and nothing there is touched.
"""

from __future__ import annotations

import json
import shlex
import sys
from pathlib import Path

from drake_catch import __version__
from drake_catch.arguments import UsageError
from drake_catch.files import write_text_atomically
from drake_catch.seeds import HELD_OUT_START, block_name

MANIFEST = "experiment.json"
RECORDS = "records.jsonl"


def read_manifest(folder: Path) -> dict | None:
    path = Path(folder) / MANIFEST
    if not path.exists():
        return None
    try:
        manifest = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as error:
        raise UsageError(f"{path}: not an experiment manifest ({error})") from None
    if not isinstance(manifest, dict) or "kind" not in manifest:
        raise UsageError(f"{path}: not an experiment manifest (no 'kind')")
    return manifest


def claim_folder(folder: Path, manifest: dict) -> None:
    """Writes the manifest, or refuses a folder that holds another experiment's results."""
    folder = Path(folder)
    existing = read_manifest(folder)
    if existing is None and (folder / RECORDS).exists():
        raise UsageError(f"{folder}: holds {RECORDS} without {MANIFEST}; use another folder")
    if existing is not None:
        for key, label in (("kind", "experiment"), ("version", "drake-catch version"),
                           ("scenario_sha256", "scenario"), ("param", "swept parameter")):
            if existing.get(key) != manifest.get(key):
                raise UsageError(
                    f"{folder}: holds results of another {label} ({existing.get(key)!r}, "
                    f"this run: {manifest.get(key)!r}); use another folder")
    write_text_atomically(folder / MANIFEST, json.dumps(manifest, indent=1) + "\n")


def new_manifest(kind: str, scenario_yaml: str, scenario_hash: str, **settings) -> dict:
    return {"kind": kind, "version": __version__, "scenario_sha256": scenario_hash,
            "param": settings.pop("param", None), "settings": settings,
            "scenario_yaml": scenario_yaml}


def claim_for_this_command(folder: Path, manifest: dict, first_seed: int) -> None:
    """Claims the folder for the running `experiment` command, named in the manifest.

    Seeds outside the held-out block get a note on stderr: not for publishing.
    """
    manifest["command"] = " ".join(shlex.quote(a) for a in ["experiment", *sys.argv[2:]])
    claim_folder(folder, manifest)
    if block_name(first_seed) != "held-out":
        print(f"drake-catch: note: seeds from {first_seed} are in the "
              f"{block_name(first_seed)} block, not the held-out block (>= "
              f"{HELD_OUT_START}); do not publish these numbers", file=sys.stderr)
