# ==== flight recorder (owner: hal/log, firmware/recorder, tools/logtool) ===========================
# The version the log's file header carries: `git describe` of the checkout when there is one.
SOCCER_VERSION := $(shell git describe --always --dirty 2>/dev/null || echo unknown)
$(BUILD)/obj/firmware/recorder.o: CPPFLAGS += -DSOCCER_VERSION='"$(SOCCER_VERSION)"'
# ==== end flight recorder ==========================================================================
