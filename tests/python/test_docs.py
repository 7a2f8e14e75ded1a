# The Python examples of README.md and docs/python.md print what the documents say they print
# (doctest on their ">>>" blocks, run from the source tree like a reader would).
import doctest
import os

import pytest

from conftest import SOURCE_DIR


@pytest.mark.parametrize("document", ["README.md", "docs/python.md"])
def test_document_examples_print_what_they_say(document, monkeypatch):
    monkeypatch.chdir(SOURCE_DIR)
    with open(os.path.join(SOURCE_DIR, document)) as f:
        text = f.read()
    test = doctest.DocTestParser().get_doctest(text, {}, document, document, 0)
    assert test.examples, f"{document} has no >>> example"
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    runner.run(test)
    result = runner.summarize(verbose=False)
    assert result.failed == 0, f"{result.failed} example(s) of {document} print something else"
