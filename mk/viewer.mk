# ==== replay, grab and the live viewer (owner: hal/replay, tools/viewer; docs/replay.md) =========
# The viewer's window (OpenCV highgui) and video replay (videoio) are development-only: tools and
# tests link them (the Makefile's OPENCV_LIBS), the onboard binary never does. The viewer's test
# runs it under Xvfb and reads the screen back with xwd (x11-apps); xvfb-run needs xauth.
DEB_PACKAGES += xvfb xauth x11-apps

# tests/v4l2 plays a trial through the LD_PRELOAD shim (test_shim_trial.cpp), whose fake device
# reads the frame feed of tools/v4l2feed/feed.hpp.
tests: $(V4L2_SHIM)
$(V4L2_SHIM): tools/v4l2feed/feed.hpp

# The replay's log reader compiles against hal/log when that module is in the tree: rebuild it
# when hal/log appears (a missing header leaves no trace in the .d files).
$(BUILD)/obj/hal/replay/log_reader.o $(BUILD)/obj/tests/replay/test_log_replay.o: \
    $(wildcard hal/log/reader.hpp hal/log/format.hpp)
# ==== end replay / viewer ========================================================================
