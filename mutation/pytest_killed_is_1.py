"""pytest in this process, any failure as exit status 1: mutmut 2 counts only status 1 as a
killed mutant (pytest's 2, a collection error from a mutant that breaks the import, would count
as survived), and a timeout must kill the tests themselves, not a wrapping shell."""

import sys

import pytest

sys.exit(1 if pytest.main(sys.argv[1:]) else 0)
