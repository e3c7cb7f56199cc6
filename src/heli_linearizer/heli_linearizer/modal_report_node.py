"""``modal_report`` executable. The modal-report node needs the linearizer of a later issue."""
import sys


def main(args=None):
    """Say plainly that the node is not built yet, and exit non-zero."""
    print('heli_linearizer modal_report: not available yet; the modal report comes with the '
          'linearization issue. Use `heli trim` or the `trim` service of `linearizer`.',
          file=sys.stderr)
    return 2
