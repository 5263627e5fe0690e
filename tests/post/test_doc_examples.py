"""The `tropdem-post` command lines and Python snippets of README.md and postprocess/README.md
run as written (in order, from a folder holding synthetic run folders of the names they use),
so the documentation stays true."""
import importlib.util
import pathlib
import re
import shlex
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "postprocess"))

import pytest

from tests.helpers.runfolders import write_run, write_sample
from tropdem_post import cli

ROOT = pathlib.Path(__file__).resolve().parents[2]
DOCS = ("README.md", "postprocess/README.md")
COMMAND = re.compile(r"^(?:\.venv/bin/)?tropdem-post\s")


def blocks(text, lang):
    return re.findall(rf"^```{lang}\n(.*?)^```", text, flags=re.M | re.S)


def commands(text):
    """The tropdem-post command lines of the sh blocks (comments cut, '\\' lines joined)."""
    out = []
    for block in blocks(text, "sh"):
        for line in block.replace("\\\n", " ").splitlines():
            words = shlex.split(line, comments=True)
            if words and COMMAND.match(line.strip()):
                out.append(words[1:])
    return out


@pytest.fixture()
def runs_here(tmp_path, monkeypatch):
    runs = tmp_path / "runs"
    write_sample(runs)
    for test in ("drained", "undrained", "cyclic", "oedometer"):
        write_run(runs, test)
    write_run(runs, "drained", name="drained_coarse", summary={"phase": "coarse"}, scale=1.3)
    write_run(runs, "drained", name="drained_fine", summary={"phase": "fine"}, scale=0.7)
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_docs_have_examples():
    for doc in DOCS:
        assert commands((ROOT / doc).read_text()), doc
    assert any("report" in c for c in commands((ROOT / "README.md").read_text()))


@pytest.mark.parametrize("doc", DOCS)
def test_doc_examples_run(doc, runs_here, capsys):
    text = (ROOT / doc).read_text()
    for args in commands(text):
        status = cli.main(args)
        err = capsys.readouterr().err
        assert status == 0, f"{doc}: tropdem-post {shlex.join(args)}\n{err}"
        if "-o" in args and args[0] in ("table", "network", "forces"):
            out = pathlib.Path(args[args.index("-o") + 1])
            assert out.exists() or out.with_suffix(".png").exists(), args
        if args[0] == "report":
            out = pathlib.Path(args[args.index("-o") + 1]) if "-o" in args else pathlib.Path(args[1])
            assert (out / "README.md").is_file() and (out / "plots" / "figures.json").is_file()
    for code in blocks(text, "python"):
        if "ovito" in code and importlib.util.find_spec("ovito") is None:
            continue                    # (tests/post/test_ovito.py says why it is skipped)
        exec(compile(code, f"{doc} (python block)", "exec"), {})
        capsys.readouterr()
