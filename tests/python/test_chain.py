"""vamm.Chain from Python: URDF loading, forward kinematics and the Jacobian against finite differences."""

import numpy as np
import pytest

import vamm


@pytest.fixture(scope="module")
def gen3_urdf(source_dir):
    return str(source_dir / "sim" / "models" / "gen3" / "gen3.urdf")


def rotation_log(rotation):
    """Rotation vector of a rotation matrix (angle below pi)."""
    angle = np.arccos(np.clip((np.trace(rotation) - 1.0) / 2.0, -1.0, 1.0))
    if angle < 1e-12:
        return np.zeros(3)
    skew = (rotation - rotation.T) / (2.0 * np.sin(angle))
    return angle * np.array([skew[2, 1], skew[0, 2], skew[1, 0]])


def numeric_jacobian(forward, q, h=1e-6):
    columns = []
    for i in range(len(q)):
        step = np.zeros(len(q))
        step[i] = h
        plus, minus = forward(q + step), forward(q - step)
        linear = (plus[:3, 3] - minus[:3, 3]) / (2 * h)
        angular = rotation_log(plus[:3, :3] @ minus[:3, :3].T) / (2 * h)
        columns.append(np.concatenate([linear, angular]))
    return np.array(columns).T


def test_gen3_at_q0_puts_the_tool_point_at_the_paper_pose(gen3_urdf):
    chain = vamm.Chain.from_urdf(gen3_urdf, "base_link", "tool_frame")
    pose = chain.forward(vamm.gen3_q0())
    assert pose.shape == (4, 4)
    np.testing.assert_allclose(pose[:3, 3], [0.538, -0.025, 0.895], atol=1e-3)
    # XYZ Euler [-pi/2, pi/2, -pi/2] of Sec. 4.1: tool z along +x.
    np.testing.assert_allclose(pose[:3, :3], [[0, 0, 1], [0, 1, 0], [-1, 0, 0]], atol=1e-9)


def test_urdf_chain_equals_the_built_in_gen3(gen3_urdf):
    loaded = vamm.Chain.from_urdf(gen3_urdf, "base_link", "tool_frame")
    built_in = vamm.Chain.gen3()
    assert loaded.joint_names == built_in.joint_names
    assert loaded.link_names == built_in.link_names
    rng = np.random.default_rng(0)
    for _ in range(5):
        q = rng.uniform(-2, 2, 7)
        np.testing.assert_allclose(loaded.forward(q), built_in.forward(q), atol=1e-12)
        np.testing.assert_allclose(loaded.jacobian(q), built_in.jacobian(q), atol=1e-12)
    np.testing.assert_array_equal(loaded.velocity_limits, [1.3963] * 4 + [1.2218] * 3)


def test_jacobian_equals_finite_differences_of_forward(gen3_urdf):
    chain = vamm.Chain.from_urdf(gen3_urdf, "base_link", "tool_frame")
    rng = np.random.default_rng(1)
    for _ in range(10):
        q = rng.uniform(-2.5, 2.5, 7)
        jacobian = chain.jacobian(q)
        assert jacobian.shape == (6, 7)
        np.testing.assert_allclose(jacobian, numeric_jacobian(chain.forward, q), atol=1e-7)


def test_frames_end_at_the_last_moving_link():
    chain = vamm.Chain.gen3(tool_length=0.0)
    q = np.linspace(-1, 1, 7)
    frames = chain.frames(q)
    assert len(frames) == 7
    # The tool pose is the last frame times the tool offset.
    np.testing.assert_allclose(frames[-1] @ chain.tool_offset, chain.forward(q), atol=1e-12)


URDF_WITH_FLOATING = """<robot name="r"><link name="a"/><link name="b"/>
<joint name="free" type="floating"><parent link="a"/><child link="b"/></joint></robot>"""


def test_urdf_errors_are_value_errors_naming_source_and_reason(gen3_urdf, tmp_path):
    with pytest.raises(ValueError, match="missing file"):
        vamm.Chain.from_urdf(str(tmp_path / "absent.urdf"), "a", "b")
    broken = tmp_path / "broken.urdf"
    broken.write_text("<robot name='x'><link")
    with pytest.raises(ValueError, match=r"broken\.urdf.*parse failure"):
        vamm.Chain.from_urdf(str(broken), "a", "b")
    with pytest.raises(ValueError, match="unknown link 'hand'"):
        vamm.Chain.from_urdf(gen3_urdf, "base_link", "hand")
    with pytest.raises(ValueError, match="no path"):
        vamm.Chain.from_urdf(gen3_urdf, "tool_frame", "base_link")
    with pytest.raises(ValueError, match="unsupported type floating"):
        vamm.Chain.from_urdf_string(URDF_WITH_FLOATING, "a", "b")


# Whole characters of 1-4 bytes (A, e acute, the euro sign, U+1D11E) and bytes that break a sequence: a
# continuation without its lead, lead bytes without their continuations, a surrogate's lead, 0xFF.
UTF8_CHARACTERS = [b"A", b"\xc3\xa9", b"\xe2\x82\xac", b"\xf0\x9d\x84\x9e"]
UTF8_BREAKERS = [b"\x80", b"\xc3", b"\xe2\x82", b"\xf0\x9d", b"\xed\xa0\x80", b"\xff"]


def test_urdf_bytes_that_are_not_utf8_are_refused_where_pythons_strict_decoder_fails():
    rng = np.random.default_rng(7)
    valid = URDF_WITH_FLOATING.encode()
    refused = 0
    for _ in range(300):
        pieces = [UTF8_CHARACTERS[rng.integers(4)] if rng.random() < 0.85 else UTF8_BREAKERS[rng.integers(6)]
                  for _ in range(int(rng.integers(1, 5)))]
        text = b"<!-- " + b"".join(pieces) + b" -->" + valid
        try:
            text.decode("utf-8")
            first_bad = None
        except UnicodeDecodeError as error:
            first_bad = error.start
        with pytest.raises(ValueError) as raised:
            vamm.Chain.from_urdf_string(text, "a", "b")
        if first_bad is None:
            assert "unsupported type floating" in str(raised.value)  # parsed: the description's own error
        else:
            refused += 1
            assert f"not UTF-8 text: byte {first_bad} " in str(raised.value)
    assert 50 < refused < 250


def test_bad_joint_vectors_are_rejected():
    chain = vamm.Chain.gen3()
    with pytest.raises(ValueError, match="7 joints"):
        chain.forward(np.zeros(6))
    with pytest.raises(ValueError, match="non-finite"):
        chain.jacobian(np.array([0, 0, np.nan, 0, 0, 0, 0.0]))
