"""The station and the catcher in lockstep over LCM, in one process or two, measured.

Every control period (1 ms) the station publishes the sensor frames that became due and
then the robot's status; the catcher, clocked by the status as it would be by a real
driver, takes them as its inputs, advances one period, sends its command (the guard's
publish event) and answers with its estimate. The station waits for the answer before
it advances: simulated time never races ahead of the catcher however slow either side
is, and a seeded throw is reproducible. Each tick's round trip (status out, answer in)
is measured in wall-clock time: a round trip over one period is a tick a real 1 kHz
driver would have found late.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from drake import (
    lcmt_header,
    lcmt_image_array,
    lcmt_panda_command,
    lcmt_panda_status,
    lcmt_point_cloud,
    lcmt_scope,
)
from pydrake.common.value import AbstractValue
from pydrake.lcm import DrakeLcmInterface
from pydrake.systems.analysis import SimulatorStatus

from drake_catch.contracts import InterceptEstimate, NoEstimate, Track
from drake_catch.franka_limits import CONTROL_PERIOD_S
from drake_catch.hardware.messages import (
    radar_frame_from_message,
    radar_frame_message,
    rebase_utime,
)
from drake_catch.hardware.panda_guard import PANDA_COMMAND_CHANNEL, PANDA_STATUS_CHANNEL
from drake_catch.lcm_cell.catcher import Catcher
from drake_catch.lcm_cell.protocol import (
    INTERCEPT_CHANNEL,
    STREAM_CHANNELS,
    THROW_CHANNEL,
    frame_from_message,
    frame_message,
    intercept_from_message,
    intercept_message,
    is_new_frame,
    throw_message,
)
from drake_catch.lcm_cell.station import Station
from drake_catch.results import ThrowOutcome
from drake_catch.world.thrower import Throw

READY_CHANNEL = "DRAKE_CATCH_READY"
_READY_EVERY_S = 0.5


class LinkError(RuntimeError):
    """The other end went silent, or answered what it should not have."""


def tick_index(utime: int, period_s: float = CONTROL_PERIOD_S) -> int:
    """The control tick a status stamped `utime` belongs to."""
    return int(round(utime / 1e6 / period_s))


def _encode_stream(stream: str, frame):
    return (radar_frame_message(frame) if stream == "radar" else frame_message(frame)).encode()


def _decode_stream(stream: str, data: bytes, utime_origin: int = 0):
    """A stream's frame, its time counted from `utime_origin` (microseconds)."""
    message = (lcmt_point_cloud if stream == "radar" else lcmt_image_array).decode(data)
    rebase_utime(message, utime_origin)
    return (radar_frame_from_message if stream == "radar" else frame_from_message)(message)


def _ms_stats(values_s, empty_s: float = math.nan) -> dict:
    """Median, 99th percentile and maximum of durations, in milliseconds."""
    array = np.array(values_s) if len(values_s) else np.full(1, empty_s)
    return {"median": float(1e3 * np.median(array)),
            "p99": float(1e3 * np.percentile(array, 99)), "max": float(1e3 * np.max(array))}


@dataclass
class LinkTiming:
    """One throw's link, measured at the station: ticks, their round trips, the frames."""

    ticks: int = 0
    round_trip_s: list[float] = field(default_factory=list)
    frames_sent: int = 0
    frame_bytes: int = 0
    commands_received: int = 0
    ticks_without_command: int = 0  # no command for the tick's status: the arm held

    def summary(self, period_s: float = CONTROL_PERIOD_S) -> dict:
        trips = np.array(self.round_trip_s) if self.round_trip_s else np.zeros(1)
        return {"ticks": self.ticks,
                "late_ticks": int(np.sum(trips > period_s)),
                "missed_ticks": self.ticks_without_command,
                "commands_received": self.commands_received,
                "round_trip_ms": _ms_stats(self.round_trip_s, empty_s=0.0),
                "frames_sent": self.frames_sent,
                "frame_megabytes": self.frame_bytes / 1e6}


@dataclass
class StationThrow:
    """What the station knows of one throw: the judge's outcome, the last estimate, the link."""

    outcome: ThrowOutcome
    final_estimate: InterceptEstimate | NoEstimate
    link: LinkTiming


