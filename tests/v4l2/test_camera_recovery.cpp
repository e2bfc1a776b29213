// The V4L2 grabber's recovery, each path with its counter: EIO and POLLERR restart the stream,
// repeated EIO closes and reopens, ENODEV and an unplug are device_lost with reopen backoff at the
// same path, a camera absent at start is picked up later.
#include <gtest/gtest.h>

#include "tests/v4l2/camera_rig.hpp"

using namespace v4l2_test;

TEST(V4l2Capture, EioRestartsTheStream) {
    Rig r;
    ASSERT_TRUE(r.open());
    r.drv.deliver();
    ASSERT_EQ(r.grab(), CaptureStatus::ok);
    const std::uint32_t before = r.frame->sequence;
    r.drv.deliver();
    r.drv.fail_next(VIDIOC_DQBUF, EIO);
    EXPECT_EQ(r.grab(), CaptureStatus::corrupt);
    EXPECT_EQ(r.cam->counters().eio, 1u);
    EXPECT_EQ(r.cam->counters().stream_restarts, 1u);
    EXPECT_EQ(r.drv.streamoffs, 1);
    EXPECT_EQ(r.drv.streamons, 2);
    EXPECT_TRUE(r.drv.streaming());
    EXPECT_EQ(r.drv.queued(), 4);
    EXPECT_TRUE(contains(r.cam->last_error(), "VIDIOC_DQBUF: Input/output error"));
    r.drv.deliver();  // the driver numbers from 0 again; the frame sequence keeps rising
    ASSERT_EQ(r.grab(), CaptureStatus::ok);
    EXPECT_GT(r.frame->sequence, before);
    EXPECT_EQ(r.cam->counters().frames_dropped, 0u);
}

TEST(V4l2Capture, RepeatedEioClosesAndReopens) {
    V4l2Settings s;
    s.eio_reopen_after = 3;
    Rig r({}, s);
    ASSERT_TRUE(r.open());
    for (int i = 0; i < 2; ++i) {
        r.drv.deliver();
        r.drv.fail_next(VIDIOC_DQBUF, EIO);
        EXPECT_EQ(r.grab(), CaptureStatus::corrupt);
    }
    r.drv.deliver();
    r.drv.fail_next(VIDIOC_DQBUF, EIO);
    EXPECT_EQ(r.grab(1000), CaptureStatus::device_lost);
    EXPECT_EQ(r.cam->counters().device_lost, 1u);
    EXPECT_EQ(r.drv.open_fds(), 0);
    EXPECT_EQ(r.drv.mapped(), 0);
    EXPECT_EQ(r.grab(1000 + s.reopen_first_us - 1), CaptureStatus::device_lost);
    EXPECT_EQ(r.drv.opens, 1);
    EXPECT_EQ(r.grab(1000 + s.reopen_first_us), CaptureStatus::timeout);  // open, streaming
    EXPECT_EQ(r.drv.opens, 2);
    EXPECT_EQ(r.cam->counters().opens, 2u);
    r.drv.deliver();
    EXPECT_EQ(r.grab(), CaptureStatus::ok);
}

TEST(V4l2Capture, PollErrWithTheDevicePresentRestarts) {
    Rig r;
    ASSERT_TRUE(r.open());
    r.drv.force_revents = POLLERR;
    EXPECT_EQ(r.grab(), CaptureStatus::corrupt);
    EXPECT_EQ(r.cam->counters().poll_errors, 1u);
    EXPECT_EQ(r.cam->counters().stream_restarts, 1u);
    r.drv.deliver();
    EXPECT_EQ(r.grab(), CaptureStatus::ok);
}

TEST(V4l2Capture, EnodevFromDqbufIsDeviceLost) {
    Rig r;
    ASSERT_TRUE(r.open());
    r.drv.deliver();
    r.drv.fail_next(VIDIOC_DQBUF, ENODEV);
    EXPECT_EQ(r.grab(), CaptureStatus::device_lost);
    EXPECT_EQ(r.cam->counters().device_lost, 1u);
    EXPECT_TRUE(contains(r.cam->last_error(), "No such device")) << r.cam->last_error();
}

TEST(V4l2Capture, UnplugReopensWithBackoffAtTheSamePath) {
    V4l2Settings s;
    s.reopen_first_us = 100'000;
    s.reopen_max_us = 400'000;
    Rig r({}, s);
    ASSERT_TRUE(r.open());
    r.drv.deliver();
    ASSERT_EQ(r.grab(0), CaptureStatus::ok);

    r.drv.unplug();
    EXPECT_EQ(r.grab(10'000), CaptureStatus::device_lost);  // POLLERR|POLLHUP
    EXPECT_EQ(r.cam->counters().device_lost, 1u);
    EXPECT_EQ(r.drv.open_fds(), 0);
    EXPECT_EQ(r.drv.mapped(), 0);
    const int opens = r.drv.opens;
    // Retries at +100 ms, then +200, +400, +400 (capped) while the node is gone.
    hal::Micros t = 10'000;
    const hal::Micros waits[] = {100'000, 200'000, 400'000, 400'000};
    for (std::uint64_t i = 0; i < 4; ++i) {
        EXPECT_EQ(r.grab(t + waits[i] - 1), CaptureStatus::device_lost);
        EXPECT_EQ(r.cam->counters().open_failures, i);
        t += waits[i];
        EXPECT_EQ(r.grab(t), CaptureStatus::device_lost);
        EXPECT_EQ(r.cam->counters().open_failures, i + 1);
    }
    EXPECT_EQ(r.drv.opens, opens);
    r.drv.replug();
    EXPECT_EQ(r.grab(t + 399'999), CaptureStatus::device_lost);
    EXPECT_EQ(r.grab(t + 400'000), CaptureStatus::timeout);
    EXPECT_TRUE(r.cam->is_open());
    EXPECT_EQ(r.cam->counters().opens, 2u);
    r.drv.deliver();
    ASSERT_EQ(r.grab(t + 450'000), CaptureStatus::ok);
    EXPECT_EQ(mismatches(*r.frame, V4L2_PIX_FMT_BGR24, 0, 1, 1), 0);
    EXPECT_EQ(r.frame->sequence, 1u);  // continues after the frame before the unplug
    // A new loss starts from the first backoff again.
    r.drv.unplug();
    const hal::Micros t2 = t + 500'000;
    EXPECT_EQ(r.grab(t2), CaptureStatus::device_lost);
    r.drv.replug();
    EXPECT_EQ(r.grab(t2 + 100'000), CaptureStatus::timeout);
}

TEST(V4l2Capture, CameraAbsentAtStartIsPickedUpLater) {
    Rig r;
    r.drv.unplug();
    EXPECT_FALSE(r.open(0));
    EXPECT_EQ(r.grab(50'000), CaptureStatus::device_lost);
    r.drv.replug();
    EXPECT_EQ(r.grab(100'000), CaptureStatus::timeout);
    r.drv.deliver();
    EXPECT_EQ(r.grab(150'000), CaptureStatus::ok);
}
