"""`drake-catch experiment budget`: sources turned off on the same throws, their cost."""

import json

import numpy as np
import pytest

from drake_catch.arguments import UsageError
from drake_catch.experiments.budget import Source, budget_entries, parse_source, source_off
from drake_catch.experiments.budget_report import (
    budget_lines,
    budget_rows,
    entry_label,
    pipeline_pair_lines,
    pipeline_pair_rows,
)
from drake_catch.experiments.statistics import paired_difference_interval, wilson_interval
from drake_catch.scenario import Scenario, scenario_from_text
from tests.cli_runner import assert_one_line_error, run_cli, run_main


def _paired_counts(first: np.ndarray, second: np.ndarray) -> tuple[int, int, int, int]:
    return (int(np.sum(first & second)), int(np.sum(first & ~second)),
            int(np.sum(~first & second)), int(np.sum(~first & ~second)))


@pytest.mark.parametrize("p_first, p_second, agreement", [
    (0.6, 0.5, 0.8), (0.1, 0.05, 0.9), (0.9, 0.9, 0.5), (0.5, 0.3, 0.0)])
def test_paired_interval_covers_the_true_difference_95_percent_of_the_time(
        p_first, p_second, agreement):
    """Monte Carlo on correlated pairs: the interval's coverage, counted, not assumed."""
    rng = np.random.default_rng(7)
    n, trials, covered = 100, 2000, 0
    for _ in range(trials):
        # A shared uniform makes the two outcomes agree; an own one decorrelates them.
        shared = rng.random(n)
        own = [np.where(rng.random(n) < agreement, shared, rng.random(n)) for _ in range(2)]
        first, second = own[0] < p_first, own[1] < p_second
        low, high = paired_difference_interval(*_paired_counts(first, second))
        covered += low <= p_first - p_second <= high
    coverage = covered / trials
    # Monte Carlo error about 0.5 points; near 0 the interval is a little conservative
    # (0.98 at 10 % against 5 %), dropping the correlation term makes it 0.996.
    assert 0.93 <= coverage <= 0.99, coverage


def test_paired_interval_is_antisymmetric_holds_the_estimate_and_never_collapses():
    low, high = paired_difference_interval(30, 12, 4, 54)
    assert low < (12 - 4) / 100 < high
    assert paired_difference_interval(30, 4, 12, 54) == pytest.approx((-high, -low))
    # No discordant throw: a Wald interval has zero width; this one does not.
    low, high = paired_difference_interval(40, 0, 0, 60)
    assert low < 0 < high and high - low > 0.02
    # Uncorrelated margins reduce it to Newcombe's square-and-add of two Wilson intervals.
    both, only_first, only_second, neither = 25, 25, 25, 25  # both * neither = 25 * 25
    l1, u1 = wilson_interval(50, 100)
    low, high = paired_difference_interval(both, only_first, only_second, neither)
    assert low == pytest.approx(-np.hypot(0.5 - l1, u1 - 0.5))
    with pytest.raises(ValueError, match="must not be negative"):
        paired_difference_interval(1, -1, 0, 0)


def test_a_source_is_its_label_and_the_keys_that_turn_it_off():
    scenario = Scenario()
    source = parse_source(["timing", "camera.rolling_shutter_readout_s=0",
                           "camera.colour_depth_offset_s=0"], scenario)
    assert source == Source("timing", (("camera.rolling_shutter_readout_s", 0),
                                       ("camera.colour_depth_offset_s", 0)))
    radar_off = source_off(scenario, parse_source(["radar", "perception.radar=false"],
                                                  scenario))
    assert radar_off.perception.radar is False and scenario.perception.radar is True
    calibrated = source_off(scenario, parse_source(["calibration",
                                                    "calibration_error_scale=0"], scenario))
    assert calibrated.camera.calibration_error.translation_m == [0.0, 0.0, 0.0]


@pytest.mark.parametrize("values, fragment", [
    (["radar"], "--source radar: name at least one KEY=VALUE"),
    (["radar", "perception.radar"], "--source radar: 'perception.radar' is not KEY=VALUE"),
    (["radar", "perception.radr=false"], "--source radar: unknown parameter"),
    (["radar", "perception.radar=7"], "--source radar:"),
    (["a,b", "perception.radar=false"], "a label must be non-empty, without"),
])
def test_a_bad_source_names_itself(values, fragment):
    with pytest.raises(UsageError, match=fragment.replace("(", r"\(")):
        parse_source(values, Scenario())


