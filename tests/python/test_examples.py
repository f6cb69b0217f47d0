"""The examples in client/python/examples run against a real server."""

import os
import shutil
import subprocess
import sys

import skeletonlab
from conftest import data_path, examples_dir, star_nodes


def run_example(server, name, *args, timeout=600):
    env = dict(os.environ, SKELETONLAB_SERVER=server.address)
    return subprocess.run([sys.executable, os.path.join(examples_dir(), name), *map(str, args)],
                          env=env, capture_output=True, text=True, timeout=timeout)


def test_pipeline(server, client, tmp_path):
    # The paper's octopus (33 104 faces): extraction takes about 3 s here.
    out = tmp_path / "octopus.skel"
    result = run_example(server, "pipeline.py", data_path("meshes", "octopus.off"),
                         "--out", out, "--count", "6")
    assert result.returncode == 0, result.stderr
    steps = [line.split(":")[0] for line in result.stdout.splitlines()
             if not line.startswith(" ")]
    assert steps[1:] == ["extract", "estimate-radii", "remove-spurious", "resample", "check",
                         "export"]
    with client.import_file(out) as doc:
        assert len(doc.nodes) > 10
        assert doc.info().components == 1
        assert all(n.radius > 0 for n in doc.nodes.values())


def test_clean_folder(server, tmp_path):
    folder = tmp_path / "in"
    folder.mkdir()
    for name in ("dino.skel", "cactus.skel", "neuron.swc"):
        shutil.copy(data_path("skeletons", name), folder / name)
    (folder / "broken.cg").write_text("# D:3 NV:2 NE:1\nv 0 0 0\n")
    (folder / "notes.txt").write_text("not a skeleton\n")
    result = run_example(server, "clean_folder.py", folder, "--out", tmp_path / "out",
                         "--count", "5")
    assert result.returncode == 1  # broken.cg was refused
    assert "broken.cg: refused: INVALID_ARGUMENT" in result.stderr
    assert "3 of 4 files cleaned" in result.stdout
    written = sorted(os.listdir(tmp_path / "out"))
    assert written == ["cactus.skel", "dino.skel", "neuron.swc"]
    with skeletonlab.connect(server.address) as c:
        with c.import_file(tmp_path / "out" / "dino.skel") as dino:
            original = c.import_file(data_path("skeletons", "dino.skel"), live=False)
            assert 0 < len(dino.nodes) < original.info().nodes
            assert dino.info().components == 1


def test_watch_changes(server, connect_as):
    nodes, links = star_nodes()
    doc = connect_as("henry").create("watched", nodes=nodes, links=links)
    env = dict(os.environ, SKELETONLAB_SERVER=server.address)
    process = subprocess.Popen(
        [sys.executable, os.path.join(examples_dir(), "watch_changes.py"), doc.id,
         "--count", "3"], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        first = process.stdout.readline()
        assert first.startswith("watched: revision 0, 10 nodes"), first
        doc.move(nodes=[3], translation=(0, 0, 1))
        doc.prune(branch=(5, 6))
        doc.comment("tip looks off", node=9)
        doc.add_node(anchor=9, position=(0, 0, 4))
        out, err = process.communicate(timeout=60)
    finally:
        if process.poll() is None:
            process.kill()
    assert process.returncode == 0, err
    lines = out.splitlines()
    assert any(" henry move: ~3" in line for line in lines), out
    assert any(" henry prune: -6" in line for line in lines), out
    assert any("henry added a comment on node 9: 'tip looks off'" in line for line in lines), out
    assert any(" henry add-node: +10" in line for line in lines), out