class StationLink:
    """Runs throws on the station, in lockstep with a catcher somewhere on the LCM."""

    def __init__(self, station: Station, lcm: DrakeLcmInterface,
                 answer_timeout_s: float = 120.0, period_s: float = CONTROL_PERIOD_S,
                 catcher_alive: Callable[[], bool] | None = None):
        """`catcher_alive`, if given, says whether the catcher's process still runs."""
        self._station = station
        self._alive = catcher_alive
        self._lcm = lcm
        self._timeout_s = answer_timeout_s
        self._period_s = period_s
        self._answers: dict[int, lcmt_scope] = {}
        self._command = lcmt_panda_command()
        self._commands = 0
        self._ready = False
        lcm.Subscribe(INTERCEPT_CHANNEL, self._on_answer)
        lcm.Subscribe(PANDA_COMMAND_CHANNEL, self._on_command)
        lcm.Subscribe(READY_CHANNEL, self._on_ready)

    @property
    def station(self) -> Station:
        return self._station

    def _on_answer(self, data: bytes) -> None:
        message = lcmt_scope.decode(data)
        self._answers[message.utime] = message

    def _on_command(self, data: bytes) -> None:
        self._command = lcmt_panda_command.decode(data)
        self._commands += 1

    def _on_ready(self, data: bytes) -> None:
        self._ready = True

    def _wait(self, done: Callable[[], bool], what: str) -> None:
        deadline = time.monotonic() + self._timeout_s
        while not done():
            self._lcm.HandleSubscriptions(1)
            if self._alive is not None and not self._alive():
                raise LinkError(f"the catcher's process ended while the station waited for"
                                f" {what}")
            if time.monotonic() > deadline:
                raise LinkError(f"no {what} from the catcher within {self._timeout_s:g} s")

    def wait_for_catcher(self) -> None:
        """Until a catcher says it is ready (it repeats that while idle)."""
        self._wait(lambda: self._ready, f"'ready' on {READY_CHANNEL}")

    def run(self, throw: Throw) -> StationThrow:
        """One throw, tick by tick, until the judge decides or its timeout."""
        station = self._station
        station.reset(throw)
        simulator = station.simulator()
        context = simulator.get_mutable_context()
        diagram = station.diagram
        predictor = station.scenario.predictor.name
        self._command, self._answers, self._commands = lcmt_panda_command(), {}, 0
        diagram.GetInputPort("panda_command").FixValue(context, AbstractValue.Make(self._command))
        diagram.GetInputPort("intercept").FixValue(context, AbstractValue.Make(NoEstimate()))
        simulator.Initialize()
        self._lcm.Publish(THROW_CHANNEL, throw_message("start", throw.seed).encode())
        timing = LinkTiming()
        sent = {}
        estimate = NoEstimate()
        end_s = station.scenario.judge.timeout_s + 0.01
        k = 0
        while k * self._period_s <= end_s:
            now_s = k * self._period_s
            if k > 0 and simulator.AdvanceTo(now_s).reason() == (
                    SimulatorStatus.ReturnReason.kReachedTerminationCondition):
                break
            for stream in station.streams:
                frame = diagram.GetOutputPort(stream).Eval(context)
                if is_new_frame(frame, sent.get(stream)):
                    data = _encode_stream(stream, frame)
                    self._lcm.Publish(STREAM_CHANNELS[stream], data)
                    sent[stream] = frame
                    timing.frames_sent += 1
                    timing.frame_bytes += len(data)
            status = diagram.GetOutputPort("panda_status").Eval(context)
            commands_before = self._commands
            started = time.perf_counter()
            self._lcm.Publish(PANDA_STATUS_CHANNEL, status.encode())
            timing.ticks += 1
            self._wait(lambda utime=status.utime: utime in self._answers,
                       f"answer to the status of t = {now_s:.3f} s on {INTERCEPT_CHANNEL}")
            timing.round_trip_s.append(time.perf_counter() - started)
            estimate = intercept_from_message(self._answers.pop(status.utime), predictor)
            # The driver follows only a command sent for this status (the guard's publish
            # event stamps it with the end of the tick); without one it holds the arm.
            command = self._command if self._commands > commands_before else None
            timing.ticks_without_command += command is None
            diagram.GetInputPort("panda_command").FixValue(
                context, AbstractValue.Make(command or lcmt_panda_command()))
            diagram.GetInputPort("intercept").FixValue(context, AbstractValue.Make(estimate))
            k += 1
        self._lcm.Publish(THROW_CHANNEL, throw_message("end", throw.seed).encode())
        timing.commands_received = self._commands
        judge = station.judge
        return StationThrow(outcome=judge.outcome(judge.GetMyContextFromRoot(context)),
                            final_estimate=estimate, link=timing)

    def stop_catcher(self) -> None:
        self._lcm.Publish(THROW_CHANNEL, throw_message("stop").encode())


