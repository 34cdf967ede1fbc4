"""The mutation harness (tools/mutate.py) stays applicable: each edit's text occurs exactly once in its module."""

import importlib.util
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def test_every_mutation_text_occurs_once_and_its_tests_exist():
    spec = importlib.util.spec_from_file_location("mutate", REPO / "tools" / "mutate.py")
    mutate = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("mutate", mutate)   # its dataclasses look their module up there
    spec.loader.exec_module(mutate)
    assert len({m.key for m in mutate.MUTATIONS}) == len(mutate.MUTATIONS)
    for m in mutate.MUTATIONS:
        text = (REPO / "src" / "granflow" / m.path).read_text()
        assert text.count(m.old) == 1, (m.key, text.count(m.old))
        assert m.new != m.old, m.key
        for target in m.tests:
            assert (REPO / target.split("::")[0]).is_file(), (m.key, target)
