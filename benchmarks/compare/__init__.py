"""Side-by-side comparison of mmpr with the alternatives (issue 7).

- `generator`: the seeded problem set, written as YAML scenarios to benchmarks/problems/;
- `contenders`: mmpr (warm and cold), the same NLP with scipy SLSQP, a straight line in
  joint space timed by Ruckig, OMPL RRTConnect + shortcut + Ruckig;
- `runner`: runs every contender on every problem and writes the Markdown table.

Run it with `benchmarks/compare_bench.py` (see its docstring).
"""
