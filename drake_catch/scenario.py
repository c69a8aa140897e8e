"""The scenario: every parameter of a catching experiment, as a dataclass tree.

Loaded from YAML with `pydrake.common.yaml.yaml_load_typed`; every key has a default,
so an empty file is the paper's set-up. Positions are in the paper frame
(drake_catch.frames), all units SI. Each default names its source (docs/sources.md).
"""


import dataclasses
import math
import typing
from dataclasses import dataclass, field
from pathlib import Path

import yaml
from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed

from drake_catch.frames import GRAVITY_M_S2
from drake_catch.world.objects import OBJECTS


class ScenarioError(ValueError):
    """A scenario file or value that cannot be used; the message is one line."""


@dataclass
class FlightTimeQuantiles:
    """The paper's Table I: measured times of flight at one throwing distance."""

    distance_m: float = 0.0
    min_s: float = 0.0
    median_s: float = 0.0
    max_s: float = 0.0


def _paper_flight_times() -> list[FlightTimeQuantiles]:
    return [
        FlightTimeQuantiles(distance_m=5.12, min_s=0.815, median_s=0.974, max_s=1.062),
        FlightTimeQuantiles(distance_m=6.70, min_s=1.135, median_s=1.206, max_s=1.292),
    ]


@dataclass
class ThrowConfig:
    """How a person aiming at the basket releases Piglet.

    distance_m is the depth from the release point to the interception plane. The
    thrower picks a time of flight from `flight_times` and an aim point scattered
    around the basket's home, then launches the velocity that reaches that point at
    that time under gravity and drag.
    """

    # The paper's two throwing distances [m].
    distances_m: list[float] = field(default_factory=lambda: [5.12, 6.70])
    # Underarm release height in the paper frame (Y; 1.05 m above the floor), spread.
    release_y_m: float = -0.05
    release_y_std_m: float = 0.05
    # Lateral release position (X) spread of a person standing on a mark [m].
    release_x_std_m: float = 0.05
    # Aim scatter of the plane crossings around the basket's home [m]. 2 sigma = 20 cm,
    # the travel the paper gives the arm in a 5.12 m throw; truncated at 2.5 sigma.
    aim_x_std_m: float = 0.10
    aim_y_std_m: float = 0.08
    aim_truncation_sigma: float = 2.5
    # Tumbling of a thrown plush toy: log-normal rate, median about 1.6 rev/s.
    spin_median_rad_s: float = 10.0
    spin_log_std: float = 0.5
    flight_times: list[FlightTimeQuantiles] = field(default_factory=_paper_flight_times)
    # What is thrown: piglet (the paper's), tennis_ball or foam_ball (world/objects.py).
    # In a scenario file it also sets the defaults of the object's drag
    # (aerodynamics), colour range (perception.hsv_*) and surface offset
    # (predictor.ekf.camera_surface_offset_m); in Python, use Scenario.for_object.
    object: str = "piglet"


@dataclass
class AerodynamicsConfig:
    """Quadratic drag F = -1/2 rho Cd A |v| v (docs/sources.md, "A thrown plush toy")."""

    # Air at 20 C, sea level [kg/m^3].
    air_density_kg_m3: float = 1.2
    # Fuzzy tumbling body: 0.8-1.2 is plausible (sphere 0.45, flat plate 1.28).
    drag_coefficient: float = 1.0
    # Mean projected area of the tumbling toy [m^2] (docs/sources.md calc uses 0.015).
    reference_area_m2: float = 0.015


# Franka's Cartesian translational acceleration limit [m/s^2].
FRANKA_MAX_ACCELERATION_M_S2 = 13.0
# The sprung basket's cup and carriage, as in models/basket_sprung.sdf [kg].
SPRUNG_MOVING_MASS_KG = 0.2


def sprung_moving_mass_kg(pad: str) -> float:
    """The sprung cup and carriage, with the pad if there is one [kg]."""
    if pad == "none":
        return SPRUNG_MOVING_MASS_KG
    from drake_catch.world.foam_pad import MEMORY_FOAM  # scipy: only when padded
    return SPRUNG_MOVING_MASS_KG + MEMORY_FOAM.mass_kg


def min_mount_preload_n(pad: str) -> float:
    """The preload that holds the cup at its stop against its weight and Franka's 13 m/s^2."""
    return sprung_moving_mass_kg(pad) * (GRAVITY_M_S2 + FRANKA_MAX_ACCELERATION_M_S2)


BASKET_MOUNTS = ("rigid", "sprung")
BASKET_PADS = ("none", "memory_foam")


@dataclass
class BasketMountConfig:
    """How the cup sits on the flange: sprung (ours, the default) or rigid (the paper's).

    Rigid, every catch's impact (150-330 N) breaks Franka's 40 N reflex threshold; on
    the tuning block the sprung cup caught more (oracle 40 against 39, colour + EKF 35
    against 31 of 39) and no catch broke a threshold.

    Sprung: the cup's carriage slides 8 cm along the cup's axis on a rail, pressed
    against a stop by a spring with this preload, with a damper; across the axis the
    cup floats on the carriage on springs and dampers (drake_catch/world/basket_mount.py).
    """

    kind: str = "sprung"
    # Along the axis: the rail's spring [N/m], its preload at the stop [N], its damper.
    stiffness_n_per_m: float = 100.0
    preload_n: float = 5.0
    damping_n_s_per_m: float = 8.0
    # Its return (rebound) damping, stiffer, so that the carriage does not strike the
    # stop on its way back [N s/m].
    rebound_damping_n_s_per_m: float = 40.0
    # Across the axis: the cup on the carriage [N/m], [N s/m].
    lateral_stiffness_n_per_m: float = 300.0
    lateral_damping_n_s_per_m: float = 8.0
    # What lines the cup's bottom: nothing (the paper's bare cup) or memory_foam (ours,
    # drake_catch/world/foam_pad.py: a 6 cm pad that keeps a tennis ball in; the wall
    # is 6 cm taller, the cup 68 g heavier, so the sprung mount's preload must be too).
    pad: str = "none"


