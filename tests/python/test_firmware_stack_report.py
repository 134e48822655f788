"""The firmware's stack report (tests/firmware/stack_report.py) on hand-written call graphs in GCC's
-fcallgraph-info=su format, whose worst-case depths are summed by hand."""

import importlib.util

import pytest


@pytest.fixture(scope="module")
def stack_report(source_dir):
    path = source_dir / "tests" / "firmware" / "stack_report.py"
    spec = importlib.util.spec_from_file_location("stack_report", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def node(unit, symbol, frame=None):
    size = f"\\n{frame} bytes (static)" if frame is not None else ""
    title = f"{unit}:{symbol}" if frame is not None else symbol
    return f'node: {{ title: "{title}" label: "{symbol}()\\nfile.cpp:1:1{size}" }}\n'


def edge(unit, source, target, defined=True):
    target_title = f"{unit}:{target}" if defined else target
    return f'edge: {{ sourcename: "{unit}:{source}" targetname: "{target_title}" }}\n'


def write_units(tmp_path):
    # Unit a: entry_a (40 B) -> shared (24 B) -> leaf (8 B), and entry_a -> memcpy (a library call).
    # Unit b: entry_b (16 B) -> shared, which b emits as well (the same inline function).
    a = tmp_path / "a.ci"
    a.write_text(node("a.cpp", "entry_a", 40) + node("a.cpp", "shared", 24) + node("a.cpp", "leaf", 8)
                 + node("a.cpp", "memcpy") + edge("a.cpp", "entry_a", "shared")
                 + edge("a.cpp", "shared", "leaf") + edge("a.cpp", "entry_a", "memcpy", defined=False))
    b = tmp_path / "b.ci"
    b.write_text(node("b.cpp", "entry_b", 16) + node("b.cpp", "shared", 24) + node("b.cpp", "leaf", 8)
                 + edge("b.cpp", "entry_b", "shared") + edge("b.cpp", "shared", "leaf"))
    return [str(a), str(b)]


def test_units_merge_by_symbol_and_library_calls_are_listed(stack_report, tmp_path, capsys):
    stack_report.main(write_units(tmp_path), ["entry_a", "entry_b"])
    out = capsys.readouterr().out
    assert "entry_a: 72 bytes" in out  # 40 + 24 + 8
    assert "entry_b: 48 bytes" in out  # 16 + 24 + 8
    assert "library calls not counted: memcpy" in out


def test_a_dynamic_frame_is_refused(stack_report, tmp_path):
    path = tmp_path / "dynamic.ci"
    path.write_text('node: { title: "c.cpp:grows" label: "grows()\\nfile.cpp:1:1\\n32 bytes (dynamic)" }\n')
    with pytest.raises(SystemExit, match="dynamic stack frames"):
        stack_report.main([str(path)], ["grows"])


def test_a_missing_entry_point_is_refused(stack_report, tmp_path):
    with pytest.raises(SystemExit, match="entry point absent not found"):
        stack_report.main(write_units(tmp_path), ["absent"])
