#!/usr/bin/python3
"""The README's import figure: a 1 000 000-node SWC (make_swc.py, 44 MB)
imported through a real skeletonlab-server with the CLI, three times, each
into a new server on a new data directory. Prints, per run, the CLI's wall
clock and the server's resident memory the import added (VmRSS 1.5 s after
the reply, less VmRSS before it), then the ranges and one JSON line. Each run
starts after sync(2), with nothing left to write back.

It is a benchmark, not a test: it asserts nothing.

    /usr/bin/python3 tests/bench/import_bench.py [--nodes N] [--runs R]
        [--server build/server/skeletonlab-server] [--cli build/client/cli/skeletonlab]
"""
import argparse
import json
import os
import socket
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def rss_kib(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return 0


def wait_listening(port, proc, seconds=30):
    end = time.time() + seconds
    while time.time() < end:
        if proc.poll() is not None:
            sys.exit("the server exited at start")
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.05)
    sys.exit("the server did not start listening")


def one_run(args, swc, nodes):
    # What earlier runs (and the file's generation) wrote is on disk first, so
    # that no write-back runs beside this one.
    os.sync()
    with tempfile.TemporaryDirectory(prefix="skeletonlab-import-bench-") as data:
        port = free_port()
        server = subprocess.Popen(
            [args.server, "--listen", f"127.0.0.1:{port}", "--data-dir", data,
             "--log-level", "warning"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            wait_listening(port, server)
            time.sleep(0.5)
            before = rss_kib(server.pid)
            t0 = time.monotonic()
            out = subprocess.run(
                [args.cli, "--server", f"127.0.0.1:{port}", "--json", "import", swc],
                capture_output=True, text=True)
            wall = time.monotonic() - t0
            if out.returncode != 0:
                sys.exit("import failed: " + out.stderr)
            time.sleep(1.5)
            after = rss_kib(server.pid)
        finally:
            server.terminate()
            server.wait(timeout=60)
        return wall, (after - before) * 1024.0 / nodes


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--nodes", type=int, default=1000000)
    p.add_argument("--runs", type=int, default=3)
    p.add_argument("--server", default=os.path.join(ROOT, "build/server/skeletonlab-server"))
    p.add_argument("--cli", default=os.path.join(ROOT, "build/client/cli/skeletonlab"))
    args = p.parse_args()
    with tempfile.TemporaryDirectory(prefix="skeletonlab-import-swc-") as tmp:
        swc = os.path.join(tmp, "big.swc")
        subprocess.run([sys.executable, os.path.join(HERE, "make_swc.py"), swc, str(args.nodes)],
                       check=True)
        mb = os.path.getsize(swc) / 1e6
        walls, per_node = [], []
        for i in range(args.runs):
            wall, b = one_run(args, swc, args.nodes)
            walls.append(wall)
            per_node.append(b)
            print(f"run {i + 1}: import of {args.nodes} nodes ({mb:.1f} MB) {wall:.2f} s wall, "
                  f"server memory added {b:.0f} B per node")
    print(f"import wall {min(walls):.2f}-{max(walls):.2f} s (target < 1 s), "
          f"memory {min(per_node):.0f}-{max(per_node):.0f} B per node (target < 200)")
    print(json.dumps({"nodes": args.nodes, "file_mb": round(mb, 1),
                      "import_wall_s": [round(w, 3) for w in walls],
                      "memory_bytes_per_node": [round(b, 1) for b in per_node]}))


if __name__ == "__main__":
    main()
