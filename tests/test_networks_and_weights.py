"""The two networks' shapes, and weights files: round trip and every way to be wrong."""

import numpy as np
import pytest
import torch

from drake_catch.networks.architectures import LocalizerNet, PredictorNet
from drake_catch.networks.errors import WeightsError
from drake_catch.networks.weights import load_weights, save_weights


def test_localizer_is_four_conv_pool_blocks_and_two_dense_layers_with_prelu():
    net = LocalizerNet(120, 160)
    convs = [m for m in net.modules() if isinstance(m, torch.nn.Conv2d)]
    pools = [m for m in net.modules() if isinstance(m, torch.nn.MaxPool2d)]
    dense = [m for m in net.modules() if isinstance(m, torch.nn.Linear)]
    prelus = [m for m in net.modules() if isinstance(m, torch.nn.PReLU)]
    assert (len(convs), len(pools), len(dense), len(prelus)) == (4, 4, 2, 5)
    assert convs[0].in_channels == 4
    assert net(torch.zeros(2, 4, 120, 160)).shape == (2, 4)
    assert LocalizerNet(480, 640)(torch.zeros(1, 4, 480, 640)).shape == (1, 4)
    with pytest.raises(ValueError, match="too small"):
        LocalizerNet(8, 8)


def test_predictor_is_one_conv_and_three_dense_layers_on_ten_by_five():
    net = PredictorNet()
    assert len([m for m in net.modules() if isinstance(m, torch.nn.Conv1d)]) == 1
    assert len([m for m in net.modules() if isinstance(m, torch.nn.Linear)]) == 3
    assert net(torch.zeros(3, 10, 5)).shape == (3, 2)


def _saved_localizer(path, height=24, width=32):
    torch.manual_seed(0)
    net = LocalizerNet(height, width)
    save_weights(path, "localizer", net, [4, height, width],
                 {"target_mean": [0, 0, 3], "target_std": [1, 1, 1]})
    return net


def test_weights_round_trip(tmp_path):
    path = tmp_path / "loc.pt"
    net = _saved_localizer(path)
    loaded, metadata = load_weights(path, "localizer", [4, 24, 32])
    x = torch.rand(1, 4, 24, 32)
    with torch.no_grad():
        np.testing.assert_array_equal(net(x).numpy(), loaded(x).numpy())
    assert metadata["input_shape"] == [4, 24, 32] and not loaded.training


def test_missing_truncated_corrupt_or_foreign_files_name_the_file(tmp_path):
    path = tmp_path / "loc.pt"
    _saved_localizer(path)
    with pytest.raises(WeightsError, match=r"nothere\.pt: no such file \(expected a localizer"):
        load_weights(tmp_path / "nothere.pt", "localizer", [4, 24, 32])
    truncated = tmp_path / "truncated.pt"
    truncated.write_bytes(path.read_bytes()[: path.stat().st_size // 2])
    with pytest.raises(WeightsError, match=r"truncated\.pt: not a readable weights file"):
        load_weights(truncated, "localizer", [4, 24, 32])
    corrupt = tmp_path / "corrupt.pt"
    corrupt.write_bytes(np.random.default_rng(0).bytes(5000))
    with pytest.raises(WeightsError, match=r"corrupt\.pt: not a readable weights file"):
        load_weights(corrupt, "localizer", [4, 24, 32])
    other = tmp_path / "other.pt"
    torch.save({"weights": torch.zeros(3)}, other)
    with pytest.raises(WeightsError, match=r"other\.pt: not a drake-catch weights file"):
        load_weights(other, "localizer", [4, 24, 32])
    with pytest.raises(WeightsError, match=r"loc\.pt: holds a localizer network; expected a "
                                           "predictor"):
        load_weights(path, "predictor", [10, 5])


def test_another_resolution_names_the_file_and_the_expected_shape(tmp_path):
    path = tmp_path / "loc.pt"
    _saved_localizer(path)
    with pytest.raises(WeightsError, match=r"loc\.pt: trained for input 4x24x32; expected "
                                           r"input 4x120x160"):
        load_weights(path, "localizer", [4, 120, 160])


def test_parameters_that_do_not_fit_the_declared_shape_are_refused(tmp_path):
    path = tmp_path / "loc.pt"
    _saved_localizer(path)
    payload = torch.load(path, weights_only=True)
    payload["input_shape"] = [4, 48, 64]  # edited: the dense layer no longer fits
    torch.save(payload, path)
    with pytest.raises(WeightsError, match=r"loc\.pt: parameters do not fit a localizer for "
                                           "input 4x48x64"):
        load_weights(path, "localizer", [4, 48, 64])
