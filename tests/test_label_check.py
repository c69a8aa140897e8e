"""Checked colour labels (`train localizer --label-check-m`): the frames a labeller keeps."""

import numpy as np


def _labelled(truth_present, label_present, label_P, truth_P):
    return {"truth_present": np.array(truth_present), "label_present": np.array(label_present),
            "label_P": np.array(label_P, float), "truth_P": np.array(truth_P, float)}


def test_a_checked_label_is_kept_only_where_the_colour_filter_succeeded():
    from drake_catch.learning.training import label_succeeded

    nan = [np.nan] * 3
    arrays = _labelled(
        truth_present=[True, True, True, False, False, True],
        label_present=[True, True, False, False, True, True],
        label_P=[[0.0, 0.5, 4.0], [0.0, 0.5, 6.5], nan, nan, [1.0, 1.0, 9.0], [0.0, 0.69, 4.0]],
        truth_P=[[0.05, 0.5, 4.0], [0.0, 0.5, 4.0], [0.0, 0.5, 4.0], nan, nan, [0.0, 0.5, 4.0]])
    # Kept: 6 cm off; nothing found with Piglet out of view; 19 cm off. Dropped: 2.5 m
    # behind Piglet (the background's depth), missed, found where Piglet is not.
    np.testing.assert_array_equal(label_succeeded(arrays, 0.2),
                                  [True, False, False, True, False, True])
    np.testing.assert_array_equal(label_succeeded(arrays, 0.1),
                                  [True, False, False, True, False, False])