@dataclass
class RobotConfig:
    """Where the basket waits, and how it faces the throw."""

    # Basket centre at home, on the interception plane (X, Y) [m].
    home_xy_m: list[float] = field(default_factory=lambda: [0.0, 0.30])
    # Basket axis tilted from vertical toward the thrower [deg]. A basket that opens
    # horizontally lets the toy fall out after the hit (feasibility trial: ~35 deg).
    basket_tilt_deg: float = 35.0
    # The home posture among those that put the basket there: centred (every joint near
    # the middle of its range) or agile (the basket moves fastest in the plane under
    # the joint limits; control/home_pose.py, control/reach.py).
    posture: str = "centred"
    basket_mount: BasketMountConfig = field(default_factory=BasketMountConfig)


@dataclass
class CushionConfig:
    """The cushioning catch (ours): the basket gives way along Piglet's incoming velocity.

    Before the predicted arrival the basket backs up toward the thrower, then speeds up
    along Piglet's velocity so that it moves at min(sqrt(distance_m * acceleration_m_s2),
    Franka's 1.7 m/s) at the arrival, and brakes to rest after it: the relative speed at
    contact drops by that speed. Half of distance_m is travelled before the arrival and
    half after, both at acceleration_m_s2.
    """

    enabled: bool = False
    # The whole travel along the incoming direction [m].
    distance_m: float = 0.20
    # 5.3 m/s^2: what the Panda's joints give along X at home (benchmarks/arm_reach.py),
    # under Franka's Cartesian 13 m/s^2.
    acceleration_m_s2: float = 5.3


@dataclass
class ControllerConfig:
    """The paper's per-axis velocity controller, with Franka's Cartesian limits."""

    # The paper's controller period (1000 Hz) [Hz].
    rate_hz: float = 1000.0
    # How the distance to the goal becomes a speed. proportional: the paper's, per axis,
    # gain_per_s times the distance. braking (ours): along the straight line to the
    # goal, the fastest speed that can still stop there at braking_deceleration_m_s2,
    # and braking_gain_per_s times the distance in the last centimetres.
    approach: str = "proportional"
    # Per-axis proportional gain from distance to velocity [1/s]. 7.6/s is where a
    # 1.7 m/s command can still stop at 13 m/s^2; 8/s keeps the approach brisk.
    gain_per_s: float = 8.0
    # The braking approach: a deceleration kept under Franka's 13 m/s^2, so that the
    # rate limit never cuts a stop short, and the final linear zone's gain, well under
    # the joint controller's 30 rad/s bandwidth [m/s^2, 1/s].
    braking_deceleration_m_s2: float = 10.0
    braking_gain_per_s: float = 15.0
    # Franka Cartesian limits: 1.7 m/s, 13 m/s^2, 2.5 rad/s.
    max_speed_m_s: float = 1.7
    max_acceleration_m_s2: float = FRANKA_MAX_ACCELERATION_M_S2
    max_angular_speed_rad_s: float = 2.5
    # Holds the basket's home orientation [1/s].
    orientation_gain_per_s: float = 5.0
    # Goals are clamped to this window around home, half-widths in X and Y [m]: the
    # reach the paper's arm uses (about 60 cm of travel in a 6.70 m throw), well inside
    # the Panda's workspace, so a wild estimate cannot drive the arm into its limits.
    workspace_half_extent_m: list[float] = field(default_factory=lambda: [0.35, 0.30])
    cushion: CushionConfig = field(default_factory=CushionConfig)


@dataclass
class DiffIkConfig:
    """Drake's differential inverse kinematics, within the Panda's joint limits."""

    # Pull toward the home posture in the null space [1/s].
    joint_centering_gain_per_s: float = 1.0
    # Keep this far inside the published joint position limits [rad].
    position_margin_rad: float = 0.05
    # Command at most this fraction of the published joint velocity limits, so that
    # the joint controller's tracking overshoot stays within them.
    velocity_limit_fraction: float = 0.9
    # The basket is round, so its spin about its own axis changes nothing for a catch.
    # Left free, that freedom lets the joints move the basket faster under their
    # limits: at home, 13.8 against 5.3 m/s^2 and 2.1 against 0.77 m/s along X
    # (docs/sources.md, "The arm's reach in the plane").
    free_basket_spin: bool = False
    # A command that turns or slows faster than the joints allow has no exact solution:
    # follow the nearest one on the way from the current twist (true), or brake every
    # joint until the command is feasible again (false), which stalls the basket in most
    # approaches. Held-out, colour + EKF (examples/results/*_0.5): true catches 316
    # against 304 of 400 at the paper's latency (p = 0.22) but 303 against 324 with our
    # measured latency (p = 0.008, 83 against 60 bounces out of the basket): off.
    follow_nearest_feasible: bool = False


@dataclass
class JointControlConfig:
    """Inverse-dynamics joint controller that tracks the commanded joint trajectory."""

    natural_frequency_rad_s: float = 30.0
    damping_ratio: float = 1.0
    # Feed the commanded joint acceleration forward (computed torque on the full model),
    # so the arm follows the commanded trajectory without the feedback loop's lag of
    # about 2 zeta / omega = 67 ms; off, the feedback alone tracks it.
    feedforward_acceleration: bool = False


@dataclass
class LatencyConfig:
    """Processing latency from sensor input to a published interception point.

    preset "paper": each estimate takes a time drawn uniformly from 128-176 ms (the
    paper's measurement), and the pipeline works on one estimate at a time: inputs that
    arrive while it is busy wait for the next cycle. preset "measured": the same, with
    our own chain's compute time (localisers and predictor per estimate, timed by
    `drake-catch experiment latency`; the defaults are colour + EKF's median and 95th
    percentile on a 2-core machine with the recursive EKF of 0.6.0, 2.9 and 4.0 ms;
    the published run, examples/results/latency, gave 3.0 and 4.6 ms). preset "fixed": every
    estimate takes `fixed_s`, and estimates overlap. "fixed" with 0 is the physical limit.
    """

    preset: str = "paper"
    fixed_s: float = 0.0
    paper_min_s: float = 0.128
    paper_max_s: float = 0.176
    measured_min_s: float = 0.0029
    measured_max_s: float = 0.0040

    def bounds_s(self) -> tuple[float, float]:
        """The least and the most one estimate takes under this preset [s]."""
        if self.preset == "paper":
            return self.paper_min_s, self.paper_max_s
        if self.preset == "measured":
            return self.measured_min_s, self.measured_max_s
        return self.fixed_s, self.fixed_s


