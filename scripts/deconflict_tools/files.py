"""Input and output as every tool does them: bad input is an InputError,
printed as one line on stderr with exit status 2; JSON and numbers are read
with a message naming what was wrong; results are written beside their final
names and renamed into place together, so a failure part way leaves the
folder as it was.
"""
import json
import math
import os
import sys
import tempfile
from pathlib import Path

# The source tree this package sits in (scripts/deconflict_tools/): where the
# tools find the suite's tables, the fuzzing corpus and the test data.
SOURCE_DIR = Path(__file__).resolve().parents[2]


class InputError(Exception):
    """Bad input: its message is the one line printed before exit status 2."""


def fail(program, message):
    print(f"{program}: {message}", file=sys.stderr)
    return 2


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except OSError as e:
        raise InputError(f"{path}: cannot read: {e.strerror}")
    except ValueError as e:
        raise InputError(f"{path}: malformed JSON: {e}")


def number(value, what):
    """A finite float, or InputError naming what was wrong."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{what}: not a number: {value!r}")
    if not math.isfinite(x):
        raise InputError(f"{what}: not a finite number: {value!r}")
    return x


class StagedOutput:
    """Files written beside their final names and renamed into place only by
    commit(), so a failure part way leaves the folder as it was."""

    def __init__(self, folder):
        self.folder = folder
        self.staged = []  # (temporary path, final path)
        self.umask = os.umask(0)
        os.umask(self.umask)

    def path(self, name):
        return os.path.join(self.folder, name)

    def _temporary(self, name):
        fd, tmp = tempfile.mkstemp(prefix="." + name + ".", suffix=".tmp", dir=self.folder)
        os.close(fd)
        # mkstemp makes the file private (0600); the result should get the
        # permissions any new file would.
        os.chmod(tmp, 0o666 & ~self.umask)
        self.staged.append((tmp, self.path(name)))
        return tmp

    def write_text(self, name, text):
        tmp = self._temporary(name)
        with open(tmp, "w") as f:
            f.write(text)

    def save_figure(self, fig, name, dpi=110):
        tmp = self._temporary(name)
        fig.savefig(tmp, format="png", dpi=dpi)
        import matplotlib.pyplot as plt
        plt.close(fig)

    def commit(self):
        for tmp, final in self.staged:
            os.replace(tmp, final)
        self.staged = []

    def discard(self):
        for tmp, _ in self.staged:
            try:
                os.remove(tmp)
            except OSError:
                pass
        self.staged = []