@dataclass
class CatcherTiming:
    """One throw at the catcher: each tick's compute and the frames' path to a command."""

    seed: int
    tick_s: list[float] = field(default_factory=list)  # wall clock, status in to answer out
    tick_cpu_s: list[float] = field(default_factory=list)  # this thread's CPU time of it
    frame_tick_s: list[float] = field(default_factory=list)  # ticks that took a new frame
    decode_s: list[float] = field(default_factory=list)
    # Per estimate: simulated time from the newest camera capture it used to the first
    # command it can shape (the scenario's latency model plus the ticks).
    capture_to_command_s: list[float] = field(default_factory=list)

    def summary(self, period_s: float = CONTROL_PERIOD_S) -> dict:
        ms = _ms_stats
        return {"seed": self.seed, "ticks": len(self.tick_s),
                "ticks_over_period": int(np.sum(np.array(self.tick_s) > period_s)),
                "cpu_ticks_over_period": int(np.sum(np.array(self.tick_cpu_s) > period_s)),
                "tick_ms": ms(self.tick_s), "tick_cpu_ms": ms(self.tick_cpu_s),
                "frame_tick_ms": ms(self.frame_tick_s),
                "decode_ms": ms(self.decode_s),
                "capture_to_command_ms": ms(self.capture_to_command_s),
                "capture_to_command_s": list(self.capture_to_command_s),
                "estimates": len(self.capture_to_command_s)}


