"""IPython start-up file of the kernels that execute the site's notebooks (scripts/docs
installs it into the profile of IPYTHONDIR=target/docs-ipython).

`%%bash` cells run the whole cell with `bash -e` and write its output at once: IPython's
own `%%bash` forwards output in 100-byte chunks, which myst-nb's merging of stream
outputs turns into broken lines. As with IPython's, a failing command fails the cell,
and so the build.
"""

import subprocess
import sys

from IPython.core.magic import register_cell_magic


@register_cell_magic
def bash(line, cell):
    done = subprocess.run(["bash", "-e", "-c", cell], capture_output=True, text=True)
    sys.stdout.write(done.stdout)
    sys.stdout.flush()
    if done.stderr:
        sys.stderr.write(done.stderr)
        sys.stderr.flush()
    if done.returncode:
        raise subprocess.CalledProcessError(done.returncode, "bash", done.stdout, done.stderr)
