// The V4L2 grabber's capture paths that keep the stream: timeout, EAGAIN, EINTR, newest frame
// wins, ERROR flag, short frames, sequence gaps, timestamps, the counters' line; no allocation
// after open (frames, errors, restarts, an unplug and a reopen included).
#include <gtest/gtest.h>

#include <memory>

#include "tests/alloc/alloc_counter.hpp"
#include "tests/v4l2/camera_rig.hpp"

using namespace v4l2_test;

TEST(V4l2Capture, NoFrameIsATimeoutWithTheConfiguredWait) {
    V4l2Settings s;
    s.poll_timeout_ms = 2;
    Rig r({}, s);
    ASSERT_TRUE(r.open());
    EXPECT_EQ(r.grab(), CaptureStatus::timeout);
    EXPECT_EQ(r.drv.last_poll_timeout_ms, 2);
    EXPECT_EQ(r.cam->counters().timeouts, 1u);
}

TEST(V4l2Capture, EagainAfterPollIsATimeoutAndTheFrameComesNextTime) {
    Rig r;
    ASSERT_TRUE(r.open());
    r.drv.deliver();
    r.drv.fail_next(VIDIOC_DQBUF, EAGAIN);
    EXPECT_EQ(r.grab(), CaptureStatus::timeout);
    EXPECT_EQ(r.cam->counters().timeouts, 1u);
    EXPECT_EQ(r.grab(), CaptureStatus::ok);
}

TEST(V4l2Capture, EintrIsRetried) {
    Rig r;
    ASSERT_TRUE(r.open());
    r.drv.deliver();
    r.drv.fail_next(VIDIOC_DQBUF, EINTR, 2);
    r.drv.fail_next_poll(EINTR);
    EXPECT_EQ(r.grab(), CaptureStatus::ok) << r.cam->last_error();
    EXPECT_EQ(r.cam->counters().eintr_retries, 3u);
    EXPECT_EQ(r.drv.last_poll_timeout_ms, 0);  // the retried poll does not wait again
    EXPECT_LE(r.drv.max_poll_timeout_ms, r.s.poll_timeout_ms);
}

TEST(V4l2Capture, NewestFrameWinsOlderOnesAreRequeued) {
    Rig r;
    ASSERT_TRUE(r.open());
    for (int i = 0; i < 3; ++i) r.drv.deliver();
    ASSERT_EQ(r.grab(), CaptureStatus::ok);
    EXPECT_EQ(r.frame->sequence, 2u);
    EXPECT_EQ(mismatches(*r.frame, V4L2_PIX_FMT_BGR24, 2, 1, 1), 0);
    EXPECT_EQ(r.cam->counters().frames_stale, 2u);
    EXPECT_EQ(r.cam->counters().frames_dropped, 0u);
    EXPECT_EQ(r.drv.queued(), 4);
}

TEST(V4l2Capture, ErrorFlagDropsAndRequeues) {
    Rig r;
    ASSERT_TRUE(r.open());
    r.drv.deliver(V4L2_BUF_FLAG_ERROR);
    EXPECT_EQ(r.grab(), CaptureStatus::corrupt);
    EXPECT_EQ(r.cam->counters().error_flag, 1u);
    EXPECT_EQ(r.drv.queued(), 4);
    r.drv.deliver(V4L2_BUF_FLAG_ERROR);
    r.drv.deliver();  // a good frame behind a bad one is delivered
    EXPECT_EQ(r.grab(), CaptureStatus::ok);
    EXPECT_EQ(r.frame->sequence, 2u);
    EXPECT_EQ(r.cam->counters().error_flag, 2u);
    EXPECT_EQ(r.cam->counters().frames_ok, 1u);
}

TEST(V4l2Capture, ShortFrameIsCorrupt) {
    Rig r;
    ASSERT_TRUE(r.open());
    r.drv.short_next(1000);
    r.drv.deliver();
    EXPECT_EQ(r.grab(), CaptureStatus::corrupt);
    EXPECT_EQ(r.cam->counters().short_frames, 1u);
    EXPECT_EQ(r.drv.queued(), 4);
}

