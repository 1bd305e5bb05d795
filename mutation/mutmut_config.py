"""mutmut 2 hook, copied into each work tree by mutation/run.py: mutate only the line ranges
run.py wrote to ``scope.json`` (the engine's force functions; whole files elsewhere), and no
decorator lines."""

import json
from pathlib import Path

_SCOPE = json.loads(Path(__file__).with_name("scope.json").read_text())


def pre_mutation(context):
    # With NUMBA_DISABLE_JIT=1 a decorator is inert, so its mutants (cache=False, a dropped
    # @njit) cannot be judged: not mutated.
    if context.current_source_line.strip().startswith("@"):
        context.skip = True
        return
    ranges = _SCOPE.get(context.filename)
    if ranges is None:
        return
    line = context.current_line_index + 1
    if not any(first <= line <= last for first, last in ranges):
        context.skip = True
