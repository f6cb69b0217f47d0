"""Builds the skeletonlab package (metadata in pyproject.toml) with its
protocol modules: build_py runs generate_proto.py, which writes the private
subpackage skeletonlab._proto (the protobuf and gRPC modules and the
descriptor set with the .proto comments) from the API's .proto files next to
the hand-written modules, exactly as the CMake build does for the build tree.

The .proto files are taken from $SKELETONLAB_PROTO_DIR, else from proto/
beside this file (a source distribution carries them there), else from the
repository's proto/ folder two levels up. protoc and grpc_python_plugin come
from PATH ($PROTOC and $GRPC_PYTHON_PLUGIN override them); without them the
build stops and says which Debian packages provide them.
"""

import os
import shutil
import sys

from setuptools import setup
from setuptools.command.build_py import build_py
from setuptools.command.sdist import sdist

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import generate_proto  # noqa: E402  (beside this file)


def proto_dir():
    """The folder holding skeletonlab/v1/*.proto."""
    explicit = os.environ.get("SKELETONLAB_PROTO_DIR")
    candidates = [explicit] if explicit else [
        os.path.join(HERE, "proto"), os.path.join(HERE, os.pardir, os.pardir, "proto")]
    for candidate in candidates:
        if os.path.isdir(os.path.join(candidate, *generate_proto.API_DIR.split("/"))):
            return os.path.abspath(candidate)
    raise SystemExit(
        "error: the API's .proto files (skeletonlab/v1/*.proto) are not in "
        f"{' or '.join(os.path.abspath(c) for c in candidates)}: build the package from the "
        "repository's client/python folder, or set SKELETONLAB_PROTO_DIR to its proto/ folder")


def _generate(out_dir):
    try:
        return generate_proto.generate(proto_dir(), out_dir)
    except (generate_proto.ToolMissing, generate_proto.GenerationFailed) as e:
        raise SystemExit(f"error: {e}") from None


class BuildPyWithProto(build_py):
    """build_py, then the protocol modules into skeletonlab/_proto."""

    def run(self):
        super().run()
        if getattr(self, "editable_mode", False):
            # pip install -e: the package is imported from this folder.
            target = os.path.join(HERE, "skeletonlab", "_proto")
        else:
            target = os.path.join(self.build_lib, "skeletonlab", "_proto")
            shutil.rmtree(target, ignore_errors=True)  # nothing stale from an earlier build
        self._proto_outputs = _generate(target)

    def get_outputs(self, include_bytecode=True):
        return super().get_outputs(include_bytecode) + list(getattr(self, "_proto_outputs", []))


class SdistWithProto(sdist):
    """sdist, with the .proto files copied into proto/ so that the source
    distribution builds without the repository."""

    def make_release_tree(self, base_dir, files):
        super().make_release_tree(base_dir, files)
        source = proto_dir()
        for rel in generate_proto.proto_files(source):
            target = os.path.join(base_dir, "proto", rel)
            os.makedirs(os.path.dirname(target), exist_ok=True)
            shutil.copyfile(os.path.join(source, rel), target)


setup(cmdclass={"build_py": BuildPyWithProto, "sdist": SdistWithProto})
