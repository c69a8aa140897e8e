"""Compute time per frame of the paper's filters, the two CNNs and each predictor, and the
real-time factor of a full throw with both sensors.

    python benchmarks/perception_timing.py [--throws N] [--cnn-threads T]

Records the frames and tracks of N seeded throws of the default scenario (EKF in the
loop), then times each stage on them: the CNNs with the shipped weights, on T torch
threads, the localiser including the resize to its input. Prints median and 95th
percentile next to the paper's 128-176 ms from sensor input to a new interception
point. Asserts nothing.
"""

import argparse
import statistics
import time

import numpy as np

from drake_catch.cell import build_cell
from drake_catch.contracts import CameraFrame, Track
from drake_catch.perception.cnn_localizer import CnnLocalizer
from drake_catch.prediction.ballistic import ballistic_intercept
from drake_catch.prediction.cnn import CnnEstimator
from drake_catch.prediction.ekf import DragEkf
from drake_catch.scenario import Scenario
from drake_catch.world.mounting import believed_pose, camera_pose_in_paper


def percentiles_ms(samples: list[float]) -> str:
    values = 1000.0 * np.asarray(samples)
    return (f"median {np.median(values):7.2f} ms, "
            f"95th percentile {np.percentile(values, 95):7.2f} ms")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--throws", type=int, default=4)
    parser.add_argument("--cnn-threads", type=int, default=1)
    args = parser.parse_args()
    scenario = Scenario()
    scenario.predictor.name = "ekf"
    cell = build_cell(scenario)
    camera = cell.camera_model
    colour_filter = cell.diagram.GetSubsystemByName("colour_filter")
    radar = cell.diagram.GetSubsystemByName("radar")
    radar_filter = cell.diagram.GetSubsystemByName("radar_filter")
    frames, radar_frames, tracks, factors = [], [], [], []
    for seed in range(args.throws):
        throw = cell.sample_throw(scenario.throw.distances_m[seed % 2], seed)
        cell.reset(throw)
        simulator = cell.simulator()
        simulator.Initialize()
        start = time.perf_counter()
        t = 0.0
        root = simulator.get_context()
        while not cell.judge.decided(cell.judge.GetMyContextFromRoot(root)):
            t += 1.0 / scenario.camera.fps
            simulator.AdvanceTo(min(t, scenario.judge.timeout_s + 0.01))
            frame = camera.GetOutputPort("frame").Eval(camera.GetMyContextFromRoot(root))
            if isinstance(frame, CameraFrame):
                frames.append(frame)
            radar_frames.append(radar.GetOutputPort("radar_frame").Eval(
                radar.GetMyContextFromRoot(root)))
        factors.append(root.get_time() / (time.perf_counter() - start))
        tracks.append(cell.final_track(root))

    def timed(function, inputs):
        samples = []
        for x in inputs:
            start = time.perf_counter()
            function(x)
            samples.append(time.perf_counter() - start)
        return samples

    ekf = DragEkf(scenario.predictor.ekf, cell.drag_constant_per_m)
    prefixes = [Track(track.detections[:n]) for track in tracks
                for n in range(scenario.predictor.min_points, len(track.detections) + 1)]
    print(f"{len(frames)} camera frames, {len(radar_frames)} radar frames, "
          f"{len(prefixes)} track prefixes from {args.throws} throws")
    print(f"colour filter per frame:   {percentiles_ms(timed(colour_filter.locate, frames))}")
    radar_times = timed(radar_filter.locate, radar_frames)
    print(f"radar filter per frame:    {percentiles_ms(radar_times)}")
    print(f"ballistic per estimate:    {percentiles_ms(timed(ballistic_intercept, prefixes))}")
    print(f"ekf per estimate:          {percentiles_ms(timed(ekf.intercept, prefixes))}")
    scenario.perception.cnn_threads = args.cnn_threads
    scenario.predictor.cnn_threads = args.cnn_threads
    X_PC = camera_pose_in_paper(scenario.camera.position_m, scenario.camera.pitch_deg)
    cnn_localizer = CnnLocalizer(scenario.perception, scenario.camera,
                                 believed_pose(X_PC, scenario.camera.calibration_error))
    cnn_localizer.locate(frames[0])  # the first call allocates torch's buffers
    print(f"cnn localiser per frame:   {percentiles_ms(timed(cnn_localizer.locate, frames))}"
          f"  ({args.cnn_threads} torch thread(s), "
          f"{scenario.perception.cnn_input_height}x{scenario.perception.cnn_input_width})")
    cnn = CnnEstimator(scenario.predictor)
    print(f"cnn predictor per estimate: {percentiles_ms(timed(cnn, prefixes))}")
    print("paper, sensor input to a new interception point: 128-176 ms")
    print(f"real-time factor of a full throw with both sensors: median "
          f"{statistics.median(factors):.2f} (min {min(factors):.2f}, max {max(factors):.2f})")


if __name__ == "__main__":
    main()
