"""The paper frame and its transform to Drake's world."""

import numpy as np

from drake_catch import frames


def test_axes_map_as_documented():
    # Paper Y is up (world z), Z points to the thrower (world x), X = Y x Z (world y).
    assert np.allclose(frames.paper_to_world_vector([0, 1, 0]), [0, 0, 1])
    assert np.allclose(frames.paper_to_world_vector([0, 0, 1]), [1, 0, 0])
    assert np.allclose(frames.paper_to_world_vector([1, 0, 0]), [0, 1, 0])
    assert np.allclose(np.cross([1, 0, 0], [0, 1, 0]), [0, 0, 1])  # right-handed
    assert np.linalg.det(frames.X_WP.rotation().matrix()) == 1.0


def test_origin_is_at_the_sensors_and_plane_behind_them():
    assert np.allclose(frames.paper_to_world_point([0, 0, 0]), frames.PAPER_ORIGIN_IN_WORLD_M)
    plane = frames.plane_point_to_world([0.0, 0.0])
    # 40 cm behind the sensors, i.e. 40 cm further from the thrower.
    assert np.allclose(plane - frames.PAPER_ORIGIN_IN_WORLD_M, [-0.4, 0, 0])


def test_conversions_round_trip():
    rng = np.random.default_rng(0)
    for _ in range(100):
        p = rng.uniform(-5, 5, 3)
        assert np.allclose(frames.world_to_paper_point(frames.paper_to_world_point(p)), p)
        assert np.allclose(frames.paper_to_world_point(frames.world_to_paper_point(p)), p)
        assert np.allclose(frames.world_to_paper_vector(frames.paper_to_world_vector(p)), p)
    # Vectors ignore the translation; points do not.
    assert not np.allclose(frames.paper_to_world_point([1, 2, 3]),
                           frames.paper_to_world_vector([1, 2, 3]))


def test_gravity_points_down_in_both_frames():
    assert np.allclose(frames.paper_to_world_vector(frames.GRAVITY_P_M_S2), [0, 0, -9.81])