def test_each_pipeline_gets_its_baseline_and_one_entry_per_source():
    scenario = Scenario()
    sources = [Source("radar", (("perception.radar", False),)),
               Source("drag", (("drag_coefficient", 0.0),))]
    entries = budget_entries(scenario, "lab.yaml", ["oracle", "colour+ekf"], sources)
    assert [e.label for e in entries] == [
        "oracle", "oracle, radar off", "oracle, drag off",
        "colour+ekf", "colour+ekf, radar off", "colour+ekf, drag off"]
    assert entries[1].scenario_file == "lab.yaml with perception.radar=False"
    assert scenario_from_text(entries[1].scenario_yaml).perception.radar is False
    assert scenario_from_text(entries[2].scenario_yaml).aerodynamics.drag_coefficient == 0.0
    assert scenario_from_text(entries[0].scenario_yaml) == scenario


def test_a_variant_is_labelled_as_itself_not_as_a_source_off():
    scenario = Scenario()
    variant = parse_source(["top row", "camera.colour_depth_offset_s=0.0"], scenario,
                           variant=True)
    assert variant.variant and variant.flag == "--variant"
    entries = budget_entries(scenario, "lab.yaml", ["colour+ekf"],
                             [Source("radar", (("perception.radar", False),)), variant])
    assert [e.label for e in entries] == ["colour+ekf", "colour+ekf, radar off",
                                          "colour+ekf, top row"]
    with pytest.raises(UsageError, match="--variant top row: name at least one KEY=VALUE "
                                         "that sets the variant"):
        parse_source(["top row"], scenario, variant=True)


def _record(entry, seed, caught, distance=5.12):
    return {"entry": entry, "seed": seed, "distance_m": distance, "caught": caught}


def test_a_sources_cost_is_counted_throw_by_throw_against_its_own_baseline():
    budget = {"pipelines": ["colour+ekf"],
              "sources": [{"label": "radar", "settings": [["perception.radar", False]]}]}
    off = entry_label("colour+ekf", "radar")
    baseline = [True, True, True, False, False, True]
    without = [True, False, True, True, True, True]
    records = [_record("colour+ekf", s, c) for s, c in enumerate(baseline)]
    records += [_record(off, s, c) for s, c in enumerate(without)]
    records.append(_record(off, 99, True))  # no baseline throw to pair it with: left out
    [row] = budget_rows(budget, records)
    assert row["throws"] == 6 and row["caught_with"] == 4 and row["caught_without"] == 5
    assert (row["only_without"], row["only_with"]) == (2, 1)
    assert row["cost"] == pytest.approx(1 / 6)
    low, high = row["cost_95"]
    assert low < 1 / 6 < high
    assert row["settings"] == {"perception.radar": False}


def test_sources_and_variants_get_their_own_tables_and_a_variant_is_its_change():
    budget = {"pipelines": ["colour+ekf"],
              "sources": [{"label": "radar", "settings": [["perception.radar", False]]}],
              "variants": [{"label": "top row",
                            "settings": [["camera.colour_depth_offset_s", 0.0]]}]}
    baseline = [True, True, False, False]
    records = [_record("colour+ekf", s, c) for s, c in enumerate(baseline)]
    records += [_record("colour+ekf, radar off", s, True) for s in range(4)]
    records += [_record("colour+ekf, top row", s, False) for s in range(4)]
    source, variant = budget_rows(budget, records)
    assert not source["variant"] and source["cost"] == pytest.approx(0.5)
    assert variant["variant"] and variant["cost"] == pytest.approx(-0.5)
    assert (variant["only_without"], variant["only_with"]) == (0, 2)
    lines = budget_lines([source, variant])
    budget_at, variants_at = lines.index("### The error budget"), lines.index("### Variants")
    assert budget_at < variants_at
    assert any(line.startswith("| colour+ekf | radar |") for line in lines[:variants_at])
    assert any(line.startswith("| colour+ekf | top row |") for line in lines[variants_at:])
    assert "### The error budget" not in budget_lines([variant])


