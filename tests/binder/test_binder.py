"""Binder's build of the compendium: the Dockerfile repo2docker would build, and its install step run for real.

No container engine is needed: ``repo2docker --no-build --debug`` prints the
Dockerfile it would build, and the one install step the repository adds to it,
``.binder/postBuild``, is run here against a fresh virtual environment standing
in for the image's kernel environment. repo2docker itself lives in a throwaway
virtual environment under build/binder/, so that it never enters
environment.txt. Run with ``make binder-test`` (it needs the package index).

Checks: the image's Python minor version is the one environment.txt was
frozen with; the only install step is postBuild, which installs exactly the
pins (``--no-deps``, every pin ``==``, and the pins closed under their
dependencies, so nothing unpinned can be resolved) and the package, editable;
the server started from that environment opens ``/lab/tree/notebooks``, which
lists the notebooks, and writes a notebook saved through it as ``make notebooks``
writes it (the save hook of tests/tools/lab_config.py).
"""
from __future__ import annotations

import json
import os
import re
import secrets
import shutil
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BUILD = ROOT / "build" / "binder"
BINDER = ROOT / ".binder"
#: the release these checks were written against; a new one may change the Dockerfile it prints
REPO2DOCKER = "jupyter-repo2docker==2026.4.0"
PIP = ["-m", "pip", "--disable-pip-version-check", "--quiet"]
PIN = re.compile(r"^([A-Za-z0-9][A-Za-z0-9._-]*)==([A-Za-z0-9.+!_-]+)$")
#: seconds the stand-in server may take to answer (two shared cores)
START_TIMEOUT = 120


