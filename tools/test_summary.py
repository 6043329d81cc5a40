#!/usr/bin/env python3
"""Counts test cases in the JUnit XML files under a folder and prints `N passed, N failed`.

Exit status is 1 when any test case failed or errored, or when no test ran at all.
"""
import pathlib
import sys
import xml.etree.ElementTree as ET


def main(folder):
    passed, failed, skipped = 0, 0, 0
    failures = []
    for path in sorted(pathlib.Path(folder).rglob('*.xml')):
        try:
            root = ET.parse(path).getroot()
        except ET.ParseError as err:
            failed += 1
            failures.append(f'{path}: unreadable result ({err})')
            continue
        suites = [root] if root.tag == 'testsuite' else list(root.iter('testsuite'))
        for suite in suites:
            suite_failed = 0
            for case in suite.iter('testcase'):
                name = f"{path.parent.name}/{case.get('classname', '')}.{case.get('name', '')}"
                bad = case.find('failure') is not None or case.find('error') is not None
                # rostest wraps each launch in one case of its own beside the real cases
                # (rosunit-*.xml); count it only when it reports a failure.
                if case.get('classname') == 'rostest.runner.RosTest' and not bad:
                    continue
                if bad:
                    suite_failed += 1
                    failures.append(name)
                elif case.find('skipped') is not None:
                    skipped += 1
                else:
                    passed += 1
            # Errors a suite reports without a test case (a test node that crashed on start).
            declared = int(suite.get('errors', 0) or 0) + int(suite.get('failures', 0) or 0)
            if declared > suite_failed:
                failures.append(f'{path.name}: {declared - suite_failed} error(s) outside any test case')
                suite_failed = declared
            failed += suite_failed
    for name in failures:
        print(f'FAILED: {name}')
    line = f'{passed} passed, {failed} failed'
    if skipped:
        line += f', {skipped} skipped'
    print(line)
    return 0 if failed == 0 and passed > 0 else 1


if __name__ == '__main__':
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else 'build/test_results'))
