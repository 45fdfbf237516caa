"""The controller's plain logic: preprocessing, the shipped networks, the fusion rule."""

import numpy as np
import pytest

from ann_core import serialize
from ann_core.case import load_case
from epuck_control.fusion import Fusion
from epuck_control.ir import binary_inputs as ir_inputs
from epuck_common import epuck, suggestion
from epuck_control.networks import packaged
from epuck_control.color import (ImageError, binary_inputs as image_inputs, color_weights, parse_color,
                                  sector_values, to_rgb)
from paths import package_dir
from helpers import image_for

PKG = package_dir("ann_core")
AVOID = load_case(PKG / "cases" / "avoidance.yml").tasks[1]
SEEK = load_case(PKG / "cases" / "seek.yml").tasks[1]
GREEN = color_weights(parse_color("green"))
W, H = epuck.CAMERA_WIDTH, epuck.CAMERA_HEIGHT


def ranges_for(row):
    """A 1 becomes an obstacle 3 cm away (raw 235), a 0 nothing within range."""
    return np.where(np.asarray(row) > 0.5, 0.03, np.inf)


def turn(left, right, tol=1e-9):
    """-1 right turn (omega < 0), +1 left turn, 0 straight."""
    v, omega = epuck.twist_from_wheels(left, right)
    return 0 if abs(omega) <= tol else int(np.sign(omega))


def expected_turn(o1, o2):
    return 0 if abs(o1 - o2) < 1e-9 else (-1 if o1 > o2 else 1)   # output 1 drives the left wheel


@pytest.mark.parametrize("k", range(len(AVOID.inputs)), ids=lambda k: AVOID.labels[k] or str(k))
def test_every_avoidance_row_from_ranges_to_the_expected_turn(k):
    row, target = AVOID.inputs[k], AVOID.outputs[k]
    x = ir_inputs(ranges_for(row))
    assert np.array_equal(x, row)
    net = serialize.load(packaged("avoidance"))
    A = net.run(x)
    assert np.allclose(A, target, atol=0.05)
    left, right = Fusion().wheel_speeds(A, (0.0, 0.0))
    assert turn(left, right) == expected_turn(*target)
    assert max(abs(left), abs(right)) == pytest.approx(epuck.MAX_WHEEL_SPEED)


@pytest.mark.parametrize("encoding", ["rgb8", "bgr8", "rgba8", "bgra8"])
@pytest.mark.parametrize("k", range(len(SEEK.inputs)))
def test_every_seek_row_from_an_image_to_the_expected_turn(k, encoding):
    row, target = SEEK.inputs[k], SEEK.outputs[k]
    data, step = image_for(row, encoding)
    x = image_inputs(to_rgb(data, W, H, step, encoding), GREEN)
    assert np.array_equal(x, row)
    net = serialize.load(packaged("seek"))
    S = net.run(x)
    assert np.allclose(S, target, atol=0.05)
    left, right = Fusion().wheel_speeds((0.0, 0.0), S)
    # rows trained to '1 1' drive (nearly) straight: under 0.1 rad/s, where a trained turn
    # such as '1 .9' is 0.2 rad/s and more
    assert turn(left, right, tol=0.1) == expected_turn(*target)


def test_seek_turns_toward_the_side_the_block_is_on():
    net = serialize.load(packaged("seek"))
    fusion = Fusion()
    for row, side in (("0 0 0 0 1", -1), ("1 0 0 0 0", 1), ("0 0 0 1 1", -1), ("1 1 0 0 0", 1)):
        x = image_inputs(to_rgb(*image_for([float(c) for c in row.split()])[:1], W, H, 3 * W, "rgb8"), GREEN)
        assert turn(*fusion.wheel_speeds((0, 0), net.run(x))) == side, row


def test_ir_threshold_is_raw_100_at_about_61_mm():
    x = ir_inputs(np.array([0.060, 0.062, 0.0, 0.07, -np.inf, np.inf]))
    assert list(x) == [1, 0, 1, 0, 1, 0]
    assert list(ir_inputs(np.array([0.03] * 6), threshold=300)) == [0] * 6      # raw 235 < 300
    with pytest.raises(ValueError):
        ir_inputs(np.array([np.nan, 0, 0, 0, 0, 0]))


def test_colour_weights_generalise_the_reports_formula():
    assert np.allclose(GREEN, [-0.5, 1.0, -0.5])                       # V = G - (R + B) / 2
    assert np.allclose(color_weights(parse_color("red")), [1.0, -0.5, -0.5])
    assert np.allclose(color_weights(parse_color("yellow")), [0.5, 0.5, -1.0])
    assert np.allclose(color_weights(parse_color("0,0,1")), [-0.5, -0.5, 1.0])
    for bad in ("white", "1,1,1", "0,0,0", "purple-ish", "2,0,0"):
        with pytest.raises(ValueError):
            color_weights(parse_color(bad))


