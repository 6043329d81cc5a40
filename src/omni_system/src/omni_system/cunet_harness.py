"""The real robot's stack (robot.launch vision:=false) against the simulated motor drivers
(driver_sim.launch), each as its own roslaunch on the test's master, on free UDP ports, a
shared-memory name of its own and a bus key made for the run. Two runs on one machine, or a
run beside a live driver_sim.launch, never collide.
"""
import os
import select
import signal
import socket
import subprocess
import tempfile
import threading
import time

import rosgraph
import rosnode
import roslib.packages
import rospkg
import rospy
import xmlrpc.client
from geometry_msgs.msg import Twist


def wait_for(predicate, timeout):
    """The monotonic time at which `predicate()` first held, or None after `timeout` s."""
    end = time.monotonic() + timeout
    while time.monotonic() < end and not rospy.is_shutdown():
        if predicate():
            return time.monotonic()
        time.sleep(0.005)
    return None


class TwistRepeater:
    """Publishes `command` (vx, vy, wz) on /cmd_vel at 20 Hz while it is not None: well inside
    the base controller's 0.25 s command timeout."""

    def __init__(self):
        self.command = None
        self.stop = False
        self.last_sent = None  # monotonic time of the last message
        self.pub = rospy.Publisher('/cmd_vel', Twist, queue_size=1)
        threading.Thread(target=self.run, daemon=True).start()

    def run(self):
        while not self.stop and not rospy.is_shutdown():
            cmd = self.command
            if cmd is not None:
                t = Twist()
                t.linear.x, t.linear.y, t.angular.z = cmd
                self.pub.publish(t)
                self.last_sent = time.monotonic()
            time.sleep(0.05)


def free_udp_port():
    """A UDP port no one holds now (the kernel's pick for port 0)."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def make_key(directory):
    """A fresh bus key, written by the stack's own tool (mode 0600)."""
    path = os.path.join(directory, 'cunet.key')
    exe = roslib.packages.find_node('omni_hw', 'cunet_keygen')[0]
    subprocess.run([exe, path], check=True, stdout=subprocess.DEVNULL)
    return path


class Roslaunch:
    """One roslaunch process, its output kept in ROS_HOME/log."""

    def __init__(self, launch_file, args, label):
        log_dir = rospkg.get_log_dir()
        os.makedirs(log_dir, exist_ok=True)
        self.log = tempfile.NamedTemporaryFile(prefix=label + '_', suffix='.log', dir=log_dir, delete=False)
        env = dict(os.environ, ROSCONSOLE_STDOUT_LINE_BUFFERED='1')
        cmd = ['roslaunch', launch_file] + ['%s:=%s' % kv for kv in args.items()]
        self.proc = subprocess.Popen(cmd, env=env, stdout=self.log, stderr=subprocess.STDOUT,
                                     start_new_session=True)

    def running(self):
        return self.proc.poll() is None

    def stop(self, timeout=20.0):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)  # roslaunch stops its nodes
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait(5)

    def tail(self, chars=3000):
        with open(self.log.name, errors='replace') as f:
            return f.read()[-chars:]


class CunetBench:
    """Ports, shm name and key of one run; starts and stops the two sides."""

    def __init__(self, robot_launch, driver_sim_launch):
        self.robot_launch = robot_launch
        self.driver_sim_launch = driver_sim_launch
        self.tmp = tempfile.TemporaryDirectory(prefix='cunet_test_')
        self.key = make_key(self.tmp.name)
        self.pc_port = free_udp_port()
        self.drivers_port = free_udp_port()
        self.shm_name = '/omni_cunet_test_%d_%d' % (os.getpid(), self.pc_port)
        self.robot = None
        self.drivers = None

    def bus_args(self, pc_port=None, drivers_port=None):
        return {'cunet_key': self.key,
                'cunet_pc_port': pc_port or self.pc_port,
                'cunet_drivers_port': drivers_port or self.drivers_port,
                'cunet_shm_name': self.shm_name}

    def start_drivers(self, **overrides):
        args = self.bus_args(overrides.pop('pc_port', None), overrides.pop('drivers_port', None))
        args.update(overrides)
        self.drivers = Roslaunch(self.driver_sim_launch, args, 'driver_sim')
        return self.drivers

    def start_robot(self, **overrides):
        args = self.bus_args(overrides.pop('pc_port', None), overrides.pop('drivers_port', None))
        args.update({'vision': 'false', 'joy': 'false'})
        args.update(overrides)
        self.robot = Roslaunch(self.robot_launch, args, 'robot')
        return self.robot

    def close(self):
        for side in (self.robot, self.drivers):
            if side is not None:
                side.stop()
        self.tmp.cleanup()


def node_pid(caller_id, node):
    """The pid of a node, as it tells the master's API (None while it is not registered)."""
    try:
        uri = rosnode.get_api_uri(rosgraph.Master(caller_id), node, skip_cache=True)
    except Exception:
        return None
    if not uri:
        return None
    try:
        code, _, pid = xmlrpc.client.ServerProxy(uri).getPid(caller_id)
    except OSError:
        return None
    return pid if code == 1 else None


class UdpTap:
    """A relay between the PC and the drivers that keeps every frame the PC sends.

    The PC sends to `pc_side_port`; the tap forwards from `drivers_side` (bound to
    `drivers_side_port`) to the drivers, which know that address as the PC's. So what the tap
    replays later comes from the address and port the drivers trust.
    """

    def __init__(self, pc_port, drivers_port):
        self.pc_addr = ('127.0.0.1', pc_port)
        self.drivers_addr = ('127.0.0.1', drivers_port)
        self.pc_side = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.pc_side.bind(('127.0.0.1', 0))
        self.drivers_side = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.drivers_side.bind(('127.0.0.1', 0))
        self.pc_side_port = self.pc_side.getsockname()[1]
        self.drivers_side_port = self.drivers_side.getsockname()[1]
        self.captured = []  # (monotonic time, datagram) sent by the PC
        self.capturing = True
        self.forwarding = True
        self.stop = False
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def run(self):
        while not self.stop:
            ready, _, _ = select.select([self.pc_side, self.drivers_side], [], [], 0.05)
            for s in ready:
                data, addr = s.recvfrom(2048)
                if s is self.pc_side:
                    if self.capturing:
                        self.captured.append((time.monotonic(), data))
                    if self.forwarding:
                        self.drivers_side.sendto(data, self.drivers_addr)
                elif self.forwarding:
                    self.pc_side.sendto(data, self.pc_addr)

    def replay(self, frames, period=0.002):
        """Sends `frames` to the drivers from the address they take for the PC's."""
        for data in frames:
            self.drivers_side.sendto(data, self.drivers_addr)
            time.sleep(period)

    def close(self):
        self.stop = True
        self.thread.join(1.0)
        self.pc_side.close()
        self.drivers_side.close()
