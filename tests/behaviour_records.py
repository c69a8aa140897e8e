"""A fixed set of seeded throws whose records must not change when the code is reshaped.

Each case names a scenario file (relative to the checkout, or "" for the defaults), the
pipeline flags the CLI would apply, and one seed of the tuning block. `python
tests/behaviour_records.py` simulates them and writes tests/data/behaviour_records.json;
tests/test_behaviour_records.py simulates them again and compares every field. The
first eight were recorded before the layering of issue 30 moved any code (drake-catch
0.13.0, 183748c); the next four (issue 32: one throw of every pipeline in the fast suite)
after issue 31; the measured-latency case (issue 36) after issue 32's work. The script
records only the cases the file lacks; `--all` records every case again.
"""

from __future__ import annotations

import json
import sys
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RECORDS_FILE = ROOT / "tests" / "data" / "behaviour_records.json"


@dataclass(frozen=True)
class Case:
    name: str
    scenario_file: str
    localizer: str | None
    predictor: str | None
    seed: int
    # Dotted scenario keys set after the file is loaded, as an experiment's --param does.
    overrides: tuple[tuple[str, str], ...] = ()


CASES = (
    Case("oracle", "", None, "oracle", 0),
    Case("oracle_far", "", None, "oracle", 1),
    Case("colour_ekf", "", "colour", "ekf", 0),
    Case("colour_ballistic", "", "colour", "ballistic", 1),
    Case("cnn_cnn", "", "cnn", "cnn", 0),
    Case("cnn_mask_long_predictor", "examples/scenarios/cnn_mask_long_predictor.yaml",
         None, None, 1),
    Case("identified_flight_ekf", "examples/scenarios/identified_flight.yaml", "colour", "ekf",
         2),
    Case("foam_ball_colour_ekf", "examples/scenarios/foam_ball.yaml", "colour", "ekf", 0),
    Case("colour_cnn", "", "colour", "cnn", 2),
    Case("cnn_ballistic", "", "cnn", "ballistic", 3),
    Case("cnn_mask_ekf", "", "cnn_mask", "ekf", 0),
    Case("cnn_mask_cnn", "", "cnn_mask", "cnn", 1),
    # Issue 36: our chain's measured latency, behind the README's 98.5 %.
    Case("identified_flight_measured_latency", "examples/scenarios/identified_flight.yaml",
         "colour", "ekf", 2, (("predictor.latency.preset", "measured"),)),
)


def case_scenario(case: Case):
    """The case's scenario with its pipeline flags applied, as `simulate` would."""
    from drake_catch.experiments.overrides import set_parameter
    from drake_catch.scenario import Scenario, load_scenario

    scenario = load_scenario(ROOT / case.scenario_file) if case.scenario_file else Scenario()
    if case.predictor:
        scenario.predictor.name = case.predictor
    if case.localizer:
        scenario.perception.localizer = case.localizer
    for key, value in case.overrides:
        scenario = set_parameter(scenario, key, value)
    return scenario


def simulate_case(case: Case) -> dict:
    """The throw record `simulate --json` would print for the case's seed."""
    from drake_catch.cell import build_cell
    from drake_catch.experiments.records import throw_record
    from drake_catch.seeds import distance_for_seed

    scenario = case_scenario(case)
    cell = build_cell(scenario)
    throw = cell.sample_throw(distance_for_seed(case.seed, scenario.throw.distances_m),
                              case.seed)
    return json.loads(json.dumps(throw_record(throw, cell.simulate(throw), scenario)))


def main(argv: list[str]) -> int:
    records = {} if "--all" in argv or not RECORDS_FILE.exists() else json.loads(
        RECORDS_FILE.read_text())
    added = [case.name for case in CASES if case.name not in records]
    for case in CASES:
        if case.name in added:
            records[case.name] = simulate_case(case)
    RECORDS_FILE.write_text(json.dumps(records, indent=1, sort_keys=True) + "\n")
    print(f"recorded {', '.join(added) or 'nothing new'} in {RECORDS_FILE}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
