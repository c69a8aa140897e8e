"""The reports' charts: the paper's points with their own interval, readable axes, n."""

import math

import cv2
import numpy as np

from drake_catch.experiments.figures import (
    caption,
    catch_rate_figure,
    paper_point,
    parameter_label,
    sweep_figure,
)


def _wilson(k: int, n: int, z: float = 1.959964) -> tuple[float, float]:
    """The Wilson score interval, written out from its formula (Wilson 1927)."""
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return centre - half, centre + half


def test_the_papers_points_carry_the_interval_of_its_20_throws():
    rate, below, above = paper_point("cnn+cnn")  # 16 of 20
    low, high = _wilson(16, 20)
    assert rate == 80.0
    assert math.isclose(rate - below, 100 * low, abs_tol=1e-6)
    assert math.isclose(rate + above, 100 * high, abs_tol=1e-6)
    assert 58 < rate - below < 59 and 91 < rate + above < 93  # "16/20 is 58-92 %"
    assert paper_point("colour+ekf") is None  # the paper has no EKF


def test_axis_labels_are_words_with_units():
    assert parameter_label("camera.exposure_s").endswith("[s]")
    assert "_" not in parameter_label("latency_s")
    assert parameter_label("throw.object") == "object"
    assert "drag coefficient" in parameter_label("drag_coefficient")
    assert "[]" not in parameter_label("drag_coefficient")


def _summary(caught: int, throws: int) -> dict:
    low, high = _wilson(caught, throws) if 0 < caught < throws else (0.0, 1.0)
    return {"throws": throws, "caught": caught, "catch_rate": caught / throws,
            "catch_rate_95": [low, high]}


def _image(png: bytes) -> np.ndarray:
    return cv2.imdecode(np.frombuffer(png, np.uint8), cv2.IMREAD_COLOR)


def test_many_entries_get_a_taller_chart_not_crowded_labels():
    def chart(count: int) -> np.ndarray:
        names = [f"entry number {i} with a long label" for i in range(count)]
        by_name = {n: _summary(10, 20) for n in names}
        by_distance = {(n, d): _summary(5, 10) for n in names for d in (5.12, 6.7)}
        return _image(catch_rate_figure(by_name, by_distance, {n: "cnn+cnn" for n in names},
                                        "entry"))
    few, many = chart(3), chart(13)
    assert many.shape[0] > few.shape[0] + 200  # rows, not a squeezed axis
    assert abs(many.shape[1] - few.shape[1]) < 80  # the width stays a page's


def test_a_sweep_over_categories_draws_bars_and_over_numbers_lines():
    categories = {("oracle", v): _summary(18, 20) for v in ("piglet", "bottle")}
    numbers = {("oracle", v): _summary(18, 20) for v in (0.0, 0.1)}
    assert _image(sweep_figure("throw.object", categories)).size > 0
    assert _image(sweep_figure("latency_s", numbers)).size > 0


def test_the_caption_names_n_and_the_interval():
    assert caption([400, 400], True).startswith("*n = 400 throws")
    assert "95 % Wilson" in caption([20, 40], False) and "20/40" in caption([20, 40], False)
    assert "paper" not in caption([20], False)
