"""How tests simulate: a seed's throw as the CLI draws it, the safety layer off for tests
of the catch itself, a run that keeps every radar frame, and a predictor on its own."""

from pydrake.systems.analysis import Simulator

from drake_catch.contracts import Track
from drake_catch.scenario import Scenario
from drake_catch.seeds import distance_for_seed


def without_robot_safety(scenario: Scenario) -> Scenario:
    """The scenario with judge.robot_safety off, for tests of the catch itself.

    Perception, prediction and the arm are tested on whether the toy ends at rest in the
    basket; whether a Panda at the ROS 2 driver's collision thresholds survives the impact
    (with the default sprung basket it does; with the paper's rigid cup the impact is 3-5
    times the 40 N threshold) is tested in test_robot_safety.py, test_judge.py,
    test_basket_mount.py and test_closed_loop.py.
    """
    scenario.judge.robot_safety = False
    return scenario


SENSOR_SEEDS = range(20)


def throw_for_seed(cell, seed: int):
    """Seed `seed`'s throw, from the distance the CLI and the experiments give it."""
    return cell.sample_throw(distance_for_seed(seed, cell.scenario.throw.distances_m), seed)


def simulate_seed(cell, seed: int, observer=None):
    """The ThrowResult of seed `seed`, through CatchCell.simulate like every other caller."""
    return cell.simulate(throw_for_seed(cell, seed), observer=observer)


def run_recording_radar(cell, throw):
    """CatchCell.simulate, keeping every radar frame and the radar filter's pick of it."""
    radar = cell.diagram.GetSubsystemByName("radar")
    radar_filter = cell.diagram.GetSubsystemByName("radar_filter")
    frames, picks = [], []

    def keep_new_frames(root):
        frame = radar.GetOutputPort("radar_frame").Eval(radar.GetMyContextFromRoot(root))
        if frames and frames[-1].index == frame.index:
            return
        frames.append(frame)
        picks.append(radar_filter.GetOutputPort("detection").Eval(
            radar_filter.GetMyContextFromRoot(root)))

    result = cell.simulate(throw, observer=keep_new_frames)
    return result.outcome, frames, picks, cell.final_track(cell.simulator().get_context())


def estimate_after(predictor, track: Track, until_s: float):
    """A predictor system's `intercept` output after simulating it on a fixed track."""
    simulator = Simulator(predictor)
    root = simulator.get_mutable_context()
    predictor.GetInputPort("track").FixValue(root, track)
    simulator.AdvanceTo(until_s)
    return predictor.GetOutputPort("intercept").Eval(root)