@dataclass
class EkfConfig:
    """The drag-aware extended Kalman filter (state: position, velocity, drag constant)."""

    # White-noise acceleration of the tumbling toy, beyond the drag model [m/s^2/sqrt(Hz)].
    process_acceleration_psd: float = 0.3
    # The toy's k = rho Cd A / (2 m) as identified from throws [1/m]
    # (`drake-catch identify-flight`); None: the nominal value of the object's
    # aerodynamics (scenario.aerodynamics).
    drag_per_m: float | None = None
    # Prior on k: the nominal toy's value, +-25 % (1 sigma), the spread of Cd 0.8-1.2
    # (docs/sources.md).
    drag_prior_relative_std: float = 0.25
    # Random walk of k [1/m/sqrt(s)].
    drag_random_walk: float = 0.01
    # Mahalanobis gate: chi-square with 3 dof at 99.9 %, after this many updates (the
    # robust start makes gating safe from the first one).
    gate_chi2: float = 16.27
    gate_after_updates: int = 0
    # Start from the camera alone, and let radar detections in only after this many
    # camera updates (0: start from both sensors and fuse the radar from the first).
    radar_after_camera_updates: int = 3
    # Radar covariances are scaled by this: the detected-object list hides range-bin
    # quantisation, multipath and calibration errors that its noise model does not.
    radar_covariance_scale: float = 4.0
    # Initial velocity uncertainty [m/s].
    initial_velocity_std_m_s: float = 2.0
    # Publish once the predicted intercept is known this well (1 sigma, worst axis) [m].
    publish_intercept_std_m: float = 0.10
    # deadline: publish earlier too, once the arm must start moving to arrive in time
    # and moving beats staying home (prediction/publish_policy.py); sigma: only below
    # publish_intercept_std_m.
    publish_policy: str = "deadline"
    # Slack kept for the arm under the deadline rule [s], and how close to the point
    # counts as arrived [m] (half the basket's 7.5 cm opening).
    deadline_margin_s: float = 0.1
    # Never send the arm after an estimate less certain than this (1 sigma) [m].
    deadline_max_std_m: float = 0.2
    arrival_tolerance_m: float = 0.0375
    # A run of this many rejected detections restarts the filter from them; a flight
    # that stops coming in restarts it from the last restart_window detections.
    restart_after_rejections: int = 5
    restart_window: int = 8
    # The camera's pixels lie on the surface facing it. For a sphere of radius r seen
    # head-on, half of the pixels of its disc lie within 0.71 r of its front: the median
    # depth is 0.71 r in front of the centre. Piglet's body: r = 0.052-0.06 m
    # (models/piglet.sdf), so 0.04 m.
    camera_surface_offset_m: float = 0.04
    # Each camera point's spread about the centre of mass beyond its own noise, per axis
    # [m]. A round body's visible middle is its centre (0). An elongated one's sits d from
    # its centre of mass along its axis and turns with it: over attitudes uniform on the
    # sphere the offset's per-axis variance is d^2 / 3. The bottle: d = 4.8 cm, the centre
    # of its body's cylinder (models/bottle.sdf), so 2.8 cm
    # (examples/scenarios/bottle_padded_offset_spread.yaml). Modelled as white: the offset
    # turns at the body's spin, 1.6 Hz at its median 10 rad/s, so successive frames share
    # much of it.
    camera_centre_spread_m: float = 0.0
    # Fuse the radar's Doppler reading, gated at chi-square 1 dof, 99.9 %.
    use_radial_velocity: bool = True
    radial_velocity_gate_chi2: float = 10.83


@dataclass
class PredictorConfig:
    """Which predictor publishes the interception point, how often, how late."""

    # oracle (ground truth), ballistic (the paper's baseline), ekf (ours) or cnn (the
    # paper's learned predictor).
    name: str = "oracle"
    # The oracle's update rate; track predictors update on every new detection.
    rate_hz: float = 1000.0
    latency: LatencyConfig = field(default_factory=LatencyConfig)
    # Track predictors publish nothing until they have this many detections.
    min_points: int = 4
    ekf: EkfConfig = field(default_factory=EkfConfig)
    # A systematic error added to every published point (X, Y) [m], e.g. to study a
    # calibration error, or to miss on purpose.
    bias_xy_m: list[float] = field(default_factory=lambda: [0.0, 0.0])
    # The CNN predictor's weights file; empty: the shipped models/cnn_predictor.pt.
    cnn_weights: str = ""
    # Track points the CNN predictor sees (the paper's 10; its weights must match).
    cnn_window: int = 10
    # torch CPU threads for the CNN predictor's inference.
    cnn_threads: int = 1


@dataclass
class CalibrationErrorConfig:
    """Believed minus true sensor mounting: perception uses the believed pose."""

    # In the paper frame [m], and roll-pitch-yaw about the sensor's own axes [deg].
    translation_m: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    rotation_deg: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])


def _camera_calibration_error() -> CalibrationErrorConfig:
    return CalibrationErrorConfig(translation_m=[0.012, -0.008, 0.015],
                                  rotation_deg=[0.6, -0.8, 0.4])


def _radar_calibration_error() -> CalibrationErrorConfig:
    return CalibrationErrorConfig(translation_m=[-0.010, 0.015, 0.008],
                                  rotation_deg=[-0.5, 0.7, -0.9])


@dataclass
class CameraConfig:
    """Intel RealSense D435 at 640x480 (docs/sources.md), depth aligned to colour."""

    fps: float = 30.0
    width: int = 640
    height: int = 480
    # Colour stream at 640x480: fx ~ fy ~ 606-612 px, cx ~ 314-327, cy ~ 238-240.
    focal_px: float = 610.0
    cx_px: float = 320.0
    cy_px: float = 240.0
    # Mounted at the paper origin, looking along +Z, tilted up 30 deg: with its 43 deg
    # vertical field of view it sees the lob from ~0.15 s after release to ~0.3 s
    # before the catch (the toy passes above it at the end).
    position_m: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    pitch_deg: float = 30.0
    # Turned about the vertical from +Z (the thrower) [deg]: +90 looks along +X.
    yaw_deg: float = 0.0
    # Depth range about 0.11 m to 10 m.
    min_depth_m: float = 0.11
    max_depth_m: float = 10.0
    # RMS depth error z^2 * subpixel / (f * B), f of the depth stream, B = 50 mm.
    depth_noise: bool = True
    depth_subpixel: float = 0.08
    depth_focal_px: float = 385.0
    baseline_m: float = 0.05
    # Invalid (0) depth beyond the range and where depth jumps (object edges).
    invalid_depth: bool = True
    edge_jump_m: float = 0.1
    # Gaussian colour noise, in 8-bit levels.
    colour_noise: bool = True
    colour_noise_std: float = 2.0
    # Motion blur over the colour exposure (manual exposure up to about 10 ms), and
    # the depth imagers' shorter global-shutter exposure (under 6 ms in office light).
    motion_blur: bool = True
    exposure_s: float = 0.010
    depth_exposure_s: float = 0.004
    # Capture-to-host latency (reports: ~9 ms to 60-140 ms).
    latency: bool = True
    capture_latency_s: float = 0.030
    # Render and process frames in which Piglet cannot be in view. The colour filter
    # finds nothing in them, so by default they are skipped; the CNN localiser and
    # `--frames` always get every frame.
    render_every_frame: bool = False
    calibration_error: CalibrationErrorConfig = field(default_factory=_camera_calibration_error)