class CatcherLink:
    """Serves the catcher on an LCM, clocked by the robot's status.

    In lockstep (a simulated station) every status is one tick and each throw is framed
    by the station's messages. In real time (a real driver, `serve_realtime`) only the
    newest status counts: the catcher advances to its time, running the ticks between,
    and when no status comes it advances by the wall clock, so the guard finds the
    status stale and stops the arm, as it does when the catcher falls behind the robot.
    """

    def __init__(self, catcher: Catcher, lcm: DrakeLcmInterface,
                 period_s: float = CONTROL_PERIOD_S):
        self._catcher = catcher
        self._lcm = lcm
        self._period_s = period_s
        self._timing: CatcherTiming | None = None
        self._new_frame = False
        self._last_estimate_time_s = math.nan
        self._realtime = False
        self._newest_status: lcmt_panda_status | None = None
        # In real time: the first status's utime, the catcher's t = 0 (every stream is
        # stamped in the driver's clock, microseconds).
        self._utime_origin: int | None = None
        self.stopped = False
        self.throws: list[dict] = []
        self._on_throw_done: Callable[[dict], None] | None = None
        lcm.Subscribe(THROW_CHANNEL, self._on_throw)
        lcm.Subscribe(PANDA_STATUS_CHANNEL, self._on_status)
        for stream in catcher.streams:
            lcm.Subscribe(STREAM_CHANNELS[stream],
                          lambda data, stream=stream: self._on_frame(stream, data))

    def serve(self, throws: int | None = None, idle_timeout_s: float | None = None,
              on_throw: Callable[[dict], None] | None = None) -> None:
        """Lockstep: handles messages until told to stop, `throws` are done, or idle too long.

        `on_throw` is called with each finished throw's timing summary.
        """
        self._on_throw_done = on_throw
        last_message = time.monotonic()
        last_ready = -math.inf
        while not self.stopped and (throws is None or len(self.throws) < throws):
            if self._timing is None and time.monotonic() - last_ready > _READY_EVERY_S:
                self._lcm.Publish(READY_CHANNEL, throw_message("start").encode())
                last_ready = time.monotonic()
            if self._lcm.HandleSubscriptions(100) > 0:
                last_message = time.monotonic()
            elif idle_timeout_s is not None and time.monotonic() - last_message > idle_timeout_s:
                raise LinkError(f"no message from a station for {idle_timeout_s:g} s")

    def serve_realtime(self, seed: int, duration_s: float, clock=time.monotonic) -> dict:
        """Real time: from the first status on, for `duration_s` of the robot's time.

        The catcher's time is the status's utime from the first one, and the sensor
        streams must be stamped in the same clock (frames before the first status are
        dropped); a stale status (none new for a period of wall time) advances it by the
        wall clock instead.
        """
        self._realtime = True
        self._catcher.reset(seed)
        self._timing = CatcherTiming(seed=seed)
        simulator = self._catcher.simulator()
        context = simulator.get_mutable_context()
        self._utime_origin = last_wall = None
        last_time_s = 0.0
        while simulator.get_context().get_time() < duration_s and not self.stopped:
            self._newest_status = None
            self._lcm.HandleSubscriptions(1)
            status, now = self._newest_status, clock()
            if status is not None:
                last_time_s = (status.utime - self._utime_origin) / 1e6
                last_wall = now
                self._catcher.diagram.GetInputPort("panda_status").FixValue(
                    context, AbstractValue.Make(status))
                target_s = last_time_s
            elif last_wall is not None and now - last_wall > self._period_s:
                target_s = last_time_s + (now - last_wall)  # no status: the wall clock
            else:
                continue
            started_cpu = time.thread_time()
            k = int(math.floor(target_s / self._period_s + 1e-9))
            if (k + 1) * self._period_s > simulator.get_context().get_time():
                simulator.AdvanceTo((k + 1) * self._period_s)
            self._timing.tick_cpu_s.append(time.thread_time() - started_cpu)
        self._realtime, self._utime_origin = False, None
        summary = self._timing.summary(self._period_s)
        self._timing = None
        return summary

    def _on_throw(self, data: bytes) -> None:
        message = lcmt_header.decode(data)
        if message.frame_name == "start":
            self._catcher.reset(message.seq)
            self._timing = CatcherTiming(seed=message.seq)
            self._last_estimate_time_s = math.nan
        elif message.frame_name == "end" and self._timing is not None:
            self.throws.append(self._timing.summary(self._period_s))
            self._timing = None
            if self._on_throw_done is not None:
                self._on_throw_done(self.throws[-1])
        elif message.frame_name == "stop":
            self.stopped = True

    def _on_frame(self, stream: str, data: bytes) -> None:
        if self._timing is None or (self._realtime and self._utime_origin is None):
            return  # between throws, or before a real robot's first status
        started = time.perf_counter()
        frame = _decode_stream(stream, data, self._utime_origin or 0)
        context = self._catcher.simulator().get_mutable_context()
        self._catcher.diagram.GetInputPort(stream).FixValue(context, AbstractValue.Make(frame))
        self._timing.decode_s.append(time.perf_counter() - started)
        self._new_frame = True

    def _on_status(self, data: bytes) -> None:
        if self._realtime:
            self._newest_status = lcmt_panda_status.decode(data)
            if self._utime_origin is None:
                self._utime_origin = self._newest_status.utime
            return
        if self._timing is None:
            return
        started, started_cpu = time.perf_counter(), time.thread_time()
        status = lcmt_panda_status.decode(data)
        catcher = self._catcher
        simulator = catcher.simulator()
        context = simulator.get_mutable_context()
        catcher.diagram.GetInputPort("panda_status").FixValue(context, AbstractValue.Make(status))
        # The estimate as the judge would read it now, before this tick's updates.
        estimate = catcher.diagram.GetOutputPort("intercept").Eval(context)
        k = tick_index(status.utime, self._period_s)
        simulator.AdvanceTo((k + 1) * self._period_s)
        self._lcm.Publish(INTERCEPT_CHANNEL, intercept_message(status.utime, estimate).encode())
        elapsed = time.perf_counter() - started
        self._timing.tick_s.append(elapsed)
        self._timing.tick_cpu_s.append(time.thread_time() - started_cpu)
        if self._new_frame:
            self._timing.frame_tick_s.append(elapsed)
            self._new_frame = False
        self._note_estimate(estimate, context)

    def _note_estimate(self, estimate, context) -> None:
        if not isinstance(estimate, InterceptEstimate) or (
                estimate.computed_time_s == self._last_estimate_time_s):
            return
        self._last_estimate_time_s = estimate.computed_time_s
        if not self._catcher.diagram.HasOutputPort("track"):
            return
        track: Track = self._catcher.diagram.GetOutputPort("track").Eval(context)
        captures = [d.capture_time_s for d in track.detections
                    if d.capture_time_s <= estimate.computed_time_s]
        if captures:
            # The controller acts on it from the first tick at or after it is available;
            # the guard sends that a tick later.
            first_tick_s = math.ceil(estimate.available_time_s / self._period_s - 1e-9) * (
                self._period_s)
            self._timing.capture_to_command_s.append(
                first_tick_s + self._period_s - max(captures))
