#!/usr/bin/env python3
"""tools/check_package_graph.py on the real package.xml files, and on copies with a
dependency that breaks the layering injected. No ROS graph needed: run by `make test`
(JUnit through rosunit) and by hand with plain python3."""
import contextlib
import importlib.util
import io
import os
import shutil
import sys
import tempfile
import unittest

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..'))
SRC = os.path.join(ROOT, 'src')

_spec = importlib.util.spec_from_file_location('check_package_graph',
                                               os.path.join(ROOT, 'tools', 'check_package_graph.py'))
graph = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(graph)


class PackageGraphTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix='package_graph_')
        for entry in os.listdir(SRC):
            xml = os.path.join(SRC, entry, 'package.xml')
            if os.path.isfile(xml):
                os.makedirs(os.path.join(self.tmp, entry))
                shutil.copy(xml, os.path.join(self.tmp, entry, 'package.xml'))

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def run_check(self):
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            code = graph.main(['check_package_graph.py', self.tmp])
        return code, out.getvalue()

    def inject(self, package, line):
        path = os.path.join(self.tmp, package, 'package.xml')
        with open(path) as f:
            text = f.read()
        with open(path, 'w') as f:
            f.write(text.replace('</package>', '  %s\n</package>' % line))

    def test_the_tree_passes(self):
        code, out = self.run_check()
        self.assertEqual(code, 0, out)

    def test_upward_dependency_fails(self):
        self.inject('omni_hw', '<depend>omni_control</depend>')
        code, out = self.run_check()
        self.assertEqual(code, 1, out)
        self.assertIn('omni_hw -> omni_control: <depend> upward: omni_control sits above omni_hw', out)

    def test_upward_test_dependency_fails(self):
        self.inject('omni_description', '<test_depend>omni_hw</test_depend>')
        code, out = self.run_check()
        self.assertEqual(code, 1, out)
        self.assertIn('omni_description -> omni_hw: <test_depend> upward', out)

    def test_vision_on_control_fails(self):
        # Siblings: the vision PC must not pull in the control stack (or Bullet through it).
        self.inject('omni_vision', '<exec_depend>omni_control</exec_depend>')
        self.inject('omni_vision', '<build_depend>omni_hw</build_depend>')
        code, out = self.run_check()
        self.assertEqual(code, 1, out)
        self.assertIn('omni_vision -> omni_control: <exec_depend> sideways', out)
        self.assertIn('omni_vision -> omni_hw: <build_depend> sideways', out)

    def test_unplaced_package_fails(self):
        os.makedirs(os.path.join(self.tmp, 'omni_new'))
        with open(os.path.join(self.tmp, 'omni_new', 'package.xml'), 'w') as f:
            f.write('<package format="3"><name>omni_new</name><depend>omni_msgs</depend></package>')
        code, out = self.run_check()
        self.assertEqual(code, 1, out)
        self.assertIn('omni_new -> -: the package has no place in LAYERS', out)

    def test_layers_have_no_cycle(self):
        for package in graph.LAYERS:
            self.assertNotIn(package, graph.below(package), package)


if __name__ == '__main__':
    if any(arg.startswith('--gtest_output=xml:') for arg in sys.argv):
        import rosunit
        rosunit.unitrun('omni_system', 'test_package_graph', PackageGraphTest)
    else:
        unittest.main()
