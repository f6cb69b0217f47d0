#!/usr/bin/python3
"""Watches a document and prints who changes what:

    watch_changes.py DOCUMENT [--count N] [--server ADDR]

One line per event: the revision, the author, the operation and the nodes it
added, removed and changed; selections of the users who have the document
open; comments. Stops after N changes (default: never; Ctrl-C ends it).
"""

import argparse
import sys

import skeletonlab


def ids(values, limit=8):
    shown = ",".join(str(v) for v in values[:limit])
    return shown + (f",... ({len(values)})" if len(values) > limit else "")


def describe(event):
    """One line for an event, or None for events not worth a line."""
    if event.kind == "snapshot":
        return (f"{event.document.name}: revision {event.revision}, "
                f"{event.document.nodes} nodes, {event.document.links} links")
    if event.kind == "change":
        d = event.delta
        parts = [f"+{ids(d.added)}" if d.added else "", f"-{ids(d.removed)}" if d.removed else "",
                 f"~{ids(d.changed)}" if d.changed else ""]
        links = len(d.added_links) - len(d.removed_links)
        effect = " ".join(p for p in parts if p) or "no node changed"
        return (f"r{event.revision} {event.time:%H:%M:%S} {event.author} {event.op}: {effect}"
                f"{f' ({links:+d} links)' if links else ''}")
    if event.kind == "presence":
        people = [f"{p.user}[{ids(p.selected_nodes)}]" if p.selected_nodes else p.user
                  for p in event.presence]
        return "present: " + ", ".join(people)
    if event.kind == "comment":
        c = event.comment
        anchor = f"node {c.node}" if c.node is not None else \
            f"branch {c.branch[0]}-{c.branch[1]}" if c.branch else "the document"
        return f"{event.user} {event.action} a comment on {anchor}: {c.text!r}"
    return None


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("document")
    parser.add_argument("--count", type=int, help="stop after this many changes")
    parser.add_argument("--server", help="host:port (default $SKELETONLAB_SERVER)")
    parser.add_argument("--token", help="access token (default $SKELETONLAB_TOKEN)")
    parser.add_argument("--user", help="the user name to watch as")
    args = parser.parse_args(argv)
    changes = 0
    try:
        with skeletonlab.connect(args.server, token=args.token, user=args.user) as client:
            doc = client.open(args.document, live=False)
            with doc.watch(include_skeleton=False) as feed:
                for event in feed:
                    line = describe(event)
                    if line:
                        print(line, flush=True)
                    if event.kind == "change":
                        changes += 1
                        if args.count is not None and changes >= args.count:
                            break
    except KeyboardInterrupt:
        pass
    except skeletonlab.Error as e:
        print(f"watch_changes: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
