"""The closed-form jerk-limited rest-to-rest time is Ruckig's time-optimal duration."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from ruckig import InputParameter, Result, Ruckig, RuckigError, Trajectory

from planner.search.timing import one_dof_time


def ruckig_time(d: float, v: float, a: float, j: float) -> float | None:
    inp = InputParameter(1)
    inp.current_position, inp.target_position = [0.0], [d]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [v], [a], [j]
    traj = Trajectory(1)
    try:
        return traj.duration if Ruckig(1).calculate(inp, traj) == Result.Working else None
    except RuckigError:  # Ruckig 0.19 raises exactly on some profile-type boundaries
        return None


@settings(max_examples=400, deadline=None)
@given(d=st.floats(1e-6, 20.0), v=st.floats(0.05, 5.0), a=st.floats(0.2, 50.0), j=st.floats(1.0, 2000.0),
       sign=st.sampled_from([1.0, -1.0]))
def test_closed_form_equals_ruckig(d, v, a, j, sign):
    ref = ruckig_time(sign * d, v, a, j)
    if ref is None:
        return
    assert one_dof_time(sign * d, v, a, j) == np.float64(ref) or abs(one_dof_time(sign * d, v, a, j) - ref) <= 1e-9 * ref


def test_each_profile_type_is_met():
    # cruise at v_max, hold a_max, jerk only (a_max reachable), and the two with v j < a^2
    for d, v, a, j in ((2.0, 1.0, 5.0, 50.0), (0.3, 1.0, 5.0, 50.0), (0.01, 1.0, 5.0, 50.0),
                       (2.0, 0.2, 5.0, 50.0), (0.01, 0.2, 5.0, 50.0)):
        assert abs(one_dof_time(d, v, a, j) - ruckig_time(d, v, a, j)) <= 1e-9
    assert one_dof_time(0.0, 1.0, 5.0, 50.0) == 0.0
