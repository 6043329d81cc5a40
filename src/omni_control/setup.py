# catkin_python_setup() installs the omni_control Python module (the patterns and the
# pattern tool's action client).
from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import setup

setup(**generate_distutils_setup(packages=['omni_control'], package_dir={'': 'src'}))
