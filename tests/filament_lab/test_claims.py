"""claims.md: every claim quotes words found on the line of the paper it cites (checked
against the paper's .tex, not against this project), and the committed claims.md is what
`filament-lab figures` writes (test_figures.py)."""

from pathlib import Path

import pytest
from filament_lab.claims import CLAIMS, PAPER

ROOT = Path(__file__).parents[2]
TEX = ROOT.parent / "shared" / "paper" / PAPER


@pytest.mark.skipif(not TEX.is_file(), reason="the paper's .tex is not beside the checkout")
@pytest.mark.parametrize("claim", CLAIMS, ids=lambda c: c.name)
def test_each_claim_quotes_its_line_of_the_paper(claim):
    lines = TEX.read_text(encoding="utf-8").splitlines()
    assert claim.quote in lines[claim.line - 1], (claim.line, lines[claim.line - 1][:200])


def test_the_readme_links_the_generated_claims_and_types_no_result():
    """The README's claims section names no number: the numbers live in claims.md."""
    import re

    readme = (ROOT / "README.md").read_text()
    assert "sweeps/figures/claims.md" in readme
    section = readme.split("## The paper's claims", 1)[1].split("\n## ", 1)[0]
    prose = re.sub(r"`[^`]*`|\]\([^)]*\)", "", section)  # code spans, link targets
    assert not re.search(r"\d", prose.replace("Eq. 1", "").replace("Table S2", "")), prose
