"""Runs `check_wheels` as a user would, for the wiring check's rostests."""
import json
import os
import subprocess
import sys

import rospkg

TOOL = os.path.join(rospkg.RosPack().get_path('omni_control'), 'scripts', 'check_wheels')


def run_check(*args, timeout=120):
    """(exit code, findings) of `check_wheels ARGS --json`; AssertionError when it printed no JSON."""
    run = subprocess.run([sys.executable, TOOL, '--json'] + list(args), capture_output=True, text=True,
                         timeout=timeout)
    try:
        return run.returncode, json.loads(run.stdout)
    except ValueError:
        raise AssertionError('check_wheels printed no JSON (exit %d): %s %s' % (run.returncode, run.stdout,
                                                                                run.stderr))
