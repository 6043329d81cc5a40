# catkin_python_setup() installs the omni_system Python module (the run analysis shared by
# the demo monitor and the integration tests).
from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import setup

setup(**generate_distutils_setup(packages=['omni_system'], package_dir={'': 'src'}))