def _side_camera() -> CameraConfig:
    """A second D435 beside the flight's end, 1.5 m to +X, looking across it (along -X).

    Its 55 x 43 deg view spans Z -0.45 to 1.15 m and Y about 0 to 1.1 m at X = 0: the
    last 1.6 m of the flight and the interception plane, where the main camera has lost
    Piglet. Its calibration error is another draw of the paper's 1-1.5 cm, 0.4-0.9 deg.
    """
    return CameraConfig(position_m=[1.5, 0.55, 0.35], pitch_deg=0.0, yaw_deg=-90.0,
                        calibration_error=CalibrationErrorConfig(
                            translation_m=[-0.010, 0.012, 0.009],
                            rotation_deg=[-0.5, 0.6, 0.7]))


@dataclass
class RadarConfig:
    """TI IWR1443 detected-object output with the short-chirp configuration (docs/sources.md)."""

    fps: float = 30.0
    # Beside the camera; its boresight along +Z, tilted up.
    position_m: list[float] = field(default_factory=lambda: [0.08, -0.05, 0.0])
    pitch_deg: float = 25.0
    # Chirp (calc): 7 + 33 us, 60 MHz/us, 128 samples at 5 Msps, 32 loops, 3 TX.
    max_range_m: float = 11.3
    range_resolution_m: float = 0.098
    max_velocity_m_s: float = 8.1
    velocity_resolution_m_s: float = 0.51
    # Field of view of the detections [deg], half angles.
    azimuth_half_fov_deg: float = 60.0
    elevation_half_fov_deg: float = 40.0
    # Noise: range, azimuth 1-3 deg after calibration, elevation far worse.
    range_noise_m: float = 0.03
    azimuth_noise_deg: float = 1.5
    elevation_noise_deg: float = 6.0
    velocity_noise_m_s: float = 0.1
    # A weak plush reflector: SNR falls as R^-4; detections above a CFAR threshold.
    piglet_snr_at_1m_db: float = 38.0
    detection_threshold_db: float = 10.0
    max_detection_probability: float = 0.85
    # Static clutter points per frame, and mean ghost points near the sensor.
    static_clutter_points: int = 6
    ghost_points_mean: float = 1.5
    calibration_error: CalibrationErrorConfig = field(default_factory=_radar_calibration_error)


@dataclass
class PerceptionConfig:
    """Localisers and the track."""

    # colour (the paper's HSV filter), cnn (the paper's learned localiser), cnn_mask
    # (ours: a CNN marks Piglet's pixels, depth from the depth image) or none;
    # auto: colour for track predictors.
    localizer: str = "auto"
    radar: bool = True
    # A second camera beside the interception plane (scenario.side_camera), located by
    # the colour filter; off as in the paper.
    side_camera: bool = False
    # OpenCV HSV range of Piglet's pink (H in 0-180): hue 331 deg -> H 165.
    hsv_lower: list[int] = field(default_factory=lambda: [155, 80, 50])
    hsv_upper: list[int] = field(default_factory=lambda: [179, 255, 255])
    # The track starts anew after a gap this long without detections [s].
    new_track_gap_s: float = 0.5
    track_rate_hz: float = 200.0
    # The CNN localiser: its weights file (empty: the shipped models/cnn_localizer.pt),
    # the input it expects (frames are resized to it), its presence threshold, and
    # torch CPU threads for its inference.
    cnn_weights: str = ""
    cnn_input_height: int = 120
    cnn_input_width: int = 160
    cnn_presence_threshold: float = 0.5
    cnn_threads: int = 1
    # The segmenting localiser (cnn_mask, ours): its weights (empty: the shipped
    # models/cnn_mask_localizer.pt; same input as cnn) and its per-pixel threshold.
    cnn_mask_weights: str = ""
    cnn_mask_threshold: float = 0.5


@dataclass
class CollisionBehaviorConfig:
    """Franka's collision thresholds, as libfranka's `setCollisionBehavior` takes them.

    The four-array form (the same values while accelerating and at nominal speed).
    Defaults: what Franka's ROS 2 driver sets (docs/sources.md). Above a lower
    threshold the robot flags a contact; above an upper one it stops with a reflex.
    """

    # External joint torques [N m], joints 1-7.
    lower_torque_thresholds: list[float] = field(
        default_factory=lambda: [25.0, 25.0, 22.0, 20.0, 19.0, 17.0, 14.0])
    upper_torque_thresholds: list[float] = field(
        default_factory=lambda: [35.0, 35.0, 32.0, 30.0, 29.0, 27.0, 24.0])
    # External wrench at the end effector (the basket centre), in the base frame:
    # force x, y, z [N], then moment about x, y, z [N m].
    lower_force_thresholds: list[float] = field(
        default_factory=lambda: [30.0, 30.0, 30.0, 25.0, 25.0, 25.0])
    upper_force_thresholds: list[float] = field(
        default_factory=lambda: [40.0, 40.0, 40.0, 35.0, 35.0, 35.0])


