"""CatchJudge decisions on fixed inputs: at rest in the basket, on the floor, moving."""

from dataclasses import dataclass, field, fields

import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.analysis import Simulator

from drake_catch.contracts import InterceptEstimate, NoEstimate
from drake_catch.control.home_pose import make_robot_plant
from drake_catch.frames import paper_to_world_point, paper_to_world_vector, world_to_paper_vector
from drake_catch.judge import BASKET_DEPTH_M, BASKET_INNER_RADIUS_M, CatchJudge, in_basket
from drake_catch.robot_safety import EndEffectorWrenchEstimator
from drake_catch.scenario import CollisionBehaviorConfig, JudgeConfig
from drake_catch.world.models import BASKET_CENTER_FRAME

PIGLET, BASKET = 1, 2
X_WC = RigidTransform(RotationMatrix.MakeYRotation(0.6), [0.6, 0.0, 1.4])


def make_judge(config: JudgeConfig) -> CatchJudge:
    """A judge of Piglet (body 1) in the basket (body 2), with the Panda's wrench model."""
    robot_plant, _ = make_robot_plant()
    return CatchJudge(config, PIGLET, BASKET, RigidTransform(), np.ones(7), 0.001, 0.0,
                      EndEffectorWrenchEstimator(robot_plant, BASKET_CENTER_FRAME))


def judge_at_rest_inputs(judge: CatchJudge, poses, velocities):
    """A simulator of the judge with these bodies, an arm at rest, no goal, no contact."""
    simulator = Simulator(judge)
    simulator.set_monitor(judge.monitor)
    context = simulator.get_mutable_context()
    judge.GetInputPort("body_poses").FixValue(context, poses)
    judge.GetInputPort("body_spatial_velocities").FixValue(context, velocities)
    judge.GetInputPort("panda_state").FixValue(context, np.zeros(14))
    judge.GetInputPort("intercept").FixValue(context, NoEstimate())
    judge.GetInputPort("piglet_contact").FixValue(context, [0.0])
    judge.GetInputPort("panda_external_torque").FixValue(context, np.zeros(7))
    return simulator, context


def run_judge(p_C, v_piglet=(0, 0, 0), v_basket=(0, 0, 0), until_s=1.0, config=None):
    judge = make_judge(config or JudgeConfig(timeout_s=0.8))
    poses = [RigidTransform(), RigidTransform(X_WC @ np.asarray(p_C, dtype=float)), X_WC]
    velocities = [SpatialVelocity(),
                  SpatialVelocity(w=[0, 0, 0], v=v_piglet),
                  SpatialVelocity(w=[0, 0, 0], v=v_basket)]
    simulator, context = judge_at_rest_inputs(judge, poses, velocities)
    simulator.AdvanceTo(until_s)
    return judge.outcome(context)


def test_in_basket_geometry():
    assert in_basket(np.array([0.0, 0.0, -0.05]))
    assert in_basket(np.array([BASKET_INNER_RADIUS_M - 1e-3, 0.0, -0.01]))
    assert not in_basket(np.array([BASKET_INNER_RADIUS_M + 1e-3, 0.0, -0.01]))
    assert not in_basket(np.array([0.0, 0.0, -BASKET_DEPTH_M - 1e-3]))
    assert not in_basket(np.array([0.0, 0.0, 0.1]))


def test_at_rest_in_the_basket_for_0_3_s_is_caught():
    outcome = run_judge([0.0, 0.01, -0.05])
    assert outcome.caught and outcome.outcome == "caught"
    assert outcome.decided_time_s == pytest.approx(0.3, abs=1.5e-3)


def test_at_rest_relative_to_a_moving_basket_is_caught():
    outcome = run_judge([0.0, 0.0, -0.05], v_piglet=(0.5, 0, 0), v_basket=(0.5, 0, 0))
    assert outcome.caught


def test_rattling_in_the_basket_is_not_at_rest():
    outcome = run_judge([0.0, 0.0, -0.05], v_piglet=(0, 0, 1.0))
    assert not outcome.caught and outcome.outcome == "timeout"
    assert outcome.decided_time_s == pytest.approx(0.8, abs=1.5e-3)


def test_near_the_floor_is_missed_at_once():
    judge_floor = JudgeConfig(floor_height_m=2.0)  # Piglet is 1.65 m up here
    outcome = run_judge([0.0, 0.3, 0.3], config=judge_floor)
    assert outcome.outcome == "floor" and outcome.decided_time_s == 0.0


