"""Which fatrop instance a solve gets: one per bound pattern (planner.optimiser.stages)."""

import numpy as np

from planner.optimiser.nlp import LazyCache
from planner.optimiser.stages import bound_pattern


def _args(lbx, ubx, lbg=(0.0,), ubg=(0.0,)):
    return {"lbx": np.array(lbx, float), "ubx": np.array(ubx, float),
            "lbg": np.array(lbg, float), "ubg": np.array(ubg, float)}


def test_the_pattern_is_which_bounds_are_infinite_or_fixed_not_their_values():
    base = bound_pattern(_args([-1.0, -np.inf, 2.0], [1.0, np.inf, 2.0]))
    assert bound_pattern(_args([-5.0, -np.inf, 7.0], [3.0, np.inf, 7.0])) == base  # other values
    assert bound_pattern(_args([-1.0, -2.0, 2.0], [1.0, np.inf, 2.0])) != base  # a bound made finite
    assert bound_pattern(_args([-1.0, -np.inf, 2.0], [1.0, np.inf, 3.0])) != base  # no longer fixed
    assert bound_pattern(_args([-1.0, -np.inf, 2.0], [1.0, np.inf, 2.0], [0.0], [np.inf])) != base  # a row
    # the same flags in arrays of other lengths are other patterns
    assert bound_pattern(_args([-1.0, -np.inf, 2.0, 0.0], [1.0, np.inf, 2.0, 1.0])) != base


def test_a_bounded_cache_drops_the_oldest_and_builds_each_key_once():
    cache, built = LazyCache(2), []

    def make(k):
        return lambda: built.append(k) or k

    assert [cache.get(k, make(k)) for k in "aab"] == ["a", "a", "b"]
    cache.get("c", make("c"))  # drops a
    cache.get("b", make("b"))
    cache.get("a", make("a"))  # built again
    assert built == ["a", "b", "c", "a"]