@dataclass
class JudgeConfig:
    """When a throw counts as caught or missed."""

    # What a real Panda's safety layer watches: joint speeds against Franka's limits
    # and external joint torques and end-effector wrench against the collision
    # thresholds. On: a throw that violates them ends as `reflex`, not caught.
    robot_safety: bool = True
    collision_behavior: CollisionBehaviorConfig = field(
        default_factory=CollisionBehaviorConfig)

    # Caught: at rest in the basket for this long [s].
    rest_duration_s: float = 0.3
    # "At rest": speed relative to the basket below this [m/s].
    rest_speed_m_s: float = 0.15
    # The basket "reached the goal" within this in-plane distance [m].
    goal_tolerance_m: float = 0.01
    # Missed: the centre of mass came this close to the floor [m].
    floor_height_m: float = 0.15
    # Missed if undecided this long after release [s].
    timeout_s: float = 4.0


@dataclass
class SimulationConfig:
    """The plant's discrete solver."""

    # 1 ms: the Panda's control period, and SAP holds the toy at this step.
    time_step_s: float = 0.001
    # Drake's discrete contact approximation: sap, lagged, similar or tamsi.
    contact_approximation: str = "lagged"


@dataclass
class PlaybackConfig:
    """The Meshcat recording."""

    frames_per_second: float = 60.0
    # Breadcrumbs of Piglet's trace per second.
    trace_hz: float = 40.0


@dataclass
class Scenario:
    """A whole catching experiment. An empty YAML file gives the paper's set-up."""

    @classmethod
    def for_object(cls, name: str) -> "Scenario":
        """The defaults with `name` thrown, and that object's drag, colour and size."""
        scenario = cls()
        apply_object(scenario, name)
        return scenario

    seed: int = 0
    throw: ThrowConfig = field(default_factory=ThrowConfig)
    aerodynamics: AerodynamicsConfig = field(default_factory=AerodynamicsConfig)
    robot: RobotConfig = field(default_factory=RobotConfig)
    controller: ControllerConfig = field(default_factory=ControllerConfig)
    diff_ik: DiffIkConfig = field(default_factory=DiffIkConfig)
    joint_control: JointControlConfig = field(default_factory=JointControlConfig)
    predictor: PredictorConfig = field(default_factory=PredictorConfig)
    camera: CameraConfig = field(default_factory=CameraConfig)
    # Used when perception.side_camera is on.
    side_camera: CameraConfig = field(default_factory=_side_camera)
    radar: RadarConfig = field(default_factory=RadarConfig)
    perception: PerceptionConfig = field(default_factory=PerceptionConfig)
    judge: JudgeConfig = field(default_factory=JudgeConfig)
    simulation: SimulationConfig = field(default_factory=SimulationConfig)
    playback: PlaybackConfig = field(default_factory=PlaybackConfig)


# Throwing distances the 9 m cell can hold [m] (release point to interception plane).
MIN_DISTANCE_M = 1.5
MAX_DISTANCE_M = 7.0
PREDICTORS = ("oracle", "ballistic", "ekf", "cnn")
TRACK_PREDICTORS = ("ballistic", "ekf", "cnn")
LOCALIZERS = ("auto", "colour", "cnn", "cnn_mask", "none")
# Localisers that read the camera (the radar filter always runs beside them).
CAMERA_LOCALIZERS = ("colour", "cnn", "cnn_mask")
LATENCY_PRESETS = ("paper", "measured", "fixed")
CONTROLLER_APPROACHES = ("proportional", "braking")
POSTURES = ("centred", "agile")
PUBLISH_POLICIES = ("deadline", "sigma")
# The largest believed-minus-true mounting error a scenario may state [m], [deg].
MAX_CALIBRATION_OFFSET_M = 0.10
MAX_CALIBRATION_ANGLE_DEG = 10.0
CONTACT_APPROXIMATIONS = ("sap", "lagged", "similar", "tamsi")
# The longest cushioning travel [m]: from home along the mean incoming direction
# (paper (0, -0.70, -0.71)), IK with the home orientation and 0.05 rad from the joint
# limits reaches the pre-position (half the travel back toward the thrower) up to
# 0.30 m and fails at 0.35 m; forward it reaches 0.6 m.
MAX_CUSHION_DISTANCE_M = 0.6


def resolve_localizer(scenario: "Scenario") -> str:
    """perception.localizer, with "auto" resolved: colour for track predictors."""
    if scenario.perception.localizer != "auto":
        return scenario.perception.localizer
    return "colour" if scenario.predictor.name in TRACK_PREDICTORS else "none"


# The scenario keys an object sets, and the ThrownObject field each one takes.
OBJECT_DEPENDENT_KEYS = {
    "aerodynamics.drag_coefficient": "drag_coefficient",
    "aerodynamics.reference_area_m2": "reference_area_m2",
    "perception.hsv_lower": "hsv_lower",
    "perception.hsv_upper": "hsv_upper",
    "predictor.ekf.camera_surface_offset_m": "camera_surface_offset_m",
}


def _section_and_key(scenario: Scenario, dotted: str):
    *path, key = dotted.split(".")
    section = scenario
    for part in path:
        section = getattr(section, part)
    return section, key


def apply_object(scenario: Scenario, name: str, where: str = "scenario") -> None:
    """Throws `name`, with its drag, colour range and surface offset (world/objects.py)."""
    _require_choice(name, tuple(OBJECTS), where, "throw.object")
    thrown = OBJECTS[name]
    scenario.throw.object = name
    for dotted, field_name in OBJECT_DEPENDENT_KEYS.items():
        value = getattr(thrown, field_name)
        section, key = _section_and_key(scenario, dotted)
        setattr(section, key, list(value) if isinstance(value, tuple) else value)


def _object_values(s: Scenario) -> list:
    return [getattr(*_section_and_key(s, dotted)) for dotted in OBJECT_DEPENDENT_KEYS]


def _object_in(raw, where: str) -> str:
    """The throw.object a YAML mapping names, or piglet."""
    throw = raw.get("throw") if isinstance(raw, dict) else None
    name = throw.get("object", "piglet") if isinstance(throw, dict) else "piglet"
    if not isinstance(name, str):
        raise ScenarioError(f"{where}: throw.object must be a string, got {name!r}")
    return name


