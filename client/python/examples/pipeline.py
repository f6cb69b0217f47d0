#!/usr/bin/python3
"""The SkeletonLab paper's pipeline, end to end on one mesh:

  1. extract a curve-skeleton from the mesh (mean-curvature flow),
  2. estimate the radii from the surface,
  3. remove spurious branches,
  4. resample every branch,
  5. check the result,
  6. export it.

    pipeline.py MESH.off [--out FILE.skel] [--count 8] [--server ADDR]

Each step prints what it did and how long it took. Exits 1 when the server
refused a step (the code and message on stderr).
"""

import argparse
import os
import sys
import time

import skeletonlab


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mesh", help="a closed triangle mesh (OFF, OBJ, PLY, STL)")
    parser.add_argument("--out", help="the exported skeleton (default: MESH-skeleton.skel)")
    parser.add_argument("--count", type=int, default=8,
                        help="nodes per branch after resampling, ends included (default 8)")
    parser.add_argument("--server", help="host:port (default $SKELETONLAB_SERVER)")
    parser.add_argument("--token", help="access token (default $SKELETONLAB_TOKEN)")
    args = parser.parse_args(argv)
    out = args.out or os.path.splitext(os.path.basename(args.mesh))[0] + "-skeleton.skel"

    def counted(n, one, many):
        return f"{n} {one if n == 1 else many}"

    def step(title, started):
        print(f"{title} ({time.monotonic() - started:.1f} s)", flush=True)

    def show_progress(p):
        if p.fraction >= 0:
            print(f"  {p.stage}: {100 * p.fraction:.0f}% {p.message}".rstrip(), flush=True)

    try:
        with skeletonlab.connect(args.server, token=args.token) as client:
            t = time.monotonic()
            mesh = client.upload_mesh(args.mesh)
            step(f"mesh {mesh.name}: {mesh.vertices} vertices, {mesh.faces} faces, "
                 f"{'closed' if mesh.closed else 'open'}", t)

            t = time.monotonic()
            doc = client.extract(mesh, progress=show_progress)
            step(f"extract: document {doc.id}, {len(doc.nodes)} nodes, {len(doc.links)} links", t)

            with doc:
                t = time.monotonic()
                r = doc.estimate_radii()
                radii = [n.radius for n in doc.nodes.values()]
                step(f"estimate-radii: {len(r.changed)} radii changed, "
                     f"mean {sum(radii) / len(radii):.4g}", t)

                t = time.monotonic()
                r = doc.remove_spurious()
                step(f"remove-spurious: "
                     f"{counted(len(r.report.branches), 'branch', 'branches')}, "
                     f"{counted(len(r.removed), 'node', 'nodes')} removed", t)

                t = time.monotonic()
                r = doc.resample(all=True, count=args.count)
                step(f"resample: {len(doc.nodes)} nodes, {len(doc.links)} links "
                     f"({len(r.added)} added, {len(r.removed)} removed)", t)

                t = time.monotonic()
                check = doc.check()
                step(f"check: {counted(check.kinds.leaf, 'leaf', 'leaves')}, "
                     f"{counted(check.kinds.branching, 'branching node', 'branching nodes')}, "
                     f"{counted(check.components, 'component', 'components')}, "
                     f"{counted(check.loops, 'loop', 'loops')}, "
                     f"{check.nodes_outside} outside the mesh, "
                     f"{counted(check.spurious_candidates, 'spurious candidate', 'spurious candidates')}"
                     f", total length {check.total_length:.4g}", t)

                t = time.monotonic()
                report = doc.export(out)
                lost = f" (the format cannot hold: {', '.join(report.lost)})" if report.lost \
                    else ""
                step(f"export: {report.path}, {report.nodes} nodes, {report.links} links, "
                     f"revision {report.revision}{lost}", t)
    except skeletonlab.Error as e:
        print(f"pipeline: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
