#!/usr/bin/env python3
"""Prints the lines of a rostest's output (kept in its JUnit file) that match a pattern: the
figures the slow make targets show. `no result` when the file is missing or broken.

  test_output.py RESULT.xml PATTERN [--match]    (--match: anchored at the line's start)
"""
import re
import sys
import xml.etree.ElementTree as ET


def main():
    path, pattern = sys.argv[1], sys.argv[2]
    find = re.match if '--match' in sys.argv[3:] else re.search
    try:
        out = ''.join(e.text or '' for e in ET.parse(path).iter('system-out'))
    except (OSError, ET.ParseError) as err:
        out = 'no result: %s' % err
    for line in out.splitlines():
        if find(pattern, line) or line.startswith('no result'):
            print(line)


if __name__ == '__main__':
    main()