# --- Scripted scenes: each branch of the judge against an answer known by hand ---------
# A scene gives, at each time t, Piglet's and the basket's state in the paper frame, the
# contact flag, the joint velocities and the published estimate. Poses and velocities
# are turned into the world frame the judge reads, one 1 ms sample at a time.

G_P = np.array([0.0, -9.81, 0.0])  # gravity in the paper frame (Y up)
LIMITS = np.array([2.62, 2.62, 2.62, 2.62, 5.26, 4.18, 5.26])  # Franka's [rad/s]
R_WC_UP = RotationMatrix()  # basket opening toward world +z (paper +Y)


@dataclass
class Sample:
    piglet_P: np.ndarray
    piglet_v_P: np.ndarray = field(default_factory=lambda: np.zeros(3))
    basket_P: np.ndarray = field(default_factory=lambda: np.array([0.0, 0.3, -0.4]))
    basket_v_P: np.ndarray = field(default_factory=lambda: np.zeros(3))
    basket_w_W: np.ndarray = field(default_factory=lambda: np.zeros(3))
    contact: bool = False
    joint_v: np.ndarray = field(default_factory=lambda: np.zeros(7))
    estimate: object = field(default_factory=NoEstimate)
    external_torque: np.ndarray = field(default_factory=lambda: np.zeros(7))


def run_scene(scene, until_s: float, config: JudgeConfig | None = None,
              drag_per_m: float = 0.0, R_WC: RotationMatrix = R_WC_UP):
    """The judge's outcome and state after sampling `scene(t)` every 1 ms to `until_s`."""
    config = config or JudgeConfig(timeout_s=until_s + 1.0)
    robot_plant, _ = make_robot_plant()
    judge = CatchJudge(config, PIGLET, BASKET, RigidTransform(), LIMITS, 0.001, drag_per_m,
                       EndEffectorWrenchEstimator(robot_plant, BASKET_CENTER_FRAME))
    simulator = Simulator(judge)
    simulator.set_monitor(judge.monitor)
    context = simulator.get_mutable_context()
    for k in range(int(round(until_s / 0.001)) + 1):
        s = scene(k * 0.001)
        X_WC = RigidTransform(R_WC, paper_to_world_point(s.basket_P))
        X_WPig = RigidTransform(paper_to_world_point(s.piglet_P))
        judge.GetInputPort("body_poses").FixValue(context, [RigidTransform(), X_WPig, X_WC])
        judge.GetInputPort("body_spatial_velocities").FixValue(context, [
            SpatialVelocity.Zero(),
            SpatialVelocity(w=np.zeros(3), v=paper_to_world_vector(s.piglet_v_P)),
            SpatialVelocity(w=s.basket_w_W, v=paper_to_world_vector(s.basket_v_P))])
        judge.GetInputPort("panda_state").FixValue(context, np.concatenate([np.zeros(7),
                                                                            s.joint_v]))
        judge.GetInputPort("intercept").FixValue(context, s.estimate)
        judge.GetInputPort("piglet_contact").FixValue(context, [float(s.contact)])
        judge.GetInputPort("panda_external_torque").FixValue(context, s.external_torque)
        # The update at k ms runs within this advance, on the values just fixed.
        simulator.AdvanceTo(k * 0.001 + 0.0005)
        if judge.decided(context):
            break
    return judge.outcome(context), judge.judge_state(context)


def in_basket_at(basket_P, depth_m=0.05):
    """A point `depth_m` below the opening of an upright basket at basket_P (paper)."""
    return np.asarray(basket_P) + np.array([0.0, -depth_m, 0.0])


def test_the_plane_crossing_is_interpolated_between_samples():
    # A straight flight at 7 m/s toward the robot, crossing Z = -0.4 at t = 3/70 s,
    # between the 42 and 43 ms samples; the basket sits 5 cm to +X of the crossing.
    p0, v = np.array([0.1, 0.2, -0.1]), np.array([0.7, -0.35, -7.0])
    basket = np.array([0.1 + 0.7 * 3 / 70 + 0.05, 0.2 - 0.35 * 3 / 70, -0.4])
    outcome, _ = run_scene(lambda t: Sample(p0 + v * t, v, basket_P=basket), 0.08)
    assert outcome.crossed_plane
    assert outcome.time_of_flight_s == pytest.approx(3 / 70, abs=1e-9)
    assert outcome.crossing_xy_m == pytest.approx([0.1 + 0.7 * 3 / 70, 0.2 - 0.35 * 3 / 70],
                                                  abs=1e-9)
    assert outcome.miss_distance_m == pytest.approx(0.05, abs=1e-9)


