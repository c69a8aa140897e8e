"""The predictor's section (`predictor`): which one, how late, the EKF's filter."""

# No `from __future__ import annotations`: yaml_load_typed reads the field types.
import math
from dataclasses import dataclass, field

from drake_catch.scenario.errors import (
    require,
    require_choice,
    require_non_negative,
    require_positive,
)

LATENCY_PRESETS = ("paper", "measured", "fixed")
PUBLISH_POLICIES = ("deadline", "sigma")
DEADLINE_REACHES = ("cartesian", "joints")
# The two readings of the paper's ballistic fit (prediction/ballistic.py).
BALLISTIC_CURVES = ("time", "depth")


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

    def validate(self, where: str, key: str = "predictor.latency") -> None:
        """A known preset and 0 <= min <= max for each range."""
        require_choice(self.preset, LATENCY_PRESETS, where, f"{key}.preset")
        require_non_negative({f"{key}.fixed_s": self.fixed_s}, where)
        for low, high in (("paper_min_s", "paper_max_s"), ("measured_min_s", "measured_max_s")):
            bounds = [getattr(self, low), getattr(self, high)]
            require(all(math.isfinite(v) for v in bounds) and 0 <= bounds[0] <= bounds[1],
                    where, f"{key}.{low}/{high}", f"0 <= {low} <= {high}", bounds)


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
    # Slack kept for the arm under the deadline rule [s].
    deadline_margin_s: float = 0.1
    # Never send the arm after an estimate less certain than this (1 sigma) [m].
    deadline_max_std_m: float = 0.2
    # How close to the point counts as arrived [m] (half the basket's 7.5 cm opening).
    arrival_tolerance_m: float = 0.0375
    # The arm the deadline rule times: "cartesian", Franka's Cartesian limits (1.7 m/s,
    # 13 m/s^2), or "joints", those capped along each move's direction at what the
    # joints' speed and acceleration limits allow from home (control/reach.py: 0.77 m/s,
    # 5.3 m/s^2 along X in the centred posture).
    deadline_reach: str = "cartesian"
    # A prior over where the lab's throws cross the plane, measured from its throws
    # through the sensors (`drake-catch identify-flight --crossing-prior`): the mean
    # (X, Y) and the 1-sigma per axis [m]; null: none. Each predicted crossing is combined
    # with it (the product of the two Gaussians), so that an early, uncertain estimate
    # moves the arm part of the way and a sharp one all of it.
    crossing_prior_mean_xy_m: list[float] | None = None
    crossing_prior_std_xy_m: list[float] | None = None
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
    # The camera's calibration bias, carried as a consider parameter (Schmidt-Kalman,
    # ours): the believed pose off the true one by a rigid error with this 1-sigma per
    # axis, rotation about the camera [deg] and translation [m], the same in every frame
    # of a throw. It is not estimated (a shifted flight looks like any other), but its
    # uncertainty and its correlation across frames go into the state's covariance, so
    # the sigma the filter publishes holds it. 0 and 0: each detection's error is
    # independent. The calibration errors of docs/sources.md: 1-1.5 cm, 0.4-0.9 deg.
    camera_bias_rotation_std_deg: float = 0.0
    camera_bias_translation_std_m: float = 0.0
    # Fuse the radar's Doppler reading, gated at chi-square 1 dof, 99.9 %.
    use_radial_velocity: bool = True
    radial_velocity_gate_chi2: float = 10.83

    def validate(self, where: str, key: str = "predictor.ekf") -> None:
        """Noise and offsets >= 0, gates and thresholds > 0, a known publish policy."""
        require_non_negative({f"{key}.{name}": getattr(self, name) for name in (
            "process_acceleration_psd", "drag_prior_relative_std", "drag_random_walk",
            "radar_covariance_scale", "initial_velocity_std_m_s", "deadline_margin_s",
            "camera_surface_offset_m", "camera_centre_spread_m",
            "camera_bias_rotation_std_deg", "camera_bias_translation_std_m")}, where)
        require_positive({f"{key}.{name}": getattr(self, name) for name in (
            "gate_chi2", "radial_velocity_gate_chi2", "publish_intercept_std_m",
            "arrival_tolerance_m", "deadline_max_std_m")}, where)
        require(self.drag_per_m is None or (math.isfinite(self.drag_per_m)
                                            and self.drag_per_m > 0),
                where, f"{key}.drag_per_m",
                "a positive drag constant k = rho Cd A / (2 m) [1/m], or null for the "
                "object's", self.drag_per_m)
        require_choice(self.publish_policy, PUBLISH_POLICIES, where, f"{key}.publish_policy")
        require_choice(self.deadline_reach, DEADLINE_REACHES, where, f"{key}.deadline_reach")
        mean, std = self.crossing_prior_mean_xy_m, self.crossing_prior_std_xy_m
        require((mean is None) == (std is None), where, f"{key}.crossing_prior_std_xy_m",
                f"given with {key}.crossing_prior_mean_xy_m, or neither", std)
        if mean is not None:
            require(len(mean) == 2 and all(math.isfinite(v) for v in mean), where,
                    f"{key}.crossing_prior_mean_xy_m", "a finite [X, Y] [m]", mean)
            require(len(std) == 2 and all(math.isfinite(v) and v > 0 for v in std), where,
                    f"{key}.crossing_prior_std_xy_m", "a positive finite [X, Y] [m]", std)
        require(0 <= self.radar_after_camera_updates <= 1000, where,
                f"{key}.radar_after_camera_updates", "a count from 0 to 1000",
                self.radar_after_camera_updates)
        require(self.restart_after_rejections >= 2, where, f"{key}.restart_after_rejections",
                "at least 2", self.restart_after_rejections)
        require(self.restart_window >= 4, where, f"{key}.restart_window", "at least 4",
                self.restart_window)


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
    # The ballistic fit's reading of the paper: time (X, Z linear and Y a parabola under
    # known gravity, against time) or depth (Y quadratic and X linear in the depth Z).
    ballistic_curve: str = "time"
    # A systematic error added to every published point (X, Y) [m], e.g. to study a
    # calibration error, or to miss on purpose.
    bias_xy_m: list[float] = field(default_factory=lambda: [0.0, 0.0])
    # The CNN predictor's weights file; empty: the shipped models/cnn_predictor.pt.
    cnn_weights: str = ""
    # Track points the CNN predictor sees (the paper's 10; its weights must match).
    cnn_window: int = 10
    # torch CPU threads for the CNN predictor's inference.
    cnn_threads: int = 1

    def validate(self, where: str, key: str = "predictor", names: tuple[str, ...] = ()) -> None:
        """A registered name (`names`), a positive rate, and usable latency, EKF and CNN."""
        require_positive({f"{key}.rate_hz": self.rate_hz}, where)
        require(len(self.bias_xy_m) == 2, where, f"{key}.bias_xy_m", "two numbers [X, Y]",
                self.bias_xy_m)
        require_choice(self.name, names, where, f"{key}.name")
        require_choice(self.ballistic_curve, BALLISTIC_CURVES, where, f"{key}.ballistic_curve")
        self.latency.validate(where, f"{key}.latency")
        self.ekf.validate(where, f"{key}.ekf")
        require(self.min_points >= 2, where, f"{key}.min_points", "at least 2",
                self.min_points)
        require(3 <= self.cnn_window <= 200, where, f"{key}.cnn_window",
                "3 to 200 track points (its convolution is 3 wide)", self.cnn_window)
        require(1 <= self.cnn_threads <= 256, where, f"{key}.cnn_threads", "1 to 256 threads",
                self.cnn_threads)
