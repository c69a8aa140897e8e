"""The sensor path's speed-ups change nothing the sensors report, and a seed reproduces
a throw exactly through camera noise, radar ghosts, calibration draws and the CNNs."""

import numpy as np
import pytest

from drake_catch.cell import build_cell
from drake_catch.experiments.engine import simulate_job
from drake_catch.experiments.jobs import ThrowJob
from drake_catch.experiments.pipelines import apply_pipeline
from drake_catch.scenario import DepthCameraConfig, Scenario, dump_scenario
from drake_catch.seeds import distance_for_seed
from drake_catch.sensors.camera_model import sphere_outside_view
from tests.simulation import without_robot_safety

pytestmark = pytest.mark.slow  # minutes of simulation: CI's slow stage

YAML = dump_scenario(Scenario())


def test_sphere_outside_view_agrees_with_projecting_its_surface():
    config = DepthCameraConfig()
    rng = np.random.default_rng(7)
    directions = rng.standard_normal((400, 3))
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    outside_count = 0
    for _ in range(300):
        centre = rng.uniform([-6, -5, -2], [6, 5, 8])
        radius = rng.uniform(0.05, 0.5)
        outside = sphere_outside_view(centre, radius, config)
        points = centre + radius * directions
        ahead = points[:, 2] > 0.05
        u = config.focal_px * points[ahead, 0] / points[ahead, 2] + config.cx_px
        v = config.focal_px * points[ahead, 1] / points[ahead, 2] + config.cy_px
        visible = ((u >= 0) & (u <= config.width) & (v >= 0) & (v <= config.height)).any()
        if outside:
            outside_count += 1
            assert not visible, (centre, radius)  # never skips a frame that could see it
    assert 50 < outside_count < 290  # both answers occur


def _sensor_scenario(render_every_frame: bool) -> Scenario:
    scenario = apply_pipeline(Scenario(), "colour+ekf")
    scenario.camera.render_every_frame = render_every_frame
    return scenario


@pytest.mark.parametrize("seed", [1001, 1006])
def test_skipping_frames_without_piglet_changes_no_detection(seed):
    distance = distance_for_seed(seed, [5.12, 6.70])
    results = []
    for render_every_frame in (True, False):
        cell = build_cell(_sensor_scenario(render_every_frame))
        throw = cell.sample_throw(distance, seed)
        result = cell.simulate(throw)
        track = cell.final_track(cell.simulator().get_context())
        results.append((result, track))
    (every, every_track), (skipped, skipped_track) = results
    assert every_track == skipped_track and len(every_track.detections) > 10
    assert every == skipped


def test_contact_sensor_agrees_with_scenegraphs_penetration_query_at_every_step():
    # The sensor reads the plant's contact results; SceneGraph's point-pair query on
    # Piglet's collision geometries (what the sensor asked before) must say the same.
    cell = build_cell(without_robot_safety(Scenario()))
    sensor = cell.diagram.GetSubsystemByName("piglet_contact")
    scene_graph = cell.diagram.GetSubsystemByName("scene_graph")
    ids = set(cell.plant.GetCollisionGeometriesForBody(cell.piglet))
    cell.reset(cell.sample_throw(6.70, 1003))
    simulator = cell.simulator()
    simulator.Initialize()
    steps_in_contact, t = 0, 0.0
    while not cell.judge.decided(cell.judge.GetMyContextFromRoot(simulator.get_context())):
        t += 0.001
        simulator.AdvanceTo(t)
        root = simulator.get_context()
        ours = sensor.get_output_port().Eval(sensor.GetMyContextFromRoot(root))[0] > 0.5
        query = scene_graph.get_query_output_port().Eval(scene_graph.GetMyContextFromRoot(root))
        pairs = query.ComputePointPairPenetration()
        assert ours == any(p.id_A in ids or p.id_B in ids for p in pairs), t
        steps_in_contact += ours
    assert steps_in_contact > 100  # caught: the toy rests in the basket


@pytest.mark.parametrize("pipeline, seed", [("colour+ekf", 1002), ("cnn+cnn", 1005)])
def test_a_seed_reproduces_a_sensor_throw_exactly(pipeline, seed):
    job = ThrowJob(YAML, pipeline, distance_for_seed(seed, [5.12, 6.70]), seed)
    cells = {}
    first = simulate_job(job, cells)
    other = ThrowJob(YAML, pipeline, 6.70, seed + 1)
    simulate_job(other, cells)  # the same diagram runs another throw in between
    again = simulate_job(job, cells)
    fresh = simulate_job(job, {})  # and a newly built diagram
    assert first == again == fresh
    assert first["detections_camera"] > 5 and first["detections_radar"] > 5
