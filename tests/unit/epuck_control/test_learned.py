"""The learned controller's inputs, checked by hand: IR nearness, the colour's column
shares, the fusion's memory."""
import numpy as np
import pytest

from epuck_control.learned import BINS, LearnedFusion, column_shares, nearness


def test_nearness_is_one_minus_the_range_over_the_sensors_reach():
    got = nearness(np.array([np.inf, 0.07, 0.035, 0.0, -np.inf, 0.1]))
    assert np.allclose(got, [0.0, 0.0, 0.5, 1.0, 1.0, 0.0])
    with pytest.raises(ValueError, match="NaN"):
        nearness(np.array([np.nan] * 6))


def test_column_shares_count_the_pixels_above_the_threshold_per_bin():
    V = np.zeros((4, 16))
    V[:, 0:2] = 200.0                 # bin 0: every pixel of both columns
    V[:2, 14] = 200.0                 # bin 7: half of one of its two columns
    V[:, 6] = 99.0                    # below the threshold: nothing
    got = column_shares(V, threshold=100.0)
    assert got.shape == (BINS,)
    assert np.allclose(got, [1.0, 0, 0, 0, 0, 0, 0, 0.25])


class _Echo:
    """A stand-in network whose outputs are its first two inputs plus its last two."""
    def run(self, x):
        return np.array([x[0] + x[4], x[1] + x[5]])


def test_the_fusion_remembers_its_clipped_output_and_forgets_on_restart():
    fusion = LearnedFusion(_Echo())
    assert fusion.wheels((0.8, -0.3), (0.0, 0.0)) == (0.8, -0.3)
    assert np.allclose(fusion.inputs((0.0, 0.0), (0.0, 0.0)), [0, 0, 0, 0, 0.8, -0.3])
    assert fusion.wheels((0.5, 0.0), (0.0, 0.0)) == (1.0, -0.3)          # 1.3 clipped to 1
    fusion.restart()
    assert fusion.last == (0.0, 0.0)