def test_contact_before_the_plane_continues_the_free_flight_to_it():
    # Free flight under gravity (no drag) that touches the basket's lip at 30 ms, at
    # Z = -0.31, and stops there. The crossing is that of the free flight continued from
    # the last sample before the contact: analytic, t = 0.4 / 7 s.
    p0, v0 = np.array([0.0, 0.4, 0.0]), np.array([0.0, 1.0, -7.0])
    t_contact = 0.030

    def scene(t):
        if t < t_contact:
            return Sample(p0 + v0 * t + 0.5 * G_P * t * t, v0 + G_P * t)
        stopped = p0 + v0 * t_contact + 0.5 * G_P * t_contact ** 2
        return Sample(stopped, contact=True)

    outcome, _ = run_scene(scene, 0.06)
    t_cross = 0.4 / 7.0
    assert outcome.first_contact_time_s == pytest.approx(t_contact, abs=1e-9)
    assert outcome.time_of_flight_s == pytest.approx(t_cross, abs=2e-3)
    expected_y = 0.4 + 1.0 * t_cross - 0.5 * 9.81 * t_cross ** 2
    assert outcome.crossing_xy_m == pytest.approx([0.0, expected_y], abs=1e-3)


def test_a_throw_that_never_reaches_the_plane_is_measured_where_it_came_nearest():
    # Piglet falls straight down at Z = -0.3, 10 cm short of the plane, 20 cm to +X of
    # the basket: no crossing, and the miss distance is taken at its nearest sample.
    outcome, _ = run_scene(
        lambda t: Sample(np.array([0.2, 0.3 - 2.0 * t, -0.3]), np.array([0.0, -2.0, 0.0])),
        0.05)
    assert not outcome.crossed_plane and outcome.time_of_flight_s is None
    assert outcome.miss_distance_m == pytest.approx(0.2, abs=1e-9)


def test_in_the_basket_then_out_of_it_is_left_basket():
    # In the basket, moving (not at rest), then leaving upward at 10 m/s: it is 25 cm
    # from the basket's centre after 25 ms more, and the judge says left_basket then.
    basket = np.array([0.0, 0.3, -0.4])
    inside = in_basket_at(basket)

    def scene(t):
        if t < 0.02:
            return Sample(inside, np.array([0.0, 1.0, 0.0]), basket_P=basket)
        return Sample(inside + np.array([0.0, 10.0 * (t - 0.02), 0.0]),
                      np.array([0.0, 10.0, 0.0]), basket_P=basket)

    outcome, _ = run_scene(scene, 0.2)
    assert outcome.outcome == "left_basket" and not outcome.caught
    # |p_C| = 0.05 m below the opening, then 10 m/s up: 0.25 m away 30 ms after 20 ms.
    assert outcome.decided_time_s == pytest.approx(0.050, abs=1.5e-3)


@pytest.mark.parametrize("height_above_opening_m, caught", [(0.035, True), (0.045, False)])
def test_a_centre_just_above_the_opening_counts_within_the_margin(height_above_opening_m,
                                                                  caught):
    basket = np.array([0.0, 0.3, -0.4])
    piglet = basket + np.array([0.0, height_above_opening_m, 0.0])
    outcome, _ = run_scene(lambda t: Sample(piglet, basket_P=basket), 0.4,
                           JudgeConfig(timeout_s=0.4))
    assert outcome.caught is caught


def test_a_rest_that_is_interrupted_starts_again():
    # At rest from 0 to 0.2 s, jolted for 10 ms, at rest again from 0.21 s: caught at
    # 0.51 s (0.3 s of unbroken rest), not at 0.3 s.
    basket = np.array([0.0, 0.3, -0.4])
    inside = in_basket_at(basket)

    def scene(t):
        jolt = 0.2 <= t < 0.21
        return Sample(inside, np.array([0.0, 0.5 if jolt else 0.0, 0.0]), basket_P=basket)

    outcome, _ = run_scene(scene, 1.0)
    assert outcome.caught
    assert outcome.decided_time_s == pytest.approx(0.51, abs=1.5e-3)


