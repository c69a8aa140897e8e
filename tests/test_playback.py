"""The Meshcat recording written as a self-contained HTML page."""

import re

import numpy as np
import pytest
from PIL import Image
from pydrake.geometry import Meshcat

from drake_catch.cell import build_cell
from drake_catch.playback import INTERCEPT_PATH, PLANE_PATH, TRACE_PATH, write_html_atomically
from drake_catch.scenario import Scenario
from tests.browser import screenshot
from tests.playback_pages import decoded_commands


@pytest.fixture(scope="module")
def recorded_html(tmp_path_factory):
    meshcat = Meshcat()
    cell = build_cell(Scenario(), meshcat=meshcat)
    outcome = cell.simulate(cell.sample_throw(5.12, 0), record=True).outcome
    path = tmp_path_factory.mktemp("playback") / "throw.html"
    write_html_atomically(meshcat.StaticHtml(), path)
    return path, outcome


def test_html_holds_the_recording(recorded_html):
    path, outcome = recorded_html
    html = path.read_text()
    assert "<html" in html and "MeshCat" in html  # the viewer itself is inlined
    commands = decoded_commands(html)
    assert b"set_animation" in commands
    assert PLANE_PATH.encode() in commands
    assert INTERCEPT_PATH.encode() in commands
    # One breadcrumb per trace period until the throw was decided.
    crumbs = set(re.findall(rb"piglet_trace/(\d{5})", commands))
    assert len(crumbs) >= int(0.9 * outcome.decided_time_s * Scenario().playback.trace_hz)
    assert TRACE_PATH.encode() in commands
    assert b"/drake/visualizer/piglet" in commands  # the bodies are animated


def test_html_is_written_atomically(tmp_path):
    target = tmp_path / "page.html"
    write_html_atomically("<html>one</html>", target)
    write_html_atomically("<html>two</html>", target)
    assert target.read_text() == "<html>two</html>"
    assert [p.name for p in tmp_path.iterdir()] == ["page.html"]


@pytest.mark.browser
@pytest.mark.needs("chromium")
@pytest.mark.slow
def test_page_renders_offline_in_chromium(recorded_html, tmp_path):
    path, _ = recorded_html
    shot = tmp_path / "shot.png"
    failure = screenshot(path, shot, tmp_path)
    assert failure is None, f"headless Chromium did not render the page:\n{failure}"
    pixels = np.asarray(Image.open(shot).convert("RGB"), dtype=float) / 255.0
    assert pixels.std() > 0.05, "the page rendered blank"
    hsv = np.asarray(Image.open(shot).convert("HSV"), dtype=float) / 255.0
    pink = (hsv[..., 0] > 0.85) & (hsv[..., 0] < 0.97) & (hsv[..., 1] > 0.3) & (hsv[..., 2] > 0.3)
    assert pink.sum() > 20, "Piglet and its trace are not in view"


@pytest.mark.slow
def test_a_simulated_page_is_titled_with_its_throw_and_has_a_legend(tmp_path):
    from drake_catch.commands import main
    from drake_catch.playback import LEGEND

    page = tmp_path / "throw.html"
    assert main(["-q", "simulate", "--seed", "0", "--predictor", "ekf", "--html",
                 str(page)]) == 0
    html = page.read_text()
    (title,) = re.findall(r"<title>(.*?)</title>", html)
    assert re.fullmatch(r"drake-catch: seed 0, 5\.12 m, colour\+ekf: caught, miss \d+\.\d cm",
                        title), title
    legend = html[html.index('<div id="drake-catch-legend"'):]
    assert title in legend[:400]
    assert all(text in legend for _, text in LEGEND) and len(LEGEND) == 5
    assert html.index('id="drake-catch-legend"') < html.index('id="meshcat-pane"')


def _in_view(point_W, aspect=16 / 10):
    """Whether a world point is inside the opening view's frustum (pinhole, vertical fov)."""
    from drake_catch.playback import (
        CAMERA_FIELD_OF_VIEW_DEG,
        CAMERA_IN_WORLD_M,
        CAMERA_TARGET_IN_WORLD_M,
    )
    forward = CAMERA_TARGET_IN_WORLD_M - CAMERA_IN_WORLD_M
    forward = forward / np.linalg.norm(forward)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    d = np.asarray(point_W) - CAMERA_IN_WORLD_M
    depth = d @ forward
    half = np.tan(np.radians(CAMERA_FIELD_OF_VIEW_DEG) / 2)
    return depth > 0 and abs(d @ up) / depth < half and abs(d @ right) / depth < half * aspect


def test_the_opening_view_holds_the_thrower_the_flight_and_the_arm():
    from drake_catch.frames import paper_to_world_point
    from drake_catch.world.thrower import sample_throw

    scenario = Scenario()
    assert _in_view([0.0, 0.0, 0.75])  # the robot's base on its pedestal
    assert _in_view(paper_to_world_point(np.array([0.0, 0.30, -0.4])))  # the basket's home
    for seed in range(6):
        distance = scenario.throw.distances_m[seed % 2]
        throw = sample_throw(scenario.throw, distance, np.array(scenario.robot.home_xy_m),
                             0.06, seed)
        release = paper_to_world_point(throw.position_m)
        assert _in_view(release) and _in_view(release + [0.0, 0.0, 0.7])  # hand and head
        # The top of the lob: half-way in time, where the vertical speed is zero.
        t_top = throw.velocity_m_s[1] / 9.81
        top = throw.position_m + throw.velocity_m_s * t_top - [0.0, 0.5 * 9.81 * t_top**2, 0.0]
        assert _in_view(paper_to_world_point(top))
