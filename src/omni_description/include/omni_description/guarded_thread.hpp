// A std::thread whose body may not take the process down through std::terminate: an exception
// that escapes it is logged, the caller's on_failure (e.g. stop the robot) runs, and the process
// exits with code 1 so that roslaunch's respawn/required logic and the operator see a failure.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <string>
#include <thread>
#include <utility>

#include <pthread.h>
#include <ros/console.h>

namespace omni_description {

// Exit code of a process whose guarded thread failed.
constexpr int kGuardedThreadExitCode = 1;

namespace detail {

[[noreturn]] inline void guardedThreadFail(const std::string& name, const std::string& what,
                                           const std::function<void()>& on_failure) {
  ROS_FATAL("thread '%s' failed: %s; stopping and exiting", name.c_str(), what.c_str());
  if (on_failure) {
    try {
      on_failure();
    } catch (const std::exception& e) {
      ROS_FATAL("thread '%s': its failure handler threw too: %s", name.c_str(), e.what());
    } catch (...) {
      ROS_FATAL("thread '%s': its failure handler threw too", name.c_str());
    }
  }
  std::fflush(stdout);
  std::fflush(stderr);
  // _Exit, not exit: static destructors would run while other threads still use those objects.
  std::_Exit(kGuardedThreadExitCode);
}

}  // namespace detail

// Starts body on a new thread. name shows in the log and (first 15 characters) in top/gdb.
inline std::thread guardedThread(std::string name, std::function<void()> body,
                                 std::function<void()> on_failure) {
  return std::thread([name = std::move(name), body = std::move(body),
                      on_failure = std::move(on_failure)]() {
    pthread_setname_np(pthread_self(), name.substr(0, 15).c_str());
    try {
      body();
    } catch (const std::exception& e) {
      detail::guardedThreadFail(name, e.what(), on_failure);
    } catch (...) {
      detail::guardedThreadFail(name, "unknown exception", on_failure);
    }
  });
}

}  // namespace omni_description
