#!/usr/bin/python3
"""Generates the private subpackage skeletonlab._proto of the Python client
from the API's .proto files (proto/skeletonlab/v1/*.proto):

* ``_proto/v1/NAME_pb2.py`` and ``NAME_pb2_grpc.py`` for every file, made by
  protoc and grpc_python_plugin from copies of the files whose imports are
  moved under ``skeletonlab/_proto/``, so that the modules form the package
  skeletonlab._proto.v1 and import each other as such (the proto package
  stays ``skeletonlab.v1``: the messages' full names do not change);
* ``_proto/api_descriptor.py``: the files' FileDescriptorSet with their
  comments (``protoc --include_source_info --include_imports``), which
  skeletonlab.catalog reads for the operations' help texts;
* the two ``__init__.py``.

It is the one recipe for these files: the package build (``pip install
client/python``, through setup.py) and the CMake build (the build tree's
python/ folder, client/python/CMakeLists.txt) both run it, so both make the
same modules. Only the standard library is used.

    generate_proto.py --proto-dir PROTO --out PACKAGE/_proto
                      [--protoc PATH] [--grpc-python-plugin PATH]

protoc and grpc_python_plugin (Debian: protobuf-compiler and
protobuf-compiler-grpc) are taken from the options, else from $PROTOC and
$GRPC_PYTHON_PLUGIN, else from PATH.
"""

import argparse
import glob
import os
import shutil
import subprocess
import sys
import tempfile

__all__ = ["ToolMissing", "GenerationFailed", "find_tool", "proto_files", "generate"]

#: Where the API's files are, relative to the --proto-dir folder.
API_DIR = "skeletonlab/v1"
#: Where their Python modules go, relative to the folder holding the package.
PYTHON_DIR = "skeletonlab/_proto/v1"

_TOOLS = {
    "protoc": ("PROTOC", "protobuf-compiler"),
    "grpc_python_plugin": ("GRPC_PYTHON_PLUGIN", "protobuf-compiler-grpc"),
}

_DESCRIPTOR_MODULE = (
    "# Generated from the .proto files by generate_proto.py: their\n"
    "# FileDescriptorSet with comments, read by skeletonlab.catalog.\n"
    "DESCRIPTOR_SET = bytes.fromhex(\"{hex}\")\n")


class ToolMissing(RuntimeError):
    """protoc or grpc_python_plugin cannot be found."""


class GenerationFailed(RuntimeError):
    """protoc refused the files (its messages are in the exception's text)."""


def find_tool(name, explicit=None):
    """The path of `name` ("protoc" or "grpc_python_plugin"): `explicit`,
    else the environment variable named in _TOOLS, else PATH."""
    variable, package = _TOOLS[name]
    for candidate in (explicit, os.environ.get(variable)):
        if candidate:
            found = shutil.which(candidate)
            if found is None:
                raise ToolMissing(f"{name} {candidate!r} is not an executable file")
            return found
    found = shutil.which(name)
    if found is None:
        raise ToolMissing(
            f"{name} is not on PATH: building the skeletonlab Python package generates its "
            f"protocol modules from proto/*.proto with protoc and grpc_python_plugin. "
            f"Install the Debian packages protobuf-compiler and protobuf-compiler-grpc "
            f"(apt-get install protobuf-compiler protobuf-compiler-grpc), or set "
            f"${variable} to the program's path.")
    return found


def proto_files(proto_dir):
    """The API's .proto files, as paths relative to `proto_dir`
    ("skeletonlab/v1/editing.proto"), sorted by name."""
    pattern = os.path.join(proto_dir, *API_DIR.split("/"), "*.proto")
    files = sorted(f"{API_DIR}/{os.path.basename(p)}" for p in glob.glob(pattern))
    if not files:
        raise GenerationFailed(f"no .proto files in {os.path.join(proto_dir, *API_DIR.split('/'))}")
    return files