TEST(V4l2Capture, SequenceGapsCountDroppedFrames) {
    Rig r;
    ASSERT_TRUE(r.open());
    r.drv.deliver();
    ASSERT_EQ(r.grab(), CaptureStatus::ok);
    r.drv.lose_frames(3);  // lost in the hardware
    r.drv.deliver();
    ASSERT_EQ(r.grab(), CaptureStatus::ok);
    EXPECT_EQ(r.frame->sequence, 4u);
    EXPECT_EQ(r.cam->counters().frames_dropped, 3u);
    // The program fell behind: 5 frames into 4 buffers, the fifth has nowhere to go.
    for (int i = 0; i < 4; ++i) ASSERT_TRUE(r.drv.deliver());
    EXPECT_FALSE(r.drv.deliver());
    ASSERT_EQ(r.grab(), CaptureStatus::ok);
    EXPECT_EQ(r.frame->sequence, 8u);
    EXPECT_EQ(r.cam->counters().frames_stale, 3u);
    r.drv.deliver();
    ASSERT_EQ(r.grab(), CaptureStatus::ok);
    EXPECT_EQ(r.frame->sequence, 10u);
    EXPECT_EQ(r.cam->counters().frames_dropped, 4u);
}

TEST(V4l2Capture, TimestampFromTheBufferOnTheFirmwareClock) {
    V4l2Settings s;
    s.timestamp_offset_us = -16'000;
    Rig r({}, s);
    ASSERT_TRUE(r.open());
    r.drv.mono_us = 5'000'000;
    r.drv.deliver();
    r.drv.mono_us += 20'000;  // the frame waited 20 ms in the queue
    ASSERT_EQ(r.grab(777'000), CaptureStatus::ok);
    EXPECT_EQ(r.frame->t_capture_us, 777'000 - 20'000 - 16'000);

    r.drv.monotonic_stamps = false;
    r.drv.deliver();
    ASSERT_EQ(r.grab(900'000), CaptureStatus::ok);
    EXPECT_EQ(r.frame->t_capture_us, 900'000 - 16'000);
    EXPECT_EQ(r.cam->counters().ts_not_monotonic, 1u);
}

TEST(V4l2Capture, CountersFormatAsOneLine) {
    Rig r;
    ASSERT_TRUE(r.open());
    r.drv.deliver();
    r.grab();
    r.grab();
    char buf[512];
    const std::string line = r.cam->format_counters(buf, sizeof buf);
    EXPECT_TRUE(contains(line.c_str(), "frames_ok=1 timeouts=1 ")) << line;
    EXPECT_TRUE(contains(line.c_str(), "opens=1 ")) << line;
}

// Static memory: once open, capture() - frames, timeouts, errors, restarts, even an unplug and a
// reopen - allocates nothing.
TEST(V4l2Capture, NoAllocationAfterOpen) {
    {
        alloc_counter::Scope probe;  // the counter must see allocations at all
        auto p = std::make_unique<int>(1);
        ASSERT_GT(probe.count(), 0);
    }
    DeviceConfig dc;
    dc.formats = {V4L2_PIX_FMT_YUYV};
    V4l2Settings s;
    s.width = 320;
    s.height = 240;
    s.eio_reopen_after = 2;
    Rig r(dc, s);
    ASSERT_TRUE(r.open());
    long allocations = -1;
    int oks = 0;
    {
        alloc_counter::Scope scope;
        hal::Micros t = 0;
        for (int i = 0; i < 200; ++i, t += 58'000) {
            switch (i % 10) {
                case 3: break;  // timeout
                case 4: r.drv.deliver(V4L2_BUF_FLAG_ERROR); break;
                case 5: r.drv.deliver(); r.drv.fail_next(VIDIOC_DQBUF, EIO); break;
                case 6: r.drv.deliver(); r.drv.fail_next(VIDIOC_DQBUF, EINTR); break;
                default: r.drv.deliver(); r.drv.deliver(); break;
            }
            if (i == 100) r.drv.unplug();
            if (i == 104) r.drv.replug();
            if (r.grab(t) == CaptureStatus::ok) ++oks;
        }
        allocations = scope.count();
    }
    EXPECT_EQ(allocations, 0);
    EXPECT_GT(oks, 100);
    EXPECT_GE(r.cam->counters().opens, 2u);
}
