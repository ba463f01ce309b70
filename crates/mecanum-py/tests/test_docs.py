"""The Python examples of README.md's "Python" section and of docs/python.md, run as written
from the repository's root (the doc-runner of the Rust tests runs only shell blocks)."""

import re

import pytest

from conftest import REPO

BLOCK = re.compile(r"^```python\n(.*?)^```", re.S | re.M)


def python_blocks(path, section=None):
    text = path.read_text()
    if section is not None:
        start = text.index(f"## {section}\n")
        end = text.find("\n## ", start + 1)
        text = text[start:end]
    return BLOCK.findall(text)


EXAMPLES = [
    (f"README.md {i}", block) for i, block in enumerate(python_blocks(REPO / "README.md", "Python"))
] + [
    (f"docs/python.md {i}", block)
    for i, block in enumerate(python_blocks(REPO / "docs" / "python.md"))
]


def test_there_are_examples():
    assert len([n for n, _ in EXAMPLES if n.startswith("README")]) == 1
    assert len(EXAMPLES) >= 3


@pytest.mark.parametrize("name, code", EXAMPLES, ids=[n for n, _ in EXAMPLES])
def test_example_runs(name, code, monkeypatch):
    monkeypatch.chdir(REPO)
    exec(compile(code, name, "exec"), {})
