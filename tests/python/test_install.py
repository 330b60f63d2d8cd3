"""The install docs/python.md describes, exactly: a fresh venv on Debian's Python with the system
site packages (NumPy from Debian), `pip install --no-build-isolation <checkout>`, then the
package imported from outside the checkout. The build folder persists (build/python), so this
is incremental after the first build. Offline: pip is told to use no index."""
import os
import subprocess

import pytest

from conftest import ROOT

DEBIAN_PYTHON = "/usr/bin/python3"


@pytest.mark.skipif(not os.path.exists(DEBIAN_PYTHON), reason="no /usr/bin/python3")
def test_pip_install_into_a_fresh_venv(tmp_path):
    venv = tmp_path / "venv"
    subprocess.run([DEBIAN_PYTHON, "-m", "venv", "--system-site-packages", str(venv)], check=True)
    py = venv / "bin" / "python"
    env = dict(os.environ, PIP_NO_INDEX="1", PIP_DISABLE_PIP_VERSION_CHECK="1", CCACHE_BASEDIR=str(ROOT),
               CCACHE_NOHASHDIR="1")
    env.pop("PYTHONPATH", None)
    subprocess.run([str(py), "-m", "pip", "install", "-q", "--no-build-isolation", str(ROOT)], check=True, env=env,
                   cwd=tmp_path, timeout=3600)
    r = subprocess.run([str(py), "-c", "import fingerforge, numpy; print(fingerforge.__version__, fingerforge.__file__)"],
                       check=True, capture_output=True, text=True, cwd=tmp_path, env=env)
    version, where = r.stdout.split()
    assert version == __import__("fingerforge").__version__
    assert where.startswith(str(venv)), where  # the venv's copy, not the checkout's
    stubs = list((venv / "lib").glob("python3*/site-packages/fingerforge/*.pyi"))
    assert stubs and list((venv / "lib").glob("python3*/site-packages/fingerforge/py.typed"))
