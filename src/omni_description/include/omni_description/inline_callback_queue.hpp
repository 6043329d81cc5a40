// A roscpp callback queue that runs each callback at once, on the thread that queues it:
// for a subscription over TCP that is roscpp's network thread, for one inside a nodelet
// manager the publisher's thread. A message is then handled without waking a spinner thread
// first. On this 2-core VM each such hand-off costs tens to hundreds of microseconds, and the
// simulator's lockstep waits for several of them in a row at every control step.
//
// Only subscriptions run inline, and only for short callbacks that never block and never wait
// for other callbacks: they hold up every other subscription the delivering thread serves.
// Anything else queued here (a timer created on a NodeHandle that uses this queue, a service)
// goes to the fallback queue: roscpp queues a timer's callback while it holds its timer lock,
// and the callback takes that lock again. The inline callbacks of one queue never run at the
// same time, as on a single-threaded spinner.
#pragma once

#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

#include <boost/bind/bind.hpp>
#include <ros/callback_queue.h>
#include <ros/callback_queue_interface.h>
#include <ros/node_handle.h>
#include <ros/subscribe_options.h>
#include <ros/subscription_queue.h>

namespace omni_description {

class InlineCallbackQueue : public ros::CallbackQueueInterface {
 public:
  // `fallback` must outlive this queue; a nodelet passes its own node handle's queue.
  explicit InlineCallbackQueue(ros::CallbackQueueInterface* fallback = ros::getGlobalCallbackQueue())
      : fallback_(fallback) {}

  void addCallback(const ros::CallbackInterfacePtr& callback, uint64_t owner_id) override {
    if (!dynamic_cast<ros::SubscriptionQueue*>(callback.get())) {
      fallback_->addCallback(callback, owner_id);
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    // TryAgain: the subscription is busy on another thread (two publishers in one process).
    while (callback->call() == ros::CallbackInterface::TryAgain) std::this_thread::yield();
  }
  // No subscription's callback waits here. One that is running when its subscriber is shut
  // down finishes first: roscpp removes it under the lock it queues it with.
  void removeByID(uint64_t owner_id) override { fallback_->removeByID(owner_id); }

 private:
  ros::CallbackQueueInterface* fallback_;
  std::mutex mutex_;
};

// nh.subscribe(topic, queue_size, fp, obj) with TCP_NODELAY, its callbacks run on `queue`.
// Param is the callback's parameter type: `const M::ConstPtr&` or `const ros::MessageEvent<M const>&`.
template <class Param, class T>
ros::Subscriber subscribeInline(ros::NodeHandle& nh, const std::string& topic, uint32_t queue_size,
                                void (T::*fp)(Param), T* obj, InlineCallbackQueue& queue) {
  ros::SubscribeOptions ops;
  ops.template initByFullCallbackType<Param>(topic, queue_size, boost::bind(fp, obj, boost::placeholders::_1));
  ops.callback_queue = &queue;
  ops.transport_hints = ros::TransportHints().tcpNoDelay();
  return nh.subscribe(ops);
}

}  // namespace omni_description