@pytest.mark.parametrize("piglet_turns_with_the_basket, caught", [(True, True), (False, False)])
def test_rest_is_measured_against_the_rotating_basket(piglet_turns_with_the_basket, caught):
    # The basket turns at 4 rad/s about world x, through its own origin; Piglet sits
    # 5 cm inside it, where the basket moves at |w x r| = 0.2 m/s, above the 0.15 m/s
    # rest speed: at rest only if Piglet turns with it.
    basket = np.array([0.0, 0.3, -0.4])
    inside = in_basket_at(basket)
    w_W = np.array([4.0, 0.0, 0.0])
    r_W = paper_to_world_point(inside) - paper_to_world_point(basket)
    v_W = np.cross(w_W, r_W)  # the basket's velocity at Piglet's centre
    v_P = np.asarray(world_to_paper_vector(v_W)) if piglet_turns_with_the_basket else np.zeros(3)
    outcome, _ = run_scene(lambda t: Sample(inside, v_P, basket_P=basket, basket_w_W=w_W),
                           0.4, JudgeConfig(timeout_s=0.4))
    assert np.linalg.norm(v_W) == pytest.approx(0.2)
    assert outcome.caught is caught


def test_the_goal_is_reached_when_the_basket_comes_within_tolerance_of_it():
    # The goal is 10 cm to +X of home; the basket moves there at 1 m/s from t = 0: it
    # is within the 1 cm tolerance from t = 0.09 s.
    goal = InterceptEstimate("test", 0.0, 0.0, (0.1, 0.3), 0.5)
    outcome, _ = run_scene(lambda t: Sample(
        np.array([0.0, 1.0, 2.0]), basket_P=np.array([min(t, 0.1), 0.3, -0.4]),
        basket_v_P=np.array([1.0, 0.0, 0.0]), estimate=goal), 0.2)
    assert outcome.time_to_goal_s == pytest.approx(0.09, abs=1.5e-3)


def test_peak_joint_speeds_are_relative_to_the_limits_and_split_at_first_contact():
    # Joint 5 at 2.09 rad/s (0.5 of its 4.18) before the contact at 50 ms, joint 1 at
    # 2.62 rad/s (1.0 of its limit) after it.
    def scene(t):
        v = np.zeros(7)
        if t < 0.05:
            v[5] = -2.09
            return Sample(np.array([0.0, 1.0, 2.0]), joint_v=v)
        v[1] = 2.62
        return Sample(np.array([0.0, 1.0, 2.0]), joint_v=v, contact=True)

    outcome, _ = run_scene(scene, 0.1)
    assert outcome.peak_joint_speed_ratio == pytest.approx([0, 1.0, 0, 0, 0, 0.5, 0])
    assert outcome.peak_joint_speed_ratio_in_flight == pytest.approx([0, 0, 0, 0, 0, 0.5, 0])


def test_caught_comes_before_floor_and_floor_before_left_basket():
    # Basket and Piglet sink together at 0.1 m/s (at rest relative to each other) and
    # Piglet's centre reaches the floor height in the step where its 0.3 s of rest end.
    start = np.array([0.0, 0.3, -0.4])
    down = np.array([0.0, -0.1, 0.0])
    z0_W = paper_to_world_point(in_basket_at(start))[2]

    def sinking(t):
        basket = start + down * t
        return Sample(in_basket_at(basket), down, basket_P=basket, basket_v_P=down)

    both = JudgeConfig(timeout_s=1.0, floor_height_m=z0_W - 0.1 * 0.29995)
    outcome, _ = run_scene(sinking, 0.5, both)
    assert outcome.outcome == "caught"
    assert outcome.decided_time_s == pytest.approx(0.3, abs=1e-9)
    earlier = JudgeConfig(timeout_s=1.0, floor_height_m=z0_W - 0.1 * 0.2495)
    outcome, _ = run_scene(sinking, 0.5, earlier)
    assert outcome.outcome == "floor"
    assert outcome.decided_time_s == pytest.approx(0.25, abs=1e-9)

    # Having been in the basket, now far from it and at the floor: floor, not left_basket.
    def dropped(t):
        if t < 0.01:
            return Sample(in_basket_at(start), np.array([0.0, 1.0, 0.0]), basket_P=start)
        return Sample(np.array([0.0, -1.5, 0.0]), basket_P=start)

    outcome, _ = run_scene(dropped, 0.1, JudgeConfig(timeout_s=1.0))
    assert outcome.outcome == "floor"
    assert outcome.decided_time_s == pytest.approx(0.01, abs=1e-9)