def load_scenario(path: str | Path | None = None, *, yaml_text: str | None = None) -> Scenario:
    """Reads a scenario from a YAML file (or text), over the built-in defaults."""
    where = "scenario" if path is None else str(path)
    if path is not None:
        if not Path(path).is_file():
            raise ScenarioError(f"{path}: no such scenario file")
        try:
            yaml_text = Path(path).read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as error:
            raise ScenarioError(f"{path}: cannot read: {_first_line(error)}") from None
    if yaml_text is None or not yaml_text.strip():
        scenario = Scenario()
    else:
        try:
            raw = yaml.safe_load(yaml_text)
        except yaml.YAMLError as error:
            detail = " ".join(str(error).split())
            raise ScenarioError(f"{where}: not valid YAML: {detail}") from None
        if raw is not None:
            check_schema(raw, Scenario, where, "")
        defaults = Scenario()
        apply_object(defaults, _object_in(raw, where), where)
        try:
            scenario = yaml_load_typed(schema=Scenario, data=yaml_text, defaults=defaults)
        except Exception as error:  # Anything check_schema did not foresee.
            raise ScenarioError(f"{where}: {_first_line(error)}") from None
    validate_scenario(scenario, where)
    return scenario


_TYPE_NAMES = {float: "a number", int: "a whole number", str: "a string", bool: "true or false"}


def check_schema(raw, schema, where: str, prefix: str) -> None:
    """Checks raw YAML data against a dataclass schema, naming the first bad key."""
    label = prefix or "the top level"
    hints = typing.get_type_hints(schema)
    if not isinstance(raw, dict):
        raise ScenarioError(f"{where}: {label} must be a mapping with keys "
                            f"{', '.join(hints)}, got {raw!r}")
    for key, value in raw.items():
        name = f"{prefix}.{key}" if prefix else str(key)
        if key not in hints:
            raise ScenarioError(f"{where}: unknown key {name!r}; {label} takes "
                                f"{', '.join(hints)}")
        check_value(value, hints[key], where, name)


def check_value(value, expected, where: str, name: str) -> None:
    origin = typing.get_origin(expected)
    arguments = typing.get_args(expected)
    if type(None) in arguments:  # X | None: null, or a value of X
        if value is not None:
            (inner,) = (a for a in arguments if a is not type(None))
            check_value(value, inner, where, name)
        return
    if dataclasses.is_dataclass(expected):
        check_schema(value, expected, where, name)
    elif origin is list:
        (item_type,) = typing.get_args(expected)
        if not isinstance(value, list):
            raise ScenarioError(f"{where}: {name} = {value!r}, expected a list")
        for i, item in enumerate(value):
            check_value(item, item_type, where, f"{name}[{i}]")
    else:
        ok = {
            float: isinstance(value, (int, float)) and not isinstance(value, bool),
            int: isinstance(value, int) and not isinstance(value, bool),
            str: isinstance(value, str),
            bool: isinstance(value, bool),
        }[expected]
        if not ok:
            hint = ""
            if expected in (float, int) and isinstance(value, str) and _is_number(value):
                # YAML 1.1 reads 1e9 (no dot, no exponent sign) as a string.
                hint = (f" (YAML reads {value} as text: write it with a dot and a signed "
                        "exponent, such as 1.0e+9)")
            raise ScenarioError(
                f"{where}: {name} = {value!r}, expected {_TYPE_NAMES[expected]}{hint}")


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def dump_scenario(scenario: Scenario) -> str:
    """The scenario as YAML, to echo it into results."""
    return yaml_dump_typed(scenario)


def _first_line(error: Exception) -> str:
    text = str(error).strip().splitlines()
    return text[0] if text else type(error).__name__


def _require(condition: bool, where: str, key: str, expected: str, value) -> None:
    if not condition:
        raise ScenarioError(f"{where}: {key} = {value!r}, expected {expected}")


def _require_choice(value, choices: tuple[str, ...], where: str, key: str) -> None:
    """Raises ScenarioError unless `value` is one of `choices`."""
    _require(value in choices, where, key, f"one of {', '.join(choices)}", value)


def validate_distance(distance_m: float, where: str, key: str) -> None:
    _require(
        math.isfinite(distance_m) and MIN_DISTANCE_M <= distance_m <= MAX_DISTANCE_M,
        where, key, f"a distance from {MIN_DISTANCE_M} to {MAX_DISTANCE_M} m "
        "(the cell is 9 m long)", distance_m)


def _validate_camera(camera: CameraConfig, name: str, where: str) -> None:
    """The image, depth range, exposure and latency of one camera."""
    _require(16 <= camera.width <= 4096 and 16 <= camera.height <= 4096, where,
             f"{name}.width/height", "16 to 4096 pixels", [camera.width, camera.height])
    _require(0 < camera.min_depth_m < camera.max_depth_m, where, f"{name}.max_depth_m",
             f"greater than {name}.min_depth_m > 0", camera.max_depth_m)
    _require(camera.exposure_s >= 0 and camera.depth_exposure_s >= 0
             and camera.capture_latency_s >= 0, where,
             f"{name}.exposure_s/depth_exposure_s/capture_latency_s", "numbers >= 0",
             [camera.exposure_s, camera.depth_exposure_s, camera.capture_latency_s])
    frame_s = 1.0 / camera.fps
    _require(camera.exposure_s < frame_s and camera.depth_exposure_s < frame_s, where,
             f"{name}.exposure_s/depth_exposure_s",
             f"exposures shorter than the frame period 1/{name}.fps = {frame_s:.4g} s",
             [camera.exposure_s, camera.depth_exposure_s])
    _require(math.isfinite(camera.yaw_deg) and math.isfinite(camera.pitch_deg), where,
             f"{name}.pitch_deg/yaw_deg", "finite angles", [camera.pitch_deg, camera.yaw_deg])


def _validate_collision_behavior(c: CollisionBehaviorConfig, where: str) -> None:
    """Seven joint torques and six wrench components, finite, positive, lower <= upper."""
    key = "judge.collision_behavior"
    for kind, count in (("torque", 7), ("force", 6)):
        lower = getattr(c, f"lower_{kind}_thresholds")
        upper = getattr(c, f"upper_{kind}_thresholds")
        for bound, values in (("lower", lower), ("upper", upper)):
            _require(len(values) == count and all(math.isfinite(v) and v > 0 for v in values),
                     where, f"{key}.{bound}_{kind}_thresholds",
                     f"{count} finite positive numbers", values)
        _require(all(lo <= up for lo, up in zip(lower, upper)), where,
                 f"{key}.upper_{kind}_thresholds",
                 f"each at least its lower_{kind}_thresholds value {lower}", upper)


