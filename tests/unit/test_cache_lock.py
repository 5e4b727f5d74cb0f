"""``granflow.cache.exclusive``: the lock under which one process compiles a kernel while the
others that want it wait (``granflow.kernels._compiled_stepper``)."""
import subprocess
import sys
import time

import pytest

from granflow.cache import exclusive, fcntl

pytestmark = pytest.mark.skipif(fcntl is None, reason="no fcntl here: the lock is a POSIX one")

TAKE_LOCK = """
import sys, time
from granflow.cache import exclusive
print("started", flush=True)
with exclusive(sys.argv[1]):
    print(time.time(), flush=True)
"""


def test_a_second_process_waits_until_the_lock_is_released(tmp_path):
    path = tmp_path / "kernel.lock"
    with exclusive(path):
        child = subprocess.Popen([sys.executable, "-c", TAKE_LOCK, str(path)], stdout=subprocess.PIPE, text=True)
        assert child.stdout.readline().strip() == "started"
        time.sleep(0.5)  # the child is waiting on the lock by now
        released = time.time()
    taken = float(child.stdout.readline())
    assert child.wait(timeout=30) == 0
    assert taken >= released


def test_the_lock_is_free_again_after_the_block_and_after_an_error(tmp_path):
    path = tmp_path / "kernel.lock"
    with pytest.raises(RuntimeError):
        with exclusive(path):
            raise RuntimeError("compile failed")
    done = subprocess.run([sys.executable, "-c", TAKE_LOCK, str(path)], capture_output=True, text=True, timeout=30)
    assert done.returncode == 0 and len(done.stdout.split()) == 2