def _canonical(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def _pins() -> dict[str, str]:
    pins = {}
    for line in (ROOT / "environment.txt").read_text().splitlines():
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        match = PIN.match(line)
        assert match, f"environment.txt: {line!r} is not an exact pin name==version"
        pins[_canonical(match.group(1))] = match.group(2)
    return pins


def _frozen_python() -> str:
    text = (ROOT / "environment.txt").read_text()
    match = re.search(r"^# frozen with Python (\d+\.\d+)\s*$", text, re.M)
    assert match, "environment.txt must record the Python version it was frozen with"
    return match.group(1)


def _python3() -> str:
    """The base interpreter behind this run (the one `make env` built .venv from), not .venv's wrapper."""
    return getattr(sys, "_base_executable", None) or shutil.which("python3")


def _venv(path: Path) -> Path:
    if path.exists():
        shutil.rmtree(path)
    subprocess.run([_python3(), "-m", "venv", str(path)], check=True)
    return path / "bin" / "python"


@pytest.fixture(scope="module")
def dockerfile() -> str:
    BUILD.mkdir(parents=True, exist_ok=True)
    python = BUILD / "repo2docker" / "bin" / "python"
    marker = BUILD / "repo2docker" / "installed.txt"
    if not (marker.exists() and marker.read_text() == REPO2DOCKER):
        python = _venv(BUILD / "repo2docker")
        subprocess.run([str(python), *PIP, "install", REPO2DOCKER], check=True)
        marker.write_text(REPO2DOCKER)
    # Binder's user; without it repo2docker takes the caller's uid, root on CI
    out = subprocess.run([str(python.parent / "repo2docker"), "--no-build", "--debug", "--user-id", "1000",
                          "--user-name", "jovyan", str(ROOT)], capture_output=True, text=True, check=True,
                         cwd=BUILD)
    text = out.stdout + out.stderr
    (BUILD / "Dockerfile.txt").write_text(text)
    assert "FROM " in text, f"repo2docker printed no Dockerfile:\n{text[-3000:]}"
    return text


def _run_lines(dockerfile: str) -> list[str]:
    """The Dockerfile's RUN instructions after the repository is copied in, continuation lines joined."""
    after = dockerfile.split("COPY --chown=1000:1000 src/ ${REPO_DIR}/", 1)
    assert len(after) == 2, "the Dockerfile does not copy the repository into ${REPO_DIR}"
    joined = re.sub(r"\\\n\s*", " ", after[1])
    return [line[4:].strip() for line in joined.splitlines() if line.startswith("RUN ")]


def test_python_version_is_the_pins(dockerfile):
    frozen = _frozen_python()
    assert (BINDER / "runtime.txt").read_text().strip() == f"python-{frozen}"
    built = re.findall(r"Building conda environment for python=(\d+\.\d+)", dockerfile)
    assert built == [frozen], f"repo2docker builds Python {built}, environment.txt was frozen with {frozen}"
    # repo2docker names the copied lock file with '.' as -2e and '-' as -2d
    lock = f"environment.py-{frozen}-linux-64.lock".replace("-", "-2d").replace(".", "-2e")
    assert lock in dockerfile, "the base environment's lock file is not the one of the pins' Python"


def test_only_postbuild_installs_and_it_installs_exactly_the_pins(dockerfile):
    # repo2docker's other install routes would resolve versions of their own
    for name in ("requirements.txt", "requirements3.txt", "environment.yml", "Pipfile", "setup.py",
                 "install.R", "apt.txt"):
        assert not (BINDER / name).exists(), f".binder/{name} would add an install step of its own"
    assert "pip install --no-cache-dir ." not in dockerfile, "repo2docker installs the package unpinned"
    runs = _run_lines(dockerfile)
    assert runs == ["chmod +x .binder/postBuild", "./.binder/postBuild"], runs

    installs = [line for line in (BINDER / "postBuild").read_text().splitlines()
                if re.search(r"\binstall\b", line) and not line.lstrip().startswith("#")]
    assert installs, "postBuild installs nothing"
    targets = []
    for line in installs:
        assert line.startswith("$pip install "), f"postBuild: {line!r} is not an install into the kernel env"
        assert "--no-deps" in line.split(), f"postBuild: {line!r} may resolve unpinned dependencies"
        targets.append(" ".join(word for word in line.split()[2:] if not word.startswith("--")))
    assert targets == ["-r environment.txt", "-e ."], targets


def test_pins_are_closed_under_their_dependencies():
    """With --no-deps, a pin whose dependency is not pinned would leave the image broken: none is."""
    from importlib import metadata

    from packaging.requirements import Requirement

    pins = _pins()
    missing = {}
    for name in pins:
        dist = metadata.distribution(name)
        assert dist.version == pins[name], f"{name}: .venv has {dist.version}, environment.txt pins {pins[name]}"
        for spec in dist.requires or []:
            req = Requirement(spec)
            if req.marker is not None and not req.marker.evaluate({"extra": ""}):
                continue
            if _canonical(req.name) not in pins:
                missing.setdefault(name, []).append(req.name)
    import tomllib

    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    for spec in project["dependencies"]:
        if _canonical(Requirement(spec).name) not in pins:
            missing.setdefault("backpack", []).append(spec)
    assert not missing, f"dependencies outside environment.txt: {missing}"


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def image_env(dockerfile):
    """A copy of the repository and a fresh environment with .binder/postBuild run on them, as the image does."""
    prefix = BUILD / "kernel"
    python = _venv(prefix)
    # the repository as a clone has it: no build/, .venv/ or egg-info
    repo = BUILD / "repo"
    if repo.exists():
        shutil.rmtree(repo)
    shutil.copytree(ROOT, repo, ignore=shutil.ignore_patterns(".venv", "build", ".git", "*.egg-info",
                                                              "__pycache__"))
    env = {**os.environ, "KERNEL_PYTHON_PREFIX": str(prefix), "NB_PYTHON_PREFIX": str(prefix),
           "PIP_DISABLE_PIP_VERSION_CHECK": "1"}
    subprocess.run(["./.binder/postBuild"], cwd=repo, env=env, check=True)
    return python, repo, env


def test_postbuild_installs_exactly_the_pins_and_the_package(image_env):
    python, repo, env = image_env
    listing = subprocess.run([str(python), "-m", "pip", "list", "--format=json"], capture_output=True,
                             text=True, check=True, env=env).stdout
    installed = {_canonical(p["name"]): p["version"] for p in json.loads(listing)}
    assert installed.pop("backpack") == "0.1.0"
    installed.pop("pip")  # the environment's own installer, as in the image
    assert installed == _pins(), "the environment is not exactly environment.txt"
    where = subprocess.run([str(python), "-c", "import backpack; print(backpack.__file__)"],
                           capture_output=True, text=True, check=True, cwd=BUILD).stdout.strip()
    assert Path(where).resolve() == (repo / "backpack" / "__init__.py").resolve(), "the package is not editable"


@pytest.mark.parametrize("app", ["server", "lab"])
def test_default_url_opens_the_notebooks(image_env, app):
    """Binder's single-user server is a Jupyter Server; `jupyter lab` is what a reader types in the image."""
    python, repo, env = image_env
    port, token = _free_port(), secrets.token_hex(16)
    home = BUILD / f"home-{app}"
    home.mkdir(exist_ok=True)
    server_env = {**env, "HOME": str(home), "JUPYTER_CONFIG_DIR": str(home / "config"),
                  "JUPYTER_DATA_DIR": str(home / "data"), "JUPYTER_RUNTIME_DIR": str(home / "runtime"),
                  "JUPYTER_PLATFORM_DIRS": "1"}
    cmd = [str(python.parent / "jupyter"), app, "--no-browser", "--ServerApp.ip=127.0.0.1",
           f"--ServerApp.port={port}", "--ServerApp.port_retries=0", f"--IdentityProvider.token={token}"]
    if os.geteuid() == 0:
        cmd.append("--allow-root")  # CI runs as root, in a throwaway clone
    log_path = BUILD / f"{app}.log"
    log = open(log_path, "w")
    proc = subprocess.Popen(cmd, cwd=repo, env=server_env, stdout=log, stderr=subprocess.STDOUT,
                            stdin=subprocess.DEVNULL, start_new_session=True)
    base = f"http://127.0.0.1:{port}"
    opener = urllib.request.build_opener(_NoRedirect)
    try:
        deadline, location = time.monotonic() + START_TIMEOUT, None
        while time.monotonic() < deadline and location is None:
            assert proc.poll() is None, log_path.read_text()[-3000:]
            try:
                with opener.open(f"{base}/?token={token}", timeout=5) as response:
                    location = f"(no redirect: HTTP {response.status})"
            except urllib.error.HTTPError as answer:  # a redirect, as this opener does not follow it
                location = answer.headers.get("Location") or f"(no redirect: HTTP {answer.code})"
            except (urllib.error.URLError, ConnectionError, TimeoutError):
                time.sleep(0.5)
        assert location is not None, f"the server did not answer; see {log_path}"
        assert location.split("?")[0] == "/lab/tree/notebooks", f"the default URL is {location}"
        with urllib.request.urlopen(f"{base}/lab/tree/notebooks?token={token}", timeout=30) as response:
            assert response.status == 200 and b"JupyterLab" in response.read()
        with urllib.request.urlopen(f"{base}/api/contents/notebooks?token={token}", timeout=30) as response:
            listing = json.load(response)
        names = sorted(item["name"] for item in listing["content"] if item["type"] == "notebook")
        assert names == sorted(p.name for p in (ROOT / "notebooks").glob("*.ipynb")), names
        _save_leaves_the_notebook_as_committed(base, token, repo)
    finally:
        try:
            urllib.request.urlopen(urllib.request.Request(
                f"{base}/api/shutdown", method="POST", headers={"Authorization": f"token {token}"}),
                timeout=10).close()
        except (urllib.error.URLError, ConnectionError, TimeoutError):
            pass
        try:
            proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, 9)
            proc.wait(timeout=10)
        log.close()


