"""The CNN localiser and predictor as Drake systems: ports, edge cases, bad weights."""

import numpy as np
import pytest
import torch
from pydrake.math import RigidTransform

from drake_catch.contracts import CameraFrame, Detection, NoDetection, NoFrame, Sensor, Track
from drake_catch.networks.architectures import LocalizerNet, PredictorNet
from drake_catch.networks.errors import WeightsError
from drake_catch.networks.weights import save_weights
from drake_catch.perception.cnn_localizer import CnnLocalizer
from drake_catch.prediction.cnn import CnnEstimator, arrival_time_from_window, make_cnn_predictor
from drake_catch.scenario import DepthCameraConfig, PerceptionConfig, PredictorConfig

CAMERA_KEYS = ("width", "height", "focal_px", "cx_px", "cy_px")


def _camera_metadata():
    camera = DepthCameraConfig()
    return {k: getattr(camera, k) for k in CAMERA_KEYS}


@pytest.fixture
def localizer_weights(tmp_path):
    """A network whose presence bias says 'present' and whose position is (0.1, 0.2, 3)."""
    net = LocalizerNet(120, 160)
    with torch.no_grad():
        last = net.head[-1]
        last.weight.zero_()
        last.bias.copy_(torch.tensor([0.1, 0.2, 0.0, 5.0]))
    path = tmp_path / "loc.pt"
    save_weights(path, "localizer", net, [4, 120, 160],
                 {"target_mean": [0.0, 0.0, 3.0], "target_std": [1.0, 1.0, 1.0],
                  "camera": _camera_metadata(), "residual_covariance_C": np.eye(3).tolist()})
    return path


def _frame(t=0.5):
    rng = np.random.default_rng(0)
    return CameraFrame(t, 15, rng.integers(0, 255, (480, 640, 3), dtype=np.uint8),
                       np.full((480, 640), 4.0, np.float32))


def test_localizer_ports_and_camera_frame_output(localizer_weights):
    X_PC = RigidTransform([0.0, 0.0, 0.1])
    system = CnnLocalizer(PerceptionConfig(cnn_weights=str(localizer_weights)), DepthCameraConfig(),
                          X_PC)
    assert system.num_input_ports() == 1 and system.get_input_port(0).get_name() == "frame"
    assert system.GetOutputPort("detection") is not None
    context = system.CreateDefaultContext()
    system.GetInputPort("frame").FixValue(context, _frame())
    detection = system.GetOutputPort("detection").Eval(context)
    assert isinstance(detection, Detection) and detection.sensor is Sensor.CAMERA
    assert detection.capture_time_s == 0.5
    # The camera-frame answer goes to the paper frame through the believed pose.
    np.testing.assert_allclose(detection.position_m, [0.1, 0.2, 3.1], atol=1e-5)
    np.testing.assert_allclose(np.reshape(detection.covariance_m2, (3, 3)), np.eye(3))


def test_localizer_answers_no_detection_without_a_usable_frame(localizer_weights):
    system = CnnLocalizer(PerceptionConfig(cnn_weights=str(localizer_weights)), DepthCameraConfig(),
                          RigidTransform())
    assert isinstance(system.locate(NoFrame()), NoDetection)
    broken = CameraFrame(0.2, 6, np.zeros((480, 640, 3), np.uint8),
                         np.full((480, 640), np.nan, np.float32))
    result = system.locate(broken)
    assert isinstance(result, NoDetection) and result.reason == "unusable image"
    empty = CameraFrame(0.2, 6, np.zeros((0, 0, 3), np.uint8), np.zeros((0, 0), np.float32))
    assert isinstance(system.locate(empty), NoDetection)


def test_localizer_below_presence_threshold_gives_no_detection(localizer_weights):
    # The fixture's presence logit is 5 (p = 0.993); a threshold above it says "absent".
    system = CnnLocalizer(PerceptionConfig(cnn_weights=str(localizer_weights),
                                           cnn_presence_threshold=0.999), DepthCameraConfig(),
                          RigidTransform())
    result = system.locate(_frame())
    assert isinstance(result, NoDetection) and "presence 0.99" in result.reason


def test_localizer_refuses_weights_for_another_resolution_or_camera(localizer_weights):
    with pytest.raises(WeightsError, match=r"loc\.pt: trained for input 4x120x160; expected "
                                           r"input 4x96x128"):
        CnnLocalizer(PerceptionConfig(cnn_weights=str(localizer_weights), cnn_input_height=96,
                                      cnn_input_width=128), DepthCameraConfig(), RigidTransform())
    with pytest.raises(WeightsError, match=r"loc\.pt: trained for camera"):
        CnnLocalizer(PerceptionConfig(cnn_weights=str(localizer_weights)),
                     DepthCameraConfig(focal_px=380.0), RigidTransform())


def test_arrival_time_of_a_straight_line_in_depth():
    t = np.linspace(0.3, 0.6, 10)
    points = np.column_stack([t, np.zeros(10), np.ones(10), 5.0 - 7.0 * t, np.ones(10)])
    assert arrival_time_from_window(points) == pytest.approx((5.0 + 0.4) / 7.0)
    receding = points.copy()
    receding[:, 3] = 1.0 + 2.0 * t
    assert arrival_time_from_window(receding) is None
    assert arrival_time_from_window(points[:1]) is None


@pytest.fixture
def predictor_weights(tmp_path):
    net = PredictorNet()
    with torch.no_grad():
        net.dense[-1].weight.zero_()
        net.dense[-1].bias.copy_(torch.tensor([0.5, -0.5]))
    path = tmp_path / "pred.pt"
    save_weights(path, "predictor", net, [10, 5],
                 {"target_mean": [0.0, 0.3], "target_std": [0.1, 0.2]})
    return path


def test_cnn_predictor_is_a_track_predictor_with_the_common_ports(predictor_weights):
    config = PredictorConfig(name="cnn", cnn_weights=str(predictor_weights))
    predictor = make_cnn_predictor(config)
    assert predictor.GetInputPort("track") is not None
    assert predictor.GetOutputPort("intercept") is not None
    t = np.linspace(0.2, 0.5, 8)
    track = Track(tuple(Detection(float(ti), (0.0, 1.0, 5.0 - 7.0 * ti), Sensor.CAMERA)
                        for ti in t))
    (x, y), arrival = CnnEstimator(config)(track)
    # The output is de-normalised with the training targets' mean and spread.
    assert (x, y) == pytest.approx((0.05, 0.2), abs=1e-6)
    assert arrival == pytest.approx(5.4 / 7.0)


def test_cnn_predictor_with_bad_weights_names_the_file(tmp_path):
    bad = tmp_path / "pred.pt"
    bad.write_bytes(b"not a torch file")
    with pytest.raises(WeightsError, match=r"pred\.pt: not a readable weights file"):
        make_cnn_predictor(PredictorConfig(name="cnn", cnn_weights=str(bad)))


def test_every_built_in_camera_localiser_is_registered_and_learned_ones_see_every_frame():
    from drake_catch.registry import LOCALIZERS
    assert LOCALIZERS.names()[:3] == ("colour", "cnn", "cnn_mask")
    assert {name for name in LOCALIZERS.names() if LOCALIZERS[name].sees_every_frame
            } == {"cnn", "cnn_mask"}
