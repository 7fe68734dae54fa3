"""fxtool.testing.assert_close: rtol/atol and ULP criteria per value, NaN and infinities, dicts of outputs, and
a failure message that names the worst lanes and their inputs."""
import numpy as np
import pytest

from fxtool.testing import assert_close
from fxtool.testing.compare import ulp_distance


def test_within_atol_plus_rtol_passes_and_beyond_fails():
    expected = np.array([[1.0, 100.0]])
    assert_close(np.array([[1.0 + 1.5e-6, 100.0 + 1e-3]]), expected, rtol=1e-5, atol=1e-6)  # 1e-6+1e-3 allowed
    with pytest.raises(AssertionError):
        assert_close(np.array([[1.0 + 2.1e-5, 100.0]]), expected, rtol=1e-5, atol=1e-6)


def test_ulp_counts_representable_numbers_of_the_actual_dtype():
    one = np.float32(1.0)
    up1, up2 = np.nextafter(one, np.float32(2)), np.nextafter(np.nextafter(one, np.float32(2)), np.float32(2))
    down1 = np.nextafter(one, np.float32(0))
    assert ulp_distance(np.float32([up2, down1, -0.0]), [1.0, 1.0, 0.0]).tolist() == [2, 1, 0]
    assert ulp_distance(np.float32([-1.0]), [np.float64(np.nextafter(np.float32(-1.0), np.float32(0)))])[0] == 1
    assert_close(np.float32([[up1]]), [[1.0]], rtol=0, atol=0, ulp=1)
    with pytest.raises(AssertionError, match="within 1 ulp"):
        assert_close(np.float32([[up2]]), [[1.0]], rtol=0, atol=0, ulp=1)
    tiny = np.float32(np.finfo(np.float32).smallest_subnormal)
    assert_close(np.float32([[tiny]]), [[-0.0]], rtol=0, atol=0, ulp=1)  # across zero: 1 step


def test_nan_matches_nan_and_an_infinity_only_the_same_infinity():
    assert_close(np.float32([[np.nan, np.inf, -np.inf]]), [[np.nan, np.inf, -np.inf]])
    for actual, expected in (([np.nan], [0.0]), ([0.0], [np.nan]), ([np.inf], [-np.inf]), ([1e30], [np.inf]),
                             ([np.inf], [1e30])):
        with pytest.raises(AssertionError):
            assert_close(np.float32([actual]), [expected], rtol=1e-3, atol=1.0, ulp=4)


def test_dicts_compare_the_outputs_expected_names():
    actual = {"COLOR0": np.zeros((3, 4)), "DEPTH0": np.ones(3)}
    assert_close(actual, {"DEPTH0": np.ones(3)})
    with pytest.raises(AssertionError, match=r"outputs \['COLOR1'\] are missing"):
        assert_close(actual, {"COLOR1": np.zeros((3, 4))})
    with pytest.raises(AssertionError, match=r"COLOR0: actual shape \(3, 4\) does not match expected shape \(2, 4\)"):
        assert_close(actual, {"COLOR0": np.zeros((2, 4))})


def test_the_message_shows_the_worst_lanes_first_with_their_inputs():
    actual = np.zeros((6, 2))
    expected = np.zeros((6, 2))
    expected[4, 1], expected[1, 0] = 0.5, 0.1  # lane 4 is worse than lane 1
    inputs = {"TEXCOORD0": np.arange(12.0).reshape(6, 2), "scalar": 3.0}
    with pytest.raises(AssertionError) as e:
        assert_close({"COLOR0": actual}, {"COLOR0": expected}, inputs=inputs, worst=5)
    msg = str(e.value)
    assert msg.startswith("COLOR0: 2 of 6 lanes differ") and "max |actual - expected| = 0.5" in msg
    assert msg.index("lane 4:") < msg.index("lane 1:") and "lane 0:" not in msg
    assert "TEXCOORD0 = [8., 9.]" in msg and "TEXCOORD0 = [2., 3.]" in msg
