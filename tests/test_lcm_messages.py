"""Every message between a station and a catcher, sim -> LCM -> sim, over Drake's
in-memory LCM (`memq://`, the same code path as UDP multicast without a network)."""

import numpy as np
import pytest
from drake import (
    lcmt_image,
    lcmt_image_array,
    lcmt_panda_command,
    lcmt_panda_status,
    lcmt_point_cloud,
)
from pydrake.lcm import DrakeLcm
from pydrake.manipulation import (
    PandaCommandReceiver,
    PandaCommandSender,
    PandaControlMode,
    PandaStatusReceiver,
    PandaStatusSender,
)
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.lcm import LcmInterfaceSystem, LcmPublisherSystem, LcmSubscriberSystem
from pydrake.systems.primitives import ConstantVectorSource

from drake_catch.contracts import CameraFrame, RadarFrame
from drake_catch.hardware.messages import (
    CAMERA_CHANNEL,
    RADAR_CHANNEL,
    MessageError,
    camera_frame_from_message,
    camera_frame_message,
    radar_frame_from_message,
    radar_frame_message,
)
from tests.radar_frames import simulated_frames


def through_lcm(channel: str, message, kind):
    """Publishes one message on an in-memory LCM and returns what a subscriber decodes."""
    lcm = DrakeLcm("memq://")
    received = []
    lcm.Subscribe(channel, lambda data: received.append(kind.decode(data)))
    lcm.Publish(channel, message.encode())
    lcm.HandleSubscriptions(0)
    assert len(received) == 1
    return received[0]


def camera_frame(seed: int = 0) -> CameraFrame:
    rng = np.random.default_rng(seed)
    colour = rng.integers(0, 256, (480, 640, 3), dtype=np.uint8)
    depth = rng.uniform(0.2, 9.0, (480, 640)).astype(np.float32)
    depth[rng.uniform(size=depth.shape) < 0.1] = 0.0  # the D435's holes
    return CameraFrame(capture_time_s=1.2 + 1 / 30, index=37, colour=colour, depth_m=depth)


def test_a_camera_frame_crosses_lcm_unchanged():
    frame = camera_frame()
    back = camera_frame_from_message(through_lcm(
        CAMERA_CHANNEL, camera_frame_message(frame), lcmt_image_array))
    assert np.array_equal(back.colour, frame.colour)
    assert back.depth_m.dtype == np.float32 and np.array_equal(back.depth_m, frame.depth_m)
    assert back.index == 37
    assert back.capture_time_s == pytest.approx(frame.capture_time_s, abs=0.5e-6)
    assert not back.colour.flags.writeable


def test_a_radar_frame_crosses_lcm_unchanged():
    for frame in simulated_frames(8):
        back = radar_frame_from_message(through_lcm(
            RADAR_CHANNEL, radar_frame_message(frame), lcmt_point_cloud))
        assert back.index == frame.index
        assert back.capture_time_s == pytest.approx(frame.capture_time_s, abs=0.5e-6)
        assert [(p.x_m, p.y_m, p.z_m, p.radial_velocity_m_s, p.snr_db) for p in back.points] == [
            (p.x_m, p.y_m, p.z_m, p.radial_velocity_m_s, p.snr_db) for p in frame.points]
    empty = radar_frame_from_message(radar_frame_message(RadarFrame(0.5, 15, ())))
    assert empty.points == () and empty.index == 15


