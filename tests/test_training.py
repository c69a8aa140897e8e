"""`drake-catch train`: learning below the trivial baseline, curves and metrics, resuming."""

import json

import numpy as np
import pytest

from drake_catch.commands import main
from drake_catch.frames import INTERCEPTION_PLANE_Z_M
from drake_catch.learning.shards import generate, load_split
from drake_catch.learning.training import TrainingOptions, train_network
from drake_catch.learning.trajectory_data import KIND, MAX_POINTS
from drake_catch.networks.weights import WeightsError, load_weights
from drake_catch.scenario import Scenario
from drake_catch.world.aerodynamics import drag_constant_per_m, propagate, propagate_to_plane
from drake_catch.world.thrower import sample_throw
from tests.cli_runner import assert_refused

pytestmark = pytest.mark.slow  # minutes of simulation: CI's slow stage


def _write_tracks(folder, seeds, camera_noise_m: float, source: str):
    """Tracks of seeded throws: the drag flight sampled as the two sensors would.

    Camera points at 30 Hz with `camera_noise_m` noise, radar points at 30 Hz, offset by
    half a frame, with 6 cm noise; both from 0.15 s after release to just past the
    crossing. (Rendering and simulating the throws would take minutes; the network's
    input is the same.)
    """
    scenario = Scenario()
    k = drag_constant_per_m(scenario.aerodynamics, 0.15)
    rows = []
    for seed in seeds:
        rng = np.random.default_rng(seed)
        throw = sample_throw(scenario.throw, float(rng.uniform(4.5, 7.0)),
                             np.asarray(scenario.robot.home_xy_m), k, 10_000 + seed)
        crossing = propagate_to_plane(throw.position_m, throw.velocity_m_s, k,
                                      INTERCEPTION_PLANE_Z_M)
        end = crossing.time_to_cross_s + 0.05
        track = []
        for t0, flag, noise in ((0.15, 1.0, camera_noise_m), (0.15 + 1 / 60, 0.0, 0.06)):
            for t in np.arange(t0, end, 1 / 30):
                p, _ = propagate(throw.position_m, throw.velocity_m_s, k, float(t))
                track.append((t, *(p + rng.normal(0, noise, 3)), flag))
        track = np.array(sorted(track))
        points = np.zeros((MAX_POINTS, 5))
        points[:len(track)] = track
        rows.append({"points": points, "length": np.int32(len(track)),
                     "intercept_xy_m": crossing.position_m[:2],
                     "arrival_time_s": np.float64(crossing.time_to_cross_s)})

    def make_shard(plan):
        chosen = rows[plan.first_index:plan.first_index + plan.count]
        return {key: np.stack([row[key] for row in chosen]) for key in chosen[0]}

    sizes = {"train": len(rows) * 3 // 4, "validation": len(rows) // 8}
    sizes["test"] = len(rows) - sum(sizes.values())
    generate(folder, KIND, {"source": source}, sizes, 30, make_shard)
    return folder


@pytest.fixture(scope="module")
def session_tracks(tmp_path_factory):
    """Tracks of 120 seeded throws with a 2 cm camera (90 / 15 / 15)."""
    return _write_tracks(tmp_path_factory.mktemp("session_tracks"), range(120), 0.02,
                         "test: sampled drag flights")


@pytest.fixture(scope="module")
def noisy_tracks(tmp_path_factory):
    """Tracks of 40 other throws with a 10 cm camera, as a worse localiser gives (30 / 5 / 5)."""
    return _write_tracks(tmp_path_factory.mktemp("noisy_tracks"), range(200, 240), 0.10,
                         "test: sampled drag flights, noisy camera")


def _options(**changes):
    options = TrainingOptions(epochs=20, batch_size=64, learning_rate=1e-3, threads=1,
                              show_progress=False)
    for key, value in changes.items():
        setattr(options, key, value)
    return options


def test_short_training_beats_the_training_mean(session_tracks, tmp_path):
    out = tmp_path / "predictor.pt"
    report = train_network("predictor", session_tracks, out, _options())
    summary = report["summary"]
    # Early prefixes (a few points, 5-7 m away) cannot pin a crossing scattered by only
    # 8-10 cm, so the loss over all prefixes stays above zero; near the end it is small.
    assert summary["best_validation_loss"] < 0.7 * summary["validation_loss_of_training_mean"]
    assert summary["train_samples"] > 90 * 5 * 20  # five copies of each track's prefixes
    model, metadata = load_weights(out, "predictor", [10, 5])
    assert metadata["training"]["best_epoch"] == summary["best_epoch"]
    metrics = json.loads(out.with_suffix(".json").read_text())["test"]
    assert metrics["cnn_median_error_m"] < metrics["trivial_median_error_m"]
    assert metrics["cnn_median_error_last_prefix_m"] < 0.5 * metrics["trivial_median_error_m"]
    assert out.with_suffix(".png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_training_resumes_from_its_checkpoint(session_tracks, tmp_path):
    out = tmp_path / "predictor.pt"
    first = train_network("predictor", session_tracks, out, _options(epochs=2))
    resumed = train_network("predictor", session_tracks, out, _options(epochs=4))
    assert resumed["summary"]["epochs_trained"] == 4
    assert resumed["history"]["validation_loss"][:2] == first["history"]["validation_loss"]
    fresh = train_network("predictor", session_tracks, tmp_path / "fresh.pt", _options(epochs=4))
    np.testing.assert_allclose(resumed["history"]["validation_loss"],
                               fresh["history"]["validation_loss"], rtol=1e-5)


def test_training_stops_at_its_time_limit_and_says_so(session_tracks, tmp_path):
    report = train_network("predictor", session_tracks, tmp_path / "p.pt",
                           _options(epochs=1000, time_limit_min=1e-4))
    assert report["summary"]["stopped_by"] == "time limit"
    assert report["summary"]["epochs_trained"] == 1


def test_training_refuses_an_altered_dataset(session_tracks, tmp_path, capsys):
    broken = tmp_path / "broken"
    broken.mkdir()
    for path in session_tracks.iterdir():
        (broken / path.name).write_bytes(path.read_bytes())
    shard = broken / "validation-00000.npz"
    shard.write_bytes(shard.read_bytes()[:-10])
    code = main(["train", "predictor", "--data", str(broken), "--weights", str(tmp_path / "p.pt"),
                 "--epochs", "1", "--quiet"])
    assert_refused(code, capsys.readouterr().err, "validation-00000.npz: checksum differs")
    assert not (tmp_path / "p.pt").exists()
    code = main(["train", "localizer", "--data", str(session_tracks), "--weights",
                 str(tmp_path / "l.pt"), "--quiet"])
    assert code == 2
    assert "a trajectories dataset, expected a localization dataset" in capsys.readouterr().err


def test_a_longer_window_with_standardised_inputs_trains_and_runs_in_the_loop(
        session_tracks, tmp_path):
    from drake_catch.networks.track_features import array_to_track
    from drake_catch.prediction.cnn import CnnEstimator
    from drake_catch.scenario import PredictorConfig

    out = tmp_path / "long.pt"
    report = train_network("predictor", session_tracks, out,
                           _options(window=20, normalise_inputs=True))
    summary = report["summary"]
    assert summary["best_validation_loss"] < 0.7 * summary["validation_loss_of_training_mean"]
    _, metadata = load_weights(out, "predictor", [20, 5])
    assert metadata["window"] == 20 and len(metadata["input_mean"]) == 5
    # The Z feature's spread is metres (the throws start 4.5-7 m away), time's a fraction
    # of a second: without standardising, one feature would dominate the first layer.
    assert metadata["input_std"][2] > 10 * metadata["input_std"][3]
    estimator = CnnEstimator(PredictorConfig(name="cnn", cnn_weights=str(out), cnn_window=20))
    test = load_split(session_tracks, "test", KIND)
    n = int(test["length"][0])
    answer = estimator(array_to_track(test["points"][0, :n - 3]))
    assert answer is not None
    (x, y), _ = answer
    assert np.hypot(x - test["intercept_xy_m"][0][0], y - test["intercept_xy_m"][0][1]) < 0.3
    with pytest.raises(WeightsError, match="trained for input 20x5; expected input 10x5"):
        CnnEstimator(PredictorConfig(name="cnn", cnn_weights=str(out)))


def test_the_predictor_trains_on_several_datasets_together(session_tracks, noisy_tracks,
                                                           tmp_path, capsys):
    alone = {name: train_network("predictor", folder, tmp_path / f"{name}.pt",
                                 _options(epochs=1))["summary"]
             for name, folder in (("clean", session_tracks), ("noisy", noisy_tracks))}
    out = tmp_path / "mix.pt"
    both = train_network("predictor", [session_tracks, noisy_tracks], out, _options(epochs=1))
    summary = both["summary"]
    for key in ("train_samples", "validation_samples", "augmented_train_tracks"):
        assert summary[key] == alone["clean"][key] + alone["noisy"][key]
    _, metadata = load_weights(out, "predictor", [10, 5])
    assert [d["splits"]["train"] for d in metadata["datasets"]] == [90, 30]
    assert metadata["object"] == summary["object"] == "piglet"
    assert metadata["datasets"][1]["folder"] == str(noisy_tracks)
    # The pair resumes from its checkpoint (its identity hashes both manifests).
    again = train_network("predictor", [session_tracks, noisy_tracks], out, _options(epochs=2))
    assert again["history"]["validation_loss"][:1] == both["history"]["validation_loss"]
    code = main(["train", "predictor", "--data", str(session_tracks), str(session_tracks),
                 "--weights", str(tmp_path / "twice.pt"), "--epochs", "1", "--quiet"])
    assert_refused(code, capsys.readouterr().err, "is given twice")
    code = main(["train", "localizer", "--data", str(session_tracks), str(noisy_tracks),
                 "--weights", str(tmp_path / "l.pt"), "--quiet"])
    assert_refused(code, capsys.readouterr().err,
                   "the localizer trains on one dataset folder, got 2")
    assert not (tmp_path / "twice.pt").exists() and not (tmp_path / "l.pt").exists()
