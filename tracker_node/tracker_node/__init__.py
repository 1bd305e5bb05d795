"""Camera tracking of filaments and tracers into the contract topics (issue 5)."""
