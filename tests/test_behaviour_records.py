"""The fixed throws of tests/behaviour_records.py re-simulate to their committed records.

The records were written before the package was reshaped (issue 30); every field must
come back: discrete ones exactly, numbers to 1e-9 relative (the same CPU gives the same
bits; the tolerance only forgives the last printed digit of a JSON round trip).
"""

import json
import math

import pytest

from tests.behaviour_records import CASES, RECORDS_FILE, simulate_case

RECORDED = json.loads(RECORDS_FILE.read_text())


def _differences(expected, actual, path=""):
    if isinstance(expected, dict):
        keys = sorted(set(expected) | set(actual))
        return [d for key in keys for d in _differences(expected.get(key), actual.get(key),
                                                        f"{path}.{key}")]
    if isinstance(expected, list) and isinstance(actual, list) and len(expected) == len(actual):
        return [d for i, (e, a) in enumerate(zip(expected, actual))
                for d in _differences(e, a, f"{path}[{i}]")]
    if (isinstance(expected, float) and isinstance(actual, (int, float))
            and not isinstance(actual, bool)):
        same = math.isclose(expected, actual, rel_tol=1e-9, abs_tol=1e-12)
    else:
        same = expected == actual
    return [] if same else [f"{path}: recorded {expected!r}, now {actual!r}"]


def test_every_case_has_a_record():
    assert sorted(RECORDED) == sorted(case.name for case in CASES)


@pytest.mark.parametrize("case", CASES, ids=[case.name for case in CASES])
def test_the_throw_re_simulates_to_its_record(case):
    differences = _differences(RECORDED[case.name], simulate_case(case))
    assert not differences, "\n".join(differences)


def test_a_changed_field_is_reported():
    record = RECORDED["oracle"]
    changed = {**record, "miss_distance_m": record["miss_distance_m"] * (1 + 1e-6)}
    assert _differences(record, changed) == [
        f".miss_distance_m: recorded {record['miss_distance_m']!r}, "
        f"now {changed['miss_distance_m']!r}"]
