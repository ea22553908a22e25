"""The end of a script check (tests/*.py): each failure on a line of its own and exit 1, or the
check's one line of what passed, and its work folder removed."""
import shutil
import sys


def finish(failures, ok, work=None, show_on_failure=None):
    """Prints each failure as "FAIL: ..." and exits 1 (after `show_on_failure`, the script's
    output, where given), or prints `ok` and removes `work` (where given)."""
    for f in failures:
        print("FAIL:", f)
    if failures:
        if show_on_failure:
            print(show_on_failure)
        sys.exit(1)
    print(ok)
    if work:
        shutil.rmtree(work)
