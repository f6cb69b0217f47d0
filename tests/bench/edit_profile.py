#!/usr/bin/python3
"""Where a one-node move's time goes in the server: the README's breakdown.

Runs the load driver (build/tests/bench/skeletonlab-bench, 10 000-node
documents), records its server with perf (Debian's linux-perf package) while
the driver times its moves, and sorts the server's samples inside the
ApplyCommands handler by stage (the first stage named on a sample's stack
takes it). Samples of the store's applier thread (SQLite, off the reply's
path) are counted apart.

    /usr/bin/python3 tests/bench/edit_profile.py [--build build] [--seconds 4]

It is a benchmark, not a test: it asserts nothing.
"""
import argparse
import collections
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))

# (stage, substrings of frame names), in the order a sample is given to them.
STAGES = [
    ("the commit: the record into the journal (one write)", ["CommitJournal::Append",
                                                           "EncodeCommitRecord",
                                                           "SqliteStore::WriteGroup"]),
    ("the operation (RunCommand: the move, its checks, its delta)", ["skeletonlab::RunCommand"]),
    ("preparing the commit (Document::PrepareCommit)", ["Document::PrepareCommit"]),
    ("the delta converted once (CommitDelta)", ["CommitDelta::CommitDelta"]),
    ("the undo stack rows (UndoStackMirror)", ["UndoStackMirror"]),
    ("applying to memory (Document::Execute)", ["Document::Execute"]),
    ("publishing to watchers (WatchHub)", ["WatchHub::Publish"]),
    ("the rest of DocumentState::ApplyCommands and Persist", ["DocumentState::ApplyCommands",
                                                              "DocumentState::Persist"]),
    ("sending the reply (gRPC, the socket write)", ["InternalBindCall", "sendmsg"]),
    ("the call's admission, access and interruption checks", ["RunOnDocument", "Admit",
                                                              "CallCheck", "Registry::"]),
]
HANDLER = "CallbackUnaryHandler<skeletonlab::v1::ApplyCommandsRequest"
APPLIER = "ApplierLoop"


def stacks(perf_script):
    cur = []
    for line in perf_script.splitlines():
        if not line.strip():
            if cur:
                yield cur
            cur = []
            continue
        if line[0] not in " \t":
            cur = []
            continue
        parts = line.strip().split(None, 1)
        cur.append(parts[1] if len(parts) > 1 else "?")
    if cur:
        yield cur


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--build", default=os.path.join(ROOT, "build"))
    p.add_argument("--seconds", type=float, default=4)
    args = p.parse_args()
    bench = os.path.join(args.build, "tests/bench/skeletonlab-bench")
    server = os.path.join(args.build, "server/skeletonlab-server")
    driver = subprocess.Popen([bench, "--server-binary", server, "--edits", "20000",
                               "--big-nodes", "10000"], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL)
    try:
        pid = None
        for _ in range(100):
            time.sleep(0.05)
            out = subprocess.run(["pgrep", "-P", str(driver.pid), "-f", "skeletonlab-server"],
                                 capture_output=True, text=True).stdout.split()
            if out:
                pid = out[0]
                break
        if pid is None:
            sys.exit("the load driver's server did not start")
        time.sleep(2.0)  # documents created, moves under way
        with tempfile.TemporaryDirectory() as tmp:
            data = os.path.join(tmp, "perf.data")
            subprocess.run(["perf", "record", "-q", "-F", "2000", "--call-graph", "dwarf,16384",
                            "-p", pid, "-o", data, "--", "sleep", str(args.seconds)],
                           check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            script = subprocess.run(["perf", "script", "-i", data, "-F", "comm,tid,ip,sym"],
                                    capture_output=True, text=True).stdout
    finally:
        driver.kill()
        driver.wait()
    counts = collections.Counter()
    handler = applier = 0
    for s in stacks(script):
        if any(APPLIER in f for f in s):
            applier += 1
            continue
        if not any(HANDLER in f for f in s):
            continue
        handler += 1
        stage = "gRPC's own work in the handler (request, reactor, other)"
        for name, keys in STAGES:
            if any(k in f for f in s for k in keys):
                stage = name
                break
        counts[stage] += 1
    if handler == 0:
        sys.exit("no samples in the ApplyCommands handler (is perf allowed to record?)")
    print(f"{handler} samples in the ApplyCommands handler; shares:")
    for name, _ in STAGES + [("gRPC's own work in the handler (request, reactor, other)", [])]:
        print(f"  {100.0 * counts[name] / handler:5.1f} %  {name}")
    print(f"and {applier} samples on the store's applier thread (SQLite, off the reply's path): "
          f"{100.0 * applier / handler:.0f} % of the handler's")


if __name__ == "__main__":
    main()
