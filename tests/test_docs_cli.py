"""The CLI documentation matches the CLI.

Two checks, both against what ``magspring COMMAND --help`` really prints (through the real entry point):

1. The generated CLI reference (``docs/cli.md`` -> ``docs/_ext/magspring_cli_ref.py``) lists every command, its
   usage line, and for every argument and option the same name and the same help text as ``--help``; nothing in
   the reference is missing from ``--help``.
2. Every ``magspring COMMAND --option`` written by hand in the docs (Markdown pages, gallery examples) and in the
   README names a real command and options that command has.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

import pytest

from magspring.cli import main

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
sys.path.insert(0, str(DOCS / "_ext"))

import magspring_cli_ref as ref  # noqa: E402

COMMANDS = {c.name: c for c in ref.cli_commands()}


def _help_text(cmd: str, capsys) -> str:
    code = main([cmd, "--help"])
    out = capsys.readouterr().out
    assert code == 0, f"magspring {cmd} --help exited with {code}"
    return out


def _squash(text: str) -> str:
    """Whitespace-free form: --help wraps lines (even inside hyphenated words); the reference does not."""
    return re.sub(r"\s+", "", text)


def _sections(help_out: str) -> dict[str, list[tuple[str, str]]]:
    """Parse click's --help into {section: [(left column, right column)]} for Arguments and Options."""
    out: dict[str, list[tuple[str, str]]] = {}
    current = None
    for line in help_out.splitlines():
        if re.match(r"^(Arguments|Options):\s*$", line):
            current = line.split(":")[0]
            out[current] = []
            continue
        if current is None:
            continue
        if line and not line.startswith(" "):
            current = None
            continue
        if re.match(r"^ {2}\S", line):  # a new entry: left column, then the help after 2+ spaces
            left, _, right = line.strip().partition("  ")
            out[current].append((left.strip(), right.strip()))
        elif line.strip() and out[current]:
            left, right = out[current][-1]
            if not right and not line.startswith(" " * 6):
                out[current][-1] = (left, line.strip())
            else:
                out[current][-1] = (left, f"{right} {line.strip()}")
    return out


def test_reference_page_uses_the_generator():
    text = (DOCS / "cli.md").read_text()
    assert "magspring-cli" in text, "docs/cli.md must render the generated reference (.. magspring-cli::)"


def test_every_command_is_in_the_reference(capsys):
    main(["--help"])
    out = capsys.readouterr().out
    block = out.split("Commands:", 1)[1]
    listed = {m.group(1) for m in re.finditer(r"^ {2}([a-z][\w-]*)", block, re.M)}
    assert listed == set(COMMANDS), f"--help lists {sorted(listed)}, the reference {sorted(COMMANDS)}"
    rst = ref.cli_reference()
    for name in listed:
        assert f"``magspring {name}``" in rst


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_reference_matches_help(name, capsys):
    out = _help_text(name, capsys)
    cmd = COMMANDS[name]
    usage = re.search(r"Usage: (.+)", out).group(1).strip()
    assert usage == cmd.usage, f"usage: --help says {usage!r}, the reference {cmd.usage!r}"
    assert _squash(cmd.help.split("\n\n")[0]) in _squash(out), f"{name}: the command's help text differs"
    sections = _sections(out)
    for kind, section in (("argument", "Arguments"), ("option", "Options")):
        shown = sections.get(section, [])
        documented = [p for p in cmd.params if p.kind == kind]
        shown_left = [_squash(left) for left, _ in shown]
        doc_left = [_squash(p.record) for p in documented]
        assert shown_left == doc_left, (
            f"magspring {name}: {section} in --help {[left for left, _ in shown]} but in the reference "
            f"{[p.record for p in documented]}"
        )
        for (left, right), p in zip(shown, documented, strict=True):
            assert _squash(right) == _squash(p.help), (
                f"magspring {name} {left}: --help says {right!r}, the reference {p.help!r}"
            )


# -- hand-written command lines ---------------------------------------------------------------------------------
_FENCE = re.compile(r"^```.*?$(.*?)^```", re.S | re.M)
_INLINE = re.compile(r"`([^`\n]*)`")
_CMD = re.compile(r"^magspring\s+([a-z][\w-]*)(.*)$")
_FLAG = re.compile(r"(?<![\w-])(--[a-z][\w-]*)")


def _snippets() -> list[tuple[str, str]]:
    """(where, text) of every code snippet in the docs pages, the gallery docstrings and the README."""
    out = []
    pages = [*sorted(DOCS.rglob("*.md")), ROOT / "README.md"]
    for p in pages:
        if "_build" in p.parts or not p.is_file():
            continue
        text = p.read_text()
        for m in _FENCE.finditer(text):
            out.append((str(p.relative_to(ROOT)), m.group(1)))
        for m in _INLINE.finditer(_FENCE.sub("", text)):
            out.append((str(p.relative_to(ROOT)), m.group(1)))
    for p in sorted((DOCS / "examples").glob("*.py")):
        out += [(str(p.relative_to(ROOT)), line) for line in p.read_text().splitlines() if "magspring " in line]
    return out


def _command_lines() -> list[tuple[str, str, list[str]]]:
    """Shell commands that start with ``magspring`` (after a ``$`` prompt, ``&&``, ``;`` or ``|``)."""
    found = []
    for where, text in _snippets():
        for line in text.splitlines():
            for part in re.split(r"&&|;|\|", line):
                part = part.strip().removeprefix("$").strip()
                m = _CMD.match(part)
                if m:
                    found.append((where, m.group(1), _FLAG.findall(m.group(2).split("#")[0])))
    return found


def test_docs_contain_command_lines():
    assert len(_command_lines()) > 20  # the scan works


@pytest.mark.parametrize(("where", "command", "flags"), _command_lines(),
                         ids=lambda v: v if isinstance(v, str) else "")
def test_hand_written_command_lines_use_real_options(where, command, flags):
    assert command in COMMANDS, f"{where}: 'magspring {command}' is not a command ({', '.join(sorted(COMMANDS))})"
    valid = {o for p in COMMANDS[command].params for o in p.opts}
    bad = [f for f in flags if f not in valid]
    assert not bad, f"{where}: 'magspring {command}' has no option {', '.join(bad)}; it has {sorted(valid)}"


def test_getting_started_quotes_the_readme_commands():
    # the README opens with the two commands a new user runs; the user guide must not drift from them
    readme = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```bash\n(.*?)\n```", readme, flags=re.S)
    main_cmd, test_cmd = blocks[0].strip(), blocks[1].strip()
    assert "magspring reproduce" in main_cmd and "pytest" in test_cmd
    page = (DOCS / "getting-started.md").read_text()
    assert main_cmd in page and test_cmd in page
