# ==== replay, grab and the live viewer (owner: hal/replay, tools/viewer) =========================
# The viewer's window (OpenCV highgui) and video replay (videoio) are development-only: tools and
# tests link them (the Makefile's OPENCV_LIBS), the onboard binary never does. The viewer's test
# runs it under Xvfb and reads the screen back with xwd (docs/replay.md).
DEB_PACKAGES += xvfb xauth x11-apps
# ==== end replay / viewer ========================================================================
