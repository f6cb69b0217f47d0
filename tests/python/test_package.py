"""The package installs on its own: `pip install client/python` into a fresh
virtual environment (with the distribution's packages, no network) builds
the protocol modules from proto/ and gives a working package, with which an
example of client/python/examples runs against a real server from a folder
outside the source and build trees; `pip wheel` makes the same modules as the
build tree; a missing protoc is named with its Debian package.
"""

import os
import shutil
import subprocess
import tempfile
import zipfile

import pytest

from conftest import data_path, examples_dir

SYSTEM_PYTHON = "/usr/bin/python3"
_PIP_OPTIONS = ["--no-build-isolation", "--no-deps", "--no-index", "--no-cache-dir",
                "--disable-pip-version-check", "--no-input"]


def _source_dir():
    """The repository: examples_dir() is its client/python/examples."""
    return os.path.abspath(os.path.join(examples_dir(), os.pardir, os.pardir, os.pardir))


def _package_dir():
    return os.path.join(_source_dir(), "client", "python")


def _build_python_dir():
    value = os.environ.get("SKELETONLAB_PYTHON_DIR")
    if not value:
        pytest.fail("SKELETONLAB_PYTHON_DIR is not set; run these tests through ctest")
    return value


def _clean_env(**extra):
    """The environment without anything that points Python at the build tree."""
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONPATH", "PYTHONHOME", "PIP_INDEX_URL", "PIP_EXTRA_INDEX_URL")}
    env.update(extra)
    return env


def _run(command, cwd, env=None, timeout=600):
    result = subprocess.run(command, cwd=cwd, env=env if env is not None else _clean_env(),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            universal_newlines=True, timeout=timeout)
    return result


def _outside_the_trees(path):
    path = os.path.realpath(path)
    for tree in (_source_dir(), os.path.dirname(os.path.realpath(_build_python_dir()))):
        tree = os.path.realpath(tree)
        assert os.path.commonpath([path, tree]) != tree, f"{path} is inside {tree}"


@pytest.fixture(scope="module")
def workdir():
    path = tempfile.mkdtemp(prefix="skeletonlab-package-")
    _outside_the_trees(path)
    yield path
    shutil.rmtree(path, ignore_errors=True)


@pytest.fixture(scope="module")
def venv(workdir):
    """A fresh virtual environment seeing the system's packages, with the
    package installed from client/python; returns its python."""
    env_dir = os.path.join(workdir, "env")
    made = _run([SYSTEM_PYTHON, "-m", "venv", "--system-site-packages", env_dir], workdir)
    assert made.returncode == 0, made.stderr
    python = os.path.join(env_dir, "bin", "python")
    installed = _run([python, "-m", "pip", "install", *_PIP_OPTIONS, _package_dir()], workdir)
    assert installed.returncode == 0, f"{installed.stdout}\n{installed.stderr}"
    return python


def test_the_installed_package_is_the_venvs(venv, workdir):
    code = ("import skeletonlab, skeletonlab._proto.v1.editing_pb2 as e, "
            "skeletonlab._proto.api_descriptor as d; "
            "print(skeletonlab.__file__); print(skeletonlab.__version__); "
            "print('would_be_revision' in e.ApplyCommandsResponse.DESCRIPTOR.fields_by_name); "
            "print(len(d.DESCRIPTOR_SET) > 1000); print(len(skeletonlab.FORMATS))")
    result = _run([venv, "-c", code], workdir)
    assert result.returncode == 0, result.stderr
    path, version, new_field, descriptor, formats = result.stdout.split()
    env_dir = os.path.dirname(os.path.dirname(venv))
    assert os.path.realpath(path).startswith(os.path.realpath(env_dir) + os.sep), path
    assert version == "0.1.0"
    assert new_field == "True" and descriptor == "True" and int(formats) >= 7
    shown = _run([venv, "-m", "pip", "show", "skeletonlab"], workdir)
    assert shown.returncode == 0 and "Name: skeletonlab" in shown.stdout
    assert "Requires: grpcio, protobuf" in shown.stdout