def _validate_basket_mount(mount: BasketMountConfig, where: str) -> None:
    key = "robot.basket_mount"
    _require_choice(mount.kind, BASKET_MOUNTS, where, f"{key}.kind")
    _require_choice(mount.pad, BASKET_PADS, where, f"{key}.pad")
    for name in ("stiffness_n_per_m", "lateral_stiffness_n_per_m"):
        value = getattr(mount, name)
        _require(math.isfinite(value) and value > 0, where, f"{key}.{name}", "a positive number",
                 value)
    for name in ("damping_n_s_per_m", "rebound_damping_n_s_per_m", "lateral_damping_n_s_per_m"):
        value = getattr(mount, name)
        _require(math.isfinite(value) and value >= 0, where, f"{key}.{name}", "a number >= 0",
                 value)
    _require(mount.rebound_damping_n_s_per_m >= mount.damping_n_s_per_m, where,
             f"{key}.rebound_damping_n_s_per_m",
             f"at least {key}.damping_n_s_per_m ({mount.damping_n_s_per_m})",
             mount.rebound_damping_n_s_per_m)
    moving_kg, least_n = sprung_moving_mass_kg(mount.pad), min_mount_preload_n(mount.pad)
    _require(mount.kind != "sprung" or (math.isfinite(mount.preload_n)
                                        and mount.preload_n >= least_n), where,
             f"{key}.preload_n", f"at least {least_n:.2f} N (the "
             f"{moving_kg:.3g} kg cup and carriage's weight plus Franka's 13 m/s^2, so "
             "that they stay at the stop while the arm moves)", mount.preload_n)