def _resting(external_torque=None, joint_v=None, contact=True, after_s=0.1):
    """Piglet at rest in an upright basket; from `after_s` on, the given arm signals."""
    basket = np.array([0.0, 0.3, -0.4])
    external_torque = np.zeros(7) if external_torque is None else external_torque
    joint_v = np.zeros(7) if joint_v is None else joint_v

    def scene(t):
        late = t >= after_s
        return Sample(in_basket_at(basket), basket_P=basket, contact=contact,
                      joint_v=joint_v if late else np.zeros(7),
                      external_torque=external_torque if late else np.zeros(7))
    return scene


def test_a_joint_over_its_speed_limit_ends_the_throw_as_a_reflex():
    fast = np.zeros(7)
    fast[2] = 1.01 * LIMITS[2]
    outcome, _ = run_scene(_resting(joint_v=fast), 0.5, JudgeConfig(timeout_s=1.0))
    assert outcome.outcome == "reflex" and not outcome.caught
    assert outcome.decided_time_s == pytest.approx(0.1, abs=1e-9)
    assert outcome.safety_violation_kind == "joint_speed"
    assert outcome.safety_violation.startswith("joint 3 speed")
    # At the limit is within it: caught after its 0.3 s of rest.
    fast[2] = LIMITS[2]
    outcome, _ = run_scene(_resting(joint_v=fast), 0.5, JudgeConfig(timeout_s=1.0))
    assert outcome.outcome == "caught" and outcome.safety_violation is None


def test_external_torque_over_the_upper_threshold_is_a_reflex_under_it_a_contact_flag():
    # Wrench thresholds out of the way: a lone joint torque is a large end-effector force.
    config = JudgeConfig(timeout_s=1.0, collision_behavior=CollisionBehaviorConfig(
        lower_force_thresholds=[1e4] * 6, upper_force_thresholds=[1e4] * 6))
    upper = np.array(config.collision_behavior.upper_torque_thresholds)
    lower = np.array(config.collision_behavior.lower_torque_thresholds)
    over = np.zeros(7)
    over[3] = -(upper[3] + 0.5)
    outcome, _ = run_scene(_resting(external_torque=over), 0.5, config)
    assert outcome.outcome == "reflex"
    assert outcome.safety_violation == f"joint 4 external torque {upper[3] + 0.5:.2f} N m > 30 N m"
    assert outcome.peak_external_torque_nm[3] == pytest.approx(upper[3] + 0.5)
    between = np.zeros(7)
    between[3] = (lower[3] + upper[3]) / 2
    outcome, _ = run_scene(_resting(external_torque=between), 0.5, config)
    assert outcome.outcome == "caught" and outcome.contact_flagged
    # Without contact nothing external acts, whatever the port says.
    outcome, _ = run_scene(_resting(external_torque=over, contact=False), 0.5, config)
    assert outcome.outcome == "caught" and outcome.peak_external_torque_nm == (0.0,) * 7


def test_with_robot_safety_off_the_violation_is_recorded_and_the_throw_goes_on():
    over = np.zeros(7)
    over[0] = 40.0
    config = JudgeConfig(timeout_s=1.0, robot_safety=False)
    outcome, _ = run_scene(_resting(external_torque=over), 0.5, config)
    assert outcome.outcome == "caught"
    assert outcome.safety_violation_kind == "joint_torque"
    assert outcome.safety_violation_time_s == pytest.approx(0.1, abs=1e-9)


def test_an_end_effector_force_over_its_threshold_is_a_reflex():
    # Joint torques that a 45 N push along the base's z at the basket centre gives at
    # q = 0 (J^T F, Drake's Jacobian): every joint under its torque threshold.
    robot_plant, _ = make_robot_plant()
    context = robot_plant.CreateDefaultContext()
    J = robot_plant.CalcJacobianSpatialVelocity(
        context, JacobianWrtVariable.kV, robot_plant.GetFrameByName(BASKET_CENTER_FRAME),
        np.zeros(3), robot_plant.world_frame(), robot_plant.world_frame())
    tau = J.T @ np.array([0, 0, 0, 0, 0, 45.0])
    config = JudgeConfig(timeout_s=1.0)
    assert (np.abs(tau) < config.collision_behavior.upper_torque_thresholds).all()
    outcome, _ = run_scene(_resting(external_torque=tau), 0.5, config)
    assert outcome.outcome == "reflex" and outcome.safety_violation_kind == "cartesian_force"
    assert outcome.safety_violation == "external Fz 45.0 N > 40 N"
    assert outcome.peak_external_wrench[2] == pytest.approx(45.0, abs=1e-6)


