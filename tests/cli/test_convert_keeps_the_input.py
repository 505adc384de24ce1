"""`mdrlbt convert` keeps comments where they were (after a node stays after it, leading
spaces inside a comment are kept, processing instructions are kept), and never writes over
a file it read unless --in-place is given."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from typer.testing import CliRunner

from mdrlbt import cli

runner = CliRunner()
COMMENTED_XML = """\
<?xml version="1.0"?>
<?xml-stylesheet href="tree.xsl" type="text/xsl"?>
<root BTCPP_format="4">
  <BehaviorTree ID="main">
    <Sequence>
      <AlwaysSuccess/>
      <!--   after success, indented -->
      <AlwaysFailure/>
      <!-- last in the sequence -->
    </Sequence>
    <!-- after the sequence -->
  </BehaviorTree>
</root>
"""


def _usage_error(args: list[str]) -> tuple[int, str]:
    """The exit code and the error box's text as one line (the box wraps long lines)."""
    result = runner.invoke(cli.app, args, env={"COLUMNS": "1000"})
    return result.exit_code, " ".join(result.stderr.replace("│", " ").split())


def _file(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_xml_comments_and_instructions_stay_where_they_were(tmp_path: Path) -> None:
    path = _file(tmp_path, "c.xml", COMMENTED_XML)
    result = runner.invoke(cli.app, ["convert", str(path), "--to", "xml"])
    assert result.exit_code == 0
    assert result.stdout.splitlines() == [
        '<?xml version="1.0" encoding="UTF-8"?>',
        '<?xml-stylesheet href="tree.xsl" type="text/xsl"?>',
        '<root BTCPP_format="4" main_tree_to_execute="main" mdrlbt="1">',
        '  <BehaviorTree ID="main">',
        "    <Sequence>",
        "      <AlwaysSuccess/>",
        "      <!--   after success, indented -->",
        "      <AlwaysFailure/>",
        "      <!-- last in the sequence -->",
        "    </Sequence>",
        "    <!-- after the sequence -->",
        "  </BehaviorTree>",
        "</root>",
    ]


def test_xml_comments_stay_in_place_in_yaml(tmp_path: Path) -> None:
    path = _file(tmp_path, "c.xml", COMMENTED_XML)
    result = runner.invoke(cli.app, ["convert", str(path), "--to", "yaml"])
    assert result.exit_code == 0
    assert result.stdout.splitlines() == [
        '# <?xml-stylesheet href="tree.xsl" type="text/xsl"?>',
        "mdrlbt: 1",
        "root:",
        "  Sequence:",
        "    children:",
        "      - AlwaysSuccess",
        "      #   after success, indented",
        "      - AlwaysFailure",
        "      # last in the sequence",
        "  # after the sequence",
    ]


def test_a_multi_line_comment_keeps_its_inner_indentation(tmp_path: Path) -> None:
    text = COMMENTED_XML.replace(
        "<!-- last in the sequence -->", "<!-- steps:\n        1. this\n          more -->"
    )
    result = runner.invoke(cli.app, ["convert", str(_file(tmp_path, "c.xml", text)), "--to", "xml"])
    assert "      <!-- steps: -->\n      <!-- 1. this -->\n      <!--   more -->\n" in result.stdout


@pytest.mark.parametrize("spelling", ["same", "dotted", "link"])
def test_convert_refuses_to_write_over_its_input(tmp_path: Path, spelling: str) -> None:
    path = _file(tmp_path, "c.xml", COMMENTED_XML)
    given = path
    if spelling == "dotted":
        given = tmp_path / "." / ".." / tmp_path.name / "c.xml"
    elif spelling == "link":
        given = tmp_path / "link.xml"
        os.symlink(path, given)
    code, error = _usage_error(["convert", str(given), "-o", str(path)])
    assert code == 2
    assert f"{path} is the input file {given}; pass --in-place to write over it" in error
    assert path.read_text(encoding="utf-8") == COMMENTED_XML


def test_convert_refuses_to_write_over_an_included_file(tmp_path: Path) -> None:
    shared = _file(
        tmp_path,
        "shared.xml",
        '<root BTCPP_format="4"><BehaviorTree ID="Shared"><AlwaysSuccess/></BehaviorTree></root>\n',
    )
    main = _file(
        tmp_path,
        "main.xml",
        '<root BTCPP_format="4" main_tree_to_execute="main"><include path="shared.xml"/>'
        '<BehaviorTree ID="main"><SubTree ID="Shared"/></BehaviorTree></root>\n',
    )
    before = shared.read_text(encoding="utf-8")
    code, error = _usage_error(["convert", str(main), "-o", str(shared)])
    assert code == 2
    assert f"{shared} is the input file {shared}; pass --in-place to write over it" in error
    assert shared.read_text(encoding="utf-8") == before


def test_in_place_rewrites_the_input(tmp_path: Path) -> None:
    path = _file(tmp_path, "c.xml", COMMENTED_XML)
    expected = runner.invoke(cli.app, ["convert", str(path), "--to", "xml"]).stdout
    result = runner.invoke(cli.app, ["convert", str(path), "--in-place"])
    assert (result.exit_code, result.stdout) == (0, "")
    assert path.read_text(encoding="utf-8") == expected
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.xml"]


def test_in_place_does_not_write_another_format_into_the_input(tmp_path: Path) -> None:
    path = _file(tmp_path, "c.xml", COMMENTED_XML)
    code, error = _usage_error(["convert", str(path), "--in-place", "--to", "yaml"])
    assert code == 2
    assert f"the name {path} says XML: --in-place would write YAML into it" in error
    assert path.read_text(encoding="utf-8") == COMMENTED_XML


@pytest.mark.parametrize("command", ["convert", "schema", "show"])
@pytest.mark.parametrize("where", ["directory", "missing-folder"])
def test_an_output_that_cannot_be_written_is_a_usage_error_before_any_work(
    tmp_path: Path, command: str, where: str
) -> None:
    source = _file(tmp_path, "c.xml", COMMENTED_XML)
    out = tmp_path if where == "directory" else tmp_path / "missing" / "out.yaml"
    option = "--dot" if command == "show" else "-o"
    args = {
        "convert": ["convert", str(source), "--to", "yaml"],
        "schema": ["schema"],
        "show": ["show", str(source)],
    }
    code, error = _usage_error([*args[command], option, str(out)])
    expected = (
        f"{out} is a directory; give a file name"
        if where == "directory"
        else f"folder {out.parent} does not exist"
    )
    assert code == 2
    assert f"Invalid value for {option}: {expected}" in error
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.xml"]


def test_instructions_come_back_from_yaml_as_instructions(tmp_path: Path) -> None:
    source = _file(tmp_path, "c.xml", COMMENTED_XML)
    as_yaml = runner.invoke(cli.app, ["convert", str(source), "--to", "yaml"]).stdout
    again = runner.invoke(
        cli.app, ["convert", str(_file(tmp_path, "c.yaml", as_yaml)), "--to", "xml"]
    )
    assert again.stdout.splitlines()[:2] == [
        '<?xml version="1.0" encoding="UTF-8"?>',
        '<?xml-stylesheet href="tree.xsl" type="text/xsl"?>',
    ]
    reserved = _file(tmp_path, "r.yaml", 'root:\n  # <?xml version="1.0"?>\n  AlwaysSuccess\n')
    written = runner.invoke(cli.app, ["convert", str(reserved), "--to", "xml"]).stdout
    assert '    <!-- <?xml version="1.0"?> -->' in written.splitlines()


def test_a_pipe_given_as_output_is_written_into_not_replaced(tmp_path: Path) -> None:
    import threading

    source = _file(tmp_path, "c.xml", COMMENTED_XML)
    pipe = tmp_path / "pipe"
    os.mkfifo(pipe)
    received: list[str] = []
    reader = threading.Thread(target=lambda: received.append(pipe.read_text(encoding="utf-8")))
    reader.start()
    result = runner.invoke(cli.app, ["convert", str(source), "-o", str(pipe), "--to", "yaml"])
    reader.join(timeout=30)
    assert result.exit_code == 0
    assert received[0].splitlines()[1] == "mdrlbt: 1"
    assert pipe.is_fifo()