def validate_scenario(s: Scenario, where: str = "scenario") -> None:
    """Checks ranges the YAML types cannot express; raises ScenarioError."""
    _require(s.seed >= 0, where, "seed", "a non-negative integer", s.seed)
    _require(len(s.throw.distances_m) > 0, where, "throw.distances_m",
             "at least one distance", s.throw.distances_m)
    for d in s.throw.distances_m:
        validate_distance(d, where, "throw.distances_m")
    positive = {
        "aerodynamics.air_density_kg_m3": s.aerodynamics.air_density_kg_m3,
        "aerodynamics.reference_area_m2": s.aerodynamics.reference_area_m2,
        "controller.rate_hz": s.controller.rate_hz,
        "controller.gain_per_s": s.controller.gain_per_s,
        "controller.braking_deceleration_m_s2": s.controller.braking_deceleration_m_s2,
        "controller.braking_gain_per_s": s.controller.braking_gain_per_s,
        "controller.max_speed_m_s": s.controller.max_speed_m_s,
        "controller.max_acceleration_m_s2": s.controller.max_acceleration_m_s2,
        "controller.max_angular_speed_rad_s": s.controller.max_angular_speed_rad_s,
        "joint_control.natural_frequency_rad_s": s.joint_control.natural_frequency_rad_s,
        "predictor.rate_hz": s.predictor.rate_hz,
        "judge.rest_duration_s": s.judge.rest_duration_s,
        "judge.timeout_s": s.judge.timeout_s,
        "simulation.time_step_s": s.simulation.time_step_s,
        "playback.frames_per_second": s.playback.frames_per_second,
        "playback.trace_hz": s.playback.trace_hz,
    }
    for key, value in positive.items():
        _require(math.isfinite(value) and value > 0, where, key, "a positive number", value)
    non_negative = {
        "aerodynamics.drag_coefficient": s.aerodynamics.drag_coefficient,
        "predictor.latency.fixed_s": s.predictor.latency.fixed_s,
        "throw.release_y_std_m": s.throw.release_y_std_m,
        "throw.release_x_std_m": s.throw.release_x_std_m,
        "throw.aim_x_std_m": s.throw.aim_x_std_m,
        "throw.aim_y_std_m": s.throw.aim_y_std_m,
        "throw.spin_median_rad_s": s.throw.spin_median_rad_s,
        "throw.spin_log_std": s.throw.spin_log_std,
    }
    _require(0 < s.diff_ik.velocity_limit_fraction <= 1, where,
             "diff_ik.velocity_limit_fraction", "a fraction in (0, 1]",
             s.diff_ik.velocity_limit_fraction)
    for key, value in non_negative.items():
        _require(math.isfinite(value) and value >= 0, where, key, "a number >= 0", value)
    _require_choice(s.controller.approach, CONTROLLER_APPROACHES, where, "controller.approach")
    _require(s.controller.braking_deceleration_m_s2 <= s.controller.max_acceleration_m_s2,
             where, "controller.braking_deceleration_m_s2",
             f"at most controller.max_acceleration_m_s2 ({s.controller.max_acceleration_m_s2})",
             s.controller.braking_deceleration_m_s2)
    cushion = s.controller.cushion
    _require(math.isfinite(cushion.distance_m) and 0 < cushion.distance_m
             <= MAX_CUSHION_DISTANCE_M, where, "controller.cushion.distance_m",
             f"a travel in (0, {MAX_CUSHION_DISTANCE_M}] m (the arm reaches half of it back "
             "toward the thrower from home)", cushion.distance_m)
    _require(math.isfinite(cushion.acceleration_m_s2) and 0 < cushion.acceleration_m_s2
             <= s.controller.max_acceleration_m_s2, where,
             "controller.cushion.acceleration_m_s2",
             f"a positive number at most controller.max_acceleration_m_s2 "
             f"({s.controller.max_acceleration_m_s2})", cushion.acceleration_m_s2)
    _require(s.controller.max_speed_m_s <= 1.7, where, "controller.max_speed_m_s",
             "at most Franka's Cartesian limit of 1.7 m/s", s.controller.max_speed_m_s)
    _require(s.simulation.time_step_s <= 0.002, where, "simulation.time_step_s",
             "at most 0.002 s (contact with the basket needs a short step)",
             s.simulation.time_step_s)
    _require(len(s.predictor.bias_xy_m) == 2, where, "predictor.bias_xy_m",
             "two numbers [X, Y]", s.predictor.bias_xy_m)
    _require(len(s.controller.workspace_half_extent_m) == 2
             and min(s.controller.workspace_half_extent_m) > 0, where,
             "controller.workspace_half_extent_m", "two positive numbers [X, Y]",
             s.controller.workspace_half_extent_m)
    _require(len(s.robot.home_xy_m) == 2, where, "robot.home_xy_m", "two numbers [X, Y]",
             s.robot.home_xy_m)
    _require_choice(s.robot.posture, POSTURES, where, "robot.posture")
    _validate_basket_mount(s.robot.basket_mount, where)
    _require(0.0 <= s.robot.basket_tilt_deg <= 80.0, where, "robot.basket_tilt_deg",
             "0 to 80 degrees from vertical", s.robot.basket_tilt_deg)
    _require_choice(s.predictor.name, PREDICTORS, where, "predictor.name")
    _require_choice(s.predictor.latency.preset, LATENCY_PRESETS, where, "predictor.latency.preset")
    latency = s.predictor.latency
    for low, high in (("paper_min_s", "paper_max_s"), ("measured_min_s", "measured_max_s")):
        bounds = [getattr(latency, low), getattr(latency, high)]
        _require(all(math.isfinite(v) for v in bounds) and 0 <= bounds[0] <= bounds[1],
                 where, f"predictor.latency.{low}/{high}", f"0 <= {low} <= {high}", bounds)
    ekf = s.predictor.ekf
    for key in ("process_acceleration_psd", "drag_prior_relative_std", "drag_random_walk",
                "radar_covariance_scale", "initial_velocity_std_m_s", "deadline_margin_s",
                "camera_surface_offset_m", "camera_centre_spread_m"):
        value = getattr(ekf, key)
        _require(math.isfinite(value) and value >= 0, where, f"predictor.ekf.{key}",
                 "a number >= 0", value)
    for key in ("gate_chi2", "radial_velocity_gate_chi2", "publish_intercept_std_m",
                "arrival_tolerance_m", "deadline_max_std_m"):
        value = getattr(ekf, key)
        _require(math.isfinite(value) and value > 0, where, f"predictor.ekf.{key}",
                 "a positive number", value)
    _require(ekf.drag_per_m is None or (math.isfinite(ekf.drag_per_m) and ekf.drag_per_m > 0),
             where, "predictor.ekf.drag_per_m",
             "a positive drag constant k = rho Cd A / (2 m) [1/m], or null for the object's",
             ekf.drag_per_m)
    _require_choice(ekf.publish_policy, PUBLISH_POLICIES, where, "predictor.ekf.publish_policy")
    _require(0 <= ekf.radar_after_camera_updates <= 1000, where,
             "predictor.ekf.radar_after_camera_updates", "a count from 0 to 1000",
             ekf.radar_after_camera_updates)
    _require(ekf.restart_after_rejections >= 2, where, "predictor.ekf.restart_after_rejections",
             "at least 2", ekf.restart_after_rejections)
    _require(ekf.restart_window >= 4, where, "predictor.ekf.restart_window", "at least 4",
             ekf.restart_window)
    _require(s.predictor.min_points >= 2, where, "predictor.min_points", "at least 2",
             s.predictor.min_points)
    _require_choice(s.perception.localizer, LOCALIZERS, where, "perception.localizer")
    _require(8 <= s.perception.cnn_input_height <= 4096 and 8 <= s.perception.cnn_input_width
             <= 4096, where, "perception.cnn_input_height/width", "8 to 4096 pixels",
             [s.perception.cnn_input_height, s.perception.cnn_input_width])
    for key in ("cnn_presence_threshold", "cnn_mask_threshold"):
        value = getattr(s.perception, key)
        _require(0.0 < value < 1.0, where, f"perception.{key}", "a probability in (0, 1)",
                 value)
    _require(3 <= s.predictor.cnn_window <= 200, where, "predictor.cnn_window",
             "3 to 200 track points (its convolution is 3 wide)", s.predictor.cnn_window)
    for key, threads in (("perception.cnn_threads", s.perception.cnn_threads),
                         ("predictor.cnn_threads", s.predictor.cnn_threads)):
        _require(1 <= threads <= 256, where, key, "1 to 256 threads", threads)
    for name, sensor in (("camera", s.camera), ("side_camera", s.side_camera),
                         ("radar", s.radar)):
        _require(math.isfinite(sensor.fps) and 0 < sensor.fps <= 1000, where, f"{name}.fps",
                 "a frame rate in (0, 1000] Hz", sensor.fps)
        _require(len(sensor.position_m) == 3, where, f"{name}.position_m",
                 "three numbers [X, Y, Z]", sensor.position_m)
        for key, limit in (("translation_m", MAX_CALIBRATION_OFFSET_M),
                           ("rotation_deg", MAX_CALIBRATION_ANGLE_DEG)):
            value = getattr(sensor.calibration_error, key)
            _require(len(value) == 3 and all(math.isfinite(v) and abs(v) <= limit
                                             for v in value),
                     where, f"{name}.calibration_error.{key}",
                     f"three numbers of at most {limit:g} each (a sensor further from where "
                     "it is believed to be is mis-mounted, not mis-calibrated)", value)
    for name, camera in (("camera", s.camera), ("side_camera", s.side_camera)):
        _validate_camera(camera, name, where)
    _require(len(s.perception.hsv_lower) == 3 and len(s.perception.hsv_upper) == 3, where,
             "perception.hsv_lower/hsv_upper", "three integers each (H 0-179, S, V 0-255)",
             [s.perception.hsv_lower, s.perception.hsv_upper])
    _require_choice(s.simulation.contact_approximation, CONTACT_APPROXIMATIONS, where,
                    "simulation.contact_approximation")
    _validate_collision_behavior(s.judge.collision_behavior, where)
    _require_choice(s.throw.object, tuple(OBJECTS), where, "throw.object")
    if s.throw.object != "piglet" and _object_values(s) == _object_values(Scenario()):
        raise ScenarioError(
            f"{where}: throw.object is {s.throw.object!r} but {', '.join(OBJECT_DEPENDENT_KEYS)} "
            "are still Piglet's; build it with Scenario.for_object or apply_object")
    _require(s.throw.aim_truncation_sigma > 0, where, "throw.aim_truncation_sigma",
             "a positive number", s.throw.aim_truncation_sigma)
    _require(len(s.throw.flight_times) > 0, where, "throw.flight_times",
             "at least one row", s.throw.flight_times)
    for row in s.throw.flight_times:
        _require(0 < row.min_s <= row.median_s <= row.max_s, where, "throw.flight_times",
                 "0 < min_s <= median_s <= max_s", dataclasses.asdict(row))
