#!/usr/bin/env python3
"""Checks that the packages of the stack depend on each other one way only.

Reads every SRC/*/package.xml (SRC defaults to the repository's src/) and compares each
dependency on a package of ours, of every kind (depend, build, export, exec, test), with
LAYERS below. Prints one line per violation (package, dependency, why) and exits 1; exits 0
when the graph is the one below. Needs python3 only, no ROS.

    python3 tools/check_package_graph.py [SRC]
"""
import os
import sys
import xml.etree.ElementTree as ET

# Which packages of ours each package may depend on. A new package goes in here first, with
# its place in the graph; a package not listed is a violation.
LAYERS = {
    'omni_msgs': set(),
    'omni_description': set(),
    'omni_hw': {'omni_description', 'omni_msgs'},
    'omni_control': {'omni_hw', 'omni_description', 'omni_msgs'},
    # The vision PC runs this package alone: no hardware, no physics, no control.
    'omni_vision': {'omni_description', 'omni_msgs'},
    # Everything that exists only for simulation, on top of what it simulates.
    'omni_sim': {'omni_control', 'omni_hw', 'omni_description', 'omni_msgs'},
    'omni_system': {'omni_sim', 'omni_control', 'omni_vision', 'omni_hw', 'omni_description', 'omni_msgs'},
}

DEPENDENCY_TAGS = (
    'depend', 'build_depend', 'build_export_depend', 'buildtool_depend',
    'buildtool_export_depend', 'exec_depend', 'run_depend', 'test_depend', 'doc_depend')


def below(package, layers=LAYERS):
    """Every package that `package` may reach, directly or through others."""
    seen, todo = set(), list(layers.get(package, ()))
    while todo:
        p = todo.pop()
        if p not in seen:
            seen.add(p)
            todo.extend(layers.get(p, ()))
    return seen


def read_packages(src):
    """{name: [(tag, dependency), ...]} of every src/*/package.xml."""
    packages = {}
    for entry in sorted(os.listdir(src)):
        path = os.path.join(src, entry, 'package.xml')
        if not os.path.isfile(path):
            continue
        root = ET.parse(path).getroot()
        name = (root.findtext('name') or entry).strip()
        deps = [(child.tag, (child.text or '').strip()) for child in root if child.tag in DEPENDENCY_TAGS]
        packages[name] = deps
    return packages


def violations(packages, layers=LAYERS):
    """(package, dependency, why) for each dependency that breaks the layering."""
    ours = set(packages) | set(layers)
    found = []
    for name in sorted(packages):
        if name not in layers:
            found.append((name, '-', 'the package has no place in LAYERS of tools/check_package_graph.py'))
            continue
        for tag, dep in packages[name]:
            if dep not in ours or dep in layers[name]:
                continue
            if dep == name:
                why = '<%s> on itself' % tag
            elif dep not in layers:
                why = '<%s> on %s, which has no place in LAYERS' % (tag, dep)
            elif name in below(dep, layers):
                why = '<%s> upward: %s sits above %s' % (tag, dep, name)
            else:
                allowed = ', '.join(sorted(layers[name])) or 'no package of ours'
                why = '<%s> sideways: %s may depend on %s only' % (tag, name, allowed)
            found.append((name, dep, why))
    return found


def main(argv):
    src = argv[1] if len(argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'src')
    found = violations(read_packages(src))
    for package, dep, why in found:
        print('package graph: %s -> %s: %s' % (package, dep, why))
    if found:
        print('package graph: %d violation(s); the layering is LAYERS in tools/check_package_graph.py' % len(found))
        return 1
    print('package graph: every dependency runs downward')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