def test_a_colour_whose_v_never_reaches_the_threshold_is_refused():
    from epuck_control.color import DEFAULT_THRESHOLD, color_problem
    assert color_problem("green") is None and color_problem("magenta") is None
    # grey: every weight 0, V = 0 for every pixel
    assert "never be in view" in color_problem("0.5,0.5,0.5")
    # pale red (0.6, 0.4, 0.4): w = (0.6/1.4 - 0.4/1.6, 0.4/1.4 - 0.6/1.6, ...) = (0.1786, -0.0893, -0.0893),
    # so V <= 255 * 0.1786 = 45.5: never above 100, above 30 on a pure red pixel
    assert "at most 46" in color_problem("0.6,0.4,0.4") and DEFAULT_THRESHOLD == 100.0
    assert color_problem("0.6,0.4,0.4", threshold=30.0) is None
    assert "white" in color_problem("1,1,1")


def test_sector_values_by_hand():
    rgb = np.zeros((2, 10, 3), dtype=np.uint8)
    rgb[1, 0] = (0, 100, 0)          # sector 0 (columns 0-1): V = 100
    rgb[0, 9] = (10, 50, 30)         # sector 4 (columns 8-9): V = 50 - 20 = 30
    rgb[0, 5] = (200, 10, 10)        # sector 2 (columns 4-5): V = 10 - 105 = -95
    assert np.allclose(sector_values(rgb, GREEN), [100, 0, 0, 0, 30])


def test_yellow_and_the_arena_are_not_green_in_the_simulators_camera():
    import dataclasses

    from epuck_sim_node.world import SimSettings, World
    from epuck_sim_node.world_config import load_world
    # between the yellow block (below) and the green one (above), nothing in the way
    cfg = dataclasses.replace(load_world(), robot_pose=(0.3, -0.05, 0.0))
    w = World(cfg, settings=SimSettings(ir_noise=False))
    seen = []
    for _ in range(60):                      # spin in place, one full turn and more
        w.set_wheel_speeds(-2.0, 2.0)
        w.step()
        seen.append(image_inputs(w.camera_image(), GREEN))
    seen = np.array(seen)
    assert seen.any(axis=1).sum() >= 3       # the green block comes into view ...
    assert not seen.all(axis=1).any()        # ... and it never fills the whole view from there
    assert (~seen.any(axis=1)).sum() > 30    # most headings show no green at all (yellow, red, walls)


@pytest.mark.parametrize("data,width,height,step,encoding,words", [
    (b"\0" * 10, 2, 2, 6, "rgb8", "data has 10 bytes"),
    (b"\0" * 12, 2, 2, 5, "rgb8", "step 5 is too small"),
    (b"\0" * 12, 2, 2, 6, "mono8", "encoding 'mono8'"),
    (b"\0" * 16, 2, 2, 8, "bgra8", None),
])
def test_image_checks(data, width, height, step, encoding, words):
    if words is None:
        assert to_rgb(data, width, height, step, encoding).shape == (2, 2, 3)
        return
    with pytest.raises(ImageError) as err:
        to_rgb(data, width, height, step, encoding)
    assert words in str(err.value)


def test_padded_rows_are_read_correctly():
    rgb = np.arange(2 * 3 * 3, dtype=np.uint8).reshape(2, 3, 3)
    padded = np.zeros((2, 12), dtype=np.uint8)
    padded[:, :9] = rgb.reshape(2, 9)
    assert np.array_equal(to_rgb(padded.tobytes(), 3, 2, 12, "rgb8"), rgb)


# ---- fusion: hand-computed ----------------------------------------------------------------
LITERAL = Fusion(quiet=0.0)


@pytest.mark.parametrize("A,S,unit", [
    ((0, 0), (0, 0), (1.0, 1.0)),                                  # both quiet: straight ahead
    ((1, 0.7), (0, 0), (1.0, 0.71 / 1.01)),                        # L = 1.01, R = 0.71
    ((0, 0), (1, 0.3), (1.0, 0.04 / 0.11)),                        # L = 0.11, R = 0.04
    ((-0.3, 1), (1, 1), (-0.19 / 1.11, 1.0)),                      # L = -0.19, R = 1.11
    ((1, -1), (0, 0), (1.0, -0.99 / 1.01)),
    ((1, 0.7), (0.9, 1), (1.0, 0.81 / 1.1)),                       # L = 1.1, R = 0.81
])
def test_fusion_rule_by_hand(A, S, unit):
    assert LITERAL.unit_wheels(A, S) == pytest.approx(unit)
    left, right = LITERAL.wheel_speeds(A, S)
    assert (left, right) == pytest.approx((unit[0] * 6.28, unit[1] * 6.28))


def test_quiet_outputs_count_as_zero():
    residual_avoid, residual_seek = (0.002, -0.0005), (0.0, 0.0013)
    # the report's rule to the letter: residuals of 0.002 steer at full scale
    # L = 0.002 + 0.01 = 0.012, R = -0.0005 + 0.1 * 0.0013 + 0.01 = 0.00963
    assert LITERAL.unit_wheels(residual_avoid, residual_seek) == pytest.approx((1.0, 0.00963 / 0.012))
    assert Fusion().unit_wheels(residual_avoid, residual_seek) == (1.0, 1.0)
    assert Fusion(bias=0.0, quiet=0.0).unit_wheels((0, 0), (0, 0)) == (0.0, 0.0)