def test_an_example_runs_with_the_installed_package(server, venv, workdir):
    run_dir = os.path.join(workdir, "run")
    folder = os.path.join(run_dir, "in")
    os.makedirs(folder)
    shutil.copy(os.path.join(examples_dir(), "clean_folder.py"), run_dir)
    for name in ("dino.skel", "neuron.swc"):
        shutil.copy(data_path("skeletons", name), folder)
    result = _run([venv, "clean_folder.py", "in", "--out", "out", "--count", "5"], run_dir,
                  env=_clean_env(SKELETONLAB_SERVER=server.address))
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert lines[-1] == "2 of 2 files cleaned", result.stdout
    assert lines[0].startswith("dino.skel: ") and "written to out/dino.skel" in lines[0]
    assert lines[1].startswith("neuron.swc: 847 -> "), lines[1]
    assert sorted(os.listdir(os.path.join(run_dir, "out"))) == ["dino.skel", "neuron.swc"]
    with open(os.path.join(run_dir, "out", "neuron.swc")) as f:
        assert f.readline().startswith("#")  # the SWC header survives


def test_pip_wheel_makes_the_build_trees_modules(workdir):
    wheels = os.path.join(workdir, "wheels")
    result = _run([SYSTEM_PYTHON, "-m", "pip", "wheel", *_PIP_OPTIONS, "-w", wheels,
                   _package_dir()], workdir)
    assert result.returncode == 0, f"{result.stdout}\n{result.stderr}"
    (wheel,) = [f for f in os.listdir(wheels) if f.endswith(".whl")]
    assert wheel.startswith("skeletonlab-0.1.0-py3-none-any")
    build_package = os.path.join(_build_python_dir(), "skeletonlab")
    with zipfile.ZipFile(os.path.join(wheels, wheel)) as z:
        names = {n for n in z.namelist() if n.startswith("skeletonlab/")}
        generated = sorted(n for n in names if n.startswith("skeletonlab/_proto/"))
        protos = sorted(f[:-len(".proto")] for f in
                        os.listdir(os.path.join(_source_dir(), "proto", "skeletonlab", "v1"))
                        if f.endswith(".proto"))
        expected = ["skeletonlab/_proto/__init__.py", "skeletonlab/_proto/api_descriptor.py",
                    "skeletonlab/_proto/v1/__init__.py"]
        expected += [f"skeletonlab/_proto/v1/{p}{s}.py" for p in protos
                     for s in ("_pb2", "_pb2_grpc")]
        assert generated == sorted(expected)
        handwritten = sorted(n for n in names if n not in generated)
        assert handwritten == sorted(
            f"skeletonlab/{f}" for f in os.listdir(os.path.join(_package_dir(), "skeletonlab"))
            if f.endswith(".py"))
        # The same bytes as the CMake build's package: one generator for both.
        for name in sorted(names):
            with open(os.path.join(build_package, name[len("skeletonlab/"):]), "rb") as f:
                assert z.read(name) == f.read(), name


def test_a_missing_protoc_is_named_with_its_package(workdir):
    tools = os.path.join(workdir, "no-protoc")
    os.makedirs(tools, exist_ok=True)
    env = _clean_env(PATH=tools)
    env.pop("PROTOC", None)
    result = _run([SYSTEM_PYTHON, "-m", "pip", "wheel", *_PIP_OPTIONS, "-w",
                   os.path.join(workdir, "never"), _package_dir()], workdir, env=env)
    assert result.returncode != 0
    output = result.stdout + result.stderr
    assert "protoc is not on PATH" in output, output
    assert "protobuf-compiler" in output and "protobuf-compiler-grpc" in output
    assert not os.path.exists(os.path.join(workdir, "never")) or \
        not os.listdir(os.path.join(workdir, "never"))


def test_the_package_does_not_import_numpy(venv, workdir):
    result = _run([venv, "-c", "import sys, skeletonlab; print('numpy' in sys.modules)"],
                  workdir)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "False"

