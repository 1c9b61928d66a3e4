"""The package installs into a clean virtualenv, editable and not, as unn_rl.envs / unn_rl.modules."""
import os
import subprocess
import sys
import sysconfig

import pytest

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _clean_venv(path) -> str:
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(path)], check=True)
    python = os.path.join(path, "bin", "python")
    site = subprocess.run(
        [python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        check=True, capture_output=True, text=True,
    ).stdout.strip()
    # The dependencies (torch, mujoco, ...) and pip come from the test's own environment, appended
    # after the clean venv's site-packages, so the freshly installed unn_rl is the one imported.
    with open(os.path.join(site, "_test_dependencies.pth"), "w") as f:
        f.write(sysconfig.get_paths()["purelib"] + "\n")
    return python


@pytest.mark.slow
@pytest.mark.parametrize("editable", [False, True], ids=["wheel", "editable"])
def test_clean_install_imports_subpackages(tmp_path, editable):
    python = _clean_venv(tmp_path / "venv")
    install = [python, "-m", "pip", "install", "-q", "--no-deps", "--no-build-isolation"]
    subprocess.run(install + (["-e", REPO] if editable else [REPO]), check=True, cwd=tmp_path,
                   env={**os.environ, "PIP_NO_INDEX": "1"})
    probe = (
        "import importlib.util, unn_rl, unn_rl.envs, unn_rl.modules, unn_rl.conf;"
        "from unn_rl.envs.robot_config import available_robots;"
        "assert 'kuka' in available_robots();"
        "assert importlib.util.find_spec('envs') is None and importlib.util.find_spec('modules') is None;"
        "print(unn_rl.envs.__file__)"
    )
    out = subprocess.run([python, "-c", probe], check=True, cwd=tmp_path, capture_output=True, text=True)
    location = out.stdout.strip()
    if editable:
        assert location == os.path.join(REPO, "envs", "__init__.py")
    else:
        assert location.startswith(str(tmp_path / "venv")), location


def test_source_tree_import_without_install(tmp_path):
    probe = "import unn_rl.envs, unn_rl.modules; print(unn_rl.modules.__file__)"
    out = subprocess.run([sys.executable, "-S", "-c", f"import sys; sys.path.insert(0, {REPO!r}); {probe}"],
                         capture_output=True, text=True, cwd=tmp_path)
    # -S drops site-packages, so only check the mapping when the import got past third-party deps.
    assert out.returncode == 0 and out.stdout.strip() == os.path.join(REPO, "modules", "__init__.py"), out.stderr