def test_twist_conversion_matches_the_reference_formulas():
    r, axle = 0.020, 0.052
    for left, right in ((6.28, 6.28), (-6.28, 6.28), (3.0, -1.0), (0.0, 2.5)):
        v, omega = epuck.twist_from_wheels(left, right)
        assert v == pytest.approx((left + right) * r / 2)
        assert omega == pytest.approx((right - left) * r / axle)
        # and back, with w_left = (v - omega * axle / 2) / r, w_right = (v + omega * axle / 2) / r
        assert epuck.wheels_from_twist(v, omega) == pytest.approx(((v - omega * axle / 2) / r, (v + omega * axle / 2) / r))
        assert epuck.wheels_from_twist(v, omega) == pytest.approx((left, right))
    assert Fusion().twist((0, 0), (0, 0)) == pytest.approx((6.28 * r, 0.0))


def test_suggestion_messages():
    from builtin_interfaces.msg import Time
    msg = suggestion.make(Time(sec=3, nanosec=64), 0.5, -0.25)
    assert list(msg.name) == ["left_wheel_joint", "right_wheel_joint"] and suggestion.read(msg) == (0.5, -0.25)
    msg.velocity = [float("nan"), 0.0]
    with pytest.raises(ValueError):
        suggestion.read(msg)
    msg.name = ["a", "b"]
    with pytest.raises(ValueError):
        suggestion.read(msg)


# ---- target-aware fusion --------------------------------------------------------------

def test_the_target_filling_the_view_ahead_inhibits_avoidance_fully_and_a_far_one_not_at_all():
    import numpy as np
    from epuck_control.color import color_weights, fill_ahead, parse_color
    w = color_weights(parse_color("green"))
    img = np.zeros((39, 52, 3), dtype=np.uint8)
    assert fill_ahead(img, w) == 0.0
    img[:, 13:39] = (25, 204, 25)                     # the green block over the central half, top to bottom
    assert fill_ahead(img, w) == 1.0
    far = np.zeros_like(img)
    far[15:25, 20:30] = (25, 204, 25)                 # a small green patch: far away
    assert fill_ahead(far, w) == 0.0
    half = np.zeros_like(img)
    half[:, 26:39] = (25, 204, 25)                    # near, but only the right half of the view ahead
    assert fill_ahead(half, w) == pytest.approx(0.5)


def test_inhibition_scales_the_avoidance_suggestion_and_zero_is_the_reports_rule():
    f = Fusion()
    A, S = (1.0, 0.7), (0.0, 0.0)
    assert f.unit_wheels(A, (*S, 0.0)) == f.unit_wheels(A, S)
    assert f.unit_wheels(A, (*S, 1.0)) == (1.0, 1.0)                     # the target ahead: straight on
    assert f.unit_wheels(A, (*S, 0.5)) == pytest.approx(f.unit_wheels((0.5, 0.35), S))
    assert f.unit_wheels(A, (*S, 7.0)) == (1.0, 1.0) and f.unit_wheels(A, (*S, -3.0)) == f.unit_wheels(A, S)


def test_the_seek_suggestion_carries_the_inhibition_by_name():
    from builtin_interfaces.msg import Time
    from epuck_common import suggestion
    msg = suggestion.make(Time(sec=1), 0.5, -0.5, 0.25)
    assert list(msg.name) == ["left_wheel_joint", "right_wheel_joint", "avoidance_inhibition"]
    assert suggestion.read(msg) == (0.5, -0.5) and suggestion.read_inhibition(msg) == 0.25
    assert suggestion.read_inhibition(suggestion.make(Time(), 0.1, 0.2)) == 0.0        # absent: none
    msg.velocity = [0.5, -0.5, float("nan")]
    assert suggestion.read_inhibition(msg) == 0.0


def test_a_robot_heading_for_the_target_drives_into_its_reach_instead_of_turning_away():
    import math
    import textwrap

    from epuck_eval.controllers import AnnController
    from epuck_eval.episode import run_fast
    text = textwrap.dedent("""\
        arena: {width: 1.0, height: 1.0}
        blocks: [{name: t, pose: [0.3, 0.0], color: green}]
        robot: {pose: [-0.2, 0.0, 0.0]}
        target: t
    """)
    import tempfile
    from pathlib import Path
    with tempfile.TemporaryDirectory() as tmp:
        world = Path(tmp) / "ahead.yml"
        world.write_text(text)
        out = run_fast(world, 0, AnnController(), budget_s=30)
    straight = (0.46 - 0.037 - 0.03) / 0.1256                 # distance to the reach line at full speed
    assert out.reached_target and out.time_to_target_s < straight + 0.5
    assert out.collisions == 0 and out.path_length_m < (0.46 - 0.067) * 1.05
    assert math.isfinite(out.trajectory[-1][1])
