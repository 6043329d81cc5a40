// rostest: omni_description::InlineCallbackQueue runs a subscription's callbacks on the thread that
// delivers the message, with no spinner anywhere in this process, one at a time, and not
// after the subscriber is shut down; a timer's it leaves to the fallback queue.
#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <thread>

#include <boost/make_shared.hpp>
#include <gtest/gtest.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <std_msgs/UInt32.h>

#include "omni_description/inline_callback_queue.hpp"

namespace {

using Clock = std::chrono::steady_clock;

template <class Pred>
bool waitFor(Pred pred, double seconds) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return pred();
}

struct Recorder {
  std::mutex mutex;
  std::set<std::thread::id> threads;
  std::atomic<int> calls{0}, inside{0}, most_inside{0};
  std::atomic<std::uint32_t> last{0};

  void onMessage(const std_msgs::UInt32::ConstPtr& msg) {
    const int now_inside = ++inside;
    int seen = most_inside;
    while (now_inside > seen && !most_inside.compare_exchange_weak(seen, now_inside)) {
    }
    {
      std::lock_guard<std::mutex> lock(mutex);
      threads.insert(std::this_thread::get_id());
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));  // long enough to overlap
    last = msg->data;
    ++calls;
    --inside;
  }
};

// Publisher and subscriber in this process, the message published as a shared pointer (as
// nodelets do): roscpp hands it over in publish(), and the inline queue runs the callback
// there, before publish() returns.
TEST(InlineCallbackQueue, RunsInProcessMessagesInsidePublish) {
  ros::NodeHandle nh;
  omni_description::InlineCallbackQueue queue;
  Recorder rec;
  ros::Subscriber sub = omni_description::subscribeInline(nh, "inline_test/local", 10, &Recorder::onMessage, &rec, queue);
  ros::Publisher pub = nh.advertise<std_msgs::UInt32>("inline_test/local", 10);
  ASSERT_TRUE(waitFor([&] { return pub.getNumSubscribers() > 0; }, 10.0)) << "the subscriber never connected";
  for (std::uint32_t i = 1; i <= 20; ++i) {
    auto msg = boost::make_shared<std_msgs::UInt32>();
    msg->data = i;
    pub.publish(msg);
    EXPECT_EQ(rec.last.load(), i) << "message " << i << " was not handled inside publish()";
  }
  EXPECT_EQ(rec.calls.load(), 20);
  std::lock_guard<std::mutex> lock(rec.mutex);
  EXPECT_EQ(rec.threads, std::set<std::thread::id>{std::this_thread::get_id()});
}

// From another process (rostopic pub, in the .test file) over TCP: handled on roscpp's
// network thread, although nothing in this process spins.
TEST(InlineCallbackQueue, RunsRemoteMessagesWithoutASpinner) {
  ros::NodeHandle nh;
  omni_description::InlineCallbackQueue queue;
  Recorder rec;
  ros::Subscriber sub = omni_description::subscribeInline(nh, "inline_test/remote", 10, &Recorder::onMessage, &rec, queue);
  ASSERT_TRUE(waitFor([&] { return rec.calls >= 5; }, 20.0)) << "no messages from rostopic pub";
  std::lock_guard<std::mutex> lock(rec.mutex);
  EXPECT_EQ(rec.threads.count(std::this_thread::get_id()), 0u);
  EXPECT_EQ(rec.last.load(), 7u);  // what the .test file's rostopic publishes
}

// Two threads publishing at once: the callbacks of one queue never overlap.
TEST(InlineCallbackQueue, NeverRunsTwoCallbacksAtOnce) {
  ros::NodeHandle nh;
  omni_description::InlineCallbackQueue queue;
  Recorder rec;
  ros::Subscriber a = omni_description::subscribeInline(nh, "inline_test/a", 100, &Recorder::onMessage, &rec, queue);
  ros::Subscriber b = omni_description::subscribeInline(nh, "inline_test/b", 100, &Recorder::onMessage, &rec, queue);
  ros::Publisher pa = nh.advertise<std_msgs::UInt32>("inline_test/a", 100);
  ros::Publisher pb = nh.advertise<std_msgs::UInt32>("inline_test/b", 100);
  ASSERT_TRUE(waitFor([&] { return pa.getNumSubscribers() > 0 && pb.getNumSubscribers() > 0; }, 10.0));
  auto burst = [](ros::Publisher& pub) {
    for (std::uint32_t i = 0; i < 200; ++i) {
      auto msg = boost::make_shared<std_msgs::UInt32>();
      msg->data = i;
      pub.publish(msg);
    }
  };
  std::thread ta([&] { burst(pa); });
  std::thread tb([&] { burst(pb); });
  ta.join();
  tb.join();
  EXPECT_EQ(rec.calls.load(), 400);
  EXPECT_EQ(rec.most_inside.load(), 1) << "two callbacks of one queue ran at the same time";
  std::lock_guard<std::mutex> lock(rec.mutex);
  EXPECT_EQ(rec.threads.size(), 2u);  // each on its publisher's thread
}

// After shutdown() returns, no callback runs, and none is still running.
TEST(InlineCallbackQueue, NoCallbackAfterShutdown) {
  ros::NodeHandle nh;
  omni_description::InlineCallbackQueue queue;
  Recorder rec;
  ros::Subscriber sub = omni_description::subscribeInline(nh, "inline_test/remote", 10, &Recorder::onMessage, &rec, queue);
  ASSERT_TRUE(waitFor([&] { return rec.calls >= 3; }, 20.0));
  sub.shutdown();
  EXPECT_EQ(rec.inside.load(), 0);
  const int calls = rec.calls;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // 15 messages at 50 Hz
  EXPECT_EQ(rec.calls.load(), calls);
}

// A timer made on a node handle that uses the queue is not run inline (roscpp would deadlock):
// it goes to the fallback queue, and runs when that queue is served.
TEST(InlineCallbackQueue, SendsTimersToTheFallbackQueue) {
  ros::CallbackQueue fallback;
  omni_description::InlineCallbackQueue queue(&fallback);
  ros::NodeHandle nh;
  nh.setCallbackQueue(&queue);
  std::atomic<int> fired{0};
  ros::WallTimer timer = nh.createWallTimer(ros::WallDuration(0.01), [&](const ros::WallTimerEvent&) { ++fired; });
  ASSERT_TRUE(waitFor([&] { return !fallback.isEmpty(); }, 5.0)) << "the timer's callback never reached the fallback";
  EXPECT_EQ(fired.load(), 0) << "the timer ran inline";
  fallback.callAvailable(ros::WallDuration(0.5));
  EXPECT_GE(fired.load(), 1);
  timer.stop();
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_inline_callback_queue");
  ros::NodeHandle nh;  // starts roscpp's threads; deliberately no spinner
  return RUN_ALL_TESTS();
}