# --- Edges and components the scenes above leave open (mutation testing, issue 32) ----

def test_in_basket_holds_its_boundaries_and_reads_both_radial_axes():
    assert in_basket(np.array([BASKET_INNER_RADIUS_M, 0.0, -0.05]))  # on the wall
    assert in_basket(np.array([0.0, 0.0, -BASKET_DEPTH_M]))  # on the bottom
    assert in_basket(np.array([0.0, 0.0, 0.04]))  # at the opening's margin
    # Off along y alone (x and z inside): outside; so is the diagonal beyond the wall.
    assert not in_basket(np.array([0.0, 0.08, -0.05]))
    assert not in_basket(np.array([0.054, 0.054, -0.05]))


def test_an_undecided_judge_reports_a_timeout_with_no_crossing_and_an_infinite_miss():
    judge = make_judge(JudgeConfig())
    outcome = judge.outcome(judge.CreateDefaultContext())
    assert outcome.outcome == "timeout" and not outcome.caught
    assert not outcome.crossed_plane and outcome.miss_distance_m == np.inf
    assert outcome.crossing_xy_m is None and outcome.basket_xy_at_crossing_m is None
    record = outcome.as_dict()  # the experiment records' form
    assert record["outcome"] == "timeout" and record["miss_distance_m"] == np.inf
    assert list(record) == [f.name for f in fields(outcome)]


def test_the_cell_names_its_judge_for_the_diagram_and_its_readers():
    from drake_catch.cell import build_cell
    from drake_catch.scenario import Scenario

    cell = build_cell(Scenario())
    assert cell.judge.get_name() == "catch_judge"
    assert cell.diagram.GetSubsystemByName("catch_judge") is cell.judge


def test_the_simulator_stops_on_the_judges_termination():
    from pydrake.systems.analysis import SimulatorStatus

    judge = make_judge(JudgeConfig())  # Piglet at the world origin: on the floor at once
    simulator, context = judge_at_rest_inputs(judge, [RigidTransform()] * 3,
                                              [SpatialVelocity.Zero()] * 3)
    status = simulator.AdvanceTo(1.0)
    assert status.reason() == SimulatorStatus.ReturnReason.kReachedTerminationCondition
    assert status.message() == "throw decided"
    assert status.system().get_name() == judge.get_name()
    assert judge.outcome(context).outcome == "floor" and context.get_time() < 0.01


def test_the_timeout_decides_at_its_own_sample():
    outcome, _ = run_scene(lambda t: Sample(np.array([0.0, 1.0, 2.0])), 0.1,
                           JudgeConfig(timeout_s=0.05))
    assert outcome.outcome == "timeout" and outcome.decided_time_s == pytest.approx(0.05,
                                                                                   abs=1e-9)


def test_the_basket_at_the_crossing_is_interpolated_not_the_nearest_sample():
    # The basket moves at 1 m/s in X and 0.5 m/s in Y; Piglet crosses at 3/70 s, between
    # samples: the basket's position there is interpolated as Piglet's is.
    p0, v = np.array([0.1, 0.2, -0.1]), np.array([0.0, 0.0, -7.0])
    basket_v = np.array([1.0, 0.5, 0.0])

    def scene(t):
        return Sample(p0 + v * t, v, basket_P=np.array([0.0, 0.3, -0.4]) + basket_v * t,
                      basket_v_P=basket_v)

    outcome, _ = run_scene(scene, 0.08)
    t_cross = 3 / 70
    assert outcome.basket_xy_at_crossing_m == pytest.approx([t_cross, 0.3 + 0.5 * t_cross],
                                                            abs=1e-9)


