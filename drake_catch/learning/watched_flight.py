"""A trajectory dataset's sampler that also logs the thrown object's true flight.

For checking what the sensors and the labels say against the plant itself: the error
budget of benchmarks/filter_error_budget.py, the EKF's NEES of benchmarks/ekf_consistency.py
and the dataset's label tests read it.
"""

from __future__ import annotations

from drake_catch.frames import world_to_paper_point, world_to_paper_vector
from drake_catch.learning.trajectory_data import TrajectoryDataConfig, TrajectorySampler
from drake_catch.scenario import Scenario


def true_flight_observer(cell, path: list):
    """An observer for CatchCell.simulate that logs the thrown object's true flight.

    Each step appends (t, centre of mass, velocity), in the paper frame, to `path`.
    """
    def look(root):
        context = cell.plant.GetMyContextFromRoot(root)
        pose = cell.plant.EvalBodyPoseInWorld(context, cell.piglet)
        velocity = cell.plant.EvalBodySpatialVelocityInWorld(context, cell.piglet)
        path.append((root.get_time(), *world_to_paper_point(pose.translation()),
                     *world_to_paper_vector(velocity.translational())))
    return look


def watched_sampler(name: str, seed: int, localizer: str) -> tuple[TrajectorySampler, list]:
    """Object `name`'s trajectory sampler and the true flight its simulations log.

    The list is refilled by every throw: (t, centre of mass, velocity) at each step, in
    the paper frame.
    """
    sampler = TrajectorySampler(Scenario.for_object(name),
                                TrajectoryDataConfig(seed=seed, localizer=localizer))
    cell, path = sampler.cell, []
    simulate = cell.simulate

    def watched(throw, **_):
        path.clear()
        return simulate(throw, observer=true_flight_observer(cell, path))

    cell.simulate = watched
    return sampler, path
