#!/usr/bin/python3
"""Cleans every skeleton file in a folder, one batch per file:

    clean_folder.py FOLDER [--out OUTDIR] [--count 8] [--scale 1.0] [--server ADDR]

Each file is imported, then spurious branches are removed and every branch is
resampled in one batch (one revision, one undo step), and the result is
exported into OUTDIR (default FOLDER/clean) in the file's own format. Files
the server refuses are reported and skipped; the exit status is 1 when any
was refused.
"""

import argparse
import os
import sys

import skeletonlab

SKELETON_EXTENSIONS = (".skel", ".cg", ".cgr", ".cskel", ".swc", ".obj", ".json",
                       ".polylines", ".cgal")


def clean(client, path, out_dir, count, scale):
    """Imports, cleans and exports one file; returns a line for the log."""
    with client.import_file(path) as doc:
        before = len(doc.nodes)
        with doc.batch() as batch:
            doc.remove_spurious(scale=scale)
            doc.resample(all=True, count=count)
        removed = batch.result.reports[0].branches
        target = os.path.join(out_dir, os.path.basename(path))
        doc.export(target, format=doc.import_report.format)
        return (f"{os.path.basename(path)}: {before} -> {len(doc.nodes)} nodes, "
                f"{len(removed)} spurious branches removed, revision "
                f"{batch.result.revision}, written to {target}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder")
    parser.add_argument("--out", help="output folder (default FOLDER/clean)")
    parser.add_argument("--count", type=int, default=8, help="nodes per branch (default 8)")
    parser.add_argument("--scale", type=float, default=1.0,
                        help="remove-spurious scale (default 1.0)")
    parser.add_argument("--server", help="host:port (default $SKELETONLAB_SERVER)")
    parser.add_argument("--token", help="access token (default $SKELETONLAB_TOKEN)")
    args = parser.parse_args(argv)
    out_dir = args.out or os.path.join(args.folder, "clean")
    os.makedirs(out_dir, exist_ok=True)
    files = sorted(f for f in os.listdir(args.folder)
                   if f.lower().endswith(SKELETON_EXTENSIONS)
                   and os.path.isfile(os.path.join(args.folder, f)))
    refused = 0
    with skeletonlab.connect(args.server, token=args.token) as client:
        for name in files:
            try:
                print(clean(client, os.path.join(args.folder, name), out_dir, args.count,
                            args.scale), flush=True)
            except skeletonlab.Error as e:
                refused += 1
                print(f"{name}: refused: {e}", file=sys.stderr, flush=True)
    print(f"{len(files) - refused} of {len(files)} files cleaned")
    return 1 if refused else 0


if __name__ == "__main__":
    sys.exit(main())
