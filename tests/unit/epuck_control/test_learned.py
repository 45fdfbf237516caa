"""The learned controller's inputs, checked by hand: IR nearness, the colour's column
shares, the fusion's memory."""
import numpy as np
import pytest

from epuck_control.learned import BINS, LOST, SEEK_INPUTS, TRACE, LearnedFusion, LearnedSeek, column_shares, nearness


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
    """A stand-in network whose outputs are the sums of its first and second halves' first entries."""
    def run(self, x):
        return np.array([x[0] + x[len(x) // 2], x[1]])


def test_the_seek_layer_remembers_what_it_saw_and_forgets_on_a_new_run():
    seek = LearnedSeek(_Echo(), "green")
    green = np.zeros((39, 52, 3), dtype=np.uint8)
    green[:, :7] = (0, 255, 0)                         # bin 0 (columns 0..6) all green
    blank = np.zeros_like(green)
    lost, trace = BINS, slice(BINS + 1, None)          # where the memory is in the inputs
    assert SEEK_INPUTS[lost] == "lost"
    first = seek.inputs(green, t=0)
    assert first.shape == (17,) and first[0] == 1.0 and not first[BINS:].any()   # seen, nothing before
    second = seek.inputs(blank, t=64)
    assert second[0] == 0.0 and second[trace][0] == pytest.approx(1 - TRACE)    # the trace of the green frame
    assert second[lost] == pytest.approx(1 - LOST)                               # lost for one frame
    third = seek.inputs(blank, t=128)
    assert third[trace][0] == pytest.approx(TRACE * (1 - TRACE))
    assert third[lost] == pytest.approx(1 - LOST ** 2)
    assert seek.inputs(green, t=192)[lost] == 0.0                                # found again
    again = seek.inputs(blank, t=0)                     # time went back: a new run
    assert not again[trace].any() and again[lost] == pytest.approx(1 - LOST)


def test_a_blank_view_for_ever_is_lost_for_ever():
    seek = LearnedSeek(_Echo(), "green")
    blank = np.zeros((39, 52, 3), dtype=np.uint8)
    lost = [seek.inputs(blank)[BINS] for _ in range(200)]
    assert np.all(np.diff(lost) > 0) and 0.99 < lost[-1] < 1.0
    assert lost[22] == pytest.approx(0.5, abs=0.02)          # half lost after ~1.5 s (23 frames of 64 ms)


def test_the_fusion_clips_its_wheels():
    fusion = LearnedFusion(_Echo())
    assert fusion.wheels((0.8, -0.3), (0.5, 0.0)) == (1.0, -0.3)        # 0.8 + 0.5 clipped to 1
