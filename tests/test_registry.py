"""A predictor from outside the package joins the closed loop, the CLI and an experiment.

The plugin below is written to a folder of its own, as a user's package would be: a
module and, for other processes (the experiment's workers), an installed distribution's
entry point in group `drake_catch.predictors`. No file of drake_catch is touched.
"""

import json
import os
import subprocess
import sys
import textwrap

import pytest

from drake_catch.registry import (
    LOCALIZERS,
    PREDICTORS,
    LocalizerEntry,
    PredictorEntry,
    localizer_choices,
    register_predictor,
    track_predictors,
)
from drake_catch.scenario import Scenario, ScenarioError, load_scenario

PLUGIN = textwrap.dedent('''
    """Gravity only, from the last two detections: a predictor a user might try first."""

    from drake_catch.frames import GRAVITY_M_S2, INTERCEPTION_PLANE_Z_M
    from drake_catch.prediction.track_predictor import TrackPredictor
    from drake_catch.registry import PredictorEntry


    def two_point_intercept(track):
        if len(track.detections) < 2:
            return None
        a, b = track.detections[-2], track.detections[-1]
        dt = b.capture_time_s - a.capture_time_s
        vz = (b.position_m[2] - a.position_m[2]) / dt if dt > 0 else 0.0
        if vz >= 0:  # not coming toward the plane
            return None
        vx = (b.position_m[0] - a.position_m[0]) / dt
        vy = (b.position_m[1] - a.position_m[1]) / dt - GRAVITY_M_S2 * dt / 2
        t = (INTERCEPTION_PLANE_Z_M - b.position_m[2]) / vz
        x = b.position_m[0] + vx * t
        y = b.position_m[1] + vy * t - GRAVITY_M_S2 * t * t / 2
        return (x, y), b.capture_time_s + t


    def build(context):
        return TrackPredictor("two_point", context.scenario.predictor, two_point_intercept)


    ENTRY = PredictorEntry("two_point", build, description="gravity from two detections")
''')


@pytest.fixture
def plugin(tmp_path, monkeypatch):
    """The plugin importable from its own folder, with its entry point installed there."""
    site = tmp_path / "site"
    site.mkdir()
    (site / "catch_plugin.py").write_text(PLUGIN)
    info = site / "catch_plugin-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: catch-plugin\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(
        "[drake_catch.predictors]\ntwo_point = catch_plugin:ENTRY\n")
    monkeypatch.syspath_prepend(str(site))
    import catch_plugin

    register_predictor(catch_plugin.ENTRY)
    yield site, catch_plugin
    PREDICTORS.unregister("two_point")
    sys.modules.pop("catch_plugin", None)


def test_the_built_in_names_are_the_registries():
    assert PREDICTORS.names()[:4] == ("oracle", "ballistic", "ekf", "cnn")
    assert track_predictors()[:3] == ("ballistic", "ekf", "cnn")
    assert localizer_choices()[:4] == ("auto", "colour", "cnn", "cnn_mask")
    assert localizer_choices()[-1] == "none"
    assert not PREDICTORS["oracle"].needs_track


def test_an_unregistered_name_gets_the_registered_ones_in_its_error():
    with pytest.raises(ScenarioError, match=r"predictor.name = 'kalman', expected one of "
                                            r"oracle, ballistic, ekf, cnn"):
        load_scenario(yaml_text="predictor:\n  name: kalman\n")


def test_a_name_is_registered_once_and_entries_are_checked():
    with pytest.raises(ValueError, match="'ekf' is already registered"):
        register_predictor(PredictorEntry("ekf", lambda context: None))
    with pytest.raises(ValueError, match="unknown inputs"):
        PredictorEntry("x", lambda context: None, inputs=("camera",))
    with pytest.raises(TypeError, match="must be a LocalizerEntry"):
        LOCALIZERS.register(PredictorEntry("x", lambda context: None))
    assert "colour" in LOCALIZERS and isinstance(LOCALIZERS["colour"], LocalizerEntry)


@pytest.mark.slow
def test_a_registered_predictor_runs_in_the_closed_loop(plugin):
    from drake_catch.cell import build_cell
    from drake_catch.experiments.records import throw_record
    from drake_catch.seeds import distance_for_seed

    _, module = plugin
    scenario = load_scenario(yaml_text="predictor:\n  name: two_point\n")
    cell = build_cell(scenario)
    predictor = cell.diagram.GetSubsystemByName("two_point_predictor")
    assert predictor.estimate is module.two_point_intercept
    throw = cell.sample_throw(distance_for_seed(0, scenario.throw.distances_m), 0)
    record = throw_record(throw, cell.simulate(throw), scenario)
    assert (record["predictor"], record["localizer"]) == ("two_point", "colour")
    assert record["detections_camera"] > 10
    # It published: its last answer, from two noisy detections, is somewhere on the plane.
    assert record["final_intercept_error_m"] is not None
    assert record["final_intercept_error_m"] < 2.0


@pytest.mark.slow
def test_a_registered_predictor_is_a_cli_choice(plugin, capsys):
    from drake_catch.commands import main

    assert main(["simulate", "--predictor", "two_point", "--throws", "1", "--json"]) == 0
    (record,) = json.loads(capsys.readouterr().out)["throws"]
    assert record["predictor"] == "two_point"


@pytest.mark.slow
def test_a_predictor_from_an_entry_point_runs_in_an_experiments_workers(plugin, tmp_path):
    site, _ = plugin
    environment = {**os.environ, "PYTHONPATH": str(site)}
    out = tmp_path / "experiment"
    result = subprocess.run(
        [sys.executable, "-m", "drake_catch", "experiment", "catch-rate", "--out", str(out),
         "--pipelines", "colour+two_point", "--throws-per-distance", "1", "--seed", "0",
         "--workers", "1", "--playbacks", "0"],
        cwd=tmp_path, env=environment, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    records = [json.loads(line) for line in (out / "records.jsonl").read_text().splitlines()]
    assert len(records) == 2  # one throw per distance
    assert {(r["pipeline"], r["predictor"]) for r in records} == {("colour+two_point",
                                                                   "two_point")}
    assert all(r.get("status", "ok") != "error" for r in records)
    assert "colour+two_point" in (out / "report.md").read_text()


def test_a_pipeline_pairs_any_registered_localiser_and_track_predictor(plugin):
    from drake_catch.experiments.pipelines import apply_pipeline

    scenario = apply_pipeline(Scenario(), "cnn_mask+two_point")
    assert (scenario.perception.localizer, scenario.predictor.name) == ("cnn_mask", "two_point")
    with pytest.raises(ScenarioError, match="unknown pipeline 'two_point\\+colour'"):
        apply_pipeline(Scenario(), "two_point+colour")
