"""Writing matplotlib figures as PNG files atomically (a temporary file in the same directory,
then a rename), so a failed run never leaves a partial picture. Shared by the tools in python/."""
import os
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def save_png(fig, path, dpi):
    """Write `fig` to `path` (PNG at `dpi`) through a temporary file and a rename; closes `fig`."""
    d = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=".png", dir=d)
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=dpi, format="png")
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give the usual mode
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    finally:
        plt.close(fig)
    return path