def _save_leaves_the_notebook_as_committed(base, token, repo):
    """The explorer saved through the server, with what a session adds, is written as committed (lab_config.py)."""
    committed = ROOT / "notebooks" / "06_explorer.ipynb"
    notebook = json.loads(committed.read_text())
    # what a JupyterLab session adds: cell timings, the widgets' state, random widget ids, another display name
    notebook["metadata"]["widgets"] = {"application/vnd.jupyter.widget-state+json": {"state": {}, "version_major": 2,
                                                                                      "version_minor": 0}}
    notebook["metadata"]["kernelspec"]["display_name"] = "a session's kernel"
    for cell in notebook["cells"]:
        if cell["cell_type"] == "code":
            cell["metadata"]["execution"] = {"iopub.execute_input": "2026-01-01T00:00:00.000000Z"}
            for output in cell.get("outputs", []):
                view = output.get("data", {}).get("application/vnd.jupyter.widget-view+json")
                if isinstance(view, dict):
                    view["model_id"] = secrets.token_hex(16)
    name = "saved_in_binder.ipynb"
    body = json.dumps({"type": "notebook", "format": "json", "content": notebook}).encode()
    request = urllib.request.Request(f"{base}/api/contents/notebooks/{name}", data=body, method="PUT",
                                     headers={"Authorization": f"token {token}", "Content-Type": "application/json"})
    urllib.request.urlopen(request, timeout=30).close()
    saved = repo / "notebooks" / name
    try:
        assert saved.read_bytes() == committed.read_bytes(), \
            "a notebook saved in the Binder image is not written as committed (the save hook is not loaded)"
    finally:
        saved.unlink(missing_ok=True)


class _NoRedirect(urllib.request.HTTPRedirectHandler):
    def redirect_request(self, *args, **kwargs):
        return None
