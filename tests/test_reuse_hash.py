"""Reusing records: a scenario that differs only in weights its pipeline never loads."""

import json

from drake_catch.experiments.compare import reusable_records, reuse_sha256
from drake_catch.experiments.manifest import new_manifest
from drake_catch.experiments.pipelines import apply_pipeline, without_unread_weights
from drake_catch.scenario import Scenario, dump_scenario


def _with(**keys) -> Scenario:
    scenario = Scenario()
    for dotted, value in keys.items():
        section, key = dotted.split("__")
        setattr(getattr(scenario, section), key, value)
    return scenario


def test_only_the_weights_a_pipeline_never_loads_are_set_aside():
    trained = _with(predictor__cnn_weights="models/cnn_predictor_paper_lab.pt",
                    perception__cnn_weights="models/cnn_localizer_paper_lab.pt")
    for pipeline in ("colour+ballistic", "colour+ekf", "oracle"):
        assert reuse_sha256(apply_pipeline(trained, pipeline)) == reuse_sha256(
            apply_pipeline(Scenario(), pipeline))
    # The pipelines that load them tell them apart.
    for pipeline in ("colour+cnn", "cnn+cnn", "cnn+ekf"):
        assert reuse_sha256(apply_pipeline(_with(**{
            "predictor__cnn_weights": "models/cnn_predictor_paper_lab.pt",
            "perception__cnn_weights": "models/cnn_localizer_paper_lab.pt"}), pipeline)) != (
            reuse_sha256(apply_pipeline(Scenario(), pipeline)))
    # Anything else still counts, and the scenario itself is left as it was.
    assert reuse_sha256(apply_pipeline(_with(camera__exposure_s=0.02), "colour+ekf")) != (
        reuse_sha256(apply_pipeline(Scenario(), "colour+ekf")))
    kept = apply_pipeline(_with(predictor__cnn_weights="x.pt"), "colour+ekf")
    assert without_unread_weights(kept).predictor.cnn_weights == ""
    assert kept.predictor.cnn_weights == "x.pt"


def test_an_ekf_run_is_reused_for_a_lab_that_has_since_named_a_trained_predictor(tmp_path):
    before = Scenario()
    manifest = new_manifest("catch-rate", dump_scenario(before), "", pipelines=[
        "colour+ekf"], throws=1, first_seed=1000, values=None)
    (tmp_path / "experiment.json").write_text(json.dumps(manifest))
    (tmp_path / "records.jsonl").write_text(json.dumps({
        "job": "colour+ekf|5.120|1000", "status": "ok", "pipeline": "colour+ekf",
        "seed": 1000, "distance_m": 5.12, "caught": True, "weights_sha256": {}}) + "\n")
    later = apply_pipeline(_with(predictor__cnn_weights="models/cnn_predictor_paper_lab.pt"),
                           "colour+ekf")
    found, reason = reusable_records(tmp_path, "colour+ekf", reuse_sha256(later))
    assert sorted(found) == [(5.12, 1000)], reason
    other = apply_pipeline(_with(camera__exposure_s=0.02), "colour+ekf")
    found, reason = reusable_records(tmp_path, "colour+ekf", reuse_sha256(other))
    assert found == {} and reason == "another scenario"
