"""docs/python.md's examples run as written, and README's line that imports wiresim works.

Every ```python block of docs/python.md runs in a fresh interpreter, from a scratch directory
laid out as the repository root (diagrams/, tests/ and build/python linked), so that what the
examples write (fig5.png) lands there. matplotlib draws with its Agg backend (no display)."""
import os
import pathlib
import re
import subprocess
import sys

import pytest

import wiresim

SOURCE = pathlib.Path(os.environ.get("WIRESIM_SOURCE_DIR",
                                     pathlib.Path(__file__).parents[2])).resolve()
PACKAGE_DIR = pathlib.Path(wiresim.__file__).resolve().parents[1]  # what build/python holds


def fenced_blocks(markdown, language):
    return re.findall(rf"^```{language}\n(.*?)^```", markdown, flags=re.S | re.M)


PYTHON_BLOCKS = fenced_blocks((SOURCE / "docs/python.md").read_text(), "python")


@pytest.fixture
def root(tmp_path):
    """A directory that looks like the repository root after a build."""
    for name in ("diagrams", "tests", "docs"):
        (tmp_path / name).symlink_to(SOURCE / name)
    (tmp_path / "build").mkdir()
    (tmp_path / "build/python").symlink_to(PACKAGE_DIR)
    return tmp_path


def run_in(root, command, **kwargs):
    # `python3` is the interpreter the module was built for (CMake takes Debian's /usr/bin one),
    # not some other one earlier on PATH.
    path = os.pathsep.join([os.path.dirname(sys.executable), os.environ.get("PATH", "")])
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=str(root / "build/python"), PATH=path)
    return subprocess.run(command, cwd=root, env=env, capture_output=True, text=True,
                          timeout=120, **kwargs)


def test_the_guide_has_its_examples():
    assert len(PYTHON_BLOCKS) >= 4
    assert any("matplotlib" in block for block in PYTHON_BLOCKS)


@pytest.mark.parametrize("block", PYTHON_BLOCKS,
                         ids=[f"block{i + 1}" for i in range(len(PYTHON_BLOCKS))])
def test_every_python_example_runs(root, block):
    if "matplotlib" in block:
        pytest.importorskip("matplotlib")
    if "pandas" in block:
        pytest.importorskip("pandas")
    done = run_in(root, [sys.executable, "-c", block])
    assert done.returncode == 0, f"{block}\n--- stderr:\n{done.stderr}"
    if "savefig" in block:
        for name in re.findall(r"savefig\(\"([^\"]+)\"", block):
            png = (root / name).read_bytes()
            assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20000, name


def shell_lines_with_python(markdown):
    """The commands of ```sh blocks and `...` spans that start Python with PYTHONPATH."""
    lines = [line for block in fenced_blocks(markdown, "sh") for line in block.splitlines()]
    lines += re.findall(r"`(PYTHONPATH=[^`]+)`", markdown)
    return [line.split("  #")[0].strip() for line in lines if line.startswith("PYTHONPATH=")]


def test_the_readme_line_that_imports_wiresim_works(root):
    readme = (SOURCE / "README.md").read_text()
    lines = shell_lines_with_python(readme)
    assert len(lines) == 1, lines
    done = run_in(root, ["sh", "-c", lines[0]])
    assert done.returncode == 0, done.stderr
    # The build command it names builds this very module.
    target = re.search(r"--target (\w+)`\): `PYTHONPATH=", readme).group(1)
    assert pathlib.Path(wiresim._wiresim.__file__).name.startswith(target + ".")


def test_the_guides_shell_line_works(root):
    lines = shell_lines_with_python((SOURCE / "docs/python.md").read_text())
    assert lines
    for line in lines:
        done = run_in(root, ["sh", "-c", line])
        assert done.returncode == 0 and done.stdout.strip(), (line, done.stderr)