def test_the_pandas_status_and_command_cross_lcm_through_drakes_systems():
    # drake-franka-driver's messages, made and read by pydrake.manipulation's systems.
    lcm = DrakeLcm("memq://")
    q = np.array([0.1, -0.4, 0.2, -2.1, 0.05, 1.9, 0.7])
    v = np.array([0.3, -0.2, 0.1, 0.0, -0.5, 0.25, 1.0])
    builder = DiagramBuilder()
    builder.AddSystem(LcmInterfaceSystem(lcm))
    status_sender = builder.AddSystem(PandaStatusSender(7))
    tau = np.array([1.0, -2.0, 0.5, 3.0, -0.1, 0.2, 0.0])
    for name, value in (("position_measured", q), ("velocity_measured", v),
                        ("position_commanded", q), ("velocity_commanded", v),
                        ("acceleration_commanded", 0 * v), ("torque_commanded", tau),
                        ("torque_measured", tau), ("torque_external", 0 * tau)):
        source = builder.AddSystem(ConstantVectorSource(value))
        builder.Connect(source.get_output_port(), status_sender.GetInputPort(name))
    # Drake's Panda systems speak the C++ message types.
    status_out = builder.AddSystem(LcmPublisherSystem.Make(
        "PANDA_STATUS", lcmt_panda_status, lcm, 0.001, use_cpp_serializer=True))
    builder.Connect(status_sender.get_output_port(), status_out.get_input_port())
    status_in = builder.AddSystem(LcmSubscriberSystem.Make(
        "PANDA_STATUS", lcmt_panda_status, lcm, use_cpp_serializer=True))
    status_receiver = builder.AddSystem(PandaStatusReceiver(7))
    builder.Connect(status_in.get_output_port(), status_receiver.get_input_port())
    command_sender = builder.AddSystem(PandaCommandSender(7, PandaControlMode.kVelocity))
    velocity = builder.AddSystem(ConstantVectorSource(-v))
    builder.Connect(velocity.get_output_port(), command_sender.GetInputPort("velocity"))
    command_out = builder.AddSystem(LcmPublisherSystem.Make(
        "PANDA_COMMAND", lcmt_panda_command, lcm, 0.001, use_cpp_serializer=True))
    builder.Connect(command_sender.get_output_port(), command_out.get_input_port())
    command_in = builder.AddSystem(LcmSubscriberSystem.Make(
        "PANDA_COMMAND", lcmt_panda_command, lcm, use_cpp_serializer=True))
    command_receiver = builder.AddSystem(PandaCommandReceiver(7, PandaControlMode.kVelocity))
    builder.Connect(command_in.get_output_port(),
                    command_receiver.GetInputPort("lcmt_panda_command"))
    measured = builder.AddSystem(ConstantVectorSource(q))
    builder.Connect(measured.get_output_port(), command_receiver.GetInputPort("position_measured"))
    diagram = builder.Build()
    # The same bytes decoded by the Python types the guard reads.
    statuses = []
    lcm.Subscribe("PANDA_STATUS", lambda data: statuses.append(lcmt_panda_status.decode(data)))
    simulator = Simulator(diagram)
    simulator.AdvanceTo(0.01)
    lcm.HandleSubscriptions(0)
    context = simulator.get_context()
    received = status_receiver.GetMyContextFromRoot(context)
    np.testing.assert_array_equal(
        status_receiver.GetOutputPort("position_measured").Eval(received), q)
    np.testing.assert_array_equal(
        status_receiver.GetOutputPort("velocity_measured").Eval(received), v)
    assert statuses and list(statuses[-1].joint_position) == list(q)
    assert statuses[-1].num_joints == 7
    command = command_receiver.GetOutputPort("velocity").Eval(
        command_receiver.GetMyContextFromRoot(context))
    np.testing.assert_array_equal(command, -v)


def test_a_message_that_is_not_the_stream_is_refused_naming_the_field():
    message = camera_frame_message(camera_frame())
    message.images[1].pixel_format = lcmt_image.PIXEL_FORMAT_GRAY
    with pytest.raises(MessageError, match="the depth image has pixel format"):
        camera_frame_from_message(message)
    message = camera_frame_message(camera_frame())
    message.images[0].width = 320
    with pytest.raises(MessageError, match="the colour image holds 921600 bytes, expected"):
        camera_frame_from_message(message)
    message.num_images = 1
    with pytest.raises(MessageError, match="holds 1 images, expected 2"):
        camera_frame_from_message(message)
    radar = radar_frame_message(simulated_frames(1)[0])
    radar.frame_name = "d435"
    with pytest.raises(MessageError, match="radar frame name 'd435'"):
        radar_frame_from_message(radar)
    radar = radar_frame_message(simulated_frames(1)[0])
    radar.fields[3].name = "doppler"
    with pytest.raises(MessageError, match="radar point fields"):
        radar_frame_from_message(radar)
