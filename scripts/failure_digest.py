#!/usr/bin/env python3
"""Prints one short paragraph per failed or errored test case found in the
JUnit XML files under a directory (catkin's build/test_results): the file,
the case and the first lines of its message. CI shows only the tail of a
run's output, so .ci/run prints this last."""
import glob
import os
import sys
import xml.etree.ElementTree as ET


def main(root, limit=600):
    found = 0
    for path in sorted(glob.glob(os.path.join(root, "**", "*.xml"), recursive=True)):
        try:
            tree = ET.parse(path)
        except (ET.ParseError, OSError) as e:
            print("%s: unreadable (%s)" % (os.path.relpath(path, root), e))
            found += 1
            continue
        for case in tree.iter("testcase"):
            for bad in list(case.findall("failure")) + list(case.findall("error")):
                found += 1
                text = (bad.get("message") or "") + "\n" + (bad.text or "")
                text = "\n".join(l for l in text.strip().splitlines() if l.strip())
                print("%s: %s.%s (%s)\n  %s" % (os.path.relpath(path, root), case.get("classname", ""),
                                                case.get("name", ""), bad.tag,
                                                text[:limit].replace("\n", "\n  ")))
    if not found:
        print("no failed test cases in %s" % root)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "build/test_results"))
