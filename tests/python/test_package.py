import re

import vamm


def test_version_is_the_cmake_project_version(source_dir):
    cmake = (source_dir / "CMakeLists.txt").read_text()
    expected = re.search(r"project\(vamm VERSION ([0-9.]+)", cmake).group(1)
    assert vamm.__version__ == expected


def test_status_enum_reports_ok_only_for_ok():
    assert vamm.Status.OK.ok
    assert not vamm.Status.NON_FINITE_INPUT.ok
    assert str(vamm.Status.INVALID_TIME_STEP) == "invalid time step"
