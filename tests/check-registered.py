#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
"""Every test case written in a core or element test file is one meson
test: a case added to a file but not to its meson.build list would never
run, and a green run would say nothing about it."""

import pathlib
import re
import sys


def unregistered(directory, pattern, files):
    listed = (directory / 'meson.build').read_text()
    missing = []
    for path in sorted(directory.glob(files)):
        for case in re.findall(pattern, path.read_text()):
            if f"'{case}'" not in listed:
                missing.append(f'{path.relative_to(directory.parent)}: {case}')
    return missing


def main():
    tests = pathlib.Path(sys.argv[1])
    missing = unregistered(tests / 'core',
                           r'g_test_add_func\(\s*"/[\w-]+/([\w-]+)"',
                           'test-*.cpp')
    missing += unregistered(tests / 'check',
                            r'tcase_add_test\s*\(\s*\w+\s*,\s*(\w+)\s*\)',
                            'elements/*.c')
    for m in missing:
        print(f'not in meson.build, so never run: {m}')
    # Something must have been found, or the patterns no longer match.
    found = sum(len(re.findall(r'g_test_add_func', p.read_text()))
                for p in (tests / 'core').glob('test-*.cpp'))
    if found == 0:
        print('no test cases found in tests/core: the pattern is stale')
        return 1
    return 1 if missing else 0


if __name__ == '__main__':
    sys.exit(main())