def _stage(proto_dir, files, stage):
    """Copies the files to `stage` under skeletonlab/_proto/v1/, their imports
    of skeletonlab/v1/ moved there too; returns the staged relative paths."""
    staged = []
    for rel in files:
        with open(os.path.join(proto_dir, rel), encoding="utf-8") as f:
            text = f.read()
        text = text.replace('import "skeletonlab/v1/', 'import "skeletonlab/_proto/v1/')
        target = rel.replace(f"{API_DIR}/", f"{PYTHON_DIR}/", 1)
        os.makedirs(os.path.join(stage, os.path.dirname(target)), exist_ok=True)
        with open(os.path.join(stage, target), "w", encoding="utf-8") as f:
            f.write(text)
        staged.append(target)
    return staged


def _run(command):
    result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            universal_newlines=True)
    if result.returncode != 0:
        raise GenerationFailed(f"{' '.join(command)} failed ({result.returncode}):\n"
                               f"{result.stdout}")


def _write(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data)


def generate(proto_dir, out_dir, protoc=None, grpc_python_plugin=None):
    """Writes the package skeletonlab._proto into `out_dir` (the folder that
    becomes skeletonlab/_proto) from the .proto files under `proto_dir`;
    returns the paths written. Modules of .proto files that no longer exist
    are removed. Raises ToolMissing or GenerationFailed."""
    proto_dir = os.path.abspath(proto_dir)
    out_dir = os.path.abspath(out_dir)
    protoc = find_tool("protoc", protoc)
    plugin = find_tool("grpc_python_plugin", grpc_python_plugin)
    files = proto_files(proto_dir)
    written = {}
    with tempfile.TemporaryDirectory(prefix="skeletonlab-proto-") as tmp:
        stage = os.path.join(tmp, "stage")
        python_out = os.path.join(tmp, "python")
        os.makedirs(python_out)
        staged = _stage(proto_dir, files, stage)
        _run([protoc, f"--proto_path={stage}", f"--python_out={python_out}",
              f"--grpc_python_out={python_out}",
              f"--plugin=protoc-gen-grpc_python={plugin}", *staged])
        descriptor = os.path.join(tmp, "api.desc")
        _run([protoc, f"--proto_path={proto_dir}", "--include_source_info",
              "--include_imports", f"--descriptor_set_out={descriptor}", *files])
        generated = os.path.join(python_out, *PYTHON_DIR.split("/"))
        for rel in files:
            base = os.path.splitext(os.path.basename(rel))[0]
            for name in (f"{base}_pb2.py", f"{base}_pb2_grpc.py"):
                with open(os.path.join(generated, name), "rb") as f:
                    written[os.path.join("v1", name)] = f.read()
        with open(descriptor, "rb") as f:
            written["api_descriptor.py"] = _DESCRIPTOR_MODULE.format(
                hex=f.read().hex()).encode("ascii")
    written["__init__.py"] = b""
    written[os.path.join("v1", "__init__.py")] = b""

    stale = os.path.join(out_dir, "v1")
    if os.path.isdir(stale):
        for name in os.listdir(stale):
            if name.endswith(".py") and os.path.join("v1", name) not in written:
                os.unlink(os.path.join(stale, name))
    paths = []
    for rel, data in sorted(written.items()):
        path = os.path.join(out_dir, rel)
        _write(path, data)
        paths.append(path)
    return paths


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--proto-dir", required=True,
                        help="the folder holding skeletonlab/v1/*.proto")
    parser.add_argument("--out", required=True,
                        help="the folder to write (it becomes skeletonlab/_proto)")
    parser.add_argument("--protoc", help="protoc (default $PROTOC, else PATH)")
    parser.add_argument("--grpc-python-plugin",
                        help="grpc_python_plugin (default $GRPC_PYTHON_PLUGIN, else PATH)")
    args = parser.parse_args(argv)
    try:
        generate(args.proto_dir, args.out, args.protoc, args.grpc_python_plugin)
    except (ToolMissing, GenerationFailed) as e:
        print(f"generate_proto.py: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
