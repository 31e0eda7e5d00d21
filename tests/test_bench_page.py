"""The benchmark page's generated blocks (tests/tools/bench_page.py)."""

import re
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent / "tools"))
from bench_page import block, write_reports  # noqa: E402

PAGE = Path(__file__).parents[1] / "docs" / "benchmarks.md"


def test_a_report_replaces_its_block_and_nothing_else(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("intro\n" + block("fast", "old") + "\nmiddle\n" + block("slow", "kept") + "\nend\n")
    report = tmp_path / "fast.txt"
    report.write_text("date 2026-12-21\n| case | time |\n")
    assert write_reports(page, [report, tmp_path / "slow.txt"]) == ["fast"]
    text = page.read_text()
    assert text == ("intro\n" + block("fast", "date 2026-12-21\n| case | time |") + "\nmiddle\n"
                    + block("slow", "kept") + "\nend\n")


def test_a_block_missing_from_the_page_is_an_error(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("no blocks here\n")
    report = tmp_path / "fast.txt"
    report.write_text("x\n")
    with pytest.raises(ValueError, match="exactly one block for the benchmark 'fast'"):
        write_reports(page, [report])
    assert page.read_text() == "no blocks here\n"


def test_the_page_has_a_block_for_every_report_of_make_bench():
    makefile = (PAGE.parents[1] / "Makefile").read_text()
    (line,) = [line for line in makefile.splitlines() if line.startswith("BENCH_REPORTS :=")]
    names = re.findall(r"\$\(BUILD\)/bench/(\w+)\.txt", line)
    assert names == ["fast_paths", "identify_checks", "design_search"], names
    text = PAGE.read_text()
    for name in names:
        assert f"tee $(BUILD)/bench/{name}.txt" in makefile, f"make bench does not save the report {name}"
        assert text.count(f"<!-- bench:{name}:start") == 1 and text.count(f"<!-- bench:{name}:end -->") == 1, name