def test_a_contact_before_the_plane_records_the_basket_where_it_is_then():
    # As in the lip contact above, with the basket off-centre in X and Y; and a flight
    # that would need more than 0.5 s to reach the plane records no crossing at all.
    basket = np.array([0.12, 0.27, -0.4])
    p0, v0 = np.array([0.0, 0.4, 0.0]), np.array([0.0, 1.0, -7.0])

    def scene(t, v=v0):
        if t < 0.03:
            return Sample(p0 + v * t + 0.5 * G_P * t * t, v + G_P * t, basket_P=basket)
        return Sample(p0 + v * 0.03 + 0.5 * G_P * 0.03 ** 2, contact=True, basket_P=basket)

    outcome, _ = run_scene(scene, 0.06)
    assert outcome.crossed_plane
    assert outcome.basket_xy_at_crossing_m == pytest.approx([0.12, 0.27], abs=1e-12)
    slow = np.array([0.0, 4.0, -0.6])  # 0.4 m short of the plane at 0.6 m/s: 0.65 s
    outcome, _ = run_scene(lambda t: scene(t, slow), 0.06)
    assert outcome.first_contact_time_s is not None and not outcome.crossed_plane


def test_the_nearest_approach_is_measured_to_the_plane_itself():
    # Piglet passes Z = +0.4 (the plane's mirror image) on its way and stops at Z = -0.3,
    # 10 cm short of the plane, while the basket moves in X: the miss is taken at
    # Z = -0.3, the sample nearest Z = -0.4.
    def scene(t):
        z = max(1.0 - 13.0 * t, -0.3)
        return Sample(np.array([0.0, 0.3, z]), basket_P=np.array([t, 0.3, -0.4]))

    outcome, _ = run_scene(scene, 0.2)
    assert not outcome.crossed_plane
    first_at_stop = np.ceil(1.3 / 13.0 / 0.001) * 0.001
    assert outcome.basket_xy_at_crossing_m[0] == pytest.approx(first_at_stop, abs=1e-9)


@pytest.mark.parametrize("piglet_turns_with_the_basket, caught", [(True, True), (False, False)])
def test_rest_against_a_basket_turning_about_all_three_axes(piglet_turns_with_the_basket,
                                                            caught):
    # w and r with every component non-zero, so every term of w x r counts: |w x r| =
    # 0.35 m/s (above the 0.15 m/s rest speed), and any one term wrong or swapped moves
    # the basket's velocity at Piglet by at least 0.42 m/s.
    basket = np.array([0.0, 0.3, -0.4])
    w_W, r_W = np.array([6.0, -8.0, 10.0]), np.array([-0.05, 0.03, -0.07])
    assert in_basket(r_W)  # R_WC_UP: the basket frame has the world's axes
    inside = np.asarray(world_to_paper_vector(r_W)) + basket
    v_P = (np.asarray(world_to_paper_vector(np.cross(w_W, r_W)))
           if piglet_turns_with_the_basket else np.zeros(3))
    outcome, _ = run_scene(lambda t: Sample(inside, v_P, basket_P=basket, basket_w_W=w_W),
                           0.4, JudgeConfig(timeout_s=0.4))
    assert outcome.caught is caught


def test_a_relative_speed_exactly_at_the_rest_speed_is_at_rest():
    basket = np.array([0.0, 0.3, -0.4])
    config = JudgeConfig(timeout_s=0.4)
    v_P = np.array([0.0, 0.0, config.rest_speed_m_s])  # world x: exact through the frames
    assert np.linalg.norm(paper_to_world_vector(v_P)) == config.rest_speed_m_s
    outcome, _ = run_scene(lambda t: Sample(in_basket_at(basket), v_P, basket_P=basket),
                           0.4, config)
    assert outcome.caught


def test_the_goal_tolerance_and_the_floor_height_are_inclusive():
    from drake_catch.frames import world_to_paper_point

    config = JudgeConfig()
    basket = np.array([0.0, 0.3, -0.4])
    # The judge reads the basket back from the world; the goal exactly a tolerance away.
    seen_y = world_to_paper_point(paper_to_world_point(basket))[1]
    goal = InterceptEstimate("test", 0.0, 0.0, (config.goal_tolerance_m, seen_y), 0.5)
    outcome, _ = run_scene(lambda t: Sample(np.array([0.0, 1.0, 2.0]), basket_P=basket,
                                            estimate=goal), 0.01)
    assert outcome.time_to_goal_s == 0.0
    # A Piglet whose centre is exactly at the floor height is on the floor.
    piglet = np.array([0.0, -0.9, 1.0])
    on_floor = JudgeConfig(floor_height_m=float(paper_to_world_point(piglet)[2]))
    outcome, _ = run_scene(lambda t: Sample(piglet), 0.01, on_floor)
    assert outcome.outcome == "floor" and outcome.decided_time_s == 0.0
