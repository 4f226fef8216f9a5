"""`planner.edge.addresses.scheduler_address`: the --scheduler addresses accepted and refused."""

from __future__ import annotations

import pytest

from planner.edge.addresses import scheduler_address


@pytest.mark.parametrize("address", ["tcp://127.0.0.1:8786", "127.0.0.1:8786", "tcp://sched.example.org:1",
                                     "TCP://host:65535", "tcp://[::1]:8786", "localhost:8786"])
def test_tcp_addresses_are_accepted_as_given(address):
    assert scheduler_address(address) == address


@pytest.mark.parametrize("address, message", [
    ("", "empty"), ("   ", "empty"), ("foo", "no port"), ("tcp://foo", "no port"), ("tcp://foo:", "no port"),
    ("tcp://:1", "no host"), ("http://x", "unsupported protocol 'http://'"), ("ucx://x:1", "unsupported protocol"),
    ("inproc://x", "inside one process"), ("inproc://127.0.0.1/1/1", "inside one process"),
    ("tls://x:8786", "certificates"), ("tcp://x:0", "from 1 to 65535"), ("tcp://x:8786/path", "from 1 to 65535"),
    ("tcp://x:http", "from 1 to 65535"), ("tcp://-x:1", "not a host name"), ("tcp://[::1:1", "not a host name"),
    (" tcp://x:1", "spaces"), ("tcp://x:1\n", "spaces"),
])
def test_other_addresses_are_refused_saying_why(address, message):
    with pytest.raises(ValueError, match="expected tcp://HOST:PORT") as info:
        scheduler_address(address)
    assert message in str(info.value)


def test_the_executor_refuses_a_bad_scheduler_before_connecting():
    from planner.edge.executor import Executor
    with pytest.raises(ValueError, match="the address is empty"):
        Executor(scheduler="")
