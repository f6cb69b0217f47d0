#!/usr/bin/python3
"""Edits a document at random as one user, then checks that its replica
equals the server's document node for node.

Used by test_replica.py, in threads and as a separate process:
    concurrent_editor.py ADDRESS DOCUMENT USER SEED COUNT
"""

import random
import sys

import skeletonlab

# Refusals that concurrent editing legitimately produces (a node another user
# just removed, an undo that conflicts, a branch that changed kind).
EXPECTED = (skeletonlab.NotFound, skeletonlab.FailedPrecondition, skeletonlab.InvalidArgument)


def random_edit(doc, rng):
    state = doc.snapshot()
    ids = sorted(state.nodes)
    links = sorted(state.links)
    node = rng.choice(ids)
    choice = rng.randrange(8)
    if choice == 0:
        return doc.move(nodes=[node], translation=(rng.uniform(-0.1, 0.1), 0.0, 0.05))
    if choice == 1:
        return doc.set_radius(nodes=[node], value=rng.uniform(0.05, 0.2))
    if choice == 2:
        p = state.nodes[node].position
        return doc.add_node(anchor=node, position=(p.x + 0.3, p.y + 0.3, p.z))
    if choice == 3 and links:
        return doc.midpoint(*rng.choice(links))
    if choice == 4:
        leaves = [n for n in ids if len(state.links.neighbors(n)) == 1] if len(ids) < 400 \
            else [node]
        return doc.remove(nodes=[rng.choice(leaves)])
    if choice == 5:
        return doc.undo()
    if choice == 6 and links:
        return doc.resample(branch=rng.choice(links), count=rng.randrange(3, 7))
    with doc.batch():
        doc.move(nodes=[node], translation=(0.0, 0.02, 0.0))
        doc.set_radius(nodes=[node], value=1.01, mode="scale")


def edit(doc, seed, count):
    """Makes `count` random edit attempts; returns (committed, refused):
    committed counts the attempts that made a revision."""
    rng = random.Random(seed)
    committed = refused = 0
    for _ in range(count):
        try:
            result = random_edit(doc, rng)
            # A result whose delta is empty (a resample that changes nothing)
            # commits no revision; the batch returns nothing and always does.
            if getattr(result, "committed", True):
                committed += 1
        except EXPECTED:
            refused += 1
    return committed, refused


def replica_matches_server(doc):
    """Once nobody edits any more: does the replica equal the server's document?"""
    doc.sync()
    fresh = doc.skeleton()
    mine = doc.snapshot()
    return (mine.revision == fresh.revision and dict(mine.nodes) == dict(fresh.nodes)
            and set(mine.links) == set(fresh.links))


def main(argv):
    """Edits, prints "done C R", waits for a line on stdin (every other editor
    has finished), then prints "ok" when the replica equals the server's
    document and "differs" otherwise."""
    address, document, user, seed, count = argv[1:6]
    with skeletonlab.connect(address, user=user) as client:
        doc = client.open(document)
        committed, refused = edit(doc, int(seed), int(count))
        print(f"done {committed} {refused}", flush=True)
        sys.stdin.readline()
        same = replica_matches_server(doc)
        print("ok" if same else "differs", flush=True)
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
