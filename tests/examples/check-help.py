#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
"""Every option of every example script explains itself in --help."""

import re
import subprocess
import sys


def options_without_help(script):
    out = subprocess.run([sys.executable, script, "--help"], check=True,
                         capture_output=True, text=True).stdout
    lines = out.splitlines()
    bare = []
    for i, line in enumerate(lines):
        m = re.match(r"^  (-[-\w]+)(?:[ ,][^ ].*?)?(  +(\S.*))?$", line)
        if not m or m.group(1) in ("-h", "--help"):
            continue
        described = m.group(3) is not None
        follows = i + 1 < len(lines) and re.match(r"^ {8,}\S", lines[i + 1])
        if not described and not follows:
            bare.append(m.group(1))
    return bare


def main():
    failed = False
    for script in sys.argv[1:]:
        bare = options_without_help(script)
        if bare:
            print(f"FAILED: {script}: no help for {', '.join(bare)}")
            failed = True
        else:
            print(f"ok: {script}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