def test_the_pipelines_are_paired_throw_by_throw_in_every_setting():
    budget = {"pipelines": ["colour+cnn", "cnn+cnn"],
              "sources": [{"label": "radar", "settings": [["perception.radar", False]]}],
              "variants": [{"label": "top row",
                            "settings": [["camera.colour_depth_offset_s", 0.0]]}]}
    outcomes = {"colour+cnn": [True, True, False], "cnn+cnn": [False, True, True],
                "colour+cnn, radar off": [False, False, False],
                "cnn+cnn, radar off": [True, True, False],
                "colour+cnn, top row": [False, False, True], "cnn+cnn, top row": [True] * 3}
    records = [_record(entry, s, c) for entry, caught in outcomes.items()
               for s, c in enumerate(caught)]
    rows = pipeline_pair_rows(budget, records)
    assert [(r["setting"], r["variant"]) for r in rows] == [
        (None, False), ("radar", False), ("top row", True)]
    given, radar, top = rows
    assert (given["only_first"], given["only_second"], given["throws"]) == (1, 1, 3)
    assert (radar["only_first"], radar["only_second"]) == (0, 2)
    assert (top["only_first"], top["only_second"]) == (0, 2)
    lines = pipeline_pair_lines(rows)
    assert lines[5] == "| setting | colour+cnn against cnn+cnn |"
    assert lines[7] == "| as given | +1 / -1 (p = 1) |"
    assert lines[8].startswith("| radar off | +0 / -2 ")
    assert lines[9].startswith("| top row | +0 / -2 ")


@pytest.mark.parametrize("extra, fragment", [
    ([], "name at least one --source LABEL KEY=VALUE or --variant LABEL KEY=VALUE"),
    (["--source", "radar"], "--source radar: name at least one KEY=VALUE"),
    (["--source", "radar", "perception.radar=false", "--variant", "radar",
      "perception.radar=false"], "--variant radar: the label is given twice"),
    (["--source", "radar", "perception.radar=false", "--source", "radar",
      "camera.depth_noise=false"], "--source radar: the label is given twice"),
    (["--source", "radar", "perception.radar=false", "--pipelines", "oracle", "oracle"],
     "--pipelines: a pipeline is given twice"),
    (["--source", "radar", "perception.radar=false", "--scenario", "missing.yaml"],
     "missing.yaml: no such scenario file"),
    (["--source", "flight", "throw.distances_m=[4.0]"],
     "--source flight: its keys change the scenario's throw; a source or variant may"),
])
def test_bad_input_gets_one_line_and_exit_2(tmp_path, extra, fragment):
    result = run_main("experiment", "budget", "--out", str(tmp_path / "out"),
                      "--pipelines", "oracle", *extra)
    assert_one_line_error(result, fragment)
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
def test_a_budget_reuses_a_baseline_and_reports_each_sources_cost(tmp_path):
    earlier = tmp_path / "earlier"
    result = run_cli("experiment", "catch-rate", "--out", str(earlier),
                     "--throws-per-distance", "1", "--pipelines", "oracle", "--seed", "1000",
                     "--workers", "1", "--playbacks", "0")
    assert result.returncode == 0, result.stderr
    out = tmp_path / "budget"
    result = run_cli("experiment", "budget", "--out", str(out), "--pipelines", "oracle",
                     "--source", "radar", "perception.radar=false",
                     "--throws-per-distance", "1", "--seed", "1000", "--workers", "1",
                     "--reuse", str(earlier), "--verify", "1")
    assert result.returncode == 0, result.stderr
    assert "oracle: radar costs" in result.stdout
    records = [json.loads(line) for line in (out / "records.jsonl").read_text().splitlines()]
    reused = [r for r in records if r.get("reused_from")]
    assert sorted(r["job"] for r in reused) == ["oracle|5.120|1000", "oracle|6.700|1001"]
    summary = json.loads((out / "summary.json").read_text())
    [row] = summary["budget"]
    assert row["pipeline"] == "oracle" and row["source"] == "radar" and row["throws"] == 2
    report = (out / "report.md").read_text()
    assert "### The error budget" in report and "| oracle | radar |" in report
    assert (out / "budget.png").read_bytes()[:4] == b"\x89PNG"
